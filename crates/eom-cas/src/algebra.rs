//! Structural questions a derivation asks of an expression: is it linear in
//! these symbols, and with which coefficients; what are its factors; what
//! is left once constant factors are dropped.

use num_traits::{One, Signed, Zero};

use crate::atom::{Atom, Symbol};
use crate::division::try_divide;
use crate::poly::{Monomial, Poly, Term};
use crate::{Expr, Rational};

/// An expression split into a constant, an invertible monomial and
/// non-constant polynomial factors with multiplicities:
/// `A²C(1 − cos²θ)` is `1 · A²C · (sin θ)²`.
#[derive(Clone, Debug)]
pub struct Factored {
    /// The rational constant.
    pub constant: Rational,
    /// A product of symbols (parameters, rates) with integer powers.
    pub monomial: Monomial,
    /// The remaining factors, each normalized, with their multiplicities;
    /// a denominator factor has a negative multiplicity.
    pub factors: Vec<(Poly, i32)>,
}

impl Expr {
    /// `Some((coefficients, rest))` with `self = Σ coefficients[i]·vars[i] +
    /// rest` when the expression is linear in `vars` (none of them in a
    /// denominator or an argument), else `None`.
    pub fn linear_split(&self, vars: &[Symbol]) -> Option<(Vec<Expr>, Expr)> {
        let denominator = Expr {
            num: Poly::one(),
            den: self.den.clone(),
        };
        if vars.iter().any(|v| denominator.mentions(v)) {
            return None;
        }
        let atoms: Vec<Atom> = vars.iter().cloned().map(Atom::Symbol).collect();
        let mut coefficients: Vec<Vec<Term>> = vec![Vec::new(); vars.len()];
        let mut rest = Vec::new();
        for t in self.num.terms() {
            let mut found = None;
            for (a, e) in t.mono.factors() {
                if let Some(i) = atoms.iter().position(|x| x == a) {
                    if *e != 1 || found.is_some() {
                        return None;
                    }
                    found = Some(i);
                } else if vars.iter().any(|v| a.mentions(v)) {
                    return None;
                }
            }
            match found {
                Some(i) => coefficients[i].push(Term {
                    mono: Monomial(
                        t.mono
                            .factors()
                            .iter()
                            .filter(|(a, _)| *a != atoms[i])
                            .cloned()
                            .collect(),
                    ),
                    coef: t.coef.clone(),
                }),
                None => rest.push(t.clone()),
            }
        }
        let over = |terms: Vec<Term>| Expr::from_poly(Poly::from_terms(terms)).mul(&denominator);
        let coefficients = coefficients.into_iter().map(over).collect();
        Some((coefficients, over(rest)))
    }

    /// The coefficient of `var` when the expression is linear in it.
    pub fn coefficient(&self, var: &Symbol) -> Option<Expr> {
        self.linear_split(std::slice::from_ref(var))
            .map(|(mut c, _)| c.remove(0))
    }

    /// The highest power of `var` in the numerator (0 when absent).
    pub fn degree_in(&self, var: &Symbol) -> i32 {
        let atom = Atom::Symbol(var.clone());
        self.num
            .terms()
            .iter()
            .map(|t| t.mono.exponent(&atom))
            .max()
            .unwrap_or(0)
    }

    /// The coefficients of `var⁰, var¹, …` when the expression is a
    /// polynomial in `var` (not inside a function or a denominator).
    pub fn polynomial_in(&self, var: &Symbol) -> Option<Vec<Expr>> {
        let atom = Atom::Symbol(var.clone());
        let denominator = Expr {
            num: Poly::one(),
            den: self.den.clone(),
        };
        if denominator.mentions(var) {
            return None;
        }
        let mut by_power: Vec<Vec<Term>> = Vec::new();
        for t in self.num.terms() {
            let e = t.mono.exponent(&atom);
            if e < 0 {
                return None;
            }
            let rest: Vec<(Atom, i32)> = t
                .mono
                .factors()
                .iter()
                .filter(|(a, _)| *a != atom)
                .cloned()
                .collect();
            if rest.iter().any(|(a, _)| a.mentions(var)) {
                return None;
            }
            let e = e as usize;
            if by_power.len() <= e {
                by_power.resize(e + 1, Vec::new());
            }
            by_power[e].push(Term {
                mono: Monomial(rest),
                coef: t.coef.clone(),
            });
        }
        Some(
            by_power
                .into_iter()
                .map(|ts| Expr::from_poly(Poly::from_terms(ts)).mul(&denominator))
                .collect(),
        )
    }

