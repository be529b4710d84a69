//! Stepping a world and reading it: counts, time, digest, character frames and footstep
//! events.

use crate::args::{id_of, write_all, write_out};
use crate::handle::{with_world, Failure};
use crate::types::{character_frame, footstep_event};
use crate::*;

/// Steps the world `step_count` times at its fixed time step, applying the scenario's timed
/// commands as they fall due. A divergence stops the world (`FW_STATUS_DIVERGED`, then on
/// every later step); [`fw_world_step_index`] tells how far it got.
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_world_step(world: *mut FwWorld, step_count: u64) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe { with_world(world, |w| Ok(w.sim.step(step_count)?)) }
}

/// Writes the number of characters to `out_count` (their ids are `0 .. count - 1` until one
/// is removed; [`fw_world_character_ids`] lists them).
///
/// # Safety
/// `world` is a live handle; `out_count` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_character_count(
    world: *mut FwWorld,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            write_out(out_count, w.sim.character_count(), "out_count")
        })
    }
}

/// Copies the characters' ids, in increasing order (the order of [`fw_world_frames`]), into
/// `out` (`capacity` entries) and their count to `out_count`; a buffer too small gets only the
/// count and `FW_STATUS_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `world` is a live handle; `out` NULL (capacity 0) or writable for `capacity` ids;
/// `out_count` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_character_ids(
    world: *mut FwWorld,
    out: *mut u32,
    capacity: usize,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            // (Ids fit in u32: fw_world_add_character hands out no more.)
            let ids: Vec<u32> = w.sim.character_ids().iter().map(|&id| id as u32).collect();
            write_all(&ids, out, capacity, out_count, "character ids")
        })
    }
}

/// Writes the number of steps taken since time 0 to `out_steps`.
///
/// # Safety
/// `world` is a live handle; `out_steps` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_step_index(world: *mut FwWorld, out_steps: *mut u64) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            write_out(out_steps, w.sim.world().step_index(), "out_steps")
        })
    }
}

/// Writes the simulated time, s, and the fixed time step, s (either pointer may be NULL).
///
/// # Safety
/// `world` is a live handle; `out_time_s` and `out_dt_s` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_time(
    world: *mut FwWorld,
    out_time_s: *mut f64,
    out_dt_s: *mut f64,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            if !out_time_s.is_null() {
                out_time_s.write(w.sim.world().time_s());
            }
            if !out_dt_s.is_null() {
                out_dt_s.write(w.sim.world().dt_s());
            }
            Ok(())
        })
    }
}

/// Writes the loaded scenario's length in steps (`duration_s / dt_s`; 0 for an empty world).
///
/// # Safety
/// `world` is a live handle; `out_steps` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_scenario_steps(
    world: *mut FwWorld,
    out_steps: *mut u64,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            write_out(out_steps, w.sim.scenario_step_count(), "out_steps")
        })
    }
}

/// Writes the state digest (64-bit FNV-1a of every state variable): the same on every
/// machine, thread count and target for the same scenario and step, and the same as the
/// `footwork` command's.
///
/// # Safety
/// `world` is a live handle; `out_digest` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_digest(world: *mut FwWorld, out_digest: *mut u64) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            write_out(out_digest, w.sim.digest(), "out_digest")
        })
    }
}

/// Writes every character's frame, in id order, to `out` (`capacity` elements) and their
/// count to `out_count`. With `capacity` smaller than the count nothing is written but the
/// count, and the call returns `FW_STATUS_BUFFER_TOO_SMALL` (`out` may be NULL to ask).
///
/// # Safety
/// `world` is a live handle; `out` NULL or writable for `capacity` structs; `out_count`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_frames(
    world: *mut FwWorld,
    out: *mut FwCharacterFrame,
    capacity: usize,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let frames: Vec<FwCharacterFrame> = w
                .sim
                .frames()
                .zip(w.sim.character_ids())
                .map(|(f, &id)| character_frame(&f, w.sim.goal_reached(id) == Ok(true)))
                .collect();
            write_all(&frames, out, capacity, out_count, "frames")
        })
    }
}

/// Writes what the command governor made of character `id`'s command in the last step to
/// `out_governed`: the speed asked of the gait, the governor's speed limit and why the speed
/// is below the command (`FW_LIMIT_NONE` when it is not). `FW_STATUS_NULL_POINTER` for a
/// NULL `out_governed`; an unknown id is an error too; on error nothing is written.
///
/// # Safety
/// `world` is a live handle; `out_governed` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_governed(
    world: *mut FwWorld,
    id: u32,
    out_governed: *mut FwGoverned,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let governed = w.sim.governed(id_of(id))?;
            write_out(out_governed, FwGoverned::from(governed), "out_governed")
        })
    }
}

/// Writes the number of footstep events waiting to be drained (at most 4096 are kept; the
/// oldest are dropped first).
///
/// # Safety
/// `world` is a live handle; `out_count` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_pending_events(
    world: *mut FwWorld,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            write_out(out_count, w.sim.events().len(), "out_count")
        })
    }
}

/// Moves up to `capacity` footstep events (touchdowns and lift-offs of every character,
/// oldest first) into `out` and writes how many to `out_count`; the rest stay pending.
///
/// # Safety
/// `world` is a live handle; `out` NULL (capacity 0) or writable for `capacity` structs;
/// `out_count` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_drain_events(
    world: *mut FwWorld,
    out: *mut FwFootstepEvent,
    capacity: usize,
    out_count: *mut usize,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            if out_count.is_null() {
                return Err(Failure::null("out_count"));
            }
            let n = capacity.min(w.sim.events().len());
            if n > 0 && out.is_null() {
                return Err(Failure::null("out"));
            }
            let events: Vec<FwFootstepEvent> =
                w.sim.drain_events(n).iter().map(footstep_event).collect();
            write_all(&events, out, capacity, out_count, "events")
        })
    }
}
