//! The one check of a rotation tree, on names alone: [`validate`].
//!
//! The model language and [`FrameTree::build`](crate::FrameTree::build)
//! both check rotations through it: the language turns each [`Fault`] into
//! a diagnostic at the positions its names carry, the tree into a
//! [`FrameError`](crate::FrameError). Nothing here needs an angle.
//!
//! One fault does not hide the others. Frame names are read first (the
//! first definition of a name stands, later ones are faults), then parents
//! are resolved, then every chain of parents is walked once for loops, and
//! last the frames are visited from the referential down, breadth first
//! and siblings in the order given: each axis must be a unit vector of the
//! parent at the position it keeps in the child, and the two other unit
//! vectors must be new. A frame that fails is left out of the tree with
//! its descendants (which are then not checked further).

use std::collections::{HashMap, HashSet, VecDeque};

/// A name as written, with where it was written (a source span for the
/// model language, `()` for plain data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Name<'a, P> {
    /// The text.
    pub text: &'a str,
    /// Where it is.
    pub at: P,
}

/// The names of one `frame NAME (e1, e2, e3) = rotate PARENT by … about AXIS`.
#[derive(Clone, Copy, Debug)]
pub struct RotationNames<'a, P> {
    /// The new frame.
    pub name: Name<'a, P>,
    /// Its unit vectors.
    pub basis: [Name<'a, P>; 3],
    /// The frame it rotates from.
    pub parent: Name<'a, P>,
    /// The axis.
    pub axis: Name<'a, P>,
}

/// A frame that passed every check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CheckedFrame {
    /// Its unit vectors, indices into [`Validation::unit_vectors`].
    pub basis: [usize; 3],
    /// How it is rotated from its parent; `None` for the referential.
    pub rotation: Option<CheckedRotation>,
}

/// How a checked frame is rotated from its parent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CheckedRotation {
    /// The rotation it comes from, an index into the rotations given.
    pub spec: usize,
    /// The parent, an index into [`Validation::frames`].
    pub parent: usize,
    /// The shared axis, an index into [`Validation::unit_vectors`].
    pub axis: usize,
    /// The axis's position in both bases.
    pub axis_index: usize,
}

/// A unit vector of a checked frame, in order of birth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CheckedUnitVector<'a, P> {
    /// Its name where it is born.
    pub name: Name<'a, P>,
    /// The frame it is born in, an index into [`Validation::frames`].
    pub frame: usize,
    /// Its position in that frame's basis.
    pub index: usize,
}

/// What is wrong with the rotations; `rotation` fields index the
/// rotations given.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(missing_docs)] // each variant's documentation says what its fields are
pub enum Fault<'a, P> {
    /// A frame name defined again; `first` is its first definition (`None`:
    /// the referential).
    DuplicateFrame {
        rotation: usize,
        first: Option<usize>,
    },
    /// A parent that no frame is named.
    UnknownParent { rotation: usize },
    /// Frames rotated from each other in a loop, each the child of the next.
    Cycle { members: Vec<usize> },
    /// A frame whose chain of parents loops: the chain from it, until a
    /// frame repeats.
    Unreachable { rotation: usize, chain: Vec<usize> },
    /// A unit-vector name used again for another vector (in `rotation`, or
    /// in the referential's basis for `None`), first used at `first`.
    UnitVectorReused {
        rotation: Option<usize>,
        name: Name<'a, P>,
        first: P,
    },
    /// An axis that is not a unit vector of the parent (the frame at
    /// `parent` of [`Validation::frames`]).
    AxisNotInParent { rotation: usize, parent: usize },
    /// An axis not kept at its position `axis_index` in the new basis.
    AxisMoved { rotation: usize, axis_index: usize },
}

/// The frames that passed, parents first (the referential is frame 0),
/// their unit vectors, and every fault; the tree is whole exactly when
/// there is no fault.
#[derive(Clone, Debug)]
#[allow(missing_docs)] // the struct's documentation says what its fields are
pub struct Validation<'a, P> {
    pub frames: Vec<CheckedFrame>,
    pub unit_vectors: Vec<CheckedUnitVector<'a, P>>,
    pub faults: Vec<Fault<'a, P>>,
}

