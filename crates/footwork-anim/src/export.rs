//! What the exporters share: the rest pose a file is written in ([`RestPose`], [`ExportRig`]),
//! a pose as a flat record of numbers ([`FrameLayout`]), and the resampling of those records
//! from the simulation's rate to a file's frame rate ([`Resampler`]).
//!
//! A frame record is a list of f64 values in segments: a position (3 values, interpolated
//! linearly) or a rotation (a unit quaternion x, y, z, w, interpolated by slerp along the
//! shorter arc). A character's record is its root position then every joint's local rotation
//! ([`ExportRig::record`]); a bridge adds each plank's position and rotation.

use glam::{DQuat, DVec3};

use crate::error::{poses_of, ExportError};
use crate::pose::{Pose, PoseStyle};
use crate::record::Recording;
use crate::skeleton::{RawJoint, RawSkeleton, Skeleton};

/// Highest frame rate an export accepts, frames per second.
pub const MAX_FPS: f64 = 1000.0;

/// The rest (bind) pose of an exported skeleton.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RestPose {
    /// The skeleton as built: for the humanoid, arms hanging down.
    #[default]
    AsIs,
    /// Arms straight out to the sides (the upper arm, forearm and hand along the shoulder
    /// line), the rest pose retargeting tools (Blender, Maya, Mixamo) expect.
    TPose,
}

impl RestPose {
    /// The name used on the command line and in `summary.json` (`as-is`, `t-pose`).
    pub fn name(self) -> &'static str {
        match self {
            RestPose::AsIs => "as-is",
            RestPose::TPose => "t-pose",
        }
    }
}

/// A skeleton as a file stores it: its rest pose, and the rotation that turns the posed
/// skeleton's local rotations into the exported ones. The world pose (every joint's position
/// and orientation) is the same in both.
///
/// With rest rotation `D_k` for joint `k` (the rotation applied to the rest directions of its
/// children and end site, in model space; identity for joints the rest pose does not move),
/// the exported local rotation is `L'_k = D_parent(k) * L_k * D_k^-1`, and the exported rest
/// offset of `k` is `D_parent(k) * o_k`: then each joint's world position is unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportRig {
    skeleton: Skeleton,
    rest_rotations: Vec<DQuat>,
    parents: Vec<Option<usize>>,
}

impl ExportRig {
    /// The rig of `skeleton` in `rest`. The T-pose turns each arm chain (`LeftArm`, `RightArm`
    /// and everything below them) so that its rest direction points from the shoulder outward
    /// along the character's left (+X) or right (-X).
    pub fn new(skeleton: &Skeleton, rest: RestPose) -> Self {
        let n = skeleton.joint_count();
        let mut rest_rotations = vec![DQuat::IDENTITY; n];
        if rest == RestPose::TPose {
            for (arm, sign) in [("LeftArm", 1.0), ("RightArm", -1.0)] {
                let Some(a) = skeleton.index_of(arm) else {
                    continue;
                };
                // The arm chain's rest direction: from the arm joint to its first child (or
                // its end site), turned onto the side axis in the rest's frontal plane.
                let rest_dir = skeleton
                    .children(a)
                    .next()
                    .map(|c| skeleton.rest_offsets_m()[c])
                    .or(skeleton.end_sites_m()[a])
                    .unwrap_or(DVec3::NEG_Y);
                let turn =
                    DQuat::from_rotation_arc(rest_dir.normalize_or(DVec3::NEG_Y), DVec3::X * sign);
                for (k, r) in rest_rotations.iter_mut().enumerate() {
                    if k == a || is_descendant(skeleton, k, a) {
                        *r = turn;
                    }
                }
            }
        }
        let parents = skeleton.parents().to_vec();
        let exported = if rest_rotations.iter().all(|q| *q == DQuat::IDENTITY) {
            skeleton.clone()
        } else {
            rotated_rest(skeleton, &rest_rotations)
        };
        Self {
            skeleton: exported,
            rest_rotations,
            parents,
        }
    }

    /// The skeleton as exported (its rest offsets and end sites in the rest pose).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The layout of [`ExportRig::record`]: the root position, then one rotation per joint.
    pub fn layout(&self) -> FrameLayout {
        let mut layout = FrameLayout::default();
        layout.push(Segment::Position);
        for _ in 0..self.skeleton.joint_count() {
            layout.push(Segment::Rotation);
        }
        layout
    }

