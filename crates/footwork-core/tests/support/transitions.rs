//! Whole runs of one character through a schedule of commands on a terrain, measured the way
//! issue 24 states its limits: the largest CoM velocity change in one frame and the peak leg
//! force, walking (standing included) and running apart, over the whole run with no
//! settling time left out; frames with an external push are exempt, the frames after them
//! are not. Also the start and stop figures: when the first foot lifts after a start, how
//! many steps the commanded speed takes, and how many steps a stop takes.

use footwork_core::*;
use glam::{DVec2, DVec3};

/// A run: a terrain, a character, commands at times, and a duration.
#[derive(Debug, Clone)]
pub struct Run {
    /// The run's name in the logs.
    pub name: String,
    /// The ground.
    pub terrain: Terrain,
    /// The character.
    pub params: CharacterParams,
    /// Commands, each from its time (s) on; sorted by time.
    pub commands: Vec<(f64, Command)>,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Single-frame pushes: (time s, impulse N s, world).
    pub pushes: Vec<(f64, DVec3)>,
    /// Which of issue 24's limits the test asserts for this run (the others are printed).
    pub asserted: Asserted,
}

/// Which of issue 24's per-frame dv and leg-force limits a run's test asserts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Asserted {
    /// Walking and running, both.
    All,
    /// The running frames' only (the walking frames are printed).
    RunningOnly,
    /// None (printed only: the gait does not meet them there yet).
    Nothing,
}

/// What one run measures.
#[derive(Debug, Clone, Default)]
pub struct RunFigures {
    /// The run's name.
    pub name: String,
    /// Largest CoM velocity change in one frame while walking or standing, m/s.
    pub walk_dv_mps: f64,
    /// When it happened, s.
    pub walk_dv_time_s: f64,
    /// Largest CoM velocity change in one frame while running, m/s.
    pub run_dv_mps: f64,
    /// When it happened, s.
    pub run_dv_time_s: f64,
    /// Peak leg force while walking or standing, body weights.
    pub walk_force_bw: f64,
    /// When it happened, s.
    pub walk_force_time_s: f64,
    /// Peak leg force while running, body weights.
    pub run_force_bw: f64,
    /// Touchdowns over the run.
    pub steps: u32,
    /// Whether the character fell.
    pub fell: bool,
    /// When it fell, s.
    pub fall_time_s: Option<f64>,
    /// Whether a path command's goal was reached.
    pub goal_reached: bool,
    /// Seconds from the first moving command to the first lift-off after it.
    pub first_lift_after_start_s: Option<f64>,
    /// Touchdowns from the first moving command until the speed first comes within 10% of
    /// the commanded speed.
    pub steps_to_speed: Option<u32>,
    /// Touchdowns from the last stand command until the character stands: both feet in
    /// stance and the CoM slower than [`STOOD_SPEED_MPS`].
    pub steps_to_stand: Option<u32>,
    /// The feet at the end, in the body's frame: (sideways gap, fore-aft offset), m.
    pub final_feet_xz_m: DVec2,
}

/// The CoM speed under which a character on both feet counts as standing, m/s (a person's
/// quiet stance sways at a few cm/s).
pub const STOOD_SPEED_MPS: f64 = 0.05;

/// Issue 24's limits: per-frame dv (m/s) and peak leg force (BW), walking and running.
pub const WALK_DV_LIMIT_MPS: f64 = 0.2;
/// Running's per-frame dv limit, m/s.
pub const RUN_DV_LIMIT_MPS: f64 = 0.3;
/// Walking's peak leg force, body weights.
pub const WALK_FORCE_LIMIT_BW: f64 = 2.5;
/// Running's peak leg force, body weights.
pub const RUN_FORCE_LIMIT_BW: f64 = 4.0;

impl RunFigures {
    /// The header of [`RunFigures::row`].
    pub const HEADER: &'static str =
        "| run | walk dv (m/s) @ t | walk force (BW) @ t | run dv @ t | \
run force | steps | fell at (s) | goal | first lift (s) | steps to speed | steps to stand |";

    /// One table row for the logs.
    pub fn row(&self) -> String {
        let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
        let opt_n = |x: Option<u32>| x.map_or("-".to_string(), |v| v.to_string());
        format!(
            "| {} | {:.3} @ {:.2} | {:.2} @ {:.2} | {:.3} @ {:.2} | {:.2} | {} | {} | {} | {} | {} | {} |",
            self.name,
            self.walk_dv_mps,
            self.walk_dv_time_s,
            self.walk_force_bw,
            self.walk_force_time_s,
            self.run_dv_mps,
            self.run_dv_time_s,
            self.run_force_bw,
            self.steps,
            opt(self.fall_time_s),
            self.goal_reached,
            opt(self.first_lift_after_start_s),
            opt_n(self.steps_to_speed),
            opt_n(self.steps_to_stand),
        )
    }

