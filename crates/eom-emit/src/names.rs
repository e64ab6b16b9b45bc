//! How a name prints, in LaTeX and in Unicode text: the contract of
//! CLI.md's section "How names print".
//!
//! - A Greek letter's name (`psi`, `theta`, `Omega`: the 24 lower-case
//!   letters and the upper-case ones whose shape differs from Latin) prints
//!   as the letter: `\psi`, ψ.
//! - A trailing run of digits, or what follows the first `_`, prints as a
//!   subscript: `z1` → `z_1` / z₁, `F_u` → `F_{u}` / F_u, `omega_psi` →
//!   `\omega_{\psi}` / ω_ψ.
//! - Other names of several letters print upright: `\mathrm{fn}`.
//! - Unit vectors print bold with a hat: `\boldsymbol{\hat{z}}_1`, ẑ₁ (a
//!   combining circumflex, U+0302).
//! - Time derivatives print as dots up to three (`\dot{\psi}`, `\ddot{}`,
//!   `\dddot{}`; ψ̇ θ̈ with the combining dots U+0307, U+0308, U+20DB), then
//!   as a derivative with its order: `\psi^{(4)}`, ψ⁽⁴⁾.
//! - Initial values print with a subscript 0: `\theta_0`, `\dot{\phi}_0`,
//!   θ₀, φ̇₀.
//! - Numbers: integers as they are, fractions as `\frac{1}{2}` and 1/2.

use eom_cas::{Rational, Symbol};
use num_traits::Signed;

/// A Greek letter as the two notations print it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GreekLetter {
    /// The LaTeX command, `\psi`.
    pub latex: &'static str,
    /// The Unicode letter, `ψ`.
    pub text: &'static str,
}

/// Name, LaTeX, Unicode: the 24 lower-case letters, then the upper-case
/// letters that do not look like a Latin capital.
const GREEK_LETTERS: &[(&str, &str, &str)] = &[
    ("alpha", "\\alpha", "α"),
    ("beta", "\\beta", "β"),
    ("gamma", "\\gamma", "γ"),
    ("delta", "\\delta", "δ"),
    ("epsilon", "\\epsilon", "ε"),
    ("zeta", "\\zeta", "ζ"),
    ("eta", "\\eta", "η"),
    ("theta", "\\theta", "θ"),
    ("iota", "\\iota", "ι"),
    ("kappa", "\\kappa", "κ"),
    ("lambda", "\\lambda", "λ"),
    ("mu", "\\mu", "μ"),
    ("nu", "\\nu", "ν"),
    ("xi", "\\xi", "ξ"),
    // LaTeX has no \omicron: the letter is drawn as a Latin o.
    ("omicron", "o", "ο"),
    ("pi", "\\pi", "π"),
    ("rho", "\\rho", "ρ"),
    ("sigma", "\\sigma", "σ"),
    ("tau", "\\tau", "τ"),
    ("upsilon", "\\upsilon", "υ"),
    ("phi", "\\phi", "φ"),
    ("chi", "\\chi", "χ"),
    ("psi", "\\psi", "ψ"),
    ("omega", "\\omega", "ω"),
    ("Gamma", "\\Gamma", "Γ"),
    ("Delta", "\\Delta", "Δ"),
    ("Theta", "\\Theta", "Θ"),
    ("Lambda", "\\Lambda", "Λ"),
    ("Xi", "\\Xi", "Ξ"),
    ("Pi", "\\Pi", "Π"),
    ("Sigma", "\\Sigma", "Σ"),
    ("Upsilon", "\\Upsilon", "Υ"),
    ("Phi", "\\Phi", "Φ"),
    ("Psi", "\\Psi", "Ψ"),
    ("Omega", "\\Omega", "Ω"),
];

/// The Greek letter a name spells, if it spells one.
pub fn greek_letter(name: &str) -> Option<GreekLetter> {
    GREEK_LETTERS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, latex, text)| GreekLetter { latex, text })
}

