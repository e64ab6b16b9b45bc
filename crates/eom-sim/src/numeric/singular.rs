//! Singular mass matrices: where det M vanishes at a state (the factors
//! of det M in the coordinates, checked against Hadamard's bound) and
//! whether the parameter values make it vanish whatever the state (the
//! factors made of parameters only). A run asks at its start, and at each
//! sample when M depends on time explicitly.

use eom_cas::{rational_to_f64, Atom, Expr, Factored, Poly, Symbol};

use nalgebra::DMatrix;

use super::{NumericModel, Singular, SINGULAR_RATIO};

/// The Hadamard ratio is decided against [`SINGULAR_RATIO`] only where the
/// factors of det M in the coordinates leave at least this share of it
/// (∏ (|f|/size)^k): its rounding error, about 1e-16, divided by the share,
/// then stays well below the threshold.
const TRUSTWORTHY_SHARE: f64 = 1e-3;

/// A factor of det M that mentions no coordinate vanishes at the
/// parameter values when it is this small against the sum of its terms'
/// sizes (sines and cosines counted as 1).
const VANISHING_FACTOR: f64 = 1e-10;

impl NumericModel {
    /// |det M| over the product of the norms of M's rows at `state`, in
    /// [0, 1] (Hadamard's inequality): M from the program's `mass_matrix`
    /// tape, its determinant by elimination with partial pivoting on the
    /// rows scaled to unit norm. NaN when M is not finite.
    pub fn hadamard_ratio(&self, t: f64, state: &[f64]) -> f64 {
        // M has a row per speed.
        let n = self.speed_count();
        let Ok(entries) = self.run(&self.program.mass_matrix, t, state) else {
            return f64::NAN;
        };
        if n == 0 || entries.len() != n * n || !entries.iter().all(|x| x.is_finite()) {
            return f64::NAN;
        }
        // Rows scaled to unit norm, so that |det| is the Hadamard ratio;
        // nalgebra's LU (partial pivoting) does the elimination.
        let mut m = DMatrix::from_row_slice(n, n, &entries);
        for mut row in m.row_iter_mut() {
            let norm = row.norm();
            if norm == 0.0 {
                return 0.0;
            }
            row /= norm;
        }
        m.determinant().abs()
    }

