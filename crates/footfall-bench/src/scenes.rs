//! The worlds the benchmarks step. Until `footfall-scenes` provides built-in scenes these
//! are defined here, once, and shared by the criterion benches, the `footfall bench` report,
//! the tests and the WASM probe (which has its own copy of [`walking_crowd`]'s layout, kept
//! in step with it by a digest test).

use footfall_core::glam::{DVec2, DVec3};
use footfall_core::{
    BridgeParams, CharacterInit, CharacterParams, Command, LegModel, World, WorldParams,
};

/// Walking speed of every benchmark character, m/s (a human walk).
pub const WALK_SPEED_MPS: f64 = 1.3;
/// Distance between neighbouring characters of a crowd, m.
pub const CROWD_SPACING_M: f64 = 3.0;
/// Steps taken before timing starts, so the gait is in its steady cycle (2 s at 100 Hz).
pub const WARM_UP_STEPS: u64 = 200;

/// Steps timed from one bridge snapshot (taken 50 steps after the start): 1.46 s in all,
/// about 1.9 m of walking, so the character stays on a 10-plank (2.8 m) bridge.
pub const BRIDGE_TIMED_STEPS: u64 = 96;

/// Which leg model the walkers use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legs {
    /// The paper's rigid impulse legs (Eq 2-5), the default model.
    Impulse,
    /// Spring-damper (SLIP) legs (Eq 1), 8 sub-steps per step.
    SpringDamper,
}

impl Legs {
    fn model(self) -> LegModel {
        match self {
            Legs::Impulse => LegModel::IMPULSE_DEFAULT,
            Legs::SpringDamper => LegModel::SPRING_DEFAULT,
        }
    }
}

/// Grid position of character `i` of a crowd of `n`: a square grid `CROWD_SPACING_M` apart.
pub fn crowd_position(i: usize, n: usize) -> DVec2 {
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let (row, col) = (i / side, i % side);
    DVec2::new(col as f64, row as f64) * CROWD_SPACING_M
}

/// A flat world of `n` characters on a grid, each walking forward (+Z) at
/// [`WALK_SPEED_MPS`], not yet warmed up.
pub fn walking_crowd(n: usize, legs: Legs) -> World {
    let mut world = World::new(WorldParams::default()).expect("default world is valid");
    let params = CharacterParams {
        leg_model: legs.model(),
        ..CharacterParams::default()
    };
    for i in 0..n {
        let init = CharacterInit {
            position_xz: crowd_position(i, n),
            ..CharacterInit::default()
        };
        let id = world
            .add_character(params.clone(), init)
            .expect("benchmark character is valid");
        world
            .set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, WALK_SPEED_MPS),
                },
            )
            .expect("benchmark command is valid");
    }
    world
}

/// A world with a bridge of `planks` planks (default plank size) and one character standing
/// on its first plank, walking across at [`WALK_SPEED_MPS`]. With the default plank pitch
/// (0.28 m) a 10-plank bridge is 2.8 m long: about 2 s of walking.
pub fn bridge_walk(planks: usize) -> World {
    let bridge = BridgeParams {
        plank_count: planks,
        ..BridgeParams::default()
    };
    let start = bridge.start_xz;
    let params = WorldParams {
        bridge: Some(bridge),
        ..WorldParams::default()
    };
    let mut world = World::new(params).expect("bridge world is valid");
    let id = world
        .add_character(
            CharacterParams::default(),
            CharacterInit {
                position_xz: start + DVec2::new(0.0, 0.15),
                ..CharacterInit::default()
            },
        )
        .expect("bridge character is valid");
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, WALK_SPEED_MPS),
            },
        )
        .expect("bridge command is valid");
    world
}

/// Steps `world` through [`WARM_UP_STEPS`] and returns it.
pub fn warmed_up(mut world: World) -> World {
    world
        .step_n(WARM_UP_STEPS)
        .expect("benchmark world steps without error");
    world
}
