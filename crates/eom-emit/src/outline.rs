//! The derivation document before any notation: its [`Section`]s in the
//! exam's order, each a list of parts with a heading, short sentences
//! saying how each result was obtained, and formulas ([`Math`]).
//!
//! The text and LaTeX documents print the same outline; this module and
//! [`crate::outline_motion`] decide what is shown and in which order, the
//! printers only how. Questions 1 to 3 (kinematics, kinetics, actions) are
//! here; the equations of motion and what follows them are in
//! [`crate::outline_motion`].

use eom_frames::Vector;
use eom_mech::screw::Screw;
use eom_mech::Derivation;

use crate::document::{
    basis_words, prose, Block, Inline, Outline, Part, ScrewDisplay, ScrewRow, ScrewSide,
    SectionOutline,
};
use crate::formula::{Math, Named, Notation, ScrewKind};
use crate::options::{DocumentOptions, Section};
use crate::outline_linearization;
use crate::outline_motion;

/// The outline of a derivation, or of one of its sections, its vectors on
/// the basis the options choose.
pub(crate) fn outline(d: &Derivation, options: &DocumentOptions) -> Outline {
    let n = Notation::new(d, options.basis);
    let sections = Section::ALL
        .into_iter()
        .filter(|s| s.is_selected(options.only))
        .map(|section| SectionOutline {
            section,
            number: section.number_among(&Section::ALL),
            parts: parts_of(&n, section, options.only)
                .into_iter()
                .filter(|p| !p.blocks.is_empty())
                .collect(),
        })
        // Without a `linearize` statement there is no such section (the
        // exam's eight are printed even when empty).
        .filter(|s| s.section != Section::Linearization || !s.parts.is_empty())
        .collect();
    Outline {
        title: d.model.title.clone(),
        sections,
    }
}

fn parts_of(n: &Notation<'_>, section: Section, only: Option<Section>) -> Vec<Part> {
    match section {
        Section::Kinematics => vec![
            rotation_diagram(n),
            angular_velocities(n),
            unit_vector_derivatives(n),
            kinematic_screws(n),
            center_motion(n),
        ],
        Section::Kinetics => vec![inertia(n), kinetic_screw(n), dynamic_screw(n)],
        Section::Actions => vec![action_screw(n)],
        Section::Equations => vec![outline_motion::equations(n)],
        Section::Integrals => vec![outline_motion::integrals(n)],
        Section::Reactions => vec![outline_motion::reactions(n)],
        Section::Approximations => outline_motion::approximations(n),
        Section::Solved => vec![outline_motion::solved(n), outline_motion::checks(n)],
        Section::Linearization => {
            outline_linearization::parts(n, &n.derivation.linearizations, only.is_some())
        }
    }
}

/// The rotations, chained while each starts from the frame the previous
/// one reached.
fn rotation_diagram(n: &Notation<'_>) -> Part {
    let steps = &n.derivation.kinematics.rotations;
    let mut chains: Vec<Math> = Vec::new();
    let mut bases: Vec<[String; 3]> = Vec::new();
    let mut labels = Vec::new();
    let mut last = None;
    for step in steps {
        if last != Some(step.parent) && !bases.is_empty() {
            chains.push(Math::Rotations {
                bases: std::mem::take(&mut bases),
                steps: std::mem::take(&mut labels),
            });
        }
        if bases.is_empty() {
            bases.push(n.basis_names(step.parent));
        }
        bases.push(n.basis_names(step.frame));
        labels.push((n.shape(&step.angle), n.unit_name(step.axis)));
        last = Some(step.frame);
    }
    if !bases.is_empty() {
        chains.push(Math::Rotations {
            bases,
            steps: labels,
        });
    }
    let mut blocks = Vec::new();
    if !chains.is_empty() {
        blocks.push(Block::text(
            "From the basis of the referential to the body's, one rotation about a shared unit vector at a time:",
        ));
        blocks.extend(chains.into_iter().map(Block::formula));
    }
    Part::new("Rotation diagram", blocks)
}

