//! The natural frequencies' letter never reads as one of the model's
//! names: with a spin parameter named `omega`, the sleeping top's fast
//! nutation is ω_n ≈ C ω/A, not ω ≈ C ω/A.

mod documents_support;

use documents_support::{derive_file, models_dir};

fn text_of(model: &str) -> String {
    let path = std::env::temp_dir().join(format!("eom-frequency-names-{}.eom", std::process::id()));
    std::fs::write(&path, model).unwrap();
    let d = derive_file(&path);
    let _ = std::fs::remove_file(&path);
    eom_emit::text_document(&d, None)
}

#[test]
fn a_parameter_named_omega_keeps_its_letter() {
    let source =
        std::fs::read_to_string(models_dir().join("stability").join("sleeping_top.eom")).unwrap();
    let plain = text_of(&source);
    assert!(plain.contains("ω ≈ C w/A"), "{plain}");
    let renamed = source
        .replace("w [1/s]", "omega [1/s]")
        .replace("gamma' = w", "gamma' = omega")
        .replace("w = 100", "omega = 100");
    let text = text_of(&renamed);
    assert!(text.contains("ω_n ≈ C ω/A"), "{text}");
    assert!(!text.contains("ω ≈ C ω/A"), "{text}");
}
