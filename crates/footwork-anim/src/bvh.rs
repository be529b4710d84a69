//! BVH (Biovision hierarchy) export: the skeleton's hierarchy and one motion line per frame.
//!
//! - Axes: +Y up, the character faces +Z at heading 0 (Blender's importer converts from Y up
//!   with its defaults; three.js `BVHLoader` needs no conversion).
//! - Channels: the root has `Xposition Yposition Zposition Zrotation Xrotation Yrotation`,
//!   every other joint `Zrotation Xrotation Yrotation`, as each `CHANNELS` line of the header
//!   states. Angles in degrees; a joint's local rotation is `Rz * Rx * Ry` (the channels
//!   applied left to right, intrinsic), the CMU mocap convention.
//! - Lengths: metres by default, centimetres with [`LengthUnit::Centimetres`].
//! - `Frame Time` is `1 / fps` with [`BvhOptions::fps`] (rotations resampled by slerp, the root
//!   position linearly), else the recording's `dt_s * stride`: the clip plays at the
//!   simulation's speed either way.

use std::fmt::Write;

use glam::{DMat3, DQuat};

use crate::error::ExportError;
use crate::export::{ExportRig, RestPose};
use crate::pose::PoseStyle;
use crate::record::Recording;
use crate::skeleton::Skeleton;

/// Length unit of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthUnit {
    /// Metres (the simulation's unit).
    #[default]
    Metres,
    /// Centimetres (what some DCC tools expect of BVH).
    Centimetres,
}

impl LengthUnit {
    /// Multiplier from metres to this unit.
    pub fn per_metre(self) -> f64 {
        match self {
            LengthUnit::Metres => 1.0,
            LengthUnit::Centimetres => 100.0,
        }
    }
}

impl LengthUnit {
    /// The name used on the command line and in `summary.json` (`m`, `cm`).
    pub fn name(self) -> &'static str {
        match self {
            LengthUnit::Metres => "m",
            LengthUnit::Centimetres => "cm",
        }
    }
}

/// Options of the BVH export.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BvhOptions {
    /// Unit of offsets and root positions.
    pub unit: LengthUnit,
    /// Style of the pose (arm swing, head).
    pub style: PoseStyle,
    /// Frame rate of the file, frames per second (`None`: one frame per recorded frame).
    pub fps: Option<f64>,
    /// Rest pose of the skeleton in the file.
    pub rest: RestPose,
}

/// Euler angles (z, x, y), rad, of `q` with `q = Rz(z) * Rx(x) * Ry(y)`.
pub fn euler_zxy_rad(q: DQuat) -> (f64, f64, f64) {
    // m[r][c] of the rotation matrix; glam stores columns.
    let m = DMat3::from_quat(q.normalize());
    let at = |r: usize, c: usize| m.col(c)[r];
    // R = Rz Rx Ry gives m21 = sin x, m01 = -sin z cos x, m11 = cos z cos x,
    // m20 = -cos x sin y, m22 = cos x cos y.
    let sx = at(2, 1).clamp(-1.0, 1.0);
    let x = libm::asin(sx);
    if sx.abs() < 0.999_999_9 {
        let z = libm::atan2(-at(0, 1), at(1, 1));
        let y = libm::atan2(-at(2, 0), at(2, 2));
        (z, x, y)
    } else {
        // Gimbal lock (x = +-90 deg): only z + y or z - y is defined; put it all in z.
        let z = libm::atan2(at(1, 0), at(0, 0));
        (z, x, 0.0)
    }
}

/// Writes the recording as BVH text. Deterministic: the same recording and options give the
/// same text.
pub fn to_bvh(recording: &Recording, options: BvhOptions) -> Result<String, ExportError> {
    let rig = ExportRig::new(&recording.skeleton, options.rest);
    let (records, frame_time_s) =
        crate::export::recording_records(recording, &options.style, &rig, false, options.fps)?;
    let n = rig.skeleton().joint_count();
    let mut out = bvh_header(
        rig.skeleton(),
        options.unit,
        records.len() as u64,
        frame_time_s,
    );
    out.reserve(records.len() * n * 30);
    for record in &records {
        bvh_motion_line(record, n, options.unit, &mut out);
    }
    Ok(out)
}

