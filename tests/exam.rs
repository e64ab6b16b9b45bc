//! The exam's results (its printed solution, questions 1 to 5) equal the derived
//! ones exactly: each comparison is a canonical zero test, not a string
//! comparison, so it holds whatever the presentation.

use eom_cas::{Expr, Symbol};
use eom_frames::Vector;
use eom_tests::{derive_text, heavy_top_text};

fn p(n: &str) -> Expr {
    Expr::param(n)
}
fn d(n: &str, k: u32) -> Expr {
    Expr::coord(n, k)
}
fn s() -> Expr {
    d("theta", 0).sin()
}
fn c() -> Expr {
    d("theta", 0).cos()
}

struct Top {
    d: eom_mech::Derivation,
}

impl Top {
    fn new() -> Top {
        Top {
            d: derive_text("heavy_top.eom", &heavy_top_text()),
        }
    }
    fn vector(&self, terms: &[(&str, Expr)]) -> Vector {
        let tree = &self.d.model.tree;
        Vector::from_terms(
            terms
                .iter()
                .map(|(n, e)| (tree.unit_vector(n).unwrap(), e.clone())),
        )
    }
    fn same(&self, a: &Vector, b: &Vector) -> bool {
        a.equals(b, &self.d.model.tree)
    }
    fn frame(&self, n: &str) -> eom_frames::FrameId {
        self.d.model.tree.frame(n).unwrap()
    }
}

#[test]
fn question_1_angular_velocities() {
    let t = Top::new();
    let omegas = &t.d.kinematics.angular_velocities;
    let omega = |f: &str| {
        omegas
            .iter()
            .find(|(id, _)| *id == t.frame(f))
            .unwrap()
            .1
            .clone()
    };
    assert!(t.same(&omega("a"), &t.vector(&[("z0", d("psi", 1))])));
    assert!(t.same(
        &omega("b"),
        &t.vector(&[("z0", d("psi", 1)), ("u", d("theta", 1))])
    ));
    let w1 = t.vector(&[
        ("z0", d("psi", 1)),
        ("u", d("theta", 1)),
        ("z1", d("phi", 1)),
    ]);
    assert!(
        omega("1").same_terms(&w1),
        "kept on the rotation axes as the exam writes it"
    );
}

#[test]
fn question_1_derivatives_of_unit_vectors_in_the_mixed_basis() {
    let t = Top::new();
    let tree = &t.d.model.tree;
    let derivative = |n: &str| {
        let e = tree.unit_vector(n).unwrap();
        t.d.kinematics
            .unit_vector_derivatives
            .iter()
            .find(|(u, _)| *u == e)
            .unwrap()
            .1
            .clone()
    };
    assert!(derivative("u").same_terms(&t.vector(&[("v", d("psi", 1))])));
    let dw = t.vector(&[("u", -(d("psi", 1) * c())), ("z1", d("theta", 1))]);
    assert!(derivative("w").same_terms(&dw));
    let dz1 = t.vector(&[("u", d("psi", 1) * s()), ("w", -d("theta", 1))]);
    assert!(derivative("z1").same_terms(&dz1));
}

#[test]
fn question_1_velocity_and_acceleration_of_g() {
    let t = Top::new();
    let l = p("l");
    let v = t.vector(&[("u", &l * d("psi", 1) * s()), ("w", -(&l * d("theta", 1)))]);
    assert!(t.d.kinematics.center_velocity.same_terms(&v));
    let a = t.vector(&[
        (
            "u",
            &l * (d("psi", 2) * s() + d("psi", 1) * d("theta", 1) * c() * 2),
        ),
        ("v", &l * d("psi", 1) * d("psi", 1) * s()),
        ("w", -(&l * d("theta", 2))),
        ("z1", -(&l * d("theta", 1) * d("theta", 1))),
    ]);
    assert!(
        t.d.kinematics.center_acceleration.same_terms(&a),
        "a_G in the mixed basis u, v, w, z1"
    );
    let at_o = &t.d.kinematics.kinematic_screws[0];
    assert_eq!(at_o.point, "O");
    assert!(at_o.moment.is_zero(&t.d.model.tree));
}

#[test]
fn question_2_kinetic_screw() {
    let t = Top::new();
    let h = t.vector(&[
        ("u", p("A") * d("theta", 1)),
        ("w", p("A") * d("psi", 1) * s()),
        ("z1", p("C") * (d("psi", 1) * c() + d("phi", 1))),
    ]);
    assert!(
        t.d.kinetics.kinetic_screw.moment.same_terms(&h),
        "H_O on b = (u, w, z1)"
    );
    assert_eq!(
        t.d.kinetics.inertia.frame,
        t.frame("b"),
        "the inertia moves to basis b: phi never appears"
    );
    let mv = t.d.kinematics.center_velocity.scale(&p("m"));
    assert!(t.same(&t.d.kinetics.kinetic_screw.resultant, &mv));
}

#[test]
fn question_3_action_screw() {
    let t = Top::new();
    let r = t.vector(&[
        ("z0", Expr::unknown("N") - p("m") * p("g")),
        ("u", Expr::unknown("F_u")),
        ("v", Expr::unknown("F_v")),
    ]);
    assert!(t.d.action_screw.resultant.same_terms(&r));
    let m = t.vector(&[("u", p("m") * p("g") * p("l") * s())]);
    assert!(t.same(&t.d.action_screw.moment, &m));
}

