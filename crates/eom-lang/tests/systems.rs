//! Version 2 of the language, systems of bodies: several bodies and
//! particles, joints of four kinds, coordinates with units, chosen speeds,
//! isolations, the method, and derived quantities of sets of bodies.

use eom_lang::model::*;
use eom_lang::units::Dimension;
use eom_lang::ErrorCode;

/// The double pendulum of the language's contract ("Systems of bodies").
const DOUBLE_PENDULUM: &str = r#"model "Double pendulum"
referential 0 (x0, y0, z0)              # y0 up
coordinates q1, q2
parameters m1 [kg], m2 [kg], l1 [m], l2 [m], g [m/s^2]
unknowns X [N], Y [N]                   # the force of rod 1 on rod 2 at P

frame 1 (x1, y1, z0) = rotate 0 by q1 about z0
frame 2 (x2, y2, z0) = rotate 1 by q2 about z0

point O fixed in 0
point P = O + l1*x1

body 1 {
  mass m1
  center G1 = O + l1/2*x1
  inertia at G1 in 1 = diag(0, m1*l1^2/12, m1*l1^2/12)
}
body 2 {
  mass m2
  center G2 = P + l2/2*x2
  inertia at G2 in 2 = diag(0, m2*l2^2/12, m2*l2^2/12)
}

joint revolute at O between 0 and 1 about z0
joint revolute at P between 1 and 2 about z0 reaction X*x1 + Y*y1
gravity g along -y0
"#;

fn load(text: &str) -> Model {
    eom_lang::load("system.eom", text.as_bytes()).unwrap_or_else(|e| panic!("{}", e.render()))
}

/// The double pendulum with `lines` added at the end.
fn pendulum_with(lines: &str) -> Model {
    load(&format!("{DOUBLE_PENDULUM}{lines}\n"))
}

fn codes(text: &str) -> Vec<ErrorCode> {
    match eom_lang::load("system.eom", text.as_bytes()) {
        Ok(_) => panic!("should be rejected:\n{text}"),
        Err(errors) => errors.codes(),
    }
}

fn unit_vector<'m>(model: &'m Model, e: &Expr) -> &'m str {
    match e.node {
        Node::UnitVector(id) => &model.unit_vectors[id.0].name,
        ref other => panic!("not a unit vector: {other:?}"),
    }
}

fn last_check(model: &Model) -> (&Expr, &Expr) {
    match &model.checks.last().expect("a check").kind {
        CheckKind::Quantity { left, right } | CheckKind::Equation { left, right } => (left, right),
        other => panic!("{other:?}"),
    }
}

fn derived(e: &Expr) -> &Derived {
    match &e.node {
        Node::Derived(d) => d,
        other => panic!("not a derived quantity: {other:?}"),
    }
}

#[test]
fn the_double_pendulum_has_two_bodies_and_two_hinges() {
    let model = load(DOUBLE_PENDULUM);
    assert_eq!(model.title.as_deref(), Some("Double pendulum"));
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["1", "2"]);
    for (i, body) in model.bodies.iter().enumerate() {
        let frame = body.frame.expect("a rigid body");
        assert_eq!(model.frames[frame.0].name, body.name);
        assert_eq!(model.body_on(frame), Some(BodyId(i)));
        assert_eq!(model.body(&body.name), Some(BodyId(i)));
        let inertia = body.inertia.as_ref().expect("an inertia");
        assert_eq!(inertia.point, body.center);
        assert_eq!(body.mass.dimension, Some(Dimension::mass()));
    }
    assert_eq!(model.points[model.bodies[1].center.0].name, "G2");

    assert_eq!(model.joints.len(), 2);
    for joint in &model.joints {
        let JointKind::Revolute { axis } = &joint.kind else {
            panic!("{:?}", joint.kind)
        };
        assert_eq!(unit_vector(&model, axis), "z0");
        assert_eq!(axis.dimension, Some(Dimension::dimensionless()));
        assert!(joint.moment.is_none());
    }
    let (first, second) = (&model.joints[0], &model.joints[1]);
    assert!(first.reaction.is_none(), "an ideal hinge");
    assert_eq!(model.points[first.point.unwrap().0].name, "O");
    assert_eq!((first.from, first.to), (FrameId(0), FrameId(1)));
    let reaction = second.reaction.as_ref().expect("the second has a reaction");
    assert_eq!(reaction.kind, ValueKind::Vector);
    assert_eq!(reaction.dimension, Some(Dimension::force()));
    assert_eq!(model.points[second.point.unwrap().0].name, "P");
    assert_eq!((second.from, second.to), (FrameId(1), FrameId(2)));

    assert!(model.speeds.is_empty() && model.isolations.is_empty());
    assert!(model.method.is_none() && model.equations.is_none());
}

