//! The pose of a fall, of lying and of getting up (issue 22): in every frame of pushed
//! falls from eight directions, on flat ground and on a 10 degree slope, no joint of the
//! default humanoid is more than 2 cm under the terrain while down; the arms reach the
//! ground ahead of a forward or sideways fall; the weight-bearing hands are where the core
//! put them. `-- --nocapture` prints each run's figures.

use footwork_anim::{pose_from_frame, PoseStyle, Skeleton};
use footwork_core::terrain::TerrainPiece;
use footwork_core::*;
use glam::{DVec2, DVec3};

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
    let slope = Terrain {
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
    };
    for (name, terrain, start) in [
        ("flat", Terrain::flat(), DVec2::ZERO),
        ("slope", slope, DVec2::new(0.0, 6.0)),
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
