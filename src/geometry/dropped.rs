//! Grasps that can never hold a part, whatever the order: ruled out by the geometry (too
//! wide, contact above the part, the tool hits a fixture) or by the robot (the reach
//! stage's [`Reach`] mask). The reasons are data; [`Dropped::describe`] and
//! [`never_usable`]'s W0703 warnings are the only places that word them.

use std::collections::HashMap;

use super::{Geometry, Orientation};
use crate::diag::{Code, Diagnostic};
use crate::model::{AssemblyId, GraspId, InstanceKind, Model, PartTypeId};

/// Why a grasp cannot be used on a part at all, whatever the order.
#[derive(Clone, Debug, PartialEq)]
pub enum Dropped {
    /// The part plus clearance is wider than the gripper opens.
    TooWide { needed: f64, opening: f64 },
    /// The contact height lies above the part.
    AbovePart { contact: f64, height: f64 },
    /// The tool's volume hits a fixture of the cell or the build surface.
    HitsObstacle { name: String },
    /// The tool reaches into the part it holds (its palm or a link past the fingers).
    IntoHeldPart,
    /// No collision-free arm configuration puts the tool there; `beyond` is how far the
    /// place lies outside the arm's reach (0 when within it), `hit` what the arm hits in a
    /// pose that reaches it (if one does).
    Unreachable { beyond: f64, hit: Option<String> },
}

/// The grasps the cell's robot cannot use where each part goes, found by the reach stage
/// (`motion::reach`) once the robot is loaded: a mask over the geometry, which itself
/// never changes after it is built. Empty without a robot.
#[derive(Default, Debug)]
pub struct Reach {
    /// Per assembly and part: the unusable options (indices into `Placed::grasps`), with
    /// their grasp and the reason.
    pub unusable: HashMap<(AssemblyId, Orientation, usize), Vec<Unusable>>,
}

/// An option's index into `Placed::grasps`, its grasp, and why the robot cannot use it.
pub type Unusable = (usize, GraspId, Dropped);

impl Reach {
    /// Whether option `option` of part `part` of `assembly`, built in `orientation`, may be
    /// used.
    pub fn usable(&self, assembly: AssemblyId, orientation: Orientation, part: usize, option: usize) -> bool {
        self.unusable.get(&(assembly, orientation, part)).is_none_or(|list| list.iter().all(|(o, _, _)| *o != option))
    }

    /// The grasps of a part the robot cannot use, with the reason.
    pub fn dropped(
        &self,
        assembly: AssemblyId,
        orientation: Orientation,
        part: usize,
    ) -> impl Iterator<Item = (GraspId, &Dropped)> {
        self.unusable.get(&(assembly, orientation, part)).into_iter().flatten().map(|(_, g, why)| (*g, why))
    }
}

impl Dropped {
    /// In words, after the grasp's name: "needs an opening of 20.0 mm; ...".
    pub fn describe(&self) -> String {
        match self {
            Dropped::TooWide { needed, opening } => {
                format!("needs an opening of {:.1} mm; the gripper opens {:.1} mm", needed * 1e3, opening * 1e3)
            }
            Dropped::AbovePart { contact, height } => {
                format!("holds parts {:.1} mm up; the part is {:.1} mm high", contact * 1e3, height * 1e3)
            }
            Dropped::HitsObstacle { name } => format!("the tool hits {name}"),
            Dropped::IntoHeldPart => {
                "the tool reaches into the part it holds (its palm, or a link below the finger tips)".to_string()
            }
            Dropped::Unreachable { beyond, .. } if self.beyond_reach() => {
                format!("is {} beyond the arm's reach", distance_words(*beyond))
            }
            Dropped::Unreachable { hit: Some(hit), .. } => format!("no collision-free arm pose reaches it ({hit})"),
            Dropped::Unreachable { hit: None, .. } => {
                "inverse kinematics finds no arm pose that reaches it".to_string()
            }
        }
    }
}

/// A distance beyond reach, metres, in words: "120 mm", or "far" when it is too large to
/// print or not a number (`check` keeps positions within 1000 m, but no sentence reads
/// "inf mm").
fn distance_words(beyond: f64) -> String {
    if beyond > 1e6 || beyond.is_nan() { "far".to_string() } else { format!("{:.0} mm", beyond * 1e3) }
}

