//! The checked model: every name resolved, every expression typed.
//!
//! Produced by [`crate::check`]; plain data for the derivation to lower into
//! symbolic expressions and a frame tree. Identifiers are indices into the
//! model's own vectors. Expressions keep their structure as written (they are
//! not simplified), with each node's value kind and, when the model gives
//! units, its dimension.

use num_rational::BigRational;

use crate::source::{SourceFile, Span};
use crate::units::Dimension;

macro_rules! ids {
    ($($(#[$doc:meta])* $name:ident;)*) => {$(
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub usize);
    )*};
}

ids! {
    /// Index into [`Model::frames`].
    FrameId;
    /// Index into [`Model::unit_vectors`].
    UnitVectorId;
    /// Index into [`Model::coordinates`].
    CoordinateId;
    /// Index into [`Model::parameters`].
    ParameterId;
    /// Index into [`Model::unknowns`].
    UnknownId;
    /// Index into [`Model::points`].
    PointId;
    /// Index into [`Model::bodies`].
    BodyId;
    /// Index into [`Model::speeds`].
    SpeedId;
}

/// A checked model.
#[derive(Clone, Debug)]
pub struct Model {
    /// The text the spans point into.
    pub source: SourceFile,
    /// The `model "..."` title.
    pub title: Option<String>,
    /// Whether the model gives units (then every dimension is known).
    pub units_given: bool,
    /// Frames, parents before children; `frames[0]` is the referential.
    pub frames: Vec<Frame>,
    /// Unit vectors, each once even when two frames share it.
    pub unit_vectors: Vec<UnitVector>,
    /// Generalized coordinates, in declaration order.
    pub coordinates: Vec<Symbol>,
    /// Parameters, in declaration order.
    pub parameters: Vec<Symbol>,
    /// Unknowns (reaction components), in declaration order.
    pub unknowns: Vec<Symbol>,
    /// Points, each after the point it is measured from.
    pub points: Vec<Point>,
    /// The bodies and particles, in the order of the file.
    pub bodies: Vec<Body>,
    /// Joints.
    pub joints: Vec<Joint>,
    /// The uniform gravity field.
    pub gravity: Option<Gravity>,
    /// Applied forces.
    pub forces: Vec<Force>,
    /// Applied torques.
    pub torques: Vec<Torque>,
    /// The chosen generalized speeds (`speeds`), empty without the
    /// statement.
    pub speeds: Vec<Speed>,
    /// The requested projections of the moment equation, if given
    /// (`equations moment at ...`).
    pub equations: Option<Projections>,
    /// The isolations (`equations of B1, ... moment at|resultant ...`), in
    /// file order.
    pub isolations: Vec<Isolation>,
    /// `method ...`, with where its name is written.
    pub method: Option<(Method, Span)>,
    /// `constraint` statements, in file order.
    pub constraints: Vec<Constraint>,
    /// `rolling` statements, in file order.
    pub rollings: Vec<Rolling>,
    /// `dependent`: what the constraints eliminate, as named; empty when the
    /// engine chooses.
    pub dependent: Vec<Dependent>,
    /// `linearize` statements, in file order.
    pub linearizations: Vec<Linearization>,
    /// `approximate` statements, in file order.
    pub approximations: Vec<Approximation>,
    /// `check` statements, in file order.
    pub checks: Vec<Check>,
    /// `values`.
    pub values: Vec<ParameterValue>,
    /// `initial`.
    pub initial: Vec<InitialValue>,
}

impl Model {
    /// The referential's id.
    pub const REFERENTIAL: FrameId = FrameId(0);

