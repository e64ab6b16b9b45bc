//! The numeric Lagrange side of the constrained truth
//! (`constrained_truth.rs`, which adds the constraints' multipliers) and of
//! the cross-check of the two numeric truths in `system_truth.rs`: a
//! model's pose, velocities, Jacobians, mass matrix, generalized forces and
//! velocity terms in `f64`, from the lowered model alone, and the random
//! states and parameter sets both tests draw.
//!
//! - **Pose.** Each frame's rotation matrix to the referential, R_F = R_parent
//!   · `Rotation3::from_axis_angle(axis, angle)`, and each point's position
//!   from its fixed point, summing its offsets' coefficients times their
//!   unit vectors.
//! - **Velocities and Jacobians.** Along the straight path q + q̇ s, t + s,
//!   by 8th-order central finite differences of the pose (step 1e-2 in a
//!   coordinate, 1e-2 / max(1, Σ|q̇_i|) along the path): v_P = d r_P/ds,
//!   ω_F = axial(Ṙ_F R_Fᵀ), ∂r_P/∂q_j and J_ω,j = axial(∂R_F/∂q_j · R_Fᵀ).
//! - **Lagrange.** T = Σ ½ m v_G² + ½ ω·I_G ω, the mass matrix
//!   M_ij = Σ m ∂r_G/∂q_i·∂r_G/∂q_j + J_ω,i·I_G J_ω,j, the momenta
//!   p_i = ∂T/∂q̇_i, b_i = d/ds p_i along the path, ∂T/∂q by finite
//!   differences of T, and Q_i = Σ m g·∂r_G/∂q_i + Σ F·∂r_P/∂q_i + Σ τ·J_ω,i,
//!   so that M q̈ = Q + ∂T/∂q − b. The nested differences (b, ∂T/∂q) make
//!   its rounding error about 1e-12 relative, amplified by M's conditioning:
//!   against the exact Newton–Euler truth it agrees to 1e-10 (measured in
//!   `system_truth.rs`).
//! - **Chosen speeds.** u̇ = W q̈ + c with W = ∂u/∂q̇ and c = d/ds u along the
//!   path, by finite differences of the definitions.
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, UnitVector, Vector};
use eom_mech::model::{InertiaSpec, Model, PointId, PointKind};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};

use crate::numeric::{derivative, SplitMix64, State, STEP};
/// States whose mass matrix, scaled to a unit diagonal, has |det| below
/// this fraction of Hadamard's bound are skipped.
pub const SINGULAR: f64 = 1e-3;

/// Random states with the model's values (besides its initial state).
pub const CASES: usize = 40;

/// Random parameter sets, and states with each.
pub const PARAMETER_SETS: usize = 8;
pub const STATES_PER_SET: usize = 5;

/// The axial vector of (the skew part of) a matrix: w with W x = w × x.
pub fn axial(w: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

impl State {
    /// The step in the path parameter: no angle turns by more than 4·STEP
    /// across the stencil.
    pub fn path_step(&self) -> f64 {
        STEP / self.qd.iter().map(|v| v.abs()).sum::<f64>().max(1.0)
    }
}

/// A body or a particle.
pub struct Mass<'m> {
    pub name: String,
    /// The body's frame, `None` for a particle.
    pub frame: Option<FrameId>,
    /// Index of the mass center's point in [`Truth::points`].
    pub center: usize,
    pub mass: &'m Expr,
    pub inertia: Option<&'m InertiaSpec>,
}

/// The model with numbers for its parameters.
pub struct Truth<'m> {
    pub model: &'m Model,
    pub params: HashMap<String, f64>,
    pub coordinates: HashMap<String, usize>,
    /// The chosen speeds' names and definitions in q, q̇ and t (none when
    /// the speeds are the rates).
    pub speeds: Vec<(&'m str, &'m Expr)>,
    /// Point names, in the model's order, and the fixed point each is
    /// measured from.
    pub points: Vec<(&'m str, String)>,
    pub masses: Vec<Mass<'m>>,
}

