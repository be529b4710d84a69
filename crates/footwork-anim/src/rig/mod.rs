//! A user's own character: its rig read from a skinned glTF 2.0 file or a BVH skeleton, its
//! humanoid bones found by name (or from a bone map), measured, and driven by footwork's pose.
//!
//! - [`Rig::from_glb`], [`Rig::from_gltf`], [`Rig::from_bvh`], [`Rig::from_parts`] (an
//!   engine's own skeleton): read a rig (untrusted bytes;
//!   every defect is a [`RigError`], memory bounded by the input's size).
//! - [`BoneMap`]: footwork joint -> rig bone, detected ([`BoneMap::detect`]: Mixamo, Rigify,
//!   the Unreal mannequin, VRM, CMU and footwork names) or read from TOML
//!   ([`BoneMap::from_toml_str`]).
//! - [`RigMeasure`]: the rig's facing, unit and proportions, the footwork skeleton of the same
//!   proportions that the pose is computed on ([`RigMeasure::proxy_skeleton`]) and the
//!   character parameters it implies ([`RigMeasure::leg_rest_length_m`], ...).
//! - [`Retargeter`]: one footwork [`Pose`](crate::Pose) -> the rig's bone rotations and root
//!   translation ([`RigPose`]), feet by two-bone IK on the rig's own legs.
//! - [`write_rig_gltf`] (the user's file with one animation per clip added, everything else
//!   kept) and [`rig_bvh`] (the rig's skeleton and a clip as BVH).
//! - [`sample`]: skinned humanoid characters made in code in the common conventions (the
//!   tests' rigs, and a default character).
//!
//! ```
//! use footwork_anim::rig::sample::SampleRig;
//! use footwork_anim::rig::{write_rig_gltf, BoneMap, Retargeter, Rig, RigClip};
//! use footwork_anim::{pose_from_frame, PoseStyle};
//! use footwork_core::{CharacterInit, World, WorldParams};
//! // A user's character (here a Mixamo-named one made in code), as the bytes of its .glb.
//! let glb: Vec<u8> = SampleRig::default().to_glb();
//! let rig = Rig::from_glb(&glb).unwrap();
//! let map = BoneMap::detect(&rig).unwrap();
//! let target = Retargeter::new(rig.clone(), &map).unwrap();
//! // A character of the rig's size, one frame posed on the rig.
//! let mut world = World::new(WorldParams::default()).unwrap();
//! let params = target.measure().character_params();
//! let id = world.add_character(params, CharacterInit::default()).unwrap();
//! world.step_n(10).unwrap();
//! let pose = pose_from_frame(target.proxy_skeleton(), &world.frame(id).unwrap(), &PoseStyle::default()).unwrap();
//! let frame = target.pose(&pose).unwrap();
//! let clip = RigClip { name: "stand".into(), frame_time_s: 0.1, frames: vec![frame.clone(), frame] };
//! let out = write_rig_gltf(&rig, &[clip], &target.driven_bones(), target.hips_bone()).unwrap();
//! assert!(out.starts_with(b"glTF") && out.len() > glb.len());
//! ```
//!
//! Spaces: the rig's *scene* space is its file's world (glTF's scene, BVH's world) in the
//! file's own length unit; footwork's world is metres, +Y up. A rig is measured in its scene
//! space and placed in footwork's world by its facing (see [`RigMeasure`]).

mod bind_pose;
mod bone_map;
mod bvh_read;
mod error;
mod gltf_json;
mod gltf_read;
mod measure;
mod retarget;
pub mod sample;
mod similarity;
mod skin_points;
mod write;

pub use bone_map::{BoneMap, Convention, FootworkJoint, FOOTWORK_JOINTS};
pub use error::RigError;
pub use gltf_read::{Container, FileResolver, GltfDocument};
pub use measure::{
    RigMeasure, CENTIMETRE_GUESS_HEIGHT, FOOT_SUPPORT_PER_ANKLE_TO_TOE_TIP,
    HIP_HEIGHT_PER_LEG_REST_LENGTH,
};
pub use retarget::{Retargeter, RigClip, RigPose};
pub use similarity::Similarity;
pub use skin_points::SkinPoint;
pub use write::{rig_bvh, write_rig_gltf};

use glam::DVec3;

/// Largest number of bones a rig may have (a glTF skin's joint count; also BVH joints).
pub const MAX_RIG_BONES: usize = crate::skeleton::MAX_JOINTS;

/// Largest input file the rig readers accept, bytes (a GLB's own 32-bit length limit).
pub const MAX_RIG_FILE_BYTES: u64 = u32::MAX as u64;

