//! The pose of a fall, of lying and of getting up (issue 22): in every frame of pushed
//! falls from eight directions, on flat ground and on a 10 degree slope, no joint of the
//! default humanoid is more than 2 cm under the terrain while down (the pose alone); the arms
//! reach the ground ahead of a forward or sideways fall; the weight-bearing hands are where
//! the core put them. Through the exports' path (one `PoseHistory` per run, then
//! `keep_above_terrain`, read back as the exported root position and local rotations), in
//! every frame of the 48 runs of `footwork-core/tests/fall.rs` and of falls on stairs, before,
//! during and after the fall, no joint, heel, toe tip or fingertip is under the terrain, and
//! lying still the parts it rests on are on the ground. `-- --nocapture` prints each run's
//! figures.

use footwork_anim::{keep_above_terrain, pose_from_frame, Pose, PoseHistory, PoseStyle, Skeleton};
use footwork_core::terrain::TerrainPiece;
use footwork_core::*;
use glam::{DQuat, DVec2, DVec3};

/// The tolerance of a joint under the terrain, m (the 2 cm).
const BELOW_TOLERANCE_M: f64 = 0.02;

fn world(terrain: Terrain, start: DVec2, dir_deg: f64) -> World {
    let mut w = World::new(WorldParams {
        terrain,
        ..Default::default()
    })
    .unwrap();
    let params = CharacterParams {
        get_up: true,
        ..Default::default()
    };
    let init = CharacterInit {
        position_xz: start,
        ..Default::default()
    };
    let id = w.add_character(params, init).unwrap();
    let d = dir_deg.to_radians();
    w.add_push(
        id,
        Push {
            force_n: DVec3::new(d.sin(), 0.0, d.cos()) * 4500.0,
            start_s: 1.0,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    w
}

/// What a run's down frames show.
#[derive(Debug, Default)]
struct Seen {
    /// Falling forward or sideways, at the first frame lying: the wrists' height over the
    /// terrain and how far ahead of the shoulders along the fall they are, m (the lower, the
    /// worse).
    reach_at_impact: Option<(f64, f64)>,
    /// The farthest a weight-bearing hand's wrist is from over its contact, m.
    worst_loaded_hand_m: f64,
}

/// The deepest joint under the terrain over a run's frames while down (m, with the joint's
/// name and the time), and how many frames it was down.
fn worst_joint_below(
    w: &mut World,
    skeleton: &Skeleton,
    seconds: f64,
) -> (f64, String, f64, u32, Seen) {
    let style = PoseStyle::default();
    let mut worst = (f64::NEG_INFINITY, String::new(), 0.0);
    let mut down_frames = 0;
    let mut seen = Seen::default();
    let mut was_falling = None;
    let h = *skeleton.humanoid_joints();
    for _ in 0..(seconds / 0.01) as usize {
        w.step().unwrap();
        let f = w.frame(0).unwrap();
        // The frames while down: the walking pose before the fall is `pose.rs`'s own.
        if !f.controller.state.is_down() {
            continue;
        }
        down_frames += 1;
        let pose = pose_from_frame(skeleton, &f, &style).unwrap();
        let c = &f.controller;
        if let Controller::Falling { kind } = c.state {
            was_falling = Some((kind, w.state(0).unwrap().fall.direction));
        }
        if let (Controller::Lying { .. }, Some((kind, d))) = (c.state, was_falling) {
            if !matches!(kind, FallKind::Backward | FallKind::Sit) && seen.reach_at_impact.is_none()
            {
                let mut low = (f64::INFINITY, f64::INFINITY);
                for s in 0..2 {
                    let wrist = pose.world[h.hand[s]].translation_m;
                    let shoulder = pose.world[h.arm[s]].translation_m;
                    low.0 = low.0.min(wrist.y - w.terrain().height(wrist.x, wrist.z));
                    low.1 = low.1.min((wrist - shoulder).dot(d));
                }
                seen.reach_at_impact = Some(low);
            }
        }
        for s in 0..2 {
            if c.hands_loaded[s] {
                let over = c.hands_world[s] + DVec3::Y * 0.04;
                let off = pose.world[h.hand[s]].translation_m.distance(over);
                seen.worst_loaded_hand_m = seen.worst_loaded_hand_m.max(off);
            }
        }
        for (j, t) in pose.world.iter().enumerate() {
            let p = t.translation_m;
            let below = w.terrain().height(p.x, p.z) - p.y;
            if below > worst.0 {
                worst = (below, skeleton.names()[j].clone(), w.time_s());
            }
        }
    }
    (worst.0, worst.1, worst.2, down_frames, seen)
}

#[test]
fn no_joint_is_under_the_terrain_in_any_frame_of_a_fall_and_a_get_up() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    for (name, terrain, start) in [
        ("flat", Terrain::flat(), DVec2::ZERO),
        ("slope", slope(), DVec2::new(0.0, 6.0)),
    ] {
        for k in 0..8 {
            let dir = 45.0 * k as f64;
            let mut w = world(terrain.clone(), start, dir);
            let (below, joint, t, down, seen) = worst_joint_below(&mut w, &skeleton, 9.0);
            println!("{name} {dir:5.0} deg: deepest {joint} {below:+.3} m at {t:.2} s ({down} frames down) {seen:?}");
            assert!(down > 300, "{name} {dir}: {down} frames down");
            // Forward and sideways the hands are on the ground ahead of the shoulders when
            // the body lands (a hand's radius over it, at least 15 cm ahead).
            if let Some((height, ahead)) = seen.reach_at_impact {
                assert!(height <= 0.06 && ahead >= 0.15, "{name} {dir}: {seen:?}");
            }
            // A weight-bearing hand's wrist is over its contact (the arm reaches it).
            assert!(seen.worst_loaded_hand_m <= 0.01, "{name} {dir}: {seen:?}");
            assert!(
                below <= BELOW_TOLERANCE_M,
                "{name} {dir} deg: {joint} {below:.3} m under the terrain at {t:.2} s"
            );
        }
    }
}

/// How far an exported point may be under the terrain, m: `keep_above_terrain` puts what
/// was under exactly onto it, so only rounding is left (measured: under 0.1 mm); 1 mm, far
/// under the 2 cm and the 5 mm a viewer would see.
const EXPORTED_BELOW_TOLERANCE_M: f64 = 0.001;

/// How far above the ground a part that a lying body rests on may be, m (the 2 cm:
/// "none floating above it that would be resting on it"), and how far its lowest point (a
/// joint's centre less its display radius) may press into it (the issue's "no joint more
/// than 2 cm below the terrain", for the part's surface).
const RESTING_GAP_TOLERANCE_M: f64 = 0.02;

/// Lying still: this long after coming to rest, s (the core's settle takes 0.3 s).
const SETTLED_AFTER_S: f64 = 0.35;

fn slope() -> Terrain {
    Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Ramp {
                start_xz: DVec2::ZERO,
                heading_rad: 0.0,
                angle_rad: 10.0_f64.to_radians(),
                up_length_m: 30.0,
                top_length_m: 1.0,
                down_length_m: 30.0,
            },
        ],
    }
}

