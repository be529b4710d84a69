//! Measuring a rig: its facing and up (from the bones, so any axis convention and any root
//! rotation), its length unit, and the proportions footwork's character and pose take from
//! it: the leg length, the hips' width, the foot's length and the ankle's height (above the
//! sole: the ball joint, or the skinned mesh under the foot where it reaches lower).
//!
//! Frames: the *body frame* is footwork's rest frame: +X to the character's left, +Y up, +Z
//! forward, metres, origin midway between the hip joints (the heads of the thighs).

use footwork_core::CharacterParams;
use glam::{DMat3, DQuat, DVec3};

use super::bone_map::{joint_index, BoneMap, FOOTWORK_JOINTS};
use super::{Rig, RigError};
use crate::skeleton::{RawJoint, RawSkeleton, Skeleton, LEG_SHARES};

/// Standing hip height of footwork's humanoid per unit of the core's leg rest length: the
/// thigh, shin and ankle shares of [`RawSkeleton::humanoid`] ([`LEG_SHARES`], 1: hip to sole
/// is the core's leg). A rig's leg rest length is its hip height over this.
pub const HIP_HEIGHT_PER_LEG_REST_LENGTH: f64 = LEG_SHARES[0] + LEG_SHARES[1] + LEG_SHARES[2];

/// The core's foot support length (heel to toe, 0.2 m for a 1 m leg) per ankle-to-toe-tip
/// length of footwork's humanoid (0.13 + 0.06 m for a 1 m leg): the heel's share behind the
/// ankle, which a rig's bones do not give.
pub const FOOT_SUPPORT_PER_ANKLE_TO_TOE_TIP: f64 = 0.2 / (0.13 + 0.06);

/// Toe length (ball to tip) per leg rest length when the rig's toe bone has no child or end
/// site to measure it by (footwork's humanoid's).
const DEFAULT_TOE_LENGTH_PER_LEG: f64 = 0.06;

/// A rig taller than this in its own units is taken to be in centimetres (people are not
/// 10 m tall; a character in centimetres is 50 to 300 units).
pub const CENTIMETRE_GUESS_HEIGHT: f64 = 10.0;

/// Bones shorter than this in metres (a thigh, a shin, the hips' width) make a rig that
/// footwork cannot walk.
const MIN_SEGMENT_M: f64 = 1.0e-3;

/// What footwork takes from a rig (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct RigMeasure {
    /// Metres per scene unit of the file (1, or 0.01 for a rig in centimetres).
    pub metres_per_unit: f64,
    /// Rotation from scene axes to the body frame.
    pub scene_to_body: DQuat,
    /// The point midway between the hip joints, scene space and units.
    pub hip_centre_scene: DVec3,
    /// Each footwork joint's rest position in the body frame, m (unmapped optional joints
    /// spanned by their neighbours), in [`FOOTWORK_JOINTS`] order.
    pub joint_rest_body_m: [DVec3; FOOTWORK_JOINTS.len()],
    /// Thigh (hip to knee) length, [left, right], m.
    pub thigh_length_m: [f64; 2],
    /// Shin (knee to ankle) length, [left, right], m.
    pub shin_length_m: [f64; 2],
    /// Height of the ankle above the sole, [left, right], m: above the ball of the foot, or
    /// above the lowest skin weighted to the foot's bones where that is lower.
    pub ankle_height_m: [f64; 2],
    /// Horizontal distance from the ankle to the ball of the foot, [left, right], m.
    pub ankle_to_ball_m: [f64; 2],
    /// Ball of the foot to the toe tip, [left, right], m.
    pub toe_length_m: [f64; 2],
    /// Upper arm and forearm lengths, [left, right], m.
    pub arm_lengths_m: [[f64; 2]; 2],
}

/// Index of a footwork joint known to exist.
pub(crate) fn ji(name: &str) -> usize {
    joint_index(name).unwrap_or(0)
}

