//! The skinned meshes' vertices at rest, each with the bone that carries most of its weight:
//! where a rig's skin is (the sole under a foot is the lowest vertex weighted to the foot's
//! bones, which may be below the ball joint: a shoe's sole, a heel).
//!
//! A skinned mesh's vertices are in the skin's bind space, which is the scene's (glTF ignores
//! the mesh node's transform for skinned meshes), and the rig's rest is the bind pose, so a
//! vertex's position at rest is its `POSITION`. Read bounds-checked from the file's buffers;
//! primitives with sparse, quantized or missing attributes are left out (the rig is then
//! measured at its joints).

use std::collections::BTreeMap;

use glam::DVec3;

use super::bind_pose::{buffer_bytes, malformed};
use super::gltf_json::DocJson;
use super::RigError;

/// glTF component types.
const FLOAT: u32 = 5126;
const UNSIGNED_BYTE: u32 = 5121;
const UNSIGNED_SHORT: u32 = 5123;

/// A vertex of a skinned mesh at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkinPoint {
    /// Position, scene space and units.
    pub position_scene: DVec3,
    /// Index of the rig bone with the largest weight on it.
    pub bone: usize,
}

/// The rows of accessor `a` (`width` components each, as f64; normalized integers in
/// [0, 1]), or `None` for a sparse accessor, one without a buffer view, or one of another
/// type or component type than FLOAT, UNSIGNED_SHORT or UNSIGNED_BYTE. Every offset is
/// checked against the buffer before anything is allocated.
fn rows(
    doc: &DocJson,
    a: usize,
    width: usize,
    bin: Option<&[u8]>,
    decoded: &mut BTreeMap<usize, Vec<u8>>,
) -> Result<Option<Vec<[f64; 4]>>, RigError> {
    let acc = doc
        .accessors
        .get(a)
        .ok_or_else(|| malformed(format!("accessor {a} does not exist")))?;
    let kind_width = match acc.kind.as_str() {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        _ => 0,
    };
    let size = match acc.component_type {
        FLOAT => 4,
        UNSIGNED_SHORT => 2,
        UNSIGNED_BYTE => 1,
        _ => 0,
    };
    // Other layouts (quantized positions, an extension's types) are not read: the rig is
    // then measured at its joints.
    if kind_width != width || size == 0 {
        return Ok(None);
    }
    let (Some(v), None) = (acc.buffer_view, &acc.sparse) else {
        return Ok(None);
    };
    let view = doc
        .buffer_views
        .get(v)
        .ok_or_else(|| malformed(format!("accessors[{a}]: bufferView {v} does not exist")))?;
    let element = width * size;
    let stride = view.byte_stride.unwrap_or(element);
    if stride < element {
        return Err(malformed(format!(
            "bufferViews[{v}]: byteStride {stride} is less than accessors[{a}]'s element ({element} bytes)"
        )));
    }
    let bytes = buffer_bytes(&doc.buffers, view.buffer, bin, decoded)?;
    let data = view
        .byte_offset
        .checked_add(view.byte_length)
        .filter(|&e| e <= bytes.len())
        .map(|e| &bytes[view.byte_offset..e])
        .ok_or_else(|| {
            malformed(format!(
                "bufferViews[{v}] reaches past the end of buffer {} ({} bytes)",
                view.buffer,
                bytes.len()
            ))
        })?;
    acc.count
        .checked_sub(1)
        .map_or(Some(0), |last| {
            last.checked_mul(stride)?
                .checked_add(element)?
                .checked_add(acc.byte_offset)
        })
        .filter(|&n| n <= data.len())
        .ok_or_else(|| {
            malformed(format!(
                "accessors[{a}]: {} elements do not fit in bufferViews[{v}] ({} bytes)",
                acc.count,
                data.len()
            ))
        })?;
    let scale = match (acc.component_type, acc.normalized) {
        (UNSIGNED_SHORT, true) => 1.0 / 65535.0,
        (UNSIGNED_BYTE, true) => 1.0 / 255.0,
        _ => 1.0,
    };
    Ok(Some(
        (0..acc.count)
            .map(|k| {
                let at = acc.byte_offset + k * stride;
                let mut row = [0.0f64; 4];
                for (c, x) in row.iter_mut().enumerate().take(width) {
                    let b = &data[at + c * size..at + (c + 1) * size];
                    *x = match size {
                        4 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                        2 => f64::from(u16::from_le_bytes([b[0], b[1]])) * scale,
                        _ => f64::from(b[0]) * scale,
                    };
                }
                row
            })
            .collect(),
    ))
}

/// Every skinned primitive's vertices with their heaviest bone (`bone_of`: glTF node -> rig
/// bone). Vertices whose weights are all zero or not finite are left out.
pub(crate) fn skin_points(
    doc: &DocJson,
    bin: Option<&[u8]>,
    bone_of: &BTreeMap<usize, usize>,
) -> Result<Vec<SkinPoint>, RigError> {
    let mut decoded = BTreeMap::new();
    let mut out = Vec::new();
    for (n, node) in doc.nodes.iter().enumerate() {
        let (Some(m), Some(s)) = (node.mesh, node.skin) else {
            continue;
        };
        let mesh = doc
            .meshes
            .get(m)
            .ok_or_else(|| malformed(format!("nodes[{n}]: mesh {m} does not exist")))?;
        let skin = doc
            .skins
            .get(s)
            .ok_or_else(|| malformed(format!("nodes[{n}]: skin {s} does not exist")))?;
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let at = |k: &str| prim.attributes.get(k).copied();
            let (Some(pa), Some(ja), Some(wa)) = (at("POSITION"), at("JOINTS_0"), at("WEIGHTS_0"))
            else {
                continue;
            };
            let (Some(pos), Some(joints), Some(weights)) = (
                rows(doc, pa, 3, bin, &mut decoded)?,
                rows(doc, ja, 4, bin, &mut decoded)?,
                rows(doc, wa, 4, bin, &mut decoded)?,
            ) else {
                continue;
            };
            if joints.len() != pos.len() || weights.len() != pos.len() {
                return Err(malformed(format!(
                    "meshes[{m}].primitives[{p}]: {} positions, {} joints, {} weights",
                    pos.len(),
                    joints.len(),
                    weights.len()
                )));
            }
            for ((x, j), w) in pos.iter().zip(&joints).zip(&weights) {
                let Some(k) = (0..4)
                    .filter(|&k| w[k].is_finite() && w[k] > 0.0)
                    .reduce(|a, b| if w[b] > w[a] { b } else { a })
                else {
                    continue;
                };
                let node_of_joint = skin.joints.get(j[k] as usize).ok_or_else(|| {
                    malformed(format!(
                        "meshes[{m}].primitives[{p}]: JOINTS_0 names joint {} of skins[{s}]'s {}",
                        j[k],
                        skin.joints.len()
                    ))
                })?;
                let position = DVec3::new(x[0], x[1], x[2]);
                if let (Some(&bone), true) = (bone_of.get(node_of_joint), position.is_finite()) {
                    out.push(SkinPoint {
                        position_scene: position,
                        bone,
                    });
                }
            }
        }
    }
    Ok(out)
}
