//! Chosen speeds: the kinematic differential equations invert the
//! definitions exactly, the body's kinematics are written in the speeds,
//! and definitions that are not speeds are positioned errors.

use eom_cas::{Expr, Symbol};
use eom_mech::{derive_worked, Worked};

const EULER: &str = include_str!("../../../models/systems/euler_equations.eom");

fn lowered(text: &str) -> Result<eom_mech::Model, String> {
    let checked = eom_lang::load("speeds.eom", text.as_bytes()).map_err(|d| format!("{d:?}"))?;
    eom_mech::lower(&checked).map_err(|d| d.render())
}

#[test]
fn the_rates_solved_give_back_the_speeds() {
    let model = lowered(EULER).unwrap();
    let speeds = model.speeds.as_ref().expect("the model chooses speeds");
    let rates = model.coordinate_symbols(1);
    for (u, d) in speeds.symbols(0).iter().zip(&speeds.definitions) {
        // uᵢ(q, q̇(q, u)) = uᵢ: the definition with the solved rates.
        let back = d
            .definition
            .substitute(&|s| {
                rates
                    .iter()
                    .position(|r| r == s)
                    .map(|j| speeds.rates[j].clone())
            })
            .unwrap();
        assert!(back.sub(&Expr::symbol(u.clone())).is_zero(), "{u}: {back}");
    }
}

#[test]
fn the_angular_velocity_is_the_speeds_on_the_body_basis() {
    let model = lowered(EULER).unwrap();
    let Worked::System(d) = derive_worked(&model).unwrap() else {
        panic!("chosen speeds make a system derivation");
    };
    let omega = &d.bodies[0].motion.omega;
    assert_eq!(omega.terms().len(), 3);
    for (_, c) in omega.terms() {
        assert!(
            matches!(c.as_symbol(), Some(Symbol::Coord { order: 0, .. })),
            "a component of ω(1) is not a speed: {c}"
        );
    }
    assert_eq!(d.lagrange_agrees, Some(true));
    assert!(d.checks.iter().all(|c| c.holds), "{:?}", d.checks);
}

#[test]
fn a_speed_not_linear_in_the_rates_is_an_error_at_its_definition() {
    let text = EULER.replace("w2 = dot(omega(1), y1)", "w2 = dot(omega(1), y1)^2/theta'");
    let error = lowered(&text).unwrap_err();
    assert!(error.contains("eom::speed_not_linear"), "{error}");
    assert!(error.contains("`w2`"), "{error}");
}

#[test]
fn speeds_that_do_not_determine_the_rates_are_an_error() {
    let text = EULER.replace("w3 = dot(omega(1), z1)", "w3 = 2*dot(omega(1), x1)");
    let error = lowered(&text).unwrap_err();
    assert!(error.contains("eom::speeds_singular"), "{error}");
}
