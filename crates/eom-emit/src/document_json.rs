//! The derivation as machine-readable JSON: [`json_document`].
//!
//! This is a single body's (version-1) JSON, a walk of its own over the
//! exam's derivation, kept byte-identical; a system's JSON is its document
//! outline serialized ([`crate::outline_json`]).
//!
//! One object: the model's `title`, its `point`, `coordinates`,
//! `parameters` and `unknowns`, then one member per selected section
//! (`kinematics`, `kinetics`, `actions`, `equations`, `integrals`,
//! `reactions`, `approximations`, `solved`). Every expression is an object
//! `{ "source", "latex", "text" }`; `source` is the model language's
//! expression syntax, which its parser reads back to the same value. A
//! vector adds `terms`, each `{ "unit_vector", "coefficient" }`, and its
//! `source` is the sum of the terms (`l*psi'*sin(theta)*u - l*theta'*w`);
//! its `latex` and `text` are the documents' (common factor pulled out).
//! Last, `how`: for each selected section, each result's name and the
//! sentence saying how it was obtained (from [`Derivation::sections`]).
//!
//! A document asked for on one [`Basis::Frame`] writes every vector's
//! `terms`, `source`, `latex` and `text` on that frame's basis, and says so
//! in a member `resolved_on`, `{ "frame", "unit_vectors" }`, after
//! `unknowns`; the default (mixed) document has no such member.

#[cfg(test)]
use std::cell::RefCell;

use eom_cas::present::Shape;
use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, UnitVector, Vector};
use eom_mech::approximation::{ApproximateSystem, RootCondition, SteadyMotion};
use eom_mech::integrals::{Imposed, Origin};
use eom_mech::screw::Screw;
use eom_mech::Derivation;
use num_traits::One;
use serde_json::{json, Map, Value};

use crate::document_latex;
use crate::document_text;
use crate::formula::{Math, Notation};
use crate::latex::latex;
use crate::options::{Basis, DocumentOptions, Section};
use crate::source::source;
use crate::text::text;

/// The whole derivation (or one section of it) as a JSON value, every
/// vector in the mixed basis the derivation produced.
pub fn json_document(d: &Derivation, only: Option<Section>) -> serde_json::Value {
    json_document_with(d, &DocumentOptions::only(only))
}

/// The derivation as a JSON value, with the sections and the basis of
/// `options`.
pub fn json_document_with(d: &Derivation, options: &DocumentOptions) -> serde_json::Value {
    Json::new(d, options.basis).document(options.only)
}

/// An expression or vector the document printed, with its `source`.
#[cfg(test)]
#[derive(Clone, Debug)]
pub(crate) enum Printed {
    /// A scalar.
    Scalar(Expr, String),
    /// A vector.
    Vector(Vector, String),
}

/// Builds the JSON document, keeping what it printed for the round-trip
/// test.
pub(crate) struct Json<'d> {
    n: Notation<'d>,
    #[cfg(test)]
    printed: RefCell<Vec<Printed>>,
}

impl<'d> Json<'d> {
    pub(crate) fn new(d: &'d Derivation, basis: Basis) -> Json<'d> {
        Json {
            n: Notation::new(d, basis),
            #[cfg(test)]
            printed: RefCell::new(Vec::new()),
        }
    }

    /// Every expression and vector printed so far.
    #[cfg(test)]
    pub(crate) fn printed(&self) -> Vec<Printed> {
        self.printed.borrow().clone()
    }

    /// Keeps what was printed, in test builds only.
    #[cfg_attr(not(test), allow(unused_variables))]
    fn record(&self, scalar: Option<&Expr>, vector: Option<&Vector>, source: &str) {
        #[cfg(test)]
        self.printed.borrow_mut().extend(
            scalar
                .map(|e| Printed::Scalar(e.clone(), source.to_string()))
                .or_else(|| vector.map(|v| Printed::Vector(v.clone(), source.to_string()))),
        );
    }

    fn d(&self) -> &'d Derivation {
        self.n.derivation
    }

