//! The value of a constant expression in `values` and `initial`
//! (`lambda = pi/10`, `h = sqrt(2)/2`): exact where it is rational, and
//! otherwise the exact rational of its double-precision value, so that a
//! simulation sees every digit a double holds.

use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use crate::source::Span;
use crate::syntax::{Expr, ExprKind};

/// Why an expression has no constant value: where, and what.
pub(crate) struct NotConstant {
    pub span: Span,
    pub why: &'static str,
}

/// A value while folding: exact, or a double once anything irrational
/// entered.
#[derive(Clone)]
enum Folded {
    Exact(BigRational),
    Float(f64),
}

impl Folded {
    fn float(&self) -> f64 {
        match self {
            Folded::Exact(r) => r.to_f64().unwrap_or(f64::NAN),
            Folded::Float(x) => *x,
        }
    }
}

/// The value of `e`, which may use numbers, `pi`, `+ - * / ^`, `sqrt`,
/// `sin`, `cos` and `tan`, and nothing else.
pub(crate) fn constant_value(e: &Expr) -> Result<BigRational, NotConstant> {
    match fold(e)? {
        Folded::Exact(r) => Ok(r),
        Folded::Float(x) => BigRational::from_float(x).ok_or(NotConstant {
            span: e.span,
            why: "this value is not a finite number",
        }),
    }
}

fn fold(e: &Expr) -> Result<Folded, NotConstant> {
    let fail = |why| NotConstant { span: e.span, why };
    Ok(match &e.kind {
        ExprKind::Number { value, .. } => Folded::Exact(value.clone()),
        ExprKind::Variable(v) if v.name == "pi" && v.primes == 0 && !v.initial => {
            Folded::Float(std::f64::consts::PI)
        }
        ExprKind::Variable(_) | ExprKind::All => {
            return Err(fail(
                "a value is a constant: numbers, `pi` and functions of them",
            ))
        }
        ExprKind::Negate(x) => match fold(x)? {
            Folded::Exact(r) => Folded::Exact(-r),
            Folded::Float(f) => Folded::Float(-f),
        },
        ExprKind::Sum(terms) => {
            let mut total = Folded::Exact(BigRational::zero());
            for (minus, t) in terms {
                let t = fold(t)?;
                total = match (total, t) {
                    (Folded::Exact(a), Folded::Exact(b)) => {
                        Folded::Exact(if *minus { a - b } else { a + b })
                    }
                    (a, b) => {
                        let (a, b) = (a.float(), b.float());
                        Folded::Float(if *minus { a - b } else { a + b })
                    }
                };
            }
            total
        }
        ExprKind::Product(factors) => {
            let mut total = Folded::Exact(BigRational::one());
            for (divides, f) in factors {
                let f = fold(f)?;
                total = match (total, f) {
                    (Folded::Exact(_), Folded::Exact(b)) if *divides && b.is_zero() => {
                        return Err(fail("this value divides by zero"))
                    }
                    (Folded::Exact(a), Folded::Exact(b)) => {
                        Folded::Exact(if *divides { a / b } else { a * b })
                    }
                    (a, b) => {
                        let (a, b) = (a.float(), b.float());
                        Folded::Float(if *divides { a / b } else { a * b })
                    }
                };
            }
            total
        }
        ExprKind::Power(base, exponent) => {
            let (base, exponent) = (fold(base)?, fold(exponent)?);
            match (&base, &exponent) {
                (Folded::Exact(b), Folded::Exact(k))
                    if k.is_integer() && k.abs() <= BigRational::from_integer(64.into()) =>
                {
                    let k = k.to_integer().to_i32().expect("bounded above");
                    if b.is_zero() && k < 0 {
                        return Err(fail("this value divides by zero"));
                    }
                    Folded::Exact(pow(b, k))
                }
                _ => Folded::Float(base.float().powf(exponent.float())),
            }
        }
        ExprKind::Call {
            function,
            args,
            point,
        } => {
            let [x] = args.as_slice() else {
                return Err(fail("a function of a value takes one argument"));
            };
            if point.is_some() {
                return Err(fail("a function of a value takes one argument"));
            }
            let x = fold(x)?.float();
            Folded::Float(match function.text.as_str() {
                "sqrt" => x.sqrt(),
                "sin" => x.sin(),
                "cos" => x.cos(),
                "tan" => x.tan(),
                _ => return Err(fail("a value may use sqrt, sin, cos and tan only")),
            })
        }
    })
}

fn pow(b: &BigRational, k: i32) -> BigRational {
    let p = num_traits::pow(b.clone(), k.unsigned_abs() as usize);
    if k < 0 {
        BigRational::one() / p
    } else {
        p
    }
}