/// Where a name's subscript comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subscript<'a> {
    /// No subscript.
    None,
    /// A trailing run of digits: the `1` of `z1`.
    TrailingDigits(&'a str),
    /// What follows the first underscore: the `u` of `F_u`.
    AfterUnderscore(&'a str),
}

/// A name cut into the part printed full size and its subscript.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NameParts<'a> {
    /// The part printed full size: `z` in `z1`, `F` in `F_u`.
    pub base: &'a str,
    /// The subscript.
    pub subscript: Subscript<'a>,
}

/// Cuts a name into base and subscript (`z1` → `z`, `1`; `F_u` → `F`, `u`).
/// A name that would leave an empty base or an empty subscript is all base.
pub fn split_name(name: &str) -> NameParts<'_> {
    if let Some(i) = name.find('_') {
        if i > 0 && i + 1 < name.len() {
            return NameParts {
                base: &name[..i],
                subscript: Subscript::AfterUnderscore(&name[i + 1..]),
            };
        }
    }
    let digits = name.bytes().rev().take_while(u8::is_ascii_digit).count();
    if digits > 0 && digits < name.len() {
        let cut = name.len() - digits;
        return NameParts {
            base: &name[..cut],
            subscript: Subscript::TrailingDigits(&name[cut..]),
        };
    }
    NameParts {
        base: name,
        subscript: Subscript::None,
    }
}

/// Whether the name's base prints upright (`\mathrm{fn}`): several
/// characters that do not spell a Greek letter.
pub fn prints_upright(name: &str) -> bool {
    let base = split_name(name).base;
    base.chars().count() > 1 && greek_letter(base).is_none()
}

/// The LaTeX of a name part: a Greek letter, a single character as it is,
/// or several characters upright.
fn latex_word(word: &str) -> String {
    if let Some(letter) = greek_letter(word) {
        return letter.latex.to_string();
    }
    if word.chars().count() == 1 || word.bytes().all(|b| b.is_ascii_digit()) {
        return latex_escape(word);
    }
    format!("\\mathrm{{{}}}", latex_escape(word))
}

/// Escapes the characters LaTeX treats specially (names are identifiers,
/// so in practice only `_`).
fn latex_escape(word: &str) -> String {
    let mut out = String::with_capacity(word.len());
    for c in word.chars() {
        match c {
            '_' | '&' | '%' | '$' | '#' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            _ => out.push(c),
        }
    }
    out
}

/// The Unicode text of a name part: a Greek letter, or the characters.
fn text_word(word: &str) -> String {
    greek_letter(word)
        .map(|l| l.text.to_string())
        .unwrap_or_else(|| word.to_string())
}

/// The combining marks for one, two and three dots above.
const COMBINING_DOTS: [char; 3] = ['\u{307}', '\u{308}', '\u{20DB}'];

/// The combining circumflex that marks a unit vector in text.
const COMBINING_CIRCUMFLEX: char = '\u{302}';

/// How a name is decorated: its derivative order, whether it is an initial
/// value, whether it is a unit vector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Decoration {
    order: u32,
    initial: bool,
    unit_vector: bool,
}

/// A unit vector's name parts: as [`split_name`], and a name of a Latin
/// letter and more lowercase letters (`xa`, `zb`) is the letter with the
/// rest as its subscript, x̂ₐ, as a textbook writes it, rather than an
/// upright word under one hat.
fn unit_vector_parts(name: &str) -> NameParts<'_> {
    let parts = split_name(name);
    let mut chars = name.chars();
    let latin_then_lowercase = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && name.len() > 1
        && chars.all(|c| c.is_ascii_lowercase());
    if matches!(parts.subscript, Subscript::None)
        && latin_then_lowercase
        && greek_letter(name).is_none()
    {
        return NameParts {
            base: &name[..1],
            subscript: Subscript::AfterUnderscore(&name[1..]),
        };
    }
    parts
}

