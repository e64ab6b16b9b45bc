//! The numeric Newton–Euler side of the systems' truth test: from the
//! lowered model's frame tree and points alone, every frame's rotation,
//! angular velocity and acceleration and every point's velocity and
//! acceleration, with exact derivatives (second-order jets, `jet.rs`);
//! then each body isolated, m a_G = F + reactions and
//! I_G α + ω × I_G ω = M_G + reactions' moments, the joints' reactions
//! and the accelerations solved together as one linear system (nalgebra).
//! `system_truth.rs`'s module comment explains the method.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, UnitVector, Vector};
use eom_mech::model::{JointKind, PointId, PointKind};
use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3, Vector6};

use crate::jet::{self, Jet};
use crate::numeric::State;
use crate::system::{axial, Mass, Truth};

type JetMatrix = [[Jet; 3]; 3];
type JetVector = [Jet; 3];

/// The jets given to the coordinates, rates and time: a path through the
/// state.
struct Path {
    q: Vec<Jet>,
    qd: Vec<Jet>,
    t: Jet,
}

impl Path {
    /// q + q̇ s + q̈ s²/2, q̇ + q̈ s, t + s: the motion itself.
    fn motion(s: &State, qdd: &[f64]) -> Path {
        Path {
            q: (0..s.q.len())
                .map(|i| Jet::new(s.q[i], s.qd[i], qdd[i]))
                .collect(),
            qd: (0..s.q.len())
                .map(|i| Jet::new(s.qd[i], qdd[i], 0.0))
                .collect(),
            t: Jet::new(s.t, 1.0, 0.0),
        }
    }

    /// q + e_j s, everything else held: first derivatives are ∂/∂q_j.
    fn coordinate(s: &State, j: usize) -> Path {
        let mut p = Path::held(s);
        p.q[j].d = 1.0;
        p
    }

    /// q̇ + e_j s, everything else held: first derivatives are ∂/∂q̇_j.
    fn rate(s: &State, j: usize) -> Path {
        let mut p = Path::held(s);
        p.qd[j].d = 1.0;
        p
    }

    fn held(s: &State) -> Path {
        Path {
            q: s.q.iter().map(|v| Jet::constant(*v)).collect(),
            qd: s.qd.iter().map(|v| Jet::constant(*v)).collect(),
            t: Jet::constant(s.t),
        }
    }
}

/// Exact kinematics at a state: per frame R, ω, α with q̈ = 0, and
/// J_ω,j = ∂ω/∂q̇_j; per point its position (from its fixed point), v, a
/// with q̈ = 0, and J_v,j = ∂v/∂q̇_j (= ∂r/∂q_j). With q̈, α = α₀ + Σ J_ω,j q̈_j
/// and a = a₀ + Σ J_v,j q̈_j.
pub struct Kinematics {
    pub rotations: Vec<Matrix3<f64>>,
    pub omega: Vec<Vector3<f64>>,
    pub alpha0: Vec<Vector3<f64>>,
    pub j_omega: Vec<Vec<Vector3<f64>>>,
    pub positions: Vec<Vector3<f64>>,
    pub velocity: Vec<Vector3<f64>>,
    pub acceleration0: Vec<Vector3<f64>>,
    pub j_velocity: Vec<Vec<Vector3<f64>>>,
}

impl Kinematics {
    /// α of frame `f` with the accelerations `qdd`.
    pub fn alpha(&self, f: usize, qdd: &[f64]) -> Vector3<f64> {
        combine(self.alpha0[f], &self.j_omega[f], qdd)
    }

    /// a of point `k` with the accelerations `qdd`.
    pub fn acceleration(&self, k: usize, qdd: &[f64]) -> Vector3<f64> {
        combine(self.acceleration0[k], &self.j_velocity[k], qdd)
    }

