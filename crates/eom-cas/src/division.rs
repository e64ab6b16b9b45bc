//! Exact trial division of a polynomial by a denominator factor.
//!
//! The quotient ring with sin² + cos² = 1 has no unique factorization, so
//! there is no gcd to cancel fractions with. What we can do soundly is try to
//! divide by a known factor and keep the quotient only when the remainder is
//! exactly zero: the identity `p = q·f` then holds by construction. A failed
//! attempt costs only time; it never changes a value.

use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::atom::{Angle, Atom};
use crate::poly::{Monomial, Poly, Term};

/// How many reduction steps a general division may take per term of the
/// dividend before it gives up.
const STEPS_PER_TERM: usize = 8;

/// `p / f` when `f` divides `p` exactly, else `None`.
pub(crate) fn try_divide(p: &Poly, f: &Poly) -> Option<Poly> {
    if f.is_zero() {
        return None;
    }
    if let [t] = f.terms() {
        if let [(Atom::Sin(angle), 1)] = t.mono.factors() {
            let q = divide_by_sin(p, angle)?;
            return Some(q.scale(&t.coef.recip()));
        }
    }
    divide_by_leading_terms(p, f)
}

/// Division by sin x. Writing `p = p₀(cos x) + sin x · p₁(cos x)`, the
/// quotient is `p₁ + sin x · r` where `p₀ = (1 − cos²x)·r`; so `p₀` must be
/// divisible by `1 − cos²x` as a polynomial in cos x.
fn divide_by_sin(p: &Poly, angle: &Angle) -> Option<Poly> {
    let sin = Atom::Sin(angle.clone());
    let cos = Atom::Cos(angle.clone());
    let mut with_sin = Vec::new();
    // p₀ grouped by the exponent of cos x; each coefficient free of cos x.
    let mut by_cos: BTreeMap<i32, Vec<Term>> = BTreeMap::new();
    for t in p.terms() {
        if t.mono.exponent(&sin) == 1 {
            with_sin.push(Term {
                mono: without(&t.mono, &sin),
                coef: t.coef.clone(),
            });
        } else {
            let j = t.mono.exponent(&cos);
            by_cos.entry(j).or_default().push(Term {
                mono: without(&t.mono, &cos),
                coef: t.coef.clone(),
            });
        }
    }
    let coefficient = |j: i32, map: &BTreeMap<i32, Vec<Term>>| {
        map.get(&j)
            .map(|ts| Poly::from_unsorted(ts.clone()))
            .unwrap_or_default()
    };
    let degree = by_cos.keys().next_back().copied().unwrap_or(0);
    // p₀ = Σ a_j c^j = (1 − c²) Σ r_k c^k gives a_j = r_j − r_{j−2};
    // solve from the top, r_j = 0 for j > degree − 2.
    let mut r: BTreeMap<i32, Poly> = BTreeMap::new();
    for j in (2..=degree).rev() {
        let upper = r.get(&j).cloned().unwrap_or_default();
        let rj2 = upper.sub(&coefficient(j, &by_cos));
        r.insert(j - 2, rj2);
    }
    for j in 0..2.min(degree + 1) {
        let rj = r.get(&j).cloned().unwrap_or_default();
        if rj != coefficient(j, &by_cos) {
            return None;
        }
    }
    let mut q = Poly::from_unsorted(with_sin);
    for (k, rk) in r {
        let m = Monomial::atom(cos.clone(), k).mul_raw(&Monomial::atom(sin.clone(), 1));
        q = q.add(&rk.mul_monomial(&m));
    }
    Some(q)
}

fn without(m: &Monomial, atom: &Atom) -> Monomial {
    Monomial(
        m.factors()
            .iter()
            .filter(|(a, _)| a != atom)
            .cloned()
            .collect(),
    )
}

/// Multivariate division by leading terms in a graded order (highest total
/// degree first), with a step bound; succeeds only on a zero remainder.
/// Quotient terms may not go below the dividend's own negative powers, so
/// Laurent monomials cannot run off towards ever more negative exponents.
fn divide_by_leading_terms(p: &Poly, f: &Poly) -> Option<Poly> {
    let lead = leading(f)?.clone();
    let floor = exponent_floor(p);
    let mut remainder = p.clone();
    let mut quotient = Poly::zero();
    let budget = STEPS_PER_TERM * (p.terms().len() + 1);
    for _ in 0..budget {
        let Some(top) = leading(&remainder) else {
            return Some(quotient);
        };
        let mono = top.mono.div(&lead.mono)?;
        let below_floor = mono
            .factors()
            .iter()
            .any(|(a, e)| *e < 0 && *e < floor.iter().find(|(b, _)| b == a).map_or(0, |(_, m)| *m));
        if below_floor {
            return None;
        }
        let step = Poly::term(mono, &top.coef / &lead.coef);
        remainder = remainder.sub(&f.mul(&step));
        quotient = quotient.add(&step);
    }
    remainder.is_zero().then_some(quotient)
}

fn leading(p: &Poly) -> Option<&Term> {
    p.terms().iter().max_by(|a, b| graded_lex(&a.mono, &b.mono))
}

/// Graded lexicographic order: total (signed) degree, then the exponent of
/// the first atom (in atom order) where the two differ.
fn graded_lex(a: &Monomial, b: &Monomial) -> Ordering {
    let degree = |m: &Monomial| m.factors().iter().map(|(_, e)| *e).sum::<i32>();
    degree(a).cmp(&degree(b)).then_with(|| {
        let (x, y) = (a.factors(), b.factors());
        let (mut i, mut j) = (0, 0);
        while i < x.len() || j < y.len() {
            let (ex, ey, ord) = match (x.get(i), y.get(j)) {
                (Some(p), Some(q)) => match p.0.cmp(&q.0) {
                    Ordering::Equal => (p.1, q.1, Ordering::Equal),
                    Ordering::Less => (p.1, 0, Ordering::Less),
                    Ordering::Greater => (0, q.1, Ordering::Greater),
                },
                (Some(p), None) => (p.1, 0, Ordering::Less),
                (None, Some(q)) => (0, q.1, Ordering::Greater),
                (None, None) => unreachable!("loop condition"),
            };
            match ord {
                Ordering::Equal => {
                    i += 1;
                    j += 1;
                }
                Ordering::Less => i += 1,
                Ordering::Greater => j += 1,
            }
            if ex != ey {
                return ex.cmp(&ey);
            }
        }
        Ordering::Equal
    })
}

/// The lowest (negative) exponent of each atom across the terms of `p`.
fn exponent_floor(p: &Poly) -> Vec<(Atom, i32)> {
    let mut floor: Vec<(Atom, i32)> = Vec::new();
    for t in p.terms() {
        for (a, e) in t.mono.factors() {
            if *e < 0 {
                match floor.iter_mut().find(|(b, _)| b == a) {
                    Some((_, m)) => *m = (*m).min(*e),
                    None => floor.push((a.clone(), *e)),
                }
            }
        }
    }
    floor
}
