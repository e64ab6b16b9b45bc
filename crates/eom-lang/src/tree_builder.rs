//! Builds the syntax tree from pest's parse, applying operator precedence.
//!
//! The grammar leaves expressions flat (`term op term op ...`); here the
//! precedence is applied without recursion: exponentiation first (right to
//! left, with prefix minus binding looser than `^`, so `-x^2` is `-(x^2)`),
//! then n-ary products, then n-ary sums. Only brackets recurse, and the
//! pre-scan has bounded their depth. Exponent chains are bounded here.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use pest::iterators::{Pair, Pairs};

use crate::constant::{constant_value, NotConstant};
use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::grammar::Rule;
use crate::limits::{MAX_NESTING, MAX_NUMBER_DIGITS};
use crate::model::Method;
use crate::number::{parse_decimal, NumberError};
use crate::source::Span;
use crate::syntax::*;

/// Collects the statements of a parsed file, or the errors found on the way
/// (numbers out of range, exponent chains nested too deep).
pub(crate) fn build_statements(file: Pair<'_, Rule>) -> Result<Vec<Statement>, Vec<Diagnostic>> {
    let mut builder = Builder { errors: Vec::new() };
    let mut statements = Vec::new();
    for pair in significant(file.into_inner()) {
        if pair.as_rule() == Rule::EOI {
            continue;
        }
        if let Some(statement) = builder.statement(pair) {
            statements.push(statement);
        }
    }
    if builder.errors.is_empty() {
        Ok(statements)
    } else {
        Err(builder.errors)
    }
}

/// Builds one expression parsed with the `expr` rule (a standalone
/// expression), or the errors found on the way.
pub(crate) fn build_expression(expr: Pair<'_, Rule>) -> Result<Expr, Vec<Diagnostic>> {
    let mut builder = Builder { errors: Vec::new() };
    match builder.expr(expr) {
        Some(e) if builder.errors.is_empty() => Ok(e),
        _ => Err(builder.errors),
    }
}

/// Children that carry meaning: keywords and punctuation are dropped.
fn significant<'i>(pairs: Pairs<'i, Rule>) -> impl Iterator<Item = Pair<'i, Rule>> {
    pairs.filter(|p| !is_noise(p.as_rule()))
}

fn is_noise(rule: Rule) -> bool {
    use Rule::*;
    matches!(
        rule,
        line_end
            | lparen
            | rparen
            | lbracket
            | rbracket
            | lbrace
            | rbrace
            | comma
            | equals
            | kw_model
            | kw_referential
            | kw_coordinates
            | kw_parameters
            | kw_unknowns
            | kw_frame
            | kw_rotate
            | kw_by
            | kw_about
            | kw_point
            | kw_fixed
            | kw_in
            | kw_body
            | kw_mass
            | kw_center
            | kw_inertia
            | kw_at
            | kw_diag
            | kw_joint
            | kw_spherical
            | kw_between
            | kw_and
            | kw_reaction
            | kw_gravity
            | kw_along
            | kw_force
            | kw_torque
            | kw_on
            | kw_equations
            | kw_equation
            | kw_moment
            | kw_approximate
            | kw_check
            | kw_integral
            | kw_values
            | kw_initial
            | kw_particle
            | kw_revolute
            | kw_prismatic
            | kw_speeds
            | kw_of
            | kw_resultant
            | kw_method
            | kw_all
            | kw_constraint
            | kw_rolling
            | kw_dependent
            | kw_linearize
    )
}

/// The span from the first to the last token of `pair`: pest lets a rule
/// ending in an optional part (`name ~ unit?`) swallow the spaces and the
/// comment that follow it, which a diagnostic should not underline.
fn tight_span(pair: &Pair<'_, Rule>) -> Span {
    let start = pair.as_span().start();
    let end = pair
        .clone()
        .into_inner()
        .flatten()
        .filter(|p| p.clone().into_inner().next().is_none())
        .map(|p| p.as_span().end())
        .max()
        .unwrap_or_else(|| pair.as_span().end());
    Span::new(start, end)
}

