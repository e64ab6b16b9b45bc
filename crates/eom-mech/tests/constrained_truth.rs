//! Numeric truth for constrained systems: for every model of
//! `models/constraints/`, the derivation's accelerations of the independent
//! speeds (Kane's method with the constraints eliminated) and its rates of
//! the dependent coordinates agree with an independent `f64` computation,
//! Lagrange's equations with the constraint forces as multipliers, at
//! random states that satisfy the constraints.
//!
//! # What the truth side computes
//!
//! It reads the lowered model only: the unconstrained Lagrange equations
//! M q̈ = Q + ∂T/∂q − b of `numeric/system.rs` (every coordinate free; its
//! module comment says how M, Q, ∂T/∂q and b are computed), and the
//! constraints:
//!
//! - a `constraint` relation without rates is holonomic, f(q, t) = 0; its
//!   row is its time derivative, A = ∂f/∂q and b = ∂f/∂t (finite
//!   differences in each coordinate and in time);
//! - a `constraint` relation with rates is a velocity constraint
//!   g(q, q̇, t) = A q̇ + b = 0, evaluated from its residual expression:
//!   b = g(q, 0, t) and A's column j = g(q, e_j, t) − b, exact since g is
//!   affine in q̇ (which is asserted at the state's own q̇);
//! - a `rolling B on F at P` contact is not read from its lowered residual
//!   but computed: the material velocity of P in B minus that in F,
//!   v_G + ω × GP of each body (the referential's is zero) from the finite-
//!   difference velocities of the pose, on the referential's basis. The
//!   lowered residuals of the contact are asserted equal to it at every
//!   state drawn, so a lowering that wrote the wrong velocity is caught
//!   there rather than silently reproduced;
//! - the acceleration level: on the motion A q̈ + c = 0 with c = Ȧ q̇ + ḃ,
//!   the derivative of the velocity-level row along the straight path
//!   (q + q̇ s, q̇, t + s), where q̈ = 0: c = d/ds g for a velocity
//!   constraint, c = d²/ds² f for a holonomic one;
//! - rows that hold identically (the rolling contact's vertical component,
//!   the four-bar's loop closure along z0) or that the others imply (the
//!   tilted wheel's vertical contact row, the derivative of its ground
//!   constraint) are dropped by the numeric rank: rows of norm below
//!   [`ZERO_ROW`] of the largest are asserted to have c ≈ 0 too; the others
//!   are normalized into Â, and the eigenvectors w of Â Âᵀ (σ² its
//!   eigenvalues) with σ > [`KEEP`] σ_max give the rows (Âᵀ w/σ)·q̈ = −w·ĉ/σ,
//!   those with σ < [`REDUNDANT`] σ_max are asserted consistent (w·ĉ ≈ 0),
//!   and a state with σ in between is skipped (near a singular
//!   configuration of the constraints). The rank must equal the number of
//!   speeds the derivation eliminates;
//! - then [M Cᵀ; C 0] [q̈; −λ] = [Q + ∂T/∂q − b; d] is solved with
//!   nalgebra (C the kept rows, d their right-hand sides); Kane's method is
//!   not used anywhere, and the two share nothing but the model.
//!
//! # States
//!
//! Drawn by `visit_states` (`numeric/system.rs`: the model's initial
//! state and random ones with its values, then random parameter sets),
//! then made admissible without asking the derivation
//! which coordinates or speeds are dependent: Newton's iteration with the
//! minimum-norm step q ← q − J⁺ f takes q onto f(q, t) = 0 (a state where it
//! does not converge is skipped), and the rates are projected onto the
//! velocity constraints, q̇ ← q̇ − A⁺ (A q̇ + b). Skipped too, and counted
//! by reason in each test's summary: states where the holonomic
//! constraints' finite differences do not converge (the Jacobian with a
//! quarter of the step differs: the stencil straddles a kink, as the tilted
//! wheel's |cos θ| where the disc lies flat), where the independent speeds
//! do not determine the rates, and where the reduced mass matrix is
//! near-singular.
//!
//! # What is compared
//!
//! - The derivation's u̇ (`solved.accelerations`, in q, the independent
//!   speeds and t), evaluated with the speeds' values at the state (the
//!   rates themselves, or the chosen speeds' definitions in q, q̇, t), with
//!   the truth's q̈ carried to the independent speeds: u̇ = W q̈ + c with
//!   W = ∂u/∂q̇ and c = d/ds u along the straight path (the identity and
//!   zero when the speeds are the rates).
//! - The derivation's rates (`speeds.rates`, each q̇_j in q and the
//!   independent speeds) with the truth's admissible q̇.
//!
//! The derivation's expressions are evaluated in double-double
//! (`numeric/precise.rs`), not with `Expr::eval`: they are exact, but in
//! f64 the four-bar's accelerations lose up to seven digits near its
//! toggle positions (common factors sin²(q2 − q3) of numerator and
//! denominator are not cancelled, and the numerator's terms of size 1e3
//! sum to 1e-8 there). What f64 would have given is measured too and
//! printed in each summary ("the accelerations evaluated in f64"), so the
//! loss stays visible without failing a test of the derivation.
//!
//! The acceleration error is measured as in `system_truth.rs`: each speed
//! weighted by √ of the diagonal of the reduced mass matrix M_u = Tᵀ M T
//! (T = ∂q̇/∂u_independent, from [W_independent; C] q̇ = …), relative to the
//! largest of the weighted u̇, of the parts the loads alone and the
//! velocity terms alone give, and of the generalized forces over √M_jj (so
//! that a state where loads, velocity terms and constraint forces all
//! cancel, a wheel rolling upright, is not measured against nothing);
//! states whose M_u has a normalized determinant below `SINGULAR` of
//! Hadamard's bound are skipped. The rates' error is weighted by √M_jj,
//! relative to the largest weighted rate.
//!
//! # Tolerance
//!
//! [`TOLERANCE`] = 1e-8, set for a finite-difference truth (the exact
//! Newton–Euler truth of `system_truth.rs` asks 1e-9): the finite
//! differences are those of `numeric/system.rs` (8th-order central
//! stencil, step 1e-2 in a coordinate, 1e-2 / max(1, Σ|q̇|) along the path; truncation
//! ≈ 1e-14, rounding ≈ 2e-14 per level, ≈ 2e-12 for the nested levels of b,
//! ∂T/∂q, the holonomic c and the contacts' c), and the worst error met per
//! model, printed by each test, is 2e-11 to 1e-10, two orders below it. A
//! radius one part in ten thousand off in the rolling disc's derived
//! accelerations or rates, the four-bar's coupler as much off in its
//! accelerations, and the disc's inertia one part in a thousand off on the
//! truth side, are caught (the tests at the end).

