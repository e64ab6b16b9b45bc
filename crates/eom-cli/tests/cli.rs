//! The `eom` binary as a user runs it: exit codes 0 / 1 / 2, errors on
//! stderr with a code and a position, nothing partial on stdout.

use std::path::PathBuf;
use std::process::{Command, Output};

fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(args)
        .output()
        .expect("eom runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn temp_model(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn heavy_top() -> String {
    include_str!("../../../models/heavy_top.eom").to_string()
}

#[test]
fn derive_without_a_model_shows_the_heavy_top() {
    let o = eom(&["derive"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("(A sin²θ + C cos²θ) ψ̇ + C φ̇ cos θ = const"),
        "{out}"
    );
    assert!(out.contains("ψ̇ cos θ + φ̇ = const"));
    let combining = |c: &char| matches!(*c as u32, 0x300..=0x36F | 0x20D0..=0x20FF);
    let width = |l: &str| l.chars().filter(|c| !combining(c)).count();
    assert!(out.lines().all(|l| width(l) <= 80), "wrapped to 80 columns");
}

#[test]
fn every_format_and_section_runs() {
    for format in ["text", "latex", "json", "rust"] {
        let o = eom(&["derive", "--format", format]);
        assert_eq!(o.status.code(), Some(0), "{format}: {}", stderr(&o));
        assert!(!o.stdout.is_empty());
    }
    let json = stdout(&eom(&["derive", "--format", "json"]));
    serde_json::from_str::<serde_json::Value>(&json).expect("valid JSON");
    let only = stdout(&eom(&["derive", "--only", "equations"]));
    assert!(
        only.contains("const") && !only.contains("Rotation diagram"),
        "{only}"
    );
}

#[test]
fn bad_input_exits_2_with_a_positioned_error_and_empty_stdout() {
    let text = heavy_top().replace("mass m", "mass m*");
    let line = text.lines().position(|l| l.contains("mass m*")).unwrap() + 1;
    let path = temp_model("bad.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    assert!(err.contains("eom::syntax"), "{err}");
    assert!(
        err.contains(&format!("bad.eom:{line}:")),
        "line and column: {err}"
    );
}

#[test]
fn inertia_not_constant_in_the_body_is_bad_input() {
    let text = heavy_top().replace(
        "inertia at O in 1 = diag(A, A, C)",
        "inertia at O in b = diag(A, 2*A, C)",
    );
    let path = temp_model("not_constant.eom", &text);
    let o = eom(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("eom::inertia_not_constant"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
}

/// A pendulum whose joint or mass center uses `point`: the derivation's
/// errors about points are shown at the point's own statement.
fn pendulum_with(point: &str, center: &str, joint_at: &str) -> String {
    format!(
        "model \"p\"\nreferential 0 (x0, y0, z0)\ncoordinates theta\nparameters m [kg], l [m], g [m/s^2]\n\
         frame 1 (x1, y1, z0) = rotate 0 by theta about z0\npoint O fixed in 0\n{point}\n\
         body 1 {{\n  mass m\n  center G = {center}\n  inertia at G in 1 = diag(0, m*l^2/12, m*l^2/12)\n}}\n\
         joint revolute at {joint_at} between 0 and 1 about z0\ngravity g along -y0\n"
    )
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn a_point_fixed_in_a_moving_frame_is_shown_where_it_is_declared() {
    let text = pendulum_with("point Q fixed in 1", "Q + l*x1", "O");
    let path = temp_model("moving_point.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    let line = line_of(&text, "point Q fixed in 1");
    assert!(err.contains(&format!("moving_point.eom:{line}:")), "{err}");
    assert!(
        err.contains("fixed in the moving frame `1`") && err.contains("help:"),
        "{err}"
    );
}

#[test]
fn points_from_two_fixed_points_are_both_shown() {
    let text = pendulum_with("point P fixed in 0", "O + l*x1", "P");
    let path = temp_model("unrelated_points.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    let line = line_of(&text, "point P fixed in 0");
    assert!(
        err.contains(&format!("unrelated_points.eom:{line}:")),
        "{err}"
    );
    assert!(err.contains("placed from another fixed point"), "{err}");
    assert!(
        err.contains("not measured from the same fixed point"),
        "{err}"
    );
}

fn driven_rod(equations: &str) -> String {
    let path = format!(
        "{}/../../models/driven_shaft_rod.eom",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    text.replace("equations moment at O on u, z0", equations)
}

#[test]
fn a_motor_torque_in_the_only_projection_is_refused_with_the_remedy() {
    let text = driven_rod("equations moment at O on z0");
    let path = temp_model("motor_only.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    let line = line_of(&text, "torque motor on 1");
    assert!(err.contains(&format!("motor_only.eom:{line}:")), "{err}");
    assert!(
        err.contains("project on one axis per coordinate") && err.contains("`z0`"),
        "{err}"
    );
}

#[test]
fn projections_that_cannot_solve_their_unknowns_say_what_is_missing() {
    let text = driven_rod("equations moment at O on u, w, z0");
    let path = temp_model("motor_extra_axis.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    assert!(
        err.contains("3 projection axes for 1 coordinates and the unknowns `Gam`"),
        "{err}"
    );
}

#[test]
fn an_unused_unknown_is_shown_where_it_is_declared() {
    let path = format!(
        "{}/../../models/systems/double_pendulum.eom",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("unknowns X [N], Y [N]", "unknowns X [N], Y [N], Zz [N]");
    let path = temp_model("unused_unknown.eom", &text);
    let o = eom(&["derive", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial on stdout");
    let err = stderr(&o);
    let line = line_of(&text, "Zz [N]");
    let column = text.lines().nth(line - 1).unwrap().find("Zz").unwrap() + 1;
    assert!(
        err.contains(&format!("unused_unknown.eom:{line}:{column}]")),
        "{err}"
    );
    assert!(err.contains("`Zz` is declared"), "{err}");
}

#[test]
fn a_failing_check_exits_1_and_says_why() {
    let text = heavy_top() + "check F_u = l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))\n";
    let path = temp_model("exam_reaction.eom", &text);
    let o = eom(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(
        out.contains("fails") && out.contains("a factor kg is missing"),
        "{out}"
    );
    let fixed = heavy_top() + "check F_u = m*l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))\n";
    let path = temp_model("right_reaction.eom", &fixed);
    let o = eom(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert!(stdout(&o).contains("holds"));
}

#[test]
fn a_failing_check_shows_the_presented_difference_and_a_constant_ratio() {
    let text = heavy_top() + "check omega(b) = 3*(psi'*z0 + theta'*u)\n";
    let path = temp_model("tripled_rotation.eom", &text);
    let o = eom(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(
        out.contains("the left side minus the right side is 2(−ψ̇ ẑ₀ − θ̇ û)")
            && out.contains("the left side is 1/3 times the right"),
        "{out}"
    );
    let o = eom(&["derive", "--only", "solved", path.to_str().unwrap()]);
    let out = stdout(&o);
    assert!(
        out.contains("that is, the left side is 1/3 times the right."),
        "{out}"
    );
}

#[test]
fn a_singular_start_exits_1_without_nan_rows() {
    let o = eom(&["simulate", "--init", "theta=0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!stdout(&o).contains("NaN"));
    let err = stderr(&o);
    assert!(err.contains("theta") && err.contains("t = 0"), "{err}");
}

/// [`TILT`] with its tilt driven by a motor, 1 + Ω t: det M =
/// A C sin²(1 + Ω t) vanishes at t = π − 1 during the run.
fn driven_tilt() -> String {
    let driven = TILT
        .replace("beta [rad]", "Omega [1/s]")
        .replace(
            "rotate a by beta about u",
            "rotate a by Omega*t + 1 about u",
        )
        .replace("beta = 0.5", "Omega = 1");
    assert!(!driven.contains("beta"), "every beta replaced: {driven}");
    driven
}

#[test]
fn a_run_that_reaches_a_singular_configuration_stops_there_without_nan_rows() {
    let path = temp_model("driven_tilt.eom", &driven_tilt());
    let o = eom(&[
        "simulate",
        path.to_str().unwrap(),
        "--t-end",
        "3",
        "--samples",
        "31",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    let at: f64 = err
        .split("stopped at t = ")
        .nth(1)
        .and_then(|rest| rest.split(':').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("a time in {err}"));
    let singular = std::f64::consts::PI - 1.0;
    assert!(
        (at - singular).abs() < 1e-6,
        "stopped at {at}, not π − 1: {err}"
    );
    assert!(err.contains("sin(1 + Omega*t) = 0"), "{err}");
    let out = stdout(&o);
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    // The samples t = 0, 0.1, …, 2.1 come before π − 1; none after.
    assert_eq!(out.lines().count(), 1 + 22, "{out}");
}

#[test]
fn simulate_prints_the_specified_columns() {
    let o = eom(&[
        "simulate",
        "--t-end",
        "0.2",
        "--samples",
        "3",
        "--set",
        "m=0.6",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,psi,theta,phi,psi',theta',phi',psi'',theta'',phi'',N,F_u,F_v,I1,I2,I3"
    );
    assert_eq!(lines.count(), 3);
    let json = stdout(&eom(&["simulate", "--format", "json", "--samples", "2"]));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["model"], "Heavy symmetric top");
    assert!(v["stopped"].is_null());
    assert_eq!(v["rows"].as_array().unwrap().len(), 2);
}

#[test]
fn bad_usage_exits_2() {
    for args in [
        &["derive", "--format", "nope"][..],
        &["derive", "--only", "nope"],
        &["simulate", "--set", "nope=1"],
        &["simulate", "--set", "m=abc"],
        &["simulate", "--t-end", "-1"],
        &["derive", "/no/such/model.eom"],
    ] {
        let o = eom(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn output_goes_to_a_file_with_o() {
    let path = std::env::temp_dir().join(format!("eom-cli-out-{}.tex", std::process::id()));
    let o = eom(&["derive", "--format", "latex", "-o", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout.is_empty());
    assert!(std::fs::read_to_string(&path).unwrap().contains("\\boxed"));
}

#[test]
fn help_explains_the_flags() {
    let help = stdout(&eom(&["simulate", "--help"]));
    for flag in [
        "--set",
        "--init",
        "--t-end",
        "--samples",
        "--rtol",
        "--atol",
        "--format",
        "--plot",
        "--output",
    ] {
        assert!(help.contains(flag), "{flag} missing from --help");
    }
}

#[test]
fn derive_on_one_basis_writes_every_vector_with_its_unit_vectors() {
    let o = eom(&["derive", "--basis", "b"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains("both resolved on the basis b (u\u{302}, w\u{302}, z\u{302}₁)"),
        "{out}"
    );
    // v̂ is still named where the document names bases and unit vectors
    // (the rotation diagram, the basis the reactions are projected on,
    // the derivative of v̂ itself); no vector's value uses it.
    let v_hat = "v\u{302}";
    let named = out
        .replace("(u\u{302}, v\u{302}, z\u{302}₀)", "")
        .replace("dv\u{302}/dt", "")
        .replace("× v\u{302}", "");
    assert!(
        !named.contains(v_hat),
        "{}",
        named
            .lines()
            .filter(|l| l.contains(v_hat))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let default = stdout(&eom(&["derive"]));
    assert!(default.contains("l ψ̇² sin θ v\u{302}"), "the exam's a(G)");
    for section in ["kinetics", "actions"] {
        let only = stdout(&eom(&["derive", "--basis", "b", "--only", section]));
        assert!(
            !only.is_empty() && !only.contains(v_hat),
            "{section}: {only}"
        );
    }
    let json = stdout(&eom(&["derive", "--basis", "0", "--format", "json"]));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["resolved_on"]["frame"], "0");
}

#[test]
fn an_unknown_basis_is_a_usage_error_naming_the_frames() {
    let o = eom(&["derive", "--basis", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty(), "nothing on stdout");
    let err = stderr(&o);
    assert!(
        err.contains("eom::usage") && err.contains("`nope` is not a frame of the model"),
        "{err}"
    );
    assert!(err.contains("0, a, b, 1"), "the model's frames: {err}");
    let o = eom(&["derive", "--basis", "b", "--format", "rust"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(stderr(&o).contains("--format rust"), "{}", stderr(&o));
    let help = stdout(&eom(&["derive", "--help"]));
    assert!(help.contains("--basis <FRAME>"), "{help}");
}

/// A rotor on a ball joint whose axis keeps a constant tilt `beta` from the
/// vertical: det M = A C sin²β, singular for β = 0 whatever the state.
const TILT: &str = r#"model "Tilted rotor"

referential 0 (x0, y0, z0)
coordinates psi, phi
parameters m [kg], g [m/s^2], l [m], A [kg*m^2], C [kg*m^2], beta [rad]

frame a (u, v, z0)   = rotate 0 by psi about z0
frame b (u, w, z1)   = rotate a by beta about u
frame 1 (x1, y1, z1) = rotate b by phi about z1

point O fixed in 0

body 1 {
  mass m
  center G = O + l*z1
  inertia at O in 1 = diag(A, A, C)
}

gravity g along -z0
equations moment at O on z0, z1

values m = 0.5, g = 9.81, l = 0.04, A = 1.2e-3, C = 4e-4, beta = 0.5
initial psi' = 1, phi' = 150
"#;

/// Rows of a CSV table (the header line excluded).
fn data_rows(o: &Output) -> usize {
    stdout(o).lines().skip(1).count()
}

#[test]
fn a_mass_matrix_singular_for_the_parameter_values_stops_at_the_start() {
    let plot = std::env::temp_dir().join(format!("eom-cli-{}-c0.svg", std::process::id()));
    let o = eom(&["simulate", "--set", "C=0", "--plot", plot.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the mass matrix is singular for these values")
            && err.contains("det M = 0")
            && err.contains("C = 0")
            && err.contains("t = 0"),
        "{err}"
    );
    assert_eq!(data_rows(&o), 0, "no row: {}", stdout(&o));
    let tilt = temp_model("tilt.eom", TILT);
    let tilt = tilt.to_str().unwrap();
    let o = eom(&["simulate", tilt]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(data_rows(&o), 11);
    for beta in ["0", "3.141592653589793"] {
        let o = eom(&["simulate", tilt, "--set", &format!("beta={beta}")]);
        assert_eq!(o.status.code(), Some(1), "beta = {beta}: {}", stdout(&o));
        let err = stderr(&o);
        assert!(
            err.contains("singular for these values") && err.contains("sin(beta) = 0"),
            "beta = {beta}: {err}"
        );
        assert_eq!(data_rows(&o), 0, "{}", stdout(&o));
    }
    // Near the gimbal lock but not on it: the tapes, which divide by
    // sin θ exactly, still answer; the parameter test must not preempt them.
    let o = eom(&["simulate", "--init", "theta=1e-7", "--t-end", "0.1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // There M = diag(m l² sin²θ, m l²) is computed with sin²θ = 1 − cos²θ,
    // which is 0 in f64: M is not accurate enough there to tell (the rod
    // swings through θ = 0 at t ≈ 0.5, where the tapes stop the run).
    let pendulum = temp_model(
        "pendulum.eom",
        include_str!("../../../models/spherical_pendulum.eom"),
    );
    let o = eom(&[
        "simulate",
        pendulum.to_str().unwrap(),
        "--init",
        "theta=1e-9,psi'=0",
        "--t-end",
        "0.3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(data_rows(&o), 11);
}

#[test]
fn integrator_failures_are_sentences_with_the_right_time_and_no_rows() {
    let o = eom(&["simulate", "--t-end", "1e300"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial: {}", stdout(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the integrator reached its step limit (100001 steps) at t = 79.7")
            && err.contains("--t-end")
            && !err.contains("MaxNumStepReached"),
        "{err}"
    );
    let o = eom(&["simulate", "--init", "phi'=1e300"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing partial: {}", stdout(&o));
    let err = stderr(&o);
    assert!(
        err.contains("t = 0") && err.contains("step size") && !err.contains("StepSizeUnderflow"),
        "{err}"
    );
    let o = eom(&["simulate", "--t-end", "1e300", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty(), "{}", stdout(&o));
}

#[test]
fn a_table_too_large_for_memory_is_refused_before_integrating() {
    let o = eom(&["simulate", "--samples", "100000000"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let err = stderr(&o);
    assert!(
        err.contains("eom::usage") && err.contains("--samples") && err.contains("at most"),
        "{err}"
    );
}

#[test]
fn a_model_value_that_is_not_a_finite_f64_is_bad_input_naming_it() {
    let text = heavy_top().replace("m = 0.5", "m = 1e400");
    let line = text.lines().position(|l| l.contains("m = 1e400")).unwrap() + 1;
    let path = temp_model("huge_mass.eom", &text);
    let o = eom(&["simulate", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "{}", stdout(&o));
    let err = stderr(&o);
    assert!(
        err.contains("parameter `m` = 1e400 is not a finite number"),
        "{err}"
    );
    assert!(err.contains(&format!("huge_mass.eom:{line}:")), "{err}");
    let text = heavy_top().replace("phi' = 150", "phi' = -2.5e999");
    let path = temp_model("huge_rate.eom", &text);
    let o = eom(&["simulate", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let err = stderr(&o);
    assert!(
        err.contains("initial value `phi'` = -2.5e999 is not a finite number"),
        "{err}"
    );
    let o = eom(&["simulate", "--set", "m=1e400"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`m` = 1e400 is not a finite number"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn simulate_usage_errors_say_what_to_do() {
    let cases: &[(&[&str], &[&str], &[&str])] = &[
        (
            &["--set", "psi=1"],
            &["`psi` is a coordinate: set its initial value with --init psi="],
            &[],
        ),
        (&["--set", "psi'=1"], &["`psi'`", "--init psi'="], &[]),
        (
            &["--init", "m=1"],
            &["`m` is a parameter: use --set m="],
            &[],
        ),
        (&["--set", "N=1"], &["`N`", "unknown"], &[]),
        (
            &["--set", "nope=1"],
            &["`nope` is not a parameter", "m, g, l, A, C"],
            &[],
        ),
        (
            &["--init", "nope=1"],
            &["`nope` is not a coordinate", "psi, theta, phi"],
            &[],
        ),
        (&["--init", "theta''=1"], &["`theta''`"], &[]),
        (&["--set", "m=1,m=2"], &["`m`", "twice"], &[]),
        (&["--set", "m=1", "--set", "m=2"], &["`m`", "twice"], &[]),
        (&["--init", "theta=1,theta=0.5"], &["`theta`", "twice"], &[]),
        (
            &["--t-end", "-1"],
            &["--t-end must be positive"],
            &["--samples", "unexpected"],
        ),
        (
            &["--t-end", "0"],
            &["--t-end must be positive"],
            &["--samples"],
        ),
        (&["--t-end", "inf"], &["--t-end"], &["--samples"]),
        (
            &["--samples", "1"],
            &["--samples must be at least 2"],
            &["--t-end"],
        ),
        (
            &["--samples", "-3"],
            &["--samples must be at least 2"],
            &["--t-end"],
        ),
        (
            &["--rtol", "-1e-6"],
            &["--rtol must be positive"],
            &["--atol"],
        ),
        (&["--atol", "0"], &["--atol must be positive"], &["--rtol"]),
    ];
    for (args, wanted, unwanted) in cases {
        let o = eom(&[&["simulate"][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
        let err = stderr(&o);
        assert!(err.contains("eom::usage"), "{args:?}: {err}");
        for w in *wanted {
            assert!(err.contains(w), "{args:?}: `{w}` missing from {err}");
        }
        for u in *unwanted {
            assert!(!err.contains(u), "{args:?}: `{u}` in {err}");
        }
    }
    // Negative numbers are values, not flags.
    let o = eom(&["simulate", "--init", "theta=-0.5", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn the_tip_is_seen_from_above_whatever_the_direction_of_gravity() {
    let svg_labels = |model: Option<&str>, name: &str| {
        let plot = std::env::temp_dir().join(format!("eom-cli-{}-{name}.svg", std::process::id()));
        let mut args = vec![
            "simulate",
            "--samples",
            "5",
            "--plot",
            plot.to_str().unwrap(),
        ];
        args.extend(model);
        let o = eom(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let svg = std::fs::read_to_string(&plot).unwrap();
        svg.lines()
            .map(|l| l.trim().to_string())
            .collect::<Vec<_>>()
    };
    // The mass center's axes are in m (issue 18).
    let lines = svg_labels(None, "z0-up");
    assert!(lines.iter().any(|l| l == "x0 [m]") && lines.iter().any(|l| l == "y0 [m]"));
    let sideways = heavy_top().replace("gravity g along -z0", "gravity g along -x0");
    let path = temp_model("gravity_x0.eom", &sideways);
    let lines = svg_labels(Some(path.to_str().unwrap()), "x0-up");
    assert!(
        lines.iter().any(|l| l == "y0 [m]") && lines.iter().any(|l| l == "z0 [m]"),
        "the plane normal to x0"
    );
    assert!(
        !lines.iter().any(|l| l == "x0 [m]"),
        "x0 is up: not an axis"
    );
}

/// A short run says nothing on stderr (progress waits for a run's first
/// second; its lines are tested in eom-sim's `progress`), and a long one's
/// stdout is the table alone.
#[test]
fn a_short_run_is_quiet_and_stdout_holds_only_the_table() {
    let short = eom(&["simulate"]);
    assert_eq!(short.status.code(), Some(0));
    assert!(stderr(&short).is_empty(), "{}", stderr(&short));
    let long = eom(&["simulate", "--t-end", "10", "--samples", "200000"]);
    assert_eq!(long.status.code(), Some(0), "{}", stderr(&long));
    let out = stdout(&long);
    assert!(!out.contains('\r'));
    assert_eq!(out.lines().count(), 1 + 200_000);
}

/// A system's JSON is its outline: `--only` keeps one section (none for
/// the approximations a system does not have), `--basis` says its frame;
/// the generated Rust of a system is printed, with chosen speeds too.
#[test]
fn a_system_derives_to_json_by_section_and_on_a_basis() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/systems/double_pendulum.eom"
    );
    let sections = [
        "kinematics",
        "kinetics",
        "actions",
        "equations",
        "integrals",
        "reactions",
        "approximations",
        "solved",
    ];
    for section in sections {
        let o = eom(&["derive", model, "--format", "json", "--only", section]);
        assert_eq!(o.status.code(), Some(0), "{section}: {}", stderr(&o));
        let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
        assert_eq!(json["title"], "Double pendulum");
        let names: Vec<&str> = json["sections"]
            .as_array()
            .expect("sections")
            .iter()
            .map(|s| s["name"].as_str().expect("a name"))
            .collect();
        let expected: &[&str] = if section == "approximations" {
            &[]
        } else {
            &[section]
        };
        assert_eq!(names, expected, "--only {section}");
    }
    let o = eom(&["derive", model, "--format", "json", "--basis", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(
        json["resolved_on"],
        serde_json::json!({ "frame": "1", "unit_vectors": ["x1", "y1", "z0"] })
    );
    let rust = eom(&["derive", model, "--format", "rust"]);
    assert_eq!(rust.status.code(), Some(0), "{}", stderr(&rust));
    assert!(stdout(&rust).contains("pub fn accelerations"));
    let euler = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/systems/euler_equations.eom"
    );
    // With chosen speeds the state is [q, u]: the module has the speeds
    // and the kinematic equations.
    let rust = eom(&["derive", euler, "--format", "rust"]);
    assert_eq!(rust.status.code(), Some(0), "{}", stderr(&rust));
    let module = stdout(&rust);
    assert!(module.contains("pub const SPEEDS: [&str; NU] = [\"w1\", \"w2\", \"w3\"];"));
    assert!(module.contains("pub fn rates("));
}

/// A system whose speeds are the coordinates' rates simulates with the
/// columns CLI.md gives a single body (t, q, q', q'', the unknowns, the
/// integrals), as CSV, JSON and a plot; a system with chosen speeds with
/// the speeds and their derivatives before the rates; a constrained one
/// with version 1's columns, refusing a dependent rate that disagrees
/// with the constraints.
#[test]
fn a_system_simulates_with_the_specified_columns() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/systems/double_pendulum.eom"
    );
    let o = eom(&["simulate", model, "--t-end", "0.2", "--samples", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    assert_eq!(lines.next().unwrap(), "t,q1,q2,q1',q2',q1'',q2'',X,Y,I1");
    assert_eq!(lines.count(), 3);
    let o = eom(&["simulate", model, "--format", "json", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["model"], "Double pendulum");
    assert_eq!(
        v["columns"],
        serde_json::json!(["t", "q1", "q2", "q1'", "q2'", "q1''", "q2''", "X", "Y", "I1"])
    );
    assert!(v["stopped"].is_null());
    assert_eq!(v["rows"].as_array().unwrap().len(), 2);
    assert_eq!(v["integrals"][0]["name"], "I1");
    let plot = std::env::temp_dir().join(format!("eom-system-{}.svg", std::process::id()));
    let o = eom(&["simulate", model, "--plot", plot.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&plot).unwrap();
    let _ = std::fs::remove_file(&plot);
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);

    let speeds = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/systems/euler_equations.eom"
    );
    let header = |o: &std::process::Output| stdout(o).lines().next().unwrap_or("").to_string();
    let o = eom(&["simulate", speeds, "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        header(&o),
        "t,psi,theta,phi,w1,w2,w3,w1',w2',w3',psi',theta',phi',I1,I2"
    );
    let o = eom(&["simulate", speeds, "--format", "json", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["columns"][4], "w1");
    assert_eq!(v["columns"][7], "w1'");
    // A speed's initial value from the command line.
    let o = eom(&["simulate", speeds, "--init", "w1=0.25", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first: Vec<String> = stdout(&o)
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    assert_eq!(first[4].parse::<f64>().unwrap(), 0.25);
    // A speed and a rate at once: which one the start follows is unclear.
    let o = eom(&["simulate", speeds, "--init", "w1=0.25,psi'=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(
        stderr(&o).contains("either in the speeds or in the rates"),
        "{}",
        stderr(&o)
    );

    // Constraints without `speeds`: version 1's columns, every rate and
    // acceleration, the dependent ones from the constraints.
    let rolling = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/constraints/rolling_disc.eom"
    );
    let o = eom(&["simulate", rolling, "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let columns = header(&o);
    // Then the contact's unknowns, when the model asks for them.
    assert!(
        columns
            .starts_with("t,x,y,psi,theta,phi,x',y',psi',theta',phi',x'',y'',psi'',theta'',phi'',"),
        "{columns}"
    );
    assert!(columns.ends_with(",I1"), "{columns}");
    // x' = r φ̇ cos ψ = 0.1·20 at the start: 2 agrees, 1 does not.
    let o = eom(&["simulate", rolling, "--init", "x'=2", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = eom(&["simulate", rolling, "--init", "x'=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    let e = stderr(&o);
    assert!(e.contains("`x'` = 1 disagrees with the constraints"), "{e}");
    assert!(e.contains("the constraint `rolling 1 on 0 at P"), "{e}");
    assert!(e.contains(", along x0`"), "{e}");
    let plot = std::env::temp_dir().join(format!("eom-rolling-{}.svg", std::process::id()));
    let o = eom(&["simulate", rolling, "--plot", plot.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&plot).unwrap();
    let _ = std::fs::remove_file(&plot);
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
}

/// The bicycle keeps its dependent speeds implicit: it simulates, and its
/// generated solver solves them (and the multipliers) at every call.
#[test]
fn dependent_speeds_kept_implicit_simulate_and_generate() {
    let bicycle = concat!(env!("CARGO_MANIFEST_DIR"), "/../../benches/bicycle.eom");
    let out = eom(&["derive", "--format", "rust", bicycle]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let module = stdout(&out);
    for item in [
        "pub fn on_constraints(",
        "pub fn constraint_rows_rate(",
        "pub fn solve_linear<",
    ] {
        assert!(module.contains(item), "no `{item}` in the generated module");
    }
    let simulated = eom(&["simulate", bicycle, "--t-end", "0.5", "--samples", "3"]);
    assert_eq!(simulated.status.code(), Some(0), "{}", stderr(&simulated));
    assert_eq!(stdout(&simulated).lines().count(), 4);
}

/// Its linearization is numeric: `eom stability` sweeps the forward speed
/// and finds a stable window between the capsize and weave speeds, and the
/// document says why the section has no closed form.
#[test]
fn the_bicycle_is_linearized_numerically() {
    let bicycle = concat!(env!("CARGO_MANIFEST_DIR"), "/../../benches/bicycle.eom");
    let out = eom(&["stability", bicycle, "--sweep", "speed=0:10:11"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    let verdicts: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(verdicts.len(), 11);
    assert_eq!(verdicts[0], "unstable", "{text}");
    assert!(verdicts.contains(&"stable"), "{text}");
    assert_eq!(*verdicts.last().unwrap(), "unstable", "{text}");
    let json = eom(&["stability", bicycle, "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(
        doc["variables"],
        serde_json::json!(["roll", "steer", "roll'", "steer'", "rspin'"])
    );
    let derived = eom(&["derive", bicycle, "--only", "linearization"]);
    assert_eq!(derived.status.code(), Some(0), "{}", stderr(&derived));
    assert!(stdout(&derived).contains("linearizes the integrated equations numerically"));
}

/// The published benchmark (Meijaard, Papadopoulos, Ruina and Schwab,
/// Proc. R. Soc. A 463, 2007): `benches/benchmark_bicycle.eom`, written
/// from its Table 1 in this language, gives its eigenvalues at v = 5 m/s
/// and its weave and capsize speeds (printed by `--plot`, each refined
/// between the swept values) to the published digits.
#[test]
fn the_benchmark_bicycle_has_the_published_eigenvalues_and_speeds() {
    let bicycle = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../benches/benchmark_bicycle.eom"
    );
    let out = eom(&["stability", bicycle, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let row = &doc["rows"][0];
    assert_eq!(row["verdict"], "stable");
    let published = [
        (-14.0783896927982, 0.0),
        (-0.77534188219585, -4.46486771378823),
        (-0.77534188219585, 4.46486771378823),
        (-0.32286642900409, 0.0),
    ];
    let roots = row["eigenvalues"].as_array().unwrap();
    assert_eq!(roots.len(), published.len(), "{roots:?}");
    for (root, (re, im)) in roots.iter().zip(published) {
        let (r, i) = (root[0].as_f64().unwrap(), root[1].as_f64().unwrap());
        assert!(
            (r - re).hypot(i - im) < 1e-9 * 14.1,
            "{r} + {i} i against the published {re} + {im} i"
        );
    }
    let svg = std::env::temp_dir().join(format!("eom-benchmark-{}.svg", std::process::id()));
    let sweep = eom(&[
        "stability",
        bicycle,
        "--sweep",
        "v=0:10:21",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(sweep.status.code(), Some(0), "{}", stderr(&sweep));
    let speeds: Vec<f64> = stderr(&sweep)
        .lines()
        .map(|l| {
            let value = l.split('≈').nth(1).unwrap().split(':').next().unwrap();
            value.trim().parse().unwrap()
        })
        .collect();
    assert_eq!(speeds.len(), 2, "{}", stderr(&sweep));
    for (speed, published) in speeds.iter().zip([4.29238253634111, 6.02426201538837]) {
        assert!(
            (speed - published).abs() < 1e-9 * published,
            "{speed} against the published {published}"
        );
    }
    let _ = std::fs::remove_file(svg);
}
