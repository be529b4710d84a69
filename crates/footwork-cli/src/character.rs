//! `--character FILE [--bone-map FILE]`: the run's motion on the user's own rig.
//!
//! The rig (`.glb`, `.gltf` with embedded buffers, or `.bvh`) and the bone map are read and
//! checked before the run, so that a bad file writes nothing. The scenario's characters are
//! sized from the rig (leg rest length, hip half width, foot length) where the scenario does
//! not set those keys. While the run goes, the animated characters' frames are kept; at the
//! end each is posed on the rig's proxy skeleton, retargeted, resampled to `--fps` and
//! written: `character.glb` (or `character.gltf`, as the rig came) is the user's file with
//! one animation per animated character added, and `character-NAME.bvh` the rig's skeleton
//! playing each character's motion.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use footwork_anim::rig::{rig_bvh, write_rig_gltf, BoneMap, Retargeter, Rig, RigClip, RigSource};
use footwork_anim::{pose_from_frame, PoseStyle};
use footwork_core::{CharacterFrame, World};
use footwork_scenes::Scenario;

use crate::output::StagedDir;
use crate::CliError;

/// A user's rig, read, mapped and measured.
#[derive(Debug, Clone)]
pub struct CharacterRig {
    /// The rig file, as given.
    pub path: PathBuf,
    /// The rig and how footwork drives it.
    pub retargeter: Retargeter,
}

impl CharacterRig {
    /// Reads the rig at `path` (by its extension: `.glb`, `.gltf`, `.bvh`) and the bone map at
    /// `bone_map`, or finds the humanoid bones by name. Every error names the file.
    pub fn load(path: &Path, bone_map: Option<&Path>) -> Result<Self, CliError> {
        let bytes =
            std::fs::read(path).map_err(|e| CliError::io(path, "cannot read character", e))?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let bad = |e: footwork_anim::rig::RigError| {
            CliError::usage(format!("character `{}`: {e}", path.display()))
        };
        let rig = match ext.as_str() {
            "glb" | "vrm" => Rig::from_glb(&bytes),
            "gltf" => {
                // External buffers and images: files beside the .gltf (or below it), by name.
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
                return Err(CliError::usage(format!(
                    "--character `{}`: allowed a .glb, .gltf or .bvh file",
                    path.display()
                )))
            }
        }
        .map_err(bad)?;
        let map = match bone_map {
            Some(m) => {
                let text = std::fs::read_to_string(m)
                    .map_err(|e| CliError::io(m, "cannot read bone map", e))?;
                BoneMap::from_toml_str(&rig, &text).map_err(|e| {
                    CliError::usage(format!(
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
        })
    }

    /// The name of the glTF file written: `character.glb`, or `character.gltf` for a rig
    /// read from a `.gltf`; `None` for a BVH rig (it has no mesh to carry).
    pub fn gltf_file_name(&self) -> Option<&'static str> {
        match self.retargeter.rig().source() {
            RigSource::Gltf(doc) => Some(match doc.container {
                footwork_anim::rig::Container::Glb => "character.glb",
                footwork_anim::rig::Container::Gltf => "character.gltf",
            }),
            RigSource::Bvh => None,
        }
    }

    /// `scenario` with each character's leg rest length, hip half width and foot length
    /// those of the rig, where the scenario does not set them.
    pub fn sized(&self, scenario: &Scenario) -> Scenario {
        let m = self.retargeter.measure();
        let mut out = scenario.clone();
        for c in out.file.characters.get_mut().iter_mut() {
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
}

/// The names of the BVH files of the rig, one per animated character.
pub fn bvh_file_names(names: &[&str]) -> Vec<String> {
    crate::export::bvh_file_names(names)
        .into_iter()
        .map(|f| f.replacen("animation-", "character-", 1))
        .collect()
}

/// Keeps the animated characters' frames while the run goes.
pub(crate) struct CharacterRecorder {
    rig: Arc<CharacterRig>,
    characters: Vec<(usize, String)>,
    frames: Vec<Vec<CharacterFrame>>,
}

impl CharacterRecorder {
    /// Records `characters` (id, name) for `rig`.
    pub(crate) fn new(rig: Arc<CharacterRig>, characters: Vec<(usize, String)>) -> Self {
        let frames = vec![Vec::new(); characters.len()];
        Self {
            rig,
            characters,
            frames,
        }
    }

    /// Called with the world at every recorded frame.
    pub(crate) fn on_frame(&mut self, world: &World) {
        for (k, (id, _)) in self.characters.iter().enumerate() {
            if let Some(f) = world.frame(*id) {
                // The scene runner calls once per frame; a repeated time adds nothing.
                if self.frames[k].last().is_none_or(|l| l.time_s < f.time_s) {
                    self.frames[k].push(f);
                }
            }
        }
    }

    /// Retargets every character's frames and writes the rig's files under `prefix`.
    pub(crate) fn finish(self, staged: &StagedDir, prefix: &str, fps: f64) -> Result<(), CliError> {
        let target = &self.rig.retargeter;
        let style = PoseStyle::default();
        let mut clips = Vec::with_capacity(self.characters.len());
        for ((_, name), frames) in self.characters.iter().zip(&self.frames) {
            let mut poses = Vec::with_capacity(frames.len());
            for f in frames {
                let pose = pose_from_frame(target.proxy_skeleton(), f, &style).map_err(|e| {
                    CliError::Failed(format!("character {name}: frame at {} s: {e}", f.time_s))
                })?;
                let rig_pose = target.pose(&pose).map_err(|e| {
                    CliError::Failed(format!("character {name}: frame at {} s: {e}", f.time_s))
                })?;
                poses.push((f.time_s, rig_pose));
            }
            clips.push(RigClip::resampled(name, &poses, fps));
        }
        if let Some(file) = self.rig.gltf_file_name() {
            let bytes = write_rig_gltf(
                target.rig(),
                &clips,
                &target.driven_bones(),
                target.hips_bone(),
            )
            .map_err(|e| {
                CliError::Failed(format!("character `{}`: {e}", self.rig.path.display()))
            })?;
            staged.write(&format!("{prefix}{file}"), bytes)?;
        }
        let names: Vec<&str> = self.characters.iter().map(|c| c.1.as_str()).collect();
        for (clip, file) in clips.iter().zip(bvh_file_names(&names)) {
            let text = rig_bvh(target.rig(), clip, target.hips_bone());
            staged.write(&format!("{prefix}{file}"), text.into_bytes())?;
        }
        Ok(())
    }
}
