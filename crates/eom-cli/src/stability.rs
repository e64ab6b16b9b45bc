//! `eom stability`: the numeric eigenvalues of one `linearize` statement at
//! the model's values (overridden by `--set`), or along a sweep of one
//! parameter, as the stability table of CLI.md (CSV or JSON), and
//! `--plot`: the eigenvalues against the swept parameter, the values where
//! the verdict changes marked (and printed on stderr).

use std::collections::HashMap;
use std::path::PathBuf;

use eom_cas::Symbol;
use eom_mech::linearize::{spectrum, Linearization, Verdict};
use eom_mech::Worked;
use eom_sim::sweep::{self, SweepRow};
use eom_sim::{NumericModel, Settings};
use serde_json::json;

use crate::commands::{assignment, is_svg, write_output};
use crate::pipeline::{self, Failure};
use crate::TableFormat;

/// The arguments of `eom stability`.
#[derive(clap::Args)]
pub struct StabilityArgs {
    /// The model file (default: the embedded heavy top).
    pub model: Option<PathBuf>,
    /// Which `linearize` statement, from 1 (default: the first).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub linearization: usize,
    /// Parameter values overriding the model's `values`: p=VALUE,...
    #[arg(long, value_name = "p=VALUE,...", value_delimiter = ',')]
    pub set: Vec<String>,
    /// N evenly spaced values of one parameter, FROM and TO included.
    #[arg(long, value_name = "p=FROM:TO:N", allow_hyphen_values = true)]
    pub sweep: Option<String>,
    /// Output format of the table.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    pub format: TableFormat,
    /// Write an SVG of the eigenvalues against the swept parameter.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write to this file instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

fn usage(message: String) -> Failure {
    Failure::input(format!("error[eom::usage]: {message}"))
}

/// A parameter swept: its name and values.
struct Sweep {
    parameter: String,
    values: Vec<f64>,
}

fn parse_sweep(s: &str) -> Result<Sweep, Failure> {
    let bad = |why: &str| {
        usage(format!(
            "--sweep {s}: {why}\n  help: write p=FROM:TO:N, e.g. --sweep w=0:200:101"
        ))
    };
    let (name, range) = s.split_once('=').ok_or_else(|| bad("expected `=`"))?;
    let parts: Vec<&str> = range.split(':').collect();
    let [from, to, n] = parts.as_slice() else {
        return Err(bad("expected FROM:TO:N"));
    };
    let number = |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (from, to) = (
        number(from).ok_or_else(|| bad("FROM is not a number"))?,
        number(to).ok_or_else(|| bad("TO is not a number"))?,
    );
    let n: usize = n.trim().parse().map_err(|_| bad("N is not a count"))?;
    if n < 2 {
        return Err(bad("N must be at least 2"));
    }
    let step = (to - from) / (n - 1) as f64;
    Ok(Sweep {
        parameter: name.trim().to_string(),
        values: (0..n).map(|i| from + step * i as f64).collect(),
    })
}

/// Runs the command.
pub fn stability(args: StabilityArgs) -> Result<u8, Failure> {
    let sweep = args.sweep.as_deref().map(parse_sweep).transpose()?;
    if args.plot.is_some() && sweep.is_none() {
        return Err(usage(
            "--plot draws a sweep: give --sweep p=FROM:TO:N".into(),
        ));
    }
    if let Some(p) = &args.plot {
        if !is_svg(p) {
            return Err(usage(format!(
                "--plot {}: the plot is an SVG file (FILE.svg)",
                p.display()
            )));
        }
    }
    let (_, worked) = pipeline::checked_worked(args.model.as_deref())?;
    let model = worked.model();
    if model.linearizations.is_empty() {
        return Err(usage("the model has no `linearize` statement".into()));
    }
    let k = args.linearization;
    let nominal = k
        .checked_sub(1)
        .and_then(|i| model.linearizations.get(i))
        .ok_or_else(|| {
            usage(format!(
                "--linearization {k}: the model has {} `linearize` statement(s), numbered from 1",
                model.linearizations.len()
            ))
        })?;
    let mut parameters: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    let known = |name: &str| model.parameters.iter().any(|p| p.name == name);
    let mut set = Vec::new();
    for s in &args.set {
        let (name, primes, value) = assignment(s, "--set")?;
        if primes > 0 || !known(&name) {
            return Err(usage(format!(
                "--set {s}: `{name}` is not a parameter of the model"
            )));
        }
        parameters.insert(name.clone(), value);
        set.push((name, value));
    }
    if let Some(sw) = &sweep {
        if !known(&sw.parameter) {
            return Err(usage(format!(
                "--sweep: `{}` is not a parameter of the model",
                sw.parameter
            )));
        }
    }
    let values: Vec<Option<f64>> = match &sweep {
        Some(sw) => sw.values.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    let mut spectrum = match &worked {
        Worked::System(s) if s.solved.constraint.is_some() => {
            Spectrum::Numeric(Box::new(NumericSpectrum::new(s, nominal, &set)?))
        }
        Worked::Exam(d) => Spectrum::Symbolic(Box::new(symbolic(model, &d.linearizations, k)?)),
        Worked::System(s) => Spectrum::Symbolic(Box::new(symbolic(model, &s.linearizations, k)?)),
    };
    let mut rows = Vec::new();
    for value in values {
        if let (Some(v), Some(sw)) = (value, &sweep) {
            parameters.insert(sw.parameter.clone(), v);
        }
        let (eigenvalues, verdict) = spectrum.at(&parameters).map_err(|why| {
            usage(format!(
                "cannot compute the eigenvalues{}: {why}",
                match value {
                    Some(v) => format!(" at {v}"),
                    None => String::new(),
                }
            ))
        })?;
        rows.push(SweepRow {
            value: value.unwrap_or(f64::NAN),
            eigenvalues,
            verdict: verdict.word(),
        });
    }
    let parameter = sweep.as_ref().map(|s| s.parameter.clone());
    let text = match args.format {
        TableFormat::Csv => csv(parameter.as_deref(), &rows),
        TableFormat::Json => json_table(
            &model.title,
            k,
            &spectrum.variables(),
            parameter.as_deref(),
            &rows,
        ),
    };
    if let (Some(path), Some(p)) = (&args.plot, &parameter) {
        let svg = sweep::svg(p, &rows).map_err(|e| usage(e.to_string()))?;
        write_output(Some(path), &svg)?;
        for (lo, hi, before, after) in sweep::changes(&rows) {
            let x = refined_change(&mut spectrum, &mut parameters, p, (lo, hi));
            eprintln!("{p} ≈ {x}: {before} → {after}");
        }
    }
    write_output(args.output.as_deref(), &text)?;
    Ok(0)
}

/// Where the eigenvalues come from: the closed-form A of a linearization,
/// or, when the dependent speeds are kept implicit, the Jacobian of the
/// integrated equations.
enum Spectrum<'l> {
    Symbolic(Box<SymbolicSpectrum<'l>>),
    Numeric(Box<NumericSpectrum>),
}

struct SymbolicSpectrum<'l> {
    linearization: &'l Linearization,
    compiled: sweep::Spectrum<'l>,
    initial: HashMap<Symbol, f64>,
}

fn symbolic<'l>(
    model: &eom_mech::Model,
    linearizations: &'l [Linearization],
    k: usize,
) -> Result<SymbolicSpectrum<'l>, Failure> {
    let linearization = linearizations
        .get(k - 1)
        .ok_or_else(|| usage(format!("--linearization {k}: no such analysis")))?;
    Ok(SymbolicSpectrum {
        linearization,
        // A compiled once, evaluated at each value (a sweep of 1000
        // values walked the exact expressions for a second).
        compiled: sweep::Spectrum::new(linearization),
        initial: model
            .initial
            .iter()
            .map(|(s, v)| (s.clone(), eom_cas::rational_to_f64(v)))
            .collect(),
    })
}

