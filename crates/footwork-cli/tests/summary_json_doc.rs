//! `docs/summary-json.md` documents exactly the fields `summary.json` has, and a run writes
//! every output file it lists.

mod common;

use std::collections::BTreeSet;

use common::{footwork, Scratch};
use serde_json::Value;

/// Dotted paths of every field in `v` (`characters[].pushes[].start_s`).
fn field_paths(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.insert(path.clone());
                field_paths(child, &path, out);
            }
        }
        Value::Array(items) => {
            for item in items {
                field_paths(item, &format!("{prefix}[]"), out);
            }
        }
        _ => {}
    }
}

/// Field paths listed in the document: the backticked first cell of each table row.
fn documented_paths(doc: &str) -> BTreeSet<String> {
    doc.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_string)
        .collect()
}

#[test]
fn summary_json_doc_lists_every_field_written_and_no_other() {
    let dir = Scratch::new("summary_doc");
    // push_stand has two characters, pushes and expectations: every nested table is present.
    // push_stand holds its expectations (the pushed character recovers): exit 0.
    let out = footwork(&dir.0, &["run", "push_stand", "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("out/summary.json")).unwrap())
            .unwrap();
    let mut written = BTreeSet::new();
    field_paths(&summary, "", &mut written);
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/summary-json.md"
    ))
    .unwrap();
    let documented = documented_paths(&doc);
    let undocumented: Vec<_> = written.difference(&documented).collect();
    let stale: Vec<_> = documented.difference(&written).collect();
    assert!(
        undocumented.is_empty(),
        "fields written but not in docs/summary-json.md: {undocumented:?}"
    );
    assert!(
        stale.is_empty(),
        "fields in docs/summary-json.md that summary.json lacks: {stale:?}"
    );
}

#[test]
fn run_writes_every_file_its_summary_lists() {
    let dir = Scratch::new("files");
    // push_stand holds its expectations (the pushed character recovers): exit 0.
    let out = footwork(&dir.0, &["run", "push_stand", "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("out/summary.json")).unwrap())
            .unwrap();
    let files: Vec<&str> = summary["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for required in [
        "summary.json",
        "report.html",
        "trajectory.csv",
        "animation.glb",
        "plots/speed.svg",
        "plots/speed.png",
        "plots/footprints.png",
        "plots/com_height.svg",
        "plots/leg_length.svg",
        "plots/knee_bend.svg",
    ] {
        assert!(
            files.contains(&required),
            "{required} not listed: {files:?}"
        );
    }
    for f in &files {
        let p = dir.path("out").join(f);
        assert!(
            p.metadata().map(|m| m.len() > 0).unwrap_or(false),
            "{f} missing or empty"
        );
    }
    assert_eq!(
        &std::fs::read(dir.path("out/plots/speed.png")).unwrap()[1..4],
        b"PNG"
    );
    // The summary's top-level metrics are the first character's.
    assert_eq!(summary["fell"], summary["characters"][0]["fell"]);
    assert_eq!(summary["steps"], summary["characters"][0]["steps"]);
    assert!(summary["fall_time_s"].is_null() || summary["fall_time_s"].is_number());
    assert_eq!(summary["recovery_times_s"].as_array().unwrap().len(), 1);
    // Nothing but the output directory is left (no staging directory).
    assert_eq!(dir.entries(), vec!["out".to_string()]);
}

#[test]
fn failed_expectation_is_exit_1_with_outputs_written() {
    let dir = Scratch::new("exit_1");
    let text = footwork_scenes::builtin_text("stand")
        .unwrap()
        .replace("must_not_fall = true", "must_fall = true");
    dir.write("fall.toml", &text);
    let out = footwork(&dir.0, &["run", "fall.toml", "--out", "out"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("must_fall: expected falls, measured did not fall"),
        "{stderr}"
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["passed"], Value::Bool(false));
}

#[test]
fn list_names_every_builtin() {
    let dir = Scratch::new("list");
    let out = footwork(&dir.0, &["list"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    for name in footwork_scenes::builtin_names() {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} not listed"
        );
    }
}
