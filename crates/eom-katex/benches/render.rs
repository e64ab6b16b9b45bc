//! What formulas cost to render with the embedded KaTeX, once the thread's
//! KaTeX is loaded: one display equation, one inline symbol, and the heavy
//! top's whole LaTeX document (`heavy_top.tex`, `eom derive --format
//! latex`: 49 display and 20 inline formulas, what its report typesets),
//! one `render` call after another on this thread and with `render_all`.

use criterion::{criterion_group, criterion_main, Criterion};
use eom_katex::{render, render_all, Layout, Markup};
use std::hint::black_box;

/// The exam's equation (2) as eom prints it, a typical display formula.
const EQUATION: &str = r"A\ddot{\theta}+(C-A)\dot{\psi}^2\sin\theta\cos\theta+C\dot{\psi}\dot{\phi}\sin\theta=mgl\sin\theta";

const HEAVY_TOP: &str = include_str!("heavy_top.tex");

/// The document's `\[ … \]` and `\( … \)` formulas, in order.
fn formulas(document: &str) -> Vec<(&str, Layout)> {
    let mut out = Vec::new();
    let mut rest = document;
    loop {
        let display = rest.find("\\[").map(|i| (i, "\\]", Layout::Display));
        let inline = rest.find("\\(").map(|i| (i, "\\)", Layout::Inline));
        let Some((at, close, layout)) = [display, inline].into_iter().flatten().min_by_key(|x| x.0)
        else {
            return out;
        };
        let body = &rest[at + 2..];
        let end = body.find(close).expect("a closed formula");
        out.push((body[..end].trim(), layout));
        rest = &body[end + 2..];
    }
}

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
    let page = formulas(HEAVY_TOP);
    assert_eq!(page.len(), 69, "the heavy top's document has 69 formulas");
    let mut group = c.benchmark_group("the heavy top's 69 formulas");
    group.sample_size(10);
    group.bench_function("one render call each, one thread", |b| {
        b.iter(|| {
            page.iter()
                .map(|(f, l)| render(f, *l, Markup::default(), &[]).map(|h| h.len()))
                .collect::<Vec<_>>()
        })
    });
    eom_katex::warm_up();
    render_all(&page, Markup::default(), &[]);
    group.bench_function("render_all", |b| {
        b.iter(|| render_all(black_box(&page), Markup::default(), &[]))
    });
    group.finish();
}

criterion_group!(benches, render_formulas);
criterion_main!(benches);
