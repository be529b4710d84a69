//! The caller's memory: borrowing strings and arrays passed in, writing out-parameters and
//! output buffers, each checked for NULL and size first.

use std::ffi::{c_char, CStr};

use crate::handle::{CallResult, Failure};
use crate::FwStatus;

/// The string at `p`, borrowed for the call.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string that lives for the call.
pub(crate) unsafe fn str_in<'a>(p: *const c_char, name: &str) -> Result<&'a str, Failure> {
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
pub(crate) unsafe fn slice_in<'a, T>(
    p: *const T,
    len: usize,
    name: &str,
) -> Result<&'a [T], Failure> {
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
pub(crate) unsafe fn write_out<T>(p: *mut T, value: T, name: &str) -> CallResult {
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
pub(crate) unsafe fn write_all<T: Copy>(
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

pub(crate) fn id_of(id: u32) -> usize {
    id as usize
}
