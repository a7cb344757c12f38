//! The verified plan as LDraw building instructions (`asmc compile --emit ldraw`): an MPD
//! document with one step per action of the plan, in the robot's order.
//!
//! Each assembly is a `0 FILE` section of its own, built in its own steps and placed by one
//! type-1 line in the step where it joins its parent; a subassembly built several times is
//! one section, placed by each of its lines. A part read from an LDraw file is written as
//! its own type-1 line, unchanged (part file, colour, matrix and position), so the
//! instructions place exactly the parts of the source, and the parts the source embeds
//! follow the sections as they are. A part of an `.asm` file is written from its pose with
//! its `ldraw` number; one without a number is a comment in its step.
//!
//! A turnover ends its step with `0 ROTSTEP` (MLCad's meta command): the view shows the
//! assembly the way it then sits on the fixture, which is how the robot sees it while it
//! places the next parts.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write;

use nalgebra::{Matrix3, Vector3};

use super::plan_doc::{ActionDoc, PlanDoc};
use crate::diag::Diagnostic;
use crate::geometry::Orientation;
use crate::ldraw::lower::{LDU, axes};
use crate::ldraw::read::{self, LdrawFile, key_of};
use crate::model::{AssemblyId, Instance, InstanceKind, Model, PartType};
use crate::pose::Pose;
use crate::source::{FileId, SourceMap, Span};

/// The colour of a part written from an `.asm` file: LDraw's Light Bluish Grey. A
/// subassembly's line has 16, the colour of what places it, as LDraw's own submodels do.
pub const DEFAULT_COLOUR: &str = "71";

/// The instructions, and what they could not draw.
pub struct LdrawDoc {
    pub text: String,
    /// Part types of `.asm` files with no `ldraw` number, each with how many of its
    /// instances the instructions name in a comment in place of a type-1 line.
    pub unnumbered: Vec<(String, usize)>,
}

/// What one step of an assembly's section does.
#[derive(Copy, Clone)]
enum StepKind {
    /// Places this instance of the assembly.
    Place(usize),
    /// Turns the assembly over at the station; it then sits this way.
    Turn(Orientation),
    /// Turns this subassembly instance over at the station before it is placed.
    TurnSub(usize, Orientation),
}

struct Step<'d> {
    kind: StepKind,
    action: &'d ActionDoc,
    /// The plan's action indices: one per copy of the assembly the plan builds.
    indices: Vec<usize>,
}

/// An assembly's build: the steps of its first copy (copies are built alike).
struct Built<'d> {
    assembly: AssemblyId,
    steps: Vec<Step<'d>>,
}

/// The plan's actions, per assembly, each turnover with the copy it turns: one whose part is
/// empty turns the copy whose next placement follows, one that names a subassembly turns
/// it before the action that places it.
fn builds<'d>(model: &Model, doc: &'d PlanDoc) -> Vec<Built<'d>> {
    let id_of = |name: &str| model.assemblies.iter().position(|a| a.name == name).map(|i| AssemblyId(i as u32));
    // (assembly, copy prefix such as `west.`, its steps)
    let mut copies: Vec<(AssemblyId, String, Vec<Step>)> = Vec::new();
    for (k, action) in doc.actions.iter().enumerate() {
        let Some(orientation) = Orientation::from_name(&action.orientation) else { continue };
        let later = &doc.actions[k + 1..];
        let owner = if !action.is_turnover() {
            Some(action)
        } else if action.part.is_empty() {
            later.iter().find(|a| !a.is_turnover() && a.assembly == action.assembly)
        } else {
            later.iter().find(|a| a.kind == "subassembly" && a.part == action.part)
        };
        let Some(owner) = owner else { continue };
        let Some(id) = id_of(&owner.assembly) else { continue };
        let local = owner.part.rsplit('.').next().unwrap_or(&owner.part);
        let prefix = owner.part[..owner.part.len() - local.len()].to_string();
        let Some(instance) = model.assembly(id).instances.iter().position(|i| i.name == local) else { continue };
        let kind = match (action.is_turnover(), action.part.is_empty()) {
            (false, _) => StepKind::Place(instance),
            (true, true) => StepKind::Turn(orientation),
            (true, false) => StepKind::TurnSub(instance, orientation),
        };
        let step = Step { kind, action, indices: vec![action.index] };
        match copies.iter_mut().find(|(a, p, _)| *a == id && *p == prefix) {
            Some((_, _, steps)) => steps.push(step),
            None => copies.push((id, prefix, vec![step])),
        }
    }
    let mut built: Vec<Built> = Vec::new();
    for (assembly, _, steps) in copies {
        match built.iter_mut().find(|b| b.assembly == assembly) {
            Some(first) => {
                for (step, copy) in first.steps.iter_mut().zip(&steps) {
                    step.indices.extend(&copy.indices);
                }
            }
            None => built.push(Built { assembly, steps }),
        }
    }
    built
}

