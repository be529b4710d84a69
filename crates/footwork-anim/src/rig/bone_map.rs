//! Which bone of a rig plays which footwork joint: found from the bone names of the common
//! conventions, from VRM's humanoid list, or given by a bone map file (TOML).
//!
//! A bone map file is one table, `[bones]`, of footwork joint = "the rig's bone name":
//!
//! ```toml
//! [bones]
//! Hips = "pelvis"
//! LeftUpLeg = "thigh_l"
//! LeftFoot = "foot_l"
//! ```
//!
//! The joints it names override what the names give; the others are still found by name.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::{Rig, RigError};

/// One joint of footwork's humanoid, the joint a rig bone can be mapped to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FootworkJoint {
    /// Its name (footwork's skeleton and the bone map's keys).
    pub name: &'static str,
    /// The footwork joint above it (`None` for `Hips`).
    pub parent: Option<&'static str>,
    /// Whether a rig must have it. An optional joint left unmapped (a rig without a chest,
    /// neck or clavicle bone) is spanned by its neighbours.
    pub required: bool,
}

const fn joint(name: &'static str, parent: Option<&'static str>, required: bool) -> FootworkJoint {
    FootworkJoint {
        name,
        parent,
        required,
    }
}

/// Footwork's humanoid joints, parents first (the bone map's keys).
pub const FOOTWORK_JOINTS: [FootworkJoint; 21] = [
    joint("Hips", None, true),
    joint("Spine", Some("Hips"), true),
    joint("Chest", Some("Spine"), false),
    joint("Neck", Some("Chest"), false),
    joint("Head", Some("Neck"), true),
    joint("LeftUpLeg", Some("Hips"), true),
    joint("LeftLeg", Some("LeftUpLeg"), true),
    joint("LeftFoot", Some("LeftLeg"), true),
    joint("LeftToeBase", Some("LeftFoot"), true),
    joint("RightUpLeg", Some("Hips"), true),
    joint("RightLeg", Some("RightUpLeg"), true),
    joint("RightFoot", Some("RightLeg"), true),
    joint("RightToeBase", Some("RightFoot"), true),
    joint("LeftShoulder", Some("Chest"), false),
    joint("LeftArm", Some("LeftShoulder"), true),
    joint("LeftForeArm", Some("LeftArm"), true),
    joint("LeftHand", Some("LeftForeArm"), true),
    joint("RightShoulder", Some("Chest"), false),
    joint("RightArm", Some("RightShoulder"), true),
    joint("RightForeArm", Some("RightArm"), true),
    joint("RightHand", Some("RightForeArm"), true),
];

/// Index of a footwork joint in [`FOOTWORK_JOINTS`].
pub(crate) fn joint_index(name: &str) -> Option<usize> {
    FOOTWORK_JOINTS.iter().position(|j| j.name == name)
}

/// A naming convention of humanoid rigs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// Mixamo (`mixamorig:Hips`, `mixamorig:LeftUpLeg`), the CMU mocap BVH names
    /// (`LowerBack`, `LeftUpLeg`) and footwork's own: one family of names.
    Mixamo,
    /// Blender's Rigify and its human meta-rig (`spine`, `thigh.L`, `shin.L`, `DEF-` prefixes).
    Rigify,
    /// The Unreal Engine mannequin (`pelvis`, `thigh_l`, `calf_l`, `ball_l`).
    Unreal,
    /// VRM's humanoid extension (`VRM` 0.x or `VRMC_vrm` 1.0): the file names the bones.
    Vrm,
}

