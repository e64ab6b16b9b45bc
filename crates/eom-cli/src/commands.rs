//! The three commands. Each builds its whole output before writing it, so
//! a failure leaves stdout (or the `-o` file) untouched.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use eom_emit::{Basis, DocumentOptions, Section};
use eom_sim::{RunOptions, Settings};

use crate::pipeline::{self, Failure};
use crate::{DeriveFormat, TableFormat};

/// `eom derive`.
pub fn derive(
    model: Option<&Path>,
    format: DeriveFormat,
    only: Option<&str>,
    basis: Option<&str>,
    output: Option<&Path>,
) -> Result<u8, Failure> {
    let section = match only {
        Some(s) => Some(Section::from_str(s).map_err(|_| {
            Failure::input(format!(
                "error[eom::usage]: `{s}` is not a section\n  help: use one of kinematics, kinetics, actions, equations, integrals, reactions, approximations, solved"
            ))
        })?),
        None => None,
    };
    // Refused before deriving: the generated solver works on components
    // and prints no vector, so a basis would silently change nothing.
    if basis.is_some() && matches!(format, DeriveFormat::Rust) {
        return Err(Failure::input(
            "error[eom::usage]: --basis does not apply to --format rust: the generated solver prints no vectors\n  help: use --basis with --format text, latex or json",
        ));
    }
    let d = pipeline::derivation(model)?;
    let options = DocumentOptions {
        only: section,
        basis: match basis {
            Some(name) => Basis::named(&d.model.tree, name).map_err(|e| {
                Failure::input(format!(
                    "error[eom::usage]: `{}` is not a frame of the model\n  help: use one of {}",
                    e.name,
                    e.frames.join(", ")
                ))
            })?,
            None => Basis::Mixed,
        },
    };
    let text = match format {
        DeriveFormat::Text => eom_emit::text_document_with(&d, &options),
        DeriveFormat::Latex => eom_emit::latex_document_with(&d, &options),
        DeriveFormat::Json => {
            let json = eom_emit::json_document_with(&d, &options);
            format!(
                "{}\n",
                serde_json::to_string_pretty(&json).expect("a JSON value serializes")
            )
        }
        DeriveFormat::Rust => {
            eom_emit::rust::rust_module(&d, &eom_emit::rust::RustOptions::default())
        }
    };
    write_output(output, &text)?;
    Ok(0)
}

/// `eom check`.
pub fn check(model: Option<&Path>) -> Result<u8, Failure> {
    let d = pipeline::derivation(model)?;
    let mut out = String::new();
    for c in &d.checks {
        let verdict = if c.holds { "holds" } else { "fails" };
        out.push_str(&format!("line {}: {verdict}: {}", c.line, c.label));
        if let Some(reason) = &c.reason {
            out.push_str(&format!("\n    {reason}"));
        }
        out.push('\n');
    }
    let failed = d.checks.iter().filter(|c| !c.holds).count();
    out.push_str(&format!(
        "{} passed, {} failed\n",
        d.checks.len() - failed,
        failed
    ));
    print!("{out}");
    Ok(u8::from(failed > 0))
}

/// The arguments of `eom simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The model file (default: the embedded heavy top).
    pub model: Option<PathBuf>,
    /// Parameter values overriding the model's `values`: p=VALUE,...
    #[arg(long, value_name = "p=VALUE,...", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Initial values overriding the model's `initial`: q=VALUE,q'=VALUE,...
    #[arg(long, value_name = "q=VALUE,...", value_delimiter = ',')]
    pub init: Vec<String>,
    /// The final time T.
    #[arg(long = "t-end", default_value_t = 1.0, value_name = "T")]
    pub t_end: f64,
    /// How many samples from 0 to T inclusive.
    #[arg(long, default_value_t = 11, value_name = "N")]
    pub samples: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, value_name = "R")]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12, value_name = "A")]
    pub atol: f64,
    /// Output format of the table.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    pub format: TableFormat,
    /// Also write an SVG plot: coordinates against time and the path of
    /// the axis tip seen from above.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write the table to this file instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `eom simulate`.
