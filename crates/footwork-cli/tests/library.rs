//! The library entry points the Python package calls give the command's own files and
//! summary: `build_summary` of a run equals the `summary.json` that `write_run_outputs` wrote.

mod common;

use common::Scratch;
use footwork_cli::{build_summary, summary_json, write_run_outputs, RunOptions};
use serde_json::Value;

/// The summary without its wall-clock fields, which differ between two runs.
fn without_wall_time(mut v: Value) -> Value {
    let map = v.as_object_mut().expect("summary.json is an object");
    map.remove("wall_time_s");
    map.remove("realtime_factor");
    v
}

#[test]
fn build_summary_equals_the_summary_json_write_run_outputs_writes() {
    let dir = Scratch::new("library");
    let scenario = footwork_cli::load_scenario("push_stand").unwrap();
    let options = RunOptions::default();
    let outcome = write_run_outputs(&scenario, &dir.path("out"), &options).unwrap();
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("out/summary.json")).unwrap())
            .unwrap();
    let rebuilt = build_summary(&scenario, &outcome.report, 0.0, &options);
    let rebuilt: Value = serde_json::from_str(&summary_json(&rebuilt)).unwrap();
    assert_eq!(without_wall_time(written), without_wall_time(rebuilt));
    // Every listed file exists.
    for f in &outcome.summary.files {
        assert!(
            dir.path("out").join(f).is_file(),
            "{f} listed but not written"
        );
    }
}
