//! The exam's results, presented from their expanded canonical forms,
//! print in LaTeX as the exam prints them (exactly, and up to white space
//! against the exam's boxed formulas).

mod common;

use common::*;
use eom_cas::Symbol;
use eom_emit::{latex, latex_symbol};

/// The exam's boxed formulas, as heavy_top.md quotes them.
const EXAM_PRECESSION: &str =
    r"(A\sin^2\theta+C \cos^2 \theta)\dot{\psi}+ C\dot{\phi}\cos\theta= Cst";
const EXAM_NUTATION: &str = r"A\ddot{\theta}+ (C-A)\dot{\psi}^2 \sin\theta\cos\theta+ C\dot{\psi}\dot{\phi}\sin\theta=mg l \sin\theta";
const EXAM_SPIN: &str = r"\dot{\psi}\cos\theta+\dot{\phi}= Cst";
const EXAM_VELOCITY: &str = r"\boldsymbol{v}_G = l(\dot{\psi}\sin\theta\boldsymbol{\hat{u}}- \dot{\theta}\boldsymbol{\hat{w}})";
const EXAM_ACCELERATION: &str = r"\boldsymbol{a}_G = l(\ddot{\psi}\sin\theta+ 2\dot{\psi}\dot{\theta}\cos\theta) \boldsymbol{\hat{u}} + l\dot{\psi}^2 \sin\theta\boldsymbol{\hat{v}}- l\ddot{\theta}\boldsymbol{\hat{w}}- l\dot{\theta}^2 \boldsymbol{\hat{z}}_1";
const EXAM_GYROSCOPIC: &str = r"\dot{\phi}= \dot{\phi}_0, \quad \theta= \theta_0 , \quad \dot{\psi}= \frac{mgl}{C\dot{\phi}_0}";

#[test]
fn precession_momentum_prints_as_the_exam_prints_it() {
    let got = latex(&present(&precession_momentum()));
    assert_eq!(
        got,
        r"(A\sin^2\theta+C\cos^2\theta)\dot{\psi}+C\dot{\phi}\cos\theta"
    );
    assert_eq!(squeeze(&format!("{got}=Cst")), squeeze(EXAM_PRECESSION));
}

#[test]
fn nutation_equation_prints_as_the_exam_prints_it() {
    let left = latex(&present(&nutation_left()));
    let right = latex(&present(&nutation_right()));
    assert_eq!(
        left,
        r"A\ddot{\theta}+(C-A)\dot{\psi}^2\sin\theta\cos\theta+C\dot{\psi}\dot{\phi}\sin\theta"
    );
    assert_eq!(right, r"mgl\sin\theta");
    assert_eq!(squeeze(&format!("{left}={right}")), squeeze(EXAM_NUTATION));
}

#[test]
fn the_nutation_equation_on_one_side_ends_with_a_minus() {
    let got = latex(&present(&(nutation_left() - nutation_right())));
    assert_eq!(
        got,
        r"A\ddot{\theta}+(C-A)\dot{\psi}^2\sin\theta\cos\theta+C\dot{\psi}\dot{\phi}\sin\theta-mgl\sin\theta"
    );
}

#[test]
fn spin_integral_prints_as_the_exam_prints_it() {
    let got = latex(&present(&spin_integral()));
    assert_eq!(got, r"\dot{\psi}\cos\theta+\dot{\phi}");
    assert_eq!(squeeze(&format!("{got}=Cst")), squeeze(EXAM_SPIN));
}

#[test]
fn gyroscopic_solution_prints_as_the_exam_prints_it() {
    let rate = latex(&present(&gyroscopic_rate()));
    assert_eq!(rate, r"\frac{mgl}{C\dot{\phi}_0}");
    let phi_dot = latex_symbol(&Symbol::coord("phi", 1));
    let phi_dot_0 = latex_symbol(&Symbol::initial("phi", 1));
    let theta = latex_symbol(&Symbol::coord("theta", 0));
    let theta_0 = latex_symbol(&Symbol::initial("theta", 0));
    let psi_dot = latex_symbol(&Symbol::coord("psi", 1));
    let line = format!(r"{phi_dot}={phi_dot_0},\quad {theta}={theta_0},\quad {psi_dot}={rate}");
    assert_eq!(squeeze(&line), squeeze(EXAM_GYROSCOPIC));
}

#[test]
fn velocity_of_the_mass_center_prints_as_the_exam_prints_it() {
    let (factor, components) = presenter().common_factor(&velocity_components());
    let factor = factor.expect("l is common to both components");
    let terms: Vec<_> = components.iter().map(present).zip(["u", "w"]).collect();
    let line = format!(
        r"\boldsymbol{{v}}_G={}({})",
        latex(&factor),
        latex_vector(&terms)
    );
    assert_eq!(
        line,
        r"\boldsymbol{v}_G=l(\dot{\psi}\sin\theta\boldsymbol{\hat{u}}-\dot{\theta}\boldsymbol{\hat{w}})"
    );
    assert_eq!(squeeze(&line), squeeze(EXAM_VELOCITY));
}

#[test]
fn acceleration_of_the_mass_center_prints_as_the_exam_prints_it() {
    let components = acceleration_components();
    let shapes: Vec<String> = components.iter().map(|c| latex(&present(c))).collect();
    assert_eq!(
        shapes,
        [
            r"l(\ddot{\psi}\sin\theta+2\dot{\psi}\dot{\theta}\cos\theta)",
            r"l\dot{\psi}^2\sin\theta",
            r"-l\ddot{\theta}",
            r"-l\dot{\theta}^2",
        ]
    );
    let terms: Vec<_> = components
        .iter()
        .map(present)
        .zip(["u", "v", "w", "z1"])
        .collect();
    let line = format!(r"\boldsymbol{{a}}_G={}", latex_vector(&terms));
    assert_eq!(squeeze(&line), squeeze(EXAM_ACCELERATION));
}

#[test]
fn reactions_print_with_their_mass_factor() {
    let [f_u, f_v, n] = reactions();
    assert_eq!(
        latex(&present(&f_u)),
        r"ml(\ddot{\psi}\sin\theta+2\dot{\psi}\dot{\theta}\cos\theta)"
    );
    assert_eq!(
        latex(&present(&f_v)),
        r"ml(\dot{\psi}^2\sin\theta-\ddot{\theta}\cos\theta+\dot{\theta}^2\sin\theta)"
    );
    assert_eq!(
        latex(&present(&n)),
        r"m(g-l\ddot{\theta}\sin\theta-l\dot{\theta}^2\cos\theta)"
    );
    assert_eq!(latex_symbol(&Symbol::unknown("F_u")), r"F_{u}");
}

#[test]
fn the_energy_keeps_its_half_as_a_fraction() {
    let got = latex(&present(&energy()));
    assert!(got.starts_with(r"\frac{1}{2}("), "{got}");
    assert!(got.contains(r"\dot{\theta}^2"), "{got}");
}

#[test]
fn the_steady_precession_prints_its_square_root() {
    let got = latex(&present(&steady_precession()));
    assert!(got.starts_with(r"\frac{2mgl}{C\dot{\phi}+\sqrt{"), "{got}");
    assert!(got.ends_with(r"\cos\theta}}"), "{got}");
}
