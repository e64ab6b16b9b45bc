//! The derivation as LaTeX in the exam's notation: [`latex_document`].
//!
//! The document is a fragment to put in the body of a LaTeX document with
//! `amsmath` (sections are `\section*`, `\subsection*`), and every formula
//! in it renders with KaTeX: each displayed formula is one `\[ … \]`, an
//! `aligned` environment when it is too wide for a page; inline formulas are `\( … \)`; final results are
//! `\boxed{}`, numbered `\quad (2)` as the exam numbers them; screws are
//! `\begin{Bmatrix} R \\ M \end{Bmatrix}_O`, matrices
//! `\begin{bmatrix} … \end{bmatrix}_{b}` on their basis; a first integral
//! is `… = Cst`, the exam's spelling.
//!
//! A KaTeX without `\dddot` (Debian bookworm's) needs
//! [`crate::KATEX_COMPATIBILITY_MACROS`]; a document that uses `\dddot` says
//! so in a comment at its top.

use eom_cas::present::Shape;
use eom_mech::{Derivation, SystemDerivation};
use num_traits::One;

use crate::document::{Block, Formula, Inline, Outline, ScrewDisplay, ScrewRow, ScrewSide};
use crate::formula::{Math, Named, Relation, ScrewKind, VectorForm};
use crate::latex::{
    latex, latex_name, latex_symbol, latex_unit_vector, KATEX_COMPATIBILITY_MACROS,
};
use crate::options::{DocumentOptions, Section};
use crate::{latex_lines, outline, outline_system};

/// The whole derivation (or one section of it) as LaTeX, every vector in
/// the mixed basis the derivation produced.
pub fn latex_document(d: &Derivation, only: Option<Section>) -> String {
    latex_document_with(d, &DocumentOptions::only(only))
}

/// The derivation as LaTeX, with the sections and the basis of `options`.
pub fn latex_document_with(d: &Derivation, options: &DocumentOptions) -> String {
    render(&outline::outline(d, options))
}

/// A system's derivation (several bodies, Kane's method) as LaTeX.
pub fn latex_system_document(d: &SystemDerivation, options: &DocumentOptions) -> String {
    render(&outline_system::system_outline(d, options))
}

fn render(o: &Outline) -> String {
    let mut body = String::new();
    for s in &o.sections {
        let number = s.number;
        body.push_str(&format!("\\section*{{{number}. {}}}\n", s.section.title()));
        for p in &s.parts {
            body.push_str(&format!("\n\\subsection*{{{}}}\n", escape(&p.heading)));
            for (i, b) in p.blocks.iter().enumerate() {
                body.push('\n');
                body.push_str(&block(b, &p.blocks[..i]));
                body.push('\n');
            }
        }
        body.push('\n');
    }
    let mut out = format!(
        "% The derivation of \"{}\" by eom, in the exam's notation (needs amsmath).\n",
        o.title
    );
    if body.contains("\\dddot") {
        for (name, expansion) in KATEX_COMPATIBILITY_MACROS {
            out.push_str(&format!(
                "% For a KaTeX without {name}, define the macro {name} as {expansion}.\n"
            ));
        }
    }
    out.push('\n');
    out.push_str(body.trim_end());
    out.push('\n');
    out
}

/// Escapes the characters LaTeX treats specially in running text.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '_' | '&' | '%' | '$' | '#' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\^{}"),
            '~' => out.push_str("\\~{}"),
            other => out.push(other),
        }
    }
    out
}

/// Running text: quoted model statements (between backquotes) become
/// `\texttt{}`.
fn words(text: &str) -> String {
    text.split('`')
        .enumerate()
        .map(|(i, piece)| {
            if i % 2 == 1 {
                format!("\\texttt{{{}}}", escape(piece))
            } else {
                escape(piece)
            }
        })
        .collect()
}

/// One block of a part; `before` are the part's blocks printed above it.
fn block(b: &Block, before: &[Block]) -> String {
    match b {
        Block::Prose(pieces) => pieces
            .iter()
            .map(|p| match p {
                Inline::Text(t) => words(t),
                Inline::Math(m) => format!("\\({}\\)", math(m)),
            })
            .collect(),
        Block::Formula(f) => format!("\\[ {} \\]", formula(f)),
        Block::Screw(s) => format!("\\[ {} \\]", screw(s, before)),
    }
}

