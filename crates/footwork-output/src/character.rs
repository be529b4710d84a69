//! The run's motion on the user's own rigs: `--character FILE [--bone-map FILE]` for every
//! animated character, or a scenario's `[[characters]] model = "hero.glb"` (and `bone_map`)
//! for one character (it takes precedence).
//!
//! The rigs and bone maps are read and checked before the simulation, so that a bad file
//! writes nothing. The characters are sized from their rig (leg rest length, hip half width,
//! foot length) where the scenario does not set those keys. While the run goes, the animated
//! characters' frames are kept; at the end each is posed on its rig's proxy skeleton,
//! retargeted, resampled to `--fps` and written: per rig a glTF, the user's file with one
//! animation per character on it added (`character.glb` for `--character`,
//! `character-STEM.glb` for a scenario's model `STEM.glb`; `.gltf` for a rig read from one;
//! none for a BVH rig), and per character `character-NAME.bvh`, the rig's skeleton playing it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use footwork_anim::rig::{rig_bvh, write_rig_gltf, BoneMap, Retargeter, Rig, RigClip};
use footwork_anim::{PoseHistory, PoseStyle};
use footwork_core::{CharacterFrame, World};
use footwork_scenes::Scenario;

use crate::output::StagedDir;
use crate::{OutputError, RunOptions};

/// A user's rig, read, mapped and measured.
#[derive(Debug, Clone)]
pub struct CharacterRig {
    /// The rig file, as given.
    pub path: PathBuf,
    /// The rig and how footwork drives it.
    pub retargeter: Retargeter,
    /// The glTF written for it (`None` for a BVH rig).
    pub gltf_file: Option<String>,
    /// The naming convention its bones were found by (`None`: all from a bone map).
    pub convention: Option<footwork_anim::rig::Convention>,
}

/// The glTF file written for a rig at `path` whose output is named `stem`: `STEM.glb` or
/// `STEM.gltf` as the rig came, `None` for a BVH rig or an unknown extension.
fn gltf_file(path: &Path, stem: &str) -> Option<String> {
    match extension(path).as_str() {
        "glb" | "vrm" => Some(format!("{stem}.glb")),
        "gltf" => Some(format!("{stem}.gltf")),
        _ => None,
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

impl CharacterRig {
    /// Reads the rig at `path` (by its extension: `.glb`, `.gltf`, `.bvh`) and the bone map at
    /// `bone_map`, or finds the humanoid bones by name; its glTF output is `character.glb`
    /// (`.gltf`). Every error names the file.
    pub fn load(path: &Path, bone_map: Option<&Path>) -> Result<Self, OutputError> {
        Self::load_as(path, bone_map, "character")
    }

    /// [`Self::load`] with the glTF output named `stem`.
    fn load_as(path: &Path, bone_map: Option<&Path>, stem: &str) -> Result<Self, OutputError> {
        let bytes =
            std::fs::read(path).map_err(|e| OutputError::io(path, "cannot read character", e))?;
        let bad = |e: footwork_anim::rig::RigError| {
            OutputError::usage(format!("character `{}`: {e}", path.display()))
        };
        let rig = match extension(path).as_str() {
            "glb" | "vrm" => Rig::from_glb(&bytes),
            "gltf" => {
                // External buffers and images: files below the .gltf's folder, by name.
                let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
                let mut resolve = |uri: &str| {
                    let relative = Path::new(uri);
                    let plain = relative
                        .components()
                        .all(|c| matches!(c, std::path::Component::Normal(_)));
                    if !plain || uri.contains(':') || uri.contains('\\') {
                        return None;
                    }
                    std::fs::read(folder.join(relative)).ok()
                };
                Rig::from_gltf_with_files(&bytes, &mut resolve)
            }
            "bvh" => Rig::from_bvh(&String::from_utf8_lossy(&bytes)),
            _ => {
                return Err(OutputError::usage(format!(
                    "character `{}`: allowed a .glb, .gltf or .bvh file",
                    path.display()
                )))
            }
        }
        .map_err(bad)?;
        let map = match bone_map {
            Some(m) => {
                let text = std::fs::read_to_string(m)
                    .map_err(|e| OutputError::io(m, "cannot read bone map", e))?;
                BoneMap::from_toml_str(&rig, &text).map_err(|e| {
                    OutputError::usage(format!(
                        "bone map `{}` for character `{}`: {e}",
                        m.display(),
                        path.display()
                    ))
                })?
            }
            None => BoneMap::detect(&rig).map_err(bad)?,
        };
        let retargeter = Retargeter::new(rig, &map).map_err(bad)?;
        Ok(Self {
            path: path.to_path_buf(),
            retargeter,
            gltf_file: gltf_file(path, stem),
            convention: map.convention,
        })
    }

    /// How its humanoid bones were found: the naming convention, or "bone map".
    pub fn convention_name(&self) -> &'static str {
        self.convention.map_or("bone map", |c| c.name())
    }

    /// The name of the glTF file written for this rig (`None` for a BVH rig: it has no mesh
    /// to carry).
    pub fn gltf_file_name(&self) -> Option<&str> {
        self.gltf_file.as_deref()
    }

    /// `scenario` with every character's leg rest length, hip half width and foot length
    /// those of this rig, where the scenario does not set them.
    pub fn sized(&self, scenario: &Scenario) -> Scenario {
        let rigs = vec![Some(Arc::new(self.clone())); scenario.file.characters.get_ref().len()];
        sized(scenario, &rigs)
    }
}

/// A scenario character's own rig: its `model` and `bone_map` keys, as paths.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct ModelKey {
    model: PathBuf,
    bone_map: Option<PathBuf>,
}

