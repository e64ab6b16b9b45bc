//! The derived equations in numbers: a [`NumericModel`] evaluates the solved
//! accelerations, the mass matrix's determinant (to detect singular
//! configurations), the reactions, the first integrals and the tip of the
//! body's axis at a state, for given parameter values.

use std::collections::HashMap;

use eom_cas::{rational_to_f64, Expr, Symbol};
use eom_mech::Derivation;

use crate::SimError;

/// Parameter values and initial conditions, by name.
#[derive(Clone, Debug, Default)]
pub struct Settings {
    /// `p = value` overrides of the model's `values`.
    pub parameters: Vec<(String, f64)>,
    /// `q = value` / `q' = value` overrides of the model's `initial`
    /// (`(name, derivative order, value)`).
    pub initial: Vec<(String, u32, f64)>,
}

/// The state of the body when the mass matrix is singular.
#[derive(Clone, Debug, PartialEq)]
pub struct Singular {
    /// What vanishes, in words ("sin(theta) = 0, theta = 0, pi").
    pub reason: String,
}

/// The derived equations with numbers for the parameters. The hot path
/// (accelerations, reactions, integrals) runs the same compiled tapes as
/// the generated Rust module, so the interpreted and generated paths
/// compute the same operations in the same order.
pub struct NumericModel {
    program: eom_emit::rust::Program,
    parameter_values: Vec<f64>,
    derived_values: Vec<f64>,
    scratch: std::cell::RefCell<Vec<f64>>,
    coordinates: Vec<String>,
    unknowns: Vec<String>,
    parameters: HashMap<String, f64>,
    initial_values: HashMap<(String, u32), f64>,
    accelerations: Vec<Expr>,
    mass_matrix: Vec<Vec<Expr>>,
    determinant: Expr,
    singular_factors: Vec<(Expr, String)>,
    reactions: Vec<Expr>,
    integrals: Vec<Expr>,
    tip: Option<[Expr; 3]>,
}

impl NumericModel {
    /// Prepares the derivation's equations for evaluation.
    pub fn new(d: &Derivation, settings: &Settings) -> Result<NumericModel, SimError> {
        let model = &d.model;
        let accelerations = d
            .solved
            .accelerations
            .clone()
            .ok_or(SimError::SingularEverywhere)?;
        let mut parameters: HashMap<String, f64> = model
            .values
            .iter()
            .map(|(n, v)| (n.clone(), rational_to_f64(v)))
            .collect();
        for (name, value) in &settings.parameters {
            if !model.parameters.iter().any(|p| p.name == *name) {
                return Err(SimError::UnknownName(name.clone()));
            }
            parameters.insert(name.clone(), *value);
        }
        if let Some(missing) = model
            .parameters
            .iter()
            .find(|p| !parameters.contains_key(&p.name))
        {
            return Err(SimError::MissingValue(missing.name.clone()));
        }
        let mut initial_values: HashMap<(String, u32), f64> = HashMap::new();
        for (symbol, value) in &model.initial {
            if let Symbol::Coord { name, order } = symbol {
                initial_values.insert((name.to_string(), *order), rational_to_f64(value));
            }
        }
        for (name, order, value) in &settings.initial {
            if !model.coordinates.iter().any(|c| c.name == *name) || *order > 1 {
                return Err(SimError::UnknownName(format!(
                    "{name}{}",
                    "'".repeat(*order as usize)
                )));
            }
            initial_values.insert((name.clone(), *order), *value);
        }
        let on_motion = |e: &Expr| d.solved.on_motion(e).unwrap_or_else(|| e.clone());
        let reactions = d
            .reactions
            .as_ref()
            .map(|r| r.values.iter().map(|(_, v)| on_motion(v)).collect())
            .unwrap_or_default();
        let tip = eom_mech::kinematics::position(model, &model.body.center)
            .ok()
            .map(|(_, r)| model.tree.components(&r, model.tree.referential()));
        let program = eom_emit::rust::evaluation_program(d);
        let parameter_values: Vec<f64> = program
            .parameters
            .iter()
            .map(|p| match &p.symbol {
                Symbol::Param(n) => parameters.get(&**n).copied().unwrap_or(f64::NAN),
                _ => f64::NAN,
            })
            .collect();
        let derived_values = program.derived_values(&parameter_values);
        Ok(NumericModel {
            program,
            parameter_values,
            derived_values,
            scratch: std::cell::RefCell::new(Vec::new()),
            coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            unknowns: match &d.reactions {
                Some(r) => r.values.iter().map(|(s, _)| s.to_string()).collect(),
                None => Vec::new(),
            },
            parameters,
            initial_values,
            accelerations,
            mass_matrix: d.solved.mass_matrix.clone(),
            determinant: d.solved.determinant.clone(),
            singular_factors: d
                .solved
                .singularities
                .iter()
                .map(|s| (s.factor.clone(), describe(s)))
                .collect(),
            reactions,
            integrals: d.integrals.iter().map(|i| i.expression.clone()).collect(),
            tip,
        })
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.coordinates.len()
    }

    /// The coordinates' names.
    pub fn coordinates(&self) -> &[String] {
        &self.coordinates
    }