fn angular_velocities(n: &Notation<'_>) -> Part {
    let k = &n.derivation.kinematics;
    let (_, referential) = n.body_and_referential();
    let mut blocks = vec![Block::text(
        "Each frame's angular velocity relative to the referential, its parent's plus the rate of its own rotation about its axis:",
    )];
    for (frame, omega) in &k.angular_velocities {
        let name = Math::name(Named::FrameAngularVelocity {
            frame: n.frame_name(*frame),
            referential: referential.clone(),
        });
        blocks.push(Block::formula(name.equals(n.vector(omega))));
    }
    blocks.push(prose![
        "The body's angular acceleration, ",
        Math::name(Named::AngularAcceleration).equals(Math::name(Named::AngularVelocity).rate()),
        ":",
    ]);
    blocks.push(Block::formula(
        Math::name(Named::AngularAcceleration).equals(n.vector(&k.angular_acceleration)),
    ));
    Part::new("Angular velocities", blocks)
}

/// `(ψ̇ ẑ₀ + θ̇ û) × ŵ`: the angular velocity of the frame a unit vector
/// was born in, crossed with it.
fn transport_of(n: &Notation<'_>, e: eom_frames::UnitVector) -> Option<Math> {
    let born = n.tree().born_in(e);
    let (_, omega) = n
        .derivation
        .kinematics
        .angular_velocities
        .iter()
        .find(|(f, _)| *f == born)?;
    Some(Math::Cross(
        Box::new(n.vector(omega)),
        Box::new(Math::UnitVector(n.unit_name(e))),
    ))
}

fn unit_vector_derivatives(n: &Notation<'_>) -> Part {
    let derivatives = &n.derivation.kinematics.unit_vector_derivatives;
    if derivatives.is_empty() {
        return Part::new("Derivatives of the unit vectors", Vec::new());
    }
    let mut blocks = vec![Block::text(
        "d/dt of the unit vectors through the angular velocity of their frame:",
    )];
    for (e, derivative) in derivatives {
        let mut math = Math::UnitVector(n.unit_name(*e)).rate();
        if let Some(cross) = transport_of(n, *e) {
            math = math.equals(cross);
        }
        blocks.push(Block::formula(math.equals(n.vector(derivative))));
    }
    Part::new("Derivatives of the unit vectors", blocks)
}

/// A screw whose two sides are named and valued.
fn full_side(name: Math, value: Math) -> ScrewSide {
    ScrewSide {
        name: Some(name),
        value: Some(value),
    }
}

fn kinematic_screws(n: &Notation<'_>) -> Part {
    let screws = &n.derivation.kinematics.kinematic_screws;
    let mut blocks = Vec::new();
    if !screws.is_empty() {
        blocks.push(Block::text(
            "The kinematic screw of the body, its angular velocity and the velocity of the point, at the moment point and at the mass center:",
        ));
    }
    for screw in screws {
        blocks.push(Block::Screw(Box::new(ScrewDisplay {
            name: n.screw_name(ScrewKind::Kinematic),
            terms: Vec::new(),
            total: ScrewRow {
                label: None,
                point: screw.point.clone(),
                resultant: full_side(
                    Math::name(Named::AngularVelocity),
                    n.vector(&screw.resultant),
                ),
                moment: full_side(
                    Math::name(Named::Velocity(screw.point.clone())),
                    n.vector(&screw.moment),
                ),
            },
        })));
    }
    Part::new("Kinematic screws", blocks)
}

fn center_motion(n: &Notation<'_>) -> Part {
    let k = &n.derivation.kinematics;
    let center = n
        .derivation
        .model
        .point_name(n.derivation.model.body().center)
        .to_string();
    let mut sentence = vec![
        Inline::from("The velocity of the mass center, the time derivative of its position from a fixed point, and its acceleration, the derivative of "),
        Inline::Math(Math::name(Named::Velocity(center.clone()))),
    ];
    // The sentence says which basis the two are written on: the default
    // keeps the exam's mixed one, a chosen basis is named.
    match n.basis() {
        None => sentence.push(" kept in the mixed basis that differentiation produces:".into()),
        Some(frame) => {
            sentence.push(", both resolved on the basis ".into());
            sentence.extend(basis_words(n, frame));
            sentence.push(":".into());
        }
    }
    let blocks = vec![
        Block::Prose(sentence),
        Block::result(
            Math::name(Named::Velocity(center.clone())).equals(n.vector(&k.center_velocity)),
            None,
        ),
        Block::result(
            Math::name(Named::Acceleration(center)).equals(n.vector(&k.center_acceleration)),
            None,
        ),
    ];
    Part::new("Velocity and acceleration of the mass center", blocks)
}

