//! sin, cos and tan of an expression, expanded into the canonical form.
//!
//! An argument `k₁·a₁ + … + kₙ·aₙ + h·π/2 + r` (integer kᵢ, symbols aᵢ,
//! integer h, remainder r) is expanded through e^{iθ}: the product of
//! (cos aᵢ + i sin aᵢ)^kᵢ, of i^h, and of (cos r + i sin r) for an opaque
//! remainder. So sin(ψ + φ) and sin 2θ expand, sin(θ + π/2) is cos θ, and
//! sin(θ²) or sin(Ω·t) stay atoms with a canonical argument.

use num_traits::{Signed, ToPrimitive};

use crate::atom::{Angle, Atom, Symbol};
use crate::poly::{Poly, Term};
use crate::{Expr, Rational};

/// A point on the unit circle, (cos, sin), as two polynomials.
#[derive(Clone)]
struct Phasor {
    cos: Poly,
    sin: Poly,
}

impl Phasor {
    fn identity() -> Phasor {
        Phasor {
            cos: Poly::one(),
            sin: Poly::zero(),
        }
    }

    fn of_angle(angle: Angle) -> Phasor {
        Phasor {
            cos: Poly::atom(Atom::Cos(angle.clone())),
            sin: Poly::atom(Atom::Sin(angle)),
        }
    }

    fn times(&self, other: &Phasor) -> Phasor {
        Phasor {
            cos: self.cos.mul(&other.cos).sub(&self.sin.mul(&other.sin)),
            sin: self.cos.mul(&other.sin).add(&self.sin.mul(&other.cos)),
        }
    }

    fn conjugate(&self) -> Phasor {
        Phasor {
            cos: self.cos.clone(),
            sin: self.sin.neg(),
        }
    }

    fn power(&self, k: i64) -> Phasor {
        let base = if k < 0 {
            self.conjugate()
        } else {
            self.clone()
        };
        let mut out = Phasor::identity();
        for _ in 0..k.unsigned_abs() {
            out = out.times(&base);
        }
        out
    }

    /// i^h, a quarter turn h times.
    fn quarter_turns(h: i64) -> Phasor {
        let (c, s) = match h.rem_euclid(4) {
            0 => (1, 0),
            1 => (0, 1),
            2 => (-1, 0),
            _ => (0, -1),
        };
        Phasor {
            cos: Poly::constant(Rational::from_integer(c.into())),
            sin: Poly::constant(Rational::from_integer(s.into())),
        }
    }
}

/// Multiples larger than this stay in the opaque remainder rather than
/// expand into a polynomial of that degree.
const MAX_EXPANDED_MULTIPLE: i64 = 12;

fn phasor(arg: &Expr) -> Phasor {
    if !arg.is_polynomial() {
        return opaque(arg.clone());
    }
    let mut out = Phasor::identity();
    let mut remainder = Vec::new();
    for t in arg.numerator().terms() {
        match expandable(t) {
            Some(Expandable::Multiple(symbol, k)) => {
                out = out.times(&Phasor::of_angle(Angle::Symbol(symbol)).power(k));
            }
            Some(Expandable::QuarterTurns(h)) => out = out.times(&Phasor::quarter_turns(h)),
            None => remainder.push(t.clone()),
        }
    }
    if !remainder.is_empty() {
        out = out.times(&opaque(Expr::from_poly(Poly::from_unsorted(remainder))));
    }
    out
}

/// The phasor of an argument kept whole, with its sign normalized so that
/// sin(−x) is −sin x.
fn opaque(arg: Expr) -> Phasor {
    let negative = arg
        .numerator()
        .terms()
        .first()
        .is_some_and(|t| t.coef.is_negative());
    let key = if negative { arg.neg() } else { arg };
    let p = Phasor::of_angle(Angle::Opaque(Box::new(key)));
    if negative {
        p.conjugate()
    } else {
        p
    }
}

enum Expandable {
    Multiple(Symbol, i64),
    QuarterTurns(i64),
}

fn expandable(t: &Term) -> Option<Expandable> {
    let [(Atom::Symbol(symbol), 1)] = t.mono.factors() else {
        return None;
    };
    if *symbol == Symbol::Pi {
        let halves = &t.coef * Rational::from_integer(2.into());
        return halves
            .is_integer()
            .then(|| halves.to_integer().to_i64())
            .flatten()
            .map(Expandable::QuarterTurns);
    }
    if !t.coef.is_integer() {
        return None;
    }
    let k = t.coef.to_integer().to_i64()?;
    (k.abs() <= MAX_EXPANDED_MULTIPLE).then(|| Expandable::Multiple(symbol.clone(), k))
}

impl Expr {
    /// sin of the expression, expanded.
    pub fn sin(&self) -> Expr {
        Expr::from_poly(phasor(self).sin)
    }

    /// cos of the expression, expanded.
    pub fn cos(&self) -> Expr {
        Expr::from_poly(phasor(self).cos)
    }

    /// tan as sin/cos; `None` where cos is identically zero (tan(π/2)).
    pub fn tan(&self) -> Option<Expr> {
        self.sin().div(&self.cos())
    }
}

/// sin and cos of one angle atom as a monomial: used by d/dt and by the
/// evaluator. `Angle::Symbol(a)` stands for a itself.
pub(crate) fn sin_of(angle: &Angle) -> Poly {
    Poly::atom(Atom::Sin(angle.clone()))
}

/// cos of one angle atom.
pub(crate) fn cos_of(angle: &Angle) -> Poly {
    Poly::atom(Atom::Cos(angle.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn theta() -> Expr {
        Expr::coord("theta", 0)
    }

    #[test]
    fn double_angle_expands() {
        let lhs = theta().scale(&Rational::from_integer(2.into())).sin();
        let rhs = theta()
            .sin()
            .mul(&theta().cos())
            .scale(&Rational::from_integer(2.into()));
        assert!(lhs.equals(&rhs));
    }

    #[test]
    fn quarter_turn_is_exact() {
        let pi_half = Expr::symbol(Symbol::Pi).scale(&Rational::new(1.into(), 2.into()));
        assert!(theta().add(&pi_half).sin().equals(&theta().cos()));
        assert!(Expr::symbol(Symbol::Pi).sin().is_zero());
    }

    #[test]
    fn odd_parity_of_opaque_argument() {
        let square = theta().mul(&theta());
        assert!(square.neg().sin().equals(&square.sin().neg()));
        assert!(square.neg().cos().equals(&square.cos()));
    }
}