/// A type-1 line of an LDraw file: `1`, the colour, the position and the matrix, then the
/// file it places.
struct TypeOne<'t> {
    line: &'t str,
    /// Byte offset in `line` where the placed file's name starts.
    target_at: usize,
    matrix: Matrix3<f64>,
    /// LDU, in the LDraw file's frame.
    offset: Vector3<f64>,
}

impl TypeOne<'_> {
    fn target(&self) -> &str {
        self.line[self.target_at..].trim()
    }
}

/// The type-1 line `span` covers, if it is one in an LDraw file.
fn type_one<'s>(sources: &'s SourceMap, span: Span) -> Option<TypeOne<'s>> {
    if !crate::ldraw::is_ldraw_path(&sources.get(span.file).path) {
        return None;
    }
    let line = sources.text(span);
    let mut numbers = [0.0f64; 13];
    let mut words = 0;
    let mut target_at = None;
    let mut rest = line;
    while let Some(start) = rest.find(|c: char| !c.is_whitespace()) {
        let at = line.len() - rest.len() + start;
        if words == 14 {
            target_at = Some(at);
            break;
        }
        let word_end = rest[start..].find(char::is_whitespace).map_or(rest.len(), |e| start + e);
        let word = &rest[start..word_end];
        match words {
            0 if word != "1" => return None,
            // A colour may be a number or a direct colour such as `0x2FF0000`.
            0 | 1 => {}
            _ => numbers[words - 1] = word.parse().ok().filter(|v: &f64| v.is_finite())?,
        }
        words += 1;
        rest = &rest[word_end..];
    }
    let target_at = target_at?;
    let [_, x, y, z, a, b, c, d, e, f, g, h, i] = numbers;
    Some(TypeOne { line, target_at, matrix: Matrix3::new(a, b, c, d, e, f, g, h, i), offset: Vector3::new(x, y, z) })
}

/// Where LDraw's origin of a part type is in the part frame. A part type made from an LDraw
/// model (`ldraw_NUMBER`, in an LDraw file or in the `.asm` text `asmc import` wrote) is in
/// the LDraw part's frame; any other (`std::lego`, a part of an `.asm` file) has its origin
/// at the centre of its base, and LDraw's origin of a brick, plate or tile is the centre of
/// the top of its body.
fn ldraw_origin(sources: &SourceMap, part: &PartType) -> Vector3<f64> {
    let file = sources.get(part.span.file);
    if crate::ldraw::is_ldraw_path(&file.path) || file.text.starts_with(crate::ldraw::write::IMPORTED) {
        Vector3::zeros()
    } else {
        Vector3::new(0.0, 0.0, part.bounds.max.z)
    }
}

/// LDraw's x → −x, the mirror a mirrored submodel is read with.
fn mirror() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0))
}

/// The view of an assembly that sits `orientation` on its fixture, as LDraw axes: the
/// rotation that takes the assembly as drawn to the way it sits. A mirrored submodel's
/// section is the file before its mirror, so it is shown turned by the mirror image of the
/// rotation (which is a rotation too).
fn view_rotation(orientation: Orientation, mirrored: bool) -> Matrix3<f64> {
    let c = axes();
    let turned = c.transpose() * orientation.rotation().to_rotation_matrix().matrix() * c;
    if mirrored { mirror() * turned * mirror() } else { turned }
}

