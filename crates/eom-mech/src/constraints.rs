//! The model's constraints, classified and solved for the dependent speeds.
//!
//! Each relation (a `constraint`, or a component of one, or of a `rolling`
//! statement) is holonomic when it has no rates, f(q, t) = 0, and a
//! velocity constraint when it has some, which it must be linear in:
//! A(q, t)·u + b = 0 once the rates are written in the speeds. A holonomic
//! constraint is kept implicit: its time derivative is a velocity
//! constraint like the others, and its dependent coordinate stays in the
//! state (the simulator reports its residual); when it is linear in that
//! coordinate, it is also solved for it in closed form.
//!
//! The velocity constraints, the holonomic ones' derivatives first, are
//! reduced by Gauss–Jordan elimination over the speeds. A relation that
//! holds identically is dropped and said; one that the elimination reduces
//! to 0 = 0 is redundant, to 0 = c ≠ 0 contradictory, both errors, except
//! for a `rolling` component that the holonomic constraints' derivatives
//! imply (a wheel kept on the ground), which is dropped and said. Each
//! remaining row eliminates one speed: the one `dependent` names, or the
//! engine's choice ([`pivot_cost`]): a speed whose coefficient is a number,
//! else one that never vanishes, else the simplest, the later speed on a
//! tie. Deterministic, and stated in the derivation.

use std::cmp::Reverse;
use std::collections::HashMap;

use eom_cas::{Expr, Symbol};
use thiserror::Error;

use crate::model::{ConstraintRelation, Model};
use crate::solved::positive_for_positive_parameters;
use crate::speeds::Speeds;

/// A holonomic constraint f(q, t) = 0, kept implicit.
#[derive(Clone, Debug)]
pub struct Holonomic {
    /// The relation as written.
    pub label: String,
    /// f(q, t).
    pub residual: Expr,
    /// The coordinate it determines (which the simulator corrects).
    pub coordinate: Symbol,
    /// The coordinate in closed form, when f is linear in it with a
    /// coefficient that cannot vanish (s = a cos q₁ + b cos q₂).
    pub closed_form: Option<Expr>,
}

/// A velocity constraint kept: one dependent speed each.
#[derive(Clone, Debug)]
pub struct VelocityConstraint {
    /// The relation as written (or the holonomic one it is the derivative
    /// of).
    pub label: String,
    /// The relation in q, the speeds and t.
    pub residual: Expr,
    /// The holonomic constraint it is the time derivative of, as an index
    /// into [`Constrained::holonomic`].
    pub derivative_of: Option<usize>,
    /// The speed it eliminates.
    pub eliminates: Symbol,
}

/// Why a relation was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DropReason {
    /// The kinematics satisfy it identically.
    Identity,
    /// It is implied by the holonomic constraints' time derivatives.
    ImpliedByHolonomic,
    /// A component of a vector relation that its other components imply
    /// (a wheel rolling in a plane: resolved on the referential's axes,
    /// two components are multiples of one relation).
    ImpliedByOtherComponents,
}

/// A relation dropped, with why.
#[derive(Clone, Debug)]
pub struct Dropped {
    /// The relation as written.
    pub label: String,
    /// Why.
    pub reason: DropReason,
}

/// The constraints, classified, and the dependent speeds they determine.
#[derive(Clone, Debug)]
pub struct Constrained {
    /// The holonomic constraints.
    pub holonomic: Vec<Holonomic>,
    /// The velocity constraints kept, holonomic ones' derivatives first.
    pub velocity: Vec<VelocityConstraint>,
    /// The relations dropped.
    pub dropped: Vec<Dropped>,
    /// Each dependent speed with its value in the independent ones.
    pub dependent_speeds: Vec<(Symbol, Expr)>,
    /// Whether the engine chose the dependent speeds (no `dependent`).
    pub chosen_by_engine: bool,
}

/// Why the constraints cannot be used.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ConstraintError {
    /// A relation with rates that is not linear in them (or that has
    /// accelerations), as an index into [`Model::constraints`].
    #[error("`{0}` is not linear in the rates: a velocity constraint is A(q, t)·q' + b(q, t) = 0")]
    NotLinear(String, usize),
    /// A relation the earlier ones imply.
    #[error("`{0}` is redundant: the constraints before it imply it")]
    Redundant(String, usize),
    /// A relation the earlier ones contradict.
    #[error("`{0}` contradicts the constraints before it (no motion satisfies them all)")]
    Contradictory(String, usize),
    /// A holonomic relation whose time derivative the ones before it imply:
    /// redundant with them, or contradicting them.
    #[error("`{0}` is redundant with the constraints before it, or contradicts them: its time derivative is implied by theirs")]
    DependentHolonomic(String, usize),
    /// A relation of parameters alone that is not identically true.
    #[error("`{0}` relates no coordinate, rate or time, and does not hold identically: no configuration satisfies it")]
    Unsatisfiable(String, usize),
    /// A `dependent` name the constraints cannot eliminate.
    #[error("the constraints cannot eliminate `{0}`: {1}")]
    NotEliminable(String, String),
}

