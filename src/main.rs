//! The `asmc` command line: a thin layer over the library.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use asmc::diag::{self, Code, Diagnostic, Severity};
use asmc::driver::{self, Checked, Until};
use asmc::emit::{ldraw_doc, model_json, plan_doc};
use asmc::format;
use asmc::source::{Configured, FsWorld, LdrawBody, SourceMap, World};

/// Like `eprintln!`, but a closed standard error is not a panic: there is nobody left
/// to tell.
macro_rules! err_line {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

macro_rules! err_text {
    ($($arg:tt)*) => {{
        let _ = write!(std::io::stderr(), $($arg)*);
    }};
}

/// Writes to standard output. When the reader has gone (`asmc compile | head`), the
/// process ends quietly with success, as Unix tools do; another failure is reported.
fn to_stdout(text: &str) {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if let Err(error) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if error.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        err_line!("error[{}]: cannot write to standard output: {error}", Code::Io.as_str());
        std::process::exit(EXIT_USAGE as i32);
    }
}

/// Exit codes: 0 no errors, 1 errors in the input, 2 usage or I/O error.
const EXIT_INPUT: u8 = 1;
const EXIT_USAGE: u8 = 2;

#[derive(Parser)]
#[command(name = "asmc", version, about = "Compiler for the .asm assembly-planning language")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The LDraw parts library (the folder holding `parts/` and `p/`) for LDraw models;
    /// default: the LDRAWDIR environment variable.
    #[arg(long, global = true, value_name = "DIR")]
    ldraw_library: Option<PathBuf>,
    /// The LDCad shadow library (the folder holding its `parts/` and `p/`), where the
    /// connectors of LDraw parts are read from; default: the LDRAW_SHADOW environment
    /// variable.
    #[arg(long, global = true, value_name = "DIR")]
    ldraw_shadow: Option<PathBuf>,
    /// The collision body of LDraw library parts: a few boxes that follow the part's
    /// notches, arms and arches (solid), its bounding box, or its convex hull.
    #[arg(long, global = true, value_enum, default_value = "solid")]
    ldraw_shape: LdrawShape,
    /// Where `package://NAME/...` URIs of URDF files are looked up first (then
    /// ROS_PACKAGE_PATH, then the URDF's ancestor folders); may be given several times.
    #[arg(long, global = true, value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Neither read nor write the cache of slow results (robots' allowed-collision
    /// matrices), kept in ASMC_CACHE_DIR, else XDG_CACHE_HOME/asmc or ~/.cache/asmc.
    #[arg(long, global = true)]
    no_cache: bool,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum LdrawShape {
    Solid,
    Box,
    Hull,
}

static WORLD: std::sync::OnceLock<Box<dyn World + Send + Sync>> = std::sync::OnceLock::new();

