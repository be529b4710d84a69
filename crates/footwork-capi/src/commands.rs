//! Commands and disturbances: steering a character and pushing or pulling it.

use footwork_embed::glam::DVec2;

use crate::args::{id_of, slice_in};
use crate::handle::{with_world, Failure};
use crate::types::dvec3;
use crate::*;

/// Character `id` stands balanced (stepping only to recover). Replaces the scenario's later
/// commands for it, as every command call does.
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_stand(world: *mut FwWorld, id: u32) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe { with_world(world, |w| Ok(w.sim.stand(id_of(id))?)) }
}

/// Character `id` walks at the horizontal velocity (`vx`, `vz`), m/s (|v| <= 20).
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_walk_velocity(
    world: *mut FwWorld,
    id: u32,
    vx_mps: f64,
    vz_mps: f64,
) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe {
        with_world(world, |w| {
            Ok(w.sim.walk_velocity(id_of(id), DVec2::new(vx_mps, vz_mps))?)
        })
    }
}

/// Character `id` walks through `point_count` ground points (`xz` holds x0, z0, x1, z1, ...,
/// m) at `speed_mps` and stands at the last.
///
/// # Safety
/// `world` is a live handle; `xz` points to `2 * point_count` doubles.
#[no_mangle]
pub unsafe extern "C" fn fw_character_walk_path(
    world: *mut FwWorld,
    id: u32,
    xz: *const f64,
    point_count: usize,
    speed_mps: f64,
) -> FwStatus {
    // SAFETY: the header's contract on the pointers.
    unsafe {
        with_world(world, |w| {
            let values = point_count
                .checked_mul(2)
                .ok_or_else(|| Failure::invalid("`point_count` is too large"))?;
            let xz = slice_in(xz, values, "xz")?;
            let points: Vec<DVec2> = xz.chunks_exact(2).map(|p| DVec2::new(p[0], p[1])).collect();
            Ok(w.sim.walk_path(id_of(id), &points, speed_mps)?)
        })
    }
}

/// Character `id` turns on the spot to `heading_rad` (0 = +Z, pi/2 = +X) and stands.
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_face(
    world: *mut FwWorld,
    id: u32,
    heading_rad: f64,
) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe { with_world(world, |w| Ok(w.sim.face(id_of(id), heading_rad)?)) }
}

/// Pushes character `id` from now on: `force_n` (N, world) for `duration_s` s at
/// `point_body_m` (m, body frame, from the CoM).
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_push(
    world: *mut FwWorld,
    id: u32,
    force_n: FwVec3,
    duration_s: f64,
    point_body_m: FwVec3,
) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe {
        with_world(world, |w| {
            Ok(w.sim
                .push(id_of(id), dvec3(force_n), duration_s, dvec3(point_body_m))?)
        })
    }
}

/// Replaces character `id`'s sustained pulls by one constant `force_n` (N, world) from now
/// on; a zero force removes them.
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_character_set_pull(
    world: *mut FwWorld,
    id: u32,
    force_n: FwVec3,
) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe { with_world(world, |w| Ok(w.sim.set_pull(id_of(id), dvec3(force_n))?)) }
}
