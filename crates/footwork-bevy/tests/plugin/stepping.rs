//! The plugin steps what footwork-embed steps: one world holding every biped, with the same
//! digest and frames as a footwork-embed world of the same characters and commands (on a
//! bridge they share too), footsteps once each in order, characters removed with their
//! entities, and commands to a fallen character handled as footwork-embed handles them.

use bevy::prelude::*;
use footwork_bevy::footwork_embed::glam::{DVec2, DVec3};
use footwork_bevy::footwork_embed::{Command, Controller, Simulation};
use footwork_bevy::prelude::*;
use footwork_bevy::{CharacterInit, CharacterParams, WorldParams};

use crate::common::{app, bevy_vec, fw, has_character, run_to, steps_of, Received};

/// Three bipeds of different sizes, starts and commands.
fn cast() -> Vec<(Biped, BipedCommand)> {
    vec![
        (
            Biped::at(Vec2::new(0.0, 0.0), 0.0, 0.9),
            BipedCommand::Walk {
                velocity_xz_mps: Vec2::new(0.3, 1.2),
            },
        ),
        (
            Biped::at(Vec2::new(3.0, -1.0), 1.0, 1.1),
            BipedCommand::FollowPath {
                waypoints_xz_m: vec![Vec2::new(4.0, 2.0), Vec2::new(2.0, 4.0)],
                speed_mps: 1.0,
            },
        ),
        (
            Biped::at(Vec2::new(-2.0, 1.0), -0.5, 0.8),
            BipedCommand::Face { heading_rad: 2.0 },
        ),
    ]
}

/// The core command of a plugin command (the plugin's own conversion, restated: f32 -> f64
/// exactly, waypoints on the flat ground at y = 0).
fn core_command(c: &BipedCommand) -> Command {
    match c {
        BipedCommand::Stand => Command::Stand,
        BipedCommand::Walk { velocity_xz_mps } => Command::Velocity {
            velocity_mps: DVec3::new(
                f64::from(velocity_xz_mps.x),
                0.0,
                f64::from(velocity_xz_mps.y),
            ),
        },
        BipedCommand::FollowPath {
            waypoints_xz_m,
            speed_mps,
        } => Command::Path {
            waypoints: waypoints_xz_m
                .iter()
                .map(|p| DVec3::new(f64::from(p.x), 0.0, f64::from(p.y)))
                .collect(),
            speed_mps: f64::from(*speed_mps),
            goal_radius_m: footwork_bevy::footwork_embed::DEFAULT_GOAL_RADIUS_M,
        },
        BipedCommand::Face { heading_rad } => Command::Face {
            heading_rad: f64::from(*heading_rad),
        },
    }
}

/// footwork-embed's simulation of one biped: added, commanded, stepped `steps` times.
fn reference(biped: &Biped, command: &BipedCommand, steps: u64) -> Simulation {
    together(
        WorldParams::default(),
        &[(biped.clone(), command.clone())],
        steps,
    )
}

/// footwork-embed's world of `params` holding `cast` (ids in its order), stepped `steps`
/// times.
fn together(params: WorldParams, cast: &[(Biped, BipedCommand)], steps: u64) -> Simulation {
    let mut sim = Simulation::new(params).unwrap();
    for (b, c) in cast {
        let id = sim.add_character(b.params.clone(), b.init).unwrap();
        sim.set_command(id, core_command(c)).unwrap();
    }
    sim.step(steps).unwrap();
    sim
}

/// Spawns `cast` in its order and checks that the plugin gave them the ids 0, 1, ...
fn spawn_cast(app: &mut App, cast: &[(Biped, BipedCommand)]) -> Vec<Entity> {
    let entities: Vec<Entity> = cast
        .iter()
        .map(|(b, c)| app.world_mut().spawn((b.clone(), c.clone())).id())
        .collect();
    // (The first update's clock has not advanced: no fixed step runs in it.)
    for _ in 0..3 {
        if has_character(app, entities[0]) {
            break;
        }
        app.update();
    }
    let world = app.world().resource::<FootworkWorld>();
    for (i, e) in entities.iter().enumerate() {
        assert_eq!(world.character_id(*e), Some(i), "biped {i}");
        assert_eq!(world.added_at_step(*e), Some(0));
    }
    entities
}

