//! The feet on the terrain around them, for a pose given the terrain ([`PoseHistory::on_terrain`],
//! and so `Recording::poses` and the exports): the frame knows the surface only at each foot's
//! contact point, so a foot posed flat on that point's normal reaches under the ground around
//! it where the ground bends (a slope's foot or a hill's hollow) or steps (a stair's riser),
//! and a swinging foot posed on the normal of the ground it left reaches into the slope it is
//! landing on. Given the terrain, the legs stage:
//!
//! - turns a swinging foot from the normal of the ground it left to the terrain's normal under
//!   it as it passes its hip (the swing yaw's span, `swing_yaw.rs`: from 0.3 of the leg behind
//!   the hip to 0.2 ahead), so it lands on the normal it then stands on;
//! - moves a foot whose toe tip would reach into the riser ahead of its tread back along its
//!   toe, so the tip keeps [`RISER_CLEARANCE_M`] off it (at most the ball's offset: the core's
//!   contact stays under the sole), a swinging foot against the tread under the core's point,
//!   its move changing no faster than the history allows (`pose_history.rs`), and one whose
//!   heel would reach into the riser behind its tread (going down stairs) forward along it
//!   the same way (at most the heel's offset);
//! - bends a stance foot's toes up about the ball until the toe tip is on the ground (a foot
//!   at the foot of a slope or in a hollow);
//! - raises a swinging foot whose heel, ball or toe tip would be under the ground onto it.
//!
//! A stance foot on a plank, and a swinging foot more than [`NEAR_TERRAIN_SHARE`] of the leg
//! above the terrain (over a bridge), are left as the frame has them; on flat terrain nothing
//! changes.
//!
//! [`PoseHistory::on_terrain`]: crate::PoseHistory::on_terrain

use footwork_core::{CharacterFrame, FootContact, SupportBody, Terrain};
use glam::{DMat3, DQuat, DVec3};

use crate::swing_yaw::{SWING_YAW_FROM_SHARE, SWING_YAW_TO_SHARE};

/// A swinging foot more than this share of the leg above the terrain under it is over
/// something the terrain does not hold (a bridge's plank over a ravine): the terrain is left
/// out.
pub(crate) const NEAR_TERRAIN_SHARE: f64 = 0.5;
/// A point of the terrain ahead of a foot's contact higher than the plane of the ground at the
/// contact by more than this is a riser, m.
pub(crate) const RISER_HEIGHT_M: f64 = 0.01;
/// The clearance a toe tip keeps from the riser ahead of its tread, m.
pub(crate) const RISER_CLEARANCE_M: f64 = 0.005;
/// Samples of the terrain along the foot that find a riser ahead (then halved
/// [`RISER_BISECTIONS`] times: within 0.1 mm on a 1 m leg's foot).
const RISER_SAMPLES: u32 = 16;
/// Halvings of the interval the riser is in.
const RISER_BISECTIONS: u32 = 8;
/// The largest bend of the toes up about the ball, rad (60 degrees; people's toes bend up by
/// 60-90).
pub(crate) const MAX_TOE_BEND_RAD: f64 = 1.05;
/// Halvings of the toe bend's bracket (60 degrees halved 16 times: within 0.001 degrees).
const TOE_BEND_BISECTIONS: u32 = 16;

