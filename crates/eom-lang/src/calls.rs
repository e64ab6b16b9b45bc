//! Calls: the functions `sin cos tan sqrt dot cross` and the derived
//! quantities `omega alpha v a r H D p T V`, with their arity, argument kinds
//! and dimensions, and the sets of bodies (`T(1, 2)`, `H(O; all)`) some of
//! them take.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode};
use crate::expressions::{Derivable, ExprChecker, Slot, Ty, Typed};
use crate::model::{BodyId, BodySet, Derived, Function, Node, ValueKind};
use crate::source::Span;
use crate::syntax::{self, ExprKind, Ident};
use crate::units::Dimension;

/// The functions and derived quantities a call may name.
const FUNCTIONS: &[&str] = &[
    "sin", "cos", "tan", "sqrt", "dot", "cross", "omega", "alpha", "v", "a", "r", "H", "D", "p",
    "T", "V",
];

/// The derived quantities that loads and `speeds` may use.
const KINEMATIC: &[&str] = &["omega", "v", "r"];

/// "1 argument", "2 arguments".
fn arguments(n: usize) -> String {
    format!("{n} argument{}", if n == 1 { "" } else { "s" })
}

/// "1 is given", "2 are given".
fn given(n: usize) -> String {
    format!("{n} {} given", if n == 1 { "is" } else { "are" })
}

