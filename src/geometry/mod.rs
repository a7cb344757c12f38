//! Stage 4: shapes in space. Every part instance becomes a collision body in its
//! assembly's frame; every grasp of a part becomes the tool's volume at that grasp, swept
//! along its approach; supports, overlaps and floating parts are found with a spatial
//! index, never by testing all pairs.
//!
//! Frames: each assembly is built in its own frame (a subassembly on its build fixture),
//! whose z = 0 plane is the surface it is built on. Poses here are `assembly_T_*`.

pub mod connect;
mod dropped;
mod index;
mod orientation;
mod swept;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::SharedShape;
use rayon::prelude::*;
use std::collections::HashMap;

pub use connect::{DOWN_TOLERANCE, Join, POSITION_TOLERANCE, direction_words};
pub use dropped::{Dropped, Reach, Stretch, Unusable, never_usable};
pub use index::{GridIndex, UnionFind};
pub use orientation::Orientation;

use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::model::*;
use crate::source::{Span, World};

/// Surfaces closer than this touch; only deeper intersections are collisions. LEGO
/// bodies are 0.2 mm undersize, so neighbours on the grid are 0.2 mm apart.
pub const TOLERANCE: f64 = 5e-5;

/// A part that no joint holds and that rests on nothing is held by contact with the
/// parts its body comes this close to (one LDraw unit): a clip on a bar, a hinge, a
/// figure in a seat, connections asmc does not model. It goes in from above, after one
/// of them.
pub const CONTACT_GAP: f64 = 4e-4;

/// How far above the base of a stud it does not join a part may rest on it: a stud
/// stands 1.6 mm above its part's body (a tyre resting on a baseplate's studs).
pub const STUD_REACH: f64 = 1.8e-3;

/// A stud's radius: a part rests on a stud whose top reaches under its footprint.
pub const STUD_RADIUS: f64 = 2.4e-3;

/// A convex primitive placed in an assembly frame.
#[derive(Clone)]
pub struct Primitive {
    pub pose: Isometry3<f64>,
    pub shape: SharedShape,
}

/// A union of primitives with its bounds.
#[derive(Clone)]
pub struct Volume {
    pub primitives: Vec<Primitive>,
    pub aabb: Aabb,
    /// Per primitive: its bounds, and whether it is a box square to the axes (then its
    /// bounds are the box itself, and two such boxes meet exactly when their bounds do).
    bounds: Vec<(Aabb, bool)>,
}

impl Volume {
    fn new(primitives: Vec<Primitive>) -> Volume {
        let mut aabb = empty_aabb();
        let mut bounds = Vec::with_capacity(primitives.len());
        for p in &primitives {
            let b = p.shape.compute_aabb(&p.pose);
            let own = Aabb { min: b.mins.coords, max: b.maxs.coords };
            aabb.min = aabb.min.inf(&own.min);
            aabb.max = aabb.max.sup(&own.max);
            let square = p.shape.as_cuboid().is_some() && square_to_axes(&p.pose.rotation);
            bounds.push((own, square));
        }
        Volume { primitives, aabb, bounds }
    }

    /// Whether the two volumes share more than a touching contact.
    pub fn intersects(&self, other: &Volume) -> bool {
        if !index::overlaps(&self.aabb, &other.aabb) {
            return false;
        }
        // Only the primitives within the other's bounds can meet it: a part of many boxes
        // usually has few near another part.
        let mine = self.primitives.iter().zip(&self.bounds);
        mine.filter(|(_, (a_box, _))| index::overlaps(a_box, &other.aabb)).any(|(a, (a_box, a_square))| {
            other.primitives.iter().zip(&other.bounds).any(|(b, (b_box, b_square))| {
                index::overlaps(a_box, b_box)
                    && ((*a_square && *b_square)
                        || intersection_test(&a.pose, &*a.shape, &b.pose, &*b.shape).unwrap_or(true))
            })
        })
    }

    /// Whether the two volumes come within `gap` of each other (or intersect).
    pub fn within(&self, other: &Volume, gap: f64) -> bool {
        self.distance_below(other, gap) <= gap
    }

    /// The distance between the two volumes' surfaces (0 where they intersect).
    pub fn distance(&self, other: &Volume) -> f64 {
        self.distance_below(other, f64::INFINITY)
    }

    /// The distance where it is at most `limit`, else some value above `limit`.
    fn distance_below(&self, other: &Volume, limit: f64) -> f64 {
        let mut best = box_gap(&self.aabb, &other.aabb);
        if best > limit {
            return best;
        }
        best = f64::INFINITY;
        for (a, (a_box, _)) in self.primitives.iter().zip(&self.bounds) {
            for (b, (b_box, _)) in other.primitives.iter().zip(&other.bounds) {
                if box_gap(a_box, b_box) >= best.min(limit + f64::EPSILON) {
                    continue;
                }
                let d = shape_distance(a, b, best.min(limit));
                best = best.min(d);
                if best <= limit && limit.is_finite() {
                    return best;
                }
            }
        }
        best
    }
}

/// The distance between two primitives where it is below `limit` (infinite for any
/// limit), else infinity. Through closest points: parry's `distance` overestimates the gap
/// between two cuboids, by an amount that depends on the argument order (parry issue 431).
fn shape_distance(a: &Primitive, b: &Primitive, limit: f64) -> f64 {
    use parry3d_f64::query::{ClosestPoints, closest_points};
    let margin = if limit.is_finite() { limit } else { f64::MAX };
    match closest_points(&a.pose, &*a.shape, &b.pose, &*b.shape, margin) {
        Ok(ClosestPoints::Intersecting) | Err(_) => 0.0,
        Ok(ClosestPoints::WithinMargin(p, q)) => (p - q).norm(),
        Ok(ClosestPoints::Disjoint) => f64::INFINITY,
    }
}

/// A rotation that maps each axis onto an axis (quarter turns and half turns).
fn square_to_axes(rotation: &UnitQuaternion<f64>) -> bool {
    let m = rotation.to_rotation_matrix();
    m.matrix().iter().all(|v| v.abs() < 1e-12 || (v.abs() - 1.0).abs() < 1e-12)
}

fn empty_aabb() -> Aabb {
    Aabb { min: Vector3::repeat(f64::INFINITY), max: Vector3::repeat(f64::NEG_INFINITY) }
}

/// One way to hold a part, with the space the tool sweeps.
#[derive(Clone)]
pub struct GraspOption {
    pub grasp: GraspId,
    /// The tool at the grasp, swept along the approach, in the assembly frame.
    pub volume: Volume,
    /// `assembly_T_tcp` at the placed pose.
    pub tcp: Pose,
    /// Distance between the fingers (0 for a press).
    pub opening: f64,
    /// Direction the part moves while placed, in the assembly frame.
    pub approach: Vector3<f64>,
    /// Where the tool touches the part: two finger contacts, or one point on top.
    pub contacts: Vec<Point3<f64>>,
}

/// A part (or a placed subassembly, as one rigid unit) in its assembly.
pub struct Placed {
    pub instance: usize,
    /// The collision body, shrunk by [`TOLERANCE`].
    pub body: Volume,
    /// Bounds of the body, unshrunk, in the assembly frame.
    pub bounds: Aabb,
    /// Bounds of the body in its own frame (the part's, or the subassembly's).
    pub local_bounds: Aabb,
    /// The body swept up along its insertion (straight down) over the approach distance.
    pub sweep: Volume,
    pub grasps: Vec<GraspOption>,
    pub dropped: Vec<(GraspId, Dropped)>,
    /// Rests on the build surface.
    pub on_base: bool,
    /// Instances this one rests on.
    pub supporters: Vec<usize>,
    /// In an interlocking assembly, the instances whose bodies overlap this one's: the
    /// model joins them (a clip, a hinge, a slope on studs), so each may hold the other
    /// and neither blocks the other's insertion.
    pub connected: Vec<usize>,
    /// Where no joint holds it and it rests on nothing: the parts it touches (within
    /// [`CONTACT_GAP`]), which hold it by contact (they are its supporters too).
    pub touching: Vec<usize>,
    /// Its connections to other parts (a stud in a socket, a pin in a hole): each partner
    /// holds it once placed. Sorted by partner.
    pub joins: Vec<Join>,
}

