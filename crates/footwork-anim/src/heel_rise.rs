//! The heel rise of a stance foot the leg cannot reach flat (the trailing foot of a walking
//! double support, whose leg the core lets reach past its rest length onto the toe): the foot
//! pivots about its ball, the toes staying down.

use glam::{DMat3, DVec3};

use crate::ik::SOFT_REACH_SHARE;

/// A heel rise: the foot's pitch about its side axis.
pub(crate) struct HeelRise {
    /// Pitch of the foot about its ball, rad (heel up).
    pub angle_rad: f64,
}

/// The heel rise that lets a leg of `leg_m` (m, hip to ankle when straight) from `hip`
/// (world, m), short of it by the share `margin`, reach a foot whose flat ankle would be at
/// `ankle_flat` (world, m), with axes `foot_m` and its ball at `ball_foot_local_m` (m, the
/// foot's frame): the foot pivots about its ball by the smallest pitch that brings the ankle
/// to that reach, at most
/// [`MAX_HEEL_RISE_RAD`]; `None` when the flat foot is already within reach or no pitch up to
/// that brings it there. In closed form: with `b` the ball from the hip and `v` the ankle
/// from the ball, both in the foot's frame, the squared reach after a pitch `a` about the
/// frame's x axis is `|b|^2 + |v|^2 + 2 (b_x v_x + A cos a + B sin a)` with
/// `A = b_y v_y + b_z v_z` and `B = b_z v_y - b_y v_z`, and it first falls to `r^2` at
/// `a = phi + acos(C / rho)`, `rho cos(phi) = A`, `rho sin(phi) = B`,
/// `C = (r^2 - |b|^2 - |v|^2) / 2 - b_x v_x`, `r` the reach.
pub(crate) fn heel_rise_to_reach(
    leg_m: f64,
    margin: f64,
    ball_foot_local_m: DVec3,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
) -> Option<HeelRise> {
    let (phi, half_angle) =
        pivot_to_reach(leg_m, margin, ball_foot_local_m, hip, ankle_flat, foot_m)?;
    let angle_rad = phi + half_angle;
    if angle_rad > MAX_HEEL_RISE_RAD {
        return None;
    }
    Some(HeelRise { angle_rad })
}

/// The toe rise that lets a leg of `leg_m` from `hip`, short of it by the share `margin`, reach
/// a foot whose flat ankle would be at `ankle_flat`, with axes `foot_m` and its heel at `heel_foot_local_m`: the foot pivots
/// about its heel by the smallest toe-up that brings the ankle to the leg's reach (less the
/// margin), at most [`MAX_HEEL_RISE_RAD`]; the pitch, rad (< 0, toe up), or `None` when the
/// flat foot is within reach or no toe-up up to that brings it there. The same closed form as
/// [`heel_rise_to_reach`]'s about the heel, taking the root on the toe-up side.
pub(crate) fn toe_rise_to_reach(
    leg_m: f64,
    margin: f64,
    heel_foot_local_m: DVec3,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
) -> Option<f64> {
    let (phi, half_angle) =
        pivot_to_reach(leg_m, margin, heel_foot_local_m, hip, ankle_flat, foot_m)?;
    let angle_rad = phi - half_angle;
    if !(-MAX_HEEL_RISE_RAD..=0.0).contains(&angle_rad) {
        return None;
    }
    Some(angle_rad)
}

/// The heel rise, rad, about the ball at `ball_foot_local_m` of a foot with axes `foot_m` whose
/// flat ankle would be at `ankle_flat`, that brings the ankle to `reach_m` from `hip` (world,
/// m): [`heel_rise_to_reach`]'s closed form with no cap on the pitch (the caller bounds it);
/// `None` when the flat foot's ankle is within that reach or no pitch brings it there.
pub(crate) fn heel_rise_to_distance_rad(
    reach_m: f64,
    ball_foot_local_m: DVec3,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
) -> Option<f64> {
    let (phi, half_angle) =
        pivot_to_reach(reach_m, 0.0, ball_foot_local_m, hip, ankle_flat, foot_m)?;
    Some(phi + half_angle)
}

/// The closed form both rises share, for a foot pivoting about `pivot_foot_local_m` (its ball
/// or heel, m, the foot's frame): `(phi, acos(C / rho))` of [`heel_rise_to_reach`]'s comment,
/// the two pitches that bring the ankle to the leg's reach being `phi +- acos(C / rho)`; `None`
/// when the flat foot is within reach or no pitch does.
fn pivot_to_reach(
    leg_m: f64,
    margin: f64,
    pivot_foot_local_m: DVec3,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
) -> Option<(f64, f64)> {
    let reach = leg_m * (1.0 - margin);
    if (ankle_flat - hip).length_squared() <= reach * reach {
        return None;
    }
    let pivot = ankle_flat + *foot_m * pivot_foot_local_m;
    let b = foot_m.transpose() * (pivot - hip);
    let v = -pivot_foot_local_m;
    let a_cos = b.y * v.y + b.z * v.z;
    let b_sin = b.z * v.y - b.y * v.z;
    let rho = (a_cos * a_cos + b_sin * b_sin).sqrt();
    let c = 0.5 * (reach * reach - b.length_squared() - v.length_squared()) - b.x * v.x;
    if rho <= 1.0e-12 || c.abs() > rho {
        return None;
    }
    Some((libm::atan2(b_sin, a_cos), libm::acos(c / rho)))
}

/// The largest heel rise, rad (about 57 degrees; people push off at up to 40-50).
const MAX_HEEL_RISE_RAD: f64 = 1.0;

/// The share of the leg's length it stops short of when it reaches a raised heel's ankle, so the leg reaching its foot on the ball at push-off keeps a knee
/// bent by about 16 degrees (people's knee at the start of pre-swing: 10-20, rising to 35-40
/// at toe-off) and the raised heel keeps the ball on the ground rather than the IK's soft
/// straightening (over the last [`SOFT_REACH_SHARE`] of the reach, a fifth of this) drawing
/// the ankle in.
pub(crate) const HEEL_RISE_REACH_MARGIN: f64 = 0.01;

/// The share of the leg's length it stops short of when it reaches a raised toe's ankle (a
/// heel strike the leg reaches only on the heel), walking: where the IK's soft straightening
/// begins, so a leading leg at full length lands with the knee nearly straight (7 degrees;
/// people's 0-5 at initial contact) and the heel where the flat foot has it.
pub(crate) const TOE_RISE_REACH_MARGIN: f64 = SOFT_REACH_SHARE;
/// The same share running (blended by the walk-run weight): runners land with the knee bent
/// 15-20 degrees (Novacheck 1998), and the core's running stance leg shortens by 2-3% of its
/// length a frame from full length after the touchdown, which a knee landing straighter
/// follows with larger turns per frame.
pub(crate) const RUNNING_TOE_RISE_REACH_MARGIN: f64 = 0.01;
