//! A full-body pose from one [`CharacterFrame`] of the core: stateless, so a viewer can pose
//! any frame in any order.
//!
//! - Pelvis (`Hips`): at the CoM, rotated by the body orientation (the core's hips sit at CoM
//!   height, offset sideways).
//! - Legs: analytic two-bone IK ([`TwoBoneIkJob`]) from each hip joint to an ankle target
//!   above the core's foot contact point; the knee bends toward the foot's forward, so a leg
//!   shorter than rest shows as a bent knee. Unreachable targets are clamped and reported.
//! - Feet: sole aligned to the surface normal, toe along the foot's yaw (swing feet as the
//!   core gives them; it already lifts them).
//! - Torso: `Spine` and `Chest` follow the pelvis (the body orientation).
//! - Arms: each upper arm pitches against the opposite leg, elbows bend a little.
//! - Head: kept level (body yaw only), the neck halfway between chest and head.
//!
//! Every output transform is world space (the model space of the character is the world).

use std::fmt;

use footfall_core::CharacterFrame;
use glam::{DMat3, DQuat, DVec3};

use crate::ik::{perpendicular_toward, IkError, TwoBoneIkJob};
use crate::skeleton::Skeleton;

/// Style of the parts of the pose the simulation does not determine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseStyle {
    /// Upper-arm pitch per radian of the opposite leg's pitch (foot ahead of the hip),
    /// non-dimensional; 0 keeps the arms still.
    pub arm_swing_gain: f64,
    /// Elbow bend with the arm hanging, rad.
    pub elbow_bend_rad: f64,
    /// Arms held out from the sides, rad.
    pub arm_abduction_rad: f64,
    /// 1 keeps the head level (body yaw only), 0 lets it follow the chest; in [0, 1].
    pub head_level_weight: f64,
}

impl Default for PoseStyle {
    fn default() -> Self {
        Self {
            arm_swing_gain: 0.8,
            elbow_bend_rad: 0.25,
            arm_abduction_rad: 0.08,
            head_level_weight: 1.0,
        }
    }
}

/// A joint's transform: rotation then translation (a point p maps to `rotation * p +
/// translation_m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTransform {
    /// Joint origin, world space, m.
    pub translation_m: DVec3,
    /// Joint orientation, joint-local to world (unit quaternion).
    pub rotation: DQuat,
}

/// What the leg IK of one side did this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegIkReport {
    /// Where the ankle was asked to go (above the core's foot contact point), world, m.
    pub ankle_target_world_m: DVec3,
    /// Distance between the ankle reached and its target, m (0 unless clamped).
    pub reach_error_m: f64,
    /// Interior knee angle, rad: pi for a straight leg.
    pub knee_interior_angle_rad: f64,
    /// The target was out of reach and was clamped.
    pub clamped: bool,
}

/// A pose of every joint of a [`Skeleton`] (arrays indexed by joint).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Each joint's rotation in its parent's local space (the root's: in world space).
    pub local_rotations: Vec<DQuat>,
    /// The root joint's position, world space, m.
    pub root_translation_world_m: DVec3,
    /// Each joint's transform in world space.
    pub world: Vec<JointTransform>,
    /// Leg IK reports, [left, right].
    pub legs: [LegIkReport; 2],
    /// Number of legs (0, 1 or 2) whose IK target was out of reach this frame.
    pub ik_clamped_count: u32,
}

/// Why a frame could not be posed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseError {
    /// A field of the frame is NaN or infinite, or the orientation is a zero quaternion.
    NonFiniteFrame(&'static str),
    /// The leg IK rejected its inputs (only possible for non-finite data).
    Ik(IkError),
}

impl fmt::Display for PoseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PoseError::NonFiniteFrame(field) => write!(f, "frame field {field} is not finite"),
            PoseError::Ik(e) => write!(f, "leg IK: {e}"),
        }
    }
}

impl std::error::Error for PoseError {}

