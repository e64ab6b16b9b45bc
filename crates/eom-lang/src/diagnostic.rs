//! Errors in a model, with stable codes, spans, hints, and two renderings.
//!
//! Every error the language reports is a [`Diagnostic`]: a stable [`ErrorCode`]
//! (the contract tools and tests rely on), a message, a labelled primary span
//! with its line and column, optional secondary labels, and a hint. It
//! implements [`miette::Diagnostic`], and renders either with miette's
//! graphical handler (fixed width, no colour, so output is reproducible) or as
//! one line `file:line:col: error[code]: message`.

use std::fmt;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan};

use crate::source::{LineStarts, SourceFile, Span};

/// Width, in columns, of the graphical rendering.
pub const RENDER_WIDTH: usize = 80;

macro_rules! error_codes {
    ($($variant:ident => $code:literal: $doc:literal,)*) => {
        /// The stable identity of an error class (`eom::...`).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum ErrorCode {
            $(#[doc = $doc] $variant,)*
        }

        impl ErrorCode {
            /// Every code, in declaration order.
            pub const ALL: &'static [ErrorCode] = &[$(ErrorCode::$variant,)*];

            /// The code as printed, e.g. `eom::unknown_name`.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(ErrorCode::$variant => $code,)*
                }
            }
        }
    };
}

error_codes! {
    Syntax => "eom::syntax": "The text does not follow the grammar.",
    NotUtf8 => "eom::not_utf8": "The input is not UTF-8 text.",
    InputTooLarge => "eom::input_too_large": "The input is larger than 8 MiB.",
    NestingTooDeep => "eom::nesting_too_deep": "Brackets or operators nest deeper than 256.",
    NumberOutOfRange => "eom::number_out_of_range": "A number literal has too many digits or too large an exponent.",
    UnknownName => "eom::unknown_name": "A name that is not declared.",
    UnknownFunction => "eom::unknown_function": "A call of something that is neither a function nor a derived quantity.",
    DuplicateName => "eom::duplicate_name": "A name declared twice.",
    KeywordAsName => "eom::keyword_as_name": "A keyword where a name is expected.",
    ReservedName => "eom::reserved_name": "A declaration of `t`, `pi`, `q_0` or `q'_0`.",
    WrongKind => "eom::wrong_kind": "A name of the wrong kind (a point where a value is expected, ...).",
    TypeMismatch => "eom::type_mismatch": "A scalar where a vector is expected, or the reverse.",
    WrongArity => "eom::wrong_arity": "A function called with the wrong number of arguments.",
    ExponentNotConstant => "eom::exponent_not_constant": "An exponent that is not a rational constant.",
    PrimeNotCoordinate => "eom::prime_not_coordinate": "A time derivative (prime) of something that is not a coordinate or a speed.",
    DerivedOutsideCheck => "eom::derived_outside_check": "A derived quantity where it cannot be used (outside `approximate` and `check`, except `omega`, `v` and `r` in loads and speeds).",
    NotAQuantity => "eom::not_a_quantity": "The left side of `approximate` is not a derived quantity.",
    DivisionByZero => "eom::division_by_zero": "A division by a constant that is zero.",
    NoReferential => "eom::no_referential": "The model declares no referential.",
    SecondReferential => "eom::second_referential": "The model declares more than one referential.",
    FrameDuplicate => "eom::frame_duplicate": "A frame defined twice.",
    AxisNotInParent => "eom::axis_not_in_parent": "A rotation axis that is not a unit vector of the parent frame.",
    AxisPosition => "eom::axis_position": "A rotation axis not kept at its position in the new frame.",
    UnitVectorReused => "eom::unit_vector_reused": "A unit-vector name used for two different vectors.",
    FrameUnreachable => "eom::frame_unreachable": "A frame whose parent chain never reaches the referential.",
    RotationCycle => "eom::rotation_cycle": "Frames that rotate from each other in a loop.",
    PointCycle => "eom::point_cycle": "Points defined from each other in a loop.",
    BodyIncomplete => "eom::body_incomplete": "A body without mass, center or inertia.",
    BodyItemTwice => "eom::body_item_twice": "A body that gives its mass, center or inertia twice.",
    NoBody => "eom::no_body": "A model with a referential but no body.",
    SecondBodyOnFrame => "eom::second_body_on_frame": "A second body attached to a frame that already carries one.",
    DuplicateBody => "eom::duplicate_body": "A body or particle name used twice (a particle named like a frame or another particle).",
    BodyListedTwice => "eom::body_listed_twice": "A body named twice in one set of bodies (`T(1, 1)`, `equations of 1, 1 ...`).",
    SpeedCount => "eom::speed_count": "A `speeds` statement that does not define one speed per coordinate.",
    SpeedInSpeeds => "eom::speed_in_speeds": "A speed used in the definition of the speeds.",
    ValueNotConstant => "eom::value_not_constant": "A value in `values` or `initial` that is not a constant expression (it names a parameter or a coordinate, divides by zero, ...).",
    JointNotAllowed => "eom::joint_not_allowed": "A joint the kinematics do not allow (a revolute joint whose frames turn about another axis, a ball joint whose point moves apart).",
    CenterNotFixed => "eom::center_not_fixed": "A mass center that moves in its body.",
    SpeedNotLinear => "eom::speed_not_linear": "A speed whose definition is not linear in the coordinates' rates.",
    SpeedsSingular => "eom::speeds_singular": "Speeds from which the coordinates' rates cannot be solved (det W = 0 for every configuration).",
    ConstraintNotLinear => "eom::constraint_not_linear": "A constraint with rates that is not linear in them (or that has accelerations).",
    ConstraintRedundant => "eom::constraint_redundant": "A constraint that the constraints before it imply.",
    ConstraintContradictory => "eom::constraint_contradictory": "A constraint that contradicts the constraints before it, or that no configuration satisfies.",
    DependentNotEliminable => "eom::dependent_not_eliminable": "A `dependent` name that the constraints cannot eliminate.",
    NotAMotion => "eom::not_a_motion": "A `linearize` nominal motion that is not a motion of the system (an equation fails, whatever the nominal's constants).",
    NominalIncomplete => "eom::nominal_incomplete": "A `linearize` that leaves out a coordinate the equations depend on (a coordinate left out must be cyclic).",
    NotDerivedYet => "eom::not_derived_yet": "A model that checks, with a version-2 feature the derivation does not handle yet.",
    BodyOnReferential => "eom::body_on_referential": "A body attached to the referential.",
    InertiaAsymmetric => "eom::inertia_asymmetric": "An inertia matrix that is not symmetric.",
    InertiaFrame => "eom::inertia_frame": "Inertia given in a frame that is neither the body's nor one it rotates from.",
    InertiaNotConstant => "eom::inertia_not_constant": "Inertia given in a frame where it is not constant in the body.",
    Derivation => "eom::derivation": "A model that checks but that the derivation cannot handle (a point fixed in a moving frame, an unsupported approximation, ...).",
    BadUsage => "eom::usage": "A command-line value that is not valid (an unknown name in --set, a negative --t-end, ...).",
    JointFrames => "eom::joint_frames": "A joint between a frame and itself.",
    UnitMismatch => "eom::unit_mismatch": "Quantities of different dimensions combined, or a slot given the wrong dimension.",
    UnitsMissing => "eom::units_missing": "A declaration without a unit while others have one.",
    UnknownUnit => "eom::unknown_unit": "A unit other than kg, m, s, N and rad.",
    DuplicateStatement => "eom::duplicate_statement": "A statement that may appear once appears twice.",
    DuplicateValue => "eom::duplicate_value": "A name given two values in `values` or `initial`.",
    WrongValueTarget => "eom::wrong_value_target": "A `values` entry for a non-parameter, or an `initial` entry for a non-coordinate.",
    ImplausibleInertia => "eom::implausible_inertia": "A warning: with the model's `values`, an inertia no real body has (a negative central moment, or central moments breaking the triangle inequality).",
}