fn ident(pair: &Pair<'_, Rule>) -> Ident {
    Ident {
        text: pair.as_str().to_string(),
        span: pair.as_span().into(),
    }
}

/// An expression with its nesting depth (brackets, prefix minus, calls and
/// exponentiations enclosing its deepest leaf).
struct Built {
    expr: Expr,
    depth: usize,
}

/// A term of the flat expression: prefix minus signs and an operand.
struct Term {
    negations: Vec<usize>,
    operand: Built,
}

struct Builder {
    errors: Vec<Diagnostic>,
}

type Parts<'i> = Vec<Pair<'i, Rule>>;

impl Builder {
    fn statement(&mut self, pair: Pair<'_, Rule>) -> Option<Statement> {
        let span = tight_span(&pair);
        let rule = pair.as_rule();
        let parts: Parts<'_> = significant(pair.into_inner()).collect();
        let kind = match rule {
            Rule::model_stmt => {
                let title = parts[0].as_str();
                StatementKind::Model {
                    title: title[1..title.len() - 1].to_string(),
                    title_span: parts[0].as_span().into(),
                }
            }
            Rule::referential_stmt => StatementKind::Referential {
                name: ident(&parts[0]),
                basis: basis(&parts[1]),
            },
            Rule::coordinates_stmt => StatementKind::Coordinates(self.declarations(parts)?),
            Rule::parameters_stmt => StatementKind::Parameters(self.declarations(parts)?),
            Rule::unknowns_stmt => StatementKind::Unknowns(self.declarations(parts)?),
            Rule::frame_stmt => StatementKind::Frame {
                name: ident(&parts[0]),
                basis: basis(&parts[1]),
                parent: ident(&parts[2]),
                angle: self.expr(parts[3].clone())?,
                axis: ident(&parts[4]),
            },
            Rule::point_stmt => {
                let placement = if parts[1].as_rule() == Rule::point_fixed {
                    let frame = significant(parts[1].clone().into_inner()).next()?;
                    Placement::FixedIn(ident(&frame))
                } else {
                    Placement::Offset(self.position(parts[1].clone())?)
                };
                StatementKind::Point {
                    name: ident(&parts[0]),
                    placement,
                }
            }
            Rule::body_stmt => {
                let mut items = Vec::new();
                for item in &parts[1..] {
                    items.push(self.body_item(item.clone())?);
                }
                StatementKind::Body {
                    frame: ident(&parts[0]),
                    items,
                }
            }
            Rule::particle_stmt => StatementKind::Particle {
                name: ident(&parts[0]),
                mass: self.expr(parts[1].clone())?,
                point: ident(&parts[2]),
            },
            Rule::joint_stmt => self.joint(parts.first()?.clone())?,
            Rule::speeds_stmt => {
                let mut speeds = Vec::new();
                for speed in parts {
                    let span = tight_span(&speed);
                    let inner: Parts<'_> = significant(speed.into_inner()).collect();
                    speeds.push(SpeedDefinition {
                        name: ident(inner.first()?),
                        definition: self.expr(inner.get(1)?.clone())?,
                        span,
                    });
                }
                StatementKind::Speeds(speeds)
            }
            Rule::equations_of_stmt => {
                let bodies = significant(parts.first()?.clone().into_inner())
                    .map(|b| match b.as_rule() {
                        Rule::all_bodies => BodyReference::All(b.as_span().into()),
                        _ => BodyReference::Named(ident(&b)),
                    })
                    .collect();
                let equation = parts.get(1)?;
                let inner: Parts<'_> = significant(equation.clone().into_inner()).collect();
                let (point, axes) = if equation.as_rule() == Rule::isolation_moment {
                    (Some(ident(inner.first()?)), &inner[1..])
                } else {
                    (None, &inner[..])
                };
                let mut checked_axes = Vec::new();
                for axis in axes {
                    checked_axes.push(self.expr(axis.clone())?);
                }
                StatementKind::EquationsOf {
                    bodies,
                    point,
                    axes: checked_axes,
                }
            }
            Rule::method_stmt => {
                let name = parts.first()?;
                let method = match significant(name.clone().into_inner()).next()?.as_rule() {
                    Rule::method_kane => Method::Kane,
                    Rule::method_lagrange => Method::Lagrange,
                    _ => Method::NewtonEuler,
                };
                StatementKind::Method {
                    method,
                    name_span: tight_span(name),
                }
            }
            Rule::gravity_stmt => StatementKind::Gravity {
                magnitude: self.expr(parts[0].clone())?,
                direction: self.expr(parts[1].clone())?,
            },
            Rule::force_stmt => StatementKind::Force {
                name: ident(&parts[0]),
                point: ident(&parts[1]),
                vector: self.expr(parts[2].clone())?,
            },
            Rule::torque_stmt => StatementKind::Torque {
                name: ident(&parts[0]),
                frame: ident(&parts[1]),
                vector: self.expr(parts[2].clone())?,
            },
            Rule::equations_stmt => {
                let mut axes = Vec::new();
                for axis in &parts[1..] {
                    axes.push(self.expr(axis.clone())?);
                }
                StatementKind::Equations {
                    point: ident(&parts[0]),
                    axes,
                }
            }
            Rule::constraint_stmt => StatementKind::Constraint {
                left: self.expr(parts[0].clone())?,
                right: self.expr(parts[1].clone())?,
            },
            Rule::rolling_stmt => {
                let reaction = match parts.get(3) {
                    Some(r) => Some(self.expr(significant(r.clone().into_inner()).last()?)?),
                    None => None,
                };
                StatementKind::Rolling {
                    body: ident(&parts[0]),
                    on: ident(&parts[1]),
                    point: ident(&parts[2]),
                    reaction,
                }
            }
            Rule::dependent_stmt => StatementKind::Dependent(parts.iter().map(variable).collect()),
            Rule::linearize_stmt => {
                let mut nominal = Vec::new();
                for pair in parts {
                    let inner: Parts<'_> = significant(pair.into_inner()).collect();
                    nominal.push(Nominal {
                        target: variable(inner.first()?),
                        value: self.expr(inner.get(1)?.clone())?,
                    });
                }
                StatementKind::Linearize(nominal)
            }
            Rule::approximate_stmt => StatementKind::Approximate {
                quantity: self.expr(parts[0].clone())?,
                value: self.expr(parts[1].clone())?,
            },
            Rule::check_stmt => StatementKind::Check {
                left: self.expr(parts[0].clone())?,
                right: self.expr(parts[1].clone())?,
            },
            Rule::check_equation_stmt => StatementKind::CheckEquation {
                left: self.expr(parts[0].clone())?,
                right: self.expr(parts[1].clone())?,
            },
            Rule::check_integral_stmt => StatementKind::CheckIntegral {
                integral: self.expr(parts[0].clone())?,
            },
            Rule::values_stmt => StatementKind::Values(self.assignments(parts)?),
            Rule::initial_stmt => StatementKind::Initial(self.assignments(parts)?),
            _ => return None,
        };
        Some(Statement { kind, span })
    }

