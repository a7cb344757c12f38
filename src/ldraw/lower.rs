//! From LDraw files to assemblies: each model file (the main model and every submodel
//! it reaches) becomes an assembly with the file's steps; each type-1 line becomes a
//! part instance, or the placement of a subassembly. Poses are converted once into asmc's
//! frame: metres (1 LDU = 0.4 mm) and +z up (LDraw's −y).
//!
//! Each assembly's frame is the LDraw file's frame moved so that its lowest point is at
//! z = 0 (the surface it is built on) and its footprint is centred on the origin.

use std::collections::{HashMap, HashSet};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::library::{Extent, Library};
use super::read::{LdrawFile, Line, Reference};
use crate::diag::{Code, Diagnostic};
use crate::pose::Pose;
use crate::source::Span;

/// How deep submodels may nest: the limit `check` puts on subassemblies of any file
/// (`check::MAX_DEPTH`; a test keeps the two equal), applied here so that the lowering's
/// recursion stays shallow.
pub const MAX_SUBMODEL_DEPTH: usize = 128;

/// Metres per LDraw unit.
pub const LDU: f64 = 0.0004;

/// LDraw to asmc axes: x stays, LDraw's z becomes y, LDraw's −y (up) becomes z.
pub fn axes() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0)
}

/// A part type the model uses.
#[derive(Clone, Debug)]
pub enum PartDef {
    /// A part of `std::lego`, by name.
    Std { name: String },
    /// A box from the parts library, in the part's frame (LDraw's origin, +z up), metres.
    Box {
        name: String,
        number: String,
        min: Vector3<f64>,
        max: Vector3<f64>,
        /// The convex hull's vertices (metres, part frame), when hulls were asked for.
        hull: Option<Vec<Vector3<f64>>>,
        /// The body as boxes (metres, part frame), when solids were asked for and the part
        /// needs more than its bounding box.
        boxes: Option<Vec<Extent>>,
        /// Where it joins others: the kind's name in the language (`stud`, `socket`, ...),
        /// the mating point and the way the part moves to join (metres, part frame).
        connectors: Vec<PartConnector>,
        title: Option<String>,
        /// The first line that uses it, for diagnostics about the part type.
        span: Span,
    },
}

/// `joints` without repeats (a part's own connector line and the one of the primitive it
/// uses often say the same), in their order.
fn distinct(joints: impl Iterator<Item = PartConnector>) -> Vec<PartConnector> {
    let key = |j: &PartConnector| {
        let q = |v: f64| (v * 1e7).round() as i64;
        (j.kind, [q(j.origin.x), q(j.origin.y), q(j.origin.z)], [q(j.axis.x), q(j.axis.y), q(j.axis.z)])
    };
    let mut seen = std::collections::HashSet::new();
    joints.filter(|j| seen.insert(key(j))).collect()
}

/// The spacing of the joints along a male connector that slides (LDU): under twice the
/// 1 mm within which joints meet, so a hole anywhere along it meets one.
const SLIDE_STEP: f64 = 4.0;

/// The joints a library connector offers, in the part frame `to_part` maps LDU into
/// (turned +z up, mirrored for a mirrored variant): a male gives one at its closed end, its
/// base (a double-ended pin or axle two, at its middle, one each way); a female one at each
/// open end. Studs, pins and their holes are 6 LDU in radius; a square section is the
/// hollow of a brick's underside. Clips, hinges, balls, bars and Duplo are not modelled
/// yet: they give none, and contact holds such parts.
fn joints_of(connector: &super::connectors::Connector, to_part: &Matrix3<f64>) -> Vec<PartConnector> {
    use super::connectors::{Gender, Kind, Section, SectionShape};
    let Kind::Cylinder { sections, caps } = &connector.kind else { return Vec::new() };
    // A stud, pin or axle fills a section of a pin's radius, an axle's cross, or an
    // anti-stud's square; wider sections are a part's body (a round plate's rim, a half
    // pin's collar), narrower ones a bar's.
    let joins =
        |s: &Section| matches!(s.shape, SectionShape::Axle | SectionShape::Square) || (5.5..=6.5).contains(&s.radius);
    let run = |sections: &mut dyn Iterator<Item = &Section>| {
        let run: Vec<&Section> = sections.take_while(|s| joins(s)).collect();
        let length: f64 = run.iter().map(|s| s.length).sum();
        (run.len(), length, run.iter().any(|s| s.shape == SectionShape::Axle))
    };
    let (from_start, start_length, start_axle) = run(&mut sections.iter());
    let (from_end, end_length, end_axle) = run(&mut sections.iter().rev());
    let (closed_start, closed_end) = caps.closed(connector.gender);
    let axis = connector.axis();
    let (start, end) = (connector.start(), connector.end());
    let put = |kind: &'static str, origin: Vector3<f64>, way: Vector3<f64>| {
        let way = to_part * way;
        (way.norm() > 1e-9).then(|| PartConnector {
            kind,
            origin: to_part * origin * LDU,
            axis: way.normalize(),
            source: match connector.origin {
                super::connectors::Origin::Shadow => "shadow",
                super::connectors::Origin::Inferred => "inferred",
            },
        })
    };
    let male_kind = |axle: bool, length: f64| {
        if axle {
            "axle"
        } else if length > 8.0 {
            "pin"
        } else {
            "stud"
        }
    };
    let mut out = Vec::new();
    match connector.gender {
        // A pin or axle open at both ends and the same all along joins at its middle, both
        // ways (it goes halfway into each part).
        // One that the Shadow Library says slides (an axle through a hub) joins a hole
        // anywhere along it: at every half plate (joints meet within 1 mm), both ways.
        Gender::Male if from_start == sections.len() && !closed_start && !closed_end => {
            let length = connector.length();
            let kind = male_kind(start_axle, length);
            let stations = if connector.slide { (length / SLIDE_STEP).floor() as usize } else { 0 };
            let at: Vec<Vector3<f64>> = if stations >= 2 {
                let offset = (length - stations as f64 * SLIDE_STEP) / 2.0;
                (0..=stations).map(|k| start + axis * (offset + k as f64 * SLIDE_STEP)).collect()
            } else {
                vec![(start + end) / 2.0]
            };
            for point in at {
                out.extend(put(kind, point, axis));
                out.extend(put(kind, point, -axis));
            }
        }
        // Otherwise each open end that joins is a stud, pin or axle of its own, joining
        // where it leaves the rest (the part, or a collar).
        Gender::Male => {
            if !closed_start && from_start > 0 {
                out.extend(put(male_kind(start_axle, start_length), start + axis * start_length, -axis));
            }
            if !closed_end && from_end > 0 {
                out.extend(put(male_kind(end_axle, end_length), end - axis * end_length, axis));
            }
        }
        Gender::Female => {
            // A hole takes a stud, pin or axle through an open end where, past any wider
            // recess (a beam's counterbore), it narrows to a joining section, not a bar's.
            let opening = |sections: &mut dyn Iterator<Item = &Section>| {
                let mut past_recess = sections.skip_while(|s| s.shape == SectionShape::Round && s.radius > 6.5);
                past_recess.next().filter(|s| joins(s)).copied()
            };
            let square = sections.iter().any(|s| s.shape == SectionShape::Square);
            let kind = |axle: bool| {
                if axle {
                    "axle_hole"
                } else if !closed_start && !closed_end && !square {
                    "pin_hole"
                } else {
                    "socket"
                }
            };
            if let Some(section) = opening(&mut sections.iter()).filter(|_| !closed_start) {
                out.extend(put(kind(section.shape == SectionShape::Axle), start, -axis));
            }
            if let Some(section) = opening(&mut sections.iter().rev()).filter(|_| !closed_end) {
                out.extend(put(kind(section.shape == SectionShape::Axle), end, axis));
            }
        }
    }
    out
}

