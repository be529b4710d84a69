//! glTF 2.0 binary (`.glb`) export: the character as a skinned mesh (one box per bone,
//! rigidly weighted to its joint), its skeleton, and the world (terrain as a mesh sampled
//! from the height function around the path, stairs and blocks as boxes, the bridge's
//! planks as nodes), with one animation clip that moves the joints and the planks.
//!
//! Written by hand: the JSON chunk with `serde_json` (sorted keys, so the same recording
//! gives the same bytes), the binary chunk little-endian. Units metres, +Y up, the
//! character faces +Z: glTF's own conventions, so no axis conversion. All output is f32.

use glam::{DMat4, DQuat, DVec3};
use serde_json::{json, Value};

use footwork_core::{Terrain, TerrainPiece};

use crate::error::{poses_of, ExportError};
use crate::ik::perpendicular_toward;
use crate::pose::PoseStyle;
use crate::record::{Recording, WorldGeometry};

/// Options of the glTF export.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlbOptions {
    /// Style of the pose (arm swing, head).
    pub style: PoseStyle,
    /// Spacing of the terrain mesh's samples, m (raised if the area needs more than
    /// 250 000 samples).
    pub terrain_cell_m: f64,
    /// How far the terrain mesh reaches beyond the path (CoM and feet), m.
    pub terrain_margin_m: f64,
}

impl Default for GlbOptions {
    fn default() -> Self {
        Self {
            style: PoseStyle::default(),
            terrain_cell_m: 0.1,
            terrain_margin_m: 2.0,
        }
    }
}

// glTF enums.
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The binary chunk being filled, with its buffer views and accessors.
#[derive(Default)]
struct BinBuilder {
    bytes: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl BinBuilder {
    /// Appends a 4-byte aligned buffer view; returns its index.
    fn view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        while self.bytes.len() & 3 != 0 {
            self.bytes.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A float accessor of `components`-wide elements (`kind`: SCALAR, VEC3, VEC4, MAT4),
    /// with min and max when `bounds` (required for positions and animation inputs).
    fn floats(
        &mut self,
        values: &[f32],
        components: usize,
        kind: &str,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&data, target);
        let mut a = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": values.len() / components,
            "type": kind,
        });
        if bounds {
            let mut min = vec![f32::INFINITY; components];
            let mut max = vec![f32::NEG_INFINITY; components];
            for chunk in values.chunks_exact(components) {
                for (c, v) in chunk.iter().enumerate() {
                    min[c] = min[c].min(*v);
                    max[c] = max[c].max(*v);
                }
            }
            a["min"] = json!(min);
            a["max"] = json!(max);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// A u32 index accessor.
    fn indices(&mut self, values: &[u32]) -> usize {
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&data, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_INT,
            "count": values.len(),
            "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }

    /// A u16 VEC4 accessor (skin joint indices).
    fn joints(&mut self, values: &[u16]) -> usize {
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&data, Some(ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_SHORT,
            "count": values.len() / 4,
            "type": "VEC4",
        }));
        self.accessors.len() - 1
    }
}

/// Triangle mesh data before it goes into the buffer.
#[derive(Default)]
struct MeshData {
    positions: Vec<f32>,
    normals: Vec<f32>,
    indices: Vec<u32>,
    /// Joint of each vertex (skinned meshes only).
    joints: Vec<u16>,
}

fn unit_f32(v: DVec3) -> [f32; 3] {
    let f = v.as_vec3().normalize_or(glam::Vec3::Y);
    [f.x, f.y, f.z]
}

