//! The `footwork` command as a library: the binary (`src/main.rs`) parses arguments and calls
//! these functions. A run's files, summary, plots and report are footwork-output's (the
//! Python package writes them through that library too, without this crate's command-line
//! parts); this crate adds the commands.
//!
//! - [`run_command`], [`demo`], [`sweep::sweep`], [`list`]: the commands.
//! - [`load_scenario`]: a built-in by name or a scenario file by path.
//!
//! Exit codes ([`CliError::exit_code`]): 0 success, 1 a stated expectation failed (or the
//! simulation diverged), 2 a malformed or invalid scenario, a missing file, an unwritable
//! output, an output folder holding other files, or bad arguments. Output directories are
//! written beside the target and renamed into place at the end, so a failed run never leaves a
//! half-written directory, and never over files footwork did not write
//! (`footwork_output::output`).

#![warn(missing_docs)]

/// `println!` for the command's report on standard output, ignoring write errors: the report
/// is for reading, the files are the product, so a closed pipe (`footwork list | head`) must
/// neither panic nor stop a run before it writes its files.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

pub mod sweep;

use std::path::{Path, PathBuf};

use footwork_output::output::StagedDir;
/// A failure of the command: footwork-output's errors (bad options, scenarios, files,
/// failed runs), with the exit code each maps to.
pub use footwork_output::OutputError as CliError;
pub use footwork_output::{
    build_summary, summary_json, write_run_outputs, write_run_outputs_observed, AnimationSummary,
    ExportSettings, Progress, RunOptions, RunOutcome, Summary, DEFAULT_ANIMATE, DEFAULT_FPS,
};
use footwork_output::{file_safe, render_run, scenario_duration_s, IndexEntry};
use footwork_scenes::{RunReport, Scenario};
use rayon::prelude::*;

/// `footwork list`: prints the built-in scenarios with their descriptions.
pub fn list() -> Result<(), CliError> {
    for name in footwork_scenes::builtin_names() {
        let description = footwork_scenes::builtin(name)
            .map(|s| s.description)
            .unwrap_or_else(|e| format!("(invalid: {e})"));
        say!("{name:<14} {description}");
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
pub fn run_command(
    name_or_path: &str,
    out: Option<PathBuf>,
    options: &RunOptions,
) -> Result<(), CliError> {
    options.export.check()?;
    let scenario = load_scenario(name_or_path)?;
    let target = out.unwrap_or_else(|| PathBuf::from("out").join(file_safe(&scenario.name)));
    let outcome = write_run_outputs(&scenario, &target, options)?;
    let (s, dir) = (&outcome.summary, &outcome.dir);
    say!(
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

/// `footwork demo`: every built-in into `out` with an index.html, on all cores.
pub fn demo(out: &Path, options: &RunOptions) -> Result<(), CliError> {
    options.export.check()?;
    let staged = StagedDir::create(out)?;
    let names = footwork_scenes::builtin_names();
    let scenarios: Vec<Scenario> = names
        .iter()
        .map(|name| footwork_scenes::builtin(name))
        .collect::<Result<_, _>>()?;
    // One bar over every scenario's simulated time.
    let progress = options
        .progress
        .then(|| Progress::new(scenarios.iter().map(scenario_duration_s).sum()));
    let outputs: Vec<Result<(RunReport, Summary), CliError>> = names
        .par_iter()
        .zip(&scenarios)
        .map(|(name, scenario)| {
            render_run(
                &staged,
                &format!("{name}/"),
                scenario,
                options,
                &mut footwork_scenes::NoObserver,
                progress.clone(),
            )
        })
        .collect();
    if let Some(p) = &progress {
        p.finish();
    }
    let mut entries = Vec::with_capacity(names.len());
    let mut failures = Vec::new();
    for (name, output) in names.iter().zip(outputs) {
        let (report, summary) = output?;
        say!(
            "{name:<14} {}",
            if report.passed() {
                "passed".to_string()
            } else {
                "FAILED".to_string()
            }
        );
        if let Some(m) = failure_message(&report) {
            failures.push(m);
        }
        entries.push(IndexEntry {
            name: name.to_string(),
            summary,
        });
    }
    staged.write("index.html", footwork_output::index_html(&entries))?;
    let dir = staged.commit()?;
    say!(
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
