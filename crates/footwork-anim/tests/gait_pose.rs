//! The pose of a person (issue 21), measured on the exported BVH read back by the test's own
//! reader (`tests/support/bvh_reader.rs`, no code shared with the writer): walks at 1.0, 1.3
//! and 1.6 m/s and runs at 2.5, 3 and 4 m/s for legs of 0.8, 1.0 and 1.2 m, figures per gait
//! cycle after the gait settles, against human bands (Perry & Burnfield, *Gait Analysis*, and
//! Winter, *Biomechanics and Motor Control of Human Movement*, for walking; Novacheck, *The
//! biomechanics of running*, Gait & Posture 1998, for running; sources and definitions in
//! docs/formats.md, "The pose"). Print the table with
//! `cargo test --release -p footwork-anim --test gait_pose -- --nocapture`.
//!
//! Angles, all from the joints' world positions and rotations of the BVH's forward
//! kinematics, the character walking along +Z with +Y up:
//! - knee flexion: the angle between the thigh (hip to knee) and the shank (knee to ankle);
//! - thigh: the thigh's angle from the downward vertical in the walking (Y-Z) plane, flexion
//!   (knee ahead of the hip) positive;
//! - ankle plantarflexion: 90 degrees less the angle between the shank (knee to ankle) and
//!   the foot's forward axis (neutral: the foot at right angles to the shank);
//! - foot pitch: the foot's forward axis above the horizontal, toe-up positive;
//! - trunk lean: the hips-to-neck line from vertical in the walking plane, forward positive;
//! - elbow flexion: the angle between the upper arm and the forearm;
//! - arm phase: the correlation over a cycle between an upper arm's swing angle in the walking
//!   plane and the same side's thigh angle (-1: the arm swings back as the leg swings
//!   forward);
//! - snap: the largest rotation of any joint's local rotation between two frames (10 ms);
//! - toe speed: the toe tip's vertical speed while it is within 2 cm of the ground;
//! - skate: the largest horizontal move between two stance frames of a point of the sole
//!   (heel, ball, toe tip) that touches the ground (within 3 mm of it) in both.

mod support;

use footwork_anim::{record_steps, to_bvh, BvhOptions, Recording};
use footwork_core::glam::DVec3;
use footwork_core::{CharacterInit, CharacterParams, Command, FootContact, World, WorldParams};
use support::bvh_reader::{apply, forward_kinematics, parse_bvh, M3};

/// Seconds simulated before the figures (the gait has settled by then).
const WARMUP_S: f64 = 4.0;
/// Seconds measured.
const WINDOW_S: f64 = 4.0;
/// A point of the sole within this of the ground touches it, m.
const TOUCH_M: f64 = 0.003;
/// The toe's speed is measured while it is within this of the ground, m.
const NEAR_GROUND_M: f64 = 0.02;

const LEGS_M: [f64; 3] = [0.8, 1.0, 1.2];
const WALKS_MPS: [f64; 3] = [1.0, 1.3, 1.6];
const RUNS_MPS: [f64; 3] = [2.5, 3.0, 4.0];

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::new(a[0], a[1], a[2])
}

fn rot(m: &M3, v: DVec3) -> DVec3 {
    v3(apply(m, [v.x, v.y, v.z]))
}

fn angle_deg(a: DVec3, b: DVec3) -> f64 {
    (a.dot(b) / (a.length() * b.length()))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// Angle of `v` from the downward vertical in the walking plane, forward positive, degrees.
fn from_down_deg(v: DVec3) -> f64 {
    v.z.atan2(-v.y).to_degrees()
}

/// Rotation angle of `a^T b` (two rotation matrices), degrees.
fn rotation_between_deg(a: &M3, b: &M3) -> f64 {
    let trace: f64 = (0..3)
        .map(|i| (0..3).map(|k| a[k][i] * b[k][i]).sum::<f64>())
        .sum();
    ((trace - 1.0) * 0.5).clamp(-1.0, 1.0).acos().to_degrees()
}

/// The joints of one frame the figures read.
struct FrameAngles {
    knee: [f64; 2],
    thigh: [f64; 2],
    plantarflexion: [f64; 2],
    foot_pitch: [f64; 2],
    trunk: f64,
    elbow: [f64; 2],
    arm: [f64; 2],
    /// Heel, ball and toe tip of each foot, world, m.
    sole: [[DVec3; 3]; 2],
    /// Local rotations (world rotation relative to the parent's).
    local: Vec<M3>,
}

fn transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|i| [m[0][i], m[1][i], m[2][i]])
}

