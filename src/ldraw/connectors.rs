//! Connectors of LDraw parts: where a part's studs, anti-studs, pin and axle holes, pins,
//! axles, clips, hinge fingers and ball joints are, in the part's own LDraw frame (LDU,
//! −y up, as [`super::library`] measures bodies), for the stages that join parts.
//!
//! Sources, in order:
//!
//! 1. **The LDCad shadow library** (`--ldraw-shadow DIR` or `LDRAW_SHADOW`; the folder
//!    holding its `parts/` and `p/`, laid out as the parts library). LDCad appends each
//!    shadow file to the official file of the same name, so a file's connectors are those
//!    of every sub-file it references (type-1 lines, recursively, moved by each line's
//!    matrix), then its own `0 !LDCAD SNAP_*` lines in order: `SNAP_CYL`, `SNAP_CLP`,
//!    `SNAP_FGR`, `SNAP_GEN` and `SNAP_SPH` add connectors (a `grid` makes one per
//!    position); `SNAP_INCL [ref=FILE]` adds the connectors of that file's shadow lines
//!    (its own `SNAP_INCL`s followed, not the official file's sub-files) moved by its
//!    `pos`, `ori` and `grid`; `SNAP_CLEAR` drops those gathered so far (all, or those
//!    of one `id`). The studs of a brick come from its `stud.dat` references, whose shadow
//!    file holds one male `SNAP_CYL`; its anti-studs from the shadow file of its subpart.
//!    Meta syntax: LDCad's "tech/meta" page (melkert.net/LDCad/tech/meta).
//! 2. **Inferred**, where a file and its sub-files reach no shadow data: a stud primitive
//!    is a male stud, `stud3a` a male underside pin, a `peghole` end a pin hole and
//!    `axl2hole` an axle hole; the inferred connectors of a file's sub-files give way when
//!    the file has shadow data of its own (its author saw only what the shadow library
//!    gives). A part that no shadow file of a part or subpart describes, and that ends
//!    with no socket facing down, gets sockets on its underside: at the four stud
//!    positions diagonal to each tube (`stud4*`, `stud16`, `stud18a`; the tube's own hole
//!    in a part too small for those) or beside each thin pin (`stud3*`) where a socket
//!    fits inside the body's footprint, else one under each top stud (a plate or brick
//!    without tubes).
//!
//! The consumer's entry point is [`Library::connectors`]: a [`PartConnectors`] with each
//! [`Connector`]'s [`Kind`] (a [`Kind::Cylinder`] has its [`Section`]s and [`Caps`]),
//! [`Gender`], position and orientation. Positions and axes are in the part's LDraw frame;
//! a model's placement matrix moves them as it moves the part's points.
//!
//! Every connector says which source it came from ([`Origin`]) and which file defined it
//! ([`Connector::source`]). Bad input never panics: a malformed meta line is skipped and
//! listed ([`PartConnectors::skipped`]); nesting stops at [`MAX_DEPTH`] and a file at
//! [`MAX_CONNECTORS`]; a `SNAP_INCL` reference is confined to the shadow library like a
//! part reference to the parts library ([`super::library::is_confined`]). Each shadow file
//! is read once; each file's connectors are computed once (per [`Library`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::{Matrix3, Vector3};

use super::library::{self, Extent, Library};

/// How deep sub-files and shadow includes may nest together (as the shape code's).
pub const MAX_DEPTH: usize = library::MAX_DEPTH;
/// The most connectors one file may have (a 48 x 48 baseplate has 2,304 studs); more
/// are dropped and the result says it was truncated.
pub const MAX_CONNECTORS: usize = 20_000;
/// The most positions one `grid` may expand into.
pub const MAX_GRID: usize = 4_096;
/// The most sections (`secs`) or finger widths (`seq`) one meta line may give.
pub const MAX_SECTIONS: usize = 64;

/// Male connectors go into female ones: a stud into an anti-stud, a pin into a pin hole.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Gender {
    Male,
    Female,
}

/// The cross-section of one stretch of a cylindrical connector (`secs` in LDCad).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum SectionShape {
    /// `R`: round (studs, pins, pin holes).
    Round,
    /// `A`: a Technic axle's cross.
    Axle,
    /// `S`: square, as the hollow under a 1 x 1 brick or between a 2 x 2 brick's walls.
    Square,
    /// `_L`: round, with a radius that flexes towards the previous section's (a pin's
    /// friction ridge).
    FlexPrevious,
    /// `L_`: round, with a radius that flexes towards the next section's.
    FlexNext,
}

/// One stretch of a cylindrical connector, in LDU.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Section {
    pub shape: SectionShape,
    pub radius: f64,
    pub length: f64,
}

/// Which ends of a cylindrical connector are closed (`caps` in LDCad): something can slide
/// in or out only through an open end. The start is where the first section begins, the
/// end where the last one ends ([`Connector::start`], [`Connector::end`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Caps {
    /// Both ends open (a pin hole through a beam, an axle).
    None,
    /// One end closed, the part's side: a male is closed at its start (where it leaves the
    /// part), a female at its end (the bottom of the hole). LDCad's default.
    One,
    /// Both ends closed.
    Two,
    /// Closed at the start only.
    A,
    /// Closed at the end only.
    B,
}

impl Caps {
    /// Whether the start and the end of a connector of `gender` are closed.
    pub fn closed(self, gender: Gender) -> (bool, bool) {
        match self {
            Caps::None => (false, false),
            Caps::One => (gender == Gender::Male, gender == Gender::Female),
            Caps::Two => (true, true),
            Caps::A => (true, false),
            Caps::B => (false, true),
        }
    }
}

/// What kind of connector it is, with its size in LDU.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// `SNAP_CYL`: studs, anti-studs, pins, pin and axle holes, axles, bars. The sections
    /// follow each other from [`Connector::start`] along [`Connector::axis`].
    Cylinder { sections: Vec<Section>, caps: Caps },
    /// `SNAP_CLP`: a clip that holds a bar of `radius`, `length` long along the axis.
    Clip { radius: f64, length: f64 },
    /// `SNAP_FGR`: hinge fingers of these widths along the axis, alternating in gender
    /// from the connector's [`Connector::gender`] (LDCad's `genderOfs`); `radius` if given.
    Finger { radius: Option<f64>, widths: Vec<f64> },
    /// `SNAP_GEN`: a generic connector matched by its bounding shape, as LDCad writes it
    /// (`sph 8`, `box 10 4 10`, `cyl 6 20`, `cube 10`).
    Generic { bounding: String },
    /// `SNAP_SPH`: a ball or its socket.
    Sphere { radius: f64 },
}

/// Where a connector came from.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Origin {
    /// A meta line of the LDCad shadow library.
    Shadow,
    /// Guessed from the primitives the part uses (see the module's documentation).
    Inferred,
}

/// How a cylinder's sections follow a reference that stretches it (`scale` in LDCad):
/// `axle.dat` is one LDU long and stretched to the axle's length, a `stud3` tube to the
/// brick's height. Positions always follow the reference.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Scaling {
    /// `none` (the default): sections keep their size.
    None,
    /// `YOnly`: lengths stretch along the axis.
    Length,
    /// `ROnly`: radii stretch across it.
    Radius,
    /// `YandR`: both.
    Both,
}

/// One connector, in the frame of the part it was asked for (LDU).
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub kind: Kind,
    pub gender: Gender,
    /// Where the connector is (`pos`): where its sections start, or their middle when
    /// [`Connector::center`] is set.
    pub position: Vector3<f64>,
    /// The connector's frame (`ori`, times every placement on the way): a rotation whose
    /// columns are the connector's x, y and z axes in the part frame. As in LDCad the
    /// cylinder's axis is its local y, and "at rest" connectors point along −y: the
    /// sections run from the start along `−orientation.column(1)` ([`Connector::axis`]).
    /// Under a mirroring placement the y and x axes follow the placement and z is turned
    /// to keep the frame right-handed.
    pub orientation: Matrix3<f64>,
    /// `center`: the sections are centred on `position` (a pin hole through a beam).
    pub center: bool,
    /// `slide`: another connector may sit anywhere along this one (an axle in a hole),
    /// not only at the end.
    pub slide: bool,
    /// `id`: a name `SNAP_CLEAR` can drop by (`studC`, `axleHole`, `aStud`, ...).
    pub id: Option<Rc<str>>,
    /// `group`: only connectors of the same group match (`hgBrA`, `techBallJnt`, ...).
    pub group: Option<Rc<str>>,
    pub scaling: Scaling,
    pub origin: Origin,
    /// The library file whose line defined it: `stud.dat`, `s/3001s01.dat`.
    pub source: Rc<str>,
}

impl Connector {
    /// The unit vector the sections run along, from [`Connector::start`] (for a stud on
    /// top of a brick: up, −y).
    pub fn axis(&self) -> Vector3<f64> {
        -self.orientation.column(1).into_owned()
    }

    /// The length along the axis: the sections of a cylinder, a clip's length, the
    /// fingers' widths; 0 for the others.
    pub fn length(&self) -> f64 {
        match &self.kind {
            Kind::Cylinder { sections, .. } => sections.iter().map(|s| s.length).sum(),
            Kind::Clip { length, .. } => *length,
            Kind::Finger { widths, .. } => widths.iter().sum(),
            Kind::Generic { .. } | Kind::Sphere { .. } => 0.0,
        }
    }

    /// Where the first section begins.
    pub fn start(&self) -> Vector3<f64> {
        if self.center { self.position - self.axis() * (self.length() / 2.0) } else { self.position }
    }

    /// Where the last section ends.
    pub fn end(&self) -> Vector3<f64> {
        self.start() + self.axis() * self.length()
    }

