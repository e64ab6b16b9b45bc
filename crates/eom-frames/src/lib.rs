//! Frames, unit vectors and vector calculus for eom.
//!
//! A [`FrameTree`] is built from a referential and elementary rotations
//! ([`RotationSpec`]), each about one unit vector of its parent, by a
//! coordinate or any scalar [`Expr`](eom_cas::Expr). A rotation axis is one
//! [`UnitVector`], born in the parent and shared with the child. On the
//! tree:
//!
//! - rotation matrices between any two frames, by Rodrigues' formula
//!   ([`FrameTree::rotation_matrix`]);
//! - [`Vector`]s, sums over unit vectors of several frames kept in the form
//!   the computation produced, with [`FrameTree::dot`],
//!   [`FrameTree::cross`] and [`FrameTree::resolve`] onto one basis;
//! - angular velocities and accelerations relative to the referential, and
//!   the time derivative of any vector through the angular velocity of the
//!   frame each unit vector is born in ([`FrameTree::derivative`]).
//!
//! Everything is exact: scalars are `eom_cas` canonical forms.
//!
//! The heavy top: the spin axis z1 after precession ψ and nutation θ.
//!
//! ```
//! use eom_cas::Expr;
//! use eom_frames::{FrameSpec, FrameTree, RotationSpec, Vector};
//!
//! let tree = FrameTree::build(
//!     FrameSpec::new("0", ["x0", "y0", "z0"]),
//!     vec![
//!         // In any order: the tree sorts them.
//!         RotationSpec::new("b", ["u", "w", "z1"], "a", Expr::coord("theta", 0), "u"),
//!         RotationSpec::new("a", ["u", "v", "z0"], "0", Expr::coord("psi", 0), "z0"),
//!     ],
//! )
//! .unwrap();
//! let e = |name| tree.unit_vector(name).unwrap();
//! let (psi_dot, theta) = (Expr::coord("psi", 1), Expr::coord("theta", 0));
//!
//! // d/dt z1 = psi'*sin(theta)*u - theta'*w, in the mixed basis of a and b.
//! let dz1 = tree.unit_vector_derivative(e("z1"));
//! let expected = Vector::from_terms([
//!     (e("u"), &psi_dot * theta.sin()),
//!     (e("w"), -Expr::coord("theta", 1)),
//! ]);
//! assert!(dz1.same_terms(&expected));
//! assert_eq!(tree.show(&dz1).to_string(), "psi'*sin(theta)*u - theta'*w");
//!
//! // The same vector on the referential's basis has other terms.
//! let on_ref = tree.resolve(&dz1, tree.referential());
//! assert!(!on_ref.same_terms(&dz1) && on_ref.equals(&dz1, &tree));
//! ```
#![warn(missing_docs)]

mod algebra;
mod construction;
mod display;
mod error;
mod kinematics;
mod products;
mod rotation;
mod spec;
mod tree;
pub mod validate;
mod vector;

pub use display::VectorDisplay;
pub use error::FrameError;
pub use spec::{FrameSpec, RotationSpec};
pub use tree::{FrameId, FrameTree, UnitVector};
pub use vector::Vector;
