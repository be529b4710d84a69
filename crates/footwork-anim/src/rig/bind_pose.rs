//! The skins' bind pose: each joint's scene transform when the mesh was bound, the inverse of
//! its inverse bind matrix. A file whose nodes are saved in another pose than the bind one
//! (a character exported mid-animation, or posed in the editor after skinning) has its mesh
//! skinned to the bind pose, so the bind pose is the rig's rest where the two disagree.
//!
//! The matrices are read from the file's buffers (the GLB's binary chunk, or data URIs once
//! external files are embedded), every offset and count checked against what the file holds:
//! memory stays bounded by the file's size.

use std::collections::BTreeMap;

use base64::Engine as _;
use glam::DMat4;

use super::gltf_json::{Buffer, DocJson};
use super::similarity::Similarity;
use super::RigError;

/// glTF's component type FLOAT.
const FLOAT: u32 = 5126;

/// Bytes of one MAT4 of floats.
const MAT4_BYTES: usize = 64;

/// A decomposed inverse bind matrix may differ from a similarity by this much (per entry,
/// relative to its scale): f32 storage of a rotation and uniform scale.
const SIMILARITY_TOLERANCE: f64 = 1.0e-4;

pub(super) fn malformed(m: impl Into<String>) -> RigError {
    RigError::Malformed(m.into())
}

/// The bytes of buffer `i`: the GLB's binary chunk for a buffer without a uri, else its
/// data URI decoded.
pub(super) fn buffer_bytes<'a>(
    buffers: &[Buffer],
    i: usize,
    bin: Option<&'a [u8]>,
    decoded: &'a mut BTreeMap<usize, Vec<u8>>,
) -> Result<&'a [u8], RigError> {
    let b = buffers
        .get(i)
        .ok_or_else(|| malformed(format!("buffers[{i}] does not exist")))?;
    match &b.uri {
        None => bin.ok_or_else(|| malformed(format!("buffers[{i}] has no data"))),
        Some(uri) => match decoded.entry(i) {
            std::collections::btree_map::Entry::Occupied(e) => Ok(e.into_mut().as_slice()),
            std::collections::btree_map::Entry::Vacant(e) => {
                let data = uri
                    .strip_prefix("data:")
                    .and_then(|rest| rest.split_once(";base64,"))
                    .map(|(_, d)| d)
                    .ok_or_else(|| {
                        malformed(format!("buffers[{i}]: a base64 data URI was expected"))
                    })?;
                let bytes = base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .map_err(|e| malformed(format!("buffers[{i}]: bad base64: {e}")))?;
                Ok(e.insert(bytes).as_slice())
            }
        },
    }
}

/// The matrices of accessor `a` (FLOAT MAT4, column-major).
fn matrices(
    doc: &DocJson,
    a: usize,
    bin: Option<&[u8]>,
    decoded: &mut BTreeMap<usize, Vec<u8>>,
) -> Result<Vec<DMat4>, RigError> {
    let acc = doc
        .accessors
        .get(a)
        .ok_or_else(|| malformed(format!("inverseBindMatrices: accessor {a} does not exist")))?;
    if acc.component_type != FLOAT || acc.kind != "MAT4" {
        return Err(malformed(format!(
            "accessors[{a}] (inverse bind matrices): {} {}: allowed FLOAT (5126) MAT4",
            acc.component_type, acc.kind
        )));
    }
    let Some(v) = acc.buffer_view else {
        // No buffer view: every matrix is zero (the specification's default), no pose.
        return Err(malformed(format!(
            "accessors[{a}] (inverse bind matrices) has no bufferView"
        )));
    };
    let view = doc
        .buffer_views
        .get(v)
        .ok_or_else(|| malformed(format!("accessors[{a}]: bufferView {v} does not exist")))?;
    let stride = view.byte_stride.unwrap_or(MAT4_BYTES).max(MAT4_BYTES);
    let bytes = buffer_bytes(&doc.buffers, view.buffer, bin, decoded)?;
    let view_end = view
        .byte_offset
        .checked_add(view.byte_length)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| {
            malformed(format!(
                "bufferViews[{v}] reaches past the end of buffer {} ({} bytes)",
                view.buffer,
                bytes.len()
            ))
        })?;
    let data = &bytes[view.byte_offset..view_end];
    let needed = acc
        .count
        .checked_sub(1)
        .map_or(Some(0), |last| {
            last.checked_mul(stride)?
                .checked_add(MAT4_BYTES)?
                .checked_add(acc.byte_offset)
        })
        .filter(|&n| n <= data.len())
        .ok_or_else(|| {
            malformed(format!(
                "accessors[{a}]: {} matrices do not fit in bufferViews[{v}] ({} bytes)",
                acc.count,
                data.len()
            ))
        })?;
    debug_assert!(needed <= data.len());
    Ok((0..acc.count)
        .map(|k| {
            let at = acc.byte_offset + k * stride;
            let mut m = [0.0f64; 16];
            for (c, x) in m.iter_mut().enumerate() {
                let b = &data[at + 4 * c..at + 4 * c + 4];
                *x = f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
            }
            DMat4::from_cols_array(&m)
        })
        .collect())
}

/// A matrix as a similarity, if it is one (within f32 storage).
fn similarity_of(m: DMat4) -> Option<Similarity> {
    if !m.is_finite() || m.row(3) != glam::DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return None;
    }
    let (s, r, t) = m.to_scale_rotation_translation();
    let scale = s.x;
    let rebuilt = DMat4::from_scale_rotation_translation(glam::DVec3::splat(scale), r, t);
    let err = (rebuilt - m)
        .to_cols_array()
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let ok = scale > 0.0 && err <= SIMILARITY_TOLERANCE * (1.0 + scale + t.abs().max_element());
    ok.then(|| Similarity {
        translation: t,
        rotation: r.normalize(),
        scale,
    })
}

/// The bind pose of each joint node that a skin gives one for (the first skin listing it):
/// node index -> scene transform. Matrices that are not similarities (a skin bound with
/// shear) are left out: those joints keep their nodes' transforms.
pub(crate) fn bind_poses(
    doc: &DocJson,
    bin: Option<&[u8]>,
) -> Result<BTreeMap<usize, Similarity>, RigError> {
    let mut decoded = BTreeMap::new();
    let mut out = BTreeMap::new();
    for (s, skin) in doc.skins.iter().enumerate() {
        let Some(a) = skin.inverse_bind_matrices else {
            continue;
        };
        let ms = matrices(doc, a, bin, &mut decoded)?;
        if ms.len() < skin.joints.len() {
            return Err(malformed(format!(
                "skins[{s}]: {} inverse bind matrices for {} joints",
                ms.len(),
                skin.joints.len()
            )));
        }
        for (&j, m) in skin.joints.iter().zip(&ms) {
            if out.contains_key(&j) {
                continue;
            }
            if let Some(bind) = similarity_of(m.inverse()) {
                if bind.check().is_ok() {
                    out.insert(j, bind);
                }
            }
        }
    }
    Ok(out)
}

/// Whether two scene transforms of a joint are the same pose, up to f32 storage: the
/// translation within `1e-5` of the rig's size `size`, the rotation within 1e-4 rad, the
/// scale within 1e-4 of itself.
pub(crate) fn same_pose(a: &Similarity, b: &Similarity, size: f64) -> bool {
    let dt = (a.translation - b.translation).length();
    let angle = a.rotation.angle_between(b.rotation);
    let ds = (a.scale - b.scale).abs();
    dt <= 1.0e-5 * size && angle <= 1.0e-4 && ds <= 1.0e-4 * a.scale.abs()
}
