//! The JSON of a system's derivation: its document outline serialized with
//! serde ([`json_system_document`]).
//!
//! The text and LaTeX documents of a system print one outline (`Outline`)
//! of the worked solution; the JSON is that same outline, section by
//! section, as plain serde types ([`Document`] and the types it holds), so the three
//! outputs cannot say different things. A single body's (version-1) JSON is
//! [`crate::json_document`], a walk of its own over the exam's derivation
//! with its own schema, kept byte-identical.
//!
//! # The shape
//!
//! ```text
//! {
//!   "title": "Double pendulum",
//!   "coordinates": ["q1", "q2"], "parameters": [...], "unknowns": ["X", "Y"],
//!   "resolved_on": { "frame": "1", "unit_vectors": ["x1", "y1", "z0"] },  (only with --basis)
//!   "sections": [
//!     { "name": "kinematics", "number": 1, "title": "Kinematics",
//!       "parts": [ { "heading": "Body 1", "blocks": [ BLOCK, ... ] }, ... ] },
//!     ...
//!   ]
//! }
//! ```
//!
//! Sections come in the documents' order, only those selected (`--only`)
//! and not empty; `number` is the one the documents print (the solved form
//! is 8 whether or not 7 is there). A BLOCK has a `kind`:
//!
//! - `"prose"`: a sentence, `{ "kind": "prose", "text", "pieces" }`;
//!   `text` is the sentence as the text document prints it (before filling
//!   to 80 columns), `pieces` its words and formulas in order, each
//!   `{ "words": "..." }` or `{ "math": TERM }`.
//! - `"formula"`: a displayed formula, usually an equation: `{ "kind":
//!   "formula", "name", "number", "result", "latex", "text", "sides" }`.
//!   `name` is what the equation gives, the text of its left side when that
//!   side names a quantity (`"v(G1)"`, `"∂v(G2)/∂q̇₁"`, `"F₁*"`, `"T + V"`,
//!   `"q̈₁"`, `"X"`), else null (Kane's equation `−F_r* = F_r`, a factor
//!   `= 0`); `number` is its equation number, `(1)`, or null; `result`
//!   whether it is a final result (boxed in LaTeX); `latex` and `text` the
//!   whole formula as the documents write it (without the box and the
//!   number); `sides` each side in order, `{ "relation", ...TERM }` with
//!   `relation` null for the first side, then `"equal"`, `"approximately"`,
//!   `"not_equal"` or `"at_least"`. A formula that is one expression (a
//!   load's vector) has one side. A formula `equation: solutions` (a
//!   singular factor and the angles where it vanishes) has the equation's
//!   `sides` and the solutions' in `gives`; aligned equations (version-1
//!   outlines only) are in `aligned`, one list of sides each.
//! - `"screw"` (version-1 outlines only): `{ "kind": "screw", "name",
//!   "latex", "terms", "total" }`, each row `{ "label", "point",
//!   "resultant", "moment" }`, each side `{ "name", "value" }` of TERMs.
//!
//! A TERM has a `kind` too, and always `latex` and `text`:
//!
//! - `"scalar"`: an expression, `{ "source", "latex", "text" }`, as every
//!   expression of the version-1 JSON: `source` is the model language's
//!   expression syntax, which eom's expression parser
//!   (`eom_lang::parse_expression`) reads back to the same value.
//! - `"vector"`: `source` (the vector as one expression of the language,
//!   each unit vector a factor: `(1/2)*l1*(-q1'^2*x1 + q1''*y1)`), `latex`,
//!   `text`, `factor` (the common factor the documents pull out, an
//!   expression, or null) and `terms`, each `{ "unit_vector", "coefficient"
//!   }` with the coefficient an expression, inside the factor.
//! - `"matrix"`: `basis` (the frame it is written on, or null) and `rows`,
//!   each a list of expressions.
//! - `"list"`: `items`, TERMs (the angles where a factor vanishes, the
//!   speeds of Kane's method).
//! - `"constant"`: the constant of a first integral.
//! - `"notation"`: anything else, which the language has no expression
//!   for: a named quantity (`v(G1)`, `F₁`, `det M`), a sum of names
//!   (`T + V`), a product of a mass and a name (`m₁ v(G1)`).
//!
//! `--basis FRAME` writes every vector's terms on that frame's basis (the
//! outline's vectors are resolved), and adds `resolved_on`.

