//! The outline of a system's derivation (several bodies, Kane's method),
//! in the same sections and vocabulary as a single body's: per body its
//! kinematics and screws, the loads, Kane's equations with the partial
//! velocities that form them, the energy and first integrals, the joints'
//! reactions from their isolations, and the solved form. The text and
//! LaTeX printers print it as they print a single body's.

use eom_cas::Symbol;
use eom_mech::isolation::IsolatedEquations;
use eom_mech::system::{IntegralOrigin, JointPointMotion, SystemBody, SystemDerivation};
use eom_mech::PointId;

use crate::document::{prose, Block, Inline, Outline, Part, SectionOutline};
use crate::formula::{Math, Named, Notation};
use crate::options::{DocumentOptions, Section};
use crate::outline_constraints;
use crate::outline_lagrange;
use crate::outline_linearization;
use crate::outline_motion;

pub(crate) type SystemNotation<'d> = Notation<'d, SystemDerivation>;

fn point(n: &SystemNotation<'_>, p: PointId) -> String {
    n.derivation.model.point_name(p).to_string()
}

/// The outline of a system's derivation, or of one of its sections.
pub(crate) fn system_outline(d: &SystemDerivation, options: &DocumentOptions) -> Outline {
    let cycles = principal_cycles(d);
    let n = Notation::new(d, options.basis)
        .reading_single_bases_in_order()
        .with_cycles(&cycles);
    // A system's document has the exam's sections but the approximations
    // (its steady motions are found by linearizing): numbered without it.
    let numbered: Vec<Section> = Section::ALL
        .into_iter()
        .filter(|s| *s != Section::Approximations)
        .collect();
    let sections = Section::ALL
        .into_iter()
        .filter(|s| s.is_selected(options.only))
        .map(|section| SectionOutline {
            section,
            number: section.number_among(&numbered),
            parts: parts_of(&n, section, options.only)
                .into_iter()
                .filter(|p| !p.blocks.is_empty())
                .collect(),
        })
        .filter(|s| !s.parts.is_empty())
        .collect();
    Outline {
        title: d.model.title.clone(),
        sections,
    }
}

/// The principal moments of every body whose inertia is diag(A, B, C) of
/// three parameters: their differences read in the cycle of the body's
/// axes, as Euler's equations write them (A ẇ₁ − (B − C) w₂ w₃ = 0, and
/// B ẇ₂ − (C − A) w₃ w₁, C ẇ₃ − (A − B) w₁ w₂).
fn principal_cycles(d: &SystemDerivation) -> Vec<[&str; 3]> {
    d.model
        .bodies
        .iter()
        .filter_map(|b| {
            let m = &b.inertia.matrix;
            let off_diagonal = (0..3).all(|i| (0..3).all(|j| i == j || m[i][j].is_zero()));
            let name = |i: usize| match m[i][i].as_symbol() {
                Some(Symbol::Param(n)) => Some(n.as_str()),
                _ => None,
            };
            off_diagonal
                .then(|| Some([name(0)?, name(1)?, name(2)?]))
                .flatten()
        })
        .collect()
}

fn parts_of(n: &SystemNotation<'_>, section: Section, only: Option<Section>) -> Vec<Part> {
    let d = n.derivation;
    match section {
        Section::Kinematics => speeds(n)
            .into_iter()
            .chain(outline_constraints::constraints(n))
            .chain(d.bodies.iter().map(|b| body_kinematics(n, b)))
            .collect(),
        Section::Kinetics => d.bodies.iter().map(|b| body_kinetics(n, b)).collect(),
        Section::Actions => vec![actions(n)],
        Section::Equations => match (&d.lagrange, &d.newton_euler) {
            (Some(l), _) => outline_lagrange::parts(n, l),
            (None, Some(isolations)) => newton_euler(n, isolations),
            (None, None) => kane(n),
        }
        .into_iter()
        .chain(isolations(n))
        .collect(),
        Section::Integrals => vec![integrals(n)],
        Section::Reactions => vec![reactions(n)],
        Section::Approximations => Vec::new(),
        Section::Solved => vec![solved(n), checks(n)],
        Section::Linearization => {
            outline_linearization::parts(n, &d.linearizations, only.is_some())
        }
    }
}

fn body_heading(b: &SystemBody) -> String {
    match b.frame {
        Some(_) => format!("Body {}", b.name),
        None => format!("Particle {}", b.name),
    }
}

