//! Questions 2 to 4: the kinetic, action and dynamic screws and the
//! fundamental theorem of dynamics projected on chosen axes.

use eom_cas::Expr;
use eom_frames::{FrameTree, UnitVector, Vector};

use crate::inertia::{self, InertiaOperator};
use crate::kinematics;
use crate::model::{Body, Model, PointId};
use crate::potential;
use crate::screw::Screw;
use crate::DeriveError;

/// One load's contribution to the action screw.
#[derive(Clone, Debug)]
pub struct Action {
    /// What it is (`gravity`, `joint at O`, a force's or torque's name).
    pub label: String,
    /// The load as a screw at the moment point.
    pub screw: Screw,
    /// Its power, F·v(P) + Γ·ω: zero for a load that does no work.
    pub power: Expr,
    /// Whether it is gravity.
    pub is_gravity: bool,
    /// Its potential: −F·OP for a force constant in the referential
    /// (gravity, a steady push), else V(q) with dV/dt = −power when the
    /// power is exact in the coordinates (a torsion or linear spring,
    /// [`crate::potential`]): then it is conservative, and T + V counts it
    /// instead of its work.
    pub potential: Option<Expr>,
}

/// The kinetic quantities about the moment point.
#[derive(Clone, Debug)]
pub struct Kinetics {
    /// The inertia operator used, at the moment point.
    pub inertia: InertiaOperator,
    /// {m v_G ; H_P}.
    pub kinetic_screw: Screw,
    /// {m a_G ; D_P}.
    pub dynamic_screw: Screw,
    /// The dynamic screw transported to the mass center.
    pub dynamic_screw_at_center: Screw,
    /// Whether D_P = dH_P/dt (P fixed or the mass center), which is what
    /// lets a projection be read as d/dt(H·X) − (dX/dt)·H.
    pub moment_is_derivative: bool,
}

/// The inertia operator of the (version-1) body about `point`, on the
/// simplest basis.
pub fn inertia_at(model: &Model, point: PointId) -> Result<InertiaOperator, DeriveError> {
    inertia_of(model, model.body(), point)
}

/// The inertia operator of `body` about `point`, on the simplest basis.
pub fn inertia_of(
    model: &Model,
    body: &Body,
    point: PointId,
) -> Result<InertiaOperator, DeriveError> {
    let tree = &model.tree;
    let spec = &body.inertia;
    inertia::check_constant_in_body(tree, &spec.matrix, spec.frame, body.frame)?;
    let components = |from: PointId, to: PointId| -> Result<[Expr; 3], DeriveError> {
        let r = kinematics::relative_position(model, from, to)?;
        Ok(tree.components(&r, spec.frame))
    };
    // Carry to the mass center, then to the point (parallel axes), on the
    // basis it is given in; only then look for the simplest basis, so that
    // the parallel-axis term takes part in the invariance test.
    let mut at_point = spec.matrix.clone();
    if spec.at != point {
        if spec.at != body.center {
            let r = components(spec.at, body.center)?;
            let term = inertia::parallel_axis_term(&body.mass, &r);
            at_point = inertia::add_matrices(&at_point, &term, -1);
        }
        if point != body.center {
            let r = components(point, body.center)?;
            let term = inertia::parallel_axis_term(&body.mass, &r);
            at_point = inertia::add_matrices(&at_point, &term, 1);
        }
    }
    let simplest = inertia::simplest_frame(tree, &at_point, spec.frame);
    Ok(InertiaOperator {
        at: model.point_name(point).to_string(),
        frame: simplest.frame,
        matrix: simplest.matrix,
        given_in: spec.frame,
        kept_by_rotation: simplest.kept_by_rotation,
    })
}

/// Whether a point is at rest in the referential.
pub fn is_fixed(model: &Model, point: PointId) -> bool {
    kinematics::position(model, point)
        .map(|(_, r)| model.tree.derivative(&r).is_zero(&model.tree))
        .unwrap_or(false)
}

/// The kinetic and dynamic screws about `point`.
pub fn kinetics(model: &Model, point: PointId, omega: &Vector) -> Result<Kinetics, DeriveError> {
    let tree = &model.tree;
    let mass = &model.body().mass;
    let center = model.body().center;
    let (v_center, a_center) = kinematics::velocity_and_acceleration(model, center)?;
    let fixed = is_fixed(model, point);
    let (inertia, h, d) = if fixed || point == center {
        let inertia = inertia_at(model, point)?;
        let h = inertia.apply(tree, omega);
        let d = tree.derivative(&h);
        (inertia, h, d)
    } else {
        let inertia = inertia_at(model, center)?;
        let h_center = inertia.apply(tree, omega);
        let r = kinematics::relative_position(model, point, center)?;
        let h = h_center.add(&tree.cross(&r, &v_center.scale(mass)));
        let d = tree
            .derivative(&h_center)
            .add(&tree.cross(&r, &a_center.scale(mass)));
        (inertia, h, d)
    };
    let dynamic = Screw {
        point: model.point_name(point).to_string(),
        resultant: a_center.scale(mass),
        moment: d,
    };
    let to_point = kinematics::relative_position(model, center, point)?;
    Ok(Kinetics {
        inertia,
        kinetic_screw: Screw {
            point: model.point_name(point).to_string(),
            resultant: v_center.scale(mass),
            moment: h,
        },
        dynamic_screw_at_center: dynamic.transported(tree, model.point_name(center), &to_point),
        dynamic_screw: dynamic,
        moment_is_derivative: fixed || point == center,
    })
}

