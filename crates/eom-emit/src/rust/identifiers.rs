//! Rust identifiers for the model's names, and the namespaces that keep
//! them apart.
//!
//! A model name is `[A-Za-z][A-Za-z0-9_]*`, so it is already a Rust
//! identifier unless it is a keyword (`fn`, `self`, `type`, `loop`): those
//! get a trailing `_`. Case is kept (`A` stays `A`, the generated items
//! allow `non_snake_case`), so `a` and `A` are two fields. Every identifier
//! the generated code introduces goes through a [`Namespace`], which hands
//! out a name once and suffixes a taken one (`sin_N` for sin N, then
//! `sin_N_2` for a coordinate itself named `sin_N`); each namespace starts
//! with the names the generated code uses itself (`p`, `q`, `Params`,
//! `accelerations`, `None`…), so a model name can never shadow them, never
//! turn a `let` into a pattern match against a constant, and never inject
//! code: only identifier characters survive.
//!
//! What a name says comes from `eom_tape::stems`, which the tapes use too
//! (a derived constant is named after its value, `C_over_A`, by the
//! program that creates it; a parameter after its symbol, `phi_dot_0`):
//! a stem is a name, not yet an identifier, and this module is what makes
//! it a Rust one, so the tapes never depend on the printer.

use std::collections::BTreeSet;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use syn::LitFloat;

/// Rust's keywords in every edition, strict, reserved and weak.
pub const KEYWORDS: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "gen",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "macro",
    "override",
    "priv",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "try",
    "union",
    "macro_rules",
    "raw",
    "safe",
];

/// Names of the prelude and of primitive types that a local must not
/// take (a `let None = …` is a pattern, not a binding).
pub const PRELUDE: &[&str] = &[
    "None",
    "Some",
    "Ok",
    "Err",
    "Option",
    "Result",
    "Vec",
    "String",
    "Box",
    "Default",
    "Clone",
    "Copy",
    "Send",
    "Sync",
    "Sized",
    "Drop",
    "Fn",
    "FnMut",
    "FnOnce",
    "Iterator",
    "Into",
    "From",
    "ToString",
    "Eq",
    "PartialEq",
    "Ord",
    "PartialOrd",
    "f64",
    "f32",
    "usize",
    "bool",
    "str",
    "core",
    "std",
    "alloc",
    "libm",
];

/// The items every generated module defines.
pub const MODULE_ITEMS: &[&str] = &[
    "N",
    "COORDINATES",
    "PARAMETERS",
    "REACTIONS",
    "FIRST_INTEGRALS",
    "SINGULAR_FACTORS",
    "SINGULAR_TOLERANCE",
    "NOT_POSITIVE_DEFINITE",
    "NOT_FINITE",
    "INITIAL_STATE",
    "Parameters",
    "Params",
    "Singular",
    "Energy",
    "mass_matrix",
    "forcing",
    "determinant",
    "accelerations",
    "rhs",
    "reactions",
    "first_integrals",
    "energy",
];

/// A model name as a Rust identifier: keywords get a trailing `_`, and
/// anything but `[A-Za-z0-9_]` (which a checked model never has) becomes
/// `_`; a leading digit gets an `n` in front.
pub fn escape(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'n');
    }
    if out.chars().all(|c| c == '_') {
        out.insert(0, 'x');
    }
    if KEYWORDS.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

/// A set of identifiers in one Rust namespace.
#[derive(Clone, Debug, Default)]
pub struct Namespace {
    taken: BTreeSet<String>,
}