#[test]
fn a_particle_is_a_body_without_frame_or_inertia() {
    let model = load(
        "referential 0 (x0, y0, z0)
coordinates theta
parameters m [kg], g [m/s^2], l [m]
frame 1 (x1, y1, z0) = rotate 0 by theta about z0
point O fixed in 0
point B = O - l*y1
particle bob mass m at B
gravity g along -y0
check T(bob) = m*l^2*theta'^2/2
check p(all) = m*v(B)
",
    );
    assert_eq!(model.bodies.len(), 1);
    let bob = &model.bodies[0];
    assert_eq!(bob.name, "bob");
    assert!(bob.frame.is_none() && bob.inertia.is_none());
    assert_eq!(model.points[bob.center.0].name, "B");
    assert_eq!(bob.mass.dimension, Some(Dimension::mass()));
    assert_eq!(model.body("bob"), Some(BodyId(0)));
    let (left, _) = last_check(&model);
    assert_eq!(derived(left), &Derived::LinearMomentum(BodySet::All));
}

#[test]
fn bodies_and_particles_mix_and_are_numbered_in_file_order() {
    let model = pendulum_with(
        "point Q = P + l2*x2\nparticle tip mass m2 at Q\ncheck integral T(1, tip, 2) + V(all)",
    );
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["1", "2", "tip"]);
    let CheckKind::Integral { integral } = &model.checks[0].kind else {
        panic!()
    };
    let Node::Sum(terms) = &integral.node else {
        panic!("{integral:?}")
    };
    assert_eq!(
        derived(&terms[0].1),
        &Derived::KineticEnergy(BodySet::Some(vec![BodyId(0), BodyId(2), BodyId(1)]))
    );
    assert_eq!(
        derived(&terms[1].1),
        &Derived::PotentialEnergy(BodySet::All)
    );
}

#[test]
fn every_joint_form() {
    let model = pendulum_with(
        "unknowns R [N], M [N*m], S [N]
frame 3 (x3, y3, z0) = rotate 2 by 0 about z0
frame 4 (x4, y4, z0) = rotate 3 by 0 about z0
joint spherical at P between 1 and 2
joint spherical at P between 1 and 2 reaction X*x1 + Y*y1
joint fixed at P between 2 and 3
joint fixed at P between 2 and 3 reaction R*x2 moment M*z0
joint prismatic along x3 between 3 and 4
joint prismatic along x3 between 3 and 4 at P reaction S*y3 moment M*z0
joint revolute at O between 0 and 1 about z0 moment M*x0",
    );
    let joints = &model.joints[2..];
    assert_eq!(joints.len(), 7);
    assert!(matches!(joints[0].kind, JointKind::Spherical));
    assert!(joints[0].reaction.is_none() && joints[0].moment.is_none());
    assert!(matches!(joints[1].kind, JointKind::Spherical));
    assert!(joints[1].reaction.is_some());
    assert!(matches!(joints[2].kind, JointKind::Fixed));
    assert!(matches!(joints[3].kind, JointKind::Fixed));
    let moment = joints[3].moment.as_ref().unwrap();
    assert_eq!(moment.dimension, Some(Dimension::torque()));
    for joint in &joints[4..6] {
        let JointKind::Prismatic { axis } = &joint.kind else {
            panic!("{:?}", joint.kind)
        };
        assert_eq!(unit_vector(&model, axis), "x3");
    }
    assert!(joints[4].point.is_none(), "`at` is optional on a slider");
    assert_eq!(model.points[joints[5].point.unwrap().0].name, "P");
    assert!(joints[5].reaction.is_some() && joints[5].moment.is_some());
    assert!(matches!(joints[6].kind, JointKind::Revolute { .. }));
    assert!(joints[6].reaction.is_none() && joints[6].moment.is_some());
}

