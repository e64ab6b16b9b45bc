//! The rotation checks: from the text of `referential` and `frame` statements
//! to a tree of frames and their unit vectors.
//!
//! Everything here needs only the names, not the angles: each frame's parent
//! exists, the chain from every frame reaches the referential without a loop,
//! the axis is one of the parent's unit vectors and keeps its position, and
//! the two other unit vectors are new. The checks themselves are eom-frames'
//! [`validate`], the one frame validator, which the derivation's
//! `FrameTree::build` runs too; this module turns its faults into
//! diagnostics at the names' spans and its frames into the checked model's.

use std::collections::{HashMap, HashSet};

use eom_frames::validate::{validate, Fault, Name, RotationNames, Validation};

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode, SUGGESTION_BUDGET};
use crate::model::{FrameId, UnitVector, UnitVectorId};
use crate::source::Span;
use crate::syntax::{Expr, Ident};

/// A `frame NAME (e1, e2, e3) = rotate PARENT by ANGLE about AXIS` statement.
#[derive(Clone, Copy, Debug)]
pub struct FrameSpec<'a> {
    /// The new frame.
    pub name: &'a Ident,
    /// Its unit vectors.
    pub basis: &'a [Ident; 3],
    /// The frame it rotates from.
    pub parent: &'a Ident,
    /// The angle, carried along unchecked.
    pub angle: &'a Expr,
    /// The axis.
    pub axis: &'a Ident,
}

/// A frame of the tree.
#[derive(Clone, Debug)]
pub struct TreeFrame {
    /// Its name.
    pub name: String,
    /// Where the name is declared.
    pub span: Span,
    /// Its unit vectors.
    pub basis: [UnitVectorId; 3],
    /// `(parent, axis, axis position, index of the FrameSpec)`; `None` for the
    /// referential.
    pub rotation: Option<TreeRotation>,
}

/// How a frame of the tree is rotated from its parent.
#[derive(Clone, Copy, Debug)]
pub struct TreeRotation {
    /// The parent frame.
    pub parent: FrameId,
    /// The shared axis.
    pub axis: UnitVectorId,
    /// Its position in both bases.
    pub axis_index: usize,
    /// Which of the given specs this frame comes from.
    pub spec: usize,
}

/// The frames that passed every check, parents first (the referential is
/// frame 0), and their unit vectors.
#[derive(Clone, Debug, Default)]
pub struct FrameTree {
    /// The frames.
    pub frames: Vec<TreeFrame>,
    /// The unit vectors, in order of birth.
    pub unit_vectors: Vec<UnitVector>,
    /// Frame names that are declared but failed a check: other statements
    /// naming them should not report them as unknown.
    pub broken: HashSet<String>,
    by_name: HashMap<String, FrameId>,
}

impl FrameTree {
    /// The frame named `name`.
    pub fn frame(&self, name: &str) -> Option<FrameId> {
        self.by_name.get(name).copied()
    }

    pub(crate) fn push(&mut self, frame: TreeFrame) -> FrameId {
        let id = FrameId(self.frames.len());
        self.by_name.insert(frame.name.clone(), id);
        self.frames.push(frame);
        id
    }

    /// Whether `ancestor` is `frame` or on its parent chain.
    pub fn is_ancestor(&self, ancestor: FrameId, frame: FrameId) -> bool {
        let mut current = Some(frame);
        while let Some(f) = current {
            if f == ancestor {
                return true;
            }
            current = self.frames[f.0].rotation.map(|r| r.parent);
        }
        false
    }
}

fn ordinal(index: usize) -> &'static str {
    ["first", "second", "third"][index.min(2)]
}

fn name(ident: &Ident) -> Name<'_, Span> {
    Name {
        text: &ident.text,
        at: ident.span,
    }
}

