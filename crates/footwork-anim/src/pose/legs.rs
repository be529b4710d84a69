//! The legs of a pose: each foot placed from the core's contact point (its sole along the
//! surface normal, its toe along the foot's yaw), rolled (`foot_roll.rs`), and each leg
//! solved by analytic two-bone IK from its hip joint to the ankle, the knee toward the toe;
//! the thigh's and shin's rotations built from the solution.

use std::f64::consts::PI;

use footwork_core::{CharacterFrame, FootContact, Terrain};
use glam::{DMat3, DQuat, DVec3};

use super::plan::{LegPlan, PosePlan};
use super::quat::{bone_rotation, mul_x, mul_z, quat_from_axes};
use super::terrain_feet::{
    fit_to_terrain, foot_normal, rise_onto_terrain_m, riser_behind_shift_m, riser_shift_m,
    terrain_share, toes_onto_terrain,
};
use super::{Carried, LegIkReport, PoseError};
use crate::foot_roll::{foot_roll, rolled_ankle, swing_fold, MAX_HEEL_UP_RAD};
use crate::heel_rise::heel_rise_to_distance_rad;
use crate::ik::{
    perpendicular_toward_unit, soften_reach, solve_two_bone, IkError, TwoBoneSolution,
};
use crate::swing_yaw::foot_yaw_rad;

/// The legs as posed, per side (0 = left, 1 = right).
pub(super) struct Legs {
    /// Where the pose puts each foot's contact point (the core's, with what the history
    /// carries and the swing's limits), world, m.
    pub(super) foot_pos: [DVec3; 2],
    /// The hip joints, knees and ankles, world, m.
    pub(super) hip: [DVec3; 2],
    pub(super) knee: [DVec3; 2],
    pub(super) ankle: [DVec3; 2],
    /// Per side: [thigh world, shin world, shin local].
    pub(super) bones: [[DQuat; 3]; 2],
    /// The feet's world rotations, and as matrices (their axes).
    pub(super) foot: [DQuat; 2],
    pub(super) foot_m: [DMat3; 2],
    /// The toes' world rotations (the foot's before a heel rise: the toes stay on the ground)
    /// and their local rotations under the foot (the heel rise undone).
    pub(super) toe: [DQuat; 2],
    pub(super) toe_local: [DQuat; 2],
    /// Each foot's pitch from its roll (`foot_roll.rs`, with the history's bounds), rad (> 0
    /// heel up): before a terrain's fit.
    pub(super) roll_pitch_rad: [f64; 2],
}

/// The feet before their roll: placed flat on the core's contact points.
struct FlatFeet {
    /// The share of the terrain around each foot it takes (`terrain_feet.rs`), `None` where
    /// the terrain is not taken.
    terrain_share: [Option<f64>; 2],
    /// How far each foot is moved back along its toe from the core's contact, m.
    toe_shift_m: [f64; 2],
    /// Each foot is in stance.
    in_stance: [bool; 2],
    /// How far each foot is raised with the pelvis (a swinging one over a running stance), m.
    swing_raise_m: [f64; 2],
    foot_pos: [DVec3; 2],
    foot: [DQuat; 2],
    foot_m: [DMat3; 2],
    ankle_target: [DVec3; 2],
    hip: [DVec3; 2],
}

/// The feet's rolls: the rotations and ankle targets of the rolled feet.
struct RolledFeet {
    toe: [DQuat; 2],
    toe_local: [DQuat; 2],
    heel_rise: [f64; 2],
}

