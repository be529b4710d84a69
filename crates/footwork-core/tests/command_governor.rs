//! The command governor (docs/model.md, stage 2): a command the body cannot follow is
//! limited, the limit and its reason are reported in `CharacterState::governed`, and the
//! body's speed stays near the reported limit. Both leg models, several leg lengths, flat
//! ground, a ramp, stairs and hills; the acceleration bounds and the reversal rule.
//! `cargo test --release -p footwork-core --test command_governor -- --nocapture` prints the
//! figures.

mod support;

use footwork_core::*;
use glam::DVec3;
use support::transitions::{hills, slope, stairs, velocity, LEG_MODELS};

/// Gravity of the default world, m/s^2.
const G: f64 = GRAVITY_MPS2;

/// One frame of a run: time (s), the governed command, the body's horizontal velocity
/// (m/s), the body's position (m) and the gait.
struct Frame {
    time_s: f64,
    governed: GovernedCommand,
    body_vel: DVec3,
    body_pos: DVec3,
    heading_rad: f64,
}

/// A world on `terrain` with one character of leg `leg_m` (m) and leg model `leg`, sized
/// for that leg.
fn one_character(terrain: Terrain, leg: LegModel, leg_m: f64) -> (World, usize) {
    let mut w = World::new(WorldParams {
        terrain,
        ..Default::default()
    })
    .unwrap();
    let params = CharacterParams {
        leg_model: leg.for_leg_length(leg_m),
        ..CharacterParams::for_leg_length(leg_m)
    };
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    (w, id)
}

/// Runs a character of leg `leg_m` (m) on `terrain` through `commands` (from their times, s)
/// for `duration_s`; every frame, and whether it fell.
fn run(
    terrain: Terrain,
    leg: LegModel,
    leg_m: f64,
    commands: &[(f64, Command)],
    duration_s: f64,
) -> (Vec<Frame>, bool) {
    let (mut w, id) = one_character(terrain, leg, leg_m);
    let mut next = 0;
    let mut frames = Vec::new();
    while w.time_s() < duration_s - 1e-9 {
        while next < commands.len() && commands[next].0 <= w.time_s() + 1e-9 {
            w.set_command(id, commands[next].1.clone()).unwrap();
            next += 1;
        }
        w.step().unwrap();
        let s = w.state(id).unwrap();
        frames.push(Frame {
            time_s: w.time_s(),
            governed: s.governed,
            body_vel: DVec3::new(s.body.vel.x, 0.0, s.body.vel.z),
            body_pos: s.body.pos,
            heading_rad: s.heading_rad,
        });
        if s.fall_time_s.is_some() {
            return (frames, true);
        }
    }
    (frames, false)
}

/// The mean horizontal speed of the body over frames from `from_s` to `to_s`, m/s: the
/// distance covered over the time (a stride's rise and fall of the speed averages out).
fn mean_speed(frames: &[Frame], from_s: f64, to_s: f64) -> f64 {
    let inside: Vec<&Frame> = frames
        .iter()
        .filter(|f| f.time_s >= from_s && f.time_s <= to_s)
        .collect();
    let (a, b) = (inside[0], inside[inside.len() - 1]);
    let d = b.body_pos - a.body_pos;
    DVec3::new(d.x, 0.0, d.z).length() / (b.time_s - a.time_s)
}