#[path = "numeric/jet.rs"]
mod jet;
#[allow(dead_code)]
mod numeric;
#[path = "numeric/precise.rs"]
mod precise;
#[allow(dead_code)]
#[path = "numeric/system.rs"]
mod system;

use std::collections::BTreeMap;
use std::fmt::Write as _;

use eom_cas::{Expr, Symbol};
use eom_frames::FrameId;
use eom_mech::model::{JointKind, Model};
use eom_mech::speeds::Speeds;
use eom_mech::Worked;
use nalgebra::{DMatrix, DVector, SymmetricEigen, Vector3};
use numeric::{derivative, State, STEP};
use system::{
    hadamard_ratio, load, model_names, relative, report_state, seed, triple, visit_states,
    weighted, Truth, Values, SINGULAR,
};

/// Relative tolerance of the comparisons (see the module's notes).
const TOLERANCE: f64 = 1e-8;

/// A constraint direction is kept when its singular value is above this
/// fraction of the largest.
const KEEP: f64 = 1e-4;

/// A constraint direction below this fraction of the largest singular
/// value is redundant (implied by the kept ones, or identically zero): the
/// eigenvalues of Â Âᵀ are σ², accurate to 1e-16 of the largest, so σ is
/// resolved to 1e-8 and redundancy is declared below 1e-6.
const REDUNDANT: f64 = 1e-6;

/// A row whose norm is below this fraction of the largest row's holds
/// identically (its entries are finite-difference noise).
const ZERO_ROW: f64 = 1e-9;

/// A singular value of the constraint rows below this fraction of the
/// largest is the finite differences' noise on a redundant direction.
const NOISE: f64 = 1e-9;

const FOLDER: &str = "constraints";

/// A rolling contact: point `point` of the frame `on` rolls on `from`.
struct Contact {
    point: usize,
    on: FrameId,
    from: FrameId,
}

/// The model's constraints as the truth side evaluates them.
struct Relations<'m> {
    /// f(q, t) of the holonomic `constraint` relations.
    holonomic: Vec<&'m Expr>,
    /// The velocity `constraint` relations, g(q, q̇, t).
    velocity: Vec<&'m Expr>,
    /// The rolling contacts, computed from the pose.
    contacts: Vec<Contact>,
    /// The contacts' lowered relations, three per contact in order: only
    /// checked against the computed ones.
    lowered_contacts: Vec<&'m Expr>,
    labels: Vec<&'m str>,
}

/// The constraints' rows at a state: A q̇ + b = 0, and A q̈ + c = 0 on the
/// motion, holonomic rows first.
struct Rows {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
}

/// Whether a residual has rates: a coordinate's rate, or a chosen speed
/// (a `Coord` of a name that is no coordinate).
fn has_rates(model: &Model, e: &Expr) -> bool {
    e.symbols().iter().any(|s| match s {
        Symbol::Coord { name, order } => {
            *order > 0 || !model.coordinates.iter().any(|c| c.name == **name)
        }
        _ => false,
    })
}

