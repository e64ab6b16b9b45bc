//! Adaptive, error-controlled integration (Dormand–Prince 5(4) from
//! `ode_solvers`) of a [`NumericModel`], sampled at evenly spaced times, and
//! stopped cleanly at a singular configuration: the rows before it are kept,
//! none after, and no row ever holds a NaN. Parameter values that make the
//! mass matrix singular whatever the state stop the run at once; an
//! integrator that cannot go on (step limit, step size underflow,
//! stiffness) is an error in words, with no table.

use std::cell::RefCell;

use ode_solvers::dop_shared::IntegrationError;
use ode_solvers::{DVector, Dopri5, System};

use crate::numeric::NumericModel;
use crate::progress::Progress;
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

/// The most numbers a table may hold (samples × columns): 20 million
/// numbers take 160 MB, their CSV text about 450 MB more, and the
/// integrator keeps every sampled state besides.
pub const MAX_TABLE_NUMBERS: usize = 20_000_000;

impl RunOptions {
    /// Checks the options that do not depend on the model: each message
    /// names the one option at fault.
    pub fn check(&self) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::BadOptions(m));
        if !self.t_end.is_finite() {
            return bad(format!(
                "--t-end must be a finite number, not {}",
                self.t_end
            ));
        }
        if self.t_end <= 0.0 {
            return bad(format!(
                "--t-end must be positive, not {}",
                short(self.t_end)
            ));
        }
        if self.samples < 2 {
            return bad(format!(
                "--samples must be at least 2 (t = 0 and t = T), not {}",
                self.samples
            ));
        }
        for (flag, value) in [("--rtol", self.rtol), ("--atol", self.atol)] {
            if !(value > 0.0 && value.is_finite()) {
                return bad(format!(
                    "{flag} must be positive and finite, not {}",
                    short(value)
                ));
            }
        }
        Ok(())
    }

    /// Checks that a table of `columns` columns fits in memory
    /// ([`MAX_TABLE_NUMBERS`]).
    pub fn check_size(&self, columns: usize) -> Result<(), SimError> {
        let columns = columns.max(1);
        if self.samples.saturating_mul(columns) <= MAX_TABLE_NUMBERS {
            return Ok(());
        }
        Err(SimError::BadOptions(format!(
            "--samples {} is too many: a table of {columns} columns holds at most {} samples ({MAX_TABLE_NUMBERS} numbers) to fit comfortably in memory",
            self.samples,
            MAX_TABLE_NUMBERS / columns
        )))
    }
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
    progress: &'a RefCell<Progress>,
    t_end: f64,
    /// Whether a holonomic constraint's residual passed [`DRIFT_LIMIT`] at
    /// the end of a step (then the stepper stops, for the state to be put
    /// back on the constraints).
    drifted: &'a RefCell<bool>,
    /// Whether to watch the holonomic residuals.
    watch_drift: bool,
}

/// A holonomic constraint's residual past which a run puts its state back
/// on the constraints: below CLI.md's 1e-9, and seldom reached (the
/// velocity constraints hold exactly; the coordinates drift only by the
/// integrator's error, 4e-10 over a four-bar's 60 s at rtol 1e-10).
const DRIFT_LIMIT: f64 = 2e-10;

impl System<f64, DVector<f64>> for Equations<'_> {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        match derivative(self.model, t, y.as_slice(), dy.as_mut_slice()) {
            Ok(()) => {}
            Err(reason) => {
                // Keep the integrator finite; the step is discarded by solout.
                dy.fill(0.0);
                let mut first = self.singular.borrow_mut();
                if !matches!(&*first, Some((t0, _)) if t >= *t0) {
                    *first = Some((t, reason));
                }
            }
        }
    }

    fn solout(&mut self, t: f64, y: &DVector<f64>, _dy: &DVector<f64>) -> bool {
        if self.watch_drift
            && self
                .model
                .holonomic_residuals(t, y.as_slice())
                .iter()
                .any(|c| c.abs() > DRIFT_LIMIT)
        {
            *self.drifted.borrow_mut() = true;
            return true;
        }
        self.progress.borrow_mut().report(|| {
            format!(
                "simulating: t = {} of {} ({:.0} %)",
                short(t),
                short(self.t_end),
                100.0 * t / self.t_end
            )
        });
        self.singular.borrow().is_some()
    }
}

