//! The simulation table: columns `t`, each coordinate, each rate (`psi'`),
//! each acceleration (`psi''`), each unknown, each first integral (`I1`,
//! `I2`, …), one row per sample; printed as CSV or JSON. With chosen
//! speeds the speeds (`w1`) and their derivatives (`w1'`) come before the
//! coordinates' rates; each holonomic constraint adds its residual
//! (`c1`, …) last ([`NumericModel::columns`]).

use crate::numeric::{NumericModel, TipView};
use crate::progress::Progress;

/// Why a run stopped before its end.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// When.
    pub time: f64,
    /// Why, in words.
    pub reason: String,
}

/// The sampled run.
#[derive(Clone, Debug)]
pub struct Table {
    /// The column names.
    pub columns: Vec<String>,
    /// The rows, one per sample, each as long as `columns`.
    pub rows: Vec<Vec<f64>>,
    /// `None`, or why the run could not go on.
    pub stopped: Option<Stop>,
    /// The mass center's (x, y, z) per row, when it is measured from a
    /// fixed point (for the plot of the axis tip).
    pub tips: Vec<[f64; 3]>,
    /// The plane the plot projects the tips on (normal to gravity), when
    /// there are tips.
    pub tip_view: Option<TipView>,
}

impl Table {
    /// An empty table with the model's columns.
    pub fn new(model: &NumericModel) -> Table {
        Table {
            columns: columns(model),
            rows: Vec::new(),
            stopped: None,
            tips: Vec::new(),
            tip_view: model.tip_view(),
        }
    }

    /// Appends the sample at `t`.
    pub fn push(&mut self, t: f64, state: &[f64], accelerations: &[f64], model: &NumericModel) {
        let mut row = vec![t];
        row.extend(model.sample(t, state, accelerations));
        if row.iter().all(|x| x.is_finite()) {
            self.rows.push(row);
            if let Some(tip) = model.tip(t, state) {
                self.tips.push(tip);
            }
        }
    }

    /// The CSV text: a header line, then one line per row.
    pub fn csv(&self) -> String {
        self.csv_reporting(&mut Progress::new(false))
    }

    /// [`Table::csv`], reporting the rows written on `progress` (a large
    /// table takes seconds to format).
    pub fn csv_reporting(&self, progress: &mut Progress) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        // Written in place: a string per cell made formatting a large table
        // twice as slow.
        for (k, row) in self.rows.iter().enumerate() {
            progress.report(|| format!("writing: row {} of {}", k + 1, self.rows.len()));
            for (i, x) in row.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_number(&mut out, *x);
            }
            out.push('\n');
        }
        out
    }

    /// The JSON object of CLI.md: `model`, `columns`, `rows`, `integrals`,
    /// `stopped`.
    pub fn json(&self, title: &str, integrals: &[(String, String)]) -> serde_json::Value {
        serde_json::json!({
            "model": title,
            "columns": self.columns,
            "rows": self.rows,
            "integrals": integrals
                .iter()
                .map(|(name, expression)| serde_json::json!({"name": name, "expression": expression}))
                .collect::<Vec<_>>(),
            "stopped": self.stopped.as_ref().map(|s| serde_json::json!({"time": s.time, "reason": s.reason})),
        })
    }
}

/// A number with 15 significant digits (the CLI promises at least 12).
pub fn number(x: f64) -> String {
    let mut out = String::new();
    write_number(&mut out, x);
    out
}

/// [`number`], appended to `out`.
fn write_number(out: &mut String, x: f64) {
    use std::fmt::Write;
    if x == 0.0 {
        out.push('0');
    } else {
        write!(out, "{x:.14e}").expect("writing to a String cannot fail");
    }
}

fn columns(model: &NumericModel) -> Vec<String> {
    let mut out = vec!["t".to_string()];
    out.extend(model.columns());
    out
}
