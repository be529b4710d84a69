//! The foot's roll over the gait cycle, as a function of where the foot is (stateless; the
//! same rules in stance, swing and flight, with what differs in the swing blended in as the
//! core folds the swing leg, so the pose is continuous at touchdown and lift-off):
//!
//! - **toe-up on the heel** while the foot is well ahead of its hip (terminal swing, the heel
//!   strike, the loading response): a pitch that grows with the foot's forward offset past
//!   [`FLAT_FROM_SHARE`] of the leg, about the heel, so the heel sits where the flat foot has
//!   it (on the core's contact point, no skate) and the toe comes down as the body passes over
//!   the foot;
//! - **flat** in mid stance;
//! - **heel-up on the ball** once the ankle would dorsiflex more than the foot's position
//!   allows ([`plantarflexion_target_rad`]: from 15 degrees of dorsiflexion with the foot
//!   under the hip to 19 degrees of plantarflexion at a walking toe-off's offset), and at
//!   least as far as the leg needs to reach the foot ([`heel_rise_to_reach`]): the ball stays
//!   where the flat foot has it, so the foot leaves the ground from the toe, plantarflexed,
//!   but behind the hip by no more than [`MAX_HEEL_UP_PLANTARFLEXION_RAD`] (the heel lowered
//!   as far as the leg still reaches the foot);
//! - **in the swing**, as the core folds the leg ([`swing_fold`]), the swing's own pitch
//!   ([`swing_pitch_rad`]: from heel up behind the hip to toe up ahead, over the whole swing)
//!   and a raised heel's pivot moving from the ball toward the sole point, so the foot hangs
//!   from the ankle.
//!
//! In stance the lowest point of the foot (heel, sole or ball) is at the core's contact point.

use glam::{DMat3, DVec3};

use crate::heel_rise::{
    heel_rise_to_reach, toe_rise_to_reach, HEEL_RISE_REACH_MARGIN, RUNNING_TOE_RISE_REACH_MARGIN,
    TOE_RISE_REACH_MARGIN,
};
use crate::ik::{soften_reach, solve_two_bone, TwoBoneLengths};

/// The constants of one leg the roll needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RollLeg {
    /// Hip joint to ankle, straight, m.
    pub leg_m: f64,
    /// Hip joint to sole, straight (the core's leg), m.
    pub hip_to_sole_m: f64,
    /// The IK's lengths.
    pub limb: TwoBoneLengths,
    /// The ball and the heel in the foot's frame, m.
    pub ball_foot_local_m: DVec3,
    pub heel_foot_local_m: DVec3,
}

/// The foot's pitch and where its ankle goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FootRoll {
    /// Pitch about the foot's side axis, rad: > 0 heel up about the ball, < 0 toe up about
    /// the heel, 0 flat.
    pub pitch_rad: f64,
    /// The ankle with the foot pitched, world, m.
    pub ankle_world_m: DVec3,
}

