//! An engine's own skeleton as a rig: bound to a character from its joints' names, parents
//! and rest transforms, and posed each frame as its local rotations and hips translation
//! (`footwork_embed::Simulation::bind_rig`, `rig_local_pose`).

use std::ffi::c_char;

use footwork_embed::glam::DQuat;
use footwork_embed::{retargeter_from_parts, EmbedError, RigJoint};

use crate::args::{id_of, slice_in, str_in, write_all, write_out};
use crate::handle::{with_world, Failure};
use crate::types::{dvec3, quat, vec3};
use crate::*;

/// One joint of an engine's skeleton ([`fw_character_bind_rig`]), in the engine's axes and
/// length unit.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FwRigJoint {
    /// The joint's name, NUL-terminated UTF-8 (borrowed for the call). Humanoid joints are
    /// found by name (Mixamo, Rigify, Unreal, VRM, CMU, footwork) unless a bone map is given.
    pub name: *const c_char,
    /// The parent joint's index, lower than this joint's own; -1 for a root.
    pub parent: i32,
    /// Rest translation relative to the parent (roots: to the scene).
    pub translation: FwVec3,
    /// Rest rotation relative to the parent, a unit quaternion.
    pub rotation: FwQuat,
    /// Rest uniform scale relative to the parent (1 for none).
    pub scale: f64,
}

/// Binds a rig to character `id`: the engine's skeleton of `joint_count` joints at `joints`
/// (parents before children), its humanoid bones found by name, or given by `bone_map_toml`
/// (a `[bones]` table of footwork joint = "engine joint", docs/formats.md; NULL: found by
/// name). Replaces a rig bound before. A joint with a NULL name, a parent not before it, a
/// NaN, a zero scale, a rotation that is not a unit quaternion, or humanoid bones that
/// cannot be found give `FW_STATUS_RIG` (or `FW_STATUS_NULL_POINTER`,
/// `FW_STATUS_INVALID_UTF8`) with a message naming the joint; the character's rig is then
/// unchanged. The character keeps its parameters: for the soles to land on the contacts,
/// give it the rig's leg length.
///
/// # Safety
/// `world` is a live handle; `joints` points to `joint_count` structs whose names are
/// NUL-terminated strings; `bone_map_toml` NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fw_character_bind_rig(
    world: *mut FwWorld,
    id: u32,
    joints: *const FwRigJoint,
    joint_count: usize,
    bone_map_toml: *const c_char,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let id = id_of(id);
            // An unknown character is reported before the rig is read.
            w.sim.rig(id)?;
            let given = slice_in(joints, joint_count, "joints")?;
            if given.is_empty() {
                return Err(Failure::invalid(
                    "`joint_count` is 0: a rig needs its joints",
                ));
            }
            let mut parts = Vec::with_capacity(given.len());
            for (i, j) in given.iter().enumerate() {
                let name = str_in(j.name, &format!("joints[{i}].name"))?;
                let parent = match j.parent {
                    -1 => None,
                    p if p >= 0 => Some(p as usize),
                    p => {
                        return Err(Failure::invalid(format!(
                            "`joints[{i}].parent` = {p}: allowed -1 (a root) or the index of an earlier joint"
                        )))
                    }
                };
                let r = j.rotation;
                parts.push(RigJoint {
                    name: name.to_string(),
                    parent,
                    translation: dvec3(j.translation),
                    rotation: DQuat::from_xyzw(r.x, r.y, r.z, r.w),
                    scale: j.scale,
                });
            }
            let map = if bone_map_toml.is_null() {
                None
            } else {
                Some(str_in(bone_map_toml, "bone_map_toml")?)
            };
            let target = retargeter_from_parts(&parts, map).map_err(EmbedError::from)?;
            w.sim.bind_rig(id, target)?;
            Ok(())
        })
    }
}

/// Removes character `id`'s rig (nothing happens if it has none).
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_unbind_rig(world: *mut FwWorld, id: u32) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            w.sim.unbind_rig(id_of(id))?;
            Ok(())
        })
    }
}

/// Writes character `id`'s rig pose now, as the engine sets its skeleton: each joint's
/// rotation relative to its parent (roots: in the scene), in the order the joints were
/// bound, to `out_local_rotations` (`capacity` elements) and the joint count to
/// `out_count`; the hips joint's index to `out_hips_joint` and its translation relative to
/// its parent (the engine's unit) to `out_hips_translation`; the other joints keep their
/// rest translations. Too small a buffer: only the count, and `FW_STATUS_BUFFER_TOO_SMALL`;
/// no rig bound: `FW_STATUS_RIG`.
///
/// # Safety
/// `world` is a live handle; `out_local_rotations` NULL or writable for `capacity` structs;
/// `out_count`, `out_hips_joint` and `out_hips_translation` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_rig_pose(
    world: *mut FwWorld,
    id: u32,
    out_local_rotations: *mut FwQuat,
    capacity: usize,
    out_count: *mut usize,
    out_hips_joint: *mut u32,
    out_hips_translation: *mut FwVec3,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            if out_hips_joint.is_null() {
                return Err(Failure::null("out_hips_joint"));
            }
            if out_hips_translation.is_null() {
                return Err(Failure::null("out_hips_translation"));
            }
            let pose = w.sim.rig_local_pose(id_of(id))?;
            let rotations: Vec<FwQuat> = pose.local_rotations.iter().map(|q| quat(*q)).collect();
            write_all(
                &rotations,
                out_local_rotations,
                capacity,
                out_count,
                "rig rotations",
            )?;
            write_out(out_hips_joint, pose.hips_bone as u32, "out_hips_joint")?;
            write_out(
                out_hips_translation,
                vec3(pose.hips_translation),
                "out_hips_translation",
            )
        })
    }
}
