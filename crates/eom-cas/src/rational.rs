//! [`Rational`]: exact rational numbers that stay in two machine words while
//! they fit and become arbitrary-precision when they do not.
//!
//! Nearly every coefficient of a mechanics derivation is a small fraction
//! (1, −1, ½, 2), and `num_rational::BigRational` pays an allocation and a
//! big-integer gcd for each of them; profiles of the heavy top's derivation
//! spent a third of their time there. Here the small case is an `i64` pair
//! reduced with machine arithmetic (through `i128`, so no intermediate
//! overflows), and anything larger falls back to `BigRational`: results are
//! never rounded and never overflow.
//!
//! Invariant: a value is `Small` exactly when its reduced numerator and
//! denominator fit in `i64` (numerator ≠ `i64::MIN`, denominator > 0), so
//! each value has one representation and the derived `Eq` and `Hash` are
//! those of the number.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, Sub, SubAssign};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{Num, One, Signed, ToPrimitive, Zero};

/// An exact rational number (see the module docs).
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational(Repr);

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    /// Reduced, denominator > 0, numerator ≠ `i64::MIN`.
    Small(i64, i64),
    /// A value that does not fit `Small`.
    Big(Box<BigRational>),
}

impl Rational {
    /// `numer / denom`, reduced. Panics when `denom` is zero, like
    /// `BigRational::new`.
    pub fn new(numer: BigInt, denom: BigInt) -> Rational {
        Rational::from_big(BigRational::new(numer, denom))
    }

    /// `numer / denom` for machine integers, reduced. Panics when `denom`
    /// is zero.
    pub fn small(numer: i64, denom: i64) -> Rational {
        assert!(denom != 0, "denominator == 0");
        Rational::from_i128(numer.into(), denom.into())
    }

    /// An integer.
    pub fn from_integer(n: BigInt) -> Rational {
        Rational::from_big(BigRational::from_integer(n))
    }

