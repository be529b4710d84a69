//! The loop a game runs around the core: frames arrive at a variable rate (here a made-up,
//! repeatable sequence between 7 and 40 ms), the world advances in fixed 10 ms steps (100 Hz)
//! from an accumulator, and each frame draws the character interpolated between the last
//! two steps by the fraction of a step left in the accumulator: smooth motion at any frame
//! rate, and a simulation that stays deterministic (Glenn Fiedler, "Fix Your Timestep!").
//!
//! The core has no skeleton (full-body poses are `footwork-anim`'s, which depends on the
//! core), so this interpolates the core's own frame: the CoM, the body orientation and the
//! feet. `examples/c/game_loop.c` runs the same loop on full-body poses through the C
//! library.
//!
//! ```text
//! cargo run --release -p footwork-core --example game_loop
//! ```

use footwork_core::glam::{DQuat, DVec2, DVec3};
use footwork_core::{CharacterFrame, CharacterInit, CharacterParams, Command, World, WorldParams};

/// What a frame draws of the character: the core frame's positions and orientation.
struct DrawnCharacter {
    com_world_m: DVec3,
    orientation: DQuat,
    feet_world_m: [DVec3; 2],
}

/// The character `alpha` of the way (in [0, 1]) from the `previous` step to the `current`.
fn interpolate(previous: &CharacterFrame, current: &CharacterFrame, alpha: f64) -> DrawnCharacter {
    DrawnCharacter {
        com_world_m: previous.com_pos_world.lerp(current.com_pos_world, alpha),
        orientation: previous.orientation.slerp(current.orientation, alpha),
        feet_world_m: [0, 1].map(|i| {
            previous.feet[i]
                .pos_world
                .lerp(current.feet[i].pos_world, alpha)
        }),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut world = World::new(WorldParams::default())?;
    let id = world.add_character(CharacterParams::default(), CharacterInit::default())?;
    world.set_command(
        id,
        Command::Path {
            waypoints: vec![DVec3::new(0.0, 0.0, 4.0), DVec3::new(2.0, 0.0, 6.0)],
            speed_mps: 1.2,
            goal_radius_m: 0.3,
        },
    )?;
    let dt = world.dt_s();
    let mut current = world.frame(id).ok_or("no frame")?;
    let mut previous = current;

    let (mut clock_s, mut accumulator, mut frames, mut steps) = (0.0, 0.0, 0u32, 0u32);
    let mut seed: u32 = 12345;
    while clock_s < 6.0 {
        // A frame of 7 to 40 ms from a small linear congruential generator (repeatable).
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12_345);
        let frame_s = 0.007 + 0.033 * f64::from((seed >> 16) & 0x7fff) / 32767.0;
        clock_s += frame_s;
        frames += 1;
        // Never run more than a quarter second of steps in one frame (a stall, a breakpoint).
        accumulator += frame_s.min(0.25);
        while accumulator >= dt {
            previous = current;
            world.step()?;
            current = world.frame(id).ok_or("no frame")?;
            accumulator -= dt;
            steps += 1;
        }
        // Draw the character a fraction alpha of the way from the previous step.
        let alpha = accumulator / dt;
        let drawn = interpolate(&previous, &current, alpha);
        if frames % 40 == 0 {
            let c = drawn.com_world_m;
            let (yaw, _, _) = drawn
                .orientation
                .to_euler(footwork_core::glam::EulerRot::YXZ);
            let stride = DVec2::new(
                drawn.feet_world_m[0].x - drawn.feet_world_m[1].x,
                drawn.feet_world_m[0].z - drawn.feet_world_m[1].z,
            )
            .length();
            println!(
                "frame {frames:3}  t {clock_s:.3} s  steps {steps:3}  alpha {alpha:.2}  \
                 com {:.3} {:.3} {:.3}  yaw {yaw:.2} rad  feet {stride:.2} m apart",
                c.x, c.y, c.z
            );
        }
    }
    println!(
        "{frames} frames, {steps} steps: simulated {:.2} s of {clock_s:.2} s of frames",
        world.time_s()
    );
    Ok(())
}
