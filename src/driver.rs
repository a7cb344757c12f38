//! The pipeline as one call, shared by the CLI, the language server and the tests.

#![deny(missing_docs)]

use std::path::Path;

use crate::check;
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::model::Model;
use crate::resolve::{self, Program};
use crate::source::{Span, World};
use crate::syntax::ast;

/// The result of checking one file: every loaded source, the model (with the items that
/// checked cleanly) and all diagnostics, sorted.
pub struct Checked {
    /// Every module loaded, with its syntax tree, and the source map the diagnostics
    /// point into.
    pub program: Program,
    /// The checked model; [`select_root`] sets its `root`.
    pub model: Model,
    /// The diagnostics of parsing, resolving and checking, sorted by file and position; the later
    /// stages of this module append theirs.
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    /// Whether any diagnostic so far is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.severity() == crate::diag::Severity::Error)
    }
}

/// What to compile and how far: the caller's choices (the command line's, an editor's)
/// over the file's `plan` block.
#[derive(Clone, Debug, Default)]
pub struct CompileOptions {
    /// The assembly to compile (`--assembly`); `None`: the only one placed in a cell.
    pub assembly: Option<String>,
    /// Overrides the file's sequencer; `Exact` keeps the file's budget if it has one.
    pub sequencer: Option<SequencerChoice>,
    /// Let parts cross step boundaries where the steps make the build impossible,
    /// whatever the file says (`--relax-steps`).
    pub relax_steps: bool,
    /// The last stage to run.
    pub until: Until,
    /// Looked at between stages and inside the sequencer's and motion planner's loops.
    pub cancel: crate::cancel::Cancel,
    /// Subassemblies to form before geometry, as a plan that formed them records them
    /// (`asmc verify` of such a plan).
    pub formed: Vec<FormedSpec>,
}

/// A subassembly formed of parts that hang, by names: the instances `parts` of the
/// assembly `parent` become the assembly `subassembly`, placed at `pose`
/// (`parent_T_subassembly`).
#[derive(Clone, Debug)]
pub struct FormedSpec {
    /// The assembly the parts are taken from.
    pub parent: String,
    /// The new assembly's name.
    pub subassembly: String,
    /// The instances of `parent` it holds, all of one step.
    pub parts: Vec<String>,
    /// Where its frame lies in `parent`'s.
    pub pose: crate::pose::Pose,
}

/// How far [`compile`] goes. Each stage needs the ones before it.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum Until {
    /// Parse, resolve, check and choose the root (`asmc check`, the language server).
    Check,
    /// Geometry and the precedence graph too (`asmc graph`, `asmc verify`).
    Graph,
    /// The sequence, verified (`compile --no-motion`).
    #[default]
    Plan,
    /// The robot's motion for every action, verified (`compile`).
    Motion,
}

/// Which sequencer to use instead of the file's.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum SequencerChoice {
    /// The exact search (with the file's budget, or the default one).
    Exact,
    /// The reference design's greedy ORDERACTIONS.
    Greedy,
}

/// How far [`compile`] has got, for a progress bar.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Progress {
    /// Motion planning starts, for this many actions.
    MotionStarted {
        /// Actions whose motion is to be planned.
        actions: usize,
    },
    /// One more action's motion is planned.
    ActionPlanned,
}

/// Seconds from the start of [`compile`] until each stage ended: checking, loading the
/// robot (as `check` without motion), sequencing with its verification, and all. A stage
/// that did not run (the compile stopped before it) has none, and is left out of the JSON.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Parsing, resolving and checking.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub check: Option<f64>,
    /// Loading the robot, with its allowed-collision matrix.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<f64>,
    /// Geometry, graph, reach, sequencing and the plan's verification (for
    /// [`Until::Graph`], geometry and the graph).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sequence: Option<f64>,
    /// The whole compile, motion included, however far it got.
    pub total: f64,
}

