//! Beyond three speeds the program has no closed-form accelerations: the
//! generated `accelerations` solves M·x = f at the state, M and f from the
//! generated `mass_matrix` and `forcing`, by an in-place Cholesky
//! factorization M = L·Lᵀ (M is symmetric positive definite: Kane's and
//! Lagrange's equations), then L·y = f and Lᵀ·x = y. Fixed-size arrays,
//! no allocation; a pivot not above `SINGULAR_TOLERANCE` times its
//! diagonal entry of M (or NaN) is `NOT_POSITIVE_DEFINITE`: relative to
//! its own entry, the test does not depend on the units of the speeds.
//!
//! This solve is the one computation the printer writes itself rather
//! than printing a tape.

use quote::quote;

use super::module::{doc, Writer};

impl Writer<'_> {
    pub(super) fn solved_accelerations(&mut self) {
        let (qd, len) = self.state.idents();
        let (what, unknown) = match self.program.kinematics {
            None => ("accelerations q''", "q''"),
            Some(_) => ("speeds' derivatives u'", "u'"),
        };
        let sqrt = if self.options.libm {
            quote!(libm::sqrt(pivot))
        } else {
            quote!(pivot.sqrt())
        };
        let docs = doc(&format!(
            "The {what} = M⁻¹ f, solved numerically (beyond three speeds the
derivation forms no closed form): M = L Lᵀ by Cholesky, M being symmetric
positive definite, then L y = f and Lᵀ {unknown} = y; or [`Singular`]
([`NOT_POSITIVE_DEFINITE`]) where a pivot is not above
[`SINGULAR_TOLERANCE`] times its diagonal entry of M (the squared sine of
the angle between a row and the rows before, in M's inner product)."
        ));
        // L is written in the lower triangle of m, the reciprocals of its
        // diagonal apart (`inverse`); then L y = f and Lᵀ x = y are solved
        // in place in x. (A `//` comment is not a token: the generated
        // code cannot carry these.)
        self.items.push(quote! {
            #docs
            #[inline]
            #[allow(clippy::needless_range_loop)]
            pub fn accelerations(p: &Params, t: f64, q: &[f64; N], #qd: &[f64; #len]) -> Result<[f64; #len], Singular> {
                let mut m = mass_matrix(p, t, q, #qd);
                let mut x = forcing(p, t, q, #qd);
                if m.iter().flatten().chain(x.iter()).any(|v| !v.is_finite()) {
                    return Err(Singular { factor: NOT_FINITE, coordinate_hint: None, value: f64::NAN });
                }
                let mut inverse = [0.0_f64; #len];
                for i in 0..#len {
                    for j in 0..i {
                        let mut sum = m[i][j];
                        for k in 0..j {
                            sum -= m[i][k] * m[j][k];
                        }
                        m[i][j] = sum * inverse[j];
                    }
                    let mut pivot = m[i][i];
                    for k in 0..i {
                        pivot -= m[i][k] * m[i][k];
                    }
                    if pivot <= SINGULAR_TOLERANCE * m[i][i] || pivot.is_nan() {
                        return Err(Singular { factor: NOT_POSITIVE_DEFINITE, coordinate_hint: None, value: pivot });
                    }
                    inverse[i] = 1.0 / #sqrt;
                }
                for i in 0..#len {
                    for k in 0..i {
                        x[i] -= m[i][k] * x[k];
                    }
                    x[i] *= inverse[i];
                }
                for i in (0..#len).rev() {
                    for k in i + 1..#len {
                        x[i] -= m[k][i] * x[k];
                    }
                    x[i] *= inverse[i];
                }
                Ok(x)
            }
        });
    }
}
