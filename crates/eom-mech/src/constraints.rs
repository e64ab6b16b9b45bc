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

use std::collections::HashMap;

use eom_cas::{Expr, Modular, Symbol};
use thiserror::Error;

use crate::elimination::{pivot_cost, Eliminator, Entry, OverBudget};
pub use crate::elimination::{ConstraintRow, ELIMINATION_BUDGET};
use crate::model::{ConstraintRelation, Model};
use crate::sampled::{self, RandomPoint};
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
    /// The velocity constraints kept as rows, when their closed forms
    /// were over the budget: then [`Constrained::dependent_speeds`] is
    /// empty and the speeds are not reduced.
    pub implicit: Option<ImplicitSpeeds>,
}

/// Dependent speeds kept implicit: B(q, t)·u + b(q, t) = 0 over every
/// speed, solved by numbers at each state for the dependent ones. The
/// equations of motion are then M·u̇ = f + Bᵀλ with B·u̇ = −c, λ the
/// constraints' multipliers and c = Ḃ·u + ḃ the rows' time derivative
/// without the accelerations. c is never formed in the canonical form (its
/// coefficients' derivatives are what the closed forms could not afford):
/// it is differentiated forward, at each state.
#[derive(Clone, Debug)]
pub struct ImplicitSpeeds {
    /// One row per kept velocity constraint, in [`Constrained::velocity`]'s
    /// order, over every speed.
    pub rows: Vec<ConstraintRow>,
    /// Each row as one expression, B·u + b, in q, the speeds and t.
    pub residuals: Vec<Expr>,
    /// Each row's dependent speed, an index into the speeds.
    pub dependent: Vec<usize>,
    /// The size that stopped the closed forms, in terms: a coefficient's,
    /// or the bound on a product's not formed.
    pub largest_coefficient: usize,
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

/// Classifies the model's constraints and eliminates the dependent speeds
/// from `speeds` (the chosen speeds, or the rates): in closed form within
/// [`ELIMINATION_BUDGET`], else kept implicit ([`ImplicitSpeeds`]), the
/// same decisions taken at a random exact state.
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
                    // Set once its derivative's pivot is known.
                    coordinate: Symbol::Time,
                    closed_form: None,
                },
            )),
            Kind::Velocity => velocity.push(index),
        }
    }
    if let Some(s) = model
        .dependent
        .iter()
        .find(|s| !all_speeds.contains(s) && !matches!(s, Symbol::Coord { order: 0, .. }))
    {
        return Err(not_eliminable(s, "it is not a speed of the model"));
    }
    let given: Vec<usize> = model
        .dependent
        .iter()
        .filter_map(|s| all_speeds.iter().position(|u| u == s))
        .collect();
    let named: Vec<usize> = model
        .dependent
        .iter()
        .filter(|s| matches!(s, Symbol::Coord { order: 0, .. }))
        .filter_map(|q| all_speeds.iter().position(|u| is_rate_of(u, q)))
        .collect();
    let derivatives: Vec<Candidate> = holonomic
        .iter()
        .map(|(index, h)| {
            let residual = speeds.in_speeds(&h.residual.dt());
            let row = row_of(&residual, &all_speeds)
                .expect("the derivative of f(q, t) is linear in the rates");
            Candidate::new(*index, h.label.clone(), residual, row)
        })
        .collect();
    let mut candidates = Vec::new();
    for index in velocity {
        let relation = &model.constraints[index];
        let residual = speeds.in_speeds(&relation.residual);
        let not_linear = || ConstraintError::NotLinear(relation.label.clone(), index);
        let row = row_of(&residual, &all_speeds).ok_or_else(not_linear)?;
        if row.is_identity() {
            dropped.push(Dropped {
                label: relation.label.clone(),
                reason: DropReason::Identity,
            });
            continue;
        }
        candidates.push(Candidate {
            line: relation.line,
            from_rolling: relation.from_rolling,
            ..Candidate::new(index, relation.label.clone(), residual, row)
        });
    }
    let rows = Rows {
        speeds: &all_speeds,
        holonomic: &derivatives,
        velocity: &candidates,
        given: &given,
        named: &named,
    };
    let symbolic = rows.decide(Some(ELIMINATION_BUDGET), |r| Some(r.clone()));
    let (decided, solutions, over_budget) = match symbolic {
        Ok((decided, eliminator)) => (decided, eliminator.solutions(&all_speeds), None),
        Err(Stop::Constraint(e)) => return Err(e),
        Err(Stop::OverBudget(OverBudget(size))) => {
            let decided = rows.decide_at_random_state()?;
            (decided, Vec::new(), Some(size))
        }
    };
    let mut kept = Vec::new();
    let mut used_coordinates = Vec::new();
    for (k, ((_, h), pivot)) in holonomic.iter_mut().zip(&decided.holonomic).enumerate() {
        h.coordinate = match &all_speeds[*pivot] {
            Symbol::Coord { name, order: 1 } => Symbol::coord(name, 0),
            _ => dependent_coordinate(model, &h.residual, &used_coordinates),
        };
        h.closed_form = solved_for(&h.residual, &h.coordinate);
        used_coordinates.push(h.coordinate.clone());
        kept.push((&derivatives[k], Some(k), *pivot));
    }
    for (candidate, decision) in candidates.iter().zip(&decided.velocity) {
        match decision {
            Decision::Kept(pivot) => kept.push((candidate, None, *pivot)),
            Decision::Dropped(reason) => dropped.push(Dropped {
                label: candidate.label.clone(),
                reason: *reason,
            }),
        }
    }
    let pivots: Vec<usize> = kept.iter().map(|(_, _, p)| *p).collect();
    if let Some(&unused) = given.iter().find(|g| !pivots.contains(g)) {
        return Err(not_eliminable(
            &all_speeds[unused],
            "no constraint is left to determine it",
        ));
    }
    let implicit = over_budget.map(|largest_coefficient| ImplicitSpeeds {
        rows: kept.iter().map(|(c, _, _)| c.row.clone()).collect(),
        residuals: kept.iter().map(|(c, _, _)| c.residual.clone()).collect(),
        dependent: pivots.clone(),
        largest_coefficient,
    });
    let mut values = solutions;
    values.sort_by_key(|(i, _)| *i);
    let constrained = Constrained {
        holonomic: holonomic.into_iter().map(|(_, h)| h).collect(),
        velocity: kept
            .iter()
            .map(|(c, derivative_of, pivot)| VelocityConstraint {
                label: c.label.clone(),
                residual: c.residual.clone(),
                derivative_of: *derivative_of,
                eliminates: all_speeds[*pivot].clone(),
            })
            .collect(),
        dropped,
        dependent_speeds: values
            .iter()
            .map(|(i, v)| (all_speeds[*i].clone(), v.clone()))
            .collect(),
        chosen_by_engine: given.is_empty(),
        implicit,
    };
    let speeds = match &constrained.implicit {
        Some(_) => speeds.clone(),
        None => speeds.clone().constrained(values),
    };
    Ok((constrained, speeds))
}

