//! Measures how the derivation of the chain models of issue 16 grows with
//! the number of links N, and plots it (issue 16, item 2).
//!
//! ```sh
//! cargo run --release -p eom-mech --example chain_growth            # budget 60 s
//! cargo run --release -p eom-mech --example chain_growth -- --budget 20
//! ```
//!
//! For the planar chain of N rods (N speeds), N = 1..=10, and the 3-D
//! chain of N links on ball joints (3N speeds), N = 1, 2, … , it lowers
//! the model (`eom_lang::load`, `eom_mech::lower`) and times
//! `eom_mech::derive_worked` in this process: the best of 3 runs when a
//! run takes under 1 s, one run otherwise. A series stops after the first
//! derivation that takes longer than the budget (`--budget SECONDS`,
//! default 60; that derivation is still awaited and recorded) or that
//! fails. `--planar-max N` and `--spatial-max N` cap the series. The
//! machine being shared, the whole run ends (writing what it measured
//! and why it ended) when its resident memory passes `--max-rss GIB`,
//! by default half the memory available when it starts.
//!
//! Per N it records the expression size of the solved form M(q)·q̈ = f:
//! the number of terms of the numerators and of every denominator factor
//! of M's entries and of f's. And the peak resident memory: `VmHWM` of
//! `/proc/self/status`, reset through `/proc/self/clear_refs` before each
//! N (after `malloc_trim`, so that glibc's free heap does not count) when
//! the kernel lets it, otherwise the process's peak so far; it includes
//! the few MiB the process holds anyway.
//!
//! It prints a table and writes `docs/chain_growth.csv` and
//! `docs/chain_growth.svg` (time and terms against N, log axes), both
//! rewritten after every N so that an interrupted run leaves what it
//! measured. The derivation runs on the system allocator (the command
//! line's mimalloc is not linked here).

#[path = "../../../benches/chain_models.rs"]
mod chain_models;

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use eom_cas::Expr;
use eom_mech::solved::SolvedForm;
use eom_mech::Worked;
use plotters::prelude::*;

/// One chain kind: its name, its generator, how many speeds a link has.
struct Kind {
    name: &'static str,
    /// The legend's words.
    label: &'static str,
    model: fn(usize) -> String,
    speeds_per_link: usize,
    max: Option<usize>,
}

/// One measured N.
struct Row {
    n: usize,
    speeds: usize,
    lower: Duration,
    derive: Duration,
    runs: u32,
    mass_terms: usize,
    forcing_terms: usize,
    vmhwm_kib: Option<u64>,
}

impl Row {
    fn terms(&self) -> usize {
        self.mass_terms + self.forcing_terms
    }
}

/// The rows of one kind, and why the series stopped.
struct Series {
    kind: &'static str,
    label: &'static str,
    rows: Vec<Row>,
    stop: Option<String>,
}

struct Options {
    budget: Duration,
    planar_max: usize,
    spatial_max: Option<usize>,
    /// The resident memory past which the run ends, in KiB.
    max_rss_kib: Option<u64>,
}

fn usage() -> ! {
    eprintln!(
        "usage: chain_growth [--budget SECONDS] [--planar-max N] [--spatial-max N] [--max-rss GIB]\n\
         (defaults: budget 60 s, planar N ≤ 10, spatial N until the budget,\n\
         max-rss half the memory available at the start)"
    );
    std::process::exit(2);
}

fn options() -> Options {
    let mut o = Options {
        budget: Duration::from_secs(60),
        planar_max: 10,
        spatial_max: None,
        max_rss_kib: available_kib().map(|k| k / 2),
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().unwrap_or_else(|| usage());
        let positive = |v: &str| -> f64 {
            match v.parse::<f64>() {
                Ok(s) if s > 0.0 && s.is_finite() => s,
                _ => usage(),
            }
        };
        match flag.as_str() {
            "--budget" => o.budget = Duration::from_secs_f64(positive(&value)),
            "--planar-max" => o.planar_max = value.parse().unwrap_or_else(|_| usage()),
            "--spatial-max" => o.spatial_max = Some(value.parse().unwrap_or_else(|_| usage())),
            "--max-rss" => o.max_rss_kib = Some((positive(&value) * 1024.0 * 1024.0) as u64),
            _ => usage(),
        }
    }
    o
}