fn omega_name(n: &SystemNotation<'_>, b: &SystemBody) -> Option<Named> {
    let frame = b.frame?;
    Some(Named::FrameAngularVelocity {
        frame: n.frame_name(frame),
        referential: n.frame_name(n.tree().referential()),
    })
}

/// The chosen speeds, and the rates they give (the kinematic differential
/// equations), when the model chooses them.
fn speeds(n: &SystemNotation<'_>) -> Option<Part> {
    let speeds = n.derivation.model.speeds.as_ref().filter(|s| s.chosen)?;
    let mut blocks = vec![Block::text(
        "The generalized speeds, linear in the coordinates' rates:",
    )];
    for (u, d) in speeds.all_symbols(0).into_iter().zip(&speeds.definitions) {
        blocks.push(Block::formula(
            Math::symbol(u).equals(n.scalar(&d.definition)),
        ));
    }
    blocks.push(Block::text(
        "Solved for the rates, the kinematic differential equations:",
    ));
    for (q, rate) in n
        .derivation
        .model
        .coordinate_symbols(1)
        .into_iter()
        .zip(&speeds.rates)
    {
        blocks.push(Block::formula(Math::symbol(q).equals(n.scalar(rate))));
    }
    let vanishing: Vec<Math> = speeds
        .determinant_factors
        .factors
        .iter()
        .filter(|(_, k)| *k > 0)
        .map(|(p, _)| n.scalar(&eom_cas::Expr::from_poly(p.clone())))
        .collect();
    match vanishing.len() {
        0 => {}
        1 => blocks.push(prose![
            "The speeds determine the rates except where ",
            vanishing.into_iter().next().expect("one"),
            " vanishes.",
        ]),
        _ => blocks.push(prose![
            "The speeds determine the rates except where one of these vanishes: ",
            Math::Tuple(vanishing),
            ".",
        ]),
    }
    Some(Part::new("Generalized speeds", blocks))
}

fn body_kinematics(n: &SystemNotation<'_>, b: &SystemBody) -> Part {
    let motion = &b.motion;
    let mut blocks = Vec::new();
    if let Some(omega) = omega_name(n, b) {
        blocks.push(Block::text(if n.derivation.model.speeds.is_some() {
            "Its angular velocity, the sum of the rotation rates down its chain of frames, written in the speeds:"
        } else {
            "Its angular velocity, the sum of the rotation rates down its chain of frames:"
        }));
        blocks.push(Block::formula(
            Math::name(omega).equals(n.vector(&motion.omega)),
        ));
    }
    blocks.push(prose![format!(
        "The velocity and acceleration of {}, time derivatives of its position from a fixed point{}:",
        point(n, b.center),
        if n.derivation.model.speeds.is_some() {
            ", written in the speeds"
        } else {
            ""
        }
    ),]);
    blocks.push(Block::formula(
        Math::name(Named::Velocity(point(n, b.center))).equals(n.vector(&motion.center_velocity)),
    ));
    blocks.push(Block::formula(
        Math::name(Named::Acceleration(point(n, b.center)))
            .equals(n.vector(&motion.center_acceleration)),
    ));
    for p in &b.joint_points {
        blocks.extend(joint_point(n, b, p));
    }
    Part::new(body_heading(b), blocks)
}

/// The body's material point at a joint's point, carried from the mass
/// center: v(P, B) = v(G) + ω × GP, a(P, B) = a(G) + α × GP + ω × (ω × GP).
fn joint_point(n: &SystemNotation<'_>, b: &SystemBody, p: &JointPointMotion) -> [Block; 3] {
    let label =
        eom_mech::joints::joint_label(&n.derivation.model, &n.derivation.model.joints[p.joint]);
    let (point, center) = (point(n, p.point), point(n, b.center));
    let name = format!("{point}, {}", b.name);
    [
        Block::text(format!(
            "Its point at {point} ({label}), as a point of the body: v({name}) = v({center}) + ω × {center}{point} and a({name}) = a({center}) + α × {center}{point} + ω × (ω × {center}{point}):"
        )),
        Block::formula(Math::name(Named::Velocity(name.clone())).equals(n.vector(&p.velocity))),
        Block::formula(Math::name(Named::Acceleration(name)).equals(n.vector(&p.acceleration))),
    ]
}

