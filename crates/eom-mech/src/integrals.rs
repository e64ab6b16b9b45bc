//! First integrals, found rather than listed: a projection whose equation
//! reduces to d/dt(H·X) = 0, and the energy T + V when every load other
//! than gravity does no work. Each is verified: its time derivative
//! vanishes once the solved accelerations are substituted.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameTree, UnitVector, Vector};

use crate::dynamics::{Action, Kinetics, ProjectedEquation};
use crate::kinematics;
use crate::model::{Model, PointKind};
use crate::screw::Screw;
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
    /// V: the sum of the potentials of the conservative loads (gravity, a
    /// force constant in the referential), zero without them.
    pub potential: Expr,
    /// The loads V accounts for, by label.
    pub conservative_loads: Vec<String>,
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
        let (v, _) = kinematics::velocity_and_acceleration(model, &model.body().center)?;
        let inertia = crate::dynamics::inertia_at(model, &model.body().center)?;
        let h = inertia.apply(tree, omega);
        let translation = tree.dot(&v, &v).mul(&model.body().mass);
        translation.add(&tree.dot(omega, &h)).mul(&half)
    };
    let potential = actions
        .iter()
        .filter_map(|a| a.potential.as_ref())
        .fold(Expr::zero(), |v, p| v.add(p));
    let conservative_loads = actions
        .iter()
        .filter(|a| a.potential.is_some())
        .map(|a| a.label.clone())
        .collect();
    let mut working_loads: Vec<String> = actions
        .iter()
        .filter(|a| a.potential.is_none() && !a.power.is_zero())
        .map(|a| a.label.clone())
        .collect();
    // A motion imposed as a function of time (a frame turned by Ω t) is
    // kept up by a load the model does not list, and that load works.
    working_loads.extend(imposed_motions(model));
    Ok(Energy {
        kinetic,
        potential,
        conservative_loads,
        working_loads,
    })
}

/// The rotations and points whose motion the model imposes as a function
/// of time, in words.
pub fn imposed_motions(model: &Model) -> Vec<String> {
    let tree = &model.tree;
    let rotations = tree.frames().filter_map(|f| {
        let (angle, _) = tree.rotation(f)?;
        angle.mentions(&Symbol::Time).then(|| {
            format!(
                "the rotation of {}, imposed as a function of time,",
                tree.frame_name(f)
            )
        })
    });
    let points = model.points.iter().filter_map(|p| match &p.kind {
        PointKind::Offset { offset, .. }
            if offset
                .terms()
                .iter()
                .any(|(_, c)| c.mentions(&Symbol::Time)) =>
        {
            Some(format!(
                "the motion of {}, imposed as a function of time,",
                p.name
            ))
        }
        _ => None,
    });
    rotations.chain(points).collect()
}

/// Whether H·X can be conserved: (dX/dt)·H + M·X = 0, the test [`find`]
/// makes, without projecting the dynamic moment (the costly part of a
/// projection) on an axis that fails it, as nearly all do.
pub fn may_be_conserved(
    tree: &FrameTree,
    kinetics: &Kinetics,
    actions: &Screw,
    axis: UnitVector,
) -> bool {
    let moment = tree.dot(&actions.moment, &Vector::unit(axis));
    let transport = tree.dot(
        &tree.unit_vector_derivative(axis),
        &kinetics.kinetic_screw.moment,
    );
    moment.add(&transport).is_zero()
}

/// The first integrals of the projected equations and of the energy.
///
/// `equations` are the projections the model's equations use; `others`,
/// projections on every other unit vector of the tree, which are not
/// equations of motion but can still be conserved (H·z0 of a top whose
/// equations are written on body axes). An integral equal, up to a constant
/// factor, to one already found is not repeated.
pub fn find(
    equations: &[ProjectedEquation],
    others: &[ProjectedEquation],
    moment_is_derivative: bool,
    energy: &Energy,
) -> Vec<FirstIntegral> {
    let mut out: Vec<FirstIntegral> = Vec::new();
    if moment_is_derivative {
        for eq in equations.iter().chain(others) {
            // d/dt(H·X) − (dX/dt)·H = M·X: conserved when the last two cancel.
            if !eq.transport.add(&eq.actions).is_zero() || eq.momentum.is_zero() {
                continue;
            }
            let expression = eq.momentum.without_constant_factors();
            let known = out.iter().any(|i| {
                i.expression.equals(&expression) || i.expression.equals(&expression.neg())
            });
            if !known {
                out.push(FirstIntegral {
                    expression,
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
