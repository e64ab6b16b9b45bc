//! The generated Rust solver module: for every model it compiles with
//! `-D warnings` (std, and no_std with libm), computes what the derivation
//! says (against `Expr::eval`, to 1e-12, and bit for bit against the tape
//! it prints, run by eom-tape's interpreter; beyond three speeds, where it
//! solves M q'' = f by Cholesky, against nalgebra's LU to 1e-9, on the
//! systems with more than three coordinates and a 5-rod chain), survives
//! hostile names, detects singular states; the
//! heavy top's `rhs` costs at most 25 floating-point operations, counted in
//! the generated text; the same input gives the same bytes.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use eom_cas::{Expr, Symbol};
use eom_emit::rust::{rust_module, RustOptions};
use eom_mech::{Derivation, SystemDerivation, Worked};
use eom_tape::{program, Function, Program, Solution};

mod rust_support;
use rust_support::{count_flops, Random};

/// A model that uses names that are Rust keywords, names of the generated
/// code (`q`, `N`, `None`, `Ok`) and names that differ by case or by an
/// underscore only. The spin coordinate is `sin_q`, and `sin q` is the sine
/// of the nutation coordinate `q`.
const HOSTILE: &str = r#"model "Hostile names"
referential 0 (x0, y0, z0)
coordinates loop, q, sin_q
parameters type, fn, x_1, x1, a, A, Self
unknowns N, None, Ok
frame f (e1, e2, z0) = rotate 0 by loop about z0
frame b (e1, e3, z1) = rotate f by q about e1
frame 1 (e4, e5, z1) = rotate b by sin_q about z1
point O fixed in 0
body 1 {
  mass type
  center G = O + x_1*x1*z1
  inertia at O in 1 = diag(a, A, Self)
}
joint spherical at O between 0 and 1 reaction N*z0 + None*e1 + Ok*e2
gravity fn along -z0
equations moment at O on z0, e1, z1
values type = 0.5, fn = 9.81, x_1 = 0.2, x1 = 0.2, a = 1.2e-3, A = 1e-3, Self = 4e-4
initial q = 0.5, sin_q' = 150
"#;

/// A pendulum in a frame tilted by a parameter, driven by a torque that
/// depends on time and on the square root of a rate.
const TILTED: &str = r#"model "Tilted driven pendulum"
referential 0 (x0, y0, z0)
coordinates psi, theta
parameters m, g, l, tilt, k, w, c
frame t1 (x0, yt, zt) = rotate 0 by tilt about x0
frame a (u, v, zt) = rotate t1 by psi about zt
frame 1 (u, w1, z1) = rotate a by theta about u
point O fixed in 0
body 1 {
  mass m
  center G = O - l*z1
  inertia at G in 1 = diag(0, 0, 0)
}
gravity g along -z0
torque drive on 1 = (k*sin(w*t) - c*sqrt(1 + psi'^2)*psi')*zt
equations moment at O on zt, u
values m = 1, g = 9.81, l = 1, tilt = 0.3, k = 0.5, w = 2, c = 0.1
"#;

/// A point mass at its fixed point: the mass matrix is zero everywhere.
const DEGENERATE: &str = r#"model "Point mass at its pivot"
referential 0 (x0, y0, z0)
coordinates psi, theta
parameters m, g
unknowns R_u, R_w, R_z
frame a (u, v, z0) = rotate 0 by psi about z0
frame 1 (u, w, z1) = rotate a by theta about u
point O fixed in 0
body 1 {
  mass m
  center G = O
  inertia at G in 1 = diag(0, 0, 0)
}
joint spherical at O between 0 and 1 reaction R_u*u + R_w*w + R_z*z1
gravity g along -z0
equations moment at O on z0, u
values m = 1, g = 9.81
"#;

fn derive(name: &str, text: &[u8]) -> Derivation {
    let checked = eom_lang::load(name, text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every model of `models/`, by file stem.
fn models() -> &'static [(String, Derivation)] {
    static MODELS: OnceLock<Vec<(String, Derivation)>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "eom"))
            .collect();
        paths.sort();
        assert!(paths.len() >= 5, "{paths:?}");
        paths
            .iter()
            .map(|p| {
                let stem = p.file_stem().unwrap().to_string_lossy().to_string();
                (
                    stem,
                    derive(&p.display().to_string(), &std::fs::read(p).unwrap()),
                )
            })
            .collect()
    })
}

