//! Question 5 and beyond: the derivation redone with a quantity replaced
//! (the gyroscopic approximation H_O ≈ C φ̇ ẑ₁), the approximate system
//! solved where it can be with the conditions it assumed, and the exact
//! steady motions (every rate constant, every non-cyclic angle fixed).

use eom_cas::{Atom, Expr, Poly, Symbol};
use eom_frames::{FrameId, FrameTree, UnitVector, Vector};

use crate::model::Model;

/// One projected equation of an approximate system.
#[derive(Clone, Debug)]
pub struct ApproximateEquation {
    /// The axis.
    pub axis: UnitVector,
    /// The dynamic side.
    pub dynamic: Expr,
    /// The actions' side.
    pub actions: Expr,
}

/// A solved fact: `symbol = value`.
pub type Fact = (Symbol, Expr);

/// The outcome of an approximation.
#[derive(Clone, Debug)]
pub struct ApproximateSystem {
    /// The statement, as written.
    pub label: String,
    /// The approximate dynamic moment.
    pub dynamic_moment: Vector,
    /// The basis the moment equation was resolved on.
    pub basis: FrameId,
    /// The projected equations.
    pub equations: Vec<ApproximateEquation>,
    /// What could be solved, in the order it was found.
    pub solution: Vec<Fact>,
    /// The factors assumed nonzero to get there (sin θ₀ ≠ 0, φ̇₀ ≠ 0).
    pub assumptions: Vec<Expr>,
    /// The equations left unsolved (after substitution of the solution).
    pub unsolved: Vec<Expr>,
}

/// The frame the vector lives in: the deepest frame its unit vectors are
/// born in.
pub fn home_frame(tree: &FrameTree, v: &Vector) -> FrameId {
    v.terms()
        .iter()
        .map(|(e, _)| tree.born_in(*e))
        .max_by_key(|f| tree.depth(*f))
        .unwrap_or_else(|| tree.referential())
}

/// Projects D ≈ M on the basis of `frame` and solves what it can.
pub fn approximate_system(
    tree: &FrameTree,
    label: &str,
    dynamic_moment: Vector,
    action_moment: &Vector,
    basis: FrameId,
) -> ApproximateSystem {
    let equations: Vec<ApproximateEquation> = tree
        .basis(basis)
        .iter()
        .map(|e| {
            let unit = Vector::unit(*e);
            ApproximateEquation {
                axis: *e,
                dynamic: tree.dot(&dynamic_moment, &unit),
                actions: tree.dot(action_moment, &unit),
            }
        })
        .collect();
    let residuals: Vec<Expr> = equations
        .iter()
        .map(|e| e.dynamic.sub(&e.actions))
        .collect();
    let (solution, assumptions, unsolved) = solve_steadily(residuals);
    ApproximateSystem {
        label: label.to_string(),
        dynamic_moment,
        basis,
        equations,
        solution,
        assumptions,
        unsolved,
    }
}

fn is_motion(s: &Symbol) -> bool {
    matches!(s, Symbol::Coord { .. })
}

/// Repeatedly takes an equation that pins one motion variable and
/// substitutes it into the others. An equation pins `x` when, once the
/// nonzero factors are set aside, it is `x = 0` or linear in `x` alone
/// with a constant coefficient. Integrating: q̈ = 0 gives q̇ = q̇₀, q̇ = 0
/// gives q = q₀.
fn solve_steadily(mut residuals: Vec<Expr>) -> (Vec<Fact>, Vec<Expr>, Vec<Expr>) {
    let mut facts: Vec<Fact> = Vec::new();
    let mut substitutions: Vec<Fact> = Vec::new();
    let mut assumptions: Vec<Expr> = Vec::new();
    for _ in 0..residuals.len() + 1 {
        let mut progress = false;
        let mut remaining = Vec::new();
        for r in residuals {
            let r = apply(&r, &substitutions);
            if r.is_zero() {
                continue;
            }
            match pin(&r) {
                Some((x, value, assumed)) if !progress => {
                    progress = true;
                    for a in assumed {
                        if !assumptions.iter().any(|b| b.equals(&a)) {
                            assumptions.push(a);
                        }
                    }
                    let (fact, implied) = integrate(&x, &value);
                    facts.push(fact);
                    substitutions.extend(implied);
                }
                _ => remaining.push(r),
            }
        }
        residuals = remaining;
        if !progress {
            break;
        }
    }
    (facts, assumptions, residuals)
}

