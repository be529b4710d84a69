//! The pose while the character is down (falling, lying, getting up: the core's
//! `Controller::is_down`), applied over the walking pose of `pose.rs`:
//!
//! - Feet: flat on the surface along their yaw, the sole point on the contact.
//! - Legs: the same hip, the knee bent away from the ground (toward the knee's
//!   ground contact while the core has it bear weight, else up), so a lying or kneeling leg
//!   never folds its knee into the terrain.
//! - Arms: a two-bone IK from the shoulder to a wrist target, the elbow bent up: falling,
//!   the hands reach toward the ground ahead of the fall (the way it goes, below the
//!   shoulder), to take the first impact; lying and getting up, the wrist goes over the
//!   core's hand contact (a hand's radius above it); rising to stand, back to the walking
//!   pose's arms.
//! - Head: follows the chest (the walking pose keeps it level, which lying would not).
//!
//! Every changed joint's world transform and local rotation is set again (a rotation's
//! change taken as the shortest arc from its bone's old direction to its new one), so the
//! BVH and glTF clips carry the fall and the get-up.

use footwork_core::CharacterFrame;
use glam::{DQuat, DVec3};

use crate::ik::TwoBoneIkJob;
use crate::pose::Pose;
use crate::skeleton::Skeleton;

/// The wrist over a hand contact, in leg rest lengths (the default humanoid's hand radius).
const WRIST_OVER_CONTACT: f64 = 0.04;

/// The knee over its contact while it bears weight, in leg rest lengths (the default
/// humanoid's knee radius).
const KNEE_OVER_CONTACT: f64 = 0.05;

/// Falling, how far ahead of the shoulder (towards the fall) the hands reach, per unit of
/// how far below it, non-dimensional.
const REACH_AHEAD_PER_DOWN: f64 = 0.6;

/// The least height of a reaching wrist over the terrain, in leg rest lengths.
const REACH_CLEARANCE: f64 = 0.05;

impl Pose {
    /// The world transforms of three joints (to put back with [`Pose::restore_limb`]).
    fn clone_limb(&self, joints: [usize; 3]) -> [crate::pose::JointTransform; 3] {
        joints.map(|j| self.world[j])
    }

    /// Puts back what [`Pose::clone_limb`] took.
    fn restore_limb(&mut self, joints: [usize; 3], saved: [crate::pose::JointTransform; 3]) {
        for (j, t) in joints.into_iter().zip(saved) {
            self.world[j] = t;
        }
    }
}

/// The rotation `q` turned so the bone from `from` along `old_dir` points along `new_dir`.
fn turned(q: DQuat, old_dir: DVec3, new_dir: DVec3) -> DQuat {
    match (old_dir.try_normalize(), new_dir.try_normalize()) {
        (Some(a), Some(b)) => (DQuat::from_rotation_arc(a, b) * q).normalize(),
        _ => q,
    }
}

