//! Issue 15: a human gait. Straight walking at the speeds of the table with both leg
//! models, running, dynamic similarity across leg lengths, the push-recovery floors of
//! `footwork sweep`, footholds that stay on the bridge deck, and lengths that scale with the
//! leg. The ranges are the issue's, from human gait data for a 1 m leg (hip height); each
//! test prints its figures (`cargo test --release -p footwork-core --test human_gait --
//! --nocapture`).

mod support;

use footwork_core::*;
use glam::{DVec2, DVec3};
use support::gait_metrics::{measure_straight_gait, GaitFigures, TABLE_HEADER};
use support::mean_and_sd;
use support::scenes::{bridge_world, cross_bridge, walk_along_z};

/// The window: a 14 s walk, figures after 5 s (the gait has settled by then).
const WARMUP_S: f64 = 5.0;
const WINDOW_S: f64 = 9.0;

const LEG_MODELS: [(&str, LegModel); 2] = [
    ("impulse", LegModel::IMPULSE_DEFAULT),
    ("spring", LegModel::SPRING_DEFAULT),
];

fn with_leg(leg_model: LegModel) -> CharacterParams {
    CharacterParams {
        leg_model,
        ..Default::default()
    }
}

/// One row of the table: commanded speed, cadence, step length and double-support
/// ranges (steps/min, m, share of frames).
struct Row {
    speed_mps: f64,
    cadence: (f64, f64),
    step_length_m: (f64, f64),
    double_support: (f64, f64),
}

const TABLE: [Row; 4] = [
    Row {
        speed_mps: 0.6,
        cadence: (75.0, 105.0),
        step_length_m: (0.34, 0.48),
        double_support: (0.12, 0.45),
    },
    Row {
        speed_mps: 1.0,
        cadence: (95.0, 115.0),
        step_length_m: (0.52, 0.63),
        double_support: (0.10, 0.35),
    },
    Row {
        speed_mps: 1.3,
        cadence: (105.0, 125.0),
        step_length_m: (0.62, 0.75),
        double_support: (0.08, 0.30),
    },
    Row {
        speed_mps: 1.6,
        cadence: (115.0, 135.0),
        step_length_m: (0.71, 0.84),
        double_support: (0.05, 0.28),
    },
];

fn within(x: f64, (lo, hi): (f64, f64)) -> bool {
    (lo..=hi).contains(&x)
}

/// The smoothness and force limits of steady walking: no CoM velocity change above
/// 0.15 m/s in one 10 ms frame (1.5 g, a person's body accelerates far less) and no leg
/// force above 2.5 body weights (people walk at 1-1.5).
fn check_smooth(name: &str, f: &GaitFigures) -> Vec<String> {
    let mut bad = Vec::new();
    if f.max_velocity_change_per_frame_mps > 0.15 {
        bad.push(format!(
            "{name}: CoM velocity change {:.3} m/s in one frame",
            f.max_velocity_change_per_frame_mps
        ));
    }
    if f.peak_leg_force_body_weights() > 2.5 {
        bad.push(format!(
            "{name}: peak leg force {:.2} body weights",
            f.peak_leg_force_body_weights()
        ));
    }
    bad
}

fn table_row(row: &Row) {
    let mut bad = Vec::new();
    println!("{TABLE_HEADER}");
    for (name, leg) in LEG_MODELS {
        let f = measure_straight_gait(with_leg(leg), row.speed_mps, WARMUP_S, WINDOW_S);
        println!("{} {name}", f.row());
        assert!(!f.fell, "{name} fell at {} m/s", row.speed_mps);
        // The integral action holds the mean speed (5%: a step's share of the window).
        if (f.mean_speed_mps - row.speed_mps).abs() > 0.05 * row.speed_mps {
            bad.push(format!("{name}: mean speed {:.3} m/s", f.mean_speed_mps));
        }
        if !within(f.cadence_steps_per_min, row.cadence) {
            bad.push(format!(
                "{name}: cadence {:.1} steps/min",
                f.cadence_steps_per_min
            ));
        }
        if !within(f.step_length_m, row.step_length_m) {
            bad.push(format!("{name}: step length {:.3} m", f.step_length_m));
        }
        if !within(f.double_support_share, row.double_support) {
            bad.push(format!(
                "{name}: double support {:.1}%",
                100.0 * f.double_support_share
            ));
        }
        if f.flight_share > 0.0 {
            bad.push(format!("{name}: flight in a walk"));
        }
        bad.extend(check_smooth(name, &f));
    }
    assert!(bad.is_empty(), "at {} m/s: {bad:#?}", row.speed_mps);
}

