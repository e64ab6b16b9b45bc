//! Angular velocities and time derivatives, in the referential or as seen
//! from a moving frame.
//!
//! The angular velocity of a frame is the sum of the rotation rates along
//! its chain, each along its own axis (the loop formula). The derivative of
//! a term s·e is s'·e + s·(ω_F × e), where F is the frame e is born in and
//! ω_F × e is written on F's basis: this is what keeps the exam's mixed
//! forms, dw/dt = −ψ' cos θ u + θ' z1.

use crate::algebra::{self, Components};
use crate::{FrameId, FrameTree, UnitVector, Vector};

impl FrameTree {
    /// The angular velocity of `frame` relative to the referential, as the
    /// rates along the axes: `psi'*z0 + theta'*u + phi'*z1`.
    pub fn angular_velocity(&self, frame: FrameId) -> Vector {
        let mut omega = Vector::zero();
        let mut f = frame;
        while let Some(parent) = self.parent(f) {
            let rotation = self
                .entry(f)
                .rotation
                .as_ref()
                .expect("a child has a rotation");
            omega.add_term(rotation.axis, &rotation.rate);
            f = parent;
        }
        omega
    }

    /// The angular acceleration of `frame` relative to the referential: the
    /// derivative of [`FrameTree::angular_velocity`] in the referential.
    pub fn angular_acceleration(&self, frame: FrameId) -> Vector {
        self.derivative(&self.angular_velocity(frame))
    }

    /// de/dt in the referential: ω_F × e on the basis of F, the frame `e` is
    /// born in.
    pub fn unit_vector_derivative(&self, e: UnitVector) -> Vector {
        self.cached_unit_vector_derivative(e).clone()
    }

    fn cached_unit_vector_derivative(&self, e: UnitVector) -> &Vector {
        self.derivatives[e.index()].get_or_init(|| {
            let frame = self.born_in(e);
            self.turning(e, &self.entry(frame).own_angular_velocity)
        })
    }

    /// ω × e on the basis of the frame F that `e` is born in, for ω given
    /// by its components on F.
    fn turning(&self, e: UnitVector, omega: &Components) -> Vector {
        let frame = self.born_in(e);
        let position = self
            .position_in(e, frame)
            .expect("a unit vector is in its birth frame");
        // ω × e = −(e × ω)
        let c = algebra::basis_cross(position, omega).map(|x| x.neg());
        self.from_components(frame, &c)
    }

    /// dv/dt in the referential, term by term: s'·e + s·de/dt.
    pub fn derivative(&self, v: &Vector) -> Vector {
        let mut out = Vector::zero();
        for (e, s) in v.terms() {
            out.add_term(*e, &s.dt());
            for (f, c) in self.cached_unit_vector_derivative(*e).terms() {
                out.add_term(*f, &algebra::product(s, c));
            }
        }
        out
    }

    /// The angular velocity of `frame` relative to `relative_to`:
    /// ω(frame) − ω(relative_to), the rates along the axes, merged
    /// (`theta'*u + phi'*z1` for 1 relative to a).
    pub fn relative_angular_velocity(&self, frame: FrameId, relative_to: FrameId) -> Vector {
        self.angular_velocity(frame)
            .sub(&self.angular_velocity(relative_to))
    }

    /// dv/dt as seen from `observer` (a frame moving in the referential):
    /// s'·e + s·(ω(F/observer) × e), with F the frame e is born in and the
    /// product written on F's basis. With the referential as observer this
    /// is [`FrameTree::derivative`].
    pub fn derivative_relative_to(&self, v: &Vector, observer: FrameId) -> Vector {
        let observer_omega = self.angular_velocity(observer);
        let mut out = Vector::zero();
        for (e, s) in v.terms() {
            out.add_term(*e, &s.dt());
            let frame = self.born_in(*e);
            let own = &self.entry(frame).own_angular_velocity;
            let seen = self.components(&observer_omega, frame);
            let relative: Components = std::array::from_fn(|i| algebra::minus(&own[i], &seen[i]));
            for (f, c) in self.turning(*e, &relative).terms() {
                out.add_term(*f, &algebra::product(s, c));
            }
        }
        out
    }

    /// The n-th time derivative in the referential.
    pub fn derivative_n(&self, v: &Vector, n: u32) -> Vector {
        (0..n).fold(v.clone(), |w, _| self.derivative(&w))
    }
}
