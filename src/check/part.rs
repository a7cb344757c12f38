//! Lowering of `part` items: part types, part templates (checked with stand-in values,
//! made into part types with arguments) and the shapes, studs, frames and LDraw number
//! of part bodies.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use super::eval::{Env, Quantity, describe};
use super::{Checker, Prop, placeholder};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::*;
use crate::resolve::{ItemRef, ModuleId};
use crate::source::Span;
use crate::syntax::ast::{self, DeclKind, ExprKind};
use crate::units::Dim;

const PART_PROPS: &[&str] = &["shape", "studs", "connector", "frame", "ldraw"];

/// What a part body contributes while it is being lowered.
#[derive(Default)]
struct PartBody {
    body: Vec<Solid>,
    studs: Vec<Solid>,
    connectors: Vec<Connector>,
    frames: Vec<(String, Pose)>,
    ldraw: Option<String>,
    ok: bool,
}

impl Checker<'_> {
    /// The part type a `part` item declares. Templates (parts with parameters) are
    /// checked with stand-in values and are not types themselves.
    pub fn part_type(&mut self, item: ItemRef) -> Option<PartTypeId> {
        if let Some(id) = self.parts.get(&item) {
            return *id;
        }
        self.parts.insert(item, None);
        let decl = self.decl(item);
        let module = item.module;
        let mut body = PartBody { ok: true, ..PartBody::default() };
        if let Some(params) = &decl.params {
            if let Some(base) = &decl.base {
                self.report(
                    Diagnostic::new(Code::MisplacedStatement, base.span, "a part template cannot itself be based on another part")
                        .label("remove this base")
                        .help("a template is `part name(params) { ... }`; a part made from one is `part name: template(args)`"),
                );
            }
            let stand_ins = self.stand_in_params(module, params);
            let env = Env { module, params: Some(&stand_ins), checking_template: true };
            self.part_body(env, decl.body.as_ref(), &mut body);
            return None;
        }
        if let Some(base) = &decl.base {
            let template = self.resolve_decl(module, &base.path, DeclKind::Part)?;
            let template_decl = self.decl(template);
            if template_decl.incomplete.is_some() {
                // Made from statements that are not all there, the part would lack what
                // they say: the template's syntax errors are its errors.
                return None;
            }
            let Some(params) = &template_decl.params else {
                self.report(
                    Diagnostic::new(
                        Code::WrongKind,
                        base.path.span,
                        format!("`{}` is a part, not a part template", base.path.to_text()),
                    )
                    .label("has no parameters")
                    .with_secondary(self.item_name_span(template), "defined here")
                    .help("only a template `part name(params) { ... }` can be the base of a part"),
                );
                return None;
            };
            let args = self.template_args(module, base, template.module, params)?;
            let env = Env { module: template.module, params: Some(&args), checking_template: false };
            let made_here = Span { start: base.path.span.start, ..base.span };
            self.instantiating.push((made_here, self.program.qualified_name(item)));
            self.part_body(env, template_decl.body.as_ref(), &mut body);
            self.instantiating.pop();
        }
        self.part_body(Env::module(module), decl.body.as_ref(), &mut body);
        let name_span = decl.name.as_ref().map_or(decl.span, |n| n.span);
        if body.body.is_empty() && body.ok {
            self.report(
                Diagnostic::new(
                    Code::MissingProperty,
                    name_span,
                    format!("part `{}` has no `shape`", self.program.qualified_name(item)),
                )
                .label("`shape` is missing")
                .help("add e.g. `shape box(15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)`"),
            );
            return None;
        }
        if !body.ok {
            return None;
        }
        let bounds = bounds_of(&body.body);
        let id = PartTypeId(self.model.part_types.len() as u32);
        self.model.part_types.push(PartType {
            name: self.program.qualified_name(item),
            ldraw: body.ldraw,
            body: body.body,
            studs: body.studs,
            connectors: body.connectors,
            frames: body.frames,
            bounds,
            span: self.program.sources.original(name_span),
        });
        let id = self.complete(item, id);
        self.parts.insert(item, id);
        id
    }

    /// The part type named by `path`, which must not be a template.
    pub fn part_type_at(&mut self, item: ItemRef, path: &ast::Path) -> Option<PartTypeId> {
        if self.decl(item).params.is_some() {
            self.report(
                Diagnostic::new(
                    Code::WrongKind,
                    path.span,
                    format!("`{}` is a part template, not a part type", path.to_text()),
                )
                .label("needs arguments")
                .with_secondary(self.item_name_span(item), "defined here")
                .help(format!("declare a part type from it first: `part my_part: {}(...)`", path.to_text())),
            );
            return None;
        }
        self.part_type(item)
    }

    fn stand_in_params(&mut self, module: ModuleId, params: &[ast::Param]) -> HashMap<String, Quantity> {
        let mut values = HashMap::new();
        for param in params {
            match self.param_dim(param) {
                Some(dim) => {
                    if let Some(default) = &param.default {
                        self.quantity(
                            Env::module(module),
                            default,
                            dim,
                            &format!("the default of `{}`", param.name.name),
                        );
                    }
                    values.insert(param.name.name.clone(), Quantity::new(1.0, dim));
                }
                // The type was reported; a stand-in that fits anything avoids follow-on errors.
                None => {
                    values.insert(param.name.name.clone(), Quantity { value: 1.0, dim: Dim::COUNT, polymorphic: true });
                }
            }
        }
        values
    }

    fn param_dim(&mut self, param: &ast::Param) -> Option<Dim> {
        const TYPES: &[&str] = &["length", "angle", "time", "count"];
        match param.ty.name.as_str() {
            "length" => Some(Dim::LENGTH),
            "angle" => Some(Dim::ANGLE),
            "time" => Some(Dim::TIME),
            "count" => Some(Dim::COUNT),
            other => {
                let help = match closest(other, TYPES.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("parameter types are {}", TYPES.join(", ")),
                };
                self.report(
                    Diagnostic::new(Code::UnknownKind, param.ty.span, format!("unknown parameter type `{other}`"))
                        .label("not a type")
                        .help(help),
                );
                None
            }
        }
    }

    /// Binds the arguments of `part x: template(args)` to the template's parameters.
    fn template_args(
        &mut self,
        module: ModuleId,
        base: &ast::Base,
        template_module: ModuleId,
        params: &[ast::Param],
    ) -> Option<HashMap<String, Quantity>> {
        let names: Vec<&str> = params.iter().map(|p| p.name.name.as_str()).collect();
        let required: Vec<&str> = params.iter().filter(|p| p.default.is_none()).map(|p| p.name.name.as_str()).collect();
        let call = ast::Call {
            callee: base.path.clone(),
            args: base.args.clone().unwrap_or_default(),
            span: Span { start: base.path.span.start, ..base.span },
        };
        let slots = self.bind_args(&call, &names, &required)?;
        let mut values = HashMap::new();
        let mut ok = true;
        for (param, slot) in params.iter().zip(slots) {
            let dim = self.param_dim(param)?;
            let what = format!("`{}`", param.name.name);
            let value = match (slot, &param.default) {
                (Some(expr), _) => self.quantity(Env::module(module), expr, dim, &what),
                (None, Some(default)) => {
                    let what = format!("the default of `{}`", param.name.name);
                    self.quantity(Env::module(template_module), default, dim, &what)
                }
                (None, None) => None,
            };
            match value {
                Some(v) => {
                    values.insert(param.name.name.clone(), Quantity::new(v, dim));
                }
                None => ok = false,
            }
        }
        ok.then_some(values)
    }

    fn part_body(&mut self, env: Env, block: Option<&ast::Block>, out: &mut PartBody) {
        let props = self.props(block, PART_PROPS, "a part");
        if props.had_errors {
            out.ok = false;
        }
        for prop in props.all("shape") {
            self.part_solids(env, &prop, &mut out.body, &mut out.ok);
        }
        for prop in props.all("studs") {
            self.part_solids(env, &prop, &mut out.studs, &mut out.ok);
        }
        for prop in props.all("connector") {
            self.part_connectors(env, &prop, &mut out.connectors, &mut out.ok);
        }
        for prop in props.all("frame") {
            self.no_extras(&prop, true);
            let name = match prop.values {
                [value] => match &value.kind {
                    ExprKind::Path(p) if p.is_single() => Some(p.segments[0].name.clone()),
                    _ => self.type_error(value, "a frame name", describe(value)),
                },
                _ => self.type_error(
                    &prop.values.first().cloned().unwrap_or_else(|| placeholder(prop.span)),
                    "one frame name",
                    "something else",
                ),
            };
            match (name, self.pose(env, prop.pose, None)) {
                (Some(name), Some(pose)) => out.frames.push((name, pose)),
                _ => out.ok = false,
            }
        }
        if let Some(prop) = props.one(self, "ldraw") {
            if let Some(previous) = &out.ldraw {
                self.report(
                    Diagnostic::new(
                        Code::DuplicateProperty,
                        prop.key.span,
                        format!("`ldraw` given twice (the base part already says \"{previous}\")"),
                    )
                    .label("given again here")
                    .help("give the LDraw number in one place"),
                );
            }
            match self.single(&prop, "an LDraw part number").and_then(|v| self.string(v, "an LDraw part number")) {
                Some(number) => out.ldraw = Some(number.to_string()),
                None => out.ok = false,
            }
        }
    }

    /// `connector KIND [pose]` or `connector array(KIND, nx, ny, pitch: p) [pose]`.
    fn part_connectors(&mut self, env: Env, prop: &Prop, into: &mut Vec<Connector>, ok: &mut bool) {
        self.no_extras(prop, true);
        let Some(expr) = prop.values.first() else {
            self.report(
                Diagnostic::new(Code::TypeMismatch, prop.key.span, "`connector` needs a kind")
                    .label("expected a connector kind")
                    .help("e.g. `connector stud at (0, 0, 9.6 mm)`; the kinds are stud, socket, pin, pin_hole, axle, axle_hole"),
            );
            *ok = false;
            return;
        };
        let pose = self.pose(env, prop.pose, None);
        let copies = self.array_copies(env, expr, "connector");
        let (Some(pose), Some(copies)) = (pose, copies) else {
            *ok = false;
            return;
        };
        let (kind_expr, offsets) = copies.unwrap_or((expr, vec![Pose::identity()]));
        let Some(kind) = self.connector_kind(kind_expr) else {
            *ok = false;
            return;
        };
        let source = match &prop.values[1..] {
            [] => ConnectorSource::Declared,
            [source] => match self.connector_source(source) {
                Some(s) => s,
                None => {
                    *ok = false;
                    return;
                }
            },
            [_, extra, ..] => {
                self.type_error::<()>(extra, "at most a kind and where it came from", "a third value");
                *ok = false;
                return;
            }
        };
        into.extend(offsets.into_iter().map(|offset| Connector { kind, pose: pose * offset, source }));
    }

    /// `shadow` or `inferred` after a connector's kind (an LDraw import says where each
    /// connector came from); `declared` is the default.
    fn connector_source(&mut self, expr: &ast::Expr) -> Option<ConnectorSource> {
        let sources = [ConnectorSource::Declared, ConnectorSource::Shadow, ConnectorSource::Inferred];
        if let ExprKind::Path(p) = &expr.kind
            && let Some(source) = sources.into_iter().find(|s| p.is_single() && p.segments[0].name == s.name())
        {
            return Some(source);
        }
        let help = match &expr.kind {
            ExprKind::Path(p) => crate::diag::closest(&p.to_text(), sources.iter().map(|s| s.name())),
            _ => None,
        };
        let help = match help {
            Some(name) => format!("did you mean `{name}`?"),
            None => "`shadow`: LDCad's Shadow Library; `inferred`: the LDraw primitives; or leave it out".to_string(),
        };
        self.report(
            Diagnostic::new(Code::TypeMismatch, expr.span, "a connector comes from `declared`, `shadow` or `inferred`")
                .label(describe(expr))
                .help(help),
        );
        None
    }

    fn connector_kind(&mut self, expr: &ast::Expr) -> Option<ConnectorKind> {
        let name = match &expr.kind {
            ExprKind::Path(p) if p.is_single() => p.segments[0].name.as_str(),
            _ => {
                return self.type_error(
                    expr,
                    "a connector kind (stud, socket, pin, pin_hole, axle, axle_hole)",
                    describe(expr),
                );
            }
        };
        if let Some((kind, _)) = ConnectorKind::ALL.iter().find(|(_, n)| *n == name) {
            return Some(*kind);
        }
        let help = match closest(name, ConnectorKind::ALL.iter().map(|(_, n)| *n)) {
            Some(s) => format!("did you mean `{s}`?"),
            None => "the kinds are stud, socket, pin, pin_hole, axle, axle_hole".to_string(),
        };
        self.report(
            Diagnostic::new(Code::UnknownKind, expr.span, format!("unknown connector kind `{name}`"))
                .label("not a connector kind")
                .help(help),
        );
        None
    }

    fn part_solids(&mut self, env: Env, prop: &Prop, into: &mut Vec<Solid>, ok: &mut bool) {
        self.no_extras(prop, true);
        let Some(expr) = prop.values.first() else {
            self.report(
                Diagnostic::new(Code::TypeMismatch, prop.key.span, format!("`{}` needs a shape", prop.key.name))
                    .label("expected a shape")
                    .help("e.g. `shape box(15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)`"),
            );
            *ok = false;
            return;
        };
        let pose = self.pose(env, prop.pose, None);
        match (pose, self.solids(env, expr, pose.unwrap_or_else(Pose::identity))) {
            (Some(_), Some(solids)) => into.extend(solids),
            _ => *ok = false,
        }
    }
}