pub fn simulate(args: SimulateArgs) -> Result<u8, Failure> {
    let settings = Settings {
        parameters: args
            .set
            .iter()
            .map(|s| assignment(s, "--set"))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .map(|(name, primes, value)| {
                if primes > 0 {
                    Err(Failure::input(format!(
                        "error[eom::usage]: --set takes parameters, not `{name}{}`",
                        "'".repeat(primes as usize)
                    )))
                } else {
                    Ok((name, value))
                }
            })
            .collect::<Result<Vec<_>, _>>()?,
        initial: args
            .init
            .iter()
            .map(|s| assignment(s, "--init"))
            .collect::<Result<Vec<_>, _>>()?,
    };
    let options = RunOptions {
        t_end: args.t_end,
        samples: args.samples,
        rtol: args.rtol,
        atol: args.atol,
        progress: true,
    };
    if !(options.rtol > 0.0 && options.atol > 0.0) {
        return Err(Failure::input(
            "error[eom::usage]: --rtol and --atol must be positive",
        ));
    }
    let d = pipeline::derivation(args.model.as_deref())?;
    let usage = |e: eom_sim::SimError| Failure::input(format!("error[eom::usage]: {e}"));
    let numeric = eom_sim::NumericModel::new(&d, &settings).map_err(usage)?;
    let table = eom_sim::simulate(&numeric, &options).map_err(usage)?;
    let text = match args.format {
        TableFormat::Csv => table.csv(),
        TableFormat::Json => {
            let integrals: Vec<(String, String)> = d
                .integrals
                .iter()
                .enumerate()
                .map(|(i, integral)| {
                    (
                        format!("I{}", i + 1),
                        eom_cas::present::plain(&integral.expression).to_string(),
                    )
                })
                .collect();
            format!("{}\n", table.json(&d.model.title, &integrals))
        }
    };
    if let Some(path) = &args.plot {
        eom_sim::plot::plot(&table, numeric.coordinates(), path)
            .map_err(|e| Failure::input(format!("error[eom::io]: {e}")))?;
    }
    write_output(args.output.as_deref(), &text)?;
    match &table.stopped {
        None => Ok(0),
        Some(stop) => {
            eprintln!(
                "error[eom::simulation]: the simulation stopped at t = {}: {}",
                stop.time, stop.reason
            );
            Ok(1)
        }
    }
}

/// `name=value` or `name'=value`: the name, its primes and the number.
fn assignment(s: &str, flag: &str) -> Result<(String, u32, f64), Failure> {
    let bad = |why: &str| {
        Failure::input(format!(
            "error[eom::usage]: {flag} {s}: {why}\n  help: write NAME=NUMBER, e.g. {flag} theta=0.5"
        ))
    };
    let (name, value) = s.split_once('=').ok_or_else(|| bad("expected `=`"))?;
    let name = name.trim();
    let base = name.trim_end_matches('\'');
    let primes = (name.len() - base.len()) as u32;
    if base.is_empty() || !base.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(bad("not a name"));
    }
    let value: f64 = value.trim().parse().map_err(|_| bad("not a number"))?;
    if !value.is_finite() {
        return Err(bad("not a finite number"));
    }
    Ok((base.to_string(), primes, value))
}

/// Writes to stdout, or to `path` through a temporary file renamed into
/// place, so that no partial file is ever left.
fn write_output(path: Option<&Path>, text: &str) -> Result<(), Failure> {
    match path {
        None => {
            print!("{text}");
            Ok(())
        }
        Some(p) => {
            let tmp = p.with_extension("eom-partial");
            std::fs::write(&tmp, text)
                .and_then(|_| std::fs::rename(&tmp, p))
                .map_err(|e| {
                    let _ = std::fs::remove_file(&tmp);
                    Failure::input(format!("error[eom::io]: cannot write {}: {e}", p.display()))
                })
        }
    }
}