/// The foot is flat (no toe-up) once it is less than this share of the leg ahead of its hip
/// (along the toe): a walking heel strike lands 0.25-0.4 leg lengths ahead, so the foot is
/// flat after the first 6-20% of the stance.
pub(crate) const FLAT_FROM_SHARE: f64 = 0.20;
/// Toe-up per share of the leg the foot is ahead of [`FLAT_FROM_SHARE`], rad, once well
/// ahead of it (see [`toe_up_rad`]).
const TOE_UP_PER_SHARE_RAD: f64 = 3.6;
/// The share of the leg over which the toe-up eases in from flat: `d^2 / (d + this)` of
/// the offset `d` past [`FLAT_FROM_SHARE`], so the toe sets down with no speed of its own at
/// the end of the roll (no slap).
const TOE_UP_EASE_SHARE: f64 = 0.03;
/// The ease's share is this many times longer running (a runner's foot passes over the
/// same offsets two to three times as fast).
const RUNNING_TOE_UP_EASE_FACTOR: f64 = 3.0;
/// The largest toe-up, rad (19 degrees; people land 5-20 degrees toe-up).
const MAX_TOE_UP_RAD: f64 = 0.33;
/// Share of the walking toe-up a running foot keeps (runners land on the midfoot or a flatter
/// heel).
const RUNNING_TOE_UP_SHARE: f64 = 0.35;
/// The ankle's plantarflexion allowed at a walking toe-off's offset ([`TOE_OFF_SHARE`] of the
/// leg behind the hip), rad (19 degrees; people 10-25).
const TOE_OFF_PLANTARFLEXION_RAD: f64 = 0.33;
/// Extra plantarflexion allowed while running, rad (10 degrees: runners leave the ground more
/// extended at a smaller offset; Novacheck 1998: about 20 degrees at a running toe-off).
const RUNNING_EXTRA_PLANTARFLEXION_RAD: f64 = 0.18;
/// The foot's offset behind the hip at a walking toe-off, share of the leg (the core lifts
/// the foot 0.42-0.6 leg lengths behind at 1-1.6 m/s).
const TOE_OFF_SHARE: f64 = -0.5;
/// Plantarflexion allowed per share of the leg the foot is farther behind, rad.
const PLANTARFLEXION_PER_SHARE_RAD: f64 = 1.35;
/// The most dorsiflexion the ankle takes before the heel rises, rad (15 degrees).
const MAX_DORSIFLEXION_RAD: f64 = 0.26;
/// The extra dorsiflexion a running stance ankle takes with the foot under its hip and ahead of
/// it, rad (12.6 degrees: the shank tips forward over the planted foot as the stance leg
/// compresses; runners' ankles dorsiflex to about 20 degrees at mid stance, Novacheck 1998),
/// in full from [`RUNNING_DORSIFLEXION_FULL_FROM_SHARE`] ahead of the hip, fading out
/// linearly to none at [`RUNNING_DORSIFLEXION_FADE_FROM_SHARE`].
const RUNNING_MID_STANCE_DORSIFLEXION_RAD: f64 = 0.22;
/// Where that extra dorsiflexion is in full, share of the leg ahead of the hip.
const RUNNING_DORSIFLEXION_FULL_FROM_SHARE: f64 = 0.15;
/// Where that extra dorsiflexion has faded out, share of the leg ahead of the hip (behind it:
/// at a running toe-off's 0.35-0.48 behind the hip at most a sixth of it is left, and the
/// push-off still plantarflexes 11-24 degrees; a
/// fade over 0.3 of a leg raised the heel, and so turned the level toes, by 12.8 degrees a
/// frame on the 0.8 m leg at 4 m/s, past the running limit of 12).
const RUNNING_DORSIFLEXION_FADE_FROM_SHARE: f64 = -0.45;
/// The most dorsiflexion a running stance ankle takes beyond [`MAX_DORSIFLEXION_RAD`], rad
/// (to 23 degrees).
const RUNNING_EXTRA_MAX_DORSIFLEXION_RAD: f64 = 0.14;
/// The most plantarflexion the roll asks for, rad (25 degrees).
const MAX_PLANTARFLEXION_RAD: f64 = 0.44;
/// The most plantarflexion a raised heel takes in stance, walking, rad (20.6 degrees; people
/// leave the ground at 10-25): the roll lowers a heel whose ankle would plantarflex more, as
/// far as the leg still reaches the foot. The lower the heel at the push-off, the straighter
/// the trailing knee and the more the thigh extends: at 0.38 (21.8 degrees) the 0.8 m leg at
/// 1 m/s, whose core lifts the foot 0.467 leg lengths behind the hip, extended its thigh by
/// only 7.9-8.4 degrees (band 8-20, `tests/gait_pose.rs`).
const MAX_HEEL_UP_PLANTARFLEXION_RAD: f64 = 0.36;
/// The extra plantarflexion a raised heel takes in stance while running, rad (4 degrees: a
/// running push-off's cap of 26 degrees, within people's 10-27 at a running toe-off; Novacheck
/// 1998: about 20, more sprinting).
const RUNNING_EXTRA_HEEL_UP_PLANTARFLEXION_RAD: f64 = 0.07;
/// The bisection steps that find the heel rise of [`MAX_HEEL_UP_PLANTARFLEXION_RAD`] (a
/// bracket of at most 69 degrees halved 24 times: within 1e-5 degrees).
const PLANTARFLEXION_CAP_STEPS: u32 = 24;
/// The largest heel rise, rad (69 degrees).
pub(crate) const MAX_HEEL_UP_RAD: f64 = 1.2;
/// The heel rise that lets the leg reach its foot fades in over this share of the leg behind
/// the hip.
const REACH_RISE_FADE_SHARE: f64 = 0.05;
/// Heel rise per radian of dorsiflexion the flat foot's ankle takes beyond the allowed one:
/// more than one, since the shank leans on as the heel rises and the knee bends. (A gain on
/// the flat foot's excess rather than a solve for the allowed angle: near a straight knee the
/// knee's bend grows without bound per millimetre of reach, so the solve jumps between
/// solutions from one frame to the next, and the gain stays continuous.)
const HEEL_UP_PER_EXCESS: f64 = 1.5;
/// [`HEEL_UP_PER_EXCESS`] while running: a running stance leg compresses (the knee folding by
/// about 5 degrees a 10 ms frame), so its shank leans on faster: the smaller gain keeps the
/// heel's rise, and so the level toes' turn, under the running limit of 12 degrees a frame at
/// the fastest runs (the 0.8 m leg at 3.25 m/s), the toe-off still plantarflexed 11-26.
const RUNNING_HEEL_UP_PER_EXCESS: f64 = 1.45;

