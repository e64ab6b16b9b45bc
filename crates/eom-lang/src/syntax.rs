//! The syntax tree: what the text says, with a byte span on every node.
//!
//! Plain data, built by [`crate::parse`]. Nothing is resolved yet: names are
//! text, and statement order is the order of the file. Sums and products are
//! n-ary so that a long flat expression never becomes a deep tree.

use num_rational::BigRational;

use crate::source::{SourceFile, Span};

/// A parsed model file.
#[derive(Clone, Debug)]
pub struct SyntaxTree {
    /// The text the spans point into.
    pub source: SourceFile,
    /// The statements, in file order.
    pub statements: Vec<Statement>,
}

/// A name as written (`psi`, `z1`, `0`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ident {
    /// The text of the name.
    pub text: String,
    /// Where it is written.
    pub span: Span,
}

/// One statement (a line, or a `body { ... }` block).
#[derive(Clone, Debug)]
pub struct Statement {
    /// What it says.
    pub kind: StatementKind,
    /// The whole statement.
    pub span: Span,
}

/// The statement forms of the language.
#[derive(Clone, Debug)]
pub enum StatementKind {
    /// `model "TITLE"`.
    Model {
        /// The title without its quotes.
        title: String,
        /// Where the quoted title is.
        title_span: Span,
    },
    /// `referential NAME (e1, e2, e3)`.
    Referential {
        /// The frame name.
        name: Ident,
        /// Its unit vectors.
        basis: [Ident; 3],
    },
    /// `coordinates q1 [UNIT], q2, ...`.
    Coordinates(Vec<Declaration>),
    /// `parameters p1 [UNIT], ...`.
    Parameters(Vec<Declaration>),
    /// `unknowns r1 [UNIT], ...`.
    Unknowns(Vec<Declaration>),
    /// `frame NAME (e1, e2, e3) = rotate PARENT by ANGLE about AXIS`.
    Frame {
        /// The new frame.
        name: Ident,
        /// Its unit vectors.
        basis: [Ident; 3],
        /// The frame it is rotated from.
        parent: Ident,
        /// The rotation angle.
        angle: Expr,
        /// The rotation axis, a unit vector of the parent.
        axis: Ident,
    },
    /// `point NAME fixed in FRAME` or `point NAME = POINT (+|-) VECTOR`.
    Point {
        /// The new point.
        name: Ident,
        /// How it is placed.
        placement: Placement,
    },
    /// `body FRAME { ... }`.
    Body {
        /// The frame the body is attached to.
        frame: Ident,
        /// The lines of the block.
        items: Vec<BodyItem>,
    },
    /// `particle NAME mass EXPR at POINT`.
    Particle {
        /// Its name (a body name).
        name: Ident,
        /// Its mass.
        mass: Expr,
        /// Where it is.
        point: Ident,
    },
    /// `joint spherical|revolute|prismatic|fixed ... between F1 and F2
    /// [reaction VECTOR] [moment VECTOR]`.
    Joint {
        /// Which joint, with its axis.
        form: JointForm,
        /// `at POINT` (optional for a prismatic joint only).
        point: Option<Ident>,
        /// The frame that exerts the reaction.
        from: Ident,
        /// The frame of the body it acts on.
        to: Ident,
        /// The reaction force, written with the unknowns.
        reaction: Option<Expr>,
        /// The reaction moment about the point, written with the unknowns.
        moment: Option<Expr>,
    },
    /// `gravity EXPR along VECTOR`.
    Gravity {
        /// The field strength (m/s²).
        magnitude: Expr,
        /// Its direction.
        direction: Expr,
    },
    /// `force NAME at POINT = VECTOR`.
    Force {
        /// The name of the load.
        name: Ident,
        /// Where it acts.
        point: Ident,
        /// The force.
        vector: Expr,
    },
    /// `torque NAME on FRAME = VECTOR`.
    Torque {
        /// The name of the load.
        name: Ident,
        /// The body frame it acts on.
        frame: Ident,
        /// The torque.
        vector: Expr,
    },
    /// `speeds u1 = EXPR, u2 = EXPR, ...`.
    Speeds(Vec<SpeedDefinition>),
    /// `equations of B1, B2 moment at POINT on X1, ...` or
    /// `equations of B1, ... resultant on X1, ...`.
    EquationsOf {
        /// The isolated bodies, as named (`all` included).
        bodies: Vec<BodyReference>,
        /// The moment point, for the moment equation; `None` for the
        /// resultant.
        point: Option<Ident>,
        /// The projection vectors.
        axes: Vec<Expr>,
    },
    /// `method kane|lagrange|newton-euler`.
    Method {
        /// The method.
        method: crate::model::Method,
        /// Where its name is written.
        name_span: Span,
    },
    /// `equations moment at POINT on X1, X2, ...`.
    Equations {
        /// The moment point.
        point: Ident,
        /// The projection vectors.
        axes: Vec<Expr>,
    },
    /// `constraint EXPR = EXPR`: a scalar relation, or a vector one (three).
    Constraint {
        /// The left side.
        left: Expr,
        /// The right side.
        right: Expr,
    },
    /// `rolling B on F at P [reaction VECTOR]`.
    Rolling {
        /// The rolling body.
        body: Ident,
        /// The body or referential it rolls on.
        on: Ident,
        /// The contact point.
        point: Ident,
        /// The force `on` exerts on `body` at the contact, with unknowns.
        reaction: Option<Expr>,
    },
    /// `dependent q, x', ...`: what the constraints eliminate.
    Dependent(Vec<Variable>),
    /// `linearize about q = EXPR, q' = EXPR, ...`.
    Linearize(Vec<Nominal>),
    /// `approximate QUANTITY = EXPR`.
    Approximate {
        /// The quantity replaced.
        quantity: Expr,
        /// What replaces it.
        value: Expr,
    },
    /// `check QUANTITY = EXPR`.
    Check {
        /// The left side.
        left: Expr,
        /// The right side.
        right: Expr,
    },
    /// `check equation EXPR = EXPR`.
    CheckEquation {
        /// The left side.
        left: Expr,
        /// The right side.
        right: Expr,
    },
    /// `check integral EXPR`.
    CheckIntegral {
        /// The claimed first integral.
        integral: Expr,
    },
    /// `values p = NUMBER, ...`.
    Values(Vec<Assignment>),
    /// `initial q = NUMBER, q' = NUMBER, ...`.
    Initial(Vec<Assignment>),
}

