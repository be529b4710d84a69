//! `footwork sweep`: how hard a push the character survives, per direction, from standing and
//! from walking. Every (mode, direction, push time, impulse) case is its own scenario, run on
//! all cores. Walking is pushed at several times spread over one stride (two steps), since
//! what a push does depends on which foot is down; a direction's walking limit is the
//! smallest over those times (the weakest moment of the gait), and the largest is reported
//! too. The largest impulse recovered (every smaller one recovered too) is reported as a
//! table, `sweep.json`, `sweep.csv` and a polar plot (SVG and PNG).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;

use footwork_core::glam::DVec3;
use footwork_core::{
    CharacterInit, CharacterParams, Command, ParamError, Push, SimError, World, WorldParams,
};
use footwork_scenes::scene::{WorldExpectations, MAX_DURATION_S};
use footwork_scenes::{Expectations, Scene, SceneCharacter, TimedCommand};

use footwork_output::output::StagedDir;
use footwork_output::plot::{svg_to_png, Series};
use footwork_output::Progress;

use crate::CliError;

/// Options of `footwork sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Output directory.
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Number of push directions, evenly spaced around the character.
    #[arg(long, default_value_t = 8)]
    pub directions: u32,
    /// Largest impulse tried, N s (above what the default character recovers from in every
    /// direction, so each limit is measured rather than the top of the grid).
    #[arg(long, default_value_t = 400.0)]
    pub max_impulse_n_s: f64,
    /// Impulse increment, N s.
    #[arg(long, default_value_t = 10.0)]
    pub impulse_step_n_s: f64,
    /// Push duration, s (the force is impulse / duration).
    #[arg(long, default_value_t = 0.1)]
    pub push_duration_s: f64,
    /// Walking speed of the walking mode, m/s.
    #[arg(long, default_value_t = 1.0)]
    pub walk_speed_mps: f64,
    /// Push times of the walking mode, spread evenly over one stride (two steps of the steady
    /// gait at the walking speed) from 3 s on.
    #[arg(long, default_value_t = 6)]
    pub walk_push_times: u32,
    /// Simulated time after the push in which the character must not fall, s.
    #[arg(long, default_value_t = 4.0)]
    pub settle_after_push_s: f64,
    /// Cap on any leg force, body weights (default: the core's, 10). The limits depend on it:
    /// a push along a stance leg is held by the leg up to the cap.
    #[arg(long)]
    pub max_leg_force_body_weights: Option<f64>,
}

impl SweepArgs {
    /// The leg force cap the sweep's character uses, body weights.
    pub fn leg_force_cap(&self) -> f64 {
        self.max_leg_force_body_weights
            .unwrap_or(footwork_core::CharacterParams::default().max_leg_force_body_weights)
    }
}

/// One simulated case.
#[derive(Debug, Clone, Serialize)]
pub struct SweepCase {
    /// `standing` or `walking`.
    pub mode: &'static str,
    /// Push direction relative to the character's heading (0 = forward, 90 = its left), deg.
    pub direction_deg: f64,
    /// When the push starts, s.
    pub push_start_s: f64,
    /// Impulse magnitude, N s.
    pub impulse_n_s: f64,
    /// Whether it stayed up.
    pub recovered: bool,
    /// Fall time, s.
    pub fall_time_s: Option<f64>,
    /// Steps taken.
    pub steps: u32,
    /// Recovery time after the push, s.
    pub recovery_time_s: Option<f64>,
}

/// The largest impulse survived in one direction, at every push time.
#[derive(Debug, Clone, Serialize)]
pub struct SweepLimit {
    /// `standing` or `walking`.
    pub mode: &'static str,
    /// Direction, deg.
    pub direction_deg: f64,
    /// Largest impulse such that it and every smaller one tried were recovered from at every
    /// push time, N s (the smallest of the per-time limits).
    pub max_recovered_impulse_n_s: f64,
    /// Every impulse tried was recovered from at every push time: the limit is at least the
    /// largest tried.
    pub at_top_of_grid: bool,
    /// The largest of the per-time limits, N s (the strongest moment of the gait).
    pub best_push_time_limit_n_s: f64,
    /// The limit at each push time.
    pub push_times: Vec<PushTimeLimit>,
}

/// The limit of one direction at one push time.
#[derive(Debug, Clone, Serialize)]
pub struct PushTimeLimit {
    /// When the push starts, s.
    pub push_start_s: f64,
    /// Largest impulse such that it and every smaller one tried were recovered from, N s.
    pub max_recovered_impulse_n_s: f64,
    /// Every impulse tried was recovered from.
    pub at_top_of_grid: bool,
}