impl RigMeasure {
    /// Measures `rig` with its humanoid bones `map`.
    pub fn new(rig: &Rig, map: &BoneMap) -> Result<Self, RigError> {
        if map.bones().iter().flatten().any(|&b| b >= rig.bone_count()) {
            return Err(RigError::BoneMap(format!(
                "the bone map names bones past this rig's {}: it is another rig's",
                rig.bone_count()
            )));
        }
        let world = rig.rest_world();
        let pos = |joint: &str| map.bone(joint).map(|b| world[b].translation);
        let need = |joint: &str| {
            pos(joint).ok_or_else(|| RigError::NotHumanoid(format!("{joint} is not mapped")))
        };
        let (lhip, rhip) = (need("LeftUpLeg")?, need("RightUpLeg")?);
        let (lfoot, rfoot) = (need("LeftFoot")?, need("RightFoot")?);
        let head = need("Head")?;
        let hip_centre = (lhip + rhip) * 0.5;
        let up = (head - (lfoot + rfoot) * 0.5).normalize_or_zero();
        let across = lhip - rhip;
        let left = (across - up * across.dot(up)).normalize_or_zero();
        if up == DVec3::ZERO || left == DVec3::ZERO {
            return Err(RigError::NotHumanoid(
                "the head is at the feet, or the hips have no width: no up or left direction"
                    .into(),
            ));
        }
        let forward = left.cross(up);
        // Rows left, up, forward: scene vectors to body-frame components.
        let scene_to_body =
            DQuat::from_mat3(&DMat3::from_cols(left, up, forward).transpose()).normalize();

        // The unit: the rig's height in its own units (head above the lowest toe or foot).
        let lowest = ["LeftFoot", "RightFoot", "LeftToeBase", "RightToeBase"]
            .iter()
            .filter_map(|j| pos(j))
            .map(|p| p.dot(up))
            .fold(f64::INFINITY, f64::min);
        let height_units = head.dot(up) - lowest;
        if !(height_units.is_finite() && height_units > 0.0) {
            return Err(RigError::NotHumanoid(
                "the head is not above the feet".into(),
            ));
        }
        let metres_per_unit = if height_units > CENTIMETRE_GUESS_HEIGHT {
            0.01
        } else {
            1.0
        };
        let body = |p: DVec3| scene_to_body * (p - hip_centre) * metres_per_unit;

        // Positions of the mapped joints, then the unmapped optional ones spanned.
        let mut p = [DVec3::ZERO; FOOTWORK_JOINTS.len()];
        for (j, fj) in FOOTWORK_JOINTS.iter().enumerate() {
            if let Some(x) = pos(fj.name) {
                p[j] = body(x);
            }
        }
        if map.bone("Neck").is_none() {
            p[ji("Neck")] = p[ji("Head")];
        }
        if map.bone("Chest").is_none() {
            p[ji("Chest")] = (p[ji("Spine")] + p[ji("Neck")]) * 0.5;
        }
        for side in ["Left", "Right"] {
            if map.bone(&format!("{side}Shoulder")).is_none() {
                p[ji(&format!("{side}Shoulder"))] = p[ji(&format!("{side}Arm"))];
            }
        }

        let seg = |a: &str, b: &str| (p[ji(b)] - p[ji(a)]).length();
        let mut m = RigMeasure {
            metres_per_unit,
            scene_to_body,
            hip_centre_scene: hip_centre,
            joint_rest_body_m: p,
            thigh_length_m: [0.0; 2],
            shin_length_m: [0.0; 2],
            ankle_height_m: [0.0; 2],
            ankle_to_ball_m: [0.0; 2],
            toe_length_m: [0.0; 2],
            arm_lengths_m: [[0.0; 2]; 2],
        };
        for (s, side) in ["Left", "Right"].iter().enumerate() {
            let n = |j: &str| format!("{side}{j}");
            m.thigh_length_m[s] = seg(&n("UpLeg"), &n("Leg"));
            m.shin_length_m[s] = seg(&n("Leg"), &n("Foot"));
            let ball = p[ji(&n("ToeBase"))] - p[ji(&n("Foot"))];
            // The sole: the lowest of the ball joint and the skin weighted to the foot's
            // bones (the foot, the toe and what hangs from them), which may reach below it.
            let foot_bone = map.bone(&n("Foot")).unwrap_or(0);
            let under_foot: Vec<bool> = (0..rig.bone_count())
                .map(|b| in_subtree(rig, b, foot_bone))
                .collect();
            let skin_sole = rig
                .skin_points()
                .iter()
                .filter(|v| under_foot.get(v.bone) == Some(&true))
                .map(|v| body(v.position_scene).y)
                .fold(f64::INFINITY, f64::min);
            m.ankle_height_m[s] = p[ji(&n("Foot"))].y - skin_sole.min(p[ji(&n("ToeBase"))].y);
            m.ankle_to_ball_m[s] = ball.with_y(0.0).length();
            m.arm_lengths_m[s] = [
                seg(&n("Arm"), &n("ForeArm")),
                seg(&n("ForeArm"), &n("Hand")),
            ];
            for (what, v) in [
                ("thigh", m.thigh_length_m[s]),
                ("shin", m.shin_length_m[s]),
                ("ankle height above the sole", m.ankle_height_m[s]),
                ("ankle to ball of the foot", m.ankle_to_ball_m[s]),
            ] {
                if !(v.is_finite() && v >= MIN_SEGMENT_M) {
                    return Err(RigError::NotHumanoid(format!(
                        "the {} leg's {what} is {v:.4} m: allowed at least {MIN_SEGMENT_M} m",
                        side.to_ascii_lowercase()
                    )));
                }
            }
            // The toe: to its first child bone or its end site, else the default share.
            let toe_bone = map.bone(&n("ToeBase")).unwrap_or(0);
            let child = rig
                .bones()
                .iter()
                .position(|b| b.parent == Some(toe_bone))
                .map(|c| world[c].translation)
                .or_else(|| {
                    rig.bones()[toe_bone]
                        .end_site
                        .map(|e| world[toe_bone].apply(e))
                });
            m.toe_length_m[s] = match child {
                Some(tip) => (body(tip) - p[ji(&n("ToeBase"))]).length(),
                None => 0.0,
            };
        }
        let width = p[ji("LeftUpLeg")].x - p[ji("RightUpLeg")].x;
        if width.is_nan() || width < MIN_SEGMENT_M {
            return Err(RigError::NotHumanoid(format!(
                "the hip joints are {width:.4} m apart: allowed at least {MIN_SEGMENT_M} m"
            )));
        }
        let leg = m.leg_rest_length_m();
        for s in 0..2 {
            if m.toe_length_m[s] < MIN_SEGMENT_M {
                m.toe_length_m[s] = DEFAULT_TOE_LENGTH_PER_LEG * leg;
            }
        }
        Ok(m)
    }

