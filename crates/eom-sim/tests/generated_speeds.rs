//! The generated Rust of systems whose state is (q, u), compiled and run:
//! its `initial_state` is the simulator's, and fourth-order Runge–Kutta on
//! its `rhs` gives the state that the same steps on the interpreted tapes
//! give (the same operations, so to rounding of the last bits), and that
//! the adaptive integrator reaches at rtol 1e-12 (to 1e-10). Euler's
//! equations (chosen speeds), the rolling disc (constraints) and the
//! spacecraft with its wheel in 4 chosen speeds (beyond three, M u' = f
//! solved numerically by both paths). Needs
//! `rustc`, as the generated modules' other tests do.

use std::path::PathBuf;
use std::process::Command;

use eom_mech::{SystemDerivation, Worked};
use eom_sim::{simulate, NumericModel, RunOptions, Settings};

fn model(relative: &str) -> SystemDerivation {
    let path = format!("{}/../../models/{relative}.eom", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read(&path).unwrap();
    let checked = eom_lang::load(&path, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    match eom_mech::derive_worked(&model).unwrap() {
        Worked::System(s) => *s,
        Worked::Exam(_) => panic!("{relative} is a system"),
    }
}

/// The steps of RK4, written once for both paths: `f` is the right-hand
/// side, the harness's `rhs` or the interpreter's.
const RK4: &str = "fn rk4(f: &dyn Fn(&[f64]) -> Vec<f64>, y: &[f64], h: f64) -> Vec<f64> {
    let shifted = |k: &[f64], c: f64| -> Vec<f64> { y.iter().zip(k).map(|(a, b)| a + c * b).collect() };
    let k1 = f(y);
    let k2 = f(&shifted(&k1, h / 2.0));
    let k3 = f(&shifted(&k2, h / 2.0));
    let k4 = f(&shifted(&k3, h));
    (0..y.len())
        .map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}
";

fn rk4(f: &dyn Fn(&[f64]) -> Vec<f64>, y: &[f64], h: f64) -> Vec<f64> {
    let shifted =
        |k: &[f64], c: f64| -> Vec<f64> { y.iter().zip(k).map(|(a, b)| a + c * b).collect() };
    let k1 = f(y);
    let k2 = f(&shifted(&k1, h / 2.0));
    let k3 = f(&shifted(&k2, h / 2.0));
    let k4 = f(&shifted(&k3, h));
    (0..y.len())
        .map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// Compiles the module with a harness that prints its initial state, then
/// the state after `steps` RK4 steps of `h` (time-independent models: the
/// harness calls `rhs` at t = 0, as the interpreted steps do).
fn run_generated(name: &str, module: &str, h: f64, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("generated_speeds")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("model.rs"), module).unwrap();
    let main = format!(
        "mod model {{\n    include!(\"model.rs\");\n}}\nuse model::*;\n\n{RK4}\nfn main() {{
    let p = Params::default();
    let y0 = initial_state(&p).unwrap();
    let show = |y: &[f64]| println!(\"{{}}\", y.iter().map(|x| format!(\"{{x:?}}\")).collect::<Vec<_>>().join(\" \"));
    show(&y0);
    let f = |y: &[f64]| rhs(&p, 0.0, &y.try_into().unwrap()).unwrap().to_vec();
    let mut y = y0.to_vec();
    for _ in 0..{steps} {{
        y = rk4(&f, &y, {h:?});
    }}
    show(&y);
}}
"
    );
    let text = compile_and_run(&dir, &main);
    let mut lines = text.lines().map(|l| {
        l.split(' ')
            .map(|x| x.parse::<f64>().unwrap())
            .collect::<Vec<f64>>()
    });
    (lines.next().unwrap(), lines.next().unwrap())
}