#[test]
fn a_joint_axis_is_a_dimensionless_vector_and_a_moment_a_torque() {
    let broken = format!("{DOUBLE_PENDULUM}joint revolute at O between 0 and 1 about l1*z0\n");
    assert_eq!(codes(&broken), [ErrorCode::UnitMismatch]);
    let broken = format!("{DOUBLE_PENDULUM}joint prismatic along 1 between 0 and 1\n");
    assert_eq!(codes(&broken), [ErrorCode::TypeMismatch]);
    let broken = format!("{DOUBLE_PENDULUM}joint fixed at P between 1 and 2 moment X*x1\n");
    assert_eq!(codes(&broken), [ErrorCode::UnitMismatch]);
    let broken = format!("{DOUBLE_PENDULUM}joint fixed at P between 2 and 2\n");
    assert_eq!(codes(&broken), [ErrorCode::JointFrames]);
    // A ball joint has no reaction moment; `reaction` comes before `moment`.
    for line in [
        "joint spherical at P between 1 and 2 moment X*x1",
        "joint fixed at P between 1 and 2 moment 0 reaction 0",
        "joint revolute at P between 1 and 2 reaction 0",
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [ErrorCode::Syntax], "{line}");
    }
}

#[test]
fn a_coordinate_with_a_unit_is_a_length() {
    let model = load(
        "referential 0 (x0, y0, z0)
coordinates x [m], theta
parameters m [kg], k [N/m], l [m]
frame 1 (x1, y1, z0) = rotate 0 by theta about z0
point O fixed in 0
point C = O + x*x0
body 1 {
  mass m
  center G = C - l*y1
  inertia at G in 1 = diag(0, 0, 0)
}
force spring at C = -k*x*x0
check v(C) = x'*x0
",
    );
    let x = model.coordinate("x").unwrap();
    assert_eq!(model.coordinates[x.0].dimension, Some(Dimension::length()));
    let theta = model.coordinate("theta").unwrap();
    assert_eq!(
        model.coordinates[theta.0].dimension,
        Some(Dimension::dimensionless())
    );
    let (_, right) = last_check(&model);
    assert_eq!(right.dimension, Some(Dimension::length().per_time(1)));
    // A length is no angle.
    let broken = "referential 0 (x0, y0, z0)\ncoordinates x [m]\nframe 1 (x1, y1, z0) = rotate 0 by x about z0\nparameters m [kg]\npoint O fixed in 0\nparticle B mass m at O\n";
    assert_eq!(codes(broken), [ErrorCode::UnitMismatch]);
}

#[test]
fn speeds_are_symbols_with_primes_and_dimensions() {
    let model = pendulum_with(
        "speeds w1 = dot(omega(1), z0), w2 = q1' + q2'
check equation w1' = q1''
check w2 = dot(omega(2), z0)",
    );
    assert_eq!(model.speeds.len(), 2);
    assert_eq!(model.speeds[0].name, "w1");
    assert_eq!(model.speed("w2"), Some(SpeedId(1)));
    assert_eq!(
        model.speeds[0].definition.dimension,
        Some(Dimension::dimensionless().per_time(1))
    );
    let Node::Function(Function::Dot, args) = &model.speeds[0].definition.node else {
        panic!("{:?}", model.speeds[0].definition)
    };
    assert_eq!(derived(&args[0]), &Derived::AngularVelocity(FrameId(1)));
    let CheckKind::Equation { left, .. } = &model.checks[0].kind else {
        panic!()
    };
    assert!(matches!(
        left.node,
        Node::Speed {
            id: SpeedId(0),
            derivative: 1
        }
    ));
    assert_eq!(left.dimension, Some(Dimension::dimensionless().per_time(2)));
    let (left, _) = last_check(&model);
    assert!(matches!(
        left.node,
        Node::Speed {
            id: SpeedId(1),
            derivative: 0
        }
    ));
    // A speed's dimension is its definition's: adding it to a length fails
    // (inside a check, the check fails rather than the input: issue 18).
    let broken = format!("{DOUBLE_PENDULUM}speeds w1 = q1', w2 = q2'\ncheck w1 + l1 = 0\n");
    let CheckKind::Malformed { reason } = &load(&broken).checks[0].kind else {
        panic!("a dimension error in a check")
    };
    assert!(reason.contains("at `l1`"), "{reason}");
}

