//! Numeric truth: the derivation's exact accelerations agree with an
//! independent f64 Newton–Euler computation (see `numeric/mod.rs`) at random
//! states, for the heavy top and for hand-built models that exercise the
//! other paths of the derivation (asymmetric inertia, inertia at the mass
//! center, a point mass, an off-axis center with forces and torques,
//! explicit projection axes, a moving moment point, a driven rotation).

mod common;
mod numeric;

use common::{heavy_top, p};
use eom_cas::{Expr, Symbol};
use eom_frames::{FrameSpec, FrameTree, RotationSpec, UnitVector, Vector};
use eom_mech::model::*;
use numeric::assert_accelerations_agree;

/// Every model here places O first, G second, and at most one more point.
const O: PointId = PointId(0);
const G: PointId = PointId(1);
const THIRD: PointId = PointId(2);

const CASES: usize = 40;

fn declared(names: &[&str]) -> Vec<Declared> {
    names
        .iter()
        .map(|n| Declared {
            name: (*n).into(),
            dimension: None,
        })
        .collect()
}

fn unit(tree: &FrameTree, name: &str) -> UnitVector {
    tree.unit_vector(name)
        .unwrap_or_else(|| panic!("no unit vector `{name}`"))
}

fn diagonal(a: Expr, b: Expr, c: Expr) -> [[Expr; 3]; 3] {
    let z = Expr::zero;
    [[a, z(), z()], [z(), b, z()], [z(), z(), c]]
}

/// 0 → a (ψ about z0) → b (θ about u) → 1 (φ about z1), as the heavy top.
fn euler_tree() -> FrameTree {
    FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", Expr::coord("psi", 0), "z0"),
            RotationSpec::new("b", ["u", "w", "z1"], "a", Expr::coord("theta", 0), "u"),
            RotationSpec::new("1", ["x1", "y1", "z1"], "b", Expr::coord("phi", 0), "z1"),
        ],
    )
    .unwrap()
}

fn fixed(name: &str, tree: &FrameTree) -> Point {
    Point {
        name: name.into(),
        kind: PointKind::Fixed(tree.referential()),
    }
}

fn offset(name: &str, base: PointId, v: Vector) -> Point {
    Point {
        name: name.into(),
        kind: PointKind::Offset { base, offset: v },
    }
}

/// A ball joint at `at` whose reaction X x0 + Y y0 + Z z0 acts on the body.
fn ball_joint(tree: &FrameTree, at: PointId, body: &str) -> Joint {
    Joint {
        kind: JointKind::Spherical,
        moment: Vector::zero(),
        at,
        from: tree.referential(),
        on: tree.frame(body).unwrap(),
        reaction: Vector::from_terms([
            (unit(tree, "x0"), Expr::unknown("X")),
            (unit(tree, "y0"), Expr::unknown("Y")),
            (unit(tree, "z0"), Expr::unknown("Z")),
        ]),
    }
}

fn gravity(tree: &FrameTree) -> Option<Gravity> {
    Some(Gravity {
        magnitude: p("g"),
        direction: Vector::term(unit(tree, "z0"), Expr::int(-1)),
    })
}

/// A body on the Euler tree pinned at O, with center `center` from O and
/// inertia diag(A, B, C) in frame 1 at `inertia_at`.
fn euler_body_model(title: &str, inertia_at: PointId, center: Vector, params: &[&str]) -> Model {
    let tree = euler_tree();
    Model {
        title: title.into(),
        coordinates: declared(&["psi", "theta", "phi"]),
        parameters: declared(params),
        unknowns: declared(&["X", "Y", "Z"]),
        points: vec![fixed("O", &tree), offset("G", O, center)],
        particles: vec![],
        bodies: vec![Body {
            frame: tree.frame("1").unwrap(),
            mass: p("m"),
            center: G,
            inertia: InertiaSpec {
                at: inertia_at,
                frame: tree.frame("1").unwrap(),
                matrix: diagonal(p("A"), p("B"), p("C")),
            },
        }],
        joints: vec![ball_joint(&tree, O, "1")],
        gravity: gravity(&tree),
        forces: vec![],
        torques: vec![],
        equations: None,
        approximations: vec![],
        checks: vec![],
        speeds: None,
        constraints: Vec::new(),
        dependent: Vec::new(),
        constrained: None,
        linearizations: Vec::new(),
        isolations: Vec::new(),
        method: None,
        values: vec![],
        initial: vec![],
        tree,
    }
}

/// The asymmetric heavy top: diag(A, B, C) at O in frame 1, G = O + l z1.
fn asymmetric_top() -> Model {
    let tree = euler_tree();
    let center = Vector::term(unit(&tree, "z1"), p("l"));
    euler_body_model(
        "Asymmetric heavy top",
        O,
        center,
        &["m", "g", "l", "A", "B", "C"],
    )
}