    pub(crate) fn document(&self, only: Option<Section>) -> Value {
        let model = &self.d().model;
        let names = |list: &[eom_mech::model::Declared]| -> Vec<String> {
            list.iter().map(|x| x.name.clone()).collect()
        };
        let mut out = Map::new();
        out.insert("title".into(), json!(model.title));
        out.insert("point".into(), json!(self.d().point_name()));
        out.insert("coordinates".into(), json!(names(&model.coordinates)));
        out.insert("parameters".into(), json!(names(&model.parameters)));
        out.insert("unknowns".into(), json!(names(&model.unknowns)));
        if let Some(frame) = self.n.basis() {
            out.insert("resolved_on".into(), self.basis(frame));
        }
        for section in Section::ALL.into_iter().filter(|s| s.is_selected(only)) {
            // Without a `linearize` statement there is no such section,
            // unless it is asked for alone.
            if section == Section::Linearization
                && only.is_none()
                && self.d().linearizations.is_empty()
            {
                continue;
            }
            out.insert(section.name().into(), self.section(section));
        }
        out.insert("how".into(), self.how(only));
        Value::Object(out)
    }

    /// For each selected section, each result's name and the sentence
    /// saying how the derivation obtained it.
    fn how(&self, only: Option<Section>) -> Value {
        // `checks` is a section of the derivation, not of `--only`: shown
        // with the whole document only.
        let selected = |name: &str| {
            name.parse::<Section>()
                .map_or(only.is_none(), |s| s.is_selected(only))
        };
        let mut out = Map::new();
        for section in self.d().sections() {
            if !selected(section.name) || section.steps.is_empty() {
                continue;
            }
            let steps: Vec<Value> = section
                .steps
                .iter()
                .map(|s| json!({ "result": s.name, "how": s.method.to_string() }))
                .collect();
            out.insert(section.name.into(), Value::Array(steps));
        }
        Value::Object(out)
    }

    fn section(&self, s: Section) -> Value {
        match s {
            Section::Kinematics => self.kinematics(),
            Section::Kinetics => self.kinetics(),
            Section::Actions => self.actions(),
            Section::Equations => self.equations(),
            Section::Integrals => self.integrals(),
            Section::Reactions => self.reactions(),
            Section::Approximations => self.approximations(),
            Section::Solved => self.solved(),
            Section::Linearization => Value::Array(
                self.d()
                    .linearizations
                    .iter()
                    .map(|l| crate::linearization_json::linearization(l, &|e| self.expr(e)))
                    .collect(),
            ),
        }
    }

    fn shape_object(shape: &Shape) -> Value {
        json!({ "source": source(shape), "latex": latex(shape), "text": text(shape) })
    }

    /// `{ source, latex, text }` of a scalar.
    fn expr(&self, e: &Expr) -> Value {
        let shape = self.n.shape(e);
        self.record(Some(e), None, &source(&shape));
        Json::shape_object(&shape)
    }

    fn exprs(&self, es: &[Expr]) -> Value {
        Value::Array(es.iter().map(|e| self.expr(e)).collect())
    }

    fn symbol(&self, s: &Symbol) -> Value {
        self.expr(&Expr::symbol(s.clone()))
    }

    /// A vector: its terms, and the source, LaTeX and text of the whole,
    /// all on the document's basis. What is recorded for the round-trip
    /// test is the vector as the derivation produced it, so that the test
    /// also proves the resolved terms equal it.
    fn vector(&self, v: &Vector) -> Value {
        let written = self.n.written(v);
        let terms: Vec<Value> = self
            .n
            .in_reading_order(&written)
            .iter()
            .map(|(e, c)| json!({ "unit_vector": self.n.unit_name(*e), "coefficient": self.expr(c) }))
            .collect();
        let whole = vector_source(&self.n.terms_of_written(&written));
        self.record(None, Some(v), &whole);
        let form = Math::Vector(self.n.form_of_written(&written));
        json!({
            "source": whole,
            "latex": document_latex::math(&form),
            "text": document_text::inline(&form),
            "terms": terms,
        })
    }

    fn math(m: &Math) -> Value {
        json!({ "latex": document_latex::math(m), "text": document_text::inline(m) })
    }

    fn basis(&self, f: FrameId) -> Value {
        json!({ "frame": self.n.frame_name(f), "unit_vectors": self.n.basis_names(f) })
    }

    fn unit(&self, e: UnitVector) -> Value {
        json!(self.n.unit_name(e))
    }

    fn screw(&self, s: &Screw) -> Value {
        json!({ "point": s.point, "resultant": self.vector(&s.resultant), "moment": self.vector(&s.moment) })
    }