impl MeshData {
    fn vertex_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// A box at `center` with right-handed unit `axes` and `half` extents along them, flat
    /// shaded (4 vertices per face, outward normals, counter-clockwise faces).
    fn push_box(&mut self, center: DVec3, axes: [DVec3; 3], half: [f64; 3], joint: Option<u16>) {
        for i in 0..3 {
            for sign in [1.0, -1.0] {
                let n = axes[i] * sign;
                // Tangents with t1 x t2 = n.
                let (a, b) = ((i + 1) % 3, (i + 2) % 3);
                let (t1, h1, t2, h2) = if sign > 0.0 {
                    (axes[a], half[a], axes[b], half[b])
                } else {
                    (axes[b], half[b], axes[a], half[a])
                };
                let base = self.vertex_count() as u32;
                let face = center + n * half[i];
                for (s1, s2) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    let p = face + t1 * (s1 * h1) + t2 * (s2 * h2);
                    self.positions
                        .extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
                    self.normals.extend_from_slice(&unit_f32(n));
                    if let Some(j) = joint {
                        self.joints.extend_from_slice(&[j, 0, 0, 0]);
                    }
                }
                self.indices.extend_from_slice(&[
                    base,
                    base + 1,
                    base + 2,
                    base,
                    base + 2,
                    base + 3,
                ]);
            }
        }
    }

    /// Puts the mesh in the buffer; returns the glTF mesh JSON.
    fn write(&self, bin: &mut BinBuilder, name: &str, material: usize) -> Value {
        let position = bin.floats(&self.positions, 3, "VEC3", true, Some(ARRAY_BUFFER));
        let normal = bin.floats(&self.normals, 3, "VEC3", false, Some(ARRAY_BUFFER));
        let mut attributes = json!({"POSITION": position, "NORMAL": normal});
        if !self.joints.is_empty() {
            attributes["JOINTS_0"] = json!(bin.joints(&self.joints));
            let weights: Vec<f32> = (0..self.vertex_count())
                .flat_map(|_| [1.0, 0.0, 0.0, 0.0])
                .collect();
            attributes["WEIGHTS_0"] =
                json!(bin.floats(&weights, 4, "VEC4", false, Some(ARRAY_BUFFER)));
        }
        let indices = bin.indices(&self.indices);
        json!({
            "name": name,
            "primitives": [{"attributes": attributes, "indices": indices, "material": material}],
        })
    }
}

/// Right-handed unit axes with the first along `dir` (any length; +Y if zero).
fn axes_along(dir: DVec3) -> [DVec3; 3] {
    let u = dir.normalize_or(DVec3::Y);
    let v = perpendicular_toward(u, DVec3::Z);
    [u, v, u.cross(v)]
}

/// The character's boxes in the bind pose (root `root_height_m` above the origin).
fn character_mesh(recording: &Recording, root_height_m: f64) -> MeshData {
    let skeleton = &recording.skeleton;
    let rest: Vec<DVec3> = skeleton
        .rest_positions_model_m()
        .into_iter()
        .map(|p| p + DVec3::Y * root_height_m)
        .collect();
    let mut mesh = MeshData::default();
    for j in 0..skeleton.joint_count() {
        let r = skeleton.display_radii_m()[j];
        if r <= 0.0 {
            continue;
        }
        // The bone runs to the first child, or to the end site of a leaf.
        let start = rest[j];
        let end = match skeleton.children(j).next() {
            Some(c) => rest[c],
            None => start + skeleton.end_sites_m()[j].unwrap_or_default(),
        };
        let bone = end - start;
        let len = bone.length();
        let (center, half_len) = if len > 1.0e-6 {
            (0.5 * (start + end), 0.5 * len)
        } else {
            (start, r)
        };
        mesh.push_box(center, axes_along(bone), [half_len, r, r], Some(j as u16));
    }
    mesh
}

/// World area (x min, z min, x max, z max) covering the path plus `margin`.
fn path_bounds(recording: &Recording, margin: f64) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for f in &recording.frames {
        for p in [f.com_pos_world, f.feet[0].pos_world, f.feet[1].pos_world] {
            b = (b.0.min(p.x), b.1.min(p.z), b.2.max(p.x), b.3.max(p.z));
        }
    }
    let m = if margin.is_finite() {
        margin.clamp(0.0, 1.0e3)
    } else {
        2.0
    };
    (b.0 - m, b.1 - m, b.2 + m, b.3 + m)
}

