//! Numeric truth for systems of bodies: for every model of `models/systems/`,
//! the accelerations of the derivation's solved form M(q)·q̈ = f(q, q̇), and
//! the joint reactions it solves, agree with an independent `f64`
//! computation at random states.
//!
//! # What the truth side computes
//!
//! It reads the lowered model only (frame tree, points, bodies, particles,
//! gravity, forces, torques, the joints' reaction vectors and which bodies
//! they join, the chosen speeds' definitions), never the derivation's
//! kinematics, screws, Kane's partial velocities or equations:
//!
//! - **Pose.** Each frame's rotation matrix to the referential, R_F = R_parent
//!   · `Rotation3::from_axis_angle(axis, angle)` (the axis is the parent's
//!   basis vector the rotation turns about, the angle its `Expr` evaluated at
//!   the state), and each point's position from its fixed point, summing its
//!   offsets' coefficients times their unit vectors (a column of the
//!   rotation matrix of the frame the unit vector is born in).
//! - **Velocities.** Along the straight path q + q̇ s, t + s (s the path
//!   parameter), by central finite differences of the pose: v_P is d r_P/ds
//!   and ω_F the axial vector of the skew matrix Ṙ_F R_Fᵀ.
//! - **Jacobians.** ∂r_P/∂q_j and J_ω,j = axial(∂R_F/∂q_j · R_Fᵀ), by central
//!   finite differences in each coordinate.
//! - **Lagrange, numerically.** With I_G the central inertia on the
//!   referential (R·I·Rᵀ of the given matrix, moved to the mass center by
//!   the parallel-axis theorem when given elsewhere),
//!   T = Σ ½ m v_G² + ½ ω·I_G ω over bodies and particles, the generalized
//!   momenta p_i = ∂T/∂q̇_i = Σ m ∂r_G/∂q_i·v_G + J_ω,i·I_G ω (exact: v and ω
//!   are affine in q̇), the mass matrix
//!   M_ij = Σ m ∂r_G/∂q_i·∂r_G/∂q_j + J_ω,i·I_G J_ω,j, and
//!   d/dt p_i = Σ_j M_ij q̈_j + b_i with b_i = d/ds p_i(q + q̇ s, q̇, t + s).
//!   Lagrange's equations d/dt ∂T/∂q̇ − ∂T/∂q = Q are then
//!   M q̈ = Q + ∂T/∂q − b, ∂T/∂q by finite differences of T, and
//!   Q_i = Σ m g·∂r_G/∂q_i + Σ F·∂r_P/∂q_i + Σ τ·J_ω,i (gravity at each mass
//!   center, each force at its point, each torque on its body's frame);
//!   solved for q̈ with nalgebra. The derivation uses Kane's method: the two
//!   share nothing but the model.
//! - **Reactions.** For each joint whose unknowns the derivation solves, the
//!   bodies on its far side (those its `on` frame reaches through the other
//!   joints), plus the particles and forces whose point is fixed in one of
//!   them (its velocity is the body's material velocity there), are
//!   isolated with Newton–Euler: with a_G = Σ_j ∂r_G/∂q_j q̈_j + d/ds v_G
//!   and α = Σ_j J_ω,j q̈_j + d/ds ω (q̈ the truth side's own),
//!   R = Σ m (a_G − g) − Σ F and, about the joint's point A,
//!   M_A = Σ [I_G α + ω × I_G ω + AG × m (a_G − g)] − Σ AP × F − Σ τ.
//!   The joint's reaction vector (and moment, when it has one) with the
//!   derivation's values of its unknowns must equal them.
//! - **Chosen speeds.** When the model chooses speeds u = W(q, t) q̇ + b(q, t)
//!   (its `speeds` statement, as lowered: each definition in q, q̇, t), the
//!   solved form is in u̇: the truth side's q̈ is carried to
//!   u̇ = W q̈ + c, W_ij = ∂u_i/∂q̇_j and c = d/ds u along the straight path,
//!   by finite differences of the definitions, and the derivation's u̇ is
//!   evaluated at the speeds' values at the state.
//!
//! # Tolerances
//!
//! Finite differences use the 8th-order central stencil with step 1e-2 in a
//! coordinate and 1e-2 / max(1, Σ|q̇_i|) in the path parameter (so that the
//! stencil sees every angle turn by at most 0.04 rad whatever the rates). Its
//! truncation error is ~(0.04)⁸/630 ≈ 1e-14 relative, its rounding error
//! ~ε/h per level (≈ 2e-14) and ~ε/h² for the two nested levels of b and
//! ∂T/∂q (≈ 2e-12), amplified by the mass matrix's conditioning. The
//! comparison asks [`TOLERANCE`] = 1e-6, the bound set for a
//! finite-difference truth (1e-9 would be for exact Jacobians): two to five
//! orders above the error met (the worst per model is printed: 1e-11 to
//! 4e-9, the largest near the spacecraft's pitch singularity), so it never
//! flakes, and one to three below what a wrong term gives (a mass off by
//! one part in a thousand, a length or a reaction component off by one
//! part in ten thousand, are caught: see the tests at the end).
//!
//! The error is measured in a unit-consistent way: each coordinate's
//! acceleration is weighted by √M_ii (with chosen speeds, the diagonal of
//! the speeds' mass matrix W⁻ᵀ M W⁻¹), so that x'' in metres and θ'' in
//! radians are compared by the generalized momentum rate they carry and the
//! measure does not change with units; and it is relative to the largest
//! of the weighted q̈, M⁻¹Q and M⁻¹(∂T/∂q − b) (the accelerations the
//! loads alone and the velocity terms alone would give), so a state where
//! the two nearly cancel does not turn finite-difference noise into a
//! failure. A reaction's error is relative to the sum of the magnitudes of
//! the terms it sums (Σ m|a_G| + Σ m|g| + Σ |F|, and for a moment the same
//! with the arms). States whose numeric mass matrix, scaled to a unit
//! diagonal, has |det| below [`SINGULAR`] times Hadamard's bound (the
//! product of its rows' norms) are skipped as near-singular, where the
//! finite-difference error is amplified.
//!
//! # States
//!
//! With the model's `values`: its `initial` state, then [`system::CASES`]
//! random states (coordinates uniform in [−π, π], rates in [−2, 2], time
//! in [0, 1]); then [`system::PARAMETER_SETS`] random parameter sets (each
//! value uniform in [0.5, 2], resampled until every body's central inertia
//! is that of a real body), [`system::STATES_PER_SET`] random states each,
//! so that equal values in the model (m1 = m2 = 1, l1 = l2 = 1) cannot hide
//! a swapped parameter. Seeded per model (SplitMix64, from the test helpers
//! of `numeric/mod.rs`).
//!
//! The pose, the Lagrange equations, the speeds' map and the states are in
//! `numeric/system.rs`, shared with `constrained_truth.rs` (which adds the
//! constraints' multipliers); the joint reactions' isolations are here.

