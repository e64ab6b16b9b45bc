//! `eom`: derive, check, simulate and report the equations of motion of a rigid
//! body described in a `.eom` model file. Without a model path every
//! command uses the exam's heavy symmetric top, embedded in the binary.
//!
//! Exit codes: 0 success; 1 a check failed or the simulation could not go
//! on; 2 bad input or bad usage. Errors go to stderr; stdout holds nothing
//! partial (every output is built whole before it is written).

mod commands;
mod pipeline;
mod report;
mod stability;

use std::path::PathBuf;
use std::process::ExitCode;

// A derivation makes and drops hundreds of thousands of small polynomials
// (the system allocator's malloc and free were a fifth of its
// instructions): with mimalloc the heavy top derives 11 % faster
// in-process and `eom derive` runs 6 % faster as a process. Without
// transparent huge pages (the workspace enables `no_thp`): zeroing a 2 MiB
// page on first touch cost a short `eom check` 0.4 ms.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use clap::{Parser, Subcommand, ValueEnum};

/// Exact equations of motion for rigid bodies, in the notation of a
/// mechanics course.
#[derive(Parser)]
#[command(name = "eom", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The full derivation, in the exam's order: kinematics, kinetics,
    /// actions, equations of motion, first integrals, reactions,
    /// approximations, solved form.
    Derive {
        /// The model file (default: the embedded heavy top).
        model: Option<PathBuf>,
        /// Output format: text for a terminal, latex (a KaTeX-ready
        /// fragment in the exam's notation), json, or rust (the generated
        /// solver module).
        #[arg(long, value_enum, default_value_t = DeriveFormat::Text)]
        format: DeriveFormat,
        /// Only this section: kinematics, kinetics, actions, equations,
        /// integrals, reactions, approximations or solved.
        #[arg(long, value_name = "SECTION")]
        only: Option<String>,
        /// Write every vector resolved on the basis of this frame of the
        /// model (e.g. b, 0, 1) instead of the mixed basis that
        /// differentiation produces, which the exam keeps. Not with
        /// --format rust, whose generated code has no bases.
        #[arg(long, value_name = "FRAME")]
        basis: Option<String>,
        /// Write to this file instead of stdout.
        #[arg(short = 'o', long = "output", value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Parse, type and unit checks, the derivation's own validations, then
    /// every `check` statement: one line per check. Exit 1 if one fails.
    Check {
        /// The model file (default: the embedded heavy top).
        model: Option<PathBuf>,
    },
    /// Integrate the derived equations (adaptive, error-controlled
    /// Dormand–Prince) and print N evenly spaced samples from t = 0 to T.
    Simulate(commands::SimulateArgs),
    /// The eigenvalues of a `linearize` statement's perturbation at the
    /// model's values, or along a sweep of one parameter: the stability
    /// table (CSV or JSON), and with --plot the eigenvalues against the
    /// swept parameter.
    Stability(stability::StabilityArgs),
    /// One self-contained HTML page: the whole worked solution with its
    /// formulas typeset, each step with how it was obtained, the model's
    /// source, and the plots of a simulation of the model's values. It
    /// runs no script and needs no network.
    Report {
        /// The model file (default: the embedded heavy top).
        model: Option<PathBuf>,
        /// The HTML file to write.
        #[arg(short = 'o', long = "output", value_name = "FILE.html")]
        output: PathBuf,
    },
}

/// Formats of `derive`.
#[derive(Clone, Copy, ValueEnum)]
pub enum DeriveFormat {
    /// Unicode text for a terminal.
    Text,
    /// LaTeX in the exam's notation.
    Latex,
    /// Machine-readable JSON.
    Json,
    /// The generated Rust solver module.
    Rust,
}

/// Formats of the simulation table.
#[derive(Clone, Copy, ValueEnum)]
pub enum TableFormat {
    /// Comma-separated values with a header line.
    Csv,
    /// One JSON object.
    Json,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Derive {
            model,
            format,
            only,
            basis,
            output,
        } => commands::derive(
            model.as_deref(),
            format,
            only.as_deref(),
            basis.as_deref(),
            output.as_deref(),
        ),
        Command::Check { model } => commands::check(model.as_deref()),
        Command::Simulate(args) => commands::simulate(args),
        Command::Stability(args) => stability::stability(args),
        Command::Report { model, output } => commands::report(model.as_deref(), &output),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(failure) => {
            eprintln!("{}", failure.message.trim_end());
            ExitCode::from(failure.code)
        }
    }
}
