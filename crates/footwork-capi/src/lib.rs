//! # footwork-capi
//!
//! The footwork simulation as a native C library: `libfootwork.so` / `.dylib` /
//! `footwork.dll` and `libfootwork.a`, with the header `include/footwork.h` generated from
//! this file by cbindgen (`tests/header.rs` fails when the committed header is stale).
//!
//! Every function is a thin wrapper over [`footwork_embed::Simulation`], the same safe API
//! the browser build and the Python package use: it checks the pointers and sizes it is
//! given, calls one method, copies the result into the caller's memory and turns the error,
//! if any, into an [`FwStatus`] plus a message that [`fw_last_error`] returns.
//!
//! ## Rules the header repeats
//! - A world is an opaque handle from [`fw_world_new`], released by [`fw_world_free`]. There
//!   is no global or thread-local state: different worlds may be used from different threads
//!   at once; one world must not be used from two threads at the same time.
//! - Every call returns [`FwStatus`]; `FW_STATUS_OK` (0) is success. On failure nothing was
//!   changed or written except the error message (`fw_last_error(world)`) and, for a too-small
//!   buffer, the required count in the `out_count` / `out_len` argument.
//! - Pointers passed in are borrowed for the duration of the call only; the library never
//!   keeps them. Strings are NUL-terminated UTF-8.
//! - Output buffers are the caller's; `capacity` is their length in elements.
//! - NULL pointers, unknown ids, too-small buffers, NaN or out-of-range numbers are errors,
//!   never a crash. A Rust panic is caught and reported as `FW_STATUS_PANIC`; that world then
//!   refuses every call but `fw_last_error` and `fw_world_free`.
//!
//! The `unsafe` here is the `extern "C"` boundary: dereferencing the caller's pointers after
//! checking them for NULL, and `#[no_mangle]` (the exported names all start with `fw_`).

#![allow(unsafe_code)]

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use footwork_embed::glam::{DQuat, DVec2, DVec3};
use footwork_embed::{
    CharacterFrame, CharacterInit, EmbedError, FootContact, FootFrame, FootstepEvent, FootstepKind,
    GaitPhase, Simulation, SupportBody, Terrain, TerrainPiece, WorldParams,
};

/// What a call did. `FW_STATUS_OK` (0) is success; every other value comes with a message
/// from [`fw_last_error`] (except `FW_STATUS_NULL_POINTER` for a NULL world, which has no
/// world to keep one in).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FwStatus {
    /// Success.
    Ok = 0,
    /// A required pointer argument was NULL.
    NullPointer = 1,
    /// A number was NaN, infinite or out of its allowed range (the message names the field,
    /// the value and the range), or a count or kind argument was not one of the allowed ones.
    InvalidArgument = 2,
    /// No character, joint or box with this id.
    UnknownId = 3,
    /// An output buffer was too small; the required count was written to `out_count` /
    /// `out_len`.
    BufferTooSmall = 4,
    /// A scenario could not be parsed or built; the message reads
    /// `source:line:col: field `x` = value: allowed range`.
    Scenario = 5,
    /// The simulation diverged and is stopped (the message gives the step).
    Diverged = 6,
    /// A character could not be posed (non-finite state) or has no skeleton.
    Pose = 7,
    /// A string argument was not valid UTF-8.
    InvalidUtf8 = 8,
    /// The library panicked (a bug); the world is unusable and must be freed.
    Panic = 9,
}

/// Foot contact: on the ground, bearing weight.
pub const FW_CONTACT_STANCE: u32 = 0;
/// Foot contact: swinging to a new foothold.
pub const FW_CONTACT_SWING: u32 = 1;
/// Foot contact: both feet off the ground (flight).
pub const FW_CONTACT_FLIGHT: u32 = 2;

/// Gait phase: standing (both feet down, no step under way).
pub const FW_PHASE_STANDING: u32 = 0;
/// Gait phase: stepping (one foot swings, see `swing_foot`).
pub const FW_PHASE_STEPPING: u32 = 1;
/// Gait phase: flight (no foot on the ground).
pub const FW_PHASE_FLIGHT: u32 = 2;

