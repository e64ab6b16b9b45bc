//! The unknowns of a joint, solved from an isolation: the bodies on the far
//! side of the joint (those its `on` frame reaches through the other
//! joints) isolated together, their resultant and moment equations about
//! the joint's point written with the joint's reaction, the solved
//! accelerations substituted, and the equations solved for the joint's
//! unknowns. The joints inside the isolated set act between its bodies and
//! cancel; a joint that crosses its boundary would bring its own unknown
//! reactions, so the isolation is refused.
//!
//! The isolations a model asks for (`equations of B1, ... moment at P on
//! ...`) are the same equations for the named set, with the reactions of
//! every joint on its boundary, projected on the axes given and
//! cross-checked against Kane's equations ([`isolated_equations`]).

use std::collections::BTreeSet;

use eom_cas::{solve_linear, Expr, Symbol};
use eom_frames::{FrameId, Vector};

use crate::joints;
use crate::kinematics;
use crate::model::{Isolation, Joint, Model};
use crate::reactions::{basis_of, independent_rows};
use crate::solved::SolvedForm;
use crate::system::SystemBody;
use crate::DeriveError;
use crate::PointId;

/// A joint's unknowns, solved.
#[derive(Clone, Debug)]
pub struct JointReactions {
    /// The joint's index in the model.
    pub joint: usize,
    /// The bodies isolated (names, as in the model).
    pub isolated: Vec<String>,
    /// Each unknown with its value (in q, q̇), in declaration order.
    pub values: Vec<(Symbol, Expr)>,
    /// The same values before the accelerations are replaced by their
    /// solved values (in q, q̇, q̈): what a check is decided with, since
    /// they stay linear in q̈ and free of det M.
    pub in_accelerations: Vec<Expr>,
}

/// The value of unknown `s` before the accelerations are replaced (in q,
/// q̇, q̈), when a joint's isolation solved it.
pub fn unknown_in_accelerations<'r>(
    reactions: &'r [JointReactions],
    s: &Symbol,
) -> Option<&'r Expr> {
    reactions.iter().find_map(|r| {
        let i = r.values.iter().position(|(u, _)| u == s)?;
        Some(&r.in_accelerations[i])
    })
}

/// The unknowns of every joint that carries some.
pub fn solve_joints(
    model: &Model,
    bodies: &[SystemBody],
    solved: &SolvedForm,
) -> Result<Vec<JointReactions>, DeriveError> {
    let mut out = Vec::new();
    for (index, joint) in model.joints.iter().enumerate() {
        let unknowns = unknowns_of(model, joint);
        if unknowns.is_empty() {
            continue;
        }
        out.push(solve_joint(model, bodies, solved, index, &unknowns)?);
    }
    Ok(out)
}

fn unknowns_of(model: &Model, joint: &Joint) -> Vec<Symbol> {
    let mentioned = |s: &Symbol| {
        [&joint.reaction, &joint.moment]
            .iter()
            .any(|v| v.terms().iter().any(|(_, c)| c.mentions(s)))
    };
    model
        .unknown_symbols()
        .into_iter()
        .filter(mentioned)
        .collect()
}

/// The frames the `on` side of joint `index` reaches without crossing it.
pub(crate) fn far_side(model: &Model, index: usize) -> BTreeSet<FrameId> {
    let mut side = BTreeSet::from([model.joints[index].on]);
    loop {
        let before = side.len();
        for (k, j) in model.joints.iter().enumerate() {
            if k == index {
                continue;
            }
            if side.contains(&j.from) || side.contains(&j.on) {
                side.insert(j.from);
                side.insert(j.on);
            }
        }
        if side.len() == before {
            return side;
        }
    }
}

