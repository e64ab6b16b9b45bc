//! The body block: mass, mass center and inertia, with the symmetry and frame
//! checks of the inertia matrix.

use std::collections::HashMap;

use num_rational::BigRational;
use num_traits::Zero;

use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::model::*;
use crate::resolve::{dimension_slot, PointDecl, Resolver};
use crate::source::Span;
use crate::syntax::{self, BodyItemKind, Ident, InertiaMatrix, Statement};
use crate::units::Dimension;

impl Resolver<'_> {
    pub(crate) fn body(
        &mut self,
        statement: &Statement,
        frame_name: &Ident,
        items: &[syntax::BodyItem],
        frame: FrameId,
        decls: &[PointDecl<'_>],
        order: &[usize],
    ) -> Option<Body> {
        let header = Span::new(statement.span.start, frame_name.span.end);
        let mut mass = None;
        let mut center = None;
        let mut inertia = None;
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for item in items {
            let what = match &item.kind {
                BodyItemKind::Mass(_) => "mass",
                BodyItemKind::Center { .. } => "center",
                BodyItemKind::Inertia { .. } => "inertia",
            };
            if let Some(first) = seen.get(what) {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::BodyItemTwice,
                        item.span,
                        format!("the body gives its {what} twice"),
                    )
                    .with_label("given again here")
                    .with_related(*first, "first given here")
                    .with_help(format!("keep one `{what}` line")),
                );
                continue;
            }
            seen.insert(what, item.span);
            match &item.kind {
                BodyItemKind::Mass(expr) => {
                    let slot = dimension_slot("the mass", ValueKind::Scalar, Dimension::mass());
                    mass = Some(self.checker.slot(expr, &slot));
                }
                BodyItemKind::Center { name, .. } => {
                    let index = decls.iter().position(|d| std::ptr::eq(d.name, name));
                    let id = index
                        .and_then(|i| order.iter().position(|&o| o == i))
                        .map(PointId);
                    center = Some(id);
                }
                BodyItemKind::Inertia {
                    point,
                    frame: in_frame,
                    matrix,
                } => {
                    inertia = Some(self.inertia(point, in_frame, matrix, frame, item.span));
                }
            }
        }
        let missing: Vec<&str> = [
            ("mass", mass.is_none()),
            ("center", center.is_none()),
            ("inertia", inertia.is_none()),
        ]
        .iter()
        .filter(|(_, missing)| *missing)
        .map(|(what, _)| *what)
        .collect();
        if !missing.is_empty() {
            let list = match missing.as_slice() {
                [one] => format!("no {one}"),
                [a, b] => format!("no {a} and no {b}"),
                _ => "no mass, no center and no inertia".to_string(),
            };
            let mut help = Vec::new();
            for what in &missing {
                help.push(match *what {
                    "mass" => "`mass m`",
                    "center" => "`center G = O + l*z1`",
                    _ => "`inertia at O in 1 = diag(A, A, C)`",
                });
            }
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::BodyIncomplete,
                    header,
                    format!("body `{}` has {list}", frame_name.text),
                )
                .with_label("incomplete body")
                .with_help(format!("add {} to its block", help.join(", "))),
            );
            return None;
        }
        Some(Body {
            name: frame_name.text.clone(),
            frame: Some(frame),
            mass: mass??,
            center: center??,
            inertia: Some(inertia??),
            span: header,
        })
    }

    fn inertia(
        &mut self,
        point: &Ident,
        in_frame: &Ident,
        matrix: &InertiaMatrix,
        body_frame: FrameId,
        span: Span,
    ) -> Option<Inertia> {
        let point = self.point(point);
        let frame = self.frame(in_frame);
        if let Some(frame) = frame {
            if !self.checker.scope.tree.is_ancestor(frame, body_frame) {
                let body_name = &self.checker.scope.tree.frames[body_frame.0].name;
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::InertiaFrame,
                        in_frame.span,
                        format!("inertia is given in frame `{}`, which body `{body_name}` does not rotate from", in_frame.text),
                    )
                    .with_label("not the body's frame nor one of its parents")
                    .with_help(format!("give the inertia in `{body_name}` or in a frame of its rotation chain")),
                );
            }
        }
        let slot = dimension_slot("an inertia entry", ValueKind::Scalar, Dimension::inertia());
        let (diagonal, rows): (bool, Vec<Vec<Option<Expr>>>) = match matrix {
            InertiaMatrix::Diagonal(entries) => {
                let checked: Vec<Option<Expr>> = entries
                    .iter()
                    .map(|e| self.checker.slot(e, &slot))
                    .collect();
                let zero = |s: Span| Expr {
                    node: Node::Number(BigRational::zero()),
                    span: s,
                    kind: ValueKind::Scalar,
                    dimension: None,
                };
                let mut rows = vec![
                    vec![None, None, None],
                    vec![None, None, None],
                    vec![None, None, None],
                ];
                for (i, row) in rows.iter_mut().enumerate() {
                    for (j, entry) in row.iter_mut().enumerate() {
                        *entry = if i == j {
                            checked[i].clone()
                        } else {
                            Some(zero(span))
                        };
                    }
                }
                (true, rows)
            }
            InertiaMatrix::Full(entries) => {
                for i in 0..3 {
                    for j in 0..i {
                        if !same_expression(&entries[i][j], &entries[j][i]) {
                            self.errors().push(
                                Diagnostic::new(
                                    ErrorCode::InertiaAsymmetric,
                                    entries[i][j].span,
                                    format!("the inertia matrix is not symmetric: entry ({}, {}) differs from entry ({}, {})", i + 1, j + 1, j + 1, i + 1),
                                )
                                .with_label("this entry")
                                .with_related(entries[j][i].span, "must be written the same as this one")
                                .with_help("an inertia matrix is symmetric: write the same expression on both sides of the diagonal"),
                            );
                        }
                    }
                }
                let rows = entries
                    .iter()
                    .map(|row| row.iter().map(|e| self.checker.slot(e, &slot)).collect())
                    .collect();
                (false, rows)
            }
        };
        let mut matrix: Vec<[Expr; 3]> = Vec::new();
        for row in rows {
            let row: Vec<Expr> = row.into_iter().collect::<Option<Vec<_>>>()?;
            matrix.push(row.try_into().ok()?);
        }
        Some(Inertia {
            point: point?,
            frame: frame?,
            diagonal,
            matrix: matrix.try_into().ok()?,
            span,
        })
    }
}

