//! What a system's joints and bodies must satisfy for the model to mean
//! what it says: each joint allowed by the kinematics (the frames and
//! points already say how the bodies move; a joint only says how they act
//! on each other), and each mass center fixed in its body.
//!
//! Both are decided exactly: a velocity or angular velocity that should
//! vanish is tested with the canonical zero test, and an error names the
//! component that does not vanish.

use eom_frames::{FrameId, FrameTree, UnitVector, Vector};

use crate::kinematics;
use crate::model::{Body, Joint, JointKind, Model};
use crate::DeriveError;
use crate::PointId;

/// The velocity of the material point of frame `frame` that coincides with
/// `point` now: zero in the referential, v(Q) + ω × QP from a point Q fixed
/// in the frame (the mass center of the body on it).
pub fn material_velocity(
    model: &Model,
    point: PointId,
    frame: FrameId,
) -> Result<Vector, DeriveError> {
    let tree = &model.tree;
    if frame == tree.referential() {
        return Ok(Vector::zero());
    }
    let body = body_on(model, frame).ok_or_else(|| DeriveError::NoPointOfFrame {
        frame: tree.frame_name(frame).to_string(),
        point: model.point_name(point).to_string(),
    })?;
    let (v_center, _) = kinematics::velocity_and_acceleration(model, body.center)?;
    let r = kinematics::relative_position(model, body.center, point)?;
    Ok(v_center.add(&tree.cross(&tree.angular_velocity(frame), &r)))
}

/// The body attached to `frame`, if any.
pub fn body_on(model: &Model, frame: FrameId) -> Option<&Body> {
    model.bodies.iter().find(|b| b.frame == frame)
}

/// Checks every mass center, then every joint against the kinematics (a
/// joint's material velocities are read from its bodies' mass centers, so
/// those must be fixed in them first).
pub fn check(model: &Model) -> Result<(), DeriveError> {
    for joint in &model.joints {
        // A slider's point is a point of the body it moves, not of the one
        // it slides on.
        let frames = match joint.kind {
            JointKind::Prismatic(_) => vec![joint.on],
            // A contact point moves in both bodies.
            JointKind::Rolling => continue,
            _ => vec![joint.from, joint.on],
        };
        for frame in frames {
            if let Some(body) = body_on(model, frame) {
                check_center_fixed(model, body, joint.at)?;
            }
        }
    }
    for (index, joint) in model.joints.iter().enumerate() {
        check_joint(model, joint).map_err(|e| match e {
            DeriveError::JointNotAllowed {
                joint, difference, ..
            } => DeriveError::JointNotAllowed {
                index,
                joint,
                difference,
            },
            other => other,
        })?;
    }
    Ok(())
}

