//! The commands. Each builds its whole output before writing it, so
//! a failure leaves stdout (or the `-o` file) untouched.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use eom_emit::{Basis, DocumentOptions, Section};
use eom_lang::{Diagnostic, Diagnostics, ErrorCode};
use eom_sim::progress::Progress;
use eom_sim::{ModelValue, RunOptions, Settings, SimError};

use eom_mech::Worked;
use eom_sim::Solution;

use crate::pipeline::{self, Failure};
use crate::{DeriveFormat, TableFormat};

/// Why a derivation that keeps its dependent speeds implicit, in chosen
/// speeds, has no generated solver (`eom simulate` integrates it).
const IMPLICIT_SPEEDS_HAVE_NO_RUST: &str = "error[eom::unsupported]: this derivation keeps its dependent speeds implicit (their closed forms are over the elimination budget) in chosen speeds, and the generated Rust solver differentiates the constraint rows along the motion only when the speeds are the rates\n  help: `eom simulate` integrates it; or leave out `speeds` to generate the solver in the rates";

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
    let (_, worked) = pipeline::checked_worked(model)?;
    let options = DocumentOptions {
        only: section,
        basis: match basis {
            Some(name) => Basis::named(&worked.model().tree, name)
                .map_err(|e| Failure::input(format!("error[eom::usage]: {e}")))?,
            None => Basis::Mixed,
        },
    };
    let d = match (worked, format) {
        (Worked::Exam(d), _) => *d,
        (Worked::System(s), DeriveFormat::Text) => {
            return write_output(output, &eom_emit::text_system_document(&s, &options)).map(|_| 0)
        }
        (Worked::System(s), DeriveFormat::Latex) => {
            return write_output(output, &eom_emit::latex_system_document(&s, &options)).map(|_| 0)
        }
        (Worked::System(s), DeriveFormat::Json) => {
            let document = eom_emit::json_system_document(&s, &options);
            let json = serde_json::to_string_pretty(&document).expect("a document serializes");
            return write_output(output, &format!("{json}\n")).map(|_| 0);
        }
        (Worked::System(s), DeriveFormat::Rust)
            if s.solved.constraint.is_some()
                && s.solved.speeds.as_ref().is_some_and(|u| u.chosen) =>
        {
            return Err(Failure::input(IMPLICIT_SPEEDS_HAVE_NO_RUST));
        }
        (Worked::System(s), DeriveFormat::Rust) => {
            let module = eom_emit::rust::rust_module(&*s, &eom_emit::rust::RustOptions::default());
            return write_output(output, &module).map(|_| 0);
        }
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
    let (_, worked) = pipeline::checked_worked(model)?;
    let checks = worked.checks();
    let reasons = match &worked {
        Worked::Exam(d) => eom_emit::check_reasons(d.as_ref(), checks),
        Worked::System(d) => eom_emit::check_reasons(d.as_ref(), checks),
    };
    let mut out = String::new();
    for (c, reason) in checks.iter().zip(&reasons) {
        let verdict = if c.holds { "holds" } else { "fails" };
        out.push_str(&format!("line {}: {verdict}: {}", c.line, c.label));
        if let Some(reason) = reason {
            out.push_str(&format!("\n    {reason}"));
        }
        out.push('\n');
    }
    let failed = checks.iter().filter(|c| !c.holds).count();
    out.push_str(&format!(
        "{} passed, {} failed\n",
        checks.len() - failed,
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
    /// Initial values overriding the model's `initial`: q=VALUE,q'=VALUE,... (a chosen
    /// speed as w1=VALUE; a rate the constraints determine must agree with them)
    #[arg(long, value_name = "q=VALUE,...", value_delimiter = ',')]
    pub init: Vec<String>,
    // The numeric options take values that start with a hyphen (`-1`,
    // `-1e-6`, which clap's negative-number test misses), so that
    // `--t-end -1` meets the real check ("--t-end must be positive")
    // rather than clap's "unexpected argument".
    /// The final time T.
    #[arg(
        long = "t-end",
        default_value_t = 1.0,
        value_name = "T",
        allow_hyphen_values = true
    )]
    pub t_end: f64,
    /// How many samples from 0 to T inclusive.
    #[arg(
        long,
        default_value_t = 11,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub samples: i64,
    /// Relative tolerance of the integrator.
    #[arg(
        long,
        default_value_t = 1e-10,
        value_name = "R",
        allow_hyphen_values = true
    )]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(
        long,
        default_value_t = 1e-12,
        value_name = "A",
        allow_hyphen_values = true
    )]
    pub atol: f64,
    /// Output format of the table.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    pub format: TableFormat,
    /// Also write an SVG plot: coordinates against time and the path of
    /// the axis tip seen from above (the tip of the body's axis when its
    /// mass center is the fixed point). FILE must end in .svg.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write the table to this file instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `eom simulate`.
