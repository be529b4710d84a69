//! Reading a rig from glTF 2.0: the GLB container (or a `.gltf`'s JSON), the node tree, the
//! skins' joints and VRM's humanoid bone list. The document's top-level members are kept as
//! their JSON text so that the writer changes nothing of the user's file but what it adds.
//!
//! Only node transforms are read (the rest pose is the nodes' TRS, as exporters write it);
//! buffers are kept, never decoded, so a huge `byteLength` costs nothing. Memory is bounded
//! by the file's size: every list read is a list of the JSON's own.

use std::collections::BTreeMap;

use base64::Engine as _;
use glam::{DMat4, DQuat, DVec3};
use serde_json::value::RawValue;

use super::gltf_json::{GltfJson, NodeJson};
use super::similarity::{Similarity, MAX_TRANSLATION, SCALE_RANGE};
use super::{Rig, RigBone, RigError, RigSource, MAX_RIG_FILE_BYTES};

/// GLB magic, `glTF` little-endian.
pub(crate) const GLB_MAGIC: u32 = 0x4654_6C67;
/// GLB chunk type of the JSON chunk, `JSON`.
pub(crate) const CHUNK_JSON: u32 = 0x4E4F_534A;
/// GLB chunk type of the binary chunk, `BIN\0`.
pub(crate) const CHUNK_BIN: u32 = 0x004E_4942;

/// Relative tolerance of a scale's components being equal (a uniform scale).
const UNIFORM_SCALE_TOLERANCE: f64 = 1.0e-4;
/// Largest deviation of a node rotation's length from 1 that is normalised rather than refused.
const UNIT_QUATERNION_TOLERANCE: f64 = 1.0e-3;

/// Which container the document came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    /// Binary glTF (`.glb`): JSON chunk and an optional binary chunk.
    Glb,
    /// JSON glTF (`.gltf`) with embedded (data URI) buffers.
    Gltf,
}

/// A glTF document as read: its top-level members as JSON text, and the GLB binary chunk.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfDocument {
    /// The container it came in, and is written back in.
    pub container: Container,
    /// Each top-level member of the JSON (`nodes`, `meshes`, ...) as its JSON text.
    pub members: BTreeMap<String, String>,
    /// The GLB's binary chunk (buffer 0), without padding beyond what the file had.
    pub bin: Option<Vec<u8>>,
}

fn malformed(m: impl Into<String>) -> RigError {
    RigError::Malformed(m.into())
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB into its JSON and binary chunks.
pub(crate) fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), RigError> {
    if bytes.len() as u64 > MAX_RIG_FILE_BYTES {
        return Err(malformed("the file is larger than a GLB can be (4 GiB)"));
    }
    if bytes.len() < 12 {
        return Err(malformed(format!(
            "{} bytes: shorter than a GLB header (12 bytes)",
            bytes.len()
        )));
    }
    let magic = u32_at(bytes, 0).ok_or_else(|| malformed("truncated GLB header"))?;
    if magic != GLB_MAGIC {
        return Err(malformed("not a GLB: the file does not start with `glTF`"));
    }
    let version = u32_at(bytes, 4).ok_or_else(|| malformed("truncated GLB header"))?;
    if version != 2 {
        return Err(RigError::Unsupported(format!(
            "GLB version {version}: allowed 2 (glTF 2.0)"
        )));
    }
    let length = u32_at(bytes, 8).ok_or_else(|| malformed("truncated GLB header"))? as usize;
    if length > bytes.len() {
        return Err(malformed(format!(
            "the GLB header says {length} bytes, the file has {}: truncated",
            bytes.len()
        )));
    }
    let bytes = &bytes[..length];
    let mut at = 12usize;
    let mut json = None;
    let mut bin = None;
    while at < bytes.len() {
        let (Some(len), Some(kind)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(malformed(format!("truncated chunk header at byte {at}")));
        };
        let start = at + 8;
        let end = start
            .checked_add(len as usize)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| {
                malformed(format!(
                    "chunk at byte {at} claims {len} bytes, past the end of the file"
                ))
            })?;
        let data = &bytes[start..end];
        match kind {
            CHUNK_JSON if json.is_none() && at == 12 => json = Some(data),
            CHUNK_JSON => return Err(malformed("a second JSON chunk, or one not first")),
            CHUNK_BIN if bin.is_none() && json.is_some() => bin = Some(data),
            CHUNK_BIN => return Err(malformed("a BIN chunk before the JSON chunk or twice")),
            _ => {} // Unknown chunks are skipped, as the specification says.
        }
        at = end;
    }
    let json = json.ok_or_else(|| malformed("no JSON chunk"))?;
    Ok((json, bin))
}

