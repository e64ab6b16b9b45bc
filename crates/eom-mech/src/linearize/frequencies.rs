//! The natural frequencies of a conservative gyroscopic linearization (its
//! reduced characteristic polynomial even in s), exactly, and the leading
//! term of each root in s² as a rate grows without bound: the fast top's
//! nutation frequency ω ≈ C ω₃ / A, the limit of the exact one.
//!
//! With σ = s², the reduced polynomial is Σ b_j σ^j. Its exact roots are
//! written when the degree in σ allows (ω² = b₀ for one, the quadratic
//! formula for two); s = ±iω. For the limits, each b_j is a rational
//! function of the rate p, with the other parameters and the nominal's
//! constants held: its leading term c_j p^(d_j) as p → ∞ is read off the
//! canonical form exactly. A root σ ≈ κ p^μ balances two terms that
//! dominate all others, c_j κ^j p^(d_j + j μ): the edges of the upper
//! convex hull of the points (j, d_j) (the Newton polygon), μ = −slope.
//! An edge between consecutive points j and j + 1 gives one root, with
//! κ = −c_j / c_(j+1); a longer edge (several roots of the same growth, κ
//! a root of the edge's polynomial) is not stated. Each statement is
//! verified exactly before it is kept: c_j + c_(j+1) κ is the zero
//! polynomial and every other point lies strictly below the edge's line.
//! A limit is listed only when the sign of κ is decided (its factors
//! numbers, squares, masses, lengths and moments of inertia): κ < 0 is a
//! frequency, ω ≈ √(−κ) p^(μ/2); κ > 0 a root s² > 0, an instability for
//! large p.
//!
//! Which parameters qualify: a parameter that is the nominal value of a
//! rate or speed (`phi' = s3`, in statement order), then, in declaration
//! order, every parameter whose unit is 1/s (a rate imposed as a
//! parameter: a platform's Ω). These are what one makes large on purpose
//! (a fast top, a fast wheel); a mass or a length sent to infinity is no
//! question an exam asks. The limit is taken with every other quantity
//! held, the nominal's condition (a steady precession's relation) not
//! imposed: along a family of motions it holds wherever the others stay
//! bounded and κ away from zero (the slow precession W ≈ m g l/(C s₃)).

use eom_cas::{Atom, Expr, Monomial, Poly, Rational, Symbol};

use crate::model::Model;

/// The leading term of one root in s² as a parameter grows.
#[derive(Clone, Debug)]
pub struct Limit {
    /// The parameter p → ∞.
    pub parameter: Symbol,
    /// κ p^μ: the root in s² ≈ this.
    pub square: Expr,
    /// Whether κ < 0 (decided): an oscillation, ω² ≈ −κ p^μ; otherwise
    /// κ > 0, a real root s ≈ ±√(κ p^μ), unstable for large p.
    pub oscillating: bool,
    /// With κ < 0, the frequency ω ≈ √(−κ) p^(μ/2) when the root is exact
    /// (squares of known-positive factors, numbers: C s₃/A, Ω √(12/5));
    /// `None` otherwise (√(g²) is |g|: ω² is stated instead).
    pub frequency: Option<Expr>,
    /// μ, the power of p.
    pub power: i32,
}

/// ω² of every root in s² when the reduced polynomial is even of degree
/// two or four in s (`reduced` constant term first, monic): s = ±iω.
pub(super) fn exact_frequencies(reduced: &[Expr]) -> Vec<Expr> {
    let b: Vec<Expr> = reduced.iter().step_by(2).cloned().collect();
    match b.as_slice() {
        [b0, b1] => b0.div(b1).into_iter().collect(),
        [b0, b1, b2] => {
            let discriminant = b1.mul(b1).sub(&b0.mul(b2).scale(&Rational::from(4)));
            let root = discriminant.sqrt();
            let twice = b2.scale(&Rational::from(2));
            [b1.sub(&root), b1.add(&root)]
                .iter()
                .filter_map(|n| n.div(&twice))
                .collect()
        }
        _ => Vec::new(),
    }
}