/// The same with diag(A, B, C) given at the mass center (parallel axes).
fn asymmetric_top_inertia_at_center() -> Model {
    let tree = euler_tree();
    let center = Vector::term(unit(&tree, "z1"), p("l"));
    euler_body_model(
        "Asymmetric heavy top, inertia at G",
        G,
        center,
        &["m", "g", "l", "A", "B", "C"],
    )
}

/// An asymmetric top whose center is off the spin axis (G = O + a x1 + l z1,
/// inertia diag(A, B, C) at G, so about O it has products of inertia),
/// pushed at P = O + d y1 by F x0 + k z1 and driven by a torque
/// τ z1 + σ x0.
fn forced_off_axis_top() -> Model {
    let tree = euler_tree();
    let e = |n: &str| unit(&tree, n);
    let center = Vector::from_terms([(e("x1"), p("a")), (e("z1"), p("l"))]);
    let mut model = euler_body_model(
        "Forced off-axis top",
        G,
        center,
        &[
            "m", "g", "a", "l", "A", "B", "C", "d", "F", "k", "tau", "sigma",
        ],
    );
    model
        .points
        .push(offset("P", O, Vector::term(e("y1"), p("d"))));
    model.forces.push(Force {
        name: "push".into(),
        at: THIRD,
        vector: Vector::from_terms([(e("x0"), p("F")), (e("z1"), p("k"))]),
    });
    model.torques.push(Torque {
        name: "motor".into(),
        on: tree.frame("1").unwrap(),
        vector: Vector::from_terms([(e("z1"), p("tau")), (e("x0"), p("sigma"))]),
    });
    model
}

/// The heavy top with the moment equation projected on b = (u, w, z1).
fn heavy_top_on_body_axes() -> Model {
    let mut model = heavy_top();
    let tree = &model.tree;
    let axes = ["u", "w", "z1"].map(|n| unit(tree, n)).to_vec();
    model.title = "Heavy symmetric top, equations on u, w, z1".into();
    model.equations = Some(Projection { at: O, axes });
    model
}

/// No joint, moments about a moving body point Q = O + r x1 (not the mass
/// center G = O + l z1): the transport terms of a moving moment point.
fn moments_about_a_moving_point() -> Model {
    let tree = euler_tree();
    let e = |n: &str| unit(&tree, n);
    let center = Vector::term(e("z1"), p("l"));
    let mut model = euler_body_model(
        "Asymmetric body, moments about a moving point",
        G,
        center,
        &["m", "g", "l", "r", "A", "B", "C"],
    );
    model.joints.clear();
    model.unknowns.clear();
    model
        .points
        .push(offset("Q", O, Vector::term(e("x1"), p("r"))));
    model.equations = Some(Projection {
        at: THIRD,
        axes: vec![e("z0"), e("u"), e("z1")],
    });
    model
}

/// The spherical pendulum: ψ about z0, then θ about u; a point mass m at
/// G = O + l z1 (z1 of frame b), attached to frame b.
fn spherical_pendulum() -> Model {
    let tree = FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", Expr::coord("psi", 0), "z0"),
            RotationSpec::new("b", ["u", "w", "z1"], "a", Expr::coord("theta", 0), "u"),
        ],
    )
    .unwrap();
    let b = tree.frame("b").unwrap();
    Model {
        title: "Spherical pendulum".into(),
        coordinates: declared(&["psi", "theta"]),
        parameters: declared(&["m", "g", "l"]),
        unknowns: declared(&["X", "Y", "Z"]),
        points: vec![
            fixed("O", &tree),
            offset("G", O, Vector::term(unit(&tree, "z1"), p("l"))),
        ],
        particles: vec![],
        bodies: vec![Body {
            frame: b,
            mass: p("m"),
            center: G,
            inertia: InertiaSpec {
                at: G,
                frame: b,
                matrix: diagonal(Expr::zero(), Expr::zero(), Expr::zero()),
            },
        }],
        joints: vec![ball_joint(&tree, O, "b")],
        gravity: gravity(&tree),
        forces: vec![],
        torques: vec![],
        equations: None,
        approximations: vec![],
        checks: vec![],
        speeds: None,
        constraints: Vec::new(),
        dependent: Vec::new(),
        constrained: None,
        linearizations: Vec::new(),
        isolations: Vec::new(),
        method: None,
        values: vec![],
        initial: vec![],
        tree,
    }
}