impl Dropped {
    /// Whether this is a place outside the arm's reach (not a pose within it that collides
    /// or that inverse kinematics does not find).
    pub fn beyond_reach(&self) -> bool {
        matches!(self, Dropped::Unreachable { beyond, .. } if *beyond > 0.0 || beyond.is_nan())
    }

    /// Whether two parts' reasons make one sentence of a W0703 warning: the same kind with
    /// the same numbers or names (how far beyond reach is summed up as the farthest).
    fn same_sentence(&self, other: &Dropped) -> bool {
        match (self, other) {
            (Dropped::TooWide { opening: a, .. }, Dropped::TooWide { opening: b, .. }) => a == b,
            (Dropped::AbovePart { .. }, Dropped::AbovePart { .. }) => true,
            (Dropped::IntoHeldPart, Dropped::IntoHeldPart) => true,
            (Dropped::HitsObstacle { name: a }, Dropped::HitsObstacle { name: b }) => a == b,
            (Dropped::Unreachable { beyond: a, hit: x }, Dropped::Unreachable { beyond: b, hit: y }) => {
                let beyond = |d: f64| d > 0.0 || d.is_nan();
                match (beyond(*a), beyond(*b)) {
                    (true, true) => true,
                    (false, false) => x == y,
                    _ => false,
                }
            }
            _ => false,
        }
    }

    /// After "grasp `g` can never hold N parts of `a`: ", for `count` parts, the farthest
    /// `farthest` metres beyond reach.
    fn for_parts(&self, count: usize, farthest: f64) -> String {
        let one = count == 1;
        let (they, them) = if one { ("it", "it") } else { ("they", "them") };
        match self {
            Dropped::TooWide { opening, .. } => {
                format!("{they} {} too wide for its {:.1} mm opening", if one { "is" } else { "are" }, opening * 1e3)
            }
            Dropped::AbovePart { .. } => format!("its contact height is above {them}"),
            Dropped::HitsObstacle { name } => format!("the tool hits {name}"),
            Dropped::IntoHeldPart => {
                format!("the tool reaches into {them} (its palm, or a link below the finger tips)")
            }
            Dropped::Unreachable { .. } if self.beyond_reach() => {
                let how_far = distance_words(farthest);
                let verb = if one {
                    "lies"
                } else if how_far == "far" {
                    "lie"
                } else {
                    "lie up to"
                };
                format!("{they} {verb} {how_far} beyond the arm's reach")
            }
            Dropped::Unreachable { hit: Some(hit), .. } => {
                format!("the arm reaches {them} only through a collision ({hit})")
            }
            Dropped::Unreachable { hit: None, .. } => {
                format!("inverse kinematics finds no arm pose that reaches {them}")
            }
        }
    }
}

/// The parts of one assembly that one grasp can never hold for one reason.
struct NeverUsable<'a> {
    assembly: AssemblyId,
    grasp: GraspId,
    reason: &'a Dropped,
    parts: Vec<usize>,
    /// The farthest beyond reach, metres (0 for other reasons).
    farthest: f64,
}

impl NeverUsable<'_> {
    /// W0703 at the first part, the next four as secondary labels.
    fn to_diagnostic(&self, model: &Model) -> Diagnostic {
        let asm = model.assembly(self.assembly);
        let count = self.parts.len();
        let noun = if count == 1 { "part" } else { "parts" };
        let why = self.reason.for_parts(count, self.farthest);
        let grasp = &model.grasp(self.grasp).name;
        let mut d = Diagnostic::new(
            Code::GraspDropped,
            asm.instances[self.parts[0]].span,
            format!("grasp `{grasp}` can never hold {count} {noun} of `{}`: {why}", asm.name),
        )
        .label(format!("`{}`", asm.instances[self.parts[0]].name));
        for &i in self.parts.iter().skip(1).take(4) {
            d = d.with_secondary(asm.instances[i].span, format!("`{}`", asm.instances[i].name));
        }
        let more = if count > 5 { format!(" ({} more not shown)", count - 5) } else { String::new() };
        d.help(format!("the sequencer uses their other grasps{more}"))
    }
}

