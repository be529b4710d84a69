//! The pose's per-skeleton tables ([`PosePlan`]), built once with the [`Skeleton`]: each
//! joint's role (how the pose finds its rotation), parent and rest offset in joint order, and
//! the legs' lengths, rest rotations and IK constants.
//!
//! [`Skeleton`]: crate::Skeleton

use glam::{DMat3, DQuat, DVec3};

use super::quat::aim_frame;
use crate::foot_roll::RollLeg;
use crate::ik::TwoBoneLengths;
use crate::skeleton::{heel_from_ball, HumanoidJoints};

/// The joint a skeleton's joint is for the pose, and so how its rotation is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Role {
    /// The pelvis (`Hips`): at the CoM, with the body orientation.
    Root,
    /// Identity local rotation under a joint that turns exactly with the body (the spine,
    /// chest, clavicles, and any extra joint hung on them).
    BodyRigid,
    /// Identity local rotation under any other joint (hands, extra joints).
    Follow,
    /// Halfway between chest and head.
    Neck,
    /// Level head.
    Head,
    /// Thigh (hip joint) of a side: leg IK.
    Thigh(usize),
    /// Shin (knee joint) of a side: leg IK.
    Shin(usize),
    /// Foot (ankle joint) of a side: on the surface normal and the foot's yaw.
    Foot(usize),
    /// Identity local rotation under the foot of a side (the toes): placed by the foot's
    /// axes, which the foot's rotation is built from.
    FootChild(usize),
    /// Upper arm of a side: swings against the opposite leg.
    Arm(usize),
    /// Forearm of a side: elbow bend.
    ForeArm(usize),
}

/// One joint of the pose plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlanJoint {
    /// Parent joint index (0 for the root, unused).
    pub(super) parent: usize,
    /// Rest translation in the parent's local space, m.
    pub(super) offset_m: DVec3,
    /// What the pose does with it.
    pub(super) role: Role,
}

/// The constants of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LegPlan {
    /// Hip joint in the pelvis frame (the thigh joint's rest offset), m.
    pub(super) hip_offset_m: DVec3,
    /// Rest offsets of the knee (thigh bone) and ankle (shin bone), m.
    pub(super) thigh_rest_m: DVec3,
    pub(super) shin_rest_m: DVec3,
    /// Thigh and shin lengths, m, and the IK's constants from them.
    pub(super) thigh_m: f64,
    pub(super) shin_m: f64,
    pub(super) limb: TwoBoneLengths,
    /// Height of the sole point below the ankle along the foot's up axis, m (`y` of
    /// [`Skeleton::sole_offset_foot_local_m`](crate::Skeleton::sole_offset_foot_local_m), <= 0).
    pub(super) sole_y_m: f64,
    /// The foot roll's constants (the ball and heel, the pivots of the roll).
    pub(super) roll: RollLeg,
    /// The toe tip in the toes' frame (the toe joint's end site; zero without one), m.
    pub(super) toe_tip_m: DVec3,
    /// Inverse of the rest frame of the thigh and of the shin (aim along the bone, pole
    /// toward +Z; see [`bone_rotation`](super::quat::bone_rotation)).
    pub(super) thigh_rest_inv: DQuat,
    pub(super) shin_rest_inv: DQuat,
    /// The thigh and the shin have the same rest frame (they point the same way at rest, as
    /// in the default humanoid): the knee's local rotation is then a turn about `knee_axis`.
    pub(super) same_rest: bool,
    /// The rest frame's third axis (the bend plane's normal at rest), unit.
    pub(super) knee_axis: DVec3,
    /// `Some(+-1)` when `knee_axis` is `+-X` up to rounding (legs resting in the sagittal
    /// plane, as in the default humanoid): the knee's local rotation is then about x only.
    pub(super) knee_axis_x: Option<f64>,
}

/// The pose's per-skeleton tables, built once with the [`Skeleton`](crate::Skeleton): each joint's role,
/// parent and rest offset in joint order, and the legs' lengths and rest rotations.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PosePlan {
    pub(super) joints: Vec<PlanJoint>,
    pub(super) legs: [LegPlan; 2],
    /// Side whose hip joint comes first in joint order (whose IK error is reported first).
    pub(super) first_leg: usize,
    /// The joints are laid out as in the default humanoid ([`STANDARD_LAYOUT`]).
    pub(super) standard: bool,
}

