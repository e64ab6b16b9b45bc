//! The outline of questions 4 and 5 and of what follows them: the
//! projected equations of motion (a projection that is a first integral
//! written as the integral, as the exam's (1) and (3)), the first
//! integrals, the reactions, the approximations and steady motions, the
//! solved form and the cross-checks.
//!
//! Equation numbers run through the document: the projections first, then
//! the reactions, as the exam numbers (1)–(6).

use eom_cas::Expr;
use eom_frames::UnitVector;
use eom_mech::approximation::{ApproximateSystem, RootCondition, SteadyMotion};
use eom_mech::checks::{Answers, CheckOutcome, Discrepancy};
use eom_mech::integrals::{FirstIntegral, Imposed, Origin};
use eom_mech::model::Quantity;
use eom_mech::moment_unknowns::MomentUnknowns;
use eom_mech::reactions::Reactions;

use crate::document::{basis_words, prose, Block, Inline, Part};
use crate::formula::{Math, Named, Notation, Relation};

fn unit(n: &Notation<'_>, e: UnitVector) -> Math {
    Math::UnitVector(n.unit_name(e))
}

/// The number of the equation projected on `axis`.
fn equation_number(n: &Notation<'_>, axis: UnitVector) -> Option<usize> {
    n.derivation
        .equations
        .iter()
        .position(|e| e.axis == axis)
        .map(|i| i + 1)
}

/// The first integral a projection gives, if it gives one.
fn integral_of<'d>(n: &Notation<'d>, axis: UnitVector) -> Option<&'d FirstIntegral> {
    n.derivation
        .integrals
        .iter()
        .find(|i| i.origin == Origin::Projection(axis))
}

fn momentum(n: &Notation<'_>) -> Math {
    Math::name(Named::AngularMomentum(
        n.derivation.point_name().to_string(),
    ))
}

/// `H_O·X` projected and `M_O·X`, for the general statement.
fn projection_rule(n: &Notation<'_>) -> Math {
    let point = n.derivation.point_name().to_string();
    let x = || Math::name(Named::Vector("X".into()));
    let actions = Math::name(Named::ActionMoment(point.clone())).dot(x());
    if n.derivation.kinetics.moment_is_derivative {
        let h = momentum(n);
        Math::Difference(
            Box::new(Math::RateOf(Box::new(h.clone().dot(x())))),
            Box::new(x().rate().dot(h)),
        )
        .equals(actions)
    } else {
        Math::name(Named::DynamicMoment(point))
            .dot(x())
            .equals(actions)
    }
}

/// The projected equations, in the exam's form.
pub(crate) fn equations(n: &Notation<'_>) -> Part {
    let d = n.derivation;
    if d.equations.is_empty() {
        return Part::new("Projections of the moment equation", Vec::new());
    }
    let axes: Vec<Math> = d.equations.iter().map(|e| unit(n, e.axis)).collect();
    let mut blocks = vec![
        prose![
            format!(
                "The FTD, dynamic screw = action screw, resolved at {}: its moment projected on ",
                d.point_name()
            ),
            Math::name(Named::Vector("X".into())).equals(Math::List(axes)),
            " gives one equation per coordinate, free of the reactions,",
        ],
        Block::formula(projection_rule(n)),
    ];
    for (i, eq) in d.equations.iter().enumerate() {
        let number = Some(i + 1);
        let axis = unit(n, eq.axis);
        if d.kinetics.moment_is_derivative {
            blocks.push(prose![format!("FTD projected on "), axis.clone(), ":"]);
            let rate = Math::RateOf(Box::new(n.scalar(&eq.momentum)));
            let left = if eq.transport.is_zero() {
                rate
            } else {
                Math::Difference(Box::new(rate), Box::new(n.scalar(&eq.transport)))
            };
            blocks.push(Block::formula(left.equals(n.scalar(&eq.actions))));
        }
        match integral_of(n, eq.axis) {
            Some(integral) => {
                blocks.push(prose![
                    "so ",
                    momentum(n).dot(axis),
                    " is a first integral:",
                ]);
                blocks.push(Block::result(
                    n.scalar(&integral.expression).equals(Math::Constant),
                    number,
                ));
            }
            None => {
                if !d.kinetics.moment_is_derivative {
                    blocks.push(prose!["Projected on ", axis, ":"]);
                }
                blocks.push(Block::result(
                    n.scalar(&eq.dynamic).equals(n.scalar(&eq.actions)),
                    number,
                ));
            }
        }
    }
    Part::new("Projections of the moment equation", blocks)
}

