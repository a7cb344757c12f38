//! Lowering of `tool` items: parallel grippers and press tools, declared by hand or
//! loaded from a URDF with their meshes (`ToolBody::Urdf`), with the mount and the TCP.

use nalgebra::Vector3;

use super::eval::{Env, describe};
use super::{Checker, Prop, Props};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::*;
use crate::resolve::ItemRef;
use crate::source::Span;
use crate::syntax::ast::{self, ExprKind};
use crate::units::Dim;

impl Checker<'_> {
    pub fn tool(&mut self, item: ItemRef) -> Option<ToolId> {
        if let Some(id) = self.tools.get(&item) {
            return *id;
        }
        self.tools.insert(item, None);
        let decl = self.decl(item);
        let env = Env::module(item.module);
        let name_span = decl.name.as_ref().map_or(decl.span, |n| n.span);
        let Some(base) = &decl.base else {
            self.report(
                Diagnostic::new(Code::MissingProperty, name_span, "a tool needs a kind")
                    .label("which kind of tool?")
                    .help("write `tool name: parallel_gripper { ... }` or `tool name: press { ... }`"),
            );
            return None;
        };
        let kind_name = base.path.to_text();
        let (kind, body, solids) = match kind_name.as_str() {
            "parallel_gripper" => self.gripper(item, env, decl, name_span)?,
            "press" => self.press(item, env, decl, name_span)?,
            other => {
                let help = match closest(other, ["parallel_gripper", "press"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "tool kinds are `parallel_gripper` and `press`".to_string(),
                };
                self.report(
                    Diagnostic::new(Code::UnknownKind, base.path.span, format!("unknown tool kind `{other}`"))
                        .label("not a tool kind")
                        .help(help),
                );
                return None;
            }
        };
        let length = kind.length();
        let mount = self.tool_mount(env, decl)?;
        let id = ToolId(self.model.tools.len() as u32);
        self.model.tools.push(Tool {
            name: self.program.qualified_name(item),
            kind,
            body,
            solids,
            flange_t_tcp: mount * Pose::translation(0.0, 0.0, length),
            span: name_span,
        });
        let id = self.complete(item, id);
        self.tools.insert(item, id);
        id
    }

    fn tool_mount(&mut self, env: Env, decl: &ast::Decl) -> Option<Pose> {
        let Some(block) = &decl.body else { return Some(Pose::identity()) };
        let mount = block.stmts.iter().find_map(|s| match s {
            ast::Stmt::Prop { key, values, pose, block: b, span } if key.name == "mount" => {
                Some(Prop { key, values, pose, block: b.as_ref(), span: *span })
            }
            _ => None,
        });
        match mount {
            None => Some(Pose::identity()),
            Some(prop) => {
                self.no_extras(&prop, true);
                if let Some(v) = prop.values.first() {
                    self.report(
                        Diagnostic::new(Code::TypeMismatch, v.span, "`mount` takes only a pose")
                            .label("unexpected value")
                            .help("write `mount at (x, y, z) rot (roll, pitch, yaw)`"),
                    );
                    return None;
                }
                self.pose(env, prop.pose, None)
            }
        }
    }

    fn tool_box(&mut self, env: Env, prop: Option<Prop>, what: &str) -> Option<Vector3<f64>> {
        let prop = prop?;
        let expr = self.single(&prop, "a box")?;
        match self.shape(env, expr)? {
            Shape::Cuboid { half_extents } => Some(half_extents * 2.0),
            _ => self.type_error(expr, &format!("{what} as a `box(...)`"), "another shape"),
        }
    }

    fn tool_cylinder(&mut self, env: Env, prop: Option<Prop>, what: &str) -> Option<(f64, f64)> {
        let prop = prop?;
        let expr = self.single(&prop, "a cylinder")?;
        match self.shape(env, expr)? {
            Shape::Cylinder { radius, half_height } => Some((radius, half_height * 2.0)),
            _ => self.type_error(expr, &format!("{what} as a `cylinder(...)`"), "another shape"),
        }
    }

    fn tool_length(&mut self, env: Env, prop: Option<Prop>, what: &str) -> Option<f64> {
        let prop = prop?;
        let expr = self.single(&prop, "a length")?;
        self.positive(env, expr, Dim::LENGTH, what)
    }

    /// The opening range `min .. max` of a gripper.
    fn opening_range(&mut self, env: Env, opening: Option<Prop>) -> Option<(f64, f64)> {
        let p = opening?;
        let expr = self.single(&p, "a range `min .. max`")?;
        let ExprKind::Range(lo, hi) = &expr.kind else {
            return self.type_error(expr, "an opening range `min .. max`", describe(expr));
        };
        let lo_v = self.non_negative(env, lo, Dim::LENGTH, "the minimum opening");
        let hi_v = self.positive(env, hi, Dim::LENGTH, "the maximum opening");
        let (lo_v, hi_v) = (lo_v?, hi_v?);
        if lo_v > hi_v {
            self.report(
                Diagnostic::new(Code::OutOfRange, expr.span, "the minimum opening is larger than the maximum")
                    .label(format!("{:.1} mm .. {:.1} mm", lo_v * 1e3, hi_v * 1e3))
                    .help("write the range as `min .. max`"),
            );
            return None;
        }
        Some((lo_v, hi_v))
    }

    fn gripper(
        &mut self,
        item: ItemRef,
        env: Env,
        decl: &ast::Decl,
        span: Span,
    ) -> Option<(ToolKind, ToolBody, Vec<Solid>)> {
        const PROPS: &[&str] = &["palm", "finger", "depth", "opening", "length", "mount", "urdf", "root", "jaw"];
        let props = self.props(decl.body.as_ref(), PROPS, "a parallel gripper");
        let ctx = "this gripper";
        let opening = props.required(self, "opening", span, ctx, "opening 0 mm .. 58 mm");
        let length = props.required(self, "length", span, ctx, "length 186 mm");
        props.one(self, "mount");
        let opening_range = self.opening_range(env, opening);
        let length_value = self.tool_length(env, length, "the tool length");
        if let Some(urdf) = props.one(self, "urdf") {
            self.not_with_urdf(&props, &["palm", "finger", "depth"], &urdf, "gripper");
            let jaw = props.required(self, "jaw", span, ctx, "jaw \"gripper_a\", closes");
            let (lo, hi) = opening_range?;
            let length_v = length_value?;
            let kind = ToolKind::ParallelGripper { opening_min: lo, opening_max: hi, length: length_v };
            let root = props.one(self, "root");
            let urdf = self.tool_urdf(item, env, (urdf, root), jaw, true, length_v)?;
            let solids = urdf_solids(&urdf, &kind);
            return Some((kind, ToolBody::Urdf(urdf), solids));
        }
        if let Some(p) = props.one(self, "jaw") {
            self.report(
                Diagnostic::new(Code::MisplacedStatement, p.key.span, "`jaw` names a joint of the tool's URDF")
                    .label("this gripper has no `urdf`")
                    .help("add `urdf \"gripper.urdf\"`, or remove `jaw`"),
            );
        }
        let palm = props.required(self, "palm", span, ctx, "palm box(157 mm, 83 mm, 93 mm)");
        let finger = props.required(self, "finger", span, ctx, "finger box(3.2 mm, 20 mm, 70 mm)");
        let depth = props.required(self, "depth", span, ctx, "depth 60 mm");
        let palm = self.tool_box(env, palm, "the palm");
        let finger = self.tool_box(env, finger, "a finger");
        let depth_value = self.tool_length(env, depth, "the finger depth");
        let (palm, finger, depth_v, length_v, (lo, hi)) = (palm?, finger?, depth_value?, length_value?, opening_range?);
        let mut ok = true;
        if depth_v > finger.z {
            let span = props.one(self, "depth").map_or(span, |p| p.span);
            self.report(
                Diagnostic::new(Code::OutOfRange, span, "the fingers reach further below the palm than they are long")
                    .label(format!("depth {:.1} mm, finger length {:.1} mm", depth_v * 1e3, finger.z * 1e3))
                    .help("the depth is at most the finger's z size"),
            );
            ok = false;
        }
        if length_v + 1e-12 < depth_v + palm.z {
            let span = props.one(self, "length").map_or(span, |p| p.span);
            self.report(
                Diagnostic::new(Code::OutOfRange, span, "the tool is shorter than its palm and fingers")
                    .label(format!(
                        "length {:.1} mm < depth {:.1} mm + palm {:.1} mm",
                        length_v * 1e3,
                        depth_v * 1e3,
                        palm.z * 1e3
                    ))
                    .help("the length runs from the mount face to the finger tips"),
            );
            ok = false;
        }
        if !ok {
            return None;
        }
        let finger_x = hi / 2.0 + finger.x / 2.0;
        let finger_shape = Shape::Cuboid { half_extents: finger / 2.0 };
        let solids = vec![
            Solid {
                shape: Shape::Cuboid { half_extents: palm / 2.0 },
                pose: Pose::translation(0.0, 0.0, -(depth_v + palm.z / 2.0)),
            },
            Solid { shape: finger_shape.clone(), pose: Pose::translation(finger_x, 0.0, -finger.z / 2.0) },
            Solid { shape: finger_shape, pose: Pose::translation(-finger_x, 0.0, -finger.z / 2.0) },
        ];
        let kind = ToolKind::ParallelGripper { opening_min: lo, opening_max: hi, length: length_v };
        Some((kind, ToolBody::Gripper { palm, finger, depth: depth_v }, solids))
    }

    /// Reports the shape properties `keys` given beside a `urdf`, which gives the shape.
    fn not_with_urdf(&mut self, props: &Props, keys: &[&str], urdf: &Prop, tool: &str) {
        for key in keys {
            if let Some(p) = props.one(self, key) {
                self.report(
                    Diagnostic::new(Code::MisplacedStatement, p.key.span, format!("`{key}` is not used with `urdf`"))
                        .label(format!("the URDF gives the {tool}'s shape"))
                        .with_secondary(urdf.key.span, format!("the {tool} comes from this URDF"))
                        .help(format!("remove `{key}`, or the `urdf` line to declare the shape by hand")),
                );
            }
        }
    }

    /// A tool's URDF (`urdf "PATH" [pose]`, the pose being `mount_T_root`), loaded with
    /// its meshes, and its `jaw` joint for a gripper. With `root "LINK"`, the tool is the
    /// links of the URDF from LINK down (a robot's URDF that includes its gripper).
    fn tool_urdf(
        &mut self,
        item: ItemRef,
        env: Env,
        (urdf, root): (Prop, Option<Prop>),
        jaw: Option<Prop>,
        gripper: bool,
        length: f64,
    ) -> Option<std::sync::Arc<ToolUrdf>> {
        let expr = self.single_value(&urdf, "a file path", true)?;
        let file = self.string(expr, "a URDF file path")?;
        let path = self.relative_path(item.module, file);
        let urdf_span = expr.span;
        let mount_t_root = self.pose(env, urdf.pose, None)?;
        let text = self.require_file(&path, urdf_span, "URDF file")?;
        let mut parsed = self.read_urdf(&path, &text, urdf_span)?;
        let mut root_link = None;
        if let Some(p) = root {
            let expr = self.single(&p, "a link name")?;
            let link = self.string(expr, "a link name")?.to_string();
            if !parsed.links.iter().any(|l| l.name == link) {
                let help = match closest(&link, parsed.links.iter().map(|l| l.name.as_str())) {
                    Some(s) => format!("did you mean \"{s}\"?"),
                    None => "name the link of the URDF the tool starts at".to_string(),
                };
                self.report(
                    Diagnostic::new(Code::BadUrdf, expr.span, format!("the URDF has no link \"{link}\""))
                        .label("not a link of this tool's URDF")
                        .with_secondary(urdf_span, "in this file")
                        .help(help),
                );
                return None;
            }
            parsed = crate::robot::split_at(&parsed, &link).1;
            root_link = Some(link);
        }
        let Some(root) = parsed.links.iter().find(|l| parsed.joints.iter().all(|j| j.child.link != l.name)) else {
            self.report(
                Diagnostic::new(Code::BadUrdf, urdf_span, format!("`{}` has no root link", path.display()))
                    .label("every link is some joint's child")
                    .help("a URDF has one root link, and every other link is the child of exactly one joint"),
            );
            return None;
        };
        let robot = match crate::robot::Robot::from_urdf(self.world, &path, &parsed, &root.name, urdf_span) {
            Ok(robot) => robot,
            Err(errors) => {
                for d in errors {
                    self.report(d);
                }
                return None;
            }
        };
        let jaw = match (gripper, jaw) {
            (false, _) => None,
            (true, None) => return None,
            (true, Some(p)) => {
                let [name_expr, direction] = p.values else {
                    self.report(
                        Diagnostic::new(Code::TypeMismatch, p.span, "`jaw` takes a joint name and `closes` or `opens`")
                            .label("expected a joint and a direction")
                            .help("e.g. `jaw \"gripper_a\", closes` (the joint is how far each finger has moved in)"),
                    );
                    return None;
                };
                let name = self.string(name_expr, "a joint name")?.to_string();
                let closes = match &direction.kind {
                    ExprKind::Path(path) if path.to_text() == "closes" => true,
                    ExprKind::Path(path) if path.to_text() == "opens" => false,
                    _ => {
                        self.report(
                            Diagnostic::new(Code::TypeMismatch, direction.span, "the jaw's direction is `closes` or `opens`")
                                .label(describe(direction))
                                .help("`closes`: the joint is how far each finger has moved in from fully open; `opens`: how far each finger is from the centre"),
                        );
                        return None;
                    }
                };
                let Some(joint) = parsed.joints.iter().find(|j| j.name == name) else {
                    let help = match closest(&name, parsed.joints.iter().map(|j| j.name.as_str())) {
                        Some(s) => format!("did you mean \"{s}\"?"),
                        None => "name the prismatic joint that moves a finger".to_string(),
                    };
                    self.report(
                        Diagnostic::new(Code::BadUrdf, name_expr.span, format!("the URDF has no joint \"{name}\""))
                            .label("not a joint of this tool")
                            .with_secondary(urdf_span, "in this file")
                            .help(help),
                    );
                    return None;
                };
                let variable = robot.variables.iter().position(|v| v.name == name);
                if joint.joint_type == urdf_rs::JointType::Fixed {
                    self.report(
                        Diagnostic::new(Code::BadUrdf, name_expr.span, format!("joint \"{name}\" is fixed: its finger cannot move"))
                            .label("the jaw must be a prismatic joint")
                            .with_secondary(urdf_span, "in this file")
                            .help("use a URDF whose finger joint is prismatic with its travel as `limit` (some benchmark files, MotionBenchMaker's Panda among them, fix the fingers open)"),
                    );
                    return None;
                }
                let (true, Some(variable)) = (joint.joint_type == urdf_rs::JointType::Prismatic, variable) else {
                    self.report(
                        Diagnostic::new(
                            Code::BadUrdf,
                            name_expr.span,
                            format!("joint \"{name}\" is not a prismatic joint of its own"),
                        )
                        .label("the jaw must be a prismatic joint that is not a mimic")
                        .with_secondary(urdf_span, "in this file")
                        .help("name the finger joint the others mimic"),
                    );
                    return None;
                };
                Some(Jaw { variable, closes })
            }
        };
        let tcp_t_root = Pose::translation(0.0, 0.0, -length) * mount_t_root;
        Some(std::sync::Arc::new(ToolUrdf { path, robot, tcp_t_root, jaw, root: root_link }))
    }

    fn press(
        &mut self,
        item: ItemRef,
        env: Env,
        decl: &ast::Decl,
        span: Span,
    ) -> Option<(ToolKind, ToolBody, Vec<Solid>)> {
        const PROPS: &[&str] = &["body", "tip", "length", "mount", "urdf", "root"];
        let props = self.props(decl.body.as_ref(), PROPS, "a press tool");
        let ctx = "this press tool";
        let length = props.required(self, "length", span, ctx, "length 186 mm");
        props.one(self, "mount");
        if let Some(urdf) = props.one(self, "urdf") {
            self.not_with_urdf(&props, &["body", "tip"], &urdf, "press");
            let length_v = self.tool_length(env, length, "the tool length")?;
            let kind = ToolKind::Press { length: length_v };
            let root = props.one(self, "root");
            let urdf = self.tool_urdf(item, env, (urdf, root), None, false, length_v)?;
            let solids = urdf_solids(&urdf, &kind);
            return Some((kind, ToolBody::Urdf(urdf), solids));
        }
        let body = props.required(self, "body", span, ctx, "body cylinder(diameter: 40 mm, height: 100 mm)");
        let tip = props.required(self, "tip", span, ctx, "tip cylinder(diameter: 6 mm, height: 60 mm)");
        let body = self.tool_cylinder(env, body, "the body");
        let tip = self.tool_cylinder(env, tip, "the tip");
        let length_v = self.tool_length(env, length, "the tool length");
        let ((body_r, body_h), (tip_r, tip_h), length_v) = (body?, tip?, length_v?);
        if length_v + 1e-12 < body_h + tip_h {
            let span = props.one(self, "length").map_or(span, |p| p.span);
            self.report(
                Diagnostic::new(Code::OutOfRange, span, "the tool is shorter than its body and tip")
                    .label(format!(
                        "length {:.1} mm < tip {:.1} mm + body {:.1} mm",
                        length_v * 1e3,
                        tip_h * 1e3,
                        body_h * 1e3
                    ))
                    .help("the length runs from the mount face to the tip"),
            );
            return None;
        }
        let solids = vec![
            Solid {
                shape: Shape::Cylinder { radius: tip_r, half_height: tip_h / 2.0 },
                pose: Pose::translation(0.0, 0.0, -tip_h / 2.0),
            },
            Solid {
                shape: Shape::Cylinder { radius: body_r, half_height: body_h / 2.0 },
                pose: Pose::translation(0.0, 0.0, -(tip_h + body_h / 2.0)),
            },
        ];
        let kind = ToolKind::Press { length: length_v };
        let body = ToolBody::Press { body_radius: body_r, body_height: body_h, tip_radius: tip_r, tip_height: tip_h };
        Some((kind, body, solids))
    }
}

/// A URDF tool's solids, fully open, as hulls in the TCP frame (for the plan's model
/// section and the editor).
fn urdf_solids(urdf: &ToolUrdf, kind: &ToolKind) -> Vec<Solid> {
    urdf.posed_shapes(kind.opening_max(), kind.opening_max())
        .into_iter()
        .map(|(pose, shape)| Solid { shape: Shape::Hull { points: crate::robot::shape_points(&shape) }, pose })
        .collect()
}