use serde::Serialize;

use eom_cas::present::Shape;
use eom_mech::SystemDerivation;

use crate::document::{self as outline, Inline, Outline};
use crate::formula::{Math, Relation, VectorForm};
use crate::latex::latex;
use crate::options::{Basis, DocumentOptions, Section as DocumentSection};
use crate::source::source;
use crate::text::text;
use crate::{document_json, document_latex, document_text, outline_system};

/// A system's derivation (several bodies, Kane's method) as its outline's
/// serde types, with the sections and the basis of `options`; serialize it
/// with `serde_json` (the shape is in the [module documentation](self)).
pub fn json_system_document(d: &SystemDerivation, options: &DocumentOptions) -> Document {
    build(d, options).0
}

/// The document and, in test builds, every expression it printed.
pub(crate) fn build(d: &SystemDerivation, options: &DocumentOptions) -> (Document, Builder) {
    let mut builder = Builder::default();
    let outline = outline_system::system_outline(d, options);
    let model = &d.model;
    let names = |list: &[eom_mech::model::Declared]| -> Vec<String> {
        list.iter().map(|x| x.name.clone()).collect()
    };
    let resolved_on = match options.basis {
        Basis::Mixed => None,
        Basis::Frame(frame) => Some(ResolvedOn {
            frame: model.tree.frame_name(frame).to_string(),
            unit_vectors: model
                .tree
                .basis(frame)
                .map(|e| model.tree.unit_vector_name(e).to_string())
                .to_vec(),
        }),
    };
    let notation = crate::formula::Notation::new(d, options.basis);
    let expression = |e: &eom_cas::Expr| {
        let shape = notation.shape(e);
        serde_json::json!({ "source": source(&shape), "latex": latex(&shape), "text": text(&shape) })
    };
    let linearizations = if options
        .only
        .map_or(true, |s| s == DocumentSection::Linearization)
    {
        d.linearizations
            .iter()
            .map(|l| crate::linearization_json::linearization(l, &expression))
            .collect()
    } else {
        Vec::new()
    };
    let document = Document {
        title: outline.title.clone(),
        coordinates: names(&model.coordinates),
        parameters: names(&model.parameters),
        unknowns: names(&model.unknowns),
        resolved_on,
        sections: builder.sections(&outline),
        linearizations,
    };
    (document, builder)
}

/// The whole document.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Document {
    /// The model's title.
    pub title: String,
    /// The coordinates, in declaration order.
    pub coordinates: Vec<String>,
    /// The parameters, in declaration order.
    pub parameters: Vec<String>,
    /// The unknowns (reaction components), in declaration order.
    pub unknowns: Vec<String>,
    /// The basis every vector is written on, when one was chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolved_on: Option<ResolvedOn>,
    /// The selected sections, in the documents' order.
    pub sections: Vec<Section>,
    /// Each `linearize` analysis with the fields of CLI.md (`nominal`,
    /// `condition`, `cyclic`, `variables`, the matrices,
    /// `characteristic_polynomial`, `stability_conditions`, `eigenvalues`,
    /// `verdict`), absent without the statement.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub linearizations: Vec<serde_json::Value>,
}

/// The frame whose basis the vectors are resolved on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResolvedOn {
    /// Its name.
    pub frame: String,
    /// Its unit vectors.
    pub unit_vectors: Vec<String>,
}

/// A section of the worked solution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Section {
    /// The name `--only` takes (`kinematics`).
    pub name: String,
    /// The number the documents print (`1`).
    pub number: usize,
    /// The heading the documents print (`Kinematics`).
    pub title: String,
    /// Its parts.
    pub parts: Vec<Part>,
}

/// A headed part of a section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Part {
    /// The heading (`Body 1`, `Speed q̇₁`).
    pub heading: String,
    /// What it shows.
    pub blocks: Vec<Block>,
}