/// A 3.5 m/s command is over every leg's top speed (`max_speed_mps`, 3 sqrt(l) m/s: Froude
/// 0.92): it is limited to it and reported as the leg's limit, and the running body's mean
/// speed over the last 3 s is within 10% of it (a running stride's losses, made up by the
/// speed's integral action, take a few per cent). At 0.7 m, the example, the limit
/// is 2.51 m/s.
#[test]
fn a_command_over_the_legs_top_speed_is_limited_and_reported() {
    let mut log = String::new();
    let mut bad = Vec::new();
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.7, 1.0, 1.3] {
            let top = CharacterParams::for_leg_length(leg_m).max_speed_mps;
            assert!((top - 3.0 * leg_m.sqrt()).abs() < 1e-9, "{top}");
            let (frames, fell) = run(
                Terrain::flat(),
                leg,
                leg_m,
                &[(0.5, velocity(0.0, 3.5))],
                10.0,
            );
            let last = frames.last().unwrap();
            let g = last.governed;
            let mean = mean_speed(&frames, 7.0, 10.0);
            log += &format!(
                "{leg_name} legs, leg {leg_m} m: limit {:.3} m/s ({:?}), governed {:.3}, \
                 body's mean over 7-10 s {mean:.3} m/s\n",
                g.speed_limit_mps, g.limited_by, g.speed_mps
            );
            if fell
                || g.limited_by != Some(CommandLimit::LegSpeed)
                || (g.speed_limit_mps - top).abs() > 1e-9
                || (g.speed_mps - top).abs() > 1e-9
                || (mean - top).abs() > 0.1 * top
            {
                bad.push(format!("{leg_name}, {leg_m} m: fell {fell}, {:?}", g));
            }
        }
    }
    println!("{log}");
    assert!(bad.is_empty(), "{bad:#?}");
}

/// A command the body can follow is not limited once reached: walking at 1.2 m/s on flat
/// ground, 30 degrees off the standing heading, reports no limit once the heading has
/// turned (from 2 s on) and asks for the command's speed.
#[test]
fn a_feasible_command_is_not_limited() {
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.7, 1.0, 1.3] {
            let (frames, fell) = run(
                Terrain::flat(),
                leg,
                leg_m,
                &[(0.5, velocity(30.0, 1.2))],
                6.0,
            );
            assert!(!fell, "{leg_name}, {leg_m} m");
            for f in frames.iter().filter(|f| f.time_s > 2.0) {
                assert_eq!(f.governed.limited_by, None, "{leg_name}, {leg_m} m");
                assert!((f.governed.speed_mps - 1.2).abs() < 1e-12);
            }
        }
    }
}

