//! Metrics: what the runner measures of each character while a scene runs (distances, speeds,
//! heights, step-to-step speeds) and the time series it samples (the trace and footprints),
//! and of the shared world (plank displacement, box travel).

use footwork_core::glam::DVec3;
use footwork_core::{Character, FootContact, FootstepEvent, Gait, Side, SupportBody, World};

use super::{
    horizontal, knee_bend_deg, CharacterMetrics, CharacterTrace, Footprint, GaitShare, PushRecord,
};

/// The running sums of one character's motion.
pub(super) struct MotionStats {
    /// Horizontal CoM position at the start, m.
    start_xz: DVec3,
    /// Horizontal CoM position after the previous step, m.
    prev_xz: DVec3,
    /// Horizontal length of the CoM's path so far, m.
    path_length_m: f64,
    /// Sum of the horizontal speed after the settle time, m/s.
    speed_sum: f64,
    /// Sum of the squared horizontal speed after the settle time, m^2/s^2.
    speed_sq_sum: f64,
    /// Steps after the settle time.
    speed_count: u64,
    /// Lowest and highest CoM height above the terrain under it, m.
    height_range: [f64; 2],
    /// Sum of the horizontal speed since the last touchdown, m/s.
    interval_speed_sum: f64,
    /// Steps since the last touchdown.
    interval_samples: u64,
    /// Mean horizontal speed between consecutive touchdowns after the settle time, m/s.
    step_mean_speeds: Vec<f64>,
    /// Steps after which the character was standing, walking and running.
    gait_steps: [u64; 3],
}

impl MotionStats {
    /// The sums of a character whose CoM starts at `start_pos` (world, m).
    pub(super) fn new(start_pos: DVec3) -> Self {
        let p = horizontal(start_pos);
        Self {
            start_xz: p,
            prev_xz: p,
            path_length_m: 0.0,
            speed_sum: 0.0,
            speed_sq_sum: 0.0,
            speed_count: 0,
            height_range: [f64::INFINITY, f64::NEG_INFINITY],
            interval_speed_sum: 0.0,
            interval_samples: 0,
            step_mean_speeds: Vec::new(),
            gait_steps: [0; 3],
        }
    }

    /// A touchdown at `time_s`: closes the interval since the previous one (counted when after
    /// `settle_s`).
    pub(super) fn on_touchdown(&mut self, time_s: f64, settle_s: f64) {
        if self.interval_samples > 0 && time_s > settle_s {
            self.step_mean_speeds
                .push(self.interval_speed_sum / self.interval_samples as f64);
        }
        self.interval_speed_sum = 0.0;
        self.interval_samples = 0;
    }

    /// Takes in the state after a step that ended at `t1` (s).
    pub(super) fn after_step(&mut self, world: &World, ch: &Character, t1: f64, settle_s: f64) {
        let s = &ch.state;
        self.gait_steps[match s.gait {
            Gait::Standing => 0,
            Gait::Walking => 1,
            Gait::Running => 2,
        }] += 1;
        let xz = horizontal(s.body.pos);
        self.path_length_m += (xz - self.prev_xz).length();
        self.prev_xz = xz;
        let speed = horizontal(s.body.vel).length();
        self.interval_speed_sum += speed;
        self.interval_samples += 1;
        if t1 > settle_s {
            self.speed_sum += speed;
            self.speed_sq_sum += speed * speed;
            self.speed_count += 1;
        }
        let ground = world.surface(s.body.pos.x, s.body.pos.z).0;
        let h = s.body.pos.y - ground;
        self.height_range = [self.height_range[0].min(h), self.height_range[1].max(h)];
    }

    /// The metrics of character `name` at the end of a run of `sim_time_s`.
    pub(super) fn finish(
        &self,
        name: &str,
        ch: &Character,
        settle_s: f64,
        sim_time_s: f64,
        pushes: Vec<PushRecord>,
    ) -> CharacterMetrics {
        let s = &ch.state;
        let n = self.speed_count.max(1) as f64;
        let mean = self.speed_sum / n;
        let var = (self.speed_sq_sum / n - mean * mean).max(0.0);
        let rest = ch.params.leg_rest_length_m;
        CharacterMetrics {
            name: name.to_string(),
            fell: s.fall_time_s.is_some(),
            fall_time_s: s.fall_time_s,
            steps: s.steps,
            slips: s.slips,
            slip_distance_m: s.feet.iter().map(|f| f.slip_distance_m).sum(),
            distance_m: (horizontal(s.body.pos) - self.start_xz).length(),
            path_length_m: self.path_length_m,
            mean_speed_mps: if sim_time_s > 0.0 {
                self.path_length_m / sim_time_s
            } else {
                0.0
            },
            cruise_speed_mps: mean,
            cruise_speed_std_mps: var.sqrt(),
            step_speed_std_mps: std_dev(&self.step_mean_speeds),
            settle_s,
            goal_reached: s.goal_reached,
            peak_leg_force_body_weights: s.peak_leg_force_body_weights,
            com_height_range_m: if self.height_range[0].is_finite() {
                self.height_range
            } else {
                [0.0, 0.0]
            },
            final_leg_length_fraction: [
                s.feet[0].leg_length_m / rest,
                s.feet[1].leg_length_m / rest,
            ],
            final_position_m: s.body.pos.to_array(),
            pushes,
            gait_share: self.gait_share(),
        }
    }