/// Everything [`compile`] produced. Diagnostics are in `checked.diagnostics`, in the
/// order they were found.
pub struct Compiled {
    /// The sources, the model and every diagnostic.
    pub checked: Checked,
    /// The geometry and graph when the compile stopped there ([`Until::Graph`]); later
    /// stages keep them in `planned`. See [`Compiled::analyzed`].
    analyzed: Option<Analyzed>,
    /// The verified build order, if sequencing got that far and succeeded.
    pub planned: Option<Planned>,
    /// How far the build got, where sequencing stopped at a step that no order builds.
    pub stopped: Option<Stopped>,
    /// The verified trajectories, if motion was asked for and succeeded.
    pub motions: Option<crate::motion::Motions>,
    /// When each stage ended.
    pub timings: Timings,
    /// The compile was cancelled: `planned` and `motions` are `None`, and the diagnostics
    /// are those of the stages that finished.
    pub cancelled: bool,
    motion_asked: bool,
}

impl Compiled {
    /// Adds every view the geometry lacks ([`turn_every_way`]), to check or draw a plan
    /// file against.
    pub fn turn_every_way(&mut self, world: &dyn World) {
        if let Some(analyzed) = self.analyzed.as_mut() {
            let _ = turn_every_way(world, &self.checked.model, analyzed);
        }
    }

    /// The geometry and graph, if the compile got that far without errors in them.
    pub fn analyzed(&self) -> Option<&Analyzed> {
        let later = self.planned.as_ref().map(|p| &p.analyzed).or(self.stopped.as_ref().map(|s| &s.analyzed));
        self.analyzed.as_ref().or(later).filter(|_| !self.cancelled)
    }

    /// The plan to write: there is one, motions too if they were asked for, and no error.
    pub fn plan(&self) -> Option<&Planned> {
        let complete = !self.motion_asked || self.motions.is_some();
        self.planned.as_ref().filter(|_| complete && !self.cancelled && !self.checked.has_errors())
    }
}

