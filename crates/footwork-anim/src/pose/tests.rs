//! The pose's own checks: buffers reused, the roll and reach of a foot, the knee by the law
//! of cosines, the feet on the surface, the arms against the legs, the unrolled pass, errors.

use super::*;
use footwork_core::{FootContact, FootFrame, GaitPhase, SupportBody};

#[test]
fn pose_into_matches_pose_from_frame_and_reuses_its_buffers() {
    let (skeleton, frame) = (Skeleton::humanoid(1.0).unwrap(), standing_frame(0.95));
    let style = PoseStyle::default();
    let fresh = pose_from_frame(&skeleton, &frame, &style).unwrap();
    let mut reused = pose_from_frame(&skeleton, &frame, &style).unwrap();
    let (a, b) = (reused.local_rotations.as_ptr(), reused.world.as_ptr());
    pose_into(&skeleton, &frame, &style, &mut reused).unwrap();
    assert_eq!(reused.local_rotations, fresh.local_rotations);
    assert_eq!(reused.world, fresh.world);
    assert_eq!(reused.local_rotations.as_ptr(), a, "no new allocation");
    assert_eq!(reused.world.as_ptr(), b, "no new allocation");
}

fn foot(pos: DVec3) -> FootFrame {
    FootFrame {
        pos_world: pos,
        hip_pos_world: DVec3::ZERO,
        contact: FootContact::Stance,
        slipping: false,
        support: SupportBody::Ground,
        surface_normal: DVec3::Y,
        yaw_rad: 0.0,
        leg_length_m: 1.0,
        impulse_n_s: DVec3::ZERO,
    }
}

pub(crate) fn standing_frame(com_y: f64) -> CharacterFrame {
    CharacterFrame {
        time_s: 0.0,
        com_pos_world: DVec3::new(0.0, com_y, 0.0),
        com_vel_world: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        ang_vel_world: DVec3::ZERO,
        feet: [
            foot(DVec3::new(0.1, 0.0, 0.0)),
            foot(DVec3::new(-0.1, 0.0, 0.0)),
        ],
        phase: GaitPhase::Standing,
        gait: footwork_core::Gait::Standing,
        heading_rad: 0.0,
        leg_rest_length_m: 1.0,
        steps: 0,
        slips: 0,
        fall_time_s: None,
        controller: Default::default(),
        governed: Default::default(),
    }
}

#[test]
fn a_trailing_foot_beyond_the_legs_reach_rises_on_its_ball_with_the_toes_down() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let h = *skeleton.humanoid_joints();
    let style = PoseStyle::default();
    let flat = pose_from_frame(&skeleton, &standing_frame(0.95), &style).unwrap();
    assert_eq!(flat.legs.map(|l| l.heel_rise_rad), [0.0, 0.0]);
    // The left foot 0.45 m behind a CoM at 0.95 m: the hip (0.85 m up) is 0.96 m from
    // the flat ankle, past the skeleton's leg.
    let mut frame = standing_frame(0.95);
    frame.feet[0].pos_world = DVec3::new(0.1, 0.0, -0.45);
    let pose = pose_from_frame(&skeleton, &frame, &style).unwrap();
    let leg = pose.legs[0];
    assert!(leg.heel_rise_rad > 0.05 && !leg.clamped, "{leg:?}");
    assert_eq!(pose.legs[1].heel_rise_rad, 0.0);
    // The ball stays where the flat foot has it, the toes flat on the ground.
    let toe = pose.world[h.toe_base[0]];
    let flat_ball = frame.feet[0].pos_world + DVec3::Z * skeleton.rest_offsets_m()[h.toe_base[0]].z;
    assert!(
        toe.translation_m.distance(flat_ball) < 1e-9,
        "{}",
        toe.translation_m
    );
    assert!(toe.rotation.angle_between(DQuat::IDENTITY) < 1e-9);
    // The ankle is the leg's reach (less the margin) from the hip: the smallest rise.
    let hip = pose.world[h.up_leg[0]].translation_m;
    let ankle = pose.world[h.foot[0]].translation_m;
    let offsets = skeleton.rest_offsets_m();
    let reach = offsets[h.leg[0]].length() + offsets[h.foot[0]].length();
    let d = hip.distance(ankle);
    assert!(
        (d - reach * (1.0 - crate::heel_rise::HEEL_RISE_REACH_MARGIN)).abs() < 1e-9,
        "{d} vs {reach}"
    );
    // A swinging foot rolls by the same rule (so the pose is continuous at lift-off): it
    // rises the same way, whatever the contact says.
    frame.feet[0].contact = FootContact::Swing;
    let swing = pose_from_frame(&skeleton, &frame, &style).unwrap();
    assert_eq!(swing.legs[0], leg);
}

