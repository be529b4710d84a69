//! A minimal BVH reader written from the format's description, sharing no code with the
//! crate's writer, so the tests can check what the writer produced. It reads HIERARCHY
//! (ROOT / JOINT / End Site blocks, OFFSET, CHANNELS) and MOTION (`Frames:`, `Frame Time:`,
//! the channel values), and returns a [`BvhReadError`] for anything else: it never panics,
//! whatever the input (tests/bvh_reader_fuzz.rs).
//!
//! Accepted: one root; joints with at most one CHANNELS line of at most 6 known channel
//! names; End Sites with an OFFSET only; finite numbers; a non-negative integer frame count
//! whose values fill the rest of the text exactly.

use std::fmt;

/// 3x3 matrix, rows.
pub type M3 = [[f64; 3]; 3];

/// A joint of the hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name after ROOT / JOINT.
    pub name: String,
    /// Index of the parent joint (None for the root); parents come before children.
    pub parent: Option<usize>,
    /// OFFSET from the parent.
    pub offset: [f64; 3],
    /// Channel names in listed order.
    pub channels: Vec<Channel>,
}

/// A known BVH channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Translation along an axis (0 = X, 1 = Y, 2 = Z).
    Position(usize),
    /// Rotation in degrees about an axis (0 = X, 1 = Y, 2 = Z).
    Rotation(usize),
}

/// A parsed BVH file.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    /// Joints in file order (depth-first).
    pub joints: Vec<Joint>,
    /// `Frame Time:`, s.
    pub frame_time: f64,
    /// One row of channel values per frame, in joint then channel order.
    pub frames: Vec<Vec<f64>>,
}

/// Why a text is not a BVH this reader accepts: the 0-based index of the offending
/// whitespace-separated token and what was wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhReadError {
    /// Index of the token (the number of tokens if the text ended early).
    pub token: usize,
    /// What was expected or wrong.
    pub message: String,
}

impl fmt::Display for BvhReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "BVH token {}: {}", self.token, self.message)
    }
}

impl std::error::Error for BvhReadError {}

/// Largest CHANNELS count accepted (3 positions and 3 rotations).
const MAX_CHANNELS: usize = 6;
/// Largest frame count of a hierarchy without channels (nothing bounds it by the text).
const MAX_FRAMES_WITHOUT_CHANNELS: usize = 1 << 16;

/// Token stream with positions for the errors.
struct Tokens<'a> {
    iter: std::str::SplitWhitespace<'a>,
    index: usize,
}

impl<'a> Tokens<'a> {
    fn err<T>(&self, message: impl Into<String>) -> Result<T, BvhReadError> {
        Err(BvhReadError {
            token: self.index.saturating_sub(1),
            message: message.into(),
        })
    }

    fn next(&mut self) -> Result<&'a str, BvhReadError> {
        match self.iter.next() {
            Some(t) => {
                self.index += 1;
                Ok(t)
            }
            None => Err(BvhReadError {
                token: self.index,
                message: "unexpected end of BVH".to_string(),
            }),
        }
    }

    fn expect(&mut self, word: &str) -> Result<(), BvhReadError> {
        let t = self.next()?;
        if t == word {
            Ok(())
        } else {
            self.err(format!("expected {word:?}, found {t:?}"))
        }
    }

    /// A finite decimal number.
    fn number(&mut self) -> Result<f64, BvhReadError> {
        let t = self.next()?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(v) => self.err(format!("non-finite number {t:?} ({v})")),
            Err(_) => self.err(format!("not a number: {t:?}")),
        }
    }

    /// A non-negative integer (no sign, no fraction, no exponent).
    fn count(&mut self) -> Result<usize, BvhReadError> {
        let t = self.next()?;
        match t.parse::<usize>() {
            Ok(v) if !t.starts_with('+') => Ok(v),
            _ => self.err(format!("not a count: {t:?}")),
        }
    }
}

fn channel(name: &str) -> Option<Channel> {
    Some(match name {
        "Xposition" => Channel::Position(0),
        "Yposition" => Channel::Position(1),
        "Zposition" => Channel::Position(2),
        "Xrotation" => Channel::Rotation(0),
        "Yrotation" => Channel::Rotation(1),
        "Zrotation" => Channel::Rotation(2),
        _ => return None,
    })
}

/// Parses BVH bytes: they must be UTF-8 (see [`parse_bvh`]).
pub fn parse_bvh_bytes(bytes: &[u8]) -> Result<Bvh, BvhReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| BvhReadError {
        token: 0,
        message: format!("not UTF-8: {e}"),
    })?;
    parse_bvh(text)
}

/// An open block of the hierarchy.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Block {
    Joint(usize),
    EndSite { has_offset: bool },
}