/// The whole pipeline on one file: check, choose the root, load the robot (with motion),
/// geometry, graph, reach, sequence, verify, then motion and its verification. Each stage
/// runs only on what the previous ones accepted; the diagnostics say where it stopped.
pub fn compile(
    world: &dyn World,
    path: &Path,
    text: String,
    options: &CompileOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Compiled {
    let started = std::time::Instant::now();
    let mut checked = check_text(world, path, text);
    if let Some(missing) = select_root(&mut checked, options.assembly.as_deref()) {
        checked.diagnostics.push(missing);
    }
    if !checked.has_errors() {
        form_again(&mut checked, &options.formed);
    }
    let seconds = || started.elapsed().as_secs_f64();
    let timings = Timings { check: Some(seconds()), ..Timings::default() };
    let cancel = &options.cancel;
    let motion_asked = options.until == Until::Motion;
    let mut out = Compiled {
        checked,
        analyzed: None,
        planned: None,
        stopped: None,
        motions: None,
        timings,
        cancelled: false,
        motion_asked,
    };
    if out.checked.has_errors() || cancel.is_cancelled() || options.until == Until::Check {
        out.cancelled = cancel.is_cancelled();
        out.timings.total = seconds();
        return out;
    }
    if options.until == Until::Graph {
        out.analyzed = analyze(world, &mut out.checked).filter(|_| !out.checked.has_errors());
        out.cancelled = cancel.is_cancelled();
        out.timings.sequence = Some(seconds());
        out.timings.total = seconds();
        return out;
    }
    let checked = &mut out.checked;
    let sequencer = options.sequencer.map(|choice| match (choice, &checked.model.plan.sequencer) {
        (SequencerChoice::Greedy, _) => crate::model::Sequencer::Greedy,
        (SequencerChoice::Exact, exact @ crate::model::Sequencer::Exact { .. }) => exact.clone(),
        (SequencerChoice::Exact, crate::model::Sequencer::Greedy) => crate::model::PlanSettings::default().sequencer,
    });
    let arm = if motion_asked {
        match load_arm(world, checked) {
            Some(arm) => Some(arm),
            None => {
                out.timings.robot = Some(seconds());
                out.timings.total = seconds();
                return out;
            }
        }
    } else {
        None
    };
    out.timings.robot = Some(seconds());
    let how = Sequencing { sequencer, relax_steps: options.relax_steps, arm: arm.as_ref(), cancel: cancel.clone() };
    if !cancel.is_cancelled() {
        match sequence_and_verify(world, &mut out.checked, &how) {
            Ok(planned) => out.planned = Some(planned),
            Err(stopped) => out.stopped = stopped.map(|s| *s),
        }
        out.timings.sequence = Some(seconds());
    }
    if let (Some(arm), Some(planned)) = (&arm, &out.planned)
        && !cancel.is_cancelled()
    {
        let actions = planned.sequence.assemblies.iter().map(|a| a.actions.len()).sum();
        progress(Progress::MotionStarted { actions });
        out.motions = plan_motion(&mut out.checked, planned, arm, cancel, &|| progress(Progress::ActionPlanned));
    }
    if cancel.is_cancelled() {
        out.cancelled = true;
        out.planned = None;
        out.stopped = None;
        out.motions = None;
    }
    out.timings.total = seconds();
    out
}

/// Parses, resolves and checks `path` and everything it imports. `None` when the file
/// itself cannot be read.
pub fn check_file(world: &dyn World, path: &Path) -> Option<Checked> {
    let text = world.read(path).ok()?;
    Some(check_text(world, path, text))
}

/// Like [`check_file`], with the entry file's text given (an editor's unsaved buffer).
pub fn check_text(world: &dyn World, path: &Path, text: String) -> Checked {
    let mut diagnostics = Diagnostics::default();
    let program = resolve::load_text(world, path, text, &mut diagnostics);
    let model = check::check(&program, world, &mut diagnostics);
    Checked { program, model, diagnostics: diagnostics.into_sorted() }
}

/// What `asmc check` reports: the front end's diagnostics and, where the file places one
/// assembly in a cell, those of geometry, graph and sequencing too (overlaps, floating
/// parts, grasps that never fit, steps no order builds), without motion. A file that
/// places none (a library of parts) or several is checked by the front end only.
pub fn check_through_plan(world: &dyn World, path: &Path, text: String, cancel: &crate::cancel::Cancel) -> Checked {
    let mut checked = check_text(world, path, text);
    if checked.has_errors() || select_root(&mut checked, None).is_some() {
        return checked;
    }
    let _ = plan_with(world, &mut checked, &Sequencing { cancel: cancel.clone(), ..Sequencing::default() });
    checked
}

/// Chooses the assembly to compile: the one named, or the only one placed in a cell.
/// Returns the diagnostic to report when there is none to choose.
pub fn select_root(checked: &mut Checked, name: Option<&str>) -> Option<Diagnostic> {
    if let Some(name) = name {
        let found = checked.model.assemblies.iter().position(|a| a.name == name && a.placement.is_some());
        checked.model.root = found.map(|i| crate::model::AssemblyId(i as u32));
    }
    if checked.model.root.is_some() || checked.has_errors() {
        return None;
    }
    let entry = checked.program.module(checked.program.entry);
    let placed: Vec<Span> = entry
        .ast
        .items
        .iter()
        .filter_map(|item| match item {
            ast::Item::Decl(d) if d.kind == ast::DeclKind::Assembly && d.placement.is_some() => {
                d.name.as_ref().map(|n| n.span)
            }
            _ => None,
        })
        .collect();
    let file_start = Span::new(entry.file, 0, 0);
    let diagnostic = match (name, placed.as_slice()) {
        (Some(name), _) => {
            Diagnostic::new(Code::NoRootAssembly, file_start, format!("no assembly `{name}` placed in a cell"))
                .label("in this file")
                .help("name an assembly written `assembly NAME in CELL ...` in this file")
        }
        (None, []) => {
            let unplaced = entry.ast.items.iter().find_map(|item| match item {
                ast::Item::Decl(d) if d.kind == ast::DeclKind::Assembly => d.name.as_ref(),
                _ => None,
            });
            match unplaced {
                Some(name) => Diagnostic::new(
                    Code::NoRootAssembly,
                    name.span,
                    format!("nothing to compile: assembly `{}` is not placed in a cell", name.name),
                )
                .label("not placed in a cell")
                .help(format!("place it: `assembly {} in CELL at (x, y, z) {{ ... }}`", name.name)),
                None => {
                    Diagnostic::new(Code::NoRootAssembly, file_start, "nothing to compile: this file has no assembly")
                        .label("in this file")
                        .help("write `assembly name in cell at (x, y, z) { ... }`")
                }
            }
        }
        (None, [first, rest @ ..]) => {
            let mut d = Diagnostic::new(
                Code::NoRootAssembly,
                *first,
                "several assemblies are placed in cells; which one to compile?",
            )
            .label("this one");
            for other in rest {
                d = d.with_secondary(*other, "and this one");
            }
            d.help("choose one with `--assembly NAME`")
        }
    };
    Some(diagnostic)
}

/// The checked model with its geometry and graph (the stages after `check`).
pub struct Analyzed {
    /// The bodies of the root and its subassemblies, root first, with the grasps each part
    /// can never use.
    pub geometry: crate::geometry::Geometry,
    /// The constraints between parts (support, blocks, grasp, before), per assembly.
    pub graph: crate::graph::Graph,
}

/// Runs geometry and graph on the chosen root; their diagnostics join `checked`'s.
pub fn analyze(world: &dyn World, checked: &mut Checked) -> Option<Analyzed> {
    let mut diagnostics = Diagnostics::default();
    let analyzed = analyze_model(world, &mut checked.model, &mut diagnostics);
    checked.diagnostics.extend(diagnostics.into_sorted());
    analyzed
}

/// [`analyze`] on a model, its diagnostics in `diagnostics`: `None` without a root, or
/// where geometry found errors.
fn analyze_model(world: &dyn World, model: &mut Model, diagnostics: &mut Diagnostics) -> Option<Analyzed> {
    let root = model.root?;
    let geometry = settled_geometry(world, model, root, diagnostics);
    for d in crate::geometry::never_usable(model, &geometry, None) {
        diagnostics.push(d);
    }
    if diagnostics.has_errors() {
        // Overlapping or floating parts: no graph is worth building (a pile of parts at one
        // spot would make every pair an edge).
        return None;
    }
    let graph = crate::graph::build(model, &geometry);
    Some(Analyzed { geometry, graph })
}

/// The geometry of `root`, with the floating groups its assemblies' `floating settle` sets
/// down lowered in the model first (each with W0704), and the geometry built again.
fn settled_geometry(
    world: &dyn World,
    model: &mut Model,
    root: crate::model::AssemblyId,
    diagnostics: &mut Diagnostics,
) -> crate::geometry::Geometry {
    // A part lowered with a group it did not hang from may float on its own after: it is
    // set down in a later round. Each round puts at least one part on the surface.
    const ROUNDS: usize = 4;
    for _ in 0..ROUNDS {
        let mut round = Diagnostics::default();
        let geometry = crate::geometry::build(model, root, world, &mut round);
        if geometry.settle.is_empty() {
            diagnostics.extend(round);
            return geometry;
        }
        for group in &geometry.settle {
            diagnostics.push(crate::geometry::settle(model, group));
        }
    }
    // Whatever still floats is E0702.
    for assembly in &mut model.assemblies {
        assembly.settle_floating = false;
    }
    crate::geometry::build(model, root, world, diagnostics)
}

/// The geometry of the chosen root whatever its diagnostics say (they are dropped): to
/// draw a build that fails, overlapping or floating parts included. `None` without a root.
pub fn geometry_of(world: &dyn World, checked: &Checked) -> Option<crate::geometry::Geometry> {
    let root = checked.model.root?;
    let mut ignored = Diagnostics::default();
    Some(crate::geometry::build(&checked.model, root, world, &mut ignored))
}

/// Adds every view the geometry lacks, with its graph, and says whether it added any: a
/// plan may build in views that only the second pass of [`plan_with`] sets up (a plan
/// file read back, say).
pub fn turn_every_way(world: &dyn World, model: &crate::model::Model, analyzed: &mut Analyzed) -> bool {
    turn_every_way_of(world, model, analyzed, None)
}

/// [`turn_every_way`] for the assemblies `only` names and what they place
/// ([`crate::geometry::turn_every_way_of`]).
fn turn_every_way_of(
    world: &dyn World,
    model: &crate::model::Model,
    analyzed: &mut Analyzed,
    only: Option<&[crate::model::AssemblyId]>,
) -> bool {
    let added = crate::geometry::turn_every_way_of(model, world, &mut analyzed.geometry, only);
    if added {
        crate::graph::add_views(model, &analyzed.geometry, &mut analyzed.graph);
    }
    added
}

/// A sequenced, verified build of the root assembly.
pub struct Planned {
    /// The geometry and graph the sequence was found on.
    pub analyzed: Analyzed,
    /// The build order, each part with its grasp, per assembly; it passed the verifier.
    pub sequence: crate::sequence::Sequence,
}

/// A build that sequencing could not finish (E0801, E0805): `sequence` holds the actions of
/// the steps built before each step that no order builds, and those steps in
/// `sequence.infeasible`. It is not verified: it says how far the build gets, for a
/// drawing.
pub struct Stopped {
    /// The geometry and graph the sequencer ran on.
    pub analyzed: Analyzed,
    /// Each assembly's actions up to the step that stops it, and the steps that do.
    pub sequence: crate::sequence::Sequence,
}

/// How to sequence, over the file's `plan` block.
#[derive(Clone, Default)]
pub struct Sequencing<'a> {
    /// Overrides the file's sequencer.
    pub sequencer: Option<crate::model::Sequencer>,
    /// Let parts cross step boundaries, whatever the file says (`--relax-steps`).
    pub relax_steps: bool,
    /// Leave out the grasps this robot cannot use where each part goes (the reach stage).
    pub arm: Option<&'a crate::motion::Arm>,
    /// Stops the sequencer; a cancelled run plans nothing.
    pub cancel: crate::cancel::Cancel,
}

