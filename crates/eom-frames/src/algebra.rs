//! Exact 3-vectors and 3×3 matrices of [`Expr`]: the component arithmetic
//! that rotation matrices, resolution on a basis and cross products share.
//!
//! Products skip zero factors before multiplying: most entries of an
//! elementary rotation are 0 or 1, and multiplying canonical polynomials is
//! the expensive step.

use eom_cas::Expr;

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
    } else {
        a.mul(b)
    }
}

/// Whether `e` is the constant one (its canonical form is unique).
pub(crate) fn is_one(e: &Expr) -> bool {
    e.is_polynomial() && e.numerator().is_one()
}

/// Σ aᵢ·bᵢ.
pub(crate) fn dot(a: &Components, b: &Components) -> Expr {
    (0..3).map(|i| product(&a[i], &b[i])).sum()
}

/// `a × b` on a right-handed orthonormal basis.
pub(crate) fn cross(a: &Components, b: &Components) -> Components {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        product(&a[j], &b[k]).sub(&product(&a[k], &b[j]))
    })
}

/// `a + b`.
pub(crate) fn add(a: &Components, b: &Components) -> Components {
    std::array::from_fn(|i| &a[i] + &b[i])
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
    std::array::from_fn(|j| (0..3).map(|i| product(&m[i][j], &v[i])).sum())
}

/// `mᵀ`.
pub(crate) fn transpose(m: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

/// `a · b`.
pub(crate) fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| product(&a[i][k], &b[k][j])).sum())
    })
}

/// The matrix whose columns are `columns`.
pub(crate) fn from_columns(columns: [Components; 3]) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i].clone()))
}

/// The image of `v` by the right-handed rotation of `angle` about the unit
/// vector `axis` (Rodrigues):
/// V' = V + sin α (k × V) + (1 − cos α) k × (k × V).
pub(crate) fn rodrigues(axis: &Components, sin: &Expr, cos: &Expr, v: &Components) -> Components {
    let k_v = cross(axis, v);
    let k_k_v = cross(axis, &k_v);
    let versine = Expr::one().sub(cos);
    add(&add(v, &scale(sin, &k_v)), &scale(&versine, &k_k_v))
}
