//! The derivation read as a worked solution: named [`Section`]s, each a list
//! of [`Step`]s, each step a result with the [`Method`] that obtained it.
//!
//! The [`Derivation`]'s typed fields hold the results; this view adds, for
//! each one, the rule of mechanics or algebra that produced it, decided from
//! what the derivation actually did (whether the inertia was carried by
//! parallel axes, whether the moment point is fixed, which frame a unit
//! vector is born in, whether an integral was verified). Emitters print the
//! method next to the result; tests read it to know what was done.

use std::fmt;

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameTree, UnitVector, Vector};

use crate::approximation::{ApproximateSystem, SteadyMotion};
use crate::checks::CheckOutcome;
use crate::dynamics::ProjectedEquation;
use crate::inertia::InertiaOperator;
use crate::integrals::{FirstIntegral, Origin};
use crate::kinematics::RotationStep;
use crate::lagrange::LagrangeCheck;
use crate::screw::Screw;
use crate::solved::Singularity;
use crate::Derivation;
use crate::PointId;

/// A named part of the worked solution.
#[derive(Clone, Debug)]
pub struct Section<'d> {
    /// `kinematics`, `kinetics`, `actions`, `equations`, `integrals`,
    /// `reactions`, `approximations`, `solved`, `checks` (the names
    /// `eom derive --only` takes, and `checks`).
    pub name: &'static str,
    /// Its results, in the order of the solution.
    pub steps: Vec<Step<'d>>,
}

/// One result and how it was obtained.
#[derive(Clone, Debug)]
pub struct Step<'d> {
    /// What it is, in words (`angular velocity of b`).
    pub name: String,
    /// The result itself.
    pub value: Value<'d>,
    /// How it was obtained.
    pub method: Method,
}