/// Whether two expressions are written the same (spans aside; numbers by
/// value), as the two halves of a symmetric matrix must be.
fn same_expression(a: &syntax::Expr, b: &syntax::Expr) -> bool {
    use syntax::ExprKind as K;
    let same_list = |x: &[(bool, syntax::Expr)], y: &[(bool, syntax::Expr)]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|((f, e), (g, d))| f == g && same_expression(e, d))
    };
    match (&a.kind, &b.kind) {
        (K::Number { value: x, .. }, K::Number { value: y, .. }) => x == y,
        (K::Variable(x), K::Variable(y)) => {
            x.name == y.name && x.primes == y.primes && x.initial == y.initial
        }
        (
            K::Call {
                function: f,
                point: p,
                args: x,
            },
            K::Call {
                function: g,
                point: q,
                args: y,
            },
        ) => {
            f.text == g.text
                && match (p, q) {
                    (Some(p), Some(q)) => same_expression(p, q),
                    (None, None) => true,
                    _ => false,
                }
                && x.len() == y.len()
                && x.iter().zip(y).all(|(e, d)| same_expression(e, d))
        }
        (K::All, K::All) => true,
        (K::Negate(x), K::Negate(y)) => same_expression(x, y),
        (K::Sum(x), K::Sum(y)) | (K::Product(x), K::Product(y)) => same_list(x, y),
        (K::Power(x, e), K::Power(y, d)) => same_expression(x, y) && same_expression(e, d),
        _ => false,
    }
}
