//! Stage 2's governor: the commanded velocity becomes a feasible desired velocity.
//!
//! A user may ask for any velocity at any time (3.5 m/s backwards, a stop from a run); the
//! gait can only change its speed over a few steps. The governor sits between the command
//! and the gait and shapes the commanded speed by named rules, each a threshold in units
//! that hold at any body size (accelerations as fractions of `g`, speeds as Froude numbers
//! of the leg; by dynamic similarity a step lasts a fixed multiple of `sqrt(l / g)`, so a
//! bound in `g` is a bound per step in `sqrt(g l)`):
//!
//! - limits: the leg's top speed (`CharacterParams::max_speed_mps`), the speed the
//!   footholds leave on the terrain ahead (`CharacterState::speed_limit_mps`), on and near
//!   stairs [`STAIRS_SPEED_FRACTION`] of one tread per swing (reached before the stairs by
//!   the braking distance of the deceleration bound), and on sloped ground the speed of
//!   Froude number [`SLOPE_FROUDE`];
//! - turns: a turn slows the gait in proportion to how far the heading still has to turn,
//!   and the heading turns at most at [`MAX_TURN_ACCELERATION_G`] `g / v`; a reversal (more
//!   than [`REVERSAL_ANGLE_RAD`] to turn) stops with its heading held, then turns on the
//!   spot; on a staircase the heading keeps within [`STAIRS_MAX_ANGLE_RAD`] of its line;
//! - speed changes: above a walking speed that stops and starts at once,
//!   [`FREE_CHANGE_FROUDE`], the speed rises at most at [`MAX_WALKING_ACCELERATION_G`] `g`
//!   toward a walk and [`MAX_RUNNING_ACCELERATION_G`] `g` toward a run (while the body
//!   travels along the heading) and falls at most at [`MAX_DECELERATION_G`] `g`,
//!   never further than [`MAX_SPEED_LEAD_FROUDE`] below the body's own speed: a stop from a
//!   run decelerates through the run-walk transition to a walking stop. On and near stairs
//!   and in a reversal the speed changes at the bounds down to [`STOPPED_FROUDE`].
//!
//! What the governor asked for this step, and why it is below the command, is
//! [`GovernedCommand`] in the state, for a host to read.

use glam::DVec3;

use super::command::{Command, STAIRS_SLOW_DOWN_MARGIN_M};
use super::shared::{horizontal, wrap_angle, Desired};
use super::state::Gait;
use super::state::{CommandLimit, GovernedCommand};
use super::{Character, StepContext};

/// Froude number `v^2 / (g l)` of the fastest governed speed that the gait may reach from
/// rest, or leave for any lower one, within a step: the walking speeds from which a start
/// reaches the command in three steps and a stop stands in two (1.47 m/s for a 1 m leg).
pub const FREE_CHANGE_FROUDE: f64 = 0.22;

/// Froude number of the fastest governed speed from which a stop command on open ground
/// (no stairs near, no reversal) stops at once: the fastest walk, [`Gait::FASTEST_WALK_FROUDE`].
/// The stop's first step lands short of the capture point by what its collision takes
/// (`planner::stopping_step_m`) and the next closes the feet; with the deceleration bound
/// above [`FREE_CHANGE_FROUDE`] the first step after the command was still a walking one, and
/// a stop from 1.8 m/s took three.
pub const FREE_STOP_FROUDE: f64 = Gait::FASTEST_WALK_FROUDE;

/// Largest rate at which the governed speed rises above the free-change speed toward a
/// walking target (at most [`Gait::WALK_TO_RUN_FROUDE`]), in `g` (0.98 m/s^2: from 1.47 to
/// 2 m/s in 0.54 s, about one step, for a 1 m leg): a walk that speeds up more steeply
/// lands its steps above the walking load cap.
pub const MAX_WALKING_ACCELERATION_G: f64 = 0.1;

