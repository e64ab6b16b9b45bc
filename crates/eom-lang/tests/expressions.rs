//! Expressions mean what the language says: precedence, exact numbers,
//! primes, reserved names, the zero vector, calls and derived quantities.

use eom_lang::model::*;
use eom_lang::syntax::{ExprKind, StatementKind};
use eom_lang::units::Dimension;
use eom_lang::ErrorCode;
use num_rational::BigRational;

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

/// The heavy top with extra lines.
fn top_plus(extra: &str) -> Result<Model, eom_lang::Diagnostics> {
    eom_lang::load("m", format!("{HEAVY_TOP}{extra}\n").as_bytes())
}

fn last_check(extra: &str) -> Check {
    let model = top_plus(extra).unwrap_or_else(|e| panic!("{}", e.render()));
    model.checks.last().expect("a check").clone()
}

fn sides(check: &Check) -> (&Expr, &Expr) {
    match &check.kind {
        CheckKind::Quantity { left, right } | CheckKind::Equation { left, right } => (left, right),
        CheckKind::Integral { .. } | CheckKind::Malformed { .. } => panic!("not a two-sided check"),
    }
}

/// The syntax of the expression `text` (as the right side of a check).
fn syntax_of(text: &str) -> eom_lang::syntax::Expr {
    let tree = eom_lang::parse(format!("check x = {text}").as_bytes()).expect("parses");
    match &tree.statements[0].kind {
        StatementKind::Check { right, .. } => right.clone(),
        other => panic!("{other:?}"),
    }
}

