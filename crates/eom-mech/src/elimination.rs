//! Gauss–Jordan elimination of the dependent speeds, over exact
//! expressions (the closed forms the worked solution prints) or over their
//! values at a random exact state, which decides the same ranks (pivots
//! priced by the rows' coefficients as written, not as reduced) when the
//! closed forms are too large to form: the dependent speeds are then
//! solved by numbers, state by state.
//!
//! The symbolic elimination has a budget: a coefficient of more than
//! [`ELIMINATION_BUDGET`] terms, in a row to be accepted or formed on the
//! way (each entry checked as it is formed), stops it, with the size met
//! as the reason. The bicycle's front contact reaches 277 terms at its
//! seventh row, and dividing such rows by one another is what took
//! minutes; the benchmark bicycle's tilted steering axis formed entries of
//! a thousand terms, a second each, before the budget was checked per
//! entry.

use std::cmp::Reverse;

use eom_cas::{Expr, Field, Modular, Symbol};

use crate::solved::positive_for_positive_parameters;

/// The most terms a coefficient of an accepted row may have in the
/// symbolic elimination.
pub const ELIMINATION_BUDGET: usize = 100;

/// A product whose bound on its terms (the product of its factors' sizes)
/// is over this many budgets is not formed: the benchmark bicycle's
/// tilted steering axis met products bounded by 475 terms that took half
/// a second each to form and came out over the budget anyway. The
/// closed-form models' products stay under 10.
pub const PRODUCT_BOUND: usize = 2;

/// What a pivot costs, smallest first.
pub type Cost = (u8, usize, Reverse<usize>);

/// What the elimination computes with.
pub trait Entry: Clone {
    fn vanishes(&self) -> bool;
    /// self − factor·other.
    fn minus_product(&self, factor: &Self, other: &Self) -> Self;
    /// self / pivot, the pivot not zero.
    fn over(&self, pivot: &Self) -> Self;
    /// The terms the budget counts.
    fn size(&self) -> usize;
    /// The cost of pivoting on this entry of column `index`, whose exact
    /// coefficient in the row as written is `original`.
    fn cost(&self, original: &Expr, index: usize) -> Cost;
}

impl Entry for Expr {
    fn vanishes(&self) -> bool {
        self.is_zero()
    }
    fn minus_product(&self, factor: &Expr, other: &Expr) -> Expr {
        self.sub(&factor.mul(other))
    }
    fn over(&self, pivot: &Expr) -> Expr {
        self.div(pivot).expect("the pivot is not zero")
    }
    fn size(&self) -> usize {
        self.numerator().terms().len() + self.denominator().len()
    }
    fn cost(&self, _original: &Expr, index: usize) -> Cost {
        pivot_cost(self, index)
    }
}

impl Entry for Modular {
    fn vanishes(&self) -> bool {
        self.is_zero_element()
    }
    fn minus_product(&self, factor: &Modular, other: &Modular) -> Modular {
        self.minus(&factor.times(other))
    }
    fn over(&self, pivot: &Modular) -> Modular {
        self.times(&pivot.inverse().expect("the pivot is not zero"))
    }
    fn size(&self) -> usize {
        0
    }
    fn cost(&self, original: &Expr, index: usize) -> Cost {
        pivot_cost(original, index)
    }
}

/// What dividing by a pivot costs: a number, then a factor that never
/// vanishes for positive parameters, then anything, each by size; the later
/// speed on a tie.
pub(crate) fn pivot_cost(c: &Expr, index: usize) -> Cost {
    let class = if c.as_rational().is_some() {
        0
    } else if positive_for_positive_parameters(c) || positive_for_positive_parameters(&c.neg()) {
        1
    } else {
        2
    };
    (class, c.size(), Reverse(index))
}

/// A row of the elimination: Σ coefficients·u + offset = 0.
#[derive(Clone, Debug)]
pub struct ConstraintRow<E = Expr> {
    /// The coefficient of each speed, in the speeds' order.
    pub coefficients: Vec<E>,
    /// The part without speeds.
    pub offset: E,
}

impl<E: Entry> ConstraintRow<E> {
    pub(crate) fn is_zero(&self) -> bool {
        self.coefficients.iter().all(Entry::vanishes)
    }

    pub(crate) fn is_identity(&self) -> bool {
        self.is_zero() && self.offset.vanishes()
    }

    /// self − factor·other, entry by entry, stopping at the first entry
    /// over `budget` terms (before forming the rest: one such row of the
    /// bicycle took a second).
    fn minus(
        &self,
        factor: &E,
        other: &ConstraintRow<E>,
        budget: Option<usize>,
    ) -> Result<ConstraintRow<E>, OverBudget> {
        let within = |a: &E, b: &E| {
            // A product of polynomials of s and t terms has up to s·t:
            // far over the budget, not formed at all.
            let bound = factor.size() * b.size();
            match budget {
                Some(limit) if bound > PRODUCT_BOUND * limit => Err(OverBudget(bound)),
                Some(limit) => {
                    let e = a.minus_product(factor, b);
                    match e.size() {
                        size if size > limit => Err(OverBudget(size)),
                        _ => Ok(e),
                    }
                }
                None => Ok(a.minus_product(factor, b)),
            }
        };
        Ok(ConstraintRow {
            coefficients: self
                .coefficients
                .iter()
                .zip(&other.coefficients)
                .map(|(a, b)| within(a, b))
                .collect::<Result<_, _>>()?,
            offset: within(&self.offset, &other.offset)?,
        })
    }

