//! From the language's checked model to the mechanical [`Model`]: every
//! expression lowered to an exact `eom_cas::Expr` or an `eom_frames::Vector`,
//! the rotations built into a `FrameTree`.
//!
//! The checked model is already well-typed and name-resolved; what can
//! still go wrong here is arithmetic (a division by an expression that is
//! zero, tan of π/2), reported with the span of the offending expression.

// A diagnostic is built once, on the cold path; boxing it would only add noise.
#![allow(clippy::result_large_err)]

use eom_cas::{Expr, Rational, Symbol};
use eom_frames::{FrameId, FrameSpec, FrameTree, RotationSpec, UnitVector, Vector};
use eom_lang::model as lang;
use eom_lang::{Diagnostic, Diagnostics, ErrorCode, Span};

use crate::evaluate::{evaluate, Value};
use crate::model::*;
use crate::speeds::{SpeedDefinition, SpeedError, Speeds};

mod constraints;

struct Lowering<'a> {
    source: &'a lang::Model,
    tree: Option<FrameTree>,
}

type Lowered<T> = Result<T, Diagnostic>;

/// Lowers a checked model. Never panics.
pub fn lower(source: &lang::Model) -> Result<Model, Diagnostics> {
    lower_items(source)
        .and_then(|mut model| {
            resolve_kinematic_quantities(source, &mut model)?;
            Ok(model)
        })
        .map_err(|d| Diagnostics::single(&source.source, d))
}

/// Lowers one checked expression of `checked` (such as
/// `eom_lang::parse_expression` returns) with the names of `model`, the
/// lowered `checked`: a scalar, a vector, or a tree over derived quantities.
pub fn lower_expression(
    checked: &lang::Model,
    model: &Model,
    e: &lang::Expr,
) -> Result<ModelExpr, Diagnostic> {
    let lowering = Lowering {
        source: checked,
        tree: Some(model.tree.clone()),
    };
    lowering.model_expr(e)
}

// ---------------------------------------------------------------------------
// Version 2 features that the derivation does not handle yet: a model that
// uses one is refused here with `eom::not_derived_yet`. Delete (or shrink)
// this function as the systems derivation lands.
// ---------------------------------------------------------------------------

/// The first version-2 feature of `m` that is not derived yet, as an error:
/// `method lagrange` or `method newton-euler` where their equations would
/// need multipliers (constraints) or are not in the rates (chosen speeds).
/// Several bodies, particles, every kind of joint, chosen speeds,
/// isolations and the three methods are derived.
fn refuse_what_is_not_derived_yet(m: &lang::Model) -> Lowered<()> {
    if m.bodies.is_empty() {
        return Err(not_derived_yet(Span::at(0), "a model without a body"));
    }
    let Some((method, span)) = m.method else {
        return Ok(());
    };
    if method == lang::Method::Kane {
        return Ok(());
    }
    let what = |why: &str| format!("`method {}` with {why}", method.keyword());
    if !m.constraints.is_empty() || !m.rollings.is_empty() {
        return Err(not_derived_yet(
            span,
            &what("constraints (their forces would need multipliers)"),
        )
        .with_help(
            "use `method kane` (the default): its equations leave the constraint forces out",
        ));
    }
    if !m.speeds.is_empty() {
        return Err(not_derived_yet(
            span,
            &what("chosen speeds (its equations are in the rates)"),
        )
        .with_help("use `method kane` (the default) with `speeds`, or drop `speeds`"));
    }
    Ok(())
}

/// `what` is not derived yet (see [`refuse_what_is_not_derived_yet`]).
fn not_derived_yet(span: Span, what: &str) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::NotDerivedYet,
        span,
        format!("{what}: not derived yet"),
    )
    .with_label("not derived yet")
    .with_help("version 2 systems are being built; see docs/language.md")
}

// ---------------------------------------------------------------------------

