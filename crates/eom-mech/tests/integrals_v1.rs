//! Version 1's first integrals beyond gravity's energy: Jacobi's integral
//! of a rotation imposed at a constant rate, and the potentials of loads
//! whose power is exact (a torsion spring, a linear spring). Every
//! expected value is written independently of the engine, and every
//! integral must be verified on the motion.

use eom_cas::Expr;
use eom_mech::integrals::{FirstIntegral, Origin};

fn derive(text: &str) -> eom_mech::Derivation {
    let checked =
        eom_lang::load("inline", text.as_bytes()).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap()
}

fn model(name: &str) -> eom_mech::Derivation {
    let path = format!("{}/../../models/{name}.eom", env!("CARGO_MANIFEST_DIR"));
    derive(&std::fs::read_to_string(path).unwrap())
}

fn p(name: &str) -> Expr {
    Expr::param(name)
}

fn q(name: &str, order: u32) -> Expr {
    Expr::coord(name, order)
}

fn find(d: &eom_mech::Derivation, origin: &Origin) -> Option<FirstIntegral> {
    d.integrals.iter().find(|i| i.origin == *origin).cloned()
}

/// The rod on a shaft turned at Ω: T + V is not conserved (the motor
/// works), h = (1/6) m L²(θ̇² − Ω² sin²θ) − (1/2) m g L cos θ is.
#[test]
fn jacobi_integral_of_the_rod_on_a_turning_shaft() {
    let d = model("rotating_shaft_rod");
    assert!(find(&d, &Origin::Energy).is_none(), "T + V listed");
    let h = find(&d, &Origin::Jacobi).expect("Jacobi's integral");
    assert!(h.verified);
    let (m, g, l, w) = (p("m"), p("g"), p("L"), p("Omega"));
    let (th, rate) = (q("theta", 0), q("theta", 1));
    let sin = th.sin();
    let expected = m
        .mul(&l)
        .mul(&l)
        .mul(&Expr::frac(1, 6))
        .mul(&rate.mul(&rate).sub(&w.mul(&w).mul(&sin).mul(&sin)))
        .sub(&m.mul(&g).mul(&l).mul(&Expr::frac(1, 2)).mul(&th.cos()));
    assert!(h.expression.equals(&expected), "{}", h.expression);
    assert!(d.lagrange.agrees);
}

/// A rotation imposed at a varying rate (Ω t²/2) puts time into ℒ: no
/// Jacobi integral, and nothing false offered.
#[test]
fn no_jacobi_integral_when_the_lagrangian_has_time() {
    let text = std::fs::read_to_string(format!(
        "{}/../../models/rotating_shaft_rod.eom",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("Omega [1/s]", "Omega [1/s^2]")
    .replace(
        "rotate 0 by Omega*t about z0",
        "rotate 0 by Omega*t^2/2 about z0",
    )
    .lines()
    .filter(|l| !l.starts_with("check"))
    .collect::<Vec<_>>()
    .join("\n");
    let d = derive(&text);
    assert!(find(&d, &Origin::Jacobi).is_none());
    assert!(find(&d, &Origin::Energy).is_none());
    assert!(d.energy.jacobi.is_none());
}

/// The torsion spring −k θ x̂₀ derives from ½ k θ²: counted in V, and
/// T + V is conserved.
#[test]
fn a_torsion_spring_is_conservative() {
    let d = model("torsion_pendulum");
    assert_eq!(d.energy.conservative_loads, ["gravity", "spring"]);
    assert!(d.energy.working_loads.is_empty());
    let (m, g, l, k) = (p("m"), p("g"), p("l"), p("k"));
    let th = q("theta", 0);
    let expected = k
        .mul(&th)
        .mul(&th)
        .mul(&Expr::frac(1, 2))
        .sub(&m.mul(&g).mul(&l).mul(&th.cos()));
    assert!(
        d.energy.potential.equals(&expected),
        "{}",
        d.energy.potential
    );
    let energy = find(&d, &Origin::Energy).expect("T + V");
    assert!(energy.verified);
    assert!(d.lagrange.agrees, "Lagrange counts the spring once, in V");
}

const SPHERICAL: &str = r#"model "Spherical pendulum with a spring"
referential 0 (x0, y0, z0)
coordinates psi, theta
parameters m [kg], g [m/s^2], l [m], d [m], k [N/m]
unknowns R_u [N], R_w [N], R_z [N]
frame a (u, v, z0) = rotate 0 by psi about z0
frame 1 (u, w, z1) = rotate a by theta about u
point O fixed in 0
body 1 {
  mass m
  center G = O - l*z1
  inertia at G in 1 = diag(0, 0, 0)
}
joint spherical at O between 0 and 1 reaction R_u*u + R_w*w + R_z*z1
gravity g along -z0
LOAD
equations moment at O on z0, u
"#;

/// A linear spring from the fixed point A = O + d x̂₀ to G,
/// F = −k (OG − OA): its potential is ½ k |AG|² up to a constant, found
/// in two coordinates.
#[test]
fn a_linear_spring_is_conservative() {
    let d = derive(&SPHERICAL.replace("LOAD", "force spring at G = -k*(-l*z1 - d*x0)"));
    assert_eq!(d.energy.conservative_loads, ["gravity", "spring"]);
    // V + ... : ½ k |−l ẑ₁ − d x̂₀|² = ½ k (l² + d² + 2 l d ẑ₁·x̂₀).
    // With ψ about z0, θ about u: ẑ₁·x̂₀ = sin ψ sin θ.
    let (m, g, l, dd, k) = (p("m"), p("g"), p("l"), p("d"), p("k"));
    let (psi, th) = (q("psi", 0), q("theta", 0));
    let spring = k.mul(&l).mul(&dd).mul(&psi.sin()).mul(&th.sin());
    let gravity = m.mul(&g).mul(&l).mul(&th.cos()).neg();
    let difference = d.energy.potential.sub(&spring.add(&gravity));
    assert!(
        difference.is_constant(),
        "V differs from ½ k |AG|² − m g l cos θ by {difference}"
    );
    assert!(find(&d, &Origin::Energy).expect("T + V").verified);
    assert!(d.lagrange.agrees);
}

/// A torque that depends on time, and one that depends on a rate, work:
/// no potential.
#[test]
fn forced_and_damped_torques_work() {
    for load in [
        "torque drive on 1 = k*d*l*sin(sqrt(g/l)*t)*z0",
        "torque drag on 1 = -k*d*l*sqrt(l/g)*psi'*z0",
    ] {
        let d = derive(&SPHERICAL.replace("LOAD", load));
        assert_eq!(d.energy.conservative_loads, ["gravity"], "{load}");
        assert_eq!(d.energy.working_loads.len(), 1, "{load}");
        assert!(find(&d, &Origin::Energy).is_none(), "{load}");
    }
}

/// A torque constant about the fixed axis z0, Γ ẑ₀, derives from −Γ ψ:
/// T − Γ ψ + V is conserved, and the engine proves it.
#[test]
fn a_constant_torque_about_a_fixed_axis_has_a_potential() {
    let d = derive(&SPHERICAL.replace("LOAD", "torque drive on 1 = k*d*l*z0"));
    let drive = p("k").mul(&p("d")).mul(&p("l")).mul(&q("psi", 0)).neg();
    let gravity = p("m")
        .mul(&p("g"))
        .mul(&p("l"))
        .mul(&q("theta", 0).cos())
        .neg();
    assert!(d.energy.potential.equals(&drive.add(&gravity)));
    assert!(find(&d, &Origin::Energy).expect("T + V").verified);
}
