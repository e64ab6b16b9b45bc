//! The `.eom` model language: the input side of `eom`.
//!
//! Text goes through three steps, each a function of plain data:
//!
//! 1. [`parse`] (or [`parse_named`]) turns bytes into a [`SyntaxTree`] with a
//!    byte [`Span`] on every node. It rejects, before the grammar runs, an
//!    input over 8 MiB ([`ErrorCode::InputTooLarge`]), text that is not UTF-8
//!    ([`ErrorCode::NotUtf8`]) and nesting deeper than 256
//!    ([`ErrorCode::NestingTooDeep`]); it never panics.
//! 2. [`check`] resolves every name, checks scalar and vector types, units
//!    and the rotation tree, and returns a [`Model`] in which every name is an
//!    index and every expression knows its kind and dimension.
//! 3. Errors come as [`Diagnostics`]: each [`Diagnostic`] has a stable
//!    [`ErrorCode`], a labelled span with its line and column, a hint where
//!    one exists, a graphical rendering ([`Diagnostic::render`], fixed width,
//!    no colour) and a one-line form ([`Diagnostic::one_line`]).
//!
//! [`load`] does both steps at once.
//!
//! ```
//! use eom_lang::{load, ErrorCode};
//!
//! let text = "\
//! referential 0 (x0, y0, z0)
//! coordinates theta
//! parameters m [kg], g [m/s^2], l [m]
//! frame 1 (x1, y1, z0) = rotate 0 by theta about z0
//! point O fixed in 0
//! body 1 {
//!   mass m
//!   center G = O + l*x1
//!   inertia at G in 1 = diag(0, 0, 0)
//! }
//! gravity g along -y0
//! values m = 0.5, l = 1.2e-3
//! ";
//! let model = load("pendulum.eom", text.as_bytes()).unwrap();
//! assert_eq!(model.frames[1].name, "1");
//! assert_eq!(model.values[1].value.to_string(), "3/2500"); // exact, never a float
//!
//! // `l x1` instead of `l*x1`: a syntax error that says how to fix it.
//! let typo = text.replace("l*x1", "l x1");
//! let errors = load("pendulum.eom", typo.as_bytes()).unwrap_err();
//! let error = &errors.items()[0];
//! assert_eq!(error.code, ErrorCode::Syntax);
//! assert_eq!((error.line, error.column), (8, 20)); // at `x1`
//! assert_eq!(error.help.as_deref(), Some("multiplication is written with `*`: `l*x1`"));
//! assert!(error.one_line().starts_with("pendulum.eom:8:20: error[eom::syntax]: expected"));
//! assert!(error.render().contains("center G = O + l x1"));
//! ```
//!
//! # Choices where the language page is silent
//!
//! - Only a `body { ... }` block and an inertia matrix `[[...], ...]` may
//!   span lines; anything else ends at the end of its line.
//! - Frames, the bodies named by them and particles have their own
//!   namespace (a particle may not take a frame's name); every other name
//!   (unit vectors, coordinates, speeds, parameters, unknowns, points, force
//!   and torque names) shares one, so a point `G` and a parameter `G` clash.
//!   `and` (in `between F1 and F2`) and the words after `method` (`kane`,
//!   `lagrange`, `newton-euler`) are not keywords.
//! - A coordinate without a unit is an angle (dimensionless) when the model
//!   gives units; the all-or-none rule applies to parameters and unknowns.
//!   A dimensionless parameter is written `[1]` or `[rad]`.
//! - A literal `0` fits any dimension and, where a vector is expected, is the
//!   zero vector.
//! - `POINT - VECTOR` negates the first term: `O - a*x + b*y` is
//!   `O + (-a)*x + b*y`, as in ordinary algebra.
//! - Nesting counts brackets of every kind (a `body { }` block included),
//!   prefix signs and exponentiations. Number literals are limited to 4096
//!   digits and exponents to ±4096 ([`ErrorCode::NumberOutOfRange`]).
//! - Division by zero is detected where the divisor is a constant
//!   expression (`l/(1 - 1)`), and for a zero base to a negative power.
//! - An inertia matrix is symmetric when mirrored entries are written the
//!   same (numbers compare by value); `b*c` and `c*b` count as different.
//! - Inertia must be given in the body's frame or a frame on its rotation
//!   chain (whether it is invariant there is checked by the derivation).
//! - Derived quantities (`omega(F)`, `v(P)`, `H(P)`, `T(B)`, ...) are allowed
//!   in `approximate` and `check`, and `omega`, `v` and `r` also in loads and
//!   `speeds`; the left side of `approximate` must be one. A `torque` names
//!   the frame of a body; `p`, `T`, `V` take bodies and particles, each once,
//!   or `all`; `H(P)` and `D(P)` are of every body, `H(P; B1, ...)` of those
//!   listed.
//! - A `joint` writes `reaction` before `moment`; a spherical joint has no
//!   `moment`. Whether the frames allow the joint is the derivation's check.
//! - `speeds` is one statement with one speed per coordinate; a speed may not
//!   be used in the definitions of the speeds. Any number of `equations of`
//!   statements may be given, besides at most one `equations moment at`.
//! - The two sides of a `check` may differ in dimension (the check then
//!   fails later, with a diagnosis), but not in kind (scalar vs vector).
//! - A model with a referential but no body or particle is an error
//!   ([`ErrorCode::NoBody`]).
#![warn(missing_docs)]
// Diagnostics are the cold path and are built once per error: boxing them to
// shrink `Result` would only add noise.
#![allow(clippy::result_large_err)]

