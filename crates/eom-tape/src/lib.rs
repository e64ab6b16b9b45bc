//! The derivation's numbers as data: tapes over a hash-consed DAG of
//! floating-point operations, shared by the generated Rust and the
//! simulator.
//!
//! [`program()`] compiles a [`Derivation`](eom_mech::Derivation) or a
//! [`SystemDerivation`](eom_mech::SystemDerivation) (both [`Solution`]s:
//! the model, the solved form, the unknowns' values, the first integrals,
//! T and V) into a [`Program`]: one
//! [`Function`] per function of the generated solver module (the mass
//! matrix, the forcing, det M, the accelerations, the reactions, the first
//! integrals, the energy), each a [`Tape`] over the state, and a tape over
//! the parameters for the constants computed once per parameter set
//! ([`Derived`]). eom-emit prints these tapes as Rust (`rust_module`);
//! eom-sim evaluates them ([`Program::evaluate`], which computes exactly
//! what the compiled code does, operation for operation), so the
//! interpreted and generated paths do the same arithmetic.
//! [`evaluation_program`] gives the same tapes with their equations in the
//! plain canonical form, for an interpreter that never prints them.
//!
//! Nothing here prints code: a program carries the equations and constants
//! in the model's syntax (for the generated module's comments) and a
//! [`stems`] name for each constant, never a Rust identifier.
//!
//! # How the computing form is found
//!
//! Take the heavy top's canonical accelerations, e.g.
//! `theta'' = -C/A*phi'*psi'*sin(theta) - C/A*psi'^2*sin(theta)*cos(theta)
//! + m*g*l/A*sin(theta) + psi'^2*sin(theta)*cos(theta)`:
//!
//! 1. every coefficient made of parameters only becomes one derived
//!    constant, computed once (`C_over_A`, `A_minus_C_over_A` for
//!    1 − C/A, `m_g_l_over_A`), shared with its negation (the sign goes
//!    into a subtraction); terms with the same monomial of the state merge
//!    (`constants.rs`);
//! 2. the sum is factored Horner-style: the monomial common to all terms
//!    comes out (`sin θ`), then the sum is split as `v·Q + R` on a state
//!    variable or `κ·Q + R` on a constant several terms share; each split
//!    is *tried* against the DAG built so far and the one adding the
//!    fewest flops wins, so a split that reuses an earlier expression's
//!    subexpression is preferred (`extract.rs`);
//! 3. every node is hash-consed, and every sum is remembered by its exact
//!    value and that of its negation, so `ψ̇ cos θ·(A−C)/A − φ̇ C/A`, built
//!    for θ̈, is the same node inside φ̈ (`dag.rs`);
//! 4. denominators (`sin θ`) are built once, checked against the tolerance
//!    (the threshold is precomputed when the denominator is bounded) and
//!    divided by: a [`Guard`] per factor of det M that can vanish
//!    (`program.rs`).
//!
//! The heavy top's accelerations then cost 15 floating-point operations
//! (the careful hand derivation needs 19 to 25), found by the general
//! steps above, nothing specific to the top:
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/heavy_top.eom");
//! let checked = eom_lang::load(path, &std::fs::read(path).unwrap()).unwrap();
//! let model = eom_mech::lower(&checked).unwrap();
//! let derivation = eom_mech::derive(&model).unwrap();
//! let program = eom_tape::program(&derivation);
//! let accelerations = program.accelerations.as_ref().unwrap();
//! assert_eq!(accelerations.tape.flops(), 15);
//!
//! // θ = 0.7, ψ̇ = 2, θ̇ = −0.3, φ̇ = 0, with the model's values.
//! let parameters: Vec<f64> = program
//!     .parameters
//!     .iter()
//!     .map(|p| eom_cas::rational_to_f64(p.default.as_ref().unwrap()))
//!     .collect();
//! let derived = program.derived_values(&parameters);
//! let qd = [2.0, -0.3, 0.0];
//! let evaluate = |q: &[f64]| {
//!     let mut scratch = Vec::new();
//!     program
//!         .evaluate(accelerations, &parameters, &derived, 0.0, q, &qd, &mut scratch)
//!         .map_err(|factor| factor.source.clone())
//! };
//! assert_eq!(evaluate(&[0.0, 0.7, 0.0]).unwrap().len(), 3);
//! // At θ = 0 the tape's guard on sin θ fails before it divides.
//! assert_eq!(evaluate(&[0.0, 0.0, 0.0]), Err("sin(theta)".to_string()));
//! ```
//!
//! # Invariants
//!
//! - Nodes are created in evaluation order and equal operations are one
//!   node, so a tape is evaluated by one pass over its nodes and a shared
//!   subexpression is computed once.
//! - The output depends on the derivation only: hash maps are for lookup
//!   and never iterated, so the same derivation gives the same tapes.
//! - [`program`] and [`evaluation_program`] build the same tapes; they
//!   differ only in how the equations are written.
#![warn(missing_docs)]

mod constants;
mod dag;
mod extract;
mod linearization;
mod program;
mod source;
pub mod stems;
mod tangent;

pub use constants::Derived;
pub use dag::{Dag, Guard, Leaf, Node, Op, Signed, Tape};
pub use linearization::{linearization_tape, LinearizationTape};
pub use program::{
    evaluation_program, program, Function, ImplicitConstraints, Kinematics, Parameter, Program,
    SingularFactor, SINGULAR_TOLERANCE,
};
pub use source::Solution;
pub use tangent::{tangent_tape, Motion};
