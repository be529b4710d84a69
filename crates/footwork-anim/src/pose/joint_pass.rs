//! The joint pass of a pose: forward kinematics in joint order (parents first), each joint
//! placed from its parent by its role, with what the trunk, head, legs and arms stages
//! computed. The default humanoid's layout is placed by straight-line code (joint indices
//! known), any other skeleton by the loop over its table.

use glam::{DQuat, DVec3};

use super::arms::Arms;
use super::legs::Legs;
use super::plan::{PlanJoint, PosePlan, Role, STANDARD_JOINTS, STANDARD_LAYOUT};
use super::quat::{mul_x, rotate};
use super::trunk::{HeadNeck, Trunk};
use super::{JointTransform, Pose};

/// What the joint pass needs, computed before it: the pelvis, the head and neck, the legs'
/// positions and rotations, the arms' local rotations.
pub(super) struct Drivers<'a> {
    /// The pelvis's position (the CoM), world, m.
    pub(super) com: DVec3,
    pub(super) trunk: &'a Trunk,
    pub(super) head: &'a HeadNeck,
    pub(super) legs: &'a Legs,
    pub(super) arms: &'a Arms,
}

impl Drivers<'_> {
    /// World transform and local rotation of a joint of `role` under `parent` (already
    /// placed) at rest offset `offset`. A joint whose world rotation is prescribed gets
    /// local = parent^-1 * world, one whose local rotation is prescribed gets world =
    /// parent * local.
    #[inline(always)]
    fn place(&self, role: Role, parent: &JointTransform, offset: DVec3) -> (JointTransform, DQuat) {
        let at = |pos: DVec3, rot: DQuat| JointTransform {
            translation_m: pos,
            rotation: rot,
        };
        match role {
            Role::Root => (at(self.com, self.trunk.body), self.trunk.body),
            Role::BodyRigid => (
                at(
                    parent.translation_m + self.trunk.body_m * offset,
                    self.trunk.body,
                ),
                DQuat::IDENTITY,
            ),
            Role::Follow => (
                at(
                    parent.translation_m + rotate(parent.rotation, offset),
                    parent.rotation,
                ),
                DQuat::IDENTITY,
            ),
            Role::Neck => (
                at(
                    parent.translation_m + self.trunk.body_m * offset,
                    self.head.neck_q,
                ),
                self.head.neck_local,
            ),
            Role::Head => (
                at(
                    parent.translation_m + rotate(parent.rotation, offset),
                    self.head.head_q,
                ),
                self.head.neck_local,
            ),
            Role::Thigh(s) => (
                at(self.legs.hip[s], self.legs.bones[s][0]),
                self.trunk.body.conjugate() * self.legs.bones[s][0],
            ),
            Role::Shin(s) => (
                at(self.legs.knee[s], self.legs.bones[s][1]),
                self.legs.bones[s][2],
            ),
            Role::Foot(s) => (
                at(self.legs.ankle[s], self.legs.foot[s]),
                self.legs.bones[s][1].conjugate() * self.legs.foot[s],
            ),
            Role::FootChild(s) => (
                at(
                    self.legs.ankle[s] + self.legs.foot_m[s] * offset,
                    self.legs.toe[s],
                ),
                self.legs.toe_local[s],
            ),
            Role::Arm(s) => (
                at(
                    parent.translation_m + self.trunk.body_m * offset,
                    self.arms.arm_world[s],
                ),
                self.arms.arm_local[s],
            ),
            Role::ForeArm(s) => {
                let f = self.arms.fore_local[s];
                (
                    at(
                        parent.translation_m + rotate(parent.rotation, offset),
                        mul_x(parent.rotation, f.x, f.w),
                    ),
                    f,
                )
            }
        }
    }

    /// [`Self::place`] for every joint of the default humanoid's layout
    /// ([`STANDARD_LAYOUT`]), unrolled: roles and parents are constants.
    #[inline(always)]
    fn place_standard(
        &self,
        joints: &[PlanJoint; STANDARD_JOINTS],
        world: &mut [JointTransform; STANDARD_JOINTS],
        local: &mut [DQuat; STANDARD_JOINTS],
    ) {
        macro_rules! place {
            ($($j:literal)*) => {$(
                let (role, parent) = STANDARD_LAYOUT[$j];
                let (t, q) = self.place(role, &world[parent], joints[$j].offset_m);
                world[$j] = t;
                local[$j] = q;
            )*};
        }
        place!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20);
    }
}

/// Places every joint of `plan` into `pose`'s joint lists (resized only when the skeleton
/// changed), parents first.
pub(super) fn place_joints(plan: &PosePlan, drivers: &Drivers<'_>, pose: &mut Pose) {
    let n = plan.joints.len();
    if pose.world.len() != n {
        let rest = JointTransform {
            translation_m: drivers.com,
            rotation: drivers.trunk.body,
        };
        pose.world.resize(n, rest);
    }
    if pose.local_rotations.len() != n {
        pose.local_rotations.resize(n, DQuat::IDENTITY);
    }
    let world = &mut pose.world[..n];
    let local = &mut pose.local_rotations[..n];
    let placed = plan.standard
        && match (
            <&mut [JointTransform; STANDARD_JOINTS]>::try_from(&mut *world),
            <&mut [DQuat; STANDARD_JOINTS]>::try_from(&mut *local),
            <&[PlanJoint; STANDARD_JOINTS]>::try_from(&plan.joints[..]),
        ) {
            (Ok(w), Ok(l), Ok(pj)) => {
                drivers.place_standard(pj, w, l);
                true
            }
            // Unreachable: a standard plan has the standard joint count.
            _ => false,
        };
    if !placed {
        for (j, pj) in plan.joints.iter().enumerate() {
            let (t, q) = drivers.place(pj.role, &world[pj.parent], pj.offset_m);
            world[j] = t;
            local[j] = q;
        }
    }
}