fn apply(e: &Expr, facts: &[Fact]) -> Expr {
    e.substitute(&|s| facts.iter().find(|(x, _)| x == s).map(|(_, v)| v.clone()))
        .unwrap_or_else(|_| e.clone())
}

/// The stated fact, and the substitutions it implies for the other
/// equations.
fn integrate(x: &Symbol, value: &Expr) -> (Fact, Vec<Fact>) {
    let Symbol::Coord { name, order } = x else {
        return ((x.clone(), value.clone()), vec![(x.clone(), value.clone())]);
    };
    let higher = |from: u32| -> Vec<Fact> {
        (from..=3)
            .map(|k| (Symbol::coord(name, k), Expr::zero()))
            .collect()
    };
    if value.is_zero() && *order >= 1 {
        // q⁽ᵏ⁾ = 0 ⇒ q⁽ᵏ⁻¹⁾ = its initial value
        let lower = Symbol::coord(name, order - 1);
        let initial = Expr::symbol(Symbol::initial(name, order - 1));
        let mut implied = vec![(lower.clone(), initial.clone())];
        implied.extend(higher(*order));
        return ((lower, initial), implied);
    }
    let mut implied = vec![(x.clone(), value.clone())];
    if value.is_constant() {
        implied.extend(higher(order + 1));
    }
    ((x.clone(), value.clone()), implied)
}

/// `(x, value, assumed nonzero factors)` when `r = 0` pins `x`.
fn pin(r: &Expr) -> Option<(Symbol, Expr, Vec<Expr>)> {
    let factored = r.factored();
    let mut assumed: Vec<Expr> = Vec::new();
    // Monomial factors: motion variables are candidates, initial values are
    // assumed nonzero; parameters are physical constants, nonzero.
    let mut candidates: Vec<Symbol> = Vec::new();
    for (a, _) in factored.monomial.factors() {
        if let Atom::Symbol(s) = a {
            if is_motion(s) {
                candidates.push(s.clone());
            } else if matches!(s, Symbol::Initial { .. }) {
                assumed.push(Expr::symbol(s.clone()));
            }
        }
    }
    let mut rest = Expr::one();
    for (p, k) in &factored.factors {
        let f = Expr::from_poly(p.clone());
        if f.symbols().iter().any(is_motion) {
            rest = rest.mul(&f.powi(*k).unwrap_or_else(Expr::one));
        } else {
            assumed.push(f);
        }
    }
    if candidates.len() + usize::from(!rest.equals(&Expr::one())) != 1 {
        return None;
    }
    if let Some(x) = candidates.pop() {
        return Some((x, Expr::zero(), assumed));
    }
    let motion: Vec<Symbol> = rest.symbols().into_iter().filter(is_motion).collect();
    let [x] = motion.as_slice() else { return None };
    let (coefficients, constant) = rest.linear_split(std::slice::from_ref(x))?;
    let c = &coefficients[0];
    if c.symbols().iter().any(is_motion) || c.is_zero() {
        return None;
    }
    let value = constant.neg().div(c)?;
    for s in c.symbols() {
        if matches!(s, Symbol::Initial { .. }) && !assumed.iter().any(|a| a.as_symbol() == Some(&s))
        {
            assumed.push(Expr::symbol(s));
        }
    }
    Some((x.clone(), value, assumed))
}

/// An exact steady motion: the relation left when every acceleration is
/// zero and every non-cyclic coordinate is fixed, solved for a rate in
/// which it is quadratic by its slow root.
#[derive(Clone, Debug)]
pub struct SteadyMotion {
    /// The relation, `relation = 0`.
    pub relation: Expr,
    /// The factors divided out (assumed nonzero, such as sin θ).
    pub assumptions: Vec<Expr>,
    /// The slow root: `rate = value`.
    pub slow_root: Option<(Symbol, Expr)>,
    /// The reality condition `left ≥ right` of the root.
    pub real_when: Option<(Expr, Expr)>,
}

