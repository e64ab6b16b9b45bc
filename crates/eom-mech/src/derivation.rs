//! [`Derivation`], the whole worked solution as plain data, and the
//! derived quantities it answers for (`omega(F)`, `H(P)`, a solved
//! unknown). [`crate::derive`] builds it.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, UnitVector, Vector};

use crate::approximation::{ApproximateSystem, SteadyMotion};
use crate::checks::CheckOutcome;
use crate::dynamics::{Action, Kinetics, ProjectedEquation};
use crate::evaluate::Value;
use crate::integrals::{Energy, FirstIntegral};
use crate::kinematics::{self, RotationStep};
use crate::lagrange::LagrangeCheck;
use crate::model::{Model, PointId, Quantity};
use crate::reactions::Reactions;
use crate::screw::Screw;
use crate::solved::SolvedForm;

/// Question 1: kinematics.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The rotation diagram.
    pub rotations: Vec<RotationStep>,
    /// ω of every frame but the referential, in tree order.
    pub angular_velocities: Vec<(FrameId, Vector)>,
    /// The body's angular acceleration.
    pub angular_acceleration: Vector,
    /// d/dt of the unit vectors of the intermediate frames.
    pub unit_vector_derivatives: Vec<(UnitVector, Vector)>,
    /// The kinematic screw at the moment point, then at the mass center
    /// when that is another point.
    pub kinematic_screws: Vec<Screw>,
    /// v_G.
    pub center_velocity: Vector,
    /// a_G.
    pub center_acceleration: Vector,
}

/// The whole derivation.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The model it was derived from.
    pub model: Model,
    /// The moment point.
    pub point: PointId,
    /// Question 1.
    pub kinematics: Kinematics,
    /// Question 2 and the dynamic screw.
    pub kinetics: Kinetics,
    /// Question 3: each load, and their sum.
    pub actions: Vec<Action>,
    /// The action screw at the moment point.
    pub action_screw: Screw,
    /// Question 4: the projected moment equations.
    pub equations: Vec<ProjectedEquation>,
    /// Kinetic and potential energy.
    pub energy: Energy,
    /// The first integrals.
    pub integrals: Vec<FirstIntegral>,
    /// The reactions, when there are unknowns the resultant equation
    /// solves.
    pub reactions: Option<Reactions>,
    /// The unknowns projections of the moment equation solve (a motor
    /// torque that keeps a rotation imposed), when they hold some.
    pub moment_unknowns: Option<crate::moment_unknowns::MomentUnknowns>,
    /// Question 5: each approximation.
    pub approximations: Vec<ApproximateSystem>,
    /// The exact steady motions.
    pub steady_motions: Vec<SteadyMotion>,
    /// M(q)·q̈ = f(q, q̇).
    pub solved: SolvedForm,
    /// The Lagrange cross-check.
    pub lagrange: LagrangeCheck,
    /// The analyses of the model's `linearize` statements.
    pub linearizations: Vec<crate::linearize::Linearization>,
    /// The model's `check` statements.
    pub checks: Vec<CheckOutcome>,
}

impl Derivation {
    /// The moment point's name.
    pub fn point_name(&self) -> &str {
        self.model.point_name(self.point)
    }

    /// The value of a derived quantity, when the derivation has it.
    pub fn quantity(&self, q: &Quantity) -> Option<Value> {
        let tree = &self.model.tree;
        Some(match q {
            Quantity::AngularVelocity(f) => Value::Vector(tree.angular_velocity(*f)),
            Quantity::AngularAcceleration(f) => Value::Vector(tree.angular_acceleration(*f)),
            Quantity::Velocity(p) => Value::Vector(
                kinematics::velocity_and_acceleration(&self.model, *p)
                    .ok()?
                    .0,
            ),
            Quantity::Acceleration(p) => Value::Vector(
                kinematics::velocity_and_acceleration(&self.model, *p)
                    .ok()?
                    .1,
            ),
            Quantity::AngularMomentum(p, _) if *p == self.point => {
                Value::Vector(self.kinetics.kinetic_screw.moment.clone())
            }
            Quantity::DynamicMoment(p, _) if *p == self.point => {
                Value::Vector(self.kinetics.dynamic_screw.moment.clone())
            }
            Quantity::AngularMomentum(p, _) => {
                let r = kinematics::relative_position(&self.model, *p, self.point).ok()?;
                let s = Screw {
                    point: self.point_name().to_string(),
                    resultant: self.kinetics.kinetic_screw.resultant.clone(),
                    moment: self.kinetics.kinetic_screw.moment.clone(),
                };
                Value::Vector(s.transported(tree, self.model.point_name(*p), &r).moment)
            }
            Quantity::DynamicMoment(p, _) => {
                let r = kinematics::relative_position(&self.model, *p, self.point).ok()?;
                Value::Vector(
                    self.kinetics
                        .dynamic_screw
                        .transported(tree, self.model.point_name(*p), &r)
                        .moment,
                )
            }
            Quantity::Momentum(_) => Value::Vector(self.kinetics.kinetic_screw.resultant.clone()),
            Quantity::KineticEnergy(_) => Value::Scalar(self.energy.kinetic.clone()),
            Quantity::PotentialEnergy(_) => Value::Scalar(self.energy.potential.clone()),
        })
    }

    /// The solved value of an unknown.
    pub fn unknown(&self, s: &Symbol) -> Option<&Expr> {
        let from_resultant = self.reactions.iter().flat_map(|r| &r.values);
        let from_moments = self.moment_unknowns.iter().flat_map(|m| &m.values);
        from_resultant
            .chain(from_moments)
            .find(|(u, _)| u == s)
            .map(|(_, v)| v)
    }

    /// Every solved unknown, from the resultant or from a projection of
    /// the moment equation, in the order of the model's `unknowns`.
    pub fn solved_unknowns(&self) -> Vec<(&Symbol, &Expr)> {
        let from_resultant = self.reactions.iter().flat_map(|r| &r.values);
        let from_moments = self.moment_unknowns.iter().flat_map(|m| &m.values);
        let mut all: Vec<(&Symbol, &Expr)> = from_resultant
            .chain(from_moments)
            .map(|(s, v)| (s, v))
            .collect();
        let declared = self.model.unknown_symbols();
        all.sort_by_key(|(s, _)| declared.iter().position(|d| d == *s));
        all
    }
}