fn solve_joint(
    model: &Model,
    bodies: &[SystemBody],
    solved: &SolvedForm,
    index: usize,
    unknowns: &[Symbol],
) -> Result<JointReactions, DeriveError> {
    let tree = &model.tree;
    let joint = &model.joints[index];
    let label = joints::joint_label(model, joint);
    let side = far_side(model, index);
    if side.contains(&tree.referential()) || side.contains(&joint.from) {
        return Err(DeriveError::NoIsolation(label));
    }
    // A body joined to nothing, or a particle (which no joint names), may
    // press on the far side without any declared joint: the isolation
    // would miss its load, so the reaction is refused rather than wrong.
    let joined = |f: FrameId| model.joints.iter().any(|j| j.from == f || j.on == f);
    if !model.particles.is_empty() || model.bodies.iter().any(|b| !joined(b.frame)) {
        return Err(DeriveError::UndeclaredContact(label));
    }
    let isolated: Vec<&SystemBody> = bodies
        .iter()
        .filter(|b| b.frame.is_some_and(|f| side.contains(&f)))
        .collect();
    let (resultant, moment) = residuals(model, &isolated, &side, joint)?;
    let on_motion = |e: Expr| solved.on_motion(&e).unwrap_or_else(|| solved.in_speeds(&e));
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for v in [&resultant, &moment] {
        let with_unknowns = Vector::from_terms(
            v.terms()
                .iter()
                .filter(|(_, c)| unknowns.iter().any(|u| c.mentions(u)))
                .cloned(),
        );
        let basis = basis_of(tree, &with_unknowns);
        for component in tree.components(v, basis) {
            let (coefficients, rest) = component
                .linear_split(unknowns)
                .ok_or(DeriveError::ReactionsNotLinear)?;
            // Σ cⱼ uⱼ + rest = 0  ⇒  Σ cⱼ uⱼ = −rest
            rows.push(coefficients);
            rhs.push(rest.neg());
        }
    }
    let chosen =
        independent_rows(&rows, unknowns.len()).ok_or(DeriveError::ReactionsUndetermined)?;
    let m: Vec<Vec<Expr>> = chosen.iter().map(|&i| rows[i].clone()).collect();
    let b: Vec<Expr> = chosen.iter().map(|&i| rhs[i].clone()).collect();
    let x = solve_linear(&m, &b).map_err(|_| DeriveError::ReactionsUndetermined)?;
    Ok(JointReactions {
        joint: index,
        isolated: isolated.iter().map(|b| b.name.clone()).collect(),
        values: unknowns
            .iter()
            .cloned()
            .zip(x.iter().cloned().map(on_motion))
            .collect(),
        in_accelerations: x,
    })
}

/// The isolated set's resultant and moment equations about the joint's
/// point A, each as a vector that vanishes: Σ m a_G − Σ F − R and
/// Σ (D_G + AG × m a_G) − Σ M_A(F) − M.
fn residuals(
    model: &Model,
    isolated: &[&SystemBody],
    side: &BTreeSet<FrameId>,
    joint: &Joint,
) -> Result<(Vector, Vector), DeriveError> {
    // The reaction acts at A: it has no moment about A.
    let (resultant, moment) = set_residuals(model, isolated, side, joint.at)?;
    Ok((resultant.sub(&joint.reaction), moment.sub(&joint.moment)))
}

/// Σ m a_G − Σ F and Σ (D_G + AG × m a_G) − Σ M_A(F) of a set of bodies
/// (gravity, forces at points of its bodies, torques on them), without any
/// joint's reaction.
fn set_residuals(
    model: &Model,
    isolated: &[&SystemBody],
    side: &BTreeSet<FrameId>,
    at: PointId,
) -> Result<(Vector, Vector), DeriveError> {
    let tree = &model.tree;
    let arm = |point: PointId| kinematics::relative_position(model, at, point);
    let mut resultant = Vector::zero();
    let mut moment = Vector::zero();
    let g = model
        .gravity
        .as_ref()
        .map(|g| g.direction.scale(&g.magnitude));
    for b in isolated {
        let r = arm(b.center)?;
        let inertial = &b.dynamic_screw.resultant;
        resultant = resultant.add(inertial);
        moment = moment
            .add(&b.dynamic_screw.moment)
            .add(&tree.cross(&r, inertial));
        if let Some(g) = &g {
            let weight = g.scale(&b.mass);
            resultant = resultant.sub(&weight);
            moment = moment.sub(&tree.cross(&r, &weight));
        }
    }
    for f in &model.forces {
        if acts_on_side(model, f.at, side)? {
            resultant = resultant.sub(&f.vector);
            moment = moment.sub(&tree.cross(&arm(f.at)?, &f.vector));
        }
    }
    for t in model.torques.iter().filter(|t| side.contains(&t.on)) {
        moment = moment.sub(&t.vector);
    }
    Ok((resultant, moment))
}

