//! The embedding API adds nothing to the model: a built-in scenario stepped through
//! [`Simulation`] has the scenes runner's digest (the `footwork` command's path) at the same
//! step; host commands replace the scenario's; bad input is an error naming the field, never
//! a panic; simulations on different threads do not interfere.

use footwork_core::world_digest;
use footwork_embed::glam::{DVec2, DVec3};
use footwork_embed::{
    builtin_names, CharacterInit, CharacterParams, Command, EmbedError, FootstepKind, Gait,
    Simulation, WorldParams,
};
use footwork_scenes::{builtin, run_scene, Observer};

/// Keeps (step index, digest) of every frame the runner shows.
struct Frames(Vec<(u64, u64)>);

impl Observer for Frames {
    fn on_frame(&mut self, world: &footwork_core::World) {
        self.0.push((world.step_index(), world_digest(world)));
    }
}

#[test]
fn every_builtin_matches_the_scenes_runner() {
    for name in builtin_names() {
        let scenario = builtin(name).unwrap();
        let mut frames = Frames(Vec::new());
        run_scene(scenario.build().unwrap(), &mut frames);
        let mut sim = Simulation::from_builtin(name).unwrap();
        assert_eq!(sim.scenario_step_count(), frames.0.last().unwrap().0);
        // A few frames through the run (commands fall due between them), the last included.
        let n = frames.0.len();
        for k in [n / 3, 2 * n / 3, n - 1] {
            let (step, digest) = frames.0[k];
            sim.step(step - sim.world().step_index())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(
                sim.digest(),
                digest,
                "{name}: digest differs at step {step}"
            );
        }
    }
}

#[test]
fn a_host_command_replaces_the_scenarios_later_commands() {
    // walk_path's character walks a path; a host Stand from step 0 keeps it near its start.
    let mut scripted = Simulation::from_builtin("walk_path").unwrap();
    let mut hosted = scripted.clone();
    hosted.stand(0).unwrap();
    scripted.step(300).unwrap();
    hosted.step(300).unwrap();
    let start = Simulation::from_builtin("walk_path")
        .unwrap()
        .frame(0)
        .unwrap();
    let moved = |s: &Simulation| {
        let p = s.frame(0).unwrap().com_pos_world - start.com_pos_world;
        DVec2::new(p.x, p.z).length()
    };
    // Three seconds of walking cover metres; standing sways by centimetres.
    assert!(
        moved(&scripted) > 1.0,
        "scripted moved {}",
        moved(&scripted)
    );
    assert!(moved(&hosted) < 0.2, "hosted moved {}", moved(&hosted));
    assert!(matches!(
        hosted.world().character(0).unwrap().command,
        Command::Stand
    ));
}

#[test]
fn the_frame_names_the_gait_of_the_host_command() {
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    let id = sim
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    let gait_after = |sim: &mut Simulation, speed_mps: f64, steps: u64| {
        sim.walk_velocity(id, DVec2::new(0.0, speed_mps)).unwrap();
        sim.step(steps).unwrap();
        sim.frame(id).unwrap().gait
    };
    assert_eq!(sim.frame(id).unwrap().gait, Gait::Standing);
    assert_eq!(gait_after(&mut sim, 1.0, 3), Gait::Walking);
    // 3 m/s is Froude number 0.92 on the default 1 m leg: the command asks for a run, and
    // the character runs at once, its speed rising in the run.
    assert_eq!(gait_after(&mut sim, 3.0, 3), Gait::Running);
    assert_eq!(gait_after(&mut sim, 3.0, 100), Gait::Running);
    // 2.1 m/s (Froude 0.45) is between the two thresholds: a runner keeps running.
    assert_eq!(gait_after(&mut sim, 2.1, 100), Gait::Running);
    assert_eq!(gait_after(&mut sim, 1.0, 100), Gait::Walking);
    sim.stand(id).unwrap();
    sim.step(1).unwrap();
    assert_eq!(sim.frame(id).unwrap().gait, Gait::Standing);
}

#[test]
fn an_empty_world_walks_a_host_path_and_reports_its_footsteps() {
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    let id = sim
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    sim.walk_path(id, &[DVec2::new(0.0, 2.0)], 1.0).unwrap();
    sim.step(600).unwrap();
    let f = sim.frame(id).unwrap();
    // The goal radius is 0.3 m around (0, 2).
    assert!(sim.world().character(id).unwrap().state.goal_reached);
    assert!(
        (f.com_pos_world.z - 2.0).abs() < 0.5,
        "z = {}",
        f.com_pos_world.z
    );
    // Every touchdown the frame counts was reported as an event.
    let events = sim.drain_events(usize::MAX);
    let touchdowns = events
        .iter()
        .filter(|e| e.kind == FootstepKind::Touchdown)
        .count();
    assert_eq!(touchdowns as u32, f.steps);
    assert!(sim.events().is_empty());
    // The pose has every joint of the skeleton.
    let pose = sim.pose(id).unwrap();
    assert_eq!(pose.world.len(), sim.skeleton(id).unwrap().joint_count());
}

