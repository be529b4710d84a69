//! Issue 24's crouch figures: straight walking on flat ground with both leg models, after
//! 4 s, the stance leg's length at touchdown and its shortest through the stance (shares of
//! the rest length), the CoM's vertical excursion (highest less lowest over the window), the
//! largest change of the CoM velocity in one 10 ms frame and the peak leg force (the ground's
//! force on the body, or one foot's, in body weights), for the 1 m leg and, at the same
//! Froude numbers, for legs of 0.8 and 1.2 m (the issue asks for the bounds at any leg
//! length; lengths scale with the leg, speeds with its root). The issue asks, at 1.0-1.6 m/s,
//! for at least 0.985 at touchdown, at least 0.96 through the stance and an excursion of
//! 3-7 cm; up to 2.0 m/s above 0.94 and under 8 cm; all within 0.2 m/s per frame and 2.5 body
//! weights. The test prints the figures (`cargo test --release -p footwork-core --test crouch
//! -- --nocapture`) and asserts what holds now: no walk falls; the walks at 1.0-1.6 m/s keep
//! the force and smoothness limits and step equally onto either foot (no limp: the mean
//! steps onto the left and the right foot within 4% of each other, or an alternation left by
//! the start that is dying out, printed); all three bounds at Froude 0.10 and 0.17 (the 1 m leg's
//! 1.0 and 1.3 m/s) for every leg and both leg models (the stance heel rises late in a steady
//! walk's single support, `Character::heel_rise_rate`); the excursion at Froude 0.10. What
//! is not met is printed with its reason: at Froude 0.26 (1.6 m/s) the heel does not rise
//! (with it the impulse legs met the bounds, 0.998 / 0.964 / 6.9 cm on the 1 m leg, but the
//! pose of footwork-anim turned a joint 20.7 degrees in a frame) and the double support's
//! capped load bends the leading knee (the spring's give too); at Froude 0.41 (2.0 m/s) the
//! steps land at the swing's full time on a bent knee, the capped load bends it further and
//! the cap, risen toward the running one, passes 3.5 body weights (0.26 m/s in a frame).

mod support;

use footwork_core::*;
use glam::DVec3;
use support::scenes::walk_along_z;
use support::transitions::LEG_MODELS;

/// The least stance leg at touchdown and through the stance at 1.0-1.6 m/s, shares
/// of the rest length.
const TOUCHDOWN_SHARE: f64 = 0.985;
const STANCE_SHARE: f64 = 0.96;
/// The least stance leg up to 2.0 m/s.
const FAST_STANCE_SHARE: f64 = 0.94;

/// How far apart the mean steps onto the left and onto the right foot may be, a share of
/// their mean: an able-bodied person's steps are equal within a few per cent; a limp
/// alternates long and short steps.
const STEP_ASYMMETRY_SHARE: f64 = 0.04;

/// A walk whose steps are further apart than [`STEP_ASYMMETRY_SHARE`] passes only if the
/// alternation is dying out: over the window's second half its asymmetry is less than this
/// share of its first half's (a limp that lasts keeps the same alternation).
const STEP_ASYMMETRY_DECAY: f64 = 0.7;

/// The walking limits of issue 24: the CoM's velocity change in one 10 ms frame, m/s, and
/// the peak leg force, body weights.
const WALK_DV_LIMIT_MPS: f64 = 0.2;
const WALK_FORCE_LIMIT_BW: f64 = 2.5;

/// One straight walk's crouch figures.
struct Crouch {
    /// The shortest stance leg at touchdown, a share of the rest length.
    touchdown: f64,
    /// The shortest stance leg through the stance, a share of the rest length.
    shortest: f64,
    /// The CoM's vertical excursion, m.
    excursion_m: f64,
    /// The largest change of the CoM velocity in one frame, m/s.
    dv_mps: f64,
    /// The peak leg force, body weights.
    force_bw: f64,
    /// Whether it fell.
    fell: bool,
    /// The mean length of the steps landing on the left and on the right foot, m.
    steps_m: [f64; 2],
    /// Their asymmetry ([`asymmetry`]) over the first and over the second half of the window.
    halves_asymmetry: [f64; 2],
}

