//! The reference example of the language reference (`docs/language.md`)
//! parses, checks, and means what it says.

use eom_lang::model::*;
use eom_lang::units::Dimension;
use num_rational::BigRational;

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

fn ratio(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

fn model() -> Model {
    match eom_lang::load("models/heavy_top.eom", HEAVY_TOP.as_bytes()) {
        Ok(model) => model,
        Err(errors) => panic!("the reference example must check:\n{}", errors.render()),
    }
}

fn unit_vector_names(model: &Model, frame: FrameId) -> Vec<&str> {
    model.frames[frame.0]
        .basis
        .iter()
        .map(|u| model.unit_vectors[u.0].name.as_str())
        .collect()
}

#[test]
fn the_model_file_is_the_reference_example() {
    let doc = include_str!("../../../docs/language.md");
    let fence = "```eom\n";
    let start = doc
        .find(&format!("{fence}model \"Heavy symmetric top\""))
        .expect("the heavy top in docs/language.md, in a block tagged eom")
        + fence.len();
    let end = start + doc[start..].find("\n```").expect("the end of the example") + 1;
    assert_eq!(&doc[start..end], HEAVY_TOP);
}

#[test]
fn title_and_units() {
    let model = model();
    assert_eq!(model.title.as_deref(), Some("Heavy symmetric top"));
    assert!(model.units_given);
}

#[test]
fn frames_form_the_exam_rotation_chain() {
    let model = model();
    let names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["0", "a", "b", "1"]);
    assert_eq!(unit_vector_names(&model, FrameId(0)), ["x0", "y0", "z0"]);
    assert_eq!(unit_vector_names(&model, FrameId(1)), ["u", "v", "z0"]);
    assert_eq!(unit_vector_names(&model, FrameId(2)), ["u", "w", "z1"]);
    assert_eq!(unit_vector_names(&model, FrameId(3)), ["x1", "y1", "z1"]);
    assert!(model.frames[0].rotation.is_none());
    let expected = [
        (1, "0", "psi", "z0", 2),
        (2, "a", "theta", "u", 0),
        (3, "b", "phi", "z1", 2),
    ];
    for (frame, parent, angle, axis, index) in expected {
        let rotation = model.frames[frame].rotation.as_ref().expect("rotated");
        assert_eq!(model.frames[rotation.parent.0].name, parent);
        assert_eq!(model.unit_vectors[rotation.axis.0].name, axis);
        assert_eq!(rotation.axis_index, index);
        match rotation.angle.node {
            Node::Coordinate { id, derivative: 0 } => {
                assert_eq!(model.coordinates[id.0].name, angle)
            }
            ref other => panic!("angle {other:?}"),
        }
        assert_eq!(rotation.angle.dimension, Some(Dimension::dimensionless()));
    }
    // Shared axes are one unit vector, born in the first frame that has it.
    let u = model.unit_vector("u").unwrap();
    assert_eq!(model.unit_vectors[u.0].frame, FrameId(1));
    let z0 = model.unit_vector("z0").unwrap();
    assert_eq!(model.unit_vectors[z0.0].frame, FrameId(0));
    assert_eq!(model.unit_vectors.len(), 9);
    assert_eq!(
        model.chain_to(FrameId(3)),
        [FrameId(0), FrameId(1), FrameId(2), FrameId(3)]
    );
}

#[test]
fn symbols_carry_their_units() {
    let model = model();
    let names = |symbols: &[Symbol]| symbols.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&model.coordinates), ["psi", "theta", "phi"]);
    assert_eq!(names(&model.parameters), ["m", "g", "l", "A", "C"]);
    assert_eq!(names(&model.unknowns), ["N", "F_u", "F_v"]);
    let dims: Vec<Dimension> = model
        .parameters
        .iter()
        .map(|p| p.dimension.clone().unwrap())
        .collect();
    assert_eq!(
        dims,
        [
            Dimension::mass(),
            Dimension::acceleration(),
            Dimension::length(),
            Dimension::inertia(),
            Dimension::inertia()
        ]
    );
    for unknown in &model.unknowns {
        assert_eq!(unknown.dimension, Some(Dimension::force()));
    }
    for coordinate in &model.coordinates {
        assert_eq!(coordinate.dimension, Some(Dimension::dimensionless()));
    }
}

