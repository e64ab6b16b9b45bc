//! Question 1 of the exam for any model: the rotation diagram, angular
//! velocities, derivatives of unit vectors, positions, velocities and
//! accelerations of points, and the kinematic screw.

use eom_cas::Expr;
use eom_frames::{FrameId, FrameTree, UnitVector, Vector};

use crate::model::{Model, PointId, PointKind};
use crate::DeriveError;

/// One elementary rotation of the diagram: `parent → frame` by `angle`
/// about `axis`.
#[derive(Clone, Debug)]
pub struct RotationStep {
    /// The frame rotated from.
    pub parent: FrameId,
    /// The frame obtained.
    pub frame: FrameId,
    /// The angle.
    pub angle: Expr,
    /// The shared axis.
    pub axis: UnitVector,
}

/// The rotation diagram: every elementary rotation in tree order.
pub fn rotation_diagram(tree: &FrameTree) -> Vec<RotationStep> {
    tree.frames()
        .filter_map(|frame| {
            let parent = tree.parent(frame)?;
            let (angle, axis) = tree.rotation(frame)?;
            Some(RotationStep {
                parent,
                frame,
                angle: angle.clone(),
                axis,
            })
        })
        .collect()
}

/// The derivative of every unit vector born in an intermediate frame (not
/// the referential, whose vectors are constant), and of the body's own
/// frame's vectors that `differentiated` hold (the mass center's position
/// and velocity: the compound pendulum's a(G) comes from dx̂ₐ/dt).
pub fn unit_vector_derivatives(
    tree: &FrameTree,
    body: FrameId,
    differentiated: &[&Vector],
) -> Vec<(UnitVector, Vector)> {
    let used = |e: UnitVector| {
        differentiated
            .iter()
            .any(|v| v.terms().iter().any(|(u, _)| *u == e))
    };
    tree.unit_vectors()
        .filter(|e| {
            let born = tree.born_in(*e);
            born != tree.referential() && (born != body || used(*e))
        })
        .map(|e| (e, tree.unit_vector_derivative(e)))
        .collect()
}

/// The position of a point from a point fixed in the referential: the fixed
/// point and the position vector.
pub fn position(model: &Model, point: PointId) -> Result<(PointId, Vector), DeriveError> {
    let mut offset = Vector::zero();
    let mut current = point;
    for _ in 0..=model.points.len() {
        match &model.point(current).kind {
            PointKind::Fixed(frame) if *frame == model.tree.referential() => {
                return Ok((current, offset));
            }
            PointKind::Fixed(frame) => {
                return Err(DeriveError::PointInMovingFrame {
                    point: current,
                    name: model.point_name(current).to_string(),
                    frame: model.tree.frame_name(*frame).to_string(),
                })
            }
            PointKind::Offset { base, offset: o } => {
                offset = o.add(&offset);
                current = *base;
            }
        }
    }
    Err(DeriveError::PointCycle {
        point,
        name: model.point_name(point).to_string(),
    })
}

/// Velocity and acceleration of a point relative to the referential, by
/// differentiating its position from a fixed point.
pub fn velocity_and_acceleration(
    model: &Model,
    point: PointId,
) -> Result<(Vector, Vector), DeriveError> {
    let (_, r) = position(model, point)?;
    let v = model.tree.derivative(&r);
    let a = model.tree.derivative(&v);
    Ok((v, a))
}

/// The vector from point `from` to point `to`.
pub fn relative_position(model: &Model, from: PointId, to: PointId) -> Result<Vector, DeriveError> {
    let (origin_a, a) = position(model, from)?;
    let (origin_b, b) = position(model, to)?;
    if origin_a != origin_b {
        return Err(DeriveError::UnrelatedPoints {
            points: (from, to),
            names: (
                model.point_name(from).to_string(),
                model.point_name(to).to_string(),
            ),
        });
    }
    Ok(b.sub(&a))
}
