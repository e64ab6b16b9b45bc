//! `eom stability --sweep p=FROM:TO:N --plot FILE.svg`: the real (blue) and
//! imaginary (red) parts of every eigenvalue against the swept parameter (the
//! picture of a bicycle's weave and capsize speeds), with the values where
//! the verdict changes marked.

use plotters::prelude::*;

use crate::SimError;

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

/// The values between consecutive rows where the verdict changes (the
/// midpoint of the two rows).
pub fn changes(rows: &[SweepRow]) -> Vec<(f64, &'static str, &'static str)> {
    rows.windows(2)
        .filter(|w| w[0].verdict != w[1].verdict)
        .map(|w| ((w[0].value + w[1].value) / 2.0, w[0].verdict, w[1].verdict))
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
        for (x, _, _) in changes(rows) {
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
