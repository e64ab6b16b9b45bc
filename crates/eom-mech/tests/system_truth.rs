//! Numeric truth for systems of bodies: for every system model of
//! `models/systems/` and `models/stability/`, the accelerations of the
//! derivation's solved form and the joint reactions it solves agree, to
//! [`TOLERANCE`] = 1e-9 relative, with an independent Newton–Euler
//! computation in `f64` (nalgebra), each body isolated, at random states.
//!
//! # What the truth side computes (`numeric/newton_euler.rs`)
//!
//! It reads the lowered model only (frame tree, points, bodies, gravity,
//! forces, torques, the joints' kinds, points and the bodies they join, the
//! chosen speeds' definitions), never the derivation's kinematics, screws,
//! Kane's partial velocities or equations:
//!
//! - **Exact kinematics.** Every symbol is given a second-order Taylor jet
//!   in a path parameter s (`numeric/jet.rs`): along the motion,
//!   q + q̇ s + q̈ s²/2 and t + s. Each frame's rotation is
//!   R_F = R_parent · (the elementary rotation about its axis by its angle)
//!   on jets, each point's position the sum of its offsets' coefficients
//!   times unit vectors (columns of the R of the frame they are born in).
//!   Then ω = axial(Ṙ Rᵀ), α = axial(R̈ Rᵀ + Ṙ Ṙᵀ), v and a of every point
//!   are the jets' first and second derivatives: exact, no finite
//!   differences. One pass with q̈ = 0 gives α₀ and a₀, one pass per
//!   coordinate (q + e_j s) the partial velocities J_ω,j and J_v,j, so that
//!   α = α₀ + Σ J_ω,j q̈_j and a = a₀ + Σ J_v,j q̈_j.
//! - **Each body isolated.** With I_G the central inertia on the
//!   referential (R·I·Rᵀ of the given matrix, by the parallel-axis theorem
//!   when given elsewhere), six equations per body:
//!   m a_G = m g + Σ F + Σ R and
//!   I_G α + ω × I_G ω = Σ GP × F + Σ τ + Σ (N + GA × R), the sums over its loads and the joints acting on it
//!   (a joint's force R at its point A and moment N on its `on` body, the
//!   opposite on its `from` body). A joint's unknowns are the wrench it can
//!   exert without working: a hinge about e any force and a moment ⊥ e, a
//!   ball joint any force, a slider along e a force ⊥ e and any moment, a
//!   weld both. A body no joint acts on is kept to its motion by the
//!   coordinates themselves (a free body's fixed mass center, the tip of a
//!   top on a table): its unknown wrench is the orthogonal complement of
//!   its partial twists (J_v,j(G); J_ω,j), a basis from the eigenvectors of
//!   Σ_j t_j t_jᵀ. The system is square (asserted) and solved, q̈ and every
//!   unknown together, by LU.
//! - **Chosen speeds.** The solved form is then in u̇: the truth's q̈ is
//!   carried to u̇ = d/ds u(q(s), q̇(s), t(s)) by the jets, and the
//!   derivation's u̇ is evaluated at the speeds' values at the state.
//!
//! The derivation's accelerations and reactions are evaluated in
//! double-double (`numeric/precise.rs`), so the comparison measures the
//! expressions, not their `f64` rounding.
//!
//! # Measure and tolerance
//!
//! Each coordinate's acceleration is weighted by √M_ii (with chosen speeds,
//! the diagonal of the speeds' mass matrix W⁻ᵀ M W⁻¹, M = Σ m J_vᵀ J_v +
//! J_ωᵀ I J_ω), so that x'' in metres and θ'' in radians are compared by
//! the generalized momentum rate they carry; the error is relative to the
//! largest of the weighted u̇ and of the parts the loads alone and the
//! velocity terms alone give (so a state where the two nearly cancel is
//! not measured against nothing). A reaction's error is relative to the sum
//! of the magnitudes of the terms the isolations balance (Σ m|a_G| + |F|,
//! and for a moment the same with the arms plus |I α| + |ω × I ω|),
//! compared on the unit vectors the joint's reaction is written on. States
//! whose mass matrix, scaled to a unit diagonal, has |det| below
//! `SINGULAR` times Hadamard's bound are skipped. Only rounding separates
//! the two sides: the worst error per model (printed by each test) is
//! 1e-15 to 1e-12 (the largest the top on the table's, whose inertia is
//! 1e-3 of its mass times its length squared), three orders or more below
//! [`TOLERANCE`]; a length or a reaction off by one part in ten million,
//! a mass by one in a million, are caught (the tests at the end).
//!
//! States are drawn as by the constrained truth (`numeric/system.rs`):
//! the model's initial state and random states with its values, then
//! random parameter sets. The numeric Lagrange equations of
//! `numeric/system.rs` (finite differences, the constrained truth's basis)
//! are checked against Newton–Euler here too, at their own 1e-6.

