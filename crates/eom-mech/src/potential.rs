//! Potentials found from a load's power: a load whose power is
//! Σ Qᵢ(q) q̇ᵢ, with no time, rate or unknown in the Qᵢ and the form
//! Σ Qᵢ dqᵢ exact, derives from V(q) with dV/dt = −power (a torsion spring
//! −k θ u about its axis gives ½ k θ², a linear spring ½ k |OP|²).
//!
//! The antiderivatives are found by a small integrator over the canonical
//! form (powers of the coordinate times sin and powers of cos of it), and
//! every potential is proved before it is returned: d/dt of V plus the
//! power must be the zero polynomial. A load the integrator cannot treat
//! is simply not counted as conservative.

use eom_cas::{Angle, Atom, Expr, Monomial, Poly, Rational, Symbol};

/// How deep integration by parts may recurse (each level lowers a power
/// of the coordinate or of its cosine).
const DEPTH: u32 = 24;

/// V with dV/dt = −`power`, when the power is Σ Qᵢ(q) q̇ᵢ over the
/// coordinates `q` and the form is exact; `None` otherwise, and for a load
/// of zero power (which needs no potential).
pub fn from_power(power: &Expr, q: &[Symbol]) -> Option<Expr> {
    if power.is_zero() {
        return None;
    }
    let rates: Vec<Symbol> = q.iter().filter_map(Symbol::derivative).collect();
    if rates.len() != q.len() {
        return None;
    }
    let admissible = |e: &Expr| {
        e.symbols().iter().all(|s| match s {
            Symbol::Time | Symbol::Unknown(_) => false,
            Symbol::Coord { order, .. } => *order == 0,
            _ => true,
        })
    };
    let (forces, rest) = power.linear_split(&rates)?;
    if !rest.is_zero() || !forces.iter().all(admissible) {
        return None;
    }
    let mut potential = Expr::zero();
    for (qi, force) in q.iter().zip(&forces) {
        let remainder = force.neg().sub(&potential.partial(qi));
        if remainder.is_zero() {
            continue;
        }
        potential = potential.add(&integrate(&remainder, qi, DEPTH)?);
    }
    let proved = potential.dt().add(power).is_zero();
    proved.then_some(potential)
}

/// An antiderivative of `e` with respect to `q` (every other symbol held
/// fixed), when the integrator knows one; not checked here (the caller
/// proves what it uses).
pub fn integrate(e: &Expr, q: &Symbol, depth: u32) -> Option<Expr> {
    if !e.mentions(q) {
        return Some(e.mul(&Expr::symbol(q.clone())));
    }
    if depth == 0 {
        return None;
    }
    let mut denominator = Expr::one();
    for (f, k) in e.denominator() {
        let f = Expr::from_poly(f.clone());
        if f.mentions(q) {
            return None;
        }
        denominator = denominator.mul(&f.powi(i32::try_from(*k).ok()?)?);
    }
    let mut out = Expr::zero();
    for term in e.numerator().terms() {
        let (mut n, mut s, mut a) = (0, 0, 0);
        let mut rest = Expr::rational(term.coef.clone());
        for (atom, exp) in term.mono.factors() {
            match atom {
                Atom::Symbol(x) if x == q => n = *exp,
                Atom::Sin(Angle::Symbol(x)) if x == q => s = *exp,
                Atom::Cos(Angle::Symbol(x)) if x == q => a = *exp,
                other if other.mentions(q) => return None,
                other => {
                    rest = rest.mul(&Expr::from_poly(Poly::term(
                        Monomial::atom(other.clone(), *exp),
                        Rational::from_integer(1.into()),
                    )))
                }
            }
        }
        if n < 0 || !(0..=1).contains(&s) || a < 0 {
            return None;
        }
        out = out.add(&rest.mul(&monomial_integral(q, n, s, a, depth)?));
    }
    out.div(&denominator)
}