    fn joint(&mut self, pair: Pair<'_, Rule>) -> Option<StatementKind> {
        let rule = pair.as_rule();
        let mut point = None;
        let mut frames = Vec::new();
        let mut axis = None;
        let mut reaction = None;
        let mut moment = None;
        for part in significant(pair.into_inner()) {
            match part.as_rule() {
                Rule::joint_at => point = Some(ident(&significant(part.into_inner()).next()?)),
                Rule::frame_name => frames.push(ident(&part)),
                Rule::expr => axis = Some(self.expr(part)?),
                Rule::joint_reaction => {
                    reaction = Some(self.expr(significant(part.into_inner()).next()?)?)
                }
                Rule::joint_moment => {
                    moment = Some(self.expr(significant(part.into_inner()).next()?)?)
                }
                _ => {}
            }
        }
        let form = match rule {
            Rule::spherical_joint => JointForm::Spherical,
            Rule::revolute_joint => JointForm::Revolute(axis?),
            Rule::prismatic_joint => JointForm::Prismatic(axis?),
            _ => JointForm::Fixed,
        };
        let [from, to]: [Ident; 2] = frames.try_into().ok()?;
        Some(StatementKind::Joint {
            form,
            point,
            from,
            to,
            reaction,
            moment,
        })
    }