/// The numeric linearization: the model's numbers prepared once, the
/// parameters replaced at each value; the zero roots are those at the
/// model's values (the neighbouring steady motions').
struct NumericSpectrum {
    numeric: NumericModel,
    nominal: eom_mech::model::NominalMotion,
    zero_roots: usize,
    variables: Vec<String>,
}

/// Eigenvalues this small relative to the largest are the zero roots of
/// the neighbouring steady motions, at the model's values.
const ZERO_ROOT: f64 = 1e-7;

impl NumericSpectrum {
    fn new(
        s: &eom_mech::SystemDerivation,
        nominal: &eom_mech::model::NominalMotion,
        set: &[(String, f64)],
    ) -> Result<NumericSpectrum, Failure> {
        let settings = Settings {
            parameters: set.to_vec(),
            initial: Vec::new(),
        };
        let numeric = NumericModel::new(s, &settings).map_err(|e| usage(e.to_string()))?;
        let at_values = numeric
            .perturbation(nominal)
            .map_err(|why| usage(format!("cannot linearize about `{}`: {why}", nominal.label)))?;
        let (roots, _) = spectrum(at_values.first_order, 0).map_err(usage)?;
        let largest = roots.iter().map(|z| z.0.hypot(z.1)).fold(1.0, f64::max);
        let zero_roots = roots
            .iter()
            .filter(|z| z.0.hypot(z.1) <= ZERO_ROOT * largest)
            .count();
        Ok(NumericSpectrum {
            numeric,
            nominal: nominal.clone(),
            zero_roots,
            variables: at_values.variables,
        })
    }
}