impl From<IkError> for PoseError {
    fn from(e: IkError) -> Self {
        PoseError::Ik(e)
    }
}

/// Orthonormal, right-handed frame with `aim` as the first axis and `pole` (made
/// perpendicular) as the second.
fn aim_frame(aim: DVec3, pole: DVec3) -> DMat3 {
    let a = aim.normalize_or(DVec3::NEG_Y);
    let p = perpendicular_toward(a, pole);
    DMat3::from_cols(a, p, a.cross(p))
}

/// Rotation taking a bone from its rest direction `rest_aim` (rest pole: forward, +Z) to
/// `aim` with its pole toward `pole`.
fn bone_rotation(rest_aim: DVec3, aim: DVec3, pole: DVec3) -> DQuat {
    let rest = aim_frame(rest_aim, DVec3::Z);
    let target = aim_frame(aim, pole);
    DQuat::from_mat3(&(target * rest.transpose())).normalize()
}

/// Foot orientation: sole normal `up`, toe toward heading `yaw_rad` (0 = +Z) made tangent.
fn foot_rotation(up: DVec3, yaw_rad: f64) -> DQuat {
    let n = up.normalize_or(DVec3::Y);
    let toe = perpendicular_toward(n, DVec3::new(libm::sin(yaw_rad), 0.0, libm::cos(yaw_rad)));
    DQuat::from_mat3(&DMat3::from_cols(n.cross(toe), n, toe)).normalize()
}

/// Heading (rad about +Y, 0 = +Z) of the body's forward axis; `fallback_rad` when the body
/// points straight up or down.
fn body_yaw_rad(orientation: DQuat, fallback_rad: f64) -> f64 {
    let fwd = orientation * DVec3::Z;
    if fwd.x * fwd.x + fwd.z * fwd.z > 1.0e-12 {
        libm::atan2(fwd.x, fwd.z)
    } else {
        fallback_rad
    }
}

fn check_frame(frame: &CharacterFrame) -> Result<DQuat, PoseError> {
    let bad = PoseError::NonFiniteFrame;
    if !frame.com_pos_world.is_finite() {
        return Err(bad("com_pos_world"));
    }
    let q = frame.orientation;
    if !q.is_finite() || q.length_squared() < 1.0e-12 {
        return Err(bad("orientation"));
    }
    if !frame.heading_rad.is_finite() {
        return Err(bad("heading_rad"));
    }
    for foot in &frame.feet {
        if !foot.pos_world.is_finite() {
            return Err(bad("feet.pos_world"));
        }
        if !foot.surface_normal.is_finite() {
            return Err(bad("feet.surface_normal"));
        }
        if !foot.yaw_rad.is_finite() {
            return Err(bad("feet.yaw_rad"));
        }
    }
    Ok(q.normalize())
}

/// Poses `skeleton` for one frame of the core. Stateless and deterministic: the same frame
/// gives bit-identical poses. Non-finite frames are a [`PoseError`]; IK never yields NaN.
pub fn pose_from_frame(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
) -> Result<Pose, PoseError> {
    let mut pose = Pose {
        local_rotations: Vec::new(),
        root_translation_world_m: DVec3::ZERO,
        world: Vec::new(),
        legs: [LegIkReport {
            ankle_target_world_m: DVec3::ZERO,
            reach_error_m: 0.0,
            knee_interior_angle_rad: core::f64::consts::PI,
            clamped: false,
        }; 2],
        ik_clamped_count: 0,
    };
    pose_into(skeleton, frame, style, &mut pose)?;
    Ok(pose)
}

