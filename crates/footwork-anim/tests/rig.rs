//! A user's rig: sample characters made in each convention (names, bone axes, units, rest
//! poses, a root offset and facing), read back from glTF and BVH, mapped, sized and driven
//! by a simulated walk: the bone map found, the soles on the simulated contacts within 1 cm,
//! the toes planted in stance (under 1 cm of drift), bone lengths constant, the hips on the
//! path; the written glTF keeps everything of the user's file and adds the clip; footwork's
//! own skeleton given as a rig moves as footwork's pose; a rig without a foot is refused.

mod support;

use footwork_anim::rig::sample::{ArmRest, BoneAxes, Naming, SampleRig};
use footwork_anim::rig::{
    rig_bvh, write_rig_gltf, BoneMap, Convention, Retargeter, Rig, RigClip, RigError, RigPose,
};
use footwork_anim::{pose_from_frame, PoseStyle, Recorder};
use footwork_core::glam::{DQuat, DVec3};
use footwork_core::{CharacterFrame, CharacterInit, Command, FootContact, World, WorldParams};

/// Allowed distance of a sole from its simulated contact, and of a planted toe from where it
/// was planted, m (the 1 cm).
const FOOT_TOLERANCE_M: f64 = 0.01;

/// Relative change allowed of a bone's length between frames: rounding only.
const BONE_LENGTH_TOLERANCE: f64 = 1.0e-9;

/// Simulated steps of the walks (4 s at 100 Hz: several strides after the start).
const WALK_STEPS: u64 = 400;

fn all_samples() -> Vec<(String, SampleRig)> {
    let base = SampleRig::default();
    vec![
        (
            "mixamo-y-t-cm-armature".into(),
            SampleRig {
                naming: Naming::Mixamo,
                axes: BoneAxes::AlongY,
                arms: ArmRest::TPose,
                centimetres: true,
                scaled_armature: true,
                root_offset_m: DVec3::new(1.5, 0.0, -2.0),
                ..base
            },
        ),
        (
            "rigify-y-a".into(),
            SampleRig {
                naming: Naming::Rigify,
                axes: BoneAxes::AlongY,
                arms: ArmRest::APose,
                leg_length_m: 0.8,
                ..base
            },
        ),
        (
            "unreal-x-a-cm".into(),
            SampleRig {
                naming: Naming::Unreal,
                axes: BoneAxes::AlongX,
                arms: ArmRest::APose,
                centimetres: true,
                leg_length_m: 1.1,
                ..base
            },
        ),
        (
            "vrm-y-t-facing-back".into(),
            SampleRig {
                naming: Naming::Vrm,
                axes: BoneAxes::AlongY,
                arms: ArmRest::TPose,
                facing_yaw_rad: core::f64::consts::PI,
                leg_length_m: 0.75,
                ..base
            },
        ),
        (
            "cmu-scene-down-offset".into(),
            SampleRig {
                naming: Naming::Cmu,
                axes: BoneAxes::Scene,
                arms: ArmRest::Down,
                root_offset_m: DVec3::new(-0.5, 0.3, 4.0),
                facing_yaw_rad: 0.7,
                ..base
            },
        ),
        (
            "unreal-stylised".into(),
            SampleRig {
                naming: Naming::Unreal,
                axes: BoneAxes::AlongY,
                arms: ArmRest::APose,
                stylised: true,
                ..base
            },
        ),
        (
            "mixamo-stylised-cm".into(),
            SampleRig {
                naming: Naming::Mixamo,
                axes: BoneAxes::AlongX,
                centimetres: true,
                stylised: true,
                leg_length_m: 0.9,
                ..base
            },
        ),
        (
            "footwork".into(),
            SampleRig {
                naming: Naming::Footwork,
                axes: BoneAxes::Scene,
                arms: ArmRest::Down,
                ..base
            },
        ),
    ]
}

fn expected_convention(naming: Naming) -> Convention {
    match naming {
        Naming::Footwork | Naming::Mixamo | Naming::Cmu => Convention::Mixamo,
        Naming::Rigify => Convention::Rigify,
        Naming::Unreal => Convention::Unreal,
        Naming::Vrm => Convention::Vrm,
    }
}

/// A walk of the rig's size: each frame with footwork's pose on the proxy skeleton and the
/// rig's pose.
fn walk(
    target: &Retargeter,
    speed_mps: f64,
    turn: bool,
) -> Vec<(CharacterFrame, footwork_anim::Pose, RigPose)> {
    walk_with_leg(
        target,
        speed_mps,
        turn,
        target.measure().leg_rest_length_m(),
    )
}

/// [`walk`] of a simulated character whose leg rest length is `leg_m` (a scenario's own),
/// the rest of its size the rig's.
fn walk_with_leg(
    target: &Retargeter,
    speed_mps: f64,
    turn: bool,
    leg_m: f64,
) -> Vec<(CharacterFrame, footwork_anim::Pose, RigPose)> {
    let mut world = World::new(WorldParams::default()).unwrap();
    let mut params = footwork_core::CharacterParams::for_leg_length(leg_m);
    let sized = target.measure().character_params();
    params.hip_half_width_m = sized.hip_half_width_m;
    params.foot_length_m = sized.foot_length_m;
    let id = world
        .add_character(params, CharacterInit::default())
        .unwrap();
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, speed_mps),
            },
        )
        .unwrap();
    let mut recorder =
        Recorder::with_skeleton(&world, id, 1, target.proxy_skeleton().clone()).unwrap();
    for step in 0..WALK_STEPS {
        if turn && step == WALK_STEPS / 2 {
            world
                .set_command(
                    id,
                    Command::Velocity {
                        velocity_mps: DVec3::new(speed_mps, 0.0, 0.0),
                    },
                )
                .unwrap();
        }
        world.step().unwrap();
        recorder.observe(&world).unwrap();
    }
    let recording = recorder.finish();
    recording
        .frames
        .iter()
        .map(|f| {
            let pose = pose_from_frame(&recording.skeleton, f, &PoseStyle::default()).unwrap();
            let rig_pose = target.pose(&pose).unwrap();
            (*f, pose, rig_pose)
        })
        .collect()
}

