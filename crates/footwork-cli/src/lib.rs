//! The `footwork` command as a library: the binary (`src/main.rs`) parses arguments and calls
//! these functions; the Python package calls the same ones so that its files and summaries are
//! the command's own.
//!
//! - [`write_run_outputs`]: run a scenario and write its output set into a folder.
//! - [`build_summary`] and [`summary_json`]: the content of `summary.json` for a finished run.
//! - [`run_command`], [`demo`], [`sweep::sweep`], [`list`]: the commands.
//!
//! Exit codes ([`CliError::exit_code`]): 0 success, 1 a stated expectation failed (or the
//! simulation diverged), 2 a malformed or invalid scenario, a missing file, an unwritable
//! output, an output folder holding other files, or bad arguments. Output directories are
//! written beside the target and renamed into place at the end, so a failed run never leaves a
//! half-written directory, and never over files footwork did not write ([`output`]).

#![warn(missing_docs)]

pub mod output;
mod plot;
mod report;
pub mod summary;
pub mod sweep;

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use footwork_scenes::{Observer, RunReport, Scenario, ScenarioError};
use rayon::prelude::*;

use crate::output::StagedDir;
use crate::report::{Animation, IndexEntry};
pub use crate::summary::Summary;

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
    /// The output folder holds files footwork did not write (exit 2); nothing was written.
    OutputInTheWay(String),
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

    /// The process exit code of this failure: 1 for a failed run, 2 for everything else.
    pub fn exit_code(&self) -> u8 {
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
            CliError::OutputInTheWay(m) => write!(f, "{m}"),
            CliError::Failed(m) => write!(f, "{m}"),
        }
    }
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::Scenario(e)
    }
}

/// `footwork list`: prints the built-in scenarios with their descriptions.
pub fn list() -> Result<(), CliError> {
    for name in footwork_scenes::builtin_names() {
        let description = footwork_scenes::builtin(name)
            .map(|s| s.description)
            .unwrap_or_else(|e| format!("(invalid: {e})"));
        println!("{name:<14} {description}");
    }
    Ok(())
}

/// Loads a built-in by name, or a scenario file by path.
pub fn load_scenario(name_or_path: &str) -> Result<Scenario, CliError> {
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

/// Options of a run's output set (the defaults are those of `footwork run`).
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct RunOptions {}

/// What a finished run measured, returned by [`write_run_outputs`].
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The scenes runner's report.
    pub report: RunReport,
    /// The content of `summary.json`.
    pub summary: Summary,
    /// The folder the outputs were written into.
    pub dir: PathBuf,
}

/// Everything a run writes, in memory.
struct RunOutput {
    report: RunReport,
    summary: Summary,
    files: Vec<(String, Vec<u8>)>,
}

/// Forwards every frame to the recorders and then to the caller's observer.
struct Observers<'a> {
    recorders: Recorders,
    extra: &'a mut dyn Observer,
}

impl Observer for Observers<'_> {
    fn on_frame(&mut self, world: &footwork_core::World) {
        self.recorders.on_frame(world);
        self.extra.on_frame(world);
    }
}

/// Name suffix of character `index`'s files: none for the first, `-NAME` for the others.
fn character_suffix(index: usize, name: &str) -> String {
    if index == 0 {
        String::new()
    } else {
        format!("-{}", file_safe(name))
    }
}

/// The files a run writes for `report` with `options`, sorted (relative paths).
fn output_files(report: &RunReport, plots: &[report::Plot], _options: &RunOptions) -> Vec<String> {
    let mut files = Vec::new();
    for (i, c) in report.characters.iter().enumerate() {
        let suffix = character_suffix(i, &c.name);
        files.push(format!("trajectory{suffix}.csv"));
        files.push(format!("animation{suffix}.bvh"));
        files.push(format!("animation{suffix}.glb"));
    }
    for p in plots {
        files.push(format!("plots/{}.svg", p.stem));
        files.push(format!("plots/{}.png", p.stem));
    }
    files.push("summary.json".into());
    files.push("report.html".into());
    files.sort();
    files
}

/// The content of `summary.json` for a finished run of `scenario` that took `wall_time_s`
/// wall-clock seconds, listing the files [`write_run_outputs`] writes with `options`.
pub fn build_summary(
    scenario: &Scenario,
    report: &RunReport,
    wall_time_s: f64,
    options: &RunOptions,
) -> Summary {
    let files = output_files(report, &report::plots(report), options);
    Summary::new(
        report,
        &scenario.description,
        &scenario.source_name,
        wall_time_s,
        files,
    )
}

/// `summary.json`'s text: the summary as pretty-printed JSON.
pub fn summary_json(summary: &Summary) -> String {
    // A struct of strings, numbers, options and vectors always serializes.
    serde_json::to_string_pretty(summary).unwrap_or_default()
}

