//! Every raw-pointer access of the crate: placing a state into caller storage, borrowing it back
//! through a handle, reading inputs and writing outputs. Each checks for `NULL` and alignment
//! first and reports a [`MothnavStatus`] instead of dereferencing a bad pointer.
#![allow(unsafe_code)]

use crate::status::{InitError, MothnavConfigError, MothnavStatus};
use core::ffi::c_void;
use core::mem::MaybeUninit;

/// A state type that lives in caller storage: the size and alignment published in the header.
pub(crate) trait Slot: Sized {
    /// `MOTHNAV_*_SIZE`: at least `size_of::<Self>()` (checked at compile time by [`fits`]).
    const SIZE: usize;
    /// `MOTHNAV_*_ALIGN`: a multiple of `align_of::<Self>()` (checked by [`fits`]).
    const ALIGN: usize;
}

/// `true` when the published constants hold a `T`; used in `const` assertions next to each
/// [`Slot`] implementation, so a state that outgrows its constants fails to compile.
pub(crate) const fn fits<T>(size: usize, align: usize) -> bool {
    size >= size_of::<T>() && align.is_power_of_two() && align >= align_of::<T>()
}

/// Moves `value` into the caller's `storage` of `size` bytes and returns it as a handle.
///
/// Checks that `storage` is non-null, aligned to `T::ALIGN` and at least `T::SIZE` bytes long,
/// the constants the header promises, so the contract is the same on every target.
///
/// # Safety
/// `storage` must be null or valid for writes of `size` bytes, and not accessed through any
/// other pointer while the returned handle is in use.
pub(crate) unsafe fn place<T: Slot>(
    storage: *mut c_void,
    size: usize,
    value: T,
) -> Result<*mut T, MothnavStatus> {
    if storage.is_null() {
        return Err(MothnavStatus::NullPointer);
    }
    if !(storage as usize).is_multiple_of(T::ALIGN) {
        return Err(MothnavStatus::Misaligned);
    }
    if size < T::SIZE {
        return Err(MothnavStatus::StorageTooSmall);
    }
    let slot = storage.cast::<T>();
    // SAFETY: `slot` is non-null, aligned for `T` (T::ALIGN is a multiple of align_of::<T>()),
    // and the caller guarantees `size ≥ T::SIZE ≥ size_of::<T>()` writable bytes there.
    // `write` does not read or drop the old (possibly uninitialised) contents.
    unsafe { slot.write(value) };
    Ok(slot)
}

/// The state behind `handle`, mutably, and the out-pointer `out`, both checked: the first
/// two lines of every `step`. Two branches on the success path, which runs every control tick;
/// a failure reports the first bad pointer, `handle` before `out`, null before misaligned.
///
/// # Safety
/// `handle` must be null or a handle returned by this type's `init` whose storage is still
/// valid, with no other reference to the state alive during the call; `out` as in [`out`].
#[inline(always)]
pub(crate) unsafe fn state_mut_and_out<'a, T, U>(
    handle: *mut T,
    out: *mut U,
) -> Result<(&'a mut T, &'a mut MaybeUninit<U>), MothnavStatus> {
    if !both_usable(handle, out) {
        return Err(first_fault(handle, out));
    }
    // SAFETY: both non-null and aligned (checked above); the state is initialised and
    // unaliased, `out` writable, by the contract; `MaybeUninit` makes no claim about the
    // current contents of `*out`.
    Ok(unsafe { (&mut *handle, &mut *out.cast::<MaybeUninit<U>>()) })
}

/// As [`state_mut_and_out`], with the state shared (the `phase` and `velocity` getters).
///
/// # Safety
/// As [`state_mut_and_out`], with no mutable reference to the state alive during the call.
#[inline(always)]
pub(crate) unsafe fn state_ref_and_out<'a, T, U>(
    handle: *const T,
    out: *mut U,
) -> Result<(&'a T, &'a mut MaybeUninit<U>), MothnavStatus> {
    if both_usable(handle, out) {
        // SAFETY: as in `state_mut_and_out`, with a shared borrow of the state.
        Ok(unsafe { (&*handle, &mut *out.cast::<MaybeUninit<U>>()) })
    } else {
        Err(first_fault(handle, out))
    }
}