/// Heights below this are the terrain's bottomless void, m.
const VOID_M: f64 = -999.0;

/// The terrain's smooth pieces (flat, ramps, hills, grids) as a height-field mesh; stairs
/// and blocks are drawn as boxes instead. `None` where nothing is drawn.
fn terrain_mesh(terrain: &Terrain, area: (f64, f64, f64, f64), cell_m: f64) -> Option<MeshData> {
    let smooth = Terrain {
        pieces: terrain
            .pieces
            .iter()
            .filter(|p| !matches!(p, TerrainPiece::Stairs { .. } | TerrainPiece::Block { .. }))
            .cloned()
            .collect(),
    };
    // Only stairs or blocks: no ground around them (an empty list is flat ground at 0).
    if smooth.pieces.is_empty() && !terrain.pieces.is_empty() {
        return None;
    }
    let (x0, z0, x1, z1) = area;
    let mut cell = if cell_m.is_finite() {
        cell_m.clamp(0.01, 100.0)
    } else {
        0.1
    };
    // At most 500 x 500 samples.
    cell = cell.max((x1 - x0) / 499.0).max((z1 - z0) / 499.0);
    let nx = ((x1 - x0) / cell).ceil() as usize + 1;
    let nz = ((z1 - z0) / cell).ceil() as usize + 1;
    let mut mesh = MeshData::default();
    let mut heights = Vec::with_capacity(nx * nz);
    for iz in 0..nz {
        for ix in 0..nx {
            let (x, z) = (x0 + ix as f64 * cell, z0 + iz as f64 * cell);
            let (h, n) = smooth.sample(x, z);
            heights.push(h);
            mesh.positions
                .extend_from_slice(&[x as f32, h.max(VOID_M) as f32, z as f32]);
            mesh.normals.extend_from_slice(&unit_f32(n));
        }
    }
    // Two triangles per cell, facing +Y, skipping cells over the void.
    for iz in 0..nz - 1 {
        for ix in 0..nx - 1 {
            let i = |dx: usize, dz: usize| ((iz + dz) * nx + ix + dx) as u32;
            let corners = [i(0, 0), i(1, 0), i(0, 1), i(1, 1)];
            if corners.iter().any(|&k| heights[k as usize] <= VOID_M) {
                continue;
            }
            mesh.indices
                .extend_from_slice(&[i(0, 0), i(0, 1), i(1, 0), i(1, 0), i(0, 1), i(1, 1)]);
        }
    }
    (!mesh.indices.is_empty()).then_some(mesh)
}

