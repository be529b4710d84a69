//! Click on the ground to walk there, WASD to steer, space to push, C for a crowd of a
//! hundred. The bipeds are drawn as footwork's mannequin with gizmos (the plugin's
//! `MannequinPlugin`, from their `BipedPose`); footsteps flash where they land.
//!
//! `cargo run --release -p footwork-bevy --features render --example walk` (needs a display).

use bevy::color::palettes::css;
use bevy::prelude::*;
use footwork_bevy::prelude::*;

/// The biped the keys and clicks steer.
#[derive(Component)]
struct Player;

/// Walking speed of the player, m/s.
const PLAYER_SPEED_MPS: f32 = 1.3;
/// The push of the space bar: N for s, sideways at the chest.
const PUSH_FORCE_N: f32 = 250.0;
const PUSH_DURATION_S: f32 = 0.2;
/// The crowd: how many, and the side of the square they start on, m.
const CROWD_COUNT: usize = 100;
const CROWD_SPACING_M: f32 = 1.2;
/// How long a footstep mark stays, s.
const FOOTSTEP_MARK_S: f32 = 0.6;

/// Recent touchdowns: where and when.
#[derive(Resource, Default)]
struct Marks(Vec<(Vec3, f32)>);

fn main() {
    App::new()
        .add_plugins((
            DefaultPlugins,
            FootworkPlugin::new(FixedUpdate),
            footwork_bevy::MannequinPlugin,
        ))
        .init_resource::<Marks>()
        .add_systems(Startup, setup)
        .add_systems(
            Update,
            (steer, click_to_walk, push, crowd, mark_footsteps, draw),
        )
        .run();
}

fn setup(mut commands: Commands) {
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(0.0, 6.0, -9.0).looking_at(Vec3::new(0.0, 0.8, 2.0), Vec3::Y),
    ));
    commands.spawn((
        Biped::at(Vec2::ZERO, 0.0, 0.9),
        Player,
        footwork_bevy::MannequinColor(css::GOLD.into()),
    ));
}

/// WASD: walk at a velocity relative to the world (W is +Z).
fn steer(keys: Res<ButtonInput<KeyCode>>, mut player: Query<&mut BipedCommand, With<Player>>) {
    let mut v = Vec2::ZERO;
    for (key, dir) in [
        (KeyCode::KeyW, Vec2::Y),
        (KeyCode::KeyS, -Vec2::Y),
        (KeyCode::KeyA, Vec2::X),
        (KeyCode::KeyD, -Vec2::X),
    ] {
        if keys.pressed(key) {
            v += dir;
        }
    }
    let released = [KeyCode::KeyW, KeyCode::KeyS, KeyCode::KeyA, KeyCode::KeyD]
        .iter()
        .any(|k| keys.just_released(*k));
    for mut command in &mut player {
        if v != Vec2::ZERO {
            let walk = BipedCommand::Walk {
                velocity_xz_mps: v.normalize() * PLAYER_SPEED_MPS,
            };
            // Only a new command restarts footwork's steering.
            if *command != walk {
                *command = walk;
            }
        } else if released {
            *command = BipedCommand::Stand;
        }
    }
}

/// A click on the ground: walk there.
fn click_to_walk(
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window>,
    camera: Query<(&Camera, &GlobalTransform)>,
    mut player: Query<&mut BipedCommand, With<Player>>,
) {
    if !buttons.just_pressed(MouseButton::Left) {
        return;
    }
    let (Ok(window), Ok((camera, at))) = (windows.single(), camera.single()) else {
        return;
    };
    let Some(cursor) = window.cursor_position() else {
        return;
    };
    let Ok(ray) = camera.viewport_to_world(at, cursor) else {
        return;
    };
    let Some(d) = ray.intersect_plane(Vec3::ZERO, InfinitePlane3d::new(Vec3::Y)) else {
        return;
    };
    let target = ray.get_point(d);
    for mut command in &mut player {
        *command = BipedCommand::FollowPath {
            waypoints_xz_m: vec![target.xz()],
            speed_mps: PLAYER_SPEED_MPS,
        };
    }
}

/// Space: push the player sideways at the chest.
fn push(
    keys: Res<ButtonInput<KeyCode>>,
    player: Query<Entity, With<Player>>,
    mut pushes: MessageWriter<PushBiped>,
) {
    if keys.just_pressed(KeyCode::Space) {
        for entity in &player {
            pushes.write(PushBiped {
                entity,
                force_n: Vec3::X * PUSH_FORCE_N,
                duration_s: PUSH_DURATION_S,
                point_body_m: Vec3::new(0.0, 0.3, 0.0),
            });
        }
    }
}

/// C: a crowd of a hundred walking in every direction (again: despawn them).
fn crowd(
    keys: Res<ButtonInput<KeyCode>>,
    mut commands: Commands,
    crowd: Query<Entity, (With<Biped>, Without<Player>)>,
) {
    if !keys.just_pressed(KeyCode::KeyC) {
        return;
    }
    if !crowd.is_empty() {
        crowd.iter().for_each(|e| commands.entity(e).despawn());
        return;
    }
    let side = (CROWD_COUNT as f32).sqrt().ceil() as usize;
    for i in 0..CROWD_COUNT {
        let (row, col) = (i / side, i % side);
        let at = Vec2::new(
            (col as f32 - 0.5 * side as f32) * CROWD_SPACING_M,
            6.0 + row as f32 * CROWD_SPACING_M,
        );
        let heading = (i as f32 * 2.399).rem_euclid(std::f32::consts::TAU); // the golden angle: every direction
        let leg_m = 0.8 + 0.2 * ((i * 37 % 11) as f32 / 10.0);
        commands.spawn((
            Biped::at(at, heading, leg_m),
            BipedCommand::Walk {
                velocity_xz_mps: Vec2::new(heading.sin(), heading.cos()) * 0.9,
            },
        ));
    }
}

fn mark_footsteps(
    time: Res<Time>,
    mut footsteps: MessageReader<Footstep>,
    mut marks: ResMut<Marks>,
) {
    let now = time.elapsed_secs();
    marks.0.retain(|(_, t)| now - *t < FOOTSTEP_MARK_S);
    for f in footsteps.read() {
        if f.kind == FootstepKind::Touchdown {
            marks.0.push((f.position_m, now));
        }
    }
}

/// The ground and the footstep marks (the mannequins are `MannequinPlugin`'s).
fn draw(mut gizmos: Gizmos, marks: Res<Marks>) {
    gizmos.grid(
        Isometry3d::from_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
        UVec2::splat(40),
        Vec2::splat(1.0),
        css::DARK_SLATE_GRAY,
    );
    for (p, _) in &marks.0 {
        gizmos.circle(
            Isometry3d::new(
                *p + Vec3::Y * 0.01,
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            ),
            0.06,
            css::ORANGE,
        );
    }
}