    /// This connector seen from a frame that places its part by `matrix` and `offset` (a
    /// type-1 line's): the position follows them, the orientation turns with them, and the
    /// sections stretch only as [`Connector::scaling`] says (so change units apart from
    /// this). `None` when the placement flattens the axis.
    pub fn placed(&self, matrix: &Matrix3<f64>, offset: &Vector3<f64>) -> Option<Connector> {
        let (orientation, along, across) = frame(&(matrix * self.orientation))?;
        let mut out = self.clone();
        out.position = matrix * self.position + offset;
        out.orientation = orientation;
        if let Kind::Cylinder { sections, .. } = &mut out.kind {
            for section in sections {
                if matches!(self.scaling, Scaling::Length | Scaling::Both) {
                    section.length *= along;
                }
                if matches!(self.scaling, Scaling::Radius | Scaling::Both) {
                    section.radius *= across;
                }
            }
        }
        Some(out)
    }
}

/// A meta line of a shadow file that was skipped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SkippedLine {
    /// The shadow file (its key: `parts/s/...` is `s/...`).
    pub file: Rc<str>,
    /// 1-based.
    pub line: usize,
    pub reason: String,
}

/// The connectors of one part.
#[derive(Clone, Debug, Default)]
pub struct PartConnectors {
    pub connectors: Vec<Connector>,
    /// How many of them came from the shadow library.
    pub from_shadow: usize,
    /// How many were inferred from primitives.
    pub inferred: usize,
    /// The malformed or unknown meta lines of the shadow files this part reached, once each.
    pub skipped: Vec<Rc<SkippedLine>>,
    /// Some connectors were dropped at [`MAX_CONNECTORS`] or [`MAX_GRID`].
    pub truncated: bool,
}

/// An orthonormal right-handed frame with its y axis along `m`'s y column and its x axis
/// as near `m`'s x column as may be, with how much `m` stretches along y (the column's
/// length) and across it (the mean of the other two); `None` if the y column vanishes.
fn frame(m: &Matrix3<f64>) -> Option<(Matrix3<f64>, f64, f64)> {
    let (x0, y0, z0) = (m.column(0).into_owned(), m.column(1).into_owned(), m.column(2).into_owned());
    let along = y0.norm();
    if !along.is_finite() || along < 1e-9 {
        return None;
    }
    let y = y0 / along;
    let mut x = x0 - y * y.dot(&x0);
    if x.norm() < 1e-9 {
        x = y.cross(&z0);
    }
    if x.norm() < 1e-9 {
        let other = if y.x.abs() < 0.9 { Vector3::x() } else { Vector3::z() };
        x = other - y * y.dot(&other);
    }
    let x = x.normalize();
    let z = x.cross(&y);
    let across = (x0.norm() + z0.norm()) / 2.0;
    Some((Matrix3::from_columns(&[x, y, z]), along, across))
}

// ---------------------------------------------------------------------------------------
// Shadow files

/// A placement of a connector or include in its file's frame: a rotation and a position.
type Placement = (Matrix3<f64>, Vector3<f64>);

/// One meta line of a shadow file that does something.
#[derive(Clone, Debug)]
enum Meta {
    /// Connectors, one per grid position, in the file's frame.
    Add(Vec<Connector>),
    /// `SNAP_INCL`: the shadow data of `key`, at each placement.
    Include { key: String, id: Option<Rc<str>>, placements: Vec<Placement>, line: usize },
    /// `SNAP_CLEAR`: all, or those of one id (compared without regard to case).
    Clear { id: Option<String> },
}

#[derive(Debug, Default)]
struct ShadowFile {
    metas: Vec<Meta>,
    skipped: Vec<Rc<SkippedLine>>,
    truncated: bool,
    /// It is in the shadow library's `parts/` (a part or subpart), not `p/` (a primitive).
    for_part: bool,
}

/// The `[key=value]` parameters of a meta line, keys in lower case.
fn parameters(mut rest: &str) -> Result<HashMap<String, String>, String> {
    let mut out = HashMap::new();
    loop {
        rest = rest.trim_start();
        if rest.is_empty() {
            return Ok(out);
        }
        let Some(body) = rest.strip_prefix('[') else {
            let word = rest.split_whitespace().next().unwrap_or(rest);
            return Err(format!("`{word}` is not a `[name=value]` parameter"));
        };
        let end = body.find(']').ok_or("a `[` without its `]`")?;
        let inner = &body[..end];
        let (name, value) = inner.split_once('=').ok_or_else(|| format!("`[{inner}]` has no `=`"))?;
        out.insert(name.trim().to_ascii_lowercase(), value.trim().to_string());
        rest = &body[end + 1..];
    }
}

fn numbers(value: &str, what: &str, count: usize) -> Result<Vec<f64>, String> {
    let parsed: Vec<f64> = value
        .split_whitespace()
        .map(|w| w.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("`{what}` needs numbers, not `{value}`"))?;
    if parsed.len() != count {
        return Err(format!("`{what}` needs {}, found {}", crate::diag::count(count, "number"), parsed.len()));
    }
    Ok(parsed)
}

fn length(value: &str, what: &str) -> Result<f64, String> {
    let v = numbers(value, what, 1)?[0];
    if v < 0.0 {
        return Err(format!("`{what}` cannot be negative"));
    }
    Ok(v)
}

fn flag(value: &str, what: &str) -> Result<bool, String> {
    match value.to_ascii_lowercase().as_str() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!("`{what}` is `true` or `false`, not `{value}`")),
    }
}

fn gender(value: &str) -> Result<Gender, String> {
    match value.to_ascii_uppercase().as_str() {
        "M" => Ok(Gender::Male),
        "F" => Ok(Gender::Female),
        _ => Err(format!("a gender is `M` or `F`, not `{value}`")),
    }
}

fn caps(value: &str) -> Result<Caps, String> {
    match value.to_ascii_lowercase().as_str() {
        "none" => Ok(Caps::None),
        "one" => Ok(Caps::One),
        "two" => Ok(Caps::Two),
        "a" => Ok(Caps::A),
        "b" => Ok(Caps::B),
        _ => Err(format!("`caps` is `none`, `one`, `two`, `A` or `B`, not `{value}`")),
    }
}

fn scaling(value: &str) -> Result<Scaling, String> {
    match value.to_ascii_lowercase().as_str() {
        "none" => Ok(Scaling::None),
        "yonly" => Ok(Scaling::Length),
        "ronly" => Ok(Scaling::Radius),
        "yandr" => Ok(Scaling::Both),
        _ => Err(format!("`scale` is `none`, `YOnly`, `ROnly` or `YandR`, not `{value}`")),
    }
}

/// `secs`: triples of shape, radius and length (`R 8 2  R 6 16  R 8 2`).
fn sections(value: &str) -> Result<Vec<Section>, String> {
    let words: Vec<&str> = value.split_whitespace().collect();
    if words.is_empty() || !words.len().is_multiple_of(3) {
        return Err(format!("`secs` needs triples of shape, radius and length, not `{value}`"));
    }
    if words.len() / 3 > MAX_SECTIONS {
        return Err(format!("`secs` has more than {MAX_SECTIONS} sections"));
    }
    words
        .chunks(3)
        .map(|triple| {
            let shape = match triple[0].to_ascii_uppercase().as_str() {
                "R" => SectionShape::Round,
                "A" => SectionShape::Axle,
                "S" => SectionShape::Square,
                "_L" => SectionShape::FlexPrevious,
                "L_" => SectionShape::FlexNext,
                other => return Err(format!("`{other}` is not a section shape (R, A, S, _L, L_)")),
            };
            Ok(Section { shape, radius: length(triple[1], "secs")?, length: length(triple[2], "secs")? })
        })
        .collect()
}

/// `grid`: the offsets, in the connector's own frame, of the copies it makes. Two forms:
/// `[C] nx [C] nz sx sz` (a grid in the x–z plane) and `[C] nx [C] ny [C] nz sx sy sz`
/// (in space). Along an axis, `n` copies `s` apart start at 0 and go towards +; with `C`
/// they are centred on 0 (from −(n−1)·s/2). `C 4 C 2 20 20` is the 4 x 2 stud grid of a
/// 2 x 4 brick around its centre; `1 C 2 0 20` two copies at z = ±10.
fn grid(value: &str) -> Result<Vec<Vector3<f64>>, String> {
    let bad = || format!("`grid` is `[C] nx [C] nz sx sz` or `[C] nx [C] ny [C] nz sx sy sz`, not `{value}`");
    let words: Vec<&str> = value.split_whitespace().collect();
    let numeric = words.iter().filter(|w| !w.eq_ignore_ascii_case("C")).count();
    let axes = match numeric {
        4 => 2,
        6 => 3,
        _ => return Err(bad()),
    };
    let mut counts = Vec::new();
    let mut rest = words.as_slice();
    for _ in 0..axes {
        let centred = rest.first().is_some_and(|w| w.eq_ignore_ascii_case("C"));
        if centred {
            rest = &rest[1..];
        }
        let (count, tail) = rest.split_first().ok_or_else(bad)?;
        let count: usize = count.parse().ok().filter(|&n| n >= 1).ok_or_else(bad)?;
        counts.push((count, centred));
        rest = tail;
    }
    if rest.len() != axes || rest.iter().any(|w| w.eq_ignore_ascii_case("C")) {
        return Err(bad());
    }
    let spacing = numbers(&rest.join(" "), "grid", axes)?;
    let total = counts.iter().try_fold(1usize, |acc, (n, _)| acc.checked_mul(*n)).unwrap_or(usize::MAX);
    if total > MAX_GRID {
        return Err(format!("`grid` makes more than {MAX_GRID} copies"));
    }
    let along = |axis: usize| -> Vec<f64> {
        let (n, centred) = counts[axis];
        let first = if centred { -((n - 1) as f64) * spacing[axis] / 2.0 } else { 0.0 };
        (0..n).map(|i| first + i as f64 * spacing[axis]).collect()
    };
    let (xs, ys, zs) = if axes == 2 { (along(0), vec![0.0], along(1)) } else { (along(0), along(1), along(2)) };
    let mut out = Vec::with_capacity(total);
    for &x in &xs {
        for &y in &ys {
            for &z in &zs {
                out.push(Vector3::new(x, y, z));
            }
        }
    }
    Ok(out)
}

