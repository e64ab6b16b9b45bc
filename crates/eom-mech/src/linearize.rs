//! Linearization about a nominal motion, a pass over the solved form
//! M(q)·u̇ = f(q, u, t) and the kinematic equations q̇ = R(q, u):
//!
//! 1. the nominal: the coordinates held at their values, the speeds (or
//!    rates) held at constant values, every other independent speed zero;
//!    every coordinate left out must be cyclic (M, f and R do not depend
//!    on it, decided by exact zero tests of the partial derivatives);
//! 2. whether it is a motion: the held coordinates' rates vanish, and
//!    f = 0 there (u̇ = 0); an equation that fails only through the
//!    nominal's own constants (a precession rate, `theta_0`) is the
//!    condition under which the analysis holds, one that fails otherwise
//!    is an error ([`LinearizeError::NotAMotion`]);
//! 3. the perturbation: δq of the held coordinates and δu of every speed,
//!    M₀ δu̇ = F_q δq + F_u δu and δq̇ = R_q δq + R_u δu; when the speeds
//!    are the rates and nothing is constrained, this is
//!    M δq̈ + C δq̇ + K δq = 0 with C = −F_u, K = −F_q;
//! 4. the characteristic polynomial det P(s) / det M₀, where
//!    P(s) = [[sI − R_q, −R_u], [−F_q, s M₀ − F_u]] (monic), its zero
//!    roots (neighbouring steady motions, left out of the verdict), and
//!    the stability conditions of the rest in closed form: Routh–Hurwitz
//!    up to degree four, or, for an even polynomial, every root in s²
//!    real and negative;
//! 5. for an even polynomial (a conservative gyroscopic system), the
//!    exact frequencies and the leading term of each root as a rate grows
//!    without bound (`frequencies.rs`: the fast top's nutation
//!    ω ≈ C ω₃ / A);
//! 6. with numbers for every parameter, the eigenvalues of the first-order
//!    matrix A (nalgebra) and the verdict.

use std::collections::HashMap;

use eom_cas::{determinant, solve_linear, Expr, Symbol};
use thiserror::Error;

use crate::model::{Model, NominalMotion};
use crate::solved::SolvedForm;

mod frequencies;
pub use frequencies::Limit;

/// Why a nominal motion cannot be linearized about.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum LinearizeError {
    /// A coordinate left out of the nominal that the equations depend on.
    #[error("`{0}` is not held by the nominal motion, and the equations depend on it (it is not cyclic): give its value")]
    NotCyclic(String),
    /// An equation the nominal does not satisfy, whatever its constants.
    #[error("the nominal motion is not a motion: {0}")]
    NotAMotion(String),
    /// A nominal value that is not constant.
    #[error("the nominal value of `{0}` is not constant")]
    NotConstant(String),
    /// Equations with explicit time, or a mass matrix singular at the
    /// nominal.
    #[error("{0}")]
    Unsupported(String),
}

/// The linear equations of the perturbation.
#[derive(Clone, Debug)]
pub enum LinearForm {
    /// M δq̈ + C δq̇ + K δq = 0 over every coordinate (the columns of K of
    /// the cyclic ones are zero: only their rates are perturbed).
    SecondOrder {
        /// M.
        mass: Vec<Vec<Expr>>,
        /// C (gyroscopic and damping terms).
        damping: Vec<Vec<Expr>>,
        /// K.
        stiffness: Vec<Vec<Expr>>,
    },
    /// δẋ = A δx, x the held coordinates then the speeds.
    FirstOrder(Vec<Vec<Expr>>),
}

/// A stability condition: `expression > 0`.
#[derive(Clone, Debug)]
pub struct Condition {
    /// What must be positive, with its factors that cannot be negative
    /// dropped.
    pub positive: Expr,
    /// What it says ("every coefficient positive", ...).
    pub why: &'static str,
}

