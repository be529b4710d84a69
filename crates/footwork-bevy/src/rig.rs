//! A user's character on a biped: the bones of a spawned glTF scene (entities with a `Name`
//! and a `Transform` under the biped's entity, which is what Bevy's `WorldAssetRoot`, 0.18's
//! `SceneRoot`, spawns) found by their names through footwork-anim's bone maps (Mixamo,
//! Rigify, Unreal, VRM, footwork/CMU, or a bone map file), and their `Transform`s written
//! from footwork's pose, retargeted, every frame.
//!
//! The hierarchy is read as the glTF node tree it was spawned from (names and rest
//! transforms as spawned) and handed to footwork-anim's glTF rig reader, so a rig bound
//! here is measured and retargeted exactly as `footwork run --character` does with the
//! file.

use bevy::math::Vec3;
use bevy::prelude::{Children, Component, Entity, Name, Transform};
use footwork_anim::rig::{BoneMap, Retargeter, Rig, Similarity};
use footwork_embed::glam::{DQuat, DVec3};
use serde_json::json;

use crate::convert;

/// Binds the glTF scene under this biped's entity to its character: the bones are found by
/// name when the scene's entities appear, the character is added then (sized from the rig
/// unless `size_from_rig` is false), and the bones' `Transform`s follow it. A rig that
/// cannot be bound is a [`BipedFault`](crate::BipedFault) and a
/// [`BipedRejected`](crate::BipedRejected).
#[derive(Component, Debug, Clone, PartialEq)]
pub struct BipedRig {
    /// A bone map file's text (`[bones]` footwork joint = bone name), or `None` to find the
    /// bones by the common conventions' names.
    pub bone_map_toml: Option<String>,
    /// Give the character the rig's leg length, hip width and foot length (the other
    /// parameters scaled to the leg, as `CharacterParams::for_leg_length`), in place of the
    /// [`Biped`](crate::Biped)'s parameters (then later changes to them are ignored too).
    pub size_from_rig: bool,
}

impl Default for BipedRig {
    fn default() -> Self {
        Self {
            bone_map_toml: None,
            size_from_rig: true,
        }
    }
}

/// Relative difference of a node's scale components above which it is not uniform (the rig
/// reader refuses non-uniform bones; such a node and what hangs from it are not read).
const UNIFORM_SCALE_TOLERANCE: f32 = 1.0e-4;

/// A bound rig: the entity of each of the rig's bones (the rig's bone order).
#[derive(Component, Debug, Clone)]
pub(crate) struct RigBound {
    /// The entity of each rig bone.
    pub(crate) bones: Vec<Entity>,
    /// The rig's parent bone of each bone (`None`: its parent is the biped's entity).
    pub(crate) parents: Vec<Option<usize>>,
    /// The bones whose transforms are written: those the retargeting drives, and the top
    /// ones (their parent is the biped's entity), placed so that their world transforms are
    /// the rig pose's whatever the biped entity's own transform. The others keep their rest
    /// transform relative to their parent, as the retargeting assumes.
    pub(crate) written: Vec<usize>,
    /// The retargeter, until the character is added (it moves into the world then).
    pub(crate) retargeter: Option<Retargeter>,
}

/// One entity of the scene read as a glTF node.
struct Node {
    entity: Entity,
    name: String,
    transform: Transform,
    children: Vec<usize>,
}

/// The scene's nodes under `root`, breadth-first: entities with a `Name` and a uniform
/// scale, and what hangs from them. Empty when the scene has not spawned yet.
fn scene_nodes(
    root: Entity,
    children_of: &dyn Fn(Entity) -> Vec<Entity>,
    node_of: &dyn Fn(Entity) -> Option<(String, Transform)>,
) -> Vec<Node> {
    let mut nodes: Vec<Node> = Vec::new();
    let mut queue: Vec<(Entity, Option<usize>)> =
        children_of(root).into_iter().map(|c| (c, None)).collect();
    let mut next = 0;
    while next < queue.len() {
        let (entity, parent) = queue[next];
        next += 1;
        let Some((name, transform)) = node_of(entity) else {
            continue;
        };
        let s = transform.scale;
        let uniform = (s.x - s.y).abs() <= UNIFORM_SCALE_TOLERANCE * s.x.abs().max(s.y.abs())
            && (s.x - s.z).abs() <= UNIFORM_SCALE_TOLERANCE * s.x.abs().max(s.z.abs());
        if !uniform {
            continue;
        }
        let index = nodes.len();
        nodes.push(Node {
            entity,
            name,
            transform,
            children: Vec::new(),
        });
        if let Some(p) = parent {
            nodes[p].children.push(index);
        }
        queue.extend(children_of(entity).into_iter().map(|c| (c, Some(index))));
    }
    nodes
}

