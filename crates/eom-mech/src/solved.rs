//! The solved form M(q)·q̈ = f(q, q̇): the mass matrix and forcing read off
//! the equations of motion exactly, the accelerations where M is regular,
//! and the configurations where it is singular.

use eom_cas::{cramer, Expr, Factored, Poly, Symbol};

use crate::speeds::Speeds;
use crate::DeriveError;

/// Where the mass matrix is singular: a factor of its determinant.
#[derive(Clone, Debug)]
pub struct Singularity {
    /// The factor that vanishes (`sin θ`).
    pub factor: Expr,
    /// When the factor is sin q or cos q: the coordinate and the angles in
    /// [0, 2π) where it vanishes (θ = 0, π).
    pub zeros: Option<(Symbol, Vec<Expr>)>,
}

/// M(q)·q̈ = f(q, q̇).
#[derive(Clone, Debug)]
pub struct SolvedForm {
    /// q̈, in coordinate order.
    pub accelerations_of: Vec<Symbol>,
    /// M(q).
    pub mass_matrix: Vec<Vec<Expr>>,
    /// f(q, q̇).
    pub forcing: Vec<Expr>,
    /// det M.
    pub determinant: Expr,
    /// det M factored, once: the singularities below are its factors that
    /// can vanish on the motion, and the simulator reads its parameter
    /// atoms too (A = 0 makes M singular for those values).
    pub determinant_factors: Factored,
    /// det M · q̈ᵢ (Cramer's numerators): q̈ᵢ = numerators[i] / det M.
    pub numerators: Vec<Expr>,
    /// q̈ = M⁻¹ f, `None` when M is singular everywhere.
    pub accelerations: Option<Vec<Expr>>,
    /// The factors of det M that can vanish.
    pub singularities: Vec<Singularity>,
    /// The chosen speeds, when the unknowns are their rates: a rate q̇ or an
    /// acceleration q̈ met on the motion is first written in the speeds.
    pub speeds: Option<Speeds>,
}

impl SolvedForm {
    /// Whether `e` vanishes once the accelerations are the solved ones.
    /// For `e` linear in q̈ (a time derivative of a first integral, an
    /// equation) this multiplies through by det M and stays polynomial:
    /// Σ gᵢ·Nᵢ + h·det M = 0.
    pub fn vanishes_on_motion(&self, e: &Expr) -> bool {
        let e = &self.in_speeds(e);
        match e.linear_split(&self.accelerations_of) {
            Some((g, h)) if self.accelerations.is_some() => {
                let total = g
                    .iter()
                    .zip(&self.numerators)
                    .fold(h.mul(&self.determinant), |acc, (gi, ni)| {
                        acc.add(&gi.mul(ni))
                    });
                total.is_zero()
            }
            _ => self.on_motion(e).is_some_and(|x| x.is_zero()),
        }
    }

    /// Replaces every q̈ in `e` by its solved value. For `e` linear in q̈
    /// this is (Σ gᵢ·Nᵢ + h·det M)/det M, one division instead of one per
    /// term.
    pub fn on_motion(&self, e: &Expr) -> Option<Expr> {
        let acc = self.accelerations.as_ref()?;
        let e = self.in_speeds(e);
        if let Some((g, h)) = e.linear_split(&self.accelerations_of) {
            if g.iter().all(Expr::is_zero) {
                return Some(h);
            }
            let numerator = g
                .iter()
                .zip(&self.numerators)
                .fold(h.mul(&self.determinant), |sum, (gi, ni)| {
                    sum.add(&gi.mul(ni))
                });
            return numerator.div(&self.determinant);
        }
        e.substitute(&|s| {
            self.accelerations_of
                .iter()
                .position(|q| q == s)
                .map(|i| acc[i].clone())
        })
        .ok()
    }
}

impl SolvedForm {
    fn in_speeds(&self, e: &Expr) -> Expr {
        match &self.speeds {
            Some(speeds) => speeds.in_speeds(e),
            None => e.clone(),
        }
    }
}

/// Reads M and f off the residuals (dynamic − actions) of the equations.
pub fn solve(residuals: &[Expr], accelerations_of: Vec<Symbol>) -> Result<SolvedForm, DeriveError> {
    let mut mass_matrix = Vec::new();
    let mut forcing = Vec::new();
    for (i, r) in residuals.iter().enumerate() {
        let (row, rest) = r
            .linear_split(&accelerations_of)
            .ok_or(DeriveError::NotLinearInAccelerations(i))?;
        mass_matrix.push(row);
        forcing.push(rest.neg());
    }
    let (numerators, det) = cramer(&mass_matrix, &forcing);
    let accelerations = if det.is_zero() {
        None
    } else {
        numerators.iter().map(|n| n.div(&det)).collect()
    };
    let determinant_factors = det.factored();
    Ok(SolvedForm {
        singularities: singularities(&determinant_factors),
        determinant_factors,
        accelerations_of,
        mass_matrix,
        forcing,
        determinant: det,
        numerators,
        accelerations,
        speeds: None,
    })
}

fn singularities(factored: &Factored) -> Vec<Singularity> {
    factored
        .factors
        .iter()
        .filter(|(_, k)| *k > 0)
        .map(|(p, _)| Singularity {
            factor: Expr::from_poly(p.clone()),
            zeros: trig_zeros(p),
        })
        .collect()
}

/// The zeros of sin q (0, π) or cos q (π/2, 3π/2) for a coordinate q.
fn trig_zeros(p: &Poly) -> Option<(Symbol, Vec<Expr>)> {
    use eom_cas::{Angle, Atom};
    let [t] = p.terms() else { return None };
    let [(atom, 1)] = t.mono.factors() else {
        return None;
    };
    let pi = Expr::symbol(Symbol::Pi);
    let half = |k: i64| pi.mul(&Expr::frac(k, 2));
    match atom {
        Atom::Sin(Angle::Symbol(q @ Symbol::Coord { order: 0, .. })) => {
            Some((q.clone(), vec![Expr::zero(), pi.clone()]))
        }
        Atom::Cos(Angle::Symbol(q @ Symbol::Coord { order: 0, .. })) => {
            Some((q.clone(), vec![half(1), half(3)]))
        }
        _ => None,
    }
}
