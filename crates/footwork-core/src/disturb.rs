//! External disturbances: pushes (force x duration at a point on the body), sustained pulls,
//! seeded random single-frame pushes, and a rope to a box dragged over the ground.

use glam::DVec3;

use crate::error::{check_range, check_vec, ParamError};
use crate::rng::SplitMix64;

/// A push: `force_n` applied from `start_s` for `duration_s` at `point_body_m`, a point fixed
/// in the body frame relative to the CoM (zero: at the CoM). The impulse delivered is exactly
/// `force_n * duration_s`: the steps it overlaps get `force * overlap`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Force, world frame, N.
    pub force_n: DVec3,
    /// Start time, s.
    pub start_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Point of application in the body frame, m from the CoM.
    pub point_body_m: DVec3,
}

impl Push {
    /// Checks the push's numbers.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_vec("push.force_n", self.force_n, 1.0e6)?;
        check_range("push.start_s", self.start_s, 0.0, 1.0e7)?;
        check_range("push.duration_s", self.duration_s, 0.0, 1.0e4)?;
        check_vec("push.point_body_m", self.point_body_m, 10.0)
    }

    /// Impulse (N s) this push delivers during the step [t0, t1).
    pub fn impulse_in(&self, t0: f64, t1: f64) -> DVec3 {
        let overlap = (t1.min(self.start_s + self.duration_s) - t0.max(self.start_s)).max(0.0);
        self.force_n * overlap
    }
}

/// A sustained pull: `force_n` from `start_s` until `end_s`, at the CoM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pull {
    /// Force, world frame, N.
    pub force_n: DVec3,
    /// Start time, s.
    pub start_s: f64,
    /// End time, s (infinity: for ever).
    pub end_s: f64,
}

impl Pull {
    /// Checks the pull's numbers.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_vec("pull.force_n", self.force_n, 1.0e5)?;
        check_range("pull.start_s", self.start_s, 0.0, 1.0e7)?;
        if self.end_s.is_nan() || self.end_s < self.start_s {
            return Err(ParamError::new("pull.end_s", self.end_s, ">= start_s"));
        }
        Ok(())
    }

    /// Impulse (N s) delivered during [t0, t1).
    pub fn impulse_in(&self, t0: f64, t1: f64) -> DVec3 {
        let overlap = (t1.min(self.end_s) - t0.max(self.start_s)).max(0.0);
        self.force_n * overlap
    }
}

/// Random single-frame horizontal pushes at the CoM, from a seed: intervals uniform in
/// [`min_interval_s`, `max_interval_s`], magnitudes uniform in [`min_force_n`, `max_force_n`],
/// directions uniform in the horizontal plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomPushes {
    /// Seed of the generator.
    pub seed: u64,
    /// First possible push time, s.
    pub start_s: f64,
    /// Last possible push time, s.
    pub end_s: f64,
    /// Shortest interval between pushes, s.
    pub min_interval_s: f64,
    /// Longest interval between pushes, s.
    pub max_interval_s: f64,
    /// Smallest force, N (applied for one step).
    pub min_force_n: f64,
    /// Largest force, N.
    pub max_force_n: f64,
}

impl RandomPushes {
    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("random_pushes.start_s", self.start_s, 0.0, 1.0e7)?;
        check_range("random_pushes.end_s", self.end_s, self.start_s, 1.0e7)?;
        check_range(
            "random_pushes.min_interval_s",
            self.min_interval_s,
            0.01,
            1.0e4,
        )?;
        check_range(
            "random_pushes.max_interval_s",
            self.max_interval_s,
            self.min_interval_s,
            1.0e4,
        )?;
        check_range("random_pushes.min_force_n", self.min_force_n, 0.0, 1.0e6)?;
        check_range(
            "random_pushes.max_force_n",
            self.max_force_n,
            self.min_force_n,
            1.0e6,
        )
    }
}

/// Run-time state of a random push schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RandomPushState {
    pub params: RandomPushes,
    pub rng: SplitMix64,
    pub next_time_s: f64,
}

impl RandomPushState {
    pub fn new(params: RandomPushes) -> Self {
        let mut rng = SplitMix64::new(params.seed);
        let next_time_s = params.start_s + rng.range(params.min_interval_s, params.max_interval_s);
        Self {
            params,
            rng,
            next_time_s,
        }
    }

    /// The force (N) of a push due before `t1` (the end of this step), if one is.
    pub fn force_in(&mut self, t1: f64) -> Option<DVec3> {
        if self.next_time_s >= t1 || self.next_time_s > self.params.end_s {
            return None;
        }
        let p = self.params;
        let angle = self.rng.range(0.0, 2.0 * core::f64::consts::PI);
        let magnitude = self.rng.range(p.min_force_n, p.max_force_n);
        self.next_time_s += self.rng.range(p.min_interval_s, p.max_interval_s);
        Some(DVec3::new(libm::sin(angle), 0.0, libm::cos(angle)) * magnitude)
    }
}

