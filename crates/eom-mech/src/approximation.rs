//! Question 5 and beyond: the derivation redone with a quantity replaced
//! (the gyroscopic approximation H_O ≈ C φ̇ ẑ₁), the approximate system
//! solved where it can be with the conditions it assumed, and the exact
//! steady motions (every rate constant, every non-cyclic angle fixed).

use eom_cas::{Atom, Expr, Poly, Rational, Symbol};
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
    /// The reality condition `left ≥ right` of the roots of a quadratic,
    /// absent when it always holds (a sum of squares).
    pub real_when: Option<(Expr, Expr)>,
    /// Every root of the relation, each with its condition: one per factor
    /// of it (ψ̇ = 0 and the free precession ψ̇ = C φ̇/((A − C) cos θ) of a
    /// torque-free body), the two roots of a quadratic factor, or the
    /// configuration cos θ = value of a relation without rates.
    pub roots: Vec<SteadyRoot>,
    /// The relation is a nonzero constant: no steady motion at all (a
    /// constant torque on the spin).
    pub impossible: bool,
}

/// One root of a steady motion's relation: `of = value`.
#[derive(Clone, Debug)]
pub struct SteadyRoot {
    /// What it solves for: a rate, or cos q.
    pub of: Expr,
    /// Its value.
    pub value: Expr,
    /// Where it holds.
    pub condition: RootCondition,
}