/// A block of a part.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Block {
    /// A sentence.
    Prose(Prose),
    /// A displayed formula.
    Formula(Formula),
    /// A displayed screw.
    Screw(Box<Screw>),
}

/// A sentence of words and inline formulas.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Prose {
    /// The whole sentence as the text document prints it.
    pub text: String,
    /// Its pieces in order.
    pub pieces: Vec<Piece>,
}

/// A piece of a sentence.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Piece {
    /// Plain words.
    Words(String),
    /// An inline formula.
    Math(Term),
}

/// A displayed formula: an equation (or a chain of them), or one
/// expression.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Formula {
    /// What the equation gives: the text of its left side when that side
    /// names a quantity.
    pub name: Option<String>,
    /// Its equation number.
    pub number: Option<usize>,
    /// Whether it is a final result.
    pub result: bool,
    /// The whole formula in LaTeX (no box, no number).
    pub latex: String,
    /// The whole formula as text, on one line (no number).
    pub text: String,
    /// Its sides, in order.
    pub sides: Vec<Side>,
    /// For `equation: solutions`, the solutions' sides.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gives: Option<Vec<Side>>,
    /// Equations displayed aligned, each its sides.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub aligned: Vec<Vec<Side>>,
}

/// One side of a formula and the relation before it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Side {
    /// `equal`, `approximately`, `not_equal` or `at_least`; none for the
    /// first side.
    pub relation: Option<&'static str>,
    /// What the side writes.
    #[serde(flatten)]
    pub term: Term,
}

/// What a formula, or a side of one, writes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Term {
    /// An expression.
    Scalar(Expression),
    /// A vector.
    Vector(VectorValue),
    /// A matrix.
    Matrix(MatrixValue),
    /// Items separated by commas, or in parentheses.
    List(ListValue),
    /// The constant of a first integral.
    Constant(Typeset),
    /// Notation the model language has no expression for.
    Notation(Typeset),
}

/// An expression: `source` reads back with the model language's parser.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Expression {
    /// The model language's syntax.
    pub source: String,
    /// LaTeX.
    pub latex: String,
    /// Unicode text.
    pub text: String,
}

/// A vector as the documents write it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VectorValue {
    /// The whole vector as one expression of the model language.
    pub source: String,
    /// LaTeX.
    pub latex: String,
    /// Unicode text.
    pub text: String,
    /// The factor pulled out of every term.
    pub factor: Option<Expression>,
    /// The terms, inside the factor.
    pub terms: Vec<VectorTerm>,
}

/// A term of a vector.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VectorTerm {
    /// The unit vector's name.
    pub unit_vector: String,
    /// Its coefficient.
    pub coefficient: Expression,
}

/// A matrix, row by row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MatrixValue {
    /// LaTeX.
    pub latex: String,
    /// Unicode text, `[a, b; c, d]`.
    pub text: String,
    /// The frame whose basis it is written on.
    pub basis: Option<String>,
    /// The entries.
    pub rows: Vec<Vec<Expression>>,
}

/// A list of terms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ListValue {
    /// LaTeX.
    pub latex: String,
    /// Unicode text.
    pub text: String,
    /// The items.
    pub items: Vec<Term>,
}

/// Notation only: how it is written.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Typeset {
    /// LaTeX.
    pub latex: String,
    /// Unicode text.
    pub text: String,
}

/// A displayed screw (the version-1 outline's): its name and rows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Screw {
    /// `{𝒱}`.
    pub name: Term,
    /// The whole display in LaTeX.
    pub latex: String,
    /// The screws of a sum (the loads).
    pub terms: Vec<ScrewRow>,
    /// The screw.
    pub total: ScrewRow,
}

/// A screw at a point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScrewRow {
    /// The load it is, in a sum.
    pub label: Option<String>,
    /// The point of its moment.
    pub point: String,
    /// The resultant.
    pub resultant: ScrewSide,
    /// The moment.
    pub moment: ScrewSide,
}

/// A side of a screw: its name, its value, or both.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScrewSide {
    /// What it is called.
    pub name: Option<Term>,
    /// What it equals.
    pub value: Option<Term>,
}

