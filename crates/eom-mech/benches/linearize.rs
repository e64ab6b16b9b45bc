//! Linearization and stability: the sleeping top's whole derivation with
//! its `linearize` analysis (nominal checked, cyclic coordinates, matrices,
//! characteristic polynomial, stability conditions, eigenvalues), the
//! analysis alone on its solved form, and the eigenvalues at one value of
//! the spin from the exact expressions (`eigenvalues_at`; a sweep compiles
//! A once instead: eom-sim's `benches/sweep.rs`).

use std::collections::HashMap;

use criterion::{criterion_group, criterion_main, Criterion};

const SLEEPING_TOP: &str = include_str!("../../../models/stability/sleeping_top.eom");

fn linearization(c: &mut Criterion) {
    let checked = eom_lang::load("sleeping_top.eom", SLEEPING_TOP.as_bytes()).expect("checks");
    let model = eom_mech::lower(&checked).expect("lowers");
    c.bench_function("derive sleeping top with its linearization", |b| {
        b.iter(|| eom_mech::derive_worked(std::hint::black_box(&model)).expect("derives"))
    });
    let eom_mech::Worked::Exam(d) = eom_mech::derive_worked(&model).expect("derives") else {
        panic!("the sleeping top is a single body about a fixed point")
    };
    c.bench_function(
        "linearize sleeping top (matrices, polynomial, conditions, eigenvalues)",
        |b| {
            b.iter(|| {
                eom_mech::linearize::linearize_all(std::hint::black_box(&model), &d.solved)
                    .expect("linearizes")
            })
        },
    );
    let l = &d.linearizations[0];
    let mut parameters: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    let initial = HashMap::new();
    parameters.insert("w".to_string(), 150.0);
    c.bench_function(
        "eigenvalues of the sleeping top at one spin, exact expressions",
        |b| {
            b.iter(|| {
                std::hint::black_box(l.eigenvalues_at(&parameters, &initial).expect("evaluates"))
            })
        },
    );
}

criterion_group!(benches, linearization);
criterion_main!(benches);
