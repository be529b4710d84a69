//! Gait figures of a character walking straight on its own: cadence, step length, the share
//! of frames in double support and in flight, the largest CoM velocity change in one frame and
//! the peak ground force, measured the way issue 15 states its targets.

use footwork_core::*;
use glam::DVec3;

use super::scenes::walk_along_z;

/// What one straight walk (or run) measures over its window.
#[derive(Debug, Clone, Copy)]
pub struct GaitFigures {
    /// Commanded speed, m/s.
    pub commanded_speed_mps: f64,
    /// Mean forward speed over the window, m/s.
    pub mean_speed_mps: f64,
    /// Touchdowns per minute.
    pub cadence_steps_per_min: f64,
    /// Mean forward distance between successive touchdowns, m.
    pub step_length_m: f64,
    /// Share of frames with both feet in stance.
    pub double_support_share: f64,
    /// Share of frames with no foot in stance.
    pub flight_share: f64,
    /// Largest change of the CoM velocity between two successive frames, m/s.
    pub max_velocity_change_per_frame_mps: f64,
    /// Largest impulse one foot passed to the body in one frame, in body weights
    /// (`|impulse| / (m g dt)`).
    pub peak_foot_force_body_weights: f64,
    /// Largest total force of the ground on the body in one frame (every leg, the ankle and
    /// the push-off together), in body weights: `|m dv + m g dt y| / (m g dt)`. With no other
    /// external force this is what the feet carry together, an upper bound of each leg's force.
    pub peak_ground_force_body_weights: f64,
    /// Whether the character fell during the run.
    pub fell: bool,
}

impl GaitFigures {
    /// The peak leg force as issue 15 counts it: the larger of the foot impulses and the
    /// ground's total force (the push-off acts on the body through the trailing foot but is
    /// not kept in that foot's impulse once it lifts).
    pub fn peak_leg_force_body_weights(&self) -> f64 {
        self.peak_foot_force_body_weights
            .max(self.peak_ground_force_body_weights)
    }

    /// Cadence in units of the leg's natural frequency: steps per second times `sqrt(l/g)`.
    pub fn dimensionless_cadence(&self, leg_m: f64, g: f64) -> f64 {
        self.cadence_steps_per_min / 60.0 * (leg_m / g).sqrt()
    }

    /// One table row for the logs.
    pub fn row(&self) -> String {
        format!(
            "| {:.1} | {:.3} | {:.0} | {:.3} | {:.0}% | {:.0}% | {:.3} | {:.2} |",
            self.commanded_speed_mps,
            self.mean_speed_mps,
            self.cadence_steps_per_min,
            self.step_length_m,
            100.0 * self.double_support_share,
            100.0 * self.flight_share,
            self.max_velocity_change_per_frame_mps,
            self.peak_leg_force_body_weights(),
        )
    }
}

/// The header of [`GaitFigures::row`].
pub const TABLE_HEADER: &str = "| speed | mean speed | cadence (steps/min) | step length (m) | \
double support | flight | largest dv in a frame (m/s) | peak leg force (BW) |";

/// Walks a character of `params` straight along +Z on flat ground at `speed_mps` (a velocity
/// command from the start), lets the gait settle for `warmup_s`, and measures `window_s`.
pub fn measure_straight_gait(
    params: CharacterParams,
    speed_mps: f64,
    warmup_s: f64,
    window_s: f64,
) -> GaitFigures {
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, walk_along_z(speed_mps)).unwrap();
    let dt = w.dt_s();
    let g = w.gravity_mps2();
    let mass = w.character(id).unwrap().params.mass_kg;
    w.step_n((warmup_s / dt).round() as u64).unwrap();
    let frames = (window_s / dt).round() as u64;
    let z0 = w.state(id).unwrap().body.pos.z;
    let mut last_vel = w.state(id).unwrap().body.vel;
    let mut touchdowns: Vec<(f64, f64)> = Vec::new();
    let (mut double, mut flight) = (0u64, 0u64);
    let mut max_dv: f64 = 0.0;
    let mut peak_foot: f64 = 0.0;
    let mut peak_ground: f64 = 0.0;
    let weight_impulse = mass * g * dt;
    for _ in 0..frames {
        w.step().unwrap();
        let f = w.frame(id).unwrap();
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                touchdowns.push((e.time_s, e.pos_world.z));
            }
        }
        let stance = f
            .feet
            .iter()
            .filter(|ft| ft.contact == FootContact::Stance)
            .count();
        match stance {
            2 => double += 1,
            0 => flight += 1,
            _ => {}
        }
        let dv = f.com_vel_world - last_vel;
        last_vel = f.com_vel_world;
        max_dv = max_dv.max(dv.length());
        let ground = mass * dv + DVec3::Y * (mass * g * dt);
        peak_ground = peak_ground.max(ground.length() / weight_impulse);
        for ft in &f.feet {
            peak_foot = peak_foot.max(ft.impulse_n_s.length() / weight_impulse);
        }
    }
    let s = w.state(id).unwrap();
    let (cadence, step_length) = match (touchdowns.first(), touchdowns.last()) {
        (Some(a), Some(b)) if touchdowns.len() >= 3 => {
            let n = (touchdowns.len() - 1) as f64;
            (60.0 * n / (b.0 - a.0), (b.1 - a.1) / n)
        }
        _ => (0.0, 0.0),
    };
    GaitFigures {
        commanded_speed_mps: speed_mps,
        mean_speed_mps: (s.body.pos.z - z0) / window_s,
        cadence_steps_per_min: cadence,
        step_length_m: step_length,
        double_support_share: double as f64 / frames as f64,
        flight_share: flight as f64 / frames as f64,
        max_velocity_change_per_frame_mps: max_dv,
        peak_foot_force_body_weights: peak_foot,
        peak_ground_force_body_weights: peak_ground,
        fell: s.fall_time_s.is_some(),
    }
}
