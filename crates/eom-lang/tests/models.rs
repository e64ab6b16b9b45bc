//! Every model shipped in `models/` parses and checks, and says what its
//! comments claim.

use eom_lang::model::*;
use eom_lang::units::Dimension;
use num_rational::BigRational;

fn load(name: &str) -> Model {
    let path = format!("{}/../../models/{name}", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    match eom_lang::load(&path, &bytes) {
        Ok(model) => model,
        Err(errors) => panic!("{path} must check:\n{}", errors.render()),
    }
}

fn names<T>(items: &[T], name: impl Fn(&T) -> &str) -> Vec<String> {
    items.iter().map(|i| name(i).to_string()).collect()
}

fn value(model: &Model, parameter: &str) -> BigRational {
    let id = model.parameter(parameter).expect("parameter");
    model
        .values
        .iter()
        .find(|v| v.parameter == id)
        .expect("value")
        .value
        .clone()
}

#[test]
fn every_model_in_the_folder_checks() {
    let folder = format!("{}/../../models", env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for entry in std::fs::read_dir(folder).expect("models folder") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "eom") {
            load(path.file_name().unwrap().to_str().unwrap());
            count += 1;
        }
    }
    assert!(count >= 5, "only {count} models");
}

#[test]
fn spherical_pendulum_is_a_point_mass_on_two_angles() {
    let model = load("spherical_pendulum.eom");
    assert_eq!(names(&model.coordinates, |c| &c.name), ["psi", "theta"]);
    assert_eq!(names(&model.frames, |f| &f.name), ["0", "a", "1"]);
    let body = &model.bodies[0];
    let inertia = body.inertia.as_ref().unwrap();
    assert!(inertia.diagonal);
    for row in &inertia.matrix {
        for entry in row {
            assert!(
                matches!(&entry.node, Node::Number(z) if *z == BigRational::from_integer(0.into()))
            );
        }
    }
    assert_eq!(inertia.point, body.center);
    let PointPlacement::Offset {
        offset: Some(offset),
        ..
    } = &model.points[body.center.0].placement
    else {
        panic!("G = O - l*z1")
    };
    // `O - l*z1` is `O + (-l)*z1`: the minus negates the first factor.
    let Node::Product(factors) = &offset.node else {
        panic!("{offset:?}")
    };
    assert!(matches!(&factors[0].1.node, Node::Negate(l) if matches!(l.node, Node::Parameter(_))));
    assert_eq!(
        offset.span,
        eom_lang::Span::new(offset.span.start, offset.span.start + "- l*z1".len())
    );
    assert_eq!(model.equations.as_ref().unwrap().axes.len(), 2);
    assert!(matches!(&model.checks[0].kind, CheckKind::Integral { .. }));
}

#[test]
fn free_body_uses_yaw_pitch_roll_axes() {
    let model = load("free_body_zyx.eom");
    let axes: Vec<&str> = model.frames[1..]
        .iter()
        .map(|f| {
            model.unit_vectors[f.rotation.as_ref().unwrap().axis.0]
                .name
                .as_str()
        })
        .collect();
    assert_eq!(axes, ["z0", "ya", "xb"]);
    let positions: Vec<usize> = model.frames[1..]
        .iter()
        .map(|f| f.rotation.as_ref().unwrap().axis_index)
        .collect();
    assert_eq!(positions, [2, 1, 0]);
    assert!(model.joints.is_empty() && model.gravity.is_none());
    assert!(model.forces.is_empty() && model.torques.is_empty());
    // The mass center coincides with the fixed origin.
    let body = &model.bodies[0];
    let inertia = body.inertia.as_ref().unwrap();
    let center = &model.points[body.center.0];
    assert!(matches!(
        center.placement,
        PointPlacement::Offset { offset: None, .. }
    ));
    assert_eq!(inertia.point, body.center);
    let diagonal: Vec<String> = (0..3)
        .map(|i| match inertia.matrix[i][i].node {
            Node::Parameter(p) => model.parameters[p.0].name.clone(),
            ref other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(diagonal, ["A", "B", "C"]);
}

#[test]
fn asymmetric_top_gives_its_inertia_in_the_body_frame() {
    let model = load("asymmetric_top.eom");
    let inertia = model.bodies[0].inertia.as_ref().unwrap();
    assert_eq!(model.frames[inertia.frame.0].name, "1");
    assert_ne!(value(&model, "A"), value(&model, "B"));
    assert_eq!(value(&model, "B"), BigRational::new(1.into(), 1000.into()));
}

#[test]
fn viscous_top_has_a_friction_torque_on_its_spin() {
    let model = load("viscous_top.eom");
    let k = model.parameter("k").unwrap();
    assert_eq!(
        model.parameters[k.0].dimension,
        Some(Dimension::new(1, 2, -1))
    );
    assert_eq!(model.torques.len(), 1);
    let torque = &model.torques[0];
    assert_eq!(torque.name, "friction");
    assert_eq!(Some(torque.frame), model.bodies[0].frame);
    assert_eq!(torque.vector.dimension, Some(Dimension::torque()));
    assert_eq!(
        value(&model, "k"),
        BigRational::new(1.into(), 1_000_000.into())
    );
}

#[test]
fn every_model_gives_values_and_initial_conditions() {
    for name in [
        "heavy_top.eom",
        "spherical_pendulum.eom",
        "free_body_zyx.eom",
        "asymmetric_top.eom",
        "viscous_top.eom",
    ] {
        let model = load(name);
        assert_eq!(
            model.values.len(),
            model.parameters.len(),
            "{name}: every parameter has a value"
        );
        assert!(!model.initial.is_empty(), "{name}");
        assert!(model.units_given, "{name}");
    }
}

/// Editors may save a byte-order mark first: it is skipped, and positions
/// still point at the right line and column.
#[test]
fn a_byte_order_mark_is_skipped() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom");
    let text = std::fs::read(&path).unwrap();
    let mut marked = "\u{FEFF}".as_bytes().to_vec();
    marked.extend_from_slice(&text);
    assert!(eom_lang::load("bom.eom", &marked).is_ok());
    let broken = String::from_utf8(marked)
        .unwrap()
        .replace("gravity g along", "gravity q along");
    let errors = eom_lang::load("bom.eom", broken.as_bytes()).unwrap_err();
    let first = errors.first().unwrap();
    assert!(first.one_line().contains(":21:"), "{}", first.one_line());
}