/// Whether the material point at `point` of some frame of the side moves
/// as the point itself: the point is fixed in that body.
fn acts_on_side(
    model: &Model,
    point: PointId,
    side: &BTreeSet<FrameId>,
) -> Result<bool, DeriveError> {
    let (v, _) = kinematics::velocity_and_acceleration(model, point)?;
    for frame in side {
        if joints::body_on(model, *frame).is_none() {
            continue;
        }
        let material = joints::material_velocity(model, point, *frame)?;
        if material.sub(&v).is_zero(&model.tree) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The equations of one `equations of ...` statement, projected, each
/// cross-checked against Kane's.
#[derive(Clone, Debug)]
pub struct IsolatedEquations {
    /// The statement as written.
    pub label: String,
    /// The joints whose reactions act on the set from outside, with a
    /// declared reaction or not.
    pub boundary: Vec<usize>,
    /// One equation per axis.
    pub equations: Vec<IsolatedEquation>,
}

/// One projected Newton–Euler equation: `inertial = applied`.
#[derive(Clone, Debug)]
pub struct IsolatedEquation {
    /// The axis.
    pub axis: Vector,
    /// The projection of Σ m a_G (or Σ D + AG × m a_G).
    pub inertial: Expr,
    /// The projection of the loads and the boundary joints' reactions.
    pub applied: Expr,
    /// Whether it holds on Kane's motion once the unknowns are solved.
    pub agrees: bool,
}

/// The equations of an isolation: the set's resultant or moment equation,
/// the boundary joints' reactions included (a joint between a body of the
/// set and one outside acts with +R on its `on` side), projected and
/// cross-checked.
pub fn isolated_equations(
    model: &Model,
    bodies: &[SystemBody],
    isolation: &Isolation,
    solved: &SolvedForm,
    unknown: &dyn Fn(&Symbol) -> Option<Expr>,
) -> Result<IsolatedEquations, DeriveError> {
    let tree = &model.tree;
    let isolated: Vec<&SystemBody> = bodies
        .iter()
        .filter(|b| isolation.bodies.contains(&b.name))
        .collect();
    let side: BTreeSet<FrameId> = isolated.iter().filter_map(|b| b.frame).collect();
    let at = match &isolation.moment_at {
        Some(p) => *p,
        None => isolated
            .first()
            .map(|b| b.center)
            .ok_or_else(|| DeriveError::NoIsolation(isolation.label.clone()))?,
    };
    let (mut resultant, mut moment) = set_residuals(model, &isolated, &side, at)?;
    let mut boundary = Vec::new();
    for (index, joint) in model.joints.iter().enumerate() {
        let sign = match (side.contains(&joint.on), side.contains(&joint.from)) {
            (true, false) => Expr::one(),
            (false, true) => Expr::int(-1),
            _ => continue,
        };
        boundary.push(index);
        let arm = kinematics::relative_position(model, at, joint.at)?;
        let reaction = joint.reaction.scale(&sign);
        resultant = resultant.sub(&reaction);
        moment = moment
            .sub(&joint.moment.scale(&sign))
            .sub(&tree.cross(&arm, &reaction));
    }
    let residual = if isolation.moment_at.is_some() {
        moment
    } else {
        resultant
    };
    let inertial_part = inertial(model, &isolated, at, isolation.moment_at.is_some())?;
    let equations = isolation
        .axes
        .iter()
        .map(|axis| {
            let total = tree.dot(&residual, axis);
            let inertial = tree.dot(&inertial_part, axis);
            let solved_unknowns = total
                .substitute(&|s| match s {
                    Symbol::Unknown(_) => unknown(s),
                    _ => None,
                })
                .unwrap_or_else(|_| total.clone());
            let agrees = !model
                .unknown_symbols()
                .iter()
                .any(|u| solved_unknowns.mentions(u))
                && solved.vanishes_on_motion(&solved_unknowns);
            IsolatedEquation {
                axis: axis.clone(),
                applied: inertial.sub(&total),
                inertial,
                agrees,
            }
        })
        .collect();
    Ok(IsolatedEquations {
        label: isolation.label.clone(),
        boundary,
        equations,
    })
}

/// Σ m a_G, or Σ (D_G + AG × m a_G) about `at`.
fn inertial(
    model: &Model,
    isolated: &[&SystemBody],
    at: PointId,
    moment: bool,
) -> Result<Vector, DeriveError> {
    let tree = &model.tree;
    let mut total = Vector::zero();
    for b in isolated {
        let screw = &b.dynamic_screw;
        total = total.add(&if moment {
            let arm = kinematics::relative_position(model, at, b.center)?;
            screw.moment.add(&tree.cross(&arm, &screw.resultant))
        } else {
            screw.resultant.clone()
        });
    }
    Ok(total)
}
