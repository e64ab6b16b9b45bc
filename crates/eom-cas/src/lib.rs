//! Exact symbolic scalars for eom.
//!
//! An [`Expr`] is a canonical form: a sparse polynomial with exact rational
//! coefficients over [`Atom`]s (parameters, unknowns, the derivatives of each
//! coordinate, sin and cos of angles, roots), over a product of denominator
//! factors. Every sine is kept at power at most one (sin² = 1 − cos²), so the
//! representative is unique and the zero test is exact and cheap.
//!
//! On top of it: [`Expr::dt`] (the time derivative), [`Expr::substitute`],
//! [`Expr::eval`], and [`present`], the `egg`-based step that turns a
//! canonical form into the shape a textbook prints.
//!
//! ```
//! use eom_cas::Expr;
//!
//! let theta = Expr::coord("theta", 0);
//! let (a, c) = (Expr::param("A"), Expr::param("C"));
//! let psi_dot = Expr::coord("psi", 1);
//! // (A sin²θ + C cos²θ) ψ̇  equals  A ψ̇ + (C − A) ψ̇ cos²θ
//! let s2 = theta.sin() * theta.sin();
//! let c2 = theta.cos() * theta.cos();
//! let lhs = (&a * &s2 + &c * &c2) * &psi_dot;
//! let rhs = &a * &psi_dot + (&c - &a) * &psi_dot * &c2;
//! assert!(lhs.equals(&rhs));
//! // d/dt sin θ = cos θ · θ̇
//! assert!(theta.sin().dt().equals(&(theta.cos() * Expr::coord("theta", 1))));
//! ```
#![warn(missing_docs)]

mod algebra;
mod atom;
mod calculus;
mod display;
mod division;
mod eval;
mod exact;
mod expr;
mod linear;
mod ops;
mod poly;
pub mod present;
mod rational;
mod subst;
mod trig;

pub use algebra::Factored;
pub use atom::{Angle, Atom, Name, Symbol};
pub use eval::{rational_to_f64, EvalError};
pub use exact::{Dual, Field, Modular, UnitPoint};
pub use expr::Expr;
pub use linear::{cramer, determinant, solve_linear, SingularSystem};
pub use poly::{Monomial, Poly, Term};
pub use rational::Rational;
pub use subst::DivisionByZero;