fn body_kinetics(n: &SystemNotation<'_>, b: &SystemBody) -> Part {
    let mass = n.scalar(&b.mass);
    let center = point(n, b.center);
    let mut blocks = vec![
        Block::text("Linear momentum and mass times acceleration:"),
        Block::formula(
            Math::Juxtapose(vec![
                mass.clone(),
                Math::name(Named::Velocity(center.clone())),
            ])
            .equals(n.vector(&b.kinetic_screw.resultant)),
        ),
        Block::formula(
            Math::Juxtapose(vec![mass, Math::name(Named::Acceleration(center.clone()))])
                .equals(n.vector(&b.dynamic_screw.resultant)),
        ),
    ];
    if b.frame.is_some() {
        let inertia = &b.motion.central_inertia;
        blocks.push(Block::text(
            "The central inertia operator, and the angular momentum and dynamic moment about the mass center (D = I(α) + ω × I(ω)):",
        ));
        blocks.push(Block::formula(
            Math::name(Named::Inertia(center.clone())).equals(Math::Matrix {
                rows: n.matrix_rows(&inertia.matrix),
                basis: Some(n.frame_name(inertia.frame)),
            }),
        ));
        blocks.push(Block::formula(
            Math::name(Named::AngularMomentum(center.clone()))
                .equals(n.vector(&b.kinetic_screw.moment)),
        ));
        blocks.push(Block::formula(
            Math::name(Named::DynamicMoment(center)).equals(n.vector(&b.dynamic_screw.moment)),
        ));
    }
    Part::new(body_heading(b), blocks)
}

fn actions(n: &SystemNotation<'_>) -> Part {
    let model = &n.derivation.model;
    let mut blocks = Vec::new();
    if let Some(g) = &model.gravity {
        blocks.push(Block::text(
            "Gravity acts on every body at its mass center: its mass times the field",
        ));
        blocks.push(Block::formula(n.vector(&g.direction.scale(&g.magnitude))));
    }
    for f in &model.forces {
        blocks.push(Block::text(format!(
            "The force {} at {}:",
            f.name,
            point(n, f.at)
        )));
        blocks.push(Block::formula(n.vector(&f.vector)));
    }
    for t in &model.torques {
        blocks.push(Block::text(format!(
            "The torque {} on {}:",
            t.name,
            n.frame_name(t.on)
        )));
        blocks.push(Block::formula(n.vector(&t.vector)));
    }
    if !model.joints.is_empty() {
        blocks.push(Block::text(
            "The joints are ideal and allowed by the kinematics (checked): their reactions do no work in any motion the coordinates allow, so they drop out of Kane's equations.",
        ));
    }
    Part::new("Loads", blocks)
}

fn speed_name(speed: &Symbol) -> Math {
    Math::symbol(speed.clone())
}

/// For each speed: the partial angular velocities and velocities, F_r and
/// F_r*, and the equation −F_r* = F_r.
fn kane(n: &SystemNotation<'_>) -> Vec<Part> {
    let d = n.derivation;
    let k = &d.kane;
    let mut intro = vec![prose![
        "Kane's method with the speeds ",
        Math::Tuple(k.speeds.iter().map(speed_name).collect()),
        ": for each speed, the generalized active force F_r = Σ F·∂v/∂u_r + Σ M·∂ω/∂u_r and the generalized inertia force F_r* = −Σ (m a_G·∂v_G/∂u_r + D_G·∂ω/∂u_r); the equation is F_r + F_r* = 0, written −F_r* = F_r.",
    ]];
    let chosen = d.model.speeds.as_ref().is_some_and(|s| s.chosen);
    intro.push(Block::text(if d.lagrange_agrees.is_none() {
        "The speeds are the independent ones the constraints leave, so the partial velocities are the constrained ones and the reactions of the constraints do no work; Lagrange's equations without multipliers do not apply, and the cross-check is numeric (tests)."
    } else if d.lagrange_agrees == Some(true) && chosen {
        "Lagrange's inertia terms d/dt(∂T/∂q̇ⱼ) − ∂T/∂qⱼ equal −Σ_r (∂u_r/∂q̇ⱼ) F_r*, and gravity's generalized forces equal −∂V/∂qⱼ, term by term: both methods give these equations."
    } else if d.lagrange_agrees == Some(true) {
        "Lagrange's inertia terms d/dt(∂T/∂q̇) − ∂T/∂q equal −F_r*, and gravity's generalized forces equal −∂V/∂q, term by term: both methods give these equations."
    } else {
        "Lagrange's equations do NOT agree with Kane's term by term."
    }));
    let mut parts = vec![Part::new("Kane's method", intro)];
    for (r, speed) in k.speeds.iter().enumerate() {
        let mut blocks = Vec::new();
        for (b, (w, v)) in d.bodies.iter().zip(
            k.partial_angular_velocities[r]
                .iter()
                .zip(&k.partial_velocities[r]),
        ) {
            if let Some(omega) = omega_name(n, b) {
                blocks.push(Block::formula(
                    Math::name(Named::Partial {
                        of: Box::new(omega),
                        speed: speed.clone(),
                    })
                    .equals(n.vector(w)),
                ));
            }
            blocks.push(Block::formula(
                Math::name(Named::Partial {
                    of: Box::new(Named::Velocity(point(n, b.center))),
                    speed: speed.clone(),
                })
                .equals(n.vector(v)),
            ));
        }
        let number = r + 1;
        blocks.push(Block::formula(
            Math::name(Named::GeneralizedActive(number)).equals(n.scalar(&k.active[r])),
        ));
        blocks.push(Block::formula(
            Math::name(Named::GeneralizedInertia(number)).equals(n.scalar(&k.inertia[r])),
        ));
        blocks.push(Block::result(
            n.scalar(&k.inertia[r].neg()).equals(n.scalar(&k.active[r])),
            Some(number),
        ));
        parts.push(Part::new(
            format!("Speed {}", crate::text::text_symbol(speed)),
            blocks,
        ));
    }
    parts
}