/// The parameters whose limits are stated, in order: the nominal's rates,
/// then the parameters of unit 1/s.
pub(super) fn growing_parameters(model: &Model, nominal: &[(Symbol, Expr)]) -> Vec<Symbol> {
    let mut out: Vec<Symbol> = Vec::new();
    let rates = nominal
        .iter()
        .filter(|(s, _)| !matches!(s, Symbol::Coord { order: 0, .. }))
        .filter_map(|(_, v)| v.as_symbol().cloned())
        .filter(|s| matches!(s, Symbol::Param(_)));
    let per_second = model
        .parameters
        .iter()
        .map(|p| Symbol::param(&p.name))
        .filter(|s| {
            model
                .dimension_of(s)
                .is_some_and(|d| d == crate::model::Dimension::new(0, 0, -1))
        });
    for s in rates.chain(per_second) {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// The decided limits of the roots in s² as each of `parameters` grows.
pub(super) fn limits(
    reduced: &[Expr],
    parameters: &[Symbol],
    positive_atom: &dyn Fn(&Atom) -> bool,
) -> Vec<Limit> {
    let b: Vec<Expr> = reduced.iter().step_by(2).cloned().collect();
    let mut out = Vec::new();
    for p in parameters {
        if !b.iter().any(|e| e.mentions(p)) {
            continue;
        }
        // (j, d_j, c_j) for every nonzero coefficient.
        let Some(points) = b
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.is_zero())
            .map(|(j, e)| leading(e, p).map(|(d, c)| (j, d, c)))
            .collect::<Option<Vec<_>>>()
        else {
            continue; // p inside a sine, a cosine or a root
        };
        for (i, k) in upper_hull(&points) {
            let ((j1, d1, c1), (j2, d2, c2)) = (&points[i], &points[k]);
            if j2 - j1 != 1 {
                continue;
            }
            let power = d1 - d2;
            let Some(kappa) = c1.div(c2).map(|x| x.neg()) else {
                continue;
            };
            let line = i64::from(*d1) + (*j1 as i64) * i64::from(power);
            let below = points.iter().enumerate().all(|(m, (j, d, _))| {
                m == i || m == k || i64::from(*d) + (*j as i64) * i64::from(power) < line
            });
            if !below || !c1.add(&c2.mul(&kappa)).is_zero() {
                continue;
            }
            let sign = super::without_positive_factors(&kappa, positive_atom);
            let p_expr = Expr::symbol(p.clone());
            let Some(growth) = p_expr.powi(power) else {
                continue;
            };
            let square = kappa.mul(&growth);
            let oscillating = if sign.equals(&Expr::int(-1)) {
                true
            } else if sign.equals(&Expr::one()) {
                false
            } else {
                continue; // the sign of κ is not decided
            };
            let frequency = if oscillating {
                let half = p_expr.pow(&Rational::small(i64::from(power), 2));
                square_root(&kappa.neg(), positive_atom)
                    .zip(half)
                    .map(|(r, h)| r.mul(&h))
            } else {
                None
            };
            out.push(Limit {
                parameter: p.clone(),
                square,
                oscillating,
                frequency,
                power,
            });
        }
    }
    out
}

/// The leading term of `e` as `p` → ∞: (degree, coefficient), or `None`
/// when `p` is inside another atom.
fn leading(e: &Expr, p: &Symbol) -> Option<(i32, Expr)> {
    let (mut degree, numerator) = leading_poly(e.numerator(), p)?;
    let mut coefficient = Expr::from_poly(numerator);
    for (f, k) in e.denominator() {
        let (d, c) = leading_poly(f, p)?;
        degree -= d * *k as i32;
        coefficient = coefficient.div(&Expr::from_poly(c).powi(*k as i32)?)?;
    }
    Some((degree, coefficient))
}

fn leading_poly(poly: &Poly, p: &Symbol) -> Option<(i32, Poly)> {
    let atom = Atom::Symbol(p.clone());
    let inside = poly.any_atom(|a| !matches!(a, Atom::Symbol(_)) && a.mentions(p));
    if inside || poly.is_zero() {
        return None;
    }
    let degree = poly.terms().iter().map(|t| t.mono.exponent(&atom)).max()?;
    let top = Poly::from_terms(
        poly.terms()
            .iter()
            .filter(|t| t.mono.exponent(&atom) == degree)
            .cloned()
            .collect(),
    );
    let top = if degree == 0 {
        top
    } else {
        top.mul_monomial(&Monomial::atom(atom, -degree))
    };
    Some((degree, top))
}

/// The edges of the upper convex hull of the points (j, d_j) (sorted by
/// j), as pairs of indices; collinear points are not vertices.
fn upper_hull(points: &[(usize, i32, Expr)]) -> Vec<(usize, usize)> {
    let mut hull: Vec<usize> = Vec::new();
    let at = |i: usize| (points[i].0 as i64, i64::from(points[i].1));
    for i in 0..points.len() {
        while hull.len() >= 2 {
            let (a, b, c) = (at(hull[hull.len() - 2]), at(hull[hull.len() - 1]), at(i));
            let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
            if cross >= 0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(i);
    }
    hull.windows(2).map(|w| (w[0], w[1])).collect()
}

/// √e exactly, when e is a positive number times squares of factors
/// known to be positive (an even power of an atom or factor whose half is
/// odd needs it positive: √(g²) is |g|); the root of a number stays a
/// root (√(12/5)). `None` otherwise.
fn square_root(e: &Expr, positive_atom: &dyn Fn(&Atom) -> bool) -> Option<Expr> {
    let f = e.factored();
    if f.constant <= Rational::from(0) {
        return None;
    }
    let mut out = Expr::rational(f.constant.clone()).sqrt();
    for (atom, k) in f.monomial.factors() {
        if k % 2 != 0 || ((k / 2) % 2 != 0 && !positive_atom(atom)) {
            return None;
        }
        let one = Rational::from(1);
        out = out.mul(&Expr::from_poly(Poly::term(
            Monomial::atom(atom.clone(), k / 2),
            one,
        )));
    }
    for (poly, k) in &f.factors {
        let factor = Expr::from_poly(poly.clone());
        let positive = factor
            .symbols()
            .into_iter()
            .all(|s| positive_atom(&Atom::Symbol(s)))
            && crate::solved::positive_for_positive_parameters(&factor);
        if k % 2 != 0 || ((k / 2) % 2 != 0 && !positive) {
            return None;
        }
        out = out.mul(&factor.powi(k / 2)?);
    }
    // Kept only when its square is e, exactly.
    out.mul(&out).equals(e).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(name: &str) -> Expr {
        Expr::param(name)
    }

    fn positive(a: &Atom) -> bool {
        matches!(a, Atom::Symbol(Symbol::Param(n)) if ["A", "C"].contains(&&**n))
    }

    #[test]
    fn the_sleeping_top_s_roots_grow_and_shrink_with_the_spin() {
        // σ² + (C² w² − 2 A k)/A² σ + k²/A², k = m g l.
        let (a, c, k, w) = (p("A"), p("C"), p("k"), p("w"));
        let a2 = a.mul(&a);
        let b1 = c
            .mul(&c)
            .mul(&w)
            .mul(&w)
            .sub(&a.mul(&k).scale(&Rational::from(2)))
            .div(&a2)
            .unwrap();
        let b0 = k.mul(&k).div(&a2).unwrap();
        let reduced = [b0, Expr::zero(), b1, Expr::zero(), Expr::one()];
        let ls = limits(&reduced, &[Symbol::param("w")], &positive);
        assert_eq!(ls.len(), 2, "{ls:?}");
        let fast = ls.iter().find(|l| l.power == 2).expect("the fast root");
        let expected = c.mul(&w).div(&a).unwrap();
        assert!(fast.frequency.as_ref().unwrap().equals(&expected));
        let slow = ls.iter().find(|l| l.power == -2).expect("the slow root");
        let k_over_cw = k.div(&c.mul(&w)).unwrap();
        // √(k²/C²) w⁻¹ = |k|/(C w): k is not known positive, so only
        // ω² ≈ k²/(C² w²) is stated.
        assert!(slow.oscillating && slow.frequency.is_none());
        assert!(slow.square.neg().equals(&k_over_cw.mul(&k_over_cw)));
    }

    #[test]
    fn an_undecided_sign_states_nothing_and_a_positive_root_is_a_growth() {
        // σ + (x w² − 1): the sign of x is unknown.
        let w = p("w");
        let reduced = [
            p("x").mul(&w).mul(&w).sub(&Expr::one()),
            Expr::zero(),
            Expr::one(),
        ];
        assert!(limits(&reduced, &[Symbol::param("w")], &positive).is_empty());
        // σ − (A w² + 1): s² ≈ A w² > 0.
        let reduced = [
            p("A").mul(&w).mul(&w).add(&Expr::one()).neg(),
            Expr::zero(),
            Expr::one(),
        ];
        let ls = limits(&reduced, &[Symbol::param("w")], &positive);
        assert_eq!(ls.len(), 1);
        assert!(!ls[0].oscillating && ls[0].frequency.is_none());
        assert!(ls[0].square.equals(&p("A").mul(&w).mul(&w)));
    }

    #[test]
    fn exact_frequencies_solve_the_polynomial_in_s_squared() {
        let (b0, b1) = (Expr::int(6), Expr::int(5));
        let f = exact_frequencies(&[b0, Expr::zero(), b1, Expr::zero(), Expr::one()]);
        // σ² + 5σ + 6 = (σ + 2)(σ + 3): ω² = 2, 3.
        assert_eq!(f.len(), 2);
        assert!(f[0].equals(&Expr::int(2)), "{}", f[0]);
        assert!(f[1].equals(&Expr::int(3)), "{}", f[1]);
    }
}
