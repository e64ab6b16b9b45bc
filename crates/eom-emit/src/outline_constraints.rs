//! The outline of a constrained system's constraints: each relation as an
//! equation, holonomic or velocity, the ones dropped and why, and the
//! dependent speeds, chosen by `dependent` or by the engine, as functions
//! of the independent ones.

use eom_mech::constraints::{Constrained, DropReason, ImplicitSpeeds, ELIMINATION_BUDGET};

use crate::document::{prose, Block, Part};
use crate::formula::Math;
use crate::outline_system::SystemNotation;

/// The "Constraints" part, when the model has constraints.
pub(crate) fn constraints(n: &SystemNotation<'_>) -> Option<Part> {
    let c = n.derivation.model.constrained.as_ref()?;
    let mut blocks = Vec::new();
    if !c.holonomic.is_empty() {
        blocks.push(Block::text(
            "Holonomic constraints: each is differentiated, and its coordinate stays in the state (the simulator reports its residual); one linear in its coordinate, with a coefficient that cannot vanish, is solved for it in closed form, the others are kept implicit.",
        ));
        for h in &c.holonomic {
            blocks.push(prose![format!("{}:", h.label)]);
            blocks.push(Block::formula(n.scalar(&h.residual).equals(Math::zero())));
            let coordinate = Math::symbol(h.coordinate.clone());
            blocks.push(match &h.closed_form {
                Some(_) => prose!["Solved for ", coordinate.clone(), ", in closed form:",],
                None => prose![
                    "Not solved for ",
                    coordinate,
                    " in closed form (it is not linear in it, or its coefficient may vanish): kept implicit, the simulator finds it numerically.",
                ],
            });
            if let Some(q) = &h.closed_form {
                blocks.push(Block::formula(
                    Math::symbol(h.coordinate.clone()).equals(n.scalar(q)),
                ));
            }
        }
    }
    let stated: Vec<_> = c
        .velocity
        .iter()
        .filter(|v| v.derivative_of.is_none())
        .collect();
    if !stated.is_empty() {
        blocks.push(Block::text("Velocity constraints, linear in the speeds:"));
        for v in stated {
            blocks.push(prose![format!("{}:", v.label)]);
            blocks.push(Block::formula(n.scalar(&v.residual).equals(Math::zero())));
        }
    }
    dropped(c, &mut blocks);
    dependent(n, c, &mut blocks);
    Some(Part::new("Constraints", blocks))
}

fn dropped(c: &Constrained, blocks: &mut Vec<Block>) {
    for d in &c.dropped {
        let why = match d.reason {
            DropReason::Identity => "holds identically by the kinematics, and is dropped",
            DropReason::ImpliedByHolonomic => {
                "is the time derivative of the holonomic constraints, and is dropped"
            }
            DropReason::ImpliedByOtherComponents => {
                "is implied by the other components of its statement, and is dropped"
            }
        };
        blocks.push(prose![format!("{} {why}.", d.label)]);
    }
}

fn dependent(n: &SystemNotation<'_>, c: &Constrained, blocks: &mut Vec<Block>) {
    if let Some(implicit) = &c.implicit {
        return kept_implicit(n, c, implicit, blocks);
    }
    if c.dependent_speeds.is_empty() {
        return;
    }
    let names = Math::Tuple(
        c.dependent_speeds
            .iter()
            .map(|(u, _)| Math::symbol(u.clone()))
            .collect(),
    );
    blocks.push(if c.chosen_by_engine {
        prose![
            "The engine chose the dependent speeds ",
            names,
            " (for each constraint, the speed with the simplest coefficient that does not vanish; `dependent` chooses otherwise). Solved from the constraints:",
        ]
    } else {
        prose!["The dependent speeds ", names, ", solved from the constraints:"]
    });
    for (u, value) in &c.dependent_speeds {
        blocks.push(Block::formula(
            Math::symbol(u.clone()).equals(n.scalar(value)),
        ));
    }
    blocks.push(prose![
        "Every velocity below is written in the independent speeds ",
        kane_speeds(n),
        ".",
    ]);
}

/// The speeds Kane's equations are written in, as a tuple.
fn kane_speeds(n: &SystemNotation<'_>) -> Math {
    Math::Tuple(
        n.derivation
            .kane
            .speeds
            .iter()
            .map(|u| Math::symbol(u.clone()))
            .collect(),
    )
}

/// The dependent speeds named, kept implicit, and why.
fn kept_implicit(
    n: &SystemNotation<'_>,
    c: &Constrained,
    implicit: &ImplicitSpeeds,
    blocks: &mut Vec<Block>,
) {
    let names = Math::Tuple(
        c.velocity
            .iter()
            .map(|v| Math::symbol(v.eliminates.clone()))
            .collect(),
    );
    let (chosen, kept) = if c.chosen_by_engine {
        ("The engine chose the dependent speeds ", ", and keeps them")
    } else {
        ("The dependent speeds ", " are kept")
    };
    blocks.push(prose![
        chosen,
        names,
        format!(
            "{kept} implicit: eliminating them in closed form went past the budget of {ELIMINATION_BUDGET} terms per coefficient (at {} terms). The simulator solves them from the constraints in each state, and the equations of motion keep the constraints' multipliers.",
            implicit.largest_coefficient
        ),
    ]);
    blocks.push(prose![
        "Every velocity below is written in all the speeds ",
        kane_speeds(n),
        ", and Kane's equations below are those of the unconstrained system.",
    ]);
}