#[test]
fn body_data() {
    let model = model();
    assert_eq!(model.bodies.len(), 1);
    let body = &model.bodies[0];
    assert_eq!(body.name, "1");
    assert_eq!(model.frames[body.frame.unwrap().0].name, "1");
    assert!(matches!(body.mass.node, Node::Parameter(ParameterId(0))));
    assert_eq!(body.mass.dimension, Some(Dimension::mass()));
    // O is fixed in 0; G = O + l*z1.
    let o = model.point("O").unwrap();
    let g = model.point("G").unwrap();
    assert!(o < g, "a point comes after its base");
    assert!(matches!(
        model.points[o.0].placement,
        PointPlacement::FixedIn(FrameId(0))
    ));
    assert_eq!(body.center, g);
    match &model.points[g.0].placement {
        PointPlacement::Offset {
            base,
            offset: Some(offset),
        } => {
            assert_eq!(*base, o);
            assert_eq!(offset.kind, ValueKind::Vector);
            assert_eq!(offset.dimension, Some(Dimension::length()));
            let Node::Product(factors) = &offset.node else {
                panic!("l*z1")
            };
            assert!(matches!(factors[0].1.node, Node::Parameter(ParameterId(2))));
            assert!(matches!(factors[1].1.node, Node::UnitVector(_)));
        }
        other => panic!("{other:?}"),
    }
    let inertia = body.inertia.as_ref().unwrap();
    assert_eq!(inertia.point, o);
    assert_eq!(model.frames[inertia.frame.0].name, "1");
    assert!(inertia.diagonal);
    let diagonal: Vec<usize> = (0..3)
        .map(|i| match inertia.matrix[i][i].node {
            Node::Parameter(p) => p.0,
            ref other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(diagonal, [3, 3, 4]); // A, A, C
    assert!(matches!(&inertia.matrix[0][1].node, Node::Number(z) if *z == ratio(0, 1)));
}

#[test]
fn joint_and_gravity() {
    let model = model();
    assert_eq!(model.joints.len(), 1);
    let joint = &model.joints[0];
    assert!(matches!(joint.kind, JointKind::Spherical));
    assert_eq!(model.points[joint.point.unwrap().0].name, "O");
    assert_eq!((joint.from, joint.to), (FrameId(0), FrameId(3)));
    let reaction = joint.reaction.as_ref().expect("a reaction");
    assert!(joint.moment.is_none());
    assert_eq!(reaction.kind, ValueKind::Vector);
    assert_eq!(reaction.dimension, Some(Dimension::force()));
    let Node::Sum(terms) = &reaction.node else {
        panic!("a sum")
    };
    assert_eq!(terms.len(), 3);

    let gravity = model.gravity.as_ref().expect("gravity");
    assert!(matches!(
        gravity.magnitude.node,
        Node::Parameter(ParameterId(1))
    ));
    let Node::Negate(direction) = &gravity.direction.node else {
        panic!("-z0")
    };
    assert!(
        matches!(direction.node, Node::UnitVector(id) if model.unit_vectors[id.0].name == "z0")
    );
}

#[test]
fn equations_and_approximation() {
    let model = model();
    let equations = model.equations.as_ref().expect("equations");
    assert_eq!(model.points[equations.point.0].name, "O");
    let axes: Vec<&str> = equations
        .axes
        .iter()
        .map(|a| match a.node {
            Node::UnitVector(id) => model.unit_vectors[id.0].name.as_str(),
            ref other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(axes, ["z0", "u", "z1"]);

    assert_eq!(model.approximations.len(), 1);
    let approximation = &model.approximations[0];
    assert_eq!(
        approximation.quantity,
        Derived::AngularMomentum(model.point("O").unwrap(), BodySet::All)
    );
    assert_eq!(approximation.value.kind, ValueKind::Vector);
    assert_eq!(
        approximation.value.dimension,
        Some(Dimension::new(1, 2, -1))
    );
    let Node::Product(factors) = &approximation.value.node else {
        panic!("C*phi'*z1")
    };
    assert!(matches!(
        factors[1].1.node,
        Node::Coordinate {
            id: CoordinateId(2),
            derivative: 1
        }
    ));
    assert!(model.checks.is_empty());
}

#[test]
fn values_are_exact_rationals() {
    let model = model();
    let values: Vec<(&str, BigRational)> = model
        .values
        .iter()
        .map(|v| {
            (
                model.parameters[v.parameter.0].name.as_str(),
                v.value.clone(),
            )
        })
        .collect();
    assert_eq!(
        values,
        [
            ("m", ratio(1, 2)),
            ("g", ratio(981, 100)),
            ("l", ratio(1, 25)),
            ("A", ratio(3, 2500)),
            ("C", ratio(1, 2500)),
        ]
    );
    let initial: Vec<(&str, u32, BigRational)> = model
        .initial
        .iter()
        .map(|i| {
            (
                model.coordinates[i.coordinate.0].name.as_str(),
                i.derivative,
                i.value.clone(),
            )
        })
        .collect();
    assert_eq!(
        initial,
        [("theta", 0, ratio(1, 2)), ("phi", 1, ratio(150, 1))]
    );
}
