//! Kane's method: the equations of motion as F_r + F_r* = 0, one per
//! generalized speed u_r, from the partial velocities ∂v/∂u_r and partial
//! angular velocities ∂ω/∂u_r of the bodies.
//!
//! This is the formulation eom will derive systems of several bodies with.
//! The core ([`equations`]) knows nothing of the one-body [`Model`]: it
//! takes the kinematics of each body ([`BodyMotion`]; a particle is a body
//! whose central inertia is zero), a uniform gravity field and the applied
//! loads ([`Load`]). The reactions of ideal joints do no work in any motion
//! the speeds allow, so they are absent; a load whose virtual work still
//! carries unknowns is reported ([`KaneError::UnknownsInLoad`]), never
//! dropped. One whose unknowns do no virtual work (a motor torque along a
//! rotation imposed as a function of time) has no part in F_r, as a
//! reaction has none.
//!
//! For now the generalized speeds are the coordinates' rates, u_r = q̇_r,
//! but the core only sees their symbols: each partial velocity is the
//! partial derivative of a vector's coefficients with respect to u_r, so
//! chosen speeds can replace the rates without changing it.
//!
//! [`kane_equations`] builds the one body of today's [`Model`] and runs the
//! core. The derivation does not call it yet; the tests check that its
//! equations hold on the Newton–Euler motion and determine the same
//! accelerations.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, FrameTree, Vector};
use thiserror::Error;

use crate::dynamics;
use crate::inertia::InertiaOperator;
use crate::kinematics;
use crate::model::Model;
use crate::DeriveError;

/// The kinematics and mass data of one body.
#[derive(Clone, Debug)]
pub struct BodyMotion {
    /// The frame it is attached to.
    pub frame: FrameId,
    /// Its mass.
    pub mass: Expr,
    /// ω, relative to the referential.
    pub omega: Vector,
    /// α = dω/dt in the referential.
    pub alpha: Vector,
    /// v_G.
    pub center_velocity: Vector,
    /// a_G.
    pub center_acceleration: Vector,
    /// The inertia operator about the mass center (zero for a particle).
    pub central_inertia: InertiaOperator,
}

/// An applied load, with the motion it works through.
#[derive(Clone, Debug)]
pub enum Load {
    /// A force F at a point of velocity v_P: F·∂v_P/∂u_r.
    Force {
        /// What it is, for reports.
        label: String,
        /// The force.
        force: Vector,
        /// The velocity of its point of application.
        velocity: Vector,
    },
    /// A torque Γ on a body: Γ·∂ω_B/∂u_r.
    Torque {
        /// What it is, for reports.
        label: String,
        /// The torque.
        torque: Vector,
        /// The index of the body in [`KaneSystem::bodies`] (out of range
        /// is a bug of the caller, and panics).
        body: usize,
    },
}

impl Load {
    fn label(&self) -> &str {
        match self {
            Load::Force { label, .. } | Load::Torque { label, .. } => label,
        }
    }

    fn vector(&self) -> &Vector {
        match self {
            Load::Force { force, .. } => force,
            Load::Torque { torque, .. } => torque,
        }
    }
}

/// What Kane's method needs: the speeds, the bodies and the loads.
#[derive(Clone, Debug)]
pub struct KaneSystem {
    /// The generalized speeds u_r (for now the coordinates' rates).
    pub speeds: Vec<Symbol>,
    /// The bodies.
    pub bodies: Vec<BodyMotion>,
    /// The uniform gravity field g (an acceleration), acting on every body
    /// at its mass center.
    pub gravity: Option<Vector>,
    /// The applied loads, reactions of ideal joints excluded.
    pub loads: Vec<Load>,
}

/// Kane's equations F_r + F_r* = 0.
#[derive(Clone, Debug)]
pub struct KaneEquations {
    /// The generalized speeds u_r.
    pub speeds: Vec<Symbol>,
    /// ∂ω_B/∂u_r, per speed, per body.
    pub partial_angular_velocities: Vec<Vec<Vector>>,
    /// ∂v_G/∂u_r of each body's mass center, per speed, per body.
    pub partial_velocities: Vec<Vec<Vector>>,
    /// The generalized active forces F_r.
    pub active: Vec<Expr>,
    /// The generalized inertia forces F_r*.
    pub inertia: Vec<Expr>,
}