#[test]
fn a_flat_foot_under_the_hip_beyond_the_legs_reach_stands_on_its_ball() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let h = *skeleton.humanoid_joints();
    let style = PoseStyle::default();
    // The CoM 1.5 cm higher than the straight leg reaches (the hips 0.1 m below it): the
    // flat feet right under the hips are out of reach.
    let reach = skeleton.thigh_length_m(0) + skeleton.shin_length_m(0);
    let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
    let hip_y = skeleton.rest_offsets_m()[h.up_leg[0]].y;
    let mut frame = standing_frame(reach + ankle_h - hip_y + 0.015);
    for (s, x) in [(0, 0.1), (1, -0.1)] {
        frame.feet[s].pos_world = DVec3::new(x, 0.0, 0.0);
    }
    for forward_m in [0.0, 0.03, -0.2] {
        for foot in &mut frame.feet {
            foot.pos_world.z = forward_m;
        }
        let pose = pose_from_frame(&skeleton, &frame, &style).unwrap();
        for s in 0..2 {
            let leg = pose.legs[s];
            assert!(
                leg.heel_rise_rad > 0.05 && !leg.clamped,
                "{forward_m}: {leg:?}"
            );
            // The ball within the soft straightening's last 0.07% of the reach of where the
            // flat foot has it (0.1% allowed).
            let flat_ball =
                frame.feet[s].pos_world + DVec3::Z * skeleton.rest_offsets_m()[h.toe_base[s]].z;
            let ball = pose.world[h.toe_base[s]].translation_m;
            assert!(
                ball.distance(flat_ball) < 0.001 * reach,
                "{forward_m}: {ball}"
            );
        }
    }
}

fn knee_angle(skeleton: &Skeleton, pose: &Pose, s: usize) -> f64 {
    let h = skeleton.humanoid_joints();
    let hip = pose.world[h.up_leg[s]].translation_m;
    let knee = pose.world[h.leg[s]].translation_m;
    let ankle = pose.world[h.foot[s]].translation_m;
    let (a, b) = (hip - knee, ankle - knee);
    libm::acos((a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0))
}

#[test]
fn foot_at_nine_tenths_of_the_leg_bends_the_knee_by_the_law_of_cosines() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let (u, l) = (skeleton.thigh_length_m(0), skeleton.shin_length_m(0));
    let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
    // Hip-to-ankle distance 0.9 (u + l), straight below the hip.
    let d = 0.9 * (u + l);
    let frame = standing_frame(d + ankle_h);
    let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
    let expected = libm::acos((u * u + l * l - d * d) / (2.0 * u * l));
    for s in 0..2 {
        assert!(
            (knee_angle(&skeleton, &pose, s) - expected)
                .abs()
                .to_degrees()
                < 0.1
        );
        assert!(
            pose.sole_world_m(&skeleton, s)
                .distance(frame.feet[s].pos_world)
                < 1e-9
        );
        // The knee bends forward (+Z, the character faces +Z).
        assert!(
            pose.world[skeleton.humanoid_joints().leg[s]]
                .translation_m
                .z
                > 0.05
        );
    }
    assert_eq!(pose.ik_clamped_count, 0);
}

#[test]
fn a_shorter_leg_shows_as_a_more_bent_knee() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let tall = pose_from_frame(&skeleton, &standing_frame(1.0), &PoseStyle::default()).unwrap();
    let low = pose_from_frame(&skeleton, &standing_frame(0.8), &PoseStyle::default()).unwrap();
    assert!(knee_angle(&skeleton, &low, 0) < knee_angle(&skeleton, &tall, 0) - 0.3);
}