mod body;
mod calls;
mod check;
mod constant;
mod constraints;
pub mod diagnostic;
mod expressions;
mod grammar;
pub mod limits;
pub mod model;
mod nominal;
pub mod number;
mod resolve;
pub mod rotations;
mod scope;
pub mod source;
mod standalone;
pub mod syntax;
mod tree_builder;
pub mod units;

use pest::Parser;

pub use check::check;
pub use diagnostic::{Diagnostic, Diagnostics, ErrorCode};
pub use grammar::KEYWORDS;
pub use model::Model;
pub use source::{LineColumn, LineStarts, SourceFile, Span};
pub use standalone::parse_expression;
pub use syntax::SyntaxTree;

/// The name a model is reported under when it has no file name.
pub const DEFAULT_SOURCE_NAME: &str = "<model>";

/// Parses model text into a syntax tree. Never panics.
pub fn parse(source: &[u8]) -> Result<SyntaxTree, Diagnostics> {
    parse_named(DEFAULT_SOURCE_NAME, source)
}

/// Parses model text reported under `name` (usually its path).
pub fn parse_named(name: &str, source: &[u8]) -> Result<SyntaxTree, Diagnostics> {
    if let Err(error) = limits::check_size(source) {
        return Err(Diagnostics::single(
            &SourceFile::new(name, String::new()),
            error,
        ));
    }
    let text = match limits::decode(source) {
        Ok(text) => text,
        Err(mut error) => {
            // Show the valid prefix as is; the rest only as context.
            let lossy = String::from_utf8_lossy(source).into_owned();
            error.span = Span::at(error.span.start);
            return Err(Diagnostics::single(&SourceFile::new(name, lossy), error));
        }
    };
    let file = SourceFile::new(name, text.to_string());
    if let Err(error) = limits::check_nesting(text) {
        return Err(Diagnostics::single(&file, error));
    }
    let mut pairs = match grammar::EomParser::parse(grammar::Rule::file, text) {
        Ok(pairs) => pairs,
        Err(error) => {
            return Err(Diagnostics::single(
                &file,
                grammar::syntax_error(text, error),
            ));
        }
    };
    let Some(root) = pairs.next() else {
        return Ok(SyntaxTree {
            source: file,
            statements: Vec::new(),
        });
    };
    match tree_builder::build_statements(root) {
        Ok(statements) => Ok(SyntaxTree {
            source: file,
            statements,
        }),
        Err(errors) => Err(Diagnostics::new(&file, errors)),
    }
}

/// Parses and checks model text: the whole input side in one call.
pub fn load(name: &str, source: &[u8]) -> Result<Model, Diagnostics> {
    check(&parse_named(name, source)?)
}
