//! Keeping a posed humanoid out of the terrain ([`keep_above_terrain`]): the pose is built
//! from the core's frame, which knows the ground only where the feet, hands and knees touch
//! it, so a foot pitched on its ball on a slope, an elbow bent toward an uphill surface or a
//! toe tip over a step's edge can reach under the terrain. This pass, given the terrain,
//! moves only what is under it, and as a person's body would give way:
//!
//! 1. the trunk (pelvis, spine, chest, neck, head, clavicles, shoulders, hip joints) is
//!    raised as a whole by its deepest joint's depth, the limbs with it;
//! 2. each foot turns about its ankle (pitch, at most `MAX_FOOT_PITCH_DEG`) by the least
//!    angle that brings its ball and heel over the ground, and where no such turn does, the
//!    ankle is raised by what is left, the knee re-bent in its plane (two-bone IK from the
//!    hip); then the toes bend up about the ball until the toe tip is over the ground (at
//!    most `MAX_TOE_BEND_DEG`; a tip against a stair's riser that no bend clears raises the
//!    ankle by what is left);
//! 3. a knee under the ground: the leg turned about its hip-to-ankle line by the least angle
//!    that clears it;
//! 4. each wrist under the ground is raised onto it, an elbow under it cleared by turning the
//!    arm about its shoulder-to-wrist line, the fingertips turned up about the wrist.
//!
//! A pose with nothing under the terrain is left bit for bit as it was. Afterwards every
//! joint's local rotation is set again from the world ones and the world transforms are
//! rebuilt from them (forward kinematics from the root), so the world pose and the exported
//! one (root position and local rotations: BVH, glTF) are the same.

use footwork_core::Terrain;
use glam::{DQuat, DVec3};

use crate::fall_pose::{resolve_limb, world_from_local};
use crate::pose::Pose;
use crate::skeleton::Skeleton;

/// The largest turn of a foot about its ankle, degrees: a person's ankle reaches about 20
/// degrees up (dorsiflexion) and 40-50 down; the search covers the same either way.
const MAX_FOOT_PITCH_DEG: i32 = 40;

/// The largest bend of the toes up about the ball, degrees (people's toes bend up by 60-90).
const MAX_TOE_BEND_DEG: i32 = 80;

/// The largest turn of a hand about its wrist, degrees (people's wrists extend and flex by
/// 70-80).
const MAX_HAND_TURN_DEG: i32 = 80;

/// How far under the terrain a point may be before the pass moves it, m: the rounding of
/// the core's and the pose's arithmetic (a point the core put on the surface stays put).
const UNDER_EPSILON_M: f64 = 1.0e-9;

