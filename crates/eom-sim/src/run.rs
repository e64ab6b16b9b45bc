//! Adaptive, error-controlled integration (Dormand–Prince 5(4) from
//! `ode_solvers`) of a [`NumericModel`], sampled at evenly spaced times, and
//! stopped cleanly at a singular configuration: the rows before it are kept,
//! none after, and no row ever holds a NaN.

use std::cell::RefCell;
use std::time::{Duration, Instant};

use ode_solvers::{DVector, Dopri5, System};

use crate::numeric::NumericModel;
use crate::table::{Stop, Table};
use crate::SimError;

/// How to integrate.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The final time T.
    pub t_end: f64,
    /// The number of samples from 0 to T inclusive.
    pub samples: usize,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Report progress on stderr when the run takes longer than a second.
    pub progress: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            t_end: 1.0,
            samples: 11,
            rtol: 1e-10,
            atol: 1e-12,
            progress: false,
        }
    }
}

struct Equations<'a> {
    model: &'a NumericModel,
    /// The first time a singular configuration was met, and why (owned by
    /// the caller: the stepper owns the system and does not give it back).
    singular: &'a RefCell<Option<(f64, String)>>,
    started: Instant,
    last_report: RefCell<Instant>,
    t_end: f64,
    progress: bool,
}

impl System<f64, DVector<f64>> for Equations<'_> {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let n = self.model.dimension();
        let state = y.as_slice();
        match self.model.accelerations(t, state) {
            Ok(a) => {
                for i in 0..n {
                    dy[i] = state[n + i];
                    dy[n + i] = a[i];
                }
            }
            Err(s) => {
                // Keep the integrator finite; the step is discarded by solout.
                for i in 0..2 * n {
                    dy[i] = 0.0;
                }
                let mut first = self.singular.borrow_mut();
                if first.as_ref().is_none_or(|(t0, _)| t < *t0) {
                    *first = Some((t, s.reason));
                }
            }
        }
    }

    fn solout(&mut self, t: f64, _y: &DVector<f64>, _dy: &DVector<f64>) -> bool {
        if self.progress && self.started.elapsed() > Duration::from_secs(1) {
            let mut last = self.last_report.borrow_mut();
            if last.elapsed() > Duration::from_millis(500) {
                eprint!(
                    "\rsimulating: t = {t:.3} of {:.3} ({:.0} %)",
                    self.t_end,
                    100.0 * t / self.t_end
                );
                *last = Instant::now();
            }
        }
        self.singular.borrow().is_some()
    }
}

/// Integrates from the model's initial state and samples the table.
pub fn simulate(model: &NumericModel, options: &RunOptions) -> Result<Table, SimError> {
    if options.samples < 2 || options.t_end <= 0.0 || !options.t_end.is_finite() {
        return Err(SimError::BadOptions(
            "--t-end must be positive and --samples at least 2".into(),
        ));
    }
    let y0 = DVector::from_vec(model.initial_state());
    let mut table = Table::new(model);
    if let Err(s) = model.accelerations(0.0, y0.as_slice()) {
        table.stopped = Some(Stop {
            time: 0.0,
            reason: format!("the mass matrix is singular at the start: {}", s.reason),
        });
        return Ok(table);
    }
    let dt = options.t_end / (options.samples - 1) as f64;
    let singular_at = RefCell::new(None);
    let started = Instant::now();
    let equations = Equations {
        model,
        singular: &singular_at,
        started,
        last_report: RefCell::new(Instant::now()),
        t_end: options.t_end,
        progress: options.progress,
    };
    // The dense output at exactly the final time is unreliable in
    // ode_solvers 0.6 (the last point can come from a stale step), so the
    // run goes half a sample further and the samples past T are dropped.
    let beyond = options.t_end + 0.5 * dt;
    let mut stepper = Dopri5::new(equations, 0.0, beyond, dt, y0, options.rtol, options.atol);
    let outcome = stepper.integrate();
    if options.progress && started.elapsed() > Duration::from_secs(1) {
        eprintln!();
    }
    let singular = singular_at
        .borrow()
        .clone()
        .filter(|(t, _)| *t <= options.t_end);
    let limit = singular.as_ref().map(|(t, _)| *t).unwrap_or(f64::INFINITY);
    for (i, (t, y)) in stepper.x_out().iter().zip(stepper.y_out()).enumerate() {
        if *t >= limit || i >= options.samples {
            break;
        }
        // The sample times are i·T/(N − 1); the dense output's own clock
        // only differs from them by rounding.
        let t = if i + 1 == options.samples {
            options.t_end
        } else {
            i as f64 * dt
        };
        let state = y.as_slice();
        match model.accelerations(t, state) {
            Ok(a) => table.push(t, state, &a, model),
            Err(_) => break,
        }
    }
    if let Some((t, reason)) = singular {
        table.stopped = Some(Stop {
            time: t,
            reason: format!("the mass matrix is singular: {reason}"),
        });
    } else if let (Err(e), true) = (outcome, table.rows.len() < options.samples) {
        table.stopped = Some(Stop {
            time: table.rows.last().map(|r| r[0]).unwrap_or(0.0),
            reason: format!("the integrator stopped: {e:?}"),
        });
    }
    Ok(table)
}