impl<'m> Relations<'m> {
    fn new(model: &'m Model, truth: &Truth) -> Relations<'m> {
        let mut out = Relations {
            holonomic: Vec::new(),
            velocity: Vec::new(),
            contacts: Vec::new(),
            lowered_contacts: Vec::new(),
            labels: Vec::new(),
        };
        let (mut holonomic, mut velocity, mut rolling) = (Vec::new(), Vec::new(), Vec::new());
        for r in &model.constraints {
            if r.from_rolling {
                out.lowered_contacts.push(&r.residual);
                rolling.push(r.label.as_str());
            } else if has_rates(model, &r.residual) {
                out.velocity.push(&r.residual);
                velocity.push(r.label.as_str());
            } else {
                out.holonomic.push(&r.residual);
                holonomic.push(r.label.as_str());
            }
        }
        // In the order the rows are packed, for reports (a contact's rows
        // computed, in the order of its lowered relations).
        out.labels = [holonomic, velocity, rolling].concat();
        for j in &model.joints {
            if matches!(j.kind, JointKind::Rolling) {
                out.contacts.push(Contact {
                    point: truth.point_index(j.at),
                    on: j.on,
                    from: j.from,
                });
            }
        }
        assert_eq!(
            out.lowered_contacts.len(),
            3 * out.contacts.len(),
            "`{}`: three lowered relations per rolling contact",
            model.title
        );
        out
    }

    fn holonomic_values(&self, truth: &Truth, s: &State) -> DVector<f64> {
        DVector::from_iterator(
            self.holonomic.len(),
            self.holonomic.iter().map(|f| truth.value(f, s)),
        )
    }

    /// ∂f/∂q by finite differences in each coordinate.
    fn holonomic_jacobian(&self, truth: &Truth, s: &State) -> DMatrix<f64> {
        self.holonomic_jacobian_with(truth, s, STEP)
    }

    fn holonomic_jacobian_with(&self, truth: &Truth, s: &State, step: f64) -> DMatrix<f64> {
        let columns: Vec<DVector<f64>> = (0..truth.n())
            .map(|j| derivative(|e| self.holonomic_values(truth, &s.with_q(j, e)), step))
            .collect();
        DMatrix::from_columns(&columns)
    }

    /// Whether the finite differences of the holonomic constraints are
    /// converged at the state: the Jacobian with a quarter of the step
    /// agrees to 1e-10. Not where the stencil straddles a point where f is
    /// not smooth (the tilted wheel's lowest point is r |cos θ| below its
    /// center, with a kink where the disc lies flat).
    fn smooth_at(&self, truth: &Truth, s: &State) -> bool {
        if self.holonomic.is_empty() {
            return true;
        }
        let coarse = self.holonomic_jacobian(truth, s);
        let fine = self.holonomic_jacobian_with(truth, s, STEP / 4.0);
        (coarse - &fine).amax() < 1e-10 * (1.0 + fine.amax())
    }

    /// The material velocity of point `k` in `frame` (zero in the
    /// referential): v_G + ω × GP of the body whose frame it is.
    fn material_velocity(
        &self,
        truth: &Truth,
        pose: &DVector<f64>,
        velocities: &DVector<f64>,
        k: usize,
        frame: FrameId,
    ) -> Vector3<f64> {
        if frame == truth.model.tree.referential() {
            return Vector3::zeros();
        }
        let body = truth
            .masses
            .iter()
            .find(|m| m.frame == Some(frame))
            .unwrap_or_else(|| panic!("a rolling contact's frame is a body's"));
        let omega = triple(velocities, frame.index());
        truth.velocity_of(body, velocities) + omega.cross(&truth.arm(pose, body.center, k))
    }

    /// The contacts' relative material velocities, three components each.
    fn contact_values(&self, truth: &Truth, s: &State) -> Vec<f64> {
        if self.contacts.is_empty() {
            return Vec::new();
        }
        let pose = truth.pose(s);
        let velocities = truth.velocities(s);
        self.contacts
            .iter()
            .flat_map(|c| {
                let v = self.material_velocity(truth, &pose, &velocities, c.point, c.on)
                    - self.material_velocity(truth, &pose, &velocities, c.point, c.from);
                [v.x, v.y, v.z]
            })
            .collect()
    }

    /// g(q, q̇, t): the velocity constraints, then the contacts.
    fn velocity_values(&self, truth: &Truth, s: &State) -> DVector<f64> {
        let values: Vec<f64> = self
            .velocity
            .iter()
            .map(|g| truth.value(g, s))
            .chain(self.contact_values(truth, s))
            .collect();
        DVector::from_vec(values)
    }

    fn count(&self) -> usize {
        self.holonomic.len() + self.velocity.len() + 3 * self.contacts.len()
    }

    /// A and b at (q, t), with c when `accelerations` (the state's q̇ used).
    fn rows(&self, truth: &Truth, s: &State, accelerations: bool) -> Rows {
        let n = truth.n();
        let h = self.holonomic.len();
        let m = self.count();
        let mut rows = Rows {
            a: DMatrix::zeros(m, n),
            b: DVector::zeros(m),
            c: DVector::zeros(m),
        };
        if h > 0 {
            let f = |st: &State| self.holonomic_values(truth, st);
            rows.a
                .view_mut((0, 0), (h, n))
                .copy_from(&self.holonomic_jacobian(truth, s));
            // Time alone: the straight path with zero rates.
            let still = State {
                qd: vec![0.0; n],
                ..s.clone()
            };
            rows.b
                .rows_mut(0, h)
                .copy_from(&derivative(|e| f(&still.along(e)), STEP));
            if accelerations {
                let step = s.path_step();
                let second = derivative(|e| derivative(|e2| f(&s.along(e + e2)), step), step);
                rows.c.rows_mut(0, h).copy_from(&second);
            }
        }
        if m > h {
            let g = |st: &State| self.velocity_values(truth, st);
            let at_rates = |qd: Vec<f64>| g(&State { qd, ..s.clone() });
            let offset = at_rates(vec![0.0; n]);
            for j in 0..n {
                let mut unit = vec![0.0; n];
                unit[j] = 1.0;
                let column = at_rates(unit) - &offset;
                rows.a.view_mut((h, j), (m - h, 1)).copy_from(&column);
            }
            rows.b.rows_mut(h, m - h).copy_from(&offset);
            if accelerations {
                let c = derivative(|e| g(&s.along(e)), s.path_step());
                rows.c.rows_mut(h, m - h).copy_from(&c);
                // g is affine in q̇: A q̇ + b is g at the state itself.
                let here = g(s);
                let affine = rows.a.rows(h, m - h) * DVector::from_column_slice(&s.qd) + &offset;
                let scale = 1.0 + here.amax();
                assert!(
                    (&here - &affine).amax() < 1e-9 * scale,
                    "`{}`: a velocity constraint is not affine in the rates: g = {:?}, A q̇ + b = {:?}",
                    truth.model.title,
                    here.as_slice(),
                    affine.as_slice()
                );
            }
        }
        rows
    }

    /// The lowered rolling relations equal the computed contact velocities.
    fn check_lowered_contacts(&self, truth: &Truth, s: &State) {
        if self.contacts.is_empty() {
            return;
        }
        let computed = self.contact_values(truth, s);
        let lowered: Vec<f64> = self
            .lowered_contacts
            .iter()
            .map(|e| truth.value(e, s))
            .collect();
        let scale = 1.0 + computed.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for (k, (a, b)) in lowered.iter().zip(&computed).enumerate() {
            assert!(
                (a - b).abs() < 1e-9 * scale,
                "`{}`: the lowered rolling relation {k} is {a:e}, the contact's material velocity component {b:e}, at q = {:?}, q' = {:?}",
                truth.model.title,
                s.q,
                s.qd
            );
        }
    }

    /// The state moved onto the constraints: q by Newton's minimum-norm
    /// steps onto f(q, t) = 0, q̇ projected onto A q̇ + b = 0. `None` when
    /// Newton does not converge.
    fn admissible(&self, truth: &Truth, s: &State) -> Option<State> {
        let mut s = s.clone();
        if !self.holonomic.is_empty() {
            let mut converged = false;
            for _ in 0..60 {
                let f = self.holonomic_values(truth, &s);
                if f.amax() < 1e-14 {
                    converged = true;
                    break;
                }
                let step = minimum_norm_solution(&self.holonomic_jacobian(truth, &s), &f)?;
                if !step.iter().all(|x| x.is_finite()) {
                    return None;
                }
                for (q, d) in s.q.iter_mut().zip(step.iter()) {
                    *q -= d;
                }
            }
            let f = self.holonomic_values(truth, &s);
            if !converged && f.amax() > 1e-12 {
                return None;
            }
        }
        if self.count() > 0 {
            let rows = self.rows(truth, &s, false);
            if near_singular(&rows.a) {
                return None;
            }
            let qd = DVector::from_column_slice(&s.qd);
            let violation = &rows.a * &qd + &rows.b;
            let correction = minimum_norm_solution(&rows.a, &violation)?;
            s.qd = (qd - correction).iter().copied().collect();
            let rows = self.rows(truth, &s, false);
            let left = &rows.a * DVector::from_column_slice(&s.qd) + &rows.b;
            // The rows are finite differences: the bicycle's front contact
            // (a quotient by √(1 − (a·z0)²)) leaves its implied rows
            // redundant only to ≈ 1e-10, and the directions dropped as
            // redundant keep that much.
            assert!(
                left.amax()
                    < 1e-9
                        * (1.0 + rows.a.amax() * s.qd.iter().fold(0.0f64, |m, x| m.max(x.abs()))),
                "`{}`: the projected rates violate the constraints by {:e} at q = {:?}, q' = {:?}, t = {}: A = {:.9}, b = {:?}",
                truth.model.title,
                left.amax(),
                s.q,
                s.qd,
                s.t,
                rows.a,
                rows.b.as_slice()
            );
        }
        Some(s)
    }
}

/// The row space of A: (σ_k, w_k) with A Aᵀ w_k = σ_k² w_k, w_k unit, from
/// the symmetric eigendecomposition of A Aᵀ. Not nalgebra's SVD: on the
/// tilted wheel's 4×6 rows, two of them equal to 1e-15 (its ground contact
/// and its rolling contact's vertical component), nalgebra 0.35's `svd`
/// returned U Σ Vᵀ differing from A by 8e-2, so its least-norm solution
/// left the rates off the constraints.
fn row_space(a: &DMatrix<f64>) -> Vec<(f64, DVector<f64>)> {
    let eigen = SymmetricEigen::new(a * a.transpose());
    (0..a.nrows())
        .map(|k| {
            (
                eigen.eigenvalues[k].max(0.0).sqrt(),
                eigen.eigenvectors.column(k).into_owned(),
            )
        })
        .collect()
}

/// Whether A has a direction neither redundant to the finite differences'
/// noise (σ ≤ [`NOISE`] σ_max) nor well determined (σ ≥ [`KEEP`] σ_max):
/// a configuration near where the constraints change rank, where
/// projecting onto them is ill-conditioned.
fn near_singular(a: &DMatrix<f64>) -> bool {
    let space = row_space(a);
    let largest = space.iter().map(|(s, _)| *s).fold(0.0, f64::max);
    space
        .iter()
        .any(|(s, _)| *s > NOISE * largest && *s < KEEP * largest)
}

/// The least-norm x minimizing |A x − v|: Σ Aᵀ w_k (w_k·v)/σ_k² over the
/// directions with σ_k > [`REDUNDANT`] σ_max (the others are redundant).
fn minimum_norm_solution(a: &DMatrix<f64>, v: &DVector<f64>) -> Option<DVector<f64>> {
    let space = row_space(a);
    let largest = space.iter().map(|(s, _)| *s).fold(0.0, f64::max);
    let mut x = DVector::zeros(a.ncols());
    for (sigma, w) in &space {
        if *sigma > REDUNDANT * largest {
            x += a.transpose() * w * (w.dot(v) / (sigma * sigma));
        }
    }
    x.iter().all(|c| c.is_finite()).then_some(x)
}

/// The kept constraint rows C q̈ = d, or why the state is skipped.
struct Reduced {
    c: DMatrix<f64>,
    d: DVector<f64>,
    singular_values: Vec<f64>,
}

fn reduce(rows: &Rows) -> Option<Reduced> {
    let (m, n) = rows.a.shape();
    let norms: Vec<f64> = (0..m).map(|i| rows.a.row(i).norm()).collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let live: Vec<usize> = (0..m).filter(|&i| norms[i] > ZERO_ROW * largest).collect();
    // A row that holds identically holds at the acceleration level too.
    for i in (0..m).filter(|i| !live.contains(i)) {
        assert!(
            rows.c[i].abs() < 1e-8 * (1.0 + rows.c.amax()),
            "a constraint row that vanishes at the velocity level has c = {:e}",
            rows.c[i]
        );
    }
    if live.is_empty() {
        return Some(Reduced {
            c: DMatrix::zeros(0, n),
            d: DVector::zeros(0),
            singular_values: Vec::new(),
        });
    }
    let a = DMatrix::from_fn(live.len(), n, |i, j| rows.a[(live[i], j)] / norms[live[i]]);
    let c = DVector::from_fn(live.len(), |i, _| rows.c[live[i]] / norms[live[i]]);
    let space = row_space(&a);
    let sigma_max = space.iter().map(|(s, _)| *s).fold(0.0, f64::max);
    let mut kept_rows = Vec::new();
    let mut d = Vec::new();
    for (sigma, w) in &space {
        // Â q̈ + ĉ = 0 along w: (Âᵀ w/σ)·q̈ = −w·ĉ/σ, a unit row.
        let projected = w.dot(&c);
        if *sigma > KEEP * sigma_max {
            kept_rows.push((a.transpose() * w / *sigma).transpose());
            d.push(-projected / sigma);
        } else if *sigma < REDUNDANT * sigma_max {
            assert!(
                projected.abs() < 1e-7 * (1.0 + c.amax()),
                "redundant constraint directions disagree at the acceleration level: {projected:e}"
            );
        } else {
            return None;
        }
    }
    Some(Reduced {
        c: DMatrix::from_rows(&kept_rows),
        d: DVector::from_vec(d),
        singular_values: space.iter().map(|(s, _)| *s).collect(),
    })
}

/// What the derivation claims.
struct Claims<'d> {
    /// u̇ of the independent speeds, in q, the independent speeds and t;
    /// empty when the dependent speeds are kept implicit.
    accelerations: &'d [Expr],
    /// M, f and the constraint rows when the dependent speeds are kept
    /// implicit.
    implicit: Option<Implicit<'d>>,
    /// q̇_j in q and the independent speeds.
    rates: &'d [Expr],
    /// The independent speeds, as indices into the speeds' definitions.
    independent: &'d [usize],
    /// Their names, for reports.
    names: Vec<String>,
}

