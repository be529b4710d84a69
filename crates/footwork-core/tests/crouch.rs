//! Issue 24's crouch figures: straight walking on flat ground with both leg models, after
//! 4 s, the stance leg's length at touchdown and its shortest through the stance (shares of
//! the rest length) and the CoM's vertical excursion (highest less lowest over the window).
//! The issue asks, at 1.0-1.6 m/s, for at least 0.985 at touchdown, at least 0.96 through
//! the stance and an excursion of 3-7 cm; up to 2.0 m/s above 0.94 and under 8 cm. The gait
//! does not meet them yet (the soft landing is the knees' yield): the test prints the
//! figures (`cargo test --release -p footwork-core --test crouch -- --nocapture`) and
//! asserts that no walk falls and the one bound that holds now, the excursion of 3-7 cm at
//! 1.0 m/s.

mod support;

use footwork_core::*;
use support::scenes::walk_along_z;
use support::transitions::LEG_MODELS;

/// One straight walk's crouch figures: (stance leg at touchdown, shortest stance leg, both
/// as shares of the rest length; CoM vertical excursion, m; whether it fell).
fn crouch(leg_model: LegModel, speed_mps: f64) -> (f64, f64, f64, bool) {
    let params = CharacterParams {
        leg_model,
        ..Default::default()
    };
    let l = params.leg_rest_length_m;
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.set_command(id, walk_along_z(speed_mps)).unwrap();
    w.step_n(400).unwrap();
    let (mut touchdown, mut shortest) = (f64::INFINITY, f64::INFINITY);
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..600 {
        w.step().unwrap();
        let f = w.frame(id).unwrap();
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                touchdown = touchdown.min(f.feet[e.foot.index()].leg_length_m / l);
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
    (touchdown, shortest, high - low, fell)
}

#[test]
fn crouch_figures_of_straight_walking() {
    let mut log = String::from(
        "| speed (m/s) | leg | stance leg at touchdown | shortest stance leg | CoM excursion (m) |\n",
    );
    let mut bad = Vec::new();
    for speed in [1.0, 1.3, 1.6, 2.0] {
        for (name, leg) in LEG_MODELS {
            let (td, short, exc, fell) = crouch(leg, speed);
            log += &format!("| {speed} | {name} | {td:.3} | {short:.3} | {exc:.3} |\n");
            if fell {
                bad.push(format!("{name} at {speed} m/s fell"));
            }
            if speed == 1.0 && !(0.03..=0.07).contains(&exc) {
                bad.push(format!("{name} at {speed} m/s: CoM excursion {exc:.3} m"));
            }
        }
    }
    println!("{log}");
    assert!(bad.is_empty(), "{bad:#?}");
}
