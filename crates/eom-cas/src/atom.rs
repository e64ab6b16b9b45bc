//! The atoms of the canonical form: the indivisible factors a monomial is a
//! product of.
//!
//! A [`Symbol`] is a named quantity of the model (a parameter, an unknown, a
//! coordinate's k-th time derivative, an initial value, time, π). An [`Atom`]
//! is a symbol, the sine or cosine of an [`Angle`], or a root of an
//! expression. Sine and cosine of the same angle are two atoms bound by
//! sin² + cos² = 1, which the polynomial layer enforces by keeping every sine
//! at power at most one.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;
use std::hash::{BuildHasher, Hash, Hasher};
use std::ops::Deref;
use std::sync::Mutex;

use rustc_hash::FxBuildHasher;

use crate::Expr;

/// A shared, immutable name: interned once per process, so cloning is a
/// copy and equality a pointer comparison. Names are the model's
/// identifiers, a handful per model, and are never freed.
///
/// The order and the hash are those of the string, so the canonical form
/// and every hash-map's order do not depend on which name happened to be
/// interned first. (`ustr` was tried: it preallocates an 8 MiB table, which
/// costs a short `eom` process more system time than interning saves.)
#[derive(Clone, Copy)]
pub struct Name(&'static Interned);

/// A name's one allocation: its text and the hash of its text, computed
/// once (canonical forms are hashed often, and names are most of them).
struct Interned {
    hash: u64,
    text: Box<str>,
}

/// Every name interned so far, by text.
static NAMES: Mutex<HashMap<&'static str, &'static Interned, FxBuildHasher>> =
    Mutex::new(HashMap::with_hasher(FxBuildHasher));

impl Name {
    /// The interned copy of `s`.
    pub fn new(s: &str) -> Name {
        // A panic while the lock is held cannot leave the map inconsistent
        // (an insertion is all or nothing), so a poisoned lock is usable.
        let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(interned) = names.get(s) {
            return Name(interned);
        }
        let interned: &'static Interned = Box::leak(Box::new(Interned {
            hash: FxBuildHasher.hash_one(s),
            text: s.into(),
        }));
        names.insert(&interned.text, interned);
        Name(interned)
    }

    /// The name as a string slice.
    pub fn as_str(&self) -> &'static str {
        &self.0.text
    }
}

impl PartialEq for Name {
    fn eq(&self, other: &Name) -> bool {
        // Interning makes equal strings the same allocation.
        std::ptr::eq(self.0, other.0)
    }
}

impl Eq for Name {}

impl Hash for Name {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(self.0.hash);
    }
}

impl Ord for Name {
    fn cmp(&self, other: &Name) -> Ordering {
        if self == other {
            Ordering::Equal
        } else {
            self.as_str().cmp(other.as_str())
        }
    }
}

