//! Writes the GLB a CLI report embeds (`footwork_anim::to_glb`: the skinned body, the world,
//! one animation clip) for a built-in scenario, so the report player is tested on the real
//! thing:
//!
//! ```text
//! cargo run --release -p footwork-wasm --example report_glb -- SCENARIO SECONDS OUT.glb
//! ```

use footwork_anim::{record_steps, to_glb, WorldGeometry};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, seconds, out] = args.as_slice() else {
        return Err("usage: report_glb SCENARIO SECONDS OUT.glb".into());
    };
    let mut scene = footwork_scenes::builtin(name)?.build()?;
    let steps = (seconds.parse::<f64>()? / scene.world.dt_s()).round() as u64;
    let recording = record_steps(&mut scene.world, 0, steps, 2)?;
    let glb = to_glb(&recording, &WorldGeometry::from_world(&scene.world))?;
    std::fs::write(out, &glb)?;
    println!(
        "{out}: {} bytes, {} frames",
        glb.len(),
        recording.frame_count()
    );
    Ok(())
}
