//! The generators of the chain models of issue 16, shared by the
//! `chain` example (`benches/chain.rs`, which prints a model) and
//! `crates/eom-mech/examples/chain_growth.rs` (which measures how their
//! derivation grows with N): each returns the model's text.

use std::fmt::Write;

/// The 3-D chain of `n` links on ball joints.
pub fn spatial(n: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model \"Chain of {n} links on ball joints\"\n");
    let _ = writeln!(s, "referential 0 (x0, y0, z0)              # z0 up");
    let angles: Vec<String> = (1..=n).map(|i| format!("a{i}, b{i}, c{i}")).collect();
    let _ = writeln!(s, "coordinates {}", angles.join(", "));
    let _ = writeln!(
        s,
        "parameters m [kg], l [m], Ixx [kg*m^2], Iyy [kg*m^2], Izz [kg*m^2], g [m/s^2]\n"
    );
    for i in 1..=n {
        let p = i - 1;
        let _ = writeln!(
            s,
            "frame A{i} (x{p}, yA{i}, zA{i}) = rotate {p} by a{i} about x{p}"
        );
        let _ = writeln!(
            s,
            "frame B{i} (xB{i}, yA{i}, zB{i}) = rotate A{i} by b{i} about yA{i}"
        );
        let _ = writeln!(
            s,
            "frame {i} (x{i}, y{i}, zB{i}) = rotate B{i} by c{i} about zB{i}"
        );
    }
    let _ = writeln!(s, "\npoint P0 fixed in 0");
    for i in 1..n {
        let _ = writeln!(s, "point P{i} = P{} - l*zB{i}", i - 1);
    }
    for i in 1..=n {
        let _ = writeln!(
            s,
            "\nbody {i} {{\n  mass m\n  center G{i} = P{} - l/2*zB{i}\n  inertia at G{i} in {i} = diag(Ixx, Iyy, Izz)\n}}",
            i - 1
        );
    }
    let _ = writeln!(s);
    for i in 1..=n {
        let _ = writeln!(s, "joint spherical at P{} between {} and {i}", i - 1, i - 1);
    }
    let _ = writeln!(s, "gravity g along -z0\n");
    let _ = writeln!(s, "check integral T(all) + V(all)\n");
    let _ = writeln!(
        s,
        "values m = 1, l = 0.5, Ixx = 0.03, Iyy = 0.02, Izz = 0.01, g = 9.81"
    );
    let _ = writeln!(s, "initial a1 = 0.3, b1 = 0.2, c1' = 1");
    s
}

/// The planar chain of `n` uniform rods.
pub fn planar(n: usize) -> String {
    planar_chain(n, false)
}

/// The planar chain of [`planar`]; with `reaction`, the force of rod n − 1
/// on rod n (X, Y on rod n − 1's axes) is an unknown, found from rod n's
/// resultant (`equations of n resultant on …`): its value reads the
/// accelerations.
pub fn planar_chain(n: usize, reaction: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model \"Planar chain of {n} rods\"\n");
    let _ = writeln!(s, "referential 0 (x0, y0, z0)              # y0 up");
    let coordinates: Vec<String> = (1..=n).map(|i| format!("q{i}")).collect();
    let _ = writeln!(s, "coordinates {}", coordinates.join(", "));
    let _ = writeln!(s, "parameters m [kg], l [m], g [m/s^2]\n");
    if reaction {
        let _ = writeln!(s, "unknowns X [N], Y [N]\n");
    }
    for i in 1..=n {
        let _ = writeln!(
            s,
            "frame {i} (x{i}, y{i}, z0) = rotate {} by q{i} about z0",
            i - 1
        );
    }
    let _ = writeln!(s, "\npoint P0 fixed in 0");
    for i in 1..n {
        let _ = writeln!(s, "point P{i} = P{} + l*x{i}", i - 1);
    }
    for i in 1..=n {
        let _ = writeln!(
            s,
            "\nbody {i} {{\n  mass m\n  center G{i} = P{} + l/2*x{i}\n  inertia at G{i} in {i} = diag(0, m*l^2/12, m*l^2/12)\n}}",
            i - 1
        );
    }
    let _ = writeln!(s);
    for i in 1..=n {
        let joint = format!(
            "joint revolute at P{} between {} and {i} about z0",
            i - 1,
            i - 1
        );
        if reaction && i == n {
            let _ = writeln!(s, "{joint} reaction X*x{} + Y*y{}", n - 1, n - 1);
        } else {
            let _ = writeln!(s, "{joint}");
        }
    }
    let _ = writeln!(s, "gravity g along -y0\n");
    if reaction {
        let _ = writeln!(s, "equations of {n} resultant on x{}, y{}", n - 1, n - 1);
        let _ = writeln!(s, "method kane\n");
    }
    let _ = writeln!(s, "check integral T(all) + V(all)\n");
    let _ = writeln!(s, "values m = 1, l = 0.5, g = 9.81");
    let _ = writeln!(s, "initial q1 = 0.5");
    s
}
