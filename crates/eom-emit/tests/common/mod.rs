//! The exam's expressions, as the presenter shapes them from their
//! expanded canonical forms, for the printer tests.

#![allow(dead_code)]

use eom_cas::present::{Presenter, Shape, SymbolOrder};
use eom_cas::{Expr, Rational, Symbol};

/// The heavy top's reading order: coordinates, parameters, unknowns.
pub fn presenter() -> Presenter {
    Presenter::new(SymbolOrder::new([
        "psi", "theta", "phi", "m", "g", "l", "A", "C", "N", "F_u", "F_v",
    ]))
}

/// The presented shape of `e`.
pub fn present(e: &Expr) -> Shape {
    presenter().present(e).shape
}

pub fn p(name: &str) -> Expr {
    Expr::param(name)
}

pub fn d(name: &str, order: u32) -> Expr {
    Expr::coord(name, order)
}

pub fn theta() -> Expr {
    d("theta", 0)
}

fn sq(e: &Expr) -> Expr {
    e * e
}

/// (1) H(O)·z0, fed as A ψ̇ + (C − A) ψ̇ cos²θ + C φ̇ cos θ.
pub fn precession_momentum() -> Expr {
    p("A") * d("psi", 1)
        + (p("C") - p("A")) * d("psi", 1) * sq(&theta().cos())
        + p("C") * d("phi", 1) * theta().cos()
}

/// (2), left side, fully expanded.
pub fn nutation_left() -> Expr {
    let (s, c) = (theta().sin(), theta().cos());
    p("A") * d("theta", 2) + p("C") * sq(&d("psi", 1)) * &s * &c
        - p("A") * sq(&d("psi", 1)) * &s * &c
        + p("C") * d("psi", 1) * d("phi", 1) * &s
}

/// (2), right side: the gravity moment m g l sin θ.
pub fn nutation_right() -> Expr {
    p("m") * p("g") * p("l") * theta().sin()
}

/// (3): ψ̇ cos θ + φ̇, fed in the other order.
pub fn spin_integral() -> Expr {
    d("phi", 1) + d("psi", 1) * theta().cos()
}

/// The gyroscopic precession rate m g l/(C φ̇₀).
pub fn gyroscopic_rate() -> Expr {
    (p("m") * p("g") * p("l"))
        .div(&(p("C") * Expr::symbol(Symbol::initial("phi", 1))))
        .expect("a nonzero denominator")
}

/// The u, v, w, z1 components of a(G), expanded.
pub fn acceleration_components() -> [Expr; 4] {
    let (s, c) = (theta().sin(), theta().cos());
    [
        p("l") * d("psi", 2) * &s + p("l") * d("psi", 1) * d("theta", 1) * &c * 2,
        p("l") * sq(&d("psi", 1)) * &s,
        -(p("l") * d("theta", 2)),
        -(p("l") * sq(&d("theta", 1))),
    ]
}

/// The u and w components of v(G).
pub fn velocity_components() -> [Expr; 2] {
    [
        p("l") * d("psi", 1) * theta().sin(),
        -(p("l") * d("theta", 1)),
    ]
}

/// The reaction components F_u, F_v, N, expanded.
pub fn reactions() -> [Expr; 3] {
    let (s, c) = (theta().sin(), theta().cos());
    let ml = p("m") * p("l");
    [
        &ml * d("psi", 2) * &s + &ml * d("psi", 1) * d("theta", 1) * &c * 2,
        &ml * sq(&d("psi", 1)) * &s - &ml * d("theta", 2) * &c + &ml * sq(&d("theta", 1)) * &s,
        p("m") * p("g") - &ml * d("theta", 2) * &s - &ml * sq(&d("theta", 1)) * &c,
    ]
}

/// The energy integral, expanded.
pub fn energy() -> Expr {
    let (s, c) = (theta().sin(), theta().cos());
    let half = Expr::rational(Rational::new(1.into(), 2.into()));
    let spin = d("psi", 1) * &c + d("phi", 1);
    half * (p("A") * (sq(&d("theta", 1)) + sq(&d("psi", 1)) * sq(&s)) + p("C") * sq(&spin))
        + p("m") * p("g") * p("l") * c
}

