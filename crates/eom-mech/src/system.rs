//! The derivation of a system of bodies, as a worked solution: per body its
//! kinematics and its kinetic and dynamic screws at the mass center;
//! Kane's equations, one per generalized speed, with the partial velocities
//! and partial angular velocities that form them; the solved form; first
//! integrals verified on the motion; the reactions of the joints that carry
//! unknowns, each from an isolation; the Lagrange cross-check; and the
//! model's checks.
//!
//! A version-1 model (one rigid body about a fixed point) keeps the exam's
//! derivation in [`crate::derive`]; this is the derivation of everything
//! else. The speeds are the coordinates' rates.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, Vector};

use crate::checks::{self, Answers, CheckOutcome};
use crate::dynamics;
use crate::evaluate::Value;
use crate::inertia::InertiaOperator;
use crate::isolation::{self, IsolatedEquations, JointReactions};
use crate::joints;
use crate::kane::{self, BodyMotion, KaneEquations, KaneSystem, Load};
use crate::kinematics;
use crate::lagrange_system::{self, LagrangeEquations, LagrangeTerms};
use crate::model::{BodySet, Method, Model, Quantity};
use crate::screw::Screw;
use crate::solved::{self, SolvedForm};
use crate::speeds::{simplest_writing, Speeds};
use crate::DeriveError;
use crate::PointId;

/// One body's (or particle's) motion and kinetics.
#[derive(Clone, Debug)]
pub struct SystemBody {
    /// The body's frame name, or the particle's name.
    pub name: String,
    /// Its frame, `None` for a particle.
    pub frame: Option<FrameId>,
    /// Its mass center (the particle's point).
    pub center: PointId,
    /// Its mass.
    pub mass: Expr,
    /// ω, α, v_G, a_G and the central inertia.
    pub motion: BodyMotion,
    /// {m v_G ; H_G}.
    pub kinetic_screw: Screw,
    /// {m a_G ; D_G}.
    pub dynamic_screw: Screw,
    /// The velocity and acceleration of its material point at each of its
    /// joints' points, in the joints' order (none for a particle).
    pub joint_points: Vec<JointPointMotion>,
}

/// The motion of a body's material point at a joint's point P:
/// v(P, B) = v(G) + ω × GP and a(P, B) = a(G) + α × GP + ω × (ω × GP).
#[derive(Clone, Debug)]
pub struct JointPointMotion {
    /// The joint's index in the model (the first at the point).
    pub joint: usize,
    /// The joint's point.
    pub point: PointId,
    /// v(P, B).
    pub velocity: Vector,
    /// a(P, B).
    pub acceleration: Vector,
}

/// A first integral of a system, verified on the motion.
#[derive(Clone, Debug)]
pub struct SystemIntegral {
    /// The conserved expression.
    pub value: Expr,
    /// Why it is conserved.
    pub origin: IntegralOrigin,
    /// Whether its time derivative vanishes on the solved accelerations.
    pub verified: bool,
}

/// Where a first integral of a system comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegralOrigin {
    /// T + V, no load but conservative ones working.
    Energy,
    /// ∂L/∂q̇ of a coordinate L does not depend on, on which no other load
    /// works.
    Momentum(Symbol),
}

/// The whole derivation of a system.
#[derive(Clone, Debug)]
pub struct SystemDerivation {
    /// The model.
    pub model: Model,
    /// Every body, then every particle.
    pub bodies: Vec<SystemBody>,
    /// Kane's equations F_r + F_r* = 0.
    pub kane: KaneEquations,
    /// M(q)·q̈ = f(q, q̇), from Kane's equations.
    pub solved: SolvedForm,
    /// T.
    pub kinetic_energy: Expr,
    /// V: gravity's, plus that of every load that derives from a
    /// potential ([`SystemDerivation::load_potentials`]).
    pub potential_energy: Expr,
    /// Each load that derives from a potential, by label, with its V
    /// (dV/dt = −its power): a spring, a constant torque about a fixed axis.
    pub load_potentials: Vec<(String, Expr)>,
    /// The loads whose power vanishes identically: they do no work.
    pub idle_loads: Vec<String>,
    /// The first integrals found.
    pub integrals: Vec<SystemIntegral>,
    /// The unknowns of each joint that carries them.
    pub reactions: Vec<JointReactions>,
    /// The Newton–Euler isolations the model asks for, cross-checked.
    pub isolations: Vec<IsolatedEquations>,
    /// Whether Lagrange's inertia terms and gravity's generalized forces
    /// equal Kane's exactly (term by term, before any acceleration is
    /// solved); `None` for a constrained system, whose Lagrange equations
    /// would need the constraints' multipliers.
    pub lagrange_agrees: Option<bool>,
    /// Lagrange's equations, when the model asks for `method lagrange`:
    /// then the solved form is theirs, and Kane's cross-check them.
    pub lagrange: Option<LagrangeEquations>,
    /// The isolations beyond each joint, when the model asks for `method
    /// newton-euler`: its equations of motion, each cross-checked on the
    /// motion of Kane's (which give the solved form).
    pub newton_euler: Option<Vec<IsolatedEquations>>,
    /// The analyses of the model's `linearize` statements.
    pub linearizations: Vec<crate::linearize::Linearization>,
    /// The model's `check` statements.
    pub checks: Vec<CheckOutcome>,
}

