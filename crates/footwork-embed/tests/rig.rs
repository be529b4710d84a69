//! A rig bound to a simulation's character: footwork's own skeleton given as an engine's
//! parts moves exactly as footwork's pose; a Mixamo-named character's soles are on the
//! simulated contacts; bad rigs and unbound characters are errors, never panics.

use footwork_anim::rig::sample::SampleRig;
use footwork_anim::{PoseHistory, Skeleton};
use footwork_embed::glam::{DQuat, DVec2, DVec3};
use footwork_embed::{
    retargeter_from_bytes, retargeter_from_parts, CharacterInit, CharacterParams, EmbedError,
    FootContact, RigError, RigFormat, RigJoint, Simulation, WorldParams,
};

/// Allowed distance of a sole from its simulated contact, m (the 1 cm).
const FOOT_TOLERANCE_M: f64 = 0.01;

/// Allowed difference of a rotation (quaternion components, either sign) from footwork's
/// own: rounding of the rig's forward kinematics.
const ROTATION_TOLERANCE: f64 = 1.0e-6;

/// Steps of each walk (4 s at 100 Hz: the start and several strides).
const WALK_STEPS: u64 = 400;

/// footwork's humanoid skeleton of leg `leg_m` as an engine holds it: names, parents and
/// rest transforms relative to the parent (the root lifted to standing height).
fn footwork_skeleton_as_parts(leg_m: f64) -> Vec<RigJoint> {
    let skeleton = Skeleton::humanoid(leg_m).unwrap();
    let rest = skeleton.rest_positions_model_m();
    let lift = DVec3::new(0.0, skeleton.rest_root_height_m(), 0.0);
    (0..skeleton.joint_count())
        .map(|j| {
            let parent = skeleton.parents()[j];
            RigJoint {
                name: skeleton.names()[j].clone(),
                parent,
                translation: match parent {
                    Some(_) => skeleton.rest_offsets_m()[j],
                    None => rest[j] + lift,
                },
                rotation: DQuat::IDENTITY,
                scale: 1.0,
            }
        })
        .collect()
}

fn walking_sim(params: CharacterParams) -> (Simulation, usize) {
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    let id = sim.add_character(params, CharacterInit::default()).unwrap();
    sim.walk_velocity(id, DVec2::new(0.0, 1.2)).unwrap();
    (sim, id)
}

#[test]
fn footworks_own_skeleton_as_a_rig_reproduces_footworks_pose() {
    let params = CharacterParams::default();
    let joints = footwork_skeleton_as_parts(params.leg_rest_length_m);
    let target = retargeter_from_parts(&joints, None).unwrap();
    let (mut sim, id) = walking_sim(params);
    sim.bind_rig(id, target).unwrap();
    let mut compared = 0;
    for step in 0..WALK_STEPS {
        if step == WALK_STEPS / 2 {
            sim.walk_velocity(id, DVec2::new(1.0, 0.0)).unwrap();
        }
        sim.step(1).unwrap();
        if step % 7 != 0 {
            continue;
        }
        let local = sim.rig_local_pose(id).unwrap();
        let pose = sim.pose(id).unwrap();
        assert_eq!(local.local_rotations.len(), pose.local_rotations.len());
        for (j, (q, p)) in local
            .local_rotations
            .iter()
            .zip(&pose.local_rotations)
            .enumerate()
        {
            let d = (*q - *p).length().min((*q + *p).length());
            assert!(
                d < ROTATION_TOLERANCE,
                "step {step}, {}: {q} vs footwork's {p}",
                joints[j].name
            );
        }
        assert_eq!(local.hips_bone, 0);
        let e = (local.hips_translation - pose.root_translation_world_m).length();
        assert!(e < 1.0e-9, "step {step}: hips {e} m from footwork's");
        compared += 1;
    }
    assert!(compared > 50);
}

