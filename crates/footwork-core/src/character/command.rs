//! Stage 2, the command: what the character is asked to do becomes this step's desired
//! horizontal velocity and heading (turn-rate limited, made feasible by the command governor
//! of command_governor.rs, with the integral action that makes the mean speed converge to
//! the command).

use glam::DVec3;

use super::command_governor::{REVERSAL_ANGLE_RAD, STOPPED_FROUDE};
use super::shared::{heading_of, horizontal, wrap_angle, Desired};
use super::state::{Gait, GaitPhase};
use super::{Character, StepContext};

/// What the character is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Stand balanced; step only to recover.
    Stand,
    /// Walk at a horizontal velocity (m/s, world); heading follows it.
    Velocity {
        /// Desired horizontal velocity, m/s.
        velocity_mps: DVec3,
    },
    /// Follow waypoints (x, z used) at `speed_mps`, stop within `goal_radius_m` of the last,
    /// and stand.
    Path {
        /// Waypoints, world, m.
        waypoints: Vec<DVec3>,
        /// Cruise speed, m/s.
        speed_mps: f64,
        /// Distance to the last waypoint at which the goal counts as reached, m.
        goal_radius_m: f64,
    },
    /// Turn on the spot to `heading_rad` and stand.
    Face {
        /// Target heading, rad (0 = +Z).
        heading_rad: f64,
    },
}

/// A velocity command with its clamped velocity, speed and heading.
#[derive(Debug, Clone, Copy)]
pub(super) struct CommandMemo {
    /// The command as given, m/s.
    pub velocity_mps: DVec3,
    /// The speed limit it was clamped with, m/s.
    pub max_speed_mps: f64,
    /// Horizontal and clamped to the speed limit, m/s.
    pub clamped_mps: DVec3,
    /// Its length, m/s.
    pub speed_mps: f64,
    /// Its heading (rad), when it is fast enough to have one.
    pub heading_rad: Option<f64>,
}

impl Character {
    /// Stage 2: the desired velocity (corrected by the integral action) and the heading
    /// (rad) the character steers to this step; records the desired velocity in the state.
    #[inline]
    pub(super) fn command(&mut self, ctx: &StepContext) -> (Desired, f64) {
        let (v_cmd, speed_cmd, heading_target) = self.desired_motion();
        let heading_target = self.stairs_heading(ctx, speed_cmd, heading_target);
        let (heading_target, backward) = self.stairs_reversal(ctx, speed_cmd, heading_target);
        let max_turn_rps = self.governed_turn_rate_rps(ctx, heading_target);
        let (v_cmd, heading_target) = self.limit_turn_rate(
            ctx,
            v_cmd,
            speed_cmd,
            heading_target,
            max_turn_rps,
            backward,
        );
        let (v_cmd, integral_ceiling_mps) = self.govern_speed(ctx, v_cmd, backward);
        let v_cmd = self.keep_to_the_deck_middle(ctx, v_cmd);
        self.state.desired_velocity_mps = v_cmd.vel;
        let v_cmd = self.speed_with_integral_action(ctx, v_cmd, integral_ceiling_mps);
        (v_cmd, heading_target)
    }

    /// On a bridge deck a walk keeps to the deck's middle line: the desired velocity, at its
    /// own speed, gains a sideways part toward the line of [`DECK_RETURN_RATE_PER_S`] times
    /// the body's distance from it (at most [`DECK_RETURN_MAX_ANGLE_RAD`] off the desired
    /// direction). A person pushed toward a narrow deck's edge steps back toward its middle;
    /// the footholds alone only caught the sideways motion, and the body walked on along the
    /// edge until the next push or the deck's end took it over (the 10,000-push soak's bridge
    /// falls at 20-40 N s, all sideways).
    fn keep_to_the_deck_middle(&self, ctx: &StepContext, v_cmd: Desired) -> Desired {
        let Some(bridge) = ctx.surface.bridge else {
            return v_cmd;
        };
        if !Gait::is_moving(v_cmd.speed) {
            return v_cmd;
        }
        let p = self.state.body.pos;
        let Some((across_m, side)) = bridge.across_deck(p.x, p.z) else {
            return v_cmd;
        };
        if across_m == 0.0 {
            return v_cmd;
        }
        let inward = DVec3::new(side.x, 0.0, side.y) * (-across_m.signum());
        let lean_mps = (DECK_RETURN_RATE_PER_S * across_m.abs())
            .min(v_cmd.speed * libm::sin(DECK_RETURN_MAX_ANGLE_RAD));
        let vel = v_cmd.vel + inward * lean_mps;
        let dir = vel.normalize_or_zero();
        Desired {
            vel: dir * v_cmd.speed,
            speed: v_cmd.speed,
            dir,
        }
    }