/// One bone of a rig.
#[derive(Debug, Clone, PartialEq)]
pub struct RigBone {
    /// The bone's name in the file (glTF node name, BVH joint name).
    pub name: String,
    /// Index of the parent bone (`None` for a root bone), always lower than the bone's own.
    pub parent: Option<usize>,
    /// The bone's rest transform relative to its parent bone (root bones: to the scene).
    pub rest_local: Similarity,
    /// The transform from the parent bone's frame to the frame of the file node that holds
    /// this bone (identity unless the file has other nodes between them; root bones: the
    /// scene transform of the node's parent). The writer animates the node in that frame.
    pub node_parent: Similarity,
    /// Index of the glTF node (`None` for BVH).
    pub node: Option<usize>,
    /// The BVH `End Site` of a leaf, in its local frame, scene units.
    pub end_site: Option<DVec3>,
}

/// Where a rig came from, and what its writer needs of the file.
#[derive(Debug, Clone, PartialEq)]
pub enum RigSource {
    /// A glTF document (from a `.glb` or a `.gltf`).
    Gltf(gltf_read::GltfDocument),
    /// A BVH skeleton.
    Bvh,
    /// An engine's skeleton given as parts ([`Rig::from_parts`]).
    Parts,
}

/// A user's rig: bones in parents-first order with their rest transforms, as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    bones: Vec<RigBone>,
    /// VRM's humanoid bone list (`hips` -> bone index), when the file has one.
    vrm_humanoid: Vec<(String, usize)>,
    /// The skinned meshes' vertices at rest (empty for a BVH or an engine's skeleton).
    skin_points: Vec<SkinPoint>,
    source: RigSource,
}

impl Rig {
    /// The bones, parents first.
    pub fn bones(&self) -> &[RigBone] {
        &self.bones
    }

    /// Number of bones.
    pub fn bone_count(&self) -> usize {
        self.bones.len()
    }

    /// The index of the bone called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    /// The VRM humanoid bone list (VRM bone name, bone index), empty for other files.
    pub fn vrm_humanoid(&self) -> &[(String, usize)] {
        &self.vrm_humanoid
    }

    /// The skinned meshes' vertices at rest, each with its heaviest bone (empty for a BVH
    /// or an engine's skeleton).
    pub fn skin_points(&self) -> &[SkinPoint] {
        &self.skin_points
    }

    /// Where the rig was read from.
    pub fn source(&self) -> &RigSource {
        &self.source
    }

    /// Each bone's rest transform in scene space.
    pub fn rest_world(&self) -> Vec<Similarity> {
        let mut out: Vec<Similarity> = Vec::with_capacity(self.bones.len());
        for b in &self.bones {
            let w = match b.parent {
                Some(p) => out[p].then(&b.rest_local),
                None => b.rest_local,
            };
            out.push(w);
        }
        out
    }

    /// A rig from an engine's own skeleton: each bone's name, parent index (parents before
    /// children) and rest transform relative to its parent (root bones: to the scene), in
    /// the engine's axes and units. For hosts that hold their skeleton themselves and want
    /// its per-frame local rotations ([`RigPose::local_rotations`]); nothing is written.
    pub fn from_parts(parts: Vec<(String, Option<usize>, Similarity)>) -> Result<Rig, RigError> {
        let bones = parts
            .into_iter()
            .map(|(name, parent, rest_local)| RigBone {
                name,
                parent,
                rest_local,
                node_parent: Similarity::IDENTITY,
                node: None,
                end_site: None,
            })
            .collect();
        Rig::new(bones, Vec::new(), Vec::new(), RigSource::Parts)
    }

    /// Builds a rig from bones, checking the order, the numbers and the names.
    fn new(
        bones: Vec<RigBone>,
        vrm_humanoid: Vec<(String, usize)>,
        skin_points: Vec<SkinPoint>,
        source: RigSource,
    ) -> Result<Self, RigError> {
        if bones.is_empty() {
            return Err(RigError::NoBones);
        }
        if bones.len() > MAX_RIG_BONES {
            return Err(RigError::TooManyBones(bones.len()));
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, b) in bones.iter().enumerate() {
            if let Some(p) = b.parent {
                if p >= i {
                    return Err(RigError::Hierarchy(format!(
                        "bone {:?} comes before its parent",
                        b.name
                    )));
                }
            }
            for (what, s) in [
                ("rest transform", &b.rest_local),
                ("parent node", &b.node_parent),
            ] {
                s.check().map_err(|allowed| RigError::BadTransform {
                    bone: b.name.clone(),
                    what,
                    allowed,
                })?;
            }
            if !names.insert(b.name.as_str()) {
                return Err(RigError::DuplicateName(b.name.clone()));
            }
        }
        Ok(Self {
            bones,
            vrm_humanoid,
            skin_points,
            source,
        })
    }
}