/// Largest rate at which the governed speed rises above the free-change speed toward a
/// run (a target above [`Gait::WALK_TO_RUN_FROUDE`], which runs at once), in `g` (1.96
/// m/s^2: from 1.47 to 3 m/s in 0.78 s for a 1 m leg). A person accelerates to a jog in two
/// or three steps (sprint starts reach 3-4 m/s in two); at this rate every run start from
/// standing to the leg's top speed (3 m/s of a 1 m leg, Froude 0.92) reaches it in three
/// steps or fewer (at 0.1 g a start to 3 m/s takes four; `tests/transitions.rs`, "steps to
/// speed"). A faster rate gains no step up to the top speed.
pub const MAX_RUNNING_ACCELERATION_G: f64 = 0.2;

/// The governed speed rises above the free-change speed only while the body's direction of
/// travel is within this of the heading, rad.
pub const MAX_TRAVEL_OFF_HEADING_RAD: f64 = 0.35;

/// A command whose heading is more than this off the current one is a reversal, rad: the
/// body stops (its heading held) and then turns on the spot before it walks off.
pub const REVERSAL_ANGLE_RAD: f64 = core::f64::consts::FRAC_PI_2;

/// Froude number of the body speed under which a reversal's stop counts as done and the
/// heading turns (0.31 m/s for a 1 m leg).
pub const STOPPED_FROUDE: f64 = 0.01;

/// Froude number of the most the governed speed may fall below the body's speed along the
/// heading while it slows above the free-change speed (0.63 m/s for a 1 m leg).
pub const MAX_SPEED_LEAD_FROUDE: f64 = 0.04;

/// Largest rate at which the governed speed falls above the free-change speed, in `g`
/// (1.47 m/s^2: from 3 to 1.47 m/s in 1.0 s, two or three steps, for a 1 m leg).
pub const MAX_DECELERATION_G: f64 = 0.15;

/// Largest centripetal acceleration of a turn, in `g`: the heading turns at most at this
/// times `g` over the governed speed (and never faster than `CharacterParams::turn_rate_rps`).
pub const MAX_TURN_ACCELERATION_G: f64 = 0.1;

impl Character {
    /// The heading's largest turn rate toward `heading_target` (rad) at the speed the
    /// governor asked for last step, rad/s: none while a reversal (more than a right angle
    /// to turn) still has a moving body to stop, which stops first and then turns.
    #[inline]
    pub(super) fn governed_turn_rate_rps(&self, ctx: &StepContext, heading_target: f64) -> f64 {
        let left = wrap_angle(heading_target - self.state.heading_rad).abs();
        if left > REVERSAL_ANGLE_RAD {
            let v_body_sq = horizontal(self.state.body.vel).length_squared();
            if v_body_sq > STOPPED_FROUDE * ctx.g * self.params.leg_rest_length_m {
                return 0.0;
            }
        }
        let v = self.state.governed.speed_mps;
        let rate = self.params.turn_rate_rps;
        if v * rate > MAX_TURN_ACCELERATION_G * ctx.g {
            MAX_TURN_ACCELERATION_G * ctx.g / v
        } else {
            rate
        }
    }

