//! Every rule of CLI.md's "How names print", in both notations.

mod common;

use common::{name_cases, unit_vector_cases};
use eom_cas::Rational;
use eom_emit::names::{
    display_width, greek_letter, latex_number, split_name, text_number, Subscript,
};
use eom_emit::{latex_symbol, latex_unit_vector, text_symbol, text_unit_vector};

#[test]
fn every_symbol_prints_by_the_rules() {
    let mut wrong = Vec::new();
    for (symbol, latex, text) in name_cases() {
        let (got_latex, got_text) = (latex_symbol(&symbol), text_symbol(&symbol));
        if got_latex != latex || got_text != text {
            wrong.push(format!(
                "{symbol}: got {got_latex:?} / {got_text:?}, want {latex:?} / {text:?}"
            ));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn unit_vectors_print_bold_with_a_hat() {
    for (name, latex, text) in unit_vector_cases() {
        assert_eq!(latex_unit_vector(name), latex, "{name}");
        assert_eq!(text_unit_vector(name), text, "{name}");
    }
}

#[test]
fn all_twenty_four_lower_case_greek_letters_are_known() {
    let names = [
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi",
        "chi", "psi", "omega",
    ];
    let letters: String = names
        .iter()
        .map(|n| greek_letter(n).unwrap_or_else(|| panic!("{n}")).text)
        .collect();
    assert_eq!(letters, "αβγδεζηθικλμνξοπρστυφχψω");
    for n in names.iter().filter(|n| **n != "omicron") {
        assert_eq!(greek_letter(n).unwrap().latex, format!("\\{n}"));
    }
}

#[test]
fn upper_case_greek_letters_that_differ_from_latin_are_known() {
    let names = [
        "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi", "Omega",
    ];
    let letters: String = names
        .iter()
        .map(|n| greek_letter(n).unwrap().text)
        .collect();
    assert_eq!(letters, "ΓΔΘΛΞΠΣΥΦΨΩ");
    for latin_looking in ["Alpha", "Beta", "Eta", "Rho", "Tau"] {
        assert!(greek_letter(latin_looking).is_none(), "{latin_looking}");
    }
}

#[test]
fn names_split_at_trailing_digits_or_the_first_underscore() {
    assert_eq!(split_name("z1").base, "z");
    assert_eq!(split_name("z1").subscript, Subscript::TrailingDigits("1"));
    assert_eq!(split_name("F_u").subscript, Subscript::AfterUnderscore("u"));
    assert_eq!(
        split_name("a_b_c").subscript,
        Subscript::AfterUnderscore("b_c")
    );
    assert_eq!(split_name("psi").subscript, Subscript::None);
    assert_eq!(split_name("x_").subscript, Subscript::None);
    assert_eq!(split_name("a2b").subscript, Subscript::None);
}

#[test]
fn numbers_print_as_integers_and_fractions() {
    let half = Rational::new(1.into(), 2.into());
    assert_eq!(latex_number(&half), "\\frac{1}{2}");
    assert_eq!(text_number(&half), "1/2");
    let three = Rational::from_integer(3.into());
    assert_eq!(latex_number(&three), "3");
    assert_eq!(text_number(&-three), "\u{2212}3");
}

#[test]
fn combining_marks_take_no_column() {
    assert_eq!(display_width("ψ\u{307}\u{b2} θ\u{308}"), 4);
    assert_eq!(display_width(&text_unit_vector("z1")), 2);
}

/// A unit vector named like `xa` prints as a textbook writes it, the
/// letter with the rest as subscript (issue 18): x̂ₐ, `\hat{x}_{a}`; names
/// with digits, an underscore, a Greek letter or a capital after the first
/// letter keep their form.
#[test]
fn unit_vectors_named_letter_then_letters_take_a_subscript() {
    assert_eq!(text_unit_vector("xa"), "x\u{302}ₐ");
    assert_eq!(latex_unit_vector("xa"), "\\boldsymbol{\\hat{x}}_{a}");
    assert_eq!(
        latex_unit_vector("zab"),
        "\\boldsymbol{\\hat{z}}_{\\mathrm{ab}}"
    );
    assert_eq!(text_unit_vector("z1"), "z\u{302}₁");
    assert_eq!(text_unit_vector("u"), "u\u{302}");
    assert_eq!(latex_unit_vector("x_b"), "\\boldsymbol{\\hat{x}}_{b}");
    assert_eq!(latex_unit_vector("nu"), "\\boldsymbol{\\hat{\\nu}}");
    assert_eq!(latex_unit_vector("xA"), "\\boldsymbol{\\hat{\\mathrm{xA}}}");
    assert_eq!(text_unit_vector("e_r"), "e\u{302}_r");
}
