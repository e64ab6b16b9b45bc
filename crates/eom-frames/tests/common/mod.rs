//! The heavy top's frames (heavy_top.md, question 1), shared by the tests.
#![allow(dead_code)]

use eom_cas::Expr;
use eom_frames::{FrameSpec, FrameTree, RotationSpec, UnitVector, Vector};

pub fn q(name: &str, order: u32) -> Expr {
    Expr::coord(name, order)
}

pub fn referential() -> FrameSpec {
    FrameSpec::new("0", ["x0", "y0", "z0"])
}

/// a = rotate 0 by psi about z0; b = rotate a by theta about u;
/// 1 = rotate b by phi about z1.
pub fn top_rotations() -> Vec<RotationSpec> {
    vec![
        RotationSpec::new("a", ["u", "v", "z0"], "0", q("psi", 0), "z0"),
        RotationSpec::new("b", ["u", "w", "z1"], "a", q("theta", 0), "u"),
        RotationSpec::new("1", ["x1", "y1", "z1"], "b", q("phi", 0), "z1"),
    ]
}

pub fn top() -> FrameTree {
    FrameTree::build(referential(), top_rotations()).expect("the heavy top's frames are valid")
}

/// The unit vector named `name`.
pub fn e(tree: &FrameTree, name: &str) -> UnitVector {
    tree.unit_vector(name)
        .unwrap_or_else(|| panic!("no unit vector {name}"))
}

/// A vector from (coefficient, unit-vector name) pairs.
pub fn vector(tree: &FrameTree, terms: &[(Expr, &str)]) -> Vector {
    Vector::from_terms(terms.iter().map(|(c, n)| (e(tree, n), c.clone())))
}

/// Asserts `actual` is `expected` term by term (same unit vectors, same
/// coefficients) and as vectors.
#[track_caller]
pub fn assert_same(tree: &FrameTree, actual: &Vector, expected: &Vector) {
    assert!(
        actual.same_terms(expected),
        "terms differ:\n  actual   {}\n  expected {}",
        tree.show(actual),
        tree.show(expected)
    );
    assert!(actual.equals(expected, tree));
}