impl<P> Validation<'_, P> {
    /// The checked frame that rotation `spec` became, if it passed.
    pub fn frame_of(&self, spec: usize) -> Option<usize> {
        self.frames
            .iter()
            .position(|f| f.rotation.is_some_and(|r| r.spec == spec))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Parent {
    Referential,
    Spec(usize),
    Missing,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    Pending,
    Reachable,
    Looping,
    /// Cut off by an unknown parent, which is reported as such.
    Silent,
}

/// Checks the referential `(name, basis)` and the rotations, in the order
/// given, and lays out the frames that pass.
pub fn validate<'a, P: Copy>(
    referential: (Name<'a, P>, [Name<'a, P>; 3]),
    specs: &[RotationNames<'a, P>],
) -> Validation<'a, P> {
    let mut faults = Vec::new();
    let (reference, reference_basis) = referential;
    let unique = first_definitions(reference, specs, &mut faults);
    let parent = resolve_parents(reference, specs, &unique, &mut faults);
    let reach = walk_chains(&parent, &unique, &mut faults);
    let mut layout = Layout {
        specs,
        validation: Validation {
            frames: Vec::new(),
            unit_vectors: Vec::new(),
            faults,
        },
        first_use: HashMap::new(),
    };
    layout.referential(reference_basis);
    layout.descend(&parent, &unique, &reach);
    layout.validation
}

/// The rotations that define a frame name first; the others are faults.
fn first_definitions<P: Copy>(
    reference: Name<'_, P>,
    specs: &[RotationNames<'_, P>],
    faults: &mut Vec<Fault<'_, P>>,
) -> Vec<usize> {
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    let mut unique = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let name = spec.name.text;
        let first = if name == reference.text {
            Some(None)
        } else {
            by_name.get(name).map(|&j| Some(j))
        };
        match first {
            Some(first) => faults.push(Fault::DuplicateFrame { rotation: i, first }),
            None => {
                by_name.insert(name, i);
                unique.push(i);
            }
        }
    }
    unique
}

fn resolve_parents<P: Copy>(
    reference: Name<'_, P>,
    specs: &[RotationNames<'_, P>],
    unique: &[usize],
    faults: &mut Vec<Fault<'_, P>>,
) -> Vec<Parent> {
    let by_name: HashMap<&str, usize> = unique.iter().map(|&i| (specs[i].name.text, i)).collect();
    let mut parent = vec![Parent::Missing; specs.len()];
    for &i in unique {
        let wanted = specs[i].parent.text;
        parent[i] = if wanted == reference.text {
            Parent::Referential
        } else if let Some(&j) = by_name.get(wanted) {
            Parent::Spec(j)
        } else {
            faults.push(Fault::UnknownParent { rotation: i });
            Parent::Missing
        };
    }
    parent
}

/// Walks each chain of parents once: a loop is one fault, and each frame
/// on a path into it another.
fn walk_chains<P>(
    parent: &[Parent],
    unique: &[usize],
    faults: &mut Vec<Fault<'_, P>>,
) -> Vec<Reach> {
    let mut reach = vec![Reach::Pending; parent.len()];
    for &start in unique {
        let mut path: Vec<usize> = Vec::new();
        let mut on_path: HashMap<usize, usize> = HashMap::new();
        let mut current = start;
        let outcome = loop {
            if reach[current] != Reach::Pending {
                break reach[current];
            }
            if let Some(&position) = on_path.get(&current) {
                faults.push(Fault::Cycle {
                    members: path[position..].to_vec(),
                });
                for &member in &path[position..] {
                    reach[member] = Reach::Looping;
                }
                path.truncate(position);
                break Reach::Looping;
            }
            on_path.insert(current, path.len());
            path.push(current);
            match parent[current] {
                Parent::Referential => break Reach::Reachable,
                Parent::Missing => break Reach::Silent,
                Parent::Spec(next) => current = next,
            }
        };
        for &member in &path {
            reach[member] = outcome;
            if outcome == Reach::Looping {
                faults.push(Fault::Unreachable {
                    rotation: member,
                    chain: chain_from(parent, member),
                });
            }
        }
    }
    reach
}

/// The frames up the parents from `start`, until one repeats.
fn chain_from(parent: &[Parent], start: usize) -> Vec<usize> {
    let mut chain = vec![start];
    let mut seen = HashSet::from([start]);
    let mut current = start;
    while let Parent::Spec(next) = parent[current] {
        chain.push(next);
        if !seen.insert(next) {
            break;
        }
        current = next;
    }
    chain
}

/// The frames placed so far and where each unit-vector name was first used.
struct Layout<'s, 'a, P> {
    specs: &'s [RotationNames<'a, P>],
    validation: Validation<'a, P>,
    first_use: HashMap<&'a str, usize>,
}

