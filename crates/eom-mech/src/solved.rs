//! The solved form M(q)·q̈ = f(q, q̇): the mass matrix and forcing read off
//! the equations of motion exactly, the accelerations where M is regular,
//! and the configurations where it is singular.

use eom_cas::{cramer, Expr, Factored, Poly, Symbol};

use crate::constraints::ImplicitSpeeds;
use crate::sampled::{Motion, States};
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

/// The most speeds whose accelerations are solved in closed form (Cramer's
/// rule, read by a student); beyond, numbers solve M·u̇ = f (M symmetric
/// positive definite: Cholesky), and identities on the motion are decided
/// at random exact states ([`crate::sampled`]).
pub const SYMBOLIC_SPEEDS: usize = 3;

/// M(q)·q̈ = f(q, q̇).
#[derive(Clone, Debug)]
pub struct SolvedForm {
    /// q̈, in coordinate order.
    pub accelerations_of: Vec<Symbol>,
    /// M(q).
    pub mass_matrix: Vec<Vec<Expr>>,
    /// f(q, q̇).
    pub forcing: Vec<Expr>,
    /// The accelerations in closed form, up to [`SYMBOLIC_SPEEDS`] speeds.
    pub cramer: Option<Cramer>,
    /// The chosen speeds, when the unknowns are their rates: a rate q̇ or an
    /// acceleration q̈ met on the motion is first written in the speeds.
    pub speeds: Option<Speeds>,
    /// Without closed-form accelerations, the random states identities on
    /// the motion are decided at, drawn once from M and f (which are not to
    /// change after).
    pub sampled: Option<States>,
    /// The velocity constraints kept implicit: then M and f are over every
    /// speed and the motion is M·u̇ = f + Bᵀλ with B·u̇ = −c.
    pub constraint: Option<ImplicitSpeeds>,
}

/// q̈ = M⁻¹ f by Cramer's rule.
#[derive(Clone, Debug)]
pub struct Cramer {
    /// det M, not zero.
    pub determinant: Expr,
    /// det M factored, once: the singularities below are its factors that
    /// can vanish on the motion, and the simulator reads its parameter
    /// atoms too (A = 0 makes M singular for those values).
    pub determinant_factors: Factored,
    /// det M · q̈ᵢ (Cramer's numerators): q̈ᵢ = numerators[i] / det M.
    pub numerators: Vec<Expr>,
    /// q̈ = M⁻¹ f.
    pub accelerations: Vec<Expr>,
    /// The factors of det M that can vanish.
    pub singularities: Vec<Singularity>,
}

impl SolvedForm {
    /// det M, when the accelerations are solved in closed form.
    pub fn determinant(&self) -> Option<&Expr> {
        self.cramer.as_ref().map(|c| &c.determinant)
    }

    /// q̈ = M⁻¹ f in closed form, up to [`SYMBOLIC_SPEEDS`] speeds.
    pub fn accelerations(&self) -> Option<&[Expr]> {
        self.cramer.as_ref().map(|c| c.accelerations.as_slice())
    }

    /// The configurations where M is singular, when det M is formed.
    pub fn singularities(&self) -> &[Singularity] {
        self.cramer.as_ref().map_or(&[], |c| &c.singularities)
    }

    /// Whether `e` vanishes once the accelerations are the solved ones.
    /// For `e` linear in q̈ (a time derivative of a first integral, an
    /// equation) and closed-form accelerations this multiplies through by
    /// det M and stays polynomial: Σ gᵢ·Nᵢ + h·det M = 0. Beyond
    /// [`SYMBOLIC_SPEEDS`] it is decided at random exact states.
    pub fn vanishes_on_motion(&self, e: &Expr) -> bool {
        let e = self.in_speeds(e);
        if let Some(states) = &self.sampled {
            return states.vanishes(&e);
        }
        match self.times_determinant_on_motion(&e) {
            Some(total) => total.is_zero(),
            None => self.on_motion(&e).is_some_and(|x| x.is_zero()),
        }
    }

    /// Whether `e` (a first integral) is constant on the motion: d/dt of it
    /// vanishes there. Beyond [`SYMBOLIC_SPEEDS`] its derivative is
    /// evaluated forward at random exact states rather than formed.
    pub fn constant_on_motion(&self, e: &Expr) -> bool {
        if let Some(states) = &self.sampled {
            if let Some(decided) = states.constant(self.motion(), &self.in_speeds(e)) {
                return decided;
            }
        }
        self.vanishes_on_motion(&e.dt())
    }

