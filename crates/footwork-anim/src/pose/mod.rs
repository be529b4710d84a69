//! A full-body pose from one [`CharacterFrame`] of the core: stateless, so a viewer can pose
//! any frame in any order. (A character's frames in time order can be posed through a
//! [`crate::PoseHistory`], which carries the walk-run blend and the lift-off's ease from one
//! to the next; the exporters do.)
//!
//! - Pelvis (`Hips`): at the CoM, rotated by the body orientation leaned forward about its
//!   side axis (2 degrees walking, 9 running; the core's hips sit at CoM height, offset
//!   sideways, on that axis); over a running stance raised by a share of the core's stance
//!   leg's compression, a swinging foot with it (`stance_raise.rs`).
//! - Legs: analytic two-bone IK ([`TwoBoneIkJob`](crate::TwoBoneIkJob)) from each hip joint
//!   to an ankle target above the core's foot contact point, straightening softly over the
//!   last 0.2% of the reach; the knee bends toward the foot's forward, so a leg shorter than
//!   rest shows as a bent knee. Unreachable targets are clamped and reported.
//! - Feet: sole aligned to the surface normal, toe along the foot's yaw (a swinging foot's
//!   turned toward the heading over the swing, `swing_yaw.rs`), rolled by where the
//!   foot is (`foot_roll.rs`: toe up on the heel ahead of the hip, flat, heel up on the ball
//!   behind it, in stance and swing alike).
//! - Torso: `Spine` and `Chest` follow the pelvis.
//! - Arms: each upper arm pitches against the opposite leg; the elbows bend a little walking
//!   and to about 90 degrees running (blended by the speed, `gait_blend.rs`).
//! - Head: kept level (body yaw only), the neck halfway between chest and head.
//!
//! Every output transform is world space (the model space of the character is the world).
//!
//! The stages, one file each: the frame's numbers checked (`frame_check.rs`), the trunk
//! leaned (`trunk.rs`), the pelvis raised over a running stance (`stance_raise.rs`), the legs
//! placed, rolled and solved (`legs.rs`), the head and neck
//! (`trunk.rs`), the arms (`arms.rs`), every joint placed from its parent (`joint_pass.rs`),
//! and while down the fall pose (`fall_pose.rs`); the per-skeleton tables in `plan.rs`, the
//! quaternion arithmetic in `quat.rs`; given a terrain ([`crate::PoseHistory::on_terrain`]),
//! the legs stage fits the feet to it (`terrain_feet.rs`).
//!
//! Cost: what depends only on the skeleton (joint roles, rest offsets, bone lengths, the
//! legs' rest rotations and IK constants) is a table (`PosePlan`) built once with the skeleton.
//! Per frame the rotations are built algebraically (quaternions from orthonormal axes, half
//! angles from sines and cosines, single-axis products) and every joint is placed in one
//! pass in joint order, unrolled for the default humanoid's layout; the trigonometric calls
//! left are for angles the frame or style gives as angles (the feet's yaws, the legs'
//! pitches that swing the arms, the style's angles blended by the gait, the lean), the
//! foot's roll (the flat ankle's dorsiflexion, one more IK solve per leg, and its pitch),
//! the soft IK's exponential near full reach, the IK reports' knee angles, and (posed
//! through a history) the bound on a swinging knee's straightening. The
//! result is the same as the straightforward construction (matrices, slerps, axis-angle
//! rotations) up to rounding: `tests/pose_reference.rs` keeps that construction and checks
//! every joint against it to 1e-9.

use std::fmt;

use footwork_core::{CharacterFrame, FootContact, Terrain};
use glam::{DQuat, DVec3};

use crate::gait_blend::{moving_weight, running_weight};
use crate::ik::IkError;
use crate::skeleton::Skeleton;

mod arms;
mod frame_check;
mod joint_pass;
mod legs;
mod plan;
mod quat;
pub(crate) mod stance_raise;
mod terrain_feet;
mod trunk;