    /// The frame named `name`.
    pub fn frame(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name).map(FrameId)
    }

    /// The unit vector named `name`.
    pub fn unit_vector(&self, name: &str) -> Option<UnitVectorId> {
        self.unit_vectors
            .iter()
            .position(|u| u.name == name)
            .map(UnitVectorId)
    }

    /// The point named `name`.
    pub fn point(&self, name: &str) -> Option<PointId> {
        self.points.iter().position(|p| p.name == name).map(PointId)
    }

    /// The coordinate named `name`.
    pub fn coordinate(&self, name: &str) -> Option<CoordinateId> {
        self.coordinates
            .iter()
            .position(|c| c.name == name)
            .map(CoordinateId)
    }

    /// The parameter named `name`.
    pub fn parameter(&self, name: &str) -> Option<ParameterId> {
        self.parameters
            .iter()
            .position(|p| p.name == name)
            .map(ParameterId)
    }

    /// The body or particle named `name`.
    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }

    /// The body attached to `frame`.
    pub fn body_on(&self, frame: FrameId) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.frame == Some(frame))
            .map(BodyId)
    }

    /// The speed named `name`.
    pub fn speed(&self, name: &str) -> Option<SpeedId> {
        self.speeds.iter().position(|s| s.name == name).map(SpeedId)
    }

    /// The unknown named `name`.
    pub fn unknown(&self, name: &str) -> Option<UnknownId> {
        self.unknowns
            .iter()
            .position(|u| u.name == name)
            .map(UnknownId)
    }

    /// The frames from the referential down to `frame`, both included.
    pub fn chain_to(&self, frame: FrameId) -> Vec<FrameId> {
        let mut chain = vec![frame];
        let mut current = frame;
        while let Some(rotation) = &self.frames[current.0].rotation {
            current = rotation.parent;
            chain.push(current);
        }
        chain.reverse();
        chain
    }
}

/// A frame: the referential, or a rotation of its parent.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Its name (`0`, `a`, `1`).
    pub name: String,
    /// Where it is declared.
    pub span: Span,
    /// Its right-handed unit vectors.
    pub basis: [UnitVectorId; 3],
    /// How it is obtained from its parent; `None` for the referential.
    pub rotation: Option<Rotation>,
}

/// `rotate PARENT by ANGLE about AXIS`.
#[derive(Clone, Debug)]
pub struct Rotation {
    /// The frame rotated.
    pub parent: FrameId,
    /// The angle (a dimensionless scalar).
    pub angle: Expr,
    /// The axis, shared by parent and child.
    pub axis: UnitVectorId,
    /// Its position (0, 1 or 2) in both bases.
    pub axis_index: usize,
}

/// A unit vector.
#[derive(Clone, Debug)]
pub struct UnitVector {
    /// Its name.
    pub name: String,
    /// Where it is first written.
    pub span: Span,
    /// The frame it was born in (the first frame, from the referential, that
    /// has it); a rotation axis also belongs to the frames rotated about it.
    pub frame: FrameId,
    /// Its position in that frame's basis.
    pub index: usize,
}

/// A declared coordinate, parameter or unknown.
#[derive(Clone, Debug)]
pub struct Symbol {
    /// Its name.
    pub name: String,
    /// Where it is declared.
    pub span: Span,
    /// Its dimension when the model gives units (a coordinate without a unit
    /// is an angle, dimensionless); `None` when the model gives none.
    pub dimension: Option<Dimension>,
}

/// A point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its name.
    pub name: String,
    /// Where it is declared.
    pub span: Span,
    /// How it is placed.
    pub placement: PointPlacement,
}

/// How a point is placed.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // plain data, a few per model
pub enum PointPlacement {
    /// At rest in a frame.
    FixedIn(FrameId),
    /// `base + offset` (`offset` is `None` for a point that coincides with
    /// `base`); the mass center is placed this way too.
    Offset {
        /// The point measured from (earlier in [`Model::points`]).
        base: PointId,
        /// The vector from `base` (a length).
        offset: Option<Expr>,
    },
}

/// A rigid body (`body FRAME { ... }`) or a particle (`particle NAME mass
/// EXPR at POINT`), and its mass data.
#[derive(Clone, Debug)]
pub struct Body {
    /// Its name: the frame's for a rigid body, the particle's own.
    pub name: String,
    /// The frame it is attached to; `None` for a particle.
    pub frame: Option<FrameId>,
    /// Its mass.
    pub mass: Expr,
    /// Its mass center (a particle's point).
    pub center: PointId,
    /// Its inertia; `None` for a particle.
    pub inertia: Option<Inertia>,
    /// `body FRAME`, or the whole `particle` statement.
    pub span: Span,
}

/// `inertia at POINT in FRAME = ...`.
#[derive(Clone, Debug)]
pub struct Inertia {
    /// The point it is about (the mass center, or a fixed point of the body).
    pub point: PointId,
    /// The frame the matrix is written in (the body's, or one it rotates
    /// from).
    pub frame: FrameId,
    /// Whether it was written `diag(...)`.
    pub diagonal: bool,
    /// The symmetric matrix, rows first (zeros filled in for `diag`).
    pub matrix: [[Expr; 3]; 3],
    /// The whole line.
    pub span: Span,
}