/// Runs `scenario` and writes its output set into `out` (refused with
/// [`CliError::OutputInTheWay`] when the folder holds files footwork did not write, see
/// [`output`]), calling `observer` with the world at every recorded frame.
pub fn write_run_outputs_observed(
    scenario: &Scenario,
    out: &Path,
    options: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, CliError> {
    let mut staged = StagedDir::create(out)?;
    let output = render(scenario, options, observer)?;
    for (name, bytes) in &output.files {
        staged.write(name, bytes)?;
    }
    let dir = staged.commit()?;
    Ok(RunOutcome {
        report: output.report,
        summary: output.summary,
        dir,
    })
}

/// Runs `scenario` and writes its output set into `out`; returns what it measured. A run
/// whose expectations fail is still written (check `outcome.report.passed()`).
pub fn write_run_outputs(
    scenario: &Scenario,
    out: &Path,
    options: &RunOptions,
) -> Result<RunOutcome, CliError> {
    write_run_outputs_observed(scenario, out, options, &mut footwork_scenes::NoObserver)
}

/// Runs a scenario and renders every output file (nothing is written yet).
fn render(
    scenario: &Scenario,
    options: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutput, CliError> {
    let scene = scenario.build()?;
    let mut observers = Observers {
        recorders: Recorders {
            stride: scene.output_stride,
            ids: scene.characters.iter().map(|c| c.id).collect(),
            recorders: Vec::new(),
            error: None,
        },
        extra: observer,
    };
    let geometry = footwork_anim::WorldGeometry::from_world(&scene.world);
    let started = Instant::now();
    let report = footwork_scenes::run_scene(scene, &mut observers);
    let wall_time_s = started.elapsed().as_secs_f64();
    let recorders = observers.recorders;
    let export_failed =
        |e: String| CliError::Failed(format!("animation export failed, nothing written: {e}"));
    if let Some(e) = recorders.error {
        return Err(export_failed(e));
    }

    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut glbs: Vec<(usize, String)> = Vec::new();
    for (i, recorder) in recorders.recorders.into_iter().enumerate() {
        let recording = recorder.finish();
        let suffix = character_suffix(i, &report.characters[i].name);
        files.push((
            format!("trajectory{suffix}.csv"),
            footwork_anim::to_csv(&recording).into_bytes(),
        ));
        let bvh = footwork_anim::to_bvh(&recording, footwork_anim::BvhOptions::default())
            .map_err(|e| export_failed(format!("BVH: {e}")))?;
        files.push((format!("animation{suffix}.bvh"), bvh.into_bytes()));
        let glb = footwork_anim::to_glb(&recording, &geometry)
            .map_err(|e| export_failed(format!("GLB: {e}")))?;
        glbs.push((i, format!("animation{suffix}.glb")));
        files.push((format!("animation{suffix}.glb"), glb));
    }
    let plots = report::plots(&report);
    for p in &plots {
        files.push((format!("plots/{}.svg", p.stem), p.svg.clone().into_bytes()));
        let png = plot::svg_to_png(&p.svg)
            .map_err(|e| CliError::Failed(format!("plot {}: {e}", p.stem)))?;
        files.push((format!("plots/{}.png", p.stem), png));
    }
    let summary = Summary::new(
        &report,
        &scenario.description,
        &scenario.source_name,
        wall_time_s,
        output_files(&report, &plots, options),
    );
    let animations: Vec<Animation> = glbs
        .iter()
        .map(|(i, file)| Animation {
            character: &report.characters[*i].name,
            file: file.clone(),
            glb: &files
                .iter()
                .find(|(n, _)| n == file)
                .expect("the GLB was just added")
                .1,
        })
        .collect();
    let html = report::report_html(&summary, &plots, &animations, None);
    drop(animations);
    files.push(("summary.json".into(), summary_json(&summary).into_bytes()));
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

/// `footwork run`: runs one scenario into `out` (default `out/NAME`) and prints its result.
pub fn run_command(name_or_path: &str, out: Option<PathBuf>) -> Result<(), CliError> {
    let scenario = load_scenario(name_or_path)?;
    let target = out.unwrap_or_else(|| PathBuf::from("out").join(file_safe(&scenario.name)));
    let outcome = write_run_outputs(&scenario, &target, &RunOptions::default())?;
    let (s, dir) = (&outcome.summary, &outcome.dir);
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
    match failure_message(&outcome.report) {
        Some(m) => Err(CliError::Failed(m)),
        None => Ok(()),
    }
}

/// `footwork demo`: every built-in into `out` with an index.html.
pub fn demo(out: &Path) -> Result<(), CliError> {
    let mut staged = StagedDir::create(out)?;
    let names = footwork_scenes::builtin_names();
    let outputs: Vec<Result<RunOutput, CliError>> = names
        .par_iter()
        .map(|name| {
            render(
                &footwork_scenes::builtin(name)?,
                &RunOptions::default(),
                &mut footwork_scenes::NoObserver,
            )
        })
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
