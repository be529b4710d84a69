//! Bounded fuzzing (proptest) of the test-only BVH reader in `tests/support/bvh_reader.rs`:
//! random bytes and random mutations of a valid export (truncations, garbled numbers,
//! channel and frame counts that do not match, huge numbers, NaN text, moved braces) give
//! `Ok` or `Err`, never a panic, and whatever parses can be posed by forward kinematics. A
//! round-trip property: random skeletons (the humanoid at random sizes with extra joints)
//! and random motions written by the crate's writer parse back with the same joints, frame
//! count, frame time and root positions.
//!
//! 256 cases per property by default; `PROPTEST_CASES=100000 cargo test --release -p
//! footwork-anim --test bvh_reader_fuzz` runs a longer fuzz (see docs/reliability.md).

mod support;

use std::sync::OnceLock;

use footwork_anim::{
    record_steps, to_bvh, BvhOptions, LengthUnit, PoseStyle, RawJoint, RawSkeleton, Recording,
    Skeleton,
};
use footwork_core::glam::DVec3;
use footwork_core::{CharacterInit, CharacterParams, Command, World, WorldParams};
use proptest::prelude::*;
use support::bvh_reader::{forward_kinematics, parse_bvh, parse_bvh_bytes, Bvh, Channel};

/// 151 frames of a walk at 1 m/s, recorded once.
fn base_recording() -> &'static Recording {
    static BASE: OnceLock<Recording> = OnceLock::new();
    BASE.get_or_init(|| {
        let mut world = World::new(WorldParams::default()).unwrap();
        let id = world
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        world
            .set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, 1.0),
                },
            )
            .unwrap();
        record_steps(&mut world, id, 150, 1).unwrap()
    })
}

/// The BVH of 10 frames of the base walk: the seed of the mutations.
fn valid_bvh() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let mut r = base_recording().clone();
        r.frames.truncate(10);
        r.planks.truncate(10);
        to_bvh(&r, BvhOptions::default()).unwrap()
    })
}

/// Whatever parsed is usable: rows of the right width, finite numbers, and forward
/// kinematics runs on every frame.
fn check_parsed(bvh: &Bvh) {
    let per_frame: usize = bvh.joints.iter().map(|j| j.channels.len()).sum();
    assert!(bvh.frame_time.is_finite() && bvh.frame_time > 0.0);
    for (j, joint) in bvh.joints.iter().enumerate() {
        assert!(joint.parent.is_none_or(|p| p < j), "parent after child");
        assert!(joint.offset.iter().all(|v| v.is_finite()));
    }
    for row in &bvh.frames {
        assert_eq!(row.len(), per_frame);
        assert!(row.iter().all(|v| v.is_finite()));
        assert_eq!(forward_kinematics(bvh, row).len(), bvh.joints.len());
    }
}

/// Tokens that break numbers, counts and structure.
const GARBAGE: [&str; 26] = [
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "1e400",
    "-1e308",
    "1e-400",
    "18446744073709551616",
    "99999999999999999999999999",
    "4294967296",
    "-1",
    "+5",
    "-0",
    "0x10",
    "1.2.3",
    "{",
    "}",
    "ROOT",
    "JOINT",
    "End",
    "Site",
    "OFFSET",
    "CHANNELS",
    "MOTION",
    "Frames:",
];

/// One mutation of a token list.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace a token with a garbage token.
    Garble { at: usize, with: usize },
    /// Replace a token with a random number (possibly huge or tiny).
    Number { at: usize, value: f64 },
    /// Set the count after a CHANNELS (the k-th) to `n`.
    ChannelCount { which: usize, n: u64 },
    /// Set the frame count.
    FrameCount { n: u64 },
    /// Delete a token.
    Delete { at: usize },
    /// Duplicate a token.
    Duplicate { at: usize },
    /// Swap two tokens.
    Swap { a: usize, b: usize },
    /// Insert one of [`BLOCKS`] after the k-th `{` (reaches nestings random words rarely
    /// build, such as a joint inside an End Site).
    InsertBlock { brace: usize, block: usize },
}