/// The numeric Lagrange equations at a state.
pub struct Lagrange {
    pub mass_matrix: DMatrix<f64>,
    /// Q.
    pub loads: DVector<f64>,
    /// ∂T/∂q − b.
    pub velocity_terms: DVector<f64>,
}

impl Lagrange {
    pub fn forcing(&self) -> DVector<f64> {
        &self.loads + &self.velocity_terms
    }
}

impl<'m> Truth<'m> {
    pub fn new(model: &'m Model, params: HashMap<String, f64>) -> Truth<'m> {
        for p in &model.parameters {
            assert!(params.contains_key(&p.name), "no value for `{}`", p.name);
        }
        let coordinates = model
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| (c.name.clone(), i))
            .collect();
        let points: Vec<(&str, String)> = model
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.as_str(), origin(model, PointId(i))))
            .collect();
        let mut masses: Vec<Mass> = model
            .bodies
            .iter()
            .map(|b| Mass {
                name: model.tree.frame_name(b.frame).to_string(),
                frame: Some(b.frame),
                center: b.center.0,
                mass: &b.mass,
                inertia: Some(&b.inertia),
            })
            .collect();
        masses.extend(model.particles.iter().map(|p| Mass {
            name: p.name.clone(),
            frame: None,
            center: p.at.0,
            mass: &p.mass,
            inertia: None,
        }));
        // Chosen speeds only: a constrained model without a `speeds`
        // statement has the rates as its speeds, and nothing to define.
        let speeds = model
            .speeds
            .as_ref()
            .filter(|sp| sp.chosen)
            .map_or_else(Vec::new, |sp| {
                sp.definitions
                    .iter()
                    .map(|d| (d.name.as_str(), &d.definition))
                    .collect()
            });
        Truth {
            model,
            params,
            coordinates,
            speeds,
            points,
            masses,
        }
    }

    pub fn n(&self) -> usize {
        self.model.coordinates.len()
    }

    /// The index of a point in [`Truth::points`] (the model's order).
    pub fn point_index(&self, point: PointId) -> usize {
        assert!(
            point.0 < self.points.len(),
            "point {point:?} is not defined"
        );
        point.0
    }

    /// The value of every symbol at the state: parameters, coordinates,
    /// rates, chosen speeds (their definitions at the state), time, and
    /// unknowns from `unknowns`.
    pub fn binding<'a>(
        &'a self,
        s: &'a State,
        unknowns: &'a dyn Fn(&str) -> Option<f64>,
    ) -> impl Fn(&Symbol) -> Option<f64> + 'a {
        move |symbol: &Symbol| match symbol {
            Symbol::Param(n) => self.params.get(&**n).copied(),
            Symbol::Coord { name, order: 0 } => match self.coordinates.get(&**name) {
                Some(&i) => Some(s.q[i]),
                // A chosen speed: its definition at the state.
                None => self
                    .speeds
                    .iter()
                    .find(|(n, _)| *n == &**name)
                    .map(|(_, d)| self.value(d, s)),
            },
            Symbol::Coord { name, order: 1 } => self.coordinates.get(&**name).map(|&i| s.qd[i]),
            Symbol::Time => Some(s.t),
            Symbol::Unknown(n) => unknowns(n),
            _ => None,
        }
    }

    /// The value of `e` at the state; unknowns from `unknowns`.
    pub fn value_with(&self, e: &Expr, s: &State, unknowns: &dyn Fn(&str) -> Option<f64>) -> f64 {
        e.eval(&self.binding(s, unknowns))
            .unwrap_or_else(|err| panic!("cannot evaluate `{e}` numerically: {err}"))
    }

    pub fn value(&self, e: &Expr, s: &State) -> f64 {
        self.value_with(e, s, &|_| None)
    }

    pub fn mass(&self, m: &Mass, s: &State) -> f64 {
        self.value(m.mass, s)
    }

    // ----- the pose: every frame's rotation and every point's position,
    // packed in one vector (9 per frame, column-major, then 3 per point) so
    // that one finite difference differentiates them all.

    pub fn frame_count(&self) -> usize {
        self.model.tree.frame_count()
    }

    pub fn pose(&self, s: &State) -> DVector<f64> {
        let tree = &self.model.tree;
        let mut rotations: Vec<Matrix3<f64>> = Vec::with_capacity(tree.frame_count());
        for frame in tree.frames() {
            assert_eq!(frame.index(), rotations.len(), "frames in index order");
            let r = match (tree.parent(frame), tree.rotation(frame)) {
                (Some(parent), Some((angle, axis))) => {
                    let position = tree
                        .position_in(axis, parent)
                        .expect("a rotation axis is a unit vector of the parent");
                    let axis = Unit::new_unchecked(Vector3::ith(position, 1.0));
                    let turn = Rotation3::from_axis_angle(&axis, self.value(angle, s));
                    rotations[parent.index()] * turn.into_inner()
                }
                _ => Matrix3::identity(),
            };
            rotations.push(r);
        }
        let frames = rotations.len();
        let mut out = DVector::zeros(9 * frames + 3 * self.points.len());
        for (k, r) in rotations.iter().enumerate() {
            out.rows_mut(9 * k, 9).copy_from_slice(r.as_slice());
        }
        for k in 0..self.points.len() {
            let r = self.position(&rotations, k, s);
            out.rows_mut(9 * frames + 3 * k, 3).copy_from(&r);
        }
        out
    }

    pub fn unit(&self, rotations: &[Matrix3<f64>], e: UnitVector) -> Vector3<f64> {
        let tree = &self.model.tree;
        let born = tree.born_in(e);
        let position = tree
            .position_in(e, born)
            .expect("listed by its birth frame");
        rotations[born.index()].column(position).into_owned()
    }

    pub fn vector_with(
        &self,
        rotations: &[Matrix3<f64>],
        v: &Vector,
        s: &State,
        unknowns: &dyn Fn(&str) -> Option<f64>,
    ) -> Vector3<f64> {
        v.terms().iter().fold(Vector3::zeros(), |acc, (e, c)| {
            acc + self.unit(rotations, *e) * self.value_with(c, s, unknowns)
        })
    }

    /// Point `k`'s position from its fixed point.
    pub fn position(&self, rotations: &[Matrix3<f64>], k: usize, s: &State) -> Vector3<f64> {
        let mut offset = Vector3::zeros();
        let mut current = PointId(k);
        loop {
            let p = self.model.point(current);
            match &p.kind {
                PointKind::Fixed(_) => return offset,
                PointKind::Offset { base, offset: o } => {
                    offset += self.vector_with(rotations, o, s, &|_| None);
                    current = *base;
                }
            }
        }
    }

    pub fn rotations_of(&self, pose: &DVector<f64>) -> Vec<Matrix3<f64>> {
        (0..self.frame_count()).map(|k| rotation(pose, k)).collect()
    }

    pub fn point_of(&self, pose: &DVector<f64>, k: usize) -> Vector3<f64> {
        let base = 9 * self.frame_count() + 3 * k;
        Vector3::new(pose[base], pose[base + 1], pose[base + 2])
    }

    /// The vector from point `from` to point `to` (indices).
    pub fn arm(&self, pose: &DVector<f64>, from: usize, to: usize) -> Vector3<f64> {
        assert_eq!(
            self.points[from].1, self.points[to].1,
            "`{}` and `{}` are measured from different fixed points",
            self.points[from].0, self.points[to].0
        );
        self.point_of(pose, to) - self.point_of(pose, from)
    }

    /// d pose / ds along the straight path: Ṙ of every frame, v of every
    /// point.
    pub fn pose_rate(&self, s: &State) -> DVector<f64> {
        derivative(|e| self.pose(&s.along(e)), s.path_step())
    }

    /// ∂ pose / ∂q_j for every j.
    pub fn pose_jacobians(&self, s: &State) -> Vec<DVector<f64>> {
        (0..self.n())
            .map(|j| derivative(|e| self.pose(&s.with_q(j, e)), STEP))
            .collect()
    }

    /// axial(dR_F · R_Fᵀ): ω_F from Ṙ, or J_ω,j from ∂R/∂q_j.
    pub fn angular(&self, pose: &DVector<f64>, d: &DVector<f64>, frame: usize) -> Vector3<f64> {
        let w = rotation(d, frame) * rotation(pose, frame).transpose();
        let asymmetry = (w + w.transpose()).norm();
        assert!(
            asymmetry < 1e-8 * (1.0 + w.norm()),
            "dR·Rᵀ is not skew ({asymmetry:e}): the finite differences are off"
        );
        axial(&w)
    }

    /// Every frame's ω then every point's v, packed (3 each).
    pub fn velocities(&self, s: &State) -> DVector<f64> {
        let pose = self.pose(s);
        let rate = self.pose_rate(s);
        let frames = self.frame_count();
        let mut out = DVector::zeros(3 * (frames + self.points.len()));
        for k in 0..frames {
            out.rows_mut(3 * k, 3)
                .copy_from(&self.angular(&pose, &rate, k));
        }
        for k in 0..self.points.len() {
            out.rows_mut(3 * (frames + k), 3)
                .copy_from(&self.point_of(&rate, k));
        }
        out
    }

    /// The central inertia of a body on the referential's basis.
    pub fn central_inertia(&self, m: &Mass, pose: &DVector<f64>, s: &State) -> Matrix3<f64> {
        let Some(spec) = m.inertia else {
            return Matrix3::zeros();
        };
        let given = Matrix3::from_fn(|i, j| self.value(&spec.matrix[i][j], s));
        let r_f = rotation(pose, spec.frame.index());
        let mut inertia = r_f * given * r_f.transpose();
        let at = self.point_index(spec.at);
        if at != m.center {
            let r = self.arm(pose, at, m.center);
            let parallel =
                (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * self.mass(m, s);
            inertia -= parallel;
        }
        inertia
    }

    /// ω of a mass (zero for a particle) from the packed velocities.
    pub fn omega_of(&self, m: &Mass, velocities: &DVector<f64>) -> Vector3<f64> {
        m.frame
            .map_or_else(Vector3::zeros, |f| triple(velocities, f.index()))
    }

    pub fn velocity_of(&self, m: &Mass, velocities: &DVector<f64>) -> Vector3<f64> {
        triple(velocities, self.frame_count() + m.center)
    }

    /// Per coordinate j, per mass: (∂r_G/∂q_j, J_ω,j).
    pub fn mass_jacobians(
        &self,
        pose: &DVector<f64>,
        jacobians: &[DVector<f64>],
    ) -> Vec<Vec<(Vector3<f64>, Vector3<f64>)>> {
        jacobians
            .iter()
            .map(|d| {
                self.masses
                    .iter()
                    .map(|m| {
                        let jv = self.point_of(d, m.center);
                        let jw = m
                            .frame
                            .map_or_else(Vector3::zeros, |f| self.angular(pose, d, f.index()));
                        (jv, jw)
                    })
                    .collect()
            })
            .collect()
    }

    pub fn kinetic_energy(&self, s: &State) -> f64 {
        let pose = self.pose(s);
        let velocities = self.velocities(s);
        self.masses
            .iter()
            .map(|m| {
                let v = self.velocity_of(m, &velocities);
                let w = self.omega_of(m, &velocities);
                let i = self.central_inertia(m, &pose, s);
                0.5 * (self.mass(m, s) * v.norm_squared() + w.dot(&(i * w)))
            })
            .sum()
    }

    /// p_i = ∂T/∂q̇_i.
    pub fn momenta(&self, s: &State) -> DVector<f64> {
        let pose = self.pose(s);
        let velocities = self.velocities(s);
        let jac = self.mass_jacobians(&pose, &self.pose_jacobians(s));
        DVector::from_fn(self.n(), |i, _| {
            self.masses
                .iter()
                .enumerate()
                .map(|(b, m)| {
                    let (jv, jw) = jac[i][b];
                    let v = self.velocity_of(m, &velocities);
                    let w = self.omega_of(m, &velocities);
                    let inertia = self.central_inertia(m, &pose, s);
                    self.mass(m, s) * jv.dot(&v) + jw.dot(&(inertia * w))
                })
                .sum()
        })
    }

    /// The speeds' rates as u̇ = W q̈ + c at the state, from the speeds'
    /// definitions u = W q̇ + b: W_ij = ∂u_i/∂q̇_j and c = d/ds u along the
    /// straight path, by finite differences. W = 1, c = 0 without chosen
    /// speeds.
    pub fn speed_map(&self, s: &State) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.n();
        if self.speeds.is_empty() {
            return (DMatrix::identity(n, n), DVector::zeros(n));
        }
        assert_eq!(self.speeds.len(), n, "one speed per coordinate");
        let u = |st: &State| {
            DVector::from_iterator(n, self.speeds.iter().map(|(_, d)| self.value(d, st)))
        };
        let mut w = DMatrix::zeros(n, n);
        for j in 0..n {
            w.set_column(j, &derivative(|e| u(&s.with_qd(j, e)), STEP));
        }
        (w, derivative(|e| u(&s.along(e)), s.path_step()))
    }

    /// The names of the accelerations compared: q'' or, with chosen
    /// speeds, u'.
    pub fn acceleration_names(&self) -> Vec<String> {
        if self.speeds.is_empty() {
            self.model
                .coordinates
                .iter()
                .map(|c| format!("{}''", c.name))
                .collect()
        } else {
            self.speeds.iter().map(|(n, _)| format!("{n}'")).collect()
        }
    }

    pub fn lagrange(&self, s: &State) -> Lagrange {
        let n = self.n();
        let pose = self.pose(s);
        let rotations = self.rotations_of(&pose);
        let jacobians = self.pose_jacobians(s);
        let jac = self.mass_jacobians(&pose, &jacobians);
        let mass_matrix = DMatrix::from_fn(n, n, |i, j| {
            self.masses
                .iter()
                .enumerate()
                .map(|(b, m)| {
                    let (vi, wi) = jac[i][b];
                    let (vj, wj) = jac[j][b];
                    let inertia = self.central_inertia(m, &pose, s);
                    self.mass(m, s) * vi.dot(&vj) + wi.dot(&(inertia * wj))
                })
                .sum()
        });
        // A load with unknowns that the derivation accepts does no work in
        // any motion, so its generalized force vanishes whatever they are:
        // give them an arbitrary value, which checks that claim too.
        let arbitrary = |_: &str| Some(1.0);
        let gravity = self.model.gravity.as_ref().map(|g| {
            self.vector_with(&rotations, &g.direction, s, &arbitrary) * self.value(&g.magnitude, s)
        });
        let mut loads = DVector::zeros(n);
        for i in 0..n {
            if let Some(g) = &gravity {
                for (b, m) in self.masses.iter().enumerate() {
                    loads[i] += self.mass(m, s) * g.dot(&jac[i][b].0);
                }
            }
            for f in &self.model.forces {
                let force = self.vector_with(&rotations, &f.vector, s, &arbitrary);
                let at = self.point_index(f.at);
                loads[i] += force.dot(&self.point_of(&jacobians[i], at));
            }
            for t in &self.model.torques {
                let torque = self.vector_with(&rotations, &t.vector, s, &arbitrary);
                loads[i] += torque.dot(&self.angular(&pose, &jacobians[i], t.on.index()));
            }
        }
        let b = derivative(|e| self.momenta(&s.along(e)), s.path_step());
        let dt_dq = DVector::from_fn(n, |j, _| {
            derivative(|e| self.kinetic_energy(&s.with_q(j, e)), STEP)
        });
        Lagrange {
            mass_matrix,
            loads,
            velocity_terms: dt_dq - b,
        }
    }
}

