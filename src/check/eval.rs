//! Evaluating expressions: numbers with units, constants, template parameters, and the
//! typed shapes that properties expect (positions, directions, poses, shapes).

use std::collections::HashMap;

use nalgebra::{Translation3, UnitQuaternion, Vector3};

use super::{Checker, Expected};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::{MAX_LENGTH, Pose, Shape, Solid};
use crate::resolve::{ItemKind, ModuleId};
use crate::source::Span;
use crate::syntax::ast::{self, Expr, ExprKind, PoseClauseKind, UnOp};
use crate::units::{Dim, Unit};

/// The most copies one `array(...)` makes: each is a solid that geometry tests, so the
/// product of the counts is what costs, not either count.
pub const MAX_ARRAY_COPIES: u64 = 10_000;

/// A number with its dimension. `polymorphic` marks a plain `0`, which fits any
/// dimension.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Quantity {
    pub value: f64,
    pub dim: Dim,
    pub polymorphic: bool,
}

impl Quantity {
    pub fn new(value: f64, dim: Dim) -> Quantity {
        Quantity { value, dim, polymorphic: false }
    }
}

/// Where an expression is evaluated: its module, and template parameters if any.
#[derive(Clone, Copy)]
pub struct Env<'a> {
    pub module: ModuleId,
    pub params: Option<&'a HashMap<String, Quantity>>,
    /// In a template checked with stand-in parameter values, range checks would report
    /// values that the real arguments never produce; they are skipped.
    pub checking_template: bool,
}

impl<'a> Env<'a> {
    pub fn module(module: ModuleId) -> Env<'a> {
        Env { module, params: None, checking_template: false }
    }
}

