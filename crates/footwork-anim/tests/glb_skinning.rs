//! The GLB read back (JSON chunk, binary accessors, node hierarchy, animation keys) puts
//! every joint where the pose has it, its skin binds the mesh to the joints consistently,
//! and the planks move as the simulation moved them.

mod support;

use footwork_anim::{record_steps, to_glb, PoseStyle, WorldGeometry};
use footwork_core::glam::DVec3;
use glam::{Mat4, Quat, Vec3};
use serde_json::Value;

struct Glb {
    doc: Value,
    bin: Vec<u8>,
}

fn read_glb(bytes: &[u8]) -> Glb {
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
    let json_len = u32_at(12);
    let doc: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let bin = bytes[bin_at + 8..bin_at + 8 + u32_at(bin_at)].to_vec();
    Glb { doc, bin }
}

impl Glb {
    /// The floats of a FLOAT accessor (tightly packed views only, as the writer makes them).
    fn floats(&self, accessor: usize) -> Vec<f32> {
        let a = &self.doc["accessors"][accessor];
        assert_eq!(a["componentType"], 5126);
        let view = &self.doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let start = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = view["byteLength"].as_u64().unwrap() as usize;
        self.bin[start..start + len]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    fn node_index(&self, name: &str) -> usize {
        self.doc["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .position(|n| n["name"] == name)
            .unwrap()
    }

    /// Node-local matrices at animation key `k` (animated paths override the node's TRS).
    fn local_matrices(&self, k: usize) -> Vec<Mat4> {
        let nodes = self.doc["nodes"].as_array().unwrap();
        let vec = |v: &Value, n: usize| -> Vec<f32> {
            v.as_array().map_or(vec![], |a| {
                a.iter()
                    .take(n)
                    .map(|x| x.as_f64().unwrap() as f32)
                    .collect()
            })
        };
        let mut trs: Vec<(Vec3, Quat)> = nodes
            .iter()
            .map(|n| {
                let t = vec(&n["translation"], 3);
                let r = vec(&n["rotation"], 4);
                (
                    if t.is_empty() {
                        Vec3::ZERO
                    } else {
                        Vec3::from_slice(&t)
                    },
                    if r.is_empty() {
                        Quat::IDENTITY
                    } else {
                        Quat::from_slice(&r)
                    },
                )
            })
            .collect();
        let anim = &self.doc["animations"][0];
        for ch in anim["channels"].as_array().unwrap() {
            let node = ch["target"]["node"].as_u64().unwrap() as usize;
            let sampler = &anim["samplers"][ch["sampler"].as_u64().unwrap() as usize];
            let out = self.floats(sampler["output"].as_u64().unwrap() as usize);
            match ch["target"]["path"].as_str().unwrap() {
                "translation" => trs[node].0 = Vec3::from_slice(&out[3 * k..3 * k + 3]),
                "rotation" => trs[node].1 = Quat::from_slice(&out[4 * k..4 * k + 4]),
                other => panic!("unexpected path {other}"),
            }
        }
        trs.iter()
            .map(|(t, r)| Mat4::from_rotation_translation(*r, *t))
            .collect()
    }

    /// World matrices of every node at key `k`, walking the scene's node tree.
    fn world_matrices(&self, k: usize) -> Vec<Mat4> {
        let local = self.local_matrices(k);
        let nodes = self.doc["nodes"].as_array().unwrap();
        let mut world = vec![Mat4::IDENTITY; nodes.len()];
        let mut stack: Vec<(usize, Mat4)> = self.doc["scenes"][0]["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| (n.as_u64().unwrap() as usize, Mat4::IDENTITY))
            .collect();
        while let Some((n, parent)) = stack.pop() {
            world[n] = parent * local[n];
            for c in nodes[n]["children"].as_array().into_iter().flatten() {
                stack.push((c.as_u64().unwrap() as usize, world[n]));
            }
        }
        world
    }
}

#[test]
fn glb_joints_follow_the_pose_and_the_skin_binds_the_mesh_to_them() {
    let (mut world, id) = support::bridge_walk();
    let recording = record_steps(&mut world, id, 400, 4).unwrap();
    let glb = read_glb(&to_glb(&recording, &WorldGeometry::from_world(&world)).unwrap());
    let skeleton = &recording.skeleton;

    // Animation keys at i * dt * stride.
    let sampler0 = &glb.doc["animations"][0]["samplers"][0];
    let times = glb.floats(sampler0["input"].as_u64().unwrap() as usize);
    assert_eq!(times.len(), recording.frames.len());
    assert!((times[10] - 0.4).abs() < 1e-6);

    let skin = &glb.doc["skins"][0];
    let joints: Vec<usize> = skin["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_u64().unwrap() as usize)
        .collect();
    let ibm = glb.floats(skin["inverseBindMatrices"].as_u64().unwrap() as usize);
    let rest = skeleton.rest_positions_model_m();
    let root_h = skeleton.rest_root_height_m();
    let mut plank_moved: f32 = 0.0;
    // The exporter poses the frames in order (`Recording::poses`: the lift-offs eased out).
    let poses = recording.poses(&PoseStyle::default()).unwrap();
    for k in [0, 25, 50, 75, 100] {
        let pose = &poses[k];
        let world_m = glb.world_matrices(k);
        for (j, &node) in joints.iter().enumerate() {
            // The joint node is where the pose puts the joint.
            let got = world_m[node].w_axis.truncate();
            let want = pose.world[j].translation_m.as_vec3();
            assert!(
                got.distance(want) < 1e-3,
                "frame {k} joint {}: {got} vs {want}",
                skeleton.names()[j]
            );
            // Skinning the joint's bind position lands on the joint.
            let bind = Mat4::from_cols_slice(&ibm[16 * j..16 * j + 16]);
            let bind_pos = (rest[j] + DVec3::Y * root_h).as_vec3();
            let skinned = (world_m[node] * bind).transform_point3(bind_pos);
            assert!(
                skinned.distance(want) < 1e-3,
                "frame {k} joint {}",
                skeleton.names()[j]
            );
        }
        // Planks are where the simulation had them.
        for (p, plank) in recording.planks[k].iter().enumerate() {
            let node = glb.node_index(&format!("Plank{p}"));
            let got = world_m[node].w_axis.truncate();
            assert!(got.distance(plank.pos_world_m.as_vec3()) < 1e-5);
            plank_moved =
                plank_moved.max(got.distance(recording.planks[0][p].pos_world_m.as_vec3()));
        }
    }
    assert_eq!(recording.planks[0].len(), 14);
    assert!(plank_moved > 1e-4, "planks never moved ({plank_moved} m)");
}

impl Glb {
    /// The u16 components of an UNSIGNED_SHORT accessor (tightly packed views only).
    fn u16s(&self, accessor: usize) -> Vec<u16> {
        let a = &self.doc["accessors"][accessor];
        assert_eq!(a["componentType"], 5123);
        let view = &self.doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let start = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = view["byteLength"].as_u64().unwrap() as usize;
        self.bin[start..start + len]
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    /// POSITION, JOINTS_0 and WEIGHTS_0 of the first skinned mesh node's first primitive,
    /// with that node's skin.
    fn skinned_body(&self) -> (Vec<f32>, Vec<u16>, Vec<f32>, Value) {
        let node = self.doc["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n.get("skin").is_some())
            .unwrap();
        let mesh = &self.doc["meshes"][node["mesh"].as_u64().unwrap() as usize];
        let attributes = &mesh["primitives"][0]["attributes"];
        let at = |k: &str| attributes[k].as_u64().unwrap() as usize;
        (
            self.floats(at("POSITION")),
            self.u16s(at("JOINTS_0")),
            self.floats(at("WEIGHTS_0")),
            self.doc["skins"][node["skin"].as_u64().unwrap() as usize].clone(),
        )
    }
}

/// The exported body is footwork's generated human mesh, the viewer's default character
/// (`default_character_glb`: one generator), skinned to the exported skeleton: the same
/// vertices, joints and weights; and posed by the clip it stands on the ground.
#[test]
fn glb_body_is_the_default_character_skinned_to_the_exported_skeleton() {
    use footwork_core::{CharacterInit, CharacterParams, Command, World, WorldParams};
    let mut world = World::new(WorldParams::default()).unwrap();
    let id = world
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 1.2),
            },
        )
        .unwrap();
    let recording = record_steps(&mut world, id, 300, 4).unwrap();
    let glb = read_glb(&to_glb(&recording, &WorldGeometry::from_world(&world)).unwrap());
    // The humanoid's hips stand a leg length above its soles.
    let leg_m = recording.skeleton.rest_root_height_m();
    let viewer = read_glb(&footwork_anim::rig::sample::default_character_glb(leg_m));

    let (positions, joints, weights, skin) = glb.skinned_body();
    let (v_positions, v_joints, v_weights, _) = viewer.skinned_body();
    assert!(positions.len() > 1000, "{} floats", positions.len());
    assert_eq!(positions.len(), v_positions.len());
    // f32 positions of one body placed by two sums of the same offsets: within 1 um.
    for (a, b) in positions.iter().zip(&v_positions) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
    assert_eq!(joints, v_joints);
    assert_eq!(weights, v_weights);
    // The joints are the same bones in the same order.
    let joint_nodes: Vec<usize> = skin["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_u64().unwrap() as usize)
        .collect();
    for (j, &node) in joint_nodes.iter().enumerate() {
        assert_eq!(
            glb.doc["nodes"][node]["name"],
            viewer.doc["nodes"][j]["name"]
        );
    }
    for w in weights.chunks_exact(4) {
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    }

    // Skinned at the clip's keys, the body's lowest point is the sole on the flat ground
    // (y = 0): at most 1 cm into it (the foot IK's reach) and 4 cm above it (a heel strike
    // lifts the heelless mesh foot's ball off the ground), as the viewer holds it.
    let ibm = glb.floats(skin["inverseBindMatrices"].as_u64().unwrap() as usize);
    let keys = recording.frames.len();
    assert!(keys > 50);
    for k in (0..keys).step_by(5) {
        let world_m = glb.world_matrices(k);
        let skinning: Vec<Mat4> = joint_nodes
            .iter()
            .enumerate()
            .map(|(j, &node)| world_m[node] * Mat4::from_cols_slice(&ibm[16 * j..16 * j + 16]))
            .collect();
        let lowest = positions
            .chunks_exact(3)
            .zip(joints.chunks_exact(4).zip(weights.chunks_exact(4)))
            .map(|(p, (js, ws))| {
                let p = Vec3::from_slice(p);
                (0..4)
                    .map(|i| skinning[js[i] as usize].transform_point3(p) * ws[i])
                    .sum::<Vec3>()
                    .y
            })
            .fold(f32::INFINITY, f32::min);
        assert!(
            (-0.01..=0.04).contains(&lowest),
            "key {k}: the body's lowest point at y = {lowest} m"
        );
    }
}