fn latex_decorated(name: &str, decoration: Decoration) -> String {
    let parts = if decoration.unit_vector {
        unit_vector_parts(name)
    } else {
        split_name(name)
    };
    let base = latex_word(parts.base);
    let mut out = if decoration.unit_vector {
        format!("\\boldsymbol{{\\hat{{{base}}}}}")
    } else {
        match decoration.order {
            1 => format!("\\dot{{{base}}}"),
            2 => format!("\\ddot{{{base}}}"),
            3 => format!("\\dddot{{{base}}}"),
            _ => base,
        }
    };
    let subscript = match (parts.subscript, decoration.initial) {
        (Subscript::None, false) => None,
        (Subscript::None, true) => Some("0".to_string()),
        (Subscript::TrailingDigits(d), false) if d.len() == 1 => Some(d.to_string()),
        (Subscript::TrailingDigits(d), false) => Some(format!("{{{d}}}")),
        (Subscript::TrailingDigits(d), true) => Some(format!("{{{d},0}}")),
        (Subscript::AfterUnderscore(s), false) => Some(format!("{{{}}}", latex_word(s))),
        (Subscript::AfterUnderscore(s), true) => Some(format!("{{{},0}}", latex_word(s))),
    };
    if let Some(s) = subscript {
        out.push('_');
        out.push_str(&s);
    }
    if decoration.order > 3 && !decoration.unit_vector {
        out.push_str(&format!("^{{({})}}", decoration.order));
    }
    out
}

fn text_decorated(name: &str, decoration: Decoration) -> String {
    let parts = if decoration.unit_vector {
        unit_vector_parts(name)
    } else {
        split_name(name)
    };
    let mut out = text_word(parts.base);
    if decoration.unit_vector {
        out.push(COMBINING_CIRCUMFLEX);
    } else if (1..=3).contains(&decoration.order) {
        out.push(COMBINING_DOTS[decoration.order as usize - 1]);
    }
    let mut subscript = match parts.subscript {
        Subscript::None => String::new(),
        Subscript::TrailingDigits(d) => d.to_string(),
        Subscript::AfterUnderscore(s) => text_word(s),
    };
    if decoration.initial {
        if !subscript.is_empty() {
            subscript.push(',');
        }
        subscript.push('0');
    }
    if !subscript.is_empty() {
        // The letters of a unit vector named like `xa` take Unicode's
        // subscript letters (x̂ₐ) where it has them; written subscripts
        // keep `_` (F_u, ê_r), as they always did.
        let letters = decoration.unit_vector
            && matches!(split_name(name).subscript, Subscript::None)
            && !matches!(parts.subscript, Subscript::None);
        let small = if letters {
            unicode_subscript(&subscript).or_else(|| letter_subscript(&subscript))
        } else {
            unicode_subscript(&subscript)
        };
        match small {
            Some(small) => out.push_str(&small),
            None => {
                out.push('_');
                out.push_str(&subscript);
            }
        }
    }
    if decoration.order > 3 && !decoration.unit_vector {
        out.push_str(&format!(
            "⁽{}⁾",
            unicode_superscript(decoration.order as i64)
        ));
    }
    out
}

/// A plain name (a parameter, an unknown) in LaTeX: `\theta`, `F_{u}`,
/// `\mathrm{fn}`.
pub fn latex_name(name: &str) -> String {
    latex_decorated(name, Decoration::default())
}

/// A plain name in Unicode text: θ, F_u, fn.
pub fn text_name(name: &str) -> String {
    text_decorated(name, Decoration::default())
}

/// A unit vector in LaTeX: `\boldsymbol{\hat{u}}`, `\boldsymbol{\hat{z}}_1`.
pub fn latex_unit_vector(name: &str) -> String {
    latex_decorated(
        name,
        Decoration {
            unit_vector: true,
            ..Decoration::default()
        },
    )
}

/// A unit vector in Unicode text: û, ẑ₁ (the letter, then a combining
/// circumflex, then the subscript).
pub fn text_unit_vector(name: &str) -> String {
    text_decorated(
        name,
        Decoration {
            unit_vector: true,
            ..Decoration::default()
        },
    )
}