    /// The core's leg rest length for this rig, m: the mean hip height (thigh + shin +
    /// ankle height) over [`HIP_HEIGHT_PER_LEG_REST_LENGTH`].
    pub fn leg_rest_length_m(&self) -> f64 {
        let h = |s: usize| self.thigh_length_m[s] + self.shin_length_m[s] + self.ankle_height_m[s];
        0.5 * (h(0) + h(1)) / HIP_HEIGHT_PER_LEG_REST_LENGTH
    }

    /// Half the distance between the hip joints, m (the core's `hip_half_width_m`).
    pub fn hip_half_width_m(&self) -> f64 {
        0.5 * (self.joint_rest_body_m[ji("LeftUpLeg")].x
            - self.joint_rest_body_m[ji("RightUpLeg")].x)
    }

    /// The core's foot support length, m: the mean ankle-to-toe-tip length times
    /// [`FOOT_SUPPORT_PER_ANKLE_TO_TOE_TIP`].
    pub fn foot_length_m(&self) -> f64 {
        let l = |s: usize| self.ankle_to_ball_m[s] + self.toe_length_m[s];
        0.5 * (l(0) + l(1)) * FOOT_SUPPORT_PER_ANKLE_TO_TOE_TIP
    }

    /// The core's parameters of a character of this rig's size: those of
    /// [`CharacterParams::for_leg_length`] for [`Self::leg_rest_length_m`], with the rig's
    /// hip half width and foot length.
    pub fn character_params(&self) -> CharacterParams {
        let mut p = CharacterParams::for_leg_length(self.leg_rest_length_m());
        p.hip_half_width_m = self.hip_half_width_m();
        p.foot_length_m = self.foot_length_m();
        p
    }

