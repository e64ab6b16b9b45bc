//! The equations part of a system derived by Lagrange's equations (`method
//! lagrange`): T and V, then per coordinate ∂T/∂q̇, its time derivative,
//! ∂T/∂q, ∂V/∂q, the generalized force Q of the other loads, and the
//! numbered equation; with what Kane's method says of them.

use eom_cas::Symbol;
use eom_mech::lagrange_system::{LagrangeEquations, LagrangeTerms};

use crate::document::{prose, Block, Part};
use crate::formula::{Math, Named};
use crate::outline_system::SystemNotation;

/// The parts of the equations section.
pub(crate) fn parts(n: &SystemNotation<'_>, l: &LagrangeEquations) -> Vec<Part> {
    let d = n.derivation;
    let mut intro = vec![
        Block::text(
            "Lagrange's equations, one per coordinate q: d/dt(∂T/∂q̇) − ∂T/∂q + ∂V/∂q = Q, with V the potential of gravity and Q = Σ F·∂v_P/∂q̇ + Σ Γ·∂ω/∂q̇ the generalized force of the other loads; the ideal joints' reactions do no work and are absent. From",
        ),
        Block::formula(Math::name(Named::KineticEnergy).equals(n.scalar(&d.kinetic_energy))),
        Block::formula(Math::name(Named::PotentialEnergy).equals(n.scalar(&d.potential_energy))),
    ];
    // The derivation refuses a model where Kane's disagree.
    intro.push(Block::text(
        "Kane's method agrees term by term: its generalized inertia forces are −(d/dt(∂T/∂q̇) − ∂T/∂q), and gravity's share of its active forces is −∂V/∂q.",
    ));
    let mut parts = vec![Part::new("Lagrange's equations", intro)];
    for (j, terms) in l.terms.iter().enumerate() {
        parts.push(Part::new(
            format!("Coordinate {}", crate::text::text_symbol(&terms.coordinate)),
            coordinate_blocks(n, terms, j + 1),
        ));
    }
    parts
}

fn coordinate_blocks(n: &SystemNotation<'_>, t: &LagrangeTerms, number: usize) -> Vec<Block> {
    let rate = match &t.coordinate {
        Symbol::Coord { name, .. } => Symbol::coord(name, 1),
        other => other.clone(),
    };
    let partial = |of: Named, by: &Symbol| Named::Partial {
        of: Box::new(of),
        speed: by.clone(),
    };
    let momentum = partial(Named::KineticEnergy, &rate);
    let mut blocks = vec![
        Block::formula(Math::name(momentum.clone()).equals(n.scalar(&t.momentum))),
        Block::formula(
            Math::name(Named::TimeDerivative(Box::new(momentum)))
                .equals(n.scalar(&t.momentum_rate)),
        ),
        Block::formula(
            Math::name(partial(Named::KineticEnergy, &t.coordinate))
                .equals(n.scalar(&t.kinetic_partial)),
        ),
        Block::formula(
            Math::name(partial(Named::PotentialEnergy, &t.coordinate))
                .equals(n.scalar(&t.potential_partial)),
        ),
    ];
    if !t.generalized_force.is_zero() {
        blocks.push(prose![
            "The generalized force of the loads other than gravity on ",
            Math::symbol(t.coordinate.clone()),
            ":",
        ]);
        blocks.push(Block::formula(
            Math::name(Named::GeneralizedForce(t.coordinate.clone()))
                .equals(n.scalar(&t.generalized_force)),
        ));
    }
    blocks.push(Block::result(
        n.scalar(&t.inertial_side())
            .equals(n.scalar(&t.generalized_force)),
        Some(number),
    ));
    blocks
}
