//! Resolution of each statement against the scope: frames' angles, points,
//! particles, joints, loads, speeds, projections and isolations,
//! approximations, checks, values.
//!
//! Each function checks one statement's names and expressions against the
//! slot they fill, reports what is wrong, and returns the model's part when
//! nothing is.

use std::collections::HashMap;

use crate::calls::listed_twice;
use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::expressions::{set_kind, Derivable, ExprChecker, Slot, Ty};
use crate::model::*;
use crate::rotations::FrameSpec;
use crate::scope::SymbolKind;
use crate::source::Span;
use crate::syntax::{
    Assignment, BodyReference, Ident, JointForm, Position, SpeedDefinition, Statement,
    StatementKind,
};
use crate::units::Dimension;

/// A point as declared, before its id is known.
pub(crate) struct PointDecl<'t> {
    pub(crate) name: &'t Ident,
    pub(crate) placement: PointSource<'t>,
}

/// Where a declared point is placed.
pub(crate) enum PointSource<'t> {
    Fixed(&'t Ident),
    Offset(&'t Position),
}

/// A slot with an expected dimension.
pub(crate) fn dimension_slot(what: &str, kind: ValueKind, dimension: Dimension) -> Slot<'_> {
    Slot {
        what,
        kind,
        dimension: Some(dimension),
    }
}

/// Resolves each statement's names and expressions against the scope.
pub(crate) struct Resolver<'s> {
    pub(crate) checker: ExprChecker<'s>,
}