/// The angles `(x, y, z)` in degrees of `ROTSTEP x y z` for `rotation`: LPub3D and
/// Bricksmith turn the model by `Rx(x)·Ry(y)·Rz(z)` (z first, as MLCad writes them),
/// right-handed about LDraw's axes.
fn rotstep_angles(rotation: &Matrix3<f64>) -> [f64; 3] {
    // Rounding noise would pick between ±180°, and a sign of zero between atan2's halves.
    let r = rotation.map(|v| if v.abs() < 1e-9 { 0.0 } else { v });
    let sin_y = r[(0, 2)].clamp(-1.0, 1.0);
    let y = sin_y.asin();
    let (x, z) = if sin_y.abs() < 1.0 - 1e-9 {
        ((-r[(1, 2)] + 0.0).atan2(r[(2, 2)]), (-r[(0, 1)] + 0.0).atan2(r[(0, 0)]))
    } else {
        // x and z turn about the same axis here: all of it is x.
        (r[(2, 1)].atan2(r[(1, 1)]), 0.0)
    };
    [x, y, z].map(|a| {
        let degrees = (a.to_degrees() * 1000.0).round() / 1000.0;
        if degrees == -180.0 { 180.0 } else { degrees + 0.0 }
    })
}

/// The line that ends a step after which the assembly sits `orientation`. `REL` turns the
/// model within the viewer's usual view, so the step looks as the others do, only turned
/// as the robot has it; upright again is `END`, that usual view itself.
fn rotstep(orientation: Orientation, mirrored: bool) -> String {
    if orientation == Orientation::ZUp {
        return "0 ROTSTEP END".to_string();
    }
    let [x, y, z] = rotstep_angles(&view_rotation(orientation, mirrored));
    format!("0 ROTSTEP {} {} {} REL", number(x, 3), number(y, 3), number(z, 3))
}

/// At most `decimals` decimals, trailing zeros dropped, no `-0`.
fn number(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_string() } else { text.to_string() }
}

/// A type-1 line for `file_T_placed` (asmc axes, metres), converted to LDraw's (LDU, −y up):
/// positions to 1/1000 LDU (0.4 µm), the matrix to 6 decimals.
fn written_line(colour: &str, pose: &Pose, target: &str) -> String {
    let c = axes();
    let t = c.transpose() * pose.translation.vector / LDU;
    let m = c.transpose() * pose.rotation.to_rotation_matrix().matrix() * c;
    let mut out = format!("1 {colour} {} {} {}", number(t.x, 3), number(t.y, 3), number(t.z, 3));
    for row in 0..3 {
        for col in 0..3 {
            let _ = write!(out, " {}", number(m[(row, col)], 6));
        }
    }
    let _ = write!(out, " {target}");
    out
}

/// A name for a file section from an `.asm` name: letters, digits, `_`, `-` and `.`.
fn file_name(name: &str) -> String {
    let stem: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.') { c } else { '_' }).collect();
    format!("{stem}.ldr")
}

/// The LDraw file name of a part number: `3001` is `3001.dat`; a name with its extension
/// stays as it is.
fn part_file(number: &str) -> String {
    let lower = number.to_ascii_lowercase();
    if [".dat", ".ldr", ".mpd"].iter().any(|e| lower.ends_with(e)) {
        number.to_string()
    } else {
        format!("{number}.dat")
    }
}

/// Text for a comment line: one line.
fn one_line(text: &str) -> String {
    text.replace(['\r', '\n'], " ")
}

/// The LDraw documents the model's lines come from, each read once.
#[derive(Default)]
struct Documents {
    read: HashMap<FileId, Vec<LdrawFile>>,
    /// In the order first used, for the embedded parts they hold.
    order: Vec<FileId>,
}

impl Documents {
    fn files(&mut self, sources: &SourceMap, file: FileId) -> &[LdrawFile] {
        let order = &mut self.order;
        self.read.entry(file).or_insert_with(|| {
            let source = sources.get(file);
            let name = source.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            order.push(file);
            // The model read it already, and said what is wrong with it.
            read::read(file, &name, &source.text, &mut Vec::new())
        })
    }

    /// The file of its document a line is in.
    fn file_of(&mut self, sources: &SourceMap, span: Span) -> Option<&LdrawFile> {
        self.files(sources, span.file).iter().rev().find(|f| f.span.start <= span.start)
    }
}

