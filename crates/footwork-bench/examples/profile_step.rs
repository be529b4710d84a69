//! Steps one benchmark world for a fixed number of steps after the warm-up, for profilers
//! that count instructions (callgrind) rather than time:
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='footwork_core::world::World::step' \
//!     target/release/examples/profile_step walk 1 impulse 1000
//! ```
//!
//! Arguments: `walk N impulse|spring|point|pose STEPS` (`point`: impulse legs on the
//! point-mass pendulum; `pose`: impulse legs, and every frame posed by footwork-anim) or
//! `bridge PLANKS STEPS`. Prints the world digest, so that the
//! work cannot be optimised away, and how many characters fell.

use footwork_bench::scenes::{self, Legs};
use footwork_bench::{step_work, Posing, Work};
use footwork_core::world_digest;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| -> &str { args.get(i).map_or("", |s| s.as_str()) };
    let posing = Posing::default();
    let (mut world, steps, work) = match arg(0) {
        "walk" => {
            let n: usize = arg(1).parse().expect("N");
            let (legs, work) = match arg(2) {
                "spring" => (Legs::SpringDamper, Work::Core),
                "point" => (Legs::ImpulsePointMass, Work::Core),
                "pose" => (Legs::Impulse, Work::WithPose(&posing)),
                _ => (Legs::Impulse, Work::Core),
            };
            let w = scenes::warmed_up(scenes::walking_crowd(n, legs));
            (w, arg(3), work)
        }
        "bridge" => {
            let planks: usize = arg(1).parse().expect("PLANKS");
            (scenes::bridge_walk(planks), arg(2), Work::Core)
        }
        _ => {
            eprintln!(
                "usage: profile_step walk N impulse|spring|point|pose STEPS | bridge PLANKS STEPS"
            );
            std::process::exit(2);
        }
    };
    let steps: u64 = steps.parse().expect("STEPS");
    for _ in 0..steps {
        step_work(&mut world, work);
    }
    let fallen = world.characters().iter().filter(|c| c.fallen()).count();
    println!(
        "{:016x} after {steps} steps: {fallen} of {} characters fallen",
        world_digest(&world),
        world.character_count()
    );
}
