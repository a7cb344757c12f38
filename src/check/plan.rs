//! Lowering of the `plan` block: the objective, `relax_steps`, the sequencer with its
//! budgets, and the motion planner's settings.

use super::Checker;
use super::eval::{Env, describe};
use crate::diag::{Code, Diagnostic, closest};
use crate::model::*;
use crate::resolve::ModuleId;
use crate::syntax::ast::{self, ExprKind};
use crate::units::Dim;

impl Checker<'_> {
    pub fn plan(&mut self, module: ModuleId, decl: &ast::Decl) -> Option<PlanSettings> {
        const PROPS: &[&str] = &["sequencer", "objective", "relax_steps", "motion"];
        let env = Env::module(module);
        let props = self.props(decl.body.as_ref(), PROPS, "the plan");
        let mut settings = PlanSettings::default();
        let mut ok = true;
        if let Some(p) = props.one(self, "sequencer") {
            match self.single(&p, "a sequencer").and_then(|e| self.sequencer(env, e)) {
                Some(s) => settings.sequencer = s,
                None => ok = false,
            }
        }
        if let Some(p) = props.one(self, "objective") {
            self.no_extras(&p, false);
            let mut objective = Vec::new();
            let mut travel_at: Option<&ast::Expr> = None;
            for value in p.values {
                match self.symbol(value, &["turnovers", "fallbacks", "cost", "travel"], "objective") {
                    Some("turnovers") => objective.push(Objective::Turnovers),
                    Some("fallbacks") => objective.push(Objective::Fallbacks),
                    Some("cost") => objective.push(Objective::Cost),
                    Some(_) => {
                        objective.push(Objective::Travel);
                        travel_at = Some(value);
                    }
                    None => ok = false,
                }
            }
            // Travel is improved only among orders that are equally good on grasps, so
            // ranking it higher would promise a trade the sequencer never makes.
            if let Some(at) = travel_at
                && objective.last() != Some(&Objective::Travel)
            {
                self.report(
                    Diagnostic::new(Code::OutOfRange, at.span, "`travel` must be the last criterion of the objective")
                        .label("ranked above a grasp criterion")
                        .help("list `travel` after `fallbacks` and `cost`: asmc shortens tool travel only among orders with equally good grasps"),
                );
                ok = false;
            }
            settings.objective = objective;
        }
        if let Some(p) = props.one(self, "relax_steps") {
            let value = if p.values.is_empty() {
                self.no_extras(&p, false);
                Some(true)
            } else {
                self.single(&p, "`true` or `false`").and_then(|e| self.boolean(e, "relax_steps"))
            };
            match value {
                Some(v) => settings.relax_steps = v,
                None => ok = false,
            }
        }
        if let Some(p) = props.one(self, "motion") {
            match self.single(&p, "`rrt_connect(...)`").and_then(|e| self.motion(env, e)) {
                Some(m) => settings.motion = m,
                None => ok = false,
            }
        }
        ok.then_some(settings)
    }

    /// A whole number ≥ 0 (E0405 otherwise); `example` shows one in the help.
    fn whole(&mut self, env: Env, e: &ast::Expr, what: &str, example: &str) -> Option<u64> {
        let v = self.non_negative(env, e, Dim::COUNT, what)?;
        if v.fract() == 0.0 && v < u64::MAX as f64 {
            return Some(v as u64);
        }
        self.report(
            Diagnostic::new(Code::OutOfRange, e.span, format!("{what} must be a whole number"))
                .label("not whole")
                .help(format!("e.g. `{example}`")),
        );
        None
    }

    fn sequencer(&mut self, env: Env, expr: &ast::Expr) -> Option<Sequencer> {
        let (name, call) = match &expr.kind {
            ExprKind::Path(p) => (p.to_text(), None),
            ExprKind::Call(c) => (c.callee.to_text(), Some(c)),
            _ => return self.type_error(expr, "`exact`, `exact(...)` or `greedy`", describe(expr)),
        };
        match name.as_str() {
            "greedy" => {
                if let Some(call) = call
                    && !call.args.is_empty()
                {
                    self.report(
                        Diagnostic::new(Code::BadArguments, call.span, "`greedy` takes no arguments")
                            .label("unexpected arguments")
                            .help("write `sequencer greedy`"),
                    );
                    return None;
                }
                Some(Sequencer::Greedy)
            }
            "exact" => {
                let (mut time_budget, mut node_budget) = match PlanSettings::default().sequencer {
                    Sequencer::Exact { time_budget, node_budget } => (time_budget, node_budget),
                    Sequencer::Greedy => (10.0, 1_000_000),
                };
                if let Some(call) = call {
                    let slots = self.bind_args(call, &["budget", "nodes"], &[])?;
                    if let Some(b) = slots[0] {
                        let budget = self.positive(env, b, Dim::TIME, "the time budget")?;
                        time_budget = self.within(
                            budget,
                            b.span,
                            (0.0, MAX_TIME_BUDGET),
                            ("s", 1.0),
                            "the time budget",
                            "the budget is counted in search nodes, a million per second; give `nodes: N` for more",
                        )?;
                    }
                    if let Some(n) = slots[1] {
                        let v = self.positive(env, n, Dim::COUNT, "the node budget")?;
                        if v.fract() != 0.0 {
                            self.report(
                                Diagnostic::new(Code::OutOfRange, n.span, "the node budget must be a whole number")
                                    .label("not whole")
                                    .help("e.g. `nodes: 100_000`"),
                            );
                            return None;
                        }
                        node_budget = v as u64;
                    }
                    // One bound given alone is the search's bound: the other, left at its
                    // default, would cut it short (`budget: 120 s` stopped at the default
                    // million nodes).
                    match (slots[0].is_some(), slots[1].is_some()) {
                        (true, false) => node_budget = (time_budget * NODES_PER_SECOND).min(u64::MAX as f64) as u64,
                        (false, true) => time_budget = (node_budget as f64 / NODES_PER_SECOND).min(MAX_TIME_BUDGET),
                        _ => {}
                    }
                }
                Some(Sequencer::Exact { time_budget, node_budget })
            }
            other => {
                let path_span = call.map_or(expr.span, |c| c.callee.span);
                let help = match closest(other, ["exact", "greedy"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "sequencers are `exact` and `greedy`".to_string(),
                };
                self.report(
                    Diagnostic::new(Code::UnknownKind, path_span, format!("unknown sequencer `{other}`"))
                        .label("not a sequencer")
                        .help(help),
                );
                None
            }
        }
    }

    fn motion(&mut self, env: Env, expr: &ast::Expr) -> Option<MotionSettings> {
        let ExprKind::Call(call) = &expr.kind else {
            return self.type_error(
                expr,
                "`rrt_connect(range: ..., resolution: ..., iterations: ..., timeout: ..., seed: ...)`",
                describe(expr),
            );
        };
        if call.callee.to_text() != "rrt_connect" {
            self.report(
                Diagnostic::new(
                    Code::UnknownKind,
                    call.callee.span,
                    format!("unknown motion planner `{}`", call.callee.to_text()),
                )
                .label("not a motion planner")
                .help("the motion planner is `rrt_connect(...)`"),
            );
            return None;
        }
        let slots = self.bind_args(call, &["range", "resolution", "timeout", "seed", "total", "iterations"], &[])?;
        let mut settings = PlanSettings::default().motion;
        let mut ok = true;
        if let Some(e) = slots[0] {
            settings.range = self.positive(env, e, Dim::ANGLE, "the range");
            ok &= settings.range.is_some();
        }
        if let Some(e) = slots[1] {
            settings.resolution = self.positive(env, e, Dim::ANGLE, "the resolution").and_then(|r| {
                self.within(
                    r,
                    e.span,
                    (MIN_RESOLUTION, MAX_RESOLUTION),
                    ("rad", 1.0),
                    "the resolution",
                    "the resolution is 0.001 rad .. 0.1 rad: finer takes very long to plan and check, \
                     coarser lets the arm move centimetres between collision checks",
                )
            });
            ok &= settings.resolution.is_some();
        }
        if let Some(e) = slots[2] {
            let help = "the timeout is for each action's free-space moves, at most an hour";
            settings.timeout = self.seconds(env, e, "the timeout", MAX_TIMEOUT, help).unwrap_or_else(|| {
                ok = false;
                0.0
            });
        }
        if let Some(e) = slots[3] {
            match self.whole(env, e, "the seed", "seed: 7") {
                Some(v) => settings.seed = v,
                None => ok = false,
            }
        }
        if let Some(e) = slots[4] {
            let help = "the total time is for the whole motion stage, at most a day";
            settings.total = self.seconds(env, e, "the total time", MAX_TOTAL, help).unwrap_or_else(|| {
                ok = false;
                0.0
            });
        }
        if let Some(e) = slots[5] {
            let help = "the iterations are for each free-space move, from 1 to 100,000,000";
            let bounds = (1.0, MAX_ITERATIONS as f64);
            match self.whole(env, e, "the iterations", "iterations: 20000") {
                Some(v) if self.within(v as f64, e.span, bounds, ("", 1.0), "the iterations", help).is_some() => {
                    settings.iterations = v
                }
                _ => ok = false,
            }
        }
        ok.then_some(settings)
    }

    /// A time > 0 and at most `max` seconds (E0405 beyond).
    fn seconds(&mut self, env: Env, e: &ast::Expr, what: &str, max: f64, help: &str) -> Option<f64> {
        let t = self.positive(env, e, Dim::TIME, what)?;
        self.within(t, e.span, (0.0, max), ("s", 1.0), what, help)
    }
}