/// A node's local transform as a similarity, or why it is not one.
fn node_local(node: &NodeJson, name: &str) -> Result<Similarity, RigError> {
    let bad = |what, allowed| RigError::BadTransform {
        bone: name.to_string(),
        what,
        allowed,
    };
    let (translation, rotation, scale3) = match node.matrix {
        Some(m) => {
            let m = DMat4::from_cols_array(&m);
            if m.row(3) != glam::DVec4::new(0.0, 0.0, 0.0, 1.0) {
                return Err(bad("matrix", "affine (last row 0 0 0 1)"));
            }
            let (s, r, t) = m.to_scale_rotation_translation();
            // A shear does not survive decomposition: rebuild and compare.
            let rebuilt = DMat4::from_scale_rotation_translation(s, r, t);
            let err = (rebuilt - m)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            if err.is_nan() || err > 1.0e-6 * (1.0 + s.abs().max_element()) {
                return Err(bad(
                    "matrix",
                    "a rotation, translation and uniform scale (no shear)",
                ));
            }
            (t, r, s)
        }
        None => {
            let t = DVec3::from_array(node.translation.unwrap_or([0.0; 3]));
            let q = node.rotation.unwrap_or([0.0, 0.0, 0.0, 1.0]);
            let q = DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
            let len = q.length();
            if !(len.is_finite() && (len - 1.0).abs() <= UNIT_QUATERNION_TOLERANCE) {
                return Err(bad("rotation", "a unit quaternion"));
            }
            let s = DVec3::from_array(node.scale.unwrap_or([1.0; 3]));
            (t, q / len, s)
        }
    };
    if !(translation.is_finite() && translation.abs().max_element() <= MAX_TRANSLATION) {
        return Err(bad("translation", "finite, within 1e6 units"));
    }
    let s = scale3.x;
    let uniform =
        (scale3 - DVec3::splat(s)).abs().max_element() <= UNIFORM_SCALE_TOLERANCE * s.abs();
    if !(s.is_finite() && (SCALE_RANGE.0..=SCALE_RANGE.1).contains(&s) && uniform) {
        return Err(bad(
            "scale",
            "uniform (equal x, y, z), positive and in [1e-6, 1e6]",
        ));
    }
    Ok(Similarity {
        translation,
        rotation: rotation.normalize(),
        scale: s,
    })
}

/// The VRM humanoid bone list of a document's extensions (VRM 0.x `VRM`, VRM 1.0
/// `VRMC_vrm`), as (VRM bone name, node index).
fn vrm_bones(extensions: &serde_json::Map<String, serde_json::Value>) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    let node_of =
        |v: &serde_json::Value| v.get("node").and_then(|n| n.as_u64()).map(|n| n as usize);
    if let Some(list) = extensions
        .get("VRM")
        .and_then(|v| v.pointer("/humanoid/humanBones"))
        .and_then(|v| v.as_array())
    {
        for b in list {
            if let (Some(name), Some(node)) = (b.get("bone").and_then(|n| n.as_str()), node_of(b)) {
                out.push((name.to_string(), node));
            }
        }
    }
    if let Some(map) = extensions
        .get("VRMC_vrm")
        .and_then(|v| v.pointer("/humanoid/humanBones"))
        .and_then(|v| v.as_object())
    {
        for (name, b) in map {
            if let Some(node) = node_of(b) {
                out.push((name.clone(), node));
            }
        }
    }
    out
}

/// Reads the file a relative URI names (percent-decoded), or `None` when it cannot.
pub type FileResolver<'a> = dyn FnMut(&str) -> Option<Vec<u8>> + 'a;

/// `uri` with its `%XX` escapes decoded (glTF URIs are RFC 3986), or `None` if malformed.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The media type of an external file by its extension, for its data URI.
fn media_type(kind: &str, uri: &str) -> &'static str {
    let lower = uri.to_ascii_lowercase();
    if kind == "images" && lower.ends_with(".png") {
        "image/png"
    } else if kind == "images" && (lower.ends_with(".jpg") || lower.ends_with(".jpeg")) {
        "image/jpeg"
    } else {
        "application/octet-stream"
    }
}

