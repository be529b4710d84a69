//! The step planner: its equations, Eq 7 (step distance from energy, with terrain height
//! change) and Eq 8 (push/pull bias), the capture-point offsets that steer the speed, and
//! `plan_foothold`, the foothold of a swing foot as a pure function of its inputs.

use glam::{DVec2, DVec3};

use crate::character::Gait;
use crate::params::CharacterParams;
use crate::surface::Surface;

/// Eq 7: the step `d` (m, world (x, z)) from the CoM's ground projection along the
/// horizontal velocity `v` (m/s, world (x, z)) at which to place the foot so the pendulum
/// vaults to rest over it (v' = 0): the paper's `|d| = |v| / (2 g) sqrt(v^2 + 4 g (h - s))`
/// along `v`, computed as `v / (2 g) * sqrt(|v|^2 + 4 g (h - s))` without normalizing `v`
/// (zero for `v = 0`). `h_minus_s`: CoM height above the current support minus the height
/// change s of the new foothold (stairs up: s > 0), m, non-positive (foothold above the
/// CoM) giving 0; `g`: gravity, m/s^2; `inv_g` is `1 / g` (s^2/m). Derived from Eq 6 with
/// `h' = sqrt((h - s)^2 + d^2)`.
pub fn step_offset_eq7(v: DVec2, h_minus_s: f64, g: f64, inv_g: f64) -> DVec2 {
    let inner = v.length_squared() + 4.0 * g * h_minus_s.max(0.0);
    v * (0.5 * inv_g * inner.sqrt())
}

/// Eq 8: the bias beta (non-dimensional) that a sustained external force needs,
/// `beta = (b . F_p) / ((u . a) |F_g|)`.
///
/// `force_along_walk_n`: `b . F_p`, the external force (N) along the walking direction b;
/// `leg_alignment`: `u . a`, the cosine between the leg axis and gravity (1 for a vertical
/// leg); `weight_n`: `|F_g| = m g`, N. For a horizontal force this is `tan(theta)` of the lean.
pub fn pull_bias_beta(force_along_walk_n: f64, leg_alignment: f64, weight_n: f64) -> f64 {
    force_along_walk_n / (leg_alignment.max(0.1) * weight_n)
}

/// Eq 8, applied to the foothold: `d' = d + beta k_p`, an offset (m, world, horizontal) of
/// `beta k_p` along the walking direction b, with `beta = (b . F_p) / ((u . a) |F_g|)`.
/// `sustained_force_n` is `F_p`, the sustained external force (N; its horizontal part
/// counts); `walk_dir` the unit walking direction b (world, horizontal), or zero when
/// halting, where b is the force's own horizontal direction (the whole horizontal force);
/// `leg_up` the unit stance leg, foot to hip, whose height is `u . a`, its cosine with the
/// vertical; `weight_n` `|F_g| = m g`, N; `gain_m` the paper's k_p (0.4).
pub fn pull_bias_offset(
    sustained_force_n: DVec3,
    walk_dir: DVec3,
    leg_up: DVec3,
    weight_n: f64,
    gain_m: f64,
) -> DVec3 {
    let horizontal = DVec3::new(sustained_force_n.x, 0.0, sustained_force_n.z);
    // No force (the usual case): no square root.
    let magnitude_sq = horizontal.length_squared();
    if magnitude_sq < 1e-18 {
        return DVec3::ZERO;
    }
    let (b, along) = if walk_dir == DVec3::ZERO {
        let magnitude = magnitude_sq.sqrt();
        (horizontal / magnitude, magnitude)
    } else {
        (walk_dir, walk_dir.dot(horizontal))
    };
    b * (pull_bias_beta(along, leg_up.y, weight_n) * gain_m)
}

/// The lowest CoM height above the support the pendulum is taken at, m: a collapsing body
/// does not give an infinite frequency.
pub const MIN_PENDULUM_HEIGHT_M: f64 = 0.05;

/// Linear inverted pendulum frequency `w = sqrt(g / h)`, 1/s, for CoM height `h_m` above the
/// support and gravity `g`.
pub fn pendulum_frequency(g: f64, h_m: f64) -> f64 {
    // sqrt(g h) / h: the root and the reciprocal at once rather than a division and then a
    // root (the planner's touchdown prediction waits on it).
    let h = h_m.max(MIN_PENDULUM_HEIGHT_M);
    (g * h).sqrt() * (1.0 / h)
}

