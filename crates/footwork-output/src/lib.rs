//! # footwork-output
//!
//! A finished run's files, as the `footwork` command writes them and the Python package's
//! `RunResult.write()` too: a library with no command-line parts (no clap, no benchmarks).
//!
//! - [`write_run_outputs`]: run a scenario and write its output set into a folder
//!   (`trajectory.csv`, `animation.glb`, BVH, plots as SVG and PNG, `summary.json`,
//!   `report.html` with the 3D report player).
//! - [`build_summary`] and [`summary_json`]: the content of `summary.json` for a finished run.
//! - [`render_run`]: one run's output set into a staged folder under a prefix (the command's
//!   `demo` writes every built-in this way), [`index_html`] the index page over several.
//!
//! Output directories are written beside the target and renamed into place at the end, so a
//! failed run never leaves a half-written directory, and never over files footwork did not
//! write ([`output`]).

#![warn(missing_docs)]

pub mod character;
pub mod export;
pub mod output;
pub mod plot;
mod report;
pub mod summary;

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use footwork_scenes::{Observer, RunReport, Scenario, ScenarioError};

use crate::export::Exporter;
pub use crate::export::{ExportSettings, Progress, DEFAULT_ANIMATE, DEFAULT_FPS};
use crate::output::StagedDir;
use crate::report::Animation;
pub use crate::report::{index_html, sweep_polar_svg, IndexEntry};
pub use crate::summary::{AnimationSummary, Summary};

/// A failure to write a run's outputs, with the exit code the `footwork` command maps it to.
#[derive(Debug)]
pub enum OutputError {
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

impl OutputError {
    /// A usage error.
    pub fn usage(message: impl Into<String>) -> Self {
        OutputError::Usage(message.into())
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, action: &'static str, error: io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            action,
            error,
        }
    }

    /// The process exit code of this failure: 1 for a failed run, 2 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            OutputError::Failed(_) => 1,
            _ => 2,
        }
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::Usage(m) => write!(f, "{m}"),
            OutputError::Scenario(e) => write!(f, "{e}"),
            OutputError::Io {
                path,
                action,
                error,
            } => write!(f, "{action} `{}`: {error}", path.display()),
            OutputError::OutputInTheWay(m) => write!(f, "{m}"),
            OutputError::Failed(m) => write!(f, "{m}"),
        }
    }
}

impl From<ScenarioError> for OutputError {
    fn from(e: ScenarioError) -> Self {
        OutputError::Scenario(e)
    }
}

/// Options of a run's output set (the defaults are those of `footwork run`).
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct RunOptions {
    /// What the animation files hold (frame rate, animated characters, BVH, units, rest pose).
    pub export: ExportSettings,
    /// Show a progress bar on a terminal when the run takes more than about a second.
    pub progress: bool,
    /// The user's rig the animated characters are also written on (`--character`).
    pub character: Option<std::sync::Arc<character::CharacterRig>>,
}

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

/// Forwards every frame to the exporter and then to the caller's observer.
struct Observers<'a, 'b> {
    exporter: Exporter<'b>,
    character: Option<character::CharacterRecorder>,
    extra: &'a mut dyn Observer,
}

impl Observer for Observers<'_, '_> {
    fn on_frame(&mut self, world: &footwork_core::World) {
        self.exporter.on_frame(world);
        if let Some(c) = &mut self.character {
            c.on_frame(world);
        }
        self.extra.on_frame(world);
    }
}

/// Names of the characters the GLB animates: the first `--animate N`.
fn animated_names(report: &RunReport, options: &RunOptions) -> Vec<String> {
    report
        .characters
        .iter()
        .take(options.export.animate)
        .map(|c| c.name.clone())
        .collect()
}

