//! Property tests of the canonical form on random expression trees.
//!
//! A [`T`] is an expression written the way a user would write it: a tree of
//! `+ - *`, quotients by parts that never vanish (a parameter, `2 + cos x`,
//! `1 + x²`, a square root of `1 + x²`), integer powers, sin/cos/tan of
//! integer combinations of the angles plus quarter turns plus an optional
//! opaque part (sin(θ²), cos(A·t)), over the parameters A, C, m, g, l, time
//! and ψ, θ, φ with their first and second derivatives. Each property builds
//! the tree's canonical [`Expr`] and checks it against something independent:
//!
//! - (a) a direct f64 evaluation of the tree;
//! - (b) substitution against evaluation at the substituted value;
//! - (c) `dt` against a five-point finite difference along a cubic
//!   trajectory;
//! - (d) randomly rewritten (equal) trees have literally zero difference;
//! - (e) ring laws, quotients and the product rule hold exactly.
//!
//! `PROPTEST_CASES` sets the number of cases per property (256 by default).
//! Sizes are bounded (see [`T::size`]) so that the whole file runs in
//! seconds: some shapes are very slow today (quotients by roots; the
//! crate's README lists them, with the forms that do not cancel).

use std::f64::consts::FRAC_PI_2;
use std::fmt;

use eom_cas::{rational_to_f64, Atom, Expr, Poly, Rational, Symbol};
use proptest::prelude::*;
use proptest::test_runner::Config;

const PARAMS: [&str; 5] = ["A", "C", "m", "g", "l"];
const COORDS: [&str; 3] = ["psi", "theta", "phi"];

// ---------------------------------------------------------------------------
// Expression trees

/// `k·(ψ, θ, φ) + quarter·π/2 + rest`, the argument of a trig function.
#[derive(Clone, Debug)]
struct Angle {
    k: [i64; 3],
    quarter: i64,
    /// A polynomial part (sin(θ²), sin(A·t)): opaque to the expansion.
    rest: Option<Box<T>>,
}

#[derive(Clone, Debug)]
enum T {
    Param(usize),
    Coord(usize, u32),
    Time,
    Rat(i64, i64),
    Add(Box<T>, Box<T>),
    Sub(Box<T>, Box<T>),
    Mul(Box<T>, Box<T>),
    Neg(Box<T>),
    /// The divisor never vanishes (by construction).
    Div(Box<T>, Box<T>),
    /// A negative exponent only on a base that never vanishes.
    Pow(Box<T>, i32),
    Sin(Angle),
    Cos(Angle),
    /// Only produced by rewriting (tan x · cos x = sin x).
    Tan(Angle),
    /// The radicand is positive (by construction).
    Sqrt(Box<T>),
}

use T::*;

fn bx(t: T) -> Box<T> {
    Box::new(t)
}
fn add(a: T, b: T) -> T {
    Add(bx(a), bx(b))
}
fn sub(a: T, b: T) -> T {
    Sub(bx(a), bx(b))
}
fn mul(a: T, b: T) -> T {
    Mul(bx(a), bx(b))
}
fn div(a: T, b: T) -> T {
    Div(bx(a), bx(b))
}
fn neg(a: T) -> T {
    Neg(bx(a))
}
fn pow(a: T, n: i32) -> T {
    Pow(bx(a), n)
}
fn int(n: i64) -> T {
    Rat(n, 1)
}

impl Angle {
    fn zero() -> Angle {
        Angle {
            k: [0; 3],
            quarter: 0,
            rest: None,
        }
    }

    fn negated(&self) -> Angle {
        Angle {
            k: self.k.map(|k| -k),
            quarter: -self.quarter,
            rest: self.rest.as_ref().map(|r| bx(neg((**r).clone()))),
        }
    }

    /// Whether the angle is not a constant (so cos of it is not
    /// identically zero).
    fn varies(&self) -> bool {
        self.k.iter().any(|k| *k != 0) || self.rest.is_some()
    }

    fn expr(&self) -> Expr {
        let mut e = Expr::zero();
        for (i, k) in self.k.iter().enumerate() {
            e = e + Expr::coord(COORDS[i], 0) * *k;
        }
        let pi = Expr::symbol(Symbol::Pi);
        e = e + pi.scale(&Rational::new(self.quarter.into(), 2.into()));
        if let Some(r) = &self.rest {
            e = e + r.build();
        }
        e
    }

    /// Value and magnitude (a bound on the sum of the absolute values of
    /// everything added up to get it).
    fn eval(&self, x: &Point) -> (f64, f64) {
        let mut v = 0.0;
        let mut m = 0.0;
        for (i, k) in self.k.iter().enumerate() {
            v += *k as f64 * x.q[i][0];
            m += (*k as f64 * x.q[i][0]).abs();
        }
        v += self.quarter as f64 * FRAC_PI_2;
        m += (self.quarter as f64 * FRAC_PI_2).abs();
        if let Some(r) = &self.rest {
            let (rv, rm) = r.eval(x);
            v += rv;
            m += rm;
        }
        (v, m)
    }
}

impl T {
    /// The canonical form, built by the public operations.
    fn build(&self) -> Expr {
        match self {
            Param(i) => Expr::param(PARAMS[*i]),
            Coord(i, k) => Expr::coord(COORDS[*i], *k),
            Time => Expr::symbol(Symbol::Time),
            Rat(n, d) => Expr::frac(*n, *d),
            Add(a, b) => a.build() + b.build(),
            Sub(a, b) => a.build() - b.build(),
            Mul(a, b) => a.build() * b.build(),
            Neg(a) => -a.build(),
            Div(a, b) => a.build().div(&b.build()).expect("the divisor is nonzero"),
            Pow(a, n) => a
                .build()
                .powi(*n)
                .expect("negative powers of nonzero bases"),
            Sin(a) => a.expr().sin(),
            Cos(a) => a.expr().cos(),
            Tan(a) => a.expr().tan().expect("cos is not identically zero"),
            Sqrt(a) => a.build().sqrt(),
        }
    }

