//! No command deletes or overwrites what it did not write: `--out DIR` is used only when DIR
//! does not exist, is empty, or holds an earlier footwork output (its `.footwork-output`
//! marker lists every file in it). Anything else exits 2 before any simulation, naming what is
//! in the way and how to choose another folder, and leaves every file as it was.

mod common;

use std::path::Path;
use std::process::Output;

use common::{footwork, Scratch, VALID};

/// The arguments of each writing command with `--out out`, on a small problem.
fn command(which: &str) -> Vec<&'static str> {
    match which {
        "run" => vec!["run", "probe.toml", "--out", "out"],
        "demo" => vec!["demo", "--out", "out"],
        "sweep" => vec![
            "sweep",
            "--out",
            "out",
            "--directions",
            "1",
            "--impulse-step-n-s",
            "100",
            "--max-impulse-n-s",
            "100",
            "--walk-push-times",
            "1",
            "--settle-after-push-s",
            "1",
        ],
        _ => unreachable!(),
    }
}

/// The name of a file each command writes at the top of its folder.
fn an_output_name(which: &str) -> &'static str {
    match which {
        "run" => "summary.json",
        "demo" => "index.html",
        "sweep" => "sweep.json",
        _ => unreachable!(),
    }
}

fn scratch(test: &str) -> Scratch {
    let dir = Scratch::new(test);
    dir.write("probe.toml", VALID);
    dir
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// Asserts a refusal: exit 2, a message naming `blocker` and saying how to choose another
/// folder, and nothing beside the folder (no staging directory left behind).
fn assert_refused(dir: &Scratch, out: &Output, blocker: &str, entries_before: &[String]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(err.contains(blocker), "the message names {blocker}: {err}");
    assert!(
        err.contains("--out") && err.contains("nothing was written"),
        "the message says how to choose another folder: {err}"
    );
    assert_eq!(dir.entries(), entries_before, "nothing was added beside it");
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn every_command_refuses_a_folder_of_other_files_and_leaves_them() {
    for which in ["run", "demo", "sweep"] {
        let dir = scratch(&format!("foreign_{which}"));
        std::fs::create_dir(dir.path("out")).unwrap();
        dir.write("out/notes.txt", "my notes");
        std::fs::create_dir(dir.path("out/photos")).unwrap();
        dir.write("out/photos/a.jpg", "jpeg");
        let before = dir.entries();
        let out = footwork(&dir.0, &command(which));
        assert_refused(&dir, &out, "notes.txt", &before);
        assert_eq!(read(&dir.path("out/notes.txt")), "my notes", "{which}");
        assert_eq!(read(&dir.path("out/photos/a.jpg")), "jpeg", "{which}");
    }
}

#[test]
fn every_command_refuses_a_folder_with_a_file_named_like_one_of_its_outputs() {
    for which in ["run", "demo", "sweep"] {
        let dir = scratch(&format!("same_name_{which}"));
        std::fs::create_dir(dir.path("out")).unwrap();
        let name = an_output_name(which);
        dir.write(&format!("out/{name}"), "the user's own file");
        let before = dir.entries();
        let out = footwork(&dir.0, &command(which));
        assert_refused(&dir, &out, name, &before);
        assert_eq!(
            read(&dir.path(&format!("out/{name}"))),
            "the user's own file",
            "{which}"
        );
    }
}

#[test]
fn every_command_refuses_a_file_where_its_folder_should_be() {
    for which in ["run", "demo", "sweep"] {
        let dir = scratch(&format!("file_{which}"));
        dir.write("out", "a file, not a folder");
        let before = dir.entries();
        let out = footwork(&dir.0, &command(which));
        assert_refused(&dir, &out, "is a file", &before);
        assert_eq!(read(&dir.path("out")), "a file, not a folder");
    }
}

#[test]
fn run_writes_into_an_empty_folder_and_replaces_its_own_earlier_output() {
    let dir = scratch("rerun");
    std::fs::create_dir(dir.path("out")).unwrap();
    // An empty folder is used.
    let first = footwork(&dir.0, &command("run"));
    assert_eq!(first.status.code(), Some(0), "{first:?}");
    let marker = read(&dir.path("out/.footwork-output"));
    assert!(marker.lines().any(|l| l == "summary.json"), "{marker}");
    assert!(marker.lines().any(|l| l == "report.html"), "{marker}");
    // Its own output is replaced, and a file of the earlier output that the new run does not
    // write (here a second character's trajectory) goes with it.
    let two = VALID.replace(
        "[[characters.commands]]",
        "[[characters]]\nname = \"second\"\n\n[[characters.commands]]",
    );
    dir.write("two.toml", &two);
    let second = footwork(&dir.0, &["run", "two.toml", "--out", "out"]);
    assert_eq!(second.status.code(), Some(0), "{second:?}");
    let third = footwork(&dir.0, &command("run"));
    assert_eq!(third.status.code(), Some(0), "{third:?}");
    let listed: Vec<String> = read(&dir.path("out/.footwork-output"))
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect();
    let mut on_disk = Vec::new();
    let mut pending = vec![(dir.path("out"), String::new())];
    while let Some((path, prefix)) = pending.pop() {
        for e in std::fs::read_dir(path).unwrap() {
            let e = e.unwrap();
            let name = format!("{prefix}{}", e.file_name().to_string_lossy());
            if e.file_type().unwrap().is_dir() {
                pending.push((e.path(), format!("{name}/")));
            } else if name != ".footwork-output" {
                on_disk.push(name);
            }
        }
    }
    on_disk.sort();
    assert_eq!(on_disk, listed, "the folder holds exactly the new output");
    // Nothing is left beside it (staging or old folders).
    assert_eq!(dir.entries(), ["out", "probe.toml", "two.toml"]);
}

#[test]
fn run_refuses_its_own_output_once_someone_added_a_file_to_it() {
    let dir = scratch("added");
    let first = footwork(&dir.0, &command("run"));
    assert_eq!(first.status.code(), Some(0), "{first:?}");
    dir.write("out/plots/my-annotations.svg", "<svg/>");
    let before = dir.entries();
    let out = footwork(&dir.0, &command("run"));
    assert_refused(&dir, &out, "plots/my-annotations.svg", &before);
    assert_eq!(read(&dir.path("out/plots/my-annotations.svg")), "<svg/>");
    assert!(dir.path("out/summary.json").is_file());
}

#[test]
fn sweep_replaces_its_own_earlier_output() {
    let dir = scratch("sweep_rerun");
    for _ in 0..2 {
        let out = footwork(&dir.0, &command("sweep"));
        assert_eq!(out.status.code(), Some(0), "{out:?}");
    }
    assert!(dir.path("out/sweep.json").is_file());
    assert!(read(&dir.path("out/.footwork-output"))
        .lines()
        .any(|l| l == "sweep.json"));
    assert_eq!(dir.entries(), ["out", "probe.toml"]);
}

#[test]
fn a_run_inside_a_demo_folder_and_a_demo_over_it_are_both_footwork_outputs() {
    let dir = scratch("nested");
    let demo = footwork(&dir.0, &command("demo"));
    assert_eq!(demo.status.code(), Some(0), "{demo:?}");
    // `run` into a scenario folder of the demo (covered by the demo's marker).
    let run = footwork(&dir.0, &["run", "probe.toml", "--out", "out/stand"]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    assert!(dir.path("out/stand/.footwork-output").is_file());
    // `demo` over it (the run folder has its own marker).
    let again = footwork(&dir.0, &command("demo"));
    assert_eq!(again.status.code(), Some(0), "{again:?}");
    assert!(read(&dir.path("out/stand/summary.json")).contains("\"scenario\": \"stand\""));
    assert_eq!(dir.entries(), ["out", "probe.toml"]);
}

#[test]
fn a_marker_naming_files_outside_its_folder_removes_none_of_them() {
    let dir = scratch("marker_outside");
    let first = footwork(&dir.0, &command("run"));
    assert_eq!(first.status.code(), Some(0), "{first:?}");
    // A marker that lists a file beside the folder and one by absolute path (both the user's).
    dir.write("victim.txt", "beside the output");
    let absolute = dir.write("absolute-victim.txt", "named by absolute path");
    let mut marker = read(&dir.path("out/.footwork-output"));
    marker.push_str(&format!("../victim.txt\n{}\n", absolute.display()));
    dir.write("out/.footwork-output", &marker);
    let again = footwork(&dir.0, &command("run"));
    assert_eq!(again.status.code(), Some(0), "{again:?}");
    assert_eq!(read(&dir.path("victim.txt")), "beside the output");
    assert_eq!(read(&absolute), "named by absolute path");
    assert_eq!(
        dir.entries(),
        ["absolute-victim.txt", "out", "probe.toml", "victim.txt"]
    );
}

#[cfg(unix)]
#[test]
fn every_command_refuses_a_symbolic_link_where_its_folder_should_be() {
    for which in ["run", "demo", "sweep"] {
        let dir = scratch(&format!("link_{which}"));
        std::fs::create_dir(dir.path("real")).unwrap();
        std::os::unix::fs::symlink("real", dir.path("out")).unwrap();
        let before = dir.entries();
        let out = footwork(&dir.0, &command(which));
        assert_refused(&dir, &out, "symbolic link", &before);
        assert_eq!(
            std::fs::read_link(dir.path("out")).unwrap(),
            Path::new("real")
        );
        assert_eq!(std::fs::read_dir(dir.path("real")).unwrap().count(), 0);
    }
}
