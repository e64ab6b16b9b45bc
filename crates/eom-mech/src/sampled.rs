//! Identities on the motion decided at random exact states, where the
//! accelerations are not formed in closed form (beyond
//! [`crate::solved::SYMBOLIC_SPEEDS`] speeds, Cramer's numerators grow like
//! n!).
//!
//! At a state drawn at random (parameters, coordinates and speeds, each
//! angle a point of the unit circle, so that its sine and cosine are values
//! too) M and f are evaluated exactly in the integers modulo the prime
//! 2⁶¹ − 1, M·u̇ = f is solved there, and the expression is evaluated with
//! that u̇. A rational function that is not zero vanishes at a random point
//! with probability at most its degree over 2⁶¹ (Schwartz–Zippel), so
//! [`STATES`] states that all give zero decide that it vanishes; one that
//! does not shows it does not vanish as a function of the values drawn.
//! Square roots are square roots modulo p (a draw where the radicand has
//! none is skipped); sines and cosines of anything but an integer
//! combination of angles (and π/2), and other roots, get values of their
//! own: that forgets relations, so it can only turn a true identity into
//! "does not vanish", never the reverse. The argument assumes no
//! coefficient of the model is a multiple of 2⁶¹ − 1. The states come from
//! a fixed seed: a derivation prints the same every time.

use std::collections::HashMap;

use eom_cas::{Angle, Atom, Dual, Expr, Field, Modular, Rational, Symbol};

use crate::constraints::ImplicitSpeeds;
use crate::speeds::Speeds;

type Point = eom_cas::UnitPoint<Modular>;

/// The states at which an identity must vanish.
pub const STATES: usize = 3;
/// The regular states kept: an identity skips those where its own
/// denominator vanishes, and needs [`STATES`] of them.
pub const KEPT: usize = 2 * STATES;
/// The draws allowed to find them: a draw is skipped where M is singular.
pub const DRAWS: usize = 12;

/// The equations the states are drawn for: M·u̇ = f, the unknowns' symbols,
/// and the chosen speeds the motion's rates are written in.
#[derive(Clone, Copy)]
pub struct Motion<'a> {
    /// M.
    pub mass_matrix: &'a [Vec<Expr>],
    /// f.
    pub forcing: &'a [Expr],
    /// u̇ (q̈ without speeds), the unknowns.
    pub accelerations_of: &'a [Symbol],
    /// The speeds, when the unknowns are their rates.
    pub speeds: Option<&'a Speeds>,
    /// The velocity constraints kept implicit, when they are: the state's
    /// dependent speeds then solve B·u + b = 0, and the accelerations
    /// M·u̇ = f + Bᵀλ with B·u̇ = −c.
    pub constraint: Option<&'a ImplicitSpeeds>,
}

impl Motion<'_> {
    fn in_speeds(&self, e: &Expr) -> Expr {
        match self.speeds {
            Some(s) => s.in_speeds(e),
            None => e.clone(),
        }
    }
}

/// The random states of one motion where M is regular, each with its
/// accelerations solved, drawn once and read by every identity.
#[derive(Clone, Debug, Default)]
pub struct States {
    states: Vec<(RandomState, Vec<Modular>)>,
}

impl States {
    /// Up to [`KEPT`] regular states among [`DRAWS`] draws; none when M is
    /// singular everywhere.
    pub fn draw(motion: Motion<'_>) -> States {
        let states = (0..DRAWS as u64)
            .filter_map(|draw| {
                let mut state = RandomState::new(draw);
                let accelerations = state.accelerations(motion)?;
                state.set(motion.accelerations_of, &accelerations);
                Some((state, accelerations))
            })
            .take(KEPT)
            .collect();
        States { states }
    }

    /// Whether M is singular at every state drawn.
    pub fn singular_everywhere(&self) -> bool {
        self.states.is_empty()
    }

    /// Whether `e` (written in the speeds) vanishes at [`STATES`] of the
    /// states.
    pub fn vanishes(&self, e: &Expr) -> bool {
        self.decide(|state, _| match state.value(e) {
            Some(v) => Evaluated::Value(v),
            None => Evaluated::Undefined,
        })
        .unwrap_or(false)
    }

