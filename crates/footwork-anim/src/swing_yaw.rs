//! The yaw of a swinging foot. The core keeps a swinging foot at the yaw it lifted off with and
//! gives it the heading at touchdown, so in a turn the foot (and with it the knee, which bends
//! toward the toe, and the thigh) would turn by the heading's change over the swing, 10-25
//! degrees a step, in the frame of touchdown. The pose turns a swinging foot from its own yaw
//! toward the heading as the foot passes its hip along the direction of travel: its own yaw
//! [`SWING_YAW_FROM_SHARE`] of the leg behind the hip (after lift-off), the heading from
//! [`SWING_YAW_TO_SHARE`] ahead (before touchdown), a smoothstep between. A stance foot keeps
//! the core's yaw.

use std::f64::consts::{PI, TAU};

use footwork_core::{CharacterFrame, FootContact};

use crate::gait_blend::moving_weight;

/// The swinging foot keeps its own yaw up to this share of the leg behind its hip, along the
/// direction of travel (walking and running feet lift off 0.3-0.6 leg lengths behind).
pub(crate) const SWING_YAW_FROM_SHARE: f64 = -0.3;
/// The swinging foot has the heading from this share of the leg ahead of its hip (walking and
/// running feet touch down 0.25-0.46 leg lengths ahead).
pub(crate) const SWING_YAW_TO_SHARE: f64 = 0.2;

/// The yaw the pose gives foot `side` of `frame`, rad (see the module's description).
pub(crate) fn foot_yaw_rad(frame: &CharacterFrame, side: usize) -> f64 {
    let foot = &frame.feet[side];
    if foot.contact == FootContact::Stance {
        return foot.yaw_rad;
    }
    // The heading's difference from the foot's yaw, in [-pi, pi).
    let diff = (frame.heading_rad - foot.yaw_rad + PI).rem_euclid(TAU) - PI;
    if diff == 0.0 || !diff.is_finite() {
        return foot.yaw_rad;
    }
    // The direction of travel: the CoM's horizontal velocity, blended into the heading as the
    // character slows to a stand.
    let (sin_h, cos_h) = libm::sincos(frame.heading_rad);
    let v = frame.com_vel_world;
    let speed = (v.x * v.x + v.z * v.z).sqrt();
    let moving = if speed > 1.0e-9 {
        moving_weight(frame)
    } else {
        0.0
    };
    let (mut dx, mut dz) = (sin_h * (1.0 - moving), cos_h * (1.0 - moving));
    if moving > 0.0 {
        dx += moving * v.x / speed;
        dz += moving * v.z / speed;
    }
    let norm = (dx * dx + dz * dz).sqrt();
    if norm < 1.0e-9 {
        (dx, dz) = (sin_h, cos_h);
    } else {
        (dx, dz) = (dx / norm, dz / norm);
    }
    let ahead = foot.pos_world - foot.hip_pos_world;
    let share = (ahead.x * dx + ahead.z * dz) / frame.leg_rest_length_m.max(1.0e-6);
    let t = ((share - SWING_YAW_FROM_SHARE) / (SWING_YAW_TO_SHARE - SWING_YAW_FROM_SHARE))
        .clamp(0.0, 1.0);
    if !t.is_finite() {
        return foot.yaw_rad;
    }
    foot.yaw_rad + t * t * (3.0 - 2.0 * t) * diff
}
