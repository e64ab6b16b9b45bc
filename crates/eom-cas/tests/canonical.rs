//! The canonical form decides equality exactly: the identities of the
//! heavy top's derivation reduce to literal zero.

use eom_cas::{Expr, Rational, Symbol};

fn theta() -> Expr {
    Expr::coord("theta", 0)
}
fn p(name: &str) -> Expr {
    Expr::param(name)
}

#[test]
fn pythagorean_identity_is_zero() {
    let e = theta().sin() * theta().sin() + theta().cos() * theta().cos() - 1;
    assert!(e.is_zero());
    assert_eq!(e, Expr::zero(), "zero is literally the empty polynomial");
}

#[test]
fn the_two_forms_of_the_precession_momentum_agree() {
    let (a, c) = (p("A"), p("C"));
    let psi_dot = Expr::coord("psi", 1);
    let s2 = theta().sin() * theta().sin();
    let c2 = theta().cos() * theta().cos();
    let lhs = (&a * &s2 + &c * &c2) * &psi_dot;
    let rhs = &a * &psi_dot + (&c - &a) * &psi_dot * &c2;
    assert!((lhs - rhs).is_zero());
}

#[test]
fn sine_of_a_sum_expands() {
    let (psi, phi) = (Expr::coord("psi", 0), Expr::coord("phi", 0));
    let lhs = (&psi + &phi).sin();
    let rhs = psi.sin() * phi.cos() + psi.cos() * phi.sin();
    assert!(lhs.equals(&rhs));
    assert_eq!(lhs.numerator().terms().len(), 2);
}

#[test]
fn a_quotient_survives_and_compares_in_any_order() {
    let phi_dot = Expr::coord("phi", 1);
    let lhs = (p("m") * p("g") * p("l"))
        .div(&(p("C") * &phi_dot))
        .unwrap();
    let rhs = (p("g") * p("l") * p("m"))
        .div(&(&phi_dot * p("C")))
        .unwrap();
    assert_eq!(lhs, rhs);
    assert!(!lhs.is_zero());
    assert!(lhs.mentions(&Symbol::coord("phi", 1)));
}

#[test]
fn big_coefficients_do_not_overflow() {
    let x = p("x") * Expr::int(i64::MAX);
    let y = (&x * &x * &x).scale(&Rational::new(3.into(), 7.into()));
    let back = y.div(&(&x * &x)).unwrap().div(&x).unwrap();
    assert_eq!(back, Expr::frac(3, 7));
}

#[test]
fn a_polynomial_denominator_cancels_when_it_divides() {
    let (x, y) = (p("x"), p("y"));
    let num = &x * &x - &y * &y;
    let q = num.div(&(&x + &y)).unwrap();
    assert!(q.is_polynomial(), "{q}");
    assert!(q.equals(&(&x - &y)));
}

#[test]
fn sin_squared_denominator_cancels_against_sines() {
    let s = theta().sin();
    let q = (s.clone() * s.clone() * p("A"))
        .div(&(Expr::one() - theta().cos() * theta().cos()))
        .unwrap();
    assert_eq!(q, p("A"));
    let r = s.div(&(&s * &s)).unwrap();
    assert_eq!(r.denominator().len(), 1, "{r}");
    assert!((r * theta().sin() - 1).is_zero());
}

#[test]
fn sqrt_squared_is_its_radicand() {
    let e = p("C") * p("C") + p("A");
    let r = e.sqrt();
    assert!((&r * &r - &e).is_zero());
    assert_eq!(Expr::int(9).sqrt(), Expr::int(3));
}

#[test]
fn division_by_zero_is_refused() {
    assert!(p("A")
        .div(&(theta().sin() * theta().sin() + theta().cos() * theta().cos() - 1))
        .is_none());
}

#[test]
fn linear_split_extracts_the_mass_matrix_row() {
    let (a, c) = (p("A"), p("C"));
    let th = theta();
    let e =
        &a * Expr::coord("theta", 2) + &c * Expr::coord("phi", 2) * th.cos() - p("m") * th.sin();
    let vars = [Symbol::coord("theta", 2), Symbol::coord("phi", 2)];
    let (coefs, rest) = e.linear_split(&vars).unwrap();
    assert_eq!(coefs[0], a);
    assert!(coefs[1].equals(&(&c * th.cos())));
    assert!(rest.equals(&-(p("m") * th.sin())));
    assert!((Expr::coord("theta", 2) * Expr::coord("theta", 2))
        .linear_split(&vars)
        .is_none());
}

#[test]
fn partial_derivatives_hold_other_symbols_fixed() {
    let th = theta();
    let t = p("A") * Expr::coord("theta", 1) * Expr::coord("theta", 1) * th.sin();
    let d = t.partial(&Symbol::coord("theta", 1));
    assert!(d.equals(&(p("A") * Expr::coord("theta", 1) * th.sin() * 2)));
    let d0 = t.partial(&Symbol::coord("theta", 0));
    assert!(d0.equals(&(p("A") * Expr::coord("theta", 1) * Expr::coord("theta", 1) * th.cos())));
}

#[test]
fn a_determinant_factors_into_sin_squared() {
    let det = p("A") * p("A") * p("C") * theta().sin() * theta().sin();
    let f = det.factored();
    assert_eq!(f.factors.len(), 1, "{:?}", f.factors);
    assert_eq!(f.factors[0].1, 2);
    assert_eq!(Expr::from_poly(f.factors[0].0.clone()), theta().sin());
}

#[test]
fn constant_factors_are_dropped_from_an_integral() {
    let e = p("C") * (Expr::coord("psi", 1) * theta().cos() + Expr::coord("phi", 1));
    let i = e.without_constant_factors();
    assert!(i.equals(&(Expr::coord("psi", 1) * theta().cos() + Expr::coord("phi", 1))));
}

#[test]
fn the_heavy_top_mass_matrix_solves_exactly() {
    let (a, c) = (p("A"), p("C"));
    let (s, co) = (theta().sin(), theta().cos());
    let m = vec![
        vec![&a * &s * &s + &c * &co * &co, Expr::zero(), &c * &co],
        vec![Expr::zero(), a.clone(), Expr::zero()],
        vec![&c * &co, Expr::zero(), c.clone()],
    ];
    let det = eom_cas::determinant(&m);
    assert!(det.equals(&(&a * &a * &c * &s * &s)));
    let b = vec![p("x"), p("y"), p("z")];
    let x = eom_cas::solve_linear(&m, &b).unwrap();
    for (row, bi) in m.iter().zip(&b) {
        let lhs: Expr = row.iter().zip(&x).map(|(mij, xj)| mij * xj).sum();
        assert!(lhs.equals(bi), "{lhs} != {bi}");
    }
    let singular = vec![vec![a.clone(), a.clone()], vec![c.clone(), c.clone()]];
    assert!(eom_cas::solve_linear(&singular, &[p("x"), p("y")]).is_err());
}