/// Pieces of hierarchy, valid in some blocks and not in others.
const BLOCKS: [&str; 7] = [
    "JOINT Extra { OFFSET 0 1 0 CHANNELS 3 Zrotation Xrotation Yrotation End Site { OFFSET 0 1 0 } }",
    "End Site { OFFSET 0 0 0 }",
    "CHANNELS 3 Zrotation Xrotation Yrotation",
    "CHANNELS 0",
    "OFFSET 1 2 3",
    "ROOT Other {",
    "}",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = any::<prop::sample::Index>();
    prop_oneof![
        (at.clone(), 0..GARBAGE.len()).prop_map(|(i, with)| Mutation::Garble {
            at: i.index(usize::MAX),
            with
        }),
        (at.clone(), any::<f64>()).prop_map(|(i, value)| Mutation::Number {
            at: i.index(usize::MAX),
            value
        }),
        (0usize..64, prop_oneof![0u64..12, any::<u64>()])
            .prop_map(|(which, n)| Mutation::ChannelCount { which, n }),
        prop_oneof![0u64..20, any::<u64>()].prop_map(|n| Mutation::FrameCount { n }),
        at.clone().prop_map(|i| Mutation::Delete {
            at: i.index(usize::MAX)
        }),
        at.clone().prop_map(|i| Mutation::Duplicate {
            at: i.index(usize::MAX)
        }),
        (at.clone(), at).prop_map(|(a, b)| Mutation::Swap {
            a: a.index(usize::MAX),
            b: b.index(usize::MAX)
        }),
        (0usize..64, 0..BLOCKS.len())
            .prop_map(|(brace, block)| Mutation::InsertBlock { brace, block }),
    ]
}

fn apply_mutation(tokens: &mut Vec<String>, m: &Mutation) {
    if tokens.is_empty() {
        return;
    }
    let len = tokens.len();
    match *m {
        Mutation::Garble { at, with } => tokens[at % len] = GARBAGE[with].to_string(),
        Mutation::Number { at, value } => tokens[at % len] = format!("{value}"),
        Mutation::ChannelCount { which, n } => {
            let places: Vec<usize> = (0..len - 1).filter(|&i| tokens[i] == "CHANNELS").collect();
            if !places.is_empty() {
                tokens[places[which % places.len()] + 1] = n.to_string();
            }
        }
        Mutation::FrameCount { n } => {
            if let Some(i) = tokens[..len - 1].iter().position(|t| t == "Frames:") {
                tokens[i + 1] = n.to_string();
            }
        }
        Mutation::Delete { at } => {
            tokens.remove(at % len);
        }
        Mutation::Duplicate { at } => {
            let t = tokens[at % len].clone();
            tokens.insert(at % len, t);
        }
        Mutation::Swap { a, b } => tokens.swap(a % len, b % len),
        Mutation::InsertBlock { brace, block } => {
            let braces: Vec<usize> = (0..len).filter(|&i| tokens[i] == "{").collect();
            if !braces.is_empty() {
                let at = braces[brace % braces.len()] + 1;
                let words = BLOCKS[block].split_whitespace().map(str::to_string);
                tokens.splice(at..at, words);
            }
        }
    }
}

/// Adds `extra` as a child of the `target`-th joint (depth-first) under `joint`; returns
/// whether it was placed.
fn add_child(joint: &mut RawJoint, counter: &mut usize, target: usize, extra: &RawJoint) -> bool {
    if *counter == target {
        joint.children.push(extra.clone());
        return true;
    }
    *counter += 1;
    joint
        .children
        .iter_mut()
        .any(|c| add_child(c, counter, target, extra))
}

/// An extra leaf joint: (depth-first index of its parent, offset, end site).
type Extra = (usize, [f64; 3], Option<[f64; 3]>);

/// A humanoid for `leg_m` legs with extra leaf joints at random places.
fn skeleton_with_extras(leg_m: f64, extras: &[Extra]) -> Skeleton {
    let mut raw = RawSkeleton::humanoid(leg_m);
    for (i, (place, offset, end)) in extras.iter().enumerate() {
        let extra = RawJoint {
            name: format!("Extra{i}"),
            offset_m: *offset,
            display_radius_m: 0.01,
            end_site_m: *end,
            children: Vec::new(),
        };
        let n = Skeleton::build(&raw).unwrap().joint_count();
        let placed = add_child(&mut raw.root, &mut 0, place % n, &extra);
        assert!(placed, "joint {} of {n}", place % n);
    }
    Skeleton::build(&raw).expect("a humanoid with extra leaves builds")
}

fn vec3(r: f64) -> impl Strategy<Value = [f64; 3]> {
    [-r..r, -r..r, -r..r]
}

