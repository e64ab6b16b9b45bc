//! Name resolution, type checking (scalar or vector) and dimension inference
//! of expressions, and the check of each slot's expected kind and dimension.

use num_traits::{Signed, Zero};

use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::model::{Expr, Node, ValueKind};
use crate::number::fold;
use crate::scope::{Scope, SymbolKind};
use crate::source::Span;
use crate::syntax::{self, ExprKind, Variable};
use crate::units::{missing_factor_among, Dimension};

/// The kind an expression has before its place decides: a bare literal `0`
/// fits both a scalar and a vector slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ty {
    Scalar,
    Vector,
    Zero,
}

impl Ty {
    fn name(self) -> &'static str {
        match self {
            Ty::Scalar | Ty::Zero => "a scalar",
            Ty::Vector => "a vector",
        }
    }
}

/// A checked expression before its slot is known.
pub(crate) struct Typed {
    pub(crate) expr: Expr,
    pub(crate) ty: Ty,
}

/// Where an expression stands: what it must be, and whether derived
/// quantities are allowed there.
pub(crate) struct Slot<'s> {
    /// "the mass", "the reaction", ...
    pub(crate) what: &'s str,
    pub(crate) kind: ValueKind,
    /// The expected dimension, checked when the model gives units.
    pub(crate) dimension: Option<Dimension>,
}

/// Which derived quantities an expression may use where it stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Derivable {
    /// None (positions, mass data, angles, axes, reactions).
    Nothing,
    /// `omega`, `v` and `r` (loads and `speeds`).
    Kinematic,
    /// Every one (`approximate` and `check`).
    Everything,
}

/// Checks expressions against a scope, collecting errors.
pub(crate) struct ExprChecker<'a> {
    pub(crate) scope: &'a Scope,
    pub(crate) errors: &'a mut Vec<Diagnostic>,
    pub(crate) derivable: Derivable,
    /// Whether the expression defines a speed (then no speed may be used).
    pub(crate) in_speeds: bool,
}

