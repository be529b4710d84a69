//! The C functions called from Rust as a C program calls them: the digest of a built-in run
//! equals the scenes runner's, frames and poses carry what the embedding API says, and every
//! kind of bad input (NULL, bad id, small buffer, NaN, bad UTF-8, a broken scenario) gets
//! its status code and a message, never a crash.

#![allow(unsafe_code)]

use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};

use footwork::*;
use footwork_embed::glam::{DQuat, DVec3};
use footwork_embed::{codes, Simulation};

/// A world from `fw_world_new`, freed on drop.
struct World(*mut FwWorld);

impl World {
    fn new() -> Self {
        let mut w = null_mut();
        assert_eq!(unsafe { fw_world_new(&mut w) }, FwStatus::Ok);
        assert!(!w.is_null());
        Self(w)
    }

    fn builtin(name: &str) -> Self {
        let w = Self::new();
        let name = CString::new(name).unwrap();
        assert_eq!(
            unsafe { fw_world_load_builtin(w.0, name.as_ptr()) },
            FwStatus::Ok
        );
        w
    }

    fn error(&self) -> String {
        unsafe { CStr::from_ptr(fw_last_error(self.0)) }
            .to_str()
            .unwrap()
            .to_string()
    }

    fn digest(&self) -> u64 {
        let mut d = 0;
        assert_eq!(unsafe { fw_world_digest(self.0, &mut d) }, FwStatus::Ok);
        d
    }

    fn frames(&self) -> Vec<FwCharacterFrame> {
        let mut n = 0;
        let s = unsafe { fw_world_frames(self.0, null_mut(), 0, &mut n) };
        assert!(matches!(s, FwStatus::Ok | FwStatus::BufferTooSmall));
        let mut v = vec![FwCharacterFrame::default(); n];
        assert_eq!(
            unsafe { fw_world_frames(self.0, v.as_mut_ptr(), v.len(), &mut n) },
            FwStatus::Ok
        );
        v
    }
}

impl Drop for World {
    fn drop(&mut self) {
        unsafe { fw_world_free(self.0) }
    }
}

#[test]
fn walk_path_through_the_c_api_has_the_embedding_apis_digest_and_frames() {
    let w = World::builtin("walk_path");
    let mut steps = 0;
    assert_eq!(
        unsafe { fw_world_scenario_steps(w.0, &mut steps) },
        FwStatus::Ok
    );
    assert!(steps > 0);
    assert_eq!(unsafe { fw_world_step(w.0, steps) }, FwStatus::Ok);
    let mut sim = Simulation::from_builtin("walk_path").unwrap();
    sim.step(steps).unwrap();
    assert_eq!(w.digest(), sim.digest());
    let f = w.frames();
    let r = sim.frame(0).unwrap();
    assert_eq!(f.len(), 1);
    assert_eq!(
        [f[0].com_m.x, f[0].com_m.y, f[0].com_m.z],
        r.com_pos_world.to_array()
    );
    assert_eq!(f[0].steps, r.steps);
    assert_eq!(f[0].feet[1].leg_length_m, r.feet[1].leg_length_m);
    assert_eq!(f[0].goal_reached, 1, "walk_path reaches its goal");
    let mut index = 0;
    assert_eq!(
        unsafe { fw_world_step_index(w.0, &mut index) },
        FwStatus::Ok
    );
    assert_eq!(index, steps);
    // Every touchdown counted in the frame is an event (lift-offs too), drained in two calls.
    let mut pending = 0;
    assert_eq!(
        unsafe { fw_world_pending_events(w.0, &mut pending) },
        FwStatus::Ok
    );
    let mut events = vec![FwFootstepEvent::default(); pending];
    let (mut a, mut b) = (0, 0);
    let half = pending / 2;
    assert_eq!(
        unsafe { fw_world_drain_events(w.0, events.as_mut_ptr(), half, &mut a) },
        FwStatus::Ok
    );
    assert_eq!(
        unsafe { fw_world_drain_events(w.0, events.as_mut_ptr().add(a), pending - a, &mut b) },
        FwStatus::Ok
    );
    assert_eq!((a, a + b), (half, pending));
    let touchdowns = events
        .iter()
        .filter(|e| e.kind == FwEventKind::Touchdown)
        .count();
    assert_eq!(touchdowns as u32, f[0].steps);
    assert!(events.windows(2).all(|e| e[0].time_s <= e[1].time_s));
}