#[test]
fn bad_input_is_an_error_naming_the_field_and_changes_nothing() {
    let mut sim = Simulation::from_builtin("stand").unwrap();
    let before = sim.clone();
    let e = sim.push(0, DVec3::new(f64::NAN, 0.0, 0.0), 0.1, DVec3::ZERO);
    assert!(
        matches!(&e, Err(EmbedError::Param(p)) if p.field.contains("force")),
        "{e:?}"
    );
    let e = sim.walk_path(0, &[DVec2::new(f64::INFINITY, 0.0)], 1.0);
    assert!(
        matches!(&e, Err(EmbedError::Param(p)) if p.field == "command.waypoints[0].x"),
        "{e:?}"
    );
    let e = sim.walk_velocity(0, DVec2::new(0.0, f64::NAN));
    assert!(matches!(e, Err(EmbedError::Param(_))), "{e:?}");
    let e = sim.set_pull(0, DVec3::new(0.0, 0.0, f64::NAN));
    assert!(matches!(e, Err(EmbedError::Param(_))), "{e:?}");
    let e = sim.face(7, 0.0);
    assert!(
        matches!(
            e,
            Err(EmbedError::UnknownId {
                kind: "character",
                id: 7,
                count: 1
            })
        ),
        "{e:?}"
    );
    assert!(matches!(sim.pose(1), Err(EmbedError::UnknownId { .. })));
    let params = CharacterParams {
        mass_kg: -1.0,
        ..CharacterParams::default()
    };
    let e = sim.add_character(params, CharacterInit::default());
    assert!(
        matches!(&e, Err(EmbedError::Param(p)) if p.field.contains("mass_kg")),
        "{e:?}"
    );
    assert_eq!(sim.character_count(), 1);
    assert_eq!(sim.digest(), before.digest());
    // Nothing was scheduled either: both step to the same state.
    let mut before = before;
    sim.step(50).unwrap();
    before.step(50).unwrap();
    assert_eq!(sim.digest(), before.digest());
}

#[test]
fn scenario_errors_keep_location_field_value_and_range() {
    let text = footwork_scenes::builtin_text("stand")
        .unwrap()
        .replace("mass_kg = 70.0", "mass_kg = -3.0");
    let line = text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
    let e = Simulation::from_toml(&text, "mine.toml").unwrap_err();
    let EmbedError::Scenario(s) = &e else {
        panic!("{e:?}")
    };
    assert_eq!(s.location.map(|l| l.line), Some(line));
    assert_eq!(s.field.as_deref(), Some("characters[0].mass_kg"));
    let msg = e.to_string();
    assert!(msg.starts_with(&format!("mine.toml:{line}:")), "{msg}");
    assert!(msg.contains("-3") && msg.contains("allowed"), "{msg}");
    let e = Simulation::from_builtin("no_such").unwrap_err();
    assert!(e.to_string().contains("walk_path"), "{e}");
}

#[test]
fn simulations_on_different_threads_step_independently() {
    // The same two scenarios stepped one after the other and on two threads at once.
    let serial: Vec<u64> = ["walk_path", "push_stand"]
        .iter()
        .map(|n| {
            let mut s = Simulation::from_builtin(n).unwrap();
            s.step(400).unwrap();
            s.digest()
        })
        .collect();
    let threads: Vec<_> = ["walk_path", "push_stand"]
        .iter()
        .map(|n| {
            let mut s = Simulation::from_builtin(n).unwrap();
            std::thread::spawn(move || {
                s.step(400).unwrap();
                s.digest()
            })
        })
        .collect();
    let parallel: Vec<u64> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(serial, parallel);
    assert_ne!(serial[0], serial[1]);
}

#[test]
fn parameters_by_name_follow_the_leg_and_select_the_leg_model_as_a_file_does() {
    let p = Simulation::character_params_from(&[("leg_rest_length_m", 0.8), ("mass_kg", 60.0)])
        .unwrap();
    // As a file's defaults, but with the get-up on (a host's character gets back into play).
    let expected = CharacterParams {
        mass_kg: 60.0,
        get_up: true,
        ..CharacterParams::for_leg_length(0.8)
    };
    assert_eq!(p, expected);
    let p = Simulation::character_params_from(&[("leg.spring_damper.frequency_hz", 2.5)]).unwrap();
    assert!(matches!(
        p.leg_model,
        footwork_embed::LegModel::SpringDamper { frequency_hz, .. } if frequency_hz == 2.5
    ));
    let e = Simulation::character_params_from(&[("no_such_param", 1.0)]).unwrap_err();
    assert!(e.to_string().contains("no_such_param"), "{e}");
    let mut sim = Simulation::from_builtin("stand").unwrap();
    sim.set_param(0, "friction_coefficient", 0.5).unwrap();
    assert_eq!(sim.param(0, "friction_coefficient").unwrap(), 0.5);
    assert!(sim.set_param(0, "friction_coefficient", f64::NAN).is_err());
    assert_eq!(sim.param(0, "friction_coefficient").unwrap(), 0.5);
}

#[test]
fn a_scenario_error_names_the_key_the_file_wrote() {
    // `slope` is the schema's alias of `ramp`: the error says `slope`, as the file does.
    let text = "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\nslope = { start_xz_m = [0.0, 2.0], angle_rad = 2.0, up_length_m = 5.0 }\n[[characters]]\n";
    let e = Simulation::from_toml(text, "host.toml").unwrap_err();
    assert_eq!(
        e.to_string(),
        "host.toml:4:48: field `world.terrain[0].slope.angle_rad` = 2: allowed finite, in [0, 1.2]"
    );
}