/// The ankle's plantarflexion the roll allows with the foot `forward_share` of the leg ahead
/// of its hip (< 0 behind), rad (negative: dorsiflexion), for a gait `running_weight` of the
/// way from walking (0) to running (1).
pub(crate) fn plantarflexion_target_rad(forward_share: f64, running_weight: f64) -> f64 {
    // (Running, more dorsiflexion under and ahead of the hip, fading out behind it before a
    // running toe-off's offset.)
    let mid_stance = ((forward_share - RUNNING_DORSIFLEXION_FADE_FROM_SHARE)
        / (RUNNING_DORSIFLEXION_FULL_FROM_SHARE - RUNNING_DORSIFLEXION_FADE_FROM_SHARE))
        .clamp(0.0, 1.0);
    let pf = TOE_OFF_PLANTARFLEXION_RAD
        + running_weight
            * (RUNNING_EXTRA_PLANTARFLEXION_RAD - mid_stance * RUNNING_MID_STANCE_DORSIFLEXION_RAD)
        + PLANTARFLEXION_PER_SHARE_RAD * (TOE_OFF_SHARE - forward_share);
    let most_dorsiflexion =
        MAX_DORSIFLEXION_RAD + running_weight * RUNNING_EXTRA_MAX_DORSIFLEXION_RAD;
    pf.clamp(-most_dorsiflexion, MAX_PLANTARFLEXION_RAD)
}

/// The toe-up the roll gives a foot `forward_share` of the leg ahead of its hip, rad (>= 0).
pub(crate) fn toe_up_rad(forward_share: f64, running_weight: f64) -> f64 {
    let share = 1.0 - running_weight * (1.0 - RUNNING_TOE_UP_SHARE);
    let d = (forward_share - FLAT_FROM_SHARE).max(0.0);
    let ease = TOE_UP_EASE_SHARE * (1.0 + running_weight * (RUNNING_TOE_UP_EASE_FACTOR - 1.0));
    (TOE_UP_PER_SHARE_RAD * d * d / (d + ease)).min(MAX_TOE_UP_RAD) * share
}

/// How far the core has folded a swinging leg (0-1): a smoothstep of its shortening over
/// [`SWING_FOLD_SHARE`] of its rest length. 0 in stance, and at lift-off, where the core's
/// swing starts at the leg's rest length, so what it blends in keeps the pose continuous
/// there: the raised heel's pivot moving from the ball toward the sole point, and the swing's
/// own pitch ([`swing_pitch_rad`]).
pub(crate) fn swing_fold(in_stance: bool, leg_length_m: f64, leg_rest_length_m: f64) -> f64 {
    if in_stance {
        return 0.0;
    }
    let t = ((leg_rest_length_m - leg_length_m) / (SWING_FOLD_SHARE * leg_rest_length_m))
        .clamp(0.0, 1.0);
    if !t.is_finite() {
        return 0.0;
    }
    t * t * (3.0 - 2.0 * t)
}