    /// Whether `e` (written in the speeds) is constant on the motion: its
    /// time derivative, evaluated forward (each atom with its rate, the
    /// speeds' rates the solved accelerations) without forming it, vanishes
    /// at [`STATES`] of the states. `None` when `e` holds an atom whose
    /// rate is not known here (a dependent chosen speed, an acceleration):
    /// the caller then differentiates it.
    pub fn constant(&self, motion: Motion<'_>, e: &Expr) -> Option<bool> {
        self.decide(|state, accelerations| {
            let rates = Rates {
                motion,
                accelerations,
            };
            match state.dual(e, &rates) {
                Evaluated::Value(v) => Evaluated::Value(v.derivative),
                Evaluated::Undefined => Evaluated::Undefined,
                Evaluated::UnknownRate => Evaluated::UnknownRate,
            }
        })
    }

    /// Zero at [`STATES`] states where `value` is defined: true; nonzero at
    /// one: false; an unknown rate: `None`.
    fn decide(
        &self,
        value: impl Fn(&mut RandomState, &[Modular]) -> Evaluated<Modular>,
    ) -> Option<bool> {
        let mut found = 0;
        for (state, accelerations) in &self.states {
            // Each identity draws its own atoms beyond M's and f's.
            match value(&mut state.clone(), accelerations) {
                Evaluated::Value(v) if v.is_zero_element() => found += 1,
                Evaluated::Value(_) => return Some(false),
                Evaluated::Undefined => continue,
                Evaluated::UnknownRate => return None,
            }
            if found == STATES {
                return Some(true);
            }
        }
        Some(false)
    }
}

/// One random exact state, drawn lazily: each atom gets its value when
/// first met, with the same laws as the states identities are decided at.
#[derive(Clone, Debug)]
pub struct RandomPoint(RandomState);

impl RandomPoint {
    /// The state of this draw.
    pub fn new(draw: u64) -> RandomPoint {
        RandomPoint(RandomState::new(draw))
    }

    /// The value of `e` here, `None` where a denominator vanishes or a
    /// radicand has no root.
    pub fn value(&mut self, e: &Expr) -> Option<Modular> {
        self.0.value(e)
    }
}

/// How an evaluation came out.
enum Evaluated<T> {
    Value(T),
    /// A denominator vanished at this state.
    Undefined,
    /// An atom's rate is not known here.
    UnknownRate,
}

/// The rate of each symbol at a state: the speeds' (or rates') from the
/// solved accelerations, the coordinates' from the kinematic equations.
struct Rates<'s> {
    motion: Motion<'s>,
    accelerations: &'s [Modular],
}

/// One random state: the values drawn so far, by atom.
#[derive(Clone, Debug)]
struct RandomState {
    seed: u64,
    symbols: HashMap<Symbol, Modular>,
    /// The rates met so far (a coordinate's from the kinematic equations).
    rates: HashMap<Symbol, Modular>,
    angles: HashMap<Symbol, Point>,
    /// The values of angles that are no integer combination, and of roots
    /// that are no square roots, each its own.
    others: HashMap<Atom, Modular>,
}

impl RandomState {
    fn new(draw: u64) -> RandomState {
        RandomState {
            seed: 0x5eed_0fe0_u64 ^ draw.wrapping_mul(0x9e37_79b9_7f4a_7c15),
            symbols: HashMap::new(),
            rates: HashMap::new(),
            angles: HashMap::new(),
            others: HashMap::new(),
        }
    }

    fn set(&mut self, symbols: &[Symbol], values: &[Modular]) {
        self.symbols
            .extend(symbols.iter().cloned().zip(values.iter().copied()));
    }

