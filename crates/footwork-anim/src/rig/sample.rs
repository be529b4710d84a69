//! Skinned humanoid characters made in code, in the naming, bone-axis, unit and rest-pose
//! conventions of the common tools: the rigs the tests read (the project cannot ship third
//! parties' characters), written as glTF 2.0 (`.glb` or `.gltf` with embedded buffers) or
//! BVH. Each bone carries a tube of mesh skinned to it (its end rings shared half with the
//! next bone, so the skin bends at the joints), with a material and a 1x1 texture.
//!
//! Proportions are footwork's humanoid's ([`RawSkeleton::humanoid`](crate::RawSkeleton::humanoid))
//! for the leg length asked, standing on y = 0 facing +Z, then turned and moved as asked.

use base64::Engine as _;
use glam::{DMat4, DQuat, DVec3};
use serde_json::{json, Value};

use super::similarity::Similarity;
use crate::body_mesh::{
    body_mesh, BodyBone, BodyMesh, BOX_HALF_WIDTH_PER_LEG, HEAD_HEIGHT_PER_LEG,
};
use crate::skeleton::{RawJoint, RawSkeleton};

/// A 1x1 PNG (one opaque pixel): the sample characters' texture.
const PIXEL_PNG_BASE64: &str =
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==";

/// The bone names of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// footwork's own skeleton, joints and order as [`Skeleton::humanoid`](crate::Skeleton::humanoid).
    Footwork,
    /// Mixamo: `mixamorig:` names, a three-bone spine, end bones and a finger.
    Mixamo,
    /// Rigify's deform bones: `DEF-spine` (the hips) ... `DEF-spine.006`, `DEF-thigh.L`, a
    /// `DEF-pelvis.L` extra.
    Rigify,
    /// The Unreal mannequin: a `root` bone on the ground, `pelvis`, `thigh_l`, thigh twist
    /// bones, `ball_l`.
    Unreal,
    /// A VRoid-style VRM 1.0 avatar: `J_Bip_C_Hips` ..., bones listed in `VRMC_vrm`.
    Vrm,
    /// The CMU mocap skeleton: `LHipJoint`, `LowerBack`, `Spine1`, `Neck1`.
    Cmu,
}

/// How each bone's local axes sit at rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoneAxes {
    /// Every bone's axes are the scene's (BVH, footwork).
    Scene,
    /// Each bone's +Y points along it, to its child (Blender's).
    AlongY,
    /// Each bone's +X points along it (Maya's).
    AlongX,
}

/// The arms' rest pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmRest {
    /// Straight out to the sides.
    TPose,
    /// 45 degrees down.
    APose,
    /// Hanging at the sides.
    Down,
}

/// What a sample character looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleRig {
    /// Bone names and extra bones.
    pub naming: Naming,
    /// Bone axes.
    pub axes: BoneAxes,
    /// Arms at rest.
    pub arms: ArmRest,
    /// Leg rest length of the proportions, m.
    pub leg_length_m: f64,
    /// Lengths in centimetres rather than metres.
    pub centimetres: bool,
    /// In centimetres under an `Armature` node scaled by 0.01 (Mixamo's and Blender's
    /// exports), rather than centimetres in the scene. Only with `centimetres`.
    pub scaled_armature: bool,
    /// The character turned about +Y from facing +Z, rad (pi: facing -Z, as VRM 0.x).
    pub facing_yaw_rad: f64,
    /// Where the character stands (its feet's centre), scene metres.
    pub root_offset_m: DVec3,
    /// Leave the left foot out (its toe hangs from the shin): a rig footwork must refuse.
    pub without_left_foot: bool,
    /// Proportions and a rest stance unlike footwork's: the hips bone 6 cm (per metre of
    /// leg) above the hip joints, knees bent forward, toes turned out, the left leg 4 %
    /// longer below the knee, a foot 20 % longer.
    pub stylised: bool,
    /// How far the mesh's soles reach below the balls of the feet (a shoe's sole), m (at
    /// most the foot tubes' radius, 1.5 cm per metre of leg: a tube reaches no further).
    pub sole_below_joints_m: f64,
}

impl Default for SampleRig {
    fn default() -> Self {
        Self {
            naming: Naming::Mixamo,
            axes: BoneAxes::AlongY,
            arms: ArmRest::TPose,
            leg_length_m: 1.0,
            centimetres: false,
            scaled_armature: false,
            facing_yaw_rad: 0.0,
            root_offset_m: DVec3::ZERO,
            without_left_foot: false,
            stylised: false,
            sole_below_joints_m: 0.0,
        }
    }
}