/// Foot index of the left foot (`feet[0]`).
pub const FW_FOOT_LEFT: u32 = 0;
/// Foot index of the right foot (`feet[1]`).
pub const FW_FOOT_RIGHT: u32 = 1;

/// Footstep event kind: a foot touched down.
pub const FW_EVENT_TOUCHDOWN: u32 = 0;
/// Footstep event kind: a foot lifted off.
pub const FW_EVENT_LIFT_OFF: u32 = 1;

/// Support body code of a foot on the static terrain (otherwise the plank's index, >= 0).
pub const FW_SUPPORT_GROUND: i32 = -1;

/// Terrain piece: an infinite plane; `params = {height}`.
pub const FW_TERRAIN_FLAT: u32 = 0;
/// Terrain piece: an axis-aligned block; `params = {min x, min z, max x, max z, top}`.
pub const FW_TERRAIN_BLOCK: u32 = 1;
/// Terrain piece: a ramp; `params = {start x, start z, heading, angle, up length, top
/// length, down length}` (m, rad).
pub const FW_TERRAIN_RAMP: u32 = 2;
/// Terrain piece: stairs; `params = {start x, start z, heading, rise, run, steps up, top
/// length, steps down}` (m, rad; the step counts whole numbers).
pub const FW_TERRAIN_STAIRS: u32 = 3;
/// Terrain piece: smooth hills; `params = {amplitude, wavelength, offset}` (m).
pub const FW_TERRAIN_HILLS: u32 = 4;
/// Terrain piece: a height grid; `params = {origin x, origin z, cell, nx, nz}` and
/// `heights` of `nx * nz` values, x fastest (m).
pub const FW_TERRAIN_GRID: u32 = 5;

/// A 3-vector, world frame unless said otherwise (+Y up).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwVec3 {
    /// x.
    pub x: f64,
    /// y (up).
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A unit quaternion (x, y, z, w).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwQuat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (the scalar part).
    pub w: f64,
}

/// The fixed parameters of an empty world ([`fw_world_load_empty`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FwWorldDesc {
    /// Fixed time step, s, in [1/1000, 1/30] (the default is 0.01).
    pub dt_s: f64,
    /// Gravity magnitude, m/s^2, acting along -Y (the default is 9.8).
    pub gravity_mps2: f64,
}

/// One terrain piece ([`fw_world_load_empty`]); the terrain's height is the maximum over
/// its pieces.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FwTerrainPiece {
    /// One of the `FW_TERRAIN_*` kinds.
    pub kind: u32,
    /// The kind's parameters in the order its `FW_TERRAIN_*` constant lists (unused ones 0).
    pub params: [f64; 8],
    /// `FW_TERRAIN_GRID` only: the heights (borrowed for the call), else NULL.
    pub heights: *const f64,
    /// Number of values at `heights`.
    pub heights_len: usize,
}

/// How a character starts ([`fw_world_add_character`]; [`fw_character_init_default`] fills
/// in the defaults).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FwCharacterInit {
    /// Ground point x under the CoM, m.
    pub position_x: f64,
    /// Ground point z under the CoM, m.
    pub position_z: f64,
    /// Heading, rad (0 = +Z, pi/2 = +X).
    pub heading_rad: f64,
    /// Leg length as a fraction of rest, in [0.6, 1] (below 1: bent knees).
    pub leg_length_fraction: f64,
    /// Height of the feet above the ground, m (above 0: dropped, in flight).
    pub drop_height_m: f64,
    /// CoM velocity, m/s.
    pub velocity_mps: FwVec3,
    /// Angular velocity, rad/s.
    pub angular_velocity_rps: FwVec3,
}

/// One foot of a [`FwCharacterFrame`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwFootFrame {
    /// Contact point, m.
    pub pos_m: FwVec3,
    /// Hip (leg attachment), m.
    pub hip_m: FwVec3,
    /// Upward unit normal of the surface under the foot.
    pub surface_normal: FwVec3,
    /// Impulse through the foot in the last step, N s.
    pub impulse_n_s: FwVec3,
    /// Toe heading, rad.
    pub yaw_rad: f64,
    /// Hip-to-foot distance, m.
    pub leg_length_m: f64,
    /// `FW_CONTACT_STANCE`, `FW_CONTACT_SWING` or `FW_CONTACT_FLIGHT`.
    pub contact: u32,
    /// 1 while a stance foot slides, else 0.
    pub slipping: u32,
    /// `FW_SUPPORT_GROUND`, or the index of the plank it stands on.
    pub support: i32,
}

