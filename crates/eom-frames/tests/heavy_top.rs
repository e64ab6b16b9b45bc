//! Question 1 of the heavy top, exactly and in the exam's mixed bases.

mod common;

use common::{assert_same, e, q, top, vector};
use eom_cas::Expr;
use eom_frames::Vector;

fn l() -> Expr {
    Expr::param("l")
}

#[test]
fn unit_vectors_are_shared_and_in_presentation_order() {
    let tree = top();
    let names: Vec<&str> = tree
        .unit_vectors()
        .map(|u| tree.unit_vector_name(u))
        .collect();
    assert_eq!(names, ["x0", "y0", "z0", "u", "v", "w", "z1", "x1", "y1"]);
    let frame = |n| tree.frame(n).unwrap();
    assert_eq!(tree.born_in(e(&tree, "z0")), tree.referential());
    assert_eq!(tree.born_in(e(&tree, "u")), frame("a"));
    assert_eq!(tree.born_in(e(&tree, "z1")), frame("b"));
    assert_eq!(
        tree.basis(frame("b")),
        [e(&tree, "u"), e(&tree, "w"), e(&tree, "z1")]
    );
    assert_eq!(tree.basis(frame("a"))[2], tree.basis(tree.referential())[2]);
    let order: Vec<&str> = tree.frames().map(|f| tree.frame_name(f)).collect();
    assert_eq!(order, ["0", "a", "b", "1"]);
    assert_eq!(tree.parent(frame("1")), Some(frame("b")));
    let (angle, axis) = tree.rotation(frame("b")).unwrap();
    assert!(angle.equals(&q("theta", 0)));
    assert_eq!(axis, e(&tree, "u"));
    assert_eq!(tree.rotation(tree.referential()), None);
}

#[test]
fn the_rotation_order_given_does_not_matter() {
    let mut shuffled = common::top_rotations();
    shuffled.reverse();
    let tree = eom_frames::FrameTree::build(common::referential(), shuffled).unwrap();
    let names: Vec<&str> = tree
        .unit_vectors()
        .map(|u| tree.unit_vector_name(u))
        .collect();
    assert_eq!(names, ["x0", "y0", "z0", "u", "v", "w", "z1", "x1", "y1"]);
    assert_eq!(tree.spec_index(tree.frame("a").unwrap()), Some(2));
}

#[test]
fn the_intermediate_unit_vectors_on_the_referential() {
    let tree = top();
    let (psi, theta) = (q("psi", 0), q("theta", 0));
    let on_0 = |n| tree.resolve(&Vector::unit(e(&tree, n)), tree.referential());
    let u = vector(&tree, &[(psi.cos(), "x0"), (psi.sin(), "y0")]);
    let v = vector(&tree, &[(-psi.sin(), "x0"), (psi.cos(), "y0")]);
    assert_same(&tree, &on_0("u"), &u);
    assert_same(&tree, &on_0("v"), &v);
    let a = tree.frame("a").unwrap();
    let w = vector(&tree, &[(theta.cos(), "v"), (theta.sin(), "z0")]);
    let z1 = vector(&tree, &[(-theta.sin(), "v"), (theta.cos(), "z0")]);
    assert_same(&tree, &tree.resolve(&Vector::unit(e(&tree, "w")), a), &w);
    assert_same(&tree, &tree.resolve(&Vector::unit(e(&tree, "z1")), a), &z1);
}

#[test]
fn angular_velocities_are_the_rates_along_the_axes() {
    let tree = top();
    let omega = |f| tree.angular_velocity(tree.frame(f).unwrap());
    assert_same(&tree, &omega("0"), &Vector::zero());
    assert_same(&tree, &omega("a"), &vector(&tree, &[(q("psi", 1), "z0")]));
    let b = vector(&tree, &[(q("psi", 1), "z0"), (q("theta", 1), "u")]);
    assert_same(&tree, &omega("b"), &b);
    let one = vector(
        &tree,
        &[
            (q("psi", 1), "z0"),
            (q("theta", 1), "u"),
            (q("phi", 1), "z1"),
        ],
    );
    assert_same(&tree, &omega("1"), &one);
    assert_eq!(
        tree.show(&omega("1")).to_string(),
        "psi'*z0 + theta'*u + phi'*z1"
    );
}