    /// The vector from point `from` to point `to`.
    pub fn arm(&self, truth: &Truth, from: usize, to: usize) -> Vector3<f64> {
        assert_eq!(
            truth.points[from].1, truth.points[to].1,
            "`{}` and `{}` are measured from different fixed points",
            truth.points[from].0, truth.points[to].0
        );
        self.positions[to] - self.positions[from]
    }
}

fn combine(base: Vector3<f64>, columns: &[Vector3<f64>], x: &[f64]) -> Vector3<f64> {
    columns.iter().zip(x).fold(base, |acc, (c, v)| acc + c * *v)
}

fn value(j: &JetVector) -> Vector3<f64> {
    Vector3::new(j[0].v, j[1].v, j[2].v)
}

fn first(j: &JetVector) -> Vector3<f64> {
    Vector3::new(j[0].d, j[1].d, j[2].d)
}

fn second(j: &JetVector) -> Vector3<f64> {
    Vector3::new(j[0].dd, j[1].dd, j[2].dd)
}

fn matrix(m: &JetMatrix, part: fn(&Jet) -> f64) -> Matrix3<f64> {
    Matrix3::from_fn(|i, k| part(&m[i][k]))
}

/// R_parent · (the elementary rotation by `angle` about basis vector
/// `axis`), on jets.
fn turn(parent: &JetMatrix, axis: usize, angle: Jet) -> JetMatrix {
    let (c, s) = (angle.cos(), angle.sin());
    let (o, z) = (Jet::ONE, Jet::ZERO);
    let e = match axis {
        0 => [[o, z, z], [z, c, -s], [z, s, c]],
        1 => [[c, z, s], [z, o, z], [-s, z, c]],
        _ => [[c, -s, z], [s, c, z], [z, z, o]],
    };
    let mut out = [[Jet::ZERO; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = (0..3).fold(Jet::ZERO, |acc, l| acc + parent[i][l] * e[l][k]);
        }
    }
    out
}

