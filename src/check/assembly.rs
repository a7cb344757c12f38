//! Lowering of assemblies: instances, steps, `before` constraints, subassemblies, and
//! the checks that the build instructions are well formed.

use std::collections::HashMap;

use super::eval::Env;
use super::{Checker, Expected};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::*;
use crate::resolve::{ItemKind, ItemRef, ModuleId};
use crate::source::Span;
use crate::syntax::ast::{self, Block, DeclKind, ExprKind, Ident, Stmt};
use crate::units::Dim;

const ASSEMBLY_PROPS: &[&str] = &["grid", "step", "assembly", "contact", "floating", "hanging"];

fn instance_name(stmt: &Stmt) -> Option<&str> {
    match stmt {
        Stmt::Instance { name, .. } => Some(name.name.as_str()),
        _ => None,
    }
}

/// A nested `assembly name { ... }` definition visible from an assembly body.
#[derive(Clone, Copy)]
struct NestedDef<'a> {
    name: &'a Ident,
    body: &'a Block,
    /// The grid of the assembly that defines it, which it inherits.
    grid: Option<[f64; 3]>,
}

/// An assembly to lower: a top-level item or a nested definition.
struct Source<'a> {
    module: ModuleId,
    qualified: String,
    name: &'a Ident,
    body: Option<&'a Block>,
    placement: Option<&'a ast::InClause>,
    /// `assembly name: other ...`: a copy of another assembly.
    base: Option<&'a ast::Base>,
    /// Nested definitions of enclosing assemblies, innermost last.
    outer: Vec<NestedDef<'a>>,
    /// The enclosing assembly's grid, for nested definitions.
    grid: Option<[f64; 3]>,
    /// Statements of its item had syntax errors: it is checked, but not used.
    incomplete: bool,
}

/// An instance while its assembly is being lowered.
struct Pending {
    name: Ident,
    kind: InstanceKind,
    pose: Pose,
    step: Option<(usize, Span)>,
    span: Span,
}

impl<'p> Checker<'p> {
    pub fn top_assembly(&mut self, item: ItemRef) -> Option<AssemblyId> {
        let decl = self.decl(item);
        let name = decl.name.as_ref()?;
        let source = Source {
            module: item.module,
            qualified: self.program.qualified_name(item),
            name,
            body: decl.body.as_ref(),
            placement: decl.placement.as_ref(),
            base: decl.base.as_ref(),
            outer: Vec::new(),
            grid: None,
            incomplete: decl.incomplete.is_some(),
        };
        self.assembly(source, None)
    }

    /// Lowers an assembly once (memoised by its name's span). `used_at` is the instance
    /// type that asked for it, so a cycle can be reported there.
    fn assembly(&mut self, source: Source<'p>, used_at: Option<Span>) -> Option<AssemblyId> {
        let key = source.name.span;
        if let Some(pos) = self.assembly_stack.iter().position(|s| *s == key) {
            let span = used_at.unwrap_or(key);
            let mut diag = Diagnostic::new(
                Code::RecursiveAssembly,
                span,
                format!("assembly `{}` contains itself", source.name.name),
            )
            .label("placed inside itself here")
            .with_secondary(key, "this assembly");
            for outer in &self.assembly_stack[pos + 1..] {
                diag = diag.with_secondary(*outer, "which is placed in it through this assembly");
            }
            self.report(diag.help("a subassembly cannot contain the assembly it is part of; remove this placement"));
            return None;
        }
        if let Some(id) = self.assemblies.get(&key) {
            return *id;
        }
        if self.assembly_stack.len() >= super::MAX_DEPTH {
            self.report(
                Diagnostic::new(
                    Code::RecursiveAssembly,
                    used_at.unwrap_or(key),
                    format!("subassemblies nested more than {} deep", super::MAX_DEPTH),
                )
                .label("too deep")
                .help("flatten some levels of subassemblies"),
            );
            self.assemblies.insert(key, None);
            return None;
        }
        self.assembly_stack.push(key);
        let id = self.lower_assembly(&source).filter(|_| !source.incomplete);
        self.assembly_stack.pop();
        self.assemblies.insert(key, id);
        id
    }

