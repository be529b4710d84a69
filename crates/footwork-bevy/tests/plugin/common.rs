//! What the tests share: a headless app stepping footwork once per update, and the
//! footstep messages it received.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use footwork_bevy::prelude::*;

/// The footstep and fault messages read in `Update`, in the order they were read.
#[derive(Resource, Default)]
pub struct Received {
    pub footsteps: Vec<Footstep>,
    pub faults: Vec<BipedFault>,
}

fn record(
    mut footsteps: MessageReader<Footstep>,
    mut faults: MessageReader<BipedFault>,
    mut received: ResMut<Received>,
) {
    received.footsteps.extend(footsteps.read().copied());
    received.faults.extend(faults.read().cloned());
}

/// An app with `plugin` whose clock advances by `frame` per update.
pub fn app_with(plugin: FootworkPlugin, frame: Duration) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin, plugin))
        .insert_resource(TimeUpdateStrategy::ManualDuration(frame))
        .init_resource::<Received>()
        .add_systems(Update, record);
    app
}

/// An app on flat ground whose clock advances one footwork step (10 ms) per update.
pub fn app() -> App {
    app_with(FootworkPlugin::new(FixedUpdate), Duration::from_millis(10))
}

/// Updates until the plugin has taken `steps` steps in all (at most twice that many updates).
pub fn run_to(app: &mut App, steps: u64) {
    for _ in 0..2 * steps + 2 {
        if app.world().resource::<FootworkWorld>().step_index() >= steps {
            return;
        }
        app.update();
    }
    panic!("the plugin did not reach step {steps}");
}

/// The number of steps `entity`'s character has taken (0 without one).
pub fn steps_of(app: &App, entity: Entity) -> u64 {
    let world = app.world().resource::<FootworkWorld>();
    world
        .added_at_step(entity)
        .map_or(0, |added| world.step_index() - added)
}

/// Whether `entity` has a character in the plugin's world.
pub fn has_character(app: &App, entity: Entity) -> bool {
    app.world()
        .resource::<FootworkWorld>()
        .character_id(entity)
        .is_some()
}

/// Bevy's vector as footwork's (glam versions differ).
pub fn fw(v: Vec3) -> footwork_bevy::footwork_embed::glam::DVec3 {
    footwork_bevy::footwork_embed::glam::DVec3::from_array(v.to_array().map(f64::from))
}

/// Bevy's rotation as footwork's.
pub fn fw_quat(q: Quat) -> footwork_bevy::footwork_embed::glam::DQuat {
    footwork_bevy::footwork_embed::glam::DQuat::from_array(q.to_array().map(f64::from))
}

/// footwork's vector as Bevy's.
pub fn bevy_vec(v: footwork_bevy::footwork_embed::glam::DVec3) -> Vec3 {
    Vec3::from_array(v.to_array().map(|x| x as f32))
}
