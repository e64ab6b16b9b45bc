//! Source text and byte spans: what every diagnostic points into.
//!
//! Spans are byte ranges into the model text; lines and columns are computed on
//! demand (1-based, columns counted in characters) so that the syntax tree stays
//! small and plain.

use std::fmt;
use std::sync::Arc;

use miette::NamedSource;

/// A byte range `start..end` into the model text.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// Offset of the first byte.
    pub start: usize,
    /// Offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// An empty span at `offset`.
    pub fn at(offset: usize) -> Span {
        Span::new(offset, offset)
    }

    /// The smallest span that covers both.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    /// Length in bytes.
    pub fn len(self) -> usize {
        self.end.saturating_sub(self.start)
    }

    /// Whether the span covers no byte.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

impl fmt::Debug for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

impl From<pest::Span<'_>> for Span {
    fn from(span: pest::Span<'_>) -> Span {
        Span::new(span.start(), span.end())
    }
}

/// A 1-based line and column (the column counts characters, not bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LineColumn {
    /// Line number, from 1.
    pub line: usize,
    /// Column number, from 1, in characters.
    pub column: usize,
}

/// The model text with the name it is reported under (a path, or `<model>`).
///
/// Cheap to clone: the text is shared.
#[derive(Clone)]
pub struct SourceFile {
    named: Arc<NamedSource<String>>,
}

impl SourceFile {
    /// Wraps `text`, reported under `name`.
    pub fn new(name: impl AsRef<str>, text: String) -> SourceFile {
        SourceFile {
            named: Arc::new(NamedSource::new(name, text)),
        }
    }

    /// The name errors are reported under.
    pub fn name(&self) -> &str {
        self.named.name()
    }

    /// The full text.
    pub fn text(&self) -> &str {
        self.named.inner()
    }

    /// The text under `span` (empty when the span does not fall on character
    /// boundaries inside the text).
    pub fn slice(&self, span: Span) -> &str {
        self.text().get(span.start..span.end).unwrap_or("")
    }

    /// Line and column of byte `offset` (clamped into the text).
    pub fn line_column(&self, offset: usize) -> LineColumn {
        line_column(self.text(), offset)
    }

    pub(crate) fn miette_source(&self) -> &dyn miette::SourceCode {
        &self.named
    }
}

impl fmt::Debug for SourceFile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SourceFile")
            .field("name", &self.name())
            .field("len", &self.text().len())
            .finish()
    }
}

/// The offsets where lines start, for many line and column look-ups in one
/// text.
#[derive(Clone, Debug)]
pub struct LineStarts {
    starts: Vec<usize>,
}

impl LineStarts {
    /// Indexes `text`.
    pub fn new(text: &str) -> LineStarts {
        let starts = std::iter::once(0)
            .chain(
                text.bytes()
                    .enumerate()
                    .filter(|(_, b)| *b == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .collect();
        LineStarts { starts }
    }

    /// Line and column of byte `offset` in the indexed `text`.
    pub fn line_column(&self, text: &str, offset: usize) -> LineColumn {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&start| start <= offset).max(1);
        let line_start = self.starts[line - 1];
        let column = text[line_start..offset].chars().count() + 1;
        LineColumn { line, column }
    }
}

/// Line and column of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> LineColumn {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    LineColumn { line, column }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_count_characters() {
        let text = "ab\nθx\n";
        assert_eq!(line_column(text, 0), LineColumn { line: 1, column: 1 });
        assert_eq!(line_column(text, 3), LineColumn { line: 2, column: 1 });
        // `x` comes after the two bytes of θ, and is the second character.
        assert_eq!(line_column(text, 5), LineColumn { line: 2, column: 2 });
        assert_eq!(line_column(text, 99), LineColumn { line: 3, column: 1 });
        let index = LineStarts::new(text);
        for offset in 0..=text.len() + 1 {
            if text.is_char_boundary(offset.min(text.len())) {
                assert_eq!(index.line_column(text, offset), line_column(text, offset));
            }
        }
    }
}
