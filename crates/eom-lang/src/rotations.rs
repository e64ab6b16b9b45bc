//! The rotation checks: from the text of `referential` and `frame` statements
//! to a tree of frames and their unit vectors.
//!
//! Everything here needs only the names, not the angles: each frame's parent
//! exists, the chain from every frame reaches the referential without a loop,
//! the axis is one of the parent's unit vectors and keeps its position, and
//! the two other unit vectors are new. [`build_frame_tree`] is the single
//! entry point, so that the checks can later be routed through a frame-tree
//! builder of the derivation side.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode, SUGGESTION_BUDGET};
use crate::model::{FrameId, UnitVector, UnitVectorId};
use crate::source::Span;
use crate::syntax::{Expr, Ident};

/// A `frame NAME (e1, e2, e3) = rotate PARENT by ANGLE about AXIS` statement.
#[derive(Clone, Copy, Debug)]
pub struct FrameSpec<'a> {
    /// The new frame.
    pub name: &'a Ident,
    /// Its unit vectors.
    pub basis: &'a [Ident; 3],
    /// The frame it rotates from.
    pub parent: &'a Ident,
    /// The angle, carried along unchecked.
    pub angle: &'a Expr,
    /// The axis.
    pub axis: &'a Ident,
}

/// A frame of the tree.
#[derive(Clone, Debug)]
pub struct TreeFrame {
    /// Its name.
    pub name: String,
    /// Where the name is declared.
    pub span: Span,
    /// Its unit vectors.
    pub basis: [UnitVectorId; 3],
    /// `(parent, axis, axis position, index of the FrameSpec)`; `None` for the
    /// referential.
    pub rotation: Option<TreeRotation>,
}

/// How a frame of the tree is rotated from its parent.
#[derive(Clone, Copy, Debug)]
pub struct TreeRotation {
    /// The parent frame.
    pub parent: FrameId,
    /// The shared axis.
    pub axis: UnitVectorId,
    /// Its position in both bases.
    pub axis_index: usize,
    /// Which of the given specs this frame comes from.
    pub spec: usize,
}

/// The frames that passed every check, parents first (the referential is
/// frame 0), and their unit vectors.
#[derive(Clone, Debug, Default)]
pub struct FrameTree {
    /// The frames.
    pub frames: Vec<TreeFrame>,
    /// The unit vectors, in order of birth.
    pub unit_vectors: Vec<UnitVector>,
    /// Frame names that are declared but failed a check: other statements
    /// naming them should not report them as unknown.
    pub broken: HashSet<String>,
    by_name: HashMap<String, FrameId>,
}

impl FrameTree {
    /// The frame named `name`.
    pub fn frame(&self, name: &str) -> Option<FrameId> {
        self.by_name.get(name).copied()
    }

    pub(crate) fn push(&mut self, frame: TreeFrame) -> FrameId {
        let id = FrameId(self.frames.len());
        self.by_name.insert(frame.name.clone(), id);
        self.frames.push(frame);
        id
    }

