//! Rotation matrices and the expression of unit vectors on any frame's
//! basis.
//!
//! Each elementary rotation's matrix is built by Rodrigues' formula; the
//! matrix between two frames is the product along the tree path through
//! their common ancestor. Convention: `rotation_matrix(from, to)[i][j]` is
//! `from_i · to_j`, so column j holds `to_j` on `from`'s basis and
//! components change as `c_from = M · c_to` (for parent → child this is
//! the usual rotation matrix, nalgebra's `Rotation3::from_axis_angle`).

use eom_cas::Expr;

use crate::algebra::{self, Components, Matrix};
use crate::tree::{FrameId, UnitVector};
use crate::FrameTree;

/// M(parent, child) of the rotation by `angle` about the parent's unit
/// vector k at `position`: column i is the image of the parent's i-th unit
/// vector, k itself or, for v ⊥ k, Rodrigues' formula reduced to
/// cos α v + sin α (k × v).
pub(crate) fn elementary_rotation(position: usize, angle: &Expr) -> Matrix {
    let (sin, cos) = algebra::sin_cos(angle);
    let columns = [0, 1, 2].map(|i| {
        let v = algebra::basis_vector(i);
        if i == position {
            v
        } else {
            let k_v = algebra::basis_cross(position, &v);
            algebra::add(&algebra::scale(&cos, &v), &algebra::scale(&sin, &k_v))
        }
    });
    algebra::from_columns(columns)
}

impl FrameTree {
    /// The matrix with entries `from_i · to_j` (column j is `to_j` on
    /// `from`'s basis), composed from the elementary rotations on the path
    /// between the two frames.
    pub fn rotation_matrix(&self, from: FrameId, to: FrameId) -> [[Expr; 3]; 3] {
        let top = self.common_ancestor(from, to);
        let mut m = algebra::identity();
        let mut f = from;
        while f != top {
            // M(f, parent) = M(parent, f)ᵀ
            m = algebra::multiply(&m, &algebra::transpose(&self.entry(f).in_parent));
            f = self.parent(f).expect("below the common ancestor");
        }
        for child in self.path_down(top, to) {
            m = algebra::multiply(&m, &self.entry(child).in_parent);
        }
        m
    }

    /// The components of unit vector `e` on `frame`'s basis. Computed once
    /// per pair, from the frame listing `e` that is nearest to `frame`.
    pub(crate) fn express(&self, e: UnitVector, frame: FrameId) -> &Components {
        let cell = e.index() * self.frames.len() + frame.index();
        self.expressed[cell].get_or_init(|| {
            let (start, position) = self.nearest_listing(e, frame);
            self.transport(algebra::basis_vector(position), start, frame)
        })
    }

    /// The frame listing `e` (with `e`'s position there) closest to
    /// `frame` on the tree.
    pub(crate) fn nearest_listing(&self, e: UnitVector, frame: FrameId) -> (FrameId, usize) {
        *self
            .unit_entry(e)
            .frames
            .iter()
            .min_by_key(|(f, _)| self.distance(*f, frame))
            .expect("a unit vector is listed by its birth frame")
    }

    /// Components on `from`'s basis carried to `to`'s: up to the common
    /// ancestor (c_parent = M·c_child), then down (c_child = Mᵀ·c_parent).
    pub(crate) fn transport(&self, mut c: Components, from: FrameId, to: FrameId) -> Components {
        let top = self.common_ancestor(from, to);
        let mut f = from;
        while f != top {
            c = algebra::apply(&self.entry(f).in_parent, &c);
            f = self.parent(f).expect("below the common ancestor");
        }
        for child in self.path_down(top, to) {
            c = algebra::apply_transposed(&self.entry(child).in_parent, &c);
        }
        c
    }
}