#[path = "numeric/jet.rs"]
mod jet;
#[path = "numeric/newton_euler.rs"]
mod newton_euler;
#[allow(dead_code)]
mod numeric;
#[path = "numeric/precise.rs"]
mod precise;
#[allow(dead_code)]
#[path = "numeric/system.rs"]
mod system;

use std::collections::HashMap;
use std::fmt::Write as _;
use std::ops::Mul;

use eom_cas::{Expr, Symbol};
use eom_mech::isolation::JointReactions;
use eom_mech::model::{Model, PointId};
use eom_mech::solved::SolvedForm;
use eom_mech::system::SystemBody;
use eom_mech::Worked;
use nalgebra::{DVector, Matrix3, Vector3};
use newton_euler::NewtonEuler;
use numeric::State;
use system::{
    hadamard_ratio, model_names, relative, report_state, seed, visit_states, weighted, Truth,
    Values, SINGULAR,
};

/// Relative tolerance of every comparison (see the module's notes).
const TOLERANCE: f64 = 1e-9;

/// What the derivation claims, as numbers at a state.
struct Claims<'d> {
    /// u̇ (q̈ without chosen speeds) at the state.
    accelerations: &'d dyn Fn(&Truth, &State) -> Vec<f64>,
    /// Their symbols, which the reactions mention when the accelerations
    /// are solved numerically (beyond three speeds).
    accelerations_of: &'d [Symbol],
    /// The joints' unknowns solved.
    reactions: &'d [JointReactions],
    /// The derived bodies, for their joint points' motion (none when only
    /// accelerations are claimed).
    bodies: &'d [SystemBody],
}

/// The worst errors met, for the summary.
#[derive(Default)]
struct Worst {
    accelerations: f64,
    reactions: f64,
    joint_points: f64,
    joint_point_checks: usize,
    states: usize,
    reaction_checks: usize,
    skipped: usize,
}

/// The truth's u̇, with the scale it is compared at and the weights.
struct Expected {
    rates: DVector<f64>,
    weights: Vec<f64>,
    scale: f64,
}

fn expected(truth: &Truth, s: &State, ne: &NewtonEuler) -> Option<Expected> {
    let n = truth.n();
    let (rates, w) = truth.speed_rates(s, ne.qdd.as_slice());
    let (bias, _) = truth.speed_rates(s, &vec![0.0; n]);
    let w_inverse = w.clone().try_inverse()?;
    let m_u = w_inverse.transpose() * &ne.mass_matrix * &w_inverse;
    let weights: Vec<f64> = (0..n).map(|i| m_u[(i, i)].max(0.0).sqrt()).collect();
    let scale = weighted(&weights, &rates)
        .max(weighted(&weights, &(&w * &ne.from_loads)))
        .max(weighted(&weights, &(&w * &ne.from_velocities + bias)));
    Some(Expected {
        rates,
        weights,
        scale,
    })
}

fn compare_at(
    truth: &Truth,
    claims: &Claims,
    s: &State,
    values: Values,
    worst: &mut Worst,
) -> bool {
    let ne = truth.newton_euler(s);
    if hadamard_ratio(&ne.mass_matrix) < SINGULAR {
        worst.skipped += 1;
        return false;
    }
    let Some(want) = expected(truth, s, &ne) else {
        worst.skipped += 1;
        return false;
    };
    let got = (claims.accelerations)(truth, s);
    assert_eq!(got.len(), truth.n(), "one acceleration per coordinate");
    let difference = DVector::from_fn(truth.n(), |i, _| got[i] - want.rates[i]);
    let error = relative(&want.weights, &difference, want.scale);
    worst.accelerations = worst.accelerations.max(error);
    if error > TOLERANCE {
        let mut report = String::new();
        let _ = writeln!(
            report,
            "symbolic and numeric accelerations disagree for `{}` ({values}): relative error {error:e} > {TOLERANCE:e}",
            truth.model.title
        );
        report_state(&mut report, truth, s);
        for (i, name) in truth.acceleration_names().iter().enumerate() {
            let _ = writeln!(
                report,
                "  {name}: derived {:.15e}, Newton–Euler (numeric) {:.15e}",
                got[i], want.rates[i]
            );
        }
        panic!("{report}");
    }
    let solved_at = |symbol: &Symbol| {
        let i = claims.accelerations_of.iter().position(|a| a == symbol)?;
        Some(got[i])
    };
    for r in claims.reactions {
        compare_reaction(truth, r, s, &solved_at, &ne, values, worst);
    }
    for b in claims.bodies {
        compare_joint_points(truth, b, s, &ne, &want.rates, values, worst);
    }
    worst.states += 1;
    true
}

