//! Calls: the functions `sin cos tan sqrt dot cross` and the derived
//! quantities `omega alpha v a H D p T V`, with their arity, argument kinds
//! and dimensions.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode};
use crate::expressions::{ExprChecker, Slot, Ty, Typed};
use crate::model::{Derived, Function, Node, ValueKind};
use crate::source::Span;
use crate::syntax::{self, ExprKind, Ident};
use crate::units::Dimension;

/// The functions and derived quantities a call may name.
const FUNCTIONS: &[&str] = &[
    "sin", "cos", "tan", "sqrt", "dot", "cross", "omega", "alpha", "v", "a", "H", "D", "p", "T",
    "V",
];

impl ExprChecker<'_> {
    pub(crate) fn call(
        &mut self,
        function: &Ident,
        args: &[syntax::Expr],
        span: Span,
    ) -> Option<Typed> {
        let name = function.text.as_str();
        let arity = match name {
            "dot" | "cross" => 2,
            _ => 1,
        };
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
        if args.len() != arity {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::WrongArity,
                    span,
                    format!(
                        "`{name}` takes {arity} argument{}, but {} {} given",
                        if arity == 1 { "" } else { "s" },
                        args.len(),
                        if args.len() == 1 { "is" } else { "are" }
                    ),
                )
                .with_label("wrong number of arguments"),
            );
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
            _ => self.derived(function, &args[0], span),
        }
    }

    fn derived(&mut self, function: &Ident, arg: &syntax::Expr, span: Span) -> Option<Typed> {
        let name = function.text.as_str();
        if !self.allow_derived {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::DerivedOutsideCheck,
                    span,
                    format!("the derived quantity `{name}(...)` can only be used in `approximate` and `check`"),
                )
                .with_label("derived quantity")
                .with_help("loads and positions are written with parameters, coordinates and unit vectors"),
            );
            return None;
        }
        let argument = match &arg.kind {
            ExprKind::Variable(v) if v.primes == 0 && !v.initial => Some(v.name.clone()),
            ExprKind::Number { text, .. } if text.bytes().all(|b| b.is_ascii_digit()) => {
                Some(text.clone())
            }
            _ => None,
        };
        let expects = match name {
            "omega" | "alpha" => "a frame",
            "p" | "T" | "V" => "a body (its frame's name)",
            _ => "a point",
        };
        let Some(argument) = argument else {
            self.errors.push(
                Diagnostic::new(
                    ErrorCode::WrongKind,
                    arg.span,
                    format!("the argument of `{name}` must be {expects}"),
                )
                .with_label(format!("{expects} is expected here")),
            );
            return None;
        };
        let ident = Ident {
            text: argument,
            span: arg.span,
        };
        let per_s = |d: Dimension, n: u32| Some(d.per_time(n));
        let (derived, ty, dimension) = match name {
            "omega" | "alpha" => {
                let frame = self.report(self.scope.frame(&ident))?;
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
            "p" | "T" | "V" => {
                let frame = self.report(self.scope.frame(&ident))?;
                if self.scope.body_frame.is_some_and(|b| b != frame) {
                    self.errors.push(
                        Diagnostic::new(ErrorCode::WrongKind, arg.span, format!("frame `{}` carries no body", ident.text))
                            .with_label("not a body")
                            .with_help("a body is named by the frame it is attached to, as in `body 1 { ... }`"),
                    );
                    return None;
                }
                match name {
                    "p" => (
                        Derived::LinearMomentum(frame),
                        Ty::Vector,
                        per_s(Dimension::new(1, 1, 0), 1),
                    ),
                    "T" => (
                        Derived::KineticEnergy(frame),
                        Ty::Scalar,
                        per_s(Dimension::inertia(), 2),
                    ),
                    _ => (
                        Derived::PotentialEnergy(frame),
                        Ty::Scalar,
                        per_s(Dimension::inertia(), 2),
                    ),
                }
            }
            _ => {
                let point = self.report(self.scope.point(&ident))?;
                match name {
                    "v" => (
                        Derived::Velocity(point),
                        Ty::Vector,
                        per_s(Dimension::length(), 1),
                    ),
                    "a" => (
                        Derived::Acceleration(point),
                        Ty::Vector,
                        per_s(Dimension::length(), 2),
                    ),
                    "H" => (
                        Derived::AngularMomentum(point),
                        Ty::Vector,
                        per_s(Dimension::inertia(), 1),
                    ),
                    _ => (
                        Derived::DynamicMoment(point),
                        Ty::Vector,
                        per_s(Dimension::inertia(), 2),
                    ),
                }
            }
        };
        Some(self.typed(Node::Derived(derived), span, ty, dimension))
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
