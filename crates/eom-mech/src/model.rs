//! The mechanical system a derivation starts from: plain data, every
//! expression exact, every frame and unit vector resolved.
//!
//! This is what the model language lowers a `.eom` file into; nothing here
//! refers to source text except the labels that reports quote. Points are
//! [`PointId`]s, the checked model's own indices (lowering keeps the
//! points in its order), so an error about a point can be shown at the
//! statement that defines it.

use eom_cas::{Expr, Rational, Symbol};
use eom_frames::{FrameId, FrameTree, UnitVector, Vector};
pub use eom_lang::model::PointId;
pub use eom_lang::units::Dimension;

/// A declared name with its dimension, when units are given.
#[derive(Clone, Debug)]
pub struct Declared {
    /// The name as written.
    pub name: String,
    /// Its dimension, `None` when the model gives no units.
    pub dimension: Option<Dimension>,
}

/// How a point is defined.
#[derive(Clone, Debug)]
pub enum PointKind {
    /// At rest in a frame (`point O fixed in 0`).
    Fixed(FrameId),
    /// `base + offset`.
    Offset {
        /// The point it is measured from.
        base: PointId,
        /// The position vector from `base`.
        offset: Vector,
    },
}

/// A named point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its name.
    pub name: String,
    /// Its definition.
    pub kind: PointKind,
}

/// The inertia operator as given.
#[derive(Clone, Debug)]
pub struct InertiaSpec {
    /// The point it is given at (the mass center or a fixed point).
    pub at: PointId,
    /// The frame whose basis its matrix is written on.
    pub frame: FrameId,
    /// The symmetric matrix (off-diagonal entries are −∫xy dm).
    pub matrix: [[Expr; 3]; 3],
}

/// The one rigid body of a version-1 model.
#[derive(Clone, Debug)]
pub struct Body {
    /// The frame it is attached to.
    pub frame: FrameId,
    /// Its mass.
    pub mass: Expr,
    /// Its mass center.
    pub center: PointId,
    /// Its inertia operator.
    pub inertia: InertiaSpec,
}

/// What a joint lets the body of `on` do relative to the frame `from`.
#[derive(Clone, Debug)]
pub enum JointKind {
    /// A ball joint: the two material points at its point move together.
    Spherical,
    /// A hinge: as a ball joint, and the relative rotation is about the axis.
    Revolute(Vector),
    /// A slider: no relative rotation, relative motion along the axis only.
    Prismatic(Vector),
    /// A weld: no relative motion.
    Fixed,
    /// Rolling without slipping at a contact point that moves in both
    /// bodies: its kinematics are constraints of the model
    /// ([`Model::constraints`]), not checked as a joint's.
    Rolling,
}

/// A frictionless joint.
#[derive(Clone, Debug)]
pub struct Joint {
    /// What it allows.
    pub kind: JointKind,
    /// Where it acts.
    pub at: PointId,
    /// The frame that exerts the reaction.
    pub from: FrameId,
    /// The frame of the body it acts on.
    pub on: FrameId,
    /// The reaction force, written with the unknowns (zero when not asked
    /// for).
    pub reaction: Vector,
    /// The reaction moment about `at`, written with the unknowns (zero when
    /// not asked for).
    pub moment: Vector,
}

/// A point mass.
#[derive(Clone, Debug)]
pub struct Particle {
    /// Its name.
    pub name: String,
    /// Its mass.
    pub mass: Expr,
    /// The point it is at.
    pub at: PointId,
}

/// A uniform gravity field.
#[derive(Clone, Debug)]
pub struct Gravity {
    /// Its magnitude `g`.
    pub magnitude: Expr,
    /// Its direction (`-z0`).
    pub direction: Vector,
}

/// An applied force.
#[derive(Clone, Debug)]
pub struct Force {
    /// Its name.
    pub name: String,
    /// Its point of application.
    pub at: PointId,
    /// The force.
    pub vector: Vector,
}

/// An applied torque (a couple).
#[derive(Clone, Debug)]
pub struct Torque {
    /// Its name.
    pub name: String,
    /// The frame (body) it acts on.
    pub on: FrameId,
    /// The torque.
    pub vector: Vector,
}

/// Which projections of the moment equation to form.
#[derive(Clone, Debug)]
pub struct Projection {
    /// The moment point.
    pub at: PointId,
    /// The unit vectors to project on.
    pub axes: Vec<UnitVector>,
}

/// A derived quantity that checks and approximations refer to.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// `omega(F)`.
    AngularVelocity(FrameId),
    /// `alpha(F)`.
    AngularAcceleration(FrameId),
    /// `v(P)`.
    Velocity(PointId),
    /// `a(P)`.
    Acceleration(PointId),
    /// `H(P)` or `H(P; B, …)`.
    AngularMomentum(PointId, BodySet),
    /// `D(P)` or `D(P; B, …)`.
    DynamicMoment(PointId, BodySet),
    /// `p(B, …)`.
    Momentum(BodySet),
    /// `T(B, …)`.
    KineticEnergy(BodySet),
    /// `V(B, …)`.
    PotentialEnergy(BodySet),
}

