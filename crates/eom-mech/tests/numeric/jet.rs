//! Second-order Taylor jets in one path parameter s, and an exact
//! expression evaluated on them: the exact derivatives the Newton–Euler
//! truth needs, without finite differences.
//!
//! A [`Jet`] is f(0), f′(0), f″(0) of a function of s. Every symbol of an
//! expression is given a jet (a coordinate q + a s + b s²/2, a rate
//! a + b s, time t + c s), and arithmetic, sin, cos and roots propagate
//! the chain rule, so the result's derivatives are exact up to rounding.

use std::collections::HashMap;
use std::ops::{Add, Mul, Neg, Sub};

use eom_cas::{Angle, Atom, Expr, Poly, Symbol};

/// f(0), f′(0) and f″(0) of a function of the path parameter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    pub const ZERO: Jet = Jet::constant(0.0);
    pub const ONE: Jet = Jet::constant(1.0);

    pub const fn constant(v: f64) -> Jet {
        Jet { v, d: 0.0, dd: 0.0 }
    }

    pub fn new(v: f64, d: f64, dd: f64) -> Jet {
        Jet { v, d, dd }
    }

    /// g(f(s)) from g, g′ and g″ at f(0).
    fn compose(self, g: f64, g1: f64, g2: f64) -> Jet {
        Jet {
            v: g,
            d: g1 * self.d,
            dd: g2 * self.d * self.d + g1 * self.dd,
        }
    }

    pub fn recip(self) -> Jet {
        let r = 1.0 / self.v;
        self.compose(r, -r * r, 2.0 * r * r * r)
    }

    pub fn sin(self) -> Jet {
        let (s, c) = self.v.sin_cos();
        self.compose(s, c, -s)
    }

    pub fn cos(self) -> Jet {
        let (s, c) = self.v.sin_cos();
        self.compose(c, -s, -c)
    }

    /// The principal `index`-th root (a real root of a negative number for
    /// an odd index).
    pub fn root(self, index: u32) -> Jet {
        let k = f64::from(index);
        let y = if index % 2 == 1 && self.v < 0.0 {
            -(-self.v).powf(1.0 / k)
        } else {
            self.v.powf(1.0 / k)
        };
        // y = x^(1/k): y′ = y/(k x), y″ = (1/k)(1/k − 1) y/x².
        let x = self.v;
        self.compose(y, y / (k * x), (1.0 / k) * (1.0 / k - 1.0) * y / (x * x))
    }

    pub fn powi(self, k: i32) -> Jet {
        let mut base = self;
        let mut n = k.unsigned_abs();
        let mut out = Jet::ONE;
        while n > 0 {
            if n & 1 == 1 {
                out = out * base;
            }
            base = base * base;
            n >>= 1;
        }
        if k < 0 {
            out.recip()
        } else {
            out
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d, -self.dd)
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        )
    }
}

impl Mul<f64> for Jet {
    type Output = Jet;
    fn mul(self, k: f64) -> Jet {
        Jet::new(self.v * k, self.d * k, self.dd * k)
    }
}

/// Evaluates expressions on jets, each atom once.
struct Evaluator<'a> {
    symbol: &'a dyn Fn(&Symbol) -> Option<Jet>,
    atoms: HashMap<Atom, Jet>,
}

impl Evaluator<'_> {
    fn symbol(&self, s: &Symbol) -> Jet {
        match (self.symbol)(s) {
            Some(j) => j,
            None if *s == Symbol::Pi => Jet::constant(std::f64::consts::PI),
            None => panic!("no jet for `{s}`"),
        }
    }

    fn angle(&mut self, a: &Angle) -> Jet {
        match a {
            Angle::Symbol(s) => self.symbol(s),
            Angle::Opaque(e) => self.expr(e),
        }
    }

    fn atom(&mut self, a: &Atom) -> Jet {
        if let Some(j) = self.atoms.get(a) {
            return *j;
        }
        let j = match a {
            Atom::Symbol(s) => self.symbol(s),
            Atom::Sin(angle) => self.angle(angle).sin(),
            Atom::Cos(angle) => self.angle(angle).cos(),
            Atom::Root { base, index } => self.expr(base).root(*index),
        };
        self.atoms.insert(a.clone(), j);
        j
    }

    fn poly(&mut self, p: &Poly) -> Jet {
        let mut sum = Jet::ZERO;
        for t in p.terms() {
            let mut product = Jet::constant(t.coef.to_f64());
            for (atom, e) in t.mono.factors() {
                product = product * self.atom(atom).powi(*e);
            }
            sum = sum + product;
        }
        sum
    }

    fn expr(&mut self, e: &Expr) -> Jet {
        let mut out = self.poly(e.numerator());
        for (f, k) in e.denominator() {
            out = out * self.poly(f).powi(*k as i32).recip();
        }
        out
    }
}

/// `e` with each symbol's jet from `symbol` (π when unbound is π).
pub fn eval(e: &Expr, symbol: &dyn Fn(&Symbol) -> Option<Jet>) -> Jet {
    Evaluator {
        symbol,
        atoms: HashMap::new(),
    }
    .expr(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jet of sin(x²)/(1 + x) at x = 0.7 along x = 0.7 + s, against
    /// the hand-computed derivatives.
    #[test]
    fn chain_rule_against_closed_forms() {
        let x = Jet::new(0.7, 1.0, 0.0);
        let f = (x * x).sin() * (Jet::ONE + x).recip();
        let v: f64 = 0.7;
        let g = |x: f64| (x * x).sin() / (1.0 + x);
        let g1 = |x: f64| 2.0 * x * (x * x).cos() / (1.0 + x) - (x * x).sin() / (1.0 + x).powi(2);
        let g2 = |x: f64| {
            let (s, c) = (x * x).sin_cos();
            (2.0 * c - 4.0 * x * x * s) / (1.0 + x) - 4.0 * x * c / (1.0 + x).powi(2)
                + 2.0 * s / (1.0 + x).powi(3)
        };
        assert!((f.v - g(v)).abs() < 1e-15);
        assert!((f.d - g1(v)).abs() < 1e-14);
        assert!((f.dd - g2(v)).abs() < 1e-13);
        let r = Jet::new(2.0, 0.5, 0.25).root(2);
        assert!((r.d - 0.5 / (2.0 * 2f64.sqrt())).abs() < 1e-15);
    }
}
