//! First integrals, found rather than listed: a projection whose equation
//! reduces to d/dt(H·X) = 0, the energy T + V when every load outside V
//! does no work, and Jacobi's integral h = Σ q̇ ∂ℒ/∂q̇ − ℒ when the only
//! work is that of a motion imposed as a function of time and ℒ = T − V has
//! no explicit time. Each is verified: its time derivative vanishes once
//! the solved accelerations are substituted.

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
    /// Jacobi's integral h = Σ q̇ ∂ℒ/∂q̇ − ℒ (a rotation imposed at a
    /// constant rate, ℒ without explicit time).
    Jacobi,
}

/// A motion the model imposes as a function of time: kept up by a load the
/// model does not list, which does work.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Imposed {
    /// The rotation of a frame (`frame a = rotate 0 by Omega*t …`).
    Rotation {
        /// The frame's name.
        frame: String,
        /// Whether its angle's second derivative is zero.
        constant_rate: bool,
    },
    /// The motion of the named point (`point P = O + a*sin(w*t)*x0`).
    Point(String),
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
    /// The motions imposed as functions of time, whose upkeep works too.
    pub imposed: Vec<Imposed>,
    /// h = Σ q̇ ∂ℒ/∂q̇ − ℒ, when motions are imposed, no listed load
    /// works and ℒ = T − V has no explicit time.
    pub jacobi: Option<Expr>,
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
        let (v, _) = kinematics::velocity_and_acceleration(model, model.body().center)?;
        let inertia = crate::dynamics::inertia_at(model, model.body().center)?;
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
    // A joint's power is F·v(P): zero at a fixed point whatever the
    // rotations imposed; a listed load with power works.
    let working_loads: Vec<String> = actions
        .iter()
        .filter(|a| a.potential.is_none() && !a.power.is_zero())
        .map(|a| a.label.clone())
        .collect();
    // A motion imposed as a function of time (a frame turned by Ω t) is
    // kept up by a load the model does not list, and that load works.
    let imposed = imposed_motions(model);
    let lagrangian = kinetic.sub(&potential);
    // A load whose power has no rate in it (a motor torque Γ z0 on a frame
    // turned at Ω: power Γ Ω) does no virtual work: it only keeps the
    // imposed motion, as an unlisted load would.
    let rates = model.coordinate_symbols(1);
    let only_keeps_imposed = |a: &Action| !rates.iter().any(|r| a.power.mentions(r));
    let virtual_work = actions
        .iter()
        .any(|a| a.potential.is_none() && !a.power.is_zero() && !only_keeps_imposed(a));
    let jacobi = (!virtual_work && !imposed.is_empty() && !lagrangian.mentions(&Symbol::Time))
        .then(|| {
            model
                .coordinate_symbols(1)
                .iter()
                .fold(lagrangian.neg(), |h, rate| {
                    h.add(&Expr::symbol(rate.clone()).mul(&lagrangian.partial(rate)))
                })
        });
    Ok(Energy {
        kinetic,
        potential,
        conservative_loads,
        working_loads,
        imposed,
        jacobi,
    })
}

/// The rotations and points whose motion the model imposes as a function
/// of time.
pub fn imposed_motions(model: &Model) -> Vec<Imposed> {
    let tree = &model.tree;
    let rotations = tree.frames().filter_map(|f| {
        let (angle, _) = tree.rotation(f)?;
        angle.mentions(&Symbol::Time).then(|| Imposed::Rotation {
            frame: tree.frame_name(f).to_string(),
            constant_rate: angle.dt().dt().is_zero(),
        })
    });
    let points = model.points.iter().filter_map(|p| match &p.kind {
        PointKind::Offset { offset, .. }
            if offset
                .terms()
                .iter()
                .any(|(_, c)| c.mentions(&Symbol::Time)) =>
        {
            Some(Imposed::Point(p.name.clone()))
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
    if energy.working_loads.is_empty() && energy.imposed.is_empty() {
        out.push(FirstIntegral {
            expression: energy.kinetic.add(&energy.potential),
            origin: Origin::Energy,
            verified: false,
        });
    }
    if let Some(h) = &energy.jacobi {
        out.push(FirstIntegral {
            expression: h.clone(),
            origin: Origin::Jacobi,
            verified: false,
        });
    }
    out
}

/// Marks each integral verified when d/dt of it vanishes on the motion.
pub fn verify(integrals: &mut [FirstIntegral], solved: &SolvedForm) {
    for i in integrals {
        i.verified = solved.constant_on_motion(&i.expression);
    }
}