    /// The governed desired velocity: `turned` (the command along the turn-rate limited
    /// heading, slowed for the turn still to make) capped by the speed limits and changed
    /// from last step's governed speed at most by the acceleration bounds. Records what it
    /// asked for, the limit and its reason in `CharacterState::governed`. Returns it with
    /// the ceiling of the speed integral's correction, m/s: the stairs' limit while it holds
    /// the command back, infinite otherwise. `backward`: a stairs reversal walks back the way
    /// it came, its heading held (`Self::stairs_reversal`).
    pub(super) fn govern_speed(
        &mut self,
        ctx: &StepContext,
        turned: Desired,
        backward: bool,
    ) -> (Desired, f64) {
        let commanded = self.commanded_speed_mps();
        let leg_limit = self.params.max_speed_mps;
        let start = self.state.governed.speed_mps;
        // Walking back off a flight, the stairs lie behind the travel but ahead of the
        // heading: their limit holds around the body, not only ahead along the travel (a
        // reversal at the foot of a flight, its limit lifted, sped up backward to 1.95 m/s
        // with its heading held and fell: `FOOTWORK_COMMAND_SOAK_TRACE=1513:spring`).
        let stairs_limit = self.stairs_speed_limit_mps(ctx, start, turned.dir, backward);
        let footholds_limit = self.state.speed_limit_mps;
        let mut limit = leg_limit;
        let mut reason = CommandLimit::LegSpeed;
        if footholds_limit < limit {
            limit = footholds_limit;
            reason = CommandLimit::Footholds;
        }
        if stairs_limit < limit {
            limit = stairs_limit;
            reason = CommandLimit::Stairs;
        }
        let slope_limit = self.slope_speed_limit_mps(ctx, start);
        if slope_limit < limit {
            limit = slope_limit;
            reason = CommandLimit::Slope;
        }
        // On a staircase the gait walks off only once the heading is on the stairs' line
        // (up or down): it turns on the spot first. Walking off along the treads with the
        // heading still turning to the line, the body slid down the flight.
        let squaring_up = Gait::is_moving(turned.speed)
            && self
                .off_stairs_line_rad(ctx, self.state.body.pos, self.heading_dir_xz())
                .is_some_and(|off| off > STAIRS_MAX_ANGLE_RAD + HEADING_TOLERANCE_RAD);
        let mut target = if squaring_up { 0.0 } else { turned.speed };
        let mut limited_by =
            (target + SPEED_TOLERANCE_MPS < commanded.min(leg_limit)).then_some(CommandLimit::Turn);
        if target > limit {
            target = limit;
            limited_by = Some(reason);
        } else if commanded > limit + SPEED_TOLERANCE_MPS && limited_by.is_none() {
            limited_by = Some(reason);
        }
        // On and near stairs a stop, too, slows over steps (a stop at once on a flight
        // fell), and so does a reversal's stop anywhere (it is no stop command: it slows
        // on with its heading held, then turns): the free change holds only below a
        // standing body's speed there.
        let reversing = Gait::is_moving(commanded) && turned.speed == 0.0;
        let free_froude = if stairs_limit.is_finite() || reversing {
            STOPPED_FROUDE
        } else if !Gait::is_moving(commanded)
            && !self.state.controller.is_running()
            && self.state.gait == Gait::Walking
        {
            FREE_STOP_FROUDE
        } else {
            FREE_CHANGE_FROUDE
        };
        let free = libm::sqrt(free_froude * ctx.g * self.params.leg_rest_length_m);
        let slowing_dir = self.slowing_dir(turned);
        let body_vel = horizontal(self.state.body.vel);
        let body_speed = body_vel.length();
        let speed = if target > start {
            // Up at the bound while the body travels along the heading; held while it is
            // still more than `MAX_TRAVEL_OFF_HEADING_RAD` off it (a turn at speed: a run
            // started then threw the body back).
            let along = body_vel.dot(turned.dir);
            let travelling_along = along >= body_speed * libm::cos(MAX_TRAVEL_OFF_HEADING_RAD);
            let gain = if travelling_along {
                self.max_acceleration_g(ctx, target) * ctx.g * ctx.dt_s
            } else {
                0.0
            };
            let reach = (start + gain).max(free);
            if target > reach {
                limited_by = Some(CommandLimit::Acceleration);
                reach
            } else {
                target
            }
        } else {
            // Down to the free-change speed at the bound; from there to any lower speed once
            // the body, too, is no faster (a body that lags the governed speed down stops
            // from its own speed, not from the governed one).
            // Never further below the body's speed along the heading than a step's lead:
            // a body that brakes slower than the bound is not asked to walk at a run's speed.
            let lead = libm::sqrt(MAX_SPEED_LEAD_FROUDE * ctx.g * self.params.leg_rest_length_m);
            let along = body_vel.dot(slowing_dir);
            let reach =
                (start - MAX_DECELERATION_G * ctx.g * ctx.dt_s).max((along - lead).min(start));
            if target < reach && (reach > free || body_speed > STRIDE_SPEED_SWING * free) {
                limited_by = Some(CommandLimit::Deceleration);
                reach
            } else {
                target
            }
        };
        self.state.governed = GovernedCommand {
            speed_mps: speed,
            target_speed_mps: target,
            speed_limit_mps: limit,
            limited_by,
        };
        // The speed integral's ceiling: the stairs' limit while it holds the command back.
        let integral_ceiling_mps = if commanded > stairs_limit {
            stairs_limit
        } else {
            f64::INFINITY
        };
        if speed == turned.speed {
            return (turned, integral_ceiling_mps);
        }
        let dir = slowing_dir;
        let desired = Desired {
            vel: dir * speed,
            speed,
            dir,
        };
        (desired, integral_ceiling_mps)
    }

