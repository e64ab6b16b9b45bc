//! LaTeX in the exam's notation:
//! `(A\sin^2\theta+C\cos^2\theta)\dot{\psi}+C\dot{\phi}\cos\theta`.
//!
//! - Products are juxtaposed (`mgl`); `\cdot` stands between two upright
//!   names and before a number that follows another factor, `\,` between an
//!   upright name and a letter.
//! - Sums and negations are parenthesized inside products and powers.
//! - `\sin\theta` for a single-symbol argument, `\sin(\psi+\phi)` for a
//!   compound one, and also `\sin(\theta)x` when a factor other than a
//!   trigonometric function follows (so that `\sin\theta x` cannot read as
//!   the sine of θx); a power of a trigonometric function is `\sin^2\theta`.
//! - `x^2`, `x^{10}`, `x^{-1}`: braces when the exponent has more than one
//!   character. `\frac{}{}` for quotients, `\sqrt{}` and `\sqrt[n]{}`.
//! - A negative term prints with `-`; this printer never breaks lines
//!   (a display formula too wide for a page is [`crate::latex_lines`]'s).

use eom_cas::present::Shape;

use crate::names;
use crate::reading::{
    flat_factors, is_additive, is_simple_argument, is_trig, split_sign, starts_with_number,
};

pub use crate::names::{latex_name, latex_symbol, latex_unit_vector};

/// Macros that let a KaTeX which lacks `\dddot` (Debian bookworm's KaTeX
/// 0.16.4 among them) render every formula [`latex`] prints; pass each as
/// `katex --macro NAME:EXPANSION`. A LaTeX document with `amsmath`, and a
/// KaTeX that has `\dddot`, need none.
pub const KATEX_COMPATIBILITY_MACROS: &[(&str, &str)] =
    &[("\\dddot", "\\overset{\\cdot\\cdot\\cdot}{#1}")];

/// The LaTeX of a presented expression, in the exam's notation.
pub fn latex(shape: &Shape) -> String {
    signed(shape)
}

/// A shape as it prints after a minus sign: `(a+b)` for a sum.
pub(crate) fn latex_operand(shape: &Shape) -> String {
    operand(shape)
}

/// Factors juxtaposed as in a product.
pub(crate) fn latex_product(factors: &[Shape]) -> String {
    product(factors)
}

/// Any shape, its sign in front: `-mgl\sin\theta`.
fn signed(shape: &Shape) -> String {
    let (negative, magnitude) = split_sign(shape);
    if negative {
        format!("-{}", operand(&magnitude))
    } else {
        unsigned(&magnitude)
    }
}

/// A shape after a minus sign: sums and negations are parenthesized.
fn operand(shape: &Shape) -> String {
    if is_additive(shape) {
        parenthesized(&signed(shape))
    } else {
        unsigned(shape)
    }
}

/// A shape whose sign has already been printed (or that has none).
fn unsigned(shape: &Shape) -> String {
    match shape {
        Shape::Number(r) => names::latex_number(r),
        Shape::Symbol(s) => names::latex_symbol(s),
        Shape::Sum(terms) => sum(terms),
        Shape::Neg(_) => signed(shape),
        Shape::Product(factors) => product(factors),
        Shape::Power(base, exponent) => power(base, *exponent, false),
        Shape::Quotient(n, d) => format!("\\frac{{{}}}{{{}}}", signed(n), signed(d)),
        Shape::Sin(arg) => trig("\\sin", arg, None, false),
        Shape::Cos(arg) => trig("\\cos", arg, None, false),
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
        if negative {
            out.push('-');
            out.push_str(&operand(&magnitude));
        } else {
            if i > 0 {
                out.push('+');
            }
            out.push_str(&unsigned(&magnitude));
        }
    }
    out
}

/// Parentheses, stretched (`\left(`…`\right)`) around a fraction.
fn parenthesized(inner: &str) -> String {
    if inner.contains("\\frac") {
        format!("\\left({inner}\\right)")
    } else {
        format!("({inner})")
    }
}

fn product(factors: &[Shape]) -> String {
    let factors = flat_factors(factors);
    if factors.is_empty() {
        return "1".to_string();
    }
    let mut out = String::new();
    for (i, factor) in factors.iter().enumerate() {
        let next_is_trig = factors.get(i + 1).map_or(true, |n| is_trig(n));
        let piece = factor_piece(factor, !next_is_trig);
        if i > 0 {
            out.push_str(separator(factors[i - 1], factor));
            if ends_with_control_word(&out) && piece.starts_with(|c: char| c.is_ascii_alphabetic())
            {
                out.push(' ');
            }
        }
        out.push_str(&piece);
    }
    out
}

