//! Canonicalization, d/dt and presentation of an expression of the heavy
//! top's size, and of one about ten times larger.

use criterion::{criterion_group, criterion_main, Criterion};
use eom_cas::present::{Presenter, SymbolOrder};
use eom_cas::Expr;

fn p(n: &str) -> Expr {
    Expr::param(n)
}

fn d(n: &str, k: u32) -> Expr {
    Expr::coord(n, k)
}

/// The heavy top's H·z0 and nutation equation, built the way the
/// derivation builds them: products of sines and cosines, then sums.
fn heavy_top_size() -> Expr {
    let th = d("theta", 0);
    let (s, c) = (th.sin(), th.cos());
    let momentum = (p("A") * &s * &s + p("C") * &c * &c) * d("psi", 1) + p("C") * d("phi", 1) * &c;
    let nutation = p("A") * d("theta", 2)
        + (p("C") - p("A")) * d("psi", 1) * d("psi", 1) * &s * &c
        + p("C") * d("psi", 1) * d("phi", 1) * &s
        - p("m") * p("g") * p("l") * &s;
    momentum + nutation
}

/// An asymmetric body's kinetic energy in yaw–pitch–roll angles: the three
/// body rates squared, about ten times the terms of the top's.
fn ten_times_larger() -> Expr {
    let (th, ph) = (d("theta", 0), d("phi", 0));
    let w1 = d("phi", 1) - d("psi", 1) * th.sin();
    let w2 = d("theta", 1) * ph.cos() + d("psi", 1) * th.cos() * ph.sin();
    let w3 = d("psi", 1) * th.cos() * ph.cos() - d("theta", 1) * ph.sin();
    (p("A") * &w1 * &w1 + p("B") * &w2 * &w2 + p("C") * &w3 * &w3) * Expr::frac(1, 2)
        + p("m") * p("g") * p("l") * th.cos() * ph.cos()
}

fn presenter() -> Presenter {
    Presenter::new(SymbolOrder::new([
        "psi", "theta", "phi", "m", "g", "l", "A", "B", "C",
    ]))
}

fn benches(c: &mut Criterion) {
    let top = heavy_top_size();
    let large = ten_times_larger();
    eprintln!(
        "terms: top {}, larger {}",
        top.numerator().terms().len(),
        large.numerator().terms().len()
    );
    c.bench_function("canonicalize: heavy top size", |b| b.iter(heavy_top_size));
    c.bench_function("canonicalize: 10x", |b| b.iter(ten_times_larger));
    c.bench_function("dt: heavy top size", |b| {
        b.iter(|| std::hint::black_box(&top).dt())
    });
    c.bench_function("dt: 10x", |b| b.iter(|| std::hint::black_box(&large).dt()));
    let presenter = presenter();
    c.bench_function("present: heavy top size", |b| {
        b.iter(|| presenter.present(std::hint::black_box(&top)))
    });
    c.bench_function("present: 10x", |b| {
        b.iter(|| presenter.present(std::hint::black_box(&large)))
    });
}

criterion_group!(cas, benches);
criterion_main!(cas);
