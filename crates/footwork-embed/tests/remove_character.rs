//! Removing a character: the others keep their ids, states and scheduled commands, and step
//! to the bits of a world that never held it; its id is never handed out again; events name
//! characters by id.

use footwork_anim::rig::sample::SampleRig;
use footwork_embed::glam::{DVec2, DVec3};
use footwork_embed::{
    retargeter_from_bytes, CharacterInit, CharacterParams, EmbedError, FootstepEvent, Simulation,
    WorldParams,
};

/// The starts and walking velocities of the test's characters (id = index).
const WALKERS: [([f64; 2], [f64; 2]); 4] = [
    ([0.0, 0.0], [0.0, 1.0]),
    ([2.0, 0.0], [0.3, 0.9]),
    ([-2.0, 1.0], [-0.5, 1.2]),
    ([4.0, -1.0], [0.0, 0.6]),
];

fn add_walker(sim: &mut Simulation, k: usize) -> usize {
    let (at, v) = WALKERS[k];
    let id = sim
        .add_character(
            CharacterParams::default(),
            CharacterInit {
                position_xz: DVec2::from_array(at),
                ..CharacterInit::default()
            },
        )
        .unwrap();
    sim.walk_velocity(id, DVec2::from_array(v)).unwrap();
    id
}

/// A world of the walkers `which`, in that order.
fn world_of(which: &[usize]) -> Simulation {
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    for &k in which {
        add_walker(&mut sim, k);
    }
    sim
}

#[test]
fn the_others_step_to_the_bits_of_a_world_that_never_held_it() {
    // Removed at 1.2 s, mid-stride, and after it another one removed and one added.
    let mut sim = world_of(&[0, 1, 2]);
    let mut without = world_of(&[0, 2]);
    sim.step(120).unwrap();
    without.step(120).unwrap();
    sim.remove_character(1).unwrap();
    assert_eq!(sim.character_ids(), &[0, 2]);
    assert_eq!(sim.digest(), without.digest());
    for _ in 0..3 {
        sim.step(60).unwrap();
        without.step(60).unwrap();
        assert_eq!(sim.digest(), without.digest());
    }
    assert_eq!(sim.frame(2).unwrap(), without.frame(1).unwrap());
    // A new character takes a new id, never the removed one's.
    let id = add_walker(&mut sim, 3);
    add_walker(&mut without, 3);
    assert_eq!(id, 3);
    assert_eq!(sim.character_ids(), &[0, 2, 3]);
    sim.remove_character(0).unwrap();
    let mut reference = without.clone();
    reference.remove_character(0).unwrap();
    sim.step(100).unwrap();
    reference.step(100).unwrap();
    assert_eq!(sim.digest(), reference.digest());
    assert_eq!(sim.character_ids(), &[2, 3]);
    assert_eq!(sim.character_count(), 2);
    let frames: Vec<_> = sim.frames().collect();
    assert_eq!(frames, vec![sim.frame(2).unwrap(), sim.frame(3).unwrap()]);
}

#[test]
fn a_removed_id_is_an_error_everywhere_and_is_not_reused() {
    let mut sim = world_of(&[0, 1]);
    sim.step(10).unwrap();
    sim.remove_character(0).unwrap();
    let removed = |r: Result<(), EmbedError>| {
        assert_eq!(r, Err(EmbedError::Removed { id: 0 }));
    };
    removed(sim.remove_character(0));
    removed(sim.stand(0));
    removed(sim.push(0, DVec3::X, 0.1, DVec3::ZERO));
    removed(sim.set_pull(0, DVec3::X));
    removed(sim.set_param(0, "leg_rest_length_m", 1.0));
    removed(sim.frame(0).map(|_| ()));
    removed(sim.pose(0).map(|_| ()));
    removed(sim.skeleton(0).map(|_| ()));
    removed(sim.rig(0).map(|_| ()));
    let text = sim.stand(0).unwrap_err().to_string();
    assert_eq!(text, "character 0 was removed (ids are not reused)");
    // An id never handed out is unknown, as before.
    assert_eq!(
        sim.stand(2).unwrap_err().to_string(),
        "no character with id 2 (ids are 0..2)"
    );
    // A bad value is still reported before the id, as the core does.
    let bad = sim.walk_velocity(0, DVec2::new(f64::NAN, 0.0)).unwrap_err();
    assert!(bad.to_string().contains("command.velocity_mps"), "{bad}");
    // The survivor is untouched and still answers to its id.
    assert!(sim.frame(1).is_ok());
    sim.step(10).unwrap();
    assert_eq!(sim.world().step_index(), 20);
}