impl PartialOrd for Name {
    fn partial_cmp(&self, other: &Name) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for Name {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl From<&str> for Name {
    fn from(s: &str) -> Name {
        Name::new(s)
    }
}

impl From<String> for Name {
    fn from(s: String) -> Name {
        Name::from(s.as_str())
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

/// A named scalar quantity.
///
/// The derived `Ord` fixes the order of atoms in the canonical form; it is an
/// internal order, not the order of presentation (see [`crate::present`]).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Symbol {
    /// Time, `t`.
    Time,
    /// The constant π (kept exact: sin(π/2) is 1, not 0.99…).
    Pi,
    /// A constant of the model (mass, length, inertia, a fixed tilt).
    Param(Name),
    /// An unknown the engine solves for (a reaction component).
    Unknown(Name),
    /// The `order`-th time derivative of a generalized coordinate
    /// (order 0 is the coordinate itself).
    Coord {
        /// The coordinate's name.
        name: Name,
        /// How many times it is differentiated.
        order: u32,
    },
    /// The initial value (order 0) or initial rate (order 1, …) of a
    /// coordinate: `theta_0`, `phi'_0`. A constant.
    Initial {
        /// The coordinate's name.
        name: Name,
        /// Derivative order of the initial value.
        order: u32,
    },
}

impl Symbol {
    /// A parameter named `name`.
    pub fn param(name: &str) -> Symbol {
        Symbol::Param(name.into())
    }

    /// An unknown named `name`.
    pub fn unknown(name: &str) -> Symbol {
        Symbol::Unknown(name.into())
    }

    /// The `order`-th derivative of coordinate `name`.
    pub fn coord(name: &str, order: u32) -> Symbol {
        Symbol::Coord {
            name: name.into(),
            order,
        }
    }

    /// The initial value of the `order`-th derivative of coordinate `name`.
    pub fn initial(name: &str, order: u32) -> Symbol {
        Symbol::Initial {
            name: name.into(),
            order,
        }
    }

    /// Whether d/dt of this symbol is zero.
    pub fn is_constant(&self) -> bool {
        matches!(
            self,
            Symbol::Pi | Symbol::Param(_) | Symbol::Unknown(_) | Symbol::Initial { .. }
        )
    }

    /// The time derivative of this symbol, as a symbol when it is one
    /// (`q⁽ᵏ⁾ → q⁽ᵏ⁺¹⁾`), `None` when it is a constant, and for time the
    /// caller uses 1.
    pub fn derivative(&self) -> Option<Symbol> {
        match self {
            Symbol::Coord { name, order } => Some(Symbol::Coord {
                name: *name,
                order: order + 1,
            }),
            _ => None,
        }
    }

    /// The model-language spelling: `psi''`, `theta_0`, `phi'_0`, `t`, `pi`.
    pub fn source_name(&self) -> String {
        match self {
            Symbol::Time => "t".into(),
            Symbol::Pi => "pi".into(),
            Symbol::Param(n) | Symbol::Unknown(n) => n.to_string(),
            Symbol::Coord { name, order } => format!("{name}{}", "'".repeat(*order as usize)),
            Symbol::Initial { name, order } => {
                format!("{name}{}_0", "'".repeat(*order as usize))
            }
        }
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.source_name())
    }
}

/// The argument of a sine or cosine, as a key shared by the pair.
///
/// Integer combinations of symbols are expanded by the addition formulas
/// before they become atoms, so an angle is either a single symbol or an
/// opaque remainder (θ², Ω·t, θ/2) normalized so that its leading
/// coefficient is positive.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Angle {
    /// A single symbol: a coordinate, a parameter, time.
    Symbol(Symbol),
    /// Anything else, in canonical form.
    Opaque(Box<Expr>),
}

impl Angle {
    /// The angle as an expression.
    pub fn to_expr(&self) -> Expr {
        match self {
            Angle::Symbol(s) => Expr::symbol(s.clone()),
            Angle::Opaque(e) => (**e).clone(),
        }
    }
}

/// An indivisible factor of a monomial.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Atom {
    /// A named quantity; may carry a negative power.
    Symbol(Symbol),
    /// sin of an angle; power 0 or 1 in canonical form.
    Sin(Angle),
    /// cos of an angle; any power ≥ 0.
    Cos(Angle),
    /// `base^(1/index)`, the principal root; opaque (equality up to roots).
    Root {
        /// The radicand, in canonical form.
        base: Box<Expr>,
        /// The root's index, at least 2.
        index: u32,
    },
}

impl Atom {
    /// Whether a negative power of this atom is allowed inside a monomial.
    ///
    /// Symbols are assumed nonzero where they divide (a parameter, a rate);
    /// trigonometric atoms are not, because sin θ vanishes at θ = 0 and a
    /// quotient by it must stay visible as a denominator.
    pub fn is_invertible(&self) -> bool {
        matches!(self, Atom::Symbol(_))
    }

    /// Whether the atom depends on `symbol`, directly or through an argument.
    pub fn mentions(&self, symbol: &Symbol) -> bool {
        match self {
            Atom::Symbol(s) => s == symbol,
            Atom::Sin(a) | Atom::Cos(a) => match a {
                Angle::Symbol(s) => s == symbol,
                Angle::Opaque(e) => e.mentions(symbol),
            },
            Atom::Root { base, .. } => base.mentions(symbol),
        }
    }

    /// Whether the atom is a function of time.
    pub fn is_constant(&self) -> bool {
        match self {
            Atom::Symbol(s) => s.is_constant(),
            Atom::Sin(a) | Atom::Cos(a) => a.to_expr().is_constant(),
            Atom::Root { base, .. } => base.is_constant(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::hash_map::DefaultHasher;

    fn hash_of(n: Name) -> u64 {
        let mut h = DefaultHasher::new();
        n.hash(&mut h);
        h.finish()
    }

    #[test]
    fn names_are_interned_and_ordered_by_their_text() {
        // Interned in reverse order: the order must still be the text's.
        let late = Name::from("zz_interned_first");
        let early = Name::from("aa_interned_second");
        assert!(early < late);
        assert_eq!(late.cmp(&late), Ordering::Equal);
        let again = Name::from(String::from("zz_interned_first"));
        assert_eq!(again, late);
        assert!(std::ptr::eq(again.as_str(), late.as_str()));
        // The hash is the text's, not the allocation's.
        let mut text_hash = DefaultHasher::new();
        text_hash.write_u64(FxBuildHasher.hash_one("zz_interned_first"));
        assert_eq!(hash_of(again), text_hash.finish());
        assert_ne!(early, late);
        assert_eq!(
            format!("{late} {late:?}"),
            "zz_interned_first \"zz_interned_first\""
        );
    }
}