/// The pitch of a folded swing leg's foot, rad (> 0 heel up): from [`MAX_HEEL_UP_RAD`] at
/// [`SWING_HEEL_UP_FROM_SHARE`] of the leg behind the hip through flat at
/// [`FLAT_FROM_SHARE`] ahead of it to the toe-up's largest ([`toe_up_rad`]'s), in
/// proportion to the offset, so the foot turns over the whole swing (the stance's rules,
/// which follow the ankle's dorsiflexion and ease the toe down, would turn it within the few
/// frames in which the swinging knee folds and the foot reaches forward).
pub(crate) fn swing_pitch_rad(forward_share: f64, running_weight: f64) -> f64 {
    let per_share = MAX_HEEL_UP_RAD / (FLAT_FROM_SHARE - SWING_HEEL_UP_FROM_SHARE);
    let most_toe_up = MAX_TOE_UP_RAD * (1.0 - running_weight * (1.0 - RUNNING_TOE_UP_SHARE));
    (per_share * (FLAT_FROM_SHARE - forward_share)).clamp(-most_toe_up, MAX_HEEL_UP_RAD)
}

/// Where the swing's own heel rise is largest, share of the leg ahead of the hip (behind a
/// walking toe-off's offset).
const SWING_HEEL_UP_FROM_SHARE: f64 = -0.5;

/// The swing leg's folding (share of its rest length) over which the pivot moves.
const SWING_FOLD_SHARE: f64 = 0.08;
/// The farthest the pivot moves toward the sole point (the ball keeps clear of the ground
/// under the core's swing arc).
const MAX_SWING_FOLD: f64 = 0.5;
/// The share of [`MAX_SWING_FOLD`] a running swing keeps (a runner's swing folds the knee
/// far, 90-130 degrees).
const RUNNING_SWING_FOLD_SHARE: f64 = 0.4;

/// `v` turned by `angle` (sine, cosine) about x.
#[inline]
fn pitch_x(v: DVec3, sin: f64, cos: f64) -> DVec3 {
    DVec3::new(v.x, v.y * cos - v.z * sin, v.y * sin + v.z * cos)
}

/// The ankle of a foot with axes `foot_m`, pitched by `pitch_rad` about the point `pivot_local`
/// of the foot's frame that stays at `pivot_world`.
#[inline]
fn pitched_ankle(foot_m: &DMat3, pivot_world: DVec3, pivot_local: DVec3, pitch_rad: f64) -> DVec3 {
    let (sin, cos) = libm::sincos(pitch_rad);
    pivot_world + *foot_m * pitch_x(-pivot_local, sin, cos)
}

/// The ankle's dorsiflexion for a leg from `hip` to a flat foot with its ankle at
/// `ankle_flat` and axes `foot_m`, rad: the shank's lean toward the toe from the sole's
/// normal, the knee placed by the IK.
fn flat_dorsiflexion_rad(leg: &RollLeg, hip: DVec3, ankle_flat: DVec3, foot_m: &DMat3) -> f64 {
    let (target, _) = soften_reach(hip, ankle_flat, &leg.limb);
    let ik = solve_two_bone(hip, target, foot_m.z_axis, true, &leg.limb);
    let shank_up = ik.mid_pos_world_m(hip) - ik.end_pos_world_m(hip);
    libm::atan2(shank_up.dot(foot_m.z_axis), shank_up.dot(foot_m.y_axis))
}