/// Geometry, graph, sequence and verification with the file's settings and no robot.
/// Infeasible steps and (never expected) verification failures become diagnostics; `None`
/// when there is nothing valid to write.
pub fn plan(world: &dyn World, checked: &mut Checked, sequencer: Option<crate::model::Sequencer>) -> Option<Planned> {
    plan_with(world, checked, &Sequencing { sequencer, ..Sequencing::default() })
}

/// [`plan`], where the grasps `arm` cannot reach collision-free are not used.
pub fn plan_for_arm(world: &dyn World, checked: &mut Checked, arm: &crate::motion::Arm) -> Option<Planned> {
    plan_with(world, checked, &Sequencing { arm: Some(arm), ..Sequencing::default() })
}

/// [`plan`] as `how` says.
pub fn plan_with(world: &dyn World, checked: &mut Checked, how: &Sequencing) -> Option<Planned> {
    sequence_and_verify(world, checked, how).ok()
}

/// [`plan_with`], and where it plans nothing because some step cannot be built, how far
/// the build got.
fn sequence_and_verify(
    world: &dyn World,
    checked: &mut Checked,
    how: &Sequencing,
) -> Result<Planned, Option<Box<Stopped>>> {
    let relax = how.relax_steps || checked.model.plan.relax_steps;
    let cancel = &how.cancel;
    let mut analyzed = analyze(world, checked).ok_or(None)?;
    if cancel.is_cancelled() {
        return Err(None);
    }
    let reach = reach_for(how, &checked.model, &analyzed.geometry);
    let warnings = crate::geometry::never_usable(&checked.model, &analyzed.geometry, Some(&reach));
    checked.diagnostics.extend(warnings);
    if checked.has_errors() {
        return Err(None);
    }
    let which = how.sequencer.clone().unwrap_or_else(|| checked.model.plan.sequencer.clone());
    let mut failed_turns = crate::sequence::FailedTurns::default();
    let (mut sequence, mut reach) =
        sequence_every_view(world, &checked.model, &mut analyzed, reach, how, &which, relax, &failed_turns, None);
    if !sequence.infeasible.is_empty() && checked.model.assemblies.iter().any(|a| a.group_hanging) {
        let original = Grouped {
            model: std::mem::take(&mut checked.model),
            analyzed,
            sequence,
            reach,
            failed_turns,
            notes: Vec::new(),
        };
        let kept = group_in_the_hand(world, original, how, &which, relax);
        checked.model = kept.model;
        checked.diagnostics.extend(kept.notes);
        (analyzed, sequence, reach, failed_turns) = (kept.analyzed, kept.sequence, kept.reach, kept.failed_turns);
    }
    let model = &checked.model;
    if cancel.is_cancelled() {
        return Err(None);
    }
    if !sequence.infeasible.is_empty() && !relax {
        // Would crossing step boundaries help? Say so (with the crossings) only if it does.
        // An assembly built as the steps say is built the same way relaxed: only the others
        // are tried again.
        let failed: Vec<_> = sequence.infeasible.iter().map(|i| i.assembly).collect();
        let relaxed = crate::sequence::sequence(
            model,
            &analyzed.geometry,
            &analyzed.graph,
            &reach,
            &crate::sequence::Options {
                sequencer: &which,
                relax_steps: true,
                cancel,
                only: Some(&failed),
                failed_turns: Some(&failed_turns),
            },
        );
        // Per assembly: one that builds relaxed has its crossings, even where another
        // does not.
        let crossings: Vec<crate::sequence::Crossing> = relaxed
            .assemblies
            .iter()
            .filter(|a| !relaxed.infeasible.iter().any(|i| i.assembly == a.assembly))
            .flat_map(|a| {
                let order: Vec<usize> = a.actions.iter().map(|x| x.instance).collect();
                crate::sequence::crossings(model, a.assembly, &order)
            })
            .collect();
        for inf in &mut sequence.infeasible {
            let here: Vec<_> = crossings.iter().filter(|c| c.assembly == inf.assembly).cloned().collect();
            inf.relaxing = Some(here);
        }
    }
    let mut diagnostics: Vec<Diagnostic> = sequence.infeasible.iter().map(|inf| inf.to_diagnostic(model)).collect();
    if diagnostics.is_empty() {
        let input = crate::verify::PlanInput::of_sequence(model, &sequence, relax);
        diagnostics.extend(crate::verify::verify(model, &analyzed.geometry, &input));
    }
    let failed = !diagnostics.is_empty();
    checked.diagnostics.extend(diagnostics);
    if !failed {
        Ok(Planned { analyzed, sequence })
    } else if !sequence.infeasible.is_empty() {
        Err(Some(Box::new(Stopped { analyzed, sequence })))
    } else {
        Err(None)
    }
}