/// The file system, with the LDraw library the command line gave.
fn world() -> &'static (dyn World + Send + Sync) {
    WORLD.get_or_init(|| Box::new(FsWorld)).as_ref()
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum MessageFormat {
    Human,
    Json,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum GraphFormat {
    Json,
    /// Graphviz; render with `dot -Tsvg`.
    Dot,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum Emit {
    /// The verified build plan as JSON.
    Plan,
    /// The instructions' statements in build order, each with its grasp index.
    PlanText,
    /// The checked, resolved model as JSON.
    Model,
    /// The verified plan as LDraw building instructions (an MPD file): one step per action
    /// in the robot's order, each subassembly a submodel of its own placed where it joins,
    /// each turnover a `0 ROTSTEP`; a part of an LDraw model keeps its own line.
    Ldraw,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum SequencerArg {
    Exact,
    Greedy,
}

#[derive(Subcommand)]
enum Command {
    /// Parse, resolve and check files, then (for a file that places one assembly in a
    /// cell) its geometry and build order, without motion; report every problem found.
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Only parse, resolve and check: no geometry or sequencing.
        #[arg(long)]
        front_end: bool,
        #[arg(long, value_enum, default_value = "human")]
        message_format: MessageFormat,
    },
    /// Format files canonically (comments are kept). With --check, only report files
    /// that are not formatted.
    Fmt {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[arg(long)]
        check: bool,
    },
    /// Compile an assembly.
    Compile {
        file: PathBuf,
        /// Where to write the output (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "plan")]
        emit: Emit,
        /// Which assembly to compile when the file places several in cells.
        #[arg(long)]
        assembly: Option<String>,
        /// Override the file's sequencer.
        #[arg(long, value_enum)]
        sequencer: Option<SequencerArg>,
        /// Let parts move across step boundaries where the steps make the build
        /// impossible (also `relax_steps` in the file's `plan`); the plan lists every crossing.
        #[arg(long)]
        relax_steps: bool,
        /// Stop after sequencing: no trajectories.
        #[arg(long)]
        no_motion: bool,
        /// Write stage timings (seconds) as JSON here, also when the compile fails (the
        /// stages that ran); they never go into the plan.
        #[arg(long)]
        timings: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "human")]
        message_format: MessageFormat,
    },
    /// Check a plan file against the assembly it claims to build.
    Verify {
        file: PathBuf,
        plan: PathBuf,
        #[arg(long)]
        assembly: Option<String>,
        #[arg(long, value_enum, default_value = "human")]
        message_format: MessageFormat,
    },
    /// Build the precedence/collision graph of the assembly placed in a cell.
    Graph {
        file: PathBuf,
        #[arg(long, value_enum, default_value = "json")]
        format: GraphFormat,
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long)]
        assembly: Option<String>,
        #[arg(long, value_enum, default_value = "human")]
        message_format: MessageFormat,
    },
    /// Draw the build as SVG: a panel per action of the plan, numbered as its actions.
    ///
    /// Each panel shows the assembly as it sits on its fixture for that action (turned
    /// over after a turnover), in its own frame: from above (top: x to the right, y up)
    /// and, below that, from the front (front: x to the right, z up, heights in mm at the
    /// left), the two views sharing x. Every build panel is drawn to one scale, given by
    /// the bar at its foot, and parts are drawn as their bounding boxes: the parts placed
    /// before the action grey, the part it places blue (red where its grasp is a
    /// fallback), the grasp's contacts on it as a line between the fingers or the point a
    /// press pushes on, the cell's table and fixtures near the assembly tan. A turnover
    /// has a panel of its own. The titles name the assembly (a subassembly with where it
    /// goes: `turret for west`), the step, the part, its type and the grasp. A panel
    /// before them shows the cell from above at its own scale: the table, fixtures, robot,
    /// feeder, turnover station, the assembly and where subassemblies are built.
    ///
    /// Where a step cannot be built (E0801, E0805), the drawing goes as far as the build
    /// does: the steps before it, then a panel of that step with the parts that cannot go
    /// in dashed red and numbered, those still to place dotted, and beside them what stops
    /// each. The diagnostics are printed and the exit code is 1, but the drawing is written.
    Render {
        file: PathBuf,
        /// Draw this plan file instead of compiling one.
        #[arg(long)]
        plan: Option<PathBuf>,
        /// Where to write the SVG (default: standard output). SVG is the only format;
        /// for a PNG, convert it (`rsvg-convert -o build.png build.svg`).
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long)]
        assembly: Option<String>,
    },
    /// Write the build as one self-contained HTML page that opens offline in any browser:
    /// the cell, the robot moving along its trajectories, the tool opening and closing, every
    /// part in its shape and colour, with a timeline (play, step, scrub) and a panel for the
    /// current action. A compile that fails writes the page too, showing where it stops.
    View {
        file: PathBuf,
        /// Show this plan file instead of compiling one.
        #[arg(long)]
        plan: Option<PathBuf>,
        /// Where to write the page, `NAME.html` (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long)]
        assembly: Option<String>,
        /// Plan no trajectories: the page shows the order without the robot moving.
        #[arg(long)]
        no_motion: bool,
        /// As `asmc compile --relax-steps`.
        #[arg(long)]
        relax_steps: bool,
    },
    /// Translate an LDraw model (.ldr, .mpd) into a formatted .asm file: one assembly per
    /// model file, with its steps, placed in the standard workbench cell.
    Import {
        file: PathBuf,
        /// Where to write the .asm file (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Write the .asm file even where the LDraw file has errors (nothing is written
        /// otherwise): it lacks what the lines with errors stand for, and its first comment
        /// lists them. The exit code is 1 all the same.
        #[arg(long)]
        partial: bool,
    },
    /// Serve the Language Server Protocol over stdin and stdout: diagnostics while typing
    /// (geometry and sequencing in the background, motion on save), hover, go to
    /// definition, completion, outline, formatting and quick fixes.
    Lsp,
    /// Explain a diagnostic code, e.g. `asmc explain E0301`.
    Explain { code: String },
    /// Benchmark the motion planner on MoveIt planning problems (MotionBenchMaker's
    /// `sceneNNNN.yaml` + `requestNNNN.yaml` pairs): per scene family, how many it solves and
    /// how fast. Every path is re-checked every 0.01 rad.
    BenchMotion {
        /// The robot (a spherized robot for the standard benchmark).
        robot: PathBuf,
        /// Folders of problems, `.tar.bz2` archives of them, or scene files.
        #[arg(required = true)]
        problems: Vec<PathBuf>,
        /// The robot's SRDF: its `disable_collisions` pairs are never checked.
        #[arg(long)]
        srdf: Option<PathBuf>,
        /// Milliseconds each problem may take.
        #[arg(long, default_value_t = 1000)]
        timeout_ms: u64,
        /// The most RRT iterations each problem may take (default: no bound but the time).
        #[arg(long)]
        iterations: Option<u64>,
        /// The longest RRT extension, as a fraction of the joint space's extent.
        #[arg(long, default_value_t = 0.2)]
        range: f64,
        /// Edges are checked every this fraction of the extent while planning.
        #[arg(long, default_value_t = 0.01)]
        resolution: f64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Only the first N problems of each family.
        #[arg(long)]
        limit: Option<usize>,
        /// Write every problem's outcome as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Only write the problems, as plain text for the peer planner of
        /// `benches/peers/` (a robot of spheres), here; plan nothing.
        #[arg(long)]
        export_peer: Option<PathBuf>,
    },
}

/// A write past the file-size limit (`ulimit -f`) fails with an error instead of
/// killing the process, so the half-written file beside the output is removed and the
/// output itself keeps its old contents. A handler that only sets a flag replaces the
/// signal's default action, which is to end the process.
#[cfg(unix)]
fn survive_file_size_limit() {
    let hit = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let _ = signal_hook::flag::register(signal_hook::consts::SIGXFSZ, hit);
}

fn main() -> ExitCode {
    #[cfg(unix)]
    survive_file_size_limit();
    let cli = Cli::parse();
    let body = match cli.ldraw_shape {
        LdrawShape::Solid => LdrawBody::Solid,
        LdrawShape::Box => LdrawBody::Box,
        LdrawShape::Hull => LdrawBody::Hull,
    };
    if cli.ldraw_library.is_some()
        || cli.ldraw_shadow.is_some()
        || body != LdrawBody::default()
        || !cli.package_path.is_empty()
        || cli.no_cache
    {
        let configured = Configured {
            inner: FsWorld,
            library: cli.ldraw_library,
            shadow: cli.ldraw_shadow,
            body,
            package_paths: cli.package_path,
            no_cache: cli.no_cache,
        };
        let _ = WORLD.set(Box::new(configured));
    }
    let code = match cli.command {
        Command::Import { file, output, partial } => import(&file, output.as_deref(), partial),
        Command::Check { files, front_end, message_format } => check(&files, front_end, message_format),
        Command::Fmt { files, check } => fmt(&files, check),
        Command::Compile {
            file,
            output,
            emit,
            assembly,
            sequencer,
            relax_steps,
            no_motion,
            timings,
            message_format,
        } => {
            let options = CompileOptions { emit, assembly, sequencer, relax_steps, timings, no_motion };
            compile(&file, output.as_deref(), &options, message_format)
        }
        Command::Verify { file, plan, assembly, message_format } => {
            verify(&file, &plan, assembly.as_deref(), message_format)
        }
        Command::Graph { file, format, output, assembly, message_format } => {
            graph(&file, format, output.as_deref(), assembly.as_deref(), message_format)
        }
        Command::Render { file, plan, output, assembly } => {
            render(&file, plan.as_deref(), output.as_deref(), assembly.as_deref())
        }
        Command::View { file, plan, output, assembly, no_motion, relax_steps } => {
            let args = ViewArgs { plan, assembly, no_motion, relax_steps };
            view(&file, output.as_deref(), &args)
        }
        Command::Explain { code } => explain(&code),
        Command::Lsp => match asmc::lsp::serve_stdio(world()) {
            Ok(()) => 0,
            Err(error) => {
                err_line!("error: the language server stopped: {error}");
                EXIT_USAGE
            }
        },
        Command::BenchMotion {
            robot,
            problems,
            srdf,
            timeout_ms,
            iterations,
            range,
            resolution,
            seed,
            limit,
            json,
            export_peer,
        } => {
            let settings = asmc::motion::bench::Settings {
                range,
                resolution,
                timeout: std::time::Duration::from_millis(timeout_ms),
                max_iterations: iterations.unwrap_or(u64::MAX),
                seed,
                ..Default::default()
            };
            let run = BenchRun { robot, problems, srdf, limit, json, export_peer };
            bench_motion(&run, &settings)
        }
    };
    ExitCode::from(code)
}