impl Placed {
    /// Whether one of its joints with `other` goes down: the tool can make the
    /// connection once `other` is in place. A pin or axle open at both ends joins either
    /// way, and one way is enough.
    pub fn joins_down(&self, other: usize) -> bool {
        self.joins.iter().any(|j| j.other == other && j.goes_down())
    }
}

pub struct AssemblyGeometry {
    pub assembly: AssemblyId,
    /// How the assembly sits on its fixture in this view.
    pub orientation: Orientation,
    /// `view_T_assembly`: everything here is in the view frame, which lies on the fixture
    /// where the assembly frame lies upright (identity for [`Orientation::ZUp`]).
    pub turn: Pose,
    /// Indexed like the assembly's instances.
    pub parts: Vec<Placed>,
    /// The parts' bounds, for neighbour queries.
    pub index: GridIndex,
    /// The cell's table and fixtures in this assembly's frame (the root only).
    pub obstacles: Vec<(String, Volume)>,
}

/// Geometry of the root assembly and every subassembly it contains, root first.
pub struct Geometry {
    /// Upright, root first.
    pub assemblies: Vec<AssemblyGeometry>,
    /// The same assemblies turned, where some part joins from below or the side: one view
    /// per orientation in which such a joint goes down.
    pub turned: Vec<AssemblyGeometry>,
    /// Groups of parts that float apart from everything, in assemblies with `floating
    /// settle`, and can be set straight down on the build surface: the driver lowers them
    /// in the model and builds the geometry again (they get no E0702).
    pub settle: Vec<Settle>,
}

/// A group of parts of one assembly held by nothing and touching nothing else, which
/// nothing stops from going straight down onto the build surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Settle {
    pub assembly: AssemblyId,
    /// Its instances, in order.
    pub instances: Vec<usize>,
    /// How far down its lowest underside is from the build surface, metres.
    pub drop: f64,
}

impl AssemblyGeometry {
    /// The bounds of all its parts.
    pub fn bounds(&self) -> Aabb {
        self.parts
            .iter()
            .fold(empty_aabb(), |b, p| Aabb { min: b.min.inf(&p.bounds.min), max: b.max.sup(&p.bounds.max) })
    }
}

impl Geometry {
    /// The assembly upright.
    pub fn get(&self, id: AssemblyId) -> Option<&AssemblyGeometry> {
        self.assemblies.iter().find(|a| a.assembly == id)
    }

    /// The assembly in `orientation`, if that view was built.
    pub fn view(&self, id: AssemblyId, orientation: Orientation) -> Option<&AssemblyGeometry> {
        if orientation == Orientation::ZUp {
            return self.get(id);
        }
        self.turned.iter().find(|a| a.assembly == id && a.orientation == orientation)
    }

    /// The orientations the assembly has views in, upright first.
    pub fn orientations(&self, id: AssemblyId) -> Vec<Orientation> {
        let mut out = vec![Orientation::ZUp];
        out.extend(self.turned.iter().filter(|a| a.assembly == id).map(|a| a.orientation));
        out
    }
}

/// The orientations other than upright that some part may need, in
/// [`Orientation::ALL`]'s order: one in which a joint the tool cannot make upright goes
/// down, for a part whose partner comes in an earlier step, which nothing else holds, or
/// whose joint goes sideways (made from above in neither order). A part that joins upwards
/// a partner of its own step and stands on something else goes in first, upright.
fn turn_candidates(assembly: &Assembly, up: &AssemblyGeometry) -> Vec<Orientation> {
    let mut found: Vec<Orientation> = Vec::new();
    for (i, part) in up.parts.iter().enumerate() {
        let held_otherwise = part.on_base || !part.supporters.is_empty();
        for join in part.joins.iter().filter(|j| !part.joins_down(j.other)) {
            let partner_first = assembly.instances[join.other].step < assembly.instances[i].step;
            let sideways = join.direction.z.abs() < DOWN_TOLERANCE;
            if (partner_first || !held_otherwise || sideways)
                && let Some(o) = Orientation::making(&join.direction)
            {
                found.push(o);
            }
        }
    }
    found.sort();
    found.dedup();
    found
}

/// Builds the geometry of `root` and its subassemblies, reporting overlapping and
/// floating parts and meshes that cannot be read.
pub fn build(model: &Model, root: AssemblyId, world: &dyn World, diagnostics: &mut Diagnostics) -> Geometry {
    let mut order = vec![root];
    let mut i = 0;
    while i < order.len() {
        for instance in &model.assembly(order[i]).instances {
            if let InstanceKind::Subassembly(s) = instance.kind
                && !order.contains(&s)
            {
                order.push(s);
            }
        }
        i += 1;
    }
    let mut bodies = Bodies::read(model, world, root, &order, diagnostics);
    let assemblies: Vec<AssemblyGeometry> = bodies
        .build_all(&order.iter().map(|&a| (a, Orientation::ZUp, Pose::identity())).collect::<Vec<_>>(), diagnostics);
    // Also every way the subassembly goes into a view of its parent (built before it), at
    // a slant too: its build may end that way, or the station turn it so, before it is
    // placed.
    let mut wanted: Vec<(AssemblyId, Orientation, Pose)> = Vec::new();
    for (k, up) in assemblies.iter().enumerate() {
        let a = up.assembly;
        let mut ways = turn_candidates(model.assembly(a), up);
        let parents = assemblies[..k].iter().map(|g| (g.assembly, g.turn)).chain(wanted.iter().map(|w| (w.0, w.2)));
        for o in ways_into(model, a, parents) {
            if o != Orientation::ZUp && !ways.contains(&o) {
                ways.push(o);
            }
        }
        let bounds = up.bounds();
        wanted.extend(ways.into_iter().map(|o| (a, o, o.placement(&bounds))));
    }
    let turned = bodies.build_all(&wanted, diagnostics);
    Geometry { assemblies, turned, settle: bodies.settle }
}

/// Every body the views of some assemblies need, read once (meshes through the world), so
/// that the views can then be built each on its own, in parallel.
struct Bodies<'a> {
    model: &'a Model,
    root: AssemblyId,
    local: HashMap<PartTypeId, Local>,
    sub_local: HashMap<AssemblyId, Local>,
    root_obstacles: Vec<(String, Volume)>,
    /// The floating groups the upright views found, in the views' order.
    settle: Vec<Settle>,
}

impl<'a> Bodies<'a> {
    fn read(
        model: &'a Model,
        world: &dyn World,
        root: AssemblyId,
        assemblies: &[AssemblyId],
        diagnostics: &mut Diagnostics,
    ) -> Bodies<'a> {
        let mut reader = Builder::new(model, Some(world), diagnostics);
        for &a in assemblies {
            for instance in &model.assembly(a).instances {
                reader.instance_local(&instance.kind);
            }
        }
        let root_obstacles = reader.obstacles(root);
        Bodies {
            model,
            root,
            local: reader.local.into_owned(),
            sub_local: reader.sub_local.into_owned(),
            root_obstacles,
            settle: Vec::new(),
        }
    }

    /// The views `wanted` names, in its order, with what they report (in that order).
    fn build_all(
        &mut self,
        wanted: &[(AssemblyId, Orientation, Pose)],
        diagnostics: &mut Diagnostics,
    ) -> Vec<AssemblyGeometry> {
        let (model, root, local, sub_local, obstacles) =
            (self.model, self.root, &self.local, &self.sub_local, &self.root_obstacles);
        let built: Vec<(AssemblyGeometry, Diagnostics, Vec<Settle>)> = wanted
            .par_iter()
            .map(|&(a, o, turn)| {
                let mut reported = Diagnostics::default();
                let mut builder = Builder {
                    model,
                    world: None,
                    local: std::borrow::Cow::Borrowed(local),
                    sub_local: std::borrow::Cow::Borrowed(sub_local),
                    diagnostics: &mut reported,
                    settle: Vec::new(),
                    obstacles,
                };
                let view = builder.assembly(a, a == root, o, turn);
                let settle = std::mem::take(&mut builder.settle);
                (view, reported, settle)
            })
            .collect();
        built
            .into_iter()
            .map(|(view, reported, settle)| {
                diagnostics.extend(reported);
                self.settle.extend(settle);
                view
            })
            .collect()
    }
}