fn verified_words(i: &FirstIntegral) -> &'static str {
    if i.verified {
        "verified: its time derivative vanishes once the solved accelerations are substituted"
    } else {
        "not verified: its time derivative does not vanish on the solved motion"
    }
}

fn integral_block(n: &Notation<'_>, i: &FirstIntegral) -> Vec<Block> {
    let value = n.scalar(&i.expression);
    match &i.origin {
        Origin::Projection(axis) => {
            let number = equation_number(n, *axis)
                .map(|k| format!(", equation ({k})"))
                .unwrap_or_default();
            vec![
                prose![
                    "From the projection on ",
                    unit(n, *axis),
                    format!("{number}; {}:", verified_words(i)),
                ],
                Block::result(value.equals(Math::Constant), None),
            ]
        }
        Origin::Jacobi => {
            let energy = &n.derivation.energy;
            let motions = imposed_words(&energy.imposed);
            // The loads that work are those that keep the imposed motion up
            // (a motor torque on the turned frame): named, as that upkeep.
            let other_loads = match energy.working_loads.as_slice() {
                [] => "every other load derives from V or does no work".to_string(),
                upkeep => {
                    let named = with_article(upkeep);
                    format!(
                        "{} only {} it up, every other load derives from V or does no work",
                        and_list(&named),
                        if named.len() == 1 { "keeps" } else { "keep" }
                    )
                }
            };
            vec![
                prose![
                    "Jacobi's integral h, the sum of each rate times the partial derivative of the Lagrangian ",
                    lagrangian(n).equals(kinetic_minus_potential()),
                    " with respect to it, minus ",
                    lagrangian(n),
                    format!(
                        ": {motions} (its upkeep does no virtual work), {other_loads}, and "
                    ),
                    lagrangian(n),
                    format!(" has no explicit time; {}:", verified_words(i)),
                ],
                Block::result(
                    Math::name(Named::Jacobi)
                        .equals(value)
                        .equals(Math::Constant),
                    None,
                ),
            ]
        }
        Origin::Energy => {
            let energy = Math::Sum(vec![
                Math::name(Named::KineticEnergy),
                Math::name(Named::PotentialEnergy),
            ]);
            vec![
                Block::text(format!(
                    "The energy, since every load outside V does no work; {}:",
                    verified_words(i)
                )),
                Block::result(energy.equals(value).equals(Math::Constant), None),
            ]
        }
    }
}

/// "the rotation of a (at a constant rate) is imposed as a function of
/// time", "the rotation of a and the motion of P are imposed …".
fn imposed_words(imposed: &[Imposed]) -> String {
    let names: Vec<String> = imposed
        .iter()
        .map(|m| match m {
            Imposed::Rotation {
                frame,
                constant_rate: true,
            } => format!("the rotation of {frame} (at a constant rate)"),
            Imposed::Rotation { frame, .. } => format!("the rotation of {frame}"),
            Imposed::Point(p) => format!("the motion of {p}"),
        })
        .collect();
    let verb = if names.len() == 1 { "is" } else { "are" };
    format!("{} {verb} imposed as a function of time", and_list(&names))
}

/// Loads as prose names them: "the motor", "the joint at O".
fn with_article(loads: &[String]) -> Vec<String> {
    loads.iter().map(|l| format!("the {l}")).collect()
}

/// The Lagrangian's name: ℒ when a parameter is named L, so that the two
/// never read alike.
fn lagrangian(n: &Notation<'_>) -> Math {
    let script = n.derivation.model.parameters.iter().any(|p| p.name == "L");
    Math::name(Named::Lagrangian { script })
}

/// `T − V`.
fn kinetic_minus_potential() -> Math {
    Math::Difference(
        Box::new(Math::name(Named::KineticEnergy)),
        Box::new(Math::name(Named::PotentialEnergy)),
    )
}

/// "a", "a and b", "a, b and c".
pub(crate) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// "The kinetic energy and the potential energy of gravity and push:".
fn potential_words(conservative: &[String]) -> String {
    match conservative {
        [] => "The kinetic energy (no load has a potential):".into(),
        [one] => format!("The kinetic energy and the potential energy of {one}:"),
        [rest @ .., last] => format!(
            "The kinetic energy and the potential energy of {} and {last}:",
            rest.join(", ")
        ),
    }
}