    /// The expression without its constant factors (rational and parameter
    /// content), signed so that its first term is positive: the form in
    /// which a first integral is stated (`ψ̇ cos θ + φ̇ = const`, not
    /// `C(ψ̇ cos θ + φ̇) = const`).
    pub fn without_constant_factors(&self) -> Expr {
        if self.is_zero() {
            return Expr::zero();
        }
        let (coef, mono) = self.num.content();
        let constant = Monomial(
            mono.factors()
                .iter()
                .filter(|(a, _)| a.is_constant() && a.is_invertible())
                .cloned()
                .collect(),
        );
        let num = self.num.div_content(&coef, &constant);
        let mut den = Poly::one();
        for (f, k) in &self.den {
            if !f.any_atom(|a| !a.is_constant()) {
                continue;
            }
            den = den.mul(&f.pow(*k));
        }
        Expr::from_poly(num)
            .div(&Expr::from_poly(den))
            .unwrap_or_default()
    }

    /// The factors of the expression: constant, invertible monomial, and
    /// polynomial factors found by content, by sin² = 1 − cos², and by
    /// trial division by the sines and cosines it contains.
    pub fn factored(&self) -> Factored {
        let mut out = factor_poly(&self.num);
        for (f, k) in &self.den {
            for (g, m) in factor_poly(f).factors {
                out.factors.push((g, -m * *k as i32));
            }
        }
        out
    }
}

fn factor_poly(p: &Poly) -> Factored {
    if p.is_zero() {
        return Factored {
            constant: Rational::zero(),
            monomial: Monomial::one(),
            factors: Vec::new(),
        };
    }
    let (coef, content) = p.content();
    let mut rest = p.div_content(&coef, &content);
    let mut invertible = Vec::new();
    let mut factors: Vec<(Poly, i32)> = Vec::new();
    for (a, e) in content.factors() {
        if a.is_invertible() {
            invertible.push((a.clone(), *e));
        } else {
            factors.push((Poly::atom(a.clone()), *e));
        }
    }
    let trig: Vec<Atom> = trig_atoms(&rest);
    for atom in trig {
        let f = Poly::atom(atom);
        let mut k = 0;
        while !rest.is_one() {
            match try_divide(&rest, &f) {
                Some(q) => {
                    rest = q;
                    k += 1;
                }
                None => break,
            }
        }
        if k > 0 {
            factors.push((f, k));
        }
    }
    let (c2, _) = rest.content();
    if !c2.is_one() && !c2.is_zero() {
        rest = rest.scale(&c2.recip());
    }
    let constant = coef * c2;
    if !rest.is_one() {
        factors.push((rest, 1));
    }
    factors.sort();
    Factored {
        constant: if constant.is_negative() {
            constant
        } else {
            constant.abs()
        },
        monomial: Monomial(invertible),
        factors,
    }
}

/// The sines (then cosines) of every angle in `p`, each once.
fn trig_atoms(p: &Poly) -> Vec<Atom> {
    let mut out: Vec<Atom> = Vec::new();
    for t in p.terms() {
        for (a, _) in t.mono.factors() {
            let sin = match a {
                Atom::Sin(x) | Atom::Cos(x) => Atom::Sin(x.clone()),
                _ => continue,
            };
            let cos = match &sin {
                Atom::Sin(x) => Atom::Cos(x.clone()),
                _ => unreachable!("built as a sine"),
            };
            for atom in [sin, cos] {
                if !out.contains(&atom) {
                    out.push(atom);
                }
            }
        }
    }
    out.sort();
    out
}