impl Checker<'_> {
    /// Evaluates a numeric expression. Reports and returns `None` on any error.
    pub fn eval(&mut self, env: Env, expr: &Expr) -> Option<Quantity> {
        let q = self.eval_inner(env, expr)?;
        if !q.value.is_finite() {
            self.report(
                Diagnostic::new(Code::NotFinite, expr.span, "this value is not a finite number")
                    .label("evaluates to infinity or NaN")
                    .help("look for a division by zero"),
            );
            return None;
        }
        Some(q)
    }

    fn eval_inner(&mut self, env: Env, expr: &Expr) -> Option<Quantity> {
        match &expr.kind {
            ExprKind::Number { value, unit, .. } => Some(match unit {
                Some((ast::UnitName::Known(unit), _)) => Quantity::new(value * unit.to_si(), unit.dim()),
                Some((ast::UnitName::Unknown(word), span)) => {
                    let help = match Unit::nearest(word) {
                        Some(unit) => format!("did you mean `{}`?", unit.symbol()),
                        None => "the units are mm, cm, m, in, stud, plate, brick and ldu (lengths), deg and rad \
                                 (angles), s and ms (times), and %"
                            .to_string(),
                    };
                    self.report(
                        Diagnostic::new(Code::UnknownUnit, *span, format!("unknown unit `{word}`"))
                            .label("not a unit")
                            .help(help),
                    );
                    return None;
                }
                None => Quantity { value: *value, dim: Dim::COUNT, polymorphic: *value == 0.0 },
            }),
            ExprKind::Paren(inner) => self.eval_inner(env, inner),
            ExprKind::Unary(op, inner) => {
                let q = self.eval_inner(env, inner)?;
                Some(match op {
                    UnOp::Neg => Quantity { value: -q.value, ..q },
                    UnOp::Pos => q,
                })
            }
            ExprKind::Binary(op, lhs, rhs) => {
                let a = self.eval_inner(env, lhs);
                let b = self.eval_inner(env, rhs);
                let (a, b) = (a?, b?);
                match op {
                    ast::BinOp::Add | ast::BinOp::Sub => {
                        let dim = if a.polymorphic {
                            b.dim
                        } else if b.polymorphic || a.dim == b.dim {
                            a.dim
                        } else {
                            self.report(
                                Diagnostic::new(
                                    Code::UnitMismatch,
                                    expr.span,
                                    format!(
                                        "cannot {} {} and {}",
                                        if *op == ast::BinOp::Add { "add" } else { "subtract" },
                                        a.dim.described(),
                                        b.dim.described()
                                    ),
                                )
                                .label(format!("{} {} {}", a.dim.described(), op.symbol(), b.dim.described()))
                                .with_secondary(rhs.span, b.dim.described())
                                .help("both sides of `+` and `-` need the same unit kind"),
                            );
                            return None;
                        };
                        let value = if *op == ast::BinOp::Add { a.value + b.value } else { a.value - b.value };
                        Some(Quantity { value, dim, polymorphic: a.polymorphic && b.polymorphic })
                    }
                    ast::BinOp::Mul => Some(Quantity {
                        value: a.value * b.value,
                        dim: a.dim * b.dim,
                        polymorphic: a.polymorphic || b.polymorphic,
                    }),
                    ast::BinOp::Div => {
                        Some(Quantity { value: a.value / b.value, dim: a.dim / b.dim, polymorphic: a.polymorphic })
                    }
                }
            }
            ExprKind::Path(path) => self.eval_path(env, path),
            ExprKind::Str(_) => self.type_error(expr, "a number", "a string"),
            ExprKind::Bool(_) => self.type_error(expr, "a number", "`true` or `false`"),
            ExprKind::List(_) => self.type_error(expr, "a number", "a list"),
            ExprKind::Tuple(_) => self.type_error(expr, "a number", "a tuple"),
            ExprKind::Range(..) => self.type_error(expr, "a number", "a range"),
            ExprKind::Call(call) => {
                self.type_error(expr, "a number", &format!("a call of `{}`", call.callee.to_text()))
            }
        }
    }

    fn eval_path(&mut self, env: Env, path: &ast::Path) -> Option<Quantity> {
        if path.is_single()
            && let Some(params) = env.params
            && let Some(q) = params.get(&path.segments[0].name)
        {
            return Some(*q);
        }
        const NUMBER: Expected = Expected {
            kinds: &[ItemKind::Const],
            wrong_kind: ", not a number",
            wrong_kind_label: "expected a number or a constant",
            defined_here: None,
            wrong_kind_help: "only constants (`const name = ...`) and parameters can be used in arithmetic",
            not_module: "a number",
            module_label: "expected a number or a constant",
            unknown: "a constant or parameter",
        };
        let parameter = || {
            let params = env.params?;
            closest(&path.segments[0].name, params.keys().map(String::as_str)).map(str::to_string)
        };
        let (item, _) = self.resolve_kind(env.module, path, &NUMBER, parameter)?;
        self.const_value(item, path.span)
    }

    pub fn unknown_name(&mut self, path: &ast::Path, suggestion: Option<String>, expected: &str) {
        let help = match suggestion {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("expected {expected}; define it, or import it with `use`"),
        };
        self.report(
            Diagnostic::new(Code::UnknownName, path.span, format!("cannot find `{}` in this scope", path.to_text()))
                .label("not found")
                .help(help),
        );
    }

    pub fn type_error<T>(&mut self, expr: &Expr, expected: &str, found: &str) -> Option<T> {
        self.report(
            Diagnostic::new(Code::TypeMismatch, expr.span, format!("expected {expected}, found {found}"))
                .label(format!("expected {expected}"))
                .help("see docs/language.md for the values each property takes"),
        );
        None
    }

    /// A quantity of dimension `dim`, in SI units. `what` names the value in messages.
    pub fn quantity(&mut self, env: Env, expr: &Expr, dim: Dim, what: &str) -> Option<f64> {
        let q = self.eval(env, expr)?;
        self.check_dim(q, expr.span, dim, what)
    }

    pub fn check_dim(&mut self, q: Quantity, span: Span, dim: Dim, what: &str) -> Option<f64> {
        if q.polymorphic {
            return Some(q.value);
        }
        if q.dim == dim {
            return if dim == Dim::LENGTH { self.length(q.value, span, what) } else { Some(q.value) };
        }
        if q.dim == Dim::COUNT {
            let mut help = format!("write the unit: {}", dim.example_units());
            if what == "a position" || what == "a level" {
                help.push_str(
                    "; or give the assembly a grid, e.g. `grid (1 stud, 1 stud, 1 plate)`, to count grid cells",
                );
            }
            self.report(
                Diagnostic::new(Code::MissingUnit, span, format!("{what} needs a unit"))
                    .label(format!("a plain number, but {what} is {}", dim.described()))
                    .help(help),
            );
        } else if dim == Dim::COUNT {
            self.report(
                Diagnostic::new(
                    Code::UnitMismatch,
                    span,
                    format!("{what} is a plain number, found {}", q.dim.described()),
                )
                .label(format!("this is {}", q.dim.described()))
                .help("remove the unit"),
            );
        } else {
            self.report(
                Diagnostic::new(
                    Code::UnitMismatch,
                    span,
                    format!("{what} must be {}, found {}", dim.described(), q.dim.described()),
                )
                .label(format!("this is {}", q.dim.described()))
                .help(format!("use a unit of {}: {}", dim.described(), dim.example_units())),
            );
        }
        None
    }

    /// A length in metres, if it is at most [`MAX_LENGTH`] in magnitude (E0405 otherwise):
    /// sizes, positions and distances alike, so that no arithmetic on them overflows.
    fn length(&mut self, value: f64, span: Span, what: &str) -> Option<f64> {
        if value.abs() <= MAX_LENGTH {
            return Some(value);
        }
        self.report(
            Diagnostic::new(Code::OutOfRange, span, format!("{what} is beyond the 1000 m limit on lengths"))
                .label(format!("this is {} m", shown(value)))
                .help("lengths and positions are at most 1000 m in magnitude; check the unit (`mm`, `m`)"),
        );
        None
    }

    /// A strictly positive quantity (sizes, radii, distances).
    pub fn positive(&mut self, env: Env, expr: &Expr, dim: Dim, what: &str) -> Option<f64> {
        let value = self.quantity(env, expr, dim, what)?;
        if value <= 0.0 && !env.checking_template {
            self.report(
                Diagnostic::new(Code::NonPositive, expr.span, format!("{what} must be greater than zero"))
                    .label(if value == 0.0 { "this is zero".to_string() } else { "this is negative".to_string() })
                    .help(format!("{what} is strictly positive")),
            );
            return None;
        }
        Some(value)
    }

    pub fn non_negative(&mut self, env: Env, expr: &Expr, dim: Dim, what: &str) -> Option<f64> {
        let value = self.quantity(env, expr, dim, what)?;
        if value < 0.0 && !env.checking_template {
            self.report(
                Diagnostic::new(Code::OutOfRange, expr.span, format!("{what} cannot be negative"))
                    .label("this is negative")
                    .help(format!("{what} is zero or more")),
            );
            return None;
        }
        Some(value)
    }

    /// `value` if it lies within `min ..= max` (SI, shown in `unit`, which is `scale` SI
    /// units), else E0405 at `span`. `what` names the value, `help` says why the range is
    /// what it is.
    #[allow(clippy::too_many_arguments)]
    pub fn within(
        &mut self,
        value: f64,
        span: Span,
        (min, max): (f64, f64),
        (unit, scale): (&str, f64),
        what: &str,
        help: &str,
    ) -> Option<f64> {
        if (min..=max).contains(&value) {
            return Some(value);
        }
        let (bound, side) = if value < min { (min, "at least") } else { (max, "at most") };
        // A count has no unit.
        let with_unit = |v: f64| if unit.is_empty() { shown(v) } else { format!("{} {unit}", shown(v)) };
        self.report(
            Diagnostic::new(Code::OutOfRange, span, format!("{what} must be {side} {}", with_unit(bound / scale)))
                .label(format!("this is {}", with_unit(value / scale)))
                .help(help.to_string()),
        );
        None
    }

    pub fn string<'e>(&mut self, expr: &'e Expr, what: &str) -> Option<&'e str> {
        match &expr.kind {
            ExprKind::Str(s) => Some(s),
            _ => self.type_error(expr, &format!("{what} as a string in quotes"), describe(expr)),
        }
    }

    pub fn boolean(&mut self, expr: &Expr, what: &str) -> Option<bool> {
        match &expr.kind {
            ExprKind::Bool(b) => Some(*b),
            _ => self.type_error(expr, &format!("{what}: `true` or `false`"), describe(expr)),
        }
    }

    /// One of a fixed set of words, e.g. an axis `x` or a sequencer `greedy`.
    pub fn symbol<'o>(&mut self, expr: &Expr, options: &[&'o str], what: &str) -> Option<&'o str> {
        let ExprKind::Path(path) = &expr.kind else {
            return self.type_error(expr, &format!("{what} ({})", options.join(", ")), describe(expr));
        };
        let text = path.to_text();
        if let Some(found) = options.iter().find(|o| **o == text) {
            return Some(found);
        }
        let help = match closest(&text, options.iter().copied()) {
            Some(s) => format!("did you mean `{s}`? {what} is one of {}", options.join(", ")),
            None => format!("{what} is one of {}", options.join(", ")),
        };
        self.report(
            Diagnostic::new(Code::OutOfRange, path.span, format!("unknown {what} `{text}`"))
                .label(format!("not a known {what}"))
                .help(help),
        );
        None
    }

    /// A tuple of quantities of one dimension. Bare numbers are scaled by `grid` when
    /// given (one pitch per component).
    pub fn tuple(
        &mut self,
        env: Env,
        expr: &Expr,
        lens: &[usize],
        dim: Dim,
        grid: Option<[f64; 3]>,
        what: &str,
    ) -> Option<Vec<f64>> {
        let items = match &expr.kind {
            ExprKind::Tuple(items) => items.as_slice(),
            _ => {
                return self.type_error(
                    expr,
                    &format!("{what} as a tuple `(…)` of {}", describe_lens(lens)),
                    describe(expr),
                );
            }
        };
        if !lens.contains(&items.len()) {
            return self.type_error(
                expr,
                &format!("{what} with {}", describe_lens(lens)),
                &crate::diag::count(items.len(), "component"),
            );
        }
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for (i, item) in items.iter().enumerate() {
            let Some(q) = self.eval(env, item) else {
                ok = false;
                continue;
            };
            let value = match grid {
                Some(pitch) if q.dim == Dim::COUNT && !q.polymorphic => {
                    self.length(q.value * pitch[i.min(2)], item.span, what)
                }
                _ => self.check_dim(q, item.span, dim, what),
            };
            match value {
                Some(v) => out.push(v),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A direction: `-z`, `+x`, `y`, or a tuple of three plain numbers; normalised.
    pub fn direction(&mut self, env: Env, expr: &Expr, what: &str) -> Option<Vector3<f64>> {
        let (sign, inner) = match &expr.kind {
            ExprKind::Unary(UnOp::Neg, inner) => (-1.0, inner.as_ref()),
            ExprKind::Unary(UnOp::Pos, inner) => (1.0, inner.as_ref()),
            _ => (1.0, expr),
        };
        if let ExprKind::Path(path) = &inner.kind
            && path.is_single()
        {
            let axis = match path.segments[0].name.as_str() {
                "x" => Some(Vector3::x()),
                "y" => Some(Vector3::y()),
                "z" => Some(Vector3::z()),
                _ => None,
            };
            if let Some(axis) = axis {
                return Some(axis * sign);
            }
        }
        let v = self.tuple(env, expr, &[3], Dim::COUNT, None, what)?;
        let v = Vector3::new(v[0], v[1], v[2]);
        if v.norm() < 1e-12 {
            self.report(
                Diagnostic::new(Code::OutOfRange, expr.span, format!("{what} is the zero vector"))
                    .label("has no direction")
                    .help("write an axis such as `-z`, or a non-zero vector `(0, 0, -1)`"),
            );
            return None;
        }
        // Scaled first, so that `(1e300, 1e300, 0)` does not overflow to a zero vector.
        Some((v / v.amax()).normalize())
    }

    /// `at (x, y[, z]) level n rot a`. Two components take z from `level`. Bare numbers
    /// count `grid` cells. `rot` is an angle about z, or a tuple of roll, pitch, yaw.
    pub fn pose(&mut self, env: Env, pose: &ast::Pose, grid: Option<[f64; 3]>) -> Option<Pose> {
        let mut ok = true;
        for (i, clause) in pose.clauses.iter().enumerate() {
            if let Some(first) = pose.clauses[..i].iter().find(|c| c.kind == clause.kind) {
                self.report(
                    Diagnostic::new(
                        Code::DuplicateProperty,
                        clause.span,
                        format!("`{}` given twice", clause.kind.keyword()),
                    )
                    .label("given again here")
                    .with_secondary(first.span, "first given here")
                    .help("a pose has at most one `at`, one `level` and one `rot`"),
                );
                ok = false;
            }
        }
        let mut translation = Vector3::zeros();
        // Decided from the syntax, so an error inside the position does not also make
        // `level` look like a second height.
        let two_components = pose
            .get(PoseClauseKind::At)
            .is_some_and(|at| matches!(&at.value.kind, ExprKind::Tuple(items) if items.len() == 2));
        if let Some(at) = pose.get(PoseClauseKind::At) {
            match self.tuple(env, &at.value, &[2, 3], Dim::LENGTH, grid, "a position") {
                Some(v) => {
                    translation.x = v[0];
                    translation.y = v[1];
                    if v.len() == 3 {
                        translation.z = v[2];
                    }
                }
                None => ok = false,
            }
        }
        if let Some(level) = pose.get(PoseClauseKind::Level) {
            if pose.get(PoseClauseKind::At).is_some() && !two_components {
                self.report(
                    Diagnostic::new(
                        Code::DuplicateProperty,
                        level.span,
                        "height given twice: by `level` and by the position's z",
                    )
                    .label("`level` sets z")
                    .help("give the position as `(x, y)` when using `level`"),
                );
                ok = false;
            } else if let Some(q) = self.eval(env, &level.value) {
                let z = match grid {
                    Some(pitch) if q.dim == Dim::COUNT && !q.polymorphic => {
                        self.length(q.value * pitch[2], level.value.span, "a level")
                    }
                    _ => self.check_dim(q, level.value.span, Dim::LENGTH, "a level"),
                };
                match z {
                    Some(z) => translation.z = z,
                    None => ok = false,
                }
            } else {
                ok = false;
            }
        }
        let mut rotation = UnitQuaternion::identity();
        if let Some(rot) = pose.get(PoseClauseKind::Rot) {
            match &rot.value.kind {
                ExprKind::Tuple(_) => match self.tuple(env, &rot.value, &[3], Dim::ANGLE, None, "a rotation") {
                    Some(v) => rotation = UnitQuaternion::from_euler_angles(v[0], v[1], v[2]),
                    None => ok = false,
                },
                _ => match self.quantity(env, &rot.value, Dim::ANGLE, "a rotation") {
                    Some(angle) => rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
                    None => ok = false,
                },
            }
        }
        ok.then(|| Pose::from_parts(Translation3::from(translation), rotation))
    }

    /// A shape constructor: `box(x, y, z)`, `cylinder(radius|diameter, height)`,
    /// `mesh("file.stl", scale: 1)`.
    pub fn shape(&mut self, env: Env, expr: &Expr) -> Option<Shape> {
        let ExprKind::Call(call) = &expr.kind else {
            return self.type_error(expr, "a shape (`box(...)`, `cylinder(...)` or `mesh(...)`)", describe(expr));
        };
        let name = call.callee.to_text();
        match name.as_str() {
            "box" => {
                let args = self.bind_args(call, &["x", "y", "z"], &["x", "y", "z"])?;
                let x = self.positive(env, args[0]?, Dim::LENGTH, "a box's x size");
                let y = self.positive(env, args[1]?, Dim::LENGTH, "a box's y size");
                let z = self.positive(env, args[2]?, Dim::LENGTH, "a box's z size");
                Some(Shape::Cuboid { half_extents: Vector3::new(x?, y?, z?) / 2.0 })
            }
            "cylinder" => {
                let args = self.bind_args(call, &["radius", "height", "diameter"], &["height"])?;
                let radius = match (args[0], args[2]) {
                    (Some(r), None) => self.positive(env, r, Dim::LENGTH, "a cylinder's radius"),
                    (None, Some(d)) => self.positive(env, d, Dim::LENGTH, "a cylinder's diameter").map(|d| d / 2.0),
                    _ => {
                        self.report(
                            Diagnostic::new(
                                Code::BadArguments,
                                call.span,
                                "a cylinder needs exactly one of `radius` and `diameter`",
                            )
                            .label("give `radius:` or `diameter:`")
                            .help("e.g. `cylinder(diameter: 4.8 mm, height: 1.7 mm)`"),
                        );
                        None
                    }
                };
                let height = self.positive(env, args[1]?, Dim::LENGTH, "a cylinder's height");
                Some(Shape::Cylinder { radius: radius?, half_height: height? / 2.0 })
            }
            "mesh" => {
                let args = self.bind_args(call, &["file", "scale"], &["file"])?;
                let file = self.string(args[0]?, "a mesh file")?.to_string();
                let scale = match args[1] {
                    Some(s) => self.positive(env, s, Dim::COUNT, "a mesh scale")?,
                    None => 1.0,
                };
                let path = self.relative_path(env.module, &file);
                self.require_binary_file(&path, args[0]?.span, "mesh file");
                Some(Shape::Mesh { path, scale })
            }
            "hull" => {
                let mut points = Vec::with_capacity(call.args.len());
                let mut ok = true;
                for arg in &call.args {
                    if let Some(name) = &arg.name {
                        self.report(
                            Diagnostic::new(Code::BadArguments, name.span, "a hull's points are not named")
                                .label("unexpected name")
                                .help("write `hull((x, y, z), (x, y, z), ...)`"),
                        );
                        ok = false;
                        continue;
                    }
                    match self.tuple(env, &arg.value, &[3], Dim::LENGTH, None, "a point") {
                        Some(v) => points.push(nalgebra::Point3::new(v[0], v[1], v[2])),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                if !crate::pose::spans_volume(&points) {
                    self.report(
                        Diagnostic::new(
                            Code::BadArguments,
                            call.span,
                            "a hull needs four points or more, not all in one plane",
                        )
                        .label(format!("{} that span no volume", crate::diag::count(points.len(), "point")))
                        .help(
                            "give the corners of a solid: `hull((0, 0, 0), (1 mm, 0, 0), (0, 1 mm, 0), (0, 0, 1 mm))`",
                        ),
                    );
                    return None;
                }
                Some(Shape::Hull { points })
            }
            _ => {
                let help = match closest(&name, ["box", "cylinder", "mesh", "hull"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "shapes are `box(...)`, `cylinder(...)`, `mesh(...)` and `hull(...)`".to_string(),
                };
                self.report(
                    Diagnostic::new(Code::UnknownKind, call.callee.span, format!("unknown shape `{name}`"))
                        .label("not a shape")
                        .help(help),
                );
                None
            }
        }
    }

    /// A shape, or `array(shape, nx, ny, pitch: length)`: a grid of copies centred on the
    /// origin.
    pub fn solids(&mut self, env: Env, expr: &Expr, pose: Pose) -> Option<Vec<Solid>> {
        if let Some((item, offsets)) = self.array_copies(env, expr, "shape")? {
            let shape = self.shape(env, item)?;
            return Some(
                offsets.into_iter().map(|offset| Solid { shape: shape.clone(), pose: pose * offset }).collect(),
            );
        }
        let shape = self.shape(env, expr)?;
        Some(vec![Solid { shape, pose }])
    }

    /// `array(ITEM, nx, ny, pitch: length)`: the item and the offsets of its copies, a grid
    /// along x and y centred on the origin. `Some(None)` when `expr` is no array; `None`
    /// when it is one with an error (reported). `item` names the first parameter.
    pub fn array_copies<'e>(&mut self, env: Env, expr: &'e Expr, item: &str) -> Option<Option<(&'e Expr, Vec<Pose>)>> {
        let ExprKind::Call(call) = &expr.kind else { return Some(None) };
        if call.callee.to_text() != "array" {
            return Some(None);
        }
        let args = self.bind_args(call, &[item, "nx", "ny", "pitch"], &[item, "nx", "ny", "pitch"])?;
        let nx = self.count(env, args[1]?, "`nx`");
        let ny = self.count(env, args[2]?, "`ny`");
        let pitch = self.positive(env, args[3]?, Dim::LENGTH, "an array pitch");
        let (nx, ny, pitch) = (nx?, ny?, pitch?);
        if nx as u64 * ny as u64 > MAX_ARRAY_COPIES {
            self.report(
                Diagnostic::new(
                    Code::OutOfRange,
                    expr.span,
                    format!(
                        "an array of {nx} x {ny} = {} copies is too large",
                        crate::diag::thousands(nx as u64 * ny as u64)
                    ),
                )
                .label(format!("at most {} copies in all", crate::diag::thousands(MAX_ARRAY_COPIES)))
                .help("an array stands for studs or holes of one part; use fewer, larger copies, or several parts"),
            );
            return None;
        }
        let mut offsets = Vec::with_capacity((nx * ny) as usize);
        for i in 0..nx {
            for j in 0..ny {
                let x = (i as f64 - (nx as f64 - 1.0) / 2.0) * pitch;
                let y = (j as f64 - (ny as f64 - 1.0) / 2.0) * pitch;
                offsets.push(Pose::translation(x, y, 0.0));
            }
        }
        Some(Some((args[0]?, offsets)))
    }

    /// A positive whole count.
    pub fn count(&mut self, env: Env, expr: &Expr, what: &str) -> Option<u32> {
        let value = self.quantity(env, expr, Dim::COUNT, what)?;
        if value.fract() != 0.0 || !(1.0..=10_000.0).contains(&value) {
            if env.checking_template {
                return Some(1);
            }
            self.report(
                Diagnostic::new(Code::OutOfRange, expr.span, format!("{what} must be a whole number from 1 to 10000"))
                    .label(format!("this is {value}"))
                    .help("counts are whole numbers"),
            );
            return None;
        }
        Some(value as u32)
    }

    /// Matches a call's arguments to parameter names: positional first, then named.
    /// Returns one slot per parameter.
    pub fn bind_args<'c>(
        &mut self,
        call: &'c ast::Call,
        params: &[&str],
        required: &[&str],
    ) -> Option<Vec<Option<&'c Expr>>> {
        let mut slots: Vec<Option<&Expr>> = vec![None; params.len()];
        let mut ok = true;
        let name = call.callee.to_text();
        let mut positional = 0;
        // Parameters that a misspelt argument was probably meant to be.
        let mut misspelt: Vec<&str> = Vec::new();
        let mut seen_named = false;
        for arg in &call.args {
            seen_named |= arg.name.is_some();
            let index = match &arg.name {
                None if seen_named => {
                    self.report(
                        Diagnostic::new(
                            Code::BadArguments,
                            arg.span,
                            format!("a positional argument of `{name}` after a named one"),
                        )
                        .label("positional after named")
                        .help("give positional arguments first, or name this one too"),
                    );
                    ok = false;
                    continue;
                }
                None => {
                    let i = positional;
                    positional += 1;
                    if i >= params.len() {
                        self.report(
                            Diagnostic::new(
                                Code::BadArguments,
                                arg.span,
                                format!("`{name}` takes at most {}", crate::diag::count(params.len(), "argument")),
                            )
                            .label("one too many")
                            .help(format!("the parameters are {}", params.join(", "))),
                        );
                        ok = false;
                        continue;
                    }
                    i
                }
                Some(ident) => match params.iter().position(|p| *p == ident.name) {
                    Some(i) => i,
                    None => {
                        let suggestion = closest(&ident.name, params.iter().copied());
                        misspelt.extend(suggestion);
                        let help = match suggestion {
                            Some(s) => format!("did you mean `{s}`?"),
                            None => format!("the parameters of `{name}` are {}", params.join(", ")),
                        };
                        self.report(
                            Diagnostic::new(
                                Code::BadArguments,
                                ident.span,
                                format!("`{name}` has no parameter `{}`", ident.name),
                            )
                            .label("unknown parameter")
                            .help(help),
                        );
                        ok = false;
                        continue;
                    }
                },
            };
            if slots[index].is_some() {
                self.report(
                    Diagnostic::new(
                        Code::BadArguments,
                        arg.span,
                        format!("`{}` given twice to `{name}`", params[index]),
                    )
                    .label("given again")
                    .help("give each argument once"),
                );
                ok = false;
                continue;
            }
            slots[index] = Some(&arg.value);
        }
        for (i, param) in params.iter().enumerate() {
            if slots[i].is_none() && required.contains(param) && !misspelt.contains(param) {
                self.report(
                    Diagnostic::new(Code::BadArguments, call.span, format!("`{name}` is missing `{param}`"))
                        .label(format!("needs `{param}`"))
                        .help(format!("`{name}` takes {}", params.join(", "))),
                );
                ok = false;
            }
        }
        ok.then_some(slots)
    }
}

fn describe_lens(lens: &[usize]) -> String {
    let parts: Vec<String> = lens.iter().map(|n| n.to_string()).collect();
    let noun = if lens == [1] { "component" } else { "components" };
    format!("{} {noun}", parts.join(" or "))
}

pub fn describe(expr: &Expr) -> &'static str {
    match &expr.kind {
        ExprKind::Number { unit: None, .. } => "a plain number",
        ExprKind::Number { .. } => "a quantity",
        ExprKind::Str(_) => "a string",
        ExprKind::Bool(_) => "a boolean",
        ExprKind::Path(_) => "a name",
        ExprKind::Call(_) => "a call",
        ExprKind::List(_) => "a list",
        ExprKind::Tuple(_) => "a tuple",
        ExprKind::Range(..) => "a range",
        ExprKind::Paren(_) | ExprKind::Unary(..) | ExprKind::Binary(..) => "an expression",
    }
}

/// A number as a message shows it: plainly when it is of everyday size, else as `2e19`.
pub fn shown(value: f64) -> String {
    let size = value.abs();
    if size == 0.0 || (1e-3..1e5).contains(&size) {
        return format!("{value}");
    }
    // Six significant digits at most: `3.2e297`, not `3.2000000000000005e297`.
    let text = format!("{value:.5e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_huge_direction_is_still_a_direction() {
        let text = "use std::tools::pg70\ngrasp g: pinch(x) {\n    tool pg70\n    approach (1e300, 0, -1e300)\n}\n";
        let checked =
            crate::driver::check_text(&crate::source::FsWorld, std::path::Path::new("direction.asm"), text.into());
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let approach = checked.model.grasps[0].approach;
        let expected = nalgebra::Vector3::new(1.0, 0.0, -1.0).normalize();
        assert!((approach - expected).norm() < 1e-12, "{approach:?}");
    }

    #[test]
    fn numbers_are_shown_short() {
        for (value, text) in [
            (0.0, "0"),
            (0.01, "0.01"),
            (3600.0, "3600"),
            (2e19, "2e19"),
            (3.2000000000000005e297, "3.2e297"),
            (1e-5, "1e-5"),
            (-1.5e7, "-1.5e7"),
        ] {
            assert_eq!(super::shown(value), text);
        }
    }
}
