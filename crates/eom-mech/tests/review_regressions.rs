//! Regressions found by trying version 2 as a user: the moments of a set
//! of bodies, a slider between two moving bodies, a model of particles
//! only, and a reaction that undeclared contacts would make wrong.

use eom_mech::{derive_worked, DeriveError, Worked};

fn derived(text: &str) -> Result<Worked, DeriveError> {
    let checked = eom_lang::load("review.eom", text.as_bytes()).expect("the model checks");
    let model = eom_mech::lower(&checked).expect("the model lowers");
    derive_worked(&model)
}

fn all_checks_hold(text: &str) {
    let worked = derived(text).expect("derives");
    assert!(!worked.checks().is_empty());
    for c in worked.checks() {
        assert!(c.holds, "{} fails: {:?}", c.label, c.reason);
    }
}

const ROD_AND_PARTICLE: &str = r##"referential 0 (x0, y0, z0)
coordinates q
parameters m [kg], l [m]
frame 1 (x1, y1, z0) = rotate 0 by q about z0
point O fixed in 0
point P = O + l*x1
body 1 {
  mass m
  center G = O
  inertia at G in 1 = diag(0, 0, 0)
}
particle B mass m at P
check H(O; 1) = 0
check H(O; B) = m*l^2*q'*z0
check T(1) = 0
"##;

const SLEEVE: &str = r##"model "Sleeve on a rotating rod"
referential 0 (x0, y0, z0)
coordinates q, s [m]
parameters m1 [kg], m2 [kg], l [m], J [kg*m^2]
frame 1 (x1, y1, z0) = rotate 0 by q about z0
frame 2 (x2, y2, z0) = rotate 1 by 0 about z0
point O fixed in 0
body 1 {
  mass m1
  center G1 = O + l/2*x1
  inertia at G1 in 1 = diag(0, m1*l^2/12, m1*l^2/12)
}
body 2 {
  mass m2
  center G2 = O + s*x1
  inertia at G2 in 2 = diag(J, J, J)
}
joint revolute at O between 0 and 1 about z0
joint prismatic along x1 between 1 and 2
check equation m2*(s'' - s*q'^2) = 0
check equation (m1*l^2/3 + J + m2*s^2)*q'' + 2*m2*s*s'*q' = 0
check integral T(all)
"##;

const PARTICLE_ONLY: &str = r##"referential 0 (x0, y0, z0)
coordinates x [m]
parameters m [kg]
point O fixed in 0
point Q = O + x*x0
particle B mass m at Q
"##;

const ROD_WITH_A_LOOSE_PARTICLE: &str = r##"model "Base2: pendulum with a particle"
referential 0 (x0, y0, z0)
coordinates q1, s [m]
parameters m1 [kg], m2 [kg], l1 [m], g [m/s^2], c [N*s/m], k [N/m], kt [N*m*s]
unknowns X [N], Y [N], N2 [N]
frame 1 (x1, y1, z0) = rotate 0 by q1 about z0
point O fixed in 0
point S = O + s*x1
body 1 {
  mass m1
  center G1 = O + l1/2*x1
  inertia at G1 in 1 = diag(0, m1*l1^2/12, m1*l1^2/12)
}
particle B mass m2 at S
joint revolute at O between 0 and 1 about z0 reaction X*x0 + Y*y0
gravity g along -y0
values m1 = 1, m2 = 1, l1 = 1, g = 9.81, c = 0.1, k = 10, kt = 0.1
initial q1 = 0.5, s = 0.3
check X*x0 + Y*y0 = m1*a(G1) + m2*a(S) + (m1 + m2)*g*y0
"##;

const UNUSED_UNKNOWN: &str = r##"referential 0 (x0, y0, z0)
coordinates q
parameters m [kg], l [m], g [m/s^2]
unknowns X [N], Y [N]
frame 1 (x1, y1, z0) = rotate 0 by q about z0
point O fixed in 0
body 1 {
  mass m
  center G = O + l*x1
  inertia at G in 1 = diag(0, 0, 0)
}
joint revolute at O between 0 and 1 about z0 reaction X*x0
gravity g along -y0
method kane
"##;

#[test]
fn the_angular_momentum_of_a_set_counts_its_bodies_only() {
    all_checks_hold(ROD_AND_PARTICLE);
    let wrong = ROD_AND_PARTICLE.replace("check H(O; 1) = 0", "check H(O; 1) = m*l^2*q'*z0");
    let worked = derived(&wrong).unwrap();
    assert!(!worked.checks()[0].holds);
}

#[test]
fn a_slider_between_two_moving_bodies_derives_the_textbook_equations() {
    all_checks_hold(SLEEVE);
}

#[test]
fn a_model_of_particles_only_derives() {
    let worked = derived(PARTICLE_ONLY).expect("derives");
    let Worked::System(d) = worked else {
        panic!("particles make a system")
    };
    assert_eq!(d.bodies.len(), 1);
}

#[test]
fn a_reaction_a_loose_particle_presses_on_is_refused_not_wrong() {
    assert!(matches!(
        derived(ROD_WITH_A_LOOSE_PARTICLE),
        Err(DeriveError::UndeclaredContact(_))
    ));
}

#[test]
fn an_unknown_no_joint_uses_is_an_error() {
    assert!(matches!(
        derived(UNUSED_UNKNOWN),
        Err(DeriveError::UnusedUnknown(name)) if name == "Y"
    ));
}

/// A holonomic constraint repeated is reported at the repetition (the
/// error used to be looked up by its text, and pointed at the first).
#[test]
fn a_repeated_holonomic_constraint_is_reported_where_it_is_repeated() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/constraints/tilted_wheel.eom"
    );
    let text = std::fs::read_to_string(path).expect("the model is in the repository");
    let repeated = format!("{text}constraint dot(r(PF, O), z0) = 0\n");
    let checked = eom_lang::load("wheel.eom", repeated.as_bytes()).expect("checks");
    let errors = eom_mech::lower(&checked).expect_err("a repeated constraint is an error");
    assert_eq!(errors.codes(), [eom_lang::ErrorCode::ConstraintRedundant]);
    let line = errors.items()[0].span.start;
    assert!(
        line >= text.len(),
        "reported at offset {line}, before the repetition"
    );
}

