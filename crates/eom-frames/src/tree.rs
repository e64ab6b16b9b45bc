//! [`FrameTree`], the checked rotation tree, with its ids and lookups.
//!
//! Frames are numbered in tree order (depth first from the referential,
//! siblings in the order their rotations were given) and unit vectors in
//! presentation order: by the frame they are born in, then by position in
//! that frame. So the derived `Ord` of [`UnitVector`] *is* the presentation
//! order, and a [`Vector`](crate::Vector) sorted by unit vector reads
//! x0, y0, z0, u, v, w, z1, x1, y1 for the heavy top.

use std::collections::HashMap;
use std::sync::OnceLock;

use eom_cas::Expr;

use crate::algebra::{Components, Matrix};
use crate::Vector;

/// A frame of a [`FrameTree`]; the referential is the first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FrameId(pub(crate) u32);

impl FrameId {
    /// The frame's rank in tree order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A unit vector of a [`FrameTree`]. A rotation axis is one unit vector,
/// shared by the parent it is born in and the child that keeps it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct UnitVector(pub(crate) u32);

impl UnitVector {
    /// The unit vector's rank in presentation order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The rotation that defines a frame from its parent.
#[derive(Clone, Debug)]
pub(crate) struct Rotation {
    pub(crate) angle: Expr,
    /// d/dt of the angle.
    pub(crate) rate: Expr,
    pub(crate) axis: UnitVector,
}

#[derive(Clone, Debug)]
pub(crate) struct Frame {
    pub(crate) name: String,
    pub(crate) basis: [UnitVector; 3],
    pub(crate) parent: Option<FrameId>,
    pub(crate) rotation: Option<Rotation>,
    pub(crate) children: Vec<FrameId>,
    pub(crate) depth: usize,
    /// Index of the defining [`RotationSpec`](crate::RotationSpec).
    pub(crate) spec_index: Option<usize>,
    /// M(parent, self): column j is this frame's j-th unit vector on the
    /// parent's basis (the identity for the referential).
    pub(crate) in_parent: Matrix,
    /// The angular velocity relative to the referential, on this frame's
    /// own basis: what ω × e needs for the unit vectors born here.
    pub(crate) own_angular_velocity: Components,
}

#[derive(Clone, Debug)]
pub(crate) struct UnitVectorEntry {
    pub(crate) name: String,
    pub(crate) born_in: FrameId,
    /// Every frame whose basis lists it, with the position there; the
    /// birth frame first.
    pub(crate) frames: Vec<(FrameId, usize)>,
}

/// A checked rotation tree: frames, their unit vectors, and the exact
/// kinematics between them. Built by [`FrameTree::build`]; immutable.
///
/// Expressing a unit vector on a frame's basis, and a unit vector's
/// derivative, are computed on first use and kept, so repeated dot
/// products, resolutions and derivatives are cheap.
#[derive(Clone, Debug)]
pub struct FrameTree {
    pub(crate) frames: Vec<Frame>,
    pub(crate) unit_vectors: Vec<UnitVectorEntry>,
    pub(crate) frame_names: HashMap<String, FrameId>,
    pub(crate) unit_vector_names: HashMap<String, UnitVector>,
    /// `expressed[e * frame_count + f]`: unit vector e on frame f's basis.
    pub(crate) expressed: Vec<OnceLock<Components>>,
    /// `derivatives[e]`: de/dt in the referential.
    pub(crate) derivatives: Vec<OnceLock<Vector>>,
}

impl FrameTree {
    pub(crate) fn entry(&self, frame: FrameId) -> &Frame {
        &self.frames[frame.index()]
    }

    pub(crate) fn unit_entry(&self, e: UnitVector) -> &UnitVectorEntry {
        &self.unit_vectors[e.index()]
    }

    /// The referential, root of the tree.
    pub fn referential(&self) -> FrameId {
        FrameId(0)
    }

    /// The frame named `name`.
    pub fn frame(&self, name: &str) -> Option<FrameId> {
        self.frame_names.get(name).copied()
    }

