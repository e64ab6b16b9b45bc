//! [`derive`]: the worked solution of a model, in the exam's order, and
//! the model's `check`s run against it.

use eom_cas::{Expr, Symbol};
use eom_frames::{UnitVector, Vector};

use crate::approximation::{self, ApproximateSystem};
use crate::checks;
use crate::derivation::{Derivation, Kinematics};
use crate::dynamics::{self, Kinetics, ProjectedEquation};
use crate::evaluate;
use crate::integrals;
use crate::kinematics;
use crate::lagrange;
use crate::model::{Model, PointId, Quantity};
use crate::moment_unknowns::{self, MomentUnknowns};
use crate::reactions;
use crate::screw::Screw;
use crate::solved;
use crate::DeriveError;

/// Derives everything the model asks for.
pub fn derive(model: &Model) -> Result<Derivation, DeriveError> {
    let tree = &model.tree;
    let body = model.body().frame;
    let point = dynamics::moment_point(model);
    let omega = tree.angular_velocity(body);
    let kinematics = kinematics_of(model, point, &omega)?;
    let kinetics = dynamics::kinetics(model, point, &omega)?;
    let actions = dynamics::actions(model, point, &omega)?;
    let action_screw = dynamics::total(&actions, model.point_name(point));
    let axes = match &model.equations {
        Some(p) => p.axes.clone(),
        None => dynamics::default_axes(model)?,
    };
    let unknowns = model.unknown_symbols();
    let projected = dynamics::project(tree, &kinetics, &action_screw, &axes);
    let split = moment_unknowns::split(projected.clone(), &unknowns, model.coordinates.len());
    let (equations, moment_unknowns) = match split {
        Ok(split) => split,
        Err(Some(count)) => return Err(count),
        Err(None) => {
            return Err(unsolved_unknowns(model, &actions, &projected, &unknowns));
        }
    };
    let residuals: Vec<Expr> = equations.iter().map(ProjectedEquation::residual).collect();
    let solved = solved::solve(&residuals, model.coordinate_symbols(2), None, || {
        singular_reason(model, &residuals)
    })?;
    let fixed = dynamics::is_fixed(model, point);
    let energy = integrals::energy(model, &kinetics, &omega, &actions, fixed)?;
    // Other axes only when the model lists every load: a motion imposed as
    // a function of time is kept up by a torque it does not list, which the
    // chosen projections avoid (they are the model's) but another axis may
    // not.
    let other_axes: Vec<UnitVector> = if integrals::imposed_motions(model).is_empty() {
        tree.unit_vectors()
            .filter(|e| !axes.contains(e))
            .filter(|e| integrals::may_be_conserved(tree, &kinetics, &action_screw, *e))
            .collect()
    } else {
        Vec::new()
    };
    let other_projections = dynamics::project(tree, &kinetics, &action_screw, &other_axes);
    let mut integrals = integrals::find(
        &equations,
        &other_projections,
        kinetics.moment_is_derivative,
        &energy,
    );
    integrals::verify(&mut integrals, &solved);
    // A conserved projection on an axis the equations do not use is offered
    // only once proven on the motion.
    integrals.retain(|i| match i.origin {
        integrals::Origin::Projection(axis) => i.verified || axes.contains(&axis),
        integrals::Origin::Energy => true,
        // Jacobi's integral rests on the imposed motion's load doing no
        // virtual work; offered only once proven.
        integrals::Origin::Jacobi => i.verified,
    });
    let reactions = resultant_reactions(model, &kinetics, &action_screw, &moment_unknowns)?;
    let approximations = approximations_of(model, point, &kinetics, &action_screw)?;
    let dynamic_residuals: Vec<Expr> = equations
        .iter()
        .zip(&residuals)
        .filter(|(e, _)| {
            !integrals
                .iter()
                .any(|i| i.origin == integrals::Origin::Projection(e.axis))
        })
        .map(|(_, r)| r.clone())
        .collect();
    let steady_motions = approximation::steady_motions(model, &dynamic_residuals);
    let lagrange = lagrange::cross_check(model, &energy, &actions, &omega, &solved)?;
    let linearizations = crate::linearize::linearize_all(model, &solved)?;
    let mut derivation = Derivation {
        model: model.clone(),
        point,
        kinematics,
        kinetics,
        actions,
        action_screw,
        equations,
        energy,
        integrals,
        reactions,
        moment_unknowns,
        approximations,
        steady_motions,
        solved,
        lagrange,
        linearizations,
        checks: Vec::new(),
    };
    derivation.checks = checks::run(&derivation);
    Ok(derivation)
}

/// The unknowns the moment equations leave, solved from the resultant
/// equation with those they solve substituted.
fn resultant_reactions(
    model: &Model,
    kinetics: &dynamics::Kinetics,
    action_screw: &crate::screw::Screw,
    moment_unknowns: &Option<MomentUnknowns>,
) -> Result<Option<reactions::Reactions>, DeriveError> {
    let solved = moment_unknowns.as_ref().map_or(&[][..], |m| &m.values[..]);
    let left: Vec<Symbol> = model
        .unknown_symbols()
        .into_iter()
        .filter(|u| !solved.iter().any(|(s, _)| s == u))
        .collect();
    let value = |s: &Symbol| solved.iter().find(|(u, _)| u == s).map(|(_, v)| v.clone());
    let mut terms = Vec::new();
    for (e, c) in action_screw.resultant.terms() {
        let c = c
            .substitute(&value)
            .map_err(|_| DeriveError::ReactionsUndetermined)?;
        terms.push((*e, c));
    }
    let resultant = Vector::from_terms(terms);
    reactions::solve(
        &model.tree,
        &kinetics.dynamic_screw.resultant,
        &resultant,
        &left,
    )
}