/// ∫ qⁿ sinˢ q cosᵃ q dq.
fn monomial_integral(q: &Symbol, n: i32, s: i32, a: i32, depth: u32) -> Option<Expr> {
    let x = Expr::symbol(q.clone());
    if s == 0 && a == 0 {
        return x.powi(n + 1)?.div(&Expr::int(i64::from(n) + 1));
    }
    let trig = trig_integral(q, s, a);
    if n == 0 {
        return Some(trig);
    }
    // By parts: ∫ qⁿ f = qⁿ F − n ∫ qⁿ⁻¹ F.
    let lower = x.powi(n - 1)?.mul(&trig).mul(&Expr::int(i64::from(n)));
    Some(x.powi(n)?.mul(&trig).sub(&integrate(&lower, q, depth - 1)?))
}

/// ∫ sinˢ q cosᵃ q dq for s ∈ {0, 1}.
fn trig_integral(q: &Symbol, s: i32, a: i32) -> Expr {
    let x = Expr::symbol(q.clone());
    let cos = x.cos();
    let sin = x.sin();
    let power = |e: &Expr, k: i32| (0..k).fold(Expr::one(), |p, _| p.mul(e));
    if s == 1 {
        return power(&cos, a + 1)
            .neg()
            .mul(&Expr::frac(1, i64::from(a) + 1));
    }
    match a {
        0 => x,
        1 => sin,
        _ => power(&cos, a - 1)
            .mul(&sin)
            .mul(&Expr::frac(1, i64::from(a)))
            .add(&trig_integral(q, 0, a - 2).mul(&Expr::frac(i64::from(a) - 1, i64::from(a)))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn theta() -> Symbol {
        Symbol::coord("theta", 0)
    }

    /// Each antiderivative, differentiated, gives back its integrand.
    #[test]
    fn antiderivatives_differentiate_back() {
        let q = theta();
        let x = Expr::symbol(q.clone());
        let k = Expr::param("k");
        let psi = Expr::coord("psi", 0);
        let cases = [
            x.mul(&k),
            x.sin(),
            x.cos().mul(&x.cos()).mul(&x.cos()).mul(&x.cos()),
            x.sin().mul(&x.cos()).mul(&x.cos()),
            x.mul(&x).mul(&x.cos()).mul(&x.cos()),
            x.mul(&x.sin()).mul(&psi.cos()),
            x.mul(&x).mul(&x).mul(&x.sin()).mul(&x.cos()),
            x.cos().div(&Expr::param("L")).unwrap(),
        ];
        for e in cases {
            let f = integrate(&e, &q, DEPTH).expect("integrable");
            assert!(f.partial(&q).equals(&e), "∫{e:?} = {f:?}");
        }
    }

    /// sin(θ²) has no antiderivative the integrator knows: refused, not
    /// guessed.
    #[test]
    fn refuses_what_it_cannot_integrate() {
        let q = theta();
        let x = Expr::symbol(q.clone());
        assert!(integrate(&x.mul(&x).sin(), &q, DEPTH).is_none());
        let over = Expr::one().div(&x.cos().add(&Expr::int(2))).unwrap();
        assert!(integrate(&over, &q, DEPTH).is_none());
    }

    /// A torsion spring's power −k θ θ̇ gives ½ k θ²; a viscous torque's
    /// −c θ̇² and a power with time have none.
    #[test]
    fn potentials_from_powers() {
        let q = [theta(), Symbol::coord("psi", 0)];
        let x = Expr::coord("theta", 0);
        let rate = Expr::coord("theta", 1);
        let k = Expr::param("k");
        let spring = k.mul(&x).mul(&rate).neg();
        let v = from_power(&spring, &q).unwrap();
        assert!(v.equals(&k.mul(&x).mul(&x).mul(&Expr::frac(1, 2))));
        assert!(from_power(&rate.mul(&rate).mul(&k).neg(), &q).is_none());
        let forced = Expr::symbol(Symbol::Time).sin().mul(&rate);
        assert!(from_power(&forced, &q).is_none());
        // Not exact: θ ψ̇ alone (∂/∂θ of ψ's force is 1, of θ's 0).
        assert!(from_power(&x.mul(&Expr::coord("psi", 1)), &q).is_none());
        // Exact in two coordinates: d/dt(−sin θ cos ψ).
        let psi = Expr::coord("psi", 0);
        let w = x.sin().mul(&psi.cos()).neg();
        let v = from_power(&w.dt().neg(), &q).unwrap();
        assert!(v.equals(&w));
    }
}