/// What an expression's `source` means, kept for the round-trip test.
#[cfg(test)]
#[derive(Clone, Debug)]
pub(crate) enum Printed {
    /// A scalar's shape.
    Scalar(Shape),
    /// A vector as the documents write it.
    Vector(VectorForm),
}

/// Turns the outline into its serde mirror; in test builds it keeps every
/// `source` it printed with what it means.
#[derive(Default)]
pub(crate) struct Builder {
    #[cfg(test)]
    pub(crate) printed: Vec<(String, Printed)>,
}

impl Builder {
    fn sections(&mut self, o: &Outline) -> Vec<Section> {
        o.sections
            .iter()
            .map(|s| Section {
                name: s.section.name().to_string(),
                number: s.number,
                title: s.section.title().to_string(),
                parts: s
                    .parts
                    .iter()
                    .map(|p| Part {
                        heading: p.heading.clone(),
                        blocks: p.blocks.iter().map(|b| self.block(b)).collect(),
                    })
                    .collect(),
            })
            .collect()
    }

    fn block(&mut self, b: &outline::Block) -> Block {
        match b {
            outline::Block::Prose(pieces) => Block::Prose(Prose {
                text: pieces
                    .iter()
                    .map(|p| match p {
                        Inline::Text(t) => t.clone(),
                        Inline::Math(m) => document_text::inline(m),
                    })
                    .collect(),
                pieces: pieces
                    .iter()
                    .map(|p| match p {
                        Inline::Text(t) => Piece::Words(t.clone()),
                        Inline::Math(m) => Piece::Math(self.term(m)),
                    })
                    .collect(),
            }),
            outline::Block::Formula(f) => Block::Formula(self.formula(f)),
            outline::Block::Screw(s) => Block::Screw(Box::new(self.screw(s))),
        }
    }

    fn formula(&mut self, f: &outline::Formula) -> Formula {
        let (sides, gives, aligned) = match &f.math {
            Math::Labeled(head, body) => (self.sides(head), Some(self.sides(body)), Vec::new()),
            Math::System(equations) => (
                Vec::new(),
                None,
                equations.iter().map(|e| self.sides(e)).collect(),
            ),
            other => (self.sides(other), None, Vec::new()),
        };
        let name = match &f.math {
            Math::Chain(first, _) if names_a_quantity(first) => Some(document_text::inline(first)),
            _ => None,
        };
        Formula {
            name,
            number: f.number,
            result: f.boxed,
            latex: document_latex::math(&f.math),
            text: document_text::inline(&f.math),
            sides,
            gives,
            aligned,
        }
    }

    /// The sides of a chain, or the formula as one side.
    fn sides(&mut self, m: &Math) -> Vec<Side> {
        match m {
            Math::Chain(first, rest) => std::iter::once(Side {
                relation: None,
                term: self.term(first),
            })
            .chain(rest.iter().map(|(r, side)| Side {
                relation: Some(relation_name(*r)),
                term: self.term(side),
            }))
            .collect::<Vec<_>>(),
            other => vec![Side {
                relation: None,
                term: self.term(other),
            }],
        }
    }

    fn expression(&mut self, s: &Shape) -> Expression {
        let printed = source(s);
        #[cfg(test)]
        self.printed
            .push((printed.clone(), Printed::Scalar(s.clone())));
        Expression {
            source: printed,
            latex: latex(s),
            text: text(s),
        }
    }

    fn term(&mut self, m: &Math) -> Term {
        let typeset = || Typeset {
            latex: document_latex::math(m),
            text: document_text::inline(m),
        };
        match m {
            Math::Scalar(s) => Term::Scalar(self.expression(s)),
            Math::Vector(v) => Term::Vector(self.vector(m, v)),
            Math::Matrix { rows, basis } => Term::Matrix(MatrixValue {
                latex: document_latex::math(m),
                text: document_text::inline(m),
                basis: basis.clone(),
                rows: rows
                    .iter()
                    .map(|r| r.iter().map(|e| self.expression(e)).collect())
                    .collect(),
            }),
            Math::List(items) | Math::Tuple(items) => Term::List(ListValue {
                latex: document_latex::math(m),
                text: document_text::inline(m),
                items: items.iter().map(|x| self.term(x)).collect(),
            }),
            Math::Constant => Term::Constant(typeset()),
            _ => Term::Notation(typeset()),
        }
    }