    fn lower_assembly(&mut self, source: &Source<'p>) -> Option<AssemblyId> {
        let env = Env::module(source.module);
        let mut ok = true;
        let placement = match source.placement {
            None => None,
            Some(clause) => {
                let cell = self.resolve_decl(source.module, &clause.cell, DeclKind::Cell).and_then(|c| self.cell(c));
                let pose = self.pose(env, &clause.pose, None);
                match (cell, pose) {
                    (Some(c), Some(p)) => Some((c, p)),
                    _ => {
                        ok = false;
                        None
                    }
                }
            }
        };
        let stmts: &[Stmt] = source.body.map_or(&[], |b| b.stmts.as_slice());
        if let Some(base) = source.base {
            return self.copied_assembly(source, base, placement, ok);
        }
        let mut interlocking = false;
        let mut settle_floating = false;
        let mut group_hanging = false;

        let mut grid = source.grid;
        let mut own_grid = false;
        for stmt in stmts {
            if let Stmt::Prop { key, values, pose, block, span } = stmt
                && key.name == "grid"
            {
                let prop = super::Prop { key, values, pose, block: block.as_ref(), span: *span };
                if own_grid {
                    self.report(
                        Diagnostic::new(Code::DuplicateProperty, key.span, "`grid` given twice")
                            .label("given again here")
                            .help("an assembly has one grid"),
                    );
                    ok = false;
                    continue;
                }
                match self
                    .single(&prop, "a grid `(x, y, z)`")
                    .and_then(|e| self.tuple(env, e, &[3], Dim::LENGTH, None, "a grid"))
                {
                    Some(v) if v.iter().all(|p| *p > 0.0) => {
                        grid = Some([v[0], v[1], v[2]]);
                        own_grid = true;
                    }
                    Some(_) => {
                        self.report(
                            Diagnostic::new(Code::NonPositive, prop.span, "grid pitches must be greater than zero")
                                .label("zero or negative pitch")
                                .help("e.g. `grid (1 stud, 1 stud, 1 plate)`"),
                        );
                        ok = false;
                    }
                    None => ok = false,
                }
            }
        }

        // Nested definitions first: steps may place them before they are written.
        let mut scope = source.outer.clone();
        for stmt in stmts {
            if let Stmt::Prop { key, values, block, .. } = stmt
                && key.name == "assembly"
            {
                match (values.as_slice(), block) {
                    ([value], Some(body)) => match &value.kind {
                        ExprKind::Path(p) if p.is_single() => {
                            scope.push(NestedDef { name: &p.segments[0], body, grid })
                        }
                        _ => {
                            self.type_error::<()>(value, "a subassembly name", "something else");
                            ok = false;
                        }
                    },
                    _ => {
                        self.report(
                            Diagnostic::new(
                                Code::MisplacedStatement,
                                key.span,
                                "a subassembly needs a name and a body",
                            )
                            .label("incomplete subassembly")
                            .help("write `assembly wing { step { ... } }`"),
                        );
                        ok = false;
                    }
                }
            }
        }
        let mut pending: Vec<Pending> = Vec::new();
        // Instances whose type or pose had errors: already reported, so references to
        // them are not reported again as unknown.
        let mut broken: std::collections::HashSet<&str> = std::collections::HashSet::new();
        let mut steps: Vec<Step> = Vec::new();
        let mut references: Vec<(Ident, usize)> = Vec::new();
        let mut befores: Vec<(&Ident, &Ident, Span)> = Vec::new();
        for stmt in stmts {
            match stmt {
                Stmt::Instance { .. } => {
                    if let Some(p) = self.instance(source, &scope, grid, stmt, None) {
                        pending.push(p);
                    } else {
                        broken.extend(instance_name(stmt));
                        ok = false;
                    }
                }
                Stmt::Before { first, then, span } => befores.push((first, then, *span)),
                Stmt::Prop { key, values, pose, block, span } => match key.name.as_str() {
                    "grid" | "assembly" => {}
                    "contact" | "floating" | "hanging" => {
                        let prop = super::Prop { key, values, pose, block: block.as_ref(), span: *span };
                        let (options, what, flag, set) = match key.name.as_str() {
                            "contact" => {
                                (&["exact", "interlocking"], "contact rule", &mut interlocking, "interlocking")
                            }
                            "floating" => (&["error", "settle"], "floating rule", &mut settle_floating, "settle"),
                            _ => (&["error", "group"], "hanging rule", &mut group_hanging, "group"),
                        };
                        match self.single(&prop, &format!("a {what}")).and_then(|e| self.symbol(e, options, what)) {
                            Some(rule) => *flag = rule == set,
                            None => ok = false,
                        }
                    }
                    "step" => {
                        let index = steps.len();
                        let name = match values.as_slice() {
                            [] => None,
                            [v] => match &v.kind {
                                ExprKind::Str(s) => Some(s.clone()),
                                _ => {
                                    self.type_error::<()>(v, "a step name in quotes", "something else");
                                    ok = false;
                                    None
                                }
                            },
                            [_, extra, ..] => {
                                self.type_error::<()>(extra, "one step name", "several values");
                                ok = false;
                                None
                            }
                        };
                        if let Some(clause) = pose.clauses.first() {
                            self.report(
                                Diagnostic::new(Code::MisplacedStatement, clause.span, "a step has no pose")
                                    .label("unexpected pose")
                                    .help("poses belong to the instances inside the step"),
                            );
                            ok = false;
                        }
                        steps.push(Step { name, members: Vec::new(), span: key.span.to(*span) });
                        let Some(block) = block else {
                            self.report(
                                Diagnostic::new(Code::MisplacedStatement, key.span, "a step needs a body `{ ... }`")
                                    .label("empty step")
                                    .help("list the parts the step places: `step { a: brick_2x4 at (0, 0) level 1 }`"),
                            );
                            ok = false;
                            continue;
                        };
                        for inner in &block.stmts {
                            match inner {
                                Stmt::Instance { span, .. } => {
                                    match self.instance(source, &scope, grid, inner, Some((index, *span))) {
                                        Some(p) => pending.push(p),
                                        None => {
                                            broken.extend(instance_name(inner));
                                            ok = false;
                                        }
                                    }
                                }
                                Stmt::Prop { key, values, pose, block: None, .. }
                                    if values.is_empty() && pose.is_empty() =>
                                {
                                    references.push((key.clone(), index));
                                }
                                Stmt::Before { first, then, span } => befores.push((first, then, *span)),
                                other => {
                                    self.report(
                                        Diagnostic::new(Code::MisplacedStatement, other.span(), "a step contains part instances and names of parts")
                                            .label("not allowed in a step")
                                            .help("write `name: type at (...)`, or just `name` for a part declared in the assembly"),
                                    );
                                    ok = false;
                                }
                            }
                        }
                    }
                    _ => {
                        let _ = self.unknown_property(key, ASSEMBLY_PROPS, "an assembly");
                        ok = false;
                    }
                },
                Stmt::Call { .. } => {
                    self.misplaced(stmt, "an assembly");
                    ok = false;
                }
            }
        }

        // Names must be unique before steps can refer to them.
        let mut by_name: HashMap<&str, usize> = HashMap::new();
        for (i, p) in pending.iter().enumerate() {
            if let Some(&first) = by_name.get(p.name.name.as_str()) {
                self.report(
                    Diagnostic::new(
                        Code::DuplicateInstance,
                        p.name.span,
                        format!("`{}` is declared twice in this assembly", p.name.name),
                    )
                    .label("declared again here")
                    .with_secondary(pending[first].name.span, "first declared here")
                    .help("give each instance its own name"),
                );
                ok = false;
            } else {
                by_name.insert(&p.name.name, i);
            }
        }
        let mut placed: Vec<Option<(usize, Span)>> = pending.iter().map(|p| p.step).collect();
        for (reference, step) in &references {
            if broken.contains(reference.name.as_str()) {
                continue;
            }
            match by_name.get(reference.name.as_str()) {
                Some(&i) => {
                    if let Some((_, first)) = placed[i] {
                        self.report(
                            Diagnostic::new(
                                Code::PartInTwoSteps,
                                reference.span,
                                format!("`{}` is placed twice", reference.name),
                            )
                            .label("placed again here")
                            .with_secondary(first, "first placed here")
                            .help("each part is placed in exactly one step"),
                        );
                        ok = false;
                    } else {
                        placed[i] = Some((*step, reference.span));
                    }
                }
                None => {
                    let help = match closest(&reference.name, by_name.keys().copied()) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!("declare it: `{}: <part type> at (...)`", reference.name),
                    };
                    self.report(
                        Diagnostic::new(
                            Code::StepUnknownPart,
                            reference.span,
                            format!("no part `{}` in this assembly", reference.name),
                        )
                        .label("unknown part")
                        .help(help),
                    );
                    ok = false;
                }
            }
        }
        for (i, p) in pending.iter().enumerate() {
            if placed[i].is_none() && by_name.get(p.name.name.as_str()) == Some(&i) {
                self.report(
                    Diagnostic::new(
                        Code::PartInNoStep,
                        p.name.span,
                        format!("`{}` is not placed in any step", p.name.name),
                    )
                    .label("declared here, never placed")
                    .help(format!("add `{}` to a step, or declare it inside one", p.name.name)),
                );
                ok = false;
            }
        }

