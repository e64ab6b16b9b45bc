//! What the document tests share: the models of `models/` derived, and
//! the pieces of a LaTeX document (its formulas, a boxed result, the sides
//! of a screw).

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use eom_mech::{Derivation, SystemDerivation, Worked};

/// The workspace's `models/` directory.
pub fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// Every model file, sorted by name.
pub fn model_paths() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(models_dir())
        .expect("the models directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "eom"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 5, "models: {paths:?}");
    paths
}

/// The derivation of a model file.
pub fn derive_file(path: &Path) -> Derivation {
    let name = path.display().to_string();
    let text = std::fs::read(path).expect("a model file");
    let checked = eom_lang::load(&name, &text).unwrap_or_else(|e| panic!("{}", e.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|e| panic!("{}", e.render()));
    eom_mech::derive(&model).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The derivation of `models/NAME.eom`.
pub fn derivation(name: &str) -> Derivation {
    derive_file(&models_dir().join(format!("{name}.eom")))
}

/// Every model's derivation.
pub fn all_derivations() -> Vec<Derivation> {
    model_paths().iter().map(|p| derive_file(p)).collect()
}

/// Every model file of `models/systems/` (several bodies), sorted by name.
pub fn system_paths() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(models_dir().join("systems"))
        .expect("the systems directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "eom"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 5, "systems: {paths:?}");
    paths
}

/// The derivation of a system's model file (which must derive as one).
pub fn derive_system_file(path: &Path) -> SystemDerivation {
    let name = path.display().to_string();
    let text = std::fs::read(path).expect("a model file");
    let checked = eom_lang::load(&name, &text).unwrap_or_else(|e| panic!("{}", e.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|e| panic!("{}", e.render()));
    match eom_mech::derive_worked(&model) {
        Ok(Worked::System(d)) => *d,
        Ok(Worked::Exam(_)) => panic!("{name}: derived as a single body"),
        Err(e) => panic!("{name}: {e}"),
    }
}

/// The text with every white-space character removed.
pub fn squeeze(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// The terminal columns of a line (combining marks take none).
pub fn columns(line: &str) -> usize {
    eom_emit::names::display_width(line)
}

/// The text with its precomposed hatted letters (û, ŵ, ẑ) written as a
/// letter and a combining circumflex, as the documents print them.
pub fn decompose(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            'û' => out.push_str("u\u{302}"),
            'ŵ' => out.push_str("w\u{302}"),
            'ẑ' => out.push_str("z\u{302}"),
            'ŷ' => out.push_str("y\u{302}"),
            other => out.push(other),
        }
    }
    out
}

fn between(text: &str, open: &str, close: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find(open) {
        let after = &rest[start + open.len()..];
        let end = after.find(close).expect("a closed formula");
        out.push(after[..end].to_string());
        rest = &after[end + close.len()..];
    }
    out
}

/// The displayed formulas, `\[ … \]`.
pub fn display_formulas(latex: &str) -> Vec<String> {
    between(latex, "\\[ ", " \\]")
}

/// The inline formulas, `\( … \)`.
pub fn inline_formulas(latex: &str) -> Vec<String> {
    between(latex, "\\(", "\\)")
}

/// The content of the braces opened at byte `open` (just after `{`).
fn braced(s: &str, open: usize) -> &str {
    let mut depth = 1;
    for (i, c) in s[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return &s[open..open + i];
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced braces in {s}")
}

/// What `\boxed{…}` holds in a formula, if it has one.
pub fn boxed_content(formula: &str) -> Option<String> {
    let start = formula.find("\\boxed{")? + "\\boxed{".len();
    Some(braced(formula, start).trim().to_string())
}

/// The resultant and the moment of the last screw of a formula.
pub fn last_screw_sides(formula: &str) -> Vec<String> {
    let start = formula.rfind("\\begin{Bmatrix}").expect("a screw") + "\\begin{Bmatrix}".len();
    let end = start
        + formula[start..]
            .find("\\end{Bmatrix}")
            .expect("a closed screw");
    formula[start..end]
        .split(" \\\\ ")
        .map(|s| s.trim().to_string())
        .collect()
}