fn lower_items(m: &lang::Model) -> Lowered<Model> {
    refuse_what_is_not_derived_yet(m)?;
    let mut lowering = Lowering {
        source: m,
        tree: None,
    };
    let tree = lowering.frame_tree()?;
    lowering.tree = Some(tree);
    let l = &lowering;
    let declared = |s: &lang::Symbol| Declared {
        name: s.name.clone(),
        dimension: s.dimension.clone(),
    };
    let points = m
        .points
        .iter()
        .map(|p| l.point(p))
        .collect::<Lowered<Vec<_>>>()?;
    let (bodies, particles) = l.bodies()?;
    let mut joints = m
        .joints
        .iter()
        .map(|j| l.joint(j))
        .collect::<Lowered<Vec<_>>>()?;
    for r in &m.rollings {
        joints.push(l.rolling_contact(r)?);
    }
    let gravity = match &m.gravity {
        Some(g) => Some(Gravity {
            magnitude: l.scalar(&g.magnitude)?,
            direction: l.vector(&g.direction)?,
        }),
        None => None,
    };
    let forces = m
        .forces
        .iter()
        .map(|f| {
            Ok(Force {
                name: f.name.clone(),
                at: f.point,
                // Evaluated with the points: resolve_kinematic_quantities.
                vector: Vector::zero(),
            })
        })
        .collect::<Lowered<Vec<_>>>()?;
    let torques = m
        .torques
        .iter()
        .map(|t| {
            Ok(Torque {
                name: t.name.clone(),
                on: l.frame(t.frame),
                vector: Vector::zero(),
            })
        })
        .collect::<Lowered<Vec<_>>>()?;
    let equations = match &m.equations {
        Some(p) => Some(Projection {
            at: p.point,
            axes: p
                .axes
                .iter()
                .map(|a| l.axis(a))
                .collect::<Lowered<Vec<_>>>()?,
        }),
        None => None,
    };
    let approximations = m
        .approximations
        .iter()
        .map(|a| {
            let ModelExpr::Quantity(quantity) = l.quantity(&a.quantity, a.quantity_expr.span)?
            else {
                return Err(not_derived_yet(
                    a.quantity_expr.span,
                    "an approximation of a position",
                ));
            };
            Ok(Approximation {
                quantity,
                value: l.model_expr(&a.value)?,
                label: m.source.text()[a.span.start..a.span.end].trim().to_string(),
            })
        })
        .collect::<Lowered<Vec<_>>>()?;
    let checks = m
        .checks
        .iter()
        .map(|c| l.check(c))
        .collect::<Lowered<Vec<_>>>()?;
    Ok(Model {
        title: m.title.clone().unwrap_or_default(),
        coordinates: m.coordinates.iter().map(declared).collect(),
        parameters: m.parameters.iter().map(declared).collect(),
        unknowns: m.unknowns.iter().map(declared).collect(),
        points,
        bodies,
        particles,
        joints,
        gravity,
        forces,
        torques,
        equations,
        approximations,
        checks,
        values: m
            .values
            .iter()
            .map(|v| {
                (
                    m.parameters[v.parameter.0].name.clone(),
                    v.value.clone().into(),
                )
            })
            .collect(),
        initial: m
            .initial
            .iter()
            .map(|v| {
                let name = &m.coordinates[v.coordinate.0].name;
                (Symbol::coord(name, v.derivative), v.value.clone().into())
            })
            .collect(),
        speeds: None,
        constraints: Vec::new(),
        dependent: m.dependent.iter().map(|d| l.dependent(d.name)).collect(),
        constrained: None,
        linearizations: m
            .linearizations
            .iter()
            .map(|n| l.nominal_motion(n))
            .collect::<Lowered<Vec<_>>>()?,
        isolations: m
            .isolations
            .iter()
            .map(|i| l.isolation(i))
            .collect::<Lowered<Vec<_>>>()?,
        method: m.method.map(|(method, _)| match method {
            lang::Method::Lagrange => Method::Lagrange,
            lang::Method::NewtonEuler => Method::NewtonEuler,
            lang::Method::Kane => Method::Kane,
        }),
        tree: lowering.tree.take().expect("built above"),
    })
}