#[test]
fn n_fixed_steps_give_footwork_embeds_digest_and_frames() {
    let mut app = app();
    let cast = cast();
    let entities = spawn_cast(&mut app, &cast);
    run_to(&mut app, 400);
    // One footwork-embed world holding all three: the same bits.
    let world = app.world().resource::<FootworkWorld>();
    let steps = world.step_index();
    assert!(steps >= 400, "{steps}");
    let embed = together(WorldParams::default(), &cast, steps);
    assert_eq!(world.digest(), embed.digest(), "at step {steps}");
    for (i, e) in entities.iter().enumerate() {
        let frame = world.frame(*e).unwrap();
        assert_eq!(frame, embed.frame(i).unwrap(), "biped {i}");
        let state = app.world().get::<BipedState>(*e).unwrap();
        assert_eq!(state.frame, frame);
        assert_eq!(state.step_index, steps);
    }
    // They did what they were told: the walker walked, the one facing turned.
    let walker = app.world().get::<BipedState>(entities[0]).unwrap();
    assert_eq!(walker.gait, Gait::Walking);
    assert!(walker.com_position_m().z > 3.0);
    let facing = app.world().get::<BipedState>(entities[2]).unwrap();
    assert!(
        (facing.frame.heading_rad - 2.0).abs() < 0.1,
        "{}",
        facing.frame.heading_rad
    );
}

/// Why a biped goes slower than its command asks reaches its `BipedState`: a walk at
/// 1.8 m/s from standing is held to the governor's acceleration bound over its first steps,
/// the governed speed below the command and rising, as footwork-embed reports it.
#[test]
fn the_governors_limit_on_a_start_reaches_the_bipeds_state() {
    let mut app = app();
    let cast = vec![(
        Biped::at(Vec2::ZERO, 0.0, 1.0),
        BipedCommand::Walk {
            velocity_xz_mps: Vec2::new(0.0, 1.8),
        },
    )];
    let entities = spawn_cast(&mut app, &cast);
    let mut speeds = Vec::new();
    for steps in [10, 20] {
        run_to(&mut app, steps);
        let state = app.world().get::<BipedState>(entities[0]).unwrap();
        let governed: GovernedCommand = state.frame.governed;
        assert_eq!(
            governed.limited_by,
            Some(CommandLimit::Acceleration),
            "step {steps}: {governed:?}"
        );
        assert!(governed.speed_mps < 1.8, "step {steps}: {governed:?}");
        let embed = together(WorldParams::default(), &cast, state.step_index);
        assert_eq!(governed, embed.frame(0).unwrap().governed, "step {steps}");
        speeds.push(governed.speed_mps);
    }
    assert!(speeds[1] > speeds[0], "{speeds:?}");
}

#[test]
fn a_changed_command_takes_effect_at_the_next_step_as_in_footwork_embed() {
    let mut app = app();
    let (biped, first) = cast().remove(0);
    let e = app.world_mut().spawn((biped.clone(), first.clone())).id();
    run_to(&mut app, 150);
    let at = steps_of(&app, e);
    let turn = BipedCommand::Walk {
        velocity_xz_mps: Vec2::new(-1.0, 0.2),
    };
    app.world_mut().entity_mut(e).insert(turn.clone());
    run_to(&mut app, 320);
    let total = steps_of(&app, e);
    let mut sim = reference(&biped, &first, at);
    sim.set_command(0, core_command(&turn)).unwrap();
    sim.step(total - at).unwrap();
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.digest(), sim.digest());
}

#[test]
fn footstep_messages_arrive_once_each_in_order() {
    let mut app = app();
    let (biped, command) = cast().remove(0);
    let e = app.world_mut().spawn((biped.clone(), command.clone())).id();
    run_to(&mut app, 500);
    let steps = steps_of(&app, e);
    // footwork-embed's events, step by step.
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    sim.add_character(biped.params.clone(), biped.init).unwrap();
    sim.set_command(0, core_command(&command)).unwrap();
    let mut expected = Vec::new();
    for k in 1..=steps {
        sim.step(1).unwrap();
        expected.extend(sim.drain_events(usize::MAX).into_iter().map(|ev| (k, ev)));
    }
    let received = &app.world().resource::<Received>().footsteps;
    assert!(expected.len() >= 8, "only {} events", expected.len());
    assert_eq!(received.len(), expected.len(), "each event once");
    let offset = app.world().resource::<FootworkWorld>().step_index() - steps;
    for (r, (k, ev)) in received.iter().zip(&expected) {
        assert_eq!(r.entity, e);
        assert_eq!((r.foot, r.kind, r.support), (ev.foot, ev.kind, ev.support));
        assert_eq!(r.position_m, bevy_vec(ev.pos_world));
        assert_eq!(r.step, k + offset);
        assert_eq!(r.ground_piece, None);
    }
    // Per foot, lift-offs and touchdowns alternate.
    for foot in [Side::Left, Side::Right] {
        let kinds: Vec<FootstepKind> = received
            .iter()
            .filter(|r| r.foot == foot)
            .map(|r| r.kind)
            .collect();
        assert!(
            kinds.windows(2).all(|w| w[0] != w[1]),
            "{foot:?}: {kinds:?}"
        );
    }
}