/// The folder a scenario's relative paths start from: its file's (the working folder for a
/// built-in).
fn scenario_folder(scenario: &Scenario) -> PathBuf {
    if scenario.source_name.starts_with("builtin:") {
        return PathBuf::new();
    }
    Path::new(&scenario.source_name)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// Each character's model key (`None`: no `model`), and the output stem of each distinct
/// model: `character-STEM`, numbered when two models share a stem.
fn model_plan(scenario: &Scenario) -> (Vec<Option<ModelKey>>, BTreeMap<ModelKey, String>) {
    let folder = scenario_folder(scenario);
    let keys: Vec<Option<ModelKey>> = scenario
        .file
        .characters
        .get_ref()
        .iter()
        .map(|c| {
            c.model.as_ref().map(|m| ModelKey {
                model: folder.join(m.get_ref()),
                bone_map: c.bone_map.as_ref().map(|b| folder.join(b.get_ref())),
            })
        })
        .collect();
    let mut stems: BTreeMap<ModelKey, String> = BTreeMap::new();
    let mut taken: Vec<String> = vec!["character".into()];
    for key in keys.iter().flatten() {
        if stems.contains_key(key) {
            continue;
        }
        let stem = key
            .model
            .file_stem()
            .map(|s| crate::file_safe(&s.to_string_lossy()))
            .unwrap_or_default();
        let mut name = format!("character-{stem}");
        let mut k = 2;
        while taken.contains(&name) {
            name = format!("character-{stem}-{k}");
            k += 1;
        }
        taken.push(name.clone());
        stems.insert(key.clone(), name);
    }
    (keys, stems)
}

/// The rig of each character of `scenario`: its own `model`, else `--character`, else none.
/// Each file is read once; errors name the scenario and the character's key.
pub fn rigs_for(
    scenario: &Scenario,
    options: &RunOptions,
) -> Result<Vec<Option<Arc<CharacterRig>>>, OutputError> {
    let (keys, stems) = model_plan(scenario);
    let mut loaded: BTreeMap<ModelKey, Arc<CharacterRig>> = BTreeMap::new();
    let mut out = Vec::with_capacity(keys.len());
    for (i, key) in keys.iter().enumerate() {
        let rig = match key {
            None => options.character.clone(),
            Some(key) => {
                if !loaded.contains_key(key) {
                    let stem = stems.get(key).map_or("character", String::as_str);
                    let rig = CharacterRig::load_as(&key.model, key.bone_map.as_deref(), stem)
                        .map_err(|e| {
                            OutputError::usage(format!(
                                "{}: characters[{i}].model: {e}",
                                scenario.source_name
                            ))
                        })?;
                    loaded.insert(key.clone(), Arc::new(rig));
                }
                loaded.get(key).cloned()
            }
        };
        out.push(rig);
    }
    Ok(out)
}

/// The files the rigs of a run write, for the animated characters `animated` (the first
/// ones, by name): each rig's glTF and each character's BVH. Paths only: nothing is read.
pub fn output_files(scenario: &Scenario, options: &RunOptions, animated: &[String]) -> Vec<String> {
    let (keys, stems) = model_plan(scenario);
    let mut gltf: Vec<String> = Vec::new();
    let mut with_rig: Vec<&str> = Vec::new();
    for (i, name) in animated.iter().enumerate() {
        let file = match keys.get(i).cloned().flatten() {
            Some(key) => {
                let stem = stems.get(&key).map_or("character", String::as_str);
                Some(gltf_file(&key.model, stem))
            }
            None => options.character.as_ref().map(|c| c.gltf_file.clone()),
        };
        if let Some(file) = file {
            with_rig.push(name);
            gltf.extend(file);
        }
    }
    gltf.sort();
    gltf.dedup();
    gltf.extend(bvh_file_names(&with_rig));
    gltf
}

/// `scenario` with each character's leg rest length, hip half width and foot length those
/// of its rig (`rigs`, by character), where the scenario does not set them.
pub fn sized(scenario: &Scenario, rigs: &[Option<Arc<CharacterRig>>]) -> Scenario {
    let mut out = scenario.clone();
    for (c, rig) in out.file.characters.get_mut().iter_mut().zip(rigs) {
        let Some(rig) = rig else { continue };
        let m = rig.retargeter.measure();
        let set = |key: &mut Option<toml::Spanned<f64>>, value: f64| {
            if key.is_none() {
                *key = Some(toml::Spanned::new(0..0, value));
            }
        };
        set(&mut c.leg_rest_length_m, m.leg_rest_length_m());
        set(&mut c.hip_half_width_m, m.hip_half_width_m());
        set(&mut c.foot_length_m, m.foot_length_m());
    }
    out
}

/// The names of the BVH files of the rigs, one per character on a rig.
pub fn bvh_file_names(names: &[&str]) -> Vec<String> {
    crate::export::bvh_file_names(names)
        .into_iter()
        .map(|f| f.replacen("animation-", "character-", 1))
        .collect()
}

/// One character on a rig, and its frames so far.
struct Recorded {
    id: usize,
    name: String,
    rig: Arc<CharacterRig>,
    frames: Vec<CharacterFrame>,
}

/// Keeps the frames of the animated characters that have a rig while the run goes.
pub(crate) struct CharacterRecorder {
    characters: Vec<Recorded>,
}

impl CharacterRecorder {
    /// Records each `(id, name)` of `characters` whose rig (same order) is `Some`.
    pub(crate) fn new(
        characters: &[(usize, String)],
        rigs: &[Option<Arc<CharacterRig>>],
    ) -> Option<Self> {
        let characters: Vec<Recorded> = characters
            .iter()
            .zip(rigs)
            .filter_map(|((id, name), rig)| {
                rig.as_ref().map(|rig| Recorded {
                    id: *id,
                    name: name.clone(),
                    rig: rig.clone(),
                    frames: Vec::new(),
                })
            })
            .collect();
        (!characters.is_empty()).then_some(Self { characters })
    }

    /// Called with the world at every recorded frame.
    pub(crate) fn on_frame(&mut self, world: &World) {
        for c in &mut self.characters {
            if let Some(f) = world.frame(c.id) {
                // A repeated time (the runner's last frame) adds nothing.
                if c.frames.last().is_none_or(|l| l.time_s < f.time_s) {
                    c.frames.push(f);
                }
            }
        }
    }

    /// Retargets every character's frames and writes the rigs' files under `prefix`.
    pub(crate) fn finish(
        self,
        staged: &StagedDir,
        prefix: &str,
        fps: f64,
        terrain: &footwork_core::Terrain,
    ) -> Result<(), OutputError> {
        let style = PoseStyle::default();
        let mut clips: Vec<RigClip> = Vec::with_capacity(self.characters.len());
        for c in &self.characters {
            let target = &c.rig.retargeter;
            let fail = |t: f64, e: &dyn std::fmt::Display| {
                OutputError::Failed(format!("character {}: frame at {t} s: {e}", c.name))
            };
            // The frames in time order through one history: the same pose as the mannequin's
            // exports (the walk-run blend and the lift-off carried from frame to frame).
            let mut history = PoseHistory::new();
            let mut poses = Vec::with_capacity(c.frames.len());
            for f in &c.frames {
                let mut pose = history
                    .pose(target.proxy_skeleton(), f, &style)
                    .map_err(|e| fail(f.time_s, &e))?;
                footwork_anim::keep_above_terrain(target.proxy_skeleton(), terrain, &mut pose);
                let rig_pose = target.pose(&pose).map_err(|e| fail(f.time_s, &e))?;
                poses.push((f.time_s, rig_pose));
            }
            clips.push(RigClip::resampled(&c.name, &poses, fps));
        }
        // One glTF per rig, with the clips of its characters in their order.
        let mut done: Vec<&str> = Vec::new();
        for c in &self.characters {
            let Some(file) = c.rig.gltf_file_name() else {
                continue;
            };
            if done.contains(&file) {
                continue;
            }
            done.push(file);
            let mine: Vec<RigClip> = self
                .characters
                .iter()
                .zip(&clips)
                .filter(|(o, _)| Arc::ptr_eq(&o.rig, &c.rig))
                .map(|(_, clip)| clip.clone())
                .collect();
            let target = &c.rig.retargeter;
            let bytes = write_rig_gltf(
                target.rig(),
                &mine,
                &target.driven_bones(),
                target.hips_bone(),
            )
            .map_err(|e| {
                OutputError::Failed(format!("character `{}`: {e}", c.rig.path.display()))
            })?;
            staged.write(&format!("{prefix}{file}"), bytes)?;
        }
        let names: Vec<&str> = self.characters.iter().map(|c| c.name.as_str()).collect();
        for ((c, clip), file) in self
            .characters
            .iter()
            .zip(&clips)
            .zip(bvh_file_names(&names))
        {
            let target = &c.rig.retargeter;
            let text = rig_bvh(target.rig(), clip, target.hips_bone())
                .map_err(|e| OutputError::Failed(format!("character {}: {e}", c.name)))?;
            staged.write(&format!("{prefix}{file}"), text.into_bytes())?;
        }
        Ok(())
    }
}
