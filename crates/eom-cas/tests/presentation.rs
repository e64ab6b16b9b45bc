//! The presenter gives back the exam's printed forms from the expanded
//! canonical forms, as shape trees (no printer involved).

use eom_cas::present::{Presenter, Shape, StopReason, SymbolOrder};
use eom_cas::{Expr, Symbol};

fn presenter() -> Presenter {
    Presenter::new(SymbolOrder::new([
        "psi", "theta", "phi", "m", "g", "l", "A", "C", "N", "F_u", "F_v",
    ]))
}

fn theta() -> Expr {
    Expr::coord("theta", 0)
}
fn p(n: &str) -> Expr {
    Expr::param(n)
}
fn d(n: &str, k: u32) -> Expr {
    Expr::coord(n, k)
}

fn sin_t() -> Shape {
    Shape::Sin(Box::new(Shape::coord("theta", 0)))
}
fn cos_t() -> Shape {
    Shape::Cos(Box::new(Shape::coord("theta", 0)))
}
fn prod(v: Vec<Shape>) -> Shape {
    Shape::Product(v)
}
fn sum(v: Vec<Shape>) -> Shape {
    Shape::Sum(v)
}
fn neg(s: Shape) -> Shape {
    Shape::Neg(Box::new(s))
}

/// The precession momentum, fed as A ψ̇ + (C − A) ψ̇ cos²θ + C φ̇ cos θ.
#[test]
fn precession_momentum_reads_as_the_exam_prints_it() {
    let c2 = theta().cos() * theta().cos();
    let e = p("A") * d("psi", 1)
        + (p("C") - p("A")) * d("psi", 1) * c2
        + p("C") * d("phi", 1) * theta().cos();
    let got = presenter().present(&e);
    let expected = sum(vec![
        prod(vec![
            sum(vec![
                prod(vec![Shape::param("A"), sin_t().pow(2)]),
                prod(vec![Shape::param("C"), cos_t().pow(2)]),
            ]),
            Shape::coord("psi", 1),
        ]),
        prod(vec![Shape::param("C"), Shape::coord("phi", 1), cos_t()]),
    ]);
    assert_eq!(got.shape, expected, "got {}", got.shape);
    assert_eq!(
        got.shape.to_string(),
        "(A*sin(theta)^2 + C*cos(theta)^2)*psi' + C*phi'*cos(theta)"
    );
    assert!(got.shape.value().unwrap().equals(&e));
    assert_ne!(got.report.stop_reason, StopReason::TimeLimit);
}

/// The nutation equation, all on one side, fed fully expanded.
#[test]
fn nutation_equation_reads_as_the_exam_prints_it() {
    let (s, c) = (theta().sin(), theta().cos());
    let e = p("A") * d("theta", 2) + p("C") * d("psi", 1) * d("psi", 1) * &s * &c
        - p("A") * d("psi", 1) * d("psi", 1) * &s * &c
        + p("C") * d("psi", 1) * d("phi", 1) * &s
        - p("m") * p("g") * p("l") * &s;
    let got = presenter().present(&e);
    let expected = sum(vec![
        prod(vec![Shape::param("A"), Shape::coord("theta", 2)]),
        prod(vec![
            sum(vec![Shape::param("C"), neg(Shape::param("A"))]),
            Shape::coord("psi", 1).pow(2),
            sin_t(),
            cos_t(),
        ]),
        prod(vec![
            Shape::param("C"),
            Shape::coord("psi", 1),
            Shape::coord("phi", 1),
            sin_t(),
        ]),
        neg(prod(vec![
            Shape::param("m"),
            Shape::param("g"),
            Shape::param("l"),
            sin_t(),
        ])),
    ]);
    assert_eq!(got.shape, expected, "got {}", got.shape);
}

#[test]
fn spin_integral_reads_as_the_exam_prints_it() {
    let e = d("phi", 1) + d("psi", 1) * theta().cos();
    let got = presenter().present(&e);
    let expected = sum(vec![
        prod(vec![Shape::coord("psi", 1), cos_t()]),
        Shape::coord("phi", 1),
    ]);
    assert_eq!(got.shape, expected, "got {}", got.shape);
}

#[test]
fn a_constant_factor_common_to_all_terms_is_pulled_out() {
    let e = p("l") * d("psi", 2) * theta().sin()
        + p("l") * d("psi", 1) * d("theta", 1) * theta().cos() * 2;
    let got = presenter().present(&e);
    assert_eq!(
        got.shape.to_string(),
        "l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))"
    );
}

