//! d/dt, a derivation on the canonical form: the product rule over the
//! atoms of each monomial, `d/dt q⁽ᵏ⁾ = q⁽ᵏ⁺¹⁾`, `d/dt sin a = cos a · ȧ`,
//! `d/dt t = 1`, constants to zero, and the quotient rule on denominators;
//! and the partial derivative with respect to one symbol, the same
//! derivation with another rule for symbols.

use crate::atom::{Angle, Atom, Symbol};
use crate::expr::normalize;
use crate::poly::{Monomial, Poly};
use crate::trig::{cos_of, sin_of};
use crate::{Expr, Rational};

/// How each symbol varies: the derivative of a symbol with respect to the
/// variable of differentiation.
type SymbolDerivative<'a> = &'a dyn Fn(&Symbol) -> Expr;

fn time_rate(s: &Symbol) -> Expr {
    match s {
        Symbol::Time => Expr::one(),
        s => s.derivative().map(Expr::symbol).unwrap_or_default(),
    }
}

impl Expr {
    /// The total time derivative.
    pub fn dt(&self) -> Expr {
        self.derive(&time_rate)
    }

    /// The partial derivative with respect to `symbol`, every other symbol
    /// held fixed (∂T/∂θ̇, ∂L/∂θ).
    pub fn partial(&self, symbol: &Symbol) -> Expr {
        if !self.mentions(symbol) {
            return Expr::zero();
        }
        self.derive(&|s| {
            if s == symbol {
                Expr::one()
            } else {
                Expr::zero()
            }
        })
    }

    /// The derivation that extends `d` from symbols to expressions.
    fn derive(&self, d: SymbolDerivative<'_>) -> Expr {
        let num = dt_poly(&self.num, d);
        if self.den.is_empty() {
            return num;
        }
        // d(n/D) = n'/D − (n/D)·Σ kᵢ fᵢ'/fᵢ
        let inverse_den = normalize(Poly::one(), self.den.clone());
        let mut log_derivative = Expr::zero();
        for (f, k) in &self.den {
            let df = dt_poly(f, d);
            if df.is_zero() {
                continue;
            }
            let factor = normalize(Poly::one(), vec![(f.clone(), 1)]);
            let k = Rational::from_integer((*k).into());
            log_derivative = log_derivative.add(&df.mul(&factor).scale(&k));
        }
        num.mul(&inverse_den).sub(&self.mul(&log_derivative))
    }

    /// The n-th time derivative.
    pub fn dt_n(&self, n: u32) -> Expr {
        (0..n).fold(self.clone(), |e, _| e.dt())
    }
}

/// The derivative of an atom, as an expression.
fn dt_atom(atom: &Atom, d: SymbolDerivative<'_>) -> Expr {
    match atom {
        Atom::Symbol(s) => d(s),
        Atom::Sin(angle) => Expr::from_poly(cos_of(angle)).mul(&dt_angle(angle, d)),
        Atom::Cos(angle) => Expr::from_poly(sin_of(angle))
            .mul(&dt_angle(angle, d))
            .neg(),
        Atom::Root { base, index } => {
            // d b^(1/q) = b^(1/q) · db / (q·b)
            let db = base.derive(d);
            if db.is_zero() {
                return Expr::zero();
            }
            let root = Expr::from_poly(Poly::atom(atom.clone()));
            let q = Rational::from_integer((*index).into());
            let over = base
                .scale(&q)
                .recip()
                .expect("a root's radicand is nonzero");
            root.mul(&db).mul(&over)
        }
    }
}

fn dt_angle(angle: &Angle, d: SymbolDerivative<'_>) -> Expr {
    match angle {
        Angle::Symbol(s) => d(s),
        Angle::Opaque(e) => e.derive(d),
    }
}

/// The derivative of a polynomial by the product rule, term by term; the
/// pieces summed at once (adding each to a growing sum would merge it
/// again every time, quadratic in the number of terms).
fn dt_poly(p: &Poly, d: SymbolDerivative<'_>) -> Expr {
    let mut pieces = Vec::new();
    for t in p.terms() {
        let factors = t.mono.factors();
        for (i, (atom, e)) in factors.iter().enumerate() {
            let da = dt_atom(atom, d);
            if da.is_zero() {
                continue;
            }
            let mut rest = factors.to_vec();
            if *e == 1 {
                rest.remove(i);
            } else {
                rest[i].1 = e - 1;
            }
            let coef = &t.coef * Rational::from_integer((*e).into());
            let rest = Expr::from_poly(Poly::term(Monomial(rest), coef));
            pieces.push(rest.mul(&da));
        }
    }
    Expr::sum(&pieces)
}