pub(crate) use plan::PosePlan;

/// Style of the parts of the pose the simulation does not determine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseStyle {
    /// Upper-arm pitch per radian of the opposite leg's pitch (foot ahead of the hip),
    /// non-dimensional; 0 keeps the arms still.
    pub arm_swing_gain: f64,
    /// Elbow bend with the arm hanging while walking, rad.
    pub elbow_bend_rad: f64,
    /// Elbow bend with the arm hanging while running, rad (blended with the walking bend
    /// over the walk-run transition).
    pub running_elbow_bend_rad: f64,
    /// Scale of the trunk's forward lean (2 degrees walking, 9 running, blended over the
    /// walk-run transition), non-dimensional; 0 keeps the trunk as the core's body.
    pub trunk_lean_scale: f64,
    /// Arms held out from the sides, rad.
    pub arm_abduction_rad: f64,
    /// 1 keeps the head level (body yaw only), 0 lets it follow the chest; in [0, 1].
    pub head_level_weight: f64,
}

impl Default for PoseStyle {
    fn default() -> Self {
        Self {
            arm_swing_gain: 0.8,
            elbow_bend_rad: 0.3,
            running_elbow_bend_rad: 1.45,
            trunk_lean_scale: 1.0,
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
    /// Where the pose puts the foot's contact point, world, m: the core's, but in the first
    /// moments of a swing posed by a [`crate::PoseHistory`], which eases out the core's jump
    /// at lift-off.
    pub contact_world_m: DVec3,
    /// The foot's roll, rad: > 0 the heel raised about the ball (late stance, early swing,
    /// and whenever the leg cannot reach the foot flat), < 0 the toe raised about the heel
    /// (terminal swing, heel strike); 0 for a flat foot. Posed on a terrain, a stance foot's
    /// pitch onto the ground around it is included.
    pub heel_rise_rad: f64,
    /// How far the foot is moved back along its toe from where the core's contact puts it, m:
    /// posed on a terrain, > 0 for a foot whose toe tip would reach into the riser ahead of its
    /// tread, < 0 (moved forward) for one whose heel would reach into the riser behind it (0
    /// otherwise).
    pub toe_shift_m: f64,
}

/// A pose of every joint of a [`Skeleton`] (arrays indexed by joint).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Each joint's rotation in its parent's local space (the root's: in world space).
    pub local_rotations: Vec<DQuat>,
    /// The root joint's position, world space, m: the CoM, raised over a running stance (by a
    /// share of the core's stance leg's compression) and, posed through a history, for a knee
    /// that would fold faster than it allows.
    pub root_translation_world_m: DVec3,
    /// Each joint's transform in world space.
    pub world: Vec<JointTransform>,
    /// Leg IK reports, [left, right].
    pub legs: [LegIkReport; 2],
    /// Number of legs (0, 1 or 2) whose IK target was out of reach this frame.
    pub ik_clamped_count: u32,
}

impl Default for Pose {
    /// An empty pose (no joints), to be filled by [`pose_into`].
    fn default() -> Self {
        Self {
            local_rotations: Vec::new(),
            root_translation_world_m: DVec3::ZERO,
            world: Vec::new(),
            legs: [LegIkReport {
                ankle_target_world_m: DVec3::ZERO,
                reach_error_m: 0.0,
                heel_rise_rad: 0.0,
                toe_shift_m: 0.0,
                knee_interior_angle_rad: core::f64::consts::PI,
                clamped: false,
                contact_world_m: DVec3::ZERO,
            }; 2],
            ik_clamped_count: 0,
        }
    }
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

/// Poses `skeleton` for one frame of the core. Stateless and deterministic: the same frame
/// gives bit-identical poses. Non-finite frames are a [`PoseError`]; IK never yields NaN.
pub fn pose_from_frame(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
) -> Result<Pose, PoseError> {
    let mut pose = Pose::default();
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
    pose_with(skeleton, frame, style, &Carried::of(frame), None, pose)
}

/// What a pose takes from the frames before its own ([`crate::PoseHistory`]); for a frame
/// posed on its own, [`Carried::of`] it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Carried {
    /// The share of the way from walking to running (`gait_blend.rs`), 0-1.
    pub running_weight: f64,
    /// Added to each foot's contact point (a swing foot's lift-off being eased out), world,
    /// m.
    pub foot_offset_m: [DVec3; 2],
    /// Each foot's lift-off being eased out.
    pub lift: [Option<crate::pose_history::Lift>; 2],
    /// The height of the ground a foot being eased out left, world y, m: its ball and heel
    /// keep above it.
    pub swing_floor_y_m: [Option<f64>; 2],
    /// The pitch a swinging foot may take this frame, rad (lowest, highest): within a step of
    /// the last frame's.
    pub swing_pitch_bounds_rad: [Option<(f64, f64)>; 2],
    /// The highest pitch a stance foot whose toe was up last frame may take this frame, rad
    /// (toe up < 0): its toe comes down about the heel within a step of the last frame's.
    pub stance_toe_down_most_rad: [Option<f64>; 2],
    /// The largest interior knee angle a stance leg whose heel was up last frame may take this
    /// frame, rad (within a swinging knee's straightening step of the last frame's): the heel
    /// is raised further about the ball for it (`legs.rs`).
    pub stance_knee_most_interior_rad: [Option<f64>; 2],
    /// The largest interior knee angle a swinging leg may take this frame, rad (within a step
    /// of the last frame's).
    pub swing_knee_most_interior_rad: [Option<f64>; 2],
    /// The smallest interior knee angle a swinging leg may take this frame, rad (within a
    /// step of the last frame's).
    pub swing_knee_least_interior_rad: [Option<f64>; 2],
    /// The height of the ground a swinging foot left, world y, m: the knee's fold limit keeps
    /// at least half the core's foot's height above it.
    pub swing_ground_y_m: [Option<f64>; 2],
    /// The smallest interior knee angle any leg may take this frame, rad (within a step of the
    /// last frame's): the pelvis is raised for a leg whose foot keeps it from that.
    pub knee_least_interior_rad: [Option<f64>; 2],
    /// The move back along its toe a swinging foot may take this frame, m (lowest, highest):
    /// within a step of the last frame's (`terrain_feet.rs`).
    pub swing_toe_shift_bounds_m: [Option<(f64, f64)>; 2],
    /// The pelvis's raise over a running stance, m (`stance_raise.rs`): of the frame's stance
    /// leg and the walk-run weight, or while down (falling, lying, getting up) what is left of
    /// the last frame's, fading out.
    pub stance_raise_m: f64,
}

impl Carried {
    /// A frame on its own: its own walk-run weight, no offsets, no raise carried into a fall.
    pub(crate) fn of(frame: &CharacterFrame) -> Self {
        Self::blended(frame, running_weight(frame), 0.0)
    }