    /// Replaces every q̈ in `e` by its solved value, when solved in closed
    /// form. For `e` linear in q̈ this is (Σ gᵢ·Nᵢ + h·det M)/det M, one
    /// division instead of one per term.
    pub fn on_motion(&self, e: &Expr) -> Option<Expr> {
        let cramer = self.cramer.as_ref()?;
        let e = self.in_speeds(e);
        if let Some(total) = self.times_determinant_on_motion(&e) {
            return total.div(&cramer.determinant);
        }
        e.substitute(&|s| {
            self.accelerations_of
                .iter()
                .position(|q| q == s)
                .map(|i| cramer.accelerations[i].clone())
        })
        .ok()
    }

    /// M·u̇ = f, as the random states read it.
    pub(crate) fn motion(&self) -> Motion<'_> {
        Motion {
            mass_matrix: &self.mass_matrix,
            forcing: &self.forcing,
            accelerations_of: &self.accelerations_of,
            speeds: self.speeds.as_ref(),
            constraint: self.constraint.as_ref(),
        }
    }
}

impl SolvedForm {
    /// det M · e on the motion, Σ gᵢ·Nᵢ + h·det M, for `e` = Σ gᵢ q̈ᵢ + h
    /// (q̈ in no denominator) when the accelerations are solved.
    fn times_determinant_on_motion(&self, e: &Expr) -> Option<Expr> {
        let cramer = self.cramer.as_ref()?;
        let (g, h) = e.linear_split(&self.accelerations_of)?;
        Some(
            g.iter()
                .zip(&cramer.numerators)
                .fold(h.mul(&cramer.determinant), |sum, (gi, ni)| {
                    sum.add(&gi.mul(ni))
                }),
        )
    }

    /// `e` with every rate and acceleration written in the chosen speeds,
    /// when there are chosen speeds.
    pub fn in_speeds(&self, e: &Expr) -> Expr {
        match &self.speeds {
            Some(speeds) => speeds.in_speeds(e),
            None => e.clone(),
        }
    }
}

/// Reads M and f off the residuals (dynamic − actions) of the equations,
/// and solves them by Cramer's rule up to [`SYMBOLIC_SPEEDS`] speeds (the
/// chosen `speeds`, when the unknowns are their rates);
/// `SingularEverywhere`, saying `why_singular`, when M is singular in
/// every state.
pub fn solve(
    residuals: &[Expr],
    accelerations_of: Vec<Symbol>,
    speeds: Option<Speeds>,
    why_singular: impl FnOnce() -> String,
) -> Result<SolvedForm, DeriveError> {
    solve_with_multipliers(residuals, accelerations_of, speeds, None, why_singular)
}

/// [`solve`], with the velocity constraints kept implicit when given: the
/// accelerations are then never formed in closed form.
pub fn solve_with_multipliers(
    residuals: &[Expr],
    accelerations_of: Vec<Symbol>,
    speeds: Option<Speeds>,
    constraint: Option<ImplicitSpeeds>,
    why_singular: impl FnOnce() -> String,
) -> Result<SolvedForm, DeriveError> {
    let mut mass_matrix = Vec::new();
    let mut forcing = Vec::new();
    for (i, r) in residuals.iter().enumerate() {
        let (row, rest) = r
            .linear_split(&accelerations_of)
            .ok_or(DeriveError::NotLinearInAccelerations(i))?;
        mass_matrix.push(row);
        forcing.push(rest.neg());
    }
    let mut solved = SolvedForm {
        accelerations_of,
        mass_matrix,
        forcing,
        cramer: None,
        speeds,
        sampled: None,
        constraint,
    };
    if solved.forcing.len() > SYMBOLIC_SPEEDS || solved.constraint.is_some() {
        let states = States::draw(solved.motion());
        if states.singular_everywhere() {
            return Err(DeriveError::SingularEverywhere(why_singular()));
        }
        solved.sampled = Some(states);
        return Ok(solved);
    }
    let (numerators, determinant) = cramer(&solved.mass_matrix, &solved.forcing);
    let Some(accelerations) = numerators
        .iter()
        .map(|n| n.div(&determinant))
        .collect::<Option<Vec<_>>>()
    else {
        return Err(DeriveError::SingularEverywhere(why_singular()));
    };
    let determinant_factors = determinant.factored();
    // m d² + A never vanishes for a body: no singular configuration (the
    // simulator still reads every factor of det M, parameters' included).
    let mut singular = singularities(&determinant_factors);
    singular.retain(|s| !positive_for_positive_parameters(&s.factor));
    solved.cramer = Some(Cramer {
        singularities: singular,
        determinant_factors,
        determinant,
        numerators,
        accelerations,
    });
    Ok(solved)
}

