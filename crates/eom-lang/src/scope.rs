//! The names a model declares, and where each was declared.
//!
//! Two namespaces: frames and bodies (a rigid body is named by its frame, a
//! particle by a name that no frame has), and everything else (unit
//! vectors, coordinates, speeds, parameters, unknowns, points, loads).
//! Names are entered in text order so that "declared twice" always points at
//! the later declaration.

use std::cell::Cell;
use std::collections::{HashMap, HashSet};

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode};
use crate::model::{
    BodyId, CoordinateId, FrameId, Model, ParameterId, PointId, SpeedId, Symbol, UnitVectorId,
    UnknownId,
};
use crate::rotations::FrameTree;
use crate::source::Span;
use crate::syntax::Ident;

/// What a name in the symbol namespace stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SymbolKind {
    Coordinate(CoordinateId),
    Speed(SpeedId),
    Parameter(ParameterId),
    Unknown(UnknownId),
    UnitVector(UnitVectorId),
    Point(PointId),
    Force,
    Torque,
}

impl SymbolKind {
    /// "a parameter", "a point", ...
    pub(crate) fn describe(self) -> &'static str {
        match self {
            SymbolKind::Coordinate(_) => "a coordinate",
            SymbolKind::Speed(_) => "a speed",
            SymbolKind::Parameter(_) => "a parameter",
            SymbolKind::Unknown(_) => "an unknown",
            SymbolKind::UnitVector(_) => "a unit vector",
            SymbolKind::Point(_) => "a point",
            SymbolKind::Force => "a force",
            SymbolKind::Torque => "a torque",
        }
    }

    /// Whether it has a value in an expression.
    pub(crate) fn is_value(self) -> bool {
        !matches!(
            self,
            SymbolKind::Point(_) | SymbolKind::Force | SymbolKind::Torque
        )
    }
}

/// Every name of a model, ready for lookups.
pub(crate) struct Scope {
    pub(crate) symbols: HashMap<String, (SymbolKind, Span)>,
    /// Names whose declaration failed a check: lookups of them stay silent,
    /// so that one mistake is reported once.
    pub(crate) silent: HashSet<String>,
    pub(crate) tree: FrameTree,
    pub(crate) coordinates: Vec<Symbol>,
    pub(crate) parameters: Vec<Symbol>,
    pub(crate) unknowns: Vec<Symbol>,
    /// Each speed's name, and its dimension (its definition's), once known.
    pub(crate) speeds: Vec<Symbol>,
    pub(crate) units_given: bool,
    /// Bodies and particles by name, with the frame of a rigid body.
    pub(crate) bodies: HashMap<String, (BodyId, Option<FrameId>)>,
    /// The body attached to each frame that carries one.
    pub(crate) frame_bodies: HashMap<FrameId, BodyId>,
    /// Body names whose declaration failed a check (lookups stay silent).
    pub(crate) broken_bodies: HashSet<String>,
    /// Hints left to compute (see [`crate::diagnostic::SUGGESTION_BUDGET`]).
    pub(crate) suggestions: Cell<usize>,
}