/// A row of the elimination: Σ coefficients·u + offset = 0.
#[derive(Clone)]
struct Row {
    coefficients: Vec<Expr>,
    offset: Expr,
}

impl Row {
    fn is_zero(&self) -> bool {
        self.coefficients.iter().all(Expr::is_zero)
    }

    /// self − factor·other.
    fn minus(&self, factor: &Expr, other: &Row) -> Row {
        Row {
            coefficients: self
                .coefficients
                .iter()
                .zip(&other.coefficients)
                .map(|(a, b)| a.sub(&factor.mul(b)))
                .collect(),
            offset: self.offset.sub(&factor.mul(&other.offset)),
        }
    }

    /// The row reduced by rows whose pivot coefficient is 1.
    fn reduced(&self, by: &[(usize, Row)]) -> Row {
        by.iter().fold(self.clone(), |row, (pivot, other)| {
            let factor = row.coefficients[*pivot].clone();
            if factor.is_zero() {
                row
            } else {
                row.minus(&factor, other)
            }
        })
    }
}

/// Classifies the model's constraints and eliminates the dependent speeds
/// from `speeds` (the chosen speeds, or the rates).
pub fn classify(model: &Model, speeds: &Speeds) -> Result<(Constrained, Speeds), ConstraintError> {
    let all_speeds = speeds.all_symbols(0);
    let mut holonomic = Vec::new();
    let mut velocity = Vec::new();
    let mut dropped = Vec::new();
    for (index, relation) in model.constraints.iter().enumerate() {
        match kind_of(model, relation, index)? {
            Kind::Identity => dropped.push(Dropped {
                label: relation.label.clone(),
                reason: DropReason::Identity,
            }),
            Kind::Holonomic => holonomic.push((
                index,
                Holonomic {
                    label: relation.label.clone(),
                    residual: relation.residual.clone(),
                    // Set by the elimination below.
                    coordinate: Symbol::Time,
                    closed_form: None,
                },
            )),
            Kind::Velocity => velocity.push(index),
        }
    }
    let given: Vec<usize> = model
        .dependent
        .iter()
        .filter_map(|s| all_speeds.iter().position(|u| u == s))
        .collect();
    if let Some(s) = model
        .dependent
        .iter()
        .find(|s| !all_speeds.contains(s) && !matches!(s, Symbol::Coord { order: 0, .. }))
    {
        return Err(not_eliminable(s, "it is not a speed of the model"));
    }
    let mut eliminator = Eliminator {
        speeds: &all_speeds,
        accepted: Vec::new(),
        given: &given,
    };
    let mut kept = Vec::new();
    let named: Vec<usize> = model
        .dependent
        .iter()
        .filter(|s| matches!(s, Symbol::Coord { order: 0, .. }))
        .filter_map(|q| all_speeds.iter().position(|u| is_rate_of(u, q)))
        .collect();
    let mut used_coordinates = Vec::new();
    for (k, (index, h)) in holonomic.iter_mut().enumerate() {
        let residual = speeds.in_speeds(&h.residual.dt());
        let row = row_of(&residual, &all_speeds)
            .expect("the derivative of f(q, t) is linear in the rates");
        let Some(pivot) = eliminator.accept(row, &named) else {
            return Err(ConstraintError::DependentHolonomic(h.label.clone(), *index));
        };
        h.coordinate = match &all_speeds[pivot] {
            Symbol::Coord { name, order: 1 } => Symbol::coord(name, 0),
            _ => dependent_coordinate(model, &h.residual, &used_coordinates),
        };
        h.closed_form = solved_for(&h.residual, &h.coordinate);
        used_coordinates.push(h.coordinate.clone());
        kept.push(VelocityConstraint {
            label: h.label.clone(),
            residual,
            derivative_of: Some(k),
            eliminates: all_speeds[pivot].clone(),
        });
    }
    let holonomic_rows = eliminator.accepted.clone();
    // Each vector statement's components reduced among themselves: the
    // rank of the statement, whose dependent components are no error of
    // the user's (they did not write them one by one).
    let mut own_rows: HashMap<usize, Vec<(usize, Row)>> = HashMap::new();
    for index in velocity {
        let relation = &model.constraints[index];
        let residual = speeds.in_speeds(&relation.residual);
        let not_linear = || ConstraintError::NotLinear(relation.label.clone(), index);
        let row = row_of(&residual, &all_speeds).ok_or_else(not_linear)?;
        if row.is_zero() && row.offset.is_zero() {
            dropped.push(Dropped {
                label: relation.label.clone(),
                reason: DropReason::Identity,
            });
            continue;
        }
        let implied = row.reduced(&holonomic_rows);
        if relation.from_rolling && implied.is_zero() && implied.offset.is_zero() {
            dropped.push(Dropped {
                label: relation.label.clone(),
                reason: DropReason::ImpliedByHolonomic,
            });
            continue;
        }
        let own = own_rows.entry(relation.line).or_default();
        let self_reduced = row.reduced(own);
        if self_reduced.is_zero() {
            if !self_reduced.offset.is_zero() {
                return Err(ConstraintError::Contradictory(
                    relation.label.clone(),
                    index,
                ));
            }
            dropped.push(Dropped {
                label: relation.label.clone(),
                reason: DropReason::ImpliedByOtherComponents,
            });
            continue;
        }
        push_own(own, self_reduced, &all_speeds);
        let reduced = row.reduced(&eliminator.accepted);
        if reduced.is_zero() {
            return Err(if reduced.offset.is_zero() {
                ConstraintError::Redundant(relation.label.clone(), index)
            } else {
                ConstraintError::Contradictory(relation.label.clone(), index)
            });
        }
        let pivot = eliminator.choose(&reduced).ok_or_else(|| {
            let names: Vec<String> = given.iter().map(|&g| all_speeds[g].to_string()).collect();
            not_eliminable_text(&relation.label, &names)
        })?;
        eliminator.push(reduced, pivot);
        kept.push(VelocityConstraint {
            label: relation.label.clone(),
            residual,
            derivative_of: None,
            eliminates: all_speeds[pivot].clone(),
        });
    }
    if let Some(&unused) = given
        .iter()
        .find(|g| eliminator.accepted.iter().all(|(p, _)| p != *g))
    {
        return Err(not_eliminable(
            &all_speeds[unused],
            "no constraint is left to determine it",
        ));
    }
    let mut values = eliminator.solutions();
    values.sort_by_key(|(i, _)| *i);
    let dependent_speeds = values
        .iter()
        .map(|(i, v)| (all_speeds[*i].clone(), v.clone()))
        .collect();
    let constrained = Constrained {
        holonomic: holonomic.into_iter().map(|(_, h)| h).collect(),
        velocity: kept,
        dropped,
        dependent_speeds,
        chosen_by_engine: given.is_empty(),
    };
    Ok((constrained, speeds.clone().constrained(values)))
}

