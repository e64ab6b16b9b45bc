//! The linearization of the integrated equations about a nominal motion, in
//! numbers: for derivations whose dependent speeds are kept implicit (the
//! bicycle), which have no closed-form linear equations, and as an
//! independent check of those that do.
//!
//! The perturbation's variables are the held coordinates that no
//! holonomic constraint determines, then the independent speeds. A state
//! near the nominal is built from them as the simulator builds every
//! state: the coordinates the holonomic constraints determine solved again,
//! the dependent speeds solved from the constraint rows. A is the Jacobian
//! of the variables' rates at the nominal, by an 8th-order central
//! difference in each variable.

use std::collections::HashMap;

use eom_cas::Symbol;
use eom_mech::model::NominalMotion;
use nalgebra::DMatrix;

use super::NumericModel;

/// The weights of the 8th-order central difference:
/// f′(0) ≈ Σₖ cₖ (f(kh) − f(−kh)) / h.
const STENCIL: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];

/// The relative step of the differences: truncation ≈ h⁸, rounding
/// ≈ 1e-16 / h.
const STEP: f64 = 1e-2;

/// The rates at the nominal, relative to the state's scale, above which it
/// is not a motion.
const NOT_A_MOTION: f64 = 1e-8;

/// A nominal motion, in numbers, and the perturbation's variables.
pub struct Perturbation {
    /// The variables' names: `roll`, then `roll'` (or a chosen speed).
    pub variables: Vec<String>,
    /// A of δẋ = A δx.
    pub first_order: DMatrix<f64>,
}

impl NumericModel {
    /// Replaces the parameters' values (those not given keep theirs).
    pub fn set_parameters(&mut self, values: &HashMap<String, f64>) {
        for (name, v) in values {
            if let Some(slot) = self.parameters.get_mut(name) {
                *slot = *v;
            }
        }
        self.parameter_values = self
            .program
            .parameters
            .iter()
            .map(|p| match &p.symbol {
                Symbol::Param(n) => self.parameters.get(&**n).copied().unwrap_or(f64::NAN),
                _ => f64::NAN,
            })
            .collect();
        self.derived_values = self.program.derived_values(&self.parameter_values);
    }

    /// The first-order linear equations of the perturbation about
    /// `nominal` at the current parameters, or why there are none: a
    /// coordinate left out that is not cyclic, a constraint the nominal
    /// breaks, a nominal that is not a motion.
    pub fn perturbation(&self, nominal: &NominalMotion) -> Result<Perturbation, String> {
        let layout = Layout::of(self, nominal);
        let base = self.nominal_state(&layout, nominal)?;
        let rates = |x: &[f64]| self.variables_rates(&layout, &base, x);
        let x0 = vec![0.0; layout.len()];
        let at_nominal = rates(&x0)?;
        let scale = base.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        if let Some((k, r)) = at_nominal
            .iter()
            .enumerate()
            .find(|(_, r)| r.abs() > NOT_A_MOTION * scale * scale)
        {
            return Err(format!(
                "the nominal motion is not a motion: the rate of {} is {r:e} there, not 0",
                layout.names[k]
            ));
        }
        for &c in &layout.left_out {
            let mut moved = base.clone();
            moved[c] += 0.3;
            let n = self.coordinates.len();
            let offset = self.variables_rates_at(&layout, &moved[..n], &moved[n..], &x0)?;
            if offset
                .iter()
                .zip(&at_nominal)
                .any(|(a, b)| (a - b).abs() > NOT_A_MOTION * scale * scale)
            {
                return Err(format!(
                    "`{}` is not held by the nominal motion, and the equations depend on it (it is not cyclic): give its value",
                    self.coordinates[c]
                ));
            }
        }
        let m = layout.len();
        let mut first_order = DMatrix::zeros(m, m);
        for j in 0..m {
            let h = STEP;
            let mut column = vec![0.0; m];
            for (k, c) in STENCIL.iter().enumerate() {
                let s = (k + 1) as f64 * h;
                let mut plus = x0.clone();
                plus[j] = s;
                let mut minus = x0.clone();
                minus[j] = -s;
                let (up, down) = (rates(&plus)?, rates(&minus)?);
                for i in 0..m {
                    column[i] += c * (up[i] - down[i]) / h;
                }
            }
            for i in 0..m {
                first_order[(i, j)] = column[i];
            }
        }
        Ok(Perturbation {
            variables: layout.names,
            first_order,
        })
    }