    /// u̇ from M·u̇ = f at this state, `None` where M is singular; with
    /// implicit constraints, the dependent speeds set first and u̇ from
    /// the system with their multipliers.
    fn accelerations(&mut self, motion: Motion<'_>) -> Option<Vec<Modular>> {
        let rows = match motion.constraint {
            Some(c) => Some(self.dependent_speeds(motion, c)?),
            None => None,
        };
        let m = self.values_of(motion, motion.mass_matrix.iter().flatten())?;
        let mut f = self.values_of(motion, motion.forcing.iter())?;
        let n = f.len();
        let mut m: Vec<Vec<Modular>> = m.chunks(n).map(<[Modular]>::to_vec).collect();
        if let (Some(b), Some(c)) = (rows, motion.constraint) {
            // [M −Bᵀ; B 0]·(u̇, λ) = (f, −c).
            let bias = self.bias(motion, c)?;
            for (row, b_row) in m.iter_mut().zip(transposed(&b)) {
                row.extend(b_row.iter().map(|x| Modular::zero().minus(x)));
            }
            for b_row in &b {
                let mut row = b_row.clone();
                row.resize(n + b.len(), Modular::zero());
                m.push(row);
            }
            f.extend(bias.iter().map(|x| Modular::zero().minus(x)));
            let mut solution = solve(m, f)?;
            solution.truncate(n);
            return Some(solution);
        }
        solve(m, f)
    }

    /// B at this state, with the dependent speeds set to solve
    /// B·u + b = 0 for the independent ones drawn.
    fn dependent_speeds(
        &mut self,
        motion: Motion<'_>,
        c: &ImplicitSpeeds,
    ) -> Option<Vec<Vec<Modular>>> {
        let speeds: Vec<Symbol> = motion
            .accelerations_of
            .iter()
            .map(|a| match a {
                Symbol::Coord { name, order } if *order > 0 => Symbol::Coord {
                    name: *name,
                    order: order - 1,
                },
                _ => unreachable!("an unknown of the motion is a speed's rate"),
            })
            .collect();
        let b = c
            .rows
            .iter()
            .map(|row| self.values_of(motion, row.coefficients.iter()))
            .collect::<Option<Vec<_>>>()?;
        let offsets = self.values_of(motion, c.rows.iter().map(|r| &r.offset))?;
        let independent: Vec<usize> = (0..speeds.len())
            .filter(|j| !c.dependent.contains(j))
            .collect();
        let right = b
            .iter()
            .zip(&offsets)
            .map(|(row, offset)| {
                independent
                    .iter()
                    .fold(Modular::zero().minus(offset), |sum, &j| {
                        sum.minus(&row[j].times(&self.symbol(&speeds[j])))
                    })
            })
            .collect();
        let square = b
            .iter()
            .map(|row| c.dependent.iter().map(|&d| row[d]).collect())
            .collect();
        let values = solve(square, right)?;
        for (&d, v) in c.dependent.iter().zip(values) {
            self.symbols.insert(speeds[d].clone(), v);
        }
        Some(b)
    }

    /// c = Ḃ·u + ḃ: each row's time derivative with the accelerations
    /// zero, evaluated forward.
    fn bias(&mut self, motion: Motion<'_>, c: &ImplicitSpeeds) -> Option<Vec<Modular>> {
        let zeros = vec![Modular::zero(); motion.accelerations_of.len()];
        let rates = Rates {
            motion,
            accelerations: &zeros,
        };
        let bias = c
            .residuals
            .iter()
            .map(|r| match self.dual(r, &rates) {
                Evaluated::Value(v) => Some(v.derivative),
                _ => None,
            })
            .collect();
        // The rates met with zero accelerations are not the motion's.
        self.rates.clear();
        bias
    }

