//! The wrapper adds nothing to the model: stepping a built-in scene through [`Sim`] gives the
//! digest of the scenes runner (the CLI's path) at the same step, and the state buffer holds
//! what the core's frame says at the documented offsets.

use footfall_core::world_digest;
use footfall_scenes::{builtin, builtin_names, run_scene, Observer};
use footfall_wasm::{Sim, CHAR_STRIDE, FOOT_OFFSET, FOOT_STRIDE, STATE_HEADER};

struct Frames(Vec<(u64, u64)>);

impl Observer for Frames {
    fn on_frame(&mut self, world: &footfall_core::World) {
        self.0.push((world.step_index(), world_digest(world)));
    }
}

#[test]
fn sim_matches_the_scenes_runner_on_every_builtin() {
    let names = builtin_names();
    assert!(!names.is_empty());
    for name in names {
        let scenario = builtin(name).unwrap();
        let mut frames = Frames(Vec::new());
        run_scene(scenario.build().unwrap(), &mut frames);
        let mut sim = Sim::from_scene(scenario.build().unwrap());
        // Compare at a few frames through the run, the last one included.
        let n = frames.0.len();
        let picks = [n / 4, n / 2, n - 1];
        for &k in &picks {
            let (step, digest) = frames.0[k];
            let now = sim.world().step_index();
            sim.step((step - now) as u32);
            assert_eq!(
                sim.world().step_index(),
                step,
                "{name}: stopped early: {:?}",
                sim.error()
            );
            assert_eq!(
                sim.digest(),
                digest,
                "{name}: digest differs at step {step}"
            );
        }
    }
}

#[test]
fn state_buffer_offsets_match_the_frame() {
    let mut sim = Sim::from_scene(builtin("walk_path").unwrap().build().unwrap());
    sim.step(150);
    let f = sim.world().frame(0).unwrap();
    let b = sim.write_state().to_vec();
    let o = STATE_HEADER;
    assert_eq!(b[2], 1.0);
    assert_eq!(&b[o..o + 3], &f.com_pos_world.to_array());
    let right = o + FOOT_OFFSET + FOOT_STRIDE;
    assert_eq!(&b[right..right + 3], &f.feet[1].pos_world.to_array());
    let q = o + FOOT_OFFSET + 2 * FOOT_STRIDE;
    assert_eq!(b[q + 3], f.steps as f64);
    assert_eq!(b[q + 4], f.slips as f64);
    assert!(b.len() >= o + CHAR_STRIDE);
}

#[test]
fn host_commands_replace_the_scenarios_and_pushes_make_steps() {
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    sim.step(100);
    let steps0 = sim.world().frame(0).unwrap().steps;
    sim.push(
        0,
        footfall_core::glam::DVec3::new(350.0, 0.0, 0.0),
        0.1,
        Default::default(),
    )
    .unwrap();
    sim.step(150);
    assert!(
        sim.world().frame(0).unwrap().steps > steps0,
        "a 35 N s push makes a step"
    );
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    sim.step(10);
    sim.set_path(0, 0.0, 3.0, 1.0).unwrap();
    sim.step(600);
    let z = sim.world().frame(0).unwrap().com_pos_world.z;
    assert!(z > 1.5, "walked toward the clicked point: z = {z}");
    assert!(
        sim.set_params(0, false, 2.0, 5.0, 0.8, true).is_err(),
        "e > 1 is rejected"
    );
}

#[test]
fn body_glb_and_pose_agree_on_the_joints() {
    let mut sim = Sim::from_scene(builtin("walk_path").unwrap().build().unwrap());
    sim.step(50);
    let glb = sim.body_glb(0).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    let joints = sim.skeleton_info(0).len() / footfall_wasm::JOINT_INFO_STRIDE;
    assert!(joints > 10);
    let pose = sim.pose(0).to_vec();
    assert_eq!(pose.len(), 3 + joints * footfall_wasm::JOINT_POSE_STRIDE);
    // The root's world translation is the hips joint's world position.
    assert_eq!(&pose[..3], &pose[3..6]);
}