/// What the eigenvalues say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every root in the open left half-plane.
    AsymptoticallyStable,
    /// Roots on the imaginary axis, none to the right.
    Marginal,
    /// A root to the right.
    Unstable,
}

impl Verdict {
    /// `stable`, `marginal`, `unstable` (the stability table's words).
    pub fn word(self) -> &'static str {
        match self {
            Verdict::AsymptoticallyStable => "stable",
            Verdict::Marginal => "marginal",
            Verdict::Unstable => "unstable",
        }
    }
}

/// One `linearize` statement's analysis.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// The statement as written.
    pub label: String,
    /// Each coordinate and speed with its nominal value (held coordinates,
    /// then every independent speed).
    pub nominal: Vec<(Symbol, Expr)>,
    /// Equations that hold only under a relation of the nominal's
    /// constants: each `expression = 0`.
    pub conditions: Vec<Expr>,
    /// The cyclic coordinates (left out of the perturbation).
    pub cyclic: Vec<Symbol>,
    /// The perturbation variables: the held coordinates, then the speeds.
    pub variables: Vec<Symbol>,
    /// The linear equations.
    pub form: LinearForm,
    /// The first-order matrix A over [`Linearization::variables`].
    pub first_order: Vec<Vec<Expr>>,
    /// The characteristic polynomial's coefficients, constant term first
    /// (monic).
    pub polynomial: Vec<Expr>,
    /// The symbol of the polynomial's variable.
    pub variable: Symbol,
    /// How many of its roots are zero (neighbouring steady motions).
    pub zero_roots: usize,
    /// The conditions for the other roots, each `> 0`; `None` when the
    /// degree allows no closed form.
    pub stability: Option<Vec<Condition>>,
    /// Whether the reduced polynomial is even (a conservative gyroscopic
    /// system): its stability is then marginal at best.
    pub even: bool,
    /// For an even polynomial of degree two or four (zero roots aside),
    /// ω² of each root in s² (s = ±iω), exactly, in increasing order when
    /// they are real.
    pub frequencies: Vec<Expr>,
    /// For an even polynomial, the leading term of roots in s² as a rate
    /// grows without bound, each verified exactly (`frequencies.rs` says
    /// which rates and when a limit is stated).
    pub limits: Vec<Limit>,
    /// With the model's values: the eigenvalues (re, im), sorted, the zero
    /// roots left out, and the verdict.
    pub eigenvalues: Option<(Vec<(f64, f64)>, Verdict)>,
}

/// Linearizes about every nominal motion of the model.
pub fn linearize_all(
    model: &Model,
    solved: &SolvedForm,
) -> Result<Vec<Linearization>, crate::DeriveError> {
    // Kept implicit, the dependent speeds have no closed form to perturb:
    // the simulator linearizes such a system numerically (`eom stability`).
    if solved.constraint.is_some() {
        return Ok(Vec::new());
    }
    model
        .linearizations
        .iter()
        .enumerate()
        .map(|(index, n)| {
            linearize(model, solved, n)
                .map_err(|error| crate::DeriveError::Linearize { index, error })
        })
        .collect()
}