/// One warning per assembly, grasp and reason, naming the parts the grasp can never hold:
/// the grasps the geometry rules out, or with `reach`, those the robot cannot use. A
/// pinch too narrow for a part type that only fallbacks fit is left out: `check`'s W0509
/// names that cause once, with the parts.
pub fn never_usable(model: &Model, geometry: &Geometry, reach: Option<&Reach>) -> Vec<Diagnostic> {
    let cell_grasps = model.root.and_then(|r| model.assembly(r).placement).map(|(c, _)| &model.cell(c).grasps);
    let mut fits: HashMap<PartTypeId, crate::check::GraspFit> = HashMap::new();
    let mut told_by_check = |assembly: AssemblyId, part: usize, grasp: GraspId, reason: &Dropped| {
        let (Some(grasps), InstanceKind::Part(t)) = (cell_grasps, &model.assembly(assembly).instances[part].kind)
        else {
            return false;
        };
        let fit = fits.entry(*t).or_insert_with(|| crate::check::grasp_fit(model, grasps, *t));
        matches!(reason, Dropped::TooWide { .. } | Dropped::AbovePart { .. })
            && fit.reported()
            && fit.unusable.iter().any(|(g, _)| *g == grasp)
    };
    let mut groups: Vec<NeverUsable> = Vec::new();
    for geo in &geometry.assemblies {
        for (i, part) in geo.parts.iter().enumerate() {
            let dropped: Vec<(GraspId, &Dropped)> = match reach {
                Some(reach) => reach.dropped(geo.assembly, geo.orientation, i).collect(),
                None => part.dropped.iter().map(|(g, why)| (*g, why)).collect(),
            };
            for (grasp, reason) in dropped {
                if told_by_check(geo.assembly, i, grasp, reason) {
                    continue;
                }
                let beyond = match reason {
                    Dropped::Unreachable { beyond, .. } => *beyond,
                    _ => 0.0,
                };
                let same = |g: &&mut NeverUsable| {
                    g.assembly == geo.assembly && g.grasp == grasp && g.reason.same_sentence(reason)
                };
                match groups.iter_mut().find(same) {
                    Some(group) => {
                        group.parts.push(i);
                        group.farthest = group.farthest.max(beyond);
                    }
                    None => groups.push(NeverUsable {
                        assembly: geo.assembly,
                        grasp,
                        reason,
                        parts: vec![i],
                        farthest: beyond,
                    }),
                }
            }
        }
    }
    groups.iter().map(|g| g.to_diagnostic(model)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_part_and_many_are_worded_apart() {
        let wide = Dropped::TooWide { needed: 0.082, opening: 0.068 };
        assert_eq!(wide.for_parts(1, 0.0), "it is too wide for its 68.0 mm opening");
        assert_eq!(wide.for_parts(3, 0.0), "they are too wide for its 68.0 mm opening");
        let far = Dropped::Unreachable { beyond: 0.04, hit: None };
        assert_eq!(far.for_parts(1, 0.04), "it lies 40 mm beyond the arm's reach");
        assert_eq!(far.for_parts(2, 0.25), "they lie up to 250 mm beyond the arm's reach");
        let hit = Dropped::Unreachable { beyond: 0.0, hit: Some("link_3 hits `feeder`".into()) };
        assert_eq!(hit.for_parts(2, 0.0), "the arm reaches them only through a collision (link_3 hits `feeder`)");
        assert_eq!(wide.describe(), "needs an opening of 82.0 mm; the gripper opens 68.0 mm");
        assert_eq!(far.describe(), "is 40 mm beyond the arm's reach");
        for huge in [f64::INFINITY, f64::NAN, 1e297] {
            let far = Dropped::Unreachable { beyond: huge, hit: None };
            assert_eq!(far.describe(), "is far beyond the arm's reach");
            assert_eq!(far.for_parts(2, huge), "they lie far beyond the arm's reach");
        }
        assert!(!Dropped::Unreachable { beyond: -0.1, hit: None }.beyond_reach());
    }

    #[test]
    fn reasons_share_a_sentence_only_when_their_words_would_match() {
        let far = |beyond| Dropped::Unreachable { beyond, hit: None };
        assert!(far(0.01).same_sentence(&far(0.3)), "how far is summed up as the farthest");
        assert!(!far(0.01).same_sentence(&far(0.0)));
        let wide = |opening| Dropped::TooWide { needed: 0.1, opening };
        assert!(!wide(0.068).same_sentence(&wide(0.05)));
        let hits = |name: &str| Dropped::HitsObstacle { name: name.into() };
        assert!(hits("`feeder`").same_sentence(&hits("`feeder`")));
        assert!(!hits("`feeder`").same_sentence(&hits("the build surface")));
        assert!(!hits("`feeder`").same_sentence(&far(0.0)));
    }
}
