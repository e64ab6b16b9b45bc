//! Dot and cross products, and resolution on one basis.
//!
//! Unit vectors of different frames meet through the expression of one on
//! a frame of the other, picked nearest on the tree so that the fewest
//! rotations are multiplied in; the canonical form makes the result
//! independent of that choice. A cross product stays on the basis of a
//! frame of its left operand's unit vector, as a hand derivation writes it.

use eom_cas::Expr;

use crate::algebra::{self, Components};
use crate::{FrameId, FrameTree, UnitVector, Vector};

impl FrameTree {
    /// `e · f` for unit vectors of any frames.
    pub fn unit_dot(&self, e: UnitVector, f: UnitVector) -> Expr {
        let (frame, position) = self.nearest_pair(f, e);
        self.express(e, frame)[position].clone()
    }

    /// `e × f` for unit vectors of any frames, on the basis of the frame
    /// listing `e` nearest to `f`'s frames.
    pub fn unit_cross(&self, e: UnitVector, f: UnitVector) -> Vector {
        let (frame, position) = self.nearest_pair(e, f);
        let c = algebra::cross(&algebra::basis_vector(position), self.express(f, frame));
        self.from_components(frame, &c)
    }

    /// `a · b`: the products of the terms summed at once (adding each to a
    /// growing sum merges it again every time), each with its two small
    /// factors (a unit vectors' product and, usually, a partial velocity's
    /// coefficient) multiplied first.
    pub fn dot(&self, a: &Vector, b: &Vector) -> Expr {
        let mut pieces = Vec::new();
        for (e, ce) in a.terms() {
            for (f, cf) in b.terms() {
                let d = self.unit_dot(*e, *f);
                if !d.is_zero() {
                    pieces.push(algebra::product(ce, &algebra::product(cf, &d)));
                }
            }
        }
        Expr::sum(&pieces)
    }

    /// `a × b`, each term pair kept on a basis of its left unit vector.
    pub fn cross(&self, a: &Vector, b: &Vector) -> Vector {
        let mut out = Vector::zero();
        for (e, ce) in a.terms() {
            for (f, cf) in b.terms() {
                let c = algebra::product(ce, cf);
                for (g, cg) in self.unit_cross(*e, *f).terms() {
                    out.add_term(*g, &algebra::product(&c, cg));
                }
            }
        }
        out
    }

    /// The components of `v` on `frame`'s basis.
    pub fn components(&self, v: &Vector, frame: FrameId) -> [Expr; 3] {
        let mut sum = Components::default();
        for (e, c) in v.terms() {
            let on_frame = self.express(*e, frame);
            sum = algebra::add(&sum, &algebra::scale(c, on_frame));
        }
        sum
    }

    /// `v` rewritten on `frame`'s basis alone.
    pub fn resolve(&self, v: &Vector, frame: FrameId) -> Vector {
        self.from_components(frame, &self.components(v, frame))
    }

    /// The vector with components `c` on `frame`'s basis.
    pub fn from_components(&self, frame: FrameId, c: &[Expr; 3]) -> Vector {
        let basis = self.basis(frame);
        Vector::from_terms((0..3).map(|i| (basis[i], c[i].clone())))
    }

    /// The frame listing `e` nearest to the frames listing `f`, with `e`'s
    /// position there.
    fn nearest_pair(&self, e: UnitVector, f: UnitVector) -> (FrameId, usize) {
        let listings = &self.unit_entry(e).frames;
        let closeness = |frame: FrameId| {
            self.frames_containing(f)
                .map(|g| self.distance(frame, g))
                .min()
                .expect("a unit vector is listed by its birth frame")
        };
        *listings
            .iter()
            .min_by_key(|(frame, _)| closeness(*frame))
            .expect("a unit vector is listed by its birth frame")
    }
}
