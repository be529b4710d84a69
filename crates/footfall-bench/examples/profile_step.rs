//! Steps one benchmark world for a fixed number of steps after the warm-up, for profilers
//! that count instructions (callgrind) rather than time:
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*World::step' \
//!     target/release/examples/profile_step walk 1 impulse 1000
//! ```
//!
//! Arguments: `walk N impulse|spring STEPS` or `bridge PLANKS STEPS`. Prints the world
//! digest so that the work cannot be optimised away.

use footfall_bench::scenes::{self, Legs};
use footfall_core::world_digest;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| -> &str { args.get(i).map_or("", |s| s.as_str()) };
    let (mut world, steps) = match arg(0) {
        "walk" => {
            let n: usize = arg(1).parse().expect("N");
            let legs = match arg(2) {
                "spring" => Legs::SpringDamper,
                _ => Legs::Impulse,
            };
            (scenes::warmed_up(scenes::walking_crowd(n, legs)), arg(3))
        }
        "bridge" => {
            let planks: usize = arg(1).parse().expect("PLANKS");
            let mut w = scenes::bridge_walk(planks);
            w.step_n(50).expect("steps");
            (w, arg(2))
        }
        _ => {
            eprintln!("usage: profile_step walk N impulse|spring STEPS | bridge PLANKS STEPS");
            std::process::exit(2);
        }
    };
    let steps: u64 = steps.parse().expect("STEPS");
    world.step_n(steps).expect("steps");
    let fallen = world.characters().iter().filter(|c| c.fallen()).count();
    println!(
        "{:016x} after {steps} steps: {fallen} of {} characters fallen",
        world_digest(&world),
        world.character_count()
    );
}
