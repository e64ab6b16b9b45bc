//! The derived equations in numbers: a [`NumericModel`] evaluates the solved
//! accelerations, the mass matrix and its determinant (to detect singular
//! configurations, and parameter values that make it singular whatever the
//! state), the reactions, the first integrals and the tip of the body's
//! axis at a state, for given parameter values.
//!
//! The state is (q, q̇), or (q, u) when the derivation has speeds (chosen
//! ones, or the independent rates the constraints leave): its derivative
//! is then (q̇(q, u, t), u̇) from the kinematic equations and the solved
//! form, and its initial speeds follow from the initial rates through the
//! speeds' definitions.

use std::collections::{HashMap, HashSet};

use eom_cas::{rational_to_f64, Expr, Rational, Symbol};
use eom_tape::Solution;
use nalgebra::{DMatrix, DVector, Vector3};

use crate::{ModelValue, SimError};

mod implicit;
mod perturbation;
mod singular;

pub use perturbation::Perturbation;

use singular::{describe, determinant_factors, StateFactors};

/// Parameter values and initial conditions, by name.
#[derive(Clone, Debug, Default)]
pub struct Settings {
    /// `p = value` overrides of the model's `values`.
    pub parameters: Vec<(String, f64)>,
    /// `q = value` / `q' = value` overrides of the model's `initial`
    /// (`(name, derivative order, value)`); with chosen speeds, `w1 =
    /// value` sets a speed's initial value.
    pub initial: Vec<(String, u32, f64)>,
}

/// The state of the body when the mass matrix is singular.
#[derive(Clone, Debug, PartialEq)]
pub struct Singular {
    /// What vanishes, in words ("sin(theta) = 0, theta = 0, pi").
    pub reason: String,
}

/// The plane the plot projects the axis tip on: normal to gravity, seen
/// from above (gravity pointing into the page), or without gravity the
/// plane of the referential's first two unit vectors.
#[derive(Clone, Debug, PartialEq)]
pub struct TipView {
    /// The plot's horizontal and vertical axes: two orthonormal vectors on
    /// the referential's basis.
    pub axes: [[f64; 3]; 2],
    /// Their names: unit vectors of the referential (`y0`, `z0`), or a
    /// combination of them (`0.7071 x0 - 0.7071 z0`) when gravity is along
    /// none of them.
    pub labels: [String; 2],
    /// The plot's caption.
    pub caption: String,
}

impl TipView {
    /// The tip's coordinates in the plane.
    pub fn project(&self, p: &[f64; 3]) -> (f64, f64) {
        let p = Vector3::from(*p);
        let dot = |a: &[f64; 3]| Vector3::from(*a).dot(&p);
        (dot(&self.axes[0]), dot(&self.axes[1]))
    }
}

/// |det M| against the product of the norms of M's rows (Hadamard's
/// bound, so the ratio is in [0, 1]): at or below this, M is singular to
/// rounding.
pub const SINGULAR_RATIO: f64 = 1e-12;

/// The derived equations with numbers for the parameters. The hot path
/// (accelerations, reactions, integrals) runs the same compiled tapes as
/// the generated Rust module, so the interpreted and generated paths
/// compute the same operations in the same order.
pub struct NumericModel {
    program: eom_tape::Program,
    parameter_values: Vec<f64>,
    derived_values: Vec<f64>,
    scratch: std::cell::RefCell<Vec<f64>>,
    coordinates: Vec<String>,
    unknowns: Vec<String>,
    parameters: HashMap<String, f64>,
    initial_values: HashMap<(String, u32), f64>,
    singular_factors: Vec<(Expr, String)>,
    /// The factors of det M made of parameters only: each as the model
    /// writes it (`C`, `sin(beta)`), and its size at the parameter values
    /// relative to its terms' (0 when it vanishes).
    parameter_factors: Vec<(String, f64)>,
    /// The factors of det M in the coordinates, with their multiplicities.
    state_factors: StateFactors,
    /// Whether M mentions t.
    mass_matrix_in_time: bool,
    reactions: Vec<Expr>,
    integrals: Vec<Expr>,
    tip: Option<[Expr; 3]>,
    /// The unit vector whose tip `tip` is, when it is not the mass center.
    tip_axis: Option<String>,
    tip_view: Option<TipView>,
    /// The independent speeds' symbols when the state is (q, u); empty
    /// when it is (q, q̇).
    speed_symbols: Vec<Symbol>,
    /// The initial state, (q, q̇) or (q, u).
    initial: Vec<f64>,
    /// The holonomic constraints kept implicit.
    holonomic: Vec<HolonomicConstraint>,
    /// ∂fᵢ/∂q of each holonomic constraint's residual by each one's
    /// determined coordinate.
    holonomic_jacobian: Vec<Vec<Expr>>,
}

