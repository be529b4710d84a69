//! Regression: `footwork ... | head` closed standard output before the command was done, and
//! the report's `println!` panicked on the broken pipe (exit 101), stopping a run before it
//! wrote its files. Standard output here is a pipe whose reading end is closed before the
//! command starts, so every write to it fails.

mod common;

use std::process::{Command, Stdio};

use common::Scratch;

/// Runs the built `footwork` in `dir` with `args`, its standard output a closed pipe.
fn footwork_into_closed_pipe(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_footwork"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .expect("footwork runs")
}

#[test]
fn list_into_a_closed_pipe_exits_cleanly() {
    let dir = Scratch::new("closed-stdout-list");
    let out = footwork_into_closed_pipe(&dir.0, &["list"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_run_into_a_closed_pipe_still_writes_its_files() {
    let dir = Scratch::new("closed-stdout-run");
    let out = footwork_into_closed_pipe(&dir.0, &["run", "stand", "--out", "out"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for file in ["summary.json", "trajectory.csv", "report.html"] {
        assert!(dir.path("out").join(file).is_file(), "{file} missing");
    }
}