/// What has been measured, and the derivation under way (kind, N, since
/// when): shared with the memory watchdog.
struct State {
    all: Vec<Series>,
    current: Option<(&'static str, usize, Instant)>,
}

static STATE: Mutex<State> = Mutex::new(State {
    all: Vec::new(),
    current: None,
});

fn state() -> MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

fn main() {
    let o = options();
    let docs = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs"));
    let docs = docs.canonicalize().unwrap_or_else(|_| docs.to_path_buf());
    let kinds = [
        Kind {
            name: "planar",
            label: "planar (N rods, N speeds)",
            model: chain_models::planar,
            speeds_per_link: 1,
            max: Some(o.planar_max),
        },
        Kind {
            name: "spatial",
            label: "spatial (N ball joints, 3N speeds)",
            model: chain_models::spatial,
            speeds_per_link: 3,
            max: o.spatial_max,
        },
    ];
    let reset = reset_peak();
    let peak = if reset {
        "peak RSS of each N (reset before it)"
    } else {
        "peak RSS of the process so far"
    };
    println!(
        "chain growth: release build, {}; budget {} per derivation; VmHWM = {peak}",
        machine(),
        human(o.budget)
    );
    if let Some(limit) = o.max_rss_kib {
        watch_memory(limit, docs.clone(), o.budget);
        println!("the run ends if its resident memory passes {}", mib(limit));
    }
    println!(
        "{:<8} {:>3} {:>6} {:>10} {:>12} {:>5} {:>10} {:>10} {:>10} {:>11}",
        "kind", "N", "speeds", "lower", "derive", "runs", "M terms", "f terms", "terms", "VmHWM"
    );
    for kind in &kinds {
        state().all.push(Series {
            kind: kind.name,
            label: kind.label,
            rows: Vec::new(),
            stop: None,
        });
        let mut n = 1;
        loop {
            if kind.max.is_some_and(|max| n > max) {
                break;
            }
            state().current = Some((kind.name, n, Instant::now()));
            let measured = measure(kind, n, reset);
            let mut st = state();
            st.current = None;
            let series = st.all.last_mut().expect("pushed above");
            let go_on = match measured {
                Ok(row) => {
                    println!(
                        "{:<8} {:>3} {:>6} {:>10} {:>12} {:>5} {:>10} {:>10} {:>10} {:>11}",
                        kind.name,
                        row.n,
                        row.speeds,
                        human(row.lower),
                        human(row.derive),
                        row.runs,
                        row.mass_terms,
                        row.forcing_terms,
                        row.terms(),
                        row.vmhwm_kib.map_or("?".to_string(), mib),
                    );
                    let over = row.derive > o.budget;
                    if over {
                        series.stop = Some(format!(
                            "stopped after N = {n}: its derivation took {} > the budget of {}",
                            human(row.derive),
                            human(o.budget)
                        ));
                    }
                    series.rows.push(row);
                    !over
                }
                Err(why) => {
                    series.stop = Some(format!("stopped at N = {n}: {why}"));
                    false
                }
            };
            write_outputs(&docs, &st.all, o.budget);
            if !go_on {
                break;
            }
            n += 1;
        }
        if let Some(stop) = &state().all.last().expect("pushed above").stop {
            println!("{:<8} {stop}", kind.name);
        }
    }
    println!(
        "wrote {} and {}",
        docs.join("chain_growth.csv").display(),
        docs.join("chain_growth.svg").display()
    );
}

/// Ends the run, after writing what it measured and why it ended, when
/// its resident memory passes `limit_kib`: the machine is shared, and a
/// derivation cannot be stopped halfway.
fn watch_memory(limit_kib: u64, docs: PathBuf, budget: Duration) {
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_millis(250));
        let Some(rss) = status_kib("VmRSS:") else {
            continue;
        };
        if rss <= limit_kib {
            continue;
        }
        let mut st = state();
        let why = match st.current {
            Some((_, n, since)) => format!(
                "ended at N = {n}: its derivation passed {} of resident memory after {}",
                mib(limit_kib),
                human(since.elapsed())
            ),
            None => format!("ended: resident memory passed {}", mib(limit_kib)),
        };
        let kind = st.current.map(|c| c.0);
        if let Some(series) = st.all.iter_mut().find(|s| Some(s.kind) == kind) {
            series.stop = Some(why.clone());
        }
        write_outputs(&docs, &st.all, budget);
        println!("{:<8} {why}", kind.unwrap_or(""));
        println!(
            "wrote {} and {}",
            docs.join("chain_growth.csv").display(),
            docs.join("chain_growth.svg").display()
        );
        std::process::exit(3);
    });
}

