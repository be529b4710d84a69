//! Issue 24's command soak: random command sequences without any push, as a new user would
//! give them (velocities up to 3.5 m/s in any direction, reversals, stands and paths at
//! random times), on flat ground, stairs, slopes and hills, with random leg lengths and both
//! leg models. Each case is drawn from its seed; it runs 20 s. The test asserts that no case
//! errs, goes non-finite or falls, on any ground (issue 24; docs/reliability.md says what
//! still falls in the longer soaks); it prints every fall with its seed, terrain, the
//! command it fell under, the controller then and the body's motion:
//! `cargo test --release -p footwork-core --test command_soak -- --nocapture`.
//! `FOOTWORK_COMMAND_SOAK_CASES=N` runs N cases per leg model instead of the default,
//! `FOOTWORK_COMMAND_SOAK_FIRST_SEED=S` from seed S (docs/reliability.md, "Command soak",
//! gives the 1,000-case figures); `FOOTWORK_COMMAND_SOAK_TRACE=SEED[:spring]` prints one
//! case's state every 50 ms (every N steps with `FOOTWORK_COMMAND_SOAK_TRACE_EVERY=N`).

mod support;

use footwork_core::rng::SplitMix64;
use footwork_core::*;
use glam::DVec3;
use rayon::prelude::*;
use support::transitions::{hills, slope, stairs, LEG_MODELS};

/// Cases per leg model in `make test`.
const DEFAULT_CASES: u64 = 200;
/// Length of a case, s.
const DURATION_S: f64 = 20.0;
/// The fastest commanded speed, m/s.
const MAX_SPEED_MPS: f64 = 3.5;

/// The ground of a case.
#[derive(Debug, Clone, Copy)]
enum Ground {
    Flat,
    Stairs(f64),
    Slope(f64),
    Hills,
}

impl Ground {
    fn terrain(self) -> Terrain {
        match self {
            Ground::Flat => Terrain::flat(),
            Ground::Stairs(rise) => stairs(rise),
            Ground::Slope(deg) => slope(deg),
            Ground::Hills => hills(),
        }
    }

    fn name(self) -> String {
        match self {
            Ground::Flat => "flat".into(),
            Ground::Stairs(rise) => format!("stairs {rise:.2} m"),
            Ground::Slope(deg) => format!("slope {deg:.1} deg"),
            Ground::Hills => "hills".into(),
        }
    }

    fn kind(self) -> usize {
        match self {
            Ground::Flat => 0,
            Ground::Stairs(_) => 1,
            Ground::Slope(_) => 2,
            Ground::Hills => 3,
        }
    }
}

/// One seeded case: its ground, leg length and command schedule.
struct Case {
    seed: u64,
    ground: Ground,
    leg_m: f64,
    commands: Vec<(f64, Command)>,
}

fn describe(c: &Command) -> String {
    match c {
        Command::Stand => "stand".into(),
        Command::Velocity { velocity_mps: v } => {
            format!("velocity ({:.2}, {:.2}) m/s", v.x, v.z)
        }
        Command::Path { speed_mps, .. } => format!("path at {speed_mps:.2} m/s"),
        Command::Face { heading_rad } => format!("face {heading_rad:.2} rad"),
    }
}

impl Case {
    fn from_seed(seed: u64) -> Self {
        // Seeded through one draw so that neighbouring seeds do not share a stream.
        let mut rng = SplitMix64::new(SplitMix64::new(seed ^ 0x24).next_u64());
        let ground = match seed % 4 {
            0 => Ground::Flat,
            1 => Ground::Stairs(rng.range(0.05, 0.18)),
            2 => Ground::Slope(rng.range(2.0, 10.0)),
            _ => Ground::Hills,
        };
        let leg_m = rng.range(0.7, 1.3);
        let mut commands = Vec::new();
        let mut t = 0.0;
        let mut last = DVec3::ZERO;
        while t < DURATION_S - 2.0 {
            let c = match (rng.next_u64() % 5) as u8 {
                0 => Command::Stand,
                // A reversal of the last velocity.
                1 if last != DVec3::ZERO => Command::Velocity {
                    velocity_mps: -last,
                },
                2 => {
                    let (s, co) = rng
                        .range(-std::f64::consts::PI, std::f64::consts::PI)
                        .sin_cos();
                    let r = rng.range(1.0, 6.0);
                    Command::Path {
                        waypoints: vec![DVec3::new(r * s, 0.0, 2.0 + r * co)],
                        speed_mps: rng.range(0.5, 2.0),
                        goal_radius_m: 0.3,
                    }
                }
                _ => {
                    let (s, co) = rng
                        .range(-std::f64::consts::PI, std::f64::consts::PI)
                        .sin_cos();
                    let v = DVec3::new(s, 0.0, co) * rng.range(0.0, MAX_SPEED_MPS);
                    last = v;
                    Command::Velocity { velocity_mps: v }
                }
            };
            commands.push((t, c));
            t += rng.range(0.5, 4.0);
        }
        Self {
            seed,
            ground,
            leg_m,
            commands,
        }
    }
}