fn inertia(n: &Notation<'_>) -> Part {
    let i = &n.derivation.kinetics.inertia;
    let mut sentence = vec![Inline::Text(format!(
        "The inertia operator about {} on the basis ",
        i.at
    ))];
    sentence.extend(basis_words(n, i.frame));
    if i.given_in != i.frame {
        sentence.push(Inline::Text(format!(
            ", moved there from the basis of {}, where it is given, since the rotations in between leave the given matrix unchanged",
            n.frame_name(i.given_in)
        )));
    }
    match n.tree().rotation(i.frame) {
        Some((angle, axis)) if i.kept_by_rotation => {
            sentence.push(Inline::Text(", and no higher: the rotation by ".into()));
            sentence.push(Inline::Math(n.scalar(angle)));
            sentence.push(Inline::Text(" about ".into()));
            sentence.push(Inline::Math(Math::UnitVector(n.unit_name(axis))));
            sentence.push(Inline::Text(" changes it".into()));
        }
        _ => {}
    }
    sentence.push(Inline::Text(":".into()));
    let matrix = Math::Matrix {
        rows: n.matrix_rows(&i.matrix),
        basis: Some(n.frame_name(i.frame)),
    };
    let blocks = vec![
        Block::Prose(sentence),
        Block::formula(Math::name(Named::Inertia(i.at.clone())).equals(matrix)),
    ];
    Part::new("Inertia operator", blocks)
}

/// `m v_G`, `m a_G`: the mass times a named vector.
fn mass_times(n: &Notation<'_>, vector: Named) -> Math {
    let mass = n.scalar(&n.derivation.model.body().mass);
    Math::Juxtapose(vec![mass, Math::name(vector)])
}

fn kinetic_screw(n: &Notation<'_>) -> Part {
    let k = &n.derivation.kinetics;
    let screw = &k.kinetic_screw;
    let point = screw.point.clone();
    let momentum = Math::name(Named::AngularMomentum(point.clone()));
    let value = n.vector(&screw.moment);
    let mut formula = momentum.clone();
    let how = if k.inertia.at == point {
        formula = formula.equals(Math::Apply(
            Box::new(Math::name(Named::Inertia(point.clone()))),
            Box::new(Math::name(Named::AngularVelocity)),
        ));
        "The angular momentum, the inertia operator applied to the angular velocity:".to_string()
    } else {
        let center = n
            .derivation
            .model
            .point_name(n.derivation.model.body().center);
        format!("The angular momentum about {point}, from that about the mass center {center}:")
    };
    let blocks = vec![
        Block::text(how),
        Block::formula(formula.equals(value.clone())),
        Block::text("The kinetic screw of the body:"),
        Block::Screw(Box::new(ScrewDisplay {
            name: n.screw_name(ScrewKind::Kinetic),
            terms: Vec::new(),
            total: ScrewRow {
                label: None,
                point,
                resultant: ScrewSide {
                    name: Some(mass_times(
                        n,
                        Named::Velocity(
                            n.derivation
                                .model
                                .point_name(n.derivation.model.body().center)
                                .to_string(),
                        ),
                    )),
                    value: None,
                },
                moment: full_side(momentum, value),
            },
        })),
    ];
    Part::new("Kinetic screw", blocks)
}

/// The dynamic screw `{m a_G ; D}` at the screw's point.
fn dynamic_row(n: &Notation<'_>, screw: &Screw, moment: &Vector) -> ScrewRow {
    let center = n
        .derivation
        .model
        .point_name(n.derivation.model.body().center)
        .to_string();
    ScrewRow {
        label: None,
        point: screw.point.clone(),
        resultant: ScrewSide {
            name: Some(mass_times(n, Named::Acceleration(center))),
            value: None,
        },
        moment: full_side(
            Math::name(Named::DynamicMoment(screw.point.clone())),
            n.vector(moment),
        ),
    }
}