/// Lowers and derives the chain of `n` links of `kind`.
fn measure(kind: &Kind, n: usize, reset: bool) -> Result<Row, String> {
    let text = (kind.model)(n);
    let name = format!("{}{n}.eom", kind.name);
    let t = Instant::now();
    let checked = eom_lang::load(&name, text.as_bytes()).map_err(|e| format!("load: {e}"))?;
    let model = eom_mech::lower(&checked).map_err(|e| format!("lower: {e}"))?;
    let lower = t.elapsed();
    if reset {
        reset_peak();
    }
    let t = Instant::now();
    let worked = eom_mech::derive_worked(&model).map_err(|e| format!("derive: {e}"))?;
    let mut derive = t.elapsed();
    let mut runs = 1;
    if derive < Duration::from_secs(1) {
        for _ in 0..2 {
            let t = Instant::now();
            let again = eom_mech::derive_worked(&model).map_err(|e| format!("derive: {e}"))?;
            derive = derive.min(t.elapsed());
            drop(again);
            runs += 1;
        }
    }
    let solved: &SolvedForm = match &worked {
        Worked::Exam(d) => &d.solved,
        Worked::System(d) => &d.solved,
    };
    let mass_terms = solved.mass_matrix.iter().flatten().map(terms).sum();
    let forcing_terms = solved.forcing.iter().map(terms).sum();
    let speeds = solved.forcing.len();
    debug_assert_eq!(speeds, kind.speeds_per_link * n);
    let vmhwm_kib = vmhwm_kib();
    Ok(Row {
        n,
        speeds,
        lower,
        derive,
        runs,
        mass_terms,
        forcing_terms,
        vmhwm_kib,
    })
}

/// The terms of an expression: its numerator's and every denominator
/// factor's.
fn terms(e: &Expr) -> usize {
    e.numerator().terms().len()
        + e.denominator()
            .iter()
            .map(|(p, _)| p.terms().len())
            .sum::<usize>()
}

/// Hands the heap the last N freed back to the kernel (glibc keeps it
/// otherwise, and the peak of the next N would start from it), then
/// resets the kernel's peak-RSS counter of this process (Linux ≥ 4.0);
/// whether it could.
fn reset_peak() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn malloc_trim(pad: usize) -> std::ffi::c_int;
        }
        // SAFETY: glibc's malloc_trim only returns free heap pages.
        unsafe {
            malloc_trim(0);
        }
    }
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// `VmHWM` of `/proc/self/status`, in KiB.
fn vmhwm_kib() -> Option<u64> {
    status_kib("VmHWM:")
}

/// A field of `/proc/self/status`, in KiB.
fn status_kib(field: &str) -> Option<u64> {
    kib_field("/proc/self/status", field)
}

/// `MemAvailable` of `/proc/meminfo`, in KiB.
fn available_kib() -> Option<u64> {
    kib_field("/proc/meminfo", "MemAvailable:")
}

fn kib_field(path: &str, field: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn mib(kib: u64) -> String {
    format!("{:.1} MiB", kib as f64 / 1024.0)
}

/// "2-core VM, AMD EPYC" or as much of it as the machine tells.
fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_default();
    let mut s = format!("{cores}-core VM");
    if !cpu.is_empty() {
        s += &format!(" ({cpu})");
    }
    s
}

