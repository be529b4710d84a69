//! Issue 24's push soak: random single-frame pushes of 5-20 N s (what a person shrugs off)
//! every 1.5-3 s, in random horizontal directions, on the courses of the built-ins walk_path,
//! stairs, slope, terrain_path and the bridge, default character (impulse legs). Each seed
//! draws its own pushes (`RandomPushes`). The test asserts no error and no fall on any
//! course, and prints every fall with its seed and course: `cargo test --release -p
//! footwork-core --test small_push_soak -- --nocapture`; `FOOTWORK_PUSH_SOAK_SEEDS=N` runs N
//! seeds per course instead of the default, `FOOTWORK_PUSH_SOAK_FIRST_SEED=S` from seed S
//! (docs/reliability.md, "Small-push soak", gives the 1,000-seed figures).

mod support;

use footwork_core::*;
use rayon::prelude::*;
use support::scenes::{bridge_world, cross_bridge};
use support::transitions::{hills, path, slope, stairs};

/// Seeds per course in `make test`.
const DEFAULT_SEEDS: u64 = 100;

/// The five courses: name, world (with the character, id 0, commanded), duration (s).
fn course(k: usize) -> (&'static str, World, f64) {
    let walker = |terrain: Terrain, command: Command| {
        let mut w = World::new(WorldParams {
            terrain,
            ..Default::default()
        })
        .unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(id, command).unwrap();
        w
    };
    match k {
        0 => (
            "walk_path",
            walker(
                Terrain::flat(),
                path(&[(0.0, 4.0), (3.0, 7.0), (6.0, 7.0)], 1.0),
            ),
            20.0,
        ),
        1 => (
            "stairs",
            walker(stairs(0.15), path(&[(0.0, 8.0)], 0.8)),
            16.0,
        ),
        2 => (
            "slope",
            walker(slope(10.0), path(&[(0.0, 15.0)], 0.8)),
            22.0,
        ),
        3 => (
            "terrain_path",
            walker(
                hills(),
                path(&[(1.0, 4.0), (4.0, 6.0), (5.0, 10.0), (2.0, 13.0)], 0.9),
            ),
            24.0,
        ),
        _ => {
            let (mut w, far) = bridge_world();
            let id = w
                .add_character(CharacterParams::default(), CharacterInit::default())
                .unwrap();
            w.set_command(id, cross_bridge(far)).unwrap();
            ("bridge", w, 24.0)
        }
    }
}

/// Runs course `k` with the pushes of `seed`: `Ok(Some(t))` if it fell at `t` s.
fn run(k: usize, seed: u64) -> Result<Option<f64>, String> {
    let (name, mut w, duration_s) = course(k);
    let dt = w.dt_s();
    // 5-20 N s in one frame.
    w.set_random_pushes(
        0,
        RandomPushes {
            seed,
            start_s: 1.0,
            end_s: duration_s,
            min_interval_s: 1.5,
            max_interval_s: 3.0,
            min_force_n: 5.0 / dt,
            max_force_n: 20.0 / dt,
        },
    )
    .map_err(|e| format!("{name} seed {seed}: {e}"))?;
    let steps = (duration_s / dt).round() as u64;
    for _ in 0..steps {
        w.step().map_err(|e| format!("{name} seed {seed}: {e}"))?;
        if let Some(t) = w.state(0).unwrap().fall_time_s {
            return Ok(Some(t));
        }
    }
    Ok(None)
}

#[test]
fn random_small_pushes_on_the_built_in_courses() {
    let n: u64 = std::env::var("FOOTWORK_PUSH_SOAK_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) {
            4
        } else {
            DEFAULT_SEEDS
        });
    let first: u64 = std::env::var("FOOTWORK_PUSH_SOAK_FIRST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let cases: Vec<(usize, u64)> = (0..5)
        .flat_map(|k| (first..first + n).map(move |s| (k, s)))
        .collect();
    let results: Vec<_> = cases.par_iter().map(|&(k, s)| run(k, s)).collect();
    let mut errors = Vec::new();
    let mut falls = [0u64; 5];
    let mut lines = Vec::new();
    for (&(k, seed), r) in cases.iter().zip(results) {
        match r {
            Err(e) => errors.push(e),
            Ok(Some(t)) => {
                falls[k] += 1;
                lines.push(format!("- {} seed {seed}: fell at {t:.2} s", course(k).0));
            }
            Ok(None) => {}
        }
    }
    let names: Vec<&str> = (0..5).map(|k| course(k).0).collect();
    let summary: Vec<String> = names
        .iter()
        .zip(falls)
        .map(|(name, f)| format!("{name} {f}/{n}"))
        .collect();
    println!(
        "pushes of 5-20 N s every 1.5-3 s, falls: {}\n{}",
        summary.join(", "),
        lines.join("\n")
    );
    assert!(errors.is_empty(), "{errors:#?}");
    // No fall on any course (none in seeds 0-999 and 2000-2999, docs/reliability.md).
    for (name, f) in names.iter().zip(falls) {
        assert_eq!(f, 0, "{name}: {f} falls of {n}");
    }
}