impl Namespace {
    /// A namespace where the given names are already taken.
    pub fn with_reserved<'a>(reserved: impl IntoIterator<Item = &'a str>) -> Namespace {
        Namespace {
            taken: reserved.into_iter().map(str::to_string).collect(),
        }
    }

    /// A namespace for the locals of a generated function: the prelude,
    /// the module's items and the given argument names are taken.
    pub fn for_locals(arguments: &[&str]) -> Namespace {
        Namespace::with_reserved(PRELUDE.iter().chain(MODULE_ITEMS).chain(arguments).copied())
    }

    /// `wanted` escaped, or with the first free suffix `_2`, `_3`, ….
    pub fn claim(&mut self, wanted: &str) -> String {
        let base = escape(wanted);
        let mut candidate = base.clone();
        let mut k = 2;
        while self.taken.contains(&candidate) {
            candidate = format!("{base}_{k}");
            k += 1;
        }
        self.taken.insert(candidate.clone());
        candidate
    }

    /// Whether a name is taken.
    pub fn is_taken(&self, name: &str) -> bool {
        self.taken.contains(name)
    }
}

/// `"text"` as a Rust string literal, for the header's `//` comment (in
/// the code, strings are [`syn::LitStr`] tokens).
pub fn string_literal(text: &str) -> String {
    format!("{text:?}")
}

/// A name as an identifier token. Every name the printer writes went
/// through [`escape`] (by a [`Namespace`]) or is the printer's own, so it is
/// one: anything else is the printer's bug.
pub fn ident(name: &str) -> Ident {
    syn::parse_str(name).unwrap_or_else(|_| panic!("`{name}` is not an identifier"))
}

/// A count or an index as an unsuffixed literal (`3`, not `3usize`).
pub fn usize_literal(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// A rational as an f64 literal of Rust: `2.0`, `0.5`, `1e-10`.
pub fn float_literal(r: &eom_cas::Rational) -> TokenStream {
    float_tokens(eom_cas::rational_to_f64(r))
}

/// An f64 as tokens that read back to the same value: a literal (negated
/// below zero, as Rust has no negative literal), or `f64::NAN` and the
/// infinities' constants.
pub fn float_tokens(x: f64) -> TokenStream {
    if x.is_nan() {
        return quote!(f64::NAN);
    }
    if x.is_infinite() {
        return if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
    }
    let literal = LitFloat::new(&float_text(x.abs()), Span::call_site());
    if x.is_sign_negative() {
        quote!(-#literal)
    } else {
        quote!(#literal)
    }
}

/// An f64 as a method's receiver: `2.0_f64` (the suffix gives the method
/// its type), `(-2.0_f64)` (a negation binds looser than a method call).
pub fn float_receiver(x: f64) -> TokenStream {
    if !x.is_finite() {
        return float_tokens(x);
    }
    let literal = LitFloat::new(&format!("{}_f64", float_text(x.abs())), Span::call_site());
    if x.is_sign_negative() {
        quote!((-#literal))
    } else {
        quote!(#literal)
    }
}

/// An f64 as a Rust literal's text that reads back to the same value.
pub fn float_text(x: f64) -> String {
    if x.is_nan() {
        return "f64::NAN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into();
    }
    let text = format!("{x:?}");
    if text.contains(['.', 'e']) {
        text
    } else {
        format!("{text}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_are_escaped_and_claims_are_unique() {
        assert_eq!(escape("fn"), "fn_");
        assert_eq!(escape("self"), "self_");
        assert_eq!(escape("theta"), "theta");
        let mut ns = Namespace::for_locals(&["p", "q"]);
        assert_eq!(ns.claim("sin_N"), "sin_N");
        assert_eq!(ns.claim("sin_N"), "sin_N_2");
        assert_eq!(ns.claim("p"), "p_2");
        assert_eq!(ns.claim("None"), "None_2");
        assert_eq!(ns.claim("a"), "a");
        assert_eq!(ns.claim("A"), "A");
    }

    #[test]
    fn float_literals_read_back() {
        for x in [2.0, 0.5, 1e-10, 1.0 / 3.0, 9.81, 1e300, -4.0] {
            assert_eq!(float_text(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(float_text(2.0), "2.0");
        assert_eq!(float_tokens(-0.5).to_string(), "- 0.5");
        assert_eq!(float_receiver(-0.5).to_string(), "(- 0.5_f64)");
        assert_eq!(float_tokens(1e-10).to_string(), "1e-10");
    }
}
