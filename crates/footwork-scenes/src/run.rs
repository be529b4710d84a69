//! The runner: steps a [`Scene`], applies its timed commands, measures what happened
//! (steps, slips, falls, distances, speeds, recovery after each push) and checks the
//! expectations the scenario states.

use footwork_core::glam::DVec3;
use footwork_core::{Command, FootContact, FootstepKind, GaitPhase, Side, World};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::scene::{Scenario, Scene, SceneCharacter};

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
    /// Per-character time series.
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

/// Recovery tracking of one push.
struct PendingPush {
    record: PushRecord,
    done: bool,
}

/// Per-character bookkeeping while running.
struct Tracker {
    start_xz: DVec3,
    prev_xz: DVec3,
    path_length_m: f64,
    speed_sum: f64,
    speed_sq_sum: f64,
    speed_count: u64,
    height_range: [f64; 2],
    prev_push_delivered: DVec3,
    pushes: Vec<PendingPush>,
    velocity_window: std::collections::VecDeque<DVec3>,
    next_command: usize,
    trace: CharacterTrace,
    interval_speed_sum: f64,
    interval_samples: u64,
    step_mean_speeds: Vec<f64>,
}

/// Runs a built scene to its end (or to the first divergence) and checks its expectations.
pub fn run_scene(mut scene: Scene, observer: &mut dyn Observer) -> RunReport {
    let dt = scene.world.dt_s();
    let window_len = ((WALK_RECOVERY_WINDOW_S / dt).round() as usize).max(1);
    let mut trackers: Vec<Tracker> = scene
        .characters
        .iter()
        .map(|c| {
            let s = scene
                .world
                .state(c.id)
                .expect("scene character ids come from this world");
            let p = horizontal(s.body.pos);
            Tracker {
                start_xz: p,
                prev_xz: p,
                path_length_m: 0.0,
                speed_sum: 0.0,
                speed_sq_sum: 0.0,
                speed_count: 0,
                height_range: [f64::INFINITY, f64::NEG_INFINITY],
                prev_push_delivered: DVec3::ZERO,
                pushes: c
                    .pushes
                    .iter()
                    .map(|p| {
                        let j = p.force_n * p.duration_s;
                        PendingPush {
                            record: PushRecord {
                                source: "scheduled",
                                start_s: p.start_s,
                                end_s: p.start_s + p.duration_s,
                                impulse_n_s: j.to_array(),
                                impulse_magnitude_n_s: j.length(),
                                recovery_time_s: None,
                            },
                            done: false,
                        }
                    })
                    .collect(),
                velocity_window: std::collections::VecDeque::with_capacity(window_len + 1),
                next_command: c.commands.iter().take_while(|t| t.at_s <= 0.0).count(),
                trace: CharacterTrace {
                    // The feet standing at the start are the first footprints.
                    footprints: scene
                        .world
                        .frame(c.id)
                        .map(|f| {
                            f.feet
                                .iter()
                                .zip(["left", "right"])
                                .filter(|(foot, _)| foot.contact == FootContact::Stance)
                                .map(|(foot, side)| Footprint {
                                    time_s: 0.0,
                                    foot: side,
                                    pos_m: foot.pos_world.to_array(),
                                    on_plank: foot.support != footwork_core::SupportBody::Ground,
                                })
                                .collect()
                        })
                        .unwrap_or_default(),
                    ..CharacterTrace::default()
                },
                interval_speed_sum: 0.0,
                interval_samples: 0,
                step_mean_speeds: Vec::new(),
            }
        })
        .collect();
    let mut max_plank = 0.0f64;
    let mut plank_time_s = Vec::new();
    let mut plank_displacement_m = Vec::new();
    let box_start: Vec<DVec3> = scene.world.boxes().iter().map(|b| b.pos).collect();
    let mut error = None;

    let sample = |world: &World,
                  trackers: &mut [Tracker],
                  chars: &[SceneCharacter],
                  pt: &mut Vec<f64>,
                  pd: &mut Vec<f64>| {
        for (c, t) in chars.iter().zip(trackers.iter_mut()) {
            let Some(f) = world.frame(c.id) else { continue };
            let rest = f.leg_rest_length_m;
            let p = f.com_pos_world;
            let ground = world.surface(p.x, p.z).0;
            let tr = &mut t.trace;
            tr.time_s.push(f.time_s);
            tr.com_m.push(p.to_array());
            tr.speed_mps.push(horizontal(f.com_vel_world).length());
            tr.com_height_m.push(p.y - ground);
            let legs = [f.feet[0].leg_length_m, f.feet[1].leg_length_m];
            tr.leg_length_m.push(legs);
            tr.knee_bend_deg
                .push([knee_bend_deg(legs[0], rest), knee_bend_deg(legs[1], rest)]);
            tr.stance.push([
                f.feet[0].contact == FootContact::Stance,
                f.feet[1].contact == FootContact::Stance,
            ]);
        }
        pt.push(world.time_s());
        pd.push(world.bridge().map_or(0.0, |b| b.max_displacement_m()));
    };
    sample(
        &scene.world,
        &mut trackers,
        &scene.characters,
        &mut plank_time_s,
        &mut plank_displacement_m,
    );
    observer.on_frame(&scene.world);

    let stride = scene.output_stride.max(1) as u64;
    for step in 0..scene.step_count {
        let t0 = scene.world.time_s();
        // Timed commands due at the start of this step.
        for (c, t) in scene.characters.iter().zip(trackers.iter_mut()) {
            while let Some(tc) = c.commands.get(t.next_command) {
                if tc.at_s > t0 + 0.5 * dt {
                    break;
                }
                // Every command was accepted by this world when the scene was built.
                if let Err(e) = scene.world.set_command(c.id, tc.command.clone()) {
                    error = Some(e.to_string());
                }
                t.next_command += 1;
            }
        }
        if error.is_some() {
            break;
        }
        if let Err(e) = scene.world.step() {
            error = Some(e.to_string());
            break;
        }
        let t1 = scene.world.time_s();
        for ev in scene.world.events() {
            if ev.kind != FootstepKind::Touchdown {
                continue;
            }
            if let Some(t) = scene.characters.iter().position(|c| c.id == ev.character) {
                let tr = &mut trackers[t];
                if tr.interval_samples > 0 && ev.time_s > scene.characters[t].expectations.settle_s
                {
                    tr.step_mean_speeds
                        .push(tr.interval_speed_sum / tr.interval_samples as f64);
                }
                tr.interval_speed_sum = 0.0;
                tr.interval_samples = 0;
                tr.trace.footprints.push(Footprint {
                    time_s: ev.time_s,
                    foot: if ev.foot == Side::Left {
                        "left"
                    } else {
                        "right"
                    },
                    pos_m: ev.pos_world.to_array(),
                    on_plank: ev.support != footwork_core::SupportBody::Ground,
                });
            }
        }
        if let Some(b) = scene.world.bridge() {
            max_plank = max_plank.max(b.max_displacement_m());
        }
        for (c, t) in scene.characters.iter().zip(trackers.iter_mut()) {
            let Some(ch) = scene.world.character(c.id) else {
                continue;
            };
            let s = &ch.state;
            let xz = horizontal(s.body.pos);
            t.path_length_m += (xz - t.prev_xz).length();
            t.prev_xz = xz;
            let v = horizontal(s.body.vel);
            let speed = v.length();
            t.interval_speed_sum += speed;
            t.interval_samples += 1;
            if t1 > c.expectations.settle_s {
                t.speed_sum += speed;
                t.speed_sq_sum += speed * speed;
                t.speed_count += 1;
            }
            let ground = scene.world.surface(s.body.pos.x, s.body.pos.z).0;
            let h = s.body.pos.y - ground;
            t.height_range = [t.height_range[0].min(h), t.height_range[1].max(h)];
            // Random pushes show as delivered impulse that no scheduled push accounts for.
            let delivered = s.push_impulse_delivered_n_s - t.prev_push_delivered;
            t.prev_push_delivered = s.push_impulse_delivered_n_s;
            let scheduled: DVec3 = c.pushes.iter().map(|p| p.impulse_in(t0, t1)).sum();
            let random = delivered - scheduled;
            if random.length() > 1e-9 {
                t.pushes.push(PendingPush {
                    record: PushRecord {
                        source: "random",
                        start_s: t0,
                        end_s: t1,
                        impulse_n_s: random.to_array(),
                        impulse_magnitude_n_s: random.length(),
                        recovery_time_s: None,
                    },
                    done: false,
                });
            }
            t.velocity_window.push_back(v);
            if t.velocity_window.len() > window_len {
                t.velocity_window.pop_front();
            }
            let fallen = ch.fallen();
            let recovered = if fallen {
                false
            } else if stands(&ch.command, s.goal_reached) {
                s.phase == GaitPhase::Standing && speed < STILL_SPEED_MPS
            } else {
                let mean: DVec3 = t.velocity_window.iter().copied().sum::<DVec3>()
                    / t.velocity_window.len() as f64;
                t.velocity_window.len() >= window_len
                    && (mean - horizontal(s.desired_velocity_mps)).length()
                        < WALK_RECOVERY_TOLERANCE_MPS
            };
            for p in t.pushes.iter_mut().filter(|p| !p.done) {
                if fallen {
                    p.done = true;
                } else if t1 >= p.record.end_s - 1e-9 && recovered {
                    // Walking recovery needs a full window after the push ended.
                    let window_ok = stands(&ch.command, s.goal_reached)
                        || t1 - p.record.end_s >= WALK_RECOVERY_WINDOW_S - 0.5 * dt;
                    if window_ok {
                        p.record.recovery_time_s = Some((t1 - p.record.end_s).max(0.0));
                        p.done = true;
                    }
                }
            }
        }
        if (step + 1) % stride == 0 || step + 1 == scene.step_count {
            sample(
                &scene.world,
                &mut trackers,
                &scene.characters,
                &mut plank_time_s,
                &mut plank_displacement_m,
            );
            observer.on_frame(&scene.world);
        }
    }

    let sim_time_s = scene.world.time_s();
    let characters: Vec<CharacterMetrics> = scene
        .characters
        .iter()
        .zip(trackers.iter_mut())
        .map(|(c, t)| {
            let ch = scene
                .world
                .character(c.id)
                .expect("scene ids come from this world");
            let s = &ch.state;
            let n = t.speed_count.max(1) as f64;
            let mean = t.speed_sum / n;
            let var = (t.speed_sq_sum / n - mean * mean).max(0.0);
            let rest = ch.params.leg_rest_length_m;
            let mut pushes: Vec<PushRecord> = t.pushes.drain(..).map(|p| p.record).collect();
            pushes.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
            CharacterMetrics {
                name: c.name.clone(),
                fell: s.fall_time_s.is_some(),
                fall_time_s: s.fall_time_s,
                steps: s.steps,
                slips: s.slips,
                slip_distance_m: s.feet.iter().map(|f| f.slip_distance_m).sum(),
                distance_m: (horizontal(s.body.pos) - t.start_xz).length(),
                path_length_m: t.path_length_m,
                mean_speed_mps: if sim_time_s > 0.0 {
                    t.path_length_m / sim_time_s
                } else {
                    0.0
                },
                cruise_speed_mps: mean,
                cruise_speed_std_mps: var.sqrt(),
                step_speed_std_mps: std_dev(&t.step_mean_speeds),
                settle_s: c.expectations.settle_s,
                goal_reached: s.goal_reached,
                peak_leg_force_body_weights: s.peak_leg_force_body_weights,
                com_height_range_m: if t.height_range[0].is_finite() {
                    t.height_range
                } else {
                    [0.0, 0.0]
                },
                final_leg_length_fraction: [
                    s.feet[0].leg_length_m / rest,
                    s.feet[1].leg_length_m / rest,
                ],
                final_position_m: s.body.pos.to_array(),
                pushes,
            }
        })
        .collect();
    let box_travel_m: Vec<f64> = scene
        .world
        .boxes()
        .iter()
        .zip(&box_start)
        .map(|(b, s)| horizontal(b.pos - *s).length())
        .collect();
    let expectations = check(&scene, &characters, max_plank, &box_travel_m);
    RunReport {
        scenario: scene.name.clone(),
        dt_s: dt,
        steps_simulated: scene.world.step_index(),
        sim_time_s,
        error,
        characters,
        max_plank_displacement_m: max_plank,
        box_travel_m,
        expectations,
        traces: trackers.into_iter().map(|t| t.trace).collect(),
        plank_time_s,
        plank_displacement_m,
    }
}

