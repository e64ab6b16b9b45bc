//! Every `linearize` of `models/` cross-checked against the numbers: the
//! first-order matrix A of δẋ = A δx that eom-mech's `linearize.rs` derives
//! by exact differentiation agrees, entry by entry, with the Jacobian of
//! the simulator's own right-hand side at the nominal state, taken by
//! finite differences; and the eigenvalues, the characteristic polynomial
//! and the verdict agree with that Jacobian's.
//!
//! # What the numeric side computes
//!
//! The state of the equations is (q, u): u the independent speeds (the
//! rates without speeds), u̇ the solved accelerations and q̇ the kinematic
//! equations (q̇ = u without speeds). The numeric side evaluates them with
//! [`NumericModel::accelerations`] and [`NumericModel::rates`], i.e. with
//! eom-tape's tapes of the solved form, never with a derivative the CAS
//! took: F(x) = (q̇ of the held coordinates, u̇) as a function of the held
//! coordinates and every speed, the other coordinates (cyclic) and t held.
//! The nominal state x₀ is read from `Linearization::nominal` with the
//! model's values (the nominal's conditions hold for them: the heavy top's
//! W is the root of its steady relation); the cyclic coordinates are set
//! to 0 with t = 0, and again to random values with a random t: both must
//! give the same Jacobian (and F's columns in the cyclic coordinates must
//! vanish), since the linearization claims they drop out. F(x₀) = 0 is
//! checked too: the nominal is a motion.
//!
//! # The finite differences and their error budget
//!
//! Each column is the eighth-order central difference
//! D(h) = Σₘ cₘ [F(x₀ + m h eⱼ) − F(x₀ − m h eⱼ)] / h, m = 1…4,
//! c = (4/5, −1/5, 4/105, −1/280). Its error is the truncation
//! −h⁸ F⁽⁹⁾(ξ)/630 plus the rounding 2 Σ|cₘ| ε_F / h ≈ 2.1 ε_F / h, ε_F the
//! tapes' rounding error in F (a few ulps of the largest term summed):
//!
//! - in the speeds F is a quadratic polynomial (M depends on q only, Kane's
//!   and Lagrange's equations are quadratic in the speeds), so the
//!   truncation vanishes and the best step is the largest: only rounding
//!   remains, ≈ 2.1 · 1e-16 · |F| / h with h ≈ max(1, |u₀|)/8;
//! - in the coordinates F is trigonometric and rational: with h ≈ 2⁻⁶ rad
//!   the truncation is ≈ 1e-17 · |F⁽⁹⁾| (of the order of |F'| for the unit
//!   frequencies of sines and cosines, far more near a zero of det M: the
//!   heavy top's Euler angles are singular at θ = 0, half a radian from
//!   θ₀, and h = 2⁻⁴ there is 4e-10 off), the rounding ≈ 3e-14 · |F|,
//!   more where the tapes cancel large terms (the heavy top's gyroscopic
//!   C s₃ W against m g l: 2e-12 absolute at h = 2⁻⁸);
//! - the stencil's points x₀ ± m h are rounded to the nearest double, an
//!   error in the offset of at most ½ ulp(x₀), i.e. about 2⁻⁵³ · 2ᵏ of |F'|
//!   for h = s · 2⁻ᵏ: below 1e-12 for the ladder's k ≤ 12 (exact when x₀
//!   is 0).
//!
//! So 1e-15 to 1e-13 of the matrix's scale is expected, four digits or
//! more under the tolerance. The estimate is not trusted: each column's
//! step is chosen on the ladder h = s · 2⁻ᵏ (s = max(1, |x₀ⱼ|),
//! k = 2…12) as the middle of the three successive steps whose
//! differences agree best, their spread (at least the value's last bit)
//! is the column's measured error, and the worst of them must be under
//! [`FD_BUDGET`] = 1e-11 of the scale, a hundredth of the tolerance: a
//! disagreement above 1e-9 cannot be the differences'. Measured (printed
//! per model): 2e-16 to 2e-14 of the scale, the heavy top's θ column the
//! worst; A and J then agree to 2e-17 … 6e-15. Complex steps or
//! double-double would need tapes over another number type (eom-tape
//! evaluates in f64 only) and are not needed.
//!
//! # What is compared
//!
//! - A evaluated with the model's values against the numeric Jacobian J:
//!   max |Aᵢⱼ − Jᵢⱼ| / max |Aᵢⱼ| ≤ 1e-9 ([`TOLERANCE`]);
//! - `eigenvalues_at` (A's eigenvalues, the `zero_roots` nearest zero left
//!   out) against J's eigenvalues with as many nearest zero left out, each
//!   matched to the nearest: |Δλ| ≤ 1e-9 of the spectrum's largest modulus;
//!   J's dropped roots must be near zero, and the verdict the same;
//! - the `polynomial` (det P(s)/det M₀, a computation of its own in
//!   `linearize.rs`, not A's) against J's characteristic polynomial, each
//!   coefficient (−1)ᵏ Eₖ(J) the sum of J's k×k principal minors, relative
//!   to the sum of those minors' Hadamard bounds (the size of the terms it
//!   sums): ≤ 1e-9;
//! - when the speeds are the rates, the second-order form: M⁻¹(−K, −C)
//!   against J's rows of the speeds, ≤ 1e-9 of the scale.
//!
//! And the comparison can fail: an entry of A changed by one part in 10⁷
//! (the largest, and a zero one), and each parameter of the equations
//! changed by one part in 10⁷ on the numeric side only, are caught.

