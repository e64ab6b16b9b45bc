//! Physical dimensions as rational exponent vectors over kg, m and s.
//!
//! `N` is kg·m/s², `rad` is dimensionless, each prime divides by s. Exponents
//! are rationals because `sqrt` halves them; they are arbitrary precision so
//! that no input can overflow them.

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// The units a `[UNIT]` may name.
pub const UNIT_NAMES: &[&str] = &["kg", "m", "s", "N", "rad"];

/// A dimension: kg^a · m^b · s^c.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Dimension {
    /// Exponents of kg, m and s, in that order.
    pub exponents: [BigRational; 3],
}

impl Dimension {
    /// The dimension of pure numbers and angles.
    pub fn dimensionless() -> Dimension {
        Dimension::default()
    }

    /// kg^kg · m^m · s^s with integer exponents.
    pub fn new(kg: i64, m: i64, s: i64) -> Dimension {
        let r = |e: i64| BigRational::from_integer(BigInt::from(e));
        Dimension {
            exponents: [r(kg), r(m), r(s)],
        }
    }

    /// The dimension of a unit name (`kg`, `m`, `s`, `N`, `rad`, `1`).
    pub fn of_unit(name: &str) -> Option<Dimension> {
        Some(match name {
            "kg" => Dimension::new(1, 0, 0),
            "m" => Dimension::new(0, 1, 0),
            "s" => Dimension::new(0, 0, 1),
            "N" => Dimension::new(1, 1, -2),
            "rad" | "1" => Dimension::dimensionless(),
            _ => return None,
        })
    }

    /// Mass, kg.
    pub fn mass() -> Dimension {
        Dimension::new(1, 0, 0)
    }

    /// Length, m.
    pub fn length() -> Dimension {
        Dimension::new(0, 1, 0)
    }

    /// Time, s.
    pub fn time() -> Dimension {
        Dimension::new(0, 0, 1)
    }

    /// Moment of inertia, kg·m².
    pub fn inertia() -> Dimension {
        Dimension::new(1, 2, 0)
    }

    /// Acceleration, m/s².
    pub fn acceleration() -> Dimension {
        Dimension::new(0, 1, -2)
    }

    /// Force, N = kg·m/s².
    pub fn force() -> Dimension {
        Dimension::new(1, 1, -2)
    }

    /// Torque, N·m = kg·m²/s².
    pub fn torque() -> Dimension {
        Dimension::new(1, 2, -2)
    }

    /// Whether every exponent is zero.
    pub fn is_dimensionless(&self) -> bool {
        self.exponents.iter().all(Zero::is_zero)
    }

    /// The dimension of a product.
    pub fn times(&self, other: &Dimension) -> Dimension {
        Dimension {
            exponents: std::array::from_fn(|i| &self.exponents[i] + &other.exponents[i]),
        }
    }

    /// The dimension of a quotient.
    pub fn over(&self, other: &Dimension) -> Dimension {
        Dimension {
            exponents: std::array::from_fn(|i| &self.exponents[i] - &other.exponents[i]),
        }
    }

    /// The dimension of a power.
    pub fn pow(&self, exponent: &BigRational) -> Dimension {
        Dimension {
            exponents: std::array::from_fn(|i| &self.exponents[i] * exponent),
        }
    }

    /// Divided by s^n: the dimension of the n-th time derivative.
    pub fn per_time(&self, n: u32) -> Dimension {
        let n = BigRational::from_integer(BigInt::from(n));
        let mut exponents = self.exponents.clone();
        exponents[2] -= n;
        Dimension { exponents }
    }
}

fn superscript(exponent: &BigRational) -> String {
    if exponent.is_one() {
        return String::new();
    }
    if !exponent.is_integer() {
        return format!("^({exponent})");
    }
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let text = exponent.to_integer().to_string();
    text.chars()
        .map(|c| match c {
            '-' => '⁻',
            d => d.to_digit(10).map_or(d, |d| DIGITS[d as usize]),
        })
        .collect()
}