fn integrals(n: &SystemNotation<'_>) -> Part {
    let d = n.derivation;
    let energies = if d.load_potentials.is_empty() {
        "The kinetic energy of the bodies, and the potential energy of gravity:".to_string()
    } else {
        let sources: Vec<String> = d
            .model
            .gravity
            .iter()
            .map(|_| "gravity".to_string())
            .chain(
                d.load_potentials
                    .iter()
                    .map(|(label, _)| format!("the {label}")),
            )
            .collect();
        format!(
            "The kinetic energy of the bodies, and the potential energy of {} (a load whose power is the exact differential −dV of the coordinates derives from V):",
            crate::outline_motion::and_list(&sources)
        )
    };
    let mut blocks = vec![
        Block::text(energies),
        Block::formula(Math::name(Named::KineticEnergy).equals(n.scalar(&d.kinetic_energy))),
        Block::formula(Math::name(Named::PotentialEnergy).equals(n.scalar(&d.potential_energy))),
    ];
    if d.integrals.is_empty() {
        blocks.push(Block::text("No first integral was found."));
    }
    for i in &d.integrals {
        let value = n.scalar(&i.value);
        match &i.origin {
            IntegralOrigin::Energy => {
                let idle: Vec<String> = d.idle_loads.iter().map(|l| format!("the {l}")).collect();
                let working = match (d.load_potentials.is_empty(), idle.as_slice()) {
                    (true, []) => "only gravity works".to_string(),
                    (false, []) => "every load that works derives from V".to_string(),
                    (_, [one]) => {
                        format!("every load that works derives from V ({one} does no work)")
                    }
                    (_, _) => format!(
                        "every load that works derives from V ({} do no work)",
                        crate::outline_motion::and_list(&idle)
                    ),
                };
                let verified = match d.solved.cramer {
                    Some(_) => "its time derivative vanishes once the solved accelerations are substituted",
                    None => "its time derivative vanishes at random states of the motion, in exact arithmetic",
                };
                blocks.push(Block::text(format!(
                    "The energy, since {working} and nothing is imposed as a function of time; verified: {verified}:"
                )));
                let energy = Math::Sum(vec![
                    Math::name(Named::KineticEnergy),
                    Math::name(Named::PotentialEnergy),
                ]);
                blocks.push(Block::result(
                    energy.equals(value).equals(Math::Constant),
                    None,
                ));
            }
            IntegralOrigin::Momentum(q) => {
                blocks.push(prose![
                    "The momentum conjugate to ",
                    Math::symbol(q.clone()),
                    ", on which L = T − V does not depend; verified on the motion:",
                ]);
                blocks.push(Block::result(value.equals(Math::Constant), None));
            }
        }
    }
    Part::new("Energy and first integrals", blocks)
}

