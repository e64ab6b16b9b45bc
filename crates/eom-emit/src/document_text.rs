//! The derivation as Unicode text for a terminal: [`text_document`].
//!
//! Sections are numbered and underlined, parts underlined; prose is filled
//! to 80 columns; each formula is indented by two spaces and, when it is
//! wider than 80 columns, broken at its top-level `+` and `−` (see
//! [`crate::wrap`]). Named quantities use the model language's names
//! (`v(G)`, `H(O)`, `ω(b)`), screws the exam's letters (`{𝒱}`).

use std::ops::Range;

use eom_cas::present::Shape;
use eom_mech::checks::{Answers, CheckOutcome};
use eom_mech::{Derivation, SystemDerivation};

use crate::document::{Block, Formula, Inline, Outline, ScrewDisplay, ScrewRow, ScrewSide};
use crate::formula::{Math, Named, Relation, ScrewKind, VectorForm};
use crate::names::display_width;
use crate::names::unicode_subscript;
use crate::options::{DocumentOptions, Section};
use crate::text::{text, text_symbol, text_unit_vector};
use crate::{outline, outline_system};

/// The width the document is laid out for.
const WIDTH: usize = 80;
/// The indent of a displayed formula.
const FORMULA_INDENT: &str = "  ";
/// The indent of a formula's continuation lines.
const CONTINUATION: usize = 6;

/// The whole derivation (or one section of it) as Unicode text, every vector in
/// the mixed basis the derivation produced.
pub fn text_document(d: &Derivation, only: Option<Section>) -> String {
    text_document_with(d, &DocumentOptions::only(only))
}

/// The derivation as Unicode text, with the sections and the basis of `options`.
pub fn text_document_with(d: &Derivation, options: &DocumentOptions) -> String {
    render(&outline::outline(d, options))
}

/// Why each of `checks` (the derivation's) fails, in order, as one line
/// of Unicode text (`None` for a check that holds): the sides' difference
/// presented, "the left side minus the right side is (3/2) g sin θ/L; the
/// left side is 3 times the right", or the reason as the check gave it.
pub fn check_reasons<D: Answers>(d: &D, checks: &[CheckOutcome]) -> Vec<Option<String>> {
    let n = crate::formula::Notation::new(d, crate::Basis::Mixed);
    checks
        .iter()
        .map(|c| match &c.discrepancy {
            Some(x) => Some(x.sentence(&inline(&n.value(&x.difference)))),
            None => c.reason.clone(),
        })
        .collect()
}

/// A system's derivation (several bodies, Kane's method) as Unicode text.
pub fn text_system_document(d: &SystemDerivation, options: &DocumentOptions) -> String {
    render(&outline_system::system_outline(d, options))
}

fn render(o: &Outline) -> String {
    let mut out = String::new();
    if !o.title.is_empty() {
        out.push_str(&underlined(&o.title, '='));
        out.push('\n');
    }
    for s in &o.sections {
        let number = s.number;
        out.push_str(&underlined(
            &format!("{number}. {}", s.section.title()),
            '=',
        ));
        for p in &s.parts {
            out.push('\n');
            out.push_str(&underlined(&p.heading, '-'));
            for (i, b) in p.blocks.iter().enumerate() {
                out.push('\n');
                out.push_str(&block(b, &p.blocks[..i]));
            }
        }
        out.push('\n');
    }
    while out.ends_with("\n\n") {
        out.pop();
    }
    out
}

fn underlined(heading: &str, rule: char) -> String {
    let line = rule.to_string().repeat(display_width(heading));
    format!("{heading}\n{line}\n")
}