#[test]
fn despawning_an_entity_removes_its_character_and_leaves_the_others_as_they_were() {
    let mut app = app();
    let cast = cast();
    let entities = spawn_cast(&mut app, &cast);
    run_to(&mut app, 100);
    // Removed at the start of the next step.
    let removed_at = app.world().resource::<FootworkWorld>().step_index();
    app.world_mut().despawn(entities[1]);
    app.world_mut().entity_mut(entities[2]).remove::<Biped>();
    run_to(&mut app, 250);
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.biped_count(), 1);
    assert!(!has_character(&app, entities[1]) && !has_character(&app, entities[2]));
    assert_eq!(world.simulation().character_ids(), &[0]);
    // The entity that lost its `Biped` lost what the plugin wrote on it.
    assert!(app.world().get::<BipedState>(entities[2]).is_none());
    assert!(app.world().get::<BipedPose>(entities[2]).is_none());
    // footwork-embed's world of the three, the two removed at the same step.
    let mut embed = together(WorldParams::default(), &cast, removed_at);
    embed.remove_character(1).unwrap();
    embed.remove_character(2).unwrap();
    embed.step(world.step_index() - removed_at).unwrap();
    assert_eq!(world.digest(), embed.digest());
    // And the survivor is where it would be alone.
    let (b, c) = &cast[0];
    assert_eq!(world.digest(), reference(b, c, world.step_index()).digest());
    // A command or push to a removed biped is a fault, not a panic.
    app.world_mut().write_message(PushBiped {
        entity: entities[1],
        force_n: Vec3::X,
        duration_s: 0.1,
        point_body_m: Vec3::ZERO,
    });
    run_to(&mut app, 260);
    let faults = &app.world().resource::<Received>().faults;
    assert!(faults
        .iter()
        .any(|f| f.entity == entities[1] && f.error == FootworkError::NotABiped));
    // Re-inserting a `Biped` gives the entity a new character.
    app.world_mut()
        .entity_mut(entities[2])
        .insert(cast[2].0.clone());
    run_to(&mut app, 270);
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.biped_count(), 2);
    // A new character, with a new id.
    assert_eq!(world.character_id(entities[2]), Some(3));
}

/// A 0.3 s shove of 2 kN at the CoM (600 N s: ~8 m/s on its ~75 kg), beyond what stepping
/// recovers.
const SHOVE: (Vec3, f32) = (Vec3::new(2000.0, 0.0, 0.0), 0.3);

/// Spawns `biped` standing, shoves it down at step 20, runs to step 400 and returns the
/// entity and the step of the shove.
fn shoved_down(app: &mut App, biped: &Biped) -> (Entity, u64) {
    let e = app
        .world_mut()
        .spawn((biped.clone(), BipedCommand::Stand))
        .id();
    run_to(app, 20);
    let push_at = steps_of(app, e);
    app.world_mut().write_message(PushBiped {
        entity: e,
        force_n: SHOVE.0,
        duration_s: SHOVE.1,
        point_body_m: Vec3::ZERO,
    });
    run_to(app, 400);
    assert!(
        app.world().get::<BipedState>(e).unwrap().fallen,
        "the shove did not fell it"
    );
    (e, push_at)
}

/// footwork-embed's world of `biped` shoved at `push_at`, told to walk at `command_at` and
/// stepped to `total`.
fn shoved_reference(biped: &Biped, push_at: u64, command_at: u64, total: u64) -> Simulation {
    let mut sim = reference(biped, &BipedCommand::Stand, push_at);
    sim.push(0, fw(SHOVE.0), f64::from(SHOVE.1), DVec3::ZERO)
        .unwrap();
    sim.step(command_at - push_at).unwrap();
    assert!(sim.walk_velocity(0, DVec2::new(0.0, 1.0)).is_ok());
    sim.step(total - command_at).unwrap();
    sim
}

