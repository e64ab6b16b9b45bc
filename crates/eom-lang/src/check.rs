//! The check step: from a syntax tree to a resolved, typed [`Model`].
//!
//! Statement order is free, so the check works in passes: declarations and
//! units, the frame tree, every name in text order, the points in dependency
//! order, then each statement's expressions against their slots. Every error
//! found is reported, not only the first; a model is returned only when there
//! is none.

use std::collections::HashMap;

use num_rational::BigRational;
use num_traits::Zero;

use crate::diagnostic::{closest_name, Diagnostic, Diagnostics, ErrorCode};
use crate::expressions::{set_kind, ExprChecker, Slot, Ty};
use crate::model::*;
use crate::rotations::{build_frame_tree, FrameSpec};
use crate::scope::{Scope, SymbolKind};
use crate::source::Span;
use crate::syntax::{
    self, Assignment, BodyItemKind, Declaration, Ident, InertiaMatrix, Placement, Position,
    Statement, StatementKind, SyntaxTree,
};
use crate::units::{Dimension, UNIT_NAMES};

/// Checks a parsed model: names, types, units, rotations, body data.
pub fn check(tree: &SyntaxTree) -> Result<Model, Diagnostics> {
    let mut errors = Vec::new();
    let model = Checker {
        tree,
        errors: &mut errors,
    }
    .run();
    match model {
        Some(model) if errors.is_empty() => Ok(model),
        _ => {
            if errors.is_empty() {
                // Every failing path reports; this guards the invariant.
                errors.push(Diagnostic::new(
                    ErrorCode::Syntax,
                    Span::at(0),
                    "the model could not be checked",
                ));
            }
            Err(Diagnostics::new(&tree.source, errors))
        }
    }
}

struct Checker<'t, 'e> {
    tree: &'t SyntaxTree,
    errors: &'e mut Vec<Diagnostic>,
}

/// A point as declared, before its id is known.
struct PointDecl<'t> {
    name: &'t Ident,
    placement: PointSource<'t>,
}

enum PointSource<'t> {
    Fixed(&'t Ident),
    Offset(&'t Position),
}

fn dimension_slot(what: &str, kind: ValueKind, dimension: Dimension) -> Slot<'_> {
    Slot {
        what,
        kind,
        dimension: Some(dimension),
    }
}