    /// Direct f64 evaluation: value and magnitude (the scale of the rounding
    /// errors, for a relative tolerance that survives cancellation).
    fn eval(&self, x: &Point) -> (f64, f64) {
        match self {
            Param(i) => (x.p[*i], x.p[*i].abs()),
            Coord(i, k) => {
                let v = x.q[*i][*k as usize];
                (v, v.abs())
            }
            Time => (x.t, x.t.abs()),
            Rat(n, d) => {
                let v = *n as f64 / *d as f64;
                (v, v.abs())
            }
            Add(a, b) => {
                let ((av, am), (bv, bm)) = (a.eval(x), b.eval(x));
                (av + bv, am + bm)
            }
            Sub(a, b) => {
                let ((av, am), (bv, bm)) = (a.eval(x), b.eval(x));
                (av - bv, am + bm)
            }
            Mul(a, b) => {
                let ((av, am), (bv, bm)) = (a.eval(x), b.eval(x));
                (av * bv, am * bm)
            }
            Neg(a) => {
                let (v, m) = a.eval(x);
                (-v, m)
            }
            Div(a, b) => {
                let ((av, am), (bv, bm)) = (a.eval(x), b.eval(x));
                let v = av / bv;
                (v, (am + v.abs() * bm) / bv.abs())
            }
            Pow(a, n) => {
                let (v, m) = a.eval(x);
                let p = v.powi(*n);
                if *n >= 0 {
                    (p, m.powi(*n) * (*n).max(1) as f64)
                } else {
                    (p, p.abs() * (1.0 + (-*n) as f64 * m / v.abs()))
                }
            }
            Sin(a) => {
                let (v, m) = a.eval(x);
                (v.sin(), 1.0 + m)
            }
            Cos(a) => {
                let (v, m) = a.eval(x);
                (v.cos(), 1.0 + m)
            }
            Tan(a) => {
                let (v, m) = a.eval(x);
                let t = v.tan();
                (t, t.abs() + (1.0 + t * t) * (1.0 + m))
            }
            Sqrt(a) => {
                let (v, m) = a.eval(x);
                let r = v.sqrt();
                (r, r + m / (2.0 * r))
            }
        }
    }

    /// A rough bound on the number of terms of the canonical numerator and
    /// denominator (sums over a common denominator multiply out), to keep
    /// the generated cases fast.
    fn size(&self) -> (f64, f64) {
        match self {
            Param(_) | Coord(..) | Time | Rat(..) => (1.0, 1.0),
            // Its derivative divides by the radicand.
            Sqrt(a) => (2.0, 2.0 * a.size().0),
            Add(a, b) | Sub(a, b) => {
                let ((an, ad), (bn, bd)) = (a.size(), b.size());
                if ad == 1.0 && bd == 1.0 {
                    (an + bn, 1.0)
                } else {
                    (an * bd + bn * ad, ad * bd)
                }
            }
            Mul(a, b) => {
                let ((an, ad), (bn, bd)) = (a.size(), b.size());
                (an * bn, ad * bd)
            }
            Div(a, b) => {
                let ((an, ad), (bn, bd)) = (a.size(), b.size());
                (an * bd, ad * bn)
            }
            Neg(a) => a.size(),
            Pow(a, n) => {
                let (an, ad) = a.size();
                let k = n.abs();
                if *n >= 0 {
                    (an.powi(k), ad.powi(k))
                } else {
                    (ad.powi(k), an.powi(k))
                }
            }
            Sin(a) | Cos(a) => (Self::trig_size(a), 1.0),
            Tan(a) => (Self::trig_size(a), Self::trig_size(a)),
        }
    }

    fn trig_size(a: &Angle) -> f64 {
        let turns: i64 = a.k.iter().map(|k| k.abs()).sum();
        2f64.powi(turns as i32 + a.rest.is_some() as i32)
    }

    /// Whether the canonical form and its time derivative stay small.
    fn small_enough(&self, limit: f64) -> bool {
        let (n, d) = self.size();
        n * d <= limit
    }
}

impl fmt::Display for Angle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (i, k) in self.k.iter().enumerate() {
            if *k != 0 {
                write!(f, "{}{}*{}", if first { "" } else { " + " }, k, COORDS[i])?;
                first = false;
            }
        }
        if self.quarter != 0 {
            write!(f, "{}{}*pi/2", if first { "" } else { " + " }, self.quarter)?;
            first = false;
        }
        if let Some(r) = &self.rest {
            write!(f, "{}{}", if first { "" } else { " + " }, r)?;
            first = false;
        }
        if first {
            write!(f, "0")?;
        }
        Ok(())
    }
}

impl fmt::Display for T {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Param(i) => write!(f, "{}", PARAMS[*i]),
            Coord(i, k) => write!(f, "{}{}", COORDS[*i], "'".repeat(*k as usize)),
            Time => write!(f, "t"),
            Rat(n, 1) => write!(f, "{n}"),
            Rat(n, d) => write!(f, "({n}/{d})"),
            Add(a, b) => write!(f, "({a} + {b})"),
            Sub(a, b) => write!(f, "({a} - {b})"),
            Mul(a, b) => write!(f, "{a}*{b}"),
            Neg(a) => write!(f, "-({a})"),
            Div(a, b) => write!(f, "({a})/({b})"),
            Pow(a, n) => write!(f, "({a})^({n})"),
            Sin(a) => write!(f, "sin({a})"),
            Cos(a) => write!(f, "cos({a})"),
            Tan(a) => write!(f, "tan({a})"),
            Sqrt(a) => write!(f, "sqrt({a})"),
        }
    }
}

// ---------------------------------------------------------------------------
// Points and scales