/// The kinds of joint. Whether the frames and points allow the joint is
/// the derivation's check, not the language's.
#[derive(Clone, Debug)]
pub enum JointKind {
    /// A frictionless ball joint: the point of both frames has one velocity.
    Spherical,
    /// A hinge: as spherical, and the frames turn relative to each other
    /// about `axis` only.
    Revolute {
        /// The hinge's axis (a dimensionless vector).
        axis: Expr,
    },
    /// A slider: the frames do not turn relative to each other, and the
    /// second moves relative to the first along `axis` only.
    Prismatic {
        /// The sliding direction (a dimensionless vector).
        axis: Expr,
    },
    /// A weld: the frames do not move relative to each other.
    Fixed,
}

/// A joint.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Which joint.
    pub kind: JointKind,
    /// Where it is (`at POINT`; optional for a prismatic joint only).
    pub point: Option<PointId>,
    /// The frame that exerts the reaction.
    pub from: FrameId,
    /// The frame of the body it acts on.
    pub to: FrameId,
    /// The force `from` exerts on the body of `to` at `point` (a force),
    /// written with the unknowns; `None` for an ideal joint whose reaction
    /// is not asked for.
    pub reaction: Option<Expr>,
    /// The reaction moment about `point` (a torque), written with the
    /// unknowns.
    pub moment: Option<Expr>,
    /// The statement.
    pub span: Span,
}

/// `gravity EXPR along VECTOR`.
#[derive(Clone, Debug)]
pub struct Gravity {
    /// The field strength (an acceleration).
    pub magnitude: Expr,
    /// Its direction (a dimensionless vector).
    pub direction: Expr,
    /// The statement.
    pub span: Span,
}

/// `force NAME at POINT = VECTOR`.
#[derive(Clone, Debug)]
pub struct Force {
    /// Its name.
    pub name: String,
    /// Where it acts.
    pub point: PointId,
    /// The force.
    pub vector: Expr,
    /// The statement.
    pub span: Span,
}

/// `torque NAME on FRAME = VECTOR`.
#[derive(Clone, Debug)]
pub struct Torque {
    /// Its name.
    pub name: String,
    /// The body frame it acts on.
    pub frame: FrameId,
    /// The torque.
    pub vector: Expr,
    /// The statement.
    pub span: Span,
}

/// `equations moment at POINT on X1, X2, ...`.
#[derive(Clone, Debug)]
pub struct Projections {
    /// The moment point.
    pub point: PointId,
    /// The vectors to project on.
    pub axes: Vec<Expr>,
    /// The statement.
    pub span: Span,
}

/// `u = EXPR` in `speeds`: a generalized speed.
#[derive(Clone, Debug)]
pub struct Speed {
    /// Its name.
    pub name: String,
    /// Its definition, in the coordinates and their rates (its dimension is
    /// the speed's).
    pub definition: Expr,
    /// The whole `u = EXPR`.
    pub span: Span,
}

/// `equations of B1, B2, ... moment at P on ...` or `... resultant on ...`:
/// Newton–Euler equations of an isolated set of bodies.
#[derive(Clone, Debug)]
pub struct Isolation {
    /// The bodies isolated (`all` is every body, in order).
    pub bodies: Vec<BodyId>,
    /// Which equation, projected on which axes.
    pub kind: IsolationKind,
    /// The statement.
    pub span: Span,
}

/// The two equations of an isolation.
#[derive(Clone, Debug)]
pub enum IsolationKind {
    /// The moment equation about `point`.
    Moment {
        /// The moment point.
        point: PointId,
        /// The vectors to project on (dimensionless).
        axes: Vec<Expr>,
    },
    /// The resultant (force) equation.
    Resultant {
        /// The vectors to project on (dimensionless).
        axes: Vec<Expr>,
    },
}

/// How to form the equations when no `equations` statement says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// `method kane`.
    Kane,
    /// `method lagrange`.
    Lagrange,
    /// `method newton-euler`.
    NewtonEuler,
}