/// `pos`, `ori` (a rotation, row by row as in a type-1 line) and `grid`: the placements
/// of a connector or include in its file's frame.
fn placements(params: &HashMap<String, String>) -> Result<Vec<Placement>, String> {
    let position = match params.get("pos") {
        Some(v) => Vector3::from_column_slice(&numbers(v, "pos", 3)?),
        None => Vector3::zeros(),
    };
    let orientation = match params.get("ori") {
        Some(v) => {
            let m = Matrix3::from_row_slice(&numbers(v, "ori", 9)?);
            if m.determinant().abs() < 1e-6 {
                return Err("`ori` is singular".to_string());
            }
            frame(&m).map(|(f, _, _)| f).ok_or("`ori` is singular")?
        }
        None => Matrix3::identity(),
    };
    let offsets = match params.get("grid") {
        Some(v) => grid(v)?,
        None => vec![Vector3::zeros()],
    };
    Ok(offsets.into_iter().map(|o| (orientation, position + orientation * o)).collect())
}

fn text(params: &HashMap<String, String>, name: &str) -> Option<Rc<str>> {
    params.get(name).filter(|v| !v.is_empty()).map(|v| Rc::from(v.as_str()))
}

fn required<'a>(params: &'a HashMap<String, String>, name: &str) -> Result<&'a str, String> {
    params.get(name).map(String::as_str).ok_or_else(|| format!("`{name}` is missing"))
}

/// One `0 !LDCAD SNAP_...` line of shadow file `file`.
fn meta(command: &str, rest: &str, file: &Rc<str>, line: usize) -> Result<Meta, String> {
    let params = parameters(rest)?;
    let (kind, default_gender) = match command {
        "SNAP_CLEAR" => return Ok(Meta::Clear { id: params.get("id").map(|v| v.to_ascii_lowercase()) }),
        "SNAP_INCL" => {
            let key = super::read::key_of(required(&params, "ref")?);
            if !library::is_confined(&key) {
                return Err(format!("`ref={key}` would leave the shadow library"));
            }
            return Ok(Meta::Include { key, id: text(&params, "id"), placements: placements(&params)?, line });
        }
        "SNAP_CYL" => {
            let caps = params.get("caps").map_or(Ok(Caps::One), |v| caps(v))?;
            (Kind::Cylinder { sections: sections(required(&params, "secs")?)?, caps }, Gender::Male)
        }
        "SNAP_CLP" => (
            Kind::Clip {
                radius: length(required(&params, "radius")?, "radius")?,
                length: length(required(&params, "length")?, "length")?,
            },
            Gender::Female,
        ),
        "SNAP_FGR" => {
            let widths: Vec<f64> =
                required(&params, "seq")?.split_whitespace().map(|w| length(w, "seq")).collect::<Result<_, _>>()?;
            if widths.is_empty() || widths.len() > MAX_SECTIONS {
                return Err(format!("`seq` needs 1 to {MAX_SECTIONS} widths"));
            }
            let radius = params.get("radius").map(|v| length(v, "radius")).transpose()?;
            let first = params.get("genderofs").map_or(Ok(Gender::Male), |v| gender(v))?;
            (Kind::Finger { radius, widths }, first)
        }
        "SNAP_GEN" => (Kind::Generic { bounding: required(&params, "bounding")?.to_string() }, Gender::Male),
        "SNAP_SPH" => (Kind::Sphere { radius: length(required(&params, "radius")?, "radius")? }, Gender::Male),
        other => return Err(format!("`{other}` is not a snap meta asmc knows")),
    };
    let gender = match params.get("gender") {
        Some(v) if command != "SNAP_FGR" => gender(v)?,
        _ => default_gender,
    };
    let base = Connector {
        kind,
        gender,
        position: Vector3::zeros(),
        orientation: Matrix3::identity(),
        center: params.get("center").map_or(Ok(false), |v| flag(v, "center"))?,
        slide: params.get("slide").map_or(Ok(false), |v| flag(v, "slide"))?,
        id: text(&params, "id"),
        group: text(&params, "group"),
        scaling: params.get("scale").map_or(Ok(Scaling::None), |v| scaling(v))?,
        origin: Origin::Shadow,
        source: file.clone(),
    };
    let connectors = placements(&params)?
        .into_iter()
        .map(|(orientation, position)| Connector { orientation, position, ..base.clone() })
        .collect();
    Ok(Meta::Add(connectors))
}

/// The meta lines of shadow file `file`: those that do something, and those skipped.
/// Comments (`0 //!LDCAD ...` is one), headers and non-snap metas (`MIRROR_INFO`,
/// `HINTS`) are neither.
/// The connectors a shadow file's `SNAP_CYL` (and other adding) lines declare, in order,
/// for tests elsewhere in the module tree.
#[cfg(test)]
pub(super) fn declared(text: &str) -> Vec<Connector> {
    parse_shadow(&Rc::from("test.dat"), text)
        .metas
        .into_iter()
        .flat_map(|m| match m {
            Meta::Add(connectors) => connectors,
            _ => Vec::new(),
        })
        .collect()
}

fn parse_shadow(file: &Rc<str>, text: &str) -> ShadowFile {
    let mut out = ShadowFile::default();
    let mut count = 0usize;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim_start_matches('\u{feff}').trim();
        let mut words = line.split_whitespace();
        if words.next() != Some("0") || !words.next().is_some_and(|w| w.eq_ignore_ascii_case("!LDCAD")) {
            continue;
        }
        let Some(command) = words.next() else { continue };
        let command = command.to_ascii_uppercase();
        if !command.starts_with("SNAP_") {
            continue;
        }
        if count >= MAX_CONNECTORS && !matches!(command.as_str(), "SNAP_INCL" | "SNAP_CLEAR") {
            out.truncated = true;
            continue;
        }
        let rest = after_words(line, 3);
        match meta(&command, rest, file, n + 1) {
            Ok(Meta::Add(connectors)) => {
                let room = MAX_CONNECTORS.saturating_sub(count);
                out.truncated |= connectors.len() > room;
                let kept: Vec<Connector> = connectors.into_iter().take(room).collect();
                count += kept.len();
                out.metas.push(Meta::Add(kept));
            }
            Ok(other) => out.metas.push(other),
            Err(reason) => out.skipped.push(Rc::new(SkippedLine { file: file.clone(), line: n + 1, reason })),
        }
    }
    out
}

/// The text after the first `n` words.
fn after_words(line: &str, n: usize) -> &str {
    let mut rest = line;
    for _ in 0..n {
        rest = rest.trim_start();
        rest = &rest[rest.find(char::is_whitespace).unwrap_or(rest.len())..];
    }
    rest
}

// ---------------------------------------------------------------------------------------
// Inference

/// An underside tube or pin, a fact of geometry kept whatever the shadow data says: where
/// a part has no female connector at all, its sockets are found beside these.
#[derive(Clone, Debug)]
struct Tube {
    /// The open end's centre, and the frame as a connector's: the axis (−y) runs from the
    /// open end into the part.
    position: Vector3<f64>,
    orientation: Matrix3<f64>,
    length: f64,
    /// The four sockets are diagonal to a round tube (between four studs) and beside a
    /// thin pin (between two, in a row).
    diagonal: bool,
    source: Rc<str>,
}

impl Tube {
    fn placed(&self, matrix: &Matrix3<f64>, offset: &Vector3<f64>) -> Option<Tube> {
        let (orientation, along, _) = frame(&(matrix * self.orientation))?;
        Some(Tube {
            position: matrix * self.position + offset,
            orientation,
            length: self.length * along,
            diagonal: self.diagonal,
            source: self.source.clone(),
        })
    }
}

/// The name of a library key without its folder (`48/stud.dat` is `stud.dat`).
fn file_name(key: &str) -> &str {
    key.rsplit('/').next().unwrap_or(key)
}

/// The underside tube or pin primitive `key` is, if any. These primitives span
/// y = −4 … 0 with the open end at −4 (parts flip and stretch them to the body's height).
fn tube_of(key: &str) -> Option<Tube> {
    let diagonal = match file_name(key) {
        "stud4.dat" | "stud4a.dat" | "stud4f1s.dat" | "stud4f2n.dat" | "stud4f2s.dat" | "stud4f2w.dat"
        | "stud4f4s.dat" | "stud4h.dat" | "stud4o.dat" | "stud4s.dat" | "stud4s2.dat" | "stud16.dat"
        | "stud18a.dat" => true,
        "stud3.dat" | "stud3a.dat" => false,
        _ => return None,
    };
    Some(Tube {
        position: Vector3::new(0.0, -4.0, 0.0),
        orientation: flipped(),
        length: 4.0,
        diagonal,
        source: Rc::from(key),
    })
}

/// The frame of a connector pointing along +y (LDCad's "Pos Y": `1 0 0 0 -1 0 0 0 -1`).
fn flipped() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0)
}

fn cylinder(
    gender: Gender,
    sections: Vec<Section>,
    caps: Caps,
    position: Vector3<f64>,
    orientation: Matrix3<f64>,
    source: &Rc<str>,
) -> Connector {
    Connector {
        kind: Kind::Cylinder { sections, caps },
        gender,
        position,
        orientation,
        center: false,
        slide: false,
        id: None,
        group: None,
        scaling: Scaling::None,
        origin: Origin::Inferred,
        source: source.clone(),
    }
}

fn round(radius: f64, length: f64) -> Vec<Section> {
    vec![Section { shape: SectionShape::Round, radius, length }]
}

