//! Input limits checked before the grammar runs: size, encoding, nesting.
//!
//! The grammar recurses only through brackets, so bounding the bracket depth
//! here (together with runs of prefix operators, which build nested unary
//! nodes) guarantees that no input can exhaust the stack, whatever its size.
//! The size test comes first so that a huge input is rejected without being
//! read.

use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::source::Span;

/// The largest accepted input, in bytes (8 MiB).
pub const MAX_INPUT_BYTES: usize = 8 * 1024 * 1024;

/// The deepest accepted nesting of brackets and prefix operators.
pub const MAX_NESTING: usize = 256;

/// The longest accepted number literal, in digits, and the largest accepted
/// decimal exponent: far beyond any model, small enough to stay fast.
pub const MAX_NUMBER_DIGITS: usize = 4096;

/// See [`MAX_NUMBER_DIGITS`].
pub const MAX_DECIMAL_EXPONENT: u32 = 4096;

/// Rejects an input over [`MAX_INPUT_BYTES`], without looking at its content.
pub fn check_size(source: &[u8]) -> Result<(), Diagnostic> {
    if source.len() <= MAX_INPUT_BYTES {
        return Ok(());
    }
    Err(Diagnostic::new(
        ErrorCode::InputTooLarge,
        Span::at(0),
        format!(
            "the model is {} bytes long; the limit is {} bytes (8 MiB)",
            source.len(),
            MAX_INPUT_BYTES
        ),
    )
    .with_label("this input")
    .with_help(
        "a model file describes one system: split generated input, or remove what is not needed",
    ))
}

/// Decodes UTF-8, or reports the byte offset of the first invalid sequence.
pub fn decode(source: &[u8]) -> Result<&str, Diagnostic> {
    std::str::from_utf8(source).map_err(|error| {
        let offset = error.valid_up_to();
        let length = error.error_len().unwrap_or(source.len() - offset).max(1);
        Diagnostic::new(
            ErrorCode::NotUtf8,
            Span::new(offset, offset + length),
            format!("the model is not UTF-8 text: invalid byte at offset {offset}"),
        )
        .with_label("not UTF-8")
        .with_help("save the file as UTF-8")
    })
}

/// Rejects bracket nesting (counting runs of prefix `-`/`+` as nesting too)
/// deeper than [`MAX_NESTING`]; comments and strings are skipped.
///
/// The scan is deliberately cruder than the grammar: it never recurses and
/// never fails on text the grammar would reject for other reasons.
pub fn check_nesting(text: &str) -> Result<(), Diagnostic> {
    let bytes = text.as_bytes();
    let mut open: Vec<usize> = Vec::new();
    let mut sign_run = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        let byte = bytes[i];
        match byte {
            b'#' => {
                while i < bytes.len() && bytes[i] != b'\n' && bytes[i] != b'\r' {
                    i += 1;
                }
                continue;
            }
            b'"' => {
                i += 1;
                while i < bytes.len() && !matches!(bytes[i], b'"' | b'\n' | b'\r') {
                    i += 1;
                }
                sign_run = 0;
            }
            b'(' | b'[' | b'{' => {
                open.push(i);
                sign_run = 0;
                if open.len() > MAX_NESTING {
                    return Err(too_deep(i, open.len()));
                }
            }
            b')' | b']' | b'}' => {
                open.pop();
                sign_run = 0;
            }
            b'-' | b'+' => {
                sign_run += 1;
                if open.len() + sign_run > MAX_NESTING {
                    return Err(too_deep(i, open.len() + sign_run));
                }
            }
            b' ' | b'\t' | b'*' | b'/' | b'^' => {}
            _ => sign_run = 0,
        }
        i += 1;
    }
    Ok(())
}

fn too_deep(offset: usize, depth: usize) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::NestingTooDeep,
        Span::new(offset, offset + 1),
        format!("expressions nest {depth} deep here; the limit is {MAX_NESTING}"),
    )
    .with_label("too deep")
    .with_help("name intermediate results with parameters, or remove redundant brackets and signs")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_in_comments_and_strings_do_not_count() {
        let text = format!("model \"{}\" # {}\n", "(".repeat(300), "[".repeat(300));
        assert!(check_nesting(&text).is_ok());
    }

    #[test]
    fn the_limit_is_inclusive() {
        let ok = format!("{}x{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
        assert!(check_nesting(&ok).is_ok());
        let deep = format!("{}x", "(".repeat(MAX_NESTING + 1));
        let error = check_nesting(&deep).unwrap_err();
        assert_eq!(error.span, Span::new(MAX_NESTING, MAX_NESTING + 1));
    }

    #[test]
    fn runs_of_signs_count() {
        assert!(check_nesting(&"-".repeat(MAX_NESTING)).is_ok());
        assert!(check_nesting(&"- ".repeat(MAX_NESTING + 1)).is_err());
        // Separated by operands, signs do not accumulate.
        assert!(check_nesting(&"-x".repeat(10 * MAX_NESTING)).is_ok());
    }
}
