//! The pose is pinned to a reference: `pose_into` must give, for a varied set of frames,
//! styles and skeletons, every joint's world translation within 1e-9 m and every world and
//! local rotation within 1e-9 (quaternion distance, sign-insensitive) of a private,
//! straightforward reference implementation kept in this file (`mod reference`): a verbatim
//! copy of the pose code as it was before the pose was optimised (commit 5ab927b,
//! `crates/footwork-anim/src/pose.rs` and the IK of `ik.rs`). The IK reports must agree to
//! 1e-9 too, and the clamped flags exactly. What came after it is in the reference as its own
//! straightforward code, each a change of the pose on purpose:
//! - the heel rise of a foot the leg cannot reach flat (a walking double support's trailing
//!   foot), so the ball stays on the ground;
//! - issue 21, the pose of a person: the foot's roll for every foot whatever its contact (toe
//!   up on the heel at heel strike, flat, heel up on the ball from late stance into the swing,
//!   so the foot strikes with the heel and leaves from the toe without skating), the IK's soft
//!   straightening near the leg's full reach (no snap of a knee near straight), the
//!   trunk's forward lean, and the running elbows, both blended by the speed's Froude number
//!   over the walk-run transition;
//! - the heel rise that brings a flat foot under or behind the hip within the leg's full
//!   reach, unfaded, and the toe rise's fade moved to 0.05-0.1 legs ahead of the hip (a
//!   standing core's leg longer than the skeleton's left the flat sole up to 1.05 cm short of
//!   its contact, the IK clamped);
//! - a swinging foot's yaw turned toward the heading over the swing (the core keeps its
//!   lift-off yaw and gives it the heading at touchdown: in a turn the thigh twisted 17-26
//!   degrees in the frame of touchdown);
//! - a running toe-off's extra plantarflexion 0.13 rad rather than 0.17: the pose of a
//!   history (`PoseHistory`) keeps the frame of lift-off on the stance's roll rather than the
//!   core's jumped contact point, and there 0.17 took the runs to 26 degrees, past the band;
//! - the IK's soft straightening narrowed to the last 0.2% of the reach and a walking toe
//!   rise's reach to the same, 1% running, blended by the walk-run weight (a straight core leg
//!   kept a knee bent 10 degrees in mid stance and 16 at a walking heel strike's toe rise; now
//!   4.4 and 7.2; runners land at 15-20), the heel rise's reach kept 1% short (the push-off's
//!   knee), and a running toe-off's extra plantarflexion 0.18 rad (with the straighter knee
//!   the 1.2 m leg's run at 2.5 m/s left the ground at 7.5 degrees, under the band's 10);
//! - a running stance's heel-up cap 0.07 rad above walking's rather than 0.18 (32 degrees,
//!   above the running band's 27: on the governor's gait the 0.8 m leg's run at 3 m/s left the
//!   ground at 27.3) and its heel rise 1.45 x the excess dorsiflexion rather than 1.5 (the
//!   compressing running leg raised the heel, and so turned the level toes, by 12.1 degrees a
//!   frame on the 0.8 m leg at 4 m/s, past the running limit of 12);
//! - a running stance's pelvis raised by 0.75 of the core's stance leg's compression `c` (its
//!   rest length less its hip-to-contact distance, per rest length) eased in as
//!   `c^2 / (c + 0.03)`, times the rest length, the swinging foot with it, and a running
//!   ankle's dorsiflexion allowed 0.22 rad more from 0.15 of a leg ahead of the hip, fading out
//!   to none at 0.45 behind it, up to 0.40 rad rather than 0.26 (the core's running stance leg
//!   compresses to 0.84-0.90 of its rest length, and a posed hip joint on the core's hip bent
//!   the knee by 63-80 degrees at mid stance, runners' by 40-45);
//! - a walking stance's heel-up cap 0.36 rad rather than 0.38 (with the core's heel rise the
//!   0.8 m leg at 1 m/s lifts its foot 0.467 leg lengths behind the hip, and the higher heel's
//!   bent knee left its thigh extended 7.9-8.4 degrees, under the band's 8). (A knee over a
//!   raised heel straightening no faster than a swinging one is the history's, not here.)
//!
//! The reference poses each frame on its own, as `pose_into` does; what a `PoseHistory`
//! carries from frame to frame (the walk-run weight's filter, the lift-off's ease) is checked
//! in `tests/gait_pose.rs` and in `pose_history.rs`'s tests.
//!
//! Keeping the reference as code rather than as recorded numbers lets the frames come from
//! live simulations (walking, turning, standing, pushed, stairs, bridge, flying, fallen)
//! although footwork-core keeps changing: both implementations pose the same frames. The
//! reference must never be "fixed" to follow the library; it is the definition of the pose.
//! Synthetic frames add what the simulations rarely reach: any orientation (upside down,
//! facing -Z), feet out of reach or on the hip joint, tilted and degenerate surface normals,
//! yaws beyond +-pi.

use footwork_anim::{pose_from_frame, pose_into, PoseStyle, RawJoint, RawSkeleton, Skeleton};
use footwork_core::glam::{DMat3, DQuat, DVec2, DVec3};
use footwork_core::{
    BridgeParams, CharacterFrame, CharacterInit, CharacterParams, Command, FootContact, FootFrame,
    GaitPhase, Push, SupportBody, Terrain, TerrainPiece, World, WorldParams,
};

/// The pose code before optimisation, copied verbatim (only `pub(crate)` items made local
/// and the output returned as a plain struct).
mod reference {
    use super::*;

    const TINY_M: f64 = 1.0e-9;

    /// What the reference computes.
    pub struct RefPose {
        pub local: Vec<DQuat>,
        pub world: Vec<(DVec3, DQuat)>,
        /// (ankle target, reach error, knee interior angle, clamped) per side.
        pub legs: [(DVec3, f64, f64, bool); 2],
        pub clamped_count: u32,
        /// The root joint's position, world, m.
        pub root: DVec3,
        /// The chest and the level head are half a turn apart (their quaternions orthogonal):
        /// the neck and head between them are a tie of two rotations, either of which is
        /// right (the synthetic upside-down body facing -Z, leaned forward by the pose).
        pub neck_tie: bool,
    }