/// A holonomic constraint f(q, t) = 0 and the coordinate it determines.
struct HolonomicConstraint {
    residual: Expr,
    /// The coordinate's index.
    coordinate: usize,
    /// The constraint as written.
    label: String,
}

impl NumericModel {
    /// Prepares the derivation's equations for evaluation: a single body's
    /// ([`eom_mech::Derivation`]) or a system's
    /// ([`eom_mech::SystemDerivation`]), whose state is (q, q̇), or (q, u)
    /// with speeds.
    pub fn new<S: Solution + ?Sized>(d: &S, settings: &Settings) -> Result<NumericModel, SimError> {
        let model = d.model();
        let solved = d.solved();
        let speeds = solved.speeds.as_ref();
        // The names `--init` may give a speed's value by: the chosen
        // speeds' (a rate speed is given as the rate it is).
        let chosen_speeds: Vec<String> = speeds
            .filter(|s| s.chosen)
            .map(|s| s.definitions.iter().map(|d| d.name.clone()).collect())
            .unwrap_or_default();
        let parameter_names: Vec<String> =
            model.parameters.iter().map(|p| p.name.clone()).collect();
        let coordinate_names: Vec<String> =
            model.coordinates.iter().map(|c| c.name.clone()).collect();
        let is_unknown = |name: &str| model.unknowns.iter().any(|u| u.name == name);
        let mut parameters: HashMap<String, f64> = HashMap::new();
        let mut set = HashSet::new();
        for (name, value) in &settings.parameters {
            let base = name.trim_end_matches('\'');
            if base == name && parameter_names.contains(name) {
                if !set.insert(name.clone()) {
                    return Err(SimError::Repeated {
                        flag: "--set",
                        name: name.clone(),
                    });
                }
                if !value.is_finite() {
                    return Err(SimError::NotFinite {
                        of: ModelValue::Parameter(name.clone()),
                        value: value.to_string(),
                    });
                }
                parameters.insert(name.clone(), *value);
            } else if coordinate_names.iter().any(|c| c == base) {
                return Err(SimError::CoordinateSet(name.clone()));
            } else if chosen_speeds.iter().any(|c| c == base) {
                return Err(SimError::SpeedSet(name.clone()));
            } else if is_unknown(base) {
                return Err(SimError::UnknownSet(name.clone()));
            } else {
                return Err(SimError::NotAParameter {
                    name: name.clone(),
                    known: parameter_names.clone(),
                });
            }
        }
        for (name, value) in &model.values {
            if parameters.contains_key(name) {
                continue;
            }
            let v = rational_to_f64(value);
            if !v.is_finite() {
                return Err(SimError::NotFinite {
                    of: ModelValue::Parameter(name.clone()),
                    value: scientific(value),
                });
            }
            parameters.insert(name.clone(), v);
        }
        if let Some(missing) = model
            .parameters
            .iter()
            .find(|p| !parameters.contains_key(&p.name))
        {
            return Err(SimError::MissingValue(missing.name.clone()));
        }
        let mut initial_values: HashMap<(String, u32), f64> = HashMap::new();
        let mut given_speeds: Vec<(String, f64)> = Vec::new();
        for (name, order, value) in &settings.initial {
            let primed = format!("{name}{}", "'".repeat(*order as usize));
            if chosen_speeds.contains(name) {
                if *order > 0 {
                    return Err(SimError::NotAnInitialValue(primed, name.clone()));
                }
                if given_speeds.iter().any(|(n, _)| n == name) {
                    return Err(SimError::Repeated {
                        flag: "--init",
                        name: primed,
                    });
                }
                given_speeds.push((name.clone(), *value));
            } else if coordinate_names.contains(name) {
                if *order > 1 {
                    return Err(SimError::NotAnInitialValue(primed, name.clone()));
                }
                if initial_values.contains_key(&(name.clone(), *order)) {
                    return Err(SimError::Repeated {
                        flag: "--init",
                        name: primed,
                    });
                }
                if !value.is_finite() {
                    return Err(SimError::NotFinite {
                        of: ModelValue::Initial {
                            coordinate: name.clone(),
                            order: *order,
                        },
                        value: value.to_string(),
                    });
                }
                initial_values.insert((name.clone(), *order), *value);
            } else if *order == 0 && parameter_names.contains(name) {
                return Err(SimError::ParameterInitialized(name.clone()));
            } else if is_unknown(name) {
                return Err(SimError::UnknownSet(primed));
            } else {
                return Err(SimError::NotACoordinate {
                    name: primed,
                    known: coordinate_names.clone(),
                    speeds: chosen_speeds.clone(),
                });
            }
        }
        // A speed and a rate on the same command line: which would the
        // initial motion follow? The model's rates give the speeds the
        // command line leaves out.
        let command_line_rate = settings
            .initial
            .iter()
            .find(|(name, order, _)| *order == 1 && coordinate_names.contains(name));
        if let (Some((speed, _)), Some((rate, _, _))) = (given_speeds.first(), command_line_rate) {
            return Err(SimError::SpeedAndRate {
                speed: speed.clone(),
                rate: format!("{rate}'"),
            });
        }
        // The rates the user gave (the model's or the command line's),
        // checked against the constraints once the speeds are known.
        let given_rates: Vec<(String, f64)> = coordinate_names
            .iter()
            .filter_map(|c| {
                let key = (c.clone(), 1);
                let from_model = model
                    .initial
                    .iter()
                    .find(|(s, _)| *s == Symbol::coord(c, 1))
                    .map(|(_, v)| rational_to_f64(v));
                initial_values
                    .get(&key)
                    .copied()
                    .or(from_model)
                    .map(|v| (c.clone(), v))
            })
            .collect();
        for (symbol, value) in &model.initial {
            if let Symbol::Coord { name, order } = symbol {
                let key = (name.to_string(), *order);
                if initial_values.contains_key(&key) {
                    continue;
                }
                let v = rational_to_f64(value);
                if !v.is_finite() {
                    return Err(SimError::NotFinite {
                        of: ModelValue::Initial {
                            coordinate: name.to_string(),
                            order: *order,
                        },
                        value: scientific(value),
                    });
                }
                initial_values.insert(key, v);
            }
        }
        let on_motion = |e: &Expr| solved.on_motion(e).unwrap_or_else(|| e.clone());
        let solved_reactions = d.reactions();
        let reactions = solved_reactions
            .as_ref()
            .map(|r| r.iter().map(|(_, v)| on_motion(v)).collect())
            .unwrap_or_default();
        // The axis tip of a single body about a fixed point: its mass
        // center, or, when the mass center is the fixed point (a body held
        // at its center, which would plot one point), the tip of the unit
        // vector the body's own rotation is about (z1 of Euler's angles).
        // A system's bodies have none.
        let tree = &model.tree;
        let (tip, tip_axis) = match eom_mech::is_single_body(model)
            .then(|| eom_mech::kinematics::position(model, model.body().center).ok())
            .flatten()
        {
            Some((_, r)) if r.is_zero(tree) => match tree.rotation(model.body().frame) {
                Some((_, axis)) => (
                    Some(tree.components(&eom_frames::Vector::unit(axis), tree.referential())),
                    Some(tree.unit_vector_name(axis).to_string()),
                ),
                None => (None, None),
            },
            Some((_, r)) => (Some(tree.components(&r, tree.referential())), None),
            None => (None, None),
        };
        let program = eom_tape::evaluation_program(d);
        let parameter_values: Vec<f64> = program
            .parameters
            .iter()
            .map(|p| match &p.symbol {
                Symbol::Param(n) => parameters.get(&**n).copied().unwrap_or(f64::NAN),
                _ => f64::NAN,
            })
            .collect();
        let derived_values = program.derived_values(&parameter_values);
        // Beyond three speeds det M is not formed: its singularities are
        // found by the numbers alone.
        let no_factors = eom_cas::Expr::one().factored();
        let factored = solved
            .cramer
            .as_ref()
            .map_or(&no_factors, |c| &c.determinant_factors);
        let (parameter_factors, state_factors) = determinant_factors(factored);
        let mut numeric = NumericModel {
            program,
            parameter_values,
            derived_values,
            scratch: std::cell::RefCell::new(Vec::new()),
            coordinates: coordinate_names,
            unknowns: match &solved_reactions {
                Some(r) => r.iter().map(|(s, _)| s.to_string()).collect(),
                None => Vec::new(),
            },
            parameters,
            initial_values,
            singular_factors: solved
                .singularities()
                .iter()
                .map(|s| (s.factor.clone(), describe(s)))
                .collect(),
            parameter_factors: Vec::new(),
            state_factors,
            mass_matrix_in_time: solved
                .mass_matrix
                .iter()
                .flatten()
                .any(|e| e.mentions(&Symbol::Time)),
            reactions,
            integrals: d.integrals().into_iter().cloned().collect(),
            tip,
            tip_axis,
            tip_view: None,
            speed_symbols: speeds.map(|s| s.symbols(0)).unwrap_or_default(),
            initial: Vec::new(),
            holonomic: Vec::new(),
            holonomic_jacobian: Vec::new(),
        };
        if let Some(c) = &model.constrained {
            let coordinate_of = |s: &Symbol| {
                numeric
                    .coordinates
                    .iter()
                    .position(|c| Symbol::coord(c, 0) == *s)
                    .expect("a holonomic constraint determines a coordinate")
            };
            numeric.holonomic = c
                .holonomic
                .iter()
                .map(|h| HolonomicConstraint {
                    residual: h.residual.clone(),
                    coordinate: coordinate_of(&h.coordinate),
                    label: h.label.clone(),
                })
                .collect();
            numeric.holonomic_jacobian = c
                .holonomic
                .iter()
                .map(|h| {
                    c.holonomic
                        .iter()
                        .map(|g| h.residual.partial(&g.coordinate))
                        .collect()
                })
                .collect();
        }
        numeric.initial = numeric.initial_of(d, &given_speeds, &given_rates)?;
        let state = numeric.initial_state();
        numeric.parameter_factors = parameter_factors
            .into_iter()
            .map(|(factor, label)| {
                let size = numeric.relative_size(&factor, 0.0, &state);
                (label, size)
            })
            .collect();
        if numeric.tip.is_some() {
            numeric.tip_view = Some(numeric.view_of_tip(model, &state));
        }
        Ok(numeric)
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.coordinates.len()
    }

