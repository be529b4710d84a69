//! Stage 8, the swing: the swing foot's arc toward the foothold re-planned every step
//! (`planner::plan_foothold`); feet in flight follow the body's rotation.

use glam::DVec3;

use super::shared::{horizontal, xz, Desired};
use super::state::{FootContact, Side, SwingClearance};
use super::{Character, StepContext};
use crate::planner::{plan_foothold, Foothold, FootholdInputs};

impl Character {
    /// Stage 8, for the foot on `side`: a swing foot moves toward its re-planned foothold, a
    /// foot in flight follows the body; returns what a swing's plan asks of the next step.
    /// `hips`: the hips (left, right) where the body is now (the stage does not move it).
    #[inline(always)]
    pub(super) fn move_foot(
        &mut self,
        ctx: &StepContext,
        side: Side,
        v_cmd: Desired,
        hips: [DVec3; 2],
    ) -> Option<SwingDemand> {
        let hip = hips[side.index()];
        let mut demand = None;
        let leg_length_m = match self.state.feet[side.index()].contact {
            FootContact::Stance => (hip - self.state.feet[side.index()].pos_world).length(),
            FootContact::Flight => {
                let rot = self.state.body.orientation;
                let f = &mut self.state.feet[side.index()];
                let mut p = hip + rot * f.flight_offset_body;
                // Not into the ground: a foot left behind a body thrown forward skims it
                // until it lands (stage 9).
                p.y = p.y.max(ctx.surface.height(p.x, p.z));
                f.pos_world = p;
                (hip - f.pos_world).length()
            }
            // The last walking swing before a run is aimed as a running one.
            FootContact::Swing if self.swings_for_running() => {
                self.move_running_foot(ctx, side, v_cmd)
            }
            FootContact::Swing => {
                let plan = self.plan_foothold(ctx, side, v_cmd, hips);
                let stance_side = side.other();
                let (target, limited) = (plan.pos_world, plan.held_short_by_terrain);
                // A foothold held short by the terrain caps the speed the gait may push
                // for, so the body does not outrun its feet (stairs).
                let stance_pos = self.state.feet[stance_side.index()].pos_world;
                let quick = QUICK_STEP_FRACTION * self.params.swing_duration_s;
                let speed_limit_mps = if limited {
                    ((horizontal(target) - horizontal(stance_pos)).length() / quick).max(0.2)
                } else {
                    self.params.max_speed_mps
                };
                if limited || plan.urgent {
                    let f = &mut self.state.feet[side.index()];
                    f.swing_duration_s = f.swing_duration_s.min(quick);
                }
                // Going down: the stance knee yields by the drop so the swing leg reaches.
                let drop = (stance_pos.y - target.y).clamp(0.0, 0.4);
                demand = Some(SwingDemand {
                    stance: stance_side,
                    stance_leg_target_length_m: self.params.leg_rest_length_m - drop,
                    speed_limit_mps,
                });
                let clearance = self.params.swing_clearance_m;
                let max_move_m = self.max_swing_foot_move_m(ctx);
                let f = &mut self.state.feet[side.index()];
                let duration = f.swing_duration_s;
                f.swing_target = target;
                f.swing_time_s += ctx.dt_s;
                let tau = (f.swing_time_s / duration).min(1.0);
                let s = tau * tau * (3.0 - 2.0 * tau);
                let start = f.swing_start;
                let mut p = start + (target - start) * s;
                // Lift over the highest terrain between the footholds (sampled again
                // only when the foothold has moved by more than 2 cm).
                let resample = match f.clearance {
                    Some(c) => (target - c.for_target_world).length_squared() > 4e-4,
                    None => true,
                };
                let sampled_top = match f.clearance {
                    Some(c) if !resample => c.top_m,
                    _ => {
                        let mut top = start.y.max(target.y);
                        match ctx.surface.level_ground_m {
                            // One plane: every sample would be its height.
                            Some(h) => top = top.max(h),
                            None => {
                                for k in 1..8 {
                                    let q = start + (target - start) * (k as f64 / 8.0);
                                    let y = ctx.surface.at(q.x, q.z).height_m;
                                    top = top.max(y);
                                }
                            }
                        }
                        f.clearance = Some(SwingClearance {
                            top_m: top,
                            for_target_world: target,
                        });
                        top
                    }
                };
                let top = sampled_top.max(start.y.max(target.y));
                let base = start.y + (target.y - start.y) * s;
                p.y = base + 4.0 * tau * (1.0 - tau) * (top - base.min(top) + clearance);
                // At most the fastest a swing foot moves: a foothold re-planned late in the
                // swing (a quick step's new prediction) is reached over a few steps rather
                // than in one (update_gait lands the foot once it is there).
                let moved = p - f.pos_world;
                if moved.length_squared() > max_move_m * max_move_m {
                    p = f.pos_world + moved * (max_move_m / moved.length());
                }
                let here = ctx.surface.height(p.x, p.z);
                if tau < 1.0 {
                    p.y = p.y.max(here + 0.01);
                }
                // A swing foot never hangs farther than the leg reaches.
                let d = p - hip;
                let l = self.params.leg_rest_length_m;
                let d_sq = d.length_squared();
                let length = if d_sq > l * l {
                    p = hip + d * (l / d_sq.sqrt());
                    (hip - p).length()
                } else {
                    // |hip - p| is |d|: the same bits without a second square.
                    d_sq.sqrt()
                };
                f.pos_world = p;
                length
            }
        };
        self.state.feet[side.index()].leg_length_m = leg_length_m;
        demand
    }