fn human(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s >= 1.0 {
        format!("{s:.2} s")
    } else if s >= 1e-3 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{:.1} µs", s * 1e6)
    }
}

fn write_outputs(docs: &Path, all: &[Series], budget: Duration) {
    let csv = docs.join("chain_growth.csv");
    if let Err(e) = std::fs::write(&csv, csv_text(all)) {
        eprintln!("{}: {e}", csv.display());
    }
    let svg = docs.join("chain_growth.svg");
    match svg_text(all, budget) {
        Ok(text) => {
            if let Err(e) = std::fs::write(&svg, text) {
                eprintln!("{}: {e}", svg.display());
            }
        }
        Err(e) => eprintln!("{}: {e}", svg.display()),
    }
}

fn csv_text(all: &[Series]) -> String {
    let mut s = String::from(
        "kind,n,speeds,lower_s,derive_s,runs,mass_matrix_terms,forcing_terms,terms,vmhwm_kib\n",
    );
    for series in all {
        for r in &series.rows {
            s += &format!(
                "{},{},{},{:.6},{:.6},{},{},{},{},{}\n",
                series.kind,
                r.n,
                r.speeds,
                r.lower.as_secs_f64(),
                r.derive.as_secs_f64(),
                r.runs,
                r.mass_terms,
                r.forcing_terms,
                r.terms(),
                r.vmhwm_kib.map_or(String::new(), |k| k.to_string()),
            );
        }
    }
    s
}

const COLORS: [RGBColor; 2] = [BLUE, RED];

/// Time and terms against N, one line per kind, log axes.
fn svg_text(all: &[Series], budget: Duration) -> Result<String, Box<dyn std::error::Error>> {
    let max_n = all
        .iter()
        .flat_map(|s| s.rows.iter().map(|r| r.n))
        .max()
        .unwrap_or(1);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1100, 490)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!(
                "Chain models: derivation growth with N (release build, {})",
                machine()
            ),
            ("sans-serif", 18),
        )?;
        let (body, foot) = root.split_vertically(410);
        let panels = body.split_evenly((1, 2));
        let seconds = |r: &Row| r.derive.as_secs_f64();
        let terms = |r: &Row| r.terms() as f64;
        panel(
            &panels[0],
            all,
            max_n,
            "derive_worked time per N (best of 3 under 1 s)",
            "time [s]",
            &seconds,
        )?;
        panel(
            &panels[1],
            all,
            max_n,
            "terms of the solved form's M and f",
            "terms",
            &terms,
        )?;
        let mut notes = vec![format!(
            "Budget {} per derivation; M(q) q'' = f(q, q'), terms of numerators and denominator factors.",
            human(budget)
        )];
        for s in all {
            if let Some(stop) = &s.stop {
                notes.push(format!("{}: {stop}.", s.kind));
            }
        }
        for (i, note) in notes.into_iter().enumerate() {
            foot.draw(&Text::new(
                note,
                (10, 4 + 16 * i as i32),
                ("sans-serif", 13),
            ))?;
        }
        root.present()?;
    }
    Ok(out)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn panel(
    area: &Area<'_>,
    all: &[Series],
    max_n: usize,
    caption: &str,
    y_desc: &str,
    value: &dyn Fn(&Row) -> f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let values = all.iter().flat_map(|s| s.rows.iter().map(value));
    let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo.is_finite() && lo > 0.0 {
        (lo / 2.0, hi * 2.0)
    } else {
        (1e-6, 1.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0..max_n as i32 + 1, (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("N (links)")
        .y_desc(y_desc)
        .x_labels(max_n + 2)
        .x_label_formatter(&|n| {
            if *n >= 1 && *n <= max_n as i32 {
                n.to_string()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for (i, series) in all.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points: Vec<(i32, f64)> = series.rows.iter().map(|r| (r.n as i32, value(r))).collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color))?
            .label(series.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        chart.draw_series(
            points
                .into_iter()
                .map(|p| Circle::new(p, 3, color.filled())),
        )?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
