//! Divergence is a typed error with its step number, never a silent reset (issue 7): a push
//! or pull far past anything physical makes `World::step` return `SimError::Diverged` at the
//! step the body passed the 200 m/s bound, with the state left as it was; violent cases inside
//! the bounds (huge pushes, spins, falls off the bridge) stay finite and report the fall with
//! its time.

use footwork_core::*;
use glam::{DVec2, DVec3};

fn standing_world(n: usize) -> World {
    let mut w = World::new(WorldParams::default()).unwrap();
    for i in 0..n {
        w.add_character(
            CharacterParams::default(),
            CharacterInit {
                position_xz: DVec2::new(2.0 * i as f64, 0.0),
                ..Default::default()
            },
        )
        .unwrap();
    }
    w
}

/// Steps until the first error or `max_steps`; returns the error and the state just before
/// the failing step.
fn step_until_error(w: &mut World, id: usize, max_steps: u64) -> (SimError, CharacterState) {
    for _ in 0..max_steps {
        let before = w.state(id).unwrap().clone();
        if let Err(e) = w.step() {
            return (e, before);
        }
    }
    panic!("no error in {max_steps} steps");
}

#[test]
fn a_million_newton_push_is_reported_as_diverged_at_the_step_the_speed_passed_200_mps() {
    let mut w = standing_world(1);
    // 1e6 N for 0.05 s from t = 0.5 s: each 0.01 s step of the push adds 1e6 x 0.01 / 70
    // = 142.9 m/s, so the speed passes 200 m/s in the push's second step, step 51.
    w.add_push(
        0,
        Push {
            force_n: DVec3::new(0.0, 0.0, 1.0e6),
            start_s: 0.5,
            duration_s: 0.05,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    let (err, before) = step_until_error(&mut w, 0, 200);
    let SimError::Diverged { step, what } = &err else {
        panic!("expected Diverged, got {err:?}");
    };
    assert_eq!(*step, 51, "{err}");
    assert!(what.contains("character 0"), "{what}");
    assert!(err.to_string().contains("step 51"), "{err}");
    // The step before was sane: the error is at the step it happened, not later.
    assert!(before.body.vel.length() <= 200.0, "{:?}", before.body.vel);
    assert!(before.body.vel.length() > 100.0, "{:?}", before.body.vel);
    // No silent reset: the clock advanced past the failing step and the state is the one
    // that diverged.
    assert_eq!(w.step_index(), 52);
    let s = w.state(0).unwrap();
    assert!(s.body.vel.length() > 200.0, "{:?}", s.body.vel);
    assert!(s.body.pos.z > before.body.pos.z);
    // Stepping on keeps reporting the divergence, with the new step number.
    match w.step() {
        Err(SimError::Diverged { step, .. }) => assert_eq!(step, 52),
        other => panic!("a diverged world stepped on as {other:?}"),
    }
}

#[test]
fn a_sustained_pull_blowing_the_energy_up_is_reported_with_its_step_and_character() {
    // Two characters; only the second is pulled with 1e5 N (1429 m/s^2): it passes 200 m/s
    // after about 0.14 s, and the error names it, not the first.
    let mut w = standing_world(2);
    w.add_pull(
        1,
        Pull {
            force_n: DVec3::new(1.0e5, 0.0, 0.0),
            start_s: 0.2,
            end_s: f64::INFINITY,
        },
    )
    .unwrap();
    let mut energy = Vec::new();
    let err = loop {
        match w.step() {
            Ok(()) => energy.push(w.state(1).unwrap().body.kinetic_energy()),
            Err(e) => break e,
        }
        assert!(w.step_index() < 1000, "no divergence in 10 s");
    };
    let SimError::Diverged { step, what } = &err else {
        panic!("expected Diverged, got {err:?}");
    };
    // 0.2 s at rest, then 200 m/s / 1429 m/s^2 = 0.14 s: step 34 give or take a step.
    assert!((33..=35).contains(step), "{err}");
    assert!(what.contains("character 1"), "{what}");
    assert_eq!(*step as usize, energy.len());
    // The energy grew step after step up to the error: a blow-up, caught, not clipped.
    let last = &energy[energy.len() - 10..];
    assert!(last.windows(2).all(|p| p[1] > p[0]), "{last:?}");
    // The unpulled character was untouched.
    assert!(w.state(0).unwrap().body.vel.length() < 1e-6);
}

/// Every number a host reads stays finite.
fn assert_finite(w: &World, label: &str) {
    for (i, c) in w.characters().iter().enumerate() {
        let s = &c.state;
        assert!(
            s.body.is_finite(),
            "{label}: character {i} body {:?}",
            s.body
        );
        for f in &s.feet {
            assert!(
                f.pos_world.is_finite()
                    && f.impulse_n_s.is_finite()
                    && f.leg_length_m.is_finite()
                    && f.swing_target.is_finite(),
                "{label}: character {i} foot {f:?}"
            );
        }
        assert!(
            s.heading_rad.is_finite() && s.desired_velocity_mps.is_finite(),
            "{label}: character {i} {s:?}"
        );
    }
    for (k, p) in w.planks().iter().enumerate() {
        assert!(p.body.is_finite(), "{label}: plank {k}");
    }
}

/// A violent case: runs 10 s, checks every step is `Ok` and finite and that the fall, if
/// any, is reported once, at a time that does not move afterwards.
fn violent(label: &str, mut w: World, push: Push) -> CharacterState {
    w.add_push(0, push).unwrap();
    let mut fall: Option<f64> = None;
    for k in 0..1000 {
        if let Err(e) = w.step() {
            panic!("{label}: step {k}: {e}");
        }
        assert_finite(&w, label);
        let s = w.state(0).unwrap();
        match (fall, s.fall_time_s) {
            (None, Some(t)) => fall = Some(t),
            (Some(a), b) => assert_eq!(Some(a), b, "{label}: the fall time changed"),
            (None, None) => {}
        }
        assert_eq!(
            w.frame(0).unwrap().fall_time_s,
            s.fall_time_s,
            "{label}: the frame reports the state's fall"
        );
    }
    w.state(0).unwrap().clone()
}

fn push(force_n: DVec3, point_body_m: DVec3) -> Push {
    Push {
        force_n,
        start_s: 1.0,
        duration_s: 0.1,
        point_body_m,
    }
}

#[test]
fn huge_pushes_within_the_bounds_fall_with_a_reported_time_and_stay_finite() {
    // 10 kN x 0.1 s = 1000 N s, 14 m/s: far past recovery, well inside the 200 m/s bound.
    for deg in (0..360).step_by(45) {
        let a = f64::from(deg).to_radians();
        let f = DVec3::new(a.sin(), 0.0, a.cos()) * 1.0e4;
        let label = format!("10 kN at {deg} deg");
        let s = violent(&label, standing_world(1), push(f, DVec3::ZERO));
        let t = s.fall_time_s.unwrap_or_else(|| panic!("{label}: no fall"));
        // Flung at 14 m/s the body flies and its legs land and fail under it; the fall is
        // reported within 2 s of the push.
        assert!((1.0..=3.1).contains(&t), "{label}: fell at {t} s");
        // After the fall the body settles on the ground: not through it, not flying.
        assert!(s.body.pos.y > -0.05, "{label}: CoM at {}", s.body.pos);
        assert!(
            s.body.vel.length() < 1.0,
            "{label}: still moving {}",
            s.body.vel
        );
    }
    // Upward, downward, and off the CoM (a spin), and the largest push the bound allows
    // without diverging (about 190 m/s after the push).
    for (label, p) in [
        ("up 20 kN", push(DVec3::new(0.0, 2.0e4, 0.0), DVec3::ZERO)),
        (
            "down 50 kN",
            push(DVec3::new(0.0, -5.0e4, 0.0), DVec3::ZERO),
        ),
        (
            "5 kN at the head",
            push(DVec3::new(5.0e3, 0.0, 0.0), DVec3::new(0.0, 0.4, 0.0)),
        ),
        (
            "133 kN x 0.1 s",
            push(DVec3::new(0.0, 0.0, 1.33e5), DVec3::ZERO),
        ),
    ] {
        let s = violent(label, standing_world(1), p);
        let t = s.fall_time_s.unwrap_or_else(|| panic!("{label}: no fall"));
        assert!(t >= 1.0, "{label}: fell at {t} s, before the push");
    }
}

#[test]
fn a_fall_off_the_bridge_is_reported_and_the_planks_stay_finite() {
    let bridge = BridgeParams::default();
    let w = World::new(WorldParams {
        terrain: bridge.ravine_terrain(2.0, 7.0, 10.0),
        bridge: Some(bridge),
        ..Default::default()
    })
    .unwrap();
    let mut w = w;
    let id = w
        .add_character(
            CharacterParams::default(),
            CharacterInit {
                position_xz: DVec2::new(0.0, 3.0),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(id, 0);
    // 3 kN x 0.1 s sideways on the 1.2 m wide bridge: off the edge, down to y = -2.
    let s = violent(
        "off the bridge",
        w,
        push(DVec3::new(3.0e3, 0.0, 0.0), DVec3::ZERO),
    );
    let t = s.fall_time_s.expect("fell off the bridge");
    assert!((1.0..=2.5).contains(&t), "fell at {t} s");
    assert!(
        s.body.pos.y < -1.0,
        "CoM at {}: not below the deck",
        s.body.pos
    );
}
