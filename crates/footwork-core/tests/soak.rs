//! Soak test (issue 7): 10,000 seeded random pushes of up to 3x what the character recovers
//! from, in random horizontal directions and at random gait phases, on flat ground (standing
//! and walking at 1 m/s), on five 0.15 m stairs (following a path at 0.6 m/s) and on the
//! default bridge (following a path at 0.8 m/s over a 2 m drop).
//!
//! Every case must step without a `SimError` and keep every number of the state finite at
//! every step; each ends recovered (not fallen) or fallen. The counts per terrain and per
//! impulse band are printed and written to `$CARGO_TARGET_TMPDIR/soak-counts.txt`, and
//! checked for plausibility: small pushes are recovered, the largest mostly are not.
//!
//! `FOOTWORK_SOAK_CASES=N` changes the number of cases (default 10,000 with `--release`,
//! 1,000 in an unoptimised build).

mod support;

use std::fmt::Write as _;

use footwork_core::rng::SplitMix64;
use footwork_core::*;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use support::scenes::stairs_terrain;

/// The character recovers from 40 N s forward/backward (400 N x 0.1 s) and 30 N s sideways:
/// the largest impulse is three times the sagittal figure.
const MAX_IMPULSE_N_S: f64 = 120.0;
/// Every push lasts 0.1 s, like the pushes of the acceptance tests.
const PUSH_DURATION_S: f64 = 0.1;
/// Time simulated after the push starts: a fall is declared well within it.
const AFTER_PUSH_S: f64 = 3.0;
/// Width of the impulse bands of the report, N s.
const BAND_N_S: f64 = 20.0;
const BANDS: usize = 6;

/// Where and how the character moves when it is pushed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scene {
    /// Flat ground, standing still.
    FlatStanding,
    /// Flat ground, walking at 1 m/s.
    FlatWalking,
    /// Five 0.15 m stairs up and five down, following a path at 0.6 m/s.
    Stairs,
    /// The default bridge over a 2 m drop, following a path at 0.8 m/s.
    Bridge,
}

const SCENES: [Scene; 4] = [
    Scene::FlatStanding,
    Scene::FlatWalking,
    Scene::Stairs,
    Scene::Bridge,
];

impl Scene {
    fn name(self) -> &'static str {
        match self {
            Scene::FlatStanding => "flat, standing",
            Scene::FlatWalking => "flat, walking 1 m/s",
            Scene::Stairs => "stairs, path 0.6 m/s",
            Scene::Bridge => "bridge, path 0.8 m/s",
        }
    }

    /// Window of push start times, s: after the gait has settled and, on stairs and the
    /// bridge, while the character is on or near them.
    fn push_window_s(self) -> (f64, f64) {
        match self {
            Scene::FlatStanding => (0.2, 1.5),
            Scene::FlatWalking => (1.0, 3.0),
            Scene::Stairs => (1.0, 6.0),
            Scene::Bridge => (1.0, 5.0),
        }
    }
}

/// One seeded case.
#[derive(Debug, Clone, Copy)]
struct Case {
    seed: u64,
    scene: Scene,
    impulse_n_s: f64,
    direction_rad: f64,
    push_start_s: f64,
}

impl Case {
    /// The case of `seed`: the scene cycles with the seed, the rest is drawn from it.
    fn from_seed(seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x50AC);
        let scene = SCENES[(seed % 4) as usize];
        let (t0, t1) = scene.push_window_s();
        Self {
            seed,
            scene,
            impulse_n_s: rng.range(0.0, MAX_IMPULSE_N_S),
            direction_rad: rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            push_start_s: rng.range(t0, t1),
        }
    }

    fn band(&self) -> usize {
        ((self.impulse_n_s / BAND_N_S) as usize).min(BANDS - 1)
    }
}

#[derive(Debug, Clone, Copy)]
struct Outcome {
    case: Case,
    fall_time_s: Option<f64>,
    /// Over the last second: the lowest CoM height above the surface under it, m.
    min_end_height_m: f64,
    /// Over the last second: the largest tilt of the body's up axis from vertical, rad.
    max_end_tilt_rad: f64,
}

/// The bridge of `tests/model.rs`: platforms at both ends, the ground 2 m below.
fn bridge_world_params() -> WorldParams {
    let bridge = BridgeParams::default();
    WorldParams {
        terrain: bridge.ravine_terrain(2.0, 7.0, 10.0),
        bridge: Some(bridge),
        ..Default::default()
    }
}

