//! Dependent speeds kept implicit in the generated module: the constraint
//! rows B(q, t) and offsets b(q, t) and their rates of change along the
//! motion (tapes of the program), `on_constraints` (the dependent speeds
//! from the independent ones, B_d u_d = −(B_i u_i + b)) and the
//! accelerations with the multipliers, [M −Bᵀ; B 0] (u', λ) = (f, −c),
//! c = Ḃ u + ḃ, both by `solve_linear`: Gaussian elimination with partial
//! pivoting on fixed-size arrays, the one solver the printer writes itself
//! besides the Cholesky of `cholesky.rs`. The simulator does the same
//! arithmetic with nalgebra (`eom-sim`'s `numeric/implicit.rs`).

use quote::quote;

use super::identifiers::usize_literal;
use super::module::Writer;

/// What `Singular` reports where the constraints stop determining the
/// dependent speeds or the multipliers.
pub(super) const CONSTRAINTS_SINGULAR: &str =
    "a pivot of the constraints' elimination (the rows stop determining the dependent speeds or the multipliers)";

impl Writer<'_> {
    /// The functions of the constraints kept implicit, `on_constraints` and
    /// the accelerations with the multipliers.
    pub(super) fn implicit_constraints(&mut self) {
        let c = self
            .program
            .constraint
            .as_ref()
            .expect("constraints kept implicit");
        let (rows_rate, offsets_rate) = c.rates.as_ref().expect(
            "the generated module keeps constraints implicit only when the speeds are the rates",
        );
        let m = c.dependent.len();
        let nc = usize_literal(m);
        let dependent = c.dependent.iter().map(|&d| usize_literal(d));
        self.items.push(quote! {
            /// The number of velocity constraints kept implicit.
            pub const NC: usize = #nc;
            /// Each constraint's dependent speed, an index into [`SPEEDS`].
            pub const DEPENDENT: [usize; NC] = [#(#dependent),*];
            /// What [`Singular`] reports where the constraint rows stop determining the
            /// dependent speeds or the multipliers.
            pub const CONSTRAINTS_SINGULAR: &str = #CONSTRAINTS_SINGULAR;
        });
        let entries: Vec<String> = (0..m * self.state.hints.len())
            .map(|k| format!("b{k}"))
            .collect();
        let n = self.state.hints.len();
        for (summary, name, f) in [
            (
                "The rows B(q, t) of the velocity constraints B u + b = 0 kept implicit:",
                "constraint_rows",
                &c.rows,
            ),
            (
                "The rows' rates of change along the motion, with the speeds held:",
                "constraint_rows_rate",
                rows_rate,
            ),
        ] {
            self.function_of_rows(summary, name, f, &entries, n);
        }
        let offsets: Vec<String> = (0..m).map(|k| format!("o{k}")).collect();
        for (summary, name, f) in [
            (
                "The offsets b(q, t) of the velocity constraints B u + b = 0 kept implicit:",
                "constraint_offsets",
                &c.offsets,
            ),
            (
                "The offsets' rates of change along the motion, with the speeds held:",
                "constraint_offsets_rate",
                offsets_rate,
            ),
        ] {
            self.function_of_offsets(summary, name, f, &offsets);
        }
        self.items.push(quote! {
            /// Solves a x = y in place (x in `y`) by Gaussian elimination with partial
            /// pivoting, or [`Singular`] ([`CONSTRAINTS_SINGULAR`]) where a pivot is not
            /// above [`SINGULAR_TOLERANCE`] times the largest entry of `a` as given.
            #[inline]
            #[allow(clippy::needless_range_loop)]
            pub fn solve_linear<const K: usize>(a: &mut [[f64; K]; K], y: &mut [f64; K]) -> Result<(), Singular> {
                let scale = a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
                for col in 0..K {
                    let mut best = col;
                    for row in col..K {
                        if a[row][col].abs() > a[best][col].abs() {
                            best = row;
                        }
                    }
                    let pivot = a[best][col];
                    if !(pivot.abs() > SINGULAR_TOLERANCE * scale) {
                        return Err(Singular { factor: CONSTRAINTS_SINGULAR, coordinate_hint: None, value: pivot });
                    }
                    a.swap(col, best);
                    y.swap(col, best);
                    for row in col + 1..K {
                        let factor = a[row][col] / pivot;
                        for k in col..K {
                            a[row][k] -= factor * a[col][k];
                        }
                        y[row] -= factor * y[col];
                    }
                }
                for col in (0..K).rev() {
                    for k in col + 1..K {
                        y[col] -= a[col][k] * y[k];
                    }
                    y[col] /= a[col][col];
                }
                Ok(())
            }
        });
        self.items.push(quote! {
            /// The speeds with the dependent ones ([`DEPENDENT`]) solved from the
            /// independent ones: B_d u_d = −(B_i u_i + b). Only [`rhs`] and
            /// [`initial_state`] call it: every other function reads u as given, so
            /// put a state's speeds on the constraints first (an integrator's dependent
            /// speeds drift).
            #[inline]
            #[allow(clippy::needless_range_loop)]
            pub fn on_constraints(p: &Params, t: f64, q: &[f64; N], u: &[f64; NU]) -> Result<[f64; NU], Singular> {
                let mut u = *u;
                for d in DEPENDENT {
                    u[d] = 0.0;
                }
                let b = constraint_rows(p, t, q, &u);
                let offsets = constraint_offsets(p, t, q, &u);
                let mut a = [[0.0_f64; NC]; NC];
                let mut y = [0.0_f64; NC];
                for i in 0..NC {
                    y[i] = -offsets[i];
                    for j in 0..NU {
                        y[i] -= b[i][j] * u[j];
                    }
                    for (k, &d) in DEPENDENT.iter().enumerate() {
                        a[i][k] = b[i][d];
                    }
                }
                solve_linear(&mut a, &mut y)?;
                for (k, &d) in DEPENDENT.iter().enumerate() {
                    u[d] = y[k];
                }
                Ok(u)
            }
        });
        self.items.push(quote! {
            /// The speeds' derivatives u' on the constraints, with their multipliers λ:
            /// M u' = f + Bᵀ λ and B u' + c = 0, c = B' u + b' (the speeds on the
            /// constraints: [`on_constraints`]), solved together by [`solve_linear`].
            #[inline]
            #[allow(clippy::needless_range_loop)]
            pub fn accelerations(p: &Params, t: f64, q: &[f64; N], u: &[f64; NU]) -> Result<[f64; NU], Singular> {
                let m = mass_matrix(p, t, q, u);
                let f = forcing(p, t, q, u);
                let b = constraint_rows(p, t, q, u);
                let b_rate = constraint_rows_rate(p, t, q, u);
                let offsets_rate = constraint_offsets_rate(p, t, q, u);
                let mut a = [[0.0_f64; NU + NC]; NU + NC];
                let mut y = [0.0_f64; NU + NC];
                for i in 0..NU {
                    a[i][..NU].copy_from_slice(&m[i]);
                    for k in 0..NC {
                        a[i][NU + k] = -b[k][i];
                    }
                    y[i] = f[i];
                }
                for k in 0..NC {
                    a[NU + k][..NU].copy_from_slice(&b[k]);
                    let mut bias = offsets_rate[k];
                    for j in 0..NU {
                        bias += b_rate[k][j] * u[j];
                    }
                    y[NU + k] = -bias;
                }
                if a.iter().flatten().chain(y.iter()).any(|v| !v.is_finite()) {
                    return Err(Singular { factor: CONSTRAINTS_SINGULAR, coordinate_hint: None, value: f64::NAN });
                }
                solve_linear(&mut a, &mut y)?;
                let mut ud = [0.0_f64; NU];
                ud.copy_from_slice(&y[..NU]);
                Ok(ud)
            }
        });
    }
}
