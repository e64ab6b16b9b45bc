//! `eom stability --sweep p=FROM:TO:N --plot FILE.svg`: the real (blue) and
//! imaginary (red) parts of every eigenvalue against the swept parameter (the
//! picture of a bicycle's weave and capsize speeds), with the values where
//! the verdict changes marked; and [`Spectrum`], the eigenvalues of a
//! linearization at many parameter values, through its A compiled once
//! into a tape (eom-tape's `linearization_tape`).

use std::collections::HashMap;

use eom_cas::Symbol;
use eom_mech::linearize::{Linearization, Verdict};
use eom_tape::LinearizationTape;
use plotters::prelude::*;

use crate::SimError;

/// A linearization's eigenvalues and verdict at any parameter values: A
/// and the nominal's conditions compiled once, evaluated per value, then
/// `Linearization::check_conditions` and `Linearization::spectrum`, so
/// each value means what `Linearization::eigenvalues_at` says of it
/// (which walks the exact expressions at every call: 0.97 ms a value for
/// the sleeping top, against microseconds here).
pub struct Spectrum<'a> {
    linearization: &'a Linearization,
    tape: LinearizationTape,
    scratch: Vec<f64>,
    inputs: Vec<f64>,
}

impl<'a> Spectrum<'a> {
    /// Compiles `l`.
    pub fn new(l: &'a Linearization) -> Spectrum<'a> {
        let tape = eom_tape::linearization_tape(l);
        Spectrum {
            linearization: l,
            inputs: vec![0.0; tape.symbols.len()],
            tape,
            scratch: Vec::new(),
        }
    }

    /// The eigenvalues (the zero roots left out, sorted by real then
    /// imaginary part) and the verdict with these parameters and initial
    /// values (keyed as `Linearization::eigenvalues_at` takes them); `Err`
    /// names a value missing, a condition the values fail, or an
    /// iteration that did not converge.
    pub fn at(
        &mut self,
        parameters: &HashMap<String, f64>,
        initial: &HashMap<Symbol, f64>,
    ) -> Result<(Vec<(f64, f64)>, Verdict), String> {
        for (slot, s) in self.inputs.iter_mut().zip(&self.tape.symbols) {
            let value = match s {
                Symbol::Param(p) => parameters.get(&**p).copied(),
                // The model's initial values are keyed by the coordinate.
                Symbol::Initial { name, order } => {
                    initial.get(&Symbol::coord(name, *order)).copied()
                }
                _ => None,
            };
            *slot = value.ok_or_else(|| format!("no value for `{s}`"))?;
        }
        let (a, conditions) = self.tape.evaluate(&self.inputs, &mut self.scratch);
        self.linearization.check_conditions(&conditions)?;
        let n = self.tape.order;
        self.linearization
            .spectrum(nalgebra::DMatrix::from_row_slice(n, n, &a))
    }
}

/// One value of the swept parameter: the eigenvalues (re, im) and the
/// verdict's word.
pub struct SweepRow {
    /// The parameter's value.
    pub value: f64,
    /// The eigenvalues, sorted.
    pub eigenvalues: Vec<(f64, f64)>,
    /// `stable`, `marginal` or `unstable`.
    pub verdict: &'static str,
}

/// The consecutive rows' values between which the verdict changes, with
/// the verdicts before and after.
pub fn changes(rows: &[SweepRow]) -> Vec<(f64, f64, &'static str, &'static str)> {
    rows.windows(2)
        .filter(|w| w[0].verdict != w[1].verdict)
        .map(|w| (w[0].value, w[1].value, w[0].verdict, w[1].verdict))
        .collect()
}

/// The SVG: real parts (blue dots) and imaginary parts (red circles)
/// against the parameter, a vertical line where the verdict changes.
pub fn svg(parameter: &str, rows: &[SweepRow]) -> Result<String, SimError> {
    if rows.len() < 2 {
        return Err(SimError::Plot("a sweep of fewer than two values".into()));
    }
    let failed = |e: &dyn std::fmt::Display| SimError::Plot(e.to_string());
    let (x0, x1) = (rows[0].value, rows[rows.len() - 1].value);
    let parts = rows
        .iter()
        .flat_map(|r| r.eigenvalues.iter().flat_map(|z| [z.0, z.1]));
    let (lo, hi) = parts.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = ((hi - lo) * 0.05).max(1e-9);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "eigenvalues: real parts (blue dots), imaginary parts (red circles)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0.min(x1)..x0.max(x1), (lo - pad)..(hi + pad))
            .map_err(|e| failed(&e))?;
        chart
            .configure_mesh()
            .x_desc(parameter)
            .y_desc("eigenvalue (1/s)")
            .draw()
            .map_err(|e| failed(&e))?;
        let count = rows.iter().map(|r| r.eigenvalues.len()).max().unwrap_or(0);
        for k in 0..count {
            let points = |part: fn(&(f64, f64)) -> f64| -> Vec<(f64, f64)> {
                rows.iter()
                    .filter_map(|r| r.eigenvalues.get(k).map(|z| (r.value, part(z))))
                    .collect()
            };
            chart
                .draw_series(
                    points(|z| z.0)
                        .into_iter()
                        .map(|p| Circle::new(p, 2, BLUE.filled())),
                )
                .map_err(|e| failed(&e))?;
            chart
                .draw_series(points(|z| z.1).into_iter().map(|p| Circle::new(p, 1, RED)))
                .map_err(|e| failed(&e))?;
        }
        for (before, after, _, _) in changes(rows) {
            let x = 0.5 * (before + after);
            chart
                .draw_series(LineSeries::new(
                    [(x, lo - pad), (x, hi + pad)],
                    BLACK.stroke_width(1),
                ))
                .map_err(|e| failed(&e))?;
        }
        chart
            .draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.4)))
            .map_err(|e| failed(&e))?;
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(out)
}