use std::collections::HashMap;

use eom_cas::{rational_to_f64, Expr, Symbol};
use eom_mech::linearize::{LinearForm, Linearization, Verdict};
use eom_mech::{Model, Worked};
use eom_sim::{NumericModel, Settings, Solution};
use nalgebra::DMatrix;

mod common;
use common::{derive_file, linearized_model_files, models_dir};

/// The agreement asked for, relative to each quantity's scale.
const TOLERANCE: f64 = 1e-9;

/// The finite differences' measured error may be at most this, relative
/// to the matrix's scale, so that [`TOLERANCE`] measures the derivation.
const FD_BUDGET: f64 = 1e-11;

/// The eighth-order central difference's weights c₁…c₄.
const WEIGHTS: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];

/// The perturbation the failing tests make: one part in 10⁷, a hundred
/// times the tolerance.
const PERTURBATION: f64 = 1e-7;

/// Every model under `models/` with a `linearize`, as its path relative
/// to `models/` without `.eom` (`stability/sleeping_top`), sorted.
fn linearized_models() -> Vec<String> {
    let root = models_dir();
    linearized_model_files()
        .iter()
        .map(|p| {
            let relative = p.strip_prefix(&root).unwrap().with_extension("");
            relative.to_string_lossy().replace('\\', "/")
        })
        .collect()
}

fn derive(name: &str) -> Worked {
    derive_file(&models_dir().join(format!("{name}.eom")))
}

fn parts(w: &Worked) -> (&dyn Solution, &[Linearization]) {
    match w {
        Worked::Exam(d) => (d.as_ref(), &d.linearizations),
        Worked::System(d) => (d.as_ref(), &d.linearizations),
    }
}

/// The model's values, as `eigenvalues_at` takes them.
struct Values {
    parameters: HashMap<String, f64>,
    initial: HashMap<Symbol, f64>,
}

impl Values {
    fn of(model: &Model) -> Values {
        Values {
            parameters: model
                .values
                .iter()
                .map(|(p, v)| (p.clone(), rational_to_f64(v)))
                .collect(),
            initial: model
                .initial
                .iter()
                .map(|(s, v)| (s.clone(), rational_to_f64(v)))
                .collect(),
        }
    }

    /// An expression in the parameters and initial values.
    fn eval(&self, e: &Expr) -> f64 {
        e.eval(&|s| match s {
            Symbol::Param(p) => self.parameters.get(&**p).copied(),
            Symbol::Initial { name, order } => {
                self.initial.get(&Symbol::coord(name, *order)).copied()
            }
            _ => None,
        })
        .unwrap_or_else(|why| panic!("{e}: {why}"))
    }
}

/// Where the linearization's variables sit in the simulator's state.
struct Layout {
    /// The number of coordinates.
    n: usize,
    /// Each variable's index in the state (q, u).
    columns: Vec<usize>,
    /// Each held coordinate's index among the coordinates (the rows of F
    /// that are rates).
    held: Vec<usize>,
    /// The coordinates not held: cyclic.
    cyclic: Vec<usize>,
    /// The state's length.
    len: usize,
}

