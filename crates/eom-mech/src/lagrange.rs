//! The Lagrange cross-check: the equations from L = T − V with the
//! generalized forces of the loads V does not account for must give the same
//! accelerations as Newton–Euler. An independent route through the same
//! kinematics: partial derivatives instead of screws.
//!
//! Agreement is decided without solving Lagrange's system: the Newton–Euler
//! accelerations satisfy Lagrange's equations (each residual, multiplied
//! through by det M, is the zero polynomial) and Lagrange's mass matrix is
//! regular, so its unique solution is theirs.

use eom_cas::{determinant, Expr, Symbol};
use eom_frames::Vector;

use crate::dynamics::Action;
use crate::integrals::Energy;
use crate::kinematics;
use crate::model::Model;
use crate::solved::SolvedForm;
use crate::DeriveError;
use crate::PointId;

/// Lagrange's equations and whether they agree with Newton–Euler.
#[derive(Clone, Debug)]
pub struct LagrangeCheck {
    /// d/dt(∂L/∂q̇ᵢ) − ∂L/∂qᵢ − Qᵢ, one per coordinate.
    pub residuals: Vec<Expr>,
    /// The determinant of Lagrange's mass matrix.
    pub determinant: Expr,
    /// Whether they give exactly the Newton–Euler accelerations.
    pub agrees: bool,
}

/// The generalized force of one load on coordinate `rate`'s equation:
/// F·∂v_P/∂q̇ + Γ·∂ω/∂q̇.
fn generalized_force(
    model: &Model,
    action: &Action,
    at: Option<PointId>,
    omega: &Vector,
    rate: &Symbol,
) -> Result<Expr, DeriveError> {
    let tree = &model.tree;
    let partial = |v: &Vector| v.map_coefficients(|c| c.partial(rate));
    Ok(match at {
        Some(point) => {
            let (v, _) = kinematics::velocity_and_acceleration(model, point)?;
            tree.dot(&action.screw.resultant, &partial(&v))
        }
        None => tree.dot(&action.screw.moment, &partial(omega)),
    })
}

/// Forms Lagrange's equations and compares their accelerations with
/// `newton_euler`.
pub fn cross_check(
    model: &Model,
    energy: &Energy,
    actions: &[Action],
    omega: &Vector,
    newton_euler: &SolvedForm,
) -> Result<LagrangeCheck, DeriveError> {
    let lagrangian = energy.kinetic.sub(&energy.potential);
    let q = model.coordinate_symbols(0);
    let rates = model.coordinate_symbols(1);
    let accelerations = model.coordinate_symbols(2);
    let points = load_points(model);
    let mut residuals = Vec::new();
    for (qi, rate) in q.iter().zip(&rates) {
        let mut generalized = Expr::zero();
        for (action, at) in actions.iter().zip(&points) {
            if action.potential.is_some() {
                continue;
            }
            generalized = generalized.add(&generalized_force(model, action, *at, omega, rate)?);
        }
        let r = lagrangian
            .partial(rate)
            .dt()
            .sub(&lagrangian.partial(qi))
            .sub(&generalized);
        residuals.push(r);
    }
    let mut matrix = Vec::new();
    for r in &residuals {
        let (row, _) = r
            .linear_split(&accelerations)
            .ok_or(DeriveError::NotLinearInAccelerations(matrix.len()))?;
        matrix.push(row);
    }
    let det = determinant(&matrix);
    let agrees = !det.is_zero() && residuals.iter().all(|r| newton_euler.vanishes_on_motion(r));
    Ok(LagrangeCheck {
        residuals,
        determinant: det,
        agrees,
    })
}

/// The point each action acts at (`None` for a torque), in the order
/// [`crate::dynamics::actions`] lists them.
fn load_points(model: &Model) -> Vec<Option<PointId>> {
    let mut out = Vec::new();
    if model.gravity.is_some() {
        out.push(Some(model.body().center));
    }
    out.extend(model.joints.iter().map(|j| Some(j.at)));
    out.extend(model.forces.iter().map(|f| Some(f.at)));
    out.extend(model.torques.iter().map(|_| None));
    out
}
