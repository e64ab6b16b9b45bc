//! The derivation of eom: from a [`Model`] to the whole worked solution.
//!
//! In the exam's order: kinematics (rotation diagram, angular velocities,
//! derivatives of unit vectors, kinematic screws, v and a of the mass
//! center), kinetics (inertia operator, kinetic and dynamic screws), actions
//! (the action screw), the fundamental theorem of dynamics projected on
//! chosen axes, first integrals (found, and verified on the motion),
//! reactions, approximations and steady motions, the solved form
//! M(q)·q̈ = f(q, q̇), and a Lagrange cross-check. [`derive`] does it all;
//! the [`Derivation`] it returns is plain data that emitters only print.
//! Nothing here prints, reads files or uses floating point.
#![warn(missing_docs)]

pub mod approximation;
pub mod checks;
pub mod constraints;
mod derivation;
mod derive;
pub mod dynamics;
mod elimination;
pub mod evaluate;
pub mod inertia;
pub mod integrals;
pub mod isolation;
pub mod joints;
pub mod kane;
pub mod kinematics;
pub mod lagrange;
pub mod lagrange_system;
pub mod linearize;
mod lower;
pub mod model;
pub mod moment_unknowns;
pub mod newton_euler;
pub mod potential;
pub mod reactions;
pub mod sampled;
pub mod screw;
pub mod sections;
pub mod solved;
pub mod speeds;
pub mod system;
mod worked;

pub use derivation::{Derivation, Kinematics};
pub use derive::derive;
pub use lower::{lower, lower_expression};
pub use model::{Model, PointId};
pub use system::{derive_system, SystemDerivation};
pub use worked::{derive_worked, is_single_body, Worked};

use thiserror::Error;

/// Why a model could not be derived.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum DeriveError {
    /// A point fixed in a moving frame, whose position is then unknown.
    #[error("point `{name}` is fixed in the moving frame `{frame}`; give its position from a fixed point (`point {name} = O + ...`)")]
    PointInMovingFrame {
        /// The point.
        point: PointId,
        /// Its name.
        name: String,
        /// The frame.
        frame: String,
    },
    /// Points defined from each other in a loop.
    #[error("point `{name}` is defined through itself")]
    PointCycle {
        /// The point.
        point: PointId,
        /// Its name.
        name: String,
    },
    /// Two points measured from different fixed points.
    #[error("points `{}` and `{}` are not measured from the same fixed point", names.0, names.1)]
    UnrelatedPoints {
        /// The points, as the derivation met them.
        points: (PointId, PointId),
        /// Their names.
        names: (String, String),
    },
    /// Inertia given in a frame where it is not constant in the body.
    #[error("the inertia is given in frame `{frame}`, where it is not constant in body `{body}`")]
    InertiaNotConstant {
        /// The frame it is given in.
        frame: String,
        /// The body's frame.
        body: String,
    },
    /// A coordinate that is not a rotation angle has no default axis.
    #[error("coordinate `{0}` is not a rotation angle, so it has no default projection axis: the projections must be given")]
    NoDefaultAxis(String),
    /// The projection axes are not one per coordinate and one per unknown
    /// they solve.
    #[error("{}", axes_count(*axes, *coordinates, unknowns))]
    AxesCount {
        /// How many axes the `equations` statement gives.
        axes: usize,
        /// How many coordinates the model declares.
        coordinates: usize,
        /// The unknowns the projections hold (a motor torque's).
        unknowns: Vec<String>,
    },
    /// The equations do not determine the accelerations in any state.
    #[error("the projected equations do not determine the accelerations in any state (det M = 0 identically): {0}")]
    SingularEverywhere(String),
    /// An equation of motion is not linear in the accelerations.
    #[error("equation {0} is not linear in the accelerations")]
    NotLinearInAccelerations(usize),
    /// The unknowns appear in a moment equation: through `load`'s moment
    /// on `axis`.
    #[error("the moment equation on `{axis}` involves the unknowns of {load}, which it cannot solve for")]
    UnknownsInMomentEquation {
        /// The projection axis.
        axis: String,
        /// The load whose moment brings them (`torque motor`, `joint at O`).
        load: String,
        /// The index of the torque statement, when the load is a torque.
        torque: Option<usize>,
        /// The unit vectors on which no load's moment has an unknown.
        free_axes: Vec<String>,
    },
    /// The resultant equation is not linear in the unknowns.
    #[error("the resultant equation is not linear in the unknowns")]
    ReactionsNotLinear,
    /// The resultant equation does not determine the unknowns.
    #[error("the resultant equation does not determine the unknowns")]
    ReactionsUndetermined,
    /// An approximation that cannot be applied.
    #[error("cannot apply the approximation `{0}`: only H(P) and D(P) at the moment point, by a vector, are supported")]
    Approximation(String),
    /// A `linearize` statement that cannot be analysed.
    #[error("{error}")]
    Linearize {
        /// The statement's index in the model.
        index: usize,
        /// Why.
        error: linearize::LinearizeError,
    },
    /// A joint the kinematics do not allow.
    #[error("{joint}: {difference}")]
    JointNotAllowed {
        /// The joint's index in the model.
        index: usize,
        /// The joint, as written.
        joint: String,
        /// What differs: "ω(2) − ω(1) has a component on x1, a revolute
        /// joint about z0 allows none".
        difference: String,
    },
    /// A mass center that moves in its body.
    #[error("the mass center {center} is not fixed in body {body}: its position from {point} changes on the body's basis at the rate {motion}")]
    CenterNotFixed {
        /// The body's index in the model.
        body_index: usize,
        /// The mass center.
        center: String,
        /// The body's frame.
        body: String,
        /// The point of the body it is measured from.
        point: String,
        /// Its velocity relative to the body.
        motion: String,
    },
    /// A joint on a frame that carries no body, whose points are unknown.
    #[error("frame `{frame}` carries no body, so the motion of its point at {point} is unknown; join bodies (or the referential)")]
    NoPointOfFrame {
        /// The frame.
        frame: String,
        /// The joint's point.
        point: String,
    },
    /// A load on a frame that carries no body.
    #[error("frame `{0}` carries no body for the torque to act on")]
    NoBodyOnFrame(String),
    /// A joint whose far side cannot be isolated alone.
    #[error("{0}: its bodies cannot be isolated with this joint alone (they are also joined to the other side), so its reaction is not determined")]
    NoIsolation(String),
    /// A reaction asked for in a model with a particle, or a body joined to
    /// no other, whose loads on the isolated bodies no joint declares.
    #[error("{0}: its reaction is not determined here: a particle, or a body joined to no other body, may act on the isolated bodies through no declared joint; give every body its joints, or leave the reaction out")]
    UndeclaredContact(String),
    /// A system's unknown that no joint's reaction or moment uses.
    #[error("the unknown `{0}` is declared, but no joint's reaction or moment uses it; use it in a joint's `reaction` or `moment`, or leave it out")]
    UnusedUnknown(String),
    /// A load with unknowns that works in some motion the speeds allow.
    #[error("the load `{0}` involves the unknowns and works in a motion the speeds allow; Kane's method leaves out only the reactions of ideal joints")]
    UnknownsInLoad(String),
    /// The equations the model's `method` asks for disagree with Kane's
    /// cross-check: a fault of the engine, never printed as a result.
    #[error("{0} disagree with Kane's equations on this model: the engine is at fault (please report it with the model); `method kane` derives it")]
    CrossCheckFailed(String),
    /// `method newton-euler` on a model whose joints do not give one
    /// reaction-free isolation equation per coordinate.
    #[error("`method newton-euler` cannot choose the isolations: {0}")]
    NewtonEulerNotApplicable(String),
}

