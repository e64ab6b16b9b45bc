//! A model text derived as a system, for the tests that read one.

use eom_mech::{derive_worked, SystemDerivation, Worked};

/// The system derivation of `text` (named `file` in messages); panics when
/// the model is refused or is derived as the exam's single body.
pub fn system(file: &str, text: &str) -> SystemDerivation {
    let checked = eom_lang::load(file, text.as_bytes()).unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    match derive_worked(&model).unwrap() {
        Worked::System(d) => *d,
        Worked::Exam(_) => panic!("{file} is derived as a single body, not a system"),
    }
}