/// A connector of a library part, in the part frame (metres, +z up).
#[derive(Clone, Debug, PartialEq)]
pub struct PartConnector {
    /// Its kind's name in the language: `stud`, `socket`, `pin`, `pin_hole`, `axle`,
    /// `axle_hole`.
    pub kind: &'static str,
    pub origin: Vector3<f64>,
    /// Unit: the way the part moves to make the joint.
    pub axis: Vector3<f64>,
    /// Where it came from, as the language says it: `shadow` or `inferred`.
    pub source: &'static str,
}

impl PartDef {
    pub fn name(&self) -> &str {
        match self {
            PartDef::Std { name } | PartDef::Box { name, .. } => name,
        }
    }
}

#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Target {
    Part(usize),
    Assembly(usize),
}

#[derive(Clone, Debug)]
pub struct InstanceDef {
    pub name: String,
    pub target: Target,
    /// `assembly_T_instance`.
    pub pose: Pose,
    pub colour: String,
    /// The type-1 line.
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct AssemblyDef {
    pub name: String,
    /// The LDraw file name.
    pub file: String,
    /// The mirror image of the file (x → −x in its frame), for a mirrored reference.
    pub mirrored: bool,
    pub steps: Vec<Vec<InstanceDef>>,
    pub span: Span,
}

#[derive(Clone, Debug, Default)]
pub struct Lowered {
    pub parts: Vec<PartDef>,
    /// Submodels before the models that place them; the main model last.
    pub assemblies: Vec<AssemblyDef>,
}

impl Lowered {
    pub fn main(&self) -> Option<&AssemblyDef> {
        self.assemblies.last()
    }

    pub fn part_count(&self) -> usize {
        self.assemblies.iter().map(|a| a.steps.iter().map(Vec::len).sum::<usize>()).sum()
    }
}

/// Std part numbers: name, footprint (studs along x, y) and body height in metres,
/// read from `std::lego`'s own text so the two cannot disagree.
pub fn stdlib_parts() -> HashMap<String, (String, [f64; 2], f64)> {
    let text = crate::stdlib::read(&crate::stdlib::module_path("lego").expect("std::lego")).expect("embedded");
    let mut out = HashMap::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("part ") else { continue };
        let Some((name, rest)) = rest.split_once(':') else { continue };
        let Some(number) = rest.split("ldraw \"").nth(1).and_then(|r| r.split('"').next()) else { continue };
        let Some(args) = rest.split_once('(').and_then(|(_, r)| r.split_once(')')).map(|(a, _)| a) else { continue };
        let counts: Vec<f64> = args.split(',').take(2).filter_map(|a| a.trim().parse().ok()).collect();
        if counts.len() != 2 {
            continue;
        }
        let tile = rest.trim_start().starts_with("tile");
        let height = if tile || args.contains("plate") { 0.0032 } else { 0.0096 };
        out.insert(number.to_lowercase(), (name.trim().to_string(), [counts[0], counts[1]], height));
    }
    out
}

/// How far a placement's matrix may be from a rotation, or from the mirror image of one,
/// and still be taken for it: each column (an axis of the placed file) within this much of
/// length 1, and the cosine between any two columns within this much of 0. Real files round
/// their matrices to 2–4 decimals; the worst of the shared models has an axis 2 % long.
pub const ROTATION_TOLERANCE: f64 = 0.03;

/// The reflection a mirrored placement is split into: LDraw's x → −x in the placed file's
/// own frame (asmc's x → −x too). The bricks, plates and tiles of `std::lego` are the same
/// part under it.
fn mirror() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0))
}

/// What a placement's matrix is, once rounding is forgiven.
#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// A rotation.
    Rigid,
    /// The mirror image of a rotation: `matrix = rotation · mirror()`.
    Mirrored,
    /// Scaled or skewed beyond [`ROTATION_TOLERANCE`]; never empty.
    Distorted(Vec<Flaw>),
}

/// How a matrix that is not a rotation departs from one, in the placed file's axes.
#[derive(Clone, Debug, PartialEq)]
enum Flaw {
    /// Axis `axis` (0 = x) has this length.
    Scaled { axis: usize, length: f64 },
    /// Axes `axes` are this many degrees apart.
    Skewed { axes: (usize, usize), degrees: f64 },
}

/// A matrix that flattens what it places.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Singular {
    /// This axis (0 = x) has length 0.
    Axis(usize),
    /// The axes lie in one plane.
    Plane,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The numbers of a type-1 line (after the colour) that are axis `axis` of the placed file.
fn axis_numbers(axis: usize) -> String {
    format!("{}, {} and {}", axis + 4, axis + 7, axis + 10)
}

/// At most 3 decimals, trailing zeros dropped.
fn short(v: f64) -> String {
    let text = format!("{v:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl Flaw {
    fn describe(&self) -> String {
        match *self {
            Flaw::Scaled { axis, length } => {
                format!("its {} axis (numbers {}) has length {}", AXES[axis], axis_numbers(axis), short(length))
            }
            Flaw::Skewed { axes: (a, b), degrees } => {
                format!("its {} and {} axes are {:.1}° apart", AXES[a], AXES[b], degrees)
            }
        }
    }
}

impl Singular {
    fn describe(&self) -> String {
        match *self {
            Singular::Axis(axis) => {
                format!("its {} axis (numbers {}) has length 0", AXES[axis], axis_numbers(axis))
            }
            Singular::Plane => "its three axes lie in one plane".to_string(),
        }
    }
}

/// How a placement's matrix splits: `matrix ≈ rotation · shape`, where `rotation` is a
/// proper rotation and `shape` is the identity for a rigid placement, [`mirror`] for a
/// mirrored one, and carries the scale otherwise. Within [`ROTATION_TOLERANCE`] the matrix
/// is first made orthonormal (the rotation of its polar decomposition, `U·Vᵀ` of its SVD),
/// so a matrix rounded to a few decimals is the rotation it stands for.
struct Split {
    rotation: Matrix3<f64>,
    shape: Matrix3<f64>,
    kind: Kind,
}

fn split(matrix: &Matrix3<f64>) -> Result<Split, Singular> {
    let det = matrix.determinant();
    let scale = matrix.abs().max().max(1.0);
    let lengths: [f64; 3] = std::array::from_fn(|k| matrix.column(k).norm());
    if !det.is_finite() || det.abs() < 1e-9 * scale * scale * scale {
        let flat = (0..3).find(|&k| lengths[k] < 1e-9 * scale);
        return Err(flat.map_or(Singular::Plane, Singular::Axis));
    }
    let svd = matrix.svd(true, true);
    let (Some(mut u), Some(v_t)) = (svd.u, svd.v_t) else { return Err(Singular::Plane) };
    let mut flaws = Vec::new();
    for (axis, &length) in lengths.iter().enumerate() {
        if (length - 1.0).abs() > ROTATION_TOLERANCE {
            flaws.push(Flaw::Scaled { axis, length });
        }
    }
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let cosine = matrix.column(a).dot(&matrix.column(b)) / (lengths[a] * lengths[b]);
        if cosine.abs() > ROTATION_TOLERANCE {
            flaws.push(Flaw::Skewed { axes: (a, b), degrees: cosine.clamp(-1.0, 1.0).acos().to_degrees() });
        }
    }
    let orthonormal = u * v_t;
    if flaws.is_empty() {
        return Ok(if det > 0.0 {
            Split { rotation: orthonormal, shape: Matrix3::identity(), kind: Kind::Rigid }
        } else {
            Split { rotation: orthonormal * mirror(), shape: mirror(), kind: Kind::Mirrored }
        });
    }
    if orthonormal.determinant() < 0.0 {
        u.set_column(2, &(-u.column(2)));
    }
    let rotation = u * v_t;
    let shape = rotation.transpose() * matrix;
    Ok(Split { rotation, shape, kind: Kind::Distorted(flaws) })
}