/// `sweep.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepResult {
    /// Push duration, s.
    pub push_duration_s: f64,
    /// Leg force cap of the character, body weights.
    pub max_leg_force_body_weights: f64,
    /// Largest impulse tried, N s.
    pub max_impulse_n_s: f64,
    /// Every case.
    pub cases: Vec<SweepCase>,
    /// The limits per mode and direction.
    pub limits: Vec<SweepLimit>,
}

/// The push start times of a mode, s: 1 s standing; walking, `walk_push_times` times over
/// one stride from 3 s (by then the gait is in its steady cycle).
fn push_times(mode: &str, a: &SweepArgs) -> Vec<f64> {
    if mode != "walking" {
        return vec![1.0];
    }
    // Two steps of the steady gait at the walking speed (Alexander's law, as the core times
    // them).
    let leg_m = footwork_core::CharacterParams::default().leg_rest_length_m;
    let stride_s = 2.0
        * footwork_core::planner::steady_step_duration_s(
            a.walk_speed_mps,
            leg_m,
            footwork_core::GRAVITY_MPS2,
        );
    let n = a.walk_push_times;
    (0..n)
        .map(|k| 3.0 + stride_s * k as f64 / n as f64)
        .collect()
}

/// The scene of one case, built as values: the default character (with the sweep's leg force
/// cap) on flat ground, standing or walking +Z, pushed once at `push_start_s` with
/// `impulse_n_s` toward `direction_rad` (from its heading toward +X), then left to settle.
/// Every value is checked by the core; an error names the option it comes from.
fn case_scene(
    mode: &str,
    direction_rad: f64,
    push_start_s: f64,
    impulse_n_s: f64,
    a: &SweepArgs,
) -> Result<Scene, CliError> {
    let duration_s = push_start_s + a.push_duration_s + a.settle_after_push_s;
    if !(duration_s.is_finite() && duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
        return Err(CliError::usage(format!(
            "--push-duration-s + --settle-after-push-s = {}: allowed a case of at most {MAX_DURATION_S} s",
            a.push_duration_s + a.settle_after_push_s
        )));
    }
    // Heading 0 faces +Z; the direction is measured from the heading toward +X.
    let force = impulse_n_s / a.push_duration_s;
    let force_n = DVec3::new(
        force * direction_rad.sin(),
        0.0,
        force * direction_rad.cos(),
    );
    let command = if mode == "walking" {
        Command::Velocity {
            velocity_mps: DVec3::new(0.0, 0.0, a.walk_speed_mps),
        }
    } else {
        Command::Stand
    };
    let params = CharacterParams {
        max_leg_force_body_weights: a.leg_force_cap(),
        ..CharacterParams::default()
    };
    let push = Push {
        force_n,
        start_s: push_start_s,
        duration_s: a.push_duration_s,
        point_body_m: DVec3::ZERO,
    };
    let mut world = World::new(WorldParams::default()).map_err(option_error)?;
    let id = world
        .add_character(params, CharacterInit::default())
        .map_err(option_error)?;
    world
        .set_command(id, command.clone())
        .map_err(sim_option_error)?;
    world.add_push(id, push).map_err(sim_option_error)?;
    Ok(Scene {
        name: "sweep".to_string(),
        description: String::new(),
        world,
        characters: vec![SceneCharacter {
            name: "subject".to_string(),
            id,
            commands: vec![TimedCommand { at_s: 0.0, command }],
            pushes: vec![push],
            expectations: Expectations::unchecked(duration_s),
        }],
        duration_s,
        output_stride: 10,
        world_expectations: WorldExpectations::default(),
    })
}

/// A core parameter error of a case, named by the option it comes from.
fn option_error(e: ParamError) -> CliError {
    let option = match e.field.as_str() {
        "character.max_leg_force_body_weights" => "--max-leg-force-body-weights",
        f if f.starts_with("push.duration_s") => "--push-duration-s",
        f if f.starts_with("push.force_n") => "--max-impulse-n-s / --push-duration-s",
        f if f.starts_with("command.velocity_mps") => "--walk-speed-mps",
        _ => "an option",
    };
    CliError::usage(format!(
        "{option} gives {} = {}: allowed {}",
        e.field, e.value, e.allowed
    ))
}

