//! The model's `check` statements, decided exactly on the motion, and the
//! dimension analysis that says why a failing check fails ("a factor kg is
//! missing").

use eom_cas::{Atom, Expr, Poly, Rational, Symbol};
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
    /// How the sides differ, when both are values of one dimension.
    pub discrepancy: Option<Discrepancy>,
}

/// How the two sides of a failed check differ on the motion.
#[derive(Clone, Debug)]
pub struct Discrepancy {
    /// The left side minus the right side.
    pub difference: Value,
    /// The number the right side is multiplied by to give the left side,
    /// when there is one (a factor dropped or doubled).
    pub ratio: Option<Rational>,
}

impl Discrepancy {
    /// What the difference is: the words that introduce it.
    pub const SUBTRACTED: &'static str = "the left side minus the right side is";

    /// "the left side is 3 times the right", when the ratio is a number.
    pub fn ratio_words(&self) -> Option<String> {
        let r = self.ratio.as_ref()?;
        Some(if *r == Rational::small(0, 1) {
            "the left side is 0".to_string()
        } else if *r == Rational::small(-1, 1) {
            "the left side is the opposite of the right".to_string()
        } else {
            format!("the left side is {r} times the right")
        })
    }

    /// "the left side minus the right side is DIFFERENCE; the left side is
    /// 3 times the right", the difference printed by the caller.
    pub fn sentence(&self, difference: &str) -> String {
        let subtracted = format!("{} {difference}", Discrepancy::SUBTRACTED);
        match self.ratio_words() {
            Some(ratio) => format!("{subtracted}; {ratio}"),
            None => subtracted,
        }
    }
}

/// Runs every check of the model against the derivation.
pub fn run(d: &impl Answers) -> Vec<CheckOutcome> {
    d.model()
        .checks
        .iter()
        .map(|c| {
            let Verdict {
                holds,
                reason,
                discrepancy,
            } = decide(d, &c.kind);
            CheckOutcome {
                label: c.label.clone(),
                line: c.line,
                holds,
                reason,
                discrepancy,
            }
        })
        .collect()
}

/// A check decided.
struct Verdict {
    holds: bool,
    reason: Option<String>,
    discrepancy: Option<Discrepancy>,
}

impl Verdict {
    fn holds() -> Verdict {
        Verdict {
            holds: true,
            reason: None,
            discrepancy: None,
        }
    }

    fn fails(reason: impl Into<String>) -> Verdict {
        Verdict {
            holds: false,
            reason: Some(reason.into()),
            discrepancy: None,
        }
    }

    fn differ(plain_difference: &str, discrepancy: Discrepancy) -> Verdict {
        Verdict {
            holds: false,
            reason: Some(discrepancy.sentence(plain_difference)),
            discrepancy: Some(discrepancy),
        }
    }
}

fn decide(d: &impl Answers, kind: &CheckKind) -> Verdict {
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
                return Verdict::fails("a side could not be evaluated");
            };
            compare(d, l, r, &on_motion)
        }
        CheckKind::Integral(e) => match eval(e) {
            Some(Value::Scalar(s)) => {
                if d.solved().constant_on_motion(&s) {
                    Verdict::holds()
                } else {
                    Verdict::fails(format!(
                        "its time derivative on the motion is {}, not 0",
                        on_motion(&s.dt())
                    ))
                }
            }
            _ => Verdict::fails("an integral must be a scalar"),
        },
        CheckKind::Malformed(reason) => Verdict::fails(reason.clone()),
    }
}

/// The number r with left = r·right on the motion, when there is one: a
/// candidate from the components' quotient, confirmed exactly.
fn constant_ratio(
    d: &impl Answers,
    pairs: &[(Expr, Expr)],
    on_motion: &dyn Fn(&Expr) -> Expr,
) -> Option<Rational> {
    let (l, r) = pairs.iter().find(|(_, r)| !on_motion(r).is_zero())?;
    let candidate = on_motion(l).div(&on_motion(r))?.as_rational()?;
    let factor = Expr::rational(candidate.clone());
    pairs
        .iter()
        .all(|(l, r)| d.solved().vanishes_on_motion(&l.sub(&factor.mul(r))))
        .then_some(candidate)
}

fn compare(d: &impl Answers, l: Value, r: Value, on_motion: &dyn Fn(&Expr) -> Expr) -> Verdict {
    let tree = &d.model().tree;
    let (a, b) = match (l, r) {
        (Value::Scalar(a), Value::Scalar(b)) => {
            if d.solved().vanishes_on_motion(&a.sub(&b)) {
                return Verdict::holds();
            }
            if let Some(why) = dimension_diagnosis(d.model(), &a, &b) {
                return Verdict::fails(why);
            }
            let difference = on_motion(&a.sub(&b));
            let discrepancy = Discrepancy {
                ratio: constant_ratio(d, &[(a, b)], on_motion),
                difference: Value::Scalar(difference.clone()),
            };
            return Verdict::differ(&difference.to_string(), discrepancy);
        }
        (a, b) => match (a.into_vector(), b.into_vector()) {
            (Some(a), Some(b)) => (a, b),
            _ => return Verdict::fails("one side is a scalar and the other a vector"),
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
        return Verdict::holds();
    }
    if let Some(why) = pairs
        .iter()
        .find_map(|(x, y)| dimension_diagnosis(d.model(), x, y))
    {
        return Verdict::fails(why);
    }
    let difference = a.sub(&b).map_coefficients(|c| on_motion(c));
    let discrepancy = Discrepancy {
        ratio: constant_ratio(d, &pairs, on_motion),
        difference: Value::Vector(difference.clone()),
    };
    Verdict::differ(&tree.show(&difference).to_string(), discrepancy)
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