#[test]
fn commands_to_a_fallen_character_are_accepted_and_change_nothing_as_in_footwork_embed() {
    let mut app = app();
    // `get_up` off: it stays down.
    let mut biped = Biped::default();
    biped.params.get_up = false;
    let (e, push_at) = shoved_down(&mut app, &biped);
    let command_at = steps_of(&app, e);
    let walk = BipedCommand::Walk {
        velocity_xz_mps: Vec2::new(0.0, 1.0),
    };
    app.world_mut().entity_mut(e).insert(walk.clone());
    run_to(&mut app, 500);
    let state = app.world().get::<BipedState>(e).unwrap();
    assert!(state.fallen && !state.stopped);
    assert!(state.controller.is_down(), "{:?}", state.controller);
    assert!(app.world().resource::<Received>().faults.is_empty());
    let total = steps_of(&app, e);
    let sim = shoved_reference(&biped, push_at, command_at, total);
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.digest(), sim.digest());
    // Lying still on the ground: the command moved nothing.
    assert!(
        state.com_velocity_mps().length() < 0.05,
        "{}",
        state.com_velocity_mps()
    );
}

#[test]
fn a_knocked_down_biped_gets_up_by_default_and_walks_on_its_command() {
    let mut app = app();
    // A game's biped gets up (footwork's host default).
    let biped = Biped::default();
    assert!(biped.params.get_up);
    let (e, push_at) = shoved_down(&mut app, &biped);
    let command_at = steps_of(&app, e);
    app.world_mut().entity_mut(e).insert(BipedCommand::Walk {
        velocity_xz_mps: Vec2::new(0.0, 1.0),
    });
    // Down, then getting up, then walking: every state seen in order, once.
    let mut seen: Vec<&'static str> = Vec::new();
    for step in 401..=1200 {
        run_to(&mut app, step);
        let name = match app.world().get::<BipedState>(e).unwrap().controller {
            Controller::Falling { .. } => "falling",
            Controller::Lying { .. } => "lying",
            Controller::GettingUp { .. } => "getting up",
            Controller::Walking | Controller::Running => "up",
        };
        if seen.last() != Some(&name) {
            seen.push(name);
        }
    }
    assert_eq!(seen.last(), Some(&"up"), "{seen:?}");
    assert!(seen.contains(&"getting up"), "{seen:?}");
    let state = app.world().get::<BipedState>(e).unwrap();
    assert!(state.fallen && !state.stopped);
    // Walking on the command again (1 m/s along +z).
    assert!(
        state.com_velocity_mps().z > 0.5,
        "{}",
        state.com_velocity_mps()
    );
    let total = steps_of(&app, e);
    let sim = shoved_reference(&biped, push_at, command_at, total);
    assert_eq!(
        app.world().resource::<FootworkWorld>().digest(),
        sim.digest()
    );
}

#[test]
fn pulls_act_as_footwork_embeds_and_a_zero_pull_removes_them() {
    let mut app = app();
    let biped = Biped::default();
    let e = app.world_mut().spawn(biped.clone()).id();
    run_to(&mut app, 10);
    let at = steps_of(&app, e);
    let force = Vec3::new(0.0, 0.0, 40.0);
    app.world_mut().write_message(PullBiped {
        entity: e,
        force_n: force,
    });
    run_to(&mut app, 200);
    let off_at = steps_of(&app, e);
    app.world_mut().write_message(PullBiped {
        entity: e,
        force_n: Vec3::ZERO,
    });
    run_to(&mut app, 300);
    let total = steps_of(&app, e);
    let mut sim = reference(&biped, &BipedCommand::Stand, at);
    sim.set_pull(0, fw(force)).unwrap();
    sim.step(off_at - at).unwrap();
    sim.set_pull(0, DVec3::ZERO).unwrap();
    sim.step(total - off_at).unwrap();
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.digest(), sim.digest());
    // The pull did act: without it the state differs.
    assert_ne!(
        world.digest(),
        reference(&biped, &BipedCommand::Stand, total).digest()
    );
}