/// One factor of a product; `delimit` asks a trigonometric factor to
/// parenthesize its argument because a non-trigonometric factor follows.
fn factor_piece(factor: &Shape, delimit: bool) -> String {
    match factor {
        f if is_additive(f) => parenthesized(&signed(f)),
        Shape::Sin(arg) => trig("\\sin", arg, None, delimit),
        Shape::Cos(arg) => trig("\\cos", arg, None, delimit),
        Shape::Power(base, exponent) => power(base, *exponent, delimit),
        other => unsigned(other),
    }
}

/// The sign, if any, between two juxtaposed factors.
fn separator(previous: &Shape, next: &Shape) -> &'static str {
    let (upright_before, upright_after) = (is_upright(previous), is_upright(next));
    if starts_with_number(next) || (upright_before && upright_after) {
        "\\cdot"
    } else if (upright_before && is_letter_like(next))
        || (upright_after && is_letter_like(previous))
    {
        "\\,"
    } else {
        ""
    }
}

/// Whether a factor is an upright name (or a power of one).
fn is_upright(shape: &Shape) -> bool {
    match shape {
        Shape::Symbol(s) => names::symbol_prints_upright(s),
        Shape::Power(base, _) => is_upright(base),
        _ => false,
    }
}

/// Whether a factor is a symbol (or a power of one) that prints as letters.
fn is_letter_like(shape: &Shape) -> bool {
    match shape {
        Shape::Symbol(_) => true,
        Shape::Power(base, _) => is_letter_like(base),
        _ => false,
    }
}

/// Whether the text ends in a control word (`\theta`), after which a
/// letter would be read as part of the command's name.
fn ends_with_control_word(printed: &str) -> bool {
    let letters = printed
        .bytes()
        .rev()
        .take_while(u8::is_ascii_alphabetic)
        .count();
    letters > 0 && printed.as_bytes()[..printed.len() - letters].ends_with(b"\\")
}

fn exponent(e: i32) -> String {
    let digits = e.to_string();
    if digits.len() == 1 {
        digits
    } else {
        format!("{{{digits}}}")
    }
}

fn power(base: &Shape, e: i32, delimit: bool) -> String {
    match base {
        Shape::Sin(arg) => trig("\\sin", arg, Some(e), delimit),
        Shape::Cos(arg) => trig("\\cos", arg, Some(e), delimit),
        Shape::Symbol(s) => {
            let symbol = names::latex_symbol(s);
            if symbol.contains('^') {
                format!("({symbol})^{}", exponent(e))
            } else {
                format!("{symbol}^{}", exponent(e))
            }
        }
        Shape::Number(r) if r.is_integer() => {
            format!("{}^{}", names::latex_number(r), exponent(e))
        }
        other => format!("{}^{}", parenthesized(&signed(other)), exponent(e)),
    }
}

fn trig(function: &str, arg: &Shape, power: Option<i32>, delimit: bool) -> String {
    let mut out = function.to_string();
    if let Some(e) = power {
        out.push('^');
        out.push_str(&exponent(e));
    }
    if is_simple_argument(arg) && !delimit {
        let argument = signed(arg);
        if power.is_none() && argument.starts_with(|c: char| c.is_ascii_alphanumeric()) {
            out.push(' ');
        }
        out.push_str(&argument);
    } else {
        out.push_str(&parenthesized(&signed(arg)));
    }
    out
}

fn root(base: &Shape, index: u32) -> String {
    if index == 2 {
        format!("\\sqrt{{{}}}", signed(base))
    } else {
        format!("\\sqrt[{index}]{{{}}}", signed(base))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_control_word_is_found_at_the_end() {
        assert!(ends_with_control_word("m\\theta"));
        assert!(!ends_with_control_word("\\dot{\\psi}"));
        assert!(!ends_with_control_word("mg"));
    }

    #[test]
    fn a_letter_after_a_greek_letter_is_kept_apart() {
        let p = Shape::Product(vec![Shape::coord("theta", 0), Shape::param("l")]);
        assert_eq!(latex(&p), "\\theta l");
    }
}
