//! Times each phase of the heavy top's derivation (a profiling aid).
use std::time::Instant;

fn main() {
    let text = include_str!("../../../models/heavy_top.eom");
    let checked = eom_lang::load("heavy_top.eom", text.as_bytes()).unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    let n = 200;
    let t = Instant::now();
    for _ in 0..n {
        eom_lang::load("heavy_top.eom", text.as_bytes()).unwrap();
    }
    println!("load (parse and check): {:?}", t.elapsed() / n);
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::lower(&checked).unwrap();
    }
    println!("lower: {:?}", t.elapsed() / n);
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::derive(&model).unwrap();
    }
    println!("derive: {:?}", t.elapsed() / n);
    let omega = model.tree.angular_velocity(model.body().frame);
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::dynamics::kinetics(
            &model,
            model.point_named("O").expect("the top has O"),
            &omega,
        )
        .unwrap();
    }
    println!("kinetics: {:?}", t.elapsed() / n);
    let d = eom_mech::derive(&model).unwrap();
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::lagrange::cross_check(&model, &d.energy, &d.actions, &omega, &d.solved).unwrap();
    }
    println!("lagrange: {:?}", t.elapsed() / n);
    let residuals: Vec<_> = d.equations.iter().map(|e| e.residual()).collect();
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::solved::solve(&residuals, model.coordinate_symbols(2), None, String::new)
            .unwrap();
    }
    println!("solve: {:?}", t.elapsed() / n);
    let t = Instant::now();
    for _ in 0..n {
        let mut i = d.integrals.clone();
        eom_mech::integrals::verify(&mut i, &d.solved);
    }
    println!("verify integrals: {:?}", t.elapsed() / n);
    let t = Instant::now();
    for _ in 0..n {
        eom_mech::approximation::steady_motions(&model, &residuals[1..2]);
    }
    println!("steady: {:?}", t.elapsed() / n);
}
