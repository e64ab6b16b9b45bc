//! The simulator on the heavy top: first integrals conserved, singular
//! starts refused cleanly, the table's columns as CLI.md specifies.

use eom_sim::{simulate, NumericModel, RunOptions, Settings};

fn heavy_top() -> eom_mech::Derivation {
    let text = include_str!("../../../models/heavy_top.eom");
    let checked = eom_lang::load("heavy_top.eom", text.as_bytes()).unwrap();
    eom_mech::derive(&eom_mech::lower(&checked).unwrap()).unwrap()
}

#[test]
fn columns_are_as_specified() {
    let d = heavy_top();
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let expected = [
        "t", "psi", "theta", "phi", "psi'", "theta'", "phi'", "psi''", "theta''", "phi''", "N",
        "F_u", "F_v", "I1", "I2", "I3",
    ];
    assert_eq!(table.columns, expected);
    assert_eq!(table.rows.len(), 11);
    assert!(table.stopped.is_none());
    assert!((table.rows[10][0] - 1.0).abs() < 1e-12);
    assert!(
        (table.rows[0][2] - 0.5).abs() < 1e-15,
        "initial theta from the model"
    );
    assert!(table.rows.iter().flatten().all(|x| x.is_finite()));
}

#[test]
fn first_integrals_drift_less_than_1e_9_over_10_s() {
    let d = heavy_top();
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    let options = RunOptions {
        t_end: 10.0,
        samples: 41,
        rtol: 1e-12,
        atol: 1e-12,
        progress: false,
    };
    let table = simulate(&model, &options).unwrap();
    assert!(table.stopped.is_none(), "{:?}", table.stopped);
    let first_integral = table.columns.iter().position(|c| c == "I1").unwrap();
    for k in first_integral..table.columns.len() {
        let start = table.rows[0][k];
        for row in &table.rows {
            let drift = (row[k] - start).abs() / start.abs().max(1e-300);
            assert!(
                drift < 1e-9,
                "{} drifts by {drift:e} at t = {}",
                table.columns[k],
                row[0]
            );
        }
    }
}

#[test]
fn a_start_at_theta_zero_stops_at_once_and_names_the_coordinate() {
    let d = heavy_top();
    let settings = Settings {
        parameters: vec![],
        initial: vec![("theta".into(), 0, 0.0)],
    };
    let model = NumericModel::new(&d, &settings).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let stop = table.stopped.expect("singular at the start");
    assert_eq!(stop.time, 0.0);
    assert!(stop.reason.contains("theta"), "{}", stop.reason);
    assert!(table.rows.is_empty());
}

#[test]
fn overrides_replace_the_model_values() {
    let d = heavy_top();
    let settings = Settings {
        parameters: vec![("m".into(), 1.0)],
        initial: vec![("theta".into(), 0, 0.7), ("phi".into(), 1, 100.0)],
    };
    let model = NumericModel::new(&d, &settings).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    assert!((table.rows[0][2] - 0.7).abs() < 1e-15);
    assert!((table.rows[0][6] - 100.0).abs() < 1e-12);
    let unknown = Settings {
        parameters: vec![("nope".into(), 1.0)],
        initial: vec![],
    };
    assert!(NumericModel::new(&d, &unknown).is_err());
}

fn derivation_of(text: &str) -> eom_mech::Derivation {
    let checked = eom_lang::load("model.eom", text.as_bytes()).unwrap();
    eom_mech::derive(&eom_mech::lower(&checked).unwrap()).unwrap()
}

#[test]
fn a_mass_matrix_singular_for_the_parameter_values_stops_at_the_start() {
    let d = heavy_top();
    let settings = Settings {
        parameters: vec![("C".into(), 0.0)],
        initial: vec![],
    };
    let model = NumericModel::new(&d, &settings).unwrap();
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let stop = table.stopped.expect("singular for C = 0");
    assert_eq!(stop.time, 0.0);
    assert!(
        stop.reason.contains("singular for these values") && stop.reason.contains("C = 0"),
        "{}",
        stop.reason
    );
    assert!(table.rows.is_empty());
}

#[test]
fn the_tip_is_projected_on_the_plane_normal_to_gravity() {
    let text = include_str!("../../../models/heavy_top.eom");
    let upright = NumericModel::new(&heavy_top(), &Settings::default()).unwrap();
    let view = upright.tip_view().expect("a fixed point");
    assert_eq!(view.labels, ["x0 [m]".to_string(), "y0 [m]".to_string()]);
    let sideways = derivation_of(&text.replace("gravity g along -z0", "gravity g along -x0"));
    let model = NumericModel::new(&sideways, &Settings::default()).unwrap();
    let view = model.tip_view().expect("a fixed point");
    assert_eq!(view.labels, ["y0 [m]".to_string(), "z0 [m]".to_string()]);
    assert_eq!(view.axes, [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let table = simulate(&model, &RunOptions::default()).unwrap();
    assert_eq!(table.tip_view.as_ref(), Some(&view));
    let weightless = derivation_of(&text.replace("gravity g along -z0\n", ""));
    let model = NumericModel::new(&weightless, &Settings::default()).unwrap();
    let view = model.tip_view().expect("a fixed point");
    assert_eq!(view.labels, ["x0 [m]".to_string(), "y0 [m]".to_string()]);
    let oblique = derivation_of(&text.replace("gravity g along -z0", "gravity g along -x0 - z0"));
    let model = NumericModel::new(&oblique, &Settings::default()).unwrap();
    let view = model.tip_view().expect("a fixed point");
    let up = [1.0 / 2f64.sqrt(), 0.0, 1.0 / 2f64.sqrt()];
    let dot = |a: &[f64; 3], b: &[f64; 3]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    for axis in &view.axes {
        assert!(dot(axis, &up).abs() < 1e-12 && (dot(axis, axis) - 1.0).abs() < 1e-12);
    }
    assert!(dot(&view.axes[0], &view.axes[1]).abs() < 1e-12);
    // Held at its mass center, the body's axis tip is plotted (issue 18):
    // a unit vector, whose components the axes say, moving in the plane.
    // (spun about z1 alone it would stay put: precessing, z1 moves).
    let centered = derivation_of(
        &text
            .replace("center G = O + l*z1", "center G = O")
            .replace("initial theta = 0.5,", "initial theta = 0.5, psi' = 3,"),
    );
    let model = NumericModel::new(&centered, &Settings::default()).unwrap();
    let view = model.tip_view().expect("a fixed point");
    assert_eq!(
        view.labels,
        [
            "x0 component of z1".to_string(),
            "y0 component of z1".to_string()
        ]
    );
    let table = simulate(&model, &RunOptions::default()).unwrap();
    let (first, last) = (table.tips[0], *table.tips.last().unwrap());
    assert!((dot(&first, &first) - 1.0).abs() < 1e-9, "a unit vector");
    assert!(
        dot(&first, &last) < 1.0 - 1e-6,
        "the tip moves: {first:?} {last:?}"
    );
}

#[test]
fn integrator_failures_are_errors_in_words() {
    let d = heavy_top();
    let model = NumericModel::new(&d, &Settings::default()).unwrap();
    let options = RunOptions {
        t_end: 1e300,
        progress: false,
        ..RunOptions::default()
    };
    let e = simulate(&model, &options).unwrap_err().to_string();
    assert!(
        e.starts_with("the integrator reached its step limit (100001 steps) at t = 79.7"),
        "{e}"
    );
}