impl DeriveError {
    /// The code the error is reported under: its own for what the model
    /// says wrongly (an inertia, a joint, a mass center),
    /// `eom::derivation` for the rest.
    pub fn code(&self) -> eom_lang::ErrorCode {
        use eom_lang::ErrorCode;
        match self {
            DeriveError::InertiaNotConstant { .. } => ErrorCode::InertiaNotConstant,
            DeriveError::JointNotAllowed { .. } => ErrorCode::JointNotAllowed,
            DeriveError::CenterNotFixed { .. } => ErrorCode::CenterNotFixed,
            DeriveError::Linearize { error, .. } => match error {
                linearize::LinearizeError::NotCyclic(_) => ErrorCode::NominalIncomplete,
                linearize::LinearizeError::NotAMotion(_) => ErrorCode::NotAMotion,
                linearize::LinearizeError::NotConstant(_) => ErrorCode::ValueNotConstant,
                linearize::LinearizeError::Unsupported(_) => ErrorCode::Derivation,
            },
            _ => ErrorCode::Derivation,
        }
    }
}

fn axes_count(axes: usize, coordinates: usize, unknowns: &[String]) -> String {
    let count = format!("{axes} projection axes for {coordinates} coordinates");
    if unknowns.is_empty() {
        return format!("{count}: the moment equation needs one axis per coordinate");
    }
    let names: Vec<String> = unknowns.iter().map(|u| format!("`{u}`")).collect();
    format!(
        "{count} and the unknowns {} that the projections hold: the moment equation needs one axis per coordinate whose projection is free of unknowns, and one projection per unknown to solve it",
        names.join(", ")
    )
}

impl From<kane::KaneError> for DeriveError {
    fn from(e: kane::KaneError) -> DeriveError {
        match e {
            kane::KaneError::Derive(d) => d,
            kane::KaneError::UnknownsInLoad(label) => DeriveError::UnknownsInLoad(label),
        }
    }
}