/// Integrates from the model's initial state and samples the table.
///
/// A singular mass matrix stops the run: the table holds the rows before
/// it and says why in [`Table::stopped`]. Options out of range, a table too
/// large for memory and an integrator that cannot go on are errors.
pub fn simulate(model: &NumericModel, options: &RunOptions) -> Result<Table, SimError> {
    options.check()?;
    let mut table = Table::new(model);
    options.check_size(table.columns.len())?;
    let y0 = model.initial_state();
    if let Err(reason) = accelerations_or_why(model, 0.0, &y0, true, " at the start") {
        table.stopped = Some(Stop { time: 0.0, reason });
        return Ok(table);
    }
    let dt = options.t_end / (options.samples - 1) as f64;
    let sample_time = |i: usize| {
        // The sample times are i·T/(N − 1); the dense output's own clock
        // only differs from them by rounding.
        if i + 1 == options.samples {
            options.t_end
        } else {
            i as f64 * dt
        }
    };
    let singular_at = RefCell::new(None);
    let progress = RefCell::new(Progress::new(options.progress));
    let drifted = RefCell::new(false);
    let equations = |watch_drift: bool| Equations {
        model,
        singular: &singular_at,
        progress: &progress,
        t_end: options.t_end,
        drifted: &drifted,
        watch_drift,
    };
    // The sampled states, and the integrator's failure if any. The dense
    // output at exactly the final time is unreliable in ode_solvers 0.6
    // (the last point can come from a stale step), so the run goes half a
    // sample further and the samples past T are dropped.
    let beyond = options.t_end + 0.5 * dt;
    let mut states: Vec<(f64, Vec<f64>)> = Vec::new();
    let failure;
    let mut y = y0;
    let mut first = 0;
    let mut watch_drift = model.holonomic_count() > 0;
    // One stretch without holonomic constraints; with them, a new stretch
    // from the last sample whenever a residual drifts past DRIFT_LIMIT,
    // that sample put back on the constraints (its other coordinates and
    // the speeds held, so the velocity constraints still hold).
    loop {
        *drifted.borrow_mut() = false;
        let start = DVector::from_vec(y.clone());
        let t0 = sample_time(first);
        let mut stepper = Dopri5::new(
            equations(watch_drift),
            t0,
            beyond,
            dt,
            start,
            options.rtol,
            options.atol,
        );
        let outcome = stepper.integrate();
        let outputs: Vec<&DVector<f64>> = stepper
            .y_out()
            .iter()
            .take(options.samples - first)
            .collect();
        let drift = *drifted.borrow() && singular_at.borrow().is_none();
        if drift && outputs.len() < 2 {
            // Past the limit within one sample of a projected state (loose
            // tolerances): integrate on, the residuals in the table.
            watch_drift = false;
            continue;
        }
        if !drift {
            failure = outcome.err();
            for (k, out) in outputs.iter().enumerate() {
                states.push((sample_time(first + k), out.as_slice().to_vec()));
            }
            break;
        }
        let last = outputs.len() - 1;
        for (k, out) in outputs[..last].iter().enumerate() {
            states.push((sample_time(first + k), out.as_slice().to_vec()));
        }
        first += last;
        y = outputs[last].as_slice().to_vec();
        model.project(sample_time(first), &mut y);
    }
    // The stepper is done with the system: its progress line is the table's.
    let mut progress = progress.borrow_mut();
    let singular = singular_at
        .borrow()
        .clone()
        .filter(|(t, _)| *t <= options.t_end);
    if let (Some(e), None) = (&failure, &singular) {
        return Err(SimError::Integrator(integrator_failure(e)));
    }
    let limit = singular.as_ref().map(|(t, _)| *t).unwrap_or(f64::INFINITY);
    let mut stopped = singular.map(|(t, reason)| Stop { time: t, reason });
    for (i, (t, state)) in states.iter().enumerate() {
        if *t >= limit {
            break;
        }
        progress.report(|| format!("tabulating: sample {} of {}", i + 1, options.samples));
        let t = *t;
        // Singular for the values at the start means singular at every
        // state; only a mass matrix that depends on t can become so later.
        let singular =
            accelerations_or_why(model, t, state, model.mass_matrix_depends_on_time(), "");
        match singular {
            Ok(a) => table.push(t, state, &a, model),
            Err(reason) => {
                stopped.get_or_insert(Stop { time: t, reason });
                break;
            }
        }
    }
    progress.finish();
    table.stopped = stopped;
    Ok(table)
}

