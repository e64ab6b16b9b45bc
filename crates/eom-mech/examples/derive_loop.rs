//! The heavy top from text to derivation, N times (default 5000): a steady
//! workload for a profiler (`perf record`, `valgrind --tool=callgrind`),
//! where `phase_times` prints times.
//!
//! `cargo run --release -p eom-mech --example derive_loop -- 100`
fn main() {
    let text = include_str!("../../../models/heavy_top.eom");
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000);
    for _ in 0..n {
        let checked = eom_lang::load("heavy_top.eom", text.as_bytes()).expect("the model checks");
        let model = eom_mech::lower(&checked).expect("the model lowers");
        std::hint::black_box(eom_mech::derive(&model).expect("the model derives"));
    }
}