/// [`pose_from_frame`] into an existing pose, reusing its buffers: no allocation once the
/// pose has held this skeleton (for hosts that pose every frame). On error the pose's joint
/// lists are left empty.
pub fn pose_into(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    let body = check_frame(frame)?;
    let h = *skeleton.humanoid_joints();
    let n = skeleton.joint_count();
    let offsets = skeleton.rest_offsets_m();
    let parents = skeleton.parents();

    // Foot orientations and ankle targets: the sole point under the ankle sits on the
    // core's contact point.
    let foot_rot =
        [0, 1].map(|s| foot_rotation(frame.feet[s].surface_normal, frame.feet[s].yaw_rad));
    let ankle_target = [0, 1]
        .map(|s| frame.feet[s].pos_world - foot_rot[s] * skeleton.sole_offset_foot_local_m(s));

    // Leg pitch in the body frame (foot ahead of the hip > 0), for the arm swing.
    let hip_body = [0, 1].map(|s| offsets[h.up_leg[s]]);
    let leg_pitch = [0, 1].map(|s| {
        let rel = body.inverse() * (frame.feet[s].pos_world - frame.com_pos_world) - hip_body[s];
        libm::atan2(rel.z, (-rel.y).max(1.0e-6))
    });

    // The level head: body yaw only, blended toward the chest by the style weight.
    let level = DQuat::from_rotation_y(body_yaw_rad(body, frame.heading_rad));
    let head_world = body.slerp(level, style.head_level_weight.clamp(0.0, 1.0));
    let neck_world = body.slerp(head_world, 0.5);

    let mut local = core::mem::take(&mut pose.local_rotations);
    local.clear();
    local.resize(n, DQuat::IDENTITY);
    let mut world = core::mem::take(&mut pose.world);
    world.clear();
    world.resize(
        n,
        JointTransform {
            translation_m: frame.com_pos_world,
            rotation: body,
        },
    );
    let mut legs = [LegIkReport {
        ankle_target_world_m: DVec3::ZERO,
        reach_error_m: 0.0,
        knee_interior_angle_rad: core::f64::consts::PI,
        clamped: false,
    }; 2];
    let mut knee_and_ankle = [(DVec3::ZERO, DVec3::ZERO, DVec3::Z); 2];

    // Forward kinematics in depth-first order: each joint's parent is already posed, so a
    // joint whose world rotation is prescribed gets local = parent^-1 * world.
    for j in 0..n {
        let (parent_pos, parent_rot) = match parents[j] {
            Some(p) => (world[p].translation_m, world[p].rotation),
            None => (frame.com_pos_world, DQuat::IDENTITY),
        };
        let pos = if parents[j].is_some() {
            parent_pos + parent_rot * offsets[j]
        } else {
            frame.com_pos_world
        };
        let side = |joints: [usize; 2]| joints.iter().position(|&k| k == j);
        let world_rot: Option<DQuat> = if j == h.hips {
            Some(body)
        } else if j == h.neck {
            Some(neck_world)
        } else if j == h.head {
            Some(head_world)
        } else if let Some(s) = side(h.up_leg) {
            // Leg IK from this hip joint to the ankle target, knee toward the toes.
            let pole = foot_rot[s] * DVec3::Z;
            let ik = TwoBoneIkJob {
                start_pos_world_m: pos,
                target_pos_world_m: ankle_target[s],
                pole_dir_world: pole,
                upper_length_m: offsets[h.leg[s]].length(),
                lower_length_m: offsets[h.foot[s]].length(),
            }
            .run()?;
            legs[s] = LegIkReport {
                ankle_target_world_m: ankle_target[s],
                reach_error_m: (ik.end_pos_world_m - ankle_target[s]).length(),
                knee_interior_angle_rad: ik.mid_interior_angle_rad,
                clamped: ik.clamped,
            };
            knee_and_ankle[s] = (ik.mid_pos_world_m, ik.end_pos_world_m, ik.bend_dir_world);
            Some(bone_rotation(
                offsets[h.leg[s]],
                ik.mid_pos_world_m - pos,
                ik.bend_dir_world,
            ))
        } else if let Some(s) = side(h.leg) {
            // Shin from the knee to the ankle reached, in the same bend plane.
            let (knee, ankle, bend) = knee_and_ankle[s];
            Some(bone_rotation(offsets[h.foot[s]], ankle - knee, bend))
        } else if let Some(s) = side(h.foot) {
            Some(foot_rot[s])
        } else if let Some(s) = side(h.arm) {
            // Upper arm swings against the opposite leg, held slightly out.
            let out = if s == 0 { 1.0 } else { -1.0 } * style.arm_abduction_rad;
            let pitch = style.arm_swing_gain * leg_pitch[1 - s];
            local[j] = DQuat::from_rotation_z(out) * DQuat::from_rotation_x(-pitch);
            None
        } else if let Some(s) = side(h.fore_arm) {
            // Elbow bends more as the arm swings forward.
            let pitch = style.arm_swing_gain * leg_pitch[1 - s];
            local[j] = DQuat::from_rotation_x(-(style.elbow_bend_rad + 0.5 * pitch.max(0.0)));
            None
        } else {
            None
        };
        if let Some(r) = world_rot {
            local[j] = (parent_rot.inverse() * r).normalize();
        }
        world[j] = JointTransform {
            translation_m: pos,
            rotation: (parent_rot * local[j]).normalize(),
        };
    }
    let ik_clamped_count = legs.iter().filter(|l| l.clamped).count() as u32;
    *pose = Pose {
        local_rotations: local,
        root_translation_world_m: frame.com_pos_world,
        world,
        legs,
        ik_clamped_count,
    };
    Ok(())
}

