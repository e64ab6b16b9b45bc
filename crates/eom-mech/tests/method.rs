//! `method`: Lagrange's equations form a system's equations on request;
//! they give Kane's mass matrix and forcing exactly, each of their terms is
//! what its definition says, and the cases that would need multipliers or
//! are not in the rates are refused at the statement.

mod derived;

use eom_cas::{Expr, Symbol};
use eom_lang::ErrorCode;
use eom_mech::derive_worked;

const DOUBLE_PENDULUM: &str = include_str!("../../../models/systems/double_pendulum.eom");
const ROLLING_DISC: &str = include_str!("../../../models/constraints/rolling_disc.eom");

fn system(text: &str) -> eom_mech::SystemDerivation {
    derived::system("method.eom", text)
}

/// The double pendulum (which says `method kane`) with `method` replaced.
fn double_pendulum(method: &str) -> String {
    DOUBLE_PENDULUM.replace("method kane", &format!("method {method}"))
}

fn lowering_error(text: &str) -> (ErrorCode, usize) {
    let checked = eom_lang::load("method.eom", text.as_bytes()).unwrap();
    let errors = eom_mech::lower(&checked).expect_err("refused");
    let d = errors.first().expect("one error");
    (d.code, d.span.start)
}

fn equal_matrices(a: &[Vec<Expr>], b: &[Vec<Expr>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(r, s)| r.iter().zip(s).all(|(x, y)| x.sub(y).is_zero()))
}

#[test]
fn lagranges_equations_give_kanes_solved_form() {
    let kane = system(DOUBLE_PENDULUM);
    let with_torque = |method: &str| {
        double_pendulum(method).replace(
            "gravity g along -y0",
            "gravity g along -y0\ntorque drive on 2 = -k*q2*z0\ntorque drive_back on 1 = k*q2*z0",
        ).replace("g [m/s^2]", "g [m/s^2], k [N*m]")
    };
    let lagrange = system(&with_torque("lagrange"));
    let kane_torque = system(&with_torque("kane"));
    assert!(kane.lagrange.is_none());
    let l = lagrange.lagrange.as_ref().expect("Lagrange's equations");
    assert_eq!(l.terms.len(), 2);
    assert_eq!(lagrange.lagrange_agrees, Some(true));
    assert!(equal_matrices(
        &lagrange.solved.mass_matrix,
        &kane_torque.solved.mass_matrix
    ));
    for (f, g) in lagrange
        .solved
        .forcing
        .iter()
        .zip(&kane_torque.solved.forcing)
    {
        assert!(f.sub(g).is_zero(), "{f} ≠ {g}");
    }
    // The torque and its reaction work through q2 alone, and are no part
    // of V.
    let q2 = Symbol::coord("q2", 0);
    let drive = Expr::param("k").mul(&Expr::symbol(q2)).neg();
    assert!(l.terms[0].generalized_force.is_zero());
    assert!(l.terms[1].generalized_force.sub(&drive).is_zero());
}

#[test]
fn each_term_is_its_definition() {
    let d = system(&double_pendulum("lagrange"));
    let t = &d.kinetic_energy;
    for (j, terms) in d.lagrange.as_ref().unwrap().terms.iter().enumerate() {
        let q = Symbol::coord(&format!("q{}", j + 1), 0);
        let rate = Symbol::coord(&format!("q{}", j + 1), 1);
        assert_eq!(terms.coordinate, q);
        assert!(terms.momentum.sub(&t.partial(&rate)).is_zero());
        assert!(terms.momentum_rate.sub(&terms.momentum.dt()).is_zero());
        assert!(terms.kinetic_partial.sub(&t.partial(&q)).is_zero());
        assert!(terms
            .potential_partial
            .sub(&d.potential_energy.partial(&q))
            .is_zero());
        // The equation holds on the solved motion.
        assert!(d.solved.vanishes_on_motion(&terms.residual()));
    }
}

#[test]
fn a_wrong_term_would_be_seen() {
    // The residual's mass matrix is T's Hessian in the rates: dropping
    // ∂T/∂q changes the forcing, which the solved motion then fails.
    let d = system(&double_pendulum("lagrange"));
    let terms = &d.lagrange.as_ref().unwrap().terms[1];
    let wrong = terms.residual().add(&terms.kinetic_partial);
    assert!(!terms.kinetic_partial.is_zero());
    assert!(!d.solved.vanishes_on_motion(&wrong));
}

#[test]
fn lagrange_with_constraints_or_chosen_speeds_is_refused_at_the_statement() {
    let text = format!("{ROLLING_DISC}\nmethod lagrange\n");
    let (code, at) = lowering_error(&text);
    assert_eq!(code, ErrorCode::NotDerivedYet, "{}", &text[at..]);
    assert!(text[at..].starts_with("lagrange"), "{}", &text[at..]);
    let speeds = format!(
        "{}\nspeeds u1 = q1', u2 = q1' + q2'\n",
        double_pendulum("lagrange")
    );
    let (code, at) = lowering_error(&speeds);
    assert_eq!(code, ErrorCode::NotDerivedYet);
    assert!(speeds[at..].starts_with("lagrange"), "{}", &speeds[at..]);
}

const SPATIAL_ARM: &str = include_str!("../../../models/systems/spatial_arm.eom");
const SPHERICAL_PENDULUM: &str = include_str!("../../../models/spherical_pendulum.eom");
const TOP_ON_TABLE: &str = include_str!("../../../models/systems/top_on_table.eom");

fn with_method(model: &str, method: &str) -> String {
    format!("{}\nmethod {method}\n", model.replace("method kane", ""))
}

#[test]
fn newton_euler_gives_one_reaction_free_equation_per_coordinate() {
    // A ball joint's equations are its rotation axes' projections.
    let spherical = SPHERICAL_PENDULUM.replace("equations moment at O on z0, u", "");
    for model in [DOUBLE_PENDULUM, SPATIAL_ARM, spherical.as_str()] {
        let d = system(&with_method(model, "newton-euler"));
        let isolations = d.newton_euler.as_ref().expect("Newton–Euler isolations");
        let equations: Vec<_> = isolations.iter().flat_map(|i| &i.equations).collect();
        assert_eq!(equations.len(), d.model.coordinates.len());
        let unknowns = d.model.unknown_symbols();
        for e in equations {
            assert!(e.agrees, "{}", e.applied);
            assert!(
                unknowns.iter().all(|u| !e.applied.mentions(u)),
                "{}",
                e.applied
            );
            // Each is a true equation of the motion, not an identity.
            assert!(!e.inertial.is_zero());
        }
    }
}

#[test]
fn newton_euler_is_refused_where_no_joint_moves_a_coordinate() {
    let checked = eom_lang::load(
        "method.eom",
        with_method(TOP_ON_TABLE, "newton-euler").as_bytes(),
    )
    .unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    let e = derive_worked(&model).expect_err("refused");
    assert!(
        matches!(e, eom_mech::DeriveError::NewtonEulerNotApplicable(_)),
        "{e}"
    );
    let rolling = with_method(ROLLING_DISC, "newton-euler");
    let (code, at) = lowering_error(&rolling);
    assert_eq!(code, ErrorCode::NotDerivedYet);
    assert!(rolling[at..].starts_with("newton-euler"));
}
