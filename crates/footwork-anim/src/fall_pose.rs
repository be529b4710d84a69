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
//! - Lying still, the parts a person rests on go onto the ground (the ground there taken as
//!   the plane through the contact with the lying feet's normal): face down and face up the
//!   elbows (each turned about its shoulder-to-wrist line onto the ground, outward), face
//!   down the knees (turned about the hip-to-ankle line onto the ground, toward the body's
//!   front, the way a knee bends), face up the back of the head (the head tipped back onto
//!   it), on a side the lower leg's knee (toward the body's front) and its foot (turned with
//!   the body onto its outer edge, the ankle at its radius over the ground). This comes in
//!   with the core's settle and goes out through the get-up's first stage, so there is no
//!   jump between lying and getting up.
//!
//! Every changed joint's world transform and local rotation is set again (a rotation's
//! change taken as the shortest arc from its bone's old direction to its new one), so the
//! BVH and glTF clips carry the fall and the get-up.

use footwork_core::{CharacterFrame, Controller, GetUpStage, LyingPose};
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

/// The share of lying's phase over which the resting parts go onto the ground: the core's
/// settle (0.3 s) of its 0.8 s lie before getting up.
const REST_IN_PHASE: f64 = 0.3 / 0.8;

/// Lying face down, the share of the leg's full reach (thigh and shin) the hip-to-ankle may
/// take, non-dimensional: the core's prone feet put it at 0.97 on flat ground (0.90 of
/// 0.93 m), bent enough for the knee to reach the ground from a hip at the chest's height.
const LYING_PRONE_REACH: f64 = 0.97;

/// The largest tip of the head back onto the ground lying face up, degrees (people's necks
/// extend by 50-70).
const MAX_HEAD_TIP_DEG: f64 = 45.0;

/// The step of the search for the head's tip, degrees (1.2 mm at the top of the head).
const HEAD_TIP_STEP_DEG: f64 = 0.25;

/// 3 s^2 - 2 s^3: from 0 to 1 with no slope at either end.
fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// How far the resting parts are on the ground (0 to 1), and the lying pose whose they are:
/// coming in while the core settles into lying, out through the get-up's first stage.
fn rest_weight(c: &footwork_core::ControllerFrame) -> Option<(LyingPose, f64)> {
    match c.state {
        Controller::Lying { pose } => Some((pose, smoothstep(c.phase / REST_IN_PHASE))),
        Controller::GettingUp { from, stage } => {
            let first = match from {
                LyingPose::FaceDown => GetUpStage::PlaceHands,
                LyingPose::OnSide { .. } => GetUpStage::Roll,
                LyingPose::FaceUp | LyingPose::Sitting => GetUpStage::SitUp,
            };
            (stage == first).then(|| (from, 1.0 - smoothstep(c.phase)))
        }
        _ => None,
    }
    .filter(|(_, w)| *w > 0.0)
}

/// `a` turned toward `b` by `weight`: the normalised blend of the quaternions, the shorter
/// way round.
fn nlerp(a: DQuat, b: DQuat, weight: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    (a * (1.0 - weight) + b * weight).normalize()
}

/// The ground plane lying: through `point`, its upward unit normal `normal`.
#[derive(Clone, Copy)]
struct Ground {
    point: DVec3,
    normal: DVec3,
}

impl Ground {
    /// The height of `p` over the plane, m.
    fn height(&self, p: DVec3) -> f64 {
        (p - self.point).dot(self.normal)
    }
}

/// The circle the middle joint of a two-bone limb from `start` to `end` lies on: its centre
/// on the start-to-end line, its radius, and two unit directions spanning its plane.
struct MidCircle {
    centre: DVec3,
    radius: f64,
    e1: DVec3,
    e2: DVec3,
}

impl MidCircle {
    fn new(start: DVec3, end: DVec3, upper: f64, lower: f64) -> Option<Self> {
        let axis = (end - start).try_normalize()?;
        let d = (end - start).length().min(upper + lower);
        let along = (upper * upper - lower * lower + d * d) / (2.0 * d);
        let radius = (upper * upper - along * along).max(0.0).sqrt();
        let e1 = axis.any_orthonormal_vector();
        Some(MidCircle {
            centre: start + axis * along,
            radius,
            e1,
            e2: axis.cross(e1),
        })
    }

    /// The direction from the centre at angle `a` (rad, from `e1` toward `e2`).
    fn dir(&self, a: f64) -> DVec3 {
        let (sin, cos) = libm::sincos(a);
        self.e1 * cos + self.e2 * sin
    }

    /// The angle of direction `v` (its part in the circle's plane), rad.
    fn angle_of(&self, v: DVec3) -> f64 {
        libm::atan2(v.dot(self.e2), v.dot(self.e1))
    }