/// E0904 for a submodel whose matrix scales or skews it beyond [`ROTATION_TOLERANCE`].
fn distorted_submodel(r: &Reference, flaws: &[Flaw]) -> Diagnostic {
    let scaled = flaws.iter().any(|f| matches!(f, Flaw::Scaled { .. }));
    let skewed = flaws.iter().any(|f| matches!(f, Flaw::Skewed { .. }));
    let how = match (scaled, skewed) {
        (true, true) => "scaled and skewed",
        (true, false) => "scaled",
        _ => "skewed",
    };
    let details: Vec<String> = flaws.iter().map(Flaw::describe).collect();
    Diagnostic::new(Code::LdrawBadMatrix, r.span, format!("submodel `{}` is {how}: {}", r.target, details.join(", ")))
        .label("not a rotation, nor a mirrored one")
        .help(format!(
            "a submodel is built as one rigid unit, so its matrix must be a rotation or the mirror image of one: \
         each axis of length 1 and the axes at right angles, within {} %; this reference is skipped",
            ROTATION_TOLERANCE * 100.0
        ))
}

fn isometry(rotation: &Matrix3<f64>, translation: Vector3<f64>) -> Pose {
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rotation));
    Isometry3::from_parts(Translation3::from(translation), rotation)
}

/// Lowers the files of one document (the main model first). Diagnostics point at its lines.
pub fn lower(files: &[LdrawFile], library: &mut Library, diagnostics: &mut Vec<Diagnostic>) -> Lowered {
    let mut lowering = Lowering {
        files,
        library,
        diagnostics,
        std: stdlib_parts(),
        models: HashMap::new(),
        part_index: HashMap::new(),
        missing: HashMap::new(),
        not_parts: HashMap::new(),
        out: Lowered::default(),
        assembly_of: HashMap::new(),
        names: HashSet::new(),
        reported: HashSet::new(),
    };
    for file in files.iter().filter(|f| f.is_part) {
        lowering.library.embed(file.clone());
    }
    for (i, file) in files.iter().enumerate() {
        if !file.is_part || i == 0 {
            lowering.models.entry(file.key.clone()).or_insert(i);
        }
    }
    if lowering.library.body() == crate::source::LdrawBody::Solid {
        // Every library part placed, but the standard bricks and plates (their bodies are
        // known): their solids made at once, in parallel, before lowering looks for them.
        let mut keys: Vec<&str> = Vec::new();
        for &model in lowering.models.values() {
            for line in &files[model].lines {
                if let super::read::Line::Ref(r) = line
                    && !lowering.models.contains_key(&r.key)
                    && !lowering.std.contains_key(r.key.strip_suffix(".dat").unwrap_or(&r.key))
                {
                    keys.push(&r.key);
                }
            }
        }
        lowering.library.make_solids(keys);
    }
    let mut stack = Vec::new();
    let main = lowering.model(0, false, &mut stack);
    lowering.report_missing();
    lowering.report_not_parts();
    if main.is_none() && !files.is_empty() {
        let span = files[0].span;
        lowering.diagnostics.push(
            Diagnostic::new(Code::LdrawEmpty, span, format!("`{}` places no parts", files[0].name))
                .label("the main model")
                .help("the first file of an LDraw document is the model; it needs type-1 lines that place parts"),
        );
    }
    lowering.out
}

/// What makes two lines of one file place the same thing in the same space: the file
/// and the placement, to 0.01 LDU and 0.001 in the matrix (files print 2 to 4 decimals).
#[derive(PartialEq, Eq, Hash)]
struct PlacementKey {
    key: String,
    numbers: [i64; 12],
}

impl PlacementKey {
    fn of(r: &Reference) -> PlacementKey {
        let mut numbers = [0; 12];
        for (n, v) in numbers.iter_mut().zip(r.offset.iter()) {
            *n = (v * 100.0).round() as i64;
        }
        for (n, v) in numbers[3..].iter_mut().zip(r.matrix.iter()) {
            *n = (v * 1000.0).round() as i64;
        }
        PlacementKey { key: r.key.clone(), numbers }
    }
}

/// W0907: a line that places what an earlier line of its file placed, in the same space.
/// Two parts cannot share it; editors make such lines when a part is pasted twice.
fn duplicate(r: &Reference, first: Span) -> Diagnostic {
    Diagnostic::new(Code::LdrawDuplicate, r.span, format!("`{}` is placed twice in the same place", r.target))
        .label("the second copy: left out of the build")
        .with_secondary(first, "the first copy")
        .help("two parts cannot fill the same space: the model is planned with one; delete this line to silence this")
}

/// A library file placed that is no part: its title, what it is, the lines placing it.
struct NotAPart {
    name: String,
    why: &'static str,
    lines: Vec<Span>,
}

/// A lowered model file: its assembly, its extent in the assembly frame, and how that
/// frame is moved from the file's own (converted) frame.
#[derive(Copy, Clone)]
struct LoweredFile {
    assembly: usize,
    extent: Extent,
    shift: Vector3<f64>,
}

struct Lowering<'a> {
    files: &'a [LdrawFile],
    library: &'a mut Library,
    diagnostics: &'a mut Vec<Diagnostic>,
    std: HashMap<String, (String, [f64; 2], f64)>,
    /// Model files by key.
    models: HashMap<String, usize>,
    /// Part types by (key, mirror/scale variant).
    part_index: HashMap<(String, [i64; 9]), usize>,
    /// Parts not found: key to the lines that use them.
    missing: HashMap<String, Vec<Span>>,
    /// Library files placed that are no parts (helpers, primitives): key to what the
    /// library says it is, and the lines that place it.
    not_parts: HashMap<String, NotAPart>,
    out: Lowered,
    /// Lowered files, by index and whether mirrored: their assembly and its extent (metres,
    /// in the assembly frame).
    assembly_of: HashMap<(usize, bool), Option<LoweredFile>>,
    names: HashSet<String>,
    /// Diagnostics given (and parts noted missing), by code and line: a file lowered both
    /// as itself and mirrored reads its lines twice, and says what is wrong with one once.
    reported: HashSet<(Code, Span)>,
}

