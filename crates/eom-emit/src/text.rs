//! Unicode text for a terminal: `(A sin²θ + C cos²θ) ψ̇ + C φ̇ cos θ`.
//!
//! - Factors are separated by a space (`m g l sin θ`), except before an
//!   opening parenthesis (`l(ψ̈ sin θ + …)`); `·` stands between a factor
//!   and a number that follows it.
//! - Terms are joined by ` + ` and ` − ` (the true minus sign, U+2212).
//! - Powers are superscript digits (`ψ̇²`, `x⁻¹`); `sin²θ` for a power of a
//!   trigonometric function; `sin θ` for a single-symbol argument and
//!   `sin(ψ + φ)` for a compound one (or when a non-trigonometric factor
//!   follows).
//! - Quotients are `m g l/(C φ̇₀)`; roots `√x`, `∛x`, `√(a + b)`.
//!
//! [`wrap`] breaks a long formula at its top-level `+` and `−` so that a
//! derivation reads well in 80 columns.

use eom_cas::present::Shape;

use crate::names::{self, display_width, unicode_superscript};
use crate::reading::{
    flat_factors, is_additive, is_simple_argument, is_trig, split_sign, starts_with_number,
};

pub use crate::names::{text_name, text_symbol, text_unit_vector};

/// The minus sign between terms and in front of a negative one.
const MINUS: char = '\u{2212}';

/// The Unicode text of a presented expression.
pub fn text(shape: &Shape) -> String {
    signed(shape)
}

fn signed(shape: &Shape) -> String {
    let (negative, magnitude) = split_sign(shape);
    if negative {
        format!("{MINUS}{}", operand(&magnitude))
    } else {
        unsigned(&magnitude)
    }
}

fn operand(shape: &Shape) -> String {
    if is_additive(shape) {
        format!("({})", signed(shape))
    } else {
        unsigned(shape)
    }
}

fn unsigned(shape: &Shape) -> String {
    match shape {
        Shape::Number(r) => names::text_number(r),
        Shape::Symbol(s) => names::text_symbol(s),
        Shape::Sum(terms) => sum(terms),
        Shape::Neg(_) => signed(shape),
        Shape::Product(factors) => product(factors),
        Shape::Power(base, exponent) => power(base, *exponent, false),
        Shape::Quotient(n, d) => quotient(n, d),
        Shape::Sin(arg) => trig("sin", arg, None, false),
        Shape::Cos(arg) => trig("cos", arg, None, false),
        Shape::Root(base, index) => root(base, *index),
    }
}

fn sum(terms: &[Shape]) -> String {
    if terms.is_empty() {
        return "0".to_string();
    }
    let mut out = String::new();
    for (i, term) in terms.iter().enumerate() {
        let (negative, magnitude) = split_sign(term);
        match (i, negative) {
            (0, true) => out.push(MINUS),
            (0, false) => {}
            (_, true) => out.push_str(" \u{2212} "),
            (_, false) => out.push_str(" + "),
        }
        if negative {
            out.push_str(&operand(&magnitude));
        } else {
            out.push_str(&unsigned(&magnitude));
        }
    }
    out
}

fn product(factors: &[Shape]) -> String {
    let factors = flat_factors(factors);
    if factors.is_empty() {
        return "1".to_string();
    }
    let mut out = String::new();
    for (i, factor) in factors.iter().enumerate() {
        let next_is_trig = factors.get(i + 1).map_or(true, |n| is_trig(n));
        let piece = factor_piece(factor, !next_is_trig, factors.len() > 1);
        if i > 0 {
            if starts_with_number(factor) {
                out.push('·');
            } else if !piece.starts_with('(') {
                out.push(' ');
            }
        }
        out.push_str(&piece);
    }
    out
}

/// One factor of a product. `delimit` asks a trigonometric factor to
/// parenthesize its argument; `among_others` parenthesizes fractions
/// (`(1/2) A θ̇²`, not `1/2 A θ̇²`).
fn factor_piece(factor: &Shape, delimit: bool, among_others: bool) -> String {
    match factor {
        f if is_additive(f) => format!("({})", signed(f)),
        Shape::Sin(arg) => trig("sin", arg, None, delimit),
        Shape::Cos(arg) => trig("cos", arg, None, delimit),
        Shape::Power(base, exponent) => power(base, *exponent, delimit),
        Shape::Number(r) if !r.is_integer() && among_others => {
            format!("({})", names::text_number(r))
        }
        Shape::Quotient(..) if among_others => format!("({})", unsigned(factor)),
        other => unsigned(other),
    }
}

