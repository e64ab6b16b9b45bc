//! Version 1's steady motions: every root of the relation kept with its
//! condition, no reality condition that always holds, and a model without
//! steady motion said to have none. Each root is checked against the
//! relation by evaluation at random points (the square roots are opaque to
//! the exact form), and the expected values are written independently.

use eom_cas::{Expr, Symbol};
use eom_mech::approximation::{RootCondition, SteadyMotion};
use proptest::prelude::*;

fn derive(text: &str) -> eom_mech::Derivation {
    let checked =
        eom_lang::load("inline", text.as_bytes()).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap()
}

fn source(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../models/{name}.eom",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn only(d: &eom_mech::Derivation) -> &SteadyMotion {
    assert_eq!(d.steady_motions.len(), 1, "{:?}", d.steady_motions);
    &d.steady_motions[0]
}

/// The torque-free axisymmetric body: ψ̇ = 0 and the free precession
/// ψ̇ = C φ̇/((A − C) cos θ), and no reality condition (C² φ̇² ≥ 0 always
/// holds).
#[test]
fn free_precession_is_kept() {
    let d = derive(&source("torque_free_body"));
    let s = only(&d);
    assert!(!s.impossible);
    assert!(s.real_when.is_none(), "{:?}", s.real_when);
    let rate = Expr::coord("psi", 1);
    let (a, c) = (Expr::param("A"), Expr::param("C"));
    let cos = Expr::coord("theta", 0).cos();
    let precession = c
        .mul(&Expr::coord("phi", 1))
        .div(&a.sub(&c).mul(&cos))
        .unwrap();
    assert_eq!(s.roots.len(), 2, "{:?}", s.roots);
    assert!(s.roots.iter().all(|r| r.of.equals(&rate)));
    assert!(s.roots[0].value.is_zero());
    assert!(matches!(s.roots[0].condition, RootCondition::Always));
    assert!(s.roots[1].value.equals(&precession), "{}", s.roots[1].value);
    let RootCondition::NonZero(b) = &s.roots[1].condition else {
        panic!("{:?}", s.roots[1].condition)
    };
    assert!(b
        .mul(&Expr::int(-1))
        .div(&a.sub(&c).mul(&cos))
        .unwrap()
        .as_rational()
        .is_some());
    // Each root satisfies the relation exactly.
    for r in &s.roots {
        let on = s
            .relation
            .substitute(&|x: &Symbol| (*x == Symbol::coord("psi", 1)).then(|| r.value.clone()))
            .unwrap();
        assert!(on.is_zero(), "{on}");
    }
}

/// The rod on a turning shaft: cos θ = 3 g/(2 L Ω²), which exists when
/// 2 L Ω² ≥ 3 g.
#[test]
fn the_turning_rod_stands_at_a_cosine() {
    let d = derive(&source("rotating_shaft_rod"));
    let s = only(&d);
    let root = s.roots.iter().find(|r| !r.value.is_zero()).expect("a root");
    let (g, l, w) = (Expr::param("g"), Expr::param("L"), Expr::param("Omega"));
    assert!(root.of.equals(&Expr::coord("theta", 0).cos()));
    let expected = g
        .mul(&Expr::int(3))
        .div(&l.mul(&w).mul(&w).mul(&Expr::int(2)));
    assert!(root.value.equals(&expected.unwrap()), "{}", root.value);
    let RootCondition::AtLeast(left, right) = &root.condition else {
        panic!("{:?}", root.condition)
    };
    assert!(left.equals(&l.mul(&w).mul(&w).mul(&Expr::int(2))), "{left}");
    assert!(right.equals(&g.mul(&Expr::int(3))), "{right}");
}

