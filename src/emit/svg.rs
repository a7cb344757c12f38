//! `asmc render`: the build as one SVG drawing. A header with the legend; a panel of the
//! cell from above (its own scale); then one panel per action of the plan, numbered as
//! its actions, each with a top view (x right, y up) above a front view (x right, z up)
//! that share x, all to one scale. Parts are their bounding boxes in the frame of their
//! assembly as it sits on its fixture for that action: the parts placed before it grey,
//! the part it places blue (red for a fallback grasp) with the grasp's contacts on it, the
//! cell's table and fixtures tan. Turnovers have panels of their own. A build whose
//! sequencing stopped ends with a panel of the step that cannot be built: its blocked
//! parts dashed red, and what stops each in words.
//!
//! Each part's outline is written once per view (in `<defs>`) and each panel `<use>`s
//! it, so the drawing grows with panels times placed parts only by a short element each.

use std::fmt::Write;

use nalgebra::{Point3, Vector3};

use crate::geometry::{AssemblyGeometry, Geometry, Orientation};
use crate::model::{Aabb, AssemblyId, InstanceKind, Model, Pose};
use crate::sequence::{Action, Infeasible, Sequence};

/// A point of the drawing, px.
type Pt = (f64, f64);

/// The widest a build view may be, px: the scale is the largest at which every view fits
/// this and [`MAX_VIEWS_HEIGHT`].
const MAX_VIEW_WIDTH: f64 = 250.0;
/// The tallest a top view and a front view together may be, px.
const MAX_VIEWS_HEIGHT: f64 = 290.0;
/// Padding inside a panel, px.
const PAD: f64 = 8.0;
/// Room left of the views for the views' names and the height labels, px.
const TICK_ROOM: f64 = 44.0;
/// The two title lines of a panel, px.
const TITLE: f64 = 34.0;
/// Between the top view and the front view, px.
const GAP: f64 = 14.0;
/// Below the front view: the scale bar, px.
const FOOT: f64 = 26.0;
/// The narrowest panel, px: room for its titles.
const MIN_PANEL_WIDTH: f64 = 250.0;
/// Panels wrap into rows at this drawing width, px.
const MAX_WIDTH: f64 = 1260.0;
/// Font size of titles and notes, px; the width of an average character in it.
const FONT: f64 = 11.0;
const CHAR: f64 = 0.56 * FONT;
/// Line height of the notes, px.
const LINE: f64 = 14.0;
/// The most lines a note of a blocked step gets; the diagnostics say the rest.
const MAX_NOTE_LINES: usize = 18;
/// The scale bar is the longest round length at most this long, px.
const MAX_BAR: f64 = 90.0;
/// Heights are marked every round length at most this long, px.
const MAX_TICK: f64 = 45.0;
/// A view narrower or lower than this, px, has no axes drawn in it (the header says them).
const MIN_AXES: f64 = 44.0;

const STYLE: &str = "text{font-size:11px;fill:#222}\
.s{font-size:9px;fill:#7b7d7d}\
.h{font-size:13px;font-weight:bold}\
.r{fill:#c0392b}\
.m{font-size:10px;font-weight:bold;fill:#c0392b;stroke:#fff;stroke-width:2.5;paint-order:stroke}\
.u{fill:#6c3483}\
.w{fill:#fff;stroke:#d5d8dc}\
.x{fill:none;stroke:#99a3a4;stroke-width:.8}\
.k{fill:none;stroke:#17202a;stroke-width:1.2}\
.p{fill:#d5d8dc;stroke:#566573;stroke-width:.8}\
.c{fill:#85c1e9;stroke:#1b4f72;stroke-width:1.6}\
.f{fill:#f1948a;stroke:#922b21;stroke-width:1.6}\
.b{fill:#fadbd8;fill-opacity:.6;stroke:#c0392b;stroke-width:1.4;stroke-dasharray:4 2}\
.n{fill:none;stroke:#909497;stroke-width:.8;stroke-dasharray:1.5 2}\
.o{fill:#f5deb3;fill-opacity:.6;stroke:#b9770e;stroke-width:.8}\
.g{stroke:#000;stroke-width:1.3}\
.gh{stroke:#fff;stroke-width:4}\
.d{fill:#fff;stroke:#000;stroke-width:1.3}";

/// The drawing of `sequence` (the compiled plan, a plan file read back, or a build that
/// stopped at a step no order builds: then `sequence.infeasible` names it).
pub fn render(model: &Model, geometry: &Geometry, sequence: &Sequence) -> String {
    Layout::new(model, geometry, sequence).svg()
}

/// What a panel shows.
enum Kind<'a> {
    /// The action of this index in its assembly's plan.
    Place(usize),
    /// The assembly turned over at the station.
    Turn,
    /// The subassembly (placed where [`Panel::path`] says) turned over at the station
    /// before it is picked up.
    TurnPicked,
    /// The step that cannot be built.
    Blocked(&'a Infeasible),
}

struct Panel<'a> {
    assembly: AssemblyId,
    /// Index into [`Layout::views`].
    view: usize,
    /// How many actions of the assembly's plan are done before this panel.
    done: usize,
    /// Where the assembly is placed, for a subassembly: `west.` (with the dot), else empty.
    path: String,
    kind: Kind<'a>,
}

/// One instance as drawn in one view, in the panel's px.
struct Drawn {
    top: Vec<Vec<Pt>>,
    side: Vec<Vec<Pt>>,
    /// Its highest point: the top view draws higher parts over lower ones.
    height: f64,
    /// Its centre's y: the front view draws nearer parts (smaller y) over farther ones.
    depth: f64,
}

/// One assembly in one orientation, and how it maps onto a panel.
struct View<'a> {
    assembly: AssemblyId,
    orientation: Orientation,
    geo: &'a AssemblyGeometry,
    /// The part of the view frame drawn, metres.
    window: Aabb,
    /// Where the window's corner (min x, max y) of the top view lies, and the front
    /// view's bottom, px.
    left: f64,
    top: f64,
    bottom: f64,
    scale: f64,
    parts: Vec<Drawn>,
    /// The table and fixtures, clipped to the window: top view (only what stands above
    /// the build surface) and front view.
    obstacles_top: Vec<Vec<Pt>>,
    obstacles_side: Vec<Vec<Pt>>,
}

impl View<'_> {
    fn top_point(&self, x: f64, y: f64) -> Pt {
        (self.left + (x - self.window.min.x) * self.scale, self.top + (self.window.max.y - y) * self.scale)
    }
    fn side_point(&self, x: f64, z: f64) -> Pt {
        (self.left + (x - self.window.min.x) * self.scale, self.bottom - (z - self.window.min.z) * self.scale)
    }
    fn top_bottom(&self) -> f64 {
        self.top + (self.window.max.y - self.window.min.y) * self.scale
    }
    fn right(&self) -> f64 {
        self.left + (self.window.max.x - self.window.min.x) * self.scale
    }
    fn side_top(&self) -> f64 {
        self.bottom - (self.window.max.z - self.window.min.z) * self.scale
    }
}

struct Layout<'a> {
    model: &'a Model,
    geometry: &'a Geometry,
    sequence: &'a Sequence,
    panels: Vec<Panel<'a>>,
    views: Vec<View<'a>>,
    /// px per metre, every build panel.
    scale: f64,
    panel_w: f64,
    panel_h: f64,
    /// Where the top view's box starts, and the front view's box, px.
    box_left: f64,
    box_w: f64,
    side_top: f64,
    side_h: f64,
}

