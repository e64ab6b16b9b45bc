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
pub mod progress;
pub mod run;
pub mod sweep;
pub mod table;

use std::path::Path;

/// What a [`NumericModel`] is built from: a single body's derivation or a
/// system's (eom-tape's trait, re-exported).
pub use eom_tape::Solution;
pub use numeric::{NumericModel, Settings, TipView};
pub use run::{simulate, RunOptions};
pub use table::Table;

use thiserror::Error;

/// Why a simulation could not be set up, or could not go on.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SimError {
    /// An initial rate (the model's or `--init`'s) that the speeds do not
    /// reproduce: a dependent rate the constraints determine otherwise.
    #[error("{}", inconsistent_rate(.rate, *.given, *.computed, .by.as_deref()))]
    InconsistentRate {
        /// The rate, with its prime (`x'`).
        rate: String,
        /// The value given.
        given: f64,
        /// The value the other initial values and the constraints give.
        computed: f64,
        /// The constraint that determines it, as written, when one does.
        by: Option<String>,
    },
    /// A coordinate a holonomic constraint determines, for which no value
    /// near its first guess satisfies the constraint.
    #[error("no initial value of `{coordinate}` near {given} satisfies the constraint `{by}` with the other initial values: give initial values that satisfy it")]
    InconsistentCoordinate {
        /// The coordinate.
        coordinate: String,
        /// Its first guess: the given initial value, or 0.
        given: f64,
        /// The constraint, as written.
        by: String,
    },
    /// `--init` gives both a chosen speed and a coordinate's rate.
    #[error("--init gives the speed `{speed}` and the rate `{rate}`: give the initial motion either in the speeds or in the rates (the model's rates give the speeds --init leaves out)")]
    SpeedAndRate {
        /// The speed given.
        speed: String,
        /// The rate given.
        rate: String,
    },
    /// `--init` gives a speed the constraints eliminate.
    #[error("`{0}` is a dependent speed: the constraints determine it from the independent ones, so it takes no initial value")]
    DependentSpeed(String),
    /// The speeds' definitions cannot be evaluated at the initial state.
    #[error("the speeds cannot be computed from the initial rates: {0} = 0 at the start")]
    SingularSpeeds(String),
    /// `--set` names something that is not a parameter of the model.
    #[error("`{name}` is not a parameter of the model (its parameters: {})", known.join(", "))]
    NotAParameter {
        /// The name given.
        name: String,
        /// The model's parameters.
        known: Vec<String>,
    },
    /// `--init` names something that is not a coordinate of the model
    /// (nor one of its chosen speeds).
    #[error("`{name}` is not a coordinate of the model (its coordinates: {}{})", known.join(", "), speeds_known(speeds))]
    NotACoordinate {
        /// The name given.
        name: String,
        /// The model's coordinates.
        known: Vec<String>,
        /// Its chosen speeds, which `--init` also takes.
        speeds: Vec<String>,
    },
    /// `--set` names a chosen speed (`w1`).
    #[error("`{0}` is a speed: set its initial value with --init {base}=…", base = .0.trim_end_matches('\''))]
    SpeedSet(String),
    /// `--set` names a coordinate or a rate (`psi`, `psi'`).
    #[error("{}", coordinate_set(.0))]
    CoordinateSet(String),
    /// `--init` names a parameter.
    #[error("`{0}` is a parameter: use --set {0}=…")]
    ParameterInitialized(String),
    /// `--set` or `--init` names an unknown (a reaction component).
    #[error(
        "`{0}` is an unknown of the model (a reaction component, solved for): it takes no value"
    )]
    UnknownSet(String),
    /// `--init` names a derivative of order 2 or more.
    #[error("`{0}` is not an initial value: give a coordinate or its rate (`{1}` or `{1}'`)")]
    NotAnInitialValue(String, String),
    /// The same name given twice in `--set` or `--init`.
    #[error("{flag} gives `{name}` twice: give each name once")]
    Repeated {
        /// `--set` or `--init`.
        flag: &'static str,
        /// The name, with its primes.
        name: String,
    },
    /// A value of the model (`values`, `initial`) that is not a finite
    /// `f64`.
    #[error("{of} = {value} is not a finite number")]
    NotFinite {
        /// Whose value it is.
        of: ModelValue,
        /// The exact value, in scientific notation.
        value: String,
    },
    /// A parameter without a value.
    #[error("parameter `{0}` has no value: give it in `values` or with --set {0}=VALUE")]
    MissingValue(String),
    /// Options out of range.
    #[error("{0}")]
    BadOptions(String),
    /// The integrator could not go on (step limit, step size underflow,
    /// stiffness): the run has no table.
    #[error("{0}")]
    Integrator(String),
    /// The plot could not be written.
    #[error("cannot write the plot: {0}")]
    Plot(String),
}

/// A value the model (or a flag) gives: a parameter's, or a coordinate's
/// initial value or rate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ModelValue {
    /// The value of parameter `0`.
    Parameter(String),
    /// The initial `order`-th derivative of `coordinate`.
    Initial {
        /// The coordinate's name.
        coordinate: String,
        /// 0 for the value, 1 for the rate.
        order: u32,
    },
}

impl std::fmt::Display for ModelValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelValue::Parameter(name) => write!(f, "parameter `{name}`"),
            ModelValue::Initial { coordinate, order } => write!(
                f,
                "initial value `{coordinate}{}`",
                "'".repeat(*order as usize)
            ),
        }
    }
}

fn inconsistent_rate(rate: &str, given: f64, computed: f64, by: Option<&str>) -> String {
    let by = match by {
        Some(label) => format!("the constraint `{label}`"),
        None => "the constraints".to_string(),
    };
    format!(
        "initial value `{rate}` = {given} disagrees with the constraints: {by} and the other initial values give {rate} = {computed}; leave `{rate}` out (it follows from the constraints) or give {computed}"
    )
}

fn speeds_known(speeds: &[String]) -> String {
    if speeds.is_empty() {
        String::new()
    } else {
        format!("; its speeds: {}", speeds.join(", "))
    }
}

fn coordinate_set(name: &str) -> String {
    let base = name.trim_end_matches('\'');
    let what = if base == name {
        "a coordinate".to_string()
    } else {
        format!("the rate of the coordinate `{base}`")
    };
    format!("`{name}` is {what}: set its initial value with --init {name}=…")
}

/// Reads, checks, derives and generates the Rust solver module of the model
/// at `path`; the error is the rendered diagnostics.
pub fn generate_module(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let checked = eom_lang::load(&path.display().to_string(), &bytes).map_err(|d| d.render())?;
    let model = eom_mech::lower(&checked).map_err(|d| d.render())?;
    let derivation = eom_mech::derive(&model).map_err(|e| e.to_string())?;
    let solved = &derivation.solved;
    if solved.constraint.is_some() && solved.speeds.as_ref().is_some_and(|s| s.chosen) {
        return Err("the dependent speeds are kept implicit in chosen speeds: the generated solver differentiates the constraint rows only when the speeds are the rates (leave out `speeds`)".into());
    }
    Ok(eom_emit::rust::rust_module(
        &derivation,
        &eom_emit::rust::RustOptions::default(),
    ))
}