    /// The number of speeds: the state's second half (the coordinates'
    /// count without speeds) and the size of M.
    pub fn speed_count(&self) -> usize {
        match &self.program.kinematics {
            Some(k) => k.speeds.len(),
            None => self.coordinates.len(),
        }
    }

    /// Whether the state is (q, u), the derivation's speeds not the rates.
    pub fn has_speeds(&self) -> bool {
        self.program.kinematics.is_some()
    }

    /// The length of the state: coordinates, then rates or speeds.
    pub fn state_len(&self) -> usize {
        self.coordinates.len() + self.speed_count()
    }

    /// The table's columns after `t` (CLI.md): the coordinates, then with
    /// chosen speeds each speed, its derivative and each coordinate's
    /// rate, else each rate and each acceleration; then the unknowns, the
    /// first integrals and the residuals of the holonomic constraints.
    pub fn columns(&self) -> Vec<String> {
        let q = &self.coordinates;
        let primed = |c: &String, k: usize| format!("{c}{}", "'".repeat(k));
        let mut out: Vec<String> = q.clone();
        match &self.program.kinematics {
            Some(k) if k.chosen => {
                out.extend(k.speeds.iter().cloned());
                out.extend(k.speeds.iter().map(|u| primed(u, 1)));
                out.extend(q.iter().map(|c| primed(c, 1)));
            }
            _ => {
                out.extend(q.iter().map(|c| primed(c, 1)));
                out.extend(q.iter().map(|c| primed(c, 2)));
            }
        }
        out.extend(self.unknowns.iter().cloned());
        out.extend((1..=self.integrals.len()).map(|i| format!("I{i}")));
        out.extend((1..=self.holonomic_count()).map(|i| format!("c{i}")));
        out
    }