#[test]
fn a_quotient_keeps_its_denominator() {
    let e = (p("m") * p("g") * p("l"))
        .div(&(p("C") * Expr::symbol(Symbol::initial("phi", 1))))
        .unwrap();
    let got = presenter().present(&e);
    assert_eq!(got.shape.to_string(), "m*g*l/(C*phi'_0)");
}

#[test]
fn a_sum_starts_with_a_positive_term() {
    let got = presenter().present(&(p("C") - p("A")));
    assert_eq!(got.shape.to_string(), "C - A");
    let got = presenter().present(&(p("A") - p("C")));
    assert_eq!(got.shape.to_string(), "A - C");
}

#[test]
fn a_vector_factor_is_pulled_out_only_when_every_component_is_a_single_term() {
    let v = [
        p("l") * d("psi", 1) * theta().sin(),
        -(p("l") * d("theta", 1)),
    ];
    let (factor, rest) = presenter().common_factor(&v);
    assert_eq!(factor.unwrap().to_string(), "l");
    assert!(rest[1].equals(&-d("theta", 1)));
    let a = [
        p("l") * d("psi", 2) * theta().sin() + p("l") * d("theta", 1),
        p("l") * d("theta", 2),
    ];
    assert!(presenter().common_factor(&a).0.is_none());
}

/// A search out of time stops, says so, and the plain form (equal to the
/// input) is printed; a second request for the same expression is answered
/// from the presenter's memory with the same result.
#[test]
fn a_search_out_of_time_falls_back_to_the_plain_form() {
    use eom_cas::present::SearchLimits;
    let c2 = theta().cos() * theta().cos();
    let e = p("A") * d("psi", 1) + (p("C") - p("A")) * d("psi", 1) * c2;
    let hurried = presenter().with_limits(SearchLimits {
        time: std::time::Duration::ZERO,
        ..SearchLimits::default()
    });
    let got = hurried.present(&e);
    assert_eq!(got.report.stop_reason, StopReason::TimeLimit);
    assert!(got.shape.value().unwrap().equals(&e));
    let again = hurried.present(&e);
    assert_eq!(again.shape, got.shape);
    let unhurried = presenter().present(&e);
    assert_ne!(unhurried.report.stop_reason, StopReason::TimeLimit);
    assert_ne!(unhurried.shape, got.shape, "the search found a better form");
}

/// Terms that all come out negative share their minus sign:
/// −l ψ̇² sin²θ − l θ̇² reads −l(ψ̇² sin²θ + θ̇²).
#[test]
fn a_minus_common_to_every_group_is_pulled_out() {
    let s = theta().sin();
    let e =
        -(p("l") * d("psi", 1) * d("psi", 1) * &s * &s) - p("l") * d("theta", 1) * d("theta", 1);
    let got = presenter().present(&e);
    assert!(got.shape.is_negative(), "got {}", got.shape);
    assert!(got.shape.value().unwrap().equals(&e));
    assert_eq!(got.shape.to_string(), "-l*(psi'^2*sin(theta)^2 + theta'^2)");
}

/// One base, one power: a factored content (`b sin θ sin φ`) times a
/// cofactor presented as `sin²θ` reads `b sin³θ sin φ`, not
/// `b sin θ sin²θ sin φ`. A node limit that stops the search between the
/// factoring and the sin² = 1 − cos² rule on that class (as the default
/// one does on a large model's solved accelerations) gives the same
/// reading as an unhurried search, so the merge happens where the product
/// is built.
#[test]
fn powers_of_one_base_are_merged_into_one() {
    use eom_cas::present::SearchLimits;
    let phi = d("phi", 0);
    let sin2 = Expr::one() - theta().cos() * theta().cos();
    let x = theta().sin() * phi.sin() * &sin2;
    let e = d("psi", 1) * (p("a") * phi.cos() * phi.cos() + p("b") * &x)
        + d("theta", 1) * p("c") * &sin2;
    let order = SymbolOrder::new(["psi", "theta", "phi", "a", "b", "c"]);
    for nodes in [52, 64, 82, SearchLimits::default().nodes] {
        let limits = SearchLimits {
            nodes,
            ..SearchLimits::default()
        };
        let got = Presenter::new(order.clone())
            .with_limits(limits)
            .present(&e);
        assert!(got.shape.value().unwrap().equals(&e));
        assert_eq!(
            got.shape.to_string(),
            "(a*cos(phi)^2 + b*sin(theta)^3*sin(phi))*psi' + c*theta'*sin(theta)^2",
            "{nodes} nodes"
        );
    }
}