/// How far the terrain is from the core's foot `s` of `frame`, for the pose: `None` where the
/// terrain does not matter (flat terrain, a stance foot on a plank, a swinging foot high over
/// the terrain), else the share (0-1) of the terrain's normal a swinging foot takes (1 for a
/// stance foot).
pub(super) fn terrain_share(terrain: &Terrain, frame: &CharacterFrame, s: usize) -> Option<f64> {
    if terrain.flat_height().is_some() {
        return None;
    }
    let foot = &frame.feet[s];
    if foot.contact == FootContact::Stance {
        return (foot.support == SupportBody::Ground).then_some(1.0);
    }
    let leg_m = frame.leg_rest_length_m.max(1.0e-6);
    let (ground_y, _) = terrain.sample(foot.pos_world.x, foot.pos_world.z);
    if foot.pos_world.y - ground_y > NEAR_TERRAIN_SHARE * leg_m {
        return None;
    }
    let (sin_yaw, cos_yaw) = libm::sincos(frame.heading_rad);
    let ahead = foot.pos_world - foot.hip_pos_world;
    let share = (ahead.x * sin_yaw + ahead.z * cos_yaw) / leg_m;
    let t = ((share - SWING_YAW_FROM_SHARE) / (SWING_YAW_TO_SHARE - SWING_YAW_FROM_SHARE))
        .clamp(0.0, 1.0);
    t.is_finite().then_some(t * t * (3.0 - 2.0 * t))
}

/// The normal foot `s` of `frame` is posed on, with `share` of the terrain's under it
/// ([`terrain_share`]): the frame's for a stance foot, blended toward the terrain's under the
/// core's point for a swinging one.
pub(super) fn foot_normal(
    terrain: &Terrain,
    frame: &CharacterFrame,
    s: usize,
    share: f64,
) -> DVec3 {
    let foot = &frame.feet[s];
    if foot.contact == FootContact::Stance {
        return foot.surface_normal;
    }
    let (_, n) = terrain.sample(foot.pos_world.x, foot.pos_world.z);
    (foot.surface_normal * (1.0 - share) + n * share).normalize_or(foot.surface_normal)
}

/// How far a foot whose sole point under the ankle is at `contact` (world, m; its `y` the
/// tread's height) is moved back along its toe `toe` (unit, world) so that its toe tip,
/// `tip_ahead_m` ahead of that point, keeps [`RISER_CLEARANCE_M`] off the riser ahead of the
/// tread, m: 0 with no riser within reach, at most `most_m`.
pub(super) fn riser_shift_m(
    terrain: &Terrain,
    contact: DVec3,
    toe: DVec3,
    tip_ahead_m: f64,
    most_m: f64,
) -> f64 {
    let reach = tip_ahead_m + RISER_CLEARANCE_M;
    riser_distance_m(terrain, contact, toe, reach).map_or(0.0, |d| (reach - d).clamp(0.0, most_m))
}

/// How far a foot whose sole point under the ankle is at `contact` (as for [`riser_shift_m`])
/// is moved forward along its toe `toe` so that its heel, `heel_behind_m` behind that point,
/// keeps [`RISER_CLEARANCE_M`] off the riser behind its tread (a foot set down near the back
/// of a tread going down stairs, its heel otherwise inside the step it came from), m: 0 with
/// no riser within reach, at most `most_m`.
pub(super) fn riser_behind_shift_m(
    terrain: &Terrain,
    contact: DVec3,
    toe: DVec3,
    heel_behind_m: f64,
    most_m: f64,
) -> f64 {
    let reach = heel_behind_m + RISER_CLEARANCE_M;
    riser_distance_m(terrain, contact, -toe, reach).map_or(0.0, |d| (reach - d).clamp(0.0, most_m))
}

/// The horizontal distance from `contact` (world, m; its `y` the tread's height) along `dir`
/// (world, its horizontal part) to the first riser within `reach_m`: ground higher than the
/// plane of the tread at the contact by more than [`RISER_HEIGHT_M`] (a slope is no riser),
/// m; `None` when there is none.
fn riser_distance_m(terrain: &Terrain, contact: DVec3, dir: DVec3, reach_m: f64) -> Option<f64> {
    // (Along the horizontal: the tread's length, whatever the foot's pitch.)
    let dir = DVec3::new(dir.x, 0.0, dir.z).try_normalize()?;
    let (_, n) = terrain.sample(contact.x, contact.z);
    let rise_per_m = -(n.x * dir.x + n.z * dir.z) / n.y.max(1.0e-6);
    let is_riser = |d: f64| {
        let p = contact + dir * d;
        terrain.sample(p.x, p.z).0 > contact.y + rise_per_m * d + RISER_HEIGHT_M
    };
    let step = reach_m / f64::from(RISER_SAMPLES);
    let k = (1..=RISER_SAMPLES).find(|&k| is_riser(step * f64::from(k)))?;
    let (lo, _) = bisect(
        (step * f64::from(k - 1), step * f64::from(k)),
        RISER_BISECTIONS,
        is_riser,
    );
    Some(lo)
}