/// Every system of `models/systems/` whose speeds are the rates (the
/// generated code integrates q and q̇), by file stem.
fn systems() -> &'static [(String, SystemDerivation)] {
    static SYSTEMS: OnceLock<Vec<(String, SystemDerivation)>> = OnceLock::new();
    SYSTEMS.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/systems");
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "eom"))
            .collect();
        paths.sort();
        let systems: Vec<(String, SystemDerivation)> = paths
            .iter()
            .filter_map(|p| {
                let name = p.display().to_string();
                let text = std::fs::read(p).unwrap();
                let checked = eom_lang::load(&name, &text).unwrap();
                let model = eom_mech::lower(&checked).unwrap();
                if model.speeds.is_some() {
                    return None;
                }
                let Worked::System(d) = eom_mech::derive_worked(&model).unwrap() else {
                    panic!("{name} is not a system");
                };
                Some((p.file_stem().unwrap().to_string_lossy().to_string(), *d))
            })
            .collect();
        assert!(systems.len() >= 4, "{}", systems.len());
        systems
    })
}

fn heavy_top() -> &'static Derivation {
    &models().iter().find(|(n, _)| n == "heavy_top").unwrap().1
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("rust_module")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `clippy-driver` when it runs (so clippy's default lints are checked
/// too), else `rustc`.
fn compiler() -> &'static str {
    static COMPILER: OnceLock<&'static str> = OnceLock::new();
    COMPILER.get_or_init(|| {
        let ok = Command::new("clippy-driver")
            .arg("-V")
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            "clippy-driver"
        } else {
            "rustc"
        }
    })
}

fn run(cmd: &mut Command) -> Result<String, String> {
    let out = cmd.output().map_err(|e| format!("{cmd:?}: {e}"))?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).to_string())
    } else {
        Err(format!(
            "{cmd:?} failed:\n{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The libm crate from cargo's registry (a dev-dependency, so cargo has
/// fetched it), compiled once into an rlib.
fn libm() -> Option<&'static Path> {
    static LIBM: OnceLock<Option<PathBuf>> = OnceLock::new();
    LIBM.get_or_init(|| {
        let home = std::env::var_os("CARGO_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))?;
        let mut sources: Vec<PathBuf> = std::fs::read_dir(home.join("registry/src"))
            .ok()?
            .flatten()
            .flat_map(|index| {
                std::fs::read_dir(index.path())
                    .into_iter()
                    .flatten()
                    .flatten()
            })
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("libm-0.2."))
            })
            .collect();
        sources.sort();
        let source = sources
            .pop()
            .expect("libm 0.2, a dev-dependency, is in cargo's registry");
        let out = scratch("libm");
        run(Command::new("rustc")
            .args([
                "--edition",
                "2021",
                "--crate-type",
                "rlib",
                "--crate-name",
                "libm",
            ])
            .args(["--cap-lints", "allow", "-C", "opt-level=1", "--out-dir"])
            .arg(&out)
            .arg(source.join("src/lib.rs")))
        .ok()?;
        Some(out.join("liblibm.rlib"))
    })
    .as_deref()
}

/// Compiles `module` as a library crate with `-D warnings`.
fn compile_library(name: &str, module: &str, libm: Option<&Path>) -> Result<(), String> {
    let dir = scratch(name);
    std::fs::write(dir.join("model.rs"), module).unwrap();
    let header = if libm.is_some() {
        "//! A no_std crate with a generated module.\n#![no_std]\n"
    } else {
        "//! A crate with a generated module.\n"
    };
    std::fs::write(
        dir.join("lib.rs"),
        format!(
            "{header}#![deny(missing_docs)]\n/// The generated module.\npub mod model {{\n    include!(\"model.rs\");\n}}\n"
        ),
    )
    .unwrap();
    let mut cmd = Command::new(compiler());
    cmd.args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
        .arg("--out-dir")
        .arg(&dir)
        .arg(dir.join("lib.rs"));
    if let Some(rlib) = libm {
        cmd.arg("--extern").arg(format!("libm={}", rlib.display()));
    }
    run(&mut cmd).map(|_| ())
}