#[test]
fn derivatives_of_the_intermediate_unit_vectors() {
    let tree = top();
    let (theta, psi_dot, theta_dot) = (q("theta", 0), q("psi", 1), q("theta", 1));
    let d = |n| tree.unit_vector_derivative(e(&tree, n));
    assert_same(&tree, &d("u"), &vector(&tree, &[(psi_dot.clone(), "v")]));
    let dw = vector(
        &tree,
        &[(-(&psi_dot * theta.cos()), "u"), (theta_dot.clone(), "z1")],
    );
    assert_same(&tree, &d("w"), &dw);
    let dz1 = vector(&tree, &[(&psi_dot * theta.sin(), "u"), (-theta_dot, "w")]);
    assert_same(&tree, &d("z1"), &dz1);
    assert_same(&tree, &d("z0"), &Vector::zero());
    assert_same(&tree, &d("v"), &vector(&tree, &[(-psi_dot, "u")]));
}

#[test]
fn velocity_and_acceleration_of_the_centre_of_mass() {
    let tree = top();
    let (theta, psi_dot, theta_dot) = (q("theta", 0), q("psi", 1), q("theta", 1));
    let og = vector(&tree, &[(l(), "z1")]);
    let v_g = tree.derivative(&og);
    let expected_v = vector(
        &tree,
        &[
            (l() * &psi_dot * theta.sin(), "u"),
            (-(l() * &theta_dot), "w"),
        ],
    );
    assert_same(&tree, &v_g, &expected_v);

    let a_g = tree.derivative(&v_g);
    let u_coefficient =
        l() * (q("psi", 2) * theta.sin() + Expr::int(2) * &psi_dot * &theta_dot * theta.cos());
    let expected_a = vector(
        &tree,
        &[
            (u_coefficient, "u"),
            (l() * &psi_dot * &psi_dot * theta.sin(), "v"),
            (-(l() * q("theta", 2)), "w"),
            (-(l() * &theta_dot * &theta_dot), "z1"),
        ],
    );
    assert_same(&tree, &a_g, &expected_a);
    assert_same(&tree, &tree.derivative_n(&og, 2), &expected_a);
}

#[test]
fn angular_acceleration_is_the_derivative_of_the_angular_velocity() {
    let tree = top();
    let one = tree.frame("1").unwrap();
    let (theta, psi_dot, theta_dot, phi_dot) =
        (q("theta", 0), q("psi", 1), q("theta", 1), q("phi", 1));
    // psi''*z0 + theta''*u + theta'*psi'*v + phi''*z1 + phi'*(psi' sin θ u − θ' w)
    let expected = vector(
        &tree,
        &[
            (q("psi", 2), "z0"),
            (q("theta", 2) + &phi_dot * &psi_dot * theta.sin(), "u"),
            (&theta_dot * &psi_dot, "v"),
            (-(&phi_dot * &theta_dot), "w"),
            (q("phi", 2), "z1"),
        ],
    );
    assert_same(&tree, &tree.angular_acceleration(one), &expected);
}

#[test]
fn dot_cross_and_equality_across_frames() {
    let tree = top();
    let (theta, psi) = (q("theta", 0), q("psi", 0));
    let unit = |n| Vector::unit(e(&tree, n));
    assert!(tree.dot(&unit("z1"), &unit("z0")).equals(&theta.cos()));
    assert!(tree.dot(&unit("w"), &unit("z0")).equals(&theta.sin()));
    assert!(tree.dot(&unit("u"), &unit("x0")).equals(&psi.cos()));
    assert!(tree.dot(&unit("u"), &unit("z1")).is_zero());
    // u × z0 = −v, in frame a where both live.
    assert_same(
        &tree,
        &tree.cross(&unit("u"), &unit("z0")),
        &vector(&tree, &[(Expr::int(-1), "v")]),
    );
    // z0 × u, z0 listed by a: v.
    assert_same(&tree, &tree.cross(&unit("z0"), &unit("u")), &unit("v"));
    // z1 × z0 = −sin θ u, kept on b's basis.
    assert_same(
        &tree,
        &tree.cross(&unit("z1"), &unit("z0")),
        &vector(&tree, &[(-theta.sin(), "u")]),
    );
    // A vector written in two bases can be zero without its terms being zero.
    let w_in_a = vector(&tree, &[(theta.cos(), "v"), (theta.sin(), "z0")]);
    let difference = &unit("w") - &w_in_a;
    assert_eq!(difference.terms().len(), 3);
    assert!(difference.is_zero(&tree));
    assert!(!unit("w").same_terms(&w_in_a) && unit("w").equals(&w_in_a, &tree));
    assert!(!unit("w").equals(&unit("z1"), &tree));
}