    pub fn perpendicular_toward(axis: DVec3, pole: DVec3) -> DVec3 {
        for candidate in [pole, DVec3::NEG_Z, DVec3::X] {
            let p = candidate - axis * axis.dot(candidate);
            let len = p.length();
            if len > 1.0e-6 * candidate.length().max(TINY_M) && len > TINY_M {
                return p / len;
            }
        }
        DVec3::Y
    }

    struct IkOut {
        mid: DVec3,
        end: DVec3,
        angle: f64,
        bend: DVec3,
    }

    fn two_bone_ik(start: DVec3, target: DVec3, pole_dir: DVec3, u: f64, l: f64) -> IkOut {
        let to_target = target - start;
        let distance = to_target.length();
        let axis = if distance > TINY_M {
            to_target / distance
        } else {
            let down = DVec3::NEG_Y;
            let pole = pole_dir.normalize_or_zero();
            if pole.dot(down).abs() < 0.999 {
                down
            } else {
                perpendicular_toward(pole, DVec3::NEG_Y)
            }
        };
        let min_reach = (u - l).abs();
        let max_reach = u + l;
        let d = distance.clamp(min_reach.max(TINY_M), max_reach);
        let a = (u * u - l * l + d * d) / (2.0 * d);
        let h = (u * u - a * a).max(0.0).sqrt();
        let bend_dir = perpendicular_toward(axis, pole_dir);
        let mid = start + axis * a + bend_dir * h;
        let end = start + axis * d;
        let cos_mid = ((u * u + l * l - d * d) / (2.0 * u * l)).clamp(-1.0, 1.0);
        IkOut {
            mid,
            end,
            angle: libm::acos(cos_mid),
            bend: bend_dir,
        }
    }

    fn aim_frame(aim: DVec3, pole: DVec3) -> DMat3 {
        let a = aim.normalize_or(DVec3::NEG_Y);
        let p = perpendicular_toward(a, pole);
        DMat3::from_cols(a, p, a.cross(p))
    }

    fn bone_rotation(rest_aim: DVec3, aim: DVec3, pole: DVec3) -> DQuat {
        let rest = aim_frame(rest_aim, DVec3::Z);
        let target = aim_frame(aim, pole);
        DQuat::from_mat3(&(target * rest.transpose())).normalize()
    }

    fn foot_rotation(up: DVec3, yaw_rad: f64) -> DQuat {
        let n = up.normalize_or(DVec3::Y);
        let toe = perpendicular_toward(n, DVec3::new(libm::sin(yaw_rad), 0.0, libm::cos(yaw_rad)));
        DQuat::from_mat3(&DMat3::from_cols(n.cross(toe), n, toe)).normalize()
    }

    fn body_yaw_rad(orientation: DQuat, fallback_rad: f64) -> f64 {
        let fwd = orientation * DVec3::Z;
        if fwd.x * fwd.x + fwd.z * fwd.z > 1.0e-12 {
            libm::atan2(fwd.x, fwd.z)
        } else {
            fallback_rad
        }
    }

    /// The gait's share of the way from walking to running (issue 21): a smoothstep of the
    /// Froude number of the CoM's horizontal speed from 0.40 to 0.46.
    fn running_weight(frame: &CharacterFrame) -> f64 {
        froude_smoothstep(frame, 0.40, 0.46)
    }

    /// From standing to moving (issue 21): a smoothstep of the Froude number from 0.05^2 to
    /// 0.15^2.
    fn moving_weight(frame: &CharacterFrame) -> f64 {
        froude_smoothstep(frame, 0.05 * 0.05, 0.15 * 0.15)
    }

    /// A swinging foot's yaw: turned from the core's (its lift-off yaw) toward the heading by
    /// a smoothstep of its offset ahead of the hip along the direction of travel (the CoM's
    /// horizontal velocity blended into the heading by `moving_weight`), from 0.3 legs behind
    /// to 0.2 ahead; the core's for a stance foot.
    fn foot_yaw(frame: &CharacterFrame, s: usize) -> f64 {
        let foot = &frame.feet[s];
        let diff = libm::remainder(frame.heading_rad - foot.yaw_rad, std::f64::consts::TAU);
        if foot.contact == FootContact::Stance || !diff.is_finite() {
            return foot.yaw_rad;
        }
        let heading = DVec3::new(
            libm::sin(frame.heading_rad),
            0.0,
            libm::cos(frame.heading_rad),
        );
        let v = DVec3::new(frame.com_vel_world.x, 0.0, frame.com_vel_world.z);
        let m = if v.length() > 1.0e-9 {
            moving_weight(frame)
        } else {
            0.0
        };
        let blended = heading * (1.0 - m) + v.normalize_or_zero() * m;
        let dir = if blended.length() < 1.0e-9 {
            heading
        } else {
            blended.normalize()
        };
        let x = (foot.pos_world - foot.hip_pos_world).dot(dir) / frame.leg_rest_length_m;
        let t = ((x + 0.3) / 0.5).clamp(0.0, 1.0);
        foot.yaw_rad + t * t * (3.0 - 2.0 * t) * diff
    }

    /// How far the core has folded a swinging leg (issue 21): a smoothstep of its shortening
    /// over 8% of its rest length; none in stance.
    fn swing_fold(frame: &CharacterFrame, s: usize) -> f64 {
        let foot = &frame.feet[s];
        if foot.contact == FootContact::Stance {
            return 0.0;
        }
        let rest = frame.leg_rest_length_m;
        let t = ((rest - foot.leg_length_m) / (0.08 * rest)).clamp(0.0, 1.0);
        if !t.is_finite() {
            return 0.0;
        }
        t * t * (3.0 - 2.0 * t)
    }

