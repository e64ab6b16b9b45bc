//! The exact frequencies and their limits (`Linearization::frequencies`,
//! `Linearization::limits`) against numbers, for every `linearize` of the
//! models under `models/`:
//!
//! - each exact ω² at the model's values is the square of an imaginary
//!   part of the eigenvalues (nalgebra's, of A);
//! - each limit: at the rate 10², 10³ and 10⁴ times its value (the rest
//!   at the model's), the root in s² nearest it, computed from the
//!   characteristic polynomial's coefficients in floating point (the
//!   quadratic solved without cancellation), has a ratio to it that tends
//!   to 1 (within 1e-4 at the largest, and no further from 1 than at the
//!   smallest); the same limit 1 % off fails that test;
//! - the exam's fast top: along the slow precession that the nominal's
//!   condition allows (W the small root of (A − C) cos θ₀ W² − C s₃ W +
//!   m g l = 0), the eigenvalues' frequency over C s₃ / A tends to 1.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use eom_cas::{rational_to_f64, Expr, Symbol};
use eom_mech::linearize::Linearization;
use eom_mech::Worked;

fn models() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "eom") {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models"),
        &mut out,
    );
    out.sort();
    out.into_iter()
        .filter(|p| {
            std::fs::read_to_string(p)
                .unwrap()
                .lines()
                .any(|l| l.trim_start().starts_with("linearize "))
        })
        .collect()
}

