//! A real glTF scene: a sample rig written as a `.glb` file, loaded by Bevy's asset server
//! and glTF loader and spawned under the biped by `WorldAssetRoot` (0.18's `SceneRoot`), binds
//! by bone name, and its bones' world transforms are footwork-anim's retargeted pose of the
//! same frames, read from the same file.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use bevy::asset::{AssetPlugin, AssetServer};
use bevy::gltf::{GltfAssetLabel, GltfPlugin};
use bevy::image::ImagePlugin;
use bevy::mesh::MeshPlugin;
use bevy::prelude::*;
use bevy::world_serialization::{WorldAssetRoot, WorldSerializationPlugin};
use footwork_anim::rig::sample::{Naming, SampleRig};
use footwork_anim::rig::Rig;
use footwork_bevy::footwork_embed::glam::DVec2;
use footwork_bevy::footwork_embed::CharacterInit;
use footwork_bevy::prelude::*;

use crate::common::{app_with, has_character};
use crate::rig::{assert_bones_follow, Expected};

/// The longest the asset server may take to load and spawn the scene (a few milliseconds
/// here; the margin is for a loaded machine). Loading is asynchronous, so the test waits for
/// it in wall time.
const LOAD_TIMEOUT: Duration = Duration::from_secs(30);

/// A directory of its own under the system's temporary directory, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let path = std::env::temp_dir().join(format!(
            "footwork-bevy-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Registers for reflection the components a glTF scene's entities hold, which the scene
/// spawner copies by reflection: without Bevy's `reflect_auto_register` feature (it rebuilds
/// every Bevy crate), the plugins that own them do not register them, so the test does.
fn register_scene_components(app: &mut App) {
    use bevy::gltf::{GltfMaterialName, GltfMeshName};
    use bevy::mesh::skinning::SkinnedMesh;
    use bevy::mesh::Mesh3d;
    use bevy::transform::components::TransformTreeChanged;
    use bevy_camera::primitives::Aabb;
    use bevy_camera::visibility::{
        DynamicSkinnedMeshBounds, InheritedVisibility, ViewVisibility, Visibility,
    };
    app.register_type::<Name>()
        .register_type::<ChildOf>()
        .register_type::<Children>()
        .register_type::<Transform>()
        .register_type::<GlobalTransform>()
        .register_type::<TransformTreeChanged>()
        .register_type::<Visibility>()
        .register_type::<InheritedVisibility>()
        .register_type::<ViewVisibility>()
        .register_type::<DynamicSkinnedMeshBounds>()
        .register_type::<Aabb>()
        .register_type::<Mesh3d>()
        .register_type::<SkinnedMesh>()
        .register_type::<GltfMeshName>()
        .register_type::<GltfMaterialName>();
}

fn check_loaded_scene(sample: SampleRig, frame: Duration, updates: usize) {
    let glb = sample.to_glb();
    let dir = TempDir::new("gltf");
    std::fs::write(dir.0.join("character.glb"), &glb).unwrap();
    let expected = Expected::of(Rig::from_glb(&glb).unwrap(), None);

    let mut app = app_with(FootworkPlugin::new(FixedUpdate), frame);
    app.add_plugins((
        AssetPlugin {
            file_path: dir.0.to_string_lossy().into_owned(),
            ..AssetPlugin::default()
        },
        ImagePlugin::default(),
        MeshPlugin,
        WorldSerializationPlugin,
        GltfPlugin::default(),
    ));
    register_scene_components(&mut app);
    // `App::run` would: the glTF loader is registered in `GltfPlugin::finish`.
    app.finish();
    app.cleanup();
    let init = CharacterInit {
        position_xz: DVec2::new(-0.5, 1.5),
        heading_rad: -0.3,
        ..CharacterInit::default()
    };
    let velocity = Vec2::new(-0.4, 1.1);
    let scene = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset("character.glb"));
    let biped = app
        .world_mut()
        .spawn((
            Biped {
                init,
                ..Biped::default()
            },
            BipedRig::default(),
            BipedCommand::Walk {
                velocity_xz_mps: velocity,
            },
            WorldAssetRoot(scene.clone()),
        ))
        .id();
    // Until the file is read and its scene spawned, the biped has no character.
    let scene_handle = scene;
    let start = Instant::now();
    while !has_character(&app, biped) {
        if start.elapsed() > LOAD_TIMEOUT {
            let server = app.world().resource::<AssetServer>();
            panic!(
                "the scene was not loaded and bound: {:?}; {} children",
                server.get_load_state(&scene_handle),
                app.world().get::<Children>(biped).map_or(0, |c| c.len())
            );
        }
        std::thread::sleep(Duration::from_millis(1));
        app.update();
    }
    for _ in 0..updates {
        app.update();
    }
    // The bones, found as a game finds them: by their `Name` among the biped's descendants.
    let mut by_name = std::collections::HashMap::new();
    let mut stack = vec![biped];
    while let Some(e) = stack.pop() {
        for &child in app.world().get::<Children>(e).into_iter().flatten() {
            stack.push(child);
            if let Some(name) = app.world().get::<Name>(child) {
                let previous = by_name.insert(name.as_str().to_string(), child);
                assert!(previous.is_none(), "two nodes named {name}");
            }
        }
    }
    let bone_entities: Vec<Entity> = expected
        .retargeter
        .rig()
        .bones()
        .iter()
        .map(|b| {
            *by_name
                .get(&b.name)
                .unwrap_or_else(|| panic!("bone {} not spawned", b.name))
        })
        .collect();
    assert_bones_follow(&app, biped, &expected, &bone_entities, init, velocity);
}

#[test]
fn a_glb_loaded_by_the_asset_server_binds_and_its_bones_follow_the_retargeted_pose() {
    check_loaded_scene(SampleRig::default(), Duration::from_millis(10), 120);
}

#[test]
fn a_loaded_rigify_scene_in_centimetres_is_interpolated_at_another_frame_rate() {
    let sample = SampleRig {
        naming: Naming::Rigify,
        leg_length_m: 0.85,
        centimetres: true,
        scaled_armature: true,
        facing_yaw_rad: std::f64::consts::PI,
        ..SampleRig::default()
    };
    check_loaded_scene(sample, Duration::from_millis(17), 90);
}