        let mut before = Vec::new();
        for (first, then, span) in &befores {
            if broken.contains(first.name.as_str()) || broken.contains(then.name.as_str()) {
                continue;
            }
            let a = self.before_operand(first, &by_name);
            let b = self.before_operand(then, &by_name);
            if let (Some(a), Some(b)) = (a, b) {
                before.push(Before { first: a, then: b, span: *span });
            } else {
                ok = false;
            }
        }
        if !self.check_before(&before, &pending, &placed) {
            ok = false;
        }

        let instances: Vec<Instance> = pending
            .into_iter()
            .zip(placed)
            .map(|(p, step)| Instance {
                name: p.name.name,
                kind: p.kind,
                pose: p.pose,
                step: step.map_or(0, |s| s.0),
                span: self.program.sources.original(p.span),
            })
            .collect();
        for (i, instance) in instances.iter().enumerate() {
            if let Some(step) = steps.get_mut(instance.step) {
                step.members.push(i);
            }
        }
        if !ok {
            return None;
        }
        let id = AssemblyId(self.model.assemblies.len() as u32);
        self.model.assemblies.push(Assembly {
            name: source.qualified.clone(),
            placement,
            instances,
            steps,
            before,
            interlocking,
            settle_floating,
            group_hanging,
            span: self.program.sources.original(source.name.span),
        });
        Some(id)
    }

    /// `assembly name: other [in CELL POSE]`: the instances, steps and constraints of
    /// `other`, under a new name (so an imported LDraw model can be placed in a cell).
    fn copied_assembly(
        &mut self,
        source: &Source<'p>,
        base: &'p ast::Base,
        placement: Option<(CellId, Pose)>,
        ok: bool,
    ) -> Option<AssemblyId> {
        let mut ok = ok;
        if let Some(args) = &base.args {
            let span = args.first().map_or(base.span, |a| a.value.span);
            self.report(
                Diagnostic::new(Code::BadArguments, span, "an assembly takes no arguments")
                    .label("unexpected arguments")
                    .help(format!("write `assembly {}: {}`", source.name.name, base.path.to_text())),
            );
            ok = false;
        }
        if let Some(stmt) = source.body.and_then(|b| b.stmts.first()) {
            self.report(
                Diagnostic::new(Code::MisplacedStatement, stmt.span(), "an assembly copied from another has no body")
                    .label("not allowed here")
                    .help(format!(
                        "the parts and steps come from `{}`; write their changes there",
                        base.path.to_text()
                    )),
            );
            ok = false;
        }
        let item = self.resolve_decl(source.module, &base.path, DeclKind::Assembly)?;
        let original = self.top_assembly(item)?;
        if !ok {
            return None;
        }
        let copy = Assembly {
            name: source.qualified.clone(),
            placement,
            span: self.program.sources.original(source.name.span),
            ..self.model.assembly(original).clone()
        };
        let id = AssemblyId(self.model.assemblies.len() as u32);
        self.model.assemblies.push(copy);
        Some(id)
    }

    fn before_operand(&mut self, ident: &Ident, by_name: &HashMap<&str, usize>) -> Option<usize> {
        if let Some(&i) = by_name.get(ident.name.as_str()) {
            return Some(i);
        }
        let help = match closest(&ident.name, by_name.keys().copied()) {
            Some(s) => format!("did you mean `{s}`?"),
            None => "`before` relates two instances of this assembly".to_string(),
        };
        self.report(
            Diagnostic::new(Code::StepUnknownPart, ident.span, format!("no part `{}` in this assembly", ident.name))
                .label("unknown part")
                .help(help),
        );
        None
    }

    /// `before` constraints must agree with the step order and must not form a cycle.
    fn check_before(&mut self, before: &[Before], pending: &[Pending], placed: &[Option<(usize, Span)>]) -> bool {
        let mut ok = true;
        for constraint in before {
            let (Some((sa, _)), Some((sb, _))) = (placed[constraint.first], placed[constraint.then]) else { continue };
            if sa > sb {
                let a = &pending[constraint.first].name;
                let b = &pending[constraint.then].name;
                self.report(
                    Diagnostic::new(
                        Code::BeforeAgainstSteps,
                        constraint.span,
                        format!("`{}` cannot come before `{}`", a.name, b.name),
                    )
                    .label(format!("asks for `{}` first", a.name))
                    .with_secondary(a.span, format!("`{}` is in step {}", a.name, sa + 1))
                    .with_secondary(b.span, format!("`{}` is in the earlier step {}", b.name, sb + 1))
                    .help("steps are built in order: move one part to another step, or drop the constraint"),
                );
                ok = false;
            }
        }
        // Depth-first search for a cycle among the constraints.
        let n = pending.len();
        let mut out: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (c, constraint) in before.iter().enumerate() {
            out[constraint.first].push(c);
        }
        let mut state = vec![0u8; n];
        let mut reported = false;
        for start in 0..n {
            if state[start] != 0 || reported {
                continue;
            }
            let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
            let mut path_edges: Vec<usize> = Vec::new();
            state[start] = 1;
            while let Some(&mut (node, ref mut next)) = stack.last_mut() {
                if *next < out[node].len() {
                    let edge = out[node][*next];
                    *next += 1;
                    let target = before[edge].then;
                    match state[target] {
                        0 => {
                            state[target] = 1;
                            path_edges.push(edge);
                            stack.push((target, 0));
                        }
                        1 => {
                            let start_at =
                                path_edges.iter().position(|&e| before[e].first == target).unwrap_or(path_edges.len());
                            let mut cycle: Vec<usize> = path_edges[start_at..].to_vec();
                            cycle.push(edge);
                            let names: Vec<&str> =
                                cycle.iter().map(|&e| pending[before[e].first].name.name.as_str()).collect();
                            let mut diag = Diagnostic::new(
                                Code::BeforeCycle,
                                before[edge].span,
                                format!("the `before` constraints form a cycle: {} → {}", names.join(" → "), names[0]),
                            )
                            .label("closes the cycle");
                            for &e in &cycle[..cycle.len() - 1] {
                                diag = diag.with_secondary(before[e].span, "part of the cycle");
                            }
                            self.report(diag.help("no order satisfies all of these; drop one of them"));
                            reported = true;
                            ok = false;
                            break;
                        }
                        _ => {}
                    }
                } else {
                    state[node] = 2;
                    stack.pop();
                    path_edges.pop();
                }
            }
        }
        ok
    }

    /// `name: type at (...)`: a part of a part type, or a placed subassembly.
    fn instance(
        &mut self,
        source: &Source<'p>,
        scope: &[NestedDef<'p>],
        grid: Option<[f64; 3]>,
        stmt: &'p Stmt,
        step: Option<(usize, Span)>,
    ) -> Option<Pending> {
        let Stmt::Instance { name, ty, args, pose, span } = stmt else { return None };
        let env = Env::module(source.module);
        if let Some(args) = args
            && let (Some(first), Some(last)) = (args.first(), args.last())
        {
            self.report(
                Diagnostic::new(Code::BadArguments, first.span.to(last.span), "an instance takes no arguments")
                    .label("unexpected arguments")
                    .help(format!(
                        "make a part type from the template first: `part my_part: {}(...)`, then `{}: my_part`",
                        ty.to_text(),
                        name.name
                    )),
            );
            return None;
        }
        let kind = self.instance_kind(source, scope, ty);
        let pose = self.pose(env, pose, grid);
        Some(Pending { name: name.clone(), kind: kind?, pose: pose?, step, span: *span })
    }

    fn instance_kind(&mut self, source: &Source<'p>, scope: &[NestedDef<'p>], ty: &ast::Path) -> Option<InstanceKind> {
        if ty.is_single()
            && let Some(def) = scope.iter().rev().find(|d| d.name.name == ty.segments[0].name)
        {
            let position = scope.iter().rposition(|d| d.name.span == def.name.span).unwrap_or(0);
            let nested = Source {
                module: source.module,
                qualified: format!("{}::{}", source.qualified, def.name.name),
                name: def.name,
                body: Some(def.body),
                placement: None,
                base: None,
                outer: scope[..=position].to_vec(),
                grid: def.grid,
                // Part of its enclosing item, which is not used if this is incomplete.
                incomplete: false,
            };
            return self.assembly(nested, Some(ty.span)).map(InstanceKind::Subassembly);
        }
        const INSTANCE_TYPE: Expected = Expected {
            kinds: &[ItemKind::Decl(DeclKind::Part), ItemKind::Decl(DeclKind::Assembly)],
            wrong_kind: ", not a part type or assembly",
            wrong_kind_label: "expected a part type or a subassembly",
            defined_here: Some("defined here"),
            wrong_kind_help: "an instance's type is a `part` or an `assembly`",
            not_module: "a part type",
            module_label: "expected a part type",
            unknown: "a part type or a subassembly",
        };
        let nested_name = || {
            if ty.is_single() {
                closest(&ty.segments[0].name, scope.iter().map(|d| d.name.name.as_str())).map(str::to_string)
            } else {
                None
            }
        };
        let (item, kind) = self.resolve_kind(source.module, ty, &INSTANCE_TYPE, nested_name)?;
        if kind == ItemKind::Decl(DeclKind::Part) {
            return self.part_type_at(item, ty).map(InstanceKind::Part);
        }
        let decl = self.decl(item);
        let name = decl.name.as_ref()?;
        let nested = Source {
            module: item.module,
            qualified: self.program.qualified_name(item),
            name,
            body: decl.body.as_ref(),
            placement: None,
            base: decl.base.as_ref(),
            outer: Vec::new(),
            grid: None,
            incomplete: decl.incomplete.is_some(),
        };
        self.assembly(nested, Some(ty.span)).map(InstanceKind::Subassembly)
    }

    /// Each part type of the root assembly (and its subassemblies) must fit at least one
    /// of the cell's grasps; pinches too narrow for it are reported once per type, with
    /// the parts of that type (geometry's W0703 leaves those grasps out: see
    /// [`GraspFit::reported`]).
    pub fn grasp_fit_checks(&mut self, root: AssemblyId) {
        let Some((cell, _)) = self.model.assembly(root).placement else { return };
        let grasps = self.model.cell(cell).grasps.clone();
        // Per part type, in order of first use: its instances' spans and names.
        let mut uses: Vec<(PartTypeId, Vec<(Span, String)>)> = Vec::new();
        let mut seen_assemblies = vec![root];
        let mut queue = vec![root];
        while let Some(a) = queue.pop() {
            for instance in &self.model.assembly(a).instances {
                match instance.kind {
                    InstanceKind::Part(t) => {
                        let at = (instance.span, instance.name.clone());
                        match uses.iter_mut().find(|(u, _)| *u == t) {
                            Some((_, list)) => list.push(at),
                            None => uses.push((t, vec![at])),
                        }
                    }
                    InstanceKind::Subassembly(s) => {
                        if !seen_assemblies.contains(&s) {
                            seen_assemblies.push(s);
                            queue.push(s);
                        }
                    }
                }
            }
        }
        for (part_type, instances) in uses {
            let part_name = self.model.part_type(part_type).name.clone();
            let fit = grasp_fit(&self.model, &grasps, part_type);
            let reasons: Vec<String> = fit.unusable.iter().map(|(_, why)| why.clone()).collect();
            let (span, _) = &instances[0];
            let grasps_span = self.model.cell(cell).grasps_span;
            if fit.usable == 0 {
                let mut help = "add a `top` grasp, or a gripper that opens wider, to the cell's `grasps`".to_string();
                if !reasons.is_empty() {
                    help = format!("{}; {help}", reasons.join("; "));
                }
                let diag =
                    Diagnostic::new(Code::NoGraspFits, *span, format!("no grasp of the cell can hold `{part_name}`"))
                        .label(format!("a `{part_name}`"))
                        .with_secondary(grasps_span, "the cell's grasps")
                        .help(help);
                self.report(diag);
            } else if fit.reported() {
                let count = instances.len();
                let which =
                    if count == 1 { String::new() } else { format!(" (`{}` and {} more)", instances[0].1, count - 1) };
                let mut diag = Diagnostic::new(
                    Code::GraspTooNarrow,
                    *span,
                    format!("no pinch of the cell can hold `{part_name}`{which}: only fallback grasps can place it"),
                )
                .label(format!("`{}`, a `{part_name}`", instances[0].1))
                .with_secondary(grasps_span, "the cell's grasps");
                for (other, name) in instances.iter().skip(1).take(4) {
                    diag = diag.with_secondary(*other, format!("`{name}`, another `{part_name}`"));
                }
                let more = if count > 5 { format!(" ({} more not labelled)", count - 5) } else { String::new() };
                let these = if count == 1 { "this part".to_string() } else { format!("each of these {count} parts") };
                diag = diag.help(format!(
                    "{}; the sequencer places {these} with its other grasps, at a fallback's cost{more}",
                    reasons.join("; ")
                ));
                self.report(diag);
            }
        }
    }
}