#[test]
fn a_mixamo_characters_soles_are_on_the_contacts() {
    let glb = SampleRig::default().to_glb();
    let target = retargeter_from_bytes(&glb, None, None).unwrap();
    let params = target.measure().character_params();
    let proxy = target.proxy_skeleton().clone();
    let unit = target.measure().metres_per_unit;
    let (mut sim, id) = walking_sim(params);
    sim.bind_rig(id, target).unwrap();
    let bones = sim.rig(id).unwrap().unwrap().rig().bone_count();
    let (mut worst, mut checked) = (0.0f64, 0);
    // (footwork's pose of the proxy posed as the rig's is, through a history of the frames.)
    let mut history = PoseHistory::new();
    for _ in 0..WALK_STEPS {
        sim.step(1).unwrap();
        let frame = sim.frame(id).unwrap();
        let pose = history.pose(&proxy, &frame, sim.pose_style()).unwrap();
        let rig = sim.rig_pose(id).unwrap();
        let local = sim.rig_local_pose(id).unwrap();
        assert_eq!(local.local_rotations.len(), bones);
        // The hips translation is the hips bone's scene position (a root bone), rig units.
        let hips = rig.world[local.hips_bone].translation;
        assert!((local.hips_translation - hips).length() * unit < 1.0e-9);
        for side in 0..2 {
            // Always on footwork's own sole point.
            let e = (rig.soles_world_m[side] - pose.sole_world_m(&proxy, side)).length();
            assert!(e < FOOT_TOLERANCE_M, "sole {side} {e} m from footwork's");
            // A flat foot in stance, within reach: on its contact.
            let foot = &frame.feet[side];
            if foot.contact == FootContact::Stance
                && pose.legs[side].heel_rise_rad == 0.0
                && pose.ik_clamped_count == 0
            {
                let e = (rig.soles_world_m[side] - foot.pos_world).length();
                worst = worst.max(e);
                checked += 1;
            }
        }
    }
    // 400 steps of walking: the flat-foot stance frames of both feet over several strides.
    assert!(checked > 50, "only {checked} flat stance frames");
    println!("worst sole {worst:.5} m from its contact over {checked} flat stance frames");
    assert!(
        worst < FOOT_TOLERANCE_M,
        "a sole {worst} m from its contact"
    );
}

#[test]
fn bad_rigs_and_unbound_characters_are_errors() {
    let (mut sim, id) = walking_sim(CharacterParams::default());
    assert!(matches!(sim.rig_pose(id), Err(EmbedError::NoRig { id: 0 })));
    assert!(matches!(
        sim.rig_local_pose(5),
        Err(EmbedError::UnknownId { id: 5, .. })
    ));
    let joints = footwork_skeleton_as_parts(1.0);
    let target = retargeter_from_parts(&joints, None).unwrap();
    assert!(matches!(
        sim.bind_rig(3, target.clone()),
        Err(EmbedError::UnknownId { id: 3, .. })
    ));
    sim.bind_rig(id, target).unwrap();
    sim.step(10).unwrap();
    assert!(sim.rig_pose(id).is_ok());
    assert!(sim.unbind_rig(id).unwrap().is_some());
    assert!(matches!(sim.rig_pose(id), Err(EmbedError::NoRig { .. })));

    // A parent after its child, a NaN, a zero scale, a non-unit rotation, no foot.
    let mut cycle = joints.clone();
    cycle[0].parent = Some(3);
    assert!(matches!(
        retargeter_from_parts(&cycle, None),
        Err(RigError::Hierarchy(_))
    ));
    let mut nan = joints.clone();
    nan[4].translation.x = f64::NAN;
    let e = retargeter_from_parts(&nan, None).unwrap_err();
    assert!(e.to_string().contains(&joints[4].name), "{e}");
    let mut flat = joints.clone();
    flat[2].scale = 0.0;
    assert!(matches!(
        retargeter_from_parts(&flat, None),
        Err(RigError::BadTransform { .. })
    ));
    let mut skew = joints.clone();
    skew[1].rotation = DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0);
    let e = retargeter_from_parts(&skew, None).unwrap_err();
    assert!(e.to_string().contains("unit quaternion"), "{e}");
    let no_foot: Vec<RigJoint> = joints
        .iter()
        .filter(|j| j.name != "LeftToeBase")
        .map(|j| {
            let mut j = j.clone();
            // Indices after the removed joint shift down by one.
            let removed = joints.iter().position(|k| k.name == "LeftToeBase").unwrap();
            j.parent = j.parent.map(|p| if p > removed { p - 1 } else { p });
            j
        })
        .collect();
    let e = retargeter_from_parts(&no_foot, None).unwrap_err();
    assert!(e.to_string().contains("LeftToeBase"), "{e}");

    // Bytes that are no rig file, a truncated one, a bone map naming a missing bone.
    assert!(matches!(
        retargeter_from_bytes(b"hello", None, None),
        Err(RigError::Malformed(_))
    ));
    let glb = SampleRig::default().to_glb();
    assert!(retargeter_from_bytes(&glb[..glb.len() / 2], Some(RigFormat::Glb), None).is_err());
    let e = retargeter_from_bytes(&glb, None, Some("[bones]\nHips = \"nope\"\n")).unwrap_err();
    assert!(e.to_string().contains("nope"), "{e}");
    assert_eq!(RigFormat::from_extension("hero.GLB"), Some(RigFormat::Glb));
    assert_eq!(RigFormat::from_extension("hero.fbx"), None);
}
