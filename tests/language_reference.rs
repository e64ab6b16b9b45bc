//! The language reference, `docs/language.md`, is tested: every example in
//! it says what the engine does.
//!
//! - A ```` ```eom ```` block is a complete model: it loads, lowers and
//!   derives, and every `check` in it holds.
//! - A ```` ```eom-error CODE ```` block is a complete model that fails to
//!   load (or to derive) with CODE as its first error.
//! - A row of the error table, `` | `CODE` | ... | `LINE` | ``, is an error
//!   example too: LINE added at the end of the last ```` ```eom ```` model
//!   above the table fails with CODE as its first error.
//! - A ```` ```eom-fragment ```` block is a statement shown alone: added at the
//!   end of the reference example (the heavy top), it loads.
//! - ```` ```text ```` and ```` ```sh ```` blocks are not models; any other
//!   tag, or none, is an error, so that a misspelt tag cannot hide an
//!   example from these tests.
//!
//! Failures name the line of the document where the example starts.

use eom_lang::ErrorCode;

const DOC: &str = include_str!("../docs/language.md");
const DOC_NAME: &str = "docs/language.md";

/// A fenced block of the document.
struct Block {
    /// The line of the opening fence, from 1.
    line: usize,
    /// The info string: `eom`, `eom-error eom::syntax`, ...
    info: String,
    /// The content, each line ended by `\n`.
    text: String,
}

impl Block {
    fn kind(&self) -> &str {
        self.info.split_whitespace().next().unwrap_or("")
    }
}

/// Every fenced block, in document order.
fn blocks() -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (index, line) in DOC.lines().enumerate() {
        let number = index + 1;
        match open.take() {
            None => {
                if let Some(info) = line.strip_prefix("```") {
                    open = Some(Block {
                        line: number,
                        info: info.trim().to_string(),
                        text: String::new(),
                    });
                }
            }
            Some(mut block) => {
                if line.trim_end() == "```" {
                    out.push(block);
                } else {
                    block.text.push_str(line);
                    block.text.push('\n');
                    open = Some(block);
                }
            }
        }
    }
    if let Some(block) = open {
        panic!(
            "{DOC_NAME}:{}: the block opened here is never closed",
            block.line
        );
    }
    out
}

/// A row of the error table whose last cell is one code span: the line it
/// adds to the model above, and the code it must fail with.
struct TableExample {
    line: usize,
    code: String,
    added: String,
}

/// The error-table rows: every row whose first cell is a code span holding
/// `eom::...`; `Ok` for a row with an example, `Err(code)` for one without.
fn table_rows() -> Vec<(usize, Result<TableExample, String>)> {
    let code_span = |cell: &str| {
        let cell = cell.trim();
        let inner = cell.strip_prefix('`')?.strip_suffix('`')?;
        (!inner.is_empty() && !inner.contains('`')).then(|| inner.to_string())
    };
    let mut out = Vec::new();
    let mut in_block = false;
    for (index, line) in DOC.lines().enumerate() {
        if line.starts_with("```") {
            in_block = !in_block;
            continue;
        }
        let Some(row) = line.trim().strip_prefix('|') else {
            continue;
        };
        if in_block {
            continue;
        }
        let cells: Vec<&str> = row.trim_end_matches('|').split('|').collect();
        let Some(code) = cells.first().and_then(|c| code_span(c)) else {
            continue;
        };
        if !code.starts_with("eom::") {
            continue;
        }
        let example = cells
            .last()
            .filter(|_| cells.len() >= 3)
            .and_then(|c| code_span(c));
        out.push((
            index + 1,
            match example {
                Some(added) => Ok(TableExample {
                    line: index + 1,
                    code,
                    added,
                }),
                None => Err(code),
            },
        ));
    }
    out
}

/// Why a model failed: its error codes (the first one first), the line of
/// the first error in the model when it has one, and the rendered message.
struct Failure {
    codes: Vec<String>,
    line: Option<usize>,
    message: String,
}

/// Loads, lowers and derives, as `eom check` does.
fn pipeline(name: &str, text: &str) -> Result<eom_mech::Worked, Failure> {
    let of = |d: eom_lang::Diagnostics| Failure {
        codes: d.codes().iter().map(|c| c.as_str().to_string()).collect(),
        line: d.first().map(|e| e.line),
        message: d.render(),
    };
    let checked = eom_lang::load(name, text.as_bytes()).map_err(of)?;
    let model = eom_mech::lower(&checked).map_err(of)?;
    eom_mech::derive_worked(&model).map_err(|e| Failure {
        codes: vec![derive_error_code(&e).as_str().to_string()],
        line: None,
        message: e.to_string(),
    })
}

/// The code `eom` reports a derivation error under.
fn derive_error_code(e: &eom_mech::DeriveError) -> ErrorCode {
    e.code()
}

fn is_known_code(code: &str) -> bool {
    ErrorCode::ALL.iter().any(|c| c.as_str() == code)
}

/// Checks that `text` fails with `code` first; the reason otherwise.
fn expect_failure(name: &str, text: &str, code: &str) -> Result<(), String> {
    if !is_known_code(code) {
        return Err(format!("`{code}` is not an error code of eom"));
    }
    match pipeline(name, text) {
        Ok(_) => Err(format!(
            "expected {code}, but the model loads and derives:\n{text}"
        )),
        Err(failure) if failure.codes.first().map(String::as_str) == Some(code) => Ok(()),
        Err(failure) => Err(format!(
            "expected {code} first, got [{}]:\n{}",
            failure.codes.join(", "),
            failure.message
        )),
    }
}

