//! Why a set of rotations does not make a rotation tree.
//!
//! Every variant names what is involved and, except for a fault of the
//! referential itself, the index of the offending [`RotationSpec`] in the
//! list given to [`FrameTree::build`], so that the model language can point
//! at the statement (and, with the `position` fields, at the name inside a
//! basis triple).
//!
//! [`RotationSpec`]: crate::RotationSpec
//! [`FrameTree::build`]: crate::FrameTree::build

use thiserror::Error;

use crate::construction::{Place, Slot};
use crate::validate::{Fault, Validation};
use crate::{FrameSpec, RotationSpec};

/// A fault in the referential or in one rotation.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum FrameError {
    /// The referential names one unit vector twice.
    #[error("the referential `{frame}` names `{name}` twice (positions {first} and {second})")]
    ReferentialNameRepeated {
        /// The referential's name.
        frame: String,
        /// The repeated unit-vector name.
        name: String,
        /// Its first position in the triple.
        first: usize,
        /// Its second position in the triple.
        second: usize,
    },
    /// A frame name that is already the referential's or another
    /// rotation's. The first definition is kept.
    #[error("frame `{frame}` is defined twice")]
    DuplicateFrame {
        /// Index of the second definition.
        rotation: usize,
        /// The frame's name.
        frame: String,
        /// Index of the first definition, `None` for the referential.
        first_rotation: Option<usize>,
    },
    /// The parent is neither the referential nor a defined frame.
    #[error("frame `{frame}` is rotated from `{parent}`, which is not a frame")]
    UnknownParent {
        /// Index of the rotation.
        rotation: usize,
        /// The frame being defined.
        frame: String,
        /// The unknown parent's name.
        parent: String,
    },
    /// The axis is not one of the parent's unit vectors.
    #[error("frame `{frame}` turns about `{axis}`, which is not a unit vector of `{parent}` ({})", parent_basis.join(", "))]
    AxisNotInParent {
        /// Index of the rotation.
        rotation: usize,
        /// The frame being defined.
        frame: String,
        /// Its parent.
        parent: String,
        /// The axis as written.
        axis: String,
        /// The parent's unit vectors, for the diagnostic's help.
        parent_basis: [String; 3],
    },
    /// The axis is not kept at the position it has in the parent, so the
    /// child's triple would not be the rotated image of the parent's.
    #[error("frame `{frame}` must keep its axis `{axis}` at position {parent_position}, as in its parent{}",
        match child_position { Some(p) => format!(", not at {p}"), None => ", but does not list it".to_owned() })]
    AxisMoved {
        /// Index of the rotation.
        rotation: usize,
        /// The frame being defined.
        frame: String,
        /// The axis.
        axis: String,
        /// The axis's position in the parent's triple.
        parent_position: usize,
        /// Where the child lists it, `None` when it does not.
        child_position: Option<usize>,
    },
    /// A new unit vector of the child has a name already given to a
    /// different vector (in the referential, another frame, or earlier in
    /// the same triple).
    #[error("`{name}` in frame `{frame}` already names a unit vector of frame `{first_frame}`")]
    NameReused {
        /// Index of the rotation.
        rotation: usize,
        /// The frame being defined.
        frame: String,
        /// The reused name.
        name: String,
        /// Its position in the child's triple.
        position: usize,
        /// The frame that introduced the name first.
        first_frame: String,
        /// The rotation that introduced it, `None` for the referential.
        first_rotation: Option<usize>,
    },
    /// The parent links close a loop that never reaches the referential.
    /// Reported once per cycle, at its rotation of smallest index.
    #[error("the frames {} rotate from each other in a cycle", frames.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(" → "))]
    Cycle {
        /// Index of the cycle's rotation of smallest index.
        rotation: usize,
        /// The frames of the cycle, each the parent of the next, starting
        /// at `rotation`'s frame.
        frames: Vec<String>,
        /// Their rotations' indices, in the same order.
        rotations: Vec<usize>,
    },
    /// A frame whose chain of parents runs into a cycle (one cut by an
    /// unknown parent is not reported again: the parent is).
    #[error("frame `{frame}` cannot be reached from the referential: its ancestor `{blocked_by}` is not")]
    Unreachable {
        /// Index of the rotation.
        rotation: usize,
        /// The unreachable frame.
        frame: String,
        /// The frame of the cycle where the chain enters it.
        blocked_by: String,
    },
}