    /// The commanded horizontal velocity (m/s), its speed (m/s) and heading (rad).
    fn desired_motion(&mut self) -> (DVec3, f64, f64) {
        let s = &mut self.state;
        let com = horizontal(s.body.pos);
        let max_speed = self.params.max_speed_mps;
        match &self.command {
            Command::Stand => (DVec3::ZERO, 0.0, s.heading_rad),
            Command::Face { heading_rad } => (DVec3::ZERO, 0.0, *heading_rad),
            Command::Velocity { velocity_mps } => {
                // Speed and heading of a command are worked out once per command.
                let memo = match self.cache.command {
                    Some(m) if m.velocity_mps == *velocity_mps && m.max_speed_mps == max_speed => m,
                    _ => {
                        let mut v = horizontal(*velocity_mps);
                        if v.length_squared() > max_speed * max_speed {
                            v = v.normalize() * max_speed;
                        }
                        let speed = v.length();
                        let m = CommandMemo {
                            velocity_mps: *velocity_mps,
                            max_speed_mps: max_speed,
                            clamped_mps: v,
                            speed_mps: speed,
                            heading_rad: Gait::is_moving(speed).then(|| heading_of(v)),
                        };
                        self.cache.command = Some(m);
                        m
                    }
                };
                let heading = memo.heading_rad.unwrap_or(s.heading_rad);
                (memo.clamped_mps, memo.speed_mps, heading)
            }
            Command::Path {
                waypoints,
                speed_mps,
                goal_radius_m,
            } => {
                if waypoints.is_empty() || s.goal_reached {
                    return (DVec3::ZERO, 0.0, s.heading_rad);
                }
                let last = waypoints.len() - 1;
                // A corner's waypoint is done once the body is within half a metre of it, or
                // within a metre and already beside or past it along the next leg of the path
                // (a body that swings wide of a sharp corner would otherwise circle it).
                while s.path_index < last && {
                    let w = horizontal(waypoints[s.path_index]);
                    let off = com - w;
                    let next = horizontal(waypoints[s.path_index + 1]) - w;
                    let d_sq = off.length_squared();
                    d_sq < WAYPOINT_REACHED_M * WAYPOINT_REACHED_M
                        || (d_sq < CORNER_PASSED_M * CORNER_PASSED_M && off.dot(next) >= 0.0)
                } {
                    s.path_index += 1;
                }
                let to = horizontal(waypoints[s.path_index]) - com;
                let dist = to.length();
                if s.path_index == last && dist < *goal_radius_m {
                    s.goal_reached = true;
                    return (DVec3::ZERO, 0.0, s.heading_rad);
                }
                let mut speed = speed_mps.min(max_speed);
                if s.path_index == last {
                    // Slow down on the approach so the last step lands near the goal.
                    speed = speed.min(0.8 * dist);
                }
                // Slow down so the turn-rate limited heading can still reach the waypoint:
                // the arc at speed v and turn rate w has radius v / w, and reaches a point at
                // distance d and bearing theta off the heading when v / w <= d / (2 |sin
                // theta|) (faster, it circles the point for ever, a corner's waypoint as much
                // as the goal).
                // The bearing off the heading, or off the body's own direction of travel when
                // that is farther off (the body follows the heading a step or two late).
                let heading_to = heading_of(to);
                let bearing = wrap_angle(heading_to - s.heading_rad);
                let v_body = horizontal(s.body.vel);
                let mut sin = libm::sin(bearing).abs();
                // |sin| of the angle between the travel and the waypoint, |v x to| / (|v| |to|).
                let v_len_sq = v_body.length_squared();
                if v_len_sq > 1e-6 && dist > 1e-9 {
                    let cross = v_body.z * to.x - v_body.x * to.z;
                    sin = sin.max(cross.abs() / (v_len_sq.sqrt() * dist));
                }
                if sin > 1e-9 {
                    speed = speed.min(self.params.turn_rate_rps * dist / (2.0 * sin));
                }
                // On the waypoint itself the direction shrinks to nothing.
                let scale = dist / dist.max(1e-9);
                (to * (speed / dist.max(1e-9)), speed * scale, heading_to)
            }
        }
    }