#[test]
fn question_4_equations_and_first_integrals() {
    let t = Top::new();
    let (a, cc) = (p("A"), p("C"));
    let e2 = &t.d.equations[1];
    let lhs = &a * d("theta", 2)
        + (&cc - &a) * d("psi", 1) * d("psi", 1) * s() * c()
        + &cc * d("psi", 1) * d("phi", 1) * s();
    assert!(e2.dynamic.equals(&lhs));
    assert!(e2.actions.equals(&(p("m") * p("g") * p("l") * s())));
    let one = (&a * s() * s() + &cc * c() * c()) * d("psi", 1) + &cc * d("phi", 1) * c();
    let three = d("psi", 1) * c() + d("phi", 1);
    let energy = (&a * (d("theta", 1) * d("theta", 1) + d("psi", 1) * d("psi", 1) * s() * s())
        + &cc * (d("psi", 1) * c() + d("phi", 1)) * (d("psi", 1) * c() + d("phi", 1)))
        * Expr::frac(1, 2)
        + p("m") * p("g") * p("l") * c();
    let found: Vec<&Expr> = t.d.integrals.iter().map(|i| &i.expression).collect();
    for expected in [&one, &three, &energy] {
        assert!(
            found.iter().any(|f| f.equals(expected)),
            "missing integral {expected}"
        );
    }
    assert!(t.d.integrals.iter().all(|i| i.verified));
}

#[test]
fn question_4_reactions_carry_the_factor_m() {
    let t = Top::new();
    let ml = p("m") * p("l");
    let f_u = &ml * (d("psi", 2) * s() + d("psi", 1) * d("theta", 1) * c() * 2);
    let f_v = &ml
        * (d("psi", 1) * d("psi", 1) * s() - d("theta", 2) * c()
            + d("theta", 1) * d("theta", 1) * s());
    let n = p("m") * p("g") - &ml * (d("theta", 2) * s() + d("theta", 1) * d("theta", 1) * c());
    assert!(t.d.unknown(&Symbol::unknown("F_u")).unwrap().equals(&f_u));
    assert!(t.d.unknown(&Symbol::unknown("F_v")).unwrap().equals(&f_v));
    assert!(t.d.unknown(&Symbol::unknown("N")).unwrap().equals(&n));
}

#[test]
fn the_exams_reaction_without_m_fails_with_a_dimension_diagnosis() {
    let text = heavy_top_text()
        + "\ncheck F_u = l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))\n"
        + "check F_u = m*l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))\n";
    let d = derive_text("heavy_top_checks.eom", &text);
    let exam = &d.checks[d.checks.len() - 2];
    assert!(!exam.holds);
    let reason = exam.reason.as_deref().unwrap();
    assert!(reason.contains("kg"), "{reason}");
    assert!(reason.contains("missing"), "{reason}");
    assert!(d.checks[d.checks.len() - 1].holds);
}

#[test]
fn question_5_gyroscopic_approximation() {
    let t = Top::new();
    let approx = &t.d.approximations[0];
    let solved = |x: Symbol| {
        approx
            .solution
            .iter()
            .find(|(s, _)| *s == x)
            .map(|(_, v)| v.clone())
            .unwrap()
    };
    let phi0 = Expr::symbol(Symbol::initial("phi", 1));
    assert!(solved(Symbol::coord("phi", 1)).equals(&phi0));
    assert!(solved(Symbol::coord("theta", 0)).equals(&Expr::symbol(Symbol::initial("theta", 0))));
    let rate = (p("m") * p("g") * p("l")).div(&(p("C") * &phi0)).unwrap();
    assert!(solved(Symbol::coord("psi", 1)).equals(&rate));
    let assumed = &approx.assumptions;
    assert!(
        assumed.iter().any(|a| a.equals(&phi0)),
        "phi'_0 != 0 is stated"
    );
    let sin0 = Expr::symbol(Symbol::initial("theta", 0)).sin();
    assert!(
        assumed.iter().any(|a| a.equals(&sin0)),
        "sin(theta_0) != 0 is stated"
    );
    let tree = &t.d.model.tree;
    let basis: Vec<&str> = approx
        .equations
        .iter()
        .map(|e| tree.unit_vector_name(e.axis))
        .collect();
    assert_eq!(
        basis,
        ["u", "w", "z1"],
        "resolved on the basis the approximation lives in"
    );
}

#[test]
fn beyond_the_exam_steady_precession_slow_root() {
    let t = Top::new();
    let steady = &t.d.steady_motions[0];
    let (_, root) = steady.slow_root.clone().unwrap();
    let disc = p("C") * p("C") * d("phi", 1) * d("phi", 1)
        + (p("C") - p("A")) * p("m") * p("g") * p("l") * c() * 4;
    let expected = (p("m") * p("g") * p("l") * 2)
        .div(&(p("C") * d("phi", 1) + disc.sqrt()))
        .unwrap();
    assert!(root.equals(&expected));
}