impl fmt::Display for Dimension {
    /// `kg·m²/s²`, `1/s`, `dimensionless`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_dimensionless() {
            return f.write_str("dimensionless");
        }
        let names = ["kg", "m", "s"];
        let part = |positive: bool| {
            names
                .iter()
                .zip(&self.exponents)
                .filter(|(_, e)| {
                    if positive {
                        e.is_positive()
                    } else {
                        e.is_negative()
                    }
                })
                .map(|(n, e)| format!("{n}{}", superscript(&e.abs())))
                .collect::<Vec<_>>()
                .join("·")
        };
        let (numerator, denominator) = (part(true), part(false));
        match (numerator.is_empty(), denominator.is_empty()) {
            (_, true) => f.write_str(&numerator),
            (true, false) => write!(f, "1/{denominator}"),
            (false, false) => write!(f, "{numerator}/{denominator}"),
        }
    }
}

impl fmt::Debug for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Dimension({self})")
    }
}

/// What a quantity with dimension `have` lacks to be `want`, as a factor
/// ("a factor kg is missing"), when the two differ.
pub fn missing_factor(have: &Dimension, want: &Dimension) -> Option<String> {
    missing_factor_among(have, want, &|_| false)
}

/// [`missing_factor`], with each unit spelled out after its symbol when a
/// symbol of it is also a name of the model (`declared`): with a
/// parameter named m, "a factor m (metre) is missing", not "a factor m".
pub fn missing_factor_among(
    have: &Dimension,
    want: &Dimension,
    declared: &dyn Fn(&str) -> bool,
) -> Option<String> {
    if have == want {
        return None;
    }
    let factor = want.over(have);
    let inverse = have.over(want);
    let named = |d: &Dimension| {
        let text = d.to_string();
        let ambiguous = ["kg", "m", "s"]
            .iter()
            .zip(&d.exponents)
            .any(|(unit, e)| !e.is_zero() && declared(unit));
        if ambiguous {
            format!("{text} ({})", spelled(&text))
        } else {
            text
        }
    };
    let text = if factor.exponents.iter().all(|e| !e.is_negative()) {
        format!("a factor {} is missing", named(&factor))
    } else if inverse.exponents.iter().all(|e| !e.is_negative()) {
        format!("there is an extra factor {}", named(&inverse))
    } else {
        format!("they differ by a factor {}", named(&factor))
    };
    Some(text)
}

/// A dimension's text with its unit symbols written as words
/// (`kg·m/s²` is `kilogram·metre/second²`).
fn spelled(text: &str) -> String {
    let mut out = String::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        out.push_str(match word.as_str() {
            "kg" => "kilogram",
            "m" => "metre",
            "s" => "second",
            other => other,
        });
        word.clear();
    };
    for c in text.chars() {
        if c.is_ascii_alphabetic() {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimensions_print_as_a_textbook_does() {
        assert_eq!(Dimension::force().to_string(), "kg·m/s²");
        assert_eq!(Dimension::inertia().to_string(), "kg·m²");
        assert_eq!(Dimension::new(0, 0, -1).to_string(), "1/s");
        assert_eq!(Dimension::dimensionless().to_string(), "dimensionless");
        let half = BigRational::new(1.into(), 2.into());
        assert_eq!(Dimension::length().pow(&half).to_string(), "m^(1/2)");
    }

    #[test]
    fn missing_factors_are_named() {
        assert_eq!(
            missing_factor(&Dimension::acceleration(), &Dimension::force()).as_deref(),
            Some("a factor kg is missing")
        );
        assert_eq!(
            missing_factor(&Dimension::force(), &Dimension::acceleration()).as_deref(),
            Some("there is an extra factor kg")
        );
        assert_eq!(missing_factor(&Dimension::mass(), &Dimension::mass()), None);
        // A parameter named m makes "a factor m" ambiguous: the unit is
        // spelled out; a unit no name clashes with is not.
        let m = |name: &str| name == "m";
        assert_eq!(
            missing_factor_among(&Dimension::force(), &Dimension::new(1, 2, -2), &m).as_deref(),
            Some("a factor m (metre) is missing")
        );
        assert_eq!(
            missing_factor_among(&Dimension::acceleration(), &Dimension::force(), &m).as_deref(),
            Some("a factor kg is missing")
        );
        assert_eq!(
            missing_factor_among(&Dimension::new(1, 1, 0), &Dimension::dimensionless(), &m)
                .as_deref(),
            Some("there is an extra factor kg·m (kilogram·metre)")
        );
    }
}