    /// The mean ankle height above the sole (of the two sides' `ankle_height_m`), m.
    pub fn ankle_height_m(&self) -> f64 {
        0.5 * (self.ankle_height_m[0] + self.ankle_height_m[1])
    }

    /// Standing height of the rig (the head joint above the soles), m.
    pub fn head_height_m(&self) -> f64 {
        let sole =
            |s: usize, foot: &str| self.joint_rest_body_m[ji(foot)].y - self.ankle_height_m[s];
        let sole = sole(0, "LeftFoot").min(sole(1, "RightFoot"));
        self.joint_rest_body_m[ji("Head")].y - sole
    }

    /// Footwork's skeleton with this rig's proportions: the pose is computed on it. Its
    /// joints and their order are those of [`RawSkeleton::humanoid`]; the legs hang straight
    /// down and the arms at the sides (the pose's rest), with the rig's bone lengths, hip
    /// width, ankle height and foot; the torso, neck, head and clavicles as the rig has them.
    pub fn proxy_skeleton(&self) -> Result<Skeleton, RigError> {
        let p = &self.joint_rest_body_m;
        let at = |j: &str| p[ji(j)];
        let mut offsets: Vec<(String, DVec3)> = vec![
            ("Spine".into(), at("Spine")),
            ("Chest".into(), at("Chest") - at("Spine")),
            ("Neck".into(), at("Neck") - at("Chest")),
            ("Head".into(), at("Head") - at("Neck")),
        ];
        let w = self.hip_half_width_m();
        for (s, (side, sign)) in [("Left", 1.0), ("Right", -1.0)].into_iter().enumerate() {
            let n = |j: &str| format!("{side}{j}");
            offsets.extend([
                (n("UpLeg"), DVec3::new(sign * w, 0.0, 0.0)),
                (n("Leg"), DVec3::new(0.0, -self.thigh_length_m[s], 0.0)),
                (n("Foot"), DVec3::new(0.0, -self.shin_length_m[s], 0.0)),
                (
                    n("ToeBase"),
                    DVec3::new(0.0, -self.ankle_height_m[s], self.ankle_to_ball_m[s]),
                ),
                (n("Shoulder"), at(&n("Shoulder")) - at("Chest")),
                (n("Arm"), at(&n("Arm")) - at(&n("Shoulder"))),
                (
                    n("ForeArm"),
                    DVec3::new(0.0, -self.arm_lengths_m[s][0], 0.0),
                ),
                (n("Hand"), DVec3::new(0.0, -self.arm_lengths_m[s][1], 0.0)),
            ]);
        }
        let mut raw = RawSkeleton::humanoid(self.leg_rest_length_m());
        let toe = self.toe_length_m;
        set_offsets(&mut raw.root, &offsets, toe);
        Skeleton::build(&raw).map_err(|e| RigError::NotHumanoid(format!("{e}")))
    }
}

/// Whether bone `bone` is `top` or hangs from it.
fn in_subtree(rig: &Rig, bone: usize, top: usize) -> bool {
    let mut k = Some(bone);
    // Parents come before their children: the walk ends within the bone count.
    while let Some(b) = k {
        if b == top {
            return true;
        }
        k = rig.bones().get(b).and_then(|x| x.parent);
    }
    false
}

/// Sets each named joint's offset (and the toes' end sites) in a raw skeleton tree.
fn set_offsets(root: &mut RawJoint, offsets: &[(String, DVec3)], toe_length_m: [f64; 2]) {
    let mut stack: Vec<&mut RawJoint> = vec![root];
    while let Some(j) = stack.pop() {
        if let Some((_, o)) = offsets.iter().find(|(n, _)| *n == j.name) {
            j.offset_m = o.to_array();
        }
        match j.name.as_str() {
            "LeftToeBase" => j.end_site_m = Some([0.0, 0.0, toe_length_m[0]]),
            "RightToeBase" => j.end_site_m = Some([0.0, 0.0, toe_length_m[1]]),
            _ => {}
        }
        stack.extend(j.children.iter_mut());
    }
}
