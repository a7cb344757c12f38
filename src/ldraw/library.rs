//! Part geometry from an LDraw parts library (`parts/`, `parts/s/`, `p/`, `p/48/`), or
//! from parts embedded in the document: each part's extent, read recursively through its
//! subparts and primitives, in LDU and in the part's own LDraw frame.
//!
//! Male top studs are kept apart from the body: they sit inside the part above, so they
//! are connection features, not collision geometry (as in `std::lego`). Everything else
//! is body, the underside tubes and anti-studs included ([`is_top_stud`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::{Matrix3, Vector3};

use super::read::{self, LdrawFile, Line};
use super::solid::Triangle;
use crate::source::{FileId, LdrawBody};

/// How deep sub-files may nest; the official library stays far below this.
pub const MAX_DEPTH: usize = 32;

/// An axis-aligned extent in LDU, possibly empty.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Extent {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl Extent {
    pub const EMPTY: Extent = Extent {
        min: Vector3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        max: Vector3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn add_point(&mut self, p: &Vector3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    pub fn add(&mut self, other: &Extent) {
        if !other.is_empty() {
            self.min = self.min.inf(&other.min);
            self.max = self.max.sup(&other.max);
        }
    }

    pub fn corners(&self) -> [Vector3<f64>; 8] {
        let (lo, hi) = (self.min, self.max);
        std::array::from_fn(|i| {
            Vector3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
    }

    /// The extent of this box mapped by `matrix` and `offset`.
    pub fn transformed(&self, matrix: &Matrix3<f64>, offset: &Vector3<f64>) -> Extent {
        let mut out = Extent::EMPTY;
        if !self.is_empty() {
            for c in self.corners() {
                out.add_point(&(matrix * c + offset));
            }
        }
        out
    }
}

/// A part's geometry in its own LDraw frame.
#[derive(Clone, Debug)]
pub struct PartShape {
    pub body: Extent,
    /// The vertices of the body's convex hull (without studs), when the library was asked
    /// for hulls; LDU, part frame.
    pub hull: Vec<Vector3<f64>>,
    pub studs: Extent,
    /// The number the part was moved to, when the file is a `~Moved To` alias.
    pub moved_to: Option<String>,
    pub title: Option<String>,
    /// Why the file is no part to place, if it is not (see [`super::read::LdrawFile::not_a_part`]).
    pub not_a_part: Option<&'static str>,
    /// The vertices of the body's convex hull, always kept: a sub-file placed at an angle
    /// that is not a multiple of 90° (the eighth-circle primitives of round parts) maps
    /// its points, not the corners of its box, so extents stay exact.
    extreme: Vec<Vector3<f64>>,
    /// With [`LdrawBody::Solid`]: the faces (triangles, quads split in two) with the
    /// sub-files', each male top stud replaced by its base, the input of
    /// [`Library::solid`]; empty otherwise.
    faces: Rc<[Triangle]>,
}

/// A type-1 line of a library file, as connectors need it: the sub-file and its placement.
#[derive(Clone, Debug)]
pub struct SubFile {
    pub key: String,
    pub matrix: Matrix3<f64>,
    pub offset: Vector3<f64>,
}

pub struct Library {
    root: Option<PathBuf>,
    body: LdrawBody,
    /// Per library folder (relative, lower case): file names in lower case to paths.
    listings: HashMap<String, HashMap<String, PathBuf>>,
    shapes: HashMap<String, Option<Rc<PartShape>>>,
    /// Each file's type-1 lines, kept when the file is read for its shape (or its connectors).
    references: HashMap<String, Option<Rc<[SubFile]>>>,
    /// Each file's type-1 lines as the library has them (see [`Library::library_references`]).
    library_references: HashMap<String, Option<Rc<[SubFile]>>>,
    embedded: HashMap<String, LdrawFile>,
    /// The LDCad shadow library (the folder holding its `parts/` and `p/`), if any.
    shadow: Option<PathBuf>,
    /// Connectors read so far (`connectors.rs`).
    connectors: super::connectors::Cache,
    /// Each part's body as boxes ([`Library::solid`]).
    solids: HashMap<String, Option<Rc<[Extent]>>>,
    /// Each file's faces as drawn ([`Library::drawn_faces`]).
    drawn: HashMap<String, Option<Rc<[Triangle]>>>,
}

impl Library {
    pub fn new(root: Option<PathBuf>) -> Library {
        Library {
            root,
            body: LdrawBody::Box,
            listings: HashMap::new(),
            shapes: HashMap::new(),
            references: HashMap::new(),
            library_references: HashMap::new(),
            embedded: HashMap::new(),
            shadow: None,
            connectors: Default::default(),
            solids: HashMap::new(),
            drawn: HashMap::new(),
        }
    }

    /// Which body parts get: with [`LdrawBody::Hull`], each part's convex hull is
    /// computed too (slower than boxes alone).
    pub fn with_body(mut self, body: LdrawBody) -> Library {
        self.body = body;
        self
    }

    pub fn body(&self) -> LdrawBody {
        self.body
    }

    /// Read connectors from this LDCad shadow library too (see [`Library::connectors`]).
    pub fn with_shadow(mut self, shadow: Option<PathBuf>) -> Library {
        self.shadow = shadow;
        self
    }

    pub fn root(&self) -> Option<&Path> {
        self.root.as_deref()
    }

    pub fn shadow_root(&self) -> Option<&Path> {
        self.shadow.as_deref()
    }

    /// The connectors of library file `key` (e.g. `3001.dat`) in its own LDraw frame, from
    /// the shadow library where it has data and inferred from the primitives the part uses
    /// where it has none (see `connectors.rs`); `None` if neither the document, the library
    /// nor the shadow library has the file. Each file is read once; the answer is cached.
    pub fn connectors(&mut self, key: &str) -> Option<Rc<super::connectors::PartConnectors>> {
        let mut cache = std::mem::take(&mut self.connectors);
        let found = cache.part(self, key);
        self.connectors = cache;
        found
    }

    /// How many shadow library files were read so far (each is read at most once).
    pub fn shadow_files_read(&self) -> usize {
        self.connectors.shadow_reads()
    }

    /// The type-1 lines of file `key` (embedded in the document, or in the library), or
    /// `None` if there is no such file.
    pub fn references(&mut self, key: &str) -> Option<Rc<[SubFile]>> {
        if let Some(known) = self.references.get(key) {
            return known.clone();
        }
        let refs = self.load(key).map(|file| references_of(&file));
        self.references.insert(key.to_string(), refs.clone());
        refs
    }

    /// The type-1 lines of file `key` as the library has it, else as the document embeds
    /// it. Connectors are read through these: a packed MPD flattens a part's subparts into
    /// it (`54200.dat` without `s/54200s01.dat`), and the shadow library's data hangs on
    /// those subparts.
    pub fn library_references(&mut self, key: &str) -> Option<Rc<[SubFile]>> {
        if let Some(known) = self.library_references.get(key) {
            return known.clone();
        }
        let refs = match self.load_from_library(key) {
            Some(file) => Some(references_of(&file)),
            None => self.references(key),
        };
        self.library_references.insert(key.to_string(), refs.clone());
        refs
    }

    /// File `key`, embedded or read from the library (which never fails loudly: an
    /// unreadable file is a missing one).
    fn load(&mut self, key: &str) -> Option<LdrawFile> {
        if let Some(file) = self.embedded.get(key) {
            return Some(file.clone());
        }
        self.load_from_library(key)
    }

    fn load_from_library(&mut self, key: &str) -> Option<LdrawFile> {
        let path = self.find(key)?;
        let bytes = crate::source::read_regular(&path, MAX_PART_BYTES).ok()?;
        let text = String::from_utf8_lossy(&bytes);
        let mut ignored = Vec::new();
        read::read(FileId(u32::MAX), key, &text, &mut ignored).into_iter().next()
    }

    /// Parts embedded in the document (`0 !LDRAW_ORG Part` sections) come before the library.
    pub fn embed(&mut self, file: LdrawFile) {
        self.embedded.insert(file.key.clone(), file);
    }

    /// Whether `key` names a file of the library or the document's embedded parts.
    pub fn contains(&mut self, key: &str) -> bool {
        self.embedded.contains_key(key) || self.find(key).is_some()
    }

    /// The shape of part `key` (e.g. `3001.dat`), or `None` if neither the document nor
    /// the library has it.
    pub fn shape(&mut self, key: &str) -> Option<Rc<PartShape>> {
        let mut in_progress = Vec::new();
        self.evaluate(key, &mut in_progress)
    }

    fn evaluate(&mut self, key: &str, in_progress: &mut Vec<String>) -> Option<Rc<PartShape>> {
        if let Some(known) = self.shapes.get(key) {
            return known.clone();
        }
        if in_progress.iter().any(|k| k == key) || in_progress.len() >= MAX_DEPTH {
            return None;
        }
        let file = self.load(key)?;
        self.references.entry(key.to_string()).or_insert_with(|| Some(references_of(&file)));
        in_progress.push(key.to_string());
        let mut shape = PartShape {
            body: Extent::EMPTY,
            hull: Vec::new(),
            studs: Extent::EMPTY,
            moved_to: file.moved_to.clone(),
            title: file.title.clone(),
            not_a_part: file.not_a_part,
            extreme: Vec::new(),
            faces: Rc::from(Vec::new()),
        };
        let solid = self.body == LdrawBody::Solid;
        let mut extreme = Vec::new();
        let mut faces: Vec<Triangle> = Vec::new();
        for line in &file.lines {
            match line {
                Line::Points(points) => {
                    points.iter().for_each(|p| shape.body.add_point(p));
                    extreme.extend(points.iter().copied());
                    if solid && points.len() >= 3 {
                        faces.push([points[0], points[1], points[2]]);
                        if let Some(&fourth) = points.get(3) {
                            faces.push([points[0], points[2], fourth]);
                        }
                    }
                }
                Line::Ref(r) => {
                    // A part's top face often has a hole where each stud stands: the
                    // stud's base closes it (a square of the stud's radius on its base
                    // plane), or the part's inside would be outside.
                    let stud_base = solid && is_top_stud(&r.key) && !is_stud_group(&r.key);
                    if stud_base {
                        let corner = |x: f64, z: f64| r.matrix * Vector3::new(x, 0.0, z) * STUD_RADIUS + r.offset;
                        let [a, b, c, d] = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
                        faces.push([a, b, c]);
                        faces.push([a, c, d]);
                    }
                    let Some(child) = self.evaluate(&r.key, in_progress) else { continue };
                    if solid && !stud_base {
                        faces.extend(child.faces.iter().map(|t| t.map(|p| r.matrix * p + r.offset)));
                    }
                    let placed = child.extreme.iter().map(|p| r.matrix * p + r.offset);
                    if is_top_stud(&r.key) {
                        placed.for_each(|p| shape.studs.add_point(&p));
                    } else {
                        for p in placed {
                            shape.body.add_point(&p);
                            extreme.push(p);
                        }
                    }
                    shape.studs.add(&child.studs.transformed(&r.matrix, &r.offset));
                }
                Line::Step => {}
            }
        }
        shape.extreme = hull_vertices(extreme);
        shape.faces = Rc::from(faces);
        if self.body == LdrawBody::Hull {
            shape.hull = shape.extreme.clone();
        }
        in_progress.pop();
        let shape = Rc::new(shape);
        self.shapes.insert(key.to_string(), Some(shape.clone()));
        Some(shape)
    }

    /// Every face of file `key` and of the files it uses, top studs included, in its LDraw
    /// frame (LDU): what a viewer draws. Quads are split in two; a file that is missing,
    /// nests too deep or uses itself contributes nothing. `None` if `key` itself is missing.
    pub fn drawn_faces(&mut self, key: &str) -> Option<Rc<[Triangle]>> {
        let mut in_progress = Vec::new();
        self.draw(key, &mut in_progress)
    }

    fn draw(&mut self, key: &str, in_progress: &mut Vec<String>) -> Option<Rc<[Triangle]>> {
        if let Some(known) = self.drawn.get(key) {
            return known.clone();
        }
        if in_progress.iter().any(|k| k == key) || in_progress.len() >= MAX_DEPTH {
            return None;
        }
        let file = self.load(key)?;
        in_progress.push(key.to_string());
        let mut faces: Vec<Triangle> = Vec::new();
        for line in &file.lines {
            match line {
                Line::Points(points) if points.len() >= 3 => {
                    faces.push([points[0], points[1], points[2]]);
                    if let Some(&fourth) = points.get(3) {
                        faces.push([points[0], points[2], fourth]);
                    }
                }
                Line::Ref(r) => {
                    if let Some(child) = self.draw(&r.key, in_progress) {
                        faces.extend(child.iter().map(|t| t.map(|p| r.matrix * p + r.offset)));
                    }
                }
                Line::Points(_) | Line::Step => {}
            }
        }
        in_progress.pop();
        let faces: Rc<[Triangle]> = Rc::from(faces);
        self.drawn.insert(key.to_string(), Some(faces.clone()));
        Some(faces)
    }

    /// The body of part `key` as a few boxes in its LDraw frame (see `solid.rs`): closer
    /// than its bounding box or hull where it has notches, arms or arches. `None` if the
    /// part is missing or has no body. Needs [`LdrawBody::Solid`] (else the part has no
    /// faces and this is its extent).
    /// Makes the solids of every part `keys` names that the library has and has not made,
    /// in parallel (each is a voxel grid of its own): [`Library::solid`] then finds them.
    pub fn make_solids(&mut self, mut keys: Vec<&str>) {
        use rayon::prelude::*;
        keys.sort_unstable();
        keys.dedup();
        let mut shapes: Vec<(String, Rc<PartShape>)> = Vec::new();
        for key in keys {
            if self.solids.contains_key(key) {
                continue;
            }
            if let Some(shape) = self.shape(key).filter(|shape| !shape.body.is_empty()) {
                shapes.push((key.to_string(), shape));
            }
        }
        let work: Vec<(&[Triangle], &Extent)> = shapes.iter().map(|(_, s)| (&s.faces[..], &s.body)).collect();
        let made: Vec<Vec<Extent>> = work.par_iter().map(|(faces, body)| super::solid::boxes(faces, body)).collect();
        for ((key, _), boxes) in shapes.into_iter().zip(made) {
            self.solids.insert(key, Some(Rc::from(boxes)));
        }
    }

    pub fn solid(&mut self, key: &str) -> Option<Rc<[Extent]>> {
        if let Some(known) = self.solids.get(key) {
            return known.clone();
        }
        let found = self
            .shape(key)
            .filter(|shape| !shape.body.is_empty())
            .map(|shape| Rc::from(super::solid::boxes(&shape.faces, &shape.body)));
        self.solids.insert(key.to_string(), found.clone());
        found
    }

    /// The file for `key` in the parts library.
    fn find(&mut self, key: &str) -> Option<PathBuf> {
        locate(self.root.as_deref()?, &mut self.listings, key)
    }
}

fn references_of(file: &LdrawFile) -> Rc<[SubFile]> {
    file.lines
        .iter()
        .filter_map(|line| match line {
            Line::Ref(r) => Some(SubFile { key: r.key.clone(), matrix: r.matrix, offset: r.offset }),
            _ => None,
        })
        .collect()
}

/// The file for `key` under `root` (the parts library or the shadow library, which share a
/// layout): `parts/KEY`, then `p/KEY` (so `s/x.dat` is a subpart and `48/x.dat` a
/// high-resolution primitive), matched without regard to case; never outside `root`
/// ([`is_confined`]). A key that names the top folder itself (`parts/3004.dat`,
/// `p/stud.dat`, as packed MPD files write them) is looked for without it too. `listings`
/// caches each folder's files.
pub(super) fn locate(
    root: &Path,
    listings: &mut HashMap<String, HashMap<String, PathBuf>>,
    key: &str,
) -> Option<PathBuf> {
    if !is_confined(key) {
        return None;
    }
    locate_in(root, listings, key).or_else(|| {
        let inner = key.strip_prefix("parts/").or_else(|| key.strip_prefix("p/"))?;
        locate_in(root, listings, inner)
    })
}

fn locate_in(root: &Path, listings: &mut HashMap<String, HashMap<String, PathBuf>>, key: &str) -> Option<PathBuf> {
    let (folder, name) = match key.rfind('/') {
        Some(i) => (&key[..i], &key[i + 1..]),
        None => ("", key),
    };
    for top in ["parts", "p"] {
        let dir = if folder.is_empty() { top.to_string() } else { format!("{top}/{folder}") };
        let listing = listings.entry(dir.clone()).or_insert_with(|| list(root, &dir));
        if let Some(path) = listing.get(name) {
            return Some(path.clone());
        }
    }
    None
}

/// The largest library file read (the largest official part is under 2 MB).
pub(super) const MAX_PART_BYTES: u64 = 16 << 20;

/// Whether a part reference stays inside the library: relative, made of plain names
/// (no `..`, `.`, empty segment, drive or NUL), so that a downloaded model cannot make asmc
/// read a file elsewhere.
pub fn is_confined(key: &str) -> bool {
    !key.is_empty()
        && !key.contains(['\0', ':'])
        && key.split('/').all(|segment| !segment.is_empty() && segment != "." && segment != "..")
}

/// A folder's files by lower-case name; empty if it does not exist. Folder names are
/// matched without regard to case too.
fn list(root: &Path, relative: &str) -> HashMap<String, PathBuf> {
    let mut dir = root.to_path_buf();
    for segment in relative.split('/') {
        let exact = dir.join(segment);
        if exact.is_dir() {
            dir = exact;
            continue;
        }
        let found = std::fs::read_dir(&dir).ok().and_then(|entries| {
            entries.flatten().map(|e| e.path()).find(|p| {
                p.is_dir() && p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.eq_ignore_ascii_case(segment))
            })
        });
        match found {
            Some(d) => dir = d,
            None => return HashMap::new(),
        }
    }
    let mut out = HashMap::new();
    if let Ok(entries) = std::fs::read_dir(&dir) {
        for entry in entries.flatten() {
            if let Some(name) = entry.file_name().to_str() {
                out.insert(name.to_lowercase(), entry.path());
            }
        }
    }
    out
}

/// The vertices of the points' convex hull; the points themselves (without repeats)
/// when they span no volume, so that a flat face still counts in a larger part.
fn hull_vertices(mut points: Vec<Vector3<f64>>) -> Vec<Vector3<f64>> {
    if points.len() <= 4 {
        return points;
    }
    let as_points: Vec<nalgebra::Point3<f64>> = points.iter().map(|p| nalgebra::Point3::from(*p)).collect();
    match parry3d_f64::transformation::try_convex_hull(&as_points) {
        Ok((vertices, _)) if vertices.len() >= 4 => vertices.into_iter().map(|p| p.coords).collect(),
        _ => {
            points.sort_by(|a, b| {
                a.iter()
                    .zip(b.iter())
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
            points.dedup();
            points
        }
    }
}

/// A stud's radius, LDU.
const STUD_RADIUS: f64 = 6.0;

/// Whether a top stud primitive is a group of studs (`stug-2x2`), which the stud's own
/// primitive makes up.
fn is_stud_group(key: &str) -> bool {
    key.rsplit('/').next().unwrap_or(key).starts_with("stug")
}

/// Whether a primitive is a male top stud: a connector that sits inside the part above
/// (or beside, for a stud on a side), so it stays out of the body. Decided from the
/// primitives of the official library's `p/` folder (and the LDCad shadow library, which
/// gives these a male `SNAP_CYL`): the plain, open, truncated and logo-less studs and the
/// stud groups built from them. Tubes (`stud3*`, `stud4*`, `stud16`, `stud18a`, the
/// `stug3-*` and `stug4-*` groups), underside crosses (`stud12`, `studxa`) and the sliced
/// or extended hollows (`stud2s*`) are the underside or inside of a part: body. The aliases
/// `stug2` … `stug9` (moved to stud groups) need no entry: they only reference a group,
/// whose studs this finds.
pub fn is_top_stud(key: &str) -> bool {
    let name = key.rsplit('/').next().unwrap_or(key);
    let Some(stem) = name.strip_suffix(".dat") else { return false };
    match stem {
        "stud" | "studa" | "stud2" | "stud2a" | "stud6" | "stud6a" | "stud10" | "stud15" | "stud26" => true,
        _ => ["stug-", "stug2-", "stug10-", "stug15-"].iter().any(|group| {
            stem.strip_prefix(group).is_some_and(|size| {
                size.split_once('x')
                    .is_some_and(|(a, b)| [a, b].iter().all(|n| !n.is_empty() && n.bytes().all(|c| c.is_ascii_digit())))
            })
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shared_library() -> Option<Library> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/ldraw-parts");
        // Reads ../shared; skipped where it is absent (a user's own clone).
        if !root.is_dir() {
            eprintln!("skipped: ../shared/data/ldraw-parts is absent");
            return None;
        }
        Some(Library::new(Some(root)))
    }

    #[test]
    fn references_cannot_leave_the_library() {
        for key in ["../../../../secret.txt", "parts/../../x.dat", "/etc/passwd", "c:/x.dat", "s//x.dat", "./x.dat", ""]
        {
            assert!(!is_confined(key), "{key}");
        }
        for key in ["3001.dat", "s/3001s01.dat", "48/1-4cyli.dat", "stud..dat"] {
            assert!(is_confined(key), "{key}");
        }
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("lib/parts")).unwrap();
        std::fs::write(dir.path().join("secret.dat"), "2 24 0 0 0 10 10 10\n").unwrap();
        let mut library = Library::new(Some(dir.path().join("lib")));
        assert!(library.shape("../secret.dat").is_none());
        assert!(library.shape("../../secret.dat").is_none());
    }

    #[test]
    fn brick_2x4_from_the_library() {
        let Some(mut library) = shared_library() else { return };
        let shape = library.shape("3001.dat").expect("3001 is in the library");
        // 80 x 24 x 40 LDU, top face at y = 0, studs above it (−y).
        assert_eq!(shape.body.min, Vector3::new(-40.0, 0.0, -20.0));
        assert_eq!(shape.body.max, Vector3::new(40.0, 24.0, 20.0));
        assert_eq!(shape.studs.min.y, -4.0);
    }

    /// Common parts: the body's box and the top studs' box in LDU, LDraw frame (−y up),
    /// worked out from each part's own geometry and the sizes in FACTS.md: a stud pitch
    /// of 20, a brick 24 and a plate or tile 8 high, studs 12 wide and 4 high above y = 0.
    #[test]
    fn common_parts_measure_as_lego_does() {
        let Some(mut library) = shared_library() else { return };
        type Row = (&'static str, [f64; 3], [f64; 3], Option<([f64; 3], [f64; 3])>, f64);
        let table: &[Row] = &[
            // Bricks: n x m studs are 20n x 20m, 24 high; studs 6 from the outer stud centres.
            ("3001", [-40.0, 0.0, -20.0], [40.0, 24.0, 20.0], Some(([-36.0, -4.0, -16.0], [36.0, 0.0, 16.0])), 0.0),
            ("3003", [-20.0, 0.0, -20.0], [20.0, 24.0, 20.0], Some(([-16.0, -4.0, -16.0], [16.0, 0.0, 16.0])), 0.0),
            ("3004", [-20.0, 0.0, -10.0], [20.0, 24.0, 10.0], Some(([-16.0, -4.0, -6.0], [16.0, 0.0, 6.0])), 0.0),
            ("3005", [-10.0, 0.0, -10.0], [10.0, 24.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            // Plates: 8 high, the underside tubes (stud4) inside the body.
            ("3024", [-10.0, 0.0, -10.0], [10.0, 8.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            ("3023", [-20.0, 0.0, -10.0], [20.0, 8.0, 10.0], Some(([-16.0, -4.0, -6.0], [16.0, 0.0, 6.0])), 0.0),
            ("3022", [-20.0, 0.0, -20.0], [20.0, 8.0, 20.0], Some(([-16.0, -4.0, -16.0], [16.0, 0.0, 16.0])), 0.0),
            ("3020", [-40.0, 0.0, -20.0], [40.0, 8.0, 20.0], Some(([-36.0, -4.0, -16.0], [36.0, 0.0, 16.0])), 0.0),
            ("3710", [-40.0, 0.0, -10.0], [40.0, 8.0, 10.0], Some(([-36.0, -4.0, -6.0], [36.0, 0.0, 6.0])), 0.0),
            // A jumper: one centre stud on a 1 x 2 plate.
            ("3794b", [-20.0, 0.0, -10.0], [20.0, 8.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            // Tiles: a plate's height, no studs.
            ("3070b", [-10.0, 0.0, -10.0], [10.0, 8.0, 10.0], None, 0.0),
            ("3069b", [-20.0, 0.0, -10.0], [20.0, 8.0, 10.0], None, 0.0),
            ("3068b", [-20.0, 0.0, -20.0], [20.0, 8.0, 20.0], None, 0.0),
            // Round 1 x 1 plate (4073 is an alias of 6141): its underside tube (a stud4
            // scaled to 5 high below y = 3) is body, so it is a full plate high.
            ("6141", [-10.0, 0.0, -10.0], [10.0, 8.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            ("4073", [-10.0, 0.0, -10.0], [10.0, 8.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            ("3062b", [-10.0, 0.0, -10.0], [10.0, 24.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            // Round 2 x 2 brick: 40 across (16 mm), drawn with eighth-circle primitives
            // turned by 22.5° (18.47759, 7.65367: 20 cos and sin of 22.5°, rounded).
            ("3941", [-20.0, 0.0, -20.0], [20.0, 24.0, 20.0], Some(([-16.0, -4.0, -16.0], [16.0, 0.0, 16.0])), 1e-3),
            // Slopes: the footprint runs two studs back (−z) from the row of studs.
            ("3039", [-20.0, 0.0, -30.0], [20.0, 24.0, 10.0], Some(([-16.0, -4.0, -6.0], [16.0, 0.0, 6.0])), 0.0),
            ("3040b", [-10.0, 0.0, -30.0], [10.0, 24.0, 10.0], Some(([-6.0, -4.0, -6.0], [6.0, 0.0, 6.0])), 0.0),
            // SNOT: a 1 x 1 brick with a stud on its −z face, centred 10 below the top.
            ("87087", [-10.0, 0.0, -10.0], [10.0, 24.0, 10.0], Some(([-6.0, -4.0, -14.0], [6.0, 16.0, 6.0])), 0.0),
            // Wheel holder: a 2 x 2 plate with wheel pins out to x = ±34, radius 3.53·√2
            // about y = 5, so the body reaches y = 9.992.
            ("4600", [-34.0, 0.0, -20.0], [34.0, 9.992, 20.0], Some(([-16.0, -4.0, -16.0], [16.0, 0.0, 16.0])), 1e-3),
            // Technic brick 1 x 2 with a pin hole along z: a brick, with open studs.
            ("3700", [-20.0, 0.0, -10.0], [20.0, 24.0, 10.0], Some(([-16.0, -4.0, -6.0], [16.0, 0.0, 6.0])), 0.0),
        ];
        let close = |a: &Vector3<f64>, b: &[f64; 3], tolerance: f64| (a - Vector3::from(*b)).amax() <= tolerance + 1e-9;
        for (number, min, max, studs, tolerance) in table {
            let shape = library.shape(&format!("{number}.dat")).unwrap_or_else(|| panic!("{number} is in the library"));
            assert!(
                close(&shape.body.min, min, *tolerance) && close(&shape.body.max, max, *tolerance),
                "{number}: body {:?} .. {:?}",
                shape.body.min,
                shape.body.max
            );
            match studs {
                Some((min, max)) => assert!(
                    close(&shape.studs.min, min, *tolerance) && close(&shape.studs.max, max, *tolerance),
                    "{number}: studs {:?} .. {:?}",
                    shape.studs.min,
                    shape.studs.max
                ),
                None => assert!(shape.studs.is_empty(), "{number}: studs {:?}", shape.studs),
            }
        }
        assert!(table.len() >= 15);
    }

    #[test]
    fn only_male_top_studs_leave_the_body() {
        for key in [
            "stud.dat",
            "stud2.dat",
            "stud2a.dat",
            "stud10.dat",
            "stud15.dat",
            "stug-2x2.dat",
            "stug2-1x4.dat",
            "stug10-2x2.dat",
        ] {
            assert!(is_top_stud(key), "{key}");
        }
        for key in [
            "stud3.dat",
            "stud4.dat",
            "stud4a.dat",
            "stud12.dat",
            "stud2s.dat",
            "studxa.dat",
            "stug3-1x2.dat",
            "stug4-2x2.dat",
            "studio.dat",
            "stug-.dat",
            "3001.dat",
        ] {
            assert!(!is_top_stud(key), "{key}");
        }
    }

    #[test]
    fn moved_to_alias_is_followed() {
        let Some(mut library) = shared_library() else { return };
        let alias = library.shape("3023.dat").expect("3023 is an alias");
        assert_eq!(alias.moved_to.as_deref(), Some("3023b"));
        let target = library.shape("3023b.dat").expect("3023b");
        assert_eq!(alias.body, target.body);
        assert!(library.shape("no-such-part.dat").is_none());
    }

    #[test]
    fn a_part_that_references_itself_does_not_hang() {
        let mut library = Library::new(None);
        let mut diagnostics = Vec::new();
        let text =
            "0 Loop\n0 !LDRAW_ORG Unofficial_Part\n3 16 0 0 0 1 0 0 0 1 0\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 loop.dat\n";
        let file = read::read(FileId(0), "loop.dat", text, &mut diagnostics).remove(0);
        library.embed(file);
        let shape = library.shape("loop.dat").expect("its own geometry");
        assert_eq!(shape.body.max, Vector3::new(1.0, 1.0, 0.0));
    }

    #[test]
    fn solid_bodies_leave_room_where_parts_do() {
        let Some(library) = shared_library() else { return };
        let mut library = library.with_body(LdrawBody::Solid);
        let inside =
            |boxes: &[Extent], p: [f64; 3]| boxes.iter().any(|b| (0..3).all(|a| b.min[a] <= p[a] && p[a] <= b.max[a]));
        let fill = |boxes: &[Extent], e: &Extent| {
            boxes.iter().map(|b| (b.max - b.min).product()).sum::<f64>() / (e.max - e.min).product()
        };
        // A brick's hollow underside is body, and a round plate fills its box: one box each.
        for key in ["3001.dat", "3020.dat", "6141.dat", "3941.dat"] {
            let body = library.shape(key).unwrap().body;
            assert_eq!(&*library.solid(key).unwrap(), &[body], "{key}");
        }
        // The wheel holder's wheels turn beside its arms, under the plate's edge.
        let holder = library.solid("6157.dat").unwrap();
        let extent = library.shape("6157.dat").unwrap().body;
        assert!(holder.len() > 1 && fill(&holder, &extent) < 0.6, "{holder:?}");
        assert!(!inside(&holder, [38.0, 4.0, 16.0]) && !inside(&holder, [-38.0, 14.0, -16.0]));
        // Above a slope is room; below it, body (LDraw's y points down).
        let slope = library.solid("3039.dat").unwrap();
        assert!(!inside(&slope, [0.0, 2.0, -28.0]) && inside(&slope, [0.0, 22.0, -28.0]));
        assert!(inside(&slope, [0.0, 2.0, 5.0]));
    }
}
