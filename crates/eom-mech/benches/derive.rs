//! The whole derivation of the heavy top (questions 1 to 5, the solved form,
//! the Lagrange cross-check), and the pipeline from text; the derivation of
//! systems (Kane's method, reactions, integrals, the Lagrange cross-check and
//! the model's checks): the double pendulum and the gyroscope in gimbals.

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

fn systems(c: &mut Criterion) {
    let models = [
        (
            "derive double pendulum",
            include_str!("../../../models/systems/double_pendulum.eom"),
        ),
        (
            "derive gyroscope in gimbals",
            include_str!("../../../models/systems/gyroscope_gimbals.eom"),
        ),
    ];
    for (name, text) in models {
        let checked = eom_lang::load("system.eom", text.as_bytes()).expect("the model checks");
        let model = eom_mech::lower(&checked).expect("the model lowers");
        c.bench_function(name, |b| {
            b.iter(|| eom_mech::derive_worked(std::hint::black_box(&model)).expect("derives"))
        });
    }
}

criterion_group!(benches, derivation, systems);
criterion_main!(benches);
