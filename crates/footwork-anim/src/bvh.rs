//! BVH (Biovision hierarchy) export: the skeleton's hierarchy and one motion line per frame.
//!
//! - Axes: +Y up, the character faces +Z at heading 0 (Blender's importer converts from Y up
//!   with its defaults; three.js `BVHLoader` needs no conversion).
//! - Channels: the root has `Xposition Yposition Zposition Zrotation Xrotation Yrotation`,
//!   every other joint `Zrotation Xrotation Yrotation`, as each `CHANNELS` line of the header
//!   states. Angles in degrees; a joint's local rotation is `Rz * Rx * Ry` (the channels
//!   applied left to right, intrinsic), the CMU mocap convention.
//! - Lengths: metres by default, centimetres with [`LengthUnit::Centimetres`].
//! - `Frame Time` is the recording's `dt_s * stride`, so the clip plays at the simulation's
//!   speed.

use std::fmt::Write;

use glam::{DMat3, DQuat};

use crate::error::{poses_of, ExportError};
use crate::pose::PoseStyle;
use crate::record::Recording;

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

/// Options of the BVH export.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BvhOptions {
    /// Unit of offsets and root positions.
    pub unit: LengthUnit,
    /// Style of the pose (arm swing, head).
    pub style: PoseStyle,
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
    let poses = poses_of(recording, &options.style)?;
    let skeleton = &recording.skeleton;
    let scale = options.unit.per_metre();
    let parents = skeleton.parents();
    let n = skeleton.joint_count();
    let mut out = String::with_capacity(4096 + poses.len() * n * 30);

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

    // Motion: root position, then every joint's ZXY angles in degrees.
    let _ = writeln!(out, "MOTION\nFrames: {}", poses.len());
    let _ = writeln!(out, "Frame Time: {:.8}", recording.frame_time_s());
    for pose in &poses {
        let p = pose.root_translation_world_m * scale;
        let _ = write!(out, "{:.6} {:.6} {:.6}", p.x, p.y, p.z);
        for q in &pose.local_rotations {
            let (z, x, y) = euler_zxy_rad(*q);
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
    Ok(out)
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
