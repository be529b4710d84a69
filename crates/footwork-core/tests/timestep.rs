//! Time-step sweep (issue 7): the accepted range of `WorldParams::dt_s`, 1/1000 to 1/30 s,
//! stands, walks and takes a push without a non-finite number at any step; the steps at which
//! the gait also keeps its feet are recorded in a table (printed and written to
//! `$CARGO_TARGET_TMPDIR/timestep-table.md`, copied into `docs/reliability.md`). Steps outside
//! the range are refused by `World::new` with a `ParamError` naming `world.dt_s`.

use std::fmt::Write as _;

use footwork_core::*;
use glam::DVec3;

/// The swept steps: (label, dt in s).
const STEPS: [(&str, f64); 8] = [
    ("1/1000", 1.0 / 1000.0),
    ("1/500", 1.0 / 500.0),
    ("1/200", 1.0 / 200.0),
    ("1/100", 1.0 / 100.0),
    ("1/60", 1.0 / 60.0),
    ("1/50", 1.0 / 50.0),
    ("1/40", 1.0 / 40.0),
    ("1/30", 1.0 / 30.0),
];

/// What one run at one step size did.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// Time of the fall, s, if any.
    fall_time_s: Option<f64>,
    /// Touchdowns.
    steps: u32,
    /// Horizontal distance of the CoM from where it started, m.
    travel_m: f64,
    /// Mean forward speed over the last half of the run, m/s.
    mean_speed_mps: f64,
    /// Length (m) and duration (s) of the last step: forward distance and time between the
    /// last two touchdowns.
    last_step: (f64, f64),
}

impl Run {
    fn cell(&self) -> String {
        match self.fall_time_s {
            Some(t) => format!("**fell** at {t:.2} s"),
            None => "ok".to_string(),
        }
    }
}

/// A state number that is not finite, if any (character and feet).
fn first_non_finite(w: &World) -> Option<String> {
    let s = w.state(0)?;
    if !s.body.is_finite() {
        return Some(format!("body {:?}", s.body));
    }
    for f in &s.feet {
        if !(f.pos_world.is_finite()
            && f.leg_length_m.is_finite()
            && f.impulse_n_s.is_finite()
            && f.swing_target.is_finite())
        {
            return Some(format!("foot {f:?}"));
        }
    }
    let rest = [
        s.heading_rad,
        s.speed_error_integral_m,
        s.speed_limit_mps,
        s.peak_leg_force_body_weights,
    ];
    if rest.iter().any(|v| !v.is_finite())
        || !s.desired_velocity_mps.is_finite()
        || !s.sustained_force_n.is_finite()
    {
        return Some(format!("{s:?}"));
    }
    None
}

/// Runs `seconds` at step `dt` with `command` and an optional push; panics with the step
/// number on a `SimError` or a non-finite number.
fn run(dt: f64, seconds: f64, command: Command, push: Option<Push>) -> Run {
    let mut w = World::new(WorldParams {
        dt_s: dt,
        ..Default::default()
    })
    .expect("dt in the accepted range");
    let id = w
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    w.set_command(id, command).unwrap();
    if let Some(p) = push {
        w.add_push(id, p).unwrap();
    }
    let start = w.state(id).unwrap().body.pos;
    let n = (seconds / dt).round() as u64;
    let mut z_half = start.z;
    let mut touchdowns: Vec<(f64, f64)> = Vec::new();
    for k in 0..n {
        if let Err(e) = w.step() {
            panic!("dt {dt}: step {k} failed: {e}");
        }
        if let Some(what) = first_non_finite(&w) {
            panic!("dt {dt}: non-finite at step {k}: {what}");
        }
        touchdowns.extend(
            w.events()
                .iter()
                .filter(|e| e.kind == FootstepKind::Touchdown)
                .map(|e| (e.pos_world.z, e.time_s)),
        );
        if k + 1 == n / 2 {
            z_half = w.state(id).unwrap().body.pos.z;
        }
    }
    let s = w.state(id).unwrap();
    let d = s.body.pos - start;
    Run {
        fall_time_s: s.fall_time_s,
        steps: s.steps,
        travel_m: DVec3::new(d.x, 0.0, d.z).length(),
        mean_speed_mps: (s.body.pos.z - z_half) / (seconds - (n / 2) as f64 * dt),
        last_step: match touchdowns[..] {
            [.., a, b] => (b.0 - a.0, b.1 - a.1),
            _ => (0.0, 0.0),
        },
    }
}

fn walk_command() -> Command {
    Command::Velocity {
        velocity_mps: DVec3::new(0.0, 0.0, 1.0),
    }
}

fn push_300n() -> Push {
    Push {
        force_n: DVec3::new(0.0, 0.0, 300.0),
        start_s: 1.0,
        duration_s: 0.1,
        point_body_m: DVec3::ZERO,
    }
}

#[test]
fn every_accepted_time_step_stays_finite_and_the_stable_range_is_tabled() {
    let mut table = String::new();
    let _ = writeln!(
        table,
        "| dt (s) | stand 5 s | walk 1 m/s, 10 s | mean speed, last 5 s | last step | \
         push 300 N x 0.1 s | steps after the push | stable |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|---|");
    let mut stable = Vec::new();
    for (label, dt) in STEPS {
        let stand = run(dt, 5.0, Command::Stand, None);
        let walk = run(dt, 10.0, walk_command(), None);
        let push = run(dt, 5.0, Command::Stand, Some(push_300n()));
        let ok = stand.fall_time_s.is_none()
            && walk.fall_time_s.is_none()
            && push.fall_time_s.is_none()
            && (walk.mean_speed_mps - 1.0).abs() < 0.1;
        stable.push((label, ok));
        let _ = writeln!(
            table,
            "| {label} | {} (drift {:.1} mm) | {} ({} steps) | {:.3} m/s | {:.2} m in {:.2} s | \
             {} | {} | {} |",
            stand.cell(),
            stand.travel_m * 1e3,
            walk.cell(),
            walk.steps,
            walk.mean_speed_mps,
            walk.last_step.0,
            walk.last_step.1,
            push.cell(),
            push.steps,
            if ok { "yes" } else { "**no**" }
        );
    }
    println!("{table}");
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("timestep-table.md");
    std::fs::write(&path, &table).expect("write the table");
    println!("written to {}", path.display());

    // Measured: the whole accepted range walks, stands and recovers (docs/reliability.md).
    for (label, ok) in &stable {
        assert!(ok, "dt = {label} s is not stable:\n{table}");
    }
}

#[test]
fn steps_outside_one_thousandth_to_one_thirtieth_are_refused_naming_world_dt() {
    for dt in [
        1.0 / 2000.0,
        1.0 / 20.0,
        0.0,
        -0.01,
        f64::NAN,
        f64::INFINITY,
    ] {
        let err = World::new(WorldParams {
            dt_s: dt,
            ..Default::default()
        })
        .expect_err("dt outside the range must be refused");
        assert_eq!(err.field, "world.dt_s", "dt {dt}: {err}");
        assert!(
            err.value.to_bits() == dt.to_bits(),
            "dt {dt}: the error keeps the value, got {}",
            err.value
        );
    }
    for dt in [MIN_DT_S, MAX_DT_S, DEFAULT_DT_S] {
        assert!(
            World::new(WorldParams {
                dt_s: dt,
                ..Default::default()
            })
            .is_ok(),
            "dt {dt} is in the range"
        );
    }
}
