//! Lowering of `robot` items: the URDF (read for its links and joints, its numbers
//! checked), the flange, collision overrides, and joint values such as `home`, one per
//! movable joint within its limits.

use super::eval::{Env, describe};
use super::{Checker, Prop};
use crate::diag::{Code, Diagnostic, closest, count};
use crate::model::*;
use crate::resolve::ItemRef;
use crate::source::Span;
use crate::syntax::ast::ExprKind;
use crate::units::Dim;

impl Checker<'_> {
    pub fn robot(&mut self, item: ItemRef) -> Option<RobotId> {
        if let Some(id) = self.robots.get(&item) {
            return *id;
        }
        self.robots.insert(item, None);
        const PROPS: &[&str] = &["urdf", "srdf", "flange", "hand", "home", "allow_collision", "check_collision"];
        let decl = self.decl(item);
        let env = Env::module(item.module);
        let span = decl.name.as_ref().map_or(decl.span, |n| n.span);
        let props = self.props(decl.body.as_ref(), PROPS, "a robot");
        let urdf = props.required(self, "urdf", span, "this robot", "urdf \"kr5.urdf\"");
        let flange = props.required(self, "flange", span, "this robot", "flange \"flange\"");
        let home = props.required(self, "home", span, "this robot", "home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]");
        let urdf = urdf.and_then(|p| {
            let expr = self.single(&p, "a file path")?;
            let file = self.string(expr, "a URDF file path")?;
            let path = self.relative_path(item.module, file);
            let text = self.require_file(&path, expr.span, "URDF file")?;
            self.read_urdf(&path, &text, expr.span).map(|robot| (path, robot, expr.span))
        });
        let flange = flange.and_then(|p| {
            self.single(&p, "a link name").and_then(|e| self.string(e, "a link name").map(|s| (s.to_string(), e.span)))
        });
        let (Some((path, urdf_robot, urdf_span)), Some((flange, flange_span))) = (urdf, flange) else {
            return None;
        };
        // The collision shapes and limits are used only when motion is planned, but a bad
        // number is a bad URDF already.
        let problems = crate::robot::value_problems(&urdf_robot);
        for (item, problem) in &problems {
            self.report(
                Diagnostic::new(Code::BadUrdf, urdf_span, format!("{item} of `{}`: {problem}", path.display()))
                    .label("in this file")
                    .help(crate::robot::VALUES_HELP),
            );
        }
        if !problems.is_empty() {
            return None;
        }
        // A URDF that includes its gripper: the links from `hand` down are a tool's (one
        // with `root` at that link), not the arm's, and their joints are not planned.
        let mut urdf_robot = urdf_robot;
        let all_links: Vec<String> = urdf_robot.links.iter().map(|l| l.name.clone()).collect();
        let mut hand_mount = None;
        if let Some(p) = props.one(self, "hand") {
            let name = self
                .single(&p, "a link name")
                .and_then(|e| self.string(e, "a link name").map(|s| (s.to_string(), e.span)));
            let (hand, hand_span) = name?;
            let names: Vec<&str> = urdf_robot.links.iter().map(|l| l.name.as_str()).collect();
            let is_root = urdf_robot.joints.iter().all(|j| j.child.link != hand);
            let (arm, gripper) = crate::robot::split_at(&urdf_robot, &hand);
            let problem = if !names.contains(&hand.as_str()) {
                Some((
                    format!("the URDF has no link \"{hand}\""),
                    match closest(&hand, names.iter().copied()) {
                        Some(s) => format!("did you mean \"{s}\"?"),
                        None => "name the link the gripper starts at".to_string(),
                    },
                ))
            } else if is_root {
                Some((
                    format!("\"{hand}\" is the URDF's root: the whole robot would be the gripper"),
                    "name the link the gripper starts at, below the flange".to_string(),
                ))
            } else if gripper.links.iter().any(|l| l.name == flange) {
                Some((
                    format!("the flange \"{flange}\" is part of the hand \"{hand}\""),
                    "the hand hangs from the flange: name a link below it".to_string(),
                ))
            } else {
                match crate::robot::fixed_chain(&urdf_robot, &flange, &hand) {
                    Ok(flange_t_hand) => {
                        hand_mount = Some(Hand { link: hand.clone(), flange_t_hand });
                        None
                    }
                    Err(why) => Some((why, "name the link the gripper starts at, bolted below the flange".to_string())),
                }
            };
            if let Some((message, help)) = problem {
                self.report(
                    Diagnostic::new(Code::BadUrdf, hand_span, message)
                        .label("not a gripper of this robot")
                        .with_secondary(urdf_span, "in this file")
                        .help(help),
                );
                return None;
            }
            urdf_robot = arm;
        }
        if !urdf_robot.links.iter().any(|l| l.name == flange) {
            let names: Vec<&str> = urdf_robot.links.iter().map(|l| l.name.as_str()).collect();
            let help = match closest(&flange, names.iter().copied()) {
                Some(s) => format!("did you mean \"{s}\"?"),
                None => format!("its links are {}", names.join(", ")),
            };
            self.report(
                Diagnostic::new(Code::BadUrdf, flange_span, format!("the URDF has no link \"{flange}\""))
                    .label("not a link of this robot")
                    .with_secondary(urdf_span, "in this file")
                    .help(help),
            );
            return None;
        }
        let mut collisions = Vec::new();
        let mut collisions_ok = true;
        for (key, allowed) in [("allow_collision", true), ("check_collision", false)] {
            for p in props.all(key).collect::<Vec<_>>() {
                let names: Vec<Option<(String, Span)>> =
                    p.values.iter().map(|e| self.string(e, "a link name").map(|s| (s.to_string(), e.span))).collect();
                let [Some((a, a_span)), Some((b, b_span))] = names.as_slice() else {
                    self.report(
                        Diagnostic::new(Code::TypeMismatch, p.span, format!("`{key}` takes two link names"))
                            .label("expected two links")
                            .help(format!("e.g. `{key} \"link_3\", \"link_5\"`")),
                    );
                    collisions_ok = false;
                    continue;
                };
                for (name, at) in [(a, a_span), (b, b_span)] {
                    // `tool`, where no link has that name, is the tool and what it holds.
                    let is_tool = name == TOOL_PSEUDO_LINK;
                    if !is_tool && !urdf_robot.links.iter().any(|l| &l.name == name) {
                        let help = match closest(name, urdf_robot.links.iter().map(|l| l.name.as_str())) {
                            Some(s) => format!("did you mean \"{s}\"?"),
                            None => "name links of the robot's URDF".to_string(),
                        };
                        self.report(
                            Diagnostic::new(Code::BadUrdf, *at, format!("the URDF has no link \"{name}\""))
                                .label("not a link of this robot")
                                .with_secondary(urdf_span, "in this file")
                                .help(help),
                        );
                        collisions_ok = false;
                    }
                }
                collisions.push((a.clone(), b.clone(), allowed));
            }
        }
        // A MoveIt SRDF's `disable_collisions` pairs are allowed, as `allow_collision` is.
        if let Some(p) = props.one(self, "srdf") {
            let expr = self.single(&p, "a file path")?;
            let file = self.string(expr, "an SRDF file path")?;
            let srdf = self.relative_path(item.module, file);
            let text = self.require_file(&srdf, expr.span, "SRDF file")?;
            match crate::robot::srdf_disabled_pairs(&text) {
                Ok(pairs) => {
                    for (a, b, line) in pairs {
                        let unknown = [&a, &b].into_iter().find(|n| !all_links.contains(n));
                        if let Some(name) = unknown {
                            self.report(
                                Diagnostic::new(
                                    Code::BadUrdf,
                                    expr.span,
                                    format!("`{}`, line {line}: `disable_collisions` names `{name}`, which is no link of the URDF", srdf.display()),
                                )
                                .label("in this file")
                                .help("give the SRDF written for this URDF"),
                            );
                            collisions_ok = false;
                        } else {
                            collisions.push((a, b, true));
                        }
                    }
                }
                Err(error) => {
                    self.report(
                        Diagnostic::new(Code::BadUrdf, expr.span, format!("`{}` is not an SRDF file: {error}", srdf.display()))
                            .label("in this file")
                            .help("give MoveIt's SRDF of this robot (`<robot>` with `<disable_collisions link1=... link2=...>`)"),
                    );
                    collisions_ok = false;
                }
            }
        }
        let description = std::sync::Arc::new(urdf_robot);
        let joints = movable_joints(&description);
        let refs: Vec<&urdf_rs::Joint> = joints.iter().collect();
        let home = self.joint_values(env, home?, &refs, "home")?;
        if !collisions_ok {
            return None;
        }
        let id = RobotId(self.model.robots.len() as u32);
        self.model.robots.push(Robot {
            name: self.program.qualified_name(item),
            urdf: path,
            description,
            flange,
            joints: joints.iter().map(|j| j.name.clone()).collect(),
            home,
            collisions,
            hand: hand_mount,
            span,
        });
        self.robot_joints.insert(id, joints);
        let id = self.complete(item, id);
        self.robots.insert(item, id);
        id
    }

    /// `text`, the URDF file `path` that `span` names, validated ([`crate::robot::validate`])
    /// and read: every problem is an E0512 there, naming the file and the line.
    pub fn read_urdf(&mut self, path: &std::path::Path, text: &str, span: Span) -> Option<urdf_rs::Robot> {
        let problems = crate::robot::validate::validate(text);
        for problem in &problems {
            let at = problem.line.map_or(String::new(), |l| format!(", line {l}"));
            self.report(
                Diagnostic::new(Code::BadUrdf, span, format!("`{}`{at}: {}", path.display(), problem.message))
                    .label("in this file")
                    .help(problem.help.clone()),
            );
        }
        if !problems.is_empty() {
            return None;
        }
        match urdf_rs::read_from_string(text) {
            Ok(robot) => Some(robot),
            Err(error) => {
                self.report(
                    Diagnostic::new(Code::BadUrdf, span, format!("`{}` is not a valid URDF file: {error}", path.display()))
                        .label("in this file")
                        .help("check the element it names: URDF's required attributes are `name` on links and joints, `link` on a joint's parent and child, `type` on joints"),
                );
                None
            }
        }
    }

    /// A list of joint values, one per movable joint: angles for revolute joints, lengths
    /// for prismatic ones, within the joint limits.
    pub fn joint_values(&mut self, env: Env, prop: Prop, joints: &[&urdf_rs::Joint], what: &str) -> Option<Vec<f64>> {
        let expr = self.single(&prop, "a list of joint values")?;
        let ExprKind::List(items) = &expr.kind else {
            return self.type_error(expr, "a list `[...]` of joint values", describe(expr));
        };
        if items.len() != joints.len() {
            let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
            self.report(
                Diagnostic::new(
                    Code::OutOfRange,
                    expr.span,
                    format!(
                        "`{what}` has {} but the robot has {}",
                        count(items.len(), "value"),
                        count(joints.len(), "movable joint")
                    ),
                )
                .label(format!("expected {}", count(joints.len(), "value")))
                .help(format!("one value per joint: {}", names.join(", "))),
            );
            return None;
        }
        let mut values = Vec::with_capacity(items.len());
        let mut ok = true;
        for (value, joint) in items.iter().zip(joints) {
            let prismatic = matches!(joint.joint_type, urdf_rs::JointType::Prismatic);
            let dim = if prismatic { Dim::LENGTH } else { Dim::ANGLE };
            let Some(v) = self.quantity(env, value, dim, &format!("joint `{}`", joint.name)) else {
                ok = false;
                continue;
            };
            let bounded = !matches!(joint.joint_type, urdf_rs::JointType::Continuous);
            if bounded && (v < joint.limit.lower - 1e-9 || v > joint.limit.upper + 1e-9) {
                let (scale, unit) = if prismatic { (1e3, "mm") } else { (180.0 / std::f64::consts::PI, "deg") };
                self.report(
                    Diagnostic::new(
                        Code::OutOfRange,
                        value.span,
                        format!("joint `{}` is outside its limits", joint.name),
                    )
                    .label(format!("{:.1} {unit}", v * scale))
                    .help(format!(
                        "the limits are {:.1} {unit} .. {:.1} {unit}",
                        joint.limit.lower * scale,
                        joint.limit.upper * scale
                    )),
                );
                ok = false;
                continue;
            }
            values.push(v);
        }
        ok.then_some(values)
    }
}

/// The joints a configuration gives values for: revolute, continuous and prismatic
/// joints that do not mimic another.
fn movable_joints(robot: &urdf_rs::Robot) -> Vec<urdf_rs::Joint> {
    robot.joints.iter().filter(|j| crate::robot::is_variable(j)).cloned().collect()
}