/// A character as a host sees it after a step ([`fw_world_frames`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwCharacterFrame {
    /// Simulation time, s.
    pub time_s: f64,
    /// Centre of mass, m.
    pub com_m: FwVec3,
    /// CoM velocity, m/s.
    pub com_velocity_mps: FwVec3,
    /// Body orientation, body to world.
    pub orientation: FwQuat,
    /// Angular velocity, rad/s.
    pub angular_velocity_rps: FwVec3,
    /// `feet[FW_FOOT_LEFT]`, `feet[FW_FOOT_RIGHT]`.
    pub feet: [FwFootFrame; 2],
    /// Steering heading, rad.
    pub heading_rad: f64,
    /// Leg rest length, m.
    pub leg_rest_length_m: f64,
    /// Fall time, s, when `fallen` is 1 (else 0).
    pub fall_time_s: f64,
    /// `FW_PHASE_STANDING`, `FW_PHASE_STEPPING` or `FW_PHASE_FLIGHT`.
    pub phase: u32,
    /// The swinging foot while stepping (`FW_FOOT_LEFT` / `FW_FOOT_RIGHT`), else -1.
    pub swing_foot: i32,
    /// Touchdowns so far.
    pub steps: u32,
    /// Slips so far.
    pub slips: u32,
    /// 1 once the character has fallen, else 0.
    pub fallen: u32,
    /// 1 once a path command's goal is reached, else 0.
    pub goal_reached: u32,
}

/// A footstep event ([`fw_world_drain_events`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwFootstepEvent {
    /// Time, s.
    pub time_s: f64,
    /// Foot position, m.
    pub pos_m: FwVec3,
    /// Character id.
    pub character: u32,
    /// `FW_FOOT_LEFT` or `FW_FOOT_RIGHT`.
    pub foot: u32,
    /// `FW_EVENT_TOUCHDOWN` or `FW_EVENT_LIFT_OFF`.
    pub kind: u32,
    /// `FW_SUPPORT_GROUND` or a plank index.
    pub support: i32,
}

/// One joint of a full-body pose ([`fw_character_pose`]): `world = parent_world * local`,
/// a point p maps to `rotation * p + translation`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwJointPose {
    /// Joint origin in the world, m.
    pub world_translation_m: FwVec3,
    /// Joint to world rotation.
    pub world_rotation: FwQuat,
    /// Translation in the parent joint's frame, m (the root's: in the world).
    pub local_translation_m: FwVec3,
    /// Rotation in the parent joint's frame (the root's: in the world).
    pub local_rotation: FwQuat,
}

/// A world handle: the simulation and the message of the last failed call. Opaque in C.
pub struct FwWorld {
    sim: Simulation,
    /// The message of the last call's failure (empty after a success).
    last_error: CString,
    /// Set when a call panicked: the simulation may be half-updated and is not used again.
    poisoned: bool,
}

/// A failed call: its status and message.
struct Failure {
    status: FwStatus,
    message: String,
}

impl Failure {
    fn new(status: FwStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    fn null(name: &str) -> Self {
        Self::new(FwStatus::NullPointer, format!("`{name}` is NULL"))
    }

    fn invalid(message: impl Into<String>) -> Self {
        Self::new(FwStatus::InvalidArgument, message)
    }
}

impl From<EmbedError> for Failure {
    fn from(e: EmbedError) -> Self {
        let status = match &e {
            EmbedError::Scenario(_) => FwStatus::Scenario,
            EmbedError::Param(_) => FwStatus::InvalidArgument,
            EmbedError::UnknownId { .. } => FwStatus::UnknownId,
            EmbedError::Diverged { .. } => FwStatus::Diverged,
            EmbedError::Skeleton { .. } | EmbedError::Pose { .. } => FwStatus::Pose,
        };
        Self::new(status, e.to_string())
    }
}

type CallResult = Result<(), Failure>;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    format!("internal error (panic): {what}; free this world")
}