/// The steady motions of the equations whose residuals are given.
pub fn steady_motions(model: &Model, residuals: &[Expr]) -> Vec<SteadyMotion> {
    let angles: Vec<Symbol> = model.coordinate_symbols(0);
    let non_cyclic: Vec<&Symbol> = angles
        .iter()
        .filter(|q| residuals.iter().any(|r| r.mentions(q)))
        .collect();
    let frozen = |s: &Symbol| -> Option<Expr> {
        match s {
            Symbol::Coord { order, .. } if *order >= 2 => Some(Expr::zero()),
            Symbol::Coord { name, order: 1 } => non_cyclic
                .iter()
                .any(|q| matches!(q, Symbol::Coord { name: n, .. } if n == name))
                .then(Expr::zero),
            _ => None,
        }
    };
    let mut out = Vec::new();
    for r in residuals {
        let Ok(steady) = r.substitute(&frozen) else {
            continue;
        };
        if steady.is_zero() {
            continue;
        }
        let (relation, assumptions) = without_trig_factors(&steady);
        let root = slow_root(&relation, model);
        out.push(SteadyMotion {
            relation,
            assumptions,
            slow_root: root.as_ref().map(|(x, v, _)| (x.clone(), v.clone())),
            real_when: root.map(|(_, _, c)| c),
        });
    }
    out
}

/// Divides out the trig factors (sin θ) that a steady configuration away
/// from the singular ones makes nonzero, unless nothing but them varies.
fn without_trig_factors(e: &Expr) -> (Expr, Vec<Expr>) {
    let factored = e.factored();
    let mut assumptions = Vec::new();
    let mut rest = Expr::rational(factored.constant.clone());
    let monomial_symbols: Vec<_> = factored.monomial.factors().to_vec();
    for (p, k) in &factored.factors {
        let f = Expr::from_poly(p.clone());
        if is_single_trig(p) {
            assumptions.push(f);
        } else {
            rest = rest.mul(&f.powi(*k).unwrap_or_else(Expr::one));
        }
    }
    // Constant symbols are nonzero and dropped; motion variables stay.
    let mut m = Expr::one();
    for (a, e) in monomial_symbols {
        if let Atom::Symbol(s) = &a {
            if is_motion(s) {
                m = m.mul(&Expr::symbol(s.clone()).powi(e).unwrap_or_else(Expr::one));
            }
        }
    }
    let relation = rest.mul(&m);
    let mentions_motion = relation
        .symbols()
        .iter()
        .any(|s| matches!(s, Symbol::Coord { .. }));
    if !mentions_motion {
        // Only trig factors vary: the steady configurations are where one
        // of them vanishes (an equilibrium), so nothing may be divided out.
        let product = assumptions.iter().fold(Expr::one(), |acc, f| acc.mul(f));
        return (product, Vec::new());
    }
    (relation, assumptions)
}

fn is_single_trig(p: &Poly) -> bool {
    matches!(p.terms(), [t] if matches!(t.mono.factors(), [(Atom::Sin(_) | Atom::Cos(_), 1)]))
}

/// For a relation quadratic in one rate x (a x² + b x + c = 0), the root
/// that tends to −c/b when a → 0, written 2c/(−b − √(b² − 4ac)) so that it
/// holds also at a = 0; and its reality condition b² ≥ 4ac.
fn slow_root(relation: &Expr, model: &Model) -> Option<(Symbol, Expr, (Expr, Expr))> {
    for x in model.coordinate_symbols(1) {
        let Some(coefficients) = relation.polynomial_in(&x) else {
            continue;
        };
        if coefficients.len() != 3 || coefficients[2].is_zero() {
            continue;
        }
        let (c, b, a) = (&coefficients[0], &coefficients[1], &coefficients[2]);
        if b.is_zero() {
            // Two opposite roots: there is no slow one to single out.
            continue;
        }
        let four_ac = a.mul(c).mul(&Expr::int(4));
        let discriminant = b.mul(b).sub(&four_ac);
        let root = c.mul(&Expr::int(-2)).div(&b.add(&discriminant.sqrt()))?;
        return Some((x, root, (b.mul(b), four_ac)));
    }
    None
}
