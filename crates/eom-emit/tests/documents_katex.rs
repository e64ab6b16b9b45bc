//! Every formula of every model's LaTeX document renders with KaTeX:
//! display formulas in display mode, inline ones inline, errors thrown,
//! with the crate's compatibility macros (the embedded KaTeX 0.16.4 lacks
//! `\dddot`). KaTeX is the one the `eom-katex` crate embeds (through
//! cargo): no Node, no system package. The documents are the default
//! (mixed-basis) ones and those with every vector resolved on each frame's
//! basis, whose coefficients are other sums than the exam's, of every model
//! of `models/` and, printed from their outline, of every system of
//! `models/systems/`.

mod documents_support;

use std::collections::{HashMap, HashSet};

use documents_support::*;
use eom_emit::KATEX_COMPATIBILITY_MACROS;
use eom_emit::{
    latex_document, latex_document_with, latex_system_document, Basis, DocumentOptions,
};
use eom_katex::{render, Layout, Markup};

/// The errors KaTeX reports, one per failing formula, rendered on two
/// threads (each loads its own KaTeX).
fn render_all(formulas: &[(String, bool)]) -> Vec<String> {
    failing(formulas).into_iter().map(|(_, e)| e).collect()
}

/// Each failing formula's index and KaTeX's error, in order, rendered on
/// two threads (each loads its own KaTeX).
fn failing(formulas: &[(String, bool)]) -> Vec<(usize, String)> {
    let render_one = |(formula, display): &(String, bool)| {
        let layout = if *display {
            Layout::Display
        } else {
            Layout::Inline
        };
        render(formula, layout, Markup::Mathml, KATEX_COMPATIBILITY_MACROS)
            .err()
            .map(|e| e.to_string())
    };
    let chunk = formulas.len().div_ceil(2).max(1);
    std::thread::scope(|scope| {
        let workers: Vec<_> = formulas
            .chunks(chunk)
            .enumerate()
            .map(|(c, formulas)| {
                scope.spawn(move || {
                    formulas
                        .iter()
                        .enumerate()
                        .filter_map(|(i, f)| render_one(f).map(|e| (c * chunk + i, e)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a renderer thread"))
            .collect()
    })
}

#[test]
fn every_formula_of_every_model_renders() {
    let mut formulas: Vec<(String, bool)> = Vec::new();
    let mut seen: HashSet<(String, bool)> = HashSet::new();
    let mut add = |latex: &str| {
        let display = display_formulas(latex).into_iter().map(|f| (f, true));
        let inline = inline_formulas(latex).into_iter().map(|f| (f, false));
        for f in display.chain(inline) {
            if seen.insert(f.clone()) {
                formulas.push(f);
            }
        }
    };
    let mut resolved = 0;
    for d in all_derivations() {
        add(&latex_document(&d, None));
        for frame in d.model.tree.frames() {
            let options = DocumentOptions {
                basis: Basis::Frame(frame),
                ..DocumentOptions::default()
            };
            let latex = latex_document_with(&d, &options);
            resolved += usize::from(latex.contains("both resolved on the basis"));
            add(&latex);
        }
    }
    assert!(resolved >= 20, "{resolved} resolved documents");
    assert!(formulas.len() > 200, "{} formulas", formulas.len());
    let failures = render_all(&formulas);
    assert!(
        failures.is_empty(),
        "KaTeX rejects {} formula(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Every formula of every system's LaTeX document (display formulas in
/// display mode, inline ones inline), mixed and resolved on each frame:
/// a formula KaTeX refuses fails the test, named with the first document
/// that prints it.
#[test]
fn every_formula_of_every_system_renders() {
    let mut formulas: Vec<(String, bool)> = Vec::new();
    let mut first_seen: HashMap<(String, bool), String> = HashMap::new();
    let mut documents = 0;
    let mut display = 0;
    for path in system_paths() {
        let d = derive_system_file(&path);
        let name = path.file_stem().expect("a file name").to_string_lossy();
        let bases = std::iter::once((Basis::Mixed, "mixed".to_string())).chain(
            d.model.tree.frames().map(|f| {
                (
                    Basis::Frame(f),
                    format!("--basis {}", d.model.tree.frame_name(f)),
                )
            }),
        );
        for (basis, label) in bases {
            let options = DocumentOptions {
                basis,
                ..DocumentOptions::default()
            };
            let latex = latex_system_document(&d, &options);
            documents += 1;
            let shown = display_formulas(&latex);
            assert!(!shown.is_empty(), "{name} ({label}): no display formula");
            display += shown.len();
            let shown = shown.into_iter().map(|f| (f, true));
            let inline = inline_formulas(&latex).into_iter().map(|f| (f, false));
            for f in shown.chain(inline) {
                if !first_seen.contains_key(&f) {
                    first_seen.insert(f.clone(), format!("{name} ({label})"));
                    formulas.push(f);
                }
            }
        }
    }
    assert!(documents >= 20, "{documents} documents");
    assert!(display > 500, "{display} display formulas");
    let failures: Vec<String> = failing(&formulas)
        .into_iter()
        .map(|(i, e)| format!("{}: {e}", first_seen[&formulas[i]]))
        .collect();
    assert!(
        failures.is_empty(),
        "KaTeX rejects {} formula(s) of the systems' documents:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_renderer_reports_errors() {
    let failures = render_all(&[
        (r"\frac{1}{".to_string(), true),
        (r"x^2^3".to_string(), true),
        (r"\dddot{\phi}".to_string(), false),
    ]);
    assert_eq!(failures.len(), 2, "{failures:?}");
    let formulas: Vec<(String, bool)> = ["x", r"\frac{1}{", "y", "z", r"x^2^3"]
        .map(|f| (f.to_string(), true))
        .into();
    let at: Vec<usize> = failing(&formulas).into_iter().map(|(i, _)| i).collect();
    assert_eq!(at, [1, 4]);
}