/// One `0 FILE` section: an assembly's build.
struct Section<'d> {
    built: Built<'d>,
    name: String,
    /// Its name is not the one the LDraw lines placing it give: they are written with this.
    renamed: bool,
    title: String,
    /// Its lines are those of an LDraw file: `assembly_T_file`'s translation (asmc axes,
    /// metres), by which the lowering moved the file; zero for an `.asm` assembly.
    shift: Vector3<f64>,
    /// An LDraw submodel placed mirrored: the section is the file, which its lines mirror.
    mirrored: bool,
}

/// The instructions for `doc`, the plan of `model`. A plan whose names do not match the
/// model is the verifier's E0802.
pub fn ldraw_doc(model: &Model, doc: &PlanDoc, sources: &SourceMap) -> Result<LdrawDoc, Vec<Diagnostic>> {
    super::plan_doc::plan_input(model, doc)?;
    let mut built = builds(model, doc);
    if let Some(root) = model.root
        && let Some(at) = built.iter().position(|b| b.assembly == root)
    {
        let first = built.remove(at);
        built.insert(0, first);
    }
    let mut documents = Documents::default();
    // How the LDraw lines placing each subassembly name it, and whether they mirror it.
    let mut placed_as: HashMap<AssemblyId, (String, bool)> = HashMap::new();
    for b in &built {
        for instance in &model.assembly(b.assembly).instances {
            if let (&InstanceKind::Subassembly(sub), Some(line)) = (&instance.kind, type_one(sources, instance.span)) {
                placed_as.entry(sub).or_insert_with(|| (line.target().to_string(), line.matrix.determinant() < 0.0));
            }
        }
    }
    for b in &built {
        if let Some(span) = line_span(model, sources, b.assembly) {
            documents.files(sources, span.file);
        }
    }
    let embedded = embedded_files(sources, &mut documents);
    let mut taken: HashSet<String> = embedded.iter().map(|(key, _)| key.clone()).collect();
    let mut sections: Vec<Section> = Vec::new();
    for b in built {
        let assembly = model.assembly(b.assembly);
        // A subassembly asmc formed has no file of its own: its parts' lines are in the
        // parent's.
        let formed = model.formed.iter().any(|f| f.subassembly == b.assembly);
        let from_file = (!formed)
            .then(|| line_span(model, sources, b.assembly).and_then(|span| documents.file_of(sources, span)))
            .flatten();
        let title = from_file.and_then(|f| f.title.clone()).unwrap_or_else(|| assembly.name.clone());
        let (name, mirrored) = match placed_as.get(&b.assembly) {
            Some((target, mirrored)) => (target.clone(), *mirrored),
            None => (from_file.map_or_else(|| file_name(&assembly.name), |f| f.name.clone()), false),
        };
        let shift = file_shift(model, sources, b.assembly, mirrored, 0).unwrap_or_else(Vector3::zeros);
        sections.push(Section { built: b, name, renamed: false, title, shift, mirrored });
    }
    // A file placed both as itself and mirrored is two assemblies, two builds: the file
    // keeps its name, and its mirror image takes the assembly's.
    let mut naming: Vec<usize> = (0..sections.len()).collect();
    naming.sort_by_key(|&k| sections[k].mirrored);
    for k in naming {
        let section = &mut sections[k];
        if taken.contains(&key_of(&section.name)) {
            let base = file_name(&model.assembly(section.built.assembly).name);
            let stem = base.trim_end_matches(".ldr").to_string();
            let mut name = base;
            let mut n = 1;
            while taken.contains(&key_of(&name)) {
                n += 1;
                name = format!("{stem}_{n}.ldr");
            }
            section.renamed = placed_as.contains_key(&section.built.assembly);
            section.name = name;
        }
        taken.insert(key_of(&section.name));
    }
    let mut writer = Writer { model, sources, sections: &sections, unnumbered: BTreeMap::new(), out: String::new() };
    for (k, section) in sections.iter().enumerate() {
        writer.section(section, (k == 0).then_some(doc.source.as_str()));
    }
    for (_, text) in &embedded {
        for line in text.lines() {
            writer.out.push_str(line);
            writer.out.push('\n');
        }
    }
    Ok(LdrawDoc { text: writer.out, unnumbered: writer.unnumbered.into_iter().collect() })
}