/// The loads (which may use `omega(F)` and `v(P)`) and the speeds,
/// evaluated on the lowered model, whose points they need; the speeds
/// inverted: a
/// definition that is not linear in the rates, or speeds that do not
/// determine them, are errors at the statement.
fn resolve_kinematic_quantities(m: &lang::Model, model: &mut Model) -> Lowered<()> {
    let lowering = Lowering {
        source: m,
        tree: Some(model.tree.clone()),
    };
    let kinematic = |e: &lang::Expr| -> Lowered<Value> {
        let lowered = lowering.model_expr(e)?;
        evaluate(model, &lowered, &|q| kinematic_quantity(model, q)).ok_or_else(|| {
            Diagnostic::new(
                ErrorCode::Derivation,
                e.span,
                "this expression's derived quantities could not be evaluated",
            )
            .with_help("loads and speeds may use `omega(F)`, `v(P)`, `v(P, B)` and `r(P, Q)`")
        })
    };
    let vector = |e: &lang::Expr| -> Lowered<Vector> {
        kinematic(e)?.into_vector().ok_or_else(|| {
            Diagnostic::new(ErrorCode::TypeMismatch, e.span, "a vector is expected here")
        })
    };
    let forces = m
        .forces
        .iter()
        .map(|f| vector(&f.vector))
        .collect::<Lowered<Vec<_>>>()?;
    let torques = m
        .torques
        .iter()
        .map(|t| vector(&t.vector))
        .collect::<Lowered<Vec<_>>>()?;
    let mut definitions = Vec::new();
    for speed in &m.speeds {
        let definition = kinematic(&speed.definition)?.into_scalar().ok_or_else(|| {
            Diagnostic::new(
                ErrorCode::TypeMismatch,
                speed.definition.span,
                "a speed is a scalar",
            )
            .with_help("project a vector on an axis: `w1 = dot(omega(1), x1)`")
        })?;
        definitions.push(SpeedDefinition::chosen(&speed.name, definition));
    }
    for (force, vector) in model.forces.iter_mut().zip(forces) {
        force.vector = vector;
    }
    for (torque, vector) in model.torques.iter_mut().zip(torques) {
        torque.vector = vector;
    }
    if !definitions.is_empty() {
        let speeds = Speeds::new(model, definitions.clone()).map_err(|e| {
            let span = e
                .speed(&definitions)
                .map_or_else(|| m.speeds[0].span.to(m.speeds[m.speeds.len() - 1].span), |i| m.speeds[i].span);
            let code = match e {
                SpeedError::NotLinear(_) => ErrorCode::SpeedNotLinear,
                SpeedError::Singular(_) => ErrorCode::SpeedsSingular,
            };
            Diagnostic::new(code, span, e.to_string()).with_help(match e {
                SpeedError::NotLinear(_) => "a speed is a combination of the rates with coefficients in the coordinates and time",
                SpeedError::Singular(_) => "choose speeds from which every rate can be solved",
            })
        })?;
        model.speeds = Some(speeds);
    }
    constraints::constrain(m, &lowering, model)
}

/// What loads and speeds may use: ω(F) and v(P).
fn kinematic_quantity(model: &Model, q: &Quantity) -> Option<Value> {
    match q {
        Quantity::AngularVelocity(f) => Some(Value::Vector(model.tree.angular_velocity(*f))),
        Quantity::Velocity(p) => Some(Value::Vector(
            crate::kinematics::velocity_and_acceleration(model, *p)
                .ok()?
                .0,
        )),
        _ => None,
    }
}