/// Stairs and blocks as solid boxes from the ground below them up to their tops, stairs as
/// wide as the drawn area.
fn step_boxes(terrain: &Terrain, area: (f64, f64, f64, f64)) -> Option<MeshData> {
    let mut mesh = MeshData::default();
    let floor = |x: f64, z: f64, top: f64| {
        let smooth = Terrain {
            pieces: terrain
                .pieces
                .iter()
                .filter(|p| matches!(p, TerrainPiece::Flat { .. }))
                .cloned()
                .collect(),
        };
        let h = if smooth.pieces.is_empty() {
            top - 0.5
        } else {
            smooth.height(x, z)
        };
        h.min(top)
    };
    let solid = |mesh: &mut MeshData,
                 center_xz: (f64, f64),
                 heading: f64,
                 half_xz: (f64, f64),
                 top: f64| {
        let bottom = floor(center_xz.0, center_xz.1, top);
        if top - bottom < 1.0e-6 || half_xz.0 <= 0.0 || half_xz.1 <= 0.0 {
            return;
        }
        let rot = DQuat::from_rotation_y(heading);
        let center = DVec3::new(center_xz.0, 0.5 * (top + bottom), center_xz.1);
        mesh.push_box(
            center,
            [rot * DVec3::X, DVec3::Y, rot * DVec3::Z],
            [half_xz.0, 0.5 * (top - bottom), half_xz.1],
            None,
        );
    };
    let (x0, z0, x1, z1) = area;
    for piece in &terrain.pieces {
        match piece {
            TerrainPiece::Block {
                min_xz,
                max_xz,
                top_m,
            } => solid(
                &mut mesh,
                (0.5 * (min_xz.x + max_xz.x), 0.5 * (min_xz.y + max_xz.y)),
                0.0,
                (0.5 * (max_xz.x - min_xz.x), 0.5 * (max_xz.y - min_xz.y)),
                *top_m,
            ),
            TerrainPiece::Stairs {
                start_xz,
                heading_rad,
                rise_m,
                run_m,
                steps_up,
                top_length_m,
                steps_down,
            } => {
                let dir = footwork_core::terrain::heading_dir_xz(*heading_rad);
                let lateral = glam::DVec2::new(dir.y, -dir.x);
                // Sideways the stairs are infinite: draw them across the area.
                let corners = [(x0, z0), (x1, z0), (x0, z1), (x1, z1)];
                let offs = corners.map(|(x, z)| (glam::DVec2::new(x, z) - *start_xz).dot(lateral));
                let (lo, hi) = offs
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &o| {
                        (a.0.min(o), a.1.max(o))
                    });
                let mid_lat = 0.5 * (lo + hi);
                let half_lat = 0.5 * (hi - lo);
                // Treads (s from, s to, top height) as the core's height function has them.
                let up_len = f64::from(*steps_up) * run_m;
                let top_h = f64::from(*steps_up) * rise_m;
                let mut treads: Vec<(f64, f64, f64)> = (0..*steps_up)
                    .map(|k| {
                        (
                            f64::from(k) * run_m,
                            f64::from(k + 1) * run_m,
                            f64::from(k + 1) * rise_m,
                        )
                    })
                    .collect();
                treads.push((up_len, up_len + top_length_m, top_h));
                let down0 = up_len + top_length_m;
                treads.extend((0..*steps_down).map(|k| {
                    (
                        down0 + f64::from(k) * run_m,
                        down0 + f64::from(k + 1) * run_m,
                        top_h - f64::from(k + 1) * rise_m,
                    )
                }));
                for (s0, s1, top) in treads {
                    let c = *start_xz + dir * (0.5 * (s0 + s1)) + lateral * mid_lat;
                    solid(
                        &mut mesh,
                        (c.x, c.y),
                        *heading_rad,
                        (half_lat, 0.5 * (s1 - s0)),
                        top,
                    );
                }
            }
            _ => {}
        }
    }
    (!mesh.indices.is_empty()).then_some(mesh)
}

