//! `eom report`: the worked solution as one self-contained HTML page
//! ([`report_page`]; `commands::report` writes it).
//!
//! This command gathers what the page shows (the derivation, the model's
//! text, a simulation of the model's values and its plots) and hands it to
//! eom-emit's HTML printer with the in-process KaTeX as its typesetter. The
//! page is built whole in memory and written through a temporary file, so
//! a model with errors (exit 2, the diagnostics of `eom derive`) leaves no
//! file, not even a partial one.

use std::path::Path;

use eom_emit::html::{self, Placement, Plot, Report, Simulation, Typesetter};
use eom_mech::Worked;
use eom_sim::{RunOptions, Settings, Solution};

use crate::pipeline::{self, Failure};

/// The simulation the page plots: the model's values and initial state
/// over the command line's default span, sampled finely enough to draw
/// the nutation of a top.
const T_END: f64 = 1.0;
const SAMPLES: usize = 201;

/// The in-process KaTeX: HTML for the eye and MathML for screen readers.
struct Katex;

impl Typesetter for Katex {
    fn typeset(&self, formulas: &[(&str, Placement)]) -> Vec<Result<String, String>> {
        let asked: Vec<(&str, eom_katex::Layout)> = formulas
            .iter()
            .map(|&(f, p)| {
                let layout = match p {
                    Placement::Inline => eom_katex::Layout::Inline,
                    Placement::Display => eom_katex::Layout::Display,
                };
                (f, layout)
            })
            .collect();
        eom_katex::render_all(
            &asked,
            eom_katex::Markup::HtmlAndMathml,
            eom_emit::KATEX_COMPATIBILITY_MACROS,
        )
        .into_iter()
        .map(|r| r.map_err(|e| e.reason))
        .collect()
    }

    fn stylesheet(&self) -> &str {
        eom_katex::stylesheet()
    }
}

/// The page of the model at `model` (the embedded heavy top without one).
pub fn report_page(model: Option<&Path>) -> Result<String, Failure> {
    // The helper threads load their KaTeX while this one derives.
    eom_katex::warm_up();
    let (checked, worked) = pipeline::checked_worked(model)?;
    let source_name = checked.source.name().to_string();
    let simulation = simulation(&worked);
    let report = Report {
        source_name: &source_name,
        source: checked.source.text(),
        simulation,
        // A model's `linearize` analyses are section 9 of the outline and
        // print with it. Their sweeps are not drawn: what to sweep and over
        // which range is `eom stability --sweep p=FROM:TO:N`'s to say, and
        // a model states neither; once it can, each sweep's plot
        // (`eom_sim::sweep::svg`) goes here.
        stability: &[],
    };
    let page = match &worked {
        Worked::Exam(d) => html::html_report(d, &report, &Katex),
        Worked::System(s) => html::html_system_report(s, &report, &Katex),
    };
    page.map_err(|e| Failure {
        message: format!("error[eom::report]: {e}"),
        code: 1,
    })
}

fn simulation(worked: &Worked) -> Simulation {
    let d: &dyn Solution = match worked {
        Worked::Exam(d) => &**d,
        Worked::System(s) => &**s,
    };
    let numeric = match eom_sim::NumericModel::new(d, &Settings::default()) {
        Ok(n) => n,
        Err(e) => return Simulation::NotRun(format!("Not simulated: {e}.")),
    };
    let options = RunOptions {
        t_end: T_END,
        samples: SAMPLES,
        rtol: 1e-10,
        atol: 1e-12,
        progress: false,
    };
    let table = match eom_sim::simulate(&numeric, &options) {
        Ok(t) => t,
        Err(e) => return Simulation::NotRun(format!("Not simulated: {e}.")),
    };
    let mut plots = Vec::new();
    let with_tip = table.tip_view.is_some() && table.tips.len() == table.rows.len();
    if let Ok(svg) = eom_sim::plot::svg(&table, numeric.coordinates()) {
        plots.push(Plot {
            caption: if with_tip {
                "Each coordinate against time, and the path of the axis tip (the mass center) seen from above.".into()
            } else {
                "Each coordinate against time.".into()
            },
            svg,
        });
    }
    let integrals: Vec<String> = (1..=d.integrals().len()).map(|i| format!("I{i}")).collect();
    if let Ok(svg) = eom_sim::plot::drift_svg(&table, &integrals) {
        plots.push(Plot {
            caption: format!(
                "Drift of the first integrals {} (the columns of `eom simulate`), relative to their size: \
                 exactly constant on the motion, they measure the integrator's error.",
                integrals.join(", ")
            ),
            svg,
        });
    }
    Simulation::Ran {
        settings: format!(
            "The model's values and initial state, integrated from t = 0 to {T_END} s \
             (adaptive Dormand–Prince, relative tolerance 1e-10), {SAMPLES} samples, as \
             `eom simulate --t-end {T_END} --samples {SAMPLES}` prints them."
        ),
        plots,
        stopped: table
            .stopped
            .as_ref()
            .map(|s| format!("The run stopped at t = {}: {}.", s.time, s.reason)),
    }
}
