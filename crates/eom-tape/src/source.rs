//! What a program is compiled from: the parts of a derivation that hold
//! numbers, whether a single body's ([`Derivation`]) or a system's
//! ([`SystemDerivation`]).

use eom_cas::{Expr, Symbol};
use eom_mech::solved::SolvedForm;
use eom_mech::{Derivation, Model, SystemDerivation};

/// The parts of a derivation that [`program`](crate::program) compiles
/// and a simulator evaluates: the model, the solved form M(q)·q̈ = f, the
/// unknowns' values, the first integrals, and T and V.
pub trait Solution {
    /// The model derived.
    fn model(&self) -> &Model;
    /// M(q), f(q, q̇), det M and q̈.
    fn solved(&self) -> &SolvedForm;
    /// Each unknown with its value in q and q̇ (q̈ possibly among them,
    /// replaced by the solved accelerations when evaluated), in the
    /// model's declaration order; `None` when nothing solves for them.
    fn reactions(&self) -> Option<Vec<(&Symbol, &Expr)>>;
    /// The first integrals' expressions, in the order the documents list
    /// them.
    fn integrals(&self) -> Vec<&Expr>;
    /// T.
    fn kinetic_energy(&self) -> &Expr;
    /// V.
    fn potential_energy(&self) -> &Expr;
}

impl Solution for Derivation {
    fn model(&self) -> &Model {
        &self.model
    }

    fn solved(&self) -> &SolvedForm {
        &self.solved
    }

    fn reactions(&self) -> Option<Vec<(&Symbol, &Expr)>> {
        let values = self.solved_unknowns();
        (!values.is_empty()).then_some(values)
    }

    fn integrals(&self) -> Vec<&Expr> {
        self.integrals.iter().map(|i| &i.expression).collect()
    }

    fn kinetic_energy(&self) -> &Expr {
        &self.energy.kinetic
    }

    fn potential_energy(&self) -> &Expr {
        &self.energy.potential
    }
}

impl Solution for SystemDerivation {
    fn model(&self) -> &Model {
        &self.model
    }

    fn solved(&self) -> &SolvedForm {
        &self.solved
    }

    /// Every joint's unknowns, put back in the order of the model's
    /// `unknowns` statement.
    fn reactions(&self) -> Option<Vec<(&Symbol, &Expr)>> {
        let mut values: Vec<(&Symbol, &Expr)> = self
            .reactions
            .iter()
            .flat_map(|j| j.values.iter().map(|(s, v)| (s, v)))
            .collect();
        if values.is_empty() {
            return None;
        }
        let declared = self.model.unknown_symbols();
        values.sort_by_key(|(s, _)| declared.iter().position(|d| d == *s));
        Some(values)
    }

    fn integrals(&self) -> Vec<&Expr> {
        self.integrals.iter().map(|i| &i.value).collect()
    }

    fn kinetic_energy(&self) -> &Expr {
        &self.kinetic_energy
    }

    fn potential_energy(&self) -> &Expr {
        &self.potential_energy
    }
}