/// The equations of a derivation that keeps its dependent speeds implicit
/// (the speeds are the rates): Kane's M q̈ = f of the unconstrained
/// system and the kept rows B q̇ + b = 0. Its claimed q̈ solves
/// [M −Bᵀ; B 0] (q̈, λ) = (f, −c), c the rows' derivative along the
/// straight path (q̈ = 0), exact on Taylor jets.
struct Implicit<'d> {
    mass_matrix: &'d [Vec<Expr>],
    forcing: &'d [Expr],
    /// B, row by row.
    rows: Vec<Vec<Expr>>,
    /// B q̇ + b.
    residuals: &'d [Expr],
    /// Each row's dependent rate.
    dependent: &'d [usize],
}

impl Implicit<'_> {
    /// The claimed q̈ and the dependent rates the rows give from the
    /// independent ones, at `s`.
    fn at(
        &self,
        truth: &Truth,
        value: &dyn Fn(&[Expr], &State) -> DVector<f64>,
        s: &State,
    ) -> (DVector<f64>, DVector<f64>) {
        let n = self.forcing.len();
        let m = self.rows.len();
        let mass = value(&self.mass_matrix.concat(), s);
        let b = DMatrix::from_row_slice(m, n, value(&self.rows.concat(), s).as_slice());
        let coordinate = |name: &str| truth.model.coordinates.iter().position(|c| c.name == name);
        let along_path = |symbol: &Symbol| match symbol {
            Symbol::Param(p) => truth.params.get(&**p).copied().map(jet::Jet::constant),
            Symbol::Coord { name, order: 0 } => {
                coordinate(name).map(|j| jet::Jet::new(s.q[j], s.qd[j], 0.0))
            }
            Symbol::Coord { name, order: 1 } => {
                coordinate(name).map(|j| jet::Jet::constant(s.qd[j]))
            }
            Symbol::Time => Some(jet::Jet::new(s.t, 1.0, 0.0)),
            _ => None,
        };
        let c = DVector::from_iterator(
            m,
            self.residuals.iter().map(|r| jet::eval(r, &along_path).d),
        );
        let mut k = DMatrix::zeros(n + m, n + m);
        k.view_mut((0, 0), (n, n))
            .copy_from(&DMatrix::from_row_slice(n, n, mass.as_slice()));
        k.view_mut((0, n), (n, m)).copy_from(&-b.transpose());
        k.view_mut((n, 0), (m, n)).copy_from(&b);
        let mut rhs = DVector::zeros(n + m);
        rhs.rows_mut(0, n).copy_from(&value(self.forcing, s));
        rhs.rows_mut(n, m).copy_from(&-c);
        let qdd = k
            .lu()
            .solve(&rhs)
            .expect("the constrained system is regular where M_u is")
            .rows(0, n)
            .into_owned();
        let mut free = s.clone();
        for &d in self.dependent {
            free.qd[d] = 0.0;
        }
        let b_dependent = b.select_columns(self.dependent);
        let dependent = b_dependent
            .lu()
            .solve(&-value(self.residuals, &free))
            .expect("the rows determine the dependent rates");
        let mut rates = DVector::from_column_slice(&s.qd);
        for (k, &d) in self.dependent.iter().enumerate() {
            rates[d] = dependent[k];
        }
        (qdd, rates)
    }
}

