//! The ground the host describes: accepted shapes become footwork's terrain (the bipeds
//! stand on it and footsteps name the piece), the others are refused with the piece and the
//! reason.

use bevy::prelude::*;
use footwork_bevy::prelude::*;
use footwork_bevy::terrain_of;

use crate::common::{app_with, run_to, Received};

fn refused(pieces: &[Ground]) -> String {
    terrain_of(pieces)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
}

#[test]
fn shapes_footworks_terrain_cannot_hold_are_refused_naming_the_piece() {
    let flat = Ground::Flat { height_m: 0.0 };
    let boxed = |rotation: Quat, center_y: f32| Ground::Box {
        center_m: Vec3::new(2.0, center_y, 0.0),
        half_extents_m: Vec3::new(1.0, 0.25, 0.5),
        rotation,
    };
    let tilted = refused(&[flat.clone(), boxed(Quat::from_rotation_x(0.3), 0.25)]);
    assert!(
        tilted.starts_with("ground[1]: a box tilted 0.3000 rad"),
        "{tilted}"
    );
    let turned = refused(&[flat.clone(), boxed(Quat::from_rotation_y(0.5), 0.25)]);
    assert!(
        turned.contains("ground[1]: a box turned 0.5000 rad"),
        "{turned}"
    );
    let floating = refused(&[flat.clone(), boxed(Quat::IDENTITY, 1.0)]);
    assert!(floating.contains("floats above the ground"), "{floating}");
    let short = refused(&[Ground::Heightfield {
        origin_xz_m: Vec2::ZERO,
        cell_m: 1.0,
        columns: 3,
        rows: 3,
        heights_m: vec![0.0; 8],
    }]);
    assert_eq!(
        short,
        "ground[0].heightfield.heights_m.len() = 8: allowed exactly nx * nz = 9"
    );
    let nan = refused(&[
        flat.clone(),
        Ground::Stairs {
            start_xz_m: Vec2::ZERO,
            heading_rad: 0.0,
            rise_m: f32::NAN,
            run_m: 0.3,
            steps_up: 4,
            top_length_m: 1.0,
            steps_down: 0,
        },
    ]);
    assert!(nan.starts_with("ground[1].stairs.rise_m = NaN"), "{nan}");
    let negative = refused(&[boxed(Quat::IDENTITY, 0.25), Ground::Flat { height_m: 0.0 }]);
    assert!(
        negative.is_empty(),
        "a box standing on the ground: {negative}"
    );
    let bad_size = refused(&[Ground::Box {
        center_m: Vec3::ZERO,
        half_extents_m: Vec3::new(-1.0, 1.0, 1.0),
        rotation: Quat::IDENTITY,
    }]);
    assert!(bad_size.contains("half_extents_m.x = -1"), "{bad_size}");
    // The plugin's builder refuses them too, and the world refuses a change with bipeds.
    assert!(FootworkPlugin::new(FixedUpdate)
        .with_ground(&[flat, boxed(Quat::from_rotation_x(0.3), 0.25)])
        .is_err());
}

#[test]
fn a_quarter_turned_box_swaps_its_extents() {
    let t = terrain_of(&[
        Ground::Flat { height_m: 0.0 },
        Ground::Box {
            center_m: Vec3::new(0.0, 0.1, 0.0),
            half_extents_m: Vec3::new(2.0, 0.1, 0.5),
            rotation: Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
        },
    ])
    .unwrap();
    // Turned a quarter: 0.5 m along x, 2 m along z.
    assert!((t.height(0.0, 1.9) - 0.2).abs() < 1e-6);
    assert_eq!(t.height(1.0, 0.0), 0.0);
}

#[test]
fn bipeds_stand_on_the_ground_given_and_footsteps_name_the_piece() {
    let ground = [
        Ground::Flat { height_m: 0.0 },
        Ground::Box {
            center_m: Vec3::new(0.0, 0.05, 3.0),
            half_extents_m: Vec3::new(2.0, 0.05, 1.0),
            rotation: Quat::IDENTITY,
        },
    ];
    let plugin = FootworkPlugin::new(FixedUpdate)
        .with_ground(&ground)
        .unwrap();
    let mut app = app_with(plugin, std::time::Duration::from_millis(10));
    let e = app
        .world_mut()
        .spawn((
            Biped::at(Vec2::ZERO, 0.0, 0.9),
            BipedCommand::FollowPath {
                waypoints_xz_m: vec![Vec2::new(0.0, 3.0)],
                speed_mps: 0.8,
            },
        ))
        .id();
    run_to(&mut app, 800);
    let state = app.world().get::<BipedState>(e).unwrap();
    assert!(!state.fallen);
    let footsteps = &app.world().resource::<Received>().footsteps;
    let on_box: Vec<&Footstep> = footsteps
        .iter()
        .filter(|f| f.ground_piece == Some(1))
        .collect();
    assert!(!on_box.is_empty(), "no step on the box");
    for f in &on_box {
        assert!((f.position_m.y - 0.1).abs() < 0.02, "{:?}", f.position_m);
    }
    assert!(footsteps.iter().any(|f| f.ground_piece == Some(0)));
    // The ground cannot change under existing bipeds.
    let mut world = app.world_mut().resource_mut::<FootworkWorld>();
    let err = world
        .set_ground(&[Ground::Flat { height_m: 1.0 }])
        .unwrap_err();
    assert_eq!(err, GroundError::BipedsExist { count: 1 });
}
