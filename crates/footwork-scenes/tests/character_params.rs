//! Every field of `footwork_core::CharacterParams` can be set from a scenario file, and a bad
//! value of any of them is reported at its line and column.
//!
//! The expected parameters are written as a struct literal without `..Default::default()`: a
//! field added to the core without the schema makes this file fail to compile, and a field the
//! schema reads but does not pass on makes the comparison fail.

use footwork_core::params::{ParamKind, CHARACTER_PARAMS};
use footwork_core::{CharacterParams, LegModel};
use footwork_scenes::{parse, Location, ScenarioErrorKind};

/// A scenario whose one character sets every parameter to a value that is not the default.
const EVERY_FIELD: &str = r#"schema_version = 1
duration_s = 1.0

[[characters]]
name = "all"
mass_kg = 80.0
leg_rest_length_m = 1.1
friction_coefficient = 0.6
oriented_body = false
hip_half_width_m = 0.12
body_height_m = 0.9
foot_length_m = 0.25
foot_width_m = 0.1
step_width_m = 0.25
swing_duration_s = 0.5
max_step_length_m = 0.8
max_step_height_m = 0.15
swing_clearance_m = 0.1
pull_bias_enabled = false
pull_bias_gain_m = 0.3
push_off_enabled = false
max_leg_force_body_weights = 8.0
upright_stiffness_per_s2 = 300.0
upright_damping_per_s = 30.0
max_upright_torque_nm = 350.0
fall_height_fraction = 0.4
fall_tilt_rad = 0.9
turn_rate_rps = 1.2
max_speed_mps = 2.5
get_up = true
step_trigger_margin_m = 0.05
[characters.leg.spring_damper]
frequency_hz = 2.5
damping_ratio = 0.4
"#;

fn params_of(text: &str) -> CharacterParams {
    let scenario = parse(text, "params.toml").unwrap_or_else(|e| panic!("{e}"));
    let scene = scenario.build().unwrap_or_else(|e| panic!("{e}"));
    scene.world.characters()[0].params.clone()
}

#[test]
fn every_character_param_is_read_from_toml() {
    let expected = CharacterParams {
        mass_kg: 80.0,
        leg_rest_length_m: 1.1,
        leg_model: LegModel::SpringDamper {
            frequency_hz: 2.5,
            damping_ratio: 0.4,
        },
        friction_coefficient: 0.6,
        oriented_body: false,
        hip_half_width_m: 0.12,
        body_height_m: 0.9,
        foot_length_m: 0.25,
        foot_width_m: 0.1,
        step_width_m: 0.25,
        swing_duration_s: 0.5,
        max_step_length_m: 0.8,
        max_step_height_m: 0.15,
        swing_clearance_m: 0.1,
        pull_bias_enabled: false,
        pull_bias_gain_m: 0.3,
        push_off_enabled: false,
        max_leg_force_body_weights: 8.0,
        upright_stiffness_per_s2: 300.0,
        upright_damping_per_s: 30.0,
        max_upright_torque_nm: 350.0,
        fall_height_fraction: 0.4,
        fall_tilt_rad: 0.9,
        turn_rate_rps: 1.2,
        max_speed_mps: 2.5,
        get_up: true,
        step_trigger_margin_m: 0.05,
    };
    assert_eq!(params_of(EVERY_FIELD), expected);
}

#[test]
fn the_test_scenario_sets_no_field_to_its_default() {
    // Otherwise a field the schema ignores (left at the default) would still compare equal.
    let d = CharacterParams::default();
    let p = params_of(EVERY_FIELD);
    // Every scalar field is a row of the core's table (the struct is declared from it), so
    // the rows and the leg model are every field.
    let mut same: Vec<&str> = CHARACTER_PARAMS
        .iter()
        .filter(|spec| p.get(spec.name).ok() == d.get(spec.name).ok())
        .map(|spec| spec.name)
        .collect();
    if p.leg_model == d.leg_model {
        same.push("leg_model");
    }
    assert!(same.is_empty(), "left at the default: {same:?}");
}

