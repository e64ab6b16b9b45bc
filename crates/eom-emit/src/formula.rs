//! The formulas of a derivation document, before any notation: a small
//! tree ([`Math`]) that says *what* is written (a named vector, a screw, a
//! relation, a boxed result) and that the text and LaTeX documents each
//! lay out in their own way.
//!
//! [`Notation`] builds the leaves from a derivation's expressions: every
//! scalar presented by `eom_cas`'s presenter in the model's reading order
//! (coordinates, parameters, unknowns), every vector on the document's
//! [`Basis`] with its common factor pulled out when each component is then
//! a single term. Resolving here, where every vector value of every
//! document passes, is what makes the choice of basis reach them all.

use std::borrow::Cow;

use eom_cas::present::{Presenter, Shape, SymbolOrder};
use eom_cas::{Expr, Symbol};
use eom_frames::{FrameId, FrameTree, UnitVector, Vector};
use eom_mech::checks::Answers;
use eom_mech::Derivation;

use crate::options::Basis;

/// A vector as it prints: an optional common factor and its terms, each a
/// coefficient and the name of its unit vector. No term is the zero vector.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct VectorForm {
    /// The factor pulled out, `l` in `l(ψ̇ sin θ û − θ̇ ŵ)`.
    pub factor: Option<Shape>,
    /// `(coefficient, unit vector name)`, in the vector's term order.
    pub terms: Vec<(Shape, String)>,
}

/// The quantities a document names rather than writes out.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Named {
    /// The angular velocity of a frame relative to the referential,
    /// `ω_{a/0}`.
    FrameAngularVelocity { frame: String, referential: String },
    /// The body's angular velocity, `ω`.
    AngularVelocity,
    /// The body's angular acceleration, `α`.
    AngularAcceleration,
    /// The velocity of a point, `v_G`.
    Velocity(String),
    /// The acceleration of a point, `a_G`.
    Acceleration(String),
    /// The angular momentum about a point, `H_O`.
    AngularMomentum(String),
    /// The dynamic moment about a point, `D_O`.
    DynamicMoment(String),
    /// The moment of the actions about a point, `M_O`.
    ActionMoment(String),
    /// The resultant of the actions, `R`.
    ActionResultant,
    /// The inertia operator about a point, `I_O`.
    Inertia(String),
    /// A screw of the body: which one, the body and the referential.
    Screw {
        kind: ScrewKind,
        body: String,
        referential: String,
    },
    /// Kinetic energy `T`.
    KineticEnergy,
    /// Potential energy `V`.
    PotentialEnergy,
    /// Jacobi's integral `h`.
    Jacobi,
    /// The Lagrangian: `L`, or `ℒ` when a parameter is named L.
    Lagrangian {
        /// Whether it is written in script (a parameter is named L).
        script: bool,
    },
    /// The mass matrix `M`.
    MassMatrix,
    /// The forcing `f`.
    Forcing,
    /// The determinant of the mass matrix, `det M`.
    Determinant,
    /// A vector written by its letter alone, bold (`X` in `H_O·X`).
    Vector(String),
    /// A partial velocity or partial angular velocity: ∂(quantity)/∂(speed).
    Partial { of: Box<Named>, speed: Symbol },
    /// Kane's generalized active force F_r (r from 1).
    GeneralizedActive(usize),
    /// Kane's generalized inertia force F_r* (r from 1).
    GeneralizedInertia(usize),
    /// The time derivative of a named quantity, d/dt(∂T/∂q̇).
    TimeDerivative(Box<Named>),
    /// Lagrange's generalized force Q_q of the loads V leaves out.
    GeneralizedForce(Symbol),
}

/// The four screws of the exam.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ScrewKind {
    /// `{𝒱}`.
    Kinematic,
    /// `{ℋ}`.
    Kinetic,
    /// `{𝒟}`.
    Dynamic,
    /// `{𝒜}`.
    Action,
}

/// A relation between two sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Relation {
    /// `=`.
    Equal,
    /// `≈`.
    Approximately,
    /// `≠`.
    NotEqual,
    /// `≥`.
    AtLeast,
    /// `>`.
    Greater,
}

