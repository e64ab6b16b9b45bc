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
//! cost ([`extract`]): constants precomputed, common factors pulled out
//! Horner-style, every subexpression shared by hash-consing ([`dag`]),
//! each sine and cosine computed once (`sin_cos()` when both are needed).
//! The heavy top's `rhs` costs 15 floating-point operations.
//!
//! The same computation is available as data, [`program()`], whose tapes a
//! simulator can evaluate without compiling anything ([`Tape::evaluate`]).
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
pub use program::{program, Function, Parameter, Program, SingularFactor};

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