    /// The farthest a swing foot moves in one step, m: [`MAX_SWING_FOOT_SPEED`] times the
    /// leg's natural speed `sqrt(g l)`, over the step.
    #[inline(always)]
    pub(super) fn max_swing_foot_move_m(&self, ctx: &StepContext) -> f64 {
        MAX_SWING_FOOT_SPEED * self.model.natural_speed_mps * ctx.dt_s
    }

    /// The swing foot's foothold this step: [`plan_foothold`] of the character's state, its
    /// hips (left, right) `hips`.
    #[inline(always)]
    fn plan_foothold(
        &self,
        ctx: &StepContext,
        side: Side,
        v_cmd: Desired,
        hips: [DVec3; 2],
    ) -> Foothold {
        let stance_side = side.other();
        let swing = &self.state.feet[side.index()];
        let inputs = FootholdInputs {
            side_sign: side.sign(),
            stance_foot: self.state.feet[stance_side.index()].pos_world,
            recovering_from_shove: self.state.brace_left_s > 0.0,
            stance_hip: hips[stance_side.index()],
            swing_hip: hips[side.index()],
            hip_half_width_m: self.hip_half_width_m(),
            com: self.state.body.pos,
            com_vel: self.state.body.vel,
            swing_duration_s: if self.lands_on_a_straight_leg(ctx, v_cmd) {
                super::gait::STRAIGHT_LEG_PLANNED_SHARE * swing.swing_duration_s
            } else {
                swing.swing_duration_s
            },
            swing_time_s: swing.swing_time_s,
            step_duration_s: self.step_timing().0,
            heading_left_xz: xz(self.heading_frame_field(self.state.heading_rad, |h| h.left)),
            desired_speed_mps: v_cmd.speed,
            desired_dir_xz: xz(v_cmd.dir),
            desired_vel_xz: xz(v_cmd.vel),
            sustained_force_n: self.state.sustained_force_n,
            g: ctx.g,
            inv_g: ctx.inv_g,
        };
        plan_foothold(&self.params, &inputs, &ctx.surface)
    }
}

/// What a swing's plan asks of the next step (written into the state by the step).
#[derive(Clone, Copy)]
pub(super) struct SwingDemand {
    /// The stance foot.
    pub stance: Side,
    /// The length its leg is driven toward, m: rest, less the drop to a lower foothold.
    pub stance_leg_target_length_m: f64,
    /// The speed the footholds allow, m/s (less than the maximum when the terrain holds
    /// the foothold short).
    pub speed_limit_mps: f64,
}

/// A swing held short by the terrain lasts this fraction of the nominal swing.
const QUICK_STEP_FRACTION: f64 = 0.6;

/// The fastest a walking swing foot moves, in units of the leg's natural speed `sqrt(g l)`
/// (6: 18.8 m/s for a 1 m leg, 0.19 m in a 10 ms step; a walking swing peaks near 3 m/s, a
/// quick recovery step near 7).
const MAX_SWING_FOOT_SPEED: f64 = 6.0;