/// Poses both legs of `frame` for a pelvis at `com` with axes `body_m`, a gait `running` of
/// the way from walking to running and `moving` from standing to moving, with what `carried`
/// brings from the frames before, on `terrain` if given (`terrain_feet.rs`), each swinging
/// foot raised by `swing_raise_m` (with the pelvis over a running stance, `stance_raise.rs`),
/// each foot's heel kept raised by at least `heel_kept_rad` where given (rad, see
/// [`heels_kept_rad`]), a knee over a raised heel straightening no faster than the history
/// allows where `knee_bounded` (not with the pelvis raised for a knee's fold, which straightens
/// the stance knee with the heel kept); writes each leg's IK report into `reports`.
#[allow(clippy::too_many_arguments)]
pub(super) fn pose_legs(
    plan: &PosePlan,
    frame: &CharacterFrame,
    carried: &Carried,
    terrain: Option<&Terrain>,
    com: DVec3,
    body_m: &DMat3,
    running: f64,
    moving: f64,
    swing_raise_m: f64,
    heel_kept_rad: [Option<f64>; 2],
    knee_bounded: bool,
    reports: &mut [LegIkReport; 2],
) -> Result<Legs, PoseError> {
    let mut feet = place_feet(plan, frame, carried, terrain, com, body_m, swing_raise_m)?;
    let rolled = roll_feet(
        plan,
        frame,
        carried,
        running,
        moving,
        heel_kept_rad,
        knee_bounded,
        &mut feet,
    );
    Ok(solve_legs(plan, carried, terrain, feet, rolled, reports))
}

/// Foot orientations (two feet with the same yaw share its sine and cosine) and ankle
/// targets: the sole point under the ankle sits on the core's contact point. (A swinging
/// foot turns toward the heading over the swing, `swing_yaw.rs`, and is raised by
/// `swing_raise_m`.) The hip joints (children of the pelvis), whose IK inputs must be finite
/// (they are unless the coordinates overflow), checked in joint order like the job's
/// validation.
fn place_feet(
    plan: &PosePlan,
    frame: &CharacterFrame,
    carried: &Carried,
    terrain: Option<&Terrain>,
    com: DVec3,
    body_m: &DMat3,
    swing_raise_m: f64,
) -> Result<FlatFeet, PoseError> {
    // The feet's contact points, with the offsets carried (none in stance) and a swinging
    // foot's raise.
    let in_stance = [0, 1].map(|s| frame.feet[s].contact == FootContact::Stance);
    let swing_raise = [0, 1].map(|s| if in_stance[s] { 0.0 } else { swing_raise_m });
    let foot_pos = [
        frame.feet[0].pos_world + carried.foot_offset_m[0] + DVec3::Y * swing_raise[0],
        frame.feet[1].pos_world + carried.foot_offset_m[1] + DVec3::Y * swing_raise[1],
    ];
    let yaw = [foot_yaw_rad(frame, 0), foot_yaw_rad(frame, 1)];
    let sc0 = libm::sincos(yaw[0]);
    let sc1 = if yaw[1] == yaw[0] {
        sc0
    } else {
        libm::sincos(yaw[1])
    };
    let mut foot = [DQuat::IDENTITY; 2];
    let mut foot_m = [DMat3::IDENTITY; 2];
    // (On a terrain, a swinging foot turns toward the normal it lands on.)
    let terrain_share = [0, 1].map(|s| terrain.and_then(|t| terrain_share(t, frame, s)));
    let normal = |s: usize| match (terrain, terrain_share[s]) {
        (Some(t), Some(share)) => foot_normal(t, frame, s, share),
        _ => frame.feet[s].surface_normal,
    };
    (foot[0], foot_m[0]) = foot_frame(normal(0), sc0.0, sc0.1);
    (foot[1], foot_m[1]) = foot_frame(normal(1), sc1.0, sc1.1);
    let mut ankle_target = [
        foot_pos[0] - foot_m[0].y_axis * plan.legs[0].sole_y_m,
        foot_pos[1] - foot_m[1].y_axis * plan.legs[1].sole_y_m,
    ];
    // A foot whose toe tip would reach into the riser ahead of its tread is moved back along
    // its toe, one whose heel would reach into the riser behind it forward (a swinging one
    // against the tread under the core's point).
    let mut toe_shift_m = [0.0; 2];
    for s in 0..2 {
        let (Some(t), Some(_)) = (terrain, terrain_share[s]) else {
            continue;
        };
        let core = frame.feet[s].pos_world;
        let tread = if frame.feet[s].contact == FootContact::Stance {
            core
        } else {
            DVec3::new(core.x, t.sample(core.x, core.z).0, core.z)
        };
        let leg = &plan.legs[s];
        let ball_m = leg.roll.ball_foot_local_m.z;
        let toe = foot_m[s].z_axis;
        let heel_behind_m = (-leg.roll.heel_foot_local_m.z).max(0.0);
        let shift = riser_shift_m(t, tread, toe, ball_m + leg.toe_tip_m.z, ball_m)
            - riser_behind_shift_m(t, tread, toe, heel_behind_m, heel_behind_m);
        // (A swinging foot's moves no faster than the history allows: it touches nothing.)
        toe_shift_m[s] = match carried.swing_toe_shift_bounds_m[s] {
            Some((lo, hi)) => shift.clamp(lo, hi),
            None => shift,
        };
        ankle_target[s] -= foot_m[s].z_axis * toe_shift_m[s];
    }

    // Hip joints (children of the pelvis); their IK inputs must be finite (they are unless
    // the coordinates overflow), checked in joint order like the job's validation.
    let hip = [
        com + *body_m * plan.legs[0].hip_offset_m,
        com + *body_m * plan.legs[1].hip_offset_m,
    ];
    // (One sum is checked first: finite unless one of them is not, or the sum overflows.)
    let sum = hip[0] + hip[1] + ankle_target[0] + ankle_target[1];
    if !sum.is_finite() {
        for s in [plan.first_leg, 1 - plan.first_leg] {
            if !hip[s].is_finite() {
                return Err(IkError::NonFinite("start_pos_world_m").into());
            }
            if !ankle_target[s].is_finite() {
                return Err(IkError::NonFinite("target_pos_world_m").into());
            }
        }
    }
    Ok(FlatFeet {
        terrain_share,
        toe_shift_m,
        in_stance,
        swing_raise_m: swing_raise,
        foot_pos,
        foot,
        foot_m,
        ankle_target,
        hip,
    })
}