/// The rotation by `angle_deg` degrees about the unit `axis` (libm: the same bits on every
/// target).
fn rotation_deg(axis: DVec3, angle_deg: f64) -> DQuat {
    let (s, c) = libm::sincos(0.5 * angle_deg.to_radians());
    DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

/// How far `p` is under the terrain, m (negative above it).
fn depth(terrain: &Terrain, p: DVec3) -> f64 {
    terrain.height(p.x, p.z) - p.y
}

/// The least turn (in whole steps, the smaller in size first, positive first on a tie)
/// within `max_steps` for which `depth_after(steps)` is at most zero; failing that, the
/// turn with the least depth. `None` when no turn does better than none.
fn least_turn(max_steps: i32, depth_after: impl Fn(f64) -> f64) -> Option<f64> {
    let at_zero = depth_after(0.0);
    if at_zero <= UNDER_EPSILON_M {
        return None;
    }
    let mut best = (at_zero, 0.0);
    for k in 1..=max_steps {
        for angle in [k as f64, -(k as f64)] {
            let d = depth_after(angle);
            if d <= UNDER_EPSILON_M {
                return Some(angle);
            }
            if d < best.0 {
                best = (d, angle);
            }
        }
    }
    (best.1 != 0.0).then_some(best.1)
}

/// The limb `[start, mid, end]` turned about its start-to-end line by the least angle (in
/// steps of [`SWIVEL_STEP_DEG`]) that brings its middle joint over the terrain, or the most
/// over it no angle does; the end stays. Whether it turned.
fn swivel_clear(
    pose: &mut Pose,
    skeleton: &Skeleton,
    terrain: &Terrain,
    limb: [usize; 3],
    end_follows: bool,
) -> bool {
    let [a, b, c] = limb.map(|j| pose.world[j].translation_m);
    let Some(axis) = (c - a).try_normalize() else {
        return false;
    };
    let mid_at = |angle_deg: f64| a + rotation_deg(axis, angle_deg) * (b - a);
    let Some(angle) = least_turn(180 / SWIVEL_STEP_DEG, |k| {
        depth(terrain, mid_at(k * f64::from(SWIVEL_STEP_DEG)))
    }) else {
        return false;
    };
    let mid = mid_at(angle * f64::from(SWIVEL_STEP_DEG));
    let on_axis = a + axis * (mid - a).dot(axis);
    resolve_limb(pose, skeleton, limb, c, mid - on_axis, end_follows);
    true
}

/// The step of [`swivel_clear`]'s search, degrees.
const SWIVEL_STEP_DEG: i32 = 5;

/// Moves the joints of the humanoid `pose` (of `skeleton`) that are under `terrain`, and
/// the feet's heels and toe tips and the hands' fingertips, onto it (see the module's
/// description). A pose with nothing under the terrain is not changed.
pub fn keep_above_terrain(skeleton: &Skeleton, terrain: &Terrain, pose: &mut Pose) {
    let n = skeleton.joint_count();
    if pose.world.len() != n || pose.local_rotations.len() != n {
        return;
    }
    let h = *skeleton.humanoid_joints();
    let offsets = skeleton.rest_offsets_m();
    let ends = skeleton.end_sites_m();
    let mut moved = vec![false; n];

    // 1. The trunk, raised as a whole.
    let trunk = [h.hips, h.spine, h.chest, h.neck, h.head]
        .into_iter()
        .chain(h.shoulder)
        .chain(h.arm)
        .chain(h.up_leg);
    let lift = trunk
        .map(|j| depth(terrain, pose.world[j].translation_m))
        .fold(0.0, f64::max);
    if lift > UNDER_EPSILON_M {
        for t in pose.world.iter_mut() {
            t.translation_m.y += lift;
        }
        pose.root_translation_world_m.y += lift;
    }

    for s in 0..2 {
        // 2. The foot: turned about the ankle, then the ankle raised, then the toes bent.
        let (foot, toe) = (h.foot[s], h.toe_base[s]);
        let heel = skeleton.heel_offset_foot_local_m(s);
        let ankle = pose.world[foot].translation_m;
        let rot = pose.world[foot].rotation;
        let lateral = (rot * DVec3::X).normalize_or(DVec3::X);
        let sole_depth = |q: DQuat| {
            depth(terrain, ankle)
                .max(depth(terrain, ankle + q * offsets[toe]))
                .max(depth(terrain, ankle + q * heel))
        };
        if let Some(angle) = least_turn(MAX_FOOT_PITCH_DEG, |a| {
            sole_depth(rotation_deg(lateral, a) * rot)
        }) {
            let turn = rotation_deg(lateral, angle);
            pose.world[foot].rotation = (turn * rot).normalize();
            pose.world[toe].rotation = (turn * pose.world[toe].rotation).normalize();
            moved[foot] = true;
            moved[toe] = true;
        }
        let rest = sole_depth(pose.world[foot].rotation);
        if rest > UNDER_EPSILON_M {
            let limb = [h.up_leg[s], h.leg[s], foot];
            let hip = pose.world[limb[0]].translation_m;
            let knee = pose.world[limb[1]].translation_m;
            let pole = knee - 0.5 * (hip + ankle);
            resolve_limb(pose, skeleton, limb, ankle + DVec3::Y * rest, pole, false);
            moved[limb[0]] = true;
            moved[limb[1]] = true;
            moved[foot] = true;
            moved[toe] = true;
        }
        // The toe joint's place follows the foot's.
        pose.world[toe].translation_m =
            pose.world[foot].translation_m + pose.world[foot].rotation * offsets[toe];
        if let Some(tip) = ends[toe] {
            let ball = pose.world[toe].translation_m;
            let q = pose.world[toe].rotation;
            let axis = (q * DVec3::X).normalize_or(DVec3::X);
            if let Some(angle) = least_turn(MAX_TOE_BEND_DEG, |a| {
                depth(terrain, ball + rotation_deg(axis, a) * q * tip)
            }) {
                pose.world[toe].rotation = (rotation_deg(axis, angle) * q).normalize();
                moved[toe] = true;
            }
            // Against a riser no bend clears the tip: the foot is raised by what is left.
            let q = pose.world[toe].rotation;
            let left = depth(terrain, pose.world[toe].translation_m + q * tip);
            if left > UNDER_EPSILON_M {
                let limb = [h.up_leg[s], h.leg[s], foot];
                let hip = pose.world[limb[0]].translation_m;
                let knee = pose.world[limb[1]].translation_m;
                let ankle = pose.world[foot].translation_m;
                resolve_limb(
                    pose,
                    skeleton,
                    limb,
                    ankle + DVec3::Y * left,
                    knee - 0.5 * (hip + ankle),
                    false,
                );
                moved[limb[0]] = true;
                moved[limb[1]] = true;
                moved[foot] = true;
                moved[toe] = true;
                pose.world[toe].translation_m =
                    pose.world[foot].translation_m + pose.world[foot].rotation * offsets[toe];
            }
        }
        // 3. A knee under the ground: the leg turned about its hip-to-ankle line.
        let limb = [h.up_leg[s], h.leg[s], foot];
        if swivel_clear(pose, skeleton, terrain, limb, false) {
            moved[limb[0]] = true;
            moved[limb[1]] = true;
            moved[foot] = true;
        }

        // 4. The arm: the wrist onto the ground, the elbow bent away from it, the hand turned.
        let limb = [h.arm[s], h.fore_arm[s], h.hand[s]];
        let wrist = pose.world[limb[2]].translation_m;
        let elbow = pose.world[limb[1]].translation_m;
        let wrist_depth = depth(terrain, wrist).max(0.0);
        if wrist_depth > UNDER_EPSILON_M {
            let shoulder = pose.world[limb[0]].translation_m;
            let bend = elbow - 0.5 * (shoulder + wrist);
            resolve_limb(
                pose,
                skeleton,
                limb,
                wrist + DVec3::Y * wrist_depth,
                bend,
                true,
            );
            moved[limb[0]] = true;
            moved[limb[1]] = true;
            moved[limb[2]] = true;
        }
        if swivel_clear(pose, skeleton, terrain, limb, true) {
            moved[limb[0]] = true;
            moved[limb[1]] = true;
            moved[limb[2]] = true;
        }
        if let Some(tip) = ends[limb[2]] {
            let wrist = pose.world[limb[2]].translation_m;
            let q = pose.world[limb[2]].rotation;
            let dir = q * tip;
            let axis = dir.cross(DVec3::Y).normalize_or(DVec3::X);
            if let Some(angle) = least_turn(MAX_HAND_TURN_DEG, |a| {
                depth(terrain, wrist + rotation_deg(axis, a) * dir)
            }) {
                pose.world[limb[2]].rotation = (rotation_deg(axis, angle) * q).normalize();
                moved[limb[2]] = true;
            }
        }
    }

    if !moved.iter().any(|&m| m) && lift <= UNDER_EPSILON_M {
        return;
    }
    // The local rotations of the moved joints from their world ones (parents first), then
    // the world transforms again from the local rotations, from the root down.
    for (j, parent) in skeleton.parents().iter().enumerate() {
        if !moved[j] {
            continue;
        }
        pose.local_rotations[j] = match *parent {
            Some(p) => (pose.world[p].rotation.conjugate() * pose.world[j].rotation).normalize(),
            None => pose.world[j].rotation,
        };
    }
    world_from_local(skeleton, pose);
}
