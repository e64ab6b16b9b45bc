//! [`FrameTree::build`]: checks the rotations (the one validator,
//! [`validate`](crate::validate)), then lays the frames out in tree order, numbers the unit vectors in presentation order, and
//! precomputes what every later question needs from each rotation: its
//! matrix by Rodrigues' formula and the frame's angular velocity on its
//! own basis.

use std::collections::HashMap;
use std::sync::OnceLock;

use eom_cas::Expr;

use crate::algebra::{self, Components};
use crate::rotation::elementary_rotation;
use crate::tree::{Frame, FrameId, Rotation, UnitVector, UnitVectorEntry};
use crate::validate::{validate, Name, RotationNames, Validation};
use crate::{FrameError, FrameSpec, FrameTree, RotationSpec};

impl FrameTree {
    /// Builds the tree from the referential and the rotations, given in any
    /// order (they are sorted topologically).
    ///
    /// On failure, every fault found, sorted by the index of the offending
    /// rotation (faults of the referential first): duplicate frames,
    /// unknown parents, cycles and the frames hanging from them, axes not
    /// in the parent or not kept at their position, and names reused for a
    /// different vector.
    pub fn build(
        referential: FrameSpec,
        rotations: Vec<RotationSpec>,
    ) -> Result<FrameTree, Vec<FrameError>> {
        let order = checked_order(&referential, &rotations)?;
        let mut tree = FrameTree::rooted_at(referential);
        let mut rotations: Vec<Option<RotationSpec>> = rotations.into_iter().map(Some).collect();
        for i in order {
            let spec = rotations[i].take().expect("each rotation is placed once");
            tree.add_rotation(i, spec);
        }
        let cells = tree.unit_vectors.len() * tree.frames.len();
        tree.expressed = (0..cells).map(|_| OnceLock::new()).collect();
        tree.derivatives = (0..tree.unit_vectors.len())
            .map(|_| OnceLock::new())
            .collect();
        Ok(tree)
    }

    fn rooted_at(referential: FrameSpec) -> FrameTree {
        let mut tree = FrameTree {
            frames: Vec::new(),
            unit_vectors: Vec::new(),
            frame_names: HashMap::new(),
            unit_vector_names: HashMap::new(),
            expressed: Vec::new(),
            derivatives: Vec::new(),
        };
        let id = FrameId(0);
        let mut basis = [UnitVector(0); 3];
        for (p, name) in referential.basis.into_iter().enumerate() {
            basis[p] = tree.introduce(name, id, p);
        }
        tree.frame_names.insert(referential.name.clone(), id);
        tree.frames.push(Frame {
            name: referential.name,
            basis,
            parent: None,
            rotation: None,
            children: Vec::new(),
            depth: 0,
            spec_index: None,
            in_parent: algebra::identity(),
            own_angular_velocity: Components::default(),
        });
        tree
    }

    /// Places a checked rotation whose parent is already placed.
    fn add_rotation(&mut self, spec_index: usize, spec: RotationSpec) {
        let id = FrameId(self.frames.len() as u32);
        let parent = self.frame_names[&spec.parent];
        let axis = self.unit_vector_names[&spec.axis];
        let position = spec
            .basis
            .iter()
            .position(|n| *n == spec.axis)
            .expect("checked");
        let mut basis = [axis; 3];
        for (p, name) in spec.basis.into_iter().enumerate() {
            if p == position {
                self.unit_vectors[axis.index()].frames.push((id, p));
            } else {
                basis[p] = self.introduce(name, id, p);
            }
        }
        let in_parent = elementary_rotation(position, &spec.angle);
        let rate = spec.angle.dt();
        let own_angular_velocity =
            self.carried_angular_velocity(parent, &in_parent, position, &rate);
        self.frame_names.insert(spec.name.clone(), id);
        self.frames[parent.index()].children.push(id);
        let depth = self.frames[parent.index()].depth + 1;
        self.frames.push(Frame {
            name: spec.name,
            basis,
            parent: Some(parent),
            rotation: Some(Rotation {
                angle: spec.angle,
                rate,
                axis,
            }),
            children: Vec::new(),
            depth,
            spec_index: Some(spec_index),
            in_parent,
            own_angular_velocity,
        });
    }