#[allow(dead_code)]
mod numeric;
#[allow(dead_code)]
#[path = "numeric/system.rs"]
mod system;

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;
use std::ops::Mul;

use eom_cas::{Expr, Symbol};
use eom_frames::FrameId;
use eom_mech::isolation::JointReactions;
use eom_mech::model::Model;
use eom_mech::solved::SolvedForm;
use eom_mech::Worked;
use nalgebra::{DVector, Matrix3, Vector3};
use numeric::{derivative, State};
use system::{
    hadamard_ratio, model_names, relative, report_state, seed, triple, visit_states, weighted,
    Mass, Truth, Values, SINGULAR,
};

/// Relative tolerance of every comparison (see the module's notes).
const TOLERANCE: f64 = 1e-6;

/// What the truth side needs for the joint reactions.
impl Truth<'_> {
    /// Whether the point `k` is fixed in the body of mass `m`: its velocity
    /// is the body's material velocity there, v_G + ω × GP (the state's
    /// rates are random, so a relative motion would show).
    fn fixed_in(&self, k: usize, m: &Mass, pose: &DVector<f64>, velocities: &DVector<f64>) -> bool {
        let Some(_) = m.frame else { return false };
        let w = self.omega_of(m, velocities);
        let gp = self.arm(pose, m.center, k);
        let material = self.velocity_of(m, velocities) + w.cross(&gp);
        let v = triple(velocities, self.frame_count() + k);
        let scale = 1.0 + v.norm() + material.norm();
        (v - material).norm() < 1e-8 * scale
    }

    /// Newton–Euler of the bodies on the far side of joint `index`: the
    /// reaction force and its moment about the joint's point that the
    /// isolated part needs, with their scales, and the bodies isolated.
    fn isolation(&self, index: usize, s: &State, qdd: &DVector<f64>) -> Isolation {
        let model = self.model;
        let joint = &model.joints[index];
        let side = far_side(model, index);
        let pose = self.pose(s);
        let rotations = self.rotations_of(&pose);
        let velocities = self.velocities(s);
        let accelerations0 = derivative(|e| self.velocities(&s.along(e)), s.path_step());
        let jacobians = self.pose_jacobians(s);
        let jac = self.mass_jacobians(&pose, &jacobians);
        let bodies: Vec<&Mass> = self
            .masses
            .iter()
            .filter(|m| m.frame.is_some_and(|f| side.contains(&f)))
            .collect();
        let in_side = |k: usize| {
            bodies
                .iter()
                .any(|b| self.fixed_in(k, b, &pose, &velocities))
        };
        let particles: Vec<&Mass> = self
            .masses
            .iter()
            .filter(|m| m.frame.is_none() && in_side(m.center))
            .collect();
        let a = self.point_index(&joint.at);
        let g = self
            .model
            .gravity
            .as_ref()
            .map_or_else(Vector3::zeros, |g| {
                self.vector_with(&rotations, &g.direction, s, &|_| None)
                    * self.value(&g.magnitude, s)
            });
        let mut out = Isolation {
            bodies: bodies.iter().map(|b| b.name.clone()).collect(),
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
            force_scale: 0.0,
            moment_scale: 0.0,
        };
        for m in bodies.iter().chain(&particles) {
            let b = self
                .masses
                .iter()
                .position(|x| std::ptr::eq(x, *m))
                .expect("one of the masses");
            let (mut a_g, mut alpha) = (
                self.velocity_of(m, &accelerations0),
                self.omega_of(m, &accelerations0),
            );
            for (j, q) in qdd.iter().enumerate() {
                a_g += jac[j][b].0 * *q;
                alpha += jac[j][b].1 * *q;
            }
            let mass = self.mass(m, s);
            let w = self.omega_of(m, &velocities);
            let inertia = self.central_inertia(m, &pose, s);
            let arm = self.arm(&pose, a, m.center);
            let inertial = a_g * mass;
            let weight = g * mass;
            let spin = inertia * alpha + w.cross(&(inertia * w));
            out.force += inertial - weight;
            out.moment += spin + arm.cross(&(inertial - weight));
            out.force_scale += inertial.norm() + weight.norm();
            out.moment_scale += spin.norm() + arm.norm() * (inertial.norm() + weight.norm());
        }
        for f in &model.forces {
            let k = self.point_index(&f.at);
            if !in_side(k) {
                continue;
            }
            let force = self.vector_with(&rotations, &f.vector, s, &|u| {
                panic!("force `{}` has the unknown `{u}` in an isolation", f.name)
            });
            let arm = self.arm(&pose, a, k);
            out.force -= force;
            out.moment -= arm.cross(&force);
            out.force_scale += force.norm();
            out.moment_scale += arm.norm() * force.norm();
        }
        for t in model.torques.iter().filter(|t| side.contains(&t.on)) {
            let torque = self.vector_with(&rotations, &t.vector, s, &|_| None);
            out.moment -= torque;
            out.moment_scale += torque.norm();
        }
        out
    }
}