    fn declarations(&mut self, parts: Parts<'_>) -> Option<Vec<Declaration>> {
        let mut declarations = Vec::new();
        for declaration in parts {
            let mut inner = significant(declaration.into_inner());
            let name = ident(&inner.next()?);
            let unit = match inner.next() {
                Some(unit) => Some(self.unit(unit)?),
                None => None,
            };
            declarations.push(Declaration { name, unit });
        }
        Some(declarations)
    }

    fn assignments(&mut self, parts: Parts<'_>) -> Option<Vec<Assignment>> {
        let mut assignments = Vec::new();
        for assignment in parts {
            let mut inner = significant(assignment.into_inner());
            let target = variable(&inner.next()?);
            let expression = self.expr(inner.next()?)?;
            let value = match constant_value(&expression) {
                Ok(value) => value,
                Err(NotConstant { span, why }) => {
                    self.errors.push(
                        Diagnostic::new(ErrorCode::ValueNotConstant, span, why)
                            .with_label("not a constant")
                            .with_help("write a number or a constant expression: `1/3`, `pi/10`, `sqrt(2)/2`"),
                    );
                    return None;
                }
            };
            assignments.push(Assignment {
                target,
                value,
                value_span: expression.span,
            });
        }
        Some(assignments)
    }

    fn body_item(&mut self, pair: Pair<'_, Rule>) -> Option<BodyItem> {
        let span = tight_span(&pair);
        let rule = pair.as_rule();
        let parts: Parts<'_> = significant(pair.into_inner()).collect();
        let kind = match rule {
            Rule::mass_item => BodyItemKind::Mass(self.expr(parts[0].clone())?),
            Rule::center_item => BodyItemKind::Center {
                name: ident(&parts[0]),
                position: self.position(parts[1].clone())?,
            },
            Rule::inertia_item => {
                let entries: Parts<'_> = significant(parts[2].clone().into_inner()).collect();
                let matrix = if parts[2].as_rule() == Rule::diagonal {
                    let [a, b, c] = self.three(&entries)?;
                    InertiaMatrix::Diagonal(Box::new([a, b, c]))
                } else {
                    let mut rows = Vec::new();
                    for row in &entries {
                        let row: Parts<'_> = significant(row.clone().into_inner()).collect();
                        rows.push(self.three(&row)?);
                    }
                    let [r0, r1, r2]: [[Expr; 3]; 3] = rows.try_into().ok()?;
                    InertiaMatrix::Full(Box::new([r0, r1, r2]))
                };
                BodyItemKind::Inertia {
                    point: ident(&parts[0]),
                    frame: ident(&parts[1]),
                    matrix,
                }
            }
            _ => return None,
        };
        Some(BodyItem { kind, span })
    }