/// A running frame on a 1 m leg (3 m/s, Froude 0.92: the pose runs): the right foot in stance
/// under its hip with the core's leg at `stance_leg` of its rest length, the left swinging
/// behind and above it.
fn running_frame(stance_leg: f64) -> CharacterFrame {
    let mut frame = standing_frame(stance_leg);
    frame.com_vel_world = DVec3::new(0.0, 0.0, 3.0);
    frame.feet[1].pos_world = DVec3::new(-0.1, 0.0, 0.0);
    frame.feet[1].hip_pos_world = DVec3::new(-0.1, stance_leg, 0.0);
    frame.feet[1].leg_length_m = stance_leg;
    let swing = &mut frame.feet[0];
    swing.contact = FootContact::Swing;
    swing.hip_pos_world = DVec3::new(0.1, stance_leg, 0.0);
    swing.pos_world = DVec3::new(0.1, 0.35, -0.3);
    swing.leg_length_m = swing.pos_world.distance(swing.hip_pos_world);
    frame
}

#[test]
fn a_running_stance_raises_the_pelvis_by_its_share_of_the_compression_with_the_swing_foot() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let style = PoseStyle::default();
    // (The same frame with the core's stance leg at its rest length: no raise.)
    let compressed = running_frame(0.86);
    let mut full = compressed;
    full.feet[1].leg_length_m = 1.0;
    let raised = pose_from_frame(&skeleton, &compressed, &style).unwrap();
    let level = pose_from_frame(&skeleton, &full, &style).unwrap();
    // 0.7 of the eased 0.14 the core's stance leg is short of its rest length (1 m):
    // 0.14^2 / (0.14 + 0.03).
    let expected = stance_raise::RUNNING_HIP_COMPRESSION_SHARE * 0.14 * 0.14 / 0.17;
    let rise = raised.root_translation_world_m - compressed.com_pos_world;
    assert!((rise - DVec3::Y * expected).length() < 1e-12, "{rise}");
    assert_eq!(level.root_translation_world_m, full.com_pos_world);
    // The stance foot stays where the core's contact puts it (under its hip: flat with its
    // sole point on the contact, or with the heel raised about the flat foot's ball), its knee
    // bent less than the core's leg would bend it at the core's hip.
    let h = skeleton.humanoid_joints();
    let contact = compressed.feet[1].pos_world;
    let (got, flat) = if raised.legs[1].heel_rise_rad > 0.0 {
        let ball_m = skeleton.rest_offsets_m()[h.toe_base[1]].z;
        (
            raised.world[h.toe_base[1]].translation_m,
            contact + DVec3::Z * ball_m,
        )
    } else {
        (raised.sole_world_m(&skeleton, 1), contact)
    };
    assert!(got.distance(flat) < 1e-9, "{got} {flat}");
    let (u, l) = (skeleton.thigh_length_m(1), skeleton.shin_length_m(1));
    let ankle_h = -skeleton.sole_offset_foot_local_m(1).y;
    let at_core_hip = 0.86 - ankle_h;
    let core_knee = libm::acos((u * u + l * l - at_core_hip * at_core_hip) / (2.0 * u * l));
    assert!(knee_angle(&skeleton, &raised, 1) > core_knee + 0.2);
    // The swinging foot rises with the pelvis: its knee is the same as under a level pelvis.
    let (a, b) = (
        knee_angle(&skeleton, &raised, 0),
        knee_angle(&skeleton, &level, 0),
    );
    assert!((a - b).abs() < 1e-9, "{a} {b}");
    let ankle_rise = raised.world[h.foot[0]].translation_m - level.world[h.foot[0]].translation_m;
    assert!(
        (ankle_rise - DVec3::Y * expected).length() < 1e-9,
        "{ankle_rise}"
    );
    // Walking takes none of it.
    let mut walking = running_frame(0.86);
    walking.com_vel_world = DVec3::new(0.0, 0.0, 1.0);
    let walked = pose_from_frame(&skeleton, &walking, &style).unwrap();
    assert_eq!(walked.root_translation_world_m, walking.com_pos_world);
}