    /// Appends `pose` (of the posed skeleton) to `out` as an exported record: the root
    /// position, then every joint's exported local rotation as x, y, z, w.
    pub fn record(&self, pose: &Pose, out: &mut Vec<f64>) {
        let p = pose.root_translation_world_m;
        out.extend_from_slice(&[p.x, p.y, p.z]);
        for (k, q) in pose.local_rotations.iter().enumerate() {
            let before = self.parents[k].map_or(DQuat::IDENTITY, |p| self.rest_rotations[p]);
            let q = before * *q * self.rest_rotations[k].inverse();
            out.extend_from_slice(&[q.x, q.y, q.z, q.w]);
        }
    }
}

/// Whether `k` is below `ancestor` in the skeleton.
fn is_descendant(skeleton: &Skeleton, k: usize, ancestor: usize) -> bool {
    let mut at = skeleton.parents()[k];
    while let Some(p) = at {
        if p == ancestor {
            return true;
        }
        at = skeleton.parents()[p];
    }
    false
}

/// `skeleton` with joint `k`'s offset turned by its parent's rest rotation and its end site by
/// its own.
fn rotated_rest(skeleton: &Skeleton, rest_rotations: &[DQuat]) -> Skeleton {
    let n = skeleton.joint_count();
    let joint = |k: usize| RawJoint {
        name: skeleton.names()[k].clone(),
        offset_m: skeleton.parents()[k]
            .map_or(skeleton.rest_offsets_m()[k], |p| {
                rest_rotations[p] * skeleton.rest_offsets_m()[k]
            })
            .to_array(),
        display_radius_m: skeleton.display_radii_m()[k],
        end_site_m: skeleton.end_sites_m()[k].map(|e| (rest_rotations[k] * e).to_array()),
        children: Vec::new(),
    };
    // Parents come before children: build bottom-up, moving each joint into its parent.
    let mut joints: Vec<Option<RawJoint>> = (0..n).map(|k| Some(joint(k))).collect();
    for k in (1..n).rev() {
        if let (Some(p), Some(j)) = (skeleton.parents()[k], joints[k].take()) {
            if let Some(parent) = joints[p].as_mut() {
                parent.children.insert(0, j);
            }
        }
    }
    let raw = RawSkeleton {
        root: joints[0].take().unwrap_or_else(|| joint(0)),
    };
    // The same names, parents and finite numbers as a valid skeleton: it builds.
    Skeleton::build(&raw).unwrap_or_else(|_| skeleton.clone())
}

/// One segment of a frame record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment {
    /// A position, 3 values, interpolated linearly.
    Position,
    /// A unit quaternion x, y, z, w, interpolated by slerp.
    Rotation,
}

impl Segment {
    /// Number of values.
    pub fn width(self) -> usize {
        match self {
            Segment::Position => 3,
            Segment::Rotation => 4,
        }
    }
}

/// The segments of a frame record, in order.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FrameLayout {
    segments: Vec<Segment>,
    len: usize,
}

impl FrameLayout {
    /// Appends a segment.
    pub fn push(&mut self, segment: Segment) {
        self.segments.push(segment);
        self.len += segment.width();
    }

    /// Appends every segment of `other`.
    pub fn extend(&mut self, other: &FrameLayout) {
        for s in &other.segments {
            self.push(*s);
        }
    }

    /// The segments with the offset of each in the record.
    pub fn segments(&self) -> impl Iterator<Item = (usize, Segment)> + '_ {
        self.segments.iter().scan(0, |at, s| {
            let offset = *at;
            *at += s.width();
            Some((offset, *s))
        })
    }

    /// Number of values of a record.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the record has no value.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `a` interpolated toward `b` by `t` in [0, 1], segment by segment, into `out`.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut Vec<f64>) {
        out.clear();
        for (o, s) in self.segments() {
            match s {
                Segment::Position => {
                    out.extend((0..3).map(|i| a[o + i] + (b[o + i] - a[o + i]) * t));
                }
                Segment::Rotation => {
                    let qa = DQuat::from_xyzw(a[o], a[o + 1], a[o + 2], a[o + 3]);
                    let qb = DQuat::from_xyzw(b[o], b[o + 1], b[o + 2], b[o + 3]);
                    // The shorter arc: q and -q are the same rotation.
                    let qb = if qa.dot(qb) < 0.0 { -qb } else { qb };
                    let q = slerp(qa, qb, t);
                    out.extend_from_slice(&[q.x, q.y, q.z, q.w]);
                }
            }
        }
    }
}