pub fn simulate(args: SimulateArgs) -> Result<u8, Failure> {
    // The command's clock: the integration reports its own progress, and
    // writing a large table reports here once the command is past a second.
    let mut progress = Progress::new(true);
    let usage = |message: String| Failure::input(format!("error[eom::usage]: {message}"));
    // A rate in --set (`psi'`) goes through with its primes: the model
    // says whether it is a coordinate's, to point at --init.
    let settings = Settings {
        parameters: args
            .set
            .iter()
            .map(|s| {
                assignment(s, "--set")
                    .map(|(name, primes, value)| (name + &"'".repeat(primes as usize), value))
            })
            .collect::<Result<Vec<_>, _>>()?,
        initial: args
            .init
            .iter()
            .map(|s| assignment(s, "--init"))
            .collect::<Result<Vec<_>, _>>()?,
    };
    let samples = usize::try_from(args.samples).map_err(|_| {
        usage(format!(
            "--samples must be at least 2 (t = 0 and t = T), not {}",
            args.samples
        ))
    })?;
    let options = RunOptions {
        t_end: args.t_end,
        samples,
        rtol: args.rtol,
        atol: args.atol,
        progress: true,
    };
    options.check().map_err(|e| usage(e.to_string()))?;
    // The plot is SVG only: another extension is refused before the run,
    // rather than written as SVG under a name that says otherwise.
    if let Some(p) = &args.plot {
        if !is_svg(p) {
            return Err(usage(format!(
                "--plot {}: the plot is an SVG file (FILE.svg); no other format is written",
                p.display()
            )));
        }
    }
    let (checked, worked) = pipeline::checked_simulable(args.model.as_deref())?;
    // A single body's derivation or a system's: the simulator reads either
    // through the parts they share.
    let d: &dyn Solution = match &worked {
        Worked::Exam(d) => &**d,
        Worked::System(s) => &**s,
    };
    let failure = |e: SimError| match e {
        SimError::Integrator(_) => Failure {
            message: format!("error[eom::simulation]: {e}"),
            code: 1,
        },
        SimError::NotFinite { .. } => {
            not_finite_in_model(&checked, &e).unwrap_or_else(|| usage(e.to_string()))
        }
        _ => usage(e.to_string()),
    };
    let numeric = eom_sim::NumericModel::new(d, &settings).map_err(failure)?;
    let table = eom_sim::simulate(&numeric, &options).map_err(failure)?;
    let text = match args.format {
        TableFormat::Csv => table.csv_reporting(&mut progress),
        TableFormat::Json => {
            progress.report(|| format!("writing: {} rows as JSON", table.rows.len()));
            let integrals: Vec<(String, String)> = d
                .integrals()
                .into_iter()
                .enumerate()
                .map(|(i, integral)| {
                    (
                        format!("I{}", i + 1),
                        eom_cas::present::plain(integral).to_string(),
                    )
                })
                .collect();
            format!("{}\n", table.json(&d.model().title, &integrals))
        }
    };
    // A run stopped before its second sample has nothing to plot: its
    // stop is the error to report, not the plot's.
    let plottable = table.stopped.is_none() || table.rows.len() >= 2;
    if let (Some(path), true) = (&args.plot, plottable) {
        progress.report(|| format!("plotting {} rows", table.rows.len()));
        eom_sim::plot::plot(&table, numeric.coordinates(), path)
            .map_err(|e| Failure::input(format!("error[eom::io]: {e}")))?;
    }
    progress.finish();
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

/// A value of the model's `values` or `initial` that is not a finite
/// `f64`, as a diagnostic pointing at it; `None` for a value a flag gave.
fn not_finite_in_model(checked: &eom_lang::Model, e: &SimError) -> Option<Failure> {
    let SimError::NotFinite { of, .. } = e else {
        return None;
    };
    let span = match of {
        ModelValue::Parameter(name) => {
            let id = checked.parameter(name)?;
            checked.values.iter().find(|v| v.parameter == id)?.span
        }
        ModelValue::Initial { coordinate, order } => {
            let id = checked.coordinate(coordinate)?;
            checked
                .initial
                .iter()
                .find(|v| v.coordinate == id && v.derivative == *order)?
                .span
        }
    };
    let diagnostic = Diagnostic::new(ErrorCode::NumberOutOfRange, span, e.to_string()).with_help(
        "an f64 holds magnitudes up to about 1.8e308: give a smaller value, or other units",
    );
    Some(Failure::from(Diagnostics::single(
        &checked.source,
        diagnostic,
    )))
}

/// `name=value` or `name'=value`: the name, its primes and the number.
/// Whether a plot's file name says SVG, the one format plots are written in.
pub(crate) fn is_svg(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
}

pub(crate) fn assignment(s: &str, flag: &str) -> Result<(String, u32, f64), Failure> {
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
    let text = value.trim();
    let value: f64 = text.parse().map_err(|_| bad("not a number"))?;
    if !value.is_finite() {
        return Err(Failure::input(format!(
            "error[eom::usage]: {flag} {s}: `{name}` = {text} is not a finite number\n  help: an f64 holds magnitudes up to about 1.8e308"
        )));
    }
    Ok((base.to_string(), primes, value))
}

/// `eom report`: the page built whole, then written through a temporary
/// file.
pub fn report(model: Option<&Path>, output: &Path) -> Result<u8, Failure> {
    let page = crate::report::report_page(model)?;
    write_output(Some(output), &page)?;
    Ok(0)
}

/// Writes to stdout, or to `path` through a temporary file renamed into
/// place, so that no partial file is ever left.
pub(crate) fn write_output(path: Option<&Path>, text: &str) -> Result<(), Failure> {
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
