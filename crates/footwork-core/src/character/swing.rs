//! Stage 8, the swing: the swing foot's path toward the foothold re-planned every step
//! (`planner::plan_foothold`), re-planned itself from the foot's position and velocity, and
//! the reference arc the gait's landing rule reads; feet in flight follow the body's rotation.

use glam::DVec3;

use super::shared::{horizontal, xz, Desired};
use super::state::{FootContact, Side, SwingClearance};
use super::swing_path::{hermite_at, segment_duration_s, PathPoint};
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
        let before = self.state.feet[side.index()].pos_world;
        let walking_swing = self.state.feet[side.index()].contact == FootContact::Swing
            && !self.swings_for_running();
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
                let (length, swing_demand) = self.move_walking_swing_foot(ctx, side, v_cmd, hips);
                demand = Some(swing_demand);
                length
            }
        };
        let f = &mut self.state.feet[side.index()];
        f.leg_length_m = leg_length_m;
        // The velocity the next re-plan starts from: a walking swing sets its own, a foot
        // on the ground has none, any other moved as the stage moved it.
        match f.contact {
            FootContact::Stance => f.swing_vel_mps = DVec3::ZERO,
            _ if !walking_swing => f.swing_vel_mps = (f.pos_world - before) / ctx.dt_s,
            _ => {}
        }
        if !walking_swing {
            f.swing_reference_world = f.pos_world;
        }
        demand
    }

    /// Stage 8 for a walking swing foot on `side`: the foothold re-planned, then one step
    /// along the path from where the foot is, at its velocity, to that foothold (see
    /// [`Self::step_along_swing_path`]). Returns the leg's length and what the plan asks of
    /// the next step.
    #[inline(always)]
    fn move_walking_swing_foot(
        &mut self,
        ctx: &StepContext,
        side: Side,
        v_cmd: Desired,
        hips: [DVec3; 2],
    ) -> (f64, SwingDemand) {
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
        let demand = SwingDemand {
            stance: stance_side,
            stance_leg_target_length_m: self.params.leg_rest_length_m - drop,
            speed_limit_mps,
        };
        let recovering = limited || plan.urgent || self.swing_is_a_recovery(side);
        let length = self.step_along_swing_path(ctx, side, v_cmd, hips, target, recovering);
        (length, demand)
    }

    /// One step of the swing foot on `side` toward `target` (world, on the surface). Two
    /// paths: the reference arc (`Foot::swing_reference_world`: a smoothstep from the
    /// swing's start toward the foothold, at most [`MAX_SWING_FOOT_SPEED`] per step, within
    /// the leg's reach), which the gait's landing rule reads; and the foot's own. The foot
    /// leaves the ground rising at [`SWING_LIFT_OFF_RISE_SPEED`] and, on a level step of a
    /// steady walk, moving with the body. Its horizontal follows a cubic Hermite segment from
    /// its position and velocity to the foothold (on a level step, where the foothold's motion
    /// takes it: [`SWING_FOOTHOLD_LEAD_SHARE`]), matching the foothold's own motion (up to
    /// [`SWING_FOOTHOLD_TRACKING_SPEED`]),
    /// arriving at the swing's full time (where the pose's timing expects it); its height
    /// rises on one segment to the apex over the highest terrain between the footholds (plus
    /// the clearance) at [`SWING_APEX_SHARE`] of the swing's landing time (90% of the swing
    /// for a straight-leg landing), then descends on another to the foothold by then, arriving at
    /// [`SWING_LANDING_SPEED`] downward. A segment whose goal is too near in time for
    /// [`MAX_SWING_FOOT_ACCELERATION`] (a foothold moved late) takes longer, up to
    /// [`SWING_LATE_SHARE`] of the swing more. `recovering` (a quick or urgent step, one held
    /// short by the terrain, or bracing): the foot is on the reference arc, which lands in
    /// time. Returns the leg's length, m.
    #[inline(always)]
    fn step_along_swing_path(
        &mut self,
        ctx: &StepContext,
        side: Side,
        v_cmd: Desired,
        hips: [DVec3; 2],
        target: DVec3,
        recovering: bool,
    ) -> f64 {
        let hip = hips[side.index()];
        let clearance = self.params.swing_clearance_m;
        let max_move_m = self.max_swing_foot_move_m(ctx);
        let landing_share = self.landing_share(ctx, v_cmd, side);
        let max_acceleration_mps2 = ctx.g * MAX_SWING_FOOT_ACCELERATION;
        let landing_speed_mps = SWING_LANDING_SPEED * self.model.natural_speed_mps;
        let level = self.on_a_level_step(side.other());
        // The velocity a swing foot leaves the ground with, in the swing's first step only.
        let lift_off_vel = (self.state.feet[side.index()].swing_time_s == 0.0).then(|| {
            let body_vel = horizontal(self.state.body.vel);
            let steady = (body_vel - horizontal(v_cmd.vel)).length()
                <= STEADY_LIFT_OFF_SPEED_ERROR * self.model.natural_speed_mps;
            let lift_off_forward = if steady && level {
                body_vel
            } else {
                DVec3::ZERO
            };
            lift_off_forward + DVec3::Y * (SWING_LIFT_OFF_RISE_SPEED * self.model.natural_speed_mps)
        });
        let f = &mut self.state.feet[side.index()];
        // The foothold's own motion (the plan follows the body's prediction), which the foot
        // matches as it arrives, up to [`SWING_FOOTHOLD_TRACKING_SPEED`].
        let foothold_vel = if f.swing_time_s == 0.0 {
            DVec3::ZERO
        } else {
            let v = horizontal(target - f.swing_target) / ctx.dt_s;
            let most = SWING_FOOTHOLD_TRACKING_SPEED * self.model.natural_speed_mps;
            let speed_sq = v.length_squared();
            if speed_sq > most * most {
                v * (most / speed_sq.sqrt())
            } else {
                v
            }
        };
        f.swing_target = target;
        // The time the path starts from (this step's start) and the swing's landing time.
        let now_s = f.swing_time_s;
        f.swing_time_s += ctx.dt_s;
        let landing_s = landing_share * f.swing_duration_s;
        let latest_s = landing_s + SWING_LATE_SHARE * f.swing_duration_s;
        let start = f.swing_start;
        // Lift over the highest terrain between the footholds (sampled again only when the
        // foothold has moved by more than 2 cm).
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
        let apex_m = top + clearance;
        let l = self.params.leg_rest_length_m;
        // The reference arc the gait's landing rule reads (`Foot::swing_reference_world`): a
        // smoothstep from the swing's start toward the foothold, over the terrain between,
        // at most the fastest a swing foot moves, within the leg's reach.
        let tau = (f.swing_time_s / f.swing_duration_s).min(1.0);
        let s = tau * tau * (3.0 - 2.0 * tau);
        let mut r = start + (target - start) * s;
        let base = start.y + (target.y - start.y) * s;
        r.y = base + 4.0 * tau * (1.0 - tau) * (top - base.min(top) + clearance);
        let moved = r - f.swing_reference_world;
        if moved.length_squared() > max_move_m * max_move_m {
            r = f.swing_reference_world + moved * (max_move_m / moved.length());
        }
        if tau < 1.0 {
            r.y =
                r.y.max(ctx.surface.height(r.x, r.z) + REFERENCE_CLEARANCE_M);
        }
        let d = r - hip;
        let d_sq = d.length_squared();
        if d_sq > l * l {
            r = hip + d * (l / d_sq.sqrt());
        }
        f.swing_reference_world = r;
        let before = f.pos_world;
        // A swing's foot leaves the ground rising at [`SWING_LIFT_OFF_RISE_SPEED`] and, on a
        // level step, moving forward with the hip (a person's foot leaves rising and moving
        // forward fast): the trailing leg turns no farther back after lift-off than it was
        // (from rest, the foot would stay behind while the hip moves on, the thigh extending
        // for frames after the foot is off), and its plantarflexed toe clears the ground. On
        // slopes and stairs it leaves from rest forward (with the hip's speed, the first steps
        // up the ramp at 1.6 m/s changed velocity by 10-15 m/s a frame early in the swing).
        let vel = lift_off_vel.unwrap_or(f.swing_vel_mps);
        let step_s = ctx.dt_s;
        let across_from = PathPoint {
            pos: horizontal(before),
            vel: horizontal(vel),
        };
        // On a level step, aimed where the foothold will be at the swing's full time (its
        // motion slows as the swing ends: [`SWING_FOOTHOLD_LEAD_SHARE`]), moving as it moves:
        // aimed at where it is now, the foot would arrive ahead of a foothold that moves back
        // toward the body, overshoot it against the leg's reach and come down late. On slopes
        // and stairs at the foothold itself (aimed ahead, a foot on the ramp came down at
        // 2.01 m/s at 1.6 m/s on the 0.8 m leg, over the slope's 2.0 bound).
        let lead = if level {
            foothold_vel * (SWING_FOOTHOLD_LEAD_SHARE * (f.swing_duration_s - now_s).max(0.0))
        } else {
            DVec3::ZERO
        };
        let across_to = PathPoint {
            pos: horizontal(target) + lead,
            vel: foothold_vel,
        };
        let across_s = segment_duration_s(
            across_from,
            across_to,
            f.swing_duration_s - now_s,
            step_s,
            latest_s - now_s,
            max_acceleration_mps2,
        );
        let across = hermite_at(across_from, across_to, across_s, step_s);
        let up_from = PathPoint {
            pos: before.y,
            vel: vel.y,
        };
        let apex_s = SWING_APEX_SHARE * landing_s;
        let commit_radius_m = SWING_COMMIT_RADIUS * self.params.leg_rest_length_m;
        let near_foothold =
            (across_to.pos - across_from.pos).length_squared() <= commit_radius_m * commit_radius_m;
        let up = if now_s < apex_s {
            let to = PathPoint {
                pos: apex_m,
                vel: 0.0,
            };
            let wanted_s = apex_s - now_s;
            let up_s = segment_duration_s(
                up_from,
                to,
                wanted_s,
                step_s,
                wanted_s,
                max_acceleration_mps2,
            );
            hermite_at(up_from, to, up_s, step_s)
        } else {
            // Down to the foothold at the landing time, or, a foot still more than the
            // commit radius from its foothold, not before it is over it; once there, at rest.
            let to = PathPoint {
                pos: target.y,
                vel: if now_s < landing_s {
                    -landing_speed_mps
                } else {
                    0.0
                },
            };
            let down_s = segment_duration_s(
                up_from,
                to,
                landing_s - now_s,
                step_s,
                latest_s - now_s,
                max_acceleration_mps2,
            )
            .max(if near_foothold { 0.0 } else { across_s });
            hermite_at(up_from, to, down_s, step_s)
        };
        let (mut p, mut v) = if recovering {
            // A recovery step (quick, urgent, held short by the terrain, or bracing) lands
            // when the reference arc does, which moves fast: the foot is on it (no farther
            // from where it was than the fastest a swing foot moves, below).
            (r, (r - before) / step_s)
        } else {
            (
                DVec3::new(across.pos.x, up.pos, across.pos.z),
                DVec3::new(across.vel.x, up.vel, across.vel.z),
            )
        };
        // Near the ground the foot comes down no faster than the landing speed plus its
        // height over [`SWING_SETTLE_TIME_S`]: a foot held up by the leg's reach until late
        // in the swing settles onto the foothold rather than dropping the last centimetres.
        let ground_before_m = ctx.surface.height(before.x, before.z);
        let settle_m = (landing_speed_mps * step_s
            + (before.y - ground_before_m).max(0.0) * (step_s / SWING_SETTLE_TIME_S))
            .max(0.0);
        if !recovering && p.y < before.y - settle_m {
            p.y = before.y - settle_m;
            v.y = -settle_m / step_s;
        }
        // Never into the ground (a path that cuts a corner of the terrain skims it).
        let here = ctx.surface.height(p.x, p.z);
        if p.y < here {
            p.y = here;
            v.y = (p.y - before.y) / step_s;
        }
        // At most the fastest a swing foot moves.
        let moved = p - before;
        if moved.length_squared() > max_move_m * max_move_m {
            p = before + moved * (max_move_m / moved.length());
            v = (p - before) / step_s;
        }
        // A swing foot never hangs farther than the leg reaches: its rest length, or, for a
        // leg that left the ground stretched (the trailing leg's raised heel), what it was a
        // step ago (pulled in to the rest length at once, the foot would jump toward the hip
        // at lift-off).
        let d = p - hip;
        let l = l.max(f.leg_length_m);
        let d_sq = d.length_squared();
        let length = if d_sq > l * l {
            p = hip + d * (l / d_sq.sqrt());
            v = (p - before) / step_s;
            (hip - p).length()
        } else {
            // |hip - p| is |d|: the same bits without a second square.
            d_sq.sqrt()
        };
        f.pos_world = p;
        f.swing_vel_mps = v;
        length
    }

    /// Whether the swing of the foot on `side` is a recovery step: cut short (a quick step,
    /// [`Self::swing_cut_short`]), or bracing after a shove.
    #[inline(always)]
    fn swing_is_a_recovery(&self, side: Side) -> bool {
        self.swing_cut_short(side) || self.state.brace_left_s > 0.0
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

/// The largest acceleration of a walking swing foot's path, in g (245 m/s^2: a velocity
/// change of at most 2.5 m/s in a 10 ms step; a steady swing's cubic from rest peaks at
/// 6 d / T^2, 3-7 g at 1.0-1.6 m/s, and the limit binds only on a foothold moved late).
const MAX_SWING_FOOT_ACCELERATION: f64 = 25.0;

/// How much longer than planned, as a share of the swing, a swing foot may take to reach a
/// foothold moved late (the gait lands the foot wherever it reaches after half a swing more).
const SWING_LATE_SHARE: f64 = 0.5;

/// The share of the time to landing at which the swing foot is at its apex.
const SWING_APEX_SHARE: f64 = 0.5;

/// The swing foot's downward speed at touchdown, in units of the leg's natural speed
/// `sqrt(g l)` (0.25 m/s for a 1 m leg; under 1 m/s, no drop onto the foothold).
const SWING_LANDING_SPEED: f64 = 0.08;

/// The swing foot's upward speed at lift-off, in units of the leg's natural speed `sqrt(g l)`
/// (0.25: 0.78 m/s for a 1 m leg; the former path's foot left at 0.7-0.9 m/s; from rest, the
/// plantarflexed toe of a foot moving forward with the hip dipped back to the ground in the
/// early swing at 1.2-1.3 m/s on the 0.8 m leg at 1.6 m/s).
const SWING_LIFT_OFF_RISE_SPEED: f64 = 0.25;

/// How far from the commanded velocity, in units of the leg's natural speed `sqrt(g l)`, the
/// body may move for a swing foot to leave with it (0.1: 0.31 m/s for a 1 m leg; a start
/// from standing overshoots the command by more, and its plan may turn urgent mid-swing,
/// which puts the foot on the reference arc: a foot that left with the body was 8 cm ahead
/// of it there on the 1.2 m leg at 1.6 m/s).
const STEADY_LIFT_OFF_SPEED_ERROR: f64 = 0.1;

/// The fastest foothold motion a swing foot matches as it arrives, in units of the leg's
/// natural speed `sqrt(g l)` (0.5: 1.57 m/s for a 1 m leg; the plan moves back toward the
/// body by up to about 1 m/s late in a swing, and a foot that arrived at rest would overshoot
/// it).
const SWING_FOOTHOLD_TRACKING_SPEED: f64 = 0.5;

/// The share of the time left in the swing over which the foot aims ahead by the foothold's
/// motion (0.5: a motion that slows evenly to none at the swing's end covers half of its
/// present speed times the time; the plan moves back toward the body at up to about 1 m/s
/// late in a swing and settles as the body's prediction does. Aimed by all of it, the foot
/// arrived 2 cm short of the 0.8 m leg's foothold at 1.3 m/s and moved on at touchdown; by
/// none, 1.4-1.8 cm past the foothold at 1.6 m/s, held up by the leg's reach).
const SWING_FOOTHOLD_LEAD_SHARE: f64 = 0.5;

/// How near its foothold, in leg lengths, a swing foot descends to arrive at the landing
/// time (0.05: 5 cm for a 1 m leg, what the plan moves in the last steps of a swing); a foot
/// farther away stays up until it is over the foothold.
const SWING_COMMIT_RADIUS: f64 = 0.05;

/// The time over which a swing foot near the ground settles its height, s (at 1 cm it comes
/// down at most 0.33 m/s faster than the landing speed).
const SWING_SETTLE_TIME_S: f64 = 0.03;

/// How far above the terrain the reference arc stays until the swing's end, m.
const REFERENCE_CLEARANCE_M: f64 = 0.01;

/// The fastest a walking swing foot moves, in units of the leg's natural speed `sqrt(g l)`
/// (6: 18.8 m/s for a 1 m leg, 0.19 m in a 10 ms step; a walking swing peaks near 3 m/s, a
/// quick recovery step near 7).
const MAX_SWING_FOOT_SPEED: f64 = 6.0;