/// The LDraw line of the assembly's first instance that has one.
fn line_span(model: &Model, sources: &SourceMap, id: AssemblyId) -> Option<Span> {
    model.assembly(id).instances.iter().map(|i| i.span).find(|&s| type_one(sources, s).is_some())
}

/// Every file of the LDraw documents used that is not a model (an embedded part, or a
/// `!DATA` block), as (key, its text from its `0 FILE` line on), each key once: the
/// original lines that place them need them.
fn embedded_files(sources: &SourceMap, documents: &mut Documents) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for file in documents.order.clone() {
        let text = &sources.get(file).text;
        let files = documents.files(sources, file);
        let mut starts: Vec<usize> = files.iter().map(|f| f.span.start as usize).collect();
        starts.push(text.len());
        for (k, f) in files.iter().enumerate() {
            let is_model = !f.is_part && f.lines.iter().any(|l| matches!(l, read::Line::Ref(_)));
            let mut words = sources.text(f.span).split_whitespace();
            let is_section = words.next() == Some("0") && words.next().is_some_and(|w| w.eq_ignore_ascii_case("FILE"));
            if is_model || !is_section || out.iter().any(|(key, _)| *key == f.key) {
                continue;
            }
            let body = text.get(starts[k]..starts[k + 1]).unwrap_or("");
            out.push((f.key.clone(), body.to_string()));
        }
    }
    out
}

/// The translation by which the lowering moved an LDraw file to make the assembly's frame
/// (`assembly_T_file`, asmc axes, metres): a placement `P` of a part whose LDraw line places
/// it at `L` is `T(s)·L·T(−origin)`, so `s = P·origin − L`'s translation. `None` for an
/// assembly of an `.asm` file.
fn file_shift(
    model: &Model,
    sources: &SourceMap,
    id: AssemblyId,
    mirrored: bool,
    depth: usize,
) -> Option<Vector3<f64>> {
    if depth > crate::check::MAX_DEPTH {
        return None;
    }
    let c = axes();
    let mirror = if mirrored { mirror() } else { Matrix3::identity() };
    for instance in &model.assembly(id).instances {
        let Some(line) = type_one(sources, instance.span) else { continue };
        let origin = match instance.kind {
            InstanceKind::Part(t) => ldraw_origin(sources, model.part_type(t)),
            InstanceKind::Subassembly(sub) => {
                let sub_mirrored = line.matrix.determinant() < 0.0;
                let Some(s) = file_shift(model, sources, sub, sub_mirrored, depth + 1) else { continue };
                s
            }
        };
        let placed = instance.pose * nalgebra::Point3::from(origin);
        return Some(placed.coords - c * mirror * line.offset * LDU);
    }
    None
}

struct Writer<'a, 'd> {
    model: &'a Model,
    sources: &'a SourceMap,
    sections: &'a [Section<'d>],
    unnumbered: BTreeMap<String, usize>,
    out: String,
}