fn power(base: &Shape, e: i32, delimit: bool) -> String {
    let exponent = unicode_superscript(e.into());
    match base {
        Shape::Sin(arg) => trig("sin", arg, Some(e), delimit),
        Shape::Cos(arg) => trig("cos", arg, Some(e), delimit),
        Shape::Symbol(s) => {
            let symbol = names::text_symbol(s);
            if symbol.contains('⁽') {
                format!("({symbol}){exponent}")
            } else {
                format!("{symbol}{exponent}")
            }
        }
        Shape::Number(r) if r.is_integer() => format!("{}{exponent}", names::text_number(r)),
        other => format!("({}){exponent}", signed(other)),
    }
}

fn trig(function: &str, arg: &Shape, power: Option<i32>, delimit: bool) -> String {
    let mut out = function.to_string();
    if let Some(e) = power {
        out.push_str(&unicode_superscript(e.into()));
    }
    if is_simple_argument(arg) && !delimit {
        if power.is_none() {
            out.push(' ');
        }
        out.push_str(&signed(arg));
    } else {
        out.push_str(&format!("({})", signed(arg)));
    }
    out
}

/// Whether a shape prints as one unit that needs no parentheses after `/`
/// or `√`: a symbol, an integer, a power of a symbol, a function.
fn is_atomic(shape: &Shape) -> bool {
    match shape {
        Shape::Symbol(_) | Shape::Sin(_) | Shape::Cos(_) | Shape::Root(..) => true,
        Shape::Number(r) => r.is_integer(),
        Shape::Power(base, _) => matches!(**base, Shape::Symbol(_)),
        _ => false,
    }
}

fn quotient(numerator: &Shape, denominator: &Shape) -> String {
    let top = match numerator {
        n if is_additive(n) => format!("({})", signed(n)),
        Shape::Quotient(..) => format!("({})", unsigned(numerator)),
        Shape::Number(r) if !r.is_integer() => format!("({})", names::text_number(r)),
        other => unsigned(other),
    };
    let bottom = if is_atomic(denominator) {
        unsigned(denominator)
    } else {
        format!("({})", signed(denominator))
    };
    format!("{top}/{bottom}")
}

fn root(base: &Shape, index: u32) -> String {
    let sign = match index {
        2 => "√".to_string(),
        3 => "∛".to_string(),
        4 => "∜".to_string(),
        n => format!("{}√", unicode_superscript(n.into())),
    };
    if matches!(base, Shape::Symbol(_)) || matches!(base, Shape::Number(r) if r.is_integer()) {
        format!("{sign}{}", unsigned(base))
    } else {
        format!("{sign}({})", signed(base))
    }
}

/// Breaks each line of `text` that is wider than `width` columns at its
/// top-level ` + ` and ` − ` (never inside parentheses, brackets or
/// braces), greedily, the operator starting the continuation line, which is
/// indented by `indent` spaces. Widths count columns (combining marks take
/// none); a piece wider than `width` on its own stays whole.
///
/// ```
/// let long = "A θ̈ + (C − A) ψ̇² sin θ cos θ + C ψ̇ φ̇ sin θ − m g l sin θ";
/// assert_eq!(
///     eom_emit::wrap(long, 40, 4),
///     "A θ̈ + (C − A) ψ̇² sin θ cos θ\n    + C ψ̇ φ̇ sin θ − m g l sin θ"
/// );
/// ```
pub fn wrap(text: &str, width: usize, indent: usize) -> String {
    text.split('\n')
        .map(|line| wrap_line(line, width, indent))
        .collect::<Vec<_>>()
        .join("\n")
}

fn wrap_line(line: &str, width: usize, indent: usize) -> String {
    if display_width(line) <= width {
        return line.to_string();
    }
    let pieces = top_level_pieces(line);
    let margin = " ".repeat(indent);
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for (i, piece) in pieces.iter().enumerate() {
        if i == 0 {
            current.push_str(piece);
        } else if display_width(&current) + 1 + display_width(piece) <= width {
            current.push(' ');
            current.push_str(piece);
        } else {
            lines.push(std::mem::take(&mut current));
            current = format!("{margin}{piece}");
        }
    }
    lines.push(current);
    lines.join("\n")
}

/// The line cut before each top-level ` + ` / ` − `; every piece after the
/// first starts with its operator (`+ C ψ̇ φ̇ sin θ`).
fn top_level_pieces(line: &str) -> Vec<&str> {
    let mut pieces = Vec::new();
    let mut depth: i32 = 0;
    let mut start = 0;
    for (i, c) in line.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ' ' if depth == 0 && i > start => {
                let rest = &line[i + 1..];
                let operator = rest.starts_with("+ ") || rest.starts_with("\u{2212} ");
                if operator {
                    pieces.push(&line[start..i]);
                    start = i + 1;
                }
            }
            _ => {}
        }
    }
    pieces.push(&line[start..]);
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_are_cut_only_at_top_level() {
        let pieces = top_level_pieces("a + (b − c) − d");
        assert_eq!(pieces, vec!["a", "+ (b − c)", "− d"]);
    }

    #[test]
    fn a_short_line_is_left_alone() {
        assert_eq!(wrap("a + b", 80, 4), "a + b");
    }
}