#[test]
fn every_model_compiles_without_warnings() {
    let mut failures = Vec::new();
    for (name, d) in models() {
        let text = rust_module(d, &RustOptions::default());
        if let Err(e) = compile_library(&format!("lib_{name}"), &text, None) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_system_compiles_without_warnings_and_computes_what_its_derivation_says() {
    let rlib = libm();
    let mut failures = Vec::new();
    for (name, d) in systems() {
        let text = rust_module(d, &RustOptions::default());
        if let Err(e) = compile_library(&format!("lib_system_{name}"), &text, None) {
            failures.push(e);
        }
        if let Some(rlib) = rlib {
            let text = rust_module(d, &RustOptions { libm: true });
            if let Err(e) = compile_library(&format!("libm_system_{name}"), &text, Some(rlib)) {
                failures.push(e);
            }
        }
        failures.extend(check_against_derivation(&format!("system_{name}"), d));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn every_model_compiles_in_no_std_with_libm() {
    let Some(rlib) = libm() else {
        eprintln!("libm 0.2 is not in cargo's registry: the no_std compile is skipped");
        return;
    };
    let mut failures = Vec::new();
    for (name, d) in models() {
        let text = rust_module(d, &RustOptions { libm: true });
        assert!(!text.contains(".sin_cos()") && !text.contains(".sqrt()"));
        if let Err(e) = compile_library(&format!("libm_{name}"), &text, Some(rlib)) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// One evaluation point: parameter values, time, state.
struct Point {
    parameters: Vec<f64>,
    t: f64,
    state: Vec<f64>,
}

/// Random points away from singular states, plus one at θ = 0 for the
/// coordinate a singular factor depends on.
fn points(p: &Program, count: usize, seed: u64) -> Vec<Point> {
    let mut random = Random::new(seed);
    let n = p.coordinates.len();
    let mut out: Vec<Point> = (0..count)
        .map(|_| Point {
            parameters: p
                .parameters
                .iter()
                .map(|_| random.between(0.5, 2.0))
                .collect(),
            t: random.between(0.0, 3.0),
            state: (0..2 * n)
                .map(|i| {
                    if i < n {
                        random.between(0.3, 1.2) * if random.coin() { 1.0 } else { -1.0 }
                    } else {
                        random.between(-3.0, 3.0)
                    }
                })
                .collect(),
        })
        .collect();
    if let Some(c) = p.singular_factors.iter().find_map(|f| f.coordinate.clone()) {
        let i = p.coordinates.iter().position(|x| *x == c).unwrap();
        let mut singular = out[0].state.clone();
        singular[i] = 0.0;
        let angle = |s: f64| {
            let mut v = singular.clone();
            v[i] = s;
            v
        };
        for s in [0.0, std::f64::consts::FRAC_PI_2] {
            out.push(Point {
                parameters: out[0].parameters.clone(),
                t: out[0].t,
                state: angle(s),
            });
        }
    }
    out
}

fn array(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// A program that prints every function at every point, one line each:
/// `label v1 v2 …`, or `label singular FACTOR HINT` (`determinant` only
/// when the module has one: beyond three speeds it solves M q'' = f
/// numerically and has none).
fn harness(points: &[Point], determinant: bool) -> String {
    let mut main = String::from(
        "#![allow(clippy::all)]\nmod model {\n    include!(\"model.rs\");\n}\nuse model::*;\n\n",
    );
    main.push_str("fn show(label: &str, values: &[f64]) {\n    let items: Vec<String> = values.iter().map(|x| format!(\"{x:?}\")).collect();\n    println!(\"{label} {}\", items.join(\" \"));\n}\n\n");
    main.push_str("fn main() {\n");
    for (k, pt) in points.iter().enumerate() {
        let n = pt.state.len() / 2;
        main.push_str(&format!(
            "    {{\n        let p = Params::new(Parameters::from_values({}));\n        let t = {:?};\n        let state = {};\n        let q = {};\n        let qd = {};\n",
            array(&pt.parameters),
            pt.t,
            array(&pt.state),
            array(&pt.state[..n]),
            array(&pt.state[n..]),
        ));
        if determinant {
            main.push_str(&format!(
                "        show(\"{k} determinant\", &[determinant(&p, t, &q, &qd)]);\n"
            ));
        }
        main.push_str(&format!(
            "        let m = mass_matrix(&p, t, &q, &qd);\n        show(\"{k} mass_matrix\", &m.concat());\n        show(\"{k} forcing\", &forcing(&p, t, &q, &qd));\n        show(\"{k} first_integrals\", &first_integrals(&p, t, &q, &qd));\n        let e = energy(&p, t, &q, &qd);\n        show(\"{k} energy\", &[e.kinetic, e.potential]);\n        for (label, r) in [(\"accelerations\", accelerations(&p, t, &q, &qd).map(|a| a.to_vec())), (\"reactions\", reactions(&p, t, &q, &qd).map(|a| a.to_vec())), (\"rhs\", rhs(&p, t, &state).map(|a| a.to_vec()))] {{\n            match r {{\n                Ok(v) => show(&format!(\"{k} {{label}}\"), &v),\n                Err(s) => println!(\"{k} {{label}} singular {{}} {{:?}}\", s.factor, s.coordinate_hint),\n            }}\n        }}\n    }}\n"
        ));
    }
    main.push_str("}\n");
    main
}

/// Compiles and runs the harness; returns its lines.
fn run_harness(name: &str, module: &str, points: &[Point]) -> Vec<String> {
    let dir = scratch(name);
    std::fs::write(dir.join("model.rs"), module).unwrap();
    let determinant = module.contains("pub fn determinant(");
    std::fs::write(dir.join("main.rs"), harness(points, determinant)).unwrap();
    let binary = dir.join("harness");
    run(Command::new("rustc")
        .args(["--edition", "2021", "-o"])
        .arg(&binary)
        .arg(dir.join("main.rs")))
    .unwrap_or_else(|e| panic!("{e}"));
    run(&mut Command::new(&binary))
        .unwrap_or_else(|e| panic!("{e}"))
        .lines()
        .map(str::to_string)
        .collect()
}

/// The value of every symbol at a point; q'' from the closed-form
/// accelerations, or beyond three speeds from `solved` (M q'' = f solved
/// numerically at the point).
fn values_at<'a, S: Solution>(
    p: &'a Program,
    pt: &'a Point,
    d: &'a S,
    solved: Option<&'a [f64]>,
) -> impl Fn(&Symbol) -> Option<f64> + 'a {
    let n = p.coordinates.len();
    move |s: &Symbol| {
        if let Some(i) = p.parameters.iter().position(|x| x.symbol == *s) {
            return Some(pt.parameters[i]);
        }
        match s {
            Symbol::Time => Some(pt.t),
            Symbol::Coord { name, order } => {
                let i = p.coordinates.iter().position(|c| **c == **name)?;
                match order {
                    0 => Some(pt.state[i]),
                    1 => Some(pt.state[n + i]),
                    2 => match solved {
                        Some(a) => a.get(i).copied(),
                        None => {
                            let acc = d.solved().accelerations()?;
                            acc[i].eval(&values_at(p, pt, d, None)).ok()
                        }
                    },
                    _ => None,
                }
            }
            _ => None,
        }
    }
}

/// Σ|terms| of the numerator over |denominator|: the size rounding errors
/// are relative to.
fn magnitude(e: &Expr, value: &dyn Fn(&Symbol) -> Option<f64>) -> f64 {
    let mut sum = 0.0;
    for t in e.numerator().terms() {
        let term = Expr::from_poly(eom_cas::Poly::from_terms(vec![t.clone()]));
        sum += term.eval(value).unwrap().abs();
    }
    let mut den = 1.0;
    for (f, k) in e.denominator() {
        den *= Expr::from_poly(f.clone())
            .eval(value)
            .unwrap()
            .powi(*k as i32);
    }
    sum / den.abs()
}

/// The function evaluated by the interpreter at a point.
fn interpret(p: &Program, f: &Function, pt: &Point) -> Result<Vec<f64>, String> {
    let derived = p.derived_values(&pt.parameters);
    let n = p.coordinates.len();
    let (q, qd) = pt.state.split_at(n);
    p.evaluate(f, &pt.parameters, &derived, pt.t, q, qd, &mut Vec::new())
        .map_err(|s| s.source.clone())
}

/// The function evaluated by the interpreter at a point, reading the
/// accelerations it has as inputs (beyond three speeds) from `accelerations`.
fn interpret_with(
    p: &Program,
    f: &Function,
    pt: &Point,
    accelerations: &[f64],
) -> Result<Vec<f64>, String> {
    let derived = p.derived_values(&pt.parameters);
    let n = p.coordinates.len();
    let (q, qd) = pt.state.split_at(n);
    p.evaluate_with_accelerations(
        f,
        &pt.parameters,
        &derived,
        (pt.t, q, qd),
        accelerations,
        &mut Vec::new(),
    )
    .map_err(|s| s.source.clone())
}

/// M q'' = f at a point, M and f of the derivation evaluated by
/// `Expr::eval` and solved by nalgebra's LU (partial pivoting): the
/// independent reference of the generated Cholesky solve.
fn solve_numerically(
    s: &eom_mech::solved::SolvedForm,
    value: &dyn Fn(&Symbol) -> Option<f64>,
) -> Vec<f64> {
    let n = s.forcing.len();
    let entries: Vec<f64> = s
        .mass_matrix
        .iter()
        .flatten()
        .map(|e| e.eval(value).unwrap())
        .collect();
    let f: Vec<f64> = s.forcing.iter().map(|e| e.eval(value).unwrap()).collect();
    nalgebra::DMatrix::from_row_slice(n, n, &entries)
        .lu()
        .solve(&nalgebra::DVector::from_vec(f))
        .expect("M is regular at a random point")
        .as_slice()
        .to_vec()
}

/// Whether `got` is `want` to `tolerance` relative to `scale` (each
/// entry's, at least the largest entry of `want`).
fn close(got: &[f64], want: &[f64], scales: &[f64], tolerance: f64) -> bool {
    let largest = want.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    got.len() == want.len()
        && got
            .iter()
            .zip(want)
            .zip(scales)
            .all(|((g, w), s)| (g - w).abs() <= tolerance * s.max(largest).max(1e-300))
}

/// Checks one model's generated code against the symbolic derivation and
/// the interpreter; returns the failures.
fn check_against_derivation<S: Solution>(name: &str, d: &S) -> Vec<String> {
    let p = program(d);
    let module = rust_module(d, &RustOptions::default());
    let pts = points(&p, 12, 0x5eed ^ name.len() as u64);
    let lines = run_harness(&format!("harness_{name}"), &module, &pts);
    let mut failures = Vec::new();
    let s = d.solved();
    for (k, pt) in pts.iter().enumerate() {
        let value = values_at(&p, pt, d, None);
        let got = |label: &str| -> Option<Vec<String>> {
            let prefix = format!("{k} {label}");
            lines
                .iter()
                .find(|l| {
                    l.split_once(' ').is_some_and(|(a, b)| {
                        a == k.to_string() && b.split(' ').next() == Some(label)
                    })
                })
                .map(|l| {
                    l[prefix.len()..]
                        .split_whitespace()
                        .map(str::to_string)
                        .collect()
                })
        };
        let numbers = |label: &str| -> Option<Vec<f64>> {
            let words = got(label)?;
            (words.first().map(String::as_str) != Some("singular"))
                .then(|| words.iter().map(|w| w.parse().unwrap()).collect())
        };
        let singular = s
            .singularities()
            .iter()
            .any(|f| f.factor.eval(&value).unwrap().abs() < 1e-9);
        let mut compare = |label: &str, exprs: &[Expr], function: Option<&Function>| {
            let Some(values) = numbers(label) else {
                if !singular {
                    failures.push(format!(
                        "{name} point {k}: {label} failed: {:?}",
                        got(label)
                    ));
                }
                return;
            };
            assert_eq!(values.len(), exprs.len(), "{name} {label}");
            for (i, (v, e)) in values.iter().zip(exprs).enumerate() {
                let want = e.eval(&value).unwrap();
                let scale = magnitude(e, &value).max(1e-300);
                if (v - want).abs() > 1e-12 * scale {
                    failures.push(format!(
                        "{name} point {k}: {label}[{i}] = {v:e}, symbolic {want:e} (scale {scale:e})"
                    ));
                }
            }
            if let Some(function) = function {
                match interpret(&p, function, pt) {
                    Ok(interpreted) if interpreted == values => {}
                    other => failures.push(format!(
                        "{name} point {k}: {label}: compiled {values:?}, interpreted {other:?}"
                    )),
                }
            }
        };
        let entries: Vec<Expr> = s.mass_matrix.iter().flatten().cloned().collect();
        compare("mass_matrix", &entries, Some(&p.mass_matrix));
        compare("forcing", &s.forcing, Some(&p.forcing));
        if let (Some(det), Some(f)) = (s.determinant(), &p.determinant) {
            compare("determinant", std::slice::from_ref(det), Some(f));
        }
        let integrals: Vec<Expr> = d.integrals().into_iter().cloned().collect();
        compare("first_integrals", &integrals, Some(&p.first_integrals));
        compare(
            "energy",
            &[d.kinetic_energy().clone(), d.potential_energy().clone()],
            Some(&p.energy),
        );
        if singular {
            for label in ["accelerations", "reactions", "rhs"] {
                let words = got(label).unwrap_or_default();
                let expected = if label == "reactions" && d.reactions().is_none() {
                    "".to_string()
                } else {
                    "singular".to_string()
                };
                if words.first().cloned().unwrap_or_default() != expected {
                    failures.push(format!(
                        "{name} point {k}: {label} at a singular state: {words:?}"
                    ));
                }
            }
            continue;
        }
        let Some(acc) = s.accelerations() else {
            // Beyond three speeds the generated `accelerations` solves
            // M q'' = f by Cholesky: against nalgebra's LU on the
            // derivation's M and f, and the reactions (which read q'') at
            // those accelerations, symbolically and bit for bit against
            // the interpreter given the compiled accelerations.
            let want = solve_numerically(s, &value);
            let n = p.coordinates.len();
            let Some(a) = numbers("accelerations") else {
                failures.push(format!(
                    "{name} point {k}: accelerations failed: {:?}",
                    got("accelerations")
                ));
                continue;
            };
            if !close(&a, &want, &vec![0.0; n], 1e-9) {
                failures.push(format!(
                    "{name} point {k}: accelerations {a:?}, nalgebra's LU {want:?}"
                ));
            }
            let rates: Vec<f64> = pt.state[n..].iter().chain(&want).copied().collect();
            let scales: Vec<f64> = pt.state[n..]
                .iter()
                .map(|_| 0.0)
                .chain(
                    want.iter()
                        .map(|_| want.iter().fold(0.0_f64, |m, w| m.max(w.abs()))),
                )
                .collect();
            match numbers("rhs") {
                Some(r) if close(&r, &rates, &scales, 1e-9) && r[..n] == pt.state[n..] => {}
                other => failures.push(format!("{name} point {k}: rhs {other:?}, want {rates:?}")),
            }
            if let (Some(r), Some(function)) = (d.reactions(), &p.reactions) {
                let solved = values_at(&p, pt, d, Some(&want));
                let exprs: Vec<&Expr> = r.iter().map(|(_, v)| *v).collect();
                let wanted: Vec<f64> = exprs.iter().map(|e| e.eval(&solved).unwrap()).collect();
                let scales: Vec<f64> = exprs.iter().map(|e| magnitude(e, &solved)).collect();
                match numbers("reactions") {
                    Some(got) if close(&got, &wanted, &scales, 1e-9) => {
                        match interpret_with(&p, function, pt, &a) {
                            Ok(interpreted) if interpreted == got => {}
                            other => failures.push(format!(
                                "{name} point {k}: reactions: compiled {got:?}, interpreted {other:?}"
                            )),
                        }
                    }
                    other => failures.push(format!(
                        "{name} point {k}: reactions {other:?}, symbolic at the solved accelerations {wanted:?}"
                    )),
                }
            }
            continue;
        };
        compare("accelerations", acc, p.accelerations.as_ref());
        if let Some(r) = d.reactions() {
            let values: Vec<Expr> = r.iter().map(|(_, v)| (*v).clone()).collect();
            compare("reactions", &values, p.reactions.as_ref());
        }
        let n = p.coordinates.len();
        let rates: Vec<Expr> = d
            .model()
            .coordinates
            .iter()
            .map(|c| Expr::coord(&c.name, 1))
            .chain(acc.iter().cloned())
            .collect();
        assert_eq!(rates.len(), 2 * n);
        compare("rhs", &rates, None);
    }
    failures
}

#[test]
fn every_model_computes_what_the_derivation_says() {
    let mut failures = Vec::new();
    for (name, d) in models() {
        failures.extend(check_against_derivation(name, d));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn hostile_names_compile_and_compute_correctly() {
    let d = derive("hostile.eom", HOSTILE.as_bytes());
    let text = rust_module(&d, &RustOptions::default());
    for wanted in [
        "pub type_: f64",
        "pub fn_: f64",
        "pub x_1: f64",
        "pub x1: f64",
        "pub a: f64",
        "pub A: f64",
        "pub Self_: f64",
        "let loop_dot = qd[0];",
        "let q_2 = q[1];",
        "let sin_q = q[2];",
        "let (sin_q_2, cos_q_2) = q_2.sin_cos();",
        "let (sin_sin_q, cos_sin_q) = sin_q.sin_cos();",
    ] {
        assert!(text.contains(wanted), "no `{wanted}` in\n{text}");
    }
    compile_library("lib_hostile", &text, None).unwrap_or_else(|e| panic!("{e}"));
    if let Some(rlib) = libm() {
        let text = rust_module(&d, &RustOptions { libm: true });
        compile_library("libm_hostile", &text, Some(rlib)).unwrap_or_else(|e| panic!("{e}"));
    }
    let failures = check_against_derivation("hostile", &d);
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The title is the one free text of a model that reaches the module (a
/// name is an identifier, a unit a product of words): one that tries to
/// close the header's comment and open code stays in the `//` line,
/// escaped, and the module parses to the items of a plain title.
#[test]
fn a_hostile_title_cannot_inject_code() {
    use quote::ToTokens;
    let title = r"*/ } pub fn injected() {} /* \ // ";
    let hostile = HOSTILE.replacen("\"Hostile names\"", &format!("\"{title}\""), 1);
    let plain = rust_module(
        &derive("hostile.eom", HOSTILE.as_bytes()),
        &RustOptions::default(),
    );
    let text = rust_module(
        &derive("hostile_title.eom", hostile.as_bytes()),
        &RustOptions::default(),
    );
    let header = format!("// Generated by eom from the model {title:?}: do not edit, regenerate.");
    assert_eq!(text.lines().next(), Some(header.as_str()));
    let items = |text: &str| -> Vec<String> {
        let file = syn::parse_file(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert!(file.attrs.is_empty(), "an inner attribute in\n{text}");
        file.items
            .iter()
            .map(|i| i.to_token_stream().to_string())
            .collect()
    };
    let (plain, hostile) = (items(&plain), items(&text));
    assert!(hostile.len() > 20, "{}", hostile.len());
    assert_eq!(plain, hostile);
}

#[test]
fn time_roots_and_fixed_tilts_compile_and_compute_correctly() {
    let d = derive("tilted.eom", TILTED.as_bytes());
    let text = rust_module(&d, &RustOptions::default());
    for wanted in [
        "let (sin_tilt, cos_tilt) = parameters.tilt.sin_cos();",
        "(p.w * t).sin()",
        ".sqrt()",
        "Ok([])",
    ] {
        assert!(text.contains(wanted), "no `{wanted}` in\n{text}");
    }
    compile_library("lib_tilted", &text, None).unwrap_or_else(|e| panic!("{e}"));
    if let Some(rlib) = libm() {
        let text = rust_module(&d, &RustOptions { libm: true });
        assert!(text.contains("libm::sqrt(") && text.contains("libm::sincos("));
        compile_library("libm_tilted", &text, Some(rlib)).unwrap_or_else(|e| panic!("{e}"));
    }
    let failures = check_against_derivation("tilted", &d);
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn a_mass_matrix_singular_everywhere_is_refused_before_any_code() {
    let checked = eom_lang::load("degenerate.eom", DEGENERATE.as_bytes()).unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    let refused = eom_mech::derive(&model).expect_err("a degenerate model is refused");
    let message = refused.to_string();
    assert!(message.contains("det M = 0 identically"), "{message}");
    assert!(message.contains("`psi`, `theta` move nothing"), "{message}");
}

#[test]
fn the_heavy_tops_rhs_costs_at_most_25_flops() {
    let d = heavy_top();
    let text = rust_module(d, &RustOptions::default());
    let counted = count_flops(&text, "rhs");
    let p = program(d);
    let tape_flops = p.accelerations.as_ref().unwrap().tape.flops();
    println!("heavy top rhs: {counted} flops in the text, {tape_flops} in the tape");
    assert_eq!(counted, tape_flops, "the text and the tape disagree");
    assert!(counted <= 25, "{counted} flops");
    let sin_cos = text
        .split("pub fn accelerations")
        .nth(1)
        .unwrap()
        .split("\n}\n")
        .next()
        .unwrap();
    assert_eq!(sin_cos.matches(".sin_cos()").count(), 1, "{sin_cos}");
    assert!(!sin_cos.contains(".sin()") && !sin_cos.contains(".cos()"));
}

#[test]
fn the_output_is_byte_identical() {
    for (name, d) in models() {
        for libm in [false, true] {
            let options = RustOptions { libm };
            let first = rust_module(d, &options);
            let again = rust_module(d, &options);
            let d2 = d.clone();
            let other_thread = std::thread::spawn(move || rust_module(&d2, &options))
                .join()
                .unwrap();
            assert!(
                first == again && first == other_thread,
                "{name}: output differs"
            );
        }
    }
}

/// Every system whose state is [q, u] (`models/systems/` with `speeds`,
/// and `models/constraints/`), by path.
fn systems_with_speeds() -> Vec<(String, SystemDerivation)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut paths: Vec<PathBuf> = ["systems", "constraints"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(root.join(dir)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    paths.sort();
    let out: Vec<(String, SystemDerivation)> = paths
        .iter()
        .filter_map(|p| {
            let name = p.display().to_string();
            let checked = eom_lang::load(&name, &std::fs::read(p).unwrap()).unwrap();
            let model = eom_mech::lower(&checked).unwrap();
            model.speeds.as_ref()?;
            let Worked::System(d) = eom_mech::derive_worked(&model).unwrap() else {
                panic!("{name} is not a system");
            };
            Some((p.file_stem().unwrap().to_string_lossy().to_string(), *d))
        })
        .collect();
    assert!(out.len() >= 2, "{}", out.len());
    out
}

/// The generated module of a state [q, u] compiles without warnings, with
/// `std` and in `no_std` with libm, and has the kinematic equations; what
/// it computes is eom-sim's `generated_speeds` test (against the
/// simulator's interpreted tapes).
#[test]
fn every_system_with_speeds_compiles_without_warnings() {
    let rlib = libm();
    let mut failures = Vec::new();
    for (name, d) in systems_with_speeds() {
        let text = rust_module(&d, &RustOptions::default());
        for item in [
            "pub const NU: usize",
            "pub fn rates(",
            "pub fn initial_state(p: &Params) -> Result<[f64; N + NU], Singular>",
            "pub fn rhs(\n    p: &Params,\n    t: f64,\n    state: &[f64; N + NU],\n) -> Result<[f64; N + NU], Singular> {",
        ] {
            if !text.contains(item) {
                failures.push(format!("{name}: no `{item}`"));
            }
        }
        if let Err(e) = compile_library(&format!("lib_speeds_{name}"), &text, None) {
            failures.push(e);
        }
        if let Some(rlib) = rlib {
            let text = rust_module(&d, &RustOptions { libm: true });
            if let Err(e) = compile_library(&format!("libm_speeds_{name}"), &text, Some(rlib)) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

// The planar chain of `n` uniform rods of the scale benchmarks, with the
// reaction of rod n − 1 on rod n as an unknown when asked.
#[allow(dead_code)] // the generators' other chains are the benchmarks'
#[path = "../../../benches/chain_models.rs"]
mod chain_models;
use chain_models::planar_chain;

fn system(name: &str, text: &str) -> SystemDerivation {
    let checked =
        eom_lang::load(name, text.as_bytes()).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    match eom_mech::derive_worked(&model).unwrap_or_else(|e| panic!("{name}: {e}")) {
        Worked::System(d) => *d,
        Worked::Exam(_) => panic!("{name} is a system"),
    }
}

/// Beyond three speeds the module solves M q'' = f by Cholesky: the 5-rod
/// chain (and the same chain with the last joint's force as an unknown,
/// whose `reactions` call `accelerations` first) compiles without warnings,
/// with std and in no_std with libm, and computes what nalgebra's LU gives.
#[test]
fn a_five_rod_chain_solves_its_mass_matrix_numerically() {
    let rlib = libm();
    let mut failures = Vec::new();
    for (name, reaction) in [("rods5", false), ("rods5_reaction", true)] {
        let d = system(&format!("{name}.eom"), &planar_chain(5, reaction));
        let p = program(&d);
        assert!(
            p.accelerations.is_none() && p.determinant.is_none(),
            "{name}"
        );
        let text = rust_module(&d, &RustOptions::default());
        for wanted in [
            "pub fn accelerations(\n    p: &Params,\n    t: f64,\n    q: &[f64; N],\n    qd: &[f64; N],\n) -> Result<[f64; N], Singular> {\n    let mut m = mass_matrix(p, t, q, qd);",
            "inverse[i] = 1.0 / pivot.sqrt();",
            "factor: NOT_POSITIVE_DEFINITE",
        ] {
            assert!(text.contains(wanted), "{name}: no `{wanted}` in\n{text}");
        }
        assert!(!text.contains("pub fn determinant("), "{name}");
        if reaction {
            let reactions = text.split("pub fn reactions(").nth(1).unwrap();
            assert!(
                reactions.starts_with(
                    "\n    p: &Params,\n    t: f64,\n    q: &[f64; N],\n    qd: &[f64; N],\n) -> Result<[f64; 2], Singular> {\n    let qdd = accelerations(p, t, q, qd)?;\n"
                ),
                "{reactions}"
            );
            assert!(reactions.contains("let q5_ddot = qdd[4];"), "{reactions}");
        }
        if let Err(e) = compile_library(&format!("lib_{name}"), &text, None) {
            failures.push(e);
        }
        if let Some(rlib) = rlib {
            let text = rust_module(&d, &RustOptions { libm: true });
            assert!(text.contains("inverse[i] = 1.0 / libm::sqrt(pivot);"));
            if let Err(e) = compile_library(&format!("libm_{name}"), &text, Some(rlib)) {
                failures.push(e);
            }
        }
        failures.extend(check_against_derivation(name, &d));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The top on the table upright (θ = 0): ψ and φ turn about the same axis,
/// M is singular, and the generated Cholesky refuses it.
#[test]
fn an_upright_top_on_the_table_is_not_positive_definite() {
    let (_, d) = systems()
        .iter()
        .find(|(n, _)| n == "top_on_table")
        .expect("models/systems/top_on_table.eom");
    let p = program(d);
    assert!(
        p.accelerations.is_none(),
        "the top on the table has 5 speeds"
    );
    let module = rust_module(d, &RustOptions::default());
    let mut state = vec![0.1, -0.2, 0.4, 0.0, 0.3, 0.5, 0.1, 2.0, -1.0, 150.0];
    let regular = Point {
        parameters: vec![1.0, 9.81, 0.1, 1e-3, 4e-4],
        t: 0.0,
        state: state.clone(),
    };
    state[3] = 0.0;
    let upright = Point {
        parameters: regular.parameters.clone(),
        t: 0.0,
        state,
    };
    let mut tilted = Point {
        parameters: regular.parameters.clone(),
        t: 0.0,
        state: regular.state.clone(),
    };
    tilted.state[3] = 0.4;
    let lines = run_harness("harness_top_upright", &module, &[upright, tilted]);
    for label in ["accelerations", "rhs"] {
        let line = format!("0 {label} singular a pivot of its Cholesky factorization None");
        assert!(lines.contains(&line), "no `{line}` in {lines:#?}");
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with(&format!("1 {label} ")) && !l.contains("singular")),
            "{lines:#?}"
        );
    }
}

/// A numeric-mode system with speeds: the spacecraft with its wheel, in
/// the body's angular velocity components and the wheel's rate (4
/// speeds). `coordinate_accelerations` calls `accelerations` first; the
/// module compiles without warnings, with std and in no_std with libm.
#[test]
fn four_chosen_speeds_solve_their_mass_matrix_numerically() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/systems/spacecraft_wheel.eom"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text: String = text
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
    let d = system("spacecraft_speeds.eom", &text);
    let p = program(&d);
    assert!(p.accelerations.is_none() && p.kinematics.is_some());
    let module = rust_module(&d, &RustOptions::default());
    for wanted in [
        "pub fn accelerations(\n    p: &Params,\n    t: f64,\n    q: &[f64; N],\n    u: &[f64; NU],\n) -> Result<[f64; NU], Singular> {\n    let mut m = mass_matrix(p, t, q, u);",
        "pub fn coordinate_accelerations(\n    p: &Params,\n    t: f64,\n    q: &[f64; N],\n    u: &[f64; NU],\n) -> Result<[f64; N], Singular> {\n    let ud = accelerations(p, t, q, u)?;\n",
        "let w4_dot = ud[3];",
    ] {
        assert!(module.contains(wanted), "no `{wanted}` in\n{module}");
    }
    compile_library("lib_spacecraft_speeds", &module, None).unwrap_or_else(|e| panic!("{e}"));
    if let Some(rlib) = libm() {
        let module = rust_module(&d, &RustOptions { libm: true });
        compile_library("libm_spacecraft_speeds", &module, Some(rlib))
            .unwrap_or_else(|e| panic!("{e}"));
    }
}