/// Values of every symbol: parameters, the coordinates' derivatives of
/// order 0 to 4, time.
#[derive(Clone, Debug)]
struct Point {
    p: [f64; 5],
    q: [[f64; 5]; 3],
    t: f64,
}

impl Point {
    fn get(&self, s: &Symbol) -> Option<f64> {
        match s {
            Symbol::Param(n) => PARAMS.iter().position(|p| **p == **n).map(|i| self.p[i]),
            Symbol::Coord { name, order } => {
                let i = COORDS.iter().position(|c| **c == **name)?;
                self.q[i].get(*order as usize).copied()
            }
            Symbol::Time => Some(self.t),
            _ => None,
        }
    }

    fn set(&mut self, s: &Symbol, v: f64) {
        match s {
            Symbol::Param(n) => {
                let i = PARAMS.iter().position(|p| **p == **n).unwrap();
                self.p[i] = v;
            }
            Symbol::Coord { name, order } => {
                let i = COORDS.iter().position(|c| **c == **name).unwrap();
                self.q[i][*order as usize] = v;
            }
            Symbol::Time => self.t = v,
            _ => unreachable!("only model symbols are substituted"),
        }
    }

    /// The point at time `t` of the trajectory q(t) = Σ cₖ tᵏ/k! (k ≤ 3),
    /// whose derivatives are consistent.
    fn on_trajectory(p: [f64; 5], c: &[[f64; 4]; 3], t: f64) -> Point {
        let mut q = [[0.0; 5]; 3];
        for i in 0..3 {
            for (order, value) in q[i].iter_mut().enumerate() {
                let mut fact = 1.0;
                let mut tk = 1.0;
                for (k, ck) in c[i].iter().enumerate().skip(order) {
                    if k > order {
                        fact *= (k - order) as f64;
                        tk *= t;
                    }
                    *value += ck * tk / fact;
                }
            }
        }
        Point { p, q, t }
    }
}

fn eval(e: &Expr, x: &Point) -> f64 {
    e.eval(&|s| x.get(s)).expect("every symbol is bound")
}

fn atom_value(a: &Atom, x: &Point) -> f64 {
    match a {
        Atom::Symbol(s) => x.get(s).unwrap_or(std::f64::consts::PI),
        Atom::Sin(angle) => eval(&angle.to_expr(), x).sin(),
        Atom::Cos(angle) => eval(&angle.to_expr(), x).cos(),
        Atom::Root { base, index } => eval(base, x).powf(1.0 / *index as f64),
    }
}

/// Σ |coefficient · monomial|: the scale of the rounding errors of
/// evaluating `p` term by term.
fn abs_sum(p: &Poly, x: &Point) -> f64 {
    p.terms()
        .iter()
        .map(|t| {
            let mut m = rational_to_f64(&t.coef).abs();
            for (a, e) in t.mono.factors() {
                m *= atom_value(a, x).abs().powi(*e);
            }
            m
        })
        .sum()
}

/// The scale of the rounding errors of evaluating the canonical form.
fn scale(e: &Expr, x: &Point) -> f64 {
    let value = eval(e, x).abs();
    let mut den = 1.0;
    let mut relative = 0.0;
    for (f, k) in e.denominator() {
        let v = eval(&Expr::from_poly(f.clone()), x).abs();
        den *= v.powi(*k as i32);
        relative += *k as f64 * abs_sum(f, x) / v;
    }
    abs_sum(e.numerator(), x) / den + value * relative
}

fn close(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    a.is_finite() && b.is_finite() && (a - b).abs() <= rel * (1.0 + scale)
}

// ---------------------------------------------------------------------------
// Strategies

fn angle_linear() -> impl Strategy<Value = Angle> {
    (prop::array::uniform3(-2i64..=2), 0i64..4).prop_map(|(k, quarter)| Angle {
        k,
        quarter,
        rest: None,
    })
}

/// A polynomial leaf: what an opaque angle or a radicand is built from.
fn poly_leaf() -> impl Strategy<Value = T> {
    prop_oneof![
        (0..5usize).prop_map(Param),
        (0..3usize, 0..2u32).prop_map(|(i, k)| Coord(i, k)),
        Just(Time),
        (-3i64..=3, 1i64..=3).prop_map(|(n, d)| Rat(n, d)),
    ]
}

/// A small polynomial tree.
fn poly_tree() -> impl Strategy<Value = T> {
    poly_leaf().prop_recursive(2, 6, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| add(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| sub(a, b)),
            (inner.clone(), inner).prop_map(|(a, b)| mul(a, b)),
        ]
    })
}

/// A non-constant polynomial leaf.
fn variable() -> impl Strategy<Value = T> {
    prop_oneof![
        (0..5usize).prop_map(Param),
        (0..3usize, 0..2u32).prop_map(|(i, k)| Coord(i, k)),
        Just(Time),
    ]
}

/// A trig argument: mostly integer combinations, sometimes with an opaque
/// part (θ², A·t, (2/3)θ·ψ', ...). The opaque part is a product of two
/// symbols, so that it never merges with the integer combination into a
/// rational multiple (sin(4φ/3) is an atom of its own, out of the scope of
/// the addition formulas).
fn angle() -> impl Strategy<Value = Angle> {
    prop_oneof![
        3 => angle_linear(),
        1 => (angle_linear(), variable(), variable(), -3i64..=3, 1i64..=3)
            .prop_map(|(mut a, x, y, n, d)| {
                let product = mul(x, y);
                a.rest = Some(bx(if n == 0 { product } else { mul(Rat(n, d), product) }));
                a
            }),
        1 => Just(Angle {
            k: [0; 3],
            quarter: 0,
            rest: Some(bx(pow(Coord(1, 0), 2))),
        }),
    ]
}

fn trig() -> impl Strategy<Value = T> {
    prop_oneof![angle().prop_map(Sin), angle().prop_map(Cos)]
}