/// The state's derivative at `(t, state)` into `dy`: the rates (the
/// state's second half, or with speeds the kinematic equations' q̇(q, u))
/// and the accelerations (u̇ with speeds), or why one of them is not
/// defined.
fn derivative(model: &NumericModel, t: f64, state: &[f64], dy: &mut [f64]) -> Result<(), String> {
    let n = model.dimension();
    let state = &*model.on_constraints(t, state).map_err(|s| s.reason)?;
    let a = model
        .accelerations_on(t, state)
        .map_err(|s| format!("the mass matrix is singular: {}", s.reason))?;
    if model.has_speeds() {
        let rates = model
            .rates_on(t, state)
            .map_err(|s| format!("the kinematic equations are singular: {}", s.reason))?;
        dy[..n].copy_from_slice(&rates);
    } else {
        // (q, q̇): the rates are the state's; no vector to allocate.
        dy[..n].copy_from_slice(&state[n..]);
    }
    dy[n..].copy_from_slice(&a);
    Ok(())
}

/// The accelerations at `(t, state)`, or why the mass matrix (or, with
/// speeds, the kinematic equations) is singular there (`where_` qualifies
/// the place: " at the start"). With `for_values`, first whether it is
/// singular for the parameter values, whatever the state.
fn accelerations_or_why(
    model: &NumericModel,
    t: f64,
    state: &[f64],
    for_values: bool,
    where_: &str,
) -> Result<Vec<f64>, String> {
    if let Some(s) = for_values
        .then(|| model.singular_for_values(t, state))
        .flatten()
    {
        return Err(format!(
            "the mass matrix is singular for these values: {}",
            s.reason
        ));
    }
    let state = &*model
        .on_constraints(t, state)
        .map_err(|s| format!("{}{where_}", s.reason))?;
    let a = model
        .accelerations_on(t, state)
        .map_err(|s| format!("the mass matrix is singular{where_}: {}", s.reason))?;
    model
        .rates_on(t, state)
        .map_err(|s| format!("the kinematic equations are singular{where_}: {}", s.reason))?;
    Ok(a)
}

/// An integrator's failure in words, with the time it reached.
fn integrator_failure(e: &IntegrationError) -> String {
    match e {
        IntegrationError::MaxNumStepReached { x, n_step } => format!(
            "the integrator reached its step limit ({n_step} steps) at t = {}; lower --t-end or loosen --rtol",
            short(*x)
        ),
        IntegrationError::StepSizeUnderflow { x } => format!(
            "the integrator's step size fell to zero at t = {}: the state changes too fast to follow (are the initial values or the parameters too large?); loosen --rtol and --atol, or change the values",
            short(*x)
        ),
        IntegrationError::StiffnessDetected { x } => format!(
            "the equations became stiff at t = {}: an explicit integrator cannot follow them; lower --t-end or loosen --rtol",
            short(*x)
        ),
    }
}

/// A number with six significant digits, plain between 1e-4 and 1e6
/// (`79.7135`, `0.25`), else in scientific notation (`1e300`).
pub(crate) fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    let exponent = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exponent) {
        let decimals = (5 - exponent).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.5e}");
        let (mantissa, exponent) = s.split_once('e').expect("an exponent");
        format!("{}e{exponent}", trim(mantissa))
    }
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers() {
        assert_eq!(short(79.71349834821835), "79.7135");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(-1.5e-7), "-1.5e-7");
        assert_eq!(short(123456.7), "123457");
        assert_eq!(short(1234567.0), "1.23457e6");
    }
}