pub fn rotation(pose: &DVector<f64>, frame: usize) -> Matrix3<f64> {
    Matrix3::from_column_slice(&pose.as_slice()[9 * frame..9 * frame + 9])
}

pub fn triple(v: &DVector<f64>, k: usize) -> Vector3<f64> {
    Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2])
}

/// The fixed point a point is measured from.
pub fn origin(model: &Model, point: PointId) -> String {
    let mut current = point;
    for _ in 0..=model.points.len() {
        let p = model.point(current);
        match &p.kind {
            PointKind::Fixed(frame) => {
                assert_eq!(
                    *frame,
                    model.tree.referential(),
                    "point `{}` is fixed in a moving frame",
                    p.name
                );
                return p.name.clone();
            }
            PointKind::Offset { base, .. } => current = *base,
        }
    }
    panic!(
        "point `{}` is defined through itself",
        model.point_name(point)
    )
}

/// |det N| over Hadamard's bound (the product of its rows' norms) for
/// N = D^(−1/2) M D^(−1/2), D = diag M: the mass matrix with unit diagonal,
/// so that the measure does not depend on the coordinates' units (a top on
/// a table mixes 0.5 kg with 4e-4 kg·m²). Zero when a diagonal entry is not
/// positive.
pub fn hadamard_ratio(m: &DMatrix<f64>) -> f64 {
    let n = m.nrows();
    if (0..n).any(|i| m[(i, i)].is_nan() || m[(i, i)] <= 0.0) {
        return 0.0;
    }
    let normalized = DMatrix::from_fn(n, n, |i, j| m[(i, j)] / (m[(i, i)] * m[(j, j)]).sqrt());
    let bound: f64 = normalized.row_iter().map(|r| r.norm()).product();
    normalized.determinant().abs() / bound
}

