//! `eom stability --sweep`: the sleeping top's eigenvalues at 1000 values
//! of the spin, through A compiled once into a tape (`sweep::Spectrum`),
//! with and without the compilation; issue 15 asks for under 50 ms. And
//! the four-body bicycle of `benches/`, whose dependent speeds are kept
//! implicit: its numbers prepared from the derivation and its linearization
//! about upright straight running (the Jacobian of the integrated
//! equations) with the eigenvalues; issue 15 asks for under 1 s.

use std::collections::HashMap;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use eom_sim::sweep::Spectrum;

const SLEEPING_TOP: &str = include_str!("../../../models/stability/sleeping_top.eom");

fn sweep(c: &mut Criterion) {
    let checked = eom_lang::load("sleeping_top.eom", SLEEPING_TOP.as_bytes()).expect("checks");
    let model = eom_mech::lower(&checked).expect("lowers");
    let eom_mech::Worked::Exam(d) = eom_mech::derive_worked(&model).expect("derives") else {
        panic!("the sleeping top is a single body about a fixed point")
    };
    let l = &d.linearizations[0];
    let mut parameters: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    let initial = HashMap::new();
    c.bench_function("compile the sleeping top's A", |b| {
        b.iter(|| Spectrum::new(black_box(l)))
    });
    c.bench_function("sweep sleeping top, 1000 spins, compiled A", |b| {
        b.iter(|| {
            let mut spectrum = Spectrum::new(l);
            for i in 0..1000 {
                parameters.insert("w".to_string(), 200.0 * f64::from(i) / 999.0);
                black_box(spectrum.at(&parameters, &initial).expect("evaluates"));
            }
        })
    });
}

const BICYCLE: &str = include_str!("../../../benches/bicycle.eom");

fn bicycle(c: &mut Criterion) {
    let checked = eom_lang::load("bicycle.eom", BICYCLE.as_bytes()).expect("checks");
    let model = eom_mech::lower(&checked).expect("lowers");
    let eom_mech::Worked::System(d) = eom_mech::derive_worked(&model).expect("derives") else {
        panic!("the bicycle is a system")
    };
    let nominal = &model.linearizations[0];
    let settings = eom_sim::Settings::default();
    c.bench_function("bicycle: numbers from the derivation", |b| {
        b.iter(|| eom_sim::NumericModel::new(black_box(&*d), &settings).expect("has values"))
    });
    let numeric = eom_sim::NumericModel::new(&*d, &settings).expect("has values");
    c.bench_function("bicycle: linearization and eigenvalues", |b| {
        b.iter(|| {
            let p = numeric.perturbation(black_box(nominal)).expect("a motion");
            eom_mech::linearize::spectrum(p.first_order, 1).expect("converges")
        })
    });
}

criterion_group!(benches, sweep, bicycle);
criterion_main!(benches);
