//! The interpreted path of `eom simulate`: the derivation's compiled
//! evaluation tapes run at a state (what one right-hand-side call of the
//! integrator costs without generated code), and a whole default run.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use eom_sim::{simulate, NumericModel, RunOptions, Settings};

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

fn interpreted(c: &mut Criterion) {
    let checked = eom_lang::load("heavy_top.eom", HEAVY_TOP.as_bytes()).expect("the model checks");
    let model = eom_mech::lower(&checked).expect("the model lowers");
    let derivation = eom_mech::derive(&model).expect("the model derives");
    let numeric = NumericModel::new(&derivation, &Settings::default()).expect("regular");
    let mut state = numeric.initial_state();
    let n = numeric.dimension();
    state[1] = 0.7;
    state[n] = 2.0;
    state[n + 1] = -0.3;
    c.bench_function("interpreted accelerations, heavy top", |b| {
        b.iter(|| numeric.accelerations(0.0, black_box(&state)))
    });
    c.bench_function("interpreted integrals, heavy top", |b| {
        b.iter(|| numeric.integrals(0.0, black_box(&state)))
    });
    c.bench_function("prepare the numeric model, heavy top", |b| {
        b.iter(|| NumericModel::new(black_box(&derivation), &Settings::default()))
    });
    // `eom simulate`'s default run: 1 s, 11 samples, rtol 1e-10.
    let options = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    c.bench_function("simulate the default run, heavy top", |b| {
        b.iter(|| simulate(black_box(&numeric), &options).expect("a regular run"))
    });
}

criterion_group!(benches, interpreted);
criterion_main!(benches);
