//! The generated heavy-top solver: one call of `rhs` (state → [q̇, q̈]) and
//! of `accelerations`, as an integrator makes them.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use eom_top::heavy_top::{accelerations, rhs, Params, INITIAL_STATE, N};

fn generated(c: &mut Criterion) {
    let p = Params::default();
    // A state away from θ = 0 with every rate nonzero, so that no term of
    // the right-hand side vanishes.
    let mut state = INITIAL_STATE;
    state[1] = 0.7;
    state[N] = 2.0;
    state[N + 1] = -0.3;
    c.bench_function("generated rhs, heavy top", |b| {
        b.iter(|| rhs(black_box(&p), 0.0, black_box(&state)))
    });
    let (q, qd) = state.split_at(N);
    let (q, qd): ([f64; N], [f64; N]) = (q.try_into().unwrap(), qd.try_into().unwrap());
    c.bench_function("generated accelerations, heavy top", |b| {
        b.iter(|| accelerations(black_box(&p), 0.0, black_box(&q), black_box(&qd)))
    });
}

criterion_group!(benches, generated);
criterion_main!(benches);
