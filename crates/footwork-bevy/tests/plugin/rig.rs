//! A rig's bones: a glTF scene spawned as Bevy does (an entity per node, with its `Name`
//! and `Transform`, under the biped's entity) is bound by bone name, and after transform
//! propagation each bone's world transform is footwork-anim's retargeted pose of the same
//! frame (read from the file itself), interpolated by the fixed clock's overstep.

use std::time::Duration;

use bevy::prelude::*;
use footwork_anim::rig::sample::{ArmRest, BoneAxes, Naming, SampleRig};
use footwork_anim::rig::{BoneMap, Retargeter, Rig, RigPose};
use footwork_bevy::footwork_embed::glam::DVec3;
use footwork_bevy::footwork_embed::{CharacterInit, CharacterParams, PoseStyle, Simulation};
use footwork_bevy::prelude::*;
use footwork_bevy::WorldParams;

use crate::common::{app_with, fw, fw_quat, has_character, Received};

/// Spawns the glTF's node tree under `root` as Bevy's scene spawner does: one entity per
/// node with its name and local transform. Returns the entity of each node.
fn spawn_scene(app: &mut App, root: Entity, gltf: &[u8]) -> Vec<Entity> {
    let doc: serde_json::Value = serde_json::from_slice(gltf).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let f = |v: &serde_json::Value, n: usize, default: &[f32]| -> Vec<f32> {
        v.as_array()
            .map(|a| a.iter().map(|x| x.as_f64().unwrap() as f32).collect())
            .unwrap_or_else(|| default[..n].to_vec())
    };
    let entities: Vec<Entity> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let t = f(&n["translation"], 3, &[0.0; 3]);
            let r = f(&n["rotation"], 4, &[0.0, 0.0, 0.0, 1.0]);
            let s = f(&n["scale"], 3, &[1.0; 3]);
            let name = n["name"]
                .as_str()
                .map_or(format!("node{i}"), str::to_string);
            app.world_mut()
                .spawn((
                    Name::new(name),
                    Transform {
                        translation: Vec3::new(t[0], t[1], t[2]),
                        rotation: Quat::from_xyzw(r[0], r[1], r[2], r[3]),
                        scale: Vec3::new(s[0], s[1], s[2]),
                    },
                ))
                .id()
        })
        .collect();
    let mut has_parent = vec![false; nodes.len()];
    for (i, n) in nodes.iter().enumerate() {
        for c in n["children"].as_array().into_iter().flatten() {
            let c = c.as_u64().unwrap() as usize;
            has_parent[c] = true;
            app.world_mut()
                .entity_mut(entities[c])
                .insert(ChildOf(entities[i]));
        }
    }
    for (i, e) in entities.iter().enumerate() {
        if !has_parent[i] {
            app.world_mut().entity_mut(*e).insert(ChildOf(root));
        }
    }
    entities
}

/// The retargeted pose of the character's frames around the plugin's overstep, computed
/// from the file by footwork-anim alone.
pub struct Expected {
    pub retargeter: Retargeter,
}

impl Expected {
    fn new(file: &[u8], bone_map: Option<&str>) -> Self {
        Self::of(Rig::from_gltf(file).unwrap(), bone_map)
    }

    /// Of a rig already read.
    pub fn of(rig: Rig, bone_map: Option<&str>) -> Self {
        let map = match bone_map {
            Some(text) => BoneMap::from_toml_str(&rig, text).unwrap(),
            None => BoneMap::detect(&rig).unwrap(),
        };
        Self {
            retargeter: Retargeter::new(rig, &map).unwrap(),
        }
    }

    /// The rig's pose a fraction `alpha` past step `steps - 1` of a character of the rig's
    /// size added to a world at its step `added_at_step`, started at `init` and walking at
    /// `velocity` (`steps` counts the world's steps).
    pub fn pose(
        &self,
        params: CharacterParams,
        init: CharacterInit,
        velocity: DVec3,
        added_at_step: u64,
        steps: u64,
        alpha: f64,
    ) -> RigPose {
        let mut sim = Simulation::new(WorldParams::default()).unwrap();
        sim.step(added_at_step).unwrap();
        let id = sim.add_character(params, init).unwrap();
        sim.walk_velocity(
            id,
            footwork_bevy::footwork_embed::glam::DVec2::new(velocity.x, velocity.z),
        )
        .unwrap();
        let style = PoseStyle::default();
        // (Every frame from the character's addition posed through one history, as the plugin
        // poses them; the last two kept.)
        let mut history = footwork_anim::PoseHistory::new();
        let mut poses = Vec::new();
        for k in added_at_step..=steps {
            let mut p = history
                .pose(
                    self.retargeter.proxy_skeleton(),
                    &sim.frame(id).unwrap(),
                    &style,
                )
                .unwrap();
            footwork_anim::keep_above_terrain(
                self.retargeter.proxy_skeleton(),
                sim.world().terrain(),
                &mut p,
            );
            if k + 1 >= steps {
                poses.push(self.retargeter.pose(&p).unwrap());
            }
            if k < steps {
                sim.step(1).unwrap();
            }
        }
        RigPose::lerp(&poses[0], &poses[1], alpha)
    }
}

