//! Every model in `models/` lowers and derives; the Lagrange cross-check
//! agrees with Newton–Euler; every first integral is verified.

use std::path::PathBuf;

fn models() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_model_derives_and_agrees_with_lagrange() {
    let paths = models();
    assert!(paths.len() >= 5, "{paths:?}");
    for path in paths {
        let text = std::fs::read(&path).unwrap();
        let checked = eom_lang::load(&path.display().to_string(), &text)
            .unwrap_or_else(|d| panic!("{}", d.render()));
        let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
        let derivation =
            eom_mech::derive(&model).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            derivation.lagrange.agrees,
            "{}: Lagrange disagrees",
            path.display()
        );
        assert!(
            derivation.solved.accelerations.is_some(),
            "{}",
            path.display()
        );
        for i in &derivation.integrals {
            assert!(
                i.verified,
                "{}: integral {} not verified",
                path.display(),
                i.expression
            );
        }
        println!(
            "{}: {} equations, {} integrals",
            path.display(),
            derivation.equations.len(),
            derivation.integrals.len()
        );
    }
}