/// Reads an input struct.
///
/// # Safety
/// `input` must be null or valid for reads of a `T`; every bit pattern of the crate's input
/// structs is a valid value (they hold only integers and floats).
pub(crate) unsafe fn read<T: Copy>(input: *const T) -> Result<T, MothnavStatus> {
    checked(input)?;
    // SAFETY: non-null and aligned (checked above), readable by the contract.
    Ok(unsafe { input.read() })
}

/// The out-pointer `out`, checked, ready to be written once the result is known (checking it
/// first means a bad out-pointer fails the call before any state changes).
///
/// # Safety
/// `out` must be null or valid for writes of a `T` during `'a`, and not aliased.
pub(crate) unsafe fn out<'a, T>(out: *mut T) -> Result<&'a mut MaybeUninit<T>, MothnavStatus> {
    checked(out)?;
    // SAFETY: non-null and aligned (checked above), writable by the contract; `MaybeUninit`
    // makes no claim about the current contents.
    Ok(unsafe { &mut *out.cast::<MaybeUninit<T>>() })
}

/// Writes `value` to `out` when `out` is non-null and aligned; does nothing otherwise (for
/// optional out-pointers such as the configuration error and a failed init's handle).
///
/// # Safety
/// As [`out`].
pub(crate) unsafe fn write_optional<T>(out: *mut T, value: T) {
    // SAFETY: forwarded contract; a null or misaligned `out` is skipped.
    if let Ok(slot) = unsafe { self::out(out) } {
        slot.write(value);
    }
}

/// Runs the body of an exported function, turning its `Result` into the status it returns.
#[inline(always)]
pub(crate) fn status(body: impl FnOnce() -> Result<(), MothnavStatus>) -> MothnavStatus {
    match body() {
        Ok(()) => MothnavStatus::Ok,
        Err(s) => s,
    }
}

/// Builds a state with `build` and places it: the body of every `init`. On failure nothing is
/// placed, the handle out-pointer (if usable) is set to null, and an invalid configuration is
/// described in `error` (if given).
///
/// # Safety
/// `storage`/`size` as in [`place`]; `out` and `error` null or valid for writes.
pub(crate) unsafe fn init<T: Slot>(
    storage: *mut c_void,
    size: usize,
    error: *mut MothnavConfigError,
    out: *mut *mut T,
    build: impl FnOnce() -> Result<T, InitError>,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    let result = unsafe { self::out(out) }
        .map_err(InitError::Status)
        .and_then(|slot| {
            let state = build()?;
            // SAFETY: forwarded contract.
            slot.write(unsafe { place(storage, size, state) }?);
            Ok(())
        });
    match result {
        Ok(()) => MothnavStatus::Ok,
        Err(e) => {
            // SAFETY: forwarded contract.
            unsafe { write_optional(out, core::ptr::null_mut()) };
            match e {
                InitError::Status(s) => s,
                InitError::Config(c) => {
                    // SAFETY: forwarded contract.
                    unsafe { write_optional(error, c) };
                    MothnavStatus::InvalidConfig
                }
            }
        }
    }
}

/// Both pointers non-null and aligned for their types: their misaligned low bits OR-ed into one
/// test, and the two null tests combined without a branch between them, so that the success path
/// costs two branches.
#[inline(always)]
fn both_usable<T, U>(a: *const T, b: *const U) -> bool {
    let misaligned = (a.addr() & (align_of::<T>() - 1)) | (b.addr() & (align_of::<U>() - 1));
    misaligned == 0 && !a.is_null() & !b.is_null()
}

/// The status of a failed [`state_mut_and_out`]: the first bad pointer's, `handle` first. Off
/// the tick's path.
#[cold]
#[inline(never)]
fn first_fault<T, U>(handle: *const T, out: *const U) -> MothnavStatus {
    match checked(handle).and(checked(out)) {
        Err(s) => s,
        // Not reached (a caller only asks when one of them is unusable).
        Ok(()) => MothnavStatus::NullPointer,
    }
}

fn checked<T>(ptr: *const T) -> Result<(), MothnavStatus> {
    if ptr.is_null() {
        Err(MothnavStatus::NullPointer)
    } else if !ptr.is_aligned() {
        Err(MothnavStatus::Misaligned)
    } else {
        Ok(())
    }
}
