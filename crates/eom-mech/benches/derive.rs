//! The whole derivation of the heavy top (questions 1 to 5, the solved form,
//! the Lagrange cross-check), and the pipeline from text.

use criterion::{criterion_group, criterion_main, Criterion};

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

fn derivation(c: &mut Criterion) {
    let checked = eom_lang::load("heavy_top.eom", HEAVY_TOP.as_bytes()).expect("the model checks");
    let model = eom_mech::lower(&checked).expect("the model lowers");
    c.bench_function("derive heavy top", |b| {
        b.iter(|| eom_mech::derive(std::hint::black_box(&model)).expect("derives"))
    });
    c.bench_function("text to derivation, heavy top", |b| {
        b.iter(|| {
            let checked =
                eom_lang::load("heavy_top.eom", std::hint::black_box(HEAVY_TOP).as_bytes())
                    .unwrap();
            let model = eom_mech::lower(&checked).unwrap();
            eom_mech::derive(&model).unwrap()
        })
    });
}

criterion_group!(benches, derivation);
criterion_main!(benches);
