//! The whole derivation of the heavy top (questions 1 to 5, the solved form,
//! the Lagrange cross-check), and the pipeline from text; the derivation of
//! systems (Kane's method, reactions, integrals, the Lagrange cross-check and
//! the model's checks): the double pendulum and the gyroscope in gimbals;
//! constrained systems from their text (the constraints are classified and
//! the dependent speeds eliminated when the model is lowered): the rolling
//! disc and the four-bar linkage; and the four-body bicycle of `benches/`
//! and the published benchmark bicycle (their dependent speeds kept
//! implicit), from their text (issue 14 asks for under 1 s).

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

fn constrained(c: &mut Criterion) {
    let models = [
        (
            "text to derivation, rolling disc",
            include_str!("../../../models/constraints/rolling_disc.eom"),
        ),
        (
            "text to derivation, four-bar linkage",
            include_str!("../../../models/constraints/four_bar.eom"),
        ),
        (
            "text to derivation, bicycle",
            include_str!("../../../benches/bicycle.eom"),
        ),
        (
            "text to derivation, benchmark bicycle",
            include_str!("../../../benches/benchmark_bicycle.eom"),
        ),
    ];
    for (name, text) in models {
        c.bench_function(name, |b| {
            b.iter(|| {
                let checked =
                    eom_lang::load("model.eom", std::hint::black_box(text).as_bytes()).unwrap();
                let model = eom_mech::lower(&checked).unwrap();
                eom_mech::derive_worked(&model).unwrap()
            })
        });
    }
}

criterion_group!(benches, derivation, systems, constrained);
criterion_main!(benches);