/// The name a block's diagnostics are rendered under: their line and
/// column count from the block's first line.
fn source_name(block: &Block) -> String {
    format!("{DOC_NAME} (the block of line {})", block.line)
}

fn report(what: &str, failures: &[String]) {
    assert!(
        failures.is_empty(),
        "{} {what} of {DOC_NAME} failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_examples_are_found() {
    let blocks = blocks();
    let count = |kind: &str| blocks.iter().filter(|b| b.kind() == kind).count();
    assert!(blocks.len() > 10, "only {} blocks found", blocks.len());
    assert!(count("eom") >= 5, "only {} ```eom blocks", count("eom"));
    assert!(
        count("eom-error") >= 5,
        "only {} ```eom-error blocks",
        count("eom-error")
    );
    let examples = table_rows().iter().filter(|(_, r)| r.is_ok()).count();
    assert!(examples > 20, "only {examples} error-table examples");
    let mut unknown = Vec::new();
    for block in &blocks {
        if !["eom", "eom-error", "eom-fragment", "text", "sh"].contains(&block.kind()) {
            unknown.push(format!(
                "{DOC_NAME}:{}: a block tagged `{}`: tag it eom, eom-error CODE, eom-fragment, text or sh",
                block.line, block.info
            ));
        }
    }
    report("block tags", &unknown);
}

#[test]
fn every_complete_model_derives_and_its_checks_hold() {
    let mut failures = Vec::new();
    let mut checks = 0;
    for block in blocks().iter().filter(|b| b.kind() == "eom") {
        let name = format!("{DOC_NAME}:{}", block.line);
        if block.info != "eom" {
            failures.push(format!("{name}: an ```eom block takes no argument"));
            continue;
        }
        match pipeline(&source_name(block), &block.text) {
            Err(failure) => failures.push(format!(
                "{name}: the model must load and derive, but fails with [{}]{}:\n{}",
                failure.codes.join(", "),
                failure
                    .line
                    .map(|l| format!(" (first at {DOC_NAME}:{})", block.line + l))
                    .unwrap_or_default(),
                failure.message
            )),
            Ok(derivation) => {
                for outcome in derivation.checks() {
                    checks += 1;
                    if !outcome.holds {
                        failures.push(format!(
                            "{DOC_NAME}:{}: `{}` does not hold: {}",
                            block.line + outcome.line,
                            outcome.label,
                            outcome.reason.as_deref().unwrap_or("no reason given")
                        ));
                    }
                }
            }
        }
    }
    report("complete models", &failures);
    assert!(checks >= 15, "only {checks} checks in the complete models");
}

#[test]
fn every_error_block_fails_with_its_code() {
    let mut failures = Vec::new();
    for block in blocks().iter().filter(|b| b.kind() == "eom-error") {
        let name = format!("{DOC_NAME}:{}", block.line);
        let words: Vec<&str> = block.info.split_whitespace().collect();
        let [_, code] = words[..] else {
            failures.push(format!(
                "{name}: write the expected code after the tag: ```eom-error eom::..."
            ));
            continue;
        };
        if let Err(why) = expect_failure(&source_name(block), &block.text, code) {
            failures.push(format!("{name}: {why}"));
        }
    }
    report("error blocks", &failures);
}

#[test]
fn every_error_table_example_fails_with_its_code() {
    let blocks = blocks();
    let mut failures = Vec::new();
    for (_, row) in table_rows() {
        let Ok(example) = row else { continue };
        let name = format!("{DOC_NAME}:{}", example.line);
        let Some(base) = blocks
            .iter()
            .rfind(|b| b.kind() == "eom" && b.line < example.line)
        else {
            failures.push(format!("{name}: no ```eom model above this row"));
            continue;
        };
        let text = format!("{}{}\n", base.text, example.added);
        if let Err(why) = expect_failure(&name, &text, &example.code) {
            failures.push(format!(
                "{name}: `{}` added to the model of line {}: {why}",
                example.added, base.line
            ));
        }
    }
    report("error-table examples", &failures);
}

#[test]
fn every_error_code_is_documented() {
    let documented: Vec<String> = table_rows()
        .into_iter()
        .map(|(_, row)| match row {
            Ok(example) => example.code,
            Err(code) => code,
        })
        .chain(
            blocks()
                .iter()
                .filter(|b| b.kind() == "eom-error")
                .filter_map(|b| b.info.split_whitespace().nth(1).map(str::to_string)),
        )
        .collect();
    let missing: Vec<&str> = ErrorCode::ALL
        .iter()
        .map(|c| c.as_str())
        .filter(|c| !documented.iter().any(|d| d == c))
        .collect();
    assert!(
        missing.is_empty(),
        "{DOC_NAME} documents no row or example for {}",
        missing.join(", ")
    );
    let unknown: Vec<&String> = documented.iter().filter(|c| !is_known_code(c)).collect();
    assert!(unknown.is_empty(), "not error codes of eom: {unknown:?}");
}

#[test]
fn every_fragment_loads_in_the_reference_example() {
    let heavy_top = eom_tests::heavy_top_text();
    let mut failures = Vec::new();
    for block in blocks().iter().filter(|b| b.kind() == "eom-fragment") {
        let name = format!("{DOC_NAME}:{}", block.line);
        let text = format!("{heavy_top}{}", block.text);
        if let Err(errors) = eom_lang::load("heavy_top.eom + fragment", text.as_bytes()) {
            failures.push(format!(
                "{name}: added to the heavy top, the fragment does not load:\n{}",
                errors.render()
            ));
        }
    }
    report("fragments", &failures);
}