/// footwork's default character for a leg rest length (m): a skinned human mesh made from
/// [`Skeleton::humanoid`](crate::Skeleton::humanoid)'s joints (the same names, order and rest
/// pose, arms down, standing on y = 0 facing +Z, metres), each bone's skin blended into its
/// neighbours' at the joints. A host poses it with footwork's local rotations and the root's
/// translation.
pub fn default_character_glb(leg_length_m: f64) -> Vec<u8> {
    SampleRig {
        naming: Naming::Footwork,
        axes: BoneAxes::Scene,
        arms: ArmRest::Down,
        leg_length_m,
        ..SampleRig::default()
    }
    .to_glb()
}

/// A bone of a sample: its name, parent, and rest position (armature space, units).
#[derive(Debug, Clone)]
struct SampleBone {
    name: String,
    parent: Option<usize>,
    pos: DVec3,
    rot: DQuat,
}

impl SampleRig {
    /// Bones in parents-first order with positions in armature space (the file's units).
    fn bones(&self) -> Vec<SampleBone> {
        let leg = self.leg_length_m;
        let fw = flatten(&RawSkeleton::humanoid(leg));
        let lowest = fw.iter().map(|j| j.2.y).fold(0.0, f64::min);
        let lift = DVec3::new(0.0, -lowest, 0.0);
        let at = |n: &str| fw.iter().find(|j| j.0 == n).map_or(DVec3::ZERO, |j| j.2) + lift;
        let mut list: Vec<(String, Option<String>, DVec3)> = Vec::new();
        let mut add = |name: &str, parent: Option<&str>, pos: DVec3| {
            list.push((name.to_string(), parent.map(str::to_string), pos));
        };
        let lerp = |a: &str, b: &str, t: f64| at(a).lerp(at(b), t);
        let up = |n: &str, d: f64| at(n) + DVec3::new(0.0, d * leg, 0.0);
        let toe_tip = |s: &str| at(&format!("{s}ToeBase")) + DVec3::new(0.0, 0.0, 0.06 * leg);
        let finger = |s: &str| at(&format!("{s}Hand")) + DVec3::new(0.0, -0.06 * leg, 0.0);
        match self.naming {
            Naming::Footwork => {
                for (name, parent, pos) in &fw {
                    add(name, parent.as_deref(), *pos + lift);
                }
            }
            Naming::Mixamo | Naming::Cmu => {
                let mixamo = self.naming == Naming::Mixamo;
                let pre = if mixamo { "mixamorig:" } else { "" };
                let n = |s: &str| format!("{pre}{s}");
                add(&n("Hips"), None, at("Hips"));
                if mixamo {
                    add(&n("Spine"), Some(&n("Hips")), at("Spine"));
                    add(&n("Spine1"), Some(&n("Spine")), lerp("Spine", "Chest", 0.5));
                    add(&n("Spine2"), Some(&n("Spine1")), at("Chest"));
                    add(&n("Neck"), Some(&n("Spine2")), at("Neck"));
                    add(&n("Head"), Some(&n("Neck")), at("Head"));
                    add(&n("HeadTop_End"), Some(&n("Head")), up("Head", 0.2));
                } else {
                    add("LowerBack", Some("Hips"), at("Spine"));
                    add("Spine", Some("LowerBack"), lerp("Spine", "Chest", 0.5));
                    add("Spine1", Some("Spine"), at("Chest"));
                    add("Neck", Some("Spine1"), at("Neck"));
                    add("Neck1", Some("Neck"), lerp("Neck", "Head", 0.5));
                    add("Head", Some("Neck1"), at("Head"));
                }
                let chest = if mixamo { n("Spine2") } else { "Spine1".into() };
                for s in ["Left", "Right"] {
                    let j = |x: &str| n(&format!("{s}{x}"));
                    let f = |x: &str| format!("{s}{x}");
                    add(&j("Shoulder"), Some(&chest), at(&f("Shoulder")));
                    add(&j("Arm"), Some(&j("Shoulder")), at(&f("Arm")));
                    add(&j("ForeArm"), Some(&j("Arm")), at(&f("ForeArm")));
                    add(&j("Hand"), Some(&j("ForeArm")), at(&f("Hand")));
                    add(&j("HandIndex1"), Some(&j("Hand")), finger(s));
                    let hip_parent = if mixamo {
                        n("Hips")
                    } else {
                        let hj = format!("{}HipJoint", &s[..1]);
                        add(&hj, Some("Hips"), at("Hips"));
                        hj
                    };
                    add(&j("UpLeg"), Some(&hip_parent), at(&f("UpLeg")));
                    add(&j("Leg"), Some(&j("UpLeg")), at(&f("Leg")));
                    add(&j("Foot"), Some(&j("Leg")), at(&f("Foot")));
                    add(&j("ToeBase"), Some(&j("Foot")), at(&f("ToeBase")));
                    add(&j("Toe_End"), Some(&j("ToeBase")), toe_tip(s));
                }
            }
            Naming::Rigify => {
                let spine = [
                    ("DEF-spine", at("Hips")),
                    ("DEF-spine.001", at("Spine")),
                    ("DEF-spine.002", lerp("Spine", "Chest", 0.5)),
                    ("DEF-spine.003", at("Chest")),
                    ("DEF-spine.004", at("Neck")),
                    ("DEF-spine.005", lerp("Neck", "Head", 0.5)),
                    ("DEF-spine.006", at("Head")),
                ];
                for (i, (name, pos)) in spine.iter().enumerate() {
                    add(name, (i > 0).then(|| spine[i - 1].0), *pos);
                }
                for (s, side) in [("L", "Left"), ("R", "Right")] {
                    let j = |x: &str| format!("DEF-{x}.{s}");
                    let f = |x: &str| format!("{side}{x}");
                    add(
                        &j("pelvis"),
                        Some("DEF-spine"),
                        lerp("Hips", &f("UpLeg"), 0.5),
                    );
                    add(&j("thigh"), Some("DEF-spine"), at(&f("UpLeg")));
                    add(&j("shin"), Some(&j("thigh")), at(&f("Leg")));
                    add(&j("foot"), Some(&j("shin")), at(&f("Foot")));
                    add(&j("toe"), Some(&j("foot")), at(&f("ToeBase")));
                    add(&j("shoulder"), Some("DEF-spine.003"), at(&f("Shoulder")));
                    add(&j("upper_arm"), Some(&j("shoulder")), at(&f("Arm")));
                    add(&j("forearm"), Some(&j("upper_arm")), at(&f("ForeArm")));
                    add(&j("hand"), Some(&j("forearm")), at(&f("Hand")));
                }
            }
            Naming::Unreal => {
                add("root", None, DVec3::ZERO);
                add("pelvis", Some("root"), at("Hips"));
                add("spine_01", Some("pelvis"), at("Spine"));
                add("spine_02", Some("spine_01"), lerp("Spine", "Chest", 0.5));
                add("spine_03", Some("spine_02"), at("Chest"));
                add("neck_01", Some("spine_03"), at("Neck"));
                add("head", Some("neck_01"), at("Head"));
                for (s, side) in [("l", "Left"), ("r", "Right")] {
                    let j = |x: &str| format!("{x}_{s}");
                    let f = |x: &str| format!("{side}{x}");
                    add(&j("clavicle"), Some("spine_03"), at(&f("Shoulder")));
                    add(&j("upperarm"), Some(&j("clavicle")), at(&f("Arm")));
                    add(&j("lowerarm"), Some(&j("upperarm")), at(&f("ForeArm")));
                    add(&j("hand"), Some(&j("lowerarm")), at(&f("Hand")));
                    add(&j("thigh"), Some("pelvis"), at(&f("UpLeg")));
                    add(
                        &j("thigh_twist_01"),
                        Some(&j("thigh")),
                        lerp(&f("UpLeg"), &f("Leg"), 0.5),
                    );
                    add(&j("calf"), Some(&j("thigh")), at(&f("Leg")));
                    add(&j("foot"), Some(&j("calf")), at(&f("Foot")));
                    add(&j("ball"), Some(&j("foot")), at(&f("ToeBase")));
                }
            }
            Naming::Vrm => {
                add("J_Bip_C_Hips", None, at("Hips"));
                add("J_Bip_C_Spine", Some("J_Bip_C_Hips"), at("Spine"));
                add(
                    "J_Bip_C_Chest",
                    Some("J_Bip_C_Spine"),
                    lerp("Spine", "Chest", 0.5),
                );
                add("J_Bip_C_UpperChest", Some("J_Bip_C_Chest"), at("Chest"));
                add("J_Bip_C_Neck", Some("J_Bip_C_UpperChest"), at("Neck"));
                add("J_Bip_C_Head", Some("J_Bip_C_Neck"), at("Head"));
                for (s, side) in [("L", "Left"), ("R", "Right")] {
                    let j = |x: &str| format!("J_Bip_{s}_{x}");
                    let f = |x: &str| format!("{side}{x}");
                    add(
                        &j("Shoulder"),
                        Some("J_Bip_C_UpperChest"),
                        at(&f("Shoulder")),
                    );
                    add(&j("UpperArm"), Some(&j("Shoulder")), at(&f("Arm")));
                    add(&j("LowerArm"), Some(&j("UpperArm")), at(&f("ForeArm")));
                    add(&j("Hand"), Some(&j("LowerArm")), at(&f("Hand")));
                    add(&j("UpperLeg"), Some("J_Bip_C_Hips"), at(&f("UpLeg")));
                    add(&j("LowerLeg"), Some(&j("UpperLeg")), at(&f("Leg")));
                    add(&j("Foot"), Some(&j("LowerLeg")), at(&f("Foot")));
                    add(&j("ToeBase"), Some(&j("Foot")), at(&f("ToeBase")));
                }
            }
        }
        if self.stylised {
            stylise(&mut list, self.naming, leg);
        }
        if self.without_left_foot {
            let foot = left_foot_name(self.naming);
            if let Some(k) = list.iter().position(|b| b.0 == foot) {
                let parent = list[k].1.clone();
                list.remove(k);
                for b in &mut list {
                    if b.1.as_deref() == Some(foot) {
                        b.1 = parent.clone();
                    }
                }
            }
        }
        // The arms' rest pose: each arm chain turned about its shoulder joint.
        let angle = match self.arms {
            ArmRest::TPose => core::f64::consts::FRAC_PI_2,
            ArmRest::APose => core::f64::consts::FRAC_PI_4,
            ArmRest::Down => 0.0,
        };
        let parent_of = |list: &Vec<(String, Option<String>, DVec3)>, i: usize| {
            list[i]
                .1
                .as_deref()
                .and_then(|p| list.iter().position(|b| b.0 == p))
        };
        for (side, sign) in [(0usize, 1.0), (1, -1.0)] {
            let arm = upper_arm_name(self.naming, side);
            let Some(upper) = list.iter().position(|b| b.0 == arm) else {
                continue;
            };
            let pivot = list[upper].2;
            let turn = DQuat::from_rotation_z(sign * angle);
            for i in 0..list.len() {
                let mut k = Some(i);
                let mut below = false;
                while let Some(x) = k {
                    if x == upper {
                        below = true;
                        break;
                    }
                    k = parent_of(&list, x);
                }
                if below {
                    list[i].2 = pivot + turn * (list[i].2 - pivot);
                }
            }
        }
        // Turn, place and scale the character.
        let facing = DQuat::from_rotation_y(self.facing_yaw_rad);
        let units = if self.centimetres { 100.0 } else { 1.0 };
        let baked = |p: DVec3| {
            if self.scaled_armature {
                p * units
            } else {
                (facing * p + self.root_offset_m) * units
            }
        };
        let mut bones: Vec<SampleBone> = Vec::with_capacity(list.len());
        for (name, parent, pos) in &list {
            let parent = parent
                .as_deref()
                .and_then(|p| bones.iter().position(|b| b.name == p));
            bones.push(SampleBone {
                name: name.clone(),
                parent,
                pos: baked(*pos),
                rot: DQuat::IDENTITY,
            });
        }
        // Bone axes: along the bone to its first child (leaves: as their parent).
        let turn_all = if self.scaled_armature {
            DQuat::IDENTITY
        } else {
            facing
        };
        for i in 0..bones.len() {
            let child = (0..bones.len()).find(|&c| bones[c].parent == Some(i));
            let dir = match (child, bones[i].parent) {
                (Some(c), _) => bones[c].pos - bones[i].pos,
                (None, Some(p)) => bones[i].pos - bones[p].pos,
                (None, None) => DVec3::Y,
            };
            let dir = if dir.length() > 1.0e-9 {
                dir.normalize()
            } else {
                DVec3::Y
            };
            bones[i].rot = match self.axes {
                BoneAxes::Scene => turn_all,
                BoneAxes::AlongY => DQuat::from_rotation_arc(DVec3::Y, dir),
                BoneAxes::AlongX => DQuat::from_rotation_arc(DVec3::X, dir),
            };
        }
        bones
    }