impl FrameError {
    /// The index of the offending rotation; `None` for a fault of the
    /// referential.
    pub fn rotation(&self) -> Option<usize> {
        match self {
            FrameError::ReferentialNameRepeated { .. } => None,
            FrameError::DuplicateFrame { rotation, .. }
            | FrameError::UnknownParent { rotation, .. }
            | FrameError::AxisNotInParent { rotation, .. }
            | FrameError::AxisMoved { rotation, .. }
            | FrameError::NameReused { rotation, .. }
            | FrameError::Cycle { rotation, .. }
            | FrameError::Unreachable { rotation, .. } => Some(*rotation),
        }
    }

    /// The frame the fault is reported at (the referential for its own
    /// faults, the first frame of a cycle).
    pub fn frame(&self) -> &str {
        match self {
            FrameError::Cycle { frames, .. } => &frames[0],
            FrameError::ReferentialNameRepeated { frame, .. }
            | FrameError::DuplicateFrame { frame, .. }
            | FrameError::UnknownParent { frame, .. }
            | FrameError::AxisNotInParent { frame, .. }
            | FrameError::AxisMoved { frame, .. }
            | FrameError::NameReused { frame, .. }
            | FrameError::Unreachable { frame, .. } => frame,
        }
    }
}

impl FrameError {
    /// The error a fault of [`validate`](crate::validate) is, named from
    /// the rotations it was found in.
    pub(crate) fn of_fault(
        fault: &Fault<'_, Place>,
        referential: &FrameSpec,
        rotations: &[RotationSpec],
        validation: &Validation<'_, Place>,
    ) -> FrameError {
        let frame = |i: usize| rotations[i].name.clone();
        let frame_at = |r: Option<usize>| r.map_or_else(|| referential.name.clone(), frame);
        let slot = |p: &Place| match p.slot {
            Slot::Basis(k) => k,
            _ => 0,
        };
        match fault {
            Fault::DuplicateFrame { rotation, first } => FrameError::DuplicateFrame {
                rotation: *rotation,
                frame: frame(*rotation),
                first_rotation: *first,
            },
            Fault::UnknownParent { rotation } => FrameError::UnknownParent {
                rotation: *rotation,
                frame: frame(*rotation),
                parent: rotations[*rotation].parent.clone(),
            },
            Fault::Cycle { members } => {
                // Members are each the child of the next: listed here each
                // the parent of the next, from the smallest index.
                let mut order: Vec<usize> = members.iter().rev().copied().collect();
                let smallest = (0..order.len()).min_by_key(|&i| order[i]).unwrap_or(0);
                order.rotate_left(smallest);
                FrameError::Cycle {
                    rotation: order[0],
                    frames: order.iter().map(|&i| frame(i)).collect(),
                    rotations: order,
                }
            }
            Fault::Unreachable { rotation, chain } => FrameError::Unreachable {
                rotation: *rotation,
                frame: frame(*rotation),
                blocked_by: frame(*chain.last().unwrap_or(rotation)),
            },
            Fault::UnitVectorReused {
                rotation: None,
                name,
                first,
            } => FrameError::ReferentialNameRepeated {
                frame: referential.name.clone(),
                name: name.text.to_string(),
                first: slot(first),
                second: slot(&name.at),
            },
            Fault::UnitVectorReused {
                rotation: Some(rotation),
                name,
                first,
            } => FrameError::NameReused {
                rotation: *rotation,
                frame: frame(*rotation),
                name: name.text.to_string(),
                position: slot(&name.at),
                first_frame: frame_at(first.rotation),
                first_rotation: first.rotation,
            },
            Fault::AxisNotInParent { rotation, parent } => {
                let r = &rotations[*rotation];
                let basis = validation.frames[*parent].basis;
                FrameError::AxisNotInParent {
                    rotation: *rotation,
                    frame: r.name.clone(),
                    parent: r.parent.clone(),
                    axis: r.axis.clone(),
                    parent_basis: basis.map(|b| validation.unit_vectors[b].name.text.to_string()),
                }
            }
            Fault::AxisMoved {
                rotation,
                axis_index,
            } => {
                let r = &rotations[*rotation];
                FrameError::AxisMoved {
                    rotation: *rotation,
                    frame: r.name.clone(),
                    axis: r.axis.clone(),
                    parent_position: *axis_index,
                    child_position: r.basis.iter().position(|n| *n == r.axis),
                }
            }
        }
    }
}
