//! Skeletons: a raw, editable description (serde-loadable from TOML or JSON) and the flat
//! runtime form built from it (joints in depth-first order, each with its parent's index, as
//! in ozz-animation's `RawSkeleton` -> `SkeletonBuilder` -> `Skeleton`).
//!
//! Spaces: a joint's `offset_m` is its rest translation in its parent's local space. In the
//! rest pose every joint's local rotation is the identity, so rest offsets are also
//! model-space vectors: the rest pose stands facing +Z, +Y up, +X to the character's left
//! (the footwork body frame), legs straight down and arms hanging at the sides.

use std::fmt;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::pose::PosePlan;

/// The default humanoid's thigh, shin and ankle height as shares of the leg rest length:
/// they add up to 1, so the straight leg reaches from the hip joint to the sole exactly as
/// far as the core's leg reaches from the hip to the foot's contact point.
pub const LEG_SHARES: [f64; 3] = [0.47, 0.46, 0.07];

/// How far the heel sits behind the ankle, as a share of how far the ball sits ahead of it
/// (a person's heel is about 5 cm behind the ankle and the ball 13 cm ahead, for a 0.9-1 m
/// leg).
pub const HEEL_BEHIND_ANKLE_SHARE_OF_BALL: f64 = 0.4;

/// The heel in the foot joint's frame for a ball (the toe joint's rest offset) at `ball`, m.
pub(crate) fn heel_from_ball(ball: DVec3) -> DVec3 {
    DVec3::new(
        0.0,
        ball.y.min(0.0),
        -HEEL_BEHIND_ANKLE_SHARE_OF_BALL * ball.z.abs(),
    )
}

/// Largest number of joints a skeleton may have (the glTF export stores joint indices as u16).
pub const MAX_JOINTS: usize = 1024;

/// One joint of a raw (editable) skeleton and its children.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    /// Joint name, unique in the skeleton (BVH and glTF node name).
    pub name: String,
    /// Rest translation from the parent joint, in the parent's local space, m. Ignored for
    /// the root (its position comes from the pose).
    pub offset_m: [f64; 3],
    /// Half width of the box drawn for this joint's bone in the glTF mesh, m (0: no box).
    #[serde(default)]
    pub display_radius_m: f64,
    /// End of a leaf joint's bone, in the joint's local space, m (the BVH `End Site`; the
    /// glTF box of a leaf spans from the joint to it). Leaves without one get a zero end site.
    #[serde(default)]
    pub end_site_m: Option<[f64; 3]>,
    /// Child joints.
    #[serde(default)]
    pub children: Vec<RawJoint>,
}

/// A raw skeleton: one root joint and its tree. Edit it freely, then [`Skeleton::build`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSkeleton {
    /// The root joint (for a humanoid: `Hips`).
    pub root: RawJoint,
}

/// Why a raw skeleton could not be loaded or built.
#[derive(Debug, Clone, PartialEq)]
pub enum SkeletonError {
    /// The TOML or JSON text did not parse; the message names the line and field.
    Parse(String),
    /// Two joints share a name.
    DuplicateName(String),
    /// A joint name is empty or contains whitespace (BVH cannot store it).
    InvalidName(String),
    /// A number is NaN or infinite, or out of its allowed range.
    InvalidValue {
        /// The joint.
        joint: String,
        /// The field (`offset_m`, `display_radius_m`, `end_site_m`).
        field: &'static str,
        /// What is allowed.
        allowed: &'static str,
    },
    /// More than [`MAX_JOINTS`] joints.
    TooManyJoints(usize),
    /// A joint the humanoid pose needs is missing.
    MissingJoint(&'static str),
    /// A humanoid joint is not the child of the joint the pose expects.
    WrongParent {
        /// The joint.
        joint: &'static str,
        /// The parent it must have (`None`: it must be the root).
        expected_parent: Option<&'static str>,
    },
    /// A leg bone (thigh or shin) has zero length.
    ZeroLengthBone(&'static str),
}

impl fmt::Display for SkeletonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SkeletonError::Parse(m) => write!(f, "skeleton does not parse: {m}"),
            SkeletonError::DuplicateName(n) => write!(f, "joint name {n:?} is used twice"),
            SkeletonError::InvalidName(n) => {
                write!(f, "joint name {n:?} must be non-empty without whitespace")
            }
            SkeletonError::InvalidValue {
                joint,
                field,
                allowed,
            } => write!(f, "joint {joint:?}: {field} must be {allowed}"),
            SkeletonError::TooManyJoints(n) => {
                write!(f, "{n} joints, at most {MAX_JOINTS} allowed")
            }
            SkeletonError::MissingJoint(n) => write!(f, "humanoid joint {n:?} is missing"),
            SkeletonError::WrongParent {
                joint,
                expected_parent: Some(p),
            } => write!(f, "joint {joint:?} must be a child of {p:?}"),
            SkeletonError::WrongParent {
                joint,
                expected_parent: None,
            } => write!(f, "joint {joint:?} must be the root"),
            SkeletonError::ZeroLengthBone(n) => {
                write!(
                    f,
                    "joint {n:?} has a zero offset: the leg IK needs a bone length"
                )
            }
        }
    }
}