/// The foot's roll: toe up on the heel well ahead of the hip, flat, heel up on the ball
/// behind it (the toes stay level under a raised heel, turn with a raised toe); a swinging
/// foot turns no faster than the history allows, one whose lift-off is being eased out
/// keeps its ball and heel above the ground it left, and a heel is raised by at least
/// `heel_kept_rad` where given; where `knee_bounded`, a knee over a heel raised last frame
/// straightens no faster than the history allows.
#[allow(clippy::too_many_arguments)]
fn roll_feet(
    plan: &PosePlan,
    frame: &CharacterFrame,
    carried: &Carried,
    running: f64,
    moving: f64,
    heel_kept_rad: [Option<f64>; 2],
    knee_bounded: bool,
    feet: &mut FlatFeet,
) -> RolledFeet {
    let FlatFeet {
        swing_raise_m,
        foot_pos,
        foot,
        foot_m,
        ankle_target,
        hip,
        ..
    } = feet;
    let mut toe = *foot;
    let mut toe_local = [DQuat::IDENTITY; 2];
    let mut heel_rise = [0.0; 2];
    for s in 0..2 {
        let fold = swing_fold(
            frame.feet[s].contact == FootContact::Stance,
            // (The leg to the offset foot: at lift-off the stance leg's length; the raise with
            // the pelvis is the hip's too.)
            if carried.foot_offset_m[s] == DVec3::ZERO {
                frame.feet[s].leg_length_m
            } else {
                (foot_pos[s] - DVec3::Y * swing_raise_m[s] - frame.feet[s].hip_pos_world).length()
            },
            frame.leg_rest_length_m,
        );
        let leg = &plan.legs[s].roll;
        let mut roll = foot_roll(
            leg,
            hip[s],
            ankle_target[s],
            &foot_m[s],
            running,
            moving,
            fold,
        );
        // A swinging foot turns no faster than the history allows (it touches nothing).
        if let Some((lo, hi)) = carried.swing_pitch_bounds_rad[s] {
            let pitch = roll.pitch_rad.clamp(lo, hi);
            if pitch != roll.pitch_rad {
                roll.pitch_rad = pitch;
                roll.ankle_world_m =
                    rolled_ankle(leg, ankle_target[s], &foot_m[s], pitch, running, fold);
            }
        }
        // A stance foot's toe comes down about its heel no faster than the history allows
        // (raised further, the ankle nearer the hip: the leg still reaches it).
        if let Some(most) = carried.stance_toe_down_most_rad[s] {
            if roll.pitch_rad > most {
                roll.pitch_rad = most;
                roll.ankle_world_m =
                    rolled_ankle(leg, ankle_target[s], &foot_m[s], most, running, fold);
            }
        }
        // A knee over a raised heel straightens no faster than the history allows: the heel is
        // raised further about the ball, the ankle brought to the bounded knee's reach.
        if let Some(most) = carried.stance_knee_most_interior_rad[s].filter(|_| knee_bounded) {
            let (u, l) = (plan.legs[s].thigh_m, plan.legs[s].shin_m);
            let reach = (u * u + l * l - 2.0 * u * l * libm::cos(most.min(PI))).sqrt();
            let rise = heel_rise_to_distance_rad(
                reach,
                leg.ball_foot_local_m,
                hip[s],
                ankle_target[s],
                &foot_m[s],
            );
            if let Some(rise) = rise {
                let pitch = rise.min(MAX_HEEL_UP_RAD);
                if pitch > roll.pitch_rad {
                    roll.pitch_rad = pitch;
                    roll.ankle_world_m =
                        rolled_ankle(leg, ankle_target[s], &foot_m[s], pitch, running, fold);
                }
            }
        }
        // A heel kept up (raised further about the ball, the ankle nearer the hip: the leg
        // still reaches it).
        if let Some(kept) = heel_kept_rad[s] {
            if roll.pitch_rad < kept {
                roll.pitch_rad = kept;
                roll.ankle_world_m =
                    rolled_ankle(leg, ankle_target[s], &foot_m[s], kept, running, fold);
            }
        }
        if roll.pitch_rad != 0.0 {
            let (sin, cos) = libm::sincos(0.5 * roll.pitch_rad);
            let pitch = DQuat::from_xyzw(sin, 0.0, 0.0, cos);
            foot[s] = (foot[s] * pitch).normalize();
            foot_m[s] = DMat3::from_quat(foot[s]);
            if roll.pitch_rad > 0.0 {
                toe_local[s] = pitch.conjugate();
            } else {
                toe[s] = foot[s];
            }
            ankle_target[s] = roll.ankle_world_m;
            heel_rise[s] = roll.pitch_rad;
        }
        // A foot whose lift-off is being eased out keeps its ball and heel above the ground
        // it left (the ease holds the foot down while the core's swing rises).
        if let Some(floor_y) = carried.swing_floor_y_m[s] {
            let roll = &plan.legs[s].roll;
            let lowest = (foot_m[s] * roll.ball_foot_local_m)
                .y
                .min((foot_m[s] * roll.heel_foot_local_m).y)
                + ankle_target[s].y;
            if lowest < floor_y {
                ankle_target[s].y += floor_y - lowest;
                foot_pos[s].y += floor_y - lowest;
            }
        }
    }
    RolledFeet {
        toe,
        toe_local,
        heel_rise,
    }
}

