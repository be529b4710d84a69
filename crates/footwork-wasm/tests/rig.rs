//! A rig through the browser build's wrapper: an engine's skeleton given as joint lines (here
//! footwork's own) gets footwork's pose as its local rotations; a Mixamo .glb's bytes bind;
//! bad lines and files are messages naming the line and field, never panics.

use footwork_anim::rig::sample::SampleRig;
use footwork_anim::Skeleton;
use footwork_core::glam::DQuat;
use footwork_wasm::Sim;

/// Allowed difference of a rotation (quaternion components, either sign) from footwork's own.
const ROTATION_TOLERANCE: f64 = 1.0e-6;

fn walker() -> Sim {
    Sim::new(footwork_embed::Simulation::from_builtin("walk_path").unwrap())
}

/// footwork's skeleton of the walker's leg as joint lines.
fn footwork_lines(sim: &Sim) -> String {
    let leg = sim.world().characters()[0].params.leg_rest_length_m;
    let sk = Skeleton::humanoid(leg).unwrap();
    let rest = sk.rest_positions_model_m();
    let lift = sk.rest_root_height_m();
    (0..sk.joint_count())
        .map(|j| {
            let (parent, t) = match sk.parents()[j] {
                Some(p) => (p as i64, sk.rest_offsets_m()[j]),
                None => (
                    -1,
                    rest[j] + footwork_core::glam::DVec3::new(0.0, lift, 0.0),
                ),
            };
            format!(
                "{}\t{parent}\t{}\t{}\t{}\t0\t0\t0\t1\t1\n",
                sk.names()[j],
                t.x,
                t.y,
                t.z
            )
        })
        .collect()
}

#[test]
fn an_engines_skeleton_as_joint_lines_gets_footworks_pose() {
    let mut sim = walker();
    let lines = footwork_lines(&sim);
    sim.bind_rig_parts(0, &lines).unwrap();
    let reference = footwork_embed::Simulation::from_builtin("walk_path").unwrap();
    let mut reference = reference;
    for _ in 0..30 {
        sim.step(10);
        reference.step(10).unwrap();
        let pose = reference.pose(0).unwrap();
        let buf = sim.rig_pose(0).unwrap().to_vec();
        assert_eq!(buf[0], 0.0, "the hips are bone 0");
        assert_eq!(buf.len(), 4 + 4 * pose.local_rotations.len());
        for (j, p) in pose.local_rotations.iter().enumerate() {
            let q = DQuat::from_slice(&buf[4 + 4 * j..8 + 4 * j]);
            let d = (q - *p).length().min((q + *p).length());
            assert!(d < ROTATION_TOLERANCE, "joint {j}: {q} vs {p}");
        }
        let hips = footwork_core::glam::DVec3::new(buf[1], buf[2], buf[3]);
        assert!((hips - pose.root_translation_world_m).length() < 1.0e-9);
    }
}

#[test]
fn a_glb_binds_and_bad_input_is_a_message() {
    let mut sim = walker();
    assert!(sim.rig_pose(0).unwrap_err().contains("no rig"));
    sim.bind_rig_file(0, &SampleRig::default().to_glb())
        .unwrap();
    sim.step(20);
    let n = sim.rig_pose(0).unwrap().len();
    assert_eq!((n - 4) % 4, 0);
    assert!(n > 4 + 4 * 20);
    let glb = SampleRig::default().to_glb();
    assert!(sim
        .bind_rig_file(0, &glb[..100])
        .unwrap_err()
        .contains("character file"));
    assert!(sim.bind_rig_file(3, &glb).unwrap_err().contains("id 3"));
    let lines = footwork_lines(&sim);
    let short = lines.replacen("\t1\t1\n", "\n", 1);
    assert!(sim
        .bind_rig_parts(0, &short)
        .unwrap_err()
        .contains("rig line 1: 8 fields"));
    let nan = lines.replacen("\t0\t0\t0\t1\t1\n", "\t0\t0\t0\tx\t1\n", 2);
    assert!(sim
        .bind_rig_parts(0, &nan)
        .unwrap_err()
        .contains("line 1: field 9"));
    let bad_parent = lines.replacen("Hips\t-1", "Hips\t2.5", 1);
    assert!(sim
        .bind_rig_parts(0, &bad_parent)
        .unwrap_err()
        .contains("parent = 2.5"));
    let mapped = format!("{lines}[bones]\nHips = \"nope\"\n");
    assert!(sim.bind_rig_parts(0, &mapped).unwrap_err().contains("nope"));
    // The failures left the glb's rig bound.
    assert_eq!(sim.rig_pose(0).unwrap().len(), n);
    sim.unbind_rig(0).unwrap();
    assert!(sim.rig_pose(0).is_err());
}
