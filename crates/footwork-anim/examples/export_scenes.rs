//! Writes GLB (and BVH, CSV) files of three scenes for the glTF validator test
//! (`scripts/test-gltf.sh`): a walk on flat ground, a walk up and down 5 stairs of 0.15 m,
//! and a walk across the sprung-plank bridge.
//!
//! Usage: `cargo run -p footwork-anim --example export_scenes -- OUT_DIR`

use std::path::Path;
use std::process::ExitCode;

use footwork_anim::{record_steps, to_bvh, to_csv, to_glb, BvhOptions, WorldGeometry};
use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{
    BridgeParams, CharacterInit, CharacterParams, Command, Terrain, TerrainPiece, World,
    WorldParams,
};

/// Simulated time of each scene, steps of 0.01 s.
const STEPS: u64 = 600;
/// One recorded frame every this many steps (33 frames per second at dt 0.01 s).
const STRIDE: u32 = 3;

/// A world with one character walking at 1 m/s along +Z from `start_z`.
fn walking_world(params: WorldParams, start_z: f64) -> Result<(World, usize), String> {
    let mut world = World::new(params).map_err(|e| e.to_string())?;
    let init = CharacterInit {
        position_xz: DVec2::new(0.0, start_z),
        ..CharacterInit::default()
    };
    let id = world
        .add_character(CharacterParams::default(), init)
        .map_err(|e| e.to_string())?;
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 1.0),
            },
        )
        .map_err(|e| e.to_string())?;
    Ok((world, id))
}

fn scenes() -> Result<Vec<(&'static str, World, usize)>, String> {
    let (walk, walk_id) = walking_world(WorldParams::default(), 0.0)?;
    let stairs_terrain = Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Stairs {
                start_xz: DVec2::new(0.0, 1.5),
                heading_rad: 0.0,
                rise_m: 0.15,
                run_m: 0.35,
                steps_up: 5,
                top_length_m: 1.0,
                steps_down: 5,
            },
        ],
    };
    let (stairs, stairs_id) = walking_world(
        WorldParams {
            terrain: stairs_terrain,
            ..WorldParams::default()
        },
        0.0,
    )?;
    let bridge_params = BridgeParams::default();
    let (bridge, bridge_id) = walking_world(
        WorldParams {
            terrain: bridge_params.ravine_terrain(2.0, 4.0, 6.0),
            bridge: Some(bridge_params),
            ..WorldParams::default()
        },
        0.5,
    )?;
    Ok(vec![
        ("walk", walk, walk_id),
        ("stairs", stairs, stairs_id),
        ("bridge", bridge, bridge_id),
    ])
}

fn run(out_dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    for (name, mut world, id) in scenes()? {
        // Record the walk; a fall is part of the motion, a diverged simulation is an error.
        let recording =
            record_steps(&mut world, id, STEPS, STRIDE).map_err(|e| format!("{name}: {e}"))?;
        let geometry = WorldGeometry::from_world(&world);
        let glb = to_glb(&recording, &geometry).map_err(|e| format!("{name}: {e}"))?;
        let bvh = to_bvh(&recording, BvhOptions::default()).map_err(|e| format!("{name}: {e}"))?;
        let last = recording
            .frames
            .last()
            .map(|f| f.com_pos_world)
            .unwrap_or_default();
        for (ext, bytes) in [
            ("glb", glb),
            ("bvh", bvh.into_bytes()),
            ("csv", to_csv(&recording).into_bytes()),
        ] {
            let path = out_dir.join(format!("{name}.{ext}"));
            std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        println!(
            "{name}: {} frames, CoM ends at ({:.2}, {:.2}, {:.2}){}",
            recording.frame_count(),
            last.x,
            last.y,
            last.z,
            recording
                .frames
                .last()
                .and_then(|f| f.fall_time_s)
                .map_or(String::new(), |t| format!(", fell at {t:.2} s"))
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let Some(out_dir) = std::env::args_os().nth(1) else {
        eprintln!("usage: export_scenes OUT_DIR");
        return ExitCode::from(2);
    };
    match run(Path::new(&out_dir)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("export_scenes: {e}");
            ExitCode::FAILURE
        }
    }
}