    fn froude_smoothstep(frame: &CharacterFrame, lo: f64, hi: f64) -> f64 {
        let v = frame.com_vel_world;
        let froude = (v.x * v.x + v.z * v.z)
            / (footwork_core::GRAVITY_MPS2 * frame.leg_rest_length_m.max(1.0e-6));
        if !froude.is_finite() {
            return 0.0;
        }
        let t = ((froude - lo) / (hi - lo)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    }

    /// The IK target drawn in softly over the last 0.2% of the limb's reach (issue 21), and
    /// whether the target is out of reach.
    fn soft_target(start: DVec3, target: DVec3, u: f64, l: f64) -> (DVec3, bool) {
        let d = target.distance(start);
        let (min_reach, max_reach) = ((u - l).abs(), u + l);
        let tolerance = 1.0e-9 * max_reach;
        let clamped = d > max_reach + tolerance || d < min_reach - tolerance;
        let band = 0.002 * max_reach;
        if d <= max_reach - band {
            return (target, clamped);
        }
        let soft = (max_reach - band + band * (1.0 - libm::exp(-(d - (max_reach - band)) / band)))
            .min(max_reach * (1.0 - 1.0e-6));
        (start + (target - start) * (soft / d), clamped)
    }

    /// The foot's roll (issue 21): the pitch about the foot's x axis (> 0 heel up about the
    /// ball, < 0 toe up about the heel) and the ankle, for a flat foot at `ankle_flat` with
    /// rotation `flat`, its leg from `hip`.
    #[allow(clippy::too_many_arguments)]
    fn foot_roll(
        hip: DVec3,
        ankle_flat: DVec3,
        flat: DQuat,
        ball_local: DVec3,
        heel_local: DVec3,
        u: f64,
        l: f64,
        w: f64,
        moving: f64,
        fold: f64,
    ) -> (f64, DVec3) {
        let (toe, up) = (flat * DVec3::Z, flat * DVec3::Y);
        let sole = ankle_flat + up * ball_local.y.min(0.0);
        let x = (sole - hip).dot(toe) / (u + l - ball_local.y.min(0.0));
        // Heel up: 1.5 x (1.45 x running) the flat foot's dorsiflexion beyond the allowed,
        // which runs from 15 degrees dorsiflexion to 25 plantarflexion through 19 at half a
        // leg behind the hip; running, 0.22 rad more dorsiflexion from 0.15 legs ahead of the
        // hip fading out to none at 0.45 behind, up to 0.40 rad.
        let mid_stance = ((x + 0.45) / 0.6).clamp(0.0, 1.0);
        let allowed = -(0.33 + w * (0.18 - 0.22 * mid_stance) + 1.35 * (-0.5 - x))
            .clamp(-(0.26 + 0.14 * w), 0.44);
        let (soft, _) = soft_target(hip, ankle_flat, u, l);
        let ik = two_bone_ik(hip, soft, toe, u, l);
        let shank_up = ik.mid - ik.end;
        let dorsiflexion = libm::atan2(shank_up.dot(toe), shank_up.dot(up));
        let heel_up = ((1.5 - 0.05 * w) * (dorsiflexion - allowed)).clamp(0.0, 1.2);
        // Toe up: 3.6 d^2 / (d + 0.03) rad for the foot d leg lengths ahead of 0.2 legs, at
        // most 0.33 rad, 35% of that running.
        let d = (x - 0.2).max(0.0);
        let toe_cap = 0.33 * (1.0 - w * 0.65);
        let toe_up = (3.6 * d * d / (d + 0.03 * (1.0 + 2.0 * w))).min(0.33) * (1.0 - w * 0.65);
        // A folded swing leg's own pitch: 1.2 rad at half a leg behind the hip, through flat
        // at 0.2 ahead, to the toe-up's largest, linear in the offset.
        let swing = (1.2 / 0.7 * (0.2 - x)).clamp(-toe_cap, 1.2);
        let stance = heel_up - toe_up;
        let mut pitch = moving * (stance + fold * (swing - stance));
        // At least the heel rise the leg needs to reach the foot, behind the hip.
        let behind = (-x / 0.05).clamp(0.0, 1.0);
        if behind > 0.0 {
            let reach = (u + l) * (1.0 - 0.01);
            if ankle_flat.distance(hip) > reach {
                let ball = ankle_flat + flat * ball_local;
                // The first pitch at which the reach falls to `reach`, by the cosine law
                // of the ankle's circle about the ball.
                let b = flat.inverse() * (ball - hip);
                let v = -ball_local;
                let (a_cos, b_sin) = (b.y * v.y + b.z * v.z, b.z * v.y - b.y * v.z);
                let rho = a_cos.hypot(b_sin);
                let c = 0.5 * (reach * reach - b.length_squared() - v.length_squared()) - b.x * v.x;
                if rho > 1.0e-12 && c.abs() <= rho {
                    let a = libm::atan2(b_sin, a_cos) + libm::acos(c / rho);
                    if a <= 1.0 {
                        pitch = pitch.max(behind * a);
                    }
                }
            }
        }
        // Under the hip and behind it, at least the heel rise that brings the ankle within
        // the leg's full reach, unfaded.
        if x <= 0.05 && ankle_flat.distance(hip) > u + l {
            let ball = ankle_flat + flat * ball_local;
            let b = flat.inverse() * (ball - hip);
            let v = -ball_local;
            let (a_cos, b_sin) = (b.y * v.y + b.z * v.z, b.z * v.y - b.y * v.z);
            let rho = a_cos.hypot(b_sin);
            let reach = u + l;
            let c = 0.5 * (reach * reach - b.length_squared() - v.length_squared()) - b.x * v.x;
            if rho > 1.0e-12 && c.abs() <= rho {
                let a = libm::atan2(b_sin, a_cos) + libm::acos(c / rho);
                if a <= 1.0 {
                    pitch = pitch.max(a);
                }
            }
        }
        // At least the toe rise (about the heel) the leg needs to reach the foot, ahead of
        // that, fading in over 0.05-0.1 legs ahead.
        let ahead = ((x - 0.05) / 0.05).clamp(0.0, 1.0);
        if ahead > 0.0 {
            // (Within the soft straightening's start walking, a leading leg nearly straight;
            // 1% short running.)
            let reach = (u + l) * (1.0 - (0.002 + w * (0.01 - 0.002)));
            if ankle_flat.distance(hip) > reach {
                let heel = ankle_flat + flat * heel_local;
                let b = flat.inverse() * (heel - hip);
                let v = -heel_local;
                let (a_cos, b_sin) = (b.y * v.y + b.z * v.z, b.z * v.y - b.y * v.z);
                let rho = a_cos.hypot(b_sin);
                let c = 0.5 * (reach * reach - b.length_squared() - v.length_squared()) - b.x * v.x;
                if rho > 1.0e-12 && c.abs() <= rho {
                    // The root on the toe-up side.
                    let a = libm::atan2(b_sin, a_cos) - libm::acos(c / rho);
                    if (-1.0..=0.0).contains(&a) {
                        pitch = pitch.min(ahead * a);
                    }
                }
            }
        }
        // A raised heel behind the hip plantarflexes the ankle (90 degrees less the angle
        // between the shank and the pitched foot's toe) by at most 0.36 rad (+0.07 running),
        // lowered toward the full reach's heel rise (found by halving 24 times), the cap
        // fading in behind the hip and out with the fold.
        let pivot_at = |p: f64| {
            if p >= 0.0 {
                ball_local.lerp(
                    DVec3::new(0.0, ball_local.y.min(0.0), 0.0),
                    0.5 * (1.0 - w * 0.6) * fold,
                )
            } else {
                heel_local
            }
        };
        if pitch > 0.0 && fold < 1.0 && behind > 0.0 {
            let most = 0.36 + 0.07 * w;
            let pf = |p: f64| {
                let pivot = pivot_at(p);
                let ankle = ankle_flat + flat * pivot + flat * (DQuat::from_rotation_x(p) * -pivot);
                let (soft, _) = soft_target(hip, ankle, u, l);
                let ik = two_bone_ik(hip, soft, toe, u, l);
                let shank_down = ik.end - ik.mid;
                let toe_p = flat * (DQuat::from_rotation_x(p) * DVec3::Z);
                let c = (shank_down.dot(toe_p) / shank_down.length()).clamp(-1.0, 1.0);
                0.5 * std::f64::consts::PI - c.acos()
            };
            if pf(pitch) > most {
                let mut reach_rise = 0.0;
                if ankle_flat.distance(hip) > u + l {
                    let ball = ankle_flat + flat * ball_local;
                    let b = flat.inverse() * (ball - hip);
                    let v = -ball_local;
                    let (a_cos, b_sin) = (b.y * v.y + b.z * v.z, b.z * v.y - b.y * v.z);
                    let rho = a_cos.hypot(b_sin);
                    let reach = u + l;
                    let c =
                        0.5 * (reach * reach - b.length_squared() - v.length_squared()) - b.x * v.x;
                    if rho > 1.0e-12 && c.abs() <= rho {
                        let a = libm::atan2(b_sin, a_cos) + libm::acos(c / rho);
                        if a <= 1.0 {
                            reach_rise = a;
                        }
                    }
                }
                let reach_rise = f64::min(reach_rise, pitch);
                let capped = if pf(reach_rise) >= most {
                    reach_rise
                } else {
                    let (mut lo, mut hi) = (reach_rise, pitch);
                    for _ in 0..24 {
                        let mid = 0.5 * (lo + hi);
                        if pf(mid) > most {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    lo
                };
                pitch -= behind * (1.0 - fold) * (pitch - capped);
            }
        }
        // A raised heel pivots about the ball, in the swing moved toward the sole point by
        // half the fold (a fifth running); a raised toe about the heel.
        let sole_local = DVec3::new(0.0, ball_local.y.min(0.0), 0.0);
        let pivot = if pitch >= 0.0 {
            ball_local.lerp(sole_local, 0.5 * (1.0 - w * 0.6) * fold)
        } else {
            heel_local
        };
        let ankle = ankle_flat + flat * pivot + flat * (DQuat::from_rotation_x(pitch) * -pivot);
        (pitch, ankle)
    }

    /// The old `pose_into`, for frames that `check_frame` accepts, with what came after it.
    pub fn pose(skeleton: &Skeleton, frame: &CharacterFrame, style: &PoseStyle) -> RefPose {
        let core_body = frame.orientation.normalize();
        let w = running_weight(frame);
        // Over a running stance the pelvis rises by 0.75 of the stance leg's eased compression,
        // a swinging foot with it.
        let rest = frame.leg_rest_length_m;
        let compression = (0..2)
            .filter(|&s| frame.feet[s].contact == FootContact::Stance)
            .map(|s| ((rest - frame.feet[s].leg_length_m) / rest).max(0.0))
            .fold(0.0, f64::max);
        let eased = compression * compression / (compression + 0.03);
        let raise = DVec3::Y * (0.75 * w * eased * rest);
        let com = frame.com_pos_world + raise;
        let foot_pos = [0, 1].map(|s| {
            frame.feet[s].pos_world
                + if frame.feet[s].contact == FootContact::Stance {
                    DVec3::ZERO
                } else {
                    raise
                }
        });
        // The trunk's lean (issue 21): 2 degrees walking, 9 running, times the style's scale,
        // about the body's x axis.
        let lean = style.trunk_lean_scale * (0.035 + w * (0.16 - 0.035));
        let body = (core_body * DQuat::from_rotation_x(lean)).normalize();
        let h = *skeleton.humanoid_joints();
        let n = skeleton.joint_count();
        let offsets = skeleton.rest_offsets_m();
        let parents = skeleton.parents();

        let flat_foot_rot =
            [0, 1].map(|s| foot_rotation(frame.feet[s].surface_normal, foot_yaw(frame, s)));
        let mut foot_rot = flat_foot_rot;
        let mut ankle_target =
            [0, 1].map(|s| foot_pos[s] - flat_foot_rot[s] * skeleton.sole_offset_foot_local_m(s));
        let mut rolled_toe_up = [false; 2];
        let hip_body = [0, 1].map(|s| offsets[h.up_leg[s]]);
        let leg_pitch = [0, 1].map(|s| {
            let rel = core_body.inverse() * (foot_pos[s] - com) - hip_body[s];
            libm::atan2(rel.z, (-rel.y).max(1.0e-6))
        });
        let elbow_bend =
            style.elbow_bend_rad + w * (style.running_elbow_bend_rad - style.elbow_bend_rad);
        let level = DQuat::from_rotation_y(body_yaw_rad(core_body, frame.heading_rad));
        let head_world = body.slerp(level, style.head_level_weight.clamp(0.0, 1.0));
        let neck_world = body.slerp(head_world, 0.5);
        let neck_tie = body.dot(level).abs() < 1.0e-12;

        let mut local = vec![DQuat::IDENTITY; n];
        let mut world = vec![(com, body); n];
        let mut legs = [(DVec3::ZERO, 0.0, core::f64::consts::PI, false); 2];
        let mut knee_and_ankle = [(DVec3::ZERO, DVec3::ZERO, DVec3::Z); 2];
        for j in 0..n {
            let (parent_pos, parent_rot) = match parents[j] {
                Some(p) => world[p],
                None => (com, DQuat::IDENTITY),
            };
            let pos = if parents[j].is_some() {
                parent_pos + parent_rot * offsets[j]
            } else {
                com
            };
            let side = |joints: [usize; 2]| joints.iter().position(|&k| k == j);
            let side_of = |joints: [usize; 2], k: usize| joints.iter().position(|&x| x == k);
            let world_rot: Option<DQuat> = if j == h.hips {
                Some(body)
            } else if j == h.neck {
                Some(neck_world)
            } else if j == h.head {
                Some(head_world)
            } else if let Some(s) = side(h.up_leg) {
                // The foot's roll (issue 21), for every foot whatever its contact.
                let (u, l) = (offsets[h.leg[s]].length(), offsets[h.foot[s]].length());
                let ball_local = offsets[h.toe_base[s]];
                let heel_local = DVec3::new(0.0, ball_local.y.min(0.0), -0.4 * ball_local.z.abs());
                let (pitch, ankle) = foot_roll(
                    pos,
                    ankle_target[s],
                    flat_foot_rot[s],
                    ball_local,
                    heel_local,
                    u,
                    l,
                    w,
                    moving_weight(frame),
                    swing_fold(frame, s),
                );
                if pitch != 0.0 {
                    foot_rot[s] = flat_foot_rot[s] * DQuat::from_rotation_x(pitch);
                    ankle_target[s] = ankle;
                    rolled_toe_up[s] = pitch < 0.0;
                }
                let pole = foot_rot[s] * DVec3::Z;
                // The soft straightening near the full reach (issue 21).
                let (target, clamped) = soft_target(pos, ankle_target[s], u, l);
                let ik = two_bone_ik(pos, target, pole, u, l);
                legs[s] = (
                    ankle_target[s],
                    (ik.end - ankle_target[s]).length(),
                    ik.angle,
                    clamped,
                );
                knee_and_ankle[s] = (ik.mid, ik.end, ik.bend);
                Some(bone_rotation(offsets[h.leg[s]], ik.mid - pos, ik.bend))
            } else if let Some(s) = side(h.leg) {
                let (knee, ankle, bend) = knee_and_ankle[s];
                Some(bone_rotation(offsets[h.foot[s]], ankle - knee, bend))
            } else if let Some(s) = side(h.foot) {
                Some(foot_rot[s])
            } else if let Some(s) = parents[j].and_then(|p| side_of(h.foot, p)) {
                // The toes stay flat on the ground under a raised heel and turn with a raised
                // toe.
                Some(if rolled_toe_up[s] {
                    foot_rot[s]
                } else {
                    flat_foot_rot[s]
                })
            } else if let Some(s) = side(h.arm) {
                let out = if s == 0 { 1.0 } else { -1.0 } * style.arm_abduction_rad;
                let pitch = style.arm_swing_gain * leg_pitch[1 - s];
                local[j] = DQuat::from_rotation_z(out) * DQuat::from_rotation_x(-pitch);
                None
            } else if let Some(s) = side(h.fore_arm) {
                let pitch = style.arm_swing_gain * leg_pitch[1 - s];
                local[j] = DQuat::from_rotation_x(-(elbow_bend + 0.5 * pitch.max(0.0)));
                None
            } else {
                None
            };
            if let Some(r) = world_rot {
                local[j] = (parent_rot.inverse() * r).normalize();
            }
            world[j] = (pos, (parent_rot * local[j]).normalize());
        }
        let clamped_count = legs.iter().filter(|l| l.3).count() as u32;
        RefPose {
            local,
            world,
            legs,
            clamped_count,
            root: com,
            neck_tie,
        }
    }
}

/// Sign-insensitive distance between two unit quaternions.
fn quat_distance(a: DQuat, b: DQuat) -> f64 {
    let (a, b) = (
        DVec3::new(a.x, a.y, a.z).extend(a.w),
        DVec3::new(b.x, b.y, b.z).extend(b.w),
    );
    (a - b).length().min((a + b).length())
}

/// Largest differences seen, for the report printed by the test.
#[derive(Default, Debug)]
struct Worst {
    translation_m: f64,
    rotation: f64,
    ik: f64,
    poses: usize,
    clamped_legs: usize,
    /// Poses whose neck is a tie (not compared from the neck up).
    neck_ties: usize,
}

/// Poses `frame` with both implementations and checks them against each other.
fn check(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    what: &str,
    worst: &mut Worst,
) {
    // A character that is down is posed by fall_pose.rs (tests/fall_pose.rs), which this
    // reference does not implement.
    if frame.controller.state.is_down() {
        return;
    }
    let expected = reference::pose(skeleton, frame, style);
    let got = pose_from_frame(skeleton, frame, style).unwrap_or_else(|e| panic!("{what}: {e}"));
    // pose_into into a buffer that held another frame must give the same pose.
    let mut reused =
        pose_from_frame(skeleton, &standing_frame(0.9), &PoseStyle::default()).unwrap();
    pose_into(skeleton, frame, style, &mut reused).unwrap();
    assert_eq!(
        reused, got,
        "{what}: pose_into differs from pose_from_frame"
    );

    let n = skeleton.joint_count();
    assert_eq!(got.world.len(), n, "{what}");
    assert_eq!(got.local_rotations.len(), n, "{what}");
    assert!(
        got.root_translation_world_m.distance(expected.root) < 1.0e-9,
        "{what}: root {} {}",
        got.root_translation_world_m,
        expected.root
    );
    for j in 0..n {
        let name = &skeleton.names()[j];
        let dt = got.world[j].translation_m.distance(expected.world[j].0);
        let dr = quat_distance(got.world[j].rotation, expected.world[j].1);
        let dl = quat_distance(got.local_rotations[j], expected.local[j]);
        // Either halfway rotation is the neck of a tie, and what hangs on it follows.
        let on_neck = |mut k: usize| loop {
            if k == skeleton.humanoid_joints().neck {
                break true;
            }
            match skeleton.parents()[k] {
                Some(p) => k = p,
                None => break false,
            }
        };
        if expected.neck_tie && on_neck(j) {
            continue;
        }
        assert!(
            dt <= 1e-9,
            "{what}: joint {name} translation off by {dt:e} m"
        );
        assert!(
            dr <= 1e-9,
            "{what}: joint {name} world rotation off by {dr:e}"
        );
        assert!(
            dl <= 1e-9,
            "{what}: joint {name} local rotation off by {dl:e}"
        );
        assert!(
            (got.world[j].rotation.length() - 1.0).abs() < 1e-12,
            "{what}: {name} unit"
        );
        worst.translation_m = worst.translation_m.max(dt);
        worst.rotation = worst.rotation.max(dr.max(dl));
    }
    for s in 0..2 {
        let (target, reach, knee, clamped) = expected.legs[s];
        let leg = got.legs[s];
        let d = [
            leg.ankle_target_world_m.distance(target),
            (leg.reach_error_m - reach).abs(),
            (leg.knee_interior_angle_rad - knee).abs(),
        ];
        for (k, v) in d.iter().enumerate() {
            assert!(*v <= 1e-9, "{what}: leg {s} report field {k} off by {v:e}");
            worst.ik = worst.ik.max(*v);
        }
        assert_eq!(leg.clamped, clamped, "{what}: leg {s} clamped");
    }
    assert_eq!(got.ik_clamped_count, expected.clamped_count, "{what}");
    worst.poses += 1;
    worst.neck_ties += usize::from(expected.neck_tie);
    worst.clamped_legs += expected.clamped_count as usize;
}

fn foot(pos: DVec3) -> FootFrame {
    FootFrame {
        pos_world: pos,
        hip_pos_world: DVec3::ZERO,
        contact: FootContact::Stance,
        slipping: false,
        support: SupportBody::Ground,
        surface_normal: DVec3::Y,
        yaw_rad: 0.0,
        leg_length_m: 1.0,
        impulse_n_s: DVec3::ZERO,
    }
}

fn standing_frame(com_y: f64) -> CharacterFrame {
    CharacterFrame {
        time_s: 0.0,
        com_pos_world: DVec3::new(0.0, com_y, 0.0),
        com_vel_world: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        ang_vel_world: DVec3::ZERO,
        feet: [
            foot(DVec3::new(0.1, 0.0, 0.0)),
            foot(DVec3::new(-0.1, 0.0, 0.0)),
        ],
        phase: GaitPhase::Standing,
        gait: footwork_core::Gait::Standing,
        heading_rad: 0.0,
        leg_rest_length_m: 1.0,
        steps: 0,
        slips: 0,
        fall_time_s: None,
        controller: Default::default(),
        governed: Default::default(),
    }
}

/// One character in `params`, commanded by `command`, stepped `steps` times; a frame every
/// `every` steps (and the first `dense` steps all), after `setup` (pushes) ran.
fn simulate(
    params: WorldParams,
    init: CharacterInit,
    command: Command,
    steps: u64,
    every: u64,
    setup: impl FnOnce(&mut World, usize),
) -> Vec<CharacterFrame> {
    let mut world = World::new(params).unwrap();
    let id = world
        .add_character(CharacterParams::default(), init)
        .unwrap();
    world.set_command(id, command).unwrap();
    setup(&mut world, id);
    let mut frames = vec![world.frame(id).unwrap()];
    for k in 1..=steps {
        if world.step().is_err() {
            break;
        }
        if k % every == 0 || k < 8 {
            frames.push(world.frame(id).unwrap());
        }
    }
    frames
}

fn walk_z(speed: f64) -> Command {
    Command::Velocity {
        velocity_mps: DVec3::new(0.0, 0.0, speed),
    }
}

/// Frames of the simulated scenes, each with its name.
fn simulated_frames() -> Vec<(&'static str, CharacterFrame)> {
    let mut out = Vec::new();
    let mut add = |name: &'static str, frames: Vec<CharacterFrame>| {
        out.extend(frames.into_iter().map(|f| (name, f)));
    };
    // Running on flat ground, and speeding up through the walk-run transition (the pose's
    // running blend).
    add(
        "run",
        simulate(
            WorldParams::default(),
            CharacterInit::default(),
            walk_z(3.0),
            400,
            5,
            |_, _| {},
        ),
    );
    add(
        "transition",
        simulate(
            WorldParams::default(),
            CharacterInit::default(),
            walk_z(2.2),
            400,
            2,
            |_, _| {},
        ),
    );
    // Walking on flat ground.
    add(
        "walk",
        simulate(
            WorldParams::default(),
            CharacterInit::default(),
            walk_z(1.3),
            400,
            5,
            |_, _| {},
        ),
    );
    // Turning through every heading (facing -Z included) on a square path.
    let square = [(0.0, 3.0), (3.0, 3.0), (3.0, 0.0), (0.0, 0.0), (0.0, 2.0)];
    add(
        "path",
        simulate(
            WorldParams::default(),
            CharacterInit::default(),
            Command::Path {
                waypoints: square.iter().map(|&(x, z)| DVec3::new(x, 0.0, z)).collect(),
                speed_mps: 1.0,
                goal_radius_m: 0.2,
            },
            1500,
            7,
            |_, _| {},
        ),
    );
    // Standing, then pushed sideways hard.
    add(
        "pushed",
        simulate(
            WorldParams::default(),
            CharacterInit {
                leg_length_fraction: 0.85,
                ..CharacterInit::default()
            },
            Command::Stand,
            300,
            3,
            |w, id| {
                w.add_push(
                    id,
                    Push {
                        force_n: DVec3::new(250.0, 0.0, 80.0),
                        start_s: 0.5,
                        duration_s: 0.1,
                        point_body_m: DVec3::new(0.0, 0.2, 0.0),
                    },
                )
                .unwrap()
            },
        ),
    );
    // Up and down stairs.
    let stairs = Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Stairs {
                start_xz: DVec2::new(0.0, 1.0),
                heading_rad: 0.0,
                rise_m: 0.15,
                run_m: 0.35,
                steps_up: 4,
                top_length_m: 1.0,
                steps_down: 4,
            },
        ],
    };
    add(
        "stairs",
        simulate(
            WorldParams {
                terrain: stairs,
                ..WorldParams::default()
            },
            CharacterInit::default(),
            walk_z(1.0),
            600,
            4,
            |_, _| {},
        ),
    );
    // Across the sprung-plank bridge.
    let bridge = BridgeParams::default();
    add(
        "bridge",
        simulate(
            WorldParams {
                terrain: bridge.ravine_terrain(2.0, 4.0, 6.0),
                bridge: Some(bridge),
                ..WorldParams::default()
            },
            CharacterInit {
                position_xz: DVec2::new(0.0, 0.5),
                ..CharacterInit::default()
            },
            walk_z(0.8),
            700,
            5,
            |_, _| {},
        ),
    );
    // Thrown: in flight and spinning, then landing (or falling).
    add(
        "flying",
        simulate(
            WorldParams::default(),
            CharacterInit {
                drop_height_m: 0.8,
                velocity_mps: DVec3::new(1.5, 2.0, -1.0),
                angular_velocity_rps: DVec3::new(3.0, 5.0, -4.0),
                heading_rad: 2.5,
                ..CharacterInit::default()
            },
            Command::Stand,
            200,
            2,
            |_, _| {},
        ),
    );
    // Knocked over: a push no step recovers from, then lying fallen.
    add(
        "fallen",
        simulate(
            WorldParams::default(),
            CharacterInit::default(),
            walk_z(1.0),
            500,
            5,
            |w, id| {
                w.add_push(
                    id,
                    Push {
                        force_n: DVec3::new(0.0, 0.0, -3000.0),
                        start_s: 1.0,
                        duration_s: 0.2,
                        point_body_m: DVec3::new(0.0, 0.4, 0.0),
                    },
                )
                .unwrap()
            },
        ),
    );
    out
}