fn dynamic_screw(n: &Notation<'_>) -> Part {
    let k = &n.derivation.kinetics;
    let point = k.dynamic_screw.point.clone();
    let mut blocks = Vec::new();
    let mut formula = Math::name(Named::DynamicMoment(point.clone()));
    if k.moment_is_derivative {
        blocks.push(prose![
            format!("At {point}, fixed or the mass center, the dynamic moment is "),
            Math::name(Named::AngularMomentum(point.clone())).rate(),
            ", each unit vector differentiated through its frame's angular velocity:",
        ]);
        formula = formula.equals(Math::name(Named::AngularMomentum(point.clone())).rate());
    } else {
        blocks.push(Block::text(format!(
            "The dynamic moment about {point}, from that about the mass center:"
        )));
    }
    let (moment, screw) = moment_and_screw(n, formula, &k.dynamic_screw);
    blocks.push(moment);
    blocks.push(Block::text("The dynamic screw of the body:"));
    blocks.push(screw);
    let at_center = &k.dynamic_screw_at_center;
    if at_center.point != point {
        blocks.push(Block::text(format!(
            "Transported to the mass center {}:",
            at_center.point
        )));
        let head = Math::name(Named::DynamicMoment(at_center.point.clone()));
        let (moment, screw) = moment_and_screw(n, head, at_center);
        blocks.extend([moment, screw]);
    }
    Part::new("Dynamic screw", blocks)
}

/// `head = D`, then `= D′` when the moment reads shorter on one basis
/// ([`Notation::combined`]), and the dynamic screw showing the last form.
fn moment_and_screw(n: &Notation<'_>, head: Math, screw: &Screw) -> (Block, Block) {
    let combined = n.combined(&screw.moment);
    let mut formula = head.equals(n.vector(&screw.moment));
    if let Some(shorter) = &combined {
        formula = formula.equals(n.vector(shorter));
    }
    let shown = combined.as_ref().unwrap_or(&screw.moment);
    let display = ScrewDisplay {
        name: n.screw_name(ScrewKind::Dynamic),
        terms: Vec::new(),
        total: dynamic_row(n, screw, shown),
    };
    (Block::formula(formula), Block::Screw(Box::new(display)))
}

fn vector_side(n: &Notation<'_>, name: Option<Math>, v: &Vector) -> ScrewSide {
    ScrewSide {
        name,
        value: Some(n.vector(v)),
    }
}

fn action_screw(n: &Notation<'_>) -> Part {
    let d = n.derivation;
    let total = &d.action_screw;
    let terms: Vec<ScrewRow> = d
        .actions
        .iter()
        .map(|a| ScrewRow {
            label: Some(a.label.clone()),
            point: a.screw.point.clone(),
            resultant: vector_side(n, None, &a.screw.resultant),
            moment: vector_side(n, None, &a.screw.moment),
        })
        .collect();
    let mut blocks = Vec::new();
    let labels: Vec<&str> = d.actions.iter().map(|a| a.label.as_str()).collect();
    blocks.push(Block::text(if labels.is_empty() {
        format!(
            "No load acts on the body: the action screw at {} is zero:",
            total.point
        )
    } else {
        format!(
            "Each load ({}) as a screw at {}, and their sum:",
            labels.join(", "),
            total.point
        )
    }));
    blocks.push(Block::Screw(Box::new(ScrewDisplay {
        name: n.screw_name(ScrewKind::Action),
        terms: if terms.len() > 1 { terms } else { Vec::new() },
        total: ScrewRow {
            label: None,
            point: total.point.clone(),
            resultant: vector_side(
                n,
                Some(Math::name(Named::ActionResultant)),
                &total.resultant,
            ),
            moment: vector_side(
                n,
                Some(Math::name(Named::ActionMoment(total.point.clone()))),
                &total.moment,
            ),
        },
    })));
    Part::new("Action screw", blocks)
}