fn retargeter_of(rig: Rig) -> Retargeter {
    let map = BoneMap::detect(&rig).unwrap();
    Retargeter::new(rig, &map).unwrap()
}

/// Checks soles, toes, bone lengths and the hips for one walk; returns the worst sole error
/// and the worst toe drift, m.
fn check_walk(
    label: &str,
    target: &Retargeter,
    frames: &[(CharacterFrame, footwork_anim::Pose, RigPose)],
) -> (f64, f64) {
    let unit = target.measure().metres_per_unit;
    let mut worst_sole = 0.0f64;
    let mut worst_drift = 0.0f64;
    for side in 0..2 {
        let mut planted: Option<DVec3> = None;
        for (frame, pose, rig) in frames {
            let foot = &frame.feet[side];
            // The sole on footwork's sole point, which is the contact for a flat foot.
            let e = (rig.soles_world_m[side] - pose.sole_world_m(target.proxy_skeleton(), side))
                .length();
            worst_sole = worst_sole.max(e);
            if foot.contact == FootContact::Stance && pose.legs[side].heel_rise_rad == 0.0 {
                // The rig's sole is where footwork's is: on the contact.
                let e = (rig.soles_world_m[side] - foot.pos_world).length();
                worst_sole = worst_sole.max(e);
            }
            // The ball of the foot stays where it was planted while the foot is in stance and
            // down on its ball: flat or with the heel raised. Before that, on the heel with
            // the toe up (a negative heel rise), the ball is still coming down; the heel's
            // own stay is the pose's (tests/gait_pose.rs), which the sole check above holds
            // the rig to.
            let on_ball = pose.legs[side].heel_rise_rad >= 0.0;
            // Where the core's leg is past the pose's softened reach, footwork's own foot
            // stops short of its contact (checked above: the rig follows it exactly).
            let reached = pose.ik_clamped_count == 0;
            if foot.contact == FootContact::Stance && !foot.slipping && on_ball {
                let ball = rig.balls_world_m[side];
                match planted {
                    Some(p) if reached => worst_drift = worst_drift.max((ball - p).length()),
                    None if reached => planted = Some(ball),
                    _ => {}
                }
            } else {
                planted = None;
            }
        }
    }
    // Bone lengths: every bone's distance to its parent as at rest.
    let rest = target.rig().rest_world();
    for (_, _, rig) in frames {
        for (i, b) in target.rig().bones().iter().enumerate() {
            if let Some(p) = b.parent {
                if i == target.hips_bone() {
                    continue;
                }
                let r = (rest[i].translation - rest[p].translation).length();
                let now = (rig.world[i].translation - rig.world[p].translation).length();
                assert!(
                    (now - r).abs() <= BONE_LENGTH_TOLERANCE * r.max(1.0),
                    "{label}: bone {} changed length {r} -> {now}",
                    b.name
                );
            }
        }
    }
    // The hips face as footwork's pelvis: the rig's rest forward turned with its hips bone.
    let hips = target.hips_bone();
    let rest_forward_scene = target.measure().scene_to_body.conjugate() * DVec3::Z;
    let proxy_hips = target.proxy_skeleton().index_of("Hips").unwrap();
    for (_, pose, rig) in frames {
        let turn = rig.world[hips].rotation * rest[hips].rotation.conjugate();
        let forward = turn * rest_forward_scene;
        let want = pose.world[proxy_hips].rotation * DVec3::Z;
        assert!(
            (forward - want).length() < 1.0e-9,
            "{label}: hips face {forward}, footwork {want}"
        );
    }
    // The hips follow the simulated body: within the pelvis's offset from the CoM.
    for (frame, _, rig) in frames {
        let hips = rig.world[target.hips_bone()].translation * unit;
        let d = (hips - frame.com_pos_world).length();
        assert!(
            d < 0.3 * target.measure().leg_rest_length_m(),
            "{label}: hips {d} m from the CoM"
        );
    }
    assert!(
        worst_sole < FOOT_TOLERANCE_M,
        "{label}: a sole is {worst_sole} m from its contact"
    );
    assert!(
        worst_drift < FOOT_TOLERANCE_M,
        "{label}: a planted toe drifted {worst_drift} m"
    );
    (worst_sole, worst_drift)
}

#[test]
fn every_convention_is_mapped_sized_and_walks_with_planted_feet() {
    for (label, sample) in all_samples() {
        for (kind, rig) in [
            ("glb", Rig::from_glb(&sample.to_glb()).unwrap()),
            ("gltf", Rig::from_gltf(&sample.to_gltf()).unwrap()),
            ("bvh", Rig::from_bvh(&sample.to_bvh()).unwrap()),
        ] {
            let label = format!("{label} ({kind})");
            if kind == "bvh" && sample.naming == Naming::Vrm {
                // A BVH has no VRM list, and VRoid's names are no convention's: a bone map
                // is needed.
                assert!(matches!(
                    BoneMap::detect(&rig),
                    Err(RigError::MissingBones { .. })
                ));
                continue;
            }
            let map = BoneMap::detect(&rig).unwrap_or_else(|e| panic!("{label}: {e}"));
            assert_eq!(
                map.convention,
                Some(expected_convention(sample.naming)),
                "{label}"
            );
            let target = Retargeter::new(rig, &map).unwrap_or_else(|e| panic!("{label}: {e}"));
            let m = target.measure();
            // Sized from the rig: the leg rest length the sample was made for (stylised: its
            // own thighs and shins, from the maker's rest transforms).
            let expected_leg = if sample.stylised {
                stylised_leg_m(&sample)
            } else {
                sample.leg_length_m
            };
            assert!(
                (m.leg_rest_length_m() - expected_leg).abs() < 1.0e-6,
                "{label}: leg {} for {}",
                m.leg_rest_length_m(),
                expected_leg
            );
            let expected_unit = if sample.centimetres && !(kind != "bvh" && sample.scaled_armature)
            {
                0.01
            } else {
                1.0
            };
            assert_eq!(m.metres_per_unit, expected_unit, "{label}");
            assert!(
                (m.hip_half_width_m() - 0.1 * sample.leg_length_m).abs() < 1.0e-6,
                "{label}"
            );
            assert!(
                (m.ankle_height_m() - 0.07 * sample.leg_length_m).abs() < 1.0e-6,
                "{label}"
            );
            let frames = walk(&target, 1.2 * sample.leg_length_m, false);
            let (sole, drift) = check_walk(&label, &target, &frames);
            eprintln!("{label}: worst sole {sole:.2e} m, toe drift {drift:.2e} m");
        }
    }
}