/// Whether every body's central inertia is that of a real body (principal
/// moments ≥ 0 with the triangle inequality) and every mass is positive.
pub fn realizable(truth: &Truth, s: &State) -> bool {
    let pose = truth.pose(s);
    truth.masses.iter().all(|m| {
        let inertia = truth.central_inertia(m, &pose, s);
        let scale = 1e-12 * (1.0 + inertia.norm());
        let mut l: Vec<f64> = SymmetricEigen::new(inertia)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        l.sort_by(f64::total_cmp);
        truth.mass(m, s) > 0.0 && l[0] >= -scale && l[2] <= l[0] + l[1] + scale
    })
}

/// Which parameter values a run uses, for reports.
#[derive(Clone, Copy, Debug)]
pub enum Values {
    Model,
    Random(usize),
}

impl std::fmt::Display for Values {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Values::Model => write!(f, "the model's values"),
            Values::Random(k) => write!(f, "random parameter set {k}"),
        }
    }
}

pub fn report_state(report: &mut String, truth: &Truth, s: &State) {
    let mut params: Vec<_> = truth.params.iter().collect();
    params.sort_by(|a, b| a.0.cmp(b.0));
    let _ = writeln!(report, "  parameters: {params:?}");
    for (i, c) in truth.model.coordinates.iter().enumerate() {
        let _ = writeln!(
            report,
            "  {0} = {1:.17}, {0}' = {2:.17}",
            c.name, s.q[i], s.qd[i]
        );
    }
    for (name, definition) in &truth.speeds {
        let _ = writeln!(report, "  {name} = {:.17}", truth.value(definition, s));
    }
    let _ = writeln!(report, "  t = {:.17}", s.t);
}