impl Resolver<'_> {
    pub(crate) fn errors(&mut self) -> &mut Vec<Diagnostic> {
        self.checker.errors
    }

    pub(crate) fn frames(&mut self, specs: &[FrameSpec<'_>]) -> Option<Vec<Frame>> {
        let scope = self.checker.scope;
        let mut frames = Vec::new();
        let mut ok = true;
        for frame in &scope.tree.frames {
            let rotation = match frame.rotation {
                None => None,
                Some(rotation) => {
                    let slot = dimension_slot(
                        "the rotation angle",
                        ValueKind::Scalar,
                        Dimension::dimensionless(),
                    );
                    match self.checker.slot(specs[rotation.spec].angle, &slot) {
                        Some(angle) => Some(Rotation {
                            parent: rotation.parent,
                            angle,
                            axis: rotation.axis,
                            axis_index: rotation.axis_index,
                        }),
                        None => {
                            ok = false;
                            None
                        }
                    }
                }
            };
            frames.push(Frame {
                name: frame.name.clone(),
                span: frame.span,
                basis: frame.basis,
                rotation,
            });
        }
        ok.then_some(frames)
    }

    pub(crate) fn points(
        &mut self,
        decls: &[PointDecl<'_>],
        order: &[usize],
    ) -> Option<Vec<Point>> {
        let mut points = Vec::new();
        let mut ok = true;
        for &i in order {
            let decl = &decls[i];
            let placement = match &decl.placement {
                PointSource::Fixed(frame) => {
                    let frame = self.checker.scope.frame(frame);
                    self.checker.report(frame).map(PointPlacement::FixedIn)
                }
                PointSource::Offset(position) => self.position(position),
            };
            match placement {
                Some(placement) => points.push(Point {
                    name: decl.name.text.clone(),
                    span: decl.name.span,
                    placement,
                }),
                None => ok = false,
            }
        }
        ok.then_some(points)
    }

    pub(crate) fn position(&mut self, position: &Position) -> Option<PointPlacement> {
        let base = self.checker.scope.point(&position.base);
        let base = self.checker.report(base);
        let offset = match &position.offset {
            None => Some(None),
            Some(offset) => {
                let slot =
                    dimension_slot("a position vector", ValueKind::Vector, Dimension::length());
                self.checker.slot(offset, &slot).map(Some)
            }
        };
        Some(PointPlacement::Offset {
            base: base?,
            offset: offset?,
        })
    }

    pub(crate) fn point(&mut self, name: &Ident) -> Option<PointId> {
        let point = self.checker.scope.point(name);
        self.checker.report(point)
    }

    pub(crate) fn frame(&mut self, name: &Ident) -> Option<FrameId> {
        let frame = self.checker.scope.frame(name);
        self.checker.report(frame)
    }

    pub(crate) fn joint(&mut self, statement: &Statement) -> Option<Joint> {
        let StatementKind::Joint {
            form,
            point,
            from,
            to,
            reaction,
            moment,
        } = &statement.kind
        else {
            return None;
        };
        let point = point.as_ref().map(|p| self.point(p));
        let from_id = self.frame(from);
        let to_id = self.frame(to);
        if from_id.is_some() && from_id == to_id {
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::JointFrames,
                    to.span,
                    format!("a joint between frame `{}` and itself", to.text),
                )
                .with_label("the same frame")
                .with_related(from.span, "as this one")
                .with_help(
                    "a joint connects the body's frame to another frame, e.g. `between 0 and 1`",
                ),
            );
            return None;
        }
        let axis_slot = dimension_slot(
            "the axis of a joint",
            ValueKind::Vector,
            Dimension::dimensionless(),
        );
        let kind = match form {
            JointForm::Spherical => Some(JointKind::Spherical),
            JointForm::Revolute(axis) => self
                .checker
                .slot(axis, &axis_slot)
                .map(|axis| JointKind::Revolute { axis }),
            JointForm::Prismatic(axis) => self
                .checker
                .slot(axis, &axis_slot)
                .map(|axis| JointKind::Prismatic { axis }),
            JointForm::Fixed => Some(JointKind::Fixed),
        };
        let reaction = match reaction {
            Some(r) => {
                let slot = dimension_slot("the reaction", ValueKind::Vector, Dimension::force());
                Some(self.checker.slot(r, &slot))
            }
            None => None,
        };
        let moment = match moment {
            Some(m) => {
                let slot = dimension_slot(
                    "the reaction moment",
                    ValueKind::Vector,
                    Dimension::torque(),
                );
                Some(self.checker.slot(m, &slot))
            }
            None => None,
        };
        Some(Joint {
            kind: kind?,
            point: point.map(|p| p.ok_or(())).transpose().ok()?,
            from: from_id?,
            to: to_id?,
            reaction: reaction.map(|r| r.ok_or(())).transpose().ok()?,
            moment: moment.map(|m| m.ok_or(())).transpose().ok()?,
            span: statement.span,
        })
    }

    /// `particle NAME mass EXPR at POINT`: a body without frame or inertia.
    pub(crate) fn particle(&mut self, statement: &Statement) -> Option<Body> {
        let StatementKind::Particle { name, mass, point } = &statement.kind else {
            return None;
        };
        let slot = dimension_slot("the mass", ValueKind::Scalar, Dimension::mass());
        let mass = self.checker.slot(mass, &slot);
        let point = self.point(point);
        Some(Body {
            name: name.text.clone(),
            frame: None,
            mass: mass?,
            center: point?,
            inertia: None,
            span: statement.span,
        })
    }

    /// The definitions of `speeds`, each `None` when it failed a check.
    pub(crate) fn speeds(&mut self, definitions: &[SpeedDefinition]) -> Vec<Option<Speed>> {
        self.checker.derivable = Derivable::Kinematic;
        self.checker.in_speeds = true;
        let slot = Slot {
            what: "a speed",
            kind: ValueKind::Scalar,
            dimension: None,
        };
        let speeds = definitions
            .iter()
            .map(|d| {
                let definition = self.checker.slot(&d.definition, &slot)?;
                Some(Speed {
                    name: d.name.text.clone(),
                    definition,
                    span: d.span,
                })
            })
            .collect();
        self.checker.in_speeds = false;
        self.checker.derivable = Derivable::Nothing;
        speeds
    }

    /// `equations of B1, ... moment at P on ...` / `... resultant on ...`.
    pub(crate) fn isolation(&mut self, statement: &Statement) -> Option<Isolation> {
        let StatementKind::EquationsOf {
            bodies,
            point,
            axes,
        } = &statement.kind
        else {
            return None;
        };
        let mut ids = Vec::new();
        let mut seen: HashMap<BodyId, Span> = HashMap::new();
        let mut ok = true;
        for body in bodies {
            match body {
                BodyReference::All(_) if bodies.len() == 1 => {
                    let count = self.checker.scope.bodies.len();
                    ids.extend((0..count).map(BodyId));
                }
                BodyReference::All(span) => {
                    self.errors().push(
                        Diagnostic::new(
                            ErrorCode::WrongKind,
                            *span,
                            "`all` is every body: it stands alone in a set of bodies",
                        )
                        .with_label("`all` among other bodies")
                        .with_help("write `equations of all ...`, or list the bodies"),
                    );
                    ok = false;
                }
                BodyReference::Named(name) => {
                    let lookup = self.checker.scope.body(name);
                    match self.checker.report(lookup) {
                        Some(id) => match seen.get(&id) {
                            Some(first) => {
                                let error = listed_twice(name.span, *first);
                                self.errors().push(error);
                                ok = false;
                            }
                            None => {
                                seen.insert(id, name.span);
                                ids.push(id);
                            }
                        },
                        None => ok = false,
                    }
                }
            }
        }
        let point = point.as_ref().map(|p| self.point(p));
        let slot = dimension_slot(
            "a projection axis",
            ValueKind::Vector,
            Dimension::dimensionless(),
        );
        let axes: Vec<Option<Expr>> = axes.iter().map(|a| self.checker.slot(a, &slot)).collect();
        let axes = axes.into_iter().collect::<Option<Vec<_>>>()?;
        let kind = match point {
            Some(point) => IsolationKind::Moment {
                point: point?,
                axes,
            },
            None => IsolationKind::Resultant { axes },
        };
        ok.then_some(Isolation {
            bodies: ids,
            kind,
            span: statement.span,
        })
    }

    pub(crate) fn gravity(&mut self, statement: &Statement) -> Option<Gravity> {
        let StatementKind::Gravity {
            magnitude,
            direction,
        } = &statement.kind
        else {
            return None;
        };
        let magnitude = self.checker.slot(
            magnitude,
            &dimension_slot(
                "the strength of gravity",
                ValueKind::Scalar,
                Dimension::acceleration(),
            ),
        );
        let direction = self.checker.slot(
            direction,
            &dimension_slot(
                "the direction of gravity",
                ValueKind::Vector,
                Dimension::dimensionless(),
            ),
        );
        Some(Gravity {
            magnitude: magnitude?,
            direction: direction?,
            span: statement.span,
        })
    }

    pub(crate) fn force(&mut self, statement: &Statement) -> Option<Force> {
        let StatementKind::Force {
            name,
            point,
            vector,
        } = &statement.kind
        else {
            return None;
        };
        let point = self.point(point);
        self.checker.derivable = Derivable::Kinematic;
        let vector = self.checker.slot(
            vector,
            &dimension_slot("a force", ValueKind::Vector, Dimension::force()),
        );
        self.checker.derivable = Derivable::Nothing;
        Some(Force {
            name: name.text.clone(),
            point: point?,
            vector: vector?,
            span: statement.span,
        })
    }

    pub(crate) fn torque(&mut self, statement: &Statement) -> Option<Torque> {
        let StatementKind::Torque {
            name,
            frame,
            vector,
        } = &statement.kind
        else {
            return None;
        };
        let scope = self.checker.scope;
        if let Some((_, None)) = scope.bodies.get(&frame.text) {
            if scope.tree.frame(&frame.text).is_none() {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        frame.span,
                        format!("`{}` is a particle, which has no frame", frame.text),
                    )
                    .with_label("a particle")
                    .with_help("a torque acts on a rigid body: name the frame of `body FRAME { ... }`; on a particle, apply a `force`"),
                );
                return None;
            }
        }
        let frame_id = self.frame(frame);
        if let Some(id) = frame_id {
            if !scope.frame_bodies.is_empty() && !scope.frame_bodies.contains_key(&id) {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        frame.span,
                        format!("frame `{}` carries no body", frame.text),
                    )
                    .with_label("not a body's frame")
                    .with_help("a torque acts on a body: name the frame of a `body FRAME { ... }`"),
                );
                return None;
            }
        }
        self.checker.derivable = Derivable::Kinematic;
        let vector = self.checker.slot(
            vector,
            &dimension_slot("a torque", ValueKind::Vector, Dimension::torque()),
        );
        self.checker.derivable = Derivable::Nothing;
        Some(Torque {
            name: name.text.clone(),
            frame: frame_id?,
            vector: vector?,
            span: statement.span,
        })
    }

    pub(crate) fn projections(&mut self, statement: &Statement) -> Option<Projections> {
        let StatementKind::Equations { point, axes } = &statement.kind else {
            return None;
        };
        let point = self.point(point);
        let slot = dimension_slot(
            "a projection axis",
            ValueKind::Vector,
            Dimension::dimensionless(),
        );
        let axes: Vec<Option<Expr>> = axes.iter().map(|a| self.checker.slot(a, &slot)).collect();
        Some(Projections {
            point: point?,
            axes: axes.into_iter().collect::<Option<Vec<_>>>()?,
            span: statement.span,
        })
    }

    pub(crate) fn approximation(&mut self, statement: &Statement) -> Option<Approximation> {
        let StatementKind::Approximate { quantity, value } = &statement.kind else {
            return None;
        };
        self.checker.derivable = Derivable::Everything;
        let quantity_typed = self.checker.expr(quantity)?;
        let Node::Derived(derived) = &quantity_typed.expr.node else {
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::NotAQuantity,
                    quantity.span,
                    "`approximate` replaces a derived quantity",
                )
                .with_label("not a derived quantity")
                .with_help("write the quantity replaced, like `approximate H(O) = C*phi'*z1`"),
            );
            return None;
        };
        let slot = Slot {
            what: "the approximation",
            kind: quantity_typed.expr.kind,
            dimension: quantity_typed.expr.dimension.clone(),
        };
        let value = self.checker.slot(value, &slot)?;
        Some(Approximation {
            quantity: derived.clone(),
            quantity_expr: quantity_typed.expr,
            value,
            span: statement.span,
        })
    }

    /// A `check` statement; a dimension error inside it makes it a
    /// [`CheckKind::Malformed`] check (it fails, the others still report)
    /// instead of an input error.
    pub(crate) fn check(&mut self, statement: &Statement, text: &str) -> Option<Check> {
        let before = self.errors().len();
        let checked = self.check_statement(statement, text);
        let new = &self.errors()[before..];
        if checked.is_some()
            || new.is_empty()
            || !new.iter().all(|d| d.code == ErrorCode::UnitMismatch)
        {
            return checked;
        }
        let reasons: Vec<String> = self
            .errors()
            .drain(before..)
            .map(|d| {
                let at = d.span.start.saturating_sub(statement.span.start)
                    ..d.span.end.saturating_sub(statement.span.start);
                let text = text.get(at).unwrap_or(text);
                match &d.help {
                    Some(help) => format!("a dimension error at `{text}`: {} ({help})", d.message),
                    None => format!("a dimension error at `{text}`: {}", d.message),
                }
            })
            .collect();
        Some(Check {
            kind: CheckKind::Malformed {
                reason: reasons.join("; "),
            },
            span: statement.span,
            text: text.to_string(),
        })
    }

    fn check_statement(&mut self, statement: &Statement, text: &str) -> Option<Check> {
        self.checker.derivable = Derivable::Everything;
        let kind = match &statement.kind {
            StatementKind::CheckIntegral { integral } => {
                let slot = Slot {
                    what: "a first integral",
                    kind: ValueKind::Scalar,
                    dimension: None,
                };
                CheckKind::Integral {
                    integral: self.checker.slot(integral, &slot)?,
                }
            }
            StatementKind::Check { left, right } | StatementKind::CheckEquation { left, right } => {
                let left_typed = self.checker.expr(left);
                let right_typed = self.checker.expr(right);
                let (mut l, mut r) = (left_typed?, right_typed?);
                if l.ty != Ty::Zero && r.ty != Ty::Zero && l.ty != r.ty {
                    self.errors().push(
                        Diagnostic::new(ErrorCode::TypeMismatch, r.expr.span, "the two sides of a check must both be scalars or both vectors")
                            .with_label(if r.ty == Ty::Vector { "a vector" } else { "a scalar" })
                            .with_related(l.expr.span, if l.ty == Ty::Vector { "a vector" } else { "a scalar" })
                            .with_help("project the vector side with `dot(..., e)`, or compare vectors on both sides"),
                    );
                    return None;
                }
                let kind = if l.ty == Ty::Vector || r.ty == Ty::Vector {
                    ValueKind::Vector
                } else {
                    ValueKind::Scalar
                };
                set_kind(&mut l.expr, kind);
                set_kind(&mut r.expr, kind);
                if matches!(statement.kind, StatementKind::Check { .. }) {
                    CheckKind::Quantity {
                        left: l.expr,
                        right: r.expr,
                    }
                } else {
                    CheckKind::Equation {
                        left: l.expr,
                        right: r.expr,
                    }
                }
            }
            _ => return None,
        };
        Some(Check {
            kind,
            span: statement.span,
            text: text.to_string(),
        })
    }

    fn assignment_target(
        &mut self,
        assignment: &Assignment,
        seen: &mut HashMap<(String, u32), Span>,
    ) -> Option<SymbolKind> {
        let target = &assignment.target;
        let Some((kind, _)) = self.checker.scope.symbols.get(&target.name) else {
            if !self.checker.scope.silent.contains(&target.name) {
                let help = self.checker.scope.suggest_value(&target.name);
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::UnknownName,
                        target.span,
                        format!("unknown name `{}`", target.name),
                    )
                    .with_label("not declared")
                    .with_optional_help(help),
                );
            }
            return None;
        };
        let key = (target.name.clone(), target.primes);
        if let Some(first) = seen.get(&key) {
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::DuplicateValue,
                    target.span,
                    format!(
                        "`{}{}` is given two values",
                        target.name,
                        "'".repeat(target.primes.min(8) as usize)
                    ),
                )
                .with_label("given again here")
                .with_related(*first, "first given here")
                .with_help("keep one value"),
            );
            return None;
        }
        seen.insert(key, target.span);
        Some(*kind)
    }

    pub(crate) fn value(
        &mut self,
        assignment: &Assignment,
        seen: &mut HashMap<(String, u32), Span>,
    ) -> Option<ParameterValue> {
        let kind = self.assignment_target(assignment, seen)?;
        let target = &assignment.target;
        match kind {
            SymbolKind::Parameter(id) if target.primes == 0 && !target.initial => {
                Some(ParameterValue {
                    parameter: id,
                    value: assignment.value.clone(),
                    span: assignment.value_span,
                })
            }
            other => {
                let help = match other {
                    SymbolKind::Coordinate(_) => {
                        "a coordinate's starting value goes in `initial`".to_string()
                    }
                    SymbolKind::Unknown(_) => "unknowns are solved for, not given".to_string(),
                    _ => "`values` gives parameters their numbers".to_string(),
                };
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongValueTarget,
                        target.span,
                        format!(
                            "`values` sets parameters, and `{}` is {}",
                            target.name,
                            other.describe()
                        ),
                    )
                    .with_label("not a parameter")
                    .with_help(help),
                );
                None
            }
        }
    }

    pub(crate) fn initial(
        &mut self,
        assignment: &Assignment,
        seen: &mut HashMap<(String, u32), Span>,
    ) -> Option<InitialValue> {
        let kind = self.assignment_target(assignment, seen)?;
        let target = &assignment.target;
        match kind {
            SymbolKind::Coordinate(id) if target.primes <= 1 && !target.initial => {
                Some(InitialValue {
                    coordinate: id,
                    derivative: target.primes,
                    value: assignment.value.clone(),
                    span: assignment.value_span,
                })
            }
            SymbolKind::Coordinate(_) => {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongValueTarget,
                        target.span,
                        "`initial` gives a coordinate `q` and its rate `q'`",
                    )
                    .with_label("not `q` or `q'`")
                    .with_help(format!("write `{0} = ...` or `{0}' = ...`", target.name)),
                );
                None
            }
            other => {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongValueTarget,
                        target.span,
                        format!(
                            "`initial` sets coordinates, and `{}` is {}",
                            target.name,
                            other.describe()
                        ),
                    )
                    .with_label("not a coordinate")
                    .with_help("parameters get their numbers in `values`"),
                );
                None
            }
        }
    }
}