/// `q = EXPR` or `q' = EXPR` in `linearize about`.
#[derive(Clone, Debug)]
pub struct Nominal {
    /// The coordinate, rate or speed held.
    pub target: Variable,
    /// Its nominal value.
    pub value: Expr,
}

/// The joint kinds as written, with the axis of those that have one.
#[derive(Clone, Debug)]
pub enum JointForm {
    /// `joint spherical`.
    Spherical,
    /// `joint revolute ... about AXIS`.
    Revolute(Expr),
    /// `joint prismatic along AXIS ...`.
    Prismatic(Expr),
    /// `joint fixed`.
    Fixed,
}

/// `u1 = EXPR` in `speeds`.
#[derive(Clone, Debug)]
pub struct SpeedDefinition {
    /// The speed's name.
    pub name: Ident,
    /// Its definition.
    pub definition: Expr,
    /// The whole `u1 = EXPR`.
    pub span: Span,
}

/// A body named in a list: its name, or `all`.
#[derive(Clone, Debug)]
pub enum BodyReference {
    /// A body's (its frame's) or a particle's name.
    Named(Ident),
    /// `all`: every body and particle.
    All(Span),
}

/// A declared name with its optional unit.
#[derive(Clone, Debug)]
pub struct Declaration {
    /// The declared name.
    pub name: Ident,
    /// `[UNIT]`, if written.
    pub unit: Option<UnitExpr>,
}

/// How a point is placed.
#[derive(Clone, Debug)]
pub enum Placement {
    /// `fixed in FRAME`.
    FixedIn(Ident),
    /// `= POINT`, `= POINT + VECTOR` or `= POINT - VECTOR`.
    Offset(Position),
}

/// `POINT`, `POINT + VECTOR` or `POINT - VECTOR`.
#[derive(Clone, Debug)]
pub struct Position {
    /// The point it is measured from.
    pub base: Ident,
    /// The vector from `base` to the new point; for `POINT - VECTOR` this is
    /// already the negated vector (`O - a*x + b*y` gives `-a*x + b*y`).
    pub offset: Option<Expr>,
    /// The whole `POINT ± VECTOR`.
    pub span: Span,
}