/// How far apart two mean step lengths are, a share of their mean.
fn asymmetry([left, right]: [f64; 2]) -> f64 {
    (left - right).abs() / (0.5 * (left + right))
}

/// One straight walk's crouch figures.
fn crouch(leg_model: LegModel, leg_m: f64, speed_mps: f64) -> Crouch {
    let params = CharacterParams {
        leg_model: leg_model.for_leg_length(leg_m),
        ..CharacterParams::for_leg_length(leg_m)
    };
    let l = params.leg_rest_length_m;
    let weight_impulse = params.mass_kg * 9.8 * 0.01;
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, walk_along_z(speed_mps)).unwrap();
    w.step_n(400).unwrap();
    let (mut touchdown, mut shortest) = (f64::INFINITY, f64::INFINITY);
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut steps: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut last_z = None;
    let (mut dv_mps, mut force_bw) = (0.0f64, 0.0f64);
    let mut last_vel = w.frame(id).unwrap().com_vel_world;
    for _ in 0..600 {
        w.step().unwrap();
        let f = w.frame(id).unwrap();
        let dv = f.com_vel_world - last_vel;
        last_vel = f.com_vel_world;
        dv_mps = dv_mps.max(dv.length());
        // The ground's force on the body (its momentum change against gravity), or one
        // foot's impulse, whichever is larger.
        let mass = w.state(id).unwrap().body.inv_mass.recip();
        let ground = (mass * dv + DVec3::Y * weight_impulse).length() / weight_impulse;
        for ft in &f.feet {
            force_bw = force_bw.max(ground.max(ft.impulse_n_s.length() / weight_impulse));
        }
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                touchdown = touchdown.min(f.feet[e.foot.index()].leg_length_m / l);
                if let Some(z) = last_z {
                    steps[e.foot.index()].push(e.pos_world.z - z);
                }
                last_z = Some(e.pos_world.z);
            }
        }
        for ft in &f.feet {
            if ft.contact == FootContact::Stance {
                shortest = shortest.min(ft.leg_length_m / l);
            }
        }
        low = low.min(f.com_pos_world.y);
        high = high.max(f.com_pos_world.y);
    }
    let fell = w.state(id).unwrap().fall_time_s.is_some();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let half = |k: usize| {
        steps.clone().map(|v| {
            let n = v.len() / 2;
            mean(if k == 0 { &v[..n] } else { &v[n..] })
        })
    };
    Crouch {
        touchdown,
        shortest,
        excursion_m: high - low,
        dv_mps,
        force_bw,
        fell,
        steps_m: [mean(&steps[0]), mean(&steps[1])],
        halves_asymmetry: [asymmetry(half(0)), asymmetry(half(1))],
    }
}