    fn values_of<'e>(
        &mut self,
        motion: Motion<'_>,
        exprs: impl Iterator<Item = &'e Expr>,
    ) -> Option<Vec<Modular>> {
        exprs.map(|e| self.value(&motion.in_speeds(e))).collect()
    }

    fn value(&mut self, e: &Expr) -> Option<Modular> {
        e.eval_in(&mut |a| self.atom(a))
    }

    fn atom(&mut self, atom: &Atom) -> Option<Modular> {
        match atom {
            Atom::Symbol(s) => Some(self.symbol(s)),
            Atom::Sin(a) => Some(self.angle(a)?.sin),
            Atom::Cos(a) => Some(self.angle(a)?.cos),
            Atom::Root { base, index } => self.root(atom, base, *index),
        }
    }

    /// A square root modulo p (p ≡ 3 mod 4: b^((p+1)/4), either sign
    /// serves, the canonical form using r² = b alone), `None` where the
    /// radicand has none; other roots their own value.
    fn root(&mut self, atom: &Atom, base: &Expr, index: u32) -> Option<Modular> {
        if index != 2 {
            return Some(self.other(atom.clone()));
        }
        let b = self.value(base)?;
        let r = b.power(((Modular::MODULUS + 1) / 4) as i64)?;
        (r.times(&r) == b).then_some(r)
    }

    /// `e` and its time derivative at this state, evaluated forward.
    fn dual(&mut self, e: &Expr, rates: &Rates<'_>) -> Evaluated<Dual<Modular>> {
        let mut unknown_rate = false;
        let value = e.eval_in(&mut |a| {
            let v = self.dual_atom(a, rates);
            unknown_rate |= v.is_none();
            v
        });
        match value {
            Some(v) => Evaluated::Value(v),
            None if unknown_rate => Evaluated::UnknownRate,
            None => Evaluated::Undefined,
        }
    }

    fn dual_atom(&mut self, atom: &Atom, rates: &Rates<'_>) -> Option<Dual<Modular>> {
        let zero = Modular::zero();
        match atom {
            Atom::Symbol(s) => Some(Dual {
                value: self.symbol(s),
                derivative: self.rate(s, rates)?,
            }),
            Atom::Sin(a) | Atom::Cos(a) => {
                let point = self.angle(a).unwrap_or(Point {
                    cos: zero,
                    sin: zero,
                });
                let angle_rate = match a {
                    Angle::Symbol(s) => self.rate(s, rates)?,
                    Angle::Opaque(e) => match self.dual(e, rates) {
                        Evaluated::Value(v) => v.derivative,
                        _ => return None,
                    },
                };
                Some(match atom {
                    Atom::Sin(_) => Dual {
                        value: point.sin,
                        derivative: point.cos.times(&angle_rate),
                    },
                    _ => Dual {
                        value: point.cos,
                        derivative: zero.minus(&point.sin.times(&angle_rate)),
                    },
                })
            }
            // r = b^(1/k): ṙ = r ḃ/(k b).
            Atom::Root { base, index } => {
                let Evaluated::Value(b) = self.dual(base, rates) else {
                    return None;
                };
                let r = self.root(atom, base, *index)?;
                let k = Modular::of_i64(i64::from(*index));
                let derivative = r.times(&b.derivative).times(&k.times(&b.value).inverse()?);
                Some(Dual {
                    value: r,
                    derivative,
                })
            }
        }
    }

    /// ṡ at this state, `None` where it is not known here.
    fn rate(&mut self, s: &Symbol, rates: &Rates<'_>) -> Option<Modular> {
        if let Some(r) = self.rates.get(s) {
            return Some(*r);
        }
        let r = self.new_rate(s, rates)?;
        self.rates.insert(s.clone(), r);
        Some(r)
    }

    fn new_rate(&mut self, s: &Symbol, rates: &Rates<'_>) -> Option<Modular> {
        let motion = rates.motion;
        match s {
            Symbol::Param(_) | Symbol::Pi | Symbol::Initial { .. } => return Some(Modular::zero()),
            Symbol::Time => return Some(Modular::one()),
            _ => {}
        }
        let derivative = s.derivative()?;
        if let Some(i) = motion
            .accelerations_of
            .iter()
            .position(|a| *a == derivative)
        {
            return Some(rates.accelerations[i]);
        }
        match (s, motion.speeds) {
            (Symbol::Coord { name, order: 0 }, Some(speeds)) => {
                let rate = speeds.rate_of_coordinate(name)?.clone();
                self.value(&rate)
            }
            (Symbol::Coord { order: 0, .. }, None) => Some(self.symbol(&derivative)),
            _ => None,
        }
    }

    fn symbol(&mut self, s: &Symbol) -> Modular {
        if let Some(v) = self.symbols.get(s) {
            return *v;
        }
        let v = self.draw();
        self.symbols.insert(s.clone(), v);
        v
    }

    fn angle(&mut self, a: &Angle) -> Option<Point> {
        match a {
            Angle::Symbol(s) => self.angle_symbol(s),
            Angle::Opaque(e) => match self.combination(e) {
                Some(p) => Some(p),
                None => {
                    let t = self.other(Atom::Sin(a.clone()));
                    Point::of_parameter(&t)
                }
            },
        }
    }

    fn angle_symbol(&mut self, s: &Symbol) -> Option<Point> {
        if *s == Symbol::Pi {
            return Some(Point {
                cos: Modular::zero().minus(&Modular::one()),
                sin: Modular::zero(),
            });
        }
        if let Some(p) = self.angles.get(s) {
            return Some(p.clone());
        }
        let t = self.draw();
        let p = Point::of_parameter(&t)?;
        self.angles.insert(s.clone(), p.clone());
        Some(p)
    }

    /// The point of an integer combination of angles (π with a multiple of
    /// ½), `None` for any other angle.
    fn combination(&mut self, e: &Expr) -> Option<Point> {
        if !e.denominator().is_empty() {
            return None;
        }
        let mut total = Point::zero();
        for term in e.numerator().terms() {
            let [(Atom::Symbol(s), 1)] = term.mono.factors() else {
                return None;
            };
            let point = if *s == Symbol::Pi {
                let halves = small_integer(&(&term.coef * &Rational::from(2i64)))?;
                quarter_turn().multiple(halves)
            } else {
                let k = small_integer(&term.coef)?;
                self.angle_symbol(s)?.multiple(k)
            };
            total = total.add(&point);
        }
        Some(total)
    }

    fn other(&mut self, key: Atom) -> Modular {
        if let Some(v) = self.others.get(&key) {
            return *v;
        }
        let v = self.draw();
        self.others.insert(key, v);
        v
    }

    /// A residue drawn uniformly (splitmix64, reduced).
    fn draw(&mut self) -> Modular {
        self.seed = self.seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        Modular::new(z ^ (z >> 31))
    }
}