/// One line of a body block.
#[derive(Clone, Debug)]
pub struct BodyItem {
    /// What it says.
    pub kind: BodyItemKind,
    /// The whole line.
    pub span: Span,
}

/// The lines a body block may hold.
#[derive(Clone, Debug)]
pub enum BodyItemKind {
    /// `mass EXPR`.
    Mass(Expr),
    /// `center NAME = POINT (+|-) VECTOR`.
    Center {
        /// The mass center's name.
        name: Ident,
        /// Where it is.
        position: Position,
    },
    /// `inertia at POINT in FRAME = ...`.
    Inertia {
        /// The point the inertia is about.
        point: Ident,
        /// The frame the matrix is written in.
        frame: Ident,
        /// The matrix.
        matrix: InertiaMatrix,
    },
}

/// An inertia matrix as written.
#[derive(Clone, Debug)]
pub enum InertiaMatrix {
    /// `diag(a, b, c)`.
    Diagonal(Box<[Expr; 3]>),
    /// `[[a, b, c], [d, e, f], [g, h, i]]`, rows first.
    Full(Box<[[Expr; 3]; 3]>),
}

/// `NAME = NUMBER` in `values` or `initial`.
#[derive(Clone, Debug)]
pub struct Assignment {
    /// The parameter, or the coordinate with 0 or 1 prime.
    pub target: Variable,
    /// The exact value.
    pub value: BigRational,
    /// Where the (signed) number is written.
    pub value_span: Span,
}

/// A name in an expression, with its primes: `psi`, `psi''`, `theta_0`,
/// `phi'_0`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Variable {
    /// The name without primes (`phi` in `phi'_0`; `theta_0` in `theta_0`).
    pub name: String,
    /// How many primes follow the name.
    pub primes: u32,
    /// Whether `_0` follows the primes (`phi'_0`).
    pub initial: bool,
    /// The whole token.
    pub span: Span,
}

/// An expression node.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// The text it covers (with its brackets, when bracketed).
    pub span: Span,
}

/// The expression forms.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// An exact number; `text` is as written (a run of digits may also name a
    /// frame or a body, as in `omega(1)`).
    Number {
        /// The exact value.
        value: BigRational,
        /// The literal as written.
        text: String,
    },
    /// A bare name.
    Variable(Variable),
    /// `name(args)`: a function or a derived quantity; `H(O; 1, 2)` has a
    /// point before its `;`.
    Call {
        /// The function name.
        function: Ident,
        /// What comes before a `;` (the point of `H(O; 1, 2)`).
        point: Option<Box<Expr>>,
        /// The arguments (after the `;`, when there is one).
        args: Vec<Expr>,
    },
    /// `all` as an argument: every body (`T(all)`).
    All,
    /// `-x`.
    Negate(Box<Expr>),
    /// `a + b - c`: each term with whether it is subtracted (the first never is).
    Sum(Vec<(bool, Expr)>),
    /// `a * b / c`: each factor with whether it divides (the first never does).
    Product(Vec<(bool, Expr)>),
    /// `base ^ exponent`.
    Power(Box<Expr>, Box<Expr>),
}

/// A unit as written between brackets: a product of powers of unit names.
#[derive(Clone, Debug)]
pub struct UnitExpr {
    /// The factors, each with its name, exponent (negated when after `/`).
    pub factors: Vec<UnitFactor>,
    /// The whole `[...]`.
    pub span: Span,
}

/// One `name^exponent` of a unit (a bracketed group is flattened into its
/// factors, with the exponents multiplied).
#[derive(Clone, Debug)]
pub struct UnitFactor {
    /// `kg`, `m`, `s`, `N`, `rad` or `1` (anything else is an error later).
    pub name: Ident,
    /// The rational exponent.
    pub exponent: BigRational,
}

impl Expr {
    /// The number this expression is, when it is a literal (possibly negated).
    pub fn as_literal(&self) -> Option<BigRational> {
        match &self.kind {
            ExprKind::Number { value, .. } => Some(value.clone()),
            ExprKind::Negate(inner) => inner.as_literal().map(|v| -v),
            _ => None,
        }
    }
}