/// What one case did: `None` if it stood to the end, else (fall time, the command then).
fn run(case: &Case, leg: LegModel) -> Result<Option<(f64, String)>, String> {
    run_traced(case, leg, false)
}

/// [`run`], printing the state every 50 ms when `trace` is set.
fn run_traced(case: &Case, leg: LegModel, trace: bool) -> Result<Option<(f64, String)>, String> {
    // Every how many steps a trace prints (`FOOTWORK_COMMAND_SOAK_TRACE_EVERY`, 5 by default).
    let trace_every: u64 = std::env::var("FOOTWORK_COMMAND_SOAK_TRACE_EVERY")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5)
        .max(1);
    let mut w = World::new(WorldParams {
        terrain: case.ground.terrain(),
        ..Default::default()
    })
    .map_err(|e| e.to_string())?;
    let params = CharacterParams {
        leg_model: leg.for_leg_length(case.leg_m),
        ..CharacterParams::for_leg_length(case.leg_m)
    };
    let id = w
        .add_character(params, CharacterInit::default())
        .map_err(|e| e.to_string())?;
    let mut next = 0;
    let mut current = String::from("none");
    let mut previous = String::from("none");
    let mut since = 0.0;
    let mut fastest = 0.0f64;
    // The controller before the fall and when the last running cycle ended (s).
    let mut controller = String::from("Walking");
    let mut run_ended_s: Option<f64> = None;
    let steps = (DURATION_S / w.dt_s()).round() as u64;
    for _ in 0..steps {
        while next < case.commands.len() && case.commands[next].0 <= w.time_s() + 1e-9 {
            let c = case.commands[next].1.clone();
            previous = std::mem::replace(&mut current, describe(&c));
            since = w.time_s();
            fastest = 0.0;
            w.set_command(id, c).map_err(|e| e.to_string())?;
            next += 1;
        }
        w.step().map_err(|e| format!("seed {}: {e}", case.seed))?;
        let s = w.state(id).unwrap();
        if !(s.body.pos.is_finite() && s.body.vel.is_finite()) {
            return Err(format!("seed {}: non-finite body", case.seed));
        }
        let hv = DVec3::new(s.body.vel.x, 0.0, s.body.vel.z).length();
        if trace && ((w.time_s() / w.dt_s()).round() as u64).is_multiple_of(trace_every) {
            let g = &s.governed;
            // Each foot: S stance, w swing, f flight; where it is and, swinging, its foothold.
            let foot = |f: &Foot| {
                let c = match f.contact {
                    FootContact::Stance => 'S',
                    FootContact::Swing => 'w',
                    _ => 'f',
                };
                format!(
                    "{c} ({:5.2}, {:5.2}) -> ({:5.2}, {:5.2})",
                    f.pos_world.x, f.pos_world.z, f.swing_target.x, f.swing_target.z
                )
            };
            println!(
                "{:6.2} {:32} at ({:5.2}, {:5.2}) v ({:5.2}, {:5.2}) |v| {hv:4.2} gov {:4.2} \
                 lim {:4.2} {:?} des ({:5.2}, {:5.2}) heading {:5.2} y {:4.2} {:?} {:?} {:?} L {} R {}",
                w.time_s(),
                current,
                s.body.pos.x,
                s.body.pos.z,
                s.body.vel.x,
                s.body.vel.z,
                g.speed_mps,
                g.speed_limit_mps,
                g.limited_by,
                s.desired_velocity_mps.x,
                s.desired_velocity_mps.z,
                s.heading_rad,
                s.body.pos.y - s.feet[0].pos_world.y.min(s.feet[1].pos_world.y),
                s.gait,
                s.controller,
                s.phase,
                foot(&s.feet[0]),
                foot(&s.feet[1]),
            );
        }
        fastest = fastest.max(hv);
        if s.fall_time_s.is_none() {
            if controller == "Running" && !s.controller.is_running() {
                run_ended_s = Some(w.time_s());
            }
            controller = format!("{:?}", s.controller);
        }
        if let Some(t) = s.fall_time_s {
            let run_ended = match run_ended_s {
                Some(r) => format!("the last run ended {:.2} s before", t - r),
                None => "no run before".into(),
            };
            return Ok(Some((
                t,
                format!(
                    "{current} ({:.2} s after it; before it {previous}); speed {hv:.2} m/s, \
                     fastest since the command {fastest:.2}, gait {:?}, controller {controller} \
                     ({run_ended}), at ({:.2}, {:.2}) moving ({:.2}, {:.2}), asked ({:.2}, {:.2})",
                    t - since,
                    s.gait,
                    s.body.pos.x,
                    s.body.pos.z,
                    s.body.vel.x,
                    s.body.vel.z,
                    s.desired_velocity_mps.x,
                    s.desired_velocity_mps.z,
                ),
            )));
        }
    }
    Ok(None)
}

