//! Projections of the moment equation that hold an unknown: LANGUAGE.md's
//! rule for `equations moment at P on …`, a projection that contains an
//! unknown (a motor torque `torque motor on 1 = Gam*z0` that keeps a
//! rotation imposed, a reaction with a moment about P) is accepted when the
//! other projections are the equations of motion and these solve for the
//! unknowns in them, which are then printed with the reactions.
//!
//! The split is by the projections as given: those free of unknowns are
//! the equations of motion (one per coordinate), the others solve the
//! unknowns they hold (one projection per unknown, linear in them). No
//! combination of projections is formed, so each equation printed is one
//! the model asked for.

use eom_cas::{solve_linear, Expr, Symbol};

use crate::dynamics::ProjectedEquation;
use crate::DeriveError;

/// The projections that solve unknowns, and the unknowns' values (in q,
/// q̇ and q̈), in the order of the model's `unknowns`.
#[derive(Clone, Debug)]
pub struct MomentUnknowns {
    /// The projections holding the unknowns, in the order of the axes.
    pub equations: Vec<ProjectedEquation>,
    /// Each unknown they hold, with its value.
    pub values: Vec<(Symbol, Expr)>,
}

/// The projections as equations of motion and, when some hold unknowns,
/// what those solve: `Ok((equations, None))` when none does.
///
/// `Err(None)` when the projections hold unknowns they cannot solve (the
/// caller says which load brings them); an `AxesCount` error when the
/// count is off.
pub fn split(
    projected: Vec<ProjectedEquation>,
    unknowns: &[Symbol],
    coordinates: usize,
) -> Result<(Vec<ProjectedEquation>, Option<MomentUnknowns>), Option<DeriveError>> {
    let axes = projected.len();
    let (bound, free): (Vec<_>, Vec<_>) = projected
        .into_iter()
        .map(|e| (e.residual(), e))
        .partition(|(r, _)| unknowns.iter().any(|u| r.mentions(u)));
    let free: Vec<ProjectedEquation> = free.into_iter().map(|(_, e)| e).collect();
    if bound.is_empty() {
        return if free.len() == coordinates {
            Ok((free, None))
        } else {
            Err(Some(DeriveError::AxesCount {
                axes,
                coordinates,
                unknowns: Vec::new(),
            }))
        };
    }
    let in_bound: Vec<Symbol> = unknowns
        .iter()
        .filter(|u| bound.iter().any(|(r, _)| r.mentions(u)))
        .cloned()
        .collect();
    if free.len() < coordinates && axes == coordinates {
        // The default, or one axis per coordinate: the user did not ask
        // for the unknowns to be solved.
        return Err(None);
    }
    if free.len() != coordinates || bound.len() != in_bound.len() {
        return Err(Some(DeriveError::AxesCount {
            axes,
            coordinates,
            unknowns: in_bound.iter().map(|u| u.to_string()).collect(),
        }));
    }
    let (residuals, bound): (Vec<Expr>, Vec<ProjectedEquation>) = bound.into_iter().unzip();
    let values = solve(&residuals, &in_bound).ok_or(None)?;
    Ok((
        free,
        Some(MomentUnknowns {
            equations: bound,
            values: in_bound.into_iter().zip(values).collect(),
        }),
    ))
}

/// The unknowns from their projections' residuals, when those are linear
/// in them and determine them.
fn solve(residuals: &[Expr], unknowns: &[Symbol]) -> Option<Vec<Expr>> {
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for r in residuals {
        let (coefficients, rest) = r.linear_split(unknowns)?;
        rows.push(coefficients);
        rhs.push(rest.neg());
    }
    solve_linear(&rows, &rhs).ok()
}
