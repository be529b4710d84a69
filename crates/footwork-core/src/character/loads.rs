//! Stage 3, the loads: the external forces of this step (gravity, pushes, random pushes,
//! pulls, the rope) gathered into one accumulator, [`ExternalLoads`], with gravity in it
//! once, and the low-passed sustained load Eq 8 uses. The stage writes no velocity: the
//! integrator (integrate.rs) applies the accumulator.

use glam::DVec3;

use super::{Character, StepContext, StepOutput};

/// The external loads of one step, on the body's CoM: what the integrator applies.
#[derive(Clone, Copy, Debug)]
pub(super) struct ExternalLoads {
    /// The pushes' impulse this step (pushes at a point and random pushes), N s, world.
    pub push_n_s: DVec3,
    /// The pushes' moment about the CoM, N m s, world.
    pub push_moment_n_m_s: DVec3,
    /// The step's constant forces per unit mass: gravity and the sustained loads (pulls,
    /// the rope), m/s^2, world. Applied over the step (rigid legs: before the leg solve;
    /// spring-damper legs: at each of the integrator's sub-steps).
    pub accel_mps2: DVec3,
}

impl ExternalLoads {
    /// The body's velocity change from everything but gravity over a step of `dt_s` under
    /// gravity `g` (m/s; `inv_mass` 1/kg): what a push did to a body that is down.
    pub fn velocity_change_without_gravity_mps(&self, inv_mass: f64, g: f64, dt_s: f64) -> DVec3 {
        self.push_n_s * inv_mass + (self.accel_mps2 + DVec3::Y * g) * dt_s
    }
}

impl Character {
    /// Stage 3: gravity and the external forces of this step, gathered (the velocity is
    /// left to the integrator); the shove and sustained-load records they feed.
    #[inline(always)]
    pub(super) fn external_loads(
        &mut self,
        ctx: &StepContext,
        out: &mut StepOutput,
    ) -> ExternalLoads {
        let (t0, t1) = (ctx.time_s, ctx.time_s + ctx.dt_s);
        let s = &mut self.state;
        let mut pushed_n_s = DVec3::ZERO;
        let mut push_moment_n_m_s = DVec3::ZERO;
        // Pushes at a point on the body.
        for p in &self.pushes {
            let j = p.impulse_in(t0, t1);
            if j != DVec3::ZERO {
                let r = s.body.orientation * p.point_body_m;
                push_moment_n_m_s += r.cross(j);
                pushed_n_s += j;
            }
        }
        if let Some(rp) = &mut self.random_pushes {
            if let Some(f) = rp.force_in(t1) {
                pushed_n_s += f * ctx.dt_s;
            }
        }
        s.push_impulse_delivered_n_s += pushed_n_s;
        // A shove: the pushes of the last moments changed the body's velocity by more than
        // `SHOVE_MPS`; the legs brace for `BRACE_S` (hard recovery steps, `leg_load_cap`).
        s.shove_mps = (s.shove_mps - SHOVE_FORGET_MPS2 * ctx.dt_s).max(0.0);
        if pushed_n_s != DVec3::ZERO {
            s.shove_mps += pushed_n_s.length() * s.body.inv_mass;
        }
        s.brace_left_s = if s.shove_mps > SHOVE_MPS {
            BRACE_S
        } else {
            (s.brace_left_s - ctx.dt_s).max(0.0)
        };
        // Sustained loads: pulls and the rope.
        let mut sustained = DVec3::ZERO;
        for p in &self.pulls {
            let j = p.impulse_in(t0, t1);
            sustained += j / ctx.dt_s;
        }
        if let Some(rope) = &self.rope {
            if let Some(b) = ctx.boxes.get(rope.box_id) {
                // At the box's centre (its `pos` is the bottom centre): the rope pulls the
                // box through its centre of mass, so the sliding box takes no moment.
                let attach = b.pos + DVec3::Y * b.half_extents_m.y;
                let f = rope.force_on_character(s.body.pos, s.body.vel, attach, b.vel);
                sustained += f;
                out.box_force = Some((rope.box_id, -f));
            }
        }
        let gravity_mps2 = DVec3::new(0.0, -ctx.g, 0.0);
        let accel_mps2 = if sustained != DVec3::ZERO {
            s.pull_impulse_delivered_n_s += sustained * ctx.dt_s;
            sustained * s.body.inv_mass + gravity_mps2
        } else {
            gravity_mps2
        };
        // First-order low-pass (time constant 0.3 s) of the sustained load for Eq 8 (no
        // load and none remembered: it stays zero).
        if sustained != DVec3::ZERO || s.sustained_force_n != DVec3::ZERO {
            s.sustained_force_n += (sustained - s.sustained_force_n) * ctx.load_filter_alpha;
        }
        ExternalLoads {
            push_n_s: pushed_n_s,
            push_moment_n_m_s,
            accel_mps2,
        }
    }
}

/// The velocity change from pushes above which a push is a shove the legs brace against,
/// m/s: 0.35 m/s is 25 N s on the 70 kg body, above the 5-20 N s a person shrugs off (those
/// keep the soft landing) and below the 30 N s walking floor of the push sweep.
const SHOVE_MPS: f64 = 0.35;

/// How fast the shove measure forgets a push, m/s^2: a 0.1 s push counts nearly whole.
const SHOVE_FORGET_MPS2: f64 = 1.0;

/// How long the legs brace after a shove, s: the two or three recovery steps.
const BRACE_S: f64 = 1.5;
