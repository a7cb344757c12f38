//! Parts joined in the hand first: where no order builds a step part by part, a person
//! would join some of its parts first and set them in together. Two kinds of group:
//! - parts that *hang*: nothing below holds them (their studs go up into the parts above
//!   them, or they clip on from the side), with the parts of the step they join;
//! - the joined parts of a proved step's smallest conflicting set: the tool cannot place
//!   them one at a time among the parts built (a tile inside a shell it rests in).
//!
//! Each group becomes a subassembly placed as one unit (`hanging group`); the driver forms
//! them in the model ([`crate::model::Model::form_subassembly`]) and keeps them only where
//! fewer steps fail.

use crate::diag::{Code, Diagnostic};
use crate::geometry::{AssemblyGeometry, Geometry, UnionFind};
use crate::model::{AssemblyId, Model};

use super::{Infeasible, Unbuildable};

/// Instances of one step of `assembly` to join in the hand first, as a subassembly: parts
/// that hang under what they join, or the joined parts of a conflicting set.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HandGroup {
    pub assembly: AssemblyId,
    /// Sorted, at least two, all of one step.
    pub members: Vec<usize>,
    /// The members that hang, each with the members it joins; empty for a group of a
    /// conflicting set.
    pub hanging: Vec<(usize, Vec<usize>)>,
}

/// How many parts a W0806 names.
const NAMED: usize = 6;

impl HandGroup {
    /// W0806: the group is built first, as the subassembly `name`, in `model` as it was
    /// before.
    pub fn to_diagnostic(&self, model: &Model, name: &str) -> Diagnostic {
        let assembly = model.assembly(self.assembly);
        let instance = |i: usize| &assembly.instances[i];
        let names = |list: &[usize]| {
            let mut text: Vec<String> = list.iter().take(NAMED).map(|&i| format!("`{}`", instance(i).name)).collect();
            if list.len() > NAMED {
                text.push(format!("{} more", list.len() - NAMED));
            }
            text.join(", ")
        };
        let hanging: Vec<usize> = self.hanging.iter().map(|(i, _)| *i).collect();
        let why = match hanging.as_slice() {
            [] => format!("no order places {} one at a time among the parts built", names(&self.members)),
            [_] => format!("{} hangs from the parts that hold it", names(&hanging)),
            _ => format!("{} hang from the parts that hold them", names(&hanging)),
        };
        let message = format!(
            "step {} of `{}` is built with {} of its parts joined first, as the subassembly `{name}`: {why}",
            instance(self.members[0]).step + 1,
            assembly.name,
            self.members.len(),
        );
        let mut d = match self.hanging.first() {
            Some((first, partners)) => Diagnostic::new(Code::PartsGrouped, instance(*first).span, message)
                .label(format!("nothing below holds it: it joins {}", names(partners))),
            None => Diagnostic::new(Code::PartsGrouped, instance(self.members[0]).span, message)
                .label("joined with the others first"),
        };
        for (i, partners) in self.hanging.iter().skip(1).take(NAMED) {
            d = d.with_secondary(instance(*i).span, format!("hangs: it joins {}", names(partners)));
        }
        let others = self.members.iter().skip(usize::from(hanging.is_empty())).filter(|i| !hanging.contains(i));
        let label =
            if hanging.is_empty() { "joined with the others first" } else { "joined with what hangs from it, first" };
        for &i in others.take(NAMED) {
            d = d.with_secondary(instance(i).span, label);
        }
        let fix = if hanging.is_empty() {
            "change the step so that the tool reaches each part"
        } else {
            "give the hanging parts something to rest on"
        };
        d.help(format!(
            "`{name}` is built on the fixture and placed as one unit. To build them part by part, {fix}, or write `hanging error` in `{}`",
            assembly.name
        ))
    }
}

