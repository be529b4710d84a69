//! Runs every built-in scenario (or the ones named) for its whole duration with both leg
//! models and prints, per character, its CoM at every step and its summary figures, for
//! `bench/compare_trajectories.sh`, which compares two revisions of the core this way.
//!
//! Output lines: `com SCENARIO LEGS CHARACTER STEP X Y Z`, `summary SCENARIO LEGS
//! CHARACTER steps=N fell=BOOL peak_bw=F slips=N` and `digest SCENARIO LEGS HEX`, a hash of
//! the world's digest (`world_digest`, every bit of the state) after every step: two runs
//! with the same `digest` line went through the same bits at every step.

use footwork_core::{world_digest, LegModel};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<String> = if args.is_empty() {
        footwork_scenes::builtin_names()
            .into_iter()
            .map(str::to_owned)
            .collect()
    } else {
        args
    };
    for name in &names {
        for legs in ["scenario", "spring"] {
            let scenario = footwork_scenes::builtin(name).expect("a built-in scenario");
            let mut scene = scenario.build().expect("the scenario builds");
            if legs == "spring" {
                for id in 0..scene.world.character_count() {
                    let mut p = scene.world.character(id).expect("id").params.clone();
                    if matches!(p.leg_model, LegModel::SpringDamper { .. }) {
                        continue;
                    }
                    p.leg_model = LegModel::SPRING_DEFAULT;
                    scene
                        .world
                        .set_character_params(id, p)
                        .expect("valid parameters");
                }
            }
            let steps = scene.step_count();
            let mut digest: u64 = 0;
            for k in 0..steps {
                if scene.world.step().is_err() {
                    println!("diverged {name} {legs} {k}");
                    break;
                }
                digest = digest.rotate_left(5) ^ world_digest(&scene.world);
                for (i, c) in scene.world.characters().iter().enumerate() {
                    let p = c.state.body.pos;
                    println!("com {name} {legs} {i} {k} {:.9} {:.9} {:.9}", p.x, p.y, p.z);
                }
            }
            for (i, c) in scene.world.characters().iter().enumerate() {
                let s = &c.state;
                println!(
                    "summary {name} {legs} {i} steps={} fell={} peak_bw={:.4} slips={}",
                    s.steps,
                    c.fallen(),
                    s.peak_leg_force_body_weights,
                    s.slips
                );
            }
            println!("digest {name} {legs} {digest:016x}");
        }
    }
}