/// A model with the subassemblies formed so far, sequenced, and the W0806 that say so.
struct Grouped {
    model: Model,
    analyzed: Analyzed,
    sequence: crate::sequence::Sequence,
    reach: crate::geometry::Reach,
    failed_turns: crate::sequence::FailedTurns,
    notes: Vec<Diagnostic>,
}

impl Grouped {
    /// This build with `groups` (of this model) formed, analysed and sequenced again;
    /// `None` where geometry finds errors in it.
    fn with_groups(
        &self,
        world: &dyn World,
        groups: &[crate::sequence::HandGroup],
        how: &Sequencing,
        which: &crate::model::Sequencer,
        relax: bool,
    ) -> Option<Grouped> {
        let mut model = self.model.clone();
        let mut notes = self.notes.clone();
        for group in groups {
            let parent = self.model.assembly(group.assembly);
            let members: Vec<String> = group.members.iter().map(|&i| parent.instances[i].name.clone()).collect();
            let name = fresh_assembly_name(&model, &parent.name);
            notes.push(group.to_diagnostic(&self.model, &name));
            // Its frame on its lowest underside, so that it stands on its own fixture.
            let upright = self.analyzed.geometry.get(group.assembly)?;
            let bottom = group.members.iter().map(|&i| upright.parts[i].bounds.min.z).fold(f64::INFINITY, f64::min);
            let pose = crate::pose::Pose::translation(0.0, 0.0, bottom);
            // Forming one group renumbers its assembly's instances: the next finds its
            // members by name.
            form_named(&mut model, group.assembly, &members, name, pose).ok()?;
        }
        let mut ignored = Diagnostics::default();
        let mut analyzed = analyze_model(world, &mut model, &mut ignored)?;
        if ignored.has_errors() {
            return None;
        }
        let failed_turns = crate::sequence::FailedTurns::default();
        let reach = reach_for(how, &model, &analyzed.geometry);
        // The assemblies the groups change, sequenced alone first: unless fewer of their
        // steps fail, the trial is over without sequencing the rest.
        let mut changed: Vec<crate::model::AssemblyId> = groups.iter().map(|g| g.assembly).collect();
        changed
            .extend((self.model.assemblies.len()..model.assemblies.len()).map(|a| crate::model::AssemblyId(a as u32)));
        // On a quarter of the budget: a trial is a guess. (The views the first run adds, if
        // it turns every way, stay for the second.)
        let quick = match which {
            crate::model::Sequencer::Exact { time_budget, node_budget } => {
                crate::model::Sequencer::Exact { time_budget: time_budget / 4.0, node_budget: node_budget / 4 }
            }
            greedy => greedy.clone(),
        };
        let (first, reach) =
            sequence_every_view(world, &model, &mut analyzed, reach, how, &quick, relax, &failed_turns, Some(&changed));
        let failed_before = self.sequence.infeasible.iter().filter(|i| changed.contains(&i.assembly)).count();
        if first.infeasible.len() >= failed_before {
            return None;
        }
        let (sequence, reach) =
            sequence_every_view(world, &model, &mut analyzed, reach, how, which, relax, &failed_turns, None);
        Some(Grouped { model, analyzed, sequence, reach, failed_turns, notes })
    }
}

