//! One test per error class: the code, the exact position of every error, and
//! a snapshot of the rendered message.

use eom_lang::ErrorCode::{self, *};
use eom_lang::{load, Diagnostics};

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

/// The heavy top with `from` replaced by `to` (which must occur).
fn top_with(from: &str, to: &str) -> String {
    assert!(HEAVY_TOP.contains(from), "`{from}` is not in the model");
    HEAVY_TOP.replacen(from, to, 1)
}

fn errors_of(source: &[u8]) -> Diagnostics {
    match load("model.eom", source) {
        Ok(_) => panic!("the model should be rejected"),
        Err(errors) => errors,
    }
}

/// Checks that `source` gives exactly the `expected` errors (code, line,
/// column, in text order), and snapshots the rendering.
fn expect_errors(name: &str, source: &[u8], expected: &[(ErrorCode, usize, usize)]) {
    let errors = errors_of(source);
    let actual: Vec<(ErrorCode, usize, usize)> = errors
        .items()
        .iter()
        .map(|d| (d.code, d.line, d.column))
        .collect();
    assert_eq!(actual, expected, "\n{}", errors.render());
    for diagnostic in errors.items() {
        assert!(!diagnostic.message.is_empty());
        assert!(diagnostic.one_line().starts_with("model.eom:"));
    }
    insta::assert_snapshot!(name, errors.render());
}

macro_rules! error_case {
    ($name:ident, $source:expr, [$(($code:expr, $line:expr, $column:expr)),* $(,)?]) => {
        #[test]
        fn $name() {
            let source = $source;
            expect_errors(stringify!($name), source.as_ref(), &[$(($code, $line, $column)),*]);
        }
    };
}

