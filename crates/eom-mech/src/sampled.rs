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
//! does not proves it does not. Sines and cosines of anything but an
//! integer combination of angles, and roots, get values of their own: that
//! forgets relations, so it can only turn a true identity into "does not
//! vanish", never the reverse. The states come from a fixed seed: a
//! derivation prints the same every time.

use std::collections::HashMap;

use eom_cas::{Angle, Atom, Expr, Field, Modular, Rational, Symbol};

type Point = eom_cas::UnitPoint<Modular>;

use crate::solved::SolvedForm;

/// The states at which an identity must vanish.
pub const STATES: usize = 3;
/// The draws allowed to find them: a draw is skipped where M is singular or
/// the expression's denominator vanishes.
pub const DRAWS: usize = 12;

/// Whether `e` (written in the speeds) vanishes at [`STATES`] random states
/// of the motion.
pub fn vanishes_on_motion(solved: &SolvedForm, e: &Expr) -> bool {
    let mut found = 0;
    for draw in 0..DRAWS {
        let mut state = RandomState::new(draw as u64);
        let Some(accelerations) = state.accelerations(solved) else {
            continue;
        };
        state.set(&solved.accelerations_of, accelerations);
        match state.value(e) {
            Some(v) if v.is_zero_element() => found += 1,
            Some(_) => return false,
            None => continue,
        }
        if found == STATES {
            return true;
        }
    }
    false
}

/// Whether M is singular at every one of [`STATES`] random configurations.
pub fn singular_everywhere(solved: &SolvedForm) -> bool {
    (0..STATES as u64).all(|draw| {
        RandomState::new(draw)
            .matrix(&solved.mass_matrix)
            .and_then(|m| {
                let n = m.len();
                solve(m, vec![Modular::zero(); n])
            })
            .is_none()
    })
}

/// One random state: the values drawn so far, by atom.
struct RandomState {
    seed: u64,
    symbols: HashMap<Symbol, Modular>,
    angles: HashMap<Symbol, Point>,
    others: HashMap<String, Modular>,
}

impl RandomState {
    fn new(draw: u64) -> RandomState {
        RandomState {
            seed: 0x5eed_0fe0_u64 ^ draw.wrapping_mul(0x9e37_79b9_7f4a_7c15),
            symbols: HashMap::new(),
            angles: HashMap::new(),
            others: HashMap::new(),
        }
    }

    fn set(&mut self, symbols: &[Symbol], values: Vec<Modular>) {
        self.symbols.extend(symbols.iter().cloned().zip(values));
    }

    /// u̇ from M·u̇ = f at this state, `None` where M is singular.
    fn accelerations(&mut self, solved: &SolvedForm) -> Option<Vec<Modular>> {
        let in_speeds = |e: &Expr| match &solved.speeds {
            Some(s) => s.in_speeds(e),
            None => e.clone(),
        };
        let m: Vec<Vec<Expr>> = solved
            .mass_matrix
            .iter()
            .map(|row| row.iter().map(in_speeds).collect())
            .collect();
        let m = self.matrix(&m)?;
        let f = solved
            .forcing
            .iter()
            .map(|e| self.value(&in_speeds(e)))
            .collect::<Option<Vec<_>>>()?;
        solve(m, f)
    }

    fn matrix(&mut self, m: &[Vec<Expr>]) -> Option<Vec<Vec<Modular>>> {
        m.iter()
            .map(|row| row.iter().map(|e| self.value(e)).collect())
            .collect()
    }

    fn value(&mut self, e: &Expr) -> Option<Modular> {
        e.eval_in(&mut |a| self.atom(a))
    }

    fn atom(&mut self, atom: &Atom) -> Option<Modular> {
        match atom {
            Atom::Symbol(s) => Some(self.symbol(s)),
            Atom::Sin(a) => Some(self.angle(a)?.sin),
            Atom::Cos(a) => Some(self.angle(a)?.cos),
            Atom::Root { .. } => Some(self.other(format!("{atom:?}"))),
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
                    let t = self.other(format!("angle {e}"));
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
                let halves = (&term.coef * &Rational::from(2i64)).to_integer_if_exact()?;
                quarter_turn().multiple(halves)
            } else {
                let k = term.coef.to_integer_if_exact()?;
                self.angle_symbol(s)?.multiple(k)
            };
            total = total.add(&point);
        }
        Some(total)
    }

    fn other(&mut self, key: String) -> Modular {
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

trait ExactInteger {
    fn to_integer_if_exact(&self) -> Option<i64>;
}

impl ExactInteger for Rational {
    fn to_integer_if_exact(&self) -> Option<i64> {
        use num_traits::ToPrimitive;
        if self.is_integer() {
            self.to_integer().to_i64()
        } else {
            None
        }
    }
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
    use crate::solved;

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