fn check_joint(model: &Model, joint: &Joint) -> Result<(), DeriveError> {
    let tree = &model.tree;
    if matches!(joint.kind, JointKind::Rolling) {
        // Its kinematics are the model's constraints.
        return Ok(());
    }
    let w1 = tree.angular_velocity(joint.from);
    let w2 = tree.angular_velocity(joint.on);
    let relative_rotation = w2.sub(&w1);
    let v1 = material_velocity(model, joint.at, joint.from)?;
    let v2 = material_velocity(model, joint.at, joint.on)?;
    let relative_velocity = v2.sub(&v1);
    let name = |f: FrameId| tree.frame_name(f).to_string();
    let omega_difference = format!("ω({}) − ω({})", name(joint.on), name(joint.from));
    let velocity_difference = format!(
        "v({p}, {}) − v({p}, {})",
        name(joint.on),
        name(joint.from),
        p = model.point_name(joint.at)
    );
    let fail = |what: String, vector: &Vector, allows: &str| DeriveError::JointNotAllowed {
        index: 0,
        joint: joint_label(model, joint),
        difference: format!(
            "{what} has a component on {}, {allows}",
            tree.unit_vector_name(nonzero_component(tree, vector, joint.from))
        ),
    };
    match &joint.kind {
        JointKind::Rolling => {}
        JointKind::Spherical | JointKind::Revolute(_) | JointKind::Fixed => {
            if !relative_velocity.is_zero(tree) {
                return Err(fail(
                    velocity_difference,
                    &relative_velocity,
                    "and the joint's point is common to both bodies",
                ));
            }
        }
        JointKind::Prismatic(axis) => {
            let across = tree.cross(&relative_velocity, axis);
            if !across.is_zero(tree) {
                let off_axis = off_axis(tree, &relative_velocity, axis);
                return Err(fail(
                    velocity_difference,
                    &off_axis,
                    &format!("a prismatic joint along {} allows none", tree.show(axis)),
                ));
            }
        }
    }
    match &joint.kind {
        JointKind::Spherical | JointKind::Rolling => Ok(()),
        JointKind::Revolute(axis) => {
            if tree.cross(&relative_rotation, axis).is_zero(tree) {
                return Ok(());
            }
            let off_axis = off_axis(tree, &relative_rotation, axis);
            Err(fail(
                omega_difference,
                &off_axis,
                &format!("a revolute joint about {} allows none", tree.show(axis)),
            ))
        }
        JointKind::Prismatic(_) | JointKind::Fixed => {
            if relative_rotation.is_zero(tree) {
                return Ok(());
            }
            let kind = match joint.kind {
                JointKind::Fixed => "a fixed joint",
                _ => "a prismatic joint",
            };
            Err(fail(
                omega_difference,
                &relative_rotation,
                &format!("{kind} allows no relative rotation"),
            ))
        }
    }
}

/// "joint revolute at P between 1 and 2".
pub fn joint_label(model: &Model, joint: &Joint) -> String {
    let tree = &model.tree;
    let kind = match joint.kind {
        JointKind::Spherical => "spherical",
        JointKind::Revolute(_) => "revolute",
        JointKind::Prismatic(_) => "prismatic",
        JointKind::Fixed => "fixed",
        JointKind::Rolling => {
            return format!(
                "rolling {} on {} at {}",
                tree.frame_name(joint.on),
                tree.frame_name(joint.from),
                model.point_name(joint.at)
            )
        }
    };
    format!(
        "joint {kind} at {} between {} and {}",
        model.point_name(joint.at),
        tree.frame_name(joint.from),
        tree.frame_name(joint.on)
    )
}

/// The part of `v` across `axis`: v − (v·a) a / (a·a).
fn off_axis(tree: &FrameTree, v: &Vector, axis: &Vector) -> Vector {
    let along = tree.dot(v, axis);
    match along.div(&tree.dot(axis, axis)) {
        Some(k) => v.sub(&axis.scale(&k)),
        None => v.clone(),
    }
}

/// A unit vector of `frame`'s basis on which `v` has a nonzero component
/// (any unit vector of `v` when it vanishes on that basis).
fn nonzero_component(tree: &FrameTree, v: &Vector, frame: FrameId) -> UnitVector {
    let basis = tree.basis(frame);
    let components = tree.components(v, frame);
    basis
        .into_iter()
        .zip(components)
        .find(|(_, c)| !c.is_zero())
        .map(|(e, _)| e)
        .unwrap_or(basis[0])
}

/// The mass center must keep its position from a point of its body (the
/// point of one of its joints) on the body's basis.
fn check_center_fixed(model: &Model, body: &Body, point: PointId) -> Result<(), DeriveError> {
    let tree = &model.tree;
    let r = kinematics::relative_position(model, point, body.center)?;
    let drift = tree.derivative_relative_to(&r, body.frame);
    if drift.is_zero(tree) {
        return Ok(());
    }
    Err(DeriveError::CenterNotFixed {
        body_index: model
            .bodies
            .iter()
            .position(|b| b.frame == body.frame)
            .unwrap_or(0),
        center: model.point_name(body.center).to_string(),
        body: tree.frame_name(body.frame).to_string(),
        point: model.point_name(point).to_string(),
        motion: tree.show(&drift).to_string(),
    })
}
