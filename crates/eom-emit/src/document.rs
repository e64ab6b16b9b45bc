//! The vocabulary of the derivation document: an [`Outline`] of sections,
//! each a list of [`Part`]s, each a list of [`Block`]s (sentences, displayed
//! formulas, screws). [`crate::outline`] and [`crate::outline_motion`] build
//! it from a derivation (`outline_system` from a system's); the text and
//! LaTeX printers print it, and [`crate::outline_json`] serializes a
//! system's as its JSON.

use crate::formula::{Math, Notation, Relation};
use crate::options::Section;

/// A piece of prose: words, or a formula inline.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Inline {
    /// Plain words.
    Text(String),
    /// A formula within the sentence.
    Math(Math),
}

/// A displayed formula.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Formula {
    /// What it writes.
    pub math: Math,
    /// Whether it is a final result (boxed in LaTeX).
    pub boxed: bool,
    /// Its equation number, `(2)`.
    pub number: Option<usize>,
}

/// One side of a screw: what it is called and what it equals; a printer
/// writes whichever it needs (the name alone, `m v_G`, when there is no
/// value).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ScrewSide {
    /// `ω`, `v_O`, `m a_G`.
    pub name: Option<Math>,
    /// The vector.
    pub value: Option<Math>,
}

/// A screw at a point, possibly one load's.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ScrewRow {
    /// The load it is (`gravity`), for a term of a sum.
    pub label: Option<String>,
    /// The point its moment is about.
    pub point: String,
    /// The resultant.
    pub resultant: ScrewSide,
    /// The moment.
    pub moment: ScrewSide,
}

/// A displayed screw: `{𝒜} = {load} + {load} = {total}`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ScrewDisplay {
    /// `{𝒱_{1/0}}`.
    pub name: Math,
    /// The terms of a sum (the loads), empty for a single screw.
    pub terms: Vec<ScrewRow>,
    /// The screw.
    pub total: ScrewRow,
}

/// A block of a part.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Block {
    /// A sentence.
    Prose(Vec<Inline>),
    /// A displayed formula.
    Formula(Formula),
    /// A displayed screw.
    Screw(Box<ScrewDisplay>),
}

impl Block {
    /// Prose of words only.
    pub fn text(words: impl Into<String>) -> Block {
        Block::Prose(vec![Inline::Text(words.into())])
    }

    /// A formula that is not a final result.
    pub fn formula(math: Math) -> Block {
        Block::Formula(Formula {
            math,
            boxed: false,
            number: None,
        })
    }

    /// A final result.
    pub fn result(math: Math, number: Option<usize>) -> Block {
        Block::Formula(Formula {
            math,
            boxed: true,
            number,
        })
    }
}

/// Builds prose from words and inline formulas: `prose!["text", math, …]`.
macro_rules! prose {
    ($($piece:expr),* $(,)?) => {
        $crate::document::Block::Prose(vec![$($crate::document::Inline::from($piece)),*])
    };
}
pub(crate) use prose;

impl From<&str> for Inline {
    fn from(s: &str) -> Inline {
        Inline::Text(s.to_string())
    }
}

impl From<String> for Inline {
    fn from(s: String) -> Inline {
        Inline::Text(s)
    }
}

impl From<Math> for Inline {
    fn from(m: Math) -> Inline {
        Inline::Math(m)
    }
}

/// A headed part of a section.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Part {
    /// The heading.
    pub heading: String,
    /// What it shows.
    pub blocks: Vec<Block>,
}

/// A section with its parts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SectionOutline {
    /// Which section.
    pub section: Section,
    /// Its number in the document: its place among the sections a
    /// document of its kind has (the exam's eight and the linearization;
    /// a system's, which has no approximations, one fewer), whichever are
    /// printed.
    pub number: usize,
    /// Its parts (empty parts are left out).
    pub parts: Vec<Part>,
}

/// The whole document: the model's title and the selected sections.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Outline {
    /// The model's title.
    pub title: String,
    /// The sections, in the exam's order.
    pub sections: Vec<SectionOutline>,
}

impl Part {
    /// A part with its heading.
    pub fn new(heading: impl Into<String>, blocks: Vec<Block>) -> Part {
        Part {
            heading: heading.into(),
            blocks,
        }
    }
}

/// "b (û, ŵ, ẑ₁)": a frame's name and its basis.
pub(crate) fn basis_words(n: &Notation<'_>, frame: eom_frames::FrameId) -> Vec<Inline> {
    let units = n.basis_names(frame).map(Math::UnitVector);
    vec![
        Inline::Text(format!("{} ", n.frame_name(frame))),
        Inline::Math(Math::Tuple(units.into())),
    ]
}

/// Whether a formula among `before` displays `name = … = value`, so that a
/// screw may show the name alone.
pub(crate) fn displayed_above(name: &Math, value: &Math, before: &[Block]) -> bool {
    before.iter().any(|b| match b {
        Block::Formula(Formula {
            math: Math::Chain(first, rest),
            ..
        }) => {
            **first == *name
                && rest
                    .last()
                    .is_some_and(|(r, last)| *r == Relation::Equal && last == value)
        }
        _ => false,
    })
}