fn material(name: &str, rgba: [f32; 4]) -> Value {
    json!({
        "name": name,
        "pbrMetallicRoughness": {"baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 0.9},
    })
}

fn quat_f32(q: DQuat) -> [f32; 4] {
    let q = q.as_quat().normalize();
    [q.x, q.y, q.z, q.w]
}

/// Quaternions of one channel as f32 [x, y, z, w], each in the hemisphere of the previous so
/// that linear interpolation takes the short way.
fn continuous_quats(rotations: impl Iterator<Item = DQuat>) -> Vec<f32> {
    let mut prev = DQuat::IDENTITY;
    let mut out = Vec::new();
    for q in rotations {
        let q = if q.dot(prev) < 0.0 { -q } else { q };
        out.extend_from_slice(&quat_f32(q));
        prev = q;
    }
    out
}

fn vec3_f32(v: DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Packs a JSON text and a binary chunk into a GLB container (12-byte header, JSON chunk
/// padded with spaces, BIN chunk padded with zeros, all 4-byte aligned).
fn glb_container(json_text: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| (4 - n % 4) % 4;
    let json_len = json_text.len() + pad(json_text.len());
    let bin_len = bin.len() + pad(bin.len());
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json_text);
    out.extend(std::iter::repeat_n(b' ', pad(json_text.len())));
    if !bin.is_empty() {
        out.extend_from_slice(&(bin_len as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
        out.extend(std::iter::repeat_n(0u8, pad(bin.len())));
    }
    out
}

/// Writes the recording and its world as GLB with the default [`GlbOptions`].
pub fn to_glb(recording: &Recording, geometry: &WorldGeometry) -> Result<Vec<u8>, ExportError> {
    to_glb_with(recording, geometry, &GlbOptions::default())
}

/// Writes the recording and its world as GLB. Deterministic: the same inputs give the same
/// bytes.
pub fn to_glb_with(
    recording: &Recording,
    geometry: &WorldGeometry,
    options: &GlbOptions,
) -> Result<Vec<u8>, ExportError> {
    let poses = poses_of(recording, &options.style)?;
    let skeleton = &recording.skeleton;
    let n = skeleton.joint_count();
    let root_height = skeleton.rest_root_height_m();
    let mut bin = BinBuilder::default();
    let mut meshes = Vec::new();
    let mut nodes = Vec::new();
    let mut scene_nodes = Vec::new();
    // Materials are added with the first mesh that uses them (no unused objects).
    let mut materials = Vec::new();

    // The skinned character: mesh node first, then the joint nodes (joint j is node 1 + j)
    // in the bind pose.
    materials.push(material("character", [0.85, 0.55, 0.35, 1.0]));
    meshes.push(character_mesh(recording, root_height).write(&mut bin, "character", 0));
    nodes.push(json!({"name": "Character", "mesh": 0, "skin": 0}));
    scene_nodes.push(0);
    let rest_model = skeleton.rest_positions_model_m();
    for j in 0..n {
        let translation = if j == 0 {
            DVec3::Y * root_height
        } else {
            skeleton.rest_offsets_m()[j]
        };
        let mut node = json!({"name": skeleton.names()[j], "translation": vec3_f32(translation)});
        let children: Vec<usize> = skeleton.children(j).map(|c| 1 + c).collect();
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        nodes.push(node);
    }
    scene_nodes.push(1);
    let inverse_bind: Vec<f32> = rest_model
        .iter()
        .flat_map(|p| {
            DMat4::from_translation(-(*p + DVec3::Y * root_height))
                .as_mat4()
                .to_cols_array()
        })
        .collect();
    let ibm = bin.floats(&inverse_bind, 16, "MAT4", false, None);
    let skins = vec![json!({
        "name": "humanoid",
        "inverseBindMatrices": ibm,
        "joints": (1..=n).collect::<Vec<_>>(),
        "skeleton": 1,
    })];

    // The world: terrain height field, stairs and blocks, planks.
    let area = path_bounds(recording, options.terrain_margin_m);
    if let Some(mesh) = terrain_mesh(&geometry.terrain, area, options.terrain_cell_m) {
        materials.push(material("terrain", [0.45, 0.55, 0.40, 1.0]));
        meshes.push(mesh.write(&mut bin, "terrain", materials.len() - 1));
        nodes.push(json!({"name": "Terrain", "mesh": meshes.len() - 1}));
        scene_nodes.push(nodes.len() - 1);
    }
    if let Some(mesh) = step_boxes(&geometry.terrain, area) {
        materials.push(material("stairs", [0.62, 0.62, 0.66, 1.0]));
        meshes.push(mesh.write(&mut bin, "stairs", materials.len() - 1));
        nodes.push(json!({"name": "Stairs", "mesh": meshes.len() - 1}));
        scene_nodes.push(nodes.len() - 1);
    }
    let plank_count = recording.planks.first().map_or(0, Vec::len);
    let mut plank_nodes = Vec::new();
    if let (Some(half), true) = (geometry.plank_half_extents_m, plank_count > 0) {
        let mut mesh = MeshData::default();
        mesh.push_box(
            DVec3::ZERO,
            [DVec3::X, DVec3::Y, DVec3::Z],
            half.to_array(),
            None,
        );
        materials.push(material("plank", [0.55, 0.38, 0.22, 1.0]));
        meshes.push(mesh.write(&mut bin, "plank", materials.len() - 1));
        let plank_mesh = meshes.len() - 1;
        for (k, p) in recording.planks[0].iter().enumerate() {
            nodes.push(json!({
                "name": format!("Plank{k}"),
                "mesh": plank_mesh,
                "translation": vec3_f32(p.pos_world_m),
                "rotation": quat_f32(p.orientation),
            }));
            scene_nodes.push(nodes.len() - 1);
            plank_nodes.push(nodes.len() - 1);
        }
    }

    // One clip: every joint's rotation, the root's translation, every plank's pose.
    let frame_time = recording.frame_time_s();
    let times: Vec<f32> = (0..poses.len())
        .map(|i| (i as f64 * frame_time) as f32)
        .collect();
    let input = bin.floats(&times, 1, "SCALAR", true, None);
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut animate = |output: usize, node: usize, path: &str| {
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels
            .push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}));
    };
    let root_path: Vec<f32> = poses
        .iter()
        .flat_map(|p| vec3_f32(p.root_translation_world_m))
        .collect();
    animate(
        bin.floats(&root_path, 3, "VEC3", false, None),
        1,
        "translation",
    );
    for j in 0..n {
        let q = continuous_quats(poses.iter().map(|p| p.local_rotations[j]));
        animate(bin.floats(&q, 4, "VEC4", false, None), 1 + j, "rotation");
    }
    for (k, &node) in plank_nodes.iter().enumerate() {
        let plank_at =
            |f: &Vec<crate::record::PlankPose>| f.get(k).copied().unwrap_or(recording.planks[0][k]);
        let t: Vec<f32> = recording
            .planks
            .iter()
            .flat_map(|f| vec3_f32(plank_at(f).pos_world_m))
            .collect();
        animate(bin.floats(&t, 3, "VEC3", false, None), node, "translation");
        let q = continuous_quats(recording.planks.iter().map(|f| plank_at(f).orientation));
        animate(bin.floats(&q, 4, "VEC4", false, None), node, "rotation");
    }
    while bin.bytes.len() & 3 != 0 {
        bin.bytes.push(0);
    }

    let document = json!({
        "asset": {"version": "2.0", "generator": "footwork-anim"},
        "scene": 0,
        "scenes": [{"name": "footwork", "nodes": scene_nodes}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "skins": skins,
        "animations": [{"name": "simulation", "samplers": samplers, "channels": channels}],
        "accessors": bin.accessors,
        "bufferViews": bin.views,
        "buffers": [{"byteLength": bin.bytes.len()}],
    });
    let text = serde_json::to_vec(&document).unwrap_or_default();
    Ok(glb_container(&text, &bin.bytes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::record_steps;
    use footwork_core::{CharacterInit, CharacterParams, World, WorldParams};

    #[test]
    fn glb_container_has_a_consistent_header_and_aligned_chunks() {
        let mut w = World::new(WorldParams::default()).unwrap();
        w.add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let rec = record_steps(&mut w, 0, 20, 2).unwrap();
        let glb = to_glb(&rec, &WorldGeometry::from_world(&w)).unwrap();
        let u32_at = |o: usize| u32::from_le_bytes([glb[o], glb[o + 1], glb[o + 2], glb[o + 3]]);
        assert_eq!(&glb[0..4], b"glTF");
        assert_eq!(u32_at(4), 2);
        assert_eq!(u32_at(8) as usize, glb.len());
        let json_len = u32_at(12) as usize;
        assert_eq!(json_len % 4, 0);
        assert_eq!(&glb[16..20], b"JSON");
        let doc: Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
        let bin_at = 20 + json_len;
        assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
        assert_eq!(
            u32_at(bin_at) as u64,
            doc["buffers"][0]["byteLength"].as_u64().unwrap()
        );
        assert_eq!(doc["skins"][0]["joints"].as_array().unwrap().len(), 21);
        assert_eq!(
            doc["accessors"][doc["animations"][0]["samplers"][0]["input"]
                .as_u64()
                .unwrap() as usize]["count"],
            11
        );
    }
}
