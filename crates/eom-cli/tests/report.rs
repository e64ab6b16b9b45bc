//! `eom report` as a user runs it, without a browser: the page of the
//! heavy top is written whole, its formulas typeset with nothing drawn in
//! red and no script needed for them; a model with errors exits 2 with the
//! diagnostics of `eom derive`, and writes nothing. (What a browser makes
//! of the pages is `tests/browser`, a step of `.ci/run` of its own.)

use std::path::PathBuf;
use std::process::{Command, Output};

fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(args)
        .output()
        .expect("eom runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-report-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_heavy_top_s_page_is_whole_and_needs_no_script() {
    let dir = temp_dir("top");
    let page = dir.join("top.html");
    let o = eom(&["report", "-o", page.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.stdout.is_empty(), "the page goes to its file only");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.ends_with("</html>\n"));
    assert!(!html.contains("katex-error"), "a formula drawn as an error");
    assert!(!html.contains("<script"), "the page runs no script");
    // Typeset when written: KaTeX's boxes for the eye, MathML for screen
    // readers, the fonts inside.
    assert!(html.matches("class=\"katex-display\"").count() > 40);
    assert!(html.matches("<math").count() > 60);
    assert!(html.contains("url(data:font/woff2;base64,"));
    assert!(
        !html.contains("url(fonts/"),
        "nothing fetched beside the page"
    );
    // The whole solution in the text's order, how each step was obtained,
    // the model's source, the plots.
    let order = [
        "<h2>The model</h2>",
        "<h2>1. Kinematics</h2>",
        "<h2>4. Equations of motion</h2>",
        "<h2>8. Solved form</h2>",
        "<h2>Simulation</h2>",
    ];
    let at: Vec<usize> = order.iter().map(|s| html.find(s).expect(s)).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{order:?} in order");
    assert!(html.contains("composition of angular velocities"));
    assert!(html.contains("<span class=\"line\">joint spherical at O"));
    assert_eq!(
        html.matches("<figure class=\"plot\">").count(),
        2,
        "coordinates and drift"
    );
    assert!(html.len() < 1_500_000, "{} bytes", html.len());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "no temporary left"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_model_with_errors_writes_nothing() {
    let dir = temp_dir("bad");
    let model = dir.join("bad.eom");
    std::fs::write(&model, "model \"bad\"\nreferential 0 (x0, y0, z0)\nframe a (u, v, z0) = rotate 0 by psi about z0\n").unwrap();
    let page = dir.join("bad.html");
    let o = eom(&[
        "report",
        model.to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let derive = eom(&["derive", model.to_str().unwrap()]);
    assert_eq!(derive.status.code(), Some(2));
    assert_eq!(o.stderr, derive.stderr, "the diagnostics of `eom derive`");
    assert!(String::from_utf8_lossy(&o.stderr).contains("eom::unknown_name"));
    assert!(!page.exists(), "no page");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "nothing but the model: {left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_model_s_page_is_written() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");
    let dir = temp_dir("all");
    // Every folder of models/, as the browser test takes them.
    let mut models = Vec::new();
    let mut folders = vec![PathBuf::from(root)];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "eom") {
                models.push(path);
            }
        }
    }
    assert!(models.len() >= 12);
    for model in models {
        let page = dir.join("page.html");
        let o = eom(&[
            "report",
            model.to_str().unwrap(),
            "-o",
            page.to_str().unwrap(),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}: {}",
            model.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        let html = std::fs::read_to_string(&page).unwrap();
        assert!(!html.contains("katex-error"), "{}", model.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_linearized_model_s_page_has_its_stability_section() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/stability/sleeping_top.eom"
    );
    let dir = temp_dir("stability");
    let page = dir.join("sleeping_top.html");
    let o = eom(&["report", model, "-o", page.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let html = std::fs::read_to_string(&page).unwrap();
    let stability = html
        .find("<h2>9. Linearization and stability</h2>")
        .expect("section 9");
    assert!(stability < html.find("<h2>Simulation</h2>").unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}