impl ExprChecker<'_> {
    pub(crate) fn call(
        &mut self,
        function: &Ident,
        point: Option<&syntax::Expr>,
        args: &[syntax::Expr],
        span: Span,
    ) -> Option<Typed> {
        let name = function.text.as_str();
        if !FUNCTIONS.contains(&name) {
            let help = match self.scope.symbols.get(name) {
                Some((kind, _)) => Some(format!(
                    "`{name}` is {}, not a function: multiplication is written `{name}*(...)`",
                    kind.describe()
                )),
                None => closest_name(name, FUNCTIONS.iter().copied())
                    .map(|n| format!("did you mean `{n}`?")),
            };
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::UnknownFunction,
                    function.span,
                    format!("unknown function `{name}`"),
                )
                .with_label("not a function or derived quantity")
                .with_optional_help(
                    help.or_else(|| Some(format!("the functions are {}", FUNCTIONS.join(", ")))),
                ),
            );
            return None;
        }
        if let Some(problem) = arity_problem(name, point.is_some(), args.len()) {
            let mut diagnostic = Diagnostic::new(ErrorCode::WrongArity, span, problem)
                .with_label("wrong number of arguments");
            if point.is_some() && !matches!(name, "H" | "D") {
                diagnostic = diagnostic.with_help(
                    "a `;` only separates the point of `H` and `D` from their bodies: `H(O; 1, 2)`",
                );
            } else if matches!(name, "H" | "D") {
                diagnostic = diagnostic.with_help(format!(
                    "separate the point from the bodies with `;`: `{name}(O; 1, 2)`"
                ));
            }
            self.errors.push(diagnostic);
            return None;
        }
        match name {
            "sin" | "cos" | "tan" | "sqrt" => {
                let what = format!("the argument of `{name}`");
                let dimension = if name == "sqrt" {
                    None
                } else {
                    Some(Dimension::dimensionless())
                };
                let slot = Slot {
                    what: &what,
                    kind: ValueKind::Scalar,
                    dimension,
                };
                let arg = self.slot(&args[0], &slot)?;
                let (function, dimension) = match name {
                    "sin" => (Function::Sin, Some(Dimension::dimensionless())),
                    "cos" => (Function::Cos, Some(Dimension::dimensionless())),
                    "tan" => (Function::Tan, Some(Dimension::dimensionless())),
                    _ => {
                        let half = BigRational::new(BigInt::one(), BigInt::from(2));
                        (Function::Sqrt, arg.dimension.as_ref().map(|d| d.pow(&half)))
                    }
                };
                Some(self.typed(
                    Node::Function(function, vec![arg]),
                    span,
                    Ty::Scalar,
                    dimension,
                ))
            }
            "dot" | "cross" => {
                let what = format!("an argument of `{name}`");
                let slot = Slot {
                    what: &what,
                    kind: ValueKind::Vector,
                    dimension: None,
                };
                let left = self.slot(&args[0], &slot);
                let right = self.slot(&args[1], &slot);
                let (left, right) = (left?, right?);
                let dimension = match (&left.dimension, &right.dimension) {
                    (Some(l), Some(r)) => Some(l.times(r)),
                    _ => None,
                };
                let (function, ty) = if name == "dot" {
                    (Function::Dot, Ty::Scalar)
                } else {
                    (Function::Cross, Ty::Vector)
                };
                Some(self.typed(
                    Node::Function(function, vec![left, right]),
                    span,
                    ty,
                    dimension,
                ))
            }
            _ => self.derived(function, point, args, span),
        }
    }

    fn derived(
        &mut self,
        function: &Ident,
        point: Option<&syntax::Expr>,
        args: &[syntax::Expr],
        span: Span,
    ) -> Option<Typed> {
        let name = function.text.as_str();
        let kinematic = KINEMATIC.contains(&name);
        let allowed = match self.derivable {
            Derivable::Everything => true,
            Derivable::Kinematic => kinematic,
            Derivable::Nothing => false,
        };
        if !allowed {
            let (message, help) = match (self.derivable, kinematic) {
                (Derivable::Kinematic, _) => (
                    format!("the derived quantity `{name}(...)` cannot be used in a load or a speed"),
                    "loads and speeds may use `omega(F)`, `v(P)`, `v(P, B)` and `r(P, Q)`; the others belong in `approximate` and `check`",
                ),
                (_, true) => (
                    format!("the derived quantity `{name}(...)` can only be used in loads, `speeds`, `approximate` and `check`"),
                    "positions and mass data are written with parameters, coordinates and unit vectors",
                ),
                _ => (
                    format!("the derived quantity `{name}(...)` can only be used in `approximate` and `check`"),
                    "loads and positions are written with parameters, coordinates and unit vectors",
                ),
            };
            self.errors.push(
                Diagnostic::new(ErrorCode::DerivedOutsideCheck, span, message)
                    .with_label("derived quantity")
                    .with_help(help),
            );
            return None;
        }
        let per_s = |d: Dimension, n: u32| Some(d.per_time(n));
        let (derived, ty, dimension) = match name {
            "omega" | "alpha" => {
                let frame = self.frame_argument(name, &args[0])?;
                if name == "omega" {
                    (
                        Derived::AngularVelocity(frame),
                        Ty::Vector,
                        per_s(Dimension::dimensionless(), 1),
                    )
                } else {
                    (
                        Derived::AngularAcceleration(frame),
                        Ty::Vector,
                        per_s(Dimension::dimensionless(), 2),
                    )
                }
            }
            "v" => {
                let point = self.point_argument(name, &args[0]);
                let body = match args.get(1) {
                    Some(body) => Some(self.body_argument(name, body)?),
                    None => None,
                };
                (
                    Derived::Velocity(point?, body),
                    Ty::Vector,
                    per_s(Dimension::length(), 1),
                )
            }
            "a" => (
                Derived::Acceleration(self.point_argument(name, &args[0])?),
                Ty::Vector,
                per_s(Dimension::length(), 2),
            ),
            "r" => {
                let to = self.point_argument(name, &args[0]);
                let from = self.point_argument(name, &args[1]);
                (
                    Derived::Position(to?, from?),
                    Ty::Vector,
                    Some(Dimension::length()),
                )
            }
            "H" | "D" => {
                let (at, bodies) = match point {
                    Some(at) => (self.point_argument(name, at), self.body_set(name, args)),
                    None => (self.point_argument(name, &args[0]), Some(BodySet::All)),
                };
                let (at, bodies) = (at?, bodies?);
                if name == "H" {
                    (
                        Derived::AngularMomentum(at, bodies),
                        Ty::Vector,
                        per_s(Dimension::inertia(), 1),
                    )
                } else {
                    (
                        Derived::DynamicMoment(at, bodies),
                        Ty::Vector,
                        per_s(Dimension::inertia(), 2),
                    )
                }
            }
            _ => {
                let bodies = self.body_set(name, args)?;
                match name {
                    "p" => (
                        Derived::LinearMomentum(bodies),
                        Ty::Vector,
                        per_s(Dimension::new(1, 1, 0), 1),
                    ),
                    "T" => (
                        Derived::KineticEnergy(bodies),
                        Ty::Scalar,
                        per_s(Dimension::inertia(), 2),
                    ),
                    _ => (
                        Derived::PotentialEnergy(bodies),
                        Ty::Scalar,
                        per_s(Dimension::inertia(), 2),
                    ),
                }
            }
        };
        Some(self.typed(Node::Derived(derived), span, ty, dimension))
    }

    /// The name an argument is (`G`, `1`), or the error that it is not one.
    fn name_argument(
        &mut self,
        function: &str,
        arg: &syntax::Expr,
        expects: &str,
    ) -> Option<Ident> {
        let argument = match &arg.kind {
            ExprKind::Variable(v) if v.primes == 0 && !v.initial => Some(v.name.clone()),
            ExprKind::Number { text, .. } if text.bytes().all(|b| b.is_ascii_digit()) => {
                Some(text.clone())
            }
            _ => None,
        };
        let Some(argument) = argument else {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::WrongKind,
                    arg.span,
                    format!("an argument of `{function}` must be {expects}"),
                )
                .with_label(format!("{expects} is expected here")),
            );
            return None;
        };
        Some(Ident {
            text: argument,
            span: arg.span,
        })
    }

    fn frame_argument(
        &mut self,
        function: &str,
        arg: &syntax::Expr,
    ) -> Option<crate::model::FrameId> {
        let ident = self.name_argument(function, arg, "a frame")?;
        self.report(self.scope.frame(&ident))
    }

    fn point_argument(
        &mut self,
        function: &str,
        arg: &syntax::Expr,
    ) -> Option<crate::model::PointId> {
        let ident = self.name_argument(function, arg, "a point")?;
        self.report(self.scope.point(&ident))
    }

    fn body_argument(&mut self, function: &str, arg: &syntax::Expr) -> Option<BodyId> {
        let ident = self.name_argument(function, arg, "a body (its frame's name) or a particle")?;
        self.report(self.scope.body(&ident))
    }

    /// `1, 2` or `all`: each body once.
    fn body_set(&mut self, function: &str, args: &[syntax::Expr]) -> Option<BodySet> {
        if let Some(all) = args.iter().find(|a| matches!(a.kind, ExprKind::All)) {
            if args.len() == 1 {
                return Some(BodySet::All);
            }
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::WrongKind,
                    all.span,
                    "`all` is every body: it stands alone in a set of bodies",
                )
                .with_label("`all` among other bodies")
                .with_help(format!("write `{function}(all)`, or list the bodies")),
            );
            return None;
        }
        let mut bodies = Vec::new();
        let mut seen: HashMap<BodyId, Span> = HashMap::new();
        let mut ok = true;
        for arg in args {
            match self.body_argument(function, arg) {
                Some(body) => {
                    if let Some(first) = seen.get(&body) {
                        self.errors.push(listed_twice(arg.span, *first));
                        ok = false;
                    } else {
                        seen.insert(body, arg.span);
                        bodies.push(body);
                    }
                }
                None => ok = false,
            }
        }
        ok.then_some(BodySet::Some(bodies))
    }

    /// Unwraps a lookup, reporting its error (if it is not a silent one).
    pub(crate) fn report<T>(&mut self, lookup: Result<T, Option<Diagnostic>>) -> Option<T> {
        match lookup {
            Ok(value) => Some(value),
            Err(diagnostic) => {
                self.errors.extend(diagnostic);
                None
            }
        }
    }
}