/// Derives a system of bodies with Kane's method, or Lagrange's when the
/// model asks for it.
pub fn derive_system(model: &Model) -> Result<SystemDerivation, DeriveError> {
    joints::check(model)?;
    let tree = &model.tree;
    let kinematics = SpeedKinematics(model.speeds.as_ref());
    let bodies = system_bodies(model, &kinematics)?;
    let kane_system = KaneSystem {
        speeds: kinematics.speed_symbols(model, 0),
        bodies: bodies.iter().map(|b| b.motion.clone()).collect(),
        gravity: gravity_field(model),
        loads: loads(model, &kinematics)?,
    };
    let kane = kane::equations(tree, &kane_system)?;
    let kinetic_energy = kinetic_energy(model, &bodies);
    let gravity_potential = potential_energy(model, &bodies)?;
    let (load_potentials, idle_loads) = load_potentials(model, &kinematics, &kane_system);
    let potential_energy = Expr::sum(
        std::iter::once(&gravity_potential).chain(load_potentials.iter().map(|(_, v)| v)),
    );
    let kinetic_energy_in_rates = kinematics.in_rates(&kinetic_energy);
    let gravity = gravity_shares(model, &bodies, &kane);
    let lagrange = (model.method == Some(Method::Lagrange)).then(|| {
        let others: Vec<Expr> = kane
            .active
            .iter()
            .zip(&gravity)
            .map(|(f, g)| f.sub(g))
            .collect();
        lagrange_system::equations(model, &kinetic_energy_in_rates, &gravity_potential, &others)
    });
    let equations: Vec<Expr> = match &lagrange {
        Some(l) => l.terms.iter().map(LagrangeTerms::residual).collect(),
        // −(F_r + F_r*) = 0: the mass matrix of −F_r* is positive definite.
        None => kane.residuals().iter().map(Expr::neg).collect(),
    };
    let solved = solved::solve_with_multipliers(
        &equations,
        kinematics.speed_symbols(model, 1),
        model.speeds.clone(),
        model.constrained.as_ref().and_then(|c| c.implicit.clone()),
        || "the equations of motion do not determine the accelerations".to_string(),
    )?;
    let lagrange_agrees = model.constrained.is_none().then(|| {
        lagrange_agrees(
            model,
            &kinematics,
            &kane,
            &gravity,
            &kinetic_energy_in_rates,
            &gravity_potential,
        )
    });
    let integrals = integrals(
        model,
        &kinematics,
        &kinetic_energy,
        &kinetic_energy_in_rates,
        (&potential_energy, load_potentials.len() + idle_loads.len()),
        &solved,
    );
    let reactions = isolation::solve_joints(model, &bodies, &solved)?;
    if let Some(unused) = model.unknowns.iter().find(|u| {
        isolation::unknown_in_accelerations(&reactions, &Symbol::unknown(&u.name)).is_none()
    }) {
        return Err(DeriveError::UnusedUnknown(unused.name.clone()));
    }
    let unknown = |s: &Symbol| isolation::unknown_in_accelerations(&reactions, s).cloned();
    let isolations = model
        .isolations
        .iter()
        .map(|i| isolation::isolated_equations(model, &bodies, i, &solved, &unknown))
        .collect::<Result<Vec<_>, _>>()?;
    if model.method == Some(Method::Lagrange) && lagrange_agrees != Some(true) {
        return Err(DeriveError::CrossCheckFailed("Lagrange's equations".into()));
    }
    let newton_euler = match model.method {
        Some(Method::NewtonEuler) => Some(
            crate::newton_euler::joint_isolations(model)?
                .iter()
                .map(|i| isolation::isolated_equations(model, &bodies, i, &solved, &unknown))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        _ => None,
    };
    if let Some(isolations) = &newton_euler {
        if isolations
            .iter()
            .flat_map(|i| &i.equations)
            .any(|e| !e.agrees)
        {
            return Err(DeriveError::CrossCheckFailed(
                "the Newton–Euler equations".into(),
            ));
        }
    }
    let linearizations = crate::linearize::linearize_all(model, &solved)?;
    let mut derivation = SystemDerivation {
        model: model.clone(),
        bodies,
        kane,
        solved,
        kinetic_energy,
        potential_energy,
        load_potentials,
        idle_loads,
        integrals,
        reactions,
        isolations,
        lagrange_agrees,
        lagrange,
        newton_euler,
        linearizations,
        checks: Vec::new(),
    };
    derivation.checks = checks::run(&derivation);
    Ok(derivation)
}

fn system_bodies(
    model: &Model,
    kinematics: &SpeedKinematics<'_>,
) -> Result<Vec<SystemBody>, DeriveError> {
    let tree = &model.tree;
    let mut out = Vec::new();
    for body in &model.bodies {
        let inertia = dynamics::inertia_of(model, body, body.center)?;
        let omega = tree.angular_velocity(body.frame);
        let mut b = system_body(
            model,
            kinematics,
            tree.frame_name(body.frame).to_string(),
            Some(body.frame),
            body.center,
            &body.mass,
            omega,
            inertia,
        )?;
        b.joint_points = joint_points(model, kinematics, body.frame, &b)?;
        out.push(b);
    }
    for particle in &model.particles {
        let referential = tree.referential();
        let zero = || [Expr::zero(), Expr::zero(), Expr::zero()];
        let inertia = InertiaOperator {
            at: model.point_name(particle.at).to_string(),
            frame: referential,
            matrix: [zero(), zero(), zero()],
            given_in: referential,
            kept_by_rotation: false,
        };
        out.push(system_body(
            model,
            kinematics,
            particle.name.clone(),
            None,
            particle.at,
            &particle.mass,
            Vector::zero(),
            inertia,
        )?);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn system_body(
    model: &Model,
    speeds: &SpeedKinematics<'_>,
    name: String,
    frame: Option<FrameId>,
    center: PointId,
    mass: &Expr,
    omega: Vector,
    central_inertia: InertiaOperator,
) -> Result<SystemBody, DeriveError> {
    let tree = &model.tree;
    let (v, a, omega, alpha) = match speeds.0 {
        None => {
            let (v, a) = kinematics::velocity_and_acceleration(model, center)?;
            let alpha = tree.derivative(&omega);
            (v, a, omega, alpha)
        }
        Some(speeds) => {
            let (v, _) = kinematics::velocity_and_acceleration(model, center)?;
            let v = simplest_writing(tree, &speeds.vector_in_speeds(&v));
            let omega = simplest_writing(tree, &speeds.vector_in_speeds(&omega));
            let a = simplest_writing(tree, &speeds.derivative(tree, &v));
            let alpha = simplest_writing(tree, &speeds.derivative(tree, &omega));
            (v, a, omega, alpha)
        }
    };
    let h = central_inertia.apply(tree, &omega);
    let d = central_inertia
        .apply(tree, &alpha)
        .add(&tree.cross(&omega, &h));
    let screw = |resultant: Vector, moment: Vector| Screw {
        point: model.point_name(center).to_string(),
        resultant,
        moment,
    };
    Ok(SystemBody {
        name,
        frame,
        center,
        mass: mass.clone(),
        kinetic_screw: screw(v.scale(mass), h),
        dynamic_screw: screw(a.scale(mass), d),
        joint_points: Vec::new(),
        motion: BodyMotion {
            frame: frame.unwrap_or_else(|| tree.referential()),
            mass: mass.clone(),
            omega,
            alpha,
            center_velocity: v,
            center_acceleration: a,
            central_inertia,
        },
    })
}

/// The motion of the body's material point at each point where one of its
/// joints acts, from its mass center's: the rigid-body transport, so that
/// the point need not be defined in the body's frame (a slider's point on
/// the body it slides on, a rolling contact).
fn joint_points(
    model: &Model,
    speeds: &SpeedKinematics<'_>,
    frame: FrameId,
    b: &SystemBody,
) -> Result<Vec<JointPointMotion>, DeriveError> {
    let tree = &model.tree;
    let m = &b.motion;
    let mut out: Vec<JointPointMotion> = Vec::new();
    for (k, joint) in model.joints.iter().enumerate() {
        let listed = out.iter().any(|p| p.point == joint.at);
        if listed || (joint.on != frame && joint.from != frame) {
            continue;
        }
        let r = kinematics::relative_position(model, b.center, joint.at)?;
        let w_r = tree.cross(&m.omega, &r);
        let velocity = m.center_velocity.add(&w_r);
        let acceleration = m
            .center_acceleration
            .add(&tree.cross(&m.alpha, &r))
            .add(&tree.cross(&m.omega, &w_r));
        out.push(JointPointMotion {
            joint: k,
            point: joint.at,
            velocity: speeds.simplest(tree, &velocity),
            acceleration: speeds.simplest(tree, &acceleration),
        });
    }
    Ok(out)
}

fn gravity_field(model: &Model) -> Option<Vector> {
    model
        .gravity
        .as_ref()
        .map(|g| g.direction.scale(&g.magnitude))
}

/// The applied forces and torques. Ideal joints are absent: the joints'
/// kinematics are checked, so their reactions do no work.
fn loads(model: &Model, speeds: &SpeedKinematics<'_>) -> Result<Vec<Load>, DeriveError> {
    let mut out = Vec::new();
    for f in &model.forces {
        out.push(Load::Force {
            label: f.name.clone(),
            force: speeds.vector(&f.vector),
            velocity: speeds.vector(&kinematics::velocity_and_acceleration(model, f.at)?.0),
        });
    }
    for t in &model.torques {
        let body = model
            .bodies
            .iter()
            .position(|b| b.frame == t.on)
            .ok_or_else(|| DeriveError::NoBodyOnFrame(model.tree.frame_name(t.on).to_string()))?;
        out.push(Load::Torque {
            label: t.name.clone(),
            torque: speeds.vector(&t.vector),
            body,
        });
    }
    Ok(out)
}

/// The loads that derive from a potential, each with its V, found from
/// its power Σ Qᵢ q̇ᵢ ([`crate::potential::from_power`], proved exact), and
/// the loads whose power is identically zero. Under constraints the rates
/// are not independent, and none is counted.
fn load_potentials(
    model: &Model,
    speeds: &SpeedKinematics<'_>,
    system: &KaneSystem,
) -> (Vec<(String, Expr)>, Vec<String>) {
    if model.constrained.is_some() {
        return (Vec::new(), Vec::new());
    }
    let tree = &model.tree;
    let coordinates = model.coordinate_symbols(0);
    let mut idle = Vec::new();
    let potentials = system
        .loads
        .iter()
        .filter_map(|load| {
            let (label, power) = match load {
                Load::Force {
                    label,
                    force,
                    velocity,
                } => (label, tree.dot(force, velocity)),
                Load::Torque {
                    label,
                    torque,
                    body,
                } => (label, tree.dot(torque, &system.bodies[*body].omega)),
            };
            let power = speeds.in_rates(&power);
            if power.is_zero() {
                idle.push(label.clone());
                return None;
            }
            let v = crate::potential::from_power(&power, &coordinates)?;
            Some((label.clone(), v))
        })
        .collect();
    (potentials, idle)
}

/// T = Σ ½ m v_G² + ½ ω·H_G.
fn kinetic_energy(model: &Model, bodies: &[SystemBody]) -> Expr {
    let tree = &model.tree;
    let half = Expr::frac(1, 2);
    bodies.iter().fold(Expr::zero(), |total, b| {
        let translation = tree.dot(&b.motion.center_velocity, &b.kinetic_screw.resultant);
        let rotation = tree.dot(&b.motion.omega, &b.kinetic_screw.moment);
        total.add(&translation.add(&rotation).mul(&half))
    })
}

/// V = −Σ m g·OG, from a fixed point O.
fn potential_energy(model: &Model, bodies: &[SystemBody]) -> Result<Expr, DeriveError> {
    let Some(g) = gravity_field(model) else {
        return Ok(Expr::zero());
    };
    let tree = &model.tree;
    let mut total = Expr::zero();
    for b in bodies {
        let (_, r) = kinematics::position(model, b.center)?;
        total = total.sub(&tree.dot(&g.scale(&b.mass), &r));
    }
    Ok(total)
}

/// Lagrange's inertia terms d/dt ∂T/∂q̇ⱼ − ∂T/∂qⱼ are −Σᵣ Wᵣⱼ F_r* (Kane's
/// generalized inertia forces in the speeds, F_r = Σⱼ ∂q̇ⱼ/∂uᵣ F_j), and
/// gravity's generalized forces are −∂V/∂qⱼ, exactly (term by term, before
/// any acceleration is solved): the two methods give the same equations.
/// `t` is T in the rates; W is the identity when the speeds are the rates.
fn lagrange_agrees(
    model: &Model,
    speeds: &SpeedKinematics<'_>,
    kane: &KaneEquations,
    gravity: &[Expr],
    t: &Expr,
    v: &Expr,
) -> bool {
    let coordinates = model.coordinate_symbols(0);
    let rates = model.coordinate_symbols(1);
    let w = speeds.matrix(model);
    let transposed = |j: usize, per_speed: &[Expr]| {
        per_speed
            .iter()
            .zip(&w)
            .fold(Expr::zero(), |s, (f, row)| s.add(&row[j].mul(f)))
    };
    coordinates
        .iter()
        .zip(&rates)
        .enumerate()
        .all(|(j, (q, qd))| {
            let inertial = speeds.expr(&t.partial(qd).dt().sub(&t.partial(q)));
            inertial.add(&transposed(j, &kane.inertia)).is_zero()
                && transposed(j, gravity).add(&v.partial(q)).is_zero()
        })
}

/// Gravity's share of each generalized active force: Σ m g·∂v_G/∂u_r.
fn gravity_shares(model: &Model, bodies: &[SystemBody], kane: &KaneEquations) -> Vec<Expr> {
    let tree = &model.tree;
    let g = gravity_field(model).unwrap_or_else(Vector::zero);
    kane.partial_velocities
        .iter()
        .map(|partials| {
            bodies
                .iter()
                .zip(partials)
                .fold(Expr::zero(), |s, (b, pv)| {
                    s.add(&tree.dot(&g.scale(&b.mass), pv))
                })
        })
        .collect()
}

/// T + V when only gravity works and nothing is imposed as a function of
/// time; the momentum ∂L/∂q̇ of each coordinate L does not depend on and
/// no other load works through. Each kept only when verified. `t` is T in
/// the speeds, `t_in_rates` the same in the rates (for the momenta).
fn integrals(
    model: &Model,
    speeds: &SpeedKinematics<'_>,
    t: &Expr,
    t_in_rates: &Expr,
    (v, loads_without_work_outside_v): (&Expr, usize),
    solved: &SolvedForm,
) -> Vec<SystemIntegral> {
    let no_other_loads = model.forces.len() + model.torques.len() == loads_without_work_outside_v;
    let timeless = !t.mentions(&Symbol::Time) && !v.mentions(&Symbol::Time);
    let lagrangian = t_in_rates.sub(v);
    let mut out = Vec::new();
    if no_other_loads && timeless {
        out.push((t.add(v), IntegralOrigin::Energy));
    }
    if no_other_loads {
        for (q, qd) in model
            .coordinate_symbols(0)
            .iter()
            .zip(model.coordinate_symbols(1))
        {
            if lagrangian.partial(q).is_zero() {
                let momentum = speeds.expr(&lagrangian.partial(&qd));
                out.push((momentum, IntegralOrigin::Momentum(q.clone())));
            }
        }
    }
    out.into_iter()
        .filter(|(value, _)| !value.is_constant())
        .map(|(value, origin)| SystemIntegral {
            verified: solved.constant_on_motion(&value),
            value,
            origin,
        })
        .filter(|i| i.verified)
        .collect()
}

/// The chosen speeds when there are, else the rates: what the kinematics
/// are written in.
struct SpeedKinematics<'m>(Option<&'m Speeds>);

impl SpeedKinematics<'_> {
    /// The speeds (order 0) or their rates (order 1).
    fn speed_symbols(&self, model: &Model, order: u32) -> Vec<Symbol> {
        match self.0 {
            Some(speeds) => speeds.symbols(order),
            None => model.coordinate_symbols(order + 1),
        }
    }

    fn expr(&self, e: &Expr) -> Expr {
        self.0.map_or_else(|| e.clone(), |s| s.in_speeds(e))
    }

    fn vector(&self, v: &Vector) -> Vector {
        self.0.map_or_else(|| v.clone(), |s| s.vector_in_speeds(v))
    }

    /// A vector already in the speeds in its simplest basis (as computed
    /// when the speeds are the rates).
    fn simplest(&self, tree: &eom_frames::FrameTree, v: &Vector) -> Vector {
        self.0
            .map_or_else(|| v.clone(), |_| simplest_writing(tree, v))
    }

    /// An expression in the speeds written in the rates, uᵢ by its
    /// definition.
    fn in_rates(&self, e: &Expr) -> Expr {
        let Some(speeds) = self.0 else {
            return e.clone();
        };
        e.substitute(&|s| {
            speeds
                .definitions
                .iter()
                .find(|d| d.symbol(0) == *s)
                .map(|d| d.definition.clone())
        })
        .expect("the speeds' definitions divide by nothing that vanishes")
    }

    /// W = ∂u/∂q̇, the identity when the speeds are the rates.
    fn matrix(&self, model: &Model) -> Vec<Vec<Expr>> {
        match self.0 {
            Some(speeds) => speeds.matrix.clone(),
            None => {
                let n = model.coordinates.len();
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| if i == j { Expr::one() } else { Expr::zero() })
                            .collect()
                    })
                    .collect()
            }
        }
    }
}

