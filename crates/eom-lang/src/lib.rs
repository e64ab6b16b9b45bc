//! The `.eom` model language: parse, check, diagnose.
#![warn(missing_docs)]
// Diagnostics are the cold path and are built once per error: boxing them to
// shrink `Result` would only add noise.
#![allow(clippy::result_large_err)]

mod check;
pub mod diagnostic;
mod expressions;
mod grammar;
pub mod limits;
pub mod model;
pub mod number;
pub mod rotations;
mod scope;
pub mod source;
pub mod syntax;
mod tree_builder;
pub mod units;

use pest::Parser;

pub use check::check;
pub use diagnostic::{Diagnostic, Diagnostics, ErrorCode};
pub use grammar::KEYWORDS;
pub use model::Model;
pub use source::{LineColumn, SourceFile, Span};
pub use syntax::SyntaxTree;

/// The name a model is reported under when it has no file name.
pub const DEFAULT_SOURCE_NAME: &str = "<model>";

/// Parses model text into a syntax tree. Never panics.
pub fn parse(source: &[u8]) -> Result<SyntaxTree, Diagnostics> {
    parse_named(DEFAULT_SOURCE_NAME, source)
}

/// Parses model text reported under `name` (usually its path).
pub fn parse_named(name: &str, source: &[u8]) -> Result<SyntaxTree, Diagnostics> {
    if let Err(error) = limits::check_size(source) {
        return Err(Diagnostics::single(
            &SourceFile::new(name, String::new()),
            error,
        ));
    }
    let text = match limits::decode(source) {
        Ok(text) => text,
        Err(mut error) => {
            // Show the valid prefix as is; the rest only as context.
            let lossy = String::from_utf8_lossy(source).into_owned();
            error.span = Span::at(error.span.start);
            return Err(Diagnostics::single(&SourceFile::new(name, lossy), error));
        }
    };
    let file = SourceFile::new(name, text.to_string());
    if let Err(error) = limits::check_nesting(text) {
        return Err(Diagnostics::single(&file, error));
    }
    let mut pairs = match grammar::EomParser::parse(grammar::Rule::file, text) {
        Ok(pairs) => pairs,
        Err(error) => {
            return Err(Diagnostics::single(
                &file,
                grammar::syntax_error(text, error),
            ));
        }
    };
    let Some(root) = pairs.next() else {
        return Ok(SyntaxTree {
            source: file,
            statements: Vec::new(),
        });
    };
    match tree_builder::build_statements(root) {
        Ok(statements) => Ok(SyntaxTree {
            source: file,
            statements,
        }),
        Err(errors) => Err(Diagnostics::new(&file, errors)),
    }
}

/// Parses and checks model text: the whole input side in one call.
pub fn load(name: &str, source: &[u8]) -> Result<Model, Diagnostics> {
    check(&parse_named(name, source)?)
}
