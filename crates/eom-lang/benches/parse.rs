//! Parsing and checking the reference model.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

fn parse_and_check(c: &mut Criterion) {
    c.bench_function("parse heavy_top.eom", |b| {
        b.iter(|| eom_lang::parse(black_box(HEAVY_TOP.as_bytes())).expect("parses"))
    });
    let tree = eom_lang::parse(HEAVY_TOP.as_bytes()).expect("parses");
    c.bench_function("check heavy_top.eom", |b| {
        b.iter(|| eom_lang::check(black_box(&tree)).expect("checks"))
    });
    c.bench_function("parse and check heavy_top.eom", |b| {
        b.iter(|| eom_lang::load("heavy_top.eom", black_box(HEAVY_TOP.as_bytes())).expect("loads"))
    });
}

criterion_group!(benches, parse_and_check);
criterion_main!(benches);
