//! Exact linear algebra over expressions: determinants and the solution of
//! small linear systems (the solved form M(q)·q̈ = f, the reactions).

use crate::Expr;

/// The system has no unique solution: its matrix is identically singular.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SingularSystem;

impl std::fmt::Display for SingularSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the linear system is singular for every value of its symbols")
    }
}

impl std::error::Error for SingularSystem {}

/// The determinant of a square matrix, by fraction-free expansion along the
/// first column with exact zero skipping (matrices here are at most 6×6 and
/// sparse).
pub fn determinant(m: &[Vec<Expr>]) -> Expr {
    match m.len() {
        0 => Expr::one(),
        1 => m[0][0].clone(),
        2 => m[0][0].mul(&m[1][1]).sub(&m[0][1].mul(&m[1][0])),
        n => {
            let mut total = Expr::zero();
            for i in 0..n {
                if m[i][0].is_zero() {
                    continue;
                }
                let minor: Vec<Vec<Expr>> = (0..n)
                    .filter(|&r| r != i)
                    .map(|r| m[r][1..].to_vec())
                    .collect();
                let term = m[i][0].mul(&determinant(&minor));
                total = if i % 2 == 0 {
                    total.add(&term)
                } else {
                    total.sub(&term)
                };
            }
            total
        }
    }
}

/// Cramer's rule without the division: `(numerators, det)` with
/// `x_i = numerators[i] / det`. For polynomial entries everything stays
/// polynomial, which makes identities on the solution cheap to decide.
pub fn cramer(m: &[Vec<Expr>], b: &[Expr]) -> (Vec<Expr>, Expr) {
    let det = determinant(m);
    let numerators = (0..b.len())
        .map(|i| {
            let replaced: Vec<Vec<Expr>> = m
                .iter()
                .zip(b)
                .map(|(row, bi)| {
                    let mut r = row.clone();
                    r[i] = bi.clone();
                    r
                })
                .collect();
            determinant(&replaced)
        })
        .collect();
    (numerators, det)
}

/// Solves `m·x = b` exactly by Gaussian elimination, choosing as pivot the
/// simplest entry that is not identically zero.
pub fn solve_linear(m: &[Vec<Expr>], b: &[Expr]) -> Result<Vec<Expr>, SingularSystem> {
    let n = b.len();
    let mut rows: Vec<Vec<Expr>> = m
        .iter()
        .zip(b)
        .map(|(row, bi)| {
            let mut r = row.clone();
            r.push(bi.clone());
            r
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n)
            .filter(|&r| !rows[r][col].is_zero())
            .min_by_key(|&r| size(&rows[r][col]))
            .ok_or(SingularSystem)?;
        rows.swap(col, pivot);
        let inverse = rows[col][col].recip().ok_or(SingularSystem)?;
        for r in 0..n {
            if r == col || rows[r][col].is_zero() {
                continue;
            }
            let factor = rows[r][col].mul(&inverse);
            let pivot_row = rows[col].clone();
            for (entry, p) in rows[r].iter_mut().zip(&pivot_row).skip(col) {
                *entry = entry.sub(&factor.mul(p));
            }
        }
    }
    (0..n)
        .map(|i| rows[i][n].div(&rows[i][i]).ok_or(SingularSystem))
        .collect()
}

fn size(e: &Expr) -> usize {
    e.numerator().terms().len() + e.denominator().len()
}