/// Embeds the external files of `kind` (`buffers`, `images`) of a raw document member as
/// data URIs, read by `resolve`; without a resolver an external file is refused.
fn embed_external(
    json: &mut GltfJson,
    kind: &str,
    resolve: &mut Option<&mut FileResolver<'_>>,
) -> Result<(), RigError> {
    let Some(member) = json.raw.get(kind) else {
        return Ok(());
    };
    let mut list: Vec<serde_json::Value> =
        serde_json::from_str(member.get()).map_err(|e| malformed(format!("glTF `{kind}`: {e}")))?;
    let mut changed = false;
    for (index, entry) in list.iter_mut().enumerate() {
        let Some(uri) = entry
            .get("uri")
            .and_then(|u| u.as_str())
            .map(str::to_string)
        else {
            continue;
        };
        if uri.starts_with("data:") {
            continue;
        }
        let Some(resolve) = resolve.as_mut() else {
            return Err(RigError::Unsupported(format!(
                "{kind}[{index}] refers to the external file {uri:?}: give a .glb, or a .gltf with embedded (data URI) {kind}, or the file beside it"
            )));
        };
        let bytes = percent_decode(&uri).and_then(|u| resolve(&u)).ok_or_else(|| {
            RigError::Unsupported(format!(
                "{kind}[{index}] refers to the file {uri:?}, which cannot be read (a file name beside the .gltf is allowed)"
            ))
        })?;
        if kind == "buffers" {
            let declared = entry
                .get("byteLength")
                .and_then(|l| l.as_u64())
                .unwrap_or(0);
            if (bytes.len() as u64) < declared {
                return Err(malformed(format!(
                    "buffers[{index}] ({uri:?}) has {} bytes, its byteLength says {declared}",
                    bytes.len()
                )));
            }
        }
        entry["uri"] = serde_json::Value::String(format!(
            "data:{};base64,{}",
            media_type(kind, &uri),
            base64::engine::general_purpose::STANDARD.encode(&bytes)
        ));
        changed = true;
    }
    if changed {
        let text = serde_json::to_string(&list).map_err(|e| malformed(e.to_string()))?;
        let value = RawValue::from_string(text).map_err(|e| malformed(e.to_string()))?;
        json.set_member(kind, value)?;
    }
    Ok(())
}