fn path(goal_z: f64, speed_mps: f64) -> Command {
    Command::Path {
        waypoints: vec![DVec3::new(0.0, 0.0, goal_z)],
        speed_mps,
        goal_radius_m: 0.3,
    }
}

/// The world of a scene with its character (id 0) and command.
fn build(scene: Scene) -> World {
    let (params, start_z, command) = match scene {
        Scene::FlatStanding => (WorldParams::default(), 0.0, Command::Stand),
        Scene::FlatWalking => (
            WorldParams::default(),
            0.0,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 1.0),
            },
        ),
        // The first stair starts at z = 2; the last one ends at z = 6.
        Scene::Stairs => (
            WorldParams {
                terrain: stairs_terrain(),
                ..Default::default()
            },
            1.2,
            path(7.5, 0.6),
        ),
        Scene::Bridge => {
            let p = bridge_world_params();
            let far = 2.0 + p.bridge.as_ref().map_or(0.0, |b| b.length_m());
            (p, 1.2, path(far + 1.5, 0.8))
        }
    };
    let mut w = World::new(params).expect("scene parameters are valid");
    let init = CharacterInit {
        position_xz: DVec2::new(0.0, start_z),
        ..Default::default()
    };
    let id = w
        .add_character(CharacterParams::default(), init)
        .expect("default character");
    w.set_command(id, command).expect("valid command");
    w
}

/// Every number of the world's state (characters and planks), or the name of the first
/// non-finite one.
fn first_non_finite(w: &World) -> Option<String> {
    for (i, c) in w.characters().iter().enumerate() {
        let s = &c.state;
        let scalars = [
            ("heading_rad", s.heading_rad),
            ("peak_leg_force", s.peak_leg_force_body_weights),
            ("speed_error_integral_m", s.speed_error_integral_m),
            ("speed_limit_mps", s.speed_limit_mps),
            ("fall_time_s", s.fall_time_s.unwrap_or(0.0)),
        ];
        let vectors = [
            ("sustained_force_n", s.sustained_force_n),
            ("push_impulse_delivered", s.push_impulse_delivered_n_s),
            ("pull_impulse_delivered", s.pull_impulse_delivered_n_s),
            ("desired_velocity_mps", s.desired_velocity_mps),
        ];
        if !s.body.is_finite() {
            return Some(format!("character {i} body {:?}", s.body));
        }
        if let Some((name, v)) = scalars.iter().find(|(_, v)| !v.is_finite()) {
            return Some(format!("character {i} {name} = {v}"));
        }
        if let Some((name, v)) = vectors.iter().find(|(_, v)| !v.is_finite()) {
            return Some(format!("character {i} {name} = {v}"));
        }
        for (k, f) in s.feet.iter().enumerate() {
            let ok = f.pos_world.is_finite()
                && f.anchor_local.is_finite()
                && f.surface_normal.is_finite()
                && f.yaw_rad.is_finite()
                && f.leg_length_m.is_finite()
                && f.leg_target_length_m.is_finite()
                && f.impulse_n_s.is_finite()
                && f.swing_start.is_finite()
                && f.swing_target.is_finite()
                && f.swing_time_s.is_finite()
                && f.swing_duration_s.is_finite()
                && f.flight_offset_body.is_finite()
                && f.slip_distance_m.is_finite();
            if !ok {
                return Some(format!("character {i} foot {k} {f:?}"));
            }
        }
    }
    w.planks()
        .iter()
        .position(|p| !p.body.is_finite())
        .map(|k| format!("plank {k}"))
}