fn mul(a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// One simulated scenario: the recording and each frame's angles from the BVH.
struct Run {
    recording: Recording,
    frames: Vec<FrameAngles>,
}

fn run(leg_m: f64, speed_mps: f64) -> Run {
    let mut world = World::new(WorldParams::default()).unwrap();
    let id = world
        .add_character(
            CharacterParams::for_leg_length(leg_m),
            CharacterInit::default(),
        )
        .unwrap();
    world
        .set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, speed_mps),
            },
        )
        .unwrap();
    let steps = ((WARMUP_S + WINDOW_S) / world.dt_s()).round() as u64;
    let recording = record_steps(&mut world, id, steps, 1).unwrap();
    let bvh = parse_bvh(&to_bvh(&recording, BvhOptions::default()).unwrap()).unwrap();
    let skeleton = &recording.skeleton;
    let h = *skeleton.humanoid_joints();
    let names: Vec<&str> = bvh.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, skeleton.names());
    let ends = skeleton.end_sites_m();
    let frames = bvh
        .frames
        .iter()
        .map(|values| {
            let fk = forward_kinematics(&bvh, values);
            let p = |j: usize| v3(fk[j].0);
            let r = |j: usize| &fk[j].1;
            let side = |s: usize| {
                let (hip, knee, ankle) = (p(h.up_leg[s]), p(h.leg[s]), p(h.foot[s]));
                let toe_fwd = rot(r(h.foot[s]), DVec3::Z);
                let shank = ankle - knee;
                let heel = ankle + rot(r(h.foot[s]), skeleton.heel_offset_foot_local_m(s));
                let ball = p(h.toe_base[s]);
                let tip = ball + rot(r(h.toe_base[s]), ends[h.toe_base[s]].unwrap());
                let (shoulder, elbow, wrist) = (p(h.arm[s]), p(h.fore_arm[s]), p(h.hand[s]));
                (
                    angle_deg(knee - hip, shank),
                    from_down_deg(knee - hip),
                    90.0 - angle_deg(shank, toe_fwd),
                    toe_fwd.y.asin().to_degrees(),
                    angle_deg(elbow - shoulder, wrist - elbow),
                    from_down_deg(elbow - shoulder),
                    [heel, ball, tip],
                )
            };
            let (l, rr) = (side(0), side(1));
            let up = p(h.neck) - p(h.hips);
            let local = (0..fk.len())
                .map(|j| match skeleton.parents()[j] {
                    None => fk[j].1,
                    Some(q) => mul(&transpose(&fk[q].1), &fk[j].1),
                })
                .collect();
            FrameAngles {
                knee: [l.0, rr.0],
                thigh: [l.1, rr.1],
                plantarflexion: [l.2, rr.2],
                foot_pitch: [l.3, rr.3],
                trunk: up.z.atan2(up.y).to_degrees(),
                elbow: [l.4, rr.4],
                arm: [l.5, rr.5],
                sole: [l.6, rr.6],
                local,
            }
        })
        .collect();
    Run { recording, frames }
}

/// Figures of one gait cycle of one side (touchdown to touchdown).
#[derive(Debug, Clone, Copy, Default)]
struct Cycle {
    knee_at_strike: f64,
    stance_knee_peak: f64,
    swing_knee_peak: f64,
    thigh_flexion: f64,
    thigh_extension: f64,
    plantarflexion_at_toe_off: f64,
    pitch_at_touchdown: f64,
    pitch_at_lift_off: f64,
    /// Share of the stance until the foot is flat (pitch within 1 degree), 0-1.
    flat_after: f64,
    trunk: f64,
    elbow_min: f64,
    elbow_max: f64,
    arm_phase: f64,
    snap_deg: f64,
    toe_speed_mps: f64,
    skate_m: f64,
    /// Joint of the largest snap.
    snap_joint: usize,
    /// Frames after lift-off of the largest snap.
    snap_at: f64,
    /// Forward offset of the foot from its hip per leg length at touchdown and lift-off.
    x_td: f64,
    x_lo: f64,
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt().max(1e-12)
}