/// Records `message` as the world's last error; interior NULs (impossible in practice) are
/// replaced so the message is never lost.
fn set_last_error(world: &mut FwWorld, message: String) {
    world.last_error =
        CString::new(message.replace('\0', " ")).unwrap_or_else(|_| CString::default());
}

/// Runs `body` on the world behind `world`: NULL check, poison check, panic guard, and the
/// last error set (cleared on success).
///
/// # Safety
/// `world` is NULL or a pointer from [`fw_world_new`] not yet freed, used by no other thread
/// during the call.
unsafe fn with_world(
    world: *mut FwWorld,
    body: impl FnOnce(&mut FwWorld) -> CallResult,
) -> FwStatus {
    // SAFETY: the caller passes NULL or a live handle from fw_world_new (see the header).
    let Some(w) = (unsafe { world.as_mut() }) else {
        return FwStatus::NullPointer;
    };
    if w.poisoned {
        return FwStatus::Panic;
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *w)));
    let (status, message) = match result {
        Ok(Ok(())) => (FwStatus::Ok, String::new()),
        Ok(Err(f)) => (f.status, f.message),
        Err(payload) => {
            w.poisoned = true;
            (FwStatus::Panic, panic_message(payload.as_ref()))
        }
    };
    set_last_error(w, message);
    status
}

/// The string at `p`, borrowed for the call.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string that lives for the call.
unsafe fn str_in<'a>(p: *const c_char, name: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|e| Failure::new(FwStatus::InvalidUtf8, format!("`{name}` is not UTF-8: {e}")))
}

/// The `len` values at `p`, borrowed for the call (an empty slice when `len` is 0).
///
/// # Safety
/// `p` is NULL or points to `len` initialised values that live for the call.
unsafe fn slice_in<'a, T>(p: *const T, len: usize, name: &str) -> Result<&'a [T], Failure> {
    if len == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::null(name));
    }
    if len
        .checked_mul(std::mem::size_of::<T>())
        .is_none_or(|b| b > isize::MAX as usize)
    {
        return Err(Failure::invalid(format!(
            "`{name}` length {len} is too large"
        )));
    }
    // SAFETY: non-NULL, `len` values by the caller's contract, size checked above.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// Writes `value` to the out-parameter `p`.
///
/// # Safety
/// `p` is NULL or points to writable memory for one `T`.
unsafe fn write_out<T>(p: *mut T, value: T, name: &str) -> CallResult {
    if p.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: non-NULL and writable by the caller's contract; `T` is plain data.
    unsafe { p.write(value) };
    Ok(())
}

/// Copies `values` into the caller's buffer `out` of `capacity` elements and their count to
/// `out_count`; a buffer too small gets nothing but the count and `FW_STATUS_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `out` is NULL or writable for `capacity` values; `out_count` is NULL or writable.
unsafe fn write_all<T: Copy>(
    values: &[T],
    out: *mut T,
    capacity: usize,
    out_count: *mut usize,
    what: &str,
) -> CallResult {
    if out_count.is_null() {
        return Err(Failure::null("out_count"));
    }
    // SAFETY: checked non-NULL, writable by the caller's contract.
    unsafe { out_count.write(values.len()) };
    if values.len() > capacity {
        return Err(Failure::new(
            FwStatus::BufferTooSmall,
            format!(
                "{what}: the buffer holds {capacity}, {} are needed (written to out_count)",
                values.len()
            ),
        ));
    }
    if values.is_empty() {
        return Ok(());
    }
    if out.is_null() {
        return Err(Failure::null("out"));
    }
    for (i, v) in values.iter().enumerate() {
        // SAFETY: i < values.len() <= capacity, the buffer's length by the caller's contract.
        unsafe { out.add(i).write(*v) };
    }
    Ok(())
}

fn id_of(id: u32) -> usize {
    id as usize
}

