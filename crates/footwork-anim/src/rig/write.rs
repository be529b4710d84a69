//! Writing a rig's clips: the user's glTF with one animation per clip added (every other
//! member of the document kept as its original JSON text, the binary chunk kept byte for
//! byte and the animation data appended after it), and a BVH of the rig's skeleton.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use base64::Engine as _;
use glam::{DQuat, DVec3};
use serde_json::value::RawValue;
use serde_json::{json, Value};

use super::gltf_read::{Container, GltfDocument, CHUNK_BIN, CHUNK_JSON, GLB_MAGIC};
use super::similarity::Similarity;
use super::{Rig, RigClip, RigError, RigSource};
use crate::bvh::euler_zxy_rad;

/// glTF's component type FLOAT.
const FLOAT: u32 = 5126;

/// The transform of the frame a bone's node is animated in, at a pose.
fn node_parent_frame(rig: &Rig, world: &[Similarity], bone: usize) -> Similarity {
    let b = &rig.bones()[bone];
    match b.parent {
        Some(p) => world[p].then(&b.node_parent),
        None => b.node_parent,
    }
}

/// Every pose of `clips` must hold one transform per bone of `rig`, and every bone index
/// named must be the rig's.
fn check_clips(
    rig: &Rig,
    clips: &[RigClip],
    bones: impl IntoIterator<Item = usize>,
) -> Result<(), RigError> {
    let n = rig.bone_count();
    if let Some(b) = bones.into_iter().find(|&b| b >= n) {
        return Err(RigError::BoneMap(format!(
            "bone index {b}: the rig has {n} bones"
        )));
    }
    for clip in clips {
        if let Some(p) = clip.frames.iter().find(|p| p.world.len() != n) {
            return Err(RigError::WrongPose {
                joints: p.world.len(),
                expected: n,
            });
        }
    }
    Ok(())
}

/// The JSON array of a document member (empty when absent).
fn member_array(doc: &GltfDocument, key: &str) -> Result<Vec<Box<RawValue>>, RigError> {
    match doc.members.get(key) {
        None => Ok(Vec::new()),
        Some(text) => serde_json::from_str(text)
            .map_err(|e| RigError::Malformed(format!("glTF `{key}` is not an array: {e}"))),
    }
}

fn raw(value: &Value) -> Box<RawValue> {
    // A serde_json::Value always serialises to valid JSON.
    RawValue::from_string(value.to_string())
        .unwrap_or_else(|_| RawValue::from_string("null".to_string()).unwrap_or_default())
}

fn push_f32s(bin: &mut Vec<u8>, values: impl IntoIterator<Item = f32>) {
    for v in values {
        bin.extend_from_slice(&v.to_le_bytes());
    }
}

/// Appends one accessor (and its buffer view) of f32 data to the new data.
struct NewData {
    bin: Vec<u8>,
    accessors: Vec<Box<RawValue>>,
    views: Vec<Box<RawValue>>,
    buffer: usize,
    /// Byte offset of `bin` in its buffer.
    base: usize,
    /// The document's accessor and buffer view counts before the new ones.
    first_accessor: usize,
    first_view: usize,
}

impl NewData {
    fn accessor(&mut self, kind: &str, count: usize, data: &[f32], min_max: bool) -> usize {
        let offset = self.bin.len();
        push_f32s(&mut self.bin, data.iter().copied());
        let view = self.first_view + self.views.len();
        self.views.push(raw(&json!({
            "buffer": self.buffer,
            "byteOffset": self.base + offset,
            "byteLength": data.len() * 4,
        })));
        let mut a = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": count,
            "type": kind,
        });
        if min_max {
            let lo = data.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = data.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            a["min"] = json!([lo]);
            a["max"] = json!([hi]);
        }
        self.accessors.push(raw(&a));
        self.first_accessor + self.accessors.len() - 1
    }
}

