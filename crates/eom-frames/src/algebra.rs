//! Exact 3-vectors and 3×3 matrices of [`Expr`]: the component arithmetic
//! that rotation matrices, resolution on a basis and cross products share.
//!
//! Products skip zero factors before multiplying: most entries of an
//! elementary rotation are 0 or 1, and multiplying canonical polynomials is
//! the expensive step.

use eom_cas::{rational_to_f64, Angle, Atom, Expr, Poly, Symbol};

/// Components on one frame's basis.
pub(crate) type Components = [Expr; 3];

/// A 3×3 matrix, `m[row][column]`.
pub(crate) type Matrix = [[Expr; 3]; 3];

/// The components of the basis vector at `position`.
pub(crate) fn basis_vector(position: usize) -> Components {
    std::array::from_fn(|i| {
        if i == position {
            Expr::one()
        } else {
            Expr::zero()
        }
    })
}

/// The identity matrix.
pub(crate) fn identity() -> Matrix {
    std::array::from_fn(basis_vector)
}

/// `a · b`, skipping zero factors.
pub(crate) fn product(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero() || b.is_zero() {
        Expr::zero()
    } else if is_one(a) {
        b.clone()
    } else if is_one(b) {
        a.clone()
    } else if is_minus_one(a) {
        b.neg()
    } else if is_minus_one(b) {
        a.neg()
    } else {
        a.mul(b)
    }
}

/// Whether `e` is the constant one (its canonical form is unique).
pub(crate) fn is_one(e: &Expr) -> bool {
    e.is_polynomial() && e.numerator().is_one()
}

/// Whether `e` is the constant −1.
pub(crate) fn is_minus_one(e: &Expr) -> bool {
    // An integer whose nearest f64 is −1 is −1: no allocation to compare.
    e.is_polynomial()
        && matches!(e.numerator().terms(), [t] if t.mono.is_one()
            && t.coef.is_integer()
            && rational_to_f64(&t.coef) == -1.0)
}

/// `a + b`, skipping zero terms.
pub(crate) fn plus(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero() {
        b.clone()
    } else if b.is_zero() {
        a.clone()
    } else {
        a.add(b)
    }
}

/// `a − b`, skipping zero terms.
pub(crate) fn minus(a: &Expr, b: &Expr) -> Expr {
    if b.is_zero() {
        a.clone()
    } else if a.is_zero() {
        b.neg()
    } else {
        a.sub(b)
    }
}

/// The sum, skipping zero terms.
pub(crate) fn total(terms: impl IntoIterator<Item = Expr>) -> Expr {
    terms.into_iter().fold(
        Expr::zero(),
        |acc, t| if acc.is_zero() { t } else { plus(&acc, &t) },
    )
}

/// Σ aᵢ·bᵢ.
pub(crate) fn dot(a: &Components, b: &Components) -> Expr {
    total((0..3).map(|i| product(&a[i], &b[i])))
}

/// `a × b` on a right-handed orthonormal basis.
pub(crate) fn cross(a: &Components, b: &Components) -> Components {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        minus(&product(&a[j], &b[k]), &product(&a[k], &b[j]))
    })
}

/// `a + b`.
pub(crate) fn add(a: &Components, b: &Components) -> Components {
    std::array::from_fn(|i| plus(&a[i], &b[i]))
}

/// `s · a`.
pub(crate) fn scale(s: &Expr, a: &Components) -> Components {
    std::array::from_fn(|i| product(s, &a[i]))
}

/// `m · v`.
pub(crate) fn apply(m: &Matrix, v: &Components) -> Components {
    std::array::from_fn(|i| dot(&m[i], v))
}

/// `mᵀ · v`.
pub(crate) fn apply_transposed(m: &Matrix, v: &Components) -> Components {
    std::array::from_fn(|j| total((0..3).map(|i| product(&m[i][j], &v[i]))))
}

/// `mᵀ`.
pub(crate) fn transpose(m: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

/// `a · b`.
pub(crate) fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| total((0..3).map(|k| product(&a[i][k], &b[k][j]))))
    })
}

/// The matrix whose columns are `columns`.
pub(crate) fn from_columns(columns: [Components; 3]) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i].clone()))
}

/// `δₚ × v`, the cross product by the basis vector at `position`: a
/// permutation with one sign change, no multiplication.
pub(crate) fn basis_cross(position: usize, v: &Components) -> Components {
    let (next, last) = ((position + 1) % 3, (position + 2) % 3);
    let mut out = Components::default();
    out[next] = v[last].neg();
    out[last] = v[next].clone();
    out
}

/// sin and cos of an angle. A plain coordinate or parameter takes the
/// short way to the atoms the canonical form would build (a test checks
/// they are identical); anything else is expanded by `eom_cas`.
pub(crate) fn sin_cos(angle: &Expr) -> (Expr, Expr) {
    match angle.as_symbol() {
        Some(s @ (Symbol::Coord { .. } | Symbol::Param(_))) => {
            let atom =
                |f: fn(Angle) -> Atom| Expr::from_poly(Poly::atom(f(Angle::Symbol(s.clone()))));
            (atom(Atom::Sin), atom(Atom::Cos))
        }
        _ => (angle.sin(), angle.cos()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_short_way_to_sin_and_cos_builds_the_canonical_atoms() {
        for angle in [
            Expr::coord("theta", 0),
            Expr::coord("psi", 2),
            Expr::param("beta"),
        ] {
            assert_eq!(sin_cos(&angle), (angle.sin(), angle.cos()));
        }
        let sum = Expr::coord("psi", 0) + Expr::param("beta");
        assert_eq!(sin_cos(&sum), (sum.sin(), sum.cos()));
    }

    #[test]
    fn the_basis_cross_product_is_the_cross_product() {
        let v = [Expr::param("a"), Expr::param("b"), Expr::param("c")];
        for p in 0..3 {
            assert_eq!(basis_cross(p, &v), cross(&basis_vector(p), &v));
        }
    }
}