impl Truth<'_> {
    fn jet_of(&self, e: &Expr, path: &Path) -> Jet {
        jet::eval(e, &|symbol| match symbol {
            Symbol::Param(n) => self.params.get(&**n).map(|v| Jet::constant(*v)),
            Symbol::Coord { name, order } => {
                let i = *self.coordinates.get(&**name)?;
                match order {
                    0 => Some(path.q[i]),
                    1 => Some(path.qd[i]),
                    _ => None,
                }
            }
            Symbol::Time => Some(path.t),
            _ => None,
        })
    }

    /// Every frame's rotation and every point's position, on jets.
    fn pose_jets(&self, path: &Path) -> (Vec<JetMatrix>, Vec<JetVector>) {
        let tree = &self.model.tree;
        let identity = [
            [Jet::ONE, Jet::ZERO, Jet::ZERO],
            [Jet::ZERO, Jet::ONE, Jet::ZERO],
            [Jet::ZERO, Jet::ZERO, Jet::ONE],
        ];
        let mut rotations: Vec<JetMatrix> = Vec::with_capacity(tree.frame_count());
        for frame in tree.frames() {
            assert_eq!(frame.index(), rotations.len(), "frames in index order");
            let r = match (tree.parent(frame), tree.rotation(frame)) {
                (Some(parent), Some((angle, axis))) => {
                    let position = tree
                        .position_in(axis, parent)
                        .expect("a rotation axis is a unit vector of the parent");
                    turn(
                        &rotations[parent.index()],
                        position,
                        self.jet_of(angle, path),
                    )
                }
                _ => identity,
            };
            rotations.push(r);
        }
        let points = (0..self.points.len())
            .map(|k| self.position_jet(&rotations, k, path))
            .collect();
        (rotations, points)
    }

    fn unit_jet(&self, rotations: &[JetMatrix], e: UnitVector) -> JetVector {
        let tree = &self.model.tree;
        let born = tree.born_in(e);
        let column = tree
            .position_in(e, born)
            .expect("listed by its birth frame");
        let r = &rotations[born.index()];
        [r[0][column], r[1][column], r[2][column]]
    }

    fn position_jet(&self, rotations: &[JetMatrix], k: usize, path: &Path) -> JetVector {
        let mut out = [Jet::ZERO; 3];
        let mut current = PointId(k);
        loop {
            let p = self.model.point(current);
            match &p.kind {
                PointKind::Fixed(_) => return out,
                PointKind::Offset { base, offset } => {
                    for (e, c) in offset.terms() {
                        let (u, c) = (self.unit_jet(rotations, *e), self.jet_of(c, path));
                        for i in 0..3 {
                            out[i] = out[i] + u[i] * c;
                        }
                    }
                    current = *base;
                }
            }
        }
    }

    /// The exact kinematics at `s`: one pass along the motion with q̈ = 0
    /// and one per coordinate for the partial velocities.
    pub fn kinematics(&self, s: &State) -> Kinematics {
        let n = self.n();
        let (rotations, points) = self.pose_jets(&Path::motion(s, &vec![0.0; n]));
        let partials: Vec<_> = (0..n)
            .map(|j| self.pose_jets(&Path::coordinate(s, j)))
            .collect();
        let r: Vec<Matrix3<f64>> = rotations.iter().map(|m| matrix(m, |j| j.v)).collect();
        let skew = |d: Matrix3<f64>, f: usize| {
            let w = d * r[f].transpose();
            let asymmetry = (w + w.transpose()).norm();
            assert!(
                asymmetry < 1e-12 * (1.0 + w.norm()),
                "dR·Rᵀ is not skew ({asymmetry:e})"
            );
            axial(&w)
        };
        let frames = 0..rotations.len();
        Kinematics {
            omega: frames
                .clone()
                .map(|f| skew(matrix(&rotations[f], |j| j.d), f))
                .collect(),
            // d/dt (Ṙ Rᵀ) = R̈ Rᵀ + Ṙ Ṙᵀ, the second term symmetric.
            alpha0: frames
                .clone()
                .map(|f| {
                    let rd = matrix(&rotations[f], |j| j.d);
                    axial(
                        &(matrix(&rotations[f], |j| j.dd) * r[f].transpose() + rd * rd.transpose()),
                    )
                })
                .collect(),
            j_omega: frames
                .map(|f| {
                    partials
                        .iter()
                        .map(|(rs, _)| skew(matrix(&rs[f], |j| j.d), f))
                        .collect()
                })
                .collect(),
            positions: points.iter().map(value).collect(),
            velocity: points.iter().map(first).collect(),
            acceleration0: points.iter().map(second).collect(),
            j_velocity: (0..points.len())
                .map(|k| partials.iter().map(|(_, ps)| first(&ps[k])).collect())
                .collect(),
            rotations: r,
        }
    }

    /// A vector of the model on the referential's basis; unknowns from
    /// `unknowns`.
    pub fn vector_at(
        &self,
        k: &Kinematics,
        v: &Vector,
        s: &State,
        unknowns: &dyn Fn(&str) -> Option<f64>,
    ) -> Vector3<f64> {
        self.vector_with(&k.rotations, v, s, unknowns)
    }

    /// The central inertia of a body on the referential's basis.
    fn inertia_at(&self, m: &Mass, k: &Kinematics, s: &State) -> Matrix3<f64> {
        let Some(spec) = m.inertia else {
            return Matrix3::zeros();
        };
        let given = Matrix3::from_fn(|i, j| self.value(&spec.matrix[i][j], s));
        let r_f = k.rotations[spec.frame.index()];
        let mut inertia = r_f * given * r_f.transpose();
        let at = self.point_index(spec.at);
        if at != m.center {
            let r = k.arm(self, at, m.center);
            inertia -=
                (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * self.mass(m, s);
        }
        inertia
    }

    /// The speeds' rates u̇ = d/ds u along the motion with `qdd`, and
    /// W = ∂u/∂q̇ (the identity and q̈ itself without chosen speeds).
    pub fn speed_rates(&self, s: &State, qdd: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.n();
        if self.speeds.is_empty() {
            return (DVector::from_column_slice(qdd), DMatrix::identity(n, n));
        }
        let motion = Path::motion(s, qdd);
        let rates = DVector::from_iterator(
            n,
            self.speeds.iter().map(|(_, d)| self.jet_of(d, &motion).d),
        );
        let w = DMatrix::from_fn(n, n, |i, j| {
            self.jet_of(self.speeds[i].1, &Path::rate(s, j)).d
        });
        (rates, w)
    }
}