#[test]
fn speeds_may_use_velocities_and_positions() {
    let model = pendulum_with(
        "speeds u1 = dot(v(G1), y1)/l1, u2 = dot(v(P, 2), y1)/l1 + dot(r(G2, P), y2)*q2'/l2",
    );
    let names: Vec<&str> = model.speeds.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["u1", "u2"]);
    for speed in &model.speeds {
        assert_eq!(
            speed.definition.dimension,
            Some(Dimension::dimensionless().per_time(1))
        );
    }
}

#[test]
fn isolations_name_bodies_a_point_and_axes() {
    let model = pendulum_with(
        "equations of 2 moment at P on z0
equations of 1, 2 moment at O on z0
equations of 2 resultant on x1, y1
equations of all resultant on x0",
    );
    assert_eq!(model.isolations.len(), 4);
    let bodies: Vec<&[BodyId]> = model
        .isolations
        .iter()
        .map(|i| i.bodies.as_slice())
        .collect();
    assert_eq!(
        bodies,
        [
            &[BodyId(1)][..],
            &[BodyId(0), BodyId(1)],
            &[BodyId(1)],
            &[BodyId(0), BodyId(1)]
        ]
    );
    let IsolationKind::Moment { point, axes } = &model.isolations[0].kind else {
        panic!()
    };
    assert_eq!(model.points[point.0].name, "P");
    assert_eq!(unit_vector(&model, &axes[0]), "z0");
    let IsolationKind::Resultant { axes } = &model.isolations[2].kind else {
        panic!()
    };
    let names: Vec<&str> = axes.iter().map(|a| unit_vector(&model, a)).collect();
    assert_eq!(names, ["x1", "y1"]);
    assert!(model.equations.is_none());
    // Isolations go with the version-1 projections.
    let model = pendulum_with("equations moment at O on z0, z0\nequations of 2 moment at P on z0");
    assert!(model.equations.is_some());
    assert_eq!(model.isolations.len(), 1);
}

#[test]
fn isolations_name_known_bodies_once() {
    let broken = format!("{DOUBLE_PENDULUM}equations of 3 moment at P on z0\n");
    assert_eq!(codes(&broken), [ErrorCode::UnknownName]);
    let broken = format!("{DOUBLE_PENDULUM}equations of 0 resultant on x0\n");
    assert_eq!(codes(&broken), [ErrorCode::WrongKind]);
    let broken = format!("{DOUBLE_PENDULUM}equations of 1, all resultant on x0\n");
    assert_eq!(codes(&broken), [ErrorCode::WrongKind]);
    let broken = format!("{DOUBLE_PENDULUM}equations of G1 resultant on x0\n");
    assert_eq!(codes(&broken), [ErrorCode::WrongKind]);
    let broken = format!("{DOUBLE_PENDULUM}equations of 1, 2, 1 resultant on x0\n");
    assert_eq!(codes(&broken), [ErrorCode::BodyListedTwice]);
    let broken = format!("{DOUBLE_PENDULUM}equations of 1 moment at Q on z0\n");
    assert_eq!(codes(&broken), [ErrorCode::UnknownName]);
}

#[test]
fn the_method_is_a_word_after_method() {
    for (word, method) in [
        ("kane", Method::Kane),
        ("lagrange", Method::Lagrange),
        ("newton-euler", Method::NewtonEuler),
    ] {
        let model = pendulum_with(&format!("method {word}"));
        let (chosen, span) = model.method.expect("a method");
        assert_eq!(chosen, method);
        assert_eq!(chosen.keyword(), word);
        assert_eq!(model.source.slice(span), word);
    }
    // Outside `method`, the three words are names.
    let model = pendulum_with("parameters kane [1], lagrange [1]");
    assert!(model.parameter("kane").is_some());
    let broken = format!("{DOUBLE_PENDULUM}method euler\n");
    let errors = eom_lang::load("m.eom", broken.as_bytes()).unwrap_err();
    assert_eq!(errors.codes(), [ErrorCode::Syntax]);
    assert!(
        errors.items()[0]
            .message
            .contains("`kane`, `lagrange` or `newton-euler`"),
        "{}",
        errors.items()[0].message
    );
    let broken = format!("{DOUBLE_PENDULUM}method kane\nmethod lagrange\n");
    assert_eq!(codes(&broken), [ErrorCode::DuplicateStatement]);
}