/// The derivation's unknowns of one joint, in double-double, at the state.
fn derived_unknowns(
    truth: &Truth,
    reactions: &JointReactions,
    s: &State,
    solved_at: &dyn Fn(&Symbol) -> Option<f64>,
) -> HashMap<String, f64> {
    let state = truth.binding(s, &|_| None);
    let binding = |symbol: &Symbol| solved_at(symbol).or_else(|| state(symbol));
    reactions
        .values
        .iter()
        .map(|(u, e)| {
            let Symbol::Unknown(name) = u else {
                panic!("a joint's unknown is an unknown: {u:?}")
            };
            (
                name.as_str().to_string(),
                precise::eval(e, &binding).to_f64(),
            )
        })
        .collect()
}

fn compare_reaction(
    truth: &Truth,
    reactions: &JointReactions,
    s: &State,
    solved_at: &dyn Fn(&Symbol) -> Option<f64>,
    ne: &NewtonEuler,
    values: Values,
    worst: &mut Worst,
) {
    let model = truth.model;
    let joint = &model.joints[reactions.joint];
    let derived = derived_unknowns(truth, reactions, s, solved_at);
    let unknown = |u: &str| {
        Some(*derived.get(u).unwrap_or_else(|| {
            panic!(
                "the unknown `{u}` of joint {} is not solved",
                reactions.joint
            )
        }))
    };
    let truth_side = &ne.reactions[reactions.joint];
    // The derivation determines the unknowns from the components on the
    // unit vectors the joint's reaction (moment) is written on: those are
    // what it claims. A moment not written is not claimed (a hinge's moment
    // across its axis is then left out, not said to be zero).
    for (what, written, needed, scale) in [
        (
            "reaction",
            &joint.reaction,
            truth_side.force,
            truth_side.force_scale,
        ),
        (
            "moment",
            &joint.moment,
            truth_side.moment,
            truth_side.moment_scale,
        ),
    ] {
        if written.has_no_terms() {
            continue;
        }
        let k = &ne.kinematics;
        let derived_vector = truth.vector_at(k, written, s, &unknown);
        let span = projector(
            written
                .terms()
                .iter()
                .map(|(e, _)| truth.unit(&k.rotations, *e)),
        );
        let error = (span * (derived_vector - needed)).norm() / scale.max(f64::MIN_POSITIVE);
        let error = if error.is_nan() { f64::INFINITY } else { error };
        worst.reactions = worst.reactions.max(error);
        if error > TOLERANCE {
            let mut report = String::new();
            let _ = writeln!(
                report,
                "derived and numeric {what} of joint {} disagree for `{}` ({values}): relative error {error:e} > {TOLERANCE:e}",
                reactions.joint, model.title
            );
            report_state(&mut report, truth, s);
            for f in shared_forces(truth, joint.at) {
                let _ = writeln!(
                    report,
                    "  note: force `{f}` acts at {}, a point of both bodies of the joint; the truth puts it on the body farther from the referential",
                    model.point_name(joint.at)
                );
            }
            let _ = writeln!(
                report,
                "  on the referential's basis: derived {:.15?}, Newton–Euler {:.15?} (compared on the unit vectors it is written on)",
                derived_vector.as_slice(),
                needed.as_slice()
            );
            panic!("{report}");
        }
    }
    worst.reaction_checks += 1;
}