/// Above the free-change speed (Froude [`FREE_CHANGE_FROUDE`]) the governed speed rises by
/// at most [`MAX_RUNNING_ACCELERATION_G`] `g` per second toward a run and falls by at most
/// [`MAX_DECELERATION_G`] `g` per second (reported as the acceleration and the deceleration
/// limits), at any leg length: a start from standing to 3 m/s jumps at once only to the
/// free-change speed, and a stop from a run decelerates through the run-walk transition
/// before it stands, without a fall. The body stands within 4 s of the stop. A start to a
/// fast walk (Froude 0.45, under the walk-run change's 0.5) rises by at most
/// [`MAX_WALKING_ACCELERATION_G`] `g` per second.
#[test]
fn speed_changes_above_a_walk_are_bounded_per_second_of_g() {
    let mut log = String::new();
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.7, 1.0, 1.3] {
            let top = CharacterParams::for_leg_length(leg_m).max_speed_mps;
            let (frames, fell) = run(
                Terrain::flat(),
                leg,
                leg_m,
                &[(0.5, velocity(0.0, top)), (6.0, Command::Stand)],
                10.0,
            );
            assert!(!fell, "{leg_name}, {leg_m} m fell");
            let free = (FREE_CHANGE_FROUDE * G * leg_m).sqrt();
            let dt = frames[1].time_s - frames[0].time_s;
            let mut saw_acc = false;
            let mut saw_dec = false;
            for w in frames.windows(2) {
                let (a, b) = (&w[0].governed, &w[1].governed);
                let change = b.speed_mps - a.speed_mps;
                if a.speed_mps >= free - 1e-9 && change > 0.0 {
                    assert!(
                        change <= MAX_RUNNING_ACCELERATION_G * G * dt + 1e-9,
                        "{leg_name}, {leg_m} m: +{change}"
                    );
                }
                if b.speed_mps >= free && change < 0.0 {
                    assert!(
                        -change <= MAX_DECELERATION_G * G * dt + 1e-9,
                        "{leg_name}, {leg_m} m: {change}"
                    );
                }
                saw_acc |= b.limited_by == Some(CommandLimit::Acceleration);
                saw_dec |= b.limited_by == Some(CommandLimit::Deceleration);
            }
            assert!(saw_acc && saw_dec, "{leg_name}, {leg_m} m");
            // The first frame after the start asks for no more than the free-change speed.
            let first = frames.iter().find(|f| f.time_s > 0.5).unwrap();
            assert!(first.governed.speed_mps <= free + 1e-9);
            let stood = frames
                .iter()
                .find(|f| f.time_s > 6.0 && f.body_vel.length() < 0.05)
                .map(|f| f.time_s - 6.0);
            log += &format!(
                "{leg_name} legs, leg {leg_m} m: from {top:.2} m/s standing after {stood:?} s\n"
            );
            assert!(
                stood.is_some_and(|t| t < 4.0),
                "{leg_name}, {leg_m} m: {stood:?}"
            );
            // A walking target: the walking rate, and it does limit the start.
            let fast_walk = (0.45 * G * leg_m).sqrt();
            let (frames, fell) = run(
                Terrain::flat(),
                leg,
                leg_m,
                &[(0.5, velocity(0.0, fast_walk))],
                4.0,
            );
            assert!(!fell, "{leg_name}, {leg_m} m fell walking");
            let mut saw_acc = false;
            for w in frames.windows(2) {
                let (a, b) = (&w[0].governed, &w[1].governed);
                let change = b.speed_mps - a.speed_mps;
                if a.speed_mps >= free - 1e-9 && change > 0.0 {
                    assert!(
                        change <= MAX_WALKING_ACCELERATION_G * G * dt + 1e-9,
                        "{leg_name}, {leg_m} m walking: +{change}"
                    );
                }
                saw_acc |= b.limited_by == Some(CommandLimit::Acceleration);
            }
            assert!(saw_acc, "{leg_name}, {leg_m} m walking");
        }
    }
    println!("{log}");
}

/// A reversal (the command turned by more than a right angle) at a run's speed is a stop
/// with the heading held, then a turn: the heading does not move while the body still
/// moves faster than a standing body (Froude 0.01), and the body ends up going the other
/// way at the command's speed, without a fall.
#[test]
fn a_reversal_slows_down_then_turns() {
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.7, 1.0, 1.3] {
            let v = 0.8 * CharacterParams::for_leg_length(leg_m).max_speed_mps;
            let (frames, fell) = run(
                Terrain::flat(),
                leg,
                leg_m,
                &[(0.5, velocity(0.0, v)), (6.0, velocity(180.0, v))],
                16.0,
            );
            assert!(!fell, "{leg_name}, {leg_m} m fell");
            let stopped_sq = 0.01 * G * leg_m;
            let at_reversal = frames.iter().find(|f| f.time_s > 6.0).unwrap().heading_rad;
            for f in frames.iter().filter(|f| f.time_s > 6.0) {
                if f.body_vel.length_squared() <= stopped_sq {
                    break;
                }
                assert_eq!(f.heading_rad, at_reversal, "{leg_name}, {leg_m} m");
            }
            let mean_vz = {
                let a = frames.iter().find(|f| f.time_s >= 13.0).unwrap();
                let b = frames.last().unwrap();
                (b.body_pos.z - a.body_pos.z) / (b.time_s - a.time_s)
            };
            assert!(
                (mean_vz + v).abs() < 0.1 * v,
                "{leg_name}, {leg_m} m: {mean_vz} for {v}"
            );
        }
    }
}

