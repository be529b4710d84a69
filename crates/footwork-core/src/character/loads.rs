//! Stage 3, the loads: gravity and the external forces of this step (pushes, random pushes,
//! pulls, the rope) as impulses on the body, and the low-passed sustained load Eq 8 uses.

use glam::DVec3;

use super::{Character, StepContext, StepOutput};

impl Character {
    /// Stage 3: gravity and the external forces of this step, as impulses.
    pub(super) fn apply_external_forces(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        let (t0, t1) = (ctx.time_s, ctx.time_s + ctx.dt_s);
        let s = &mut self.state;
        let m = self.params.mass_kg;
        s.body.vel.y -= ctx.g * ctx.dt_s;
        let mut pushed_n_s = DVec3::ZERO;
        // Pushes at a point on the body.
        for p in &self.pushes {
            let j = p.impulse_in(t0, t1);
            if j != DVec3::ZERO {
                let at = s.body.pos + s.body.orientation * p.point_body_m;
                s.body.apply_impulse_at(j, at);
                pushed_n_s += j;
            }
        }
        if let Some(rp) = &mut self.random_pushes {
            if let Some(f) = rp.force_in(t1) {
                let j = f * ctx.dt_s;
                s.body.vel += j / m;
                pushed_n_s += j;
            }
        }
        s.push_impulse_delivered_n_s += pushed_n_s;
        // A shove: the pushes of the last moments changed the body's velocity by more than
        // `SHOVE_MPS`; the legs brace for `BRACE_S` (hard recovery steps, `leg_load_cap`).
        s.shove_mps = (s.shove_mps - SHOVE_FORGET_MPS2 * ctx.dt_s).max(0.0)
            + pushed_n_s.length() * s.body.inv_mass;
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
        if sustained != DVec3::ZERO {
            s.body.vel += sustained * (ctx.dt_s * s.body.inv_mass);
            s.pull_impulse_delivered_n_s += sustained * ctx.dt_s;
        }
        // First-order low-pass (time constant 0.3 s) of the sustained load for Eq 8.
        s.sustained_force_n += (sustained - s.sustained_force_n) * ctx.load_filter_alpha;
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