/// Values that never vanish (all positive at our points): parameters,
/// positive rationals, 2 + cos x, 1 + p², sqrt(1 + p² + q²), products.
fn positive() -> BoxedStrategy<T> {
    // At most one root per product: a product of two roots in a denominator
    // makes the CAS's failed trial divisions very slow (the crate's README,
    // "Known slow shapes").
    prop_oneof![
        3 => positive_factor(true),
        1 => (positive_factor(true), positive_factor(false)).prop_map(|(a, b)| mul(a, b)),
    ]
    .boxed()
}

fn positive_factor(roots: bool) -> BoxedStrategy<T> {
    let plain = prop_oneof![
        (0..5usize).prop_map(Param),
        (1i64..=5, 1i64..=3).prop_map(|(n, d)| Rat(n, d)),
        angle().prop_map(|a| add(int(2), Cos(a))),
        poly_tree().prop_map(|p| add(int(1), mul(p.clone(), p))),
    ];
    if !roots {
        return plain.boxed();
    }
    prop_oneof![
        4 => plain,
        1 => (poly_tree(), poly_tree())
            .prop_map(|(p, q)| Sqrt(bx(add(add(int(1), pow(p, 2)), pow(q, 2))))),
        1 => Just(Sqrt(bx(add(
            add(pow(Param(0), 2), pow(Param(1), 2)),
            int(1)
        )))),
    ]
    .boxed()
}

fn leaf() -> impl Strategy<Value = T> {
    prop_oneof![
        3 => (0..5usize).prop_map(Param),
        4 => (0..3usize, 0..3u32).prop_map(|(i, k)| Coord(i, k)),
        2 => (-5i64..=5, 1i64..=4).prop_map(|(n, d)| Rat(n, d)),
        3 => trig(),
        1 => positive(),
    ]
}

fn tree_of_depth(depth: u32, limit: f64) -> BoxedStrategy<T> {
    leaf()
        .prop_recursive(depth, 24, 2, |inner| {
            prop_oneof![
                3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| add(a, b)),
                2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| sub(a, b)),
                3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => inner.clone().prop_map(neg),
                2 => (inner.clone(), positive()).prop_map(|(a, d)| div(a, d)),
                1 => (inner, 0..=3i32).prop_map(|(a, n)| pow(a, n)),
                1 => (positive(), 1..=2i32).prop_map(|(d, n)| pow(d, -n)),
            ]
        })
        .prop_filter("keep the canonical form small", move |t| {
            t.small_enough(limit)
        })
        .boxed()
}

fn tree() -> BoxedStrategy<T> {
    tree_of_depth(4, 300.0)
}

fn small_tree() -> BoxedStrategy<T> {
    tree_of_depth(2, 40.0)
}

fn point() -> impl Strategy<Value = Point> {
    (
        prop::array::uniform5(0.5f64..2.0),
        prop::array::uniform3(prop::array::uniform5(-2.0f64..2.0)),
        -1.0f64..1.0,
    )
        .prop_map(|(p, q, t)| Point { p, q, t })
}

/// A symbol of the model: a parameter, a coordinate derivative, time.
fn symbol() -> impl Strategy<Value = Symbol> {
    prop_oneof![
        1 => (0..5usize).prop_map(|i| Symbol::param(PARAMS[i])),
        3 => (0..3usize, 0..3u32).prop_map(|(i, k)| Symbol::coord(COORDS[i], k)),
        1 => Just(Symbol::Time),
    ]
}

/// A replacement for `s`: any small tree for a coordinate or time; a
/// positive one for a parameter (parameters divide).
/// (Kept small: substitution multiplies a denominator's power out, so a
/// big replacement inside (1 + x²)² is slow: a known limit, in the crate's
/// README.)
fn replacement(s: &Symbol) -> BoxedStrategy<T> {
    match s {
        Symbol::Param(_) => positive_factor(true),
        _ => tree_of_depth(1, 8.0),
    }
}

fn config() -> Config {
    let default = Config::default();
    Config {
        // Minimal cases are kept as named tests, not in a regressions file.
        failure_persistence: None,
        // Shrinking through slow cases must end (PROPTEST_MAX_SHRINK_TIME,
        // in ms, overrides).
        max_shrink_time: match default.max_shrink_time {
            0 => 120_000,
            t => t,
        },
        ..default
    }
}

// ---------------------------------------------------------------------------
// Random rewriting into an equal tree, for (d)

/// splitmix64: a tiny deterministic generator, seeded by proptest.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }
    fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + self.below((hi - lo + 1) as u64) as i64
    }
}

struct Rewriter {
    rng: Rng,
    /// How many identities that grow the tree (x → x·(sin² + cos²), …) are
    /// still allowed.
    insertions: u32,
}

impl Rewriter {
    fn leaf(&mut self) -> T {
        match self.rng.below(4) {
            0 => Param(self.rng.below(5) as usize),
            1 => Coord(self.rng.below(3) as usize, self.rng.below(3) as u32),
            2 => Rat(self.rng.range(-3, 3), self.rng.range(1, 3)),
            _ => {
                let a = self.angle();
                if self.rng.chance(50) {
                    Sin(a)
                } else {
                    Cos(a)
                }
            }
        }
    }

    fn angle(&mut self) -> Angle {
        Angle {
            k: [0; 3].map(|_| self.rng.range(-1, 1)),
            quarter: self.rng.range(0, 1),
            rest: None,
        }
    }

    fn small(&mut self) -> T {
        if self.rng.chance(50) {
            self.leaf()
        } else {
            let (a, b) = (self.leaf(), self.leaf());
            if self.rng.chance(50) {
                add(a, b)
            } else {
                mul(a, b)
            }
        }
    }

    fn positive(&mut self) -> T {
        match self.rng.below(3) {
            0 => Param(self.rng.below(5) as usize),
            1 => add(int(2), Cos(self.angle())),
            _ => {
                let p = self.small();
                add(int(1), mul(p.clone(), p))
            }
        }
    }