pub fn random_state(n: usize, rng: &mut SplitMix64) -> State {
    State {
        q: (0..n)
            .map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI))
            .collect(),
        qd: (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect(),
        t: rng.uniform(0.0, 1.0),
    }
}

pub fn model_values(model: &Model, rng: &mut SplitMix64) -> HashMap<String, f64> {
    model
        .parameters
        .iter()
        .map(|p| {
            let value = model
                .values
                .iter()
                .find(|(n, _)| *n == p.name)
                .map_or_else(|| rng.uniform(0.5, 2.0), |(_, v)| v.to_f64());
            (p.name.clone(), value)
        })
        .collect()
}

pub fn initial_state(model: &Model) -> State {
    let value = |name: &str, order: u32| {
        model
            .initial
            .iter()
            .find(|(s, _)| *s == Symbol::coord(name, order))
            .map_or(0.0, |(_, v)| v.to_f64())
    };
    State {
        q: model
            .coordinates
            .iter()
            .map(|c| value(&c.name, 0))
            .collect(),
        qd: model
            .coordinates
            .iter()
            .map(|c| value(&c.name, 1))
            .collect(),
        t: 0.0,
    }
}

/// A stable seed from a model's name (FNV-1a).
pub fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The weighted ∞-norm, maxᵢ |wᵢ vᵢ|.
pub fn weighted(weights: &[f64], v: &DVector<f64>) -> f64 {
    weights
        .iter()
        .zip(v.iter())
        .map(|(w, x)| (w * x).abs())
        .fold(0.0, f64::max)
}

