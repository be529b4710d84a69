//! A bad scenario names the right field, from the deserializer's own path: the table that
//! lacks a field with its index, a missing top-level table as the file writes it, and the
//! value as written in the file (not the value the loader handed to the core).

use footwork_scenes::{parse, Location, ScenarioError, ScenarioErrorKind};

/// Two characters on a bridge; the second is where the tests break things.
const TWO_ON_A_BRIDGE: &str = r#"schema_version = 1
duration_s = 1.0

[world.bridge]
plank_count = 6

[[characters]]
name = "first"
[characters.start]
position_xz_m = [0.0, -2.0]
[[characters.pushes]]
force_n = [50.0, 0.0, 0.0]
start_s = 0.5
duration_s = 0.1

[[characters]]
name = "second"
[characters.start]
position_xz_m = [1.0, -2.0]
[characters.random_pushes]
seed = 7
start_s = 0.2
end_s = 0.8
min_interval_s = 0.2
max_interval_s = 0.4
min_force_n = 10.0
max_force_n = 20.0
"#;

fn error_of(text: &str) -> ScenarioError {
    parse(text, "bad.toml").expect_err("the scenario must be refused")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle:?} not in the text"))
        + 1
}

#[test]
fn the_unbroken_scenario_loads() {
    parse(TWO_ON_A_BRIDGE, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_missing_field_names_the_table_that_lacks_it_with_its_index() {
    // Only the seed is left of the second character's random pushes.
    // The random pushes are the file's last table: cut it after its seed.
    let cut = TWO_ON_A_BRIDGE.find("seed = 7\n").unwrap() + "seed = 7\n".len();
    let text = &TWO_ON_A_BRIDGE[..cut];
    assert!(text.contains("seed = 7") && !text.contains("max_force_n"));
    let e = error_of(text);
    assert_eq!(e.kind, ScenarioErrorKind::Schema, "{e}");
    assert_eq!(
        e.field.as_deref(),
        Some("characters[1].random_pushes"),
        "{e}"
    );
    assert_eq!(e.message, "missing field `start_s`", "{e}");
    assert!(
        e.to_string()
            .contains("field `characters[1].random_pushes`: missing field `start_s`"),
        "{e}"
    );
    // The same table of the first character is named with index 0.
    let first = TWO_ON_A_BRIDGE.replace(
        "[[characters.pushes]]\nforce_n = [50.0, 0.0, 0.0]\nstart_s = 0.5\n",
        "[[characters.pushes]]\nforce_n = [50.0, 0.0, 0.0]\n",
    );
    let e = error_of(&first);
    assert_eq!(e.field.as_deref(), Some("characters[0].pushes[0]"), "{e}");
    assert_eq!(e.message, "missing field `start_s`", "{e}");
}

#[test]
fn a_file_without_characters_says_the_table_is_missing() {
    let text = "schema_version = 1\nduration_s = 1.0\n";
    let e = error_of(text);
    assert_eq!(e.kind, ScenarioErrorKind::Schema, "{e}");
    assert_eq!(e.field, None, "{e}");
    assert!(
        e.to_string().starts_with("bad.toml") && e.to_string().contains(": missing [[characters]]"),
        "{e}"
    );
    assert!(!e.to_string().contains("schema_version"), "{e}");
}

#[test]
fn a_count_out_of_range_is_reported_as_written() {
    for written in ["1000000000", "-3", "0", "9223372036854775807"] {
        let text = TWO_ON_A_BRIDGE.replace("plank_count = 6", &format!("plank_count = {written}"));
        let e = error_of(&text);
        assert_eq!(e.kind, ScenarioErrorKind::Invalid, "{e}");
        assert_eq!(e.field.as_deref(), Some("world.bridge.plank_count"), "{e}");
        assert_eq!(e.value.as_deref(), Some(written), "{e}");
        assert_eq!(e.allowed.as_deref(), Some("finite, in [1, 1000000]"), "{e}");
        let line = line_of(&text, "plank_count");
        assert_eq!(e.location, Some(Location { line, column: 15 }), "{e}");
    }
    // The stairs' and the grid's counts too.
    let stairs = "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\nstairs = { start_xz_m = [0.0, 1.0], rise_m = 0.1, run_m = 0.3, steps_up = 5000000000 }\n[[characters]]\n";
    let e = error_of(stairs);
    assert_eq!(
        e.field.as_deref(),
        Some("world.terrain[0].stairs.steps_up"),
        "{e}"
    );
    assert_eq!(e.value.as_deref(), Some("5000000000"), "{e}");
    let grid = "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\ngrid = { origin_xz_m = [0.0, 0.0], cell_m = 1.0, nx = -2, nz = 2, heights_m = [0.0, 0.0, 0.0, 0.0] }\n[[characters]]\n";
    let e = error_of(grid);
    assert_eq!(e.field.as_deref(), Some("world.terrain[0].grid.nx"), "{e}");
    assert_eq!(e.value.as_deref(), Some("-2"), "{e}");
}

#[test]
fn an_unknown_or_mistyped_key_of_the_second_character_carries_its_index() {
    let text = TWO_ON_A_BRIDGE.replace("name = \"second\"", "name = \"second\"\nmass_kgg = 70.0");
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("characters[1].mass_kgg"), "{e}");
    assert_eq!(
        e.location.map(|l| l.line),
        Some(line_of(&text, "mass_kgg")),
        "{e}"
    );
    let text = TWO_ON_A_BRIDGE.replace(
        "name = \"second\"",
        "name = \"second\"\nmass_kg = \"heavy\"",
    );
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("characters[1].mass_kg"), "{e}");
    assert_eq!(e.value.as_deref(), Some("\"heavy\""), "{e}");
    let text = TWO_ON_A_BRIDGE.replace("seed = 7", "seed = 7\nstart = 0.1");
    let e = error_of(&text);
    assert_eq!(
        e.field.as_deref(),
        Some("characters[1].random_pushes.start"),
        "{e}"
    );
}

#[test]
fn a_terrain_piece_is_named_by_the_key_the_file_wrote_slope_or_ramp() {
    let piece = "start_xz_m = [0.0, 2.0], angle_rad = 2.0, up_length_m = 5.0";
    let forms = [
        (format!("slope = {{ {piece} }}"), "slope"),
        (format!("ramp = {{ {piece} }}"), "ramp"),
        (format!("\"slope\" = {{ {piece} }}"), "slope"),
        // A table header, with a comment naming the other key between it and the values.
        (
            "[world.terrain.slope]\n# not a ramp = here\nstart_xz_m = [0.0, 2.0]\nangle_rad = 2.0\nup_length_m = 5.0".to_string(),
            "slope",
        ),
    ];
    for (body, key) in forms {
        // A ramp first, so that the slope's key is found after another piece's.
        let text = format!(
            "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\nramp = {{ start_xz_m = [9.0, 9.0], angle_rad = 0.1, up_length_m = 1.0 }}\n[[world.terrain]]\n{body}\n[[characters]]\n"
        );
        let e = error_of(&text);
        let field = format!("world.terrain[1].{key}.angle_rad");
        assert_eq!(e.field.as_deref(), Some(field.as_str()), "{text}\n{e}");
        assert_eq!(
            e.location.map(|l| l.line),
            Some(line_of(&text, "angle_rad = 2.0"))
        );
        assert!(e.to_string().contains(&field), "{e}");
    }
}