/// On sloped ground the speed is held to Froude 0.15 (1.21 m/s for a 1 m leg) and reported
/// as the slope's limit: a 2 m/s command up a 5 and a 10 degree ramp and over the hills.
/// The body's mean speed on the ramp (3-5 m up it) and over the hills (the last 4 s) is
/// within 10% of the limit, or under it (the ramp's climb slows the walk).
#[test]
fn sloped_ground_limits_the_speed() {
    let mut log = String::new();
    let mut bad = Vec::new();
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.8, 1.0, 1.2] {
            let limit = (0.15 * G * leg_m).sqrt();
            for (ground, terrain) in [
                ("ramp 5 deg", slope(5.0)),
                ("ramp 10 deg", slope(10.0)),
                ("hills", hills()),
            ] {
                let (frames, fell) = run(terrain, leg, leg_m, &[(0.5, velocity(0.0, 2.0))], 10.0);
                let window: Vec<&Frame> = frames
                    .iter()
                    .filter(|f| match ground {
                        "hills" => f.time_s >= 6.0,
                        _ => f.body_pos.z >= 5.0 && f.body_pos.z <= 7.0,
                    })
                    .collect();
                let reported = window
                    .iter()
                    .all(|f| f.governed.limited_by == Some(CommandLimit::Slope));
                let limit_ok = window
                    .iter()
                    .all(|f| (f.governed.speed_limit_mps - limit).abs() < 1e-9);
                let mean = mean_speed(&frames, window[0].time_s, window[window.len() - 1].time_s);
                log += &format!(
                    "{leg_name} legs, leg {leg_m} m, {ground}: limit {limit:.3} m/s, \
                     body's mean {mean:.3} m/s\n"
                );
                if fell || !reported || !limit_ok || mean > 1.1 * limit {
                    bad.push(format!(
                        "{leg_name}, {leg_m} m, {ground}: fell {fell}, reported {reported}, \
                         limit {limit_ok}, mean {mean:.3} for {limit:.3}"
                    ));
                }
            }
        }
    }
    println!("{log}");
    assert!(bad.is_empty(), "{bad:#?}");
}

/// On and near stairs the speed is held to 0.92 of one tread per swing (the 0.3 m run over
/// the swing duration, 0.45 sqrt(l) s) and reported as the stairs' limit (or the
/// footholds', lower); the body climbs the built-in's 0.15 m stairs within 20% of the limit
/// or slower (the gait's pace on a flight runs up to 16% over the speed it is asked for
/// from a 2 m/s approach; tests/model.rs holds a path's climb to one tread per swing).
#[test]
fn stairs_limit_the_speed_to_a_tread_per_swing() {
    for (leg_name, leg) in LEG_MODELS {
        let leg_m = 1.0;
        let limit = 0.92 * 0.3 / CharacterParams::for_leg_length(leg_m).swing_duration_s;
        let (frames, fell) = run(stairs(0.15), leg, leg_m, &[(0.5, velocity(0.0, 2.0))], 8.0);
        assert!(!fell, "{leg_name}");
        let on: Vec<&Frame> = frames
            .iter()
            .filter(|f| f.body_pos.z >= 2.3 && f.body_pos.z <= 3.4)
            .collect();
        assert!(!on.is_empty());
        // The stairs' limit, or the footholds' when a tread holds a step shorter still.
        for f in &on {
            let g = f.governed;
            match g.limited_by {
                Some(CommandLimit::Stairs) => {
                    assert!(
                        (g.speed_limit_mps - limit).abs() < 1e-9,
                        "{leg_name}: {g:?}"
                    )
                }
                Some(CommandLimit::Footholds) => {
                    assert!(g.speed_limit_mps < limit, "{leg_name}: {g:?}")
                }
                _ => panic!("{leg_name}: {g:?}"),
            }
        }
        let dz = on[on.len() - 1].body_pos.z - on[0].body_pos.z;
        let mean = dz / (on[on.len() - 1].time_s - on[0].time_s);
        println!("{leg_name} legs: stairs limit {limit:.3} m/s, climbed at {mean:.3} m/s");
        assert!(mean <= 1.2 * limit, "{leg_name}: {mean} for {limit}");
    }
}

