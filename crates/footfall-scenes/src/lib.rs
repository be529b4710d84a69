//! # footfall-scenes
//!
//! Scenarios for footfall, defined once in TOML and shared by the tests, the benchmarks, the
//! `footfall` command and the browser viewer. This crate does no file I/O (it takes the text
//! and a display name) and builds for `wasm32-unknown-unknown`.
//!
//! ```
//! let scenario = footfall_scenes::builtin("stand").unwrap();
//! let report = footfall_scenes::run(&scenario, &mut footfall_scenes::NoObserver).unwrap();
//! assert_eq!(report.characters.len(), 1);
//! ```
//!
//! The file format is documented on the types of [`schema`]; the built-in scenarios in the
//! repository's `scenarios/` folder are examples of every part of it. Errors are
//! [`ScenarioError`]s whose `Display` reads `source:line:col: field `x` = value: allowed ...`.

#![warn(missing_docs)]

pub mod error;
pub mod run;
pub mod scene;
pub mod schema;

pub use error::{Location, ScenarioError, ScenarioErrorDetails, ScenarioErrorKind};
pub use run::{
    run, run_scene, CharacterMetrics, CharacterTrace, ExpectationResult, Footprint, NoObserver,
    Observer, PushRecord, RunReport,
};
pub use scene::{Expectations, Scenario, Scene, SceneCharacter, SpeedTarget, TimedCommand};

/// The built-in scenarios: (name, TOML text), embedded so they work in WASM.
const BUILTINS: &[(&str, &str)] = &[
    ("stand", include_str!("../../../scenarios/stand.toml")),
    (
        "push_stand",
        include_str!("../../../scenarios/push_stand.toml"),
    ),
    (
        "walk_path",
        include_str!("../../../scenarios/walk_path.toml"),
    ),
    ("stairs", include_str!("../../../scenarios/stairs.toml")),
    ("slope", include_str!("../../../scenarios/slope.toml")),
    (
        "terrain_path",
        include_str!("../../../scenarios/terrain_path.toml"),
    ),
    ("bridge", include_str!("../../../scenarios/bridge.toml")),
    (
        "pull_bias",
        include_str!("../../../scenarios/pull_bias.toml"),
    ),
    ("drag_box", include_str!("../../../scenarios/drag_box.toml")),
    ("ice", include_str!("../../../scenarios/ice.toml")),
    (
        "bent_knee",
        include_str!("../../../scenarios/bent_knee.toml"),
    ),
    (
        "leap_spin",
        include_str!("../../../scenarios/leap_spin.toml"),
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
    let file: schema::ScenarioFile =
        toml::from_str(text).map_err(|e| ScenarioError::from_toml(source_name, text, &e))?;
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