/// The bodies a derived quantity sums over.
#[derive(Clone, Debug, PartialEq)]
pub enum BodySet {
    /// Every body and particle (`T(all)`).
    All,
    /// The bodies and particles named (a body by its frame's name).
    Named(Vec<String>),
}

impl BodySet {
    /// Whether the set holds the body or particle named `name`.
    pub fn contains(&self, name: &str) -> bool {
        match self {
            BodySet::All => true,
            BodySet::Named(names) => names.iter().any(|n| n == name),
        }
    }
}

/// An expression of checks and approximations: ordinary scalars and
/// vectors mixed with derived quantities, evaluated once the derivation
/// knows them.
#[derive(Clone, Debug)]
pub enum ModelExpr {
    /// A scalar.
    Scalar(Expr),
    /// A vector.
    Vector(Vector),
    /// A derived quantity.
    Quantity(Quantity),
    /// Negation.
    Neg(Box<ModelExpr>),
    /// Sum.
    Add(Box<ModelExpr>, Box<ModelExpr>),
    /// Difference.
    Sub(Box<ModelExpr>, Box<ModelExpr>),
    /// Product (scalar·scalar, scalar·vector).
    Mul(Box<ModelExpr>, Box<ModelExpr>),
    /// Quotient by a scalar.
    Div(Box<ModelExpr>, Box<ModelExpr>),
    /// Rational power of a scalar.
    Pow(Box<ModelExpr>, Rational),
    /// Dot product.
    Dot(Box<ModelExpr>, Box<ModelExpr>),
    /// Cross product.
    Cross(Box<ModelExpr>, Box<ModelExpr>),
    /// A function of a scalar.
    Function(Function, Box<ModelExpr>),
}

/// The scalar functions of the language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// sin.
    Sin,
    /// cos.
    Cos,
    /// tan.
    Tan,
    /// sqrt.
    Sqrt,
}

/// An approximation: a quantity replaced by a simpler expression.
#[derive(Clone, Debug)]
pub struct Approximation {
    /// The quantity replaced (`H(O)`).
    pub quantity: Quantity,
    /// What it is replaced by.
    pub value: ModelExpr,
    /// The statement as written, for reports.
    pub label: String,
}

/// What a check asserts.
#[derive(Clone, Debug)]
pub enum CheckKind {
    /// `check QUANTITY = EXPR`.
    Quantity(ModelExpr, ModelExpr),
    /// `check equation EXPR = EXPR`.
    Equation(ModelExpr, ModelExpr),
    /// `check integral EXPR`.
    Integral(ModelExpr),
    /// A check that cannot be decided (a dimension error inside it): it
    /// fails with this reason.
    Malformed(String),
}

/// A check statement.
#[derive(Clone, Debug)]
pub struct Check {
    /// What it asserts.
    pub kind: CheckKind,
    /// The statement as written, for reports.
    pub label: String,
    /// Its line in the model file.
    pub line: usize,
}

/// The whole system.
#[derive(Clone, Debug)]
pub struct Model {
    /// The title (`model "..."`), empty when not given.
    pub title: String,
    /// The rotation tree.
    pub tree: FrameTree,
    /// The generalized coordinates, in declaration order.
    pub coordinates: Vec<Declared>,
    /// The parameters, in declaration order.
    pub parameters: Vec<Declared>,
    /// The unknowns (reaction components), in declaration order.
    pub unknowns: Vec<Declared>,
    /// The points.
    pub points: Vec<Point>,
    /// The bodies, in declaration order (version 1 has one).
    pub bodies: Vec<Body>,
    /// The point masses.
    pub particles: Vec<Particle>,
    /// The joints.
    pub joints: Vec<Joint>,
    /// The gravity field, if any.
    pub gravity: Option<Gravity>,
    /// The applied forces.
    pub forces: Vec<Force>,
    /// The applied torques.
    pub torques: Vec<Torque>,
    /// The projections asked for, or `None` for the default.
    pub equations: Option<Projection>,
    /// The approximations.
    pub approximations: Vec<Approximation>,
    /// The checks.
    pub checks: Vec<Check>,
    /// The chosen speeds, `None` when the speeds are the rates.
    pub speeds: Option<crate::speeds::Speeds>,
    /// The constraints, one scalar relation each (a vector `constraint` or
    /// a `rolling` gives three), in file order.
    pub constraints: Vec<ConstraintRelation>,
    /// `dependent`: the coordinates (order 0), rates (order 1) or chosen
    /// speeds (order 0 of the speed's name) the constraints eliminate;
    /// empty when the engine chooses.
    pub dependent: Vec<Symbol>,
    /// What the constraints are, once classified, and the speeds they
    /// leave; `None` without constraints.
    pub constrained: Option<crate::constraints::Constrained>,
    /// The nominal motions of the `linearize` statements.
    pub linearizations: Vec<NominalMotion>,
    /// The Newton–Euler isolations asked for (`equations of ...`).
    pub isolations: Vec<Isolation>,
    /// The `method` asked for, if any: a single body is then derived as a
    /// system.
    pub method: Option<Method>,
    /// Default parameter values for simulation.
    pub values: Vec<(String, Rational)>,
    /// Default initial values (`q_0` as `Symbol::Coord{q, 0}`, rates as order 1).
    pub initial: Vec<(Symbol, Rational)>,
}