/// The energies and every first integral found.
pub(crate) fn integrals(n: &Notation<'_>) -> Part {
    let d = n.derivation;
    let energy = &d.energy;
    let mut blocks = vec![
        Block::text(potential_words(&energy.conservative_loads)),
        Block::formula(Math::name(Named::KineticEnergy).equals(n.scalar(&energy.kinetic))),
        Block::formula(Math::name(Named::PotentialEnergy).equals(n.scalar(&energy.potential))),
    ];
    // The loads by name, then the motions imposed as functions of time,
    // whose upkeep (a load the model does not list) works.
    let mut working = with_article(&energy.working_loads);
    working.extend(energy.imposed.iter().map(|m| match m {
        Imposed::Rotation { frame, .. } => {
            format!("the rotation of {frame}, imposed as a function of time,")
        }
        Imposed::Point(p) => format!("the motion of {p}, imposed as a function of time,"),
    }));
    if !working.is_empty() {
        let verb = if working.len() == 1 { "does" } else { "do" };
        blocks.push(Block::text(format!(
            "The energy is not conserved: {} {verb} work.",
            and_list(&working)
        )));
    }
    if d.integrals.is_empty() {
        blocks.push(Block::text("No first integral was found."));
    }
    for i in &d.integrals {
        blocks.extend(integral_block(n, i));
    }
    Part::new("Energy and first integrals", blocks)
}

/// The reaction components, numbered after the equations, then the
/// unknowns that projections of the moment equation solve.
pub(crate) fn reactions(n: &Notation<'_>) -> Part {
    let d = n.derivation;
    if d.reactions.is_none() && d.moment_unknowns.is_none() {
        return Part::new(
            "Reaction components",
            vec![Block::text("The model has no unknowns.")],
        );
    }
    let mut blocks = Vec::new();
    let mut number = d.equations.len() + 1;
    if let Some(r) = &d.reactions {
        blocks.extend(resultant_reactions(n, r, number));
        number += r.values.len();
    }
    if let Some(m) = &d.moment_unknowns {
        blocks.extend(moment_unknowns(n, m, number));
    }
    Part::new("Reaction components", blocks)
}

fn resultant_reactions(n: &Notation<'_>, r: &Reactions, first: usize) -> Vec<Block> {
    let d = n.derivation;
    let center = d.model.point_name(d.model.body().center).to_string();
    let mut sentence = vec![
        Inline::Text("From the resultant of the FTD, ".into()),
        Inline::Math(
            Math::Juxtapose(vec![
                n.scalar(&d.model.body().mass),
                Math::name(Named::Acceleration(center)),
            ])
            .equals(Math::name(Named::ActionResultant)),
        ),
        Inline::Text(", projected on the basis ".into()),
    ];
    sentence.extend(basis_words(n, r.basis));
    sentence.push(Inline::Text(":".into()));
    let mut blocks = vec![Block::Prose(sentence)];
    for (i, (unknown, value)) in r.values.iter().enumerate() {
        blocks.push(Block::result(
            Math::symbol(unknown.clone()).equals(n.scalar(value)),
            Some(first + i),
        ));
    }
    blocks
}

/// The projections that hold unknowns (a motor torque's), then what they
/// give.
fn moment_unknowns(n: &Notation<'_>, m: &MomentUnknowns, first: usize) -> Vec<Block> {
    let axes: Vec<Math> = m.equations.iter().map(|e| unit(n, e.axis)).collect();
    let unknowns: Vec<Math> = m
        .values
        .iter()
        .map(|(u, _)| Math::symbol(u.clone()))
        .collect();
    // One unknown alone on the actions' side (a motor torque along the
    // axis) is its own solution: printed once, numbered.
    if let ([eq], [(unknown, value)]) = (m.equations.as_slice(), m.values.as_slice()) {
        if eq.actions == Expr::symbol(unknown.clone()) {
            return vec![
                prose![
                    "The moment equation projected on ",
                    unit(n, eq.axis),
                    " holds ",
                    Math::symbol(unknown.clone()),
                    " alone on its right side:",
                ],
                Block::result(
                    Math::symbol(unknown.clone()).equals(n.scalar(value)),
                    Some(first),
                ),
            ];
        }
    }
    let mut blocks = vec![prose![
        "The moment equation projected on ",
        Math::List(axes),
        ", which holds ",
        Math::List(unknowns),
        ", solved for it:",
    ]];
    for eq in &m.equations {
        blocks.push(Block::formula(
            n.scalar(&eq.dynamic).equals(n.scalar(&eq.actions)),
        ));
    }
    for (i, (unknown, value)) in m.values.iter().enumerate() {
        blocks.push(Block::result(
            Math::symbol(unknown.clone()).equals(n.scalar(value)),
            Some(first + i),
        ));
    }
    blocks
}

