//! Angles that are not plain coordinates: a constant parameter gives a
//! fixed tilt (no rate, no derivative), and any expression of time and
//! coordinates gives its own rate.

mod common;

use common::{assert_same, e, q, vector};
use eom_cas::{Expr, Symbol};
use eom_frames::{FrameSpec, FrameTree, RotationSpec, Vector};

/// A disk spinning by theta about the axis zs of a plane tilted by the
/// constant beta about x0.
fn tilted_disk() -> FrameTree {
    FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("d", ["xd", "yd", "zs"], "s", q("theta", 0), "zs"),
            RotationSpec::new("s", ["x0", "ys", "zs"], "0", Expr::param("beta"), "x0"),
        ],
    )
    .unwrap()
}

#[test]
fn a_fixed_tilt_has_no_rate() {
    let tree = tilted_disk();
    let (s, d) = (tree.frame("s").unwrap(), tree.frame("d").unwrap());
    assert!(tree.angular_velocity(s).has_no_terms());
    assert!(tree.angular_acceleration(s).has_no_terms());
    assert!(tree.unit_vector_derivative(e(&tree, "ys")).has_no_terms());
    assert!(tree.unit_vector_derivative(e(&tree, "zs")).has_no_terms());
    assert_same(
        &tree,
        &tree.angular_velocity(d),
        &vector(&tree, &[(q("theta", 1), "zs")]),
    );
    assert_same(
        &tree,
        &tree.unit_vector_derivative(e(&tree, "xd")),
        &vector(&tree, &[(q("theta", 1), "yd")]),
    );
}

#[test]
fn a_fixed_tilt_rotates_by_its_parameter() {
    let tree = tilted_disk();
    let beta = Expr::param("beta");
    let zs = tree.resolve(&Vector::unit(e(&tree, "zs")), tree.referential());
    assert_same(
        &tree,
        &zs,
        &vector(&tree, &[(-beta.sin(), "y0"), (beta.cos(), "z0")]),
    );
    // The disk's axis stays fixed in the referential while the disk turns.
    let xd = Vector::unit(e(&tree, "xd"));
    assert!(tree
        .dot(&xd, &Vector::unit(e(&tree, "x0")))
        .equals(&q("theta", 0).cos()));
    assert!(tree.derivative(&zs).has_no_terms());
}

#[test]
fn an_angle_of_time_and_coordinates_has_its_own_rate() {
    let omega = Expr::param("Omega");
    let time = Expr::symbol(Symbol::Time);
    let angle = &omega * &time + q("psi", 0) * 2;
    let tree = FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![RotationSpec::new("a", ["u", "v", "z0"], "0", angle, "z0")],
    )
    .unwrap();
    let rate = &omega + q("psi", 1) * 2;
    let a = tree.frame("a").unwrap();
    assert_same(
        &tree,
        &tree.angular_velocity(a),
        &vector(&tree, &[(rate.clone(), "z0")]),
    );
    assert_same(
        &tree,
        &tree.unit_vector_derivative(e(&tree, "u")),
        &vector(&tree, &[(rate, "v")]),
    );
}

#[test]
fn two_rotations_about_one_axis_add_their_rates() {
    let tree = FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", q("psi", 0), "z0"),
            RotationSpec::new("b", ["p", "r", "z0"], "a", q("phi", 0), "z0"),
        ],
    )
    .unwrap();
    let b = tree.frame("b").unwrap();
    assert_same(
        &tree,
        &tree.angular_velocity(b),
        &vector(&tree, &[(q("psi", 1) + q("phi", 1), "z0")]),
    );
    // p = cos(psi + phi) x0 + sin(psi + phi) y0: the sum expands exactly.
    let sum = q("psi", 0) + q("phi", 0);
    let p = tree.resolve(&Vector::unit(e(&tree, "p")), tree.referential());
    assert_same(
        &tree,
        &p,
        &vector(&tree, &[(sum.cos(), "x0"), (sum.sin(), "y0")]),
    );
}