/// Joins parts in the hand first where steps of `original` fail: the groups of parts that
/// hang, else of a proved step's conflicting set ([`crate::sequence::hanging_groups`],
/// [`crate::sequence::conflict_groups`]). A trial is kept where fewer steps fail, and
/// then grouping goes on from it; at most [`GROUPING_TRIALS`] trials, each a geometry of
/// the whole model and a sequence of the assemblies it changes (of all of them, where
/// fewer of those fail).
fn group_in_the_hand(
    world: &dyn World,
    original: Grouped,
    how: &Sequencing,
    which: &crate::model::Sequencer,
    relax: bool,
) -> Grouped {
    type Source =
        fn(&Model, &crate::geometry::Geometry, &[crate::sequence::Infeasible]) -> Vec<crate::sequence::HandGroup>;
    const SOURCES: [Source; 2] = [crate::sequence::hanging_groups, crate::sequence::conflict_groups];
    let mut best = original;
    let mut trials = 0;
    'rounds: while !best.sequence.infeasible.is_empty() && !how.cancel.is_cancelled() {
        for source in SOURCES {
            let groups = source(&best.model, &best.analyzed.geometry, &best.sequence.infeasible);
            if groups.is_empty() {
                continue;
            }
            if trials == GROUPING_TRIALS {
                break 'rounds;
            }
            trials += 1;
            let Some(trial) = best.with_groups(world, &groups, how, which, relax) else { continue };
            if !how.cancel.is_cancelled() && trial.sequence.infeasible.len() < best.sequence.infeasible.len() {
                best = trial;
                continue 'rounds;
            }
        }
        break;
    }
    best
}