#[test]
fn walking_at_0_6_mps_has_a_human_cadence_step_length_double_support_and_smooth_body() {
    table_row(&TABLE[0]);
}

#[test]
fn walking_at_1_0_mps_has_a_human_cadence_step_length_double_support_and_smooth_body() {
    table_row(&TABLE[1]);
}

#[test]
fn walking_at_1_3_mps_has_a_human_cadence_step_length_double_support_and_smooth_body() {
    table_row(&TABLE[2]);
}

#[test]
fn walking_at_1_6_mps_has_a_human_cadence_step_length_double_support_and_smooth_body() {
    table_row(&TABLE[3]);
}

/// Dynamic similarity's check for the legs of 0.8 and 1.2 m: `figures` is their
/// (cadence x sqrt(l/g), step length / l); each pair must agree within 10%.
fn compare_dimensionless(name: &str, figures: [(f64, f64); 2], bad: &mut Vec<String>) {
    let [(c_short, s_short), (c_tall, s_tall)] = figures;
    println!(
        "{name}: cadence sqrt(l/g) {c_short:.3} vs {c_tall:.3}, step/l {s_short:.3} vs {s_tall:.3}"
    );
    if (c_short - c_tall).abs() > 0.1 * c_tall {
        bad.push(format!("{name}: cadence {c_short:.3} vs {c_tall:.3}"));
    }
    if (s_short - s_tall).abs() > 0.1 * s_tall {
        bad.push(format!("{name}: step length {s_short:.3} vs {s_tall:.3}"));
    }
}

