//! Bad input never panics: it is a `BipedFault` (and, for a biped that cannot be made, a
//! `BipedRejected`) naming the field, the value and the allowed range, and changes nothing.

use bevy::prelude::*;
use footwork_bevy::prelude::*;
use footwork_bevy::WorldParams;

use crate::common::{app, has_character, run_to, steps_of, Received};

fn fault_texts(app: &App) -> Vec<String> {
    app.world()
        .resource::<Received>()
        .faults
        .iter()
        .map(|f| f.error.to_string())
        .collect()
}

#[test]
fn a_biped_footwork_refuses_is_rejected_with_the_field_and_gets_a_character_once_fixed() {
    let mut app = app();
    let mut bad = Biped::default();
    bad.params.mass_kg = f64::NAN;
    let e = app.world_mut().spawn(bad).id();
    let mut far = Biped::default();
    far.init.position_xz.x = 1e9;
    let f = app.world_mut().spawn(far).id();
    run_to(&mut app, 20);
    assert!(!has_character(&app, e) && !has_character(&app, f));
    let rejected = app.world().get::<BipedRejected>(e).unwrap();
    assert!(rejected.0.to_string().contains("mass_kg"), "{}", rejected.0);
    let texts = fault_texts(&app);
    assert_eq!(texts.len(), 2, "each refused once: {texts:?}");
    assert!(texts
        .iter()
        .any(|t| t.contains("init.position_x") && t.contains("1000000000")));
    // Fixing the component makes the character.
    app.world_mut().entity_mut(e).insert(Biped::default());
    run_to(&mut app, 30);
    assert!(app.world().get::<BipedRejected>(e).is_none());
    assert!(has_character(&app, e));
}

#[test]
fn bad_commands_pushes_and_pulls_are_faults_that_change_nothing() {
    let mut app = app();
    let e = app
        .world_mut()
        .spawn((
            Biped::default(),
            BipedCommand::Walk {
                velocity_xz_mps: Vec2::new(0.0, 1.0),
            },
        ))
        .id();
    run_to(&mut app, 50);
    for command in [
        BipedCommand::Walk {
            velocity_xz_mps: Vec2::new(f32::NAN, 0.0),
        },
        BipedCommand::Walk {
            velocity_xz_mps: Vec2::new(0.0, 500.0),
        },
        BipedCommand::FollowPath {
            waypoints_xz_m: vec![],
            speed_mps: 1.0,
        },
        BipedCommand::FollowPath {
            waypoints_xz_m: vec![Vec2::new(f32::INFINITY, 0.0)],
            speed_mps: 1.0,
        },
        BipedCommand::FollowPath {
            waypoints_xz_m: vec![Vec2::new(1.0, 1.0)],
            speed_mps: -1.0,
        },
        BipedCommand::Face {
            heading_rad: f32::NAN,
        },
    ] {
        app.world_mut().entity_mut(e).insert(command);
        app.update();
    }
    app.world_mut().write_message(PushBiped {
        entity: e,
        force_n: Vec3::new(f32::NAN, 0.0, 0.0),
        duration_s: 0.1,
        point_body_m: Vec3::ZERO,
    });
    app.world_mut().write_message(PushBiped {
        entity: e,
        force_n: Vec3::X,
        duration_s: -1.0,
        point_body_m: Vec3::ZERO,
    });
    app.world_mut().write_message(PullBiped {
        entity: e,
        force_n: Vec3::splat(f32::INFINITY),
    });
    app.world_mut().write_message(PushBiped {
        entity: Entity::from_raw_u32(12345).unwrap(),
        force_n: Vec3::X,
        duration_s: 0.1,
        point_body_m: Vec3::ZERO,
    });
    let now = steps_of(&app, e);
    run_to(&mut app, now + 5);
    let texts = fault_texts(&app);
    for needle in [
        "command.velocity_mps",
        "command.waypoints.len",
        "command.waypoints[0]",
        "command.speed_mps",
        "command.heading_rad",
        "push",
        "pull",
        "not a biped",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(needle)),
            "no fault names {needle}: {texts:?}"
        );
    }
    assert_eq!(texts.len(), 10, "{texts:?}");
    // The character kept walking on its first command.
    let state = app.world().get::<BipedState>(e).unwrap();
    assert!(!state.fallen && state.com_velocity_mps().z > 0.5);
}

#[test]
fn world_parameters_footwork_refuses_are_an_error_at_build() {
    let params = WorldParams {
        dt_s: 1.0,
        ..WorldParams::default()
    };
    let err = FootworkPlugin::new(FixedUpdate)
        .with_world_params(params)
        .err()
        .unwrap();
    assert!(err.to_string().contains("world.dt_s"), "{err}");
    let params = WorldParams {
        gravity_mps2: f64::NAN,
        ..WorldParams::default()
    };
    assert!(FootworkPlugin::new(FixedUpdate)
        .with_world_params(params)
        .is_err());
}

#[test]
fn the_fixed_clock_runs_at_the_worlds_time_step() {
    let params = WorldParams {
        dt_s: 1.0 / 60.0,
        ..WorldParams::default()
    };
    let plugin = FootworkPlugin::new(FixedUpdate)
        .with_world_params(params)
        .unwrap();
    let app = crate::common::app_with(plugin, std::time::Duration::from_millis(10));
    let fixed = app.world().resource::<Time<Fixed>>();
    assert!((fixed.timestep().as_secs_f64() - 1.0 / 60.0).abs() < 1e-9);
}
