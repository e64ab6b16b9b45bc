//! A system's loads that derive from a potential: the spring of the
//! elastic pendulum, a constant push, constant torques. Their V is found
//! from their power, T + V is then a first integral, verified on the
//! motion; a load that works without a potential keeps the energy from
//! being listed.

mod derived;

use eom_cas::{Expr, Symbol};
use eom_mech::system::IntegralOrigin;

const ELASTIC: &str = include_str!("../../../models/systems/elastic_pendulum.eom");

fn system(text: &str) -> eom_mech::SystemDerivation {
    derived::system("potentials.eom", text)
}

fn p(name: &str) -> Expr {
    Expr::param(name)
}

#[test]
fn the_spring_derives_from_a_potential_and_the_energy_is_conserved() {
    let d = system(ELASTIC);
    let r = Expr::coord("r", 0);
    // d/dt V = −k(r − L) ṙ: V = (1/2) k r² − k L r, up to a constant.
    let expected = Expr::frac(1, 2)
        .mul(&p("k"))
        .mul(&r)
        .mul(&r)
        .sub(&p("k").mul(&p("L")).mul(&r));
    assert_eq!(d.load_potentials.len(), 1);
    assert_eq!(d.load_potentials[0].0, "spring");
    assert!(
        d.load_potentials[0].1.equals(&expected),
        "{}",
        d.load_potentials[0].1
    );
    let energy = d
        .integrals
        .iter()
        .find(|i| i.origin == IntegralOrigin::Energy)
        .expect("T + V is listed");
    assert!(energy.verified);
    assert!(energy
        .value
        .equals(&d.kinetic_energy.add(&d.potential_energy)));
    assert!(energy.value.mentions(&Symbol::param("k")));
}

#[test]
fn a_working_load_without_a_potential_keeps_the_energy_out() {
    // A drag −c ṙ along the string: its power −c ṙ² is no differential.
    let text = ELASTIC.replace(
        "force spring at P = k*(r - L)*y1",
        "force spring at P = k*(r - L)*y1\nforce drag at P = c*r'*y1",
    );
    let text = text.replace("parameters m [kg]", "parameters c [kg/s], m [kg]");
    let d = system(&text);
    assert_eq!(d.load_potentials.len(), 1, "{:?}", d.load_potentials);
    assert!(d
        .integrals
        .iter()
        .all(|i| i.origin != IntegralOrigin::Energy));
}

#[test]
fn a_load_that_does_no_work_leaves_the_energy_listed() {
    // A push along z0 on a bob that moves in the plane z = 0: no power.
    let text = ELASTIC.replace(
        "force spring at P = k*(r - L)*y1",
        "force spring at P = k*(r - L)*y1\nforce lift at P = m*g*z0",
    );
    let d = system(&text);
    assert_eq!(d.idle_loads, ["lift"]);
    assert!(d
        .integrals
        .iter()
        .any(|i| i.origin == IntegralOrigin::Energy && i.verified));
}