/// Leg IK from each hip joint to its ankle target, knee toward the toes; the knee and ankle
/// positions and the thigh and shin rotations follow from the solution. A swinging leg
/// straightens and folds no faster than the history allows.
fn solve_legs(
    plan: &PosePlan,
    carried: &Carried,
    terrain: Option<&Terrain>,
    feet: FlatFeet,
    rolled: RolledFeet,
    reports: &mut [LegIkReport; 2],
) -> Legs {
    let FlatFeet {
        terrain_share,
        toe_shift_m,
        in_stance,
        mut foot_pos,
        swing_raise_m: _,
        mut foot,
        mut foot_m,
        mut ankle_target,
        hip,
    } = feet;
    let RolledFeet {
        toe: mut toe_rot,
        mut toe_local,
        mut heel_rise,
    } = rolled;
    let roll_pitch_rad = heel_rise;
    let mut knee = [DVec3::ZERO; 2];
    let mut ankle = [DVec3::ZERO; 2];
    let mut bones = [[DQuat::IDENTITY; 3]; 2];
    for s in 0..2 {
        let leg = &plan.legs[s];
        let toe = foot_m[s].z_axis;
        // The target drawn in softly near the full reach; the toe direction (the pole) is a
        // unit vector.
        let (mut target, clamped) = soften_reach(hip[s], ankle_target[s], &leg.limb);
        // A swinging leg straightens no faster than the history allows: the foot is drawn in
        // toward the hip, and its contact point with it (it touches nothing).
        if let Some(most) = carried.swing_knee_most_interior_rad[s] {
            let (u, l) = (leg.thigh_m, leg.shin_m);
            let reach = (u * u + l * l - 2.0 * u * l * libm::cos(most.min(PI))).sqrt();
            let to_target = target - hip[s];
            let d = to_target.length();
            if d > reach {
                target = hip[s] + to_target * (reach / d);
                foot_pos[s] += target - ankle_target[s];
                ankle_target[s] = target;
            }
        }
        // and folds no faster: the foot is pushed out from the hip.
        if let Some(least) = carried.swing_knee_least_interior_rad[s] {
            let (u, l) = (leg.thigh_m, leg.shin_m);
            let reach = (u * u + l * l - 2.0 * u * l * libm::cos(least.max(0.0))).sqrt();
            let to_target = target - hip[s];
            let d = to_target.length();
            if d < reach && d > 1.0e-9 {
                let mut pushed = hip[s] + to_target * (reach / d);
                if let Some(ground_y) = carried.swing_ground_y_m[s] {
                    // (At most half the way down to the ground the foot left.)
                    let lowest = target.y - 0.5 * (foot_pos[s].y - ground_y).max(0.0);
                    if pushed.y < lowest && target.y > pushed.y {
                        pushed = target
                            + (pushed - target) * ((target.y - lowest) / (target.y - pushed.y));
                    }
                }
                target = pushed;
                foot_pos[s] += target - ankle_target[s];
                ankle_target[s] = target;
            }
        }
        // On a terrain: a stance foot's toes bent up onto the ground, a swinging foot raised
        // onto it.
        if let (Some(t), Some(_)) = (terrain, terrain_share[s]) {
            let (heel_m, ball_m) = (leg.roll.heel_foot_local_m, leg.roll.ball_foot_local_m);
            // (A stance foot's heel and ball onto the ground first: the foot pitched.)
            if in_stance[s] {
                if let Some((pitch, ankle)) = fit_to_terrain(t, target, &foot_m[s], heel_m, ball_m)
                {
                    let (sin, cos) = libm::sincos(0.5 * pitch);
                    let turn = DQuat::from_xyzw(sin, 0.0, 0.0, cos);
                    foot[s] = (foot[s] * turn).normalize();
                    foot_m[s] = DMat3::from_quat(foot[s]);
                    if pitch < 0.0 {
                        toe_rot[s] = (toe_rot[s] * turn).normalize();
                    } else {
                        toe_local[s] = (toe_local[s] * turn.conjugate()).normalize();
                    }
                    ankle_target[s] += ankle - target;
                    target = ankle;
                    heel_rise[s] += pitch;
                }
            }
            let ball = target + foot_m[s] * ball_m;
            if in_stance[s] {
                if let Some(bent) = toes_onto_terrain(t, ball, toe_rot[s], leg.toe_tip_m) {
                    toe_rot[s] = bent;
                    toe_local[s] = (foot[s].conjugate() * bent).normalize();
                }
            }
            if !in_stance[s] {
                let points = [
                    leg.roll.heel_foot_local_m,
                    leg.roll.ball_foot_local_m,
                    leg.toe_tip_m,
                ];
                let rise = rise_onto_terrain_m(t, target, &foot_m[s], toe_rot[s], points);
                target.y += rise;
                ankle_target[s].y += rise;
                foot_pos[s].y += rise;
            }
        }
        let ik = solve_two_bone(hip[s], target, toe, true, &leg.limb);
        knee[s] = ik.mid_pos_world_m(hip[s]);
        ankle[s] = ik.end_pos_world_m(hip[s]);
        reports[s] = LegIkReport {
            ankle_target_world_m: ankle_target[s],
            reach_error_m: (ankle[s] - ankle_target[s]).length(),
            knee_interior_angle_rad: libm::acos(ik.cos_mid),
            clamped,
            heel_rise_rad: heel_rise[s],
            toe_shift_m: toe_shift_m[s],
            contact_world_m: foot_pos[s],
        };
        bones[s] = leg_rotations(leg, &ik, hip[s], knee[s]);
    }
    Legs {
        foot_pos,
        hip,
        knee,
        ankle,
        bones,
        foot,
        foot_m,
        toe: toe_rot,
        toe_local,
        roll_pitch_rad,
    }
}