impl Layout {
    fn of(model: &Model, solution: &dyn Solution, lin: &Linearization) -> Layout {
        let coordinates = model.coordinate_symbols(0);
        let speeds = match &solution.solved().speeds {
            Some(s) => s.symbols(0),
            None => model.coordinate_symbols(1),
        };
        let n = coordinates.len();
        let held: Vec<usize> = lin
            .variables
            .iter()
            .filter_map(|v| coordinates.iter().position(|q| q == v))
            .collect();
        let columns = lin
            .variables
            .iter()
            .map(|v| {
                coordinates
                    .iter()
                    .position(|q| q == v)
                    .or_else(|| speeds.iter().position(|u| u == v).map(|k| n + k))
                    .unwrap_or_else(|| panic!("variable {v} is neither a coordinate nor a speed"))
            })
            .collect();
        assert_eq!(
            lin.variables.len(),
            held.len() + speeds.len(),
            "the variables are the held coordinates and every speed"
        );
        Layout {
            n,
            columns,
            cyclic: (0..n).filter(|i| !held.contains(i)).collect(),
            held,
            len: n + speeds.len(),
        }
    }
}

/// F(x) = (q̇ of the held coordinates, u̇) from the simulator's tapes.
fn rhs(numeric: &NumericModel, layout: &Layout, t: f64, x: &[f64]) -> Option<Vec<f64>> {
    let rates = numeric.rates(t, x).ok()?;
    let mut out: Vec<f64> = layout.held.iter().map(|&i| rates[i]).collect();
    out.extend(numeric.accelerations(t, x).ok()?);
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// One column of F's Jacobian, in state index `index`, with its measured
/// error (the spread of the three successive steps that agree best) and
/// the step.
struct Column {
    values: Vec<f64>,
    error: f64,
    step: f64,
}

fn central_difference(
    numeric: &NumericModel,
    layout: &Layout,
    t: f64,
    x: &[f64],
    index: usize,
    h: f64,
) -> Option<Vec<f64>> {
    let mut sum: Option<Vec<f64>> = None;
    for (m, c) in WEIGHTS.iter().enumerate() {
        let offset = (m + 1) as f64 * h;
        let mut plus = x.to_vec();
        plus[index] += offset;
        let mut minus = x.to_vec();
        minus[index] -= offset;
        let (fp, fm) = (
            rhs(numeric, layout, t, &plus)?,
            rhs(numeric, layout, t, &minus)?,
        );
        let s = sum.get_or_insert_with(|| vec![0.0; fp.len()]);
        for (k, v) in s.iter_mut().enumerate() {
            *v += c * (fp[k] - fm[k]);
        }
    }
    sum.map(|s| s.into_iter().map(|v| v / h).collect())
}

fn column(numeric: &NumericModel, layout: &Layout, t: f64, x: &[f64], index: usize) -> Column {
    let scale = x[index].abs().max(1.0);
    let steps: Vec<f64> = (2..=12).map(|k| scale * 0.5f64.powi(k)).collect();
    let differences: Vec<Option<Vec<f64>>> = steps
        .iter()
        .map(|&h| central_difference(numeric, layout, t, x, index, h))
        .collect();
    let spread = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    // Three successive steps, the middle one's value: its error is
    // bounded on both sides, so a pair that agrees by chance (rounding
    // noise is random) is not taken for accuracy.
    let mut best: Option<Column> = None;
    for k in 0..steps.len() - 2 {
        let (Some(a), Some(b), Some(c)) =
            (&differences[k], &differences[k + 1], &differences[k + 2])
        else {
            continue;
        };
        // Not below the value's own last bit: three equal differences
        // (an odd F about x₀ = 0 evaluates exactly symmetrically) are
        // accurate to rounding, not exact.
        let size = b.iter().fold(0.0, |s: f64, v| s.max(v.abs()));
        let error = spread(a, b).max(spread(b, c)).max(f64::EPSILON * size);
        if best.as_ref().is_none_or(|c| error < c.error) {
            best = Some(Column {
                values: b.clone(),
                error,
                step: steps[k + 1],
            });
        }
    }
    best.unwrap_or_else(|| panic!("no step of the ladder evaluates at state index {index}"))
}

/// The numeric Jacobian over `indices`, with each column's measured error.
struct Jacobian {
    matrix: DMatrix<f64>,
    errors: Vec<f64>,
    steps: Vec<f64>,
}

fn jacobian(
    numeric: &NumericModel,
    layout: &Layout,
    t: f64,
    x: &[f64],
    indices: &[usize],
) -> Jacobian {
    let columns: Vec<Column> = indices
        .iter()
        .map(|&i| column(numeric, layout, t, x, i))
        .collect();
    let rows = layout.held.len() + layout.len - layout.n;
    Jacobian {
        matrix: DMatrix::from_fn(rows, indices.len(), |i, j| columns[j].values[i]),
        errors: columns.iter().map(|c| c.error).collect(),
        steps: columns.iter().map(|c| c.step).collect(),
    }
}

/// A small deterministic generator (xorshift64*), seeded by the model's
/// name so each model gets its own random cyclic values.
struct Random(u64);

impl Random {
    fn seeded(name: &str) -> Random {
        let seed = name.bytes().fold(0x9E37_79B9_7F4A_7C15u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01B3)
        });
        Random(seed | 1)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }
}