    /// The largest rate (in `g`) at which the governed speed may rise above the free-change
    /// speed toward `target_mps`: [`MAX_RUNNING_ACCELERATION_G`] for a target that asks for
    /// a run, [`MAX_WALKING_ACCELERATION_G`] otherwise.
    fn max_acceleration_g(&self, ctx: &StepContext, target_mps: f64) -> f64 {
        let froude = target_mps * target_mps / (ctx.g * self.params.leg_rest_length_m);
        if froude > Gait::WALK_TO_RUN_FROUDE {
            MAX_RUNNING_ACCELERATION_G
        } else {
            MAX_WALKING_ACCELERATION_G
        }
    }

    /// On a staircase, the heading (rad) the gait steers to for a command at `speed_mps`
    /// toward `heading_rad`: up or down the stairs, whichever is nearer, when the command
    /// is more than [`STAIRS_MAX_ANGLE_RAD`] off the stairs' line (walking along a tread,
    /// the feet on treads of different heights, the body slid down the flight and fell).
    pub(super) fn stairs_heading(
        &self,
        ctx: &StepContext,
        speed_mps: f64,
        heading_rad: f64,
    ) -> f64 {
        if !Gait::is_moving(speed_mps) || ctx.surface.level_ground_m.is_some() {
            return heading_rad;
        }
        let Some((axis, off)) = self.stairs_axis(ctx, self.state.body.pos, heading_rad) else {
            return heading_rad;
        };
        if off.abs() > STAIRS_MAX_ANGLE_RAD {
            wrap_angle(axis + off.signum() * STAIRS_MAX_ANGLE_RAD)
        } else {
            heading_rad
        }
    }

    /// On a staircase, a command to reverse (more than [`REVERSAL_ANGLE_RAD`] off the heading,
    /// which is on the stairs' line) keeps the heading and walks back the way it came: the
    /// heading target (rad) is the command's turned round, and `true`. Turned on the spot on
    /// a flight, the feet side by side across the line stood on two treads and the body slid
    /// down the flight. Elsewhere `heading_rad` as it is, and `false`.
    pub(super) fn stairs_reversal(
        &self,
        ctx: &StepContext,
        speed_mps: f64,
        heading_rad: f64,
    ) -> (f64, bool) {
        let current = self.state.heading_rad;
        let on_line = Gait::is_moving(speed_mps)
            && wrap_angle(heading_rad - current).abs() > REVERSAL_ANGLE_RAD
            && self
                .stairs_axis(ctx, self.state.body.pos, current)
                .is_some_and(|(_, off)| off.abs() <= STAIRS_MAX_ANGLE_RAD + HEADING_TOLERANCE_RAD);
        if on_line {
            (wrap_angle(heading_rad + core::f64::consts::PI), true)
        } else {
            (heading_rad, false)
        }
    }

    /// On a staircase (within [`STAIRS_HEADING_MARGIN_M`] of a flight at `at`), its line
    /// nearer `heading_rad` (up or down the stairs, rad) and how far `heading_rad` is off
    /// it (rad, signed); `None` off stairs.
    fn stairs_axis(&self, ctx: &StepContext, at: DVec3, heading_rad: f64) -> Option<(f64, f64)> {
        if ctx.surface.level_ground_m.is_some() {
            return None;
        }
        let (_, climb) = ctx
            .surface
            .terrain
            .stairs_near(at.x, at.z, STAIRS_HEADING_MARGIN_M)?;
        let up = libm::atan2(climb.x, climb.y);
        let off_up = wrap_angle(heading_rad - up);
        let axis = if off_up.abs() <= core::f64::consts::FRAC_PI_2 {
            up
        } else {
            wrap_angle(up + core::f64::consts::PI)
        };
        Some((axis, wrap_angle(heading_rad - axis)))
    }

