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
//! Beyond three speeds the derivation forms no closed-form accelerations
//! (`eom_mech::solved::SYMBOLIC_SPEEDS`): the module has no `determinant`,
//! and `accelerations` solves M q'' = f at the state by an in-place
//! Cholesky factorization of the generated `mass_matrix` (fixed-size
//! arrays, no allocation, `sqrt` through `libm` with that option), failing
//! with `Singular { factor: NOT_POSITIVE_DEFINITE, .. }` where a pivot is
//! not above `SINGULAR_TOLERANCE` times its diagonal entry; `reactions` and
//! `coordinate_accelerations`, whose tapes read the accelerations as inputs
//! (`eom_tape::Leaf::Acceleration`), call it first. This solve is the one
//! computation the printer writes itself rather than printing a tape.
//!
//! A system with speeds (chosen ones, or the independent rates constraints
//! leave) has the state [q, u]: `NU` and `SPEEDS`; the functions read u
//! where they read q' otherwise, M is NU × NU and `accelerations` is u';
//! `rates` (the kinematic equations q' = rates(q, u)), `rhs` = [rates,
//! accelerations], `coordinate_accelerations` (q''), `speeds` (u from q
//! and q'), `initial_state` (from `INITIAL_COORDINATES` and
//! `INITIAL_RATES`) and `constraint_residuals` (the holonomic constraints
//! kept implicit). A model without speeds prints exactly as before.
//!
//! Each function is documented with the equations it computes, in the
//! model's syntax. Its body is straight-line code: this module only prints.
//! What to compute, and in which order, is the derivation's program
//! ([`eom_tape::program`]: tapes over a hash-consed DAG of floating-point
//! operations, extracted for computing cost, not for reading, which the
//! simulator evaluates too); `codegen.rs` prints each tape with one `let`
//! per shared value, every other node inline into its one use, with
//! exactly the parentheses the evaluation order needs, so the printed code
//! computes what the tape computes, operation for operation.
//!
//! The code is built as a syntax tree, never as text: every item is
//! tokens (`quote!`, identifiers as [`proc_macro2::Ident`], numbers and
//! strings as literal tokens, docs as `#[doc]` attributes), parsed into a
//! [`syn::File`] and printed by [`prettyplease`]. A name or a model's text
//! can then only ever be an identifier, a string literal or a doc string,
//! never code, and the output is formatted (long lines broken, as rustfmt
//! would) whatever the model. The only text written apart is the `//`
//! header (the model's title in it escaped as a string literal) and the
//! blank lines between items. prettyplease keeps the `( )` groups as the
//! tokens have them, adding none: the parentheses are `codegen.rs`'s.
//! `module.rs` assembles the module; `items.rs` writes its constants and
//! types, `functions.rs` its functions of the state, `cholesky.rs` the
//! numerical solve.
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
//! 15 floating-point operations for `rhs` (how they are found: the
//! `eom_tape` crate's documentation).
//!
//! ```
//! use eom_emit::rust::{rust_module, RustOptions};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/heavy_top.eom");
//! let checked = eom_lang::load(path, &std::fs::read(path).unwrap()).unwrap();
//! let model = eom_mech::lower(&checked).unwrap();
//! let derivation = eom_mech::derive(&model).unwrap();
//! let text = rust_module(&derivation, &RustOptions::default());
//! assert!(text.contains("pub fn rhs(p: &Params, t: f64, state: &[f64; 2 * N])"));
//! assert!(text.contains("let theta_ddot = sin_theta * (psi_dot * w2 + p.m_g_l_over_A);"));
//! ```
//!
//! # Names
//!
//! Names are kept as the model writes them (`A`, `F_u`, with
//! `non_snake_case` allowed) except Rust keywords, which get a trailing
//! `_`; every generated identifier is checked against the others and
//! against the module's own ([`identifiers`]), so a model can neither
//! shadow an item nor break the code; and since the code is a token tree,
//! no text of a model can inject any. The output depends on the derivation
//! only: the same input gives byte-identical text.

mod cholesky;
mod codegen;
mod functions;
pub mod identifiers;
mod implicit;
mod items;
mod module;

pub use module::RustOptions;

/// The generated solver module of a derivation (a single body's or a
/// system's), as Rust source text.
///
/// The text has no inner attributes, so it works both as a module file and
/// inside `mod m { include!(concat!(env!("OUT_DIR"), "/model.rs")); }`.
pub fn rust_module<S: eom_tape::Solution>(d: &S, options: &RustOptions) -> String {
    module::write(&eom_tape::program(d), options)
}