    /// The limits this run breaks, one line each.
    pub fn over_limits(&self) -> Vec<String> {
        let mut bad = self.over_walking_limits();
        bad.extend(self.over_running_limits());
        bad
    }

    /// The walking limits this run breaks, one line each.
    pub fn over_walking_limits(&self) -> Vec<String> {
        let mut bad = Vec::new();
        if self.walk_dv_mps > WALK_DV_LIMIT_MPS {
            bad.push(format!(
                "{}: walking dv {:.3} m/s at {:.2} s",
                self.name, self.walk_dv_mps, self.walk_dv_time_s
            ));
        }
        if self.walk_force_bw > WALK_FORCE_LIMIT_BW {
            bad.push(format!(
                "{}: walking leg force {:.2} BW at {:.2} s",
                self.name, self.walk_force_bw, self.walk_force_time_s
            ));
        }
        bad
    }

    /// The running limits this run breaks, one line each.
    pub fn over_running_limits(&self) -> Vec<String> {
        let mut bad = Vec::new();
        if self.run_dv_mps > RUN_DV_LIMIT_MPS {
            bad.push(format!(
                "{}: running dv {:.3} m/s at {:.2} s",
                self.name, self.run_dv_mps, self.run_dv_time_s
            ));
        }
        if self.run_force_bw > RUN_FORCE_LIMIT_BW {
            bad.push(format!(
                "{}: running leg force {:.2} BW",
                self.name, self.run_force_bw
            ));
        }
        bad
    }
}

/// The speed a command asks for, m/s (a path's speed, a velocity's magnitude).
fn commanded_speed(c: &Command) -> f64 {
    match c {
        Command::Velocity { velocity_mps } => DVec2::new(velocity_mps.x, velocity_mps.z).length(),
        Command::Path { speed_mps, .. } => *speed_mps,
        Command::Stand | Command::Face { .. } => 0.0,
    }
}

/// Runs `run` and measures it.
pub fn measure_run(run: &Run) -> RunFigures {
    let mut w = World::new(WorldParams {
        terrain: run.terrain.clone(),
        ..Default::default()
    })
    .unwrap();
    let id = w
        .add_character(run.params.clone(), CharacterInit::default())
        .unwrap();
    let dt = w.dt_s();
    let g = w.gravity_mps2();
    let mass = run.params.mass_kg;
    let weight_impulse = mass * g * dt;
    for &(t, impulse) in &run.pushes {
        w.add_push(
            id,
            Push {
                force_n: impulse / dt,
                start_s: t,
                duration_s: dt,
                point_body_m: DVec3::ZERO,
            },
        )
        .unwrap();
    }
    let frames = (run.duration_s / dt).round() as u64;
    let mut next_command = 0;
    let mut fig = RunFigures {
        name: run.name.clone(),
        ..Default::default()
    };
    let first_move = run
        .commands
        .iter()
        .find(|(_, c)| commanded_speed(c) > 0.0)
        .map(|(t, c)| (*t, commanded_speed(c)));
    let last_stand = run
        .commands
        .iter()
        .rev()
        .find(|(_, c)| matches!(c, Command::Stand))
        .map(|(t, _)| *t);
    let mut steps_at_move = None;
    let mut steps_at_stand = None;
    let mut last = w.frame(id).unwrap();
    let mut last_cycle_running = false;
    for _ in 0..frames {
        let now = w.time_s();
        while next_command < run.commands.len() && run.commands[next_command].0 <= now + 1e-9 {
            w.set_command(id, run.commands[next_command].1.clone())
                .unwrap();
            next_command += 1;
        }
        w.step().unwrap();
        let f = w.frame(id).unwrap();
        let t = f.time_s;
        // A push acts over [start, start + dt): the step that started at `now` carries it.
        let pushed = run
            .pushes
            .iter()
            .any(|&(tp, _)| (tp - now).abs() < 0.5 * dt);
        let dv = f.com_vel_world - last.com_vel_world;
        // A running frame: the gait label is running (the command asks for a run, the last
        // walking swing before it included) or a running cycle is under way (the last
        // stance and flight of a run whose label has turned to walking), in this frame or
        // the one before.
        let cycle_running = w.state(id).unwrap().controller.is_running();
        let running = f.gait == Gait::Running
            || last.gait == Gait::Running
            || cycle_running
            || last_cycle_running;
        last_cycle_running = cycle_running;
        if !pushed && f.fall_time_s.is_none() {
            let ground = (mass * dv + DVec3::Y * weight_impulse).length() / weight_impulse;
            let foot = f
                .feet
                .iter()
                .map(|ft| ft.impulse_n_s.length() / weight_impulse)
                .fold(0.0, f64::max);
            let force = ground.max(foot);
            let dv = dv.length();
            if running {
                if dv > fig.run_dv_mps {
                    (fig.run_dv_mps, fig.run_dv_time_s) = (dv, t);
                }
                fig.run_force_bw = fig.run_force_bw.max(force);
            } else {
                if dv > fig.walk_dv_mps {
                    (fig.walk_dv_mps, fig.walk_dv_time_s) = (dv, t);
                }
                if force > fig.walk_force_bw {
                    (fig.walk_force_bw, fig.walk_force_time_s) = (force, t);
                }
            }
        }
        if let Some((t_move, speed)) = first_move {
            if now + 1e-9 >= t_move {
                let steps0 = *steps_at_move.get_or_insert(last.steps);
                if fig.first_lift_after_start_s.is_none()
                    && w.events().iter().any(|e| e.kind == FootstepKind::LiftOff)
                {
                    fig.first_lift_after_start_s = Some(t - t_move);
                }
                let v = DVec2::new(f.com_vel_world.x, f.com_vel_world.z).length();
                if fig.steps_to_speed.is_none() && (v - speed).abs() <= 0.1 * speed {
                    fig.steps_to_speed = Some(f.steps - steps0);
                }
            }
        }
        if let Some(t_stand) = last_stand {
            if now + 1e-9 >= t_stand {
                let steps0 = *steps_at_stand.get_or_insert(last.steps);
                let both_down = f.feet.iter().all(|ft| ft.contact == FootContact::Stance);
                let v = DVec2::new(f.com_vel_world.x, f.com_vel_world.z).length();
                if fig.steps_to_stand.is_none() && both_down && v < STOOD_SPEED_MPS {
                    fig.steps_to_stand = Some(f.steps - steps0);
                }
            }
        }
        last = f;
    }
    let s = w.state(id).unwrap();
    // Every push was delivered (and so its frame was the one exempted).
    let pushed: DVec3 = run.pushes.iter().map(|&(_, j)| j).sum();
    assert!(
        (s.push_impulse_delivered_n_s - pushed).length() <= 1e-6 * (1.0 + pushed.length()),
        "{}: pushes delivered {:?} of {pushed:?} N s",
        run.name,
        s.push_impulse_delivered_n_s
    );
    fig.steps = last.steps;
    fig.fell = s.fall_time_s.is_some();
    fig.fall_time_s = s.fall_time_s;
    fig.goal_reached = s.goal_reached;
    // The feet in the heading's frame: x to the left, z forward.
    let (sin_h, cos_h) = last.heading_rad.sin_cos();
    let gap = last.feet[0].pos_world - last.feet[1].pos_world;
    fig.final_feet_xz_m = DVec2::new(gap.x * cos_h - gap.z * sin_h, gap.x * sin_h + gap.z * cos_h);
    fig
}