/// Linearizes about one nominal motion.
pub fn linearize(
    model: &Model,
    solved: &SolvedForm,
    nominal: &NominalMotion,
) -> Result<Linearization, LinearizeError> {
    let system = Kinematic::of(model, solved);
    let state = Nominal::new(model, &system, nominal)?;
    let cyclic = cyclic_coordinates(model, solved, &system, &state)?;
    let conditions = conditions(model, solved, &system, &state, nominal)?;
    let held: Vec<Symbol> = state.held.iter().map(|(q, _)| q.clone()).collect();
    let at = |e: &Expr| state.at(e);
    let derivative = |e: &Expr, x: &Symbol| at(&e.partial(x));
    let mass: Vec<Vec<Expr>> = solved
        .mass_matrix
        .iter()
        .map(|r| r.iter().map(at).collect())
        .collect();
    let f_q: Vec<Vec<Expr>> = solved
        .forcing
        .iter()
        .map(|f| held.iter().map(|q| derivative(f, q)).collect())
        .collect();
    let f_u: Vec<Vec<Expr>> = solved
        .forcing
        .iter()
        .map(|f| system.speeds.iter().map(|u| derivative(f, u)).collect())
        .collect();
    let held_rates: Vec<&Expr> = held.iter().map(|q| system.rate_of(model, q)).collect();
    let r_q: Vec<Vec<Expr>> = held_rates
        .iter()
        .map(|r| held.iter().map(|q| derivative(r, q)).collect())
        .collect();
    let r_u: Vec<Vec<Expr>> = held_rates
        .iter()
        .map(|r| system.speeds.iter().map(|u| derivative(r, u)).collect())
        .collect();
    let det_mass = determinant(&mass);
    if det_mass.is_zero() {
        return Err(LinearizeError::Unsupported(
            "the mass matrix is singular at the nominal motion".to_string(),
        ));
    }
    let s = polynomial_variable(model);
    let polynomial = characteristic_polynomial(&s, &mass, &f_q, &f_u, &r_q, &r_u, &det_mass)?;
    let first_order = first_order_matrix(&mass, &f_q, &f_u, &r_q, &r_u)?;
    let zero_roots = polynomial.iter().take_while(|c| c.is_zero()).count();
    let reduced = &polynomial[zero_roots..];
    let even = reduced.iter().skip(1).step_by(2).all(Expr::is_zero);
    let positive_atom =
        |a: &eom_cas::Atom| matches!(a, eom_cas::Atom::Symbol(s) if model.is_positive_parameter(s));
    let stability = stability_conditions(reduced, even, &positive_atom);
    let form = if model.speeds.is_none() {
        second_order_form(model, &held, &mass, &f_q, &f_u)
    } else {
        LinearForm::FirstOrder(first_order.clone())
    };
    let mut nominal_values = state.held.clone();
    nominal_values.extend(
        system
            .speeds
            .iter()
            .cloned()
            .zip(state.speeds.iter().cloned()),
    );
    let (frequencies, limits) = if even {
        let rates = frequencies::growing_parameters(model, &nominal_values);
        (
            frequencies::exact_frequencies(reduced),
            frequencies::limits(reduced, &rates, &positive_atom),
        )
    } else {
        (Vec::new(), Vec::new())
    };
    let mut out = Linearization {
        label: nominal.label.clone(),
        nominal: nominal_values,
        conditions,
        cyclic,
        variables: held
            .into_iter()
            .chain(system.speeds.iter().cloned())
            .collect(),
        form,
        first_order,
        polynomial,
        variable: s,
        zero_roots,
        stability,
        even,
        frequencies,
        limits,
        eigenvalues: None,
    };
    let values: HashMap<String, f64> = model
        .values
        .iter()
        .map(|(p, v)| (p.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    let initial: HashMap<Symbol, f64> = model
        .initial
        .iter()
        .map(|(s, v)| (s.clone(), eom_cas::rational_to_f64(v)))
        .collect();
    out.eigenvalues = out.eigenvalues_at(&values, &initial).ok();
    Ok(out)
}

/// The speeds and the kinematic equations q̇ = R(q, u).
struct Kinematic {
    speeds: Vec<Symbol>,
    rates: Vec<Expr>,
}

impl Kinematic {
    fn of(model: &Model, solved: &SolvedForm) -> Kinematic {
        match &solved.speeds {
            Some(speeds) => Kinematic {
                speeds: speeds.symbols(0),
                rates: speeds.rates.clone(),
            },
            None => Kinematic {
                speeds: model.coordinate_symbols(1),
                rates: model
                    .coordinate_symbols(1)
                    .into_iter()
                    .map(Expr::symbol)
                    .collect(),
            },
        }
    }

    fn rate_of(&self, model: &Model, q: &Symbol) -> &Expr {
        let j = model
            .coordinate_symbols(0)
            .iter()
            .position(|c| c == q)
            .expect("a held coordinate is a coordinate");
        &self.rates[j]
    }
}

/// The nominal state: held coordinates and every speed's value.
struct Nominal {
    held: Vec<(Symbol, Expr)>,
    speeds: Vec<Expr>,
    symbols: Vec<Symbol>,
}

impl Nominal {
    fn new(
        model: &Model,
        system: &Kinematic,
        n: &NominalMotion,
    ) -> Result<Nominal, LinearizeError> {
        for (target, value) in &n.held {
            if !value.is_constant() {
                return Err(LinearizeError::NotConstant(target.to_string()));
            }
        }
        let coordinates = model.coordinate_symbols(0);
        let held: Vec<(Symbol, Expr)> = coordinates
            .iter()
            .filter_map(|q| n.held.iter().find(|(t, _)| t == q).cloned())
            .collect();
        let given_rate = |u: &Symbol| n.held.iter().find(|(t, _)| t == u).map(|(_, v)| v.clone());
        // Chosen speeds held by their own names, or through the rates they
        // are defined by (u = W q̇ + b at the nominal).
        let speeds = match &model.speeds {
            Some(sp) if sp.chosen => sp
                .symbols(0)
                .iter()
                .map(|u| {
                    given_rate(u).unwrap_or_else(|| {
                        let d = sp
                            .definitions
                            .iter()
                            .find(|d| d.symbol(0) == *u)
                            .expect("a speed has a definition");
                        let rates = model.coordinate_symbols(1);
                        let value = d.definition.substitute(&|s| {
                            if rates.contains(s) {
                                Some(given_rate(s).unwrap_or_else(Expr::zero))
                            } else {
                                held.iter().find(|(q, _)| q == s).map(|(_, v)| v.clone())
                            }
                        });
                        value.unwrap_or_else(|_| Expr::zero())
                    })
                })
                .collect(),
            _ => system
                .speeds
                .iter()
                .map(|u| given_rate(u).unwrap_or_else(Expr::zero))
                .collect(),
        };
        Ok(Nominal {
            held,
            speeds,
            symbols: system.speeds.clone(),
        })
    }

    /// `e` at the nominal: held coordinates and speeds replaced, their
    /// rates zero.
    fn at(&self, e: &Expr) -> Expr {
        e.substitute(&|s| {
            if let Some((_, v)) = self.held.iter().find(|(q, _)| q == s) {
                return Some(v.clone());
            }
            if let Some(i) = self.symbols.iter().position(|u| u == s) {
                return Some(self.speeds[i].clone());
            }
            let is_rate_of_speed = self
                .symbols
                .iter()
                .any(|u| u.derivative().as_ref() == Some(s));
            is_rate_of_speed.then(Expr::zero)
        })
        .unwrap_or_else(|_| e.clone())
    }
}

/// Every coordinate not held, each checked to be cyclic.
fn cyclic_coordinates(
    model: &Model,
    solved: &SolvedForm,
    system: &Kinematic,
    state: &Nominal,
) -> Result<Vec<Symbol>, LinearizeError> {
    let mut out = Vec::new();
    for q in model.coordinate_symbols(0) {
        if state.held.iter().any(|(h, _)| *h == q) {
            continue;
        }
        // The reduced equations and the held coordinates' rates: a heading
        // in the rates of x and y (themselves cyclic) does not count.
        let held_rates = state.held.iter().map(|(h, _)| system.rate_of(model, h));
        let depends = solved
            .mass_matrix
            .iter()
            .flatten()
            .chain(&solved.forcing)
            .chain(held_rates)
            .any(|e| !e.partial(&q).is_zero());
        if depends {
            return Err(LinearizeError::NotCyclic(q.to_string()));
        }
        out.push(q);
    }
    Ok(out)
}

/// The held coordinates' rates must vanish at the nominal, and f = 0
/// there; an equation that fails only through the nominal's constants is
/// a condition.
fn conditions(
    model: &Model,
    solved: &SolvedForm,
    system: &Kinematic,
    state: &Nominal,
    nominal: &NominalMotion,
) -> Result<Vec<Expr>, LinearizeError> {
    for (q, _) in &state.held {
        let rate = state.at(system.rate_of(model, q));
        if !rate.is_zero() {
            return Err(LinearizeError::NotAMotion(format!(
                "the held coordinate {q} moves: its rate is {rate} at the nominal"
            )));
        }
    }
    let constants: Vec<Symbol> = nominal.held.iter().flat_map(|(_, v)| v.symbols()).collect();
    let mut out = Vec::new();
    for (k, f) in solved.forcing.iter().enumerate() {
        let residual = state.at(f);
        if residual.is_zero() {
            continue;
        }
        if !residual.symbols().iter().any(|s| constants.contains(s)) {
            return Err(LinearizeError::NotAMotion(format!(
                "equation {} fails by {residual}",
                k + 1
            )));
        }
        out.push(residual);
    }
    Ok(out)
}

fn polynomial_variable(model: &Model) -> Symbol {
    Symbol::param(if model.declares("s") { "lambda" } else { "s" })
}

/// det P(s) / det M₀, coefficients constant term first.
fn characteristic_polynomial(
    s: &Symbol,
    mass: &[Vec<Expr>],
    f_q: &[Vec<Expr>],
    f_u: &[Vec<Expr>],
    r_q: &[Vec<Expr>],
    r_u: &[Vec<Expr>],
    det_mass: &Expr,
) -> Result<Vec<Expr>, LinearizeError> {
    let s_expr = Expr::symbol(s.clone());
    let held = r_q.len();
    let mut p: Vec<Vec<Expr>> = Vec::new();
    for i in 0..held {
        let mut row: Vec<Expr> = (0..held)
            .map(|j| {
                let diagonal = if i == j { s_expr.clone() } else { Expr::zero() };
                diagonal.sub(&r_q[i][j])
            })
            .collect();
        row.extend(r_u[i].iter().map(Expr::neg));
        p.push(row);
    }
    for i in 0..mass.len() {
        let mut row: Vec<Expr> = f_q[i].iter().map(Expr::neg).collect();
        row.extend((0..mass.len()).map(|j| s_expr.mul(&mass[i][j]).sub(&f_u[i][j])));
        p.push(row);
    }
    let det = determinant(&p)
        .div(det_mass)
        .ok_or_else(|| LinearizeError::Unsupported("det M vanishes at the nominal".into()))?;
    let degree = p.len();
    let mut coefficients = Vec::with_capacity(degree + 1);
    let mut rest = det;
    for _ in 0..=degree {
        let c = rest
            .substitute(&|x| (x == s).then(Expr::zero))
            .unwrap_or_else(|_| Expr::zero());
        rest = rest.sub(&c).div(&s_expr).expect("s is not zero");
        coefficients.push(c);
    }
    Ok(coefficients)
}

/// A = [[R_q, R_u], [M₀⁻¹ F_q, M₀⁻¹ F_u]].
fn first_order_matrix(
    mass: &[Vec<Expr>],
    f_q: &[Vec<Expr>],
    f_u: &[Vec<Expr>],
    r_q: &[Vec<Expr>],
    r_u: &[Vec<Expr>],
) -> Result<Vec<Vec<Expr>>, LinearizeError> {
    let held = r_q.len();
    let k = mass.len();
    let mut a: Vec<Vec<Expr>> = (0..held)
        .map(|i| r_q[i].iter().chain(&r_u[i]).cloned().collect())
        .collect();
    let columns: Vec<Vec<Expr>> = (0..held + k)
        .map(|j| {
            let b: Vec<Expr> = (0..k)
                .map(|i| {
                    if j < held {
                        f_q[i][j].clone()
                    } else {
                        f_u[i][j - held].clone()
                    }
                })
                .collect();
            solve_linear(mass, &b).map_err(|_| {
                LinearizeError::Unsupported("the mass matrix is singular at the nominal".into())
            })
        })
        .collect::<Result<_, _>>()?;
    for i in 0..k {
        a.push(columns.iter().map(|c| c[i].clone()).collect());
    }
    Ok(a)
}

fn second_order_form(
    model: &Model,
    held: &[Symbol],
    mass: &[Vec<Expr>],
    f_q: &[Vec<Expr>],
    f_u: &[Vec<Expr>],
) -> LinearForm {
    let coordinates = model.coordinate_symbols(0);
    let stiffness = f_q
        .iter()
        .map(|row| {
            coordinates
                .iter()
                .map(|q| match held.iter().position(|h| h == q) {
                    Some(j) => row[j].neg(),
                    None => Expr::zero(),
                })
                .collect()
        })
        .collect();
    LinearForm::SecondOrder {
        mass: mass.to_vec(),
        damping: f_u
            .iter()
            .map(|r| r.iter().map(Expr::neg).collect())
            .collect(),
        stiffness,
    }
}

/// Routh–Hurwitz for a monic polynomial of degree at most four; for an
/// even one, its roots in s² real and negative (degree at most four in
/// s). `coefficients` constant term first.
fn stability_conditions(
    coefficients: &[Expr],
    even: bool,
    positive_atom: &dyn Fn(&eom_cas::Atom) -> bool,
) -> Option<Vec<Condition>> {
    let degree = coefficients.len().checked_sub(1)?;
    let a = |i: usize| coefficients[i].clone();
    let positive = |e: Expr, why| Condition {
        positive: without_positive_factors(&e, positive_atom),
        why,
    };
    if even && degree >= 2 {
        let b = |j: usize| a(2 * j);
        return match degree / 2 {
            1 => Some(vec![positive(
                b(0).div(&b(1))?,
                "the root in s² is negative",
            )]),
            2 => Some(vec![
                positive(
                    b(1).mul(&b(1)).sub(&b(2).mul(&b(0)).mul(&Expr::int(4))),
                    "the roots in s² are real",
                ),
                positive(b(1).div(&b(2))?, "the roots in s² are negative"),
                positive(b(0).div(&b(2))?, "the roots in s² are negative"),
            ]),
            _ => None,
        };
    }
    if degree == 0 || degree > 4 {
        return (degree == 0).then(Vec::new);
    }
    let mut out: Vec<Condition> = (0..degree)
        .map(|i| positive(a(i), "every coefficient is positive"))
        .collect();
    // The monic polynomial s^n + a_{n−1} s^{n−1} + … + a_0.
    match degree {
        3 => out.push(positive(a(2).mul(&a(1)).sub(&a(0)), "Hurwitz: a₂a₁ > a₀")),
        4 => out.push(positive(
            a(3).mul(&a(2))
                .mul(&a(1))
                .sub(&a(3).mul(&a(3)).mul(&a(0)))
                .sub(&a(1).mul(&a(1))),
            "Hurwitz: a₃a₂a₁ > a₃²a₀ + a₁²",
        )),
        _ => {}
    }
    Some(out)
}

/// `e` with the factors that cannot change its sign dropped: positive
/// numbers, even powers, and `positive_atom`s (masses, lengths, moments of
/// inertia).
fn without_positive_factors(e: &Expr, positive_atom: &dyn Fn(&eom_cas::Atom) -> bool) -> Expr {
    let factored = e.factored();
    let mut out = if factored.constant < eom_cas::Rational::from_integer(0.into()) {
        Expr::int(-1)
    } else {
        Expr::one()
    };
    for (atom, k) in factored.monomial.factors() {
        if k % 2 != 0 && !positive_atom(atom) {
            let power = eom_cas::Monomial::atom(atom.clone(), k.signum());
            let one = eom_cas::Rational::from_integer(1.into());
            out = out.mul(&Expr::from_poly(eom_cas::Poly::term(power, one)));
        }
    }
    for (p, k) in &factored.factors {
        let f = Expr::from_poly(p.clone());
        let of_positive_atoms = f
            .symbols()
            .into_iter()
            .all(|s| positive_atom(&eom_cas::Atom::Symbol(s)));
        let positive = of_positive_atoms && crate::solved::positive_for_positive_parameters(&f);
        if k % 2 != 0 && !positive {
            out = if *k > 0 {
                out.mul(&f)
            } else {
                out.div(&f).unwrap_or(out)
            };
        }
    }
    out
}

impl Linearization {
    /// The eigenvalues of A with numbers for the parameters (and the
    /// initial values `q_0`, keyed by the coordinate's symbol of that
    /// order, as [`Model::initial`] is), the zero roots left out, sorted by real
    /// then imaginary part, with the verdict; `Err` names a value missing.
    ///
    /// This evaluates the exact expressions at each call; a sweep over
    /// many values compiles them once instead (eom-tape's
    /// `linearization_tape`, eom-sim's `sweep::Spectrum`), and both end in
    /// [`Linearization::check_conditions`] and [`Linearization::spectrum`],
    /// so the two paths decide the same way.
    pub fn eigenvalues_at(
        &self,
        parameters: &HashMap<String, f64>,
        initial: &HashMap<Symbol, f64>,
    ) -> Result<(Vec<(f64, f64)>, Verdict), String> {
        let value = |s: &Symbol| match s {
            Symbol::Param(p) => parameters.get(&**p).copied(),
            // The model's initial values are keyed by the coordinate.
            Symbol::Initial { name, order } => initial.get(&Symbol::coord(name, *order)).copied(),
            _ => None,
        };
        let terms: Vec<Vec<f64>> = self
            .condition_terms()
            .iter()
            .map(|c| c.iter().map(|t| t.eval(&value)).collect::<Result<_, _>>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{e}"))?;
        self.check_conditions(&terms)?;
        let n = self.first_order.len();
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        for (i, row) in self.first_order.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                a[(i, j)] = e.eval(&value).map_err(|e| format!("{e}"))?;
            }
        }
        self.spectrum(a)
    }

    /// The terms of each condition's numerator, each its own expression,
    /// so that a condition's residual is judged against the size of its
    /// terms ([`Linearization::check_conditions`]).
    pub fn condition_terms(&self) -> Vec<Vec<Expr>> {
        self.conditions
            .iter()
            .map(|c| {
                c.numerator()
                    .terms()
                    .iter()
                    .map(|t| Expr::from_poly(eom_cas::Poly::from_terms(vec![t.clone()])))
                    .collect()
            })
            .collect()
    }

    /// Whether values satisfy the nominal's conditions, given the values of
    /// [`Linearization::condition_terms`]: each numerator's value within
    /// 1e-9 of the sum of its terms' sizes.
    pub fn check_conditions(&self, terms: &[Vec<f64>]) -> Result<(), String> {
        for (c, terms) in self.conditions.iter().zip(terms) {
            let residual: f64 = terms.iter().sum();
            let size: f64 = terms.iter().map(|t| t.abs()).sum();
            // A term that is not a number (√ of a negative, 0/0) satisfies
            // nothing.
            if residual.is_nan() || residual.abs() > 1e-9 * size {
                return Err(format!(
                    "the values do not satisfy the nominal's condition {c} = 0 (its numerator is {residual:e})"
                ));
            }
        }
        Ok(())
    }

    /// The eigenvalues of a numeric first-order matrix `a` (A at some
    /// values), the zero roots left out, sorted by real then imaginary
    /// part, with the verdict.
    pub fn spectrum(
        &self,
        a: nalgebra::DMatrix<f64>,
    ) -> Result<(Vec<(f64, f64)>, Verdict), String> {
        spectrum(a, self.zero_roots)
    }
}

/// The eigenvalues of a numeric first-order matrix `a`, its `zero_roots`
/// roots nearest zero (those of the neighbouring steady motions) left out,
/// sorted by real then imaginary part, with the verdict.
pub fn spectrum(
    a: nalgebra::DMatrix<f64>,
    zero_roots: usize,
) -> Result<(Vec<(f64, f64)>, Verdict), String> {
    if a.iter().any(|x| !x.is_finite()) {
        return Err("the first-order matrix has an entry that is not finite at these values (a division by zero)".to_string());
    }
    let mut roots = eigenvalues_of(a)
        .ok_or_else(|| "the eigenvalue iteration did not converge at these values".to_string())?;
    // The zero roots of the neighbouring steady motions: the ones
    // nearest zero.
    roots.sort_by(|x, y| x.0.hypot(x.1).total_cmp(&y.0.hypot(y.1)));
    let roots_kept = roots.split_off(zero_roots.min(roots.len()));
    let scale = roots_kept
        .iter()
        .map(|z| z.0.hypot(z.1))
        .fold(1.0, f64::max);
    // What rounding leaves of a zero part is zero, so that the order
    // (real part, then imaginary) is not decided by noise.
    let snap = |x: f64| if x.abs() <= 1e-12 * scale { 0.0 } else { x };
    let mut roots: Vec<(f64, f64)> = roots_kept.iter().map(|z| (snap(z.0), snap(z.1))).collect();
    roots.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let tolerance = 1e-9 * scale;
    let largest = roots.iter().map(|z| z.0).fold(f64::NEG_INFINITY, f64::max);
    let verdict = if roots.is_empty() {
        Verdict::Marginal
    } else if largest > tolerance {
        Verdict::Unstable
    } else if largest < -tolerance {
        Verdict::AsymptoticallyStable
    } else {
        Verdict::Marginal
    };
    Ok((roots, verdict))
}

/// The eigenvalues of `a` by the real Schur form, with a bounded number of
/// iterations: nalgebra's `complex_eigenvalues` loops for ever on some
/// matrices (the sleeping top's at w = 1.6), and its Schur iteration can
/// stall on others, depending on the last bit of an entry (the sleeping
/// top's A at w = 87.29 with 122.625 converges only after a retry, with
/// 122.62500000000001 at once). The bound is LAPACK's (`dhseqr`: 30
/// iterations per eigenvalue, at least 300): one that has not converged
/// by then will not, and is retried with the matrix scaled by a diagonal
/// similarity, which leaves the eigenvalues unchanged but not the
/// iteration's path (two different scalings); `None` when all fail.
fn eigenvalues_of(a: nalgebra::DMatrix<f64>) -> Option<Vec<(f64, f64)>> {
    let norm = a.norm().max(f64::MIN_POSITIVE);
    let n = a.nrows();
    let iterations = 30 * n.max(10);
    let attempt = |m: nalgebra::DMatrix<f64>| {
        nalgebra::linalg::Schur::try_new(m, f64::EPSILON * norm, iterations).map(|schur| {
            schur
                .complex_eigenvalues()
                .iter()
                .map(|z| (z.re, z.im))
                .collect::<Vec<_>>()
        })
    };
    // A similarity transform by a diagonal matrix: same eigenvalues.
    let scaled = |step: f64| {
        let d = nalgebra::DVector::from_fn(n, |i, _| 1.0 + step * (i as f64 + 1.0));
        nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[i] / d[j])
    };
    attempt(a.clone())
        .or_else(|| attempt(scaled(1e-3)))
        .or_else(|| attempt(scaled(0.37)))
}
