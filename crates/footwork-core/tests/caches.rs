//! The step's caches are a workspace, not state: rebuilding them from the state at any step
//! changes no bit of any later result. Each scene runs three times in lockstep, never
//! cleared, cleared before every step, and cleared before every seventh; after every step
//! the character states must print the same (`{:?}` of an f64 is its shortest round-trip
//! decimal, so equal text is equal bits, signed zeros included) and the world digests agree.

mod support;

use footwork_core::*;
use glam::DVec3;
use support::scenes::{bridge_world, cross_bridge, stairs_terrain, walk_along_z};

/// A world with one character of `params` under `command`, on `terrain`.
fn scene(terrain: Terrain, params: CharacterParams, command: Command) -> World {
    let mut w = World::new(WorldParams {
        terrain,
        ..Default::default()
    })
    .unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, command).unwrap();
    w
}

fn bridge() -> World {
    let (mut w, far) = bridge_world();
    let id = w
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    w.set_random_pushes(
        id,
        RandomPushes {
            seed: 5,
            start_s: 0.5,
            end_s: 10.0,
            min_interval_s: 0.7,
            max_interval_s: 1.5,
            min_force_n: 300.0,
            max_force_n: 1000.0,
        },
    )
    .unwrap();
    w.set_command(id, cross_bridge(far)).unwrap();
    w
}

/// Steps the three copies of `w` in lockstep for `steps` steps and checks they agree.
fn check_lockstep(label: &str, w: World, steps: u64) {
    let mut never = w.clone();
    let mut always = w.clone();
    let mut sometimes = w;
    for i in 0..steps {
        always.clear_caches();
        if i % 7 == 3 {
            sometimes.clear_caches();
        }
        let results = [never.step(), always.step(), sometimes.step()];
        assert!(
            results.iter().all(|r| r.is_ok()),
            "{label}: step {i}: {results:?}"
        );
        let want = format!("{:?}", never.characters()[0].state);
        for (name, other) in [("every step", &always), ("every 7th", &sometimes)] {
            let got = format!("{:?}", other.characters()[0].state);
            assert_eq!(
                got, want,
                "{label}: caches cleared {name}: the state differs after step {i}"
            );
            assert_eq!(
                world_digest(other),
                world_digest(&never),
                "{label}: step {i}"
            );
        }
    }
    // The scene did something worth checking: the character took steps.
    assert!(
        never.characters()[0].state.steps >= 2,
        "{label}: only {} steps taken",
        never.characters()[0].state.steps
    );
}

#[test]
fn clearing_the_caches_changes_no_bit_walking_turning_and_pushed() {
    let d = CharacterParams::default();
    check_lockstep(
        "walk",
        scene(Terrain::flat(), d.clone(), walk_along_z(1.2)),
        900,
    );
    let path = Command::Path {
        waypoints: vec![
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::new(2.0, 0.0, 3.0),
            DVec3::new(1.0, 0.0, -1.0),
        ],
        speed_mps: 1.0,
        goal_radius_m: 0.3,
    };
    check_lockstep(
        "path with turns",
        scene(Terrain::flat(), d.clone(), path),
        1500,
    );
    let mut pushed = scene(Terrain::flat(), d, Command::Stand);
    pushed
        .add_push(
            0,
            Push {
                force_n: DVec3::new(500.0, 0.0, 250.0),
                start_s: 0.5,
                duration_s: 0.15,
                point_body_m: DVec3::new(0.0, 0.2, 0.0),
            },
        )
        .unwrap();
    check_lockstep("pushed while standing", pushed, 600);
}

#[test]
fn clearing_the_caches_changes_no_bit_on_other_bodies_and_legs() {
    let point = CharacterParams {
        oriented_body: false,
        ..Default::default()
    };
    check_lockstep(
        "point mass",
        scene(Terrain::flat(), point, walk_along_z(1.0)),
        600,
    );
    let spring = CharacterParams {
        leg_model: LegModel::SpringDamper {
            frequency_hz: 3.0,
            damping_ratio: 0.3,
        },
        ..Default::default()
    };
    check_lockstep(
        "spring legs",
        scene(Terrain::flat(), spring, walk_along_z(1.0)),
        600,
    );
}

#[test]
fn clearing_the_caches_changes_no_bit_on_stairs_and_the_bridge() {
    let d = CharacterParams::default();
    check_lockstep(
        "stairs",
        scene(stairs_terrain(), d, walk_along_z(0.8)),
        1500,
    );
    check_lockstep("bridge", bridge(), 1200);
}