/// `FOOTWORK_COMMAND_SOAK_TRACE=SEED` (impulse legs) or `SEED:spring` prints one case's
/// state every 50 ms before the soak runs: what a fall's trajectory looks like.
fn trace_requested_case() {
    let Ok(spec) = std::env::var("FOOTWORK_COMMAND_SOAK_TRACE") else {
        return;
    };
    let (seed, leg_name) = spec.split_once(':').unwrap_or((&spec, "impulse"));
    let case = Case::from_seed(
        seed.parse()
            .expect("FOOTWORK_COMMAND_SOAK_TRACE=SEED[:LEGS]"),
    );
    let leg = LEG_MODELS
        .iter()
        .find(|(n, _)| *n == leg_name)
        .expect("legs: impulse or spring")
        .1;
    println!(
        "seed {seed}: {} leg {:.2} m",
        case.ground.name(),
        case.leg_m
    );
    println!("{:?}", run_traced(&case, leg, true));
}

#[test]
fn random_command_sequences_without_pushes() {
    trace_requested_case();
    let n: u64 = std::env::var("FOOTWORK_COMMAND_SOAK_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) {
            8
        } else {
            DEFAULT_CASES
        });
    let first: u64 = std::env::var("FOOTWORK_COMMAND_SOAK_FIRST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let cases: Vec<Case> = (first..first + n).map(Case::from_seed).collect();
    let mut log = String::new();
    let mut errors = Vec::new();
    for (leg_name, leg) in LEG_MODELS {
        let results: Vec<_> = cases.par_iter().map(|c| run(c, leg)).collect();
        let mut falls = [0usize; 4];
        let mut totals = [0usize; 4];
        // Stairs falls on rises above the leg's largest step height (`max_step_height_m`,
        // 0.2 of the leg): terrain beyond the character's limits.
        let mut beyond_step_height = 0usize;
        let mut lines = Vec::new();
        for (c, r) in cases.iter().zip(results) {
            totals[c.ground.kind()] += 1;
            match r {
                Err(e) => errors.push(e),
                Ok(Some((t, cmd))) => {
                    falls[c.ground.kind()] += 1;
                    if let Ground::Stairs(rise) = c.ground {
                        if rise > CharacterParams::for_leg_length(c.leg_m).max_step_height_m {
                            beyond_step_height += 1;
                        }
                    }
                    lines.push(format!(
                        "- seed {} ({}, leg {:.2} m): fell at {t:.2} s under {cmd}",
                        c.seed,
                        c.ground.name(),
                        c.leg_m
                    ));
                }
                Ok(None) => {}
            }
        }
        log += &format!(
            "{leg_name} legs: falls on flat {}/{}, stairs {}/{} ({beyond_step_height} of them on \
             rises above the leg's step height), slopes {}/{}, hills {}/{}\n",
            falls[0], totals[0], falls[1], totals[1], falls[2], totals[2], falls[3], totals[3]
        );
        // No fall, on any ground, the stairs included (issue 24).
        let fell: usize = falls.iter().sum();
        if fell > 0 {
            errors.push(format!("{leg_name} legs: {fell} falls (none allowed)"));
        }
        for l in lines {
            log += &format!("{l}\n");
        }
    }
    println!("{n} command sequences per leg model, {DURATION_S} s each, no pushes\n{log}");
    assert!(errors.is_empty(), "{errors:#?}\n{log}");
}

/// The traced falls each rule of docs/reliability.md ("Command soak") was made on, both
/// outside the default seeds but for 186: a run slowed to a walk hands over to walking with
/// the swing foot's foothold out of reach (186, 808 and 3712, impulse legs: they fell under
/// the running controller kept at a walking speed, or just after it), and a foot carrying
/// most of the body stays down when the capture point is inside the stance (1083 and 2735,
/// spring legs on the hills, 7306 on a 7.5 degree ramp: the turning steps lifted the loaded
/// foot and spread the feet until the body fell). Each must stand to the end.
#[test]
fn the_traced_falls_stand() {
    let cases = [
        (186, "impulse"),
        (808, "impulse"),
        (3712, "impulse"),
        (1083, "spring"),
        (2735, "spring"),
        (7306, "spring"),
    ];
    let fell: Vec<String> = cases
        .par_iter()
        .filter_map(|&(seed, leg_name)| {
            let leg = LEG_MODELS.iter().find(|(n, _)| *n == leg_name).unwrap().1;
            match run(&Case::from_seed(seed), leg) {
                Ok(None) => None,
                Ok(Some((t, cmd))) => Some(format!(
                    "seed {seed} ({leg_name}): fell at {t:.2} s under {cmd}"
                )),
                Err(e) => Some(e),
            }
        })
        .collect();
    assert!(fell.is_empty(), "{fell:#?}");
}
