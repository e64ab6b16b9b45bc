//! `method newton-euler`: the equations of motion from isolations the
//! engine chooses, one equation per coordinate, none with a reaction.
//!
//! For each joint, the bodies beyond it (those its `on` frame reaches
//! through the other joints) are isolated together; their moment equation
//! about the joint's point is projected on the axes the joint turns about
//! (a hinge's axis; a ball joint's elementary rotation axes between its two
//! frames), or their resultant equation on a slider's axis. A joint's
//! reaction has no moment about its own point and no component along the
//! axes it lets move, and the joints inside the set cancel, so every
//! equation is free of reactions: the textbook's choice for a chain. The
//! equations are [`crate::isolation::isolated_equations`], cross-checked
//! against Kane's.
//!
//! A coordinate that no joint moves (a body joined to nothing, whose
//! contact with the ground no joint declares; a particle) would leave the
//! isolations short of equations or missing a contact force: the method is
//! refused for it, naming the coordinate count, rather than guessed.

use eom_frames::{FrameId, Vector};

use crate::isolation::far_side;
use crate::joints::joint_label;
use crate::model::{Isolation, JointKind, Model};
use crate::DeriveError;

/// The isolations of `method newton-euler`, one per joint that lets
/// something move, in joint order.
pub fn joint_isolations(model: &Model) -> Result<Vec<Isolation>, DeriveError> {
    let tree = &model.tree;
    let refuse = |why: String| Err(DeriveError::NewtonEulerNotApplicable(why));
    if !model.particles.is_empty() {
        return refuse(
            "a particle is joined to nothing, so no isolation would carry the loads on it".into(),
        );
    }
    let mut isolations = Vec::new();
    for (index, joint) in model.joints.iter().enumerate() {
        let (moment_at, axes) = match &joint.kind {
            // A hinge no coordinate turns (a rotation imposed as a function
            // of time) gives no equation of motion.
            JointKind::Revolute(_) if !turned_by_a_coordinate(model, joint.from, joint.on) => {
                continue
            }
            JointKind::Revolute(axis) => (Some(joint.at), vec![axis.clone()]),
            JointKind::Prismatic(axis) => (None, vec![axis.clone()]),
            JointKind::Spherical => (Some(joint.at), coordinate_axes(model, joint.from, joint.on)),
            JointKind::Fixed => continue,
            JointKind::Rolling => {
                return refuse(
                    "rolling contacts are constraints, whose forces Kane's method leaves out"
                        .into(),
                )
            }
        };
        let label = joint_label(model, joint);
        let side = far_side(model, index);
        if side.contains(&tree.referential()) || side.contains(&joint.from) {
            return refuse(format!(
                "the bodies beyond the {label} are also joined to the other side (a closed loop)"
            ));
        }
        let bodies: Vec<String> = model
            .bodies
            .iter()
            .filter(|b| side.contains(&b.frame))
            .map(|b| tree.frame_name(b.frame).to_string())
            .collect();
        isolations.push(Isolation {
            label: format!("the bodies beyond the {label} ({})", bodies.join(", ")),
            bodies,
            moment_at,
            axes,
        });
    }
    let equations: usize = isolations.iter().map(|i| i.axes.len()).sum();
    let coordinates = model.coordinates.len();
    if equations != coordinates {
        return refuse(format!(
            "the joints' isolations give {equations} equation(s) for {coordinates} coordinate(s): a coordinate moves no joint (a body joined to nothing)"
        ));
    }
    Ok(isolations)
}

/// Whether a coordinate's rate enters ω(to) − ω(from).
fn turned_by_a_coordinate(model: &Model, from: FrameId, to: FrameId) -> bool {
    let tree = &model.tree;
    let relative = tree.angular_velocity(to).sub(&tree.angular_velocity(from));
    let rates = model.coordinate_symbols(1);
    relative
        .terms()
        .iter()
        .any(|(_, c)| rates.iter().any(|r| c.mentions(r)))
}

/// The axes of the elementary rotations from `from` down to `to` that a
/// coordinate turns (not a fixed tilt, not a rotation imposed in time), in
/// the order they are applied; empty when `to` does not descend from
/// `from`.
fn coordinate_axes(model: &Model, from: FrameId, to: FrameId) -> Vec<Vector> {
    let tree = &model.tree;
    let coordinates = model.coordinate_symbols(0);
    let mut axes = Vec::new();
    let mut frame = to;
    while frame != from {
        let (Some(parent), Some((angle, axis))) = (tree.parent(frame), tree.rotation(frame)) else {
            return Vec::new();
        };
        if coordinates.iter().any(|q| angle.mentions(q)) {
            axes.push(Vector::unit(axis));
        }
        frame = parent;
    }
    axes.reverse();
    axes
}