    /// How many holonomic constraints are kept implicit (a column `c1`,
    /// … each).
    pub fn holonomic_count(&self) -> usize {
        self.program
            .kinematics
            .as_ref()
            .map_or(0, |k| k.holonomic.tape.outputs.len())
    }

    /// The values of [`NumericModel::columns`] at `(t, state)`, given the
    /// accelerations there (u̇ with speeds); NaN where a value is not
    /// defined.
    pub fn sample(&self, t: f64, state: &[f64], accelerations: &[f64]) -> Vec<f64> {
        let n = self.coordinates.len();
        let nan_state = vec![f64::NAN; state.len()];
        let on_constraints = self.on_constraints(t, state);
        let state: &[f64] = on_constraints.as_deref().unwrap_or(&nan_state);
        let mut row = Vec::new();
        row.extend_from_slice(&state[..n]);
        let nan = |k: usize| vec![f64::NAN; k];
        match &self.program.kinematics {
            None => {
                row.extend_from_slice(&state[n..]);
                row.extend_from_slice(accelerations);
            }
            Some(k) => {
                let rates = self.rates_on(t, state).unwrap_or_else(|_| nan(n));
                if k.chosen {
                    row.extend_from_slice(&state[n..]);
                    row.extend_from_slice(accelerations);
                    row.extend(rates);
                } else {
                    row.extend(rates);
                    let qdd = self
                        .run_with(&k.coordinate_accelerations, t, state, accelerations)
                        .unwrap_or_else(|_| nan(n));
                    row.extend(qdd);
                }
            }
        }
        row.extend(self.reactions_given(t, state, accelerations));
        row.extend(self.integrals_on(t, state));
        row.extend(self.holonomic_residuals(t, state));
        row
    }