/// Dynamic similarity (Alexander): legs of 0.8 m and 1.2 m at the same Froude number
/// v^2/(g l) walk with the same cadence x sqrt(l/g) and step length / l, within 10%.
#[test]
fn legs_of_0_8_and_1_2_m_at_one_froude_number_walk_alike() {
    let g = GRAVITY_MPS2;
    let froude = 0.1; // 1.0 m/s for the 1 m leg
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        let figures = [0.8, 1.2].map(|l| {
            let params = CharacterParams {
                leg_model: leg,
                ..CharacterParams::for_leg_length(l)
            };
            let speed = (froude * g * l).sqrt();
            let f = measure_straight_gait(params, speed, WARMUP_S, WINDOW_S);
            println!("{name} leg {l} m: {}", f.row());
            assert!(!f.fell, "{name}: the {l} m leg fell");
            (f.dimensionless_cadence(l, g), f.step_length_m / l)
        });
        compare_dimensionless(name, figures, &mut bad);
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// A character with only `leg_rest_length_m` set, from 0.35 m (once refused) to 2 m, is valid (every length
/// default follows the leg) and walks at Froude 0.1 without falling.
#[test]
fn a_leg_of_half_a_metre_to_two_metres_alone_is_valid_and_walks() {
    for l in [0.35, 0.5, 0.7, 1.0, 1.5, 2.0] {
        let params = CharacterParams::for_leg_length(l);
        params
            .validate()
            .unwrap_or_else(|e| panic!("a {l} m leg: {e}"));
        let speed = (0.1 * GRAVITY_MPS2 * l).sqrt();
        let f = measure_straight_gait(params, speed, 3.0, 6.0);
        println!("leg {l} m at {speed:.2} m/s: {}", f.row());
        assert!(!f.fell, "the {l} m leg fell");
        assert!(
            (f.mean_speed_mps - speed).abs() <= 0.1 * speed,
            "the {l} m leg walked at {} m/s for {speed}",
            f.mean_speed_mps
        );
    }
}

/// The largest impulse `footwork sweep` finds recovered must stay at or above the issue's
/// floors, on the sweep's own grid: 0.1 s pushes on 10 N s steps, each recovered when the
/// character has not fallen 4 s after it, the leg force capped at 10 body weights. Standing:
/// 70 N s forward and backward, 50 N s sideways (every diagonal at least the sideways floor);
/// walking at 1 m/s: 30 N s from every direction at six push times over a stride.
#[test]
fn push_recovery_stays_above_the_sweep_floors() {
    let cap = 10.0;
    let mut failures = Vec::new();
    let mut cases = Vec::new();
    for d in 0..8 {
        let deg = 45.0 * d as f64;
        let floor = match d {
            0 | 4 => 70.0,
            _ => 50.0,
        };
        cases.push((false, deg, 1.0, floor));
        // One stride: two steps of the steady gait at 1 m/s.
        let stride_s = 2.0 * planner::steady_step_duration_s(1.0, 1.0, GRAVITY_MPS2);
        for k in 0..6 {
            cases.push((true, deg, 3.0 + stride_s * k as f64 / 6.0, 30.0));
        }
    }
    for (walking, deg, start_s, floor) in cases {
        let mut impulse = 10.0;
        while impulse <= floor + 1e-9 {
            let mut w = World::new(WorldParams::default()).unwrap();
            let params = CharacterParams {
                max_leg_force_body_weights: cap,
                ..Default::default()
            };
            let id = w.add_character(params, CharacterInit::default()).unwrap();
            if walking {
                w.set_command(id, walk_along_z(1.0)).unwrap();
            }
            let rad = f64::to_radians(deg);
            let force = impulse / 0.1;
            w.add_push(
                id,
                Push {
                    force_n: DVec3::new(force * rad.sin(), 0.0, force * rad.cos()),
                    start_s,
                    duration_s: 0.1,
                    point_body_m: DVec3::ZERO,
                },
            )
            .unwrap();
            w.step_n(((start_s + 0.1 + 4.0) / w.dt_s()).round() as u64)
                .unwrap();
            if let Some(t) = w.state(id).unwrap().fall_time_s {
                failures.push(format!(
                    "{} {deg} deg at {start_s:.2} s: {impulse} N s fell at {t:.2} s",
                    if walking { "walking" } else { "standing" }
                ));
                break;
            }
            impulse += 10.0;
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A sideways push under 20 N s while crossing the bridge is met by corrective steps on the
/// deck: every touchdown between the bridge's ends lands on a plank, and the crossing ends
/// at the goal.
#[test]
fn a_sideways_push_on_the_bridge_is_met_with_steps_on_the_deck() {
    let mut bad = Vec::new();
    for impulse in [10.0, 15.0, 19.0] {
        for side in [1.0, -1.0] {
            for start_s in [3.0, 3.2, 3.4, 3.6] {
                let (mut w, far) = bridge_world();
                let id = w
                    .add_character(CharacterParams::default(), CharacterInit::default())
                    .unwrap();
                w.set_command(id, cross_bridge(far)).unwrap();
                w.add_push(
                    id,
                    Push {
                        force_n: DVec3::new(side * impulse / 0.1, 0.0, 0.0),
                        start_s,
                        duration_s: 0.1,
                        point_body_m: DVec3::ZERO,
                    },
                )
                .unwrap();
                let mut off_deck = 0;
                for _ in 0..2500 {
                    w.step().unwrap();
                    let start = w.bridge().unwrap().params.start_xz.y;
                    for e in w.events() {
                        let between = (start..far).contains(&e.pos_world.z);
                        if e.kind == FootstepKind::Touchdown
                            && between
                            && e.support == SupportBody::Ground
                        {
                            off_deck += 1;
                        }
                    }
                }
                let s = w.state(id).unwrap();
                if off_deck > 0 || s.fall_time_s.is_some() || !s.goal_reached {
                    bad.push(format!(
                        "{impulse} N s to {side} at {start_s} s: {off_deck} steps off the deck, \
                         fell {:?}, goal {}",
                        s.fall_time_s, s.goal_reached
                    ));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The paper's bridge experiment, random single-frame pushes while crossing (500-1500 N for
/// one 10 ms frame: 5-15 N s), reaches the goal whatever the seed.
#[test]
fn the_bridge_crossing_under_random_pushes_reaches_the_goal_for_every_seed() {
    let mut bad = Vec::new();
    for seed in 0..200 {
        let (mut w, far) = bridge_world();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_random_pushes(
            id,
            RandomPushes {
                seed,
                start_s: 1.0,
                end_s: 12.0,
                min_interval_s: 1.0,
                max_interval_s: 2.0,
                min_force_n: 500.0,
                max_force_n: 1500.0,
            },
        )
        .unwrap();
        w.set_command(id, cross_bridge(far)).unwrap();
        w.step_n(2500).unwrap();
        let s = w.state(id).unwrap();
        if s.fall_time_s.is_some() || !s.goal_reached {
            bad.push(format!(
                "seed {seed}: fell {:?}, goal {}, at {:?}",
                s.fall_time_s,
                s.goal_reached,
                DVec2::new(s.body.pos.x, s.body.pos.z)
            ));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Step-to-step figures of a straight walk under a constant pull: the mean speed of each
/// step (touchdown to touchdown, m/s), and the steps that landed behind the one before.
fn per_step_speeds(
    params: CharacterParams,
    pull_n: f64,
    speed_mps: f64,
) -> (Vec<f64>, usize, bool) {
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, walk_along_z(speed_mps)).unwrap();
    w.add_pull(
        id,
        Pull {
            force_n: DVec3::new(0.0, 0.0, pull_n),
            start_s: 0.0,
            end_s: f64::INFINITY,
        },
    )
    .unwrap();
    w.step_n(300).unwrap();
    let mut touchdowns: Vec<(f64, f64, f64)> = Vec::new();
    for _ in 0..1500 {
        w.step().unwrap();
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                let com_z = w.state(id).unwrap().body.pos.z;
                touchdowns.push((e.time_s, com_z, e.pos_world.z));
            }
        }
    }
    let speeds = touchdowns
        .windows(2)
        .map(|p| (p[1].1 - p[0].1) / (p[1].0 - p[0].0))
        .collect();
    let backward = touchdowns.windows(2).filter(|p| p[1].2 < p[0].2).count();
    (speeds, backward, w.state(id).unwrap().fall_time_s.is_some())
}

/// Eq 8 in the paper's own setting: the point-mass body (`oriented_body = false`) walking at
/// 1 m/s under a steady forward pull, with and without the bias, with and without the
/// push-off. Prints the mean and the step-to-step spread (standard deviation) of the
/// per-step speed and the backward steps. Under 50 N (0.07 body weights) in the paper's own
/// model, without the push-off (the paper has none), the paper's claim holds: with the bias
/// the mean step speed is the command within 5% and the spread is less than half of what it
/// is without. With the push-off, which already sizes each step's push to the speed error,
/// the bias neither helps nor hurts by more than 0.01 m/s (docs/model.md says why). Under
/// 100 N the figures are printed (no fall; the speed runs above the command either way).
#[test]
fn eq8_in_the_papers_setting_the_point_mass_under_a_steady_pull() {
    println!("| pull (N) | push-off | bias | mean step speed (m/s) | step-to-step sd (m/s) | backward steps |");
    for pull in [50.0, 100.0] {
        for push_off in [true, false] {
            let mut spread = [0.0; 2];
            for (k, bias) in [true, false].into_iter().enumerate() {
                let params = CharacterParams {
                    oriented_body: false,
                    pull_bias_enabled: bias,
                    push_off_enabled: push_off,
                    ..Default::default()
                };
                let (speeds, backward, fell) = per_step_speeds(params, pull, 1.0);
                let (mean, sd) = mean_and_sd(&speeds);
                println!("| {pull} | {push_off} | {bias} | {mean:.3} | {sd:.3} | {backward} |");
                assert!(!fell, "pull {pull}, push-off {push_off}, bias {bias}: fell");
                if bias && pull == 50.0 {
                    assert!(
                        (mean - 1.0).abs() <= 0.05,
                        "pull {pull}, push-off {push_off}: mean step speed {mean}"
                    );
                }
                spread[k] = sd;
            }
            if pull == 50.0 {
                let [with_bias, without] = spread;
                if push_off {
                    assert!(
                        (with_bias - without).abs() <= 0.01,
                        "push-off: step-to-step sd {with_bias:.4} with the bias, {without:.4} without"
                    );
                } else {
                    assert!(
                        with_bias < 0.5 * without,
                        "no push-off: step-to-step sd {with_bias:.4} with the bias, {without:.4} without"
                    );
                }
            }
        }
    }
}

/// Running at 3 m/s (Froude 0.92, above the walk-run transition), for both leg models:
/// flight phases of 10-45% of frames, a cadence of 150-190 steps/min, steps of 0.95-1.20 m,
/// the peak leg force at or below 4 body weights, the mean speed the command within 5%, no
/// fall, and the gait labelled running. Prints the figures.
#[test]
fn running_at_3_m_s_has_flight_cadence_step_length_and_soft_legs() {
    println!("{TABLE_HEADER}");
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        let f = measure_straight_gait(with_leg(leg), 3.0, WARMUP_S, WINDOW_S);
        println!("{} {name}", f.row());
        let checks = [
            (!f.fell, "fell"),
            ((0.10..=0.45).contains(&f.flight_share), "flight share"),
            (
                (150.0..=190.0).contains(&f.cadence_steps_per_min),
                "cadence",
            ),
            ((0.95..=1.20).contains(&f.step_length_m), "step length"),
            (f.peak_leg_force_body_weights() <= 4.0, "peak leg force"),
            ((f.mean_speed_mps - 3.0).abs() <= 0.05 * 3.0, "mean speed"),
        ];
        for (ok, what) in checks {
            if !ok {
                bad.push(format!("{name}: {what}: {}", f.row()));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// A step whose mean speed is this far off the command's (m/s) is a stumble: the speed error
/// the planner itself treats as urgent (quick steps after a push).
const STUMBLE_SPEED_ERROR_MPS: f64 = 0.4;

/// Dynamic similarity while running: legs of 0.8 m and 1.2 m at the Froude number of 3 m/s
/// for the 1 m leg (0.92) run with the same cadence x sqrt(l/g) and step length / l within
/// 10%, both leg models, with a flight phase and without falling.
#[test]
fn legs_of_0_8_and_1_2_m_at_one_froude_number_run_alike() {
    let g = GRAVITY_MPS2;
    let froude = 9.0 / (g * 1.0);
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        let figures = [0.8, 1.2].map(|l| {
            let base = CharacterParams::for_leg_length(l);
            let params = CharacterParams {
                leg_model: leg.for_leg_length(l),
                ..base
            };
            let f = measure_straight_gait(params, (froude * g * l).sqrt(), WARMUP_S, WINDOW_S);
            println!("{name} leg {l} m: {}", f.row());
            if f.fell || f.flight_share < 0.1 {
                bad.push(format!("{name}: the {l} m leg: {}", f.row()));
            }
            (f.dimensionless_cadence(l, g), f.step_length_m / l)
        });
        compare_dimensionless(name, figures, &mut bad);
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The commanded speed of the ramp through the walk-run transition at time `t_s` (s): 1 m/s
/// for 3 s, up to 3 m/s over 6 s, 3 m/s for 3 s, down to 1 m/s over 6 s, then 1 m/s.
fn transition_ramp_mps(t_s: f64) -> f64 {
    let up = ((t_s - 3.0) / 6.0).clamp(0.0, 1.0);
    let down = ((t_s - 12.0) / 6.0).clamp(0.0, 1.0);
    1.0 + 2.0 * up - 2.0 * down
}

/// Speeding up from 1 to 3 m/s and slowing down again through the walk-run transition, for
/// both leg models: the character neither falls nor stumbles (no foot slips while running or
/// in the second after, no touchdown lands behind the one before, each step's mean speed is
/// the command's mean over it within [`STUMBLE_SPEED_ERROR_MPS`]), its
/// label is running above the transition's hysteresis band (Froude 0.5 on the way up, 0.42 on
/// the way down) and walking below it, and its feet agree with the label: flight phases only
/// while running (and in the last running step after the label turns to walking), at least a
/// tenth of the frames at 3 m/s, none once it has walked for half a second; while running no
/// foot passes more than 4 body weights in a frame.
#[test]
fn a_ramp_through_the_walk_run_transition_neither_falls_nor_stumbles() {
    let g = GRAVITY_MPS2;
    let l = CharacterParams::default().leg_rest_length_m;
    let run_above = (Gait::WALK_TO_RUN_FROUDE * g * l).sqrt();
    let walk_below = (Gait::RUN_TO_WALK_FROUDE * g * l).sqrt();
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(with_leg(leg), CharacterInit::default())
            .unwrap();
        let dt = w.dt_s();
        let mut last_touchdown_z = f64::NEG_INFINITY;
        // The last touchdown's time, CoM position along +Z and command integral.
        let mut last_touchdown: Option<(f64, f64, f64)> = None;
        let mut commanded_m = 0.0;
        let (mut backward, mut worst_speed_error, mut late_flight) = (0, 0.0f64, 0);
        let mut worst_at_s = 0.0;
        // Slips while running and in the second after a run (walking's own are the walking
        // tests' business).
        let (mut slips, mut running_slips, mut since_run_s) = (0, 0, f64::INFINITY);
        // The largest foot force in a frame of a running cycle, body weights.
        let weight_n_s = with_leg(leg).mass_kg * g * dt;
        let mut running_peak_bw = 0.0f64;
        let (mut flight_at_top, mut frames_at_top) = (0, 0);
        let mut walked_s = 0.0;
        let mut label_errors = Vec::new();
        let frames = (21.0 / dt).round() as u64;
        for _ in 0..frames {
            let t = w.time_s();
            let v_cmd = transition_ramp_mps(t);
            w.set_command(id, walk_along_z(v_cmd)).unwrap();
            w.step().unwrap();
            commanded_m += v_cmd * dt;
            let s = w.state(id).unwrap();
            if s.fall_time_s.is_some() {
                break;
            }
            let rising = t < 12.0;
            let expected = if v_cmd > run_above {
                Some(Gait::Running)
            } else if v_cmd < walk_below || (rising && v_cmd < run_above) {
                Some(Gait::Walking)
            } else {
                None
            };
            if expected.is_some_and(|e| e != s.gait) {
                label_errors.push(format!("{t:.2} s at {v_cmd:.2} m/s: {:?}", s.gait));
            }
            since_run_s = if s.controller.is_running() || s.gait == Gait::Running {
                0.0
            } else {
                since_run_s + dt
            };
            if s.slips > slips && since_run_s <= 1.0 {
                running_slips += s.slips - slips;
            }
            slips = s.slips;
            if s.controller.is_running() {
                for f in &s.feet {
                    running_peak_bw = running_peak_bw.max(f.impulse_n_s.length() / weight_n_s);
                }
            }
            let flight = s.feet.iter().all(|f| f.contact != FootContact::Stance);
            walked_s = if s.gait == Gait::Walking {
                walked_s + dt
            } else {
                0.0
            };
            if flight && walked_s > 0.5 {
                late_flight += 1;
            }
            if (9.5..12.0).contains(&t) {
                frames_at_top += 1;
                flight_at_top += flight as u32;
            }
            for e in w.events() {
                if e.kind == FootstepKind::Touchdown {
                    // Each step's mean speed against the command's mean over it, after the
                    // first second (the start from standing).
                    let now = (w.time_s(), s.body.pos.z, commanded_m);
                    if let Some((t0, z0, c0)) = last_touchdown.filter(|_| t > 1.0) {
                        let error = ((now.1 - z0) - (now.2 - c0)).abs() / (now.0 - t0);
                        if error > worst_speed_error {
                            worst_speed_error = error;
                            worst_at_s = now.0;
                        }
                    }
                    last_touchdown = Some(now);
                    if e.pos_world.z < last_touchdown_z {
                        backward += 1;
                    }
                    last_touchdown_z = e.pos_world.z;
                }
            }
        }
        let s = w.state(id).unwrap();
        let flight_share = flight_at_top as f64 / frames_at_top.max(1) as f64;
        println!(
            "{name}: fell {:?}, slips {} ({running_slips} running), backward steps {backward}, worst step speed error \
             {worst_speed_error:.2} m/s at {worst_at_s:.2} s, flight at 3 m/s {:.0}%, flight after walking 0.5 s \
             {late_flight}, label errors {}, peak leg force {:.2} BW ({running_peak_bw:.2} \
             running)",
            s.fall_time_s,
            s.slips,
            100.0 * flight_share,
            label_errors.len(),
            s.peak_leg_force_body_weights
        );
        if s.fall_time_s.is_some()
            || running_slips > 0
            || backward > 0
            || worst_speed_error > STUMBLE_SPEED_ERROR_MPS
            || flight_share < 0.1
            || late_flight > 0
            || running_peak_bw > 4.0
            || !label_errors.is_empty()
        {
            bad.push(format!(
                "{name}: fell {:?}, slips running {running_slips}, backward {backward}, speed error \
                 {worst_speed_error:.2}, flight at top {flight_share:.2}, late flight \
                 {late_flight}, running peak {running_peak_bw:.2} BW, labels {:?}",
                s.fall_time_s,
                label_errors.first()
            ));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// A brisk steady walk just below the walk-run transition (2.0 and 2.15 m/s, Froude 0.41 and
/// 0.47 for the 1 m leg: the gait stays walking on the way up until Froude 0.5) does not
/// fall for either leg model, has no flight and holds the command within 10% (at 2.15 m/s
/// the walking load cap holds the walk 5% short). Prints the figures.
#[test]
fn a_steady_walk_at_2_0_and_2_15_m_s_does_not_fall() {
    println!("{TABLE_HEADER}");
    let mut bad = Vec::new();
    for speed in [2.0, 2.15] {
        for (name, leg) in LEG_MODELS {
            let f = measure_straight_gait(with_leg(leg), speed, WARMUP_S, WINDOW_S);
            println!("{} {name}", f.row());
            if f.fell || f.flight_share > 0.0 || (f.mean_speed_mps - speed).abs() > 0.1 * speed {
                bad.push(format!(
                    "{name} at {speed} m/s: fell {}, {}",
                    f.fell,
                    f.row()
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The touchdowns of one foot that land within 50 ms of its last one, in `frames` steps of
/// the world with the command `command(t_s)` (m/s along +Z) for the character `id`: a foot
/// that lifts and lands again every frame (a stance leg overstretched while the other foot
/// swings, the body still rising) counts each landing.
fn repeated_touchdowns(
    w: &mut World,
    id: usize,
    frames: u64,
    command: impl Fn(f64) -> f64,
) -> Vec<String> {
    let mut last = [f64::NEG_INFINITY; 2];
    let mut repeated = Vec::new();
    for _ in 0..frames {
        let t = w.time_s();
        w.set_command(id, walk_along_z(command(t))).unwrap();
        w.step().unwrap();
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                let k = e.foot.index();
                if e.time_s - last[k] < 0.05 - 1e-9 {
                    repeated.push(format!("{:?} at {:.2} s", e.foot, e.time_s));
                }
                last[k] = e.time_s;
            }
        }
    }
    repeated
}

/// No foot lands twice within 50 ms, for both leg models: through the walk-run ramp, and
/// dropped from 0.3 m standing and walking on (a 1 m/s command and forward speed, also
/// thrown up at 1 m/s) and from 0.6 m standing (the spring leg's rebound overstretches the
/// stance leg with the other foot swinging and the body rising).
#[test]
fn no_foot_lands_twice_within_50_ms_in_the_ramp_or_a_drop() {
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(with_leg(leg), CharacterInit::default())
            .unwrap();
        let frames = (21.0 / w.dt_s()).round() as u64;
        let r = repeated_touchdowns(&mut w, id, frames, transition_ramp_mps);
        println!("{name} ramp: {} repeated touchdowns", r.len());
        if !r.is_empty() {
            bad.push(format!("{name} ramp: {r:?}"));
        }
        for (drop_m, speed, rise) in [
            (0.3, 0.0, 0.0),
            (0.3, 1.0, 0.0),
            (0.3, 1.0, 1.0),
            (0.6, 0.0, 0.0),
        ] {
            let mut w = World::new(WorldParams::default()).unwrap();
            let init = CharacterInit {
                drop_height_m: drop_m,
                velocity_mps: DVec3::new(0.0, rise, speed),
                ..Default::default()
            };
            let id = w.add_character(with_leg(leg), init).unwrap();
            let r = repeated_touchdowns(&mut w, id, 400, |_| speed);
            let fell = w.state(id).unwrap().fall_time_s;
            println!(
                "{name} drop {drop_m} m at {speed} m/s rising {rise} m/s: {} repeated \
                 touchdowns, fell {fell:?}",
                r.len()
            );
            if !r.is_empty() {
                bad.push(format!(
                    "{name} drop {drop_m} m, {speed} m/s, rise {rise}: {r:?}"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Pushes far past what the sweep floors ask (100-400 N s in 8 directions, standing and
/// walking at 1 m/s, both leg models): whether the character recovers or falls, no foot jumps (more than 0.25 m in one
/// 10 ms frame; a swing foot moves at most 0.19 m, `MAX_SWING_FOOT_SPEED`) and no foot lands
/// twice within 50 ms. (A stance foot lifted by its overstretched leg once restarted its swing
/// half-way, 1.4 m in one frame, and `footwork sweep` counted the result as a recovery; a
/// foothold re-planned late in a quick step moved the foot 0.34 m in one frame.)
#[test]
fn hard_pushes_move_the_feet_continuously() {
    let mut bad = Vec::new();
    for (name, leg) in LEG_MODELS {
        for (walking, impulse) in [false, true]
            .into_iter()
            .flat_map(|w| [100.0, 200.0, 300.0, 400.0].map(|i| (w, i)))
        {
            for d in 0..8 {
                let rad = f64::to_radians(45.0 * d as f64);
                let mut w = World::new(WorldParams::default()).unwrap();
                let id = w
                    .add_character(with_leg(leg), CharacterInit::default())
                    .unwrap();
                if walking {
                    w.set_command(id, walk_along_z(1.0)).unwrap();
                }
                w.add_push(
                    id,
                    Push {
                        force_n: DVec3::new(rad.sin(), 0.0, rad.cos()) * (impulse / 0.1),
                        start_s: if walking { 3.3 } else { 1.0 },
                        duration_s: 0.1,
                        point_body_m: DVec3::ZERO,
                    },
                )
                .unwrap();
                let mut last_pos = w.state(id).unwrap().feet.map(|f| f.pos_world);
                let mut last_touchdown = [f64::NEG_INFINITY; 2];
                let (mut worst_jump, mut repeats) = (0.0f64, 0);
                for _ in 0..700 {
                    w.step().unwrap();
                    let s = w.state(id).unwrap();
                    if s.fall_time_s.is_some() {
                        break;
                    }
                    for (last, foot) in last_pos.iter_mut().zip(&s.feet) {
                        worst_jump = worst_jump.max(foot.pos_world.distance(*last));
                        *last = foot.pos_world;
                    }
                    for e in w.events() {
                        if e.kind == FootstepKind::Touchdown {
                            let k = e.foot.index();
                            if e.time_s - last_touchdown[k] < 0.05 - 1e-9 {
                                repeats += 1;
                            }
                            last_touchdown[k] = e.time_s;
                        }
                    }
                }
                if worst_jump > 0.25 || repeats > 0 {
                    bad.push(format!(
                        "{name} {} {impulse} N s at {} deg: a foot moved {worst_jump:.2} m in a \
                         frame, {repeats} repeated touchdowns",
                        if walking { "walking" } else { "standing" },
                        45 * d
                    ));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}
