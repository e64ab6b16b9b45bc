//! Substitution of expressions for symbols, rebuilding the canonical form.
//!
//! Replacing θ by θ₀ inside sin θ recomputes sin θ₀ through the expansion
//! rules, so the result is canonical again; atoms that do not mention a
//! replaced symbol are kept as they are.

use crate::atom::{Angle, Atom, Symbol};
use crate::poly::{Monomial, Poly};
use crate::{Expr, Rational};

/// The error when a substitution divides by zero (x/y with y := 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DivisionByZero;

impl std::fmt::Display for DivisionByZero {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the substitution makes a denominator vanish")
    }
}

impl std::error::Error for DivisionByZero {}

impl Expr {
    /// Replaces every symbol `s` for which `value(s)` is `Some(e)` by `e`.
    pub fn substitute(
        &self,
        value: &dyn Fn(&Symbol) -> Option<Expr>,
    ) -> Result<Expr, DivisionByZero> {
        let num = substitute_poly(&self.num, value)?;
        let mut den = Expr::one();
        for (f, k) in &self.den {
            let f = substitute_poly(f, value)?;
            den = den.mul(&f.powi(*k as i32).ok_or(DivisionByZero)?);
        }
        num.div(&den).ok_or(DivisionByZero)
    }

    /// Replaces one symbol by an expression.
    pub fn subst(&self, symbol: &Symbol, by: &Expr) -> Result<Expr, DivisionByZero> {
        if !self.mentions(symbol) {
            return Ok(self.clone());
        }
        self.substitute(&|s| (s == symbol).then(|| by.clone()))
    }
}

/// The terms rebuilt one by one and summed at once (adding each to a
/// growing sum would merge it again every time, quadratic in the number of
/// terms); a term with nothing replaced is kept as it is.
fn substitute_poly(
    p: &Poly,
    value: &dyn Fn(&Symbol) -> Option<Expr>,
) -> Result<Expr, DivisionByZero> {
    let mut pieces = Vec::with_capacity(p.terms().len());
    for t in p.terms() {
        let mut kept = Vec::new();
        let mut product: Option<Expr> = None;
        for (atom, e) in t.mono.factors() {
            match substitute_atom(atom, value)? {
                None => kept.push((atom.clone(), *e)),
                Some(replaced) => {
                    let power = replaced.powi(*e).ok_or(DivisionByZero)?;
                    product = Some(match product {
                        Some(p) => p.mul(&power),
                        None => power,
                    });
                }
            }
        }
        let rest = Expr::from_poly(Poly::term(Monomial(kept), t.coef.clone()));
        pieces.push(match product {
            Some(p) => p.mul(&rest),
            None => rest,
        });
    }
    Ok(Expr::sum(&pieces))
}

/// The atom's new value, or `None` when it is unchanged.
fn substitute_atom(
    atom: &Atom,
    value: &dyn Fn(&Symbol) -> Option<Expr>,
) -> Result<Option<Expr>, DivisionByZero> {
    Ok(match atom {
        Atom::Symbol(s) => value(s),
        Atom::Sin(angle) => substitute_angle(angle, value)?.map(|a| a.sin()),
        Atom::Cos(angle) => substitute_angle(angle, value)?.map(|a| a.cos()),
        Atom::Root { base, index } => {
            let new_base = base.substitute(value)?;
            if new_base == **base {
                None
            } else {
                let exp = Rational::new(1.into(), (*index).into());
                Some(new_base.pow(&exp).ok_or(DivisionByZero)?)
            }
        }
    })
}

fn substitute_angle(
    angle: &Angle,
    value: &dyn Fn(&Symbol) -> Option<Expr>,
) -> Result<Option<Expr>, DivisionByZero> {
    Ok(match angle {
        Angle::Symbol(s) => value(s),
        Angle::Opaque(e) => {
            let new = e.substitute(value)?;
            (new != **e).then_some(new)
        }
    })
}