impl Lowering<'_> {
    /// The assembly of model file `index` (or of its mirror image, x → −x in its frame) and
    /// its extent; `None` if it places nothing.
    fn model(&mut self, index: usize, mirrored: bool, stack: &mut Vec<usize>) -> Option<LoweredFile> {
        if let Some(done) = self.assembly_of.get(&(index, mirrored)) {
            return *done;
        }
        stack.push(index);
        let file = &self.files[index];
        let c = axes();
        // Instances in the converted LDraw frame (metres, +z up), before centring.
        let mut steps: Vec<Vec<InstanceDef>> = vec![Vec::new()];
        let mut extent = Extent::EMPTY;
        let mut counters: HashMap<String, usize> = HashMap::new();
        let mut placed_at: HashMap<PlacementKey, Span> = HashMap::new();
        for line in &file.lines {
            let r = match line {
                Line::Step => {
                    if !steps.last().is_some_and(Vec::is_empty) {
                        steps.push(Vec::new());
                    }
                    continue;
                }
                Line::Points(_) => continue,
                Line::Ref(r) => r,
            };
            if let Some(&first) = placed_at.get(&PlacementKey::of(r)) {
                self.report(duplicate(r, first));
                continue;
            }
            placed_at.insert(PlacementKey::of(r), r.span);
            // The mirror image of a file mirrors each of its placements, in its frame.
            let (matrix, offset) =
                if mirrored { (mirror() * r.matrix, mirror() * r.offset) } else { (r.matrix, r.offset) };
            let is_submodel = self.models.contains_key(&r.key);
            let split = match split(&matrix) {
                Ok(split) => split,
                Err(singular) => {
                    let (what, skipped) = if is_submodel {
                        (format!("submodel `{}`", r.target), "this reference is skipped")
                    } else {
                        (format!("`{}`", r.target), "this part is left out")
                    };
                    self.report(
                        Diagnostic::new(
                            Code::LdrawBadMatrix,
                            r.span,
                            format!("{what} is placed by a singular matrix: {}", singular.describe()),
                        )
                        .label("this matrix flattens it")
                        .help(format!("the 3x3 matrix (numbers 4 to 12) must be invertible; {skipped}")),
                    );
                    continue;
                }
            };
            let rotation = c * split.rotation * c.transpose();
            let translation = c * offset * LDU;
            let placed = if let Some(&child) = self.models.get(&r.key) {
                if stack.contains(&child) {
                    self.report(
                        Diagnostic::new(
                            Code::LdrawRecursive,
                            r.span,
                            format!("submodel `{}` contains itself", self.files[child].name),
                        )
                        .label("this reference closes the loop")
                        .with_secondary(self.files[child].span, "the submodel")
                        .help("a submodel cannot place itself, directly or through others; this reference is skipped"),
                    );
                    continue;
                }
                if stack.len() >= MAX_SUBMODEL_DEPTH {
                    self.report(
                        Diagnostic::new(
                            Code::RecursiveAssembly,
                            r.span,
                            format!("submodels nested more than {} deep", MAX_SUBMODEL_DEPTH),
                        )
                        .label("this reference goes one level too deep")
                        .help("flatten some levels of submodels; this reference is skipped"),
                    );
                    continue;
                }
                if let Kind::Distorted(flaws) = &split.kind {
                    self.report(distorted_submodel(r, flaws));
                    continue;
                }
                let Some(lowered) = self.model(child, split.kind == Kind::Mirrored, stack) else { continue };
                // The child's parts sit in its moved frame: undo that move first.
                let pose = isometry(&rotation, translation)
                    * Isometry3::from_parts(Translation3::from(-lowered.shift), UnitQuaternion::identity());
                let bounds =
                    lowered.extent.transformed(pose.rotation.to_rotation_matrix().matrix(), &pose.translation.vector);
                Some((Target::Assembly(lowered.assembly), pose, bounds))
            } else {
                self.part(r, &split).map(|(part, offset, local)| {
                    let bounds = local.transformed(&rotation, &translation);
                    (Target::Part(part), isometry(&rotation, translation) * offset, bounds)
                })
            };
            let Some((target, pose, bounds)) = placed else { continue };
            extent.add(&bounds);
            let base = match target {
                Target::Part(p) => self.out.parts[p].name().to_string(),
                Target::Assembly(a) => self.out.assemblies[a].name.clone(),
            };
            let n = counters.entry(base.clone()).or_insert(0);
            *n += 1;
            let name = format!("{base}_{n}");
            steps.last_mut().expect("a step").push(InstanceDef {
                name,
                target,
                pose,
                colour: r.colour.clone(),
                span: r.span,
            });
        }
        stack.pop();
        steps.retain(|s| !s.is_empty());
        if steps.is_empty() {
            self.assembly_of.insert((index, mirrored), None);
            return None;
        }
        let centre = (extent.min + extent.max) / 2.0;
        let shift = Isometry3::translation(-centre.x, -centre.y, -extent.min.z);
        for instance in steps.iter_mut().flatten() {
            instance.pose = shift * instance.pose;
        }
        let moved = Extent { min: extent.min + shift.translation.vector, max: extent.max + shift.translation.vector };
        let name = self.unique_name(&file.name, mirrored);
        self.out.assemblies.push(AssemblyDef { name, file: file.name.clone(), mirrored, steps, span: file.span });
        let done = Some(LoweredFile {
            assembly: self.out.assemblies.len() - 1,
            extent: moved,
            shift: shift.translation.vector,
        });
        self.assembly_of.insert((index, mirrored), done);
        done
    }

    /// The boxes of part `key`'s solid body mapped by `to_part` into metres, when the
    /// library makes solids and the part needs more than one box.
    fn solid_boxes(&mut self, key: &str, to_part: &Matrix3<f64>) -> Option<Vec<Extent>> {
        if self.library.body() != crate::source::LdrawBody::Solid {
            return None;
        }
        let boxes = self.library.solid(key)?;
        (boxes.len() > 1).then(|| {
            boxes
                .iter()
                .map(|b| {
                    let moved = b.transformed(to_part, &Vector3::zeros());
                    Extent { min: moved.min * LDU, max: moved.max * LDU }
                })
                .collect()
        })
    }

    /// Gives `diagnostic` unless one of its code was given for its line already.
    fn report(&mut self, diagnostic: Diagnostic) {
        if self.reported.insert((diagnostic.code, diagnostic.primary.span)) {
            self.diagnostics.push(diagnostic);
        }
    }

    /// The part type of a reference, with `part_T_lowered` (how the type's frame sits in
    /// the LDraw part frame, converted) and the type's bounds in that frame.
    fn part(&mut self, r: &Reference, split: &Split) -> Option<(usize, Pose, Extent)> {
        let number = r.key.strip_suffix(".dat").unwrap_or(&r.key).to_string();
        let shape = self.library.shape(&r.key);
        let moved = shape.as_ref().and_then(|s| s.moved_to.clone()).map(|m| m.to_lowercase());
        let std_entry = self.std.get(&number).or_else(|| moved.as_ref().and_then(|m| self.std.get(m))).cloned();
        // A std part is symmetric under `mirror()`: its mirror image is itself.
        if !matches!(split.kind, Kind::Distorted(_))
            && let Some((name, [nx, ny], height)) = std_entry
        {
            let key = (format!("std:{name}"), [0; 9]);
            let index = *self.part_index.entry(key).or_insert_with(|| {
                self.out.parts.push(PartDef::Std { name: name.clone() });
                self.out.parts.len() - 1
            });
            let half = Vector3::new(nx * 0.004 - 0.0001, ny * 0.004 - 0.0001, 0.0);
            let bounds =
                Extent { min: Vector3::new(-half.x, -half.y, -height), max: Vector3::new(half.x, half.y, 0.0) };
            return Some((index, Isometry3::translation(0.0, 0.0, -height), bounds));
        }
        let Some(shape) = shape else {
            self.note_missing(r);
            return None;
        };
        if let Some(why) = shape.not_a_part {
            let name = shape.title.as_deref().map_or(number.clone(), |t| t.trim_start_matches('~').to_string());
            self.not_parts
                .entry(r.key.clone())
                .or_insert_with(|| NotAPart { name, why, lines: Vec::new() })
                .lines
                .push(r.span);
            return None;
        }
        let c = axes();
        let mut body = shape.body;
        if body.is_empty() {
            body = shape.studs;
        }
        if body.is_empty() {
            self.note_missing(r);
            return None;
        }
        // The box in the converted part frame, with the mirror or scale applied.
        let local = body.transformed(&(c * split.shape), &Vector3::zeros());
        let local = Extent { min: local.min * LDU, max: local.max * LDU };
        let variant: [i64; 9] = if split.kind == Kind::Rigid {
            [0; 9]
        } else {
            std::array::from_fn(|k| (split.shape[(k / 3, k % 3)] * 1e6).round() as i64)
        };
        let number = moved.unwrap_or(number);
        let key = (number.clone(), variant);
        let index = match self.part_index.get(&key) {
            Some(&i) => i,
            None => {
                let mut name = format!("ldraw_{}", slug(&number));
                if split.kind != Kind::Rigid {
                    let k = self.part_index.keys().filter(|(n, v)| *n == number && *v != [0; 9]).count();
                    name = format!("{name}_mirrored{}", if k == 0 { String::new() } else { format!("_{}", k + 1) });
                }
                let boxes = self.solid_boxes(&r.key, &(c * split.shape));
                self.out.parts.push(PartDef::Box {
                    name,
                    number,
                    min: local.min,
                    max: local.max,
                    hull: Some(shape.hull.iter().map(|p| c * split.shape * p * LDU).collect::<Vec<_>>()).filter(
                        |points| {
                            crate::pose::spans_volume(
                                &points.iter().map(|p| nalgebra::Point3::from(*p)).collect::<Vec<_>>(),
                            )
                        },
                    ),
                    boxes,
                    connectors: self
                        .library
                        .connectors(&r.key)
                        .map(|found| distinct(found.connectors.iter().flat_map(|k| joints_of(k, &(c * split.shape)))))
                        .unwrap_or_default(),
                    title: shape.title.clone(),
                    span: r.span,
                });
                self.part_index.insert(key, self.out.parts.len() - 1);
                self.out.parts.len() - 1
            }
        };
        Some((index, Isometry3::identity(), local))
    }

    /// Notes that `r` names a part that is not found (once per line, though a file lowered
    /// as itself and mirrored reads the line twice).
    fn note_missing(&mut self, r: &Reference) {
        if self.reported.insert((Code::LdrawUnknownPart, r.span)) {
            self.missing.entry(r.key.clone()).or_default().push(r.span);
        }
    }

    /// One W0906 per library file placed that is no part, at its first line.
    fn report_not_parts(&mut self) {
        let mut not_parts: Vec<(String, NotAPart)> = self.not_parts.drain().collect();
        not_parts.sort_by_key(|(_, n)| n.lines[0].start);
        for (key, NotAPart { name, why, lines: spans }) in not_parts {
            let count = spans.len();
            let mut diag = Diagnostic::new(
                Code::LdrawNotAPart,
                spans[0],
                format!("`{key}` ({name}) is {why}, not a part: {} left out", crate::diag::count(count, "line")),
            )
            .label("left out of the build");
            for &other in spans.iter().skip(1).take(3) {
                diag = diag.with_secondary(other, "and here");
            }
            let more = if count > 4 {
                format!(" ({} not shown)", crate::diag::count(count - 4, "more line"))
            } else {
                String::new()
            };
            self.diagnostics.push(diag.help(format!(
                "nothing a robot places: the model is planned without it{more}; remove the lines to silence this"
            )));
        }
    }

    fn report_missing(&mut self) {
        let mut missing: Vec<(String, Vec<Span>)> = self.missing.drain().collect();
        missing.sort_by_key(|(_, spans)| spans[0].start);
        for (key, spans) in missing {
            let number = key.strip_suffix(".dat").unwrap_or(&key);
            let mut diag =
                Diagnostic::new(Code::LdrawUnknownPart, spans[0], format!("LDraw part `{number}` not found")).label(
                    match spans.len() {
                        1 => "used here".to_string(),
                        2 => "used here and on 1 more line".to_string(),
                        n => format!("used here and on {} more lines", n - 1),
                    },
                );
            for &other in spans.iter().skip(1).take(3) {
                diag = diag.with_secondary(other, format!("`{number}` again"));
            }
            let help = match self.library.root() {
                _ if !crate::ldraw::library::is_confined(&key) => format!(
                    "`{key}` would leave the parts library: a part is named by a path inside it, without `..`, a drive or a leading `/`; these lines are left out"
                ),
                Some(root) => format!(
                    "`{key}` is neither a submodel of this file, a part of std::lego, nor in the parts library at {}; these lines are left out",
                    root.display()
                ),
                None => format!(
                    "`{key}` is not a part of std::lego; give an LDraw parts library with `--ldraw-library DIR` or the LDRAWDIR environment variable"
                ),
            };
            self.diagnostics.push(diag.help(help));
        }
    }

    fn unique_name(&mut self, file: &str, mirrored: bool) -> String {
        let stem = file.rsplit(['/', '\\']).next().unwrap_or(file);
        let stem = stem.rsplit_once('.').map_or(stem, |(s, _)| s);
        let mut base = identifier(stem);
        if mirrored {
            base.push_str("_mirrored");
        }
        let mut name = base.clone();
        let mut k = 1;
        while !self.names.insert(name.clone()) {
            k += 1;
            name = format!("{base}_{k}");
        }
        name
    }
}

