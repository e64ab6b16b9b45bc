//! The generated solver integrated: its first integrals are conserved, and
//! the generated path agrees with the interpreted one (`eom simulate`) on
//! the same run.

use eom_top::heavy_top::{first_integrals, rhs, Params, INITIAL_STATE, N};
use ode_solvers::{DVector, Dopri5, System};

struct Generated {
    params: Params,
}

impl System<f64, DVector<f64>> for Generated {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let state: [f64; 2 * N] = y.as_slice().try_into().expect("2N states");
        let d = rhs(&self.params, t, &state).expect("regular along the run");
        dy.copy_from_slice(&d);
    }
}

fn run(t_end: f64, samples: usize, tol: f64) -> Vec<(f64, [f64; 2 * N])> {
    let dt = t_end / (samples - 1) as f64;
    let system = Generated {
        params: Params::default(),
    };
    let y0 = DVector::from_row_slice(&INITIAL_STATE);
    let mut stepper = Dopri5::new(system, 0.0, t_end + 0.5 * dt, dt, y0, tol, tol);
    stepper.integrate().expect("integrates");
    stepper
        .x_out()
        .iter()
        .zip(stepper.y_out())
        .take(samples)
        .map(|(t, y)| (*t, y.as_slice().try_into().unwrap()))
        .collect()
}

#[test]
fn first_integrals_are_conserved_by_the_generated_solver() {
    let p = Params::default();
    let rows = run(10.0, 21, 1e-12);
    let split = |s: &[f64; 2 * N]| -> ([f64; N], [f64; N]) {
        (s[..N].try_into().unwrap(), s[N..].try_into().unwrap())
    };
    let (q0, qd0) = split(&rows[0].1);
    let start = first_integrals(&p, 0.0, &q0, &qd0);
    for (t, s) in &rows {
        let (q, qd) = split(s);
        let now = first_integrals(&p, *t, &q, &qd);
        for (a, b) in start.iter().zip(&now) {
            assert!(
                (a - b).abs() <= 1e-9 * a.abs(),
                "drift at t = {t}: {a} -> {b}"
            );
        }
    }
}

#[test]
fn generated_and_interpreted_paths_agree_on_the_same_run() {
    let text = include_str!("../../../models/heavy_top.eom");
    let checked = eom_lang::load("heavy_top.eom", text.as_bytes()).unwrap();
    let d = eom_mech::derive(&eom_mech::lower(&checked).unwrap()).unwrap();
    let model = eom_sim::NumericModel::new(&d, &eom_sim::Settings::default()).unwrap();
    let options = eom_sim::RunOptions {
        t_end: 1.0,
        samples: 11,
        rtol: 1e-12,
        atol: 1e-12,
        progress: false,
    };
    let interpreted = eom_sim::simulate(&model, &options).unwrap();
    let generated = run(1.0, 11, 1e-12);
    assert_eq!(interpreted.rows.len(), generated.len());
    for (row, (_, state)) in interpreted.rows.iter().zip(&generated) {
        for (k, x) in state.iter().enumerate() {
            let y = row[1 + k];
            assert!(
                (x - y).abs() <= 1e-10 * (1.0 + y.abs()),
                "column {} at t = {}: {x} vs {y}",
                interpreted.columns[1 + k],
                row[0]
            );
        }
    }
}
