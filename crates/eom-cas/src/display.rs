//! The plain rendering of the canonical form in the model language's
//! expression syntax (`A*cos(theta)^2*psi' - 2*l`): what debugging and error
//! messages show. Readers want [`crate::present`] instead.

use std::fmt;

use num_traits::{One, Signed};

use crate::atom::{Angle, Atom};
use crate::poly::{Monomial, Poly};
use crate::Expr;

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den.is_empty() {
            return write_poly(f, &self.num);
        }
        write!(f, "(")?;
        write_poly(f, &self.num)?;
        write!(f, ")/(")?;
        for (i, (p, k)) in self.den.iter().enumerate() {
            if i > 0 {
                write!(f, "*")?;
            }
            write!(f, "(")?;
            write_poly(f, p)?;
            write!(f, ")")?;
            if *k > 1 {
                write!(f, "^{k}")?;
            }
        }
        write!(f, ")")
    }
}

impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_poly(f, self)
    }
}

fn write_poly(f: &mut fmt::Formatter<'_>, p: &Poly) -> fmt::Result {
    if p.is_zero() {
        return write!(f, "0");
    }
    for (i, t) in p.terms().iter().enumerate() {
        let negative = t.coef.is_negative();
        match (i, negative) {
            (0, true) => write!(f, "-")?,
            (0, false) => {}
            (_, true) => write!(f, " - ")?,
            (_, false) => write!(f, " + ")?,
        }
        let c = t.coef.abs();
        let mut first = true;
        if !c.is_one() || t.mono.is_one() {
            if c.is_integer() {
                write!(f, "{}", c.numer())?;
            } else {
                write!(f, "{}/{}", c.numer(), c.denom())?;
            }
            first = false;
        }
        write_monomial(f, &t.mono, first)?;
    }
    Ok(())
}

fn write_monomial(f: &mut fmt::Formatter<'_>, m: &Monomial, mut first: bool) -> fmt::Result {
    for (atom, e) in m.factors() {
        if !first {
            write!(f, "*")?;
        }
        first = false;
        write_atom(f, atom)?;
        if *e != 1 {
            if *e < 0 {
                write!(f, "^({e})")?;
            } else {
                write!(f, "^{e}")?;
            }
        }
    }
    Ok(())
}

fn write_atom(f: &mut fmt::Formatter<'_>, a: &Atom) -> fmt::Result {
    match a {
        Atom::Symbol(s) => write!(f, "{s}"),
        Atom::Sin(angle) => write!(f, "sin({})", AngleText(angle)),
        Atom::Cos(angle) => write!(f, "cos({})", AngleText(angle)),
        Atom::Root { base, index: 2 } => write!(f, "sqrt({base})"),
        Atom::Root { base, index } => write!(f, "({base})^(1/{index})"),
    }
}

struct AngleText<'a>(&'a Angle);

impl fmt::Display for AngleText<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Angle::Symbol(s) => write!(f, "{s}"),
            Angle::Opaque(e) => write!(f, "{e}"),
        }
    }
}