/// The nominal state with the cyclic coordinates at `cyclic`.
fn nominal_state(
    lin: &Linearization,
    layout: &Layout,
    values: &Values,
    cyclic: &[f64],
) -> Vec<f64> {
    let mut x = vec![0.0; layout.len];
    for (&i, v) in layout.cyclic.iter().zip(cyclic) {
        x[i] = *v;
    }
    for (symbol, value) in &lin.nominal {
        let j = lin
            .variables
            .iter()
            .position(|v| v == symbol)
            .unwrap_or_else(|| panic!("the nominal's {symbol} is not a variable"));
        x[layout.columns[j]] = values.eval(value);
    }
    x
}

/// How one linearization compares with the numbers.
#[derive(Debug)]
struct Comparison {
    /// max |Aᵢⱼ − Jᵢⱼ| / max |Aᵢⱼ|, and where.
    matrix: f64,
    worst_entry: (usize, usize),
    /// The finite differences' measured error, relative to the same scale.
    finite_differences: f64,
    /// The eigenvalues' worst disagreement, relative to the largest
    /// modulus.
    eigenvalues: f64,
    /// The largest modulus of a root J drops as zero, relative.
    dropped: f64,
    /// Whether the verdicts agree.
    verdict: (Verdict, Verdict),
    /// The characteristic polynomial's worst coefficient, relative.
    polynomial: f64,
    /// M⁻¹ [−K, −C] of the second-order form against J's rows of the
    /// speeds, relative to the matrix's scale (`None` for a first-order
    /// form, which is A itself).
    form: Option<f64>,
    /// |F(x₀)| relative to the matrix's scale times the state's.
    residual: f64,
    /// Each column's step.
    steps: Vec<f64>,
    /// A and J, for the report.
    symbolic: DMatrix<f64>,
    numeric: DMatrix<f64>,
}

impl Comparison {
    fn agrees(&self) -> bool {
        self.matrix <= TOLERANCE
            && self.eigenvalues <= TOLERANCE
            && self.polynomial <= TOLERANCE
            && self.form.is_none_or(|e| e <= TOLERANCE)
            && self.verdict.0 == self.verdict.1
    }
}

fn evaluated(a: &[Vec<Expr>], values: &Values) -> DMatrix<f64> {
    DMatrix::from_fn(a.len(), a.len(), |i, j| values.eval(&a[i][j]))
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |s, v| s.max(v.abs()))
}

/// A root (re, im).
type Root = (f64, f64);

/// J's eigenvalues with the `zero_roots` nearest zero dropped, as
/// `eigenvalues_at` drops them; the dropped ones second.
fn eigenvalues(j: &DMatrix<f64>, zero_roots: usize) -> (Vec<Root>, Vec<Root>) {
    let mut roots: Vec<(f64, f64)> = j
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    roots.sort_by(|x, y| x.0.hypot(x.1).total_cmp(&y.0.hypot(y.1)));
    let kept = roots.split_off(zero_roots.min(roots.len()));
    (kept, roots)
}

/// The verdict as docs/language.md defines it: every root to the left
/// (stable), one to the right (unstable), else on the axis (marginal),
/// with the same rounding allowance as `eigenvalues_at`, 1e-9 of the
/// largest modulus (at least 1).
fn verdict_of(roots: &[(f64, f64)]) -> Verdict {
    let scale = roots.iter().map(|z| z.0.hypot(z.1)).fold(1.0, f64::max);
    let largest = roots.iter().map(|z| z.0).fold(f64::NEG_INFINITY, f64::max);
    if roots.is_empty() {
        Verdict::Marginal
    } else if largest > 1e-9 * scale {
        Verdict::Unstable
    } else if largest < -1e-9 * scale {
        Verdict::AsymptoticallyStable
    } else {
        Verdict::Marginal
    }
}

/// Each expected root matched to the nearest unmatched computed one: the
/// worst distance.
fn worst_match(expected: &[(f64, f64)], computed: &[(f64, f64)]) -> f64 {
    assert_eq!(expected.len(), computed.len(), "as many roots");
    let mut free: Vec<(f64, f64)> = computed.to_vec();
    let mut worst: f64 = 0.0;
    for e in expected {
        let (k, d) = free
            .iter()
            .map(|c| (c.0 - e.0).hypot(c.1 - e.1))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a root left");
        free.swap_remove(k);
        worst = worst.max(d);
    }
    worst
}

