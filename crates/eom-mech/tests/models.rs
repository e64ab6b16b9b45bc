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
            derivation.solved.accelerations().is_some(),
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
    let omega = model.tree.angular_velocity(model.body().frame);
    let mut residuals: Vec<eom_cas::Expr> = d.equations.iter().map(|e| e.residual()).collect();
    let extra = eom_cas::Expr::param("m")
        * eom_cas::Expr::param("g")
        * eom_cas::Expr::param("l")
        * eom_cas::Expr::coord("theta", 0).sin();
    residuals[1] = &residuals[1] - &extra;
    let wrong = eom_mech::solved::solve(&residuals, model.coordinate_symbols(2), None, String::new)
        .unwrap();
    let check =
        eom_mech::lagrange::cross_check(&model, &d.energy, &d.actions, &omega, &wrong).unwrap();
    assert!(!check.agrees);
    let right =
        eom_mech::lagrange::cross_check(&model, &d.energy, &d.actions, &omega, &d.solved).unwrap();
    assert!(right.agrees);
}

/// The heavy top's text with its `equations` line replaced.
fn heavy_top_with(equations: &str, coordinates: &str) -> Result<eom_mech::Derivation, String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom");
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace(
            "equations moment at O on z0, u, z1      # optional; this is also the default here",
            equations,
        )
        .replace("coordinates psi, theta, phi ", coordinates);
    let checked = eom_lang::load("variant", text.as_bytes()).map_err(|d| d.render())?;
    let model = eom_mech::lower(&checked).map_err(|d| d.render())?;
    eom_mech::derive(&model).map_err(|e| e.to_string())
}

/// Projections that do not give one independent equation per coordinate
/// are refused with a reason, never a panic or a non-square "mass matrix".
#[test]
fn projections_must_determine_every_acceleration() {
    let plain = "coordinates psi, theta, phi ";
    assert!(heavy_top_with("equations moment at O on z0, u, z1", plain).is_ok());
    let four = heavy_top_with("equations moment at O on z0, u, z1, v", plain).unwrap_err();
    assert!(
        four.contains("4 projection axes for 3 coordinates"),
        "{four}"
    );
    let two = heavy_top_with("equations moment at O on z0, u", plain).unwrap_err();
    assert!(two.contains("2 projection axes for 3 coordinates"), "{two}");
    let repeated = heavy_top_with("equations moment at O on z0, z0, u", plain).unwrap_err();
    assert!(repeated.contains("not independent"), "{repeated}");
    let extra = heavy_top_with(
        "equations moment at O on z0, u, z1, v",
        "coordinates psi, theta, phi, chi ",
    )
    .unwrap_err();
    assert!(extra.contains("coordinate `chi` moves nothing"), "{extra}");
}

fn derive_text(text: &str) -> eom_mech::Derivation {
    let checked =
        eom_lang::load("inline", text.as_bytes()).unwrap_or_else(|d| panic!("{}", d.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|d| panic!("{}", d.render()));
    eom_mech::derive(&model).unwrap()
}

/// First integrals belong to the motion, not to the axes the equations are
/// written on: projected on x0, y0, z0 the top still has its spin integral.
#[test]
fn integrals_are_found_on_every_axis_of_the_tree() {
    let on_fixed_axes = heavy_top_with(
        "equations moment at O on x0, y0, z0",
        "coordinates psi, theta, phi ",
    )
    .unwrap();
    let default = heavy_top_with(
        "equations moment at O on z0, u, z1",
        "coordinates psi, theta, phi ",
    )
    .unwrap();
    assert_eq!(on_fixed_axes.integrals.len(), 3);
    for i in &default.integrals {
        assert!(
            on_fixed_axes
                .integrals
                .iter()
                .any(|j| j.expression.equals(&i.expression)),
            "{} missing",
            i.expression
        );
    }
    assert!(on_fixed_axes.integrals.iter().all(|i| i.verified));
}

/// A frame turned as a function of time is driven by a load the model does
/// not list: T + V is not conserved and is not offered as an integral.
#[test]
fn an_imposed_rotation_works() {
    let d = derive_text(
        r#"model "Top on a turntable"
referential 0 (x0, y0, z0)
coordinates theta, phi
parameters m [kg], g [m/s^2], l [m], A [kg*m^2], C [kg*m^2], Omega [1/s]
frame a (u, v, z0)   = rotate 0 by Omega*t about z0
frame b (u, w, z1)   = rotate a by theta about u
frame 1 (x1, y1, z1) = rotate b by phi about z1
point O fixed in 0
body 1 {
  mass m
  center G = O + l*z1
  inertia at O in 1 = diag(A, A, C)
}
gravity g along -z0
equations moment at O on u, z1
"#,
    );
    assert!(
        d.integrals
            .iter()
            .all(|i| i.origin != eom_mech::integrals::Origin::Energy),
        "energy listed"
    );
    assert!(d.energy.working_loads.is_empty());
    assert_eq!(
        d.energy.imposed,
        [eom_mech::integrals::Imposed::Rotation {
            frame: "a".into(),
            constant_rate: true
        }]
    );
    assert!(d.integrals.iter().all(|i| i.verified));
}

/// A false check says what differs, left minus right: a side written 0
/// has every dimension, a vector difference is printed whole, and a
/// constant ratio between the sides is named.
#[test]
fn a_failed_check_names_the_difference() {
    let d = heavy_top_with(
        "equations moment at O on z0, u, z1\ncheck equation theta'' = 0\ncheck omega(b) = psi'*z0 + theta'*w\ncheck equation A*theta'' = m*g*l*sin(theta)\ncheck omega(b) = 2*psi'*z0 + 2*theta'*u\ncheck equation psi' = -psi'",
        "coordinates psi, theta, phi ",
    )
    .unwrap();
    let reasons: Vec<&str> = d
        .checks
        .iter()
        .map(|c| c.reason.as_deref().unwrap_or(""))
        .collect();
    assert!(d.checks.iter().all(|c| !c.holds), "{reasons:?}");
    assert!(
        reasons[0].starts_with("the left side minus the right side is"),
        "{}",
        reasons[0]
    );
    assert!(!reasons[0].contains("dimension"), "{}", reasons[0]);
    assert!(
        reasons[1].contains("*u") && reasons[1].contains("*w"),
        "{}",
        reasons[1]
    );
    assert!(
        reasons[2].starts_with("the left side minus the right side is"),
        "{}",
        reasons[2]
    );
    let ratios: Vec<Option<String>> = d
        .checks
        .iter()
        .map(|c| {
            c.discrepancy
                .as_ref()?
                .ratio
                .as_ref()
                .map(|r| r.to_string())
        })
        .collect();
    assert_eq!(
        ratios,
        [None, None, None, Some("1/2".into()), Some("-1".into())]
    );
    assert!(
        reasons[3].ends_with("the left side is 1/2 times the right"),
        "{}",
        reasons[3]
    );
    assert!(
        reasons[4].contains("is 2*psi'") && reasons[4].ends_with("the opposite of the right"),
        "{}",
        reasons[4]
    );
}

/// The canonical form writes sin²θ as 1 − cos²θ; the factoring of det M
/// still finds the singular configurations: a top hanging below its joint
/// has det M = (A + m l²)² C sin²θ, which arrives as one expanded sum.
#[test]
fn singular_configurations_are_found_inside_a_factor() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("center G = O + l*z1", "center G = O - l*z1")
        .replace("inertia at O in 1", "inertia at G in 1");
    let d = derive_text(&text);
    let theta = eom_cas::Symbol::coord("theta", 0);
    assert!(
        d.solved.singularities().iter().any(|s| s
            .zeros
            .as_ref()
            .is_some_and(|(q, zeros)| *q == theta && zeros.len() == 2)),
        "{:?}",
        d.solved
            .singularities()
            .iter()
            .map(|s| s.factor.to_string())
            .collect::<Vec<_>>()
    );
}