/// A body named a second time in one set.
pub(crate) fn listed_twice(span: Span, first: Span) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::BodyListedTwice,
        span,
        "a body is listed twice in one set of bodies",
    )
    .with_label("listed again here")
    .with_related(first, "first listed here")
    .with_help("name each body once")
}

/// What is wrong with the number of arguments of a call, if anything:
/// `has_point` when a `;` follows the first argument (which is then not
/// counted in `args`).
fn arity_problem(name: &str, has_point: bool, args: usize) -> Option<String> {
    let total = args + usize::from(has_point);
    let fixed = |n: usize| {
        (has_point || args != n)
            .then(|| format!("`{name}` takes {}, but {}", arguments(n), given(total)))
    };
    match name {
        "dot" | "cross" | "r" => fixed(2),
        "v" => (has_point || !(1..=2).contains(&args)).then(|| {
            format!(
                "`v` takes a point, or a point and a body, but {}",
                given(total)
            )
        }),
        "H" | "D" => match (has_point, args) {
            (true, 1..) | (false, 1) => None,
            _ => Some(format!(
                "`{name}` takes a point, or a point, `;` and bodies, but {}",
                given(total)
            )),
        },
        "p" | "T" | "V" => (has_point || args == 0).then(|| {
            format!(
                "`{name}` takes bodies (or `all`), but {}",
                if has_point {
                    "a point and `;` are given".to_string()
                } else {
                    "none is given".to_string()
                }
            )
        }),
        _ => fixed(1),
    }
}