/// Re-solves the limb `[start, mid, end]` (joint indices) of `skeleton` so its end reaches
/// `target` with the middle joint bent toward `pole`; sets the three joints' world transforms
/// (the end's rotation turned with the lower bone when `end_follows`). The bones' lengths and
/// their old directions are the skeleton's rest offsets turned by the joints' world
/// rotations, so the transforms set agree with the local rotations made from them (the
/// exported pose is the world pose), whatever the joints' positions were before.
pub(crate) fn resolve_limb(
    pose: &mut Pose,
    skeleton: &Skeleton,
    joints: [usize; 3],
    target: DVec3,
    pole: DVec3,
    end_follows: bool,
) {
    let [a, b, c] = joints;
    let offsets = skeleton.rest_offsets_m();
    let start = pose.world[a].translation_m;
    let old_upper = pose.world[a].rotation * offsets[b];
    let old_lower = pose.world[b].rotation * offsets[c];
    let job = TwoBoneIkJob {
        start_pos_world_m: start,
        target_pos_world_m: target,
        pole_dir_world: pole,
        upper_length_m: offsets[b].length(),
        lower_length_m: offsets[c].length(),
    };
    let Ok(out) = job.run() else { return };
    // The upper bone turns onto its new direction (the joints below it with it), then the
    // lower bone from where that left it onto its own.
    let upper_turn = turned(DQuat::IDENTITY, old_upper, out.mid_pos_world_m - start);
    let lower_turn = turned(
        DQuat::IDENTITY,
        upper_turn * old_lower,
        out.end_pos_world_m - out.mid_pos_world_m,
    );
    let upper = (upper_turn * pose.world[a].rotation).normalize();
    let lower = (lower_turn * upper_turn * pose.world[b].rotation).normalize();
    let end = if end_follows {
        (lower_turn * upper_turn * pose.world[c].rotation).normalize()
    } else {
        pose.world[c].rotation
    };
    pose.world[a].rotation = upper;
    pose.world[b].translation_m = out.mid_pos_world_m;
    pose.world[b].rotation = lower;
    pose.world[c].translation_m = out.end_pos_world_m;
    pose.world[c].rotation = end;
}

/// Turns the limb `joints` (its first joint fixed) toward the rotations `toward` by
/// `weight` (a normalised blend of the quaternions), placing the two joints below it again
/// from their rest offsets.
fn blend_limb_toward(
    pose: &mut Pose,
    skeleton: &Skeleton,
    joints: [usize; 3],
    toward: [crate::pose::JointTransform; 3],
    weight: f64,
) {
    for (j, t) in joints.iter().zip(toward) {
        let q = pose.world[*j].rotation;
        let b = if q.dot(t.rotation) < 0.0 {
            -t.rotation
        } else {
            t.rotation
        };
        pose.world[*j].rotation = (q * (1.0 - weight) + b * weight).normalize();
    }
    let offsets = skeleton.rest_offsets_m();
    for k in 1..3 {
        let (parent, j) = (joints[k - 1], joints[k]);
        pose.world[j].translation_m =
            pose.world[parent].translation_m + pose.world[parent].rotation * offsets[j];
    }
}

