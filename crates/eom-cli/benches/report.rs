//! `eom report` of the heavy top: in-process, from the model's text to the
//! page in memory (check, derive, simulate, plot, typeset every formula,
//! assemble), once the KaTeX engines are loaded; and as the whole process
//! a user starts, which also loads them and writes the file. The page's
//! size is printed too (the budget: under 1.5 MB, written in under 100 ms).

use std::hint::black_box;
use std::process::Command;

use criterion::{criterion_group, criterion_main, Criterion};

// The command's own modules, so that the bench times what `eom report`
// runs (the binary has no library to link against).
#[allow(dead_code)]
#[path = "../src/pipeline.rs"]
mod pipeline;
#[path = "../src/report.rs"]
mod report;

fn heavy_top_report(c: &mut Criterion) {
    let page = report::report_page(None).unwrap_or_else(|f| panic!("{}", f.message));
    println!("the heavy top's page: {} bytes", page.len());
    c.bench_function("eom report, in-process (KaTeX loaded)", |b| {
        b.iter(|| report::report_page(black_box(None)).map(|p| p.len()).ok())
    });
    let eom = env!("CARGO_BIN_EXE_eom");
    let out = std::env::temp_dir().join(format!("eom-bench-report-{}.html", std::process::id()));
    let mut group = c.benchmark_group("whole process");
    group.sample_size(20);
    group.bench_function("eom report -o FILE.html", |b| {
        b.iter(|| {
            let status = Command::new(eom)
                .args(["report", "-o"])
                .arg(&out)
                .status()
                .expect("eom runs");
            assert!(status.success());
        })
    });
    group.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, heavy_top_report);
criterion_main!(benches);
