//! A BVH exported from a simulated walk, read back by a minimal BVH parser written here from
//! the format's description (it shares no code with the writer), gives by forward
//! kinematics the simulated feet within 1 cm at every frame, the right number of frames and
//! the right frame time, in metres and in centimetres.

use footfall_anim::{record_steps, to_bvh, BvhOptions, LengthUnit, Recording};
use footfall_core::glam::DVec3;
use footfall_core::{CharacterInit, CharacterParams, Command, World, WorldParams};

/// 3x3 matrix, rows.
type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn apply(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// Rotation by `deg` degrees about axis 'X', 'Y' or 'Z' (right-handed).
fn axis_rotation(axis: char, deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    match axis {
        'X' => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        'Y' => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
    }
}

struct Joint {
    name: String,
    parent: Option<usize>,
    offset: [f64; 3],
    channels: Vec<String>,
}

struct Bvh {
    joints: Vec<Joint>,
    frame_time: f64,
    frames: Vec<Vec<f64>>,
}

/// Parses BVH text: HIERARCHY with ROOT / JOINT / End Site blocks, then MOTION.
fn parse_bvh(text: &str) -> Bvh {
    let mut tokens = text.split_whitespace().peekable();
    let mut next = || tokens.next().expect("unexpected end of BVH");
    assert_eq!(next(), "HIERARCHY");
    let mut joints: Vec<Joint> = Vec::new();
    // Stack of open blocks: Some(joint index) or None for an End Site.
    let mut stack: Vec<Option<usize>> = Vec::new();
    let num = |t: &str| {
        t.parse::<f64>()
            .unwrap_or_else(|_| panic!("not a number: {t}"))
    };
    loop {
        let t = next();
        match t {
            "ROOT" | "JOINT" => {
                let name = next().to_string();
                assert_eq!(next(), "{");
                let parent = stack.iter().rev().flatten().next().copied();
                assert_eq!(t == "ROOT", parent.is_none());
                joints.push(Joint {
                    name,
                    parent,
                    offset: [0.0; 3],
                    channels: Vec::new(),
                });
                stack.push(Some(joints.len() - 1));
            }
            "End" => {
                assert_eq!(next(), "Site");
                assert_eq!(next(), "{");
                stack.push(None);
            }
            "OFFSET" => {
                let o = [num(next()), num(next()), num(next())];
                if let Some(Some(j)) = stack.last() {
                    joints[*j].offset = o;
                }
            }
            "CHANNELS" => {
                let n = num(next()) as usize;
                let j = stack.last().unwrap().unwrap();
                joints[j].channels = (0..n).map(|_| next().to_string()).collect();
            }
            "}" => {
                stack.pop();
            }
            "MOTION" => break,
            other => panic!("unexpected token {other}"),
        }
    }
    assert!(stack.is_empty(), "unbalanced braces");
    assert_eq!(next(), "Frames:");
    let count = num(next()) as usize;
    assert_eq!(next(), "Frame");
    assert_eq!(next(), "Time:");
    let frame_time = num(next());
    let per_frame: usize = joints.iter().map(|j| j.channels.len()).sum();
    let frames = (0..count)
        .map(|_| (0..per_frame).map(|_| num(next())).collect())
        .collect();
    assert!(tokens.next().is_none(), "trailing data after the motion");
    Bvh {
        joints,
        frame_time,
        frames,
    }
}

/// World position and rotation of every joint at one frame: each joint's local transform is
/// its OFFSET (plus position channels) and its rotation channels multiplied in listed order.
fn forward_kinematics(bvh: &Bvh, values: &[f64]) -> Vec<([f64; 3], M3)> {
    let identity: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut out: Vec<([f64; 3], M3)> = Vec::new();
    let mut k = 0;
    for joint in &bvh.joints {
        let mut translation = joint.offset;
        let mut rotation = identity;
        for ch in &joint.channels {
            let v = values[k];
            k += 1;
            match ch.as_str() {
                "Xposition" => translation[0] += v,
                "Yposition" => translation[1] += v,
                "Zposition" => translation[2] += v,
                "Xrotation" => rotation = mul(&rotation, &axis_rotation('X', v)),
                "Yrotation" => rotation = mul(&rotation, &axis_rotation('Y', v)),
                "Zrotation" => rotation = mul(&rotation, &axis_rotation('Z', v)),
                other => panic!("unknown channel {other}"),
            }
        }
        let world = match joint.parent {
            None => (translation, rotation),
            Some(p) => {
                let (pp, pr) = &out[p];
                let t = apply(pr, translation);
                (
                    [pp[0] + t[0], pp[1] + t[1], pp[2] + t[2]],
                    mul(pr, &rotation),
                )
            }
        };
        out.push(world);
    }
    out
}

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

/// Largest distance over all frames and both feet between the FK sole point and the
/// simulated foot, in metres.
fn worst_foot_error_m(recording: &Recording, unit: LengthUnit) -> f64 {
    let text = to_bvh(
        recording,
        BvhOptions {
            unit,
            ..BvhOptions::default()
        },
    )
    .unwrap();
    let bvh = parse_bvh(&text);
    let scale = unit.per_metre();
    assert_eq!(bvh.frames.len(), recording.frames.len());
    assert!((bvh.frame_time - recording.dt_s * f64::from(recording.stride)).abs() < 1e-9);
    let find = |n: &str| bvh.joints.iter().position(|j| j.name == n).unwrap();
    let mut worst: f64 = 0.0;
    for (values, frame) in bvh.frames.iter().zip(&recording.frames) {
        let fk = forward_kinematics(&bvh, values);
        for (s, side) in ["Left", "Right"].iter().enumerate() {
            // The sole point straight below the ankle at the height of the ball of the foot
            // (the toe joint's offset) is where the simulated foot touches.
            let (ankle, rot) = &fk[find(&format!("{side}Foot"))];
            let toe_y = bvh.joints[find(&format!("{side}ToeBase"))].offset[1];
            let sole = apply(rot, [0.0, toe_y, 0.0]);
            let p = [0, 1, 2].map(|i| (ankle[i] + sole[i]) / scale);
            let sim = frame.feet[s].pos_world;
            let err =
                ((p[0] - sim.x).powi(2) + (p[1] - sim.y).powi(2) + (p[2] - sim.z).powi(2)).sqrt();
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
        let worst = worst_foot_error_m(&recording, unit);
        assert!(worst < 0.01, "{unit:?}: worst foot error {worst} m");
    }
}

#[test]
fn bvh_header_states_channels_and_hierarchy_of_the_skeleton() {
    let recording = walk_recording(30, 3);
    let bvh = parse_bvh(&to_bvh(&recording, BvhOptions::default()).unwrap());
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
