//! Kane's method against Newton–Euler on every model of `models/`: its
//! residuals vanish exactly on the Newton–Euler motion and its mass matrix
//! is regular (so it determines the same accelerations), the residuals are
//! ~0 numerically at random states, a wrong body motion is caught, the
//! heavy top's partial angular velocities are the rotation axes, and loads
//! with unknowns are reported.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use eom_cas::{determinant, Expr, Symbol};
use eom_frames::Vector;
use eom_mech::kane::{self, KaneEquations, KaneError, Load};
use eom_mech::{Derivation, Model};

fn models() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    out.sort();
    assert!(out.len() >= 5, "{out:?}");
    out
}

fn load(path: &Path) -> Model {
    let text = std::fs::read(path).unwrap();
    let checked = eom_lang::load(&path.display().to_string(), &text)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()))
}

fn heavy_top() -> Model {
    load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom"))
}

fn derive(model: &Model) -> Derivation {
    eom_mech::derive(model).unwrap_or_else(|e| panic!("{}: {e}", model.title))
}

/// The coefficients of q̈ in Kane's residuals.
fn mass_matrix(model: &Model, kane: &KaneEquations) -> Vec<Vec<Expr>> {
    let accelerations = model.coordinate_symbols(2);
    kane.residuals()
        .iter()
        .enumerate()
        .map(|(r, e)| {
            e.linear_split(&accelerations)
                .unwrap_or_else(|| panic!("{}: residual {r} not linear in q''", model.title))
                .0
        })
        .collect()
}

#[test]
fn kane_agrees_with_newton_euler_on_every_model() {
    for path in models() {
        let model = load(&path);
        let derivation = derive(&model);
        let kane =
            kane::kane_equations(&model).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(kane.speeds, model.coordinate_symbols(1));
        for (r, residual) in kane.residuals().iter().enumerate() {
            assert!(
                derivation.solved.vanishes_on_motion(residual),
                "{}: Kane's equation {r} does not hold on the Newton–Euler motion: {residual}",
                path.display()
            );
        }
        let det = determinant(&mass_matrix(&model, &kane));
        assert!(
            !det.is_zero(),
            "{}: Kane's mass matrix is singular everywhere",
            path.display()
        );
    }
}

/// SplitMix64: a small, seeded, portable generator.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn value(e: &Expr, at: &HashMap<Symbol, f64>) -> f64 {
    e.eval(&|s| at.get(s).copied())
        .unwrap_or_else(|err| panic!("cannot evaluate `{e}`: {err}"))
}

/// A random state: parameters in [0.5, 2], coordinates in [−π, π], rates in
/// [−2, 2], time in [0, 1].
fn random_state(model: &Model, rng: &mut Rng) -> HashMap<Symbol, f64> {
    let pi = std::f64::consts::PI;
    let mut at: HashMap<Symbol, f64> = model
        .parameters
        .iter()
        .map(|p| (Symbol::param(&p.name), rng.uniform(0.5, 2.0)))
        .collect();
    for c in &model.coordinates {
        at.insert(Symbol::coord(&c.name, 0), rng.uniform(-pi, pi));
        at.insert(Symbol::coord(&c.name, 1), rng.uniform(-2.0, 2.0));
    }
    at.insert(Symbol::Time, rng.uniform(0.0, 1.0));
    at
}

/// |det M| over Hadamard's bound (the product of the rows' norms).
fn regularity(derivation: &Derivation, at: &HashMap<Symbol, f64>) -> f64 {
    let solved = &derivation.solved;
    let bound: f64 = solved
        .mass_matrix
        .iter()
        .map(|row| row.iter().map(|e| value(e, at).powi(2)).sum::<f64>().sqrt())
        .product();
    value(
        solved
            .determinant()
            .expect("a single body has at most three coordinates"),
        at,
    )
    .abs()
        / bound
}

/// The largest |F_r + F_r*| at random states, with q̈ the Newton–Euler
/// accelerations, relative to the sum of the magnitudes of its terms
/// (Σ|∂R/∂q̈ᵢ · q̈ᵢ| + |rest|). Near-singular states are skipped.
fn largest_relative_residual(
    model: &Model,
    derivation: &Derivation,
    kane: &KaneEquations,
    seed: u64,
) -> f64 {
    let accelerations = derivation.solved.accelerations().unwrap();
    let of = &derivation.solved.accelerations_of;
    let split: Vec<(Vec<Expr>, Expr)> = kane
        .residuals()
        .iter()
        .map(|r| r.linear_split(of).unwrap())
        .collect();
    let mut rng = Rng(seed);
    let (mut worst, mut cases) = (0.0_f64, 0);
    for _ in 0..1000 {
        if cases == 30 {
            break;
        }
        let mut at = random_state(model, &mut rng);
        if regularity(derivation, &at) < 1e-3 {
            continue;
        }
        cases += 1;
        let qdd: Vec<f64> = accelerations.iter().map(|a| value(a, &at)).collect();
        at.extend(of.iter().cloned().zip(qdd.iter().copied()));
        for (residual, (g, rest)) in kane.residuals().iter().zip(&split) {
            let scale = g
                .iter()
                .zip(&qdd)
                .map(|(gi, a)| (value(gi, &at) * a).abs())
                .sum::<f64>()
                + value(rest, &at).abs();
            let r = value(residual, &at).abs();
            if r > 0.0 {
                worst = worst.max(r / scale);
            }
        }
    }
    assert_eq!(cases, 30, "{}: too many near-singular states", model.title);
    worst
}

