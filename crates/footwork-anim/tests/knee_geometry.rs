//! The knee the pose gives for a core leg of a given length (issue 21): a stance foot placed
//! on synthetic frames at a heel strike's offset ahead of the hip (the foot on its heel), in
//! the loading response and mid stance (flat) and at a toe-off's offset behind (on its ball),
//! for core legs of 1.000 down to 0.96 of their rest length, on legs of 0.8, 1.0 and 1.2 m.
//! Asserted: a straight core leg with the foot flat (mid stance, and ahead of the hip after
//! the foot is flat) gives a knee within 0-10 degrees (the IK's soft straightening leaves 4.4;
//! people's knee in mid stance is 0-5 degrees, Perry & Burnfield), the knee bends more as the
//! core's leg shortens, and a heel strike is on the heel. Printed, not asserted: the knee at a
//! heel strike on a straight core leg, 20.0-21.8 degrees at 0.30-0.38 legs ahead (band 0-10;
//! the second table's row 1.000): the flat foot's sole under the
//! ankle is on the core's contact, so the heel the foot strikes with is 0.05 leg lengths
//! behind the contact, nearer the hip; and the loading response's knee at a core leg of 0.96,
//! 33-38 degrees (band 10-25). A second table: the knee at heel strike for core legs of 1.000
//! to 1.020 of their rest length, asserted within 0-10 with the foot 5-20 degrees toe-up at
//! 1.015 (the core leg a heel strike needs). A third: a running stance's knee for the core's
//! compressed legs of 0.84-0.96, asserted within 30-50 from mid stance forward at 0.84-0.90.
//! Print the tables with
//! `cargo test --release -p footwork-anim --test knee_geometry -- --nocapture`.

use footwork_anim::{pose_from_frame, PoseStyle, Skeleton};
use footwork_core::glam::{DQuat, DVec3};
use footwork_core::{CharacterFrame, FootContact, FootFrame, GaitPhase, Side, SupportBody};

/// The core's leg lengths, share of the rest length.
const LEG_SHARES: [f64; 5] = [1.0, 0.99, 0.98, 0.97, 0.96];

/// Where the foot is, as the offset of its contact ahead of the hip per leg length: a walking
/// heel strike (the core lands 0.30-0.40 ahead at 1.0-1.6 m/s), the loading response's knee
/// peak (0.28, 5 frames after the touchdown at 1.3 m/s, the foot still 12 degrees toe-up), the
/// foot flat ahead (0.15) and under the hip, and a walking toe-off's offset behind (-0.45).
const PLACES: [(&str, f64); 5] = [
    ("heel strike", 0.34),
    ("loading", 0.28),
    ("flat ahead", 0.15),
    ("mid stance", 0.0),
    ("toe-off", -0.45),
];

/// Walking speed of the frames, m/s per sqrt(leg): a walk (Froude 0.17), so the foot rolls
/// as walking's does.
const SPEED_PER_SQRT_LEG: f64 = 1.3;

fn foot(pos: DVec3, hip: DVec3) -> FootFrame {
    FootFrame {
        pos_world: pos,
        hip_pos_world: hip,
        contact: FootContact::Stance,
        slipping: false,
        support: SupportBody::Ground,
        surface_normal: DVec3::Y,
        yaw_rad: 0.0,
        leg_length_m: (pos - hip).length(),
        impulse_n_s: DVec3::ZERO,
    }
}

/// A walking frame with the left foot's contact `ahead` leg lengths ahead of its hip and
/// `share` of the rest length from it; the right foot under its hip at full length.
fn frame(skeleton: &Skeleton, leg_m: f64, ahead: f64, share: f64) -> CharacterFrame {
    let h = *skeleton.humanoid_joints();
    let com = DVec3::new(0.0, leg_m, 0.0);
    let hip = |s: usize| com + skeleton.rest_offsets_m()[h.up_leg[s]];
    let down = (share * share - ahead * ahead).sqrt();
    let left = hip(0) + DVec3::new(0.0, -down, ahead) * leg_m;
    let right = hip(1) + DVec3::new(0.0, -leg_m, 0.0);
    CharacterFrame {
        time_s: 0.0,
        com_pos_world: com,
        com_vel_world: DVec3::new(0.0, 0.0, SPEED_PER_SQRT_LEG * leg_m.sqrt()),
        orientation: DQuat::IDENTITY,
        ang_vel_world: DVec3::ZERO,
        feet: [foot(left, hip(0)), foot(right, hip(1))],
        phase: GaitPhase::Stepping { swing: Side::Right },
        gait: footwork_core::Gait::Walking,
        heading_rad: 0.0,
        leg_rest_length_m: leg_m,
        steps: 0,
        slips: 0,
        fall_time_s: None,
        controller: Default::default(),
        governed: Default::default(),
    }
}