#[test]
fn derived_quantities_of_sets_of_bodies() {
    let model = pendulum_with(
        "check T(1) = T(1)
check T(1, 2) = T(all)
check H(O) = H(O; all)
check H(P; 2) = D(O; 1, 2)
check p(2) = p(1, 2)
check v(P, 2) = v(P, 1)
check r(G2, O) = l1*x1 + l2/2*x2",
    );
    let sides: Vec<(Derived, Derived)> = model
        .checks
        .iter()
        .map(|c| match &c.kind {
            CheckKind::Quantity { left, right } => (
                derived(left).clone(),
                match &right.node {
                    Node::Derived(d) => d.clone(),
                    _ => Derived::AngularVelocity(FrameId(0)),
                },
            ),
            other => panic!("{other:?}"),
        })
        .collect();
    let some = |ids: &[usize]| BodySet::Some(ids.iter().map(|&i| BodyId(i)).collect());
    let (o, p, g2) = (
        model.point("O").unwrap(),
        model.point("P").unwrap(),
        model.point("G2").unwrap(),
    );
    assert_eq!(
        sides[0],
        (
            Derived::KineticEnergy(some(&[0])),
            Derived::KineticEnergy(some(&[0]))
        )
    );
    assert_eq!(
        sides[1],
        (
            Derived::KineticEnergy(some(&[0, 1])),
            Derived::KineticEnergy(BodySet::All)
        )
    );
    assert_eq!(
        sides[2],
        (
            Derived::AngularMomentum(o, BodySet::All),
            Derived::AngularMomentum(o, BodySet::All)
        )
    );
    assert_eq!(
        sides[3],
        (
            Derived::AngularMomentum(p, some(&[1])),
            Derived::DynamicMoment(o, some(&[0, 1]))
        )
    );
    assert_eq!(
        sides[4],
        (
            Derived::LinearMomentum(some(&[1])),
            Derived::LinearMomentum(some(&[0, 1]))
        )
    );
    assert_eq!(
        sides[5],
        (
            Derived::Velocity(p, Some(BodyId(1))),
            Derived::Velocity(p, Some(BodyId(0)))
        )
    );
    assert_eq!(sides[6].0, Derived::Position(g2, o));
    let (left, _) = last_check(&model);
    assert_eq!(left.dimension, Some(Dimension::length()));
    assert_eq!(left.kind, ValueKind::Vector);
}

#[test]
fn sets_of_bodies_are_checked() {
    for (line, code) in [
        ("check T(1, 1) = 0", ErrorCode::BodyListedTwice),
        ("check H(O; 2, 1, 2) = 0", ErrorCode::BodyListedTwice),
        ("check T(3) = 0", ErrorCode::UnknownName),
        ("check T(0) = 0", ErrorCode::WrongKind),
        ("check T(G1) = 0", ErrorCode::WrongKind),
        ("check T(1, all) = 0", ErrorCode::WrongKind),
        ("check T() = 0", ErrorCode::WrongArity),
        ("check T(O; 1) = 0", ErrorCode::WrongArity),
        ("check H(O, 1) = 0", ErrorCode::WrongArity),
        ("check H(O;) = 0", ErrorCode::Syntax),
        ("check H(O; 1; 2) = 0", ErrorCode::Syntax),
        ("check H(all) = 0", ErrorCode::WrongKind),
        ("check sin(q1; q2) = 0", ErrorCode::WrongArity),
        ("check v(P, 2, 1) = 0", ErrorCode::WrongArity),
        ("check v(P, 0) = 0", ErrorCode::WrongKind),
        ("check r(P) = 0", ErrorCode::WrongArity),
        ("check r(P, 1) = 0", ErrorCode::UnknownName),
        ("check q1 + all = 0", ErrorCode::Syntax),
        ("check dot(all, x0) = 0", ErrorCode::WrongKind),
        ("parameters all", ErrorCode::KeywordAsName),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [code], "{line}");
    }
}

