//! Where simulations come from: the built-in scenarios of `footwork-scenes` (embedded in the
//! .wasm) and scenario TOML text, built into the same [`Scene`] the CLI runs.

use footwork_scenes::Scene;

/// Names of the built-in scenarios, in the scenes crate's order.
pub fn builtin_names() -> Vec<String> {
    footwork_scenes::builtin_names()
        .into_iter()
        .map(str::to_string)
        .collect()
}

/// Builds a built-in scenario's scene.
pub fn build_builtin(name: &str) -> Result<Scene, String> {
    footwork_scenes::builtin(name)
        .and_then(|s| s.build())
        .map_err(|e| e.to_string())
}

/// Builds a scene from scenario TOML text (`source_name` names it in error messages).
pub fn build_toml(text: &str, source_name: &str) -> Result<Scene, String> {
    footwork_scenes::parse(text, source_name)
        .and_then(|s| s.build())
        .map_err(|e| e.to_string())
}
