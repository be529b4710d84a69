//! The world handle, the status codes and the path every call takes: NULL and poison checks,
//! the panic guard, and the message of the last failure ([`fw_last_error`]).

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use footwork_embed::{EmbedError, Simulation, WorldParams};

// The documentation's links.
#[cfg(doc)]
use crate::{fw_world_load_builtin, fw_world_load_empty, fw_world_load_toml};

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
    /// A rig could not be read, mapped or posed (the message names the bone and what is
    /// wrong: a parent after its child, a NaN, a zero scale, a humanoid bone not found), or
    /// a rig pose was asked of a character that has no rig bound.
    Rig = 10,
}

/// A world handle: the simulation and the message of the last failed call. Opaque in C.
pub struct FwWorld {
    pub(crate) sim: Simulation,
    /// The message of the last call's failure (empty after a success).
    last_error: CString,
    /// Set when a call panicked: the simulation may be half-updated and is not used again.
    poisoned: bool,
}

/// A failed call: its status and message.
pub(crate) struct Failure {
    pub(crate) status: FwStatus,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(status: FwStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn null(name: &str) -> Self {
        Self::new(FwStatus::NullPointer, format!("`{name}` is NULL"))
    }

    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        Self::new(FwStatus::InvalidArgument, message)
    }
}

impl From<EmbedError> for Failure {
    fn from(e: EmbedError) -> Self {
        let status = match &e {
            EmbedError::Scenario(_) => FwStatus::Scenario,
            EmbedError::Param(_) => FwStatus::InvalidArgument,
            EmbedError::UnknownId { .. } | EmbedError::Removed { .. } => FwStatus::UnknownId,
            EmbedError::Diverged { .. } => FwStatus::Diverged,
            EmbedError::Skeleton { .. } | EmbedError::Pose { .. } => FwStatus::Pose,
            EmbedError::Rig { .. } | EmbedError::NoRig { .. } => FwStatus::Rig,
        };
        Self::new(status, e.to_string())
    }
}

pub(crate) type CallResult = Result<(), Failure>;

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
pub(crate) unsafe fn with_world(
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
    const NAMES: [(FwStatus, &CStr); 11] = [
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
        (FwStatus::Rig, c"FW_STATUS_RIG"),
    ];
    NAMES
        .iter()
        .find(|(s, _)| *s as i32 == status)
        .map_or(c"unknown status", |(_, name)| name)
        .as_ptr()
}