impl Model {
    /// The body of a version-1 model: the first (and only) one.
    pub fn body(&self) -> &Body {
        &self.bodies[0]
    }

    /// The coordinate symbols of order `order`, in declaration order.
    pub fn coordinate_symbols(&self, order: u32) -> Vec<Symbol> {
        self.coordinates
            .iter()
            .map(|c| Symbol::coord(&c.name, order))
            .collect()
    }

    /// The unknowns' symbols.
    pub fn unknown_symbols(&self) -> Vec<Symbol> {
        self.unknowns
            .iter()
            .map(|u| Symbol::unknown(&u.name))
            .collect()
    }

    /// The point `id`.
    pub fn point(&self, id: PointId) -> &Point {
        &self.points[id.0]
    }

    /// The name of point `id`.
    pub fn point_name(&self, id: PointId) -> &str {
        &self.points[id.0].name
    }

    /// The point named `name`.
    pub fn point_named(&self, name: &str) -> Option<PointId> {
        self.points.iter().position(|p| p.name == name).map(PointId)
    }

    /// Whether `s` is a parameter that is positive by what it measures: a
    /// mass, a length or a moment of inertia (by its unit).
    pub fn is_positive_parameter(&self, s: &Symbol) -> bool {
        matches!(s, Symbol::Param(_))
            && self.dimension_of(s).is_some_and(|d| {
                [
                    Dimension::mass(),
                    Dimension::length(),
                    Dimension::new(1, 2, 0),
                ]
                .contains(&d)
            })
    }

    /// Whether the model declares `name` (a parameter, a coordinate or an
    /// unknown), so that a name the derivation makes up must avoid it.
    pub fn declares(&self, name: &str) -> bool {
        [&self.parameters, &self.coordinates, &self.unknowns]
            .iter()
            .any(|list| list.iter().any(|d| d.name == name))
    }

    /// The dimension of a symbol, when units are given.
    pub fn dimension_of(&self, s: &Symbol) -> Option<Dimension> {
        let find = |list: &[Declared], n: &str| {
            list.iter()
                .find(|d| d.name == n)
                .and_then(|d| d.dimension.clone())
        };
        match s {
            Symbol::Time => Some(Dimension::new(0, 0, 1)),
            Symbol::Pi => Some(Dimension::dimensionless()),
            Symbol::Param(n) => find(&self.parameters, n),
            Symbol::Unknown(n) => find(&self.unknowns, n),
            Symbol::Coord { name, order } | Symbol::Initial { name, order } => {
                let base = self
                    .coordinates
                    .iter()
                    .find(|c| c.name == **name)
                    .map(|c| c.dimension.clone().unwrap_or_default())?;
                Some(base.per_time(*order))
            }
        }
    }

    /// Whether the model gives units.
    pub fn has_units(&self) -> bool {
        self.parameters.iter().any(|p| p.dimension.is_some())
    }
}

/// How a system's equations are formed (`method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Kane's method (the default for systems).
    Kane,
    /// Lagrange's equations, cross-checked by Kane's.
    Lagrange,
    /// Newton–Euler equations of the isolations beyond each joint,
    /// cross-checked by Kane's.
    NewtonEuler,
}

/// `linearize about ...`: what the nominal motion holds.
#[derive(Clone, Debug)]
pub struct NominalMotion {
    /// The statement as written.
    pub label: String,
    /// Its line in the model file.
    pub line: usize,
    /// Each coordinate (order 0), rate (order 1) or chosen speed (order 0
    /// of its name) held, with its value.
    pub held: Vec<(Symbol, Expr)>,
}

/// One scalar relation of a `constraint` or `rolling` statement.
#[derive(Clone, Debug)]
pub struct ConstraintRelation {
    /// The statement as written, with the component of a vector one
    /// (`rolling 1 on 0 at P, along x0`).
    pub label: String,
    /// Its line in the model file.
    pub line: usize,
    /// Left side minus right side, in q, q̇ and t: zero on the motion.
    pub residual: Expr,
    /// Whether it is a component of a `rolling` statement: one that the
    /// holonomic constraints imply is then dropped, not an error.
    pub from_rolling: bool,
}

/// `equations of B1, ... moment at P on ...` or `... resultant on ...`.
#[derive(Clone, Debug)]
pub struct Isolation {
    /// The statement as written.
    pub label: String,
    /// The bodies' and particles' names.
    pub bodies: Vec<String>,
    /// The moment point, `None` for the resultant equation.
    pub moment_at: Option<PointId>,
    /// The axes projected on.
    pub axes: Vec<Vector>,
}
