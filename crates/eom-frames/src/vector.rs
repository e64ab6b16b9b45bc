//! [`Vector`]: a sum of scalar multiples of unit vectors of any frames,
//! kept in the mixed form the computation produced.
//!
//! The terms are sparse (zero coefficients dropped), sorted in
//! presentation order, one per unit vector. Whether a vector is zero or two
//! vectors are equal needs the tree, because `v` and `cos ψ y0 − sin ψ x0`
//! are the same vector with different terms: [`Vector::is_zero`] resolves
//! on one basis; [`Vector::same_terms`] is the literal comparison.

use std::ops::{Add, Mul, Neg, Sub};

use eom_cas::Expr;

use crate::algebra;
use crate::{FrameTree, UnitVector};

/// A vector over unit vectors of several frames of one [`FrameTree`].
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Vector {
    /// Sorted by unit vector, each at most once, no zero coefficient.
    terms: Vec<(UnitVector, Expr)>,
}

impl Vector {
    /// The zero vector (no terms).
    pub fn zero() -> Vector {
        Vector::default()
    }

    /// The unit vector `e` itself.
    pub fn unit(e: UnitVector) -> Vector {
        Vector::term(e, Expr::one())
    }

    /// `coefficient · e`.
    pub fn term(e: UnitVector, coefficient: Expr) -> Vector {
        Vector::from_terms([(e, coefficient)])
    }

    /// The sum of the terms, like unit vectors merged.
    pub fn from_terms(terms: impl IntoIterator<Item = (UnitVector, Expr)>) -> Vector {
        let mut v = Vector::zero();
        for (e, c) in terms {
            v.add_term(e, &c);
        }
        v
    }

    /// The terms in presentation order, each unit vector once, no zero
    /// coefficient.
    pub fn terms(&self) -> &[(UnitVector, Expr)] {
        &self.terms
    }

    /// The coefficient of `e` as written (not the component along `e`:
    /// other terms may have one too).
    pub fn coefficient(&self, e: UnitVector) -> Option<&Expr> {
        let i = self.terms.binary_search_by_key(&e, |(u, _)| *u).ok()?;
        Some(&self.terms[i].1)
    }

    /// Whether the vector has no term. A vector with terms may still be
    /// zero; see [`Vector::is_zero`].
    pub fn has_no_terms(&self) -> bool {
        self.terms.is_empty()
    }

    /// Adds `coefficient · e` in place.
    pub fn add_term(&mut self, e: UnitVector, coefficient: &Expr) {
        if coefficient.is_zero() {
            return;
        }
        match self.terms.binary_search_by_key(&e, |(u, _)| *u) {
            Ok(i) => {
                let sum = &self.terms[i].1 + coefficient;
                if sum.is_zero() {
                    self.terms.remove(i);
                } else {
                    self.terms[i].1 = sum;
                }
            }
            Err(i) => self.terms.insert(i, (e, coefficient.clone())),
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Vector) -> Vector {
        let mut out = Vec::with_capacity(self.terms.len() + other.terms.len());
        let (mut a, mut b) = (self.terms.iter().peekable(), other.terms.iter().peekable());
        loop {
            let next = match (a.peek(), b.peek()) {
                (Some((ea, _)), Some((eb, _))) if ea == eb => {
                    let ((e, ca), (_, cb)) = (a.next().expect("peeked"), b.next().expect("peeked"));
                    (*e, ca.add(cb))
                }
                (Some((ea, _)), Some((eb, _))) if ea < eb => a.next().expect("peeked").clone(),
                (Some(_), Some(_)) | (None, Some(_)) => b.next().expect("peeked").clone(),
                (Some(_), None) => a.next().expect("peeked").clone(),
                (None, None) => break,
            };
            if !next.1.is_zero() {
                out.push(next);
            }
        }
        Vector { terms: out }
    }

    /// `self − other`.
    pub fn sub(&self, other: &Vector) -> Vector {
        self.add(&other.neg())
    }

    /// `−self`.
    pub fn neg(&self) -> Vector {
        self.map_coefficients(Expr::neg)
    }

    /// `s · self`.
    pub fn scale(&self, s: &Expr) -> Vector {
        if s.is_zero() {
            return Vector::zero();
        }
        self.map_coefficients(|c| algebra::product(c, s))
    }

    /// Each coefficient replaced by `f` of it, zeros dropped (for
    /// substitution or presentation of the scalars).
    pub fn map_coefficients(&self, mut f: impl FnMut(&Expr) -> Expr) -> Vector {
        let terms = self
            .terms
            .iter()
            .map(|(e, c)| (*e, f(c)))
            .filter(|(_, c)| !c.is_zero())
            .collect();
        Vector { terms }
    }

    /// Whether the two have the same terms: the same unit vectors carrying
    /// equal coefficients. Stricter than [`Vector::equals`].
    pub fn same_terms(&self, other: &Vector) -> bool {
        self.terms.len() == other.terms.len()
            && self
                .terms
                .iter()
                .zip(&other.terms)
                .all(|((ea, ca), (eb, cb))| ea == eb && ca.equals(cb))
    }

    /// Whether the vector is zero. Exact: resolved on one basis, each
    /// component tested by [`Expr::is_zero`].
    pub fn is_zero(&self, tree: &FrameTree) -> bool {
        let Some((first, _)) = self.terms.first() else {
            return true;
        };
        tree.components(self, tree.born_in(*first))
            .iter()
            .all(Expr::is_zero)
    }

    /// Whether the two are the same vector, whatever their terms.
    pub fn equals(&self, other: &Vector, tree: &FrameTree) -> bool {
        self.same_terms(other) || self.sub(other).is_zero(tree)
    }
}

impl From<UnitVector> for Vector {
    fn from(e: UnitVector) -> Vector {
        Vector::unit(e)
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident) => {
        impl $trait<&Vector> for &Vector {
            type Output = Vector;
            fn $method(self, rhs: &Vector) -> Vector {
                Vector::$method(self, rhs)
            }
        }
        impl $trait<Vector> for Vector {
            type Output = Vector;
            fn $method(self, rhs: Vector) -> Vector {
                Vector::$method(&self, &rhs)
            }
        }
    };
}

binary!(Add, add);
binary!(Sub, sub);

impl Neg for &Vector {
    type Output = Vector;
    fn neg(self) -> Vector {
        Vector::neg(self)
    }
}

impl Neg for Vector {
    type Output = Vector;
    fn neg(self) -> Vector {
        Vector::neg(&self)
    }
}

impl Mul<&Vector> for &Expr {
    type Output = Vector;
    fn mul(self, rhs: &Vector) -> Vector {
        rhs.scale(self)
    }
}

impl Mul<Vector> for Expr {
    type Output = Vector;
    fn mul(self, rhs: Vector) -> Vector {
        rhs.scale(&self)
    }
}

impl std::iter::Sum for Vector {
    fn sum<I: Iterator<Item = Vector>>(iter: I) -> Vector {
        iter.fold(Vector::zero(), |a, b| Vector::add(&a, &b))
    }
}
