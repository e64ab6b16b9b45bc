//! The derivation's sections say how each result was obtained, and what
//! they say follows what the derivation did, model by model.

use std::path::PathBuf;

use eom_mech::sections::{Method, Section, Value};
use eom_mech::Derivation;

fn derive(name: &str) -> Derivation {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../models/{name}.eom"));
    let text = std::fs::read(&path).unwrap();
    let checked = eom_lang::load(name, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap()
}

fn methods<'a>(sections: &'a [Section<'_>], name: &str) -> Vec<&'a Method> {
    sections
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no section {name}"))
        .steps
        .iter()
        .map(|s| &s.method)
        .collect()
}

#[test]
fn the_heavy_top_says_how_each_result_was_obtained() {
    let d = derive("heavy_top");
    let sections = d.sections();
    let names: Vec<&str> = sections.iter().map(|s| s.name).collect();
    assert_eq!(
        names,
        [
            "kinematics",
            "kinetics",
            "actions",
            "equations",
            "integrals",
            "reactions",
            "approximations",
            "solved",
            "checks"
        ]
    );
    // Three rotations, three composed angular velocities, u, v, w, z1
    // differentiated in the frames they are fixed in.
    let kinematics = methods(&sections, "kinematics");
    let rotations = kinematics
        .iter()
        .filter(|m| matches!(m, Method::Rotation { .. }))
        .count();
    assert_eq!(rotations, 3);
    assert!(kinematics.contains(&&Method::AngularVelocityComposition {
        parent: "a".into(),
        axis: "u".into(),
    }));
    assert!(kinematics.contains(&&Method::UnitVectorTransport { frame: "b".into() }));
    // Given at O on 1's basis, written at O on b's (the nutation θ would
    // change it on a's): no parallel axes.
    let kinetics = methods(&sections, "kinetics");
    assert_eq!(
        kinetics[0],
        &Method::Inertia {
            given: ("O".into(), "1".into()),
            written: ("O".into(), "b".into()),
            parallel_axes: false,
            kept_by: Some("theta about u".into()),
        }
    );
    assert!(kinetics.contains(&&Method::DynamicScrew {
        point: "O".into(),
        by_derivative: true
    }));
    assert!(kinetics.contains(&&Method::Transport {
        from: "O".into(),
        to: "G".into()
    }));
    // (1), (3) and the energy, each verified.
    let integrals = methods(&sections, "integrals");
    for axis in ["z0", "z1"] {
        assert!(integrals.contains(&&Method::IntegralOfProjection {
            axis: axis.into(),
            verified: true
        }));
    }
    assert!(integrals.contains(&&Method::EnergyIntegral { verified: true }));
    // N, F_u, F_v from the resultant equation.
    let reactions = methods(&sections, "reactions");
    assert_eq!(reactions.len(), 3);
    assert!(reactions
        .iter()
        .all(|m| matches!(m, Method::ResultantEquation { .. })));
    // Every sentence names what it used.
    for section in &sections {
        for step in &section.steps {
            let sentence = step.method.to_string();
            assert!(sentence.len() > 10, "{}: {sentence}", step.name);
        }
    }
    let solved = &sections.iter().find(|s| s.name == "solved").unwrap().steps;
    let accelerations = solved
        .iter()
        .filter(|s| matches!(s.value, Value::Solved(..)))
        .count();
    assert_eq!(accelerations, 3);
}

/// How the model's inertia operator was obtained: the first step of the
/// kinetics.
fn inertia_method(model: &str) -> Method {
    let d = derive(model);
    let sections = d.sections();
    methods(&sections, "kinetics")[0].clone()
}

#[test]
fn a_point_mass_carries_its_inertia_by_parallel_axes() {
    let inertia = inertia_method("spherical_pendulum");
    let Method::Inertia {
        given,
        written,
        parallel_axes,
        ..
    } = &inertia
    else {
        panic!("{inertia:?}")
    };
    assert_eq!(given.0, "G");
    assert_eq!(written.0, "O");
    assert!(parallel_axes);
}

#[test]
fn an_asymmetric_body_keeps_its_inertia_on_its_own_basis() {
    let inertia = inertia_method("asymmetric_top");
    let Method::Inertia {
        given,
        written,
        kept_by,
        ..
    } = &inertia
    else {
        panic!("{inertia:?}")
    };
    assert_eq!(given.1, "1");
    assert_eq!(written.1, "1", "the spin φ changes diag(A, B, C)");
    assert_eq!(kept_by.as_deref(), Some("phi about z1"));
    assert!(inertia.to_string().contains("not moved higher"));
}

#[test]
fn at_the_mass_center_of_a_free_body_velocities_come_from_the_origin() {
    let d = derive("free_body_zyx");
    let sections = d.sections();
    let kinematics = methods(&sections, "kinematics");
    assert!(kinematics.contains(&&Method::VelocityByDerivative {
        point: "G".into(),
        from: "O".into()
    }));
    assert!(methods(&sections, "reactions").is_empty());
}