/// The leg models by name.
pub const LEG_MODELS: [(&str, LegModel); 2] = [
    ("impulse", LegModel::IMPULSE_DEFAULT),
    ("spring", LegModel::SPRING_DEFAULT),
];

/// A velocity command along the heading `heading_deg` (0 = +Z, 90 = +X) at `speed_mps`.
pub fn velocity(heading_deg: f64, speed_mps: f64) -> Command {
    let h = heading_deg.to_radians();
    Command::Velocity {
        velocity_mps: DVec3::new(speed_mps * h.sin(), 0.0, speed_mps * h.cos()),
    }
}

/// A path through `waypoints_xz` (m) at `speed_mps`, goal radius 0.3 m as the built-ins.
pub fn path(waypoints_xz: &[(f64, f64)], speed_mps: f64) -> Command {
    Command::Path {
        waypoints: waypoints_xz
            .iter()
            .map(|&(x, z)| DVec3::new(x, 0.0, z))
            .collect(),
        speed_mps,
        goal_radius_m: 0.3,
    }
}

/// Flat ground with stairs from z = 2 m: five up of `rise_m` (0.3 m run), a 1 m landing,
/// five down (the built-in `stairs` at 0.15 m).
pub fn stairs(rise_m: f64) -> Terrain {
    Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Stairs {
                start_xz: DVec2::new(0.0, 2.0),
                heading_rad: 0.0,
                rise_m,
                run_m: 0.3,
                steps_up: 5,
                top_length_m: 1.0,
                steps_down: 5,
            },
        ],
    }
}

/// Flat ground with a ramp from z = 2 m at `angle_deg`: 5 m up, 1 m level, 5 m down (the
/// built-in `slope` at 10 degrees).
pub fn slope(angle_deg: f64) -> Terrain {
    Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Ramp {
                start_xz: DVec2::new(0.0, 2.0),
                heading_rad: 0.0,
                angle_rad: angle_deg.to_radians(),
                up_length_m: 5.0,
                top_length_m: 1.0,
                down_length_m: 5.0,
            },
        ],
    }
}

/// The built-in `terrain_path`'s hills: 0.1 m amplitude, 4 m wavelength.
pub fn hills() -> Terrain {
    Terrain {
        pieces: vec![TerrainPiece::Hills {
            amplitude_m: 0.1,
            wavelength_m: 4.0,
            offset_m: 0.0,
        }],
    }
}