/// Prints diagnostics as a command finds them, and counts them for the summary it ends
/// with.
struct Reporter {
    format: MessageFormat,
    color: bool,
    errors: usize,
    warnings: usize,
}

impl Reporter {
    fn new(format: MessageFormat) -> Reporter {
        let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
        Reporter { format, color, errors: 0, warnings: 0 }
    }

    fn report(&mut self, diagnostics: &[Diagnostic], sources: &SourceMap) {
        for diagnostic in diagnostics {
            match diagnostic.severity() {
                Severity::Error => self.errors += 1,
                Severity::Warning => self.warnings += 1,
            }
            match self.format {
                MessageFormat::Human => err_text!("{}", diag::render_human(diagnostic, sources, self.color)),
                MessageFormat::Json => to_stdout(&diag::render_json(diagnostic, sources)),
            }
        }
    }

    /// The diagnostics of the front end and the stages after it that ran.
    fn checked(&mut self, checked: &Checked) {
        self.report(&checked.diagnostics, &checked.program.sources);
    }

    /// The line cargo ends with, in words cargo uses: "error: could not compile
    /// `tower.asm` due to 2 previous errors; 1 warning emitted", or "warning: `tower.asm`
    /// generated 1 warning". `failed` is what could not be done (`compile `tower.asm``);
    /// `source` the file the warnings are about. Nothing in JSON, nor without diagnostics.
    fn summary(&self, failed: &str, source: &Path) {
        if self.format != MessageFormat::Human {
            return;
        }
        if self.errors > 0 {
            let warnings = match self.warnings {
                0 => String::new(),
                n => format!("; {} emitted", diag::count(n, "warning")),
            };
            err_line!("error: could not {failed} due to {}{warnings}", diag::count(self.errors, "previous error"));
        } else if self.warnings > 0 {
            err_line!("warning: `{}` generated {}", source.display(), diag::count(self.warnings, "warning"));
        }
    }
}

/// What a command failed to do to `file`, for its summary: "compile `tower.asm`".
fn doing(verb: &str, file: &Path) -> String {
    format!("{verb} `{}`", file.display())
}

fn io_error(path: &Path, error: &std::io::Error, format: MessageFormat) {
    match format {
        MessageFormat::Human => err_line!("error[{}]: cannot read {}: {error}", Code::Io.as_str(), path.display()),
        MessageFormat::Json => {
            let value = serde_json::json!({
                "file": path.display().to_string(),
                "range": { "start": { "line": 0, "character": 0 }, "end": { "line": 0, "character": 0 } },
                "severity": 1,
                "code": Code::Io.as_str(),
                "source": "asmc",
                "message": format!("cannot read {}: {error}", path.display()),
                "relatedInformation": [],
            });
            to_stdout(&format!("{value}\n"));
        }
    }
}

fn check(files: &[PathBuf], front_end: bool, format: MessageFormat) -> u8 {
    let world = world();
    let mut exit = 0;
    for file in files {
        let text = match read_source(file) {
            Ok(text) => text,
            Err(error) => {
                io_error(file, &error, format);
                exit = EXIT_USAGE;
                continue;
            }
        };
        let checked = if front_end {
            driver::check_text(world, file, text)
        } else {
            driver::check_through_plan(world, file, text, &asmc::cancel::Cancel::new())
        };
        // One summary per file, as cargo gives one per crate.
        let mut reporter = Reporter::new(format);
        reporter.checked(&checked);
        reporter.summary(&doing("check", file), file);
        if checked.has_errors() && exit == 0 {
            exit = EXIT_INPUT;
        }
    }
    exit
}

fn fmt(files: &[PathBuf], check_only: bool) -> u8 {
    let mut exit = 0;
    for file in files {
        // The file is rewritten, so it must be read exactly: a byte that is not UTF-8
        // would come back as U+FFFD and be lost.
        let read = std::fs::File::open(file).and_then(|f| asmc::source::read_at_most(f, asmc::source::MAX_TEXT_BYTES));
        let text = match read {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(text) => text,
                Err(error) => {
                    let at = error.utf8_error().valid_up_to();
                    let bytes = error.as_bytes();
                    let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
                    err_line!(
                        "error[{}]: {} is not UTF-8 (byte {at}, line {line}): not formatted, so that no byte is lost\n  help: save the file as UTF-8 (for example `iconv -f latin1 -t utf-8`)",
                        Code::Io.as_str(),
                        file.display()
                    );
                    exit = EXIT_USAGE;
                    continue;
                }
            },
            Err(error) => {
                io_error(file, &error, MessageFormat::Human);
                exit = EXIT_USAGE;
                continue;
            }
        };
        match format::format_source(&text) {
            Ok(formatted) if formatted == text => {}
            Ok(formatted) if check_only => {
                err_line!("{} is not formatted; run `asmc fmt {}`", file.display(), file.display());
                let _ = formatted;
                if exit == 0 {
                    exit = EXIT_INPUT;
                }
            }
            Ok(formatted) => {
                if let Err(error) = asmc::atomic::write(file, formatted.as_bytes()) {
                    err_line!("error[{}]: cannot write {}: {error}", Code::Io.as_str(), file.display());
                    exit = EXIT_USAGE;
                }
            }
            Err(diagnostics) => {
                let world = world();
                let checked = driver::check_text(world, file, text);
                let syntax: Vec<Diagnostic> =
                    checked.diagnostics.iter().filter(|d| d.code == Code::Syntax).cloned().collect();
                for d in if syntax.is_empty() { &diagnostics } else { &syntax } {
                    err_text!("{}", diag::render_human(d, &checked.program.sources, std::io::stderr().is_terminal()));
                }
                err_line!("{} was not formatted: it has syntax errors", file.display());
                if exit == 0 {
                    exit = EXIT_INPUT;
                }
            }
        }
    }
    exit
}