impl Method {
    /// The word after `method`.
    pub fn keyword(self) -> &'static str {
        match self {
            Method::Kane => "kane",
            Method::Lagrange => "lagrange",
            Method::NewtonEuler => "newton-euler",
        }
    }
}

/// `approximate QUANTITY = EXPR`.
#[derive(Clone, Debug)]
pub struct Approximation {
    /// The derived quantity replaced.
    pub quantity: Derived,
    /// The quantity as written.
    pub quantity_expr: Expr,
    /// Its replacement (same kind and dimension).
    pub value: Expr,
    /// The statement.
    pub span: Span,
}

/// `constraint LEFT = RIGHT`: both sides scalars, or both vectors, of one
/// dimension; they may use `omega`, `v` and `r`.
#[derive(Clone, Debug)]
pub struct Constraint {
    /// The left side.
    pub left: Expr,
    /// The right side.
    pub right: Expr,
    /// The statement.
    pub span: Span,
    /// The statement's text, for reports.
    pub text: String,
}

/// `rolling B on F at P [reaction VECTOR]`.
#[derive(Clone, Debug)]
pub struct Rolling {
    /// The rolling body.
    pub body: BodyId,
    /// The body it rolls on; `None` for the referential.
    pub on: Option<BodyId>,
    /// The contact point.
    pub point: PointId,
    /// The force the surface exerts on the body at the contact (a force,
    /// written with the unknowns).
    pub reaction: Option<Expr>,
    /// The statement.
    pub span: Span,
    /// The statement's text, for reports.
    pub text: String,
}

/// One name of `dependent`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DependentName {
    /// A coordinate a holonomic constraint eliminates (`q3`).
    Coordinate(CoordinateId),
    /// A coordinate's rate, eliminated as a speed (`x'`).
    Rate(CoordinateId),
    /// A chosen speed (`u4`).
    Speed(SpeedId),
}

/// A name of `dependent`, where it is written.
#[derive(Clone, Copy, Debug)]
pub struct Dependent {
    /// What it names.
    pub name: DependentName,
    /// Where.
    pub span: Span,
}

/// `linearize about ...`: a nominal motion to linearize about.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// What the nominal motion holds, in the order written.
    pub nominal: Vec<NominalValue>,
    /// The statement.
    pub span: Span,
    /// The statement's text, for reports.
    pub text: String,
}

/// What a nominal value holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NominalTarget {
    /// A coordinate, held at its value.
    Coordinate(CoordinateId),
    /// A coordinate's rate, held constant.
    Rate(CoordinateId),
    /// A chosen speed, held constant.
    Speed(SpeedId),
}

/// `q = EXPR` of a nominal motion.
#[derive(Clone, Debug)]
pub struct NominalValue {
    /// What it holds.
    pub target: NominalTarget,
    /// Its value: parameters, initial values and numbers.
    pub value: Expr,
    /// `q = EXPR`.
    pub span: Span,
}

/// A `check` statement.
#[derive(Clone, Debug)]
pub struct Check {
    /// What is asserted.
    pub kind: CheckKind,
    /// The statement.
    pub span: Span,
    /// The statement's text, for reports.
    pub text: String,
}

/// The three forms of `check`. Sides of different dimensions are not an
/// input error: the check then fails, and each side's dimension is on its
/// expression.
#[derive(Clone, Debug)]
pub enum CheckKind {
    /// `check QUANTITY = EXPR`: equal once the accelerations are substituted.
    Quantity {
        /// The left side.
        left: Expr,
        /// The right side.
        right: Expr,
    },
    /// `check equation EXPR = EXPR`: holds on the equations of motion.
    Equation {
        /// The left side.
        left: Expr,
        /// The right side.
        right: Expr,
    },
    /// `check integral EXPR`: its time derivative vanishes on the motion.
    Integral {
        /// The claimed first integral (a scalar).
        integral: Expr,
    },
    /// A check whose expressions combine quantities of different
    /// dimensions (`T(1) + theta`): not an input error, but a check that
    /// fails with this reason, so the other checks still report.
    Malformed {
        /// What is wrong, with the hint.
        reason: String,
    },
}

/// `p = NUMBER` in `values`.
#[derive(Clone, Debug)]
pub struct ParameterValue {
    /// The parameter.
    pub parameter: ParameterId,
    /// Its exact value.
    pub value: BigRational,
    /// Where it is written.
    pub span: Span,
}