/// One block of a part; `before` are the part's blocks printed above it.
fn block(b: &Block, before: &[Block]) -> String {
    let lines = match b {
        Block::Prose(pieces) => fill(&prose(pieces)),
        Block::Formula(f) => formula(f),
        Block::Screw(s) => screw(s, before),
    };
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// The sentence, its inline formulas held together by no-break spaces.
fn prose(pieces: &[Inline]) -> String {
    pieces
        .iter()
        .map(|p| match p {
            Inline::Text(t) => t.clone(),
            Inline::Math(m) => inline(m).replace(' ', NO_BREAK),
        })
        .collect()
}

/// Stands for a space inside an inline formula while prose is filled.
const NO_BREAK: &str = "\u{a0}";

/// Fills words into lines of at most [`WIDTH`] columns.
fn fill(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        if !line.is_empty() && display_width(&line) + 1 + display_width(word) > WIDTH {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    lines.push(line);
    lines
        .into_iter()
        .map(|l| l.replace(NO_BREAK, " "))
        .collect()
}

fn formula(f: &Formula) -> Vec<String> {
    let prefix = match f.number {
        Some(k) => format!("{FORMULA_INDENT}({k})  "),
        None => FORMULA_INDENT.to_string(),
    };
    let lines = match &f.math {
        Math::System(equations) => system(equations),
        Math::Rotations { bases, steps } => rotations(bases, steps),
        Math::Chain(first, rest) if matches!(rest.last(), Some((_, Math::Matrix { .. }))) => {
            matrix_chain(first, rest)
        }
        other => vec![inline(other)],
    };
    let blank = " ".repeat(display_width(&prefix));
    lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let lead = if i == 0 { &prefix } else { &blank };
            wrap_formula(&format!("{lead}{l}"), CONTINUATION.max(lead.len()))
        })
        .collect()
}

/// Equations one per line, aligned on their first relation.
fn system(equations: &[Math]) -> Vec<String> {
    let split: Vec<(String, String)> = equations
        .iter()
        .map(|e| match e {
            Math::Chain(first, rest) => (inline(first), chain_tail(rest)),
            other => (inline(other), String::new()),
        })
        .collect();
    let left = split
        .iter()
        .map(|(l, _)| display_width(l))
        .max()
        .unwrap_or(0);
    split
        .into_iter()
        .map(|(l, r)| format!("{}{l}{r}", " ".repeat(left - display_width(&l))))
        .collect()
}

fn rotations(bases: &[[String; 3]], steps: &[(Shape, String)]) -> Vec<String> {
    let basis = |b: &[String; 3]| {
        inline(&Math::Tuple(
            b.iter().cloned().map(Math::UnitVector).collect(),
        ))
    };
    let arrow =
        |(angle, axis): &(Shape, String)| format!("─{}, {}→", text(angle), text_unit_vector(axis));
    let mut chain = basis(&bases[0]);
    for (step, b) in steps.iter().zip(&bases[1..]) {
        chain.push_str(&format!(" {} {}", arrow(step), basis(b)));
    }
    if display_width(&chain) + FORMULA_INDENT.len() <= WIDTH {
        return vec![chain];
    }
    steps
        .iter()
        .zip(bases.windows(2))
        .map(|(step, pair)| format!("{} {} {}", basis(&pair[0]), arrow(step), basis(&pair[1])))
        .collect()
}

/// `I(O) =` then the matrix, one row a line, or its entries one a line
/// when the rows are too wide.
fn matrix_chain(first: &Math, rest: &[(Relation, Math)]) -> Vec<String> {
    let (init, last) = rest.split_at(rest.len() - 1);
    let Some((relation, Math::Matrix { rows, basis })) = last.first() else {
        return vec![inline(first)];
    };
    let mut head = inline(first);
    head.push_str(&chain_tail(init));
    if let Some(b) = basis {
        head.push_str(&format!(" on the basis of {b}"));
    }
    head.push_str(&format!(" {}", relation_sign(*relation)));
    let mut lines = vec![head];
    lines.extend(matrix_rows(rows).into_iter().map(|r| format!("  {r}")));
    lines
}

fn matrix_rows(rows: &[Vec<Shape>]) -> Vec<String> {
    let cells: Vec<Vec<String>> = rows.iter().map(|r| r.iter().map(text).collect()).collect();
    let columns = cells.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|j| {
            cells
                .iter()
                .filter_map(|r| r.get(j))
                .map(|c| display_width(c))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let total: usize = widths.iter().sum::<usize>() + 3 * columns + 4;
    if total > WIDTH {
        return entries(&cells);
    }
    let last = cells.len().saturating_sub(1);
    cells
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let (open, close) = match (i, cells.len()) {
                (_, 1) => ('[', ']'),
                (0, _) => ('⎡', '⎤'),
                (i, _) if i == last => ('⎣', '⎦'),
                _ => ('⎢', '⎥'),
            };
            let padded: Vec<String> = row
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c}{}", " ".repeat(w - display_width(c))))
                .collect();
            format!("{open} {} {close}", padded.join("   "))
        })
        .collect()
}

