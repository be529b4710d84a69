//! The runner: steps a [`Scene`] and reports what happened. Its parts, one module each:
//!
//! - the command schedule ([`CommandSchedule`], shared with every other host): the timed
//!   commands handed to the world as their times come;
//! - `metrics`: steps, slips, falls, distances, speeds and heights of each character, its
//!   trace and footprints, the planks' displacement and the boxes' travel;
//! - `recovery`: every push, scheduled or random, and how long the character took to recover;
//! - `expectations`: the checks the scenario states, on the finished run's metrics.

mod expectations;
mod metrics;
mod recovery;

use footwork_core::glam::DVec3;
use footwork_core::{FootstepKind, World};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::scene::{Scenario, Scene};
use crate::schedule::CommandSchedule;
use metrics::{MotionStats, WorldTrace};
use recovery::PushRecovery;

/// Horizontal speed below which a standing character counts as still, m/s.
pub const STILL_SPEED_MPS: f64 = 0.05;
/// A walking character has recovered when its velocity, averaged over this window, is back
/// within [`WALK_RECOVERY_TOLERANCE_MPS`] of the commanded velocity, s.
pub const WALK_RECOVERY_WINDOW_S: f64 = 0.5;
/// See [`WALK_RECOVERY_WINDOW_S`], m/s.
pub const WALK_RECOVERY_TOLERANCE_MPS: f64 = 0.2;

/// Sees the world while a scene runs.
pub trait Observer {
    /// Called with the world at time 0 and after every `output_stride`-th step (and after the
    /// last step).
    fn on_frame(&mut self, world: &World);
}

/// An observer that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn on_frame(&mut self, _world: &World) {}
}

impl<F: FnMut(&World)> Observer for F {
    fn on_frame(&mut self, world: &World) {
        self(world)
    }
}

/// One push the character received and how it recovered.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PushRecord {
    /// `scheduled` (from the scenario's pushes) or `random` (from the random push generator).
    pub source: &'static str,
    /// Start of the push, s.
    pub start_s: f64,
    /// End of the push, s.
    pub end_s: f64,
    /// Impulse delivered `[x, y, z]`, N s.
    pub impulse_n_s: [f64; 3],
    /// Magnitude of the impulse, N s.
    pub impulse_magnitude_n_s: f64,
    /// Time from the end of the push until the character stood still again (Stand command) or
    /// walked at its commanded velocity again (walking), s; `None` if it never did or fell.
    pub recovery_time_s: Option<f64>,
}

/// What was measured of one character.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CharacterMetrics {
    /// Character name.
    pub name: String,
    /// Whether it fell.
    pub fell: bool,
    /// Time of the fall, s.
    pub fall_time_s: Option<f64>,
    /// Touchdowns.
    pub steps: u32,
    /// Slips (a stance foot starting to slide).
    pub slips: u32,
    /// Total distance the stance feet slid, m.
    pub slip_distance_m: f64,
    /// Net horizontal distance of the CoM from its start, m.
    pub distance_m: f64,
    /// Horizontal length of the CoM's path, m.
    pub path_length_m: f64,
    /// Path length over simulated time, m/s.
    pub mean_speed_mps: f64,
    /// Mean horizontal speed after the settle time, m/s.
    pub cruise_speed_mps: f64,
    /// Standard deviation of the horizontal speed after the settle time, m/s.
    pub cruise_speed_std_mps: f64,
    /// Standard deviation, over the steps after the settle time, of the mean horizontal speed
    /// between consecutive touchdowns, m/s: the step-to-step speeding up and slowing down
    /// (the pendulum's swing within one step does not count). 0 with fewer than two steps.
    pub step_speed_std_mps: f64,
    /// The settle time the cruise statistics start at, s.
    pub settle_s: f64,
    /// Whether the path's goal was reached.
    pub goal_reached: bool,
    /// Largest leg force, body weights.
    pub peak_leg_force_body_weights: f64,
    /// Lowest and highest CoM height above the terrain under it, m.
    pub com_height_range_m: [f64; 2],
    /// Leg lengths at the end as fractions of rest (left, right).
    pub final_leg_length_fraction: [f64; 2],
    /// Final CoM position `[x, y, z]`, m.
    pub final_position_m: [f64; 3],
    /// Every push, scheduled or random, in time order.
    pub pushes: Vec<PushRecord>,
    /// The share of the simulated steps it spent in each gait.
    pub gait_share: GaitShare,
}

/// The share of a run's steps a character spent in each gait (`footwork_core::Gait`, the gait
/// after each step): fractions from 0 to 1 that add up to 1, or all 0 when no step was
/// simulated. With a fixed time step it is also the share of the simulated time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct GaitShare {
    /// Share of the steps standing (no speed commanded).
    pub standing: f64,
    /// Share of the steps walking.
    pub walking: f64,
    /// Share of the steps running.
    pub running: f64,
}

