//! Parts that hang: where no order builds a step, the parts of it that nothing below holds
//! (their studs go up into the parts above them, or they clip on from the side) are what
//! a person would join in the hand first. Each such group, with the parts of the step it
//! hangs from, becomes a subassembly placed as one unit (`hanging group`); the driver
//! forms them in the model ([`crate::model::Model::form_subassembly`]) and keeps them
//! only if they build more steps.

use crate::diag::{Code, Diagnostic};
use crate::geometry::{AssemblyGeometry, Geometry};
use crate::model::{AssemblyId, Model};

use super::Infeasible;

/// Members that hang, each with the members it joins.
type Hanging = Vec<(usize, Vec<usize>)>;

/// Instances of one step of `assembly` to build as a subassembly first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HangingGroup {
    pub assembly: AssemblyId,
    /// Sorted, at least two, all of one step.
    pub members: Vec<usize>,
    /// The members that hang, each with the members it joins.
    pub hanging: Hanging,
}

impl HangingGroup {
    /// W0806: the group is built first, as the subassembly `name`, in `model` as it was
    /// before.
    pub fn to_diagnostic(&self, model: &Model, name: &str) -> Diagnostic {
        const NAMED: usize = 6;
        let assembly = model.assembly(self.assembly);
        let instance = |i: usize| &assembly.instances[i];
        let step = instance(self.members[0]).step;
        let names = |list: &[usize]| {
            let mut text: Vec<String> = list.iter().take(NAMED).map(|&i| format!("`{}`", instance(i).name)).collect();
            if list.len() > NAMED {
                text.push(format!("{} more", list.len() - NAMED));
            }
            text.join(", ")
        };
        let hanging: Vec<usize> = self.hanging.iter().map(|(i, _)| *i).collect();
        let (verb, pronoun) = if hanging.len() == 1 { ("hangs", "it") } else { ("hang", "them") };
        let message = format!(
            "step {} of `{}` is built with {} of its parts joined first, as the subassembly `{name}`: {} {verb} from the parts that hold {pronoun}",
            step + 1,
            assembly.name,
            self.members.len(),
            names(&hanging),
        );
        let (first, first_partners) = &self.hanging[0];
        let mut d = Diagnostic::new(Code::PartsGrouped, instance(*first).span, message)
            .label(format!("nothing below holds it: it joins {}", names(first_partners)));
        for (i, partners) in self.hanging.iter().skip(1).take(NAMED) {
            d = d.with_secondary(instance(*i).span, format!("hangs: it joins {}", names(partners)));
        }
        for &i in self.members.iter().filter(|i| !hanging.contains(i)).take(NAMED) {
            d = d.with_secondary(instance(i).span, "joined with what hangs from it, first");
        }
        d.help(format!(
            "no order places these parts one at a time; `{name}` is built on the fixture and placed as one unit. To build them part by part, give the hanging parts something to rest on, or write `hanging error` in `{}`",
            assembly.name
        ))
    }
}

/// The groups of parts that hang in the steps no order builds, per step of an assembly
/// with `hanging group`: each part of the step that, upright, neither stands on the
/// fixture nor rests on a part, yet joins some part of its step, joined with those parts;
/// groups that share a part are one. A group that would be its whole assembly is left
/// out: building it apart is the same problem.
pub fn hanging_groups(model: &Model, geometry: &Geometry, infeasible: &[Infeasible]) -> Vec<HangingGroup> {
    let mut groups = Vec::new();
    let mut seen: Vec<(AssemblyId, usize)> = Vec::new();
    for failure in infeasible {
        let key = (failure.assembly, failure.step);
        let assembly = model.assembly(failure.assembly);
        if !assembly.group_hanging || seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let Some(upright) = geometry.get(failure.assembly) else { continue };
        let Some(step) = assembly.steps.get(failure.step) else { continue };
        let mut step_members = step.members.clone();
        step_members.sort_unstable();
        for (members, hanging) in step_groups(upright, &step_members) {
            if members.len() < assembly.instances.len() {
                groups.push(HangingGroup { assembly: failure.assembly, members, hanging });
            }
        }
    }
    groups
}

/// The hanging groups among `step` (instance indices, sorted) of `upright`, each sorted,
/// in the order of their first member, with the members that hang and what each joins.
fn step_groups(upright: &AssemblyGeometry, step: &[usize]) -> Vec<(Vec<usize>, Hanging)> {
    let in_step = |i: usize| step.binary_search(&i).is_ok();
    // Union-find over the step's parts, by position in `step`.
    let mut root: Vec<usize> = (0..step.len()).collect();
    fn find(root: &mut [usize], mut k: usize) -> usize {
        while root[k] != k {
            root[k] = root[root[k]];
            k = root[k];
        }
        k
    }
    let mut grouped = vec![false; step.len()];
    let mut hanging: Hanging = Vec::new();
    for (k, &i) in step.iter().enumerate() {
        let part = &upright.parts[i];
        if part.on_base || !part.supporters.is_empty() {
            continue;
        }
        let mut partners: Vec<usize> = part.joins.iter().map(|j| j.other).filter(|&o| o != i && in_step(o)).collect();
        partners.dedup();
        for &other in &partners {
            let other = step.binary_search(&other).expect("in the step");
            grouped[k] = true;
            grouped[other] = true;
            let (a, b) = (find(&mut root, k), find(&mut root, other));
            root[a.max(b)] = a.min(b);
        }
        if !partners.is_empty() {
            hanging.push((i, partners));
        }
    }
    let mut by_root: Vec<(usize, Vec<usize>)> = Vec::new();
    for k in (0..step.len()).filter(|&k| grouped[k]) {
        let r = find(&mut root, k);
        match by_root.iter_mut().find(|(root, _)| *root == r) {
            Some((_, members)) => members.push(step[k]),
            None => by_root.push((r, vec![step[k]])),
        }
    }
    by_root
        .into_iter()
        .map(|(_, members)| {
            let hangs = hanging.iter().filter(|(i, _)| members.binary_search(i).is_ok()).cloned().collect();
            (members, hangs)
        })
        .collect()
}
