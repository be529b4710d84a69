//! The export files of `footwork run`: one `trajectory.csv` with a `character` column, one
//! `animation.glb` animating the first `--animate N` characters at `--fps`, BVH files only
//! with `--bvh` (in `--bvh-units`), all stated in `summary.json`, the same bytes on every run,
//! and a crowd's output set as small as a single character's.

mod common;

use common::{footwork, Scratch, VALID};
use serde_json::Value;

fn summary(dir: &Scratch, out: &str) -> Value {
    serde_json::from_str(
        &std::fs::read_to_string(dir.path(&format!("{out}/summary.json"))).unwrap(),
    )
    .unwrap()
}

/// The JSON document and binary chunk of a GLB.
fn read_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(
        u32_at(8),
        bytes.len(),
        "the header states the file's length"
    );
    let json_len = u32_at(12);
    let doc: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    (doc, bytes[bin_at + 8..bin_at + 8 + u32_at(bin_at)].to_vec())
}

/// The floats of accessor `a`.
fn floats(doc: &Value, bin: &[u8], a: usize) -> Vec<f32> {
    let view = &doc["bufferViews"][doc["accessors"][a]["bufferView"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap() as usize;
    let len = view["byteLength"].as_u64().unwrap() as usize;
    bin[start..start + len]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Frames at `fps` over `duration_s` from a frame at 0.
fn frames_at(duration_s: f64, fps: f64) -> usize {
    (duration_s * fps + 1e-9).floor() as usize + 1
}

#[test]
fn two_characters_give_one_csv_one_glb_and_a_bvh_each_when_asked() {
    let dir = Scratch::new("exports_two");
    let out = footwork(
        &dir.0,
        &[
            "run",
            "push_stand",
            "--out",
            "out",
            "--bvh",
            "--fps",
            "24",
            "--bvh-units",
            "cm",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = summary(&dir, "out");
    let names: Vec<String> = s["characters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(names.len(), 2);
    let a = &s["animation"];
    assert_eq!(a["fps"], 24.0);
    assert_eq!(a["bvh"], true);
    assert_eq!(a["bvh_units"], "cm");
    assert_eq!(a["rest_pose"], "t-pose");
    assert_eq!(a["animated_characters"], serde_json::json!(names));
    let frames = frames_at(s["sim_time_s"].as_f64().unwrap(), 24.0);

    // One CSV: a line per recorded frame and character, frame by frame, in scenario order.
    let csv = std::fs::read_to_string(dir.path("out/trajectory.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("frame,time_s,character,com_x_m,"));
    let recorded = s["steps_simulated"].as_u64().unwrap() as usize + 1;
    assert_eq!(lines.len(), 1 + 2 * recorded);
    for (i, line) in lines[1..].iter().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields[0], (i / 2).to_string());
        assert_eq!(fields[2], (i % 2).to_string());
    }

    // A BVH per character, at 24 fps, in centimetres.
    for name in &names {
        let bvh = std::fs::read_to_string(dir.path(&format!("out/animation-{name}.bvh"))).unwrap();
        assert!(bvh.contains(&format!("Frames: {frames}\nFrame Time: 0.04166667\n")));
        // The hip is 10 cm beside the root (0.10 of a 1 m leg).
        assert!(bvh.contains("OFFSET 10.000000 0.000000 0.000000"), "{name}");
        let motion = bvh.split("Frame Time: 0.04166667\n").nth(1).unwrap();
        assert_eq!(motion.lines().count(), frames);
    }

    // One GLB: a skin per character, frames at 1/24 s, each root where the CSV has the CoM.
    let (doc, bin) = read_glb(&std::fs::read(dir.path("out/animation.glb")).unwrap());
    assert_eq!(doc["skins"].as_array().unwrap().len(), 2);
    let animation = &doc["animations"][0];
    let input = animation["samplers"][0]["input"].as_u64().unwrap() as usize;
    let times = floats(&doc, &bin, input);
    assert_eq!(times.len(), frames);
    assert!((times[frames - 1] as f64 - (frames - 1) as f64 / 24.0).abs() < 1e-5);
    for (c, skin) in doc["skins"].as_array().unwrap().iter().enumerate() {
        assert_eq!(skin["name"], names[c].as_str());
        let root = skin["skeleton"].as_u64().unwrap();
        let channel = animation["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|ch| ch["target"]["node"] == root && ch["target"]["path"] == "translation")
            .unwrap();
        let sampler = channel["sampler"].as_u64().unwrap() as usize;
        let output = animation["samplers"][sampler]["output"].as_u64().unwrap() as usize;
        let path = floats(&doc, &bin, output);
        // Frame 24 (1 s) falls on the CSV's 100 Hz frame 100.
        let row: Vec<&str> = lines[1 + 2 * 100 + c].split(',').collect();
        assert_eq!(row[1], "1.000000");
        for axis in 0..3 {
            let com: f64 = row[3 + axis].parse().unwrap();
            // f32 in the GLB, 6 decimals in the CSV.
            assert!(
                (f64::from(path[24 * 3 + axis]) - com).abs() < 1e-5,
                "{}: axis {axis}",
                names[c]
            );
        }
    }
}

#[test]
fn animate_limits_the_glb_and_zero_writes_none() {
    let dir = Scratch::new("exports_animate");
    let out = footwork(
        &dir.0,
        &["run", "push_stand", "--out", "one", "--animate", "1"],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = summary(&dir, "one");
    assert_eq!(s["animation"]["animate_limit"], 1);
    assert_eq!(
        s["animation"]["animated_characters"],
        serde_json::json!([s["characters"][0]["name"]])
    );
    assert_eq!(s["characters"].as_array().unwrap().len(), 2);
    let (doc, _) = read_glb(&std::fs::read(dir.path("one/animation.glb")).unwrap());
    assert_eq!(doc["skins"].as_array().unwrap().len(), 1);
    assert!(!s["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f.as_str().unwrap().ends_with(".bvh")));

    let out = footwork(
        &dir.0,
        &["run", "push_stand", "--out", "none", "--animate", "0"],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = summary(&dir, "none");
    assert!(!dir.path("none/animation.glb").exists());
    assert!(!s["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "animation.glb"));
    assert!(std::fs::read_to_string(dir.path("none/report.html"))
        .unwrap()
        .contains("--animate 0"));
}

#[test]
fn bad_export_options_exit_2_naming_the_option() {
    let dir = Scratch::new("exports_bad");
    for (args, needle) in [
        (vec!["--fps", "0"], "--fps = 0"),
        (vec!["--fps", "NaN"], "--fps = NaN"),
        (vec!["--fps", "5000"], "--fps = 5000"),
        (vec!["--bvh-units", "km"], "--bvh-units"),
        (vec!["--rest-pose", "a-pose"], "--rest-pose"),
    ] {
        let mut all = vec!["run", "stand", "--out", "out"];
        all.extend(args.iter());
        let out = footwork(&dir.0, &all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(
            dir.entries(),
            Vec::<String>::new(),
            "{args:?}: nothing written"
        );
    }
}

#[test]
fn the_same_run_writes_the_same_bytes() {
    let dir = Scratch::new("exports_same");
    for out in ["a", "b"] {
        let r = footwork(&dir.0, &["run", "bridge", "--out", out, "--bvh"]);
        assert_eq!(r.status.code(), Some(0), "{r:?}");
    }
    let s = summary(&dir, "a");
    for f in s["files"].as_array().unwrap() {
        let f = f.as_str().unwrap();
        if f == "summary.json" || f == "report.html" {
            // They state the wall-clock time.
            continue;
        }
        assert_eq!(
            std::fs::read(dir.path(&format!("a/{f}"))).unwrap(),
            std::fs::read(dir.path(&format!("b/{f}"))).unwrap(),
            "{f} differs between two runs"
        );
    }
}

#[test]
fn a_crowd_writes_the_same_small_set_of_files_as_one_character() {
    let dir = Scratch::new("exports_crowd");
    // 60 walkers in a row, 2 s.
    let walker = VALID
        .split("[[characters]]")
        .nth(1)
        .unwrap()
        .replace("name = \"walker\"", "name = \"walker{i}\"");
    let mut text = VALID
        .split("[[characters]]")
        .next()
        .unwrap()
        .replace("duration_s = 1.0", "duration_s = 2.0");
    for i in 0..60 {
        text.push_str("[[characters]]");
        text.push_str(&walker.replace("{i}", &i.to_string()));
        text.push_str(&format!(
            "\n[characters.start]\nposition_xz_m = [{}.0, 0.0]\n",
            2 * i
        ));
    }
    dir.write("crowd.toml", &text);
    let out = footwork(&dir.0, &["run", "crowd.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = summary(&dir, "out");
    assert_eq!(s["characters"].as_array().unwrap().len(), 60);
    let animated = s["animation"]["animated_characters"].as_array().unwrap();
    assert_eq!(animated.len(), footwork_cli::DEFAULT_ANIMATE);
    let mut count = 0;
    let mut pending = vec![dir.path("out")];
    while let Some(d) = pending.pop() {
        for e in std::fs::read_dir(d).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                pending.push(e.path());
            } else {
                count += 1;
            }
        }
    }
    // The listed files and the marker: no file per character, no scratch file left.
    assert_eq!(count, s["files"].as_array().unwrap().len() + 1);
    assert!(count <= 40, "{count} files");
    let csv = std::fs::read_to_string(dir.path("out/trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 60 * (s["steps_simulated"].as_u64().unwrap() as usize + 1)
    );
}

/// Runs `footwork args` in `cwd` with stdin, stdout and stderr on a pseudo-terminal (util-linux
/// `script`), the progress bar shown at once; returns everything the terminal received.
fn on_a_terminal(cwd: &std::path::Path, args: &[&str]) -> String {
    let command = std::iter::once(env!("CARGO_BIN_EXE_footwork"))
        .chain(args.iter().copied())
        .collect::<Vec<_>>()
        .join(" ");
    let out = std::process::Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .env("FOOTWORK_PROGRESS_DELAY_S", "0")
        .current_dir(cwd)
        .output()
        .expect("util-linux `script` runs (apt-get install util-linux)");
    assert!(out.status.success(), "{out:?}");
    String::from_utf8_lossy(&out.stdout).to_string()
}

#[test]
fn run_and_demo_show_progress_on_a_terminal_and_nothing_extra_otherwise() {
    let dir = Scratch::new("exports_progress");
    let shown = on_a_terminal(&dir.0, &["run", "walk_path", "--out", "tty"]);
    assert!(
        shown.contains(" / 20.0 s simulated") && shown.contains("eta"),
        "{shown}"
    );
    let shown = on_a_terminal(&dir.0, &["demo", "--out", "demo"]);
    assert!(shown.contains("s simulated"), "{shown}");
    // Not a terminal: stdout is the result line alone, stderr is empty.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_footwork"))
        .args(["run", "walk_path", "--out", "piped"])
        .env("FOOTWORK_PROGRESS_DELAY_S", "0")
        .current_dir(&dir.0)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    assert_eq!(out.stderr, b"", "{out:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.starts_with("walk_path: passed"), "{stdout}");
}
