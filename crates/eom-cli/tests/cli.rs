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
fn a_singular_start_exits_1_without_nan_rows() {
    let o = eom(&["simulate", "--init", "theta=0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!stdout(&o).contains("NaN"));
    let err = stderr(&o);
    assert!(err.contains("theta") && err.contains("t = 0"), "{err}");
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