struct CompileOptions {
    emit: Emit,
    assembly: Option<String>,
    sequencer: Option<SequencerArg>,
    relax_steps: bool,
    timings: Option<PathBuf>,
    no_motion: bool,
}

fn compile(file: &Path, output: Option<&Path>, options: &CompileOptions, format: MessageFormat) -> u8 {
    if format == MessageFormat::Json && output.is_none() {
        err_line!(
            "error: with `--message-format json` diagnostics go to standard output; give `-o FILE` for the compiled output"
        );
        return EXIT_USAGE;
    }
    if options.emit == Emit::Model {
        return compile_model(file, output, options, format);
    }
    let choices = driver::CompileOptions {
        assembly: options.assembly.clone(),
        sequencer: options.sequencer.map(|s| match s {
            SequencerArg::Exact => driver::SequencerChoice::Exact,
            SequencerArg::Greedy => driver::SequencerChoice::Greedy,
        }),
        relax_steps: options.relax_steps,
        until: if options.no_motion || options.emit == Emit::PlanText { Until::Plan } else { Until::Motion },
        cancel: asmc::cancel::Cancel::new(),
        formed: Vec::new(),
    };
    let bar = progress_bar();
    let compiled = match compile_file(file, &choices, format, &|event| match event {
        driver::Progress::MotionStarted { actions } => bar.set_length(actions as u64),
        driver::Progress::ActionPlanned => bar.inc(1),
    }) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    bar.finish_and_clear();
    let checked = &compiled.checked;
    let mut reporter = Reporter::new(format);
    reporter.checked(checked);
    // Also when the compile failed: how long the stages that ran took is what a slow
    // failure is looked into with.
    if let Some(path) = &options.timings {
        let text = format!("{}\n", serde_json::to_string(&compiled.timings).unwrap_or_default());
        if let Err(error) = asmc::atomic::write(path, text.as_bytes()) {
            err_line!("error[{}]: cannot write {}: {error}", Code::Io.as_str(), path.display());
            return EXIT_USAGE;
        }
    }
    let Some(planned) = compiled.plan() else {
        reporter.summary(&doing("compile", file), file);
        return EXIT_INPUT;
    };
    let source = file.display().to_string();
    let mut doc = plan_doc::plan_doc(
        &checked.model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &checked.program.sources,
        &source,
    );
    // The document itself, as it is written, is what the verifier passes: names, the
    // order, and what it says holds each part.
    let violations = plan_doc::verify_doc(&checked.model, &planned.analyzed.geometry, &doc);
    reporter.report(&violations, &checked.program.sources);
    reporter.summary(&doing("compile", file), file);
    if !violations.is_empty() {
        return EXIT_INPUT;
    }
    // Counted as the plan lists them: a subassembly placed twice is built twice.
    let stats = &planned.sequence;
    let fallbacks = doc.actions.iter().filter(|a| a.fallback).count();
    let turnovers = doc.actions.iter().filter(|a| a.is_turnover()).count();
    let turnovers = match turnovers {
        0 => String::new(),
        n => format!(", {}", diag::count(n, "turnover")),
    };
    let placements = doc.actions.len() - doc.actions.iter().filter(|a| a.is_turnover()).count();
    err_line!(
        "planned {}{turnovers}, {} ({}, {}) in {:.3} s",
        diag::count(placements, "action"),
        diag::count(fallbacks, "fallback grasp"),
        stats.sequencer,
        if stats.optimal {
            "proved optimal"
        } else if stats.budget_exhausted {
            "budget exhausted, best found"
        } else {
            "not proved optimal"
        },
        compiled.timings.total
    );
    if let Some(motions) = &compiled.motions {
        plan_doc::add_motions(&mut doc, motions);
        let points: usize = motions.actions.iter().map(|a| a.points.len()).sum();
        err_line!(
            "planned motions: {}, {}, verified",
            diag::count_as(motions.actions.len(), "trajectory", "trajectories"),
            diag::count(points, "point")
        );
    }
    let text = match options.emit {
        Emit::PlanText => {
            let grasps = cell_grasp_names(&checked.model);
            plan_doc::plan_text(&checked.model, &doc, &checked.program.sources, &grasps)
        }
        Emit::Ldraw => match ldraw_doc::ldraw_doc(&checked.model, &doc, &checked.program.sources) {
            Ok(instructions) => {
                for (part, count) in &instructions.unnumbered {
                    err_line!(
                        "warning: `{part}` has no LDraw number: {} written as {}, not drawn\n  help: give the part `ldraw \"NUMBER\"` to draw it",
                        diag::count(*count, "instance"),
                        if *count == 1 { "a comment" } else { "comments" }
                    );
                }
                instructions.text
            }
            Err(errors) => {
                // The summary above counted what came before these.
                let mut reporter = Reporter::new(format);
                reporter.report(&errors, &checked.program.sources);
                reporter.summary(&doing("compile", file), file);
                return EXIT_INPUT;
            }
        },
        Emit::Plan | Emit::Model => to_json(&doc),
    };
    write_output(output, &text, &checked.program.sources)
}

/// `compile --emit model`: the checked model as JSON, with no later stage.
fn compile_model(file: &Path, output: Option<&Path>, options: &CompileOptions, format: MessageFormat) -> u8 {
    let compiled = match run_to(file, options.assembly.as_deref(), Until::Check, format) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    let checked = &compiled.checked;
    let mut reporter = Reporter::new(format);
    reporter.checked(checked);
    reporter.summary(&doing("compile", file), file);
    if checked.has_errors() {
        return EXIT_INPUT;
    }
    let source = file.display().to_string();
    let Some(doc) = model_json::model_doc(&checked.model, &checked.program.sources, &source) else {
        return EXIT_INPUT;
    };
    write_output(output, &to_json(&doc), &checked.program.sources)
}