/// The most builds [`group_in_the_hand`] tries.
const GROUPING_TRIALS: usize = 3;

/// The grasps `how`'s arm cannot use where each part goes (none without an arm).
fn reach_for(how: &Sequencing, model: &Model, geometry: &crate::geometry::Geometry) -> crate::geometry::Reach {
    match how.arm {
        Some(arm) => crate::motion::reach(arm, model, geometry),
        None => crate::geometry::Reach::default(),
    }
}

/// Sequences `model` on the views the joints call for, and where they build no order,
/// on every view (a build that succeeds on the first views is kept as it is); returns the
/// sequence with the reach it was found with.
#[allow(clippy::too_many_arguments)]
fn sequence_every_view(
    world: &dyn World,
    model: &Model,
    analyzed: &mut Analyzed,
    reach: crate::geometry::Reach,
    how: &Sequencing,
    which: &crate::model::Sequencer,
    relax: bool,
    failed_turns: &crate::sequence::FailedTurns,
    only: Option<&[crate::model::AssemblyId]>,
) -> (crate::sequence::Sequence, crate::geometry::Reach) {
    let sequence_on = |analyzed: &Analyzed, reach: &crate::geometry::Reach| {
        failed_turns.borrow_mut().clear();
        let options = crate::sequence::Options {
            sequencer: which,
            relax_steps: relax,
            cancel: &how.cancel,
            only,
            failed_turns: Some(failed_turns),
        };
        crate::sequence::sequence(model, &analyzed.geometry, &analyzed.graph, reach, &options)
    };
    let sequence = sequence_on(analyzed, &reach);
    let failed: Vec<crate::model::AssemblyId> = sequence.infeasible.iter().map(|i| i.assembly).collect();
    if !sequence.infeasible.is_empty()
        && !how.cancel.is_cancelled()
        && turn_every_way_of(world, model, analyzed, Some(&failed))
    {
        let reach = reach_for(how, model, &analyzed.geometry);
        return (sequence_on(analyzed, &reach), reach);
    }
    (sequence, reach)
}

