//! The inertia operator: checked constant in the body, carried between the
//! mass center and another point (parallel axes), and moved up the rotation
//! tree to the highest frame where it stays invariant, so that the spin
//! angle of an axisymmetric body never appears (the exam's basis b).

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, FrameTree, Vector};

use crate::DeriveError;

/// A 3×3 matrix of expressions.
pub type Matrix = [[Expr; 3]; 3];

/// The inertia operator about a point, on one frame's basis.
#[derive(Clone, Debug)]
pub struct InertiaOperator {
    /// The point.
    pub at: String,
    /// The frame whose basis the matrix is written on.
    pub frame: FrameId,
    /// The matrix.
    pub matrix: Matrix,
    /// The frame it was given in, when it was moved to `frame`.
    pub given_in: FrameId,
    /// Whether `frame`'s own rotation (by a coordinate, from its parent)
    /// would change the matrix: why it is not written higher up the tree.
    pub kept_by_rotation: bool,
}

impl InertiaOperator {
    /// `I(ω)`, on the operator's basis.
    pub fn apply(&self, tree: &FrameTree, omega: &Vector) -> Vector {
        let w = tree.components(omega, self.frame);
        let image: [Expr; 3] = std::array::from_fn(|i| {
            (0..3).fold(Expr::zero(), |acc, j| {
                acc.add(&self.matrix[i][j].mul(&w[j]))
            })
        });
        tree.from_components(self.frame, &image)
    }
}

fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).fold(Expr::zero(), |acc, k| acc.add(&a[i][k].mul(&b[k][j]))))
    })
}

fn transpose(a: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i].clone()))
}

/// The matrix on `to`'s basis of the operator whose matrix on `from`'s
/// basis is `m`: R·m·Rᵀ with R the components of `from`'s vectors on `to`.
pub fn change_basis(tree: &FrameTree, m: &Matrix, from: FrameId, to: FrameId) -> Matrix {
    let r = tree.rotation_matrix(to, from);
    multiply(&multiply(&r, m), &transpose(&r))
}

fn mentions_any(m: &Matrix, symbols: &[Symbol]) -> bool {
    m.iter()
        .flatten()
        .any(|e| symbols.iter().any(|s| e.mentions(s)))
}

/// The symbols of the rotation angles on the path from `ancestor` down to
/// `frame` (exclusive of `ancestor`'s own rotation).
fn angles_between(tree: &FrameTree, ancestor: FrameId, frame: FrameId) -> Option<Vec<Symbol>> {
    let mut out = Vec::new();
    let mut f = frame;
    while f != ancestor {
        let (angle, _) = tree.rotation(f)?;
        out.extend(angle.symbols().into_iter().filter(|s| !s.is_constant()));
        f = tree.parent(f)?;
    }
    Some(out)
}

/// Checks that a matrix given in `frame` is constant in the body attached to
/// `body`: `frame` must be the body's frame or an ancestor whose rotations
/// down to the body leave the matrix unchanged.
pub fn check_constant_in_body(
    tree: &FrameTree,
    matrix: &Matrix,
    frame: FrameId,
    body: FrameId,
) -> Result<(), DeriveError> {
    let not_constant = || DeriveError::InertiaNotConstant {
        frame: tree.frame_name(frame).to_string(),
        body: tree.frame_name(body).to_string(),
    };
    let angles = angles_between(tree, frame, body).ok_or_else(not_constant)?;
    if angles.is_empty() {
        return Ok(());
    }
    let in_body = change_basis(tree, matrix, frame, body);
    if mentions_any(&in_body, &angles) {
        Err(not_constant())
    } else {
        Ok(())
    }
}