/// The formats `asmc render` writes, by the extension of `-o`.
const RENDER_FORMATS: &[&str] = &["svg"];

fn render(file: &Path, plan: Option<&Path>, output: Option<&Path>, assembly: Option<&str>) -> u8 {
    // A path without an extension (`/dev/stdout`, a pipe) takes the SVG as it is.
    if let Some(extension) = output.and_then(Path::extension) {
        let extension = extension.to_string_lossy();
        if !RENDER_FORMATS.contains(&extension.to_ascii_lowercase().as_str()) {
            err_line!(
                "error: `asmc render` cannot write `.{extension}`: the formats it writes are {}; give `-o FILE.svg`",
                RENDER_FORMATS.iter().map(|f| format!("`.{f}`")).collect::<Vec<_>>().join(", ")
            );
            err_line!("  help: for a PNG, convert the SVG: `rsvg-convert -o build.png build.svg`");
            return EXIT_USAGE;
        }
    }
    let doc: Option<plan_doc::PlanDoc> = match plan {
        None => None,
        Some(path) => match read_source(path)
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        {
            Ok(doc) => Some(doc),
            Err(error) => {
                err_line!("error[{}]: cannot read the plan {}: {error}", Code::Io.as_str(), path.display());
                return EXIT_USAGE;
            }
        },
    };
    let until = if doc.is_some() { Until::Graph } else { Until::Plan };
    let formed = match (&doc, plan) {
        (Some(doc), Some(path)) => match formed_specs(doc, path) {
            Ok(formed) => formed,
            Err(code) => return code,
        },
        _ => Vec::new(),
    };
    let options =
        driver::CompileOptions { assembly: assembly.map(str::to_string), until, formed, ..Default::default() };
    let mut compiled = match compile_file(file, &options, MessageFormat::Human, &|_| {}) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    if doc.is_some() {
        compiled.turn_every_way(world());
    }
    let checked = &compiled.checked;
    let mut reporter = Reporter::new(MessageFormat::Human);
    reporter.checked(checked);
    let from_doc = match &doc {
        Some(doc) if compiled.analyzed().is_some() => match plan_doc::sequence_from_doc(&checked.model, doc) {
            Ok(sequence) => Some(sequence),
            Err(errors) => {
                reporter.report(&errors, &checked.program.sources);
                None
            }
        },
        _ => None,
    };
    reporter.summary(&doing("render", file), file);
    let sequence = from_doc.as_ref().or(compiled.plan().map(|planned| &planned.sequence));
    if let (Some(analyzed), Some(sequence)) = (compiled.analyzed(), sequence) {
        let text = asmc::emit::svg::render(&checked.model, &analyzed.geometry, sequence);
        return write_output(output, &text, &checked.program.sources);
    }
    // A step no order builds: the drawing shows how far the build gets, and the run
    // still fails.
    let Some(stopped) = compiled.stopped.as_ref().filter(|_| doc.is_none()) else { return EXIT_INPUT };
    let text = asmc::emit::svg::render(&checked.model, &stopped.analyzed.geometry, &stopped.sequence);
    match write_output(output, &text, &checked.program.sources) {
        0 => {
            let to = output.map(|p| format!(" in {}", p.display())).unwrap_or_default();
            err_line!("render: the drawing{to} shows the build up to the step that cannot be built");
            EXIT_INPUT
        }
        code => code,
    }
}

/// What `asmc view` was asked for, beside its file and output.
struct ViewArgs {
    plan: Option<PathBuf>,
    assembly: Option<String>,
    no_motion: bool,
    relax_steps: bool,
}

fn view(file: &Path, output: Option<&Path>, args: &ViewArgs) -> u8 {
    if let Some(path) = output
        && !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("html") || e.eq_ignore_ascii_case("htm"))
    {
        err_line!(
            "error: `asmc view` writes an HTML page; give `-o {}.html` (for a drawing, `asmc render -o FILE.svg`)",
            path.with_extension("").display()
        );
        return EXIT_USAGE;
    }
    let from_file = match &args.plan {
        Some(plan) => {
            let text = match read_source(plan) {
                Ok(text) => text,
                Err(error) => {
                    io_error(plan, &error, MessageFormat::Human);
                    return EXIT_USAGE;
                }
            };
            match serde_json::from_str::<plan_doc::PlanDoc>(&text) {
                Ok(doc) => Some(doc),
                Err(error) => {
                    err_line!("error[{}]: {} is not an asmc plan: {error}", Code::Io.as_str(), plan.display());
                    return EXIT_USAGE;
                }
            }
        }
        None => None,
    };
    let until = if from_file.is_some() {
        Until::Graph
    } else if args.no_motion {
        Until::Plan
    } else {
        Until::Motion
    };
    let formed = match (&from_file, &args.plan) {
        (Some(doc), Some(path)) => match formed_specs(doc, path) {
            Ok(formed) => formed,
            Err(code) => return code,
        },
        _ => Vec::new(),
    };
    let options = driver::CompileOptions {
        assembly: args.assembly.clone(),
        relax_steps: args.relax_steps,
        until,
        formed,
        ..Default::default()
    };
    let mut compiled = match compile_file(file, &options, MessageFormat::Human, &|_| {}) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    if from_file.is_some() {
        compiled.turn_every_way(world());
    }
    // A build that failed to sequence, or whose geometry has errors, still has parts to show.
    let drawn = match (compiled.analyzed(), &compiled.stopped) {
        (None, None) => driver::geometry_of(world(), &compiled.checked),
        _ => None,
    };
    let checked = &compiled.checked;
    let mut extra = Vec::new();
    let read_back = from_file.as_ref().and_then(|doc| match plan_doc::sequence_from_doc(&checked.model, doc) {
        Ok(sequence) => Some(sequence),
        Err(errors) => {
            extra = errors;
            None
        }
    });
    let mut reporter = Reporter::new(MessageFormat::Human);
    reporter.checked(checked);
    reporter.report(&extra, &checked.program.sources);
    // The page is written whatever the plan's fate: what could not be done is the plan.
    reporter.summary(&doing("plan", file), file);
    let Some(geometry) = compiled
        .analyzed()
        .map(|a| &a.geometry)
        .or(compiled.stopped.as_ref().map(|s| &s.analyzed.geometry))
        .or(drawn.as_ref())
    else {
        err_line!("error: nothing to show: {} has errors before its geometry", file.display());
        return EXIT_INPUT;
    };
    let stopped = compiled.stopped.as_ref().filter(|_| read_back.is_none() && compiled.planned.is_none());
    let sequence =
        read_back.as_ref().or(compiled.planned.as_ref().map(|p| &p.sequence)).or(stopped.map(|s| &s.sequence));
    let made_doc = match (&from_file, &compiled.planned) {
        (None, Some(planned)) => {
            let mut doc = plan_doc::plan_doc(
                &checked.model,
                &planned.analyzed.geometry,
                &planned.sequence,
                &checked.program.sources,
                &file.display().to_string(),
            );
            if let Some(motions) = &compiled.motions {
                plan_doc::add_motions(&mut doc, motions);
            }
            Some(doc)
        }
        _ => None,
    };
    let robot = view_robot(&checked.model);
    let diagnostics: Vec<Diagnostic> = checked.diagnostics.iter().chain(&extra).cloned().collect();
    let input = asmc::emit::view::ViewInput {
        model: &checked.model,
        geometry,
        sequence: if extra.is_empty() { sequence } else { None },
        stopped: stopped.is_some(),
        doc: from_file.as_ref().or(made_doc.as_ref()),
        robot: robot.as_ref(),
        sources: &checked.program.sources,
        diagnostics: &diagnostics,
        library: world().ldraw_library(),
        source: file.display().to_string(),
    };
    let page = asmc::emit::view::page(&input);
    let code = write_output(output, &page, &checked.program.sources);
    if code != 0 {
        return code;
    }
    if let Some(path) = output {
        err_line!("wrote {} ({:.1} MB)", path.display(), page.len() as f64 / 1e6);
    }
    if checked.has_errors() || !extra.is_empty() { EXIT_INPUT } else { 0 }
}