fn cycles(run: &Run) -> Vec<Cycle> {
    let rec = &run.recording;
    let dt = rec.frame_time_s();
    let first = (WARMUP_S / dt).round() as usize;
    let stance = |i: usize, s: usize| rec.frames[i].feet[s].contact == FootContact::Stance;
    let mut out = Vec::new();
    for s in 0..2 {
        let touchdowns: Vec<usize> = (first.max(1)..rec.frames.len())
            .filter(|&i| stance(i, s) && !stance(i - 1, s))
            .collect();
        for w in touchdowns.windows(2) {
            let (td, next) = (w[0], w[1]);
            let Some(lo) = (td..next).find(|&i| !stance(i, s)) else {
                continue;
            };
            let f = &run.frames;
            let range = |a: usize, b: usize, g: &dyn Fn(&FrameAngles) -> f64| {
                (a..b)
                    .map(|i| g(&f[i]))
                    .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)))
            };
            let flat = (td..lo)
                .find(|&i| f[i].foot_pitch[s].abs() < 1.0)
                .unwrap_or(lo);
            let elbows = range(td, next, &|a| a.elbow[0].min(a.elbow[1]));
            let elbows_hi = range(td, next, &|a| a.elbow[0].max(a.elbow[1]));
            let arm: Vec<f64> = (td..next).map(|i| f[i].arm[s]).collect();
            let thigh: Vec<f64> = (td..next).map(|i| f[i].thigh[s]).collect();
            let mut snap: f64 = 0.0;
            let mut toe_speed: f64 = 0.0;
            let mut skate: f64 = 0.0;
            let mut snap_joint = 0;
            let mut snap_at = 0.0;
            let x = |i: usize| {
                let foot = &rec.frames[i].feet[s];
                (foot.pos_world.z - foot.hip_pos_world.z) / rec.frames[i].leg_rest_length_m
            };
            for i in td..next {
                for (a, b) in f[i].local.iter().zip(&f[i + 1].local).skip(1) {
                    snap = snap.max(rotation_between_deg(a, b));
                }
                for (j, (a, b)) in f[i].local.iter().zip(&f[i + 1].local).enumerate().skip(1) {
                    if rotation_between_deg(a, b) >= snap {
                        snap_joint = j;
                        snap_at = (i - td) as f64 - (lo - td) as f64;
                    }
                }
                let (t0, t1) = (f[i].sole[s][2], f[i + 1].sole[s][2]);
                if t0.y.min(t1.y) < NEAR_GROUND_M {
                    toe_speed = toe_speed.max((t1.y - t0.y).abs() / dt);
                }
                if stance(i, s) && stance(i + 1, s) && !rec.frames[i + 1].feet[s].slipping {
                    for k in 0..3 {
                        let (a, b) = (f[i].sole[s][k], f[i + 1].sole[s][k]);
                        if a.y.max(b.y) < TOUCH_M {
                            skate = skate.max(DVec3::new(b.x - a.x, 0.0, b.z - a.z).length());
                        }
                    }
                }
            }
            out.push(Cycle {
                knee_at_strike: f[td].knee[s],
                stance_knee_peak: range(td, lo, &|a| a.knee[s]).1,
                swing_knee_peak: range(lo, next, &|a| a.knee[s]).1,
                thigh_flexion: range(td, next, &|a| a.thigh[s]).1,
                thigh_extension: -range(td, next, &|a| a.thigh[s]).0,
                plantarflexion_at_toe_off: f[lo].plantarflexion[s],
                pitch_at_touchdown: f[td].foot_pitch[s],
                pitch_at_lift_off: f[lo].foot_pitch[s],
                flat_after: (flat - td) as f64 / (lo - td) as f64,
                trunk: (td..next).map(|i| f[i].trunk).sum::<f64>() / (next - td) as f64,
                elbow_min: elbows.0,
                elbow_max: elbows_hi.1,
                arm_phase: correlation(&arm, &thigh),
                snap_deg: snap,
                toe_speed_mps: toe_speed,
                skate_m: skate,
                snap_joint,
                snap_at,
                x_td: x(td),
                x_lo: x(lo),
            });
        }
    }
    out
}

/// A figure's smallest and largest value over the cycles.
fn span(cycles: &[Cycle], g: fn(&Cycle) -> f64) -> (f64, f64) {
    cycles
        .iter()
        .map(g)
        .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

type Figure = (&'static str, fn(&Cycle) -> f64);

const FIGURES: [Figure; 20] = [
    ("snap_at", |c| c.snap_at),
    ("x@TD", |c| c.x_td),
    ("x@LO", |c| c.x_lo),
    ("snapj", |c| c.snap_joint as f64),
    ("knee@HS", |c| c.knee_at_strike),
    ("knee st", |c| c.stance_knee_peak),
    ("knee sw", |c| c.swing_knee_peak),
    ("thigh+", |c| c.thigh_flexion),
    ("thigh-", |c| c.thigh_extension),
    ("PF@TO", |c| c.plantarflexion_at_toe_off),
    ("pitch@TD", |c| c.pitch_at_touchdown),
    ("pitch@LO", |c| c.pitch_at_lift_off),
    ("flat@", |c| c.flat_after),
    ("trunk", |c| c.trunk),
    ("elb min", |c| c.elbow_min),
    ("elb max", |c| c.elbow_max),
    ("armphase", |c| c.arm_phase),
    ("snap", |c| c.snap_deg),
    ("toe v", |c| c.toe_speed_mps),
    ("skate mm", |c| c.skate_m * 1e3),
];

fn print(name: &str, cycles: &[Cycle]) {
    let mut line = format!("{name:<14} n={:<3}", cycles.len());
    for (label, g) in FIGURES {
        let (lo, hi) = span(cycles, g);
        line += &format!(" {label} {lo:.2}..{hi:.2} |");
    }
    println!("{line}");
}

#[test]
fn walks_and_runs_measured_on_the_bvh() {
    for leg in LEGS_M {
        for speed in WALKS_MPS.iter().chain(&RUNS_MPS) {
            let r = run(leg, *speed);
            let c = cycles(&r);
            let name = format!("L{leg} v{speed}");
            print(&name, &c);
            assert!(c.len() >= 4, "{name}: {} cycles", c.len());
            let (_, phase) = span(&c, |c| c.arm_phase);
            assert!(phase < -0.5, "{name}: arms not in anti-phase ({phase:.2})");
        }
    }
}
