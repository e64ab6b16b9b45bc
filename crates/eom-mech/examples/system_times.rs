//! Times the derivation of every system model (a profiling aid).
use std::time::Instant;

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/systems");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    paths.sort();
    let only = std::env::args().nth(1);
    for path in paths {
        if only
            .as_ref()
            .is_some_and(|o| !path.to_string_lossy().contains(o.as_str()))
        {
            continue;
        }
        let text = std::fs::read(&path).unwrap();
        let checked = eom_lang::load("model.eom", &text).unwrap();
        let model = eom_mech::lower(&checked).unwrap();
        let n = 20;
        let t = Instant::now();
        for _ in 0..n {
            eom_mech::derive_worked(&model).unwrap();
        }
        println!(
            "{}: derive {:?}",
            path.file_stem().unwrap().to_string_lossy(),
            t.elapsed() / n
        );
    }
}