/// Small deterministic generator (xorshift64*), so the synthetic frames never change.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn vec(&mut self, r: f64) -> DVec3 {
        DVec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }
}

/// Frames no simulation is asked for: random orientations and feet, and degenerate cases.
fn synthetic_frames() -> Vec<(&'static str, CharacterFrame)> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut out = Vec::new();
    // Random bodies, feet anywhere near them (reachable or not), tilted normals, any yaw.
    for k in 0..400 {
        let mut f = standing_frame(rng.range(0.3, 1.5));
        f.com_pos_world += rng.vec(3.0);
        f.orientation = if k % 4 == 0 {
            // Mostly upright, as when walking.
            DQuat::from_rotation_y(rng.range(-4.0, 4.0))
                * DQuat::from_rotation_x(rng.range(-0.4, 0.4))
        } else {
            DQuat::from_xyzw(
                rng.range(-1., 1.),
                rng.range(-1., 1.),
                rng.range(-1., 1.),
                rng.range(-1., 1.),
            )
        };
        if k % 7 == 0 {
            // Not normalised: the pose normalises it.
            f.orientation *= 2.5;
        }
        f.heading_rad = rng.range(-7.0, 7.0);
        for s in 0..2 {
            let reach = if k % 3 == 0 { 1.6 } else { 0.7 };
            f.feet[s].pos_world = f.com_pos_world + DVec3::new(0.0, -0.75, 0.0) + rng.vec(reach);
            f.feet[s].surface_normal = if k % 5 == 0 {
                rng.vec(1.0)
            } else {
                DVec3::new(rng.range(-0.4, 0.4), 1.0, rng.range(-0.4, 0.4))
            };
            f.feet[s].yaw_rad = rng.range(-7.0, 7.0);
        }
        out.push(("random", f));
    }
    // Special orientations: facing -Z exactly (yaw pi), upside down, lying, forward vertical.
    let specials = [
        DQuat::from_rotation_y(core::f64::consts::PI),
        DQuat::from_rotation_y(-core::f64::consts::PI),
        DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0),
        DQuat::from_xyzw(0.0, -1.0, 0.0, 0.0),
        DQuat::from_rotation_y(core::f64::consts::PI - 1e-9),
        DQuat::from_rotation_y(-core::f64::consts::PI + 1e-7),
        DQuat::from_rotation_x(core::f64::consts::PI),
        DQuat::from_rotation_x(core::f64::consts::FRAC_PI_2),
        DQuat::from_rotation_x(-core::f64::consts::FRAC_PI_2),
        DQuat::from_rotation_z(core::f64::consts::FRAC_PI_2),
        DQuat::from_rotation_y(0.7) * DQuat::from_rotation_x(core::f64::consts::FRAC_PI_2),
        DQuat::from_rotation_y(1e-12),
        -DQuat::IDENTITY,
    ];
    for (i, q) in specials.iter().enumerate() {
        let mut f = standing_frame(0.95);
        f.orientation = *q;
        f.heading_rad = 0.3 * i as f64;
        f.time_s = i as f64;
        out.push(("special orientation", f));
    }
    // Feet: on the hip joint, straight below it, at full reach, beyond it, folded, and
    // surface normals along the toe, horizontal, downward, zero.
    let hip = [DVec3::new(0.1, 0.95, 0.0), DVec3::new(-0.1, 0.95, 0.0)];
    let sole = 0.07;
    let feet_cases: [(DVec3, DVec3, f64); 12] = [
        (hip[0] - DVec3::Y * sole, DVec3::Y, 0.0),
        (hip[0] + DVec3::new(0.0, -0.95 - sole, 0.0), DVec3::Y, 0.0),
        (
            hip[0] + DVec3::new(0.0, -0.95 * 0.999999 - sole, 0.0),
            DVec3::Y,
            0.0,
        ),
        (hip[0] + DVec3::new(0.0, -2.0, 0.5), DVec3::Y, 1.0),
        (hip[0] + DVec3::new(0.0, -0.05, 0.0), DVec3::Y, 0.0),
        (hip[0] + DVec3::new(0.0, -0.012 - sole, 0.0), DVec3::Y, 0.0),
        (DVec3::new(0.1, 0.0, 0.2), DVec3::Z, 0.0),
        (DVec3::new(0.1, 0.0, 0.2), DVec3::NEG_Z, 0.0),
        (DVec3::new(0.1, 0.0, 0.2), DVec3::X, 0.0),
        (DVec3::new(0.1, 0.0, 0.2), DVec3::NEG_Y, 2.0),
        (DVec3::new(0.1, 0.0, 0.2), DVec3::ZERO, -2.0),
        (DVec3::new(0.1, 0.1, 0.1), DVec3::new(0.0, 1e-300, 0.0), 4.0),
    ];
    for (pos, normal, yaw) in feet_cases {
        for s in 0..2 {
            let mut f = standing_frame(0.95);
            f.feet[s].pos_world = pos * DVec3::new(if s == 0 { 1.0 } else { -1.0 }, 1.0, 1.0);
            f.feet[s].surface_normal = normal;
            f.feet[s].yaw_rad = yaw;
            out.push(("special foot", f));
        }
    }
    // Both feet far forward and behind (large leg pitches, the arms swing hard).
    for z in [-1.5, -0.6, 0.6, 1.5] {
        let mut f = standing_frame(0.9);
        f.feet[0].pos_world.z = z;
        f.feet[1].pos_world.z = -z;
        f.feet[1].pos_world.y = 0.8;
        out.push(("big swing", f));
    }
    out
}