/// A relation to eliminate with: a holonomic constraint's derivative or a
/// velocity constraint.
struct Candidate {
    /// Its index in [`Model::constraints`].
    index: usize,
    label: String,
    /// Its statement's line: the components of one statement are reduced
    /// among themselves first.
    line: usize,
    from_rolling: bool,
    /// In q, the speeds and t.
    residual: Expr,
    row: ConstraintRow,
}

impl Candidate {
    fn new(index: usize, label: String, residual: Expr, row: ConstraintRow) -> Candidate {
        Candidate {
            index,
            label,
            line: 0,
            from_rolling: false,
            residual,
            row,
        }
    }
}

/// What happens to a velocity constraint.
enum Decision {
    /// It eliminates the speed of this index.
    Kept(usize),
    Dropped(DropReason),
}

/// The pivot of each holonomic constraint's derivative, and what happens
/// to each velocity constraint.
struct Decided {
    holonomic: Vec<usize>,
    velocity: Vec<Decision>,
}

enum Stop {
    Constraint(ConstraintError),
    OverBudget(OverBudget),
}

impl From<OverBudget> for Stop {
    fn from(o: OverBudget) -> Stop {
        Stop::OverBudget(o)
    }
}

impl From<ConstraintError> for Stop {
    fn from(e: ConstraintError) -> Stop {
        Stop::Constraint(e)
    }
}

/// The rows to eliminate with, and the pivots asked for.
struct Rows<'a> {
    speeds: &'a [Symbol],
    holonomic: &'a [Candidate],
    velocity: &'a [Candidate],
    /// The speeds `dependent` names.
    given: &'a [usize],
    /// The rates of the coordinates `dependent` names.
    named: &'a [usize],
}

