//! Every LaTeX formula of the test set renders under KaTeX with errors
//! thrown, with the crate's compatibility macros. KaTeX is the one the
//! `eom-katex` crate embeds (through cargo): no Node, no system package.

mod common;

use common::*;
use eom_emit::{latex, latex_symbol, latex_unit_vector, KATEX_COMPATIBILITY_MACROS};
use eom_katex::{render, Layout, Markup};

/// Renders `formula` inline, and returns KaTeX's message when it fails.
fn katex_render(formula: &str) -> Result<(), String> {
    render(
        formula,
        Layout::Inline,
        Markup::Mathml,
        KATEX_COMPATIBILITY_MACROS,
    )
    .map(drop)
    .map_err(|e| e.to_string())
}

/// Every formula the other tests print.
fn formula_set() -> Vec<String> {
    let mut all: Vec<String> = exam_shapes().iter().map(latex).collect();
    all.extend(layout_cases().iter().map(|c| latex(&c.shape)));
    all.extend(name_cases().iter().map(|(s, _, _)| latex_symbol(s)));
    all.extend(
        unit_vector_cases()
            .iter()
            .map(|(n, _, _)| latex_unit_vector(n)),
    );
    let velocity: Vec<_> = velocity_components()
        .iter()
        .map(present)
        .zip(["u", "w"])
        .collect();
    all.push(format!(
        "\\boldsymbol{{v}}_G=l({})",
        latex_vector(&velocity)
    ));
    all.sort();
    all.dedup();
    all
}

#[test]
fn every_formula_of_the_test_set_renders() {
    let formulas = formula_set();
    assert!(formulas.len() > 60, "{} formulas", formulas.len());
    let not_ascii: Vec<&String> = formulas.iter().filter(|f| !f.is_ascii()).collect();
    assert!(not_ascii.is_empty(), "LaTeX must be ASCII: {not_ascii:?}");
    let failures: Vec<String> = std::thread::scope(|scope| {
        let workers: Vec<_> = formulas
            .chunks(formulas.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|f| katex_render(f).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a worker"))
            .collect()
    });
    assert!(
        failures.is_empty(),
        "KaTeX rejects {} formula(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_renderer_reports_errors() {
    assert!(katex_render(r"\frac{1}{").is_err());
    assert!(katex_render(r"\notacommand x").is_err());
    assert!(katex_render(r"x^2^3").is_err());
    assert!(katex_render("\\dot{ψ}").is_err(), "Unicode in math");
    assert!(katex_render(r"\dot{\psi}").is_ok());
}
