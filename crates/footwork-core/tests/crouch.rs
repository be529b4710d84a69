//! Issue 24's crouch figures: straight walking on flat ground with both leg models, after
//! 4 s, the stance leg's length at touchdown and its shortest through the stance (shares of
//! the rest length) and the CoM's vertical excursion (highest less lowest over the window),
//! for the 1 m leg and, at the same Froude numbers, for legs of 0.8 and 1.2 m (the issue
//! asks for the bounds at any leg length; lengths scale with the leg, speeds with its root).
//! The issue asks, at 1.0-1.6 m/s, for at least 0.985 at touchdown, at least 0.96 through
//! the stance and an excursion of 3-7 cm; up to 2.0 m/s above 0.94 and under 8 cm. The test
//! prints the figures (`cargo test --release -p footwork-core --test crouch -- --nocapture`)
//! and asserts what holds now: no walk falls; the excursion of 3-7 cm of a 1 m leg at
//! 1.0 m/s (Froude 0.10) for every leg and both leg models; and with impulse legs all three
//! bounds at Froude 0.10 for every leg and at 1.3 m/s for the 1 m leg (the steps land on a
//! straight leg, `Character::lands_on_a_straight_leg`). Faster walks and the spring legs
//! (whose spring gives 2.8 cm under the body's weight) still crouch.

mod support;

use footwork_core::*;
use support::scenes::walk_along_z;
use support::transitions::LEG_MODELS;

/// The least stance leg at touchdown and through the stance at 1.0-1.6 m/s, shares
/// of the rest length.
const TOUCHDOWN_SHARE: f64 = 0.985;
const STANCE_SHARE: f64 = 0.96;

/// One straight walk's crouch figures: (stance leg at touchdown, shortest stance leg, both
/// as shares of the rest length; CoM vertical excursion, m; whether it fell; the mean length
/// of the steps landing on the left and on the right foot, m).
fn crouch(leg_model: LegModel, leg_m: f64, speed_mps: f64) -> (f64, f64, f64, bool, [f64; 2]) {
    let params = CharacterParams {
        leg_model: leg_model.for_leg_length(leg_m),
        ..CharacterParams::for_leg_length(leg_m)
    };
    let l = params.leg_rest_length_m;
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, walk_along_z(speed_mps)).unwrap();
    w.step_n(400).unwrap();
    let (mut touchdown, mut shortest) = (f64::INFINITY, f64::INFINITY);
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut steps: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut last_z = None;
    for _ in 0..600 {
        w.step().unwrap();
        let f = w.frame(id).unwrap();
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
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    (
        touchdown,
        shortest,
        high - low,
        fell,
        [mean(&steps[0]), mean(&steps[1])],
    )
}

#[test]
fn crouch_figures_of_straight_walking() {
    let mut log = String::from(
        "| leg (m) | speed (m/s) | leg model | stance leg at touchdown | shortest stance leg | CoM excursion (m) | steps onto left / right foot (m) |\n",
    );
    let mut bad = Vec::new();
    for leg_m in [1.0, 0.8, 1.2] {
        // The 1 m leg's speeds at the same Froude numbers.
        let scale = f64::sqrt(leg_m);
        for speed_1m in [1.0, 1.3, 1.6, 2.0] {
            let speed = speed_1m * scale;
            for (name, leg) in LEG_MODELS {
                let (td, short, exc, fell, [left, right]) = crouch(leg, leg_m, speed);
                log += &format!(
                    "| {leg_m} | {speed:.2} | {name} | {td:.3} | {short:.3} | {exc:.3} | {left:.3} / {right:.3} |\n"
                );
                let run = format!("{name}, {leg_m} m leg at {speed:.2} m/s");
                if fell {
                    bad.push(format!("{run} fell"));
                }
                // The excursion scales with the leg: 3-7 cm of a 1 m leg.
                if speed_1m == 1.0 && !(0.03 * leg_m..=0.07 * leg_m).contains(&exc) {
                    bad.push(format!("{run}: CoM excursion {exc:.3} m"));
                }
                // The impulse legs land straight and stay nearly straight at Froude 0.10 for
                // every leg, and at 1.3 m/s (0.17) for the 1 m leg.
                let impulse = matches!(leg, LegModel::Impulse { .. });
                let met = impulse && (speed_1m == 1.0 || (speed_1m == 1.3 && leg_m == 1.0));
                if met && (td < TOUCHDOWN_SHARE || short < STANCE_SHARE) {
                    bad.push(format!(
                        "{run}: stance leg {td:.3} at touchdown, {short:.3} at its shortest"
                    ));
                }
            }
        }
    }
    println!("{log}");
    assert!(bad.is_empty(), "{bad:#?}");
}