/// A derived vector at the state, its coefficients in double-double with
/// the rates' derivatives bound too: q̈ from the truth and, with chosen
/// speeds, u̇ (`rates`).
fn derived_vector(
    truth: &Truth,
    k: &newton_euler::Kinematics,
    v: &eom_frames::Vector,
    s: &State,
    qdd: &DVector<f64>,
    rates: &DVector<f64>,
) -> Vector3<f64> {
    let base = truth.binding(s, &|_| None);
    let speed = |name: &str| truth.speeds.iter().position(|(n, _)| *n == name);
    let binding = |symbol: &Symbol| match symbol {
        Symbol::Coord { name, order: 2 } => truth.coordinates.get(&**name).map(|&i| qdd[i]),
        Symbol::Coord { name, order: 1 } if speed(name).is_some() => speed(name).map(|i| rates[i]),
        _ => base(symbol),
    };
    v.terms().iter().fold(Vector3::zeros(), |acc, (e, c)| {
        acc + truth.unit(&k.rotations, *e) * precise::eval(c, &binding).to_f64()
    })
}

/// Each joint point's derived v(P, B) and a(P, B) against the body's
/// material point there in the exact kinematics: v(G) + ω × GP and
/// a(G) + α × GP + ω × (ω × GP), with the truth's accelerations.
fn compare_joint_points(
    truth: &Truth,
    b: &SystemBody,
    s: &State,
    ne: &NewtonEuler,
    rates: &DVector<f64>,
    values: Values,
    worst: &mut Worst,
) {
    let Some(frame) = b.frame else { return };
    let (k, qdd) = (&ne.kinematics, ne.qdd.as_slice());
    let (f, g) = (frame.index(), truth.point_index(b.center));
    let (w, alpha) = (k.omega[f], k.alpha(f, qdd));
    for p in &b.joint_points {
        let r = k.arm(truth, g, truth.point_index(p.point));
        let w_r = w.cross(&r);
        let velocity = k.velocity[g] + w_r;
        let acceleration = k.acceleration(g, qdd) + alpha.cross(&r) + w.cross(&w_r);
        let scales = [
            k.velocity[g].norm() + w_r.norm(),
            k.acceleration(g, qdd).norm() + alpha.norm() * r.norm() + w.norm() * w_r.norm(),
        ];
        for ((what, derived), (needed, scale)) in [("v", &p.velocity), ("a", &p.acceleration)]
            .into_iter()
            .zip([velocity, acceleration].into_iter().zip(scales))
        {
            let got = derived_vector(truth, k, derived, s, &ne.qdd, rates);
            let error = (got - needed).norm() / scale.max(f64::MIN_POSITIVE);
            let error = if error.is_nan() { f64::INFINITY } else { error };
            worst.joint_points = worst.joint_points.max(error);
            assert!(
                error <= TOLERANCE,
                "derived and numeric {what}({}, {}) disagree for `{}` ({values}): relative error {error:e} > {TOLERANCE:e}; derived {:.15?}, exact kinematics {:.15?}",
                truth.model.point_name(p.point), b.name, truth.model.title, got.as_slice(), needed.as_slice()
            );
            worst.joint_point_checks += 1;
        }
    }
}

/// The forces applied at a joint's point `at` (for a failure's report).
fn shared_forces<'m>(truth: &Truth<'m>, at: PointId) -> Vec<&'m str> {
    truth
        .model
        .forces
        .iter()
        .filter(|f| f.at == at)
        .map(|f| f.name.as_str())
        .collect()
}

/// The orthogonal projector on the span of some vectors.
fn projector(vectors: impl Iterator<Item = Vector3<f64>>) -> Matrix3<f64> {
    let columns: Vec<Vector3<f64>> = vectors.collect();
    let a = nalgebra::Matrix3xX::from_columns(&columns);
    let svd = a.svd(true, false);
    let u = svd.u.expect("U asked for");
    let mut out = Matrix3::zeros();
    for (k, sigma) in svd.singular_values.iter().enumerate() {
        if *sigma > 1e-9 {
            let column = u.column(k);
            out += column * column.transpose();
        }
    }
    out
}

/// Compares the claims with the truth side at the states of
/// [`visit_states`]; panics at the first disagreement.
fn assert_agrees(model: &Model, claims: &Claims, seed: u64) -> Worst {
    let mut worst = Worst::default();
    visit_states(model, seed, |truth, s, values| {
        compare_at(truth, claims, s, values, &mut worst)
    });
    worst
}