/// What a formula writes.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Math {
    /// A presented scalar.
    Scalar(Shape),
    /// A presented vector.
    Vector(VectorForm),
    /// A named quantity.
    Name(Named),
    /// A unit vector, by name.
    UnitVector(String),
    /// `dX/dt` of a name or unit vector.
    Rate(Box<Math>),
    /// `d/dt(X)` of an expression.
    RateOf(Box<Math>),
    /// `a·b`.
    Dot(Box<Math>, Box<Math>),
    /// `a × b`.
    Cross(Box<Math>, Box<Math>),
    /// Factors written side by side: `m v_G`, `I_O(ω)` is [`Math::Apply`].
    Juxtapose(Vec<Math>),
    /// An operator applied to an argument: `I_O(ω)`.
    Apply(Box<Math>, Box<Math>),
    /// `a − b`, where `b` is parenthesized when it is a sum.
    Difference(Box<Math>, Box<Math>),
    /// Terms added: `a + b` (screws of the loads).
    Sum(Vec<Math>),
    /// A chain `a = b = c`: the first side, then each relation and side.
    Chain(Box<Math>, Vec<(Relation, Math)>),
    /// The constant of a first integral (`Cst`, `const`).
    Constant,
    /// A matrix on the basis of a frame (`[…]_b`), or plain.
    Matrix {
        rows: Vec<Vec<Shape>>,
        basis: Option<String>,
    },
    /// Items separated by commas (`θ = 0, π`).
    List(Vec<Math>),
    /// Items in parentheses (`(û, ŵ, ẑ₁)`).
    Tuple(Vec<Math>),
    /// Results side by side, set well apart (`φ̇ = φ̇₀,  θ = θ₀`).
    Facts(Vec<Math>),
    /// `head: body` (`sin θ = 0: θ = 0, π`).
    Labeled(Box<Math>, Box<Math>),
    /// A rotation chain: bases and the rotation (angle, axis) between each
    /// two.
    Rotations {
        bases: Vec<[String; 3]>,
        steps: Vec<(Shape, String)>,
    },
    /// Equations stacked and aligned on their relation.
    System(Vec<Math>),
}

impl Math {
    /// `self = other`.
    pub fn equals(self, other: Math) -> Math {
        self.related(Relation::Equal, other)
    }

    /// Appends `relation other` to a chain (or starts one).
    pub fn related(self, relation: Relation, other: Math) -> Math {
        match self {
            Math::Chain(first, mut rest) => {
                rest.push((relation, other));
                Math::Chain(first, rest)
            }
            first => Math::Chain(Box::new(first), vec![(relation, other)]),
        }
    }

    /// A name as a formula.
    pub fn name(n: Named) -> Math {
        Math::Name(n)
    }

    /// `dX/dt`.
    pub fn rate(self) -> Math {
        Math::Rate(Box::new(self))
    }

    /// `a·b`.
    pub fn dot(self, other: Math) -> Math {
        Math::Dot(Box::new(self), Box::new(other))
    }

    /// A symbol such as ψ̈ or θ₀.
    pub fn symbol(s: Symbol) -> Math {
        Math::Scalar(Shape::Symbol(s))
    }

    /// The number 0.
    pub fn zero() -> Math {
        Math::Scalar(Shape::int(0))
    }
}

/// The presenter, the names and the basis of one derivation's document:
/// a version-1 [`Derivation`] or a system's.
pub(crate) struct Notation<'d, D: Answers = Derivation> {
    presenter: Presenter,
    /// The basis vectors are written on.
    basis: Basis,
    /// The derivation whose expressions are presented.
    pub derivation: &'d D,
    /// Whether a vector written on one frame's basis alone is read in that
    /// basis's order in a mixed document too (systems; version-1
    /// documents keep the derivation's order, byte for byte).
    single_basis_in_its_order: bool,
}