    /// The `Armature` node's transform, when the bones hang under one.
    fn armature(&self) -> Option<Similarity> {
        self.scaled_armature.then(|| Similarity {
            translation: self.root_offset_m,
            rotation: DQuat::from_rotation_y(self.facing_yaw_rad),
            scale: 0.01,
        })
    }

    /// The character as BVH text (bone axes are the scene's; a one-frame motion at rest).
    pub fn to_bvh(&self) -> String {
        let bones = self.bones();
        let mut out = String::from("HIERARCHY\n");
        let bones = &bones;
        let children = |j: usize| (0..bones.len()).filter(move |&c| bones[c].parent == Some(j));
        let mut stack: Vec<(usize, usize, bool)> = vec![(0, 0, false)];
        let mut channels = 0;
        while let Some((j, depth, closing)) = stack.pop() {
            let pad = "  ".repeat(depth);
            if closing {
                out.push_str(&format!("{pad}}}\n"));
                continue;
            }
            let (word, offset, ch) = match bones[j].parent {
                None => (
                    "ROOT",
                    bones[j].pos,
                    "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
                ),
                Some(p) => (
                    "JOINT",
                    bones[j].pos - bones[p].pos,
                    "CHANNELS 3 Zrotation Xrotation Yrotation",
                ),
            };
            channels += if bones[j].parent.is_none() { 6 } else { 3 };
            out.push_str(&format!(
                "{pad}{word} {}\n{pad}{{\n{pad}  OFFSET {:.6} {:.6} {:.6}\n{pad}  {ch}\n",
                bones[j].name, offset.x, offset.y, offset.z
            ));
            let kids: Vec<usize> = children(j).collect();
            if kids.is_empty() {
                out.push_str(&format!("{pad}  End Site\n{pad}  {{\n{pad}    OFFSET 0.000000 0.000000 0.000000\n{pad}  }}\n"));
            }
            stack.push((j, depth, true));
            for &c in kids.iter().rev() {
                stack.push((c, depth + 1, false));
            }
        }
        let root = bones[0].pos;
        let mut line = format!("{:.6} {:.6} {:.6}", root.x, root.y, root.z);
        for _ in 3..channels {
            line.push_str(" 0.000000");
        }
        out.push_str(&format!(
            "MOTION\nFrames: 1\nFrame Time: 0.033333\n{line}\n"
        ));
        out
    }