pub(crate) fn formula(f: &Formula) -> String {
    let mut out = match latex_lines::broken(&f.math, &math) {
        Some(rows) => latex_lines::aligned(&rows),
        None => math(&f.math),
    };
    if f.boxed {
        out = format!("\\boxed{{ {out} }}");
    }
    if let Some(k) = f.number {
        out.push_str(&format!(" \\quad ({k})"));
    }
    out
}

/// A screw's row: its value, or its name when the value is too wide for a
/// page and a formula among `before` displays it.
fn side(s: &ScrewSide, before: &[Block]) -> String {
    match (&s.value, &s.name) {
        (Some(value), Some(name)) => {
            let v = math(value);
            if latex_lines::width(&v) > latex_lines::PAGE_WIDTH / 2
                && crate::document::displayed_above(name, value, before)
            {
                math(name)
            } else {
                v
            }
        }
        (Some(x), None) | (None, Some(x)) => math(x),
        (None, None) => "\\boldsymbol{0}".into(),
    }
}

fn screw_matrix(row: &ScrewRow, before: &[Block]) -> String {
    format!(
        "\\begin{{Bmatrix}} {} \\\\ {} \\end{{Bmatrix}}{}",
        side(&row.resultant, before),
        side(&row.moment, before),
        subscript(&row.point)
    )
}

/// `\{{\cal A}\} = {load} + {load} = {total}`.
/// A screw; a row too wide shows a name that a formula among `before`
/// displays (none when `before` is empty).
pub(crate) fn screw(s: &ScrewDisplay, before: &[Block]) -> String {
    let mut out = format!("{} = ", math(&s.name));
    if !s.terms.is_empty() {
        let terms: Vec<String> = s.terms.iter().map(|t| screw_matrix(t, before)).collect();
        out.push_str(&terms.join(" + "));
        out.push_str(" = ");
    }
    out.push_str(&screw_matrix(&s.total, before));
    out
}

/// `_G` for a one-character subscript, `_{G1}` otherwise.
fn subscript(s: &str) -> String {
    if s.chars().count() == 1 {
        format!("_{s}")
    } else {
        format!("_{{{s}}}")
    }
}

/// A frame's name as a subscript part (`1`, `a`, `\mathrm{body}`).
fn frame(name: &str) -> String {
    latex_name(name)
}

fn vector(v: &VectorForm) -> String {
    if v.terms.is_empty() {
        return "\\boldsymbol{0}".into();
    }
    let mut out = String::new();
    for (i, (coefficient, unit)) in v.terms.iter().enumerate() {
        let c = match coefficient {
            Shape::Sum(_) => format!("({})", latex(coefficient)),
            _ => latex(coefficient),
        };
        let c = match c.as_str() {
            "1" => String::new(),
            "-1" => "-".into(),
            _ => c,
        };
        if i > 0 && !c.starts_with('-') {
            out.push('+');
        }
        out.push_str(&c);
        out.push_str(&latex_unit_vector(unit));
    }
    match &v.factor {
        Some(f) => format!("{}({out})", latex(f)),
        None => out,
    }
}

fn screw_letter(kind: ScrewKind) -> char {
    match kind {
        ScrewKind::Kinematic => 'V',
        ScrewKind::Kinetic => 'H',
        ScrewKind::Dynamic => 'D',
        ScrewKind::Action => 'A',
    }
}