    /// The frame's name.
    pub fn frame_name(&self, frame: FrameId) -> &str {
        &self.entry(frame).name
    }

    /// Every frame in tree order: the referential, then depth first,
    /// siblings in the order their rotations were given.
    pub fn frames(&self) -> impl ExactSizeIterator<Item = FrameId> + '_ {
        (0..self.frames.len() as u32).map(FrameId)
    }

    /// The number of frames, the referential included.
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The parent frame; `None` for the referential.
    pub fn parent(&self, frame: FrameId) -> Option<FrameId> {
        self.entry(frame).parent
    }

    /// The frames rotated directly from `frame`, in tree order.
    pub fn children(&self, frame: FrameId) -> &[FrameId] {
        &self.entry(frame).children
    }

    /// The number of rotations between the referential and `frame`.
    pub fn depth(&self, frame: FrameId) -> usize {
        self.entry(frame).depth
    }

    /// The angle and the axis of the rotation that defines `frame` from
    /// its parent; `None` for the referential.
    pub fn rotation(&self, frame: FrameId) -> Option<(&Expr, UnitVector)> {
        let r = self.entry(frame).rotation.as_ref()?;
        Some((&r.angle, r.axis))
    }

    /// The index, in the list given to [`FrameTree::build`], of the
    /// rotation that defines `frame`; `None` for the referential.
    pub fn spec_index(&self, frame: FrameId) -> Option<usize> {
        self.entry(frame).spec_index
    }

    /// The frame's unit vectors, a right-handed orthonormal triple.
    pub fn basis(&self, frame: FrameId) -> [UnitVector; 3] {
        self.entry(frame).basis
    }

    /// The unit vector named `name`.
    pub fn unit_vector(&self, name: &str) -> Option<UnitVector> {
        self.unit_vector_names.get(name).copied()
    }

    /// The unit vector's name.
    pub fn unit_vector_name(&self, e: UnitVector) -> &str {
        &self.unit_entry(e).name
    }

    /// Every unit vector in presentation order.
    pub fn unit_vectors(&self) -> impl ExactSizeIterator<Item = UnitVector> + '_ {
        (0..self.unit_vectors.len() as u32).map(UnitVector)
    }

    /// The frame the unit vector is born in: where it first appears (a
    /// rotation axis is born in the parent).
    pub fn born_in(&self, e: UnitVector) -> FrameId {
        self.unit_entry(e).born_in
    }

    /// Every frame whose basis lists `e`, the birth frame first.
    pub fn frames_containing(&self, e: UnitVector) -> impl Iterator<Item = FrameId> + '_ {
        self.unit_entry(e).frames.iter().map(|(f, _)| *f)
    }

    /// The position of `e` in `frame`'s triple, if it is there.
    pub fn position_in(&self, e: UnitVector, frame: FrameId) -> Option<usize> {
        self.entry(frame).basis.iter().position(|b| *b == e)
    }

    /// The deepest frame that is an ancestor of both (a frame is its own
    /// ancestor).
    pub fn common_ancestor(&self, a: FrameId, b: FrameId) -> FrameId {
        let (mut a, mut b) = (a, b);
        while self.depth(a) > self.depth(b) {
            a = self.parent(a).expect("deeper than the root");
        }
        while self.depth(b) > self.depth(a) {
            b = self.parent(b).expect("deeper than the root");
        }
        while a != b {
            a = self.parent(a).expect("not the root");
            b = self.parent(b).expect("not the root");
        }
        a
    }

    /// The number of rotations on the tree path between two frames.
    pub fn distance(&self, a: FrameId, b: FrameId) -> usize {
        let c = self.common_ancestor(a, b);
        self.depth(a) + self.depth(b) - 2 * self.depth(c)
    }

    /// The frames from `ancestor` (excluded) down to `frame` (included),
    /// top first.
    pub(crate) fn path_down(&self, ancestor: FrameId, frame: FrameId) -> Vec<FrameId> {
        let mut path = Vec::new();
        let mut f = frame;
        while f != ancestor {
            path.push(f);
            f = self.parent(f).expect("ancestor is above frame");
        }
        path.reverse();
        path
    }
}