impl Convention {
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Mixamo => "Mixamo / CMU / footwork",
            Convention::Rigify => "Blender Rigify / meta-rig",
            Convention::Unreal => "Unreal mannequin",
            Convention::Vrm => "VRM humanoid",
        }
    }

    /// The candidate bone names of a footwork joint in this convention, best first (compared
    /// without case, after the bone's name prefix is removed; see [`normalise`]).
    fn candidates(self, joint: &str) -> Vec<String> {
        let (side, base) = if let Some(b) = joint.strip_prefix("Left") {
            (Some(true), b)
        } else if let Some(b) = joint.strip_prefix("Right") {
            (Some(false), b)
        } else {
            (None, joint)
        };
        let names: &[&str] = match (self, base) {
            (Convention::Mixamo, "Hips") => &["Hips"],
            (Convention::Mixamo, "Spine") => &["LowerBack", "Spine"],
            (Convention::Mixamo, "Chest") => &["Chest", "Spine2", "Spine1"],
            (Convention::Mixamo, "Neck") => &["Neck"],
            (Convention::Mixamo, "Head") => &["Head"],
            (Convention::Mixamo, b) => {
                return vec![format!("{}{b}", side_word(side, "Left", "Right"))]
            }
            (Convention::Rigify, "Hips") => &["spine"],
            (Convention::Rigify, "Spine") => &["spine.001"],
            (Convention::Rigify, "Chest") => &["spine.003", "spine.002"],
            (Convention::Rigify, "Neck") => &["spine.004"],
            (Convention::Rigify, "Head") => &["spine.006", "spine.005"],
            (Convention::Rigify, b) => {
                let stem = match b {
                    "UpLeg" => "thigh",
                    "Leg" => "shin",
                    "Foot" => "foot",
                    "ToeBase" => "toe",
                    "Shoulder" => "shoulder",
                    "Arm" => "upper_arm",
                    "ForeArm" => "forearm",
                    _ => "hand",
                };
                return vec![format!("{stem}.{}", side_word(side, "L", "R"))];
            }
            (Convention::Unreal, "Hips") => &["pelvis"],
            (Convention::Unreal, "Spine") => &["spine_01"],
            (Convention::Unreal, "Chest") => &["spine_05", "spine_04", "spine_03", "spine_02"],
            (Convention::Unreal, "Neck") => &["neck_01"],
            (Convention::Unreal, "Head") => &["head"],
            (Convention::Unreal, b) => {
                let stem = match b {
                    "UpLeg" => "thigh",
                    "Leg" => "calf",
                    "Foot" => "foot",
                    "ToeBase" => "ball",
                    "Shoulder" => "clavicle",
                    "Arm" => "upperarm",
                    "ForeArm" => "lowerarm",
                    _ => "hand",
                };
                return vec![format!("{stem}_{}", side_word(side, "l", "r"))];
            }
            (Convention::Vrm, "Hips") => &["hips"],
            (Convention::Vrm, "Spine") => &["spine"],
            (Convention::Vrm, "Chest") => &["upperChest", "chest"],
            (Convention::Vrm, "Neck") => &["neck"],
            (Convention::Vrm, "Head") => &["head"],
            (Convention::Vrm, b) => {
                let stem = match b {
                    "UpLeg" => "UpperLeg",
                    "Leg" => "LowerLeg",
                    "Foot" => "Foot",
                    "ToeBase" => "Toes",
                    "Shoulder" => "Shoulder",
                    "Arm" => "UpperArm",
                    "ForeArm" => "LowerArm",
                    _ => "Hand",
                };
                return vec![format!("{}{stem}", side_word(side, "left", "right"))];
            }
        };
        names.iter().map(|s| s.to_string()).collect()
    }
}

fn side_word(side: Option<bool>, left: &'static str, right: &'static str) -> &'static str {
    match side {
        Some(true) => left,
        Some(false) => right,
        None => "",
    }
}

/// A bone name as compared with a convention's: the part after the last `:` (Mixamo's
/// `mixamorig:` and its numbered variants, FBX namespaces), without a `mixamorig_` prefix
/// (as some converters write the namespace) or Rigify's `DEF-`, lower case.
pub fn normalise(name: &str) -> String {
    let tail = name.rsplit(':').next().unwrap_or(name);
    let tail = tail.strip_prefix("DEF-").unwrap_or(tail);
    let tail = match tail.strip_prefix("mixamorig") {
        Some(rest) => {
            let rest = rest.trim_start_matches(|c: char| c.is_ascii_digit());
            rest.strip_prefix('_').unwrap_or(tail)
        }
        None => tail,
    };
    tail.to_ascii_lowercase()
}

/// footwork joint -> rig bone, for every joint of [`FOOTWORK_JOINTS`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BoneMap {
    /// The naming convention the bones were found by (`None`: all from a bone map file).
    pub convention: Option<Convention>,
    bones: [Option<usize>; FOOTWORK_JOINTS.len()],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoneMapToml {
    bones: BTreeMap<String, String>,
}

impl BoneMap {
    /// The rig bone of footwork joint `joint` (a [`FOOTWORK_JOINTS`] name), if mapped.
    pub fn bone(&self, joint: &str) -> Option<usize> {
        joint_index(joint).and_then(|i| self.bones[i])
    }

    /// The rig bone of each joint of [`FOOTWORK_JOINTS`], in its order.
    pub fn bones(&self) -> &[Option<usize>; FOOTWORK_JOINTS.len()] {
        &self.bones
    }

    /// Finds the humanoid bones of `rig` by name (or its VRM list): the convention that maps
    /// every required joint, or [`RigError::MissingBones`] naming the closest convention and
    /// what it lacks.
    pub fn detect(rig: &Rig) -> Result<BoneMap, RigError> {
        Self::resolve(rig, None)
    }

    /// A bone map from a bone map file's text (see the module's documentation) for `rig`:
    /// the joints it names, the others found by name.
    pub fn from_toml_str(rig: &Rig, text: &str) -> Result<BoneMap, RigError> {
        Self::resolve(rig, Some(text))
    }

