//! The check step: from a syntax tree to a resolved, typed [`Model`].
//!
//! Statement order is free, so the check works in passes: declarations and
//! units, the frame tree, every name in text order, the points in dependency
//! order, then each statement's expressions against their slots (in
//! [`crate::resolve`] and [`crate::body`]). Every error found is reported, not
//! only the first; a model is returned only when there is none.

use std::collections::{HashMap, HashSet};

use crate::diagnostic::{closest_name, Diagnostic, Diagnostics, ErrorCode};
use crate::expressions::{Derivable, ExprChecker};
use crate::model::*;
use crate::resolve::{PointDecl, PointSource, Resolver};
use crate::rotations::{build_frame_tree, FrameSpec};
use crate::scope::{Scope, SymbolKind};
use crate::source::Span;
use crate::syntax::{
    BodyItem, BodyItemKind, Declaration, Ident, Placement, SpeedDefinition, Statement,
    StatementKind, SyntaxTree,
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

/// A `body` or `particle` statement.
enum BodyStatement<'t> {
    /// `body FRAME { ... }`.
    Rigid(&'t Ident, &'t Vec<BodyItem>),
    /// `particle NAME ...`.
    Particle(&'t Ident),
}

struct Checker<'t, 'e> {
    tree: &'t SyntaxTree,
    errors: &'e mut Vec<Diagnostic>,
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

    fn once<T>(&mut self, found: &[(&Statement, T)], what: &str, help: Option<&str>) {
        for (statement, _) in found.iter().skip(1) {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::DuplicateStatement,
                    statement.span,
                    format!("`{what}` is given twice"),
                )
                .with_label("given again here")
                .with_related(found[0].0.span, "first given here")
                .with_help(help.map_or_else(
                    || format!("a model has at most one `{what}` statement"),
                    str::to_string,
                )),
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
        self.once(&titles, "model", None);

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
            speeds: Vec::new(),
            parameters,
            unknowns,
            units_given,
            bodies: HashMap::new(),
            frame_bodies: HashMap::new(),
            broken_bodies: HashSet::new(),
            suggestions: std::cell::Cell::new(crate::diagnostic::SUGGESTION_BUDGET),
        };
        for spec in &specs {
            if scope.tree.frame(&spec.name.text).is_none() {
                scope
                    .silent
                    .extend(spec.basis.iter().map(|b| b.text.clone()));
            }
        }

        // Bodies and particles, named in the frames' namespace; each gets its
        // id in the order of the file.
        let body_statements = self.of(|k| match k {
            StatementKind::Body { frame, items } => Some(BodyStatement::Rigid(frame, items)),
            StatementKind::Particle { name, .. } => Some(BodyStatement::Particle(name)),
            _ => None,
        });
        let registered = self.register_bodies(&body_statements, &mut scope);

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
        for (_, body) in &body_statements {
            let BodyStatement::Rigid(_, items) = body else {
                continue;
            };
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

        // Speeds: one statement, whose names are symbols.
        let speed_statements = self.of(|k| match k {
            StatementKind::Speeds(definitions) => Some(definitions),
            _ => None,
        });
        self.once(&speed_statements, "speeds", None);
        let speed_definitions: &[SpeedDefinition] =
            speed_statements.first().map_or(&[], |(_, d)| d.as_slice());
        for (_, later) in speed_statements.iter().skip(1) {
            scope
                .silent
                .extend(later.iter().map(|d| d.name.text.clone()));
        }
        scope.speeds = speed_definitions
            .iter()
            .map(|d| Symbol {
                name: d.name.text.clone(),
                span: d.name.span,
                dimension: None,
            })
            .collect();

        // Every name, in text order.
        let mut names: Vec<(&Ident, SymbolKind)> = Vec::new();
        for (i, d) in coordinate_decls.iter().enumerate() {
            names.push((&d.name, SymbolKind::Coordinate(CoordinateId(i))));
        }
        for (i, d) in speed_definitions.iter().enumerate() {
            names.push((&d.name, SymbolKind::Speed(SpeedId(i))));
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
        // Later declarations of a point name are entered too, to be reported;
        // points of a loop (already reported) are looked up silently.
        let ordered: HashSet<usize> = point_order.iter().copied().collect();
        let mut seen_points = HashSet::new();
        for (i, decl) in point_decls.iter().enumerate() {
            if !seen_points.insert(decl.name.text.as_str()) {
                names.push((decl.name, SymbolKind::Point(PointId(usize::MAX))));
            } else if !ordered.contains(&i) {
                scope.silent.insert(decl.name.text.clone());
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

        if body_statements.is_empty() {
            self.errors.push(
                Diagnostic::new(ErrorCode::NoBody, reference_name.span, "the model has no body")
                    .with_label("a referential, but no body")
                    .with_help("describe the moving body with `body FRAME { mass ..., center ..., inertia ... }` (or a point mass with `particle NAME mass m at P`)"),
            );
        }

        // The speeds' definitions first: a speed's dimension is its
        // definition's, and other statements use the speeds.
        let mut speed_resolver = Resolver {
            checker: ExprChecker {
                scope: &scope,
                errors: self.errors,
                derivable: Derivable::Nothing,
                in_speeds: false,
            },
        };
        let speeds = speed_resolver.speeds(speed_definitions);
        for (symbol, speed) in scope.speeds.iter_mut().zip(&speeds) {
            symbol.dimension = speed.as_ref().and_then(|s| s.definition.dimension.clone());
        }
        if let Some((statement, definitions)) = speed_statements.first() {
            let coordinates = scope.coordinates.len();
            if definitions.len() != coordinates {
                let plural =
                    |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
                self.errors.push(
                    Diagnostic::new(
                        ErrorCode::SpeedCount,
                        statement.span,
                        format!(
                            "{} for {}: a model has one speed per coordinate",
                            plural(definitions.len(), "speed"),
                            plural(coordinates, "coordinate")
                        ),
                    )
                    .with_label(format!("{} here", plural(definitions.len(), "speed")))
                    .with_help("define one speed per coordinate, or leave `speeds` out (the speeds are then the coordinates' rates)"),
                );
            }
        }

        let mut resolver = Resolver {
            checker: ExprChecker {
                scope: &scope,
                errors: self.errors,
                derivable: Derivable::Nothing,
                in_speeds: false,
            },
        };
        let frames = resolver.frames(&specs);
        let points = resolver.points(&point_decls, &point_order);
        let mut bodies = Vec::new();
        for &(index, frame) in &registered {
            let (statement, body) = &body_statements[index];
            bodies.push(match (body, frame) {
                (BodyStatement::Rigid(name, items), Some(frame)) => {
                    resolver.body(statement, name, items, frame, &point_decls, &point_order)
                }
                _ => resolver.particle(statement),
            });
        }
        let mut joints = Vec::new();
        let mut gravities = Vec::new();
        let mut forces = Vec::new();
        let mut torques = Vec::new();
        let mut projections = Vec::new();
        let mut isolations = Vec::new();
        let mut methods = Vec::new();
        let mut approximations = Vec::new();
        let mut constraints = Vec::new();
        let mut rollings = Vec::new();
        let mut dependents = Vec::new();
        let mut linearizations = Vec::new();
        let mut checks = Vec::new();
        let mut values = Vec::new();
        let mut initial = Vec::new();
        let mut value_names: HashMap<(String, u32), Span> = HashMap::new();
        let mut initial_names: HashMap<(String, u32), Span> = HashMap::new();
        for statement in &self.tree.statements {
            resolver.checker.derivable = Derivable::Nothing;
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
                StatementKind::EquationsOf { .. } => {
                    isolations.extend(resolver.isolation(statement))
                }
                StatementKind::Method { method, name_span } => {
                    methods.push((statement, (*method, *name_span)))
                }
                StatementKind::Approximate { .. } => {
                    approximations.extend(resolver.approximation(statement))
                }
                StatementKind::Constraint { .. } => constraints
                    .extend(resolver.constraint(statement, self.tree.source.slice(statement.span))),
                StatementKind::Rolling { .. } => rollings
                    .extend(resolver.rolling(statement, self.tree.source.slice(statement.span))),
                StatementKind::Linearize(_) => linearizations.extend(
                    resolver.linearization(statement, self.tree.source.slice(statement.span)),
                ),
                StatementKind::Dependent(_) => {
                    dependents.push((statement, resolver.dependent(statement)))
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
        self.once(&gravities, "gravity", None);
        self.once(
            &projections,
            "equations",
            Some("a model has at most one `equations moment at ...` statement (`equations of ...` may be repeated)"),
        );
        self.once(&methods, "method", None);
        self.once(
            &dependents,
            "dependent",
            Some("list every dependent coordinate and speed in one `dependent` statement"),
        );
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
            bodies: bodies.into_iter().collect::<Option<Vec<_>>>()?,
            joints,
            gravity: gravities.into_iter().next().and_then(|(_, g)| g),
            forces,
            torques,
            speeds: speeds.into_iter().collect::<Option<Vec<_>>>()?,
            equations: projections.into_iter().next().and_then(|(_, p)| p),
            isolations,
            method: methods.first().map(|(_, m)| *m),
            approximations,
            constraints,
            rollings,
            linearizations,
            dependent: dependents
                .into_iter()
                .next()
                .map(|(_, d)| d)
                .unwrap_or_default(),
            checks,
            values,
            initial,
        })
    }

    /// Enters every body and particle into the scope, in the order of the
    /// file, and reports a body on the referential, a second body on a
    /// frame, and a particle named like a frame or another particle. Returns
    /// the statements registered (index into `statements`, and the rigid
    /// body's frame), in id order.
    fn register_bodies(
        &mut self,
        statements: &[(&'t Statement, BodyStatement<'t>)],
        scope: &mut Scope,
    ) -> Vec<(usize, Option<FrameId>)> {
        let mut registered = Vec::new();
        let mut headers: HashMap<FrameId, Span> = HashMap::new();
        let mut particles: HashMap<&str, Span> = HashMap::new();
        for (index, (statement, body)) in statements.iter().enumerate() {
            let (name, frame) = match body {
                BodyStatement::Rigid(frame, _) => {
                    let header = Span::new(statement.span.start, frame.span.end);
                    match scope.frame(frame) {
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
                            scope.broken_bodies.insert(frame.text.clone());
                            continue;
                        }
                        Ok(id) => {
                            if let Some(first) = headers.get(&id) {
                                self.errors.push(
                                    Diagnostic::new(
                                        ErrorCode::SecondBodyOnFrame,
                                        header,
                                        format!("a second body on frame `{}`", frame.text),
                                    )
                                    .with_label("second body on this frame")
                                    .with_related(*first, "the body of this frame")
                                    .with_help("each body has its own frame: parts rigidly attached to each other form one body; a body turning relative to another needs a frame of its own"),
                                );
                                continue;
                            }
                            headers.insert(id, header);
                            (frame, Some(id))
                        }
                        Err(error) => {
                            self.errors.extend(error);
                            scope.broken_bodies.insert(frame.text.clone());
                            continue;
                        }
                    }
                }
                BodyStatement::Particle(name) => {
                    let clash = if let Some(first) = particles.get(name.text.as_str()) {
                        Some((
                            format!("the particle `{}` is declared twice", name.text),
                            *first,
                            "first declared here",
                            "give each particle its own name",
                        ))
                    } else if let Some(frame) = scope.tree.frame(&name.text) {
                        Some((
                            format!("`{}` is already the name of a frame", name.text),
                            scope.tree.frames[frame.0].span,
                            "the frame",
                            "give the particle a name of its own: bodies are named by their frames, so frames and particles share one namespace",
                        ))
                    } else {
                        None
                    };
                    if let Some((message, first, related, help)) = clash {
                        self.errors.push(
                            Diagnostic::new(ErrorCode::DuplicateBody, name.span, message)
                                .with_label("this name is taken")
                                .with_related(first, related)
                                .with_help(help),
                        );
                        continue;
                    }
                    particles.insert(name.text.as_str(), name.span);
                    (name, None)
                }
            };
            let id = BodyId(registered.len());
            scope.bodies.insert(name.text.clone(), (id, frame));
            if let Some(frame) = frame {
                scope.frame_bodies.insert(frame, id);
            }
            registered.push((index, frame));
        }
        registered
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
