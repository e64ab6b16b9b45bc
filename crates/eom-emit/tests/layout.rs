//! How each construct lays out, in LaTeX and in text, on hand-built shapes.

mod common;

use common::layout_cases;
use eom_emit::{latex, text};

#[test]
fn every_construct_lays_out_in_latex() {
    let mut wrong = Vec::new();
    for case in layout_cases() {
        let got = latex(&case.shape);
        if got != case.latex {
            wrong.push(format!("{}: got {got:?}, want {:?}", case.what, case.latex));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn every_construct_lays_out_in_text() {
    let mut wrong = Vec::new();
    for case in layout_cases() {
        let got = text(&case.shape);
        if got != case.text {
            wrong.push(format!("{}: got {got:?}, want {:?}", case.what, case.text));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn latex_never_breaks_a_line() {
    for case in layout_cases() {
        assert!(!latex(&case.shape).contains('\n'), "{}", case.what);
    }
}