fn reactions(n: &SystemNotation<'_>) -> Part {
    let d = n.derivation;
    if d.reactions.is_empty() {
        return Part::new(
            "Reaction components",
            vec![Block::text("No joint asks for its reaction.")],
        );
    }
    let mut blocks = Vec::new();
    let mut number = d.kane.speeds.len();
    // Beyond three speeds the accelerations stay as symbols: their values
    // come from M and f, solved numerically.
    let accelerations = match d.solved.cramer {
        Some(_) => "with the solved accelerations",
        None => "in the accelerations (which M and f give)",
    };
    for r in &d.reactions {
        let joint = &d.model.joints[r.joint];
        let label = eom_mech::joints::joint_label(&n.derivation.model, joint);
        blocks.push(Block::Prose(vec![Inline::Text(format!(
            "For the {label}: isolating {}, the resultant equation and the moment equation about {}, {accelerations}:",
            r.isolated.join(", "),
            point(n, joint.at)
        ))]));
        for (unknown, value) in &r.values {
            number += 1;
            blocks.push(Block::result(
                Math::symbol(unknown.clone()).equals(n.scalar(value)),
                Some(number),
            ));
        }
    }
    Part::new("Reaction components", blocks)
}

/// The Newton–Euler equations of the isolations the model asks for, each
/// with its cross-check against Kane's.
fn isolations(n: &SystemNotation<'_>) -> Option<Part> {
    let d = n.derivation;
    if d.isolations.is_empty() {
        return None;
    }
    let mut blocks = Vec::new();
    for isolation in &d.isolations {
        isolation_blocks(n, isolation, None, &mut blocks);
    }
    Some(Part::new("Newton–Euler isolations", blocks))
}

/// `method newton-euler`: the isolations beyond each joint, whose
/// equations, numbered, are the equations of motion.
fn newton_euler(n: &SystemNotation<'_>, isolations: &[IsolatedEquations]) -> Vec<Part> {
    let mut blocks = vec![Block::text(
        "Newton–Euler: for each joint, the bodies beyond it isolated together, their moment equation about the joint's point projected on the axes the joint turns about (the resultant equation on a slider's axis). The joint's reaction has no moment about its point and no component along those axes, and the joints inside the set cancel: each equation is free of reactions. The solved form below is Kane's, which these equations are cross-checked against.",
    )];
    let mut number = 0;
    for isolation in isolations {
        isolation_blocks(n, isolation, Some(&mut number), &mut blocks);
    }
    vec![Part::new("Newton–Euler equations", blocks)]
}

/// One isolation's equations, each with its cross-check; numbered from
/// `number` + 1 when they are the equations of motion.
fn isolation_blocks(
    n: &SystemNotation<'_>,
    isolation: &IsolatedEquations,
    mut number: Option<&mut usize>,
    blocks: &mut Vec<Block>,
) {
    let d = n.derivation;
    let boundary: Vec<String> = isolation
        .boundary
        .iter()
        .map(|&j| eom_mech::joints::joint_label(&n.derivation.model, &d.model.joints[j]))
        .collect();
    let label = if number.is_some() {
        format!("Isolating {}", isolation.label)
    } else {
        format!("`{}`", isolation.label)
    };
    blocks.push(Block::text(format!(
        "{label}: the isolated bodies' inertial terms equal the loads on them{}, projected:",
        if boundary.is_empty() {
            String::new()
        } else {
            format!(" and the reactions of the {}", boundary.join(", the "))
        }
    )));
    for e in &isolation.equations {
        let equation = n.scalar(&e.inertial).equals(n.scalar(&e.applied));
        match number.as_deref_mut() {
            Some(k) => {
                *k += 1;
                blocks.push(Block::result(equation, Some(*k)));
            }
            None => blocks.push(Block::formula(equation)),
        }
        blocks.push(Block::text(if e.agrees {
            "Cross-checked: with the joints' unknowns solved, it holds on the motion Kane's equations give."
        } else {
            "It does NOT hold on the motion Kane's equations give, with the joints' unknowns solved (an ideal joint on the boundary whose reaction is not declared may enter it)."
        }));
    }
}

/// The solved form; when no factor of det M can vanish, saying so.
fn solved(n: &SystemNotation<'_>) -> Part {
    let mut part = outline_motion::solved(n);
    let s = &n.derivation.solved;
    if s.cramer
        .as_ref()
        .is_some_and(|c| c.singularities.is_empty())
    {
        part.blocks.push(Block::text(
            "No factor of det M vanishes while the parameters are positive: the mass matrix is regular in every configuration.",
        ));
    }
    part
}

fn checks(n: &SystemNotation<'_>) -> Part {
    let blocks = n
        .derivation
        .checks
        .iter()
        .flat_map(|c| crate::outline_motion::check_outcome(n, c))
        .collect();
    Part::new("Checks", blocks)
}
