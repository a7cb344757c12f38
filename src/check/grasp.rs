//! Lowering of `grasp` items: the grasp's kind (`pinch(axis)` or `top`), its tool,
//! contact height, approach, clearance, cost, fallback and the parts it is for.

use nalgebra::Vector3;

use super::Checker;
use super::eval::{Env, describe};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::*;
use crate::resolve::ItemRef;
use crate::source::Span;
use crate::syntax::ast::{self, DeclKind, ExprKind};
use crate::units::Dim;

impl Checker<'_> {
    pub fn grasp(&mut self, item: ItemRef) -> Option<GraspId> {
        if let Some(id) = self.grasps.get(&item) {
            return *id;
        }
        self.grasps.insert(item, None);
        const PROPS: &[&str] = &["tool", "contact", "approach", "distance", "clearance", "cost", "fallback", "parts"];
        let decl = self.decl(item);
        let env = Env::module(item.module);
        let span = decl.name.as_ref().map_or(decl.span, |n| n.span);
        let kind = self.grasp_kind(decl, span);
        let props = self.props(decl.body.as_ref(), PROPS, "a grasp");
        let tool_prop = props.required(self, "tool", span, "this grasp", "tool pg70` (with `use std::tools::pg70`)");
        let tool = tool_prop.and_then(|p| {
            let expr = self.single(&p, "a tool name")?;
            let ExprKind::Path(path) = &expr.kind else {
                return self.type_error(expr, "a tool name", describe(expr));
            };
            let tool_item = self.resolve_decl(item.module, path, DeclKind::Tool)?;
            self.tool(tool_item).map(|t| (t, path.span))
        });
        let mut ok = kind.is_some() && tool.is_some();
        let contact = match props.one(self, "contact") {
            None => Some(ContactHeight::Fraction(0.5)),
            Some(p) => self.single(&p, "a height").and_then(|e| {
                let q = self.eval(env, e)?;
                if q.dim == Dim::COUNT && !q.polymorphic {
                    if !(0.0..=1.0).contains(&q.value) {
                        self.report(
                            Diagnostic::new(
                                Code::OutOfRange,
                                e.span,
                                "a contact height as a fraction lies between 0 % and 100 %",
                            )
                            .label("outside the part")
                            .help("give a fraction of the part's height (50 %) or a length above its base (4.8 mm)"),
                        );
                        return None;
                    }
                    Some(ContactHeight::Fraction(q.value))
                } else {
                    let v = self.check_dim(q, e.span, Dim::LENGTH, "a contact height")?;
                    if v < 0.0 {
                        self.report(
                            Diagnostic::new(Code::OutOfRange, e.span, "the contact height is below the part")
                                .label("negative")
                                .help("contact heights are measured up from the part's base"),
                        );
                        return None;
                    }
                    Some(ContactHeight::Absolute(v))
                }
            }),
        };
        let approach = match props.one(self, "approach") {
            None => Some(-Vector3::z()),
            Some(p) => self.single(&p, "a direction").and_then(|e| self.direction(env, e, "the approach direction")),
        };
        let distance = match props.one(self, "distance") {
            None => Some(0.02),
            Some(p) => self
                .single(&p, "a length")
                .and_then(|e| self.non_negative(env, e, Dim::LENGTH, "the approach distance")),
        };
        let default_clearance = if matches!(kind, Some(GraspKind::Top)) { 0.0 } else { 0.001 };
        let clearance = match props.one(self, "clearance") {
            None => Some(default_clearance),
            Some(p) => {
                self.single(&p, "a length").and_then(|e| self.non_negative(env, e, Dim::LENGTH, "the clearance"))
            }
        };
        let cost = match props.one(self, "cost") {
            None => Some(1.0),
            Some(p) => self.single(&p, "a number").and_then(|e| self.non_negative(env, e, Dim::COUNT, "the cost")),
        };
        let fallback = match props.one(self, "fallback") {
            None => Some(false),
            Some(p) if p.values.is_empty() => {
                self.no_extras(&p, false);
                Some(true)
            }
            Some(p) => self.single(&p, "`true` or `false`").and_then(|e| self.boolean(e, "fallback")),
        };
        let parts = match props.one(self, "parts") {
            None => Some(None),
            Some(p) => {
                self.no_extras(&p, false);
                let mut ids = Vec::new();
                let mut parts_ok = true;
                for value in p.values {
                    let ExprKind::Path(path) = &value.kind else {
                        self.type_error::<()>(value, "a part type", describe(value));
                        parts_ok = false;
                        continue;
                    };
                    match self.resolve_decl(item.module, path, DeclKind::Part).and_then(|i| self.part_type_at(i, path))
                    {
                        Some(id) => ids.push(id),
                        None => parts_ok = false,
                    }
                }
                parts_ok.then_some(Some(ids))
            }
        };
        if let (Some(GraspKind::Pinch { .. }), Some((tool_id, tool_span))) = (&kind, tool)
            && !matches!(self.model.tool(tool_id).kind, ToolKind::ParallelGripper { .. })
        {
            let tool_decl_span = self.model.tool(tool_id).span;
            self.report(
                Diagnostic::new(Code::ToolKindMismatch, tool_span, "a pinch grasp needs a parallel gripper")
                    .label("this tool is a press")
                    .with_secondary(tool_decl_span, "declared here")
                    .help("use a `parallel_gripper` tool, or make this a `top` grasp"),
            );
            ok = false;
        }
        let (Some(contact), Some(approach), Some(distance), Some(clearance), Some(cost), Some(fallback), Some(parts)) =
            (contact, approach, distance, clearance, cost, fallback, parts)
        else {
            return None;
        };
        if !ok {
            return None;
        }
        let (kind, (tool, _)) = (kind?, tool?);
        let id = GraspId(self.model.grasps.len() as u32);
        self.model.grasps.push(Grasp {
            name: self.program.qualified_name(item),
            kind,
            tool,
            contact,
            approach,
            distance,
            clearance,
            cost,
            fallback,
            parts,
            span,
        });
        let id = self.complete(item, id);
        self.grasps.insert(item, id);
        id
    }

    fn grasp_kind(&mut self, decl: &ast::Decl, span: Span) -> Option<GraspKind> {
        let Some(base) = &decl.base else {
            self.report(
                Diagnostic::new(Code::MissingProperty, span, "a grasp needs a kind")
                    .label("which kind of grasp?")
                    .help("write `grasp name: pinch(x) { ... }` or `grasp name: top { ... }`"),
            );
            return None;
        };
        match base.path.to_text().as_str() {
            "pinch" => {
                let call = ast::Call {
                    callee: base.path.clone(),
                    args: base.args.clone().unwrap_or_default(),
                    span: base.span,
                };
                let slots = self.bind_args(&call, &["axis"], &["axis"])?;
                let axis = self.symbol(slots[0]?, &["x", "y"], "pinch axis")?;
                Some(GraspKind::Pinch { axis: if axis == "x" { Axis::X } else { Axis::Y } })
            }
            "top" => {
                if let Some(args) = &base.args
                    && let Some(arg) = args.first()
                {
                    self.report(
                        Diagnostic::new(Code::BadArguments, arg.span, "`top` takes no arguments")
                            .label("unexpected")
                            .help("write `grasp name: top { ... }`"),
                    );
                    return None;
                }
                Some(GraspKind::Top)
            }
            other => {
                let help = match closest(other, ["pinch", "top"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "grasp kinds are `pinch(x)`, `pinch(y)` and `top`".to_string(),
                };
                self.report(
                    Diagnostic::new(Code::UnknownKind, base.path.span, format!("unknown grasp kind `{other}`"))
                        .label("not a grasp kind")
                        .help(help),
                );
                None
            }
        }
    }
}
