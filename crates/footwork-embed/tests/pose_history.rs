//! The live pose is the exports' pose: a host that asks [`Simulation::pose`] (and
//! [`Simulation::rig_pose`]) after every step gets, frame for frame, the pose the BVH and glTF
//! exports give the same run (`Recording::poses`, one `PoseHistory` over the frames), with its
//! eased lift-offs and filtered walk-run blend; each character keeps its own history through
//! the removal and the addition of others, and a character added starts an empty one.

use footwork_anim::rig::sample::SampleRig;
use footwork_anim::{keep_above_terrain, pose_from_frame, Pose, PoseHistory, PoseStyle, Recorder};
use footwork_embed::glam::{DVec2, DVec3};
use footwork_embed::{
    retargeter_from_bytes, CharacterInit, CharacterParams, Command, Simulation, WorldParams,
};

/// Two poses differ by this at most, m and quaternion components: the same arithmetic on the
/// same frames gives the same bits, and the tolerance is 1e-9.
const SAME: f64 = 1.0e-9;

/// The largest difference between two poses' world transforms and local rotations.
fn difference(a: &Pose, b: &Pose) -> f64 {
    assert_eq!(a.world.len(), b.world.len());
    let mut d = (a.root_translation_world_m - b.root_translation_world_m)
        .abs()
        .max_element();
    for (x, y) in a.world.iter().zip(&b.world) {
        d = d.max((x.translation_m - y.translation_m).abs().max_element());
        // (q and -q are the same rotation.)
        d = d.max(1.0 - x.rotation.dot(y.rotation).abs());
    }
    for (x, y) in a.local_rotations.iter().zip(&b.local_rotations) {
        d = d.max(1.0 - x.dot(*y).abs());
    }
    d
}

/// The commanded speed at `t_s`: a walk at 1.3 m/s, a ramp to a run at 3.2 m/s from 2 s to
/// 4 s, the run held, and back to a walk from 6 s to 8 s (the walk-run blend that the history
/// filters, and many lift-offs that it eases).
fn ramp_mps(t_s: f64) -> f64 {
    let up = ((t_s - 2.0) / 2.0).clamp(0.0, 1.0);
    let down = ((t_s - 6.0) / 2.0).clamp(0.0, 1.0);
    1.3 + 1.9 * (up - down)
}

fn walker(sim: &mut Simulation, leg_m: f64, x_m: f64) -> usize {
    sim.add_character(
        CharacterParams::for_leg_length(leg_m),
        CharacterInit {
            position_xz: DVec2::new(x_m, 0.0),
            ..CharacterInit::default()
        },
    )
    .unwrap()
}

#[test]
fn the_live_pose_after_every_step_is_the_exports_pose_of_the_same_run() {
    for leg_m in [0.8, 1.0, 1.2] {
        let mut sim = Simulation::new(WorldParams::default()).unwrap();
        let id = walker(&mut sim, leg_m, 0.0);
        let mut recorder = Recorder::new(sim.world(), 0, 1).unwrap();
        let dt = sim.world().dt_s();
        // (The recording starts with the frame before the first step: the host poses it too.)
        let mut live = vec![sim.pose(id).unwrap()];
        let mut alone = vec![live[0].clone()];
        for k in 0..1000 {
            let speed = ramp_mps(k as f64 * dt) * leg_m.sqrt();
            sim.set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, speed),
                },
            )
            .unwrap();
            sim.step(1).unwrap();
            recorder.observe(sim.world()).unwrap();
            live.push(sim.pose(id).unwrap());
            // Posing the same step again gives the same pose.
            let again = sim.pose(id).unwrap();
            assert!(difference(live.last().unwrap(), &again) <= SAME);
            alone.push(
                pose_from_frame(
                    sim.skeleton(id).unwrap(),
                    &sim.frame(id).unwrap(),
                    &PoseStyle::default(),
                )
                .unwrap(),
            );
        }
        let mut exported = recorder.finish().poses(&PoseStyle::default()).unwrap();
        // The exports lift what is under the terrain onto it after posing.
        for p in &mut exported {
            keep_above_terrain(sim.skeleton(id).unwrap(), sim.world().terrain(), p);
        }
        assert_eq!(exported.len(), live.len());
        let worst = live
            .iter()
            .zip(&exported)
            .map(|(a, b)| difference(a, b))
            .fold(0.0, f64::max);
        // Not the frame-by-frame pose: the history changes it (else the test shows nothing).
        let unlike = alone
            .iter()
            .zip(&exported)
            .map(|(a, b)| difference(a, b))
            .fold(0.0, f64::max);
        println!("leg {leg_m} m: live vs export {worst:.1e}, frame alone vs export {unlike:.2e}");
        assert!(worst <= SAME, "leg {leg_m}: {worst}");
        assert!(unlike > 1.0e-3, "leg {leg_m}: {unlike}");
    }
}

