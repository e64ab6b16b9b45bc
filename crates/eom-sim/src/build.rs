//! The `build.rs` helper: generate a model's solver module into `OUT_DIR`.
//!
//! In `build.rs`, `eom_sim::build::generate("models/heavy_top.eom");`
//! then, in the crate, `include!(concat!(env!("OUT_DIR"), "/heavy_top.rs"));`
//! (`crates/eom-top` does exactly this).

use std::path::{Path, PathBuf};

/// Reads, checks and derives the model at `path` (relative to the crate's
/// manifest directory), writes the generated module to
/// `$OUT_DIR/<file stem>.rs`, and tells cargo to rerun when the model
/// changes. A model error stops the build with the rendered diagnostics.
pub fn generate(path: impl AsRef<Path>) -> PathBuf {
    match try_generate(path.as_ref()) {
        Ok(out) => out,
        Err(message) => {
            for line in message.lines() {
                println!("cargo:warning={line}");
            }
            panic!(
                "eom could not generate a solver from {}:\n{message}",
                path.as_ref().display()
            );
        }
    }
}

/// [`generate`], returning the error text instead of stopping the build.
pub fn try_generate(path: &Path) -> Result<PathBuf, String> {
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let model_path = manifest.join(path);
    println!("cargo:rerun-if-changed={}", model_path.display());
    let code = crate::generate_module(&model_path)?;
    let out_dir =
        std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set: call this from build.rs")?;
    let stem = model_path
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or("the model path has no file name")?;
    let out = PathBuf::from(out_dir).join(format!("{stem}.rs"));
    std::fs::write(&out, code).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    Ok(out)
}