    /// Whether `ancestor` is `frame` or on its parent chain.
    pub fn is_ancestor(&self, ancestor: FrameId, frame: FrameId) -> bool {
        let mut current = Some(frame);
        while let Some(f) = current {
            if f == ancestor {
                return true;
            }
            current = self.frames[f.0].rotation.map(|r| r.parent);
        }
        false
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Parent {
    Referential,
    Spec(usize),
    Missing,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Reach {
    Pending,
    Reachable,
    /// Already reported elsewhere (an unknown parent up the chain).
    Silent,
    /// In a loop, or leading into one.
    Looping,
}

fn ordinal(index: usize) -> &'static str {
    ["first", "second", "third"][index.min(2)]
}

/// Checks the referential and the rotations, and builds the frame tree.
///
/// Returns the tree of the frames that passed, and one diagnostic per
/// problem; the tree is complete exactly when there is no diagnostic.
pub fn build_frame_tree(
    referential: (&Ident, &[Ident; 3]),
    specs: &[FrameSpec<'_>],
) -> (FrameTree, Vec<Diagnostic>) {
    let mut errors = Vec::new();
    let mut tree = FrameTree::default();
    let (reference_name, reference_basis) = referential;

    // Names: the first definition stands.
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    let mut unique: Vec<usize> = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let name = spec.name.text.as_str();
        let first = if name == reference_name.text {
            Some(reference_name.span)
        } else {
            by_name.get(name).map(|&j| specs[j].name.span)
        };
        match first {
            Some(first) => errors.push(
                Diagnostic::new(
                    ErrorCode::FrameDuplicate,
                    spec.name.span,
                    format!("frame `{name}` is defined twice"),
                )
                .with_label("defined again here")
                .with_related(first, "first defined here")
                .with_help("give each frame its own name"),
            ),
            None => {
                by_name.insert(name, i);
                unique.push(i);
            }
        }
    }

    // Parents. Suggestions cost a scan of every name: only the first few
    // errors get one, so that a huge broken input stays fast.
    let mut suggestions = SUGGESTION_BUDGET;
    let mut parent = vec![Parent::Missing; specs.len()];
    for &i in &unique {
        let wanted = specs[i].parent.text.as_str();
        parent[i] = if wanted == reference_name.text {
            Parent::Referential
        } else if let Some(&j) = by_name.get(wanted) {
            Parent::Spec(j)
        } else {
            let names =
                std::iter::once(reference_name.text.as_str()).chain(by_name.keys().copied());
            errors.push(
                Diagnostic::new(
                    ErrorCode::UnknownName,
                    specs[i].parent.span,
                    format!("unknown frame `{wanted}`"),
                )
                .with_label("no frame has this name")
                .with_optional_help(if suggestions > 0 {
                    suggestions -= 1;
                    closest_name(wanted, names).map(|n| format!("did you mean `{n}`?"))
                } else {
                    None
                }),
            );
            Parent::Missing
        };
    }

    // Reachability, walking each chain once.
    let mut reach = vec![Reach::Pending; specs.len()];
    for &start in &unique {
        let mut path: Vec<usize> = Vec::new();
        let mut on_path: HashMap<usize, usize> = HashMap::new();
        let mut current = start;
        let outcome = loop {
            if reach[current] != Reach::Pending {
                break reach[current];
            }
            if let Some(&position) = on_path.get(&current) {
                report_cycle(specs, &path[position..], &mut errors);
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
                errors.push(unreachable(specs, &parent, member, reference_name));
            }
        }
    }

    // Axes and unit vectors, from the referential down, siblings in file order.
    let mut unit_ids: HashMap<String, UnitVectorId> = HashMap::new();
    let mut reference_ids = Vec::new();
    for (index, name) in reference_basis.iter().enumerate() {
        if let Some(&existing) = unit_ids.get(&name.text) {
            errors.push(reused(name, tree.unit_vectors[existing.0].span));
        }
        reference_ids.push(new_unit_vector(
            &mut tree,
            &mut unit_ids,
            name,
            FrameId(0),
            index,
        ));
    }
    tree.push(TreeFrame {
        name: reference_name.text.clone(),
        span: reference_name.span,
        basis: [reference_ids[0], reference_ids[1], reference_ids[2]],
        rotation: None,
    });
    let mut queue: VecDeque<(Parent, FrameId)> =
        VecDeque::from([(Parent::Referential, FrameId(0))]);
    let mut children: HashMap<Parent, Vec<usize>> = HashMap::new();
    for &i in &unique {
        if reach[i] == Reach::Reachable {
            children.entry(parent[i]).or_default().push(i);
        }
    }
    while let Some((parent_key, parent_id)) = queue.pop_front() {
        for &i in children.get(&parent_key).map_or(&[][..], Vec::as_slice) {
            let spec = &specs[i];
            let parent_basis = tree.frames[parent_id.0].basis;
            let axis_id = unit_ids.get(&spec.axis.text).copied();
            let Some(axis_index) =
                axis_id.and_then(|id| parent_basis.iter().position(|&b| b == id))
            else {
                let names: Vec<&str> = parent_basis
                    .iter()
                    .map(|b| tree.unit_vectors[b.0].name.as_str())
                    .collect();
                errors.push(
                    Diagnostic::new(
                        ErrorCode::AxisNotInParent,
                        spec.axis.span,
                        format!(
                            "the axis `{}` is not a unit vector of frame `{}`",
                            spec.axis.text, spec.parent.text
                        ),
                    )
                    .with_label("not in the parent frame")
                    .with_related(
                        spec.parent.span,
                        format!(
                            "the unit vectors of `{}` are ({})",
                            spec.parent.text,
                            names.join(", ")
                        ),
                    )
                    .with_help(format!("rotate about one of {}", names.join(", "))),
                );
                tree.broken.insert(spec.name.text.clone());
                continue;
            };
            let Some(axis) = axis_id else { continue };
            if spec.basis[axis_index].text != spec.axis.text {
                let written = spec.basis.iter().find(|b| b.text == spec.axis.text);
                let mut others = spec
                    .basis
                    .iter()
                    .filter(|b| b.text != spec.axis.text)
                    .map(|b| b.text.as_str());
                let mut slots = ["…"; 3];
                slots[axis_index] = spec.axis.text.as_str();
                for (k, slot) in slots.iter_mut().enumerate() {
                    if k != axis_index {
                        *slot = others.next().unwrap_or("…");
                    }
                }
                errors.push(
                    Diagnostic::new(
                        ErrorCode::AxisPosition,
                        written.map_or(spec.basis[axis_index].span, |b| b.span),
                        format!(
                            "the axis `{}` must stay the {} unit vector of the new frame `{}`",
                            spec.axis.text,
                            ordinal(axis_index),
                            spec.name.text
                        ),
                    )
                    .with_label(match written {
                        Some(_) => "the axis is not at its position".to_string(),
                        None => "the axis is missing from this basis".to_string(),
                    })
                    .with_related(
                        spec.axis.span,
                        format!(
                            "the {} unit vector of `{}`",
                            ordinal(axis_index),
                            spec.parent.text
                        ),
                    )
                    .with_help(format!(
                        "a rotation keeps its axis in place: write the basis as ({})",
                        slots.join(", ")
                    )),
                );
                tree.broken.insert(spec.name.text.clone());
                continue;
            }
            let mut ok = true;
            for (k, name) in spec.basis.iter().enumerate() {
                if k == axis_index {
                    continue;
                }
                let earlier_in_triple = spec.basis[..k]
                    .iter()
                    .find(|b| b.text == name.text)
                    .map(|b| b.span);
                let first = unit_ids
                    .get(&name.text)
                    .map(|id| tree.unit_vectors[id.0].span)
                    .or(earlier_in_triple);
                if let Some(first) = first {
                    errors.push(reused(name, first));
                    ok = false;
                }
            }
            if !ok {
                tree.broken.insert(spec.name.text.clone());
                continue;
            }
            let id = FrameId(tree.frames.len());
            let mut basis = [axis; 3];
            for (k, name) in spec.basis.iter().enumerate() {
                if k != axis_index {
                    basis[k] = new_unit_vector(&mut tree, &mut unit_ids, name, id, k);
                }
            }
            tree.push(TreeFrame {
                name: spec.name.text.clone(),
                span: spec.name.span,
                basis,
                rotation: Some(TreeRotation {
                    parent: parent_id,
                    axis,
                    axis_index,
                    spec: i,
                }),
            });
            queue.push_back((Parent::Spec(i), id));
        }
    }
    for &i in &unique {
        if tree.frame(&specs[i].name.text).is_none() {
            tree.broken.insert(specs[i].name.text.clone());
        }
    }
    (tree, errors)
}

fn new_unit_vector(
    tree: &mut FrameTree,
    unit_ids: &mut HashMap<String, UnitVectorId>,
    name: &Ident,
    frame: FrameId,
    index: usize,
) -> UnitVectorId {
    let id = UnitVectorId(tree.unit_vectors.len());
    tree.unit_vectors.push(UnitVector {
        name: name.text.clone(),
        span: name.span,
        frame,
        index,
    });
    unit_ids.entry(name.text.clone()).or_insert(id);
    id
}

fn reused(name: &Ident, first: Span) -> Diagnostic {
    Diagnostic::new(
        ErrorCode::UnitVectorReused,
        name.span,
        format!("the unit-vector name `{}` is already used for another vector", name.text),
    )
    .with_label("used again here")
    .with_related(first, "first used here")
    .with_help("only the rotation axis is shared between two frames; give the other unit vectors new names")
}

fn report_cycle(specs: &[FrameSpec<'_>], members: &[usize], errors: &mut Vec<Diagnostic>) {
    let Some(&first) = members.iter().min_by_key(|&&m| specs[m].name.span.start) else {
        return;
    };
    let start = members.iter().position(|&m| m == first).unwrap_or(0);
    let mut names: Vec<&str> = members[start..]
        .iter()
        .chain(&members[..start])
        .map(|&m| specs[m].name.text.as_str())
        .collect();
    names.push(specs[first].name.text.as_str());
    let mut diagnostic = Diagnostic::new(
        ErrorCode::RotationCycle,
        specs[first].name.span,
        format!(
            "frames rotate from each other in a loop: {}",
            names.join(" → ")
        ),
    )
    .with_label("this frame is rotated from itself, through the loop")
    .with_help("one frame of the chain must rotate from the referential or from a frame that does");
    for &member in members {
        diagnostic = diagnostic.with_related(
            specs[member].parent.span,
            format!("`{}` rotates from here", specs[member].name.text),
        );
    }
    errors.push(diagnostic);
}

fn unreachable(
    specs: &[FrameSpec<'_>],
    parent: &[Parent],
    start: usize,
    reference: &Ident,
) -> Diagnostic {
    let mut chain = vec![specs[start].name.text.as_str()];
    let mut seen = HashSet::from([start]);
    let mut current = start;
    while let Parent::Spec(next) = parent[current] {
        chain.push(specs[next].name.text.as_str());
        if !seen.insert(next) {
            break;
        }
        current = next;
    }
    Diagnostic::new(
        ErrorCode::FrameUnreachable,
        specs[start].name.span,
        format!(
            "frame `{}` never reaches the referential `{}`",
            specs[start].name.text, reference.text
        ),
    )
    .with_label(format!("its parent chain {} loops", chain.join(" → ")))
    .with_help(format!(
        "rotate it, or a frame up its chain, from `{}`",
        reference.text
    ))
}
