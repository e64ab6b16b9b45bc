//! Issue 18's messages on version 1: an unknown inside a torque is
//! reported at the torque, with a hint that leads to a model that derives;
//! a unit symbol that is also a parameter's name is spelled out; a
//! dimension error inside one `check` fails that check while the others
//! still report.

use std::process::{Command, Output};

fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(args)
        .output()
        .expect("eom runs")
}

fn write(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("eom-messages-v1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// A top whose spin is imposed at the rate Omega by a motor of unknown
/// torque Gam.
const MOTOR: &str = r#"model "Top spun by a motor"
referential 0 (x0, y0, z0)
coordinates psi, theta
parameters m [kg], g [m/s^2], l [m], A [kg*m^2], C [kg*m^2], Omega [1/s]
unknowns N [N], F_u [N], F_v [N], Gam [N*m]
frame a (u, v, z0)   = rotate 0 by psi about z0
frame b (u, w, z1)   = rotate a by theta about u
frame 1 (x1, y1, z1) = rotate b by Omega*t about z1
point O fixed in 0
body 1 {
  mass m
  center G = O + l*z1
  inertia at O in 1 = diag(A, A, C)
}
joint spherical at O between 0 and 1 reaction N*z0 + F_u*u + F_v*v
gravity g along -z0
torque motor on 1 = Gam*z1
equations moment at O on z0, u
"#;

#[test]
fn an_unknown_in_a_torque_is_reported_at_the_torque() {
    let o = eom(&["derive", &write("motor.eom", MOTOR)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("torque `motor`"), "{err}");
    // The caret is on the torque's line (17), the projections related.
    assert!(err.contains(":17:1]"), "{err}");
    assert!(err.contains("this torque has an unknown"), "{err}");
    assert!(err.contains("projected here"), "{err}");
    assert!(err.contains("`u`") && err.contains("`w`"), "{err}");
    // The hint's model: without the torque, projected on u and w.
    let remedy = MOTOR
        .replace("torque motor on 1 = Gam*z1\n", "")
        .replace(", Gam [N*m]", "")
        .replace("on z0, u", "on u, w");
    let o = eom(&["derive", &write("remedy.eom", &remedy)]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

const PENDULUM: &str = r#"model "Pendulum"
referential 0 (x0, y0, z0)
coordinates theta
parameters m [kg], g [m/s^2], l [m], J [kg*m^2]
unknowns R_x [N], R_y [N], R_z [N]
frame 1 (x0, y1, z1) = rotate 0 by theta about x0
point O fixed in 0
body 1 {
  mass m
  center G = O - l*z1
  inertia at O in 1 = diag(J, J, 0)
}
joint spherical at O between 0 and 1 reaction R_x*x0 + R_y*y0 + R_z*z0
gravity g along -z0
check equation J*theta'' = -m*g*l*sin(theta)
check equation J*theta'' = -m*g*sin(theta)
check integral T(1) + theta
check integral T(1) + V(1)
"#;

#[test]
fn checks_with_dimension_errors_fail_alone_and_units_are_unambiguous() {
    let o = eom(&["check", &write("pendulum.eom", PENDULUM)]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("line 15: holds"), "{out}");
    assert!(out.contains("line 16: fails"), "{out}");
    // m is a parameter: the metre is named.
    assert!(out.contains("a factor m (metre) is missing"), "{out}");
    assert!(out.contains("line 17: fails"), "{out}");
    assert!(out.contains("a dimension error at `theta`"), "{out}");
    assert!(out.contains("line 18: holds"), "{out}");
    assert!(out.contains("2 passed, 2 failed"), "{out}");
}

/// A dimension error outside a check is still an input error.
#[test]
fn a_dimension_error_outside_a_check_is_an_input_error() {
    let text = PENDULUM.replace("center G = O - l*z1", "center G = O - l*theta*z1 - z1");
    let o = eom(&["check", &write("bad.eom", &text)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("eom::unit_mismatch"));
}
