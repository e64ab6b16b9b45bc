//! d/dt, a derivation on the canonical form: the product rule over the
//! atoms of each monomial, `d/dt q⁽ᵏ⁾ = q⁽ᵏ⁺¹⁾`, `d/dt sin a = cos a · ȧ`,
//! `d/dt t = 1`, constants to zero, and the quotient rule on denominators.

use crate::atom::{Angle, Atom, Symbol};
use crate::expr::normalize;
use crate::poly::{Monomial, Poly};
use crate::trig::{cos_of, sin_of};
use crate::{Expr, Rational};

impl Expr {
    /// The total time derivative.
    pub fn dt(&self) -> Expr {
        let num = dt_poly(&self.num);
        if self.den.is_empty() {
            return num;
        }
        // d(n/D) = n'/D − (n/D)·Σ kᵢ fᵢ'/fᵢ
        let inverse_den = normalize(Poly::one(), self.den.clone());
        let mut log_derivative = Expr::zero();
        for (f, k) in &self.den {
            let df = dt_poly(f);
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

/// The time derivative of an atom, as an expression.
fn dt_atom(atom: &Atom) -> Expr {
    match atom {
        Atom::Symbol(Symbol::Time) => Expr::one(),
        Atom::Symbol(s) => s.derivative().map(Expr::symbol).unwrap_or_default(),
        Atom::Sin(angle) => Expr::from_poly(cos_of(angle)).mul(&dt_angle(angle)),
        Atom::Cos(angle) => Expr::from_poly(sin_of(angle)).mul(&dt_angle(angle)).neg(),
        Atom::Root { base, index } => {
            // d/dt b^(1/q) = b^(1/q) · b' / (q·b)
            let db = base.dt();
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

fn dt_angle(angle: &Angle) -> Expr {
    match angle {
        Angle::Symbol(s) => dt_atom(&Atom::Symbol(s.clone())),
        Angle::Opaque(e) => e.dt(),
    }
}

/// d/dt of a polynomial by the product rule, term by term.
pub(crate) fn dt_poly(p: &Poly) -> Expr {
    let mut acc = Expr::zero();
    for t in p.terms() {
        let factors = t.mono.factors();
        for (i, (atom, e)) in factors.iter().enumerate() {
            let d = dt_atom(atom);
            if d.is_zero() {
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
            acc = acc.add(&rest.mul(&d));
        }
    }
    acc
}
