//! Resolution of the constraint statements: `constraint LEFT = RIGHT`,
//! `rolling B on F at P [reaction R]` and `dependent ...`.
//!
//! Only names, kinds and dimensions are checked here. Whether a constraint
//! is holonomic or a velocity constraint, linear in the rates, redundant or
//! contradictory is decided by the derivation, which has the kinematics.

use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::expressions::{set_kind, Derivable, Slot, Ty};
use crate::model::{Constraint, Dependent, DependentName, Model, Rolling, ValueKind};
use crate::resolve::{dimension_slot, Resolver};
use crate::scope::SymbolKind;
use crate::syntax::{Statement, StatementKind, Variable};
use crate::units::Dimension;

impl Resolver<'_> {
    /// `constraint LEFT = RIGHT`: two scalars or two vectors of one
    /// dimension, which may use `omega`, `v` and `r`.
    pub(crate) fn constraint(&mut self, statement: &Statement, text: &str) -> Option<Constraint> {
        let StatementKind::Constraint { left, right } = &statement.kind else {
            return None;
        };
        self.checker.derivable = Derivable::Kinematic;
        let left_typed = self.checker.expr(left);
        let right_typed = self.checker.expr(right);
        let (left, right) = (left_typed?, right_typed?);
        let kind = if left.ty == Ty::Vector || right.ty == Ty::Vector {
            ValueKind::Vector
        } else {
            ValueKind::Scalar
        };
        let mut left = self.checker.fit(
            left,
            &Slot {
                what: "the left side of a constraint",
                kind,
                dimension: None,
            },
        )?;
        let slot = Slot {
            what: "the right side of the constraint",
            kind,
            dimension: left.dimension.clone(),
        };
        let mut right = self.checker.fit(right, &slot)?;
        set_kind(&mut left, kind);
        set_kind(&mut right, kind);
        Some(Constraint {
            left,
            right,
            span: statement.span,
            text: text.to_string(),
        })
    }

    /// `rolling B on F at P [reaction R]`: B a body, F a body or the
    /// referential, R a force.
    pub(crate) fn rolling(&mut self, statement: &Statement, text: &str) -> Option<Rolling> {
        let StatementKind::Rolling {
            body,
            on,
            point,
            reaction,
        } = &statement.kind
        else {
            return None;
        };
        let lookup = self.checker.scope.body(body);
        let body_id = self.checker.report(lookup);
        let on_id = if matches!(self.checker.scope.frame(on), Ok(f) if f == Model::REFERENTIAL) {
            Some(None)
        } else {
            let lookup = self.checker.scope.body(on);
            self.checker.report(lookup).map(Some)
        };
        let point = self.point(point);
        let reaction = match reaction {
            Some(r) => {
                let slot = dimension_slot("the reaction", ValueKind::Vector, Dimension::force());
                Some(self.checker.slot(r, &slot))
            }
            None => None,
        };
        if body_id.is_some() && on_id == Some(body_id) {
            let StatementKind::Rolling { on, .. } = &statement.kind else {
                unreachable!("matched above")
            };
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::JointFrames,
                    on.span,
                    format!("body `{}` rolling on itself", on.text),
                )
                .with_label("the same body")
                .with_help(
                    "a body rolls on another body or on the referential: `rolling 1 on 0 at P`",
                ),
            );
            return None;
        }
        Some(Rolling {
            body: body_id?,
            on: on_id?,
            point: point?,
            reaction: reaction.map(|r| r.ok_or(())).transpose().ok()?,
            span: statement.span,
            text: text.to_string(),
        })
    }

    /// What `v` names, or an `eom::unknown_name` error (none for a name
    /// already reported broken) with `help`.
    pub(crate) fn declared_kind(&mut self, v: &Variable, help: &str) -> Option<SymbolKind> {
        if let Some((kind, _)) = self.checker.scope.symbols.get(&v.name) {
            return Some(*kind);
        }
        if !self.checker.scope.silent.contains(&v.name) {
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::UnknownName,
                    v.span,
                    format!("unknown name `{}`", v.name),
                )
                .with_label("not declared")
                .with_help(help),
            );
        }
        None
    }

    /// `dependent q, x', u`: coordinates, rates or chosen speeds.
    pub(crate) fn dependent(&mut self, statement: &Statement) -> Vec<Dependent> {
        let StatementKind::Dependent(names) = &statement.kind else {
            return Vec::new();
        };
        names
            .iter()
            .filter_map(|v| self.dependent_name(v))
            .collect()
    }

    fn dependent_name(&mut self, v: &Variable) -> Option<Dependent> {
        let kind = self.declared_kind(
            v,
            "`dependent` names coordinates (`q3`), rates (`x'`) or speeds",
        )?;
        let name = match (kind, v.primes, v.initial) {
            (SymbolKind::Coordinate(c), 0, false) => DependentName::Coordinate(c),
            (SymbolKind::Coordinate(c), 1, false) => DependentName::Rate(c),
            (SymbolKind::Speed(s), 0, false) => DependentName::Speed(s),
            (kind, _, _) => {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        v.span,
                        format!("`dependent` names coordinates, rates and speeds; this is {}", match (kind, v.primes) {
                            (SymbolKind::Coordinate(_) | SymbolKind::Speed(_), _) => "a higher derivative or an initial value",
                            (other, _) => other.describe(),
                        }),
                    )
                    .with_label("not a coordinate, a rate or a speed")
                    .with_help("write a coordinate (`q3`), a coordinate's rate (`x'`) or a chosen speed (`u4`)"),
                );
                return None;
            }
        };
        Some(Dependent { name, span: v.span })
    }
}
