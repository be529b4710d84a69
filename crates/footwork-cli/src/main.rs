//! `footwork`: run the stepping scenarios and write what they show.
//!
//! - `footwork list`: the built-in scenarios.
//! - `footwork run NAME|FILE [--out DIR]`: one scenario into DIR (summary.json, trajectory.csv,
//!   animation.bvh, animation.glb, report.html, plots/).
//! - `footwork demo [--out DIR]`: every built-in into DIR with an index.html.
//! - `footwork sweep [--out DIR]`: push magnitudes x directions, standing and walking, on all
//!   cores; the largest impulse recovered per direction as a table and a polar plot.
//! - `footwork bench [--quick] [--json]`: the cost of a character step (footwork-bench).
//!
//! Exit codes: 0 success, 1 a stated expectation failed (or the simulation diverged),
//! 2 a malformed or invalid scenario, a missing file, an unwritable output, or bad arguments.
//! Output directories are written beside the target and renamed into place at the end, so a
//! failed run never leaves a half-written directory.

#![warn(missing_docs)]

mod output;
mod plot;
mod report;
mod summary;
mod sweep;

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use footwork_scenes::{Observer, RunReport, Scenario, ScenarioError};
use rayon::prelude::*;

use crate::output::StagedDir;
use crate::report::{Animation, IndexEntry};
use crate::summary::Summary;

/// Real-time physics-based biped stepping (Kenwright's impulse inverted pendulum).
#[derive(Debug, Parser)]
#[command(name = "footwork", version, about)]
struct Cli {
    #[command(subcommand)]
    command: CommandLine,
}