enum Kind {
    Identity,
    Holonomic,
    Velocity,
}

fn kind_of(
    model: &Model,
    relation: &ConstraintRelation,
    index: usize,
) -> Result<Kind, ConstraintError> {
    let r = &relation.residual;
    let symbols = r.symbols();
    let order_of = |s: &Symbol| match s {
        Symbol::Coord { name, order } => {
            let is_coordinate = model.coordinates.iter().any(|c| c.name == **name);
            Some(if is_coordinate { *order } else { order + 1 })
        }
        _ => None,
    };
    let highest = symbols.iter().filter_map(order_of).max().unwrap_or(0);
    match highest {
        _ if r.is_zero() => Ok(Kind::Identity),
        0 if !symbols
            .iter()
            .any(|s| order_of(s).is_some() || *s == Symbol::Time) =>
        {
            Err(ConstraintError::Contradictory(
                relation.label.clone(),
                index,
            ))
        }
        0 => Ok(Kind::Holonomic),
        1 => Ok(Kind::Velocity),
        _ => Err(ConstraintError::NotLinear(relation.label.clone(), index)),
    }
}

/// Σ coefficients·u + offset for an expression in the speeds; `None` when
/// it is not linear in them.
fn row_of(e: &Expr, all_speeds: &[Symbol]) -> Option<Row> {
    let (coefficients, offset) = e.linear_split(all_speeds)?;
    let speed_in = |c: &Expr| all_speeds.iter().any(|u| c.mentions(u));
    if coefficients.iter().any(speed_in) {
        return None;
    }
    Some(Row {
        coefficients,
        offset,
    })
}

fn is_rate_of(speed: &Symbol, coordinate: &Symbol) -> bool {
    match (speed, coordinate) {
        (Symbol::Coord { name, order: 1 }, Symbol::Coord { name: q, order: 0 }) => name == q,
        _ => false,
    }
}

/// q from f(q, …) = 0 when f is a·q + b with a and b free of q and a a
/// number or of one sign for positive parameters: −b/a.
fn solved_for(f: &Expr, q: &Symbol) -> Option<Expr> {
    let a = f.partial(q);
    if a.is_zero() || a.mentions(q) {
        return None;
    }
    let never_vanishes = a.as_rational().is_some()
        || positive_for_positive_parameters(&a)
        || positive_for_positive_parameters(&a.neg());
    if !never_vanishes {
        return None;
    }
    let b = f.substitute(&|s| (s == q).then(Expr::zero)).ok()?;
    b.neg().div(&a)
}

