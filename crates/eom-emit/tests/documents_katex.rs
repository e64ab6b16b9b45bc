//! Every formula of every model's LaTeX document renders with KaTeX:
//! display formulas in display mode, inline ones inline, errors thrown,
//! with the crate's compatibility macros (the embedded KaTeX 0.16.4 lacks
//! `\dddot`). KaTeX is the one the `eom-katex` crate embeds (through
//! cargo): no Node, no system package. The documents are the default
//! (mixed-basis) ones and those with every vector resolved on each frame's
//! basis, whose coefficients are other sums than the exam's.

mod documents_support;

use std::collections::HashSet;

use documents_support::*;
use eom_emit::KATEX_COMPATIBILITY_MACROS;
use eom_emit::{latex_document, latex_document_with, Basis, DocumentOptions};
use eom_katex::{render, Layout, Markup};

/// The errors KaTeX reports, one per failing formula, rendered on two
/// threads (each loads its own KaTeX).
fn render_all(formulas: &[(String, bool)]) -> Vec<String> {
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
    std::thread::scope(|scope| {
        let workers: Vec<_> = formulas
            .chunks(formulas.len().div_ceil(2).max(1))
            .map(|chunk| {
                scope.spawn(move || chunk.iter().filter_map(render_one).collect::<Vec<_>>())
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

#[test]
fn the_renderer_reports_errors() {
    let failures = render_all(&[
        (r"\frac{1}{".to_string(), true),
        (r"x^2^3".to_string(), true),
        (r"\dddot{\phi}".to_string(), false),
    ]);
    assert_eq!(failures.len(), 2, "{failures:?}");
}