impl Rows<'_> {
    /// The decisions with every row valued at a random exact state where
    /// all of them are defined: ranks there are the ranks of the rows as
    /// functions but with probability below degree / 2⁶¹.
    fn decide_at_random_state(&self) -> Result<Decided, ConstraintError> {
        let mut defined = None;
        for draw in 0..sampled::DRAWS as u64 {
            let mut point = RandomPoint::new(draw);
            let mut value = |row: &ConstraintRow| {
                Some(ConstraintRow {
                    coefficients: row
                        .coefficients
                        .iter()
                        .map(|c| point.value(c))
                        .collect::<Option<Vec<Modular>>>()?,
                    offset: point.value(&row.offset)?,
                })
            };
            let valued: Option<Vec<ConstraintRow<Modular>>> = self
                .holonomic
                .iter()
                .chain(self.velocity)
                .map(|c| value(&c.row))
                .collect();
            if let Some(valued) = valued {
                defined = Some(valued);
                break;
            }
        }
        let valued = defined.ok_or_else(|| {
            ConstraintError::NotEliminable(
                self.speeds
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                "their closed forms are too large, and the constraints are not defined at any random state to decide them by numbers (a root of a quantity that is never positive?)".into(),
            )
        })?;
        let mut rows = valued.into_iter();
        match self.decide(None, |_| rows.next()) {
            Ok((decided, _)) => Ok(decided),
            Err(Stop::Constraint(e)) => Err(e),
            Err(Stop::OverBudget(_)) => unreachable!("no budget without one"),
        }
    }

    /// Holonomic derivatives first (pivoting on the rates of the
    /// coordinates `dependent` names), then each velocity constraint:
    /// dropped when the holonomic ones imply it (a `rolling` component) or
    /// its statement's other components do, an error when redundant or
    /// contradictory, else kept at the cheapest pivot.
    fn decide<E: Entry>(
        &self,
        budget: Option<usize>,
        mut entries: impl FnMut(&ConstraintRow) -> Option<ConstraintRow<E>>,
    ) -> Result<(Decided, Eliminator<'_, E>), Stop> {
        let mut eliminator = Eliminator {
            accepted: Vec::new(),
            given: self.given,
            budget,
        };
        let mut holonomic = Vec::new();
        for c in self.holonomic {
            let row = entries(&c.row).expect("a row of each candidate");
            let pivot = eliminator
                .accept(&row, &c.row, self.named)?
                .ok_or_else(|| ConstraintError::DependentHolonomic(c.label.clone(), c.index))?;
            holonomic.push(pivot);
        }
        let holonomic_rows = eliminator.accepted.clone();
        // Each vector statement's components reduced among themselves: the
        // rank of the statement, whose dependent components are no error of
        // the user's (they did not write them one by one).
        let mut own_rows: HashMap<usize, Eliminator<'_, E>> = HashMap::new();
        let mut velocity = Vec::new();
        for c in self.velocity {
            let row = entries(&c.row).expect("a row of each candidate");
            if c.from_rolling && row.reduced(&holonomic_rows, budget)?.is_identity() {
                velocity.push(Decision::Dropped(DropReason::ImpliedByHolonomic));
                continue;
            }
            let own = own_rows.entry(c.line).or_insert_with(|| Eliminator {
                accepted: Vec::new(),
                given: &[],
                budget,
            });
            if own.accept(&row, &c.row, &[])?.is_none() {
                if !row.reduced(&own.accepted, budget)?.offset.vanishes() {
                    return Err(ConstraintError::Contradictory(c.label.clone(), c.index).into());
                }
                velocity.push(Decision::Dropped(DropReason::ImpliedByOtherComponents));
                continue;
            }
            let reduced = row.reduced(&eliminator.accepted, budget)?;
            if reduced.is_zero() {
                let error = if reduced.offset.vanishes() {
                    ConstraintError::Redundant(c.label.clone(), c.index)
                } else {
                    ConstraintError::Contradictory(c.label.clone(), c.index)
                };
                return Err(error.into());
            }
            let pivot = eliminator.choose(&reduced, &c.row).ok_or_else(|| {
                let names: Vec<String> = self
                    .given
                    .iter()
                    .map(|&g| self.speeds[g].to_string())
                    .collect();
                not_eliminable_text(&c.label, &names)
            })?;
            eliminator.push(reduced, pivot)?;
            velocity.push(Decision::Kept(pivot));
        }
        let decided = Decided {
            holonomic,
            velocity,
        };
        Ok((decided, eliminator))
    }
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
fn row_of(e: &Expr, all_speeds: &[Symbol]) -> Option<ConstraintRow> {
    let (coefficients, offset) = e.linear_split(all_speeds)?;
    let speed_in = |c: &Expr| all_speeds.iter().any(|u| c.mentions(u));
    if coefficients.iter().any(speed_in) {
        return None;
    }
    Some(ConstraintRow {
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

fn not_eliminable(s: &Symbol, why: &str) -> ConstraintError {
    ConstraintError::NotEliminable(s.to_string(), why.to_string())
}

fn not_eliminable_text(label: &str, given: &[String]) -> ConstraintError {
    ConstraintError::NotEliminable(
        given.join(", "),
        format!("`{label}` involves none of those left"),
    )
}
