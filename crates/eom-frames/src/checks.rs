//! The checks that turn a list of rotations, in any order, into a tree
//! order, or into every [`FrameError`] found.
//!
//! The checks work on names only, so that one fault does not hide the
//! others: duplicates are set aside first, then parents are resolved, then
//! the parent links are walked for cycles and cut chains, and last every
//! basis triple is checked against its parent's. Unit-vector names are
//! "introduced" by the referential and by the non-axis positions of each
//! rotation, visited in tree order (then the unreachable frames in the
//! order given), so a name reused for a different vector is reported where
//! a reader of the tree meets it the second time.

use std::collections::HashMap;

use crate::{FrameError, FrameSpec, RotationSpec};

/// What a rotation's parent name refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Parent {
    Referential,
    Rotation(usize),
    Unknown,
}

/// How a frame is connected to the referential.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    Unvisited,
    OnPath,
    Rooted,
    /// The frame itself cuts its descendants off (a cycle member, or a
    /// frame with an unknown parent).
    Broken,
    /// Cut off by the broken ancestor with this index.
    Blocked(usize),
}

/// Checks the rotations; on success, their indices in tree order (depth
/// first from the referential, siblings in the order given).
pub(crate) fn check(
    referential: &FrameSpec,
    rotations: &[RotationSpec],
) -> Result<Vec<usize>, Vec<FrameError>> {
    let mut errors = Vec::new();
    check_referential(referential, &mut errors);
    let kept = set_aside_duplicates(referential, rotations, &mut errors);
    let parents = resolve_parents(referential, rotations, &kept, &mut errors);
    let reach = walk_parent_links(rotations, &parents, &mut errors);
    let order = tree_order(&parents, &reach);
    let unreachable =
        (0..rotations.len()).filter(|&i| parents[i].is_some() && reach[i] != Reach::Rooted);
    let visit: Vec<usize> = order.iter().copied().chain(unreachable).collect();
    check_bases(referential, rotations, &parents, &visit, &mut errors);
    if errors.is_empty() {
        Ok(order)
    } else {
        errors.sort_by_key(FrameError::rotation);
        Err(errors)
    }
}

fn check_referential(referential: &FrameSpec, errors: &mut Vec<FrameError>) {
    let b = &referential.basis;
    for (first, second) in [(0, 1), (0, 2), (1, 2)] {
        if b[first] == b[second] {
            errors.push(FrameError::ReferentialNameRepeated {
                frame: referential.name.clone(),
                name: b[first].clone(),
                first,
                second,
            });
        }
    }
}

/// Which rotations define a frame for the first time; the others are
/// reported and take no further part.
fn set_aside_duplicates(
    referential: &FrameSpec,
    rotations: &[RotationSpec],
    errors: &mut Vec<FrameError>,
) -> Vec<bool> {
    let mut first: HashMap<&str, usize> = HashMap::new();
    let mut kept = Vec::with_capacity(rotations.len());
    for (i, r) in rotations.iter().enumerate() {
        let earlier = if r.name == referential.name {
            Some(None)
        } else {
            first.get(r.name.as_str()).map(|&j| Some(j))
        };
        match earlier {
            Some(first_rotation) => errors.push(FrameError::DuplicateFrame {
                rotation: i,
                frame: r.name.clone(),
                first_rotation,
            }),
            None => {
                first.insert(&r.name, i);
            }
        }
        kept.push(earlier.is_none());
    }
    kept
}

/// Each kept rotation's parent; `None` for those set aside.
fn resolve_parents(
    referential: &FrameSpec,
    rotations: &[RotationSpec],
    kept: &[bool],
    errors: &mut Vec<FrameError>,
) -> Vec<Option<Parent>> {
    let by_name: HashMap<&str, usize> = (0..rotations.len())
        .filter(|&i| kept[i])
        .map(|i| (rotations[i].name.as_str(), i))
        .collect();
    let mut parents = Vec::with_capacity(rotations.len());
    for (i, r) in rotations.iter().enumerate() {
        if !kept[i] {
            parents.push(None);
            continue;
        }
        let parent = if r.parent == referential.name {
            Parent::Referential
        } else if let Some(&j) = by_name.get(r.parent.as_str()) {
            Parent::Rotation(j)
        } else {
            errors.push(FrameError::UnknownParent {
                rotation: i,
                frame: r.name.clone(),
                parent: r.parent.clone(),
            });
            Parent::Unknown
        };
        parents.push(Some(parent));
    }
    parents
}

/// Follows every chain of parents once, reporting cycles and the frames
/// they or an unknown parent cut off.
fn walk_parent_links(
    rotations: &[RotationSpec],
    parents: &[Option<Parent>],
    errors: &mut Vec<FrameError>,
) -> Vec<Reach> {
    let mut reach = vec![Reach::Unvisited; rotations.len()];
    for start in 0..rotations.len() {
        if parents[start].is_some() && reach[start] == Reach::Unvisited {
            walk_from(start, rotations, parents, &mut reach, errors);
        }
    }
    for (i, r) in reach.iter().enumerate() {
        if let Reach::Blocked(b) = r {
            errors.push(FrameError::Unreachable {
                rotation: i,
                frame: rotations[i].name.clone(),
                blocked_by: rotations[*b].name.clone(),
            });
        }
    }
    reach
}