fn stairs() -> Terrain {
    Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Stairs {
                start_xz: DVec2::new(0.0, 2.0),
                heading_rad: 0.0,
                rise_m: 0.15,
                run_m: 0.3,
                steps_up: 5,
                top_length_m: 1.0,
                steps_down: 5,
            },
        ],
    }
}

/// One run of `footwork-core/tests/fall.rs`: a character on `terrain` at `start`, standing
/// or walking a path 14 m along +Z at `walk_mps`, pushed at 2 s in direction `dir_deg` (from
/// +Z towards +X) with `impulse_n_s` over 0.1 s.
struct Run {
    label: String,
    terrain: Terrain,
    start: DVec2,
    walk_mps: f64,
    dir_deg: f64,
    impulse_n_s: f64,
    /// Flat ground or the slope (the resting parts are checked there).
    planar: bool,
}

impl Run {
    fn world(&self) -> World {
        let mut w = World::new(WorldParams {
            terrain: self.terrain.clone(),
            ..Default::default()
        })
        .unwrap();
        let params = CharacterParams {
            get_up: true,
            ..Default::default()
        };
        let init = CharacterInit {
            position_xz: self.start,
            ..Default::default()
        };
        let id = w.add_character(params, init).unwrap();
        if self.walk_mps > 0.0 {
            let goal = DVec3::new(self.start.x, 0.0, self.start.y + 14.0);
            w.set_command(
                id,
                Command::Path {
                    waypoints: vec![goal],
                    speed_mps: self.walk_mps,
                    goal_radius_m: 0.3,
                },
            )
            .unwrap();
        }
        let d = self.dir_deg.to_radians();
        w.add_push(
            id,
            Push {
                force_n: DVec3::new(d.sin(), 0.0, d.cos()) * (self.impulse_n_s / 0.1),
                start_s: 2.0,
                duration_s: 0.1,
                point_body_m: DVec3::ZERO,
            },
        )
        .unwrap();
        w
    }