/// The groups of parts that hang in the steps no order builds, per step of an assembly
/// with `hanging group`: each part of the step that, upright, neither stands on the
/// fixture nor rests on a part, yet joins some part of its step, joined with those parts;
/// groups that share a part are one. A group that would be its whole assembly is left
/// out: building it apart is the same problem.
pub fn hanging_groups(model: &Model, geometry: &Geometry, infeasible: &[Infeasible]) -> Vec<HandGroup> {
    let mut groups = Vec::new();
    for (failure, upright) in failures_to_group(model, geometry, infeasible) {
        let assembly = model.assembly(failure.assembly);
        let mut step: Vec<usize> = assembly.steps[failure.step].members.clone();
        step.sort_unstable();
        let mut groups_of = UnionFind::new(step.len());
        let mut hanging = Vec::new();
        for (k, &i) in step.iter().enumerate() {
            let part = &upright.parts[i];
            if part.on_base || !part.supporters.is_empty() {
                continue;
            }
            let mut partners: Vec<usize> =
                part.joins.iter().map(|j| j.other).filter(|&o| o != i && step.binary_search(&o).is_ok()).collect();
            partners.dedup();
            for &other in &partners {
                groups_of.union(k, step.binary_search(&other).expect("in the step"));
            }
            if !partners.is_empty() {
                hanging.push((i, partners));
            }
        }
        for members in joined_groups(groups_of, &step) {
            if members.len() < assembly.instances.len() {
                let hangs = hanging.iter().filter(|(i, _)| members.binary_search(i).is_ok()).cloned().collect();
                groups.push(HandGroup { assembly: failure.assembly, members, hanging: hangs });
            }
        }
    }
    groups
}

/// The groups of joined parts among the smallest conflicting set of each step proved
/// impossible, in assemblies with `hanging group`: the parts of the set that belong to
/// the step, grouped by their joints with one another.
pub fn conflict_groups(model: &Model, geometry: &Geometry, infeasible: &[Infeasible]) -> Vec<HandGroup> {
    let mut groups = Vec::new();
    for (failure, upright) in failures_to_group(model, geometry, infeasible) {
        if !matches!(failure.why, Unbuildable::Proved { .. }) {
            continue;
        }
        let assembly = model.assembly(failure.assembly);
        let mut conflict: Vec<usize> =
            failure.parts.iter().map(|(i, _)| *i).filter(|&i| assembly.instances[i].step == failure.step).collect();
        conflict.sort_unstable();
        conflict.dedup();
        let mut groups_of = UnionFind::new(conflict.len());
        for (k, &i) in conflict.iter().enumerate() {
            for join in &upright.parts[i].joins {
                if let Ok(other) = conflict.binary_search(&join.other) {
                    groups_of.union(k, other);
                }
            }
        }
        for members in joined_groups(groups_of, &conflict) {
            if members.len() < assembly.instances.len() {
                groups.push(HandGroup { assembly: failure.assembly, members, hanging: Vec::new() });
            }
        }
    }
    groups
}

/// Each failed step once, of an assembly with `hanging group`, with the assembly upright.
fn failures_to_group<'a>(
    model: &Model,
    geometry: &'a Geometry,
    infeasible: &'a [Infeasible],
) -> Vec<(&'a Infeasible, &'a AssemblyGeometry)> {
    let mut out: Vec<(&Infeasible, &AssemblyGeometry)> = Vec::new();
    for failure in infeasible {
        let assembly = model.assembly(failure.assembly);
        let seen = out.iter().any(|(f, _)| (f.assembly, f.step) == (failure.assembly, failure.step));
        if !assembly.group_hanging || seen || failure.step >= assembly.steps.len() {
            continue;
        }
        if let Some(upright) = geometry.get(failure.assembly) {
            out.push((failure, upright));
        }
    }
    out
}

/// The sets of two or more that `sets` (over positions in `items`) joined, as the items
/// at those positions (sorted, as `items` is), in the order of their first member.
fn joined_groups(sets: UnionFind, items: &[usize]) -> Vec<Vec<usize>> {
    sets.groups().into_iter().filter(|set| set.len() >= 2).map(|set| set.iter().map(|&k| items[k]).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::joined_groups;
    use crate::geometry::UnionFind;

    #[test]
    fn joined_groups_give_each_group_once_in_the_order_of_its_first_member() {
        let mut unions = UnionFind::new(6);
        unions.union(4, 1);
        unions.union(2, 5);
        unions.union(5, 4);
        unions.union(3, 3);
        // Items at positions 0..6; 0 and 3 joined nothing (3 only itself).
        assert_eq!(joined_groups(unions, &[10, 11, 12, 13, 14, 15]), vec![vec![11, 12, 14, 15]]);
        let mut apart = UnionFind::new(4);
        apart.union(0, 1);
        apart.union(2, 3);
        assert_eq!(joined_groups(apart, &[1, 2, 3, 4]), vec![vec![1, 2], vec![3, 4]]);
    }
}