/// [`option_error`] of a simulation error (a parameter error, or the core's message).
fn sim_option_error(e: SimError) -> CliError {
    match e {
        SimError::Param(p) => option_error(p),
        other => CliError::usage(format!("sweep case: {other}")),
    }
}

/// Runs the sweep and writes its outputs.
pub fn sweep(a: &SweepArgs) -> Result<(), CliError> {
    if a.directions == 0 || a.directions > 360 {
        return Err(CliError::usage(format!(
            "--directions = {}: allowed 1 to 360",
            a.directions
        )));
    }
    if a.walk_push_times == 0 || a.walk_push_times > 100 {
        return Err(CliError::usage(format!(
            "--walk-push-times = {}: allowed 1 to 100",
            a.walk_push_times
        )));
    }
    if !(a.push_duration_s.is_finite() && a.push_duration_s > 0.0) {
        return Err(CliError::usage(format!(
            "--push-duration-s = {}: allowed a finite number > 0",
            a.push_duration_s
        )));
    }
    if !(a.impulse_step_n_s.is_finite() && a.impulse_step_n_s > 0.0) {
        return Err(CliError::usage(format!(
            "--impulse-step-n-s = {}: allowed a finite number > 0",
            a.impulse_step_n_s
        )));
    }
    if !(a.max_impulse_n_s.is_finite()
        && a.max_impulse_n_s >= a.impulse_step_n_s
        && a.max_impulse_n_s / a.impulse_step_n_s <= 1000.0)
    {
        return Err(CliError::usage(format!(
            "--max-impulse-n-s = {}: allowed a finite number from the step ({}) to 1000 steps",
            a.max_impulse_n_s, a.impulse_step_n_s
        )));
    }
    let magnitudes: Vec<f64> = (1..=((a.max_impulse_n_s / a.impulse_step_n_s + 1e-9).floor()
        as usize))
        .map(|k| k as f64 * a.impulse_step_n_s)
        .collect();
    let mut jobs = Vec::new();
    for mode in ["standing", "walking"] {
        for d in 0..a.directions {
            let deg = 360.0 * d as f64 / a.directions as f64;
            for t in push_times(mode, a) {
                for &m in &magnitudes {
                    jobs.push((mode, deg, t, m));
                }
            }
        }
    }
    // Check the largest case first: bad options become one clear error, not one per case.
    let last = *magnitudes.last().unwrap_or(&a.impulse_step_n_s);
    case_scene("walking", 0.0, 3.0, last, a)?;
    let staged = StagedDir::create(&a.out)?;
    // One bar over every case's simulated time (each runs to its push, the push, and the
    // settling time after it).
    let case_duration_s =
        |push_start_s: f64| push_start_s + a.push_duration_s + a.settle_after_push_s;
    let progress = Progress::new(jobs.iter().map(|j| case_duration_s(j.2)).sum());
    let cases: Vec<Result<SweepCase, CliError>> = jobs
        .par_iter()
        .map(|&(mode, deg, push_start_s, impulse)| {
            let scene = case_scene(mode, deg.to_radians(), push_start_s, impulse, a)?;
            let report = footwork_scenes::run_scene(scene, &mut footwork_scenes::NoObserver);
            progress.advance(case_duration_s(push_start_s));
            let c = &report.characters[0];
            Ok(SweepCase {
                mode,
                direction_deg: deg,
                push_start_s,
                impulse_n_s: impulse,
                recovered: !c.fell && report.error.is_none(),
                fall_time_s: c.fall_time_s,
                steps: c.steps,
                recovery_time_s: c.pushes.first().and_then(|p| p.recovery_time_s),
            })
        })
        .collect();
    progress.finish();
    let cases: Vec<SweepCase> = cases.into_iter().collect::<Result<_, _>>()?;

    let mut limits = Vec::new();
    for mode in ["standing", "walking"] {
        for d in 0..a.directions {
            let deg = 360.0 * d as f64 / a.directions as f64;
            let per_time: Vec<PushTimeLimit> = push_times(mode, a)
                .into_iter()
                .map(|t| {
                    // The cases of this time, by increasing impulse (the job order).
                    let these: Vec<&SweepCase> = cases
                        .iter()
                        .filter(|c| c.mode == mode && c.direction_deg == deg)
                        .filter(|c| c.push_start_s == t)
                        .collect();
                    PushTimeLimit {
                        push_start_s: t,
                        max_recovered_impulse_n_s: these
                            .iter()
                            .take_while(|c| c.recovered)
                            .map(|c| c.impulse_n_s)
                            .fold(0.0, f64::max),
                        at_top_of_grid: these.iter().all(|c| c.recovered),
                    }
                })
                .collect();
            let values = per_time.iter().map(|l| l.max_recovered_impulse_n_s);
            limits.push(SweepLimit {
                mode,
                direction_deg: deg,
                max_recovered_impulse_n_s: values.clone().fold(f64::INFINITY, f64::min),
                at_top_of_grid: per_time.iter().all(|l| l.at_top_of_grid),
                best_push_time_limit_n_s: values.fold(0.0, f64::max),
                push_times: per_time,
            });
        }
    }
    let result = SweepResult {
        push_duration_s: a.push_duration_s,
        max_leg_force_body_weights: a.leg_force_cap(),
        max_impulse_n_s: magnitudes.last().copied().unwrap_or(0.0),
        cases,
        limits,
    };

    // Table.
    let mut table = String::new();
    let _ = writeln!(
        table,
        "largest impulse recovered (N s), push of {} s, leg force cap {} body weights",
        a.push_duration_s, result.max_leg_force_body_weights
    );
    let _ = writeln!(
        table,
        "{:>10} {:>10} {:>10} {:>10}",
        "dir (deg)", "standing", "walking", "(best)"
    );
    for d in 0..a.directions as usize {
        let s = &result.limits[d];
        let w = &result.limits[a.directions as usize + d];
        let cell = |l: &SweepLimit| {
            format!(
                "{}{:.1}",
                if l.at_top_of_grid { ">=" } else { "" },
                l.max_recovered_impulse_n_s
            )
        };
        let best = |l: &SweepLimit| {
            let top = l.push_times.iter().any(|p| {
                p.at_top_of_grid && p.max_recovered_impulse_n_s == l.best_push_time_limit_n_s
            });
            format!(
                "{}{:.1}",
                if top { ">=" } else { "" },
                l.best_push_time_limit_n_s
            )
        };
        let _ = writeln!(
            table,
            "{:>10.1} {:>10} {:>10} {:>10}",
            s.direction_deg,
            cell(s),
            cell(w),
            best(w)
        );
    }
    let _ = writeln!(
        table,
        "walking: the weakest of {} push times over one stride; (best): the strongest",
        a.walk_push_times
    );
    if result.limits.iter().any(|l| l.at_top_of_grid) {
        let _ = writeln!(
            table,
            ">= : every impulse tried was recovered from (raise --max-impulse-n-s)"
        );
    }
    {
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), "{table}");
    }

    let curve = |mode: &str, best: bool| -> Vec<(f64, f64)> {
        result
            .limits
            .iter()
            .filter(|l| l.mode == mode)
            .map(|l| {
                let v = if best {
                    l.best_push_time_limit_n_s
                } else {
                    l.max_recovered_impulse_n_s
                };
                (l.direction_deg.to_radians(), v)
            })
            .collect()
    };
    let series = vec![
        Series::line("standing", curve("standing", false), 0),
        Series::line("walking (weakest push time)", curve("walking", false), 1),
        Series::line("walking (strongest push time)", curve("walking", true), 2),
    ];
    let svg = footwork_output::sweep_polar_svg(
        &format!(
            "Largest push recovered ({} s push, cap {} BW)",
            a.push_duration_s, result.max_leg_force_body_weights
        ),
        &series,
    );
    let png = svg_to_png(&svg).map_err(|e| CliError::Failed(format!("polar plot: {e}")))?;
    let mut csv = String::from(
        "mode,direction_deg,push_start_s,impulse_n_s,recovered,fall_time_s,steps,recovery_time_s\n",
    );
    for c in &result.cases {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            c.mode,
            c.direction_deg,
            c.push_start_s,
            c.impulse_n_s,
            c.recovered,
            c.fall_time_s.map_or(String::new(), |t| t.to_string()),
            c.steps,
            c.recovery_time_s.map_or(String::new(), |t| t.to_string())
        );
    }
    staged.write(
        "sweep.json",
        serde_json::to_string_pretty(&result).map_err(|e| CliError::Failed(e.to_string()))?,
    )?;
    staged.write("sweep.csv", csv)?;
    staged.write("table.txt", &table)?;
    staged.write("polar.svg", svg)?;
    staged.write("polar.png", png)?;
    let dir = staged.commit()?;
    crate::say!("-> {}", dir.join("polar.svg").display());
    Ok(())
}
