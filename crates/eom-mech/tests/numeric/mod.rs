//! Numeric truth: the accelerations of a [`Model`] computed in `f64` by
//! Newton–Euler, independently of the symbolic derivation, and compared
//! with the derivation's exact ones at random states.
//!
//! What is computed, from the model alone (nothing of the derivation is used
//! but its projection axes, the determinant of its mass matrix to skip
//! near-singular states, and the accelerations under test):
//!
//! - each frame's rotation matrix to the referential, R_F = R_parent ·
//!   `Rotation3::from_axis_angle(axis, angle)`, the axis being the parent's
//!   basis vector at the position of the rotation axis and the angle the
//!   rotation's `Expr` evaluated numerically; a unit vector is then column
//!   `position_in(e, born_in(e))` of R_(born_in(e));
//! - the body's angular velocity from the skew part of Ṙ·Rᵀ, Ṙ by central
//!   finite differences of R(q + q̇ s, t + s) in s;
//! - point positions from the model's offsets (each coefficient evaluated
//!   times its numeric unit vector), velocities by finite differences of
//!   the positions along the same path;
//! - the inertia operator rotated to the referential, R_F·I·R_Fᵀ, carried to
//!   the mass center by the parallel-axis theorem when given elsewhere;
//! - the angular momentum about the moment point P (any point, fixed or
//!   not): H_P = I_G·ω + PG × m v_G, and the dynamic moment
//!   D_P = dH_P/dt + v_P × m v_G with dH_P/dt = ∂H/∂q·q̇ + ∂H/∂q̇·q̈ + ∂H/∂t,
//!   the Jacobians by central finite differences (H is affine in q̇, so q̈
//!   only enters through ∂H/∂q̇·q̈);
//! - the moment about P of gravity (at the mass center), of the forces
//!   (at their points) and the torques; every joint must act at P (its
//!   reaction then has no moment there, which is asserted numerically);
//! - the n projected equations X_i·D_P = X_i·M_P, X_i the derivation's
//!   axes evaluated numerically, solved for q̈ with nalgebra.
//!
//! Finite differences: the 8th-order central stencil with h = 1e-2, both for
//! the inner derivatives (Ṙ, velocities) and for the outer Jacobians. Its
//! truncation error is ~ (h·ν)⁸/630 relative for a trigonometric function of
//! frequency ν (≈ 1e-14 for the angles and rates sampled here) and its
//! rounding error ~ ε/h for one layer, ε/h² for the nested one (≈ 1e-12),
//! three orders below the 1e-9 the comparison asks.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::ops::{Add, Mul, Sub};

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameTree, UnitVector, Vector};
use eom_mech::model::{Model, PointId, PointKind};
use eom_mech::Derivation;
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};

/// The relative tolerance of the comparison, against max(1, |q̈|∞).
pub const TOLERANCE: f64 = 1e-9;

/// The finite-difference step (in the path parameter, the coordinates, the
/// rates or time).
pub const STEP: f64 = 1e-2;

/// States whose mass matrix has |det M| below this fraction of Hadamard's
/// bound (the product of its rows' norms) are skipped as near-singular.
pub const SINGULAR: f64 = 1e-2;

/// 8th-order central stencil for f′(0): Σₖ cₖ (f(kh) − f(−kh)) / h.
const STENCIL: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];

pub fn derivative<V>(f: impl Fn(f64) -> V, h: f64) -> V
where
    V: Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    let mut acc = (f(h) - f(-h)) * STENCIL[0];
    for (k, c) in STENCIL.iter().enumerate().skip(1) {
        let s = (k + 1) as f64 * h;
        acc = acc + (f(s) - f(-s)) * *c;
    }
    acc * (1.0 / h)
}

/// SplitMix64: a small, seeded, portable generator.
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// Coordinates, rates and time: where the kinematics is evaluated.
#[derive(Clone, Debug)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub t: f64,
}