fn styles() -> Vec<PoseStyle> {
    vec![
        PoseStyle::default(),
        PoseStyle {
            arm_swing_gain: 0.0,
            elbow_bend_rad: 0.0,
            running_elbow_bend_rad: 0.0,
            trunk_lean_scale: 0.0,
            arm_abduction_rad: 0.0,
            head_level_weight: 0.0,
        },
        PoseStyle {
            arm_swing_gain: 1.7,
            elbow_bend_rad: 0.6,
            running_elbow_bend_rad: 1.2,
            trunk_lean_scale: 0.5,
            arm_abduction_rad: -0.3,
            head_level_weight: 0.5,
        },
        PoseStyle {
            arm_swing_gain: -3.5,
            elbow_bend_rad: -2.0,
            running_elbow_bend_rad: -1.0,
            trunk_lean_scale: -2.0,
            arm_abduction_rad: 4.0,
            head_level_weight: 2.0,
        },
        PoseStyle {
            arm_swing_gain: 6.0,
            elbow_bend_rad: 3.0,
            running_elbow_bend_rad: 2.5,
            trunk_lean_scale: 3.0,
            arm_abduction_rad: 0.08,
            head_level_weight: 0.999,
        },
    ]
}

/// A humanoid that is not the default one: slanted and unequal leg bones, legs listed before
/// the spine (other joint indices), and extra joints the pose does not drive.
fn custom_skeleton() -> Skeleton {
    let mut raw = RawSkeleton::humanoid(0.9);
    let extra = |name: &str, offset: [f64; 3]| RawJoint {
        name: name.to_string(),
        offset_m: offset,
        display_radius_m: 0.02,
        end_site_m: None,
        children: Vec::new(),
    };
    // Hips' children: [Spine, LeftUpLeg, RightUpLeg] -> [RightUpLeg, Tail, Spine, LeftUpLeg].
    let mut children = std::mem::take(&mut raw.root.children);
    let right = children.pop().unwrap();
    let left = children.pop().unwrap();
    let mut spine = children.pop().unwrap();
    let mut left = left;
    // Left thigh slanted forward and out, shin longer than the thigh and slanted back.
    left.children[0].offset_m = [0.03, -0.40, 0.05];
    left.children[0].children[0].offset_m = [-0.01, -0.47, -0.04];
    let mut right = right;
    // Right shin shorter than its thigh; an extra joint on the knee.
    right.children[0].children[0].offset_m = [0.0, -0.33, 0.0];
    right.children[0]
        .children
        .push(extra("RightKneePad", [0.0, 0.0, 0.06]));
    // An extra joint on the head and on the left hand.
    spine.children[0].children[0].children[0]
        .children
        .push(extra("Jaw", [0.0, -0.03, 0.05]));
    spine.children[0].children[1].children[0].children[0].children[0]
        .children
        .push(extra("LeftThumb", [0.02, -0.04, 0.02]));
    raw.root.children = vec![right, extra("Tail", [0.0, -0.05, -0.1]), spine, left];
    Skeleton::build(&raw).unwrap()
}

