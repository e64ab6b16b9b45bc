//! `equations of ...`: the Newton–Euler equations of an isolated set, with
//! the reactions of the joints on its boundary, cross-checked against
//! Kane's equations.

mod derived;

const DOUBLE_PENDULUM: &str = include_str!("../../../models/systems/double_pendulum.eom");

fn system(text: &str) -> eom_mech::SystemDerivation {
    derived::system("isolations.eom", text)
}

#[test]
fn every_isolation_of_the_double_pendulum_agrees_with_kane() {
    let d = system(DOUBLE_PENDULUM);
    assert_eq!(d.isolations.len(), 3);
    for isolation in &d.isolations {
        assert!(!isolation.equations.is_empty());
        for e in &isolation.equations {
            assert!(e.agrees, "{}: {}", isolation.label, e.applied);
        }
    }
}

#[test]
fn rod_one_alone_carries_the_force_of_rod_two_with_the_opposite_sign() {
    let text = format!("{DOUBLE_PENDULUM}\nequations of 1 moment at O on z0\n");
    let d = system(&text);
    let rod_one = d.isolations.last().unwrap();
    assert_eq!(rod_one.boundary.len(), 2, "both hinges bound rod 1");
    assert!(rod_one.equations[0].agrees);
}

#[test]
fn an_ideal_joints_reaction_left_out_fails_the_cross_check() {
    // The hinge at O declares no reaction, and rod 1's resultant needs it.
    let text = format!("{DOUBLE_PENDULUM}\nequations of 1 resultant on x1\n");
    let d = system(&text);
    assert!(!d.isolations.last().unwrap().equations[0].agrees);
}