#[test]
fn omitted_fields_take_the_core_defaults() {
    let text = "schema_version = 1\nduration_s = 1.0\n[[characters]]\n";
    assert_eq!(params_of(text), CharacterParams::default());
    let text = "schema_version = 1\nduration_s = 1.0\n[[characters]]\n\
                [characters.leg.spring_damper]\n";
    assert_eq!(params_of(text).leg_model, LegModel::SPRING_DEFAULT);
    let text = "schema_version = 1\nduration_s = 1.0\n[[characters]]\n\
                [characters.leg.impulse]\n";
    assert_eq!(params_of(text).leg_model, LegModel::IMPULSE_DEFAULT);
}

/// A file that sets only the leg length gets the defaults of a person of that size
/// (`CharacterParams::for_leg_length`), so a 0.35 m leg is not refused over a default step
/// length it never set.
#[test]
fn a_file_that_sets_only_the_leg_gets_the_defaults_of_that_leg() {
    for leg in [0.35, 0.5, 2.0] {
        let text = format!(
            "schema_version = 1\nduration_s = 1.0\n[[characters]]\nleg_rest_length_m = {leg}\n"
        );
        assert_eq!(params_of(&text), CharacterParams::for_leg_length(leg));
        let text = format!("{text}[characters.leg.spring_damper]\n");
        assert_eq!(
            params_of(&text).leg_model,
            LegModel::SPRING_DEFAULT.for_leg_length(leg)
        );
    }
}

#[test]
fn impulse_leg_fields_are_read_from_toml() {
    let text = "schema_version = 1\nduration_s = 1.0\n[[characters]]\n\
                [characters.leg.impulse]\nrestitution = 0.2\nknee_bias_rate_per_s = 1.5\n";
    assert_eq!(
        params_of(text).leg_model,
        LegModel::Impulse {
            restitution: 0.2,
            knee_bias_rate_per_s: 1.5
        }
    );
}

/// Replaces the value of `key` in [`EVERY_FIELD`] (or appends the key to its table) and
/// returns the text with the line and column where the value starts.
fn with_value(key: &str, value: &str) -> (String, Location) {
    let mut lines: Vec<String> = EVERY_FIELD.lines().map(str::to_string).collect();
    let prefix = format!("{key} = ");
    let at = lines
        .iter()
        .position(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("{key} is not in the test scenario"));
    lines[at] = format!("{prefix}{value}");
    let location = Location {
        line: at + 1,
        column: prefix.chars().count() + 1,
    };
    (lines.join("\n") + "\n", location)
}

#[test]
fn a_bad_value_of_any_numeric_param_is_located_at_its_value() {
    // Every numeric row of the core's table, and the spring-damper leg's two (the test
    // scenario's leg).
    let scalar = CHARACTER_PARAMS
        .iter()
        .filter(|spec| spec.kind == ParamKind::Number)
        .map(|spec| (spec.name, format!("characters[0].{}", spec.name)));
    let leg = ["frequency_hz", "damping_ratio"]
        .map(|key| (key, format!("characters[0].leg.spring_damper.{key}")));
    let keys: Vec<(&str, String)> = scalar.chain(leg).collect();
    for (key, field) in keys {
        for bad in ["nan", "-inf", "1e300"] {
            let (text, location) = with_value(key, bad);
            let e = parse(&text, "bad.toml")
                .err()
                .unwrap_or_else(|| panic!("{key} = {bad} was accepted"));
            assert_eq!(e.kind, ScenarioErrorKind::Invalid, "{key} = {bad}: {e}");
            assert_eq!(
                e.field.as_deref(),
                Some(field.as_str()),
                "{key} = {bad}: {e}"
            );
            assert_eq!(e.location, Some(location), "{key} = {bad}: {e}");
            let shown = e.to_string();
            let place = format!("bad.toml:{}:{}: ", location.line, location.column);
            assert!(shown.starts_with(&place), "{shown}");
        }
    }
}

#[test]
fn a_step_height_above_half_the_leg_is_rejected() {
    let (text, location) = with_value("max_step_height_m", "1.2");
    let e = parse(&text, "bad.toml").unwrap_err();
    assert_eq!(e.location, Some(location));
    assert_eq!(e.allowed.as_deref(), Some("finite, in [0, 0.55]"));
}

#[test]
fn a_boolean_param_given_a_number_is_a_located_schema_error() {
    for key in ["oriented_body", "pull_bias_enabled", "push_off_enabled"] {
        let (text, location) = with_value(key, "1");
        let e = parse(&text, "bad.toml").unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::Schema, "{key}: {e}");
        assert_eq!(e.location, Some(location), "{key}: {e}");
    }
}