/// Parses BVH text: HIERARCHY with ROOT / JOINT / End Site blocks, then MOTION.
pub fn parse_bvh(text: &str) -> Result<Bvh, BvhReadError> {
    let mut tokens = Tokens {
        iter: text.split_whitespace(),
        index: 0,
    };
    tokens.expect("HIERARCHY")?;
    let mut joints: Vec<Joint> = Vec::new();
    let mut has_offset: Vec<bool> = Vec::new();
    let mut stack: Vec<Block> = Vec::new();
    loop {
        let t = tokens.next()?;
        match t {
            "ROOT" | "JOINT" => {
                let parent = match stack.last() {
                    None => None,
                    Some(Block::Joint(j)) => Some(*j),
                    Some(Block::EndSite { .. }) => {
                        return tokens.err("a joint inside an End Site");
                    }
                };
                if t == "ROOT" && (parent.is_some() || !joints.is_empty()) {
                    return tokens.err("ROOT must be the first and only top-level joint");
                }
                if t == "JOINT" && parent.is_none() {
                    return tokens.err("JOINT outside the root");
                }
                let name = tokens.next()?.to_string();
                if name == "{" || name == "}" {
                    return tokens.err("a joint needs a name");
                }
                tokens.expect("{")?;
                joints.push(Joint {
                    name,
                    parent,
                    offset: [0.0; 3],
                    channels: Vec::new(),
                });
                has_offset.push(false);
                stack.push(Block::Joint(joints.len() - 1));
            }
            "End" => {
                if !matches!(stack.last(), Some(Block::Joint(_))) {
                    return tokens.err("End Site outside a joint");
                }
                tokens.expect("Site")?;
                tokens.expect("{")?;
                stack.push(Block::EndSite { has_offset: false });
            }
            "OFFSET" => {
                let o = [tokens.number()?, tokens.number()?, tokens.number()?];
                match stack.last_mut() {
                    Some(Block::Joint(j)) if !has_offset[*j] => {
                        joints[*j].offset = o;
                        has_offset[*j] = true;
                    }
                    Some(Block::EndSite { has_offset }) if !*has_offset => *has_offset = true,
                    Some(_) => return tokens.err("a second OFFSET in one block"),
                    None => return tokens.err("OFFSET outside a block"),
                }
            }
            "CHANNELS" => {
                let j = match stack.last() {
                    Some(Block::Joint(j)) => *j,
                    _ => return tokens.err("CHANNELS outside a joint"),
                };
                let n = tokens.count()?;
                if n > MAX_CHANNELS {
                    return tokens.err(format!("{n} channels, at most {MAX_CHANNELS}"));
                }
                if !joints[j].channels.is_empty() {
                    return tokens.err("a second CHANNELS line in one joint");
                }
                for _ in 0..n {
                    let name = tokens.next()?;
                    match channel(name) {
                        Some(c) if !joints[j].channels.contains(&c) => joints[j].channels.push(c),
                        Some(_) => return tokens.err(format!("channel {name} listed twice")),
                        None => return tokens.err(format!("unknown channel {name:?}")),
                    }
                }
            }
            "}" => match stack.pop() {
                Some(Block::Joint(j)) if !has_offset[j] => {
                    return tokens.err("a joint without an OFFSET");
                }
                Some(Block::EndSite { has_offset: false }) => {
                    return tokens.err("an End Site without an OFFSET");
                }
                Some(_) => {}
                None => return tokens.err("unbalanced '}'"),
            },
            "MOTION" => break,
            other => return tokens.err(format!("unexpected token {other:?}")),
        }
    }
    if !stack.is_empty() {
        return tokens.err("MOTION before the hierarchy's braces are closed");
    }
    if joints.is_empty() {
        return tokens.err("no ROOT before MOTION");
    }
    tokens.expect("Frames:")?;
    let count = tokens.count()?;
    tokens.expect("Frame")?;
    tokens.expect("Time:")?;
    let frame_time = tokens.number()?;
    if frame_time <= 0.0 {
        return tokens.err(format!("frame time {frame_time} must be > 0"));
    }
    let per_frame: usize = joints.iter().map(|j| j.channels.len()).sum();
    // Read every remaining value, then check they fill the frames exactly: a huge frame
    // count costs nothing before it is found wrong.
    let mut values = Vec::new();
    while let Some(t) = tokens.iter.next() {
        tokens.index += 1;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => values.push(v),
            Ok(_) => return tokens.err(format!("non-finite channel value {t:?}")),
            Err(_) => return tokens.err(format!("not a number: {t:?}")),
        }
    }
    if count.checked_mul(per_frame) != Some(values.len()) {
        return Err(BvhReadError {
            token: tokens.index,
            message: format!(
                "{} values for {count} frames of {per_frame} channels",
                values.len()
            ),
        });
    }
    if per_frame == 0 && count > MAX_FRAMES_WITHOUT_CHANNELS {
        return Err(BvhReadError {
            token: tokens.index,
            message: format!(
                "{count} frames without channels: at most {MAX_FRAMES_WITHOUT_CHANNELS}"
            ),
        });
    }
    let frames = if per_frame == 0 {
        vec![Vec::new(); count]
    } else {
        values.chunks(per_frame).map(<[f64]>::to_vec).collect()
    };
    Ok(Bvh {
        joints,
        frame_time,
        frames,
    })
}

fn mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// `a v`.
pub fn apply(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// Rotation by `deg` degrees about axis 0 (X), 1 (Y) or 2 (Z), right-handed.
fn axis_rotation(axis: usize, deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    match axis {
        0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
    }
}

/// World position and rotation of every joint at one frame of `bvh` (`values` is one of its
/// frames; a shorter row reads missing values as 0): each joint's local transform is its
/// OFFSET (plus position channels) and its rotation channels multiplied in listed order.
pub fn forward_kinematics(bvh: &Bvh, values: &[f64]) -> Vec<([f64; 3], M3)> {
    let identity: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut out: Vec<([f64; 3], M3)> = Vec::with_capacity(bvh.joints.len());
    let mut k = 0;
    for joint in &bvh.joints {
        let mut translation = joint.offset;
        let mut rotation = identity;
        for ch in &joint.channels {
            let v = values.get(k).copied().unwrap_or(0.0);
            k += 1;
            match *ch {
                Channel::Position(axis) => translation[axis] += v,
                Channel::Rotation(axis) => rotation = mul(&rotation, &axis_rotation(axis, v)),
            }
        }
        let world = match joint.parent.and_then(|p| out.get(p)) {
            None => (translation, rotation),
            Some((pp, pr)) => {
                let t = apply(pr, translation);
                (
                    [pp[0] + t[0], pp[1] + t[1], pp[2] + t[2]],
                    mul(pr, &rotation),
                )
            }
        };
        out.push(world);
    }
    out
}