/// What an isolated part needs from its joint.
struct Isolation {
    bodies: Vec<String>,
    force: Vector3<f64>,
    moment: Vector3<f64>,
    force_scale: f64,
    moment_scale: f64,
}

/// The frames the `on` side of joint `index` reaches through the other
/// joints.
fn far_side(model: &Model, index: usize) -> BTreeSet<FrameId> {
    let mut side = BTreeSet::from([model.joints[index].on]);
    loop {
        let before = side.len();
        for (k, j) in model.joints.iter().enumerate() {
            if k != index && (side.contains(&j.from) || side.contains(&j.on)) {
                side.insert(j.from);
                side.insert(j.on);
            }
        }
        if side.len() == before {
            break;
        }
    }
    assert!(
        !side.contains(&model.tree.referential()) && !side.contains(&model.joints[index].from),
        "joint {index}'s far side reaches its near side: it cannot be isolated"
    );
    side
}

/// What the derivation claims, as numbers at a state.
struct Claims<'d> {
    /// q̈ at the state, given the parameter values.
    accelerations: &'d dyn Fn(&Truth, &State) -> Vec<f64>,
    /// The joints' unknowns solved.
    reactions: &'d [JointReactions],
    /// For the report: M and f as derived.
    solved: Option<&'d SolvedForm>,
}

