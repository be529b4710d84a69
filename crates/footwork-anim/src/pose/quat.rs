//! The quaternion arithmetic the pose builds its rotations with: frames from axes, a vector
//! rotated, and products with single-axis rotations given by their half angles' sines and
//! cosines (fewer operations than the general product; equal to it up to rounding).

use glam::{DMat3, DQuat, DVec3};

use crate::ik::perpendicular_toward;

/// Orthonormal, right-handed frame with `aim` as the first axis and `pole` (made
/// perpendicular) as the second.
pub(super) fn aim_frame(aim: DVec3, pole: DVec3) -> DMat3 {
    let a = aim.normalize_or(DVec3::NEG_Y);
    let p = perpendicular_toward(a, pole);
    DMat3::from_cols(a, p, a.cross(p))
}

/// Rotation taking a bone from its rest direction `rest_aim` (rest pole: forward, +Z) to
/// `aim` with its pole toward `pole`. The general form, for the rare legs the plane form of
/// [`leg_rotations`](super::legs::leg_rotations) does not cover.
pub(super) fn bone_rotation(rest_aim: DVec3, aim: DVec3, pole: DVec3) -> DQuat {
    let rest = aim_frame(rest_aim, DVec3::Z);
    let target = aim_frame(aim, pole);
    DQuat::from_mat3(&(target * rest.transpose())).normalize()
}

/// Unit quaternion of the rotation whose matrix has the orthonormal columns `x`, `y`, `z`.
#[inline]
pub(super) fn quat_from_axes(x: DVec3, y: DVec3, z: DVec3) -> DQuat {
    DQuat::from_mat3(&DMat3::from_cols(x, y, z))
}

/// `v` rotated by the unit quaternion `q`, as `v + w t + q x t` with `t = 2 q x v` (fewer
/// operations than glam's `q * v`; equal to it up to rounding).
#[inline(always)]
pub(super) fn rotate(q: DQuat, v: DVec3) -> DVec3 {
    let b = DVec3::new(q.x, q.y, q.z);
    let t = b.cross(v) * 2.0;
    v + t * q.w + b.cross(t)
}

/// `q * (0, 0, s, c)`: `q` times a rotation about z with half-angle sine `s`, cosine `c`
/// (the quaternion product with the zero terms left out).
#[inline]
pub(super) fn mul_z(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.x * c + q.y * s,
        q.y * c - q.x * s,
        q.w * s + q.z * c,
        q.w * c - q.z * s,
    )
}

/// `q * (0, s, 0, c)`: `q` times a rotation about y (see [`mul_z`]).
#[inline]
pub(super) fn mul_y(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.x * c - q.z * s,
        q.w * s + q.y * c,
        q.x * s + q.z * c,
        q.w * c - q.y * s,
    )
}

/// `q * (s, 0, 0, c)`: `q` times a rotation about x (see [`mul_z`]).
#[inline]
pub(super) fn mul_x(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.w * s + q.x * c,
        q.y * c + q.z * s,
        q.z * c - q.y * s,
        q.w * c - q.x * s,
    )
}