    /// The row reduced by rows whose pivot coefficient is 1, or the size
    /// of an entry over `budget` met on the way.
    pub(crate) fn reduced(
        &self,
        by: &[(usize, ConstraintRow<E>)],
        budget: Option<usize>,
    ) -> Result<ConstraintRow<E>, OverBudget> {
        by.iter().try_fold(self.clone(), |row, (pivot, other)| {
            let factor = row.coefficients[*pivot].clone();
            if factor.vanishes() {
                Ok(row)
            } else {
                row.minus(&factor, other, budget)
            }
        })
    }

    fn largest(&self) -> usize {
        self.coefficients
            .iter()
            .chain([&self.offset])
            .map(Entry::size)
            .max()
            .unwrap_or(0)
    }
}

/// The symbolic elimination stopped: a row had a coefficient of this many
/// terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverBudget(pub usize);

/// Rows accepted so far, each normalized at its pivot and reduced at the
/// others'.
pub(crate) struct Eliminator<'a, E> {
    /// (pivot, row with coefficient 1 at its pivot and 0 at the others').
    pub accepted: Vec<(usize, ConstraintRow<E>)>,
    /// The speeds `dependent` names, the only pivots allowed when not
    /// empty.
    pub given: &'a [usize],
    /// The budget of a symbolic elimination, `None` for no limit.
    pub budget: Option<usize>,
}

impl<E: Entry> Eliminator<'_, E> {
    /// Reduces `row` and accepts it, pivoting on one of `preferred` when
    /// it can; `Ok(None)` when it reduces to nothing.
    pub fn accept(
        &mut self,
        row: &ConstraintRow<E>,
        original: &ConstraintRow<Expr>,
        preferred: &[usize],
    ) -> Result<Option<usize>, OverBudget> {
        let reduced = row.reduced(&self.accepted, self.budget)?;
        if reduced.is_zero() {
            return Ok(None);
        }
        let pivot = preferred
            .iter()
            .copied()
            .filter(|&p| self.is_free(&reduced, p))
            .min_by_key(|&p| reduced.coefficients[p].cost(&original.coefficients[p], p))
            .or_else(|| self.choose(&reduced, original));
        let Some(pivot) = pivot else {
            return Ok(None);
        };
        self.push(reduced, pivot)?;
        Ok(Some(pivot))
    }

    fn is_free(&self, row: &ConstraintRow<E>, j: usize) -> bool {
        !row.coefficients[j].vanishes() && self.accepted.iter().all(|(p, _)| *p != j)
    }

    /// The cheapest free pivot of a reduced row, among `given` when any.
    pub fn choose(&self, row: &ConstraintRow<E>, original: &ConstraintRow<Expr>) -> Option<usize> {
        let candidates: Vec<usize> = if self.given.is_empty() {
            (0..row.coefficients.len()).collect()
        } else {
            self.given.to_vec()
        };
        candidates
            .into_iter()
            .filter(|&j| self.is_free(row, j))
            .min_by_key(|&j| row.coefficients[j].cost(&original.coefficients[j], j))
    }

    /// Accepts a reduced row at `pivot`, or stops over the budget.
    pub fn push(&mut self, row: ConstraintRow<E>, pivot: usize) -> Result<(), OverBudget> {
        if let Some(budget) = self.budget {
            let largest = row.largest();
            if largest > budget {
                return Err(OverBudget(largest));
            }
        }
        let scale = row.coefficients[pivot].clone();
        let normalized = ConstraintRow {
            coefficients: row.coefficients.iter().map(|c| c.over(&scale)).collect(),
            offset: row.offset.over(&scale),
        };
        for (_, other) in &mut self.accepted {
            let factor = other.coefficients[pivot].clone();
            if !factor.vanishes() {
                *other = other.minus(&factor, &normalized, self.budget)?;
            }
        }
        self.accepted.push((pivot, normalized));
        Ok(())
    }
}

impl Eliminator<'_, Expr> {
    /// Each pivot's speed in the others: u_p = −(Σ c_j u_j + offset).
    pub fn solutions(&self, speeds: &[Symbol]) -> Vec<(usize, Expr)> {
        self.accepted
            .iter()
            .map(|(pivot, row)| {
                let value = row
                    .coefficients
                    .iter()
                    .zip(speeds)
                    .enumerate()
                    .filter(|(j, _)| j != pivot)
                    .fold(row.offset.clone(), |sum, (_, (c, u))| {
                        sum.add(&c.mul(&Expr::symbol(u.clone())))
                    });
                (*pivot, value.neg())
            })
            .collect()
    }
}