/// `q = NUMBER` or `q' = NUMBER` in `initial`.
#[derive(Clone, Debug)]
pub struct InitialValue {
    /// The coordinate.
    pub coordinate: CoordinateId,
    /// 0 for the value, 1 for the rate.
    pub derivative: u32,
    /// Its exact value.
    pub value: BigRational,
    /// Where it is written.
    pub span: Span,
}

/// Scalar or vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueKind {
    /// A number-valued quantity.
    Scalar,
    /// A vector (a combination of unit vectors).
    Vector,
}

/// A checked expression node.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What it is.
    pub node: Node,
    /// The text it covers.
    pub span: Span,
    /// Scalar or vector (a literal `0` takes the kind its place expects).
    pub kind: ValueKind,
    /// Its dimension when the model gives units; `None` without units, and
    /// for a literal `0`, which fits every dimension.
    pub dimension: Option<Dimension>,
}

/// The checked expression forms.
#[derive(Clone, Debug)]
pub enum Node {
    /// An exact number (the zero vector when its kind is vector).
    Number(BigRational),
    /// A coordinate's `derivative`-th time derivative (`psi''` is 2).
    Coordinate {
        /// The coordinate.
        id: CoordinateId,
        /// How many primes.
        derivative: u32,
    },
    /// `q_0` (derivative 0) or `q'_0` (derivative 1).
    InitialValue {
        /// The coordinate.
        id: CoordinateId,
        /// 0 or 1.
        derivative: u32,
    },
    /// A speed's `derivative`-th time derivative (`w1'` is 1).
    Speed {
        /// The speed.
        id: SpeedId,
        /// How many primes.
        derivative: u32,
    },
    /// A parameter.
    Parameter(ParameterId),
    /// An unknown.
    Unknown(UnknownId),
    /// A unit vector.
    UnitVector(UnitVectorId),
    /// Time, `t`.
    Time,
    /// `pi`.
    Pi,
    /// `-x`.
    Negate(Box<Expr>),
    /// A sum; each term with whether it is subtracted.
    Sum(Vec<(bool, Expr)>),
    /// A product; each factor with whether it divides (divisors are scalars).
    Product(Vec<(bool, Expr)>),
    /// `base ^ exponent` with a rational exponent.
    Power(Box<Expr>, BigRational),
    /// `sin cos tan sqrt dot cross`.
    Function(Function, Vec<Expr>),
    /// A derived quantity (in `approximate` and `check`; `omega`, `v` and
    /// `r` also in loads and `speeds`).
    Derived(Derived),
}

/// The functions of the language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    /// sin (dimensionless argument).
    Sin,
    /// cos (dimensionless argument).
    Cos,
    /// tan (dimensionless argument).
    Tan,
    /// Square root.
    Sqrt,
    /// Scalar product of two vectors.
    Dot,
    /// Vector product of two vectors.
    Cross,
}

/// The derived quantities, all relative to the referential.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Derived {
    /// `omega(F)`: angular velocity of a frame.
    AngularVelocity(FrameId),
    /// `alpha(F)`: angular acceleration of a frame.
    AngularAcceleration(FrameId),
    /// `v(P)`: velocity of a point; `v(P, B)`: velocity of the point of
    /// body B that coincides with P.
    Velocity(PointId, Option<BodyId>),
    /// `a(P)`: acceleration of a point.
    Acceleration(PointId),
    /// `r(P, Q)`: the position of the first point from the second.
    Position(PointId, PointId),
    /// `H(P)`, `H(P; B1, ...)`: angular momentum about a point (`H(P)` is
    /// that of every body).
    AngularMomentum(PointId, BodySet),
    /// `D(P)`, `D(P; B1, ...)`: dynamic moment about a point.
    DynamicMoment(PointId, BodySet),
    /// `p(B1, ...)`: linear momentum.
    LinearMomentum(BodySet),
    /// `T(B1, ...)`: kinetic energy.
    KineticEnergy(BodySet),
    /// `V(B1, ...)`: potential energy.
    PotentialEnergy(BodySet),
}

/// The bodies a derived quantity is of.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BodySet {
    /// `all`, or no set given (`H(O)`): every body and particle.
    All,
    /// The bodies listed, in the order written (each once).
    Some(Vec<BodyId>),
}