/// A compact prefix rendering of the syntax tree, to assert its shape.
fn shape(expr: &eom_lang::syntax::Expr) -> String {
    let list = |items: &[(bool, eom_lang::syntax::Expr)], yes: &str, no: &str| {
        items
            .iter()
            .map(|(flag, e)| format!("{}{}", if *flag { yes } else { no }, shape(e)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    match &expr.kind {
        ExprKind::Number { value, .. } => value.to_string(),
        ExprKind::Variable(v) => format!(
            "{}{}{}",
            v.name,
            "'".repeat(v.primes as usize),
            if v.initial { "_0" } else { "" }
        ),
        ExprKind::Call {
            function,
            point,
            args,
        } => {
            format!(
                "{}({}{})",
                function.text,
                point
                    .as_ref()
                    .map(|p| format!("{}; ", shape(p)))
                    .unwrap_or_default(),
                args.iter().map(shape).collect::<Vec<_>>().join(", ")
            )
        }
        ExprKind::All => "all".to_string(),
        ExprKind::Negate(inner) => format!("(neg {})", shape(inner)),
        ExprKind::Sum(terms) => format!("(+ {})", list(terms, "-", "")),
        ExprKind::Product(factors) => format!("(* {})", list(factors, "/", "")),
        ExprKind::Power(base, exponent) => format!("(^ {} {})", shape(base), shape(exponent)),
    }
}

#[test]
fn precedence() {
    assert_eq!(shape(&syntax_of("-x^2")), "(neg (^ x 2))");
    assert_eq!(shape(&syntax_of("a^b^c")), "(^ a (^ b c))");
    assert_eq!(
        shape(&syntax_of("a + b*c - d/e")),
        "(+ a (* b c) -(* d /e))"
    );
    assert_eq!(shape(&syntax_of("2^-1*3")), "(* (^ 2 (neg 1)) 3)");
    assert_eq!(shape(&syntax_of("a^-b^c")), "(^ a (neg (^ b c)))");
    assert_eq!(shape(&syntax_of("-a*b")), "(* (neg a) b)");
    assert_eq!(shape(&syntax_of("(a + b)*c")), "(* (+ a b) c)");
    assert_eq!(shape(&syntax_of("x^(1/2)")), "(^ x (* 1 /2))");
    assert_eq!(shape(&syntax_of("sin(theta)^2")), "(^ sin(theta) 2)");
    assert_eq!(shape(&syntax_of("a - -b")), "(+ a -(neg b))");
}

#[test]
fn names_with_primes_and_initial_values() {
    assert_eq!(
        shape(&syntax_of("psi'' + theta'_0 + theta_0")),
        "(+ psi'' theta'_0 theta_0)"
    );
    let check = last_check("check equation psi'' + theta'_0*theta_0/t + pi/t/t = 0");
    let (left, _) = sides(&check);
    let Node::Sum(terms) = &left.node else {
        panic!()
    };
    assert!(matches!(
        terms[0].1.node,
        Node::Coordinate {
            id: CoordinateId(0),
            derivative: 2
        }
    ));
    let Node::Product(factors) = &terms[1].1.node else {
        panic!()
    };
    assert!(matches!(
        factors[0].1.node,
        Node::InitialValue {
            id: CoordinateId(1),
            derivative: 1
        }
    ));
    assert!(matches!(
        factors[1].1.node,
        Node::InitialValue {
            id: CoordinateId(1),
            derivative: 0
        }
    ));
    let Node::Product(factors) = &terms[2].1.node else {
        panic!()
    };
    assert!(matches!(factors[0].1.node, Node::Pi));
    assert!(matches!(
        factors[1],
        (
            true,
            Expr {
                node: Node::Time,
                ..
            }
        )
    ));
    assert_eq!(left.dimension, Some(Dimension::new(0, 0, -2)));
    // psi'' is 1/s², and the sum is not homogeneous here: inside a check
    // that is a check that fails (issue 18), saying where, not an input
    // error; elsewhere it is an input error.
    let CheckKind::Malformed { reason } = last_check("check integral psi'' + t").kind else {
        panic!("a malformed check")
    };
    assert!(reason.contains("a dimension error at `t`"), "{reason}");
    assert!(top_plus("force push at G = (psi'' + t)*m*l*z0").is_err());
}

#[test]
fn numbers_are_exact() {
    let expr = syntax_of("1.2e-3");
    assert_eq!(
        expr.as_literal(),
        Some(BigRational::new(3.into(), 2500.into()))
    );
    let expr = syntax_of("0.000001");
    assert_eq!(
        expr.as_literal(),
        Some(BigRational::new(1.into(), 1_000_000.into()))
    );
    let expr = syntax_of("-12");
    assert_eq!(
        expr.as_literal(),
        Some(BigRational::from_integer((-12).into()))
    );
}

#[test]
fn literal_zero_is_the_zero_vector_where_a_vector_is_expected() {
    let model = top_plus("force F at G = 0").expect("checks");
    assert_eq!(model.forces[0].vector.kind, ValueKind::Vector);
    let check = last_check("check v(O) = 0");
    let (left, right) = sides(&check);
    assert_eq!(
        (left.kind, right.kind),
        (ValueKind::Vector, ValueKind::Vector)
    );
    // A non-zero number is a scalar, and a vector slot rejects it.
    let errors = top_plus("force F at G = 1").unwrap_err();
    assert_eq!(errors.codes(), [ErrorCode::TypeMismatch]);
}

#[test]
fn dot_and_cross() {
    let check = last_check("check dot(H(O), z0) = dot(cross(z1, u), w)*A*psi'");
    let (left, right) = sides(&check);
    assert_eq!(left.kind, ValueKind::Scalar);
    assert_eq!(left.dimension, Some(Dimension::new(1, 2, -1)));
    assert_eq!(right.dimension, Some(Dimension::new(1, 2, -1)));
    assert!(matches!(left.node, Node::Function(Function::Dot, _)));
}

#[test]
fn derived_quantities_resolve_their_argument() {
    let model = top_plus(
        "check omega(1) = psi'*z0 + theta'*u + phi'*z1\ncheck a(G) = alpha(b)*l\ncheck integral T(1) + V(1)\ncheck p(1) = m*v(G)\ncheck D(O) = D(O)",
    )
    .expect("checks");
    let derived: Vec<Derived> = model
        .checks
        .iter()
        .filter_map(|c| match &c.kind {
            CheckKind::Quantity { left, .. } => match &left.node {
                Node::Derived(d) => Some(d.clone()),
                _ => None,
            },
            _ => None,
        })
        .collect();
    let g = model.point("G").unwrap();
    let o = model.point("O").unwrap();
    assert_eq!(
        derived,
        [
            Derived::AngularVelocity(FrameId(3)),
            Derived::Acceleration(g),
            Derived::LinearMomentum(BodySet::Some(vec![BodyId(0)])),
            Derived::DynamicMoment(o, BodySet::All)
        ]
    );
    assert_eq!(
        model.checks[0].text,
        "check omega(1) = psi'*z0 + theta'*u + phi'*z1"
    );
}

#[test]
fn a_dimension_mismatch_between_check_sides_is_not_an_input_error() {
    // The exam's printed reaction lacks the factor m: the check fails later,
    // with each side's dimension at hand.
    let check = last_check("check F_u = l*(psi''*sin(theta) + 2*psi'*theta'*cos(theta))");
    let (left, right) = sides(&check);
    assert_eq!(left.dimension, Some(Dimension::force()));
    assert_eq!(right.dimension, Some(Dimension::acceleration()));
}

#[test]
fn statement_order_is_free() {
    let mut lines: Vec<&str> = HEAVY_TOP.lines().collect();
    lines.reverse();
    let reversed = lines.join("\n");
    // The body block must stay in order; reverse around it.
    let reversed = reversed.replace(
        "}\n  inertia at O in 1 = diag(A, A, C)     # axisymmetric about z1\n  center G = O + l*z1\n  mass m\nbody 1 {",
        "body 1 {\n  mass m\n  center G = O + l*z1\n  inertia at O in 1 = diag(A, A, C)\n}",
    );
    let model = eom_lang::load("reversed", reversed.as_bytes())
        .unwrap_or_else(|e| panic!("{}", e.render()));
    assert_eq!(model.frames.len(), 4);
    assert_eq!(model.frames[3].name, "1");
}

#[test]
fn models_without_units_skip_unit_checks() {
    let source = "referential 0 (x0, y0, z0)\ncoordinates q\nparameters m, l\nframe 1 (x1, y1, z0) = rotate 0 by q about z0\npoint O fixed in 0\nbody 1 {\n mass m\n center G = O + l*x1\n inertia at G in 1 = diag(m*l^2, m*l^2, 0)\n}\n";
    let model = eom_lang::load("m", source.as_bytes()).unwrap_or_else(|e| panic!("{}", e.render()));
    assert!(!model.units_given);
    assert!(model.parameters.iter().all(|p| p.dimension.is_none()));
    assert!(model.bodies[0].mass.dimension.is_none());
}

#[test]
fn a_full_inertia_matrix_may_span_lines() {
    let source = HEAVY_TOP.replace(
        "diag(A, A, C)",
        "[[A, 0, 0],\n                       [0, A, 0],   # symmetric\n                       [0, 0, C]]",
    );
    let model = eom_lang::load("m", source.as_bytes()).unwrap_or_else(|e| panic!("{}", e.render()));
    assert!(!model.bodies[0].inertia.as_ref().unwrap().diagonal);
}
