//! The simulator on systems whose state is (q, u): the rolling disc
//! (constraints, its speeds the independent rates) keeps its energy and its
//! velocity constraints; Euler's equations (chosen speeds) keep the energy
//! and the angular momentum's magnitude and satisfy Euler's equations; the
//! initial speeds follow from the initial rates; a holonomic constraint's
//! coordinate starts on it and its residual column stays small; initial
//! values that disagree with the constraints are refused.

use eom_cas::{Expr, Symbol};
use eom_mech::{SystemDerivation, Worked};
use eom_sim::{simulate, NumericModel, RunOptions, Settings, SimError, Solution, Table};

fn derive(path: &str, text: &[u8]) -> SystemDerivation {
    let checked = eom_lang::load(path, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    match eom_mech::derive_worked(&model).unwrap() {
        Worked::System(s) => *s,
        Worked::Exam(_) => panic!("{path} is a system"),
    }
}

fn model(relative: &str) -> SystemDerivation {
    let path = format!("{}/../../models/{relative}.eom", env!("CARGO_MANIFEST_DIR"));
    derive(&path, &std::fs::read(&path).unwrap())
}

fn column(table: &Table, name: &str) -> usize {
    table
        .columns
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", table.columns))
}

/// `e` (in q, q̇, the speeds and t) at a row, each symbol read from the
/// column of its name (`x`, `x'`, `w1`), with the model's values.
fn at_row(e: &Expr, d: &SystemDerivation, table: &Table, row: &[f64]) -> f64 {
    e.eval(&|s| match s {
        Symbol::Param(p) => d
            .model
            .values
            .iter()
            .find(|(name, _)| **name == **p)
            .map(|(_, v)| eom_cas::rational_to_f64(v)),
        Symbol::Coord { name, order } => {
            let name = format!("{name}{}", "'".repeat(*order as usize));
            table
                .columns
                .iter()
                .position(|c| *c == name)
                .map(|i| row[i])
        }
        Symbol::Time => Some(row[0]),
        _ => None,
    })
    .unwrap_or_else(|why| panic!("{e} at a row: {why:?}"))
}

fn tight(t_end: f64, samples: usize) -> RunOptions {
    RunOptions {
        t_end,
        samples,
        rtol: 1e-12,
        atol: 1e-12,
        progress: false,
    }
}

#[test]
fn the_rolling_disc_keeps_its_energy_and_its_constraints() {
    let d = model("constraints/rolling_disc");
    let speeds = d
        .solved
        .speeds
        .as_ref()
        .expect("the constraints give speeds");
    assert!(!speeds.chosen);
    let numeric = NumericModel::new(&d, &Settings::default()).unwrap();
    let table = simulate(&numeric, &tight(10.0, 1001)).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    assert_eq!(table.rows.len(), 1001);
    // Version 1's columns (then the contact's unknowns, when asked for).
    assert_eq!(
        table.columns[..16],
        [
            "t", "x", "y", "psi", "theta", "phi", "x'", "y'", "psi'", "theta'", "phi'", "x''",
            "y''", "psi''", "theta''", "phi''"
        ]
    );
    assert_eq!(table.columns.last().unwrap(), "I1");
    // The first integral the derivation lists is the energy, T + V.
    assert_eq!(
        d.integrals[0].origin,
        eom_mech::system::IntegralOrigin::Energy
    );
    let i1 = column(&table, "I1");
    let energy = d.kinetic_energy().add(d.potential_energy());
    let e0 = table.rows[0][i1];
    let mut drift: f64 = 0.0;
    let mut residual: f64 = 0.0;
    for row in &table.rows {
        assert!(
            (at_row(&energy, &d, &table, row) - row[i1]).abs() <= 1e-12 * e0.abs(),
            "I1 is T + V"
        );
        drift = drift.max((row[i1] - e0).abs());
        // v(P, 1)·x0 = 0 and v(P, 1)·y0 = 0 (and ·z0, identically), in q
        // and q̇ as the model writes them, q̇ the table's rates.
        for c in &d.model.constraints {
            residual = residual.max(at_row(&c.residual, &d, &table, row).abs());
        }
    }
    eprintln!("rolling disc over 10 s: energy drift {drift:e} (E = {e0}), constraint residual {residual:e}");
    assert!(drift < 1e-9, "energy drift {drift:e}");
    assert!(residual < 1e-9, "constraint residual {residual:e}");
    // It rolls: the contact point travels, the heading turns, the lean
    // oscillates, and the dependent accelerations are the rates' slopes.
    let last = table.rows.last().unwrap();
    let (x, y, psi) = (
        column(&table, "x"),
        column(&table, "y"),
        column(&table, "psi"),
    );
    assert!(last[x].hypot(last[y]) > 0.1, "({}, {})", last[x], last[y]);
    assert!(
        table
            .rows
            .iter()
            .any(|r| (r[psi] - table.rows[0][psi]).abs() > 0.5),
        "the heading turns"
    );
    let (xd, xdd) = (column(&table, "x'"), column(&table, "x''"));
    let h = 0.01;
    let v = |k: usize| table.rows[k][xd];
    let scale = table.rows.iter().map(|r| r[xdd].abs()).fold(0.0, f64::max);
    for k in 2..table.rows.len() - 2 {
        // The five-point slope, accurate to O(h⁴).
        let slope = (v(k - 2) - 8.0 * v(k - 1) + 8.0 * v(k + 1) - v(k + 2)) / (12.0 * h);
        assert!(
            (slope - table.rows[k][xdd]).abs() < 1e-3 * scale,
            "x'' at row {k}: {} vs the slope of x', {slope}",
            table.rows[k][xdd]
        );
    }
}

/// The four-body bicycles of `benches/` keep their dependent speeds
/// implicit (their closed forms are over the elimination budget): the
/// simulator solves them from the constraint rows at every evaluation and
/// the accelerations with the multipliers. Over 10 s at rtol 1e-12 the
/// energy holds, the ground constraint's residual stays small, and every
/// velocity constraint holds at every sample.
fn rides_on_its_constraints(name: &str, initial: &[(&str, u32, f64)]) {
    let path = format!("{}/../../benches/{name}.eom", env!("CARGO_MANIFEST_DIR"));
    let d = derive(&path, &std::fs::read(&path).unwrap());
    assert!(d.solved.constraint.is_some(), "kept implicit");
    let settings = Settings {
        parameters: Vec::new(),
        initial: initial
            .iter()
            .map(|(n, order, v)| (n.to_string(), *order, *v))
            .collect(),
    };
    let numeric = NumericModel::new(&d, &settings).unwrap();
    let table = simulate(&numeric, &tight(10.0, 201)).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    let (i1, c1) = (column(&table, "I1"), column(&table, "c1"));
    let e0 = table.rows[0][i1];
    let (mut drift, mut holonomic, mut velocity): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for row in &table.rows {
        drift = drift.max((row[i1] - e0).abs() / e0.abs());
        holonomic = holonomic.max(row[c1].abs());
        for c in d.model.constraints.iter().filter(|c| c.from_rolling) {
            velocity = velocity.max(at_row(&c.residual, &d, &table, row).abs());
        }
    }
    eprintln!("{name} over 10 s: energy drift {drift:e} (E = {e0}), ground residual {holonomic:e}, rolling residual {velocity:e}");
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
    assert!(holonomic < 1e-9, "ground constraint residual {holonomic:e}");
    assert!(velocity < 1e-9, "rolling constraint residual {velocity:e}");
    // It rides: the rear contact travels.
    let last = table.rows.last().unwrap();
    let (x, y) = (column(&table, "x"), column(&table, "y"));
    assert!(last[x].hypot(last[y]) > 1.0, "({}, {})", last[x], last[y]);
}

#[test]
fn the_bicycle_with_implicit_dependent_speeds_keeps_its_energy_and_its_constraints() {
    rides_on_its_constraints("bicycle", &[]);
}

/// The benchmark bicycle at 5 m/s (rR = 0.3), inside its stable speed
/// range, leaned by 0.05 rad.
#[test]
fn the_benchmark_bicycle_keeps_its_energy_and_its_constraints() {
    rides_on_its_constraints(
        "benchmark_bicycle",
        &[("roll", 0, 0.05), ("rspin", 1, 5.0 / 0.3)],
    );
}

#[test]
fn a_dependent_rate_must_agree_with_the_constraints() {
    let d = model("constraints/rolling_disc");
    // x' = r φ̇ cos ψ = 0.1·20·1 at the start.
    let with = |value: f64| Settings {
        parameters: Vec::new(),
        initial: vec![("x".into(), 1, value)],
    };
    assert!(NumericModel::new(&d, &with(2.0)).is_ok());
    match NumericModel::new(&d, &with(1.0)).err() {
        Some(SimError::InconsistentRate {
            rate,
            given,
            computed,
            by,
        }) => {
            assert_eq!(rate, "x'");
            assert_eq!(given, 1.0);
            assert!((computed - 2.0).abs() < 1e-15, "{computed}");
            // The constraint as written, its component along x0.
            let by = by.unwrap();
            assert!(
                by.starts_with("rolling 1 on 0 at P") && by.ends_with(", along x0"),
                "{by}"
            );
        }
        other => panic!("{other:?}"),
    }
    // The independent rates set the speeds; the dependent ones follow.
    let numeric = NumericModel::new(
        &d,
        &Settings {
            parameters: Vec::new(),
            initial: vec![("psi".into(), 0, 0.5), ("phi".into(), 1, 10.0)],
        },
    )
    .unwrap();
    let table = simulate(&numeric, &tight(0.1, 2)).unwrap();
    let row = &table.rows[0];
    assert!((row[column(&table, "x'")] - 0.5f64.cos()).abs() < 1e-15);
    assert!((row[column(&table, "y'")] - 0.5f64.sin()).abs() < 1e-15);
}

#[test]
fn eulers_equations_keep_the_energy_and_the_angular_momentum() {
    let d = model("systems/euler_equations");
    let speeds = d.solved.speeds.as_ref().expect("chosen speeds");
    assert!(speeds.chosen);
    let numeric = NumericModel::new(&d, &Settings::default()).unwrap();
    let table = simulate(&numeric, &tight(10.0, 1001)).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    assert_eq!(
        table.columns,
        [
            "t", "psi", "theta", "phi", "w1", "w2", "w3", "w1'", "w2'", "w3'", "psi'", "theta'",
            "phi'", "I1", "I2"
        ]
    );
    let (a, b, c) = (1.0, 2.0, 3.0);
    let w = |row: &[f64]| [row[4], row[5], row[6]];
    let energy = |row: &[f64]| {
        let [w1, w2, w3] = w(row);
        (a * w1 * w1 + b * w2 * w2 + c * w3 * w3) / 2.0
    };
    let momentum = |row: &[f64]| {
        let [w1, w2, w3] = w(row);
        ((a * w1).powi(2) + (b * w2).powi(2) + (c * w3).powi(2)).sqrt()
    };
    let first = &table.rows[0];
    // The speeds at the start are ω(1)'s components from the model's
    // initial rates: θ = 0.5, ψ̇ = 0.1, φ̇ = 1, at φ = 0.
    let (theta, psi_dot, phi_dot) = (0.5f64, 0.1, 1.0);
    assert!((first[4] - 0.0).abs() < 1e-15);
    assert!((first[5] - psi_dot * theta.sin()).abs() < 1e-15);
    assert!((first[6] - (psi_dot * theta.cos() + phi_dot)).abs() < 1e-15);
    // …and the rates back from the kinematic equations are the model's.
    assert!((first[10] - psi_dot).abs() < 1e-15);
    assert!(first[11].abs() < 1e-15);
    assert!((first[12] - phi_dot).abs() < 1e-15);
    let (e0, h0) = (energy(first), momentum(first));
    let integrals0 = [first[13], first[14]];
    let (mut energy_drift, mut momentum_drift, mut integral_drift): (f64, f64, f64) =
        (0.0, 0.0, 0.0);
    for row in &table.rows {
        energy_drift = energy_drift.max((energy(row) - e0).abs() / e0);
        momentum_drift = momentum_drift.max((momentum(row) - h0).abs() / h0);
        for (k, i0) in integrals0.iter().enumerate() {
            integral_drift = integral_drift.max((row[13 + k] - i0).abs() / i0.abs());
        }
        // Euler's equations, A ẇ₁ = (B − C) w₂ w₃ and its cycle.
        let [w1, w2, w3] = w(row);
        for (lhs, rhs) in [
            (a * row[7], (b - c) * w2 * w3),
            (b * row[8], (c - a) * w3 * w1),
            (c * row[9], (a - b) * w1 * w2),
        ] {
            assert!((lhs - rhs).abs() < 1e-13, "{lhs} vs {rhs}");
        }
    }
    eprintln!(
        "Euler's equations over 10 s: energy {energy_drift:e}, |H| {momentum_drift:e}, integrals {integral_drift:e}"
    );
    assert!(energy_drift < 1e-9, "energy drift {energy_drift:e}");
    assert!(momentum_drift < 1e-9, "|H| drift {momentum_drift:e}");
    // I2 is H·z0, which needs the integrated angles (the kinematic
    // equations), not the speeds alone.
    assert!(
        integral_drift < 1e-9,
        "first integrals drift {integral_drift:e}"
    );
    // The body tumbles: the speeds change.
    let last = table.rows.last().unwrap();
    assert!((last[4] - first[4]).abs() > 1e-3);
}

#[test]
fn a_speed_takes_its_initial_value_from_init() {
    let d = model("systems/euler_equations");
    let settings = |initial: Vec<(String, u32, f64)>| Settings {
        parameters: Vec::new(),
        initial,
    };
    let numeric = NumericModel::new(&d, &settings(vec![("w1".into(), 0, 0.25)])).unwrap();
    let state = numeric.initial_state();
    assert_eq!(state[3], 0.25);
    // The other speeds still come from the model's rates.
    assert!((state[4] - 0.1 * 0.5f64.sin()).abs() < 1e-15);
    let both = settings(vec![("w1".into(), 0, 0.25), ("psi".into(), 1, 1.0)]);
    assert!(matches!(
        NumericModel::new(&d, &both).err(),
        Some(SimError::SpeedAndRate { .. })
    ));
    let primed = settings(vec![("w1".into(), 1, 0.25)]);
    assert!(matches!(
        NumericModel::new(&d, &primed).err(),
        Some(SimError::NotAnInitialValue(..))
    ));
}

/// A double pendulum whose second joint is locked to the first's angle by a
/// holonomic constraint, q2 = q1/2, kept implicit: q2 stays in the state
/// and its residual is a column.
const LOCKED: &str = r#"model "Locked double pendulum"
referential 0 (x0, y0, z0)
coordinates q1, q2
parameters m1 [kg], m2 [kg], l1 [m], l2 [m], g [m/s^2]

frame 1 (x1, y1, z0) = rotate 0 by q1 about z0
frame 2 (x2, y2, z0) = rotate 1 by q2 about z0

point O fixed in 0
point P = O + l1*x1

body 1 {
  mass m1
  center G1 = O + l1/2*x1
  inertia at G1 in 1 = diag(0, m1*l1^2/12, m1*l1^2/12)
}
body 2 {
  mass m2
  center G2 = P + l2/2*x2
  inertia at G2 in 2 = diag(0, m2*l2^2/12, m2*l2^2/12)
}

joint revolute at O between 0 and 1 about z0
joint revolute at P between 1 and 2 about z0
gravity g along -y0
constraint 2*q2 = q1
dependent q2

values m1 = 1, m2 = 1, l1 = 1, l2 = 1, g = 9.81
initial q1 = 0.5
"#;

#[test]
fn a_holonomic_constraint_starts_satisfied_and_stays_so() {
    let d = derive("locked.eom", LOCKED.as_bytes());
    let constrained = d.model.constrained.as_ref().unwrap();
    assert_eq!(constrained.holonomic.len(), 1);
    assert_eq!(constrained.holonomic[0].coordinate, Symbol::coord("q2", 0));
    let numeric = NumericModel::new(&d, &Settings::default()).unwrap();
    // q2 is not given: the constraint gives it.
    assert!((numeric.initial_state()[1] - 0.25).abs() < 1e-15);
    let table = simulate(&numeric, &tight(5.0, 501)).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    assert_eq!(
        table.columns,
        ["t", "q1", "q2", "q1'", "q2'", "q1''", "q2''", "I1", "c1"]
    );
    let c1 = column(&table, "c1");
    let worst = table.rows.iter().map(|r| r[c1].abs()).fold(0.0, f64::max);
    eprintln!("locked pendulum over 5 s: holonomic residual {worst:e}");
    assert!(worst < 1e-9, "holonomic residual {worst:e}");
    assert!(table.rows.iter().any(|r| r[1] < 0.0), "it swings");
    // Given, q2 is the first guess of the solution: the run starts on the
    // constraint whatever the guess.
    let given = |q2: f64| Settings {
        parameters: Vec::new(),
        initial: vec![("q2".into(), 0, q2)],
    };
    for guess in [0.25, 0.3, -2.0] {
        let numeric = NumericModel::new(&d, &given(guess)).unwrap();
        assert!(
            (numeric.initial_state()[1] - 0.25).abs() < 1e-15,
            "from {guess}"
        );
    }
}

/// The four-bar's loop closes through two holonomic constraints kept
/// implicit: over a minute at the default tolerances the run keeps their
/// residuals below CLI.md's 1e-9 (the coordinates, which drift by the
/// integrator's error, are put back on the constraints when they pass
/// 2e-10), and the energy holds.
#[test]
fn the_four_bar_stays_closed_over_a_minute() {
    let d = model("constraints/four_bar");
    assert_eq!(d.model.constrained.as_ref().unwrap().holonomic.len(), 2);
    let numeric = NumericModel::new(&d, &Settings::default()).unwrap();
    let options = RunOptions {
        t_end: 60.0,
        samples: 601,
        ..RunOptions::default()
    };
    let table = simulate(&numeric, &options).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    assert_eq!(table.rows.len(), 601);
    let (c1, c2, i1) = (
        column(&table, "c1"),
        column(&table, "c2"),
        column(&table, "I1"),
    );
    let e0 = table.rows[0][i1];
    let mut residual: f64 = 0.0;
    let mut drift: f64 = 0.0;
    for row in &table.rows {
        residual = residual.max(row[c1].abs()).max(row[c2].abs());
        drift = drift.max((row[i1] - e0).abs() / e0.abs());
    }
    eprintln!("four-bar over 60 s: holonomic residual {residual:e}, energy drift {drift:e}");
    assert!(residual < 1e-9, "holonomic residual {residual:e}");
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    // The crank turns through the whole run.
    assert!(table
        .rows
        .iter()
        .any(|r| (r[1] - table.rows[0][1]).abs() > 1.0));
}