/// Runs one case: `Err` names the seed and what went wrong (a `SimError` or a non-finite
/// number), `Ok` tells whether and when the character fell.
fn run(case: Case) -> Result<Outcome, String> {
    let mut w = build(case.scene);
    let (s, c) = case.direction_rad.sin_cos();
    let force = DVec3::new(s, 0.0, c) * (case.impulse_n_s / PUSH_DURATION_S);
    w.add_push(
        0,
        Push {
            force_n: force,
            start_s: case.push_start_s,
            duration_s: PUSH_DURATION_S,
            point_body_m: DVec3::ZERO,
        },
    )
    .map_err(|e| format!("seed {}: push rejected: {e}", case.seed))?;
    let steps = ((case.push_start_s + AFTER_PUSH_S) / w.dt_s()).ceil() as u64;
    let last_second = steps.saturating_sub((1.0 / w.dt_s()).round() as u64);
    let (mut min_end_height_m, mut max_end_tilt_rad) = (f64::INFINITY, 0.0f64);
    for k in 0..steps {
        w.step()
            .map_err(|e| format!("seed {} ({case:?}): {e}", case.seed))?;
        if let Some(what) = first_non_finite(&w) {
            return Err(format!(
                "seed {} ({case:?}): non-finite at step {}: {what}",
                case.seed,
                w.step_index() - 1
            ));
        }
        if k >= last_second {
            let b = &w.state(0).expect("character 0").body;
            let (ground, _) = w.surface(b.pos.x, b.pos.z);
            min_end_height_m = min_end_height_m.min(b.pos.y - ground);
            let up = b.orientation * DVec3::Y;
            max_end_tilt_rad = max_end_tilt_rad.max(up.y.clamp(-1.0, 1.0).acos());
        }
    }
    // A body still going down as the window closes (low or tilted, its fall not yet
    // flagged) is followed for up to a second more: a fall flagged just after the window is
    // a fall, not one the detector missed.
    let looks_down = |h: f64, tilt: f64| h < 0.5 || tilt > 1.0;
    if w.state(0).expect("character 0").fall_time_s.is_none()
        && looks_down(min_end_height_m, max_end_tilt_rad)
    {
        for _ in 0..(1.0 / w.dt_s()).round() as u64 {
            w.step()
                .map_err(|e| format!("seed {} ({case:?}): {e}", case.seed))?;
            if w.state(0).expect("character 0").fall_time_s.is_some() {
                break;
            }
        }
    }
    let st = w.state(0).expect("character 0");
    let delivered = st.push_impulse_delivered_n_s.length();
    if (delivered - case.impulse_n_s).abs() > 1e-6 * case.impulse_n_s.max(1.0) {
        return Err(format!(
            "seed {}: delivered {delivered} N s of {} N s",
            case.seed, case.impulse_n_s
        ));
    }
    Ok(Outcome {
        case,
        fall_time_s: st.fall_time_s,
        min_end_height_m,
        max_end_tilt_rad,
    })
}

/// Recovered and total counts.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    recovered: usize,
    total: usize,
}

impl Tally {
    fn add(&mut self, recovered: bool) {
        self.total += 1;
        self.recovered += usize::from(recovered);
    }

    fn fraction(&self) -> f64 {
        self.recovered as f64 / self.total.max(1) as f64
    }

    fn cell(&self) -> String {
        format!(
            "{}/{} ({:.0}%)",
            self.recovered,
            self.total,
            100.0 * self.fraction()
        )
    }
}

/// The report: rows per scene and overall, columns per impulse band and in total.
fn report(outcomes: &[Outcome], seconds: f64) -> (String, Vec<[Tally; BANDS + 1]>) {
    let mut rows = vec![[Tally::default(); BANDS + 1]; SCENES.len() + 1];
    for o in outcomes {
        let s = SCENES.iter().position(|&s| s == o.case.scene).unwrap_or(0);
        let recovered = o.fall_time_s.is_none();
        for row in [s, SCENES.len()] {
            rows[row][o.case.band()].add(recovered);
            rows[row][BANDS].add(recovered);
        }
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Soak: {} pushes of 0-{MAX_IMPULSE_N_S} N s over {PUSH_DURATION_S} s, random \
         horizontal directions and times; 0 errors, 0 non-finite states; {seconds:.1} s wall.",
        outcomes.len()
    );
    let _ = writeln!(
        t,
        "Recovered / cases (not fallen {AFTER_PUSH_S} s after the push):"
    );
    let _ = writeln!(t);
    let mut head = String::from("| terrain |");
    let mut rule = String::from("|---|");
    for b in 0..BANDS {
        let lo = b as f64 * BAND_N_S;
        let _ = write!(head, " {lo:.0}-{:.0} N s |", lo + BAND_N_S);
        rule.push_str("---|");
    }
    head.push_str(" all |");
    rule.push_str("---|");
    let _ = writeln!(t, "{head}\n{rule}");
    for (r, row) in rows.iter().enumerate() {
        let name = SCENES.get(r).map_or("**all**", |s| s.name());
        let cells: Vec<String> = row.iter().map(Tally::cell).collect();
        let _ = writeln!(t, "| {name} | {} |", cells.join(" | "));
    }
    let small_falls: Vec<String> = outcomes
        .iter()
        .filter(|o| o.case.band() == 0 && o.fall_time_s.is_some())
        .map(|o| {
            format!(
                "seed {} ({}, {:.1} N s at {:.0} deg, t = {:.2} s, fell at {:.2} s)",
                o.case.seed,
                o.case.scene.name(),
                o.case.impulse_n_s,
                o.case.direction_rad.to_degrees(),
                o.case.push_start_s,
                o.fall_time_s.unwrap_or(f64::NAN)
            )
        })
        .collect();
    let _ = writeln!(t);
    let _ = writeln!(t, "Falls below {BAND_N_S} N s: {}", small_falls.len());
    for f in &small_falls {
        let _ = writeln!(t, "- {f}");
    }
    (t, rows)
}