fn nonzero(n: &Notation<'_>, e: &Expr) -> Math {
    n.scalar(e).related(Relation::NotEqual, Math::zero())
}

/// `approximate H(O) = …` replaces H, so the moment is its derivative.
fn approximate_moment_name(n: &Notation<'_>, index: usize) -> Math {
    let point = n.derivation.point_name().to_string();
    match n
        .derivation
        .model
        .approximations
        .get(index)
        .map(|a| &a.quantity)
    {
        Some(Quantity::AngularMomentum(p, _)) => Math::name(Named::AngularMomentum(
            n.derivation.model.point_name(*p).to_string(),
        ))
        .rate(),
        _ => Math::name(Named::DynamicMoment(point)),
    }
}

fn approximation(n: &Notation<'_>, index: usize, a: &ApproximateSystem) -> Part {
    let mut blocks = vec![
        Block::text(format!("With `{}`, the dynamic moment becomes:", a.label)),
        Block::formula(
            approximate_moment_name(n, index)
                .related(Relation::Approximately, n.vector(&a.dynamic_moment)),
        ),
    ];
    let mut sentence = vec![Inline::Text(
        "The moment equation, projected on the basis ".into(),
    )];
    sentence.extend(basis_words(n, a.basis));
    sentence.push(Inline::Text(", is replaced by".into()));
    blocks.push(Block::Prose(sentence));
    blocks.push(Block::formula(Math::System(
        a.equations
            .iter()
            .map(|e| n.scalar(&e.dynamic).equals(n.scalar(&e.actions)))
            .collect(),
    )));
    if !a.solution.is_empty() {
        let mut sentence: Vec<Inline> = vec!["which gives".into()];
        if !a.assumptions.is_empty() {
            sentence.push(", assuming ".into());
            sentence.push(Inline::Math(Math::List(
                a.assumptions.iter().map(|e| nonzero(n, e)).collect(),
            )));
        }
        sentence.push(":".into());
        blocks.push(Block::Prose(sentence));
        let facts = a
            .solution
            .iter()
            .map(|(x, v)| Math::symbol(x.clone()).equals(n.scalar(v)))
            .collect();
        blocks.push(Block::result(Math::Facts(facts), None));
    }
    if !a.unsolved.is_empty() {
        blocks.push(Block::text("Left unsolved:"));
        blocks.push(Block::formula(Math::System(
            a.unsolved
                .iter()
                .map(|e| n.scalar(e).equals(Math::zero()))
                .collect(),
        )));
    }
    Part::new(format!("Approximation {}", index + 1), blocks)
}