proptest! {
    /// Random bytes, as bytes and as (lossy) text: `Ok` or `Err`, never a panic.
    #[test]
    fn random_bytes_never_panic_the_reader(bytes in prop::collection::vec(any::<u8>(), 0..4096)) {
        if let Ok(bvh) = parse_bvh_bytes(&bytes) {
            check_parsed(&bvh);
        }
        if let Ok(bvh) = parse_bvh(&String::from_utf8_lossy(&bytes)) {
            check_parsed(&bvh);
        }
    }

    /// Random text made of BVH words, numbers and braces (much likelier to get deep into
    /// the grammar than random bytes): never a panic.
    #[test]
    fn random_bvh_words_never_panic_the_reader(
        words in prop::collection::vec(
            prop_oneof![
                prop::sample::select(vec![
                    "HIERARCHY", "ROOT", "JOINT", "End", "Site", "{", "}", "OFFSET",
                    "CHANNELS", "3", "6", "Xposition", "Yposition", "Zposition",
                    "Xrotation", "Yrotation", "Zrotation", "MOTION", "Frames:", "Frame",
                    "Time:", "0.01", "1", "0", "Hips",
                ]).prop_map(str::to_string),
                any::<f64>().prop_map(|v| v.to_string()),
            ],
            0..200,
        )
    ) {
        let text = std::iter::once("HIERARCHY".to_string()).chain(words).collect::<Vec<_>>();
        if let Ok(bvh) = parse_bvh(&text.join(" ")) {
            check_parsed(&bvh);
        }
    }

    /// A valid export with 1 to 4 mutations, then possibly truncated at any byte: never a
    /// panic, and whatever still parses is usable.
    #[test]
    fn mutated_valid_bvh_never_panics_the_reader(
        mutations in prop::collection::vec(mutation(), 1..5),
        truncate in prop::option::of(any::<prop::sample::Index>()),
        newlines in any::<bool>(),
    ) {
        let mut tokens: Vec<String> =
            valid_bvh().split_whitespace().map(str::to_string).collect();
        for m in &mutations {
            apply_mutation(&mut tokens, m);
        }
        let mut text = tokens.join(if newlines { "\n" } else { " " });
        if let Some(i) = truncate {
            text.truncate(i.index(text.len() + 1));
        }
        if let Ok(bvh) = parse_bvh(&text) {
            check_parsed(&bvh);
        }
    }

    /// Random skeletons and motions written by `to_bvh` parse back with the same joints,
    /// frame count, frame time and root positions.
    #[test]
    fn written_bvh_parses_back_with_the_same_frames(
        leg_m in 0.5f64..1.5,
        extras in prop::collection::vec(
            (0usize..64, vec3(1.0), prop::option::of(vec3(0.5))),
            0..6,
        ),
        picks in prop::collection::vec(0usize..151, 1..40),
        shift in vec3(1.0e3),
        stride in 1u32..10,
        dt in prop::sample::select(vec![1.0 / 1000.0, 1.0 / 100.0, 1.0 / 60.0, 1.0 / 30.0]),
        centimetres in any::<bool>(),
    ) {
        let base = base_recording();
        let mut r = base.clone();
        r.skeleton = skeleton_with_extras(leg_m, &extras);
        r.dt_s = dt;
        r.stride = stride;
        let d = DVec3::from_array(shift);
        r.frames = picks
            .iter()
            .map(|&k| {
                let mut f = base.frames[k % base.frames.len()];
                f.com_pos_world += d;
                for foot in &mut f.feet {
                    foot.pos_world += d;
                    foot.hip_pos_world += d;
                }
                f
            })
            .collect();
        r.planks = vec![Vec::new(); r.frames.len()];
        let unit = if centimetres { LengthUnit::Centimetres } else { LengthUnit::Metres };
        let text = to_bvh(&r, BvhOptions { unit, ..BvhOptions::default() })
            .expect("the writer exports a valid recording");
        let bvh = parse_bvh(&text).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        check_parsed(&bvh);
        prop_assert_eq!(bvh.frames.len(), r.frames.len());
        prop_assert_eq!(bvh.joints.len(), r.skeleton.joint_count());
        for (j, joint) in bvh.joints.iter().enumerate() {
            prop_assert_eq!(&joint.name, &r.skeleton.names()[j]);
            prop_assert_eq!(joint.parent, r.skeleton.parents()[j]);
        }
        prop_assert!((bvh.frame_time - dt * f64::from(stride)).abs() < 1e-8);
        let poses = r.poses(&PoseStyle::default()).unwrap();
        let scale = unit.per_metre();
        for (row, pose) in bvh.frames.iter().zip(&poses) {
            let root = pose.root_translation_world_m * scale;
            for (axis, want) in [root.x, root.y, root.z].into_iter().enumerate() {
                prop_assert!((row[axis] - want).abs() <= 1e-6, "axis {}: {} vs {}", axis, row[axis], want);
            }
        }
    }
}