/// What kind of force a load is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Load {
    Gravity,
    Joint,
    Applied,
}

/// Every load as a screw about `point`, with its power.
pub fn actions(model: &Model, point: PointId, omega: &Vector) -> Result<Vec<Action>, DeriveError> {
    let tree = &model.tree;
    let force_at =
        |label: String, at: PointId, f: &Vector, kind: Load| -> Result<Action, DeriveError> {
            let r = kinematics::relative_position(model, point, at)?;
            let (v, _) = kinematics::velocity_and_acceleration(model, at)?;
            // A reaction's unknowns are not constants of the motion, so a
            // joint never has a potential, whatever its components.
            let constant = kind != Load::Joint && tree.derivative(f).is_zero(tree);
            let power = tree.dot(f, &v);
            let potential = if constant {
                let (_, position) = kinematics::position(model, at)?;
                Some(tree.dot(f, &position).neg())
            } else if kind == Load::Applied {
                // A spring's force: conservative when its power is exact.
                potential::from_power(&power, &model.coordinate_symbols(0))
            } else {
                None
            };
            Ok(Action {
                label,
                screw: Screw {
                    point: model.point_name(point).to_string(),
                    resultant: f.clone(),
                    moment: tree.cross(&r, f),
                },
                power,
                is_gravity: kind == Load::Gravity,
                potential,
            })
        };
    let mut out = Vec::new();
    if let Some(g) = &model.gravity {
        let weight = g.direction.scale(&model.body().mass.mul(&g.magnitude));
        out.push(force_at(
            "gravity".into(),
            model.body().center,
            &weight,
            Load::Gravity,
        )?);
    }
    for j in &model.joints {
        let reaction = if j.on == model.body().frame {
            j.reaction.clone()
        } else {
            j.reaction.neg()
        };
        out.push(force_at(
            format!("joint at {}", model.point_name(j.at)),
            j.at,
            &reaction,
            Load::Joint,
        )?);
    }
    for f in &model.forces {
        out.push(force_at(f.name.clone(), f.at, &f.vector, Load::Applied)?);
    }
    for t in &model.torques {
        let power = tree.dot(&t.vector, omega);
        // A torsion spring's torque −k θ u: conservative when its power is
        // exact.
        let potential = potential::from_power(&power, &model.coordinate_symbols(0));
        out.push(Action {
            label: t.name.clone(),
            screw: Screw {
                point: model.point_name(point).to_string(),
                resultant: Vector::zero(),
                moment: t.vector.clone(),
            },
            power,
            is_gravity: false,
            potential,
        });
    }
    Ok(out)
}

/// The action screw: the sum of the loads at `point`.
pub fn total(actions: &[Action], point: &str) -> Screw {
    actions.iter().fold(
        Screw {
            point: point.to_string(),
            resultant: Vector::zero(),
            moment: Vector::zero(),
        },
        |acc, a| acc.plus(&a.screw),
    )
}

/// One projection of the moment equation, D_P·X = M_P·X.
#[derive(Clone, Debug)]
pub struct ProjectedEquation {
    /// The axis X.
    pub axis: UnitVector,
    /// H_P·X, for the exam's reading d/dt(H·X) − (dX/dt)·H.
    pub momentum: Expr,
    /// (dX/dt)·H_P.
    pub transport: Expr,
    /// D_P·X, the dynamic side.
    pub dynamic: Expr,
    /// M_P·X, the actions' side.
    pub actions: Expr,
}

impl ProjectedEquation {
    /// dynamic − actions, zero on the motion.
    pub fn residual(&self) -> Expr {
        self.dynamic.sub(&self.actions)
    }
}

/// Projects D = M on each axis.
pub fn project(
    tree: &FrameTree,
    kinetics: &Kinetics,
    actions: &Screw,
    axes: &[UnitVector],
) -> Vec<ProjectedEquation> {
    let h = &kinetics.kinetic_screw.moment;
    axes.iter()
        .map(|x| {
            let unit = Vector::unit(*x);
            let dx = tree.unit_vector_derivative(*x);
            ProjectedEquation {
                axis: *x,
                momentum: tree.dot(h, &unit),
                transport: tree.dot(&dx, h),
                dynamic: tree.dot(&kinetics.dynamic_screw.moment, &unit),
                actions: tree.dot(&actions.moment, &unit),
            }
        })
        .collect()
}

/// The default axes: each coordinate's rotation axis, in the order of the
/// rotations.
pub fn default_axes(model: &Model) -> Result<Vec<UnitVector>, DeriveError> {
    let tree = &model.tree;
    let mut axes = Vec::new();
    for c in &model.coordinates {
        let q = Expr::coord(&c.name, 0);
        let axis = tree
            .frames()
            .filter_map(|f| tree.rotation(f))
            .find(|(angle, _)| angle.equals(&q))
            .map(|(_, axis)| axis)
            .ok_or_else(|| DeriveError::NoDefaultAxis(c.name.clone()))?;
        axes.push(axis);
    }
    Ok(axes)
}

/// The moment point: the `equations` statement's, else the fixed point of
/// a joint, else the mass center.
pub fn moment_point(model: &Model) -> PointId {
    if let Some(p) = &model.equations {
        return p.at;
    }
    model
        .joints
        .iter()
        .map(|j| j.at)
        .find(|p| is_fixed(model, *p))
        .unwrap_or(model.body().center)
}
