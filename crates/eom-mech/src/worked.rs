//! Which derivation a model gets: the exam's worked solution (questions 1
//! to 5, the moment equation projected on the rotation axes) for one rigid
//! body about a fixed point, as version 1 always did, and the system's
//! (Kane's method, per body) for everything else.

use crate::dynamics;
use crate::model::{JointKind, Model};
use crate::{derive, derive_system, Derivation, DeriveError, SystemDerivation};

/// A model's derivation.
#[derive(Clone, Debug)]
pub enum Worked {
    /// One rigid body about a fixed point: the exam's derivation.
    Exam(Box<Derivation>),
    /// Several bodies, particles, or joints other than ball joints.
    System(Box<SystemDerivation>),
}

impl Worked {
    /// The model derived.
    pub fn model(&self) -> &Model {
        match self {
            Worked::Exam(d) => &d.model,
            Worked::System(d) => &d.model,
        }
    }

    /// The outcomes of the model's `check` statements.
    pub fn checks(&self) -> &[crate::checks::CheckOutcome] {
        match self {
            Worked::Exam(d) => &d.checks,
            Worked::System(d) => &d.checks,
        }
    }
}

/// Whether the model is what version 1 derives: one rigid body, no
/// particle, ball joints only, no chosen speeds, isolations or `method`, and the moment equation's axes given or
/// every coordinate a rotation angle (a top on a table, whose tip's
/// position is a coordinate, is a system).
pub fn is_single_body(model: &Model) -> bool {
    model.bodies.len() == 1
        && model.particles.is_empty()
        && model.speeds.is_none()
        && model.isolations.is_empty()
        && model.method.is_none()
        && model
            .joints
            .iter()
            .all(|j| matches!(j.kind, JointKind::Spherical))
        && (model.equations.is_some() || dynamics::default_axes(model).is_ok())
}

/// Derives a model the way its shape asks for.
pub fn derive_worked(model: &Model) -> Result<Worked, DeriveError> {
    if is_single_body(model) {
        derive(model).map(|d| Worked::Exam(Box::new(d)))
    } else {
        derive_system(model).map(|d| Worked::System(Box::new(d)))
    }
}
