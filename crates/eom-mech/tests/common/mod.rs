//! The heavy top built by hand (the model language lowers the same thing).

use eom_cas::{Expr, Rational, Symbol};
use eom_frames::{FrameSpec, FrameTree, RotationSpec, Vector};
use eom_mech::model::*;

/// The points of [`heavy_top`], in its order.
const O: PointId = PointId(0);
const G: PointId = PointId(1);
pub fn p(n: &str) -> Expr {
    Expr::param(n)
}

pub fn heavy_top() -> Model {
    let tree = FrameTree::build(
        FrameSpec::new("0", ["x0", "y0", "z0"]),
        vec![
            RotationSpec::new("a", ["u", "v", "z0"], "0", Expr::coord("psi", 0), "z0"),
            RotationSpec::new("b", ["u", "w", "z1"], "a", Expr::coord("theta", 0), "u"),
            RotationSpec::new("1", ["x1", "y1", "z1"], "b", Expr::coord("phi", 0), "z1"),
        ],
    )
    .unwrap();
    let e = |n: &str| tree.unit_vector(n).unwrap();
    let frame = |n: &str| tree.frame(n).unwrap();
    let dim = |kg, m, s| Some(Dimension::new(kg, m, s));
    let declared = |name: &str, dimension| Declared {
        name: name.into(),
        dimension,
    };
    let zero = Expr::zero;
    Model {
        title: "Heavy symmetric top".into(),
        coordinates: ["psi", "theta", "phi"]
            .iter()
            .map(|n| declared(n, None))
            .collect(),
        parameters: vec![
            declared("m", dim(1, 0, 0)),
            declared("g", dim(0, 1, -2)),
            declared("l", dim(0, 1, 0)),
            declared("A", dim(1, 2, 0)),
            declared("C", dim(1, 2, 0)),
        ],
        unknowns: vec![
            declared("N", dim(1, 1, -2)),
            declared("F_u", dim(1, 1, -2)),
            declared("F_v", dim(1, 1, -2)),
        ],
        points: vec![
            Point {
                name: "O".into(),
                kind: PointKind::Fixed(frame("0")),
            },
            Point {
                name: "G".into(),
                kind: PointKind::Offset {
                    base: O,
                    offset: Vector::term(e("z1"), p("l")),
                },
            },
        ],
        particles: vec![],
        bodies: vec![Body {
            frame: frame("1"),
            mass: p("m"),
            center: G,
            inertia: InertiaSpec {
                at: O,
                frame: frame("1"),
                matrix: [
                    [p("A"), zero(), zero()],
                    [zero(), p("A"), zero()],
                    [zero(), zero(), p("C")],
                ],
            },
        }],
        joints: vec![Joint {
            kind: JointKind::Spherical,
            moment: Vector::zero(),
            at: O,
            from: frame("0"),
            on: frame("1"),
            reaction: Vector::from_terms([
                (e("z0"), Expr::unknown("N")),
                (e("u"), Expr::unknown("F_u")),
                (e("v"), Expr::unknown("F_v")),
            ]),
        }],
        gravity: Some(Gravity {
            magnitude: p("g"),
            direction: Vector::term(e("z0"), Expr::int(-1)),
        }),
        forces: vec![],
        torques: vec![],
        equations: None,
        approximations: vec![Approximation {
            quantity: Quantity::AngularMomentum(O, BodySet::All),
            value: ModelExpr::Vector(Vector::term(e("z1"), p("C") * Expr::coord("phi", 1))),
            label: "approximate H(O) = C*phi'*z1".into(),
        }],
        checks: vec![],
        speeds: None,
        constraints: Vec::new(),
        dependent: Vec::new(),
        constrained: None,
        linearizations: Vec::new(),
        isolations: Vec::new(),
        method: None,
        values: vec![("m".into(), Rational::new(1.into(), 2.into()))],
        initial: vec![(Symbol::coord("theta", 0), Rational::new(1.into(), 2.into()))],
        tree,
    }
}