fn vec3(v: DVec3) -> FwVec3 {
    FwVec3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn dvec3(v: FwVec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

fn quat(q: DQuat) -> FwQuat {
    FwQuat {
        x: q.x,
        y: q.y,
        z: q.z,
        w: q.w,
    }
}

fn support_code(s: SupportBody) -> i32 {
    match s {
        SupportBody::Ground => FW_SUPPORT_GROUND,
        SupportBody::Plank(k) => i32::try_from(k).unwrap_or(i32::MAX),
    }
}

fn foot_frame(f: &FootFrame) -> FwFootFrame {
    FwFootFrame {
        pos_m: vec3(f.pos_world),
        hip_m: vec3(f.hip_pos_world),
        surface_normal: vec3(f.surface_normal),
        impulse_n_s: vec3(f.impulse_n_s),
        yaw_rad: f.yaw_rad,
        leg_length_m: f.leg_length_m,
        contact: match f.contact {
            FootContact::Stance => FW_CONTACT_STANCE,
            FootContact::Swing => FW_CONTACT_SWING,
            FootContact::Flight => FW_CONTACT_FLIGHT,
        },
        slipping: u32::from(f.slipping),
        support: support_code(f.support),
    }
}

fn character_frame(f: &CharacterFrame, goal_reached: bool) -> FwCharacterFrame {
    let (phase, swing_foot) = match f.phase {
        GaitPhase::Standing => (FW_PHASE_STANDING, -1),
        GaitPhase::Stepping { swing } => (FW_PHASE_STEPPING, swing.index() as i32),
        GaitPhase::Flight => (FW_PHASE_FLIGHT, -1),
    };
    FwCharacterFrame {
        time_s: f.time_s,
        com_m: vec3(f.com_pos_world),
        com_velocity_mps: vec3(f.com_vel_world),
        orientation: quat(f.orientation),
        angular_velocity_rps: vec3(f.ang_vel_world),
        feet: [foot_frame(&f.feet[0]), foot_frame(&f.feet[1])],
        heading_rad: f.heading_rad,
        leg_rest_length_m: f.leg_rest_length_m,
        fall_time_s: f.fall_time_s.unwrap_or(0.0),
        phase,
        swing_foot,
        steps: f.steps,
        slips: f.slips,
        fallen: u32::from(f.fall_time_s.is_some()),
        goal_reached: u32::from(goal_reached),
    }
}

fn footstep_event(e: &FootstepEvent) -> FwFootstepEvent {
    FwFootstepEvent {
        time_s: e.time_s,
        pos_m: vec3(e.pos_world),
        character: u32::try_from(e.character).unwrap_or(u32::MAX),
        foot: e.foot.index() as u32,
        kind: match e.kind {
            FootstepKind::Touchdown => FW_EVENT_TOUCHDOWN,
            FootstepKind::LiftOff => FW_EVENT_LIFT_OFF,
        },
        support: support_code(e.support),
    }
}

/// A whole, non-negative count given as a double (a terrain parameter).
fn whole_count(field: &str, value: f64) -> Result<u32, Failure> {
    if value.is_finite() && value >= 0.0 && value.fract() == 0.0 && value <= u32::MAX as f64 {
        Ok(value as u32)
    } else {
        Err(Failure::invalid(format!(
            "invalid `{field}` = {value}: allowed a whole number >= 0"
        )))
    }
}

/// The core's terrain piece for a C description (the core validates the values when the
/// world is built).
///
/// # Safety
/// `piece.heights` is NULL or points to `piece.heights_len` values that live for the call.
unsafe fn terrain_piece(index: usize, piece: &FwTerrainPiece) -> Result<TerrainPiece, Failure> {
    let p = piece.params;
    let field = |name: &str| format!("terrain[{index}].{name}");
    Ok(match piece.kind {
        FW_TERRAIN_FLAT => TerrainPiece::Flat { height_m: p[0] },
        FW_TERRAIN_BLOCK => TerrainPiece::Block {
            min_xz: DVec2::new(p[0], p[1]),
            max_xz: DVec2::new(p[2], p[3]),
            top_m: p[4],
        },
        FW_TERRAIN_RAMP => TerrainPiece::Ramp {
            start_xz: DVec2::new(p[0], p[1]),
            heading_rad: p[2],
            angle_rad: p[3],
            up_length_m: p[4],
            top_length_m: p[5],
            down_length_m: p[6],
        },
        FW_TERRAIN_STAIRS => TerrainPiece::Stairs {
            start_xz: DVec2::new(p[0], p[1]),
            heading_rad: p[2],
            rise_m: p[3],
            run_m: p[4],
            steps_up: whole_count(&field("steps_up"), p[5])?,
            top_length_m: p[6],
            steps_down: whole_count(&field("steps_down"), p[7])?,
        },
        FW_TERRAIN_HILLS => TerrainPiece::Hills {
            amplitude_m: p[0],
            wavelength_m: p[1],
            offset_m: p[2],
        },
        FW_TERRAIN_GRID => {
            let nx = whole_count(&field("nx"), p[3])? as usize;
            let nz = whole_count(&field("nz"), p[4])? as usize;
            // SAFETY: the caller's contract on `heights`.
            let heights = unsafe { slice_in(piece.heights, piece.heights_len, &field("heights")) }?;
            if nx.checked_mul(nz) != Some(heights.len()) {
                return Err(Failure::invalid(format!(
                    "invalid `{}` = {}: allowed nx * nz = {nx} * {nz} values",
                    field("heights_len"),
                    heights.len()
                )));
            }
            TerrainPiece::Grid {
                origin_xz: DVec2::new(p[0], p[1]),
                cell_m: p[2],
                nx,
                nz,
                heights_m: heights.to_vec(),
            }
        }
        kind => {
            return Err(Failure::invalid(format!(
                "invalid `{}` = {kind}: allowed FW_TERRAIN_FLAT (0) to FW_TERRAIN_GRID (5)",
                field("kind")
            )))
        }
    })
}

// ---------------------------------------------------------------------------------------
// Handles and errors.

/// Creates a world: flat ground at height 0, time step 0.01 s, no characters. Load a
/// scenario into it ([`fw_world_load_builtin`], [`fw_world_load_toml`]) or describe an empty
/// one ([`fw_world_load_empty`]). Release it with [`fw_world_free`].
///
/// # Safety
/// `out_world` is NULL or writable for one pointer.
#[no_mangle]
pub unsafe extern "C" fn fw_world_new(out_world: *mut *mut FwWorld) -> FwStatus {
    if out_world.is_null() {
        return FwStatus::NullPointer;
    }
    let made = catch_unwind(|| Simulation::new(WorldParams::default()));
    match made {
        Ok(Ok(sim)) => {
            let world = Box::new(FwWorld {
                sim,
                last_error: CString::default(),
                poisoned: false,
            });
            // SAFETY: checked non-NULL above, writable by the caller's contract.
            unsafe { out_world.write(Box::into_raw(world)) };
            FwStatus::Ok
        }
        // The default parameters are valid; a failure here is a bug, reported, not a crash.
        Ok(Err(_)) | Err(_) => FwStatus::Panic,
    }
}

/// Releases a world and everything it owns (strings returned by [`fw_last_error`]
/// included). NULL is ignored. The handle must not be used afterwards.
///
/// # Safety
/// `world` is NULL or a handle from [`fw_world_new`] not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fw_world_free(world: *mut FwWorld) {
    if !world.is_null() {
        // SAFETY: a live handle from Box::into_raw in fw_world_new, freed once.
        drop(unsafe { Box::from_raw(world) });
    }
}

/// The message of the last call on `world` that failed, or "" if the last call succeeded.
/// The string belongs to the world: valid until the next call on it or [`fw_world_free`].
/// For a NULL world it returns a static message.
///
/// # Safety
/// `world` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_last_error(world: *const FwWorld) -> *const c_char {
    // SAFETY: NULL or a live handle by the caller's contract.
    match unsafe { world.as_ref() } {
        Some(w) => w.last_error.as_ptr(),
        None => c"world is NULL".as_ptr(),
    }
}

