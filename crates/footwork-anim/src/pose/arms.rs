//! The arms of a pose: each upper arm pitches against the opposite leg (its foot ahead of
//! the hip in the core body's frame), held slightly out; the elbows bend a little walking
//! and to about 90 degrees running (blended by the gait, `gait_blend.rs`), more as the arm
//! swings forward.

use glam::{DMat3, DQuat, DVec3};

use super::plan::PosePlan;
use super::quat::{mul_x, mul_z};
use super::PoseStyle;

/// The arms' rotations, per side: the upper arms' local and world rotations (their parents
/// turn with the body) and the forearms' local rotations (the elbow's bend).
pub(super) struct Arms {
    pub(super) arm_local: [DQuat; 2],
    pub(super) arm_world: [DQuat; 2],
    pub(super) fore_local: [DQuat; 2],
}

/// The arms for a pelvis at `com` with rotation `body` (the core's body: `core_body_m`), the
/// feet's contact points as posed at `foot_pos` and a gait `running` of the way from walking
/// to running. Local rotations Rz(out) Rx(-pitch) and Rx(-(elbow + pitch / 2)) from the half
/// angles' sines and cosines (the forearm's by the half-angle and angle-sum formulas).
pub(super) fn swing_arms(
    plan: &PosePlan,
    style: &PoseStyle,
    running: f64,
    com: DVec3,
    body: DQuat,
    core_body_m: &DMat3,
    foot_pos: &[DVec3; 2],
) -> Arms {
    // sines and cosines (the forearm's by the half-angle and angle-sum formulas).
    let (sin_out, cos_out) = style_sincos(style.arm_abduction_rad * 0.5);
    let elbow_bend =
        style.elbow_bend_rad + running * (style.running_elbow_bend_rad - style.elbow_bend_rad);
    let mut arm_local = [DQuat::IDENTITY; 2];
    let mut arm_world = [DQuat::IDENTITY; 2];
    let mut fore_local = [DQuat::IDENTITY; 2];
    for s in 0..2 {
        let o = 1 - s;
        // (The leg's pitch in the core's body frame: the lean does not swing the arms.)
        let rel = core_body_m.transpose() * (foot_pos[o] - com) - plan.legs[o].hip_offset_m;
        // atan2(z, x) with x > 0 is atan(z / x) (libm's atan2 computes just that).
        let pitch = style.arm_swing_gain * libm::atan(rel.z / (-rel.y).max(1.0e-6));
        // sin and cos of -pitch / 2.
        let (sp, cp) = libm::sincos(-pitch * 0.5);
        let sz = if s == 0 { sin_out } else { -sin_out };
        arm_local[s] = DQuat::from_xyzw(cos_out * sp, sz * sp, sz * cp, cos_out * cp);
        // body * Rz(out) * Rx(-pitch), as two single-axis products.
        arm_world[s] = mul_x(mul_z(body, sz, cos_out), sp, cp);
        let (sf, cf) = libm::sincos(-(elbow_bend + 0.5 * pitch.max(0.0)) * 0.5);
        fore_local[s] = DQuat::from_xyzw(sf, 0.0, 0.0, cf);
    }
    Arms {
        arm_local,
        arm_world,
        fore_local,
    }
}

/// `libm::sincos` of a half angle of the style, with that of the default style's arm
/// abduction ([`PoseStyle::default`]: arms held out 0.08 rad) precomputed: the style comes
/// with every call, and this is the only trigonometric call of the pose that depends on
/// nothing of the frame (the elbows' bend blends with the gait). The constant is libm's own
/// result, bit for bit (checked by a test).
#[inline]
pub(super) fn style_sincos(half_angle_rad: f64) -> (f64, f64) {
    if half_angle_rad == DEFAULT_HALF_ABDUCTION.0 {
        (DEFAULT_HALF_ABDUCTION.1, DEFAULT_HALF_ABDUCTION.2)
    } else {
        libm::sincos(half_angle_rad)
    }
}

/// Half the default arm abduction (0.08 / 2 rad), and its `libm::sincos`.
pub(super) const DEFAULT_HALF_ABDUCTION: (f64, f64, f64) =
    (0.04, 0.03998933418663416, 0.9992001066609779);
