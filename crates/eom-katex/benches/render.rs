//! What one formula costs to render with the embedded KaTeX, once the
//! thread's KaTeX is loaded (the report renders hundreds per page).

use criterion::{criterion_group, criterion_main, Criterion};
use eom_katex::{render, Layout, Markup};
use std::hint::black_box;

/// The exam's equation (2) as eom prints it, a typical display formula.
const EQUATION: &str = r"A\ddot{\theta}+(C-A)\dot{\psi}^2\sin\theta\cos\theta+C\dot{\psi}\dot{\phi}\sin\theta=mgl\sin\theta";

fn render_formulas(c: &mut Criterion) {
    render(EQUATION, Layout::Display, Markup::default(), &[]).expect("renders");
    c.bench_function("render a display equation (HTML and MathML)", |b| {
        b.iter(|| render(black_box(EQUATION), Layout::Display, Markup::default(), &[]))
    });
    c.bench_function("render a symbol inline", |b| {
        b.iter(|| {
            render(
                black_box(r"\dot{\psi}"),
                Layout::Inline,
                Markup::default(),
                &[],
            )
        })
    });
}

criterion_group!(benches, render_formulas);
criterion_main!(benches);