/// The glTF document (JSON) of `nodes`, every node a joint of one skin; repeated names get
/// a `#k` suffix (the rig reader needs unique names; humanoid bones are named once).
fn gltf_of(nodes: &[Node]) -> Vec<u8> {
    let mut seen = std::collections::HashMap::<&str, usize>::new();
    let json_nodes: Vec<serde_json::Value> = nodes
        .iter()
        .map(|n| {
            let count = seen.entry(n.name.as_str()).or_insert(0);
            *count += 1;
            let name = if *count == 1 {
                n.name.clone()
            } else {
                format!("{}#{count}", n.name)
            };
            let t = n.transform;
            let mut node = json!({
                "name": name,
                "translation": t.translation.to_array().map(f64::from),
                "rotation": t.rotation.to_array().map(f64::from),
                "scale": t.scale.to_array().map(f64::from),
            });
            if !n.children.is_empty() {
                node["children"] = json!(n.children);
            }
            node
        })
        .collect();
    let doc = json!({
        "asset": {"version": "2.0", "generator": "footwork-bevy"},
        "nodes": json_nodes,
        "skins": [{"joints": (0..nodes.len()).collect::<Vec<_>>()}],
    });
    doc.to_string().into_bytes()
}

/// Reads the rig under `root`. `Ok(None)`: nothing spawned under it yet.
pub(crate) fn bind(
    root: Entity,
    rig: &BipedRig,
    children: &dyn Fn(Entity) -> Vec<Entity>,
    node: &dyn Fn(Entity) -> Option<(String, Transform)>,
) -> Result<Option<RigBound>, String> {
    let nodes = scene_nodes(root, children, node);
    if nodes.is_empty() {
        return Ok(None);
    }
    let parsed = Rig::from_gltf(&gltf_of(&nodes)).map_err(|e| e.to_string())?;
    let map = match &rig.bone_map_toml {
        Some(text) => BoneMap::from_toml_str(&parsed, text),
        None => BoneMap::detect(&parsed),
    }
    .map_err(|e| e.to_string())?;
    let bones: Vec<Entity> = parsed
        .bones()
        .iter()
        .map(|b| nodes[b.node.unwrap_or(0)].entity)
        .collect();
    let parents: Vec<Option<usize>> = parsed.bones().iter().map(|b| b.parent).collect();
    let retargeter = Retargeter::new(parsed, &map).map_err(|e| e.to_string())?;
    let driven = retargeter.driven_bones();
    let written = (0..bones.len())
        .filter(|b| parents[*b].is_none() || driven.contains(b))
        .collect();
    Ok(Some(RigBound {
        bones,
        parents,
        written,
        retargeter: Some(retargeter),
    }))
}

/// The children of an entity, for [`bind`].
pub(crate) fn children_list(children: Option<&Children>) -> Vec<Entity> {
    children
        .map(|c| c.iter().copied().collect())
        .unwrap_or_default()
}

/// A name and transform as a node, for [`bind`].
pub(crate) fn node_entry(name: &Name, transform: &Transform) -> (String, Transform) {
    (name.as_str().to_string(), *transform)
}

/// `s` as a Bevy transform.
pub(crate) fn to_transform(s: &Similarity) -> Transform {
    Transform {
        translation: convert::vec3(s.translation),
        rotation: convert::quat(s.rotation).normalize(),
        scale: Vec3::splat(s.scale as f32),
    }
}

/// A rig pose's bone transform (scene units, footwork's axes) in metres, world.
pub(crate) fn bone_world_m(scene: &Similarity, metres_per_unit: f64) -> Similarity {
    Similarity {
        translation: scene.translation * metres_per_unit,
        rotation: scene.rotation,
        scale: scene.scale * metres_per_unit,
    }
}

/// The local transform of each written bone for the rig's pose `world` (scene units) with the
/// biped's entity at `root` (world, metres).
pub(crate) fn written_locals(
    bound: &RigBound,
    world: &[Similarity],
    metres_per_unit: f64,
    root: &Similarity,
) -> Vec<(Entity, Transform)> {
    let root_inverse = root.inverse();
    bound
        .written
        .iter()
        .filter_map(|&b| {
            let own = bone_world_m(world.get(b)?, metres_per_unit);
            let parent_inverse = match bound.parents[b] {
                Some(p) => bone_world_m(world.get(p)?, metres_per_unit).inverse(),
                None => root_inverse,
            };
            Some((bound.bones[b], to_transform(&parent_inverse.then(&own))))
        })
        .collect()
}

/// The biped's entity transform for a character at `com` facing `heading_rad`.
pub(crate) fn root_similarity(com: DVec3, rotation: DQuat) -> Similarity {
    Similarity {
        translation: com,
        rotation,
        scale: 1.0,
    }
}

/// A yaw about +Y of `heading_rad` (footwork's heading: 0 faces +Z).
pub(crate) fn heading_rotation(heading_rad: f64) -> DQuat {
    DQuat::from_rotation_y(heading_rad)
}
