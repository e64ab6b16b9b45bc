//! The tapes of every model (those of `models/`, and the systems of
//! `models/systems/` whose speeds are the coordinates' rates, through the
//! same [`Solution`] trait), run by their own interpreter: each function
//! computes what the derivation says (against `Expr::eval`, to 1e-12 of
//! the terms' size) at random states, its guards stop it where a factor of
//! det M vanishes, and the evaluation program's tapes are the printed
//! program's, operation for operation. The programs of a state (q, u)
//! (chosen speeds, constraints) are checked the same way in the speeds.
//! (That the generated Rust computes
//! the same bits as these tapes is eom-emit's `rust_module` test.)

use std::path::PathBuf;
use std::sync::OnceLock;

use eom_cas::{Expr, Symbol};
use eom_mech::Worked;
use eom_tape::{evaluation_program, program, Function, Program, Solution, Tape};

type Derived = Box<dyn Solution + Send + Sync>;

/// The models of `dir` (relative to the workspace), sorted.
fn paths_in(dir: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(dir);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    paths.sort();
    paths
}

/// Every model of `models/` and every system of `models/systems/` without
/// chosen speeds, by file stem (systems as `systems/NAME`).
fn models() -> &'static [(String, Derived)] {
    static MODELS: OnceLock<Vec<(String, Derived)>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let singles = paths_in("models");
        let systems = paths_in("models/systems");
        assert!(singles.len() >= 5, "{singles:?}");
        assert!(systems.len() >= 5, "{systems:?}");
        let mut out = Vec::new();
        for p in singles.iter().chain(&systems) {
            let name = p.display().to_string();
            let text = std::fs::read(p).unwrap();
            let checked = eom_lang::load(&name, &text).unwrap_or_else(|d| panic!("{}", d.render()));
            let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
            if model.speeds.is_some() {
                continue;
            }
            let stem = p.file_stem().unwrap().to_string_lossy().to_string();
            let d: Derived = match eom_mech::derive_worked(&model) {
                Ok(Worked::Exam(d)) => d,
                Ok(Worked::System(s)) => s,
                Err(e) => panic!("{name}: {e}"),
            };
            let is_system = systems.contains(p);
            out.push((
                if is_system {
                    format!("systems/{stem}")
                } else {
                    stem
                },
                d,
            ));
        }
        assert!(
            out.iter()
                .filter(|(n, _)| n.starts_with("systems/"))
                .count()
                >= 4,
            "the systems without chosen speeds are among the models"
        );
        out
    })
}

/// xorshift64*: deterministic, no dependency.
struct Random(u64);

