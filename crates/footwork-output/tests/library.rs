//! The library entry points the Python package and the `footwork` command call: `build_summary`
//! of a run equals the `summary.json` that `write_run_outputs` wrote, and every file it lists
//! is written.

use std::path::PathBuf;

use footwork_output::{build_summary, summary_json, write_run_outputs, RunOptions};
use serde_json::Value;

/// The summary without its wall-clock fields, which differ between two runs.
fn without_wall_time(mut v: Value) -> Value {
    let map = v.as_object_mut().expect("summary.json is an object");
    map.remove("wall_time_s");
    map.remove("realtime_factor");
    v
}

/// A fresh, empty directory for one test (removed when dropped).
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "footwork-output-test-{test}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn build_summary_equals_the_summary_json_write_run_outputs_writes() {
    let dir = Scratch::new("library");
    let scenario = footwork_scenes::builtin("push_stand").unwrap();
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