/// Row and column of each entry, for a matrix too wide to draw.
fn entries(cells: &[Vec<String>]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, row) in cells.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            if row.len() == 1 {
                out.push(format!("row {}: {c}", i + 1));
            } else {
                out.push(format!("row {}, column {}: {c}", i + 1, j + 1));
            }
        }
    }
    out
}

/// One side of a screw: `name = value` when it fits on a line, else the
/// name alone when a formula above it in the part displays `name = … =
/// value`, else `name = value` all the same, for [`wrap_formula`] to
/// break (`{𝒜}`'s moment is displayed nowhere else).
fn side(s: &ScrewSide, room: usize, before: &[Block]) -> String {
    match (&s.name, &s.value) {
        (Some(name), Some(value)) => {
            let (n, v) = (inline(name), inline(value));
            if display_width(&n) + 3 + display_width(&v) > room
                && crate::document::displayed_above(name, value, before)
            {
                n
            } else {
                format!("{n} = {v}")
            }
        }
        (Some(x), None) | (None, Some(x)) => inline(x),
        (None, None) => "0".to_string(),
    }
}

/// A screw as a brace of its two sides, `head = ⎧ ω = …` over
/// `⎩ v(O) = 0`; `width` is the width the heads are padded to. A side too
/// long for its line continues under the side's first character.
fn screw_lines(head: &str, width: usize, row: &ScrewRow, before: &[Block]) -> Vec<String> {
    let padding = " ".repeat(width - display_width(head));
    let head = format!("{FORMULA_INDENT}{head}{padding} = ");
    let pad = " ".repeat(display_width(&head));
    let indent = display_width(&head) + 2;
    let room = WIDTH.saturating_sub(indent);
    vec![
        wrap_formula(
            &format!("{head}⎧ {}", side(&row.resultant, room, before)),
            indent,
        ),
        wrap_formula(
            &format!("{pad}⎩ {}", side(&row.moment, room, before)),
            indent,
        ),
    ]
}

/// The loads' screws, then their sum, the heads aligned.
fn screw(s: &ScrewDisplay, before: &[Block]) -> Vec<String> {
    let name = format!("{} at {}", inline(&s.name), s.total.point);
    let heads: Vec<String> = s
        .terms
        .iter()
        .map(|t| t.label.clone().unwrap_or_else(|| name.clone()))
        .chain([name.clone()])
        .collect();
    let width = heads.iter().map(|h| display_width(h)).max().unwrap_or(0);
    let rows = s.terms.iter().chain([&s.total]);
    heads
        .iter()
        .zip(rows)
        .flat_map(|(head, row)| screw_lines(head, width, row, before))
        .collect()
}

/// The widest left side kept whole: `T + V = …` breaks on its right.
const WHOLE_LEFT_SIDE: usize = WIDTH / 2;

/// The places a formula may break: before each ` + ` and ` − `, with the
/// depth of parentheses there. A short left side of the first relation at
/// depth 0 stays whole.
fn break_points(line: &str) -> Vec<(usize, usize)> {
    let mut points = Vec::new();
    let mut depth = 0usize;
    let mut relation = None;
    for (i, c) in line.char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth = depth.saturating_sub(1),
            ' ' => {
                let rest = &line[i + 1..];
                let is_relation = ["= ", "≈ ", "≥ ", "≠ "].iter().any(|r| rest.starts_with(r));
                if depth == 0 && is_relation && relation.is_none() {
                    relation = Some(i);
                } else if rest.starts_with("+ ") || rest.starts_with("\u{2212} ") {
                    points.push((i, depth));
                }
            }
            _ => {}
        }
    }
    match relation {
        Some(r) if display_width(line[..r].trim_start()) <= WHOLE_LEFT_SIDE => {
            points.retain(|(p, _)| *p > r)
        }
        _ => {}
    }
    points
}

/// Breaks a formula wider than [`WIDTH`] at its shallowest `+` and `−`
/// first, going inside parentheses only for a piece that is still too
/// wide; continuation lines are indented by `indent`.
fn wrap_formula(line: &str, indent: usize) -> String {
    let points = break_points(line);
    let mut lines = Vec::new();
    split_at_depth(line, 0..line.len(), &points, 0, indent, &mut lines);
    lines.join("\n")
}

