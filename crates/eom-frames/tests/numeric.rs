//! Numeric cross-check: random trees of 1 to 6 rotations about random
//! axes, by coordinates moving along q(t) = q0 + q1 t + q2 t²/2 (and by
//! fixed parameters, offsets and multiples), against nalgebra rotation
//! matrices and central finite differences.

use eom_cas::{Expr, Symbol};
use eom_frames::{FrameSpec, FrameTree, RotationSpec, UnitVector, Vector};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;

const TOLERANCE: f64 = 1e-9;
/// Step of the sixth-order central difference: truncation ~h⁶, rounding
/// ~ε/h, both far below the tolerance.
const STEP: f64 = 1e-3;

/// How a rotation's angle depends on its coordinate qₖ and parameter cₖ.
#[derive(Clone, Copy, Debug)]
enum AngleKind {
    Coordinate,
    CoordinatePlusTilt,
    FixedTilt,
    Double,
}

#[derive(Clone, Debug)]
struct RandomRotation {
    parent: usize,
    axis: usize,
    kind: AngleKind,
    /// q0, q1, q2 of the coordinate's trajectory.
    motion: [f64; 3],
    tilt: f64,
}

impl RandomRotation {
    fn coordinate(&self, order: u32, t: f64) -> f64 {
        let [q0, q1, q2] = self.motion;
        match order {
            0 => q0 + q1 * t + q2 * t * t / 2.0,
            1 => q1 + q2 * t,
            2 => q2,
            _ => 0.0,
        }
    }

    fn angle(&self, t: f64) -> f64 {
        let q = self.coordinate(0, t);
        match self.kind {
            AngleKind::Coordinate => q,
            AngleKind::CoordinatePlusTilt => q + self.tilt,
            AngleKind::FixedTilt => self.tilt,
            AngleKind::Double => 2.0 * q,
        }
    }
}

fn rotation_strategy(k: usize) -> impl Strategy<Value = RandomRotation> {
    let kind = prop_oneof![
        Just(AngleKind::Coordinate),
        Just(AngleKind::CoordinatePlusTilt),
        Just(AngleKind::FixedTilt),
        Just(AngleKind::Double),
    ];
    (
        0..k,
        0..3usize,
        kind,
        -3.2..3.2f64,
        -1.5..1.5f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
    )
        .prop_map(|(parent, axis, kind, q0, q1, q2, tilt)| RandomRotation {
            parent,
            axis,
            kind,
            motion: [q0, q1, q2],
            tilt,
        })
}

/// Rotation k (from 1) has a parent among the frames before it (0 is the
/// referential).
fn tree_strategy() -> impl Strategy<Value = Vec<RandomRotation>> {
    (1..=6usize).prop_flat_map(|n| (1..=n).map(rotation_strategy).collect::<Vec<_>>())
}

/// The symbolic tree; frame k is `f{k}`, its new unit vectors `e{k}_{i}`,
/// and the rotations are handed over in reverse.
struct Model {
    rotations: Vec<RandomRotation>,
    tree: FrameTree,
}

impl Model {
    fn new(rotations: Vec<RandomRotation>) -> Model {
        let frame_name = |k: usize| {
            if k == 0 {
                "0".to_owned()
            } else {
                format!("f{k}")
            }
        };
        let mut bases: Vec<[String; 3]> = vec![["x".into(), "y".into(), "z".into()]];
        let mut specs = Vec::new();
        for (i, r) in rotations.iter().enumerate() {
            let k = i + 1;
            let parent_basis = bases[r.parent].clone();
            let basis: [String; 3] = std::array::from_fn(|p| {
                if p == r.axis {
                    parent_basis[p].clone()
                } else {
                    format!("e{k}_{p}")
                }
            });
            let q = Expr::coord(&format!("q{k}"), 0);
            let c = Expr::param(&format!("c{k}"));
            let angle = match r.kind {
                AngleKind::Coordinate => q,
                AngleKind::CoordinatePlusTilt => q + c,
                AngleKind::FixedTilt => c,
                AngleKind::Double => q * 2,
            };
            specs.push(RotationSpec {
                name: frame_name(k),
                basis: basis.clone(),
                parent: frame_name(r.parent),
                angle,
                axis: parent_basis[r.axis].clone(),
            });
            bases.push(basis);
        }
        specs.reverse();
        let tree = FrameTree::build(FrameSpec::new("0", ["x", "y", "z"]), specs)
            .expect("a valid random tree");
        Model { rotations, tree }
    }

    /// The world matrix of frame k (0 is the referential) at time t: its
    /// columns are the frame's unit vectors on the referential's basis.
    fn world(&self, k: usize, t: f64) -> Matrix3<f64> {
        if k == 0 {
            return Matrix3::identity();
        }
        let r = &self.rotations[k - 1];
        let axis = Unit::new_normalize(Vector3::ith(r.axis, 1.0));
        self.world(r.parent, t) * Rotation3::from_axis_angle(&axis, r.angle(t)).into_inner()
    }

    /// The index k of a frame of the symbolic tree.
    fn index(&self, frame: eom_frames::FrameId) -> usize {
        let name = self.tree.frame_name(frame);
        name.strip_prefix('f')
            .map_or(0, |k| k.parse().expect("frame names are f{k}"))
    }

