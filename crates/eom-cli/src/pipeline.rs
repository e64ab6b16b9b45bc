//! From a model file (or the embedded heavy top) to a derivation, every
//! failure turned into a positioned diagnostic.

use std::path::Path;

use eom_lang::{Diagnostic, Diagnostics, ErrorCode};
use eom_mech::{DeriveError, Worked};

/// The heavy-top model of the exam, used when no model path is given.
pub const EMBEDDED_MODEL: &str = include_str!("../../../models/heavy_top.eom");

/// The name the embedded model is reported under.
pub const EMBEDDED_NAME: &str = "heavy_top.eom (embedded)";

/// A failure, with the exit code it maps to.
pub struct Failure {
    /// What to print on stderr.
    pub message: String,
    /// 1: a check failed or the simulation could not go on; 2: bad input.
    pub code: u8,
}

impl Failure {
    /// Bad input or usage (exit 2).
    pub fn input(message: impl Into<String>) -> Failure {
        Failure {
            message: message.into(),
            code: 2,
        }
    }
}

impl From<Diagnostics> for Failure {
    fn from(d: Diagnostics) -> Failure {
        Failure::input(d.render())
    }
}

/// The model's bytes and the name to report it under.
pub fn read_model(path: Option<&Path>) -> Result<(String, Vec<u8>), Failure> {
    match path {
        None => Ok((
            EMBEDDED_NAME.to_string(),
            EMBEDDED_MODEL.as_bytes().to_vec(),
        )),
        Some(p) => std::fs::read(p)
            .map(|bytes| (p.display().to_string(), bytes))
            .map_err(|e| {
                Failure::input(format!("error[eom::io]: cannot read {}: {e}", p.display()))
            }),
    }
}

/// The checked model (its source and spans, for later diagnostics) and a
/// derivation `eom simulate` can integrate: a single body's, or a
/// system's, whose state is (q, q̇), or (q, u) with speeds.
pub fn checked_simulable(path: Option<&Path>) -> Result<(eom_lang::Model, Worked), Failure> {
    checked_worked(path)
}

/// The checked model and its derivation, the exam's or a system's as the
/// model's shape asks for.
pub fn checked_worked(path: Option<&Path>) -> Result<(eom_lang::Model, Worked), Failure> {
    let (name, bytes) = read_model(path)?;
    let checked = eom_lang::load(&name, &bytes)?;
    let model = eom_mech::lower(&checked)?;
    warn_of_implausible_inertia(&checked, &model);
    let worked = eom_mech::derive_worked(&model)
        .map_err(|e| Failure::from(positioned(&checked, &model, &e)))?;
    Ok((checked, worked))
}

/// Warnings go to stderr at once: they never stop the command, and stdout
/// stays the command's output alone.
fn warn_of_implausible_inertia(checked: &eom_lang::Model, model: &eom_mech::Model) {
    let warnings: Vec<Diagnostic> = eom_sim::plausibility::inertia_warnings(model)
        .into_iter()
        .map(|w| {
            Diagnostic::new(ErrorCode::ImplausibleInertia, body_spans(checked).1, w).with_help(
                "check the inertia's point and the values of the mass, the lengths and the moments",
            )
        })
        .collect();
    if !warnings.is_empty() {
        eprintln!("{}", Diagnostics::new(&checked.source, warnings).render());
    }
}

/// The spans of the body (`body FRAME`) and of its inertia, for the
/// diagnostics of a derivation (which lowering allows for one body only).
fn body_spans(checked: &eom_lang::Model) -> (eom_lang::Span, eom_lang::Span) {
    match checked.bodies.first() {
        Some(body) => (
            body.span,
            body.inertia.as_ref().map_or(body.span, |i| i.span),
        ),
        None => Default::default(),
    }
}

/// The statement the other derivation errors are about: the load, joint,
/// unknown or isolation they name, else the statement that asked for the
/// derivation that failed.
fn statement_span(
    checked: &eom_lang::Model,
    model: &eom_mech::Model,
    e: &DeriveError,
) -> Option<eom_lang::Span> {
    let point_named = |name: &str| checked.points.iter().position(|p| p.name == name);
    let joint_at = |name: &str| {
        let point = point_named(name)?;
        checked
            .joints
            .iter()
            .find(|j| j.point.map(|p| p.0) == Some(point))
    };
    // Joints are lowered in the checked model's order: a label names one.
    let joint_labelled = |label: &str| {
        let i = model
            .joints
            .iter()
            .position(|j| eom_mech::joints::joint_label(model, j) == label)?;
        checked.joints.get(i).map(|j| j.span)
    };
    let frame_of = |f: eom_lang::model::FrameId| checked.frames.get(f.0).map(|f| f.name.as_str());
    match e {
        DeriveError::UnusedUnknown(name) => checked
            .unknowns
            .iter()
            .find(|u| u.name == *name)
            .map(|u| u.span),
        DeriveError::NoBodyOnFrame(frame) => checked
            .torques
            .iter()
            .find(|t| frame_of(t.frame) == Some(frame.as_str()))
            .map(|t| t.span),
        DeriveError::NoPointOfFrame { point, .. } => joint_at(point).map(|j| j.span),
        DeriveError::UnknownsInLoad(label) => {
            let torque = checked
                .torques
                .iter()
                .find(|t| t.name == *label)
                .map(|t| t.span);
            let force = checked
                .forces
                .iter()
                .find(|f| f.name == *label)
                .map(|f| f.span);
            let joint = label
                .strip_prefix("joint at ")
                .and_then(joint_at)
                .map(|j| j.span);
            torque.or(force).or(joint)
        }
        DeriveError::NoIsolation(label) | DeriveError::UndeclaredContact(label) => {
            joint_labelled(label)
        }
        DeriveError::ReactionsNotLinear | DeriveError::ReactionsUndetermined => checked
            .joints
            .iter()
            .find(|j| j.reaction.is_some() || j.moment.is_some())
            .map(|j| j.span)
            .or_else(|| checked.unknowns.first().map(|u| u.span)),
        DeriveError::NotLinearInAccelerations(_) | DeriveError::CrossCheckFailed(_) => checked
            .method
            .map(|(_, span)| span)
            .or_else(|| checked.equations.as_ref().map(|p| p.span)),
        _ => None,
    }
}

