//! Issue 18's command-line findings on version 1: `--plot` writes SVG
//! only, the progress line leaves nothing behind, JSON fields hold data,
//! and the plot's tip panel traces something and says its units.

use std::path::PathBuf;
use std::process::{Command, Output};

fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(args)
        .output()
        .expect("eom runs")
}

fn model(name: &str) -> String {
    format!("{}/../../models/{name}.eom", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-cli-v1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// What a terminal shows of stderr: each line from its last carriage
/// return on.
fn visible(stderr: &[u8]) -> String {
    String::from_utf8_lossy(stderr)
        .split_inclusive('\n')
        .map(|line| line.rsplit('\r').next().unwrap_or(line))
        .collect()
}

#[test]
fn a_plot_in_another_format_is_refused_before_the_run() {
    for name in ["out.png", "out.pdf", "out"] {
        let path = scratch(name);
        let o = eom(&[
            "simulate",
            &model("heavy_top"),
            "--plot",
            path.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("eom::usage") && err.contains("SVG"), "{err}");
        assert!(o.stdout.is_empty(), "{name}: the run went on");
        assert!(!path.exists(), "{name} written");
    }
    let path = scratch("upper.SVG");
    let o = eom(&[
        "simulate",
        &model("heavy_top"),
        "--plot",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(std::fs::read_to_string(&path).unwrap().starts_with("<svg"));
}

/// A run long enough to show progress ends with the line blanked: the
/// terminal shows nothing of it.
#[test]
fn the_progress_line_is_cleared_when_the_run_ends() {
    let o = eom(&["simulate", "--t-end", "10", "--samples", "200000"]);
    assert_eq!(o.status.code(), Some(0));
    let shown = visible(&o.stderr);
    assert!(shown.trim().is_empty(), "left on the terminal: {shown:?}");
    assert!(!String::from_utf8_lossy(&o.stderr).contains('\n'));
}

#[test]
fn json_energy_fields_hold_data() {
    let o = eom(&["derive", &model("rotating_shaft_rod"), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let energy = &json["integrals"]["energy"];
    assert_eq!(energy["working_loads"], serde_json::json!([]));
    assert_eq!(energy["conservative_loads"], serde_json::json!(["gravity"]));
    assert_eq!(
        energy["imposed_motions"],
        serde_json::json!([{ "rotation": "a", "constant_rate": true }])
    );
    let origins: Vec<&str> = json["integrals"]["first_integrals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["origin"].as_str().unwrap())
        .collect();
    assert_eq!(origins, ["jacobi"]);
    let o = eom(&["derive", &model("torsion_pendulum"), "--format", "json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        json["integrals"]["energy"]["conservative_loads"],
        serde_json::json!(["gravity", "spring"])
    );
}

/// The body held at its mass center plots the tip of its axis z1 (a
/// curve, not one point); the top plots its mass center, in metres.
#[test]
fn the_tip_panel_traces_the_axis_and_says_its_units() {
    let path = scratch("free.svg");
    let o = eom(&[
        "simulate",
        &model("torque_free_body"),
        "--plot",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("x0 component of z1"), "no axis label");
    assert!(svg.contains("tip of z1"), "no caption");
    let path = scratch("top.svg");
    let o = eom(&[
        "simulate",
        &model("heavy_top"),
        "--plot",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("x0 [m]") && svg.contains("y0 [m]"), "no units");
}