    fn vector(&mut self, m: &Math, v: &VectorForm) -> VectorValue {
        let whole = vector_source(v);
        #[cfg(test)]
        self.printed
            .push((whole.clone(), Printed::Vector(v.clone())));
        VectorValue {
            source: whole,
            latex: document_latex::math(m),
            text: document_text::inline(m),
            factor: v.factor.as_ref().map(|f| self.expression(f)),
            terms: v
                .terms
                .iter()
                .map(|(c, unit)| VectorTerm {
                    unit_vector: unit.clone(),
                    coefficient: self.expression(c),
                })
                .collect(),
        }
    }

    fn screw(&mut self, s: &outline::ScrewDisplay) -> Screw {
        Screw {
            name: self.term(&s.name),
            latex: document_latex::screw(s, &[]),
            terms: s.terms.iter().map(|r| self.screw_row(r)).collect(),
            total: self.screw_row(&s.total),
        }
    }

    fn screw_row(&mut self, r: &outline::ScrewRow) -> ScrewRow {
        ScrewRow {
            label: r.label.clone(),
            point: r.point.clone(),
            resultant: self.screw_side(&r.resultant),
            moment: self.screw_side(&r.moment),
        }
    }

    fn screw_side(&mut self, s: &outline::ScrewSide) -> ScrewSide {
        ScrewSide {
            name: s.name.as_ref().map(|m| self.term(m)),
            value: s.value.as_ref().map(|m| self.term(m)),
        }
    }
}

fn relation_name(r: Relation) -> &'static str {
    match r {
        Relation::Equal => "equal",
        Relation::Approximately => "approximately",
        Relation::NotEqual => "not_equal",
        Relation::AtLeast => "at_least",
        Relation::Greater => "greater",
    }
}

/// Whether a side names a quantity rather than computes one: names, unit
/// vectors and symbols, combined (`m₁ v(G1)`, `T + V`, `dŵ/dt`).
fn names_a_quantity(m: &Math) -> bool {
    match m {
        Math::Name(_) | Math::UnitVector(_) | Math::Scalar(Shape::Symbol(_)) => true,
        Math::Juxtapose(items) | Math::Sum(items) => items.iter().all(names_a_quantity),
        Math::Dot(a, b) | Math::Cross(a, b) | Math::Apply(a, b) | Math::Difference(a, b) => {
            names_a_quantity(a) && names_a_quantity(b)
        }
        Math::Rate(x) | Math::RateOf(x) => names_a_quantity(x),
        _ => false,
    }
}

/// `(1/2)*l1*(-q1'^2*x1 + q1''*y1)`: the vector as one expression of the
/// model language, each unit vector a factor, the common factor kept out.
fn vector_source(v: &VectorForm) -> String {
    let mut summands: Vec<Shape> = v
        .terms
        .iter()
        .map(|(coefficient, unit)| document_json::times_unit(coefficient, unit))
        .collect();
    let sum = match summands.len() {
        0 => return "0".into(),
        1 => summands.remove(0),
        _ => Shape::Sum(summands),
    };
    match &v.factor {
        None => source(&sum),
        Some(factor) => source(&times(factor, sum)),
    }
}