    /// The character as a binary glTF.
    pub fn to_glb(&self) -> Vec<u8> {
        let (json, bin) = self.gltf_parts();
        let mut json = json.to_string().into_bytes();
        json.resize(json.len().next_multiple_of(4), b' ');
        let mut bin = bin;
        bin.resize(bin.len().next_multiple_of(4), 0);
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::with_capacity(total);
        for w in [
            0x4654_6C67u32,
            2,
            total as u32,
            json.len() as u32,
            0x4E4F_534A,
        ] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        out.extend_from_slice(&json);
        for w in [bin.len() as u32, 0x004E_4942] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        out.extend_from_slice(&bin);
        out
    }

    /// The character as a JSON glTF with its buffer embedded as a data URI.
    pub fn to_gltf(&self) -> Vec<u8> {
        let (mut json, bin) = self.gltf_parts();
        json["buffers"][0]["uri"] = json!(format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bin)
        ));
        json.to_string().into_bytes()
    }

    /// The glTF JSON and its binary buffer.
    fn gltf_parts(&self) -> (Value, Vec<u8>) {
        let bones = self.bones();
        let armature = self.armature();
        let n = bones.len();
        // Bone transforms in armature space, then the nodes' local ones.
        let local = |i: usize| {
            let w = Similarity {
                translation: bones[i].pos,
                rotation: bones[i].rot,
                scale: 1.0,
            };
            match bones[i].parent {
                Some(p) => Similarity {
                    translation: bones[p].pos,
                    rotation: bones[p].rot,
                    scale: 1.0,
                }
                .inverse()
                .then(&w),
                None => w,
            }
        };
        let scene_of = |s: Similarity| armature.map_or(s, |a| a.then(&s));
        let mut nodes: Vec<Value> = Vec::new();
        for i in 0..n {
            let l = local(i);
            let children: Vec<usize> = (0..n).filter(|&c| bones[c].parent == Some(i)).collect();
            let mut node = json!({
                "name": bones[i].name,
                "translation": l.translation.to_array(),
                "rotation": l.rotation.to_array(),
            });
            if !children.is_empty() {
                node["children"] = json!(children);
            }
            nodes.push(node);
        }
        let roots: Vec<usize> = (0..n).filter(|&i| bones[i].parent.is_none()).collect();
        let mut scene_nodes: Vec<usize> = Vec::new();
        match armature {
            Some(a) => {
                nodes.push(json!({
                    "name": "Armature",
                    "translation": a.translation.to_array(),
                    "rotation": a.rotation.to_array(),
                    "scale": [a.scale, a.scale, a.scale],
                    "children": roots,
                }));
                scene_nodes.push(n);
            }
            None => scene_nodes.extend(&roots),
        }
        let mesh_node = nodes.len();
        nodes.push(json!({"name": "Body", "mesh": 0, "skin": 0}));
        scene_nodes.push(mesh_node);

        // One tube per bone from its joint to its first child (leaves: a short one), its
        // end rings weighted half to the neighbouring bone so the skin bends at the joints.
        // In the scene's units: centimetres unless an Armature node scales them to metres.
        let scene_units = if self.centimetres && !self.scaled_armature {
            100.0
        } else {
            1.0
        };
        let half = BOX_HALF_WIDTH_PER_LEG * self.leg_length_m * scene_units;
        let world: Vec<Similarity> = (0..n)
            .map(|i| {
                scene_of(Similarity {
                    translation: bones[i].pos,
                    rotation: bones[i].rot,
                    scale: 1.0,
                })
            })
            .collect();
        // The Unreal mannequin's `root` bone stays on the ground at the origin (root motion
        // is its parent's business): as in Epic's, no skin is weighted to it.
        // Each foot's tubes stand on its own lowest joint (legs of unequal length each have
        // a sole), the mesh's sole `sole_below_joints_m` below it.
        let under = |i: usize, top: usize| {
            let mut k = Some(i);
            while let Some(b) = k {
                if b == top {
                    return true;
                }
                k = bones[b].parent;
            }
            false
        };
        let foot_of = |i: usize| {
            (0..2)
                .filter_map(|side| {
                    let foot = &leg_names(self.naming, side)[2];
                    bones.iter().position(|b| &b.name == foot)
                })
                .find(|&f| under(i, f))
        };
        let floor_of = |i: usize| {
            let lowest = match foot_of(i) {
                Some(f) => (0..n)
                    .filter(|&j| under(j, f))
                    .map(|j| world[j].translation.y)
                    .fold(f64::INFINITY, f64::min),
                None => world
                    .iter()
                    .map(|w| w.translation.y)
                    .fold(f64::INFINITY, f64::min),
            };
            lowest - self.sole_below_joints_m * scene_units
        };
        let body_bones: Vec<BodyBone> = (0..n)
            .map(|i| BodyBone {
                name: &bones[i].name,
                parent: bones[i].parent,
                position: world[i].translation,
                up: world[i].rotation * DVec3::Y,
                skinned: !(self.naming == Naming::Unreal && bones[i].parent.is_none()),
                floor_y: Some(floor_of(i)),
            })
            .collect();
        let BodyMesh {
            positions,
            normals,
            uvs,
            joints,
            weights,
            indices,
        } = body_mesh(
            &body_bones,
            half,
            HEAD_HEIGHT_PER_LEG * self.leg_length_m * scene_units,
        );
        let ibm: Vec<f32> = world
            .iter()
            .flat_map(|w| w.matrix().inverse().as_mat4().to_cols_array())
            .collect();
        let count = positions.len();
        let mut bin: Vec<u8> = Vec::new();
        let mut views: Vec<Value> = Vec::new();
        let mut view = |bin: &mut Vec<u8>, bytes: Vec<u8>, target: Option<u32>| {
            bin.resize(bin.len().next_multiple_of(4), 0);
            let mut v = json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len()});
            if let Some(t) = target {
                v["target"] = json!(t);
            }
            bin.extend_from_slice(&bytes);
            views.push(v);
            views.len() - 1
        };
        let f32s = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let flat3: Vec<f32> = positions.iter().flatten().copied().collect();
        let lo = (0..3)
            .map(|k| positions.iter().map(|p| p[k]).fold(f32::INFINITY, f32::min))
            .collect::<Vec<_>>();
        let hi = (0..3)
            .map(|k| {
                positions
                    .iter()
                    .map(|p| p[k])
                    .fold(f32::NEG_INFINITY, f32::max)
            })
            .collect::<Vec<_>>();
        let v_pos = view(&mut bin, f32s(&flat3), Some(34962));
        let v_nrm = view(
            &mut bin,
            f32s(&normals.iter().flatten().copied().collect::<Vec<_>>()),
            Some(34962),
        );
        let v_uv = view(
            &mut bin,
            f32s(&uvs.iter().flatten().copied().collect::<Vec<_>>()),
            Some(34962),
        );
        let v_jnt = view(
            &mut bin,
            joints
                .iter()
                .flatten()
                .flat_map(|j| j.to_le_bytes())
                .collect(),
            Some(34962),
        );
        let flat_weights: Vec<f32> = weights.iter().flatten().copied().collect();
        let v_wgt = view(&mut bin, f32s(&flat_weights), Some(34962));
        let v_idx = view(
            &mut bin,
            indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
            Some(34963),
        );
        let v_ibm = view(&mut bin, f32s(&ibm), None);
        let png = base64::engine::general_purpose::STANDARD
            .decode(PIXEL_PNG_BASE64)
            .unwrap_or_default();
        let v_img = view(&mut bin, png, None);
        let mut doc = json!({
            "asset": {"version": "2.0", "generator": "footwork sample rig"},
            "scene": 0,
            "scenes": [{"nodes": scene_nodes}],
            "nodes": nodes,
            "meshes": [{"name": "Body", "primitives": [{
                "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "JOINTS_0": 3, "WEIGHTS_0": 4},
                "indices": 5, "material": 0
            }]}],
            "materials": [{"name": "Skin", "pbrMetallicRoughness": {
                "baseColorFactor": [0.8, 0.6, 0.5, 1.0], "baseColorTexture": {"index": 0},
                "metallicFactor": 0.0, "roughnessFactor": 0.8
            }}],
            "textures": [{"sampler": 0, "source": 0}],
            "samplers": [{"magFilter": 9729, "minFilter": 9729}],
            "images": [{"bufferView": v_img, "mimeType": "image/png"}],
            "skins": [{"joints": (0..n).collect::<Vec<_>>(), "inverseBindMatrices": 6}],
            "accessors": [
                {"bufferView": v_pos, "componentType": 5126, "count": count, "type": "VEC3", "min": lo, "max": hi},
                {"bufferView": v_nrm, "componentType": 5126, "count": count, "type": "VEC3"},
                {"bufferView": v_uv, "componentType": 5126, "count": count, "type": "VEC2"},
                {"bufferView": v_jnt, "componentType": 5123, "count": count, "type": "VEC4"},
                {"bufferView": v_wgt, "componentType": 5126, "count": count, "type": "VEC4"},
                {"bufferView": v_idx, "componentType": 5125, "count": indices.len(), "type": "SCALAR"},
                {"bufferView": v_ibm, "componentType": 5126, "count": n, "type": "MAT4"},
            ],
            "bufferViews": views,
            "buffers": [{"byteLength": bin.len()}],
        });
        if self.naming == Naming::Vrm {
            let mut human = serde_json::Map::new();
            for (vrm, name) in VRM_BONES {
                if let Some(i) = bones.iter().position(|b| b.name == *name) {
                    human.insert(vrm.to_string(), json!({"node": i}));
                }
            }
            doc["extensionsUsed"] = json!(["VRMC_vrm"]);
            doc["extensions"] = json!({"VRMC_vrm": {
                "specVersion": "1.0",
                "meta": {"name": "footwork sample", "authors": ["footwork"], "licenseUrl": "https://vrm.dev/licenses/1.0/"},
                "humanoid": {"humanBones": human}
            }});
        }
        (doc, bin)
    }

    /// The rest transform of each bone in scene space, by name (for tests comparing a rig
    /// read back with what was made).
    pub fn rest_scene(&self) -> Vec<(String, DMat4)> {
        let armature = self.armature();
        self.bones()
            .iter()
            .map(|b| {
                let s = Similarity {
                    translation: b.pos,
                    rotation: b.rot,
                    scale: 1.0,
                };
                (b.name.clone(), armature.map_or(s, |a| a.then(&s)).matrix())
            })
            .collect()
    }
}

