//! `asmc graph`: the precedence/collision graph as JSON and as Graphviz DOT.

use serde::Serialize;
use std::fmt::Write;

use crate::geometry::Geometry;
use crate::graph::{Edge, EdgeKind, Graph};
use crate::model::{InstanceKind, Model};
use crate::source::SourceMap;

#[derive(Serialize)]
pub struct GraphDoc {
    pub format: &'static str,
    pub version: u32,
    pub source: String,
    /// Root first, then each subassembly.
    pub assemblies: Vec<AssemblyGraphDoc>,
}

#[derive(Serialize)]
pub struct AssemblyGraphDoc {
    pub name: String,
    /// In build order; the order of steps is itself a precedence.
    pub steps: Vec<StepDoc>,
    pub nodes: Vec<NodeDoc>,
    pub edges: Vec<EdgeDoc>,
}

#[derive(Serialize)]
pub struct StepDoc {
    pub name: Option<String>,
    pub parts: Vec<String>,
}

#[derive(Serialize)]
pub struct NodeDoc {
    pub name: String,
    pub kind: &'static str,
    #[serde(rename = "type")]
    pub type_name: String,
    /// 0-based index into `steps`.
    pub step: usize,
    pub line: usize,
    /// Grasps the part can be held with (before ordering decides which are free).
    pub grasps: Vec<String>,
    /// Grasps that can never be used on it, with the reason.
    pub dropped: Vec<DroppedDoc>,
    pub on_base: bool,
}

#[derive(Serialize)]
pub struct DroppedDoc {
    pub grasp: String,
    pub reason: String,
}

#[derive(Serialize)]
pub struct EdgeDoc {
    pub kind: &'static str,
    pub from: String,
    pub to: String,
    pub grasp: Option<String>,
    pub cause: String,
}

fn short(name: &str) -> &str {
    name.rsplit("::").next().unwrap_or(name)
}

pub fn graph_doc(model: &Model, geometry: &Geometry, graph: &Graph, sources: &SourceMap, source: &str) -> GraphDoc {
    let assemblies = graph
        .assemblies
        .iter()
        .map(|g| {
            let assembly = model.assembly(g.assembly);
            let geo = geometry.get(g.assembly).expect("graph and geometry cover the same assemblies");
            let name = |i: usize| assembly.instances[i].name.clone();
            let nodes = assembly
                .instances
                .iter()
                .zip(&geo.parts)
                .map(|(instance, placed)| NodeDoc {
                    name: instance.name.clone(),
                    kind: match instance.kind {
                        InstanceKind::Part(_) => "part",
                        InstanceKind::Subassembly(_) => "subassembly",
                    },
                    type_name: match instance.kind {
                        InstanceKind::Part(t) => model.part_type(t).name.clone(),
                        InstanceKind::Subassembly(a) => model.assembly(a).name.clone(),
                    },
                    step: instance.step,
                    line: sources.line_number(instance.span),
                    grasps: placed.grasps.iter().map(|o| model.grasp(o.grasp).name.clone()).collect(),
                    dropped: placed
                        .dropped
                        .iter()
                        .map(|(g, r)| DroppedDoc { grasp: model.grasp(*g).name.clone(), reason: r.describe() })
                        .collect(),
                    on_base: placed.on_base,
                })
                .collect();
            let edges = g
                .edges
                .iter()
                .map(|e| EdgeDoc {
                    kind: e.kind.name(),
                    from: name(e.from),
                    to: name(e.to),
                    grasp: e.grasp.map(|id| model.grasp(id).name.clone()),
                    cause: cause(model, assembly, e),
                })
                .collect();
            AssemblyGraphDoc {
                name: assembly.name.clone(),
                steps: assembly
                    .steps
                    .iter()
                    .map(|s| StepDoc { name: s.name.clone(), parts: s.members.iter().map(|&i| name(i)).collect() })
                    .collect(),
                nodes,
                edges,
            }
        })
        .collect();
    GraphDoc { format: "asmc-graph", version: 1, source: source.to_string(), assemblies }
}