#[test]
fn a_fall_from_a_running_stance_lets_the_raise_fade_rather_than_drop() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let style = PoseStyle::default();
    let mut history = crate::PoseHistory::new();
    let running = running_frame(0.86);
    let raised = history.pose(&skeleton, &running, &style).unwrap();
    let raise = raised.root_translation_world_m.y - running.com_pos_world.y;
    assert!(raise > 0.05, "{raise}");
    // The next frames are down: the raise fades with its time constant, 0.3 sqrt(L / g).
    let mut down = running;
    down.controller.state = footwork_core::Controller::Falling {
        kind: footwork_core::FallKind::Forward,
    };
    let tau = stance_raise::DOWN_RAISE_FADE_SHARE * (1.0 / footwork_core::GRAVITY_MPS2).sqrt();
    for k in 1..=30 {
        down.time_s = 0.01 * f64::from(k);
        let pose = history.pose(&skeleton, &down, &style).unwrap();
        let left = pose.root_translation_world_m.y - down.com_pos_world.y;
        let expected = raise * libm::exp(-down.time_s / tau);
        assert!((left - expected).abs() < 1e-12, "{k}: {left} {expected}");
    }
    // Posed on its own, a frame that is down takes none.
    let alone = pose_from_frame(&skeleton, &down, &style).unwrap();
    assert_eq!(alone.root_translation_world_m, down.com_pos_world);
}

#[test]
fn out_of_reach_feet_are_clamped_and_counted_without_nan() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let mut frame = standing_frame(3.0);
    // Right ankle target on the right hip joint: zero distance.
    let ankle_h = -skeleton.sole_offset_foot_local_m(1).y;
    frame.feet[1].pos_world = DVec3::new(-0.1, 3.0 - ankle_h, 0.0);
    let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
    assert_eq!(pose.ik_clamped_count, 2);
    assert!(pose.legs[0].clamped && pose.legs[0].reach_error_m > 1.0);
    assert!(pose
        .world
        .iter()
        .all(|t| t.translation_m.is_finite() && t.rotation.is_finite()));
}

#[test]
fn feet_follow_the_surface_normal_and_yaw_and_the_head_stays_level() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let h = *skeleton.humanoid_joints();
    let mut frame = standing_frame(0.97);
    let normal = DVec3::new(0.0, 1.0, -0.2).normalize();
    frame.feet[0].surface_normal = normal;
    frame.feet[0].yaw_rad = 0.3;
    frame.orientation = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(0.2);
    let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
    let foot = pose.world[h.foot[0]].rotation;
    assert!((foot * DVec3::Y).distance(normal) < 1e-9);
    let toe = foot * DVec3::Z;
    assert!(toe.dot(normal).abs() < 1e-9);
    assert!((libm::atan2(toe.x, toe.z) - 0.3).abs() < 0.05);
    let head = pose.world[h.head].rotation;
    assert!((head * DVec3::Y).distance(DVec3::Y) < 1e-9);
    // The pelvis is the body leaned forward about its side axis by the walking lean.
    let lean = crate::gait_blend::WALKING_LEAN_RAD;
    let leaned = frame.orientation * DQuat::from_rotation_x(lean);
    assert!((pose.world[h.hips].rotation * DVec3::Y).distance(leaned * DVec3::Y) < 1e-9);
    let style = PoseStyle {
        trunk_lean_scale: 0.0,
        ..PoseStyle::default()
    };
    let upright = pose_from_frame(&skeleton, &frame, &style).unwrap();
    assert!(
        (upright.world[h.hips].rotation * DVec3::Y).distance(frame.orientation * DVec3::Y) < 1e-9
    );
}

