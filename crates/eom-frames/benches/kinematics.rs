//! Building the heavy top's kinematics (heavy_top.md, question 1): the tree,
//! the angular velocities of a, b and 1, the derivatives of u, w and z1,
//! then v(G) and a(G) by differentiating l*z1 twice.

use criterion::{criterion_group, criterion_main, Criterion};
use eom_cas::Expr;
use eom_frames::{FrameSpec, FrameTree, RotationSpec, Vector};
use std::hint::black_box;

fn top() -> FrameTree {
    let q = |name| Expr::coord(name, 0);
    FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", q("psi"), "z0"),
            RotationSpec::new("b", ["u", "w", "z1"], "a", q("theta"), "u"),
            RotationSpec::new("1", ["x1", "y1", "z1"], "b", q("phi"), "z1"),
        ],
    )
    .expect("valid frames")
}

fn question_one() -> (FrameTree, Vec<Vector>) {
    let tree = top();
    let results = kinematics_of(&tree);
    (tree, results)
}

fn kinematics_of(tree: &FrameTree) -> Vec<Vector> {
    let mut results: Vec<Vector> = ["a", "b", "1"]
        .iter()
        .map(|f| tree.angular_velocity(tree.frame(f).unwrap()))
        .collect();
    for e in ["u", "w", "z1"] {
        results.push(tree.unit_vector_derivative(tree.unit_vector(e).unwrap()));
    }
    let og = Vector::term(tree.unit_vector("z1").unwrap(), Expr::param("l"));
    let v_g = tree.derivative(&og);
    let a_g = tree.derivative(&v_g);
    results.extend([v_g, a_g]);
    results
}

fn kinematics(c: &mut Criterion) {
    c.bench_function("heavy top question 1 (tree, ω, de/dt, v_G, a_G)", |b| {
        b.iter(|| black_box(question_one()))
    });
    c.bench_function("heavy top tree alone", |b| b.iter(|| black_box(top())));
    let tree = top();
    c.bench_function("heavy top ω, de/dt, v_G, a_G on a built tree", |b| {
        b.iter(|| black_box(kinematics_of(&tree)))
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