/// The square of [`pendulum_frequency`], `g / h` (1/s^2), without the square root.
pub fn pendulum_frequency_squared(g: f64, h_m: f64) -> f64 {
    g / h_m.max(MIN_PENDULUM_HEIGHT_M)
}

/// Capture-point offsets for steady walking (after Englsberger et al. 2015): placing the foot
/// `b` short of the capture point lets the body move past it so the next step starts with the
/// same state. Returns (forward offset, lateral offset) in m for a step of `step_length_m`,
/// lateral spacing `step_width_m` and duration `step_time_s` at pendulum frequency `omega`.
#[inline]
pub fn steady_gait_offsets(
    step_length_m: f64,
    step_width_m: f64,
    step_time_s: f64,
    omega: f64,
) -> (f64, f64) {
    let e = crate::math::exp(omega * step_time_s);
    // One division for both: 1/(e - 1) = (e + 1)/(e^2 - 1) and 1/(e + 1) = (e - 1)/(e^2 - 1).
    let inv = 1.0 / (e * e - 1.0);
    (
        step_length_m * ((e + 1.0) * inv),
        step_width_m * ((e - 1.0) * inv),
    )
}

/// Half the swing of the speed within one single support of a steady linear-pendulum walk,
/// m/s: from `a` (half the step `step_length_m`) behind the stance foot to `a` ahead in
/// `single_support_s` at frequency `omega` (1/s), the speed runs from `a omega / sinh(omega
/// t / 2)` at mid-stance to `a omega coth(omega t / 2)` at the ends; half their difference is
/// `(a omega / 2) tanh(omega t / 4)`. A speed off the command by this much is the gait's own
/// oscillation, not a push.
pub fn steady_speed_swing_mps(step_length_m: f64, single_support_s: f64, omega: f64) -> f64 {
    let a = 0.5 * step_length_m;
    let (e, inv_e) = crate::math::exp_pair(0.25 * omega * single_support_s);
    let tanh = (e - inv_e) / (e + inv_e);
    0.5 * a * omega * tanh
}

/// The speed error (m/s) above which a walker at `speed_cmd_mps` (steps of `step_s` s, their
/// single support `single_support_s` s, pendulum frequency `omega` 1/s) is off its command:
/// [`URGENT_SPEED_ERROR_MPS`] beyond the steady gait's own swing of the speed
/// ([`steady_speed_swing_mps`]). Standing, the urgent error itself.
pub(crate) fn urgent_speed_error_mps(
    speed_cmd_mps: f64,
    step_s: f64,
    single_support_s: f64,
    omega: f64,
) -> f64 {
    if !Gait::is_moving(speed_cmd_mps) {
        return URGENT_SPEED_ERROR_MPS;
    }
    URGENT_SPEED_ERROR_MPS + steady_speed_swing_mps(speed_cmd_mps * step_s, single_support_s, omega)
}

/// The stopping step (m, ahead of the hip at touchdown) of a body whose capture point lies
/// `capture_m` ahead of its hip, at pendulum height `h_m`. A rigid leg landing `d` ahead
/// takes the velocity along itself, leaving `h^2 / (d^2 + h^2)` of the horizontal speed (its
/// cosine squared; the vertical speed left out), so the body comes to rest over the foot for
/// `d (d^2 + h^2) = capture h^2`: four Newton steps from `capture_m`, from above (the cubic
/// is convex and increasing for `d > 0`). For a short step it is the capture point; from
/// 1.8 m/s on a 1 m leg about 0.8 of it (landing on the capture point, the body stopped
/// 0.4 m short of the foot and stepped back).
pub fn stopping_step_m(capture_m: f64, h_m: f64) -> f64 {
    let hh = h_m * h_m;
    let mut d = capture_m;
    for _ in 0..4 {
        d -= (d * d * d + hh * d - capture_m * hh) / (3.0 * d * d + hh);
    }
    d
}

/// The horizontal (x, z) part of a world vector.
#[inline]
fn xz_of(v: DVec3) -> DVec2 {
    DVec2::new(v.x, v.z)
}