/// The pose of a character that is down, over the walking pose `pose` of `frame`.
pub(crate) fn pose_down(skeleton: &Skeleton, frame: &CharacterFrame, pose: &mut Pose) {
    let h = *skeleton.humanoid_joints();
    let c = &frame.controller;
    let l = frame.leg_rest_length_m;
    let body = frame.orientation;
    let up = DVec3::Y;
    // Legs: the ankle stays; the knee bends away from the ground or onto its contact.
    for s in 0..2 {
        // The foot flat on the ground along its yaw, its sole point on the contact.
        let (sin, cos) = libm::sincos(0.5 * frame.feet[s].yaw_rad);
        let tilt = DQuat::from_rotation_arc(
            DVec3::Y,
            frame.feet[s].surface_normal.normalize_or(DVec3::Y),
        );
        let foot_rot = (tilt * DQuat::from_xyzw(0.0, sin, 0.0, cos)).normalize();
        let ankle = frame.feet[s].pos_world - foot_rot * skeleton.sole_offset_foot_local_m(s);
        let toe_offset = skeleton.rest_offsets_m()[h.toe_base[s]];
        pose.world[h.foot[s]].translation_m = ankle;
        pose.world[h.toe_base[s]].translation_m = ankle + foot_rot * toe_offset;
        pose.world[h.toe_base[s]].rotation = foot_rot;
        let hip = pose.world[h.up_leg[s]].translation_m;
        let saved = pose.clone_limb([h.up_leg[s], h.leg[s], h.foot[s]]);
        let joints = [h.up_leg[s], h.leg[s], h.foot[s]];
        // Onto the knee's contact while it bears weight, unless the bones cannot put it
        // there from this hip without going under the ground: then up.
        let mut knee_on_contact = false;
        if c.knees_loaded[s] {
            let contact = c.knees_world[s] + up * (KNEE_OVER_CONTACT * l);
            resolve_limb(
                pose,
                skeleton,
                joints,
                ankle,
                contact - 0.5 * (hip + ankle),
                false,
            );
            knee_on_contact = pose.world[h.leg[s]].translation_m.y >= c.knees_world[s].y;
            if !knee_on_contact {
                pose.restore_limb(joints, saved);
            }
        }
        if !knee_on_contact {
            resolve_limb(pose, skeleton, joints, ankle, up, false);
        }
        pose.world[h.foot[s]].rotation = foot_rot;
    }
    // Arms: reaching ahead of the fall, or over the hand contacts.
    let falling = matches!(c.state, footwork_core::Controller::Falling { .. });
    let ahead = {
        let v = frame.com_vel_world;
        DVec3::new(v.x, 0.0, v.z).normalize_or(body * DVec3::Z)
    };
    for s in 0..2 {
        let shoulder = pose.world[h.arm[s]].translation_m;
        let reach = (pose.world[h.fore_arm[s]].translation_m - shoulder).length()
            + (pose.world[h.hand[s]].translation_m - pose.world[h.fore_arm[s]].translation_m)
                .length();
        let target = if falling {
            let dir = (ahead * REACH_AHEAD_PER_DOWN - DVec3::Y).normalize();
            let mut t = shoulder + dir * (0.95 * reach);
            // The wrist stays over the ground the core found ahead of the shoulder.
            t.y = t.y.max(c.hands_world[s].y + REACH_CLEARANCE * l);
            t
        } else {
            c.hands_world[s] + up * (WRIST_OVER_CONTACT * l)
        };
        let joints = [h.arm[s], h.fore_arm[s], h.hand[s]];
        let walking = pose.clone_limb(joints);
        resolve_limb(pose, skeleton, joints, target, up, true);
        // Rising to stand the arms come back to the walking pose's (so the standing
        // balance's first frame has the arms this one ends with).
        if let footwork_core::Controller::GettingUp {
            stage: footwork_core::GetUpStage::Stand,
            ..
        } = c.state
        {
            let t = c.phase.clamp(0.0, 1.0);
            let walk_weight = t * t * (3.0 - 2.0 * t);
            blend_limb_toward(pose, skeleton, joints, walking, walk_weight);
        }
    }
    // The head with the chest.
    let chest = pose.world[h.chest];
    let neck_pos = pose.world[h.neck].translation_m;
    let head_offset = skeleton.rest_offsets_m()[h.head];
    pose.world[h.neck].rotation = chest.rotation;
    pose.world[h.head].rotation = chest.rotation;
    pose.world[h.head].translation_m = neck_pos + chest.rotation * head_offset;
    // Local rotations of every joint again from the world ones (parents first), and the
    // world transforms from them (so the world pose is the exported one).
    for (j, parent) in skeleton.parents().iter().enumerate() {
        pose.local_rotations[j] = match *parent {
            Some(p) => (pose.world[p].rotation.conjugate() * pose.world[j].rotation).normalize(),
            None => pose.world[j].rotation,
        };
    }
    world_from_local(skeleton, pose);
}

/// Every joint's world transform again from its parent's and its local rotation, from the
/// root down (the root's kept): the world pose of the exported record (root position, local
/// rotations).
pub(crate) fn world_from_local(skeleton: &Skeleton, pose: &mut Pose) {
    let offsets = skeleton.rest_offsets_m();
    for (j, parent) in skeleton.parents().iter().enumerate() {
        if let Some(p) = *parent {
            let (pt, pq) = (pose.world[p].translation_m, pose.world[p].rotation);
            pose.world[j].translation_m = pt + pq * offsets[j];
            pose.world[j].rotation = (pq * pose.local_rotations[j]).normalize();
        }
    }
}