/// The worst errors met, for the summary.
#[derive(Default)]
struct Worst {
    accelerations: f64,
    reactions: f64,
    states: usize,
    reaction_checks: usize,
    skipped: usize,
}

fn compare_at(
    truth: &Truth,
    claims: &Claims,
    s: &State,
    values: Values,
    worst: &mut Worst,
) -> bool {
    let model = truth.model;
    let n = truth.n();
    let lagrange = truth.lagrange(s);
    let m = &lagrange.mass_matrix;
    if hadamard_ratio(m) < SINGULAR {
        worst.skipped += 1;
        return false;
    }
    let lu = m.clone().lu();
    let solve = |b: &DVector<f64>| {
        lu.solve(b)
            .expect("a regular mass matrix (Hadamard ratio checked)")
    };
    let qdd = solve(&lagrange.forcing());
    // In the speeds (u̇ = W q̈ + c; the identity when they are the rates),
    // where the derivation's solved form is, with the speeds' mass matrix
    // M_u = W⁻ᵀ M W⁻¹ for the weights.
    let (w, c) = truth.speed_map(s);
    let Some(w_inverse) = w.clone().try_inverse() else {
        worst.skipped += 1;
        return false;
    };
    let expected = &w * &qdd + &c;
    let from_loads = &w * solve(&lagrange.loads);
    let from_velocities = &w * solve(&lagrange.velocity_terms) + &c;
    let m_u = w_inverse.transpose() * m * &w_inverse;
    let got = (claims.accelerations)(truth, s);
    assert_eq!(got.len(), n, "one acceleration per coordinate");
    let weight: Vec<f64> = (0..n).map(|i| m_u[(i, i)].max(0.0).sqrt()).collect();
    let scale = weighted(&weight, &expected)
        .max(weighted(&weight, &from_loads))
        .max(weighted(&weight, &from_velocities));
    let difference = DVector::from_fn(n, |i, _| got[i] - expected[i]);
    let error = relative(&weight, &difference, scale);
    worst.accelerations = worst.accelerations.max(error);
    if error > TOLERANCE {
        let mut report = String::new();
        let _ = writeln!(
            report,
            "symbolic and numeric accelerations disagree for `{}` ({values}): relative error {error:e} > {TOLERANCE:e}",
            model.title
        );
        report_state(&mut report, truth, s);
        for (i, name) in truth.acceleration_names().iter().enumerate() {
            let _ = writeln!(
                report,
                "  {name}: derived {:.12e}, Lagrange (numeric) {:.12e}",
                got[i], expected[i]
            );
        }
        if let Some(solved) = claims.solved {
            // M_u u̇ = f_u with f_u = W⁻ᵀ (f + M W⁻¹ c): Kane's rows.
            let f_u = w_inverse.transpose() * (lagrange.forcing() + m * &w_inverse * &c);
            let value = |e: &Expr| truth.value(e, s);
            for i in 0..n {
                let row: Vec<f64> = solved.mass_matrix[i].iter().map(value).collect();
                let _ = writeln!(
                    report,
                    "  row {i}: M derived {row:.9?} numeric {:.9?}; f derived {:.9e} numeric {:.9e}",
                    m_u.row(i).iter().collect::<Vec<_>>(),
                    value(&solved.forcing[i]),
                    f_u[i]
                );
            }
        }
        panic!("{report}");
    }
    for r in claims.reactions {
        compare_reaction(truth, r, s, &qdd, values, worst);
    }
    worst.states += 1;
    true
}