impl<'t> Checker<'t, '_> {
    fn of<F, T>(&self, pick: F) -> Vec<(&'t Statement, T)>
    where
        F: Fn(&'t StatementKind) -> Option<T>,
    {
        self.tree
            .statements
            .iter()
            .filter_map(|s| pick(&s.kind).map(|t| (s, t)))
            .collect()
    }

    fn once<T>(&mut self, found: &[(&Statement, T)], what: &str) {
        for (statement, _) in found.iter().skip(1) {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::DuplicateStatement,
                    statement.span,
                    format!("`{what}` is given twice"),
                )
                .with_label("given again here")
                .with_related(found[0].0.span, "first given here")
                .with_help(format!("a model has at most one `{what}` statement")),
            );
        }
    }

    fn run(&mut self) -> Option<Model> {
        let referentials = self.of(|k| match k {
            StatementKind::Referential { name, basis } => Some((name, basis)),
            _ => None,
        });
        let Some(&(_, (reference_name, reference_basis))) = referentials.first() else {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::NoReferential,
                    Span::at(0),
                    "the model has no referential",
                )
                .with_label("expected a referential")
                .with_help("declare the fixed frame first, e.g. `referential 0 (x0, y0, z0)`"),
            );
            return None;
        };
        for (statement, _) in referentials.iter().skip(1) {
            self.errors.push(
                Diagnostic::new(ErrorCode::SecondReferential, statement.span, "the model declares a second referential")
                    .with_label("second referential")
                    .with_related(referentials[0].0.span, "the first")
                    .with_help("a model has exactly one referential; declare other frames with `frame ... = rotate ...`"),
            );
        }
        let titles = self.of(|k| match k {
            StatementKind::Model { title, .. } => Some(title.clone()),
            _ => None,
        });
        self.once(&titles, "model");

        // Declarations and their units.
        let declared =
            |pick: fn(&StatementKind) -> Option<&Vec<Declaration>>| -> Vec<&'t Declaration> {
                self.tree
                    .statements
                    .iter()
                    .filter_map(|s| pick(&s.kind))
                    .flatten()
                    .collect()
            };
        let coordinate_decls = declared(|k| match k {
            StatementKind::Coordinates(d) => Some(d),
            _ => None,
        });
        let parameter_decls = declared(|k| match k {
            StatementKind::Parameters(d) => Some(d),
            _ => None,
        });
        let unknown_decls = declared(|k| match k {
            StatementKind::Unknowns(d) => Some(d),
            _ => None,
        });
        let first_unit = coordinate_decls
            .iter()
            .chain(&parameter_decls)
            .chain(&unknown_decls)
            .filter_map(|d| d.unit.as_ref().map(|u| (d, u.span)))
            .min_by_key(|(_, span)| span.start);
        let units_given = first_unit.is_some();
        let coordinates = self.symbols(&coordinate_decls, units_given, None);
        let parameters = self.symbols(
            &parameter_decls,
            units_given,
            first_unit.map(|(d, s)| (&d.name, s)),
        );
        let unknowns = self.symbols(
            &unknown_decls,
            units_given,
            first_unit.map(|(d, s)| (&d.name, s)),
        );

        // Frames.
        let frame_statements = self.of(|k| match k {
            StatementKind::Frame {
                name,
                basis,
                parent,
                angle,
                axis,
            } => Some(FrameSpec {
                name,
                basis,
                parent,
                angle,
                axis,
            }),
            _ => None,
        });
        let specs: Vec<FrameSpec<'t>> = frame_statements.iter().map(|(_, s)| *s).collect();
        let (frame_tree, frame_errors) =
            build_frame_tree((reference_name, reference_basis), &specs);
        self.errors.extend(frame_errors);

        let mut scope = Scope {
            symbols: HashMap::new(),
            silent: Default::default(),
            tree: frame_tree,
            coordinates,
            parameters,
            unknowns,
            units_given,
            body_frame: None,
        };
        for spec in &specs {
            if scope.tree.frame(&spec.name.text).is_none() {
                scope
                    .silent
                    .extend(spec.basis.iter().map(|b| b.text.clone()));
            }
        }

        // Bodies (before points: the first body's center is a point).
        let bodies = self.of(|k| match k {
            StatementKind::Body { frame, items } => Some((frame, items)),
            _ => None,
        });
        for (statement, (frame, _)) in bodies.iter().skip(1) {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::SecondBody,
                    Span::new(statement.span.start, frame.span.end),
                    "a second body: version 1 derives one body per model",
                )
                .with_label("second body")
                .with_related(
                    Span::new(bodies[0].0.span.start, bodies[0].1 .0.span.end),
                    "the body of this model",
                )
                .with_help(
                    "model one body per file; parts rigidly attached to each other form one body",
                ),
            );
        }

        // Points, in dependency order.
        let mut point_decls: Vec<PointDecl<'t>> = Vec::new();
        for statement in &self.tree.statements {
            if let StatementKind::Point { name, placement } = &statement.kind {
                point_decls.push(PointDecl {
                    name,
                    placement: match placement {
                        Placement::FixedIn(frame) => PointSource::Fixed(frame),
                        Placement::Offset(position) => PointSource::Offset(position),
                    },
                });
            }
        }
        if let Some((_, (_, items))) = bodies.first() {
            for item in items.iter() {
                if let BodyItemKind::Center { name, position } = &item.kind {
                    point_decls.push(PointDecl {
                        name,
                        placement: PointSource::Offset(position),
                    });
                }
            }
        }
        // Text order, so that the first declaration of a name is the one kept.
        point_decls.sort_by_key(|d| d.name.span.start);
        let point_order = self.order_points(&point_decls);

        // Every name, in text order.
        let mut names: Vec<(&Ident, SymbolKind)> = Vec::new();
        for (i, d) in coordinate_decls.iter().enumerate() {
            names.push((&d.name, SymbolKind::Coordinate(CoordinateId(i))));
        }
        for (i, d) in parameter_decls.iter().enumerate() {
            names.push((&d.name, SymbolKind::Parameter(ParameterId(i))));
        }
        for (i, d) in unknown_decls.iter().enumerate() {
            names.push((&d.name, SymbolKind::Unknown(UnknownId(i))));
        }
        let unit_vector_names: Vec<Ident> = scope
            .tree
            .unit_vectors
            .iter()
            .map(|u| Ident {
                text: u.name.clone(),
                span: u.span,
            })
            .collect();
        for (i, name) in unit_vector_names.iter().enumerate() {
            names.push((name, SymbolKind::UnitVector(UnitVectorId(i))));
        }
        for (id, &decl) in point_order.iter().enumerate() {
            names.push((point_decls[decl].name, SymbolKind::Point(PointId(id))));
        }
        // Later declarations of a point name are entered too, to be reported.
        for (i, decl) in point_decls.iter().enumerate() {
            if !point_order.contains(&i)
                && point_decls[..i]
                    .iter()
                    .any(|d| d.name.text == decl.name.text)
            {
                names.push((decl.name, SymbolKind::Point(PointId(usize::MAX))));
            }
        }
        for statement in &self.tree.statements {
            match &statement.kind {
                StatementKind::Force { name, .. } => names.push((name, SymbolKind::Force)),
                StatementKind::Torque { name, .. } => names.push((name, SymbolKind::Torque)),
                _ => {}
            }
        }
        names.sort_by_key(|(name, _)| name.span.start);
        for (name, kind) in names {
            if let Err(error) = scope.declare(name, kind) {
                self.errors.push(error);
            }
        }

        let body_frame = match bodies.first() {
            None => {
                self.errors.push(
                    Diagnostic::new(ErrorCode::NoBody, reference_name.span, "the model has no body")
                        .with_label("a referential, but no body")
                        .with_help("describe the moving body with `body FRAME { mass ..., center ..., inertia ... }`"),
                );
                None
            }
            Some((_, (frame, _))) => match scope.frame(frame) {
                Ok(id) if id == Model::REFERENTIAL => {
                    self.errors.push(
                        Diagnostic::new(
                            ErrorCode::BodyOnReferential,
                            frame.span,
                            "a body cannot be attached to the referential",
                        )
                        .with_label("the fixed frame")
                        .with_help("attach the body to the last frame of its rotations"),
                    );
                    None
                }
                Ok(id) => Some(id),
                Err(error) => {
                    self.errors.extend(error);
                    None
                }
            },
        };
        scope.body_frame = body_frame;

        let mut resolver = Resolver {
            checker: ExprChecker {
                scope: &scope,
                errors: self.errors,
                allow_derived: false,
            },
        };
        let frames = resolver.frames(&specs);
        let points = resolver.points(&point_decls, &point_order);
        let body = bodies.first().and_then(|(statement, (frame, items))| {
            resolver.body(
                statement,
                frame,
                items,
                body_frame?,
                &point_decls,
                &point_order,
            )
        });
        let mut joints = Vec::new();
        let mut gravities = Vec::new();
        let mut forces = Vec::new();
        let mut torques = Vec::new();
        let mut projections = Vec::new();
        let mut approximations = Vec::new();
        let mut checks = Vec::new();
        let mut values = Vec::new();
        let mut initial = Vec::new();
        let mut value_names: HashMap<(String, u32), Span> = HashMap::new();
        let mut initial_names: HashMap<(String, u32), Span> = HashMap::new();
        for statement in &self.tree.statements {
            resolver.checker.allow_derived = false;
            match &statement.kind {
                StatementKind::Joint { .. } => joints.extend(resolver.joint(statement)),
                StatementKind::Gravity { .. } => {
                    gravities.push((statement, resolver.gravity(statement)))
                }
                StatementKind::Force { .. } => forces.extend(resolver.force(statement)),
                StatementKind::Torque { .. } => torques.extend(resolver.torque(statement)),
                StatementKind::Equations { .. } => {
                    projections.push((statement, resolver.projections(statement)))
                }
                StatementKind::Approximate { .. } => {
                    approximations.extend(resolver.approximation(statement))
                }
                StatementKind::Check { .. }
                | StatementKind::CheckEquation { .. }
                | StatementKind::CheckIntegral { .. } => {
                    checks.extend(resolver.check(statement, self.tree.source.slice(statement.span)))
                }
                StatementKind::Values(assignments) => {
                    for a in assignments {
                        values.extend(resolver.value(a, &mut value_names));
                    }
                }
                StatementKind::Initial(assignments) => {
                    for a in assignments {
                        initial.extend(resolver.initial(a, &mut initial_names));
                    }
                }
                _ => {}
            }
        }
        self.once(&gravities, "gravity");
        self.once(&projections, "equations");
        if !self.errors.is_empty() {
            return None;
        }
        let Scope {
            tree,
            coordinates,
            parameters,
            unknowns,
            ..
        } = scope;
        Some(Model {
            source: self.tree.source.clone(),
            title: titles.first().map(|(_, t)| t.clone()),
            units_given,
            frames: frames?,
            unit_vectors: tree.unit_vectors,
            coordinates,
            parameters,
            unknowns,
            points: points?,
            body: body?,
            joints,
            gravity: gravities.into_iter().next().and_then(|(_, g)| g),
            forces,
            torques,
            equations: projections.into_iter().next().and_then(|(_, p)| p),
            approximations,
            checks,
            values,
            initial,
        })
    }

    /// Symbols with their dimensions; reports unknown units and, when the
    /// model gives units, declarations without one (coordinates excepted:
    /// without a unit they are angles).
    fn symbols(
        &mut self,
        decls: &[&Declaration],
        units_given: bool,
        first_unit: Option<(&Ident, Span)>,
    ) -> Vec<Symbol> {
        let mut symbols = Vec::new();
        for decl in decls {
            let dimension = match &decl.unit {
                Some(unit) => {
                    // An unknown unit leaves the dimension open: one report, no cascade.
                    let mut dimension = Some(Dimension::dimensionless());
                    for factor in &unit.factors {
                        match Dimension::of_unit(&factor.name.text) {
                            Some(d) => {
                                dimension = dimension.map(|dim| dim.times(&d.pow(&factor.exponent)))
                            }
                            None => {
                                let help = match closest_name(&factor.name.text, UNIT_NAMES.iter().copied()) {
                                    Some(n) => format!("did you mean `{n}`? Units are products of powers of kg, m, s, N and rad"),
                                    None => "units are products of powers of kg, m, s, N and rad".to_string(),
                                };
                                self.errors.push(
                                    Diagnostic::new(
                                        ErrorCode::UnknownUnit,
                                        factor.name.span,
                                        format!("unknown unit `{}`", factor.name.text),
                                    )
                                    .with_label("not a unit")
                                    .with_help(help),
                                );
                                dimension = None;
                            }
                        }
                    }
                    dimension
                }
                None if units_given && first_unit.is_some() => {
                    if let Some((first, span)) = first_unit {
                        self.errors.push(
                            Diagnostic::new(
                                ErrorCode::UnitsMissing,
                                decl.name.span,
                                format!("`{}` has no unit, but other declarations have one", decl.name.text),
                            )
                            .with_label("no unit")
                            .with_related(span, format!("`{}` has a unit", first.text))
                            .with_help(format!(
                                "units are all or none: write `{} [UNIT]` (`[1]` for a pure number)",
                                decl.name.text
                            )),
                        );
                    }
                    None
                }
                None if units_given => Some(Dimension::dimensionless()),
                None => None,
            };
            symbols.push(Symbol {
                name: decl.name.text.clone(),
                span: decl.name.span,
                dimension,
            });
        }
        symbols
    }

    /// Orders points so that each comes after its base; reports loops.
    fn order_points(&mut self, decls: &[PointDecl<'_>]) -> Vec<usize> {
        let mut first: HashMap<&str, usize> = HashMap::new();
        for (i, d) in decls.iter().enumerate() {
            first.entry(d.name.text.as_str()).or_insert(i);
        }
        let base = |i: usize| match &decls[i].placement {
            PointSource::Offset(position) => first.get(position.base.text.as_str()).copied(),
            PointSource::Fixed(_) => None,
        };
        #[derive(Clone, Copy, PartialEq)]
        enum State {
            New,
            Active,
            Done,
        }
        let mut state = vec![State::New; decls.len()];
        let mut order = Vec::new();
        for start in 0..decls.len() {
            if first.get(decls[start].name.text.as_str()) != Some(&start)
                || state[start] != State::New
            {
                continue;
            }
            // Walk down to a placed point, then place the walk in reverse.
            let mut path = vec![start];
            state[start] = State::Active;
            while let Some(next) = path.last().and_then(|&p| base(p)) {
                match state[next] {
                    State::Done => break,
                    State::New => {
                        state[next] = State::Active;
                        path.push(next);
                    }
                    State::Active => {
                        let position = path.iter().position(|&p| p == next).unwrap_or(0);
                        let members: Vec<&str> = path[position..]
                            .iter()
                            .map(|&p| decls[p].name.text.as_str())
                            .collect();
                        let PointSource::Offset(placement) = &decls[next].placement else {
                            break;
                        };
                        self.errors.push(
                            Diagnostic::new(
                                ErrorCode::PointCycle,
                                decls[next].name.span,
                                format!(
                                    "points are measured from each other in a loop: {} → {}",
                                    members.join(" → "),
                                    members[0]
                                ),
                            )
                            .with_label("placed, through the loop, from itself")
                            .with_related(placement.base.span, "measured from here")
                            .with_help("place one of them with `point NAME fixed in FRAME`"),
                        );
                        for &member in &path[position..] {
                            state[member] = State::Done;
                        }
                        path.truncate(position);
                        break;
                    }
                }
            }
            for &p in path.iter().rev() {
                state[p] = State::Done;
                order.push(p);
            }
        }
        order
    }
}