impl Pose {
    /// World-space 4x4 matrix of each joint, column-major f32 (three.js `Matrix4.fromArray`,
    /// WebGL uniforms).
    pub fn world_matrices_f32(&self) -> Vec<[f32; 16]> {
        self.world
            .iter()
            .map(|t| {
                glam::DMat4::from_rotation_translation(t.rotation, t.translation_m)
                    .as_mat4()
                    .to_cols_array()
            })
            .collect()
    }

    /// World position of the sole point under the ankle of side 0 = left, 1 = right, m:
    /// where the pose puts the core's foot contact point.
    pub fn sole_world_m(&self, skeleton: &Skeleton, side: usize) -> DVec3 {
        let foot = &self.world[skeleton.humanoid_joints().foot[side & 1]];
        foot.translation_m + foot.rotation * skeleton.sole_offset_foot_local_m(side)
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn pose_into_matches_pose_from_frame_and_reuses_its_buffers() {
        let (skeleton, frame) = (Skeleton::humanoid(1.0).unwrap(), standing_frame(0.95));
        let style = PoseStyle::default();
        let fresh = pose_from_frame(&skeleton, &frame, &style).unwrap();
        let mut reused = pose_from_frame(&skeleton, &frame, &style).unwrap();
        let (a, b) = (reused.local_rotations.as_ptr(), reused.world.as_ptr());
        pose_into(&skeleton, &frame, &style, &mut reused).unwrap();
        assert_eq!(reused.local_rotations, fresh.local_rotations);
        assert_eq!(reused.world, fresh.world);
        assert_eq!(reused.local_rotations.as_ptr(), a, "no new allocation");
        assert_eq!(reused.world.as_ptr(), b, "no new allocation");
    }
    use super::*;
    use footfall_core::{FootContact, FootFrame, GaitPhase, SupportBody};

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

    pub(crate) fn standing_frame(com_y: f64) -> CharacterFrame {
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
            heading_rad: 0.0,
            leg_rest_length_m: 1.0,
            steps: 0,
            slips: 0,
            fall_time_s: None,
        }
    }

    fn knee_angle(skeleton: &Skeleton, pose: &Pose, s: usize) -> f64 {
        let h = skeleton.humanoid_joints();
        let hip = pose.world[h.up_leg[s]].translation_m;
        let knee = pose.world[h.leg[s]].translation_m;
        let ankle = pose.world[h.foot[s]].translation_m;
        let (a, b) = (hip - knee, ankle - knee);
        libm::acos((a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0))
    }