    /// Turns the steering heading toward the commanded one at most at `max_turn_rps`
    /// (rad/s), and points the commanded velocity along it (against it when `backward`: a
    /// reversal on a flight): a path's corner becomes an arc of steps.
    fn limit_turn_rate(
        &mut self,
        ctx: &StepContext,
        v_cmd: DVec3,
        speed: f64,
        heading_target: f64,
        max_turn_rps: f64,
        backward: bool,
    ) -> (Desired, f64) {
        let current = self.state.heading_rad;
        let max_turn = max_turn_rps * ctx.dt_s;
        let turn = wrap_angle(heading_target - current).clamp(-max_turn, max_turn);
        let heading = wrap_angle(current + turn);
        let dir = self.remember_heading(heading).dir_xz;
        if speed < 1e-9 {
            let still = Desired {
                vel: v_cmd,
                speed,
                dir: DVec3::ZERO,
            };
            return (still, heading);
        }
        // Slow down in proportion to how far the heading still has to turn.
        let left_to_turn = wrap_angle(heading_target - heading).abs();
        let sign = if backward { -1.0 } else { 1.0 };
        let dir = DVec3::new(dir.x, 0.0, dir.y) * sign;
        // A reversal (more than a right angle to turn) stops, then turns on the spot; on a
        // flight it stops and steps back the way it came, its heading held.
        let stopped_sq = STOPPED_FROUDE * ctx.g * self.params.leg_rest_length_m;
        let against = horizontal(self.state.body.vel).dot(dir);
        let speed = if left_to_turn > REVERSAL_ANGLE_RAD
            || (backward && against < 0.0 && against * against > stopped_sq)
        {
            0.0
        } else {
            speed * (1.0 - left_to_turn * core::f64::consts::FRAC_1_PI)
        };
        let desired = Desired {
            vel: dir * speed,
            speed,
            dir: if speed > 0.0 { dir } else { DVec3::ZERO },
        };
        (desired, heading)
    }

    /// The governed velocity corrected by the integral of the speed error along it, so the
    /// mean speed converges to the command whatever the losses of the gait (gain 0.5 /s,
    /// correction bounded to 0.3 m/s), never above `ceiling_mps` (m/s; the stairs' limit
    /// while it holds the command back). Reset when the command stops.
    fn speed_with_integral_action(
        &mut self,
        ctx: &StepContext,
        v_cmd: Desired,
        ceiling_mps: f64,
    ) -> Desired {
        let gain_per_s = SPEED_INTEGRAL_GAIN_PER_S;
        const MAX_CORRECTION_MPS: f64 = 0.3;
        let s = &mut self.state;
        // The governor has capped the speed at the terrain's limits.
        let speed = v_cmd.speed;
        // A running flight keeps the integral; a drop's flight clears it.
        if !Gait::is_moving(speed) || (s.phase == GaitPhase::Flight && !s.controller.is_running()) {
            s.speed_error_integral_m = 0.0;
            return v_cmd;
        }
        let c = v_cmd.dir;
        let error = speed - horizontal(s.body.vel).dot(c);
        let limit = MAX_CORRECTION_MPS / gain_per_s;
        s.speed_error_integral_m =
            (s.speed_error_integral_m + error * ctx.dt_s).clamp(-limit, limit);
        // A body held back (a stall on a flight) winds the integral up; uncapped, its
        // correction pushed the recovering body past the stairs' pace, down the flight.
        let corrected = (speed + gain_per_s * s.speed_error_integral_m)
            .min(ceiling_mps.max(speed))
            .max(0.0);
        Desired {
            vel: c * corrected,
            speed: corrected,
            dir: if corrected > 0.0 { c } else { DVec3::ZERO },
        }
    }
}

/// Gain of the integral action on the speed error, 1/s.
const SPEED_INTEGRAL_GAIN_PER_S: f64 = 0.5;

/// How far before a staircase (and after it) the commanded speed is held to one tread per
/// swing, m: enough for two steps to slow down from a brisk walk.
pub(super) const STAIRS_SLOW_DOWN_MARGIN_M: f64 = 1.5;

/// How fast a walk on a bridge deck returns to its middle line: sideways speed per metre
/// off it, 1/s (a time constant of half a second, about one step at a walk).
const DECK_RETURN_RATE_PER_S: f64 = 2.0;

/// The most a walk leans back toward a deck's middle line, rad off its desired direction
/// (a side step's angle). The 10,000-push soak's bridge recovered 1,590 of its 2,500 pushes
/// without the rule, 1,712 at 0.35 rad and 4 /s, 1,744 at 0.6 rad and 2 /s; faster returns
/// recovered a few more (1,789 at 8 /s) but return within a fraction of a step, which the
/// steps cannot follow.
const DECK_RETURN_MAX_ANGLE_RAD: f64 = 0.6;

/// A path's corner waypoint is reached within this distance, m.
const WAYPOINT_REACHED_M: f64 = 0.5;

/// Within this distance, m, a corner's waypoint is passed once the body is beside or past it
/// along the path's next leg.
const CORNER_PASSED_M: f64 = 1.0;