/// A static name of a status code ("FW_STATUS_OK", ...); "unknown status" for a value that
/// is none of them. Takes an `int` so that any value a caller holds is safe to pass.
#[no_mangle]
pub extern "C" fn fw_status_name(status: i32) -> *const c_char {
    const NAMES: [(FwStatus, &CStr); 10] = [
        (FwStatus::Ok, c"FW_STATUS_OK"),
        (FwStatus::NullPointer, c"FW_STATUS_NULL_POINTER"),
        (FwStatus::InvalidArgument, c"FW_STATUS_INVALID_ARGUMENT"),
        (FwStatus::UnknownId, c"FW_STATUS_UNKNOWN_ID"),
        (FwStatus::BufferTooSmall, c"FW_STATUS_BUFFER_TOO_SMALL"),
        (FwStatus::Scenario, c"FW_STATUS_SCENARIO"),
        (FwStatus::Diverged, c"FW_STATUS_DIVERGED"),
        (FwStatus::Pose, c"FW_STATUS_POSE"),
        (FwStatus::InvalidUtf8, c"FW_STATUS_INVALID_UTF8"),
        (FwStatus::Panic, c"FW_STATUS_PANIC"),
    ];
    NAMES
        .iter()
        .find(|(s, _)| *s as i32 == status)
        .map_or(c"unknown status", |(_, name)| name)
        .as_ptr()
}