/// The point of π/2.
fn quarter_turn() -> Point {
    Point {
        cos: Modular::zero(),
        sin: Modular::one(),
    }
}

/// `r` when it is an integer of machine size.
fn small_integer(r: &Rational) -> Option<i64> {
    match r.as_small() {
        Some((n, 1)) => Some(n),
        _ => None,
    }
}

fn transposed(b: &[Vec<Modular>]) -> Vec<Vec<Modular>> {
    let columns = b.first().map_or(0, Vec::len);
    (0..columns)
        .map(|j| b.iter().map(|row| row[j]).collect())
        .collect()
}

/// x with m·x = b, by Gaussian elimination in the field; `None` when m is
/// singular.
fn solve(mut m: Vec<Vec<Modular>>, mut b: Vec<Modular>) -> Option<Vec<Modular>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).find(|&r| !m[r][col].is_zero_element())?;
        m.swap(col, pivot);
        b.swap(col, pivot);
        let inverse = m[col][col].inverse()?;
        for r in col + 1..n {
            let factor = m[r][col].times(&inverse);
            if factor.is_zero_element() {
                continue;
            }
            let pivot_row = m[col].clone();
            for (entry, above) in m[r].iter_mut().zip(&pivot_row).skip(col) {
                *entry = entry.minus(&factor.times(above));
            }
            b[r] = b[r].minus(&factor.times(&b[col]));
        }
    }
    let mut x = vec![Modular::zero(); n];
    for r in (0..n).rev() {
        let mut sum = b[r];
        for c in r + 1..n {
            sum = sum.minus(&m[r][c].times(&x[c]));
        }
        x[r] = sum.times(&m[r][r].inverse()?);
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solved::{self, SolvedForm};

    fn constant_on_motion(s: &SolvedForm, e: &Expr) -> Option<bool> {
        s.sampled.as_ref().unwrap().constant(s.motion(), e)
    }

    /// Two uncoupled oscillators m ẍ = −k x, m ÿ = −k y past the closed-form
    /// limit by two dummies z, w with ż̈ = 0.
    fn oscillators() -> SolvedForm {
        let names = ["x", "y", "z", "w"];
        let (m, k) = (Expr::param("m"), Expr::param("k"));
        let residuals: Vec<Expr> = names
            .iter()
            .map(|q| {
                let spring = if *q == "x" || *q == "y" {
                    k.mul(&Expr::coord(q, 0))
                } else {
                    Expr::zero()
                };
                m.mul(&Expr::coord(q, 2)).add(&spring)
            })
            .collect();
        let accelerations = names.iter().map(|q| Symbol::coord(q, 2)).collect();
        solved::solve(&residuals, accelerations, None, String::new).unwrap()
    }

    #[test]
    fn energy_is_conserved_and_a_wrong_integral_is_not() {
        let s = oscillators();
        assert!(s.cramer.is_none());
        let (m, k) = (Expr::param("m"), Expr::param("k"));
        let x = Expr::coord("x", 0);
        let energy = m
            .mul(&Expr::coord("x", 1).powi(2).unwrap())
            .add(&k.mul(&x.powi(2).unwrap()));
        assert!(s.vanishes_on_motion(&energy.dt()));
        let wrong = m
            .mul(&Expr::coord("x", 1).powi(2).unwrap())
            .add(&k.mul(&Expr::coord("y", 0).powi(2).unwrap()));
        assert!(!s.vanishes_on_motion(&wrong.dt()));
    }

    #[test]
    fn a_constant_of_the_motion_is_found_without_forming_its_derivative() {
        let s = oscillators();
        let (m, k) = (Expr::param("m"), Expr::param("k"));
        let (x, xd) = (Expr::coord("x", 0), Expr::coord("x", 1));
        let energy = m.mul(&xd.powi(2).unwrap()).add(&k.mul(&x.powi(2).unwrap()));
        assert_eq!(constant_on_motion(&s, &energy), Some(true));
        // √(energy) and sin of it are constant too; x alone is not.
        let root = energy.pow(&Rational::small(1, 2)).unwrap();
        assert_eq!(constant_on_motion(&s, &root), Some(true));
        assert_eq!(constant_on_motion(&s, &energy.sin()), Some(true));
        assert_eq!(constant_on_motion(&s, &x), Some(false));
        // An acceleration's rate is not known here: the caller forms d/dt.
        assert_eq!(constant_on_motion(&s, &Expr::coord("x", 2)), None);
        assert!(s.constant_on_motion(&energy) && !s.constant_on_motion(&x));
    }

    #[test]
    fn a_matrix_without_the_last_speed_is_singular_everywhere() {
        let residuals: Vec<Expr> = ["x", "y", "z", "w"]
            .iter()
            .map(|q| Expr::coord(q, 2).sub(&Expr::coord("w", 2)))
            .collect();
        let accelerations = ["x", "y", "z", "w"]
            .iter()
            .map(|q| Symbol::coord(q, 2))
            .collect();
        let singular = solved::solve(&residuals, accelerations, None, || "why".into());
        assert!(matches!(
            singular,
            Err(crate::DeriveError::SingularEverywhere(w)) if w == "why"
        ));
    }

    #[test]
    fn integer_combinations_of_angles_keep_their_identities() {
        let s = oscillators();
        let (a, b) = (Expr::coord("x", 0), Expr::coord("y", 0));
        let sum = a.add(&b);
        // sin(a + b) − (sin a cos b + cos a sin b), whatever the canonical
        // form keeps of the sum, and sin(a + π) + sin a.
        let identity = sum
            .sin()
            .sub(&a.sin().mul(&b.cos()).add(&a.cos().mul(&b.sin())));
        assert!(s.vanishes_on_motion(&identity));
        let shifted = a.add(&Expr::symbol(Symbol::Pi)).sin().add(&a.sin());
        assert!(s.vanishes_on_motion(&shifted));
        assert!(!s.vanishes_on_motion(&a.sin().sub(&b.sin())));
    }
}
