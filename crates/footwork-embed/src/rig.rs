//! A host's own character: a rig bound to a character of a [`Simulation`](crate::Simulation),
//! posed each frame in the rig's own bones (`footwork_anim::rig`).
//!
//! The rig comes from a file's bytes ([`retargeter_from_bytes`]) or from an engine's own
//! skeleton given as joint names, parent indices and rest transforms
//! ([`retargeter_from_parts`]); its humanoid bones are found by name or given by a bone map
//! (TOML text). [`Simulation::bind_rig`](crate::Simulation::bind_rig) binds it to a
//! character; [`Simulation::rig_pose`](crate::Simulation::rig_pose) and
//! [`Simulation::rig_local_pose`](crate::Simulation::rig_local_pose) give the pose.

use footwork_anim::rig::{BoneMap, Retargeter, Rig, RigError, Similarity};
use footwork_core::glam::{DQuat, DVec3};

/// The container of a rig file's bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RigFormat {
    /// A binary glTF 2.0 (`.glb`, `.vrm`).
    Glb,
    /// A text glTF 2.0 with its buffers embedded (`.gltf`, data URIs only).
    Gltf,
    /// A BVH skeleton (`.bvh`).
    Bvh,
}

impl RigFormat {
    /// The format a file name's extension names (`glb`, `vrm`, `gltf`, `bvh`, any case).
    pub fn from_extension(path: &str) -> Option<RigFormat> {
        let ext = path.rsplit_once('.')?.1.to_ascii_lowercase();
        match ext.as_str() {
            "glb" | "vrm" => Some(RigFormat::Glb),
            "gltf" => Some(RigFormat::Gltf),
            "bvh" => Some(RigFormat::Bvh),
            _ => None,
        }
    }

    /// The format of `bytes` by their content: a GLB header, a JSON object, or a BVH
    /// `HIERARCHY`.
    pub fn sniff(bytes: &[u8]) -> Option<RigFormat> {
        if bytes.starts_with(b"glTF") {
            return Some(RigFormat::Glb);
        }
        let start = bytes.iter().position(|b| !b.is_ascii_whitespace())?;
        let rest = &bytes[start..];
        if rest.starts_with(b"{") {
            Some(RigFormat::Gltf)
        } else if rest.starts_with(b"HIERARCHY") {
            Some(RigFormat::Bvh)
        } else {
            None
        }
    }
}

/// A rig and its bone map, ready to pose: the bone map from `bone_map_toml` (a `[bones]`
/// table, docs/formats.md) or detected from the bone names.
pub fn retargeter_of(rig: Rig, bone_map_toml: Option<&str>) -> Result<Retargeter, RigError> {
    let map = match bone_map_toml {
        Some(text) => BoneMap::from_toml_str(&rig, text)?,
        None => BoneMap::detect(&rig)?,
    };
    Retargeter::new(rig, &map)
}

/// A rig read from a file's bytes (`format`, or sniffed from the bytes when `None`), with
/// its bone map ([`retargeter_of`]).
pub fn retargeter_from_bytes(
    bytes: &[u8],
    format: Option<RigFormat>,
    bone_map_toml: Option<&str>,
) -> Result<Retargeter, RigError> {
    let format = format.or_else(|| RigFormat::sniff(bytes)).ok_or_else(|| {
        RigError::Malformed("not a glTF 2.0 (.glb, .gltf) or BVH file".to_string())
    })?;
    let rig = match format {
        RigFormat::Glb => Rig::from_glb(bytes)?,
        RigFormat::Gltf => Rig::from_gltf(bytes)?,
        RigFormat::Bvh => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| RigError::Malformed(format!("a BVH must be UTF-8 text: {e}")))?;
            Rig::from_bvh(text)?
        }
    };
    retargeter_of(rig, bone_map_toml)
}

/// One joint of an engine's skeleton: its name, its parent's index (lower than its own;
/// `None` for a root) and its rest transform relative to its parent (roots: to the scene),
/// in the engine's axes and length unit.
#[derive(Debug, Clone, PartialEq)]
pub struct RigJoint {
    /// The joint's name (matched by the naming conventions or the bone map).
    pub name: String,
    /// The parent joint's index, `None` for a root.
    pub parent: Option<usize>,
    /// Rest translation relative to the parent, the engine's unit.
    pub translation: DVec3,
    /// Rest rotation relative to the parent (unit quaternion; normalised here).
    pub rotation: DQuat,
    /// Rest uniform scale relative to the parent.
    pub scale: f64,
}

/// A rig from an engine's own skeleton ([`Rig::from_parts`]) with its bone map
/// ([`retargeter_of`]). A rotation that is not close to unit length (its length outside
/// [`ROTATION_LENGTH_RANGE`]) is refused, naming the joint.
pub fn retargeter_from_parts(
    joints: &[RigJoint],
    bone_map_toml: Option<&str>,
) -> Result<Retargeter, RigError> {
    let mut parts = Vec::with_capacity(joints.len());
    for j in joints {
        let length = j.rotation.length();
        if !(ROTATION_LENGTH_RANGE.0..=ROTATION_LENGTH_RANGE.1).contains(&length) {
            return Err(RigError::BadTransform {
                bone: j.name.clone(),
                what: "rest rotation",
                allowed: "a unit quaternion (length within 1e-3 of 1), finite",
            });
        }
        let rest_local = Similarity {
            translation: j.translation,
            rotation: j.rotation.normalize(),
            scale: j.scale,
        };
        parts.push((j.name.clone(), j.parent, rest_local));
    }
    retargeter_of(Rig::from_parts(parts)?, bone_map_toml)
}

/// The lengths a rest rotation quaternion may have (a unit quaternion up to float rounding
/// of a host's single-precision data).
pub const ROTATION_LENGTH_RANGE: (f64, f64) = (1.0 - 1.0e-3, 1.0 + 1.0e-3);

/// A rig's pose in its own bones' terms, as an engine holding the skeleton sets it.
#[derive(Debug, Clone, PartialEq)]
pub struct RigLocalPose {
    /// Each bone's rotation relative to its parent bone (roots: in the scene), in the rig's
    /// bone order.
    pub local_rotations: Vec<DQuat>,
    /// The hips bone's index in the rig.
    pub hips_bone: usize,
    /// The hips bone's translation relative to its parent bone (a root hips: in the scene),
    /// the rig's length unit; the other bones keep their rest translations.
    pub hips_translation: DVec3,
}