    /// An equal tree. `ring` keeps it free of new quotients (inside opaque
    /// angles and radicands, whose canonical key must be a polynomial).
    fn rewrite(&mut self, t: &T, ring: bool) -> T {
        let t = self.children(t, ring);
        let t = if self.rng.chance(40) {
            self.rule(t, ring)
        } else {
            t
        };
        if self.insertions > 0 && self.rng.chance(10) {
            self.insertions -= 1;
            self.insert(t, ring)
        } else {
            t
        }
    }

    fn rewrite_angle(&mut self, a: &Angle) -> Angle {
        Angle {
            k: a.k,
            quarter: a.quarter,
            rest: a.rest.as_ref().map(|r| bx(self.rewrite(r, true))),
        }
    }

    fn children(&mut self, t: &T, ring: bool) -> T {
        match t {
            Param(_) | Coord(..) | Time | Rat(..) => t.clone(),
            Add(a, b) => add(self.rewrite(a, ring), self.rewrite(b, ring)),
            Sub(a, b) => sub(self.rewrite(a, ring), self.rewrite(b, ring)),
            Mul(a, b) => mul(self.rewrite(a, ring), self.rewrite(b, ring)),
            Neg(a) => neg(self.rewrite(a, ring)),
            Div(a, b) => div(self.rewrite(a, ring), self.rewrite(b, ring)),
            Pow(a, n) => pow(self.rewrite(a, ring), *n),
            Sin(a) => Sin(self.rewrite_angle(a)),
            Cos(a) => Cos(self.rewrite_angle(a)),
            Tan(a) => Tan(self.rewrite_angle(a)),
            Sqrt(a) => Sqrt(bx(self.rewrite(a, true))),
        }
    }

    /// Wraps `t` in an identity that adds zero or multiplies by one.
    fn insert(&mut self, t: T, ring: bool) -> T {
        match self.rng.below(if ring { 3 } else { 4 }) {
            // t·(sin² a + cos² a)
            0 => {
                let a = self.angle();
                let one = add(pow(Sin(a.clone()), 2), mul(Cos(a.clone()), Cos(a)));
                if self.rng.chance(50) {
                    mul(t, one)
                } else {
                    mul(one, t)
                }
            }
            // t + ((p + q)(p − q) − (p² − q²))
            1 => {
                let (p, q) = (self.small(), self.small());
                let product = mul(add(p.clone(), q.clone()), sub(p.clone(), q.clone()));
                let squares = sub(pow(p, 2), mul(q.clone(), q));
                add(t, sub(product, squares))
            }
            // t + sqrt(r)·sqrt(r) − r, r > 0
            2 => {
                let p = self.small();
                let r = add(int(1), mul(p.clone(), p));
                let root = Sqrt(bx(r.clone()));
                sub(add(t, mul(root.clone(), root)), r)
            }
            // (t·k)/k
            _ => {
                let k = self.positive();
                div(mul(t, k.clone()), k)
            }
        }
    }

    /// Applies one identity at the root of `t` (when one applies).
    fn rule(&mut self, t: T, ring: bool) -> T {
        let choice = self.rng.below(6);
        match t {
            Add(a, b) => match (choice, *a, *b) {
                (0, Add(x, y), b) => add(*x, add(*y, b)),
                (1, a, Add(x, y)) => add(add(a, *x), *y),
                (2, a, b) => sub(a, neg(b)),
                (3, a, b) => neg(sub(neg(a), b)),
                (_, a, b) => add(b, a),
            },
            Sub(a, b) => match choice {
                0 => add(*a, neg(*b)),
                1 => add(*a, mul(int(-1), *b)),
                2 => neg(sub(*b, *a)),
                _ => sub(add(*a, int(1)), add(*b, int(1))),
            },
            Mul(a, b) => match (choice, *a, *b) {
                (0, a, Add(x, y)) => add(mul(a.clone(), *x), mul(a, *y)),
                (1, Sub(x, y), b) => sub(mul(*x, b.clone()), mul(*y, b)),
                (2, Mul(x, y), b) => mul(*x, mul(*y, b)),
                (3, a, Mul(x, y)) => mul(mul(a, *x), *y),
                (4, a, b) => mul(neg(a), neg(b)),
                (_, a, b) => mul(b, a),
            },
            Neg(a) => match choice {
                0 | 1 => mul(int(-1), *a),
                2 | 3 => sub(int(0), *a),
                _ => mul(*a, Rat(-2, 2)),
            },
            Div(a, d) if !ring => match (choice, *a, *d) {
                (0, a, d) => mul(a, div(int(1), d)),
                (1, a, d) => mul(a, pow(d, -1)),
                (2, a, d) => {
                    let k = self.positive();
                    div(mul(a, k.clone()), mul(d, k))
                }
                (3, a, d) => div(neg(a), neg(d)),
                (4, Add(x, y), d) => add(div(*x, d.clone()), div(*y, d)),
                (_, a, d) => {
                    // a/d = (a + b·d)/d − b
                    let b = self.small();
                    sub(div(add(a, mul(b.clone(), d.clone())), d), b)
                }
            },
            Pow(a, n) => match n {
                0 => int(1),
                1 => *a,
                2 if choice < 3 => mul((*a).clone(), *a),
                n if n > 0 => mul((*a).clone(), pow(*a, n - 1)),
                n if !ring => div(int(1), pow(*a, -n)),
                n => Pow(a, n),
            },
            Sin(a) => self.sine(a, choice, ring),
            Cos(a) => self.cosine(a, choice),
            Tan(a) if !ring => div(Sin(a.clone()), Cos(a)),
            t => t,
        }
    }

