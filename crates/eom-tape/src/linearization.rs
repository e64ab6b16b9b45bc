//! A linearization's numbers as a tape: the first-order matrix A and the
//! terms of the nominal's conditions, compiled once into one [`Tape`] over
//! the parameters (and initial values) they mention, so that a sweep of
//! `eom stability` evaluates straight-line floating-point code at each
//! value instead of walking the exact expressions (eom-mech's
//! `Linearization::eigenvalues_at`, which re-reads every polynomial and
//! looks every symbol up by name at every call).
//!
//! The entries are built by the same extraction as the `Params`
//! constructor's constants (`constants::parameter_tape`), so entries that
//! share a subexpression (`C w / A` in several places of the sleeping
//! top's A) compute it once. What the numbers then mean (the conditions'
//! tolerance, the eigenvalues, the zero roots left out, the verdict) stays
//! eom-mech's: [`LinearizationTape::evaluate`] returns the values that
//! `Linearization::check_conditions` and `Linearization::spectrum` take.

use eom_cas::Symbol;
use eom_mech::linearize::Linearization;

use crate::constants::{parameter_tape, Derived};
use crate::dag::{Leaf, Tape};
use crate::program::SINGULAR_TOLERANCE;

/// A linearization's A and condition terms over its inputs.
#[derive(Clone, Debug)]
pub struct LinearizationTape {
    /// The inputs, in the order [`LinearizationTape::evaluate`] reads
    /// them: every parameter and initial value the entries mention, in
    /// order of first appearance (A row by row, then the conditions).
    pub symbols: Vec<Symbol>,
    /// Outputs: A row by row (`order²` values), then every condition's
    /// terms, condition by condition.
    pub tape: Tape,
    /// The order of A.
    pub order: usize,
    /// How many terms each condition has.
    pub condition_terms: Vec<usize>,
}

/// Compiles `l`'s A and condition terms.
pub fn linearization_tape(l: &Linearization) -> LinearizationTape {
    let conditions = l.condition_terms();
    let entries: Vec<&eom_cas::Expr> = l
        .first_order
        .iter()
        .flatten()
        .chain(conditions.iter().flatten())
        .collect();
    let mut symbols: Vec<Symbol> = Vec::new();
    for e in &entries {
        for s in e.symbols() {
            // π is a literal of the tape, not an input.
            if s != Symbol::Pi && !symbols.contains(&s) {
                symbols.push(s);
            }
        }
    }
    let derived: Vec<Derived> = entries
        .iter()
        .map(|e| Derived::Constant((*e).clone()))
        .collect();
    let (dag, outputs) = parameter_tape(&symbols, &derived);
    LinearizationTape {
        symbols,
        tape: Tape {
            dag,
            outputs,
            guards: Vec::new(),
        },
        order: l.first_order.len(),
        condition_terms: conditions.iter().map(Vec::len).collect(),
    }
}

impl LinearizationTape {
    /// A (row by row, `order²` values) and each condition's terms at
    /// `inputs` (one value per [`LinearizationTape::symbols`]); `scratch`
    /// holds the tape's nodes between calls, so a sweep allocates once.
    pub fn evaluate(&self, inputs: &[f64], scratch: &mut Vec<f64>) -> (Vec<f64>, Vec<Vec<f64>>) {
        let input = |leaf: Leaf| match leaf {
            Leaf::Parameter(i) => inputs[i],
            other => unreachable!("a linearization's tape reads no {other:?}"),
        };
        self.tape
            .evaluate(&input, SINGULAR_TOLERANCE, scratch)
            .expect("a linearization's tape has no guards");
        let mut values = self.tape.outputs.iter().map(|o| scratch[o.index()]);
        let matrix: Vec<f64> = values.by_ref().take(self.order * self.order).collect();
        let conditions = self
            .condition_terms
            .iter()
            .map(|&k| values.by_ref().take(k).collect())
            .collect();
        (matrix, conditions)
    }
}
