//! The expressions of checks and approximations evaluated: ordinary scalars
//! and vectors, with derived quantities (`omega(F)`, `H(O)`) taken from
//! whoever knows them.

use eom_cas::Expr;
use eom_frames::Vector;

use crate::model::{Function, Model, ModelExpr, Quantity};

/// A scalar or a vector.
#[derive(Clone, Debug)]
pub enum Value {
    /// A scalar.
    Scalar(Expr),
    /// A vector.
    Vector(Vector),
}

impl Value {
    /// The vector, when it is one (a scalar zero counts as the zero vector).
    pub fn into_vector(self) -> Option<Vector> {
        match self {
            Value::Vector(v) => Some(v),
            Value::Scalar(s) if s.is_zero() => Some(Vector::zero()),
            Value::Scalar(_) => None,
        }
    }

    pub(crate) fn into_scalar(self) -> Option<Expr> {
        match self {
            Value::Scalar(s) => Some(s),
            Value::Vector(_) => None,
        }
    }
}

/// Evaluates an expression that mentions no derived quantity.
pub fn evaluate_plain(model: &Model, e: &ModelExpr) -> Option<Value> {
    evaluate(model, e, &|_| None)
}

pub(crate) fn evaluate(
    model: &Model,
    e: &ModelExpr,
    quantity: &dyn Fn(&Quantity) -> Option<Value>,
) -> Option<Value> {
    let tree = &model.tree;
    let go = |x: &ModelExpr| evaluate(model, x, quantity);
    Some(match e {
        ModelExpr::Scalar(s) => Value::Scalar(s.clone()),
        ModelExpr::Vector(v) => Value::Vector(v.clone()),
        ModelExpr::Quantity(q) => quantity(q)?,
        ModelExpr::Neg(a) => match go(a)? {
            Value::Scalar(s) => Value::Scalar(s.neg()),
            Value::Vector(v) => Value::Vector(v.neg()),
        },
        ModelExpr::Add(a, b) | ModelExpr::Sub(a, b) => {
            let sign = if matches!(e, ModelExpr::Sub(..)) {
                -1
            } else {
                1
            };
            match (go(a)?, go(b)?) {
                (Value::Scalar(x), Value::Scalar(y)) => {
                    Value::Scalar(x.add(&y.mul(&Expr::int(sign))))
                }
                (x, y) => {
                    let (x, y) = (x.into_vector()?, y.into_vector()?);
                    Value::Vector(x.add(&y.scale(&Expr::int(sign))))
                }
            }
        }
        ModelExpr::Mul(a, b) => match (go(a)?, go(b)?) {
            (Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(x.mul(&y)),
            (Value::Scalar(x), Value::Vector(v)) | (Value::Vector(v), Value::Scalar(x)) => {
                Value::Vector(v.scale(&x))
            }
            (Value::Vector(_), Value::Vector(_)) => return None,
        },
        ModelExpr::Div(a, b) => {
            let d = go(b)?.into_scalar()?;
            match go(a)? {
                Value::Scalar(x) => Value::Scalar(x.div(&d)?),
                Value::Vector(v) => Value::Vector(v.scale(&d.recip()?)),
            }
        }
        ModelExpr::Pow(a, r) => Value::Scalar(go(a)?.into_scalar()?.pow(r)?),
        ModelExpr::Dot(a, b) => {
            Value::Scalar(tree.dot(&go(a)?.into_vector()?, &go(b)?.into_vector()?))
        }
        ModelExpr::Cross(a, b) => {
            Value::Vector(tree.cross(&go(a)?.into_vector()?, &go(b)?.into_vector()?))
        }
        ModelExpr::Function(f, a) => {
            let x = go(a)?.into_scalar()?;
            Value::Scalar(match f {
                Function::Sin => x.sin(),
                Function::Cos => x.cos(),
                Function::Tan => x.tan()?,
                Function::Sqrt => x.sqrt(),
            })
        }
    })
}