impl Writer<'_, '_> {
    fn section(&mut self, section: &Section, source: Option<&str>) {
        let assembly = self.model.assembly(section.built.assembly);
        let _ = writeln!(self.out, "0 FILE {}", section.name);
        let _ = writeln!(self.out, "0 {}", one_line(&section.title));
        let _ = writeln!(self.out, "0 Name: {}", section.name);
        match source {
            Some(source) => {
                let _ = writeln!(
                    self.out,
                    "0 // asmc: building instructions of {} from the plan asmc made and verified",
                    one_line(source)
                );
                self.out.push_str(
                    "0 // asmc: one step per action, in the robot's order; a subassembly is built in its own file and placed in the step where it joins\n",
                );
            }
            None => {
                let _ =
                    writeln!(self.out, "0 // asmc: subassembly `{}`, built here before it is placed", assembly.name);
            }
        }
        if section.mirrored {
            self.out.push_str(
                "0 // asmc: the lines that place it mirror it (x -> -x); its turnovers are shown mirrored too\n",
            );
        }
        let mut shown = Orientation::ZUp;
        for step in &section.built.steps {
            let indices: Vec<String> = step.indices.iter().map(usize::to_string).collect();
            let actions = if indices.len() == 1 {
                format!("action {}", indices[0])
            } else {
                format!("actions {}", indices.join(", "))
            };
            let end = match step.kind {
                StepKind::Place(k) => {
                    let instance = &assembly.instances[k];
                    let fallback = if step.action.fallback { ", fallback" } else { "" };
                    let _ = writeln!(
                        self.out,
                        "0 // asmc: {actions}: {} ({}), grasp {}{fallback}",
                        instance.name,
                        one_line(&step.action.part_type),
                        step.action.grasp
                    );
                    self.instance(section, instance);
                    match Orientation::from_name(&step.action.orientation) {
                        Some(way) if way != shown => {
                            shown = way;
                            rotstep(way, section.mirrored)
                        }
                        _ => "0 STEP".to_string(),
                    }
                }
                StepKind::Turn(way) => {
                    let _ = writeln!(self.out, "0 // asmc: {actions}: turn over at the station: {}", way.name());
                    shown = way;
                    rotstep(way, section.mirrored)
                }
                StepKind::TurnSub(k, way) => {
                    let _ = writeln!(
                        self.out,
                        "0 // asmc: {actions}: turn {} over at the station before it is placed: {}",
                        assembly.instances[k].name,
                        way.name()
                    );
                    "0 STEP".to_string()
                }
            };
            self.out.push_str(&end);
            self.out.push('\n');
        }
    }