/// The weighted ∞-norm of a difference over `scale` (itself when the
/// scale is zero); infinite for NaN, so that it fails every comparison.
pub fn relative(weights: &[f64], difference: &DVector<f64>, scale: f64) -> f64 {
    let error = if scale > 0.0 {
        weighted(weights, difference) / scale
    } else {
        weighted(weights, difference)
    };
    if error.is_nan() {
        f64::INFINITY
    } else {
        error
    }
}

/// Calls `compare` at the model's initial state and [`CASES`] random
/// states with its values, then at [`STATES_PER_SET`] random states for
/// each of [`PARAMETER_SETS`] random parameter sets (each value uniform in
/// [0.5, 2], resampled until every body is realizable); `compare` says
/// whether the state was usable (false: skipped, near-singular), and a
/// run with too few usable states fails.
pub fn visit_states(
    model: &Model,
    seed: u64,
    mut compare: impl FnMut(&Truth, &State, Values) -> bool,
) {
    let n = model.coordinates.len();
    let mut rng = SplitMix64::new(seed);
    let values = model_values(model, &mut rng);
    let truth = Truth::new(model, values);
    compare(&truth, &initial_state(model), Values::Model);
    let mut done = 0;
    let mut attempts = 0;
    while done < CASES {
        attempts += 1;
        assert!(
            attempts <= 20 * CASES,
            "only {done} usable states in {attempts}"
        );
        if compare(&truth, &random_state(n, &mut rng), Values::Model) {
            done += 1;
        }
    }
    for set in 0..PARAMETER_SETS {
        let mut tries = 0;
        let truth = loop {
            tries += 1;
            assert!(tries <= 1000, "no realizable random parameters");
            let params = model
                .parameters
                .iter()
                .map(|p| (p.name.clone(), rng.uniform(0.5, 2.0)))
                .collect();
            let truth = Truth::new(model, params);
            if realizable(&truth, &random_state(n, &mut rng)) {
                break truth;
            }
        };
        let mut done = 0;
        let mut attempts = 0;
        while done < STATES_PER_SET {
            attempts += 1;
            assert!(
                attempts <= 20 * STATES_PER_SET,
                "only {done} usable states in {attempts}"
            );
            let s = random_state(n, &mut rng);
            if compare(&truth, &s, Values::Random(set)) {
                done += 1;
            }
        }
    }
}

/// `models/<folder>/`.
pub fn models_dir(folder: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(folder)
}

/// `models/<folder>/<name>.eom`, checked and lowered.
pub fn load(folder: &str, name: &str) -> Model {
    let path = models_dir(folder).join(format!("{name}.eom"));
    let text = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let checked = eom_lang::load(&path.display().to_string(), &text)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()))
}

/// The models' names (file stems) in `models/<folder>/`, sorted.
pub fn model_names(folder: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(models_dir(folder))
        .unwrap_or_else(|e| panic!("models/{folder}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