/// Spherical linear interpolation of unit quaternions with `a.dot(b) >= 0`: constant angular
/// speed along the great arc from `a` (t = 0) to `b` (t = 1); linear (then normalized) when
/// they are nearly equal, where the arc is a line to within rounding.
pub fn slerp(a: DQuat, b: DQuat, t: f64) -> DQuat {
    let cos = a.dot(b).clamp(-1.0, 1.0);
    if cos > 1.0 - 1.0e-12 {
        return (a + (b - a) * t).normalize();
    }
    let angle = libm::acos(cos);
    let sin = libm::sin(angle);
    let wa = libm::sin((1.0 - t) * angle) / sin;
    let wb = libm::sin(t * angle) / sin;
    (a * wa + b * wb).normalize()
}

/// Checks an export frame rate: finite, in (0, [`MAX_FPS`]].
pub fn check_fps(fps: f64) -> Result<f64, ExportError> {
    if fps.is_finite() && fps > 0.0 && fps <= MAX_FPS {
        Ok(fps)
    } else {
        Err(ExportError::InvalidFrameRate(fps))
    }
}

/// Number of frames at `fps` in a clip of `duration_s` starting with a frame at 0:
/// `floor(duration_s * fps) + 1` (with a rounding allowance so that an exact multiple counts).
pub fn frame_count(duration_s: f64, fps: f64) -> u64 {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return 1;
    }
    (duration_s * fps + 1.0e-9).floor() as u64 + 1
}

/// Turns records at the simulation's times into records at `k / fps` after the first one:
/// each output frame interpolates the two simulation records around its time.
#[derive(Debug, Clone)]
pub struct Resampler {
    fps: f64,
    layout: FrameLayout,
    first_time_s: Option<f64>,
    previous: Option<(f64, Vec<f64>)>,
    next_frame: u64,
    scratch: Vec<f64>,
}

impl Resampler {
    /// A resampler to `fps` frames per second of records laid out as `layout`.
    pub fn new(fps: f64, layout: FrameLayout) -> Result<Self, ExportError> {
        Ok(Self {
            fps: check_fps(fps)?,
            layout,
            first_time_s: None,
            previous: None,
            next_frame: 0,
            scratch: Vec::new(),
        })
    }

    /// Feeds the record at simulation time `time_s` (increasing from call to call) and calls
    /// `emit(frame_index, record)` for every output frame up to that time.
    pub fn push<E>(&mut self, time_s: f64, record: &[f64], mut emit: E) -> Result<(), E::Error>
    where
        E: EmitFrame,
    {
        let first = *self.first_time_s.get_or_insert(time_s);
        // Frame times are counted from the first record; the allowance keeps a frame that
        // falls exactly on a record (30 fps from 100 Hz at 0.1 s) on that record.
        let frame_time = |k: u64| first + k as f64 / self.fps;
        loop {
            let t = frame_time(self.next_frame);
            if t > time_s + 1.0e-9 {
                break;
            }
            let on_record = (t - time_s).abs() <= 1.0e-9;
            match &self.previous {
                Some((t0, r0)) if !on_record && time_s > *t0 => {
                    let alpha = ((t - t0) / (time_s - t0)).clamp(0.0, 1.0);
                    self.layout
                        .interpolate(r0, record, alpha, &mut self.scratch);
                    emit.emit(self.next_frame, &self.scratch)?;
                }
                _ => emit.emit(self.next_frame, record)?,
            }
            self.next_frame += 1;
        }
        match &mut self.previous {
            Some((t0, r0)) => {
                *t0 = time_s;
                r0.clear();
                r0.extend_from_slice(record);
            }
            None => self.previous = Some((time_s, record.to_vec())),
        }
        Ok(())
    }

    /// Number of frames emitted so far.
    pub fn frames_emitted(&self) -> u64 {
        self.next_frame
    }
}

/// Where a [`Resampler`] sends its frames.
pub trait EmitFrame {
    /// The error a frame's destination may fail with.
    type Error;
    /// Receives output frame `frame_index`.
    fn emit(&mut self, frame_index: u64, record: &[f64]) -> Result<(), Self::Error>;
}

impl<F: FnMut(u64, &[f64])> EmitFrame for F {
    type Error = std::convert::Infallible;
    fn emit(&mut self, frame_index: u64, record: &[f64]) -> Result<(), Self::Error> {
        self(frame_index, record);
        Ok(())
    }
}