/// Where [`simplest_frame`] put the matrix, and why it stopped there.
#[derive(Clone, Debug)]
pub struct SimplestFrame {
    /// The frame whose basis the matrix is written on.
    pub frame: FrameId,
    /// The matrix there.
    pub matrix: Matrix,
    /// Whether `frame`'s own rotation (by a coordinate) would change the
    /// matrix: the reason it went no higher. `false` at the top of the tree
    /// or below a fixed rotation.
    pub kept_by_rotation: bool,
}

/// Moves the matrix up the tree while the rotation it crosses leaves it
/// invariant (its angle does not appear in the moved matrix).
pub fn simplest_frame(tree: &FrameTree, matrix: &Matrix, frame: FrameId) -> SimplestFrame {
    let mut frame = frame;
    let mut matrix = matrix.clone();
    let mut kept_by_rotation = false;
    while let (Some(parent), Some((angle, axis))) = (tree.parent(frame), tree.rotation(frame)) {
        let angles: Vec<Symbol> = angle
            .symbols()
            .into_iter()
            .filter(|s| !s.is_constant())
            .collect();
        if angles.is_empty() {
            break;
        }
        // An invariant matrix that mentions the angle itself is kept by the
        // rotation, which the full path below finds out.
        if tree
            .position_in(axis, frame)
            .is_some_and(|p| is_axisymmetric_about(&matrix, p))
            && !mentions_any(&matrix, &angles)
        {
            // R M Rᵀ = M: the same matrix on the parent's basis.
            frame = parent;
            continue;
        }
        let moved = change_basis(tree, &matrix, frame, parent);
        if mentions_any(&moved, &angles) {
            kept_by_rotation = true;
            break;
        }
        frame = parent;
        matrix = moved;
    }
    SimplestFrame {
        frame,
        matrix,
        kept_by_rotation,
    }
}

/// Whether every rotation about the basis vector at `axis` leaves the
/// matrix unchanged: equal moments about the two other basis vectors, no
/// product of inertia involving them. Exact, and much cheaper than
/// rotating the matrix to find out.
fn is_axisymmetric_about(matrix: &Matrix, axis: usize) -> bool {
    let (next, last) = ((axis + 1) % 3, (axis + 2) % 3);
    matrix[next][next].equals(&matrix[last][last])
        && [
            (next, last),
            (last, next),
            (axis, next),
            (next, axis),
            (axis, last),
            (last, axis),
        ]
        .iter()
        .all(|&(i, j)| matrix[i][j].is_zero())
}

/// m(|r|² E − r rᵀ) on a basis where r has components `r`: the term the
/// parallel-axis theorem adds.
pub fn parallel_axis_term(mass: &Expr, r: &[Expr; 3]) -> Matrix {
    let square = r.iter().fold(Expr::zero(), |acc, x| acc.add(&x.mul(x)));
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let diagonal = if i == j { square.clone() } else { Expr::zero() };
            mass.mul(&diagonal.sub(&r[i].mul(&r[j])))
        })
    })
}

/// The sum of two matrices (`sign` −1 for the difference).
pub fn add_matrices(a: &Matrix, b: &Matrix, sign: i64) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j].add(&b[i][j].mul(&Expr::int(sign)))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag(a: &str, b: &str, c: &str) -> Matrix {
        let mut m: Matrix = Default::default();
        m[0][0] = Expr::param(a);
        m[1][1] = Expr::param(b);
        m[2][2] = Expr::param(c);
        m
    }

    #[test]
    fn axisymmetry_needs_equal_transverse_moments_and_no_products() {
        let top = diag("A", "A", "C");
        assert!(is_axisymmetric_about(&top, 2));
        assert!(!is_axisymmetric_about(&top, 0));
        assert!(!is_axisymmetric_about(&top, 1));
        let mut with_product = top.clone();
        with_product[0][2] = Expr::param("E");
        with_product[2][0] = Expr::param("E");
        assert!(!is_axisymmetric_about(&with_product, 2));
        let mut unequal = top;
        unequal[1][1] = Expr::param("B");
        assert!(!is_axisymmetric_about(&unequal, 2));
    }
}