// ---------------------------------------------------------------------------------------
// Building a world.

/// Replaces the world's content by the built-in scenario `name` ("walk_path", ...) at time
/// 0, with its timed commands. On error the world is unchanged.
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_builtin(
    world: *mut FwWorld,
    name: *const c_char,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            w.sim = Simulation::from_builtin(name)?;
            Ok(())
        })
    }
}

/// Replaces the world's content by the scenario in `toml_text` (the format of the
/// repository's `scenarios/`), at time 0 with its timed commands. `source_name` names it in
/// error messages (`source:line:col: ...`); NULL gives "scenario.toml". On error the world
/// is unchanged.
///
/// # Safety
/// `world` is a live handle; `toml_text` a NUL-terminated string; `source_name` NULL or one.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_toml(
    world: *mut FwWorld,
    toml_text: *const c_char,
    source_name: *const c_char,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let text = str_in(toml_text, "toml_text")?;
            let source = if source_name.is_null() {
                "scenario.toml"
            } else {
                str_in(source_name, "source_name")?
            };
            w.sim = Simulation::from_toml(text, source)?;
            Ok(())
        })
    }
}

/// Replaces the world's content by an empty world (no characters) of `desc` (NULL: the
/// defaults) on the terrain of `piece_count` pieces (0: flat ground at height 0). On error
/// the world is unchanged.
///
/// # Safety
/// `world` is a live handle; `desc` NULL or one struct; `pieces` NULL (count 0) or
/// `piece_count` structs.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_empty(
    world: *mut FwWorld,
    desc: *const FwWorldDesc,
    pieces: *const FwTerrainPiece,
    piece_count: usize,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let mut params = WorldParams::default();
            if let Some(d) = desc.as_ref() {
                params.dt_s = d.dt_s;
                params.gravity_mps2 = d.gravity_mps2;
            }
            let pieces = slice_in(pieces, piece_count, "pieces")?;
            params.terrain = Terrain {
                pieces: pieces
                    .iter()
                    .enumerate()
                    .map(|(i, p)| terrain_piece(i, p))
                    .collect::<Result<_, _>>()?,
            };
            w.sim = Simulation::new(params)?;
            Ok(())
        })
    }
}

/// Writes the defaults of a character's start (at the origin, heading +Z, straight legs, at
/// rest) to `out_init`.
///
/// # Safety
/// `out_init` is NULL or writable for one struct.
#[no_mangle]
pub unsafe extern "C" fn fw_character_init_default(out_init: *mut FwCharacterInit) -> FwStatus {
    let d = CharacterInit::default();
    let init = FwCharacterInit {
        position_x: d.position_xz.x,
        position_z: d.position_xz.y,
        heading_rad: d.heading_rad,
        leg_length_fraction: d.leg_length_fraction,
        drop_height_m: d.drop_height_m,
        velocity_mps: vec3(d.velocity_mps),
        angular_velocity_rps: vec3(d.angular_velocity_rps),
    };
    // SAFETY: the caller's contract on `out_init`.
    match unsafe { write_out(out_init, init, "out_init") } {
        Ok(()) => FwStatus::Ok,
        Err(f) => f.status,
    }
}