fn singularities(factored: &Factored) -> Vec<Singularity> {
    // A coordinate in the monomial part (a length r in det M = m² r²)
    // vanishes somewhere too; parameters there are the simulator's to check.
    let coordinates = factored
        .monomial
        .factors()
        .iter()
        .filter_map(|(atom, k)| match atom {
            eom_cas::Atom::Symbol(q @ Symbol::Coord { order: 0, .. }) if *k > 0 => {
                Some(Singularity {
                    factor: Expr::symbol(q.clone()),
                    zeros: None,
                })
            }
            _ => None,
        });
    let polynomials = factored
        .factors
        .iter()
        .filter(|(_, k)| *k > 0)
        .map(|(p, _)| Singularity {
            factor: Expr::from_poly(p.clone()),
            zeros: trig_zeros(p),
        });
    coordinates.chain(polynomials).collect()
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

/// Whether `factor` is positive for every configuration once every
/// parameter is positive: grouped by their monomial of parameters, each
/// group's trigonometric part has a lower bound at least 0, one of them
/// above 0 (each power of a sine or cosine lies in [0, 1] when even,
/// [−1, 1] when odd), and nothing but parameters, sines and cosines
/// appears. `4 m₁ + 12 m₂ − 9 m₂ cos²q₂`
/// is (4) m₁ + (12 − 9 cos²q₂) m₂ ≥ 4 m₁ + 3 m₂ > 0.
pub fn positive_for_positive_parameters(factor: &Expr) -> bool {
    use eom_cas::{Atom, Rational};
    if !factor.denominator().is_empty() {
        return false;
    }
    let mut groups: Vec<(Vec<(Atom, i32)>, Rational)> = Vec::new();
    for term in factor.numerator().terms() {
        let mut parameters = Vec::new();
        let mut trig_bounds = (Rational::from_integer(1.into()), true);
        for (atom, exponent) in term.mono.factors() {
            match atom {
                Atom::Symbol(Symbol::Param(_)) => parameters.push((atom.clone(), *exponent)),
                Atom::Sin(_) | Atom::Cos(_) => {
                    trig_bounds.0 = Rational::from_integer(0.into());
                    trig_bounds.1 &= exponent % 2 == 0;
                }
                _ => return false,
            }
        }
        // The term's trigonometric part t lies in [lo, 1]; c·t ≥ c·lo for
        // c > 0 and ≥ c for c < 0.
        let (lo, even) = trig_bounds;
        let lo = if even {
            lo
        } else {
            Rational::from_integer((-1).into())
        };
        let bound = if term.coef > Rational::from_integer(0.into()) {
            &term.coef * &lo
        } else {
            term.coef.clone()
        };
        match groups.iter_mut().find(|(p, _)| *p == parameters) {
            Some((_, total)) => *total = &*total + &bound,
            None => groups.push((parameters, bound)),
        }
    }
    let zero = Rational::from_integer(0.into());
    groups.iter().all(|(_, b)| *b >= zero) && groups.iter().any(|(_, b)| *b > zero)
}

#[cfg(test)]
mod tests {
    use super::positive_for_positive_parameters as positive;
    use eom_cas::Expr;

    fn p(name: &str) -> Expr {
        Expr::param(name)
    }

    #[test]
    fn a_sum_of_masses_with_a_bounded_cosine_is_positive() {
        let c2 = Expr::coord("q2", 0).cos().powi(2).unwrap();
        let det = p("m1")
            .mul(&Expr::int(4))
            .add(&p("m2").mul(&Expr::int(12)))
            .sub(&p("m2").mul(&c2).mul(&Expr::int(9)));
        assert!(positive(&det));
        // m₂ (12 − 13 cos² q₂) vanishes at cos² q₂ = 12/13.
        let vanishing = p("m2")
            .mul(&Expr::int(12))
            .sub(&p("m2").mul(&c2).mul(&Expr::int(13)));
        assert!(!positive(&vanishing));
        // m l² sin²θ + A, stored as m l² − m l² cos²θ + A.
        let s2 = Expr::coord("theta", 0).sin().powi(2).unwrap();
        assert!(positive(
            &p("m").mul(&p("l").powi(2).unwrap()).mul(&s2).add(&p("A"))
        ));
        assert!(!positive(&p("m").mul(&s2)));
    }

    #[test]
    fn sines_and_coordinates_are_not_positive() {
        assert!(!positive(&Expr::coord("q", 0).sin()));
        assert!(!positive(&p("A").sub(&p("C"))));
        assert!(!positive(&p("m").add(&Expr::coord("x", 0))));
    }
}