    /// The state of the nominal motion: the held coordinates and speeds at
    /// their values, the other coordinates 0 (cyclic) or solved from the
    /// holonomic constraints, the other independent speeds 0 and the
    /// dependent ones solved.
    fn nominal_state(&self, layout: &Layout, nominal: &NominalMotion) -> Result<Vec<f64>, String> {
        let n = self.coordinates.len();
        let mut state = vec![0.0; self.state_len()];
        for (symbol, value) in &nominal.held {
            let v = self.evaluate(value, 0.0, &state);
            if !v.is_finite() {
                return Err(format!("the nominal value of `{symbol}` is not a number"));
            }
            match layout.slot_of(self, symbol) {
                Some(slot) => state[slot] = v,
                None => return Err(format!("`{symbol}` is neither a coordinate nor a speed")),
            }
        }
        let held: Vec<(usize, f64)> = layout
            .determined
            .iter()
            .filter(|c| layout.held_coordinates.contains(c))
            .map(|&c| (c, state[c]))
            .collect();
        self.solve_holonomic(0.0, &mut state[..n]);
        for (c, v) in held {
            if (state[c] - v).abs() > 1e-9 * v.abs().max(1.0) {
                return Err(format!(
                    "the nominal's `{} = {v}` breaks the holonomic constraints (they give {})",
                    self.coordinates[c], state[c]
                ));
            }
        }
        let on = self
            .on_constraints(0.0, &state)
            .map_err(|s| s.reason)?
            .into_owned();
        for (&d, given) in layout.dependent_speeds.iter().zip(&layout.dependent_given) {
            if let Some(v) = given {
                if (on[n + d] - v).abs() > 1e-9 * v.abs().max(1.0) {
                    return Err(format!(
                        "the nominal's speed {} = {v} disagrees with the constraints (they give {})",
                        layout.speed_names[d],
                        on[n + d]
                    ));
                }
            }
        }
        Ok(on)
    }

    /// The rates of the variables at the nominal moved by `x`.
    fn variables_rates(
        &self,
        layout: &Layout,
        base: &[f64],
        x: &[f64],
    ) -> Result<Vec<f64>, String> {
        let n = self.coordinates.len();
        self.variables_rates_at(layout, &base[..n], &base[n..], x)
    }

    fn variables_rates_at(
        &self,
        layout: &Layout,
        q: &[f64],
        u: &[f64],
        x: &[f64],
    ) -> Result<Vec<f64>, String> {
        let n = self.coordinates.len();
        let mut state: Vec<f64> = q.iter().chain(u).copied().collect();
        let scale = |v: f64| v.abs().max(1.0);
        let coordinates = layout.perturbed_coordinates.len();
        for (k, &c) in layout.perturbed_coordinates.iter().enumerate() {
            state[c] += x[k] * scale(q[c]);
        }
        for (k, &s) in layout.independent_speeds.iter().enumerate() {
            state[n + s] += x[coordinates + k] * scale(u[s]);
        }
        self.solve_holonomic(0.0, &mut state[..n]);
        let state = self.on_constraints(0.0, &state).map_err(|s| s.reason)?;
        let rates = self.rates_on(0.0, &state).map_err(|s| s.reason)?;
        let accelerations = self.accelerations_on(0.0, &state).map_err(|s| s.reason)?;
        // In the scaled variables x (each moved by its scale), as the
        // columns are.
        Ok(layout
            .perturbed_coordinates
            .iter()
            .map(|&c| rates[c] / scale(q[c]))
            .chain(
                layout
                    .independent_speeds
                    .iter()
                    .map(|&s| accelerations[s] / scale(u[s])),
            )
            .collect())
    }
}