/// Writes the harness `main` beside the module in `dir`, compiles it with
/// rustc and returns what it prints.
fn compile_and_run(dir: &std::path::Path, main: &str) -> String {
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let binary = dir.join("harness");
    let compiled = Command::new("rustc")
        .args(["--edition", "2021", "-O", "-o"])
        .arg(&binary)
        .arg(dir.join("main.rs"))
        .output()
        .expect("rustc runs");
    assert!(
        compiled.status.success(),
        "{}",
        String::from_utf8_lossy(&compiled.stderr)
    );
    let out = Command::new(&binary).output().expect("the harness runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn check(relative: &str, h: f64, steps: usize) {
    check_derivation(relative, &model(relative), h, steps);
}

fn check_derivation(relative: &str, d: &SystemDerivation, h: f64, steps: usize) {
    let module = eom_emit::rust::rust_module(d, &eom_emit::rust::RustOptions::default());
    let name = relative.replace('/', "-");
    let (initial, last) = run_generated(&name, &module, h, steps);
    let numeric = NumericModel::new(d, &Settings::default()).unwrap();
    let y0 = numeric.initial_state();
    assert_eq!(initial, y0, "{relative}: the initial state (q, u)");
    let n = numeric.dimension();
    let interpreted = |y: &[f64]| -> Vec<f64> {
        let mut out = numeric.rates(0.0, y).unwrap();
        out.extend(numeric.accelerations(0.0, y).unwrap());
        assert_eq!(out.len(), y.len());
        out
    };
    let mut y = y0.clone();
    for _ in 0..steps {
        y = rk4(&interpreted, &y, h);
    }
    let mut bits: f64 = 0.0;
    for (a, b) in last.iter().zip(&y) {
        bits = bits.max((a - b).abs() / b.abs().max(1.0));
    }
    // The tapes are the generated code's operations; only a libm call could
    // round differently (std's sin and cos are the same functions). Beyond
    // three speeds both solve M u' = f by Cholesky, the generated code its
    // own and the simulator nalgebra's: the same to rounding.
    assert!(
        bits <= 1e-13,
        "{relative}: generated vs interpreted RK4 {bits:e}"
    );
    let t_end = h * steps as f64;
    let table = simulate(
        &numeric,
        &RunOptions {
            t_end,
            samples: 2,
            rtol: 1e-12,
            atol: 1e-12,
            progress: false,
        },
    )
    .unwrap();
    let row = table.rows.last().unwrap();
    // The table's q, then with chosen speeds u (rate speeds: the rates,
    // every coordinate's, the independent ones the state's speeds).
    let speeds: Vec<f64> = if d.solved.speeds.as_ref().unwrap().chosen {
        row[1 + n..1 + n + (last.len() - n)].to_vec()
    } else {
        let independent = &d.solved.speeds.as_ref().unwrap().independent;
        independent.iter().map(|&j| row[1 + n + j]).collect()
    };
    let adaptive: Vec<f64> = row[1..1 + n].iter().copied().chain(speeds).collect();
    let mut worst: f64 = 0.0;
    for (a, b) in last.iter().zip(&adaptive) {
        worst = worst.max((a - b).abs() / b.abs().max(1.0));
    }
    eprintln!(
        "{relative}: generated RK4 vs interpreted RK4 {bits:e}, vs adaptive rtol 1e-12 {worst:e}"
    );
    assert!(
        worst <= 1e-10,
        "{relative}: generated vs adaptive {worst:e}"
    );
}

#[test]
fn eulers_equations_generated_agree_with_the_interpreter() {
    check("systems/euler_equations", 1e-3, 2000);
}

#[test]
fn the_rolling_disc_generated_agrees_with_the_interpreter() {
    // φ̇ = 20: a step of 1e-4 keeps RK4's error near 1e-12 over 1 s.
    check("constraints/rolling_disc", 1e-4, 10_000);
}

#[test]
fn four_chosen_speeds_generated_agree_with_the_interpreter() {
    // The spacecraft with its wheel in the body's angular velocity
    // components and the wheel's rate: 4 speeds, so M u' = f is solved
    // numerically, by the generated module's Cholesky and by the
    // simulator's.
    let path = format!(
        "{}/../../models/systems/spacecraft_wheel.eom",
        env!("CARGO_MANIFEST_DIR")
    );
    let text: String = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("check equation"))
        .map(|l| {
            if l.starts_with("joint revolute at O between 1 and 2") {
                format!("{l}\nspeeds w1 = dot(omega(1), xb), w2 = dot(omega(1), y1), w3 = dot(omega(1), z1), w4 = beta'\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let checked = eom_lang::load("spacecraft_speeds.eom", text.as_bytes())
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    let Worked::System(d) = eom_mech::derive_worked(&model).unwrap() else {
        panic!("a system");
    };
    assert!(
        d.solved.accelerations().is_none(),
        "4 speeds: no closed form"
    );
    check_derivation("systems/spacecraft_speeds", &d, 1e-2, 2000);
}

/// The generated Rust of a bicycle of `benches/`, whose dependent speeds
/// are kept implicit (`on_constraints`, the accelerations with the
/// multipliers, Ḃ and ḃ from tangent tapes), run from the simulator's
/// initial state (its holonomic coordinate solved): RK4 on its `rhs` gives
/// the state that RK4 on the interpreter gives (nalgebra's LU against the
/// generated elimination, and forward-mode evaluation against the
/// printed tangent tapes: the same to rounding).
fn check_implicit(name: &str, h: f64, steps: usize) {
    let path = format!("{}/../../benches/{name}.eom", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read(&path).unwrap();
    let checked = eom_lang::load(&path, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let lowered = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    let Worked::System(d) = eom_mech::derive_worked(&lowered).unwrap() else {
        panic!("{name} is a system")
    };
    assert!(d.solved.constraint.is_some(), "{name}: kept implicit");
    let module = eom_emit::rust::rust_module(&*d, &eom_emit::rust::RustOptions::default());
    let numeric = NumericModel::new(&*d, &Settings::default()).unwrap();
    let y0 = numeric.initial_state();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("generated_speeds")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("model.rs"), module).unwrap();
    let start: Vec<String> = y0.iter().map(|x| format!("{x:?}")).collect();
    let main = format!(
        "#![allow(dead_code)]\nmod model {{\n    include!(\"model.rs\");\n}}\nuse model::*;\n\n{RK4}\nfn main() {{
    let p = Params::default();
    let f = |y: &[f64]| rhs(&p, 0.0, &y.try_into().unwrap()).unwrap().to_vec();
    let mut y = vec![{}];
    for _ in 0..{steps} {{
        y = rk4(&f, &y, {h:?});
    }}
    println!(\"{{}}\", y.iter().map(|x| format!(\"{{x:?}}\")).collect::<Vec<_>>().join(\" \"));
}}
",
        start.join(", ")
    );
    let generated: Vec<f64> = compile_and_run(&dir, &main)
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let interpreted = |y: &[f64]| -> Vec<f64> {
        let mut out = numeric.rates(0.0, y).unwrap();
        out.extend(numeric.accelerations(0.0, y).unwrap());
        out
    };
    let mut y = y0.clone();
    for _ in 0..steps {
        y = rk4(&interpreted, &y, h);
    }
    let n = numeric.dimension();
    let dependent = &numeric_dependent(&d);
    let mut worst: f64 = 0.0;
    for (k, (a, b)) in generated.iter().zip(&y).enumerate() {
        // The state's dependent speeds are the integrator's, never read:
        // both paths solve them again at every call.
        if k >= n && dependent.contains(&(k - n)) {
            continue;
        }
        worst = worst.max((a - b).abs() / b.abs().max(1.0));
    }
    eprintln!("{name}: generated RK4 vs interpreted RK4 over {steps} steps: {worst:e}");
    assert!(worst <= 1e-12, "{name}: generated vs interpreted {worst:e}");
}

fn numeric_dependent(d: &SystemDerivation) -> Vec<usize> {
    d.solved.constraint.as_ref().unwrap().dependent.clone()
}

#[test]
fn the_bicycles_generated_agree_with_the_interpreter() {
    check_implicit("bicycle", 1e-3, 500);
    check_implicit("benchmark_bicycle", 1e-3, 500);
}