    /// From an arbitrary-precision rational.
    pub fn from_big(r: BigRational) -> Rational {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) if n != i64::MIN => Rational(Repr::Small(n, d)),
            _ => Rational(Repr::Big(Box::new(r))),
        }
    }

    /// As an arbitrary-precision rational.
    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small(n, d) => BigRational::new_raw((*n).into(), (*d).into()),
            Repr::Big(r) => (**r).clone(),
        }
    }

    /// `n / d` with `d ≠ 0`, reduced, small when it fits.
    fn from_i128(n: i128, d: i128) -> Rational {
        // Most coefficients of a derivation are integers, and most of the
        // rest fit a machine word: both skip the 128-bit division, which
        // costs more than the rest of the operation.
        if let (Ok(small_n), Ok(small_d)) = (i64::try_from(n), i64::try_from(d)) {
            if small_n != i64::MIN && small_d != i64::MIN {
                return Rational::from_i64(small_n, small_d);
            }
        }
        let g = n.unsigned_abs().gcd(&d.unsigned_abs()) as i128;
        let (mut n, mut d) = (n / g, d / g);
        if d < 0 {
            (n, d) = (-n, -d);
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) if n != i64::MIN => Rational(Repr::Small(n, d)),
            _ => Rational(Repr::Big(Box::new(BigRational::new_raw(
                n.into(),
                d.into(),
            )))),
        }
    }

    /// `n / d` with `d ≠ 0` and neither `i64::MIN`, reduced.
    fn from_i64(n: i64, d: i64) -> Rational {
        if d == 1 {
            return Rational(Repr::Small(n, 1));
        }
        let g = n.unsigned_abs().gcd(&d.unsigned_abs()) as i64;
        let (n, d) = (n / g, d / g);
        if d < 0 {
            Rational(Repr::Small(-n, -d))
        } else {
            Rational(Repr::Small(n, d))
        }
    }

    /// (numerator, denominator) when both fit in machine integers.
    pub fn as_small(&self) -> Option<(i64, i64)> {
        match &self.0 {
            Repr::Small(n, d) => Some((*n, *d)),
            Repr::Big(_) => None,
        }
    }

    /// The reduced numerator (its sign is the number's).
    pub fn numer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, _) => (*n).into(),
            Repr::Big(r) => r.numer().clone(),
        }
    }

    /// The reduced denominator, positive.
    pub fn denom(&self) -> BigInt {
        match &self.0 {
            Repr::Small(_, d) => (*d).into(),
            Repr::Big(r) => r.denom().clone(),
        }
    }

    /// Whether the denominator is one.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small(_, d) => *d == 1,
            Repr::Big(r) => r.is_integer(),
        }
    }

    /// The integer part, rounded toward zero.
    pub fn to_integer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, d) => (n / d).into(),
            Repr::Big(r) => r.to_integer(),
        }
    }

    /// 1 / self. Panics on zero.
    pub fn recip(&self) -> Rational {
        match &self.0 {
            Repr::Small(n, d) => {
                assert!(*n != 0, "reciprocal of zero");
                Rational::from_i128((*d).into(), (*n).into())
            }
            Repr::Big(r) => Rational::from_big(r.recip()),
        }
    }

    /// `self^exp` for any integer exponent (panics for 0 to a negative
    /// power).
    pub fn pow(&self, exp: i32) -> Rational {
        let mut result = Rational::one();
        let mut base = if exp < 0 { self.recip() } else { self.clone() };
        let mut e = exp.unsigned_abs();
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        result
    }

    /// The nearest `f64` (correctly rounded for machine-sized values).
    pub fn to_f64(&self) -> f64 {
        const EXACT: i64 = 1 << 53;
        match &self.0 {
            Repr::Small(n, d) if n.abs() <= EXACT && *d <= EXACT => *n as f64 / *d as f64,
            _ => self.to_big().to_f64().unwrap_or(f64::NAN),
        }
    }

    /// Both operands small, or both as big rationals.
    fn binary(
        &self,
        other: &Rational,
        small: impl FnOnce(i128, i128, i128, i128) -> Rational,
        big: impl FnOnce(BigRational, BigRational) -> BigRational,
    ) -> Rational {
        match (&self.0, &other.0) {
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                small((*a).into(), (*b).into(), (*c).into(), (*d).into())
            }
            _ => Rational::from_big(big(self.to_big(), other.to_big())),
        }
    }
}

// i64 operands make every i128 product and sum below exact: |a·d| < 2¹²⁶.
fn small_add(a: i128, b: i128, c: i128, d: i128) -> Rational {
    if b == d {
        return Rational::from_i128(a + c, b);
    }
    Rational::from_i128(a * d + c * b, b * d)
}

fn small_mul(a: i128, b: i128, c: i128, d: i128) -> Rational {
    Rational::from_i128(a * c, b * d)
}

fn small_div(a: i128, b: i128, c: i128, d: i128) -> Rational {
    assert!(c != 0, "division by zero");
    Rational::from_i128(a * d, b * c)
}

impl Zero for Rational {
    fn zero() -> Rational {
        Rational(Repr::Small(0, 1))
    }

    fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small(0, _))
    }
}

impl One for Rational {
    fn one() -> Rational {
        Rational(Repr::Small(1, 1))
    }

    fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small(1, 1))
    }
}

impl Default for Rational {
    fn default() -> Rational {
        Rational::zero()
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::small(n, 1)
    }
}

impl From<BigInt> for Rational {
    fn from(n: BigInt) -> Rational {
        Rational::from_integer(n)
    }
}

impl From<BigRational> for Rational {
    fn from(r: BigRational) -> Rational {
        Rational::from_big(r)
    }
}

