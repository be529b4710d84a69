//! `summary.json`: what a run measured, for people and scripts. Every field is documented in
//! `docs/summary-json.md` (a test checks that the document lists every field written here).

use footwork_scenes::{CharacterMetrics, ExpectationResult, RunReport};
use serde::Serialize;

/// Version of the summary format; bumped when a field changes meaning or is removed.
pub const SUMMARY_VERSION: u32 = 1;

/// The whole `summary.json`. The top-level metrics are those of the first character (the
/// primary one); `characters` has every character's.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Version of this format.
    pub summary_version: u32,
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// Where the scenario came from (`builtin:NAME` or a file path).
    pub source: String,
    /// True when the run finished and every expectation held.
    pub passed: bool,
    /// Why the simulation stopped early, if it did.
    pub error: Option<String>,
    /// Fixed time step, s.
    pub dt_s: f64,
    /// Steps simulated.
    pub steps_simulated: u64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the simulation and measurements, s.
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
    /// Primary character fell.
    pub fell: bool,
    /// Primary character's fall time, s.
    pub fall_time_s: Option<f64>,
    /// Primary character's touchdowns.
    pub steps: u32,
    /// Primary character's slips.
    pub slips: u32,
    /// Primary character's net horizontal distance, m.
    pub distance_m: f64,
    /// Primary character's path length over simulated time, m/s.
    pub mean_speed_mps: f64,
    /// Primary character's recovery time after each push, s (null: not recovered).
    pub recovery_times_s: Vec<Option<f64>>,
    /// Every character's metrics.
    pub characters: Vec<CharacterMetrics>,
    /// Largest plank displacement from rest, m.
    pub max_plank_displacement_m: f64,
    /// Distance each box travelled, m.
    pub box_travel_m: Vec<f64>,
    /// Every checked expectation.
    pub expectations: Vec<ExpectationResult>,
    /// What the animation files hold.
    pub animation: AnimationSummary,
    /// Files written beside this summary (relative paths).
    pub files: Vec<String>,
}

/// The `animation` object of `summary.json`: how `animation.glb` and the BVH files were
/// exported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnimationSummary {
    /// Frame rate of the GLB and BVH, frames per second (`--fps`).
    pub fps: f64,
    /// How many characters (the first ones) are animated at most (`--animate`).
    pub animate_limit: usize,
    /// Names of the characters in `animation.glb` (and with a BVH each when `bvh`).
    pub animated_characters: Vec<String>,
    /// Whether one BVH per animated character was written (`--bvh`).
    pub bvh: bool,
    /// Length unit of the BVH files, `m` or `cm` (`--bvh-units`).
    pub bvh_units: &'static str,
    /// Rest pose of the exported skeletons, `t-pose` or `as-is` (`--rest-pose`).
    pub rest_pose: &'static str,
}

impl Summary {
    /// Builds the summary of a report.
    pub fn new(
        report: &RunReport,
        description: &str,
        source: &str,
        wall_time_s: f64,
        files: Vec<String>,
        animation: AnimationSummary,
    ) -> Self {
        let primary = report.characters.first();
        Self {
            summary_version: SUMMARY_VERSION,
            scenario: report.scenario.clone(),
            description: description.to_string(),
            source: source.to_string(),
            passed: report.passed(),
            error: report.error.clone(),
            dt_s: report.dt_s,
            steps_simulated: report.steps_simulated,
            sim_time_s: report.sim_time_s,
            wall_time_s,
            realtime_factor: if wall_time_s > 0.0 {
                report.sim_time_s / wall_time_s
            } else {
                0.0
            },
            fell: primary.is_some_and(|c| c.fell),
            fall_time_s: primary.and_then(|c| c.fall_time_s),
            steps: primary.map_or(0, |c| c.steps),
            slips: primary.map_or(0, |c| c.slips),
            distance_m: primary.map_or(0.0, |c| c.distance_m),
            mean_speed_mps: primary.map_or(0.0, |c| c.mean_speed_mps),
            recovery_times_s: primary.map_or_else(Vec::new, |c| {
                c.pushes.iter().map(|p| p.recovery_time_s).collect()
            }),
            characters: report.characters.clone(),
            max_plank_displacement_m: report.max_plank_displacement_m,
            box_travel_m: report.box_travel_m.clone(),
            expectations: report.expectations.clone(),
            animation,
            files,
        }
    }
}