    /// A frame with the walk-run weight `running_weight` (0-1) and, if it is down, the
    /// running stance's raise `down_raise_m` (m, what is left of the last frame's); no offsets.
    pub(crate) fn blended(frame: &CharacterFrame, running_weight: f64, down_raise_m: f64) -> Self {
        Self {
            running_weight,
            stance_raise_m: stance_raise::running_stance_raise_m(
                frame,
                running_weight,
                down_raise_m,
            ),
            ..Self::default()
        }
    }
}

/// [`pose_into`] with what `carried` brings from the frames before, on `terrain` if given
/// (`terrain_feet.rs`).
pub(crate) fn pose_with(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    carried: &Carried,
    terrain: Option<&Terrain>,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    let result = pose_into_buffers(skeleton, frame, style, carried, terrain, pose);
    if result.is_err() {
        pose.local_rotations.clear();
        pose.world.clear();
    }
    result
}

/// How much farther from its target a stance ankle may end up with the pelvis raised, m (the
/// rounding of the leg IK).
const REACH_TOLERANCE_M: f64 = 1.0e-9;

/// The body of [`pose_into`], as its stages. Everything that does not depend on the joint
/// order is computed first (trunk, legs, head, arms), then one pass over the joints in their
/// (parents-first) order places each joint from its parent. The rotations are built
/// algebraically (frames from orthonormal axes, half angles from sines and cosines); the
/// trigonometric calls left are listed in the module's description.
fn pose_into_buffers(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    carried: &Carried,
    terrain: Option<&Terrain>,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    let core_body = frame_check::check_frame(frame)?;
    let plan = skeleton.pose_plan();
    let com = frame.com_pos_world;
    // Walking or running, blended by the speed: the elbows, the lean and the foot's roll.
    let (running, moving) = (carried.running_weight, moving_weight(frame));
    let trunk = trunk::lean_trunk(core_body, style, running);
    // Over a running stance the pelvis rises by a share of the stance leg's compression, the
    // swinging foot with it (`stance_raise.rs`).
    let stance_raise_m = carried.stance_raise_m;
    let com = com + DVec3::Y * stance_raise_m;
    let mut legs = legs::pose_legs(
        plan,
        frame,
        carried,
        terrain,
        com,
        &trunk.body_m,
        running,
        moving,
        stance_raise_m,
        [None; 2],
        true,
        &mut pose.legs,
    )?;
    // A knee that would fold faster than the history allows, its foot held (on its contact,
    // or a swinging one by the ground): the pelvis raised until it does not.
    let raise_m = legs::pelvis_raise_m(plan, carried, &legs, &pose.legs);
    // (Unless a stance foot's leg would then fall short of its foot: the foot stays on its
    // contact. A raised heel stays up: the pelvis rises for the other knee.)
    let com = if raise_m > 0.0 {
        let raised = com + DVec3::Y * raise_m;
        let heel_kept_rad = legs::heels_kept_rad(frame, &legs);
        let mut reports = pose.legs;
        let raised_legs = legs::pose_legs(
            plan,
            frame,
            carried,
            terrain,
            raised,
            &trunk.body_m,
            running,
            moving,
            stance_raise_m,
            heel_kept_rad,
            false,
            &mut reports,
        )?;
        let short = (0..2).any(|s| {
            frame.feet[s].contact == FootContact::Stance
                && reports[s].reach_error_m > pose.legs[s].reach_error_m + REACH_TOLERANCE_M
        });
        if short {
            com
        } else {
            legs = raised_legs;
            pose.legs = reports;
            raised
        }
    } else {
        com
    };
    pose.ik_clamped_count = u32::from(pose.legs[0].clamped) + u32::from(pose.legs[1].clamped);
    let head = trunk::head_and_neck(frame, style, &trunk);
    let arms = arms::swing_arms(
        plan,
        style,
        running,
        com,
        trunk.body,
        &trunk.core_body_m,
        &legs.foot_pos,
    );
    let drivers = joint_pass::Drivers {
        com,
        trunk: &trunk,
        head: &head,
        legs: &legs,
        arms: &arms,
    };
    joint_pass::place_joints(plan, &drivers, pose);
    // Down (falling, lying, getting up): the limbs and head of `fall_pose.rs`.
    if frame.controller.state.is_down() {
        crate::fall_pose::pose_down(skeleton, frame, pose);
    }
    pose.root_translation_world_m = com;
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
    /// where the pose puts the core's foot contact point (posed on a terrain, a foot before a
    /// stair's riser is moved back along its toe, the contact then under its ball side, and one
    /// just past a riser forward, the contact under its heel side).
    pub fn sole_world_m(&self, skeleton: &Skeleton, side: usize) -> DVec3 {
        let foot = &self.world[skeleton.humanoid_joints().foot[side & 1]];
        foot.translation_m + foot.rotation * skeleton.sole_offset_foot_local_m(side)
    }
}

#[cfg(test)]
mod tests;