/// J's monic characteristic polynomial det(sI − J), constant first, each
/// coefficient with the size of the terms it sums: cₙ₋ₖ = (−1)ᵏ Eₖ(J),
/// Eₖ the sum of the k×k principal minors, each bounded by Hadamard's
/// product of its rows' norms.
fn characteristic_polynomial(j: &DMatrix<f64>) -> Vec<(f64, f64)> {
    let n = j.nrows();
    assert!(n <= 20, "2^n principal minors");
    let mut sums = vec![(0.0, 0.0); n + 1];
    sums[0] = (1.0, 1.0);
    for subset in 1u32..(1 << n) {
        let rows: Vec<usize> = (0..n).filter(|i| subset & (1 << i) != 0).collect();
        let k = rows.len();
        let minor = DMatrix::from_fn(k, k, |a, b| j[(rows[a], rows[b])]);
        let bound: f64 = (0..k).map(|a| minor.row(a).norm()).product();
        sums[k].0 += minor.determinant();
        sums[k].1 += bound;
    }
    (0..=n)
        .map(|c| {
            let k = n - c;
            ((-1f64).powi(k as i32) * sums[k].0, sums[k].1)
        })
        .collect()
}

/// M δq̈ + C δq̇ + K δq = 0 says δq̈ = M⁻¹ (−K δq − C δq̇): the rows of the
/// speeds of J, over the held coordinates (K's columns of the cyclic ones
/// must be zero) and the rates. The worst absolute difference; `None`
/// for a first-order form.
fn second_order_form(
    lin: &Linearization,
    values: &Values,
    layout: &Layout,
    j: &DMatrix<f64>,
) -> Option<f64> {
    let LinearForm::SecondOrder {
        mass,
        damping,
        stiffness,
    } = &lin.form
    else {
        return None;
    };
    let k = mass.len();
    let h = layout.held.len();
    let m = evaluated(mass, values);
    let rhs = DMatrix::from_fn(k, h + k, |r, c| {
        let e = if c < h {
            &stiffness[r][layout.held[c]]
        } else {
            &damping[r][c - h]
        };
        -values.eval(e)
    });
    for (r, row) in stiffness.iter().enumerate() {
        for &c in &layout.cyclic {
            assert!(
                row[c].is_zero(),
                "K[{r}][{c}] of a cyclic coordinate is {}",
                row[c]
            );
        }
    }
    let predicted = m.lu().solve(&rhs).expect("M is regular at the nominal");
    Some(max_abs(&(predicted - j.rows(h, k))))
}

fn compare(
    lin: &Linearization,
    values: &Values,
    numeric: &NumericModel,
    layout: &Layout,
    t: f64,
    x0: &[f64],
) -> Comparison {
    let a = evaluated(&lin.first_order, values);
    let fd = jacobian(numeric, layout, t, x0, &layout.columns);
    let (j, steps) = (fd.matrix, fd.steps);
    let scale = max_abs(&a).max(f64::MIN_POSITIVE);
    let mut matrix: f64 = 0.0;
    let mut worst_entry = (0, 0);
    for r in 0..a.nrows() {
        for c in 0..a.ncols() {
            let e = (a[(r, c)] - j[(r, c)]).abs() / scale;
            if e > matrix {
                matrix = e;
                worst_entry = (r, c);
            }
        }
    }
    let finite_differences = fd.errors.iter().fold(0.0, |s: f64, e| s.max(*e)) / scale;

    let (expected, verdict) = lin
        .eigenvalues_at(&values.parameters, &values.initial)
        .unwrap_or_else(|why| panic!("{}: {why}", lin.label));
    let (kept, dropped) = eigenvalues(&j, lin.zero_roots);
    let spectrum = expected
        .iter()
        .map(|z| z.0.hypot(z.1))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let eigen = if expected.len() == kept.len() {
        worst_match(&expected, &kept) / spectrum
    } else {
        f64::INFINITY
    };
    let dropped_size = dropped.iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max) / spectrum;

    let symbolic: Vec<f64> = lin.polynomial.iter().map(|c| values.eval(c)).collect();
    let computed = characteristic_polynomial(&j);
    let polynomial = if symbolic.len() == computed.len() {
        symbolic
            .iter()
            .zip(&computed)
            .map(|(s, (c, size))| (s - c).abs() / size.max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };

    let form = second_order_form(lin, values, layout, &j).map(|e| e / scale);

    let f0 = rhs(numeric, layout, t, x0).expect("F at the nominal");
    let state_scale = layout
        .columns
        .iter()
        .map(|&i| x0[i].abs())
        .fold(1.0, f64::max);
    let residual = f0.iter().fold(0.0, |s: f64, v| s.max(v.abs())) / (scale * state_scale);

    Comparison {
        matrix,
        worst_entry,
        finite_differences,
        eigenvalues: eigen,
        dropped: dropped_size,
        verdict: (verdict, verdict_of(&kept)),
        polynomial,
        form,
        residual,
        steps,
        symbolic: a,
        numeric: j,
    }
}

