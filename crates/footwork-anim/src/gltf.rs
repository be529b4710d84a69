//! glTF 2.0 binary (`.glb`) export: the character as a skinned human mesh (footwork's
//! generated body, the viewer's default character, made from the exported skeleton's bind
//! pose and weighted to its joints), its skeleton, and the world (terrain as a mesh sampled
//! from the height function around the path, stairs and blocks as boxes, the bridge's
//! planks as nodes), with one animation clip that moves the joints and the planks.
//!
//! Written by hand: the JSON chunk with `serde_json` (sorted keys, so the same recording
//! gives the same bytes), the binary chunk little-endian. Units metres, +Y up, the
//! character faces +Z: glTF's own conventions, so no axis conversion. All output is f32.

use glam::{DMat4, DQuat, DVec3};
use serde_json::{json, Value};

use footwork_core::{Terrain, TerrainPiece};

use crate::body_mesh::{body_mesh, BodyBone, BOX_HALF_WIDTH_PER_LEG, HEAD_HEIGHT_PER_LEG};
use crate::error::ExportError;
use crate::export::{recording_records, ExportRig, RestPose};
use crate::pose::PoseStyle;
use crate::record::{PlankPose, Recording, WorldGeometry};
use crate::skeleton::Skeleton;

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
    /// Frame rate of the clip, frames per second (`None`: one frame per recorded frame).
    pub fps: Option<f64>,
    /// Rest (bind) pose of the skeleton in the file.
    pub rest: RestPose,
}

impl Default for GlbOptions {
    fn default() -> Self {
        Self {
            style: PoseStyle::default(),
            terrain_cell_m: 0.1,
            terrain_margin_m: 2.0,
            fps: None,
            rest: RestPose::AsIs,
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
    /// Joints of each vertex, 4 a vertex (skinned meshes only).
    joints: Vec<u16>,
    /// Their weights, 4 a vertex.
    weights: Vec<f32>,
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
                        self.weights.extend_from_slice(&[1.0, 0.0, 0.0, 0.0]);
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
            attributes["WEIGHTS_0"] =
                json!(bin.floats(&self.weights, 4, "VEC4", false, Some(ARRAY_BUFFER)));
        }
        let indices = bin.indices(&self.indices);
        json!({
            "name": name,
            "primitives": [{"attributes": attributes, "indices": indices, "material": material}],
        })
    }
}

/// Legs shorter than this do not size the body's mesh, m.
const MIN_LEG_LENGTH_M: f64 = 1.0e-3;

/// The character's body in the bind pose (root `root_height_m` above the origin): footwork's
/// generated human mesh ([`body_mesh`]), the same as the viewer's default character, its
/// tube sizes scaled from the leg length (the hip joint's height above the sole). Joints
/// with no display radius carry no skin.
fn character_mesh(skeleton: &Skeleton, root_height_m: f64) -> MeshData {
    let rest: Vec<DVec3> = skeleton
        .rest_positions_model_m()
        .into_iter()
        .map(|p| p + DVec3::Y * root_height_m)
        .collect();
    // A skeleton whose hips do not stand above its soles is sized by its leg bones.
    let hip = skeleton.humanoid_joints().up_leg[0];
    let leg_length_m = [
        rest[hip].y,
        skeleton.thigh_length_m(0) + skeleton.shin_length_m(0),
        1.0,
    ]
    .into_iter()
    .find(|l| l.is_finite() && *l > MIN_LEG_LENGTH_M)
    .unwrap_or(1.0);
    let bones: Vec<BodyBone> = (0..skeleton.joint_count())
        .map(|j| BodyBone {
            name: &skeleton.names()[j],
            parent: skeleton.parents()[j],
            position: rest[j],
            up: DVec3::Y,
            skinned: skeleton.display_radii_m()[j] > 0.0,
            floor_y: None,
        })
        .collect();
    let body = body_mesh(
        &bones,
        BOX_HALF_WIDTH_PER_LEG * leg_length_m,
        HEAD_HEIGHT_PER_LEG * leg_length_m,
    );
    MeshData {
        positions: body.positions.into_iter().flatten().collect(),
        normals: body.normals.into_iter().flatten().collect(),
        indices: body.indices,
        joints: body.joints.into_iter().flatten().collect(),
        weights: body.weights.into_iter().flatten().collect(),
    }
}

/// The ground area a character's path covers (its CoM and feet), grown frame by frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathArea {
    /// Smallest x, m.
    pub min_x_m: f64,
    /// Smallest z, m.
    pub min_z_m: f64,
    /// Largest x, m.
    pub max_x_m: f64,
    /// Largest z, m.
    pub max_z_m: f64,
}