/// A derivation error as a diagnostic pointing at the statement at fault.
fn positioned(checked: &eom_lang::Model, model: &eom_mech::Model, e: &DeriveError) -> Diagnostics {
    let (body_span, inertia_span) = body_spans(checked);
    let point_span = |p: eom_mech::PointId| checked.points.get(p.0).map_or(body_span, |p| p.span);
    let (code, span, help) = match e {
        DeriveError::JointNotAllowed { index, .. } => (
            e.code(),
            checked.joints.get(*index).map_or(body_span, |j| j.span),
            Some("make the joint what the frames allow, or the frames what the joint says"),
        ),
        DeriveError::Linearize { index, .. } => (
            e.code(),
            checked.linearizations.get(*index).map_or(body_span, |l| l.span),
            Some("hold every coordinate the equations depend on, at values that make the nominal a motion"),
        ),
        DeriveError::NewtonEulerNotApplicable(_) => (
            e.code(),
            checked.method.map_or(body_span, |(_, span)| span),
            Some("use `method kane` (the default); `equations of ...` statements add isolations it cross-checks"),
        ),
        DeriveError::CenterNotFixed { body_index, .. } => (
            e.code(),
            checked.bodies.get(*body_index).map_or(body_span, |b| b.span),
            Some("measure the mass center from a point of its body along the body's own unit vectors"),
        ),
        DeriveError::InertiaNotConstant { .. } => (
            ErrorCode::InertiaNotConstant,
            inertia_span,
            Some("give the inertia in the body's own frame, or in a frame it rotates from only about an axis of symmetry"),
        ),
        DeriveError::Approximation(_) => (
            ErrorCode::Derivation,
            checked.approximations.first().map(|a| a.span).unwrap_or(body_span),
            Some("write `approximate H(P) = VECTOR` with P the moment point"),
        ),
        DeriveError::UnknownsInMomentEquation {
            torque: Some(index),
            free_axes,
            axis,
            ..
        } => {
            let free = match free_axes.as_slice() {
                [] => String::new(),
                axes => format!(
                    " ({})",
                    axes.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ")
                ),
            };
            let help = format!(
                "to solve for the torque, project on one axis per coordinate whose projection is free of it{free} and on `{axis}` too (`equations moment at P on {axis}, ...`): the engine then prints the torque with the reactions; or, when it only keeps a rotation imposed (`rotate ... by Omega*t`), remove it and project on the free axes"
            );
            let mut d = Diagnostic::new(
                ErrorCode::Derivation,
                checked.torques.get(*index).map_or(body_span, |t| t.span),
                e.to_string(),
            )
            .with_label("this torque has an unknown");
            if let Some(p) = &checked.equations {
                d = d.with_related(p.span, "projected here");
            }
            return Diagnostics::single(&checked.source, d.with_help(help));
        }
        DeriveError::UnknownsInMomentEquation { .. } => (
            ErrorCode::Derivation,
            checked.equations.as_ref().map(|p| p.span).unwrap_or(body_span),
            Some("take moments at the joint's point, where the reaction has no moment"),
        ),
        DeriveError::AxesCount { .. } | DeriveError::SingularEverywhere(_) => (
            ErrorCode::Derivation,
            checked.equations.as_ref().map(|p| p.span).unwrap_or(body_span),
            Some("project on one independent axis per coordinate, e.g. each coordinate's rotation axis (the default)"),
        ),
        DeriveError::PointInMovingFrame { point, .. } => (
            ErrorCode::Derivation,
            point_span(*point),
            Some("place the point from a point fixed in the referential, along the moving frame's unit vectors (`point P = O + l*x1`)"),
        ),
        DeriveError::PointCycle { point, .. } => (
            ErrorCode::PointCycle,
            point_span(*point),
            Some("place one of the points from a fixed point"),
        ),
        DeriveError::UnrelatedPoints { points: (from, to), names } => {
            let d = Diagnostic::new(ErrorCode::Derivation, point_span(*from), e.to_string())
                .with_label(format!("`{}`", names.0))
                .with_related(point_span(*to), format!("`{}`, placed from another fixed point", names.1))
                .with_help("place both points from one fixed point (`point P = O + ...`), so that the vector between them is known");
            return Diagnostics::single(&checked.source, d);
        }
        DeriveError::NoDefaultAxis(name) => {
            let span = checked
                .coordinates
                .iter()
                .find(|c| c.name == *name)
                .map_or(body_span, |c| c.span);
            // The moment point a user would write: the body's fixed point.
            let point = model
                .joints
                .first()
                .map_or("O", |j| model.point_name(j.at));
            let d = Diagnostic::new(ErrorCode::Derivation, span, e.to_string()).with_help(format!(
                "add `equations moment at {point} on X1, X2, ...`, one axis per coordinate"
            ));
            return Diagnostics::single(&checked.source, d);
        }
        _ => (
            e.code(),
            statement_span(checked, model, e).unwrap_or(body_span),
            None,
        ),
    };
    let mut d = Diagnostic::new(code, span, e.to_string());
    if let Some(h) = help {
        d = d.with_help(h);
    }
    Diagnostics::single(&checked.source, d)
}
