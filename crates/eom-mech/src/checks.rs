//! The model's `check` statements, decided exactly on the motion, and the
//! dimension analysis that says why a failing check fails ("a factor kg is
//! missing").

use eom_cas::{Atom, Expr, Poly, Symbol};
use num_rational::BigRational;

use crate::derivation::Derivation;
use crate::evaluate::{evaluate, Value};
use crate::model::{CheckKind, Dimension, Model, ModelExpr, Quantity};
use crate::solved::SolvedForm;

/// What a check is decided against: a model, the derived quantities and
/// solved unknowns of its derivation, and its solved accelerations.
pub trait Answers {
    /// The model.
    fn model(&self) -> &Model;
    /// The value of a derived quantity, when the derivation has it.
    fn quantity(&self, q: &Quantity) -> Option<Value>;
    /// The solved value of an unknown.
    fn unknown(&self, s: &Symbol) -> Option<&Expr>;
    /// The solved form, whose accelerations define the motion.
    fn solved(&self) -> &SolvedForm;
}

impl Answers for Derivation {
    fn model(&self) -> &Model {
        &self.model
    }
    fn quantity(&self, q: &Quantity) -> Option<Value> {
        Derivation::quantity(self, q)
    }
    fn unknown(&self, s: &Symbol) -> Option<&Expr> {
        Derivation::unknown(self, s)
    }
    fn solved(&self) -> &SolvedForm {
        &self.solved
    }
}

/// How a check came out.
#[derive(Clone, Debug)]
pub struct CheckOutcome {
    /// The statement as written.
    pub label: String,
    /// Its line.
    pub line: usize,
    /// Whether it holds.
    pub holds: bool,
    /// Why it fails: the difference, and a dimension diagnosis when the
    /// sides differ in dimension.
    pub reason: Option<String>,
}

/// Runs every check of the model against the derivation.
pub fn run(d: &impl Answers) -> Vec<CheckOutcome> {
    d.model()
        .checks
        .iter()
        .map(|c| {
            let (holds, reason) = decide(d, &c.kind);
            CheckOutcome {
                label: c.label.clone(),
                line: c.line,
                holds,
                reason,
            }
        })
        .collect()
}

fn decide(d: &impl Answers, kind: &CheckKind) -> (bool, Option<String>) {
    let model = d.model();
    let eval =
        |e: &ModelExpr| evaluate(model, e, &|q| d.quantity(q)).map(|v| substitute_unknowns(d, v));
    // Beyond three speeds the accelerations stay as symbols (in the speeds).
    let on_motion = |e: &Expr| {
        d.solved()
            .on_motion(e)
            .unwrap_or_else(|| d.solved().in_speeds(e))
    };
    match kind {
        CheckKind::Quantity(lhs, rhs) | CheckKind::Equation(lhs, rhs) => {
            let (Some(l), Some(r)) = (eval(lhs), eval(rhs)) else {
                return (false, Some("a side could not be evaluated".into()));
            };
            compare(d, l, r, &on_motion)
        }
        CheckKind::Integral(e) => match eval(e) {
            Some(Value::Scalar(s)) => {
                if d.solved().constant_on_motion(&s) {
                    (true, None)
                } else {
                    (
                        false,
                        Some(format!(
                            "its time derivative on the motion is {}, not 0",
                            on_motion(&s.dt())
                        )),
                    )
                }
            }
            _ => (false, Some("an integral must be a scalar".into())),
        },
        CheckKind::Malformed(reason) => (false, Some(reason.clone())),
    }
}

fn compare(
    d: &impl Answers,
    l: Value,
    r: Value,
    on_motion: &dyn Fn(&Expr) -> Expr,
) -> (bool, Option<String>) {
    let tree = &d.model().tree;
    let (a, b) = match (l, r) {
        (Value::Scalar(a), Value::Scalar(b)) => {
            if d.solved().vanishes_on_motion(&a.sub(&b)) {
                return (true, None);
            }
            let reason = dimension_diagnosis(d.model(), &a, &b)
                .unwrap_or_else(|| format!("the sides differ by {}", on_motion(&a.sub(&b))));
            return (false, Some(reason));
        }
        (a, b) => match (a.into_vector(), b.into_vector()) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                return (
                    false,
                    Some("one side is a scalar and the other a vector".into()),
                )
            }
        },
    };
    let f = tree.referential();
    let pairs: Vec<(Expr, Expr)> = tree
        .components(&a, f)
        .into_iter()
        .zip(tree.components(&b, f))
        .collect();
    if pairs
        .iter()
        .all(|(x, y)| d.solved().vanishes_on_motion(&x.sub(y)))
    {
        return (true, None);
    }
    let diagnosis = pairs
        .iter()
        .find_map(|(x, y)| dimension_diagnosis(d.model(), x, y));
    let reason = diagnosis.unwrap_or_else(|| {
        let difference = a.sub(&b).map_coefficients(|c| on_motion(c));
        format!("the sides differ by {}", tree.show(&difference))
    });
    (false, Some(reason))
}

fn substitute_unknowns(d: &impl Answers, v: Value) -> Value {
    let replace = |e: &Expr| {
        e.substitute(&|s| match s {
            Symbol::Unknown(_) => d.unknown(s).cloned(),
            _ => None,
        })
        .unwrap_or_else(|_| e.clone())
    };
    match v {
        Value::Scalar(s) => Value::Scalar(replace(&s)),
        Value::Vector(v) => Value::Vector(v.map_coefficients(replace)),
    }
}

/// "left side kg·m/s², right side m/s²: a factor kg is missing" when the
/// two sides have different dimensions.
fn dimension_diagnosis(model: &Model, a: &Expr, b: &Expr) -> Option<String> {
    // Zero has every dimension: `x'' = 0` compares values only.
    if !model.has_units() || a.is_zero() || b.is_zero() {
        return None;
    }
    let (da, db) = (dimension(model, a)?, dimension(model, b)?);
    if da == db {
        return None;
    }
    let declared = |name: &str| {
        [&model.parameters, &model.coordinates, &model.unknowns]
            .iter()
            .any(|list| list.iter().any(|d| d.name == name))
    };
    let why = eom_lang::units::missing_factor_among(&db, &da, &declared)?;
    Some(format!("left side {da}, right side {db}: {why}"))
}

/// The dimension of an expression, when every term has the same one.
pub fn dimension(model: &Model, e: &Expr) -> Option<Dimension> {
    let mut total = poly_dimension(model, e.numerator())?;
    for (f, k) in e.denominator() {
        let df = poly_dimension(model, f)?;
        total = total.over(&df.pow(&BigRational::from_integer((*k).into())));
    }
    Some(total)
}

fn poly_dimension(model: &Model, p: &Poly) -> Option<Dimension> {
    let mut found: Option<Dimension> = None;
    for t in p.terms() {
        let mut d = Dimension::dimensionless();
        for (atom, e) in t.mono.factors() {
            let unit = match atom {
                Atom::Symbol(s) => model.dimension_of(s)?,
                Atom::Sin(_) | Atom::Cos(_) => Dimension::dimensionless(),
                Atom::Root { base, index } => {
                    dimension(model, base)?.pow(&BigRational::new(1.into(), (*index).into()))
                }
            };
            d = d.times(&unit.pow(&BigRational::from_integer((*e).into())));
        }
        match &found {
            None => found = Some(d),
            Some(f) if *f == d => {}
            Some(_) => return None,
        }
    }
    Some(found.unwrap_or_default())
}