fn dq(q: FwQuat) -> DQuat {
    DQuat::from_xyzw(q.x, q.y, q.z, q.w)
}

fn dv(v: FwVec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

#[test]
fn the_pose_composes_local_transforms_down_the_parent_chain() {
    let w = World::builtin("walk_path");
    assert_eq!(unsafe { fw_world_step(w.0, 120) }, FwStatus::Ok);
    let mut n = 0;
    assert_eq!(
        unsafe { fw_character_joint_count(w.0, 0, &mut n) },
        FwStatus::Ok
    );
    let mut parents = vec![0i32; n];
    let mut m = 0;
    assert_eq!(
        unsafe { fw_character_joint_parents(w.0, 0, parents.as_mut_ptr(), n, &mut m) },
        FwStatus::Ok
    );
    assert_eq!(m, n);
    let mut joints = vec![FwJointPose::default(); n];
    assert_eq!(
        unsafe { fw_character_pose(w.0, 0, joints.as_mut_ptr(), n, &mut m) },
        FwStatus::Ok
    );
    assert_eq!(parents[0], -1);
    for j in 0..n {
        let (t, q) = match parents[j] {
            -1 => (
                dv(joints[j].local_translation_m),
                dq(joints[j].local_rotation),
            ),
            p => {
                let p = &joints[p as usize];
                assert!((p as *const _) < (&joints[j] as *const _), "parents first");
                let pr = dq(p.world_rotation);
                (
                    dv(p.world_translation_m) + pr * dv(joints[j].local_translation_m),
                    pr * dq(joints[j].local_rotation),
                )
            }
        };
        // Composition in f64 of a dozen unit rotations: agreement to 1e-9 m is far below a
        // rounding error that would matter and far above f64's 1e-16 relative epsilon.
        assert!(
            (t - dv(joints[j].world_translation_m)).length() < 1e-9,
            "joint {j}"
        );
        assert!(
            q.dot(dq(joints[j].world_rotation)).abs() > 1.0 - 1e-9,
            "joint {j}"
        );
    }
    // Names: NUL-terminated, the exact size is enough, one less is not.
    let mut len = 0;
    let s = unsafe { fw_character_joint_name(w.0, 0, 0, null_mut(), 0, &mut len) };
    assert_eq!(s, FwStatus::BufferTooSmall);
    let mut buf = vec![1 as c_char; len + 1];
    assert_eq!(
        unsafe { fw_character_joint_name(w.0, 0, 0, buf.as_mut_ptr(), len + 1, &mut len) },
        FwStatus::Ok
    );
    let name = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap();
    assert_eq!(name.len(), len);
    let sim = Simulation::from_builtin("walk_path").unwrap();
    assert_eq!(name, sim.skeleton(0).unwrap().names()[0]);
}

#[test]
fn null_pointers_bad_ids_small_buffers_and_nan_are_status_codes_with_messages() {
    let w = World::builtin("stand");
    let before = w.digest();
    unsafe {
        // A NULL world and NULL out-parameters.
        assert_eq!(fw_world_step(null_mut(), 1), FwStatus::NullPointer);
        assert_eq!(fw_world_new(null_mut()), FwStatus::NullPointer);
        assert_eq!(
            CStr::from_ptr(fw_last_error(null())).to_str().unwrap(),
            "world is NULL"
        );
        assert_eq!(fw_world_digest(w.0, null_mut()), FwStatus::NullPointer);
        assert!(w.error().contains("out_digest"), "{}", w.error());
        assert_eq!(fw_world_load_builtin(w.0, null()), FwStatus::NullPointer);
        assert_eq!(
            fw_character_walk_path(w.0, 0, null(), 2, 1.0),
            FwStatus::NullPointer
        );
        fw_world_free(null_mut());
        // Bad ids.
        assert_eq!(fw_character_stand(w.0, 3), FwStatus::UnknownId);
        assert_eq!(w.error(), "no character with id 3 (ids are 0..1)");
        let mut len = 0;
        let mut buf = [0 as c_char; 64];
        assert_eq!(
            fw_character_joint_name(w.0, 0, 9999, buf.as_mut_ptr(), 64, &mut len),
            FwStatus::UnknownId
        );
        // A buffer too small: the count, nothing written.
        let mut joints = [FwJointPose::default(); 2];
        let mut n = 0;
        assert_eq!(
            fw_character_pose(w.0, 0, joints.as_mut_ptr(), 2, &mut n),
            FwStatus::BufferTooSmall
        );
        assert!(n > 2);
        assert_eq!(joints[0], FwJointPose::default());
        assert!(w.error().contains("needed"), "{}", w.error());
        // NaN and out-of-range values name the field.
        let nan = f64::NAN;
        assert_eq!(
            fw_character_walk_velocity(w.0, 0, nan, 0.0),
            FwStatus::InvalidArgument
        );
        assert!(w.error().contains("velocity_mps.x"), "{}", w.error());
        let f = FwVec3 {
            x: 0.0,
            y: nan,
            z: 0.0,
        };
        assert_eq!(
            fw_character_push(w.0, 0, f, 0.1, FwVec3::default()),
            FwStatus::InvalidArgument
        );
        assert_eq!(fw_character_set_pull(w.0, 0, f), FwStatus::InvalidArgument);
        assert_eq!(
            fw_character_face(w.0, 0, f64::INFINITY),
            FwStatus::InvalidArgument
        );
        let xz = [0.0, nan];
        assert_eq!(
            fw_character_walk_path(w.0, 0, xz.as_ptr(), 1, 1.0),
            FwStatus::InvalidArgument
        );
        assert!(w.error().contains("waypoints[0].z"), "{}", w.error());
        let desc = FwWorldDesc {
            dt_s: nan,
            gravity_mps2: 9.8,
        };
        assert_eq!(
            fw_world_load_empty(w.0, &desc, null(), 0),
            FwStatus::InvalidArgument
        );
        assert!(w.error().contains("dt_s"), "{}", w.error());
        // Invalid UTF-8.
        let bad = [0xffu8 as c_char, 0];
        assert_eq!(
            fw_world_load_builtin(w.0, bad.as_ptr()),
            FwStatus::InvalidUtf8
        );
        // A status the library never returns has a name too.
        assert_eq!(
            CStr::from_ptr(fw_status_name(-7)).to_str().unwrap(),
            "unknown status"
        );
        assert_eq!(
            CStr::from_ptr(fw_status_name(4)).to_str().unwrap(),
            "FW_STATUS_BUFFER_TOO_SMALL"
        );
        // A success clears the message.
        assert_eq!(fw_character_stand(w.0, 0), FwStatus::Ok);
        assert_eq!(w.error(), "");
    }
    // None of the failures changed the world.
    assert_eq!(w.digest(), before);
}

#[test]
fn a_broken_scenario_keeps_file_line_column_field_value_and_range() {
    let w = World::builtin("walk_path");
    let before = w.digest();
    let text = footwork_embed::builtin_text("stand")
        .unwrap()
        .replace("mass_kg = 70.0", "mass_kg = -3.0");
    let line = text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
    let text = CString::new(text).unwrap();
    let source = CString::new("my.toml").unwrap();
    let s = unsafe { fw_world_load_toml(w.0, text.as_ptr(), source.as_ptr()) };
    assert_eq!(s, FwStatus::Scenario);
    let e = w.error();
    assert!(e.starts_with(&format!("my.toml:{line}:11: ")), "{e}");
    assert!(
        e.contains("characters[0].mass_kg") && e.contains("-3"),
        "{e}"
    );
    assert!(e.contains("allowed"), "{e}");
    let name = CString::new("nope").unwrap();
    let s = unsafe { fw_world_load_builtin(w.0, name.as_ptr()) };
    assert_eq!(s, FwStatus::Scenario);
    assert!(w.error().contains("walk_path"), "{}", w.error());
    // The failed loads left the world as it was.
    assert_eq!(w.digest(), before);
}

#[test]
fn an_empty_world_on_stairs_and_a_grid_checks_its_terrain() {
    let w = World::new();
    let stairs = FwTerrainPiece {
        kind: FW_TERRAIN_STAIRS,
        params: [0.0, 2.0, 0.0, 0.1, 0.3, 4.0, 1.0, 0.0],
        heights: null(),
        heights_len: 0,
    };
    let desc = FwWorldDesc {
        dt_s: 0.01,
        gravity_mps2: 9.8,
    };
    unsafe {
        assert_eq!(fw_world_load_empty(w.0, &desc, &stairs, 1), FwStatus::Ok);
        // 4.5 steps is not a count; kind 42 is not a kind; a grid with the wrong size.
        let mut half = stairs;
        half.params[5] = 4.5;
        assert_eq!(
            fw_world_load_empty(w.0, &desc, &half, 1),
            FwStatus::InvalidArgument
        );
        assert!(w.error().contains("terrain[0].steps_up"), "{}", w.error());
        let mut odd = stairs;
        odd.kind = 42;
        assert_eq!(
            fw_world_load_empty(w.0, &desc, &odd, 1),
            FwStatus::InvalidArgument
        );
        let heights = [0.0; 5];
        let grid = FwTerrainPiece {
            kind: FW_TERRAIN_GRID,
            params: [0.0, 0.0, 0.5, 2.0, 2.0, 0.0, 0.0, 0.0],
            heights: heights.as_ptr(),
            heights_len: heights.len(),
        };
        assert_eq!(
            fw_world_load_empty(w.0, &desc, &grid, 1),
            FwStatus::InvalidArgument
        );
        assert!(w.error().contains("nx * nz"), "{}", w.error());
        let mut n = 7;
        assert_eq!(fw_world_character_count(w.0, &mut n), FwStatus::Ok);
        assert_eq!(n, 0, "the stairs world, empty, is still loaded");
    }
    // The loaded stairs world steps.
    assert_eq!(unsafe { fw_world_step(w.0, 10) }, FwStatus::Ok);
    let mut t = 0.0;
    assert_eq!(
        unsafe { fw_world_time(w.0, &mut t, null_mut()) },
        FwStatus::Ok
    );
    assert!((t - 0.1).abs() < 1e-12, "t = {t}");
}

#[test]
fn worlds_on_different_threads_step_at_once_with_the_serial_digests() {
    let names = ["walk_path", "push_stand", "stairs"];
    let serial: Vec<u64> = names
        .iter()
        .map(|n| {
            let w = World::builtin(n);
            assert_eq!(unsafe { fw_world_step(w.0, 300) }, FwStatus::Ok);
            w.digest()
        })
        .collect();
    let handles: Vec<_> = names
        .iter()
        .map(|n| {
            let n = n.to_string();
            std::thread::spawn(move || {
                let w = World::builtin(&n);
                assert_eq!(unsafe { fw_world_step(w.0, 300) }, FwStatus::Ok);
                w.digest()
            })
        })
        .collect();
    let parallel: Vec<u64> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(serial, parallel);
}

#[test]
fn characters_added_with_parameters_by_name_walk_and_report_them() {
    let w = World::new();
    let names = [c"mass_kg", c"leg_rest_length_m", c"friction_coefficient"];
    let names: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    let values = [80.0, 0.9, 0.6];
    let mut init = FwCharacterInit {
        position_x: 0.0,
        position_z: 0.0,
        heading_rad: 0.0,
        leg_length_fraction: 0.0,
        drop_height_m: 0.0,
        velocity_mps: FwVec3::default(),
        angular_velocity_rps: FwVec3::default(),
    };
    let mut id = 99;
    unsafe {
        assert_eq!(fw_character_init_default(&mut init), FwStatus::Ok);
        assert_eq!(init.leg_length_fraction, 1.0);
        init.position_x = 1.0;
        let s = fw_world_add_character(w.0, &init, names.as_ptr(), values.as_ptr(), 3, &mut id);
        assert_eq!(s, FwStatus::Ok, "{}", w.error());
        assert_eq!(id, 0);
        let mut mass = 0.0;
        assert_eq!(
            fw_character_get_param(w.0, 0, c"mass_kg".as_ptr(), &mut mass),
            FwStatus::Ok
        );
        assert_eq!(mass, 80.0);
        // The defaults not given follow the leg, as in a scenario file.
        let mut swing = 0.0;
        assert_eq!(
            fw_character_get_param(w.0, 0, c"swing_duration_s".as_ptr(), &mut swing),
            FwStatus::Ok
        );
        let scaled = footwork_embed::CharacterParams::for_leg_length(0.9).swing_duration_s;
        assert_eq!(swing, scaled);
        assert_eq!(
            fw_character_set_param(w.0, 0, c"friction_coefficient".as_ptr(), 0.9),
            FwStatus::Ok
        );
        let xz = [1.0, 2.0];
        assert_eq!(
            fw_character_walk_path(w.0, 0, xz.as_ptr(), 1, 1.0),
            FwStatus::Ok
        );
        assert_eq!(fw_world_step(w.0, 500), FwStatus::Ok);
    }
    let f = w.frames();
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].leg_rest_length_m, 0.9);
    assert_eq!(f[0].goal_reached, 1, "com at {:?}", f[0].com_m);
    unsafe {
        // An unknown name, a NaN, a range error, NULL arrays: nothing is added.
        let bad = [c"mass_kgg".as_ptr()];
        let s = fw_world_add_character(w.0, null(), bad.as_ptr(), [70.0].as_ptr(), 1, &mut id);
        assert_eq!(s, FwStatus::InvalidArgument);
        assert!(w.error().contains("mass_kgg"), "{}", w.error());
        let mass = [c"mass_kg".as_ptr()];
        let s = fw_world_add_character(w.0, null(), mass.as_ptr(), [f64::NAN].as_ptr(), 1, &mut id);
        assert_eq!(s, FwStatus::InvalidArgument);
        assert!(w.error().contains("mass_kg"), "{}", w.error());
        let s = fw_world_add_character(w.0, null(), mass.as_ptr(), [-5.0].as_ptr(), 1, &mut id);
        assert_eq!(s, FwStatus::InvalidArgument);
        let s = fw_world_add_character(w.0, null(), null(), [1.0].as_ptr(), 1, &mut id);
        assert_eq!(s, FwStatus::NullPointer);
        let s = fw_world_add_character(w.0, null(), null(), null(), 0, null_mut());
        assert_eq!(s, FwStatus::NullPointer);
        init.leg_length_fraction = 0.1;
        let s = fw_world_add_character(w.0, &init, null(), null(), 0, &mut id);
        assert_eq!(s, FwStatus::InvalidArgument);
        assert!(w.error().contains("leg_length_fraction"), "{}", w.error());
        assert_eq!(
            fw_character_set_param(w.0, 0, c"mass_kg".as_ptr(), 60.0),
            FwStatus::InvalidArgument
        );
        assert_eq!(
            fw_character_set_param(w.0, 3, c"mass_kg".as_ptr(), 60.0),
            FwStatus::UnknownId
        );
        let mut n = 0;
        assert_eq!(fw_world_character_count(w.0, &mut n), FwStatus::Ok);
        assert_eq!(n, 1);
    }
}