fn named(n: &Named) -> String {
    let bold = |letter: &str, point: &str| format!("\\boldsymbol{{{letter}}}{}", subscript(point));
    match n {
        Named::FrameAngularVelocity {
            frame: f,
            referential,
        } => {
            format!(
                "\\boldsymbol{{\\omega}}_{{{}/{}}}",
                frame(f),
                frame(referential)
            )
        }
        Named::AngularVelocity => "\\boldsymbol{\\omega}".into(),
        Named::AngularAcceleration => "\\boldsymbol{\\alpha}".into(),
        Named::Velocity(p) => bold("v", p),
        Named::Acceleration(p) => bold("a", p),
        Named::AngularMomentum(p) => bold("H", p),
        Named::DynamicMoment(p) => bold("D", p),
        Named::ActionMoment(p) => bold("M", p),
        Named::ActionResultant => "\\boldsymbol{R}".into(),
        Named::Inertia(p) => format!("{{\\cal I}}{}", subscript(p)),
        Named::Screw {
            kind: ScrewKind::Action,
            body,
            ..
        } => {
            let b = frame(body);
            format!("\\{{{{\\cal A}}_{{\\bar{{{b}}}\\to {b}}}\\}}")
        }
        Named::Screw {
            kind,
            body,
            referential,
        } => format!(
            "\\{{{{\\cal {}}}_{{{}/{}}}\\}}",
            screw_letter(*kind),
            frame(body),
            frame(referential)
        ),
        Named::KineticEnergy => "T".into(),
        Named::PotentialEnergy => "V".into(),
        Named::Jacobi => "h".into(),
        Named::Lagrangian { script: true } => "\\mathcal{L}".into(),
        Named::Lagrangian { script: false } => "L".into(),
        Named::MassMatrix => "M".into(),
        Named::Forcing => "f".into(),
        Named::Determinant => "\\det M".into(),
        Named::Vector(x) => format!("\\boldsymbol{{{x}}}"),
        Named::Partial { of, speed } => format!(
            "\\frac{{\\partial {}}}{{\\partial {}}}",
            named(of),
            latex_symbol(speed)
        ),
        Named::GeneralizedActive(r) => format!("F_{{{r}}}"),
        Named::GeneralizedInertia(r) => format!("F^*_{{{r}}}"),
        Named::TimeDerivative(of) => format!("\\frac{{d}}{{dt}}{}", named(of)),
        Named::GeneralizedForce(q) => format!("Q_{{{}}}", latex_symbol(q)),
    }
}

pub(crate) fn relation_sign(r: Relation) -> &'static str {
    match r {
        Relation::Equal => "=",
        Relation::Approximately => "\\approx",
        Relation::NotEqual => "\\neq",
        Relation::AtLeast => "\\geq",
        Relation::Greater => ">",
    }
}

/// Whether a formula needs parentheses as an operand of `\cdot`,
/// `\times`, `-` or a juxtaposition.
fn is_compound(m: &Math) -> bool {
    match m {
        Math::Scalar(s) => matches!(s, Shape::Sum(_) | Shape::Neg(_)),
        Math::Vector(v) => {
            v.factor.is_none()
                && (v.terms.len() > 1
                    || v.terms
                        .iter()
                        .any(|(c, _)| !matches!(c, Shape::Number(r) if r.is_one())))
        }
        Math::Sum(_) | Math::Difference(..) => true,
        _ => false,
    }
}

fn parenthesized(inner: String) -> String {
    if inner.contains("\\frac") {
        format!("\\left({inner}\\right)")
    } else {
        format!("({inner})")
    }
}

fn operand(m: &Math) -> String {
    if is_compound(m) {
        parenthesized(math(m))
    } else {
        math(m)
    }
}

fn joined(items: &[Math], separator: &str) -> String {
    items.iter().map(math).collect::<Vec<_>>().join(separator)
}

fn matrix(rows: &[Vec<Shape>], basis: &Option<String>) -> String {
    let rows: Vec<String> = rows
        .iter()
        .map(|r| r.iter().map(latex).collect::<Vec<_>>().join(" & "))
        .collect();
    let basis = basis
        .as_ref()
        .map(|b| format!("_{{{}}}", frame(b)))
        .unwrap_or_default();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}{basis}",
        rows.join(" \\\\ ")
    )
}

fn rotations(bases: &[[String; 3]], steps: &[(Shape, String)]) -> String {
    let basis = |b: &[String; 3]| {
        let units: Vec<String> = b.iter().map(|u| latex_unit_vector(u)).collect();
        format!("({})", units.join(", "))
    };
    let mut out = basis(&bases[0]);
    for ((angle, axis), b) in steps.iter().zip(&bases[1..]) {
        out.push_str(&format!(
            " \\xrightarrow{{{{\\cal R}}_{{{}, {}}}}} {}",
            latex(angle),
            latex_unit_vector(axis),
            basis(b)
        ));
    }
    out
}