    /// On a staircase, how far the horizontal direction `dir` is off the stairs' line (up
    /// or down, whichever is nearer), rad; `None` off stairs.
    fn off_stairs_line_rad(&self, ctx: &StepContext, at: DVec3, dir: DVec3) -> Option<f64> {
        // Level ground has no stairs: no heading to work out.
        if ctx.surface.level_ground_m.is_some() {
            return None;
        }
        let heading = libm::atan2(dir.x, dir.z);
        self.stairs_axis(ctx, at, heading).map(|(_, off)| off.abs())
    }

    /// On sloped ground (a ramp, a hill: the ground's normal more than [`MIN_SLOPE_RAD`]
    /// off vertical under the body or within the braking distance of `speed_mps` around
    /// it), the speed of Froude number [`SLOPE_FROUDE`], m/s; infinite elsewhere. Faster,
    /// the body left the ground at a crest and landed hard, or ran away downhill.
    fn slope_speed_limit_mps(&self, ctx: &StepContext, speed_mps: f64) -> f64 {
        if ctx.surface.level_ground_m.is_some() {
            return f64::INFINITY;
        }
        let leg_m = self.params.leg_rest_length_m;
        let slope_sq = SLOPE_FROUDE * ctx.g * leg_m;
        let reach_m = leg_m
            + (speed_mps * speed_mps - slope_sq).max(0.0) / (2.0 * MAX_DECELERATION_G * ctx.g);
        let com = self.state.body.pos;
        let d = self.cache.heading.dir_xz;
        let v = horizontal(self.state.body.vel);
        let level_y = libm::cos(MIN_SLOPE_RAD);
        let sloped = [0.0, 0.5, 1.0].iter().any(|&k| {
            let ahead = DVec3::new(d.x, 0.0, d.y) * (k * reach_m);
            let travel = v * (k * reach_m / v.length().max(1.0));
            [ahead, travel].iter().any(|off| {
                let p = com + *off;
                ctx.surface.at(p.x, p.z).normal.y < level_y
            })
        });
        if sloped {
            libm::sqrt(slope_sq)
        } else {
            f64::INFINITY
        }
    }

    /// The direction the governed speed is asked along, world, horizontal, unit: the
    /// command's own while it moves; while it stops (or stops for a reversal) the way the
    /// governor last asked for, so the body slows on along its travel (walking back down a
    /// flight the heading faces up it: slowing along the heading asked a body moving at
    /// 1.4 m/s to go as fast the other way, and it fell), else the heading.
    fn slowing_dir(&self, turned: Desired) -> DVec3 {
        if turned.speed > 0.0 && turned.dir != DVec3::ZERO {
            return turned.dir;
        }
        let last = self.state.desired_velocity_mps;
        let last_sq = last.length_squared();
        if last_sq > 0.0 {
            last * (1.0 / libm::sqrt(last_sq))
        } else {
            self.heading_dir_xz()
        }
    }

    /// The steering heading's direction, world, horizontal, unit.
    fn heading_dir_xz(&self) -> DVec3 {
        let d = self.cache.heading.dir_xz;
        DVec3::new(d.x, 0.0, d.y)
    }

    /// The speed the command asks for before any limit, m/s.
    fn commanded_speed_mps(&self) -> f64 {
        match &self.command {
            Command::Stand | Command::Face { .. } => 0.0,
            Command::Velocity { velocity_mps } => horizontal(*velocity_mps).length(),
            Command::Path { speed_mps, .. } if !self.state.goal_reached => *speed_mps,
            Command::Path { .. } => 0.0,
        }
    }

