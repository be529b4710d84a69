//! Bad input gives exit code 2, one clear message naming the file, line and column, the field,
//! the value and what is allowed, and leaves no output directory behind.

mod common;

use common::{footwork, Scratch, VALID};

/// Runs `footwork run bad.toml --out out` on `VALID` with `from` replaced by `to`; checks exit
/// code 2, a single-line message, and that only `bad.toml` is left in the directory. Returns
/// the message.
fn rejects(test: &str, from: &str, to: &str) -> String {
    assert!(
        VALID.contains(from),
        "{from:?} is not in the valid scenario"
    );
    rejects_text(test, &VALID.replacen(from, to, 1))
}

/// Runs `footwork run bad.toml --out out` on `text`, with the checks of [`rejects`].
fn rejects_text(test: &str, text: &str) -> String {
    let dir = Scratch::new(test);
    dir.write("bad.toml", text);
    let out = footwork(&dir.0, &["run", "bad.toml", "--out", "out"]);
    let stderr = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert_eq!(
        stderr.lines().count(),
        1,
        "one clear message, got: {stderr}"
    );
    assert_eq!(
        dir.entries(),
        vec!["bad.toml".to_string()],
        "output left behind"
    );
    stderr
}

#[test]
fn valid_probe_scenario_is_accepted() {
    let dir = Scratch::new("valid");
    dir.write("ok.toml", VALID);
    let out = footwork(&dir.0, &["run", "ok.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(dir.path("out/summary.json").exists());
}

#[test]
fn toml_syntax_error_is_located() {
    let m = rejects("syntax", "duration_s = 1.0", "duration_s = ");
    assert!(m.starts_with("error: bad.toml:3:14: "), "{m}");
    assert!(m.contains("invalid"), "{m}");
}

#[test]
fn unknown_field_is_named_with_the_allowed_ones() {
    let m = rejects("unknown_field", "mass_kg = 70.0", "mass_kgg = 70.0");
    assert!(m.starts_with("error: bad.toml:8:1: field `characters[0].mass_kgg`: unknown field `mass_kgg`, expected one of"), "{m}");
    assert!(m.contains("`mass_kg`"), "{m}");
}

#[test]
fn wrong_type_names_field_value_and_expected_type() {
    let m = rejects("wrong_type", "mass_kg = 70.0", "mass_kg = \"heavy\"");
    assert_eq!(
        m,
        "error: bad.toml:8:11: field `characters[0].mass_kg`: invalid type: string \"heavy\", expected f64"
    );
}

#[test]
fn negative_mass_is_out_of_range() {
    let m = rejects("negative_mass", "mass_kg = 70.0", "mass_kg = -70.0");
    assert_eq!(
        m,
        "error: bad.toml:8:11: field `characters[0].mass_kg` = -70: allowed finite, in (0, 10000]"
    );
}

#[test]
fn nan_is_rejected_with_its_spelling() {
    let m = rejects("nan", "leg_rest_length_m = 1.0", "leg_rest_length_m = nan");
    assert_eq!(m, "error: bad.toml:9:21: field `characters[0].leg_rest_length_m` = nan: allowed finite, in [0.1, 10]");
}

#[test]
fn zero_dt_is_out_of_range() {
    let m = rejects("zero_dt", "dt_s = 0.01", "dt_s = 0.0");
    assert!(
        m.starts_with("error: bad.toml:4:8: field `dt_s` = 0: allowed finite, in [0.001, 0.0333"),
        "{m}"
    );
}

#[test]
fn empty_path_needs_a_waypoint() {
    let m = rejects("empty_path", "[[0.0, 1.0]]", "[]");
    assert_eq!(
        m,
        "error: bad.toml:17:27: field `characters[0].commands[0].path.waypoints_xz_m.len` = 0: allowed at least 1 waypoint"
    );
}

#[test]
fn friction_out_of_range_states_the_range() {
    let m = rejects(
        "friction",
        "friction_coefficient = 0.8",
        "friction_coefficient = 12.0",
    );
    assert_eq!(m, "error: bad.toml:10:24: field `characters[0].friction_coefficient` = 12: allowed finite, in [0, 10]");
}

#[test]
fn unknown_terrain_kind_lists_the_kinds() {
    let m = rejects(
        "terrain_kind",
        "[[characters]]",
        "[[world.terrain]]\nvolcano = { height_m = 1.0 }\n\n[[characters]]",
    );
    assert!(
        m.starts_with("error: bad.toml:7:1: field `world.terrain[0].volcano`: "),
        "{m}"
    );
    assert!(
        m.contains("unknown variant `volcano`") && m.contains("`stairs`"),
        "{m}"
    );
}

#[test]
fn a_count_out_of_range_is_reported_as_written() {
    let m = rejects(
        "plank_count",
        "[[characters]]",
        "[world.bridge]\nplank_count = 1000000000\n\n[[characters]]",
    );
    assert_eq!(
        m,
        "error: bad.toml:7:15: field `world.bridge.plank_count` = 1000000000: allowed finite, in [1, 1000000]"
    );
}

#[test]
fn a_file_without_characters_says_so() {
    let text = VALID.split("[[characters]]").next().unwrap();
    let m = rejects_text("no_characters", text);
    assert!(m.starts_with("error: bad.toml"), "{m}");
    assert!(
        m.ends_with(": missing [[characters]]: a scenario needs at least one character table"),
        "{m}"
    );
}

#[test]
fn a_missing_field_names_the_table_that_lacks_it_with_its_index() {
    let text = format!(
        "{VALID}\n[[characters]]\nname = \"second\"\n[characters.random_pushes]\nseed = 3\n"
    );
    let m = rejects_text("missing_in_second", &text);
    assert!(
        m.contains(": field `characters[1].random_pushes`: missing field `start_s`"),
        "{m}"
    );
}

#[test]
fn unsupported_schema_version_is_rejected() {
    let m = rejects("schema_version", "schema_version = 1", "schema_version = 2");
    assert_eq!(
        m,
        "error: bad.toml:1:18: field `schema_version` = 2: allowed an integer in [1, 1]"
    );
}

#[test]
fn two_commands_in_one_entry_are_rejected() {
    let m = rejects(
        "two_commands",
        "[[characters.commands]]\n",
        "[[characters.commands]]\nstand = {}\n",
    );
    assert!(
        m.contains("field `characters[0].commands[0]` = 2 commands: allowed exactly one of"),
        "{m}"
    );
}

#[test]
fn missing_file_is_exit_2_with_the_path() {
    let dir = Scratch::new("missing_file");
    let out = footwork(&dir.0, &["run", "nowhere/none.toml", "--out", "out"]);
    let m = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(out.status.code(), Some(2), "{m}");
    assert!(
        m.starts_with("error: cannot read scenario file `nowhere/none.toml`: "),
        "{m}"
    );
    assert!(dir.entries().is_empty());
}

#[test]
fn unknown_builtin_lists_the_builtins() {
    let dir = Scratch::new("unknown_builtin");
    let out = footwork(&dir.0, &["run", "moonwalk", "--out", "out"]);
    let m = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(out.status.code(), Some(2), "{m}");
    assert!(
        m.contains("`moonwalk` is neither a built-in scenario nor a file") && m.contains("stairs"),
        "{m}"
    );
    assert!(dir.entries().is_empty());
}

#[test]
fn unwritable_output_dir_is_exit_2_and_leaves_nothing() {
    let dir = Scratch::new("unwritable");
    // A regular file where a directory is needed (root can write anywhere, so no chmod).
    dir.write("blocker", "not a directory");
    let out = footwork(&dir.0, &["run", "stand", "--out", "blocker/out"]);
    let m = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(out.status.code(), Some(2), "{m}");
    assert!(
        m.starts_with("error: cannot write output directory `blocker/out`: "),
        "{m}"
    );
    assert_eq!(m.lines().count(), 1);
    assert_eq!(dir.entries(), vec!["blocker".to_string()]);
}

#[test]
fn output_that_is_a_file_is_exit_2() {
    let dir = Scratch::new("out_is_file");
    dir.write("taken", "a file");
    let out = footwork(&dir.0, &["run", "stand", "--out", "taken"]);
    let m = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(out.status.code(), Some(2), "{m}");
    assert!(
        m.contains("`taken`") && m.contains("not a directory"),
        "{m}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path("taken")).unwrap(),
        "a file"
    );
}

#[test]
fn bad_arguments_are_exit_2() {
    let dir = Scratch::new("bad_args");
    for args in [
        &["run"][..],
        &["fly"][..],
        &["sweep", "--directions", "0"][..],
    ] {
        let out = footwork(&dir.0, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    }
    assert!(dir.entries().is_empty());
}