    /// Whether the mass matrix is singular at `state`: its determinant is
    /// negligible against the product of its rows' norms
    /// ([`SINGULAR_RATIO`]).
    pub fn singular(&self, t: f64, state: &[f64]) -> Option<Singular> {
        let ratio = self.hadamard_ratio(t, state);
        if ratio > SINGULAR_RATIO {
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

    /// Whether the mass matrix depends on time explicitly (then whether the
    /// parameter values make it singular can change during a run).
    pub fn mass_matrix_depends_on_time(&self) -> bool {
        self.mass_matrix_in_time
    }

    /// Whether the parameter values make the mass matrix singular whatever
    /// the state: a factor of det M made of parameters only vanishes
    /// (`C = 0`, `sin(beta) = 0`), or det M is negligible
    /// ([`SINGULAR_RATIO`]) once the share of its factors in the
    /// coordinates is taken out.
    ///
    /// Those factors are left to the tapes, which divide by them exactly
    /// and guard them: near θ = 0 the heavy top's M is ill-conditioned, yet
    /// its accelerations are still accurate. Near such a factor's zero the
    /// computed M is not accurate enough to tell (sin²θ is evaluated as
    /// 1 − cos²θ), so the test is made at `state` when its coordinate
    /// factors leave it trustworthy, else at fixed generic values of the
    /// coordinates: a singularity of the parameter values holds at every
    /// state.
    pub fn singular_for_values(&self, t: f64, state: &[f64]) -> Option<Singular> {
        let vanishing: Vec<String> = self
            .parameter_factors
            .iter()
            .filter(|(_, size)| *size <= VANISHING_FACTOR)
            .map(|(factor, _)| format!("{factor} = 0"))
            .collect();
        if !vanishing.is_empty() {
            return Some(Singular {
                reason: format!("det M = 0 ({})", vanishing.join(", ")),
            });
        }
        let n = self.dimension();
        // Angles at least 0.37 from every multiple of π/2.
        const GENERIC: [f64; 6] = [0.7, 2.3, 0.4, 1.2, 2.6, 0.9];
        let generic = |p: usize| {
            let mut probe = state.to_vec();
            for (i, q) in probe.iter_mut().take(n).enumerate() {
                *q = GENERIC[(i + 3 * p) % GENERIC.len()];
            }
            probe
        };
        let probes = std::iter::once(state.to_vec()).chain((1..=2).map(generic));
        let mut found = None;
        for probe in probes {
            let ratio = self.hadamard_ratio(t, &probe);
            if ratio > SINGULAR_RATIO {
                // Regular at one state: not singular for the values.
                return None;
            }
            if ratio.is_nan() {
                continue;
            }
            let share: f64 = self
                .state_factors
                .iter()
                .map(|(factor, k)| {
                    self.relative_size(&Expr::from_poly(factor.clone()), t, &probe)
                        .powi(*k)
                })
                .product();
            if share.is_nan() || share < TRUSTWORTHY_SHARE {
                continue;
            }
            if ratio / share > SINGULAR_RATIO {
                return None;
            }
            found = Some(ratio);
            break;
        }
        let ratio = found?;
        let small: Vec<String> = self
            .parameter_factors
            .iter()
            .filter(|(_, size)| *size < 1e-4)
            .map(|(factor, _)| format!("{factor} ≈ 0"))
            .collect();
        let reason = match (ratio == 0.0, small.is_empty()) {
            (true, true) => "det M = 0".to_string(),
            (true, false) => format!("det M = 0 ({})", small.join(", ")),
            (false, true) => format!(
                "det M = 0 to rounding (|det M| is {ratio:.1e} of the product of its rows' norms)"
            ),
            (false, false) => format!(
                "det M = 0 to rounding ({}: |det M| is {ratio:.1e} of the product of its rows' norms)",
                small.join(", ")
            ),
        };
        Some(Singular { reason })
    }

    /// |f| against the sum of the sizes of f's terms (each sine and cosine
    /// counted as 1, so the ratio is at most 1): how nearly f vanishes,
    /// whatever its unit.
    pub(super) fn relative_size(&self, f: &Expr, t: f64, state: &[f64]) -> f64 {
        let value = self.evaluate(f, t, state).abs();
        let mut scale = 0.0;
        for term in f.numerator().terms() {
            let mut size = rational_to_f64(&term.coef).abs();
            for (atom, e) in term.mono.factors() {
                size *= match atom {
                    Atom::Sin(_) | Atom::Cos(_) => 1.0,
                    other => self
                        .evaluate(&Expr::from_poly(Poly::atom(other.clone())), t, state)
                        .abs()
                        .powi(*e),
                };
            }
            scale += size;
        }
        if scale == 0.0 {
            0.0
        } else {
            value / scale
        }
    }
}

/// Factors of det M in the coordinates, with their multiplicities.
pub(super) type StateFactors = Vec<(Poly, i32)>;

/// The factors of det M (as the derivation factored it) with a positive
/// multiplicity: those made of parameters only (as expressions, and as the
/// model writes them), and those in the coordinates (with their
/// multiplicities).
pub(super) fn determinant_factors(factored: &Factored) -> (Vec<(Expr, String)>, StateFactors) {
    let in_state = |e: &Expr| {
        e.symbols()
            .iter()
            .any(|s| matches!(s, Symbol::Coord { .. } | Symbol::Time))
    };
    let mut parameters = Vec::new();
    let mut state = Vec::new();
    let atoms = factored
        .monomial
        .factors()
        .iter()
        .map(|(a, k)| (Poly::atom(a.clone()), *k));
    for (p, k) in atoms.chain(factored.factors.iter().cloned()) {
        if k <= 0 {
            continue;
        }
        let e = Expr::from_poly(p.clone());
        if in_state(&e) {
            state.push((p, k));
        } else {
            let label = eom_cas::present::plain(&e).to_string();
            parameters.push((e, label));
        }
    }
    (parameters, state)
}

pub(super) fn describe(s: &eom_mech::solved::Singularity) -> String {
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