#[derive(Default)]
struct Worst {
    accelerations: f64,
    /// The largest error of the derived accelerations evaluated in f64
    /// rather than double-double, on the same scale.
    f64_evaluation: f64,
    rates: f64,
    states: usize,
    /// The states skipped, by reason.
    skipped: BTreeMap<&'static str, usize>,
}

impl Worst {
    fn skip(&mut self, why: &'static str) {
        *self.skipped.entry(why).or_default() += 1;
    }
}

/// Solves [M Cᵀ; C 0] [q̈; −λ] = [f; d] for q̈.
fn kkt(m: &DMatrix<f64>, reduced: &Reduced, f: &DVector<f64>, d: &DVector<f64>) -> DVector<f64> {
    let n = m.nrows();
    let r = reduced.c.nrows();
    let mut k = DMatrix::zeros(n + r, n + r);
    k.view_mut((0, 0), (n, n)).copy_from(m);
    k.view_mut((n, 0), (r, n)).copy_from(&reduced.c);
    k.view_mut((0, n), (n, r)).copy_from(&reduced.c.transpose());
    let mut rhs = DVector::zeros(n + r);
    rhs.rows_mut(0, n).copy_from(f);
    rhs.rows_mut(n, r).copy_from(d);
    k.lu()
        .solve(&rhs)
        .expect("the constrained system is regular where M_u is")
        .rows(0, n)
        .into_owned()
}