/// Adds to `geometry` every view it lacks, of every assembly, and says whether it added
/// any. The views [`build`] makes are those some joint calls for; where they build no
/// order, what a part's insertion hits (not only how it joins) may call for any turn, and
/// a joint at a slant calls for the assembly tilted until it goes straight down.
pub fn turn_every_way(model: &Model, world: &dyn World, geometry: &mut Geometry) -> bool {
    turn_every_way_of(model, world, geometry, None)
}

/// [`turn_every_way`] for the assemblies `only` names (all, without it), and for their
/// subassemblies each way it goes into one of the new views: an assembly that builds in
/// the views it has needs no others, and building a view is most of what turning costs.
pub fn turn_every_way_of(
    model: &Model,
    world: &dyn World,
    geometry: &mut Geometry,
    only: Option<&[AssemblyId]>,
) -> bool {
    let Some(root) = geometry.assemblies.first().map(|a| a.assembly) else { return false };
    // Which views to add, each with its turn: what a parent's new view calls for in its
    // subassemblies depends only on the parent's turn, so all are known before any is built.
    let mut wanted: Vec<(AssemblyId, Orientation, Pose)> = Vec::new();
    let mut taken: std::collections::HashSet<(AssemblyId, Orientation)> = Default::default();
    for up in &geometry.assemblies {
        let a = up.assembly;
        let bounds = up.bounds();
        let every_way = only.is_none_or(|only| only.contains(&a));
        let mut ways: Vec<Orientation> =
            if every_way { Orientation::ALL.into_iter().chain(tilts(up)).collect() } else { Vec::new() };
        // And every way it goes into a view of its parent, the new views too (parents come
        // first): the station turns it so before it is placed. (The views [`build`] made
        // have theirs already.)
        let existing = geometry.assemblies.iter().chain(&geometry.turned).map(|g| (g.assembly, g.turn));
        let new = wanted.iter().map(|(parent, _, turn)| (*parent, *turn));
        let parents: Vec<(AssemblyId, Pose)> = if every_way { existing.chain(new).collect() } else { new.collect() };
        for o in ways_into(model, a, parents) {
            if !ways.contains(&o) {
                ways.push(o);
            }
        }
        for o in ways {
            if geometry.view(a, o).is_none() && taken.insert((a, o)) {
                wanted.push((a, o, o.placement(&bounds)));
            }
        }
    }
    if wanted.is_empty() {
        return false;
    }
    // What the views would report was reported upright.
    let mut unreported = Diagnostics::default();
    let wanted_assemblies: Vec<AssemblyId> = wanted.iter().map(|w| w.0).collect();
    let mut bodies = Bodies::read(model, world, root, &wanted_assemblies, &mut unreported);
    let added = bodies.build_all(&wanted, &mut unreported);
    geometry.turned.extend(added);
    true
}

/// How subassembly `a` sits in each view of a parent (`(parent, turn)`) that places it, in
/// the parents' order.
fn ways_into(model: &Model, a: AssemblyId, parents: impl IntoIterator<Item = (AssemblyId, Pose)>) -> Vec<Orientation> {
    let mut out = Vec::new();
    for (parent, turn) in parents {
        for instance in &model.assembly(parent).instances {
            if instance.kind == InstanceKind::Subassembly(a) {
                let o = Orientation::of_any_placement(&(turn * instance.pose));
                if !out.contains(&o) {
                    out.push(o);
                }
            }
        }
    }
    out
}

/// At most this many tilted views of one assembly.
const MAX_TILTS: usize = 8;

/// The tilted orientations in which a joint at a slant goes straight down, in the order
/// the parts come in the assembly; directions within about a degree of one already taken
/// share its view.
fn tilts(up: &AssemblyGeometry) -> Vec<Orientation> {
    let mut out: Vec<Orientation> = Vec::new();
    for join in up.parts.iter().flat_map(|p| &p.joins) {
        let way = Orientation::with_up(&-join.direction);
        if matches!(way, Orientation::Tilted { .. })
            && !out.iter().any(|o| o.up().dot(&way.up()) > SAME_TILT)
            && out.len() < MAX_TILTS
        {
            out.push(way);
        }
    }
    out
}

/// The cosine of about a degree.
const SAME_TILT: f64 = 0.99985;

/// A body in its own frame: primitives and bounds.
#[derive(Clone)]
struct Local {
    primitives: Vec<Primitive>,
    bounds: Aabb,
    /// Every connector of the part, or of the subassembly's parts, in its frame.
    connectors: Vec<Connector>,
}

struct Builder<'a> {
    model: &'a Model,
    /// Where meshes are read; none where every body was read before (views built in
    /// parallel).
    world: Option<&'a dyn World>,
    local: std::borrow::Cow<'a, HashMap<PartTypeId, Local>>,
    sub_local: std::borrow::Cow<'a, HashMap<AssemblyId, Local>>,
    diagnostics: &'a mut Diagnostics,
    /// The floating groups `floating settle` sets down, found upright.
    settle: Vec<Settle>,
    /// The root's obstacles, made before the views ([`Bodies::read`]).
    obstacles: &'a [(String, Volume)],
}

