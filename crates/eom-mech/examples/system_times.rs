//! Times the lowering (constraints included) and the derivation of every
//! system and constrained model, or of those whose path contains the
//! argument, or the model file it names (a profiling aid).
use std::time::Instant;

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");
    let mut paths: Vec<_> = ["systems", "constraints"]
        .iter()
        .flat_map(|d| std::fs::read_dir(format!("{root}/{d}")).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    paths.sort();
    let only = std::env::args().nth(1);
    // A path of a model file outside models/ is timed alone.
    if let Some(file) = only.as_ref().filter(|o| o.ends_with(".eom")) {
        paths = vec![std::path::PathBuf::from(file)];
    }
    let runs: u32 = std::env::args()
        .nth(2)
        .and_then(|n| n.parse().ok())
        .unwrap_or(20);
    for path in paths {
        if only
            .as_ref()
            .is_some_and(|o| !path.to_string_lossy().contains(o.as_str()))
        {
            continue;
        }
        let text = std::fs::read(&path).unwrap();
        let checked = eom_lang::load("model.eom", &text).unwrap();
        let t = Instant::now();
        let model = eom_mech::lower(&checked).unwrap();
        let lowered = t.elapsed();
        let t = Instant::now();
        for _ in 0..runs {
            eom_mech::derive_worked(&model).unwrap();
        }
        println!(
            "{}: lower {lowered:?}, derive {:?}",
            path.file_stem().unwrap().to_string_lossy(),
            t.elapsed() / runs
        );
    }
}