/// Forms the subassemblies `formed` names in the checked model, in order; each that cannot
/// be formed (a name the model lacks) is an E0802 at the root assembly.
fn form_again(checked: &mut Checked, formed: &[FormedSpec]) {
    for spec in formed {
        let model = &mut checked.model;
        let parent = model.assemblies.iter().position(|a| a.name == spec.parent);
        let result = match parent {
            Some(p) => {
                form_named(model, crate::model::AssemblyId(p as u32), &spec.parts, spec.subassembly.clone(), spec.pose)
                    .map(|_| ())
            }
            None => Err(format!("there is no assembly `{}`", spec.parent)),
        };
        if let Err(why) = result {
            let file_start = Span::new(checked.program.module(checked.program.entry).file, 0, 0);
            let span = model.root.map_or(file_start, |r| model.assembly(r).span);
            checked.diagnostics.push(
                Diagnostic::new(
                    Code::PlanInvalid,
                    span,
                    format!(
                        "the plan forms the subassembly `{}` of `{}`, which this file cannot: {why}",
                        spec.subassembly, spec.parent
                    ),
                )
                .label("the assembly the plan is for")
                .help("the plan does not match this file: compile the file again, or give the plan it was made from"),
            );
        }
    }
}

/// [`Model::form_subassembly`] of the instances named `members` of `parent`, which must
/// all be in one step; what is wrong, in words, otherwise.
fn form_named(
    model: &mut Model,
    parent: crate::model::AssemblyId,
    members: &[String],
    name: String,
    pose: crate::pose::Pose,
) -> Result<crate::model::AssemblyId, String> {
    let assembly = model.assembly(parent);
    let mut indices = Vec::with_capacity(members.len());
    for member in members {
        match assembly.instances.iter().position(|i| &i.name == member) {
            Some(i) => indices.push(i),
            None => return Err(format!("`{}` places no `{member}`", assembly.name)),
        }
    }
    indices.sort_unstable();
    indices.dedup();
    if indices.len() < 2 || indices.len() != members.len() {
        return Err(format!("a subassembly formed of `{}` needs two different instances or more", assembly.name));
    }
    let step = assembly.instances[indices[0]].step;
    if indices.iter().any(|&i| assembly.instances[i].step != step) {
        return Err(format!("the parts of a subassembly formed of `{}` must all be of one step", assembly.name));
    }
    if model.assemblies.iter().any(|a| a.name == name) {
        return Err(format!("an assembly is named `{name}` already"));
    }
    Ok(model.form_subassembly(parent, &indices, name, pose))
}

/// `{parent}_group_{n}` with the smallest `n` from 1 that no assembly of `model` is named.
fn fresh_assembly_name(model: &Model, parent: &str) -> String {
    (1..)
        .map(|n| format!("{parent}_group_{n}"))
        .find(|name| model.assemblies.iter().all(|a| &a.name != name))
        .expect("some number is free")
}

/// Motion for every action of a verified plan, itself verified: `None` (with the
/// diagnostics added to `checked`) when the robot cannot be loaded, a part cannot be
/// reached, a motion is not found in time, or (never expected) verification fails.
pub fn plan_motion(
    checked: &mut Checked,
    planned: &Planned,
    arm: &crate::motion::Arm,
    cancel: &crate::cancel::Cancel,
    progress: &(dyn Fn() + Sync),
) -> Option<crate::motion::Motions> {
    let model = &checked.model;
    let geometry = &planned.analyzed.geometry;
    let step = crate::motion::verification_step(&arm.robot, &model.plan.motion);
    let screen = |task: &crate::motion::Task, motion: &crate::motion::ActionMotion| {
        crate::verify::motion::collision(arm, task, motion, step)
    };
    let motions = match crate::motion::plan(model, geometry, &planned.sequence, arm, cancel, progress, &screen) {
        Ok(m) => m,
        Err(_) if cancel.is_cancelled() => return None,
        Err(diagnostics) => {
            checked.diagnostics.extend(diagnostics);
            return None;
        }
    };
    let tasks = crate::motion::tasks(model, geometry, &planned.sequence, arm);
    // Each trajectory passed the verifier's collision check as it was planned.
    let problems = crate::verify::motion::verify_screened(arm, &tasks, &motions, step);
    if !problems.is_empty() {
        checked.diagnostics.extend(problems);
        return None;
    }
    Some(motions)
}

/// The robot of the root's cell, for motion planning; `None` (diagnostics added) when it
/// cannot be loaded.
pub fn load_arm(world: &dyn World, checked: &mut Checked) -> Option<crate::motion::Arm> {
    checked.model.root?;
    match crate::motion::Arm::load(world, &checked.model) {
        Ok(arm) => Some(arm),
        Err(diagnostics) => {
            checked.diagnostics.extend(diagnostics);
            None
        }
    }
}
