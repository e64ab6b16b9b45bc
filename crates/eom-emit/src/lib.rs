//! The printers of eom: one presented expression ([`Shape`]) in three
//! notations.
//!
//! - [`latex()`]: the exam's LaTeX, `(A\sin^2\theta+C\cos^2\theta)\dot{\psi}`;
//! - [`text()`]: Unicode for a terminal, `(A sin²θ + C cos²θ) ψ̇`, and
//!   [`wrap`] to break a long formula at its top-level `+` and `−`;
//! - [`source()`]: the model language's syntax, the JSON expression string.
//!
//! How each name prints (Greek letters, subscripts, dots for derivatives,
//! hats for unit vectors, initial values) is in [`names`], shared by both
//! typeset notations.
//!
//! Whole derivations print as text ([`text_document`]), LaTeX
//! ([`latex_document`]) and JSON ([`json_document`]); the `_with` variants
//! take [`DocumentOptions`]: the sections, and the [`Basis`] the vectors
//! are written on (the exam's mixed basis by default, or every vector
//! resolved on one frame's). A system of bodies prints as text
//! ([`text_system_document`]) and LaTeX ([`latex_system_document`]) from
//! one outline of its worked solution, and as JSON
//! ([`json_system_document`]) by serializing that outline
//! ([`outline_json`], where the JSON's shape is described). Either prints
//! as one self-contained HTML page, the report ([`html`]).
//!
//! ```
//! use eom_cas::present::Shape;
//! let sin_theta = Shape::Sin(Box::new(Shape::coord("theta", 0)));
//! let moment = Shape::Product(vec![
//!     Shape::param("m"),
//!     Shape::param("g"),
//!     Shape::param("l"),
//!     sin_theta,
//! ]);
//! assert_eq!(eom_emit::latex(&moment), "mgl\\sin\\theta");
//! assert_eq!(eom_emit::text(&moment), "m g l sin θ");
//! assert_eq!(eom_emit::source(&moment), "m*g*l*sin(theta)");
//! ```
#![warn(missing_docs)]

mod document;
mod document_json;
mod document_latex;
mod document_text;
mod formula;
pub mod html;
pub mod latex;
mod latex_lines;
mod linearization_json;
pub mod names;
mod options;
mod outline;
mod outline_constraints;
pub mod outline_json;
mod outline_lagrange;
mod outline_linearization;
mod outline_motion;
mod outline_system;
mod reading;
pub mod rust;
pub mod source;
pub mod text;

pub use document_json::{json_document, json_document_with};
pub use document_latex::{latex_document, latex_document_with, latex_system_document};
pub use document_text::{check_reasons, text_document, text_document_with, text_system_document};
pub use eom_cas::present::Shape;
pub use latex::{latex, latex_symbol, latex_unit_vector, KATEX_COMPATIBILITY_MACROS};
pub use options::{Basis, DocumentOptions, Section, UnknownFrame, UnknownSection};
pub use outline_json::json_system_document;
pub use source::source;
pub use text::{text, text_symbol, text_unit_vector, wrap};