/// The sample's leg bones, per side: thigh, shin, foot, toe (names of the naming).
fn leg_names(naming: Naming, side: usize) -> [String; 4] {
    let (l, dot, under) = if side == 0 {
        ("Left", "L", "l")
    } else {
        ("Right", "R", "r")
    };
    match naming {
        Naming::Footwork | Naming::Cmu => {
            ["UpLeg", "Leg", "Foot", "ToeBase"].map(|b| format!("{l}{b}"))
        }
        Naming::Mixamo => ["UpLeg", "Leg", "Foot", "ToeBase"].map(|b| format!("mixamorig:{l}{b}")),
        Naming::Rigify => ["thigh", "shin", "foot", "toe"].map(|b| format!("DEF-{b}.{dot}")),
        Naming::Unreal => ["thigh", "calf", "foot", "ball"].map(|b| format!("{b}_{under}")),
        Naming::Vrm => {
            ["UpperLeg", "LowerLeg", "Foot", "ToeBase"].map(|b| format!("J_Bip_{dot}_{b}"))
        }
    }
}

/// Moves the joints of a sample's list to the stylised proportions ([`SampleRig::stylised`]).
fn stylise(list: &mut [(String, Option<String>, DVec3)], naming: Naming, leg: f64) {
    let pos =
        |list: &[(String, Option<String>, DVec3)], n: &str| list.iter().position(|b| b.0 == n);
    // Everything below a joint (the joint included), by the parent names.
    let below = |list: &[(String, Option<String>, DVec3)], top: usize| -> Vec<usize> {
        let mut out = vec![top];
        let mut k = 0;
        while k < out.len() {
            let name = list[out[k]].0.clone();
            out.extend((0..list.len()).filter(|&c| list[c].1.as_deref() == Some(name.as_str())));
            k += 1;
        }
        out
    };
    // The hips bone up, alone (its children stay where they are).
    if let Some(h) = list
        .iter()
        .position(|b| b.1.is_none() || matches!(b.0.as_str(), "pelvis"))
    {
        let h = if list[h].0 == "root" {
            pos(list, "pelvis").unwrap_or(h)
        } else {
            h
        };
        list[h].2.y += 0.06 * leg;
    }
    for side in 0..2 {
        let [_, shin, foot, toe] = leg_names(naming, side);
        let (Some(knee), Some(ankle)) = (pos(list, &shin), pos(list, &foot)) else {
            continue;
        };
        // The knee forward (a bent rest stance): the knee alone moves.
        list[knee].2.z += 0.03 * leg;
        let ankle_at = list[ankle].2;
        // Longer below the knee on the left: the foot and what hangs from it go down.
        if side == 0 {
            let drop = 0.04 * (list[knee].2 - ankle_at).length();
            for i in below(list, ankle) {
                list[i].2.y -= drop;
            }
        }
        // The foot 20 % longer and its toes turned out by 0.2 rad about the ankle.
        let ankle_at = list[ankle].2;
        let out = DQuat::from_rotation_y(if side == 0 { 0.2 } else { -0.2 });
        if let Some(t) = pos(list, &toe) {
            for i in below(list, t) {
                let d = list[i].2 - ankle_at;
                list[i].2 = ankle_at + out * DVec3::new(d.x, d.y, d.z * 1.2);
            }
        }
    }
}

