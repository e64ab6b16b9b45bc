//! Every formula of every model's LaTeX document renders with KaTeX:
//! display formulas in display mode, inline ones inline, errors thrown,
//! strict mode, with the crate's compatibility macros (Debian's KaTeX
//! 0.16.4 lacks `\dddot`). One Node process renders them all. The
//! documents are the default (mixed-basis) ones and those with every
//! vector resolved on each frame's basis, whose coefficients are other
//! sums than the exam's.

mod documents_support;

use std::io::Write;
use std::process::{Command, Stdio};

use std::collections::HashSet;

use documents_support::*;
use eom_emit::KATEX_COMPATIBILITY_MACROS;
use eom_emit::{latex_document, latex_document_with, Basis, DocumentOptions};

const INSTALL_HINT: &str =
    "rendering needs Node and Debian's katex package (apt-get install -y katex)";

/// Reads `[[formula, display], …]` on stdin, prints the errors, one JSON
/// string each line.
const RENDERER: &str = r#"
const katex = require("katex");
const input = JSON.parse(require("fs").readFileSync(0, "utf8"));
const macros = input.macros;
for (const [formula, display] of input.formulas) {
  try {
    katex.renderToString(formula, { displayMode: display, throwOnError: true, strict: "error", macros: { ...macros } });
  } catch (e) {
    console.log(JSON.stringify(formula + "\n    " + e.message));
  }
}
console.log("done");
"#;

fn node_path() -> String {
    match std::env::var("NODE_PATH") {
        Ok(p) if !p.is_empty() => format!("{p}:/usr/share/nodejs"),
        _ => "/usr/share/nodejs".to_string(),
    }
}

/// The errors KaTeX reports, one per failing formula.
fn render_all(formulas: &[(String, bool)]) -> Vec<String> {
    let macros: serde_json::Map<String, serde_json::Value> = KATEX_COMPATIBILITY_MACROS
        .iter()
        .map(|(n, e)| (n.to_string(), serde_json::Value::from(*e)))
        .collect();
    let input = serde_json::json!({ "formulas": formulas, "macros": macros });
    let mut child = Command::new("node")
        .arg("-e")
        .arg(RENDERER)
        .env("NODE_PATH", node_path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run node ({e}): {INSTALL_HINT}"));
    child
        .stdin
        .take()
        .expect("a piped stdin")
        .write_all(input.to_string().as_bytes())
        .expect("node reads the formulas");
    let output = child.wait_with_output().expect("node finishes");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success() && stdout.lines().last() == Some("done"),
        "the renderer failed: {}\n{INSTALL_HINT}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
        .lines()
        .filter(|l| *l != "done")
        .map(|l| serde_json::from_str::<String>(l).unwrap_or_else(|_| l.to_string()))
        .collect()
}

#[test]
fn every_formula_of_every_model_renders() {
    let mut formulas: Vec<(String, bool)> = Vec::new();
    let mut seen: HashSet<(String, bool)> = HashSet::new();
    let mut add = |latex: &str| {
        let display = display_formulas(latex).into_iter().map(|f| (f, true));
        let inline = inline_formulas(latex).into_iter().map(|f| (f, false));
        for f in display.chain(inline) {
            if seen.insert(f.clone()) {
                formulas.push(f);
            }
        }
    };
    let mut resolved = 0;
    for d in all_derivations() {
        add(&latex_document(&d, None));
        for frame in d.model.tree.frames() {
            let options = DocumentOptions {
                basis: Basis::Frame(frame),
                ..DocumentOptions::default()
            };
            let latex = latex_document_with(&d, &options);
            resolved += usize::from(latex.contains("both resolved on the basis"));
            add(&latex);
        }
    }
    assert!(resolved >= 20, "{resolved} resolved documents");
    assert!(formulas.len() > 200, "{} formulas", formulas.len());
    let failures = render_all(&formulas);
    assert!(
        failures.is_empty(),
        "KaTeX rejects {} formula(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_renderer_reports_errors() {
    let failures = render_all(&[
        (r"\frac{1}{".to_string(), true),
        (r"x^2^3".to_string(), true),
        (r"\dddot{\phi}".to_string(), false),
    ]);
    assert_eq!(failures.len(), 2, "{failures:?}");
}