fn check_rig(sample: SampleRig, bone_map: Option<&str>, frame: Duration, updates: usize) {
    let file = sample.to_gltf();
    let expected = Expected::new(&file, bone_map);
    let mut app = app_with(FootworkPlugin::new(FixedUpdate), frame);
    let init = CharacterInit {
        position_xz: footwork_bevy::footwork_embed::glam::DVec2::new(1.0, -2.0),
        heading_rad: 0.4,
        ..CharacterInit::default()
    };
    let velocity = Vec2::new(0.5, 1.0);
    let biped = app
        .world_mut()
        .spawn((
            Biped {
                init,
                ..Biped::default()
            },
            BipedRig {
                bone_map_toml: bone_map.map(str::to_string),
                size_from_rig: true,
            },
            BipedCommand::Walk {
                velocity_xz_mps: velocity,
            },
        ))
        .id();
    // The scene appears a few frames later, as an asset-loaded one does.
    for _ in 0..3 {
        app.update();
    }
    assert!(!has_character(&app, biped));
    let nodes = spawn_scene(&mut app, biped, &file);
    for _ in 0..updates {
        app.update();
    }
    let bone_entities: Vec<Entity> = expected
        .retargeter
        .rig()
        .bones()
        .iter()
        .map(|b| nodes[b.node.unwrap()])
        .collect();
    assert_bones_follow(&app, biped, &expected, &bone_entities, init, velocity);
}

/// After the updates: the biped's character is sized from the rig and each bone's world
/// transform (`bone_entities`, in the rig's bone order) is the retargeted pose of the same
/// frames and overstep.
pub fn assert_bones_follow(
    app: &App,
    biped: Entity,
    expected: &Expected,
    bone_entities: &[Entity],
    init: CharacterInit,
    velocity: Vec2,
) {
    let faults = &app.world().resource::<Received>().faults;
    assert!(faults.is_empty(), "{faults:?}");
    let world = app.world().resource::<FootworkWorld>();
    let id = world.character_id(biped).expect("the rig was bound");
    let sim = world.simulation();
    let steps = sim.world().step_index();
    let added_at_step = world.added_at_step(biped).unwrap();
    assert!(steps - added_at_step > 50, "{steps}");
    // Sized from the rig.
    let measured = expected.retargeter.measure().character_params();
    // (measured on the f32 transforms of the spawned scene: equal to ~1e-8)
    let params = sim.character_params(id).unwrap().clone();
    let leg = params.leg_rest_length_m;
    assert!(
        (leg / measured.leg_rest_length_m - 1.0).abs() < 1e-6,
        "{leg}"
    );
    let alpha = app
        .world()
        .get::<BipedPose>(biped)
        .unwrap()
        .overstep_fraction;
    let v = DVec3::new(f64::from(velocity.x), 0.0, f64::from(velocity.y));
    let want = expected.pose(params, init, v, added_at_step, steps, alpha);
    let unit = expected.retargeter.measure().metres_per_unit;
    let rig = expected.retargeter.rig();
    let mut compared = 0;
    for (b, bone) in rig.bones().iter().enumerate() {
        let global = app
            .world()
            .get::<GlobalTransform>(bone_entities[b])
            .unwrap();
        let (scale, rotation, translation) = global.to_scale_rotation_translation();
        let w = &want.world[b];
        let want_t = w.translation * unit;
        let dt = (fw(translation) - want_t).length();
        // f32 transforms through ~10 levels, each rounding at the bone's distance from the
        // origin: 200 ulp of that distance (at least of 1 m), 2.4e-5 m at 1 m and 5e-5 m at
        // 2.1 m, where a walk takes the rig's twist bones after 50 steps.
        let tolerance_m = 200.0 * f64::from(f32::EPSILON) * want_t.length().max(1.0);
        assert!(
            dt < tolerance_m,
            "{}: {} m from the retargeted pose ({translation} vs {want_t})",
            bone.name,
            dt
        );
        // The angle of the turn between them, from its sine (acos of the dot loses half the
        // digits near zero).
        let d = fw_quat(rotation).normalize().conjugate() * w.rotation.normalize();
        let dq = 2.0 * d.xyz().length().min(1.0).asin();
        assert!(
            dq < 2e-4,
            "{}: turned {dq} rad from the retargeted pose",
            bone.name
        );
        let ds = f64::from(scale.x) - w.scale * unit;
        assert!(
            ds.abs() < 1e-5 * w.scale * unit,
            "{}: scale {scale}",
            bone.name
        );
        compared += 1;
    }
    assert_eq!(compared, rig.bone_count());
}