#[test]
fn the_pose_matches_the_reference_implementation() {
    let skeletons = [
        ("humanoid 1 m", Skeleton::humanoid(1.0).unwrap()),
        ("humanoid 0.83 m", Skeleton::humanoid(0.83).unwrap()),
        ("custom", custom_skeleton()),
    ];
    let sim = simulated_frames();
    let synthetic = synthetic_frames();
    // Not vacuous: the simulations reach the states they are named after.
    let names: Vec<&str> = sim.iter().map(|(n, _)| *n).collect();
    for scene in [
        "walk",
        "run",
        "transition",
        "path",
        "pushed",
        "stairs",
        "bridge",
        "flying",
        "fallen",
    ] {
        assert!(
            names.iter().filter(|&&n| n == scene).count() > 20,
            "{scene}"
        );
    }
    assert!(sim
        .iter()
        .any(|(n, f)| *n == "fallen" && f.fall_time_s.is_some()));
    assert!(sim
        .iter()
        .any(|(n, f)| *n == "run" && f.gait == footwork_core::Gait::Running));
    // Some frames lie inside the walk-run blend's band (Froude 0.40-0.46).
    assert!(sim.iter().any(|(n, f)| {
        let v = f.com_vel_world;
        let froude = (v.x * v.x + v.z * v.z) / (footwork_core::GRAVITY_MPS2 * f.leg_rest_length_m);
        *n == "transition" && (0.41..0.45).contains(&froude)
    }));
    assert!(sim
        .iter()
        .any(|(n, f)| *n == "flying" && f.phase == GaitPhase::Flight));
    assert!(sim
        .iter()
        .any(|(n, f)| *n == "path" && (f.orientation * DVec3::Z).z < -0.9));

    let mut worst = Worst::default();
    for (sk_name, skeleton) in &skeletons {
        for (k, style) in styles().iter().enumerate() {
            for (name, frame) in sim.iter().chain(&synthetic) {
                let what = format!("{sk_name}, style {k}, {name} frame at {} s", frame.time_s);
                check(skeleton, frame, style, &what, &mut worst);
            }
        }
    }
    // The synthetic feet do leave the reach of the legs.
    assert!(worst.clamped_legs > 1000, "{worst:?}");
    // Ties are the rare exact case they are named for.
    assert!(worst.neck_ties * 1000 < worst.poses, "{worst:?}");
    println!("largest differences from the reference: {worst:?}");
}
