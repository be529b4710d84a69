//! The same scenario exported twice gives identical bytes in every format.

use footwork_anim::{record_steps, to_bvh, to_csv, to_glb, BvhOptions, WorldGeometry};
use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{BridgeParams, CharacterInit, CharacterParams, Command, World, WorldParams};

/// A walk onto the bridge (planks animate too), exported as (BVH, GLB, CSV).
fn export_bridge_walk() -> (String, Vec<u8>, String) {
    // Over a ravine, so the feet stand on the planks (not on ground at deck height).
    let bridge = BridgeParams::default();
    let mut world = World::new(WorldParams {
        terrain: bridge.ravine_terrain(2.0, 4.0, 6.0),
        bridge: Some(bridge),
        ..WorldParams::default()
    })
    .unwrap();
    let init = CharacterInit {
        position_xz: DVec2::new(0.0, 0.5),
        ..CharacterInit::default()
    };
    let id = world
        .add_character(CharacterParams::default(), init)
        .unwrap();
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 1.0),
            },
        )
        .unwrap();
    let recording = record_steps(&mut world, id, 300, 3).unwrap();
    let geometry = WorldGeometry::from_world(&world);
    (
        to_bvh(&recording, BvhOptions::default()).unwrap(),
        to_glb(&recording, &geometry).unwrap(),
        to_csv(&recording),
    )
}

#[test]
fn the_same_scenario_exports_identical_bytes_twice() {
    let (bvh_a, glb_a, csv_a) = export_bridge_walk();
    let (bvh_b, glb_b, csv_b) = export_bridge_walk();
    assert_eq!(bvh_a, bvh_b);
    assert_eq!(glb_a, glb_b);
    assert_eq!(csv_a, csv_b);
    // Not vacuous: the exports hold the motion.
    assert_eq!(csv_a.lines().count(), 102);
    assert!(glb_a.len() > 10_000);
}