/// Rotations of a solved leg: [thigh world, shin world, shin local]. In the plane of the
/// hip-to-ankle `axis` and the bend direction the thigh is turned by `alpha` from the axis
/// toward the bend and the shin by `-beta`, with `cos alpha = a / u` and `cos beta = (d - a)
/// / l`: each bone's world rotation is the plane's frame, a turn about the plane normal by
/// that angle (its half angle from the sine and cosine by `tan(x / 2) = sin x / (1 + cos x)`,
/// no trigonometric call), and the bone's inverse rest frame. With equal rest frames the
/// knee's local rotation is a turn by `-(alpha + beta)` about the rest plane normal (half
/// angles added by the angle-sum formulas). This equals [`bone_rotation`] whenever the knee
/// lies ahead of the hip and the ankle ahead of the knee along the axis (checked, with a
/// margin); other legs (folded almost flat) take [`bone_rotation`].
fn leg_rotations(leg: &LegPlan, ik: &TwoBoneSolution, hip: DVec3, knee: DVec3) -> [DQuat; 3] {
    let (u, l) = (leg.thigh_m, leg.shin_m);
    let (a, h) = (ik.along_m, ik.off_axis_m);
    let b = ik.reach_m - a;
    if a > 1.0e-4 * u && b > 1.0e-4 * l {
        // The plane's frame: axis, bend direction, and their normal.
        let (axis, bend) = (ik.axis_world, ik.bend_dir_world);
        let plane = quat_from_axes(axis, bend, axis.cross(bend));
        // Half angles of alpha and beta: (sin, cos) proportional to (h, u + a), (h, l + b).
        let ka = 1.0 / (h * h + (u + a) * (u + a)).sqrt();
        let (sa, ca) = (h * ka, (u + a) * ka);
        let kb = 1.0 / (h * h + (l + b) * (l + b)).sqrt();
        let (sb, cb) = (h * kb, (l + b) * kb);
        let thigh = mul_z(plane, sa, ca) * leg.thigh_rest_inv;
        if leg.same_rest {
            // sin and cos of (alpha + beta) / 2.
            let (sg, cg) = (sa * cb + ca * sb, ca * cb - sa * sb);
            let k = leg.knee_axis * -sg;
            let knee_local = DQuat::from_xyzw(k.x, k.y, k.z, cg);
            let shin = match leg.knee_axis_x {
                // The product with a rotation about x only.
                Some(sign) => mul_x(thigh, -sg * sign, cg),
                None => thigh * knee_local,
            };
            [thigh, shin, knee_local]
        } else {
            let shin = mul_z(plane, -sb, cb) * leg.shin_rest_inv;
            [thigh, shin, thigh.conjugate() * shin]
        }
    } else {
        let ankle = ik.end_pos_world_m(hip);
        let thigh = bone_rotation(leg.thigh_rest_m, knee - hip, ik.bend_dir_world);
        let shin = bone_rotation(leg.shin_rest_m, ankle - knee, ik.bend_dir_world);
        [thigh, shin, thigh.conjugate() * shin]
    }
}