    /// The unknowns' names, in declaration order.
    pub fn unknown_names(&self) -> &[String] {
        &self.unknowns
    }

    /// How many first integrals there are.
    pub fn integral_count(&self) -> usize {
        self.integrals.len()
    }

    /// The initial state (q then q̇), missing values 0.
    pub fn initial_state(&self) -> Vec<f64> {
        let value = |order: u32| {
            self.coordinates.iter().map(move |c| {
                self.initial_values
                    .get(&(c.clone(), order))
                    .copied()
                    .unwrap_or(0.0)
            })
        };
        value(0).chain(value(1)).collect()
    }

    fn evaluate(&self, e: &Expr, t: f64, state: &[f64]) -> f64 {
        let n = self.coordinates.len();
        e.eval(&|s| match s {
            Symbol::Param(p) => self.parameters.get(&**p).copied(),
            Symbol::Coord { name, order } if *order <= 1 => self
                .coordinates
                .iter()
                .position(|c| **c == **name)
                .map(|i| state[i + *order as usize * n]),
            Symbol::Initial { name, order } => self
                .initial_values
                .get(&(name.to_string(), *order))
                .copied(),
            Symbol::Time => Some(t),
            _ => None,
        })
        .unwrap_or(f64::NAN)
    }

    /// Whether the mass matrix is singular at `state`: its determinant is
    /// negligible against the product of its rows' sizes.
    pub fn singular(&self, t: f64, state: &[f64]) -> Option<Singular> {
        let det = self.evaluate(&self.determinant, t, state);
        let scale: f64 = self
            .mass_matrix
            .iter()
            .map(|row| {
                row.iter()
                    .map(|m| self.evaluate(m, t, state).abs())
                    .fold(0.0, f64::max)
            })
            .product();
        if det.is_finite() && det.abs() > 1e-10 * scale && scale > 0.0 {
            return None;
        }
        let reason = self
            .singular_factors
            .iter()
            .filter(|(f, _)| self.evaluate(f, t, state).abs() < 1e-4)
            .map(|(_, why)| why.clone())
            .next()
            .unwrap_or_else(|| "its determinant vanishes".to_string());
        Some(Singular { reason })
    }

    /// Runs one of the program's tapes at `state`.
    fn run(
        &self,
        f: &eom_emit::rust::Function,
        t: f64,
        state: &[f64],
    ) -> Result<Vec<f64>, Singular> {
        let n = self.coordinates.len();
        let (q, qd) = state.split_at(n);
        let mut scratch = self.scratch.borrow_mut();
        self.program
            .evaluate(
                f,
                &self.parameter_values,
                &self.derived_values,
                t,
                q,
                qd,
                &mut scratch,
            )
            .map_err(|factor| Singular {
                reason: match &factor.coordinate {
                    Some(c) => format!("{} = 0 (coordinate {c})", factor.source),
                    None => format!("{} = 0", factor.source),
                },
            })
    }

    /// q̈ at `state`, or why it is not defined.
    pub fn accelerations(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        // The tape guards every denominator it divides by; without one,
        // test the determinant before evaluating.
        let a = match &self.program.accelerations {
            Some(f) => self.run(f, t, state)?,
            None => {
                if let Some(s) = self.singular(t, state) {
                    return Err(s);
                }
                self.accelerations
                    .iter()
                    .map(|e| self.evaluate(e, t, state))
                    .collect()
            }
        };
        if a.iter().all(|x| x.is_finite()) {
            Ok(a)
        } else {
            Err(Singular {
                reason: "an acceleration is not finite".into(),
            })
        }
    }

    /// The unknowns (reactions) at `state`.
    pub fn reactions(&self, t: f64, state: &[f64]) -> Vec<f64> {
        match &self.program.reactions {
            Some(f) => self
                .run(f, t, state)
                .unwrap_or_else(|_| vec![f64::NAN; self.reactions.len()]),
            None => self
                .reactions
                .iter()
                .map(|e| self.evaluate(e, t, state))
                .collect(),
        }
    }

    /// The first integrals at `state`.
    pub fn integrals(&self, t: f64, state: &[f64]) -> Vec<f64> {
        self.run(&self.program.first_integrals, t, state)
            .unwrap_or_else(|_| {
                self.integrals
                    .iter()
                    .map(|e| self.evaluate(e, t, state))
                    .collect()
            })
    }

    /// The mass center's position on the referential's basis, when it is
    /// measured from a fixed point (the tip of the top's axis).
    pub fn tip(&self, t: f64, state: &[f64]) -> Option<[f64; 3]> {
        let tip = self.tip.as_ref()?;
        Some(std::array::from_fn(|i| self.evaluate(&tip[i], t, state)))
    }
}

fn describe(s: &eom_mech::solved::Singularity) -> String {
    let factor = eom_cas::present::plain(&s.factor).to_string();
    match &s.zeros {
        Some((q, zeros)) => {
            let at: Vec<String> = zeros
                .iter()
                .map(|z| eom_cas::present::plain(z).to_string())
                .collect();
            format!("{factor} = 0 (coordinate {q} at {})", at.join(" or "))
        }
        None => format!("{factor} = 0"),
    }
}