#[test]
fn arms_swing_against_the_legs() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let h = *skeleton.humanoid_joints();
    let mut frame = standing_frame(0.95);
    frame.feet[0].pos_world.z = 0.3; // left foot ahead
    frame.feet[1].pos_world.z = -0.3; // right foot behind
    let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
    let hand_z = |s: usize| pose.world[h.hand[s]].translation_m.z;
    assert!(
        hand_z(1) > 0.05 && hand_z(0) < -0.05,
        "{} {}",
        hand_z(0),
        hand_z(1)
    );
}

#[test]
fn the_default_humanoid_takes_the_unrolled_joint_pass() {
    for leg in [1.0, 0.5, 1.7, 0.83] {
        let plan = Skeleton::humanoid(leg).unwrap().pose_plan().clone();
        assert!(plan.standard);
        // Straight thigh and shin at rest: the knee turns about the rest plane normal, -x.
        assert!(plan
            .legs
            .iter()
            .all(|l| l.same_rest && l.knee_axis_x == Some(-1.0)));
    }
    // Another joint order is posed by the table loop.
    let mut raw = crate::RawSkeleton::humanoid(1.0);
    raw.root.children.reverse();
    assert!(!Skeleton::build(&raw).unwrap().pose_plan().standard);
}

#[test]
fn the_default_style_trigonometry_is_libms_bit_for_bit() {
    let d = PoseStyle::default();
    assert_eq!(arms::DEFAULT_HALF_ABDUCTION.0, d.arm_abduction_rad * 0.5);
    let (x, s, c) = arms::DEFAULT_HALF_ABDUCTION;
    let (ls, lc) = libm::sincos(x);
    assert_eq!((s.to_bits(), c.to_bits()), (ls.to_bits(), lc.to_bits()));
    assert_eq!(arms::style_sincos(x), (ls, lc));
    assert_eq!(arms::style_sincos(0.3), libm::sincos(0.3));
}

#[test]
fn each_non_finite_field_is_named_and_huge_finite_frames_are_no_error() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let style = PoseStyle::default();
    type Spoil = fn(&mut CharacterFrame);
    let cases: [(&str, Spoil); 7] = [
        ("com_pos_world", |f| f.com_pos_world.y = f64::INFINITY),
        ("orientation", |f| f.orientation.w = f64::NAN),
        ("orientation", |f| {
            f.orientation = DQuat::from_xyzw(0.0, 0.0, 0.0, 1e-7)
        }),
        ("heading_rad", |f| f.heading_rad = f64::NEG_INFINITY),
        ("feet.pos_world", |f| f.feet[1].pos_world.z = f64::NAN),
        ("feet.surface_normal", |f| {
            f.feet[0].surface_normal.x = f64::INFINITY
        }),
        ("feet.yaw_rad", |f| f.feet[1].yaw_rad = f64::NAN),
    ];
    for (field, spoil) in cases {
        let mut frame = standing_frame(0.95);
        spoil(&mut frame);
        let mut pose = pose_from_frame(&skeleton, &standing_frame(0.9), &style).unwrap();
        assert_eq!(
            pose_into(&skeleton, &frame, &style, &mut pose),
            Err(PoseError::NonFiniteFrame(field))
        );
        assert!(pose.world.is_empty() && pose.local_rotations.is_empty());
    }
    // A zero orientation is reported before a later non-finite field.
    let mut frame = standing_frame(0.95);
    frame.orientation = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    frame.heading_rad = f64::NAN;
    assert_eq!(
        pose_from_frame(&skeleton, &frame, &style),
        Err(PoseError::NonFiniteFrame("orientation"))
    );
    // Finite numbers whose sum overflows are no error.
    let mut frame = standing_frame(0.95);
    frame.heading_rad = f64::MAX;
    frame.feet[0].yaw_rad = f64::MAX;
    assert!(pose_from_frame(&skeleton, &frame, &style).is_ok());
}

#[test]
fn non_finite_frames_are_errors() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let mut frame = standing_frame(1.0);
    frame.feet[1].pos_world.x = f64::NAN;
    assert_eq!(
        pose_from_frame(&skeleton, &frame, &PoseStyle::default()),
        Err(PoseError::NonFiniteFrame("feet.pos_world"))
    );
}