/// Every frame of `recording` as export records (the rig's record, then with `with_planks`
/// each plank's position and rotation), resampled to `fps` when given, with the time between
/// two records, s.
pub(crate) fn recording_records(
    recording: &Recording,
    style: &PoseStyle,
    rig: &ExportRig,
    with_planks: bool,
    fps: Option<f64>,
) -> Result<(Vec<Vec<f64>>, f64), ExportError> {
    let poses = poses_of(recording, style)?;
    let plank_count = if with_planks {
        recording.planks.first().map_or(0, Vec::len)
    } else {
        0
    };
    let mut layout = rig.layout();
    for _ in 0..plank_count {
        layout.push(Segment::Position);
        layout.push(Segment::Rotation);
    }
    let record = |i: usize| {
        let mut r = Vec::with_capacity(layout.len());
        rig.record(&poses[i], &mut r);
        for k in 0..plank_count {
            let p = recording.planks[i]
                .get(k)
                .copied()
                .unwrap_or(recording.planks[0][k]);
            let q = p.orientation;
            r.extend_from_slice(&[p.pos_world_m.x, p.pos_world_m.y, p.pos_world_m.z]);
            r.extend_from_slice(&[q.x, q.y, q.z, q.w]);
        }
        r
    };
    let step = recording.frame_time_s();
    match fps {
        None => Ok(((0..poses.len()).map(record).collect(), step)),
        Some(fps) => {
            let mut resampler = Resampler::new(fps, layout.clone())?;
            let mut out = Vec::new();
            for i in 0..poses.len() {
                let _ = resampler.push(i as f64 * step, &record(i), |_: u64, r: &[f64]| {
                    out.push(r.to_vec())
                });
            }
            Ok((out, 1.0 / fps))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slerp_turns_at_constant_speed_along_the_short_arc() {
        let a = DQuat::from_rotation_y(0.2);
        let b = DQuat::from_rotation_y(1.4);
        for t in [0.0, 0.25, 0.5, 1.0] {
            let q = slerp(a, b, t);
            let expected = DQuat::from_rotation_y(0.2 + 1.2 * t);
            assert!(q.dot(expected).abs() > 1.0 - 1e-12, "{t}");
        }
    }

    #[test]
    fn resampling_100_hz_to_30_fps_interpolates_between_the_records_around_each_frame() {
        let mut layout = FrameLayout::default();
        layout.push(Segment::Position);
        let mut r = Resampler::new(30.0, layout).unwrap();
        let mut out: Vec<(u64, f64)> = Vec::new();
        // x = 2 t m over 1 s at 100 Hz.
        for i in 0..=100 {
            let t = f64::from(i) * 0.01;
            r.push(t, &[2.0 * t, 0.0, 0.0], |k: u64, rec: &[f64]| {
                out.push((k, rec[0]))
            })
            .unwrap();
        }
        assert_eq!(out.len() as u64, frame_count(1.0, 30.0));
        assert_eq!(out.len(), 31);
        for (k, x) in out {
            assert!((x - 2.0 * k as f64 / 30.0).abs() < 1e-12, "frame {k}: {x}");
        }
    }

    #[test]
    fn t_pose_rig_keeps_every_joint_where_the_pose_puts_it() {
        use footwork_core::{CharacterInit, CharacterParams, World, WorldParams};
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.step_n(40).unwrap();
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let pose = crate::pose_from_frame(
            &skeleton,
            &w.frame(id).unwrap(),
            &crate::PoseStyle::default(),
        )
        .unwrap();
        let rig = ExportRig::new(&skeleton, RestPose::TPose);
        let mut rec = Vec::new();
        rig.record(&pose, &mut rec);
        // Forward kinematics of the exported skeleton and rotations.
        let s = rig.skeleton();
        let mut world: Vec<(DVec3, DQuat)> = Vec::new();
        for k in 0..s.joint_count() {
            let o = 3 + 4 * k;
            let q = DQuat::from_xyzw(rec[o], rec[o + 1], rec[o + 2], rec[o + 3]);
            let (p, r) = match s.parents()[k] {
                None => (DVec3::new(rec[0], rec[1], rec[2]), q),
                Some(p) => (
                    world[p].0 + world[p].1 * s.rest_offsets_m()[k],
                    world[p].1 * q,
                ),
            };
            world.push((p, r));
        }
        for (k, (p, _)) in world.iter().enumerate() {
            let d = (*p - pose.world[k].translation_m).length();
            assert!(d < 1e-9, "joint {k} moved {d} m");
        }
        // The arms point sideways in the rest pose.
        let fore = s.index_of("LeftForeArm").unwrap();
        assert!(s.rest_offsets_m()[fore].x > 0.29);
    }
}
