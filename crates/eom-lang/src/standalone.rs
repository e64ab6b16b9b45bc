//! One expression on its own, read against a checked model:
//! [`parse_expression`] parses a string with the grammar's `expr` rule and
//! resolves and types it with the model's names, the way a statement's
//! expression is checked.
//!
//! This is what reads back the expression strings the emitters print (the
//! `source` of every JSON expression): `psi'*cos(theta) + phi'`,
//! `m*g*l/(C*phi'_0)`, `l*psi'*sin(theta)*u - l*theta'*w`. Derived
//! quantities (`H(O)`, `T(1)`) are allowed, as in a `check`.

use std::cell::Cell;
use std::collections::HashMap;

use pest::Parser;

use crate::diagnostic::{Diagnostic, Diagnostics, ErrorCode, SUGGESTION_BUDGET};
use crate::expressions::{Derivable, ExprChecker};
use crate::grammar::{syntax_error, EomParser, Rule};
use crate::model::{
    BodyId, CoordinateId, Expr, Model, ParameterId, PointId, SpeedId, Symbol, UnitVectorId,
    UnknownId,
};
use crate::rotations::{FrameTree, TreeFrame, TreeRotation};
use crate::scope::{Scope, SymbolKind};
use crate::source::{SourceFile, Span};
use crate::{limits, tree_builder};

/// The name an expression is reported under.
const EXPRESSION_SOURCE_NAME: &str = "<expression>";

/// Parses and checks one expression against `model`'s names. Errors carry
/// spans into `text` (reported as `<expression>`).
pub fn parse_expression(model: &Model, text: &str) -> Result<Expr, Diagnostics> {
    let file = SourceFile::new(EXPRESSION_SOURCE_NAME, text.to_string());
    let fail = |d: Diagnostic| Diagnostics::single(&file, d);
    limits::check_size(text.as_bytes()).map_err(fail)?;
    limits::check_nesting(text).map_err(fail)?;
    let mut pairs = EomParser::parse(Rule::expr, text).map_err(|e| fail(syntax_error(text, e)))?;
    let pair = pairs.next().ok_or_else(|| fail(empty(text)))?;
    let end = pair.as_span().end();
    if !text[end..].trim().is_empty() {
        return Err(fail(trailing(text, end)));
    }
    let syntax = tree_builder::build_expression(pair).map_err(|e| Diagnostics::new(&file, e))?;
    let scope = scope_of(model);
    let mut errors = Vec::new();
    let mut checker = ExprChecker {
        scope: &scope,
        errors: &mut errors,
        derivable: Derivable::Everything,
        in_speeds: false,
    };
    let typed = checker.expr(&syntax);
    match typed {
        Some(typed) if errors.is_empty() => Ok(typed.expr),
        _ => Err(Diagnostics::new(&file, errors)),
    }
}

fn empty(text: &str) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::Syntax,
        Span::at(text.len()),
        "expected an expression",
    )
    .with_label("nothing here")
}

fn trailing(text: &str, end: usize) -> Diagnostic {
    let start = end + (text[end..].len() - text[end..].trim_start().len());
    Diagnostic::new(
        ErrorCode::Syntax,
        Span::new(start, text.len()),
        "unexpected text after the expression",
    )
    .with_label("not part of the expression")
    .with_help("an expression is one formula; join terms with an operator such as `*` or `+`")
}