impl std::error::Error for SkeletonError {}

impl RawSkeleton {
    /// Parses a raw skeleton from TOML (a `[root]` table with `[[root.children]]` arrays).
    pub fn from_toml_str(text: &str) -> Result<Self, SkeletonError> {
        toml::from_str(text).map_err(|e| SkeletonError::Parse(e.to_string()))
    }

    /// Parses a raw skeleton from JSON (`{"root": {"name": ..., "offset_m": [...], ...}}`).
    pub fn from_json_str(text: &str) -> Result<Self, SkeletonError> {
        serde_json::from_str(text).map_err(|e| SkeletonError::Parse(e.to_string()))
    }

    /// Serialises to pretty JSON (round-trips through [`Self::from_json_str`]).
    pub fn to_json_string(&self) -> String {
        // A tree of strings and finite numbers always serialises.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The default humanoid, proportions scaled from the leg rest length `leg_rest_length_m`
    /// (the core's hip-to-foot-contact distance, m). For 1 m legs it stands 1.75 m tall;
    /// hips 0.1 m either side of the pelvis (the core's default hip half width); thigh 0.47,
    /// shin 0.46 and ankle height 0.07 of the leg length, so hip to sole is the core's leg
    /// ([`LEG_SHARES`]): a leg at its full rest length stands with a straight knee.
    pub fn humanoid(leg_rest_length_m: f64) -> Self {
        let s = leg_rest_length_m;
        let v = |x: f64, y: f64, z: f64| [x * s, y * s, z * s];
        let joint = |name: &str, offset: [f64; 3], radius: f64, children: Vec<RawJoint>| RawJoint {
            name: name.to_string(),
            offset_m: offset,
            display_radius_m: radius * s,
            end_site_m: None,
            children,
        };
        let leaf = |name: &str, offset: [f64; 3], radius: f64, end: [f64; 3]| RawJoint {
            end_site_m: Some(end),
            ..joint(name, offset, radius, Vec::new())
        };
        // One leg: hip, knee, ankle, ball of the foot at sole height, toe tip.
        let leg = |side: &str, sign: f64| {
            joint(
                &format!("{side}UpLeg"),
                v(sign * 0.10, 0.0, 0.0),
                0.065,
                vec![joint(
                    &format!("{side}Leg"),
                    v(0.0, -LEG_SHARES[0], 0.0),
                    0.05,
                    vec![joint(
                        &format!("{side}Foot"),
                        v(0.0, -LEG_SHARES[1], 0.0),
                        0.045,
                        vec![leaf(
                            &format!("{side}ToeBase"),
                            v(0.0, -LEG_SHARES[2], 0.13),
                            0.04,
                            v(0.0, 0.0, 0.06),
                        )],
                    )],
                )],
            )
        };
        // One arm: clavicle, shoulder, elbow, wrist, fingertips; hanging straight down.
        let arm = |side: &str, sign: f64| {
            joint(
                &format!("{side}Shoulder"),
                v(sign * 0.04, 0.16, 0.0),
                0.04,
                vec![joint(
                    &format!("{side}Arm"),
                    v(sign * 0.14, 0.0, 0.0),
                    0.045,
                    vec![joint(
                        &format!("{side}ForeArm"),
                        v(0.0, -0.30, 0.0),
                        0.037,
                        vec![leaf(
                            &format!("{side}Hand"),
                            v(0.0, -0.27, 0.0),
                            0.04,
                            v(0.0, -0.09, 0.0),
                        )],
                    )],
                )],
            )
        };
        let head = leaf("Head", v(0.0, 0.08, 0.0), 0.09, v(0.0, 0.20, 0.0));
        let neck = joint("Neck", v(0.0, 0.20, 0.0), 0.04, vec![head]);
        let chest = joint(
            "Chest",
            v(0.0, 0.17, 0.0),
            0.13,
            vec![neck, arm("Left", 1.0), arm("Right", -1.0)],
        );
        let spine = joint("Spine", v(0.0, 0.10, 0.0), 0.11, vec![chest]);
        Self {
            root: joint(
                "Hips",
                [0.0; 3],
                0.12,
                vec![spine, leg("Left", 1.0), leg("Right", -1.0)],
            ),
        }
    }
}

/// Indices of the joints the humanoid pose drives, per side where it has two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HumanoidJoints {
    /// Pelvis; the root.
    pub hips: usize,
    /// Lower spine.
    pub spine: usize,
    /// Upper spine.
    pub chest: usize,
    /// Neck.
    pub neck: usize,
    /// Head.
    pub head: usize,
    /// Thigh (hip joint), [left, right].
    pub up_leg: [usize; 2],
    /// Shin (knee joint), [left, right].
    pub leg: [usize; 2],
    /// Foot (ankle joint), [left, right].
    pub foot: [usize; 2],
    /// Ball of the foot, [left, right].
    pub toe_base: [usize; 2],
    /// Clavicle, [left, right].
    pub shoulder: [usize; 2],
    /// Upper arm (shoulder joint), [left, right].
    pub arm: [usize; 2],
    /// Forearm (elbow joint), [left, right].
    pub fore_arm: [usize; 2],
    /// Hand (wrist joint), [left, right].
    pub hand: [usize; 2],
}