impl State {
    /// The state at s along the straight path q + q̇ s, t + s (same q̇).
    pub fn along(&self, s: f64) -> State {
        State {
            q: self
                .q
                .iter()
                .zip(&self.qd)
                .map(|(q, v)| q + v * s)
                .collect(),
            qd: self.qd.clone(),
            t: self.t + s,
        }
    }

    pub fn with_q(&self, j: usize, s: f64) -> State {
        let mut out = self.clone();
        out.q[j] += s;
        out
    }

    pub fn with_qd(&self, j: usize, s: f64) -> State {
        let mut out = self.clone();
        out.qd[j] += s;
        out
    }

    fn with_t(&self, s: f64) -> State {
        let mut out = self.clone();
        out.t += s;
        out
    }
}

/// The model with numeric parameter values.
struct Mechanics<'m> {
    model: &'m Model,
    params: HashMap<String, f64>,
    coordinates: HashMap<String, usize>,
    /// The value every unknown takes (a motor torque that the equations'
    /// projections must not see: `numeric_equations` tries two).
    unknowns: std::cell::Cell<f64>,
}

impl<'m> Mechanics<'m> {
    fn new(model: &'m Model, params: HashMap<String, f64>) -> Mechanics<'m> {
        let coordinates = model
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| (c.name.clone(), i))
            .collect();
        Mechanics {
            model,
            params,
            coordinates,
            unknowns: std::cell::Cell::new(0.0),
        }
    }

    fn tree(&self) -> &FrameTree {
        &self.model.tree
    }

    fn bind(&self, symbol: &Symbol, s: &State) -> Option<f64> {
        match symbol {
            Symbol::Param(n) => self.params.get(&**n).copied(),
            Symbol::Coord { name, order: 0 } => self.coordinates.get(&**name).map(|&i| s.q[i]),
            Symbol::Coord { name, order: 1 } => self.coordinates.get(&**name).map(|&i| s.qd[i]),
            Symbol::Time => Some(s.t),
            Symbol::Unknown(_) => Some(self.unknowns.get()),
            _ => None,
        }
    }

    fn value(&self, e: &Expr, s: &State) -> f64 {
        e.eval(&|sym| self.bind(sym, s))
            .unwrap_or_else(|err| panic!("cannot evaluate `{e}` numerically: {err}"))
    }

    /// R_F for every frame (F's components to the referential's), by
    /// frame index.
    fn rotations(&self, s: &State) -> Vec<Matrix3<f64>> {
        let tree = self.tree();
        let mut out: Vec<Matrix3<f64>> = Vec::with_capacity(tree.frame_count());
        for frame in tree.frames() {
            let r = match (tree.parent(frame), tree.rotation(frame)) {
                (Some(parent), Some((angle, axis))) => {
                    let position = tree
                        .position_in(axis, parent)
                        .expect("a rotation axis is a unit vector of the parent");
                    let axis = Unit::new_unchecked(Vector3::ith(position, 1.0));
                    let rot = Rotation3::from_axis_angle(&axis, self.value(angle, s));
                    out[parent.index()] * rot.into_inner()
                }
                _ => Matrix3::identity(),
            };
            out.push(r);
        }
        out
    }

    fn unit(&self, rotations: &[Matrix3<f64>], e: UnitVector) -> Vector3<f64> {
        let tree = self.tree();
        let born = tree.born_in(e);
        let position = tree
            .position_in(e, born)
            .expect("listed by its birth frame");
        rotations[born.index()].column(position).into_owned()
    }

    fn vector(&self, rotations: &[Matrix3<f64>], v: &Vector, s: &State) -> Vector3<f64> {
        v.terms().iter().fold(Vector3::zeros(), |acc, (e, c)| {
            acc + self.unit(rotations, *e) * self.value(c, s)
        })
    }

