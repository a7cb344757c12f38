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
    /// No collision-free arm configuration puts the tool there; `stretch` is how far from
    /// the arm's shoulder the flange would be, against how far it gets, `hit` what the arm
    /// hits in a pose that reaches it (if one does).
    Unreachable { stretch: Stretch, hit: Option<String> },
}

/// Where the flange would have to be, measured from the arm's shoulder (the origin of
/// its first joint that is not a base yaw, on the side the yaw can turn it to), against
/// the farthest the flange gets from there over the joints' ranges. Beyond that no arm
/// pose exists; within it, the tool's angle there may still be out of the wrist's range.
#[derive(Clone, Debug, PartialEq)]
pub struct Stretch {
    /// The shoulder joint's name (the KR5's `shoulder_pitch`, axis 2).
    pub shoulder: String,
    /// From the shoulder to the flange's target, metres.
    pub needed: f64,
    /// The farthest the flange gets from the shoulder, metres.
    pub reach: f64,
}

impl Stretch {
    /// How far the flange's target lies outside the reach (negative within it).
    pub fn beyond(&self) -> f64 {
        self.needed - self.reach
    }

    /// "the flange would be 745 mm from the arm's shoulder (joint `shoulder_pitch`), and it
    /// gets at most 676 mm from it", with `up_to` before the distance for several parts.
    fn words(&self, up_to: &str) -> String {
        format!(
            "the flange would be {up_to}{} from the arm's shoulder (joint `{}`), and it gets at most {} from it",
            distance_words(self.needed),
            self.shoulder,
            distance_words(self.reach)
        )
    }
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
            Dropped::Unreachable { stretch, .. } if self.beyond_reach() => {
                format!("is {} beyond the arm's reach: {}", distance_words(stretch.beyond()), stretch.words(""))
            }
            Dropped::Unreachable { hit: Some(hit), .. } => format!("no collision-free arm pose reaches it ({hit})"),
            Dropped::Unreachable { hit: None, stretch } => format!(
                "inverse kinematics finds no arm pose that reaches it, though it is within reach: {}; no pose was found that holds the tool at that angle there",
                stretch.words("")
            ),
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
        matches!(self, Dropped::Unreachable { stretch, .. } if stretch.beyond() > 0.0 || stretch.beyond().is_nan())
    }

    /// From the shoulder to where the flange would be, metres (0 for other reasons): the
    /// part of a group to quote.
    fn needed(&self) -> f64 {
        match self {
            Dropped::Unreachable { stretch, .. } if !stretch.needed.is_nan() => stretch.needed,
            Dropped::Unreachable { .. } => f64::INFINITY,
            _ => 0.0,
        }
    }

    /// Whether two parts' reasons make one sentence of a W0703 warning: the same kind with
    /// the same numbers or names (how far beyond reach is summed up as the farthest).
    fn same_sentence(&self, other: &Dropped) -> bool {
        match (self, other) {
            (Dropped::TooWide { opening: a, .. }, Dropped::TooWide { opening: b, .. }) => a == b,
            (Dropped::AbovePart { .. }, Dropped::AbovePart { .. }) => true,
            (Dropped::IntoHeldPart, Dropped::IntoHeldPart) => true,
            (Dropped::HitsObstacle { name: a }, Dropped::HitsObstacle { name: b }) => a == b,
            (Dropped::Unreachable { hit: x, .. }, Dropped::Unreachable { hit: y, .. }) => {
                match (self.beyond_reach(), other.beyond_reach()) {
                    (true, true) => true,
                    (false, false) => x == y,
                    _ => false,
                }
            }
            _ => false,
        }
    }

    /// After "grasp `g` can never hold N parts of `a`: ", for `count` parts, of which
    /// `farthest` is the reason of the one farthest from the arm's shoulder.
    fn for_parts(&self, count: usize, farthest: &Dropped) -> String {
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
            Dropped::Unreachable { stretch, .. } if self.beyond_reach() => {
                let stretch = match farthest {
                    Dropped::Unreachable { stretch, .. } => stretch,
                    _ => stretch,
                };
                let how_far = distance_words(stretch.beyond());
                let (verb, up_to) = if one {
                    ("lies", "")
                } else if how_far == "far" {
                    ("lie", "")
                } else {
                    ("lie up to", "up to ")
                };
                format!("{they} {verb} {how_far} beyond the arm's reach: {}", stretch.words(up_to))
            }
            Dropped::Unreachable { hit: Some(hit), .. } => {
                format!("the arm reaches {them} only through a collision ({hit})")
            }
            Dropped::Unreachable { hit: None, stretch } => {
                let stretch = match farthest {
                    Dropped::Unreachable { stretch, .. } => stretch,
                    _ => stretch,
                };
                let up_to = if one { "" } else { "up to " };
                format!(
                    "inverse kinematics finds no arm pose that reaches {them}, though {they} {} within reach: {}; no pose was found that holds the tool at that angle there",
                    if one { "is" } else { "are" },
                    stretch.words(up_to)
                )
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
    /// The reason of the part farthest from the arm's shoulder (`reason` for other kinds).
    farthest: &'a Dropped,
    /// How many of `parts` no grasp holds in this view at all.
    stranded: usize,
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
        let help = match self.stranded {
            0 => format!("the sequencer uses their other grasps{more}"),
            n if n == count => {
                let them = if count == 1 { "it" } else { "them" };
                format!(
                    "no other grasp holds {them} either: the step that places {them} cannot be built this way up{more}"
                )
            }
            n => format!(
                "the sequencer uses the other grasps of {} of them; no other grasp holds {} this way up{more}",
                count - n,
                crate::diag::count(n, "part"),
            ),
        };
        d.help(help)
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
            let stranded =
                (0..part.grasps.len()).all(|o| reach.is_some_and(|r| !r.usable(geo.assembly, geo.orientation, i, o)));
            for (grasp, reason) in dropped {
                if told_by_check(geo.assembly, i, grasp, reason) {
                    continue;
                }
                let same = |g: &&mut NeverUsable| {
                    g.assembly == geo.assembly && g.grasp == grasp && g.reason.same_sentence(reason)
                };
                match groups.iter_mut().find(same) {
                    Some(group) => {
                        group.parts.push(i);
                        group.stranded += usize::from(stranded);
                        if reason.needed() > group.farthest.needed() {
                            group.farthest = reason;
                        }
                    }
                    None => groups.push(NeverUsable {
                        assembly: geo.assembly,
                        grasp,
                        reason,
                        parts: vec![i],
                        farthest: reason,
                        stranded: usize::from(stranded),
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

    /// The flange `needed` metres from the KR5's shoulder, which it gets 0.7 m from.
    fn stretch(needed: f64) -> Stretch {
        Stretch { shoulder: "shoulder_pitch".into(), needed, reach: 0.7 }
    }

    #[test]
    fn one_part_and_many_are_worded_apart() {
        let wide = Dropped::TooWide { needed: 0.082, opening: 0.068 };
        assert_eq!(wide.for_parts(1, &wide), "it is too wide for its 68.0 mm opening");
        assert_eq!(wide.for_parts(3, &wide), "they are too wide for its 68.0 mm opening");
        let far = Dropped::Unreachable { stretch: stretch(0.74), hit: None };
        let farther = Dropped::Unreachable { stretch: stretch(0.95), hit: None };
        assert_eq!(
            far.for_parts(1, &far),
            "it lies 40 mm beyond the arm's reach: the flange would be 740 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it"
        );
        assert_eq!(
            far.for_parts(2, &farther),
            "they lie up to 250 mm beyond the arm's reach: the flange would be up to 950 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it"
        );
        let hit = Dropped::Unreachable { stretch: stretch(0.5), hit: Some("link_3 hits `feeder`".into()) };
        assert_eq!(hit.for_parts(2, &hit), "the arm reaches them only through a collision (link_3 hits `feeder`)");
        assert_eq!(wide.describe(), "needs an opening of 82.0 mm; the gripper opens 68.0 mm");
        assert_eq!(
            far.describe(),
            "is 40 mm beyond the arm's reach: the flange would be 740 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it"
        );
        // Within reach, inverse kinematics failing is said with the distance too.
        let near = Dropped::Unreachable { stretch: stretch(0.69), hit: None };
        assert!(!near.beyond_reach());
        assert_eq!(
            near.describe(),
            "inverse kinematics finds no arm pose that reaches it, though it is within reach: the flange would be 690 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it; no pose was found that holds the tool at that angle there"
        );
        for huge in [f64::INFINITY, f64::NAN, 1e297] {
            let far = Dropped::Unreachable { stretch: stretch(huge), hit: None };
            assert!(far.describe().starts_with("is far beyond the arm's reach: the flange would be far from"));
            assert!(far.for_parts(2, &far).starts_with("they lie far beyond the arm's reach"));
        }
    }

    #[test]
    fn reasons_share_a_sentence_only_when_their_words_would_match() {
        let far = |beyond| Dropped::Unreachable { stretch: stretch(0.7 + beyond), hit: None };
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