/// Population standard deviation; 0 for fewer than two values.
fn std_dev(values: &[f64]) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// Whether a command asks the character to stand (so recovery means standing still).
fn stands(command: &Command, goal_reached: bool) -> bool {
    match command {
        Command::Stand | Command::Face { .. } => true,
        Command::Path { .. } => goal_reached,
        Command::Velocity { velocity_mps } => horizontal(*velocity_mps).length() < 1e-9,
    }
}

fn check(
    scene: &Scene,
    metrics: &[CharacterMetrics],
    max_plank: f64,
    box_travel_m: &[f64],
) -> Vec<ExpectationResult> {
    let mut out = Vec::new();
    for (c, m) in scene.characters.iter().zip(metrics) {
        let e = &c.expectations;
        let mut push = |name: &str, expected: String, actual: String, passed: bool| {
            out.push(ExpectationResult {
                character: Some(c.name.clone()),
                name: name.to_string(),
                expected,
                actual,
                passed,
            })
        };
        let fall_words = |m: &CharacterMetrics| match m.fall_time_s {
            Some(t) => format!("fell at {t:.2} s"),
            None => "did not fall".to_string(),
        };
        if e.must_not_fall {
            push(
                "must_not_fall",
                "does not fall".into(),
                fall_words(m),
                !m.fell,
            );
        }
        if e.must_fall {
            push("must_fall", "falls".into(), fall_words(m), m.fell);
        }
        if e.reach_goal {
            push(
                "reach_goal",
                "reaches the path's goal".into(),
                if m.goal_reached {
                    "reached".into()
                } else {
                    "not reached".into()
                },
                m.goal_reached,
            );
        }
        if let Some(n) = e.min_steps {
            push(
                "min_steps",
                format!(">= {n} steps"),
                format!("{} steps", m.steps),
                m.steps >= n,
            );
        }
        if let Some(n) = e.max_steps {
            push(
                "max_steps",
                format!("<= {n} steps"),
                format!("{} steps", m.steps),
                m.steps <= n,
            );
        }
        if let Some(n) = e.min_slips {
            push(
                "min_slips",
                format!(">= {n} slips"),
                format!("{} slips", m.slips),
                m.slips >= n,
            );
        }
        if let Some(n) = e.max_slips {
            push(
                "max_slips",
                format!("<= {n} slips"),
                format!("{} slips", m.slips),
                m.slips <= n,
            );
        }
        if let Some(d) = e.min_distance_m {
            push(
                "min_distance_m",
                format!(">= {d} m"),
                format!("{:.3} m", m.distance_m),
                m.distance_m >= d,
            );
        }
        if let Some(d) = e.max_distance_m {
            push(
                "max_distance_m",
                format!("<= {d} m"),
                format!("{:.3} m", m.distance_m),
                m.distance_m <= d,
            );
        }
        if let Some(s) = e.cruise_speed {
            push(
                "cruise_speed",
                format!(
                    "{} +- {} m/s after {} s",
                    s.target_mps, s.tolerance_mps, e.settle_s
                ),
                format!("{:.3} m/s", m.cruise_speed_mps),
                (m.cruise_speed_mps - s.target_mps).abs() <= s.tolerance_mps,
            );
        }
        if let Some(s) = e.max_speed_std_mps {
            push(
                "max_speed_std_mps",
                format!("speed std <= {s} m/s after {} s", e.settle_s),
                format!("{:.3} m/s", m.cruise_speed_std_mps),
                m.cruise_speed_std_mps <= s,
            );
        }
        if let Some(s) = e.max_step_speed_std_mps {
            push(
                "max_step_speed_std_mps",
                format!("step-to-step speed std <= {s} m/s after {} s", e.settle_s),
                format!("{:.3} m/s", m.step_speed_std_mps),
                m.step_speed_std_mps <= s,
            );
        }
        if let Some(k) = e.steadier_than {
            let other = &metrics[k];
            push(
                "steadier_than",
                format!(
                    "step-to-step speed std below {:?}'s ({:.3} m/s)",
                    other.name, other.step_speed_std_mps
                ),
                format!("{:.3} m/s", m.step_speed_std_mps),
                m.step_speed_std_mps < other.step_speed_std_mps,
            );
        }
        if let Some(limit) = e.max_recovery_s {
            let worst: Option<Option<f64>> =
                m.pushes
                    .iter()
                    .map(|p| p.recovery_time_s)
                    .fold(None, |acc, r| match (acc, r) {
                        (Some(None), _) | (_, None) => Some(None),
                        (Some(Some(a)), Some(b)) => Some(Some(a.max(b))),
                        (None, Some(b)) => Some(Some(b)),
                    });
            let (actual, passed) = match worst {
                None => ("no push".to_string(), true),
                Some(None) => ("a push was not recovered from".to_string(), false),
                Some(Some(w)) => (format!("slowest recovery {w:.2} s"), w <= limit),
            };
            push(
                "max_recovery_s",
                format!("every push recovered within {limit} s"),
                actual,
                passed,
            );
        }
        if let Some(fr) = e.min_final_leg_length_fraction {
            let least = m.final_leg_length_fraction[0].min(m.final_leg_length_fraction[1]);
            push(
                "min_final_leg_length_fraction",
                format!("both legs >= {fr} of rest at the end"),
                format!("{least:.3}"),
                least >= fr,
            );
        }
        if let Some(bw) = e.max_peak_leg_force_body_weights {
            push(
                "max_peak_leg_force_body_weights",
                format!("peak leg force <= {bw} body weights"),
                format!("{:.2}", m.peak_leg_force_body_weights),
                m.peak_leg_force_body_weights <= bw,
            );
        }
    }
    let w = &scene.world_expectations;
    let mut world = |name: &str, expected: String, actual: String, passed: bool| {
        out.push(ExpectationResult {
            character: None,
            name: name.to_string(),
            expected,
            actual,
            passed,
        })
    };
    if let Some(d) = w.min_plank_displacement_m {
        world(
            "min_plank_displacement_m",
            format!(">= {d} m"),
            format!("{max_plank:.4} m"),
            max_plank >= d,
        );
    }
    if let Some(d) = w.max_plank_displacement_m {
        world(
            "max_plank_displacement_m",
            format!("<= {d} m"),
            format!("{max_plank:.4} m"),
            max_plank <= d,
        );
    }
    if let Some(d) = w.min_box_travel_m {
        let least = box_travel_m.iter().copied().fold(f64::INFINITY, f64::min);
        let least = if least.is_finite() { least } else { 0.0 };
        world(
            "min_box_travel_m",
            format!("every box >= {d} m"),
            format!("{least:.3} m"),
            least >= d && !box_travel_m.is_empty(),
        );
    }
    out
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