/// The runtime skeleton: flat arrays indexed by joint, in depth-first order, so every
/// parent comes before its children. Built only through [`Skeleton::build`], hence always
/// valid for the humanoid pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    names: Vec<String>,
    parents: Vec<Option<usize>>,
    rest_offsets_m: Vec<DVec3>,
    display_radii_m: Vec<f64>,
    end_sites_m: Vec<Option<DVec3>>,
    humanoid: HumanoidJoints,
    /// The pose's per-skeleton tables (joint roles, bone lengths, rest rotations), derived
    /// from the fields above once, when the skeleton is built.
    pose_plan: PosePlan,
}

/// The joint names the humanoid pose requires, with the parent each must have.
const HUMANOID_CHAINS: &[(&str, Option<&str>)] = &[
    ("Hips", None),
    ("Spine", Some("Hips")),
    ("Chest", Some("Spine")),
    ("Neck", Some("Chest")),
    ("Head", Some("Neck")),
    ("LeftUpLeg", Some("Hips")),
    ("LeftLeg", Some("LeftUpLeg")),
    ("LeftFoot", Some("LeftLeg")),
    ("LeftToeBase", Some("LeftFoot")),
    ("RightUpLeg", Some("Hips")),
    ("RightLeg", Some("RightUpLeg")),
    ("RightFoot", Some("RightLeg")),
    ("RightToeBase", Some("RightFoot")),
    ("LeftShoulder", Some("Chest")),
    ("LeftArm", Some("LeftShoulder")),
    ("LeftForeArm", Some("LeftArm")),
    ("LeftHand", Some("LeftForeArm")),
    ("RightShoulder", Some("Chest")),
    ("RightArm", Some("RightShoulder")),
    ("RightForeArm", Some("RightArm")),
    ("RightHand", Some("RightForeArm")),
];