/// A touchdown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Footprint {
    /// Time, s.
    pub time_s: f64,
    /// `left` or `right`.
    pub foot: &'static str,
    /// Contact point `[x, y, z]`, m.
    pub pos_m: [f64; 3],
    /// On a plank (true) or the ground.
    pub on_plank: bool,
}

/// Time series of one character, sampled every `output_stride` steps.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CharacterTrace {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// CoM position, m.
    pub com_m: Vec<[f64; 3]>,
    /// Horizontal CoM speed, m/s.
    pub speed_mps: Vec<f64>,
    /// CoM height above the terrain under it, m.
    pub com_height_m: Vec<f64>,
    /// Hip-to-foot lengths (left, right), m.
    pub leg_length_m: Vec<[f64; 2]>,
    /// Knee bend of a two-segment leg of half the rest length each (0 = straight), degrees.
    pub knee_bend_deg: Vec<[f64; 2]>,
    /// Whether each foot is in stance (left, right).
    pub stance: Vec<[bool; 2]>,
    /// Every touchdown (not sampled: all of them).
    pub footprints: Vec<Footprint>,
}

/// One checked expectation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpectationResult {
    /// The character it is about, or `None` for the world.
    pub character: Option<String>,
    /// The expectation's name as written in the scenario.
    pub name: String,
    /// What was expected, in words.
    pub expected: String,
    /// What was measured.
    pub actual: String,
    /// Whether it held.
    pub passed: bool,
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// Scenario name.
    pub scenario: String,
    /// Fixed time step, s.
    pub dt_s: f64,
    /// Steps simulated.
    pub steps_simulated: u64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Set if the simulation stopped early (divergence): the core's message.
    pub error: Option<String>,
    /// Per-character metrics, in world id order.
    pub characters: Vec<CharacterMetrics>,
    /// Largest plank displacement from rest at any time, m (0 without a bridge).
    pub max_plank_displacement_m: f64,
    /// Distance each box travelled from its start, m.
    pub box_travel_m: Vec<f64>,
    /// Checked expectations.
    pub expectations: Vec<ExpectationResult>,
    /// Per-character time series, in world id order (empty for characters past
    /// [`run_scene_tracing`]'s `traced_characters`).
    pub traces: Vec<CharacterTrace>,
    /// Sample times of the plank trace, s.
    pub plank_time_s: Vec<f64>,
    /// Largest plank displacement at each sample, m.
    pub plank_displacement_m: Vec<f64>,
}

impl RunReport {
    /// True when the run completed and every expectation held.
    pub fn passed(&self) -> bool {
        self.error.is_none() && self.expectations.iter().all(|e| e.passed)
    }

    /// The expectations that did not hold.
    pub fn failures(&self) -> impl Iterator<Item = &ExpectationResult> {
        self.expectations.iter().filter(|e| !e.passed)
    }
}

/// Builds and runs a scenario, calling `observer` on every recorded frame.
pub fn run(scenario: &Scenario, observer: &mut dyn Observer) -> Result<RunReport, ScenarioError> {
    let scene = scenario.build()?;
    Ok(run_scene(scene, observer))
}

fn horizontal(v: DVec3) -> DVec3 {
    DVec3::new(v.x, 0.0, v.z)
}

/// Knee bend (deg) of a leg of two equal segments of `rest / 2` spanning `length`.
pub fn knee_bend_deg(length_m: f64, rest_m: f64) -> f64 {
    if rest_m <= 0.0 || length_m >= rest_m {
        return 0.0;
    }
    // Interior knee angle by the law of cosines, a = b = rest / 2: cos = 1 - 2 (L / rest)^2.
    let ratio = (length_m / rest_m).max(0.0);
    let interior = (1.0 - 2.0 * ratio * ratio).clamp(-1.0, 1.0).acos();
    180.0 - interior.to_degrees()
}

/// Everything the runner follows of one character.
struct CharacterRun {
    motion: MotionStats,
    recovery: PushRecovery,
    /// The time series, for the characters whose series are kept.
    trace: Option<CharacterTrace>,
}

/// Runs a built scene to its end (or to the first divergence) and checks its expectations,
/// with a trace of every character.
///
/// Each step: the [`CommandSchedule`] hands the world the commands now due, the world steps,
/// then the metrics, the push recovery and (every `output_stride` steps) the traces and the
/// observer take in the new state. At the end the expectations are checked on the metrics.
pub fn run_scene(scene: Scene, observer: &mut dyn Observer) -> RunReport {
    run_scene_tracing(scene, observer, usize::MAX)
}