/// Resolves each statement's names and expressions against the scope.
struct Resolver<'s> {
    checker: ExprChecker<'s>,
}

impl Resolver<'_> {
    fn errors(&mut self) -> &mut Vec<Diagnostic> {
        self.checker.errors
    }

    fn frames(&mut self, specs: &[FrameSpec<'_>]) -> Option<Vec<Frame>> {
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

    fn points(&mut self, decls: &[PointDecl<'_>], order: &[usize]) -> Option<Vec<Point>> {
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

    fn position(&mut self, position: &Position) -> Option<PointPlacement> {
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

    fn point(&mut self, name: &Ident) -> Option<PointId> {
        let point = self.checker.scope.point(name);
        self.checker.report(point)
    }

    fn frame(&mut self, name: &Ident) -> Option<FrameId> {
        let frame = self.checker.scope.frame(name);
        self.checker.report(frame)
    }

    fn body(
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
            frame,
            span: header,
            mass: mass??,
            center: center??,
            inertia: inertia??,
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

    fn joint(&mut self, statement: &Statement) -> Option<Joint> {
        let StatementKind::Joint {
            point,
            from,
            to,
            reaction,
        } = &statement.kind
        else {
            return None;
        };
        let point = self.point(point);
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
        let slot = dimension_slot("the reaction", ValueKind::Vector, Dimension::force());
        let reaction = self.checker.slot(reaction, &slot);
        Some(Joint {
            kind: JointKind::Spherical,
            point: point?,
            from: from_id?,
            to: to_id?,
            reaction: reaction?,
            span: statement.span,
        })
    }

    fn gravity(&mut self, statement: &Statement) -> Option<Gravity> {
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

    fn force(&mut self, statement: &Statement) -> Option<Force> {
        let StatementKind::Force {
            name,
            point,
            vector,
        } = &statement.kind
        else {
            return None;
        };
        let point = self.point(point);
        let vector = self.checker.slot(
            vector,
            &dimension_slot("a force", ValueKind::Vector, Dimension::force()),
        );
        Some(Force {
            name: name.text.clone(),
            point: point?,
            vector: vector?,
            span: statement.span,
        })
    }

    fn torque(&mut self, statement: &Statement) -> Option<Torque> {
        let StatementKind::Torque {
            name,
            frame,
            vector,
        } = &statement.kind
        else {
            return None;
        };
        let frame_id = self.frame(frame);
        if let (Some(id), Some(body)) = (frame_id, self.checker.scope.body_frame) {
            if id != body {
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        frame.span,
                        format!("frame `{}` carries no body", frame.text),
                    )
                    .with_label("not the body's frame")
                    .with_help("a torque acts on the body: name the frame of `body FRAME { ... }`"),
                );
                return None;
            }
        }
        let vector = self.checker.slot(
            vector,
            &dimension_slot("a torque", ValueKind::Vector, Dimension::torque()),
        );
        Some(Torque {
            name: name.text.clone(),
            frame: frame_id?,
            vector: vector?,
            span: statement.span,
        })
    }

    fn projections(&mut self, statement: &Statement) -> Option<Projections> {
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

    fn approximation(&mut self, statement: &Statement) -> Option<Approximation> {
        let StatementKind::Approximate { quantity, value } = &statement.kind else {
            return None;
        };
        self.checker.allow_derived = true;
        let quantity_typed = self.checker.expr(quantity)?;
        let Node::Derived(derived) = quantity_typed.expr.node else {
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
            quantity: derived,
            quantity_expr: quantity_typed.expr,
            value,
            span: statement.span,
        })
    }

    fn check(&mut self, statement: &Statement, text: &str) -> Option<Check> {
        self.checker.allow_derived = true;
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

    fn value(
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

    fn initial(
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
                args: x,
            },
            K::Call {
                function: g,
                args: y,
            },
        ) => {
            f.text == g.text
                && x.len() == y.len()
                && x.iter().zip(y).all(|(e, d)| same_expression(e, d))
        }
        (K::Negate(x), K::Negate(y)) => same_expression(x, y),
        (K::Sum(x), K::Sum(y)) | (K::Product(x), K::Product(y)) => same_list(x, y),
        (K::Power(x, e), K::Power(y, d)) => same_expression(x, y) && same_expression(e, d),
        _ => false,
    }
}
