//! The simulator on systems of bodies (`models/systems/`): the double
//! pendulum conserves its energy, the columns are CLI.md's, the reactions
//! are the joint's. Systems with speeds are `speeds.rs`'s.

use eom_cas::{Expr, Symbol};
use eom_mech::{SystemDerivation, Worked};
use eom_sim::{simulate, NumericModel, RunOptions, Settings, Solution};

fn system(name: &str) -> SystemDerivation {
    let path = format!(
        "{}/../../models/systems/{name}.eom",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read(&path).unwrap();
    let checked = eom_lang::load(&path, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    match eom_mech::derive_worked(&model).unwrap() {
        Worked::System(s) => *s,
        Worked::Exam(_) => panic!("{name} is a system"),
    }
}

/// `e` at row `row` of a table whose columns are t, q, q̇ (then more),
/// with the model's values.
fn at_row(e: &Expr, d: &SystemDerivation, row: &[f64]) -> f64 {
    let model = d.model();
    let n = model.coordinates.len();
    e.eval(&|s| match s {
        Symbol::Param(p) => model
            .values
            .iter()
            .find(|(name, _)| **name == **p)
            .map(|(_, v)| eom_cas::rational_to_f64(v)),
        Symbol::Coord { name, order } if *order <= 1 => model
            .coordinates
            .iter()
            .position(|c| *c.name == **name)
            .map(|i| row[1 + i + *order as usize * n]),
        Symbol::Time => Some(row[0]),
        _ => None,
    })
    .unwrap()
}

#[test]
fn the_double_pendulum_conserves_its_energy() {
    let d = system("double_pendulum");
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    // Chaotic from q1 = 0.5, q2 = 0.3 at rest: 5 s holds several swings
    // of each rod, with the CLI's default tolerances.
    let options = RunOptions {
        t_end: 5.0,
        samples: 201,
        ..RunOptions::default()
    };
    let table = simulate(&model, &options).unwrap();
    assert!(table.stopped.is_none());
    assert_eq!(table.rows.len(), 201);
    let energy = d.kinetic_energy().add(d.potential_energy());
    let e0 = at_row(&energy, &d, &table.rows[0]);
    let i1 = table.columns.iter().position(|c| c == "I1").unwrap();
    let mut drift: f64 = 0.0;
    let mut swing: f64 = 0.0;
    for row in &table.rows {
        let e = at_row(&energy, &d, row);
        // The engine's energy integral is T + V, and its tape computes it.
        assert!(
            (row[i1] - e).abs() <= 1e-12 * e0.abs(),
            "I1 {} vs {e}",
            row[i1]
        );
        drift = drift.max((e - e0).abs() / e0.abs());
        swing = swing.max((row[1] - table.rows[0][1]).abs());
    }
    // rtol 1e-10 per step over some hundreds of steps: well below 1e-8.
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    assert!(swing > 1.0, "the pendulum moved ({swing})");
    // The kinetic energy really exchanges with the potential energy.
    let t_end = at_row(d.kinetic_energy(), &d, table.rows.last().unwrap());
    assert!(t_end > 1.0, "T at the end {t_end}");
}

#[test]
fn a_systems_columns_are_as_specified() {
    let d = system("double_pendulum");
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let expected = [
        "t", "q1", "q2", "q1'", "q2'", "q1''", "q2''", "X", "Y", "I1",
    ];
    assert_eq!(table.columns, expected);
    assert_eq!(table.rows.len(), 11);
    assert_eq!(&table.rows[0][1..5], &[0.5, 0.3, 0.0, 0.0]);
    assert!(table.rows.iter().flatten().all(|x| x.is_finite()));
    // No axis tip for a system of bodies.
    assert!(table.tip_view.is_none() && table.tips.is_empty());
}

/// X x1 + Y y1 = m2 (a(G2) + g y0) at rest, where a(G2) is the
/// acceleration of rod 2's center from the solved q̈ (l1 = l2 = 1,
/// m2 = 1, g = 9.81): the reaction columns are the joint's force.
#[test]
fn the_reaction_columns_are_the_force_on_rod_2() {
    let d = system("double_pendulum");
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let row = &table.rows[0];
    let (q1, q2, a1, a2, x, y) = (row[1], row[2], row[5], row[6], row[7], row[8]);
    // At rest, a(G2) = l1 q1'' y1 + (l2/2)(q1'' + q2'') y2; on (x1, y1):
    // y2 = -sin q2 x1 + cos q2 y1, and y0 = sin q1 x1 + cos q1 y1.
    let g = 9.81;
    let a_x1 = -0.5 * (a1 + a2) * q2.sin();
    let a_y1 = a1 + 0.5 * (a1 + a2) * q2.cos();
    assert!((x - (a_x1 + g * q1.sin())).abs() < 1e-9, "X = {x}");
    assert!((y - (a_y1 + g * q1.cos())).abs() < 1e-9, "Y = {y}");
}

#[test]
fn every_system_without_chosen_speeds_runs() {
    for name in [
        "double_pendulum",
        "gyroscope_gimbals",
        "rod_chain",
        "spacecraft_wheel",
        "spatial_arm",
        "top_on_table",
    ] {
        let d = system(name);
        let model = NumericModel::new(&d, &Settings::default()).unwrap();
        let table = simulate(&model, &RunOptions::default()).unwrap();
        assert!(table.stopped.is_none(), "{name}");
        let n = d.model().coordinates.len();
        let width = 1 + 3 * n + d.model().unknowns.len() + d.integrals().len();
        assert_eq!(table.columns.len(), width, "{name}");
        assert!(table.rows.iter().flatten().all(|x| x.is_finite()), "{name}");
    }
}