/// The condition under which a steady motion's root holds.
#[derive(Clone, Debug)]
pub enum RootCondition {
    /// Always (ψ̇ = 0, or a leading coefficient that cannot vanish).
    Always,
    /// Where the coefficient solved by is not zero.
    NonZero(Expr),
    /// The slow root of a quadratic, written so that it holds also where
    /// the leading coefficient vanishes while this factor of the linear
    /// coefficient is positive (φ̇ in C φ̇; 1 when it always is); real
    /// under [`SteadyMotion::real_when`].
    Slow(Expr),
    /// The fast root of a quadratic: where the leading coefficient is not
    /// zero, real under [`SteadyMotion::real_when`].
    Fast(Expr),
    /// A cosine's value: it exists when `left ≥ right`.
    AtLeast(Expr, Expr),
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
        let impossible = !relation.is_zero()
            && !relation
                .symbols()
                .iter()
                .any(|s| matches!(s, Symbol::Coord { .. }));
        // What cannot hold is the whole relation, the factors set aside
        // above included (a torque Γ, a sin θ): it is kept to be shown.
        let relation = if impossible { steady.clone() } else { relation };
        let root = slow_root(&relation, model);
        let (roots, reality) = if impossible {
            (Vec::new(), None)
        } else {
            roots_of(&relation, model)
        };
        let real_when = root
            .as_ref()
            .map(|(_, _, c)| c.clone())
            .or(reality)
            .filter(|(left, right)| !nonnegative(&left.sub(right), model));
        out.push(SteadyMotion {
            relation,
            assumptions,
            slow_root: root.as_ref().map(|(x, v, _)| (x.clone(), v.clone())),
            real_when,
            roots,
            impossible,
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

/// A parameter that is a mass, a length, a moment of inertia (by its
/// unit) or the magnitude of gravity: positive.
fn is_positive_parameter(model: &Model, s: &Symbol) -> bool {
    // Gravity's magnitude too: a steady motion's condition reads g > 0.
    model.is_positive_parameter(s)
        || model
            .gravity
            .as_ref()
            .is_some_and(|g| g.magnitude.as_symbol() == Some(s))
}

/// Whether `e` is ≥ 0 wherever it is defined, structurally: every term of
/// its numerator has a positive coefficient and is a product of even
/// powers and of positive parameters, and so is every denominator factor
/// (C² φ̇² ≥ 0 always holds).
fn nonnegative(e: &Expr, model: &Model) -> bool {
    let signed = |p: &Poly| {
        p.terms().iter().all(|t| {
            t.coef > Rational::from_integer(0.into())
                && t.mono.factors().iter().all(|(a, k)| {
                    k % 2 == 0 || matches!(a, Atom::Symbol(s) if is_positive_parameter(model, s))
                })
        })
    };
    signed(e.numerator()) && e.denominator().iter().all(|(f, k)| k % 2 == 0 || signed(f))
}

/// Whether `e` is > 0: nonnegative and a single term of positive
/// parameters and even powers of nonzero symbols, or a sum of such terms
/// with one of only positive parameters.
fn positive(e: &Expr, model: &Model) -> bool {
    let strictly = |p: &Poly| {
        p.terms().iter().any(|t| {
            t.mono
                .factors()
                .iter()
                .all(|(a, _)| matches!(a, Atom::Symbol(s) if is_positive_parameter(model, s)))
        })
    };
    nonnegative(e, model)
        && strictly(e.numerator())
        && e.denominator().iter().all(|(f, _)| strictly(f))
}

/// What of `e` can vanish: its polynomial factors and the symbols of its
/// monomial that are not positive parameters (−l cos θ ≠ 0 is cos θ ≠ 0),
/// without its constant.
fn essential(e: &Expr, model: &Model) -> Expr {
    let factored = e.factored();
    let mut out = Expr::one();
    for (atom, k) in factored.monomial.factors() {
        let positive = matches!(atom, Atom::Symbol(s) if is_positive_parameter(model, s));
        if !positive && *k > 0 {
            out = out.mul(&Expr::from_poly(Poly::term(
                eom_cas::Monomial::atom(atom.clone(), *k),
                Rational::from_integer(1.into()),
            )));
        }
    }
    for (p, k) in &factored.factors {
        if *k > 0 {
            out = out.mul(
                &Expr::from_poly(p.clone())
                    .powi(*k)
                    .unwrap_or_else(Expr::one),
            );
        }
    }
    if out.as_rational().is_some() {
        // Nothing but constants: the coefficient itself.
        return e.clone();
    }
    out
}

/// Every root of `relation = 0`: a rate among the monomial's factors gives
/// rate = 0; each polynomial factor linear in a rate gives its root where
/// the coefficient is not zero, a quadratic one its slow and fast roots;
/// a relation without rates, linear in cos q (and free of sin q), gives
/// cos q = value where |value| ≤ 1.
fn roots_of(relation: &Expr, model: &Model) -> (Vec<SteadyRoot>, Option<(Expr, Expr)>) {
    let rates = model.coordinate_symbols(1);
    let factored = relation.factored();
    let mut out = Vec::new();
    let mut reality = None;
    if factored.factors.is_empty() {
        // A constant times rates (φ̇ = 0): the relation reads as its roots.
        return (out, reality);
    }
    for (atom, k) in factored.monomial.factors() {
        if let Atom::Symbol(s) = atom {
            if *k > 0 && rates.contains(s) {
                out.push(SteadyRoot {
                    of: Expr::symbol(s.clone()),
                    value: Expr::zero(),
                    condition: RootCondition::Always,
                });
            }
        }
    }
    for (p, k) in &factored.factors {
        if *k <= 0 {
            continue;
        }
        let f = Expr::from_poly(p.clone());
        let mut solved = false;
        for x in &rates {
            let Some(c) = f.polynomial_in(x) else {
                continue;
            };
            match c.len() {
                2 => {
                    let Some(value) = c[0].neg().div(&c[1]) else {
                        continue;
                    };
                    let condition = if positive(&c[1], model) || positive(&c[1].neg(), model) {
                        RootCondition::Always
                    } else {
                        RootCondition::NonZero(essential(&c[1], model))
                    };
                    out.push(SteadyRoot {
                        of: Expr::symbol(x.clone()),
                        value,
                        condition,
                    });
                }
                3 if !c[1].is_zero() => {
                    // Oriented so that b leads with a positive coefficient
                    // (C φ̇, not −C φ̇): the slow root 2c/(−b − √Δ) is then
                    // the one that tends to −c/b as a → 0 for b > 0.
                    let leads_negative = c[1]
                        .numerator()
                        .terms()
                        .first()
                        .is_some_and(|t| t.coef < Rational::from_integer(0.into()));
                    let c: Vec<Expr> = if leads_negative {
                        c.iter().map(Expr::neg).collect()
                    } else {
                        c
                    };
                    let (c0, b, a) = (&c[0], &c[1], &c[2]);
                    let four_ac = a.mul(c0).mul(&Expr::int(4));
                    reality.get_or_insert((b.mul(b), four_ac.clone()));
                    let discriminant = b.mul(b).sub(&four_ac);
                    let root = discriminant.sqrt();
                    let (Some(slow), Some(fast)) = (
                        c0.mul(&Expr::int(-2)).div(&b.add(&root)),
                        b.add(&root).neg().div(&a.mul(&Expr::int(2))),
                    ) else {
                        continue;
                    };
                    out.push(SteadyRoot {
                        of: Expr::symbol(x.clone()),
                        value: slow,
                        condition: RootCondition::Slow(essential(b, model)),
                    });
                    out.push(SteadyRoot {
                        of: Expr::symbol(x.clone()),
                        value: fast,
                        condition: RootCondition::Fast(essential(a, model)),
                    });
                }
                3 => {
                    // a x² + c = 0: x = ±√(−c/a), where a ≠ 0, real when
                    // −a c ≥ 0 (the spherical pendulum's conical motion).
                    let (c0, a) = (&c[0], &c[2]);
                    let Some(square) = c0.neg().div(a) else {
                        continue;
                    };
                    let root = square.sqrt();
                    reality.get_or_insert((a.mul(c0).neg(), Expr::zero()));
                    for value in [root.clone(), root.neg()] {
                        out.push(SteadyRoot {
                            of: Expr::symbol(x.clone()),
                            value,
                            condition: RootCondition::Fast(essential(a, model)),
                        });
                    }
                }
                _ => continue,
            }
            solved = true;
            break;
        }
        if solved || f.symbols().iter().any(|s| rates.contains(s)) {
            continue;
        }
        if let Some(root) = cosine_root(&f, model) {
            out.push(root);
        }
    }
    (out, reality)
}

/// cos q = −c/b for a factor b cos q + c free of sin q and of rates, with
/// its existence condition |c| ≤ |b|, written b ≥ −c when both sides are
/// known positive (2 L Ω² ≥ 3 g), else b² ≥ c².
fn cosine_root(f: &Expr, model: &Model) -> Option<SteadyRoot> {
    for q in model.coordinate_symbols(0) {
        let x = Expr::symbol(q.clone());
        let cos = x.cos();
        // b = ∂f/∂(cos q) read off the terms: f − b cos q must be free of q.
        let Some(b) = cos_coefficient(f, &q) else {
            continue;
        };
        if b.is_zero() {
            continue;
        }
        let c = f.sub(&b.mul(&cos));
        if c.mentions(&q) || b.mentions(&q) {
            continue;
        }
        if c.is_zero() {
            // b cos q = 0 already reads cos q = 0.
            return None;
        }
        let value = c.neg().div(&b)?;
        // |c| ≤ |b|: c ≤ −b when −b and c cannot be negative, and so on.
        let (left, right) = if nonnegative(&b, model) && nonnegative(&c.neg(), model) {
            (b.clone(), c.neg())
        } else if nonnegative(&b.neg(), model) && nonnegative(&c, model) {
            (b.neg(), c.clone())
        } else {
            (b.mul(&b), c.mul(&c))
        };
        let (left, right) = integer_sides(&left, &right);
        let condition = if nonnegative(&left.sub(&right), model) {
            RootCondition::Always
        } else {
            RootCondition::AtLeast(left, right)
        };
        return Some(SteadyRoot {
            of: cos,
            value,
            condition,
        });
    }
    None
}

/// `left ≥ right` multiplied by the positive integer that clears the
/// denominators of their rational coefficients ((1/3) L Ω² ≥ (1/2) g
/// becomes 2 L Ω² ≥ 3 g).
fn integer_sides(left: &Expr, right: &Expr) -> (Expr, Expr) {
    fn gcd(a: i64, b: i64) -> i64 {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let mut lcm: i64 = 1;
    for e in [left, right] {
        for t in e.numerator().terms() {
            let Ok(d) = i64::try_from(&t.coef.denom()) else {
                return (left.clone(), right.clone());
            };
            let Some(next) = (lcm / gcd(lcm, d)).checked_mul(d) else {
                return (left.clone(), right.clone());
            };
            lcm = next;
        }
    }
    let scale = Expr::int(lcm);
    (left.mul(&scale), right.mul(&scale))
}

/// The coefficient of cos q in `f` when cos q appears only to the first
/// power, q nowhere else.
fn cos_coefficient(f: &Expr, q: &Symbol) -> Option<Expr> {
    let mut b = Vec::new();
    for t in f.numerator().terms() {
        let mut found = false;
        let mut rest = Vec::new();
        for (a, k) in t.mono.factors() {
            match a {
                Atom::Cos(eom_cas::Angle::Symbol(s)) if s == q && *k == 1 => found = true,
                other if other.mentions(q) => return None,
                other => rest.push((other.clone(), *k)),
            }
        }
        if found {
            let mut term = Expr::rational(t.coef.clone());
            for (a, k) in rest {
                term = term.mul(&Expr::from_poly(Poly::term(
                    eom_cas::Monomial::atom(a, k),
                    Rational::from_integer(1.into()),
                )));
            }
            b.push(term);
        }
    }
    if f.denominator()
        .iter()
        .any(|(d, _)| Expr::from_poly(d.clone()).mentions(q))
    {
        return None;
    }
    let mut denominator = Expr::one();
    for (d, k) in f.denominator() {
        denominator = denominator.mul(&Expr::from_poly(d.clone()).powi(i32::try_from(*k).ok()?)?);
    }
    Expr::sum(b.iter()).div(&denominator)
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