    /// The fixed point a point is measured from, and its position from it,
    /// on the referential's basis.
    fn position(&self, point: PointId, s: &State) -> (PointId, Vector3<f64>) {
        let rotations = self.rotations(s);
        let mut offset = Vector3::zeros();
        let mut current = point;
        for _ in 0..=self.model.points.len() {
            let p = self.model.point(current);
            match &p.kind {
                PointKind::Fixed(frame) => {
                    assert_eq!(
                        *frame,
                        self.tree().referential(),
                        "point `{}` is fixed in a moving frame",
                        p.name
                    );
                    return (current, offset);
                }
                PointKind::Offset { base, offset: o } => {
                    offset += self.vector(&rotations, o, s);
                    current = *base;
                }
            }
        }
        panic!(
            "point `{}` is defined through itself",
            self.model.point_name(point)
        )
    }

    /// The vector from `from` to `to`.
    fn relative(&self, from: PointId, to: PointId, s: &State) -> Vector3<f64> {
        let (origin_a, a) = self.position(from, s);
        let (origin_b, b) = self.position(to, s);
        assert_eq!(
            origin_a,
            origin_b,
            "`{}` and `{}` are measured from different fixed points",
            self.model.point_name(from),
            self.model.point_name(to)
        );
        b - a
    }

    fn velocity(&self, point: PointId, s: &State) -> Vector3<f64> {
        derivative(|h| self.position(point, &s.along(h)).1, STEP)
    }

    /// ω of the body from the skew part of Ṙ·Rᵀ.
    fn angular_velocity(&self, s: &State) -> Vector3<f64> {
        let body = self.model.body().frame.index();
        let r = self.rotations(s)[body];
        let r_dot = derivative(|h| self.rotations(&s.along(h))[body], STEP);
        let w = r_dot * r.transpose();
        let asymmetry = (w + w.transpose()).norm();
        assert!(
            asymmetry < 1e-9 * (1.0 + w.norm()),
            "Ṙ·Rᵀ is not skew ({asymmetry:e}): the finite differences are off"
        );
        Vector3::new(
            w[(2, 1)] - w[(1, 2)],
            w[(0, 2)] - w[(2, 0)],
            w[(1, 0)] - w[(0, 1)],
        ) * 0.5
    }

    fn mass(&self, s: &State) -> f64 {
        self.value(&self.model.body().mass, s)
    }