/// VRM 1.0 humanoid bone -> the VRoid-style sample's bone name.
const VRM_BONES: &[(&str, &str)] = &[
    ("hips", "J_Bip_C_Hips"),
    ("spine", "J_Bip_C_Spine"),
    ("chest", "J_Bip_C_Chest"),
    ("upperChest", "J_Bip_C_UpperChest"),
    ("neck", "J_Bip_C_Neck"),
    ("head", "J_Bip_C_Head"),
    ("leftShoulder", "J_Bip_L_Shoulder"),
    ("leftUpperArm", "J_Bip_L_UpperArm"),
    ("leftLowerArm", "J_Bip_L_LowerArm"),
    ("leftHand", "J_Bip_L_Hand"),
    ("rightShoulder", "J_Bip_R_Shoulder"),
    ("rightUpperArm", "J_Bip_R_UpperArm"),
    ("rightLowerArm", "J_Bip_R_LowerArm"),
    ("rightHand", "J_Bip_R_Hand"),
    ("leftUpperLeg", "J_Bip_L_UpperLeg"),
    ("leftLowerLeg", "J_Bip_L_LowerLeg"),
    ("leftFoot", "J_Bip_L_Foot"),
    ("leftToes", "J_Bip_L_ToeBase"),
    ("rightUpperLeg", "J_Bip_R_UpperLeg"),
    ("rightLowerLeg", "J_Bip_R_LowerLeg"),
    ("rightFoot", "J_Bip_R_Foot"),
    ("rightToes", "J_Bip_R_ToeBase"),
];