/// One isolated body: its frame, its center's point, mass and central
/// inertia, the loads on it.
struct Isolated {
    frame: usize,
    /// A particle: no inertia, and no joint acts on it.
    particle: bool,
    center: usize,
    mass: f64,
    inertia: Matrix3<f64>,
    /// Σ F (gravity included) and Σ M_G of the given loads.
    force: Vector3<f64>,
    moment: Vector3<f64>,
}

/// One joint's unknown wrench: the basis its force and its moment (about
/// its point) are sought on.
struct JointUnknowns {
    point: usize,
    from: Option<usize>,
    on: usize,
    forces: Vec<Vector3<f64>>,
    moments: Vec<Vector3<f64>>,
}

/// The Newton–Euler solution at a state.
pub struct NewtonEuler {
    pub qdd: DVector<f64>,
    /// q̈ from the loads alone and from the velocity terms alone (for the
    /// comparison's scale).
    pub from_loads: DVector<f64>,
    pub from_velocities: DVector<f64>,
    /// M = Σ m J_vᵀ J_v + J_ωᵀ I J_ω: the generalized mass matrix.
    pub mass_matrix: DMatrix<f64>,
    /// Per joint of the model: its force and moment about its point on the
    /// `on` side, and the scales of the terms they balance.
    pub reactions: Vec<Reaction>,
    pub kinematics: Kinematics,
}

pub struct Reaction {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    pub force_scale: f64,
    pub moment_scale: f64,
}

/// Two unit vectors orthogonal to `e` and to each other.
fn orthogonal_pair(e: Vector3<f64>) -> [Vector3<f64>; 2] {
    let e = e.normalize();
    let seed = if e.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = e.cross(&seed).normalize();
    [a, e.cross(&a)]
}

/// The wrenches (F; M_G) that do no work in any motion the coordinates
/// allow body `b`: the orthogonal complement of its partial twists
/// (J_v,j(G); J_ω,j).
fn complement(k: &Kinematics, frame: usize, center: usize) -> Vec<Vector6<f64>> {
    let mut gram = nalgebra::Matrix6::zeros();
    for j in 0..k.j_omega[frame].len() {
        let mut t = Vector6::zeros();
        t.fixed_rows_mut::<3>(0).copy_from(&k.j_velocity[center][j]);
        t.fixed_rows_mut::<3>(3).copy_from(&k.j_omega[frame][j]);
        gram += t * t.transpose();
    }
    let eigen = SymmetricEigen::new(gram);
    let top = eigen.eigenvalues.iter().copied().fold(0.0, f64::max);
    (0..6)
        .filter(|&i| eigen.eigenvalues[i] <= 1e-12 * top.max(1e-300))
        .map(|i| eigen.eigenvectors.column(i).into_owned())
        .collect()
}