/// Compares the claims at the admissible state nearest `drawn`; false when
/// the state is skipped.
fn compare_at(
    truth: &Truth,
    relations: &Relations,
    claims: &Claims,
    drawn: &State,
    values: Values,
    worst: &mut Worst,
) -> bool {
    let model = truth.model;
    let n = truth.n();
    relations.check_lowered_contacts(truth, drawn);
    let Some(s) = relations.admissible(truth, drawn) else {
        worst.skip("Newton did not reach the holonomic constraints");
        return false;
    };
    relations.check_lowered_contacts(truth, &s);
    if !relations.smooth_at(truth, &s) {
        worst.skip("the holonomic constraints not smooth across the stencil");
        return false;
    }
    let rows = relations.rows(truth, &s, true);
    let Some(reduced) = reduce(&rows) else {
        worst.skip("near a singular configuration of the constraints");
        return false;
    };
    let independent = claims.independent;
    assert_eq!(
        reduced.c.nrows() + independent.len(),
        n,
        "`{}` ({values}): the constraints have rank {} (singular values of the normalized rows {:?}), the derivation keeps {} independent speeds of {n}; at q = {:?}, q' = {:?}, t = {}, params {:?}; A = {:.9}",
        model.title,
        reduced.c.nrows(),
        reduced.singular_values,
        independent.len(),
        s.q,
        s.qd,
        s.t,
        truth.params,
        rows.a
    );
    let lagrange = truth.lagrange(&s);
    let m = &lagrange.mass_matrix;
    // The independent speeds and the kept constraints determine q̇; T is
    // ∂q̇/∂u_independent, and M_u = Tᵀ M T the reduced mass matrix.
    let (w, c_u) = truth.speed_map(&s);
    let w_independent = DMatrix::from_fn(independent.len(), n, |i, j| w[(independent[i], j)]);
    let stacked = DMatrix::from_fn(n, n, |i, j| {
        if i < independent.len() {
            w_independent[(i, j)]
        } else {
            reduced.c[(i - independent.len(), j)]
        }
    });
    let Some(stacked_inverse) = stacked.try_inverse() else {
        worst.skip("the independent speeds do not determine the rates");
        return false;
    };
    let t = stacked_inverse.columns(0, independent.len()).into_owned();
    let m_u = t.transpose() * m * &t;
    if hadamard_ratio(&m_u) < SINGULAR {
        worst.skip("near-singular reduced mass matrix");
        return false;
    }
    let zero = DVector::zeros(reduced.d.len());
    let qdd = kkt(m, &reduced, &lagrange.forcing(), &reduced.d);
    let from_loads = kkt(m, &reduced, &lagrange.loads, &zero);
    let from_velocities = kkt(m, &reduced, &lagrange.velocity_terms, &reduced.d);
    let violation = &rows.a * &qdd + &rows.c;
    assert!(
        violation.amax() < 1e-6 * (1.0 + rows.c.amax()),
        "`{}`: the truth's q̈ violates the constraints by {:e}",
        model.title,
        violation.amax()
    );
    let to_speeds = |v: &DVector<f64>, with_c: bool| {
        let u = &w * v
            + if with_c {
                c_u.clone()
            } else {
                DVector::zeros(n)
            };
        DVector::from_fn(independent.len(), |i, _| u[independent[i]])
    };
    let expected = to_speeds(&qdd, true);
    let weights: Vec<f64> = (0..independent.len())
        .map(|i| m_u[(i, i)].max(0.0).sqrt())
        .collect();
    // Where the loads, the velocity terms and the constraint forces cancel
    // (a wheel rolling upright at constant speed), every part above is
    // near zero and the finite differences' noise would be measured
    // against nothing: the generalized forces' own size, each over the
    // square root of its coordinate's mass (a momentum rate per √mass, as
    // the weighted accelerations are), bounds the scale from below.
    let force_scale = (0..n)
        .filter(|&j| m[(j, j)] > 0.0)
        .map(|j| (lagrange.loads[j].abs()).max(lagrange.velocity_terms[j].abs()) / m[(j, j)].sqrt())
        .fold(0.0, f64::max);
    let scale = weighted(&weights, &expected)
        .max(weighted(&weights, &to_speeds(&from_loads, false)))
        .max(weighted(&weights, &to_speeds(&from_velocities, true)))
        .max(force_scale);
    // The claims are exact expressions: evaluated in double-double, since
    // f64 can lose most digits on them (see `numeric/precise.rs`); the f64
    // evaluation's own error is recorded for the summary.
    let binding = truth.binding(&s, &|_| None);
    let claimed = |es: &[Expr]| {
        let precise = es.iter().map(|e| precise::eval(e, &binding).to_f64());
        let plain = es.iter().map(|e| truth.value(e, &s));
        (
            DVector::from_iterator(es.len(), precise),
            DVector::from_iterator(es.len(), plain),
        )
    };
    let (got, got_f64) = match &claims.implicit {
        None => claimed(claims.accelerations),
        Some(implicit) => {
            let precise_at = |es: &[Expr], at: &State| {
                let binding = truth.binding(at, &|_| None);
                DVector::from_iterator(
                    es.len(),
                    es.iter().map(|e| precise::eval(e, &binding).to_f64()),
                )
            };
            let (qdd, _) = implicit.at(truth, &precise_at, &s);
            let got = DVector::from_fn(independent.len(), |i, _| qdd[independent[i]]);
            (got.clone(), got)
        }
    };
    let error = relative(&weights, &(&got - &expected), scale);
    worst.accelerations = worst.accelerations.max(error);
    worst.f64_evaluation = worst
        .f64_evaluation
        .max(relative(&weights, &(&got_f64 - &got), scale));
    // The rates, each weighted by √M_jj.
    let rate_weights: Vec<f64> = (0..n).map(|j| m[(j, j)].max(0.0).sqrt()).collect();
    let qd = DVector::from_column_slice(&s.qd);
    let got_rates = match &claims.implicit {
        None => claimed(claims.rates).0,
        Some(implicit) => {
            let plain_at = |es: &[Expr], at: &State| {
                DVector::from_iterator(es.len(), es.iter().map(|e| truth.value(e, at)))
            };
            implicit.at(truth, &plain_at, &s).1
        }
    };
    let rate_error = relative(
        &rate_weights,
        &(&got_rates - &qd),
        weighted(&rate_weights, &qd),
    );
    worst.rates = worst.rates.max(rate_error);
    if error > TOLERANCE || rate_error > TOLERANCE {
        let mut report = String::new();
        let what = if error > TOLERANCE {
            "accelerations"
        } else {
            "rates"
        };
        let _ = writeln!(
            report,
            "derived and numeric {what} disagree for `{}` ({values}): relative error of u' {error:e}, of q' {rate_error:e} (tolerance {TOLERANCE:e})",
            model.title
        );
        report_state(&mut report, truth, &s);
        for (i, name) in claims.names.iter().enumerate() {
            let _ = writeln!(
                report,
                "  {name}: derived {:.12e}, Lagrange with multipliers (numeric) {:.12e}",
                got[i], expected[i]
            );
        }
        for (j, c) in model.coordinates.iter().enumerate() {
            let _ = writeln!(
                report,
                "  {}': derived {:.12e}, admissible state {:.12e}",
                c.name, got_rates[j], qd[j]
            );
        }
        let _ = writeln!(
            report,
            "  constraint rows ({:?}): A = {:.6}, b = {:.6?}, c = {:.6?}",
            relations.labels,
            rows.a,
            rows.b.as_slice(),
            rows.c.as_slice()
        );
        panic!("{report}");
    }
    worst.states += 1;
    true
}