impl Scope {
    /// "did you mean `x`?" for the candidate nearest to `wanted`, while the
    /// budget lasts.
    pub(crate) fn suggest<'a>(
        &self,
        wanted: &str,
        candidates: impl IntoIterator<Item = &'a str>,
    ) -> Option<String> {
        let left = self.suggestions.get();
        if left == 0 {
            return None;
        }
        self.suggestions.set(left - 1);
        closest_name(wanted, candidates).map(|n| format!("did you mean `{n}`?"))
    }

    /// Enters `name`, or reports why it cannot be declared.
    pub(crate) fn declare(&mut self, name: &Ident, kind: SymbolKind) -> Result<(), Diagnostic> {
        if let Some(reason) = self.reserved(&name.text) {
            self.silent.insert(name.text.clone());
            return Err(Diagnostic::new(
                ErrorCode::ReservedName,
                name.span,
                format!("`{}` is reserved and cannot be declared", name.text),
            )
            .with_label(reason)
            .with_help("choose another name"));
        }
        if let Some((first_kind, first)) = self.symbols.get(&name.text) {
            return Err(Diagnostic::new(
                ErrorCode::DuplicateName,
                name.span,
                format!("`{}` is declared twice", name.text),
            )
            .with_label(format!("declared again here as {}", kind.describe()))
            .with_related(
                *first,
                format!("first declared here as {}", first_kind.describe()),
            )
            .with_help("give each thing its own name (names are case-sensitive)"));
        }
        self.symbols.insert(name.text.clone(), (kind, name.span));
        Ok(())
    }

    fn reserved(&self, name: &str) -> Option<&'static str> {
        match name {
            "t" => Some("`t` is time"),
            "pi" => Some("`pi` is the number π"),
            _ => {
                let coordinate = name.strip_suffix("_0")?;
                self.coordinates
                    .iter()
                    .any(|c| c.name == coordinate)
                    .then_some("the initial value of a coordinate")
            }
        }
    }

    /// The frame named `name`; `Err(None)` when the frame is declared but
    /// broken (already reported).
    pub(crate) fn frame(&self, name: &Ident) -> Result<FrameId, Option<Diagnostic>> {
        if let Some(id) = self.tree.frame(&name.text) {
            return Ok(id);
        }
        if self.tree.broken.contains(&name.text) {
            return Err(None);
        }
        let names = self.tree.frames.iter().map(|f| f.name.as_str());
        let mut diagnostic = Diagnostic::new(
            ErrorCode::UnknownName,
            name.span,
            format!("unknown frame `{}`", name.text),
        )
        .with_label("no frame has this name")
        .with_optional_help(self.suggest(&name.text, names));
        if let Some((kind, _)) = self.symbols.get(&name.text) {
            diagnostic.code = ErrorCode::WrongKind;
            diagnostic.message = format!("`{}` is {}, not a frame", name.text, kind.describe());
            diagnostic.label = "a frame is expected here".to_string();
        }
        Err(Some(diagnostic))
    }

    /// The body or particle named `name`; `Err(None)` when it is silently
    /// broken.
    pub(crate) fn body(&self, name: &Ident) -> Result<BodyId, Option<Diagnostic>> {
        if let Some((id, _)) = self.bodies.get(&name.text) {
            return Ok(*id);
        }
        if self.broken_bodies.contains(&name.text) || self.tree.broken.contains(&name.text) {
            return Err(None);
        }
        if let Some(frame) = self.tree.frame(&name.text) {
            let diagnostic = if frame == Model::REFERENTIAL {
                Diagnostic::new(ErrorCode::WrongKind, name.span, format!("`{}` is the referential, not a body", name.text))
                    .with_label("not a body")
                    .with_help("the referential's points are at rest; name a body by its frame, as in `body 1 { ... }`")
            } else {
                Diagnostic::new(
                    ErrorCode::WrongKind,
                    name.span,
                    format!("frame `{}` carries no body", name.text),
                )
                .with_label("not a body")
                .with_help("a body is named by the frame it is attached to, as in `body 1 { ... }`")
            };
            return Err(Some(diagnostic));
        }
        let mut diagnostic = Diagnostic::new(
            ErrorCode::UnknownName,
            name.span,
            format!("unknown body `{}`", name.text),
        )
        .with_label("no body or particle has this name")
        .with_optional_help(self.suggest(&name.text, self.bodies.keys().map(String::as_str)));
        if let Some((kind, _)) = self.symbols.get(&name.text) {
            diagnostic.code = ErrorCode::WrongKind;
            diagnostic.message = format!("`{}` is {}, not a body", name.text, kind.describe());
            diagnostic.label = "a body is expected here".to_string();
            diagnostic.help = Some(
                "a body is named by its frame (`body 1 { ... }`), a particle by its name (`particle B mass m at P`)"
                    .to_string(),
            );
        }
        Err(Some(diagnostic))
    }

    /// The point named `name`; `Err(None)` when it is silently broken.
    pub(crate) fn point(&self, name: &Ident) -> Result<PointId, Option<Diagnostic>> {
        match self.symbols.get(&name.text) {
            Some((SymbolKind::Point(id), _)) => Ok(*id),
            Some((kind, _)) => Err(Some(
                Diagnostic::new(ErrorCode::WrongKind, name.span, format!("`{}` is {}, not a point", name.text, kind.describe()))
                    .with_label("a point is expected here")
                    .with_help("declare points with `point NAME fixed in FRAME` or `point NAME = POINT + VECTOR`"),
            )),
            None if self.silent.contains(&name.text) => Err(None),
            None => {
                let names = self
                    .symbols
                    .iter()
                    .filter(|(_, (k, _))| matches!(k, SymbolKind::Point(_)))
                    .map(|(n, _)| n.as_str());
                Err(Some(
                    Diagnostic::new(ErrorCode::UnknownName, name.span, format!("unknown point `{}`", name.text))
                        .with_label("no point has this name")
                        .with_optional_help(self.suggest(&name.text, names)),
                ))
            }
        }
    }

    /// A hint for an unknown value name: the closest declared value.
    pub(crate) fn suggest_value(&self, name: &str) -> Option<String> {
        let names = self
            .symbols
            .iter()
            .filter(|(_, (k, _))| k.is_value())
            .map(|(n, _)| n.as_str())
            .chain(["t", "pi"]);
        self.suggest(name, names)
    }
}
