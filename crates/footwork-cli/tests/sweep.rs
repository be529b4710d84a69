//! `footwork sweep` on a small grid: the table and `sweep.json` state the leg force cap used,
//! and a limit at the top of the grid is marked as a lower bound, not reported as measured.

mod common;

use common::{footwork, Scratch};

fn sweep_json(dir: &Scratch, extra: &[&str]) -> (serde_json::Value, String) {
    let mut args = vec![
        "sweep",
        "--out",
        "sw",
        "--directions",
        "2",
        "--impulse-step-n-s",
        "10",
        "--settle-after-push-s",
        "2",
    ];
    args.extend_from_slice(extra);
    let out = footwork(&dir.0, &args);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let text = std::fs::read_to_string(dir.path("sw/sweep.json")).unwrap();
    (serde_json::from_str(&text).unwrap(), stdout)
}

#[test]
fn a_grid_the_character_always_recovers_on_is_marked_as_a_lower_bound() {
    let dir = Scratch::new("sweep_small");
    let (json, table) = sweep_json(&dir, &["--max-impulse-n-s", "20"]);
    assert_eq!(json["max_leg_force_body_weights"], 10.0);
    assert_eq!(json["max_impulse_n_s"], 20.0);
    let limits = json["limits"].as_array().unwrap();
    assert_eq!(limits.len(), 4);
    for l in limits {
        // 20 N s is absorbed in every direction from standing and walking.
        assert_eq!(l["max_recovered_impulse_n_s"], 20.0, "{l}");
        assert_eq!(l["at_top_of_grid"], true, "{l}");
    }
    assert!(table.contains(">=20.0"), "{table}");
    assert!(table.contains("leg force cap 10 body weights"), "{table}");
}

#[test]
fn the_leg_force_cap_option_reaches_the_character_and_the_report() {
    let dir = Scratch::new("sweep_cap");
    let (json, table) = sweep_json(
        &dir,
        &[
            "--max-impulse-n-s",
            "10",
            "--max-leg-force-body-weights",
            "6",
        ],
    );
    assert_eq!(json["max_leg_force_body_weights"], 6.0);
    assert!(table.contains("leg force cap 6 body weights"), "{table}");
}

#[test]
fn an_invalid_leg_force_cap_exits_2_naming_the_field() {
    let dir = Scratch::new("sweep_bad_cap");
    let out = footwork(
        &dir.0,
        &["sweep", "--out", "sw", "--max-leg-force-body-weights=-1"],
    );
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("max_leg_force_body_weights"), "{stderr}");
    assert!(!dir.path("sw").exists());
}

#[test]
fn walking_is_pushed_over_a_stride_and_its_limit_is_the_weakest_push_time() {
    let dir = Scratch::new("sweep_phases");
    let (json, table) = sweep_json(
        &dir,
        &["--max-impulse-n-s", "150", "--walk-push-times", "3"],
    );
    let limits = json["limits"].as_array().unwrap();
    let walking: Vec<_> = limits.iter().filter(|l| l["mode"] == "walking").collect();
    assert_eq!(walking.len(), 2);
    for l in walking {
        let times = l["push_times"].as_array().unwrap();
        let starts: Vec<f64> = times
            .iter()
            .map(|t| t["push_start_s"].as_f64().unwrap())
            .collect();
        // Three times over one stride (two steady steps at 1 m/s) from 3 s on.
        let stride_s = 2.0
            * footwork_core::planner::steady_step_duration_s(1.0, 1.0, footwork_core::GRAVITY_MPS2);
        assert_eq!(starts.len(), 3, "{l}");
        for (k, s) in starts.iter().enumerate() {
            let want = 3.0 + stride_s * k as f64 / 3.0;
            assert!((s - want).abs() < 1e-9, "{starts:?}");
        }
        let per: Vec<f64> = times
            .iter()
            .map(|t| t["max_recovered_impulse_n_s"].as_f64().unwrap())
            .collect();
        let min = per.iter().copied().fold(f64::INFINITY, f64::min);
        let max = per.iter().copied().fold(0.0, f64::max);
        assert_eq!(l["max_recovered_impulse_n_s"].as_f64().unwrap(), min, "{l}");
        assert_eq!(l["best_push_time_limit_n_s"].as_f64().unwrap(), max, "{l}");
    }
    // Standing is pushed once.
    for l in limits.iter().filter(|l| l["mode"] == "standing") {
        assert_eq!(l["push_times"].as_array().unwrap().len(), 1, "{l}");
    }
    assert!(table.contains("the weakest of 3 push times"), "{table}");
    let csv = std::fs::read_to_string(dir.path("sw/sweep.csv")).unwrap();
    assert!(csv.starts_with("mode,direction_deg,push_start_s,"), "{csv}");
}

#[test]
fn zero_walking_push_times_exit_2_naming_the_option() {
    let dir = Scratch::new("sweep_bad_times");
    let out = footwork(&dir.0, &["sweep", "--out", "sw", "--walk-push-times", "0"]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--walk-push-times = 0"), "{stderr}");
    assert!(!dir.path("sw").exists());
}

#[test]
fn a_bad_case_option_exits_2_naming_the_option() {
    for (option, named) in [
        ("--push-duration-s=0", "--push-duration-s = 0"),
        (
            "--walk-speed-mps=50",
            "--walk-speed-mps gives command.velocity_mps.z = 50",
        ),
        ("--settle-after-push-s=5000", "--settle-after-push-s"),
    ] {
        let dir = Scratch::new("sweep_bad_option");
        let out = footwork(&dir.0, &["sweep", "--out", "sw", option]);
        assert_eq!(out.status.code(), Some(2), "{option}: {out:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(named), "{option}: {stderr}");
        assert!(!dir.path("sw").exists(), "{option}");
    }
}
