//! The plain rendering of a [`Vector`] with the tree's unit-vector names,
//! in the model language's syntax (`l*psi'*sin(theta)*u - l*theta'*w`):
//! what tests and error messages show.

use std::fmt;

use crate::{FrameTree, Vector};

/// A [`Vector`] paired with the tree that names its unit vectors.
pub struct VectorDisplay<'a> {
    tree: &'a FrameTree,
    vector: &'a Vector,
}

impl FrameTree {
    /// A displayable form of `v`.
    pub fn show<'a>(&'a self, v: &'a Vector) -> VectorDisplay<'a> {
        VectorDisplay {
            tree: self,
            vector: v,
        }
    }
}

impl fmt::Display for VectorDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.vector.has_no_terms() {
            return f.write_str("0");
        }
        for (i, (e, c)) in self.vector.terms().iter().enumerate() {
            let name = self.tree.unit_vector_name(*e);
            let single = c.is_polynomial() && c.numerator().terms().len() == 1;
            let text = c.to_string();
            let (negative, magnitude) = match text.strip_prefix('-') {
                Some(rest) if single => (true, rest.to_owned()),
                _ => (false, text),
            };
            let sign = match (i, negative) {
                (0, true) => "-",
                (0, false) => "",
                (_, true) => " - ",
                (_, false) => " + ",
            };
            let factor = match (single, magnitude.as_str()) {
                (true, "1") => String::new(),
                (true, m) => format!("{m}*"),
                (false, m) => format!("({m})*"),
            };
            write!(f, "{sign}{factor}{name}")?;
        }
        Ok(())
    }
}
