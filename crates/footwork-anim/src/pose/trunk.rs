//! The trunk of a pose: the pelvis (`Hips`) at the CoM with the core's body orientation
//! leaned forward about its side axis (2 degrees walking, 9 running, blended by the gait,
//! `gait_blend.rs`; the spine and chest turn with it), and the head kept level (body yaw
//! only), the neck halfway between chest and head.

use footwork_core::CharacterFrame;
use glam::{DMat3, DQuat, DVec3};

use super::quat::{mul_x, mul_y};
use super::PoseStyle;
use crate::gait_blend::{RUNNING_LEAN_RAD, WALKING_LEAN_RAD};

/// The pelvis's rotation: the core's body leaned forward.
pub(super) struct Trunk {
    /// The pelvis's world rotation (the core's body leaned), and as a matrix: most joints and
    /// every body-frame vector use it.
    pub(super) body: DQuat,
    pub(super) body_m: DMat3,
    /// The core's own body rotation as a matrix, for the heading and the legs' pitches, which
    /// the lean leaves as they are.
    pub(super) core_body_m: DMat3,
}

/// The head and the neck: their world rotations and the local rotation both take.
pub(super) struct HeadNeck {
    pub(super) head_q: DQuat,
    pub(super) neck_q: DQuat,
    pub(super) neck_local: DQuat,
}

/// The pelvis and trunk leaned forward about the core body's (`core_body`) side axis by the
/// style's share of the lean for a gait `running` of the way from walking to running (the hip
/// joints lie on that axis, so the legs' attachments stay where the core has them).
pub(super) fn lean_trunk(core_body: DQuat, style: &PoseStyle, running: f64) -> Trunk {
    let lean = style.trunk_lean_scale
        * (WALKING_LEAN_RAD + running * (RUNNING_LEAN_RAD - WALKING_LEAN_RAD));
    let (sin_lean, cos_lean) = libm::sincos(0.5 * lean);
    let body = mul_x(core_body, sin_lean, cos_lean).normalize();
    // The body rotation as a matrix: most joints and every body-frame vector use it (the
    // core's own for the heading and the legs' pitches, which the lean leaves as they are).
    let body_m = DMat3::from_quat(body);
    let core_body_m = DMat3::from_quat(core_body);
    Trunk {
        body,
        body_m,
        core_body_m,
    }
}

/// The level head: body yaw only, blended toward the chest by the style weight (fully level
/// by default: no slerp). The neck is halfway between the chest (the body) and the head: the
/// normalised sum of the two on the same hemisphere is their slerp at 1/2.
pub(super) fn head_and_neck(frame: &CharacterFrame, style: &PoseStyle, trunk: &Trunk) -> HeadNeck {
    let (body, core_body_m) = (trunk.body, &trunk.core_body_m);
    let level = level_rotation(core_body_m.z_axis, frame.heading_rad);
    let weight = style.head_level_weight.clamp(0.0, 1.0);
    let (head_q, mut chest_to_head) = if weight == 1.0 {
        // The head is the level rotation (y only); on the body's hemisphere, as slerp has it.
        let head = if body.dot(level) < 0.0 { -level } else { level };
        (head, mul_y(body.conjugate(), head.y, head.w))
    } else {
        let head = body.slerp(level, weight);
        (head, body.conjugate() * head)
    };
    // The neck's local rotation is the half of the chest-to-head rotation m (normalise 1 + m
    // with m on the identity's hemisphere), and so is the head's local rotation.
    if chest_to_head.w < 0.0 {
        chest_to_head = -chest_to_head;
    }
    let neck_local = DQuat::from_xyzw(
        chest_to_head.x,
        chest_to_head.y,
        chest_to_head.z,
        1.0 + chest_to_head.w,
    )
    .normalize();
    let neck_q = if body.dot(head_q) < 0.0 {
        (body - head_q).normalize()
    } else {
        (body + head_q).normalize()
    };
    HeadNeck {
        head_q,
        neck_q,
        neck_local,
    }
}

/// The level head's rotation: the body's heading about +Y, from its forward axis `fwd`
/// (world) without a trigonometric call: with `c + i s` the unit heading, the half-angle
/// rotation is proportional to `(s, 1 + c)`, or for headings beyond +-90 degrees, where
/// `1 + c` loses precision, to `(sign(s) (1 - c), |s|)`. `fallback_rad` when the body
/// points straight up or down.
fn level_rotation(fwd: DVec3, fallback_rad: f64) -> DQuat {
    let r2 = fwd.x * fwd.x + fwd.z * fwd.z;
    if r2 > 1.0e-12 {
        let r = r2.sqrt();
        let (s, w) = if fwd.z >= 0.0 {
            (fwd.x, r + fwd.z)
        } else {
            ((r - fwd.z).copysign(fwd.x), fwd.x.abs())
        };
        let k = 1.0 / (s * s + w * w).sqrt();
        DQuat::from_xyzw(0.0, s * k, 0.0, w * k)
    } else {
        DQuat::from_rotation_y(fallback_rad)
    }
}