    /// ω_child = ω_parent + α'·k, on the child's basis: the parent's
    /// components carried by the transposed rotation, plus the rate along
    /// the axis, which keeps its position.
    fn carried_angular_velocity(
        &self,
        parent: FrameId,
        in_parent: &algebra::Matrix,
        position: usize,
        rate: &Expr,
    ) -> Components {
        let inherited = &self.frames[parent.index()].own_angular_velocity;
        let mut omega = algebra::apply_transposed(in_parent, inherited);
        omega[position] = &omega[position] + rate;
        omega
    }

    /// A new unit vector born in `frame` at `position`; ids follow the
    /// order of birth, which is the presentation order.
    fn introduce(&mut self, name: String, frame: FrameId, position: usize) -> UnitVector {
        let id = UnitVector(self.unit_vectors.len() as u32);
        self.unit_vector_names.insert(name.clone(), id);
        self.unit_vectors.push(UnitVectorEntry {
            name,
            born_in: frame,
            frames: vec![(frame, position)],
        });
        id
    }
}

/// Where a name is written: in rotation `rotation` (`None`: the
/// referential), at `slot`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Place {
    pub rotation: Option<usize>,
    pub slot: Slot,
}

/// Which name of a rotation (or of the referential).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    Frame,
    Basis(usize),
    Parent,
    Axis,
}

/// The rotations' indices depth first from the referential, siblings in
/// the order given; or every fault.
fn checked_order(
    referential: &FrameSpec,
    rotations: &[RotationSpec],
) -> Result<Vec<usize>, Vec<FrameError>> {
    let at = |rotation: Option<usize>, slot| Place { rotation, slot };
    fn named(text: &str, at: Place) -> Name<'_, Place> {
        Name { text, at }
    }
    fn basis(names: &[String; 3], rotation: Option<usize>) -> [Name<'_, Place>; 3] {
        [0, 1, 2].map(|k| {
            named(
                &names[k],
                Place {
                    rotation,
                    slot: Slot::Basis(k),
                },
            )
        })
    }
    let specs: Vec<RotationNames<'_, Place>> = rotations
        .iter()
        .enumerate()
        .map(|(i, r)| RotationNames {
            name: named(&r.name, at(Some(i), Slot::Frame)),
            basis: basis(&r.basis, Some(i)),
            parent: named(&r.parent, at(Some(i), Slot::Parent)),
            axis: named(&r.axis, at(Some(i), Slot::Axis)),
        })
        .collect();
    let validation = validate(
        (
            named(&referential.name, at(None, Slot::Frame)),
            basis(&referential.basis, None),
        ),
        &specs,
    );
    if validation.faults.is_empty() {
        return Ok(depth_first(&validation));
    }
    let mut errors: Vec<FrameError> = validation
        .faults
        .iter()
        .map(|f| FrameError::of_fault(f, referential, rotations, &validation))
        .collect();
    errors.sort_by_key(FrameError::rotation);
    Err(errors)
}

/// The checked frames' rotations depth first, children in the order given.
fn depth_first(validation: &Validation<'_, Place>) -> Vec<usize> {
    let frames = &validation.frames;
    let mut children = vec![Vec::new(); frames.len()];
    for (f, frame) in frames.iter().enumerate() {
        if let Some(r) = frame.rotation {
            children[r.parent].push(f);
        }
    }
    let mut order = Vec::new();
    let mut stack: Vec<usize> = children[0].iter().rev().copied().collect();
    while let Some(f) = stack.pop() {
        order.extend(frames[f].rotation.map(|r| r.spec));
        stack.extend(children[f].iter().rev());
    }
    order
}
