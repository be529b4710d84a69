//! A C-ABI probe over footwork-core for timing the step in WebAssembly: `probe_init(n)`
//! builds the benchmark crowd (as `footwork_bench::scenes::walking_crowd(n, Impulse)` does:
//! `n` walkers with the built-in `walk_path` scenario's character on a 3 m grid at 1.3 m/s,
//! warmed up for 200 steps, so the digest equals `profile_step walk N impulse K`'s),
//! `probe_step(k)` steps it, `probe_digest()` returns `world_digest`. The native binary
//! (`src/bin/native.rs`) calls the same functions, so both sides run identical code.
#![allow(unsafe_code)] // `#[no_mangle]` exports.

use std::cell::RefCell;

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{world_digest, CharacterInit, CharacterParams, Command, World, WorldParams};

thread_local! {
    static WORLD: RefCell<Option<World>> = const { RefCell::new(None) };
}

/// Builds the crowd of `n` walkers and warms it up; returns the number of characters.
#[no_mangle]
pub extern "C" fn probe_init(n: u32) -> u32 {
    let n = n.max(1) as usize;
    let mut world = World::new(WorldParams::default()).expect("default world");
    let params: CharacterParams = footwork_scenes::builtin("walk_path")
        .and_then(|s| s.build())
        .expect("walk_path builds")
        .world
        .character(0)
        .expect("walk_path has a character")
        .params
        .clone();
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    for i in 0..n {
        let (row, col) = (i / side, i % side);
        let init = CharacterInit {
            position_xz: DVec2::new(col as f64, row as f64) * 3.0,
            ..CharacterInit::default()
        };
        let id = world
            .add_character(params.clone(), init)
            .expect("character");
        world
            .set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, 1.3),
                },
            )
            .expect("command");
    }
    world.step_n(200).expect("warm-up");
    let count = world.character_count() as u32;
    WORLD.with(|w| *w.borrow_mut() = Some(world));
    count
}

/// Steps the world `k` times; returns 1 on success, 0 on error or without a world.
#[no_mangle]
pub extern "C" fn probe_step(k: u32) -> u32 {
    WORLD.with(|w| match w.borrow_mut().as_mut() {
        Some(world) => u32::from(world.step_n(u64::from(k)).is_ok()),
        None => 0,
    })
}

/// `world_digest` of the world (0 without one).
#[no_mangle]
pub extern "C" fn probe_digest() -> u64 {
    WORLD.with(|w| w.borrow().as_ref().map_or(0, world_digest))
}

/// Characters fallen so far.
#[no_mangle]
pub extern "C" fn probe_fallen() -> u32 {
    WORLD.with(|w| {
        w.borrow().as_ref().map_or(0, |world| {
            world.characters().iter().filter(|c| c.fallen()).count() as u32
        })
    })
}