/// What the foothold plan reads: the character's state at this instant (world frame, m and
/// m/s unless named otherwise) and the step's command.
#[derive(Clone, Copy)]
pub(crate) struct FootholdInputs {
    /// +1 for a left swing foot, -1 for a right one (along the heading's left).
    pub side_sign: f64,
    /// The stance foot's contact point.
    pub stance_foot: DVec3,
    /// Whether the steps are a recovery from a shove (`CharacterState::brace_left_s` > 0).
    pub recovering_from_shove: bool,
    /// The stance leg's hip.
    pub stance_hip: DVec3,
    /// The swing leg's hip.
    pub swing_hip: DVec3,
    /// Lateral offset of the hips from the CoM (0 for a point-mass body), m.
    pub hip_half_width_m: f64,
    /// The centre of mass.
    pub com: DVec3,
    /// The centre of mass velocity.
    pub com_vel: DVec3,
    /// Planned duration of the swing, s.
    pub swing_duration_s: f64,
    /// Time since lift-off, s.
    pub swing_time_s: f64,
    /// Duration of a step of the steady gait at the command (swing and double support), s.
    pub step_duration_s: f64,
    /// The steering heading's left direction, unit (x, z).
    pub heading_left_xz: DVec2,
    /// Desired speed of this step, m/s.
    pub desired_speed_mps: f64,
    /// Its direction, unit (x, z) (zero when standing).
    pub desired_dir_xz: DVec2,
    /// Desired velocity (x, z), m/s.
    pub desired_vel_xz: DVec2,
    /// Low-passed sustained external force (Eq 8), N.
    pub sustained_force_n: DVec3,
    /// Gravity, m/s^2.
    pub g: f64,
    /// `1 / g`, s^2/m.
    pub inv_g: f64,
}

/// A planned foothold: where, and why it may need a quick step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Foothold {
    /// Position on the surface, world, m.
    pub pos_world: DVec3,
    /// The terrain held the foothold short of the plan (stairs, a step too high).
    pub held_short_by_terrain: bool,
    /// The capture point runs away: the foothold is near the maximum step length.
    pub urgent: bool,
}

/// A speed error (m/s) that calls for quick steps: well above the gait's own oscillation
/// (about 0.15 m/s at 1 m/s).
const URGENT_SPEED_ERROR_MPS: f64 = 0.4;

/// A foothold farther than this fraction of the maximum step length is urgent.
const URGENT_STEP_FRACTION: f64 = 0.85;

/// How far inside the bridge deck's side edges a foothold's sole stays, m (beyond the
/// sole's half width): the planks roll under an off-centre load.
const DECK_EDGE_MARGIN_M: f64 = 0.05;

/// Alexander's relative stride length: a stride (two steps) of `2.3 l (v^2 / (g l))^0.3` for
/// a walking or running animal of leg (hip height) `l` at speed `v` (Alexander 1984, "The
/// gaits of bipedal and quadrupedal animals"; people fit it from slow walking to running).
pub const ALEXANDER_STRIDE_COEFFICIENT: f64 = 2.3;
/// The exponent of the Froude number in Alexander's stride length.
pub const ALEXANDER_STRIDE_EXPONENT: f64 = 0.3;

/// The duration of one step (s) of a steady gait at speed `speed_mps` (m/s) for a leg of
/// `leg_m` (m) under gravity `g` (m/s^2), by dynamic similarity: Alexander's step length
/// `s = 1.15 l Fr^0.3`, with the Froude number `Fr = v^2 / (g l)`, covered at the speed:
/// `T = s / v = 1.15 sqrt(l / g) Fr^-0.2`. The leg's natural time `sqrt(l / g)` sets the
/// scale, so legs of any length at one Froude number take the same steps in units of their
/// leg. Bounded to `[0.5, 2.5] sqrt(l / g)` (0.16-0.8 s for a 1 m leg, 375-75 steps/min), so
/// a creeping command does not hold a foot in the air.
pub fn steady_step_duration_s(speed_mps: f64, leg_m: f64, g: f64) -> f64 {
    let natural_s = (leg_m / g).sqrt();
    let froude = speed_mps * speed_mps / (g * leg_m);
    // T = s / v with v = sqrt(Fr g l): 1.15 sqrt(l/g) Fr^(0.3 - 0.5) (infinite at rest).
    let duration = natural_s
        * (0.5 * ALEXANDER_STRIDE_COEFFICIENT)
        * libm::pow(froude, ALEXANDER_STRIDE_EXPONENT - 0.5);
    duration.clamp(0.5 * natural_s, 2.5 * natural_s)
}