/// The connectors of a primitive that has no shadow data, by its name, in its own frame.
fn inferred_from_primitive(key: &str) -> Vec<Connector> {
    let source: Rc<str> = Rc::from(key);
    let name = file_name(key);
    let at = |x, y, z| Vector3::new(x, y, z);
    if library::is_top_stud(name) && !name.starts_with("stug") {
        // A stud: 12 across, 4 up from y = 0.
        return vec![cylinder(
            Gender::Male,
            round(6.0, 4.0),
            Caps::One,
            at(0.0, 0.0, 0.0),
            Matrix3::identity(),
            &source,
        )];
    }
    match name {
        // The thin pin under 1 x n bricks, as stud3.dat's shadow file has it.
        "stud3a.dat" => {
            let mut pin =
                cylinder(Gender::Male, round(4.0, 4.0), Caps::One, at(0.0, 0.0, 0.0), Matrix3::identity(), &source);
            pin.scaling = Scaling::Length;
            vec![pin]
        }
        // The end of a pin hole: its 2 LDU from y = 2 to 0, open both ways.
        "peghole.dat" | "peghole2.dat" | "peghole3.dat" | "peghole4.dat" => {
            let mut hole =
                cylinder(Gender::Female, round(6.0, 2.0), Caps::None, at(0.0, 2.0, 0.0), Matrix3::identity(), &source);
            hole.slide = true;
            hole.scaling = Scaling::Length;
            vec![hole]
        }
        // An axle hole one LDU long (stretched by the part), as axlehole.dat's shadow has it.
        "axl2hole.dat" => {
            let sections = vec![Section { shape: SectionShape::Axle, radius: 6.0, length: 1.0 }];
            let mut hole =
                cylinder(Gender::Female, sections, Caps::None, at(0.0, 1.0, 0.0), Matrix3::identity(), &source);
            hole.slide = true;
            hole.scaling = Scaling::Length;
            vec![hole]
        }
        _ => Vec::new(),
    }
}