    fn seconds(&self) -> f64 {
        if self.walk_mps > 0.0 {
            30.0
        } else {
            16.0
        }
    }
}

/// The 48 runs of `footwork-core/tests/fall.rs` (flat: standing at 450 and 700 N s, walking
/// at 1.3 m/s at 700 and 1000 N s; the slope: standing at 450, walking at 700; 8 directions
/// each), then the 8 standing falls on its stairs.
fn runs() -> Vec<Run> {
    let mut runs = Vec::new();
    let mut add = |name: &str, terrain: &Terrain, start: DVec2, walk_mps: f64, impulse_n_s: f64| {
        for k in 0..8 {
            let dir_deg = 45.0 * k as f64;
            runs.push(Run {
                label: format!("{name} walk {walk_mps} push {impulse_n_s} N s {dir_deg} deg"),
                terrain: terrain.clone(),
                start,
                walk_mps,
                dir_deg,
                impulse_n_s,
                planar: name != "stairs",
            });
        }
    };
    for (walk, impulse) in [(0.0, 450.0), (0.0, 700.0), (1.3, 700.0), (1.3, 1000.0)] {
        add("flat", &Terrain::flat(), DVec2::ZERO, walk, impulse);
    }
    for (walk, impulse) in [(0.0, 450.0), (1.3, 700.0)] {
        add("slope", &slope(), DVec2::new(0.0, 6.0), walk, impulse);
    }
    add("stairs", &stairs(), DVec2::new(0.0, 2.75), 0.0, 450.0);
    runs
}

/// The exported pose read back: every joint's position from the root position and the local
/// rotations (what the BVH and glTF files carry), with the feet's heels and toe tips and the
/// hands' fingertips, named.
fn exported_points(skeleton: &Skeleton, pose: &Pose) -> Vec<(String, DVec3)> {
    let n = skeleton.joint_count();
    let (mut rot, mut pos) = (vec![DQuat::IDENTITY; n], vec![DVec3::ZERO; n]);
    for j in 0..n {
        match skeleton.parents()[j] {
            None => {
                rot[j] = pose.local_rotations[j];
                pos[j] = pose.root_translation_world_m;
            }
            Some(p) => {
                rot[j] = rot[p] * pose.local_rotations[j];
                pos[j] = pos[p] + rot[p] * skeleton.rest_offsets_m()[j];
            }
        }
    }
    let h = skeleton.humanoid_joints();
    let mut points: Vec<(String, DVec3)> = (0..n)
        .map(|j| (skeleton.names()[j].clone(), pos[j]))
        .collect();
    for s in 0..2 {
        let (foot, toe, hand) = (h.foot[s], h.toe_base[s], h.hand[s]);
        let side = ["Left", "Right"][s];
        points.push((
            format!("{side}Heel"),
            pos[foot] + rot[foot] * skeleton.heel_offset_foot_local_m(s),
        ));
        for (j, name) in [(toe, "ToeTip"), (hand, "Fingertips")] {
            let tip = skeleton.end_sites_m()[j].unwrap();
            points.push((format!("{side}{name}"), pos[j] + rot[j] * tip));
        }
    }
    points
}