/// The foothold of the swing foot, a pure function of the character's parameters `p`, its
/// state `i` and the surface: the swing hip's capture point at the predicted touchdown
/// (Eq 7 with the height change of the new foothold), short of it by the offsets of a steady
/// gait while walking, shifted by the push/pull bias (Eq 8), kept on its own side of the
/// stance foot, within the longest step, on the bridge deck (`Bridge::keep_on_deck`), and
/// within a step's height (moved onto a tread on stairs).
#[inline(always)]
pub(crate) fn plan_foothold(
    p: &CharacterParams,
    i: &FootholdInputs,
    surface: &Surface,
) -> Foothold {
    let h = (i.com.y - i.stance_foot.y).max(0.2);
    let omega = pendulum_frequency(i.g, h);
    let t_rem = (i.swing_duration_s - i.swing_time_s).max(0.0);
    // The stance leg pushes along foot -> hip, so its pendulum is the stance hip about
    // the stance foot. Predict it at touchdown.
    // Horizontal quantities as (x, z) pairs.
    let stance_xz = xz_of(i.stance_foot);
    let x0 = xz_of(i.stance_hip) - stance_xz;
    let v0 = xz_of(i.com_vel);
    let (e, inv_e) = crate::math::exp_pair(omega * t_rem);
    let (c, s) = (0.5 * (e + inv_e), 0.5 * (e - inv_e));
    // 1/omega = omega h / g.
    let x_td = x0 * c + v0 * (s * omega * h.max(MIN_PENDULUM_HEIGHT_M) * i.inv_g);
    let v_td = x0 * (omega * s) + v0 * c;
    // The swing hip at touchdown keeps its offset from the stance hip (the body is held
    // level by the upright torque).
    let hip_td = stance_xz + x_td + (xz_of(i.swing_hip) - xz_of(i.stance_hip));
    // Eq 7 with the height change s of the new foothold (one fixed-point pass).
    let guess = hip_td + step_offset_eq7(v_td, h, i.g, i.inv_g);
    let s_rise = surface.height(guess.x, guess.y) - i.stance_foot.y;
    // Capture point of the swing leg's pendulum (on level ground the guess already is).
    let xi = if s_rise == 0.0 {
        guess
    } else {
        hip_td + step_offset_eq7(v_td, h - s_rise, i.g, i.inv_g)
    };
    let left = i.heading_left_xz;
    let speed_cmd = i.desired_speed_mps;
    // The foothold, and the steady gait's forward offset: the capture point lies this far
    // past the foothold at touchdown (0 when stopping).
    let (mut target, steady_forward_offset_m) = if Gait::is_moving(speed_cmd) {
        // Walking: short of the capture point by the offsets of a steady gait, so the
        // body moves on past the foot at the commanded speed. The hips already stand
        // apart, so only the remaining width swings the body sideways.
        let fwd = i.desired_dir_xz;
        let width = (p.step_width_m - 2.0 * i.hip_half_width_m).max(0.0);
        let (b_f, b_l) = steady_gait_offsets(
            speed_cmd * i.step_duration_s,
            width,
            i.step_duration_s,
            omega,
        );
        (xi - fwd * b_f + left * (i.side_sign * b_l), b_f)
    } else {
        // Stopping: short of the capture point by what the landing's collision takes, which
        // brings the body to rest over the foot. Not in the recovery steps after a shove:
        // they land on the capture point, so the collision of a step far short of it does
        // not take out a shove no person could step out of (300 N s standing was caught
        // in six crouching steps).
        let offset = xi - hip_td;
        let capture_m = offset.length();
        let share = if capture_m > 0.0 && !i.recovering_from_shove {
            stopping_step_m(capture_m, h) / capture_m
        } else {
            1.0
        };
        (hip_td + offset * share, 0.0)
    };
    // Eq 8: the push/pull bias.
    if p.pull_bias_enabled && i.sustained_force_n != DVec3::ZERO {
        let walk_dir = if Gait::is_moving(speed_cmd) {
            DVec3::new(i.desired_dir_xz.x, 0.0, i.desired_dir_xz.y)
        } else {
            DVec3::ZERO
        };
        target += xz_of(pull_bias_offset(
            i.sustained_force_n,
            walk_dir,
            (i.stance_hip - i.stance_foot).normalize_or(DVec3::Y),
            p.mass_kg * i.g,
            p.pull_bias_gain_m,
        ));
    }
    // No crossing over: keep the swing foot on its own side of the stance foot.
    let rel = target - stance_xz;
    let lateral = rel.dot(left) * i.side_sign;
    let min_gap = 0.5 * p.step_width_m.min(0.2).max(p.foot_width_m + 0.02);
    // A crossover: the foothold the capture point asks for lies more than a sole's width
    // past the line the swing foot may reach (the no-crossing gap from the stance foot).
    // Pushed toward the stance side, the body moves out over the stance foot for as long as
    // this swing lasts, so the swing foot lands at once, beside the stance foot, and the
    // stance foot, the next swing, steps out under the body (a person's side step). A
    // turn's inner steps ask for footholds a few centimetres inside the gap, which are moved
    // out as they are (quick, those steps landed with a snap of the knee in the pose: the
    // anim crate's terrain_pose test).
    let crosses_over = lateral < min_gap - p.foot_width_m;
    if lateral < min_gap {
        target += left * (i.side_sign * (min_gap - lateral));
    }
    // Urgent: the swing hip's capture point *now* (Eq 7, no prediction) is already past
    // the longest step, by more than a steady walk puts it past its foothold; then the swing
    // is shortened.
    let xi_now = xz_of(i.swing_hip) + step_offset_eq7(v0, h, i.g, i.inv_g);
    // Or, on open ground, the body moves off the commanded velocity by more than the
    // steady gait's own swing of the speed (a push while walking). On stairs the quick steps
    // follow from the treads instead.
    let far_m = URGENT_STEP_FRACTION * p.max_step_length_m + steady_forward_offset_m;
    let far = (xi_now - stance_xz).length_squared() > far_m * far_m;
    let off_sq = (v0 - i.desired_vel_xz).length_squared();
    // The urgent error is at least [`URGENT_SPEED_ERROR_MPS`] (the steady swing of the
    // speed is not negative for durations that are not), so a smaller error is not off the
    // command, without working the swing out.
    let off_speed = if off_sq <= URGENT_SPEED_ERROR_MPS * URGENT_SPEED_ERROR_MPS
        && i.step_duration_s >= 0.0
        && i.swing_duration_s >= 0.0
    {
        false
    } else {
        let urgent_error =
            urgent_speed_error_mps(speed_cmd, i.step_duration_s, i.swing_duration_s, omega);
        off_sq > urgent_error * urgent_error
    };
    // Maximum step length from the stance foot.
    let rel = target - stance_xz;
    let rel_sq = rel.length_squared();
    if rel_sq > p.max_step_length_m * p.max_step_length_m {
        target = stance_xz + rel * (p.max_step_length_m / rel_sq.sqrt());
    }
    // A foothold more than a step's height above or below the stance foot is out of
    // reach: take the farthest point toward it that is within reach.
    let max_rise = p.max_step_height_m;
    let from = stance_xz;
    // Level ground: every foothold is at its one height and none is moved to a tread
    // (what the general search below finds there, without the queries).
    if let Some(h) = surface
        .level_ground_m
        .filter(|h| (h - i.stance_foot.y).abs() <= max_rise)
    {
        return Foothold {
            pos_world: DVec3::new(target.x, h, target.y),
            held_short_by_terrain: false,
            urgent: far || off_speed || crosses_over,
        };
    }
    // On the bridge, a foothold stays on the deck: inside its edges by the sole's half
    // width and a margin, and on a plank rather than over a gap. A foothold moved in is
    // held short by the terrain (a quick step follows, as on stairs).
    let mut held_on_deck = false;
    if let Some(b) = surface.bridge {
        let margin = 0.5 * p.foot_width_m + DECK_EDGE_MARGIN_M;
        let (x, z) = b.keep_on_deck(target.x, target.y, margin);
        let kept = DVec2::new(x, z);
        if (kept - target).length_squared() > 0.02 * 0.02 {
            held_on_deck = true;
        }
        target = kept;
    }
    let height_ok = |q: DVec2| {
        let (sx, sz) = surface.terrain.snap_foothold(q.x, q.y);
        let y = surface.at(sx, sz).height_m;
        (y - i.stance_foot.y).abs() <= max_rise
    };
    let mut limited = held_on_deck;
    if !height_ok(target) {
        limited = true;
        let to = target;
        target = from + (to - from) * 0.05;
        for k in (1..=16).rev() {
            let q = from + (to - from) * (k as f64 / 16.0);
            if height_ok(q) {
                target = q;
                break;
            }
        }
    }
    // On stairs, the middle of a tread; a foothold pulled back caps the speed too.
    let (sx, sz) = surface.terrain.snap_foothold(target.x, target.y);
    let on_stairs = (sx, sz) != (target.x, target.y);
    let mut snapped = DVec2::new(sx, sz);
    if (snapped - target).dot(target - from) < -0.02 {
        limited = true;
    }
    // The snap moves a foothold up to half a tread on: past the longest step, the middle of
    // the tread before it (or the landing) is taken instead, held short, rather than a
    // tread out of reach (often a step down, which the stance knee would yield toward).
    if (snapped - from).length_squared() > p.max_step_length_m * p.max_step_length_m {
        if let Some((run_m, dir)) = surface.terrain.stairs_near(snapped.x, snapped.y, 0.0) {
            let back = if (snapped - from).dot(dir) >= 0.0 {
                snapped - dir * run_m
            } else {
                snapped + dir * run_m
            };
            let (bx, bz) = surface.terrain.snap_foothold(back.x, back.y);
            snapped = DVec2::new(bx, bz);
            limited = true;
        }
    }
    target = snapped;
    let y = surface.at(target.x, target.y).height_m;
    Foothold {
        pos_world: DVec3::new(target.x, y, target.y),
        held_short_by_terrain: limited,
        urgent: far || crosses_over || (off_speed && !limited && !on_stairs),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq 7 as the paper writes it, the distance `|d| = |v| / (2 g) sqrt(v^2 + 4 g (h - s))`
    /// (m) for a speed `v` (m/s): the oracle of the vector form the step calls.
    fn step_distance_eq7(v: f64, h_minus_s: f64, g: f64) -> f64 {
        let inner = v * v + 4.0 * g * h_minus_s.max(0.0);
        v.abs() / (2.0 * g) * inner.sqrt()
    }

    #[test]
    fn the_stopping_step_solves_its_cubic_and_is_the_capture_point_when_short() {
        for (c, h) in [(0.05, 0.95), (0.3, 0.95), (0.57, 0.83), (0.8, 0.7)] {
            let d = stopping_step_m(c, h);
            // The residual of d (d^2 + h^2) = c h^2, relative to c h^2.
            let residual = (d * (d * d + h * h) - c * h * h) / (c * h * h);
            assert!(
                residual.abs() < 1e-6,
                "c {c} h {h}: d {d}, residual {residual}"
            );
            assert!(d > 0.0 && d <= c);
        }
        // A short step loses (c / h)^2 of its speed: nearly none.
        let (c, h) = (0.05, 0.95);
        assert!((stopping_step_m(c, h) - c).abs() < 0.01 * c);
    }

    #[test]
    fn eq7_matches_model_notes_values() {
        assert!((step_distance_eq7(0.5, 1.0, 9.8) - 0.16).abs() < 5e-3);
        assert!((step_distance_eq7(1.0, 1.0, 9.8) - 0.3235).abs() < 1e-4);
        assert!((step_distance_eq7(2.0, 1.0, 9.8) - 0.67).abs() < 5e-3);
    }

    #[test]
    fn eq7_tends_to_the_capture_point_for_small_speed() {
        let v = 1e-3;
        let cp = v * (1.0f64 / 9.8).sqrt();
        assert!((step_distance_eq7(v, 1.0, 9.8) - cp).abs() / cp < 1e-6);
    }

    #[test]
    fn eq7_solves_the_energy_balance_of_eq6() {
        // 1/2 v^2 + g (h - s) = g sqrt((h - s)^2 + d^2)
        for (v, hs) in [(0.7, 1.0), (1.3, 0.85), (2.5, 1.15)] {
            let d = step_distance_eq7(v, hs, 9.8);
            let lhs = 0.5 * v * v + 9.8 * hs;
            let rhs = 9.8 * (hs * hs + d * d).sqrt();
            assert!((lhs - rhs).abs() < 1e-9, "{lhs} vs {rhs}");
        }
    }

    #[test]
    fn eq7_vector_form_is_the_distance_along_the_velocity() {
        for (v, hs) in [
            (DVec2::new(0.3, 1.1), 0.95),
            (DVec2::new(-2.0, 0.4), 1.2),
            (DVec2::ZERO, 1.0),
        ] {
            let d = step_distance_eq7(v.length(), hs, 9.8);
            let want = v.normalize_or_zero() * d;
            let got = step_offset_eq7(v, hs, 9.8, 1.0 / 9.8);
            assert!((got - want).length() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn steady_gait_offsets_are_length_over_e_minus_1_and_width_over_e_plus_1() {
        for (omega, t) in [(3.13, 0.4), (2.6, 0.25), (4.0, 0.6)] {
            let e = libm::exp(omega * t);
            let (f, l) = steady_gait_offsets(0.52, 0.16, t, omega);
            assert!((f - 0.52 / (e - 1.0)).abs() < 1e-14, "{f}");
            assert!((l - 0.16 / (e + 1.0)).abs() < 1e-14, "{l}");
        }
    }

    #[test]
    fn the_steady_step_is_alexanders_half_stride_covered_at_the_speed() {
        // A 1 m leg at 1 m/s: Fr = 1/9.8, s = 1.15 Fr^0.3 = 0.579 m, T = 0.579 s.
        let t = steady_step_duration_s(1.0, 1.0, 9.8);
        let s = 1.15 * libm::pow(1.0 / 9.8, 0.3);
        assert!((t - s).abs() < 1e-12, "{t} vs {s}");
        // Dynamic similarity: one Froude number, one T sqrt(g/l), whatever the leg.
        for (l, fr) in [(0.5, 0.05), (1.7, 0.2), (0.8, 0.4)] {
            let v = f64::sqrt(fr * 9.8 * l);
            let a = steady_step_duration_s(v, l, 9.8) * (9.8 / l).sqrt();
            let b = steady_step_duration_s(f64::sqrt(fr * 9.8), 1.0, 9.8) * 9.8f64.sqrt();
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        // Standing still: the slowest step, not an infinite one.
        assert_eq!(
            steady_step_duration_s(0.0, 1.0, 9.8),
            2.5 * (1.0f64 / 9.8).sqrt()
        );
    }

    #[test]
    fn eq8_is_the_lean_angle_for_a_horizontal_force() {
        let beta = pull_bias_beta(50.0, 1.0, 70.0 * 9.8);
        assert!((beta - 50.0 / 686.0).abs() < 1e-12);
        let off = pull_bias_offset(DVec3::new(0.0, 0.0, 50.0), DVec3::Z, DVec3::Y, 686.0, 0.4);
        assert!((off.z - 0.4 * 50.0 / 686.0).abs() < 1e-12 && off.x == 0.0);
    }

    #[test]
    fn eq8_takes_the_force_along_the_walk_over_the_legs_share_of_gravity() {
        // b . F_p: a pull of 50 N at 60 degrees to the walk counts 25 N, along the walk.
        let (s, c) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
        let pull = DVec3::new(50.0 * s, 0.0, 50.0 * c);
        let off = pull_bias_offset(pull, DVec3::Z, DVec3::Y, 686.0, 0.4);
        assert!(
            (off.z - 0.4 * 25.0 / 686.0).abs() < 1e-12 && off.x == 0.0,
            "{off}"
        );
        // u . a: a stance leg 20 degrees off the vertical carries cos 20 of gravity.
        let leg = DVec3::new(0.0, 20f64.to_radians().cos(), 20f64.to_radians().sin());
        let off = pull_bias_offset(DVec3::new(0.0, 0.0, 50.0), DVec3::Z, leg, 686.0, 0.4);
        let expected = 0.4 * 50.0 / (20f64.to_radians().cos() * 686.0);
        assert!((off.z - expected).abs() < 1e-12, "{off}");
        // A pull against the walk shortens the step; halting, the whole force counts along
        // its own direction.
        let back = pull_bias_offset(DVec3::new(0.0, 0.0, -50.0), DVec3::Z, DVec3::Y, 686.0, 0.4);
        assert!((back.z + 0.4 * 50.0 / 686.0).abs() < 1e-12);
        let halt = pull_bias_offset(
            DVec3::new(30.0, 0.0, 40.0),
            DVec3::ZERO,
            DVec3::Y,
            686.0,
            0.4,
        );
        assert!((halt - DVec3::new(0.6, 0.0, 0.8) * (0.4 * 50.0 / 686.0)).length() < 1e-12);
    }
}