    fn resolve(rig: &Rig, toml_text: Option<&str>) -> Result<BoneMap, RigError> {
        let mut given = [None; FOOTWORK_JOINTS.len()];
        if let Some(text) = toml_text {
            let file: BoneMapToml = toml::from_str(text)
                .map_err(|e| RigError::BoneMap(format!("{e}").trim_end().replace('\n', " ")))?;
            for (joint, bone) in &file.bones {
                let j = joint_index(joint).ok_or_else(|| {
                    RigError::BoneMap(format!(
                        "unknown footwork joint {joint:?} in [bones]; allowed: {}",
                        FOOTWORK_JOINTS.map(|j| j.name).join(", ")
                    ))
                })?;
                let b = rig.index_of(bone).ok_or_else(|| {
                    RigError::BoneMap(format!(
                        "{joint} = {bone:?}: the rig has no bone of that name"
                    ))
                })?;
                given[j] = Some(b);
            }
        }
        // The convention that maps the most required joints (ties: the first listed).
        let mut best: Option<(Convention, [Option<usize>; FOOTWORK_JOINTS.len()], usize)> = None;
        for convention in [
            Convention::Vrm,
            Convention::Mixamo,
            Convention::Rigify,
            Convention::Unreal,
        ] {
            let mut found = given;
            for (j, fj) in FOOTWORK_JOINTS.iter().enumerate() {
                if found[j].is_none() {
                    found[j] = find_bone(rig, convention, fj.name);
                }
            }
            let count = FOOTWORK_JOINTS
                .iter()
                .zip(&found)
                .filter(|(fj, b)| fj.required && b.is_some())
                .count();
            if best.as_ref().is_none_or(|b| count > b.2) {
                best = Some((convention, found, count));
            }
        }
        let (convention, bones, _) = best.unwrap_or((Convention::Mixamo, given, 0));
        let missing: Vec<&'static str> = FOOTWORK_JOINTS
            .iter()
            .zip(&bones)
            .filter(|(fj, b)| fj.required && b.is_none())
            .map(|(fj, _)| fj.name)
            .collect();
        let by_names = given
            .iter()
            .zip(&bones)
            .any(|(g, b)| g.is_none() && b.is_some());
        let convention = by_names.then_some(convention);
        if !missing.is_empty() {
            return Err(RigError::MissingBones {
                convention: Some(convention.unwrap_or(Convention::Mixamo).name())
                    .filter(|_| toml_text.is_none() || by_names),
                missing,
            });
        }
        let map = BoneMap { convention, bones };
        map.check_tree(rig)?;
        Ok(map)
    }

    /// Each mapped bone must be a descendant of its footwork parent's bone, and no bone may
    /// play two joints.
    fn check_tree(&self, rig: &Rig) -> Result<(), RigError> {
        let bones = rig.bones();
        for (j, fj) in FOOTWORK_JOINTS.iter().enumerate() {
            let Some(b) = self.bones[j] else { continue };
            if let Some(other) = (0..j).find(|&k| self.bones[k] == Some(b)) {
                return Err(RigError::BoneMap(format!(
                    "bone {:?} is mapped to both {} and {}",
                    bones[b].name, FOOTWORK_JOINTS[other].name, fj.name
                )));
            }
            // The nearest mapped footwork ancestor.
            let mut up = fj.parent;
            let mut ancestor = None;
            while let Some(p) = up {
                let pi = joint_index(p).unwrap_or(0);
                if let Some(pb) = self.bones[pi] {
                    ancestor = Some((pi, pb));
                    break;
                }
                up = FOOTWORK_JOINTS[pi].parent;
            }
            if let Some((pi, pb)) = ancestor {
                let mut k = bones[b].parent;
                let mut below = false;
                while let Some(i) = k {
                    if i == pb {
                        below = true;
                        break;
                    }
                    k = bones[i].parent;
                }
                if !below {
                    return Err(RigError::NotHumanoid(format!(
                        "{} ({:?}) is not below {} ({:?}) in the rig's hierarchy",
                        fj.name, bones[b].name, FOOTWORK_JOINTS[pi].name, bones[pb].name
                    )));
                }
            }
        }
        Ok(())
    }
}

/// The rig's bone for footwork joint `joint` in `convention`.
fn find_bone(rig: &Rig, convention: Convention, joint: &str) -> Option<usize> {
    let candidates = convention.candidates(joint);
    if convention == Convention::Vrm {
        return candidates.iter().find_map(|c| {
            rig.vrm_humanoid()
                .iter()
                .find(|(name, _)| name == c)
                .map(|&(_, b)| b)
        });
    }
    candidates.iter().find_map(|c| {
        let c = c.to_ascii_lowercase();
        rig.bones().iter().position(|b| normalise(&b.name) == c)
    })
}

#[cfg(test)]
mod tests {
    use super::normalise;

    #[test]
    fn names_are_compared_without_namespaces_and_prefixes() {
        for (name, plain) in [
            ("mixamorig:LeftUpLeg", "leftupleg"),
            ("mixamorig1:LeftUpLeg", "leftupleg"),
            ("mixamorig_LeftUpLeg", "leftupleg"),
            ("mixamorig12_Hips", "hips"),
            ("Character1:Ns:Hips", "hips"),
            ("DEF-thigh.L", "thigh.l"),
            ("thigh_l", "thigh_l"),
            ("mixamorigHips", "mixamorighips"),
        ] {
            assert_eq!(normalise(name), plain, "{name}");
        }
    }
}