/// A pendulum in a frame turned at the imposed rate Ω (angle Ω t about z0),
/// swinging by θ about u; a rod of inertia diag(A, A, 0) at O in b.
fn pendulum_on_a_turntable() -> Model {
    let spin = p("Omega").mul(&Expr::symbol(Symbol::Time));
    let tree = FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", spin, "z0"),
            RotationSpec::new("b", ["u", "w", "z1"], "a", Expr::coord("theta", 0), "u"),
        ],
    )
    .unwrap();
    let b = tree.frame("b").unwrap();
    Model {
        title: "Pendulum on a turntable".into(),
        coordinates: declared(&["theta"]),
        parameters: declared(&["m", "g", "l", "A", "Omega"]),
        unknowns: declared(&["X", "Y", "Z"]),
        points: vec![
            fixed("O", &tree),
            offset("G", O, Vector::term(unit(&tree, "z1"), p("l"))),
        ],
        particles: vec![],
        bodies: vec![Body {
            frame: b,
            mass: p("m"),
            center: G,
            inertia: InertiaSpec {
                at: O,
                frame: b,
                matrix: diagonal(p("A"), p("A"), Expr::zero()),
            },
        }],
        joints: vec![ball_joint(&tree, O, "b")],
        gravity: gravity(&tree),
        forces: vec![],
        torques: vec![],
        equations: None,
        approximations: vec![],
        checks: vec![],
        speeds: None,
        constraints: Vec::new(),
        dependent: Vec::new(),
        constrained: None,
        linearizations: Vec::new(),
        isolations: Vec::new(),
        method: None,
        values: vec![],
        initial: vec![],
        tree,
    }
}

fn agree(model: Model, seed: u64) {
    let derivation =
        eom_mech::derive(&model).unwrap_or_else(|e| panic!("cannot derive `{}`: {e}", model.title));
    assert_accelerations_agree(&model, &derivation, CASES, seed);
}

#[test]
fn heavy_symmetric_top() {
    agree(heavy_top(), 1);
}

#[test]
fn asymmetric_heavy_top() {
    agree(asymmetric_top(), 2);
}

#[test]
fn asymmetric_heavy_top_with_inertia_at_the_center() {
    agree(asymmetric_top_inertia_at_center(), 3);
}

#[test]
fn spherical_pendulum_point_mass() {
    agree(spherical_pendulum(), 4);
}

#[test]
fn off_axis_top_with_a_force_and_a_torque() {
    agree(forced_off_axis_top(), 5);
}

#[test]
fn heavy_top_projected_on_the_body_axes() {
    agree(heavy_top_on_body_axes(), 6);
}

#[test]
fn moments_about_a_moving_body_point() {
    agree(moments_about_a_moving_point(), 7);
}

#[test]
fn pendulum_with_an_imposed_rotation() {
    agree(pendulum_on_a_turntable(), 8);
}

/// The heavy top's closed form (reference equation (2) and the integrals
/// (1), (3)) checks the numeric side itself, without the derivation.
#[test]
fn numeric_side_reproduces_the_exam_theta_equation() {
    let model = heavy_top();
    let mut derivation = eom_mech::derive(&model).unwrap();
    // Replace θ̈ by the exam's A θ̈ = m g l sin θ − (C − A) ψ̇² sin θ cos θ
    // − C ψ̇ φ̇ sin θ: the comparison must still pass.
    let th = Expr::coord("theta", 0);
    let (s, c) = (th.sin(), th.cos());
    let (psid, phid) = (Expr::coord("psi", 1), Expr::coord("phi", 1));
    let rhs = p("m") * p("g") * p("l") * &s
        - (p("C") - p("A")) * &psid * &psid * &s * &c
        - p("C") * &psid * &phid * &s;
    let theta_dd = rhs.div(&p("A")).unwrap();
    derivation.solved.cramer.as_mut().unwrap().accelerations[1] = theta_dd;
    assert_accelerations_agree(&model, &derivation, CASES, 9);
}

/// The comparison can fail: one acceleration off by one part in a million.
#[test]
#[should_panic(expected = "symbolic and numeric accelerations disagree")]
fn a_perturbed_acceleration_is_caught() {
    let model = asymmetric_top();
    let mut derivation = eom_mech::derive(&model).unwrap();
    let acc = &mut derivation.solved.cramer.as_mut().unwrap().accelerations;
    acc[1] = acc[1].mul(&Expr::frac(1_000_001, 1_000_000));
    assert_accelerations_agree(&model, &derivation, CASES, 10);
}

/// Every model of `models/`, as the language lowers it: adding a model adds
/// it to the numeric truth test.
#[test]
fn every_model_in_the_models_directory() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty());
    for (i, path) in paths.iter().enumerate() {
        let text = std::fs::read(path).unwrap();
        let checked = eom_lang::load(&path.display().to_string(), &text)
            .unwrap_or_else(|d| panic!("{}", d.render()));
        let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
        agree(model, 1000 + i as u64);
    }
}