impl Default for PathArea {
    fn default() -> Self {
        Self {
            min_x_m: f64::INFINITY,
            min_z_m: f64::INFINITY,
            max_x_m: f64::NEG_INFINITY,
            max_z_m: f64::NEG_INFINITY,
        }
    }
}

impl PathArea {
    /// Grows the area to cover the CoM and both feet of `frame`.
    pub fn cover(&mut self, frame: &footwork_core::CharacterFrame) {
        for p in [
            frame.com_pos_world,
            frame.feet[0].pos_world,
            frame.feet[1].pos_world,
        ] {
            self.min_x_m = self.min_x_m.min(p.x);
            self.min_z_m = self.min_z_m.min(p.z);
            self.max_x_m = self.max_x_m.max(p.x);
            self.max_z_m = self.max_z_m.max(p.z);
        }
    }
}

/// World area (x min, z min, x max, z max) covering `area` plus `margin` (the origin's
/// surroundings when the area is empty).
fn with_margin(area: &PathArea, margin: f64) -> (f64, f64, f64, f64) {
    let b = if area.min_x_m <= area.max_x_m && area.min_z_m <= area.max_z_m {
        (area.min_x_m, area.min_z_m, area.max_x_m, area.max_z_m)
    } else {
        (0.0, 0.0, 0.0, 0.0)
    };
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

/// One character of a GLB scene: its name and its skeleton as exported (see
/// [`ExportRig::skeleton`]).
#[derive(Debug, Clone, Copy)]
pub struct GlbCharacter<'a> {
    /// Name of the character's mesh node (and of its skin).
    pub name: &'a str,
    /// The skeleton in the file's rest pose.
    pub skeleton: &'a Skeleton,
}

/// Everything of a GLB but its animation values, which [`write_glb`] asks for channel by
/// channel.
#[derive(Debug, Clone)]
pub struct GlbScene<'a> {
    /// The animated characters.
    pub characters: Vec<GlbCharacter<'a>>,
    /// The static world (terrain, plank size).
    pub geometry: &'a WorldGeometry,
    /// Every plank's pose at the first frame (empty without a bridge).
    pub planks_at_start: &'a [PlankPose],
    /// The ground the characters' paths cover (the terrain mesh reaches a margin beyond).
    pub area: PathArea,
    /// Number of animation frames (at least 1).
    pub frame_count: u64,
    /// Time between two frames, s (positive, finite).
    pub frame_time_s: f64,
}

/// One animated channel of a GLB. [`write_glb`] asks for them in this order: every character's
/// root position then its joints' rotations (character by character), then every plank's
/// position and rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GlbChannel {
    /// The root joint's world position of character `character`, 3 values a frame, m.
    Root {
        /// Index into [`GlbScene::characters`].
        character: usize,
    },
    /// Joint `joint`'s local rotation of character `character`, a quaternion x, y, z, w a
    /// frame.
    Joint {
        /// Index into [`GlbScene::characters`].
        character: usize,
        /// Joint index in the character's skeleton.
        joint: usize,
    },
    /// Plank `k`'s centre, world, 3 values a frame, m.
    PlankPosition(usize),
    /// Plank `k`'s orientation, a quaternion x, y, z, w a frame.
    PlankRotation(usize),
}

impl GlbChannel {
    /// Values per frame.
    pub fn width(self) -> usize {
        match self {
            GlbChannel::Root { .. } | GlbChannel::PlankPosition(_) => 3,
            GlbChannel::Joint { .. } | GlbChannel::PlankRotation(_) => 4,
        }
    }
}

/// Pads to 4 bytes.
fn pad4(n: usize) -> usize {
    (4 - n % 4) % 4
}