fn split_at_depth(
    line: &str,
    range: Range<usize>,
    points: &[(usize, usize)],
    depth: usize,
    indent: usize,
    out: &mut Vec<String>,
) {
    let cuts: Vec<usize> = points
        .iter()
        .filter(|(p, d)| *d == depth && range.contains(p) && *p > range.start)
        .map(|(p, _)| *p)
        .collect();
    if cuts.is_empty() {
        emit(line, range, points, depth, indent, out);
        return;
    }
    let mut current = range.start..range.start;
    for end in cuts.into_iter().chain([range.end]) {
        let candidate = current.start..end;
        let fits = display_width(&printed(line, &candidate, out.is_empty(), indent)) <= WIDTH;
        if current.is_empty() || fits {
            current = candidate;
        } else {
            emit(line, current.clone(), points, depth, indent, out);
            current = current.end..end;
        }
    }
    emit(line, current, points, depth, indent, out);
}

/// A piece of the formula as its line prints it: a continuation line is
/// indented and starts with its operator.
fn printed(line: &str, range: &Range<usize>, first: bool, indent: usize) -> String {
    let piece = &line[range.clone()];
    if first {
        piece.to_string()
    } else {
        format!("{}{}", " ".repeat(indent), piece.trim_start())
    }
}

/// Emits one greedy line, splitting it deeper when it is still too wide.
fn emit(
    line: &str,
    range: Range<usize>,
    points: &[(usize, usize)],
    depth: usize,
    indent: usize,
    out: &mut Vec<String>,
) {
    let text = printed(line, &range, out.is_empty(), indent);
    let deeper = points
        .iter()
        .any(|(p, d)| *d > depth && range.contains(p) && *p > range.start);
    if display_width(&text) > WIDTH && deeper {
        split_at_depth(line, range, points, depth + 1, indent, out);
    } else {
        out.push(text);
    }
}

fn relation_sign(r: Relation) -> &'static str {
    match r {
        Relation::Equal => "=",
        Relation::Approximately => "≈",
        Relation::NotEqual => "≠",
        Relation::AtLeast => "≥",
        Relation::Greater => ">",
    }
}

fn chain_tail(rest: &[(Relation, Math)]) -> String {
    rest.iter()
        .map(|(r, m)| format!(" {} {}", relation_sign(*r), inline(m)))
        .collect()
}

fn vector(v: &VectorForm) -> String {
    let mut out = String::new();
    for (i, (coefficient, unit)) in v.terms.iter().enumerate() {
        let c = text(coefficient);
        let (negative, magnitude) = match c.strip_prefix('\u{2212}') {
            Some(rest) if !matches!(coefficient, Shape::Sum(_)) => (true, rest.to_string()),
            _ => (false, c),
        };
        match (i, negative) {
            (0, true) => out.push('\u{2212}'),
            (_, true) => out.push_str(" \u{2212} "),
            (0, false) => {}
            (_, false) => out.push_str(" + "),
        }
        if magnitude != "1" {
            if matches!(coefficient, Shape::Sum(_)) {
                out.push_str(&format!("({magnitude}) "));
            } else {
                out.push_str(&magnitude);
                out.push(' ');
            }
        }
        out.push_str(&text_unit_vector(unit));
    }
    match (&v.factor, v.terms.is_empty()) {
        (_, true) => "0".to_string(),
        // A bare fraction reads as a factor only in parentheses: (1/2)(…).
        (Some(f @ Shape::Number(r)), false) if !r.is_integer() => format!("({})({out})", text(f)),
        (Some(f), false) => format!("{}({out})", text(f)),
        (None, false) => out,
    }
}

fn named(n: &Named) -> String {
    match n {
        Named::FrameAngularVelocity { frame, .. } => format!("ω({frame})"),
        Named::AngularVelocity => "ω".into(),
        Named::AngularAcceleration => "α".into(),
        Named::Velocity(p) => format!("v({p})"),
        Named::Acceleration(p) => format!("a({p})"),
        Named::AngularMomentum(p) => format!("H({p})"),
        Named::DynamicMoment(p) => format!("D({p})"),
        Named::ActionMoment(p) => format!("M({p})"),
        Named::ActionResultant => "R".into(),
        Named::Inertia(p) => format!("I({p})"),
        Named::Screw { kind, .. } => match kind {
            ScrewKind::Kinematic => "{𝒱}".into(),
            ScrewKind::Kinetic => "{ℋ}".into(),
            ScrewKind::Dynamic => "{𝒟}".into(),
            ScrewKind::Action => "{𝒜}".into(),
        },
        Named::KineticEnergy => "T".into(),
        Named::PotentialEnergy => "V".into(),
        Named::Jacobi => "h".into(),
        Named::Lagrangian { script: true } => "ℒ".into(),
        Named::Lagrangian { script: false } => "L".into(),
        Named::MassMatrix => "M".into(),
        Named::Forcing => "f".into(),
        Named::Determinant => "det M".into(),
        Named::Vector(x) => x.clone(),
        Named::Partial { of, speed } => format!("∂{}/∂{}", named(of), text_symbol(speed)),
        Named::GeneralizedActive(r) => format!("F{}", subscript_digits(*r)),
        Named::GeneralizedInertia(r) => format!("F{}*", subscript_digits(*r)),
        Named::TimeDerivative(of) => format!("d/dt({})", named(of)),
        Named::GeneralizedForce(q) => format!("Q({})", text_symbol(q)),
    }
}

