//! Skeletons and full-body poses: joint counts, parents and names, and a character's pose.

use std::ffi::c_char;

use crate::args::{id_of, write_all, write_out};
use crate::handle::{with_world, Failure};
use crate::types::{quat, vec3};
use crate::*;

/// Writes the number of joints of character `id`'s skeleton.
///
/// # Safety
/// `world` is a live handle; `out_count` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_joint_count(
    world: *mut FwWorld,
    id: u32,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let n = w.sim.skeleton(id_of(id))?.joint_count();
            write_out(out_count, n, "out_count")
        })
    }
}

/// Writes each joint's parent index (-1 for the root; parents come before children) to
/// `out` (`capacity` elements) and the joint count to `out_count`; too small: only the
/// count, and `FW_STATUS_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `world` is a live handle; `out` NULL or writable for `capacity` values; `out_count`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_joint_parents(
    world: *mut FwWorld,
    id: u32,
    out: *mut i32,
    capacity: usize,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let parents: Vec<i32> = w
                .sim
                .skeleton(id_of(id))?
                .parents()
                .iter()
                .map(|p| p.map_or(-1, |p| p as i32))
                .collect();
            write_all(&parents, out, capacity, out_count, "joint parents")
        })
    }
}

/// Writes joint `joint`'s name ("Hips", "LeftUpLeg", "LeftLeg" (the knee), ...) as a
/// NUL-terminated string to `out` (`capacity` bytes) and its length without the NUL to
/// `out_len`; too small: only the length, and `FW_STATUS_BUFFER_TOO_SMALL` (`capacity` must be
/// at least `len + 1`).
///
/// # Safety
/// `world` is a live handle; `out` NULL or writable for `capacity` bytes; `out_len`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_joint_name(
    world: *mut FwWorld,
    id: u32,
    joint: u32,
    out: *mut c_char,
    capacity: usize,
    out_len: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let skeleton = w.sim.skeleton(id_of(id))?;
            let name = skeleton.names().get(joint as usize).ok_or_else(|| {
                Failure::new(
                    FwStatus::UnknownId,
                    format!(
                        "no joint with id {joint} (ids are 0..{})",
                        skeleton.joint_count()
                    ),
                )
            })?;
            write_out(out_len, name.len(), "out_len")?;
            if name.len() + 1 > capacity {
                return Err(Failure::new(
                    FwStatus::BufferTooSmall,
                    format!(
                        "joint name: the buffer holds {capacity} bytes, {} are needed with the NUL",
                        name.len() + 1
                    ),
                ));
            }
            if out.is_null() {
                return Err(Failure::null("out"));
            }
            for (i, b) in name.bytes().chain([0]).enumerate() {
                // SAFETY: i <= name.len() < capacity, the buffer's length by the contract.
                out.add(i).write(b as c_char);
            }
            Ok(())
        })
    }
}

/// Writes character `id`'s full-body pose now (two-bone leg IK to the simulated feet, arm
/// swing, level head; posed through the character's pose history, so a host that poses after
/// every step gets the exports' pose of the same run), one [`FwJointPose`] per joint in
/// skeleton order, to `out` (`capacity` elements) and the joint count to `out_count`; too
/// small: only the count, and `FW_STATUS_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `world` is a live handle; `out` NULL or writable for `capacity` structs; `out_count`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_pose(
    world: *mut FwWorld,
    id: u32,
    out: *mut FwJointPose,
    capacity: usize,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let id = id_of(id);
            // (Posed first: the pose advances the character's pose history.)
            let pose = w.sim.pose(id)?;
            let skeleton = w.sim.skeleton(id)?;
            let joints: Vec<FwJointPose> = (0..skeleton.joint_count())
                .map(|j| FwJointPose {
                    world_translation_m: vec3(pose.world[j].translation_m),
                    world_rotation: quat(pose.world[j].rotation),
                    local_translation_m: vec3(match skeleton.parents()[j] {
                        None => pose.root_translation_world_m,
                        Some(_) => skeleton.rest_offsets_m()[j],
                    }),
                    local_rotation: quat(pose.local_rotations[j]),
                })
                .collect();
            write_all(&joints, out, capacity, out_count, "joints")
        })
    }
}