/// A result of the derivation, borrowed from it.
#[derive(Clone, Debug)]
pub enum Value<'d> {
    /// A rotation of the diagram.
    Rotation(&'d RotationStep),
    /// A scalar.
    Scalar(&'d Expr),
    /// A vector.
    Vector(&'d Vector),
    /// A screw.
    Screw(&'d Screw),
    /// An inertia operator.
    Inertia(&'d InertiaOperator),
    /// A projected equation of motion.
    Equation(&'d ProjectedEquation),
    /// A first integral.
    Integral(&'d FirstIntegral),
    /// A solved unknown or acceleration, `symbol = value`.
    Solved(&'d Symbol, &'d Expr),
    /// A matrix, row by row.
    Matrix(&'d [Vec<Expr>]),
    /// A list of expressions (the forcing).
    List(&'d [Expr]),
    /// A configuration where the mass matrix is singular.
    Singularity(&'d Singularity),
    /// An approximate system and its solution.
    Approximation(&'d ApproximateSystem),
    /// A steady motion.
    SteadyMotion(&'d SteadyMotion),
    /// The Lagrange cross-check.
    Lagrange(&'d LagrangeCheck),
    /// A `check` statement's outcome.
    Check(&'d CheckOutcome),
}

/// The rule that produced a result. Names are the model's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Method {
    /// Read from the model: `frame` is `parent` turned by `angle` about
    /// `axis`.
    Rotation {
        /// The parent frame.
        parent: String,
        /// The frame it reaches.
        frame: String,
        /// The angle, as written.
        angle: String,
        /// The shared unit vector.
        axis: String,
    },
    /// Ω(frame) = Ω(parent) + (rate of the angle) · axis.
    AngularVelocityComposition {
        /// The parent frame (the referential for the first rotation).
        parent: String,
        /// The rotation axis.
        axis: String,
    },
    /// α = dω/dt, each unit vector differentiated through its frame.
    AngularAcceleration,
    /// de/dt = Ω(frame) × e, e fixed in `frame`.
    UnitVectorTransport {
        /// The frame the unit vector is fixed in.
        frame: String,
    },
    /// v = d/dt of the position from a fixed point.
    VelocityByDerivative {
        /// The point.
        point: String,
        /// The fixed point its position is measured from.
        from: String,
    },
    /// a = dv/dt.
    AccelerationByDerivative,
    /// The inertia operator: as given, carried by parallel axes, moved to a
    /// frame where the remaining rotations leave it invariant.
    Inertia {
        /// Point and frame the model gives it at.
        given: (String, String),
        /// Point and frame it is written at.
        written: (String, String),
        /// Whether the parallel-axis theorem carried it between points.
        parallel_axes: bool,
        /// The rotation that would change it, `angle about axis`, when that
        /// is why it is written no higher up the tree.
        kept_by: Option<String>,
    },
    /// The kinetic screw: resultant m v_G, moment I(ω) at a fixed point or
    /// the mass center, else I_G(ω) + PG × m v_G.
    KineticScrew {
        /// The point.
        point: String,
        /// Whether the moment is I(ω) directly.
        direct: bool,
    },
    /// The dynamic screw: resultant m a_G, moment dH/dt at a fixed point or
    /// the mass center, else dH_G/dt + PG × m a_G.
    DynamicScrew {
        /// The point.
        point: String,
        /// Whether the moment is dH/dt.
        by_derivative: bool,
    },
    /// A screw moved between points: M_to = M_from + (to→from) × R.
    Transport {
        /// Where the moment was known.
        from: String,
        /// Where it is wanted.
        to: String,
    },
    /// One load's screw: the force and its moment r × F (or a pure torque).
    Load {
        /// The load's label.
        label: String,
    },
    /// The action screw: the sum of the loads' screws at the point.
    ActionSum,
    /// The fundamental theorem of dynamics, D = M, on an axis, written
    /// d/dt(H·X) − (dX/dt)·H = M·X.
    Projection {
        /// The axis X.
        axis: String,
    },
    /// H·X = const: on X, (dX/dt)·H = M·X, so d/dt(H·X) = 0.
    IntegralOfProjection {
        /// The axis X.
        axis: String,
        /// Whether d/dt vanished on the equations of motion.
        verified: bool,
    },
    /// T + V = const: the other loads do no work.
    EnergyIntegral {
        /// Whether d/dt vanished on the equations of motion.
        verified: bool,
    },
    /// h = Σ q̇ ∂ℒ/∂q̇ − ℒ = const: only an imposed motion works, and ℒ
    /// has no explicit time.
    JacobiIntegral {
        /// Whether d/dt vanished on the equations of motion.
        verified: bool,
    },
    /// T = ½ ω·H at a fixed point, else ½ m v_G² + ½ ω·H_G.
    KineticEnergy,
    /// V = −Σ F·OP over the forces constant in the referential, plus the
    /// potentials found from the exact powers of the other loads.
    PotentialEnergy {
        /// Whether some load's potential was found from its power.
        from_power: bool,
    },
    /// The resultant equation m a_G = ΣF, resolved on a basis, solved
    /// linearly for the unknowns.
    ResultantEquation {
        /// The basis frame.
        basis: String,
    },
    /// Projections of the moment equation that hold unknowns (a motor
    /// torque), solved linearly for them.
    MomentProjections {
        /// The axes, as written.
        axes: Vec<String>,
    },
    /// The dynamic moment replaced, the equations resolved on a basis and
    /// solved under stated assumptions.
    Approximation {
        /// The statement.
        label: String,
        /// The basis the equations were resolved on.
        basis: String,
    },
    /// Every rate constant, every non-cyclic angle fixed; a quadratic rate
    /// taken at its slow root.
    SteadyMotion,
    /// The coefficients of the accelerations in the equations, exactly.
    MassMatrix,
    /// Minus the equations with every acceleration set to zero.
    Forcing,
    /// Cramer's rule: each acceleration is a numerator over det M.
    Cramer,
    /// A factor of det M and the angles where it vanishes.
    Singularity,
    /// d/dt ∂L/∂q̇ − ∂L/∂q = Q with L = T − V, compared exactly with the
    /// Newton–Euler accelerations.
    Lagrange,
    /// Both sides canonicalized, their difference tested for zero exactly,
    /// the dimensions compared.
    ExactCheck,
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::Rotation { parent, frame, angle, axis } => write!(
                f,
                "from the model: frame {frame} is {parent} turned by {angle} about {axis}"
            ),
            Method::AngularVelocityComposition { parent, axis } => write!(
                f,
                "composition of angular velocities: the angular velocity of {parent} plus the rate of the rotation about {axis}"
            ),
            Method::AngularAcceleration => f.write_str(
                "d/dt of the angular velocity, each unit vector differentiated through the frame it is fixed in",
            ),
            Method::UnitVectorTransport { frame } => write!(
                f,
                "the unit vector is fixed in {frame}: its derivative is the angular velocity of {frame} crossed with it"
            ),
            Method::VelocityByDerivative { point, from } => write!(
                f,
                "d/dt of the position {from}{point}, {from} being fixed in the referential"
            ),
            Method::AccelerationByDerivative => f.write_str("d/dt of the velocity"),
            Method::Inertia { given, written, parallel_axes, kept_by } => {
                write!(f, "given at {} on the basis of {}", given.0, given.1)?;
                if *parallel_axes {
                    write!(f, "; carried to {} by the parallel-axis theorem", written.0)?;
                }
                if written.1 != given.1 {
                    write!(
                        f,
                        "; moved to the basis of {}, which the rotations between them leave it invariant under",
                        written.1
                    )?;
                }
                if let Some(rotation) = kept_by {
                    write!(
                        f,
                        "; not moved higher: the rotation by {rotation} changes it"
                    )?;
                }
                Ok(())
            }
            Method::KineticScrew { point, direct: true } => write!(
                f,
                "resultant m v_G; moment the inertia operator at {point} applied to the angular velocity"
            ),
            Method::KineticScrew { point, direct: false } => write!(
                f,
                "resultant m v_G; moment at {point} the mass center's I_G(ω) plus {point}G × m v_G"
            ),
            Method::DynamicScrew { point, by_derivative: true } => write!(
                f,
                "resultant m a_G; moment d/dt of the angular momentum, {point} being fixed or the mass center"
            ),
            Method::DynamicScrew { point, by_derivative: false } => write!(
                f,
                "resultant m a_G; moment at {point} d/dt of H_G plus {point}G × m a_G"
            ),
            Method::Transport { from, to } => write!(
                f,
                "transport of the moment from {from} to {to}: plus {to}{from} × the resultant"
            ),
            Method::Load { label } => write!(
                f,
                "{label}: the force, and its moment (position of its point) × force; a torque has no resultant"
            ),
            Method::ActionSum => f.write_str("the sum of the loads' screws at the moment point"),
            Method::Projection { axis } => write!(
                f,
                "the fundamental theorem of dynamics projected on {axis}: d/dt(H·{axis}) − (d{axis}/dt)·H = M·{axis}"
            ),
            Method::IntegralOfProjection { axis, verified } => {
                write!(
                    f,
                    "on {axis} the equation reduces to d/dt(H·{axis}) = 0, so H·{axis} is constant"
                )?;
                verified_clause(f, *verified)
            }
            Method::EnergyIntegral { verified } => {
                f.write_str(
                    "energy theorem: the forces constant in the referential (gravity) derive from V and every other load has zero power, so T + V is constant",
                )?;
                verified_clause(f, *verified)
            }
            Method::KineticEnergy => f.write_str(
                "½ ω·H at a fixed point, else ½ m v_G² + ½ ω·H_G",
            ),
            Method::JacobiIntegral { verified } => {
                f.write_str(
                    "Jacobi's integral: the motion imposed as a function of time is kept up by a load that does no virtual work, every listed load derives from V or has zero power, and ℒ = T − V has no explicit time, so h = Σ q̇ ∂ℒ/∂q̇ − ℒ is constant",
                )?;
                verified_clause(f, *verified)
            }
            Method::PotentialEnergy { from_power } => {
                f.write_str(
                    "the potential −F·OP of each force constant in the referential (gravity's −m g·OG)",
                )?;
                if *from_power {
                    f.write_str(
                        ", and of each other load whose power is exact in the coordinates the V(q) with dV/dt = −power (integrated, then proved by differentiating)",
                    )?;
                }
                Ok(())
            }
            Method::ResultantEquation { basis } => write!(
                f,
                "the resultant equation m a_G = ΣF resolved on the basis of {basis}, solved linearly for the unknowns"
            ),
            Method::MomentProjections { axes } => write!(
                f,
                "the moment equation projected on {}, which holds the unknowns, solved linearly for them",
                axes.join(", ")
            ),
            Method::Approximation { label, basis } => write!(
                f,
                "the derivation redone with {label}, the moment equation resolved on the basis of {basis} and solved, stating the factors assumed nonzero"
            ),
            Method::SteadyMotion => f.write_str(
                "every rate constant and every non-cyclic angle fixed in the equations that are not integrals; every factor solved for a rate it is linear in (where its coefficient is not zero), a rate of degree two by its slow and fast roots, a relation without rates for the cosine it is linear in",
            ),
            Method::MassMatrix => f.write_str(
                "the coefficient of each acceleration in each equation (the equations are linear in them)",
            ),
            Method::Forcing => f.write_str("minus each equation with every acceleration set to zero"),
            Method::Cramer => f.write_str("Cramer's rule: a numerator over the determinant of M"),
            Method::Singularity => {
                f.write_str("a factor of det M, and the angles where it vanishes")
            }
            Method::Lagrange => f.write_str(
                "Lagrange's equations from L = T − V with the generalized forces of the other loads, compared exactly with Newton–Euler",
            ),
            Method::ExactCheck => f.write_str(
                "both sides put in canonical form and their difference tested for zero exactly; with units, the dimensions compared",
            ),
        }
    }
}

fn verified_clause(f: &mut fmt::Formatter<'_>, verified: bool) -> fmt::Result {
    if verified {
        f.write_str("; verified: its time derivative vanishes on the equations of motion")
    } else {
        f.write_str("; NOT verified on the equations of motion")
    }
}

impl Derivation {
    /// The worked solution as named sections of results with their methods.
    pub fn sections(&self) -> Vec<Section<'_>> {
        let tree = &self.model.tree;
        vec![
            section("kinematics", kinematics(self, tree)),
            section("kinetics", kinetics(self, tree)),
            section("actions", actions(self)),
            section("equations", equations(self, tree)),
            section("integrals", integrals(self, tree)),
            section("reactions", reactions(self, tree)),
            section("approximations", approximations(self, tree)),
            section("solved", solved(self)),
            section("checks", checks(self)),
        ]
    }
}

fn section<'d>(name: &'static str, steps: Vec<Step<'d>>) -> Section<'d> {
    Section { name, steps }
}

fn step<'d>(name: impl Into<String>, value: Value<'d>, method: Method) -> Step<'d> {
    Step {
        name: name.into(),
        value,
        method,
    }
}

fn unit(tree: &FrameTree, e: UnitVector) -> String {
    tree.unit_vector_name(e).to_string()
}

fn kinematics<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    let k = &d.kinematics;
    let name = |f| tree.frame_name(f).to_string();
    let mut steps: Vec<Step<'d>> = k
        .rotations
        .iter()
        .map(|r| {
            let method = Method::Rotation {
                parent: name(r.parent),
                frame: name(r.frame),
                angle: r.angle.to_string(),
                axis: unit(tree, r.axis),
            };
            step(
                format!("rotation to {}", name(r.frame)),
                Value::Rotation(r),
                method,
            )
        })
        .collect();
    for (frame, omega) in &k.angular_velocities {
        let (parent, axis) = match (tree.parent(*frame), tree.rotation(*frame)) {
            (Some(p), Some((_, axis))) => (name(p), unit(tree, axis)),
            _ => continue,
        };
        steps.push(step(
            format!("angular velocity of {}", name(*frame)),
            Value::Vector(omega),
            Method::AngularVelocityComposition { parent, axis },
        ));
    }
    steps.push(step(
        "angular acceleration of the body",
        Value::Vector(&k.angular_acceleration),
        Method::AngularAcceleration,
    ));
    for (e, derivative) in &k.unit_vector_derivatives {
        steps.push(step(
            format!("d/dt {}", unit(tree, *e)),
            Value::Vector(derivative),
            Method::UnitVectorTransport {
                frame: name(tree.born_in(*e)),
            },
        ));
    }
    // The screws are at the moment point, then at the mass center.
    let at = [d.point, d.model.body().center];
    for (screw, point) in k.kinematic_screws.iter().zip(at) {
        steps.push(step(
            format!("kinematic screw at {}", screw.point),
            Value::Screw(screw),
            Method::VelocityByDerivative {
                point: screw.point.clone(),
                from: fixed_origin(d, point),
            },
        ));
    }
    steps.push(step(
        "velocity of the mass center",
        Value::Vector(&k.center_velocity),
        Method::VelocityByDerivative {
            point: d.model.point_name(d.model.body().center).to_string(),
            from: fixed_origin(d, d.model.body().center),
        },
    ));
    steps.push(step(
        "acceleration of the mass center",
        Value::Vector(&k.center_acceleration),
        Method::AccelerationByDerivative,
    ));
    steps
}

/// The fixed point `point`'s position is measured from (the point itself
/// when its position is not known).
fn fixed_origin(d: &Derivation, point: PointId) -> String {
    let origin = crate::kinematics::position(&d.model, point).map_or(point, |(o, _)| o);
    d.model.point_name(origin).to_string()
}

fn kinetics<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    let k = &d.kinetics;
    let spec = &d.model.body().inertia;
    let direct = k.moment_is_derivative;
    vec![
        step(
            format!("inertia operator at {}", k.inertia.at),
            Value::Inertia(&k.inertia),
            Method::Inertia {
                given: (
                    d.model.point_name(spec.at).to_string(),
                    tree.frame_name(spec.frame).to_string(),
                ),
                written: (
                    k.inertia.at.clone(),
                    tree.frame_name(k.inertia.frame).to_string(),
                ),
                parallel_axes: d.model.point_name(spec.at) != k.inertia.at,
                kept_by: k
                    .inertia
                    .kept_by_rotation
                    .then(|| tree.rotation(k.inertia.frame))
                    .flatten()
                    .map(|(angle, axis)| format!("{angle} about {}", unit(tree, axis))),
            },
        ),
        step(
            format!("kinetic screw at {}", k.kinetic_screw.point),
            Value::Screw(&k.kinetic_screw),
            Method::KineticScrew {
                point: k.kinetic_screw.point.clone(),
                direct,
            },
        ),
        step(
            format!("dynamic screw at {}", k.dynamic_screw.point),
            Value::Screw(&k.dynamic_screw),
            Method::DynamicScrew {
                point: k.dynamic_screw.point.clone(),
                by_derivative: direct,
            },
        ),
        step(
            format!("dynamic screw at {}", k.dynamic_screw_at_center.point),
            Value::Screw(&k.dynamic_screw_at_center),
            Method::Transport {
                from: k.dynamic_screw.point.clone(),
                to: k.dynamic_screw_at_center.point.clone(),
            },
        ),
    ]
}

fn actions(d: &Derivation) -> Vec<Step<'_>> {
    let mut steps: Vec<Step<'_>> = d
        .actions
        .iter()
        .map(|a| {
            step(
                a.label.clone(),
                Value::Screw(&a.screw),
                Method::Load {
                    label: a.label.clone(),
                },
            )
        })
        .collect();
    steps.push(step(
        format!("action screw at {}", d.action_screw.point),
        Value::Screw(&d.action_screw),
        Method::ActionSum,
    ));
    steps
}

fn equations<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    d.equations
        .iter()
        .map(|e| {
            let axis = unit(tree, e.axis);
            step(
                format!("moment equation on {axis}"),
                Value::Equation(e),
                Method::Projection { axis },
            )
        })
        .collect()
}

fn integrals<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    let mut steps = vec![
        step(
            "kinetic energy",
            Value::Scalar(&d.energy.kinetic),
            Method::KineticEnergy,
        ),
        step(
            "potential energy",
            Value::Scalar(&d.energy.potential),
            Method::PotentialEnergy {
                from_power: d.actions.iter().any(|a| {
                    let f = &a.screw.resultant;
                    a.potential.is_some() && (f.is_zero(tree) || !tree.derivative(f).is_zero(tree))
                }),
            },
        ),
    ];
    for i in &d.integrals {
        let (name, method) = match &i.origin {
            Origin::Projection(axis) => {
                let axis = unit(tree, *axis);
                (
                    format!("first integral on {axis}"),
                    Method::IntegralOfProjection {
                        axis,
                        verified: i.verified,
                    },
                )
            }
            Origin::Energy => (
                "energy integral".to_string(),
                Method::EnergyIntegral {
                    verified: i.verified,
                },
            ),
            Origin::Jacobi => (
                "Jacobi integral".to_string(),
                Method::JacobiIntegral {
                    verified: i.verified,
                },
            ),
        };
        steps.push(step(name, Value::Integral(i), method));
    }
    steps
}

fn reactions<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    let mut steps = Vec::new();
    if let Some(r) = &d.reactions {
        let basis = tree.frame_name(r.basis).to_string();
        steps.extend(r.values.iter().map(|(u, value)| {
            step(
                u.to_string(),
                Value::Solved(u, value),
                Method::ResultantEquation {
                    basis: basis.clone(),
                },
            )
        }));
    }
    if let Some(m) = &d.moment_unknowns {
        let axes: Vec<String> = m
            .equations
            .iter()
            .map(|e| tree.unit_vector_name(e.axis).to_string())
            .collect();
        steps.extend(m.values.iter().map(|(u, value)| {
            step(
                u.to_string(),
                Value::Solved(u, value),
                Method::MomentProjections { axes: axes.clone() },
            )
        }));
    }
    steps
}

fn approximations<'d>(d: &'d Derivation, tree: &FrameTree) -> Vec<Step<'d>> {
    let mut steps: Vec<Step<'d>> = d
        .approximations
        .iter()
        .map(|a| {
            step(
                a.label.clone(),
                Value::Approximation(a),
                Method::Approximation {
                    label: a.label.clone(),
                    basis: tree.frame_name(a.basis).to_string(),
                },
            )
        })
        .collect();
    steps.extend(d.steady_motions.iter().map(|s| {
        step(
            "steady motion",
            Value::SteadyMotion(s),
            Method::SteadyMotion,
        )
    }));
    steps
}

fn solved(d: &Derivation) -> Vec<Step<'_>> {
    let s = &d.solved;
    let mut steps = vec![
        step(
            "mass matrix",
            Value::Matrix(&s.mass_matrix),
            Method::MassMatrix,
        ),
        step("forcing", Value::List(&s.forcing), Method::Forcing),
    ];
    if let Some(accelerations) = s.accelerations() {
        steps.extend(
            s.accelerations_of
                .iter()
                .zip(accelerations)
                .map(|(q, a)| step(q.to_string(), Value::Solved(q, a), Method::Cramer)),
        );
    }
    steps.extend(s.singularities().iter().map(|x| {
        step(
            "singular configuration",
            Value::Singularity(x),
            Method::Singularity,
        )
    }));
    steps.push(step(
        "Lagrange cross-check",
        Value::Lagrange(&d.lagrange),
        Method::Lagrange,
    ));
    steps
}

fn checks(d: &Derivation) -> Vec<Step<'_>> {
    d.checks
        .iter()
        .map(|c| step(c.label.clone(), Value::Check(c), Method::ExactCheck))
        .collect()
}
