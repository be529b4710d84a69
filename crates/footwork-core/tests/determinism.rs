//! Determinism as a tested contract (after Box2D's `test_determinism.c`): a golden digest of
//! the state after N steps of fixed scenes, the same on 1 thread and on many.
//!
//! When a deliberate change of the model moves these digests, re-run with `--nocapture`,
//! check the scenes still behave (tests/model.rs) and paste the new values.

mod support;

use footwork_core::*;
use glam::{DVec2, DVec3};
use support::scenes::{bridge_world, cross_bridge, walk_along_z};

fn walking(world: &mut World, n: usize, speed: f64) {
    for i in 0..n {
        let x = (i % 10) as f64 * 1.5;
        let z = (i / 10) as f64 * 2.0;
        let id = world
            .add_character(
                CharacterParams::default(),
                CharacterInit {
                    position_xz: DVec2::new(x, z),
                    ..Default::default()
                },
            )
            .unwrap();
        world.set_command(id, walk_along_z(speed)).unwrap();
    }
}

fn walk_scene() -> World {
    let mut w = World::new(WorldParams::default()).unwrap();
    walking(&mut w, 1, 1.0);
    w
}

fn bridge_scene() -> World {
    let (mut w, far) = bridge_world();
    let id = w
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    w.set_random_pushes(
        id,
        RandomPushes {
            seed: 11,
            start_s: 0.5,
            end_s: 10.0,
            min_interval_s: 0.7,
            max_interval_s: 1.5,
            min_force_n: 300.0,
            max_force_n: 1200.0,
        },
    )
    .unwrap();
    w.set_command(id, cross_bridge(far)).unwrap();
    w
}

fn crowd_scene() -> World {
    let mut w = World::new(WorldParams::default()).unwrap();
    walking(&mut w, 200, 1.0);
    w
}

/// Walking at 1.2 m/s, running at 3 m/s (Froude 0.92 for the default 1 m leg) from 1 s,
/// walking again from 4 s, for 7 s in all: the running controller's start, cycle and hand
/// over, on the leg model `leg_model` (the other scenes are rigid-legged walks).
fn walk_run_walk_digest(leg_model: LegModel) -> u64 {
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w
        .add_character(
            CharacterParams {
                leg_model,
                ..Default::default()
            },
            CharacterInit::default(),
        )
        .unwrap();
    for (speed, steps) in [(1.2, 100), (3.0, 300), (1.2, 300)] {
        w.set_command(id, walk_along_z(speed)).unwrap();
        w.step_n(steps).unwrap();
    }
    world_digest(&w)
}

fn spring_legs() -> LegModel {
    LegModel::SpringDamper {
        frequency_hz: 3.0,
        damping_ratio: 0.6,
    }
}

fn digest_after(mut w: World, steps: u64) -> u64 {
    w.step_n(steps).unwrap();
    world_digest(&w)
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn golden_digests_of_fixed_scenes() {
    let got = [
        ("walk", digest_after(walk_scene(), 1000)),
        ("bridge", digest_after(bridge_scene(), 1000)),
        ("crowd", digest_after(crowd_scene(), 300)),
        (
            "walk-run-walk, impulse legs",
            walk_run_walk_digest(CharacterParams::default().leg_model),
        ),
        (
            "walk-run-walk, spring legs",
            walk_run_walk_digest(spring_legs()),
        ),
    ];
    for (name, d) in got {
        println!("{name}: {d:#018x}");
    }
    let golden = [
        ("walk", GOLDEN_WALK),
        ("bridge", GOLDEN_BRIDGE),
        ("crowd", GOLDEN_CROWD),
        ("walk-run-walk, impulse legs", GOLDEN_RUN_IMPULSE),
        ("walk-run-walk, spring legs", GOLDEN_RUN_SPRING),
    ];
    for ((name, d), (_, g)) in got.iter().zip(golden) {
        assert_eq!(*d, g, "{name}: digest {d:#018x}, golden {g:#018x}");
    }
}

#[test]
fn one_thread_and_many_threads_give_the_same_bits() {
    let one = in_pool(1, || digest_after(crowd_scene(), 200));
    let many = in_pool(4, || digest_after(crowd_scene(), 200));
    assert_eq!(one, many);
}

#[test]
fn the_same_scene_twice_gives_the_same_bits() {
    assert_eq!(
        digest_after(bridge_scene(), 500),
        digest_after(bridge_scene(), 500)
    );
}

#[test]
fn setting_the_body_velocity_it_already_has_changes_no_bit() {
    // The step keeps memos of its own last results (the body frame, the rotation's
    // gyroscopic term); a host that writes the state back unchanged must not change the run.
    let mut plain = bridge_scene();
    let mut touched = bridge_scene();
    for k in 0..500 {
        plain.step().unwrap();
        touched.step().unwrap();
        if k % 7 == 0 {
            let b = touched.state(0).unwrap().body;
            touched.set_body_velocity(0, b.vel, b.ang_vel).unwrap();
        }
    }
    assert_eq!(world_digest(&plain), world_digest(&touched));
    // And a change of the angular velocity is a change of the run.
    let b = touched.state(0).unwrap().body;
    touched
        .set_body_velocity(0, b.vel, b.ang_vel + DVec3::new(0.0, 0.1, 0.0))
        .unwrap();
    plain.step().unwrap();
    touched.step().unwrap();
    assert_ne!(world_digest(&plain), world_digest(&touched));
}

const GOLDEN_WALK: u64 = 0xb2fe_bae6_7802_a9a8;
const GOLDEN_BRIDGE: u64 = 0x2469_9253_2101_e3ee;
const GOLDEN_CROWD: u64 = 0x2918_fd60_fed2_70b0;
const GOLDEN_RUN_IMPULSE: u64 = 0x90c0_7b80_e2d5_cc27;
const GOLDEN_RUN_SPRING: u64 = 0x6b8a_66df_c346_5318;