/// How a part type fits the cell's grasps, by its size alone (the same for every
/// instance: geometry's `grasp_option` applies the same two tests in the part's frame).
pub struct GraspFit {
    /// The grasps that fit, and those of them that are not fallbacks.
    pub usable: usize,
    pub usable_preferred: usize,
    /// The grasps too narrow for it, or that hold parts higher up than it is, in words.
    pub unusable: Vec<(GraspId, String)>,
}

impl GraspFit {
    /// Whether W0509 reports the type: only fallbacks fit, and some grasp does not. Its
    /// `unusable` grasps are then not reported again per part by geometry's W0703.
    pub fn reported(&self) -> bool {
        self.usable > 0 && self.usable_preferred == 0 && !self.unusable.is_empty()
    }
}

/// Which of `grasps` fit `part_type`, by the part's width across each pinch (with the
/// grasp's clearance) and its height against an absolute contact height.
pub fn grasp_fit(model: &Model, grasps: &[GraspId], part_type: PartTypeId) -> GraspFit {
    let part = model.part_type(part_type);
    let extent = part.bounds.extent();
    let mut fit = GraspFit { usable: 0, usable_preferred: 0, unusable: Vec::new() };
    for &g in grasps {
        let grasp = model.grasp(g);
        if let Some(parts) = &grasp.parts
            && !parts.contains(&part_type)
        {
            continue;
        }
        if let ContactHeight::Absolute(height) = grasp.contact
            && height > extent.z + 1e-12
        {
            fit.unusable.push((
                g,
                format!(
                    "`{}` holds parts {:.1} mm up but the part is {:.1} mm high",
                    grasp.name,
                    height * 1e3,
                    extent.z * 1e3
                ),
            ));
            continue;
        }
        let fits = match (&grasp.kind, &model.tool(grasp.tool).kind) {
            (GraspKind::Pinch { axis }, ToolKind::ParallelGripper { opening_max, .. }) => {
                let width = if *axis == Axis::X { extent.x } else { extent.y };
                let fits = width + 2.0 * grasp.clearance <= opening_max + 1e-12;
                if !fits {
                    fit.unusable.push((
                        g,
                        format!(
                            "`{}` needs {:.1} mm (part {:.1} mm + {:.1} mm clearance each side) but opens {:.1} mm",
                            grasp.name,
                            (width + 2.0 * grasp.clearance) * 1e3,
                            width * 1e3,
                            grasp.clearance * 1e3,
                            opening_max * 1e3
                        ),
                    ));
                }
                fits
            }
            _ => true,
        };
        if fits {
            fit.usable += 1;
            if !grasp.fallback {
                fit.usable_preferred += 1;
            }
        }
    }
    fit
}