impl KaneEquations {
    /// F_r + F_r*, zero on the motion.
    pub fn residual(&self, r: usize) -> Expr {
        self.active[r].add(&self.inertia[r])
    }

    /// Every residual, in the order of the speeds.
    pub fn residuals(&self) -> Vec<Expr> {
        (0..self.speeds.len()).map(|r| self.residual(r)).collect()
    }
}

/// Why Kane's equations could not be formed.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum KaneError {
    /// The kinematics or inertia of the model could not be derived.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// A load involves the unknowns: a reaction that works in some motion
    /// the speeds allow, which Kane's method cannot leave out.
    #[error("the load `{0}` involves the unknowns and works in a motion the speeds allow; Kane's method leaves out only the reactions of ideal joints")]
    UnknownsInLoad(String),
}

/// ∂v/∂u, coefficient by coefficient: the unit vectors depend on the
/// coordinates and time, never on the speeds.
pub fn partial(v: &Vector, u: &Symbol) -> Vector {
    v.map_coefficients(|c| c.partial(u))
}

/// ∂v/∂u_r for each speed.
pub fn partials(v: &Vector, speeds: &[Symbol]) -> Vec<Vector> {
    speeds.iter().map(|u| partial(v, u)).collect()
}

fn mentions_unknowns(v: &Vector) -> bool {
    v.terms()
        .iter()
        .any(|(_, c)| c.symbols().iter().any(|s| matches!(s, Symbol::Unknown(_))))
}

/// Forms F_r and F_r* for every speed.
pub fn equations(tree: &FrameTree, system: &KaneSystem) -> Result<KaneEquations, KaneError> {
    let per_speed = |of: &dyn Fn(&BodyMotion) -> &Vector| -> Vec<Vec<Vector>> {
        let per_body: Vec<Vec<Vector>> = system
            .bodies
            .iter()
            .map(|b| partials(of(b), &system.speeds))
            .collect();
        (0..system.speeds.len())
            .map(|r| per_body.iter().map(|p| p[r].clone()).collect())
            .collect()
    };
    let partial_velocities = per_speed(&|b| &b.center_velocity);
    let partial_angular_velocities = per_speed(&|b| &b.omega);
    let works_with_unknowns = |load: &Load| {
        mentions_unknowns(load.vector())
            && system.speeds.iter().enumerate().any(|(r, u)| {
                virtual_work(tree, load, u, &partial_angular_velocities[r])
                    .symbols()
                    .iter()
                    .any(|s| matches!(s, Symbol::Unknown(_)))
            })
    };
    if let Some(load) = system.loads.iter().find(|l| works_with_unknowns(l)) {
        return Err(KaneError::UnknownsInLoad(load.label().to_string()));
    }
    let effective: Vec<(Vector, Vector)> = system
        .bodies
        .iter()
        .map(|b| effective_loads(tree, b))
        .collect();
    let active = (0..system.speeds.len())
        .map(|r| {
            let (v, w) = (&partial_velocities[r], &partial_angular_velocities[r]);
            active_force(tree, system, &system.speeds[r], v, w)
        })
        .collect();
    let inertia = partial_velocities
        .iter()
        .zip(&partial_angular_velocities)
        .map(|(v, w)| inertia_force(tree, &effective, v, w))
        .collect();
    Ok(KaneEquations {
        speeds: system.speeds.clone(),
        partial_angular_velocities,
        partial_velocities,
        active,
        inertia,
    })
}

/// m a_G and I_G·α + ω × (I_G·ω) (dH_G/dt, the operator turning with the
/// body whatever basis it is written on).
fn effective_loads(tree: &FrameTree, body: &BodyMotion) -> (Vector, Vector) {
    let inertia = &body.central_inertia;
    let spin = inertia.apply(tree, &body.omega);
    let moment = inertia
        .apply(tree, &body.alpha)
        .add(&tree.cross(&body.omega, &spin));
    (body.center_acceleration.scale(&body.mass), moment)
}

