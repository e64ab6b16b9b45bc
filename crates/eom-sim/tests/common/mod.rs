//! What the linearization tests share: the models under `models/` that
//! have a `linearize` statement, and their derivations.

use std::path::{Path, PathBuf};

use eom_mech::Worked;

/// The workspace's `models/`.
pub fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// Whether a model's text has a `linearize` statement (comments aside).
pub fn has_linearize(text: &str) -> bool {
    text.lines().any(|l| {
        let l = l.trim_start();
        l.strip_prefix("linearize")
            .is_some_and(|rest| rest.starts_with(char::is_whitespace))
    })
}

/// Every model file under `models/` with a `linearize`, sorted.
pub fn linearized_model_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "eom") {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(&models_dir(), &mut files);
    files.retain(|p| has_linearize(&std::fs::read_to_string(p).unwrap()));
    files.sort();
    files
}

/// The derivation of the model at `path`, panicking with its diagnostics.
pub fn derive_file(path: &Path) -> Worked {
    let text = std::fs::read(path).unwrap();
    let shown = path.display().to_string();
    let checked = eom_lang::load(&shown, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive_worked(&model).unwrap_or_else(|e| panic!("{shown}: {e}"))
}
