//! `--plot FILE.svg`: the coordinates against time and, for a body with a
//! fixed point, the path of its axis tip (the mass center) seen from above
//! (projected on the plane normal to gravity, whichever way the model's
//! gravity points), where the top's nutation loops show.

use plotters::prelude::*;

use crate::numeric::TipView;
use crate::table::Table;
use crate::SimError;

const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// Writes the SVG.
pub fn plot(table: &Table, coordinates: &[String], path: &std::path::Path) -> Result<(), SimError> {
    if table.rows.len() < 2 {
        return Err(SimError::Plot("fewer than two samples to plot".into()));
    }
    let svg =
        svg(table, coordinates).map_err(|e| SimError::Plot(format!("{}: {e}", path.display())))?;
    std::fs::write(path, svg).map_err(|e| SimError::Plot(format!("{}: {e}", path.display())))
}

/// The plot of [`plot`] as an SVG document, for a page to inline.
pub fn svg(table: &Table, coordinates: &[String]) -> Result<String, SimError> {
    if table.rows.len() < 2 {
        return Err(SimError::Plot("fewer than two samples to plot".into()));
    }
    let failed = |e: &dyn std::fmt::Display| SimError::Plot(e.to_string());
    let view = table
        .tip_view
        .as_ref()
        .filter(|_| table.tips.len() == table.rows.len());
    let with_tip = view.is_some();
    let width = if with_tip { 1200 } else { 800 };
    let height = 160 * coordinates.len().max(3) as u32;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let (left, right) = if with_tip {
            root.split_horizontally(760)
        } else {
            (root.clone(), root.clone())
        };
        coordinates_against_time(&left, table, coordinates).map_err(|e| failed(&e))?;
        if let Some(view) = view {
            tip_from_above(&right, table, view).map_err(|e| failed(&e))?;
        }
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(out)
}

/// How far each first integral drifts from its initial value over the
/// run, relative to that value (to its scale when it starts at zero): the
/// integrator's error, which the exact derivation says should be zero.
/// `integrals` are the names of the table's last columns.
pub fn drift_svg(table: &Table, integrals: &[String]) -> Result<String, SimError> {
    if table.rows.len() < 2 || integrals.is_empty() {
        return Err(SimError::Plot("nothing to plot".into()));
    }
    let failed = |e: &dyn std::fmt::Display| SimError::Plot(e.to_string());
    let first = table.columns.len() - integrals.len();
    let drifts: Vec<Vec<(f64, f64)>> = (first..table.columns.len())
        .map(|c| {
            let start = table.rows[0][c];
            let scale = table
                .rows
                .iter()
                .map(|r| r[c].abs())
                .fold(start.abs(), f64::max)
                .max(f64::MIN_POSITIVE);
            table
                .rows
                .iter()
                .map(|r| (r[0], (r[c] - start) / scale))
                .collect()
        })
        .collect();
    let (lo, hi) = range(drifts.iter().flatten().map(|p| p.1));
    let t_end = table.rows.last().map(|r| r[0]).unwrap_or(1.0);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1200, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(|e| failed(&e))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc("relative drift")
            // A tick that is zero up to rounding reads 0, not -2.0e-28.
            .y_label_formatter(&|v| {
                if v.abs() < 1e-6 * (hi - lo) {
                    "0".to_string()
                } else {
                    format!("{v:.1e}")
                }
            })
            .draw()
            .map_err(|e| failed(&e))?;
        for (i, (name, points)) in integrals.iter().zip(drifts).enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(points, color))
                .map_err(|e| failed(&e))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| failed(&e))?;
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(out)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if hi - lo < 1e-12 {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

/// One panel per coordinate, stacked: a fast spin angle would otherwise
/// flatten the nutation of the others.
fn coordinates_against_time(
    area: &Area<'_>,
    table: &Table,
    coordinates: &[String],
) -> Result<(), Box<dyn std::error::Error>> {
    let t_end = table.rows.last().map(|r| r[0]).unwrap_or(1.0);
    let panels = area.split_evenly((coordinates.len().max(1), 1));
    for (i, (name, panel)) in coordinates.iter().zip(panels.iter()).enumerate() {
        let (lo, hi) = range(table.rows.iter().map(|r| r[1 + i]));
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .x_label_area_size(if i + 1 == coordinates.len() { 30 } else { 0 })
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        chart
            .configure_mesh()
            .y_desc(name.as_str())
            .x_desc("t [s]")
            .draw()?;
        let color = COLORS[i % COLORS.len()];
        chart.draw_series(LineSeries::new(
            table.rows.iter().map(|r| (r[0], r[1 + i])),
            color,
        ))?;
    }
    Ok(())
}

fn tip_from_above(
    area: &Area<'_>,
    table: &Table,
    view: &TipView,
) -> Result<(), Box<dyn std::error::Error>> {
    let points: Vec<(f64, f64)> = table.tips.iter().map(|p| view.project(p)).collect();
    let (x0, x1) = range(points.iter().map(|p| p.0));
    let (y0, y1) = range(points.iter().map(|p| p.1));
    let half = (x1 - x0).max(y1 - y0) / 2.0;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&view.caption, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)?;
    chart
        .configure_mesh()
        .x_desc(view.labels[0].as_str())
        .y_desc(view.labels[1].as_str())
        .draw()?;
    chart.draw_series(LineSeries::new(points, BLUE))?;
    Ok(())
}