/// The parts a body lying as `lying` rests on, and how far above the ground each one's lowest
/// point is. A person lying still is held up by what a mattress would print: face down the
/// chest, the pelvis (the front of the hips), the knees, the forearms and hands (the hands
/// beside the shoulders, the elbows out on the floor) and the toes (the feet stretched, the
/// toe tips down); face up the back of the head, the back and the pelvis (the chest and the
/// hips), the heels and the elbows and hands; on a side the lower shoulder, hip, knee and
/// ankle (the upper leg lies on the lower one, the hands where the core put them); sitting the
/// pelvis, the heels and the hands behind it. A joint's lowest point is its centre less its
/// display radius; the head's, the lower of its joint's and its top's (the end site) less
/// its radius, the box lying along the ground; a heel or a toe tip is the point itself.
fn resting_gaps(
    skeleton: &Skeleton,
    pose: &Pose,
    lying: LyingPose,
    terrain: &Terrain,
) -> Vec<(String, f64)> {
    let h = skeleton.humanoid_joints();
    let ground = |p: DVec3| p.y - terrain.height(p.x, p.z);
    let joint = |j: usize| {
        let p = pose.world[j].translation_m;
        (
            skeleton.names()[j].clone(),
            ground(p) - skeleton.display_radii_m()[j],
        )
    };
    let head = || {
        let t = pose.world[h.head];
        let top = t.translation_m + t.rotation * skeleton.end_sites_m()[h.head].unwrap();
        let r = skeleton.display_radii_m()[h.head];
        let low = ground(t.translation_m).min(ground(top)) - r;
        ("Head".to_string(), low)
    };
    let heel = |s: usize| {
        let foot = pose.world[h.foot[s]];
        let p = foot.translation_m + foot.rotation * skeleton.heel_offset_foot_local_m(s);
        (format!("{}Heel", ["Left", "Right"][s]), ground(p))
    };
    let toe_tip = |s: usize| {
        let toe = pose.world[h.toe_base[s]];
        let p = toe.translation_m + toe.rotation * skeleton.end_sites_m()[h.toe_base[s]].unwrap();
        (format!("{}ToeTip", ["Left", "Right"][s]), ground(p))
    };
    let mut gaps = Vec::new();
    match lying {
        LyingPose::FaceDown => {
            gaps.extend([h.chest, h.hips].map(joint));
            for s in 0..2 {
                gaps.extend([h.leg[s], h.fore_arm[s], h.hand[s]].map(joint));
                gaps.push(toe_tip(s));
            }
        }
        LyingPose::FaceUp => {
            gaps.push(head());
            gaps.extend([h.chest, h.hips].map(joint));
            for s in 0..2 {
                gaps.extend([h.fore_arm[s], h.hand[s]].map(joint));
                gaps.push(heel(s));
            }
        }
        LyingPose::OnSide { side } => {
            let s = side.index();
            gaps.extend([h.arm[s], h.up_leg[s], h.leg[s], h.foot[s]].map(joint));
            gaps.extend([h.hand[0], h.hand[1]].map(joint));
        }
        LyingPose::Sitting => {
            gaps.push(joint(h.hips));
            for s in 0..2 {
                gaps.push(joint(h.hand[s]));
                gaps.push(heel(s));
            }
        }
    }
    gaps
}

/// What one run's exported frames show.
#[derive(Debug, Default)]
struct Exported {
    /// The deepest point under the terrain (m, point, time), from each part of the run:
    /// before the fall, falling, lying, getting up, after.
    deepest: [(f64, String, f64); 5],
    /// The same without `keep_above_terrain` (the pose alone), m.
    deepest_unclamped_m: f64,
    /// The farthest a resting part is above the ground lying still (m, part, pose).
    worst_rest_gap: (f64, String, String),
    /// The farthest a resting part's lowest point is pressed into the ground lying still
    /// (m, part, pose).
    worst_rest_sink: (f64, String, String),
    /// Each lying pose's resting parts: the least and the most gap seen, m.
    rest_range: std::collections::BTreeMap<(String, String), (f64, f64)>,
    /// Frames posed lying still.
    settled_frames: u32,
    /// Frames lying still face down with the knees crossed (the left one not left of the
    /// right one across the body).
    crossed_knee_frames: u32,
    /// The largest distance between the world pose and the exported one read back, m.
    worst_world_vs_exported_m: f64,
}