    fn three(&mut self, parts: &[Pair<'_, Rule>]) -> Option<[Expr; 3]> {
        let mut exprs = Vec::new();
        for part in parts.iter().take(3) {
            exprs.push(self.expr(part.clone())?);
        }
        exprs.try_into().ok()
    }

    fn position(&mut self, pair: Pair<'_, Rule>) -> Option<Position> {
        let span = tight_span(&pair);
        let parts: Parts<'_> = significant(pair.into_inner()).collect();
        let base = ident(&parts[0]);
        let offset = match parts.get(1) {
            None => None,
            Some(sign) => {
                let negate = sign.as_rule() == Rule::minus;
                let sign_start = sign.as_span().start();
                let mut offset =
                    self.expr_with_sign(parts.get(2)?.clone(), negate.then_some(sign_start))?;
                if negate {
                    offset.span = Span::new(sign_start, offset.span.end);
                }
                Some(offset)
            }
        };
        Some(Position { base, offset, span })
    }

    fn expr(&mut self, pair: Pair<'_, Rule>) -> Option<Expr> {
        self.expr_with_sign(pair, None)
    }

    /// Builds an expression; `leading_minus` (the offset of a `-` written
    /// before it, as in `O - l*z1 + x0`) negates its first term only.
    fn expr_with_sign(
        &mut self,
        pair: Pair<'_, Rule>,
        leading_minus: Option<usize>,
    ) -> Option<Expr> {
        match self.flat_expr(pair, leading_minus) {
            Ok(built) => Some(built.expr),
            Err(error) => {
                self.errors.push(error);
                None
            }
        }
    }

    fn flat_expr(
        &mut self,
        pair: Pair<'_, Rule>,
        leading_minus: Option<usize>,
    ) -> Result<Built, Diagnostic> {
        let mut terms: Vec<Term> = Vec::new();
        let mut operators: Vec<Rule> = Vec::new();
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::term => terms.push(self.term(part)?),
                rule => operators.push(rule),
            }
        }
        if let (Some(offset), Some(first)) = (leading_minus, terms.first_mut()) {
            first.negations.insert(0, offset);
        }
        // Exponentiation chains, right to left.
        let mut factors: Vec<Built> = Vec::new();
        let mut joiners: Vec<Rule> = Vec::new();
        let mut chain: Vec<Term> = Vec::new();
        let mut terms = terms.into_iter();
        if let Some(first) = terms.next() {
            chain.push(first);
        }
        for (joiner_rule, term) in operators.into_iter().zip(terms) {
            if joiner_rule == Rule::power {
                chain.push(term);
            } else {
                factors.push(power_chain(std::mem::take(&mut chain))?);
                joiners.push(joiner_rule);
                chain.push(term);
            }
        }
        factors.push(power_chain(chain)?);
        // Products, then sums.
        let mut summands: Vec<(bool, Built)> = Vec::new();
        let mut product: Vec<(bool, Built)> = Vec::new();
        let mut next_negated = false;
        let mut factors = factors.into_iter();
        if let Some(first) = factors.next() {
            product.push((false, first));
        }
        for (joiner, factor) in joiners.into_iter().zip(factors) {
            match joiner {
                Rule::times | Rule::divide => product.push((joiner == Rule::divide, factor)),
                _ => {
                    summands.push((
                        next_negated,
                        nary(std::mem::take(&mut product), ExprKind::Product),
                    ));
                    next_negated = joiner == Rule::minus;
                    product.push((false, factor));
                }
            }
        }
        summands.push((next_negated, nary(product, ExprKind::Product)));
        Ok(nary(summands, ExprKind::Sum))
    }

    fn term(&mut self, pair: Pair<'_, Rule>) -> Result<Term, Diagnostic> {
        let mut negations = Vec::new();
        let mut operand = None;
        for part in pair.into_inner() {
            let span: Span = part.as_span().into();
            match part.as_rule() {
                Rule::negate => negations.push(span.start),
                Rule::number => {
                    let value = self.number(&part).unwrap_or_else(BigRational::zero);
                    let text = part.as_str().to_string();
                    operand = Some(leaf(ExprKind::Number { value, text }, span));
                }
                Rule::variable => operand = Some(leaf(ExprKind::Variable(variable(&part)), span)),
                Rule::group => {
                    let inner = significant(part.into_inner()).next();
                    let Some(inner) = inner else { continue };
                    let mut built = self.flat_expr(inner, None)?;
                    built.expr.span = span;
                    built.depth += 1;
                    operand = Some(limited(built)?);
                }
                Rule::call => {
                    let mut parts = significant(part.into_inner());
                    let Some(function) = parts.next() else {
                        continue;
                    };
                    let mut args = Vec::new();
                    let mut point = None;
                    let mut depth = 0;
                    for arg in parts {
                        match arg.as_rule() {
                            Rule::semicolon if args.len() == 1 && point.is_none() => {
                                point = args.pop().map(Box::new);
                            }
                            Rule::semicolon => {
                                return Err(misplaced_semicolon(arg.as_span().into()));
                            }
                            Rule::all_bodies => args.push(Expr {
                                kind: ExprKind::All,
                                span: arg.as_span().into(),
                            }),
                            _ => {
                                let built = self.flat_expr(arg, None)?;
                                depth = depth.max(built.depth);
                                args.push(built.expr);
                            }
                        }
                    }
                    let kind = ExprKind::Call {
                        function: ident(&function),
                        point,
                        args,
                    };
                    operand = Some(limited(Built {
                        expr: Expr { kind, span },
                        depth: depth + 1,
                    })?);
                }
                _ => {}
            }
        }
        let operand = operand.unwrap_or_else(|| leaf(ExprKind::Sum(Vec::new()), Span::at(0)));
        Ok(Term { negations, operand })
    }

    fn number(&mut self, pair: &Pair<'_, Rule>) -> Option<BigRational> {
        match parse_decimal(pair.as_str()) {
            Ok(value) => Some(value),
            Err(error) => {
                let message = match error {
                    NumberError::TooManyDigits => {
                        format!("this number has more than {MAX_NUMBER_DIGITS} digits")
                    }
                    NumberError::ExponentTooLarge => {
                        "this number's exponent is out of range".to_string()
                    }
                    NumberError::Malformed => "this number is malformed".to_string(),
                };
                self.errors.push(
                    Diagnostic::new(ErrorCode::NumberOutOfRange, pair.as_span().into(), message)
                        .with_label("out of range")
                        .with_help("numbers are exact rationals; write a scale as a parameter"),
                );
                None
            }
        }
    }

    fn unit(&mut self, pair: Pair<'_, Rule>) -> Option<UnitExpr> {
        let span: Span = pair.as_span().into();
        let product = significant(pair.into_inner()).next()?;
        let mut factors = Vec::new();
        self.unit_product(product, &BigRational::one(), &mut factors)?;
        Some(UnitExpr { factors, span })
    }

    fn unit_product(
        &mut self,
        pair: Pair<'_, Rule>,
        scale: &BigRational,
        out: &mut Vec<UnitFactor>,
    ) -> Option<()> {
        let mut sign = BigRational::one();
        for part in significant(pair.into_inner()) {
            match part.as_rule() {
                Rule::times => sign = BigRational::one(),
                Rule::divide => sign = -BigRational::one(),
                Rule::unit_factor => {
                    let mut inner = significant(part.into_inner());
                    let base = inner.next()?;
                    let exponent = match (inner.next(), inner.next()) {
                        (Some(_power), Some(exponent)) => self.unit_exponent(exponent)?,
                        _ => BigRational::one(),
                    };
                    let exponent = exponent * &sign * scale;
                    if base.as_rule() == Rule::unit_group {
                        let product = significant(base.into_inner()).next()?;
                        self.unit_product(product, &exponent, out)?;
                    } else {
                        out.push(UnitFactor {
                            name: ident(&base),
                            exponent,
                        });
                    }
                }
                _ => {}
            }
        }
        Some(())
    }

    fn unit_exponent(&mut self, pair: Pair<'_, Rule>) -> Option<BigRational> {
        let span: Span = pair.as_span().into();
        let mut numerator = None;
        let mut denominator = BigInt::one();
        for part in significant(pair.into_inner()) {
            let value = part.as_str().parse::<i32>().ok().map(BigInt::from);
            let Some(value) = value else {
                self.errors.push(
                    Diagnostic::new(
                        ErrorCode::NumberOutOfRange,
                        part.as_span().into(),
                        "this unit exponent is out of range",
                    )
                    .with_label("out of range"),
                );
                return None;
            };
            match part.as_rule() {
                Rule::integer => numerator = Some(value),
                Rule::natural => denominator = value,
                _ => {}
            }
        }
        if denominator.is_zero() {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::DivisionByZero,
                    span,
                    "this unit exponent divides by zero",
                )
                .with_label("division by zero"),
            );
            return None;
        }
        Some(BigRational::new(numerator?, denominator))
    }
}