/// The solved form, reactions and bodies of a model's derivation.
fn derive(model: &Model) -> (SolvedForm, Vec<JointReactions>, Vec<SystemBody>) {
    match eom_mech::derive_worked(model)
        .unwrap_or_else(|e| panic!("cannot derive `{}`: {e}", model.title))
    {
        Worked::System(d) => (d.solved, d.reactions, d.bodies),
        Worked::Exam(d) => (d.solved, Vec::new(), Vec::new()),
    }
}

/// The derived accelerations as a claim, in double-double at the state:
/// the closed forms, or beyond three speeds M and f, solved by LU.
fn evaluated(solved: &SolvedForm) -> impl Fn(&Truth, &State) -> Vec<f64> + '_ {
    move |truth, s| {
        let binding = truth.binding(s, &|_| None);
        let value = |e: &Expr| precise::eval(&solved.in_speeds(e), &binding).to_f64();
        if let Some(accelerations) = solved.accelerations() {
            return accelerations.iter().map(value).collect();
        }
        let n = solved.forcing.len();
        let m = nalgebra::DMatrix::from_fn(n, n, |i, j| value(&solved.mass_matrix[i][j]));
        let f = DVector::from_iterator(n, solved.forcing.iter().map(value));
        m.lu()
            .solve(&f)
            .expect("M is regular at the states compared")
            .as_slice()
            .to_vec()
    }
}

fn assert_solved_in_speeds(model: &Model, solved: &SolvedForm) {
    let expected = model
        .speeds
        .as_ref()
        .map_or_else(|| model.coordinate_symbols(2), |sp| sp.symbols(1));
    assert_eq!(
        solved.accelerations_of, expected,
        "`{}`: the solved form is not in the speeds' rates (the coordinates' accelerations without chosen speeds)",
        model.title
    );
}

/// The whole check of one model of `models/<folder>/`.
fn check_system(folder: &str, name: &str) {
    let model = system::load(folder, name);
    let (solved, reactions, bodies) = derive(&model);
    assert_solved_in_speeds(&model, &solved);
    let accelerations = evaluated(&solved);
    let claims = Claims {
        accelerations: &accelerations,
        accelerations_of: &solved.accelerations_of,
        reactions: &reactions,
        bodies: &bodies,
    };
    let worst = assert_agrees(&model, &claims, seed(name));
    eprintln!(
        "{folder}/{name}: {} states agree (worst relative error {:.1e}), {} reaction checks (worst {:.1e}), {} joint-point v and a (worst {:.1e}), {} near-singular skipped",
        worst.states, worst.accelerations, worst.reaction_checks, worst.reactions, worst.joint_point_checks, worst.joint_points, worst.skipped
    );
    let joint_points: usize = bodies.iter().map(|b| b.joint_points.len()).sum();
    assert!(
        joint_points == 0 || worst.joint_point_checks > 0,
        "the joint points were never compared"
    );
    assert!(
        worst.reaction_checks > 0 || reactions.is_empty(),
        "the reactions were never compared"
    );
}

/// One test per system model; `SYSTEMS` lists those of `models/systems/`.
macro_rules! system_truth {
    ($($model:ident),* $(,)?) => {
        const SYSTEMS: &[&str] = &[$(stringify!($model)),*];
        $(
            #[test]
            fn $model() {
                check_system("systems", stringify!($model));
            }
        )*
    };
}

system_truth!(
    double_pendulum,
    euler_equations,
    gyroscope_gimbals,
    rod_chain,
    spacecraft_wheel,
    spatial_arm,
    top_on_table,
);

/// `models/stability/`'s one system of several bodies (the others are a
/// single body about a fixed point, derived as an exam and checked by
/// `numeric_truth.rs`, or rolling, checked by `constrained_truth.rs`).
#[test]
fn stability_double_pendulum() {
    check_system("stability", "double_pendulum");
}

/// Every other system model of `models/systems/` and `models/stability/`
/// (one added without its named test above): those that derive as a
/// system, without constraints (`constrained_truth.rs` has those).
#[test]
fn every_other_system_model() {
    let listed = |folder: &str, name: &str| match folder {
        "systems" => SYSTEMS.contains(&name),
        _ => name == "double_pendulum",
    };
    for folder in ["systems", "stability"] {
        for name in model_names(folder) {
            let model = system::load(folder, &name);
            let system = matches!(eom_mech::derive_worked(&model), Ok(Worked::System(_)));
            if listed(folder, &name) || !system || model.constrained.is_some() {
                continue;
            }
            check_system(folder, &name);
        }
    }
}

