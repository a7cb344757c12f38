//! Stage 5: the precedence/collision graph. Nodes are the instances of each assembly;
//! edges say which must come before which, and why. `blocks` and `grasp` edges towards
//! parts of later steps are kept: the order of the steps satisfies them, but steps merged
//! under `relax_steps` (and the advice on relaxing after a failed build) need them.

use crate::geometry::{AssemblyGeometry, Geometry, Orientation};
use crate::model::{AssemblyId, GraspId, Model};
use rayon::prelude::*;

#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum EdgeKind {
    /// `to` rests on `from`: `to` needs at least one of its supporters placed first.
    Support,
    /// `to` joins nothing and rests on nothing, and touches `from`: held by contact (a
    /// clip, a hinge, a connection asmc does not model), `from` holds it as a supporter
    /// does.
    Contact,
    /// `from`'s insertion sweep hits `to`: `from` must come before `to`.
    Blocks,
    /// Grasp `grasp` of `from` hits `to`: if `from` uses it, `from` must come first.
    Grasp,
    /// The file says `from before to`.
    Before,
    /// `to` connects to `from` (a stud in a socket, a pin in a hole). Where `to` makes the
    /// joint moving down, `from` holds it once placed, as a supporter does; a joint that
    /// goes up or sideways is also a `Blocks` edge (`to` must come first).
    Connection,
}

impl EdgeKind {
    pub fn name(self) -> &'static str {
        match self {
            EdgeKind::Support => "support",
            EdgeKind::Contact => "contact",
            EdgeKind::Blocks => "blocks",
            EdgeKind::Grasp => "grasp",
            EdgeKind::Before => "before",
            EdgeKind::Connection => "connection",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Edge {
    pub kind: EdgeKind,
    pub from: usize,
    pub to: usize,
    pub grasp: Option<GraspId>,
}

pub struct AssemblyGraph {
    pub assembly: AssemblyId,
    /// The view of the geometry it was built from.
    pub orientation: Orientation,
    /// Sorted, without duplicates.
    pub edges: Vec<Edge>,
    /// Edge indices by `from` and by `to`.
    by_from: Vec<Vec<u32>>,
    by_to: Vec<Vec<u32>>,
}

impl AssemblyGraph {
    pub fn edges_from(&self, node: usize) -> impl Iterator<Item = &Edge> {
        self.by_from.get(node).into_iter().flatten().map(|&e| &self.edges[e as usize])
    }

    pub fn edges_to(&self, node: usize) -> impl Iterator<Item = &Edge> {
        self.by_to.get(node).into_iter().flatten().map(|&e| &self.edges[e as usize])
    }
}

pub struct Graph {
    /// Root first, then subassemblies, as in the geometry; upright.
    pub assemblies: Vec<AssemblyGraph>,
    /// The graphs of the geometry's turned views.
    pub turned: Vec<AssemblyGraph>,
}

impl Graph {
    /// The graph of the assembly in `orientation`, if the geometry has that view.
    pub fn view(&self, id: AssemblyId, orientation: Orientation) -> Option<&AssemblyGraph> {
        self.assemblies.iter().chain(&self.turned).find(|g| g.assembly == id && g.orientation == orientation)
    }
}

/// Each view's graph stands alone: they are built in parallel, in the views' order.
pub fn build(model: &Model, geometry: &Geometry) -> Graph {
    Graph {
        assemblies: geometry.assemblies.par_iter().map(|g| assembly_graph(model, g)).collect(),
        turned: geometry.turned.par_iter().map(|g| assembly_graph(model, g)).collect(),
    }
}

/// Adds the graphs of the geometry's views that `graph` lacks (after
/// [`crate::geometry::turn_every_way`]).
pub fn add_views(model: &Model, geometry: &Geometry, graph: &mut Graph) {
    let have: std::collections::HashSet<(AssemblyId, Orientation)> =
        graph.assemblies.iter().chain(&graph.turned).map(|g| (g.assembly, g.orientation)).collect();
    let lacking: Vec<&AssemblyGeometry> =
        geometry.turned.iter().filter(|g| !have.contains(&(g.assembly, g.orientation))).collect();
    let added: Vec<AssemblyGraph> = lacking.par_iter().map(|g| assembly_graph(model, g)).collect();
    graph.turned.extend(added);
}

fn assembly_graph(model: &Model, geometry: &AssemblyGeometry) -> AssemblyGraph {
    let parts = &geometry.parts;
    // Edges towards parts of later steps are kept too (see the module's comment): every
    // other part counts.
    let mut edges = Vec::new();
    for (b, part) in parts.iter().enumerate() {
        for &a in &part.supporters {
            if !part.joins.iter().any(|j| j.other == a) {
                let kind = if part.touching.contains(&a) { EdgeKind::Contact } else { EdgeKind::Support };
                edges.push(Edge { kind, from: a, to: b, grasp: None });
            }
        }
        for join in &part.joins {
            edges.push(Edge { kind: EdgeKind::Connection, from: join.other, to: b, grasp: None });
        }
        // A partner joined by no way that goes down cannot be joined by the tool once it
        // is in place: this part must come first.
        for join in part.joins.iter().filter(|j| !part.joins_down(j.other)) {
            if join.other != b {
                edges.push(Edge { kind: EdgeKind::Blocks, from: b, to: join.other, grasp: None });
            }
        }
        for a in geometry.index.query(&part.sweep.aabb) {
            if a != b && !part.connected.contains(&a) && part.sweep.intersects(&parts[a].body) {
                edges.push(Edge { kind: EdgeKind::Blocks, from: b, to: a, grasp: None });
            }
        }
        for option in &part.grasps {
            for a in geometry.index.query(&option.volume.aabb) {
                if a != b && option.volume.intersects(&parts[a].body) {
                    edges.push(Edge { kind: EdgeKind::Grasp, from: b, to: a, grasp: Some(option.grasp) });
                }
            }
        }
    }
    for constraint in &model.assembly(geometry.assembly).before {
        edges.push(Edge { kind: EdgeKind::Before, from: constraint.first, to: constraint.then, grasp: None });
    }
    edges.sort();
    edges.dedup();
    let mut by_from = vec![Vec::new(); parts.len()];
    let mut by_to = vec![Vec::new(); parts.len()];
    for (k, e) in edges.iter().enumerate() {
        by_from[e.from].push(k as u32);
        by_to[e.to].push(k as u32);
    }
    AssemblyGraph { assembly: geometry.assembly, orientation: geometry.orientation, edges, by_from, by_to }
}
