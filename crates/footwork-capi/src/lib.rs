//! # footwork-capi
//!
//! The footwork simulation as a native C library: `libfootwork.so` / `.dylib` /
//! `footwork.dll` and `libfootwork.a`, with the header `include/footwork.h` generated from
//! these files by cbindgen (`tests/header.rs` fails when the committed header is stale).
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

// Each group is one module; the order is the header's (cbindgen reads them in this order).
mod handle;

mod types;

mod args;

mod world;

mod commands;

mod frames;

mod poses;

mod rigs;

pub use commands::*;
pub use frames::*;
pub use handle::*;
pub use poses::*;
pub use rigs::*;
pub use types::*;
pub use world::*;
