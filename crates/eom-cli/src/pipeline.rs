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
    let worked =
        eom_mech::derive_worked(&model).map_err(|e| Failure::from(positioned(&checked, &e)))?;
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

/// A derivation error as a diagnostic pointing at the statement at fault.
fn positioned(checked: &eom_lang::Model, e: &DeriveError) -> Diagnostics {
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
        DeriveError::NoDefaultAxis(_) => (
            ErrorCode::Derivation,
            body_span,
            Some("add `equations moment at P on X1, X2, ...`"),
        ),
        _ => (ErrorCode::Derivation, body_span, None),
    };
    let mut d = Diagnostic::new(code, span, e.to_string());
    if let Some(h) = help {
        d = d.with_help(h);
    }
    Diagnostics::single(&checked.source, d)
}