    fn matrix<R: AsRef<[Expr]>>(&self, rows: &[R]) -> Value {
        Value::Array(rows.iter().map(|r| self.exprs(r.as_ref())).collect())
    }

    fn kinematics(&self) -> Value {
        let k = &self.d().kinematics;
        let tree = self.n.tree();
        let rotations: Vec<Value> = k
            .rotations
            .iter()
            .map(|r| {
                json!({
                    "parent": self.n.frame_name(r.parent),
                    "frame": self.n.frame_name(r.frame),
                    "angle": self.expr(&r.angle),
                    "axis": self.unit(r.axis),
                })
            })
            .collect();
        let omegas: Vec<Value> = k
            .angular_velocities
            .iter()
            .map(|(f, w)| json!({ "frame": self.n.frame_name(*f), "angular_velocity": self.vector(w) }))
            .collect();
        let derivatives: Vec<Value> = k
            .unit_vector_derivatives
            .iter()
            .map(|(e, v)| {
                json!({
                    "unit_vector": self.unit(*e),
                    "frame": self.n.frame_name(tree.born_in(*e)),
                    "derivative": self.vector(v),
                })
            })
            .collect();
        let screws: Vec<Value> = k.kinematic_screws.iter().map(|s| self.screw(s)).collect();
        json!({
            "rotations": rotations,
            "angular_velocities": omegas,
            "angular_acceleration": self.vector(&k.angular_acceleration),
            "unit_vector_derivatives": derivatives,
            "kinematic_screws": screws,
            "center": self.d().model.point_name(self.d().model.body().center),
            "center_velocity": self.vector(&k.center_velocity),
            "center_acceleration": self.vector(&k.center_acceleration),
        })
    }

    fn kinetics(&self) -> Value {
        let k = &self.d().kinetics;
        let i = &k.inertia;
        json!({
            "inertia": {
                "point": i.at,
                "basis": self.basis(i.frame),
                "given_in": self.n.frame_name(i.given_in),
                "matrix": self.matrix(&i.matrix),
            },
            "kinetic_screw": self.screw(&k.kinetic_screw),
            "dynamic_screw": self.screw(&k.dynamic_screw),
            "dynamic_screw_at_center": self.screw(&k.dynamic_screw_at_center),
            "moment_is_derivative": k.moment_is_derivative,
        })
    }

    fn actions(&self) -> Value {
        let loads: Vec<Value> = self
            .d()
            .actions
            .iter()
            .map(|a| {
                json!({
                    "label": a.label,
                    "screw": self.screw(&a.screw),
                    "power": self.expr(&a.power),
                    "gravity": a.is_gravity,
                })
            })
            .collect();
        json!({ "loads": loads, "action_screw": self.screw(&self.d().action_screw) })
    }