/// Foot orientation: sole normal `up`, toe toward heading (`sin_yaw`, `cos_yaw`) (0 = +Z)
/// made tangent. Returns the rotation and its axes as a matrix (side, unit normal, unit
/// toe).
#[inline(always)]
fn foot_frame(up: DVec3, sin_yaw: f64, cos_yaw: f64) -> (DQuat, DMat3) {
    let n = up.normalize_or(DVec3::Y);
    // (The heading direction is a unit vector.)
    let toe = perpendicular_toward_unit(n, DVec3::new(sin_yaw, 0.0, cos_yaw));
    let axes = DMat3::from_cols(n.cross(toe), n, toe);
    (DQuat::from_mat3(&axes), axes)
}

/// How far the pelvis must rise for each leg's knee to keep within the smallest interior angle
/// the history allows (`Carried::knee_least_interior_rad`), the ankles where `legs` put them,
/// m (0 when every knee does): the hip joint raised until it is the bounded knee's reach from
/// the ankle.
pub(super) fn pelvis_raise_m(
    plan: &PosePlan,
    carried: &Carried,
    legs: &Legs,
    reports: &[LegIkReport; 2],
) -> f64 {
    let mut raise: f64 = 0.0;
    for (s, report) in reports.iter().enumerate() {
        let Some(least) = carried.knee_least_interior_rad[s] else {
            continue;
        };
        if report.knee_interior_angle_rad >= least || report.clamped {
            continue;
        }
        let leg = &plan.legs[s];
        let (u, l) = (leg.thigh_m, leg.shin_m);
        // (The soft straightening draws a target in near full reach: aim short of it.)
        let reach = (u * u + l * l - 2.0 * u * l * libm::cos(least.clamp(0.0, PI))).sqrt();
        let reach = reach.min((u + l) * (1.0 - crate::ik::SOFT_REACH_SHARE));
        let d = legs.hip[s] - legs.ankle[s];
        let across = d.x * d.x + d.z * d.z;
        if reach * reach > across {
            raise = raise.max((reach * reach - across).sqrt() - d.y);
        }
    }
    raise.clamp(
        0.0,
        MAX_PELVIS_RAISE_SHARE * (plan.legs[0].roll.hip_to_sole_m),
    )
}