/// The axis-aligned bounds of solids in their common frame.
pub fn bounds_of(solids: &[Solid]) -> Aabb {
    let mut min = Vector3::repeat(f64::INFINITY);
    let mut max = Vector3::repeat(f64::NEG_INFINITY);
    for solid in solids {
        let half = match &solid.shape {
            Shape::Cuboid { half_extents } => *half_extents,
            Shape::Cylinder { radius, half_height } => Vector3::new(*radius, *radius, *half_height),
            Shape::Sphere { radius } => Vector3::repeat(*radius),
            Shape::Mesh { .. } => continue,
            Shape::Hull { points } => {
                for p in points {
                    let p = solid.pose * p;
                    min = min.inf(&p.coords);
                    max = max.sup(&p.coords);
                }
                continue;
            }
        };
        for corner in 0..8 {
            let local = Point3::new(
                if corner & 1 == 0 { -half.x } else { half.x },
                if corner & 2 == 0 { -half.y } else { half.y },
                if corner & 4 == 0 { -half.z } else { half.z },
            );
            let p = solid.pose * local;
            min = min.inf(&p.coords);
            max = max.sup(&p.coords);
        }
    }
    if min.x > max.x {
        min = Vector3::zeros();
        max = Vector3::zeros();
    }
    Aabb { min, max }
}
