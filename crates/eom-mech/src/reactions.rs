//! The unknowns (reaction components) solved from the resultant equation
//! m·a_G = R, projected on the basis the reaction is written in.

use eom_cas::{solve_linear, Expr, Symbol};
use eom_frames::{FrameId, FrameTree, Vector};

use crate::DeriveError;

/// The solved unknowns.
#[derive(Clone, Debug)]
pub struct Reactions {
    /// The basis the resultant equation was projected on.
    pub basis: FrameId,
    /// Each unknown with its value (in q, q̇, q̈), in declaration order.
    pub values: Vec<(Symbol, Expr)>,
}

/// The frame whose basis holds every unit vector of `v`, preferring the
/// one nearest the referential; the referential when none does.
pub(crate) fn basis_of(tree: &FrameTree, v: &Vector) -> FrameId {
    tree.frames()
        .find(|f| {
            let basis = tree.basis(*f);
            v.terms().iter().all(|(e, _)| basis.contains(e))
        })
        .unwrap_or_else(|| tree.referential())
}

/// Solves m·a_G = resultant for the unknowns.
pub fn solve(
    tree: &FrameTree,
    mass_acceleration: &Vector,
    resultant: &Vector,
    unknowns: &[Symbol],
) -> Result<Option<Reactions>, DeriveError> {
    if unknowns.is_empty() {
        return Ok(None);
    }
    let with_unknowns = Vector::from_terms(
        resultant
            .terms()
            .iter()
            .filter(|(_, c)| unknowns.iter().any(|u| c.mentions(u)))
            .cloned(),
    );
    let basis = basis_of(tree, &with_unknowns);
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for e in tree.basis(basis) {
        let unit = Vector::unit(e);
        let residual = tree
            .dot(mass_acceleration, &unit)
            .sub(&tree.dot(resultant, &unit));
        let (coefficients, rest) = residual
            .linear_split(unknowns)
            .ok_or(DeriveError::ReactionsNotLinear)?;
        // residual = m a·e − R·e = Σ (−cⱼ)·uⱼ + rest = 0  ⇒  Σ cⱼ·uⱼ = rest
        rows.push(coefficients.iter().map(Expr::neg).collect::<Vec<_>>());
        rhs.push(rest);
    }
    let chosen =
        independent_rows(&rows, unknowns.len()).ok_or(DeriveError::ReactionsUndetermined)?;
    let m: Vec<Vec<Expr>> = chosen.iter().map(|&i| rows[i].clone()).collect();
    let b: Vec<Expr> = chosen.iter().map(|&i| rhs[i].clone()).collect();
    let x = solve_linear(&m, &b).map_err(|_| DeriveError::ReactionsUndetermined)?;
    Ok(Some(Reactions {
        basis,
        values: unknowns.iter().cloned().zip(x).collect(),
    }))
}

/// `n` rows whose square submatrix is regular, trying row subsets in order.
pub(crate) fn independent_rows(rows: &[Vec<Expr>], n: usize) -> Option<Vec<usize>> {
    if n > rows.len() {
        return None;
    }
    let mut choice: Vec<usize> = (0..n).collect();
    loop {
        let m: Vec<Vec<Expr>> = choice.iter().map(|&i| rows[i].clone()).collect();
        if !eom_cas::determinant(&m).is_zero() {
            return Some(choice);
        }
        // next combination
        let mut i = n;
        loop {
            if i == 0 {
                return None;
            }
            i -= 1;
            if choice[i] < rows.len() - n + i {
                choice[i] += 1;
                for j in i + 1..n {
                    choice[j] = choice[j - 1] + 1;
                }
                break;
            }
        }
    }
}