/// The user's glTF (the rig's source document) with each clip added as an animation of
/// the bones in `animated` (rotations) and of `hips` (rotation and translation). Returns the
/// file's bytes in the container it was read from (GLB or `.gltf`). Deterministic.
pub fn write_rig_gltf(
    rig: &Rig,
    clips: &[RigClip],
    animated: &[usize],
    hips: usize,
) -> Result<Vec<u8>, RigError> {
    let RigSource::Gltf(doc) = rig.source() else {
        return Err(RigError::Unsupported(
            "the rig has no glTF document to add animations to (it was read from BVH or given as parts)".into(),
        ));
    };
    check_clips(rig, clips, animated.iter().copied().chain([hips]))?;
    let mut accessors = member_array(doc, "accessors")?;
    let mut views = member_array(doc, "bufferViews")?;
    let mut buffers = member_array(doc, "buffers")?;
    let mut animations = member_array(doc, "animations")?;
    // The new data goes after the GLB's binary chunk (buffer 0), or into a new buffer.
    let glb_bin = doc.container == Container::Glb && (buffers.is_empty() || doc.bin.is_some());
    let (buffer, base) = if glb_bin {
        let len = doc.bin.as_ref().map_or(0, Vec::len);
        (0, len.div_ceil(4) * 4)
    } else {
        (buffers.len(), 0)
    };
    let mut data = NewData {
        bin: Vec::new(),
        accessors: Vec::new(),
        views: Vec::new(),
        buffer,
        base,
        first_accessor: accessors.len(),
        first_view: views.len(),
    };
    let mut new_animations = Vec::with_capacity(clips.len());
    for clip in clips {
        if clip.frames.is_empty() {
            continue;
        }
        let times: Vec<f32> = (0..clip.frames.len())
            .map(|i| (i as f64 * clip.frame_time_s) as f32)
            .collect();
        let input = data.accessor("SCALAR", times.len(), &times, true);
        let mut channels = Vec::new();
        let mut samplers = Vec::new();
        let mut channel =
            |data: &mut NewData, node: usize, path: &str, kind: &str, values: &[f32]| {
                let count = clip.frames.len();
                let output = data.accessor(kind, count, values, false);
                samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
                channels.push(
                    json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}),
                );
            };
        for &b in animated {
            let Some(node) = rig.bones()[b].node else {
                continue;
            };
            let mut rot = Vec::with_capacity(clip.frames.len() * 4);
            let mut trans = Vec::with_capacity(clip.frames.len() * 3);
            let mut previous = DQuat::IDENTITY;
            for pose in &clip.frames {
                let frame = node_parent_frame(rig, &pose.world, b).inverse();
                let local = frame.then(&pose.world[b]);
                // The same rotation as the previous frame's hemisphere: LINEAR takes the short way.
                let q = if local.rotation.dot(previous) < 0.0 {
                    -local.rotation
                } else {
                    local.rotation
                };
                previous = q;
                rot.extend(q.to_array().map(|c| c as f32));
                trans.extend(local.translation.to_array().map(|c| c as f32));
            }
            channel(&mut data, node, "rotation", "VEC4", &rot);
            if b == hips {
                channel(&mut data, node, "translation", "VEC3", &trans);
            }
        }
        new_animations.push(json!({"name": clip.name, "channels": channels, "samplers": samplers}));
    }
    let NewData {
        bin: new_bin,
        accessors: new_accessors,
        views: new_views,
        ..
    } = data;
    accessors.extend(new_accessors);
    views.extend(new_views);
    animations.extend(new_animations.iter().map(raw));

    let mut out_bin: Option<Vec<u8>> = None;
    if glb_bin {
        let mut bin = doc.bin.clone().unwrap_or_default();
        bin.resize(base, 0);
        bin.extend_from_slice(&new_bin);
        let length = bin.len();
        if buffers.is_empty() {
            buffers.push(raw(&json!({ "byteLength": length })));
        } else {
            let mut b0: Value = serde_json::from_str(buffers[0].get())
                .map_err(|e| RigError::Malformed(format!("glTF buffers[0]: {e}")))?;
            b0["byteLength"] = json!(length);
            buffers[0] = raw(&b0);
        }
        out_bin = Some(bin);
    } else {
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&new_bin)
        );
        buffers.push(raw(&json!({ "byteLength": new_bin.len(), "uri": uri })));
    }
    let mut members: BTreeMap<String, String> = doc.members.clone();
    let arr = |v: &[Box<RawValue>]| {
        let mut s = String::from("[");
        for (i, x) in v.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(x.get());
        }
        s.push(']');
        s
    };
    members.insert("accessors".into(), arr(&accessors));
    members.insert("bufferViews".into(), arr(&views));
    members.insert("buffers".into(), arr(&buffers));
    members.insert("animations".into(), arr(&animations));
    let mut json_text = String::from("{");
    for (i, (k, v)) in members.iter().enumerate() {
        if i > 0 {
            json_text.push(',');
        }
        json_text.push_str(&serde_json::to_string(k).unwrap_or_default());
        json_text.push(':');
        json_text.push_str(v);
    }
    json_text.push('}');
    match doc.container {
        Container::Gltf => Ok(json_text.into_bytes()),
        Container::Glb => glb_bytes(json_text.into_bytes(), out_bin),
    }
}