#[derive(Debug, Subcommand)]
enum CommandLine {
    /// List the built-in scenarios.
    List,
    /// Run one scenario (a built-in name or a TOML file) and write its outputs.
    Run {
        /// Built-in scenario name or path to a scenario TOML file.
        scenario: String,
        /// Output directory (default: out/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run every built-in scenario into one directory with an index.html.
    Demo {
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Sweep push impulses x directions from standing and from walking.
    Sweep(sweep::SweepArgs),
    /// Measure the cost of a character step (footwork-bench's report).
    Bench(BenchArgs),
}

/// Options of `footwork bench` (see `footwork_bench::BenchOptions`).
#[derive(Debug, Clone, clap::Args)]
struct BenchArgs {
    /// Crowd size of the throughput figures.
    #[arg(long)]
    characters: Option<usize>,
    /// Wall-clock seconds spent timing each figure, in (0, 600].
    #[arg(long)]
    seconds: Option<f64>,
    /// Threads of the "all cores" figures (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Plank counts of the bridge figures, comma-separated.
    #[arg(long, value_delimiter = ',')]
    planks: Option<Vec<usize>>,
    /// A fast, small configuration (smoke runs).
    #[arg(long)]
    quick: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

fn bench(a: &BenchArgs) -> Result<(), CliError> {
    let mut opts = if a.quick {
        footwork_bench::BenchOptions::quick()
    } else {
        footwork_bench::BenchOptions::default()
    };
    if let Some(n) = a.characters {
        if n == 0 {
            return Err(CliError::usage("--characters = 0: allowed at least 1"));
        }
        opts.characters = n;
    }
    if let Some(s) = a.seconds {
        if !(s.is_finite() && s > 0.0 && s <= 600.0) {
            return Err(CliError::usage(format!(
                "--seconds = {s}: allowed in (0, 600]"
            )));
        }
        opts.seconds_per_figure = s;
    }
    if let Some(t) = a.threads {
        if t == 0 {
            return Err(CliError::usage("--threads = 0: allowed at least 1"));
        }
        opts.threads = Some(t);
    }
    if let Some(p) = &a.planks {
        if p.is_empty() || p.contains(&0) {
            return Err(CliError::usage(
                "--planks: allowed plank counts of at least 1",
            ));
        }
        opts.bridge_planks = p.clone();
    }
    let report = footwork_bench::run(&opts);
    if a.json {
        println!("{}", report.to_json());
    } else {
        println!("{report}");
    }
    Ok(())
}

/// A failure of the command, with the exit code it maps to.
#[derive(Debug)]
pub enum CliError {
    /// Bad arguments (exit 2).
    Usage(String),
    /// A scenario that does not parse or validate (exit 2).
    Scenario(ScenarioError),
    /// A file could not be read or written (exit 2).
    Io {
        /// The path concerned.
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// The operating system's error.
        error: io::Error,
    },
    /// The run finished but expectations failed or the simulation diverged (exit 1); the
    /// outputs were written.
    Failed(String),
}

impl CliError {
    /// A usage error.
    pub fn usage(message: impl Into<String>) -> Self {
        CliError::Usage(message.into())
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, action: &'static str, error: io::Error) -> Self {
        CliError::Io {
            path: path.to_path_buf(),
            action,
            error,
        }
    }

    fn exit_code(&self) -> u8 {
        match self {
            CliError::Failed(_) => 1,
            _ => 2,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) => write!(f, "{m}"),
            CliError::Scenario(e) => write!(f, "{e}"),
            CliError::Io {
                path,
                action,
                error,
            } => write!(f, "{action} `{}`: {error}", path.display()),
            CliError::Failed(m) => write!(f, "{m}"),
        }
    }
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::Scenario(e)
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are not errors.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        CommandLine::List => list(),
        CommandLine::Run { scenario, out } => run_command(&scenario, out),
        CommandLine::Demo { out } => demo(&out),
        CommandLine::Sweep(args) => sweep::sweep(&args),
        CommandLine::Bench(args) => bench(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn list() -> Result<(), CliError> {
    for name in footwork_scenes::builtin_names() {
        let description = footwork_scenes::builtin(name)
            .map(|s| s.description)
            .unwrap_or_else(|e| format!("(invalid: {e})"));
        println!("{name:<14} {description}");
    }
    Ok(())
}

/// Loads a built-in by name, or a scenario file by path.
fn load(name_or_path: &str) -> Result<Scenario, CliError> {
    if footwork_scenes::builtin_names().contains(&name_or_path) {
        return Ok(footwork_scenes::builtin(name_or_path)?);
    }
    let path = Path::new(name_or_path);
    let looks_like_file = name_or_path.ends_with(".toml")
        || name_or_path.contains('/')
        || name_or_path.contains('\\')
        || path.exists();
    if !looks_like_file {
        return Err(CliError::usage(format!(
            "`{name_or_path}` is neither a built-in scenario nor a file; built-ins: {}",
            footwork_scenes::builtin_names().join(", ")
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::io(path, "cannot read scenario file", e))?;
    Ok(footwork_scenes::parse(&text, name_or_path)?)
}

/// Records every character for the animation exports while the scene runs.
struct Recorders {
    stride: u32,
    ids: Vec<usize>,
    recorders: Vec<footwork_anim::Recorder>,
    error: Option<String>,
}

impl Observer for Recorders {
    fn on_frame(&mut self, world: &footwork_core::World) {
        if self.error.is_some() {
            return;
        }
        if self.recorders.is_empty() && world.step_index() == 0 {
            for &id in &self.ids {
                match footwork_anim::Recorder::new(world, id, self.stride) {
                    Ok(r) => self.recorders.push(r),
                    Err(e) => self.error = Some(e.to_string()),
                }
            }
            return;
        }
        for r in &mut self.recorders {
            if let Err(e) = r.observe(world) {
                self.error = Some(e.to_string());
            }
        }
    }
}

/// Everything a run writes, in memory.
struct RunOutput {
    report: RunReport,
    summary: Summary,
    files: Vec<(String, Vec<u8>)>,
}

/// Runs a scenario and renders every output file (nothing is written yet).
fn render(scenario: &Scenario) -> Result<RunOutput, CliError> {
    let scene = scenario.build()?;
    let mut recorders = Recorders {
        stride: scene.output_stride,
        ids: scene.characters.iter().map(|c| c.id).collect(),
        recorders: Vec::new(),
        error: None,
    };
    let geometry = footwork_anim::WorldGeometry::from_world(&scene.world);
    let names: Vec<String> = scene.characters.iter().map(|c| c.name.clone()).collect();
    let started = Instant::now();
    let report = footwork_scenes::run_scene(scene, &mut recorders);
    let wall_time_s = started.elapsed().as_secs_f64();

    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut glbs: Vec<(usize, String)> = Vec::new();
    let mut anim_note = recorders
        .error
        .clone()
        .map(|e| format!("Animation export failed: {e}"));
    if anim_note.is_none() {
        for (i, recorder) in recorders.recorders.into_iter().enumerate() {
            let recording = recorder.finish();
            let suffix = if i == 0 {
                String::new()
            } else {
                format!("-{}", file_safe(&names[i]))
            };
            files.push((
                format!("trajectory{suffix}.csv"),
                footwork_anim::to_csv(&recording).into_bytes(),
            ));
            match footwork_anim::to_bvh(&recording, footwork_anim::BvhOptions::default()) {
                Ok(bvh) => files.push((format!("animation{suffix}.bvh"), bvh.into_bytes())),
                Err(e) => anim_note = Some(format!("BVH export failed: {e}")),
            }
            match footwork_anim::to_glb(&recording, &geometry) {
                Ok(glb) => {
                    glbs.push((i, format!("animation{suffix}.glb")));
                    files.push((format!("animation{suffix}.glb"), glb));
                }
                Err(e) => anim_note = Some(format!("GLB export failed: {e}")),
            }
        }
    }
    let plots = report::plots(&report);
    for p in &plots {
        files.push((format!("plots/{}.svg", p.stem), p.svg.clone().into_bytes()));
        let png = plot::svg_to_png(&p.svg)
            .map_err(|e| CliError::Failed(format!("plot {}: {e}", p.stem)))?;
        files.push((format!("plots/{}.png", p.stem), png));
    }
    let mut listed: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
    listed.push("summary.json".into());
    listed.push("report.html".into());
    listed.sort();
    let summary = Summary::new(
        &report,
        &scenario.description,
        &scenario.source_name,
        wall_time_s,
        listed,
    );
    let animations: Vec<Animation> = glbs
        .iter()
        .map(|(i, file)| Animation {
            character: &names[*i],
            file: file.clone(),
            glb: &files
                .iter()
                .find(|(n, _)| n == file)
                .expect("the GLB was just added")
                .1,
        })
        .collect();
    let html = report::report_html(&summary, &plots, &animations, anim_note.as_deref());
    drop(animations);
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::Failed(format!("summary: {e}")))?;
    files.push(("summary.json".into(), json.into_bytes()));
    files.push(("report.html".into(), html.into_bytes()));
    Ok(RunOutput {
        report,
        summary,
        files,
    })
}

fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Failure message of a report, or `None` if it passed.
fn failure_message(report: &RunReport) -> Option<String> {
    if report.passed() {
        return None;
    }
    let mut lines: Vec<String> = Vec::new();
    if let Some(e) = &report.error {
        lines.push(format!("simulation stopped early: {e}"));
    }
    for f in report.failures() {
        lines.push(format!(
            "{}{}: expected {}, measured {}",
            f.character
                .as_deref()
                .map_or(String::new(), |c| format!("{c}: ")),
            f.name,
            f.expected,
            f.actual
        ));
    }
    Some(format!(
        "scenario `{}` failed:\n  {}",
        report.scenario,
        lines.join("\n  ")
    ))
}

fn run_command(name_or_path: &str, out: Option<PathBuf>) -> Result<(), CliError> {
    let scenario = load(name_or_path)?;
    let target = out.unwrap_or_else(|| PathBuf::from("out").join(file_safe(&scenario.name)));
    let staged = StagedDir::create(&target)?;
    let output = render(&scenario)?;
    for (name, bytes) in &output.files {
        staged.write(name, bytes)?;
    }
    let dir = staged.commit()?;
    let s = &output.summary;
    println!(
        "{}: {} | fell {} | steps {} | slips {} | distance {:.2} m | mean speed {:.2} m/s | {:.2} s simulated in {:.3} s -> {}",
        s.scenario,
        if s.passed { "passed" } else { "FAILED" },
        s.fall_time_s.map_or("no".to_string(), |t| format!("at {t:.2} s")),
        s.steps,
        s.slips,
        s.distance_m,
        s.mean_speed_mps,
        s.sim_time_s,
        s.wall_time_s,
        dir.join("report.html").display()
    );
    match failure_message(&output.report) {
        Some(m) => Err(CliError::Failed(m)),
        None => Ok(()),
    }
}

fn demo(out: &Path) -> Result<(), CliError> {
    let staged = StagedDir::create(out)?;
    let names = footwork_scenes::builtin_names();
    let outputs: Vec<Result<RunOutput, CliError>> = names
        .par_iter()
        .map(|name| render(&footwork_scenes::builtin(name)?))
        .collect();
    let mut entries = Vec::with_capacity(names.len());
    let mut failures = Vec::new();
    for (name, output) in names.iter().zip(outputs) {
        let output = output?;
        for (file, bytes) in &output.files {
            staged.write(&format!("{name}/{file}"), bytes)?;
        }
        println!(
            "{name:<14} {}",
            if output.report.passed() {
                "passed".to_string()
            } else {
                "FAILED".to_string()
            }
        );
        if let Some(m) = failure_message(&output.report) {
            failures.push(m);
        }
        entries.push(IndexEntry {
            name: name.to_string(),
            summary: output.summary,
        });
    }
    staged.write("index.html", report::index_html(&entries))?;
    let dir = staged.commit()?;
    println!(
        "{} of {} scenarios passed -> {}",
        entries.len() - failures.len(),
        entries.len(),
        dir.join("index.html").display()
    );
    if failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::Failed(failures.join("\n")))
    }
}