fn compare_reaction(
    truth: &Truth,
    reactions: &JointReactions,
    s: &State,
    qdd: &DVector<f64>,
    values: Values,
    worst: &mut Worst,
) {
    let model = truth.model;
    let joint = &model.joints[reactions.joint];
    let derived: HashMap<String, f64> = reactions
        .values
        .iter()
        .map(|(u, e)| {
            let Symbol::Unknown(name) = u else {
                panic!("a joint's unknown is an unknown: {u:?}")
            };
            (name.as_str().to_string(), truth.value(e, s))
        })
        .collect();
    let isolation = truth.isolation(reactions.joint, s, qdd);
    let mut ours = isolation.bodies.clone();
    let mut theirs = reactions.isolated.clone();
    ours.sort();
    theirs.sort();
    assert_eq!(
        ours, theirs,
        "`{}`: joint {} isolates other bodies than the derivation's",
        model.title, reactions.joint
    );
    let pose = truth.pose(s);
    let rotations = truth.rotations_of(&pose);
    let unknown = |u: &str| {
        Some(*derived.get(u).unwrap_or_else(|| {
            panic!(
                "the unknown `{u}` of joint {} is not solved",
                reactions.joint
            )
        }))
    };
    // The derivation determines the unknowns from the components on the
    // unit vectors the joint's reaction (moment) is written on: those are
    // what it claims. A moment not written is not claimed (a hinge's moment
    // across its axis is then left out, not said to be zero).
    for (what, written, needed, scale) in [
        (
            "reaction",
            &joint.reaction,
            isolation.force,
            isolation.force_scale,
        ),
        (
            "moment",
            &joint.moment,
            isolation.moment,
            isolation.moment_scale,
        ),
    ] {
        if written.has_no_terms() {
            continue;
        }
        let derived_vector = truth.vector_with(&rotations, written, s, &unknown);
        let span = projector(
            written
                .terms()
                .iter()
                .map(|(e, _)| truth.unit(&rotations, *e)),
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
            let mut unknowns: Vec<_> = derived.iter().collect();
            unknowns.sort_by(|a, b| a.0.cmp(b.0));
            let _ = writeln!(report, "  derived unknowns: {unknowns:?}");
            let _ = writeln!(
                report,
                "  on the referential's basis: derived {:.12?}, Newton–Euler of {:?} {:.12?} (compared on the unit vectors it is written on)",
                derived_vector.as_slice(),
                isolation.bodies,
                needed.as_slice()
            );
            panic!("{report}");
        }
    }
    worst.reaction_checks += 1;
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

fn load(name: &str) -> Model {
    system::load("systems", name)
}

/// The solved form and reactions of a model's derivation.
fn derive(model: &Model) -> (SolvedForm, Vec<JointReactions>) {
    match eom_mech::derive_worked(model)
        .unwrap_or_else(|e| panic!("cannot derive `{}`: {e}", model.title))
    {
        Worked::System(d) => (d.solved, d.reactions),
        Worked::Exam(d) => (d.solved, Vec::new()),
    }
}

/// The derived accelerations as a claim: each evaluated at the state.
fn evaluated(accelerations: &[Expr]) -> impl Fn(&Truth, &State) -> Vec<f64> + '_ {
    move |truth, s| accelerations.iter().map(|e| truth.value(e, s)).collect()
}

fn solved_accelerations<'a>(model: &Model, solved: &'a SolvedForm) -> &'a [Expr] {
    let expected = model
        .speeds
        .as_ref()
        .map_or_else(|| model.coordinate_symbols(2), |sp| sp.symbols(1));
    assert_eq!(
        solved.accelerations_of, expected,
        "`{}`: the solved form is not in the speeds' rates (the coordinates' accelerations without chosen speeds)",
        model.title
    );
    solved
        .accelerations
        .as_deref()
        .unwrap_or_else(|| panic!("`{}`: no solved accelerations", model.title))
}

/// The whole check of one model of `models/systems/`.
fn check_system(name: &str) {
    let model = load(name);
    let (solved, reactions) = derive(&model);
    let accelerations = evaluated(solved_accelerations(&model, &solved));
    let claims = Claims {
        accelerations: &accelerations,
        reactions: &reactions,
        solved: Some(&solved),
    };
    let worst = assert_agrees(&model, &claims, seed(name));
    eprintln!(
        "{name}: {} states agree (worst relative error {:.1e}), {} reaction checks (worst {:.1e}), {} near-singular skipped",
        worst.states, worst.accelerations, worst.reaction_checks, worst.reactions, worst.skipped
    );
}

/// One test per model of `models/systems/`; `SYSTEMS` lists them all.
macro_rules! system_truth {
    ($($model:ident),* $(,)?) => {
        const SYSTEMS: &[&str] = &[$(stringify!($model)),*];
        $(
            #[test]
            fn $model() {
                check_system(stringify!($model));
            }
        )*
    };
}