#[test]
fn rotation_matrices_compose_along_the_tree() {
    let tree = top();
    let f = |n| tree.frame(n).unwrap();
    let theta = q("theta", 0);
    let m = tree.rotation_matrix(f("a"), f("b"));
    let expected = [
        [Expr::one(), Expr::zero(), Expr::zero()],
        [Expr::zero(), theta.cos(), -theta.sin()],
        [Expr::zero(), theta.sin(), theta.cos()],
    ];
    for i in 0..3 {
        for j in 0..3 {
            assert!(m[i][j].equals(&expected[i][j]), "({i},{j}): {}", m[i][j]);
        }
    }
    // Between any two frames: entry (i, j) is from_i · to_j.
    for from in tree.frames() {
        for to in tree.frames() {
            let m = tree.rotation_matrix(from, to);
            for (i, a) in tree.basis(from).into_iter().enumerate() {
                for (j, b) in tree.basis(to).into_iter().enumerate() {
                    assert!(m[i][j].equals(&tree.unit_dot(a, b)));
                }
            }
        }
    }
}

#[test]
fn vector_algebra_merges_like_unit_vectors_and_drops_zeros() {
    let tree = top();
    let (x, y) = (Expr::param("x"), Expr::param("y"));
    let a = vector(&tree, &[(x.clone(), "w"), (y.clone(), "u")]);
    assert_eq!(tree.show(&a).to_string(), "y*u + x*w");
    let b = vector(&tree, &[(-x.clone(), "w"), (Expr::one(), "z0")]);
    let sum = &a + &b;
    assert_eq!(tree.show(&sum).to_string(), "z0 + y*u");
    assert!((&sum - &sum).has_no_terms());
    assert!(a.scale(&Expr::zero()).has_no_terms());
    assert_eq!(tree.show(&(-&a)).to_string(), "-y*u - x*w");
    assert_eq!(
        tree.show(&a.scale(&(&x + &y))).to_string(),
        "(x*y + y^2)*u + (x*y + x^2)*w"
    );
    assert!(a.coefficient(e(&tree, "w")).unwrap().equals(&x));
    assert_eq!(a.coefficient(e(&tree, "v")), None);
}

#[test]
fn derivatives_seen_from_a_moving_frame() {
    let tree = top();
    let f = |n| tree.frame(n).unwrap();
    let theta_dot = q("theta", 1);
    let relative = tree.relative_angular_velocity(f("1"), f("a"));
    assert_same(
        &tree,
        &relative,
        &vector(&tree, &[(theta_dot.clone(), "u"), (q("phi", 1), "z1")]),
    );
    let z1 = Vector::unit(e(&tree, "z1"));
    // Fixed in b, so fixed as seen from b and from 1.
    assert!(tree.derivative_relative_to(&z1, f("b")).has_no_terms());
    assert!(tree.derivative_relative_to(&z1, f("1")).has_no_terms());
    // Seen from a, z1 turns by theta about u only.
    assert_same(
        &tree,
        &tree.derivative_relative_to(&z1, f("a")),
        &vector(&tree, &[(-theta_dot.clone(), "w")]),
    );
    // Seen from the referential, it is the derivative.
    let og = vector(&tree, &[(l(), "z1")]);
    assert_same(
        &tree,
        &tree.derivative_relative_to(&og, tree.referential()),
        &tree.derivative(&og),
    );
    // Bour: d/dt|0 = d/dt|a + ω(a) × ·
    let seen_from_a = tree.derivative_relative_to(&og, f("a"));
    let transport = tree.cross(&tree.angular_velocity(f("a")), &og);
    assert!((&seen_from_a + &transport).equals(&tree.derivative(&og), &tree));
}