/// Whether a formula needs parentheses as an operand of `·`, `×` or `−`.
fn is_compound(m: &Math) -> bool {
    match m {
        Math::Scalar(s) => matches!(s, Shape::Sum(_) | Shape::Neg(_)),
        Math::Vector(v) => v.factor.is_none() && v.terms.len() > 1,
        Math::Sum(_) | Math::Difference(..) | Math::Rate(_) => true,
        _ => false,
    }
}

fn operand(m: &Math) -> String {
    if is_compound(m) {
        format!("({})", inline(m))
    } else {
        inline(m)
    }
}

/// A formula on one line.
pub(crate) fn inline(m: &Math) -> String {
    match m {
        Math::Scalar(s) => text(s),
        Math::Vector(v) => vector(v),
        Math::Name(n) => named(n),
        Math::UnitVector(u) => text_unit_vector(u),
        Math::Rate(x) => format!("d{}/dt", inline(x)),
        Math::RateOf(x) => format!("d/dt({})", inline(x)),
        Math::Dot(a, b) => format!("{}·{}", operand(a), operand(b)),
        Math::Cross(a, b) => format!("{} × {}", operand(a), operand(b)),
        Math::Juxtapose(items) => items.iter().map(operand).collect::<Vec<_>>().join(" "),
        Math::Apply(f, x) => format!("{}({})", inline(f), inline(x)),
        Math::Difference(a, b) => format!("{} \u{2212} {}", inline(a), operand(b)),
        Math::Sum(items) => items.iter().map(inline).collect::<Vec<_>>().join(" + "),
        Math::Chain(first, rest) => format!("{}{}", inline(first), chain_tail(rest)),
        Math::Constant => "const".into(),
        Math::Matrix { rows, .. } => {
            let rows: Vec<String> = rows
                .iter()
                .map(|r| r.iter().map(text).collect::<Vec<_>>().join(", "))
                .collect();
            format!("[{}]", rows.join("; "))
        }
        Math::List(items) => items.iter().map(inline).collect::<Vec<_>>().join(", "),
        Math::Tuple(items) => format!(
            "({})",
            items.iter().map(inline).collect::<Vec<_>>().join(", ")
        ),
        Math::Facts(items) => items.iter().map(inline).collect::<Vec<_>>().join(",  "),
        Math::Labeled(head, body) => format!("{}: {}", inline(head), inline(body)),
        Math::Rotations { bases, steps } => rotations(bases, steps).join("; "),
        Math::System(items) => items.iter().map(inline).collect::<Vec<_>>().join("; "),
    }
}

/// `12` as `₁₂`.
fn subscript_digits(r: usize) -> String {
    unicode_subscript(&r.to_string()).unwrap_or_else(|| r.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prose_fills_eighty_columns() {
        let words = "word ".repeat(40);
        let lines = fill(&words);
        assert!(lines.len() > 1);
        assert!(lines.iter().all(|l| display_width(l) <= WIDTH));
    }

    #[test]
    fn a_zero_vector_prints_as_zero() {
        let zero = VectorForm {
            factor: None,
            terms: Vec::new(),
        };
        assert_eq!(vector(&zero), "0");
    }

    #[test]
    fn a_unit_coefficient_is_left_out() {
        let v = VectorForm {
            factor: None,
            terms: vec![(Shape::int(1), "u".into()), (Shape::int(-1), "z1".into())],
        };
        assert_eq!(vector(&v), "u\u{302} − z\u{302}₁");
    }
}