    fn value(&self, symbol: &Symbol, t: f64) -> Option<f64> {
        let rotation = |name: &str, prefix: char| {
            let k: usize = name.strip_prefix(prefix)?.parse().ok()?;
            self.rotations.get(k - 1)
        };
        match symbol {
            Symbol::Coord { name, order } => Some(rotation(name, 'q')?.coordinate(*order, t)),
            Symbol::Param(name) => Some(rotation(name, 'c')?.tilt),
            _ => None,
        }
    }

    fn eval(&self, e: &Expr, t: f64) -> f64 {
        e.eval(&|s| self.value(s, t))
            .expect("every symbol has a value")
    }

    /// A unit vector on the referential's basis, from the world matrix of
    /// the frame it is born in.
    fn unit_in_world(&self, e: UnitVector, t: f64) -> Vector3<f64> {
        let frame = self.tree.born_in(e);
        let position = self.tree.position_in(e, frame).unwrap();
        self.world(self.index(frame), t)
            .column(position)
            .into_owned()
    }

    /// A mixed-basis vector evaluated term by term, each unit vector taken
    /// from nalgebra: independent of the symbolic resolution.
    fn vector_in_world(&self, v: &Vector, t: f64) -> Vector3<f64> {
        v.terms()
            .iter()
            .map(|(e, c)| self.eval(c, t) * self.unit_in_world(*e, t))
            .sum()
    }
}

/// d/dt at 0 by the sixth-order central difference.
fn rate<T>(f: impl Fn(f64) -> T) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    let h = STEP;
    let d = |k: f64| f(k * h) - f(-k * h);
    (d(1.0) * 45.0 + d(2.0) * -9.0 + d(3.0)) * (1.0 / (60.0 * h))
}

fn close(actual: f64, expected: f64) -> bool {
    (actual - expected).abs() <= TOLERANCE * expected.abs().max(1.0)
}

fn assert_close_vector(
    actual: Vector3<f64>,
    expected: Vector3<f64>,
    what: &str,
) -> Result<(), TestCaseError> {
    for i in 0..3 {
        prop_assert!(
            close(actual[i], expected[i]),
            "{what}: {actual} vs {expected}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn rotation_matrices_agree_with_nalgebra(rotations in tree_strategy()) {
        let model = Model::new(rotations);
        for from in model.tree.frames() {
            for to in model.tree.frames() {
                let m = model.tree.rotation_matrix(from, to);
                let expected = model.world(model.index(from), 0.0).transpose() * model.world(model.index(to), 0.0);
                for i in 0..3 {
                    for j in 0..3 {
                        let actual = model.eval(&m[i][j], 0.0);
                        prop_assert!(close(actual, expected[(i, j)]), "M({from:?},{to:?})[{i}][{j}]: {actual} vs {}", expected[(i, j)]);
                    }
                }
            }
        }
    }

    #[test]
    fn angular_velocities_agree_with_the_skew_part_of_the_rotation_rate(rotations in tree_strategy()) {
        let model = Model::new(rotations);
        for frame in model.tree.frames() {
            let k = model.index(frame);
            let w = rate(|t| model.world(k, t)) * model.world(k, 0.0).transpose();
            let numeric = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let omega = model.tree.angular_velocity(frame);
            assert_close_vector(model.vector_in_world(&omega, 0.0), numeric, "ω")?;
            let on_referential = model.tree.components(&omega, model.tree.referential());
            let resolved = Vector3::from_fn(|i, _| model.eval(&on_referential[i], 0.0));
            assert_close_vector(resolved, numeric, "ω resolved")?;
        }
    }

    #[test]
    fn derivatives_agree_with_finite_differences(rotations in tree_strategy()) {
        let model = Model::new(rotations);
        for e in model.tree.unit_vectors() {
            let symbolic = model.tree.unit_vector_derivative(e);
            let numeric = rate(|t| model.unit_in_world(e, t));
            assert_close_vector(model.vector_in_world(&symbolic, 0.0), numeric, "de/dt")?;
            let second = model.tree.derivative(&symbolic);
            let numeric = rate(|t| model.vector_in_world(&symbolic, t));
            assert_close_vector(model.vector_in_world(&second, 0.0), numeric, "d²e/dt²")?;
        }
        for observer in model.tree.frames() {
            // Seen from the observer: the rate of the components on its basis.
            let k = model.index(observer);
            let on_observer = |v: Vector3<f64>, t: f64| model.world(k, t).transpose() * v;
            for e in model.tree.unit_vectors() {
                let symbolic = model.tree.derivative_relative_to(&Vector::unit(e), observer);
                let numeric = rate(|t| on_observer(model.unit_in_world(e, t), t));
                assert_close_vector(on_observer(model.vector_in_world(&symbolic, 0.0), 0.0), numeric, "de/dt relative")?;
            }
        }
        for frame in model.tree.frames() {
            let omega = model.tree.angular_velocity(frame);
            let numeric = rate(|t| model.vector_in_world(&omega, t));
            let alpha = model.tree.angular_acceleration(frame);
            assert_close_vector(model.vector_in_world(&alpha, 0.0), numeric, "angular acceleration")?;
        }
    }
}

#[test]
fn the_finite_difference_is_accurate_enough_to_fail() {
    // A wrong rate (sin' taken as sin) is caught far above the tolerance.
    let d = rate(f64::sin);
    assert!(close(d, 1.0) && !close(d, 0.0));
}
