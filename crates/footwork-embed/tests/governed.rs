//! The command governor's result reaches the host: a walk asked for more than a flight of
//! stairs allows reports `stairs` and the limit the core holds it to; a flat walk at a speed
//! the body can do reports no limit. Every figure is the core's own state or the scenario's
//! geometry, compared through the host API.

use footwork_embed::glam::DVec2;
use footwork_embed::{CommandLimit, Simulation};

/// The built-in stairs' flight: from z = 2 m, five treads of 0.3 m up (scenarios/stairs.toml).
const FLIGHT_START_Z_M: f64 = 2.0;
/// The stairs' tread depth, m.
const TREAD_M: f64 = 0.3;
/// Treads up the flight.
const TREADS_UP: f64 = 5.0;

/// Steps `sim` one frame at a time until `until` holds for character 0 or `max_steps` pass;
/// checks at every frame that the host's view equals the core's state.
fn step_until(sim: &mut Simulation, max_steps: u64, until: impl Fn(&Simulation) -> bool) -> bool {
    for _ in 0..max_steps {
        sim.step(1).unwrap();
        let frame = sim.frame(0).unwrap();
        let core = sim.world().characters()[0].state.governed;
        assert_eq!(frame.governed, core, "frame and core differ");
        assert_eq!(sim.governed(0).unwrap(), core, "governed() and core differ");
        if until(sim) {
            return true;
        }
    }
    false
}

#[test]
fn a_fast_walk_up_stairs_reports_the_stairs_limit() {
    let mut sim = Simulation::from_builtin("stairs").unwrap();
    sim.walk_velocity(0, DVec2::new(0.0, 2.0)).unwrap();
    // On the flight's first treads (the body's CoM past the first riser).
    let on_flight = |s: &Simulation| {
        let z = s.frame(0).unwrap().com_pos_world.z;
        z > FLIGHT_START_Z_M + TREAD_M && z < FLIGHT_START_Z_M + TREADS_UP * TREAD_M
    };
    assert!(
        step_until(&mut sim, 1500, on_flight),
        "never reached the flight"
    );
    let governed = sim.governed(0).unwrap();
    let frame = sim.frame(0).unwrap();
    assert_eq!(frame.fall_time_s, None);
    assert_eq!(governed.limited_by, Some(CommandLimit::Stairs));
    assert_eq!(governed.limited_by.unwrap().name(), "stairs");
    // The gait cannot climb faster than one tread per swing, the rule's ceiling; the
    // governor asks for a fraction of it (a tenth or more below it would be a different rule).
    let swing_s = sim.character_params(0).unwrap().swing_duration_s;
    let tread_per_swing_mps = TREAD_M / swing_s;
    assert!(
        governed.speed_limit_mps < 1.0
            && governed.speed_limit_mps <= tread_per_swing_mps
            && governed.speed_limit_mps > 0.8 * tread_per_swing_mps,
        "limit {} m/s, one tread per swing {tread_per_swing_mps} m/s",
        governed.speed_limit_mps
    );
    assert!(governed.speed_mps <= governed.speed_limit_mps + 1e-9);
    assert!(governed.speed_mps < 2.0);
}

#[test]
fn a_flat_walk_within_the_bodys_speed_reports_no_limit() {
    let mut sim = Simulation::from_builtin("stand").unwrap();
    let commanded_mps = 1.0;
    sim.walk_velocity(0, DVec2::new(0.0, commanded_mps))
        .unwrap();
    // Past the start's acceleration (a start reaches the command within three steps).
    let reached = |s: &Simulation| s.governed(0).unwrap().limited_by.is_none();
    assert!(
        step_until(&mut sim, 300, reached),
        "never reached the command"
    );
    // And it stays at the command for the rest of a 4 s walk.
    assert!(!step_until(&mut sim, 400, |s| s
        .governed(0)
        .unwrap()
        .limited_by
        .is_some()));
    let governed = sim.governed(0).unwrap();
    assert!(
        (governed.speed_mps - commanded_mps).abs() < 1e-9,
        "{governed:?}"
    );
    assert!(governed.speed_limit_mps >= commanded_mps, "{governed:?}");
    assert_eq!(sim.frame(0).unwrap().governed, governed);
}

#[test]
fn an_unknown_character_is_an_error() {
    let sim = Simulation::from_builtin("stand").unwrap();
    assert!(sim.governed(7).is_err());
}