/// The root cell's robot, to draw; a robot that does not load is drawn as nothing (its
/// diagnostics come from the compile).
fn view_robot(model: &asmc::model::Model) -> Option<asmc::robot::Robot> {
    let (cell, _) = model.root.and_then(|r| model.assembly(r).placement)?;
    let declared = model.robot(model.cell(cell).robot);
    asmc::robot::Robot::from_urdf(world(), &declared.urdf, &declared.description, &declared.flange, declared.span).ok()
}

fn cell_grasp_names(model: &asmc::model::Model) -> Vec<String> {
    let Some((cell, _)) = model.root.and_then(|r| model.assembly(r).placement) else { return Vec::new() };
    model.cell(cell).grasps.iter().map(|g| model.grasp(*g).name.clone()).collect()
}

fn to_json<T: serde::Serialize>(doc: &T) -> String {
    let mut text = serde_json::to_string_pretty(doc).unwrap_or_default();
    text.push('\n');
    text
}

fn verify(file: &Path, plan: &Path, assembly: Option<&str>, format: MessageFormat) -> u8 {
    let plan_text = match read_source(plan) {
        Ok(text) => text,
        Err(error) => {
            io_error(plan, &error, format);
            return EXIT_USAGE;
        }
    };
    let doc: plan_doc::PlanDoc = match serde_json::from_str(&plan_text) {
        Ok(doc) => doc,
        Err(error) => {
            err_line!("error[{}]: {} is not an asmc plan: {error}", Code::Io.as_str(), plan.display());
            return EXIT_USAGE;
        }
    };
    let formed = match formed_specs(&doc, plan) {
        Ok(formed) => formed,
        Err(code) => return code,
    };
    let options = driver::CompileOptions {
        assembly: assembly.map(str::to_string),
        until: Until::Graph,
        formed,
        ..Default::default()
    };
    let mut compiled = match compile_file(file, &options, format, &|_| {}) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    compiled.turn_every_way(world());
    let checked = &compiled.checked;
    let mut reporter = Reporter::new(format);
    reporter.checked(checked);
    let Some(analyzed) = compiled.analyzed() else {
        reporter.summary(&doing("verify", plan), file);
        return EXIT_INPUT;
    };
    let violations = plan_doc::verify_doc(&checked.model, &analyzed.geometry, &doc);
    reporter.report(&violations, &checked.program.sources);
    reporter.summary(&doing("verify", plan), file);
    if violations.is_empty() {
        if format == MessageFormat::Human {
            err_line!("{}: the plan is valid ({})", plan.display(), diag::count(doc.actions.len(), "action"));
        }
        0
    } else {
        EXIT_INPUT
    }
}

fn graph(
    file: &Path,
    format: GraphFormat,
    output: Option<&Path>,
    assembly: Option<&str>,
    messages: MessageFormat,
) -> u8 {
    if messages == MessageFormat::Json && output.is_none() {
        err_line!(
            "error: with `--message-format json` diagnostics go to standard output; give `-o FILE` for the graph"
        );
        return EXIT_USAGE;
    }
    let compiled = match run_to(file, assembly, Until::Graph, messages) {
        Ok(compiled) => compiled,
        Err(code) => return code,
    };
    let checked = &compiled.checked;
    let mut reporter = Reporter::new(messages);
    reporter.checked(checked);
    reporter.summary(&format!("build the graph of `{}`", file.display()), file);
    let Some(analyzed) = compiled.analyzed() else {
        return EXIT_INPUT;
    };
    let text = match format {
        GraphFormat::Json => {
            let doc = asmc::emit::graph_doc::graph_doc(
                &checked.model,
                &analyzed.geometry,
                &analyzed.graph,
                &checked.program.sources,
                &file.display().to_string(),
            );
            let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
            text.push('\n');
            text
        }
        GraphFormat::Dot => asmc::emit::graph_doc::graph_dot(&checked.model, &analyzed.graph),
    };
    write_output(output, &text, &checked.program.sources)
}

/// Writes the output whole (or not at all) to `output`, else to standard output. It
/// never replaces a file the run read: `inputs` are the files read.
fn write_output(output: Option<&Path>, text: &str, inputs: &SourceMap) -> u8 {
    match output {
        Some(path) => {
            if let Some(input) = inputs.paths().find(|input| asmc::atomic::same_file(path, input)) {
                err_line!(
                    "error[{}]: will not write to {}: it is the input file {}; give another `-o` path",
                    Code::Io.as_str(),
                    path.display(),
                    input.display()
                );
                return EXIT_USAGE;
            }
            if let Err(error) = asmc::atomic::write(path, text.as_bytes()) {
                err_line!("error[{}]: cannot write {}: {error}", Code::Io.as_str(), path.display());
                return EXIT_USAGE;
            }
        }
        None => to_stdout(text),
    }
    0
}

