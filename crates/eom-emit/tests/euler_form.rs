//! Euler's equations in the textbook's sign form: a body whose inertia is
//! diag(A, B, C) has the differences of its principal moments written in
//! the cycle of its axes, A ẇ₁ − (B − C) w₂ w₃ = 0 and its companions, in
//! the text and LaTeX documents of a system.

mod documents_support;

use documents_support::{derive_system_file, models_dir};
use eom_emit::{latex_system_document, text_system_document, DocumentOptions};

fn documents(name: &str) -> (String, String) {
    let d = derive_system_file(&models_dir().join("systems").join(format!("{name}.eom")));
    let options = DocumentOptions::default();
    (
        text_system_document(&d, &options),
        latex_system_document(&d, &options),
    )
}

#[test]
fn eulers_equations_read_as_the_textbook_writes_them() {
    let (text, latex) = documents("euler_equations");
    for equation in [
        "A w\u{307}₁ − (B − C) w₂ w₃ = 0",
        "B w\u{307}₂ − (C − A) w₁ w₃ = 0",
        "C w\u{307}₃ − (A − B) w₁ w₂ = 0",
    ] {
        // The text document writes a dotted letter as letter + combining dot.
        assert!(text.contains(equation), "no `{equation}` in:\n{text}");
    }
    assert!(
        latex.contains("A\\dot{w}_1-(B-C)w_2w_3 = 0"),
        "LaTeX:\n{latex}"
    );
    for against in ["(C − B)", "(A − C)", "(B − A)"] {
        assert!(!text.contains(against), "`{against}` in:\n{text}");
    }
}

/// A sum whose one positive term would be turned keeps it first: the
/// spacecraft's D(G) still starts `((C − B) ψ̇² …`, not `(−(B − C) ψ̇² …`.
#[test]
fn a_sum_keeps_a_positive_term_first() {
    let (text, _) = documents("spacecraft_wheel");
    assert!(text.contains("D(G) = ((C − B) ψ̇²"), "{text}");
    assert!(!text.contains("(−(B − C)"), "{text}");
}