/// The BVH text before the motion lines: the hierarchy of `skeleton` (in its rest pose, with
/// lengths in `unit`), then `MOTION`, `Frames: frames` and `Frame Time: frame_time_s`.
pub fn bvh_header(skeleton: &Skeleton, unit: LengthUnit, frames: u64, frame_time_s: f64) -> String {
    let scale = unit.per_metre();
    let parents = skeleton.parents();
    let n = skeleton.joint_count();
    let mut out = String::with_capacity(4096);

    // Depth of each joint, for indentation and for closing braces.
    let mut depth = vec![0usize; n];
    for j in 1..n {
        depth[j] = parents[j].map_or(0, |p| depth[p] + 1);
    }
    let has_children = |j: usize| skeleton.children(j).next().is_some();
    let tabs = |d: usize| "\t".repeat(d);

    // Closes joint k: a leaf gets its End Site, then the brace.
    let close = |out: &mut String, k: usize| {
        if !has_children(k) {
            let e = skeleton.end_sites_m()[k].unwrap_or_default() * scale;
            let t = tabs(depth[k] + 1);
            let _ = writeln!(out, "{t}End Site\n{t}{{");
            let _ = writeln!(out, "{t}\tOFFSET {:.6} {:.6} {:.6}", e.x, e.y, e.z);
            let _ = writeln!(out, "{t}}}");
        }
        let _ = writeln!(out, "{}}}", tabs(depth[k]));
    };

    // Hierarchy, in the skeleton's depth-first order.
    out.push_str("HIERARCHY\n");
    let mut open: Vec<usize> = Vec::new();
    for j in 0..n {
        while let Some(&k) = open.last() {
            if depth[k] < depth[j] {
                break;
            }
            open.pop();
            close(&mut out, k);
        }
        let t = tabs(depth[j]);
        let keyword = if j == 0 { "ROOT" } else { "JOINT" };
        let o = skeleton.rest_offsets_m()[j] * scale;
        let _ = writeln!(out, "{t}{keyword} {}\n{t}{{", skeleton.names()[j]);
        let _ = writeln!(out, "{t}\tOFFSET {:.6} {:.6} {:.6}", o.x, o.y, o.z);
        if j == 0 {
            let _ = writeln!(
                out,
                "{t}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            );
        } else {
            let _ = writeln!(out, "{t}\tCHANNELS 3 Zrotation Xrotation Yrotation");
        }
        open.push(j);
    }
    while let Some(k) = open.pop() {
        close(&mut out, k);
    }
    let _ = writeln!(out, "MOTION\nFrames: {frames}");
    let _ = writeln!(out, "Frame Time: {frame_time_s:.8}");
    out
}

/// Appends one BVH motion line for a record of [`ExportRig::record`] (root position, then
/// `joint_count` local rotations): the root position in `unit`, then every joint's ZXY
/// angles in degrees.
pub fn bvh_motion_line(record: &[f64], joint_count: usize, unit: LengthUnit, out: &mut String) {
    let scale = unit.per_metre();
    let _ = write!(
        out,
        "{:.6} {:.6} {:.6}",
        record[0] * scale,
        record[1] * scale,
        record[2] * scale
    );
    for j in 0..joint_count {
        let o = 3 + 4 * j;
        let q = DQuat::from_xyzw(record[o], record[o + 1], record[o + 2], record[o + 3]);
        let (z, x, y) = euler_zxy_rad(q);
        let _ = write!(
            out,
            " {:.6} {:.6} {:.6}",
            z.to_degrees(),
            x.to_degrees(),
            y.to_degrees()
        );
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zxy_euler_angles_rebuild_the_quaternion() {
        for &(z, x, y) in &[
            (0.3, -0.4, 1.2),
            (-2.0, 0.1, 0.0),
            (0.0, 1.4, -3.0),
            (1.0, 0.0, 2.5),
        ] {
            let q =
                DQuat::from_rotation_z(z) * DQuat::from_rotation_x(x) * DQuat::from_rotation_y(y);
            let (a, b, c) = euler_zxy_rad(q);
            let back =
                DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c);
            assert!(back.dot(q).abs() > 1.0 - 1e-12, "{z} {x} {y}");
        }
        // Gimbal lock still rebuilds the rotation.
        let q = DQuat::from_rotation_z(0.5)
            * DQuat::from_rotation_x(core::f64::consts::FRAC_PI_2)
            * DQuat::from_rotation_y(0.2);
        let (a, b, c) = euler_zxy_rad(q);
        let back =
            DQuat::from_rotation_z(a) * DQuat::from_rotation_x(b) * DQuat::from_rotation_y(c);
        assert!(back.dot(q).abs() > 1.0 - 1e-9);
    }
}