    fn equations(&self) -> Value {
        let d = self.d();
        let equations: Vec<Value> = d
            .equations
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let integral = d
                    .integrals
                    .iter()
                    .position(|x| x.origin == Origin::Projection(e.axis));
                json!({
                    "number": i + 1,
                    "axis": self.unit(e.axis),
                    "lhs": self.expr(&e.dynamic),
                    "rhs": self.expr(&e.actions),
                    "momentum": self.expr(&e.momentum),
                    "transport": self.expr(&e.transport),
                    "first_integral": integral,
                })
            })
            .collect();
        Value::Array(equations)
    }

    fn integrals(&self) -> Value {
        let d = self.d();
        let integrals: Vec<Value> = d
            .integrals
            .iter()
            .map(|i| {
                let (origin, axis) = match &i.origin {
                    Origin::Projection(axis) => ("projection", Some(self.unit(*axis))),
                    Origin::Energy => ("energy", None),
                    Origin::Jacobi => ("jacobi", None),
                };
                json!({
                    "expression": self.expr(&i.expression),
                    "origin": origin,
                    "axis": axis,
                    "verified": i.verified,
                })
            })
            .collect();
        let e = &d.energy;
        let imposed: Vec<Value> = e
            .imposed
            .iter()
            .map(|m| match m {
                Imposed::Rotation {
                    frame,
                    constant_rate,
                } => json!({"rotation": frame, "constant_rate": constant_rate}),
                Imposed::Point(p) => json!({"point": p}),
            })
            .collect();
        json!({
            "energy": {
                "kinetic": self.expr(&e.kinetic),
                "potential": self.expr(&e.potential),
                "conservative_loads": e.conservative_loads,
                "working_loads": e.working_loads,
                "imposed_motions": imposed,
            },
            "first_integrals": integrals,
        })
    }

    fn reactions(&self) -> Value {
        let d = self.d();
        let first = d.equations.len() + 1;
        let numbered = |values: &[(Symbol, Expr)], first: usize| -> Vec<Value> {
            values
                .iter()
                .enumerate()
                .map(|(i, (u, v))| json!({ "unknown": self.symbol(u), "number": first + i, "value": self.expr(v) }))
                .collect()
        };
        let mut out = match &d.reactions {
            Some(r) => {
                json!({ "basis": self.basis(r.basis), "values": numbered(&r.values, first) })
            }
            None if d.moment_unknowns.is_none() => return Value::Null,
            None => json!({ "basis": Value::Null, "values": [] }),
        };
        // Only a model whose projections hold unknowns has this key, so
        // every other model's JSON is as before.
        if let Some(m) = &d.moment_unknowns {
            let after = first + d.reactions.as_ref().map_or(0, |r| r.values.len());
            let equations: Vec<Value> = m
                .equations
                .iter()
                .map(|e| json!({ "axis": self.unit(e.axis), "lhs": self.expr(&e.dynamic), "rhs": self.expr(&e.actions) }))
                .collect();
            out["from_moment_projections"] =
                json!({ "equations": equations, "values": numbered(&m.values, after) });
        }
        out
    }

    fn approximation(&self, a: &ApproximateSystem) -> Value {
        let equations: Vec<Value> = a
            .equations
            .iter()
            .map(|e| json!({ "axis": self.unit(e.axis), "lhs": self.expr(&e.dynamic), "rhs": self.expr(&e.actions) }))
            .collect();
        let solution: Vec<Value> = a
            .solution
            .iter()
            .map(|(x, v)| json!({ "symbol": self.symbol(x), "value": self.expr(v) }))
            .collect();
        json!({
            "label": a.label,
            "dynamic_moment": self.vector(&a.dynamic_moment),
            "basis": self.basis(a.basis),
            "equations": equations,
            "solution": solution,
            "assumptions": self.exprs(&a.assumptions),
            "unsolved": self.exprs(&a.unsolved),
        })
    }

    fn steady_motion(&self, s: &SteadyMotion) -> Value {
        json!({
            "relation": self.expr(&s.relation),
            "assumptions": self.exprs(&s.assumptions),
            "slow_root": s.slow_root.as_ref().map(|(x, v)| json!({ "rate": self.symbol(x), "value": self.expr(v) })),
            "real_when": s.real_when.as_ref().map(|(l, r)| json!({ "left": self.expr(l), "right": self.expr(r) })),
            "roots": s.roots.iter().map(|root| {
                let condition = match &root.condition {
                    RootCondition::Always => json!({ "kind": "always" }),
                    RootCondition::NonZero(b) => json!({ "kind": "nonzero", "value": self.expr(b) }),
                    RootCondition::Slow(b) if b.as_rational().is_some() => json!({ "kind": "slow" }),
                    RootCondition::Slow(b) => json!({ "kind": "slow", "while_positive": self.expr(b) }),
                    RootCondition::Fast(a) => json!({ "kind": "fast", "nonzero": self.expr(a) }),
                    RootCondition::AtLeast(l, r) => json!({ "kind": "at_least", "left": self.expr(l), "right": self.expr(r) }),
                };
                json!({ "of": self.expr(&root.of), "value": self.expr(&root.value), "condition": condition })
            }).collect::<Vec<_>>(),
            "impossible": s.impossible,
        })
    }

    fn approximations(&self) -> Value {
        let d = self.d();
        let approximations: Vec<Value> = d
            .approximations
            .iter()
            .map(|a| self.approximation(a))
            .collect();
        let steady: Vec<Value> = d
            .steady_motions
            .iter()
            .map(|s| self.steady_motion(s))
            .collect();
        json!({ "approximations": approximations, "steady_motions": steady })
    }

    fn solved(&self) -> Value {
        let d = self.d();
        let s = &d.solved;
        let accelerations = s.accelerations().map(|a| {
            s.accelerations_of
                .iter()
                .zip(a)
                .map(|(q, v)| json!({ "symbol": self.symbol(q), "value": self.expr(v) }))
                .collect::<Vec<_>>()
        });
        let singularities: Vec<Value> = s
            .singularities()
            .iter()
            .map(|x| {
                let (coordinate, zeros) = match &x.zeros {
                    Some((q, zeros)) => (Some(self.symbol(q)), self.exprs(zeros)),
                    None => (None, json!([])),
                };
                json!({ "factor": self.expr(&x.factor), "coordinate": coordinate, "zeros": zeros })
            })
            .collect();
        let checks: Vec<Value> = d
            .checks
            .iter()
            .map(|c| {
                let mut check = json!({ "label": c.label, "line": c.line, "holds": c.holds, "reason": c.reason });
                if let Some(x) = &c.discrepancy {
                    check["difference"] = match &x.difference {
                        eom_mech::evaluate::Value::Scalar(e) => self.expr(e),
                        eom_mech::evaluate::Value::Vector(v) => self.vector(v),
                    };
                    check["ratio"] = json!(x.ratio.as_ref().map(|r| r.to_string()));
                }
                check
            })
            .collect();
        let l = &d.lagrange;
        let rates: Vec<Math> = s
            .accelerations_of
            .iter()
            .cloned()
            .map(Math::symbol)
            .collect();
        json!({
            "accelerations_of": s.accelerations_of.iter().map(|q| self.symbol(q)).collect::<Vec<_>>(),
            "accelerations_vector": Json::math(&Math::Tuple(rates)),
            "mass_matrix": self.matrix(&s.mass_matrix),
            "forcing": self.exprs(&s.forcing),
            "determinant": s.determinant().map(|det| self.expr(det)),
            "accelerations": accelerations,
            "singularities": singularities,
            "lagrange": {
                "agrees": l.agrees,
                "residuals": self.exprs(&l.residuals),
                "determinant": self.expr(&l.determinant),
            },
            "checks": checks,
        })
    }
}