/// The files a run writes for `report` with `options`, sorted (relative paths).
fn output_files(
    scenario: &Scenario,
    report: &RunReport,
    plots: &[report::Plot],
    options: &RunOptions,
) -> Vec<String> {
    let mut files = vec!["trajectory.csv".to_string()];
    let animated = animated_names(report, options);
    if !animated.is_empty() {
        files.push("animation.glb".into());
        if options.export.bvh {
            let names: Vec<&str> = animated.iter().map(String::as_str).collect();
            files.extend(export::bvh_file_names(&names));
        }
        files.extend(character::output_files(scenario, options, &animated));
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
    summary_with_plots(
        scenario,
        report,
        wall_time_s,
        options,
        &report::plots(report),
    )
}

/// [`build_summary`] of a run whose `plots` are already drawn.
fn summary_with_plots(
    scenario: &Scenario,
    report: &RunReport,
    wall_time_s: f64,
    options: &RunOptions,
    plots: &[report::Plot],
) -> Summary {
    let files = output_files(scenario, report, plots, options);
    let e = &options.export;
    let animation = AnimationSummary {
        fps: e.fps,
        animate_limit: e.animate,
        animated_characters: animated_names(report, options),
        bvh: e.bvh,
        bvh_units: e.bvh_units.name(),
        rest_pose: e.rest_pose.name(),
    };
    Summary::new(
        report,
        &scenario.description,
        &scenario.source_name,
        wall_time_s,
        files,
        animation,
    )
}

/// `summary.json`'s text: the summary as pretty-printed JSON.
pub fn summary_json(summary: &Summary) -> String {
    // A struct of strings, numbers, options and vectors always serializes.
    serde_json::to_string_pretty(summary).unwrap_or_default()
}

/// Runs `scenario` and writes its output set into `out` (refused with
/// [`OutputError::OutputInTheWay`] when the folder holds files footwork did not write, see
/// [`output`]), calling `observer` with the world at every recorded frame.
pub fn write_run_outputs_observed(
    scenario: &Scenario,
    out: &Path,
    options: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, OutputError> {
    options.export.check()?;
    let staged = StagedDir::create(out)?;
    let progress = options
        .progress
        .then(|| Progress::new(scenario_duration_s(scenario)));
    let (report, summary) = render_run(&staged, "", scenario, options, observer, progress)?;
    let dir = staged.commit()?;
    Ok(RunOutcome {
        report,
        summary,
        dir,
    })
}

/// Runs `scenario` and writes its output set into `out`; returns what it measured. A run
/// whose expectations fail is still written (check `outcome.report.passed()`).
pub fn write_run_outputs(
    scenario: &Scenario,
    out: &Path,
    options: &RunOptions,
) -> Result<RunOutcome, OutputError> {
    write_run_outputs_observed(scenario, out, options, &mut footwork_scenes::NoObserver)
}

/// Simulated seconds of a scenario (0 if it does not build; the run then reports why).
pub fn scenario_duration_s(scenario: &Scenario) -> f64 {
    scenario
        .build()
        .map_or(0.0, |s| s.step_count() as f64 * s.world.dt_s())
}

/// Largest GLB embedded in `report.html`, bytes; a larger one is linked instead.
const MAX_EMBEDDED_GLB_BYTES: u64 = 64 << 20;

/// Runs a scenario and writes every output file into `staged` under `prefix` (`""` or
/// `NAME/`); returns the runner's report and the summary it wrote.
pub fn render_run(
    staged: &StagedDir,
    prefix: &str,
    scenario: &Scenario,
    options: &RunOptions,
    observer: &mut dyn Observer,
    progress: Option<Progress>,
) -> Result<(RunReport, Summary), OutputError> {
    // The users' rigs, read before the run; they size their characters where the scenario
    // does not.
    let rigs = character::rigs_for(scenario, options)?;
    let sized;
    let scenario = if rigs.iter().any(Option::is_some) {
        sized = character::sized(scenario, &rigs);
        &sized
    } else {
        scenario
    };
    let scene = scenario.build()?;
    let characters: Vec<(usize, String)> = scene
        .characters
        .iter()
        .map(|c| (c.id, c.name.clone()))
        .collect();
    let geometry = footwork_anim::WorldGeometry::from_world(&scene.world);
    let terrain = geometry.terrain.clone();
    let duration_s = scene.step_count() as f64 * scene.world.dt_s();
    let animate = options.export.animate.min(characters.len());
    let character = character::CharacterRecorder::new(&characters[..animate], &rigs);
    let mut observers = Observers {
        character,
        exporter: Exporter::new(
            staged,
            prefix,
            options.export.clone(),
            characters,
            geometry,
            duration_s,
            progress,
        ),
        extra: observer,
    };
    let started = Instant::now();
    // Traces only for the characters the plots draw: a crowd's memory stays per character.
    let report =
        footwork_scenes::run_scene_tracing(scene, &mut observers, report::PLOTTED_CHARACTERS);
    let wall_time_s = started.elapsed().as_secs_f64();
    let animated = observers.exporter.finish()?;
    if let Some(c) = observers.character {
        if !animated.is_empty() {
            c.finish(staged, prefix, options.export.fps, &terrain)?;
        }
    }

    let plots = report::plots(&report);
    for p in &plots {
        staged.write(&format!("{prefix}plots/{}.svg", p.stem), &p.svg)?;
        let png = plot::svg_to_png(&p.svg)
            .map_err(|e| OutputError::Failed(format!("plot {}: {e}", p.stem)))?;
        staged.write(&format!("{prefix}plots/{}.png", p.stem), png)?;
    }
    let summary = summary_with_plots(scenario, &report, wall_time_s, options, &plots);
    debug_assert_eq!(summary.animation.animated_characters, animated);
    let glb_name = format!("{prefix}animation.glb");
    let glb = if animated.is_empty() {
        None
    } else if staged.size(&glb_name)? <= MAX_EMBEDDED_GLB_BYTES {
        Some(staged.read(&glb_name)?)
    } else {
        None
    };
    let animation = glb.as_deref().map(|glb| Animation {
        characters: &animated,
        total_characters: report.characters.len(),
        file: "animation.glb".into(),
        glb,
    });
    let note = if animated.is_empty() {
        Some("No character is animated (--animate 0).".to_string())
    } else if glb.is_none() {
        Some(format!(
            "The animation of {} characters is too large to embed in this page: open animation.glb beside it.",
            animated.len()
        ))
    } else {
        None
    };
    let html = report::report_html(&summary, &plots, animation.as_ref(), note.as_deref());
    staged.write(
        &format!("{prefix}summary.json"),
        summary_json(&summary).into_bytes(),
    )?;
    staged.write(&format!("{prefix}report.html"), html.into_bytes())?;
    Ok((report, summary))
}

/// `name` with every character but ASCII letters, digits, `-` and `_` replaced by `_`.
pub fn file_safe(name: &str) -> String {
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