    /// Splits an angle into two whose sum it is: a part of the integer
    /// combination, and the rest with the whole opaque part (the expansion
    /// keeps an opaque remainder whole, so only such splits stay in scope).
    fn split(&mut self, a: &Angle) -> (Angle, Angle) {
        let mut left = Angle::zero();
        let mut right = a.clone();
        for i in 0..3 {
            let k = a.k[i];
            let part = if k >= 0 {
                self.rng.range(0, k)
            } else {
                -self.rng.range(0, -k)
            };
            left.k[i] = part;
            right.k[i] = k - part;
        }
        let q = self.rng.range(0, a.quarter.max(0));
        left.quarter = q;
        right.quarter = a.quarter - q;
        if self.rng.chance(50) {
            std::mem::swap(&mut left, &mut right);
        }
        (left, right)
    }

    fn half(a: &Angle) -> Option<Angle> {
        let even = a.k.iter().all(|k| k % 2 == 0) && a.quarter % 2 == 0;
        let nonzero = a.k.iter().any(|k| *k != 0);
        (even && nonzero && a.rest.is_none()).then(|| Angle {
            k: a.k.map(|k| k / 2),
            quarter: a.quarter / 2,
            rest: None,
        })
    }

    fn sine(&mut self, a: Angle, choice: u64, ring: bool) -> T {
        match choice {
            0 | 1 => {
                let (x, y) = self.split(&a);
                add(mul(Sin(x.clone()), Cos(y.clone())), mul(Cos(x), Sin(y)))
            }
            2 => match Self::half(&a) {
                Some(h) => mul(int(2), mul(Sin(h.clone()), Cos(h))),
                None => Sin(a),
            },
            3 => {
                let mut turned = a.clone();
                turned.quarter += 1;
                neg(Cos(turned))
            }
            4 => neg(Sin(a.negated())),
            _ if !ring && a.varies() => mul(Tan(a.clone()), Cos(a)),
            _ => Sin(a),
        }
    }

    fn cosine(&mut self, a: Angle, choice: u64) -> T {
        match choice {
            0 | 1 => {
                let (x, y) = self.split(&a);
                sub(mul(Cos(x.clone()), Cos(y.clone())), mul(Sin(x), Sin(y)))
            }
            2 => match Self::half(&a) {
                Some(h) => match self.rng.below(3) {
                    0 => sub(pow(Cos(h.clone()), 2), pow(Sin(h), 2)),
                    1 => sub(int(1), mul(int(2), pow(Sin(h), 2))),
                    _ => sub(mul(int(2), pow(Cos(h), 2)), int(1)),
                },
                None => Cos(a),
            },
            3 => {
                let mut turned = a.clone();
                turned.quarter += 1;
                Sin(turned)
            }
            4 => Cos(a.negated()),
            _ => Cos(a),
        }
    }
}

fn rewritten(t: &T, seed: u64) -> T {
    let mut r = Rewriter {
        rng: Rng(seed),
        insertions: 3,
    };
    // Two passes: identities apply on top of identities.
    let once = r.rewrite(t, false);
    r.rewrite(&once, false)
}

// ---------------------------------------------------------------------------
// The properties, as functions (the proptest wrappers are below)

type Outcome = Result<(), TestCaseError>;

/// (a) The canonical form has the value of the tree it was built from.
fn check_evaluation(t: &T, points: &[Point]) -> Outcome {
    let e = t.build();
    for x in points {
        let (direct, magnitude) = t.eval(x);
        let canonical = eval(&e, x);
        prop_assert!(
            close(canonical, direct, magnitude + scale(&e, x), 1e-9),
            "tree {t}\ncanonical {e}\ncanonical value {canonical}, direct {direct}"
        );
    }
    Ok(())
}

/// (b) Substituting expressions for one symbol, or for two at once (a swap
/// of ψ and φ is such a case), agrees with evaluating at their values.
fn check_substitution(t: &T, subs: &[(Symbol, T)], x: &Point) -> Outcome {
    let e = t.build();
    let built: Vec<(Symbol, Expr)> = subs.iter().map(|(s, r)| (s.clone(), r.build())).collect();
    let substituted = match built.as_slice() {
        [(s, r)] => e.subst(s, r),
        _ => e.substitute(&|s| built.iter().find(|(b, _)| b == s).map(|(_, r)| r.clone())),
    }
    .expect("no denominator vanishes");
    let mut moved = x.clone();
    let mut magnitude = 0.0;
    for (s, r) in subs {
        let (v, m) = r.eval(x);
        moved.set(s, v);
        magnitude += m;
    }
    let (direct, m) = t.eval(&moved);
    let value = eval(&substituted, x);
    let scale = m * (1.0 + magnitude) + scale(&substituted, x);
    let shown: Vec<String> = subs.iter().map(|(s, r)| format!("{s} := {r}")).collect();
    prop_assert!(
        close(value, direct, scale, 1e-9),
        "tree {t}\n{}\nsubstituted {substituted}\nvalue {value}, direct {direct}",
        shown.join(", ")
    );
    Ok(())
}

/// (b) Substituting a symbol by itself, or a symbol the expression does not
/// mention, changes nothing.
fn check_trivial_substitution(t: &T, s: &Symbol) -> Outcome {
    let e = t.build();
    let same = e.subst(s, &Expr::symbol(s.clone())).unwrap();
    prop_assert!(same.equals(&e), "{e} with {s} := {s} is {same}");
    prop_assert_eq!(e.subst(&Symbol::param("unused"), &Expr::int(7)).unwrap(), e);
    Ok(())
}

/// (c) d/dt agrees with a five-point central difference along the smooth
/// trajectory q(t) = q₀ + q₁t + q₂t²/2 + q₃t³/6 of every coordinate.
fn check_dt(t: &T, p: [f64; 5], c: &[[f64; 4]; 3], t0: f64) -> Outcome {
    let e = t.build();
    let d = e.dt();
    let h = 1e-3;
    let at = |s: f64| Point::on_trajectory(p, c, t0 + s);
    let f = |s: f64| eval(&e, &at(s));
    let stencil = (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h);
    let here = at(0.0);
    let symbolic = eval(&d, &here);
    let scale = scale(&e, &here) + scale(&d, &here);
    prop_assert!(
        close(symbolic, stencil, scale, 1e-6),
        "tree {t}\nd/dt {d}\nsymbolic {symbolic}, finite difference {stencil}"
    );
    Ok(())
}

