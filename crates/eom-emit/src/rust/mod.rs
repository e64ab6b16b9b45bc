//! The generated Rust solver module of a model: [`rust_module`].
//!
//! One self-contained module per model, with no allocation and no
//! dependency but `std`'s `f64` methods (or, with [`RustOptions::libm`],
//! the `libm` crate, for `no_std` crates):
//!
//! - `Parameters` (one `f64` field per parameter, `Default` from the
//!   model's `values`) and `Params`, which precomputes once the constant
//!   subexpressions the equations need (`C/A`, `m g l/A`);
//! - `N`, and the names of the coordinates, parameters, reactions and first
//!   integrals;
//! - `mass_matrix`, `forcing`, `determinant`; `accelerations`, which fails
//!   with `Singular` where a denominator (a factor of det M) vanishes;
//!   `rhs` for an ODE solver (state = q then q̇); `reactions` (with q̈ from
//!   the accelerations); `first_integrals`; `energy`.
//!
//! Each function is documented with the equations it computes, in the
//! model's syntax. Its body is straight-line code extracted for computing
//! cost, not for reading (`extract.rs`), then printed with one `let` per
//! shared value (`codegen.rs`).
//!
//! # How the computing form is found
//!
//! Take the heavy top's canonical accelerations, e.g.
//! `theta'' = -C/A*phi'*psi'*sin(theta) - C/A*psi'^2*sin(theta)*cos(theta)
//! + m*g*l/A*sin(theta) + psi'^2*sin(theta)*cos(theta)`:
//!
//! 1. every coefficient made of parameters only becomes one constant of
//!    `Params`, computed once (`C_over_A`, `A_minus_C_over_A` for
//!    1 − C/A, `m_g_l_over_A`), shared with its negation (the sign goes
//!    into a subtraction); terms with the same monomial of the state merge;
//! 2. the sum is factored Horner-style: the monomial common to all terms
//!    comes out (`sin θ`), then the sum is split as `v·Q + R` on a state
//!    variable or `κ·Q + R` on a constant several terms share; each split
//!    is *tried* against the DAG built so far and the one adding the
//!    fewest flops wins, so a split that reuses an earlier expression's
//!    subexpression is preferred;
//! 3. every node is hash-consed, and every sum is remembered by its exact
//!    value and that of its negation, so `ψ̇ cos θ·(A−C)/A − φ̇ C/A`, built
//!    for θ̈, is the same node inside φ̈;
//! 4. denominators (`sin θ`) are built once, checked against the tolerance
//!    (the threshold is precomputed when the denominator is bounded) and
//!    divided by.
//!
//! The generated heavy top (`models/heavy_top.eom`) then reads
//!
//! ```text
//! let (sin_theta, cos_theta) = theta.sin_cos();
//! if sin_theta.abs() <= SINGULAR_TOLERANCE || sin_theta.is_nan() { return Err(…); }
//! let w1 = p.C_over_A * phi_dot;
//! let psi_dot_cos_theta = psi_dot * cos_theta;
//! let w2 = psi_dot_cos_theta * p.A_minus_C_over_A - w1;
//! let psi_ddot = theta_dot * (w1 - p.two_A_minus_C_over_A * psi_dot_cos_theta) / sin_theta;
//! let theta_ddot = sin_theta * (psi_dot * w2 + p.m_g_l_over_A);
//! let phi_ddot = theta_dot * (psi_dot + cos_theta * w2) / sin_theta;
//! ```
//!
//! 15 floating-point operations for `rhs` (the careful hand derivation
//! needs 19 to 25), found by the general steps above, nothing specific to
//! the top.
//!
//! # The same computation as data
//!
//! [`program()`] returns the tapes the text is printed from; a simulator
//! can evaluate them directly ([`Tape::evaluate`], which computes exactly
//! what the compiled code does, operation for operation).
//!
//! ```
//! use eom_emit::rust::{program, rust_module, RustOptions};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/heavy_top.eom");
//! let checked = eom_lang::load(path, &std::fs::read(path).unwrap()).unwrap();
//! let model = eom_mech::lower(&checked).unwrap();
//! let derivation = eom_mech::derive(&model).unwrap();
//! let text = rust_module(&derivation, &RustOptions::default());
//! assert!(text.contains("pub fn rhs(p: &Params, t: f64, state: &[f64; 2 * N])"));
//! let tapes = program(&derivation);
//! assert_eq!(tapes.accelerations.unwrap().tape.flops(), 15);
//! ```
//!
//! # Names
//!
//! Names are kept as the model writes them (`A`, `F_u`, with
//! `non_snake_case` allowed) except Rust keywords, which get a trailing
//! `_`; every generated identifier is checked against the others and
//! against the module's own ([`identifiers`]), so a model can neither break
//! nor inject code. The output depends on the derivation only: the same
//! input gives byte-identical text.

mod codegen;
mod constants;
pub mod dag;
mod extract;
pub mod identifiers;
mod module;
mod program;

pub use constants::Derived;
pub use dag::{Dag, Guard, Leaf, Node, Op, Tape};
pub use module::SINGULAR_TOLERANCE;
pub use program::{evaluation_program, program, Function, Parameter, Program, SingularFactor};

use eom_mech::Derivation;

/// Options of the generated module.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RustOptions {
    /// Call the `libm` crate's functions (`libm::sincos`, `libm::sqrt`,
    /// `libm::fabs`) instead of `f64` methods, and implement no `std`
    /// trait, so that the module builds in a `no_std` crate that depends on
    /// `libm`.
    pub libm: bool,
}

/// The generated solver module of a derivation, as Rust source text.
///
/// The text has no inner attributes, so it works both as a module file and
/// inside `mod m { include!(concat!(env!("OUT_DIR"), "/model.rs")); }`.
pub fn rust_module(d: &Derivation, options: &RustOptions) -> String {
    module::write(&program(d), options)
}