/// A linearization's subject: the simulator with the model's values, the
/// layout and the values.
struct Subject<'a> {
    name: &'a str,
    lin: &'a Linearization,
    numeric: NumericModel,
    layout: Layout,
    values: Values,
}

fn subjects<'a>(name: &'a str, w: &'a Worked) -> Vec<Subject<'a>> {
    let (solution, lins) = parts(w);
    assert!(
        !lins.is_empty(),
        "{name} has a linearize statement and no linearization"
    );
    lins.iter()
        .map(|lin| Subject {
            name,
            lin,
            numeric: NumericModel::new(solution, &Settings::default())
                .unwrap_or_else(|e| panic!("{name}: {e}")),
            layout: Layout::of(solution.model(), solution, lin),
            values: Values::of(solution.model()),
        })
        .collect()
}

fn describe(s: &Subject, c: &Comparison) -> String {
    let (r, k) = c.worst_entry;
    format!(
        "{} ({}): A against the finite differences' J: worst {:.1e} at A[{r}][{k}] ({} by {}): {:e} against {:e}; finite differences' error {:.1e}; eigenvalues {:.1e} (J's dropped roots {:.1e}), verdict {} against {}; polynomial {:.1e}; M, C, K {}; |F(x0)| {:.1e}\nA = {:.6e}J = {:.6e}",
        s.name,
        s.lin.label,
        c.matrix,
        s.lin.variables[r],
        s.lin.variables[k],
        c.symbolic[(r, k)],
        c.numeric[(r, k)],
        c.finite_differences,
        c.eigenvalues,
        c.dropped,
        c.verdict.0.word(),
        c.verdict.1.word(),
        c.polynomial,
        c.form
            .map_or("(first-order form)".to_string(), |e| format!("{e:.1e}")),
        c.residual,
        c.symbolic,
        c.numeric,
    )
}

/// Everything this file asserts of one model.
fn check_model(name: &str) {
    let w = derive(name);
    for s in subjects(name, &w) {
        let mut random = Random::seeded(name);
        let zeros = vec![0.0; s.layout.cyclic.len()];
        let drawn: Vec<f64> = s
            .layout
            .cyclic
            .iter()
            .map(|_| random.uniform(-3.0, 3.0))
            .collect();
        let t = random.uniform(0.0, 10.0);
        let mut jacobians = Vec::new();
        for (cyclic, time) in [(&zeros, 0.0), (&drawn, t)] {
            let x0 = nominal_state(s.lin, &s.layout, &s.values, cyclic);
            let c = compare(s.lin, &s.values, &s.numeric, &s.layout, time, &x0);
            let report = describe(&s, &c);
            eprintln!("{report}");
            assert!(
                c.finite_differences <= FD_BUDGET,
                "the finite differences cannot decide 1e-9 here: {report}"
            );
            assert!(c.matrix <= TOLERANCE, "A disagrees: {report}");
            assert!(c.eigenvalues <= TOLERANCE, "eigenvalues disagree: {report}");
            // A zero root of J is J's rounding of A's zero, amplified to
            // its square root when the zero is a Jordan block of two (a
            // cyclic coordinate's rate and what it drives): at worst
            // √FD_BUDGET of the spectrum.
            assert!(
                c.dropped <= FD_BUDGET.sqrt(),
                "a dropped root is not zero: {report}"
            );
            assert_eq!(c.verdict.0, c.verdict.1, "verdicts: {report}");
            assert!(c.polynomial <= TOLERANCE, "polynomial disagrees: {report}");
            assert!(
                c.form.is_none_or(|e| e <= TOLERANCE),
                "M, C, K disagree: {report}"
            );
            assert!(
                c.residual <= TOLERANCE,
                "the nominal is not a motion: {report}"
            );
            // The cyclic coordinates drop out: F does not depend on them.
            let cyclic_columns = jacobian(&s.numeric, &s.layout, time, &x0, &s.layout.cyclic);
            let scale = max_abs(&c.symbolic);
            let in_cyclic = max_abs(&cyclic_columns.matrix) / scale;
            eprintln!(
                "  cyclic coordinates at {cyclic:?}, t = {time}: |dF/dq_cyclic| {in_cyclic:.1e}; steps {:?}",
                c.steps
            );
            assert!(
                in_cyclic <= TOLERANCE,
                "F depends on a cyclic coordinate: {report}"
            );
            jacobians.push(c.numeric);
        }
        let between = max_abs(&(&jacobians[0] - &jacobians[1])) / max_abs(&jacobians[0]);
        eprintln!("  J with the cyclic coordinates at 0 and at random values: {between:.1e}");
        assert!(
            between <= TOLERANCE,
            "{name}: the Jacobian depends on the cyclic coordinates' values ({between:e})"
        );
    }
}