impl ExprChecker<'_> {
    /// Checks `expr` for `slot`; `None` when an error was reported.
    pub(crate) fn slot(&mut self, expr: &syntax::Expr, slot: &Slot<'_>) -> Option<Expr> {
        let typed = self.expr(expr)?;
        self.fit(typed, slot)
    }

    /// Checks a typed expression against a slot.
    pub(crate) fn fit(&mut self, typed: Typed, slot: &Slot<'_>) -> Option<Expr> {
        let Typed { mut expr, ty } = typed;
        let wanted = match slot.kind {
            ValueKind::Scalar => Ty::Scalar,
            ValueKind::Vector => Ty::Vector,
        };
        if ty != Ty::Zero && ty != wanted {
            let help = match slot.kind {
                ValueKind::Vector => "multiply it by a unit vector (like `g*z0`) to make a vector",
                ValueKind::Scalar => {
                    "project it on a unit vector with `dot(..., e)` to get a scalar"
                }
            };
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::TypeMismatch,
                    expr.span,
                    format!(
                        "{} must be {}, but this is {}",
                        slot.what,
                        wanted.name(),
                        ty.name()
                    ),
                )
                .with_label(format!("{} here", ty.name()))
                .with_help(help),
            );
            return None;
        }
        set_kind(&mut expr, slot.kind);
        if let (true, Some(have), Some(want)) =
            (self.scope.units_given, &expr.dimension, &slot.dimension)
        {
            if have != want {
                let want_text = in_unit(want);
                let have_text = in_unit(have);
                self.errors.push(
                    Diagnostic::new(
                        ErrorCode::UnitMismatch,
                        expr.span,
                        format!("{} must be {want_text}, but this is {have_text}", slot.what),
                    )
                    .with_label(format!("this is {have}"))
                    .with_optional_help(missing_factor_among(have, want, &|n| {
                        self.scope.symbols.contains_key(n)
                    })),
                );
                return None;
            }
        }
        Some(expr)
    }

    /// Resolves and types `expr`.
    pub(crate) fn expr(&mut self, expr: &syntax::Expr) -> Option<Typed> {
        let span = expr.span;
        match &expr.kind {
            ExprKind::Number { value, .. } => {
                let ty = if value.is_zero() {
                    Ty::Zero
                } else {
                    Ty::Scalar
                };
                let dimension = (!value.is_zero()).then(Dimension::dimensionless);
                Some(self.typed(Node::Number(value.clone()), span, ty, dimension))
            }
            ExprKind::Variable(variable) => self.variable(variable),
            ExprKind::Call {
                function,
                point,
                args,
            } => self.call(function, point.as_deref(), args, span),
            ExprKind::All => {
                self.errors.push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        span,
                        "`all` names every body, and has no value in an expression",
                    )
                    .with_label("a set of bodies")
                    .with_help(
                        "`all` is an argument of `T`, `V`, `p`, `H` and `D`: `T(all)`, `H(O; all)`",
                    ),
                );
                None
            }
            ExprKind::Negate(inner) => {
                let inner = self.expr(inner)?;
                let dimension = inner.expr.dimension.clone();
                let ty = inner.ty;
                Some(self.typed(Node::Negate(Box::new(inner.expr)), span, ty, dimension))
            }
            ExprKind::Sum(terms) => self.sum(terms, span),
            ExprKind::Product(factors) => self.product(factors, span),
            ExprKind::Power(base, exponent) => self.power(base, exponent, span),
        }
    }

    pub(crate) fn typed(
        &self,
        node: Node,
        span: Span,
        ty: Ty,
        dimension: Option<Dimension>,
    ) -> Typed {
        let kind = if ty == Ty::Vector {
            ValueKind::Vector
        } else {
            ValueKind::Scalar
        };
        Typed {
            expr: Expr {
                node,
                span,
                kind,
                dimension: dimension.filter(|_| self.scope.units_given),
            },
            ty,
        }
    }

    fn variable(&mut self, variable: &Variable) -> Option<Typed> {
        let span = variable.span;
        let units = |d: &Option<Dimension>| d.clone();
        let no_primes = |this: &mut Self, what: &str| -> Option<()> {
            if variable.primes == 0 && !variable.initial {
                return Some(());
            }
            this.errors.push(
                Diagnostic::new(
                    ErrorCode::PrimeNotCoordinate,
                    span,
                    format!("`{}` is {what}: only coordinates and speeds have time derivatives written with primes", variable.name),
                )
                .with_label("not a coordinate or a speed")
                .with_help("derivatives of other quantities are derived by the engine, not written"),
            );
            None
        };
        match variable.name.as_str() {
            "t" if !self.scope.symbols.contains_key("t") => {
                no_primes(self, "time")?;
                return Some(self.typed(Node::Time, span, Ty::Scalar, Some(Dimension::time())));
            }
            "pi" if !self.scope.symbols.contains_key("pi") => {
                no_primes(self, "a constant")?;
                return Some(self.typed(
                    Node::Pi,
                    span,
                    Ty::Scalar,
                    Some(Dimension::dimensionless()),
                ));
            }
            _ => {}
        }
        match self.scope.symbols.get(&variable.name).map(|(k, _)| *k) {
            Some(SymbolKind::Coordinate(id)) => {
                let dimension = units(&self.scope.coordinates[id.0].dimension)
                    .map(|d| d.per_time(variable.primes));
                if variable.initial {
                    if variable.primes != 1 {
                        self.errors.push(
                            Diagnostic::new(
                                ErrorCode::UnknownName,
                                span,
                                format!(
                                    "only `{0}_0` and `{0}'_0` are initial values",
                                    variable.name
                                ),
                            )
                            .with_label("no such initial value"),
                        );
                        return None;
                    }
                    return Some(self.typed(
                        Node::InitialValue { id, derivative: 1 },
                        span,
                        Ty::Scalar,
                        dimension,
                    ));
                }
                let node = Node::Coordinate {
                    id,
                    derivative: variable.primes,
                };
                Some(self.typed(node, span, Ty::Scalar, dimension))
            }
            Some(SymbolKind::Speed(id)) => {
                if self.in_speeds {
                    self.errors.push(
                        Diagnostic::new(
                            ErrorCode::SpeedInSpeeds,
                            span,
                            format!("the speed `{}` is used to define the speeds", variable.name),
                        )
                        .with_label("a speed")
                        .with_help("define each speed from the coordinates and their rates (`w1 = dot(omega(1), x1)`, `u = x'`)"),
                    );
                    return None;
                }
                if variable.initial {
                    self.errors.push(
                        Diagnostic::new(
                            ErrorCode::UnknownName,
                            span,
                            format!("`{}` is a speed: only coordinates have initial values `q_0` and `q'_0`", variable.name),
                        )
                        .with_label("no such initial value"),
                    );
                    return None;
                }
                let dimension =
                    units(&self.scope.speeds[id.0].dimension).map(|d| d.per_time(variable.primes));
                let node = Node::Speed {
                    id,
                    derivative: variable.primes,
                };
                Some(self.typed(node, span, Ty::Scalar, dimension))
            }
            Some(SymbolKind::Parameter(id)) => {
                no_primes(self, "a parameter")?;
                let dimension = units(&self.scope.parameters[id.0].dimension);
                Some(self.typed(Node::Parameter(id), span, Ty::Scalar, dimension))
            }
            Some(SymbolKind::Unknown(id)) => {
                no_primes(self, "an unknown")?;
                let dimension = units(&self.scope.unknowns[id.0].dimension);
                Some(self.typed(Node::Unknown(id), span, Ty::Scalar, dimension))
            }
            Some(SymbolKind::UnitVector(id)) => {
                no_primes(self, "a unit vector")?;
                Some(self.typed(
                    Node::UnitVector(id),
                    span,
                    Ty::Vector,
                    Some(Dimension::dimensionless()),
                ))
            }
            Some(kind) => {
                self.errors.push(
                    Diagnostic::new(
                        ErrorCode::WrongKind,
                        span,
                        format!(
                            "`{}` is {}, which has no value in an expression",
                            variable.name,
                            kind.describe()
                        ),
                    )
                    .with_label("not a value")
                    .with_help(
                        "a position is written as a vector from a point: `center G = O + l*z1`",
                    ),
                );
                None
            }
            None => self.unknown_variable(variable),
        }
    }

    fn unknown_variable(&mut self, variable: &Variable) -> Option<Typed> {
        let span = variable.span;
        if let Some(coordinate) = variable.name.strip_suffix("_0") {
            if let Some((SymbolKind::Coordinate(id), _)) = self.scope.symbols.get(coordinate) {
                let id = *id;
                if variable.primes == 0 {
                    let dimension = self.scope.coordinates[id.0].dimension.clone();
                    return Some(self.typed(
                        Node::InitialValue { id, derivative: 0 },
                        span,
                        Ty::Scalar,
                        dimension,
                    ));
                }
            }
        }
        if self.scope.silent.contains(&variable.name) {
            return None;
        }
        let mut diagnostic = Diagnostic::new(
            ErrorCode::UnknownName,
            span,
            format!("unknown name `{}`", variable.name),
        )
        .with_label("not declared")
        .with_optional_help(self.scope.suggest_value(&variable.name));
        if self.scope.tree.frame(&variable.name).is_some() {
            diagnostic.code = ErrorCode::WrongKind;
            diagnostic.message = format!(
                "`{}` is a frame, which has no value in an expression",
                variable.name
            );
            diagnostic.label = "not a value".to_string();
            diagnostic.help = Some(format!(
                "use one of the unit vectors of frame `{}`",
                variable.name
            ));
        }
        self.errors.push(diagnostic);
        None
    }

    fn sum(&mut self, terms: &[(bool, syntax::Expr)], span: Span) -> Option<Typed> {
        let mut checked = Vec::new();
        let mut failed = false;
        for (negated, term) in terms {
            match self.expr(term) {
                Some(typed) => checked.push((*negated, typed)),
                None => failed = true,
            }
        }
        if failed {
            return None;
        }
        let mut ty = Ty::Zero;
        let mut ty_source: Option<Span> = None;
        let mut dimension: Option<(Dimension, Span)> = None;
        for (_, term) in &checked {
            if term.ty != Ty::Zero {
                match ty_source {
                    Some(first) if term.ty != ty => {
                        self.errors.push(
                            Diagnostic::new(
                                ErrorCode::TypeMismatch,
                                term.expr.span,
                                format!("cannot add {} and {}", ty.name(), term.ty.name()),
                            )
                            .with_label(format!("this is {}", term.ty.name()))
                            .with_related(first, format!("this is {}", ty.name()))
                            .with_help(
                                "every term of a sum must be a scalar, or every term a vector",
                            ),
                        );
                        return None;
                    }
                    Some(_) => {}
                    None => {
                        ty = term.ty;
                        ty_source = Some(term.expr.span);
                    }
                }
            }
            if let Some(have) = &term.expr.dimension {
                match &dimension {
                    Some((first, first_span)) if first != have => {
                        self.errors.push(
                            Diagnostic::new(
                                ErrorCode::UnitMismatch,
                                term.expr.span,
                                format!("cannot add {have} to {first}: the terms of a sum must have one dimension"),
                            )
                            .with_label(format!("this is {have}"))
                            .with_related(*first_span, format!("this is {first}"))
                            .with_optional_help(missing_factor_among(have, first, &|n| self.scope.symbols.contains_key(n))),
                        );
                        return None;
                    }
                    Some(_) => {}
                    None => dimension = Some((have.clone(), term.expr.span)),
                }
            }
        }
        let kind = if ty == Ty::Vector {
            ValueKind::Vector
        } else {
            ValueKind::Scalar
        };
        let terms = checked
            .into_iter()
            .map(|(negated, mut term)| {
                set_kind(&mut term.expr, kind);
                (negated, term.expr)
            })
            .collect();
        Some(self.typed(Node::Sum(terms), span, ty, dimension.map(|(d, _)| d)))
    }

    fn product(&mut self, factors: &[(bool, syntax::Expr)], span: Span) -> Option<Typed> {
        let mut checked = Vec::new();
        let mut failed = false;
        for (divides, factor) in factors {
            if *divides && fold(factor).is_some_and(|v| v.is_zero()) {
                self.errors.push(division_by_zero(factor.span));
                failed = true;
                continue;
            }
            match self.expr(factor) {
                Some(typed) => checked.push((*divides, typed)),
                None => failed = true,
            }
        }
        if failed {
            return None;
        }
        let mut ty = Ty::Scalar;
        let mut vector_span: Option<Span> = None;
        let mut dimension = Some(Dimension::dimensionless());
        for (divides, factor) in &checked {
            if factor.ty == Ty::Vector {
                if *divides {
                    self.errors.push(
                        Diagnostic::new(
                            ErrorCode::TypeMismatch,
                            factor.expr.span,
                            "cannot divide by a vector",
                        )
                        .with_label("a vector")
                        .with_help("divide by a scalar, such as a component `dot(v, e)`"),
                    );
                    return None;
                }
                if let Some(first) = vector_span {
                    self.errors.push(
                        Diagnostic::new(ErrorCode::TypeMismatch, factor.expr.span, "cannot multiply two vectors with `*`")
                            .with_label("a second vector")
                            .with_related(first, "a first vector")
                            .with_help("write `dot(v, w)` for the scalar product or `cross(v, w)` for the vector product"),
                    );
                    return None;
                }
                vector_span = Some(factor.expr.span);
                ty = Ty::Vector;
            }
            dimension = match (&dimension, &factor.expr.dimension) {
                (Some(d), Some(f)) if *divides => Some(d.over(f)),
                (Some(d), Some(f)) => Some(d.times(f)),
                _ => None,
            };
        }
        let factors = checked
            .into_iter()
            .map(|(divides, mut factor)| {
                if factor.ty == Ty::Zero {
                    set_kind(&mut factor.expr, ValueKind::Scalar);
                }
                (divides, factor.expr)
            })
            .collect();
        Some(self.typed(Node::Product(factors), span, ty, dimension))
    }

    fn power(&mut self, base: &syntax::Expr, exponent: &syntax::Expr, span: Span) -> Option<Typed> {
        let Some(value) = fold(exponent) else {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::ExponentNotConstant,
                    exponent.span,
                    "an exponent must be a rational constant",
                )
                .with_label("not a constant")
                .with_help("write the exponent as a number or a fraction, like `x^2` or `x^(1/2)`"),
            );
            return None;
        };
        if value.is_negative() && fold(base).is_some_and(|b| b.is_zero()) {
            self.errors.push(division_by_zero(base.span));
            return None;
        }
        let base = self.expr(base)?;
        if base.ty == Ty::Vector {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::TypeMismatch,
                    base.expr.span,
                    "cannot raise a vector to a power",
                )
                .with_label("a vector")
                .with_help("write `dot(v, v)` for the square of its norm"),
            );
            return None;
        }
        let dimension = base.expr.dimension.as_ref().map(|d| d.pow(&value));
        let mut base_expr = base.expr;
        set_kind(&mut base_expr, ValueKind::Scalar);
        Some(self.typed(
            Node::Power(Box::new(base_expr), value),
            span,
            Ty::Scalar,
            dimension,
        ))
    }
}

/// "in kg·m", or "dimensionless".
pub(crate) fn in_unit(dimension: &Dimension) -> String {
    if dimension.is_dimensionless() {
        "dimensionless".to_string()
    } else {
        format!("in {dimension}")
    }
}

pub(crate) fn division_by_zero(span: Span) -> Diagnostic {
    Diagnostic::new(ErrorCode::DivisionByZero, span, "division by zero")
        .with_label("this is zero")
        .with_help("a divisor must not be zero")
}

/// Gives a literal `0` (or a sum of them) the kind its place expects.
pub(crate) fn set_kind(expr: &mut Expr, kind: ValueKind) {
    match &mut expr.node {
        Node::Number(_) => expr.kind = kind,
        Node::Negate(inner) => {
            set_kind(inner, kind);
            expr.kind = kind;
        }
        Node::Sum(terms) => {
            for (_, term) in terms.iter_mut() {
                set_kind(term, kind);
            }
            expr.kind = kind;
        }
        _ => {}
    }
}