impl From<&Rational> for BigRational {
    fn from(r: &Rational) -> BigRational {
        r.to_big()
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Rational) -> Ordering {
        match (&self.0, &other.0) {
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                (i128::from(*a) * i128::from(*d)).cmp(&(i128::from(*c) * i128::from(*b)))
            }
            _ => self.to_big().cmp(&other.to_big()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Rational) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small(n, 1) => write!(f, "{n}"),
            Repr::Small(n, d) => write!(f, "{n}/{d}"),
            Repr::Big(r) => write!(f, "{r}"),
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Rational({self})")
    }
}

impl Neg for &Rational {
    type Output = Rational;

    fn neg(self) -> Rational {
        match &self.0 {
            // n ≠ i64::MIN, so −n fits.
            Repr::Small(n, d) => Rational(Repr::Small(-n, *d)),
            Repr::Big(r) => Rational::from_big(-(**r).clone()),
        }
    }
}

impl Neg for Rational {
    type Output = Rational;

    fn neg(self) -> Rational {
        -&self
    }
}

impl Add<&Rational> for &Rational {
    type Output = Rational;

    fn add(self, other: &Rational) -> Rational {
        self.binary(other, small_add, |x, y| x + y)
    }
}

impl Sub<&Rational> for &Rational {
    type Output = Rational;

    fn sub(self, other: &Rational) -> Rational {
        self + &(-other)
    }
}

impl Mul<&Rational> for &Rational {
    type Output = Rational;

    fn mul(self, other: &Rational) -> Rational {
        self.binary(other, small_mul, |x, y| x * y)
    }
}

impl Div<&Rational> for &Rational {
    type Output = Rational;

    fn div(self, other: &Rational) -> Rational {
        self.binary(other, small_div, |x, y| x / y)
    }
}

impl Rem<&Rational> for &Rational {
    type Output = Rational;

    fn rem(self, other: &Rational) -> Rational {
        Rational::from_big(self.to_big() % other.to_big())
    }
}

/// The owned and mixed forms of each operator, through the borrowed one.
macro_rules! forward_binary {
    ($($trait:ident $method:ident $assign:ident $assign_method:ident),*) => {$(
        impl $trait<Rational> for Rational {
            type Output = Rational;
            fn $method(self, other: Rational) -> Rational {
                (&self).$method(&other)
            }
        }
        impl $trait<&Rational> for Rational {
            type Output = Rational;
            fn $method(self, other: &Rational) -> Rational {
                (&self).$method(other)
            }
        }
        impl $trait<Rational> for &Rational {
            type Output = Rational;
            fn $method(self, other: Rational) -> Rational {
                self.$method(&other)
            }
        }
        impl $assign<Rational> for Rational {
            fn $assign_method(&mut self, other: Rational) {
                *self = (&*self).$method(&other);
            }
        }
        impl $assign<&Rational> for Rational {
            fn $assign_method(&mut self, other: &Rational) {
                *self = (&*self).$method(other);
            }
        }
    )*};
}

forward_binary!(
    Add add AddAssign add_assign,
    Sub sub SubAssign sub_assign,
    Mul mul MulAssign mul_assign,
    Div div DivAssign div_assign
);

impl Rem<Rational> for Rational {
    type Output = Rational;

    fn rem(self, other: Rational) -> Rational {
        (&self).rem(&other)
    }
}

impl Num for Rational {
    type FromStrRadixErr = <BigRational as Num>::FromStrRadixErr;

    fn from_str_radix(s: &str, radix: u32) -> Result<Rational, Self::FromStrRadixErr> {
        BigRational::from_str_radix(s, radix).map(Rational::from_big)
    }
}

impl Signed for Rational {
    fn abs(&self) -> Rational {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }

    fn abs_sub(&self, other: &Rational) -> Rational {
        if self <= other {
            Rational::zero()
        } else {
            self - other
        }
    }

    fn signum(&self) -> Rational {
        Rational::from(match self.cmp(&Rational::zero()) {
            Ordering::Less => -1,
            Ordering::Equal => 0,
            Ordering::Greater => 1,
        })
    }

    fn is_positive(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n > 0,
            Repr::Big(r) => r.is_positive(),
        }
    }

    fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n < 0,
            Repr::Big(r) => r.is_negative(),
        }
    }
}