impl Truth<'_> {
    /// The bodies and particles isolated, with their given loads. A
    /// particle is a body without inertia on the referential's frame: its
    /// six equations are then m a = F + R and 0 = M, whose unknown moment
    /// the complement of its partial twists (J_v; 0) supplies.
    fn isolated(&self, k: &Kinematics, s: &State) -> Vec<Isolated> {
        let g = self
            .model
            .gravity
            .as_ref()
            .map_or_else(Vector3::zeros, |g| {
                self.vector_at(k, &g.direction, s, &|_| None) * self.value(&g.magnitude, s)
            });
        let referential = self.model.tree.referential().index();
        let mut bodies: Vec<Isolated> = self
            .masses
            .iter()
            .map(|m| {
                let mass = self.mass(m, s);
                Isolated {
                    frame: m.frame.map_or(referential, |f| f.index()),
                    particle: m.frame.is_none(),
                    center: m.center,
                    mass,
                    inertia: self.inertia_at(m, k, s),
                    force: g * mass,
                    moment: Vector3::zeros(),
                }
            })
            .collect();
        for b in bodies.iter().filter(|b| b.particle) {
            let rigid: Vec<&Isolated> = bodies.iter().filter(|x| !x.particle).collect();
            assert!(
                self.holding(k, &rigid, b.center).is_none(),
                "`{}`: a particle fixed in a body is not isolated on its own; no model has one yet",
                self.model.title
            );
        }
        for f in &self.model.forces {
            let at = self.point_index(f.at);
            let b = self.body_holding(k, &bodies, at, &f.name);
            let force = self.vector_at(k, &f.vector, s, &|u| {
                panic!("force `{}` has the unknown `{u}`", f.name)
            });
            let arm = k.arm(self, bodies[b].center, at);
            bodies[b].force += force;
            bodies[b].moment += arm.cross(&force);
        }
        for t in &self.model.torques {
            let b = bodies
                .iter()
                .position(|x| !x.particle && x.frame == t.on.index())
                .unwrap_or_else(|| panic!("torque `{}` on a frame without a body", t.name));
            bodies[b].moment += self.vector_at(k, &t.vector, s, &|_| None);
        }
        bodies
    }

    /// The body a force at point `at` acts on: one in which the point is
    /// fixed (its velocity is the body's material velocity v_G + ω × GP at
    /// a random state), the farthest from the referential through the
    /// joints when several are. A force at a joint's point is held by both
    /// bodies and the language does not say which it acts on; the
    /// derivation's isolations count it on the joint's far side (the
    /// isolated part holds the point), which is this choice.
    fn body_holding(&self, k: &Kinematics, bodies: &[Isolated], at: usize, what: &str) -> usize {
        let holders: Vec<usize> = (0..bodies.len())
            .filter(|&b| self.holding(k, &[&bodies[b]], at).is_some())
            .collect();
        holders
            .into_iter()
            .max_by_key(|&b| (self.depth(bodies[b].frame), usize::MAX - b))
            .unwrap_or_else(|| panic!("the point of `{what}` is fixed in no body"))
    }

    /// The number of joints from the body on `frame` back to the
    /// referential (each joint's `on` to its `from`).
    fn depth(&self, frame: usize) -> usize {
        let joints = &self.model.joints;
        let mut f = frame;
        let mut d = 0;
        while let Some(j) = joints.iter().find(|j| j.on.index() == f) {
            d += 1;
            f = j.from.index();
            if d > joints.len() {
                break;
            }
        }
        d
    }

    fn holding(&self, k: &Kinematics, bodies: &[&Isolated], at: usize) -> Option<usize> {
        bodies.iter().position(|b| {
            let material =
                k.velocity[b.center] + k.omega[b.frame].cross(&k.arm(self, b.center, at));
            let v = k.velocity[at];
            (v - material).norm() < 1e-12 * (1.0 + v.norm() + material.norm())
        })
    }

    fn joint_unknowns(&self, k: &Kinematics, s: &State, bodies: &[Isolated]) -> Vec<JointUnknowns> {
        let body_of = |f: FrameId| {
            bodies
                .iter()
                .position(|b| !b.particle && b.frame == f.index())
        };
        let axes = [Vector3::x(), Vector3::y(), Vector3::z()].to_vec();
        self.model
            .joints
            .iter()
            .map(|j| {
                let axis = |v: &Vector| self.vector_at(k, v, s, &|_| None);
                let (forces, moments) = match &j.kind {
                    JointKind::Spherical => (axes.clone(), Vec::new()),
                    JointKind::Revolute(e) => (axes.clone(), orthogonal_pair(axis(e)).to_vec()),
                    JointKind::Prismatic(e) => (orthogonal_pair(axis(e)).to_vec(), axes.clone()),
                    JointKind::Fixed => (axes.clone(), axes.clone()),
                    JointKind::Rolling => panic!("rolling contacts are constraints' work"),
                };
                JointUnknowns {
                    point: self.point_index(j.at),
                    from: body_of(j.from),
                    on: body_of(j.on)
                        .unwrap_or_else(|| panic!("a joint on a frame without a body")),
                    forces,
                    moments,
                }
            })
            .collect()
    }

    /// Newton–Euler of every body, the joints' reactions and the
    /// constraints the coordinates impose on a body no joint acts on
    /// (a free body's fixed mass center, a tip kept on a table) as
    /// unknowns, solved together.
    pub fn newton_euler(&self, s: &State) -> NewtonEuler {
        let n = self.n();
        let k = self.kinematics(s);
        let bodies = self.isolated(&k, s);
        let joints = self.joint_unknowns(&k, s, &bodies);
        let free: Vec<(usize, Vec<Vector6<f64>>)> = (0..bodies.len())
            .filter(|b| joints.iter().all(|j| j.on != *b))
            .map(|b| (b, complement(&k, bodies[b].frame, bodies[b].center)))
            .collect();
        let columns = n
            + joints
                .iter()
                .map(|j| j.forces.len() + j.moments.len())
                .sum::<usize>()
            + free.iter().map(|(_, w)| w.len()).sum::<usize>();
        let rows = 6 * bodies.len();
        assert_eq!(
            rows, columns,
            "`{}`: {rows} Newton–Euler equations for {columns} unknowns: the coordinates constrain the bodies otherwise than the joints",
            self.model.title
        );
        let mut a = DMatrix::zeros(rows, columns);
        let (loads, velocity_terms) = body_rows(&mut a, &k, &bodies, n);
        let mut column = n;
        for j in &joints {
            column = self.joint_columns(&mut a, column, &k, &bodies, j);
        }
        for (b, wrenches) in &free {
            for w in wrenches {
                let (f, m) = (
                    w.fixed_rows::<3>(0).into_owned(),
                    w.fixed_rows::<3>(3).into_owned(),
                );
                place(&mut a, column, *b, 1.0, f, m);
                column += 1;
            }
        }
        let lu = a.lu();
        let solve = |rhs: &DVector<f64>| {
            lu.solve(rhs).unwrap_or_else(|| {
                panic!(
                    "`{}`: the Newton–Euler system is singular",
                    self.model.title
                )
            })
        };
        let x = solve(&(&loads + &velocity_terms));
        let qdd = x.rows(0, n).into_owned();
        let reactions = self.reactions(&k, &bodies, &joints, &x, qdd.as_slice());
        NewtonEuler {
            from_loads: solve(&loads).rows(0, n).into_owned(),
            from_velocities: solve(&velocity_terms).rows(0, n).into_owned(),
            mass_matrix: mass_matrix(&k, &bodies, n),
            qdd,
            reactions,
            kinematics: k,
        }
    }

    /// Joint `j`'s columns from `column` on: each basis force at its point
    /// and each basis moment, on `on` and, opposite, on `from`. Returns
    /// the next free column.
    fn joint_columns(
        &self,
        a: &mut DMatrix<f64>,
        mut column: usize,
        k: &Kinematics,
        bodies: &[Isolated],
        j: &JointUnknowns,
    ) -> usize {
        let ends: Vec<(usize, f64)> = std::iter::once((j.on, 1.0))
            .chain(j.from.map(|b| (b, -1.0)))
            .collect();
        for e in &j.forces {
            for &(b, sign) in &ends {
                let arm = k.arm(self, bodies[b].center, j.point);
                place(a, column, b, sign, *e, arm.cross(e));
            }
            column += 1;
        }
        for e in &j.moments {
            for &(b, sign) in &ends {
                place(a, column, b, sign, Vector3::zeros(), *e);
            }
            column += 1;
        }
        column
    }

    fn reactions(
        &self,
        k: &Kinematics,
        bodies: &[Isolated],
        joints: &[JointUnknowns],
        x: &DVector<f64>,
        qdd: &[f64],
    ) -> Vec<Reaction> {
        let mut column = qdd.len();
        joints
            .iter()
            .map(|j| {
                let mut take = |basis: &[Vector3<f64>]| {
                    let v = basis.iter().fold(Vector3::zeros(), |acc, e| {
                        column += 1;
                        acc + e * x[column - 1]
                    });
                    v
                };
                let force = take(&j.forces);
                let moment = take(&j.moments);
                let (mut force_scale, mut moment_scale) = (0.0, 0.0);
                for b in bodies {
                    let inertial = k.acceleration(b.center, qdd).norm() * b.mass;
                    let w = k.omega[b.frame];
                    let spin = (b.inertia * k.alpha(b.frame, qdd)).norm()
                        + w.cross(&(b.inertia * w)).norm();
                    let arm = k.arm(self, j.point, b.center).norm();
                    force_scale += inertial + b.force.norm();
                    moment_scale += spin + b.moment.norm() + arm * (inertial + b.force.norm());
                }
                Reaction {
                    force,
                    moment,
                    force_scale,
                    moment_scale,
                }
            })
            .collect()
    }
}