fn export_run(run: &Run, skeleton: &Skeleton) -> Exported {
    let style = PoseStyle::default();
    let mut w = run.world();
    let mut history = PoseHistory::new();
    let mut pose = Pose::default();
    let mut seen = Exported {
        deepest: std::array::from_fn(|_| (f64::NEG_INFINITY, String::new(), 0.0)),
        deepest_unclamped_m: f64::NEG_INFINITY,
        worst_rest_gap: (f64::NEG_INFINITY, String::new(), String::new()),
        worst_rest_sink: (f64::NEG_INFINITY, String::new(), String::new()),
        ..Default::default()
    };
    let mut lying_since = None;
    for _ in 0..(run.seconds() / 0.01).round() as usize {
        w.step().unwrap();
        let f = w.frame(0).unwrap();
        history.pose_into(skeleton, &f, &style, &mut pose).unwrap();
        let terrain = w.terrain();
        for (_, p) in exported_points(skeleton, &pose) {
            seen.deepest_unclamped_m = seen.deepest_unclamped_m.max(terrain.height(p.x, p.z) - p.y);
        }
        keep_above_terrain(skeleton, terrain, &mut pose);
        let part = match f.controller.state {
            Controller::Falling { .. } => 1,
            Controller::Lying { .. } => 2,
            Controller::GettingUp { .. } => 3,
            _ if f.fall_time_s.is_some() => 4,
            _ => 0,
        };
        let points = exported_points(skeleton, &pose);
        for (j, t) in pose.world.iter().enumerate() {
            let off = t.translation_m.distance(points[j].1);
            seen.worst_world_vs_exported_m = seen.worst_world_vs_exported_m.max(off);
        }
        for (name, p) in points {
            let below = terrain.height(p.x, p.z) - p.y;
            if below > seen.deepest[part].0 {
                seen.deepest[part] = (below, name, f.time_s);
            }
        }
        match f.controller.state {
            // On planar ground (across stairs' treads a part may lie over a lower one).
            Controller::Lying { pose: lying } if run.planar => {
                let since = *lying_since.get_or_insert(f.time_s);
                if f.time_s - since >= SETTLED_AFTER_S {
                    seen.settled_frames += 1;
                    let h = skeleton.humanoid_joints();
                    let across = f.orientation * DVec3::X;
                    let knees = [h.leg[0], h.leg[1]].map(|j| pose.world[j].translation_m);
                    if lying == LyingPose::FaceDown && (knees[0] - knees[1]).dot(across) <= 0.0 {
                        seen.crossed_knee_frames += 1;
                    }
                    let pose_name = format!("{lying:?}");
                    for (name, gap) in resting_gaps(skeleton, &pose, lying, terrain) {
                        if gap > seen.worst_rest_gap.0 {
                            seen.worst_rest_gap = (gap, name.clone(), pose_name.clone());
                        }
                        if -gap > seen.worst_rest_sink.0 {
                            seen.worst_rest_sink = (-gap, name.clone(), pose_name.clone());
                        }
                        let range = seen
                            .rest_range
                            .entry((pose_name.clone(), name))
                            .or_insert((f64::INFINITY, f64::NEG_INFINITY));
                        *range = (range.0.min(gap), range.1.max(gap));
                    }
                }
            }
            _ => lying_since = None,
        }
    }
    seen
}

