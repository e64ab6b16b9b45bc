//! The model language's expression syntax: the string that every JSON
//! expression carries, which the language's expression parser reads back
//! (`(A*sin(theta)^2 + C*cos(theta)^2)*psi' + C*phi'*cos(theta)`).
//!
//! The syntax is defined once, by [`Shape`]'s `Display` in `eom-cas`; this
//! module names it for the emitters.

use eom_cas::present::Shape;

/// The expression as the model language writes it: the `expression` string
/// of the JSON output, which parses back to the same value.
///
/// ```
/// use eom_cas::present::Shape;
/// let s = Shape::Sum(vec![
///     Shape::Product(vec![Shape::coord("psi", 1), Shape::Cos(Box::new(Shape::coord("theta", 0)))]),
///     Shape::coord("phi", 1),
/// ]);
/// assert_eq!(eom_emit::source(&s), "psi'*cos(theta) + phi'");
/// ```
pub fn source(shape: &Shape) -> String {
    shape.to_string()
}