/// Reads `file` and runs the pipeline on it up to `until`, for the assembly named (or the
/// only one placed in a cell). `Err` carries the exit code when the file cannot be read
/// (already reported).
/// The subassemblies a plan formed (`formed`), to form again before it is read back.
fn formed_specs(doc: &plan_doc::PlanDoc, plan: &Path) -> Result<Vec<driver::FormedSpec>, u8> {
    doc.formed
        .iter()
        .map(|f| match f.pose.pose() {
            Some(pose) => Ok(driver::FormedSpec {
                parent: f.assembly.clone(),
                subassembly: f.subassembly.clone(),
                parts: f.parts.clone(),
                pose,
            }),
            None => {
                err_line!(
                    "error[{}]: {} is not an asmc plan: the pose of the formed subassembly `{}` is not finite",
                    Code::Io.as_str(),
                    plan.display(),
                    f.subassembly
                );
                Err(EXIT_USAGE)
            }
        })
        .collect()
}

fn run_to(file: &Path, assembly: Option<&str>, until: Until, format: MessageFormat) -> Result<driver::Compiled, u8> {
    let options = driver::CompileOptions { assembly: assembly.map(str::to_string), until, ..Default::default() };
    compile_file(file, &options, format, &|_| {})
}

/// [`driver::compile`] on the text of `file`.
fn compile_file(
    file: &Path,
    options: &driver::CompileOptions,
    format: MessageFormat,
    progress: &(dyn Fn(driver::Progress) + Sync),
) -> Result<driver::Compiled, u8> {
    match read_source(file) {
        Ok(text) => Ok(driver::compile(world(), file, text, options, progress)),
        Err(error) => {
            io_error(file, &error, format);
            Err(EXIT_USAGE)
        }
    }
}

/// Reads a source file. Bytes that are not UTF-8 become U+FFFD, which the grammar
/// rejects outside comments and strings, so they are reported with a position instead of
/// failing the whole file.
fn read_source(path: &Path) -> std::io::Result<String> {
    // Not only regular files: `asmc check <(generate)` reads a pipe the user made. The
    // size is bounded all the same, so `/dev/zero` is an error, not a hang.
    let bytes = asmc::source::read_at_most(std::fs::File::open(path)?, asmc::source::MAX_TEXT_BYTES)?;
    Ok(match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(error) => String::from_utf8_lossy(error.as_bytes()).into_owned(),
    })
}

fn explain(code: &str) -> u8 {
    match Code::parse(code) {
        Some(code) => {
            to_stdout(&format!("{}: {}\n\n{}\n", code.as_str(), code.title(), code.explanation()));
            0
        }
        None => {
            err_line!("error: `{code}` is not a diagnostic code; codes look like E0301");
            EXIT_USAGE
        }
    }
}

fn import(file: &Path, output: Option<&Path>, partial: bool) -> u8 {
    if !asmc::ldraw::is_ldraw_path(file) {
        err_line!("error: `{}` is not an LDraw file (.ldr, .mpd or .dat)", file.display());
        return EXIT_USAGE;
    }
    let text = match read_source(file) {
        Ok(text) => text,
        Err(error) => {
            io_error(file, &error, MessageFormat::Human);
            return EXIT_USAGE;
        }
    };
    // Checking the LDraw file reads it as the `.asm` text it stands for: that text is
    // what is written, and the check says whether it is sound.
    let checked = driver::check_text(world(), file, text);
    let mut reporter = Reporter::new(MessageFormat::Human);
    reporter.checked(&checked);
    reporter.summary(&doing("import", file), file);
    let derived = PathBuf::from(format!("{}.asm", file.display()));
    let Some(id) = checked.program.sources.find(&derived) else { return EXIT_INPUT };
    if checked.has_errors() && !partial {
        err_line!("  note: nothing was written: the .asm file would lack what the lines with errors stand for");
        err_line!("  help: fix them, or give `--partial` to write it all the same");
        return EXIT_INPUT;
    }
    let asm = checked.program.sources.get(id).text.to_string();
    let mut formatted = format::format_source(&asm).unwrap_or(asm);
    if checked.has_errors() {
        formatted.insert_str(0, &left_out(&checked));
    }
    let code = write_output(output, &formatted, &checked.program.sources);
    if code != 0 {
        return code;
    }
    if checked.has_errors() { EXIT_INPUT } else { 0 }
}

/// The first comment of an import written with `--partial`: each error, with the lines of
/// the LDraw file it is about, whose parts the file lacks.
fn left_out(checked: &Checked) -> String {
    let sources = &checked.program.sources;
    let mut text = String::from(
        "// Written by `asmc import --partial` despite errors: what the LDraw lines below stand\n\
         // for is not in this file.\n",
    );
    for d in checked.diagnostics.iter().filter(|d| d.severity() == Severity::Error) {
        let primary = sources.original(d.primary.span);
        let mut lines: Vec<usize> = std::iter::once(primary)
            .chain(d.secondary.iter().map(|l| sources.original(l.span)).filter(|s| s.file == primary.file))
            .map(|span| sources.line_number(span))
            .collect();
        lines.sort_unstable();
        lines.dedup();
        let numbers: Vec<String> = lines.iter().map(usize::to_string).collect();
        let file = sources.get(primary.file).path.display().to_string();
        let message = d.message.replace(['\r', '\n'], " ");
        let what = if lines.len() == 1 { "line" } else { "lines" };
        let _ = writeln!(text, "//   {file}, {what} {}: {message} ({})", numbers.join(", "), d.code.as_str());
    }
    text.push('\n');
    text
}

/// A progress bar on a terminal; hidden otherwise (and so in tests and pipes). Its length
/// is set when motion planning starts.
fn progress_bar() -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template("planning motions {bar:30} {pos}/{len} actions") {
        bar.set_style(style);
    }
    bar
}

