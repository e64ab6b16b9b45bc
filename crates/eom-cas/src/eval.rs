//! Numeric evaluation of an expression at given values of its symbols, in
//! f64. Used by tests and cross-checks; never inside a derivation.

use crate::atom::{Angle, Atom, Symbol};
use crate::poly::Poly;
use crate::{Expr, Rational};

/// Why an expression could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// No value was given for this symbol.
    Unbound(Symbol),
}

impl std::fmt::Display for EvalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EvalError::Unbound(s) => write!(f, "no value for `{s}`"),
        }
    }
}

impl std::error::Error for EvalError {}

/// A rational as the nearest f64 (through the quotient of the two big
/// integers' f64 values, exact for small ones).
pub fn rational_to_f64(r: &Rational) -> f64 {
    r.to_f64()
}

impl Expr {
    /// The value at `value(symbol)`; π defaults to `std::f64::consts::PI`.
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, EvalError> {
        let mut out = eval_poly(&self.num, value)?;
        for (f, k) in &self.den {
            out /= eval_poly(f, value)?.powi(*k as i32);
        }
        Ok(out)
    }
}

fn eval_poly(p: &Poly, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, EvalError> {
    let mut sum = 0.0;
    for t in p.terms() {
        let mut product = rational_to_f64(&t.coef);
        for (atom, e) in t.mono.factors() {
            product *= eval_atom(atom, value)?.powi(*e);
        }
        sum += product;
    }
    Ok(sum)
}

fn eval_atom(atom: &Atom, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, EvalError> {
    Ok(match atom {
        Atom::Symbol(s) => symbol_value(s, value)?,
        Atom::Sin(a) => eval_angle(a, value)?.sin(),
        Atom::Cos(a) => eval_angle(a, value)?.cos(),
        Atom::Root { base, index } => {
            let b = base.eval(value)?;
            if *index == 2 {
                b.sqrt()
            } else if *index == 3 {
                b.cbrt()
            } else {
                b.powf(1.0 / *index as f64)
            }
        }
    })
}

fn symbol_value(s: &Symbol, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, EvalError> {
    match value(s) {
        Some(v) => Ok(v),
        None if *s == Symbol::Pi => Ok(std::f64::consts::PI),
        None => Err(EvalError::Unbound(s.clone())),
    }
}

fn eval_angle(a: &Angle, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, EvalError> {
    match a {
        Angle::Symbol(s) => symbol_value(s, value),
        Angle::Opaque(e) => e.eval(value),
    }
}