#[test]
fn in_another_schedule_the_plugin_steps_once_per_run_and_draws_the_last_step() {
    let mut app = crate::common::app_with(
        FootworkPlugin::new(Update),
        std::time::Duration::from_millis(40),
    );
    let (b, c) = cast().remove(0);
    let e = app.world_mut().spawn((b.clone(), c.clone())).id();
    for _ in 0..60 {
        app.update();
    }
    assert_eq!(steps_of(&app, e), 60);
    let world = app.world().resource::<FootworkWorld>();
    assert_eq!(world.digest(), reference(&b, &c, 60).digest());
    assert_eq!(
        app.world().get::<BipedPose>(e).unwrap().overstep_fraction,
        1.0
    );
    let frame = world.frame(e).unwrap();
    let t = app.world().get::<Transform>(e).unwrap();
    assert_eq!(t.translation, bevy_vec(frame.com_pos_world));
}

#[test]
fn params_changed_on_the_component_reach_the_character() {
    let mut app = app();
    let mut biped = Biped::default();
    let e = app.world_mut().spawn(biped.clone()).id();
    run_to(&mut app, 10);
    biped.params.friction_coefficient = 0.5;
    app.world_mut().entity_mut(e).insert(biped.clone());
    run_to(&mut app, 20);
    let world = app.world().resource::<FootworkWorld>();
    let id = world.character_id(e).unwrap();
    let p = world.simulation().character_params(id).unwrap();
    assert_eq!(p.friction_coefficient, 0.5);
    let _ = (CharacterInit::default(), CharacterParams::default());
}

#[test]
fn the_entity_transform_and_pose_follow_the_character_interpolated() {
    use std::time::Duration;
    // 15 ms frames on 10 ms steps: the overstep alternates between 0.5 and 0.
    let mut app =
        crate::common::app_with(FootworkPlugin::new(FixedUpdate), Duration::from_millis(15));
    let e = app
        .world_mut()
        .spawn((
            Biped::at(Vec2::ZERO, 0.0, 1.0),
            BipedCommand::Walk {
                velocity_xz_mps: Vec2::new(0.0, 1.0),
            },
        ))
        .id();
    let mut seen_half = false;
    for _ in 0..200 {
        app.update();
        let world = app.world().resource::<FootworkWorld>();
        let Some(id) = world.character_id(e) else {
            continue;
        };
        let sim = world.simulation();
        let pose = app.world().get::<BipedPose>(e).unwrap();
        let alpha = pose.overstep_fraction;
        assert!((0.0..1.0).contains(&alpha));
        seen_half |= (alpha - 0.5).abs() < 1e-6;
        let now = sim.frame(id).unwrap().com_pos_world;
        let t = app.world().get::<Transform>(e).unwrap();
        if sim.world().step_index() >= 2 && alpha > 0.0 {
            // Between the last two frames: behind the newest one, by alpha's share of a step.
            let behind = (now.z - f64::from(t.translation.z))
                / (sim.frame(id).unwrap().com_vel_world.z * 0.01);
            // Shown at alpha between the frames: (1 - alpha) of a step's travel behind the
            // newest (to 0.1 of a step: the velocity changes a little within the step).
            assert!(
                (behind - (1.0 - alpha)).abs() < 0.1,
                "{behind} at alpha {alpha}"
            );
        }
        assert_eq!(pose.joints.len(), sim.skeleton(id).unwrap().joint_count());
    }
    assert!(seen_half);
}