    /// On and near stairs, [`STAIRS_SPEED_FRACTION`] of one tread per swing (and
    /// [`STAIRS_ACROSS_SPEED_FRACTION`] of it along the treads), m/s; infinite elsewhere: the
    /// gait cannot climb faster than it finds treads (a faster command made it outrun its
    /// feet and fall). "Near" is on the flight or ahead of the body along `dir` within
    /// [`STAIRS_SLOW_DOWN_MARGIN_M`] and the distance a body at `speed_mps` needs to stop at
    /// the deceleration bound (near stairs the speed changes only at the bounds), or within
    /// that reach around the body when `around_body` (a walk back off a flight).
    fn stairs_speed_limit_mps(
        &self,
        ctx: &StepContext,
        speed_mps: f64,
        dir: DVec3,
        around_body: bool,
    ) -> f64 {
        if ctx.surface.level_ground_m.is_some() {
            return f64::INFINITY;
        }
        let free_sq = FREE_CHANGE_FROUDE * ctx.g * self.params.leg_rest_length_m;
        let braking_m =
            (speed_mps * speed_mps - free_sq).max(0.0) / (2.0 * MAX_DECELERATION_G * ctx.g);
        // The window from the body to the reach ahead along the travel (around the body
        // when it has no direction): stairs left behind hold no limit (walking away at an
        // angle, the across fraction held the body to a crawl for 1.5 m).
        let reach_m = STAIRS_SLOW_DOWN_MARGIN_M + braking_m;
        let half = 0.5 * reach_m;
        let (centre, margin_m) = if dir == DVec3::ZERO || around_body {
            (self.state.body.pos, reach_m)
        } else {
            (self.state.body.pos + dir * half, half)
        };
        let terrain = &ctx.surface.terrain;
        // A flight of steps higher than the leg's largest step is beyond the character:
        // it stops before it (its footholds are out of reach; trying, it fell).
        if terrain
            .stairs_rise_near(centre.x, centre.z, margin_m)
            .is_some_and(|rise| rise > self.params.max_step_height_m)
        {
            return 0.0;
        }
        terrain
            .stairs_near(centre.x, centre.z, margin_m)
            .map_or(f64::INFINITY, |(run, climb)| {
                let along = (dir.x * climb.x + dir.z * climb.y).abs();
                STAIRS_SPEED_FRACTION * along.max(STAIRS_ACROSS_SPEED_FRACTION) * run
                    / self.params.swing_duration_s
            })
    }
}

/// A governed speed within this of the command (m/s) counts as the command's.
const SPEED_TOLERANCE_MPS: f64 = 1e-9;

/// On stairs, the speed limit's fraction left for walking along the treads.
pub const STAIRS_ACROSS_SPEED_FRACTION: f64 = 0.3;

/// How much faster than the free-change speed a body may move when the governor lets a
/// slowing command drop to a stop: above the fastest instant of a walk at the stop speeds
/// (at 1.0 a stop from 1.3 m/s took three steps at one phase of
/// `stops_within_two_steps_at_any_phase_of_the_gait`), below a body that still lags the
/// slowing governed speed (spring legs released at 1.19 times it ran on and fell:
/// `FOOTWORK_COMMAND_SOAK_TRACE=68:spring` of tests/command_soak.rs at 1.2).
const STRIDE_SPEED_SWING: f64 = 1.1;

/// On a staircase the heading keeps within this of the stairs' line, rad.
pub const STAIRS_MAX_ANGLE_RAD: f64 = 0.25;

/// A heading within this of a limit counts as on it, rad.
const HEADING_TOLERANCE_RAD: f64 = 1e-6;

/// How far before and after a staircase's flight its heading rule holds, m.
const STAIRS_HEADING_MARGIN_M: f64 = 0.3;

/// Ground whose normal is more than this off vertical counts as sloped, rad (2 degrees).
pub const MIN_SLOPE_RAD: f64 = 0.035;

/// Froude number of the fastest governed speed on sloped ground (1.21 m/s for a 1 m leg).
pub const SLOPE_FROUDE: f64 = 0.15;

/// The fraction of one tread per swing the governor asks for on and near stairs: the
/// gait's pace on a flight runs up to some 7% over the speed it is asked for (at the full
/// tread per swing a 1.0-1.3 m/s approach climbed at 0.71 m/s for a 0.67 m/s limit), and
/// not monotonically in it (0.85 of it climbed at 0.71 m/s too).
pub const STAIRS_SPEED_FRACTION: f64 = 0.92;
