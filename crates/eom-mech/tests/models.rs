//! Every model in `models/` lowers and derives; the Lagrange cross-check
//! agrees with Newton–Euler; every first integral is verified.

use std::path::PathBuf;

fn models() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "eom"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_model_derives_and_agrees_with_lagrange() {
    let paths = models();
    assert!(paths.len() >= 5, "{paths:?}");
    for path in paths {
        let text = std::fs::read(&path).unwrap();
        let checked = eom_lang::load(&path.display().to_string(), &text)
            .unwrap_or_else(|d| panic!("{}", d.render()));
        let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
        let derivation =
            eom_mech::derive(&model).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            derivation.lagrange.agrees,
            "{}: Lagrange disagrees",
            path.display()
        );
        assert!(
            derivation.solved.accelerations.is_some(),
            "{}",
            path.display()
        );
        for i in &derivation.integrals {
            assert!(
                i.verified,
                "{}: integral {} not verified",
                path.display(),
                i.expression
            );
        }
        // A steady relation never reduces to a contradiction such as
        // −1 = 0 by dividing out the factors it is made of.
        for s in &derivation.steady_motions {
            assert!(
                s.relation.as_rational().is_none(),
                "{}: steady relation {} (assuming {:?})",
                path.display(),
                s.relation,
                s.assumptions
            );
        }
        println!(
            "{}: {} equations, {} integrals",
            path.display(),
            derivation.equations.len(),
            derivation.integrals.len()
        );
    }
}

/// The cross-check can fail: Newton–Euler equations with a wrong term (a
/// gravity moment twice too large) disagree with Lagrange's.
#[test]
fn the_lagrange_check_rejects_a_wrong_equation() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom");
    let checked = eom_lang::load("heavy_top", &std::fs::read(path).unwrap()).unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    let d = eom_mech::derive(&model).unwrap();
    let omega = model.tree.angular_velocity(model.body.frame);
    let mut residuals: Vec<eom_cas::Expr> = d.equations.iter().map(|e| e.residual()).collect();
    let extra = eom_cas::Expr::param("m")
        * eom_cas::Expr::param("g")
        * eom_cas::Expr::param("l")
        * eom_cas::Expr::coord("theta", 0).sin();
    residuals[1] = &residuals[1] - &extra;
    let wrong = eom_mech::solved::solve(&residuals, model.coordinate_symbols(2)).unwrap();
    let check =
        eom_mech::lagrange::cross_check(&model, &d.energy, &d.actions, &omega, &wrong).unwrap();
    assert!(!check.agrees);
    let right =
        eom_mech::lagrange::cross_check(&model, &d.energy, &d.actions, &omega, &d.solved).unwrap();
    assert!(right.agrees);
}
