//! What a caller chooses about a derivation document: which [`Section`]s
//! it prints, and on which [`Basis`] it writes its vectors
//! ([`DocumentOptions`] holds both).
//!
//! The default is the exam's presentation: every section, and every vector
//! in the mixed basis that the derivation produced (a(G) over û, v̂, ŵ,
//! ẑ₁, as differentiating v(G) gives it). A reader who wants to compare
//! components, or to feed them to something that knows one basis only,
//! asks for every vector resolved on the basis of one frame instead.

use std::fmt;
use std::str::FromStr;

use eom_frames::{FrameId, FrameTree};

/// A section of the derivation, as `eom derive --only SECTION` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
    /// Rotation diagram, angular velocities, derivatives of the unit
    /// vectors, kinematic screws, velocity and acceleration of the mass
    /// center.
    Kinematics,
    /// Inertia operator, kinetic and dynamic screws.
    Kinetics,
    /// The action screw.
    Actions,
    /// The projected equations of motion.
    Equations,
    /// The first integrals.
    Integrals,
    /// The reaction components.
    Reactions,
    /// The approximations, their solutions, and the steady motions.
    Approximations,
    /// The solved form: mass matrix, forcing, accelerations, singular
    /// configurations.
    Solved,
    /// The analyses of the `linearize` statements (absent without one).
    Linearization,
}

impl Section {
    /// Every section, in the exam's order.
    pub const ALL: [Section; 9] = [
        Section::Kinematics,
        Section::Kinetics,
        Section::Actions,
        Section::Equations,
        Section::Integrals,
        Section::Reactions,
        Section::Approximations,
        Section::Solved,
        Section::Linearization,
    ];

    /// Its number among the sections a document has (1 for the first).
    pub fn number_among(self, sections: &[Section]) -> usize {
        sections.iter().position(|x| *x == self).unwrap_or(0) + 1
    }

    /// The name `--only` takes.
    pub fn name(self) -> &'static str {
        match self {
            Section::Kinematics => "kinematics",
            Section::Kinetics => "kinetics",
            Section::Actions => "actions",
            Section::Equations => "equations",
            Section::Integrals => "integrals",
            Section::Reactions => "reactions",
            Section::Approximations => "approximations",
            Section::Solved => "solved",
            Section::Linearization => "linearization",
        }
    }

    /// The heading the documents print.
    pub fn title(self) -> &'static str {
        match self {
            Section::Kinematics => "Kinematics",
            Section::Kinetics => "Kinetics",
            Section::Actions => "Actions",
            Section::Equations => "Equations of motion",
            Section::Integrals => "First integrals",
            Section::Reactions => "Reactions",
            Section::Approximations => "Approximations and steady motions",
            Section::Solved => "Solved form",
            Section::Linearization => "Linearization and stability",
        }
    }

    /// Whether `only` selects this section (`None` selects them all).
    pub fn is_selected(self, only: Option<Section>) -> bool {
        only.map_or(true, |s| s == self)
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a section's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownSection(pub String);

impl fmt::Display for UnknownSection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = Section::ALL.iter().map(|s| s.name()).collect();
        write!(
            f,
            "unknown section `{}`: expected one of {}",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownSection {}

impl FromStr for Section {
    type Err = UnknownSection;

    fn from_str(s: &str) -> Result<Section, UnknownSection> {
        Section::ALL
            .into_iter()
            .find(|section| section.name() == s)
            .ok_or_else(|| UnknownSection(s.to_string()))
    }
}

/// The basis a document writes its vectors on.
///
/// Only the values of vectors change: a formula that names a vector
/// (`v(G) = …`, `dŵ/dt = …`) keeps the name, the axes an equation is
/// projected on stay the derivation's, and matrices stay on the basis the
/// derivation chose for them (the inertia operator's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Basis {
    /// Each vector as the derivation produced it, over unit vectors of
    /// several frames: the exam's form, and the default.
    #[default]
    Mixed,
    /// Every vector resolved on the basis of this frame. The frame must be
    /// one of the derivation's tree (a document of another tree panics).
    Frame(FrameId),
}

impl Basis {
    /// The basis of the frame called `name` in `tree`, as `--basis` names
    /// it.
    pub fn named(tree: &FrameTree, name: &str) -> Result<Basis, UnknownFrame> {
        tree.frame(name)
            .map(Basis::Frame)
            .ok_or_else(|| UnknownFrame {
                name: name.to_string(),
                frames: tree
                    .frames()
                    .map(|f| tree.frame_name(f).to_string())
                    .collect(),
            })
    }
}

/// A name that is not a frame of the model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownFrame {
    /// The name asked for.
    pub name: String,
    /// The model's frames, in tree order (the referential first).
    pub frames: Vec<String>,
}

impl fmt::Display for UnknownFrame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` is not a frame of the model: use one of {}",
            self.name,
            self.frames.join(", ")
        )
    }
}

impl std::error::Error for UnknownFrame {}

/// What a document prints. The default, `DocumentOptions::default()`, is
/// what [`crate::text_document`] and its siblings print with `only` set to
/// `None`: every section, in the mixed basis.
///
/// ```
/// use eom_emit::{Basis, DocumentOptions, Section};
/// let options = DocumentOptions {
///     only: Some(Section::Kinematics),
///     ..DocumentOptions::default()
/// };
/// assert_eq!(options.basis, Basis::Mixed);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DocumentOptions {
    /// Only this section; `None` prints them all.
    pub only: Option<Section>,
    /// The basis every vector is written on.
    pub basis: Basis,
}

impl DocumentOptions {
    /// One section (or all of them, with `None`), in the mixed basis: what
    /// the functions without options print.
    pub fn only(only: Option<Section>) -> DocumentOptions {
        DocumentOptions {
            only,
            ..DocumentOptions::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use eom_cas::Expr;
    use eom_frames::{FrameSpec, RotationSpec};

    use super::*;

    #[test]
    fn every_section_reads_back_from_its_name() {
        for s in Section::ALL {
            assert_eq!(s.name().parse::<Section>(), Ok(s));
            assert_eq!(s.to_string(), s.name());
        }
    }

    #[test]
    fn an_unknown_section_lists_the_names() {
        let e = "dynamics".parse::<Section>().unwrap_err();
        assert!(e.to_string().contains("kinematics, kinetics, actions"));
    }

    #[test]
    fn no_selection_selects_every_section() {
        assert!(Section::Solved.is_selected(None));
        assert!(!Section::Solved.is_selected(Some(Section::Kinetics)));
    }

    fn tree() -> FrameTree {
        FrameTree::build(
            FrameSpec::new("0", ["x0", "y0", "z0"]),
            vec![RotationSpec::new(
                "a",
                ["u", "v", "z0"],
                "0",
                Expr::coord("psi", 0),
                "z0",
            )],
        )
        .expect("a tree")
    }

    #[test]
    fn a_basis_is_named_by_its_frame() {
        let tree = tree();
        let a = tree.frame("a").expect("frame a");
        assert_eq!(Basis::named(&tree, "a"), Ok(Basis::Frame(a)));
    }

    #[test]
    fn an_unknown_frame_lists_the_frames() {
        let e = Basis::named(&tree(), "b").unwrap_err();
        assert_eq!(
            e.to_string(),
            "`b` is not a frame of the model: use one of 0, a"
        );
    }

    #[test]
    fn the_default_options_are_the_exams_presentation() {
        let o = DocumentOptions::default();
        assert_eq!((o.only, o.basis), (None, Basis::Mixed));
        assert_eq!(DocumentOptions::only(None), o);
    }
}
