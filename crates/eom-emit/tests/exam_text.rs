//! The exam's results in Unicode text and in the model language's syntax.

mod common;

use common::*;
use eom_emit::{source, text};

#[test]
fn precession_momentum_reads_in_text() {
    assert_eq!(
        text(&present(&precession_momentum())),
        "(A sin²θ + C cos²θ) ψ̇ + C φ̇ cos θ"
    );
}

#[test]
fn nutation_equation_reads_in_text_with_true_minus_signs() {
    let got = text(&present(&(nutation_left() - nutation_right())));
    assert_eq!(
        got,
        "A θ̈ + (C − A) ψ̇² sin θ cos θ + C ψ̇ φ̇ sin θ − m g l sin θ"
    );
    assert!(got.contains('\u{2212}'));
    assert!(!got.contains('-'), "no hyphen-minus in text: {got}");
}

#[test]
fn the_dots_are_combining_characters() {
    let got = text(&present(&nutation_left()));
    assert!(
        got.starts_with("A θ\u{308} + (C \u{2212} A) ψ\u{307}\u{b2} "),
        "{got}"
    );
}

#[test]
fn gyroscopic_rate_reads_in_text() {
    assert_eq!(text(&present(&gyroscopic_rate())), "m g l/(C φ̇₀)");
}

#[test]
fn spin_integral_reads_in_text() {
    assert_eq!(text(&present(&spin_integral())), "ψ̇ cos θ + φ̇");
}

#[test]
fn mass_center_acceleration_components_read_in_text() {
    let got: Vec<String> = acceleration_components()
        .iter()
        .map(|c| text(&present(c)))
        .collect();
    assert_eq!(
        got,
        ["l(ψ̈ sin θ + 2 ψ̇ θ̇ cos θ)", "l ψ̇² sin θ", "−l θ̈", "−l θ̇²"]
    );
}

#[test]
fn reactions_read_in_text() {
    let got: Vec<String> = reactions().iter().map(|c| text(&present(c))).collect();
    assert_eq!(
        got,
        [
            "m l(ψ̈ sin θ + 2 ψ̇ θ̇ cos θ)",
            "m l(ψ̇² sin θ − θ̈ cos θ + θ̇² sin θ)",
            "m(g − l θ̈ sin θ − l θ̇² cos θ)",
        ]
    );
}

#[test]
fn the_steady_precession_reads_in_text() {
    let got = text(&present(&steady_precession()));
    assert!(got.starts_with("2 m g l/(C φ̇ + √(C² φ̇² "), "{got}");
}

#[test]
fn source_is_the_model_language_syntax() {
    assert_eq!(
        source(&present(&precession_momentum())),
        "(A*sin(theta)^2 + C*cos(theta)^2)*psi' + C*phi'*cos(theta)"
    );
    assert_eq!(source(&present(&gyroscopic_rate())), "m*g*l/(C*phi'_0)");
    assert_eq!(
        source(&present(&(nutation_left() - nutation_right()))),
        "A*theta'' + (C - A)*psi'^2*sin(theta)*cos(theta) + C*psi'*phi'*sin(theta) - m*g*l*sin(theta)"
    );
}

#[test]
fn source_means_what_the_text_means() {
    // The printed shapes are the presenter's, checked equal to their inputs
    // there; here each of them keeps its value through every printer's input.
    for e in [
        precession_momentum(),
        nutation_left(),
        energy(),
        gyroscopic_rate(),
    ] {
        let shape = present(&e);
        assert!(
            shape.value().is_some_and(|v| v.equals(&e)),
            "{}",
            source(&shape)
        );
    }
}