/// A force constant in the referential is conservative: a steady push at
/// the tip enters V as −F·OP, and T + V is conserved.
#[test]
fn a_constant_force_has_a_potential() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/heavy_top.eom");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("l [m], A", "l [m], L [m], F [N], A")
        .replace(
            "point O fixed in 0",
            "point O fixed in 0\npoint P = O + L*z1",
        )
        .replace(
            "gravity g along -z0",
            "gravity g along -z0\nforce push at P = F*x0",
        );
    let d = derive_text(&text);
    assert!(
        d.energy.working_loads.is_empty(),
        "{:?}",
        d.energy.working_loads
    );
    assert_eq!(d.energy.conservative_loads, ["gravity", "push"]);
    assert!(d.energy.potential.mentions(&eom_cas::Symbol::param("F")));
    let energy = d
        .integrals
        .iter()
        .find(|i| i.origin == eom_mech::integrals::Origin::Energy)
        .expect("T + V is conserved");
    assert!(energy.verified);
    assert!(d.lagrange.agrees);
    // A push that turns with the body works: no potential, no energy integral.
    let turning = derive_text(&text.replace("F*x0", "F*x1"));
    assert_eq!(turning.energy.working_loads, ["push"]);
}

/// A compound pendulum's a(G) differentiates its own frame's unit vectors
/// (v(G) = d θ̇ x̂ₐ): their derivatives are shown; the heavy top's body
/// frame (x̂₁, ŷ₁), which no point uses, stays out.
#[test]
fn body_frame_unit_vectors_the_kinematics_differentiate_are_shown() {
    let text = "model \"Compound pendulum\"\nreferential 0 (x0, y0, z0)\ncoordinates theta\nparameters m, g, d, A\nframe 1 (xa, ya, z0) = rotate 0 by theta about z0\npoint O fixed in 0\nbody 1 {\n  mass m\n  center G = O - d*ya\n  inertia at G in 1 = diag(A, A, A)\n}\njoint spherical at O between 0 and 1\ngravity g along -y0\n";
    let checked = eom_lang::load("compound.eom", text.as_bytes()).unwrap();
    let model = eom_mech::lower(&checked).unwrap();
    let d = eom_mech::derive(&model).unwrap();
    let names: Vec<&str> = d
        .kinematics
        .unit_vector_derivatives
        .iter()
        .map(|(e, _)| d.model.tree.unit_vector_name(*e))
        .collect();
    assert_eq!(names, ["xa", "ya"]);
    let top = heavy_top_with(
        "equations moment at O on z0, u, z1",
        "coordinates psi, theta, phi ",
    )
    .unwrap();
    assert!(top
        .kinematics
        .unit_vector_derivatives
        .iter()
        .all(|(e, _)| !["x1", "y1"].contains(&top.model.tree.unit_vector_name(*e))));
}