fn symbol_decoration(symbol: &Symbol) -> Option<(&str, Decoration)> {
    match symbol {
        Symbol::Time | Symbol::Pi => None,
        Symbol::Param(n) | Symbol::Unknown(n) => Some((&**n, Decoration::default())),
        Symbol::Coord { name, order } => Some((
            &**name,
            Decoration {
                order: *order,
                ..Decoration::default()
            },
        )),
        Symbol::Initial { name, order } => Some((
            &**name,
            Decoration {
                order: *order,
                initial: true,
                unit_vector: false,
            },
        )),
    }
}

/// A symbol in LaTeX: `t`, `\pi`, `m`, `\ddot{\theta}`, `\psi^{(4)}`,
/// `\dot{\phi}_0`.
pub fn latex_symbol(symbol: &Symbol) -> String {
    match symbol_decoration(symbol) {
        Some((name, decoration)) => latex_decorated(name, decoration),
        None if *symbol == Symbol::Pi => "\\pi".to_string(),
        None => "t".to_string(),
    }
}

/// A symbol in Unicode text: t, π, m, θ̈, ψ⁽⁴⁾, φ̇₀.
pub fn text_symbol(symbol: &Symbol) -> String {
    match symbol_decoration(symbol) {
        Some((name, decoration)) => text_decorated(name, decoration),
        None if *symbol == Symbol::Pi => "π".to_string(),
        None => "t".to_string(),
    }
}

/// Whether the symbol prints upright in LaTeX (a name of several letters
/// that is not a Greek letter's).
pub fn symbol_prints_upright(symbol: &Symbol) -> bool {
    symbol_decoration(symbol).is_some_and(|(name, _)| prints_upright(name))
}

/// A number in LaTeX: `2`, `\frac{1}{2}`, `-3`.
pub fn latex_number(r: &Rational) -> String {
    let sign = if r.is_negative() { "-" } else { "" };
    let r = r.abs();
    if r.is_integer() {
        format!("{sign}{}", r.numer())
    } else {
        format!("{sign}\\frac{{{}}}{{{}}}", r.numer(), r.denom())
    }
}

/// A number in Unicode text: 2, 1/2, −3 (with the true minus sign).
pub fn text_number(r: &Rational) -> String {
    let sign = if r.is_negative() { "\u{2212}" } else { "" };
    let r = r.abs();
    if r.is_integer() {
        format!("{sign}{}", r.numer())
    } else {
        format!("{sign}{}/{}", r.numer(), r.denom())
    }
}

/// An integer in Unicode superscript characters: ², ⁻¹, ¹⁰.
pub fn unicode_superscript(n: i64) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for d in n.unsigned_abs().to_string().bytes() {
        out.push(DIGITS[(d - b'0') as usize]);
    }
    out
}

/// The string in Unicode subscript characters when every character has
/// one (digits, `,` kept as it is), else `None`: `"1"` → `₁`.
pub fn unicode_subscript(s: &str) -> Option<String> {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    s.chars()
        .map(|c| match c {
            '0'..='9' => Some(DIGITS[c as usize - '0' as usize]),
            ',' => Some(','),
            _ => None,
        })
        .collect()
}

/// `s` in Unicode's subscript letters, when each of its letters has one.
fn letter_subscript(s: &str) -> Option<String> {
    s.chars()
        .map(|c| {
            Some(match c {
                'a' => 'ₐ',
                'e' => 'ₑ',
                'h' => 'ₕ',
                'i' => 'ᵢ',
                'j' => 'ⱼ',
                'k' => 'ₖ',
                'l' => 'ₗ',
                'm' => 'ₘ',
                'n' => 'ₙ',
                'o' => 'ₒ',
                'p' => 'ₚ',
                'r' => 'ᵣ',
                's' => 'ₛ',
                't' => 'ₜ',
                'u' => 'ᵤ',
                'v' => 'ᵥ',
                'x' => 'ₓ',
                _ => return None,
            })
        })
        .collect()
}

/// The number of terminal columns a text takes (a combining mark, such as
/// the dot of ψ̇, takes none).
pub fn display_width(text: &str) -> usize {
    unicode_width::UnicodeWidthStr::width(text)
}