fn left_foot_name(naming: Naming) -> &'static str {
    match naming {
        Naming::Footwork | Naming::Cmu => "LeftFoot",
        Naming::Mixamo => "mixamorig:LeftFoot",
        Naming::Rigify => "DEF-foot.L",
        Naming::Unreal => "foot_l",
        Naming::Vrm => "J_Bip_L_Foot",
    }
}

fn upper_arm_name(naming: Naming, side: usize) -> String {
    let (l, r) = match naming {
        Naming::Footwork | Naming::Cmu => ("LeftArm", "RightArm"),
        Naming::Mixamo => ("mixamorig:LeftArm", "mixamorig:RightArm"),
        Naming::Rigify => ("DEF-upper_arm.L", "DEF-upper_arm.R"),
        Naming::Unreal => ("upperarm_l", "upperarm_r"),
        Naming::Vrm => ("J_Bip_L_UpperArm", "J_Bip_R_UpperArm"),
    };
    if side == 0 { l } else { r }.to_string()
}

/// A raw skeleton's joints depth-first: name, parent name, model-space rest position.
fn flatten(raw: &RawSkeleton) -> Vec<(String, Option<String>, DVec3)> {
    let mut out = Vec::new();
    let mut stack: Vec<(&RawJoint, Option<String>, DVec3)> = vec![(&raw.root, None, DVec3::ZERO)];
    while let Some((j, parent, base)) = stack.pop() {
        let pos = if parent.is_some() {
            base + DVec3::from_array(j.offset_m)
        } else {
            DVec3::ZERO
        };
        out.push((j.name.clone(), parent, pos));
        for c in j.children.iter().rev() {
            stack.push((c, Some(j.name.clone()), pos));
        }
    }
    out
}