#[test]
fn mixamo_bones_follow_the_retargeted_pose_at_one_step_per_frame() {
    check_rig(SampleRig::default(), None, Duration::from_millis(10), 120);
}

#[test]
fn bones_are_interpolated_between_steps_at_other_frame_rates() {
    // Centimetres under a 0.01 armature, turned to face -Z, Blender's bone axes, A-pose.
    let sample = SampleRig {
        naming: Naming::Rigify,
        axes: BoneAxes::AlongY,
        arms: ArmRest::APose,
        leg_length_m: 0.9,
        centimetres: true,
        scaled_armature: true,
        facing_yaw_rad: std::f64::consts::PI,
        ..SampleRig::default()
    };
    check_rig(sample, None, Duration::from_millis(17), 90);
}

#[test]
fn other_conventions_and_units_bind() {
    for (naming, centimetres) in [
        (Naming::Unreal, true),
        (Naming::Cmu, false),
        (Naming::Footwork, false),
    ] {
        let sample = SampleRig {
            naming,
            axes: if naming == Naming::Unreal {
                BoneAxes::AlongX
            } else {
                BoneAxes::Scene
            },
            centimetres,
            ..SampleRig::default()
        };
        check_rig(sample, None, Duration::from_millis(7), 150);
    }
}

/// A VRoid avatar's bone map: Bevy's scene keeps no VRM extension, so its humanoid list is
/// given as a bone map file.
const VROID_BONE_MAP: &str = r#"[bones]
Hips = "J_Bip_C_Hips"
Spine = "J_Bip_C_Spine"
Chest = "J_Bip_C_Chest"
Neck = "J_Bip_C_Neck"
Head = "J_Bip_C_Head"
LeftUpLeg = "J_Bip_L_UpperLeg"
LeftLeg = "J_Bip_L_LowerLeg"
LeftFoot = "J_Bip_L_Foot"
LeftToeBase = "J_Bip_L_ToeBase"
RightUpLeg = "J_Bip_R_UpperLeg"
RightLeg = "J_Bip_R_LowerLeg"
RightFoot = "J_Bip_R_Foot"
RightToeBase = "J_Bip_R_ToeBase"
LeftShoulder = "J_Bip_L_Shoulder"
LeftArm = "J_Bip_L_UpperArm"
LeftForeArm = "J_Bip_L_LowerArm"
LeftHand = "J_Bip_L_Hand"
RightShoulder = "J_Bip_R_Shoulder"
RightArm = "J_Bip_R_UpperArm"
RightForeArm = "J_Bip_R_LowerArm"
RightHand = "J_Bip_R_Hand"
"#;

#[test]
fn a_vrm_avatar_binds_through_its_bone_map() {
    let sample = SampleRig {
        naming: Naming::Vrm,
        axes: BoneAxes::Scene,
        facing_yaw_rad: std::f64::consts::PI,
        ..SampleRig::default()
    };
    check_rig(sample, Some(VROID_BONE_MAP), Duration::from_millis(10), 100);
}

#[test]
fn a_rig_that_is_not_humanoid_is_rejected_with_what_is_missing() {
    let sample = SampleRig {
        without_left_foot: true,
        ..SampleRig::default()
    };
    let mut app = app_with(FootworkPlugin::new(FixedUpdate), Duration::from_millis(10));
    let biped = app
        .world_mut()
        .spawn((Biped::default(), BipedRig::default()))
        .id();
    spawn_scene(&mut app, biped, &sample.to_gltf());
    for _ in 0..10 {
        app.update();
    }
    let rejected = app.world().get::<BipedRejected>(biped).expect("rejected");
    assert!(
        rejected.0.to_string().contains("LeftFoot"),
        "{}",
        rejected.0
    );
    assert!(!has_character(&app, biped));
    // Once, not every frame.
    assert_eq!(app.world().resource::<Received>().faults.len(), 1);
    // A bone map naming a bone the rig lacks is refused too.
    let mut app = app_with(FootworkPlugin::new(FixedUpdate), Duration::from_millis(10));
    let biped = app
        .world_mut()
        .spawn((
            Biped::default(),
            BipedRig {
                bone_map_toml: Some("[bones]\nHips = \"pelvis_that_is_not_there\"\n".into()),
                size_from_rig: true,
            },
        ))
        .id();
    spawn_scene(&mut app, biped, &SampleRig::default().to_gltf());
    for _ in 0..5 {
        app.update();
    }
    let rejected = app.world().get::<BipedRejected>(biped).expect("rejected");
    assert!(
        rejected.0.to_string().contains("pelvis_that_is_not_there"),
        "{}",
        rejected.0
    );
}