fn basis(pair: &Pair<'_, Rule>) -> [Ident; 3] {
    let names: Vec<Ident> = significant(pair.clone().into_inner())
        .map(|p| ident(&p))
        .collect();
    let fallback = || Ident {
        text: String::new(),
        span: pair.as_span().into(),
    };
    let mut names = names.into_iter();
    [
        names.next().unwrap_or_else(fallback),
        names.next().unwrap_or_else(fallback),
        names.next().unwrap_or_else(fallback),
    ]
}

fn variable(pair: &Pair<'_, Rule>) -> Variable {
    let text = pair.as_str();
    let name_end = text.find('\'').unwrap_or(text.len());
    let rest = &text[name_end..];
    let primes = rest.bytes().take_while(|&b| b == b'\'').count();
    Variable {
        name: text[..name_end].to_string(),
        primes: u32::try_from(primes).unwrap_or(u32::MAX),
        initial: primes > 0 && rest[primes..] == *"_0",
        span: pair.as_span().into(),
    }
}

/// A `;` in a call other than the one after its first argument.
fn misplaced_semicolon(span: Span) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::Syntax,
        span,
        "a `;` separates a point from the bodies, after the first argument",
    )
    .with_label("misplaced `;`")
    .with_help("write the point, `;`, then the bodies: `H(O; 1, 2)`")
}