impl<'a, P: Copy> Layout<'_, 'a, P> {
    fn referential(&mut self, basis: [Name<'a, P>; 3]) {
        let mut ids = [0; 3];
        for (index, name) in basis.into_iter().enumerate() {
            if let Some(&first) = self.first_use.get(name.text) {
                self.validation.faults.push(Fault::UnitVectorReused {
                    rotation: None,
                    name,
                    first: self.validation.unit_vectors[first].name.at,
                });
            }
            ids[index] = self.born(name, 0, index);
        }
        self.validation.frames.push(CheckedFrame {
            basis: ids,
            rotation: None,
        });
    }

    /// Places the reachable frames breadth first from the referential,
    /// siblings in the order given, each once its own checks pass.
    fn descend(&mut self, parent: &[Parent], unique: &[usize], reach: &[Reach]) {
        let mut children: HashMap<Parent, Vec<usize>> = HashMap::new();
        for &i in unique {
            if reach[i] == Reach::Reachable {
                children.entry(parent[i]).or_default().push(i);
            }
        }
        let mut queue = VecDeque::from([(Parent::Referential, 0)]);
        while let Some((key, parent_frame)) = queue.pop_front() {
            for &i in children.get(&key).map_or(&[][..], Vec::as_slice) {
                if let Some(frame) = self.place(i, parent_frame) {
                    queue.push_back((Parent::Spec(i), frame));
                }
            }
        }
    }

    /// Checks rotation `i` against its placed parent and places it.
    fn place(&mut self, i: usize, parent_frame: usize) -> Option<usize> {
        let spec = self.specs[i];
        let parent_basis = self.validation.frames[parent_frame].basis;
        let axis = self.first_use.get(spec.axis.text).copied();
        let Some(axis_index) = axis.and_then(|id| parent_basis.iter().position(|&b| b == id))
        else {
            self.validation.faults.push(Fault::AxisNotInParent {
                rotation: i,
                parent: parent_frame,
            });
            return None;
        };
        let axis = axis?;
        if spec.basis[axis_index].text != spec.axis.text {
            self.validation.faults.push(Fault::AxisMoved {
                rotation: i,
                axis_index,
            });
            return None;
        }
        if !self.new_names(i, axis_index) {
            return None;
        }
        let frame = self.validation.frames.len();
        let mut basis = [axis; 3];
        for (k, name) in spec.basis.into_iter().enumerate() {
            if k != axis_index {
                basis[k] = self.born(name, frame, k);
            }
        }
        self.validation.frames.push(CheckedFrame {
            basis,
            rotation: Some(CheckedRotation {
                spec: i,
                parent: parent_frame,
                axis,
                axis_index,
            }),
        });
        Some(frame)
    }

    /// Whether the unit vectors of rotation `i` other than its axis are new
    /// names (each reuse is a fault).
    fn new_names(&mut self, i: usize, axis_index: usize) -> bool {
        let basis = self.specs[i].basis;
        let mut new = true;
        for (k, name) in basis.iter().enumerate() {
            if k == axis_index {
                continue;
            }
            let earlier_in_triple = basis[..k]
                .iter()
                .find(|b| b.text == name.text)
                .map(|b| b.at);
            let first = self
                .first_use
                .get(name.text)
                .map(|&id| self.validation.unit_vectors[id].name.at)
                .or(earlier_in_triple);
            if let Some(first) = first {
                self.validation.faults.push(Fault::UnitVectorReused {
                    rotation: Some(i),
                    name: *name,
                    first,
                });
                new = false;
            }
        }
        new
    }

    fn born(&mut self, name: Name<'a, P>, frame: usize, index: usize) -> usize {
        let id = self.validation.unit_vectors.len();
        self.validation
            .unit_vectors
            .push(CheckedUnitVector { name, frame, index });
        self.first_use.entry(name.text).or_insert(id);
        id
    }
}