/// Issue 18: a compound pendulum on a ball joint, its inertia A at G and
/// G at d from O. det M = (m d² + A)(m d² cos²β + A) never vanishes for a
/// body, so no singular configuration is listed; sin θ in a top's det M
/// still is.
#[test]
fn factors_positive_for_positive_parameters_are_not_singular_configurations() {
    let compound = r##"referential 0 (x0, y0, z0)
coordinates theta, beta
parameters m [kg], d [m], A [kg*m^2], g [m/s^2]
frame 1 (x1, y1, z0) = rotate 0 by theta about z0
frame 2 (x2, y1, z2) = rotate 1 by beta about y1
point O fixed in 0
body 2 {
  mass m
  center G = O - d*x2
  inertia at G in 2 = diag(A, A, A)
}
joint spherical at O between 0 and 2
gravity g along -y0
"##;
    let Worked::Exam(d) = derived(compound).unwrap() else {
        panic!("one body about a fixed point is derived as the exam");
    };
    assert!(
        !d.solved
            .cramer
            .as_ref()
            .unwrap()
            .determinant_factors
            .factors
            .is_empty(),
        "det M has a factor of the state"
    );
    assert!(
        d.solved.singularities().is_empty(),
        "{:?}",
        d.solved.singularities()
    );
    let heavy_top = include_str!("../../../models/heavy_top.eom");
    let Worked::Exam(top) = derived(heavy_top).unwrap() else {
        panic!("the heavy top is the exam");
    };
    assert_eq!(top.solved.singularities().len(), 1, "sin θ = 0");
}