    #[test]
    fn foot_at_nine_tenths_of_the_leg_bends_the_knee_by_the_law_of_cosines() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let (u, l) = (skeleton.thigh_length_m(0), skeleton.shin_length_m(0));
        let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
        // Hip-to-ankle distance 0.9 (u + l), straight below the hip.
        let d = 0.9 * (u + l);
        let frame = standing_frame(d + ankle_h);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let expected = libm::acos((u * u + l * l - d * d) / (2.0 * u * l));
        for s in 0..2 {
            assert!(
                (knee_angle(&skeleton, &pose, s) - expected)
                    .abs()
                    .to_degrees()
                    < 0.1
            );
            assert!(
                pose.sole_world_m(&skeleton, s)
                    .distance(frame.feet[s].pos_world)
                    < 1e-9
            );
            // The knee bends forward (+Z, the character faces +Z).
            assert!(
                pose.world[skeleton.humanoid_joints().leg[s]]
                    .translation_m
                    .z
                    > 0.05
            );
        }
        assert_eq!(pose.ik_clamped_count, 0);
    }

    #[test]
    fn a_shorter_leg_shows_as_a_more_bent_knee() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let tall = pose_from_frame(&skeleton, &standing_frame(1.0), &PoseStyle::default()).unwrap();
        let low = pose_from_frame(&skeleton, &standing_frame(0.8), &PoseStyle::default()).unwrap();
        assert!(knee_angle(&skeleton, &low, 0) < knee_angle(&skeleton, &tall, 0) - 0.3);
    }

    #[test]
    fn out_of_reach_feet_are_clamped_and_counted_without_nan() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let mut frame = standing_frame(3.0);
        // Right ankle target on the right hip joint: zero distance.
        let ankle_h = -skeleton.sole_offset_foot_local_m(1).y;
        frame.feet[1].pos_world = DVec3::new(-0.1, 3.0 - ankle_h, 0.0);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        assert_eq!(pose.ik_clamped_count, 2);
        assert!(pose.legs[0].clamped && pose.legs[0].reach_error_m > 1.0);
        assert!(pose
            .world
            .iter()
            .all(|t| t.translation_m.is_finite() && t.rotation.is_finite()));
    }

    #[test]
    fn feet_follow_the_surface_normal_and_yaw_and_the_head_stays_level() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let mut frame = standing_frame(0.97);
        let normal = DVec3::new(0.0, 1.0, -0.2).normalize();
        frame.feet[0].surface_normal = normal;
        frame.feet[0].yaw_rad = 0.3;
        frame.orientation = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(0.2);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let foot = pose.world[h.foot[0]].rotation;
        assert!((foot * DVec3::Y).distance(normal) < 1e-9);
        let toe = foot * DVec3::Z;
        assert!(toe.dot(normal).abs() < 1e-9);
        assert!((libm::atan2(toe.x, toe.z) - 0.3).abs() < 0.05);
        let head = pose.world[h.head].rotation;
        assert!((head * DVec3::Y).distance(DVec3::Y) < 1e-9);
        assert!(
            (pose.world[h.hips].rotation * DVec3::Y).distance(frame.orientation * DVec3::Y) < 1e-9
        );
    }

    #[test]
    fn arms_swing_against_the_legs() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let mut frame = standing_frame(0.95);
        frame.feet[0].pos_world.z = 0.3; // left foot ahead
        frame.feet[1].pos_world.z = -0.3; // right foot behind
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let hand_z = |s: usize| pose.world[h.hand[s]].translation_m.z;
        assert!(
            hand_z(1) > 0.05 && hand_z(0) < -0.05,
            "{} {}",
            hand_z(0),
            hand_z(1)
        );
    }

    #[test]
    fn non_finite_frames_are_errors() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let mut frame = standing_frame(1.0);
        frame.feet[1].pos_world.x = f64::NAN;
        assert_eq!(
            pose_from_frame(&skeleton, &frame, &PoseStyle::default()),
            Err(PoseError::NonFiniteFrame("feet.pos_world"))
        );
    }
}