impl<'d, D: Answers> Notation<'d, D> {
    /// The notation of a derivation: its model's names in reading order,
    /// its vectors on `basis`.
    pub fn new(derivation: &'d D, basis: Basis) -> Notation<'d, D> {
        let model = derivation.model();
        let names = model
            .coordinates
            .iter()
            .chain(&model.parameters)
            .chain(&model.unknowns)
            .map(|d| d.name.as_str());
        Notation {
            presenter: Presenter::new(SymbolOrder::new(names)),
            basis,
            derivation,
            single_basis_in_its_order: false,
        }
    }

    /// The frame every vector is resolved on, if one was chosen.
    pub fn basis(&self) -> Option<FrameId> {
        match self.basis {
            Basis::Mixed => None,
            Basis::Frame(f) => Some(f),
        }
    }

    /// The vector as the document writes it: as the derivation produced
    /// it, or resolved on the chosen basis (the same vector, other terms).
    pub fn written<'v>(&self, v: &'v Vector) -> Cow<'v, Vector> {
        match self.basis() {
            None => Cow::Borrowed(v),
            Some(frame) => Cow::Owned(self.tree().resolve(v, frame)),
        }
    }

    /// The vector on the one basis where it has the fewest terms, when that
    /// is fewer than it has as derived and its coefficients are no bigger:
    /// terms on unit vectors that are combinations of others (v̂ of ŵ and
    /// ẑ₁) combined. None on a chosen basis, where every vector already is
    /// on one.
    pub fn combined(&self, v: &Vector) -> Option<Vector> {
        if self.basis().is_some() {
            return None;
        }
        let size = |v: &Vector| {
            let weight: usize = v
                .terms()
                .iter()
                .map(|(_, c)| c.numerator().terms().len() + c.denominator().len())
                .sum();
            (v.terms().len(), weight)
        };
        let (terms, weight) = size(v);
        let tree = self.tree();
        tree.frames()
            .map(|f| tree.resolve(v, f))
            .filter(|r| {
                let (t, w) = size(r);
                t < terms && w <= weight
            })
            .min_by_key(size)
    }

    /// The frame tree.
    pub fn tree(&self) -> &'d FrameTree {
        &self.derivation.model().tree
    }

    /// The presented shape of a scalar.
    pub fn shape(&self, e: &Expr) -> Shape {
        self.presenter.present(e).shape
    }

    /// A scalar as a formula.
    pub fn scalar(&self, e: &Expr) -> Math {
        Math::Scalar(self.shape(e))
    }

    /// A scalar or a vector, as a formula.
    pub fn value(&self, v: &eom_mech::evaluate::Value) -> Math {
        match v {
            eom_mech::evaluate::Value::Scalar(e) => self.scalar(e),
            eom_mech::evaluate::Value::Vector(v) => self.vector(v),
        }
    }

    /// The name of a unit vector.
    pub fn unit_name(&self, e: UnitVector) -> String {
        self.tree().unit_vector_name(e).to_string()
    }

    /// The name of a frame.
    pub fn frame_name(&self, f: FrameId) -> String {
        self.tree().frame_name(f).to_string()
    }

    /// The names of a frame's unit vectors.
    pub fn basis_names(&self, f: FrameId) -> [String; 3] {
        self.tree().basis(f).map(|e| self.unit_name(e))
    }

    /// The printed form of a vector already [`Notation::written`], its
    /// common factor pulled out when every component then is a single term.
    pub fn form_of_written(&self, v: &Vector) -> VectorForm {
        let ordered = self.in_reading_order(v);
        let coefficients: Vec<Expr> = ordered.iter().map(|(_, c)| c.clone()).collect();
        let (factor, rest) = self.presenter.common_factor(&coefficients);
        let terms = ordered
            .iter()
            .zip(&rest)
            .map(|((e, _), c)| (self.shape(c), self.unit_name(*e)))
            .collect();
        VectorForm { factor, terms }
    }

    /// The terms of a vector already [`Notation::written`], every
    /// coefficient as it is (for the machine-readable terms).
    pub fn terms_of_written(&self, v: &Vector) -> Vec<(String, Shape)> {
        self.in_reading_order(v)
            .iter()
            .map(|(e, c)| (self.unit_name(*e), self.shape(c)))
            .collect()
    }

    /// The terms in the order they are read: on a chosen basis, the basis's
    /// own order (x̂₁, ŷ₁, ẑ₁ even when ẑ₁ was born higher in the tree);
    /// mixed, the derivation's.
    pub(crate) fn in_reading_order(&self, v: &Vector) -> Vec<(UnitVector, Expr)> {
        let mut terms: Vec<(UnitVector, Expr)> = v.terms().to_vec();
        let tree = self.tree();
        let single = || {
            tree.frames()
                .find(|&f| terms.iter().all(|(e, _)| tree.position_in(*e, f).is_some()))
        };
        let frame = match self.basis() {
            Some(frame) => Some(frame),
            None if self.single_basis_in_its_order && terms.len() > 1 => single(),
            None => None,
        };
        if let Some(frame) = frame {
            terms.sort_by_key(|(e, _)| tree.position_in(*e, frame).unwrap_or(usize::MAX));
        }
        terms
    }

    /// This notation, reading a vector on one frame's basis alone in that
    /// basis's order even in a mixed document (ω(1) = w₁ x̂₁ + w₂ ŷ₁ + w₃ ẑ₁).
    pub fn reading_single_bases_in_order(mut self) -> Self {
        self.single_basis_in_its_order = true;
        self
    }

    /// This notation, writing the differences of each triple's names in
    /// their cyclic order (`SymbolOrder::with_cycle`).
    pub fn with_cycles(mut self, cycles: &[[&str; 3]]) -> Self {
        let order = cycles
            .iter()
            .fold(self.presenter.order().clone(), |o, c| o.with_cycle(*c));
        self.presenter = Presenter::new(order);
        self
    }

    /// A vector as a formula, on the document's basis.
    pub fn vector(&self, v: &Vector) -> Math {
        Math::Vector(self.form_of_written(&self.written(v)))
    }

    /// The body's frame name and the referential's.
    pub fn body_and_referential(&self) -> (String, String) {
        let tree = self.tree();
        (
            self.frame_name(self.derivation.model().body().frame),
            self.frame_name(tree.referential()),
        )
    }

    /// The name of one of the body's screws.
    pub fn screw_name(&self, kind: ScrewKind) -> Math {
        let (body, referential) = self.body_and_referential();
        Math::Name(Named::Screw {
            kind,
            body,
            referential,
        })
    }

    /// The presented rows of a matrix.
    pub fn matrix_rows<R: AsRef<[Expr]>>(&self, rows: &[R]) -> Vec<Vec<Shape>> {
        rows.iter()
            .map(|r| r.as_ref().iter().map(|e| self.shape(e)).collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_grows_at_its_end() {
        let chain = Math::zero()
            .equals(Math::Constant)
            .related(Relation::AtLeast, Math::zero());
        let Math::Chain(_, rest) = chain else {
            panic!("a chain")
        };
        assert_eq!(rest.len(), 2);
        assert_eq!(rest[1].0, Relation::AtLeast);
    }
}