fn mass_matrix(k: &Kinematics, bodies: &[Isolated], n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        bodies
            .iter()
            .map(|b| {
                let (vi, vj) = (k.j_velocity[b.center][i], k.j_velocity[b.center][j]);
                let (wi, wj) = (k.j_omega[b.frame][i], k.j_omega[b.frame][j]);
                b.mass * vi.dot(&vj) + wi.dot(&(b.inertia * wj))
            })
            .sum()
    })
}

/// A reaction on the equations' left side of body `b`: −sign·(its force,
/// its moment about the center) in `column`.
fn place(
    a: &mut DMatrix<f64>,
    column: usize,
    b: usize,
    sign: f64,
    f: Vector3<f64>,
    m: Vector3<f64>,
) {
    a.fixed_view_mut::<3, 1>(6 * b, column)
        .copy_from(&(-f * sign));
    a.fixed_view_mut::<3, 1>(6 * b + 3, column)
        .copy_from(&(-m * sign));
}

/// The bodies' rows: M-weighted partial velocities in the accelerations'
/// columns, and the right sides split into the given loads and the
/// velocity terms (−m a₀, −I α₀ − ω × I ω).
fn body_rows(
    a: &mut DMatrix<f64>,
    k: &Kinematics,
    bodies: &[Isolated],
    n: usize,
) -> (DVector<f64>, DVector<f64>) {
    let mut loads = DVector::zeros(a.nrows());
    let mut velocity_terms = DVector::zeros(a.nrows());
    for (b, body) in bodies.iter().enumerate() {
        let (f, m) = (6 * b, 6 * b + 3);
        let w = k.omega[body.frame];
        for j in 0..n {
            let jv = k.j_velocity[body.center][j] * body.mass;
            let jw = body.inertia * k.j_omega[body.frame][j];
            a.fixed_view_mut::<3, 1>(f, j).copy_from(&jv);
            a.fixed_view_mut::<3, 1>(m, j).copy_from(&jw);
        }
        loads.fixed_rows_mut::<3>(f).copy_from(&body.force);
        loads.fixed_rows_mut::<3>(m).copy_from(&body.moment);
        let inertial = -k.acceleration0[body.center] * body.mass;
        let spin = -(body.inertia * k.alpha0[body.frame]) - w.cross(&(body.inertia * w));
        velocity_terms.fixed_rows_mut::<3>(f).copy_from(&inertial);
        velocity_terms.fixed_rows_mut::<3>(m).copy_from(&spin);
    }
    (loads, velocity_terms)
}