#[test]
fn ten_thousand_random_pushes_never_diverge_and_small_ones_are_recovered() {
    let n: u64 = std::env::var("FOOTWORK_SOAK_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        // An unoptimised build steps over ten times slower: it runs a tenth of the cases.
        .unwrap_or(if cfg!(debug_assertions) {
            1_000
        } else {
            10_000
        });
    let cases: Vec<Case> = (0..n).map(Case::from_seed).collect();
    let started = std::time::Instant::now();
    let results: Vec<Result<Outcome, String>> = cases.par_iter().map(|&c| run(c)).collect();
    let seconds = started.elapsed().as_secs_f64();
    let errors: Vec<&String> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    assert!(
        errors.is_empty(),
        "{} of {n} cases failed; first ones:\n{}",
        errors.len(),
        errors
            .iter()
            .take(10)
            .map(|e| e.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    let outcomes: Vec<Outcome> = results.into_iter().flatten().collect();
    let (text, rows) = report(&outcomes, seconds);
    println!("{text}");
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("soak-counts.txt");
    std::fs::write(&path, &text).expect("write soak counts");
    println!("written to {}", path.display());

    // A case counted as recovered really ends up standing: over its last second the CoM
    // stays above half a leg over the surface and the body within 1 rad of upright (the
    // fall rule's own thresholds), so the fall detector missed no fall.
    let missed: Vec<String> = outcomes
        .iter()
        .filter(|o| {
            o.fall_time_s.is_none() && (o.min_end_height_m < 0.5 || o.max_end_tilt_rad > 1.0)
        })
        .map(|o| {
            format!(
                "seed {}: CoM {:.3} m above the surface, tilt {:.2} rad",
                o.case.seed, o.min_end_height_m, o.max_end_tilt_rad
            )
        })
        .collect();
    assert!(
        missed.is_empty(),
        "{} recovered cases are down: {:?}",
        missed.len(),
        &missed[..missed.len().min(10)]
    );

    // Issue 24: a push below 20 N s (what a person shrugs off) is recovered on every terrain,
    // standing, walking, on the stairs and the bridge.
    for (r, row) in rows[..SCENES.len()].iter().enumerate() {
        assert_eq!(
            row[0].recovered,
            row[0].total,
            "{}, < 20 N s: recovered only {}",
            SCENES[r].name(),
            row[0].cell()
        );
    }
    // The largest pushes (100-120 N s, 2.5x to 3x the recovered figure) fall clearly more
    // often than the smallest: the classification is not "everything recovered".
    let all = &rows[SCENES.len()];
    assert!(
        all[BANDS - 1].fraction() <= all[0].fraction() - 0.15,
        "100-120 N s: {} recovered, against {} below 20 N s",
        all[BANDS - 1].cell(),
        all[0].cell()
    );
    // Recovery does not get better with a harder push, band by band overall (with a few
    // points of slack for sampling noise).
    for b in 1..BANDS {
        assert!(
            all[b].fraction() <= all[b - 1].fraction() + 0.05,
            "band {b} recovers more often than band {}: {} vs {}",
            b - 1,
            all[b].cell(),
            all[b - 1].cell()
        );
    }
}
