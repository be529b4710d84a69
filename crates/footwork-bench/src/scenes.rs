//! The worlds the benchmarks step, built from the built-in scenarios of `footwork-scenes`
//! (scenes are defined once and shared): the walkers are the `walk_path` scenario's
//! character, the bridge is the `bridge` scenario with its plank count changed. The
//! criterion benches, the `footwork bench` report, the tests and the profiling example all
//! use these functions. The WASM probe (`wasm-probe/`, which cannot depend on this crate)
//! repeats the crowd's layout with default parameters; its script checks the digests agree
//! between WASM and native.

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{
    CharacterInit, CharacterParams, Command, FootContact, LegModel, SupportBody, World, WorldParams,
};

/// Walking speed of every benchmark character, m/s (a human walk).
pub const WALK_SPEED_MPS: f64 = 1.3;
/// Distance between neighbouring characters of a crowd, m.
pub const CROWD_SPACING_M: f64 = 3.0;
/// Steps taken before timing starts, so the gait is in its steady cycle (2 s at 100 Hz).
pub const WARM_UP_STEPS: u64 = 200;
/// Steps timed from one bridge snapshot (taken when the crosser first stands on a plank):
/// 0.96 s, under 1 m of walking at the scenario's 0.8 m/s, so even a 10-plank (2.8 m)
/// bridge carries the crosser throughout.
pub const BRIDGE_TIMED_STEPS: u64 = 96;
/// Plank count of the built-in `bridge` scenario (replaced to make longer bridges).
const BUILTIN_BRIDGE_PLANKS: &str = "plank_count = 14";

/// Which leg model the walkers use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legs {
    /// The paper's rigid impulse legs (Eq 2-5), the default model.
    Impulse,
    /// Spring-damper (SLIP) legs (Eq 1), 8 sub-steps per step.
    SpringDamper,
    /// Impulse legs on the paper's point-mass pendulum (`oriented_body: false`: no body
    /// rotation, no upright torque).
    ImpulsePointMass,
}

/// The character of the built-in `walk_path` scenario, with the leg model swapped for
/// [`Legs::SpringDamper`] (at the core's default spring), or reduced to the point mass for
/// [`Legs::ImpulsePointMass`].
pub fn walker_params(legs: Legs) -> CharacterParams {
    let scene = footwork_scenes::builtin("walk_path")
        .and_then(|s| s.build())
        .expect("the built-in walk_path scenario builds");
    let mut params = scene
        .world
        .character(0)
        .expect("walk_path has a character")
        .params
        .clone();
    match legs {
        Legs::Impulse => {}
        Legs::SpringDamper => params.leg_model = LegModel::SPRING_DEFAULT,
        Legs::ImpulsePointMass => params.oriented_body = false,
    }
    params
}

/// Grid position of character `i` of a crowd of `n`: a square grid `CROWD_SPACING_M` apart.
pub fn crowd_position(i: usize, n: usize) -> DVec2 {
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let (row, col) = (i / side, i % side);
    DVec2::new(col as f64, row as f64) * CROWD_SPACING_M
}

/// A flat world of `n` [`walker_params`] characters on a grid, each walking forward (+Z) at
/// [`WALK_SPEED_MPS`], not yet warmed up.
pub fn walking_crowd(n: usize, legs: Legs) -> World {
    let mut world = World::new(WorldParams::default()).expect("default world is valid");
    let params = walker_params(legs);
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

/// The built-in `bridge` scenario's world with `planks` planks instead of its 14 (its
/// crosser, path, random pushes and banks unchanged), stepped until the crosser first
/// stands on a plank (about 2.5 s: it starts on the near bank).
pub fn bridge_walk(planks: usize) -> World {
    let text = footwork_scenes::builtin_text("bridge").expect("a built-in bridge scenario");
    assert!(
        text.contains(BUILTIN_BRIDGE_PLANKS),
        "the bridge scenario changed: update BUILTIN_BRIDGE_PLANKS"
    );
    let text = text.replace(BUILTIN_BRIDGE_PLANKS, &format!("plank_count = {planks}"));
    let mut world = footwork_scenes::parse(&text, &format!("builtin:bridge ({planks} planks)"))
        .and_then(|s| s.build())
        .expect("the bridge scenario builds with any plank count")
        .world;
    let on_plank =
        |w: &World| {
            w.characters()[0].state.feet.iter().any(|f| {
                matches!(f.support, SupportBody::Plank(_)) && f.contact == FootContact::Stance
            })
        };
    for _ in 0..2000 {
        if on_plank(&world) {
            return world;
        }
        world.step().expect("bridge world steps");
    }
    panic!("the bridge scenario's crosser never reached the planks");
}

/// Steps `world` through [`WARM_UP_STEPS`] and returns it.
pub fn warmed_up(mut world: World) -> World {
    world
        .step_n(WARM_UP_STEPS)
        .expect("benchmark world steps without error");
    world
}
