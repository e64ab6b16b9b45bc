//! Every way a list of rotations can fail to make a tree, each reported
//! with the names involved and the index of the offending rotation.

mod common;

use common::{q, referential, top_rotations};
use eom_frames::{FrameError, FrameSpec, FrameTree, RotationSpec};

fn errors_of(rotations: Vec<RotationSpec>) -> Vec<FrameError> {
    FrameTree::build(referential(), rotations).expect_err("the rotations are invalid")
}

fn rot(name: &str, basis: [&str; 3], parent: &str, axis: &str) -> RotationSpec {
    RotationSpec::new(name, basis, parent, q(&format!("q_{name}"), 0), axis)
}

#[test]
fn an_axis_not_in_the_parent() {
    let mut r = top_rotations();
    r[1] = rot("b", ["u", "w", "z1"], "a", "x0");
    assert_eq!(
        errors_of(r),
        [FrameError::AxisNotInParent {
            rotation: 1,
            frame: "b".into(),
            parent: "a".into(),
            axis: "x0".into(),
            parent_basis: ["u".into(), "v".into(), "z0".into()],
        }]
    );
}

#[test]
fn an_axis_moved_to_another_position() {
    let mut r = top_rotations();
    r[1] = rot("b", ["w", "u", "z1"], "a", "u");
    assert_eq!(
        errors_of(r),
        [FrameError::AxisMoved {
            rotation: 1,
            frame: "b".into(),
            axis: "u".into(),
            parent_position: 0,
            child_position: Some(1),
        }]
    );
}

#[test]
fn an_axis_missing_from_the_child() {
    let mut r = top_rotations();
    r[0] = rot("a", ["u", "v", "k"], "0", "z0");
    let errors = errors_of(r);
    assert_eq!(
        errors,
        [FrameError::AxisMoved {
            rotation: 0,
            frame: "a".into(),
            axis: "z0".into(),
            parent_position: 2,
            child_position: None,
        }]
    );
    assert_eq!(
        errors[0].to_string(),
        "frame `a` must keep its axis `z0` at position 2, as in its parent, but does not list it"
    );
}

#[test]
fn a_name_reused_for_a_different_vector() {
    let mut r = top_rotations();
    r[1] = rot("b", ["u", "v", "z1"], "a", "u");
    assert_eq!(
        errors_of(r),
        [FrameError::NameReused {
            rotation: 1,
            frame: "b".into(),
            name: "v".into(),
            position: 1,
            first_frame: "a".into(),
            first_rotation: Some(0),
        }]
    );
}

#[test]
fn a_name_reused_within_one_triple_and_from_the_referential() {
    let mut r = top_rotations();
    r[2] = rot("1", ["x0", "x0", "z1"], "b", "z1");
    let errors = errors_of(r);
    assert_eq!(errors.len(), 2);
    assert!(
        matches!(&errors[0], FrameError::NameReused { rotation: 2, name, position: 0, first_frame, first_rotation: None, .. } if name == "x0" && first_frame == "0")
    );
    assert!(matches!(
        &errors[1],
        FrameError::NameReused {
            rotation: 2,
            position: 1,
            first_rotation: None,
            ..
        }
    ));
}

#[test]
fn a_reused_name_is_blamed_where_the_tree_meets_it_second() {
    // The child is stated before its parent; the parent's `v` came first.
    let mut r = top_rotations();
    r[1] = rot("b", ["u", "v", "z1"], "a", "u");
    r.swap(0, 1);
    let errors = errors_of(r);
    assert!(matches!(
        &errors[..],
        [FrameError::NameReused {
            rotation: 0,
            first_rotation: Some(1),
            ..
        }]
    ));
}

#[test]
fn a_frame_defined_twice() {
    let mut r = top_rotations();
    r.push(rot("a", ["p", "r", "z0"], "0", "z0"));
    r.push(rot("0", ["s", "t", "z0"], "0", "z0"));
    assert_eq!(
        errors_of(r),
        [
            FrameError::DuplicateFrame {
                rotation: 3,
                frame: "a".into(),
                first_rotation: Some(0)
            },
            FrameError::DuplicateFrame {
                rotation: 4,
                frame: "0".into(),
                first_rotation: None
            },
        ]
    );
}

/// The frames below an unknown parent are not blamed again: the model
/// language shows one error, at the parent's name.
#[test]
fn an_unknown_parent_is_reported_once() {
    let mut r = top_rotations();
    r[1] = rot("b", ["u", "w", "z1"], "c", "u");
    assert_eq!(
        errors_of(r),
        [FrameError::UnknownParent {
            rotation: 1,
            frame: "b".into(),
            parent: "c".into()
        }]
    );
}

#[test]
fn a_cycle_and_the_frames_hanging_from_it() {
    let r = vec![
        rot("a", ["u", "v", "z0"], "0", "z0"),
        rot("c", ["u", "k", "m"], "d", "u"),
        rot("d", ["u", "n", "p"], "c", "u"),
        rot("e", ["s", "n", "t"], "d", "n"),
        rot("self", ["x0", "g", "h"], "self", "x0"),
    ];
    let errors = errors_of(r);
    assert_eq!(
        errors,
        [
            FrameError::Cycle {
                rotation: 1,
                frames: vec!["c".into(), "d".into()],
                rotations: vec![1, 2]
            },
            FrameError::Unreachable {
                rotation: 3,
                frame: "e".into(),
                blocked_by: "d".into()
            },
            FrameError::Cycle {
                rotation: 4,
                frames: vec!["self".into()],
                rotations: vec![4]
            },
        ]
    );
    assert_eq!(
        errors[0].to_string(),
        "the frames `c` → `d` rotate from each other in a cycle"
    );
}

#[test]
fn a_repeated_name_in_the_referential() {
    let errors = FrameTree::build(FrameSpec::new("0", ["x", "y", "x"]), vec![]).unwrap_err();
    assert_eq!(
        errors,
        [FrameError::ReferentialNameRepeated {
            frame: "0".into(),
            name: "x".into(),
            first: 0,
            second: 2
        }]
    );
    assert_eq!(errors[0].rotation(), None);
    assert_eq!(errors[0].frame(), "0");
}

#[test]
fn every_fault_is_reported_at_once_in_statement_order() {
    let r = vec![
        rot("b", ["u", "v", "z1"], "a", "u"),
        rot("a", ["u", "v", "z0"], "0", "z0"),
        rot("q", ["x", "y", "z"], "nowhere", "z"),
        rot("a", ["u", "v", "z0"], "0", "z0"),
    ];
    let indices: Vec<Option<usize>> = errors_of(r).iter().map(FrameError::rotation).collect();
    assert_eq!(indices, [Some(0), Some(2), Some(3)]);
}