    /// The inertia operator about the mass center, on the referential.
    fn inertia_at_center(&self, s: &State) -> Matrix3<f64> {
        let spec = &self.model.body().inertia;
        let given = Matrix3::from_fn(|i, j| self.value(&spec.matrix[i][j], s));
        let r_f = self.rotations(s)[spec.frame.index()];
        let mut inertia = r_f * given * r_f.transpose();
        if spec.at != self.model.body().center {
            let r = self.relative(spec.at, self.model.body().center, s);
            let parallel =
                (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * self.mass(s);
            inertia -= parallel;
        }
        inertia
    }

    /// H_P = I_G ω + PG × m v_G.
    fn angular_momentum(&self, point: PointId, s: &State) -> Vector3<f64> {
        let center = self.model.body().center;
        let omega = self.angular_velocity(s);
        let pg = self.relative(point, center, s);
        self.inertia_at_center(s) * omega + pg.cross(&(self.velocity(center, s) * self.mass(s)))
    }

    /// The moment about P of every load, asserting that the joints act at P.
    fn moment(&self, point: PointId, s: &State) -> Vector3<f64> {
        let model = self.model;
        let rotations = self.rotations(s);
        let mut m = Vector3::zeros();
        for j in &model.joints {
            let r = self.relative(point, j.at, s);
            assert!(
                r.norm() < 1e-12,
                "joint at `{}` is not at the moment point `{}` (|r| = {:e}): its reaction would have a moment there",
                model.point_name(j.at),
                model.point_name(point),
                r.norm()
            );
        }
        if let Some(g) = &model.gravity {
            let weight = self.vector(&rotations, &g.direction, s)
                * (self.mass(s) * self.value(&g.magnitude, s));
            m += self.relative(point, model.body().center, s).cross(&weight);
        }
        for f in &model.forces {
            let force = self.vector(&rotations, &f.vector, s);
            m += self.relative(point, f.at, s).cross(&force);
        }
        for t in &model.torques {
            m += self.vector(&rotations, &t.vector, s);
        }
        m
    }
}

/// The numeric projected equations A·q̈ = b at a state.
struct Numeric {
    mass_matrix: DMatrix<f64>,
    forcing: DVector<f64>,
}

fn numeric_equations(mech: &Mechanics, point: PointId, axes: &[UnitVector], s: &State) -> Numeric {
    let n = s.q.len();
    let h = |st: &State| mech.angular_momentum(point, st);
    let dh_dq: Vec<Vector3<f64>> = (0..n)
        .map(|j| derivative(|e| h(&s.with_q(j, e)), STEP))
        .collect();
    let dh_dqd: Vec<Vector3<f64>> = (0..n)
        .map(|j| derivative(|e| h(&s.with_qd(j, e)), STEP))
        .collect();
    let dh_dt = derivative(|e| h(&s.with_t(e)), STEP);
    let velocity_terms = dh_dq
        .iter()
        .zip(&s.qd)
        .fold(dh_dt, |acc, (d, qd)| acc + d * *qd);
    let center = mech.model.body().center;
    let transport = mech
        .velocity(point, s)
        .cross(&(mech.velocity(center, s) * mech.mass(s)));
    let rest = mech.moment(point, s) - velocity_terms - transport;
    let rotations = mech.rotations(s);
    let x: Vec<Vector3<f64>> = axes.iter().map(|a| mech.unit(&rotations, *a)).collect();
    // The equations' projections hold no unknown (a motor torque's is
    // solved from its own projection): the loads' moment on them is the
    // same whatever value the unknowns take.
    mech.unknowns.set(1.0);
    let shifted = mech.moment(point, s);
    mech.unknowns.set(0.0);
    let unshifted = mech.moment(point, s);
    for (i, xi) in x.iter().enumerate() {
        let change = xi.dot(&(shifted - unshifted));
        assert!(
            change.abs() <= 1e-12 * (1.0 + unshifted.norm()),
            "the projection on axis {i} holds an unknown ({change:e} per unit)"
        );
    }
    Numeric {
        mass_matrix: DMatrix::from_fn(axes.len(), n, |i, j| x[i].dot(&dh_dqd[j])),
        forcing: DVector::from_fn(axes.len(), |i, _| x[i].dot(&rest)),
    }
}

fn random_parameters(model: &Model, rng: &mut SplitMix64) -> HashMap<String, f64> {
    model
        .parameters
        .iter()
        .map(|p| (p.name.clone(), rng.uniform(0.5, 2.0)))
        .collect()
}

/// Whether the inertia about the mass center is that of a real body:
/// principal moments ≥ 0 satisfying the triangle inequality.
fn realizable(mech: &Mechanics, s: &State) -> bool {
    let inertia = mech.inertia_at_center(s);
    let scale = 1e-12 * (1.0 + inertia.norm());
    let mut l: Vec<f64> = SymmetricEigen::new(inertia)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    l.sort_by(f64::total_cmp);
    mech.mass(s) > 0.0 && l[0] >= -scale && l[2] <= l[0] + l[1] + scale
}

fn hadamard_ratio(det: f64, rows: &[Vec<f64>]) -> f64 {
    let bound: f64 = rows
        .iter()
        .map(|r| r.iter().map(|x| x * x).sum::<f64>().sqrt())
        .product();
    if bound == 0.0 {
        0.0
    } else {
        det.abs() / bound
    }
}

/// Compares the derivation's accelerations with numeric Newton–Euler at
/// `cases` random states (seeded by `seed`): parameters uniform in
/// [0.5, 2] (resampled until the inertia about the mass center is that of
/// a real body: principal moments ≥ 0 satisfying the triangle inequality),
/// coordinates uniform in [−π, π], rates in [−2, 2], time in [0, 1],
/// states with |det M| < 1e-2 × Hadamard's bound skipped. Agreement to
/// [`TOLERANCE`] relative to max(1, |q̈|∞) in every component.
pub fn assert_accelerations_agree(model: &Model, derivation: &Derivation, cases: usize, seed: u64) {
    let tree = &model.tree;
    let n = model.coordinates.len();
    let accelerations = derivation
        .solved
        .accelerations()
        .expect("the derivation has no solved accelerations");
    assert_eq!(accelerations.len(), n, "one acceleration per coordinate");
    assert_eq!(derivation.equations.len(), n, "one equation per coordinate");
    let axes: Vec<UnitVector> = derivation.equations.iter().map(|e| e.axis).collect();
    let point = eom_mech::dynamics::moment_point(model);
    assert_eq!(derivation.point, point, "the derivation's moment point");
    let mut rng = SplitMix64::new(seed);
    let mut done = 0;
    let mut skipped = 0;
    let mut worst = 0.0f64;
    let mut attempts = 0;
    while done < cases {
        attempts += 1;
        assert!(
            attempts <= 100 * cases.max(1),
            "only {done} usable states in {attempts} tries ({skipped} near-singular)"
        );
        let s = State {
            q: (0..n)
                .map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI))
                .collect(),
            qd: (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect(),
            t: rng.uniform(0.0, 1.0),
        };
        let params = random_parameters(model, &mut rng);
        let mech = Mechanics::new(model, params);
        if !realizable(&mech, &s) {
            continue;
        }
        let symbolic = |e: &Expr| mech.value(e, &s);
        let det = symbolic(derivation.solved.determinant().unwrap());
        let rows: Vec<Vec<f64>> = derivation
            .solved
            .mass_matrix
            .iter()
            .map(|r| r.iter().map(symbolic).collect())
            .collect();
        if hadamard_ratio(det, &rows) < SINGULAR {
            skipped += 1;
            continue;
        }
        let numeric = numeric_equations(&mech, point, &axes, &s);
        let expected = numeric
            .mass_matrix
            .clone()
            .lu()
            .solve(&numeric.forcing)
            .expect("the numeric mass matrix is singular where the symbolic one is not");
        let got: Vec<f64> = accelerations.iter().map(symbolic).collect();
        let scale = expected.amax().max(1.0);
        let error = got
            .iter()
            .zip(expected.iter())
            .map(|(a, b)| (a - b).abs())
            .map(|d| if d.is_nan() { f64::INFINITY } else { d })
            .fold(0.0, f64::max)
            / scale;
        worst = worst.max(error);
        if error > TOLERANCE || error.is_nan() {
            let mut report = String::new();
            let _ = writeln!(
                report,
                "symbolic and numeric accelerations disagree for `{}` (seed {seed}, case {done}): relative error {error:e} > {TOLERANCE:e}",
                model.title
            );
            let mut params: Vec<_> = mech.params.iter().collect();
            params.sort_by(|a, b| a.0.cmp(b.0));
            let _ = writeln!(report, "  parameters: {params:?}");
            for (i, c) in model.coordinates.iter().enumerate() {
                let _ = writeln!(
                    report,
                    "  {0} = {1:.17}, {0}' = {2:.17}: {0}'' symbolic {3:.12e}, numeric {4:.12e}",
                    c.name, s.q[i], s.qd[i], got[i], expected[i]
                );
            }
            let _ = writeln!(report, "  t = {}", s.t);
            for (i, eq) in derivation.equations.iter().enumerate() {
                let forcing = symbolic(&derivation.solved.forcing[i]);
                let _ = writeln!(
                    report,
                    "  on {}: M row symbolic {:?} numeric {:?}; f symbolic {forcing:.12e} numeric {:.12e}",
                    tree.unit_vector_name(eq.axis),
                    rows[i],
                    numeric.mass_matrix.row(i).iter().collect::<Vec<_>>(),
                    numeric.forcing[i]
                );
            }
            panic!("{report}");
        }
        done += 1;
    }
    eprintln!(
        "`{}`: {cases} states agree (worst relative error {worst:.1e}, {skipped} near-singular skipped)",
        model.title
    );
}