/// One test per model of `models/stability/` that was there when this
/// was written; `unlisted_models_agree` covers any model under `models/`
/// with a `linearize` added since.
macro_rules! linearization_truth {
    ($($model:ident),* $(,)?) => {
        const LISTED: &[&str] = &[$(concat!("stability/", stringify!($model))),*];
        $(
            #[test]
            fn $model() {
                check_model(concat!("stability/", stringify!($model)));
            }
        )*
    };
}

linearization_truth!(
    double_pendulum,
    heavy_top_precession,
    platform_pendulum,
    rolling_disc_upright,
    sleeping_top,
);

#[test]
fn unlisted_models_agree() {
    let present = linearized_models();
    for name in LISTED {
        assert!(
            present.iter().any(|p| p == name),
            "`{name}` is listed but models/{name}.eom is gone or has no linearize"
        );
    }
    for name in present.iter().filter(|p| !LISTED.contains(&p.as_str())) {
        check_model(name);
    }
}

/// The nominal state with the cyclic coordinates at 0, t = 0.
fn plain_state(s: &Subject) -> Vec<f64> {
    nominal_state(
        s.lin,
        &s.layout,
        &s.values,
        &vec![0.0; s.layout.cyclic.len()],
    )
}

/// An entry of A one part in 10⁷ off (the largest, then a zero one, by
/// 10⁻⁷ of the largest) is caught by the matrix comparison, and the
/// largest also by the eigenvalues'.
#[test]
fn a_perturbed_matrix_entry_is_caught() {
    for name in linearized_models() {
        let w = derive(&name);
        for s in subjects(&name, &w) {
            let x0 = plain_state(&s);
            let a = evaluated(&s.lin.first_order, &s.values);
            let scale = max_abs(&a);
            let (largest, _) = a
                .iter()
                .enumerate()
                .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
                .unwrap();
            let n = a.nrows();
            // nalgebra is column-major.
            let (r, c) = (largest % n, largest / n);
            let mut changed = s.lin.clone();
            let factor = Expr::frac(10_000_001, 10_000_000);
            changed.first_order[r][c] = changed.first_order[r][c].mul(&factor);
            let caught = compare(&changed, &s.values, &s.numeric, &s.layout, 0.0, &x0);
            eprintln!(
                "{name}: A[{r}][{c}] x (1 + 1e-7): matrix {:.1e}, eigenvalues {:.1e}",
                caught.matrix, caught.eigenvalues
            );
            assert!(caught.matrix > TOLERANCE, "{}", describe(&s, &caught));
            assert!(caught.eigenvalues > TOLERANCE, "{}", describe(&s, &caught));
            assert!(!caught.agrees());

            if let Some(zero) = a.iter().position(|v| *v == 0.0) {
                let (r, c) = (zero % n, zero / n);
                let mut changed = s.lin.clone();
                // 1e-7 of the scale, as a fraction over 10⁹.
                let numerator = (scale * 100.0).ceil() as i64;
                changed.first_order[r][c] =
                    changed.first_order[r][c].add(&Expr::frac(numerator, 1_000_000_000));
                let caught = compare(&changed, &s.values, &s.numeric, &s.layout, 0.0, &x0);
                eprintln!(
                    "{name}: A[{r}][{c}] = 0 + 1e-7 of the scale: matrix {:.1e}",
                    caught.matrix
                );
                assert!(caught.matrix > TOLERANCE, "{}", describe(&s, &caught));
            }
        }
    }
}