impl PosePlan {
    /// Tables for a skeleton whose humanoid joints `h` have been checked (joints in
    /// depth-first order, every humanoid joint under the parent the pose expects, non-zero
    /// leg bones).
    pub(crate) fn new(
        parents: &[Option<usize>],
        offsets: &[DVec3],
        end_sites: &[Option<DVec3>],
        h: &HumanoidJoints,
    ) -> Self {
        // Roles of the driven joints; every other joint keeps its rest (identity) rotation.
        let mut roles = vec![Role::Follow; parents.len()];
        roles[h.hips] = Role::Root;
        roles[h.neck] = Role::Neck;
        roles[h.head] = Role::Head;
        for s in 0..2 {
            roles[h.up_leg[s]] = Role::Thigh(s);
            roles[h.leg[s]] = Role::Shin(s);
            roles[h.foot[s]] = Role::Foot(s);
            roles[h.arm[s]] = Role::Arm(s);
            roles[h.fore_arm[s]] = Role::ForeArm(s);
        }
        // Undriven joints whose parent turns with the body turn with it too (parents come
        // first, so one pass settles every chain); those under a foot take its axes.
        for j in 0..parents.len() {
            if let (Role::Follow, Some(p)) = (roles[j], parents[j]) {
                match roles[p] {
                    Role::Root | Role::BodyRigid => roles[j] = Role::BodyRigid,
                    Role::Foot(s) => roles[j] = Role::FootChild(s),
                    _ => {}
                }
            }
        }
        let joints: Vec<PlanJoint> = (0..parents.len())
            .map(|j| PlanJoint {
                parent: parents[j].unwrap_or(0),
                offset_m: offsets[j],
                role: roles[j],
            })
            .collect();
        let rest_frame = |rest_aim: DVec3| aim_frame(rest_aim, DVec3::Z);
        let rest_inv = |r: &DMat3| DQuat::from_mat3(r).normalize().conjugate();
        let legs = [0, 1].map(|s| {
            let (thigh, shin) = (offsets[h.leg[s]], offsets[h.foot[s]]);
            let (thigh_frame, shin_frame) = (rest_frame(thigh), rest_frame(shin));
            LegPlan {
                hip_offset_m: offsets[h.up_leg[s]],
                thigh_rest_m: thigh,
                shin_rest_m: shin,
                thigh_m: thigh.length(),
                shin_m: shin.length(),
                limb: TwoBoneLengths::new(thigh.length(), shin.length()),
                sole_y_m: offsets[h.toe_base[s]].y.min(0.0),
                roll: RollLeg {
                    leg_m: thigh.length() + shin.length(),
                    hip_to_sole_m: thigh.length() + shin.length()
                        - offsets[h.toe_base[s]].y.min(0.0),
                    limb: TwoBoneLengths::new(thigh.length(), shin.length()),
                    ball_foot_local_m: offsets[h.toe_base[s]],
                    heel_foot_local_m: heel_from_ball(offsets[h.toe_base[s]]),
                },
                toe_tip_m: end_sites[h.toe_base[s]].unwrap_or(DVec3::ZERO),
                thigh_rest_inv: rest_inv(&thigh_frame),
                shin_rest_inv: rest_inv(&shin_frame),
                // Equal up to the rounding of normalising the two offsets.
                same_rest: thigh_frame.abs_diff_eq(shin_frame, 1.0e-14),
                knee_axis: shin_frame.z_axis,
                knee_axis_x: [1.0, -1.0]
                    .into_iter()
                    .find(|&sign| shin_frame.z_axis.abs_diff_eq(DVec3::X * sign, 1.0e-14)),
            }
        });
        let standard = joints.len() == STANDARD_JOINTS
            && joints
                .iter()
                .zip(STANDARD_LAYOUT)
                .all(|(j, (role, parent))| j.role == role && j.parent == parent);
        Self {
            joints,
            legs,
            first_leg: usize::from(h.up_leg[1] < h.up_leg[0]),
            standard,
        }
    }
}

/// Joint count of the default humanoid ([`crate::RawSkeleton::humanoid`]).
pub(super) const STANDARD_JOINTS: usize = 21;

/// The default humanoid's joints in order: role and parent index.
pub(super) const STANDARD_LAYOUT: [(Role, usize); STANDARD_JOINTS] = [
    (Role::Root, 0),
    (Role::BodyRigid, 0),
    (Role::BodyRigid, 1),
    (Role::Neck, 2),
    (Role::Head, 3),
    (Role::BodyRigid, 2),
    (Role::Arm(0), 5),
    (Role::ForeArm(0), 6),
    (Role::Follow, 7),
    (Role::BodyRigid, 2),
    (Role::Arm(1), 9),
    (Role::ForeArm(1), 10),
    (Role::Follow, 11),
    (Role::Thigh(0), 0),
    (Role::Shin(0), 13),
    (Role::Foot(0), 14),
    (Role::FootChild(0), 15),
    (Role::Thigh(1), 0),
    (Role::Shin(1), 17),
    (Role::Foot(1), 18),
    (Role::FootChild(1), 19),
];