#[test]
fn every_exported_frame_keeps_the_body_over_the_terrain_and_lying_on_it() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let parts = ["before", "falling", "lying", "getting up", "after"];
    let mut worst_unclamped = f64::NEG_INFINITY;
    let mut rest_range = std::collections::BTreeMap::new();
    let mut failures = Vec::new();
    for run in runs() {
        let seen = export_run(&run, &skeleton);
        worst_unclamped = worst_unclamped.max(seen.deepest_unclamped_m);
        for (key, (low, high)) in &seen.rest_range {
            let range = rest_range
                .entry(key.clone())
                .or_insert((f64::INFINITY, f64::NEG_INFINITY));
            *range = (range.0.min(*low), range.1.max(*high));
        }
        let deepest: Vec<String> = seen
            .deepest
            .iter()
            .zip(parts)
            .map(|((d, name, t), part)| format!("{part} {d:+.4} m {name} at {t:.2} s"))
            .collect();
        let rest = if run.planar {
            format!(
                "resting gap {:.3} m ({} of {})",
                seen.worst_rest_gap.0, seen.worst_rest_gap.1, seen.worst_rest_gap.2
            )
        } else {
            "resting parts not checked".to_string()
        };
        println!(
            "{:>36}: {}; unclamped {:+.3} m; {rest}",
            run.label,
            deepest.join(", "),
            seen.deepest_unclamped_m,
        );
        for ((depth, name, t), part) in seen.deepest.iter().zip(parts) {
            assert!(
                *depth <= EXPORTED_BELOW_TOLERANCE_M,
                "{}: {part}, {name} {depth:.4} m under the terrain at {t:.2} s",
                run.label
            );
        }
        assert!(
            seen.worst_world_vs_exported_m <= 1e-9,
            "{}: the exported pose is {:.2e} m off the world pose",
            run.label,
            seen.worst_world_vs_exported_m
        );
        assert!(
            !run.planar || seen.settled_frames > 30,
            "{}: {seen:?}",
            run.label
        );
        assert_eq!(seen.crossed_knee_frames, 0, "{}: knees crossed", run.label);
        if seen.worst_rest_gap.0 > RESTING_GAP_TOLERANCE_M {
            failures.push(format!(
                "{}: lying {}, its {} is {:.3} m above the ground",
                run.label, seen.worst_rest_gap.2, seen.worst_rest_gap.1, seen.worst_rest_gap.0
            ));
        }
        if seen.worst_rest_sink.0 > RESTING_GAP_TOLERANCE_M {
            failures.push(format!(
                "{}: lying {}, its {} is {:.3} m into the ground",
                run.label, seen.worst_rest_sink.2, seen.worst_rest_sink.1, seen.worst_rest_sink.0
            ));
        }
    }
    // Each lying pose's resting parts over all the runs: the least and the most gap.
    for ((lying, part), (low, high)) in &rest_range {
        println!("lying {lying:>14} {part:>14}: gap {low:+.3} to {high:+.3} m");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The pass is doing the work: the pose alone goes under the terrain in these runs.
    println!("deepest without keep_above_terrain: {worst_unclamped:.3} m");
    assert!(worst_unclamped > 0.01, "{worst_unclamped}");
}

/// A standing frame's pose, on flat ground, untouched; on ground raised under it, every
/// point lifted onto the ground with the bones' lengths kept.
#[test]
fn keep_above_terrain_leaves_a_clear_pose_and_lifts_what_is_under() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let style = PoseStyle::default();
    let mut w = World::new(WorldParams::default()).unwrap();
    w.add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    w.step().unwrap();
    let frame = w.frame(0).unwrap();
    let pose = pose_from_frame(&skeleton, &frame, &style).unwrap();
    let mut clamped = pose.clone();
    keep_above_terrain(&skeleton, &Terrain::flat(), &mut clamped);
    assert_eq!(clamped, pose, "a pose over the terrain is left as it was");
    // Ground 3 cm higher: the feet's soles are 3 cm under it.
    for raised_m in [0.03, 0.08] {
        let terrain = Terrain {
            pieces: vec![TerrainPiece::Flat { height_m: raised_m }],
        };
        let mut lifted = pose.clone();
        keep_above_terrain(&skeleton, &terrain, &mut lifted);
        let before = exported_points(&skeleton, &pose);
        let after = exported_points(&skeleton, &lifted);
        let lowest =
            |ps: &[(String, DVec3)]| ps.iter().map(|p| p.1.y).fold(f64::INFINITY, f64::min);
        assert!(lowest(&before) < raised_m - 0.02);
        assert!(
            lowest(&after) >= raised_m - 1e-9,
            "{raised_m}: {}",
            lowest(&after)
        );
        // The trunk is where it was: only the legs gave way.
        let h = skeleton.humanoid_joints();
        assert_eq!(lifted.world[h.chest], pose.world[h.chest]);
        for (j, t) in lifted.world.iter().enumerate() {
            assert!(t.translation_m.distance(after[j].1) <= 1e-9, "{j}");
        }
    }
}

