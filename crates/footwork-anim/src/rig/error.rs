//! Why a rig could not be read, mapped, measured or written.

use std::fmt;

/// A defect of a user's rig file or bone map. The messages name what is wrong and what is
/// allowed; the caller adds the file's name.
#[derive(Debug, Clone, PartialEq)]
pub enum RigError {
    /// The bytes are not the container they claim to be (GLB header, chunk, JSON, BVH
    /// syntax); the message says where.
    Malformed(String),
    /// A glTF feature the reader does not take (an external buffer, a non-uniform scale).
    Unsupported(String),
    /// The file has no bones (no skin, an empty BVH hierarchy).
    NoBones,
    /// More bones than [`MAX_RIG_BONES`](super::MAX_RIG_BONES).
    TooManyBones(usize),
    /// The node hierarchy is not a forest (a cycle, a node with two parents, a missing node).
    Hierarchy(String),
    /// Two bones share a name.
    DuplicateName(String),
    /// A bone's transform is NaN, infinite, zero-scaled or out of range.
    BadTransform {
        /// The bone.
        bone: String,
        /// Which transform.
        what: &'static str,
        /// What is allowed.
        allowed: &'static str,
    },
    /// Humanoid joints the bone map could not find.
    MissingBones {
        /// The convention that matched the most bones (`None`: a bone map was given).
        convention: Option<&'static str>,
        /// The footwork joints not found.
        missing: Vec<&'static str>,
    },
    /// The bone map file is wrong (syntax, an unknown footwork joint, a bone the rig lacks).
    BoneMap(String),
    /// A pose given to the retargeting is not of its proxy skeleton.
    WrongPose {
        /// Joints of the pose given.
        joints: usize,
        /// Joints of the proxy skeleton.
        expected: usize,
    },
    /// The humanoid bones are found but do not form a humanoid (a foot not under its leg,
    /// a zero-length shin, a rig without height).
    NotHumanoid(String),
}

impl fmt::Display for RigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RigError::Malformed(m) => write!(f, "malformed: {m}"),
            RigError::Unsupported(m) => write!(f, "unsupported: {m}"),
            RigError::NoBones => write!(
                f,
                "no bones: a glTF character needs a skin (skins[].joints), a BVH a HIERARCHY"
            ),
            RigError::TooManyBones(n) => {
                write!(f, "{n} bones: at most {} allowed", super::MAX_RIG_BONES)
            }
            RigError::Hierarchy(m) => write!(f, "bad hierarchy: {m}"),
            RigError::DuplicateName(n) => write!(f, "two bones are named {n:?}"),
            RigError::BadTransform {
                bone,
                what,
                allowed,
            } => {
                write!(f, "bone {bone:?}: its {what} must be {allowed}")
            }
            RigError::MissingBones {
                convention,
                missing,
            } => {
                match convention {
                    Some(c) => write!(
                        f,
                        "the rig's humanoid bones could not all be found (closest naming: {c}); missing: {}",
                        missing.join(", ")
                    )?,
                    None => write!(
                        f,
                        "the bone map leaves humanoid joints unmapped: {}",
                        missing.join(", ")
                    )?,
                }
                write!(
                    f,
                    ". Map them with --bone-map FILE.toml, a [bones] table of footwork joint = \"rig bone\" (e.g. {} = \"your_bone_name\"); docs/formats.md lists the joints",
                    missing.first().copied().unwrap_or("LeftFoot")
                )
            }
            RigError::BoneMap(m) => write!(f, "bone map: {m}"),
            RigError::NotHumanoid(m) => write!(f, "not a humanoid rig: {m}"),
            RigError::WrongPose { joints, expected } => write!(
                f,
                "a pose of {joints} joints: the rig is driven by poses of its proxy skeleton ({expected} joints)"
            ),
        }
    }
}

impl std::error::Error for RigError {}
