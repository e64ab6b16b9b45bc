//! The input of a rotation tree: the referential and the elementary
//! rotations, as plain data in the order the model states them.
//!
//! These are what the model language produces from `frame` statements; they
//! carry names, not ids, because checking them (unknown parents, reused
//! names, cycles) is the tree's job, not the parser's.

use eom_cas::Expr;

/// The referential: a name and the names of its three unit vectors, a
/// right-handed orthonormal triple in that order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameSpec {
    /// The frame's name (`0`).
    pub name: String,
    /// Its unit vectors (`x0`, `y0`, `z0`).
    pub basis: [String; 3],
}

impl FrameSpec {
    /// A referential named `name` with unit vectors `basis`.
    pub fn new(name: &str, basis: [&str; 3]) -> FrameSpec {
        FrameSpec {
            name: name.to_owned(),
            basis: basis.map(str::to_owned),
        }
    }
}

/// One elementary rotation: frame `name` with unit vectors `basis` is frame
/// `parent` turned by `angle` (right-handed) about the parent's unit vector
/// `axis`.
///
/// The axis is one unit vector shared by both frames, so `axis` must also
/// appear in `basis`, at the index it has in the parent's basis; the two
/// other names are new unit vectors. The child's i-th unit vector is the
/// image of the parent's i-th one by the rotation, so right-handed triples
/// stay right-handed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RotationSpec {
    /// The new frame's name (`a`).
    pub name: String,
    /// Its unit vectors (`u`, `v`, `z0`).
    pub basis: [String; 3],
    /// The frame it is rotated from (`0`).
    pub parent: String,
    /// The rotation angle: a coordinate (`psi`), a constant parameter (a
    /// fixed tilt), or any scalar expression.
    pub angle: Expr,
    /// The rotation axis, a unit vector of the parent (`z0`).
    pub axis: String,
}

impl RotationSpec {
    /// Frame `name` with unit vectors `basis` is `parent` turned by `angle`
    /// about `axis`.
    pub fn new(
        name: &str,
        basis: [&str; 3],
        parent: &str,
        angle: Expr,
        axis: &str,
    ) -> RotationSpec {
        RotationSpec {
            name: name.to_owned(),
            basis: basis.map(str::to_owned),
            parent: parent.to_owned(),
            angle,
            axis: axis.to_owned(),
        }
    }
}
