//! `eom derive` end to end: the embedded heavy top from text to the printed
//! worked solution, in-process (read, check, lower, derive, present, print)
//! and as the whole process a user starts.

use std::hint::black_box;
use std::process::{Command, Stdio};

use criterion::{criterion_group, criterion_main, Criterion};

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

fn text_to_document(format: &str) -> String {
    let checked = eom_lang::load("heavy_top.eom", HEAVY_TOP.as_bytes()).expect("the model checks");
    let model = eom_mech::lower(&checked).expect("the model lowers");
    let d = eom_mech::derive(&model).expect("the model derives");
    match format {
        "text" => eom_emit::text_document(&d, None),
        "latex" => eom_emit::latex_document(&d, None),
        "json" => eom_emit::json_document(&d, None).to_string(),
        _ => unreachable!("a format of this bench"),
    }
}

fn end_to_end(c: &mut Criterion) {
    for format in ["text", "latex", "json"] {
        c.bench_function(&format!("eom derive --format {format}, in-process"), |b| {
            b.iter(|| text_to_document(black_box(format)))
        });
    }
    let eom = env!("CARGO_BIN_EXE_eom");
    let mut group = c.benchmark_group("whole process");
    group.sample_size(30);
    for args in [
        &["derive"][..],
        &["derive", "--only", "equations"],
        &["check"],
    ] {
        group.bench_function(format!("eom {}", args.join(" ")), |b| {
            b.iter(|| {
                let status = Command::new(eom)
                    .args(args)
                    .stdout(Stdio::null())
                    .status()
                    .expect("eom runs");
                assert!(status.success());
            })
        });
    }
    group.finish();
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