fn finite3(v: [f64; 3]) -> bool {
    v.iter().all(|c| c.is_finite())
}

impl Skeleton {
    /// Builds the runtime skeleton from a raw one: flattens it depth-first, checks names and
    /// numbers, and checks that every humanoid joint ([`HumanoidJoints`]) exists with the
    /// expected parent. Bad input is a [`SkeletonError`], never a panic.
    pub fn build(raw: &RawSkeleton) -> Result<Self, SkeletonError> {
        let mut names = Vec::new();
        let mut parents = Vec::new();
        let mut offsets = Vec::new();
        let mut radii = Vec::new();
        let mut ends = Vec::new();
        // Depth-first walk with an explicit stack (no recursion limit on deep input); children
        // are pushed in reverse so they come out in their listed order.
        let mut stack: Vec<(&RawJoint, Option<usize>)> = vec![(&raw.root, None)];
        while let Some((joint, parent)) = stack.pop() {
            if names.len() >= MAX_JOINTS {
                return Err(SkeletonError::TooManyJoints(names.len() + 1 + stack.len()));
            }
            let bad = |field, allowed| SkeletonError::InvalidValue {
                joint: joint.name.clone(),
                field,
                allowed,
            };
            if joint.name.is_empty() || joint.name.chars().any(char::is_whitespace) {
                return Err(SkeletonError::InvalidName(joint.name.clone()));
            }
            if names.contains(&joint.name) {
                return Err(SkeletonError::DuplicateName(joint.name.clone()));
            }
            if !finite3(joint.offset_m) || joint.offset_m.iter().any(|c| c.abs() > 1.0e3) {
                return Err(bad("offset_m", "finite, within 1000 m"));
            }
            if !(joint.display_radius_m.is_finite()
                && (0.0..=1.0e3).contains(&joint.display_radius_m))
            {
                return Err(bad("display_radius_m", "finite, in [0, 1000] m"));
            }
            if let Some(e) = joint.end_site_m {
                if !finite3(e) || e.iter().any(|c| c.abs() > 1.0e3) {
                    return Err(bad("end_site_m", "finite, within 1000 m"));
                }
            }
            let index = names.len();
            names.push(joint.name.clone());
            parents.push(parent);
            offsets.push(DVec3::from_array(joint.offset_m));
            radii.push(joint.display_radius_m);
            ends.push(joint.end_site_m.map(DVec3::from_array));
            for child in joint.children.iter().rev() {
                stack.push((child, Some(index)));
            }
        }
        // The root's offset is ignored: the pose places it.
        offsets[0] = DVec3::ZERO;

        // Every humanoid joint must exist under the expected parent.
        let find = |n: &str| names.iter().position(|m| m == n);
        for &(joint, expected_parent) in HUMANOID_CHAINS {
            let j = find(joint).ok_or(SkeletonError::MissingJoint(joint))?;
            let parent_ok = match (parents[j], expected_parent) {
                (None, None) => true,
                (Some(p), Some(e)) => names[p] == e,
                _ => false,
            };
            if !parent_ok {
                return Err(SkeletonError::WrongParent {
                    joint,
                    expected_parent,
                });
            }
        }
        let idx = |n: &str| find(n).unwrap_or(0);
        let pair = |suffix: &str| {
            [
                idx(&format!("Left{suffix}")),
                idx(&format!("Right{suffix}")),
            ]
        };
        let humanoid = HumanoidJoints {
            hips: idx("Hips"),
            spine: idx("Spine"),
            chest: idx("Chest"),
            neck: idx("Neck"),
            head: idx("Head"),
            up_leg: pair("UpLeg"),
            leg: pair("Leg"),
            foot: pair("Foot"),
            toe_base: pair("ToeBase"),
            shoulder: pair("Shoulder"),
            arm: pair("Arm"),
            fore_arm: pair("ForeArm"),
            hand: pair("Hand"),
        };
        // The leg IK needs non-zero thigh and shin lengths.
        for (joints, name) in [
            (humanoid.leg, ["LeftLeg", "RightLeg"]),
            (humanoid.foot, ["LeftFoot", "RightFoot"]),
        ] {
            for side in 0..2 {
                if offsets[joints[side]].length() < 1.0e-6 {
                    return Err(SkeletonError::ZeroLengthBone(name[side]));
                }
            }
        }
        let pose_plan = PosePlan::new(&parents, &offsets, &ends, &humanoid);
        Ok(Self {
            names,
            parents,
            rest_offsets_m: offsets,
            display_radii_m: radii,
            end_sites_m: ends,
            humanoid,
            pose_plan,
        })
    }