impl ErrorCode {
    /// Whether this code is a warning: reported, but the model is used.
    pub fn is_warning(self) -> bool {
        matches!(self, ErrorCode::ImplausibleInertia)
    }
}

impl fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One error in a model.
#[derive(Clone, Debug)]
pub struct Diagnostic {
    /// The error class.
    pub code: ErrorCode,
    /// What is wrong, in one sentence.
    pub message: String,
    /// Where it is (byte range).
    pub span: Span,
    /// The text shown under the span.
    pub label: String,
    /// Other places that explain the error (the first declaration of a
    /// duplicate, the other side of a sum, ...).
    pub related: Vec<(Span, String)>,
    /// How to fix it, where a hint exists.
    pub help: Option<String>,
    /// Line of `span.start`, from 1.
    pub line: usize,
    /// Column of `span.start`, from 1, in characters.
    pub column: usize,
    source: Option<SourceFile>,
}

impl Diagnostic {
    /// A diagnostic not yet attached to its source (line and column are 0
    /// until [`Diagnostic::attach`]).
    pub fn new(code: ErrorCode, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            message: message.into(),
            span,
            label: String::new(),
            related: Vec::new(),
            help: None,
            line: 0,
            column: 0,
            source: None,
        }
    }

    /// Sets the label under the primary span.
    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    /// Sets the hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Sets the hint when there is one.
    pub fn with_optional_help(mut self, help: Option<String>) -> Diagnostic {
        self.help = help;
        self
    }

    /// Adds a secondary label.
    pub fn with_related(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.related.push((span, label.into()));
        self
    }

    /// Attaches the source text and computes line and column.
    pub fn attach(self, source: &SourceFile) -> Diagnostic {
        self.attach_with(source, &LineStarts::new(source.text()))
    }

    fn attach_with(mut self, source: &SourceFile, lines: &LineStarts) -> Diagnostic {
        let position = lines.line_column(source.text(), self.span.start);
        self.line = position.line;
        self.column = position.column;
        self.source = Some(source.clone());
        self
    }

    /// The source this diagnostic points into, once attached.
    pub fn source(&self) -> Option<&SourceFile> {
        self.source.as_ref()
    }

    /// `file:line:col: error[code]: message`.
    pub fn one_line(&self) -> String {
        let name = self.source.as_ref().map_or("<model>", |s| s.name());
        let kind = if self.code.is_warning() {
            "warning"
        } else {
            "error"
        };
        format!(
            "{}:{}:{}: {kind}[{}]: {}",
            name, self.line, self.column, self.code, self.message
        )
    }

    /// The graphical rendering: the line with the span underlined, the
    /// labels, and the hint, without colour and at [`RENDER_WIDTH`] columns.
    pub fn render(&self) -> String {
        let handler = GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
            .with_width(RENDER_WIDTH)
            .with_links(false);
        let mut out = String::new();
        if handler.render_report(&mut out, self).is_err() {
            // Rendering into a String cannot fail on I/O; fall back anyway.
            out = self.one_line();
        }
        out
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Diagnostic {}

impl miette::Diagnostic for Diagnostic {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code.as_str()))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(if self.code.is_warning() {
            miette::Severity::Warning
        } else {
            miette::Severity::Error
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h.as_str()) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.source.as_ref().map(SourceFile::miette_source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let label = |span: Span, text: &str, primary: bool| {
            let text = (!text.is_empty()).then(|| text.to_string());
            if primary {
                LabeledSpan::new_primary_with_span(text, (span.start, span.len()))
            } else {
                LabeledSpan::new_with_span(text, (span.start, span.len()))
            }
        };
        let primary = std::iter::once(label(self.span, &self.label, true));
        let related = self.related.iter().map(move |(s, t)| label(*s, t, false));
        Some(Box::new(primary.chain(related)))
    }
}

