//! Test-only helpers shared by the anim crate's integration tests.

// Each test crate that includes this module uses a part of it.
#[allow(dead_code)]
pub mod bvh_reader;

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{BridgeParams, CharacterInit, CharacterParams, Command, World, WorldParams};

/// A world with the default bridge over a ravine (so the feet stand on the planks, not on
/// ground at deck height) and one default character just before it, walking forward (+Z) at
/// 1 m/s onto the deck; returns the world and the character.
#[allow(dead_code)]
pub fn bridge_walk() -> (World, usize) {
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
    (world, id)
}