fn steady_motion(n: &Notation<'_>, s: &SteadyMotion) -> Vec<Block> {
    let mut blocks = Vec::new();
    if s.impossible && s.relation.as_rational().is_some() {
        blocks.push(Block::text(
            "An equation of motion cannot hold with every acceleration zero: there is no steady motion.",
        ));
        return blocks;
    }
    if s.impossible {
        // What is left (a torque Γ = 0, or sin θ = 0) holds for some
        // values: say so rather than that there is no steady motion.
        blocks.push(prose![
            "With every acceleration zero, an equation of motion leaves ",
            Inline::Math(n.scalar(&s.relation).equals(Math::zero())),
            ": there is no steady motion unless it holds.",
        ]);
        return blocks;
    }
    let mut sentence: Vec<Inline> = vec!["An equation of motion becomes".into()];
    if !s.assumptions.is_empty() {
        sentence.push(", dividing by ".into());
        sentence.push(Inline::Math(Math::List(
            s.assumptions.iter().map(|e| nonzero(n, e)).collect(),
        )));
    }
    sentence.push(":".into());
    blocks.push(Block::Prose(sentence));
    blocks.push(Block::formula(n.scalar(&s.relation).equals(Math::zero())));
    for root in &s.roots {
        let words = match &root.condition {
            RootCondition::Always => prose!["A root:"],
            RootCondition::NonZero(b) => prose!["A root, where ", Inline::Math(nonzero(n, b)), ":"],
            RootCondition::Slow(b) if b.as_rational().is_some() => prose![
                "Its slow root, written so that it holds also when the leading coefficient vanishes:"
            ],
            RootCondition::Slow(b) => prose![
                "Its slow root, written so that it holds also when the leading coefficient vanishes while ",
                Inline::Math(n.scalar(b).related(Relation::Greater, Math::zero())),
                ":"
            ],
            RootCondition::Fast(a) if s.slow_root.is_some() => {
                prose!["Its fast root, where ", Inline::Math(nonzero(n, a)), ":"]
            }
            RootCondition::Fast(a) => prose!["A root, where ", Inline::Math(nonzero(n, a)), ":"],
            RootCondition::AtLeast(left, right) => prose![
                "A configuration, which exists when ",
                Inline::Math(n.scalar(left).related(Relation::AtLeast, n.scalar(right))),
                ":"
            ],
        };
        blocks.push(words);
        blocks.push(Block::result(
            n.scalar(&root.of).equals(n.scalar(&root.value)),
            None,
        ));
    }
    if let Some((left, right)) = &s.real_when {
        let words = if s.roots.len() > 1 {
            "They are real when"
        } else {
            "It is real when"
        };
        blocks.push(Block::text(words));
        blocks.push(Block::formula(
            n.scalar(left).related(Relation::AtLeast, n.scalar(right)),
        ));
    }
    blocks
}

/// Each approximation, then the exact steady motions.
pub(crate) fn approximations(n: &Notation<'_>) -> Vec<Part> {
    let d = n.derivation;
    let mut parts: Vec<Part> = d
        .approximations
        .iter()
        .enumerate()
        .map(|(i, a)| approximation(n, i, a))
        .collect();
    let mut blocks = Vec::new();
    if !d.steady_motions.is_empty() {
        blocks.push(Block::text(
            "With every acceleration zero and every angle the equations contain held fixed:",
        ));
    }
    for s in &d.steady_motions {
        blocks.extend(steady_motion(n, s));
    }
    parts.push(Part::new("Steady motions", blocks));
    if parts.iter().all(|p| p.blocks.is_empty()) {
        parts.insert(
            0,
            Part::new(
                "Approximations",
                vec![Block::text(
                    "The model states no approximation and has no steady motion.",
                )],
            ),
        );
    }
    parts
}

fn column<D: Answers>(n: &Notation<'_, D>, entries: &[Expr]) -> Math {
    Math::Matrix {
        rows: entries.iter().map(|e| vec![n.shape(e)]).collect(),
        basis: None,
    }
}

fn singular_configurations<D: Answers>(n: &Notation<'_, D>) -> Vec<Block> {
    let s = n.derivation.solved();
    if s.singularities().is_empty() {
        return Vec::new();
    }
    let mut blocks = vec![Block::text(
        "The mass matrix is singular where a factor of its determinant vanishes:",
    )];
    for singularity in s.singularities() {
        let vanishes = n.scalar(&singularity.factor).equals(Math::zero());
        blocks.push(Block::formula(match &singularity.zeros {
            Some((q, zeros)) => Math::Labeled(
                Box::new(vanishes),
                Box::new(
                    Math::symbol(q.clone())
                        .equals(Math::List(zeros.iter().map(|z| n.scalar(z)).collect())),
                ),
            ),
            None => vanishes,
        }));
    }
    blocks
}

/// Why a solved form beyond three speeds stops at M and f.
const NUMERIC_SOLVE: &str = "With more than three speeds the accelerations are not written out (Cramer's numerators grow like n!). The mass matrix is symmetric, and positive definite wherever the kinetic energy is: the simulator and the generated code solve for the accelerations by Cholesky in each state. The first integrals and the checks are decided in exact arithmetic at three random states (M and f evaluated in the integers modulo a 61-bit prime and solved there): an expression that is not zero vanishes at all three only with a negligible probability (Schwartz and Zippel's bound).";