/// The model's names as a scope, as the check step entered them.
fn scope_of(model: &Model) -> Scope {
    let mut symbols = HashMap::new();
    let mut enter = |name: &str, kind: SymbolKind, span: Span| {
        symbols.entry(name.to_string()).or_insert((kind, span));
    };
    for (i, c) in model.coordinates.iter().enumerate() {
        enter(&c.name, SymbolKind::Coordinate(CoordinateId(i)), c.span);
    }
    for (i, s) in model.speeds.iter().enumerate() {
        enter(&s.name, SymbolKind::Speed(SpeedId(i)), s.span);
    }
    for (i, p) in model.parameters.iter().enumerate() {
        enter(&p.name, SymbolKind::Parameter(ParameterId(i)), p.span);
    }
    for (i, u) in model.unknowns.iter().enumerate() {
        enter(&u.name, SymbolKind::Unknown(UnknownId(i)), u.span);
    }
    for (i, u) in model.unit_vectors.iter().enumerate() {
        enter(&u.name, SymbolKind::UnitVector(UnitVectorId(i)), u.span);
    }
    for (i, p) in model.points.iter().enumerate() {
        enter(&p.name, SymbolKind::Point(PointId(i)), p.span);
    }
    for f in &model.forces {
        enter(&f.name, SymbolKind::Force, f.span);
    }
    for t in &model.torques {
        enter(&t.name, SymbolKind::Torque, t.span);
    }
    Scope {
        symbols,
        silent: Default::default(),
        tree: frame_tree_of(model),
        coordinates: model.coordinates.clone(),
        parameters: model.parameters.clone(),
        unknowns: model.unknowns.clone(),
        speeds: model
            .speeds
            .iter()
            .map(|s| Symbol {
                name: s.name.clone(),
                span: s.span,
                dimension: s.definition.dimension.clone(),
            })
            .collect(),
        units_given: model.units_given,
        bodies: model
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| (b.name.clone(), (BodyId(i), b.frame)))
            .collect(),
        frame_bodies: model
            .bodies
            .iter()
            .enumerate()
            .filter_map(|(i, b)| Some((b.frame?, BodyId(i))))
            .collect(),
        broken_bodies: Default::default(),
        suggestions: Cell::new(SUGGESTION_BUDGET),
    }
}

/// The checked frames as the frame tree the checker looks frames up in.
fn frame_tree_of(model: &Model) -> FrameTree {
    let mut tree = FrameTree::default();
    tree.unit_vectors = model.unit_vectors.clone();
    for (i, f) in model.frames.iter().enumerate() {
        tree.push(TreeFrame {
            name: f.name.clone(),
            span: f.span,
            basis: f.basis,
            rotation: f.rotation.as_ref().map(|r| TreeRotation {
                parent: r.parent,
                axis: r.axis,
                axis_index: r.axis_index,
                // The referential has no spec: rotated frames are numbered from it.
                spec: i.saturating_sub(1),
            }),
        });
    }
    tree
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Node, ValueKind};

    const MODEL: &str = "\
referential 0 (x0, y0, z0)
coordinates psi, theta
parameters m, l
frame a (u, v, z0) = rotate 0 by psi about z0
frame 1 (u, w, z1) = rotate a by theta about u
point O fixed in 0
body 1 {
  mass m
  center G = O + l*z1
  inertia at G in 1 = diag(0, 0, 0)
}
";

    fn model() -> Model {
        crate::load("test.eom", MODEL.as_bytes()).expect("a valid model")
    }

    #[test]
    fn a_scalar_resolves_against_the_model() {
        let e = parse_expression(&model(), "l*psi'*sin(theta) + theta_0").unwrap();
        assert_eq!(e.kind, ValueKind::Scalar);
        assert!(matches!(e.node, Node::Sum(_)));
    }

    #[test]
    fn a_vector_is_a_vector() {
        let e = parse_expression(&model(), "l*psi'*sin(theta)*u - l*theta'*w").unwrap();
        assert_eq!(e.kind, ValueKind::Vector);
    }

    #[test]
    fn a_derived_quantity_is_allowed() {
        let e = parse_expression(&model(), "dot(omega(1), z1) + T(1)").unwrap();
        assert_eq!(e.kind, ValueKind::Scalar);
    }

    #[test]
    fn an_unknown_name_is_reported_in_the_expression() {
        let errors = parse_expression(&model(), "m*g").unwrap_err();
        let error = &errors.items()[0];
        assert_eq!(error.code, ErrorCode::UnknownName);
        assert_eq!((error.line, error.column), (1, 3));
    }

    #[test]
    fn text_after_the_expression_is_an_error() {
        let errors = parse_expression(&model(), "m*l l").unwrap_err();
        assert_eq!(errors.items()[0].code, ErrorCode::Syntax);
        assert!(parse_expression(&model(), "").is_err());
    }
}
