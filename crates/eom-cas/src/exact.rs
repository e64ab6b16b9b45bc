//! Exact evaluation of an expression in a field: the caller gives each atom
//! a value (a symbol, a sine, a cosine, a root), and the polynomial
//! arithmetic is done in the field, never rounded.
//!
//! Two fields: the rationals, and the integers modulo the prime
//! 2⁶¹ − 1 ([`Modular`]), where a product is one machine multiplication and
//! nothing grows. Deciding that an expression is identically zero by
//! evaluating it at random points (Schwartz–Zippel: a nonzero polynomial of
//! degree d vanishes at a random point of a set of size S with probability
//! at most d/S) is what a derivation does where a closed form would be too
//! large; modulo a 61-bit prime that probability is d/2⁶¹.
//!
//! A sine and a cosine are values of a field together at a point of the
//! unit circle, ((1 − t²)/(1 + t²), 2t/(1 + t²)); [`UnitPoint`] gives one
//! and the multiples of an angle on it (cos k q + i sin k q = (c + i s)^k),
//! so that sin and cos of integer combinations of angles keep their
//! identities.

use std::fmt::Debug;

use num_bigint::BigInt;
use num_traits::{One, ToPrimitive, Zero};

use crate::poly::Poly;
use crate::{Atom, Expr, Rational};

/// A field to evaluate in.
pub trait Field: Clone + PartialEq + Debug {
    /// 0.
    fn zero() -> Self;
    /// 1.
    fn one() -> Self;
    /// The image of a rational; `None` when its denominator has none (a
    /// multiple of the modulus).
    fn of_rational(r: &Rational) -> Option<Self>;
    /// self + other.
    fn plus(&self, other: &Self) -> Self;
    /// self − other.
    fn minus(&self, other: &Self) -> Self;
    /// self · other.
    fn times(&self, other: &Self) -> Self;
    /// 1 / self, `None` for zero.
    fn inverse(&self) -> Option<Self>;

    /// Whether this is 0.
    fn is_zero_element(&self) -> bool {
        *self == Self::zero()
    }

    /// self^k for any integer k, `None` for 0 to a negative power.
    fn power(&self, k: i64) -> Option<Self> {
        let base = if k < 0 { self.inverse()? } else { self.clone() };
        let (mut result, mut base, mut e) = (Self::one(), base, k.unsigned_abs());
        while e > 0 {
            if e & 1 == 1 {
                result = result.times(&base);
            }
            base = base.times(&base);
            e >>= 1;
        }
        Some(result)
    }
}

impl Expr {
    /// The value when every atom has the value `atom` gives, or `None` when
    /// an atom has none or a denominator vanishes there.
    pub fn eval_in<F: Field>(&self, atom: &mut dyn FnMut(&Atom) -> Option<F>) -> Option<F> {
        let mut out = eval_poly(&self.num, atom)?;
        for (f, k) in &self.den {
            let d = eval_poly(f, atom)?.power(i64::from(*k))?;
            out = out.times(&d.inverse()?);
        }
        Some(out)
    }
}

fn eval_poly<F: Field>(p: &Poly, atom: &mut dyn FnMut(&Atom) -> Option<F>) -> Option<F> {
    let mut sum = F::zero();
    for t in p.terms() {
        let mut product = F::of_rational(&t.coef)?;
        for (a, e) in t.mono.factors() {
            product = product.times(&atom(a)?.power(i64::from(*e))?);
        }
        sum = sum.plus(&product);
    }
    Some(sum)
}

impl Field for Rational {
    fn zero() -> Self {
        Zero::zero()
    }
    fn one() -> Self {
        One::one()
    }
    fn of_rational(r: &Rational) -> Option<Self> {
        Some(r.clone())
    }
    fn plus(&self, other: &Self) -> Self {
        self + other
    }
    fn minus(&self, other: &Self) -> Self {
        self - other
    }
    fn times(&self, other: &Self) -> Self {
        self * other
    }
    fn inverse(&self) -> Option<Self> {
        (!Zero::is_zero(self)).then(|| self.recip())
    }
}

/// An integer modulo the Mersenne prime 2⁶¹ − 1.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub struct Modular(u64);

impl Modular {
    /// The modulus, 2⁶¹ − 1.
    pub const MODULUS: u64 = (1 << 61) - 1;

    /// The residue of `n`.
    pub fn new(n: u64) -> Modular {
        Modular(reduce(u128::from(n)))
    }