/// A reversal on a flight steps back the way it came with the heading held: commanded up
/// the 0.15 m stairs at 0.6 m/s and reversed once the body is on the third tread, both leg
/// models at 0.8, 1.0 and 1.2 m legs never fall, keep the heading within 0.25 rad of the
/// way up while on the flight (turned on the spot there, the feet stood on two treads and
/// the body slid down the flight: the command soak's largest class of falls), and end up
/// off the flight going the other way.
#[test]
fn a_reversal_on_a_flight_steps_back_with_the_heading_held() {
    for (leg_name, leg) in LEG_MODELS {
        for leg_m in [0.8, 1.0, 1.2] {
            let terrain = stairs(0.15);
            let (mut w, id) = one_character(terrain.clone(), leg, leg_m);
            w.set_command(id, velocity(0.0, 0.6)).unwrap();
            let mut reversed_at = None;
            let mut worst_off = 0.0f64;
            for _ in 0..2000 {
                w.step().unwrap();
                let s = w.state(id).unwrap();
                assert!(s.fall_time_s.is_none(), "{leg_name}, {leg_m} m fell");
                let z = s.body.pos.z;
                if reversed_at.is_none() && z > 2.75 {
                    w.set_command(id, velocity(180.0, 0.6)).unwrap();
                    reversed_at = Some(w.time_s());
                }
                if reversed_at.is_some() && (2.0..=3.5).contains(&z) {
                    let h = w.state(id).unwrap().heading_rad;
                    worst_off = worst_off.max(h.sin().atan2(h.cos()).abs());
                }
            }
            let s = w.state(id).unwrap();
            println!(
                "{leg_name} legs, leg {leg_m} m: reversed at {:.2} s on the third tread, \
                 heading at most {worst_off:.3} rad off the way up on the flight, at z {:.2} m \
                 at the end",
                reversed_at.unwrap(),
                s.body.pos.z
            );
            assert!(
                worst_off <= 0.25 + 1e-6,
                "{leg_name}, {leg_m} m: {worst_off}"
            );
            assert!(
                s.body.pos.z < 1.5,
                "{leg_name}, {leg_m} m: at z {}",
                s.body.pos.z
            );
        }
    }
}

/// A flight of steps higher than the leg's largest step (`max_step_height_m`, 0.2 of the
/// leg) is beyond the character: commanded at it, a 0.7 m leg (0.14 m steps) stops before
/// the built-in's 0.15 m stairs, standing, the speed limit reported as the stairs' and zero;
/// a 1.0 m leg (0.2 m steps) climbs them.
#[test]
fn stairs_higher_than_the_legs_step_are_not_climbed() {
    for (leg_name, leg) in LEG_MODELS {
        for (leg_m, climbs) in [(0.7, false), (1.0, true)] {
            let (frames, fell) = run(stairs(0.15), leg, leg_m, &[(0.5, velocity(0.0, 1.0))], 10.0);
            assert!(!fell, "{leg_name}, {leg_m} m fell");
            let end = frames.last().unwrap();
            let top = frames.iter().map(|f| f.body_pos.z).fold(f64::MIN, f64::max);
            println!(
                "{leg_name} legs, leg {leg_m} m on 0.15 m stairs: furthest z {top:.2} m, \
                 limit {:.3} m/s ({:?})",
                end.governed.speed_limit_mps, end.governed.limited_by
            );
            if climbs {
                assert!(top > 3.5, "{leg_name}, {leg_m} m: furthest z {top}");
            } else {
                assert!(top < 2.0, "{leg_name}, {leg_m} m: furthest z {top}");
                assert_eq!(end.governed.limited_by, Some(CommandLimit::Stairs));
                assert_eq!(end.governed.speed_limit_mps, 0.0);
                assert!(end.body_vel.length() < 0.05, "{leg_name}, {leg_m} m");
            }
        }
    }
}
