//! A BVH exported from a simulated walk, read back by a minimal BVH parser written here from
//! the format's description (it shares no code with the writer), gives by forward
//! kinematics the simulated feet within 1 cm at every frame, the right number of frames and
//! the right frame time, in metres and in centimetres, at the recording's rate and resampled
//! to the frame rates tools use (then the simulated feet are interpolated linearly to each
//! exported frame's time), in the skeleton's rest pose and in a T-pose. The parser lives in
//! `tests/support/bvh_reader.rs` (fuzzed by `tests/bvh_reader_fuzz.rs`).

mod support;

use support::bvh_reader::{apply, forward_kinematics, parse_bvh};

use footwork_anim::{record_steps, to_bvh, BvhOptions, LengthUnit, Recording, RestPose};
use footwork_core::glam::DVec3;
use footwork_core::{CharacterInit, CharacterParams, Command, World, WorldParams};

fn walk_recording(steps: u64, stride: u32) -> Recording {
    let mut world = World::new(WorldParams::default()).unwrap();
    let id = world
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0., 0., 1.),
            },
        )
        .unwrap();
    record_steps(&mut world, id, steps, stride).unwrap()
}

/// The foot `side`'s contact point as the pose has it (the simulated one, but for the first
/// moments of a swing, where the pose eases out the core's jump at lift-off:
/// `LegIkReport::contact_world_m`) at time `t_s` after the first frame: linear between the
/// two recorded frames around it.
fn foot_at(recording: &Recording, contacts: &[[DVec3; 2]], side: usize, t_s: f64) -> DVec3 {
    let step = recording.dt_s * f64::from(recording.stride);
    let x = (t_s / step).max(0.0);
    let i = (x.floor() as usize).min(recording.frames.len() - 1);
    let j = (i + 1).min(recording.frames.len() - 1);
    let (a, b) = (contacts[i][side], contacts[j][side]);
    a + (b - a) * (x - i as f64).clamp(0.0, 1.0)
}

/// The simulated foot `side`'s yaw (rad) at the recorded frame at or before `t_s`.
fn yaw_at(recording: &Recording, side: usize, t_s: f64) -> f64 {
    let step = recording.dt_s * f64::from(recording.stride);
    let i = ((t_s / step).max(0.0).floor() as usize).min(recording.frames.len() - 1);
    recording.frames[i].feet[side].yaw_rad
}

/// Largest distance over all exported frames and both feet between the FK foot and the
/// simulated foot, in metres: the sole point under the ankle of a flat foot against the
/// simulated contact point, or for a foot on its ball (the heel raised at push-off and into
/// the swing) the ball or in the swing a point between the ball and the sole point, or for a
/// foot on its heel (toe up at a heel strike and before it) the
/// heel, against where the flat foot has it, whichever is nearest.
fn worst_foot_error_m(
    recording: &Recording,
    unit: LengthUnit,
    fps: Option<f64>,
    rest: RestPose,
) -> f64 {
    let text = to_bvh(
        recording,
        BvhOptions {
            unit,
            fps,
            rest,
            ..BvhOptions::default()
        },
    )
    .unwrap();
    let bvh = parse_bvh(&text).expect("the writer's BVH parses");
    let scale = unit.per_metre();
    let step = recording.dt_s * f64::from(recording.stride);
    let duration = step * (recording.frames.len() - 1) as f64;
    let frame_time = fps.map_or(step, |f| 1.0 / f);
    // Frames at 0, 1/fps, ... up to the recording's end.
    let expected_frames = (duration / frame_time + 1e-9).floor() as usize + 1;
    assert_eq!(bvh.frames.len(), expected_frames, "{fps:?}");
    assert!((bvh.frame_time - frame_time).abs() < 1e-8, "{fps:?}");
    let find = |n: &str| bvh.joints.iter().position(|j| j.name == n).unwrap();
    let contacts: Vec<[DVec3; 2]> = recording
        .poses(&BvhOptions::default().style)
        .unwrap()
        .iter()
        .map(|p| p.legs.map(|l| l.contact_world_m))
        .collect();
    // The pose moves a contact point off the core's only in the swing, and by less than
    // the core's jump at lift-off.
    for (f, c) in recording.frames.iter().zip(&contacts) {
        for (contact, foot) in c.iter().zip(&f.feet) {
            let off = (*contact - foot.pos_world).length();
            let stance = foot.contact == footwork_core::FootContact::Stance;
            assert!(off < if stance { 1e-12 } else { 0.1 }, "{off}");
        }
    }
    let mut worst: f64 = 0.0;
    for (k, values) in bvh.frames.iter().enumerate() {
        let fk = forward_kinematics(&bvh, values);
        for (s, side) in ["Left", "Right"].iter().enumerate() {
            // The sole point straight below the ankle at the height of the ball of the foot
            // (the toe joint's offset) is where the simulated foot touches; in a T-pose rest
            // the toe offset is the same (only the arms turn).
            let (ankle, rot) = &fk[find(&format!("{side}Foot"))];
            let toe_y = bvh.joints[find(&format!("{side}ToeBase"))].offset[1];
            let sole = apply(rot, [0.0, toe_y, 0.0]);
            let p = [0, 1, 2].map(|i| (ankle[i] + sole[i]) / scale);
            let sim = foot_at(recording, &contacts, s, k as f64 * frame_time);
            let flat = (DVec3::from(p) - sim).length();
            // The ball (the toe joint) of the flat foot on level ground: the toe offset turned
            // by the foot's yaw about +Y, at the contact's height.
            let toe = find(&format!("{side}ToeBase"));
            let o = bvh.joints[toe].offset.map(|x| x / scale);
            let (sin, cos) = libm::sincos(yaw_at(recording, s, k as f64 * frame_time));
            let ball_flat = sim + DVec3::new(o[0] * cos + o[2] * sin, 0.0, o[2] * cos - o[0] * sin);
            let ball = DVec3::from(fk[toe].0.map(|x| x / scale));
            // A swinging foot's raised heel pivots about a point between the ball and the
            // sole point: each such point of the posed foot against the flat foot's.
            let sole_m = DVec3::from(p);
            let along = (0..=20)
                .map(|k| {
                    let f = f64::from(k) / 20.0;
                    let posed = ball + (sole_m - ball) * f;
                    let flat = ball_flat + (sim - ball_flat) * f;
                    (posed - flat).length()
                })
                .fold(f64::MAX, f64::min);
            // The heel of a foot toe-up on it (a heel strike) against the flat foot's heel.
            let heel_local = recording.skeleton.heel_offset_foot_local_m(s);
            let heel_bvh = apply(rot, (heel_local * scale).to_array());
            let heel = DVec3::from([0, 1, 2].map(|i| (ankle[i] + heel_bvh[i]) / scale));
            let heel_flat = sim + DVec3::new(heel_local.z * sin, 0.0, heel_local.z * cos);
            let err = flat
                .min((ball - ball_flat).length())
                .min(along)
                .min((heel - heel_flat).length());
            worst = worst.max(err);
        }
    }
    worst
}