/// What `asmc bench-motion` was asked to run.
struct BenchRun {
    robot: PathBuf,
    problems: Vec<PathBuf>,
    srdf: Option<PathBuf>,
    limit: Option<usize>,
    json: Option<PathBuf>,
    export_peer: Option<PathBuf>,
}

/// The `.yaml` files of a problem argument, as (path, text): a folder's, walked in name
/// order; an archive's; or a scene or request file with its partner beside it.
fn problem_files(path: &Path, out: &mut Vec<(String, String)>) -> Result<(), String> {
    let shown = path.display().to_string();
    if path.is_dir() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|e| format!("cannot read {shown}: {e}"))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for entry in entries {
            if entry.is_dir() || entry.extension().is_some_and(|e| e == "yaml") {
                problem_files(&entry, out)?;
            }
        }
        return Ok(());
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if name.ends_with(".tar.bz2") || name.ends_with(".tbz2") {
        let bytes = world().read_bytes(path).map_err(|e| format!("cannot read {shown}: {e}"))?;
        let files = asmc::moveit::archive_yaml_files(&bytes).map_err(|e| format!("{shown}: {e}"))?;
        out.extend(files.into_iter().map(|(inner, text)| (format!("{shown}/{inner}"), text)));
        return Ok(());
    }
    let mut read = |p: &Path| -> Result<(), String> {
        let key = p.display().to_string();
        if out.iter().any(|(k, _)| *k == key) {
            return Ok(());
        }
        let text = world().read(p).map_err(|e| format!("cannot read {key}: {e}"))?;
        out.push((key, text));
        Ok(())
    };
    read(path)?;
    let partner = name
        .strip_prefix("scene")
        .map(|n| format!("request{n}"))
        .or_else(|| name.strip_prefix("request").map(|n| format!("scene{n}")));
    if let Some(partner) = partner.map(|p| path.with_file_name(p)).filter(|p| p.is_file()) {
        read(&partner)?;
    }
    Ok(())
}

fn exit_for(errors: &[String]) -> u8 {
    if errors.is_empty() { 0 } else { EXIT_INPUT }
}

fn bench_motion(run: &BenchRun, settings: &asmc::motion::bench::Settings) -> u8 {
    use asmc::motion::bench;
    let fail = |code: Code, message: String, help: &str| {
        err_line!("error[{}]: {message}", code.as_str());
        err_line!("  help: {help}");
    };
    let world = world();
    let span = asmc::source::Span::new(asmc::source::FileId(0), 0, 0);
    let first_link = world
        .read(&run.robot)
        .ok()
        .and_then(|text| urdf_rs::read_from_string(&text).ok())
        .and_then(|urdf| urdf.links.first().map(|l| l.name.clone()))
        .unwrap_or_default();
    let robot = match asmc::robot::Robot::load(world, &run.robot, &first_link, span) {
        Ok(robot) => robot,
        Err(problems) => {
            for d in problems {
                fail(d.code, d.message, d.help.as_deref().unwrap_or("check the robot file"));
            }
            return EXIT_INPUT;
        }
    };
    let mut allowed = Vec::new();
    if let Some(srdf) = &run.srdf {
        let pairs = world.read(srdf).map_err(|e| e.to_string()).and_then(|t| asmc::robot::srdf_disabled_pairs(&t));
        match pairs {
            Ok(pairs) => allowed.extend(pairs.into_iter().map(|(a, b, _)| (a, b))),
            Err(e) => {
                fail(Code::BadUrdf, format!("the SRDF {}: {e}", srdf.display()), "give the robot's MoveIt SRDF file");
                return EXIT_INPUT;
            }
        }
    }
    let mut files = Vec::new();
    for path in &run.problems {
        if let Err(e) = problem_files(path, &mut files) {
            fail(
                Code::Io,
                e,
                "give folders of sceneNNNN.yaml and requestNNNN.yaml files, or a .tar.bz2 archive of them",
            );
            return EXIT_USAGE;
        }
    }
    let (mut problems, errors) = bench::problems(&files);
    for e in &errors {
        fail(
            Code::BadMotionProblem,
            e.clone(),
            "a problem is a MoveIt planning scene and a motion-plan request with a joint goal",
        );
    }
    if let Some(limit) = run.limit {
        let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        problems.retain(|p| {
            let n = seen.entry(p.family.clone()).or_default();
            *n += 1;
            *n <= limit
        });
    }
    if problems.is_empty() {
        fail(
            Code::BadMotionProblem,
            "no planning problems found".to_string(),
            "give folders of sceneNNNN.yaml and requestNNNN.yaml files, or a .tar.bz2 archive of them",
        );
        return EXIT_INPUT;
    }
    let bench_robot = bench::BenchRobot::new(world, &robot, &allowed, settings.seed);
    if let Some(path) = &run.export_peer {
        let Some(text) = bench::peer_text(&bench_robot, &problems) else {
            fail(
                Code::BadUrdf,
                format!("{} is not made of spheres", run.robot.display()),
                "the peer planner checks spheres: give a spherized robot",
            );
            return EXIT_INPUT;
        };
        if let Err(e) = asmc::atomic::write(path, text.as_bytes()) {
            err_line!("error[{}]: cannot write {}: {e}", Code::Io.as_str(), path.display());
            return EXIT_USAGE;
        }
        return exit_for(&errors);
    }
    let progress = indicatif::ProgressBar::new(problems.len() as u64);
    if !std::io::stderr().is_terminal() {
        progress.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let mut outcomes = Vec::with_capacity(problems.len());
    let mut exit = if errors.is_empty() { 0 } else { EXIT_INPUT };
    for problem in &problems {
        match bench::solve(&bench_robot, problem, settings) {
            Ok(outcome) => outcomes.push(outcome),
            Err(e) => {
                fail(
                    Code::BadMotionProblem,
                    format!("{} {}: {e}", problem.family, problem.name),
                    "the goal must name the robot's movable joints",
                );
                exit = EXIT_INPUT;
            }
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    to_stdout(&bench::table(&bench::summarise(&outcomes)));
    if let Some(path) = &run.json {
        let text = bench::outcomes_json(&outcomes);
        if let Err(e) = asmc::atomic::write(path, text.as_bytes()) {
            err_line!("error[{}]: cannot write {}: {e}", Code::Io.as_str(), path.display());
            return EXIT_USAGE;
        }
    }
    exit
}