/// (d) An expression written differently has the same canonical form: the
/// difference is literally zero, and two equal polynomials are the same data.
fn check_rewriting(t: &T, seed: u64, x: &Point) -> Outcome {
    let u = rewritten(t, seed);
    // The rewriting itself is right (else the test would be wrong).
    let ((tv, tm), (uv, um)) = (t.eval(x), u.eval(x));
    prop_assert!(close(tv, uv, tm + um, 1e-9), "bad rewrite: {t} is not {u}");
    let (e, f) = (t.build(), u.build());
    let difference = &e - &f;
    prop_assert!(
        difference.is_zero(),
        "tree {t}\nrewritten {u}\ncanonical {e}\nrewritten canonical {f}\ndifference {difference}"
    );
    prop_assert_eq!(&difference, &Expr::zero());
    prop_assert!(e.equals(&f) && f.equals(&e));
    if e.is_polynomial() && f.is_polynomial() {
        prop_assert_eq!(
            &e,
            &f,
            "equal polynomials are the same data: {} and {}",
            t,
            u
        );
    }
    Ok(())
}

/// (e) Ring laws and trig identities, exactly: `equals` (a zero difference)
/// always, and the same data when everything is a polynomial.
fn check_ring_laws(a: &T, b: &T, c: &T, x: &Angle, y: &Angle) -> Outcome {
    let (a, b, c) = (a.build(), b.build(), c.build());
    // The addition formula is in scope for integer combinations with at most
    // one opaque remainder.
    let (x, y) = (x.expr(), y.expr());
    prop_assert_eq!(&a + &b, &b + &a);
    prop_assert_eq!(&a * &b, &b * &a);
    // A sum of many is the sum two by two (exactly the same data when every
    // part is a polynomial; equal values otherwise).
    let pairwise = (&a + &b) + &c;
    let at_once = Expr::sum([&a, &b, &c]);
    prop_assert!(
        at_once.equals(&pairwise),
        "sum [a, b, c] = {} ≠ {}",
        at_once,
        pairwise
    );
    if a.is_polynomial() && b.is_polynomial() && c.is_polynomial() {
        prop_assert_eq!(&at_once, &pairwise);
    }
    let polynomial = a.is_polynomial() && b.is_polynomial() && c.is_polynomial();
    let minus_one = Rational::from_integer((-1).into());
    let laws = [
        ("(a + b) + c = a + (b + c)", (&a + &b) + &c, &a + (&b + &c)),
        ("(a b) c = a (b c)", (&a * &b) * &c, &a * (&b * &c)),
        ("a (b + c) = a b + a c", &a * (&b + &c), &a * &b + &a * &c),
        ("a - b = a + (-1) b", &a - &b, &a + b.scale(&minus_one)),
        (
            "(a + b)^2 = a^2 + 2 a b + b^2",
            (&a + &b).powi(2).unwrap(),
            &a * &a + (&a * &b) * 2 + &b * &b,
        ),
        ("a^3 = a a a", a.powi(3).unwrap(), &a * &a * &a),
        (
            "sin^2 a + cos^2 a = 1",
            a.sin() * a.sin() + a.cos() * a.cos(),
            Expr::one(),
        ),
        ("sin(-a) = -sin a", a.neg().sin(), -a.sin()),
        ("cos(-a) = cos a", a.neg().cos(), a.cos()),
        (
            "cos(x + y)",
            (&x + &y).cos(),
            x.cos() * y.cos() - x.sin() * y.sin(),
        ),
        (
            "sin(x + y)",
            (&x + &y).sin(),
            x.sin() * y.cos() + x.cos() * y.sin(),
        ),
    ];
    for (name, lhs, rhs) in laws {
        prop_assert!(lhs.equals(&rhs), "{}: {} vs {}", name, lhs, rhs);
        prop_assert_eq!(&lhs - &rhs, Expr::zero(), "{}", name);
        if polynomial {
            prop_assert_eq!(&lhs, &rhs, "{}", name);
        }
    }
    let same = a.clone();
    prop_assert_eq!(&a - &same, Expr::zero());
    prop_assert_eq!(&a + &Expr::zero(), a.clone());
    prop_assert_eq!(&a * &Expr::one(), a.clone());
    prop_assert_eq!(-(-&a), a.clone());
    Ok(())
}

/// (e) Quotients: (a/d)·d = a and (a·d)/d = a for d ≠ 0, the reciprocal of
/// the reciprocal.
fn check_quotients(a: &T, d: &T) -> Outcome {
    let (a, d) = (a.build(), d.build());
    let back = &a.div(&d).unwrap() * &d;
    prop_assert!(back.equals(&a), "({a})/({d})·({d}) = {back}");
    prop_assert_eq!(&back - &a, Expr::zero());
    let back = (&a * &d).div(&d).unwrap();
    prop_assert!(back.equals(&a), "({a})·({d})/({d}) = {back}");
    let twice = d.recip().unwrap().recip().unwrap();
    prop_assert!(twice.equals(&d), "1/(1/({d})) = {twice}");
    prop_assert!((d.recip().unwrap() * &d - 1).is_zero());
    Ok(())
}