#[test]
fn loads_may_use_angular_velocities_velocities_and_positions() {
    let model = pendulum_with(
        "parameters k [N*m*s], c [N*s/m], e [N/m]
torque drag on 2 = -k*omega(2)
force air at G2 = -c*v(G2) - c*v(G2, 2)
force spring at G2 = -e*r(G2, O)
torque motor on 1 = k*cross(omega(1), z0)",
    );
    assert_eq!(model.torques.len(), 2);
    assert_eq!(model.forces.len(), 2);
    assert_eq!(model.torques[0].frame, FrameId(2));
    for (line, code) in [
        ("force f at G2 = m2*a(G2)", ErrorCode::DerivedOutsideCheck),
        (
            "torque push on 1 = m1*l1^2*alpha(1)",
            ErrorCode::DerivedOutsideCheck,
        ),
        ("point Q = O + r(P, O)", ErrorCode::DerivedOutsideCheck),
        (
            "particle B mass m1*dot(v(P), x0)/l1 at P",
            ErrorCode::DerivedOutsideCheck,
        ),
        (
            "joint fixed at P between 1 and 2 reaction m1*v(P)/l1",
            ErrorCode::DerivedOutsideCheck,
        ),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken)[0], code, "{line}");
    }
}

#[test]
fn a_torque_acts_on_any_body_but_not_on_a_particle() {
    let model = pendulum_with("torque motor on 2 = 0");
    assert_eq!(model.torques[0].frame, FrameId(2));
    let broken = format!("{DOUBLE_PENDULUM}torque motor on 0 = 0\n");
    assert_eq!(codes(&broken), [ErrorCode::WrongKind]);
    let broken = format!("{DOUBLE_PENDULUM}particle B mass m1 at P\ntorque motor on B = 0\n");
    let errors = eom_lang::load("m.eom", broken.as_bytes()).unwrap_err();
    assert_eq!(errors.codes(), [ErrorCode::WrongKind]);
    assert!(errors.items()[0].message.contains("particle"));
}

#[test]
fn body_names_are_unique() {
    for (line, code) in [
        (
            "body 2 {\n mass m2\n center G3 = P\n inertia at G3 in 2 = diag(0, 0, 0)\n}",
            ErrorCode::SecondBodyOnFrame,
        ),
        (
            "particle B mass m1 at P\nparticle B mass m2 at O",
            ErrorCode::DuplicateBody,
        ),
        ("particle 1 mass m1 at P", ErrorCode::DuplicateBody),
        ("particle 0 mass m1 at P", ErrorCode::DuplicateBody),
        (
            "frame c (xc, yc, z0) = rotate 0 by q1 about z0\nparticle c mass m1 at P",
            ErrorCode::DuplicateBody,
        ),
        ("particle B mass m1 at Q", ErrorCode::UnknownName),
        ("particle B mass l1 at P", ErrorCode::UnitMismatch),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [code], "{line}");
    }
    // A particle may share its name with a point: bodies and points live in
    // different namespaces.
    let model = pendulum_with("particle P mass m1 at P");
    assert_eq!(model.bodies[2].name, "P");
}

#[test]
fn speeds_are_counted_and_defined_without_speeds() {
    for (line, code) in [
        ("speeds w1 = q1'", ErrorCode::SpeedCount),
        ("speeds w1 = q1', w2 = q2', w3 = q1'", ErrorCode::SpeedCount),
        ("speeds w1 = q1', w2 = w1 + q2'", ErrorCode::SpeedInSpeeds),
        ("speeds w1 = q1', w2 = w2'", ErrorCode::SpeedInSpeeds),
        (
            "speeds w1 = q1', w2 = q2'\nspeeds w3 = q1', w4 = q2'",
            ErrorCode::DuplicateStatement,
        ),
        ("speeds w1 = q1', q1 = q2'", ErrorCode::DuplicateName),
        ("speeds w1 = q1', w2 = x1", ErrorCode::TypeMismatch),
        (
            "speeds w1 = q1', w2 = dot(alpha(2), z0)",
            ErrorCode::DerivedOutsideCheck,
        ),
        (
            "speeds w1 = q1', w2 = q2'\ncheck w1'_0 = 0",
            ErrorCode::UnknownName,
        ),
        (
            "speeds w1 = q1', w2 = q2'\ninitial w1 = 1",
            ErrorCode::WrongValueTarget,
        ),
        (
            "speeds w1 = q1', w2 = q2'\nvalues w1 = 1",
            ErrorCode::WrongValueTarget,
        ),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [code], "{line}");
    }
}