error_case!(
    syntax_implicit_multiplication,
    top_with("O + l*z1", "O + l z1"),
    [(Syntax, 16, 20)]
);
error_case!(
    syntax_missing_equals,
    top_with("frame a (u, v, z0)   =", "frame a (u, v, z0)"),
    [(Syntax, 8, 20)]
);
error_case!(
    syntax_unknown_statement,
    top_with("gravity g", "gravty g"),
    [(Syntax, 21, 1)]
);
error_case!(
    syntax_unterminated_string,
    top_with("\"Heavy symmetric top\"", "\"Heavy symmetric top"),
    [(Syntax, 1, 7)]
);
error_case!(
    syntax_space_before_call,
    top_with("approximate H(O)", "approximate H (O)"),
    [(Syntax, 25, 15)]
);
error_case!(
    unknown_name,
    top_with("by theta about", "by thetta about"),
    [(UnknownName, 9, 36)]
);
error_case!(
    unknown_frame,
    top_with("rotate a by", "rotate aa by"),
    [(UnknownName, 9, 31)]
);
error_case!(
    unknown_function,
    top_with("by psi about", "by sinn(psi) about"),
    [(UnknownFunction, 8, 36)]
);
error_case!(
    duplicate_name,
    format!("{HEAVY_TOP}point G fixed in 1\n"),
    [(DuplicateName, 29, 7)]
);
error_case!(
    keyword_as_name,
    top_with("point O fixed", "point at fixed"),
    [(KeywordAsName, 12, 7)]
);
error_case!(
    reserved_name,
    top_with("C [kg*m^2]\n", "C [kg*m^2], t [s]\n"),
    [(ReservedName, 5, 62)]
);
error_case!(
    reserved_initial_value_name,
    top_with("C [kg*m^2]\n", "C [kg*m^2], theta_0 [1]\n"),
    [(ReservedName, 5, 62)]
);
error_case!(
    wrong_kind,
    top_with("mass m", "mass O"),
    [(WrongKind, 15, 8)]
);
error_case!(
    type_mismatch,
    top_with("along -z0", "along -1"),
    [(TypeMismatch, 21, 17)]
);
error_case!(
    type_mismatch_in_sum,
    top_with("N*z0 + F_u*u", "N + F_u*u"),
    [(TypeMismatch, 20, 51)]
);
error_case!(
    type_mismatch_vector_product,
    top_with("C*phi'*z1", "C*phi'*z1*u"),
    [(TypeMismatch, 25, 30)]
);
error_case!(
    wrong_arity,
    top_with("by psi about", "by sin(psi, phi) about"),
    [(WrongArity, 8, 36)]
);
error_case!(
    exponent_not_constant,
    top_with("O + l*z1", "O + l^theta*z1"),
    [(ExponentNotConstant, 16, 20)]
);
error_case!(
    prime_not_coordinate,
    top_with("mass m", "mass m'"),
    [(PrimeNotCoordinate, 15, 8)]
);
error_case!(
    derived_outside_check,
    format!("{HEAVY_TOP}force F at G = m*a(G)\n"),
    [(DerivedOutsideCheck, 29, 18)]
);
error_case!(
    not_a_quantity,
    top_with("approximate H(O)", "approximate m*l^2*phi'*z1"),
    [(NotAQuantity, 25, 13)]
);
error_case!(
    division_by_zero,
    top_with("O + l*z1", "O + l/(1 - 1)*z1"),
    [(DivisionByZero, 16, 20)]
);
error_case!(no_referential, "", [(NoReferential, 1, 1)]);
error_case!(
    second_referential,
    format!("{HEAVY_TOP}referential 2 (x2, y2, z2)\n"),
    [(SecondReferential, 29, 1)]
);
error_case!(
    frame_duplicate,
    format!("{HEAVY_TOP}frame a (u, q, r) = rotate 0 by psi about x0\n"),
    [(FrameDuplicate, 29, 7)]
);
error_case!(
    axis_not_in_parent,
    top_with("by theta about u", "by theta about x0"),
    [(AxisNotInParent, 9, 48)]
);
error_case!(
    axis_position,
    top_with("frame b (u, w, z1)", "frame b (w, u, z1)"),
    [(AxisPosition, 9, 13)]
);
error_case!(
    unit_vector_reused,
    top_with("frame b (u, w, z1)", "frame b (u, v, z1)"),
    [(UnitVectorReused, 9, 13)]
);
error_case!(
    rotation_cycle_and_unreachable_frame,
    top_with("rotate 0 by psi", "rotate b by psi"),
    [(RotationCycle, 8, 7), (FrameUnreachable, 10, 7)]
);
error_case!(
    point_cycle,
    format!("{HEAVY_TOP}point P = Q + l*x0\npoint Q = P - l*y0\n"),
    [(PointCycle, 29, 7)]
);
error_case!(
    body_incomplete,
    top_with("  mass m\n", ""),
    [(BodyIncomplete, 14, 1)]
);
error_case!(
    body_item_twice,
    top_with("  mass m\n", "  mass m\n  mass m\n"),
    [(BodyItemTwice, 16, 3)]
);
error_case!(
    second_body_on_frame,
    format!(
        "{HEAVY_TOP}body 1 {{\n  mass m\n  center H = O\n  inertia at O in 1 = diag(A, A, C)\n}}\n"
    ),
    [(SecondBodyOnFrame, 29, 1)]
);
error_case!(
    duplicate_body,
    format!("{HEAVY_TOP}particle 1 mass m at G\n"),
    [(DuplicateBody, 29, 10)]
);
error_case!(
    duplicate_particle,
    format!("{HEAVY_TOP}particle B mass m at G\nparticle B mass m at O\n"),
    [(DuplicateBody, 30, 10)]
);
error_case!(
    unknown_body,
    format!("{HEAVY_TOP}check T(2) = 0\n"),
    [(UnknownName, 29, 9)]
);
error_case!(
    body_listed_twice,
    format!("{HEAVY_TOP}check T(1, 1) = 0\n"),
    [(BodyListedTwice, 29, 12)]
);
error_case!(
    speed_count,
    format!("{HEAVY_TOP}speeds s1 = psi'\n"),
    [(SpeedCount, 29, 1)]
);
error_case!(
    speed_in_speeds,
    format!("{HEAVY_TOP}speeds w1 = psi', w2 = theta' + w1, w3 = phi'\n"),
    [(SpeedInSpeeds, 29, 33)]
);
error_case!(
    body_on_referential,
    top_with("body 1 {", "body 0 {"),
    [(BodyOnReferential, 14, 6)]
);
error_case!(
    no_body,
    "referential 0 (x0, y0, z0)\ncoordinates psi\nframe 1 (x1, y1, z0) = rotate 0 by psi about z0\n",
    [(NoBody, 1, 13)]
);
error_case!(
    inertia_asymmetric,
    top_with(
        "diag(A, A, C)",
        "[[A, 0, 0],\n    [0, A, C],\n    [0, 0, C]]"
    ),
    [(InertiaAsymmetric, 19, 9)]
);
error_case!(
    inertia_frame,
    format!(
        "{}frame c (u, q, r) = rotate a by theta about u\n",
        top_with("inertia at O in 1", "inertia at O in c")
    ),
    [(InertiaFrame, 17, 19)]
);
error_case!(
    joint_frames,
    top_with("between 0 and 1", "between 1 and 1"),
    [(JointFrames, 20, 36)]
);
error_case!(
    unit_mismatch,
    top_with("O + l*z1", "O + m*z1"),
    [(UnitMismatch, 16, 18)]
);
error_case!(
    unit_mismatch_in_sum,
    top_with("N*z0 + F_u*u", "N*z0 + l*u"),
    [(UnitMismatch, 20, 54)]
);
error_case!(
    unit_mismatch_angle,
    top_with("coordinates psi,", "coordinates psi [m],"),
    [(UnitMismatch, 8, 36)]
);
error_case!(
    unit_mismatch_sin,
    top_with("O + l*z1", "O + l*sin(m)*z1"),
    [(UnitMismatch, 16, 24)]
);
error_case!(
    units_missing,
    top_with("l [m],", "l,"),
    [(UnitsMissing, 5, 31)]
);
error_case!(
    unknown_unit,
    top_with("m [kg]", "m [kgg]"),
    [(UnknownUnit, 5, 15)]
);
error_case!(
    duplicate_statement,
    format!("{HEAVY_TOP}gravity g along -z0\n"),
    [(DuplicateStatement, 29, 1)]
);
error_case!(
    duplicate_value,
    top_with("C = 4e-4", "C = 4e-4, m = 1"),
    [(DuplicateValue, 27, 59)]
);
error_case!(
    wrong_value_target,
    top_with("C = 4e-4", "C = 4e-4, theta = 1"),
    [(WrongValueTarget, 27, 59)]
);
error_case!(
    number_out_of_range,
    top_with("C = 4e-4", "C = 4e-99999"),
    [(NumberOutOfRange, 27, 53)]
);
error_case!(
    nesting_too_deep,
    top_with(
        "O + l*z1",
        &format!("O + {}l{}*z1", "(".repeat(300), ")".repeat(300))
    ),
    [(NestingTooDeep, 16, 273)]
);
error_case!(
    not_utf8,
    b"referential 0 (x0, y0, z0)\ncoordinates \xff\n".as_slice(),
    [(NotUtf8, 2, 13)]
);