/// The two numeric truths agree: Newton–Euler (exact kinematics) and the
/// finite-difference Lagrange equations of `numeric/system.rs`, which the
/// constrained truth builds on, at their 1e-6, for every system model.
#[test]
fn newton_euler_and_numeric_lagrange_agree() {
    for name in SYSTEMS {
        let model = system::load("systems", name);
        let mut worst: f64 = 0.0;
        visit_states(&model, seed(name) ^ 1, |truth, s, _| {
            let ne = truth.newton_euler(s);
            if hadamard_ratio(&ne.mass_matrix) < SINGULAR {
                return false;
            }
            let lagrange = truth.lagrange(s);
            let Some(qdd) = lagrange.mass_matrix.clone().lu().solve(&lagrange.forcing()) else {
                return false;
            };
            let weights: Vec<f64> = (0..truth.n())
                .map(|i| ne.mass_matrix[(i, i)].sqrt())
                .collect();
            let scale = weighted(&weights, &ne.qdd)
                .max(weighted(&weights, &ne.from_loads))
                .max(weighted(&weights, &ne.from_velocities));
            let error = relative(&weights, &(&qdd - &ne.qdd), scale);
            assert!(
                error < 1e-6,
                "`{name}`: Lagrange and Newton–Euler differ by {error:e}"
            );
            worst = worst.max(error);
            true
        });
        eprintln!("{name}: Lagrange (finite differences) within {worst:.1e} of Newton–Euler");
    }
}

/// The truth side alone reproduces the published double pendulum (the
/// model's `check equation`s, solved by hand with Cramer's rule): the
/// numeric Newton–Euler equations are right independently of the
/// derivation.
#[test]
fn numeric_side_reproduces_the_published_double_pendulum() {
    let model = system::load("systems", "double_pendulum");
    let published = |truth: &Truth, s: &State| {
        let p = |n: &str| truth.params[n];
        let (m1, m2, l1, l2, g) = (p("m1"), p("m2"), p("l1"), p("l2"), p("g"));
        let (q1, q2, w1, w2) = (s.q[0], s.q[1], s.qd[0], s.qd[1]);
        let m11 = m1 * l1 * l1 / 3.0 + m2 * l1 * l1 + m2 * l1 * l2 * q2.cos() + m2 * l2 * l2 / 3.0;
        let m12 = m2 * l2 * (3.0 * l1 * q2.cos() + 2.0 * l2) / 6.0;
        let m22 = m2 * l2 * l2 / 3.0;
        let f1 = -g * l1 * m1 * q1.cos() / 2.0
            - g * l1 * m2 * q1.cos()
            - g * l2 * m2 * (q1 + q2).cos() / 2.0
            + l1 * l2 * m2 * w1 * w2 * q2.sin()
            + l1 * l2 * m2 * w2 * w2 * q2.sin() / 2.0;
        let f2 = -l2 * m2 * (g * (q1 + q2).cos() + l1 * w1 * w1 * q2.sin()) / 2.0;
        let det = m11 * m22 - m12 * m12;
        vec![(f1 * m22 - m12 * f2) / det, (m11 * f2 - m12 * f1) / det]
    };
    let claims = Claims {
        accelerations: &published,
        accelerations_of: &[],
        reactions: &[],
        bodies: &[],
    };
    assert_agrees(&model, &claims, 1);
}

/// The truth side alone, through the speeds u̇ = d/ds u, reproduces Euler's
/// equations A ω̇₁ = (B − C) ω₂ ω₃ and its companions for the speeds
/// ωᵢ = ω(1)·x̂ᵢ (the model's `check equation`s).
#[test]
fn numeric_side_reproduces_eulers_equations() {
    let model = system::load("systems", "euler_equations");
    let euler = |truth: &Truth, s: &State| {
        let p = |n: &str| truth.params[n];
        let (a, b, c) = (p("A"), p("B"), p("C"));
        let w: Vec<f64> = truth
            .speeds
            .iter()
            .map(|(_, d)| truth.value(d, s))
            .collect();
        vec![
            (b - c) * w[1] * w[2] / a,
            (c - a) * w[2] * w[0] / b,
            (a - b) * w[0] * w[1] / c,
        ]
    };
    let claims = Claims {
        accelerations: &euler,
        accelerations_of: &[],
        reactions: &[],
        bodies: &[],
    };
    assert_agrees(&model, &claims, 5);
}