#[test]
fn the_frame_carries_the_gait_of_the_commanded_speed_and_its_name() {
    let w = World::new();
    let mut id = 99;
    let gait_after = |vz_mps: f64, steps: u64| {
        unsafe {
            assert_eq!(
                fw_character_walk_velocity(w.0, 0, 0.0, vz_mps),
                FwStatus::Ok
            );
            assert_eq!(fw_world_step(w.0, steps), FwStatus::Ok);
        }
        w.frames()[0].gait
    };
    unsafe {
        let s = fw_world_add_character(w.0, null(), null(), null(), 0, &mut id);
        assert_eq!(s, FwStatus::Ok, "{}", w.error());
    }
    assert_eq!(w.frames()[0].gait, FwGait::Standing);
    assert_eq!(gait_after(1.0, 3), FwGait::Walking);
    // 3 m/s on the default 1 m leg is Froude number 0.92: the command asks for a run, and
    // the character runs at once, its speed rising in the run.
    assert_eq!(gait_after(3.0, 3), FwGait::Running);
    assert_eq!(gait_after(3.0, 100), FwGait::Running);
    // A stand slows through the run-walk transition to a walking stop.
    unsafe {
        assert_eq!(fw_character_stand(w.0, 0), FwStatus::Ok);
    }
    let mut seen = vec![FwGait::Running];
    for _ in 0..400 {
        unsafe {
            assert_eq!(fw_world_step(w.0, 1), FwStatus::Ok);
        }
        let g = w.frames()[0].gait;
        if seen.last() != Some(&g) {
            seen.push(g);
        }
    }
    assert_eq!(
        seen,
        [FwGait::Running, FwGait::Walking, FwGait::Standing],
        "the gaits the stop went through"
    );
    // The C values and names: FW_GAIT_STANDING 0, FW_GAIT_WALKING 1, FW_GAIT_RUNNING 2.
    let name = |g: i32| {
        unsafe { CStr::from_ptr(fw_gait_name(g)) }
            .to_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(
        [FwGait::Standing, FwGait::Walking, FwGait::Running].map(|g| g as i32),
        [0, 1, 2]
    );
    assert_eq!(
        [0, 1, 2, 3, -1].map(name),
        [
            "standing",
            "walking",
            "running",
            "unknown gait",
            "unknown gait"
        ]
    );
}

#[test]
fn a_fast_walk_up_stairs_reads_the_stairs_limit_the_embedding_api_reports() {
    let w = World::builtin("stairs");
    let mut sim = Simulation::from_builtin("stairs").unwrap();
    let mut governed = FwGoverned::default();
    unsafe {
        assert_eq!(fw_character_walk_velocity(w.0, 0, 0.0, 2.0), FwStatus::Ok);
    }
    sim.walk_velocity(0, footwork_embed::glam::DVec2::new(0.0, 2.0))
        .unwrap();
    let mut seen = Vec::new();
    for _ in 0..400 {
        unsafe {
            assert_eq!(fw_world_step(w.0, 1), FwStatus::Ok);
            assert_eq!(fw_character_governed(w.0, 0, &mut governed), FwStatus::Ok);
        }
        sim.step(1).unwrap();
        let g = sim.governed(0).unwrap();
        assert_eq!(governed.speed_mps, g.speed_mps);
        assert_eq!(governed.speed_limit_mps, g.speed_limit_mps);
        assert_eq!(governed.limited_by as i32, codes::limit(g.limited_by));
        if seen.last() != Some(&governed.limited_by) {
            seen.push(governed.limited_by);
        }
    }
    // The 2 m/s command rises at the bounded acceleration, then the stairs ahead hold it.
    assert!(seen.contains(&FwLimit::Stairs), "{seen:?}");
    assert_eq!(governed.limited_by, FwLimit::Stairs, "{seen:?}");
    assert!(governed.speed_limit_mps < 1.0, "{governed:?}");
    let name = |l: i32| {
        unsafe { CStr::from_ptr(fw_limit_name(l)) }
            .to_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(name(governed.limited_by as i32), "stairs");
    for (n, code) in codes::LIMIT.values {
        assert_eq!(name(*code), *n);
    }
    assert_eq!(name(8), "unknown limit");
    assert_eq!(name(-1), "unknown limit");
    // A NULL out-parameter and an unknown id are status codes; nothing is written.
    let before = governed;
    unsafe {
        assert_eq!(
            fw_character_governed(w.0, 0, null_mut()),
            FwStatus::NullPointer
        );
        assert!(w.error().contains("out_governed"), "{}", w.error());
        assert_eq!(
            fw_character_governed(w.0, 9, &mut governed),
            FwStatus::UnknownId
        );
        assert_eq!(
            fw_character_governed(null_mut(), 0, &mut governed),
            FwStatus::NullPointer
        );
    }
    assert_eq!(governed, before);
}

#[test]
fn parameters_by_name_are_a_scenario_files_for_the_same_names() {
    // A 0.81 m leg on springs with a damping ratio of 0.4: the C names and a scenario file
    // give the same character (the defaults scaled to the leg, the spring leg's 3 Hz too).
    let toml = "schema_version = 1\nduration_s = 1.0\n[[characters]]\nleg_rest_length_m = 0.81\nleg = { spring_damper = { damping_ratio = 0.4 } }\n";
    let file = Simulation::from_toml(toml, "same.toml").unwrap();
    let w = World::new();
    let names = [c"leg.spring_damper.damping_ratio", c"leg_rest_length_m"];
    let names: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    let mut id = 99;
    let s = unsafe {
        fw_world_add_character(
            w.0,
            null(),
            names.as_ptr(),
            [0.4, 0.81].as_ptr(),
            2,
            &mut id,
        )
    };
    assert_eq!(s, FwStatus::Ok, "{}", w.error());
    let mut compared = 0;
    for spec in footwork_embed::params::param_specs() {
        let Ok(expected) = file.param(0, spec.name) else {
            continue; // the impulse leg's parameters, which neither character has
        };
        let name = CString::new(spec.name).unwrap();
        let mut got = f64::NAN;
        let s = unsafe { fw_character_get_param(w.0, 0, name.as_ptr(), &mut got) };
        assert_eq!(s, FwStatus::Ok, "{}: {}", spec.name, w.error());
        // The one default a host's character has of its own: the get-up on
        // (`footwork_embed::params::HOST_GET_UP`); a file's is off.
        let expected = if spec.name == "get_up" { 1.0 } else { expected };
        assert_eq!(got, expected, "{}", spec.name);
        compared += 1;
    }
    assert!(compared > 20, "{compared} parameters compared");
    let mut f = 0.0;
    unsafe { fw_character_get_param(w.0, 0, c"leg.spring_damper.frequency_hz".as_ptr(), &mut f) };
    assert!((f - 3.0 / 0.9).abs() < 1e-12, "3 Hz scaled to the leg: {f}");
}

/// A host's character knocked down: the frames say falling (forward), lying (face down),
/// getting up (its stages) and walking again, with a phase in [0, 1]; `fallen` stays 1.
#[test]
fn a_knocked_down_character_reports_its_fall_lying_and_get_up_in_the_frame() {
    let w = World::new();
    let mut id = 99;
    let s = unsafe { fw_world_add_character(w.0, null(), null(), null(), 0, &mut id) };
    assert_eq!(s, FwStatus::Ok, "{}", w.error());
    assert_eq!(unsafe { fw_world_step(w.0, 100) }, FwStatus::Ok);
    // 450 N s forward: 6.4 m/s on the default 70 kg, beyond any recovery step.
    let force = FwVec3 {
        x: 0.0,
        y: 0.0,
        z: 4500.0,
    };
    let zero = FwVec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    assert_eq!(
        unsafe { fw_character_push(w.0, 0, force, 0.1, zero) },
        FwStatus::Ok
    );
    let mut seen: Vec<(i32, i32)> = Vec::new();
    for _ in 0..800 {
        assert_eq!(unsafe { fw_world_step(w.0, 1) }, FwStatus::Ok);
        let f = w.frames()[0];
        assert!((0.0..=1.0).contains(&f.state_phase), "{}", f.state_phase);
        if seen.last().map(|s| s.0) != Some(f.state) {
            seen.push((f.state, f.state_detail));
        }
    }
    let states: Vec<i32> = seen.iter().map(|s| s.0).collect();
    assert_eq!(
        states,
        [
            FW_STATE_WALKING,
            FW_STATE_FALLING,
            FW_STATE_LYING,
            FW_STATE_GETTING_UP,
            FW_STATE_WALKING
        ],
        "{seen:?}"
    );
    assert_eq!(seen[1].1, FW_FALL_KIND_FORWARD);
    assert_eq!(seen[2].1, FW_LYING_POSE_FACE_DOWN);
    assert_eq!(seen[3].1, FW_GET_UP_STAGE_PLACE_HANDS);
    assert_eq!(seen[4].1, -1);
    assert_eq!(w.frames()[0].fallen, 1);
}

#[test]
fn a_removed_character_leaves_the_others_their_ids_and_the_embedding_apis_bits() {
    let w = World::new();
    let mut ids = [0u32; 3];
    for (k, id) in ids.iter_mut().enumerate() {
        let mut init = FwCharacterInit {
            position_x: 0.0,
            position_z: 0.0,
            heading_rad: 0.0,
            leg_length_fraction: 0.0,
            drop_height_m: 0.0,
            velocity_mps: FwVec3::default(),
            angular_velocity_rps: FwVec3::default(),
        };
        unsafe {
            assert_eq!(fw_character_init_default(&mut init), FwStatus::Ok);
            init.position_x = 2.0 * k as f64;
            let s = fw_world_add_character(w.0, &init, null(), null(), 0, id);
            assert_eq!(s, FwStatus::Ok, "{}", w.error());
            assert_eq!(fw_character_walk_velocity(w.0, *id, 0.0, 1.0), FwStatus::Ok);
        }
    }
    assert_eq!(ids, [0, 1, 2]);
    // The same through the embedding API.
    let mut sim = Simulation::new(footwork_embed::WorldParams::default()).unwrap();
    for k in 0..3 {
        let init = footwork_embed::CharacterInit {
            position_xz: footwork_embed::glam::DVec2::new(2.0 * k as f64, 0.0),
            ..footwork_embed::CharacterInit::default()
        };
        let id = sim
            .add_character(footwork_embed::CharacterParams::default(), init)
            .unwrap();
        sim.walk_velocity(id, footwork_embed::glam::DVec2::new(0.0, 1.0))
            .unwrap();
    }
    unsafe {
        assert_eq!(fw_world_step(w.0, 80), FwStatus::Ok);
        assert_eq!(fw_world_remove_character(w.0, 1), FwStatus::Ok);
        assert_eq!(fw_world_step(w.0, 80), FwStatus::Ok);
        // The removed id is refused, by name; the others answer to theirs.
        assert_eq!(fw_character_stand(w.0, 1), FwStatus::UnknownId);
        assert_eq!(w.error(), "character 1 was removed (ids are not reused)");
        assert_eq!(fw_world_remove_character(w.0, 1), FwStatus::UnknownId);
        let mut count = 0;
        assert_eq!(fw_world_character_count(w.0, &mut count), FwStatus::Ok);
        assert_eq!(count, 2);
        let mut small = [0u32; 1];
        assert_eq!(
            fw_world_character_ids(w.0, small.as_mut_ptr(), 1, &mut count),
            FwStatus::BufferTooSmall
        );
        assert_eq!((count, small[0]), (2, 0));
        let mut listed = [9u32; 2];
        assert_eq!(
            fw_world_character_ids(w.0, listed.as_mut_ptr(), 2, &mut count),
            FwStatus::Ok
        );
        assert_eq!(listed, [0, 2]);
        // A new character gets a new id.
        let mut id = 0;
        let s = fw_world_add_character(w.0, null(), null(), null(), 0, &mut id);
        assert_eq!(s, FwStatus::Ok, "{}", w.error());
        assert_eq!(id, 3);
    }
    sim.step(80).unwrap();
    sim.remove_character(1).unwrap();
    sim.step(80).unwrap();
    sim.add_character(
        footwork_embed::CharacterParams::default(),
        footwork_embed::CharacterInit::default(),
    )
    .unwrap();
    assert_eq!(w.digest(), sim.digest());
    let frames = w.frames();
    assert_eq!(frames.len(), 3);
    assert_eq!(dv(frames[1].com_m), sim.frame(2).unwrap().com_pos_world);
}