/// Halves the bracket `(lo, hi)` `steps` times, keeping in it the point where `past` turns
/// true (`past(lo)` false, `past(hi)` true); the bracket at the end.
fn bisect((mut lo, mut hi): (f64, f64), steps: u32, past: impl Fn(f64) -> bool) -> (f64, f64) {
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if past(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (lo, hi)
}

/// How far under the terrain `p` is, m (negative above it).
fn depth_m(terrain: &Terrain, p: DVec3) -> f64 {
    terrain.sample(p.x, p.z).0 - p.y
}

/// The toes' world rotation `toe` bent up about the ball at `ball` (world, m) by the least
/// angle (at most [`MAX_TOE_BEND_RAD`]) that brings the toe tip (`tip_m`, the toes' frame) onto
/// the terrain; `None` when the tip is not under it.
pub(super) fn toes_onto_terrain(
    terrain: &Terrain,
    ball: DVec3,
    toe: DQuat,
    tip_m: DVec3,
) -> Option<DQuat> {
    let bent = |angle: f64| {
        let (sin, cos) = libm::sincos(-0.5 * angle);
        (toe * DQuat::from_xyzw(sin, 0.0, 0.0, cos)).normalize()
    };
    let under = |angle: f64| depth_m(terrain, ball + bent(angle) * tip_m) > 0.0;
    if !under(0.0) {
        return None;
    }
    if under(MAX_TOE_BEND_RAD) {
        return Some(bent(MAX_TOE_BEND_RAD));
    }
    let (_, hi) = bisect((0.0, MAX_TOE_BEND_RAD), TOE_BEND_BISECTIONS, |a| !under(a));
    Some(bent(hi))
}

/// How far a foot with its ankle at `ankle` and axes `foot_m` must rise for its heel, ball and
/// toe tip (`heel_m`, `ball_m` in the foot's frame, `tip_m` in the toes' of world rotation
/// `toe`) to be on or over the terrain, m (0 when they are).
pub(super) fn rise_onto_terrain_m(
    terrain: &Terrain,
    ankle: DVec3,
    foot_m: &DMat3,
    toe: DQuat,
    [heel_m, ball_m, tip_m]: [DVec3; 3],
) -> f64 {
    let ball = ankle + *foot_m * ball_m;
    [ankle + *foot_m * heel_m, ball, ball + toe * tip_m]
        .into_iter()
        .map(|p| depth_m(terrain, p))
        .fold(0.0, f64::max)
}

/// The pitch (rad, > 0 heel up about the ball, < 0 toe up about the heel) that brings a stance
/// foot's ball and heel (`ball_m`, `heel_m`, the foot's frame) onto or over the terrain, the
/// foot with its ankle at `ankle` and axes `foot_m` (the ground bending up under the ball, at
/// the foot of a slope or in a hollow, or under the heel), at most [`MAX_FIT_PITCH_RAD`]; with
/// the ankle it puts the foot at. `None` when both are on or over it.
pub(super) fn fit_to_terrain(
    terrain: &Terrain,
    ankle: DVec3,
    foot_m: &DMat3,
    heel_m: DVec3,
    ball_m: DVec3,
) -> Option<(f64, DVec3)> {
    let heel_depth = depth_m(terrain, ankle + *foot_m * heel_m);
    let ball_depth = depth_m(terrain, ankle + *foot_m * ball_m);
    if heel_depth.max(ball_depth) <= 0.0 {
        return None;
    }
    // Toe up about the heel for a ball under the ground, heel up about the ball for a heel.
    let (pivot_m, other_m, sign) = if ball_depth >= heel_depth {
        (heel_m, ball_m, -1.0)
    } else {
        (ball_m, heel_m, 1.0)
    };
    let pivot = ankle + *foot_m * pivot_m;
    let pitched = |angle: f64| {
        let (sin, cos) = libm::sincos(sign * angle);
        let turn = |v: DVec3| DVec3::new(v.x, v.y * cos - v.z * sin, v.y * sin + v.z * cos);
        let ankle = pivot + *foot_m * turn(-pivot_m);
        (ankle, ankle + *foot_m * turn(other_m))
    };
    let under = |angle: f64| depth_m(terrain, pitched(angle).1) > 0.0;
    let hi = if under(MAX_FIT_PITCH_RAD) {
        MAX_FIT_PITCH_RAD
    } else {
        bisect((0.0, MAX_FIT_PITCH_RAD), TOE_BEND_BISECTIONS, |a| !under(a)).1
    };
    Some((sign * hi, pitched(hi).0))
}

/// The largest pitch [`fit_to_terrain`] gives a stance foot, rad (20 degrees).
pub(crate) const MAX_FIT_PITCH_RAD: f64 = 0.35;

#[cfg(test)]
mod tests {
    use super::*;
    use footwork_core::TerrainPiece;
    use glam::DVec2;

    /// Flat ground at 0 with a step up to 0.15 m behind z = 0 (the step a foot going down
    /// stairs came from).
    fn step_behind() -> Terrain {
        Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: 0.0 },
                TerrainPiece::Block {
                    min_xz: DVec2::new(-5.0, -5.0),
                    max_xz: DVec2::new(5.0, 0.0),
                    top_m: 0.15,
                },
            ],
        }
    }

    /// The bisection's resolution on a reach of about 0.1 m: 16 samples halved 8 times, m.
    const RESOLUTION_M: f64 = 0.11 / 16.0 / 256.0;

    #[test]
    fn a_heel_into_the_step_behind_is_moved_forward_to_keep_its_clearance() {
        let terrain = step_behind();
        let heel_behind_m = 0.1;
        // 3 cm past the riser: the heel reaches 7 cm into the step, so the foot moves forward
        // by that and the clearance.
        let contact = DVec3::new(0.0, 0.0, 0.03);
        let shift = riser_behind_shift_m(&terrain, contact, DVec3::Z, heel_behind_m, 1.0);
        let expected = heel_behind_m + RISER_CLEARANCE_M - 0.03;
        assert!(
            (shift - expected).abs() < RESOLUTION_M,
            "{shift} vs {expected}"
        );
        // At most `most_m`.
        let capped = riser_behind_shift_m(&terrain, contact, DVec3::Z, heel_behind_m, 0.02);
        assert_eq!(capped, 0.02);
        // Far enough past it, or facing it (the riser then ahead), no move.
        let clear = DVec3::new(0.0, 0.0, 0.2);
        assert_eq!(
            riser_behind_shift_m(&terrain, clear, DVec3::Z, heel_behind_m, 1.0),
            0.0
        );
        assert_eq!(
            riser_behind_shift_m(&terrain, contact, -DVec3::Z, heel_behind_m, 1.0),
            0.0
        );
        // The riser ahead of a foot facing it is found by the toe's rule at the same place.
        let tip_ahead_m = 0.1;
        let back = riser_shift_m(&terrain, contact, -DVec3::Z, tip_ahead_m, 1.0);
        let expected = tip_ahead_m + RISER_CLEARANCE_M - 0.03;
        assert!(
            (back - expected).abs() < RESOLUTION_M,
            "{back} vs {expected}"
        );
    }
}