/// The heel rise each stance foot of `frame` posed as `legs` keeps when the pelvis is raised
/// for a knee's fold ([`pelvis_raise_m`]), rad: its roll's, where its heel is up. The roll
/// follows the ankle's dorsiflexion with a gain over one (`foot_roll.rs`), and the raised hip
/// straightens the flat foot's leg: the trailing foot of a brisk walk, its heel up, would
/// drop its heel by 6 degrees in the frame the pelvis rises 1.4 cm for the other knee's fold
/// (the 0.8 m leg at 1.6 m/s, 11 frames before the lift-off), and raise it again as the foot
/// moves on behind the hip.
pub(super) fn heels_kept_rad(frame: &CharacterFrame, legs: &Legs) -> [Option<f64>; 2] {
    [0, 1].map(|s| {
        let pitch = legs.roll_pitch_rad[s];
        (frame.feet[s].contact == FootContact::Stance && pitch > 0.0).then_some(pitch)
    })
}

/// The most the pelvis is raised for the knees' fold, share of the leg (5 cm on a 1 m leg:
/// the 0.8 m leg's brisk walk takes 4 cm; a run's loading response took up to 12 unbounded,
/// the body well off the core's CoM).
pub(super) const MAX_PELVIS_RAISE_SHARE: f64 = 0.05;