system_truth!(
    double_pendulum,
    euler_equations,
    gyroscope_gimbals,
    spacecraft_wheel,
    spatial_arm,
    top_on_table,
);

/// A model added to `models/systems/` must come with its test above.
#[test]
fn every_system_model_has_a_truth_test() {
    let files: BTreeSet<String> = model_names("systems").into_iter().collect();
    let tested: BTreeSet<String> = SYSTEMS.iter().map(|s| s.to_string()).collect();
    let untested: Vec<_> = files.difference(&tested).collect();
    let missing: Vec<_> = tested.difference(&files).collect();
    assert!(
        untested.is_empty() && missing.is_empty(),
        "models/systems without a `system_truth!` entry: {untested:?}; entries without a model: {missing:?}"
    );
}

/// The truth side alone reproduces the published double pendulum (the
/// model's `check equation`s, solved by hand with Cramer's rule): the
/// numeric Lagrange equations are right independently of the derivation.
#[test]
fn numeric_side_reproduces_the_published_double_pendulum() {
    let model = load("double_pendulum");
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
        reactions: &[],
        solved: None,
    };
    assert_agrees(&model, &claims, 1);
}

/// The truth side alone, through the speeds' map u̇ = W q̈ + c, reproduces
/// Euler's equations A ω̇₁ = (B − C) ω₂ ω₃ and its companions for the speeds
/// ωᵢ = ω(1)·x̂ᵢ (the model's `check equation`s).
#[test]
fn numeric_side_reproduces_eulers_equations() {
    let model = load("euler_equations");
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
        reactions: &[],
        solved: None,
    };
    assert_agrees(&model, &claims, 5);
}

/// The comparison can fail: the spatial arm's derived accelerations with
/// the forearm's length l3 one part in ten thousand too long.
#[test]
#[should_panic(expected = "symbolic and numeric accelerations disagree")]
fn a_perturbed_parameter_in_the_derived_accelerations_is_caught() {
    let model = load("spatial_arm");
    let (solved, reactions) = derive(&model);
    let l3 = Symbol::param("l3");
    let longer = Expr::param("l3").mul(&Expr::frac(10_001, 10_000));
    let perturbed: Vec<Expr> = solved_accelerations(&model, &solved)
        .iter()
        .map(|e| {
            e.substitute(&|s| (*s == l3).then(|| longer.clone()))
                .unwrap()
        })
        .collect();
    let accelerations = evaluated(&perturbed);
    let claims = Claims {
        accelerations: &accelerations,
        reactions: &reactions,
        solved: None,
    };
    assert_agrees(&model, &claims, 2);
}

/// The comparison can fail: the truth side fed a top one part in a
/// thousand heavier than the one derived.
#[test]
#[should_panic(expected = "symbolic and numeric accelerations disagree")]
fn a_wrong_mass_on_the_numeric_side_is_caught() {
    let model = load("top_on_table");
    let (solved, reactions) = derive(&model);
    let mut heavier = model.clone();
    heavier.bodies[0].mass = heavier.bodies[0].mass.clone().mul(&Expr::frac(1001, 1000));
    let accelerations = evaluated(solved_accelerations(&model, &solved));
    let claims = Claims {
        accelerations: &accelerations,
        reactions: &reactions,
        solved: Some(&solved),
    };
    assert_agrees(&heavier, &claims, 3);
}

/// The reaction check can fail: the double pendulum's X one part in ten
/// thousand too large.
#[test]
#[should_panic(expected = "derived and numeric reaction of joint 1 disagree")]
fn a_perturbed_reaction_is_caught() {
    let model = load("double_pendulum");
    let (solved, mut reactions) = derive(&model);
    assert!(
        !reactions.is_empty(),
        "the double pendulum solves a reaction"
    );
    for r in &mut reactions {
        for (u, value) in &mut r.values {
            if *u == Symbol::unknown("X") {
                *value = value.clone().mul(&Expr::frac(10_001, 10_000));
            }
        }
    }
    let accelerations = evaluated(solved_accelerations(&model, &solved));
    let claims = Claims {
        accelerations: &accelerations,
        reactions: &reactions,
        solved: Some(&solved),
    };
    assert_agrees(&model, &claims, 4);
}