/// Reads a rig from a glTF JSON document and its GLB binary chunk.
pub(crate) fn read_gltf(
    json: &[u8],
    bin: Option<&[u8]>,
    container: Container,
    mut resolve: Option<&mut FileResolver<'_>>,
) -> Result<Rig, RigError> {
    let mut json = GltfJson::parse(json)?;
    if !json.doc.asset.version.starts_with("2.") {
        return Err(RigError::Unsupported(format!(
            "asset.version {:?}: allowed 2.x (glTF 2.0)",
            json.doc.asset.version
        )));
    }
    embed_external(&mut json, "buffers", &mut resolve)?;
    embed_external(&mut json, "images", &mut resolve)?;
    let doc = &json.doc;
    for (i, b) in doc.buffers.iter().enumerate() {
        if b.uri.is_none() && !(i == 0 && container == Container::Glb && bin.is_some()) {
            return Err(malformed(format!(
                "buffers[{i}] has no uri and is not a GLB's binary chunk"
            )));
        }
    }
    let n = doc.nodes.len();
    let name_of = |i: usize| {
        doc.nodes[i]
            .name
            .clone()
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| format!("node{i}"))
    };

    // The node tree: one parent at most, children that exist, no cycles.
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for (i, node) in doc.nodes.iter().enumerate() {
        for &c in &node.children {
            if c >= n {
                return Err(RigError::Hierarchy(format!(
                    "node {:?} has child {c}, but there are {n} nodes",
                    name_of(i)
                )));
            }
            if c == i || parent[c].is_some() {
                return Err(RigError::Hierarchy(format!(
                    "node {:?} has more than one parent, or is its own child",
                    name_of(c)
                )));
            }
            parent[c] = Some(i);
        }
    }
    // Breadth-first from the parentless nodes; a node not reached is on a cycle.
    let mut order: Vec<usize> = (0..n).filter(|&i| parent[i].is_none()).collect();
    let mut next = 0;
    while next < order.len() {
        let i = order[next];
        next += 1;
        order.extend(doc.nodes[i].children.iter().copied());
    }
    let mut rank = vec![usize::MAX; n];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }

    // The joints: every skin's, in order, once.
    let mut is_joint = vec![false; n];
    let mut joints: Vec<usize> = Vec::new();
    for (s, skin) in doc.skins.iter().enumerate() {
        for &j in &skin.joints {
            if j >= n {
                return Err(RigError::Hierarchy(format!(
                    "skins[{s}] lists joint node {j}, but there are {n} nodes"
                )));
            }
            if !is_joint[j] {
                if joints.len() >= super::MAX_RIG_BONES {
                    return Err(RigError::TooManyBones(joints.len() + 1));
                }
                is_joint[j] = true;
                joints.push(j);
            }
        }
    }
    if joints.is_empty() {
        return Err(RigError::NoBones);
    }
    if let Some(&j) = joints.iter().find(|&&j| rank[j] == usize::MAX) {
        return Err(RigError::Hierarchy(format!(
            "node {:?} is on a cycle of the node tree",
            name_of(j)
        )));
    }
    joints.sort_by_key(|&j| rank[j]);

    // Scene transforms of the joints and their ancestors, parents first.
    let mut world: Vec<Option<Similarity>> = vec![None; n];
    let mut needed = vec![false; n];
    for &j in &joints {
        let mut k = Some(j);
        while let Some(i) = k {
            if needed[i] {
                break;
            }
            needed[i] = true;
            k = parent[i];
        }
    }
    for &i in &order {
        if !needed[i] {
            continue;
        }
        let local = node_local(&doc.nodes[i], &name_of(i))?;
        let w = match parent[i] {
            Some(p) => world[p].unwrap_or_default().then(&local),
            None => local,
        };
        world[i] = Some(w);
    }
    let world_of = |i: usize| world[i].unwrap_or_default();
    // The rest: each joint's bind pose where its skin's inverse bind matrix disagrees with
    // its node (the mesh is skinned to the bind pose), else the nodes'.
    let binds = super::bind_pose::bind_poses(doc, bin)?;
    let size = 1.0
        + joints
            .iter()
            .map(|&j| world_of(j).translation.length())
            .fold(0.0f64, f64::max);
    let rest_of = |j: usize| match binds.get(&j) {
        Some(bind) if !super::bind_pose::same_pose(bind, &world_of(j), size) => *bind,
        _ => world_of(j),
    };

    let bone_index: BTreeMap<usize, usize> =
        joints.iter().enumerate().map(|(b, &j)| (j, b)).collect();
    let mut bones = Vec::with_capacity(joints.len());
    for &j in &joints {
        // The nearest ancestor that is a joint is the bone's parent.
        let mut k = parent[j];
        while let Some(i) = k {
            if is_joint[i] {
                break;
            }
            k = parent[i];
        }
        let node_parent_world = parent[j].map(world_of);
        let (bone_parent, rest_local, node_parent) = match k {
            Some(pj) => (
                Some(bone_index[&pj]),
                rest_of(pj).inverse().then(&rest_of(j)),
                world_of(pj)
                    .inverse()
                    .then(&node_parent_world.unwrap_or_default()),
            ),
            None => (None, rest_of(j), node_parent_world.unwrap_or_default()),
        };
        bones.push(RigBone {
            name: name_of(j),
            parent: bone_parent,
            rest_local,
            node_parent,
            node: Some(j),
            end_site: None,
        });
    }
    let vrm = doc
        .extensions
        .as_ref()
        .map(vrm_bones)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|(name, node)| bone_index.get(&node).map(|&b| (name, b)))
        .collect();
    let skin = super::skin_points::skin_points(doc, bin, &bone_index)?;
    let members = json
        .raw
        .into_iter()
        .map(|(k, v)| (k, v.get().to_string()))
        .collect();
    let document = GltfDocument {
        container,
        members,
        bin: bin.map(<[u8]>::to_vec),
    };
    Rig::new(bones, vrm, skin, RigSource::Gltf(document))
}

impl Rig {
    /// Reads a rig from a binary glTF (`.glb`): the skins' joints and their rest transforms.
    pub fn from_glb(bytes: &[u8]) -> Result<Rig, RigError> {
        let (json, bin) = split_glb(bytes)?;
        read_gltf(json, bin, Container::Glb, None)
    }

    /// Reads a rig from a JSON glTF (`.gltf`) whose buffers and images are embedded (data
    /// URIs).
    pub fn from_gltf(bytes: &[u8]) -> Result<Rig, RigError> {
        if bytes.len() as u64 > MAX_RIG_FILE_BYTES {
            return Err(malformed("the file is larger than 4 GiB"));
        }
        read_gltf(bytes, None, Container::Gltf, None)
    }

    /// Reads a rig from a JSON glTF (`.gltf`) whose external buffers and images `resolve`
    /// reads (given each one's URI, percent-decoded): they are embedded as data URIs in the
    /// document written back, so the output stands alone.
    pub fn from_gltf_with_files(
        bytes: &[u8],
        resolve: &mut FileResolver<'_>,
    ) -> Result<Rig, RigError> {
        if bytes.len() as u64 > MAX_RIG_FILE_BYTES {
            return Err(malformed("the file is larger than 4 GiB"));
        }
        read_gltf(bytes, None, Container::Gltf, Some(resolve))
    }
}