#[test]
fn a_crowd_is_posed_on_the_task_pool_with_the_same_bits_and_footsteps_in_biped_order() {
    let mut app = app();
    let count = 2 * footwork_bevy::PARALLEL_MIN_BIPEDS + 3;
    let cast: Vec<(Biped, BipedCommand)> = (0..count)
        .map(|i| {
            let heading = (i as f32 * 2.399).rem_euclid(std::f32::consts::TAU);
            (
                Biped::at(
                    Vec2::new(i as f32 * 1.5, 0.0),
                    heading,
                    0.8 + 0.01 * i as f32,
                ),
                BipedCommand::Walk {
                    velocity_xz_mps: Vec2::new(heading.sin(), heading.cos()) * 1.1,
                },
            )
        })
        .collect();
    let entities = spawn_cast(&mut app, &cast);
    run_to(&mut app, 200);
    let world = app.world().resource::<FootworkWorld>();
    let embed = together(WorldParams::default(), &cast, world.step_index());
    // (Posed after every step from the start, as the plugin poses them: the pose carries the
    // walk-run blend and the lift-off's ease from the frames before.)
    let mut before = Simulation::new(WorldParams::default()).unwrap();
    for (b, c) in &cast {
        let id = before.add_character(b.params.clone(), b.init).unwrap();
        before.set_command(id, core_command(c)).unwrap();
    }
    for k in 0..world.step_index() {
        if k > 0 {
            before.step(1).unwrap();
        }
        for i in 0..cast.len() {
            before.pose(i).unwrap();
        }
    }
    assert_eq!(world.digest(), embed.digest());
    for (i, e) in entities.iter().enumerate() {
        assert_eq!(world.frame(*e).unwrap(), embed.frame(i).unwrap());
        // The pose drawn (computed on the task pool) is footwork-anim's of the frames: with
        // 10 ms frames on 10 ms steps the overstep is 0, which shows the step before the last.
        let pose = app.world().get::<BipedPose>(*e).unwrap();
        assert_eq!(pose.overstep_fraction, 0.0);
        let want = before.pose(i).unwrap();
        assert_eq!(pose.joints.len(), want.world.len());
        for (got, want) in pose.joints.iter().zip(&want.world) {
            // (slerp at 0 may round: 1e-12 is a few ulp)
            assert!((got.translation_m - want.translation_m).length() < 1e-12);
            assert!(got.rotation.dot(want.rotation).abs() > 1.0 - 1e-12);
        }
    }
    let order: std::collections::HashMap<Entity, usize> =
        entities.iter().enumerate().map(|(i, e)| (*e, i)).collect();
    let footsteps = &app.world().resource::<Received>().footsteps;
    assert!(footsteps.len() > count * 4);
    for w in footsteps.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(
            a.step < b.step || (a.step == b.step && order[&a.entity] <= order[&b.entity]),
            "out of order: {a:?} then {b:?}"
        );
    }
}

/// Two bipeds walking side by side on a sprung bridge over a drop, and a third on the bank.
fn bridge_cast() -> Vec<(Biped, BipedCommand)> {
    let walk = BipedCommand::Walk {
        velocity_xz_mps: Vec2::new(0.0, 0.6),
    };
    vec![
        (Biped::at(Vec2::new(-0.25, 2.4), 0.0, 0.9), walk.clone()),
        (Biped::at(Vec2::new(0.25, 2.6), 0.0, 0.9), walk.clone()),
        (Biped::at(Vec2::new(3.0, 0.0), 0.0, 0.9), walk),
    ]
}

fn bridge_params() -> WorldParams {
    WorldParams {
        bridge: Some(footwork_bevy::BridgeParams::default()),
        terrain: footwork_bevy::terrain_of(&[Ground::Flat { height_m: -1.0 }]).unwrap(),
        ..WorldParams::default()
    }
}

#[test]
fn bipeds_share_a_bridge_as_in_one_footwork_embed_world_and_one_can_leave_it() {
    let plugin = FootworkPlugin::new(FixedUpdate)
        .with_ground(&[Ground::Flat { height_m: -1.0 }])
        .unwrap()
        .with_world_params(WorldParams {
            bridge: bridge_params().bridge,
            ..WorldParams::default()
        })
        .unwrap();
    let mut app = crate::common::app_with(plugin, std::time::Duration::from_millis(10));
    let cast = bridge_cast();
    let entities = spawn_cast(&mut app, &cast);
    run_to(&mut app, 200);
    let world = app.world().resource::<FootworkWorld>();
    let steps = world.step_index();
    let embed = together(bridge_params(), &cast, steps);
    assert_eq!(world.digest(), embed.digest());
    // They step on the planks, and through them on each other: the first does not walk as
    // it would alone on the bridge.
    let footsteps = &app.world().resource::<Received>().footsteps;
    for e in &entities[..2] {
        assert!(footsteps
            .iter()
            .any(|f| f.entity == *e && matches!(f.support, SupportBody::Plank(_))));
    }
    let alone = together(bridge_params(), &cast[..1], steps);
    assert_ne!(world.frame(entities[0]).unwrap(), alone.frame(0).unwrap());
    assert!(!app.world().get::<BipedState>(entities[0]).unwrap().fallen);
    // The second one despawned: the bridge keeps what it did, the others go on as in
    // footwork-embed's world with it removed at the same step.
    app.world_mut().despawn(entities[1]);
    run_to(&mut app, 350);
    let world = app.world().resource::<FootworkWorld>();
    let mut embed = together(bridge_params(), &cast, steps);
    embed.remove_character(1).unwrap();
    embed.step(world.step_index() - steps).unwrap();
    assert_eq!(world.digest(), embed.digest());
    assert_eq!(world.simulation().character_ids(), &[0, 2]);
}