/// [`run_scene`] with time series kept for the first `traced_characters` characters only
/// (the others' [`RunReport::traces`] entries are empty): a crowd's metrics and expectations
/// take memory per character, its traces per character and frame, so a host that plots a few
/// characters keeps the run's memory independent of its length for the rest.
pub fn run_scene_tracing(
    mut scene: Scene,
    observer: &mut dyn Observer,
    traced_characters: usize,
) -> RunReport {
    let dt = scene.world.dt_s();
    let mut schedule = CommandSchedule::from_scene(&scene);
    let mut runs: Vec<CharacterRun> = scene
        .characters
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let state = scene
                .world
                .state(c.id)
                .expect("scene character ids come from this world");
            CharacterRun {
                motion: MotionStats::new(state.body.pos),
                recovery: PushRecovery::new(&c.pushes, dt),
                trace: (k < traced_characters)
                    .then(|| CharacterTrace::starting(&scene.world, c.id)),
            }
        })
        .collect();
    let mut world_trace = WorldTrace::starting(&scene.world);
    let mut error = None;

    // The frame at time 0.
    let sample = |world: &World, runs: &mut [CharacterRun], world_trace: &mut WorldTrace| {
        for (c, r) in scene.characters.iter().zip(runs.iter_mut()) {
            if let Some(trace) = &mut r.trace {
                trace.sample(world, c.id);
            }
        }
        world_trace.sample(world);
    };
    sample(&scene.world, &mut runs, &mut world_trace);
    observer.on_frame(&scene.world);

    let stride = scene.output_stride.max(1) as u64;
    let step_count = scene.step_count();
    for step in 0..step_count {
        let t0 = scene.world.time_s();
        // Commands due at the start of this step (every one was accepted when the scene was
        // built), then the step.
        if let Err(e) = schedule.apply_due(&mut scene.world) {
            error = Some(e.to_string());
            break;
        }
        if let Err(e) = scene.world.step() {
            error = Some(e.to_string());
            break;
        }
        let t1 = scene.world.time_s();

        // Touchdowns: footprints and step-to-step speeds.
        for ev in scene.world.events() {
            if ev.kind != FootstepKind::Touchdown {
                continue;
            }
            if let Some(k) = scene.characters.iter().position(|c| c.id == ev.character) {
                let settle_s = scene.characters[k].expectations.settle_s;
                runs[k].motion.on_touchdown(ev.time_s, settle_s);
                if let Some(trace) = &mut runs[k].trace {
                    trace.touchdown(ev);
                }
            }
        }

        // Metrics and push recovery of the new state.
        world_trace.after_step(&scene.world);
        for (c, r) in scene.characters.iter().zip(runs.iter_mut()) {
            let Some(ch) = scene.world.character(c.id) else {
                continue;
            };
            r.motion
                .after_step(&scene.world, ch, t1, c.expectations.settle_s);
            r.recovery.after_step(ch, &c.pushes, t0, t1, dt);
        }

        // Every `output_stride` steps and after the last: traces and the observer.
        if (step + 1) % stride == 0 || step + 1 == step_count {
            sample(&scene.world, &mut runs, &mut world_trace);
            observer.on_frame(&scene.world);
        }
    }

    // Metrics and expectations of the finished run.
    let sim_time_s = scene.world.time_s();
    let mut traces = Vec::with_capacity(runs.len());
    let characters: Vec<CharacterMetrics> = scene
        .characters
        .iter()
        .zip(runs)
        .map(|(c, r)| {
            let ch = scene
                .world
                .character(c.id)
                .expect("scene ids come from this world");
            traces.push(r.trace.unwrap_or_default());
            r.motion.finish(
                &c.name,
                ch,
                c.expectations.settle_s,
                sim_time_s,
                r.recovery.finish(),
            )
        })
        .collect();
    let box_travel_m = world_trace.box_travel_m(&scene.world);
    let expectations =
        expectations::check(&scene, &characters, world_trace.max_plank_m, &box_travel_m);
    RunReport {
        scenario: scene.name.clone(),
        dt_s: dt,
        steps_simulated: scene.world.step_index(),
        sim_time_s,
        error,
        characters,
        max_plank_displacement_m: world_trace.max_plank_m,
        box_travel_m,
        expectations,
        traces,
        plank_time_s: world_trace.plank_time_s,
        plank_displacement_m: world_trace.plank_displacement_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knee_is_straight_at_rest_and_bends_when_short() {
        assert_eq!(knee_bend_deg(1.0, 1.0), 0.0);
        // L = rest * sin(45 deg)... a leg of sqrt(0.5) has a right-angle knee.
        let b = knee_bend_deg(0.5f64.sqrt(), 1.0);
        assert!((b - 90.0).abs() < 1e-9, "{b}");
    }
}