/// Under a constant torque on its spin, the torque-free body has no steady
/// motion: said so, with no root.
#[test]
fn a_constant_spin_torque_has_no_steady_motion() {
    let text = source("torque_free_body")
        .replace("parameters m [kg]", "parameters Gam [N*m], m [kg]")
        .replace(
            "equations moment",
            "torque motor on 1 = Gam*z1\nequations moment",
        )
        .replace("values m = 1", "values Gam = 1, m = 1")
        .lines()
        .filter(|l| !l.starts_with("check"))
        .collect::<Vec<_>>()
        .join("\n");
    let d = derive(&text);
    assert!(d.steady_motions.iter().any(|s| s.impossible));
    assert!(d
        .steady_motions
        .iter()
        .filter(|s| s.impossible)
        .all(|s| s.roots.is_empty()));
    // What cannot hold is Γ = 0, not 1 = 0: it holds without the motor.
    let gam = eom_cas::Symbol::param("Gam");
    assert!(d
        .steady_motions
        .iter()
        .filter(|s| s.impossible)
        .all(|s| s.relation.mentions(&gam)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The heavy top's two roots (slow and fast) satisfy the relation at
    /// random points where they are real, and its reality condition is
    /// kept (it can fail).
    #[test]
    fn the_heavy_tops_roots_satisfy_the_relation(
        a in 0.5f64..2.0, c in 0.1f64..2.0, m in 0.1f64..2.0, l in 0.1f64..1.0,
        theta in 0.1f64..1.4, phi_rate in -50.0f64..50.0,
    ) {
        let d = derive(&source("heavy_top"));
        let s = only(&d);
        prop_assert!(s.real_when.is_some());
        prop_assert_eq!(s.roots.len(), 2);
        let value = |x: &Symbol| -> Option<f64> {
            Some(match x.source_name().as_str() {
                "A" => a, "C" => c, "m" => m, "l" => l, "g" => 9.81,
                "theta" => theta, "phi'" => phi_rate,
                _ => return None,
            })
        };
        let (left, right) = s.real_when.clone().unwrap();
        let real = left.eval(&value).unwrap() >= right.eval(&value).unwrap();
        for r in &s.roots {
            let rate = r.value.eval(&value).unwrap();
            if !real {
                prop_assert!(rate.is_nan());
                continue;
            }
            let at = |x: &Symbol| if x.source_name() == "psi'" { Some(rate) } else { value(x) };
            let residual = s.relation.eval(&at).unwrap();
            let scale = c * phi_rate.abs() * rate.abs() + m * 9.81 * l + 1.0;
            prop_assert!(residual.abs() <= 1e-9 * scale, "{} at {}", residual, rate);
        }
    }
}

/// The spherical pendulum's conical motions: ψ̇ = ±√(g/(l cos θ)), real
/// when g l cos θ ≥ 0.
#[test]
fn the_conical_pendulum_has_two_opposite_roots() {
    let d = derive(&source("spherical_pendulum"));
    let s = only(&d);
    assert_eq!(s.roots.len(), 2, "{:?}", s.roots);
    let (left, right) = s.real_when.clone().expect("a reality condition");
    assert!(right.is_zero());
    let (g, l) = (Expr::param("g"), Expr::param("l"));
    let cos = Expr::coord("theta", 0).cos();
    assert!(left.equals(&g.mul(&l).mul(&cos)), "{left}");
    for (r, sign) in s.roots.iter().zip([1.0, -1.0]) {
        let at = |x: &Symbol| -> Option<f64> {
            Some(match x.source_name().as_str() {
                "g" => 9.81,
                "l" => 0.7,
                "theta" => 0.4,
                _ => return None,
            })
        };
        let v = r.value.eval(&at).unwrap();
        let expected = sign * (9.81 / (0.7 * 0.4f64.cos())).sqrt();
        assert!((v - expected).abs() < 1e-12, "{v} against {expected}");
    }
}

/// The heavy top's slow root 2 m g l/(C φ̇ + √Δ) tends to m g l/(C φ̇) as
/// the leading coefficient vanishes only while C φ̇ > 0 (for φ̇ < 0 its
/// denominator vanishes instead): the condition it carries is φ̇ > 0.
#[test]
fn the_slow_root_says_which_sign_it_needs() {
    let d = derive(&source("heavy_top"));
    let slow = d
        .steady_motions
        .iter()
        .flat_map(|s| &s.roots)
        .find_map(|r| match &r.condition {
            RootCondition::Slow(b) => Some(b.clone()),
            _ => None,
        })
        .expect("the heavy top's relation is a quadratic in ψ̇");
    assert!(slow.sub(&Expr::coord("phi", 1)).is_zero(), "{slow}");
}
