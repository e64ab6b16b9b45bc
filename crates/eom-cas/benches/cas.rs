//! Canonicalization, d/dt and presentation of expressions of the heavy top's
//! size, and of a set about ten times larger (an asymmetric body turned by
//! three Euler angles).
//!
//! "Canonicalize" builds the expressions from their raw construction, the
//! way a derivation meets them: products of body-frame components, then
//! sums. The term counts are printed first.

use criterion::{criterion_group, criterion_main, Criterion};
use eom_cas::present::{Presenter, SymbolOrder};
use eom_cas::Expr;
use std::hint::black_box;

fn p(n: &str) -> Expr {
    Expr::param(n)
}

fn d(n: &str, k: u32) -> Expr {
    Expr::coord(n, k)
}

/// The heavy top (Euler angles ψ, θ, φ; A = B): H_O·z0 and the θ equation,
/// from the rates in the frame (u, w, z1): ω = θ̇ u + ψ̇ sin θ w +
/// (ψ̇ cos θ + φ̇) z1, z0 = sin θ w + cos θ z1.
fn heavy_top() -> Vec<Expr> {
    let th = d("theta", 0);
    let (s, c) = (th.sin(), th.cos());
    let (a, cc) = (p("A"), p("C"));
    let w_w = d("psi", 1) * &s;
    let w_z = d("psi", 1) * &c + d("phi", 1);
    // H_O·z0 = A ω_w sin θ + C ω_z cos θ
    let momentum = &a * &w_w * &s + &cc * &w_z * &c;
    // A θ̈ − A ψ̇² sin θ cos θ + C ω_z ψ̇ sin θ − m g l sin θ
    let nutation = &a * d("theta", 2) - &a * &w_w * d("psi", 1) * &c + &cc * &w_z * &w_w
        - p("m") * p("g") * p("l") * &s;
    vec![momentum, nutation]
}

/// An asymmetric body (A, B, C) turned by ψ about z0, θ about the line of
/// nodes, φ about the body axis, in gravity: the body rates, the kinetic
/// and potential energy, the three Euler equations
/// A ω̇₁ − (B − C) ω₂ ω₃ = M₁ (and cyclic) with the rates' derivatives
/// taken by d/dt, H_O·z0, and the body components of G's acceleration
/// l(ω̇ × e3 + ω × (ω × e3)) and its vertical component, H_O·x0, H_O·y0.
fn asymmetric_body() -> Vec<Expr> {
    let (th, ph) = (d("theta", 0), d("phi", 0));
    let (st, ct, sp, cp) = (th.sin(), th.cos(), ph.sin(), ph.cos());
    let (a, b, c) = (p("A"), p("B"), p("C"));
    let mgl = p("m") * p("g") * p("l");
    let w1 = d("psi", 1) * &st * &sp + d("theta", 1) * &cp;
    let w2 = d("psi", 1) * &st * &cp - d("theta", 1) * &sp;
    let w3 = d("psi", 1) * &ct + d("phi", 1);
    // z0 in body components, and the weight's moment about O for G on the
    // body axis at distance l: M = l e3 × (−m g z0).
    let z0 = [&st * &sp, &st * &cp, ct.clone()];
    let moment = [&mgl * &z0[1], -(&mgl * &z0[0]), Expr::zero()];
    let energy = (&a * &w1 * &w1 + &b * &w2 * &w2 + &c * &w3 * &w3) * Expr::frac(1, 2) + &mgl * &ct;
    let euler1 = &a * w1.dt() - (&b - &c) * &w2 * &w3 - &moment[0];
    let euler2 = &b * w2.dt() - (&c - &a) * &w3 * &w1 - &moment[1];
    let euler3 = &c * w3.dt() - (&a - &b) * &w1 * &w2 - &moment[2];
    let momentum = &a * &w1 * &z0[0] + &b * &w2 * &z0[1] + &c * &w3 * &z0[2];
    let l = p("l");
    let (dw1, dw2) = (w1.dt(), w2.dt());
    let a_g = [
        &l * (&dw2 + &w1 * &w3),
        &l * (&w2 * &w3 - &dw1),
        -(&l * (&w1 * &w1 + &w2 * &w2)),
    ];
    let vertical = &a_g[0] * &z0[0] + &a_g[1] * &z0[1] + &a_g[2] * &z0[2];
    // H_O in the fixed frame's horizontal directions: H·x0 and H·y0, with
    // x0, y0 in body components.
    let (sps, cps) = (d("psi", 0).sin(), d("psi", 0).cos());
    let x0 = [
        &cps * &cp - &sps * &ct * &sp,
        -(&cps * &sp) - &sps * &ct * &cp,
        &sps * &st,
    ];
    let y0 = [
        &sps * &cp + &cps * &ct * &sp,
        -(&sps * &sp) + &cps * &ct * &cp,
        -(&cps * &st),
    ];
    let h = [&a * &w1, &b * &w2, &c * &w3];
    let along = |e: &[Expr; 3]| &h[0] * &e[0] + &h[1] * &e[1] + &h[2] * &e[2];
    let mut all = vec![energy, euler1, euler2, euler3, momentum];
    all.extend(a_g);
    all.extend([vertical, along(&x0), along(&y0)]);
    all
}

fn terms(es: &[Expr]) -> usize {
    es.iter().map(|e| e.numerator().terms().len()).sum()
}

fn presenter() -> Presenter {
    Presenter::new(SymbolOrder::new([
        "psi", "theta", "phi", "m", "g", "l", "A", "B", "C",
    ]))
}

fn benches(c: &mut Criterion) {
    let top = heavy_top();
    let large = asymmetric_body();
    eprintln!(
        "terms: heavy top {} ({:?}), asymmetric body {} ({:?})",
        terms(&top),
        top.iter()
            .map(|e| e.numerator().terms().len())
            .collect::<Vec<_>>(),
        terms(&large),
        large
            .iter()
            .map(|e| e.numerator().terms().len())
            .collect::<Vec<_>>(),
    );
    c.bench_function("canonicalize: heavy top", |b| b.iter(heavy_top));
    c.bench_function("canonicalize: 10x", |b| b.iter(asymmetric_body));
    let dt = |es: &[Expr]| es.iter().map(Expr::dt).collect::<Vec<_>>();
    c.bench_function("dt: heavy top", |b| b.iter(|| dt(black_box(&top))));
    c.bench_function("dt: 10x", |b| b.iter(|| dt(black_box(&large))));
    // A fresh presenter each time: a presenter remembers what it presented,
    // and the bench measures the searches.
    let present = |es: &[Expr]| {
        let presenter = presenter();
        es.iter()
            .map(|e| presenter.present(e).shape)
            .collect::<Vec<_>>()
    };
    let presenter = presenter();
    for (name, es) in [("heavy top", &top), ("10x", &large)] {
        for e in es {
            let shown = presenter.present(e);
            let r = &shown.report;
            eprintln!(
                "{name}: {}\n  ({:?}, {} iterations, {} nodes)",
                shown.shape, r.stop_reason, r.iterations, r.nodes
            );
        }
    }
    c.bench_function("present: heavy top", |b| {
        b.iter(|| present(black_box(&top)))
    });
    c.bench_function("present: 10x", |b| b.iter(|| present(black_box(&large))));
}

criterion_group!(cas, benches);
criterion_main!(cas);