#[test]
fn input_too_large_is_rejected_before_reading() {
    let big = vec![b' '; 20 * 1024 * 1024];
    let started = std::time::Instant::now();
    let errors = errors_of(&big);
    assert_eq!(errors.codes(), [InputTooLarge]);
    assert_eq!((errors.items()[0].line, errors.items()[0].column), (1, 1));
    assert!(started.elapsed().as_secs() < 2);
    insta::assert_snapshot!("input_too_large", errors.render());
}

#[test]
fn one_line_form() {
    let errors = errors_of(top_with("by theta about", "by thetta about").as_bytes());
    assert_eq!(
        errors.one_line(),
        "model.eom:9:36: error[eom::unknown_name]: unknown name `thetta`\n"
    );
    let first = errors.first().unwrap();
    assert_eq!(first.help.as_deref(), Some("did you mean `theta`?"));
    assert_eq!(first.span.len(), "thetta".len());
}

#[test]
fn implicit_multiplication_hint_names_the_fix() {
    let errors = errors_of(top_with("O + l*z1", "O + l z1").as_bytes());
    let first = errors.first().unwrap();
    assert_eq!(
        first.help.as_deref(),
        Some("multiplication is written with `*`: `l*z1`")
    );
    assert_eq!(
        first.message,
        "expected an operator (+ - * / ^), the end of the line or `}`, found `z1`"
    );
}

#[test]
fn several_errors_are_reported_in_text_order() {
    let source = top_with("mass m", "mass mm").replace("rotate a by theta", "rotate a by thetta");
    let errors = errors_of(source.as_bytes());
    assert_eq!(errors.codes(), [UnknownName, UnknownName]);
    assert!(errors.items()[0].line < errors.items()[1].line);
}
