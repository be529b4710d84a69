//! Scenes several test files build alike: the walk along +Z, the five-stair flight, a
//! ramp, the bridge over its ravine and the walk that crosses it.

use footwork_core::*;
use glam::{DVec2, DVec3};

/// Walking straight along +Z at `speed_mps` (m/s).
pub fn walk_along_z(speed_mps: f64) -> Command {
    Command::Velocity {
        velocity_mps: DVec3::new(0.0, 0.0, speed_mps),
    }
}

/// Flat ground at 0 with a flight from z = 2 m along +Z: five stairs up (0.15 m rise, 0.3 m
/// run), a 1 m landing and five stairs down; the last tread ends at z = 6 m.
pub fn stairs_terrain() -> Terrain {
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

/// A world whose ground is one ramp rising at `angle_rad` along +Z, 10 m long from z = -5 m
/// (a body standing at the origin stands on it halfway up), and no character yet.
pub fn ramp_world(angle_rad: f64) -> World {
    World::new(WorldParams {
        terrain: Terrain {
            pieces: vec![TerrainPiece::Ramp {
                start_xz: DVec2::new(0.0, -5.0),
                heading_rad: 0.0,
                angle_rad,
                up_length_m: 10.0,
                top_length_m: 0.0,
                down_length_m: 0.0,
            }],
        },
        ..Default::default()
    })
    .unwrap()
}

/// A world with the default bridge over a ravine 2 m deep, 6 m platforms at both ends, 10 m
/// wide, and no character yet; with the z of the deck's far edge, m.
pub fn bridge_world() -> (World, f64) {
    let bridge = BridgeParams::default();
    let far_z = bridge.start_xz.y + bridge.length_m();
    let w = World::new(WorldParams {
        terrain: bridge.ravine_terrain(2.0, 6.0, 10.0),
        bridge: Some(bridge),
        ..Default::default()
    })
    .unwrap();
    (w, far_z)
}

/// The crossing: a path to 1.5 m past the deck's far edge `far_z` (m) at 0.8 m/s.
pub fn cross_bridge(far_z: f64) -> Command {
    Command::Path {
        waypoints: vec![DVec3::new(0.0, 0.0, far_z + 1.5)],
        speed_mps: 0.8,
        goal_radius_m: 0.3,
    }
}