#[test]
fn bvh_of_a_walk_puts_the_feet_where_the_simulation_had_them() {
    let recording = walk_recording(500, 2);
    assert_eq!(recording.frames.len(), 251);
    // The walk went somewhere (feet moved), so the comparison is not of a statue.
    let travel = recording.frames.last().unwrap().feet[0].pos_world.z
        - recording.frames[0].feet[0].pos_world.z;
    assert!(travel > 1.0, "left foot travelled {travel} m");
    for unit in [LengthUnit::Metres, LengthUnit::Centimetres] {
        let worst = worst_foot_error_m(&recording, unit, None, RestPose::AsIs);
        assert!(worst < 0.01, "{unit:?}: worst foot error {worst} m");
    }
}

#[test]
fn bvh_resampled_to_tool_frame_rates_puts_the_feet_where_the_trajectory_has_them() {
    // 100 Hz, as `footwork run` records.
    let recording = walk_recording(400, 1);
    for fps in [24.0, 25.0, 30.0, 50.0, 60.0, 120.0] {
        for unit in [LengthUnit::Metres, LengthUnit::Centimetres] {
            for rest in [RestPose::AsIs, RestPose::TPose] {
                // 1 cm: the tolerance. Between two 10 ms frames a swing foot moves a
                // few cm along a nearly straight path, so slerped joint rotations put it
                // within a fraction of a millimetre of the linear interpolation.
                let worst = worst_foot_error_m(&recording, unit, Some(fps), rest);
                assert!(
                    worst < 0.01,
                    "{fps} fps {unit:?} {rest:?}: worst foot error {worst} m"
                );
            }
        }
    }
}

#[test]
fn bvh_header_states_channels_and_hierarchy_of_the_skeleton() {
    let recording = walk_recording(30, 3);
    let bvh = parse_bvh(&to_bvh(&recording, BvhOptions::default()).unwrap())
        .expect("the writer's BVH parses");
    let skeleton = &recording.skeleton;
    assert_eq!(bvh.joints.len(), skeleton.joint_count());
    for (j, joint) in bvh.joints.iter().enumerate() {
        assert_eq!(joint.name, skeleton.names()[j]);
        assert_eq!(joint.parent, skeleton.parents()[j]);
        let expected = if j == 0 { 6 } else { 3 };
        assert_eq!(joint.channels.len(), expected);
    }
    assert_eq!(bvh.frames.len(), 11);
    assert!((bvh.frame_time - 0.03).abs() < 1e-9);
}