fn derive(path: &Path) -> (eom_mech::Model, Vec<Linearization>) {
    let text = std::fs::read(path).unwrap();
    let shown = path.display().to_string();
    let checked = eom_lang::load(&shown, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    match eom_mech::derive_worked(&model).unwrap_or_else(|e| panic!("{shown}: {e}")) {
        Worked::Exam(d) => (d.model.clone(), d.linearizations.clone()),
        Worked::System(s) => (s.model.clone(), s.linearizations.clone()),
    }
}

struct Values {
    parameters: HashMap<String, f64>,
    initial: HashMap<Symbol, f64>,
}

impl Values {
    fn of(model: &eom_mech::Model) -> Values {
        Values {
            parameters: model
                .values
                .iter()
                .map(|(p, v)| (p.clone(), rational_to_f64(v)))
                .collect(),
            initial: model
                .initial
                .iter()
                .map(|(s, v)| (s.clone(), rational_to_f64(v)))
                .collect(),
        }
    }

    fn eval(&self, e: &Expr) -> f64 {
        e.eval(&|s| match s {
            Symbol::Param(p) => self.parameters.get(&**p).copied(),
            Symbol::Initial { name, order } => {
                self.initial.get(&Symbol::coord(name, *order)).copied()
            }
            _ => None,
        })
        .unwrap_or_else(|why| panic!("{e}: {why}"))
    }
}

/// The roots in s² of the reduced even polynomial, from its coefficients
/// in floating point: the quadratic without cancellation (the small root
/// as the product over the large one).
fn roots_in_s_squared(l: &Linearization, v: &Values) -> Vec<f64> {
    let b: Vec<f64> = l.polynomial[l.zero_roots..]
        .iter()
        .step_by(2)
        .map(|e| v.eval(e))
        .collect();
    match b.as_slice() {
        [b0, b1] => vec![-b0 / b1],
        [b0, b1, b2] => {
            let d = b1 * b1 - 4.0 * b0 * b2;
            assert!(d >= 0.0, "complex roots in s²: {b:?}");
            let large = -(b1 + b1.signum() * d.sqrt()) / (2.0 * b2);
            vec![large, b0 / (b2 * large)]
        }
        other => panic!("degree {} in s²", other.len() - 1),
    }
}

/// |ratio − 1| of the exact root nearest `asymptote` (in ratio).
fn nearest(roots: &[f64], asymptote: f64) -> f64 {
    roots
        .iter()
        .map(|r| (r / asymptote - 1.0).abs())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn exact_frequencies_are_the_eigenvalues() {
    let mut checked = 0;
    for path in models() {
        let (model, ls) = derive(&path);
        let v = Values::of(&model);
        for l in &ls {
            let Some((roots, _)) = &l.eigenvalues else {
                continue;
            };
            let mut imaginary: Vec<f64> = roots
                .iter()
                .filter(|z| z.1 > 0.0)
                .map(|z| z.1 * z.1)
                .collect();
            imaginary.sort_by(f64::total_cmp);
            let mut exact: Vec<f64> = l.frequencies.iter().map(|f| v.eval(f)).collect();
            exact.sort_by(f64::total_cmp);
            if exact.is_empty() {
                continue;
            }
            assert_eq!(exact.len(), imaginary.len(), "{}", path.display());
            for (x, y) in exact.iter().zip(&imaginary) {
                assert!(
                    (x - y).abs() <= 1e-9 * y.abs().max(1.0),
                    "{}: ω² {x} against {y}",
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked}");
}

#[test]
fn every_limit_is_the_limit_of_an_exact_root() {
    let mut checked = 0;
    for path in models() {
        let (model, ls) = derive(&path);
        for l in &ls {
            for limit in &l.limits {
                let name = limit.parameter.to_string();
                let mut v = Values::of(&model);
                let base = v.parameters[&name].abs().max(1.0);
                let mut errors = Vec::new();
                let mut off = Vec::new();
                for k in [2, 3, 4] {
                    v.parameters.insert(name.clone(), base * 10f64.powi(k));
                    let roots = roots_in_s_squared(l, &v);
                    let asymptote = v.eval(&limit.square);
                    assert_eq!(
                        asymptote < 0.0,
                        limit.oscillating,
                        "{}: {name}",
                        path.display()
                    );
                    if let Some(f) = &limit.frequency {
                        let omega = v.eval(f);
                        assert!(
                            (omega * omega / -asymptote - 1.0).abs() < 1e-12,
                            "{}: ω ≈ {f} is not the root of s² ≈ {}",
                            path.display(),
                            limit.square
                        );
                    }
                    errors.push(nearest(&roots, asymptote));
                    off.push(nearest(&roots, 1.01 * asymptote));
                }
                assert!(
                    errors[2] < 1e-4 && errors[2] <= errors[0],
                    "{}: as {name} → ∞, s² ≈ {}: |ratio − 1| = {errors:?}",
                    path.display(),
                    limit.square
                );
                assert!(off[2] > 1e-3, "a limit 1 % off passes: {off:?}");
                checked += 1;
            }
        }
    }
    // The sleeping top's two, the fast top's, the rolling disc's and the
    // platform's.
    assert!(checked >= 5, "{checked}");
}

#[test]
fn the_fast_top_nutates_at_c_w3_over_a() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/stability/heavy_top_precession.eom");
    let (model, ls) = derive(&path);
    let l = &ls[0];
    let s3 = Symbol::param("s3");
    let limit = l
        .limits
        .iter()
        .find(|x| x.parameter == s3)
        .expect("a limit as s3 grows");
    let expected = Expr::param("C")
        .mul(&Expr::param("s3"))
        .div(&Expr::param("A"))
        .unwrap();
    assert!(
        limit
            .frequency
            .as_ref()
            .is_some_and(|f| f.equals(&expected)),
        "{limit:?}"
    );
    let mut v = Values::of(&model);
    let p = |v: &Values, n: &str| v.parameters[n];
    let theta = v.initial[&Symbol::coord("theta", 0)];
    let mut errors = Vec::new();
    for k in [1, 2, 3] {
        let spin = 150.0 * 10f64.powi(k);
        let (a, c) = (p(&v, "A"), p(&v, "C"));
        let mgl = p(&v, "m") * p(&v, "g") * p(&v, "l");
        let q = (a - c) * theta.cos();
        // The slow precession, without cancellation.
        let w = 2.0 * mgl / (c * spin + (c * c * spin * spin - 4.0 * q * mgl).sqrt());
        v.parameters.insert("s3".into(), spin);
        v.parameters.insert("W".into(), w);
        let (roots, _) = l
            .eigenvalues_at(&v.parameters, &v.initial)
            .unwrap_or_else(|e| panic!("s3 = {spin}: {e}"));
        let omega = roots.iter().map(|z| z.1).fold(0.0, f64::max);
        errors.push((omega / (c * spin / a) - 1.0).abs());
    }
    assert!(
        errors[2] < 1e-6 && errors[2] < errors[1] && errors[1] < errors[0],
        "{errors:?}"
    );
}