#[test]
fn feet_stay_planted_through_a_turn_and_at_a_run() {
    let sample = SampleRig {
        arms: ArmRest::APose,
        ..SampleRig::default()
    };
    let target = retargeter_of(Rig::from_glb(&sample.to_glb()).unwrap());
    for (speed, turn) in [(0.6, true), (2.5, false)] {
        let frames = walk(&target, speed, turn);
        check_walk(&format!("speed {speed}, turn {turn}"), &target, &frames);
    }
    // A scenario that sets a shorter leg than the rig's: the rig's longer legs bend more and
    // the soles still land on the contacts.
    let frames = walk_with_leg(
        &target,
        1.0,
        false,
        0.9 * target.measure().leg_rest_length_m(),
    );
    check_walk("a leg 0.9 of the rig's", &target, &frames);
}

#[test]
fn footworks_own_skeleton_as_a_rig_moves_as_footworks_pose() {
    let sample = SampleRig {
        naming: Naming::Footwork,
        axes: BoneAxes::Scene,
        arms: ArmRest::Down,
        ..SampleRig::default()
    };
    for rig in [
        Rig::from_bvh(&sample.to_bvh()).unwrap(),
        Rig::from_glb(&sample.to_glb()).unwrap(),
    ] {
        let target = retargeter_of(rig);
        let frames = walk(&target, 1.0, true);
        let proxy = target.proxy_skeleton();
        let default = footwork_anim::Skeleton::humanoid(1.0).unwrap();
        for (a, b) in proxy.rest_offsets_m().iter().zip(default.rest_offsets_m()) {
            assert!((*a - *b).length() < 1.0e-12, "proxy {a} vs footwork {b}");
        }
        let mut worst = 0.0f64;
        for (_, pose, rig) in &frames {
            for (j, name) in proxy.names().iter().enumerate() {
                let b = target.rig().index_of(name).unwrap();
                worst =
                    worst.max((rig.world[b].translation - pose.world[j].translation_m).length());
                let (p, q) = (rig.world[b].rotation, pose.world[j].rotation);
                worst = worst.max((p - q).length().min((p + q).length()));
            }
        }
        // The legs are solved again on the rig's joints (the IK job's own rounding of nearly
        // straight legs, about 1e-8): a micrometre, a microradian.
        assert!(
            worst < 1.0e-6,
            "the rig departs from footwork's pose by {worst}"
        );
    }
}

#[test]
fn a_rig_missing_a_foot_is_refused_with_what_to_map() {
    for naming in [Naming::Mixamo, Naming::Rigify, Naming::Unreal, Naming::Cmu] {
        let sample = SampleRig {
            naming,
            without_left_foot: true,
            ..SampleRig::default()
        };
        let rig = Rig::from_glb(&sample.to_glb()).unwrap();
        let err = BoneMap::detect(&rig).unwrap_err();
        let RigError::MissingBones { missing, .. } = &err else {
            panic!("{err}")
        };
        assert_eq!(missing, &vec!["LeftFoot"], "{naming:?}");
        let text = err.to_string();
        assert!(
            text.contains("LeftFoot") && text.contains("--bone-map"),
            "{text}"
        );
    }
}

#[test]
fn a_bone_map_file_maps_any_names() {
    // The Unreal sample with its bones renamed: no convention finds them.
    let sample = SampleRig {
        naming: Naming::Unreal,
        ..SampleRig::default()
    };
    let glb = sample.to_glb();
    let rig = Rig::from_glb(&renamed_glb(
        &glb,
        &[("thigh_l", "LegTopL"), ("foot_l", "AnkleL")],
    ))
    .unwrap();
    let err = BoneMap::detect(&rig).unwrap_err();
    assert!(err.to_string().contains("LeftUpLeg, LeftFoot"), "{err}");
    let map = BoneMap::from_toml_str(
        &rig,
        "[bones]\nLeftUpLeg = \"LegTopL\"\nLeftFoot = \"AnkleL\"\n",
    )
    .unwrap();
    assert_eq!(map.bone("LeftFoot"), rig.index_of("AnkleL"));
    let target = Retargeter::new(rig.clone(), &map).unwrap();
    let frames = walk(&target, 1.0, false);
    check_walk("bone map", &target, &frames);
    // Bad bone maps name the problem.
    for (bad, says) in [
        (
            "[bones]\nLeftFooot = \"AnkleL\"\n",
            "unknown footwork joint \"LeftFooot\"",
        ),
        ("[bones]\nLeftFoot = \"nope\"\n", "no bone of that name"),
        ("[bones]\nLeftFoot = 3\n", "bone map"),
        (
            "[bones]\nLeftUpLeg = \"LegTopL\"\nLeftFoot = \"LegTopL\"\n",
            "mapped to both",
        ),
    ] {
        let e = BoneMap::from_toml_str(&rig, bad).unwrap_err().to_string();
        assert!(e.contains(says), "{bad:?}: {e}");
    }
}

/// A GLB with bone names replaced (the JSON chunk rewritten, the binary chunk kept).
fn renamed_glb(glb: &[u8], renames: &[(&str, &str)]) -> Vec<u8> {
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let mut json = String::from_utf8(glb[20..20 + json_len].to_vec()).unwrap();
    for (from, to) in renames {
        json = json.replace(&format!("\"{from}\""), &format!("\"{to}\""));
    }
    let mut j = json.into_bytes();
    j.resize(j.len().next_multiple_of(4), b' ');
    let bin = &glb[20 + json_len..];
    let total = 12 + 8 + j.len() + bin.len();
    let mut out = Vec::new();
    out.extend_from_slice(&glb[0..8]);
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(&glb[16..20]);
    out.extend_from_slice(&j);
    out.extend_from_slice(bin);
    out
}