/// Sockets for a part that has no female connector: beside its tubes and pins where they
/// fit inside the body's footprint, else under its top studs.
fn underside(tubes: &[Tube], connectors: &[Connector], body: &Extent) -> Vec<Connector> {
    const STUD: f64 = 6.0;
    const PITCH: f64 = 10.0;
    let fits = |p: &Vector3<f64>, orientation: &Matrix3<f64>| {
        // The socket's circle, across its axis, inside the body's box (with a little play).
        [0, 2].iter().all(|&c| {
            let across = orientation.column(c).into_owned();
            [STUD, -STUD].iter().all(|&r| {
                let q = p + across * r;
                (0..3).all(|k| q[k] >= body.min[k] - 0.01 && q[k] <= body.max[k] + 0.01)
            })
        })
    };
    let mut out = Vec::new();
    if body.is_empty() {
        return out;
    }
    for tube in tubes {
        let (x, z) = (tube.orientation.column(0).into_owned(), tube.orientation.column(2).into_owned());
        let around: Vec<Vector3<f64>> = if tube.diagonal {
            [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
                .iter()
                .map(|(a, b)| (x * *a + z * *b) * PITCH)
                .collect()
        } else {
            [x, -x, z, -z].iter().map(|d| d * PITCH).collect()
        };
        let beside: Vec<Vector3<f64>> =
            around.iter().map(|d| tube.position + d).filter(|p| fits(p, &tube.orientation)).collect();
        let chosen = if beside.is_empty() && tube.diagonal && fits(&tube.position, &tube.orientation) {
            vec![tube.position]
        } else {
            beside
        };
        for p in chosen {
            out.push(cylinder(Gender::Female, round(STUD, tube.length), Caps::One, p, tube.orientation, &tube.source));
        }
    }
    if out.is_empty() {
        let height = body.max.y - body.min.y;
        if height >= 8.0 - 1e-6 {
            for stud in connectors {
                let up = stud.axis().y < -0.999;
                let on_top = (stud.start().y - body.min.y).abs() < 0.5;
                if stud.gender == Gender::Male && matches!(stud.kind, Kind::Cylinder { .. }) && up && on_top {
                    let p = Vector3::new(stud.position.x, body.max.y, stud.position.z);
                    if fits(&p, &Matrix3::identity()) {
                        out.push(cylinder(
                            Gender::Female,
                            round(STUD, height - 4.0),
                            Caps::One,
                            p,
                            Matrix3::identity(),
                            &stud.source,
                        ));
                    }
                }
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// Gathering

/// What a file contributes to the files that reference it.
#[derive(Debug, Default)]
struct Gathered {
    connectors: Vec<Connector>,
    tubes: Vec<Tube>,
    skipped: Vec<Rc<SkippedLine>>,
    truncated: bool,
    /// The file or one of its sub-files is a part or subpart with shadow data of its own:
    /// someone described it, so asmc adds no underside sockets of its own.
    curated: bool,
}

impl Gathered {
    fn push(&mut self, connector: Connector) {
        if self.connectors.len() < MAX_CONNECTORS {
            self.connectors.push(connector);
        } else {
            self.truncated = true;
        }
    }

    fn note_skipped(&mut self, lines: &[Rc<SkippedLine>]) {
        for line in lines {
            if !self.skipped.iter().any(|s| s.file == line.file && s.line == line.line) {
                self.skipped.push(line.clone());
            }
        }
    }

    /// `child`'s connectors, tubes and notes, placed by `matrix` and `offset`.
    fn absorb(&mut self, child: &Gathered, matrix: &Matrix3<f64>, offset: &Vector3<f64>) {
        self.add_placed(&child.connectors, matrix, offset, None);
        for t in &child.tubes {
            if self.tubes.len() < MAX_CONNECTORS
                && let Some(placed) = t.placed(matrix, offset)
            {
                self.tubes.push(placed);
            }
        }
        self.note_skipped(&child.skipped);
        self.truncated |= child.truncated;
        self.curated |= child.curated;
    }

    /// `connectors` placed by `matrix` and `offset` (renamed `id` if given), until full.
    fn add_placed(
        &mut self,
        connectors: &[Connector],
        matrix: &Matrix3<f64>,
        offset: &Vector3<f64>,
        id: Option<&Rc<str>>,
    ) {
        for c in connectors {
            if self.connectors.len() >= MAX_CONNECTORS {
                self.truncated = true;
                return;
            }
            if let Some(mut placed) = c.placed(matrix, offset) {
                if let Some(id) = id {
                    placed.id = Some(id.clone());
                }
                self.connectors.push(placed);
            }
        }
    }

    /// Drops connectors equal to an earlier one (a part that includes a subpart's shadow
    /// data and also references the subpart gets it twice), keeping the order.
    fn dedupe(&mut self) {
        let mut seen = std::collections::HashSet::new();
        self.connectors.retain(|c| seen.insert(identity(c)));
    }
}

/// A connector's numbers (to 1e-4 LDU), names and kind: equal connectors have equal keys.
type Identity = (Vec<i64>, Option<Rc<str>>, Option<Rc<str>>, String);

fn identity(c: &Connector) -> Identity {
    let q = |v: f64| (v * 1e4).round() as i64;
    // A round cylinder is the same turned about its axis (a stud drawn in four turned
    // quarters, and a grid of studs over them).
    let round = match &c.kind {
        Kind::Cylinder { sections, .. } => {
            sections.iter().all(|s| s.shape != SectionShape::Axle && s.shape != SectionShape::Square)
        }
        _ => false,
    };
    let frame: Vec<f64> =
        if round { c.axis().iter().copied().collect() } else { c.orientation.iter().copied().collect() };
    let mut numbers: Vec<i64> = c.position.iter().chain(frame.iter()).map(|&v| q(v)).collect();
    numbers.extend([c.gender as i64, c.center as i64, c.slide as i64, c.origin as i64]);
    let kind = match &c.kind {
        Kind::Cylinder { sections, caps } => {
            numbers.push(*caps as i64);
            for s in sections {
                numbers.extend([s.shape as i64, q(s.radius), q(s.length)]);
            }
            "cyl".to_string()
        }
        Kind::Clip { radius, length } => {
            numbers.extend([q(*radius), q(*length)]);
            "clp".to_string()
        }
        Kind::Finger { radius, widths } => {
            numbers.push(radius.map_or(-1, q));
            numbers.extend(widths.iter().map(|w| q(*w)));
            "fgr".to_string()
        }
        Kind::Generic { bounding } => format!("gen {bounding}"),
        Kind::Sphere { radius } => {
            numbers.push(q(*radius));
            "sph".to_string()
        }
    };
    (numbers, c.id.clone(), c.group.clone(), kind)
}

/// What [`Library`] keeps of connectors between calls.
#[derive(Default)]
pub(super) struct Cache {
    /// Per shadow folder (relative, lower case): file names in lower case to paths.
    listings: HashMap<String, HashMap<String, PathBuf>>,
    shadow_files: HashMap<String, Option<Rc<ShadowFile>>>,
    /// The shadow data of a file alone, as `SNAP_INCL` takes it.
    included: HashMap<String, Option<Rc<Gathered>>>,
    files: HashMap<String, Option<Rc<Gathered>>>,
    parts: HashMap<String, Option<Rc<PartConnectors>>>,
    /// How many shadow files were read from disk (each at most once).
    shadow_reads: usize,
}

impl Cache {
    pub(super) fn shadow_reads(&self) -> usize {
        self.shadow_reads
    }

    pub(super) fn part(&mut self, library: &mut Library, key: &str) -> Option<Rc<PartConnectors>> {
        if let Some(known) = self.parts.get(key) {
            return known.clone();
        }
        let found = self.file(library, key, &mut Vec::new()).map(|gathered| {
            let mut connectors = gathered.connectors.clone();
            // Sockets facing down (their axis up, −y), as under a brick or plate.
            let has_sockets = connectors.iter().any(|c| c.gender == Gender::Female && c.axis().y < -0.9);
            if !gathered.curated && !has_sockets {
                let body = library.shape(key).map_or(Extent::EMPTY, |s| s.body);
                let mut sockets =
                    Gathered { connectors: underside(&gathered.tubes, &connectors, &body), ..Default::default() };
                sockets.dedupe();
                connectors.extend(sockets.connectors);
            }
            let from_shadow = connectors.iter().filter(|c| c.origin == Origin::Shadow).count();
            Rc::new(PartConnectors {
                inferred: connectors.len() - from_shadow,
                from_shadow,
                connectors,
                skipped: gathered.skipped.clone(),
                truncated: gathered.truncated,
            })
        });
        self.parts.insert(key.to_string(), found.clone());
        found
    }

    /// The shadow file for `key`, read once (`parts/3004.dat`, as packed MPD files write
    /// it, is `3004.dat`).
    fn shadow_file(&mut self, root: Option<&Path>, key: &str) -> Option<Rc<ShadowFile>> {
        let key = key.strip_prefix("parts/").or_else(|| key.strip_prefix("p/")).unwrap_or(key);
        if let Some(known) = self.shadow_files.get(key) {
            return known.clone();
        }
        let parsed = root.and_then(|root| library::locate(root, &mut self.listings, key)).and_then(|path| {
            self.shadow_reads += 1;
            let bytes = crate::source::read_regular(&path, library::MAX_PART_BYTES).ok()?;
            let mut parsed = parse_shadow(&Rc::from(key), &String::from_utf8_lossy(&bytes));
            parsed.for_part = root.and_then(|root| path.strip_prefix(root).ok()).is_some_and(|relative| {
                relative.components().next().is_some_and(|top| top.as_os_str().eq_ignore_ascii_case("parts"))
            });
            Some(Rc::new(parsed))
        });
        self.shadow_files.insert(key.to_string(), parsed.clone());
        parsed
    }

    /// File `key`'s connectors: its sub-files', then its shadow lines (see the module's
    /// documentation). `None` if neither library has the file, it includes itself, or it
    /// is nested too deep.
    fn file(&mut self, library: &mut Library, key: &str, stack: &mut Vec<String>) -> Option<Rc<Gathered>> {
        if let Some(known) = self.files.get(key) {
            return known.clone();
        }
        if stack.iter().any(|k| k == key) || stack.len() >= MAX_DEPTH {
            return None;
        }
        let references = library.library_references(key);
        let shadow = self.shadow_file(library.shadow_root(), key);
        if references.is_none() && shadow.is_none() {
            self.files.insert(key.to_string(), None);
            return None;
        }
        stack.push(key.to_string());
        let mut out = Gathered::default();
        for r in references.iter().flat_map(|r| r.iter()) {
            if let Some(child) = self.file(library, &r.key, stack) {
                out.absorb(&child, &r.matrix, &r.offset);
            }
        }
        out.tubes.extend(tube_of(key));
        match shadow {
            Some(shadow) if !shadow.metas.is_empty() => {
                // The shadow file's author saw what the file inherits from the shadow
                // library, not what asmc would guess.
                out.connectors.retain(|c| c.origin == Origin::Shadow);
                out.curated |= shadow.for_part;
                self.apply(library, key, &shadow, &mut out, stack);
            }
            shadow => {
                if let Some(shadow) = shadow {
                    out.note_skipped(&shadow.skipped);
                }
                for c in inferred_from_primitive(key) {
                    out.push(c);
                }
            }
        }
        stack.pop();
        out.dedupe();
        let out = Rc::new(out);
        self.files.insert(key.to_string(), Some(out.clone()));
        Some(out)
    }

    /// The connectors of `key`'s shadow lines alone, for `SNAP_INCL`.
    fn included(&mut self, library: &mut Library, key: &str, stack: &mut Vec<String>) -> Option<Rc<Gathered>> {
        if let Some(known) = self.included.get(key) {
            return known.clone();
        }
        let marker = format!("SNAP_INCL {key}");
        if stack.contains(&marker) || stack.len() >= MAX_DEPTH {
            return None;
        }
        let shadow = self.shadow_file(library.shadow_root(), key);
        let found = shadow.map(|shadow| {
            stack.push(marker);
            let mut out = Gathered::default();
            self.apply(library, key, &shadow, &mut out, stack);
            stack.pop();
            out.dedupe();
            Rc::new(out)
        });
        self.included.insert(key.to_string(), found.clone());
        found
    }

    /// Runs shadow file `key`'s meta lines on what `out` gathered so far.
    fn apply(
        &mut self,
        library: &mut Library,
        key: &str,
        shadow: &ShadowFile,
        out: &mut Gathered,
        stack: &mut Vec<String>,
    ) {
        out.note_skipped(&shadow.skipped);
        out.truncated |= shadow.truncated;
        for meta in &shadow.metas {
            match meta {
                Meta::Add(connectors) => connectors.iter().for_each(|c| out.push(c.clone())),
                Meta::Include { key: included, id, placements, line } => {
                    let Some(data) = self.included(library, included, stack) else {
                        let reason =
                            format!("`SNAP_INCL` names `{included}`, which has no shadow file or includes itself");
                        out.note_skipped(&[Rc::new(SkippedLine { file: Rc::from(key), line: *line, reason })]);
                        continue;
                    };
                    for (matrix, offset) in placements {
                        out.add_placed(&data.connectors, matrix, offset, id.as_ref());
                    }
                    out.note_skipped(&data.skipped);
                    out.truncated |= data.truncated;
                }
                Meta::Clear { id: None } => out.connectors.clear(),
                Meta::Clear { id: Some(id) } => {
                    out.connectors.retain(|c| !c.id.as_deref().is_some_and(|i| i.eq_ignore_ascii_case(id)))
                }
            }
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    fn shared(folder: &str) -> Option<PathBuf> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data").join(folder);
        if dir.is_dir() {
            Some(dir)
        } else {
            eprintln!("skipped: ../shared/data/{folder} is absent");
            None
        }
    }

    /// The parts library and the shadow library of ../shared.
    fn shared_libraries() -> Option<Library> {
        Some(Library::new(Some(shared("ldraw-parts")?)).with_shadow(Some(shared("ldraw-shadow")?)))
    }

    /// A parts library and a shadow library made of these files (`parts/x.dat`, `p/y.dat`).
    fn synthetic(parts: &[(&str, &str)], shadow: &[(&str, &str)]) -> (tempfile::TempDir, Library) {
        let dir = tempfile::tempdir().unwrap();
        for (root, files) in [("lib", parts), ("shadow", shadow)] {
            for top in ["parts", "p"] {
                std::fs::create_dir_all(dir.path().join(root).join(top)).unwrap();
            }
            for (path, text) in files {
                let path = dir.path().join(root).join(path);
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                std::fs::write(path, text).unwrap();
            }
        }
        let library = Library::new(Some(dir.path().join("lib"))).with_shadow(Some(dir.path().join("shadow")));
        (dir, library)
    }

    fn near(a: &Vector3<f64>, b: [f64; 3]) -> bool {
        (a - Vector3::from(b)).amax() < 1e-9
    }

    /// Positions of the connectors of one gender, sorted, rounded to 1e-6.
    fn positions(found: &PartConnectors, gender: Gender) -> Vec<[i64; 3]> {
        let mut out: Vec<[i64; 3]> = found
            .connectors
            .iter()
            .filter(|c| c.gender == gender)
            .map(|c| std::array::from_fn(|k| (c.position[k] * 1e6).round() as i64))
            .collect();
        out.sort_unstable();
        out
    }

    fn ldu(points: &[[f64; 3]]) -> Vec<[i64; 3]> {
        let mut out: Vec<[i64; 3]> =
            points.iter().map(|p| std::array::from_fn(|k| (p[k] * 1e6).round() as i64)).collect();
        out.sort_unstable();
        out
    }

    fn round(radius: f64, length: f64) -> Section {
        Section { shape: SectionShape::Round, radius, length }
    }

    #[test]
    fn grids_expand_as_ldcad_writes_them() {
        let points = |text: &str| ldu(&grid(text).unwrap().iter().map(|v| [v.x, v.y, v.z]).collect::<Vec<_>>());
        // A 2 x 4 brick's studs around its centre: C centres an axis.
        let studs: Vec<[f64; 3]> =
            [-30.0, -10.0, 10.0, 30.0].iter().flat_map(|&x| [[x, 0.0, -10.0], [x, 0.0, 10.0]]).collect();
        assert_eq!(points("C 4 C 2 20 20"), ldu(&studs));
        assert_eq!(points("1 C 2 0 20"), ldu(&[[0.0, 0.0, -10.0], [0.0, 0.0, 10.0]]));
        // Without C an axis starts at 0 and goes towards +.
        assert_eq!(points("2 1 20 0"), ldu(&[[0.0, 0.0, 0.0], [20.0, 0.0, 0.0]]));
        assert_eq!(points("c 3 1 10 0"), ldu(&[[-10.0, 0.0, 0.0], [0.0, 0.0, 0.0], [10.0, 0.0, 0.0]]));
        // Three counts and three spacings: a grid in space.
        assert_eq!(points("1 C 2 1 0 46 0"), ldu(&[[0.0, -23.0, 0.0], [0.0, 23.0, 0.0]]));
        assert_eq!(grid("C 3 C 2 1 20 100 0").unwrap().len(), 6);
        for bad in
            ["", "C 2", "2 2 20", "C C 2 2 20 20", "0 2 20 20", "2.5 2 20 20", "2 2 20 x", "2 2 C 20 20", "100 100 1 1"]
        {
            assert!(grid(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn brick_2x4_has_studs_on_top_and_sockets_below() {
        let Some(mut library) = shared_libraries() else { return };
        let found = library.connectors("3001.dat").expect("3001");
        // Eight male studs on the stud grid of the top face (y = 0), pointing up (−y),
        // from the stud.dat references; eight sockets at the bottom (y = 24), from the
        // grid of s/3001s01.dat's shadow file, 20 deep.
        let grid: Vec<[f64; 3]> =
            [-30.0, -10.0, 10.0, 30.0].iter().flat_map(|&x| [[x, 0.0, -10.0], [x, 0.0, 10.0]]).collect();
        assert_eq!(positions(&found, Gender::Male), ldu(&grid));
        let below: Vec<[f64; 3]> = grid.iter().map(|&[x, _, z]| [x, 24.0, z]).collect();
        assert_eq!(positions(&found, Gender::Female), ldu(&below));
        for c in &found.connectors {
            assert!(near(&c.axis(), [0.0, -1.0, 0.0]), "{c:?}");
            let (sections, caps) = match &c.kind {
                Kind::Cylinder { sections, caps } => (sections.clone(), *caps),
                other => panic!("{other:?}"),
            };
            assert_eq!(caps, Caps::One);
            match c.gender {
                Gender::Male => {
                    assert_eq!(sections, [round(6.0, 4.0)]);
                    assert_eq!(&*c.source, "stud.dat");
                    assert!(near(&c.end(), [c.position.x, -4.0, c.position.z]));
                }
                Gender::Female => {
                    assert_eq!(sections, [round(6.0, 20.0)]);
                    assert_eq!(&*c.source, "s/3001s01.dat");
                }
            }
            assert_eq!(c.origin, Origin::Shadow);
        }
        assert_eq!((found.from_shadow, found.inferred), (16, 0));
        assert!(found.skipped.is_empty() && !found.truncated);
    }

    #[test]
    fn shadow_files_are_read_once() {
        let Some(mut library) = shared_libraries() else { return };
        library.connectors("3001.dat").expect("3001");
        let first = library.shadow_files_read();
        assert!(first >= 2, "stud.dat and s/3001s01.dat at least");
        library.connectors("3001.dat").expect("3001");
        assert_eq!(library.shadow_files_read(), first, "the answer is cached");
        // Another brick reads its own files, not stud.dat again.
        library.connectors("3003.dat").expect("3003");
        let after = library.shadow_files_read();
        library.connectors("3003.dat").expect("3003");
        assert_eq!(library.shadow_files_read(), after);
        assert!(after - first <= 4, "{first} then {after}");
    }

    #[test]
    fn plate_1x1_and_brick_2x2_with_include() {
        let Some(mut library) = shared_libraries() else { return };
        let plate = library.connectors("3024.dat").expect("3024");
        assert_eq!(positions(&plate, Gender::Male), ldu(&[[0.0, 0.0, 0.0]]));
        assert_eq!(positions(&plate, Gender::Female), ldu(&[[0.0, 8.0, 0.0]]));
        let socket = plate.connectors.iter().find(|c| c.gender == Gender::Female).unwrap();
        let square = Section { shape: SectionShape::Square, radius: 6.0, length: 4.0 };
        assert_eq!(socket.kind, Kind::Cylinder { sections: vec![square], caps: Caps::One });
        // 3003 references s/3003s01.dat and also includes its shadow data (SNAP_INCL):
        // each socket once, four under the studs and the square hollow in the middle.
        let brick = library.connectors("3003.dat").expect("3003");
        assert_eq!(positions(&brick, Gender::Male).len(), 4);
        let sockets = positions(&brick, Gender::Female);
        assert_eq!(sockets.len(), 5, "{:?}", brick.connectors);
        assert!(sockets.contains(&[0, 24_000_000, 0]));
    }

    #[test]
    fn technic_brick_has_a_pin_hole_along_z() {
        let Some(mut library) = shared_libraries() else { return };
        let found = library.connectors("3700.dat").expect("3700");
        // The hole: connhole.dat's shadow data, included at (0, 10, 0) turned so that its
        // axis is z; 20 long (a counterbore of 2 at each face), centred, an axle or pin
        // slides through.
        let holes: Vec<&Connector> = found.connectors.iter().filter(|c| c.id.as_deref() == Some("connhole")).collect();
        assert_eq!(holes.len(), 1, "{:?}", found.connectors);
        let hole = holes[0];
        assert_eq!(hole.gender, Gender::Female);
        assert!(near(&hole.position, [0.0, 10.0, 0.0]));
        assert!(hole.axis().z.abs() > 1.0 - 1e-9, "{:?}", hole.axis());
        assert!(hole.center && hole.slide);
        assert!((hole.start().z.abs() - 10.0).abs() < 1e-9 && (hole.end().z + hole.start().z).abs() < 1e-9);
        let expected = vec![round(8.0, 2.0), round(6.0, 16.0), round(8.0, 2.0)];
        assert_eq!(hole.kind, Kind::Cylinder { sections: expected, caps: Caps::None });
        // Two open studs (stud2.dat: a male outside, a female hole inside) and the two
        // anti-studs of the grid `C 2 1 20 0` at the bottom.
        let studs: Vec<[f64; 3]> = found
            .connectors
            .iter()
            .filter(|c| c.gender == Gender::Male)
            .map(|c| [c.position.x, c.position.y, c.position.z])
            .collect();
        assert_eq!(ldu(&studs), ldu(&[[-10.0, 0.0, 0.0], [10.0, 0.0, 0.0]]));
        let bottom: Vec<&Connector> = found.connectors.iter().filter(|c| c.position.y == 24.0).collect();
        assert_eq!(bottom.len(), 2);
        assert!(bottom.iter().all(|c| c.gender == Gender::Female && near(&c.axis(), [0.0, -1.0, 0.0])));
    }

    #[test]
    fn technic_brick_1x4_includes_a_grid_of_holes() {
        let Some(mut library) = shared_libraries() else { return };
        // `SNAP_INCL [ref=connhole.dat] [pos=0 10 0] [ori=1 0 0 0 0 1 0 -1 0] [grid=C 3 1 20 0]`:
        // three holes between the four studs, along z; `[grid=C 4 1 20 0]` anti-studs.
        let found = library.connectors("3701.dat").expect("3701");
        let holes: Vec<[f64; 3]> = found
            .connectors
            .iter()
            .filter(|c| c.id.as_deref() == Some("connhole"))
            .inspect(|c| assert!(c.axis().z.abs() > 1.0 - 1e-9 && c.center))
            .map(|c| [c.position.x, c.position.y, c.position.z])
            .collect();
        assert_eq!(ldu(&holes), ldu(&[[-20.0, 10.0, 0.0], [0.0, 10.0, 0.0], [20.0, 10.0, 0.0]]));
        let bottom: Vec<[f64; 3]> = found
            .connectors
            .iter()
            .filter(|c| c.gender == Gender::Female && c.position.y == 24.0)
            .map(|c| [c.position.x, c.position.y, c.position.z])
            .collect();
        assert_eq!(ldu(&bottom), ldu(&[[-30.0, 24.0, 0.0], [-10.0, 24.0, 0.0], [10.0, 24.0, 0.0], [30.0, 24.0, 0.0]]));
        assert_eq!(found.connectors.iter().filter(|c| c.gender == Gender::Male).count(), 4);
    }

    #[test]
    fn snot_brick_has_a_stud_on_its_side() {
        let Some(mut library) = shared_libraries() else { return };
        let found = library.connectors("87087.dat").expect("87087");
        let side: Vec<&Connector> =
            found.connectors.iter().filter(|c| c.gender == Gender::Male && c.axis().z < -0.999).collect();
        assert_eq!(side.len(), 1, "{:?}", found.connectors);
        // On the −z face, 10 below the top, pointing out of it.
        assert!(near(&side[0].position, [0.0, 10.0, -10.0]));
        assert!(near(&side[0].end(), [0.0, 10.0, -14.0]));
        let top: Vec<&Connector> =
            found.connectors.iter().filter(|c| c.gender == Gender::Male && c.axis().y < -0.999).collect();
        assert_eq!(top.len(), 1);
        assert!(near(&top[0].position, [0.0, 0.0, 0.0]));
        assert!(found.connectors.iter().any(|c| c.gender == Gender::Female && near(&c.position, [0.0, 24.0, 0.0])));
    }

    const KNOB: &str = "0 Knob\n0 Name: knob.dat\n4 16 -1 0 -1 1 0 -1 1 0 1 -1 0 1\n";
    const HOLE: &str = "0 Hole\n0 Name: hole.dat\n4 16 -1 0 -1 1 0 -1 1 0 1 -1 0 1\n";
    const BEAM: &str = "0 Beam\n0 Name: beam.dat\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 knob.dat\n\
                        1 16 40 0 0 1 0 0 0 1 0 0 0 1 knob.dat\n4 16 -30 0 -10 30 0 -10 30 20 10 -30 20 10\n";
    const BEAM_SHADOW: &str = "0 LDCad shadow info for \"Beam\"\n\
        0 !LDCAD SNAP_CLEAR [id=KNOB]\n\
        0 !LDCAD SNAP_INCL [ref=hole.dat] [pos=0 10 0] [ori=1 0 0 0 0 1 0 -1 0] [grid=C 3 1 20 0] [ID=holes]\n\
        0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [grid=2 1 20 0]\n\
        0 !LDCAD SNAP_CYL [gender=X] [secs=R 6 4]\n\
        0 !LDCAD SNAP_CYL [gender=M] [secs=R 6]\n\
        0 !LDCAD SNAP_CYL [gender=M [secs=R 6 4]\n\
        0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [pos=0 nan 0]\n\
        0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [ori=0 0 0 0 0 0 0 0 0]\n\
        0 !LDCAD SNAP_INCL [ref=../../secret.dat]\n\
        0 !LDCAD SNAP_WARP [x=1]\n\
        0 //!LDCAD SNAP_CYL [gender=M] [secs=R 6 4]\n\
        0 !LDCAD MIRROR_INFO [baseFlip=Z]\n";

    fn beam_library() -> (tempfile::TempDir, Library) {
        synthetic(
            &[
                ("p/knob.dat", KNOB),
                ("p/hole.dat", HOLE),
                ("parts/beam.dat", BEAM),
                // The beam turned a quarter about y (x goes to −z) and moved 100 along x.
                ("parts/frame.dat", "0 Frame\n1 16 100 0 0 0 0 1 0 1 0 -1 0 0 beam.dat\n"),
                // A pin stretched 5 times and flipped, as a stud3 under a brick.
                (
                    "parts/pinned.dat",
                    "0 Pinned\n1 16 0 4 0 1 0 0 0 -5 0 0 0 1 pin.dat\n1 16 20 4 0 1 0 0 0 -5 0 0 0 1 rod.dat\n",
                ),
                ("p/pin.dat", KNOB),
                ("p/rod.dat", KNOB),
            ],
            &[
                ("p/knob.dat", "0 !LDCAD SNAP_CYL [ID=knob] [gender=M] [caps=one] [secs=R 6 4]\n"),
                (
                    "p/hole.dat",
                    "0 !LDCAD SNAP_CYL [id=hole] [gender=F] [caps=none] [secs=R 8 2   R 6 16   R 8 2] [center=true] [slide=true]\n",
                ),
                ("parts/beam.dat", BEAM_SHADOW),
                ("p/pin.dat", "0 !LDCAD SNAP_CYL [gender=M] [secs=R 4 4] [scale=YOnly]\n"),
                ("p/rod.dat", "0 !LDCAD SNAP_CYL [gender=M] [secs=R 4 4]\n"),
            ],
        )
    }

    #[test]
    fn includes_grids_clears_and_bad_lines() {
        let (_dir, mut library) = beam_library();
        let beam = library.connectors("beam.dat").expect("beam");
        // SNAP_CLEAR [id=KNOB] drops the inherited knobs (ids compare without case).
        assert!(beam.connectors.iter().all(|c| c.id.as_deref() != Some("knob")), "{:?}", beam.connectors);
        // The include: three holes along x at y = 10 (C 3: −20, 0, 20), each turned so
        // that its axis (−y at rest) is +z, renamed by the include's ID.
        let holes: Vec<&Connector> = beam.connectors.iter().filter(|c| c.gender == Gender::Female).collect();
        let at: Vec<[f64; 3]> = holes.iter().map(|c| [c.position.x, c.position.y, c.position.z]).collect();
        assert_eq!(ldu(&at), ldu(&[[-20.0, 10.0, 0.0], [0.0, 10.0, 0.0], [20.0, 10.0, 0.0]]));
        for hole in &holes {
            assert!(near(&hole.axis(), [0.0, 0.0, 1.0]), "{:?}", hole.axis());
            assert!(hole.center && hole.slide && hole.id.as_deref() == Some("holes"));
            assert!(near(&hole.start(), [hole.position.x, 10.0, -10.0]));
            assert_eq!(&*hole.source, "hole.dat");
        }
        // A plain grid starts at pos: studs at x = 0 and 20.
        assert_eq!(positions(&beam, Gender::Male), ldu(&[[0.0, 0.0, 0.0], [20.0, 0.0, 0.0]]));
        assert_eq!((beam.from_shadow, beam.inferred), (5, 0));
        // The bad lines are skipped and listed, once each, with their line numbers; the
        // comment and the mirror meta are not snap lines.
        let lines: Vec<usize> = beam.skipped.iter().map(|s| s.line).collect();
        assert_eq!(lines, [5, 6, 7, 8, 9, 10, 11], "{:?}", beam.skipped);
        assert!(beam.skipped.iter().all(|s| &*s.file == "beam.dat"));
        assert!(beam.skipped.iter().any(|s| s.reason.contains("leave the shadow library")));

        // A part that places the beam turned and moved gets its connectors turned and moved.
        let frame = library.connectors("frame.dat").expect("frame");
        assert_eq!(frame.connectors.len(), 5);
        let middle =
            frame.connectors.iter().find(|c| c.gender == Gender::Female && near(&c.position, [100.0, 10.0, 0.0]));
        let middle = middle.expect("the middle hole stays on the turning axis");
        assert!(near(&middle.axis(), [1.0, 0.0, 0.0]), "{:?}", middle.axis());
        assert_eq!(positions(&frame, Gender::Male), ldu(&[[100.0, 0.0, 0.0], [100.0, 0.0, -20.0]]));
        assert_eq!(frame.skipped.len(), 7, "the beam's skipped lines come along");

        // scale=YOnly stretches the length with the reference; the default keeps it. The
        // flip turns both to point down.
        let pinned = library.connectors("pinned.dat").expect("pinned");
        let lengths: Vec<(f64, f64)> = pinned.connectors.iter().map(|c| (c.position.x, c.length())).collect();
        assert_eq!(lengths, [(0.0, 20.0), (20.0, 4.0)]);
        assert!(pinned.connectors.iter().all(|c| near(&c.axis(), [0.0, 1.0, 0.0]) && c.position.y == 4.0));
    }

    #[test]
    fn self_inclusion_and_deep_nesting_end() {
        let mut parts = vec![(
            "parts/loop.dat",
            "0 Loop\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 loop.dat\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 knob.dat\n".to_string(),
        )];
        parts.push(("p/knob.dat", KNOB.to_string()));
        // A chain of sub-files deeper than the limit, with a stud at its bottom.
        let names: Vec<String> = (0..2 * MAX_DEPTH).map(|i| format!("parts/s/deep{i}.dat")).collect();
        for (i, name) in names.iter().enumerate() {
            let next = if i + 1 < names.len() { format!("s/deep{}.dat", i + 1) } else { "knob.dat".to_string() };
            parts.push((name.as_str(), format!("0 Deep\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 {next}\n")));
        }
        let parts: Vec<(&str, &str)> = parts.iter().map(|(p, t)| (*p, t.as_str())).collect();
        let (_dir, mut library) = synthetic(
            &parts,
            &[
                ("parts/loop.dat", "0 !LDCAD SNAP_INCL [ref=loop.dat]\n0 !LDCAD SNAP_INCL [ref=nowhere.dat]\n"),
                ("p/knob.dat", "0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4]\n"),
            ],
        );
        let looped = library.connectors("loop.dat").expect("loop");
        assert_eq!(looped.connectors.len(), 1, "the knob, once: {:?}", looped.connectors);
        assert_eq!(looped.skipped.len(), 2, "{:?}", looped.skipped);
        // Too deep: the chain's top has no connectors, and says nothing worse.
        let deep = library.connectors("s/deep0.dat").expect("a file");
        assert!(deep.connectors.is_empty());
        let shallow = library.connectors(&format!("s/deep{}.dat", 2 * MAX_DEPTH - 3)).expect("a file");
        assert_eq!(shallow.connectors.len(), 1);
        assert!(library.connectors("nowhere.dat").is_none());
        assert!(library.connectors("../lib/parts/loop.dat").is_none());
    }

    #[test]
    fn grids_and_counts_are_bounded() {
        let many: String = (0..1000)
            .map(|y| format!("0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [pos=0 {y} 0] [grid=C 64 C 64 20 20]\n"))
            .collect();
        // A thousand grid placements of that file: each is cut at the limit, quickly.
        let placements = "0 !LDCAD SNAP_INCL [ref=huge.dat] [grid=C 64 C 16 1 1]\n".repeat(10);
        let (_dir, mut library) = synthetic(
            &[("parts/huge.dat", KNOB), ("parts/huger.dat", KNOB), ("parts/odd.dat", KNOB)],
            &[
                ("parts/huge.dat", many.as_str()),
                ("parts/huger.dat", placements.as_str()),
                (
                    "parts/odd.dat",
                    "0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [grid=C 64 C 64 20 20]\n\
                     0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [grid=C 4000 C 4000 20 20]\n\
                     0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4] [pos=1e308 1e308 1e308]\n",
                ),
            ],
        );
        let start = std::time::Instant::now();
        let huge = library.connectors("huge.dat").expect("huge");
        assert_eq!(huge.connectors.len(), MAX_CONNECTORS);
        assert!(huge.truncated);
        let huger = library.connectors("huger.dat").expect("huger");
        assert!(huger.connectors.len() <= MAX_CONNECTORS && huger.truncated);
        assert!(start.elapsed().as_secs() < 20, "{:?}", start.elapsed());
        let odd = library.connectors("odd.dat").expect("odd");
        assert_eq!(odd.connectors.len(), 64 * 64 + 1);
        assert_eq!(odd.skipped.len(), 1, "{:?}", odd.skipped);
    }

    /// Primitives without shadow data, as asmc knows them.
    const STUD: &str = "0 Stud\n1 16 0 0 0 6 0 0 0 -4 0 0 0 6 4-4cyli.dat\n";
    const TUBE: &str = "0 Stud Tube Open\n1 16 0 -4 0 8 0 0 0 4 0 0 0 8 4-4cyli.dat\n";
    const CYLINDER: &str = "0 Cylinder\n4 16 1 1 0 -1 1 0 -1 0 0 1 0 0\n";

    #[test]
    fn inferred_where_there_is_no_shadow_data() {
        let brick = "0 Brick 2 x 2\n1 16 -10 0 -10 1 0 0 0 1 0 0 0 1 stud.dat\n1 16 10 0 -10 1 0 0 0 1 0 0 0 1 stud.dat\n\
                     1 16 -10 0 10 1 0 0 0 1 0 0 0 1 stud.dat\n1 16 10 0 10 1 0 0 0 1 0 0 0 1 stud.dat\n\
                     1 16 0 4 0 1 0 0 0 -5 0 0 0 1 stud4.dat\n4 16 -20 0 -20 20 0 -20 20 24 20 -20 24 20\n";
        let plate = "0 Plate 1 x 2\n1 16 -10 0 0 1 0 0 0 1 0 0 0 1 stud.dat\n1 16 10 0 0 1 0 0 0 1 0 0 0 1 stud.dat\n\
                     4 16 -20 0 -10 20 0 -10 20 8 10 -20 8 10\n";
        let beam = "0 Beam\n1 16 0 10 10 1 0 0 0 0 1 0 -1 0 peghole.dat\n4 16 -10 0 -10 10 0 -10 10 20 10 -10 20 10\n";
        let (_dir, mut library) = synthetic(
            &[
                ("p/stud.dat", STUD),
                ("p/stud4.dat", TUBE),
                ("p/4-4cyli.dat", CYLINDER),
                ("p/peghole.dat", "0 Peg Hole End\n1 16 0 0 0 8 0 0 0 2 0 0 0 8 4-4cyli.dat\n"),
                ("parts/brick.dat", brick),
                ("parts/plate.dat", plate),
                ("parts/beam.dat", beam),
            ],
            &[],
        );
        // The brick: four male studs from stud.dat, and a socket at each of the four stud
        // positions around its tube, at the bottom (y = 24), 20 deep, pointing up.
        let found = library.connectors("brick.dat").expect("brick");
        let square: Vec<[f64; 3]> =
            [[-10.0, 10.0], [10.0, 10.0], [-10.0, -10.0], [10.0, -10.0]].iter().map(|[x, z]| [*x, 0.0, *z]).collect();
        assert_eq!(positions(&found, Gender::Male), ldu(&square));
        let below: Vec<[f64; 3]> = square.iter().map(|&[x, _, z]| [x, 24.0, z]).collect();
        assert_eq!(positions(&found, Gender::Female), ldu(&below));
        for socket in found.connectors.iter().filter(|c| c.gender == Gender::Female) {
            assert!(near(&socket.axis(), [0.0, -1.0, 0.0]) && (socket.length() - 20.0).abs() < 1e-9, "{socket:?}");
        }
        assert_eq!((found.from_shadow, found.inferred), (0, 8));
        assert!(found.connectors.iter().all(|c| c.origin == Origin::Inferred));
        // The plate has no tubes: a socket under each stud, a plate's height less the top.
        let found = library.connectors("plate.dat").expect("plate");
        assert_eq!(positions(&found, Gender::Female), ldu(&[[-10.0, 8.0, 0.0], [10.0, 8.0, 0.0]]));
        assert!(found.connectors.iter().all(|c| (c.length() - 4.0).abs() < 1e-9));
        // A peg hole end is a pin hole, here along z.
        let found = library.connectors("beam.dat").expect("beam");
        assert_eq!(found.connectors.len(), 1);
        let hole = &found.connectors[0];
        assert!(hole.gender == Gender::Female && hole.slide && near(&hole.axis(), [0.0, 0.0, 1.0]), "{hole:?}");
    }

    #[test]
    fn a_shadow_file_overrides_what_would_be_guessed() {
        // The subpart's shadow file describes its pin hole and its underside: the guesses
        // from its peg hole ends and its tube give way; what it inherits from shadow data
        // (the stud) stays, as LDCad showed it to the file's author.
        let sub = "0 ~Brick\n1 16 -10 0 0 1 0 0 0 1 0 0 0 1 stud.dat\n1 16 0 4 0 1 0 0 0 -5 0 0 0 1 stud4.dat\n\
                   1 16 0 10 10 1 0 0 0 0 1 0 -1 0 peghole.dat\n1 16 0 10 -10 1 0 0 0 0 -1 0 1 0 peghole.dat\n\
                   4 16 -20 0 -20 20 0 -20 20 24 20 -20 24 20\n";
        let (_dir, mut library) = synthetic(
            &[
                ("p/stud.dat", STUD),
                ("p/stud4.dat", TUBE),
                ("p/4-4cyli.dat", CYLINDER),
                ("p/peghole.dat", "0 Peg Hole End\n1 16 0 0 0 8 0 0 0 2 0 0 0 8 4-4cyli.dat\n"),
                ("parts/s/bricks01.dat", sub),
                ("parts/brick.dat", "0 Brick\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 s/bricks01.dat\n"),
            ],
            &[
                ("p/stud.dat", "0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4]\n"),
                (
                    "parts/s/bricks01.dat",
                    "0 !LDCAD SNAP_CYL [gender=F] [secs=S 16 20] [pos=0 24 0]\n\
                     0 !LDCAD SNAP_CYL [gender=F] [caps=none] [secs=R 6 20] [center=true] [pos=0 10 0] [ori=1 0 0 0 0 1 0 -1 0]\n",
                ),
            ],
        );
        let found = library.connectors("brick.dat").expect("brick");
        assert_eq!(positions(&found, Gender::Female), ldu(&[[0.0, 10.0, 0.0], [0.0, 24.0, 0.0]]));
        assert_eq!(positions(&found, Gender::Male), ldu(&[[-10.0, 0.0, 0.0]]));
        assert_eq!((found.from_shadow, found.inferred), (3, 0));
        // Without the subpart's shadow file the same part is mostly guesses: the two ends
        // of the hole, and the four sockets around the tube, which fit in the footprint.
        let (_dir, mut library) = synthetic(
            &[
                ("p/stud.dat", STUD),
                ("p/stud4.dat", TUBE),
                ("p/4-4cyli.dat", CYLINDER),
                ("p/peghole.dat", "0 Peg Hole End\n1 16 0 0 0 8 0 0 0 2 0 0 0 8 4-4cyli.dat\n"),
                ("parts/s/bricks01.dat", sub),
                ("parts/brick.dat", "0 Brick\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 s/bricks01.dat\n"),
            ],
            &[("p/stud.dat", "0 !LDCAD SNAP_CYL [gender=M] [secs=R 6 4]\n")],
        );
        let found = library.connectors("brick.dat").expect("brick");
        assert_eq!((found.from_shadow, found.inferred), (1, 6));
        let ends = found.connectors.iter().filter(|c| c.slide).count();
        assert_eq!(ends, 2);
    }

    #[test]
    fn without_a_shadow_library_everything_is_inferred() {
        let Some(parts) = shared("ldraw-parts") else { return };
        let mut library = Library::new(Some(parts));
        let found = library.connectors("3001.dat").expect("3001");
        assert_eq!(positions(&found, Gender::Male).len(), 8);
        assert_eq!(positions(&found, Gender::Female).len(), 8);
        assert_eq!(found.from_shadow, 0);
        assert_eq!(library.shadow_files_read(), 0);
    }

    /// Part instances of a model file, submodels flattened (one placed twice counts twice),
    /// by key: what `lower` makes part instances of.
    fn instances(
        files: &[crate::ldraw::read::LdrawFile],
        index: usize,
        models: &HashMap<String, usize>,
        depth: usize,
        out: &mut std::collections::BTreeMap<String, usize>,
    ) {
        for line in &files[index].lines {
            if let crate::ldraw::read::Line::Ref(r) = line {
                match models.get(&r.key) {
                    Some(&m) if depth < 64 => instances(files, m, models, depth + 1, out),
                    Some(_) => {}
                    None => *out.entry(r.key.clone()).or_default() += 1,
                }
            }
        }
    }

    /// Over the part instances of the 30 shared models: how many reach shadow data, how
    /// many get inferred connectors only, how many none (printed with `--nocapture`); and
    /// no part whose geometry shows studs is without connectors.
    #[test]
    fn shared_models_reach_connectors() {
        let (Some(data), Some(_), Some(_)) = (shared(""), shared("ldraw-parts"), shared("ldraw-shadow")) else {
            return;
        };
        let mut documents = Vec::new();
        for folder in ["ldraw", "ldraw-dev"] {
            let Ok(entries) = std::fs::read_dir(data.join(folder)) else { continue };
            let mut paths: Vec<PathBuf> =
                entries.flatten().map(|e| e.path()).filter(|p| crate::ldraw::is_ldraw_path(p)).collect();
            paths.sort();
            for path in paths {
                let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
                let files = crate::ldraw::read::read(crate::source::FileId(0), "m.mpd", &text, &mut Vec::new());
                let mut models = HashMap::new();
                for (i, f) in files.iter().enumerate() {
                    if !f.is_part || i == 0 {
                        models.entry(f.key.clone()).or_insert(i);
                    }
                }
                let mut counts = std::collections::BTreeMap::new();
                instances(&files, 0, &models, 0, &mut counts);
                documents.push((path, files, counts));
            }
        }
        assert_eq!(documents.len(), 30);
        let (mut all, mut shadow, mut inferred, mut none) = (0, 0, 0, 0);
        let mut without: std::collections::BTreeMap<String, usize> = Default::default();
        let mut library = shared_libraries().expect("checked above");
        for (path, files, counts) in &documents {
            for file in files.iter().filter(|f| f.is_part) {
                library.embed(file.clone());
            }
            for (key, &n) in counts {
                all += n;
                let found = library.connectors(key);
                match found.as_deref() {
                    Some(c) if c.from_shadow > 0 => shadow += n,
                    Some(c) if c.inferred > 0 => inferred += n,
                    _ => {
                        none += n;
                        *without.entry(key.clone()).or_default() += n;
                        let studs = library.shape(key).is_some_and(|s| !s.studs.is_empty());
                        assert!(!studs, "{}: {key} shows studs but has no connectors", path.display());
                    }
                }
            }
        }
        println!("part instances {all}: {shadow} reach shadow data, {inferred} inferred only, {none} none");
        let mut listed: Vec<(&String, &usize)> = without.iter().collect();
        listed.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        println!("without connectors: {listed:?}");
        assert!(shadow * 10 >= all * 5, "{shadow} of {all}");

        // Reading the connectors of the largest models (by part instances and by distinct
        // parts), with a fresh library and again from its cache.
        let by_instances = documents.iter().max_by_key(|(_, _, c)| c.values().sum::<usize>());
        let by_parts = documents.iter().max_by_key(|(_, _, c)| c.len());
        for (path, files, counts) in by_instances.into_iter().chain(by_parts) {
            let mut library = shared_libraries().expect("checked above");
            for file in files.iter().filter(|f| f.is_part) {
                library.embed(file.clone());
            }
            let start = std::time::Instant::now();
            let first: usize = counts.keys().filter_map(|k| library.connectors(k)).map(|c| c.connectors.len()).sum();
            let cold = start.elapsed();
            let start = std::time::Instant::now();
            let again: usize = counts.keys().filter_map(|k| library.connectors(k)).map(|c| c.connectors.len()).sum();
            let warm = start.elapsed();
            assert_eq!(first, again);
            println!(
                "{}: {} instances of {} parts, {first} connectors: {cold:?} first, {warm:?} cached ({} shadow files read)",
                path.file_name().and_then(|n| n.to_str()).unwrap_or("?"),
                counts.values().sum::<usize>(),
                counts.len(),
                library.shadow_files_read(),
            );
        }
    }
}
