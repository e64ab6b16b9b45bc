//! The velocity constraints kept implicit, in numbers: the dependent speeds
//! from the independent ones, B_d·u_d = −(B_i·u_i + b), and the
//! accelerations with the constraints' multipliers,
//! [M −Bᵀ; B 0]·(u̇, λ) = (f, −c).
//!
//! The integrator carries every speed, but only the independent ones are
//! state: each evaluation first puts the dependent speeds on the
//! constraints, so the velocity constraints hold at every sample to
//! rounding, whatever the integrator's error.

use std::borrow::Cow;

use eom_tape::Leaf;
use nalgebra::{DMatrix, DVector};

use super::{NumericModel, Singular};

impl NumericModel {
    fn implicit(&self) -> &eom_tape::ImplicitConstraints {
        self.program
            .constraint
            .as_ref()
            .expect("constraints kept implicit")
    }

    /// `state` with its dependent speeds solved from the constraints kept
    /// implicit (the state itself without them): what every evaluation of
    /// the state reads, solved once.
    pub fn on_constraints<'s>(&self, t: f64, state: &'s [f64]) -> Result<Cow<'s, [f64]>, Singular> {
        let Some(c) = &self.program.constraint else {
            return Ok(Cow::Borrowed(state));
        };
        let n = self.coordinates.len();
        let mut at = state.to_vec();
        for &d in &c.dependent {
            at[n + d] = 0.0;
        }
        let rows = self.constraint_rows(t, &at)?;
        let offsets = DVector::from_vec(self.run(&c.offsets, t, &at)?);
        let free_part = &rows * DVector::from_column_slice(&at[n..]) + offsets;
        let dependent_columns = rows.select_columns(&c.dependent);
        let speeds = solve_regular(dependent_columns, -free_part).ok_or_else(|| Singular {
            reason: "the constraints kept implicit stop determining the dependent speeds".into(),
        })?;
        for (&d, u) in c.dependent.iter().zip(speeds.iter()) {
            at[n + d] = *u;
        }
        Ok(Cow::Owned(at))
    }

    /// B at `state`, one row per constraint.
    fn constraint_rows(&self, t: f64, state: &[f64]) -> Result<DMatrix<f64>, Singular> {
        let c = self.implicit();
        let entries = self.run(&c.rows, t, state)?;
        Ok(DMatrix::from_row_slice(
            c.dependent.len(),
            self.speed_count(),
            &entries,
        ))
    }

    /// c = Ḃ·u + ḃ at a state on the constraints: the rows' and offsets'
    /// rates of change along the motion, forward-mode on their tapes (q
    /// moving at q̇(q, u), the speeds held, t at 1).
    fn bias(&self, t: f64, state: &[f64]) -> Result<Vec<f64>, Singular> {
        let c = self.implicit();
        let n = self.coordinates.len();
        let rates = match &self.program.kinematics {
            Some(k) => self.run(&k.rates, t, state)?,
            None => state[n..].to_vec(),
        };
        let input = |leaf: Leaf| match leaf {
            Leaf::Parameter(i) => (self.parameter_values[i], 0.0),
            Leaf::Derived(i) => (self.derived_values[i], 0.0),
            Leaf::Coordinate(i) => (state[i], rates[i]),
            Leaf::Rate(i) => (state[n + i], 0.0),
            Leaf::Time => (t, 1.0),
            Leaf::Acceleration(_) => (f64::NAN, f64::NAN),
        };
        let mut scratch = Vec::new();
        let rows_rate = c.rows.tape.tangent(&input, &mut scratch);
        let offsets_rate = c.offsets.tape.tangent(&input, &mut scratch);
        let speeds = DVector::from_column_slice(&state[n..]);
        let m = c.dependent.len();
        let bias = DMatrix::from_row_slice(m, self.speed_count(), &rows_rate) * speeds
            + DVector::from_vec(offsets_rate);
        Ok(bias.as_slice().to_vec())
    }

    /// u̇ at a state on the constraints, from M·u̇ = f + Bᵀ·λ and
    /// B·u̇ + c = 0 together: the augmented matrix is not definite, so by
    /// LU with partial pivoting.
    pub(super) fn accelerations_with_multipliers(
        &self,
        t: f64,
        state: &[f64],
    ) -> Result<Vec<f64>, Singular> {
        let c = self.implicit();
        let n = self.speed_count();
        let m = c.dependent.len();
        let mass = self.run(&self.program.mass_matrix, t, state)?;
        let forcing = self.run(&self.program.forcing, t, state)?;
        let rows = self.constraint_rows(t, state)?;
        let bias = self.bias(t, state)?;
        let mut augmented = DMatrix::zeros(n + m, n + m);
        augmented
            .view_mut((0, 0), (n, n))
            .copy_from(&DMatrix::from_row_slice(n, n, &mass));
        augmented
            .view_mut((0, n), (n, m))
            .copy_from(&-rows.transpose());
        augmented.view_mut((n, 0), (m, n)).copy_from(&rows);
        let right = DVector::from_iterator(
            n + m,
            forcing.into_iter().chain(bias.into_iter().map(|b| -b)),
        );
        let solution = solve_regular(augmented, right).ok_or_else(|| Singular {
            reason: "with the constraints' rows, a pivot of its elimination vanishes".into(),
        })?;
        Ok(solution.as_slice()[..n].to_vec())
    }
}

/// x with a x = y, by LU with partial pivoting, or `None` where a pivot is
/// not above the singular tolerance times a's largest entry (the generated
/// code's `solve_linear` test) or x is not finite.
fn solve_regular(a: DMatrix<f64>, y: DVector<f64>) -> Option<DVector<f64>> {
    let scale = a.amax();
    let lu = a.lu();
    let regular = lu
        .u()
        .diagonal()
        .iter()
        .all(|p| p.abs() > eom_tape::SINGULAR_TOLERANCE * scale);
    regular
        .then(|| lu.solve(&y))
        .flatten()
        .filter(|x| x.iter().all(|v| v.is_finite()))
}