/// F_r* = Σ_B −(m a_G)·∂v_G/∂u_r − (dH_G/dt)·∂ω_B/∂u_r.
fn inertia_force(
    tree: &FrameTree,
    effective: &[(Vector, Vector)],
    velocities: &[Vector],
    angular_velocities: &[Vector],
) -> Expr {
    let pieces: Vec<Expr> = effective
        .iter()
        .zip(velocities.iter().zip(angular_velocities))
        .flat_map(|((force, moment), (v, w))| [tree.dot(force, v), tree.dot(moment, w)])
        .collect();
    Expr::sum(&pieces).neg()
}

/// F_r: gravity on every body, then each load, for the speed `u` whose
/// partial velocities and angular velocities of the bodies are given.
fn active_force(
    tree: &FrameTree,
    system: &KaneSystem,
    u: &Symbol,
    velocities: &[Vector],
    angular_velocities: &[Vector],
) -> Expr {
    let mut total = Expr::zero();
    if let Some(g) = &system.gravity {
        for (body, v) in system.bodies.iter().zip(velocities) {
            total = total.add(&tree.dot(&g.scale(&body.mass), v));
        }
    }
    for load in &system.loads {
        total = total.add(&virtual_work(tree, load, u, angular_velocities));
    }
    total
}

/// A load's share of F_r: its force on ∂v/∂u_r at its point, or its torque
/// on the body's ∂ω/∂u_r (`angular_velocities`, one per body).
fn virtual_work(tree: &FrameTree, load: &Load, u: &Symbol, angular_velocities: &[Vector]) -> Expr {
    match load {
        Load::Force {
            force, velocity, ..
        } => tree.dot(force, &partial(velocity, u)),
        Load::Torque { torque, body, .. } => tree.dot(torque, &angular_velocities[*body]),
    }
}

/// Kane's equations of the one body of a version-1 model.
pub fn kane_equations(model: &Model) -> Result<KaneEquations, KaneError> {
    equations(&model.tree, &system(model)?)
}

/// The [`KaneSystem`] of a version-1 model: its body, its gravity, its
/// forces and torques (every torque acts on the body, as in
/// [`dynamics::actions`]), and the reactions of the joints whose point some
/// speed moves (they would work, and [`equations`] reports them).
pub fn system(model: &Model) -> Result<KaneSystem, KaneError> {
    let speeds = model.coordinate_symbols(1);
    let bodies = vec![body_motion(model)?];
    let gravity = model
        .gravity
        .as_ref()
        .map(|g| g.direction.scale(&g.magnitude));
    let mut loads = working_joints(model, &speeds)?;
    for f in &model.forces {
        loads.push(Load::Force {
            label: f.name.clone(),
            force: f.vector.clone(),
            velocity: kinematics::velocity_and_acceleration(model, f.at)?.0,
        });
    }
    loads.extend(model.torques.iter().map(|t| Load::Torque {
        label: t.name.clone(),
        torque: t.vector.clone(),
        body: 0,
    }));
    Ok(KaneSystem {
        speeds,
        bodies,
        gravity,
        loads,
    })
}

fn body_motion(model: &Model) -> Result<BodyMotion, DeriveError> {
    let tree = &model.tree;
    let body = &model.body();
    let (center_velocity, center_acceleration) =
        kinematics::velocity_and_acceleration(model, body.center)?;
    Ok(BodyMotion {
        frame: body.frame,
        mass: body.mass.clone(),
        omega: tree.angular_velocity(body.frame),
        alpha: tree.angular_acceleration(body.frame),
        center_velocity,
        center_acceleration,
        central_inertia: dynamics::inertia_at(model, body.center)?,
    })
}

/// The joints whose point moves in some motion the speeds allow, as forces
/// on the body. A joint at a point no speed moves is ideal: absent.
fn working_joints(model: &Model, speeds: &[Symbol]) -> Result<Vec<Load>, DeriveError> {
    let tree = &model.tree;
    let mut out = Vec::new();
    for j in &model.joints {
        let (velocity, _) = kinematics::velocity_and_acceleration(model, j.at)?;
        if partials(&velocity, speeds).iter().all(|p| p.is_zero(tree)) {
            continue;
        }
        let force = if j.on == model.body().frame {
            j.reaction.clone()
        } else {
            j.reaction.neg()
        };
        out.push(Load::Force {
            label: format!("joint at {}", model.point_name(j.at)),
            force,
            velocity,
        });
    }
    Ok(out)
}