/// The roll of a foot whose flat ankle would be at `ankle_flat` (world, m) with flat axes
/// `foot_m` (side, sole normal, toe), its leg from `hip` (world, m), the gait
/// `running_weight` of the way from walking to running, and `moving_weight` of the way from
/// standing to moving (a standing character's feet stay flat, but for the heel rise its
/// legs need to reach them), and how far the core has folded a swinging leg, `fold` (0-1,
/// [`swing_fold`]).
pub(crate) fn foot_roll(
    leg: &RollLeg,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
    running_weight: f64,
    moving_weight: f64,
    fold: f64,
) -> FootRoll {
    let sole = ankle_flat + foot_m.y_axis * leg.ball_foot_local_m.y.min(0.0);
    let forward_share = (sole - hip).dot(foot_m.z_axis) / leg.hip_to_sole_m;

    // Heel up: in proportion to the dorsiflexion the flat foot's ankle takes beyond what the
    // foot's place allows, and at least as far as the leg needs to reach the foot.
    let allowed = -plantarflexion_target_rad(forward_share, running_weight);
    // Toe up on the heel while the foot is well ahead; the two add, so the foot passes
    // through flat without a jump. A folded swing leg takes the swing's own pitch.
    let mut pitch_rad = 0.0;
    if moving_weight > 0.0 {
        let excess = flat_dorsiflexion_rad(leg, hip, ankle_flat, foot_m) - allowed;
        let gain =
            HEEL_UP_PER_EXCESS + running_weight * (RUNNING_HEEL_UP_PER_EXCESS - HEEL_UP_PER_EXCESS);
        let heel_up = (gain * excess).clamp(0.0, MAX_HEEL_UP_RAD);
        let stance = heel_up - toe_up_rad(forward_share, running_weight);
        let swing = swing_pitch_rad(forward_share, running_weight);
        pitch_rad = moving_weight * (stance + fold * (swing - stance));
    }
    // (Behind the hip only, fading in over the first [`REACH_RISE_FADE_SHARE`] of the leg: a
    // foot ahead of the hip gets no nearer by raising its heel, and the soft straightening
    // of the IK takes the leading leg's reach.)
    let behind = (-forward_share / REACH_RISE_FADE_SHARE).clamp(0.0, 1.0);
    if behind > 0.0 {
        if let Some(rise) = heel_rise_to_reach(
            leg.leg_m,
            HEEL_RISE_REACH_MARGIN,
            leg.ball_foot_local_m,
            hip,
            ankle_flat,
            foot_m,
        ) {
            pitch_rad = pitch_rad.max(behind * rise.angle_rad);
        }
    }
    // Under the hip and behind it, whatever the fade, at least the heel rise that brings the
    // ankle within the leg's full reach: a flat foot out of it (a standing core's leg longer
    // than the skeleton's) stands on its ball rather than the IK leaving the sole short of
    // its contact (within the soft straightening's last 0.07% then, 0.7 mm on a 1 m leg).
    if forward_share <= REACH_RISE_FADE_SHARE {
        if let Some(rise) = heel_rise_to_reach(
            leg.leg_m,
            0.0,
            leg.ball_foot_local_m,
            hip,
            ankle_flat,
            foot_m,
        ) {
            pitch_rad = pitch_rad.max(rise.angle_rad);
        }
    }
    // Ahead of that, at least the toe rise that lets the leg reach the foot on its heel,
    // fading in likewise (so a leading leg at full length keeps its heel where the flat foot
    // has it rather than the IK's soft straightening drawing the ankle in).
    let ahead = ((forward_share - REACH_RISE_FADE_SHARE) / REACH_RISE_FADE_SHARE).clamp(0.0, 1.0);
    let toe_margin = TOE_RISE_REACH_MARGIN
        + running_weight * (RUNNING_TOE_RISE_REACH_MARGIN - TOE_RISE_REACH_MARGIN);
    if ahead > 0.0 {
        if let Some(rise) = toe_rise_to_reach(
            leg.leg_m,
            toe_margin,
            leg.heel_foot_local_m,
            hip,
            ankle_flat,
            foot_m,
        ) {
            pitch_rad = pitch_rad.min(ahead * rise);
        }
    }
    // A raised heel behind the hip (the push-off) plantarflexes the ankle no more than the
    // stance allows, but for the heel rise the leg needs to reach the foot (the cap fades in
    // behind the hip as the reach's rise does, and out as the swing leg folds).
    if pitch_rad > 0.0 && fold < 1.0 && behind > 0.0 {
        let most = MAX_HEEL_UP_PLANTARFLEXION_RAD
            + running_weight * RUNNING_EXTRA_HEEL_UP_PLANTARFLEXION_RAD;
        let pf = |p: f64| plantarflexion_rad(leg, hip, ankle_flat, foot_m, p, running_weight, fold);
        if pf(pitch_rad) > most {
            let reach = heel_rise_to_reach(
                leg.leg_m,
                0.0,
                leg.ball_foot_local_m,
                hip,
                ankle_flat,
                foot_m,
            )
            .map_or(0.0, |rise| rise.angle_rad)
            .min(pitch_rad);
            let capped = if pf(reach) >= most {
                reach
            } else {
                let (mut lo, mut hi) = (reach, pitch_rad);
                for _ in 0..PLANTARFLEXION_CAP_STEPS {
                    let mid = 0.5 * (lo + hi);
                    if pf(mid) > most {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                lo
            };
            pitch_rad -= behind * (1.0 - fold) * (pitch_rad - capped);
        }
    }
    FootRoll {
        pitch_rad,
        ankle_world_m: rolled_ankle(leg, ankle_flat, foot_m, pitch_rad, running_weight, fold),
    }
}

/// The ankle's plantarflexion with the foot pitched by `pitch_rad` (> 0 heel up) from flat
/// (ankle at `ankle_flat`, axes `foot_m`), rad: 90 degrees less the angle between the shank
/// (knee to ankle, the knee placed by the IK from `hip`) and the foot's forward axis.
fn plantarflexion_rad(
    leg: &RollLeg,
    hip: DVec3,
    ankle_flat: DVec3,
    foot_m: &DMat3,
    pitch_rad: f64,
    running_weight: f64,
    fold: f64,
) -> f64 {
    let ankle = rolled_ankle(leg, ankle_flat, foot_m, pitch_rad, running_weight, fold);
    let (target, _) = soften_reach(hip, ankle, &leg.limb);
    let ik = solve_two_bone(hip, target, foot_m.z_axis, true, &leg.limb);
    let shank_down = ik.end_pos_world_m(hip) - ik.mid_pos_world_m(hip);
    let (sin, cos) = libm::sincos(pitch_rad);
    let toe = *foot_m * pitch_x(DVec3::Z, sin, cos);
    let cos_angle = (shank_down.dot(toe) / shank_down.length().max(1.0e-12)).clamp(-1.0, 1.0);
    0.5 * core::f64::consts::PI - libm::acos(cos_angle)
}

/// The ankle of a foot whose flat ankle would be at `ankle_flat` (world, m) with flat axes
/// `foot_m`, pitched by `pitch_rad` (> 0 heel up, < 0 toe up) about the roll's pivot: the heel
/// for a toe-up, for a heel-up the ball, or in the swing (`fold`, [`swing_fold`]) a point
/// moving from the ball toward the sole point, so the foot hangs from the ankle rather than
/// lifting it.
pub(crate) fn rolled_ankle(
    leg: &RollLeg,
    ankle_flat: DVec3,
    foot_m: &DMat3,
    pitch_rad: f64,
    running_weight: f64,
    fold: f64,
) -> DVec3 {
    if pitch_rad > 0.0 {
        let sole_local = DVec3::new(0.0, leg.ball_foot_local_m.y.min(0.0), 0.0);
        let most = MAX_SWING_FOLD * (1.0 - running_weight * (1.0 - RUNNING_SWING_FOLD_SHARE));
        let pivot_local = leg.ball_foot_local_m.lerp(sole_local, most * fold);
        let pivot = ankle_flat + *foot_m * pivot_local;
        pitched_ankle(foot_m, pivot, pivot_local, pitch_rad)
    } else if pitch_rad < 0.0 {
        let heel = ankle_flat + *foot_m * leg.heel_foot_local_m;
        pitched_ankle(foot_m, heel, leg.heel_foot_local_m, pitch_rad)
    } else {
        ankle_flat
    }
}