    /// The residue of a signed integer.
    pub fn of_i64(n: i64) -> Modular {
        let m = Modular::new(n.unsigned_abs());
        if n < 0 {
            Modular(0).minus(&m)
        } else {
            m
        }
    }

    fn of_big(n: &BigInt) -> Modular {
        let r = n % BigInt::from(Modular::MODULUS);
        Modular::of_i64(r.to_i64().expect("a residue fits in 64 bits"))
    }
}

/// x mod 2⁶¹ − 1 for x < 2¹²²: the high bits fold onto the low ones.
fn reduce(x: u128) -> u64 {
    let p = u128::from(Modular::MODULUS);
    let folded = (x & p) + (x >> 61);
    let folded = (folded & p) + (folded >> 61);
    (if folded >= p { folded - p } else { folded }) as u64
}

impl Field for Modular {
    fn zero() -> Self {
        Modular(0)
    }
    fn one() -> Self {
        Modular(1)
    }
    fn of_rational(r: &Rational) -> Option<Self> {
        let (numer, denom) = match r.as_small() {
            // An integer needs no inverse (Fermat's costs 120 products).
            Some((n, 1)) => return Some(Modular::of_i64(n)),
            Some((n, d)) => (Modular::of_i64(n), Modular::of_i64(d)),
            None => (Modular::of_big(&r.numer()), Modular::of_big(&r.denom())),
        };
        Some(numer.times(&denom.inverse()?))
    }
    fn plus(&self, other: &Self) -> Self {
        Modular(reduce(u128::from(self.0) + u128::from(other.0)))
    }
    fn minus(&self, other: &Self) -> Self {
        Modular(reduce(
            u128::from(self.0) + u128::from(Modular::MODULUS - other.0),
        ))
    }
    fn times(&self, other: &Self) -> Self {
        Modular(reduce(u128::from(self.0) * u128::from(other.0)))
    }
    fn inverse(&self) -> Option<Self> {
        // Fermat: a^(p − 2) = 1/a.
        (self.0 != 0).then(|| {
            self.power(Modular::MODULUS as i64 - 2)
                .expect("a positive power")
        })
    }
}

/// A value and its time derivative together (forward-mode
/// differentiation): evaluating an expression in duals whose atoms carry
/// their derivatives gives the expression's derivative too, without
/// forming it. Not a field where the value is zero (no inverse), which
/// [`Field::inverse`] reports as `None`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dual<F> {
    /// The value.
    pub value: F,
    /// Its derivative.
    pub derivative: F,
}

impl<F: Field> Field for Dual<F> {
    fn zero() -> Self {
        Dual {
            value: F::zero(),
            derivative: F::zero(),
        }
    }
    fn one() -> Self {
        Dual {
            value: F::one(),
            derivative: F::zero(),
        }
    }
    fn of_rational(r: &Rational) -> Option<Self> {
        Some(Dual {
            value: F::of_rational(r)?,
            derivative: F::zero(),
        })
    }
    fn plus(&self, other: &Self) -> Self {
        Dual {
            value: self.value.plus(&other.value),
            derivative: self.derivative.plus(&other.derivative),
        }
    }
    fn minus(&self, other: &Self) -> Self {
        Dual {
            value: self.value.minus(&other.value),
            derivative: self.derivative.minus(&other.derivative),
        }
    }
    fn times(&self, other: &Self) -> Self {
        Dual {
            value: self.value.times(&other.value),
            derivative: self
                .derivative
                .times(&other.value)
                .plus(&self.value.times(&other.derivative)),
        }
    }
    fn inverse(&self) -> Option<Self> {
        let inverse = self.value.inverse()?;
        let derivative = F::zero().minus(&self.derivative.times(&inverse.times(&inverse)));
        Some(Dual {
            value: inverse,
            derivative,
        })
    }
}

/// A point (cos q, sin q) of the unit circle, in a field.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitPoint<F> {
    /// cos q.
    pub cos: F,
    /// sin q.
    pub sin: F,
}

impl<F: Field> UnitPoint<F> {
    /// The point of parameter t: ((1 − t²)/(1 + t²), 2t/(1 + t²)); `None`
    /// where 1 + t² = 0.
    pub fn of_parameter(t: &F) -> Option<UnitPoint<F>> {
        let t2 = t.times(t);
        let d = F::one().plus(&t2).inverse()?;
        Some(UnitPoint {
            cos: F::one().minus(&t2).times(&d),
            sin: t.plus(t).times(&d),
        })
    }

