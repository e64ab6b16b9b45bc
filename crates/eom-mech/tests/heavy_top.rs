//! The heavy top's derivation equals the reference results exactly.

mod common;

use common::{heavy_top, p};
use eom_cas::{Expr, Symbol};
use eom_mech::integrals::Origin;

fn d(n: &str, k: u32) -> Expr {
    Expr::coord(n, k)
}
fn th() -> Expr {
    d("theta", 0)
}

#[test]
fn equations_of_motion_match_the_exam() {
    let model = heavy_top();
    let der = eom_mech::derive(&model).unwrap();
    let tree = &model.tree;
    let names: Vec<&str> = der
        .equations
        .iter()
        .map(|e| tree.unit_vector_name(e.axis))
        .collect();
    assert_eq!(names, ["z0", "u", "z1"]);
    let (s, c) = (th().sin(), th().cos());
    // (2) A θ̈ + (C − A) ψ̇² sin θ cos θ + C ψ̇ φ̇ sin θ = m g l sin θ
    let eq2 = &der.equations[1];
    let expected = p("A") * d("theta", 2)
        + (p("C") - p("A")) * d("psi", 1) * d("psi", 1) * &s * &c
        + p("C") * d("psi", 1) * d("phi", 1) * &s;
    assert!(eq2.dynamic.equals(&expected), "{}", eq2.dynamic);
    assert!(eq2.actions.equals(&(p("m") * p("g") * p("l") * &s)));
    // integrals (1), (3) and the energy
    let first: Vec<&Origin> = der.integrals.iter().map(|i| &i.origin).collect();
    assert_eq!(first.len(), 3, "{first:?}");
    assert!(der.integrals.iter().all(|i| i.verified));
    let one = (p("A") * &s * &s + p("C") * &c * &c) * d("psi", 1) + p("C") * d("phi", 1) * &c;
    assert!(der.integrals[0].expression.equals(&one));
    let three = d("psi", 1) * &c + d("phi", 1);
    assert!(
        der.integrals[1].expression.equals(&three),
        "{}",
        der.integrals[1].expression
    );
    let energy = (p("A") * (d("theta", 1) * d("theta", 1) + d("psi", 1) * d("psi", 1) * &s * &s)
        + p("C") * (d("psi", 1) * &c + d("phi", 1)) * (d("psi", 1) * &c + d("phi", 1)))
        * Expr::frac(1, 2)
        + p("m") * p("g") * p("l") * &c;
    assert!(der.integrals[2].expression.equals(&energy));
    assert!(der.lagrange.agrees);
}

#[test]
fn reactions_have_the_factor_m() {
    let der = eom_mech::derive(&heavy_top()).unwrap();
    let (s, c) = (th().sin(), th().cos());
    let ml = p("m") * p("l");
    let f_u = &ml * (d("psi", 2) * &s + d("psi", 1) * d("theta", 1) * &c * 2);
    let f_v = &ml
        * (d("psi", 1) * d("psi", 1) * &s - d("theta", 2) * &c
            + d("theta", 1) * d("theta", 1) * &s);
    let n = p("m") * p("g") - &ml * (d("theta", 2) * &s + d("theta", 1) * d("theta", 1) * &c);
    assert!(der.unknown(&Symbol::unknown("F_u")).unwrap().equals(&f_u));
    assert!(der.unknown(&Symbol::unknown("F_v")).unwrap().equals(&f_v));
    assert!(der.unknown(&Symbol::unknown("N")).unwrap().equals(&n));
}

#[test]
fn gyroscopic_approximation_gives_the_exam_precession() {
    let der = eom_mech::derive(&heavy_top()).unwrap();
    let approx = &der.approximations[0];
    let sol: Vec<String> = approx
        .solution
        .iter()
        .map(|(s, v)| format!("{s} = {v}"))
        .collect();
    assert_eq!(sol.len(), 3, "{sol:?}");
    let find = |s: Symbol| {
        approx
            .solution
            .iter()
            .find(|(x, _)| *x == s)
            .map(|(_, v)| v.clone())
            .unwrap()
    };
    assert!(find(Symbol::coord("phi", 1)).equals(&Expr::symbol(Symbol::initial("phi", 1))));
    assert!(find(Symbol::coord("theta", 0)).equals(&Expr::symbol(Symbol::initial("theta", 0))));
    let rate = (p("m") * p("g") * p("l"))
        .div(&(p("C") * Expr::symbol(Symbol::initial("phi", 1))))
        .unwrap();
    assert!(find(Symbol::coord("psi", 1)).equals(&rate), "{sol:?}");
    let assumed: Vec<String> = approx.assumptions.iter().map(|a| a.to_string()).collect();
    assert_eq!(assumed.len(), 2, "{assumed:?}");
}

#[test]
fn steady_precession_and_its_slow_root() {
    let der = eom_mech::derive(&heavy_top()).unwrap();
    let steady = &der.steady_motions[0];
    let c = th().cos();
    let relation = (p("C") - p("A")) * &c * d("psi", 1) * d("psi", 1)
        + p("C") * d("phi", 1) * d("psi", 1)
        - p("m") * p("g") * p("l");
    let ratio = steady.relation.div(&relation).unwrap();
    assert!(
        ratio.is_constant() && ratio.as_rational().is_some(),
        "{}",
        steady.relation
    );
    let (x, root) = steady.slow_root.clone().unwrap();
    assert_eq!(x, Symbol::coord("psi", 1));
    let disc = p("C") * p("C") * d("phi", 1) * d("phi", 1)
        + (p("C") - p("A")) * p("m") * p("g") * p("l") * &c * 4;
    let expected = (p("m") * p("g") * p("l") * 2)
        .div(&(p("C") * d("phi", 1) + disc.sqrt()))
        .unwrap();
    assert!(root.equals(&expected), "{root}");
}

#[test]
fn solved_form_is_singular_at_theta_zero_and_pi() {
    let der = eom_mech::derive(&heavy_top()).unwrap();
    let sing = &der.solved.singularities();
    assert_eq!(sing.len(), 1, "{sing:?}");
    assert!(sing[0].factor.equals(&th().sin()));
    assert!(der.solved.accelerations().is_some());
}