/// The derived solved form with parameter `name` scaled by `factor`.
fn perturbed(solved: &SolvedForm, name: &str, factor: Expr) -> SolvedForm {
    let p = Symbol::param(name);
    let scaled = Expr::param(name).mul(&factor);
    let scale = |e: &mut Expr| {
        *e = e
            .substitute(&|s| (*s == p).then(|| scaled.clone()))
            .unwrap();
    };
    let mut out = solved.clone();
    out.mass_matrix.iter_mut().flatten().for_each(scale);
    out.forcing.iter_mut().for_each(scale);
    if let Some(c) = &mut out.cramer {
        c.accelerations.iter_mut().for_each(scale);
    }
    out
}

/// The comparison can fail: the spatial arm's derived accelerations with
/// the forearm's length l3 one part in ten million too long.
#[test]
#[should_panic(expected = "symbolic and numeric accelerations disagree")]
fn a_perturbed_parameter_in_the_derived_accelerations_is_caught() {
    let model = system::load("systems", "spatial_arm");
    let (solved, reactions, bodies) = derive(&model);
    let perturbed = perturbed(&solved, "l3", Expr::frac(10_000_001, 10_000_000));
    let accelerations = evaluated(&perturbed);
    let claims = Claims {
        accelerations: &accelerations,
        accelerations_of: &solved.accelerations_of,
        reactions: &reactions,
        bodies: &bodies,
    };
    assert_agrees(&model, &claims, 2);
}

/// The comparison can fail: the truth side fed a top one part in a
/// million heavier than the one derived.
#[test]
#[should_panic(expected = "symbolic and numeric accelerations disagree")]
fn a_wrong_mass_on_the_numeric_side_is_caught() {
    let model = system::load("systems", "top_on_table");
    let (solved, reactions, bodies) = derive(&model);
    let mut heavier = model.clone();
    heavier.bodies[0].mass = heavier.bodies[0]
        .mass
        .clone()
        .mul(&Expr::frac(1_000_001, 1_000_000));
    assert_solved_in_speeds(&model, &solved);
    let accelerations = evaluated(&solved);
    let claims = Claims {
        accelerations: &accelerations,
        accelerations_of: &solved.accelerations_of,
        reactions: &reactions,
        bodies: &bodies,
    };
    assert_agrees(&heavier, &claims, 3);
}

/// The reaction check can fail: the double pendulum's X one part in ten
/// million too large.
#[test]
#[should_panic(expected = "derived and numeric reaction of joint 1 disagree")]
fn a_perturbed_reaction_is_caught() {
    let model = system::load("systems", "double_pendulum");
    let (solved, mut reactions, bodies) = derive(&model);
    assert!(
        !reactions.is_empty(),
        "the double pendulum solves a reaction"
    );
    for r in &mut reactions {
        for (u, value) in &mut r.values {
            if *u == Symbol::unknown("X") {
                *value = value.clone().mul(&Expr::frac(10_000_001, 10_000_000));
            }
        }
    }
    assert_solved_in_speeds(&model, &solved);
    let accelerations = evaluated(&solved);
    let claims = Claims {
        accelerations: &accelerations,
        accelerations_of: &solved.accelerations_of,
        reactions: &reactions,
        bodies: &bodies,
    };
    assert_agrees(&model, &claims, 4);
}

/// The joint points' check can fail: the spatial arm's a(E, 3) one part in
/// ten million too large.
#[test]
#[should_panic(expected = "derived and numeric a(E, 3) disagree")]
fn a_perturbed_joint_point_acceleration_is_caught() {
    let model = system::load("systems", "spatial_arm");
    let (solved, reactions, mut bodies) = derive(&model);
    let elbow = model.point_named("E");
    let point = bodies
        .iter_mut()
        .find(|b| b.name == "3")
        .and_then(|b| b.joint_points.iter_mut().find(|p| Some(p.point) == elbow))
        .expect("the forearm's elbow");
    point.acceleration = point
        .acceleration
        .scale(&Expr::frac(10_000_001, 10_000_000));
    assert_solved_in_speeds(&model, &solved);
    let accelerations = evaluated(&solved);
    let claims = Claims {
        accelerations: &accelerations,
        accelerations_of: &solved.accelerations_of,
        reactions: &reactions,
        bodies: &bodies,
    };
    assert_agrees(&model, &claims, 6);
}