/// The slow root of the steady precession:
/// 2 m g l/(C φ̇ + √(C² φ̇² + 4 (C − A) m g l cos θ)).
pub fn steady_precession() -> Expr {
    let mgl = p("m") * p("g") * p("l");
    let radicand = sq(&(p("C") * d("phi", 1))) + (p("C") - p("A")) * &mgl * theta().cos() * 4;
    let root = radicand
        .pow(&Rational::new(1.into(), 2.into()))
        .expect("a square root");
    (mgl * 2)
        .div(&(p("C") * d("phi", 1) + root))
        .expect("a nonzero denominator")
}

/// The text with every white-space character removed, to compare LaTeX
/// "up to white space".
pub fn squeeze(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// Terms of a vector joined in LaTeX: each coefficient (its sign in front
/// when negative) followed by its unit vector.
pub fn latex_vector(terms: &[(Shape, &str)]) -> String {
    let mut out = String::new();
    for (i, (coefficient, unit)) in terms.iter().enumerate() {
        let c = eom_emit::latex(coefficient);
        if i > 0 && !c.starts_with('-') {
            out.push('+');
        }
        out.push_str(&c);
        out.push_str(&eom_emit::latex_unit_vector(unit));
    }
    out
}

// ---- hand-built shapes -------------------------------------------------

pub fn sym(name: &str) -> Shape {
    Shape::param(name)
}

pub fn coord(name: &str, order: u32) -> Shape {
    Shape::coord(name, order)
}

pub fn sum(terms: Vec<Shape>) -> Shape {
    Shape::Sum(terms)
}

pub fn prod(factors: Vec<Shape>) -> Shape {
    Shape::Product(factors)
}

pub fn neg(s: Shape) -> Shape {
    Shape::Neg(Box::new(s))
}

pub fn sin(s: Shape) -> Shape {
    Shape::Sin(Box::new(s))
}

pub fn cos(s: Shape) -> Shape {
    Shape::Cos(Box::new(s))
}

pub fn pow(s: Shape, e: i32) -> Shape {
    Shape::Power(Box::new(s), e)
}

pub fn quot(n: Shape, d: Shape) -> Shape {
    Shape::Quotient(Box::new(n), Box::new(d))
}

pub fn root(s: Shape, index: u32) -> Shape {
    Shape::Root(Box::new(s), index)
}

pub fn int(i: i64) -> Shape {
    Shape::int(i)
}

pub fn frac(n: i64, d: i64) -> Shape {
    Shape::number(Rational::new(n.into(), d.into()))
}

/// A layout case: what it shows, the shape, its LaTeX, its text.
pub struct LayoutCase {
    pub what: &'static str,
    pub shape: Shape,
    pub latex: &'static str,
    pub text: &'static str,
}

fn case(what: &'static str, shape: Shape, latex: &'static str, text: &'static str) -> LayoutCase {
    LayoutCase {
        what,
        shape,
        latex,
        text,
    }
}

/// How sums, products, powers, functions, quotients and roots lay out.
pub fn layout_cases() -> Vec<LayoutCase> {
    let theta = || coord("theta", 0);
    let psi_plus_phi = || sum(vec![coord("psi", 0), coord("phi", 0)]);
    vec![
        case(
            "a compound argument",
            sin(psi_plus_phi()),
            "\\sin(\\psi+\\phi)",
            "sin(ψ + φ)",
        ),
        case(
            "a power of a trig function of a compound argument",
            pow(cos(psi_plus_phi()), 2),
            "\\cos^2(\\psi+\\phi)",
            "cos²(ψ + φ)",
        ),
        case(
            "a trig function followed by another factor",
            prod(vec![sin(theta()), sym("x")]),
            "\\sin(\\theta)x",
            "sin(θ) x",
        ),
        case(
            "a trig function followed by a trig function",
            prod(vec![sin(theta()), cos(coord("phi", 0))]),
            "\\sin\\theta\\cos\\phi",
            "sin θ cos φ",
        ),
        case("a Latin argument", sin(sym("x")), "\\sin x", "sin x"),
        case(
            "a product argument",
            sin(prod(vec![
                sym("Omega"),
                Shape::symbol(eom_cas::Symbol::Time),
            ])),
            "\\sin(\\Omega t)",
            "sin(Ω t)",
        ),
        case("a two-digit exponent", pow(sym("x"), 10), "x^{10}", "x¹⁰"),
        case("a negative exponent", pow(sym("x"), -1), "x^{-1}", "x⁻¹"),
        case(
            "a power of a sum",
            pow(sum(vec![sym("C"), neg(sym("A"))]), 2),
            "(C-A)^2",
            "(C − A)²",
        ),
        case(
            "a power of a fourth derivative",
            pow(coord("psi", 4), 2),
            "(\\psi^{(4)})^2",
            "(ψ⁽⁴⁾)²",
        ),
        case(
            "a power of a fraction",
            pow(quot(sym("a"), sym("b")), 2),
            "\\left(\\frac{a}{b}\\right)^2",
            "(a/b)²",
        ),
        case(
            "a power of a number",
            pow(frac(1, 2), 2),
            "\\left(\\frac{1}{2}\\right)^2",
            "(1/2)²",
        ),
        case(
            "a negative leading term",
            sum(vec![neg(prod(vec![sym("m"), sym("g")])), sym("l")]),
            "-mg+l",
            "−m g + l",
        ),
        case(
            "a negative first factor inside a sum",
            sum(vec![sym("a"), prod(vec![neg(sym("b")), sym("c")])]),
            "a-bc",
            "a − b c",
        ),
        case(
            "a negated sum",
            neg(sum(vec![sym("a"), sym("b")])),
            "-(a+b)",
            "−(a + b)",
        ),
        case(
            "a negated sum inside a sum",
            sum(vec![sym("a"), neg(sum(vec![sym("b"), sym("c")]))]),
            "a-(b+c)",
            "a − (b + c)",
        ),
        case(
            "a negation inside a product",
            prod(vec![sym("a"), neg(sym("b"))]),
            "a(-b)",
            "a(−b)",
        ),
        case(
            "two upright names",
            prod(vec![sym("fn"), sym("gh")]),
            "\\mathrm{fn}\\cdot\\mathrm{gh}",
            "fn gh",
        ),
        case(
            "an upright name after a letter",
            prod(vec![sym("m"), sym("fn")]),
            "m\\,\\mathrm{fn}",
            "m fn",
        ),
        case(
            "a number after a number",
            prod(vec![int(2), int(3)]),
            "2\\cdot3",
            "2·3",
        ),
        case(
            "a number after a letter",
            prod(vec![sym("x"), pow(int(3), 2)]),
            "x\\cdot3^2",
            "x·3²",
        ),
        case(
            "a fraction coefficient",
            prod(vec![frac(1, 2), sym("A"), pow(coord("theta", 1), 2)]),
            "\\frac{1}{2}A\\dot{\\theta}^2",
            "(1/2) A θ̇²",
        ),
        case(
            "a quotient of a sum by a product",
            quot(
                sum(vec![sym("a"), sym("b")]),
                prod(vec![sym("c"), sym("d")]),
            ),
            "\\frac{a+b}{cd}",
            "(a + b)/(c d)",
        ),
        case(
            "a negative quotient",
            neg(quot(sym("m"), sym("C"))),
            "-\\frac{m}{C}",
            "−m/C",
        ),
        case(
            "a quotient by a power",
            quot(sym("m"), pow(sym("C"), 2)),
            "\\frac{m}{C^2}",
            "m/C²",
        ),
        case(
            "a square root",
            root(sum(vec![sym("a"), sym("b")]), 2),
            "\\sqrt{a+b}",
            "√(a + b)",
        ),
        case("a cube root", root(sym("x"), 3), "\\sqrt[3]{x}", "∛x"),
        case("a fifth root", root(sym("x"), 5), "\\sqrt[5]{x}", "⁵√x"),
        case(
            "a sum followed by a factor",
            prod(vec![sum(vec![sym("a"), sym("b")]), sym("x")]),
            "(a+b)x",
            "(a + b) x",
        ),
        case(
            "a factor followed by a sum",
            prod(vec![sym("l"), sum(vec![sym("a"), sym("b")])]),
            "l(a+b)",
            "l(a + b)",
        ),
        case(
            "a letter after a Greek letter",
            prod(vec![int(2), Shape::symbol(eom_cas::Symbol::Pi), sym("r")]),
            "2\\pi r",
            "2 π r",
        ),
        case(
            "nested products",
            prod(vec![sym("m"), prod(vec![sym("g"), sym("l")])]),
            "mgl",
            "m g l",
        ),
        case("an empty sum", sum(vec![]), "0", "0"),
        case("a fraction", frac(3, 4), "\\frac{3}{4}", "3/4"),
    ]
}

/// A name case: the symbol, its LaTeX, its text.
pub fn name_cases() -> Vec<(Symbol, &'static str, &'static str)> {
    vec![
        (Symbol::param("psi"), "\\psi", "ψ"),
        (Symbol::param("Omega"), "\\Omega", "Ω"),
        (Symbol::param("omega"), "\\omega", "ω"),
        (Symbol::param("Alpha"), "\\mathrm{Alpha}", "Alpha"),
        (Symbol::param("m"), "m", "m"),
        (Symbol::param("fn"), "\\mathrm{fn}", "fn"),
        (Symbol::param("x0"), "x_0", "x₀"),
        (Symbol::param("z12"), "z_{12}", "z₁₂"),
        (Symbol::param("omega1"), "\\omega_1", "ω₁"),
        (Symbol::unknown("F_u"), "F_{u}", "F_u"),
        (Symbol::param("omega_psi"), "\\omega_{\\psi}", "ω_ψ"),
        (Symbol::param("F_max"), "F_{\\mathrm{max}}", "F_max"),
        (Symbol::param("I_3"), "I_{3}", "I₃"),
        (Symbol::coord("psi", 1), "\\dot{\\psi}", "ψ\u{307}"),
        (Symbol::coord("theta", 2), "\\ddot{\\theta}", "θ\u{308}"),
        (Symbol::coord("phi", 3), "\\dddot{\\phi}", "φ\u{20DB}"),
        (Symbol::coord("psi", 4), "\\psi^{(4)}", "ψ⁽⁴⁾"),
        (Symbol::coord("psi", 12), "\\psi^{(12)}", "ψ⁽¹²⁾"),
        (Symbol::coord("x1", 1), "\\dot{x}_1", "x\u{307}₁"),
        (Symbol::coord("fn", 2), "\\ddot{\\mathrm{fn}}", "fn\u{308}"),
        (Symbol::initial("theta", 0), "\\theta_0", "θ₀"),
        (Symbol::initial("phi", 1), "\\dot{\\phi}_0", "φ\u{307}₀"),
        (Symbol::initial("x1", 0), "x_{1,0}", "x₁,₀"),
        (Symbol::initial("psi", 4), "\\psi_0^{(4)}", "ψ₀⁽⁴⁾"),
        (Symbol::Time, "t", "t"),
        (Symbol::Pi, "\\pi", "π"),
    ]
}

/// A unit vector case: the name, its LaTeX, its text.
pub fn unit_vector_cases() -> Vec<(&'static str, &'static str, &'static str)> {
    vec![
        ("u", "\\boldsymbol{\\hat{u}}", "u\u{302}"),
        ("z1", "\\boldsymbol{\\hat{z}}_1", "z\u{302}₁"),
        ("x0", "\\boldsymbol{\\hat{x}}_0", "x\u{302}₀"),
        ("e_r", "\\boldsymbol{\\hat{e}}_{r}", "e\u{302}_r"),
    ]
}

/// Every exam expression, presented.
pub fn exam_shapes() -> Vec<Shape> {
    let mut all = vec![
        precession_momentum(),
        nutation_left(),
        nutation_right(),
        nutation_left() - nutation_right(),
        spin_integral(),
        gyroscopic_rate(),
        energy(),
        steady_precession(),
    ];
    all.extend(acceleration_components());
    all.extend(velocity_components());
    all.extend(reactions());
    all.iter().map(present).collect()
}
