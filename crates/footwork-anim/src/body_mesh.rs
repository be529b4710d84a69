//! footwork's generated human body: a skinned mesh made from any skeleton's bind pose, one
//! tube per bone from its joint to its first child (a leaf: a head's height above a head
//! joint, a short stub otherwise), the tube's end rings weighted half to the neighbouring
//! bone so the skin bends at the joints. The default character of the viewer
//! ([`default_character_glb`](crate::rig::sample::default_character_glb)), the sample rigs
//! and the exported `.glb` all use this one generator.

use glam::{DQuat, DVec3};

/// The unit of the mesh's widths, per leg length.
pub(crate) const BOX_HALF_WIDTH_PER_LEG: f64 = 0.025;

/// The mesh's height of a head above its joint, per leg length (a leaf head bone's tube).
pub(crate) const HEAD_HEIGHT_PER_LEG: f64 = 0.22;

/// Sides of a bone's tube.
const TUBE_SIDES: usize = 8;

/// A tube's radius per length of its bone.
const TUBE_RADIUS_PER_LENGTH: f64 = 0.25;
/// The range of a tube's radius, in units of the half width (a short torso segment stays
/// stout, a thigh does not become a barrel).
const TUBE_RADIUS_RANGE: (f64, f64) = (0.6, 2.4);

/// A bone the body is skinned to, in the bind pose, in the scene's units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyBone<'a> {
    /// The bone's name (a leaf named `...head` gets a head).
    pub name: &'a str,
    /// Index of the parent bone (parents come before their children).
    pub parent: Option<usize>,
    /// The joint's bind position.
    pub position: DVec3,
    /// The bone's own +Y axis at bind (a leaf's stub runs along it).
    pub up: DVec3,
    /// Whether skin is weighted to the bone (a root on the ground, a hidden joint: not).
    pub skinned: bool,
    /// The level the bone's tube does not reach below (a foot's sole; `None`: the lowest
    /// joint of all).
    pub floor_y: Option<f64>,
}

/// The body's vertices (skinned to the bones by index) and triangles.
#[derive(Debug, Clone, Default)]
pub(crate) struct BodyMesh {
    /// Vertex positions, bind pose.
    pub positions: Vec<[f32; 3]>,
    /// Unit outward normals.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates (around the tube, along it).
    pub uvs: Vec<[f32; 2]>,
    /// Up to two bones per vertex (indices into the bones given).
    pub joints: Vec<[u16; 4]>,
    /// Their weights, summing to 1.
    pub weights: Vec<[f32; 4]>,
    /// Triangles, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// The body of `bones`: `half_width` is the unit of the tubes' radii and `head_height` a
/// leaf head's tube length (both scene units; see [`BOX_HALF_WIDTH_PER_LEG`] and
/// [`HEAD_HEIGHT_PER_LEG`]). The soles stand on each bone's floor (by default the lowest
/// joint, the balls of the feet and the toes): a tube that would reach below it (a foot's,
/// a toe's) is lifted onto it, so the mesh's lowest point under a foot is where the sole is.
pub(crate) fn body_mesh(bones: &[BodyBone], half_width: f64, head_height: f64) -> BodyMesh {
    let n = bones.len();
    // Never negative (a radius range upside down); NaN becomes 0.
    let half_width = half_width.max(0.0);
    let mut m = BodyMesh::default();
    let sole_y = bones
        .iter()
        .map(|b| b.position.y)
        .fold(f64::INFINITY, f64::min);
    for i in 0..n {
        if !bones[i].skinned {
            continue;
        }
        let child = (0..n).find(|&c| bones[c].parent == Some(i));
        let a = bones[i].position;
        let b = match child {
            Some(c) => bones[c].position,
            None if bones[i].name.to_ascii_lowercase().ends_with("head") => {
                a + bones[i].up * head_height
            }
            None => a + bones[i].up * (2.0 * half_width),
        };
        let axis = b - a;
        if axis.length() < 1.0e-9 {
            continue;
        }
        let frame = DQuat::from_rotation_arc(DVec3::Y, axis.normalize());
        let radius = (TUBE_RADIUS_PER_LENGTH * axis.length()).clamp(
            TUBE_RADIUS_RANGE.0 * half_width,
            TUBE_RADIUS_RANGE.1 * half_width,
        );
        let floor_y = bones[i].floor_y.unwrap_or(sole_y);
        let lift = DVec3::Y * (floor_y - (a.y.min(b.y) - radius)).max(0.0);
        let base = m.positions.len() as u32;
        let ring_len = TUBE_SIDES + 1;
        for (r, t) in [0.0, 0.5, 1.0].into_iter().enumerate() {
            let (js, ws): ([u16; 4], [f32; 4]) = match (r, bones[i].parent, child) {
                (0, Some(p), _) if bones[p].skinned => {
                    ([i as u16, p as u16, 0, 0], [0.5, 0.5, 0.0, 0.0])
                }
                (2, _, Some(c)) => ([i as u16, c as u16, 0, 0], [0.5, 0.5, 0.0, 0.0]),
                _ => ([i as u16, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]),
            };
            for k in 0..ring_len {
                let theta = core::f64::consts::TAU * k as f64 / TUBE_SIDES as f64;
                let (sin, cos) = libm::sincos(theta);
                let radial = frame * DVec3::new(cos, 0.0, sin);
                m.positions
                    .push((a + axis * t + radial * radius + lift).as_vec3().to_array());
                m.normals.push(radial.normalize().as_vec3().to_array());
                m.uvs.push([k as f32 / TUBE_SIDES as f32, t as f32]);
                m.joints.push(js);
                m.weights.push(ws);
            }
        }
        for r in 0..2u32 {
            for k in 0..TUBE_SIDES as u32 {
                let v0 = base + r * ring_len as u32 + k;
                let (v1, v2, v3) = (v0 + 1, v0 + ring_len as u32, v0 + ring_len as u32 + 1);
                // Wound so that the faces look outward.
                let p = |v: u32| DVec3::from_array(m.positions[v as usize].map(f64::from));
                let nrm = DVec3::from_array(m.normals[v0 as usize].map(f64::from));
                let outward = (p(v1) - p(v0)).cross(p(v2) - p(v0)).dot(nrm) > 0.0;
                if outward {
                    m.indices.extend([v0, v1, v2, v1, v3, v2]);
                } else {
                    m.indices.extend([v0, v2, v1, v1, v2, v3]);
                }
            }
        }
    }
    m
}
