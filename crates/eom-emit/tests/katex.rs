//! Every LaTeX formula of the test set renders under KaTeX with errors
//! turned on and strict LaTeX mode (no Unicode in math).
//!
//! The `katex` command comes from Debian's `katex` package
//! (`apt-get install -y katex`). The test fails, naming the package, when
//! the command is missing.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use common::*;
use eom_emit::{latex, latex_symbol, latex_unit_vector, KATEX_COMPATIBILITY_MACROS};

const INSTALL_HINT: &str =
    "the `katex` command is missing: install Debian's katex package (apt-get install -y katex)";

/// Debian installs KaTeX's Node modules in /usr/share/nodejs, where a Node
/// built elsewhere (NodeSource's) does not look unless NODE_PATH says so.
fn node_path() -> String {
    match std::env::var("NODE_PATH") {
        Ok(p) if !p.is_empty() => format!("{p}:/usr/share/nodejs"),
        _ => "/usr/share/nodejs".to_string(),
    }
}

fn katex_command() -> Command {
    let mut command = Command::new("katex");
    command.env("NODE_PATH", node_path());
    command
}

/// Renders `formula` with the `katex` command (errors thrown, strict mode,
/// the crate's compatibility macros), and returns KaTeX's message when it
/// fails.
fn katex_render(formula: &str) -> Result<(), String> {
    let mut command = katex_command();
    command.arg("--strict");
    for (name, expansion) in KATEX_COMPATIBILITY_MACROS {
        command.arg("--macro").arg(format!("{name}:{expansion}"));
    }
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => INSTALL_HINT.to_string(),
            _ => format!("cannot run katex: {e}"),
        })?;
    child
        .stdin
        .take()
        .expect("a piped stdin")
        .write_all(formula.as_bytes())
        .map_err(|e| format!("cannot write to katex: {e}"))?;
    let output = child
        .wait_with_output()
        .map_err(|e| format!("katex did not finish: {e}"))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if output.status.success()
        && stdout.contains("class=\"katex\"")
        && !stdout.contains("katex-error")
    {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    let message = stderr
        .lines()
        .find(|l| l.contains("KaTeX parse error") || l.contains("Error:"))
        .unwrap_or_else(|| stderr.lines().last().unwrap_or("no message"));
    Err(format!("{formula}\n    {}", message.trim()))
}

fn assert_katex_is_installed() {
    match katex_command().arg("--version").output() {
        Ok(out) if out.status.success() => {}
        Ok(out) => panic!(
            "`katex --version` failed ({}): {}\n{INSTALL_HINT}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        ),
        Err(_) => panic!("{INSTALL_HINT}"),
    }
}

/// Every formula the other tests print.
fn formula_set() -> Vec<String> {
    let mut all: Vec<String> = exam_shapes().iter().map(latex).collect();
    all.extend(layout_cases().iter().map(|c| latex(&c.shape)));
    all.extend(name_cases().iter().map(|(s, _, _)| latex_symbol(s)));
    all.extend(
        unit_vector_cases()
            .iter()
            .map(|(n, _, _)| latex_unit_vector(n)),
    );
    let velocity: Vec<_> = velocity_components()
        .iter()
        .map(present)
        .zip(["u", "w"])
        .collect();
    all.push(format!(
        "\\boldsymbol{{v}}_G=l({})",
        latex_vector(&velocity)
    ));
    all.sort();
    all.dedup();
    all
}

#[test]
fn every_formula_of_the_test_set_renders() {
    assert_katex_is_installed();
    let formulas = formula_set();
    assert!(formulas.len() > 60, "{} formulas", formulas.len());
    let not_ascii: Vec<&String> = formulas.iter().filter(|f| !f.is_ascii()).collect();
    assert!(not_ascii.is_empty(), "LaTeX must be ASCII: {not_ascii:?}");
    let failures: Vec<String> = std::thread::scope(|scope| {
        let workers: Vec<_> = formulas
            .chunks(formulas.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|f| katex_render(f).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a worker"))
            .collect()
    });
    assert!(
        failures.is_empty(),
        "KaTeX rejects {} formula(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_renderer_reports_errors() {
    assert_katex_is_installed();
    assert!(katex_render(r"\frac{1}{").is_err());
    assert!(katex_render(r"\notacommand x").is_err());
    // Strict mode: what LaTeX itself would reject.
    assert!(katex_render(r"x^2^3").is_err());
    assert!(katex_render(r"\dot{\psi}").is_ok());
}