/// `factor*inner`, the sign kept in front.
fn times(factor: &Shape, inner: Shape) -> Shape {
    match factor {
        Shape::Neg(f) => Shape::Neg(Box::new(times(f, inner))),
        Shape::Product(factors) => {
            let mut factors = factors.clone();
            factors.push(inner);
            Shape::Product(factors)
        }
        other => Shape::Product(vec![other.clone(), inner]),
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;
    use std::path::PathBuf;

    use eom_frames::Vector;
    use eom_mech::model::ModelExpr;
    use eom_mech::Worked;
    use serde_json::Value;

    use super::*;

    fn systems() -> Vec<PathBuf> {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/systems");
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("the systems directory")
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "eom"))
            .collect();
        paths.sort();
        assert!(paths.len() >= 5, "{paths:?}");
        paths
    }

    struct Loaded {
        name: String,
        checked: eom_lang::Model,
        model: eom_mech::Model,
        derivation: SystemDerivation,
    }

    fn load(path: &PathBuf) -> Loaded {
        let name = path.display().to_string();
        let text = std::fs::read(path).expect("a model file");
        let checked = eom_lang::load(&name, &text).unwrap_or_else(|e| panic!("{}", e.render()));
        let model = eom_mech::lower(&checked).unwrap_or_else(|e| panic!("{}", e.render()));
        let derivation = match eom_mech::derive_worked(&model) {
            Ok(Worked::System(d)) => *d,
            Ok(Worked::Exam(_)) => panic!("{name}: derived as a single body"),
            Err(e) => panic!("{name}: {e}"),
        };
        Loaded {
            name,
            checked,
            model,
            derivation,
        }
    }

    fn read_back(m: &Loaded, source: &str) -> ModelExpr {
        let parsed = eom_lang::parse_expression(&m.checked, source)
            .unwrap_or_else(|e| panic!("{}: `{source}` does not parse: {}", m.name, e.render()));
        eom_mech::lower_expression(&m.checked, &m.model, &parsed)
            .unwrap_or_else(|e| panic!("{}: `{source}` does not lower: {}", m.name, e.message))
    }

    /// The vector the documents write: the factor times the sum of the
    /// terms.
    fn value_of(m: &Loaded, v: &VectorForm) -> Vector {
        let factor = v
            .factor
            .as_ref()
            .map_or(eom_cas::Expr::one(), |f| f.value().expect("a value"));
        Vector::from_terms(v.terms.iter().map(|(c, unit)| {
            let e = m
                .model
                .tree
                .unit_vector(unit)
                .unwrap_or_else(|| panic!("{}: no unit vector {unit}", m.name));
            (e, factor.mul(&c.value().expect("a value")))
        }))
    }

    /// Every `source` member of a JSON value.
    fn sources(v: &Value, out: &mut BTreeSet<String>) {
        match v {
            Value::Object(map) => {
                if let Some(Value::String(s)) = map.get("source") {
                    out.insert(s.clone());
                }
                map.values().for_each(|x| sources(x, out));
            }
            Value::Array(items) => items.iter().for_each(|x| sources(x, out)),
            _ => {}
        }
    }

    /// Every expression of every system's document, on the mixed basis and
    /// resolved on each frame, reads back to the value it prints, and every
    /// `source` of the serialized JSON is one of them.
    #[test]
    fn every_source_of_every_system_reads_back_to_its_value() {
        for path in systems() {
            let m = load(&path);
            let resolved = m.model.tree.frames().map(Basis::Frame);
            for basis in std::iter::once(Basis::Mixed).chain(resolved) {
                let options = DocumentOptions { only: None, basis };
                let (document, builder) = build(&m.derivation, &options);
                let printed = builder.printed;
                assert!(
                    printed.len() > 30,
                    "{}: {} expressions",
                    m.name,
                    printed.len()
                );
                for (source, meaning) in &printed {
                    match (meaning, read_back(&m, source)) {
                        (Printed::Scalar(shape), ModelExpr::Scalar(x)) => {
                            let value = shape.value().expect("a value");
                            assert!(
                                x.equals(&value),
                                "{} {basis:?}: `{source}` reads back as {x}, not {value}",
                                m.name
                            );
                        }
                        (Printed::Vector(v), back) => {
                            let back = match back {
                                ModelExpr::Vector(b) => b,
                                ModelExpr::Scalar(s) if s.is_zero() => Vector::zero(),
                                other => panic!("{}: `{source}` is {other:?}", m.name),
                            };
                            assert!(
                                back.equals(&value_of(&m, v), &m.model.tree),
                                "{} {basis:?}: `{source}` is not the vector printed",
                                m.name
                            );
                        }
                        (_, other) => panic!("{}: `{source}` is {other:?}", m.name),
                    }
                }
                let json = serde_json::to_value(&document).expect("a document serializes");
                let mut all = BTreeSet::new();
                sources(&json, &mut all);
                let recorded: BTreeSet<String> = printed.into_iter().map(|(s, _)| s).collect();
                let missed: Vec<&String> = all.difference(&recorded).collect();
                assert!(missed.is_empty(), "{}: not read back: {missed:?}", m.name);
            }
        }
    }

    fn double_pendulum() -> Loaded {
        let path = systems()
            .into_iter()
            .find(|p| p.ends_with("double_pendulum.eom"))
            .expect("the double pendulum");
        load(&path)
    }

    #[test]
    fn the_document_is_the_outline_in_order() {
        let m = double_pendulum();
        let document = json_system_document(&m.derivation, &DocumentOptions::default());
        assert_eq!(document.title, "Double pendulum");
        assert_eq!(document.coordinates, ["q1", "q2"]);
        assert_eq!(document.unknowns, ["X", "Y"]);
        assert!(document.resolved_on.is_none());
        let names: Vec<&str> = document.sections.iter().map(|s| s.name.as_str()).collect();
        let outline = outline_system::system_outline(&m.derivation, &DocumentOptions::default());
        let expected: Vec<&str> = outline.sections.iter().map(|s| s.section.name()).collect();
        assert_eq!(names, expected);
        let equations = document
            .sections
            .iter()
            .find(|s| s.name == "equations")
            .expect("the equations");
        assert_eq!(equations.parts[0].heading, "Kane's method");
        let numbered: Vec<&Formula> = equations
            .parts
            .iter()
            .flat_map(|p| &p.blocks)
            .filter_map(|b| match b {
                Block::Formula(f) if f.number.is_some() => Some(f),
                _ => None,
            })
            .collect();
        assert_eq!(numbered.len(), 2);
        assert!(numbered.iter().all(|f| f.result && f.sides.len() == 2));
        let named: Vec<String> = equations
            .parts
            .iter()
            .flat_map(|p| &p.blocks)
            .filter_map(|b| match b {
                Block::Formula(f) => f.name.clone(),
                _ => None,
            })
            .collect();
        assert!(named.contains(&"F₁".to_string()), "{named:?}");
        assert!(named.contains(&"∂v(G2)/∂q̇₁".to_string()), "{named:?}");
    }

    #[test]
    fn only_and_basis_select_and_resolve() {
        let m = double_pendulum();
        let frame = m.model.tree.frame("1").expect("frame 1");
        let options = DocumentOptions {
            only: Some(DocumentSection::Kinematics),
            basis: Basis::Frame(frame),
        };
        let document = json_system_document(&m.derivation, &options);
        assert_eq!(document.sections.len(), 1);
        assert_eq!(document.sections[0].name, "kinematics");
        assert_eq!(
            document.resolved_on,
            Some(ResolvedOn {
                frame: "1".into(),
                unit_vectors: vec!["x1".into(), "y1".into(), "z0".into()],
            })
        );
        let json = serde_json::to_value(&document).expect("a document serializes");
        assert_eq!(json["sections"][0]["parts"][0]["heading"], "Body 1");
    }

    #[test]
    fn a_side_is_flat_and_tagged() {
        let side = Side {
            relation: Some("equal"),
            term: Term::Scalar(Expression {
                source: "m*g".into(),
                latex: "mg".into(),
                text: "m g".into(),
            }),
        };
        assert_eq!(
            serde_json::to_value(&side).expect("a side serializes"),
            serde_json::json!({
                "relation": "equal",
                "kind": "scalar",
                "source": "m*g",
                "latex": "mg",
                "text": "m g",
            })
        );
    }

    #[test]
    fn a_vector_source_keeps_its_factor_and_signs() {
        let v = VectorForm {
            factor: Some(Shape::Neg(Box::new(Shape::Product(vec![
                Shape::param("m"),
                Shape::param("l"),
            ])))),
            terms: vec![
                (Shape::coord("q", 2), "x1".to_string()),
                (Shape::Neg(Box::new(Shape::int(1))), "y1".to_string()),
            ],
        };
        assert_eq!(vector_source(&v), "-m*l*(q''*x1 - y1)");
        let empty = VectorForm {
            factor: None,
            terms: Vec::new(),
        };
        assert_eq!(vector_source(&empty), "0");
    }
}
