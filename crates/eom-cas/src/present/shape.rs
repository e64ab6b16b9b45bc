//! [`Shape`], the presentation tree: the form in which an expression is
//! printed, as opposed to [`Expr`], the form in which it is computed with.
//!
//! A shape is plain data; printers (text, LaTeX, the model syntax) walk it.
//! Numbers in a shape are non-negative: signs are explicit [`Shape::Neg`]
//! nodes, so a printer shows "C − A" for `Sum[C, Neg(A)]`.

use std::fmt;

use num_traits::Signed;

use crate::{Expr, Rational, Symbol};

/// A presentation tree.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Shape {
    /// A non-negative rational.
    Number(Rational),
    /// A symbol.
    Symbol(Symbol),
    /// A sum; negative terms are `Neg` children.
    Sum(Vec<Shape>),
    /// A negation (a minus sign).
    Neg(Box<Shape>),
    /// A product, factors in printing order.
    Product(Vec<Shape>),
    /// An integer power, exponent ≥ 2.
    Power(Box<Shape>, i32),
    /// A fraction.
    Quotient(Box<Shape>, Box<Shape>),
    /// The sine of an angle.
    Sin(Box<Shape>),
    /// The cosine of an angle.
    Cos(Box<Shape>),
    /// The principal root of the given index (2 for a square root).
    Root(Box<Shape>, u32),
}

impl Shape {
    /// A symbol leaf.
    pub fn symbol(s: Symbol) -> Shape {
        Shape::Symbol(s)
    }

    /// A parameter leaf.
    pub fn param(name: &str) -> Shape {
        Shape::Symbol(Symbol::param(name))
    }

    /// A coordinate derivative leaf.
    pub fn coord(name: &str, order: u32) -> Shape {
        Shape::Symbol(Symbol::coord(name, order))
    }

    /// An integer leaf (negative integers become `Neg`).
    pub fn int(i: i64) -> Shape {
        Shape::number(Rational::from_integer(i.into()))
    }

    /// A rational leaf, with its sign as a `Neg` node.
    pub fn number(r: Rational) -> Shape {
        if r.is_negative() {
            Shape::Neg(Box::new(Shape::Number(-r)))
        } else {
            Shape::Number(r)
        }
    }

    /// `self^exp` (exponent 1 gives `self`).
    pub fn pow(self, exp: i32) -> Shape {
        if exp == 1 {
            self
        } else {
            Shape::Power(Box::new(self), exp)
        }
    }

    /// The negation, folding double negation.
    pub fn negate(self) -> Shape {
        match self {
            Shape::Neg(inner) => *inner,
            other => Shape::Neg(Box::new(other)),
        }
    }

    /// Whether this is a `Neg` node.
    pub fn is_negative(&self) -> bool {
        matches!(self, Shape::Neg(_))
    }

    /// The value of the shape in canonical form: what the printed formula
    /// means. `None` when the shape divides by zero.
    pub fn value(&self) -> Option<Expr> {
        Some(match self {
            Shape::Number(r) => Expr::rational(r.clone()),
            Shape::Symbol(s) => Expr::symbol(s.clone()),
            Shape::Sum(terms) => {
                let values = terms
                    .iter()
                    .map(Shape::value)
                    .collect::<Option<Vec<Expr>>>()?;
                Expr::sum(&values)
            }
            Shape::Neg(inner) => inner.value()?.neg(),
            Shape::Product(factors) => {
                let mut acc = Expr::one();
                for f in factors {
                    acc = acc.mul(&f.value()?);
                }
                acc
            }
            Shape::Power(base, e) => base.value()?.powi(*e)?,
            Shape::Quotient(n, d) => n.value()?.div(&d.value()?)?,
            Shape::Sin(a) => a.value()?.sin(),
            Shape::Cos(a) => a.value()?.cos(),
            Shape::Root(base, index) => base
                .value()?
                .pow(&Rational::new(1.into(), (*index).into()))?,
        })
    }

    /// The number of arithmetic operations a reader sees (each `+`, `−`,
    /// `×`, `/`, power and function counted once).
    pub fn operation_count(&self) -> usize {
        match self {
            Shape::Number(_) | Shape::Symbol(_) => 0,
            Shape::Sum(ts) | Shape::Product(ts) => {
                ts.len().saturating_sub(1) + ts.iter().map(Shape::operation_count).sum::<usize>()
            }
            Shape::Neg(x) => 1 + x.operation_count(),
            Shape::Power(x, _) | Shape::Sin(x) | Shape::Cos(x) | Shape::Root(x, _) => {
                1 + x.operation_count()
            }
            Shape::Quotient(a, b) => 1 + a.operation_count() + b.operation_count(),
        }
    }
}

/// Binding strength, for parentheses in the model syntax.
fn precedence(s: &Shape) -> u8 {
    match s {
        Shape::Sum(_) => 1,
        Shape::Neg(_) => 2,
        Shape::Product(_) | Shape::Quotient(..) => 3,
        Shape::Number(r) if !r.is_integer() => 3,
        Shape::Power(..) => 4,
        _ => 5,
    }
}

fn write_at(f: &mut fmt::Formatter<'_>, s: &Shape, min: u8) -> fmt::Result {
    if precedence(s) < min {
        write!(f, "({s})")
    } else {
        write!(f, "{s}")
    }
}

/// The model language's expression syntax, which its parser reads back.
impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Shape::Number(r) => {
                if r.is_integer() {
                    write!(f, "{}", r.numer())
                } else {
                    write!(f, "{}/{}", r.numer(), r.denom())
                }
            }
            Shape::Symbol(s) => write!(f, "{s}"),
            Shape::Sum(terms) => {
                for (i, t) in terms.iter().enumerate() {
                    match (i, t) {
                        (0, Shape::Neg(inner)) => {
                            write!(f, "-")?;
                            write_at(f, inner, 3)?;
                        }
                        (0, t) => write_at(f, t, 2)?,
                        (_, Shape::Neg(inner)) => {
                            write!(f, " - ")?;
                            write_at(f, inner, 3)?;
                        }
                        (_, t) => {
                            write!(f, " + ")?;
                            write_at(f, t, 2)?;
                        }
                    }
                }
                if terms.is_empty() {
                    write!(f, "0")?;
                }
                Ok(())
            }
            Shape::Neg(inner) => {
                write!(f, "-")?;
                write_at(f, inner, 3)
            }
            Shape::Product(factors) => {
                for (i, x) in factors.iter().enumerate() {
                    if i > 0 {
                        write!(f, "*")?;
                    }
                    write_at(f, x, 4)?;
                }
                if factors.is_empty() {
                    write!(f, "1")?;
                }
                Ok(())
            }
            Shape::Power(base, e) => {
                write_at(f, base, 5)?;
                if *e < 0 {
                    write!(f, "^({e})")
                } else {
                    write!(f, "^{e}")
                }
            }
            Shape::Quotient(n, d) => {
                write_at(f, n, 3)?;
                write!(f, "/")?;
                write_at(f, d, 4)
            }
            Shape::Sin(a) => write!(f, "sin({a})"),
            Shape::Cos(a) => write!(f, "cos({a})"),
            Shape::Root(b, 2) => write!(f, "sqrt({b})"),
            Shape::Root(b, i) => {
                write_at(f, b, 5)?;
                write!(f, "^(1/{i})")
            }
        }
    }
}