/// Adds a character to the world and writes its id to `out_id`. `init` (NULL: the defaults
/// of [`fw_character_init_default`]) says where and how it starts; its parameters are the
/// defaults with `param_count` of them set by name, `param_names[i]` to `param_values[i]`
/// (the scenario format's keys: "mass_kg", "leg_rest_length_m", "friction_coefficient",
/// "leg.impulse.restitution", "leg.spring_damper.frequency_hz", ...; a flag as 0 or 1). As in
/// a scenario file, the defaults follow a given leg length and a `leg.spring_damper.*` name
/// selects the spring-damper leg. An unknown name or a value out of range is
/// `FW_STATUS_INVALID_ARGUMENT` naming it, and no character is added. The character is
/// steered by the host's commands (it has no scenario commands).
///
/// # Safety
/// `world` is a live handle; `init` NULL or one struct; `param_names` and `param_values`
/// NULL (count 0) or `param_count` entries (the names NUL-terminated strings); `out_id`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_add_character(
    world: *mut FwWorld,
    init: *const FwCharacterInit,
    param_names: *const *const c_char,
    param_values: *const f64,
    param_count: usize,
    out_id: *mut u32,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            if out_id.is_null() {
                return Err(Failure::null("out_id"));
            }
            let names = slice_in(param_names, param_count, "param_names")?;
            let values = slice_in(param_values, param_count, "param_values")?;
            let mut pairs = Vec::with_capacity(param_count);
            for (i, (&name, &value)) in names.iter().zip(values).enumerate() {
                pairs.push((str_in(name, &format!("param_names[{i}]"))?, value));
            }
            let params = Simulation::character_params_from(&pairs)?;
            let init = match init.as_ref() {
                None => CharacterInit::default(),
                Some(i) => CharacterInit {
                    position_xz: DVec2::new(i.position_x, i.position_z),
                    heading_rad: i.heading_rad,
                    leg_length_fraction: i.leg_length_fraction,
                    drop_height_m: i.drop_height_m,
                    velocity_mps: dvec3(i.velocity_mps),
                    angular_velocity_rps: dvec3(i.angular_velocity_rps),
                },
            };
            if w.sim.character_count() >= u32::MAX as usize {
                return Err(Failure::invalid(
                    "the world holds the most characters ids can name",
                ));
            }
            let id = w.sim.add_character(params, init)?;
            write_out(out_id, id as u32, "out_id")
        })
    }
}

/// Sets one parameter of character `id` by name (the names of [`fw_world_add_character`]),
/// checked against its range and with the others; mass and body kind stay as built. On
/// error nothing changes.
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fw_character_set_param(
    world: *mut FwWorld,
    id: u32,
    name: *const c_char,
    value: f64,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            Ok(w.sim.set_param(id_of(id), name, value)?)
        })
    }
}

/// Writes one parameter of character `id`, by name, to `out_value` (a flag as 0 or 1).
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string; `out_value` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_get_param(
    world: *mut FwWorld,
    id: u32,
    name: *const c_char,
    out_value: *mut f64,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            let value = w.sim.param(id_of(id), name)?;
            write_out(out_value, value, "out_value")
        })
    }
}

// ---------------------------------------------------------------------------------------
// Commands and disturbances.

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

// ---------------------------------------------------------------------------------------
// Stepping and reading.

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

/// Writes the number of characters (ids `0 .. count - 1`) to `out_count`.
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
                .zip(w.sim.world().characters())
                .map(|(f, c)| character_frame(&f, c.state.goal_reached))
                .collect();
            write_all(&frames, out, capacity, out_count, "frames")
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

/// Writes joint `joint`'s name ("hips", "left_knee", ...) as a NUL-terminated string to
/// `out` (`capacity` bytes) and its length without the NUL to `out_len`; too small: only the
/// length, and `FW_STATUS_BUFFER_TOO_SMALL` (`capacity` must be at least `len + 1`).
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

/// Writes character `id`'s full-body pose now (`footwork_anim::pose_from_frame`: two-bone
/// leg IK to the simulated feet, arm swing, level head), one [`FwJointPose`] per joint in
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
            let skeleton = w.sim.skeleton(id)?;
            let pose = w.sim.pose(id)?;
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