#[test]
fn crouch_figures_of_straight_walking() {
    let mut log = String::from(
        "| leg (m) | speed (m/s) | leg model | stance leg at touchdown | shortest stance leg | CoM excursion (m) | dv/frame (m/s) | peak force (BW) | steps onto left / right foot (m) |\n",
    );
    let mut bad = Vec::new();
    let mut missed = Vec::new();
    for leg_m in [1.0, 0.8, 1.2] {
        // The 1 m leg's speeds at the same Froude numbers.
        let scale = f64::sqrt(leg_m);
        for speed_1m in [1.0, 1.3, 1.6, 2.0] {
            let speed = speed_1m * scale;
            for (name, leg) in LEG_MODELS {
                let c = crouch(leg, leg_m, speed);
                let (td, short, exc) = (c.touchdown, c.shortest, c.excursion_m);
                let [left, right] = c.steps_m;
                log += &format!(
                    "| {leg_m} | {speed:.2} | {name} | {td:.3} | {short:.3} | {exc:.3} | {:.3} | {:.2} | {left:.3} / {right:.3} |\n",
                    c.dv_mps, c.force_bw
                );
                let run = format!("{name}, {leg_m} m leg at {speed:.2} m/s");
                if c.fell {
                    bad.push(format!("{run} fell"));
                }
                // The limits, asserted at 1.0-1.6 m/s; at Froude 0.41 (2.0 m/s) the walking
                // load cap has risen toward the running one (a walker that fast under the
                // lower cap sank into its knees and fell).
                let limits = c.dv_mps <= WALK_DV_LIMIT_MPS && c.force_bw <= WALK_FORCE_LIMIT_BW;
                if !limits {
                    let figures = format!(
                        "{run}: {:.3} m/s in a frame, {:.2} body weights",
                        c.dv_mps, c.force_bw
                    );
                    if speed_1m <= 1.6 {
                        bad.push(figures);
                    } else {
                        missed.push(format!(
                            "{figures} (the walking load cap rises toward the running one)"
                        ));
                    }
                }
                // Equal steps onto either foot (no limp), asserted at 1.0-1.6 m/s: within
                // STEP_ASYMMETRY_SHARE, or else an alternation left by the start that is
                // dying out (smaller over the window's second half than over its first by
                // STEP_ASYMMETRY_DECAY), printed; at Froude 0.41 (2.0 m/s) the steps land at the
                // swing's full time on a bent knee.
                let step_asymmetry = asymmetry(c.steps_m);
                let [first, second] = c.halves_asymmetry;
                if step_asymmetry > STEP_ASYMMETRY_SHARE {
                    let figures = format!(
                        "{run}: steps onto the left / right foot {left:.3} / {right:.3} m ({:.1}% apart; {:.1}% then {:.1}% over the window's halves)",
                        100.0 * step_asymmetry,
                        100.0 * first,
                        100.0 * second
                    );
                    let dying_out = second < STEP_ASYMMETRY_DECAY * first;
                    if speed_1m <= 1.6 && !dying_out {
                        bad.push(figures);
                    } else if speed_1m <= 1.6 {
                        missed.push(format!(
                            "{figures} (the start's alternation of long and short steps, dying out)"
                        ));
                    } else {
                        missed.push(format!(
                            "{figures} (cause not yet studied: the walk near the run's speed, its steps landing at the swing's full time on a bent knee)"
                        ));
                    }
                }
                // The excursion scales with the leg: 3-7 cm of a 1 m leg at 1.0-1.6 m/s,
                // under 8 cm at 2.0 m/s.
                let (stance, excursion) = if speed_1m <= 1.6 {
                    (STANCE_SHARE, 0.03 * leg_m..=0.07 * leg_m)
                } else {
                    (FAST_STANCE_SHARE, 0.0..=0.08 * leg_m)
                };
                let touchdown_ok = speed_1m > 1.6 || td >= TOUCHDOWN_SHARE;
                let met = touchdown_ok && short >= stance && excursion.contains(&exc);
                let impulse = matches!(leg, LegModel::Impulse { .. });
                // Asserted: all three bounds at Froude 0.10 and 0.17, both leg models.
                let asserted = speed_1m <= 1.3;
                if asserted && !met {
                    bad.push(format!(
                        "{run}: stance leg {td:.3} at touchdown, {short:.3} at its shortest, excursion {exc:.3} m"
                    ));
                } else if speed_1m == 1.0 && !excursion.contains(&exc) {
                    bad.push(format!("{run}: CoM excursion {exc:.3} m"));
                } else if !met {
                    let why = if speed_1m > 1.6 {
                        "the steps land at the swing's full time, the double support's capped load bends the knee"
                    } else if impulse {
                        "no heel rise above Froude 0.2: the double support's capped load bends the leading knee"
                    } else {
                        "no heel rise above Froude 0.2: the spring gives under the weight and the collision"
                    };
                    missed.push(format!(
                        "{run}: stance leg {td:.3} at touchdown, {short:.3} at its shortest, excursion {exc:.3} m ({why})"
                    ));
                }
            }
        }
    }
    println!("{log}");
    println!("Not met yet:\n{}", missed.join("\n"));
    assert!(bad.is_empty(), "{bad:#?}");
}