impl SystemDerivation {
    fn body_set<'a>(&'a self, set: &'a BodySet) -> impl Iterator<Item = &'a SystemBody> {
        self.bodies.iter().filter(move |b| set.contains(&b.name))
    }
}

impl Answers for SystemDerivation {
    fn model(&self) -> &Model {
        &self.model
    }

    fn quantity(&self, q: &Quantity) -> Option<Value> {
        let model = &self.model;
        let tree = &model.tree;
        Some(match q {
            Quantity::AngularVelocity(f) => Value::Vector(tree.angular_velocity(*f)),
            Quantity::AngularAcceleration(f) => Value::Vector(tree.angular_acceleration(*f)),
            Quantity::Velocity(p) => {
                Value::Vector(kinematics::velocity_and_acceleration(model, *p).ok()?.0)
            }
            Quantity::Acceleration(p) => {
                Value::Vector(kinematics::velocity_and_acceleration(model, *p).ok()?.1)
            }
            Quantity::Momentum(set) => Value::Vector(
                self.body_set(set)
                    .fold(Vector::zero(), |s, b| s.add(&b.kinetic_screw.resultant)),
            ),
            Quantity::KineticEnergy(set) => Value::Scalar(kinetic_energy(
                model,
                &self.body_set(set).cloned().collect::<Vec<_>>(),
            )),
            Quantity::PotentialEnergy(set) => Value::Scalar(
                potential_energy(model, &self.body_set(set).cloned().collect::<Vec<_>>()).ok()?,
            ),
            Quantity::AngularMomentum(p, set) => Value::Vector(self.moment_about(*p, set, false)?),
            Quantity::DynamicMoment(p, set) => Value::Vector(self.moment_about(*p, set, true)?),
        })
    }

    fn unknown(&self, s: &Symbol) -> Option<&Expr> {
        isolation::unknown_in_accelerations(&self.reactions, s)
    }

    fn solved(&self) -> &SolvedForm {
        &self.solved
    }
}

impl SystemDerivation {
    /// H(P) or D(P) of a set of bodies: each screw at its mass center
    /// moved to P.
    fn moment_about(&self, point: PointId, set: &BodySet, dynamic: bool) -> Option<Vector> {
        let tree = &self.model.tree;
        let mut total = Vector::zero();
        for b in self.body_set(set) {
            let screw = if dynamic {
                &b.dynamic_screw
            } else {
                &b.kinetic_screw
            };
            let r = kinematics::relative_position(&self.model, point, b.center).ok()?;
            total = total
                .add(&screw.moment)
                .add(&tree.cross(&r, &screw.resultant));
        }
        Some(total)
    }
}
