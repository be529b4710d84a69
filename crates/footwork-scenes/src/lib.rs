//! # footwork-scenes
//!
//! Scenarios for footwork, defined once in TOML and shared by the tests, the benchmarks, the
//! `footwork` command and the browser viewer. This crate does no file I/O (it takes the text
//! and a display name) and builds for `wasm32-unknown-unknown`.
//!
//! ```
//! let scenario = footwork_scenes::builtin("stand").unwrap();
//! let report = footwork_scenes::run(&scenario, &mut footwork_scenes::NoObserver).unwrap();
//! assert_eq!(report.characters.len(), 1);
//! ```
//!
//! The file format is documented on the types of [`schema`]; the built-in scenarios in the
//! repository's `scenarios/` folder are examples of every part of it. Errors are
//! [`ScenarioError`]s whose `Display` reads `source:line:col: field `x` = value: allowed ...`.

#![warn(missing_docs)]

pub mod error;
mod located;
pub mod run;
pub mod scene;
pub mod schedule;
pub mod schema;

pub use error::{Location, ScenarioError, ScenarioErrorDetails, ScenarioErrorKind};
pub use run::{
    run, run_scene, run_scene_tracing, CharacterMetrics, CharacterTrace, ExpectationResult,
    Footprint, GaitShare, NoObserver, Observer, PushRecord, RunReport,
};
pub use scene::{Expectations, Scenario, Scene, SceneCharacter, SpeedTarget, TimedCommand};
pub use schedule::{CommandSchedule, DEFAULT_GOAL_RADIUS_M};

/// The built-in scenarios: (name, TOML text), embedded so they work in WASM.
const BUILTINS: &[(&str, &str)] = &[
    ("stand", include_str!("../scenarios/stand.toml")),
    ("push_stand", include_str!("../scenarios/push_stand.toml")),
    ("walk_path", include_str!("../scenarios/walk_path.toml")),
    ("stairs", include_str!("../scenarios/stairs.toml")),
    ("slope", include_str!("../scenarios/slope.toml")),
    (
        "terrain_path",
        include_str!("../scenarios/terrain_path.toml"),
    ),
    ("bridge", include_str!("../scenarios/bridge.toml")),
    ("pull_bias", include_str!("../scenarios/pull_bias.toml")),
    ("drag_box", include_str!("../scenarios/drag_box.toml")),
    ("ice", include_str!("../scenarios/ice.toml")),
    ("bent_knee", include_str!("../scenarios/bent_knee.toml")),
    ("leap_spin", include_str!("../scenarios/leap_spin.toml")),
    ("walk_to_run", include_str!("../scenarios/walk_to_run.toml")),
    (
        "fall_and_get_up",
        include_str!("../scenarios/fall_and_get_up.toml"),
    ),
];

/// Names of the built-in scenarios, in a fixed order.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|(n, _)| *n).collect()
}

/// The TOML text of a built-in scenario.
pub fn builtin_text(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// A built-in scenario, parsed. Its source name is `builtin:NAME`.
pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
    let text = builtin_text(name).ok_or_else(|| {
        ScenarioError::new(
            ScenarioErrorKind::UnknownScenario,
            &format!("builtin:{name}"),
            format!(
                "no built-in scenario `{name}`; the built-ins are: {}",
                builtin_names().join(", ")
            ),
        )
    })?;
    parse(text, &format!("builtin:{name}"))
}

/// Parses and validates a scenario. `source_name` is how errors name the text (a path).
/// Every value is checked here (the scene is built once and dropped), so a scenario that
/// parses also builds.
pub fn parse(text: &str, source_name: &str) -> Result<Scenario, ScenarioError> {
    // The deserializer's own path names the field of a schema error.
    let file: schema::ScenarioFile =
        serde_path_to_error::deserialize(toml::Deserializer::new(text))
            .map_err(|e| ScenarioError::from_toml(source_name, text, e.inner(), e.path()))?;
    let default_name = source_name
        .rsplit(['/', '\\', ':'])
        .next()
        .unwrap_or(source_name)
        .trim_end_matches(".toml")
        .to_string();
    let scenario = Scenario {
        name: file.name.clone().unwrap_or(default_name),
        description: file.description.clone().unwrap_or_default(),
        source_name: source_name.to_string(),
        text: text.to_string(),
        file,
    };
    scenario.build()?;
    Ok(scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_under_its_own_name() {
        for name in builtin_names() {
            let s = builtin(name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(s.name, name);
            assert!(!s.description.is_empty(), "{name} has no description");
        }
    }

    #[test]
    fn range_error_carries_kind_location_field_value_and_range() {
        let text = builtin_text("stand")
            .unwrap()
            .replace("mass_kg = 70.0", "mass_kg = 0.0");
        let e = parse(&text, "x.toml").unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::Invalid);
        let line = text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
        assert_eq!(e.location, Some(Location { line, column: 11 }));
        assert_eq!(e.field.as_deref(), Some("characters[0].mass_kg"));
        assert_eq!(e.value.as_deref(), Some("0"));
        assert_eq!(e.allowed.as_deref(), Some("finite, in (0, 10000]"));
    }

    #[test]
    fn unknown_builtin_is_its_own_kind() {
        let e = builtin("nope").unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::UnknownScenario);
        assert!(e.to_string().contains("stand"));
    }

    #[test]
    fn syntax_and_schema_errors_are_told_apart() {
        let e = parse("schema_version = \n", "a.toml").unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::Syntax);
        let e = parse(
            "schema_version = 1\nduration_s = 1.0\nbogus = 1\n",
            "a.toml",
        )
        .unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::Schema);
        assert_eq!(e.location, Some(Location { line: 3, column: 1 }));
    }
}