#[test]
fn events_name_characters_by_id_after_a_removal() {
    let mut sim = world_of(&[0, 1, 2]);
    let mut without = world_of(&[0, 2]);
    sim.step(50).unwrap();
    without.step(50).unwrap();
    sim.remove_character(1).unwrap();
    let before: Vec<FootstepEvent> = sim.drain_events(usize::MAX);
    assert!(before.iter().any(|e| e.character == 1), "it stepped");
    without.drain_events(usize::MAX);
    sim.step(200).unwrap();
    without.step(200).unwrap();
    let got = sim.drain_events(usize::MAX);
    let want: Vec<FootstepEvent> = without
        .drain_events(usize::MAX)
        .into_iter()
        .map(|e| FootstepEvent {
            character: [0, 2][e.character],
            ..e
        })
        .collect();
    assert!(got.iter().any(|e| e.character == 2), "{got:?}");
    assert_eq!(got, want);
}

/// Three characters with timed commands of their own, so that a removal must move the later
/// ones' schedules with them.
const SCHEDULED: &str = r#"
schema_version = 1
name = "three_scheduled"
duration_s = 6.0
dt_s = 0.01

[[characters]]
name = "a"
[characters.start]
position_xz_m = [-2.0, 0.0]
[[characters.commands]]
at_s = 0.5
velocity = { velocity_mps = [0.0, 0.0, 1.0] }

[[characters]]
name = "b"
[[characters.commands]]
at_s = 0.8
velocity = { velocity_mps = [0.5, 0.0, 0.8] }

[[characters]]
name = "c"
[characters.start]
position_xz_m = [2.0, 0.0]
[[characters.commands]]
at_s = 1.0
velocity = { velocity_mps = [0.0, 0.0, 0.7] }
[[characters.commands]]
at_s = 2.5
stand = {}
"#;

#[test]
fn a_scenarios_later_characters_keep_their_timed_commands() {
    let whole = || Simulation::from_toml(SCHEDULED, "three_scheduled.toml").unwrap();
    let mut sim = whole();
    let mut reference = whole();
    // Removed before any of the commands fell due.
    sim.step(20).unwrap();
    reference.step(20).unwrap();
    sim.remove_character(0).unwrap();
    sim.step(400).unwrap();
    reference.step(400).unwrap();
    for id in [1, 2] {
        assert_eq!(sim.frame(id).unwrap(), reference.frame(id).unwrap(), "{id}");
    }
    // c walked (its 1 s command) and then stood (its 2.5 s one).
    let c = sim.frame(2).unwrap();
    assert!(c.com_pos_world.z > 0.5, "{}", c.com_pos_world);
    assert!(c.com_vel_world.length() < 0.3, "{}", c.com_vel_world);
}

#[test]
fn a_rig_stays_with_its_character() {
    let mut sim = world_of(&[0, 1]);
    let glb = SampleRig::default().to_glb();
    let target = retargeter_from_bytes(&glb, None, None).unwrap();
    sim.bind_rig(1, target).unwrap();
    sim.step(30).unwrap();
    sim.remove_character(0).unwrap();
    assert!(sim.rig(1).unwrap().is_some());
    let pose = sim.rig_pose(1).unwrap();
    let com = sim.frame(1).unwrap().com_pos_world;
    // The rig is posed where its character is (1 m of the CoM), not where id 0 was.
    let hips = pose.world[sim.rig(1).unwrap().unwrap().hips_bone()].translation
        * sim.rig(1).unwrap().unwrap().measure().metres_per_unit;
    assert!((hips - com).length() < 1.0, "{hips} vs {com}");
}

#[test]
fn a_character_on_a_bridge_can_be_removed_and_the_bridge_steps_on() {
    let mut sim = Simulation::from_builtin("bridge").unwrap();
    let mut other = add_walker(&mut sim, 3);
    sim.step(100).unwrap();
    sim.remove_character(0).unwrap();
    assert_eq!(sim.character_ids(), &[other]);
    sim.step(100).unwrap();
    assert!(sim.frame(other).is_ok());
    other += 1;
    assert!(matches!(
        sim.frame(other),
        Err(EmbedError::UnknownId { id: 2, .. })
    ));
}