    /// The angle at which the circle's point is `height` over `ground` (of the two, the one
    /// nearer `prefer`); where none is, the nearest it comes.
    fn angle_at_height(&self, ground: Ground, height: f64, prefer: DVec3) -> f64 {
        // h(a) = c + p cos a + q sin a = c + r cos(a - phi).
        let c = ground.height(self.centre);
        let (p, q) = (
            self.radius * self.e1.dot(ground.normal),
            self.radius * self.e2.dot(ground.normal),
        );
        let r = (p * p + q * q).sqrt();
        let phi = libm::atan2(q, p);
        if r < 1e-12 {
            return self.angle_of(prefer);
        }
        let ratio = (height - c) / r;
        if ratio >= 1.0 {
            return phi;
        }
        if ratio <= -1.0 {
            return phi + std::f64::consts::PI;
        }
        let half = libm::acos(ratio);
        let (a, b) = (phi + half, phi - half);
        if self.dir(a).dot(prefer) >= self.dir(b).dot(prefer) {
            a
        } else {
            b
        }
    }
}

/// The angle `from` turned toward `to` by `weight` (the shorter way round), rad.
fn turn_toward(from: f64, to: f64, weight: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (to - from).rem_euclid(tau);
    let d = if d > std::f64::consts::PI { d - tau } else { d };
    from + d * weight
}

/// Where a limb's middle joint rests: on `ground` (its display radius over it), on the
/// side of `prefer`, turned onto it by `weight` (0 to 1).
struct MidRest {
    ground: Ground,
    prefer: DVec3,
    weight: f64,
}

