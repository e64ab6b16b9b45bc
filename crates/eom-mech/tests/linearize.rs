//! The eigenvalues of a linearization along a sweep: every value gives an
//! answer (nalgebra's unbounded eigenvalue iteration looped for ever at
//! some spins of the sleeping top), and the verdict changes once, at the
//! classic critical spin C w = sqrt(4 A m g l).

use std::collections::HashMap;

#[test]
fn a_sweep_of_the_sleeping_top_always_answers_and_changes_at_the_critical_spin() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/stability/sleeping_top.eom"
    );
    let text = std::fs::read(path).expect("the model is in the repository");
    let checked = eom_lang::load("sleeping_top.eom", &text).expect("checks");
    let model = eom_mech::lower(&checked).expect("lowers");
    let eom_mech::Worked::Exam(d) = eom_mech::derive_worked(&model).expect("derives") else {
        panic!("a single body about a fixed point")
    };
    let l = &d.linearizations[0];
    let mut parameters: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    let value = |p: &HashMap<String, f64>, n: &str| p[n];
    let critical = (4.0
        * value(&parameters, "A")
        * value(&parameters, "m")
        * value(&parameters, "g")
        * value(&parameters, "l"))
    .sqrt()
        / value(&parameters, "C");
    let mut changes = Vec::new();
    let mut previous = None;
    for i in 0..1000 {
        let w = 200.0 * f64::from(i) / 999.0;
        parameters.insert("w".into(), w);
        let (roots, verdict) = l
            .eigenvalues_at(&parameters, &HashMap::new())
            .unwrap_or_else(|e| panic!("w = {w}: {e}"));
        assert_eq!(roots.len(), 4, "w = {w}");
        if previous.is_some_and(|p| p != verdict) {
            changes.push(w);
        }
        previous = Some(verdict);
    }
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert!(
        (changes[0] - critical).abs() < 0.21,
        "{} vs {critical}",
        changes[0]
    );
}