/// Each parameter of the equations, changed by one part in 10⁷ on the
/// numeric side only, is caught wherever it changes A by more than ten
/// times the tolerance; and some parameter is caught for every model.
/// Parameters the equations do not mention are skipped: those of the
/// nominal alone (the heavy top's W and s3) and those that cancelled (the
/// rolling disc's mass).
#[test]
fn a_parameter_changed_on_the_numeric_side_is_caught() {
    for name in linearized_models() {
        let w = derive(&name);
        let (solution, _) = parts(&w);
        for s in subjects(&name, &w) {
            let x0 = plain_state(&s);
            let a = evaluated(&s.lin.first_order, &s.values);
            let scale = max_abs(&a);
            let mut caught_any = false;
            let solved = solution.solved();
            let equations: Vec<&Expr> = solved
                .accelerations()
                .into_iter()
                .flatten()
                .chain(solved.mass_matrix.iter().flatten())
                .chain(&solved.forcing)
                .chain(solved.speeds.iter().flat_map(|sp| &sp.rates))
                .collect();
            for p in &solution.model().parameters {
                // A parameter of the nominal alone (the heavy top's W) is
                // not the simulator's: changing it there changes nothing.
                let symbol = Symbol::param(&p.name);
                if !equations.iter().any(|e| e.mentions(&symbol)) {
                    continue;
                }
                let value = s.values.parameters[&p.name];
                let changed = value * (1.0 + PERTURBATION);
                // What the change does to the truth: A with the changed
                // value (the nominal state kept).
                let mut shifted = Values::of(solution.model());
                shifted.parameters.insert(p.name.clone(), changed);
                let moves = max_abs(&(evaluated(&s.lin.first_order, &shifted) - &a)) / scale;
                let settings = Settings {
                    parameters: vec![(p.name.clone(), changed)],
                    initial: Vec::new(),
                };
                let numeric = NumericModel::new(solution, &settings).unwrap();
                let c = compare(s.lin, &s.values, &numeric, &s.layout, 0.0, &x0);
                eprintln!(
                    "{name}: {} x (1 + 1e-7) in the simulator only: A moves by {moves:.1e}, the comparison by {:.1e}",
                    p.name, c.matrix
                );
                if moves > 10.0 * TOLERANCE {
                    assert!(
                        c.matrix > TOLERANCE,
                        "{} changed and not caught: {}",
                        p.name,
                        describe(&s, &c)
                    );
                    caught_any = true;
                }
            }
            assert!(caught_any, "{name}: no parameter change was caught");
        }
    }
}

/// The simulator's own linearization ([`NumericModel::perturbation`], what
/// `eom stability` uses when the dependent speeds are kept implicit: the
/// Jacobian of the integrated equations, the dependent coordinates and
/// speeds solved at each perturbed state) gives the derived linearization's
/// eigenvalues, for every `linearize` of `models/` at the model's values:
/// the roots away from zero agree to 1e-7 of the largest, and the verdicts
/// agree.
#[test]
fn the_numeric_linearization_gives_the_derived_eigenvalues() {
    let mut compared = 0;
    for name in linearized_models() {
        let w = derive(&name);
        let (solution, linearizations) = parts(&w);
        let Ok(mut numeric) = NumericModel::new(solution, &Settings::default()) else {
            continue;
        };
        numeric.set_parameters(&HashMap::new());
        for (k, l) in linearizations.iter().enumerate() {
            let Some((expected, verdict)) = &l.eigenvalues else {
                continue;
            };
            let nominal = &w.model().linearizations[k];
            let perturbation = numeric
                .perturbation(nominal)
                .unwrap_or_else(|why| panic!("{name}, `{}`: {why}", nominal.label));
            let (roots, numeric_verdict) =
                eom_mech::linearize::spectrum(perturbation.first_order, 0).unwrap();
            let scale = expected
                .iter()
                .chain(&roots)
                .map(|z| z.0.hypot(z.1))
                .fold(1.0, f64::max);
            let away_from_zero = |rs: &[(f64, f64)]| -> Vec<(f64, f64)> {
                rs.iter()
                    .copied()
                    .filter(|z| z.0.hypot(z.1) > 1e-6 * scale)
                    .collect()
            };
            let worst = worst_match(&away_from_zero(expected), &away_from_zero(&roots));
            eprintln!(
                "{name}, `{}`: {} roots, worst {:.1e} of {scale:.3e}",
                nominal.label,
                roots.len(),
                worst / scale
            );
            assert!(
                worst <= 1e-7 * scale,
                "{name}, `{}`: derived {expected:?}, numeric {roots:?}",
                nominal.label
            );
            assert_eq!(
                numeric_verdict.word(),
                verdict.word(),
                "{name}, `{}`",
                nominal.label
            );
            compared += 1;
        }
    }
    assert!(compared >= 5, "only {compared} linearizations with values");
}
