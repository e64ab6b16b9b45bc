//! `sweep::Spectrum` (A compiled once into a tape) against
//! `Linearization::eigenvalues_at` (the exact expressions evaluated at
//! each call): for every `linearize` of every model under `models/`, at
//! the model's values and along a sweep of each parameter from half to
//! twice its value, the same verdict, the same number of eigenvalues, and
//! eigenvalues equal to 1e-9 of their scale (the two evaluate the same
//! polynomials in a different order, so they differ by rounding only);
//! where one refuses (a condition the changed value breaks), so does the
//! other, with the same message (less the residual's digits). A compiled A with one entry changed is
//! caught, so the comparison can fail.

use std::collections::HashMap;
use std::path::Path;

use eom_cas::{rational_to_f64, Symbol};
use eom_mech::linearize::{Linearization, Verdict};
use eom_mech::Worked;
use eom_sim::sweep::Spectrum;

mod common;
use common::{derive_file as derive, linearized_model_files as models};

type Answer = Result<(Vec<(f64, f64)>, Verdict), String>;

/// How far apart two answers are (0 when both refuse alike), or why they
/// cannot be compared.
fn distance(exact: &Answer, compiled: &Answer) -> Result<f64, String> {
    match (exact, compiled) {
        // The residual a message quotes differs by rounding.
        (Err(a), Err(b))
            if a.split(" (its numerator").next() == b.split(" (its numerator").next() =>
        {
            Ok(0.0)
        }
        (Ok((a, va)), Ok((b, vb))) if va == vb && a.len() == b.len() => {
            let scale = a.iter().map(|z| z.0.hypot(z.1)).fold(1.0, f64::max);
            Ok(a.iter()
                .zip(b)
                .map(|(x, y)| (x.0 - y.0).hypot(x.1 - y.1) / scale)
                .fold(0.0, f64::max))
        }
        _ => Err(format!("{exact:?} against {compiled:?}")),
    }
}

struct Case<'a> {
    label: String,
    linearization: &'a Linearization,
    parameters: HashMap<String, f64>,
}

fn cases<'a>(name: &str, model: &eom_mech::Model, ls: &'a [Linearization]) -> Vec<Case<'a>> {
    let values: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), rational_to_f64(v)))
        .collect();
    let mut out = Vec::new();
    for (k, l) in ls.iter().enumerate() {
        out.push(Case {
            label: format!("{name} #{k}, the model's values"),
            linearization: l,
            parameters: values.clone(),
        });
        for (p, v) in &values {
            for i in 0..=20 {
                let x = v * (0.5 + 1.5 * f64::from(i) / 20.0);
                let mut parameters = values.clone();
                parameters.insert(p.clone(), x);
                out.push(Case {
                    label: format!("{name} #{k}, {p} = {x}"),
                    linearization: l,
                    parameters,
                });
            }
        }
    }
    out
}

#[test]
fn the_compiled_spectrum_is_the_exact_one_on_every_model() {
    let paths = models();
    assert!(
        paths.len() >= 5,
        "the stability models are found: {paths:?}"
    );
    let mut compared = 0;
    for path in &paths {
        let worked = derive(path);
        let (model, ls) = match &worked {
            Worked::Exam(d) => (&d.model, &d.linearizations),
            Worked::System(s) => (&s.model, &s.linearizations),
        };
        let initial: HashMap<Symbol, f64> = model
            .initial
            .iter()
            .map(|(s, v)| (s.clone(), rational_to_f64(v)))
            .collect();
        let name = path.display().to_string();
        for case in cases(&name, model, ls) {
            let mut spectrum = Spectrum::new(case.linearization);
            let exact = case
                .linearization
                .eigenvalues_at(&case.parameters, &initial);
            let compiled = spectrum.at(&case.parameters, &initial);
            let d = distance(&exact, &compiled).unwrap_or_else(|e| panic!("{}: {e}", case.label));
            assert!(d <= 1e-9, "{}: eigenvalues differ by {d:e}", case.label);
            compared += 1;
        }
    }
    assert!(compared > 100, "{compared}");
}

#[test]
fn a_compiled_entry_changed_is_caught() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/stability/sleeping_top.eom");
    let Worked::Exam(d) = derive(&path) else {
        panic!("a single body")
    };
    let l = &d.linearizations[0];
    let parameters: HashMap<String, f64> = d
        .model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), rational_to_f64(v)))
        .collect();
    let exact = l.eigenvalues_at(&parameters, &HashMap::new());
    // A stiffness entry one part in 10⁷ off.
    let mut wrong = l.clone();
    let row = wrong
        .first_order
        .iter_mut()
        .flatten()
        .find(|e| !e.is_zero() && e.as_rational().is_none())
        .expect("A has an entry in the parameters");
    *row = row.mul(&eom_cas::Expr::frac(10_000_001, 10_000_000));
    let compiled = Spectrum::new(&wrong).at(&parameters, &HashMap::new());
    let d = distance(&exact, &compiled).unwrap_or(f64::INFINITY);
    assert!(d > 1e-9, "{d:e}");
}