    /// q̇ at `state`: the state's second half, or with speeds the
    /// kinematic equations' q̇(q, u, t); or why they are not defined.
    pub fn rates(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        self.rates_on(t, &self.on_constraints(t, state)?)
    }

    /// [`NumericModel::rates`] at a state already on the constraints
    /// ([`NumericModel::on_constraints`]).
    pub fn rates_on(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        let n = self.coordinates.len();
        let Some(k) = &self.program.kinematics else {
            return Ok(state[n..].to_vec());
        };
        let rates = self.run(&k.rates, t, state)?;
        if rates.iter().all(|x| x.is_finite()) {
            Ok(rates)
        } else {
            Err(Singular {
                reason: "a rate is not finite".into(),
            })
        }
    }

    /// The residuals f(q, t) of the holonomic constraints kept implicit.
    pub fn holonomic_residuals(&self, t: f64, state: &[f64]) -> Vec<f64> {
        match &self.program.kinematics {
            Some(k) => self
                .run(&k.holonomic, t, state)
                .unwrap_or_else(|_| vec![f64::NAN; self.holonomic_count()]),
            None => Vec::new(),
        }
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

    /// The initial state: q then q̇, or q then u with speeds; missing
    /// values 0.
    pub fn initial_state(&self) -> Vec<f64> {
        self.initial.clone()
    }

    /// The initial state from the initial values: (q, q̇), or (q, u) with
    /// u = W(q)·q̇ + b at t = 0 (a rate not given counts 0), each speed
    /// `--init` gives replacing its value. A rate given that the speeds
    /// then do not reproduce (a dependent rate the constraints determine
    /// otherwise) is an error, not silently replaced: the run would not
    /// start where the user said.
    fn initial_of<S: Solution + ?Sized>(
        &self,
        d: &S,
        given_speeds: &[(String, f64)],
        given_rates: &[(String, f64)],
    ) -> Result<Vec<f64>, SimError> {
        let value = |order: u32| {
            self.coordinates.iter().map(move |c| {
                self.initial_values
                    .get(&(c.clone(), order))
                    .copied()
                    .unwrap_or(0.0)
            })
        };
        let mut q: Vec<f64> = value(0).collect();
        let qd: Vec<f64> = value(1).collect();
        self.satisfy_holonomic(&mut q)?;
        let q = q;
        let Some(kinematics) = &self.program.kinematics else {
            return Ok(q.into_iter().chain(qd).collect());
        };
        let at_start = |f: &eom_tape::Function, second: &[f64]| {
            let mut scratch = self.scratch.borrow_mut();
            self.program
                .evaluate(
                    f,
                    &self.parameter_values,
                    &self.derived_values,
                    0.0,
                    &q,
                    second,
                    &mut scratch,
                )
                .map_err(|factor| SimError::SingularSpeeds(factor.source.clone()))
        };
        let mut u = at_start(&kinematics.speeds_of_rates, &qd)?;
        for (name, v) in given_speeds {
            let i = kinematics
                .speeds
                .iter()
                .position(|s| s == name)
                // Not a dependent speed kept implicit (`is_none_or` is newer
                // than the crates' MSRV, 1.80).
                .filter(|i| !matches!(&self.program.constraint, Some(c) if c.dependent.contains(i)))
                .ok_or_else(|| SimError::DependentSpeed(name.clone()))?;
            u[i] = *v;
        }
        let state: Vec<f64> = q.iter().copied().chain(u.iter().copied()).collect();
        let on_constraints = self
            .on_constraints(0.0, &state)
            .map_err(|s| SimError::SingularSpeeds(s.reason))?;
        u = on_constraints[q.len()..].to_vec();
        // Rates singular at the start (Euler angles at gimbal lock) are the
        // run's to report, at t = 0.
        if let (true, Ok(rates)) = (given_speeds.is_empty(), at_start(&kinematics.rates, &u)) {
            for (name, given) in given_rates {
                let j = self
                    .coordinates
                    .iter()
                    .position(|c| c == name)
                    .expect("a coordinate");
                let computed = rates[j];
                if (given - computed).abs() > 1e-9 * computed.abs().max(1.0) {
                    let by = d
                        .model()
                        .constrained
                        .as_ref()
                        .and_then(|c| {
                            c.velocity
                                .iter()
                                .find(|v| v.eliminates == Symbol::coord(name, 1))
                        })
                        .map(|v| v.label.clone());
                    return Err(SimError::InconsistentRate {
                        rate: format!("{name}'"),
                        given: *given,
                        computed,
                        by,
                    });
                }
            }
        }
        Ok(q.into_iter().chain(u).collect())
    }

    /// Solves the holonomic constraints f(q, 0) = 0 for the coordinates
    /// they determine, the other coordinates held, so that the run starts
    /// on them. A determined coordinate's given value (the model's
    /// `initial` or `--init`) is the first guess, as LANGUAGE.md says: it
    /// picks the assembly (a four-bar's open or crossed branch) and need
    /// not satisfy the constraint to sixteen digits. No solution near the
    /// guess is an error.
    fn satisfy_holonomic(&self, q: &mut [f64]) -> Result<(), SimError> {
        let given = q.to_vec();
        self.solve_holonomic(0.0, q);
        let at = self.with_zero_speeds(q);
        for h in &self.holonomic {
            let i = h.coordinate;
            let residual = self.relative_size(&h.residual, 0.0, &at);
            // NaN is no solution either.
            if residual.is_nan() || residual > 1e-12 {
                return Err(SimError::InconsistentCoordinate {
                    coordinate: self.coordinates[i].clone(),
                    given: given[i],
                    by: h.label.clone(),
                });
            }
        }
        Ok(())
    }

    /// Puts `state` back on the constraints at `t`: the coordinates the
    /// holonomic constraints determine solved again, the others held, and
    /// dependent speeds kept implicit solved again from the independent
    /// ones (the velocity constraints otherwise hold exactly, through the
    /// dependent speeds; only the coordinates drift, by the integrator's
    /// error).
    pub fn project(&self, t: f64, state: &mut [f64]) {
        let n = self.coordinates.len();
        self.solve_holonomic(t, &mut state[..n]);
        if let Ok(on) = self.on_constraints(t, state) {
            let on = on.into_owned();
            state.copy_from_slice(&on);
        }
    }

    fn with_zero_speeds(&self, q: &[f64]) -> Vec<f64> {
        let mut s = q.to_vec();
        s.resize(self.state_len(), 0.0);
        s
    }

    /// Levenberg–Marquardt on f(q, t) = 0 over the determined coordinates:
    /// Newton's steps where the Jacobian allows, shorter steps along the
    /// gradient where it is singular (a four-bar's loop equations at q = 0,
    /// where every rod is along x0). Leaves `q` where it stopped.
    fn solve_holonomic(&self, t: f64, q: &mut [f64]) {
        let k = self.holonomic.len();
        if k == 0 {
            return;
        }
        let residuals = |q: &[f64]| -> nalgebra::DVector<f64> {
            let at = self.with_zero_speeds(q);
            nalgebra::DVector::from_iterator(
                k,
                self.holonomic
                    .iter()
                    .map(|h| self.evaluate(&h.residual, t, &at)),
            )
        };
        let converged = |q: &[f64]| {
            let at = self.with_zero_speeds(q);
            self.holonomic
                .iter()
                .all(|h| self.relative_size(&h.residual, t, &at) <= 1e-15)
        };
        let mut damping = 1e-3;
        for _ in 0..200 {
            if converged(q) {
                break;
            }
            let f = residuals(q);
            let at = self.with_zero_speeds(q);
            let j = DMatrix::from_fn(k, k, |r, c| {
                self.evaluate(&self.holonomic_jacobian[r][c], t, &at)
            });
            let normal = j.transpose() * &j;
            let gradient = j.transpose() * &f;
            let mut improved = false;
            for _ in 0..40 {
                let damped = &normal + DMatrix::identity(k, k) * damping;
                let Some(step) = damped.lu().solve(&gradient) else {
                    damping *= 4.0;
                    continue;
                };
                let mut trial = q.to_vec();
                for (l, h) in self.holonomic.iter().enumerate() {
                    trial[h.coordinate] -= step[l];
                }
                if residuals(&trial).norm_squared() < f.norm_squared() {
                    q.copy_from_slice(&trial);
                    damping = (damping / 3.0).max(1e-15);
                    improved = true;
                    break;
                }
                damping *= 4.0;
            }
            if !improved {
                break;
            }
        }
    }

    fn evaluate(&self, e: &Expr, t: f64, state: &[f64]) -> f64 {
        let n = self.coordinates.len();
        e.eval(&|s| match s {
            Symbol::Param(p) => self.parameters.get(&**p).copied(),
            s if self.speed_symbols.contains(s) => self
                .speed_symbols
                .iter()
                .position(|u| u == s)
                .map(|k| state[n + k]),
            Symbol::Coord { name, order }
                if *order == 0 || (*order == 1 && self.speed_symbols.is_empty()) =>
            {
                self.coordinates
                    .iter()
                    .position(|c| **c == **name)
                    .map(|i| state[i + *order as usize * n])
            }
            Symbol::Initial { name, order } => self
                .initial_values
                .get(&(name.to_string(), *order))
                .copied(),
            Symbol::Time => Some(t),
            _ => None,
        })
        .unwrap_or(f64::NAN)
    }

    /// Runs one of the program's tapes at `state`.
    fn run(&self, f: &eom_tape::Function, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        self.run_with(f, t, state, &[])
    }

    /// Runs a tape that may read the accelerations at `state` as inputs
    /// (solved numerically when the program has no closed form).
    fn run_with(
        &self,
        f: &eom_tape::Function,
        t: f64,
        state: &[f64],
        accelerations: &[f64],
    ) -> Result<Vec<f64>, Singular> {
        let n = self.coordinates.len();
        let (q, qd) = state.split_at(n);
        let mut scratch = self.scratch.borrow_mut();
        self.program
            .evaluate_with_accelerations(
                f,
                &self.parameter_values,
                &self.derived_values,
                (t, q, qd),
                accelerations,
                &mut scratch,
            )
            .map_err(|factor| Singular {
                reason: match &factor.coordinate {
                    Some(c) => format!("{} = 0 (coordinate {c})", factor.source),
                    None => format!("{} = 0", factor.source),
                },
            })
    }

    /// q̈ at `state` (u̇ with speeds), or why it is not defined.
    pub fn accelerations(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        self.accelerations_on(t, &self.on_constraints(t, state)?)
    }

    /// [`NumericModel::accelerations`] at a state already on the
    /// constraints ([`NumericModel::on_constraints`]).
    pub fn accelerations_on(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        // The tape guards every denominator it divides by; without one,
        // test the determinant before evaluating.
        let a = match (&self.program.accelerations, &self.program.constraint) {
            (_, Some(_)) => self.accelerations_with_multipliers(t, state)?,
            (Some(f), None) => self.run(f, t, state)?,
            (None, None) => self.solve_mass_matrix(t, state)?,
        };
        if a.iter().all(|x| x.is_finite()) {
            Ok(a)
        } else {
            Err(Singular {
                reason: "an acceleration is not finite".into(),
            })
        }
    }

    /// u̇ from M·u̇ = f at `state`, for a program without closed-form
    /// accelerations: M is symmetric positive definite (Kane's and
    /// Lagrange's equations), so by Cholesky, with the generated code's
    /// test (a pivot not above `SINGULAR_TOLERANCE` times its diagonal
    /// entry of M is singular), M and f evaluated once.
    fn solve_mass_matrix(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        let n = self.speed_count();
        let m = self.run(&self.program.mass_matrix, t, state)?;
        let f = self.run(&self.program.forcing, t, state)?;
        if m.iter().chain(&f).any(|v| !v.is_finite()) {
            return Err(Singular {
                reason: "an entry of the mass matrix or the forcing is not finite".into(),
            });
        }
        let not_positive_definite = || Singular {
            reason: "a pivot of its Cholesky factorization vanishes".into(),
        };
        let m = DMatrix::from_row_slice(n, n, &m);
        let diagonal = m.diagonal();
        let cholesky = m.cholesky().ok_or_else(not_positive_definite)?;
        let l = cholesky.l_dirty();
        if (0..n).any(|i| l[(i, i)] * l[(i, i)] <= eom_tape::SINGULAR_TOLERANCE * diagonal[i]) {
            return Err(not_positive_definite());
        }
        Ok(cholesky.solve(&DVector::from_vec(f)).as_slice().to_vec())
    }

    /// The unknowns (reactions) at `state`.
    pub fn reactions(&self, t: f64, state: &[f64]) -> Vec<f64> {
        let Ok(state) = self.on_constraints(t, state) else {
            return vec![f64::NAN; self.reactions.len()];
        };
        // Closed-form accelerations are computed inside the reactions'
        // tape; otherwise it reads them as inputs.
        let solved_here = match (&self.program.accelerations, &self.program.constraint) {
            (Some(_), None) => Ok(Vec::new()),
            _ => self.accelerations_on(t, &state),
        };
        match solved_here {
            Ok(a) => self.reactions_given(t, &state, &a),
            Err(_) => vec![f64::NAN; self.reactions.len()],
        }
    }

    /// The unknowns at `state`, given the accelerations there (read when
    /// they are solved numerically, beyond three speeds).
    fn reactions_given(&self, t: f64, state: &[f64], accelerations: &[f64]) -> Vec<f64> {
        match &self.program.reactions {
            Some(f) => self
                .run_with(f, t, state, accelerations)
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
        match self.on_constraints(t, state) {
            Ok(state) => self.integrals_on(t, &state),
            Err(_) => vec![f64::NAN; self.integrals.len()],
        }
    }

    fn integrals_on(&self, t: f64, state: &[f64]) -> Vec<f64> {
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

    /// The plane the plot projects the tip on, when there is a tip.
    pub fn tip_view(&self) -> Option<TipView> {
        self.tip_view.clone()
    }

    /// The view of the tip, its axes labelled with their unit: metres for
    /// the mass center (when the model has units), a unit vector's
    /// components otherwise.
    fn view_of_tip(&self, model: &eom_mech::Model, state: &[f64]) -> TipView {
        let subject = match &self.tip_axis {
            Some(axis) => format!("tip of {axis}"),
            None => "axis tip".to_string(),
        };
        let mut view = self.plain_view_of_tip(model, state, &subject);
        match &self.tip_axis {
            Some(axis) => {
                for label in &mut view.labels {
                    *label = format!("{label} component of {axis}");
                }
            }
            None if model.has_units() => {
                for label in &mut view.labels {
                    *label = format!("{label} [m]");
                }
            }
            None => {}
        }
        view
    }

    /// The plane of the view, its axes named by the referential's unit
    /// vectors, and its caption about `subject` (what the plot traces).
    fn plain_view_of_tip(&self, model: &eom_mech::Model, state: &[f64], subject: &str) -> TipView {
        let tree = &model.tree;
        let referential = tree.referential();
        let names = tree
            .basis(referential)
            .map(|e| tree.unit_vector_name(e).to_string());
        let up = model.gravity.as_ref().and_then(|g| {
            let c = tree.components(&g.direction, referential);
            let c = Vector3::from_fn(|i, _| -self.evaluate(&c[i], 0.0, state));
            let norm = c.norm();
            (norm.is_finite() && norm > 0.0).then(|| c / norm)
        });
        let unit = |k: usize| -> [f64; 3] { std::array::from_fn(|i| f64::from(u8::from(i == k))) };
        let Some(up) = up else {
            return TipView {
                axes: [unit(0), unit(1)],
                labels: [names[0].clone(), names[1].clone()],
                caption: format!("{subject} on the plane ({}, {})", names[0], names[1]),
            };
        };
        let caption = format!("{subject} seen from above");
        if let Some(k) = (0..3).find(|&k| up[k].abs() > 1.0 - 1e-12) {
            // Up is ±e_k: the next two unit vectors, in the order that
            // makes (horizontal, vertical, up) right-handed.
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let (i, j) = if up[k] > 0.0 { (i, j) } else { (j, i) };
            return TipView {
                axes: [unit(i), unit(j)],
                labels: [names[i].clone(), names[j].clone()],
                caption,
            };
        }
        // Oblique gravity: the referential's unit vector farthest from the
        // vertical, made horizontal, then up × it.
        let k = (0..3)
            .min_by(|&a, &b| up[a].abs().total_cmp(&up[b].abs()))
            .expect("three axes");
        let h = (Vector3::from(unit(k)) - up * up[k]).normalize();
        let v = up.cross(&h);
        let (h, v): ([f64; 3], [f64; 3]) = (h.into(), v.into());
        let label = |a: &[f64; 3]| {
            let mut out = String::new();
            for (c, name) in a.iter().zip(&names) {
                if c.abs() < 1e-12 {
                    continue;
                }
                let magnitude = format!("{:.4}", c.abs());
                match (out.is_empty(), *c < 0.0) {
                    (true, false) => out.push_str(&format!("{magnitude} {name}")),
                    (true, true) => out.push_str(&format!("-{magnitude} {name}")),
                    (false, false) => out.push_str(&format!(" + {magnitude} {name}")),
                    (false, true) => out.push_str(&format!(" - {magnitude} {name}")),
                }
            }
            out
        };
        TipView {
            labels: [label(&h), label(&v)],
            axes: [h, v],
            caption,
        }
    }
}

/// An exact value too large for an `f64`, in scientific notation with at
/// most 16 significant digits (`1e400`, `-2.5e999`).
fn scientific(r: &Rational) -> String {
    let v = rational_to_f64(r);
    if v.is_finite() {
        return v.to_string();
    }
    let integer = r.to_integer().to_string();
    let (sign, digits) = match integer.strip_prefix('-') {
        Some(d) => ("-", d),
        None => ("", integer.as_str()),
    };
    let exponent = digits.len() - 1;
    let mantissa = digits[1..digits.len().min(16)].trim_end_matches('0');
    if mantissa.is_empty() {
        format!("{sign}{}e{exponent}", &digits[..1])
    } else {
        format!("{sign}{}.{mantissa}e{exponent}", &digits[..1])
    }
}