/// The derivation's solved form and speeds; a model that does not derive
/// is a failure.
fn derive(model: &Model) -> (Vec<Expr>, Speeds) {
    let (solved, speeds) = solved_form(model);
    let accelerations = solved
        .cramer
        .map(|c| c.accelerations)
        .unwrap_or_else(|| panic!("`{}`: no solved accelerations", model.title));
    (accelerations, speeds)
}

fn solved_form(model: &Model) -> (eom_mech::solved::SolvedForm, Speeds) {
    let derivation = match eom_mech::derive_worked(model)
        .unwrap_or_else(|e| panic!("cannot derive `{}`: {e}", model.title))
    {
        Worked::System(d) => d,
        Worked::Exam(_) => panic!(
            "`{}`: a constrained model got the single body's derivation",
            model.title
        ),
    };
    let solved = derivation.solved;
    let speeds = solved
        .speeds
        .clone()
        .unwrap_or_else(|| panic!("`{}`: a constrained solved form has speeds", model.title));
    assert_eq!(
        solved.accelerations_of,
        speeds.symbols(1),
        "`{}`: the solved form is in the independent speeds' rates",
        model.title
    );
    (solved, speeds)
}

fn names(speeds: &Speeds) -> Vec<String> {
    speeds
        .symbols(1)
        .iter()
        .map(|s| match s {
            Symbol::Coord { name, order } => format!("{name}{}", "'".repeat(*order as usize)),
            other => other.to_string(),
        })
        .collect()
}

/// Compares the claims over the states of `visit_states`; panics at the
/// first disagreement.
fn assert_agrees(model: &Model, claims: &Claims, seed: u64) -> Worst {
    assert!(
        !model.constraints.is_empty(),
        "`{}` has no constraint",
        model.title
    );
    let mut worst = Worst::default();
    visit_states(model, seed, |truth, s, values| {
        let relations = Relations::new(model, truth);
        compare_at(truth, &relations, claims, s, values, &mut worst)
    });
    worst
}

/// The whole check of one model of `models/constraints/`.
fn check_model(name: &str) {
    let model = load(FOLDER, name);
    let (accelerations, speeds) = derive(&model);
    let claims = Claims {
        accelerations: &accelerations,
        implicit: None,
        rates: &speeds.rates,
        independent: &speeds.independent,
        names: names(&speeds),
    };
    let worst = assert_agrees(&model, &claims, seed(name));
    eprintln!(
        "{name}: {} admissible states agree (worst relative error of the accelerations {:.1e}, of the rates {:.1e}; the accelerations evaluated in f64 {:.1e}), skipped: {:?}",
        worst.states, worst.accelerations, worst.rates, worst.f64_evaluation, worst.skipped
    );
}

/// The four-body bicycles of `benches/`, whose dependent speeds are kept
/// implicit: Kane's M and f of the unconstrained system with the kept
/// rows, solved with multipliers, against Lagrange's equations with the
/// truth's own constraint rows.
#[test]
fn bicycle_with_implicit_dependent_speeds() {
    check_implicit("bicycle");
}

/// The published benchmark's bicycle (products of inertia, a tilted
/// steering axis).
#[test]
fn benchmark_bicycle_with_implicit_dependent_speeds() {
    check_implicit("benchmark_bicycle");
}

fn check_implicit(name: &str) {
    let model = load("../benches", name);
    let (solved, speeds) = solved_form(&model);
    let constraint = solved
        .constraint
        .as_ref()
        .unwrap_or_else(|| panic!("{name}: the dependent speeds are kept implicit"));
    let independent: Vec<usize> = (0..speeds.definitions.len())
        .filter(|i| !constraint.dependent.contains(i))
        .collect();
    let claims = Claims {
        accelerations: &[],
        implicit: Some(Implicit {
            mass_matrix: &solved.mass_matrix,
            forcing: &solved.forcing,
            rows: constraint
                .rows
                .iter()
                .map(|r| r.coefficients.clone())
                .collect(),
            residuals: &constraint.residuals,
            dependent: &constraint.dependent,
        }),
        rates: &speeds.rates,
        independent: &independent,
        names: independent
            .iter()
            .map(|&i| format!("{}'", model.coordinates[i].name))
            .collect(),
    };
    let worst = assert_agrees(&model, &claims, seed(name));
    eprintln!(
        "{name}: {} admissible states agree (worst relative error of the accelerations {:.1e}, of the rates {:.1e}), skipped: {:?}",
        worst.states, worst.accelerations, worst.rates, worst.skipped
    );
}

/// One test per model of `models/constraints/` that was there when this
/// was written; `unlisted_models_agree` covers any added since.
macro_rules! constrained_truth {
    ($($model:ident),* $(,)?) => {
        const LISTED: &[&str] = &[$(stringify!($model)),*];
        $(
            #[test]
            fn $model() {
                check_model(stringify!($model));
            }
        )*
    };
}

constrained_truth!(
    chaplygin_sleigh,
    four_bar,
    rolling_ball,
    rolling_cylinder,
    rolling_disc,
    slider_crank,
    tilted_wheel,
);