/// The errors of one model, ordered by position.
#[derive(Clone, Debug)]
pub struct Diagnostics {
    items: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Attaches `items` to `source` and sorts them by position.
    pub fn new(source: &SourceFile, items: Vec<Diagnostic>) -> Diagnostics {
        // One index for all: a model may have thousands of errors.
        let lines = LineStarts::new(source.text());
        let mut items: Vec<Diagnostic> = items
            .into_iter()
            .map(|d| d.attach_with(source, &lines))
            .collect();
        items.sort_by_key(|d| (d.span.start, d.span.end));
        Diagnostics { items }
    }

    /// A single error.
    pub fn single(source: &SourceFile, item: Diagnostic) -> Diagnostics {
        Diagnostics::new(source, vec![item])
    }

    /// The errors, first in the text first.
    pub fn items(&self) -> &[Diagnostic] {
        &self.items
    }

    /// The first error in the text.
    pub fn first(&self) -> Option<&Diagnostic> {
        self.items.first()
    }

    /// How many errors.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether there is no error (never the case for a returned `Err`).
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The codes, in order.
    pub fn codes(&self) -> Vec<ErrorCode> {
        self.items.iter().map(|d| d.code).collect()
    }

    /// Every error rendered graphically, separated by blank lines.
    pub fn render(&self) -> String {
        self.items
            .iter()
            .map(Diagnostic::render)
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Every error in the one-line form, one per line.
    pub fn one_line(&self) -> String {
        let mut out = String::new();
        for item in &self.items {
            out.push_str(&item.one_line());
            out.push('\n');
        }
        out
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.one_line().trim_end())
    }
}

impl std::error::Error for Diagnostics {}

impl IntoIterator for Diagnostics {
    type Item = Diagnostic;
    type IntoIter = std::vec::IntoIter<Diagnostic>;

    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter()
    }
}

/// How many "did you mean" hints one check computes: each scans every
/// declared name, so a huge broken input gets hints on its first errors only.
pub const SUGGESTION_BUDGET: usize = 64;

/// The name nearest to `wanted` among `candidates`, if it is near enough to be
/// a plausible typo.
pub fn closest_name<'a>(
    wanted: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = match wanted.chars().count() {
        0..=1 => return None,
        2..=4 => 1,
        _ => 2,
    };
    candidates
        .into_iter()
        .filter(|c| *c != wanted)
        .map(|c| (edit_distance(wanted, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, c)| (*d, c.len(), c.to_string()))
        .map(|(_, c)| c)
}

/// Levenshtein distance, with a swap of adjacent characters counting as one.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a.len().abs_diff(b.len()) > 3 {
        return a.len().abs_diff(b.len());
    }
    let mut table = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in table.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in table[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (table[i - 1][j] + 1)
                .min(table[i][j - 1] + 1)
                .min(table[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(table[i - 2][j - 2] + 1);
            }
            table[i][j] = best;
        }
    }
    table[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_find_the_declared_name() {
        let names = ["theta", "phi", "psi", "m"];
        assert_eq!(closest_name("thetta", names), Some("theta"));
        assert_eq!(closest_name("pis", names), Some("psi"));
        assert_eq!(closest_name("q", names), None);
        assert_eq!(closest_name("omega", names), None);
    }

    #[test]
    fn codes_are_distinct() {
        let mut seen = std::collections::HashSet::new();
        for code in ErrorCode::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
            assert!(code.as_str().starts_with("eom::"));
        }
    }
}
