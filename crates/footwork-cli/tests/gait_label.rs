//! The gait label in `footwork run`'s outputs: `trajectory.csv`'s `gait` column (after
//! `phase`) names the gait of each frame's command, and `summary.json`'s and `report.html`'s
//! per-character gait shares count the same frames.

mod common;

use common::{footwork, Scratch};
use serde_json::Value;

/// Stands 0.3 s, walks at 1 m/s until 0.8 s, then is commanded 3 m/s (running for a 1 m leg
/// at once: the command asks for a run, and the governed speed rises in it).
const STAND_WALK_RUN: &str = r#"schema_version = 1
name = "stand_walk_run"
duration_s = 2.0
dt_s = 0.01
output_stride = 1

[[characters]]
name = "mover"
[[characters.commands]]
stand = {}
[[characters.commands]]
at_s = 0.3
velocity = { velocity_mps = [0.0, 0.0, 1.0] }
[[characters.commands]]
at_s = 0.8
velocity = { velocity_mps = [0.0, 0.0, 3.0] }
"#;

#[test]
fn the_csv_summary_and_report_name_the_gait_of_the_command() {
    let dir = Scratch::new("gait_label");
    let scenario = dir.write("stand_walk_run.toml", STAND_WALK_RUN);
    let out = footwork(
        &dir.0,
        &[
            "run",
            scenario.to_str().unwrap(),
            "--out",
            "out",
            "--animate",
            "0",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");

    let csv = std::fs::read_to_string(dir.path("out/trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let gait = header
        .iter()
        .position(|c| *c == "gait")
        .expect("a gait column");
    assert_eq!(header[gait - 1], "phase");
    let time = header.iter().position(|c| *c == "time_s").unwrap();
    let rows: Vec<(f64, String)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[time].parse().unwrap(), f[gait].to_string())
        })
        .collect();
    assert_eq!(
        rows.len(),
        201,
        "frame 0 and a frame after each of 200 steps"
    );
    // The command of 0.8 s asks for a run (Froude 0.92 for the 1 m leg, above the walk-run
    // transition's 0.5): the gait runs from the step that starts at 0.8 s, its governed
    // speed rising in the run (`Gait::for_command`), so the first running frame is 0.81 s.
    let run_from_s = 0.81;
    let first_run = rows
        .iter()
        .find(|(_, g)| g == "running")
        .map(|(t, _)| *t)
        .expect("a running frame");
    assert!(
        (first_run - run_from_s).abs() <= 0.02 + 1e-9,
        "runs from {first_run} s, expected {run_from_s:.3} s"
    );
    for (t, g) in &rows {
        // A command due at time T is applied before the step that starts at T, so the frame
        // at T still has the gait of the command before.
        let expected = if *t <= 0.3 + 1e-9 {
            "standing"
        } else if *t < first_run - 1e-9 {
            "walking"
        } else {
            "running"
        };
        assert_eq!(g, expected, "at {t} s");
    }

    // The summary's shares count the frames after each step (all but frame 0).
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("out/summary.json")).unwrap())
            .unwrap();
    let share = &summary["characters"][0]["gait_share"];
    for name in ["standing", "walking", "running"] {
        let frames = rows[1..].iter().filter(|(_, g)| g == name).count();
        let expected = frames as f64 / 200.0;
        let written = share[name].as_f64().unwrap();
        assert!(
            (written - expected).abs() < 1e-12,
            "{name}: {written} vs {expected}"
        );
    }

    let report = std::fs::read_to_string(dir.path("out/report.html")).unwrap();
    assert!(
        report.contains("<th>gait (% of steps)</th>"),
        "the column head"
    );
    let per_cent =
        |name: &str| 100.0 * rows[1..].iter().filter(|(_, g)| g == name).count() as f64 / 200.0;
    let cell = format!(
        "<td>standing {:.0}%, walking {:.0}%, running {:.0}%</td>",
        per_cent("standing"),
        per_cent("walking"),
        per_cent("running")
    );
    assert!(report.contains(&cell), "the mover's gait shares {cell}");
}