/// A clip of the rig walking.
fn clip(target: &Retargeter, name: &str) -> RigClip {
    let frames = walk(target, 1.0, false);
    RigClip {
        name: name.into(),
        frame_time_s: 0.01,
        frames: frames.into_iter().step_by(3).map(|f| f.2).collect(),
    }
}

#[test]
fn the_written_gltf_keeps_the_users_file_and_adds_one_animation_per_clip() {
    for (label, sample) in all_samples() {
        for gltf in [false, true] {
            let input = if gltf {
                sample.to_gltf()
            } else {
                sample.to_glb()
            };
            let rig = if gltf {
                Rig::from_gltf(&input)
            } else {
                Rig::from_glb(&input)
            }
            .unwrap();
            let target = retargeter_of(rig.clone());
            let clips = [clip(&target, "walker one"), clip(&target, "walker two")];
            let out =
                write_rig_gltf(&rig, &clips, &target.driven_bones(), target.hips_bone()).unwrap();
            let again =
                write_rig_gltf(&rig, &clips, &target.driven_bones(), target.hips_bone()).unwrap();
            assert_eq!(out, again, "{label}: same bytes for the same inputs");
            let back = if gltf {
                Rig::from_gltf(&out)
            } else {
                Rig::from_glb(&out)
            }
            .unwrap();
            assert_eq!(
                back.bones(),
                rig.bones(),
                "{label}: the rig reads back unchanged"
            );
            let (before, after) = (json_of(&input, gltf), json_of(&out, gltf));
            for key in [
                "nodes",
                "meshes",
                "materials",
                "textures",
                "images",
                "skins",
                "samplers",
                "scenes",
                "extensions",
            ] {
                assert_eq!(before.get(key), after.get(key), "{label}: `{key}` changed");
            }
            let animations = after["animations"].as_array().unwrap();
            assert_eq!(animations.len(), 2, "{label}");
            assert_eq!(animations[1]["name"], "walker two");
            // Every accessor of the input is still there, the same.
            let (a0, a1) = (
                before["accessors"].as_array().unwrap(),
                after["accessors"].as_array().unwrap(),
            );
            assert_eq!(&a1[..a0.len()], &a0[..], "{label}");
            if !gltf {
                // The binary chunk of the input is a prefix of the output's.
                let bin_in = bin_of(&input);
                assert_eq!(&bin_of(&out)[..bin_in.len()], bin_in, "{label}");
                // Played back from the file's own nodes and animation data, every bone is
                // where the clip has it (to f32 precision).
                for (a, clip) in clips.iter().enumerate() {
                    for k in [0, clip.frames.len() / 2, clip.frames.len() - 1] {
                        let world = play_back(&after, bin_of(&out), a, k);
                        for (b, bone) in rig.bones().iter().enumerate() {
                            let node = bone.node.unwrap();
                            let got = world[node].w_axis.truncate();
                            let want = clip.frames[k].world[b].translation;
                            assert!(
                                (got - want).length() < 1.0e-5 * (1.0 + want.length()),
                                "{label}: clip {a} frame {k} bone {}: file {got}, clip {want}",
                                bone.name
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn the_rig_bvh_replays_the_clip() {
    for (label, sample) in all_samples() {
        let rig = Rig::from_glb(&sample.to_glb()).unwrap();
        let target = retargeter_of(rig.clone());
        let c = clip(&target, "walk");
        let text = rig_bvh(&rig, &c, target.hips_bone()).unwrap();
        assert_eq!(text, rig_bvh(&rig, &c, target.hips_bone()).unwrap());
        // Read back as a rig: the same skeleton's rest positions (in the file's units).
        let back = Rig::from_bvh(&text).unwrap_or_else(|e| panic!("{label}: {e}"));
        let rest = rig.rest_world();
        let rest_back = back.rest_world();
        // Every bone under the hips, at its rest place.
        let hips = target.hips_bone();
        let under = |mut i: usize| loop {
            if i == hips {
                break true;
            }
            match rig.bones()[i].parent {
                Some(p) => i = p,
                None => break false,
            }
        };
        let count = (0..rig.bone_count()).filter(|&i| under(i)).count();
        assert_eq!(back.bone_count(), count, "{label}");
        let root = rest[hips].translation;
        for (i, b) in rig.bones().iter().enumerate().filter(|(i, _)| under(*i)) {
            let k = back.index_of(&b.name).unwrap();
            let (a, z) = (
                rest[i].translation - root,
                rest_back[k].translation - rest_back[0].translation,
            );
            assert!(
                (a - z).length() < 1.0e-5 * (1.0 + a.length()),
                "{label}: {} at {a} read back at {z}",
                b.name
            );
        }
        let frames_line = text.lines().find(|l| l.starts_with("Frames:")).unwrap();
        assert_eq!(frames_line, format!("Frames: {}", c.frames.len()));
        // Played by an independent reader (tests/support/bvh_reader.rs), every joint is where
        // the clip has it (the file's 6 decimals: 1e-5 of the rig's unit and size).
        let bvh = support::bvh_reader::parse_bvh(&text).unwrap();
        for k in [0, c.frames.len() / 2, c.frames.len() - 1] {
            let fk = support::bvh_reader::forward_kinematics(&bvh, &bvh.frames[k]);
            for (j, joint) in bvh.joints.iter().enumerate() {
                let b = rig.index_of(&joint.name).unwrap();
                let want = c.frames[k].world[b].translation;
                let got = DVec3::from_array(fk[j].0);
                assert!(
                    (got - want).length() < 1.0e-4 * (1.0 + want.length()),
                    "{label}: frame {k} {}: BVH {got}, clip {want}",
                    joint.name
                );
            }
        }
    }
}

fn json_of(bytes: &[u8], gltf: bool) -> serde_json::Value {
    if gltf {
        return serde_json::from_slice(bytes).unwrap();
    }
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

fn bin_of(bytes: &[u8]) -> &[u8] {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let at = 20 + len;
    let bin_len = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    &bytes[at + 8..at + 8 + bin_len]
}

/// Accessor `i`'s floats.
fn floats(doc: &serde_json::Value, bin: &[u8], i: usize) -> Vec<f32> {
    let a = &doc["accessors"][i];
    let v = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let start = v["byteOffset"].as_u64().unwrap_or(0) as usize
        + a["byteOffset"].as_u64().unwrap_or(0) as usize;
    let width = match a["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC3" => 3,
        "VEC4" => 4,
        t => panic!("{t}"),
    };
    let n = a["count"].as_u64().unwrap() as usize * width;
    (0..n)
        .map(|k| f32::from_le_bytes(bin[start + 4 * k..start + 4 * k + 4].try_into().unwrap()))
        .collect()
}

/// Every node's world matrix at frame `k` of animation `a`, from the document alone.
fn play_back(
    doc: &serde_json::Value,
    bin: &[u8],
    a: usize,
    k: usize,
) -> Vec<footwork_core::glam::DMat4> {
    use footwork_core::glam::{DMat4, DQuat};
    let nodes = doc["nodes"].as_array().unwrap();
    let num = |v: &serde_json::Value, d: &[f64]| -> Vec<f64> {
        v.as_array().map_or(d.to_vec(), |x| {
            x.iter().map(|c| c.as_f64().unwrap()).collect()
        })
    };
    let mut trs: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = nodes
        .iter()
        .map(|n| {
            (
                num(&n["translation"], &[0.0; 3]),
                num(&n["rotation"], &[0.0, 0.0, 0.0, 1.0]),
                num(&n["scale"], &[1.0; 3]),
            )
        })
        .collect();
    let anim = &doc["animations"][a];
    for ch in anim["channels"].as_array().unwrap() {
        let sampler = &anim["samplers"][ch["sampler"].as_u64().unwrap() as usize];
        let out = floats(doc, bin, sampler["output"].as_u64().unwrap() as usize);
        let node = ch["target"]["node"].as_u64().unwrap() as usize;
        match ch["target"]["path"].as_str().unwrap() {
            "rotation" => {
                trs[node].1 = out[4 * k..4 * k + 4]
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect()
            }
            "translation" => {
                trs[node].0 = out[3 * k..3 * k + 3]
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect()
            }
            p => panic!("{p}"),
        }
    }
    let local: Vec<DMat4> = trs
        .iter()
        .map(|(t, r, s)| {
            DMat4::from_scale_rotation_translation(
                footwork_core::glam::DVec3::new(s[0], s[1], s[2]),
                DQuat::from_xyzw(r[0], r[1], r[2], r[3]).normalize(),
                footwork_core::glam::DVec3::new(t[0], t[1], t[2]),
            )
        })
        .collect();
    let mut parent = vec![None; nodes.len()];
    for (i, n) in nodes.iter().enumerate() {
        for c in n["children"].as_array().into_iter().flatten() {
            parent[c.as_u64().unwrap() as usize] = Some(i);
        }
    }
    (0..nodes.len())
        .map(|mut i| {
            let mut m = local[i];
            while let Some(p) = parent[i] {
                m = local[p] * m;
                i = p;
            }
            m
        })
        .collect()
}

#[test]
fn a_gltf_with_its_buffer_in_a_file_beside_it_reads_and_writes_standalone() {
    use base64::Engine as _;
    let sample = SampleRig {
        naming: Naming::Rigify,
        ..SampleRig::default()
    };
    let embedded = sample.to_gltf();
    let mut doc: serde_json::Value = serde_json::from_slice(&embedded).unwrap();
    let uri = doc["buffers"][0]["uri"].as_str().unwrap().to_string();
    let bin = base64::engine::general_purpose::STANDARD
        .decode(uri.split_once(',').unwrap().1)
        .unwrap();
    doc["buffers"][0]["uri"] = serde_json::json!("hero%20body.bin");
    let split = doc.to_string().into_bytes();
    // Without the file: refused, naming it.
    let e = Rig::from_gltf(&split).unwrap_err().to_string();
    assert!(e.contains("hero%20body.bin"), "{e}");
    let mut asked = Vec::new();
    let mut resolve = |name: &str| {
        asked.push(name.to_string());
        (name == "hero body.bin").then(|| bin.clone())
    };
    let rig = Rig::from_gltf_with_files(&split, &mut resolve).unwrap();
    assert_eq!(asked, ["hero body.bin"]);
    // The same document with the buffer embedded again reads the same.
    let mut rejoined = doc.clone();
    rejoined["buffers"][0]["uri"] = serde_json::json!(uri);
    let rejoined = rejoined.to_string().into_bytes();
    assert_eq!(rig.bones(), Rig::from_gltf(&rejoined).unwrap().bones());
    // A buffer file shorter than its byteLength is refused.
    let mut short = |_: &str| Some(bin[..10].to_vec());
    let e = Rig::from_gltf_with_files(&split, &mut short)
        .unwrap_err()
        .to_string();
    assert!(e.contains("byteLength"), "{e}");
    // Written back, the buffer is embedded: the output reads without any file.
    let target = retargeter_of(rig.clone());
    let c = clip(&target, "walk");
    let out = write_rig_gltf(&rig, &[c], &target.driven_bones(), target.hips_bone()).unwrap();
    let back: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(back["buffers"][0]["uri"], doc_uri(&embedded));
    assert!(Rig::from_gltf(&out).is_ok());
}

fn doc_uri(gltf: &[u8]) -> serde_json::Value {
    let doc: serde_json::Value = serde_json::from_slice(gltf).unwrap();
    doc["buffers"][0]["uri"].clone()
}

#[test]
fn a_pose_of_another_skeleton_is_refused() {
    let target = retargeter_of(Rig::from_glb(&SampleRig::default().to_glb()).unwrap());
    let mut raw = footwork_anim::RawSkeleton::humanoid(1.0);
    raw.root.children[0].children.push(footwork_anim::RawJoint {
        name: "Tail".into(),
        offset_m: [0.0, 0.0, -0.2],
        display_radius_m: 0.0,
        end_site_m: None,
        children: Vec::new(),
    });
    let skeleton = footwork_anim::Skeleton::build(&raw).unwrap();
    let mut world = World::new(WorldParams::default()).unwrap();
    let id = world
        .add_character(Default::default(), CharacterInit::default())
        .unwrap();
    let pose =
        pose_from_frame(&skeleton, &world.frame(id).unwrap(), &PoseStyle::default()).unwrap();
    let e = target.pose(&pose).unwrap_err();
    assert_eq!(
        e,
        RigError::WrongPose {
            joints: 22,
            expected: 21
        }
    );
}

/// The leg rest length a stylised sample implies: the mean over both legs of thigh + shin +
/// ankle height (0.07 of the leg, which stylising keeps): footwork's skeleton reaches hip to
/// sole as far as the core's leg. From the maker's rest transforms (not the reader's).
fn stylised_leg_m(sample: &SampleRig) -> f64 {
    let rest = sample.rest_scene();
    let unit = if sample.centimetres { 0.01 } else { 1.0 };
    let at = |n: &str| {
        rest.iter()
            .find(|(name, _)| name == n)
            .map(|(_, m)| m.w_axis.truncate() * unit)
            .unwrap()
    };
    let names = |side: &str| -> [String; 3] {
        match sample.naming {
            Naming::Unreal => {
                ["thigh", "calf", "foot"].map(|b| format!("{b}_{}", &side[..1].to_lowercase()))
            }
            Naming::Mixamo => ["UpLeg", "Leg", "Foot"].map(|b| format!("mixamorig:{side}{b}")),
            n => panic!("no stylised {n:?} in the tests"),
        }
    };
    let leg = |side: &str| {
        let [h, k, a] = names(side).map(|n| at(&n));
        (k - h).length() + (a - k).length() + 0.07 * sample.leg_length_m
    };
    0.5 * (leg("Left") + leg("Right"))
}

#[test]
fn an_engines_own_skeleton_given_as_parts_gets_its_local_rotations() {
    // footwork's skeleton, given as an engine would: names, parents, rest transforms.
    let skeleton = footwork_anim::Skeleton::humanoid(1.0).unwrap();
    let rest = skeleton.rest_positions_model_m();
    let lift = DVec3::new(0.0, skeleton.rest_root_height_m(), 0.0);
    let parts = (0..skeleton.joint_count())
        .map(|j| {
            let parent = skeleton.parents()[j];
            let translation = match parent {
                Some(_) => skeleton.rest_offsets_m()[j],
                None => rest[j] + lift,
            };
            let rest_local = footwork_anim::rig::Similarity {
                translation,
                ..Default::default()
            };
            (skeleton.names()[j].clone(), parent, rest_local)
        })
        .collect();
    let rig = Rig::from_parts(parts).unwrap();
    let target = retargeter_of(rig.clone());
    for (_, pose, rig_pose) in walk(&target, 1.0, true).iter().step_by(7) {
        let local = rig_pose.local_rotations(&rig);
        for (j, q) in local.iter().enumerate() {
            let p = pose.local_rotations[j];
            let d = (*q - p).length().min((*q + p).length());
            assert!(d < 1.0e-6, "{}: {q} vs footwork's {p}", rig.bones()[j].name);
        }
        let t = rig_pose.hips_translation(&rig, target.hips_bone());
        assert!((t - pose.root_translation_world_m).length() < 1.0e-9);
    }
    // Parts out of order, or with bad numbers, are refused.
    let bad = vec![
        ("A".to_string(), Some(1), Default::default()),
        ("B".to_string(), None, Default::default()),
    ];
    assert!(matches!(Rig::from_parts(bad), Err(RigError::Hierarchy(_))));
    let nan = footwork_anim::rig::Similarity {
        scale: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        Rig::from_parts(vec![("A".into(), None, nan)]),
        Err(RigError::BadTransform { .. })
    ));
}

#[test]
fn clips_of_another_rig_are_refused_by_the_writers() {
    let mixamo = Rig::from_glb(&SampleRig::default().to_glb()).unwrap();
    let unreal = Rig::from_glb(
        &SampleRig {
            naming: Naming::Unreal,
            ..SampleRig::default()
        }
        .to_glb(),
    )
    .unwrap();
    let target = retargeter_of(mixamo.clone());
    let c = clip(&target, "walk");
    let e = write_rig_gltf(
        &unreal,
        std::slice::from_ref(&c),
        &target.driven_bones(),
        target.hips_bone(),
    )
    .unwrap_err();
    assert!(matches!(e, RigError::WrongPose { .. }), "{e}");
    assert!(matches!(
        rig_bvh(&unreal, &c, 0),
        Err(RigError::WrongPose { .. })
    ));
    let e = write_rig_gltf(&mixamo, &[c], &[9999], target.hips_bone()).unwrap_err();
    assert!(e.to_string().contains("bone index 9999"), "{e}");
    // A bone map of a larger rig.
    let unreal_map = BoneMap::detect(&unreal).unwrap();
    let footwork_rig = Rig::from_bvh(
        &SampleRig {
            naming: Naming::Footwork,
            axes: BoneAxes::Scene,
            arms: ArmRest::Down,
            ..SampleRig::default()
        }
        .to_bvh(),
    )
    .unwrap();
    assert!(matches!(
        Retargeter::new(footwork_rig, &unreal_map),
        Err(RigError::BoneMap(_))
    ));
    let bvh_rig = Rig::from_bvh(&SampleRig::default().to_bvh()).unwrap();
    let e = write_rig_gltf(&bvh_rig, &[], &[], 0).unwrap_err();
    assert!(e.to_string().contains("no glTF document"), "{e}");
}

#[test]
fn the_sample_skin_bends_at_the_joints() {
    let glb = SampleRig {
        naming: Naming::Footwork,
        axes: BoneAxes::Scene,
        arms: ArmRest::Down,
        ..SampleRig::default()
    }
    .to_glb();
    let doc = json_of(&glb, false);
    let attributes = &doc["meshes"][0]["primitives"][0]["attributes"];
    let w = floats(
        &doc,
        bin_of(&glb),
        attributes["WEIGHTS_0"].as_u64().unwrap() as usize,
    );
    let (mut blended, mut rigid) = (0, 0);
    for v in w.chunks(4) {
        let sum: f32 = v.iter().sum();
        assert!((sum - 1.0).abs() < 1.0e-6, "weights {v:?}");
        if v.iter().filter(|&&x| x > 0.0).count() == 2 {
            blended += 1
        } else {
            rigid += 1
        }
    }
    // Two of each bone tube's three rings are shared with a neighbour, except at the ends.
    assert!(blended > rigid, "{blended} blended, {rigid} rigid vertices");
}

/// A GLB with its JSON changed by `edit` (the binary chunk kept).
fn edited_glb(glb: &[u8], edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let mut doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    edit(&mut doc);
    let mut j = serde_json::to_vec(&doc).unwrap();
    j.resize(j.len().next_multiple_of(4), b' ');
    let bin = &glb[20 + json_len..];
    let total = 12 + 8 + j.len() + bin.len();
    let mut out = Vec::new();
    out.extend_from_slice(&glb[0..8]);
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(&glb[16..20]);
    out.extend_from_slice(&j);
    out.extend_from_slice(bin);
    out
}

/// Moves the nodes of a sample off its bind pose: the left arm turned 40 degrees, the hips
/// lifted by a tenth of the rig's height, a shin turned 15 degrees.
fn posed_off_bind(glb: &[u8], unit: f64) -> Vec<u8> {
    edited_glb(glb, |doc| {
        for node in doc["nodes"].as_array_mut().unwrap() {
            let name = node["name"].as_str().unwrap_or("").to_string();
            let turn = |deg: f64| {
                let q = DQuat::from_rotation_z(deg.to_radians());
                serde_json::json!([q.x, q.y, q.z, q.w])
            };
            if name.ends_with("LeftArm") || name == "upperarm_l" {
                node["rotation"] = turn(40.0);
            } else if name.ends_with("RightLeg") || name == "calf_r" {
                node["rotation"] = turn(15.0);
            } else if name.ends_with("Hips") || name == "pelvis" {
                let t = node["translation"].as_array().unwrap();
                let y = t[1].as_f64().unwrap() + 0.16 * unit;
                node["translation"] = serde_json::json!([t[0], y, t[2]]);
            }
        }
    })
}

#[test]
fn the_rest_is_the_skins_bind_pose_where_the_nodes_are_saved_in_another() {
    for (label, sample, unit) in [
        ("mixamo", SampleRig::default(), 1.0),
        (
            "unreal +X cm",
            SampleRig {
                naming: Naming::Unreal,
                axes: BoneAxes::AlongX,
                centimetres: true,
                ..SampleRig::default()
            },
            100.0,
        ),
    ] {
        let glb = sample.to_glb();
        let bind = Rig::from_glb(&glb).unwrap();
        let posed_glb = posed_off_bind(&glb, unit);
        let posed = Rig::from_glb(&posed_glb).unwrap();
        // f32 inverse bind matrices: a micrometre per metre of rig, a tenth of a milliradian.
        for (a, b) in bind.rest_world().iter().zip(posed.rest_world()) {
            let dt = (a.translation - b.translation).length();
            assert!(dt < 1.0e-5 * unit, "{label}: rest moved {dt}");
            let angle = a.rotation.angle_between(b.rotation);
            assert!(angle < 1.0e-4, "{label}: rest turned {angle} rad");
        }
        // The retargeting measures and poses it as the bind pose.
        let (ta, tb) = (retargeter_of(bind), retargeter_of(posed.clone()));
        let (la, lb) = (
            ta.measure().leg_rest_length_m(),
            tb.measure().leg_rest_length_m(),
        );
        assert!((la - lb).abs() < 1.0e-5, "{label}: leg {la} vs {lb}");
        // The written file keeps the user's nodes as they were saved.
        let frames = walk(&tb, 0.2, false);
        let clip = RigClip {
            name: "walk".into(),
            frame_time_s: 0.1,
            frames: frames.into_iter().map(|(_, _, r)| r).collect(),
        };
        let out = write_rig_gltf(&posed, &[clip], &tb.driven_bones(), tb.hips_bone()).unwrap();
        assert_eq!(
            json_of(&out, false)["nodes"],
            json_of(&posed_glb, false)["nodes"],
            "{label}"
        );
        // Without the inverse bind matrices the nodes are the rest: the test tells them apart.
        let no_ibm = edited_glb(&posed_glb, |doc| {
            doc["skins"][0]
                .as_object_mut()
                .unwrap()
                .remove("inverseBindMatrices");
        });
        let nodes = Rig::from_glb(&no_ibm).unwrap();
        let moved = nodes
            .rest_world()
            .iter()
            .zip(posed.rest_world())
            .map(|(a, b)| (a.translation - b.translation).length())
            .fold(0.0f64, f64::max);
        assert!(
            moved > 0.1 * unit,
            "{label}: the nodes' pose is another ({moved})"
        );
    }
}

/// The height of each ankle above the lowest vertex of the glb's skin weighted most to the
/// foot's bones (the foot and what hangs from it), or above the ball joint where that is
/// lower, m: read from the file alone (positions f32, joints u16, weights f32, as the
/// samples write them), for a sample standing upright.
fn mesh_ankle_heights_m(glb: &[u8], rig: &Rig, map: &BoneMap, unit: f64) -> [f64; 2] {
    let doc = json_of(glb, false);
    let bin = bin_of(glb);
    let attributes = &doc["meshes"][0]["primitives"][0]["attributes"];
    let at = |k: &str| attributes[k].as_u64().unwrap() as usize;
    let positions = floats(&doc, bin, at("POSITION"));
    let weights = floats(&doc, bin, at("WEIGHTS_0"));
    let joints_view = &doc["bufferViews"][doc["accessors"][at("JOINTS_0")]["bufferView"]
        .as_u64()
        .unwrap() as usize];
    let start = joints_view["byteOffset"].as_u64().unwrap() as usize;
    let joint =
        |k: usize| u16::from_le_bytes(bin[start + 2 * k..start + 2 * k + 2].try_into().unwrap());
    let skin_joints = doc["skins"][0]["joints"].as_array().unwrap();
    let bone_of_joint = |j: u16| {
        let node = skin_joints[j as usize].as_u64().unwrap() as usize;
        rig.index_of(doc["nodes"][node]["name"].as_str().unwrap())
            .unwrap()
    };
    let world = rig.rest_world();
    ["Left", "Right"].map(|side| {
        let foot = map.bone(&format!("{side}Foot")).unwrap();
        let ball = map.bone(&format!("{side}ToeBase")).unwrap();
        let under_foot = |mut b: usize| loop {
            if b == foot {
                return true;
            }
            match rig.bones()[b].parent {
                Some(p) => b = p,
                None => return false,
            }
        };
        let mut lowest = world[ball].translation.y;
        for v in 0..positions.len() / 3 {
            let heaviest = (0..4)
                .reduce(|a, b| {
                    if weights[4 * v + b] > weights[4 * v + a] {
                        b
                    } else {
                        a
                    }
                })
                .unwrap();
            if under_foot(bone_of_joint(joint(4 * v + heaviest))) {
                lowest = lowest.min(f64::from(positions[3 * v + 1]));
            }
        }
        (world[foot].translation.y - lowest) * unit
    })
}

/// A rig whose mesh reaches below the balls of its feet (a shoe's sole) stands on the mesh:
/// its ankle height, and with it the leg rest length, is measured to the lowest vertex
/// weighted to the foot's bones, and the walk puts that sole on the contacts. A BVH of the
/// same skeleton has no mesh and is measured at the ball joint.
#[test]
fn the_sole_is_the_meshs_lowest_point_under_the_foot() {
    for base in [
        SampleRig::default(),
        SampleRig {
            naming: Naming::Unreal,
            axes: BoneAxes::AlongX,
            centimetres: true,
            ..SampleRig::default()
        },
        SampleRig {
            centimetres: true,
            scaled_armature: true,
            leg_length_m: 0.8,
            ..SampleRig::default()
        },
    ] {
        let sample = SampleRig {
            sole_below_joints_m: 0.01,
            ..base
        };
        let leg = sample.leg_length_m;
        let joints_ankle_m = 0.07 * leg;
        for (kind, glb, shod) in [
            ("glb", Some(sample.to_glb()), true),
            ("gltf", None, true),
            ("bvh", None, false),
            // The same rig without the sole: the mesh stands on the ball joints.
            ("glb, no sole", Some(base.to_glb()), false),
        ] {
            let label = format!("{:?} {kind}", sample.naming);
            let rig = match kind {
                "gltf" => Rig::from_gltf(&sample.to_gltf()).unwrap(),
                "bvh" => Rig::from_bvh(&sample.to_bvh()).unwrap(),
                _ => Rig::from_glb(glb.as_deref().unwrap()).unwrap(),
            };
            assert_eq!(rig.skin_points().is_empty(), kind == "bvh", "{label}");
            let map = BoneMap::detect(&rig).unwrap();
            let target = Retargeter::new(rig.clone(), &map).unwrap();
            let m = target.measure();
            let expected = match &glb {
                Some(glb) => mesh_ankle_heights_m(glb, &rig, &map, m.metres_per_unit),
                None if shod => {
                    let glb = sample.to_glb();
                    let rig = Rig::from_glb(&glb).unwrap();
                    mesh_ankle_heights_m(
                        &glb,
                        &rig,
                        &BoneMap::detect(&rig).unwrap(),
                        m.metres_per_unit,
                    )
                }
                None => [joints_ankle_m; 2],
            };
            for s in 0..2 {
                // The shod mesh reaches at least 5 mm below the joint (its tubes are lifted
                // to 1 cm below; an 8-sided ring's lowest vertex sits a little higher).
                if shod {
                    assert!(
                        expected[s] > joints_ankle_m + 0.005,
                        "{label}: {expected:?}"
                    );
                } else {
                    assert!((expected[s] - joints_ankle_m).abs() < 1.0e-6, "{label}");
                }
                // f32 vertex positions (in centimetres for some): within 1 um.
                assert!(
                    (m.ankle_height_m[s] - expected[s]).abs() < 1.0e-6,
                    "{label}: ankle height {} for {}",
                    m.ankle_height_m[s],
                    expected[s]
                );
            }
            let hip_height = |s: usize| m.thigh_length_m[s] + m.shin_length_m[s] + expected[s];
            assert!(
                (m.leg_rest_length_m() - 0.5 * (hip_height(0) + hip_height(1))).abs() < 1.0e-6,
                "{label}: leg {}",
                m.leg_rest_length_m()
            );
            let frames = walk(&target, 1.2 * leg, false);
            let (sole, drift) = check_walk(&label, &target, &frames);
            assert!(
                sole < FOOT_TOLERANCE_M && drift < FOOT_TOLERANCE_M,
                "{label}"
            );
        }
    }
}

/// A skinned mesh the reader does not take (quantized positions, as KHR_mesh_quantization
/// stores them) leaves the rig readable, measured at its joints.
#[test]
fn a_mesh_of_another_layout_leaves_the_rig_measured_at_its_joints() {
    let sample = SampleRig {
        sole_below_joints_m: 0.01,
        ..SampleRig::default()
    };
    let glb = edited_glb(&sample.to_glb(), |doc| {
        doc["accessors"][0]["componentType"] = serde_json::json!(5122);
    });
    let rig = Rig::from_glb(&glb).unwrap();
    assert!(rig.skin_points().is_empty());
    let target = retargeter_of(rig);
    assert!((target.measure().ankle_height_m() - 0.07 * sample.leg_length_m).abs() < 1.0e-9);
}
