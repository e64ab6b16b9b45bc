//! The lowering of the constraint statements: each `constraint` and
//! `rolling` as scalar relations in q, q̇ and t (a vector one as its three
//! components on the referential's basis), a `rolling` contact as a joint
//! (for its reaction), `dependent` as symbols; then the relations
//! classified and the dependent speeds eliminated
//! ([`crate::constraints::classify`]), every error at its statement.

use eom_cas::Symbol;
use eom_frames::Vector;
use eom_lang::model as lang;
use eom_lang::{Diagnostic, ErrorCode, Span};

use super::{kinematic_quantity, Lowered, Lowering};
use crate::constraints::{self, ConstraintError};
use crate::evaluate::{evaluate, Value};
use crate::model::{ConstraintRelation, Joint, JointKind, Model, ModelExpr};
use crate::speeds::Speeds;

impl Lowering<'_> {
    /// A `rolling` statement as a joint: the contact, with its reaction
    /// (zero when not asked for); its kinematics are constraints.
    pub(super) fn rolling_contact(&self, r: &lang::Rolling) -> Lowered<Joint> {
        let frame_of = |b: lang::BodyId| {
            self.source.bodies[b.0].frame.ok_or_else(|| {
                Diagnostic::new(
                    ErrorCode::Derivation,
                    r.span,
                    format!(
                        "particle `{}` cannot roll: it has no extent",
                        self.source.bodies[b.0].name
                    ),
                )
                .with_help(
                    "rolling contact is between rigid bodies (or a body and the referential)",
                )
            })
        };
        let on = frame_of(r.body)?;
        let from = match r.on {
            Some(b) => frame_of(b)?,
            None => lang::Model::REFERENTIAL,
        };
        Ok(Joint {
            kind: JointKind::Rolling,
            at: r.point,
            from: self.frame(from),
            on: self.frame(on),
            reaction: match &r.reaction {
                Some(e) => self.vector(e)?,
                None => Vector::zero(),
            },
            moment: Vector::zero(),
        })
    }

    /// A `dependent` name as the symbol the constraints' elimination uses.
    pub(super) fn dependent(&self, name: lang::DependentName) -> Symbol {
        match name {
            lang::DependentName::Coordinate(c) => {
                Symbol::coord(&self.source.coordinates[c.0].name, 0)
            }
            lang::DependentName::Rate(c) => Symbol::coord(&self.source.coordinates[c.0].name, 1),
            lang::DependentName::Speed(u) => Symbol::coord(&self.source.speeds[u.0].name, 0),
        }
    }

    /// Every relation of the `constraint` and `rolling` statements, in file
    /// order, each with the span it is reported at: a vector relation as
    /// its three components on the referential's basis.
    pub(super) fn constraint_relations(
        &self,
        model: &Model,
    ) -> Lowered<Vec<(ConstraintRelation, Span)>> {
        let tree = self.tree();
        let mut out = Vec::new();
        let mut push = |label: &str, span: Span, value: Value, from_rolling: bool| {
            let line = self.source.source.line_column(span.start).line;
            match value {
                Value::Scalar(residual) => out.push((
                    ConstraintRelation {
                        label: label.to_string(),
                        line,
                        residual,
                        from_rolling,
                    },
                    span,
                )),
                Value::Vector(v) => {
                    let referential = tree.referential();
                    let basis = tree.basis(referential);
                    for (axis, residual) in basis.iter().zip(tree.components(&v, referential)) {
                        out.push((
                            ConstraintRelation {
                                label: format!("{label}, along {}", tree.unit_vector_name(*axis)),
                                line,
                                residual,
                                from_rolling,
                            },
                            span,
                        ));
                    }
                }
            }
        };
        let evaluate = |e: ModelExpr, span: Span| {
            evaluate(model, &e, &|q| kinematic_quantity(model, q)).ok_or_else(|| {
                Diagnostic::new(
                    ErrorCode::Derivation,
                    span,
                    "this constraint's derived quantities could not be evaluated",
                )
                .with_help("constraints may use `omega(F)`, `v(P)`, `v(P, B)` and `r(P, Q)`")
            })
        };
        let mut statements: Vec<(Span, &str, ModelExpr, bool)> = Vec::new();
        for c in &self.source.constraints {
            let residual = ModelExpr::Sub(
                Box::new(self.model_expr(&c.left)?),
                Box::new(self.model_expr(&c.right)?),
            );
            statements.push((c.span, c.text.trim(), residual, false));
        }
        for r in &self.source.rollings {
            let body = self.material_velocity(r.point, r.body, r.span)?;
            let residual = match r.on {
                Some(surface) => ModelExpr::Sub(
                    Box::new(body),
                    Box::new(self.material_velocity(r.point, surface, r.span)?),
                ),
                None => body,
            };
            statements.push((r.span, r.text.trim(), residual, true));
        }
        statements.sort_by_key(|(span, ..)| span.start);
        for (span, label, residual, from_rolling) in statements {
            let value = evaluate(residual, span)?;
            push(label, span, value, from_rolling);
        }
        Ok(out)
    }
}

/// The constraints lowered and classified, the dependent speeds eliminated
/// from the speeds (the rates without `speeds`); errors at the statement.
pub(super) fn constrain(
    m: &lang::Model,
    lowering: &Lowering<'_>,
    model: &mut Model,
) -> Lowered<()> {
    let relations = lowering.constraint_relations(model)?;
    if relations.is_empty() {
        return match m.dependent.first() {
            Some(d) => Err(Diagnostic::new(
                ErrorCode::DependentNotEliminable,
                d.span,
                "`dependent` names what the constraints eliminate, and the model has no constraint",
            )
            .with_help("add the `constraint` or `rolling` statements, or remove `dependent`")),
            None => Ok(()),
        };
    }
    model.constraints = relations.iter().map(|(r, _)| r.clone()).collect();
    let speeds = model.speeds.clone().unwrap_or_else(|| Speeds::rates(model));
    let (constrained, speeds) = constraints::classify(model, &speeds).map_err(|e| {
        let (code, span, help) = match &e {
            ConstraintError::NotLinear(_, i) => (
                ErrorCode::ConstraintNotLinear,
                relations[*i].1,
                "a velocity constraint is linear in the rates, with coefficients in the coordinates and time",
            ),
            ConstraintError::Redundant(_, i) | ConstraintError::DependentHolonomic(_, i) => (
                ErrorCode::ConstraintRedundant,
                relations[*i].1,
                "remove it: the constraints before it already impose it",
            ),
            ConstraintError::Contradictory(_, i) | ConstraintError::Unsatisfiable(_, i) => (
                ErrorCode::ConstraintContradictory,
                relations[*i].1,
                "no motion satisfies the constraints together: check the signs and the points",
            ),
            ConstraintError::NotEliminable(..) => (
                ErrorCode::DependentNotEliminable,
                m.dependent.first().map_or(relations[0].1, |d| d.span),
                "name speeds (or coordinates) that the constraints involve, one per constraint, or leave `dependent` out",
            ),
        };
        Diagnostic::new(code, span, e.to_string()).with_help(help)
    })?;
    model.speeds = Some(speeds);
    model.constrained = Some(constrained);
    Ok(())
}