impl ToPrimitive for Rational {
    fn to_i64(&self) -> Option<i64> {
        self.is_integer()
            .then(|| self.to_integer().to_i64())
            .flatten()
    }

    fn to_u64(&self) -> Option<u64> {
        self.is_integer()
            .then(|| self.to_integer().to_u64())
            .flatten()
    }

    fn to_f64(&self) -> Option<f64> {
        Some(Rational::to_f64(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn big(n: i128, d: i128) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn small_and_big_agree_on_every_operation() {
        let values: [(i128, i128); 9] = [
            (0, 1),
            (1, 1),
            (-1, 2),
            (3, 7),
            (i64::MAX as i128, 1),
            (-(i64::MAX as i128), 3),
            (1, i64::MAX as i128),
            (i64::MAX as i128 * 5, 2),
            (-7, i64::MAX as i128 * 11),
        ];
        for (a, b) in values {
            for (c, d) in values {
                let (x, y) = (big(a, b), big(c, d));
                let (p, q) = (Rational::from_big(x.clone()), Rational::from_big(y.clone()));
                assert_eq!((&p + &q).to_big(), &x + &y);
                assert_eq!((&p - &q).to_big(), &x - &y);
                assert_eq!((&p * &q).to_big(), &x * &y);
                if !y.is_zero() {
                    assert_eq!((&p / &q).to_big(), &x / &y);
                }
                assert_eq!(p.cmp(&q), x.cmp(&y));
                // One representation per value: equal numbers are equal data.
                assert_eq!(Rational::from_big(&x * &y), &p * &q);
            }
        }
    }

    #[test]
    fn overflow_moves_to_big_and_back() {
        let max = Rational::from(i64::MAX);
        let sum = &max + &max;
        assert!(matches!(sum.0, Repr::Big(_)));
        let back = &sum - &max;
        assert!(matches!(back.0, Repr::Small(..)));
        assert_eq!(back, max);
        assert_eq!(Rational::from(i64::MIN + 1).abs(), Rational::from(i64::MAX));
        assert!(matches!(
            Rational::from_big(big(i64::MIN as i128, 1)).0,
            Repr::Big(_)
        ));
    }

    #[test]
    fn conversions_round_trip() {
        assert_eq!(Rational::small(6, -4).to_string(), "-3/2");
        assert_eq!(Rational::small(6, -4).to_f64(), -1.5);
        assert_eq!(Rational::small(7, 2).to_integer(), BigInt::from(3));
        assert_eq!(Rational::small(-2, 3).recip(), Rational::small(-3, 2));
        assert!(Rational::small(4, 2).is_integer());
    }

    proptest::proptest! {
        /// Random machine-sized operands, near and far from overflow: every
        /// result equals BigRational's and has its one representation.
        #[test]
        fn operations_agree_with_big_rationals(
            a in proptest::num::i64::ANY,
            b in 1i64..=i64::MAX,
            c in proptest::num::i64::ANY,
            d in 1i64..=i64::MAX,
            shift in 0u32..63,
        ) {
            let (a, c) = (a >> shift, c >> (62 - shift));
            let (x, y) = (big(a.into(), b.into()), big(c.into(), d.into()));
            let (p, q) = (Rational::from_big(x.clone()), Rational::from_big(y.clone()));
            proptest::prop_assert_eq!(&p + &q, Rational::from_big(&x + &y));
            proptest::prop_assert_eq!(&p - &q, Rational::from_big(&x - &y));
            proptest::prop_assert_eq!(&p * &q, Rational::from_big(&x * &y));
            if !y.is_zero() {
                proptest::prop_assert_eq!(&p / &q, Rational::from_big(&x / &y));
            }
            proptest::prop_assert_eq!(p.cmp(&q), x.cmp(&y));
            proptest::prop_assert_eq!(p.pow(3).to_big(), x.pow(3));
        }
    }
}