#[test]
fn kane_residuals_vanish_numerically_at_random_states() {
    for (i, path) in models().iter().enumerate() {
        let model = load(path);
        let derivation = derive(&model);
        let kane = kane::kane_equations(&model).unwrap();
        let worst = largest_relative_residual(&model, &derivation, &kane, 100 + i as u64);
        println!("{}: largest relative residual {worst:e}", path.display());
        assert!(
            worst <= 1e-9,
            "{}: relative residual {worst:e}",
            path.display()
        );
    }
}

/// The checks can fail: with m a_G doubled in the inertia force (the mass
/// doubled there only), the residuals no longer vanish on the motion,
/// exactly or numerically.
#[test]
fn a_wrong_body_motion_is_caught() {
    let model = heavy_top();
    let derivation = derive(&model);
    let mut system = kane::system(&model).unwrap();
    let body = &mut system.bodies[0];
    body.center_acceleration = body.center_acceleration.scale(&Expr::int(2));
    let wrong = kane::equations(&model.tree, &system).unwrap();
    assert!(
        !wrong
            .residuals()
            .iter()
            .all(|r| derivation.solved.vanishes_on_motion(r)),
        "a doubled m a_G went unnoticed"
    );
    let worst = largest_relative_residual(&model, &derivation, &wrong, 7);
    assert!(worst > 1e-3, "relative residual only {worst:e}");
}

#[test]
fn heavy_top_partial_angular_velocities_are_the_rotation_axes() {
    let model = heavy_top();
    let tree = &model.tree;
    let kane = kane::kane_equations(&model).unwrap();
    let e = |n: &str| Vector::unit(tree.unit_vector(n).unwrap());
    let expected = [e("z0"), e("u"), e("z1")];
    assert_eq!(kane.partial_angular_velocities.len(), 3);
    for (r, axis) in expected.iter().enumerate() {
        let [w] = kane.partial_angular_velocities[r].as_slice() else {
            panic!("one body expected");
        };
        assert!(w.equals(axis, tree), "∂ω/∂u_{r} = {w:?}");
    }
    // G = O + l z1 with O fixed: v_G = ω × l z1, so ∂v_G/∂u_r = ∂ω/∂u_r × l z1.
    let l = Expr::param("l");
    let z1 = tree.unit_vector("z1").unwrap();
    for (r, axis) in expected.iter().enumerate() {
        let v = tree.cross(axis, &Vector::term(z1, l.clone()));
        assert!(
            kane.partial_velocities[r][0].equals(&v, tree),
            "∂v_G/∂u_{r}"
        );
    }
}

/// A load with unknowns is reported, whether given to the core directly or
/// coming from a joint whose point moves (its reaction would work).
#[test]
fn loads_with_unknowns_are_reported() {
    let model = heavy_top();
    let tree = &model.tree;
    let mut system = kane::system(&model).unwrap();
    assert!(system.loads.is_empty(), "the joint at O is ideal: absent");
    let (velocity, _) =
        eom_mech::kinematics::velocity_and_acceleration(&model, model.point_named("G").unwrap())
            .unwrap();
    system.loads.push(Load::Force {
        label: "pull".into(),
        force: Vector::term(tree.unit_vector("x0").unwrap(), Expr::unknown("N")),
        velocity,
    });
    assert_eq!(
        kane::equations(tree, &system).unwrap_err(),
        KaneError::UnknownsInLoad("pull".into())
    );
    let mut moving = model.clone();
    moving.joints[0].at = moving.point_named("G").unwrap();
    assert_eq!(
        kane::kane_equations(&moving).unwrap_err(),
        KaneError::UnknownsInLoad("joint at G".into())
    );
}

/// Where the Newton–Euler axes are the partial angular velocities and the
/// moment point is at rest (every model of `models/` so far, and at least
/// the heavy top), F_r + F_r* = −(D_P − M_P)·∂ω/∂u_r: Kane's residual is
/// exactly the opposite of the projection's, not only equivalent on the
/// motion.
#[test]
fn kane_is_the_projection_on_the_partial_angular_velocities() {
    let mut compared = Vec::new();
    for path in models() {
        let model = load(&path);
        let derivation = derive(&model);
        let kane = kane::kane_equations(&model).unwrap();
        let tree = &model.tree;
        let on_axes = derivation.equations.iter().enumerate().all(|(r, e)| {
            kane.partial_angular_velocities[r][0].equals(&Vector::unit(e.axis), tree)
        });
        if !on_axes || !eom_mech::dynamics::is_fixed(&model, derivation.point) {
            continue;
        }
        for (r, e) in derivation.equations.iter().enumerate() {
            let sum = kane.residual(r).add(&e.residual());
            assert!(
                sum.is_zero(),
                "{}: equation {r}: Kane + NE = {sum}",
                path.display()
            );
        }
        compared.push(path.file_name().unwrap().to_string_lossy().into_owned());
    }
    println!("Kane = −NE exactly for {compared:?}");
    assert!(
        compared.iter().any(|m| m == "heavy_top.eom"),
        "{compared:?}"
    );
}