/// How a solved form with the velocity constraints kept implicit is
/// solved.
const WITH_MULTIPLIERS: &str = "M and f are those of the unconstrained system, over every speed. With the velocity constraints B u + b = 0 kept implicit, the motion is M u̇ = f + Bᵀλ together with B u̇ = −(Ḃ u + ḃ), λ the constraints' multipliers (the contact forces). The simulator solves the dependent speeds from B u + b = 0 and this system for u̇ and λ in each state, with Ḃ u + ḃ differentiated forward. The first integrals and the checks are decided in exact arithmetic at three random states where the dependent speeds solve the constraints (the same system solved in the integers modulo a 61-bit prime): an expression that is not zero vanishes at all three only with a negligible probability (Schwartz and Zippel's bound).";

/// M(q)·q̈ = f(q, q̇), the accelerations and the singular configurations.
pub(crate) fn solved<D: Answers>(n: &Notation<'_, D>) -> Part {
    let s = n.derivation.solved();
    let rates: Vec<Math> = s
        .accelerations_of
        .iter()
        .cloned()
        .map(Math::symbol)
        .collect();
    let mut blocks = vec![
        prose![
            "The equations of motion are linear in the accelerations ",
            Math::Tuple(rates),
            ": mass matrix times accelerations equals forcing, with",
        ],
        Block::formula(Math::name(Named::MassMatrix).equals(Math::Matrix {
            rows: n.matrix_rows(&s.mass_matrix),
            basis: None,
        })),
        Block::formula(Math::name(Named::Forcing).equals(column(n, &s.forcing))),
    ];
    match s.cramer.as_ref() {
        Some(cramer) => {
            blocks.push(Block::formula(
                Math::name(Named::Determinant).equals(n.scalar(&cramer.determinant)),
            ));
            blocks.push(Block::text(
                "Where the determinant is not zero, the accelerations:",
            ));
            for (q, value) in s.accelerations_of.iter().zip(&cramer.accelerations) {
                blocks.push(Block::result(
                    Math::symbol(q.clone()).equals(n.scalar(value)),
                    None,
                ));
            }
        }
        None if s.constraint.is_some() => blocks.push(Block::text(WITH_MULTIPLIERS)),
        None => blocks.push(Block::text(NUMERIC_SOLVE)),
    }
    blocks.extend(singular_configurations(n));
    let heading = match s.cramer {
        Some(_) => "Mass matrix, forcing and accelerations",
        None => "Mass matrix and forcing",
    };
    Part::new(heading, blocks)
}

/// The Lagrange cross-check and the model's `check` statements.
pub(crate) fn checks(n: &Notation<'_>) -> Part {
    let d = n.derivation;
    let agreement = if d.lagrange.agrees {
        "give the same accelerations as the FTD."
    } else {
        "do not give the same accelerations as the FTD."
    };
    let conservative = match d.energy.conservative_loads.as_slice() {
        [] => "gravity".to_string(),
        loads => and_list(loads),
    };
    let mut blocks = vec![prose![
        "Lagrange's equations, from ",
        lagrangian(n).equals(kinetic_minus_potential()),
        format!(" and the generalized forces of the loads other than {conservative}, {agreement}"),
    ]];
    blocks.extend(d.checks.iter().flat_map(|c| check_outcome(n, c)));
    Part::new("Checks", blocks)
}

/// A `check` statement's outcome; when the sides differ, their difference
/// presented, which side is subtracted from which, and their ratio when it
/// is a number.
pub(crate) fn check_outcome<D: Answers>(n: &Notation<'_, D>, c: &CheckOutcome) -> Vec<Block> {
    let statement = format!("`{}` (line {})", c.label, c.line);
    let Some(discrepancy) = &c.discrepancy else {
        let outcome = match (&c.holds, &c.reason) {
            (true, _) => "holds".to_string(),
            (false, Some(why)) => format!("fails: {why}"),
            (false, None) => "fails".to_string(),
        };
        return vec![Block::text(format!("{statement} {outcome}."))];
    };
    let difference = n.value(&discrepancy.difference);
    let mut blocks = vec![
        Block::text(format!("{statement} fails: {}", Discrepancy::SUBTRACTED)),
        Block::formula(difference),
    ];
    if let Some(ratio) = discrepancy.ratio_words() {
        blocks.push(Block::text(format!("that is, {ratio}.")));
    }
    blocks
}