impl<'a> Builder<'a> {
    fn new(model: &'a Model, world: Option<&'a dyn World>, diagnostics: &'a mut Diagnostics) -> Builder<'a> {
        Builder {
            model,
            world,
            local: std::borrow::Cow::Owned(HashMap::new()),
            sub_local: std::borrow::Cow::Owned(HashMap::new()),
            diagnostics,
            settle: Vec::new(),
            obstacles: &[],
        }
    }

    fn part_local(&mut self, id: PartTypeId) -> Local {
        if let Some(local) = self.local.get(&id) {
            return local.clone();
        }
        let part = self.model.part_type(id);
        let mut primitives = Vec::new();
        for solid in &part.body {
            if let Some(p) = self.primitive(solid, part.span) {
                primitives.push(p);
            }
        }
        let local = Local { bounds: part.bounds, primitives, connectors: part.connectors.clone() };
        self.local.to_mut().insert(id, local.clone());
        local
    }

    fn sub_local(&mut self, id: AssemblyId) -> Local {
        if let Some(local) = self.sub_local.get(&id) {
            return local.clone();
        }
        let mut primitives = Vec::new();
        let mut bounds = empty_aabb();
        let mut connectors = Vec::new();
        for instance in &self.model.assembly(id).instances {
            let inner = self.instance_local(&instance.kind);
            connectors.extend(inner.connectors.iter().map(|c| Connector { pose: instance.pose * c.pose, ..*c }));
            let b = transformed_bounds(&inner.bounds, &instance.pose);
            bounds.min = bounds.min.inf(&b.min);
            bounds.max = bounds.max.sup(&b.max);
            primitives.extend(
                inner.primitives.into_iter().map(|p| Primitive { pose: instance.pose * p.pose, shape: p.shape }),
            );
        }
        let local = Local { bounds, primitives, connectors };
        self.sub_local.to_mut().insert(id, local.clone());
        local
    }

    fn instance_local(&mut self, kind: &InstanceKind) -> Local {
        match kind {
            InstanceKind::Part(t) => self.part_local(*t),
            InstanceKind::Subassembly(a) => self.sub_local(*a),
        }
    }

    /// A model solid as a parry shape, shrunk by the tolerance.
    fn primitive(&mut self, solid: &Solid, span: Span) -> Option<Primitive> {
        let shrink = |v: f64| (v - TOLERANCE).max(TOLERANCE / 2.0);
        let shape = match &solid.shape {
            Shape::Cuboid { half_extents } => {
                SharedShape::cuboid(shrink(half_extents.x), shrink(half_extents.y), shrink(half_extents.z))
            }
            Shape::Sphere { radius } => SharedShape::ball(shrink(*radius)),
            Shape::Cylinder { radius, half_height } => {
                // parry's cylinders run along y; ours along z.
                let along_z = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
                let shape = SharedShape::cylinder(shrink(*half_height), shrink(*radius));
                return Some(Primitive {
                    pose: solid.pose * Isometry3::from_parts(Translation3::identity(), along_z),
                    shape,
                });
            }
            Shape::Hull { points } => {
                // Shrunk towards its centre by the tolerance, as boxes are.
                let centre = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / points.len().max(1) as f64;
                let shrunk: Vec<Point3<f64>> = points
                    .iter()
                    .map(|p| {
                        let d = p.coords - centre;
                        let n = d.norm();
                        Point3::from(if n > TOLERANCE { centre + d * ((n - TOLERANCE) / n) } else { p.coords })
                    })
                    .collect();
                // The checker made sure the points span a volume.
                SharedShape::convex_hull(&shrunk)?
            }
            Shape::Mesh { path, scale } => {
                let Some(world) = self.world else {
                    debug_assert!(false, "a mesh read while building views in parallel");
                    self.mesh_error(span, path, "it was not read before the views were built");
                    return None;
                };
                let points = match world.read_bytes(path).map(|bytes| crate::mesh::mesh_points(path, &bytes)) {
                    Ok(Ok(points)) => points,
                    Ok(Err(error)) => {
                        self.mesh_error(span, path, &error);
                        return None;
                    }
                    Err(error) => {
                        self.mesh_error(span, path, &error.to_string());
                        return None;
                    }
                };
                let points: Vec<Point3<f64>> = points.iter().map(|p| Point3::from(p.coords * *scale)).collect();
                match SharedShape::convex_hull(&points) {
                    Some(shape) => shape,
                    None => {
                        self.mesh_error(span, path, "its points are all in one plane");
                        return None;
                    }
                }
            }
        };
        Some(Primitive { pose: solid.pose, shape })
    }

    fn mesh_error(&mut self, span: Span, path: &std::path::Path, error: &str) {
        self.diagnostics.push(
            Diagnostic::new(Code::FileNotFound, span, format!("cannot use mesh `{}`: {error}", path.display()))
                .label("this part's mesh")
                .help("meshes are STL files (binary or ASCII), in metres unless `scale` says otherwise"),
        );
    }

    /// The assembly's geometry in the view `turn` (`view_T_assembly`) puts it in; only the
    /// upright view reports what it finds wrong.
    fn assembly(&mut self, id: AssemblyId, is_root: bool, orientation: Orientation, turn: Pose) -> AssemblyGeometry {
        let model = self.model;
        let quiet = orientation != Orientation::ZUp;
        let assembly = model.assembly(id);
        let grasp_ids: Vec<GraspId> = match model.root.and_then(|r| model.assembly(r).placement) {
            Some((cell, _)) => model.cell(cell).grasps.clone(),
            None => Vec::new(),
        };
        let obstacles = if is_root { self.obstacles.to_vec() } else { Vec::new() };
        let mut parts: Vec<Placed> = Vec::with_capacity(assembly.instances.len());
        let mut connectors = Vec::new();
        for (i, instance) in assembly.instances.iter().enumerate() {
            let local = self.instance_local(&instance.kind);
            let instance_pose = turn * instance.pose;
            connectors.extend(local.connectors.iter().map(|c| connect::Placed::new(i, &instance_pose, c)));
            let primitives: Vec<Primitive> = local
                .primitives
                .iter()
                .map(|p| Primitive { pose: instance_pose * p.pose, shape: p.shape.clone() })
                .collect();
            let body = Volume::new(primitives);
            let bounds = transformed_bounds(&local.bounds, &instance_pose);
            let distance = grasp_ids.iter().map(|g| model.grasp(*g).distance).fold(0.0, f64::max);
            // The body itself swept, not its box: a subassembly's box (an axle with its
            // wheels) takes in the parts it goes between.
            let down = Vector3::new(0.0, 0.0, -1.0);
            let sweep = if body.primitives.len() <= 1 {
                sweep_box(&local.bounds, &instance_pose, &down, distance)
            } else {
                let pieces = body.primitives.iter().flat_map(|p| {
                    sweep_solid(&(Pose::identity(), p.shape.clone()), &p.pose, &down, distance).primitives
                });
                Volume::new(pieces.collect())
            };
            let part_type = match instance.kind {
                InstanceKind::Part(t) => Some(t),
                InstanceKind::Subassembly(_) => None,
            };
            let mut grasps = Vec::new();
            let mut dropped = Vec::new();
            for &g in &grasp_ids {
                let grasp = model.grasp(g);
                if let (Some(parts), Some(t)) = (&grasp.parts, part_type)
                    && !parts.contains(&t)
                {
                    continue;
                }
                let (grasp_bounds, grasp_pose) =
                    grasp_frame(assembly.interlocking || quiet, &local.bounds, &instance_pose);
                match grasp_option(model, g, &grasp_bounds, &grasp_pose) {
                    Ok(option) => match obstacles.iter().find(|(_, v)| v.intersects(&option.volume)) {
                        Some((name, _)) => dropped.push((g, Dropped::HitsObstacle { name: name.clone() })),
                        None if option.volume.aabb.min.z < -TOLERANCE => {
                            dropped.push((g, Dropped::HitsObstacle { name: "the build surface".to_string() }))
                        }
                        // A palm deeper than the fingers are long, or a tool from a URDF
                        // whose links reach past its TCP: it would hold the part from inside.
                        None if option.volume.intersects(&body) => dropped.push((g, Dropped::IntoHeldPart)),
                        None => grasps.push(option),
                    },
                    Err(reason) => dropped.push((g, reason)),
                }
            }
            let on_base = bounds.min.z.abs() <= 2.0 * TOLERANCE;
            let local_bounds = local.bounds;
            parts.push(Placed {
                instance: i,
                body,
                bounds,
                local_bounds,
                sweep,
                grasps,
                dropped,
                on_base,
                supporters: Vec::new(),
                connected: Vec::new(),
                touching: Vec::new(),
                joins: Vec::new(),
            });
        }
        for (part, joins) in parts.iter_mut().zip(connect::joins(assembly.instances.len(), &connectors)) {
            part.joins = joins;
        }
        if assembly.interlocking {
            let bottoms: Vec<f64> = parts.iter().map(|p| p.bounds.min.z).collect();
            for (part, floor) in parts.iter_mut().zip(build_floor(assembly, &bottoms)) {
                part.on_base = part.bounds.min.z <= floor + 2.0 * TOLERANCE;
            }
        }
        let index = GridIndex::new(parts.iter().map(|p| p.bounds).collect());
        self.supports_and_overlaps(assembly, &mut parts, &index, &obstacles, &connectors, quiet);
        if !quiet {
            self.report_floating(id, assembly, &parts, &index, &connectors);
        }
        AssemblyGeometry { assembly: id, orientation, turn, parts, index, obstacles }
    }

    /// The cell's table and fixtures in the root assembly's frame.
    fn obstacles(&mut self, root: AssemblyId) -> Vec<(String, Volume)> {
        let Some((cell, cell_t_assembly)) = self.model.assembly(root).placement else { return Vec::new() };
        let assembly_t_cell = cell_t_assembly.inverse();
        let cell = self.model.cell(cell);
        let mut out = Vec::new();
        for obstacle in cell.table.iter().chain(cell.fixtures.iter()) {
            if let Some(p) = self.primitive(&obstacle.solid, obstacle.span) {
                let placed = Primitive { pose: assembly_t_cell * p.pose, shape: p.shape };
                out.push((obstacle.name.clone(), Volume::new(vec![placed])));
            }
        }
        out
    }

    fn supports_and_overlaps(
        &mut self,
        assembly: &Assembly,
        parts: &mut [Placed],
        index: &GridIndex,
        obstacles: &[(String, Volume)],
        connectors: &[connect::Placed],
        quiet: bool,
    ) {
        let mut overlaps = UnionFind::new(parts.len());
        // Each part's studs pointing up, gathered only if some part needs them.
        let count = parts.len();
        let studs_up = std::cell::OnceCell::new();
        let studs_up = || {
            studs_up.get_or_init(|| {
                let mut studs: Vec<Vec<Point3<f64>>> = vec![Vec::new(); count];
                let up =
                    connectors.iter().filter(|c| c.kind == ConnectorKind::Stud && c.axis.z >= connect::AXIS_TOLERANCE);
                for c in up {
                    studs[c.instance].push(c.origin);
                }
                studs
            })
        };
        // The parts `b` touches (within [`CONTACT_GAP`], or standing on their studs).
        let contacts = |parts: &[Placed], b: usize| {
            let bounds = parts[b].bounds;
            let mut reach = grown(&bounds, CONTACT_GAP);
            reach.min.z = bounds.min.z - STUD_REACH;
            let on_studs = |a: usize| {
                studs_up()[a].iter().any(|s| {
                    (bounds.min.x - STUD_RADIUS..=bounds.max.x + STUD_RADIUS).contains(&s.x)
                        && (bounds.min.y - STUD_RADIUS..=bounds.max.y + STUD_RADIUS).contains(&s.y)
                        && (bounds.min.z - STUD_REACH..=bounds.min.z + 2.0 * TOLERANCE).contains(&s.z)
                })
            };
            let mut touching: Vec<usize> = index
                .query(&reach)
                .into_iter()
                .filter(|&a| a != b && (on_studs(a) || parts[a].body.within(&parts[b].body, CONTACT_GAP)))
                .collect();
            touching.sort_unstable();
            touching
        };
        for b in 0..parts.len() {
            let probe = support_probe(&parts[b].bounds, &parts[b].body);
            let mut supporters = Vec::new();
            for a in index.query(&probe.aabb) {
                if a != b
                    && parts[a].bounds.max.z <= parts[b].bounds.min.z + TOLERANCE
                    && probe.intersects(&parts[a].body)
                {
                    supporters.push(a);
                }
            }
            let mut connected = Vec::new();
            for a in index.query(&parts[b].bounds) {
                if a != b && assembly.interlocking && parts[a].body.intersects(&parts[b].body) {
                    connected.push(a);
                    if !supporters.contains(&a) {
                        supporters.push(a);
                    }
                }
            }
            // A part its connectors join holds it once placed, where the tool, which comes
            // from above, makes the joint: moving down.
            for join in &parts[b].joins {
                if join.goes_down() && !supporters.contains(&join.other) {
                    supporters.push(join.other);
                }
            }
            // Held by nothing asmc models: by contact with what it touches.
            let mut touching = Vec::new();
            if supporters.is_empty() && parts[b].joins.is_empty() && !parts[b].on_base {
                touching = contacts(parts, b);
                supporters.clone_from(&touching);
            }
            supporters.sort_unstable();
            parts[b].supporters = supporters;
            parts[b].touching = touching;
            parts[b].connected = connected;
            if !assembly.interlocking {
                for a in index.query(&parts[b].bounds) {
                    if a > b && parts[a].body.intersects(&parts[b].body) {
                        overlaps.union(a, b);
                    }
                }
            }
            for (name, volume) in obstacles {
                if !quiet && name != "table" && volume.intersects(&parts[b].body) {
                    let ib = &assembly.instances[b];
                    self.diagnostics.push(
                        Diagnostic::new(
                            Code::PartsOverlap,
                            ib.span,
                            format!("`{}` overlaps the cell's `{name}`", ib.name),
                        )
                        .label(format!("`{}`", ib.name))
                        .help("move the part or the fixture"),
                    );
                }
            }
        }
        // Parts that hold only one another (a brick in an open hole, held only by the tile
        // on its studs) are held, as a lone part is, by what they touch.
        loop {
            let held = held_parts(parts, &held_up(parts));
            let mut more = false;
            for b in 0..parts.len() {
                if held[b] || !parts[b].touching.is_empty() {
                    continue;
                }
                let touching = contacts(parts, b);
                if touching.is_empty() {
                    continue;
                }
                let part = &mut parts[b];
                part.supporters.extend(&touching);
                part.supporters.sort_unstable();
                part.supporters.dedup();
                part.touching = touching;
                more = true;
            }
            if !more {
                break;
            }
        }
        if !quiet {
            self.report_overlaps(assembly, overlaps);
        }
    }

    /// One E0702 per group of parts held by nothing (no joint, nothing under them, not on
    /// the build surface) that touch one another: a wing hung on connectors asmc does not
    /// model is one cause, not one per part. It names the nearest part outside the group
    /// and the gap to it, and the nearest connector that almost mates. (A part that only
    /// joins sideways or from below is held, but not upright: the sequencer names it.)
    fn report_floating(
        &mut self,
        id: AssemblyId,
        assembly: &Assembly,
        parts: &[Placed],
        index: &GridIndex,
        connectors: &[connect::Placed],
    ) {
        const NAMED: usize = 4;
        let held_up = held_up(parts);
        let held = held_parts(parts, &held_up);
        let floating: Vec<usize> = (0..parts.len()).filter(|&b| !held[b]).collect();
        if floating.is_empty() {
            return;
        }
        let mut groups = UnionFind::new(parts.len());
        for &b in &floating {
            let near = index.query(&grown(&parts[b].bounds, TOLERANCE * 4.0));
            for a in held_up[b].iter().copied().chain(near) {
                if a != b && !held[a] {
                    groups.union(a, b);
                }
            }
        }
        let is_floating = |i: usize| floating.binary_search(&i).is_ok();
        let mut by_instance: HashMap<usize, Vec<&connect::Placed>> = HashMap::new();
        for c in connectors {
            by_instance.entry(c.instance).or_default().push(c);
        }
        for group in groups.groups().into_iter().filter(|g| is_floating(g[0])) {
            let bottom = group.iter().map(|&b| parts[b].bounds.min.z).fold(f64::INFINITY, f64::min);
            if assembly.settle_floating && bottom > 0.0 && falls_clear(parts, index, &group, bottom) {
                self.settle.push(Settle { assembly: id, instances: group, drop: bottom });
                continue;
            }
            let first = group[0];
            let ib = &assembly.instances[first];
            let message = if group.len() == 1 {
                format!("`{}` rests on nothing", ib.name)
            } else {
                format!(
                    "{} parts rest on nothing: `{}` and {} more, which hold only one another",
                    group.len(),
                    ib.name,
                    group.len() - 1
                )
            };
            let in_group = |i: usize| group.contains(&i);
            let bottom = parts[first].bounds.min.z;
            let holds_one = |b: usize| held_up[b].iter().any(|&a| in_group(a));
            let mut label = if group.iter().any(|&b| holds_one(b)) {
                format!(
                    "its underside is {:.1} mm up; nothing outside these {} parts holds them",
                    bottom * 1e3,
                    group.len()
                )
            } else {
                format!("its underside is {:.1} mm up, and nothing joins it", bottom * 1e3)
            };
            if let Some((other, gap)) = nearest_outside(parts, index, &group, &in_group) {
                label.push_str(&format!("; nearest: `{}`, {:.1} mm away", assembly.instances[other].name, gap * 1e3));
            }
            let mut d = Diagnostic::new(Code::PartFloats, ib.span, message).label(label);
            for &other in group.iter().skip(1).take(NAMED) {
                d = d.with_secondary(assembly.instances[other].span, format!("`{}`", assembly.instances[other].name));
            }
            let miss = group
                .iter()
                .filter_map(|&g| near_miss(g, &by_instance, index, parts, &in_group))
                .min_by(|a, b| a.3.total_cmp(&b.3));
            let help = match miss {
                Some((mine, theirs, other, distance, me)) => format!(
                    "the closest joint misses: a {} of `{}` is {:.2} mm from a {} of `{}` (joints meet within {:.1} mm, axes opposite); move it there, or put it on another part",
                    mine.name(),
                    assembly.instances[me].name,
                    distance * 1e3,
                    theirs.name(),
                    assembly.instances[other].name,
                    POSITION_TOLERANCE * 1e3
                ),
                None => {
                    "put it on the build surface (z = 0), on top of another part, or join it by a stud, pin or axle"
                        .to_string()
                }
            };
            self.diagnostics.push(d.help(help));
        }
    }

    /// One E0701 per group of parts that overlap, naming a few: a pile of parts at one
    /// spot is one mistake, not one per pair.
    fn report_overlaps(&mut self, assembly: &Assembly, overlaps: UnionFind) {
        const NAMED: usize = 4;
        for group in overlaps.groups().into_iter().filter(|g| g.len() > 1) {
            let instances: Vec<&crate::model::Instance> = group.iter().map(|&i| &assembly.instances[i]).collect();
            let (first, others) = instances.split_first().expect("a group has two parts or more");
            let message = if others.len() == 1 {
                format!("`{}` and `{}` overlap", first.name, others[0].name)
            } else {
                format!("{} parts overlap one another: `{}` and {} more", instances.len(), first.name, others.len())
            };
            let mut d = Diagnostic::new(Code::PartsOverlap, first.span, message).label(format!("`{}`", first.name));
            for other in others.iter().take(NAMED) {
                let what =
                    if others.len() == 1 { format!("overlaps `{}`", first.name) } else { format!("`{}`", other.name) };
                d = d.with_secondary(other.span, what);
            }
            let more = if others.len() > NAMED {
                format!(" ({} more not shown)", others.len() - NAMED)
            } else {
                String::new()
            };
            let help = if others.len() == 1 {
                "move one of them; parts may touch but not share space".to_string()
            } else {
                format!("move them apart; parts may touch but not share space{more}")
            };
            self.diagnostics.push(d.help(help));
        }
    }
}

/// Per part, the parts it holds: those resting on it or joined to it.
fn held_up(parts: &[Placed]) -> Vec<Vec<usize>> {
    let mut held_up: Vec<Vec<usize>> = vec![Vec::new(); parts.len()];
    for (b, part) in parts.iter().enumerate() {
        for a in part.supporters.iter().copied().chain(part.joins.iter().map(|j| j.other)) {
            held_up[a].push(b);
        }
    }
    held_up
}

/// Per part, whether it is held (`held_up`: from [`held_up`]): on the fixture, or resting on
/// or joined to a held part.
/// What is not held hangs in the air, alone or with the parts it holds on to.
fn held_parts(parts: &[Placed], held_up: &[Vec<usize>]) -> Vec<bool> {
    let mut held: Vec<bool> = parts.iter().map(|p| p.on_base).collect();
    let mut queue: Vec<usize> = (0..parts.len()).filter(|&b| held[b]).collect();
    while let Some(a) = queue.pop() {
        for &b in &held_up[a] {
            if !held[b] {
                held[b] = true;
                queue.push(b);
            }
        }
    }
    held
}

/// Lowers the parts of `group` in the model onto the build surface, and says so (W0704).
pub fn settle(model: &mut Model, group: &Settle) -> Diagnostic {
    const NAMED: usize = 4;
    let assembly = &mut model.assemblies[group.assembly.0 as usize];
    for &i in &group.instances {
        assembly.instances[i].pose.translation.vector.z -= group.drop;
    }
    let first = &assembly.instances[group.instances[0]];
    let others = group.instances.len() - 1;
    let message = if others == 0 {
        format!(
            "`{}` floats apart from the rest: it is built {:.1} mm lower, on the build surface",
            first.name,
            group.drop * 1e3
        )
    } else {
        format!(
            "{} parts float apart from the rest, `{}` and {others} more: they are built {:.1} mm lower, on the build surface",
            others + 1,
            first.name,
            group.drop * 1e3
        )
    };
    let label = if others == 0 {
        format!("held by nothing, it touches nothing; its underside was {:.1} mm up", group.drop * 1e3)
    } else {
        format!("they touch nothing else; their underside was {:.1} mm up", group.drop * 1e3)
    };
    let mut d = Diagnostic::new(Code::PartsSettled, first.span, message).label(label);
    for &i in group.instances.iter().skip(1).take(NAMED) {
        let other = &assembly.instances[i];
        d = d.with_secondary(other.span, format!("`{}`", other.name));
    }
    d.help("the assembly says `floating settle`; to build them where they are drawn, join them to the model")
}

/// Whether the parts of `group` can all move `drop` straight down without going through a
/// part outside it.
fn falls_clear(parts: &[Placed], index: &GridIndex, group: &[usize], drop: f64) -> bool {
    let down = Vector3::new(0.0, 0.0, -1.0);
    group.iter().all(|&b| {
        parts[b].body.primitives.iter().all(|p| {
            // Swept back from where it lands, so the sweep covers the whole way down.
            let landed = Pose::translation(0.0, 0.0, -drop) * p.pose;
            let way = sweep_solid(&(Pose::identity(), p.shape.clone()), &landed, &down, drop);
            index.query(&way.aabb).into_iter().all(|a| group.contains(&a) || !way.intersects(&parts[a].body))
        })
    })
}

/// `bounds` grown by `margin` on every side.
fn grown(bounds: &Aabb, margin: f64) -> Aabb {
    Aabb { min: bounds.min.add_scalar(-margin), max: bounds.max.add_scalar(margin) }
}

/// The gap between two boxes (0 when they touch or overlap).
fn box_gap(a: &Aabb, b: &Aabb) -> f64 {
    let d = (a.min - b.max).sup(&(b.min - a.max)).sup(&Vector3::zeros());
    d.norm()
}

/// The part outside `group` nearest to it, by the gap between their bodies, looked for
/// within 50 mm: (instance, gap).
fn nearest_outside(
    parts: &[Placed],
    index: &GridIndex,
    group: &[usize],
    in_group: &dyn Fn(usize) -> bool,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for &g in group {
        for a in index.query(&grown(&parts[g].bounds, 0.05)) {
            if in_group(a) {
                continue;
            }
            if best.is_some_and(|(_, b)| box_gap(&parts[g].bounds, &parts[a].bounds) > b) {
                continue;
            }
            // Bodies are shrunk by the tolerance: the gap between the parts themselves.
            let gap = (parts[g].body.distance(&parts[a].body) - 2.0 * TOLERANCE).max(0.0);
            if best.is_none_or(|(o, b)| gap < b - 1e-12 || ((gap - b).abs() <= 1e-12 && a < o)) {
                best = Some((a, gap));
            }
        }
    }
    best
}

/// The connector of part `me` nearest to one of another part (outside its group) that it
/// would mate with if it were there, within 5 mm: (its kind, theirs, the other part, the
/// distance, `me`).
fn near_miss(
    me: usize,
    by_instance: &HashMap<usize, Vec<&connect::Placed>>,
    index: &GridIndex,
    parts: &[Placed],
    in_group: &dyn Fn(usize) -> bool,
) -> Option<(ConnectorKind, ConnectorKind, usize, f64, usize)> {
    let mine = by_instance.get(&me)?;
    let mut best: Option<(ConnectorKind, ConnectorKind, usize, f64, usize)> = None;
    for other in index.query(&grown(&parts[me].bounds, 0.005)) {
        if in_group(other) {
            continue;
        }
        for theirs in by_instance.get(&other).into_iter().flatten() {
            for m in mine {
                let fit = (m.kind.is_male() && m.kind.fits(theirs.kind))
                    || (theirs.kind.is_male() && theirs.kind.fits(m.kind));
                if !fit || m.axis.dot(&theirs.axis) > -connect::AXIS_TOLERANCE {
                    continue;
                }
                let distance = (m.origin - theirs.origin).norm();
                if distance <= 0.005 && best.is_none_or(|b| distance < b.3) {
                    best = Some((m.kind, theirs.kind, other, distance, me));
                }
            }
        }
    }
    best
}

/// Per instance of an interlocking assembly, the height its build fixture holds: the
/// lowest underside among the parts of its step and the steps before. A real model's
/// first parts are often not its lowest (wheels hang below a chassis and go on later);
/// the fixture holds what is built so far, and later parts below it hang from the parts
/// they join.
pub fn build_floor(assembly: &Assembly, bottoms: &[f64]) -> Vec<f64> {
    let mut per_step = vec![f64::INFINITY; assembly.steps.len().max(1)];
    for (instance, bottom) in assembly.instances.iter().zip(bottoms) {
        if let Some(slot) = per_step.get_mut(instance.step) {
            *slot = slot.min(*bottom);
        }
    }
    for k in 1..per_step.len() {
        per_step[k] = per_step[k].min(per_step[k - 1]);
    }
    assembly.instances.iter().map(|i| per_step.get(i.step).copied().unwrap_or(0.0)).collect()
}

/// Thin slabs just below the part's underside (`bounds`, unshrunk), one under each piece of
/// its `body` that reaches down to it: what they intersect, the part rests on. Its box
/// alone would stand it on whatever lies under an overhang that no piece of it reaches
/// down to (a hinge plate over a plate below, with only its fingers hanging down beside
/// that plate).
pub fn support_probe(bounds: &Aabb, body: &Volume) -> Volume {
    let slab = |min: Vector3<f64>, max: Vector3<f64>| {
        let min = Vector3::new(min.x, min.y, bounds.min.z - 4.0 * TOLERANCE);
        let max = Vector3::new(max.x, max.y, bounds.min.z - 2.0 * TOLERANCE);
        let half = ((max - min) / 2.0).map(|v| v.max(TOLERANCE / 4.0));
        let centre = (min + max) / 2.0;
        Primitive {
            pose: Isometry3::translation(centre.x, centre.y, centre.z),
            shape: SharedShape::cuboid(half.x, half.y, half.z),
        }
    };
    // Pieces are shrunk by the tolerance: the lowest lies that far above the underside.
    let reaches_down = |own: &Aabb| own.min.z <= bounds.min.z + 3.0 * TOLERANCE;
    let mut slabs: Vec<Primitive> = body
        .bounds
        .iter()
        .filter(|(own, _)| reaches_down(own))
        .map(|(own, _)| {
            let min = own.min.sup(&bounds.min).add_scalar(TOLERANCE);
            let max = own.max.inf(&bounds.max).add_scalar(-TOLERANCE);
            slab(min, max.sup(&min))
        })
        .collect();
    if slabs.is_empty() {
        // A body of no pieces (a mesh that could not be read): its box.
        let inset = 2.0 * TOLERANCE;
        slabs.push(slab(bounds.min.add_scalar(inset), bounds.max.add_scalar(-inset)));
    }
    Volume::new(slabs)
}

fn corners(bounds: &Aabb) -> [Point3<f64>; 8] {
    let (lo, hi) = (bounds.min, bounds.max);
    std::array::from_fn(|i| {
        Point3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

fn transformed_bounds(bounds: &Aabb, pose: &Pose) -> Aabb {
    let mut out = empty_aabb();
    for c in corners(bounds) {
        let p = pose * c;
        out.min = out.min.inf(&p.coords);
        out.max = out.max.sup(&p.coords);
    }
    out
}

/// A box's half extents [`TOLERANCE`] in from each face, at least `TOLERANCE / 4`: the box a
/// tool's solid is checked as, by the sequencer (its grasp volumes, swept) and by the
/// motion stage alike, so that a finger flush against a placed part is free in both.
pub fn inset(half: Vector3<f64>) -> Vector3<f64> {
    half.map(|h| (h - TOLERANCE).max(TOLERANCE / 4.0))
}

/// The convex hull of a box (in `pose`'s frame) at its place and `distance` back along
/// `direction` (the direction it moves while placed, in the assembly frame).
fn sweep_box(bounds: &Aabb, pose: &Pose, direction: &Vector3<f64>, distance: f64) -> Volume {
    let (centre, half) = ((bounds.min + bounds.max) / 2.0, inset((bounds.max - bounds.min) / 2.0));
    let shrunk = Aabb { min: centre - half, max: centre + half };
    let back = -direction * distance;
    // Swept along one of its own axes, a box stays a box: cheaper to build and to test
    // than a hull, and the usual case (straight down along the tool axis).
    let local_back = pose.rotation.inverse() * back;
    let axis = (0..3).find(|&k| (0..3).all(|j| j == k || local_back[j].abs() <= 1e-12 * distance.max(1.0)));
    if let Some(k) = axis {
        let mut extended = shrunk;
        if local_back[k] > 0.0 {
            extended.max[k] += local_back[k];
        } else {
            extended.min[k] += local_back[k];
        }
        // `shrunk` is already at least `TOLERANCE / 4` from its centre each way.
        let half = (extended.max - extended.min) / 2.0;
        let centre = (extended.min + extended.max) / 2.0;
        let box_pose = pose * Isometry3::translation(centre.x, centre.y, centre.z);
        return Volume::new(vec![Primitive { pose: box_pose, shape: SharedShape::cuboid(half.x, half.y, half.z) }]);
    }
    // Otherwise the box swept at a slant to its axes, as it is (no hull is built).
    let half = (shrunk.max - shrunk.min) / 2.0;
    let centre = (shrunk.min + shrunk.max) / 2.0;
    let box_pose = pose * Isometry3::translation(centre.x, centre.y, centre.z);
    let shape = SharedShape::new(swept::SweptBox { half, travel: local_back });
    Volume::new(vec![Primitive { pose: box_pose, shape }])
}

fn hull_volume(points: &[Point3<f64>]) -> Volume {
    match SharedShape::convex_hull(points) {
        Some(shape) => Volume::new(vec![Primitive { pose: Isometry3::identity(), shape }]),
        None => Volume::new(Vec::new()),
    }
}

/// The box and pose a grasp holds a part by. In a model drawn by hand and built upright
/// the grasps are defined in the part's frame. In an interlocking model (read from LDraw)
/// parts lie in any orientation, and a turned assembly turns its parts, so there
/// (`from_above`) the tool holds the part's box in the view frame and comes from above.
pub fn grasp_frame(from_above: bool, local_bounds: &Aabb, pose: &Pose) -> (Aabb, Pose) {
    if from_above { (transformed_bounds(local_bounds, pose), Pose::identity()) } else { (*local_bounds, *pose) }
}

/// A convex solid of the tool: `tcp_T_solid` and its shape.
pub type ToolSolid = (Pose, SharedShape);

/// A tool's solids in its TCP frame with the fingers `opening` apart: the declared
/// palm and fingers (a press's cylinders as their bounding boxes), or the URDF's links.
pub fn tool_solids(tool: &Tool, opening: f64) -> Vec<ToolSolid> {
    let cuboid = |centre: Vector3<f64>, half: Vector3<f64>| {
        (Isometry3::translation(centre.x, centre.y, centre.z), SharedShape::cuboid(half.x, half.y, half.z))
    };
    match &tool.body {
        ToolBody::Gripper { palm, finger, depth } => {
            let fx = opening / 2.0 + finger.x / 2.0;
            vec![
                cuboid(Vector3::new(0.0, 0.0, -(depth + palm.z / 2.0)), *palm / 2.0),
                cuboid(Vector3::new(fx, 0.0, -finger.z / 2.0), *finger / 2.0),
                cuboid(Vector3::new(-fx, 0.0, -finger.z / 2.0), *finger / 2.0),
            ]
        }
        ToolBody::Press { body_radius, body_height, tip_radius, tip_height } => vec![
            cuboid(Vector3::new(0.0, 0.0, -tip_height / 2.0), Vector3::new(*tip_radius, *tip_radius, tip_height / 2.0)),
            cuboid(
                Vector3::new(0.0, 0.0, -(tip_height + body_height / 2.0)),
                Vector3::new(*body_radius, *body_radius, body_height / 2.0),
            ),
        ],
        ToolBody::Urdf(urdf) => urdf.posed_shapes(opening, tool.kind.opening_max()),
    }
}

/// A tool solid at `pose` swept back against `direction` over `distance`.
fn sweep_solid(solid: &ToolSolid, pose: &Pose, direction: &Vector3<f64>, distance: f64) -> Volume {
    let (local, shape) = solid;
    let at = pose * local;
    if let Some(c) = shape.as_cuboid() {
        let half = c.half_extents;
        return sweep_box(&Aabb { min: -half, max: half }, &at, direction, distance);
    }
    let back = -direction * distance;
    let mut points: Vec<Point3<f64>> = crate::robot::shape_points(shape).iter().map(|p| at * p).collect();
    points.extend(points.clone().into_iter().map(|p| p + back));
    hull_volume(&points)
}

/// The tool of `grasp` holding a part with `bounds` (part frame) placed at `pose`.
pub fn grasp_option(model: &Model, grasp_id: GraspId, bounds: &Aabb, pose: &Pose) -> Result<GraspOption, Dropped> {
    let grasp = model.grasp(grasp_id);
    let tool = model.tool(grasp.tool);
    let extent = bounds.extent();
    let centre = (bounds.min + bounds.max) / 2.0;
    let contact_z = match grasp.contact {
        ContactHeight::Fraction(f) => bounds.min.z + f * extent.z,
        ContactHeight::Absolute(h) => {
            if h > extent.z + 1e-12 {
                return Err(Dropped::AbovePart { contact: h, height: extent.z });
            }
            bounds.min.z + h
        }
    };
    let approach = grasp.approach;
    // The closing axis in the part frame, made square to the approach.
    let (axis, width) = match grasp.kind {
        GraspKind::Pinch { axis: Axis::X } => (Vector3::x(), extent.x),
        GraspKind::Pinch { axis: Axis::Y } => (Vector3::y(), extent.y),
        GraspKind::Top => (Vector3::x(), extent.x),
    };
    let mut x_axis = axis - approach * axis.dot(&approach);
    if x_axis.norm() < 1e-9 {
        x_axis = approach.cross(&Vector3::y());
    }
    let x_axis = x_axis.normalize();
    let y_axis = approach.cross(&x_axis);
    let rotation =
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_basis_unchecked(&[x_axis, y_axis, approach]));
    let (tcp_point, solids, opening, contacts_local): (Point3<f64>, Vec<ToolSolid>, f64, Vec<Point3<f64>>) =
        match (&grasp.kind, &tool.kind) {
            (GraspKind::Pinch { .. }, ToolKind::ParallelGripper { opening_min, opening_max, .. }) => {
                let needed = width + 2.0 * grasp.clearance;
                if needed > opening_max + 1e-12 {
                    return Err(Dropped::TooWide { needed, opening: *opening_max });
                }
                let opening = needed.max(*opening_min);
                let tcp = Point3::new(centre.x, centre.y, contact_z);
                let contacts = vec![tcp - axis * (width / 2.0), tcp + axis * (width / 2.0)];
                (tcp, tool_solids(tool, opening), opening, contacts)
            }
            (GraspKind::Top, ToolKind::ParallelGripper { opening_min, .. }) => {
                let tcp = Point3::new(centre.x, centre.y, bounds.max.z);
                (tcp, tool_solids(tool, *opening_min), *opening_min, vec![tcp])
            }
            (GraspKind::Top, ToolKind::Press { .. }) => {
                let tcp = Point3::new(centre.x, centre.y, bounds.max.z);
                (tcp, tool_solids(tool, 0.0), 0.0, vec![tcp])
            }
            // The checker rejects a pinch on a press tool.
            (GraspKind::Pinch { .. }, ToolKind::Press { .. }) => {
                return Err(Dropped::TooWide { needed: width, opening: 0.0 });
            }
        };
    let part_t_tcp = Isometry3::from_parts(Translation3::from(tcp_point.coords), rotation);
    let assembly_t_tcp = pose * part_t_tcp;
    let direction = pose.rotation * approach;
    let mut primitives = Vec::new();
    for solid in &solids {
        primitives.extend(sweep_solid(solid, &assembly_t_tcp, &direction, grasp.distance).primitives);
    }
    Ok(GraspOption {
        grasp: grasp_id,
        volume: Volume::new(primitives),
        tcp: assembly_t_tcp,
        opening,
        approach: direction,
        contacts: contacts_local.iter().map(|c| pose * c).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(centre: [f64; 3], half: [f64; 3]) -> Volume {
        Volume::new(vec![Primitive {
            pose: Isometry3::translation(centre[0], centre[1], centre[2]),
            shape: SharedShape::cuboid(half[0], half[1], half[2]),
        }])
    }

    #[test]
    fn a_box_swept_at_a_slant_to_its_axes_takes_in_both_ends_and_the_way_between() {
        // A 10 × 10 × 10 mm box turned 30° about x, swept 20 mm up (it is lowered along -z).
        let turned = UnitQuaternion::from_euler_angles(30f64.to_radians(), 0.0, 0.0);
        let bounds = Aabb { min: Vector3::repeat(-0.005), max: Vector3::repeat(0.005) };
        let at = |x: f64| Isometry3::from_parts(Translation3::new(x, 0.0, 0.0), turned);
        let down = Vector3::new(0.0, 0.0, -1.0);
        let swept = sweep_box(&bounds, &at(0.0), &down, 0.02);
        let probe = |z: f64| block([0.0, 0.0, z], [0.0005; 3]);
        assert!(swept.intersects(&probe(0.0)), "the box where it is placed");
        assert!(swept.intersects(&probe(0.012)), "halfway up the sweep");
        assert!(swept.intersects(&probe(0.02)), "where the sweep starts");
        assert!(!swept.intersects(&probe(0.03)), "above the sweep");
        assert!(!swept.intersects(&probe(-0.009)), "below the box");
        // Another of the same box, turned the same way elsewhere: the same sweep, moved.
        let other = sweep_box(&bounds, &at(0.1), &down, 0.02);
        assert_eq!(other.primitives.len(), 1, "one solid, not a piece per end");
        assert!(other.intersects(&block([0.1, 0.0, 0.012], [0.0005; 3])));
        assert!(!other.intersects(&probe(0.012)));
    }

    #[test]
    fn a_part_rests_only_on_what_lies_under_a_piece_of_it_that_reaches_down() {
        // A hinge plate: a plate 8 mm up, 16 mm square, with a finger at one edge hanging
        // down to 3.2 mm; the block under the plate's other half is 5 mm below it.
        let shrunk = |centre: [f64; 3], half: [f64; 3]| block(centre, half.map(|h| h - TOLERANCE));
        let plate = shrunk([0.0, 0.0, 0.0088], [0.008, 0.008, 0.0008]);
        let finger = shrunk([0.0, -0.006, 0.0056], [0.008, 0.002, 0.0024]);
        let hinge = Volume::new(plate.primitives.into_iter().chain(finger.primitives).collect());
        let bounds = Aabb { min: Vector3::new(-0.008, -0.008, 0.0032), max: Vector3::new(0.008, 0.008, 0.0096) };
        let probe = support_probe(&bounds, &hinge);
        let under_overhang = block([0.0, 0.004, 0.0016], [0.008, 0.004, 0.0016]);
        let under_finger = block([0.0, -0.006, 0.0016], [0.008, 0.002, 0.0016]);
        assert!(!probe.intersects(&under_overhang), "nothing of it reaches down there");
        assert!(probe.intersects(&under_finger));
        // A plain box rests on what lies anywhere under it.
        let brick = shrunk([0.0, 0.0, 0.0064], [0.008, 0.008, 0.0032]);
        let box_bounds = Aabb { min: Vector3::new(-0.008, -0.008, 0.0032), max: Vector3::new(0.008, 0.008, 0.0096) };
        assert!(support_probe(&box_bounds, &brick).intersects(&under_overhang));
    }

    #[test]
    fn the_distance_between_volumes_is_the_gap_either_way_round() {
        // A small block 1.8 mm above a wide one (parry's own cuboid distance says 5.9 mm
        // one way round).
        let wide = block([0.0, 0.0, 0.0016], [0.01585, 0.01585, 0.00155]);
        let small = block([0.008, 0.008, 0.0065], [0.00385, 0.00385, 0.00155]);
        for (a, b) in [(&wide, &small), (&small, &wide)] {
            assert!((a.distance(b) - 0.0018).abs() < 1e-9, "{}", a.distance(b));
            assert!(a.within(b, 0.0019) && !a.within(b, 0.0017));
        }
        let inside = block([0.0, 0.0, 0.002], [0.001, 0.001, 0.001]);
        assert_eq!(wide.distance(&inside), 0.0);
    }
}