/// Why the projections cannot be used: the first that holds an unknown,
/// the load that brings it, and the axes on which no load has one.
fn unsolved_unknowns(
    model: &Model,
    actions: &[dynamics::Action],
    projected: &[ProjectedEquation],
    unknowns: &[Symbol],
) -> DeriveError {
    let tree = &model.tree;
    let has_unknown = |e: &Expr| unknowns.iter().any(|u| e.mentions(u));
    let Some(eq) = projected.iter().find(|e| has_unknown(&e.residual())) else {
        return DeriveError::ReactionsUndetermined;
    };
    let projection =
        |a: &dynamics::Action, axis: UnitVector| tree.dot(&a.screw.moment, &Vector::unit(axis));
    let culprit_index = actions
        .iter()
        .position(|a| has_unknown(&projection(a, eq.axis)));
    let culprit = culprit_index.map(|i| &actions[i]);
    // `dynamics::actions` lists the torques last, in model order.
    let first_torque = actions.len() - model.torques.len();
    let torque = culprit_index.and_then(|i| i.checked_sub(first_torque));
    let free_axes = tree
        .unit_vectors()
        .filter(|e| !actions.iter().any(|a| has_unknown(&projection(a, *e))))
        .map(|e| tree.unit_vector_name(e).to_string())
        .collect();
    DeriveError::UnknownsInMomentEquation {
        axis: tree.unit_vector_name(eq.axis).to_string(),
        load: match (culprit, torque) {
            (Some(a), Some(_)) => format!("torque `{}`", a.label),
            (Some(a), None) => format!("the {}", a.label),
            (None, _) => "a load".to_string(),
        },
        torque,
        free_axes,
    }
}

/// Why det M vanishes identically: a coordinate no equation's acceleration
/// term involves, else dependent axes.
fn singular_reason(model: &Model, residuals: &[Expr]) -> String {
    let unused: Vec<&str> = model
        .coordinates
        .iter()
        .filter(|c| {
            let acceleration = Symbol::coord(&c.name, 2);
            !residuals.iter().any(|r| r.mentions(&acceleration))
        })
        .map(|c| c.name.as_str())
        .collect();
    match unused.as_slice() {
        [] => "the projection axes are not independent".to_string(),
        [c] => format!(
            "coordinate `{c}` moves nothing the equations see (is it an angle of a rotation?)"
        ),
        cs => format!(
            "coordinates {} move nothing the equations see (are they angles of rotations?)",
            cs.iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn kinematics_of(model: &Model, point: PointId, omega: &Vector) -> Result<Kinematics, DeriveError> {
    let tree = &model.tree;
    let center = model.body().center;
    let (center_velocity, center_acceleration) =
        kinematics::velocity_and_acceleration(model, center)?;
    let (point_velocity, _) = kinematics::velocity_and_acceleration(model, point)?;
    let (_, center_position) = kinematics::position(model, center)?;
    let mut kinematic_screws = vec![Screw {
        point: model.point_name(point).to_string(),
        resultant: omega.clone(),
        moment: point_velocity,
    }];
    if point != center {
        kinematic_screws.push(Screw {
            point: model.point_name(center).to_string(),
            resultant: omega.clone(),
            moment: center_velocity.clone(),
        });
    }
    Ok(Kinematics {
        rotations: kinematics::rotation_diagram(tree),
        angular_velocities: tree
            .frames()
            .filter(|f| *f != tree.referential())
            .map(|f| (f, tree.angular_velocity(f)))
            .collect(),
        angular_acceleration: tree.angular_acceleration(model.body().frame),
        unit_vector_derivatives: kinematics::unit_vector_derivatives(
            tree,
            model.body().frame,
            &[&center_position, &center_velocity],
        ),
        kinematic_screws,
        center_velocity,
        center_acceleration,
    })
}

/// The approximations of the moment equation about `point`, whose kinetic
/// and dynamic screws `kinetics` holds.
fn approximations_of(
    model: &Model,
    point: PointId,
    kinetics: &Kinetics,
    actions: &Screw,
) -> Result<Vec<ApproximateSystem>, DeriveError> {
    let tree = &model.tree;
    let mut out = Vec::new();
    for a in &model.approximations {
        let value = evaluate::evaluate_plain(model, &a.value)
            .and_then(|v| v.into_vector())
            .ok_or_else(|| DeriveError::Approximation(a.label.clone()))?;
        let dynamic_moment = match &a.quantity {
            Quantity::AngularMomentum(p, _) if *p == point && kinetics.moment_is_derivative => {
                tree.derivative(&value)
            }
            Quantity::DynamicMoment(p, _) if *p == point => value.clone(),
            _ => return Err(DeriveError::Approximation(a.label.clone())),
        };
        let basis = approximation::home_frame(tree, &value);
        out.push(approximation::approximate_system(
            tree,
            &a.label,
            dynamic_moment,
            &actions.moment,
            basis,
        ));
    }
    Ok(out)
}
