//! The Rust twin of `examples/c/walk.c`: runs the built-in scenario `walk_path` through the
//! embedding API and prints the same lines (steps, final CoM, touchdowns, gait, digest), so that
//! `scripts/test-capi.sh` can compare the two outputs byte for byte.
//!
//! ```text
//! cargo run --release -p footwork-embed --example walk
//! ```

use footwork_embed::{FootstepKind, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut sim = Simulation::from_builtin("walk_path")?;
    let total = sim.scenario_step_count();
    let mut done = 0;
    let mut touchdowns = 0;
    let mut first_second_gait = "none";
    // One second (100 steps) at a time, draining the footstep events, as the C example does.
    while done < total {
        let n = (total - done).min(100);
        sim.step(n)?;
        done += n;
        if done == 100 {
            first_second_gait = sim.frame(0)?.gait.name();
        }
        touchdowns += sim
            .drain_events(usize::MAX)
            .iter()
            .filter(|e| e.kind == FootstepKind::Touchdown)
            .count();
    }
    let frame = sim.frame(0)?;
    let goal = sim.world().character(0).map(|c| c.state.goal_reached);
    let p = frame.com_pos_world;
    println!("steps {done}");
    println!("com {:.9} {:.9} {:.9}", p.x, p.y, p.z);
    println!(
        "touchdowns {touchdowns} goal_reached {}",
        u32::from(goal == Some(true))
    );
    println!(
        "gait at 1 s {first_second_gait}, at the end {}",
        frame.gait.name()
    );
    println!("digest {:016x}", sim.digest());
    Ok(())
}