fn leaf(kind: ExprKind, span: Span) -> Built {
    Built {
        expr: Expr { kind, span },
        depth: 0,
    }
}

fn limited(built: Built) -> Result<Built, Diagnostic> {
    if built.depth <= MAX_NESTING {
        return Ok(built);
    }
    Err(Diagnostic::new(
        ErrorCode::NestingTooDeep,
        built.expr.span,
        format!("this expression nests more than {MAX_NESTING} deep"),
    )
    .with_label("too deep")
    .with_help("split the expression, or remove redundant brackets, signs or powers"))
}

/// Folds `t0 ^ t1 ^ ... ^ tn` from the right; each term's minus signs apply
/// to the power that starts at that term.
fn power_chain(chain: Vec<Term>) -> Result<Built, Diagnostic> {
    let mut accumulated: Option<Built> = None;
    for term in chain.into_iter().rev() {
        let mut built = match accumulated.take() {
            None => term.operand,
            Some(exponent) => {
                let span = term.operand.expr.span.to(exponent.expr.span);
                let depth = term.operand.depth.max(exponent.depth) + 1;
                limited(Built {
                    expr: Expr {
                        kind: ExprKind::Power(Box::new(term.operand.expr), Box::new(exponent.expr)),
                        span,
                    },
                    depth,
                })?
            }
        };
        for &start in term.negations.iter().rev() {
            let span = Span::new(start, built.expr.span.end);
            built = limited(Built {
                expr: Expr {
                    kind: ExprKind::Negate(Box::new(built.expr)),
                    span,
                },
                depth: built.depth + 1,
            })?;
        }
        accumulated = Some(built);
    }
    Ok(accumulated.unwrap_or_else(|| leaf(ExprKind::Sum(Vec::new()), Span::at(0))))
}

/// One operand stays itself; several become an n-ary node.
fn nary(mut items: Vec<(bool, Built)>, make: fn(Vec<(bool, Expr)>) -> ExprKind) -> Built {
    if items.len() == 1 && !items[0].0 {
        return items.remove(0).1;
    }
    let depth = items.iter().map(|(_, b)| b.depth).max().unwrap_or(0);
    let span = match (items.first(), items.last()) {
        (Some(first), Some(last)) => first.1.expr.span.to(last.1.expr.span),
        _ => Span::at(0),
    };
    let kind = make(items.into_iter().map(|(flag, b)| (flag, b.expr)).collect());
    Built {
        expr: Expr { kind, span },
        depth,
    }
}