/// Every model of `models/constraints/` is checked: those not listed above
/// here, so that a model added is covered before it gets its own test.
#[test]
fn unlisted_models_agree() {
    let present = model_names(FOLDER);
    for name in LISTED {
        assert!(
            present.iter().any(|p| p == name),
            "`{name}` is listed but models/constraints/{name}.eom is gone"
        );
    }
    for name in present.iter().filter(|p| !LISTED.contains(&p.as_str())) {
        check_model(name);
    }
}

/// The derived accelerations (or rates) of model `name` with the length
/// `length` one part in ten thousand too long.
fn with_longer(name: &str, length: &str, perturb_rates: bool) {
    let model = load(FOLDER, name);
    let (accelerations, speeds) = derive(&model);
    let symbol = Symbol::param(length);
    let longer = Expr::param(length).mul(&Expr::frac(10_001, 10_000));
    let perturb = |es: &[Expr]| -> Vec<Expr> {
        es.iter()
            .map(|e| {
                e.substitute(&|s| (*s == symbol).then(|| longer.clone()))
                    .unwrap()
            })
            .collect()
    };
    let (accelerations, rates) = if perturb_rates {
        (accelerations, perturb(&speeds.rates))
    } else {
        (perturb(&accelerations), speeds.rates.clone())
    };
    let claims = Claims {
        accelerations: &accelerations,
        implicit: None,
        rates: &rates,
        independent: &speeds.independent,
        names: names(&speeds),
    };
    assert_agrees(&model, &claims, 2);
}

/// The comparison of the accelerations can fail: the rolling disc's
/// radius.
#[test]
#[should_panic(expected = "derived and numeric accelerations disagree")]
fn a_perturbed_length_in_the_derived_accelerations_is_caught() {
    with_longer("rolling_disc", "r", false);
}

/// The comparison of the rates can fail: the rolling disc's radius.
#[test]
#[should_panic(expected = "derived and numeric rates disagree")]
fn a_perturbed_length_in_the_derived_rates_is_caught() {
    with_longer("rolling_disc", "r", true);
}

/// With holonomic constraints too: the four-bar's coupler.
#[test]
#[should_panic(expected = "derived and numeric accelerations disagree")]
fn a_perturbed_length_in_the_four_bars_accelerations_is_caught() {
    with_longer("four_bar", "l2", false);
}

/// The truth side fed a disc whose inertia is one part in a thousand
/// larger than the one derived (its mass alone would not do: every term of
/// the rolling disc's equations is proportional to m).
#[test]
#[should_panic(expected = "derived and numeric accelerations disagree")]
fn a_wrong_inertia_on_the_numeric_side_is_caught() {
    let model = load(FOLDER, "rolling_disc");
    let (accelerations, speeds) = derive(&model);
    let mut heavier = model.clone();
    for row in &mut heavier.bodies[0].inertia.matrix {
        for entry in row {
            *entry = entry.mul(&Expr::frac(1001, 1000));
        }
    }
    let claims = Claims {
        accelerations: &accelerations,
        implicit: None,
        rates: &speeds.rates,
        independent: &speeds.independent,
        names: names(&speeds),
    };
    assert_agrees(&heavier, &claims, 3);
}

/// The double-double evaluation is what it claims: sin² + cos² = 1 to
/// 1e-30, sin and cos to the last bit of f64, √2·√2 = 2 to 1e-30, and
/// (1 + 1e-20) − 1 kept.
#[test]
fn precise_evaluation_keeps_its_digits() {
    use precise::Dd;
    for x in [
        -3.0,
        -1.2,
        0.3,
        std::f64::consts::FRAC_PI_4,
        1.0,
        2.5,
        3.1,
        40.0,
    ] {
        let (sin, cos) = Dd::from_f64(x).sin_cos();
        let one = sin.mul(sin).add(cos.mul(cos)).sub(Dd::ONE);
        assert!(
            one.to_f64().abs() < 1e-30,
            "sin² + cos² − 1 = {one:?} at {x}"
        );
        assert!((sin.to_f64() - x.sin()).abs() <= 2.0 * f64::EPSILON * x.sin().abs().max(1e-300));
        assert!((cos.to_f64() - x.cos()).abs() <= 2.0 * f64::EPSILON * x.cos().abs().max(1e-300));
    }
    let root = Dd::from_f64(2.0).root(2);
    assert!(root.mul(root).sub(Dd::from_f64(2.0)).to_f64().abs() < 1e-30);
    let tiny = Dd::ONE.add(Dd::from_f64(1e-20)).sub(Dd::ONE).to_f64();
    assert!((tiny - 1e-20).abs() < 1e-35);
    // Through an expression: 1/3 exactly enough that 3·(1/3) − 1 vanishes.
    let third = Expr::frac(1, 3).mul(&Expr::param("a"));
    let value = precise::eval(&third, &|_| Some(3.0)).sub(Dd::ONE).to_f64();
    assert!(value.abs() < 1e-30, "3·(1/3) − 1 = {value:e}");
}

/// A holonomic constraint linear in its coordinate is solved for it in
/// closed form, and the closed form satisfies it identically; the slider's
/// position of the slider-crank is one (s = a cos q₁ + b cos q₂), the rod's
/// angle, inside sines, is not.
#[test]
fn closed_forms_satisfy_their_constraints() {
    let mut solved = Vec::new();
    for name in model_names(FOLDER) {
        let model = load(FOLDER, &name);
        let Some(c) = &model.constrained else {
            continue;
        };
        for h in &c.holonomic {
            let Some(q) = &h.closed_form else { continue };
            assert!(!q.mentions(&h.coordinate), "{name}: {q}");
            let residual = h
                .residual
                .substitute(&|s| (*s == h.coordinate).then(|| q.clone()))
                .unwrap();
            assert!(residual.is_zero(), "{name}: {} leaves {residual}", h.label);
            solved.push(format!("{name}: {}", h.coordinate));
        }
    }
    assert!(
        solved.contains(&"slider_crank: s".to_string()),
        "{solved:?}"
    );
    assert!(
        !solved.iter().any(|s| s == "slider_crank: q2"),
        "{solved:?}"
    );
}