/// A GLB from its JSON and binary chunk (each padded to 4 bytes as the format requires).
fn glb_bytes(mut json: Vec<u8>, bin: Option<Vec<u8>>) -> Result<Vec<u8>, RigError> {
    json.resize(json.len().next_multiple_of(4), b' ');
    let bin = bin.map(|mut b| {
        b.resize(b.len().next_multiple_of(4), 0);
        b
    });
    let total = 12 + 8 + json.len() + bin.as_ref().map_or(0, |b| 8 + b.len());
    let total32 = u32::try_from(total)
        .map_err(|_| RigError::Unsupported("the GLB would exceed 4 GiB".into()))?;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(&GLB_MAGIC.to_le_bytes());
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total32.to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
    out.extend_from_slice(&json);
    if let Some(b) = bin {
        out.extend_from_slice(&(b.len() as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(&b);
    }
    Ok(out)
}

/// A BVH name: whitespace replaced by `_` (BVH names are single words).
fn bvh_name(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect()
}

/// The BVH of the rig's skeleton (the tree under the bone `root`, the hips: BVH moves its
/// root only, so bones above the hips, as the Unreal mannequin's `root`, and trees beside
/// them are left out) playing `clip`: offsets are the rest pose's in the rig's scene axes and
/// units; each joint's rotation is its turn from rest relative to its parent's (channels
/// `Zrotation Xrotation Yrotation`, degrees; the root adds `Xposition Yposition Zposition`).
pub fn rig_bvh(rig: &Rig, clip: &RigClip, root: usize) -> Result<String, RigError> {
    check_clips(rig, std::slice::from_ref(clip), [root])?;
    let bones = rig.bones();
    let rest = rig.rest_world();
    // The bones of root's tree, in order (parents come first, so one pass finds them).
    let children = |j: usize| (0..bones.len()).filter(move |&c| bones[c].parent == Some(j));
    let mut order = Vec::new();
    let mut out = String::from("HIERARCHY\n");
    // Depth-first with an explicit stack: (bone, depth, closing).
    let mut stack: Vec<(usize, usize, bool)> = vec![(root, 0, false)];
    while let Some((j, depth, closing)) = stack.pop() {
        let pad = "  ".repeat(depth);
        if closing {
            let _ = writeln!(out, "{pad}}}");
            continue;
        }
        order.push(j);
        // The root's offset is zero: its position channels place it (as readers add the two).
        let offset = match bones[j].parent {
            Some(p) if j != root => rest[j].translation - rest[p].translation,
            _ => DVec3::ZERO,
        };
        let keyword = if j == root { "ROOT" } else { "JOINT" };
        let _ = writeln!(out, "{pad}{keyword} {}", bvh_name(&bones[j].name));
        let _ = writeln!(out, "{pad}{{");
        let _ = writeln!(
            out,
            "{pad}  OFFSET {:.6} {:.6} {:.6}",
            offset.x, offset.y, offset.z
        );
        if j == root {
            let _ = writeln!(
                out,
                "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            );
        } else {
            let _ = writeln!(out, "{pad}  CHANNELS 3 Zrotation Xrotation Yrotation");
        }
        let kids: Vec<usize> = children(j).collect();
        if kids.is_empty() {
            let end = bones[j]
                .end_site
                .map_or(DVec3::ZERO, |e| rest[j].apply(e) - rest[j].translation);
            let _ = writeln!(out, "{pad}  End Site");
            let _ = writeln!(out, "{pad}  {{");
            let _ = writeln!(
                out,
                "{pad}    OFFSET {:.6} {:.6} {:.6}",
                end.x, end.y, end.z
            );
            let _ = writeln!(out, "{pad}  }}");
        }
        stack.push((j, depth, true));
        for &c in kids.iter().rev() {
            stack.push((c, depth + 1, false));
        }
    }
    let _ = writeln!(out, "MOTION");
    let _ = writeln!(out, "Frames: {}", clip.frames.len());
    let _ = writeln!(out, "Frame Time: {:.6}", clip.frame_time_s);
    let mut delta = vec![DQuat::IDENTITY; bones.len()];
    for pose in &clip.frames {
        for &j in &order {
            delta[j] = (pose.world[j].rotation * rest[j].rotation.conjugate()).normalize();
        }
        let mut line = String::new();
        for &j in &order {
            let local = match bones[j].parent {
                Some(p) if j != root => delta[p].conjugate() * delta[j],
                _ => {
                    let t = pose.world[j].translation;
                    let _ = write!(line, "{:.6} {:.6} {:.6} ", t.x, t.y, t.z);
                    delta[j]
                }
            };
            let (z, x, y) = euler_zxy_rad(local);
            let _ = write!(
                line,
                "{:.6} {:.6} {:.6} ",
                z.to_degrees(),
                x.to_degrees(),
                y.to_degrees()
            );
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    Ok(out)
}