/// Checks the referential and the rotations, and builds the frame tree.
///
/// Returns the tree of the frames that passed, and one diagnostic per
/// problem; the tree is complete exactly when there is no diagnostic.
pub fn build_frame_tree(
    referential: (&Ident, &[Ident; 3]),
    specs: &[FrameSpec<'_>],
) -> (FrameTree, Vec<Diagnostic>) {
    let (reference, reference_basis) = referential;
    let names: Vec<RotationNames<'_, Span>> = specs
        .iter()
        .map(|s| RotationNames {
            name: name(s.name),
            basis: [name(&s.basis[0]), name(&s.basis[1]), name(&s.basis[2])],
            parent: name(s.parent),
            axis: name(s.axis),
        })
        .collect();
    let basis = [
        name(&reference_basis[0]),
        name(&reference_basis[1]),
        name(&reference_basis[2]),
    ];
    let validation = validate((name(reference), basis), &names);
    let tree = tree_of(reference, specs, &validation);
    let mut suggestions = SUGGESTION_BUDGET;
    let reading = Reading {
        reference,
        specs,
        validation: &validation,
    };
    let errors = validation
        .faults
        .iter()
        .map(|fault| reading.diagnostic(fault, &mut suggestions))
        .collect();
    (tree, errors)
}

/// The checked model's frames and unit vectors, from the validator's.
fn tree_of(reference: &Ident, specs: &[FrameSpec<'_>], v: &Validation<'_, Span>) -> FrameTree {
    let mut tree = FrameTree {
        unit_vectors: v
            .unit_vectors
            .iter()
            .map(|u| UnitVector {
                name: u.name.text.to_string(),
                span: u.name.at,
                frame: FrameId(u.frame),
                index: u.index,
            })
            .collect(),
        ..FrameTree::default()
    };
    for frame in &v.frames {
        let (name, span) = match frame.rotation {
            None => (reference.text.clone(), reference.span),
            Some(r) => (specs[r.spec].name.text.clone(), specs[r.spec].name.span),
        };
        tree.push(TreeFrame {
            name,
            span,
            basis: frame.basis.map(UnitVectorId),
            rotation: frame.rotation.map(|r| TreeRotation {
                parent: FrameId(r.parent),
                axis: UnitVectorId(r.axis),
                axis_index: r.axis_index,
                spec: r.spec,
            }),
        });
    }
    for spec in specs {
        if tree.frame(&spec.name.text).is_none() {
            tree.broken.insert(spec.name.text.clone());
        }
    }
    tree
}

/// What a fault's diagnostic reads its names from.
struct Reading<'r, 's> {
    reference: &'r Ident,
    specs: &'r [FrameSpec<'s>],
    validation: &'r Validation<'r, Span>,
}

impl Reading<'_, '_> {
    fn diagnostic(&self, fault: &Fault<'_, Span>, suggestions: &mut usize) -> Diagnostic {
        let specs = self.specs;
        match fault {
            Fault::DuplicateFrame { rotation, first } => {
                let spec = &specs[*rotation];
                let first = first.map_or(self.reference.span, |j| specs[j].name.span);
                Diagnostic::new(
                    ErrorCode::FrameDuplicate,
                    spec.name.span,
                    format!("frame `{}` is defined twice", spec.name.text),
                )
                .with_label("defined again here")
                .with_related(first, "first defined here")
                .with_help("give each frame its own name")
            }
            Fault::UnknownParent { rotation } => self.unknown_parent(*rotation, suggestions),
            Fault::Cycle { members } => self.cycle(members),
            Fault::Unreachable { rotation, chain } => self.unreachable(*rotation, chain),
            Fault::UnitVectorReused { name, first, .. } => reused(name, *first),
            Fault::AxisNotInParent { rotation, parent } => {
                self.axis_not_in_parent(&specs[*rotation], *parent)
            }
            Fault::AxisMoved {
                rotation,
                axis_index,
            } => axis_moved(&specs[*rotation], *axis_index),
        }
    }

    /// Suggestions cost a scan of every name: only the first few errors get
    /// one, so that a huge broken input stays fast.
    fn unknown_parent(&self, rotation: usize, suggestions: &mut usize) -> Diagnostic {
        let wanted = self.specs[rotation].parent;
        // A name defined twice is offered twice: the closest is the same.
        let names = std::iter::once(self.reference.text.as_str())
            .chain(self.specs.iter().map(|s| s.name.text.as_str()));
        Diagnostic::new(
            ErrorCode::UnknownName,
            wanted.span,
            format!("unknown frame `{}`", wanted.text),
        )
        .with_label("no frame has this name")
        .with_optional_help(if *suggestions > 0 {
            *suggestions -= 1;
            closest_name(&wanted.text, names).map(|n| format!("did you mean `{n}`?"))
        } else {
            None
        })
    }

    fn cycle(&self, members: &[usize]) -> Diagnostic {
        let specs = self.specs;
        let first = members
            .iter()
            .copied()
            .min_by_key(|&m| specs[m].name.span.start)
            .expect("a loop has members");
        let start = members.iter().position(|&m| m == first).unwrap_or(0);
        let mut names: Vec<&str> = members[start..]
            .iter()
            .chain(&members[..start])
            .map(|&m| specs[m].name.text.as_str())
            .collect();
        names.push(specs[first].name.text.as_str());
        let mut diagnostic = Diagnostic::new(
            ErrorCode::RotationCycle,
            specs[first].name.span,
            format!(
                "frames rotate from each other in a loop: {}",
                names.join(" → ")
            ),
        )
        .with_label("this frame is rotated from itself, through the loop")
        .with_help(
            "one frame of the chain must rotate from the referential or from a frame that does",
        );
        for &member in members {
            diagnostic = diagnostic.with_related(
                specs[member].parent.span,
                format!("`{}` rotates from here", specs[member].name.text),
            );
        }
        diagnostic
    }

    fn unreachable(&self, rotation: usize, chain: &[usize]) -> Diagnostic {
        let specs = self.specs;
        let chain: Vec<&str> = chain.iter().map(|&i| specs[i].name.text.as_str()).collect();
        let reference = &self.reference.text;
        Diagnostic::new(
            ErrorCode::FrameUnreachable,
            specs[rotation].name.span,
            format!(
                "frame `{}` never reaches the referential `{reference}`",
                specs[rotation].name.text
            ),
        )
        .with_label(format!("its parent chain {} loops", chain.join(" → ")))
        .with_help(format!(
            "rotate it, or a frame up its chain, from `{reference}`"
        ))
    }

    fn axis_not_in_parent(&self, spec: &FrameSpec<'_>, parent: usize) -> Diagnostic {
        let v = self.validation;
        let names: Vec<&str> = v.frames[parent]
            .basis
            .iter()
            .map(|&b| v.unit_vectors[b].name.text)
            .collect();
        Diagnostic::new(
            ErrorCode::AxisNotInParent,
            spec.axis.span,
            format!(
                "the axis `{}` is not a unit vector of frame `{}`",
                spec.axis.text, spec.parent.text
            ),
        )
        .with_label("not in the parent frame")
        .with_related(
            spec.parent.span,
            format!(
                "the unit vectors of `{}` are ({})",
                spec.parent.text,
                names.join(", ")
            ),
        )
        .with_help(format!("rotate about one of {}", names.join(", ")))
    }
}

fn axis_moved(spec: &FrameSpec<'_>, axis_index: usize) -> Diagnostic {
    let written = spec.basis.iter().find(|b| b.text == spec.axis.text);
    let mut others = spec
        .basis
        .iter()
        .filter(|b| b.text != spec.axis.text)
        .map(|b| b.text.as_str());
    let mut slots = ["…"; 3];
    slots[axis_index] = spec.axis.text.as_str();
    for (k, slot) in slots.iter_mut().enumerate() {
        if k != axis_index {
            *slot = others.next().unwrap_or("…");
        }
    }
    Diagnostic::new(
        ErrorCode::AxisPosition,
        written.map_or(spec.basis[axis_index].span, |b| b.span),
        format!(
            "the axis `{}` must stay the {} unit vector of the new frame `{}`",
            spec.axis.text,
            ordinal(axis_index),
            spec.name.text
        ),
    )
    .with_label(match written {
        Some(_) => "the axis is not at its position".to_string(),
        None => "the axis is missing from this basis".to_string(),
    })
    .with_related(
        spec.axis.span,
        format!(
            "the {} unit vector of `{}`",
            ordinal(axis_index),
            spec.parent.text
        ),
    )
    .with_help(format!(
        "a rotation keeps its axis in place: write the basis as ({})",
        slots.join(", ")
    ))
}

fn reused(name: &Name<'_, Span>, first: Span) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::UnitVectorReused,
        name.at,
        format!("the unit-vector name `{}` is already used for another vector", name.text),
    )
    .with_label("used again here")
    .with_related(first, "first used here")
    .with_help("only the rotation axis is shared between two frames; give the other unit vectors new names")
}