/// Sitting (reached as in `footwork-core/tests/fall.rs`: pushed forward, then knocked back
/// while pushing up onto the hands and knees), flat and on the slope: lying still, the
/// pelvis, the heels and the hands are on the ground (within 2 cm above or into it), and
/// through the exports' path nothing is under it.
#[test]
fn sitting_it_rests_on_the_pelvis_the_heels_and_the_hands() {
    let skeleton = Skeleton::humanoid(1.0).unwrap();
    let style = PoseStyle::default();
    for (name, terrain, start) in [
        ("flat", Terrain::flat(), DVec2::ZERO),
        ("slope", slope(), DVec2::new(0.0, 6.0)),
    ] {
        let run = Run {
            label: name.to_string(),
            terrain,
            start,
            walk_mps: 0.0,
            dir_deg: 0.0,
            impulse_n_s: 450.0,
            planar: true,
        };
        let mut w = run.world();
        let mut history = PoseHistory::new();
        let mut pose = Pose::default();
        let (mut knocked, mut settled_frames) = (false, 0);
        let (mut worst_gap, mut worst_under) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let mut lying_since = None;
        for _ in 0..1200 {
            w.step().unwrap();
            let s = w.state(0).unwrap();
            if let (false, Controller::GettingUp { stage, .. }) = (knocked, s.controller) {
                if stage == GetUpStage::PushUp && s.fall.phase > 0.5 {
                    // 3000 N for 0.1 s back, against the way it faces getting up.
                    let t = w.time_s();
                    let push = Push {
                        force_n: -s.fall.place_forward * 3000.0,
                        start_s: t,
                        duration_s: 0.1,
                        point_body_m: DVec3::ZERO,
                    };
                    w.add_push(0, push).unwrap();
                    knocked = true;
                }
            }
            let f = w.frame(0).unwrap();
            history.pose_into(&skeleton, &f, &style, &mut pose).unwrap();
            let terrain = w.terrain();
            keep_above_terrain(&skeleton, terrain, &mut pose);
            for (_, p) in exported_points(&skeleton, &pose) {
                worst_under = worst_under.max(terrain.height(p.x, p.z) - p.y);
            }
            match f.controller.state {
                Controller::Lying {
                    pose: LyingPose::Sitting,
                } => {
                    let since = *lying_since.get_or_insert(f.time_s);
                    if f.time_s - since >= SETTLED_AFTER_S {
                        settled_frames += 1;
                        for (part, gap) in
                            resting_gaps(&skeleton, &pose, LyingPose::Sitting, terrain)
                        {
                            worst_gap = worst_gap.max(gap.abs());
                            assert!(
                                gap.abs() <= RESTING_GAP_TOLERANCE_M,
                                "{name}: sitting, its {part} is {gap:+.3} m off the ground"
                            );
                        }
                    }
                }
                _ => lying_since = None,
            }
        }
        println!("{name} sitting: {settled_frames} frames still, resting parts within {worst_gap:.3} m of the ground, deepest exported point {worst_under:+.4} m");
        assert!(knocked && settled_frames > 30, "{name}: {settled_frames}");
        assert!(
            worst_under <= EXPORTED_BELOW_TOLERANCE_M,
            "{name}: {worst_under}"
        );
    }
}