    /// The default humanoid for legs of `leg_rest_length_m` (see [`RawSkeleton::humanoid`]).
    /// Returns an error only for a non-finite or non-positive length.
    pub fn humanoid(leg_rest_length_m: f64) -> Result<Self, SkeletonError> {
        if !(leg_rest_length_m.is_finite() && leg_rest_length_m > 0.0 && leg_rest_length_m < 100.0)
        {
            return Err(SkeletonError::InvalidValue {
                joint: "Hips".to_string(),
                field: "leg_rest_length_m",
                allowed: "finite, in (0, 100) m",
            });
        }
        Self::build(&RawSkeleton::humanoid(leg_rest_length_m))
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.names.len()
    }

    /// Joint names, by joint index.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Parent index of each joint (`None` for the root), by joint index; parents come first.
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// Rest translation of each joint in its parent's local space, m (zero for the root).
    pub fn rest_offsets_m(&self) -> &[DVec3] {
        &self.rest_offsets_m
    }

    /// Display half width of each joint's bone box, m.
    pub fn display_radii_m(&self) -> &[f64] {
        &self.display_radii_m
    }

    /// End site of each leaf joint in its local space, m (`None` for joints with children,
    /// or leaves given none).
    pub fn end_sites_m(&self) -> &[Option<DVec3>] {
        &self.end_sites_m
    }

    /// Index of the joint called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The humanoid joints' indices.
    pub fn humanoid_joints(&self) -> &HumanoidJoints {
        &self.humanoid
    }

    /// The pose's precomputed tables for this skeleton.
    pub(crate) fn pose_plan(&self) -> &PosePlan {
        &self.pose_plan
    }

