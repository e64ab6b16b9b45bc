//! Exact numbers: decimal literals (`12`, `0.5`, `1.2e-3` as rationals,
//! never floats), and the folding of constant expressions, which finds zero
//! divisors and reads exponents.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::limits::{MAX_DECIMAL_EXPONENT, MAX_NUMBER_DIGITS};
use crate::syntax::{Expr, ExprKind};

/// Why a literal could not become a rational.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NumberError {
    /// More digits than [`MAX_NUMBER_DIGITS`].
    TooManyDigits,
    /// An exponent beyond [`MAX_DECIMAL_EXPONENT`].
    ExponentTooLarge,
    /// Not of the form `DIGITS[.DIGITS][e[+-]DIGITS]`.
    Malformed,
}

/// Parses `DIGITS[.DIGITS][(e|E)[+|-]DIGITS]` exactly.
pub fn parse_decimal(text: &str) -> Result<BigRational, NumberError> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], Some(&text[i + 1..])),
        None => (text, None),
    };
    let (whole, fraction) = match mantissa.split_once('.') {
        Some((w, f)) => (w, f),
        None => (mantissa, ""),
    };
    let all_digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !all_digits(whole) || (mantissa.contains('.') && !all_digits(fraction)) {
        return Err(NumberError::Malformed);
    }
    if whole.len() + fraction.len() > MAX_NUMBER_DIGITS {
        return Err(NumberError::TooManyDigits);
    }
    let decimal_exponent: i64 = match exponent {
        None => 0,
        Some(e) => {
            let digits = e.strip_prefix(['+', '-']).unwrap_or(e);
            if !all_digits(digits) {
                return Err(NumberError::Malformed);
            }
            let digits = digits.trim_start_matches('0');
            if digits.len() > 6 {
                return Err(NumberError::ExponentTooLarge);
            }
            let magnitude: i64 = if digits.is_empty() {
                0
            } else {
                digits.parse().map_err(|_| NumberError::Malformed)?
            };
            if magnitude > i64::from(MAX_DECIMAL_EXPONENT) {
                return Err(NumberError::ExponentTooLarge);
            }
            if e.starts_with('-') {
                -magnitude
            } else {
                magnitude
            }
        }
    };
    let digits = format!("{whole}{fraction}");
    let numerator: BigInt = digits.parse().map_err(|_| NumberError::Malformed)?;
    // fraction.len() is bounded by MAX_NUMBER_DIGITS, so this cannot overflow.
    let shift = decimal_exponent - fraction.len() as i64;
    let scale = pow10(shift.unsigned_abs());
    Ok(if shift >= 0 {
        BigRational::from_integer(numerator * scale)
    } else if numerator.is_zero() {
        BigRational::zero()
    } else {
        BigRational::new(numerator, scale)
    })
}

fn pow10(exponent: u64) -> BigInt {
    let exponent = usize::try_from(exponent).unwrap_or(usize::MAX);
    num_traits::pow(BigInt::from(10), exponent).max(BigInt::one())
}

/// Constants larger than this (in bits) are not folded: folding is only for
/// spotting zero divisors and reading exponents.
const MAX_FOLDED_BITS: u64 = 1 << 16;

/// The value of a constant expression (numbers and arithmetic), when it is
/// one and stays of reasonable size.
pub fn fold(expr: &Expr) -> Option<BigRational> {
    let small =
        |v: BigRational| (v.numer().bits() + v.denom().bits() <= MAX_FOLDED_BITS).then_some(v);
    match &expr.kind {
        ExprKind::Number { value, .. } => Some(value.clone()),
        ExprKind::Negate(inner) => fold(inner).map(|v| -v),
        ExprKind::Sum(terms) => {
            let mut total = BigRational::zero();
            for (negated, term) in terms {
                let value = fold(term)?;
                total = small(if *negated {
                    total - value
                } else {
                    total + value
                })?;
            }
            Some(total)
        }
        ExprKind::Product(factors) => {
            let mut total = BigRational::one();
            for (divides, factor) in factors {
                let value = fold(factor)?;
                total = if *divides {
                    if value.is_zero() {
                        return None;
                    }
                    small(total / value)?
                } else {
                    small(total * value)?
                };
            }
            Some(total)
        }
        ExprKind::Power(base, exponent) => {
            let base = fold(base)?;
            let exponent = fold(exponent)?;
            if !exponent.is_integer()
                || exponent.abs() > BigRational::from_integer(BigInt::from(1024))
            {
                return None;
            }
            let power = i32::try_from(exponent.to_integer()).ok()?;
            if power < 0 && base.is_zero() {
                return None;
            }
            if base.numer().bits().saturating_add(base.denom().bits())
                * u64::from(power.unsigned_abs())
                > MAX_FOLDED_BITS
            {
                return None;
            }
            small(num_traits::Pow::pow(&base, power))
        }
        ExprKind::Variable(_) | ExprKind::Call { .. } | ExprKind::All => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ratio(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(parse_decimal("12"), Ok(ratio(12, 1)));
        assert_eq!(parse_decimal("0.5"), Ok(ratio(1, 2)));
        assert_eq!(parse_decimal("1.2e-3"), Ok(ratio(3, 2500)));
        assert_eq!(parse_decimal("4e-4"), Ok(ratio(1, 2500)));
        assert_eq!(parse_decimal("9.81"), Ok(ratio(981, 100)));
        assert_eq!(parse_decimal("2E+2"), Ok(ratio(200, 1)));
        assert_eq!(parse_decimal("0.000"), Ok(ratio(0, 1)));
    }

    #[test]
    fn limits_are_errors_not_hangs() {
        assert_eq!(
            parse_decimal("1e999999999999"),
            Err(NumberError::ExponentTooLarge)
        );
        assert_eq!(parse_decimal("1e5000"), Err(NumberError::ExponentTooLarge));
        let long = "1".repeat(MAX_NUMBER_DIGITS + 1);
        assert_eq!(parse_decimal(&long), Err(NumberError::TooManyDigits));
        assert_eq!(parse_decimal("1.e3"), Err(NumberError::Malformed));
    }
}
