//! Screws: a resultant and a moment about a named point, and their
//! transport to another point, M_B = M_A + r_BA × R.

use eom_frames::{FrameTree, Vector};

/// A screw (torseur) resolved at a point.
#[derive(Clone, Debug)]
pub struct Screw {
    /// The point the moment is taken about.
    pub point: String,
    /// The resultant.
    pub resultant: Vector,
    /// The moment about `point`.
    pub moment: Vector,
}

impl Screw {
    /// The same screw resolved at `to`, given `r_to_from`, the vector from
    /// `to` to the current point: M_to = M + r_to_from × R.
    pub fn transported(&self, tree: &FrameTree, to: &str, r_to_from: &Vector) -> Screw {
        let moment = self.moment.add(&tree.cross(r_to_from, &self.resultant));
        // Terms on different bases can cancel (a point mass has D_G = 0):
        // say so rather than print a sum that is zero.
        let moment = if moment.is_zero(tree) {
            Vector::zero()
        } else {
            moment
        };
        Screw {
            point: to.to_string(),
            resultant: self.resultant.clone(),
            moment,
        }
    }

    /// The sum of two screws at the same point.
    pub fn plus(&self, other: &Screw) -> Screw {
        debug_assert_eq!(self.point, other.point);
        Screw {
            point: self.point.clone(),
            resultant: self.resultant.add(&other.resultant),
            moment: self.moment.add(&other.moment),
        }
    }
}
