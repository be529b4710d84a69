//! Prints, for every built-in scenario (or those named on the command line), the step index
//! and trajectory digest (`footwork_core::world_digest`) of the last frame of the scenario's
//! native run by the CLI's runner (`footwork_scenes::run_scene`), with the viewer's defaults
//! (`footwork_wasm::viewer_defaults`: `get_up` on where the scenario does not set it), as the
//! viewer builds it:
//!
//! ```text
//! NAME STEP DIGEST
//! ```
//!
//! `scripts/test-viewer.sh` compares this with the same numbers from the .wasm under Node.

use footwork_core::{world_digest, World};
use footwork_scenes::{builtin, builtin_names, run_scene, Observer};
use footwork_wasm::viewer_defaults;

/// Keeps the (step index, digest) of the last frame it was shown.
struct LastDigest(u64, u64);

impl Observer for LastDigest {
    fn on_frame(&mut self, world: &World) {
        self.0 = world.step_index();
        self.1 = world_digest(world);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<String> = if args.is_empty() {
        builtin_names().into_iter().map(str::to_string).collect()
    } else {
        args
    };
    for name in names {
        let scene = match builtin(&name).and_then(|mut s| {
            viewer_defaults(&mut s);
            s.build()
        }) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        };
        let mut last = LastDigest(0, 0);
        run_scene(scene, &mut last);
        println!("{name} {} {:016x}", last.0, last.1);
    }
}
