//! Lagrange's equations of a system, the formulation `method lagrange`
//! asks for: d/dt(∂T/∂q̇ⱼ) − ∂T/∂qⱼ + ∂V/∂qⱼ = Qⱼ, one per coordinate, with
//! V gravity's potential and Qⱼ the generalized forces of the other loads.
//!
//! The speeds are the rates (the lowering refuses `method lagrange` with
//! chosen speeds or constraints, which would need the multipliers), so
//! ∂v/∂q̇ⱼ is Kane's partial velocity and Qⱼ is Kane's generalized active
//! force less gravity's share. The inertia terms come from T alone, by
//! partial derivatives: an independent route to the same equations, which
//! the derivation cross-checks against Kane's term by term.

use eom_cas::{Expr, Symbol};

use crate::model::Model;

/// The terms of one coordinate's equation.
#[derive(Clone, Debug)]
pub struct LagrangeTerms {
    /// The coordinate qⱼ.
    pub coordinate: Symbol,
    /// ∂T/∂q̇ⱼ.
    pub momentum: Expr,
    /// d/dt(∂T/∂q̇ⱼ).
    pub momentum_rate: Expr,
    /// ∂T/∂qⱼ.
    pub kinetic_partial: Expr,
    /// ∂V/∂qⱼ.
    pub potential_partial: Expr,
    /// Qⱼ, the loads other than gravity.
    pub generalized_force: Expr,
}

impl LagrangeTerms {
    /// d/dt(∂T/∂q̇ⱼ) − ∂T/∂qⱼ + ∂V/∂qⱼ: the side with the accelerations,
    /// whose mass matrix ∂²T/∂q̇² is positive definite.
    pub fn inertial_side(&self) -> Expr {
        self.momentum_rate
            .sub(&self.kinetic_partial)
            .add(&self.potential_partial)
    }

    /// The equation as a residual, inertial side − Qⱼ.
    pub fn residual(&self) -> Expr {
        self.inertial_side().sub(&self.generalized_force)
    }
}

/// Lagrange's equations, one per coordinate in declaration order.
#[derive(Clone, Debug)]
pub struct LagrangeEquations {
    /// The terms of each coordinate's equation.
    pub terms: Vec<LagrangeTerms>,
}

/// Lagrange's equations from T (in the rates), V, and the generalized
/// forces of the loads other than gravity, one per coordinate.
pub fn equations(model: &Model, t: &Expr, v: &Expr, other_forces: &[Expr]) -> LagrangeEquations {
    let coordinates = model.coordinate_symbols(0);
    let rates = model.coordinate_symbols(1);
    let terms = coordinates
        .iter()
        .zip(&rates)
        .zip(other_forces)
        .map(|((q, rate), force)| {
            let momentum = t.partial(rate);
            LagrangeTerms {
                coordinate: q.clone(),
                momentum_rate: momentum.dt(),
                momentum,
                kinetic_partial: t.partial(q),
                potential_partial: v.partial(q),
                generalized_force: force.clone(),
            }
        })
        .collect();
    LagrangeEquations { terms }
}
