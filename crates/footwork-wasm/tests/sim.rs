//! The wrapper adds nothing to the model but the viewer's `get_up` default: stepping a
//! built-in scene through [`Sim`] gives the digest of the scenes runner (the CLI's path) at
//! the same step, the viewer's build of it ([`Sim::builtin`]) the runner's with
//! [`footwork_wasm::viewer_defaults`], and the state buffer holds what the core's frame says at
//! the documented offsets (the controller's state through a fall and a get-up too).

use footwork_core::glam::DVec3;
use footwork_core::world_digest;
use footwork_scenes::{builtin, builtin_names, run_scene, Observer};
use footwork_wasm::{
    Sim, BOX_STRIDE, CHAR_STRIDE, FOOT_OFFSET, FOOT_STRIDE, GAIT_OFFSET, LAYOUT_VERSION,
    PLANK_STRIDE, ROPE_LEN, ROPE_OFFSET, STATE_HEADER,
};

struct Frames(Vec<(u64, u64)>);

impl Observer for Frames {
    fn on_frame(&mut self, world: &footwork_core::World) {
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
fn state_buffer_carries_the_gait_of_the_commanded_speed() {
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    let gait = |sim: &mut Sim| sim.write_state()[STATE_HEADER + GAIT_OFFSET];
    sim.step(1);
    assert_eq!(gait(&mut sim), 0.0, "standing");
    sim.set_velocity(0, 0.0, 1.0).unwrap();
    sim.step(2);
    assert_eq!(gait(&mut sim), 1.0, "walking at 1 m/s");
    // 3 m/s, the default max_speed_mps, is Froude number 0.92 on a 1 m leg: the command
    // asks for a run, and the character runs at once, its speed rising in the run.
    sim.set_velocity(0, 0.0, 3.0).unwrap();
    sim.step(2);
    assert_eq!(gait(&mut sim), 2.0, "running at once, speeding up");
    sim.step(100);
    assert_eq!(gait(&mut sim), 2.0, "running at 3 m/s");
    assert_eq!(sim.world().frame(0).unwrap().gait.name(), "running");
    // A stop from the run slows through the run-walk transition to a walking stop.
    sim.set_velocity(0, 0.0, 0.0).unwrap();
    let mut seen = vec![2.0];
    for _ in 0..400 {
        sim.step(1);
        let g = gait(&mut sim);
        if seen.last() != Some(&g) {
            seen.push(g);
        }
    }
    assert_eq!(seen, [2.0, 1.0, 0.0], "running, walking, standing again");
}

#[test]
fn state_buffer_carries_the_rope_where_the_core_attaches_it() {
    // drag_box: one character tied to box 0 by a 1.2 m rope, dragging it (taut).
    let mut sim = Sim::from_scene(builtin("drag_box").unwrap().build().unwrap());
    sim.step(300);
    assert_eq!(sim.error(), None);
    let w = sim.world();
    let f = w.frame(0).unwrap();
    let rope = *w.character(0).unwrap().rope().expect("drag_box has a rope");
    let x = w.boxes()[rope.box_id];
    let end = x.pos + DVec3::Y * x.half_extents_m.y;
    let tension = rope
        .force_on_character(f.com_pos_world, f.com_vel_world, end, x.vel)
        .length();
    let b = sim.write_state().to_vec();
    assert_eq!(b[7], LAYOUT_VERSION as f64);
    let (nc, np, nb) = (b[2] as usize, b[3] as usize, b[4] as usize);
    assert_eq!((nc, nb), (1, 1));
    assert_eq!(
        b.len(),
        STATE_HEADER + nc * CHAR_STRIDE + np * PLANK_STRIDE + nb * BOX_STRIDE
    );
    let r = STATE_HEADER + ROPE_OFFSET;
    assert_eq!(b[r], 0.0, "box index");
    assert_eq!(b[r + 1], 1.2, "rest length");
    assert_eq!(b[r + 2], tension);
    assert!(
        tension > 0.0,
        "dragging the box, the rope is taut: {tension} N"
    );
    assert_eq!(&b[r + 3..r + 6], &end.to_array(), "box end");
    // The box end is the box record's bottom centre raised by its half height.
    let bx = STATE_HEADER + nc * CHAR_STRIDE + np * PLANK_STRIDE;
    assert_eq!(b[r + 3], b[bx]);
    assert_eq!(b[r + 4], b[bx + 1] + b[bx + 4]);
    assert_eq!(b[r + 5], b[bx + 2]);

    // walk_path: no rope: -1, then zeros.
    let mut sim = Sim::from_scene(builtin("walk_path").unwrap().build().unwrap());
    sim.step(50);
    let b = sim.write_state().to_vec();
    let r = STATE_HEADER + ROPE_OFFSET;
    assert_eq!(b[r], -1.0);
    assert_eq!(&b[r + 1..r + ROPE_LEN], &[0.0; ROPE_LEN - 1]);
    // The rope follows the desired velocity and the goal-reached flag.
    let c = sim.world().character(0).unwrap();
    assert_eq!(
        &b[r - 4..r - 1],
        &c.state.desired_velocity_mps.to_array(),
        "desired velocity just before the rope"
    );
    assert_eq!(b[r - 1], if c.state.goal_reached { 1.0 } else { 0.0 });
    assert!(
        c.state.desired_velocity_mps.length() > 0.5,
        "walking the path"
    );
    assert_eq!(b.len(), STATE_HEADER + CHAR_STRIDE);
}

#[test]
fn host_commands_replace_the_scenarios_and_pushes_make_steps() {
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    sim.step(100);
    let steps0 = sim.world().frame(0).unwrap().steps;
    sim.push(
        0,
        footwork_core::glam::DVec3::new(350.0, 0.0, 0.0),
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
fn a_divergence_stops_the_sim_and_reaches_the_host_as_text_and_flag() {
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    assert_eq!(sim.write_state()[6], 0.0, "not stopped before");
    // 1e6 N on 70 kg adds 142.9 m/s per 0.01 s step: past the core's 200 m/s bound in the
    // push's second step (footwork-core's tests/divergence.rs), long before 100 steps.
    sim.push(0, DVec3::new(0.0, 0.0, 1.0e6), 0.05, DVec3::ZERO)
        .unwrap();
    let taken = sim.step(100);
    assert!(taken < 100, "stopped early: {taken} steps");
    let error = sim.error().expect("the divergence is kept");
    assert!(error.contains("diverged"), "{error}");
    // The state buffer's header flag (index 6) says stopped, and no step is taken after it.
    assert_eq!(sim.write_state()[6], 1.0);
    let index = sim.world().step_index();
    assert_eq!(sim.step(10), 0);
    assert_eq!(sim.world().step_index(), index);
    assert_eq!(sim.error().as_deref(), Some(error.as_str()));
}

#[test]
fn body_glb_and_pose_agree_on_the_joints() {
    let mut sim = Sim::from_scene(builtin("walk_path").unwrap().build().unwrap());
    sim.step(50);
    let glb = sim.body_glb(0).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    let joints = sim.skeleton_info(0).len() / footwork_wasm::JOINT_INFO_STRIDE;
    assert!(joints > 10);
    let pose = sim.pose(0).to_vec();
    assert_eq!(pose.len(), 3 + joints * footwork_wasm::JOINT_POSE_STRIDE);
    // The root's world translation is the hips joint's world position.
    assert_eq!(&pose[..3], &pose[3..6]);
}

#[test]
fn a_parameter_is_set_by_its_table_name_and_checked() {
    let mut sim = Sim::from_scene(builtin("stand").unwrap().build().unwrap());
    sim.set_param(0, "friction_coefficient", 0.3).unwrap();
    sim.set_param(0, "leg.impulse.restitution", 0.2).unwrap();
    let p = sim.params(0).unwrap();
    assert_eq!((p[1], p[3]), (0.2, 0.3));
    // Out of range, unknown, or of the other leg model: refused, and nothing changes.
    let e = sim.set_param(0, "friction_coefficient", 12.0).unwrap_err();
    assert!(
        e.contains("`friction_coefficient` = 12") && e.contains("[0, 10]"),
        "{e}"
    );
    assert!(sim.set_param(0, "frictoin", 0.5).is_err());
    assert!(sim
        .set_param(0, "leg.spring_damper.frequency_hz", 2.0)
        .is_err());
    assert_eq!(sim.params(0).unwrap(), p);
}

#[test]
fn the_phase_and_swing_foot_are_the_embed_codes() {
    use footwork_embed::codes;
    use footwork_wasm::SWING_FOOT_OFFSET;
    let mut sim = Sim::from_scene(builtin("walk_path").unwrap().build().unwrap());
    let q = STATE_HEADER + FOOT_OFFSET + 2 * FOOT_STRIDE;
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..300 {
        sim.step(1);
        let f = sim.world().frame(0).unwrap();
        let b = sim.write_state().to_vec();
        assert_eq!(b[q], f64::from(codes::phase(f.phase)));
        assert_eq!(
            b[STATE_HEADER + SWING_FOOT_OFFSET],
            f64::from(codes::swing_foot(f.phase))
        );
        seen.insert((b[q] as i32, b[STATE_HEADER + SWING_FOOT_OFFSET] as i32));
    }
    // Walking, both feet step in turn: (stepping, left) and (stepping, right) are seen.
    assert!(
        seen.contains(&(codes::PHASE_STEPPING, codes::FOOT_LEFT)),
        "{seen:?}"
    );
    assert!(
        seen.contains(&(codes::PHASE_STEPPING, codes::FOOT_RIGHT)),
        "{seen:?}"
    );
}

#[test]
fn switching_to_the_spring_leg_gives_its_defaults_for_the_characters_leg() {
    use footwork_core::LegModel;
    let text = "schema_version = 1\nduration_s = 1.0\n[[characters]]\nleg_rest_length_m = 0.81\n";
    let scenario = footwork_scenes::parse(text, "short.toml").unwrap();
    let mut sim = Sim::from_scene(scenario.build().unwrap());
    sim.set_params(0, true, 0.0, 5.0, 0.8, true).unwrap();
    let leg = sim.world().characters()[0].params.leg_model;
    // 3 Hz scaled to a 0.81 m leg: 3 / sqrt(0.81) = 3.333 Hz, as a scenario file gives it.
    assert_eq!(leg, LegModel::SPRING_DEFAULT.for_leg_length(0.81));
    let LegModel::SpringDamper { frequency_hz, .. } = leg else {
        panic!("{leg:?}")
    };
    assert!((frequency_hz - 3.0 / 0.9).abs() < 1e-12);
    // Back to the impulse leg: the read-back of a spring leg is the impulse defaults for it.
    let p = sim.params(0).unwrap();
    assert_eq!(p[0], 1.0);
    assert!((p[2] - 5.0 / 0.9).abs() < 1e-12, "knee bias {}", p[2]);
}

/// Whether character 0 of `sim` gets up after a fall.
fn gets_up(sim: &Sim) -> bool {
    sim.world().character(0).unwrap().params.get_up
}

#[test]
fn the_viewer_gets_up_by_default_and_a_scenario_that_sets_get_up_keeps_it() {
    // The scenes runner's scene: a scenario file's default, off.
    assert!(!gets_up(&Sim::from_scene(
        builtin("stand").unwrap().build().unwrap()
    )));
    // The viewer's: on.
    assert!(gets_up(&Sim::builtin("stand").unwrap()));
    let text = |get_up: &str| {
        format!("schema_version = 1\nname = \"t\"\nduration_s = 1.0\n[[characters]]\n{get_up}\n")
    };
    assert!(gets_up(&Sim::from_toml(&text(""), "t.toml").unwrap()));
    assert!(!gets_up(
        &Sim::from_toml(&text("get_up = false"), "t.toml").unwrap()
    ));
    let e = Sim::from_toml(&text("get_up = 2"), "t.toml").unwrap_err();
    assert!(e.contains("t.toml") && e.contains("get_up"), "{e}");
}

#[test]
fn the_viewer_runs_every_builtin_as_the_scenes_runner_with_its_defaults() {
    for name in builtin_names() {
        let mut scenario = builtin(name).unwrap();
        footwork_wasm::viewer_defaults(&mut scenario);
        let mut frames = Frames(Vec::new());
        run_scene(scenario.build().unwrap(), &mut frames);
        let mut sim = Sim::builtin(name).unwrap();
        let (step, digest) = *frames.0.last().unwrap();
        sim.step(step as u32);
        assert_eq!(sim.world().step_index(), step, "{name}: {:?}", sim.error());
        assert_eq!(
            sim.digest(),
            digest,
            "{name}: digest differs at step {step}"
        );
    }
}

/// The controller record of character 0 in the state buffer: state, detail, phase.
fn controller_record(sim: &mut Sim) -> (i32, i32, f64) {
    use footwork_wasm::CONTROLLER_OFFSET;
    let b = sim.write_state();
    let o = STATE_HEADER + CONTROLLER_OFFSET;
    (b[o] as i32, b[o + 1] as i32, b[o + 2])
}

#[test]
fn a_character_pushed_over_in_the_viewer_falls_lies_gets_up_and_stands() {
    use footwork_embed::codes;
    // 450 N s forward on 70 kg while standing (6.4 m/s, the standing push of the core's
    // tests/fall.rs): far past what recovery steps catch (300 N s, issue 22's push, is now
    // run out in seven steps).
    let mut sim = Sim::builtin("stand").unwrap();
    sim.step(100);
    sim.push(0, DVec3::new(0.0, 0.0, 4500.0), 0.1, DVec3::ZERO)
        .unwrap();
    let mut states = Vec::new();
    let mut bearing_seen = false;
    for _ in 0..1500 {
        sim.step(1);
        let f = sim.world().frame(0).unwrap();
        let (state, detail, phase) = controller_record(&mut sim);
        assert_eq!(state, codes::state(f.controller.state));
        assert_eq!(detail, codes::state_detail(f.controller.state));
        assert_eq!(phase, f.controller.phase);
        assert!((0.0..=1.0).contains(&phase), "phase {phase}");
        if matches!(state, codes::STATE_WALKING | codes::STATE_RUNNING) {
            assert_eq!(detail, codes::NO_DETAIL);
        }
        // The hands' and knees' contacts and loads, as the frame has them while down.
        let (points, loaded) = contacts_record(&mut sim);
        if f.controller.state.is_down() {
            let c = &f.controller;
            let expected: Vec<DVec3> = c
                .hands_world
                .iter()
                .chain(&c.knees_world)
                .copied()
                .collect();
            assert_eq!(points.to_vec(), expected);
            let flags: Vec<bool> = c
                .hands_loaded
                .iter()
                .chain(&c.knees_loaded)
                .copied()
                .collect();
            assert_eq!(loaded.to_vec(), flags);
            bearing_seen |= flags.iter().any(|&b| b);
        } else {
            assert_eq!((points, loaded), ([DVec3::ZERO; 4], [false; 4]));
        }
        if states.last() != Some(&state) {
            states.push(state);
        }
    }
    assert_eq!(
        states,
        vec![
            codes::STATE_WALKING,
            codes::STATE_FALLING,
            codes::STATE_LYING,
            codes::STATE_GETTING_UP,
            codes::STATE_WALKING
        ],
        "{:?}",
        sim.error()
    );
    assert!(bearing_seen, "a hand or a knee bore weight while it got up");
}

/// The contacts record of character 0: the hands' and knees' points and loads.
fn contacts_record(sim: &mut Sim) -> ([DVec3; 4], [bool; 4]) {
    use footwork_wasm::CONTACTS_OFFSET;
    let b = sim.write_state();
    let o = STATE_HEADER + CONTACTS_OFFSET;
    let points =
        std::array::from_fn(|k| DVec3::new(b[o + 3 * k], b[o + 3 * k + 1], b[o + 3 * k + 2]));
    let loaded = std::array::from_fn(|k| b[o + 12 + k] != 0.0);
    (points, loaded)
}

/// The governor record of character 0 in the state buffer: speed, limit, reason code.
fn governed_record(sim: &mut Sim) -> (f64, f64, i32) {
    use footwork_wasm::GOVERNED_OFFSET;
    let b = sim.write_state();
    let o = STATE_HEADER + GOVERNED_OFFSET;
    (b[o], b[o + 1], b[o + 2] as i32)
}

#[test]
fn the_state_buffer_carries_the_governors_stairs_limit() {
    use footwork_embed::codes;
    // 2 m/s asked of the built-in stairs' climber: the governor holds it to a fraction of
    // one 0.3 m tread per swing near and on the flight (from z = 2 m).
    let mut sim = Sim::builtin("stairs").unwrap();
    sim.set_velocity(0, 0.0, 2.0).unwrap();
    let mut reasons = Vec::new();
    for _ in 0..400 {
        sim.step(1);
        let g = sim.world().frame(0).unwrap().governed;
        let (speed, limit, reason) = governed_record(&mut sim);
        assert_eq!((speed, limit), (g.speed_mps, g.speed_limit_mps));
        assert_eq!(reason, codes::limit(g.limited_by));
        if reasons.last() != Some(&reason) {
            reasons.push(reason);
        }
    }
    let stairs = codes::LIMIT.code("stairs").unwrap();
    assert_eq!(reasons.last(), Some(&stairs), "{reasons:?}");
    let (_, limit, _) = governed_record(&mut sim);
    let swing_s = sim.world().characters()[0].params.swing_duration_s;
    assert!(limit < 1.0 && limit <= 0.3 / swing_s, "limit {limit} m/s");
}