impl Random {
    fn new(seed: u64) -> Random {
        Random(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    /// Uniform in [lo, hi).
    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        let unit = (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// One evaluation point: parameter values, time, q and q̇.
struct Point {
    parameters: Vec<f64>,
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
}

/// The value of every symbol at a point (q̈ from the solved form).
fn values_at<'a>(
    p: &'a Program,
    pt: &'a Point,
    d: &'a dyn Solution,
) -> impl Fn(&Symbol) -> Option<f64> + 'a {
    move |s: &Symbol| {
        if let Some(i) = p.parameters.iter().position(|x| x.symbol == *s) {
            return Some(pt.parameters[i]);
        }
        match s {
            Symbol::Time => Some(pt.t),
            Symbol::Coord { name, order } => {
                let i = p.coordinates.iter().position(|c| **c == **name)?;
                match order {
                    0 => Some(pt.q[i]),
                    1 => Some(pt.qd[i]),
                    2 => match d.solved().accelerations() {
                        Some(acc) => acc[i].eval(&values_at(p, pt, d)).ok(),
                        None => numeric_accelerations(p, pt, d).map(|a| a[i]),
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

/// Beyond three speeds: q̈ from the derivation's M and f at the point,
/// solved by Gaussian elimination with partial pivoting.
fn numeric_accelerations(p: &Program, pt: &Point, d: &dyn Solution) -> Option<Vec<f64>> {
    let value = values_at(p, pt, d);
    let solved = d.solved();
    let mut m: Vec<Vec<f64>> = solved
        .mass_matrix
        .iter()
        .map(|row| row.iter().map(|e| e.eval(&value).ok()).collect())
        .collect::<Option<_>>()?;
    let mut x: Vec<f64> = solved
        .forcing
        .iter()
        .map(|e| e.eval(&value).ok())
        .collect::<Option<_>>()?;
    let n = x.len();
    for c in 0..n {
        let pivot = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        m.swap(c, pivot);
        x.swap(c, pivot);
        for r in c + 1..n {
            let factor = m[r][c] / m[c][c];
            let above = m[c].clone();
            for (entry, a) in m[r].iter_mut().zip(above).skip(c) {
                *entry -= factor * a;
            }
            x[r] -= factor * x[c];
        }
    }
    for r in (0..n).rev() {
        let tail: f64 = (r + 1..n).map(|k| m[r][k] * x[k]).sum();
        x[r] = (x[r] - tail) / m[r][r];
    }
    Some(x)
}

fn run(p: &Program, f: &Function, pt: &Point, d: &dyn Solution) -> Result<Vec<f64>, String> {
    let derived = p.derived_values(&pt.parameters);
    let accelerations = match p.accelerations {
        Some(_) => Vec::new(),
        None => numeric_accelerations(p, pt, d).unwrap_or_default(),
    };
    p.evaluate_with_accelerations(
        f,
        &pt.parameters,
        &derived,
        (pt.t, &pt.q, &pt.qd),
        &accelerations,
        &mut Vec::new(),
    )
    .map_err(|s| s.source.clone())
}

/// Each function of the program at each point against the derivation's
/// expressions; returns the failures.
fn check(name: &str, d: &dyn Solution, p: &Program, points: &[Point]) -> Vec<String> {
    let s = d.solved();
    let entries: Vec<Expr> = s.mass_matrix.iter().flatten().cloned().collect();
    let integrals: Vec<Expr> = d.integrals().into_iter().cloned().collect();
    let energy = [d.kinetic_energy().clone(), d.potential_energy().clone()];
    let reactions: Option<Vec<Expr>> = d
        .reactions()
        .map(|r| r.iter().map(|(_, v)| (*v).clone()).collect());
    let mut functions: Vec<(&str, &Function, &[Expr])> = vec![
        ("mass matrix", &p.mass_matrix, &entries),
        ("forcing", &p.forcing, &s.forcing),
        ("first integrals", &p.first_integrals, &integrals),
        ("energy", &p.energy, &energy),
    ];
    if let (Some(f), Some(det)) = (&p.determinant, s.determinant()) {
        functions.push(("determinant", f, std::slice::from_ref(det)));
    }
    if let (Some(f), Some(acc)) = (&p.accelerations, s.accelerations()) {
        functions.push(("accelerations", f, acc));
    }
    if let (Some(f), Some(r)) = (&p.reactions, &reactions) {
        functions.push(("reactions", f, r));
    }
    let mut failures = Vec::new();
    for (k, pt) in points.iter().enumerate() {
        let value = values_at(p, pt, d);
        for (label, f, exprs) in &functions {
            let got = match run(p, f, pt, d) {
                Ok(got) => got,
                Err(factor) => {
                    failures.push(format!("{name} point {k}: {label} singular at {factor}"));
                    continue;
                }
            };
            assert_eq!(got.len(), exprs.len(), "{name} {label}");
            for (i, (v, e)) in got.iter().zip(exprs.iter()).enumerate() {
                let want = e.eval(&value).unwrap();
                let scale = magnitude(e, &value).max(1e-300);
                if (v - want).abs() > 1e-12 * scale {
                    failures.push(format!(
                        "{name} point {k}: {label}[{i}] = {v:e}, symbolic {want:e}"
                    ));
                }
            }
        }
    }
    failures
}

#[test]
fn every_models_tapes_compute_what_the_derivation_says() {
    let mut failures = Vec::new();
    for (name, d) in models() {
        let d = &**d;
        let p = evaluation_program(d);
        let n = p.coordinates.len();
        let mut random = Random::new(0x7a9e ^ name.len() as u64);
        let points: Vec<Point> = (0..12)
            .map(|_| Point {
                parameters: p
                    .parameters
                    .iter()
                    .map(|_| random.between(0.5, 2.0))
                    .collect(),
                t: random.between(0.0, 3.0),
                q: (0..n).map(|_| random.between(0.3, 1.2)).collect(),
                qd: (0..n).map(|_| random.between(-3.0, 3.0)).collect(),
            })
            .collect();
        failures.extend(check(name, d, &p, &points));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn the_guards_stop_where_a_factor_of_det_m_vanishes() {
    let mut checked = 0;
    for (name, d) in models() {
        let p = evaluation_program(&**d);
        let Some(accelerations) = &p.accelerations else {
            continue;
        };
        for singularity in d.solved().singularities() {
            let Some((Symbol::Coord { name: q, .. }, zeros)) = &singularity.zeros else {
                continue;
            };
            let i = p.coordinates.iter().position(|c| **c == **q).unwrap();
            let n = p.coordinates.len();
            for zero in zeros {
                let mut pt = Point {
                    parameters: p
                        .parameters
                        .iter()
                        .map(|x| x.default.as_ref().map_or(1.0, eom_cas::rational_to_f64))
                        .collect(),
                    t: 0.0,
                    q: vec![0.4; n],
                    qd: vec![1.5; n],
                };
                pt.q[i] = zero.eval(&|_| None).unwrap();
                let factor = run(&p, accelerations, &pt, &**d).expect_err(name);
                let known = p.singular_factors.iter().find(|f| f.source == factor);
                assert!(known.is_some(), "{name}: {factor} is no singular factor");
                checked += 1;
            }
        }
    }
    assert!(checked >= 2, "{checked} singular states checked");
}

/// A tape's operations, outputs and guards (not its lookup map, whose
/// debug order is arbitrary).
fn tape_text(t: &Tape) -> String {
    format!("{:?} {:?} {:?}", t.dag.ops(), t.outputs, t.guards)
}

/// The simulator's program differs from the generated module's only in how
/// its equations are written: the tapes are the same computation.
#[test]
fn the_evaluation_program_runs_the_same_tapes() {
    for (name, d) in models() {
        let printed = program(&**d);
        let evaluated = evaluation_program(&**d);
        let tapes = |p: &Program| {
            let functions = [
                Some(&p.mass_matrix),
                Some(&p.forcing),
                p.determinant.as_ref(),
                p.accelerations.as_ref(),
                p.reactions.as_ref(),
                Some(&p.first_integrals),
                Some(&p.energy),
            ];
            let tapes: Vec<String> = functions
                .iter()
                .map(|f| f.map(|f| tape_text(&f.tape)).unwrap_or_default())
                .collect();
            (
                tapes,
                tape_text(&p.parameter_tape),
                format!("{:?}", p.derived),
            )
        };
        assert_eq!(tapes(&printed), tapes(&evaluated), "{name}");
        assert_eq!(
            printed.singular_factors.len(),
            evaluated.singular_factors.len()
        );
    }
}

/// Every model whose state is (q, u): the systems with `speeds` and the
/// constrained models of `models/constraints/`, by path.
fn speed_models() -> &'static [(String, eom_mech::SystemDerivation)] {
    static MODELS: OnceLock<Vec<(String, eom_mech::SystemDerivation)>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let mut out = Vec::new();
        for p in paths_in("models/systems")
            .iter()
            .chain(&paths_in("models/constraints"))
        {
            let name = p.display().to_string();
            let text = std::fs::read(p).unwrap();
            let checked = eom_lang::load(&name, &text).unwrap_or_else(|d| panic!("{}", d.render()));
            let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
            if model.speeds.is_none() {
                continue;
            }
            match eom_mech::derive_worked(&model) {
                Ok(Worked::System(s)) => out.push((name, *s)),
                Ok(Worked::Exam(_)) => panic!("{name}: speeds make a system"),
                Err(e) => panic!("{name}: {e}"),
            }
        }
        assert!(
            out.iter()
                .any(|(_, d)| d.solved.speeds.as_ref().unwrap().chosen),
            "a model with chosen speeds"
        );
        assert!(
            out.iter()
                .any(|(_, d)| !d.solved.speeds.as_ref().unwrap().chosen),
            "a constrained model whose speeds are rates"
        );
        out
    })
}

/// A symbol's value at a point.
type Values<'a> = Box<dyn Fn(&Symbol) -> Option<f64> + 'a>;

/// The value of every symbol at a state (q, u), `pt.qd` the independent
/// speeds: a speed's derivative `udot` (the accelerations tape's, checked
/// on its own: evaluated again through the expressions, an ill-conditioned
/// solved form's rounding would be counted against the functions that use
/// it), a coordinate's rate and acceleration from the kinematic equations.
fn values_in_speeds<'a>(
    p: &'a Program,
    pt: &'a Point,
    udot: &'a [f64],
    d: &'a eom_mech::SystemDerivation,
) -> Values<'a> {
    let speeds = d.solved.speeds.as_ref().unwrap();
    Box::new(move |s: &Symbol| {
        let value = values_in_speeds(p, pt, udot, d);
        if let Some(i) = p.parameters.iter().position(|x| x.symbol == *s) {
            return Some(pt.parameters[i]);
        }
        if let Some(k) = speeds.symbols(0).iter().position(|u| u == s) {
            return Some(pt.qd[k]);
        }
        if let Some(k) = speeds.symbols(1).iter().position(|u| u == s) {
            return udot.get(k).copied();
        }
        match s {
            Symbol::Time => Some(pt.t),
            Symbol::Coord { name, order } => {
                let j = p.coordinates.iter().position(|c| **c == **name)?;
                match order {
                    0 => Some(pt.q[j]),
                    1 => speeds.rates[j].eval(&value).ok(),
                    2 => speeds.accelerations()[j].eval(&value).ok(),
                    _ => None,
                }
            }
            _ => None,
        }
    })
}

/// With speeds, every function reads the state (q, u) and computes what
/// the derivation says there: the solved form's, the kinematic equations,
/// every coordinate's acceleration, the holonomic residuals; and the
/// speeds from the rates are the definitions, at (q, q̇).
#[test]
fn the_tapes_of_a_state_in_the_speeds_compute_what_the_derivation_says() {
    let mut failures = Vec::new();
    for (name, d) in speed_models() {
        let p = evaluation_program(d);
        let k = p.kinematics.as_ref().expect("a program with speeds");
        let speeds = d.solved.speeds.as_ref().unwrap();
        let n = p.coordinates.len();
        let m = k.speeds.len();
        assert_eq!(m, speeds.symbols(0).len(), "{name}");
        assert_eq!(p.forcing.tape.outputs.len(), m, "{name}: M is m × m");
        let mut random = Random::new(0x5eed ^ name.len() as u64);
        let entries: Vec<Expr> = d.solved.mass_matrix.iter().flatten().cloned().collect();
        let integrals: Vec<Expr> = d.integrals().into_iter().cloned().collect();
        let energy = [d.kinetic_energy().clone(), d.potential_energy().clone()];
        let reactions: Vec<Expr> = d
            .reactions()
            .map(|r| r.iter().map(|(_, v)| (*v).clone()).collect())
            .unwrap_or_default();
        let holonomic: Vec<Expr> = d
            .model
            .constrained
            .iter()
            .flat_map(|c| c.holonomic.iter().map(|h| h.residual.clone()))
            .collect();
        let mut functions: Vec<(&str, &Function, &[Expr])> = vec![
            ("mass matrix", &p.mass_matrix, &entries),
            ("forcing", &p.forcing, &d.solved.forcing),
            ("first integrals", &p.first_integrals, &integrals),
            ("energy", &p.energy, &energy),
            ("rates", &k.rates, &speeds.rates),
            ("holonomic", &k.holonomic, &holonomic),
        ];
        if let Some(acc) = d.solved.accelerations() {
            functions.push(("accelerations", p.accelerations.as_ref().unwrap(), acc));
            functions.push((
                "coordinate accelerations",
                &k.coordinate_accelerations,
                speeds.accelerations(),
            ));
        }
        if let Some(f) = &p.reactions {
            functions.push(("reactions", f, &reactions));
        }
        let definitions: Vec<Expr> = speeds
            .independent
            .iter()
            .map(|&i| speeds.definitions[i].definition.clone())
            .collect();
        let mut skipped = 0;
        for point in 0..12 {
            let pt = Point {
                parameters: p
                    .parameters
                    .iter()
                    .map(|_| random.between(0.5, 2.0))
                    .collect(),
                t: random.between(0.0, 3.0),
                q: (0..n).map(|_| random.between(0.3, 1.2)).collect(),
                qd: (0..m).map(|_| random.between(-3.0, 3.0)).collect(),
            };
            // A random state off a holonomic constraint (a four-bar's loop
            // left open) can make M singular: such a state is skipped.
            let udot = match &p.accelerations {
                Some(f) => match run(&p, f, &pt, d) {
                    Ok(udot) => udot,
                    Err(_) => {
                        skipped += 1;
                        continue;
                    }
                },
                None => Vec::new(),
            };
            let value = values_in_speeds(&p, &pt, &udot, d);
            for (label, f, exprs) in &functions {
                match run(&p, f, &pt, d) {
                    Ok(got) => {
                        failures.extend(differences(name, point, label, &got, exprs, &value))
                    }
                    Err(factor) => failures.push(format!(
                        "{name} point {point}: {label} singular at {factor}"
                    )),
                }
            }
            // The speeds from the rates read q̇ in the state's second half.
            let rates = Point {
                parameters: pt.parameters.clone(),
                t: pt.t,
                q: pt.q.clone(),
                qd: (0..n).map(|_| random.between(-3.0, 3.0)).collect(),
            };
            let at_rates = values_at(&p, &rates, d);
            match run(&p, &k.speeds_of_rates, &rates, d) {
                Ok(got) => failures.extend(differences(
                    name,
                    point,
                    "speeds of rates",
                    &got,
                    &definitions,
                    &at_rates,
                )),
                Err(factor) => failures.push(format!(
                    "{name} point {point}: speeds of rates singular at {factor}"
                )),
            }
        }
        assert!(skipped <= 3, "{name}: {skipped} of 12 states singular");
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// Where a function's outputs differ from its expressions' values by more
/// than 1e-12 of their terms' size.
fn differences(
    name: &str,
    point: usize,
    label: &str,
    got: &[f64],
    exprs: &[Expr],
    value: &dyn Fn(&Symbol) -> Option<f64>,
) -> Vec<String> {
    assert_eq!(got.len(), exprs.len(), "{name} {label}");
    let mut out = Vec::new();
    for (i, (v, e)) in got.iter().zip(exprs).enumerate() {
        let want = e.eval(value).unwrap();
        let scale = magnitude(e, value).max(1e-300);
        if (v - want).abs() > 1e-12 * scale {
            out.push(format!(
                "{name} point {point}: {label}[{i}] = {v:e}, symbolic {want:e}"
            ));
        }
    }
    out
}

/// A model without speeds has no kinematics: its state is (q, q̇).
#[test]
fn a_state_in_the_rates_has_no_kinematics() {
    for (name, d) in models() {
        assert!(evaluation_program(&**d).kinematics.is_none(), "{name}");
    }
}
