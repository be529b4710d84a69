//! The same scenario exported twice gives identical bytes in every format.

mod support;

use footwork_anim::{record_steps, to_bvh, to_csv, to_glb, BvhOptions, WorldGeometry};

/// A walk onto the bridge (planks animate too), exported as (BVH, GLB, CSV).
fn export_bridge_walk() -> (String, Vec<u8>, String) {
    let (mut world, id) = support::bridge_walk();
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