/// Every corner of `b`, posed.
fn corners(b: &Aabb, pose: &Pose) -> [Point3<f64>; 8] {
    let mut out = [Point3::origin(); 8];
    for (k, c) in out.iter_mut().enumerate() {
        let x = if k & 1 == 0 { b.min.x } else { b.max.x };
        let y = if k & 2 == 0 { b.min.y } else { b.max.y };
        let z = if k & 4 == 0 { b.min.z } else { b.max.z };
        *c = pose * Point3::new(x, y, z);
    }
    out
}

/// The convex hull, counter-clockwise in the plane (monotone chain).
fn hull(mut points: Vec<Pt>) -> Vec<Pt> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
    if points.len() < 3 {
        return points;
    }
    let cross = |o: Pt, a: Pt, b: Pt| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut out: Vec<Pt> = Vec::with_capacity(points.len() * 2);
    for pass in [false, true] {
        let start = out.len();
        let iter: Box<dyn Iterator<Item = &Pt>> =
            if pass { Box::new(points.iter().rev()) } else { Box::new(points.iter()) };
        for &p in iter {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], p) <= 0.0 {
                out.pop();
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

/// `polygon` cut to the rectangle from `lo` to `hi` (Sutherland–Hodgman).
fn clip(polygon: &[Pt], lo: Pt, hi: Pt) -> Vec<Pt> {
    let mut out = polygon.to_vec();
    let edges: [(usize, f64, bool); 4] = [(0, lo.0, true), (0, hi.0, false), (1, lo.1, true), (1, hi.1, false)];
    for (axis, limit, keep_above) in edges {
        let coordinate = |p: &Pt| if axis == 0 { p.0 } else { p.1 };
        let inside = |p: &Pt| if keep_above { coordinate(p) >= limit } else { coordinate(p) <= limit };
        let input = std::mem::take(&mut out);
        for (k, p) in input.iter().enumerate() {
            let q = &input[(k + 1) % input.len()];
            if inside(p) {
                out.push(*p);
            }
            if inside(p) != inside(q) {
                let t = (limit - coordinate(p)) / (coordinate(q) - coordinate(p));
                out.push((p.0 + (q.0 - p.0) * t, p.1 + (q.1 - p.1) * t));
            }
        }
    }
    out
}

/// The boxes an instance is drawn as, `view_T_box` each: a part's bounds, or every part of
/// a subassembly (its own subassemblies too) where it is placed.
fn instance_boxes(
    model: &Model,
    geometry: &Geometry,
    assembly: AssemblyId,
    instance: usize,
    frame: &Pose,
    out: &mut Vec<(Aabb, Pose)>,
) {
    let Some(geo) = geometry.get(assembly) else { return };
    let placed = model.assembly(assembly).instances.get(instance);
    let (Some(placed), Some(part)) = (placed, geo.parts.get(instance)) else { return };
    let pose = frame * placed.pose;
    if let InstanceKind::Subassembly(sub) = placed.kind
        && let Some(inner) = geometry.get(sub)
    {
        for j in 0..inner.parts.len() {
            instance_boxes(model, geometry, sub, j, &pose, out);
        }
        return;
    }
    out.push((part.local_bounds, pose));
}

/// The longest of 1, 2, 5 × 10ⁿ mm that is at most `most` px long at `scale`.
fn round_length(scale: f64, most: f64) -> f64 {
    let longest = most / scale;
    let mut best = 1e-4;
    for exponent in -4..=3 {
        for mantissa in [1.0, 2.0, 5.0] {
            let length = mantissa * 10f64.powi(exponent);
            if length <= longest {
                best = length;
            }
        }
    }
    best
}

/// Metres in millimetres, as short as it can be: `10`, `2.5`, `0.2`.
fn millimetres(metres: f64) -> String {
    let mm = metres * 1000.0;
    let text = format!("{mm:.1}");
    text.strip_suffix(".0").map(str::to_string).unwrap_or(text)
}

/// A coordinate, px, to one decimal, without a trailing `.0`.
fn n(v: f64) -> String {
    let text = format!("{v:.1}");
    let text = text.strip_suffix(".0").unwrap_or(&text);
    if text == "-0" { "0".to_string() } else { text.to_string() }
}

fn path_data(polygons: &[Vec<Pt>]) -> String {
    let mut d = String::new();
    for polygon in polygons.iter().filter(|p| p.len() >= 2) {
        for (k, &(x, y)) in polygon.iter().enumerate() {
            let _ = write!(d, "{}{},{}", if k == 0 { "M" } else { "L" }, n(x), n(y));
        }
        d.push('Z');
    }
    d
}

/// Text safe in XML content and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Not allowed in XML 1.0 at all.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `text` cut to `width` px, with an ellipsis where it is cut.
fn fit(text: &str, width: f64) -> String {
    let most = ((width / CHAR).floor() as usize).max(2);
    if text.chars().count() <= most {
        return text.to_string();
    }
    let mut cut: String = text.chars().take(most - 1).collect();
    cut.push('…');
    cut
}

/// `head` then `tail` in `width` px: where they do not fit, `head` is cut (not to less
/// than a few characters), so that the tail (the step, the grasp) stays readable.
fn fit_keeping(head: &str, tail: &str, width: f64) -> String {
    let most = (width / CHAR).floor() as usize;
    let (head_len, tail_len) = (head.chars().count(), tail.chars().count());
    if head_len + tail_len <= most {
        return format!("{head}{tail}");
    }
    if most >= tail_len + 8 {
        let cut: String = head.chars().take(most - tail_len - 1).collect();
        return format!("{cut}…{tail}");
    }
    fit(&format!("{head}{tail}"), width)
}

/// `text` in lines of at most `width` px, broken at spaces.
fn wrap(text: &str, width: f64) -> Vec<String> {
    let most = ((width / CHAR).floor() as usize).max(8);
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > most {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
        while line.chars().count() > most {
            let rest: String = line.chars().skip(most).collect();
            lines.push(line.chars().take(most).collect());
            line = rest;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// The last part of a qualified name: `std::lego::brick_2x4` is `brick_2x4`.
fn short(name: &str) -> &str {
    name.rsplit("::").next().unwrap_or(name)
}

fn step_words(model: &Model, assembly: AssemblyId, step: usize) -> String {
    let name = model.assembly(assembly).steps.get(step).and_then(|s| s.name.as_ref());
    match name {
        Some(name) => format!("step {} \"{name}\"", step + 1),
        None => format!("step {}", step + 1),
    }
}

impl<'a> Layout<'a> {
    fn new(model: &'a Model, geometry: &'a Geometry, sequence: &'a Sequence) -> Layout<'a> {
        let mut layout = Layout {
            model,
            geometry,
            sequence,
            panels: Vec::new(),
            views: Vec::new(),
            scale: 1.0,
            panel_w: MIN_PANEL_WIDTH,
            panel_h: 0.0,
            box_left: 0.0,
            box_w: 0.0,
            side_top: 0.0,
            side_h: 0.0,
        };
        if let Some(root) = model.root {
            let mut stopped = false;
            layout.walk(root, String::new(), &mut stopped);
        }
        layout.place_views();
        layout
    }

    /// The view of `assembly` in `orientation` (upright where that view was not built),
    /// added on first use.
    fn view_of(&mut self, assembly: AssemblyId, orientation: Orientation) -> Option<usize> {
        let geometry = self.geometry;
        let (orientation, geo) = match geometry.view(assembly, orientation) {
            Some(geo) => (orientation, geo),
            None => (Orientation::ZUp, geometry.get(assembly)?),
        };
        if let Some(k) = self.views.iter().position(|v| v.assembly == assembly && v.orientation == orientation) {
            return Some(k);
        }
        let bounds = geo.bounds();
        self.views.push(View {
            assembly,
            orientation,
            geo,
            window: bounds,
            left: 0.0,
            top: 0.0,
            bottom: 0.0,
            scale: 1.0,
            parts: Vec::new(),
            obstacles_top: Vec::new(),
            obstacles_side: Vec::new(),
        });
        Some(self.views.len() - 1)
    }

    /// The panels of `assembly`'s build, in the plan's order (a subassembly's before the
    /// action placing it); after a step that cannot be built, none.
    fn walk(&mut self, assembly: AssemblyId, path: String, stopped: &mut bool) {
        let sequence = self.sequence;
        let model = self.model;
        let Some(plan) = sequence.get(assembly) else { return };
        let mut orientation = plan.actions.first().map_or(Orientation::ZUp, |a| a.orientation);
        for (k, action) in plan.actions.iter().enumerate() {
            if *stopped {
                return;
            }
            if action.orientation != orientation {
                orientation = action.orientation;
                if let Some(view) = self.view_of(assembly, orientation) {
                    self.panels.push(Panel { assembly, view, done: k, path: path.clone(), kind: Kind::Turn });
                }
            }
            let instance = &model.assembly(assembly).instances[action.instance];
            if let InstanceKind::Subassembly(sub) = instance.kind {
                let inner = format!("{path}{}.", instance.name);
                self.walk(sub, inner.clone(), stopped);
                if *stopped {
                    return;
                }
                if let Some(picked) = action.picked
                    && let Some(view) = self.view_of(sub, picked)
                {
                    let done = sequence.get(sub).map_or(0, |p| p.actions.len());
                    self.panels.push(Panel { assembly: sub, view, done, path: inner, kind: Kind::TurnPicked });
                }
            }
            if let Some(view) = self.view_of(assembly, action.orientation) {
                self.panels.push(Panel { assembly, view, done: k, path: path.clone(), kind: Kind::Place(k) });
            }
        }
        if let Some(infeasible) = sequence.infeasible.iter().find(|i| i.assembly == assembly)
            && let Some(view) = self.view_of(assembly, infeasible.orientation)
        {
            let done = plan.actions.len();
            self.panels.push(Panel { assembly, view, done, path, kind: Kind::Blocked(infeasible) });
            *stopped = true;
        }
    }

    /// One scale for every view, the panel's size, and each view's outlines in px.
    fn place_views(&mut self) {
        let span = |v: &View, axis: usize| (v.window.max[axis] - v.window.min[axis]).max(0.0);
        let widest = self.views.iter().map(|v| span(v, 0).max(span(v, 1))).fold(0.0, f64::max).max(1e-3);
        let margin = (0.05 * widest).max(5e-4);
        for view in &mut self.views {
            let b = view.window;
            view.window = Aabb {
                min: Vector3::new(b.min.x - margin, b.min.y - margin, b.min.z.min(0.0) - margin),
                max: Vector3::new(b.max.x + margin, b.max.y + margin, b.max.z.max(0.0) + margin),
            };
        }
        let most = |axis: usize| self.views.iter().map(|v| span(v, axis)).fold(0.0, f64::max).max(1e-3);
        let (x, y, z) = (most(0), most(1), most(2));
        self.scale = (MAX_VIEW_WIDTH / x).min(MAX_VIEWS_HEIGHT / (y + z));
        let s = self.scale;
        self.box_w = x * s;
        let top_h = y * s;
        self.side_h = z * s;
        self.panel_w = (self.box_w + TICK_ROOM + 2.0 * PAD).max(MIN_PANEL_WIDTH);
        self.box_left = PAD + TICK_ROOM + (self.panel_w - 2.0 * PAD - TICK_ROOM - self.box_w) / 2.0;
        self.side_top = TITLE + top_h + GAP;
        self.panel_h = self.side_top + self.side_h + FOOT;
        let (model, geometry) = (self.model, self.geometry);
        let root = model.root;
        for view in &mut self.views {
            let w = view.window;
            view.scale = s;
            view.left = self.box_left + (self.box_w - span(view, 0) * s) / 2.0;
            view.top = TITLE + (top_h - span(view, 1) * s) / 2.0;
            view.bottom = self.side_top + self.side_h;
            let mut parts = Vec::with_capacity(view.geo.parts.len());
            for i in 0..view.geo.parts.len() {
                let mut boxes = Vec::new();
                instance_boxes(model, geometry, view.assembly, i, &view.geo.turn, &mut boxes);
                let mut drawn = Drawn {
                    top: Vec::new(),
                    side: Vec::new(),
                    height: f64::NEG_INFINITY,
                    depth: (view.geo.parts[i].bounds.min.y + view.geo.parts[i].bounds.max.y) / 2.0,
                };
                // A subassembly's parts, lower (and farther) first, like the parts.
                boxes.sort_by(|a, b| {
                    let top = |(bounds, pose): &(Aabb, Pose)| {
                        corners(bounds, pose).iter().map(|c| c.z).fold(f64::MIN, f64::max)
                    };
                    top(a).total_cmp(&top(b))
                });
                for (bounds, pose) in &boxes {
                    let points = corners(bounds, pose);
                    drawn.height = points.iter().map(|c| c.z).fold(drawn.height, f64::max);
                    drawn.top.push(hull(points.iter().map(|c| view.top_point(c.x, c.y)).collect()));
                }
                boxes.sort_by(|a, b| {
                    let far = |(bounds, pose): &(Aabb, Pose)| corners(bounds, pose).iter().map(|c| c.y).sum::<f64>();
                    far(b).total_cmp(&far(a))
                });
                for (bounds, pose) in &boxes {
                    let points = corners(bounds, pose);
                    drawn.side.push(hull(points.iter().map(|c| view.side_point(c.x, c.z)).collect()));
                }
                parts.push(drawn);
            }
            view.parts = parts;
            // The cell is around the root only; its obstacles are in the root's frame, which
            // every view of the root shares with the fixture.
            if Some(view.assembly) != root {
                continue;
            }
            let top_lo = view.top_point(w.min.x, w.max.y);
            let top_hi = view.top_point(w.max.x, w.min.y);
            let side_lo = view.side_point(w.min.x, w.max.z);
            let side_hi = view.side_point(w.max.x, w.min.z);
            for (_, volume) in geometry.get(view.assembly).map_or(&[][..], |g| &g.obstacles[..]) {
                for primitive in &volume.primitives {
                    let local = primitive.shape.compute_local_aabb();
                    let b = Aabb { min: local.mins.coords, max: local.maxs.coords };
                    let points = corners(&b, &primitive.pose);
                    // The table is under everything: from above it would hide nothing but
                    // cover the view.
                    if points.iter().any(|c| c.z > 1e-6) {
                        let top = hull(points.iter().map(|c| view.top_point(c.x, c.y)).collect());
                        let top = clip(&top, top_lo, top_hi);
                        if top.len() >= 3 {
                            view.obstacles_top.push(top);
                        }
                    }
                    let side = hull(points.iter().map(|c| view.side_point(c.x, c.z)).collect());
                    let side = clip(&side, side_lo, side_hi);
                    if side.len() >= 3 {
                        view.obstacles_side.push(side);
                    }
                }
            }
        }
    }

    /// The instance's action placing it, for a panel's current part.
    fn action(&self, panel: &Panel) -> Option<&'a Action> {
        let Kind::Place(k) = panel.kind else { return None };
        self.sequence.get(panel.assembly).and_then(|p| p.actions.get(k))
    }

    fn svg(&self) -> String {
        let bar = round_length(self.scale, MAX_BAR);
        // The cell first, then the panels; a blocked step takes a row of its own.
        let cells = self.panels.len() + usize::from(self.model.root_cell().is_some());
        let columns = ((MAX_WIDTH / self.panel_w).floor() as usize).clamp(1, cells.max(2));
        let width = columns.max(2) as f64 * self.panel_w;
        let mut body = String::new();
        let (header, header_h) = self.header(width);
        body.push_str(&header);
        let mut slot = 0usize;
        let mut y = header_h;
        let mut row_h = self.panel_h;
        let next_slot = |wide: bool, row_height: f64, slot: &mut usize, y: &mut f64, row_h: &mut f64| -> (f64, f64) {
            if (wide && *slot > 0) || *slot >= columns {
                *y += *row_h;
                *slot = 0;
                *row_h = self.panel_h;
            }
            let at = (*slot as f64 * self.panel_w, *y);
            *row_h = row_h.max(row_height);
            *slot = if wide { columns } else { *slot + 1 };
            at
        };
        if let Some(cell_panel) = self.cell_panel() {
            let (x, y0) = next_slot(false, self.panel_h, &mut slot, &mut y, &mut row_h);
            let _ = writeln!(body, r#"<g class="cell" transform="translate({},{})">"#, n(x), n(y0));
            body.push_str(&cell_panel);
            body.push_str("</g>\n");
        }
        for (k, panel) in self.panels.iter().enumerate() {
            let (text, height, wide) = self.panel(k, panel, width);
            let (x, y0) = next_slot(wide, height, &mut slot, &mut y, &mut row_h);
            let _ = writeln!(body, r#"<g class="panel" transform="translate({},{})">"#, n(x), n(y0));
            body.push_str(&text);
            body.push_str("</g>\n");
        }
        let height = y + row_h;
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif">"#,
            w = n(width),
            h = n(height)
        );
        let _ = writeln!(out, "<style>{STYLE}</style>");
        let _ = writeln!(out, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
        out.push_str("<defs>\n");
        out.push_str(&self.defs(bar));
        out.push_str("</defs>\n");
        out.push_str(&body);
        out.push_str("</svg>\n");
        out
    }

    /// The outlines each panel uses: per view its frame, obstacles and axes (`v0`) and
    /// each instance from above (`t0-3`) and from the front (`s0-3`); the scale bar.
    fn defs(&self, bar: f64) -> String {
        let mut out = String::new();
        for (v, view) in self.views.iter().enumerate() {
            let _ = write!(out, r#"<g id="v{v}">"#);
            let (l, r) = (view.left, view.right());
            let (t, tb) = (view.top, view.top_bottom());
            let (st, sb) = (view.side_top(), view.bottom);
            let _ = write!(
                out,
                r#"<rect class="w" x="{}" y="{}" width="{}" height="{}"/>"#,
                n(l),
                n(t),
                n(r - l),
                n(tb - t)
            );
            let _ = write!(
                out,
                r#"<rect class="w" x="{}" y="{}" width="{}" height="{}"/>"#,
                n(l),
                n(st),
                n(r - l),
                n(sb - st)
            );
            for polygon in &view.obstacles_top {
                let _ = write!(out, r#"<path class="o" d="{}"/>"#, path_data(std::slice::from_ref(polygon)));
            }
            for polygon in &view.obstacles_side {
                let _ = write!(out, r#"<path class="o" d="{}"/>"#, path_data(std::slice::from_ref(polygon)));
            }
            // The surface the assembly is built on: the table's top, or the fixture's.
            let (_, ground) = view.side_point(0.0, 0.0);
            let _ = write!(out, r#"<path class="k" d="M{},{}H{}"/>"#, n(l), n(ground), n(r));
            // Heights on the left of the front view, every round length.
            let every = round_length(self.scale, MAX_TICK);
            let mut k = 0;
            while k as f64 * every <= view.window.max.z + 1e-9 {
                let z = k as f64 * every;
                let (_, at) = view.side_point(0.0, z);
                let unit = if (k + 1) as f64 * every > view.window.max.z + 1e-9 { " mm" } else { "" };
                let _ = write!(
                    out,
                    r#"<path class="x" d="M{},{}h-4"/><text class="s" x="{}" y="{}" text-anchor="end">{}{unit}</text>"#,
                    n(l),
                    n(at),
                    n(l - 6.0),
                    n(at + 3.0),
                    millimetres(z)
                );
                k += 1;
            }
            if r - l >= MIN_AXES && tb - t >= MIN_AXES {
                out.push_str(&axes(l, tb, "x", "y"));
            }
            if r - l >= MIN_AXES && sb - st >= MIN_AXES {
                out.push_str(&axes(l, sb, "x", "z"));
            }
            // The views' names, up the left edge of the panel, with how the assembly sits
            // where it is not upright.
            let sits = match view.orientation {
                Orientation::ZUp => String::new(),
                other => format!(" · {}", other.name()),
            };
            let views = [("top", TITLE, self.side_top - GAP), ("front", self.side_top, self.side_top + self.side_h)];
            for (name, from, to) in views {
                let _ = write!(
                    out,
                    r#"<text class="s" transform="translate({},{}) rotate(-90)" text-anchor="middle">{name}{}</text>"#,
                    n(PAD + 7.0),
                    n((from + to) / 2.0),
                    escape(&sits)
                );
            }
            out.push_str("</g>\n");
            for (i, drawn) in view.parts.iter().enumerate() {
                let _ = writeln!(out, r#"<path id="t{v}-{i}" d="{}"/>"#, path_data(&drawn.top));
                let _ = writeln!(out, r#"<path id="s{v}-{i}" d="{}"/>"#, path_data(&drawn.side));
            }
        }
        let length = bar * self.scale;
        let _ = writeln!(
            out,
            r#"<g id="bar"><path class="k" d="M0,-4V0H{l}V-4"/><text class="s" x="{}" y="-2">{} mm</text></g>"#,
            n(length + 4.0),
            millimetres(bar),
            l = n(length)
        );
        out
    }

    /// The drawing's title, what it shows, and the legend; and its height.
    fn header(&self, width: f64) -> (String, f64) {
        let model = self.model;
        let mut out = String::new();
        let root = model.root.map(|r| model.assembly(r).name.as_str()).unwrap_or("");
        let placements = self.panels.iter().filter(|p| matches!(p.kind, Kind::Place(_))).count();
        let turnovers = self.panels.iter().filter(|p| matches!(p.kind, Kind::Turn | Kind::TurnPicked)).count();
        let fallbacks = self.panels.iter().filter_map(|p| self.action(p)).filter(|a| a.fallback).count();
        let plural = |k: usize, word: &str| format!("{k} {word}{}", if k == 1 { "" } else { "s" });
        let mut title = format!(
            "{root}: {}, {}, {}",
            plural(placements, "placement"),
            plural(turnovers, "turnover"),
            plural(fallbacks, "fallback grasp")
        );
        let blocked = self.panels.iter().find_map(|p| match p.kind {
            Kind::Blocked(infeasible) => Some((p, infeasible)),
            _ => None,
        });
        if let Some((panel, infeasible)) = blocked {
            let whose = match panel.path.strip_suffix('.') {
                Some(path) => format!("{} for {path}", short(&model.assembly(panel.assembly).name)),
                None => model.assembly(panel.assembly).name.clone(),
            };
            title = format!(
                "{root}: the build stops at {} of {whose}, after {}",
                step_words(model, panel.assembly, infeasible.step),
                plural(placements, "placement")
            );
            let more = self.sequence.infeasible.len().saturating_sub(1);
            if more > 0 {
                let steps = if more == 1 { "step" } else { "steps" };
                title.push_str(&format!(" ({more} more {steps} cannot be built: see the diagnostics)"));
            }
        }
        let class = if blocked.is_some() { "h r" } else { "h" };
        let _ = writeln!(
            out,
            r#"<text class="{class}" x="{PAD}" y="18">{}</text>"#,
            escape(&fit(&title, width - 2.0 * PAD))
        );
        let about = "Each panel shows the assembly as it sits on its fixture for that action, from above (top: x to the right, y up) and from the front (front: x to the right, z up), the two views sharing x; parts as their bounding boxes; every build panel to one scale.";
        let mut y = 32.0;
        // Small print: its characters are narrower than the titles'.
        for line in wrap(about, (width - 2.0 * PAD) * FONT / 9.0) {
            let _ = writeln!(out, r#"<text class="s" x="{PAD}" y="{}">{}</text>"#, n(y), escape(&line));
            y += 11.0;
        }
        let mut items: Vec<(&str, &str)> = vec![
            ("p", "placed"),
            ("c", "placed now"),
            ("f", "fallback grasp"),
            ("g", "grasp contact"),
            ("o", "table, fixture"),
        ];
        if blocked.is_some() {
            items.push(("b", "cannot go in"));
            items.push(("n", "still to place"));
        }
        let mut x = PAD;
        y += 4.0;
        for (class, label) in items {
            let item_w = 24.0 + label.chars().count() as f64 * CHAR + 14.0;
            if x + item_w > width - PAD && x > PAD {
                x = PAD;
                y += 16.0;
            }
            if class == "g" {
                let _ = write!(
                    out,
                    r#"<path class="gh" d="M{a},{m}H{b}"/><path class="g" d="M{a},{m}H{b}"/><circle class="d" cx="{b}" cy="{m}" r="2.2"/>"#,
                    a = n(x + 1.0),
                    b = n(x + 17.0),
                    m = n(y - 4.0)
                );
            } else {
                let _ =
                    write!(out, r#"<rect class="{class}" x="{}" y="{}" width="18" height="10"/>"#, n(x), n(y - 9.0));
            }
            let _ = writeln!(out, r#"<text x="{}" y="{}">{}</text>"#, n(x + 24.0), n(y), escape(label));
            x += item_w;
        }
        (out, y + 12.0)
    }

    /// The cell from above in its own frame and at its own scale: table, fixtures, robot,
    /// feeder, turnover station, the assembly and where its subassemblies are built.
    fn cell_panel(&self) -> Option<String> {
        let model = self.model;
        let root = model.root?;
        let (cell_id, cell_t_root) = model.assembly(root).placement?;
        let cell = model.cell(cell_id);
        let geo = self.geometry.get(root)?;
        // Class, name and outline, in the cell frame.
        let mut shapes: Vec<(&str, String, Vec<Pt>)> = Vec::new();
        for (name, volume) in &geo.obstacles {
            for primitive in &volume.primitives {
                let local = primitive.shape.compute_local_aabb();
                let b = Aabb { min: local.mins.coords, max: local.maxs.coords };
                let points = corners(&b, &(cell_t_root * primitive.pose));
                shapes.push(("o", name.clone(), hull(points.iter().map(|c| (c.x, c.y)).collect())));
            }
        }
        let build = corners(&geo.bounds(), &cell_t_root);
        shapes.push(("c", model.assembly(root).name.clone(), hull(build.iter().map(|c| (c.x, c.y)).collect())));
        let mut marks: Vec<(&str, String, (f64, f64))> = Vec::new();
        let at = |pose: &Pose| (pose.translation.x, pose.translation.y);
        marks.push(("robot", short(&model.robot(cell.robot).name).to_string(), at(&cell.robot_base)));
        marks.push(("feeder", "feeder".to_string(), at(&cell.feeder)));
        if let Some(station) = &cell.turnover {
            marks.push(("turnover", "turnover".to_string(), at(&station.pose)));
        }
        let depth = subassembly_depth(model, root, 0);
        let fixtures = crate::motion::Fixtures::new(model, self.geometry, None);
        for d in 1..=depth {
            let label = if depth == 1 { "subassemblies".to_string() } else { format!("subassemblies, level {d}") };
            marks.push(("sub", label, at(&fixtures.at(d))));
        }
        let points = shapes.iter().flat_map(|(_, _, p)| p.iter().copied()).chain(marks.iter().map(|m| m.2));
        let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
        for (x, y) in points {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let margin = (0.06 * (hi.0 - lo.0).max(hi.1 - lo.1)).max(0.02);
        let (lo, hi) = ((lo.0 - margin, lo.1 - margin), (hi.0 + margin, hi.1 + margin));
        let (area_w, area_h) = (self.panel_w - 2.0 * PAD, self.panel_h - TITLE - FOOT);
        let scale = (area_w / (hi.0 - lo.0)).min(area_h / (hi.1 - lo.1));
        let left = PAD + (area_w - (hi.0 - lo.0) * scale) / 2.0;
        let top = TITLE + (area_h - (hi.1 - lo.1) * scale) / 2.0;
        let map = |(x, y): (f64, f64)| (left + (x - lo.0) * scale, top + (hi.1 - y) * scale);
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<text class="h" x="{PAD}" y="15">{}</text>"#,
            escape(&fit(&format!("cell {}", cell.name), self.panel_w - 2.0 * PAD))
        );
        let _ =
            writeln!(out, r#"<text class="s" x="{PAD}" y="28">from above, in the cell frame, at its own scale</text>"#);
        let (x0, y0) = map(lo);
        let (x1, y1) = map(hi);
        let _ = writeln!(
            out,
            r#"<rect class="w" x="{}" y="{}" width="{}" height="{}"/>"#,
            n(x0),
            n(y1),
            n(x1 - x0),
            n(y0 - y1)
        );
        for (class, name, polygon) in &shapes {
            let polygon: Vec<Pt> = polygon.iter().map(|&p| map(p)).collect();
            let _ = write!(out, r#"<path class="{class}" d="{}"/>"#, path_data(std::slice::from_ref(&polygon)));
            let (min_x, max_y) =
                polygon.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.1)));
            if *class == "o" {
                let _ = writeln!(
                    out,
                    r#"<text class="s" x="{}" y="{}">{}</text>"#,
                    n(min_x + 2.0),
                    n(max_y - 2.0),
                    escape(name)
                );
            } else {
                let max_x = polygon.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
                let min_y = polygon.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                // Beside the assembly, on whichever side its name fits.
                let (x, anchor) = if max_x + 3.0 + name.chars().count() as f64 * 5.0 <= self.panel_w - PAD {
                    (max_x + 3.0, "start")
                } else {
                    (min_x - 3.0, "end")
                };
                let _ = writeln!(
                    out,
                    r#"<text class="s" x="{}" y="{}" text-anchor="{anchor}">{}</text>"#,
                    n(x),
                    n(min_y + 8.0),
                    escape(name)
                );
            }
        }
        for (kind, label, point) in &marks {
            let (x, y) = map(*point);
            match *kind {
                "robot" => {
                    let _ = write!(
                        out,
                        r#"<circle class="k" cx="{}" cy="{}" r="6"/><circle class="k" cx="{}" cy="{}" r="1.5"/>"#,
                        n(x),
                        n(y),
                        n(x),
                        n(y)
                    );
                }
                "feeder" => {
                    let _ = write!(out, r#"<path class="k" d="M{},{}l5,5-5,5-5-5Z"/>"#, n(x), n(y - 5.0));
                }
                "turnover" => {
                    let _ = write!(out, r#"<path class="k" d="M{},{}a5,5 0 1 1 -5,-5m0,-2.5v5h4"/>"#, n(x + 5.0), n(y));
                }
                _ => {
                    let _ = write!(out, r#"<path class="k" d="M{},{}h10m-5,-5v10"/>"#, n(x - 5.0), n(y));
                }
            }
            let _ = writeln!(out, r#"<text class="s" x="{}" y="{}">{}</text>"#, n(x + 8.0), n(y + 3.0), escape(label));
        }
        out.push_str(&axes(x0, y0, "x", "y"));
        let bar = round_length(scale, MAX_BAR);
        let _ = writeln!(
            out,
            r#"<path class="k" d="M{a},{t}V{b}H{c}V{t}"/><text class="s" x="{}" y="{}">{} mm</text>"#,
            n(x0 + bar * scale + 4.0),
            n(self.panel_h - 10.0),
            millimetres(bar),
            a = n(x0),
            b = n(self.panel_h - 8.0),
            c = n(x0 + bar * scale),
            t = n(self.panel_h - 12.0)
        );
        Some(out)
    }

    /// One panel's content (its frame at the origin), its height, and whether it takes a
    /// whole row.
    fn panel(&self, k: usize, panel: &Panel, width: f64) -> (String, f64, bool) {
        let model = self.model;
        let view = &self.views[panel.view];
        let v = panel.view;
        let assembly = model.assembly(panel.assembly);
        let plan = self.sequence.get(panel.assembly);
        let done: &[Action] = plan.map_or(&[][..], |p| &p.actions[..panel.done.min(p.actions.len())]);
        let frame = |w: f64, h: f64| {
            format!("<rect class=\"w\" x=\"1\" y=\"1\" width=\"{}\" height=\"{}\"/>\n", n(w - 2.0), n(h - 2.0))
        };
        let mut out = String::new();
        // A subassembly by its own name and where it goes: `turret for west`; a name too
        // long is cut before where it goes.
        let (whose, goes) = match panel.path.strip_suffix('.') {
            Some(path) => (short(&assembly.name), format!(" for {path}")),
            None => (assembly.name.as_str(), String::new()),
        };
        let title_w = self.panel_w - 2.0 * PAD;
        let action = self.action(panel);
        let blocked = match panel.kind {
            Kind::Blocked(infeasible) => Some(infeasible),
            _ => None,
        };
        let (first, second, class) = match (&panel.kind, action) {
            (Kind::Place(_), Some(action)) => {
                let instance = &assembly.instances[action.instance];
                let what = match instance.kind {
                    InstanceKind::Part(t) => short(&model.part_type(t).name).to_string(),
                    InstanceKind::Subassembly(s) => short(&model.assembly(s).name).to_string(),
                };
                let grasp = short(&model.grasp(action.grasp).name);
                let fallback = if action.fallback { " (fallback)" } else { "" };
                let full = format!("place {}: {what} · {grasp}{fallback}", instance.name);
                // Too long: the type goes first, then the end of the part's name.
                let second = if full.chars().count() as f64 * CHAR <= title_w {
                    full
                } else {
                    fit_keeping(&format!("place {}", instance.name), &format!(" · {grasp}{fallback}"), title_w)
                };
                (
                    fit_keeping(
                        &format!("{}. {whose}", k + 1),
                        &format!("{goes} · {}", step_words(model, panel.assembly, instance.step)),
                        title_w,
                    ),
                    second,
                    if action.fallback { "r" } else { "" },
                )
            }
            (Kind::Turn, _) => (
                fit_keeping(&format!("{}. {whose}", k + 1), &format!("{goes} · turn over"), title_w),
                match view.orientation {
                    // Its words name its direction already.
                    Orientation::Tilted { .. } => format!("now {}", view.orientation.words()),
                    other => format!("now {} ({})", other.words(), other.name()),
                },
                "u",
            ),
            (Kind::TurnPicked, _) => (
                fit_keeping(&format!("{}. {whose}", k + 1), &format!("{goes} · turn over"), title_w),
                format!("{} before it is picked up", view.orientation.words()),
                "u",
            ),
            (Kind::Blocked(infeasible), _) => (
                fit_keeping(
                    &format!("× {whose}"),
                    &format!("{goes} · {}", step_words(model, panel.assembly, infeasible.step)),
                    title_w,
                ),
                format!("cannot be built ({})", infeasible.to_diagnostic(model).code.as_str()),
                "r",
            ),
            (Kind::Place(_), None) => (String::new(), String::new(), ""),
        };
        let _ = writeln!(out, r#"<text x="{PAD}" y="14">{}</text>"#, escape(&fit(&first, title_w)));
        let class = if class.is_empty() { String::new() } else { format!(r#" class="{class}""#) };
        let _ = writeln!(out, r#"<text{class} x="{PAD}" y="28">{}</text>"#, escape(&fit(&second, title_w)));
        let _ = writeln!(out, r##"<use href="#v{v}"/>"##);
        let mut placed = vec![false; view.parts.len()];
        for a in done {
            if let Some(p) = placed.get_mut(a.instance) {
                *p = true;
            }
        }
        // Parts of the blocked step: those that cannot go in, and the rest still to place.
        let mut marked: Vec<(usize, &str)> = Vec::new();
        if let Some(infeasible) = blocked {
            marked.extend(infeasible.parts.iter().map(|(i, _)| (*i, "b")));
            if let Some(step) = assembly.steps.get(infeasible.step) {
                for &m in &step.members {
                    if !placed.get(m).copied().unwrap_or(true) && !marked.iter().any(|(i, _)| *i == m) {
                        marked.push((m, "n"));
                    }
                }
            }
        }
        if let Some(action) = action {
            marked.push((action.instance, if action.fallback { "f" } else { "c" }));
        }
        marked.retain(|(i, _)| *i < view.parts.len());
        // Still to place under what cannot go in, and both over what is placed.
        marked.sort_by_key(|(_, class)| *class != "n");
        let mut by_height: Vec<usize> = (0..view.parts.len()).filter(|&i| placed[i]).collect();
        by_height.sort_by(|&a, &b| view.parts[a].height.total_cmp(&view.parts[b].height).then(a.cmp(&b)));
        let mut by_depth: Vec<usize> = (0..view.parts.len()).filter(|&i| placed[i]).collect();
        by_depth.sort_by(|&a, &b| view.parts[b].depth.total_cmp(&view.parts[a].depth).then(a.cmp(&b)));
        for (prefix, order) in [("t", &by_height), ("s", &by_depth)] {
            for &i in order {
                let _ = write!(out, r##"<use href="#{prefix}{v}-{i}" class="p"/>"##);
            }
            for &(i, class) in &marked {
                let _ = write!(out, r##"<use href="#{prefix}{v}-{i}" class="{class}"/>"##);
            }
            out.push('\n');
        }
        if let Some(action) = action {
            out.push_str(&self.contacts(view, action));
        }
        // The parts that cannot go in by their numbers in the note (names would cover one
        // another on small parts).
        let number = |i: usize| blocked.and_then(|inf| inf.parts.iter().position(|(p, _)| *p == i)).map(|k| k + 1);
        for &(i, class) in &marked {
            let points = view.parts[i].top.iter().flatten();
            let (lo, hi) = points
                .fold(((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY)), |(lo, hi), p| {
                    ((lo.0.min(p.0), lo.1.min(p.1)), (hi.0.max(p.0), hi.1.max(p.1)))
                });
            if let (Some(number), true) = (number(i), class == "b" && lo.0.is_finite()) {
                let _ = writeln!(
                    out,
                    r#"<text class="m" x="{}" y="{}" text-anchor="middle">{number}</text>"#,
                    n((lo.0 + hi.0) / 2.0),
                    n((lo.1 + hi.1) / 2.0 + 3.5),
                );
            }
        }
        let _ = writeln!(out, r##"<use href="#bar" x="{}" y="{}"/>"##, n(self.box_left), n(self.panel_h - 8.0));
        let Some(infeasible) = blocked else { return (frame(self.panel_w, self.panel_h) + &out, self.panel_h, false) };
        // The note beside the views: the diagnostic's headline and each part's reasons.
        let note_left = self.panel_w + PAD;
        let note_w = (width - note_left - PAD).max(12.0 * CHAR);
        let diagnostic = infeasible.to_diagnostic(model);
        let mut lines = wrap(&format!("{}: {}", diagnostic.code.as_str(), diagnostic.message), note_w);
        for (k, (i, reasons)) in infeasible.reasons(model).into_iter().enumerate() {
            lines.extend(wrap(&format!("{}. `{}`: {reasons}", k + 1, assembly.instances[i].name), note_w));
        }
        if let Some(help) = &diagnostic.help {
            lines.extend(wrap(&format!("help: {help}"), note_w));
        }
        if lines.len() > MAX_NOTE_LINES {
            lines.truncate(MAX_NOTE_LINES - 1);
            lines.push("… (the diagnostics say the rest)".to_string());
        }
        let height = self.panel_h.max(TITLE + lines.len() as f64 * LINE + PAD);
        for (line_k, line) in lines.iter().enumerate() {
            let class = if line_k == 0 { r#" class="r""# } else { "" };
            let _ = writeln!(
                out,
                r#"<text{class} x="{}" y="{}">{}</text>"#,
                n(note_left),
                n(TITLE + 2.0 + line_k as f64 * LINE),
                escape(line)
            );
        }
        (frame(width, height) + &out, height, true)
    }

    /// Where the grasp of `action` touches its part, in both views: the line between the
    /// fingers, or the point a press pushes on.
    fn contacts(&self, view: &View, action: &Action) -> String {
        let Some(option) = view.geo.parts.get(action.instance).and_then(|p| {
            p.grasps
                .get(action.option)
                .filter(|o| o.grasp == action.grasp)
                .or_else(|| p.grasps.iter().find(|o| o.grasp == action.grasp))
        }) else {
            return String::new();
        };
        let mut out = String::new();
        for side in [false, true] {
            let project = |c: &Point3<f64>| if side { view.side_point(c.x, c.z) } else { view.top_point(c.x, c.y) };
            let points: Vec<Pt> = option.contacts.iter().map(project).collect();
            if let [a, b] = points.as_slice()
                && ((a.0 - b.0).abs() > 0.5 || (a.1 - b.1).abs() > 0.5)
            {
                let d = format!("M{},{}L{},{}", n(a.0), n(a.1), n(b.0), n(b.1));
                let _ = write!(out, r#"<path class="gh" d="{d}"/><path class="g" d="{d}"/>"#);
            }
            for p in &points {
                let _ = write!(out, r#"<circle class="d" cx="{}" cy="{}" r="2.2"/>"#, n(p.0), n(p.1));
            }
        }
        out.push('\n');
        out
    }
}

/// Two arrows from (`x`, `y`): right, labelled `across`, and up, labelled `up`.
fn axes(x: f64, y: f64, across: &str, up: &str) -> String {
    let (x, y) = (x + 4.0, y - 4.0);
    format!(
        r#"<path class="x" d="M{a},{b}h14m-3,-2 3,2-3,2M{a},{b}v-14m-2,3 2,-3 2,3"/><text class="s" x="{}" y="{}">{across}</text><text class="s" x="{}" y="{}">{up}</text>"#,
        n(x + 16.0),
        n(y + 3.0),
        n(x - 2.5),
        n(y - 16.0),
        a = n(x),
        b = n(y)
    )
}

/// How deep subassemblies nest under `assembly` (0: none).
fn subassembly_depth(model: &Model, assembly: AssemblyId, level: usize) -> usize {
    if level > 128 {
        return level;
    }
    model
        .assembly(assembly)
        .instances
        .iter()
        .filter_map(|i| match i.kind {
            InstanceKind::Subassembly(s) => Some(subassembly_depth(model, s, level + 1)),
            InstanceKind::Part(_) => None,
        })
        .max()
        .map_or(level, |d| d.max(level))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::driver::{self, CompileOptions, Until};
    use crate::source::FsWorld;

    fn compile(text: &str) -> driver::Compiled {
        let options = CompileOptions { until: Until::Plan, ..Default::default() };
        driver::compile(&FsWorld, Path::new("drawn.asm"), text.to_string(), &options, &|_| {})
    }

    /// A 6x6 plate with a 1x1 brick on it, and a subassembly of one 1x1 brick placed beside.
    const YARD: &str = "use std::lego::{plate_6x6, brick_1x1}
use std::cells::workbench

assembly yard in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    assembly post {
        grid (1 stud, 1 stud, 1 plate)
        step \"brick\" { brick: brick_1x1 at (0, 0) level 0 }
    }
    step \"base\" { base: plate_6x6 at (0, 0) level 0 }
    step \"a <b> & 'c'\" { low: brick_1x1 at (-2.5, -2.5) level 1 }
    step \"post\" { pole: post at (2.5, 2.5) level 1 }
}
";

    fn area(polygon: &[Pt]) -> f64 {
        let twice: f64 = (0..polygon.len())
            .map(|k| {
                let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum();
        twice.abs() / 2.0
    }

    fn instance(model: &Model, assembly: AssemblyId, name: &str) -> usize {
        model.assembly(assembly).instances.iter().position(|i| i.name == name).expect("an instance")
    }

    fn view<'a>(layout: &'a Layout, model: &Model, name: &str) -> &'a View<'a> {
        layout.views.iter().find(|v| model.assembly(v.assembly).name.ends_with(name)).expect("a view")
    }

    #[test]
    fn every_panel_is_drawn_to_one_scale() {
        let compiled = compile(YARD);
        let planned = compiled.plan().expect("the yard builds");
        let model = &compiled.checked.model;
        let layout = Layout::new(model, &planned.analyzed.geometry, &planned.sequence);
        let (root, post) = (view(&layout, model, "yard"), view(&layout, model, "post"));
        let plate = &root.parts[instance(model, root.assembly, "base")];
        let brick = &post.parts[0];
        let (plate_px, brick_px) = (area(&plate.top[0]), area(&brick.top[0]));
        // Each panel scaled to fit would draw the lone brick as large as the plate.
        assert!(brick_px < plate_px / 20.0, "brick {brick_px} px², plate {plate_px} px²");
        let size = |g: &AssemblyGeometry, i: usize| {
            let e = g.parts[i].local_bounds.extent();
            e.x * e.y
        };
        let expected = size(post.geo, 0) / size(root.geo, instance(model, root.assembly, "base"));
        assert!((brick_px / plate_px - expected).abs() < 0.01 * expected, "{} vs {expected}", brick_px / plate_px);
        // The brick placed in the yard is as large as the one in the subassembly's panel.
        let low = &root.parts[instance(model, root.assembly, "low")];
        assert!((area(&low.top[0]) - brick_px).abs() < 0.5, "{} vs {brick_px}", area(&low.top[0]));
    }

    #[test]
    fn the_front_view_draws_a_brick_at_level_1_on_top_of_the_plate_at_level_0() {
        let compiled = compile(YARD);
        let planned = compiled.plan().expect("the yard builds");
        let model = &compiled.checked.model;
        let layout = Layout::new(model, &planned.analyzed.geometry, &planned.sequence);
        let root = view(&layout, model, "yard");
        let span = |i: usize| {
            let ys = root.parts[i].side.iter().flatten().map(|p| p.1);
            ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)))
        };
        let (plate_top, plate_bottom) = span(instance(model, root.assembly, "base"));
        let (brick_top, brick_bottom) = span(instance(model, root.assembly, "low"));
        // Down the page is down: the brick's underside is the plate's top face.
        assert!(
            (brick_bottom - plate_top).abs() < 0.5,
            "brick ends at {brick_bottom} px, plate begins at {plate_top} px"
        );
        assert!(brick_top < plate_top && plate_top < plate_bottom);
        // 9.6 mm of brick over 3.2 mm of plate, one scale for both.
        let ratio = (brick_bottom - brick_top) / (plate_bottom - plate_top);
        assert!((ratio - 3.0).abs() < 0.1, "{ratio}");
    }

    #[test]
    fn the_drawing_has_a_legend_titles_naming_assembly_and_step_and_escaped_names() {
        let compiled = compile(YARD);
        let planned = compiled.plan().expect("the yard builds");
        let model = &compiled.checked.model;
        let svg = render(model, &planned.analyzed.geometry, &planned.sequence);
        assert!(roxmltree::Document::parse(&svg).is_ok(), "well-formed XML");
        for label in ["placed", "placed now", "fallback grasp", "grasp contact", "table, fixture", "20 mm"] {
            assert!(svg.contains(&format!(">{label}</text>")), "legend or scale bar `{label}`");
        }
        assert!(svg.contains("step 2 &quot;a &lt;b&gt; &amp; &apos;c&apos;&quot;"), "{svg}");
        assert!(!svg.contains("a <b>"));
        assert!(svg.contains(">3. post for pole · step 1 &quot;brick&quot;</text>"), "{svg}");
        assert!(svg.contains(">place brick: brick_1x1 · pinch_x</text>"), "{svg}");
        assert_eq!(svg.matches(r#"<g class="panel""#).count(), 4);
        assert_eq!(svg, render(model, &planned.analyzed.geometry, &planned.sequence), "the same bytes every time");
    }

    #[test]
    fn a_turnover_has_a_panel_of_its_own_drawn_turned() {
        let compiled = compile(include_str!("../../examples/bridge.asm"));
        let planned = compiled.plan().expect("the bridge builds");
        let model = &compiled.checked.model;
        let layout = Layout::new(model, &planned.analyzed.geometry, &planned.sequence);
        let kinds: Vec<&str> = layout
            .panels
            .iter()
            .map(|p| match p.kind {
                Kind::Place(_) => "place",
                Kind::Turn => "turn",
                Kind::TurnPicked => "picked",
                Kind::Blocked(_) => "blocked",
            })
            .collect();
        assert_eq!(kinds, ["place", "place", "place", "turn", "place"]);
        let turned = &layout.views[layout.panels[3].view];
        assert_eq!(turned.orientation, Orientation::ZDown);
        // Upside down, the deck is below the pillars.
        let lowest = |i: usize| turned.parts[i].side.iter().flatten().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let (deck, west) = (instance(model, turned.assembly, "deck"), instance(model, turned.assembly, "west"));
        assert!(lowest(deck) > lowest(west) + 1.0);
        let svg = layout.svg();
        assert!(
            svg.contains(">4. bridge · turn over</text>") && svg.contains(">now upside down (-z up)</text>"),
            "{svg}"
        );
    }

    #[test]
    fn a_build_that_stops_is_drawn_up_to_the_step_with_its_blocked_parts_marked() {
        let text = "use std::lego::{plate_6x6, brick_2x2, brick_1x2}
use std::grasps::{pinch_x, pinch_y}
use std::robots::kr5_sixx

cell pinches {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y
    feeder at (250 mm, -300 mm, 0)
}

assembly boxed in pinches at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step \"plate\" { plate: plate_6x6 at (0, 0) level 0 }
    step \"ring\" {
        mid: brick_1x2 at (0, 0) level 1
        west: brick_2x2 at (-2, 0) level 1
        east: brick_2x2 at (2, 0) level 1
        north: brick_2x2 at (0, 1.5) level 1
        south: brick_2x2 at (0, -1.5) level 1
    }
    west before mid
    north before mid
}
";
        let compiled = compile(text);
        assert!(compiled.plan().is_none());
        let stopped = compiled.stopped.as_ref().expect("sequencing stopped at `ring`");
        let model = &compiled.checked.model;
        let infeasible = &stopped.sequence.infeasible[0];
        let layout = Layout::new(model, &stopped.analyzed.geometry, &stopped.sequence);
        assert_eq!(layout.panels.len(), 2, "the plate, then the step that stops");
        assert!(matches!(layout.panels[1].kind, Kind::Blocked(_)));
        let svg = layout.svg();
        assert!(roxmltree::Document::parse(&svg).is_ok());
        let blocked: Vec<usize> = infeasible.parts.iter().map(|(i, _)| *i).collect();
        assert!(!blocked.is_empty());
        for i in 0..model.assembly(infeasible.assembly).instances.len() {
            let marked = svg.contains(&format!(r##"<use href="#t0-{i}" class="b"/>"##));
            assert_eq!(marked, blocked.contains(&i), "instance {i}");
        }
        assert!(svg.contains(">cannot be built (E0801)</text>"), "{svg}");
        assert!(svg.contains("`mid`: grasp `pinch_x` hits"), "{svg}");
        assert!(svg.contains(r#"<text class="m" "#), "the blocked parts are numbered in the view");
    }

    #[test]
    fn a_fixture_reaching_past_the_view_is_cut_at_its_edge() {
        let square = [(-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)];
        let cut = clip(&square, (0.0, 0.0), (10.0, 10.0));
        assert!((area(&cut) - 25.0).abs() < 1e-9, "{cut:?}");
        assert!(clip(&square, (6.0, 6.0), (10.0, 10.0)).is_empty());
        let corners = hull(vec![(0.0, 0.0), (1.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)]);
        assert_eq!(corners.len(), 4, "{corners:?}");
    }
}