/// (e) d/dt is a derivation: linear, the product and quotient rules, the
/// chain rule for sin, and `dt_n` composes.
fn check_derivation(a: &T, b: &T, d: &T) -> Outcome {
    let (a, b, d) = (a.build(), b.build(), d.build());
    let product = (&a * &b).dt();
    let rule = a.dt() * &b + &a * b.dt();
    prop_assert!(
        product.equals(&rule),
        "d(ab) = {product}, d(a) b + a d(b) = {rule}"
    );
    prop_assert_eq!(&product - &rule, Expr::zero());
    prop_assert!((&a + &b).dt().equals(&(a.dt() + b.dt())));
    // The quotient rule, written (a/d)' = (a' − (a/d)·d')/d so that both
    // sides keep d's factors (with d·d multiplied out, a root in d makes the
    // comparison very slow: a known limit, in the crate's README).
    let q = a.div(&d).unwrap();
    let quotient = q.dt();
    let rule = (a.dt() - &q * d.dt()).div(&d).unwrap();
    prop_assert!(quotient.equals(&rule), "d(a/d) = {quotient}, rule {rule}");
    prop_assert_eq!(a.dt_n(2), a.dt().dt());
    prop_assert!(a.sin().dt().equals(&(a.cos() * a.dt())));
    Ok(())
}

fn substitutions() -> impl Strategy<Value = Vec<(Symbol, T)>> {
    let one = symbol().prop_flat_map(|s| (Just(s.clone()), replacement(&s)));
    prop::collection::vec(one, 1..=2).prop_map(|mut v| {
        v.dedup_by(|a, b| a.0 == b.0);
        v
    })
}

fn trajectory() -> impl Strategy<Value = [[f64; 4]; 3]> {
    prop::array::uniform3(prop::array::uniform4(-1.5f64..1.5))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_canonical_form_agrees_with_direct_evaluation(t in tree(), x in point(), y in point()) {
        check_evaluation(&t, &[x, y])?;
    }

    #[test]
    fn b_substitution_agrees_with_evaluation_at_the_substituted_value(
        t in tree(),
        subs in substitutions(),
        x in point(),
    ) {
        check_substitution(&t, &subs, &x)?;
    }

    #[test]
    fn b_trivial_substitutions_are_identities(t in tree(), s in symbol()) {
        check_trivial_substitution(&t, &s)?;
    }

    #[test]
    fn c_dt_agrees_with_a_finite_difference(
        t in tree(),
        p in prop::array::uniform5(0.5f64..2.0),
        c in trajectory(),
        t0 in -1.0f64..1.0,
    ) {
        check_dt(&t, p, &c, t0)?;
    }

    #[test]
    fn d_equal_expressions_have_a_zero_difference(t in tree(), seed in any::<u64>(), x in point()) {
        check_rewriting(&t, seed, &x)?;
    }

    #[test]
    fn e_ring_laws_hold_exactly(
        a in small_tree(),
        b in small_tree(),
        c in small_tree(),
        x in angle(),
        y in angle_linear(),
    ) {
        check_ring_laws(&a, &b, &c, &x, &y)?;
    }

    #[test]
    fn e_quotients_cancel(a in small_tree(), d in positive()) {
        check_quotients(&a, &d)?;
    }

    #[test]
    fn e_dt_is_a_derivation(a in small_tree(), b in small_tree(), d in positive()) {
        check_derivation(&a, &b, &d)?;
    }
}

// ---------------------------------------------------------------------------
// Sanity checks of the test machinery itself

#[test]
fn the_trajectory_is_consistent() {
    let c = [
        [0.3, -0.7, 1.1, 0.4],
        [1.0, 0.5, -0.2, 0.9],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let x = Point::on_trajectory([1.0; 5], &c, 0.6);
    let h = 1e-6;
    let (a, b) = (
        Point::on_trajectory([1.0; 5], &c, 0.6 + h),
        Point::on_trajectory([1.0; 5], &c, 0.6 - h),
    );
    for i in 0..3 {
        for k in 0..4 {
            let fd = (a.q[i][k] - b.q[i][k]) / (2.0 * h);
            assert!((fd - x.q[i][k + 1]).abs() < 1e-6, "q{i}^({k})");
        }
    }
    assert!((x.q[2][0] - 0.6f64.powi(3) / 6.0).abs() < 1e-12);
}

#[test]
fn the_rewriter_preserves_values() {
    let t = mul(
        Sin(Angle {
            k: [2, -2, 0],
            quarter: 1,
            rest: Some(bx(pow(Coord(1, 0), 2))),
        }),
        div(Coord(0, 1), add(int(2), Cos(angle_of([1, 0, 1])))),
    );
    let x = Point::on_trajectory([1.3; 5], &[[0.4, 0.2, 0.1, 0.0]; 3], 0.2);
    for seed in 0..200 {
        let u = rewritten(&t, seed);
        let ((tv, tm), (uv, um)) = (t.eval(&x), u.eval(&x));
        assert!(close(tv, uv, tm + um, 1e-9), "{t} vs {u}");
        assert!((t.build() - u.build()).is_zero(), "{t} vs {u}");
    }
}

fn angle_of(k: [i64; 3]) -> Angle {
    Angle {
        k,
        quarter: 0,
        rest: None,
    }
}

/// The heavy top's precession momentum, written two ways.
#[test]
fn heavy_top_momentum_two_ways() {
    let th = angle_of([0, 1, 0]);
    let (a, c) = (Param(0), Param(1));
    let lhs = add(
        mul(
            add(
                mul(a.clone(), pow(Sin(th.clone()), 2)),
                mul(c.clone(), pow(Cos(th.clone()), 2)),
            ),
            Coord(0, 1),
        ),
        mul(mul(c.clone(), Coord(2, 1)), Cos(th.clone())),
    );
    let rhs = add(
        add(
            mul(a.clone(), Coord(0, 1)),
            mul(mul(sub(c.clone(), a), Coord(0, 1)), pow(Cos(th.clone()), 2)),
        ),
        mul(c, mul(Coord(2, 1), Cos(th))),
    );
    assert_eq!(lhs.build() - rhs.build(), Expr::zero());
}