    /// The share of the steps so far in each gait (all 0 before the first step).
    fn gait_share(&self) -> GaitShare {
        let total: u64 = self.gait_steps.iter().sum();
        let share = |n: u64| {
            if total == 0 {
                0.0
            } else {
                n as f64 / total as f64
            }
        };
        GaitShare {
            standing: share(self.gait_steps[0]),
            walking: share(self.gait_steps[1]),
            running: share(self.gait_steps[2]),
        }
    }
}

impl CharacterTrace {
    /// An empty trace of character `id` whose first footprints are the feet standing at the
    /// start.
    pub(super) fn starting(world: &World, id: usize) -> Self {
        let footprints = world
            .frame(id)
            .map(|f| {
                f.feet
                    .iter()
                    .zip(["left", "right"])
                    .filter(|(foot, _)| foot.contact == FootContact::Stance)
                    .map(|(foot, side)| Footprint {
                        time_s: 0.0,
                        foot: side,
                        pos_m: foot.pos_world.to_array(),
                        on_plank: foot.support != SupportBody::Ground,
                    })
                    .collect()
            })
            .unwrap_or_default();
        Self {
            footprints,
            ..Self::default()
        }
    }

    /// Appends a sample of character `id` as the world is now.
    pub(super) fn sample(&mut self, world: &World, id: usize) {
        let Some(f) = world.frame(id) else { return };
        let rest = f.leg_rest_length_m;
        let p = f.com_pos_world;
        let ground = world.surface(p.x, p.z).0;
        self.time_s.push(f.time_s);
        self.com_m.push(p.to_array());
        self.speed_mps.push(horizontal(f.com_vel_world).length());
        self.com_height_m.push(p.y - ground);
        let legs = [f.feet[0].leg_length_m, f.feet[1].leg_length_m];
        self.leg_length_m.push(legs);
        self.knee_bend_deg
            .push([knee_bend_deg(legs[0], rest), knee_bend_deg(legs[1], rest)]);
        self.stance.push([
            f.feet[0].contact == FootContact::Stance,
            f.feet[1].contact == FootContact::Stance,
        ]);
    }

    /// Records a touchdown event as a footprint.
    pub(super) fn touchdown(&mut self, ev: &FootstepEvent) {
        self.footprints.push(Footprint {
            time_s: ev.time_s,
            foot: if ev.foot == Side::Left {
                "left"
            } else {
                "right"
            },
            pos_m: ev.pos_world.to_array(),
            on_plank: ev.support != SupportBody::Ground,
        });
    }
}

/// What the runner measures of the shared world: the planks' displacement over time and the
/// boxes' travel.
pub(super) struct WorldTrace {
    /// Largest plank displacement from rest at any step, m.
    pub(super) max_plank_m: f64,
    /// Sample times of the plank trace, s.
    pub(super) plank_time_s: Vec<f64>,
    /// Largest plank displacement at each sample, m.
    pub(super) plank_displacement_m: Vec<f64>,
    /// Each box's position at the start, m.
    box_start: Vec<DVec3>,
}

impl WorldTrace {
    /// The trace of a world at its start (no sample yet).
    pub(super) fn starting(world: &World) -> Self {
        Self {
            max_plank_m: 0.0,
            plank_time_s: Vec::new(),
            plank_displacement_m: Vec::new(),
            box_start: world.boxes().iter().map(|b| b.pos).collect(),
        }
    }

    /// Takes in the world after a step.
    pub(super) fn after_step(&mut self, world: &World) {
        if let Some(b) = world.bridge() {
            self.max_plank_m = self.max_plank_m.max(b.max_displacement_m());
        }
    }

    /// Appends a sample of the world as it is now.
    pub(super) fn sample(&mut self, world: &World) {
        self.plank_time_s.push(world.time_s());
        self.plank_displacement_m
            .push(world.bridge().map_or(0.0, |b| b.max_displacement_m()));
    }

    /// The horizontal distance each box travelled from its start, m.
    pub(super) fn box_travel_m(&self, world: &World) -> Vec<f64> {
        world
            .boxes()
            .iter()
            .zip(&self.box_start)
            .map(|(b, s)| horizontal(b.pos - *s).length())
            .collect()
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
