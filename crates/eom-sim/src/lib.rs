//! The numeric runtime of eom: the derived equations evaluated in numbers
//! ([`numeric`]), integrated with an adaptive Dormand–Prince method and
//! sampled into a [`table::Table`] ([`run`]), singular configurations of the
//! mass matrix detected and reported, plots ([`plot`]), and the helper that
//! a `build.rs` calls to generate a model's solver module ([`build`]).
#![warn(missing_docs)]

pub mod build;
pub mod numeric;
pub mod plausibility;
pub mod plot;
pub mod run;
pub mod table;

use std::path::Path;

pub use numeric::{NumericModel, Settings};
pub use run::{simulate, RunOptions};
pub use table::Table;

use thiserror::Error;

/// Why a simulation could not be set up.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SimError {
    /// The mass matrix is singular for every state.
    #[error("the mass matrix is singular for every state: the equations cannot be solved for the accelerations")]
    SingularEverywhere,
    /// `--set` or `--init` names something the model does not declare.
    #[error("`{0}` is not a parameter or coordinate (rate) of the model")]
    UnknownName(String),
    /// A parameter without a value.
    #[error("parameter `{0}` has no value: give it in `values` or with --set {0}=VALUE")]
    MissingValue(String),
    /// Options out of range.
    #[error("{0}")]
    BadOptions(String),
    /// The plot could not be written.
    #[error("cannot write the plot: {0}")]
    Plot(String),
}

/// Reads, checks, derives and generates the Rust solver module of the model
/// at `path`; the error is the rendered diagnostics.
pub fn generate_module(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let checked = eom_lang::load(&path.display().to_string(), &bytes).map_err(|d| d.render())?;
    let model = eom_mech::lower(&checked).map_err(|d| d.render())?;
    let derivation = eom_mech::derive(&model).map_err(|e| e.to_string())?;
    Ok(eom_emit::rust::rust_module(
        &derivation,
        &eom_emit::rust::RustOptions::default(),
    ))
}