/// The left knee's flexion, degrees, and the foot's pitch (heel up positive), degrees.
fn knee_and_pitch(skeleton: &Skeleton, frame: &CharacterFrame) -> (f64, f64) {
    let pose = pose_from_frame(skeleton, frame, &PoseStyle::default()).unwrap();
    let leg = &pose.legs[0];
    (
        180.0 - leg.knee_interior_angle_rad.to_degrees(),
        leg.heel_rise_rad.to_degrees(),
    )
}

#[test]
fn the_knee_follows_the_cores_leg_and_a_straight_one_stands_straight_on_a_flat_foot() {
    let mut bad = Vec::new();
    for leg_m in [0.8, 1.0, 1.2] {
        let skeleton = Skeleton::humanoid(leg_m).unwrap();
        println!("leg {leg_m} m: knee flexion, deg (foot pitch, deg, heel up +)");
        let mut header = format!("{:>12}", "core leg");
        for (name, _) in PLACES {
            header += &format!(" | {name:>18}");
        }
        println!("{header}");
        let mut last: Vec<(&str, f64)> = Vec::new();
        for share in LEG_SHARES {
            let mut line = format!("{share:>12.3}");
            let mut row = Vec::new();
            for (name, ahead) in PLACES {
                let (knee, pitch) =
                    knee_and_pitch(&skeleton, &frame(&skeleton, leg_m, ahead, share));
                line += &format!(" | {knee:>8.1} ({pitch:>6.1})");
                if name == "heel strike" && pitch > -5.0 {
                    bad.push(format!(
                        "leg {leg_m}: heel strike pitch {pitch:.1} (not on the heel)"
                    ));
                }
                if (name == "mid stance" || name == "flat ahead")
                    && share == 1.0
                    && !(0.0..=10.0).contains(&knee)
                {
                    bad.push(format!(
                        "leg {leg_m}, {name}: straight core leg, knee {knee:.1}"
                    ));
                }
                if let Some(&(_, shorter_leg_knee)) = last.iter().find(|(n, _)| *n == name) {
                    if knee <= shorter_leg_knee {
                        bad.push(format!(
                            "leg {leg_m}, {name}: knee {knee:.1} at core leg {share}, not more \
                             than at the longer leg's {shorter_leg_knee:.1}"
                        ));
                    }
                }
                row.push((name, knee));
            }
            last = row;
            println!("{line}");
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The core's leg at a walking heel strike, share of the rest length: the rest length and
/// longer (the core's trailing leg already reaches past its rest length onto its toe).
const HEEL_STRIKE_LEG_SHARES: [f64; 5] = [1.0, 1.005, 1.01, 1.015, 1.02];

/// The core leg at a heel strike (share of the rest length) that the pose lands with the knee
/// within 0-10 degrees and the foot 5-20 degrees toe-up (longer, the toe rises past 20 for the
/// leg to reach its heel: 25 at 1.02).
const STRAIGHT_HEEL_STRIKE_LEG_SHARE: f64 = 1.015;

/// Heel strikes' offsets ahead of the hip, per leg length (the core lands 0.30-0.40 ahead at
/// 1.0-1.6 m/s).
const HEEL_STRIKE_OFFSETS: [f64; 3] = [0.30, 0.34, 0.38];

/// How long a core leg a heel strike needs for the knee's 0-10 degrees (Perry & Burnfield:
/// about 5 at initial contact): the pose puts the flat foot's sole point on the core's
/// contact, and the foot strikes 5-19 degrees toe-up about its heel, 0.05 leg lengths behind
/// it, so the skeleton reaches its heel with a straight knee only if the core's leg (hip to
/// contact) is longer than its rest length by the heel's offset along the leg and the toe-up's
/// lift. Printed per offset and core leg; asserted: the knee straightens as the core's leg
/// lengthens, and at [`STRAIGHT_HEEL_STRIKE_LEG_SHARE`] of the rest length (the core's
/// touchdown leg is 0.95-1.00 walking, `tests/gait_pose.rs`'s `leg@TD`) it is within 0-10
/// with the foot 5-20 degrees toe-up (Perry & Burnfield) at every offset, on every leg.
#[test]
fn a_heel_strike_needs_a_core_leg_longer_than_its_rest_length_for_a_straight_knee() {
    let mut bad = Vec::new();
    for leg_m in [0.8, 1.0, 1.2] {
        let skeleton = Skeleton::humanoid(leg_m).unwrap();
        println!("leg {leg_m} m: knee flexion at heel strike, deg (foot pitch, deg, heel up +)");
        let mut header = format!("{:>10}", "core leg");
        for ahead in HEEL_STRIKE_OFFSETS {
            header += &format!(" | x = {ahead:>4.2} legs ahead");
        }
        println!("{header}");
        let mut last = [f64::MAX; 3];
        for share in HEEL_STRIKE_LEG_SHARES {
            let mut line = format!("{share:>10.3}");
            for (k, ahead) in HEEL_STRIKE_OFFSETS.into_iter().enumerate() {
                let (knee, pitch) =
                    knee_and_pitch(&skeleton, &frame(&skeleton, leg_m, ahead, share));
                line += &format!(" | {knee:>8.1} ({pitch:>6.1})  ");
                if knee > last[k] + 1e-9 {
                    bad.push(format!(
                        "leg {leg_m}, x {ahead}: knee {knee:.1} at core leg {share}, more than \
                         at the shorter leg's {:.1}",
                        last[k]
                    ));
                }
                if share == STRAIGHT_HEEL_STRIKE_LEG_SHARE
                    && !((0.0..=10.0).contains(&knee) && (-20.0..=-5.0).contains(&pitch))
                {
                    bad.push(format!(
                        "leg {leg_m}, x {ahead}: core leg {share}, knee {knee:.1}, pitch \
                         {pitch:.1}"
                    ));
                }
                last[k] = knee;
            }
            println!("{line}");
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The core's running stance leg at mid stance, share of the rest length (the core's runs
/// compress it to 0.84-0.90 at 2.5-4 m/s, `tests/gait_pose.rs`'s `leg LR min`; 0.92-0.96
/// printed: where a core compressing less would take the knee).
const RUNNING_LEG_SHARES: [f64; 7] = [0.84, 0.86, 0.88, 0.90, 0.92, 0.94, 0.96];

/// Where a running stance foot is about its mid stance, its contact's offset ahead of the hip
/// per leg length.
const RUNNING_OFFSETS: [f64; 3] = [0.1, 0.0, -0.1];

/// A running stance frame: [`frame`]'s, at 3 m/s per sqrt(leg) (Froude 0.92: the pose runs),
/// the right foot swinging (a running stance has one foot down).
fn running_frame(skeleton: &Skeleton, leg_m: f64, ahead: f64, share: f64) -> CharacterFrame {
    let mut f = frame(skeleton, leg_m, ahead, share);
    f.com_vel_world = DVec3::new(0.0, 0.0, 3.0 * leg_m.sqrt());
    f.gait = footwork_core::Gait::Running;
    let swing = &mut f.feet[1];
    swing.contact = FootContact::Swing;
    swing.pos_world = swing.hip_pos_world + DVec3::new(0.0, -0.6, -0.3) * leg_m;
    swing.leg_length_m = (swing.pos_world - swing.hip_pos_world).length();
    f
}

/// A running stance's knee for the core's compressed leg (Novacheck 1998: 40-45 degrees at
/// mid stance, the band 30-50): the pose raises the pelvis by 0.75 of the core's eased compression and
/// lets the ankle dorsiflex to 23 degrees before the heel rises, so the flat foot's knee is the
/// hip joint's raised reach's. Printed per offset and core leg, with the knee a flat foot
/// would take with the hip joint on the core's hip (the law of cosines on the hip to the ankle
/// straight above the contact); asserted: at the core's 0.84-0.90 the knee is within 30-50 with
/// the foot under the hip and ahead of it (the first half of the stance, where the runs' peak
/// is: behind the hip the heel rises, the knee bends more, and the core's leg lengthens again),
/// on every leg, and bends more as the core's leg shortens.
#[test]
fn a_running_stance_knee_keeps_the_runners_band_on_the_cores_compressed_leg() {
    let mut bad = Vec::new();
    for leg_m in [0.8, 1.0, 1.2] {
        let skeleton = Skeleton::humanoid(leg_m).unwrap();
        let (u, l) = (skeleton.thigh_length_m(0), skeleton.shin_length_m(0));
        let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
        println!(
            "leg {leg_m} m, running: knee flexion, deg (foot pitch, deg, heel up +) [the flat \
             foot's knee with the hip joint on the core's hip]"
        );
        let mut header = format!("{:>10}", "core leg");
        for ahead in RUNNING_OFFSETS {
            header += &format!(" | x = {ahead:>5.2} legs ahead      ");
        }
        println!("{header}");
        let mut last = [f64::MIN; 3];
        for share in RUNNING_LEG_SHARES.into_iter().rev() {
            let mut line = format!("{share:>10.3}");
            for (k, ahead) in RUNNING_OFFSETS.into_iter().enumerate() {
                let f = running_frame(&skeleton, leg_m, ahead, share);
                let (knee, pitch) = knee_and_pitch(&skeleton, &f);
                let foot = &f.feet[0];
                let d = (foot.pos_world + DVec3::Y * ankle_h - foot.hip_pos_world).length();
                let at_core_hip = 180.0
                    - ((u * u + l * l - d * d) / (2.0 * u * l))
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                line += &format!(" | {knee:>6.1} ({pitch:>5.1}) [{at_core_hip:>5.1}]");
                if knee < last[k] - 1e-9 {
                    bad.push(format!(
                        "leg {leg_m}, x {ahead}: knee {knee:.1} at core leg {share}, less than \
                         at the longer leg's {:.1}",
                        last[k]
                    ));
                }
                if share <= 0.90 && ahead >= 0.0 && !(30.0..=50.0).contains(&knee) {
                    bad.push(format!(
                        "leg {leg_m}, x {ahead}: core leg {share}, knee {knee:.1}"
                    ));
                }
                last[k] = knee;
            }
            println!("{line}");
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
