//! Stems: names that say what a value is, made of identifier characters
//! only (`theta_dot`, `phi_0`, `C_over_A`, `A_minus_C_over_A`).
//!
//! A program names each constant it precomputes after its value (the
//! reading shape of [`Program::derived`](crate::Program::derived), which
//! only the program sees), and the printer names each parameter after its
//! symbol; both go through the same spelling, here. A stem is made of the
//! model's names (`[A-Za-z][A-Za-z0-9_]*`), words and `_`, so it is an
//! identifier in most languages, but it is *not* checked against any
//! language's keywords or against other names: a printer makes it one of
//! its identifiers (eom-emit's `rust::identifiers` escapes Rust keywords
//! and makes names unique).

use num_traits::Signed as _;

use eom_cas::present::Shape;
use eom_cas::Symbol;

/// The stem of a symbol's own value: `theta`, `theta_dot` for its rate,
/// `phi_0` for an initial value, `phi_dot_0` for an initial rate.
pub fn symbol_stem(s: &Symbol) -> String {
    match s {
        Symbol::Param(n) | Symbol::Unknown(n) => n.to_string(),
        Symbol::Coord { name, order } => format!("{name}{}", "_dot".repeat(*order as usize)),
        Symbol::Initial { name, order } => {
            format!("{name}{}_0", "_dot".repeat(*order as usize))
        }
        Symbol::Time => "t".into(),
        Symbol::Pi => "pi".into(),
    }
}

/// The longest name made from a shape; longer ones are numbered instead.
const LONGEST_NAME: usize = 40;

/// A name that says what a constant is (`C_over_A`, `A_minus_C_over_A`),
/// or `None` when the shape is too large for one.
pub fn name_of_shape(shape: &Shape) -> Option<String> {
    let name = spell(shape)?;
    (name.len() <= LONGEST_NAME).then_some(name)
}

fn spell(shape: &Shape) -> Option<String> {
    Some(match shape {
        Shape::Number(r) => number_word(r),
        Shape::Symbol(s) => symbol_stem(s),
        Shape::Sum(terms) => {
            let mut out = String::new();
            for (i, t) in terms.iter().enumerate() {
                match t {
                    Shape::Neg(inner) => {
                        out.push_str(if i == 0 { "minus_" } else { "_minus_" });
                        out.push_str(&spell(inner)?);
                    }
                    t => {
                        if i > 0 {
                            out.push_str("_plus_");
                        }
                        out.push_str(&spell(t)?);
                    }
                }
            }
            out
        }
        Shape::Neg(inner) => format!("minus_{}", spell(inner)?),
        Shape::Product(factors) => factors
            .iter()
            .map(spell)
            .collect::<Option<Vec<_>>>()?
            .join("_"),
        Shape::Power(base, e) => match e {
            2 => format!("{}_sq", spell(base)?),
            3 => format!("{}_cubed", spell(base)?),
            e if *e < 0 => format!("{}_pow_minus_{}", spell(base)?, e.abs()),
            e => format!("{}_pow_{e}", spell(base)?),
        },
        Shape::Quotient(n, d) => format!("{}_over_{}", spell(n)?, spell(d)?),
        Shape::Sin(a) => format!("sin_{}", spell(a)?),
        Shape::Cos(a) => format!("cos_{}", spell(a)?),
        Shape::Root(b, 2) => format!("sqrt_{}", spell(b)?),
        Shape::Root(b, 3) => format!("cbrt_{}", spell(b)?),
        Shape::Root(b, i) => format!("root_{i}_{}", spell(b)?),
    })
}

/// A number as a word: `two`, `half`, `n12`, `n3_4ths`.
fn number_word(r: &eom_cas::Rational) -> String {
    const SMALL: [&str; 10] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
    ];
    if r.is_integer() {
        let n = r.numer().to_string();
        return match n.parse::<usize>().ok().and_then(|i| SMALL.get(i)) {
            Some(word) => word.to_string(),
            None => format!("n{n}"),
        };
    }
    match (
        r.numer().to_string().as_str(),
        r.denom().to_string().as_str(),
    ) {
        ("1", "2") => "half".into(),
        ("1", "3") => "third".into(),
        ("1", "4") => "quarter".into(),
        (n, d) => format!("n{n}_{d}ths"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quotient(n: Shape, d: Shape) -> Shape {
        Shape::Quotient(Box::new(n), Box::new(d))
    }

    #[test]
    fn constants_are_named_after_their_value() {
        let c_over_a = quotient(Shape::param("C"), Shape::param("A"));
        assert_eq!(name_of_shape(&c_over_a).as_deref(), Some("C_over_A"));
        let a_minus_c = Shape::Sum(vec![
            Shape::param("A"),
            Shape::Neg(Box::new(Shape::param("C"))),
        ]);
        let shape = quotient(a_minus_c, Shape::param("A"));
        assert_eq!(name_of_shape(&shape).as_deref(), Some("A_minus_C_over_A"));
        let mgl = Shape::Product(vec![
            Shape::Number(eom_cas::Rational::from(2)),
            Shape::param("m"),
            Shape::Power(Box::new(Shape::param("l")), 2),
        ]);
        assert_eq!(name_of_shape(&mgl).as_deref(), Some("two_m_l_sq"));
    }

    #[test]
    fn symbols_numbers_and_long_shapes() {
        assert_eq!(symbol_stem(&Symbol::coord("theta", 1)), "theta_dot");
        assert_eq!(symbol_stem(&Symbol::initial("phi", 1)), "phi_dot_0");
        let half = eom_cas::Rational::small(1, 2);
        assert_eq!(number_word(&half), "half");
        assert_eq!(number_word(&eom_cas::Rational::small(3, 4)), "n3_4ths");
        assert_eq!(number_word(&eom_cas::Rational::from(12)), "n12");
        let long = Shape::Product((0..12).map(|_| Shape::param("mass")).collect());
        assert_eq!(name_of_shape(&long), None);
    }
}
