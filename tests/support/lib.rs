//! What the workspace-level tests share: the models of `models/` and the
//! pipeline from text to derivation.

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `models/*.eom`, sorted: adding a model adds it to every test
/// that iterates over them.
pub fn models() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .expect("models/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    out.sort();
    out
}

/// Parses, checks, lowers and derives a model text; panics with the
/// rendered diagnostics on failure.
pub fn derive_text(name: &str, text: &str) -> eom_mech::Derivation {
    let checked =
        eom_lang::load(name, text.as_bytes()).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// [`derive_text`] on a file.
pub fn derive_file(path: &Path) -> eom_mech::Derivation {
    let text = std::fs::read_to_string(path).expect("readable model");
    derive_text(&path.display().to_string(), &text)
}

/// The heavy top's model text.
pub fn heavy_top_text() -> String {
    std::fs::read_to_string(root().join("models/heavy_top.eom")).expect("models/heavy_top.eom")
}
