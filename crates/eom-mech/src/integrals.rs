//! First integrals, found rather than listed: a projection whose equation
//! reduces to d/dt(H·X) = 0, and the energy T + V when every load other
//! than gravity does no work. Each is verified: its time derivative
//! vanishes once the solved accelerations are substituted.

use eom_cas::Expr;
use eom_frames::{UnitVector, Vector};

use crate::dynamics::{Action, Kinetics, ProjectedEquation};
use crate::kinematics;
use crate::model::Model;
use crate::solved::SolvedForm;
use crate::DeriveError;

/// Where a first integral comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// The projection of the moment equation on this axis: H·X = const.
    Projection(UnitVector),
    /// Conservation of energy.
    Energy,
}

/// A first integral: `expression = const` along every motion.
#[derive(Clone, Debug)]
pub struct FirstIntegral {
    /// The conserved expression, without constant factors.
    pub expression: Expr,
    /// Where it comes from.
    pub origin: Origin,
    /// Whether its time derivative was shown to vanish on the motion.
    pub verified: bool,
}

/// Kinetic and potential energy.
#[derive(Clone, Debug)]
pub struct Energy {
    /// T.
    pub kinetic: Expr,
    /// V (gravity's), zero without gravity.
    pub potential: Expr,
    /// The loads that do work (by label), which make T + V not conserved.
    pub working_loads: Vec<String>,
}

/// T = ½ ω·H_P for a fixed point P, else ½ m v_G² + ½ ω·H_G.
pub fn energy(
    model: &Model,
    kinetics: &Kinetics,
    omega: &Vector,
    actions: &[Action],
    point_is_fixed: bool,
) -> Result<Energy, DeriveError> {
    let tree = &model.tree;
    let half = Expr::frac(1, 2);
    let kinetic = if point_is_fixed {
        tree.dot(omega, &kinetics.kinetic_screw.moment).mul(&half)
    } else {
        let (v, _) = kinematics::velocity_and_acceleration(model, &model.body.center)?;
        let inertia = crate::dynamics::inertia_at(model, &model.body.center)?;
        let h = inertia.apply(tree, omega);
        let translation = tree.dot(&v, &v).mul(&model.body.mass);
        translation.add(&tree.dot(omega, &h)).mul(&half)
    };
    let potential = match &model.gravity {
        Some(g) => {
            let (_, r) = kinematics::position(model, &model.body.center)?;
            let field = g.direction.scale(&g.magnitude);
            tree.dot(&field, &r).mul(&model.body.mass).neg()
        }
        None => Expr::zero(),
    };
    let working_loads = actions
        .iter()
        .filter(|a| !a.is_gravity && !a.power.is_zero())
        .map(|a| a.label.clone())
        .collect();
    Ok(Energy {
        kinetic,
        potential,
        working_loads,
    })
}

/// The first integrals of the projected equations and of the energy.
pub fn find(
    equations: &[ProjectedEquation],
    moment_is_derivative: bool,
    energy: &Energy,
) -> Vec<FirstIntegral> {
    let mut out = Vec::new();
    if moment_is_derivative {
        for eq in equations {
            // d/dt(H·X) − (dX/dt)·H = M·X: conserved when the last two cancel.
            if eq.transport.add(&eq.actions).is_zero() && !eq.momentum.is_zero() {
                out.push(FirstIntegral {
                    expression: eq.momentum.without_constant_factors(),
                    origin: Origin::Projection(eq.axis),
                    verified: false,
                });
            }
        }
    }
    if energy.working_loads.is_empty() {
        out.push(FirstIntegral {
            expression: energy.kinetic.add(&energy.potential),
            origin: Origin::Energy,
            verified: false,
        });
    }
    out
}

/// Marks each integral verified when d/dt of it vanishes on the motion.
pub fn verify(integrals: &mut [FirstIntegral], solved: &SolvedForm) {
    for i in integrals {
        i.verified = solved.vanishes_on_motion(&i.expression.dt());
    }
}