#[test]
fn constraint_and_linearize_words_are_keywords() {
    let model = pendulum_with("linearize about q1 = 0, q2' = sqrt(g/l1), q2 = 0");
    assert_eq!(model.linearizations.len(), 1);
    assert_eq!(model.linearizations[0].nominal.len(), 3);
    assert_eq!(
        model.linearizations[0].nominal[1].target,
        NominalTarget::Rate(CoordinateId(1))
    );
    for (line, code) in [
        ("linearize q1 = 0", ErrorCode::Syntax),
        ("linearize about g = 0", ErrorCode::WrongValueTarget),
        ("linearize about q1'' = 0", ErrorCode::WrongValueTarget),
        ("linearize about q1 = 0, q1 = 1", ErrorCode::DuplicateValue),
        ("linearize about q1' = l1", ErrorCode::UnitMismatch),
        ("linearize about q3 = 0", ErrorCode::UnknownName),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [code], "{line}");
    }
    for word in ["constraint", "rolling", "dependent", "linearize"] {
        let broken = format!("{DOUBLE_PENDULUM}parameters {word}\n");
        assert_eq!(codes(&broken), [ErrorCode::KeywordAsName], "{word}");
    }
}

#[test]
fn constraint_statements_are_checked() {
    let model = pendulum_with(
        "constraint dot(v(P), x0) = 0\nconstraint l1*x1 = l1*x0\nrolling 2 on 0 at P reaction X*x0\nrolling 2 on 1 at P\ndependent q2', q1",
    );
    assert_eq!(model.constraints.len(), 2);
    assert_eq!(model.constraints[0].left.kind, ValueKind::Scalar);
    assert_eq!(model.constraints[1].left.kind, ValueKind::Vector);
    assert_eq!(model.rollings.len(), 2);
    assert_eq!(model.rollings[0].on, None);
    assert!(model.rollings[0].reaction.is_some());
    assert!(model.rollings[1].on.is_some());
    let names: Vec<DependentName> = model.dependent.iter().map(|d| d.name).collect();
    assert_eq!(
        names,
        [
            DependentName::Rate(CoordinateId(1)),
            DependentName::Coordinate(CoordinateId(0))
        ]
    );
    for (line, code) in [
        ("constraint dot(v(P), x0) = x0", ErrorCode::TypeMismatch),
        ("constraint q1 = l1", ErrorCode::UnitMismatch),
        ("rolling 2 on 2 at P", ErrorCode::JointFrames),
        ("rolling 3 on 0 at P", ErrorCode::UnknownName),
        ("rolling 2 on 0 at P reaction X", ErrorCode::TypeMismatch),
        ("dependent g", ErrorCode::WrongKind),
        ("dependent q1''", ErrorCode::WrongKind),
        ("dependent w", ErrorCode::UnknownName),
        ("dependent q1\ndependent q2", ErrorCode::DuplicateStatement),
        ("constraint H(O) = 0", ErrorCode::DerivedOutsideCheck),
    ] {
        let broken = format!("{DOUBLE_PENDULUM}{line}\n");
        assert_eq!(codes(&broken), [code], "{line}");
    }
}

#[test]
fn standalone_expressions_know_speeds_and_bodies() {
    let model = pendulum_with("speeds w1 = q1', w2 = q2'");
    let e = eom_lang::parse_expression(&model, "w1*T(1, 2) + dot(H(O; 2), z0)*w2'")
        .unwrap_or_else(|e| panic!("{}", e.render()));
    assert_eq!(e.kind, ValueKind::Scalar);
    let errors = eom_lang::parse_expression(&model, "T(3)").unwrap_err();
    assert_eq!(errors.codes(), [ErrorCode::UnknownName]);
}

/// The fuzzing seeds of version 2 stay valid models.
#[test]
fn the_fuzzing_seeds_check() {
    for (name, text) in [
        (
            "double_pendulum.eom",
            include_str!("../../../fuzz/seeds/double_pendulum.eom"),
        ),
        (
            "systems.eom",
            include_str!("../../../fuzz/seeds/systems.eom"),
        ),
    ] {
        let model = eom_lang::load(name, text.as_bytes())
            .unwrap_or_else(|e| panic!("{name}:\n{}", e.render()));
        assert!(model.bodies.len() >= 2, "{name}");
    }
    assert_eq!(
        include_str!("../../../fuzz/seeds/double_pendulum.eom"),
        DOUBLE_PENDULUM
    );
}