/// Writes a GLB of `scene` to `out`: the characters as skinned meshes (one mesh per distinct
/// skeleton), the world, and one clip, `simulation`, whose values come from `values`: called
/// once per [`GlbChannel`], in order, it fills the vector with `frame_count * width` values.
/// Deterministic: the same scene and values give the same bytes. The file streams: memory
/// holds the static geometry and one channel at a time.
pub fn write_glb<W: std::io::Write>(
    scene: &GlbScene,
    options: &GlbOptions,
    out: &mut W,
    values: &mut dyn FnMut(GlbChannel, &mut Vec<f64>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    use std::io::{Error, ErrorKind};
    let frames = usize::try_from(scene.frame_count)
        .ok()
        .filter(|&f| f > 0)
        .ok_or_else(|| Error::new(ErrorKind::InvalidInput, "a GLB needs at least one frame"))?;
    if !(scene.frame_time_s.is_finite() && scene.frame_time_s > 0.0) {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            "the GLB frame time must be positive and finite",
        ));
    }
    let mut bin = BinBuilder::default();
    let mut meshes = Vec::new();
    let mut nodes = Vec::new();
    let mut scene_nodes = Vec::new();
    let mut skins = Vec::new();
    // Materials are added with the first mesh that uses them (no unused objects).
    let mut materials = vec![material("character", [0.85, 0.55, 0.35, 1.0])];

    // The skinned characters: for each, its mesh node, then its joint nodes in the bind pose.
    // Characters with the same skeleton share its mesh and inverse bind matrices.
    let mut shared: Vec<(&Skeleton, usize, usize)> = Vec::new();
    let mut joint_base = Vec::with_capacity(scene.characters.len());
    for (c, character) in scene.characters.iter().enumerate() {
        let skeleton = character.skeleton;
        let n = skeleton.joint_count();
        let root_height = skeleton.rest_root_height_m();
        let (mesh, ibm) = match shared.iter().find(|(s, _, _)| *s == skeleton) {
            Some(&(_, mesh, ibm)) => (mesh, ibm),
            None => {
                let name = if shared.is_empty() {
                    "character".to_string()
                } else {
                    format!("character{}", shared.len())
                };
                meshes.push(character_mesh(skeleton, root_height).write(&mut bin, &name, 0));
                let inverse_bind: Vec<f32> = skeleton
                    .rest_positions_model_m()
                    .iter()
                    .flat_map(|p| {
                        DMat4::from_translation(-(*p + DVec3::Y * root_height))
                            .as_mat4()
                            .to_cols_array()
                    })
                    .collect();
                let ibm = bin.floats(&inverse_bind, 16, "MAT4", false, None);
                shared.push((skeleton, meshes.len() - 1, ibm));
                (meshes.len() - 1, ibm)
            }
        };
        let mesh_node = nodes.len();
        nodes.push(json!({"name": character.name, "mesh": mesh, "skin": c}));
        scene_nodes.push(mesh_node);
        let base = nodes.len();
        for j in 0..n {
            let translation = if j == 0 {
                DVec3::Y * root_height
            } else {
                skeleton.rest_offsets_m()[j]
            };
            let mut node =
                json!({"name": skeleton.names()[j], "translation": vec3_f32(translation)});
            let children: Vec<usize> = skeleton.children(j).map(|k| base + k).collect();
            if !children.is_empty() {
                node["children"] = json!(children);
            }
            nodes.push(node);
        }
        scene_nodes.push(base);
        skins.push(json!({
            "name": character.name,
            "inverseBindMatrices": ibm,
            "joints": (base..base + n).collect::<Vec<_>>(),
            "skeleton": base,
        }));
        joint_base.push(base);
    }

    // The world: terrain height field, stairs and blocks, planks.
    let area = with_margin(&scene.area, options.terrain_margin_m);
    if let Some(mesh) = terrain_mesh(&scene.geometry.terrain, area, options.terrain_cell_m) {
        materials.push(material("terrain", [0.45, 0.55, 0.40, 1.0]));
        meshes.push(mesh.write(&mut bin, "terrain", materials.len() - 1));
        nodes.push(json!({"name": "Terrain", "mesh": meshes.len() - 1}));
        scene_nodes.push(nodes.len() - 1);
    }
    if let Some(mesh) = step_boxes(&scene.geometry.terrain, area) {
        materials.push(material("stairs", [0.62, 0.62, 0.66, 1.0]));
        meshes.push(mesh.write(&mut bin, "stairs", materials.len() - 1));
        nodes.push(json!({"name": "Stairs", "mesh": meshes.len() - 1}));
        scene_nodes.push(nodes.len() - 1);
    }
    let mut plank_nodes = Vec::new();
    if let (Some(half), false) = (
        scene.geometry.plank_half_extents_m,
        scene.planks_at_start.is_empty(),
    ) {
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
        for (k, p) in scene.planks_at_start.iter().enumerate() {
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

    // One clip: every character's root translation and joint rotations, every plank's pose.
    let times: Vec<f32> = (0..frames)
        .map(|i| (i as f64 * scene.frame_time_s) as f32)
        .collect();
    let input = bin.floats(&times, 1, "SCALAR", true, None);
    while bin.bytes.len() & 3 != 0 {
        bin.bytes.push(0);
    }
    let static_len = bin.bytes.len();
    let mut channel_order = Vec::new();
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut animated_len = 0usize;
    let mut animate = |bin: &mut BinBuilder, channel: GlbChannel, node: usize, path: &str| {
        let width = channel.width();
        let byte_len = frames * width * 4;
        bin.views.push(json!({
            "buffer": 0,
            "byteOffset": static_len + animated_len,
            "byteLength": byte_len,
        }));
        animated_len += byte_len;
        bin.accessors.push(json!({
            "bufferView": bin.views.len() - 1,
            "componentType": FLOAT,
            "count": frames,
            "type": if width == 3 { "VEC3" } else { "VEC4" },
        }));
        samplers.push(json!({
            "input": input,
            "output": bin.accessors.len() - 1,
            "interpolation": "LINEAR",
        }));
        channels
            .push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}));
        channel_order.push(channel);
    };
    for (c, character) in scene.characters.iter().enumerate() {
        let base = joint_base[c];
        animate(
            &mut bin,
            GlbChannel::Root { character: c },
            base,
            "translation",
        );
        for j in 0..character.skeleton.joint_count() {
            animate(
                &mut bin,
                GlbChannel::Joint {
                    character: c,
                    joint: j,
                },
                base + j,
                "rotation",
            );
        }
    }
    for (k, &node) in plank_nodes.iter().enumerate() {
        animate(&mut bin, GlbChannel::PlankPosition(k), node, "translation");
        animate(&mut bin, GlbChannel::PlankRotation(k), node, "rotation");
    }
    let bin_len = static_len + animated_len;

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
        "buffers": [{"byteLength": bin_len}],
    });
    let json_text = serde_json::to_vec(&document).map_err(Error::other)?;

    // The container: header, JSON chunk (padded with spaces), BIN chunk (4-byte aligned).
    let json_len = json_text.len() + pad4(json_text.len());
    let total = 12 + 8 + json_len + 8 + bin_len;
    let total = u32::try_from(total)
        .map_err(|_| Error::new(ErrorKind::InvalidInput, "the GLB would exceed 4 GiB"))?;
    out.write_all(b"glTF")?;
    out.write_all(&2u32.to_le_bytes())?;
    out.write_all(&total.to_le_bytes())?;
    out.write_all(&(json_len as u32).to_le_bytes())?;
    out.write_all(b"JSON")?;
    out.write_all(&json_text)?;
    out.write_all(&b"   "[..pad4(json_text.len())])?;
    out.write_all(&(bin_len as u32).to_le_bytes())?;
    out.write_all(b"BIN\0")?;
    out.write_all(&bin.bytes)?;
    let mut raw = Vec::new();
    let mut bytes = Vec::new();
    for channel in channel_order {
        raw.clear();
        values(channel, &mut raw)?;
        let width = channel.width();
        if raw.len() != frames * width {
            return Err(Error::new(
                ErrorKind::InvalidData,
                format!(
                    "GLB channel {channel:?}: {} values, expected {}",
                    raw.len(),
                    frames * width
                ),
            ));
        }
        bytes.clear();
        if width == 4 {
            let quats = raw
                .chunks_exact(4)
                .map(|q| DQuat::from_xyzw(q[0], q[1], q[2], q[3]));
            for v in continuous_quats(quats) {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        } else {
            for v in &raw {
                bytes.extend_from_slice(&(*v as f32).to_le_bytes());
            }
        }
        out.write_all(&bytes)?;
    }
    Ok(())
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
    let rig = ExportRig::new(&recording.skeleton, options.rest);
    let (records, frame_time_s) =
        recording_records(recording, &options.style, &rig, true, options.fps)?;
    let mut area = PathArea::default();
    for f in &recording.frames {
        area.cover(f);
    }
    let planks_at_start = recording.planks.first().map_or(&[][..], Vec::as_slice);
    let scene = GlbScene {
        characters: vec![GlbCharacter {
            name: "Character",
            skeleton: rig.skeleton(),
        }],
        geometry,
        planks_at_start,
        area,
        frame_count: records.len() as u64,
        frame_time_s,
    };
    // Offsets of each channel in a record: the rig's record, then the planks.
    let n = rig.skeleton().joint_count();
    let offset = |channel: GlbChannel| match channel {
        GlbChannel::Root { .. } => 0,
        GlbChannel::Joint { joint, .. } => 3 + 4 * joint,
        GlbChannel::PlankPosition(k) => 3 + 4 * n + 7 * k,
        GlbChannel::PlankRotation(k) => 3 + 4 * n + 7 * k + 3,
    };
    let mut out = Vec::new();
    write_glb(&scene, options, &mut out, &mut |channel, values| {
        let o = offset(channel);
        for r in &records {
            values.extend_from_slice(&r[o..o + channel.width()]);
        }
        Ok(())
    })
    // Writing to memory fails only on a GLB over 4 GiB: the records rule out the other
    // failures (no frame, a bad frame time, a channel of the wrong length).
    .map_err(|_| ExportError::GlbTooLarge)?;
    Ok(out)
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
