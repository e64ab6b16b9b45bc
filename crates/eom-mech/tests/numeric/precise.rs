//! An exact expression evaluated in double-double arithmetic (a pair of
//! `f64`s, about 32 significant digits), at `f64` values of its symbols.
//!
//! Why: the derivation's expressions are exact but expanded (sines and
//! cosines to high powers, common factors of numerator and denominator
//! not cancelled, since the ring has no gcd), and `Expr::eval` in `f64` can
//! lose most of its digits where such a factor is small: the four-bar's
//! accelerations near a toggle position, where the numerator's terms sum
//! to 1e-8 from terms of size 1e3, come out of `f64` with a relative error
//! of 1e-6. A truth test compares the expression, not its `f64`
//! evaluation, so it evaluates the claim here (the `f64` evaluation's own
//! error is measured and reported separately). Sines and cosines are
//! computed in double-double too: rounded to `f64`, they would break
//! sin² + cos² = 1 on which those cancellations rest.
//!
//! The algorithms are the classic error-free transformations (Knuth's
//! two-sum, the fused multiply-add product) and Taylor series after
//! reduction by π/2.

use std::collections::HashMap;

use eom_cas::{Angle, Atom, Expr, Poly, Rational, Symbol};

/// hi + lo, |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

/// π/2 as a double-double.
const HALF_PI: Dd = Dd {
    hi: std::f64::consts::FRAC_PI_2,
    lo: 6.123_233_995_736_766e-17,
};

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    pub fn from_f64(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let r = quick_two_sum(s, e + t);
        quick_two_sum(r.hi, r.lo + f)
    }

    pub fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    pub fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    pub fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        quick_two_sum(p, e + (self.hi * o.lo + self.lo * o.hi))
    }

    pub fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::from_f64(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::from_f64(q2)));
        let q3 = r.hi / o.hi;
        quick_two_sum(q1, q2).add(Dd::from_f64(q3))
    }

    pub fn powi(self, k: i32) -> Dd {
        let mut base = self;
        let mut n = k.unsigned_abs();
        let mut out = Dd::ONE;
        while n > 0 {
            if n & 1 == 1 {
                out = out.mul(base);
            }
            base = base.mul(base);
            n >>= 1;
        }
        if k < 0 {
            Dd::ONE.div(out)
        } else {
            out
        }
    }

    /// The principal `index`-th root: the `f64` root refined by one Newton
    /// step, y − (yⁿ − a)/(n yⁿ⁻¹), which doubles its digits.
    pub fn root(self, index: u32) -> Dd {
        let a = self.to_f64();
        let y = if index == 2 {
            a.sqrt()
        } else if index == 3 {
            a.cbrt()
        } else {
            a.powf(1.0 / f64::from(index))
        };
        if y == 0.0 || !y.is_finite() {
            return Dd::from_f64(y);
        }
        let y = Dd::from_f64(y);
        let n = index as i32;
        let excess = y.powi(n).sub(self);
        y.sub(excess.div(y.powi(n - 1).mul(Dd::from_f64(f64::from(index)))))
    }

    /// (sin x, cos x): x reduced to |r| ≤ π/4 by a multiple k of π/2, then
    /// Taylor series to 1e-33.
    pub fn sin_cos(self) -> (Dd, Dd) {
        let k = (self.to_f64() / std::f64::consts::FRAC_PI_2).round();
        let r = self.sub(HALF_PI.mul(Dd::from_f64(k)));
        let r2 = r.mul(r);
        let (mut sin, mut cos) = (r, Dd::ONE);
        let (mut sin_term, mut cos_term) = (r, Dd::ONE);
        for n in 1..40 {
            let n = f64::from(n);
            sin_term = sin_term
                .mul(r2)
                .div(Dd::from_f64(-(2.0 * n) * (2.0 * n + 1.0)));
            cos_term = cos_term
                .mul(r2)
                .div(Dd::from_f64(-(2.0 * n - 1.0) * (2.0 * n)));
            sin = sin.add(sin_term);
            cos = cos.add(cos_term);
            if cos_term.hi.abs() < 1e-34 && sin_term.hi.abs() < 1e-34 {
                break;
            }
        }
        match (k as i64).rem_euclid(4) {
            0 => (sin, cos),
            1 => (cos, sin.neg()),
            2 => (sin.neg(), cos.neg()),
            _ => (cos.neg(), sin),
        }
    }
}

/// A rational as a double-double: its numerator and denominator are exact
/// when they fit in 106 bits, else their nearest `f64`s.
fn rational(r: &Rational) -> Dd {
    let integer = |text: String| -> Dd {
        match text.parse::<i128>() {
            Ok(v) => {
                let hi = v as f64;
                // hi rounds v; the rest is exact in f64 when |v| < 2^106.
                let lo = (v - hi as i128) as f64;
                quick_two_sum(hi, lo)
            }
            Err(_) => Dd::from_f64(text.parse::<f64>().unwrap_or(f64::NAN)),
        }
    };
    integer(r.numer().to_string()).div(integer(r.denom().to_string()))
}

struct Evaluator<'a> {
    value: &'a dyn Fn(&Symbol) -> Option<f64>,
    /// Each atom's value, computed once.
    atoms: HashMap<Atom, Dd>,
}

impl Evaluator<'_> {
    fn symbol(&self, s: &Symbol) -> Dd {
        match (self.value)(s) {
            Some(v) => Dd::from_f64(v),
            None if *s == Symbol::Pi => HALF_PI.add(HALF_PI),
            None => panic!("no value for `{s}`"),
        }
    }

    fn angle(&mut self, a: &Angle) -> Dd {
        match a {
            Angle::Symbol(s) => self.symbol(s),
            Angle::Opaque(e) => self.expr(e),
        }
    }

    fn atom(&mut self, a: &Atom) -> Dd {
        if let Some(v) = self.atoms.get(a) {
            return *v;
        }
        let v = match a {
            Atom::Symbol(s) => self.symbol(s),
            Atom::Sin(angle) => self.angle(angle).sin_cos().0,
            Atom::Cos(angle) => self.angle(angle).sin_cos().1,
            Atom::Root { base, index } => self.expr(base).root(*index),
        };
        self.atoms.insert(a.clone(), v);
        v
    }

    fn poly(&mut self, p: &Poly) -> Dd {
        let mut sum = Dd::ZERO;
        for t in p.terms() {
            let mut product = rational(&t.coef);
            for (atom, e) in t.mono.factors() {
                product = product.mul(self.atom(atom).powi(*e));
            }
            sum = sum.add(product);
        }
        sum
    }

    fn expr(&mut self, e: &Expr) -> Dd {
        let mut out = self.poly(e.numerator());
        for (f, k) in e.denominator() {
            out = out.div(self.poly(f).powi(*k as i32));
        }
        out
    }
}

/// `e` at `value(symbol)` (π when unbound is π), in double-double.
pub fn eval(e: &Expr, value: &dyn Fn(&Symbol) -> Option<f64>) -> Dd {
    Evaluator {
        value,
        atoms: HashMap::new(),
    }
    .expr(e)
}
