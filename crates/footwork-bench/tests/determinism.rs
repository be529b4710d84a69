//! Results must not depend on the number of threads: a crowd large enough to be stepped by
//! rayon (the core goes parallel from 64 characters) gives the same `world_digest` on pools
//! of 1, 2 and 3 threads, as does a bridge crossed by several characters.

use footwork_bench::{pool, scenes};
use footwork_core::{world_digest, World};

fn digest_on(threads: usize, mut world: World, steps: u64) -> u64 {
    pool(threads).install(|| world.step_n(steps).expect("steps"));
    world_digest(&world)
}

#[test]
fn crowd_digest_is_the_same_on_any_thread_count() {
    for legs in [
        scenes::Legs::Impulse,
        scenes::Legs::SpringDamper,
        scenes::Legs::ImpulsePointMass,
    ] {
        let world = scenes::walking_crowd(160, legs);
        let one = digest_on(1, world.clone(), 200);
        for threads in [2, 3] {
            assert_eq!(
                one,
                digest_on(threads, world.clone(), 200),
                "{legs:?}: 1 vs {threads} threads"
            );
        }
        // And the characters really walked.
        let mut w = world;
        w.step_n(200).unwrap();
        assert!(w.characters().iter().all(|c| !c.fallen()));
        assert!(w.characters().iter().all(|c| c.state.body.pos.z > 1.5));
    }
}

#[test]
fn bridge_digest_is_the_same_on_any_thread_count() {
    // Many characters on one bridge share the planks: the impulses they hand back are
    // applied in character order whatever the scheduling.
    let mut world = scenes::bridge_walk(40);
    let template = world.character(0).unwrap().clone();
    for i in 1..80 {
        let init = footwork_core::CharacterInit {
            position_xz: footwork_core::glam::DVec2::new(
                ((i % 4) as f64 - 1.5) * 0.25,
                2.15 + (i / 4) as f64 * 0.5,
            ),
            ..Default::default()
        };
        let id = world.add_character(template.params.clone(), init).unwrap();
        world.set_command(id, template.command.clone()).unwrap();
    }
    let one = digest_on(1, world.clone(), 200);
    assert_eq!(one, digest_on(2, world, 200));
}