/// The coordinate a holonomic constraint determines when the speeds are
/// chosen: the one `dependent` names, else the coordinate not `used` yet
/// whose partial derivative is cheapest to divide by ([`pivot_cost`]).
fn dependent_coordinate(model: &Model, f: &Expr, used: &[Symbol]) -> Symbol {
    let coordinates = model.coordinate_symbols(0);
    let free = |q: &&Symbol| f.mentions(q) && !used.contains(q);
    if let Some(q) = model
        .dependent
        .iter()
        .find(|s| coordinates.contains(s) && free(s))
    {
        return q.clone();
    }
    coordinates
        .iter()
        .enumerate()
        .filter(|(_, q)| free(q))
        .min_by_key(|(j, q)| pivot_cost(&f.partial(q), *j))
        .map(|(_, q)| q.clone())
        .unwrap_or_else(|| coordinates[0].clone())
}

/// What dividing by a pivot costs: a number, then a factor that never
/// vanishes for positive parameters, then anything, each by size; the later
/// speed on a tie.
fn pivot_cost(c: &Expr, index: usize) -> (u8, usize, Reverse<usize>) {
    let class = if c.as_rational().is_some() {
        0
    } else if positive_for_positive_parameters(c) || positive_for_positive_parameters(&c.neg()) {
        1
    } else {
        2
    };
    let size = c.numerator().terms().len() + c.denominator().len();
    (class, size, Reverse(index))
}

/// Adds a reduced component to its statement's rows, pivoting anywhere.
fn push_own(own: &mut Vec<(usize, Row)>, row: Row, speeds: &[Symbol]) {
    let mut local = Eliminator {
        speeds,
        accepted: std::mem::take(own),
        given: &[],
    };
    let pivot = local
        .choose(&row)
        .expect("a row that does not reduce to zero has a free pivot");
    local.push(row, pivot);
    *own = local.accepted;
}

struct Eliminator<'a> {
    speeds: &'a [Symbol],
    /// (pivot, row with coefficient 1 at its pivot and 0 at the others').
    accepted: Vec<(usize, Row)>,
    given: &'a [usize],
}

impl Eliminator<'_> {
    /// Reduces `row` and accepts it, pivoting on one of `preferred` when
    /// it can; `None` when it reduces to nothing.
    fn accept(&mut self, row: Row, preferred: &[usize]) -> Option<usize> {
        let reduced = row.reduced(&self.accepted);
        if reduced.is_zero() {
            return None;
        }
        let free = |p: &usize| {
            !reduced.coefficients[*p].is_zero() && self.accepted.iter().all(|(a, _)| a != p)
        };
        let pivot = preferred
            .iter()
            .copied()
            .filter(free)
            .min_by_key(|&p| pivot_cost(&reduced.coefficients[p], p))
            .or_else(|| self.choose(&reduced))?;
        self.push(reduced, pivot);
        Some(pivot)
    }

    fn choose(&self, row: &Row) -> Option<usize> {
        let free = |j: &usize| {
            !row.coefficients[*j].is_zero() && self.accepted.iter().all(|(p, _)| p != j)
        };
        let candidates: Vec<usize> = if self.given.is_empty() {
            (0..self.speeds.len()).filter(free).collect()
        } else {
            self.given.iter().copied().filter(free).collect()
        };
        candidates
            .into_iter()
            .min_by_key(|&j| pivot_cost(&row.coefficients[j], j))
    }

    fn push(&mut self, row: Row, pivot: usize) {
        let scale = row.coefficients[pivot].clone();
        let normalized = Row {
            coefficients: row
                .coefficients
                .iter()
                .map(|c| c.div(&scale).expect("the pivot is not zero"))
                .collect(),
            offset: row.offset.div(&scale).expect("the pivot is not zero"),
        };
        for (_, other) in &mut self.accepted {
            let factor = other.coefficients[pivot].clone();
            if !factor.is_zero() {
                *other = other.minus(&factor, &normalized);
            }
        }
        self.accepted.push((pivot, normalized));
    }

    /// Each pivot's speed in the others: u_p = −(Σ c_j u_j + offset).
    fn solutions(&self) -> Vec<(usize, Expr)> {
        self.accepted
            .iter()
            .map(|(pivot, row)| {
                let value = row
                    .coefficients
                    .iter()
                    .zip(self.speeds)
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

fn not_eliminable(s: &Symbol, why: &str) -> ConstraintError {
    ConstraintError::NotEliminable(s.to_string(), why.to_string())
}

fn not_eliminable_text(label: &str, given: &[String]) -> ConstraintError {
    ConstraintError::NotEliminable(
        given.join(", "),
        format!("`{label}` involves none of those left"),
    )
}