/// Two expressions sharing their only sum: the second finds the sum's shape
/// in the presenter's memory (no search), and reads exactly as a fresh
/// presenter prints it.
#[test]
fn a_sum_shared_by_two_expressions_is_searched_once() {
    let c2 = theta().cos() * theta().cos();
    let coefficient = p("A") + (p("C") - p("A")) * c2;
    let first = &coefficient * d("psi", 1);
    let second = &coefficient * d("phi", 1) * p("m");
    let shared = presenter();
    let searched = shared.present(&first);
    assert_ne!(searched.report.iterations, 0, "the first one searches");
    let remembered = shared.present(&second);
    assert_eq!(remembered.report.iterations, 0, "{:?}", remembered.report);
    assert!(
        matches!(&remembered.report.stop_reason, StopReason::Other(why) if why.contains("already")),
        "{:?}",
        remembered.report.stop_reason
    );
    let fresh = presenter().present(&second);
    assert_ne!(fresh.report.iterations, 0);
    assert_eq!(remembered.shape, fresh.shape);
    assert!(remembered.shape.value().unwrap().equals(&second));
}

/// A sum larger than the term limit is not searched: it is printed in the
/// plain form, and the report says how many terms it had.
#[test]
fn a_sum_over_the_term_limit_is_printed_plain() {
    use eom_cas::present::SearchLimits;
    let c2 = theta().cos() * theta().cos();
    let e = p("A") * d("psi", 1) + (p("C") - p("A")) * d("psi", 1) * c2;
    let limited = presenter().with_limits(SearchLimits {
        terms: 2,
        ..SearchLimits::default()
    });
    let got = limited.present(&e);
    assert_eq!(got.report.stop_reason, StopReason::TermLimit(3));
    assert!(got.shape.value().unwrap().equals(&e));
    assert_ne!(
        presenter().present(&e).shape,
        got.shape,
        "a search reads it better"
    );
}

/// Once a presenter's searches have built their budget of nodes, every
/// further sum is printed plain, and the report says so.
#[test]
fn a_spent_node_budget_prints_the_rest_plain() {
    use eom_cas::present::SearchLimits;
    let c2 = theta().cos() * theta().cos();
    let first = p("A") * d("psi", 1) + (p("C") - p("A")) * d("psi", 1) * c2.clone();
    let second = p("B") * d("psi", 1) + (p("C") - p("B")) * d("psi", 1) * c2;
    let frugal = presenter().with_limits(SearchLimits {
        total_nodes: 1,
        ..SearchLimits::default()
    });
    let searched = frugal.present(&first);
    assert!(searched.report.nodes > 0, "the first search runs");
    let plain = frugal.present(&second);
    assert!(matches!(plain.report.stop_reason, StopReason::BudgetSpent(n) if n >= 1));
    assert!(plain.shape.value().unwrap().equals(&second));
    assert_ne!(presenter().present(&second).shape, plain.shape);
}

/// A textbook writes ψ̇² sin θ cos θ − g sin θ/l: terms without the
/// denominator stand alone, and a fraction's rational coefficient joins
/// its numerator and denominator (3 g/(2 l), not (3/2) g/l).
#[test]
fn terms_with_their_own_denominators_stand_apart() {
    let s = theta().sin();
    let e = d("psi", 1) * d("psi", 1) * s.clone() * theta().cos()
        - Expr::frac(3, 2) * p("g") * s * p("l").recip().unwrap();
    let got = presenter().present(&e);
    assert_eq!(
        got.shape.to_string(),
        "psi'^2*sin(theta)*cos(theta) - 3*g*sin(theta)/(2*l)"
    );
    assert!(got.shape.value().unwrap().equals(&e));
}

/// (A − C) ψ̇²/A is not split into ψ̇² − C ψ̇²/A: a monomial of the motion
/// keeps one denominator.
#[test]
fn a_monomial_of_the_motion_keeps_one_denominator() {
    let s = theta().sin();
    let e = ((p("A") - p("C")) * d("psi", 1) * d("psi", 1) * s.clone() * theta().cos()
        + p("m") * p("g") * p("l") * s)
        * p("A").recip().unwrap();
    let got = presenter().present(&e);
    assert!(
        matches!(got.shape, Shape::Quotient(..)),
        "got {}",
        got.shape
    );
}