#[test]
fn the_seed_of_the_mutations_parses_with_its_ten_frames() {
    let bvh = parse_bvh(valid_bvh()).unwrap();
    assert_eq!(bvh.frames.len(), 10);
    assert_eq!(
        bvh.joints[0].channels,
        [
            Channel::Position(0),
            Channel::Position(1),
            Channel::Position(2),
            Channel::Rotation(2),
            Channel::Rotation(0),
            Channel::Rotation(1)
        ]
    );
    check_parsed(&bvh);
}

/// Replaces the first token equal to `from` at or after token `skip` with `to`.
fn replace_token(text: &str, from: &str, to: &str, skip: usize) -> String {
    let mut tokens: Vec<&str> = text.split_whitespace().collect();
    let i = skip + tokens[skip..].iter().position(|t| *t == from).unwrap();
    tokens[i] = to;
    tokens.join(" ")
}

#[test]
fn malformed_bvh_is_an_error_naming_what_is_wrong() {
    let valid = valid_bvh();
    let motion = valid
        .split_whitespace()
        .position(|t| t == "MOTION")
        .unwrap();
    let first_value = motion + 6;
    let first_value_text = valid
        .split_whitespace()
        .nth(first_value)
        .unwrap()
        .to_string();
    let cases: Vec<(&str, String, &str)> = vec![
        ("empty", String::new(), "unexpected end"),
        (
            "truncated in the hierarchy",
            // (Cut between two tokens, so the hierarchy's last token is whole whatever the
            // motion's length.)
            valid[..valid[..valid.len() / 4]
                .trim_end_matches(|c: char| !c.is_whitespace())
                .len()]
                .to_string(),
            "unexpected end",
        ),
        (
            "truncated in the motion",
            valid[..valid[..valid.len() - valid.len() / 4].rfind('\n').unwrap()].to_string(),
            "values for 10 frames",
        ),
        (
            "NaN value",
            replace_token(valid, &first_value_text, "NaN", first_value),
            "non-finite",
        ),
        (
            "huge value",
            replace_token(valid, &first_value_text, "1e400", first_value),
            "non-finite",
        ),
        (
            "NaN offset",
            replace_token(valid, "OFFSET", "OFFSET NaN", 0),
            "non-finite",
        ),
        (
            "one channel fewer",
            replace_token(valid, "6", "5", 0),
            "unexpected token",
        ),
        (
            "one channel more",
            replace_token(valid, "3", "4", 0),
            "unknown channel",
        ),
        (
            "too many channels",
            replace_token(valid, "3", "9", 0),
            "at most 6",
        ),
        (
            "frame count + 1",
            replace_token(valid, "10", "11", motion),
            "values for 11 frames",
        ),
        (
            "huge frame count",
            replace_token(valid, "10", "18446744073709551615", motion),
            "values for",
        ),
        (
            "fractional frame count",
            replace_token(valid, "10", "10.5", motion),
            "not a count",
        ),
        (
            "second root",
            format!("{} ROOT", &valid[..valid.find("MOTION").unwrap()]),
            "ROOT",
        ),
        (
            "extra brace",
            replace_token(valid, "MOTION", "} MOTION", 0),
            "unbalanced",
        ),
        (
            "trailing data",
            format!("{valid} 1.0"),
            "values for 10 frames",
        ),
        (
            "not UTF-8",
            String::from_utf8_lossy(b"HIERARCHY \xff").into_owned(),
            "unexpected token",
        ),
    ];
    for (label, text, expected) in cases {
        let err = parse_bvh(&text).expect_err(label);
        assert!(
            err.message.contains(expected),
            "{label}: {err} (expected {expected:?})"
        );
    }
    let err = parse_bvh_bytes(b"HIERARCHY\n\xff\xfe").unwrap_err();
    assert!(err.message.contains("not UTF-8"), "{err}");
}
