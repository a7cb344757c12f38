//! Lowering of `cell` items: the robot and its base pose, the home configuration, the
//! grasps, and the table, fixtures, feeder and turnover station around the build.

use super::eval::{Env, describe};
use super::{Checker, Prop, placeholder};
use crate::diag::{Code, Diagnostic};
use crate::model::*;
use crate::resolve::ItemRef;
use crate::syntax::ast::{self, DeclKind, ExprKind};

impl Checker<'_> {
    pub fn cell(&mut self, item: ItemRef) -> Option<CellId> {
        if let Some(id) = self.cells.get(&item) {
            return *id;
        }
        self.cells.insert(item, None);
        const PROPS: &[&str] = &["robot", "home", "grasps", "table", "fixture", "scene", "feeder", "turnover"];
        let decl = self.decl(item);
        let env = Env::module(item.module);
        let span = decl.name.as_ref().map_or(decl.span, |n| n.span);
        let props = self.props(decl.body.as_ref(), PROPS, "a cell");
        let robot_prop = props.required(
            self,
            "robot",
            span,
            "this cell",
            "robot kr5_sixx at (0, 0, 0)` (with `use std::robots::kr5_sixx`)",
        );
        let grasps_prop = props.required(self, "grasps", span, "this cell", "grasps pinch_x, pinch_y, top");
        let feeder_prop = props.required(self, "feeder", span, "this cell", "feeder at (300 mm, -250 mm, 0)");
        let robot = robot_prop.and_then(|p| {
            self.no_extras(&p, true);
            let expr = self.single_allow_pose(&p, "a robot name")?;
            let ExprKind::Path(path) = &expr.kind else {
                return self.type_error(expr, "a robot name", describe(expr));
            };
            let robot_item = self.resolve_decl(item.module, path, DeclKind::Robot)?;
            let robot = self.robot(robot_item)?;
            let base = self.pose(env, p.pose, None)?;
            Some((robot, base))
        });
        let home = match (props.one(self, "home"), robot) {
            (Some(p), Some((robot, _))) => {
                // The URDF was read once, by `robot`: its movable joints are kept here.
                let joints = self.robot_joints.get(&robot).cloned().unwrap_or_default();
                let refs: Vec<&urdf_rs::Joint> = joints.iter().collect();
                self.joint_values(env, p, &refs, "home")
            }
            (None, Some((robot, _))) => Some(self.model.robot(robot).home.clone()),
            _ => None,
        };
        let grasps_span = grasps_prop.map_or(span, |p| p.span);
        let grasps = grasps_prop.and_then(|p| {
            self.no_extras(&p, false);
            let mut ids = Vec::new();
            let mut ok = true;
            for value in p.values {
                let ExprKind::Path(path) = &value.kind else {
                    self.type_error::<()>(value, "a grasp name", describe(value));
                    ok = false;
                    continue;
                };
                match self.resolve_decl(item.module, path, DeclKind::Grasp).and_then(|g| self.grasp(g)) {
                    Some(id) => ids.push(id),
                    None => ok = false,
                }
            }
            ok.then_some(ids)
        });
        let table = match props.one(self, "table") {
            None => Some(None),
            Some(p) => self.obstacle(env, &p, "table").map(Some),
        };
        let mut fixtures = Vec::new();
        let mut fixtures_ok = true;
        for (i, p) in props.all("fixture").enumerate() {
            match self.obstacle(env, &p, &format!("fixture{}", i + 1)) {
                Some(o) => fixtures.push(o),
                None => fixtures_ok = false,
            }
        }
        for p in props.all("scene").collect::<Vec<_>>() {
            match self.scene_obstacles(env, &p, item.module) {
                Some(list) => fixtures.extend(list),
                None => fixtures_ok = false,
            }
        }
        let feeder = feeder_prop.and_then(|p| {
            self.no_extras(&p, true);
            if let Some(v) = p.values.first() {
                return self.type_error(v, "only a pose: `feeder at (x, y, z)`", describe(v));
            }
            self.pose(env, p.pose, None)
        });
        let turnover = match props.one(self, "turnover") {
            None => Some(None),
            Some(p) => {
                self.no_extras(&p, true);
                match p.values.first() {
                    Some(v) => self.type_error(v, "only a pose: `turnover at (x, y, z)`", describe(v)),
                    None => self.pose(env, p.pose, None).map(|pose| Some(Turnover { pose, span: p.span })),
                }
            }
        };
        let (Some((robot, robot_base)), Some(home), Some(grasps), Some(table), Some(feeder), Some(turnover)) =
            (robot, home, grasps, table, feeder, turnover)
        else {
            return None;
        };
        if !fixtures_ok {
            return None;
        }
        self.check_hand_mounts(robot, &grasps, span);
        let id = CellId(self.model.cells.len() as u32);
        self.model.cells.push(Cell {
            name: self.program.qualified_name(item),
            robot,
            robot_base,
            home,
            grasps,
            grasps_span,
            table,
            fixtures,
            feeder,
            turnover,
            span,
        });
        let id = self.complete(item, id);
        self.cells.insert(item, id);
        id
    }

    /// A tool that is the robot's own hand (`root` the robot's `hand`, in the robot's URDF)
    /// must be mounted where the URDF puts the hand: the arm is planned with the tool's
    /// mount, and the real hand is where the URDF says.
    fn check_hand_mounts(&mut self, robot: RobotId, grasps: &[GraspId], cell_span: crate::source::Span) {
        let robot = self.model.robot(robot);
        let Some(hand) = &robot.hand else { return };
        let mut seen = Vec::new();
        let mut problems = Vec::new();
        for &g in grasps {
            let tool_id = self.model.grasp(g).tool;
            if seen.contains(&tool_id) {
                continue;
            }
            seen.push(tool_id);
            let tool = self.model.tool(tool_id);
            let ToolBody::Urdf(urdf) = &tool.body else { continue };
            if urdf.path != robot.urdf || urdf.root.as_deref() != Some(hand.link.as_str()) {
                continue;
            }
            let tool_flange_t_hand = tool.flange_t_tcp * urdf.tcp_t_root;
            let off = tool_flange_t_hand.inverse() * hand.flange_t_hand;
            if off.translation.vector.norm() <= 1e-6 && off.rotation.angle() <= 1e-6 {
                continue;
            }
            // flange_T_mount = flange_T_hand · (mount_T_hand)⁻¹, where mount_T_hand is
            // the tool's URDF pose: what `mount` must say.
            let flange_t_mount = tool.flange_t_tcp * Pose::translation(0.0, 0.0, -tool.kind.length());
            let mount_t_hand = flange_t_mount.inverse() * tool_flange_t_hand;
            let wanted = hand.flange_t_hand * mount_t_hand.inverse();
            problems.push(
                Diagnostic::new(
                    Code::BadUrdf,
                    tool.span,
                    format!(
                        "tool `{}` is the hand \"{}\" of robot `{}`, mounted {:.1} mm and {:.1} deg from where its URDF puts it",
                        tool.name,
                        hand.link,
                        robot.name,
                        off.translation.vector.norm() * 1e3,
                        off.rotation.angle().to_degrees()
                    ),
                )
                .label("its `mount` and `urdf` pose place the hand elsewhere")
                .with_secondary(cell_span, "on this cell's robot")
                .help(format!(
                    "the arm would be planned for a hand that is not there: with this `urdf` pose, write `mount {}`",
                    crate::pose::pose_text(&wanted)
                )),
            );
        }
        for d in problems {
            self.report(d);
        }
    }

    /// The one value of a property that may also carry a pose.
    fn single_allow_pose<'b>(&mut self, prop: &Prop<'b>, what: &str) -> Option<&'b ast::Expr> {
        match prop.values {
            [value] => Some(value),
            _ => {
                let expr = prop.values.first().cloned().unwrap_or_else(|| placeholder(prop.key.span));
                self.type_error(&expr, &format!("one {what}"), &format!("{} values", prop.values.len()))
            }
        }
    }

    /// `scene "FILE.yaml" [at (...)]`: the collision objects of a MoveIt planning scene,
    /// each solid a fixture named by its object, the scene's world frame at the pose.
    fn scene_obstacles(&mut self, env: Env, prop: &Prop, module: crate::resolve::ModuleId) -> Option<Vec<Obstacle>> {
        let expr = self.single_value(prop, "a scene file path", true)?;
        let file = self.string(expr, "a MoveIt planning scene file path")?;
        let path = self.relative_path(module, file);
        let text = self.require_file(&path, expr.span, "planning scene")?;
        let at = self.pose(env, prop.pose, None)?;
        let scene = match crate::moveit::read_scene(&text) {
            Ok(scene) => scene,
            Err(error) => {
                self.report(
                    Diagnostic::new(Code::BadMotionProblem, expr.span, format!("`{}`: {error}", path.display()))
                        .label("this planning scene")
                        .help(
                            "a MoveIt planning scene (YAML) whose collision objects are boxes, cylinders and spheres",
                        ),
                );
                return None;
            }
        };
        let mut out = Vec::new();
        for object in &scene.objects {
            for (k, (pose, primitive)) in object.primitives.iter().enumerate() {
                let shape = match *primitive {
                    crate::moveit::Primitive::Box { half } => Shape::Cuboid { half_extents: half },
                    crate::moveit::Primitive::Cylinder { half_height, radius } => {
                        Shape::Cylinder { radius, half_height }
                    }
                    crate::moveit::Primitive::Sphere { radius } => Shape::Sphere { radius },
                };
                let name =
                    if object.primitives.len() == 1 { object.id.clone() } else { format!("{}#{}", object.id, k + 1) };
                out.push(Obstacle { name, solid: Solid { shape, pose: at * pose }, span: prop.span });
            }
        }
        Some(out)
    }

    /// `table box(...) at (...)`, `fixture "fence", box(...) at (...)`.
    fn obstacle(&mut self, env: Env, prop: &Prop, default_name: &str) -> Option<Obstacle> {
        self.no_extras(prop, true);
        let (name, shape_expr) = match prop.values {
            [shape] => (default_name.to_string(), shape),
            [name, shape] => (self.string(name, "an obstacle name")?.to_string(), shape),
            _ => {
                let expr = prop.values.first().cloned().unwrap_or_else(|| placeholder(prop.key.span));
                return self.type_error(
                    &expr,
                    "a shape, optionally after a name: `fixture \"fence\", box(...)`",
                    "something else",
                );
            }
        };
        let shape = self.shape(env, shape_expr)?;
        let pose = self.pose(env, prop.pose, None)?;
        Some(Obstacle { name, solid: Solid { shape, pose }, span: prop.span })
    }
}