fn walk_from(
    start: usize,
    rotations: &[RotationSpec],
    parents: &[Option<Parent>],
    reach: &mut [Reach],
    errors: &mut Vec<FrameError>,
) {
    let mut path = Vec::new();
    let mut k = start;
    let (rest, cut) = loop {
        match reach[k] {
            Reach::Unvisited => {
                reach[k] = Reach::OnPath;
                path.push(k);
                match parents[k].expect("only kept rotations are linked") {
                    Parent::Referential => break (Reach::Rooted, None),
                    Parent::Rotation(j) => k = j,
                    Parent::Unknown => {
                        path.pop();
                        break (Reach::Blocked(k), Some(vec![k]));
                    }
                }
            }
            Reach::OnPath => {
                let at = path.iter().position(|&p| p == k).expect("k is on the path");
                let cycle = path.split_off(at);
                errors.push(cycle_error(&cycle, rotations));
                break (Reach::Blocked(k), Some(cycle));
            }
            Reach::Rooted => break (Reach::Rooted, None),
            Reach::Broken => break (Reach::Blocked(k), None),
            Reach::Blocked(b) => break (Reach::Blocked(b), None),
        }
    };
    for p in path {
        reach[p] = rest;
    }
    for c in cut.into_iter().flatten() {
        reach[c] = Reach::Broken;
    }
}

/// `cycle` lists frames each the child of the next; the error lists them
/// each the parent of the next, from the smallest index.
fn cycle_error(cycle: &[usize], rotations: &[RotationSpec]) -> FrameError {
    let mut order: Vec<usize> = cycle.iter().rev().copied().collect();
    let smallest = (0..order.len())
        .min_by_key(|&i| order[i])
        .expect("a cycle is not empty");
    order.rotate_left(smallest);
    FrameError::Cycle {
        rotation: order[0],
        frames: order.iter().map(|&i| rotations[i].name.clone()).collect(),
        rotations: order,
    }
}

/// The rooted rotations depth first from the referential, siblings by
/// index.
fn tree_order(parents: &[Option<Parent>], reach: &[Reach]) -> Vec<usize> {
    let mut roots = Vec::new();
    let mut children = vec![Vec::new(); parents.len()];
    for (i, p) in parents.iter().enumerate() {
        match p {
            Some(Parent::Referential) if reach[i] == Reach::Rooted => roots.push(i),
            Some(Parent::Rotation(j)) if reach[i] == Reach::Rooted => children[*j].push(i),
            _ => {}
        }
    }
    let mut order = Vec::new();
    let mut stack: Vec<usize> = roots.into_iter().rev().collect();
    while let Some(i) = stack.pop() {
        order.push(i);
        stack.extend(children[i].iter().rev());
    }
    order
}

/// Checks each rotation's axis against its parent, and that its new
/// unit-vector names are new.
fn check_bases(
    referential: &FrameSpec,
    rotations: &[RotationSpec],
    parents: &[Option<Parent>],
    visit: &[usize],
    errors: &mut Vec<FrameError>,
) {
    let mut introduced: HashMap<&str, (&str, Option<usize>)> = HashMap::new();
    for name in &referential.basis {
        introduced.entry(name).or_insert((&referential.name, None));
    }
    for &i in visit {
        let r = &rotations[i];
        let parent_basis = match parents[i].expect("only kept rotations are visited") {
            Parent::Referential => Some(&referential.basis),
            Parent::Rotation(j) => Some(&rotations[j].basis),
            Parent::Unknown => None,
        };
        let axis_position = check_axis(i, r, parent_basis, errors);
        for position in (0..3).filter(|&p| Some(p) != axis_position) {
            let name = r.basis[position].as_str();
            match introduced.get(name) {
                Some(&(first_frame, first_rotation)) => errors.push(FrameError::NameReused {
                    rotation: i,
                    frame: r.name.clone(),
                    name: name.to_owned(),
                    position,
                    first_frame: first_frame.to_owned(),
                    first_rotation,
                }),
                None => {
                    introduced.insert(name, (&r.name, Some(i)));
                }
            }
        }
    }
}

/// Checks the axis; returns its position in the child's triple (where the
/// child lists it, else where it should be), the one position that does
/// not introduce a new unit vector.
fn check_axis(
    i: usize,
    r: &RotationSpec,
    parent_basis: Option<&[String; 3]>,
    errors: &mut Vec<FrameError>,
) -> Option<usize> {
    let child_position = r.basis.iter().position(|n| *n == r.axis);
    let Some(parent_basis) = parent_basis else {
        return child_position;
    };
    let Some(parent_position) = parent_basis.iter().position(|n| *n == r.axis) else {
        errors.push(FrameError::AxisNotInParent {
            rotation: i,
            frame: r.name.clone(),
            parent: r.parent.clone(),
            axis: r.axis.clone(),
            parent_basis: parent_basis.clone(),
        });
        // The intended axis is likely the name the child keeps from its
        // parent; not blaming it again as reused.
        return child_position.or_else(|| (0..3).find(|&p| r.basis[p] == parent_basis[p]));
    };
    if child_position != Some(parent_position) {
        errors.push(FrameError::AxisMoved {
            rotation: i,
            frame: r.name.clone(),
            axis: r.axis.clone(),
            parent_position,
            child_position,
        });
    }
    child_position.or(Some(parent_position))
}
