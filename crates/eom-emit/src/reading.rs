//! What both printers (LaTeX and text) need to know about a [`Shape`]
//! before they print it: where its sign is, which factors a product really
//! has, whether a function's argument can go without parentheses.

use eom_cas::present::Shape;
use num_traits::Signed;

/// Splits off a leading minus sign: `Neg(x)` is `(true, x)`, and so is a
/// product whose first factor is `Neg(x)` or a quotient whose numerator is.
/// A sum then prints `a − x y` rather than `a + (−x) y`.
pub(crate) fn split_sign(shape: &Shape) -> (bool, Shape) {
    match shape {
        Shape::Neg(inner) => {
            let (negative, magnitude) = split_sign(inner);
            (!negative, magnitude)
        }
        Shape::Number(r) if r.is_negative() => (true, Shape::Number(-r.clone())),
        Shape::Product(factors) if !factors.is_empty() => {
            let (negative, first) = split_sign(&factors[0]);
            if !negative {
                return (false, shape.clone());
            }
            let mut rest = vec![first];
            rest.extend(factors[1..].iter().cloned());
            (true, Shape::Product(rest))
        }
        Shape::Quotient(n, d) => {
            let (negative, numerator) = split_sign(n);
            if !negative {
                return (false, shape.clone());
            }
            (true, Shape::Quotient(Box::new(numerator), d.clone()))
        }
        _ => (false, shape.clone()),
    }
}

/// The factors of a product with nested products flattened (a product of
/// products reads as one row of factors).
pub(crate) fn flat_factors(factors: &[Shape]) -> Vec<&Shape> {
    let mut out = Vec::with_capacity(factors.len());
    for f in factors {
        match f {
            Shape::Product(inner) => out.extend(flat_factors(inner)),
            other => out.push(other),
        }
    }
    out
}

/// Whether a sine or cosine of this argument prints without parentheses
/// (`sin θ`): a single symbol or an integer.
pub(crate) fn is_simple_argument(arg: &Shape) -> bool {
    match arg {
        Shape::Symbol(_) => true,
        Shape::Number(r) => r.is_integer() && !r.is_negative(),
        _ => false,
    }
}

/// Whether a factor is a sine or cosine, or a power of one (`sin²θ`).
pub(crate) fn is_trig(shape: &Shape) -> bool {
    match shape {
        Shape::Sin(_) | Shape::Cos(_) => true,
        Shape::Power(base, _) => matches!(**base, Shape::Sin(_) | Shape::Cos(_)),
        _ => false,
    }
}

/// Whether a factor prints starting with a number (`2`, `3^2`), so that
/// juxtaposing it after another factor needs a multiplication sign.
pub(crate) fn starts_with_number(shape: &Shape) -> bool {
    match shape {
        Shape::Number(_) => true,
        Shape::Power(base, _) => starts_with_number(base),
        _ => false,
    }
}

/// Whether a shape needs parentheses as a factor of a product or the base
/// of a power: a sum or a negation.
pub(crate) fn is_additive(shape: &Shape) -> bool {
    matches!(shape, Shape::Sum(_) | Shape::Neg(_))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_product_with_a_negative_first_factor_is_negative() {
        let p = Shape::Product(vec![
            Shape::Neg(Box::new(Shape::param("m"))),
            Shape::param("g"),
        ]);
        let (negative, magnitude) = split_sign(&p);
        assert!(negative);
        assert_eq!(
            magnitude,
            Shape::Product(vec![Shape::param("m"), Shape::param("g")])
        );
    }

    #[test]
    fn a_double_negation_is_positive() {
        let s = Shape::Neg(Box::new(Shape::Neg(Box::new(Shape::param("m")))));
        assert_eq!(split_sign(&s), (false, Shape::param("m")));
    }

    #[test]
    fn nested_products_flatten() {
        let inner = Shape::Product(vec![Shape::param("g"), Shape::param("l")]);
        let p = [Shape::param("m"), inner];
        assert_eq!(flat_factors(&p).len(), 3);
    }
}