fn system(equations: &[Math]) -> String {
    let rows: Vec<String> = equations
        .iter()
        .map(|e| match e {
            Math::Chain(first, rest) => {
                let tail: String = rest
                    .iter()
                    .map(|(r, m)| format!("{} {}", relation_sign(*r), math(m)))
                    .collect::<Vec<_>>()
                    .join(" ");
                format!("{} &{tail}", math(first))
            }
            other => math(other),
        })
        .collect();
    format!(
        "\\begin{{aligned}} {} \\end{{aligned}}",
        rows.join(" \\\\ ")
    )
}

/// The LaTeX of a formula.
pub(crate) fn math(m: &Math) -> String {
    match m {
        Math::Scalar(s) => latex(s),
        Math::Vector(v) => vector(v),
        Math::Name(n) => named(n),
        Math::UnitVector(u) => latex_unit_vector(u),
        Math::Rate(x) => format!("\\frac{{d{}}}{{dt}}", math(x)),
        Math::RateOf(x) => format!("\\frac{{d}}{{dt}}{}", parenthesized(math(x))),
        Math::Dot(a, b) => format!("{}\\cdot {}", operand(a), operand(b)),
        Math::Cross(a, b) => format!("{}\\times {}", operand(a), operand(b)),
        Math::Juxtapose(items) => items.iter().map(operand).collect(),
        Math::Apply(f, x) => format!("{}({})", math(f), math(x)),
        Math::Difference(a, b) => format!("{} - {}", math(a), operand(b)),
        Math::Sum(items) => joined(items, " + "),
        Math::Chain(first, rest) => {
            let mut out = math(first);
            for (r, side) in rest {
                out.push_str(&format!(" {} {}", relation_sign(*r), math(side)));
            }
            out
        }
        Math::Constant => "Cst".into(),
        Math::Matrix { rows, basis } => matrix(rows, basis),
        Math::List(items) => joined(items, ", "),
        Math::Tuple(items) => format!("({})", joined(items, ", ")),
        Math::Facts(items) => joined(items, ", \\quad "),
        Math::Labeled(head, body) => format!("{}: \\quad {}", math(head), math(body)),
        Math::Rotations { bases, steps } => rotations(bases, steps),
        Math::System(items) => system(items),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_text_escapes_specials_and_quotes_statements() {
        assert_eq!(words("load F_1"), "load F\\_1");
        assert_eq!(
            words("with `approximate H(O) = C*phi'*z_1`"),
            "with \\texttt{approximate H(O) = C*phi'*z\\_1}"
        );
    }

    #[test]
    fn a_document_with_a_third_derivative_names_the_fallback_macro() {
        use crate::document::{Part, SectionOutline};
        let jerk = eom_cas::Symbol::coord("phi", 3);
        let outline = Outline {
            title: "jerk".into(),
            sections: vec![SectionOutline {
                section: Section::Solved,
                number: 8,
                parts: vec![Part {
                    heading: "Rates".into(),
                    blocks: vec![Block::formula(Math::symbol(jerk).equals(Math::zero()))],
                }],
            }],
        };
        let document = render(&outline);
        assert!(
            document.contains("\\[ \\dddot{\\phi} = 0 \\]"),
            "{document}"
        );
        let (name, expansion) = KATEX_COMPATIBILITY_MACROS[0];
        assert!(document.starts_with('%'));
        assert!(document.contains(&format!("define the macro {name} as {expansion}")));
    }

    #[test]
    fn a_document_without_one_needs_no_macro() {
        let outline = Outline {
            title: "still".into(),
            sections: Vec::new(),
        };
        assert!(!render(&outline).contains("macro"));
    }

    #[test]
    fn a_long_subscript_is_braced() {
        assert_eq!(subscript("G"), "_G");
        assert_eq!(subscript("G1"), "_{G1}");
    }

    #[test]
    fn a_zero_vector_is_bold() {
        let zero = VectorForm {
            factor: None,
            terms: Vec::new(),
        };
        assert_eq!(vector(&zero), "\\boldsymbol{0}");
    }
}