impl Spectrum<'_> {
    fn at(
        &mut self,
        parameters: &HashMap<String, f64>,
    ) -> Result<(Vec<(f64, f64)>, Verdict), String> {
        match self {
            Spectrum::Symbolic(s) => s.compiled.at(parameters, &s.initial),
            Spectrum::Numeric(n) => {
                n.numeric.set_parameters(parameters);
                let p = n.numeric.perturbation(&n.nominal)?;
                spectrum(p.first_order, n.zero_roots)
            }
        }
    }

    fn variables(&self) -> Vec<String> {
        match self {
            Spectrum::Symbolic(s) => s
                .linearization
                .variables
                .iter()
                .map(|v| v.to_string())
                .collect(),
            Spectrum::Numeric(n) => n.variables.clone(),
        }
    }
}

/// Where the verdict changes between two swept values: by bisection on
/// the sign of the largest real part of the eigenvalues (the verdict
/// itself allows a band of rounding around zero), to the last digits the
/// values resolve; the middle of the two values when an evaluation fails
/// or the sign does not change (a verdict decided within that band).
fn refined_change(
    spectrum: &mut Spectrum<'_>,
    parameters: &mut HashMap<String, f64>,
    parameter: &str,
    (mut lo, mut hi): (f64, f64),
) -> f64 {
    let mut largest_real_part = |x: f64| {
        parameters.insert(parameter.to_string(), x);
        spectrum
            .at(parameters)
            .ok()
            .map(|(roots, _)| roots.iter().map(|z| z.0).fold(f64::NEG_INFINITY, f64::max))
    };
    let (Some(at_lo), Some(at_hi)) = (largest_real_part(lo), largest_real_part(hi)) else {
        return 0.5 * (lo + hi);
    };
    // Negative, zero (what rounding leaves of a zero part is snapped to
    // zero: a marginal verdict) or positive.
    let side = |m: f64| m.partial_cmp(&0.0);
    if side(at_lo) == side(at_hi) {
        return 0.5 * (lo + hi);
    }
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match largest_real_part(mid) {
            Some(m) if side(m) == side(at_lo) => lo = mid,
            Some(_) => hi = mid,
            None => break,
        }
    }
    0.5 * (lo + hi)
}

fn number(x: f64) -> String {
    format!("{x:.12e}")
}

fn csv(parameter: Option<&str>, rows: &[SweepRow]) -> String {
    let width = rows.iter().map(|r| r.eigenvalues.len()).max().unwrap_or(0);
    let mut header = vec![parameter.unwrap_or("value").to_string(), "verdict".into()];
    for i in 1..=width {
        header.push(format!("re{i}"));
        header.push(format!("im{i}"));
    }
    let mut out = header.join(",") + "\n";
    for r in rows {
        let mut cells = vec![
            if r.value.is_nan() {
                String::new()
            } else {
                number(r.value)
            },
            r.verdict.to_string(),
        ];
        for (re, im) in &r.eigenvalues {
            cells.push(number(*re));
            cells.push(number(*im));
        }
        out += &(cells.join(",") + "\n");
    }
    out
}

fn json_table(
    title: &str,
    k: usize,
    variables: &[String],
    parameter: Option<&str>,
    rows: &[SweepRow],
) -> String {
    let rows: Vec<_> = rows
        .iter()
        .map(|r| {
            json!({
                "value": if r.value.is_nan() { serde_json::Value::Null } else { json!(r.value) },
                "verdict": r.verdict,
                "eigenvalues": r.eigenvalues.iter().map(|(re, im)| json!([re, im])).collect::<Vec<_>>(),
            })
        })
        .collect();
    let doc = json!({
        "model": title,
        "linearization": k,
        "variables": variables,
        "parameter": parameter,
        "rows": rows,
    });
    serde_json::to_string_pretty(&doc).expect("JSON of numbers and strings") + "\n"
}