/// `l*psi'*sin(theta)*u - l*theta'*w`: the terms as one expression of the
/// model language, each unit vector a factor.
fn vector_source(terms: &[(String, Shape)]) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let summands: Vec<Shape> = terms
        .iter()
        .map(|(unit, coefficient)| times_unit(coefficient, unit))
        .collect();
    match summands.as_slice() {
        [one] => source(one),
        _ => source(&Shape::Sum(summands)),
    }
}

/// `coefficient*unit`, the unit a plain name, the sign kept in front.
pub(crate) fn times_unit(coefficient: &Shape, unit: &str) -> Shape {
    match coefficient {
        Shape::Neg(inner) => Shape::Neg(Box::new(times_unit(inner, unit))),
        Shape::Number(r) if r.is_one() => Shape::param(unit),
        Shape::Product(factors) => {
            let mut factors = factors.clone();
            factors.push(Shape::param(unit));
            Shape::Product(factors)
        }
        other => Shape::Product(vec![other.clone(), Shape::param(unit)]),
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;
    use std::path::PathBuf;

    use eom_mech::model::ModelExpr;

    use super::*;

    fn models() -> Vec<PathBuf> {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("the models directory")
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "eom"))
            .collect();
        paths.sort();
        paths
    }

    /// Every `source` string of the document.
    fn sources(v: &Value, out: &mut HashSet<String>) {
        match v {
            Value::Object(map) => {
                if let Some(Value::String(s)) = map.get("source") {
                    out.insert(s.clone());
                }
                map.values().for_each(|x| sources(x, out));
            }
            Value::Array(items) => items.iter().for_each(|x| sources(x, out)),
            _ => {}
        }
    }

    fn read_back(checked: &eom_lang::Model, model: &eom_mech::Model, source: &str) -> ModelExpr {
        let parsed = eom_lang::parse_expression(checked, source)
            .unwrap_or_else(|e| panic!("`{source}` does not parse: {}", e.render()));
        eom_mech::lower_expression(checked, model, &parsed)
            .unwrap_or_else(|e| panic!("`{source}` does not lower: {}", e.message))
    }

    /// Reads back every `source` of the document on `basis` and checks it
    /// is the value printed: for a vector, the vector as the derivation
    /// produced it, whatever basis its terms were written on.
    fn assert_every_source_reads_back(
        name: &str,
        checked: &eom_lang::Model,
        model: &eom_mech::Model,
        d: &Derivation,
        basis: Basis,
    ) {
        let json = Json::new(d, basis);
        let document = json.document(None);
        let printed = json.printed();
        // A one-coordinate pendulum prints some 80 expressions, a top 300.
        assert!(printed.len() > 50, "{name}: {} expressions", printed.len());
        let mut recorded = HashSet::new();
        for p in &printed {
            match p {
                Printed::Scalar(e, source) => {
                    recorded.insert(source.clone());
                    match read_back(checked, model, source) {
                        ModelExpr::Scalar(x) => {
                            assert!(x.equals(e), "{name}: `{source}` reads back as {x}, not {e}")
                        }
                        _ => panic!("{name}: `{source}` is not a scalar"),
                    }
                }
                Printed::Vector(v, source) => {
                    recorded.insert(source.clone());
                    let back = read_back(checked, model, source)
                        .into_vector_value()
                        .unwrap_or_else(|| panic!("{name}: `{source}` is not a vector"));
                    assert!(back.equals(v, &model.tree), "{name} {basis:?}: `{source}`");
                }
            }
        }
        let mut all = HashSet::new();
        sources(&document, &mut all);
        let missed: Vec<&String> = all.difference(&recorded).collect();
        assert!(
            missed.is_empty(),
            "{name} {basis:?}: sources not read back: {missed:?}"
        );
    }

    /// Every model's document, in the mixed basis and resolved on each of
    /// its frames.
    #[test]
    fn every_source_reads_back_to_the_value_it_prints() {
        let models = models();
        assert!(models.len() >= 5, "{models:?}");
        for path in models {
            let name = path.display().to_string();
            let text = std::fs::read(&path).expect("a model file");
            let checked = eom_lang::load(&name, &text).expect("a valid model");
            let model = eom_mech::lower(&checked).expect("a lowered model");
            let d = eom_mech::derive(&model).expect("a derivation");
            let resolved = model.tree.frames().map(Basis::Frame);
            for basis in std::iter::once(Basis::Mixed).chain(resolved) {
                assert_every_source_reads_back(&name, &checked, &model, &d, basis);
            }
        }
    }

    #[test]
    fn only_a_resolved_document_says_its_basis() {
        let path = models()
            .into_iter()
            .find(|p| p.ends_with("heavy_top.eom"))
            .expect("the heavy top");
        let checked = eom_lang::load("heavy_top", &std::fs::read(path).expect("a model file"))
            .expect("a valid model");
        let model = eom_mech::lower(&checked).expect("a lowered model");
        let d = eom_mech::derive(&model).expect("a derivation");
        let b = model.tree.frame("b").expect("frame b");
        let mixed = Json::new(&d, Basis::Mixed).document(Some(Section::Actions));
        assert!(mixed.get("resolved_on").is_none());
        let resolved = Json::new(&d, Basis::Frame(b)).document(Some(Section::Actions));
        assert_eq!(
            resolved["resolved_on"],
            json!({ "frame": "b", "unit_vectors": ["u", "w", "z1"] })
        );
    }

    trait IntoVectorValue {
        fn into_vector_value(self) -> Option<Vector>;
    }

    impl IntoVectorValue for ModelExpr {
        /// The vector, a literal 0 counting as the zero vector.
        fn into_vector_value(self) -> Option<Vector> {
            match self {
                ModelExpr::Vector(v) => Some(v),
                ModelExpr::Scalar(s) if s.is_zero() => Some(Vector::zero()),
                _ => None,
            }
        }
    }

    #[test]
    fn a_vector_source_keeps_signs_and_parentheses() {
        let terms = vec![
            (
                "u".to_string(),
                Shape::Sum(vec![Shape::param("a"), Shape::param("b")]),
            ),
            ("w".to_string(), Shape::Neg(Box::new(Shape::int(1)))),
            (
                "z1".to_string(),
                Shape::Product(vec![Shape::param("l"), Shape::coord("psi", 1)]),
            ),
        ];
        assert_eq!(vector_source(&terms), "(a + b)*u - w + l*psi'*z1");
        assert_eq!(vector_source(&[]), "0");
    }
}