    /// An instance's line: its own LDraw line, else one made from its pose.
    fn instance(&mut self, section: &Section, instance: &Instance) {
        let child = |id: AssemblyId| self.sections.iter().find(|s| s.built.assembly == id);
        if let Some(line) = type_one(self.sources, instance.span) {
            let renamed = match instance.kind {
                InstanceKind::Subassembly(sub) => child(sub).filter(|s| s.renamed),
                InstanceKind::Part(_) => None,
            };
            match renamed {
                Some(placed) => {
                    let _ = writeln!(self.out, "{}{}", &line.line[..line.target_at], placed.name);
                }
                None => {
                    self.out.push_str(line.line);
                    self.out.push('\n');
                }
            }
            return;
        }
        // `file_T_placed = T(−shift)·assembly_T_instance·T(origin)`
        let in_file = |origin: Vector3<f64>| {
            nalgebra::Translation3::from(-section.shift) * instance.pose * nalgebra::Translation3::from(origin)
        };
        match instance.kind {
            InstanceKind::Part(t) => {
                let part = self.model.part_type(t);
                match &part.ldraw {
                    Some(number) => {
                        let pose = in_file(ldraw_origin(self.sources, part));
                        let line = written_line(DEFAULT_COLOUR, &pose, &part_file(number));
                        self.out.push_str(&line);
                        self.out.push('\n');
                    }
                    None => {
                        *self.unnumbered.entry(part.name.clone()).or_insert(0) += 1;
                        let _ = writeln!(
                            self.out,
                            "0 // asmc: {} ({}) has no LDraw number: not drawn",
                            instance.name,
                            one_line(&part.name)
                        );
                    }
                }
            }
            InstanceKind::Subassembly(sub) => {
                let Some(placed) = child(sub) else { return };
                let pose = in_file(placed.shift);
                let line = written_line("16", &pose, &placed.name);
                self.out.push_str(&line);
                self.out.push('\n');
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Rx(x)·Ry(y)·Rz(z)` as LPub3D builds it from a ROTSTEP's angles (degrees).
    fn lpub_matrix([x, y, z]: [f64; 3]) -> Matrix3<f64> {
        let r = |axis: Vector3<f64>, degrees: f64| {
            *nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), degrees.to_radians()).matrix()
        };
        r(Vector3::x(), x) * r(Vector3::y(), y) * r(Vector3::z(), z)
    }

    #[test]
    fn each_orientation_is_one_quarter_or_half_turn_about_an_ldraw_axis() {
        // LDraw's −y is up and its z is asmc's y: upside down is a half turn about x, on
        // the side a quarter turn about z (asmc's y) or about x.
        let expected = [
            (Orientation::ZUp, "0 ROTSTEP END"),
            (Orientation::ZDown, "0 ROTSTEP 180 0 0 REL"),
            (Orientation::XUp, "0 ROTSTEP 0 0 -90 REL"),
            (Orientation::XDown, "0 ROTSTEP 0 0 90 REL"),
            (Orientation::YUp, "0 ROTSTEP 90 0 0 REL"),
            (Orientation::YDown, "0 ROTSTEP -90 0 0 REL"),
        ];
        for (orientation, line) in expected {
            assert_eq!(rotstep(orientation, false), line, "{}", orientation.name());
        }
    }

    #[test]
    fn the_rotation_turns_the_axis_that_is_up_to_ldraw_up() {
        let up_in_ldraw = -Vector3::y();
        let tilted = Orientation::with_up(&Vector3::new(0.3, -0.2, 0.93).normalize());
        assert!(matches!(tilted, Orientation::Tilted { .. }));
        for orientation in Orientation::ALL.into_iter().chain([tilted]) {
            let line = rotstep(orientation, false);
            let angles: Vec<f64> = line.split(' ').skip(2).take(3).filter_map(|w| w.parse().ok()).collect();
            let matrix =
                if angles.len() == 3 { lpub_matrix([angles[0], angles[1], angles[2]]) } else { Matrix3::identity() };
            // The assembly's up axis, in LDraw axes, is where LDraw's up is once turned.
            let up = axes().transpose() * orientation.up();
            assert!(
                (matrix * up - up_in_ldraw).norm() < 1e-4,
                "{}: {line} takes it to {}",
                orientation.name(),
                matrix * up
            );
            assert!((matrix - view_rotation(orientation, false)).norm() < 1e-4, "{}: {line}", orientation.name());
        }
    }

    #[test]
    fn a_mirrored_submodel_is_shown_turned_the_mirrored_way() {
        // The section is the file before its mirror (x → −x): +x up in the mirrored
        // assembly is −x up in the file.
        assert_eq!(rotstep(Orientation::XUp, true), rotstep(Orientation::XDown, false));
        assert_eq!(rotstep(Orientation::ZDown, true), rotstep(Orientation::ZDown, false));
    }

    #[test]
    fn angles_past_the_gimbal_lock_keep_the_rotation() {
        for angles in [[0.0, 90.0, 0.0], [30.0, -90.0, 0.0], [10.0, 20.0, 30.0], [180.0, 45.0, -120.0]] {
            let matrix = lpub_matrix(angles);
            let back = lpub_matrix(rotstep_angles(&matrix));
            assert!((back - matrix).norm() < 1e-4, "{angles:?} gives {:?}", rotstep_angles(&matrix));
        }
    }

    #[test]
    fn lines_are_split_into_numbers_and_the_file_they_place() {
        let mut sources = SourceMap::default();
        let text = "1 4 10 -24 0.5 0 0 1 0 1 0 -1 0 0 my sub model.ldr\n1 4 0 0 0 1 0 0\n";
        let file = sources.add("m.mpd".into(), text);
        let first = text.find('\n').expect("two lines");
        let line = type_one(&sources, Span::new(file, 0, first)).expect("a type-1 line");
        assert_eq!(line.target(), "my sub model.ldr");
        assert_eq!(line.offset, Vector3::new(10.0, -24.0, 0.5));
        assert!(line.matrix.determinant() > 0.0);
        assert!(type_one(&sources, Span::new(file, first + 1, text.len() - 1)).is_none(), "too few numbers");
        let asm = sources.add("m.asm".into(), text);
        assert!(type_one(&sources, Span::new(asm, 0, first)).is_none(), "not an LDraw file");
    }

    #[test]
    fn written_lines_are_in_ldu_with_minus_y_up() {
        // A brick 8 mm along x and one brick (9.6 mm) up, turned a quarter about z (up).
        let pose = Pose::from_parts(
            nalgebra::Translation3::new(0.008, 0.0, 0.0096),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        assert_eq!(written_line("71", &pose, "3001.dat"), "1 71 20 -24 0 0 0 -1 0 1 0 1 0 0 3001.dat");
        assert_eq!(part_file("3001"), "3001.dat");
        assert_eq!(part_file("sub.LDR"), "sub.LDR");
        assert_eq!(file_name("parts/pegs.asm::peg"), "parts_pegs.asm__peg.ldr");
    }
}
