//! Reading a rig from a BVH file's `HIERARCHY`: joint names, offsets and end sites (the
//! motion, if any, is not read). A BVH's rest pose has every rotation at the identity, so a
//! joint's offset is its rest translation in scene axes.

use glam::{DQuat, DVec3};

use super::similarity::{Similarity, MAX_TRANSLATION};
use super::{Rig, RigBone, RigError, RigSource, MAX_RIG_BONES};

/// Largest number of channels a BVH joint may declare (6: three positions, three rotations;
/// some files add scale channels).
const MAX_CHANNELS: usize = 9;

/// Tokens with their line numbers.
struct Tokens<'a> {
    words: Vec<(&'a str, usize)>,
    at: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        let mut words = Vec::new();
        for (line, l) in text.lines().enumerate() {
            if l.trim_start().starts_with("MOTION") {
                break;
            }
            words.extend(l.split_whitespace().map(|w| (w, line + 1)));
        }
        Self { words, at: 0 }
    }

    fn line(&self) -> usize {
        self.words
            .get(self.at.min(self.words.len().saturating_sub(1)))
            .map_or(1, |w| w.1)
    }

    fn next(&mut self, what: &str) -> Result<&'a str, RigError> {
        let w = self
            .words
            .get(self.at)
            .ok_or_else(|| RigError::Malformed(format!("BVH ends where {what} was expected")))?;
        self.at += 1;
        Ok(w.0)
    }

    fn expect(&mut self, word: &str) -> Result<(), RigError> {
        let line = self.line();
        let w = self.next(word)?;
        if w == word {
            Ok(())
        } else {
            Err(RigError::Malformed(format!(
                "BVH line {line}: expected `{word}`, found `{w}`"
            )))
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, RigError> {
        let line = self.line();
        let w = self.next(what)?;
        match w.parse::<f64>() {
            Ok(v) if v.is_finite() && v.abs() <= MAX_TRANSLATION => Ok(v),
            _ => Err(RigError::Malformed(format!(
                "BVH line {line}: {what} `{w}` must be a finite number within 1e6"
            ))),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<DVec3, RigError> {
        Ok(DVec3::new(
            self.number(what)?,
            self.number(what)?,
            self.number(what)?,
        ))
    }
}

/// Reads the joints of a BVH hierarchy.
pub(crate) fn read_bvh(text: &str) -> Result<Rig, RigError> {
    let mut t = Tokens::new(text);
    t.expect("HIERARCHY")?;
    let mut bones: Vec<RigBone> = Vec::new();
    // Open joints (bone index) and whether the open brace is an end site's.
    let mut open: Vec<Option<usize>> = Vec::new();
    let mut roots = 0usize;
    loop {
        let line = t.line();
        let Ok(word) = t.next("a joint") else {
            break;
        };
        match word {
            "ROOT" | "JOINT" => {
                if (word == "ROOT") != open.is_empty() {
                    return Err(RigError::Malformed(format!(
                        "BVH line {line}: `{word}` {}",
                        if word == "ROOT" {
                            "inside a joint"
                        } else {
                            "outside ROOT"
                        }
                    )));
                }
                if word == "ROOT" {
                    roots += 1;
                }
                let name = t.next("a joint name")?.to_string();
                t.expect("{")?;
                t.expect("OFFSET")?;
                let offset = t.vec3("OFFSET")?;
                t.expect("CHANNELS")?;
                let cline = t.line();
                let count = t.next("a channel count")?;
                let count: usize = count
                    .parse()
                    .ok()
                    .filter(|&c| c <= MAX_CHANNELS)
                    .ok_or_else(|| {
                        RigError::Malformed(format!(
                            "BVH line {cline}: channel count `{count}` must be 0 to {MAX_CHANNELS}"
                        ))
                    })?;
                for _ in 0..count {
                    t.next("a channel name")?;
                }
                if bones.len() >= MAX_RIG_BONES {
                    return Err(RigError::TooManyBones(bones.len() + 1));
                }
                let parent = open.last().copied().flatten();
                bones.push(RigBone {
                    name,
                    parent,
                    rest_local: Similarity {
                        translation: offset,
                        rotation: DQuat::IDENTITY,
                        scale: 1.0,
                    },
                    node_parent: Similarity::IDENTITY,
                    node: None,
                    end_site: None,
                });
                open.push(Some(bones.len() - 1));
            }
            "End" => {
                let Some(&Some(owner)) = open.last() else {
                    return Err(RigError::Malformed(format!(
                        "BVH line {line}: `End Site` outside a joint"
                    )));
                };
                t.expect("Site")?;
                t.expect("{")?;
                t.expect("OFFSET")?;
                bones[owner].end_site = Some(t.vec3("OFFSET")?);
                t.expect("}")?;
            }
            "}" => {
                if open.pop().is_none() {
                    return Err(RigError::Malformed(format!(
                        "BVH line {line}: `}}` closes nothing"
                    )));
                }
            }
            other => {
                return Err(RigError::Malformed(format!(
                    "BVH line {line}: unexpected `{other}`"
                )))
            }
        }
    }
    if !open.is_empty() {
        return Err(RigError::Malformed(
            "BVH hierarchy ends with a joint left open (missing `}`)".into(),
        ));
    }
    if roots > 1 {
        return Err(RigError::Malformed(format!(
            "BVH has {roots} ROOT joints: allowed 1"
        )));
    }
    Rig::new(bones, Vec::new(), Vec::new(), RigSource::Bvh)
}

impl Rig {
    /// Reads a rig from BVH text (its `HIERARCHY`; the `MOTION` is ignored).
    pub fn from_bvh(text: &str) -> Result<Rig, RigError> {
        read_bvh(text)
    }
}
