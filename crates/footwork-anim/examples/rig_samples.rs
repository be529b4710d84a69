//! Writes the sample characters of every convention (`footwork_anim::rig::sample`) into a
//! folder, each as it was made (`NAME.glb`, `NAME.gltf`, `NAME.bvh`) and after a simulated
//! 3 s walk retargeted onto it (`NAME-walk.glb`, `NAME-walk.gltf`, `NAME-walk.bvh`), for the
//! glTF validator (`scripts/test-gltf.sh`) and for a look in a viewer.
//!
//! `cargo run --release -p footwork-anim --example rig_samples -- OUT_DIR`

use std::path::PathBuf;

use footwork_anim::rig::sample::{ArmRest, BoneAxes, Naming, SampleRig};
use footwork_anim::rig::{rig_bvh, write_rig_gltf, BoneMap, Retargeter, Rig, RigClip};
use footwork_anim::{pose_from_frame, PoseStyle, Recorder};
use footwork_core::glam::DVec3;
use footwork_core::{CharacterInit, Command, World, WorldParams};

/// Simulated steps of the walk, and the stride of the clip's frames (100 Hz / 3).
const STEPS: u64 = 300;
const STRIDE: u32 = 3;

fn samples() -> Vec<(&'static str, SampleRig)> {
    let base = SampleRig::default();
    vec![
        (
            "mixamo",
            SampleRig {
                centimetres: true,
                scaled_armature: true,
                root_offset_m: DVec3::new(1.0, 0.0, 0.0),
                ..base
            },
        ),
        (
            "rigify",
            SampleRig {
                naming: Naming::Rigify,
                arms: ArmRest::APose,
                ..base
            },
        ),
        (
            "unreal",
            SampleRig {
                naming: Naming::Unreal,
                axes: BoneAxes::AlongX,
                centimetres: true,
                ..base
            },
        ),
        (
            "vrm",
            SampleRig {
                naming: Naming::Vrm,
                facing_yaw_rad: core::f64::consts::PI,
                leg_length_m: 0.8,
                ..base
            },
        ),
        (
            "cmu",
            SampleRig {
                naming: Naming::Cmu,
                axes: BoneAxes::Scene,
                arms: ArmRest::Down,
                ..base
            },
        ),
        (
            "footwork",
            SampleRig {
                naming: Naming::Footwork,
                axes: BoneAxes::Scene,
                arms: ArmRest::Down,
                ..base
            },
        ),
    ]
}

fn walk_clip(target: &Retargeter) -> Result<RigClip, Box<dyn std::error::Error>> {
    let mut world = World::new(WorldParams::default())?;
    let id = world.add_character(
        target.measure().character_params(),
        CharacterInit::default(),
    )?;
    world.set_command(
        id,
        Command::Velocity {
            velocity_mps: DVec3::new(0.0, 0.0, 1.0),
        },
    )?;
    let mut recorder =
        Recorder::with_skeleton(&world, id, STRIDE, target.proxy_skeleton().clone())?;
    for _ in 0..STEPS {
        world.step()?;
        recorder.observe(&world)?;
    }
    let recording = recorder.finish();
    let mut frames = Vec::with_capacity(recording.frames.len());
    for f in &recording.frames {
        frames.push(target.pose(&pose_from_frame(
            &recording.skeleton,
            f,
            &PoseStyle::default(),
        )?)?);
    }
    Ok(RigClip {
        name: "walk".into(),
        frame_time_s: recording.frame_time_s(),
        frames,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: rig_samples OUT_DIR")?,
    );
    std::fs::create_dir_all(&out)?;
    for (name, sample) in samples() {
        let (glb, gltf) = (sample.to_glb(), sample.to_gltf());
        std::fs::write(out.join(format!("{name}.glb")), &glb)?;
        std::fs::write(out.join(format!("{name}.gltf")), &gltf)?;
        std::fs::write(out.join(format!("{name}.bvh")), sample.to_bvh())?;
        for (ext, rig) in [
            ("glb", Rig::from_glb(&glb)?),
            ("gltf", Rig::from_gltf(&gltf)?),
        ] {
            let target = Retargeter::new(rig.clone(), &BoneMap::detect(&rig)?)?;
            let clip = walk_clip(&target)?;
            let bytes = write_rig_gltf(
                &rig,
                std::slice::from_ref(&clip),
                &target.driven_bones(),
                target.hips_bone(),
            )?;
            std::fs::write(out.join(format!("{name}-walk.{ext}")), bytes)?;
            if ext == "glb" {
                std::fs::write(
                    out.join(format!("{name}-walk.bvh")),
                    rig_bvh(&rig, &clip, target.hips_bone())?,
                )?;
            }
        }
    }
    Ok(())
}