    /// Children of joint `j`, in order.
    pub fn children(&self, j: usize) -> impl Iterator<Item = usize> + '_ {
        (j + 1..self.parents.len()).filter(move |&c| self.parents[c] == Some(j))
    }

    /// Rest (bind) position of each joint in model space with the root at the origin, m.
    pub fn rest_positions_model_m(&self) -> Vec<DVec3> {
        let mut out: Vec<DVec3> = Vec::with_capacity(self.joint_count());
        for (j, offset) in self.rest_offsets_m.iter().enumerate() {
            let base = self.parents[j].map_or(DVec3::ZERO, |p| out[p]);
            out.push(base + *offset);
        }
        out
    }

    /// Height of the root above the lowest rest point (joints and end sites), m: where the
    /// root stands in the rest pose with the soles on y = 0.
    pub fn rest_root_height_m(&self) -> f64 {
        let pos = self.rest_positions_model_m();
        let lowest = pos
            .iter()
            .zip(&self.end_sites_m)
            .map(|(p, e)| p.y.min(p.y + e.map_or(0.0, |e| e.y)))
            .fold(0.0, f64::min);
        -lowest
    }

    /// Thigh length (hip to knee) of side 0 = left, 1 = right, m.
    pub fn thigh_length_m(&self, side: usize) -> f64 {
        self.rest_offsets_m[self.humanoid.leg[side & 1]].length()
    }

    /// Shin length (knee to ankle) of side 0 = left, 1 = right, m.
    pub fn shin_length_m(&self, side: usize) -> f64 {
        self.rest_offsets_m[self.humanoid.foot[side & 1]].length()
    }

    /// The sole point under the ankle, in the foot joint's local space, m: straight below the
    /// ankle at the height of the ball of the foot. This is the point the pose puts on the
    /// core's foot contact point.
    pub fn sole_offset_foot_local_m(&self, side: usize) -> DVec3 {
        let toe = self.rest_offsets_m[self.humanoid.toe_base[side & 1]];
        DVec3::new(0.0, toe.y.min(0.0), 0.0)
    }

    /// The heel of side 0 = left, 1 = right in the foot joint's local space, m: on the sole
    /// ([`Self::sole_offset_foot_local_m`]'s height), [`HEEL_BEHIND_ANKLE_SHARE_OF_BALL`] of
    /// the ball's forward offset behind the ankle. A heel strike pivots the foot about it.
    pub fn heel_offset_foot_local_m(&self, side: usize) -> DVec3 {
        heel_from_ball(self.rest_offsets_m[self.humanoid.toe_base[side & 1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_humanoids_straight_leg_reaches_from_hip_to_sole_as_far_as_the_cores_leg() {
        for leg in [0.5, 0.8, 1.0, 1.2, 2.0] {
            let s = Skeleton::humanoid(leg).unwrap();
            for side in 0..2 {
                let reach = s.thigh_length_m(side) + s.shin_length_m(side)
                    - s.sole_offset_foot_local_m(side).y;
                assert!((reach - leg).abs() < 1e-12, "{leg}: {reach}");
                let heel = s.heel_offset_foot_local_m(side);
                assert!(heel.z < 0.0 && heel.y == s.sole_offset_foot_local_m(side).y);
            }
        }
    }

    #[test]
    fn humanoid_is_depth_first_with_parents_first() {
        let s = Skeleton::humanoid(1.0).unwrap();
        assert_eq!(s.joint_count(), 21);
        assert_eq!(s.names()[0], "Hips");
        assert_eq!(s.parents()[0], None);
        for (j, p) in s.parents().iter().enumerate().skip(1) {
            assert!(p.unwrap() < j, "parent of {} comes after it", s.names()[j]);
        }
        // Depth-first: the spine's subtree comes before the legs.
        assert_eq!(s.names()[1], "Spine");
        assert!(s.index_of("Head").unwrap() < s.index_of("LeftUpLeg").unwrap());
    }

    #[test]
    fn humanoid_scales_with_leg_length_and_stands_on_its_soles() {
        let a = Skeleton::humanoid(1.0).unwrap();
        let b = Skeleton::humanoid(0.5).unwrap();
        assert!((a.rest_root_height_m() - 1.0).abs() < 1e-12);
        assert!((b.rest_root_height_m() - 0.5).abs() < 1e-12);
        assert!((a.thigh_length_m(0) + a.shin_length_m(1) - 0.93).abs() < 1e-12);
    }

    #[test]
    fn raw_skeleton_round_trips_through_json_and_loads_from_toml() {
        // The 1 m humanoid's numbers are short decimals, which both parsers read exactly.
        let raw = RawSkeleton::humanoid(1.0);
        let back = RawSkeleton::from_json_str(&raw.to_json_string()).unwrap();
        assert_eq!(back, raw);
        let toml_text = toml::to_string(&raw).unwrap();
        assert_eq!(RawSkeleton::from_toml_str(&toml_text).unwrap(), raw);
    }

    #[test]
    fn bad_skeletons_are_typed_errors() {
        let mut raw = RawSkeleton::humanoid(1.0);
        raw.root.children[0].name = "LeftUpLeg".into();
        assert_eq!(
            Skeleton::build(&raw),
            Err(SkeletonError::DuplicateName("LeftUpLeg".into()))
        );
        let mut raw = RawSkeleton::humanoid(1.0);
        raw.root.children[0].offset_m[1] = f64::NAN;
        assert!(matches!(
            Skeleton::build(&raw),
            Err(SkeletonError::InvalidValue {
                field: "offset_m",
                ..
            })
        ));
        let mut raw = RawSkeleton::humanoid(1.0);
        raw.root.children.truncate(2);
        assert_eq!(
            Skeleton::build(&raw),
            Err(SkeletonError::MissingJoint("RightUpLeg"))
        );
        assert!(matches!(
            RawSkeleton::from_toml_str("[root]\nname = 3"),
            Err(SkeletonError::Parse(_))
        ));
        assert!(Skeleton::humanoid(f64::NAN).is_err());
    }
}