fn cause(model: &Model, assembly: &crate::model::Assembly, edge: &Edge) -> String {
    let from = &assembly.instances[edge.from].name;
    let to = &assembly.instances[edge.to].name;
    match edge.kind {
        EdgeKind::Support => format!("`{to}` rests on `{from}`"),
        EdgeKind::Contact => format!("`{to}` is held by contact with `{from}`"),
        EdgeKind::Blocks => format!("`{from}` cannot be lowered into place once `{to}` is there"),
        EdgeKind::Grasp => {
            let grasp = edge.grasp.map(|g| short(&model.grasp(g).name).to_string()).unwrap_or_default();
            format!("the tool holding `{from}` with `{grasp}` hits `{to}`")
        }
        EdgeKind::Before => format!("the file says `{from} before {to}`"),
        EdgeKind::Connection => format!("`{to}` connects to `{from}`"),
    }
}

fn dot_id(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// Graphviz: steps as clusters in build order, one colour and style per edge kind.
pub fn graph_dot(model: &Model, graph: &Graph) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "digraph asmc {{");
    let _ =
        writeln!(out, "  compound=true;\n  rankdir=LR;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];");
    let _ = writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=9];");
    for (a, g) in graph.assemblies.iter().enumerate() {
        let assembly = model.assembly(g.assembly);
        let node = |i: usize| dot_id(&format!("{a}:{}", assembly.instances[i].name));
        let _ = writeln!(out, "  subgraph cluster_a{a} {{\n    label={};\n    style=bold;", dot_id(&assembly.name));
        for (s, step) in assembly.steps.iter().enumerate() {
            let label = step.name.clone().unwrap_or_else(|| format!("step {}", s + 1));
            let _ = writeln!(
                out,
                "    subgraph cluster_a{a}_s{s} {{\n      label={};\n      style=dashed;",
                dot_id(&label)
            );
            for &i in &step.members {
                let instance = &assembly.instances[i];
                let (type_name, shape) = match instance.kind {
                    InstanceKind::Part(t) => (short(&model.part_type(t).name).to_string(), "box"),
                    InstanceKind::Subassembly(s) => (short(&model.assembly(s).name).to_string(), "box3d"),
                };
                let label = dot_id(&format!("{}\n{type_name}", instance.name));
                let _ = writeln!(out, "      {} [label={label}, shape={shape}];", node(i));
            }
            let _ = writeln!(out, "    }}");
        }
        for (s, pair) in assembly.steps.windows(2).enumerate() {
            if let (Some(&x), Some(&y)) = (pair[0].members.first(), pair[1].members.first()) {
                let _ = writeln!(
                    out,
                    "    {} -> {} [ltail=cluster_a{a}_s{s}, lhead=cluster_a{a}_s{}, color=gray, penwidth=3, arrowsize=1.5];",
                    node(x),
                    node(y),
                    s + 1
                );
            }
        }
        let _ = writeln!(out, "  }}");
        for e in &g.edges {
            let style = match e.kind {
                EdgeKind::Support => "color=black".to_string(),
                EdgeKind::Contact => "color=gray40, style=dotted".to_string(),
                EdgeKind::Blocks => "color=red, penwidth=2".to_string(),
                EdgeKind::Grasp => {
                    let grasp = e.grasp.map(|g| short(&model.grasp(g).name).to_string()).unwrap_or_default();
                    format!("color=blue, style=dashed, label={}", dot_id(&grasp))
                }
                EdgeKind::Before => "color=darkgreen, style=dotted, penwidth=2".to_string(),
                EdgeKind::Connection => "color=blue".to_string(),
            };
            let _ = writeln!(out, "  {} -> {} [{style}];", node(e.from), node(e.to));
        }
    }
    let _ = writeln!(out, "}}");
    out
}