/// A rope from the character's CoM to a box: a one-sided spring-damper (it pulls, never
/// pushes) of `length_m` rest length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rope {
    /// Index of the box in the world.
    pub box_id: usize,
    /// Rest length, m.
    pub length_m: f64,
    /// Stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping, N s/m.
    pub damping_n_s_per_m: f64,
}

impl Rope {
    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("rope.length_m", self.length_m, 0.1, 100.0)?;
        check_range("rope.stiffness_n_per_m", self.stiffness_n_per_m, 1.0, 1.0e6)?;
        check_range("rope.damping_n_s_per_m", self.damping_n_s_per_m, 0.0, 1.0e5)
    }

    /// Tension force on the character (N, world) for attachment `a` with velocity `va` and
    /// box position `b` with velocity `vb`; the box feels the opposite.
    pub fn force_on_character(&self, a: DVec3, va: DVec3, b: DVec3, vb: DVec3) -> DVec3 {
        let d = b - a;
        let dist = d.length();
        if dist < 1e-9 {
            return DVec3::ZERO;
        }
        let u = d / dist;
        let stretch = dist - self.length_m;
        if stretch <= 0.0 {
            return DVec3::ZERO;
        }
        let rate = (vb - va).dot(u);
        let tension = (self.stiffness_n_per_m * stretch + self.damping_n_s_per_m * rate).max(0.0);
        u * tension
    }
}

/// A box on the ground, a point mass sliding with Coulomb friction (static = kinetic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragBox {
    /// Position of the box's bottom centre, m.
    pub pos: DVec3,
    /// Velocity, m/s.
    pub vel: DVec3,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Friction coefficient with the ground.
    pub friction_coefficient: f64,
    /// Half extents (x, y, z), m.
    pub half_extents_m: DVec3,
}

impl DragBox {
    /// Checks the numbers.
    pub fn validate(&self, index: usize) -> Result<(), ParamError> {
        let f = |n: &str| format!("world.boxes[{index}].{n}");
        check_vec(&f("pos"), self.pos, 1.0e5)?;
        check_range(&f("mass_kg"), self.mass_kg, 0.1, 1.0e4)?;
        check_range(
            &f("friction_coefficient"),
            self.friction_coefficient,
            0.0,
            5.0,
        )?;
        check_range(&f("half_extents_m.x"), self.half_extents_m.x, 0.01, 10.0)?;
        check_range(&f("half_extents_m.y"), self.half_extents_m.y, 0.01, 10.0)?;
        check_range(&f("half_extents_m.z"), self.half_extents_m.z, 0.01, 10.0)
    }

    /// Advances the box by `dt_s` under the horizontal force `force_n`, on ground of height
    /// `ground_m`: it sticks while the force is within the static friction and slides with
    /// kinetic friction that never reverses its motion within a step.
    pub fn integrate(&mut self, force_n: DVec3, ground_m: f64, g: f64, dt_s: f64) {
        let f_h = DVec3::new(force_n.x, 0.0, force_n.z);
        let friction_max = self.friction_coefficient * self.mass_kg * g;
        let speed = self.vel.length();
        if speed < 1e-9 && f_h.length() <= friction_max {
            self.vel = DVec3::ZERO;
        } else {
            let v_pred = self.vel + f_h * (dt_s / self.mass_kg);
            let dir = if speed > 1e-9 {
                self.vel / speed
            } else {
                v_pred.normalize_or_zero()
            };
            let dv_friction = friction_max * dt_s / self.mass_kg;
            let along = v_pred.dot(dir);
            // Friction removes at most the velocity along the sliding direction.
            self.vel = v_pred - dir * dv_friction.min(along.max(0.0));
        }
        self.pos += self.vel * dt_s;
        self.pos.y = ground_m;
        self.vel.y = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_impulse_is_exact_across_unaligned_steps() {
        let p = Push {
            force_n: DVec3::new(400.0, 0.0, 0.0),
            start_s: 0.105,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        };
        let mut total = DVec3::ZERO;
        for i in 0..100 {
            total += p.impulse_in(i as f64 * 0.01, (i + 1) as f64 * 0.01);
        }
        assert!((total.x - 40.0).abs() < 1e-9);
    }

    #[test]
    fn box_sticks_under_static_friction_and_slides_above() {
        let mut b = DragBox {
            pos: DVec3::ZERO,
            vel: DVec3::ZERO,
            mass_kg: 10.0,
            friction_coefficient: 0.5,
            half_extents_m: DVec3::splat(0.2),
        };
        b.integrate(DVec3::new(40.0, 0.0, 0.0), 0.0, 9.8, 0.01);
        assert_eq!(b.pos, DVec3::ZERO);
        for _ in 0..100 {
            b.integrate(DVec3::new(59.0, 0.0, 0.0), 0.0, 9.8, 0.01);
        }
        // a = (59 - 49) / 10 = 1 m/s^2 for 1 s.
        assert!((b.vel.x - 1.0).abs() < 0.02, "{}", b.vel.x);
    }
}