impl Lowering<'_> {
    fn tree(&self) -> &FrameTree {
        self.tree.as_ref().expect("the frame tree is built first")
    }

    fn frame_tree(&self) -> Lowered<FrameTree> {
        let m = self.source;
        let names = |f: &lang::Frame| f.basis.map(|u| m.unit_vectors[u.0].name.clone());
        let referential = m
            .frames
            .iter()
            .find(|f| f.rotation.is_none())
            .ok_or_else(|| {
                Diagnostic::new(
                    ErrorCode::NoReferential,
                    Default::default(),
                    "the model declares no referential",
                )
            })?;
        let spec = FrameSpec {
            name: referential.name.clone(),
            basis: names(referential),
        };
        let rotating: Vec<&lang::Frame> =
            m.frames.iter().filter(|f| f.rotation.is_some()).collect();
        let mut rotations = Vec::new();
        for f in &rotating {
            let r = f.rotation.as_ref().expect("filtered");
            rotations.push(RotationSpec {
                name: f.name.clone(),
                basis: names(f),
                parent: m.frames[r.parent.0].name.clone(),
                angle: self.scalar(&r.angle)?,
                axis: m.unit_vectors[r.axis.0].name.clone(),
            });
        }
        FrameTree::build(spec, rotations).map_err(|errors| {
            let first = &errors[0];
            let span = first
                .rotation()
                .and_then(|i| rotating.get(i))
                .map(|f| f.span)
                .unwrap_or(referential.span);
            Diagnostic::new(ErrorCode::FrameUnreachable, span, first.to_string())
        })
    }

    fn frame(&self, id: lang::FrameId) -> FrameId {
        self.tree()
            .frame(&self.source.frames[id.0].name)
            .expect("every checked frame is in the tree")
    }

    fn unit_vector(&self, id: lang::UnitVectorId) -> UnitVector {
        self.tree()
            .unit_vector(&self.source.unit_vectors[id.0].name)
            .expect("every checked unit vector is in the tree")
    }

    fn point_name(&self, id: lang::PointId) -> String {
        self.source.points[id.0].name.clone()
    }

    fn point(&self, p: &lang::Point) -> Lowered<Point> {
        let kind = match &p.placement {
            lang::PointPlacement::FixedIn(f) => PointKind::Fixed(self.frame(*f)),
            lang::PointPlacement::Offset { base, offset } => PointKind::Offset {
                base: *base,
                offset: match offset {
                    Some(e) => self.vector(e)?,
                    None => Vector::zero(),
                },
            },
        };
        Ok(Point {
            name: p.name.clone(),
            kind,
        })
    }

    /// The rigid bodies and the particles.
    fn bodies(&self) -> Lowered<(Vec<Body>, Vec<Particle>)> {
        let mut bodies = Vec::new();
        let mut particles = Vec::new();
        for b in &self.source.bodies {
            match (b.frame, &b.inertia) {
                (Some(frame), Some(inertia)) => bodies.push(self.body(b, frame, inertia)?),
                _ => particles.push(Particle {
                    name: b.name.clone(),
                    mass: self.scalar(&b.mass)?,
                    at: b.center,
                }),
            }
        }
        Ok((bodies, particles))
    }

    fn body(&self, b: &lang::Body, frame: lang::FrameId, i: &lang::Inertia) -> Lowered<Body> {
        let mut matrix: [[Expr; 3]; 3] = Default::default();
        for (r, row) in i.matrix.iter().enumerate() {
            for (c, entry) in row.iter().enumerate() {
                matrix[r][c] = self.scalar(entry)?;
            }
        }
        Ok(Body {
            frame: self.frame(frame),
            mass: self.scalar(&b.mass)?,
            center: b.center,
            inertia: InertiaSpec {
                at: i.point,
                frame: self.frame(i.frame),
                matrix,
            },
        })
    }

    fn isolation(&self, i: &lang::Isolation) -> Lowered<Isolation> {
        let m = self.source;
        let (moment_at, axes) = match &i.kind {
            lang::IsolationKind::Moment { point, axes } => (Some(*point), axes),
            lang::IsolationKind::Resultant { axes } => (None, axes),
        };
        Ok(Isolation {
            label: m.source.text()[i.span.start..i.span.end].trim().to_string(),
            bodies: i
                .bodies
                .iter()
                .map(|b| m.bodies[b.0].name.clone())
                .collect(),
            moment_at,
            axes: axes
                .iter()
                .map(|a| self.vector(a))
                .collect::<Lowered<Vec<_>>>()?,
        })
    }

    /// A `linearize` statement: each target as a symbol, each value lowered.
    fn nominal_motion(&self, n: &lang::Linearization) -> Lowered<NominalMotion> {
        let held = n
            .nominal
            .iter()
            .map(|v| {
                let name = |c: lang::CoordinateId| &self.source.coordinates[c.0].name;
                let target = match v.target {
                    lang::NominalTarget::Coordinate(c) => Symbol::coord(name(c), 0),
                    lang::NominalTarget::Rate(c) => Symbol::coord(name(c), 1),
                    lang::NominalTarget::Speed(u) => {
                        Symbol::coord(&self.source.speeds[u.0].name, 0)
                    }
                };
                Ok((target, self.scalar(&v.value)?))
            })
            .collect::<Lowered<Vec<_>>>()?;
        Ok(NominalMotion {
            label: n.text.trim().to_string(),
            line: self.source.source.line_column(n.span.start).line,
            held,
        })
    }

    /// A joint; a slider without `at` acts at the mass center of the body
    /// it moves.
    fn joint(&self, j: &lang::Joint) -> Lowered<Joint> {
        let kind = match &j.kind {
            lang::JointKind::Spherical => JointKind::Spherical,
            lang::JointKind::Revolute { axis } => JointKind::Revolute(self.vector(axis)?),
            lang::JointKind::Prismatic { axis } => JointKind::Prismatic(self.vector(axis)?),
            lang::JointKind::Fixed => JointKind::Fixed,
        };
        let at = match j.point {
            Some(p) => p,
            None => self
                .source
                .bodies
                .iter()
                .find(|b| b.frame == Some(j.to))
                .map(|b| b.center)
                .ok_or_else(|| {
                    Diagnostic::new(
                        ErrorCode::Derivation,
                        j.span,
                        "a prismatic joint without `at` acts at the mass center of the body it moves, and this frame carries no body",
                    )
                    .with_help("give the joint's point: `at P`")
                })?,
        };
        let optional = |v: &Option<lang::Expr>| match v {
            Some(e) => self.vector(e),
            None => Ok(Vector::zero()),
        };
        Ok(Joint {
            kind,
            at,
            from: self.frame(j.from),
            on: self.frame(j.to),
            reaction: optional(&j.reaction)?,
            moment: optional(&j.moment)?,
        })
    }

    fn axis(&self, e: &lang::Expr) -> Lowered<UnitVector> {
        match &e.node {
            lang::Node::UnitVector(u) => Ok(self.unit_vector(*u)),
            _ => Err(Diagnostic::new(
                ErrorCode::TypeMismatch,
                e.span,
                "a projection axis must be a unit vector",
            )),
        }
    }

    /// A derived quantity: `v(P, B)` is `v(P)` for a point P fixed in B;
    /// `r(P, Q)` is a plain vector.
    fn quantity(&self, d: &lang::Derived, span: Span) -> Lowered<ModelExpr> {
        use lang::Derived as D;
        Ok(ModelExpr::Quantity(match d {
            D::AngularVelocity(f) => Quantity::AngularVelocity(self.frame(*f)),
            D::AngularAcceleration(f) => Quantity::AngularAcceleration(self.frame(*f)),
            D::Velocity(p, None) => Quantity::Velocity(*p),
            D::Velocity(p, Some(b)) => return self.material_velocity(*p, *b, span),
            D::Acceleration(p) => Quantity::Acceleration(*p),
            D::Position(p, q) => {
                return Ok(ModelExpr::Vector(self.relative_position(*p, *q, span)?))
            }
            D::AngularMomentum(p, set) => Quantity::AngularMomentum(*p, self.body_set(set)),
            D::DynamicMoment(p, set) => Quantity::DynamicMoment(*p, self.body_set(set)),
            D::LinearMomentum(set) => Quantity::Momentum(self.body_set(set)),
            D::KineticEnergy(set) => Quantity::KineticEnergy(self.body_set(set)),
            D::PotentialEnergy(set) => Quantity::PotentialEnergy(self.body_set(set)),
        }))
    }

    fn body_set(&self, set: &lang::BodySet) -> BodySet {
        match set {
            lang::BodySet::All => BodySet::All,
            lang::BodySet::Some(ids) => BodySet::Named(
                ids.iter()
                    .map(|b| self.source.bodies[b.0].name.clone())
                    .collect(),
            ),
        }
    }

    /// `v(P, B)`, the velocity of B's material point at P: `v(P)` when P
    /// is fixed in B, else v(G) + ω(B) × GP (P moving in B, as a rolling
    /// contact does).
    fn material_velocity(
        &self,
        p: lang::PointId,
        b: lang::BodyId,
        span: Span,
    ) -> Lowered<ModelExpr> {
        let body = &self.source.bodies[b.0];
        let Some(frame) = body.frame else {
            if p == body.center {
                return Ok(ModelExpr::Quantity(Quantity::Velocity(p)));
            }
            return Err(Diagnostic::new(
                ErrorCode::Derivation,
                span,
                format!(
                    "particle `{}` has no material point at `{}`",
                    body.name,
                    self.point_name(p)
                ),
            )
            .with_help("a particle is one point: write `v(P)` of its own point"));
        };
        let r = self.relative_position(p, body.center, span)?;
        let tree = self.tree();
        if tree
            .derivative_relative_to(&r, self.frame(frame))
            .is_zero(tree)
        {
            return Ok(ModelExpr::Quantity(Quantity::Velocity(p)));
        }
        let center = ModelExpr::Quantity(Quantity::Velocity(body.center));
        let omega = ModelExpr::Quantity(Quantity::AngularVelocity(self.frame(frame)));
        let carried = ModelExpr::Cross(Box::new(omega), Box::new(ModelExpr::Vector(r)));
        Ok(ModelExpr::Add(Box::new(center), Box::new(carried)))
    }

    /// The point `point` is placed from (through offsets), and its position
    /// from it.
    fn position_from_root(&self, point: lang::PointId) -> Lowered<(lang::PointId, Vector)> {
        let mut offset = Vector::zero();
        let mut current = point;
        // The checker orders every point after its base: the walk ends.
        for _ in 0..=self.source.points.len() {
            match &self.source.points[current.0].placement {
                lang::PointPlacement::FixedIn(_) => return Ok((current, offset)),
                lang::PointPlacement::Offset { base, offset: o } => {
                    if let Some(o) = o {
                        offset = self.vector(o)?.add(&offset);
                    }
                    current = *base;
                }
            }
        }
        Err(Diagnostic::new(
            ErrorCode::PointCycle,
            self.source.points[point.0].span,
            "points are placed from each other in a loop",
        ))
    }

    /// `r(P, Q)`: the vector from `from` to `to`.
    fn relative_position(
        &self,
        to: lang::PointId,
        from: lang::PointId,
        span: Span,
    ) -> Lowered<Vector> {
        let (root_to, a) = self.position_from_root(to)?;
        let (root_from, b) = self.position_from_root(from)?;
        if root_to != root_from {
            return Err(Diagnostic::new(
                ErrorCode::Derivation,
                span,
                format!(
                    "`{}` and `{}` are not placed from a common point: their relative position is not known",
                    self.point_name(to),
                    self.point_name(from)
                ),
            )
            .with_help("place both points from one point, e.g. `point P = O + ...`"));
        }
        Ok(a.sub(&b))
    }

    fn check(&self, c: &lang::Check) -> Lowered<Check> {
        let kind = match &c.kind {
            lang::CheckKind::Quantity { left, right } => {
                CheckKind::Quantity(self.model_expr(left)?, self.model_expr(right)?)
            }
            lang::CheckKind::Equation { left, right } => {
                CheckKind::Equation(self.model_expr(left)?, self.model_expr(right)?)
            }
            lang::CheckKind::Integral { integral } => {
                CheckKind::Integral(self.model_expr(integral)?)
            }
            lang::CheckKind::Malformed { reason } => CheckKind::Malformed(reason.clone()),
        };
        Ok(Check {
            kind,
            label: c.text.clone(),
            line: self.source.source.line_column(c.span.start).line,
        })
    }

    fn scalar(&self, e: &lang::Expr) -> Lowered<Expr> {
        match self.model_expr(e)? {
            ModelExpr::Scalar(s) => Ok(s),
            _ => Err(Diagnostic::new(
                ErrorCode::TypeMismatch,
                e.span,
                "a scalar is expected here",
            )),
        }
    }

    /// A force or a torque: a vector, or, when it uses a derived quantity
    /// other than `r`, not derived yet.
    fn vector(&self, e: &lang::Expr) -> Lowered<Vector> {
        match self.model_expr(e)? {
            ModelExpr::Vector(v) => Ok(v),
            ModelExpr::Scalar(s) if s.is_zero() => Ok(Vector::zero()),
            _ => Err(Diagnostic::new(
                ErrorCode::TypeMismatch,
                e.span,
                "a vector is expected here",
            )),
        }
    }

    /// Lowers an expression, folding everything that is a plain scalar or
    /// vector and keeping derived quantities as a tree.
    fn model_expr(&self, e: &lang::Expr) -> Lowered<ModelExpr> {
        use lang::Node as N;
        let m = self.source;
        let zero_division = || {
            Diagnostic::new(
                ErrorCode::DivisionByZero,
                e.span,
                "this divides by an expression that is zero",
            )
        };
        Ok(match &e.node {
            N::Number(r) if e.kind == lang::ValueKind::Vector && r == &Default::default() => {
                ModelExpr::Vector(Vector::zero())
            }
            N::Number(r) => ModelExpr::Scalar(Expr::rational(r.clone().into())),
            N::Coordinate { id, derivative } => {
                ModelExpr::Scalar(Expr::coord(&m.coordinates[id.0].name, *derivative))
            }
            N::InitialValue { id, derivative } => ModelExpr::Scalar(Expr::symbol(Symbol::initial(
                &m.coordinates[id.0].name,
                *derivative,
            ))),
            N::Speed { id, derivative } => {
                ModelExpr::Scalar(Expr::coord(&m.speeds[id.0].name, *derivative))
            }
            N::Parameter(id) => ModelExpr::Scalar(Expr::param(&m.parameters[id.0].name)),
            N::Unknown(id) => ModelExpr::Scalar(Expr::unknown(&m.unknowns[id.0].name)),
            N::UnitVector(id) => ModelExpr::Vector(Vector::unit(self.unit_vector(*id))),
            N::Time => ModelExpr::Scalar(Expr::symbol(Symbol::Time)),
            N::Pi => ModelExpr::Scalar(Expr::symbol(Symbol::Pi)),
            N::Negate(x) => negate(self.model_expr(x)?),
            N::Sum(terms) => {
                let mut acc: Option<ModelExpr> = None;
                for (minus, t) in terms {
                    let t = self.model_expr(t)?;
                    let t = if *minus { negate(t) } else { t };
                    acc = Some(match acc {
                        None => t,
                        Some(a) => combine(a, t, Op::Add).ok_or_else(zero_division)?,
                    });
                }
                acc.unwrap_or(ModelExpr::Scalar(Expr::zero()))
            }
            N::Product(factors) => {
                let mut acc: Option<ModelExpr> = None;
                for (divides, f) in factors {
                    let f = self.model_expr(f)?;
                    let op = if *divides { Op::Div } else { Op::Mul };
                    acc = Some(match acc {
                        None if *divides => combine(ModelExpr::Scalar(Expr::one()), f, op)
                            .ok_or_else(zero_division)?,
                        None => f,
                        Some(a) => combine(a, f, op).ok_or_else(zero_division)?,
                    });
                }
                acc.unwrap_or(ModelExpr::Scalar(Expr::one()))
            }
            N::Power(base, exponent) => {
                let exponent = Rational::from(exponent.clone());
                match self.model_expr(base)? {
                    ModelExpr::Scalar(b) => {
                        ModelExpr::Scalar(b.pow(&exponent).ok_or_else(zero_division)?)
                    }
                    other => ModelExpr::Pow(Box::new(other), exponent),
                }
            }
            N::Function(f, args) => self.function(*f, args, e)?,
            N::Derived(d) => self.quantity(d, e.span)?,
        })
    }

    fn function(
        &self,
        f: lang::Function,
        args: &[lang::Expr],
        e: &lang::Expr,
    ) -> Lowered<ModelExpr> {
        use lang::Function as F;
        let arg = |i: usize| self.model_expr(&args[i]);
        let tree = self.tree();
        Ok(match f {
            F::Sin | F::Cos | F::Tan | F::Sqrt => {
                let function = match f {
                    F::Sin => Function::Sin,
                    F::Cos => Function::Cos,
                    F::Tan => Function::Tan,
                    _ => Function::Sqrt,
                };
                match arg(0)? {
                    ModelExpr::Scalar(x) => ModelExpr::Scalar(match function {
                        Function::Sin => x.sin(),
                        Function::Cos => x.cos(),
                        Function::Tan => x.tan().ok_or_else(|| {
                            Diagnostic::new(
                                ErrorCode::DivisionByZero,
                                e.span,
                                "tan of an angle whose cosine is zero",
                            )
                        })?,
                        Function::Sqrt => x.sqrt(),
                    }),
                    other => ModelExpr::Function(function, Box::new(other)),
                }
            }
            F::Dot => match (arg(0)?, arg(1)?) {
                (ModelExpr::Vector(a), ModelExpr::Vector(b)) => ModelExpr::Scalar(tree.dot(&a, &b)),
                (a, b) => ModelExpr::Dot(Box::new(a), Box::new(b)),
            },
            F::Cross => match (arg(0)?, arg(1)?) {
                (ModelExpr::Vector(a), ModelExpr::Vector(b)) => {
                    ModelExpr::Vector(tree.cross(&a, &b))
                }
                (a, b) => ModelExpr::Cross(Box::new(a), Box::new(b)),
            },
        })
    }
}