/// A name usable in `.asm`: lower-case letters, digits and `_`, not starting with a digit.
pub fn identifier(text: &str) -> String {
    let mut out = slug(text);
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'm');
    }
    if crate::syntax::is_reserved(&out) {
        out.push('_');
    }
    out
}

/// Lower-case letters, digits and single `_` between them.
fn slug(text: &str) -> String {
    let mut out = String::new();
    for ch in text.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('_') && !out.is_empty() {
            out.push('_');
        }
    }
    while out.ends_with('_') {
        out.pop();
    }
    if out.is_empty() {
        out.push_str("model");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The joints of one shadow line, as (kind, origin in LDU, axis) in the part frame.
    fn joints(line: &str) -> Vec<(&'static str, [i64; 3], [i64; 3])> {
        let connectors = crate::ldraw::connectors::declared(line);
        assert_eq!(connectors.len(), 1, "{line}");
        let to_part = axes();
        joints_of(&connectors[0], &to_part)
            .into_iter()
            .map(|j| {
                let o = j.origin / LDU;
                (
                    j.kind,
                    [o.x, o.y, o.z].map(|v| v.round() as i64),
                    [j.axis.x, j.axis.y, j.axis.z].map(|v| v.round() as i64),
                )
            })
            .collect()
    }

    #[test]
    fn each_open_end_of_a_cylinder_joins_by_its_own_section() {
        // A 1 x 1 round plate's top: its rim (wider than a stud) and the stud on it. One
        // stud, where it leaves the rim, pointing up; the rim's other end joins nothing.
        let stud = joints("0 !LDCAD SNAP_CYL [gender=M] [caps=none] [secs=R 10 3   R 6 4] [slide=true] [pos=0 3 0]");
        assert_eq!(stud, [("stud", [0, 0, 0], [0, 0, 1])]);
        // A round brick's bore: a stud fits from below; the top narrows to a bar's hole.
        let bore = joints("0 !LDCAD SNAP_CYL [gender=F] [caps=none] [secs=R 6 20   R 4 8] [pos=0 24 0]");
        assert_eq!(bore, [("pin_hole", [0, 0, -24], [0, 0, -1])]);
        // A beam's hole with a counterbore at each face takes a pin at both ends.
        let hole =
            joints("0 !LDCAD SNAP_CYL [gender=F] [caps=none] [secs=R 8 2   R 6 16   R 8 2] [center=true] [pos=0 0 0]");
        assert_eq!(hole, [("pin_hole", [0, 0, -10], [0, 0, -1]), ("pin_hole", [0, 0, 10], [0, 0, 1])]);
        // A half pin: a collar between a pin's end and a stud's, each joining at the collar.
        let half = joints("0 !LDCAD SNAP_CYL [gender=M] [caps=none] [secs=R 6 16   R 8 2   R 6 6] [pos=0 0 0]");
        assert_eq!(half, [("pin", [0, 0, 16], [0, 0, -1]), ("stud", [0, 0, 18], [0, 0, 1])]);
        // A pin the same all along joins at its middle, both ways.
        let pin = joints("0 !LDCAD SNAP_CYL [gender=M] [caps=none] [secs=R 6 40] [center=true] [pos=0 0 0]");
        assert_eq!(pin, [("pin", [0, 0, 0], [0, 0, 1]), ("pin", [0, 0, 0], [0, 0, -1])]);
    }

    #[test]
    fn submodels_nest_as_deep_as_subassemblies() {
        assert_eq!(MAX_SUBMODEL_DEPTH, crate::check::MAX_DEPTH);
    }
    use crate::ldraw::read;
    use crate::source::FileId;

    fn lower_text(text: &str) -> (Lowered, Vec<Diagnostic>) {
        let mut diagnostics = Vec::new();
        let files = read::read(FileId(0), "model.mpd", text, &mut diagnostics);
        let mut library = Library::new(None);
        let lowered = lower(&files, &mut library, &mut diagnostics);
        (lowered, diagnostics)
    }

    #[test]
    fn stdlib_table_matches_the_checked_stdlib() {
        let text = "use std::lego::*\n";
        let checked = crate::driver::check_text(&crate::source::FsWorld, std::path::Path::new("t.asm"), text.into());
        let table = stdlib_parts();
        assert!(table.len() >= 48, "{}", table.len());
        for part in &checked.model.part_types {
            let Some(number) = &part.ldraw else { continue };
            let (name, [nx, ny], height) = table.get(number).unwrap_or_else(|| panic!("{number} missing"));
            assert!(part.name.ends_with(&format!("::{name}")), "{number}: {name} vs {}", part.name);
            let extent = part.bounds.extent();
            assert!((extent.z - height).abs() < 1e-9, "{name}: height");
            assert!((extent.x - (nx * 0.008 - 0.0002)).abs() < 1e-9, "{name}: x");
            assert!((extent.y - (ny * 0.008 - 0.0002)).abs() < 1e-9, "{name}: y");
        }
    }

    #[test]
    fn stdlib_parts_agree_with_the_ldraw_library() {
        // Reads ../shared; skipped where it is absent (a user's own clone).
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/ldraw-parts");
        if !root.is_dir() {
            return;
        }
        let mut library = Library::new(Some(root));
        let mut compared = 0;
        for (number, (name, [nx, ny], height)) in stdlib_parts() {
            let Some(shape) = library.shape(&format!("{number}.dat")) else { continue };
            // LDraw draws parts without play: n studs are exactly n * 20 LDU.
            let size = (shape.body.max - shape.body.min) * LDU;
            assert!((size.x - nx * 0.008).abs() < 1e-9, "{name}: x {}", size.x);
            assert!((size.z - ny * 0.008).abs() < 1e-9, "{name}: y {}", size.z);
            assert!((size.y - height).abs() < 1e-9, "{name}: height {}", size.y);
            assert_eq!(shape.body.min.y, 0.0, "{name}: the top face is at y = 0");
            compared += 1;
        }
        assert!(compared >= 5, "only {compared} stdlib parts in the shared library");
    }

    #[test]
    fn poses_convert_ldu_and_up_axis() {
        // A 2x4 brick one brick up, turned a quarter turn about LDraw's vertical axis.
        let text = "1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 STEP\n1 4 20 -24 40 0 0 1 0 1 0 -1 0 0 3001.dat\n";
        let (lowered, diagnostics) = lower_text(text);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        let main = lowered.main().expect("main");
        assert_eq!(main.steps.len(), 2);
        let lower = &main.steps[0][0];
        let upper = &main.steps[1][0];
        // The frame puts the lowest point on z = 0: the first brick's base.
        assert!(lower.pose.translation.vector.z.abs() < 1e-12);
        let rise = upper.pose.translation.vector - lower.pose.translation.vector;
        assert!((rise.z - 24.0 * LDU).abs() < 1e-12, "{rise:?}");
        assert!((rise.x - 20.0 * LDU).abs() < 1e-12 && (rise.y - 40.0 * LDU).abs() < 1e-12, "{rise:?}");
        let yaw = upper.pose.rotation.euler_angles().2;
        assert!((yaw.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{yaw}");
    }

    #[test]
    fn mirrored_parts_get_their_own_type() {
        let text = "0 FILE main.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 wedge.dat\n1 4 40 0 0 -1 0 0 0 1 0 0 0 1 wedge.dat\n\
                    0 FILE wedge.dat\n0 !LDRAW_ORG Unofficial_Part\n3 16 0 0 0 30 0 0 0 8 0\n";
        let (lowered, diagnostics) = lower_text(text);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        let names: Vec<&str> = lowered.parts.iter().map(PartDef::name).collect();
        assert_eq!(names, ["ldraw_wedge", "ldraw_wedge_mirrored"]);
        let PartDef::Box { min, max, .. } = &lowered.parts[1] else { panic!("a box") };
        // Mirrored in x: in the assembly the wedge runs from its origin 30 LDU towards −x.
        let mirrored = &lowered.main().expect("main").steps[0][1];
        let placed = Extent { min: *min, max: *max }
            .transformed(mirrored.pose.rotation.to_rotation_matrix().matrix(), &mirrored.pose.translation.vector);
        let origin = mirrored.pose.translation.vector.x;
        assert!((placed.max.x - origin).abs() < 1e-12, "{placed:?}");
        assert!((placed.min.x - (origin - 30.0 * LDU)).abs() < 1e-12, "{placed:?}");
    }

    #[test]
    fn submodels_are_placed_once_per_reference() {
        let text = "0 FILE main.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 STEP\n\
                    1 16 0 -24 0 1 0 0 0 1 0 0 0 1 Tower.ldr\n1 16 80 -24 0 1 0 0 0 1 0 0 0 1 tower.LDR\n\
                    0 FILE tower.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3003.dat\n0 STEP\n1 4 0 -24 0 1 0 0 0 1 0 0 0 1 3003.dat\n";
        let (lowered, diagnostics) = lower_text(text);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        assert_eq!(lowered.assemblies.len(), 2, "one assembly per model file");
        let main = lowered.main().expect("main");
        let placements: Vec<&str> = main.steps[1].iter().map(|i| i.name.as_str()).collect();
        assert_eq!(placements, ["tower_1", "tower_2"]);
        assert!(main.steps[1].iter().all(|i| i.target == Target::Assembly(0)));
        assert_eq!(lowered.assemblies[0].steps.len(), 2);
        assert_eq!(lowered.part_count(), 5);
    }

    #[test]
    fn a_submodel_lands_where_its_reference_puts_it() {
        // The tower's own frame has its lowest brick's base at y = +24 (z = −9.6 mm): the
        // placement must undo the move that puts that base on z = 0.
        let text = "0 FILE main.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3958.dat\n0 STEP\n1 16 20 -24 0 1 0 0 0 1 0 0 0 1 tower.ldr\n\
                    0 FILE tower.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3003.dat\n1 4 0 -24 0 1 0 0 0 1 0 0 0 1 3003.dat\n";
        let (lowered, diagnostics) = lower_text(text);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        let tower = &lowered.main().expect("main").steps[1][0];
        let t = tower.pose.translation.vector;
        // On the plate's top (3.2 mm), 20 LDU to +x of its centre.
        assert!((t.z - 0.0032).abs() < 1e-12, "{t:?}");
        assert!((t.x - 20.0 * LDU).abs() < 1e-12 && t.y.abs() < 1e-12, "{t:?}");
        let checked = crate::driver::check_text(&crate::source::FsWorld, std::path::Path::new("t.mpd"), text.into());
        let mut checked = checked;
        assert!(crate::driver::select_root(&mut checked, None).is_none());
        assert!(
            crate::driver::plan(&crate::source::FsWorld, &mut checked, None).is_some(),
            "{:?}",
            checked.diagnostics
        );
    }

    fn matrix(numbers: [f64; 9]) -> Matrix3<f64> {
        Matrix3::from_row_slice(&numbers)
    }

    #[test]
    fn rounded_rotations_are_rotations() {
        // 45° about LDraw's y, rounded to 3 decimals: each axis 0.01 % short.
        let rounded = split(&matrix([0.707, 0.0, -0.707, 0.0, 1.0, 0.0, 0.707, 0.0, 0.707])).expect("invertible");
        assert_eq!(rounded.kind, Kind::Rigid);
        assert_eq!(rounded.shape, Matrix3::identity());
        assert!((rounded.rotation.transpose() * rounded.rotation - Matrix3::identity()).abs().max() < 1e-12);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let exact = matrix([h, 0.0, -h, 0.0, 1.0, 0.0, h, 0.0, h]);
        assert!((rounded.rotation - exact).abs().max() < 1e-12, "{}", rounded.rotation);
        // An axis 2 % long, and axes 1° off square, are still rotations; 4 % is not.
        let long = split(&matrix([1.0, 0.0, 0.0, 0.0, 1.02, 0.0, 0.0, 0.0, 1.0])).expect("invertible");
        assert_eq!(long.kind, Kind::Rigid);
        assert!((long.rotation - Matrix3::identity()).abs().max() < 1e-12, "{}", long.rotation);
        let (s, c) = 1f64.to_radians().sin_cos();
        let skew = split(&matrix([1.0, s, 0.0, 0.0, c, 0.0, 0.0, 0.0, 1.0])).expect("invertible");
        assert_eq!(skew.kind, Kind::Rigid);
        let longer = split(&matrix([1.0, 0.0, 0.0, 0.0, 1.04, 0.0, 0.0, 0.0, 1.0])).expect("invertible");
        let Kind::Distorted(flaws) = longer.kind else { panic!("{:?}", longer.kind) };
        assert_eq!(flaws.len(), 1);
        assert!(matches!(flaws[0], Flaw::Scaled { axis: 1, length } if (length - 1.04).abs() < 1e-12), "{flaws:?}");
        // The part keeps the scale in its shape.
        assert!(
            (longer.rotation * longer.shape - matrix([1.0, 0.0, 0.0, 0.0, 1.04, 0.0, 0.0, 0.0, 1.0])).abs().max()
                < 1e-12
        );
    }

    #[test]
    fn mirrors_split_into_a_rotation_and_the_x_mirror() {
        // A rounded mirror image of a 30° turn: x → −x after turning.
        let (s, c) = (0.5, 0.866);
        let m = matrix([-c, 0.0, s, 0.0, 1.0, 0.0, s, 0.0, c]);
        let mirrored = split(&m).expect("invertible");
        assert_eq!(mirrored.kind, Kind::Mirrored);
        assert_eq!(mirrored.shape, mirror());
        assert!((mirrored.rotation.determinant() - 1.0).abs() < 1e-12);
        assert!((mirrored.rotation * mirror() - m).abs().max() < 2e-4, "{}", mirrored.rotation * mirror());
        // Every mirrored matrix gets the same shape, so a part has one mirrored type.
        let other = split(&matrix([1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0])).expect("invertible");
        assert_eq!((other.kind, other.shape), (Kind::Mirrored, mirror()));
    }

    #[test]
    fn singular_and_skewed_matrices_say_what_is_wrong() {
        let flat = split(&matrix([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])).err();
        assert_eq!(flat, Some(Singular::Axis(1)));
        assert_eq!(flat.expect("singular").describe(), "its y axis (numbers 5, 8 and 11) has length 0");
        let plane = split(&matrix([1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0])).err();
        assert_eq!(plane, Some(Singular::Plane));
        assert_eq!(split(&matrix([f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])).err(), Some(Singular::Plane));
        let skewed = split(&matrix([1.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])).expect("invertible");
        let Kind::Distorted(flaws) = skewed.kind else { panic!("{:?}", skewed.kind) };
        assert_eq!(flaws.iter().map(Flaw::describe).collect::<Vec<_>>(), ["its x and y axes are 78.7° apart"]);
    }

    const WINGS: &str = "0 FILE main.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3028.dat\n0 STEP\n\
        1 16 -60 -24 0 1 0 0 0 1 0 0 0 1 wing.ldr\n0 STEP\n1 16 60 -24 0 -1 0 0 0 1 0 0 0 1 wing.ldr\n\
        0 FILE wing.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 STEP\n1 4 0 -8 -10 1 0 0 0 1 0 0 0 1 wedge.dat\n\
        0 STEP\n1 16 -30 -8 -10 1 0 0 0 1 0 0 0 1 flap.ldr\n1 16 30 -8 10 -1 0 0 0 1 0 0 0 1 flap.ldr\n\
        0 FILE flap.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3024.dat\n1 4 0 -8 0 -1 0 0 0 1 0 0 0 1 wedge.dat\n\
        0 FILE wedge.dat\n0 !LDRAW_ORG Unofficial_Part\n3 16 0 0 -10 40 0 -10 0 8 10\n3 16 0 0 10 40 8 10 0 8 -10\n";

    #[test]
    fn a_mirrored_submodel_is_its_own_assembly_of_mirrored_parts() {
        let (lowered, diagnostics) = lower_text(WINGS);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        let names: Vec<&str> = lowered.assemblies.iter().map(|a| a.name.as_str()).collect();
        // The mirror of the mirrored flap is the flap itself: no third flap.
        assert_eq!(names, ["flap", "flap_mirrored", "wing", "wing_mirrored", "main"]);
        let wing = &lowered.assemblies[2];
        let wing_mirrored = &lowered.assemblies[3];
        assert!(!wing.mirrored && wing_mirrored.mirrored && wing_mirrored.file == "wing.ldr");
        let targets = |a: &AssemblyDef| a.steps.iter().flatten().map(|i| i.target).collect::<Vec<_>>();
        assert_eq!(targets(wing)[2..], [Target::Assembly(0), Target::Assembly(1)]);
        assert_eq!(targets(wing_mirrored)[2..], [Target::Assembly(1), Target::Assembly(0)]);
        let part_names: Vec<&str> = lowered.parts.iter().map(PartDef::name).collect();
        assert_eq!(part_names, ["plate_6x12", "brick_2x4", "ldraw_wedge", "plate_1x1", "ldraw_wedge_mirrored"]);
        // Poses stay proper rotations: the mirror is in the parts' shapes.
        for instance in lowered.assemblies.iter().flat_map(|a| a.steps.iter().flatten()) {
            assert!((instance.pose.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-12);
        }
    }

    /// The box each action's part fills once built, in the root's frame, by action name.
    fn placed_boxes(text: &str) -> Vec<(String, Extent)> {
        let world = crate::source::FsWorld;
        let mut checked = crate::driver::check_text(&world, std::path::Path::new("wings.mpd"), text.into());
        assert!(crate::driver::select_root(&mut checked, None).is_none());
        let planned = crate::driver::plan(&world, &mut checked, None);
        let planned = planned.unwrap_or_else(|| panic!("{:?}", checked.diagnostics));
        let model = &checked.model;
        let doc = crate::emit::plan_doc::plan_doc(
            model,
            &planned.analyzed.geometry,
            &planned.sequence,
            &checked.program.sources,
            "wings",
        );
        let mut out = Vec::new();
        for action in &doc.actions {
            let mut assembly = model.assembly(model.root.expect("root"));
            let mut pose = Pose::identity();
            let mut part = None;
            for name in action.part.split('.') {
                let instance = assembly.instances.iter().find(|i| i.name == name).expect("an instance");
                pose *= instance.pose;
                match instance.kind {
                    crate::model::InstanceKind::Subassembly(id) => assembly = model.assembly(id),
                    crate::model::InstanceKind::Part(id) => part = Some(id),
                }
            }
            let Some(part) = part else { continue };
            let bounds = model.part_type(part).bounds;
            let local = Extent { min: bounds.min, max: bounds.max };
            out.push((
                action.part.clone(),
                local.transformed(pose.rotation.to_rotation_matrix().matrix(), &pose.translation.vector),
            ));
        }
        out
    }

    #[test]
    fn the_plan_builds_the_mirrored_wing_where_the_mirror_puts_it() {
        let boxes = placed_boxes(WINGS);
        let mirrored = |e: &Extent| Extent {
            min: Vector3::new(-e.max.x, e.min.y, e.min.z),
            max: Vector3::new(-e.min.x, e.max.y, e.max.z),
        };
        let left: Vec<&(String, Extent)> = boxes.iter().filter(|(n, _)| n.starts_with("wing_1.")).collect();
        let right: Vec<&(String, Extent)> = boxes.iter().filter(|(n, _)| n.starts_with("wing_mirrored_1.")).collect();
        // A brick, a wedge and two flaps of a plate and a wedge each.
        assert_eq!((left.len(), right.len()), (6, 6), "{boxes:?}");
        for (name, placed) in &left {
            let image = mirrored(placed);
            let twin =
                right.iter().find(|(_, e)| (e.min - image.min).norm() < 1e-9 && (e.max - image.max).norm() < 1e-9);
            assert!(twin.is_some(), "nothing of the right wing where {name}'s mirror image {image:?} is: {right:?}");
        }
        // The wedges are not their own mirror image, so this says the shapes are mirrored
        // too: the left wing's wedge runs 40 LDU towards +x from its origin, 24 mm left of
        // the centre, so it ends 8 mm left of it; the right one 8 mm right of it.
        let wedge = |prefix: &str| boxes.iter().find(|(n, _)| n.starts_with(prefix)).expect("a wedge").1;
        let (l, r) = (wedge("wing_1.ldraw_wedge"), wedge("wing_mirrored_1.ldraw_wedge_mirrored"));
        assert!((l.min.x + 0.024).abs() < 1e-6 && (l.max.x + 0.008).abs() < 1e-6, "{l:?}");
        assert!((r.min.x - 0.008).abs() < 1e-6 && (r.max.x - 0.024).abs() < 1e-6, "{r:?}");
    }

    #[test]
    fn a_line_read_twice_through_a_mirror_is_reported_once() {
        let text = "0 FILE main.ldr\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 sub.ldr\n1 16 100 0 0 -1 0 0 0 1 0 0 0 1 sub.ldr\n\
                    0 FILE sub.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n1 4 0 -24 0 1 0 0 0 0 0 0 0 1 3001.dat\n\
                    1 4 0 -24 0 1 0 0 0 1 0 0 0 1 nowhere.dat\n";
        let (lowered, diagnostics) = lower_text(text);
        let codes: Vec<Code> = diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::LdrawBadMatrix, Code::LdrawUnknownPart], "{diagnostics:?}");
        assert_eq!(diagnostics[1].primary.message, "used here");
        assert_eq!(lowered.assemblies.len(), 3);
    }
}