    /// The angle 0.
    pub fn zero() -> UnitPoint<F> {
        UnitPoint {
            cos: F::one(),
            sin: F::zero(),
        }
    }

    /// The sum of the two angles.
    pub fn add(&self, other: &UnitPoint<F>) -> UnitPoint<F> {
        UnitPoint {
            cos: self
                .cos
                .times(&other.cos)
                .minus(&self.sin.times(&other.sin)),
            sin: self.sin.times(&other.cos).plus(&self.cos.times(&other.sin)),
        }
    }

    /// k times the angle (the conjugate's power for k < 0).
    pub fn multiple(&self, k: i64) -> UnitPoint<F> {
        let base = if k < 0 {
            UnitPoint {
                cos: self.cos.clone(),
                sin: F::zero().minus(&self.sin),
            }
        } else {
            self.clone()
        };
        let (mut result, mut base, mut e) = (UnitPoint::zero(), base, k.unsigned_abs());
        while e > 0 {
            if e & 1 == 1 {
                result = result.add(&base);
            }
            base = base.add(&base);
            e >>= 1;
        }
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Symbol;

    fn check_identities<F: Field>(t: F, l: F) {
        let q = Expr::coord("q", 0);
        let length = Expr::param("l");
        // l² (sin² q + cos² q) − l² is zero; l sin q is not.
        let identity = length
            .mul(&length)
            .mul(&q.sin().mul(&q.sin()).add(&q.cos().mul(&q.cos())))
            .sub(&length.mul(&length));
        let point = UnitPoint::of_parameter(&t).unwrap();
        let mut value = |a: &Atom| match a {
            Atom::Sin(_) => Some(point.sin.clone()),
            Atom::Cos(_) => Some(point.cos.clone()),
            Atom::Symbol(Symbol::Param(_)) => Some(l.clone()),
            _ => None,
        };
        assert!(identity.eval_in(&mut value).unwrap().is_zero_element());
        let nonzero = length.mul(&q.sin());
        assert_eq!(nonzero.eval_in(&mut value), Some(l.times(&point.sin)));
        // sin 3q = 3 sin q − 4 sin³ q at the point.
        let s = &point.sin;
        let three = F::one().plus(&F::one()).plus(&F::one());
        let four = three.plus(&F::one());
        assert_eq!(
            point.multiple(3).sin,
            three.times(s).minus(&four.times(&s.power(3).unwrap()))
        );
        assert_eq!(
            point.multiple(-2).add(&point.multiple(2)),
            UnitPoint::zero()
        );
    }

    #[test]
    fn trigonometric_identities_hold_exactly_in_both_fields() {
        check_identities(Rational::small(3, 7), Rational::small(5, 2));
        check_identities(Modular::new(123_456_789), Modular::new(987_654_321));
    }

    #[test]
    fn modular_arithmetic_is_that_of_the_field() {
        let a = Modular::of_i64(-5);
        assert_eq!(a.plus(&Modular::new(5)), Modular::zero());
        let third = Modular::of_rational(&Rational::small(1, 3)).unwrap();
        assert_eq!(third.times(&Modular::new(3)), Modular::one());
        let big = Modular::new(u64::MAX);
        assert_eq!(big, Modular::new(u64::MAX % Modular::MODULUS));
        assert_eq!(
            big.times(&big.inverse().unwrap()),
            Modular::one(),
            "an inverse"
        );
        assert_eq!(Modular::zero().inverse(), None);
    }

    #[test]
    fn duals_carry_the_product_and_quotient_rules() {
        // d/dt (x²/(1 + x)) at x = 3, ẋ = 2: (x² + 2x)/(1 + x)² · ẋ = 15/8.
        let x = Expr::coord("x", 0);
        let e = x.mul(&x).div(&Expr::one().add(&x)).unwrap();
        let at = Dual {
            value: Rational::small(3, 1),
            derivative: Rational::small(2, 1),
        };
        let got = e.eval_in(&mut |_| Some(at.clone())).unwrap();
        assert_eq!(got.value, Rational::small(9, 4));
        assert_eq!(got.derivative, Rational::small(15, 8));
    }

    #[test]
    fn a_vanishing_denominator_has_no_value() {
        let x = Expr::coord("x", 0);
        let e = Expr::one().div(&x).unwrap();
        let mut zero = |_: &Atom| Some(Rational::small(0, 1));
        assert_eq!(e.eval_in(&mut zero), None);
    }
}