#[test]
fn each_character_keeps_its_own_history_through_removals_and_additions() {
    // Character b posed in a world with a, which is removed mid-walk, and alone.
    let mut both = Simulation::new(WorldParams::default()).unwrap();
    let a = walker(&mut both, 0.9, -2.0);
    let b = walker(&mut both, 1.1, 2.0);
    let mut only = Simulation::new(WorldParams::default()).unwrap();
    let b_only = walker(&mut only, 1.1, 2.0);
    for (sim, ids) in [(&mut both, vec![a, b]), (&mut only, vec![b_only])] {
        for id in ids {
            sim.walk_velocity(id, DVec2::new(0.0, 1.2)).unwrap();
        }
    }
    let mut late = None;
    for k in 0..600 {
        both.step(1).unwrap();
        only.step(1).unwrap();
        if k == 250 {
            both.remove_character(a).unwrap();
        }
        if k == 350 {
            // Added late: its history starts empty (its first pose is the frame's alone).
            let c = walker(&mut both, 1.0, 5.0);
            let first = both.pose(c).unwrap();
            let alone = pose_from_frame(
                both.skeleton(c).unwrap(),
                &both.frame(c).unwrap(),
                both.pose_style(),
            )
            .unwrap();
            assert!(difference(&first, &alone) <= SAME);
            late = Some(c);
        }
        if k < 250 {
            both.pose(a).unwrap();
        }
        if let Some(c) = late {
            both.pose(c).unwrap();
        }
        let (x, y) = (both.pose(b).unwrap(), only.pose(b_only).unwrap());
        assert!(difference(&x, &y) <= SAME, "step {k}");
    }
}

#[test]
fn a_bound_rig_is_posed_through_its_own_history() {
    let mut sim = Simulation::new(WorldParams::default()).unwrap();
    let id = walker(&mut sim, 1.0, 0.0);
    let target = retargeter_from_bytes(&SampleRig::default().to_glb(), None, None).unwrap();
    sim.bind_rig(id, target.clone()).unwrap();
    sim.walk_velocity(id, DVec2::new(0.0, 1.4)).unwrap();
    let mut history = PoseHistory::new();
    let mut worst: f64 = 0.0;
    for _ in 0..400 {
        sim.step(1).unwrap();
        // The character's own pose, asked too, does not disturb the rig's history.
        sim.pose(id).unwrap();
        let live = sim.rig_pose(id).unwrap();
        let mut pose = history
            .pose(
                target.proxy_skeleton(),
                &sim.frame(id).unwrap(),
                &PoseStyle::default(),
            )
            .unwrap();
        // As the rig's export: kept above the terrain after posing.
        keep_above_terrain(target.proxy_skeleton(), sim.world().terrain(), &mut pose);
        let want = target.pose(&pose).unwrap();
        for (x, y) in live.world.iter().zip(&want.world) {
            worst = worst.max((x.translation - y.translation).abs().max_element());
            worst = worst.max(1.0 - x.rotation.dot(y.rotation).abs());
        }
    }
    assert!(worst <= SAME, "{worst}");
}

/// How far a live joint may be under the terrain, m: `keep_above_terrain` puts what was under
/// on the surface (its own test holds it within 1 mm).
const UNDER_TERRAIN_M: f64 = 1.0e-3;

#[test]
fn the_live_pose_keeps_every_joint_above_the_slope_and_the_stairs() {
    // The built-in slope and stairs, posed after every step as a host does: the pose knows the
    // ground only at the contacts, so its toes and heels would reach into a ramp or a riser.
    for name in ["slope", "stairs"] {
        let mut sim = Simulation::from_builtin(name).unwrap();
        let id = sim.character_ids()[0];
        let mut deepest = f64::INFINITY;
        for _ in 0..sim.scenario_step_count().min(1500) {
            sim.step(1).unwrap();
            let pose = sim.pose(id).unwrap();
            for t in &pose.world {
                let p = t.translation_m;
                deepest = deepest.min(p.y - sim.world().terrain().height(p.x, p.z));
            }
        }
        println!("{name}: lowest joint {deepest:.4} m from the terrain (negative: under)");
        assert!(
            deepest >= -UNDER_TERRAIN_M,
            "{name}: a joint {deepest} m under the terrain"
        );
    }
}