#[derive(Clone, Copy)]
enum Op {
    Add,
    Mul,
    Div,
}

fn negate(x: ModelExpr) -> ModelExpr {
    match x {
        ModelExpr::Scalar(s) => ModelExpr::Scalar(s.neg()),
        ModelExpr::Vector(v) => ModelExpr::Vector(v.neg()),
        other => ModelExpr::Neg(Box::new(other)),
    }
}

/// Folds two lowered operands; `None` for a division by zero.
fn combine(a: ModelExpr, b: ModelExpr, op: Op) -> Option<ModelExpr> {
    use ModelExpr::{Scalar as S, Vector as V};
    Some(match (op, a, b) {
        (Op::Add, S(x), S(y)) => S(x.add(&y)),
        (Op::Add, V(x), V(y)) => V(x.add(&y)),
        (Op::Add, V(x), S(y)) | (Op::Add, S(y), V(x)) if y.is_zero() => V(x),
        (Op::Mul, S(x), S(y)) => S(x.mul(&y)),
        (Op::Mul, S(x), V(v)) | (Op::Mul, V(v), S(x)) => V(v.scale(&x)),
        (Op::Div, S(x), S(y)) => S(x.div(&y)?),
        (Op::Div, V(v), S(y)) => V(v.scale(&y.recip()?)),
        (Op::Add, a, b) => ModelExpr::Add(Box::new(a), Box::new(b)),
        (Op::Mul, a, b) => ModelExpr::Mul(Box::new(a), Box::new(b)),
        (Op::Div, a, b) => ModelExpr::Div(Box::new(a), Box::new(b)),
    })
}