/// Turns the limb `joints` (its end at `end`, already solved; the end's rotation turned with
/// the lower bone when `end_follows`) about its start-to-end line toward the angle at which
/// its middle joint rests as `rest` has it.
fn rest_mid_on_ground(
    pose: &mut Pose,
    skeleton: &Skeleton,
    joints: [usize; 3],
    end: DVec3,
    end_follows: bool,
    rest: MidRest,
) {
    let MidRest {
        ground,
        prefer,
        weight,
    } = rest;
    let offsets = skeleton.rest_offsets_m();
    let [a, b, c] = joints;
    let start = pose.world[a].translation_m;
    let Some(circle) = MidCircle::new(start, end, offsets[b].length(), offsets[c].length()) else {
        return;
    };
    let now = circle.angle_of(pose.world[b].translation_m - circle.centre);
    let rest = circle.angle_at_height(ground, skeleton.display_radii_m()[b], prefer);
    let pole = circle.dir(turn_toward(now, rest, weight));
    resolve_limb(pose, skeleton, joints, end, pole, end_follows);
}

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
        pose.world[*j].rotation = nlerp(pose.world[*j].rotation, t.rotation, weight);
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
    let rest = rest_weight(c);
    let normal = (frame.feet[0].surface_normal + frame.feet[1].surface_normal).normalize_or(up);
    // Lying face down or up the trunk lies as the core's body does (the walking pose's tilt
    // of the pelvis would press the chest into the ground face down).
    if let Some((LyingPose::FaceDown | LyingPose::FaceUp, w)) = rest {
        for j in [h.hips, h.spine, h.chest] {
            pose.world[j].rotation = nlerp(pose.world[j].rotation, body, w);
        }
        local_from_world(skeleton, pose);
        world_from_local(skeleton, pose);
    }
    // Legs: the ankle stays; the knee bends away from the ground or onto its contact.
    for s in 0..2 {
        // On a side the lower leg lies on the ground (the upper one on it).
        let lower_side = matches!(rest, Some((LyingPose::OnSide { side }, _)) if side.index() == s);
        // The foot flat on the ground along its yaw, its sole point on the contact.
        let (sin, cos) = libm::sincos(0.5 * frame.feet[s].yaw_rad);
        let tilt = DQuat::from_rotation_arc(
            DVec3::Y,
            frame.feet[s].surface_normal.normalize_or(DVec3::Y),
        );
        let mut foot_rot = (tilt * DQuat::from_xyzw(0.0, sin, 0.0, cos)).normalize();
        let mut ankle = frame.feet[s].pos_world - foot_rot * skeleton.sole_offset_foot_local_m(s);
        let contact = frame.feet[s].pos_world;
        let toe_offset = skeleton.rest_offsets_m()[h.toe_base[s]];
        match rest {
            // On a side the lower foot rolls about its long axis onto its outer edge, the
            // ankle at its radius over the ground.
            Some((_, w)) if lower_side => {
                let (sin, cos) = libm::sincos(0.5 * [-90.0_f64, 90.0][s].to_radians());
                let edge = (foot_rot * DQuat::from_xyzw(0.0, 0.0, sin, cos)).normalize();
                foot_rot = nlerp(foot_rot, edge, w);
                let on_edge = contact + normal * skeleton.display_radii_m()[h.foot[s]];
                ankle = ankle.lerp(on_edge, w);
            }
            // Face down the feet stand on their toes, turned with the body (the sole toward
            // the feet's end, the toes down), the toe tip on the contact.
            Some((LyingPose::FaceDown, w)) => {
                foot_rot = nlerp(foot_rot, body, w);
                let tip = skeleton.end_sites_m()[h.toe_base[s]].unwrap_or(DVec3::ZERO);
                let sole = skeleton.sole_offset_foot_local_m(s);
                let mut on_toes = contact - foot_rot * (sole.lerp(toe_offset + tip, w));
                // Drawn toward the hip along the ground until the leg bends enough for the
                // knee to reach the ground (on a slope the core's feet lie a little further).
                let hip = pose.world[h.up_leg[s]].translation_m;
                let offsets = skeleton.rest_offsets_m();
                let reach =
                    LYING_PRONE_REACH * (offsets[h.leg[s]].length() + offsets[h.foot[s]].length());
                let v = on_toes - hip;
                let toward = -(v - normal * v.dot(normal));
                if let (Some(dir), true) = (toward.try_normalize(), v.length() > reach) {
                    let vd = v.dot(dir);
                    let disc = vd * vd - (v.length_squared() - reach * reach);
                    if disc >= 0.0 {
                        on_toes += dir * (-vd - disc.sqrt());
                    }
                }
                ankle = on_toes;
            }
            _ => {}
        }
        if rest.is_some() {
            // The foot's ball, toe tip and heel over the ground (a turning foot's ball would
            // dip under it on the way).
            let ground = Ground {
                point: contact,
                normal,
            };
            let tip = skeleton.end_sites_m()[h.toe_base[s]].unwrap_or(DVec3::ZERO);
            let ball = ankle + foot_rot * toe_offset;
            let under = [
                ball,
                ball + foot_rot * tip,
                ankle + foot_rot * skeleton.heel_offset_foot_local_m(s),
            ]
            .map(|p| -ground.height(p))
            .into_iter()
            .fold(0.0, f64::max);
            ankle += normal * under;
        }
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
            // Lying face down, or the lower leg on a side: the knee onto the ground, toward
            // the body's front (the way a knee bends) and out to its side (of the two places
            // on the ground, the one that does not cross the legs).
            if let Some((lying, w)) = rest {
                if lying == LyingPose::FaceDown || lower_side {
                    let ground = Ground {
                        point: frame.feet[s].pos_world,
                        normal,
                    };
                    let mid = MidRest {
                        ground,
                        prefer: body * (DVec3::Z + DVec3::X * [0.5, -0.5][s]),
                        weight: w,
                    };
                    rest_mid_on_ground(pose, skeleton, joints, ankle, false, mid);
                }
            }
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
        // Lying face down or up: the elbow onto the ground, out to the side.
        if let Some((LyingPose::FaceDown | LyingPose::FaceUp, w)) = rest {
            let ground = Ground {
                point: c.hands_world[s],
                normal,
            };
            let outward = body * DVec3::X * [1.0, -1.0][s];
            let mid = MidRest {
                ground,
                prefer: outward,
                weight: w,
            };
            rest_mid_on_ground(pose, skeleton, joints, target, true, mid);
        }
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
    // Lying face up: the head tipped back (about the neck, across the body) by the least
    // angle that puts the back of it on the ground.
    if let Some((LyingPose::FaceUp, w)) = rest {
        let ground = Ground {
            point: 0.5 * (c.hands_world[0] + c.hands_world[1]),
            normal,
        };
        let radius = skeleton.display_radii_m()[h.head];
        let top = skeleton.end_sites_m()[h.head].unwrap_or(DVec3::ZERO);
        // The lower of the head joint and its top, less its radius, over the ground.
        let gap = |tip: DQuat| {
            let q = tip * chest.rotation;
            let joint = neck_pos + q * head_offset;
            ground.height(joint).min(ground.height(joint + q * top)) - radius
        };
        let axis = (chest.rotation * DVec3::X).normalize_or(DVec3::X);
        // Back: the way that lowers the top of the head.
        let tip_at = |deg: f64| {
            let (sin, cos) = libm::sincos(0.5 * deg.to_radians());
            DQuat::from_xyzw(axis.x * sin, axis.y * sin, axis.z * sin, cos)
        };
        let sign = if gap(tip_at(1.0)) < gap(tip_at(-1.0)) {
            1.0
        } else {
            -1.0
        };
        let steps = (MAX_HEAD_TIP_DEG / HEAD_TIP_STEP_DEG) as usize;
        let deg = (0..=steps)
            .map(|k| sign * k as f64 * HEAD_TIP_STEP_DEG)
            .find(|&deg| gap(tip_at(deg)) <= 0.0)
            .unwrap_or(sign * MAX_HEAD_TIP_DEG);
        let q = (tip_at(deg * w) * chest.rotation).normalize();
        pose.world[h.neck].rotation = q;
        pose.world[h.head].rotation = q;
        pose.world[h.head].translation_m = neck_pos + q * head_offset;
    }
    // Local rotations of every joint again from the world ones (parents first), and the
    // world transforms from them (so the world pose is the exported one).
    local_from_world(skeleton, pose);
    world_from_local(skeleton, pose);
}

/// Every joint's local rotation from its and its parent's world rotations.
fn local_from_world(skeleton: &Skeleton, pose: &mut Pose) {
    for (j, parent) in skeleton.parents().iter().enumerate() {
        pose.local_rotations[j] = match *parent {
            Some(p) => (pose.world[p].rotation.conjugate() * pose.world[j].rotation).normalize(),
            None => pose.world[j].rotation,
        };
    }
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