/// Which coordinates and speeds the perturbation moves.
struct Layout {
    /// Coordinates the nominal holds.
    held_coordinates: Vec<usize>,
    /// Coordinates the holonomic constraints determine.
    determined: Vec<usize>,
    /// Coordinates neither held nor determined: they must be cyclic.
    left_out: Vec<usize>,
    /// The held coordinates the constraints do not determine.
    perturbed_coordinates: Vec<usize>,
    /// The speeds the constraints leave independent.
    independent_speeds: Vec<usize>,
    /// The others, and the value the nominal gives each, if any.
    dependent_speeds: Vec<usize>,
    dependent_given: Vec<Option<f64>>,
    speed_names: Vec<String>,
    names: Vec<String>,
}

impl Layout {
    fn of(model: &NumericModel, nominal: &NominalMotion) -> Layout {
        let n = model.coordinates.len();
        let speed_names: Vec<String> = match &model.program.kinematics {
            Some(k) => k.speeds.clone(),
            None => model.coordinates.iter().map(|c| format!("{c}'")).collect(),
        };
        let held_coordinates: Vec<usize> = (0..n)
            .filter(|&c| {
                nominal
                    .held
                    .iter()
                    .any(|(s, _)| *s == Symbol::coord(&model.coordinates[c], 0))
            })
            .collect();
        let determined: Vec<usize> = model.holonomic.iter().map(|h| h.coordinate).collect();
        let dependent: Vec<usize> = model
            .program
            .constraint
            .as_ref()
            .map(|c| c.dependent.clone())
            .unwrap_or_default();
        let perturbed_coordinates: Vec<usize> = held_coordinates
            .iter()
            .copied()
            .filter(|c| !determined.contains(c))
            .collect();
        let left_out = (0..n)
            .filter(|c| !held_coordinates.contains(c) && !determined.contains(c))
            .collect();
        let independent_speeds: Vec<usize> = (0..speed_names.len())
            .filter(|s| !dependent.contains(s))
            .collect();
        let layout = Layout {
            held_coordinates,
            determined,
            left_out,
            names: perturbed_coordinates
                .iter()
                .map(|&c| model.coordinates[c].clone())
                .chain(independent_speeds.iter().map(|&s| speed_names[s].clone()))
                .collect(),
            perturbed_coordinates,
            independent_speeds,
            dependent_given: Vec::new(),
            dependent_speeds: dependent,
            speed_names,
        };
        let dependent_given = layout
            .dependent_speeds
            .iter()
            .map(|&d| {
                nominal
                    .held
                    .iter()
                    .find(|(s, _)| layout.slot_of(model, s) == Some(n + d))
                    .map(|(_, e)| model.evaluate(e, 0.0, &vec![0.0; model.state_len()]))
            })
            .collect();
        Layout {
            dependent_given,
            ..layout
        }
    }

    fn len(&self) -> usize {
        self.perturbed_coordinates.len() + self.independent_speeds.len()
    }

    /// The state's entry a held symbol sets: a coordinate, a rate that is
    /// a speed (`psi'`), or a chosen speed (`w1`, order 0 of its name).
    fn slot_of(&self, model: &NumericModel, symbol: &Symbol) -> Option<usize> {
        let n = model.coordinates.len();
        let Symbol::Coord { name, order } = symbol else {
            return None;
        };
        let written = format!("{name}{}", "'".repeat(*order as usize));
        if *order == 0 {
            if let Some(c) = model.coordinates.iter().position(|c| c == &written) {
                return Some(c);
            }
        }
        self.speed_names
            .iter()
            .position(|s| *s == written)
            .map(|s| n + s)
    }
}
