//! The bounded-acceleration follower: moves an actual velocity toward the navigator's command by
//! at most `a_max·dt` per tick (a set-point shaper for the motor controller).
#![allow(unsafe_code)] // `#[unsafe(no_mangle)]` on the exported functions.

use crate::status::{MothnavConfigError, MothnavStatus};
use crate::storage::{self, Slot, fits};
use crate::vector::{MothnavVec3F32, MothnavVec3Q16};
use core::ffi::c_void;
use mothnav_navigator::{Fix, Follower};

/// Bytes of storage a `float` follower needs.
pub const MOTHNAV_FOLLOWER_F32_SIZE: usize = 32;
/// Alignment of a `float` follower's storage, bytes.
pub const MOTHNAV_FOLLOWER_F32_ALIGN: usize = 8;
/// Bytes of storage a Q16.16 follower needs.
pub const MOTHNAV_FOLLOWER_Q16_SIZE: usize = 32;
/// Alignment of a Q16.16 follower's storage, bytes.
pub const MOTHNAV_FOLLOWER_Q16_ALIGN: usize = 8;

/// A `float` follower in caller storage (opaque; a handle from `mothnav_follower_f32_init`).
pub struct MothnavFollowerF32(Follower<f32>);
/// A Q16.16 follower in caller storage (opaque; a handle from `mothnav_follower_q16_init`).
pub struct MothnavFollowerQ16(Follower<Fix>);

impl Slot for MothnavFollowerF32 {
    const SIZE: usize = MOTHNAV_FOLLOWER_F32_SIZE;
    const ALIGN: usize = MOTHNAV_FOLLOWER_F32_ALIGN;
}
impl Slot for MothnavFollowerQ16 {
    const SIZE: usize = MOTHNAV_FOLLOWER_Q16_SIZE;
    const ALIGN: usize = MOTHNAV_FOLLOWER_Q16_ALIGN;
}
const _: () = assert!(fits::<MothnavFollowerF32>(
    MOTHNAV_FOLLOWER_F32_SIZE,
    MOTHNAV_FOLLOWER_F32_ALIGN
));
const _: () = assert!(fits::<MothnavFollowerQ16>(
    MOTHNAV_FOLLOWER_Q16_SIZE,
    MOTHNAV_FOLLOWER_Q16_ALIGN
));

/// Places a `float` follower at rest into `storage` (`MOTHNAV_FOLLOWER_F32_SIZE` bytes,
/// aligned to `MOTHNAV_FOLLOWER_F32_ALIGN`), with acceleration bound `a_max` (m/s², `> 0`,
/// `INFINITY` for none) and control period `dt` (s, in `[1e-4, 1]`); `*out` is the handle.
///
/// # Safety
/// `storage` must be null or valid for writes of `size` bytes and used only through the handle
/// afterwards; `error` and `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_follower_f32_init(
    storage: *mut c_void,
    size: usize,
    a_max: f32,
    dt: f32,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavFollowerF32,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            Ok(MothnavFollowerF32(Follower::new(a_max, dt)?))
        })
    }
}

/// As `mothnav_follower_f32_init`, for a Q16.16 follower (`MOTHNAV_FOLLOWER_Q16_*`).
///
/// # Safety
/// As `mothnav_follower_f32_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_follower_q16_init(
    storage: *mut c_void,
    size: usize,
    a_max: f32,
    dt: f32,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavFollowerQ16,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            Ok(MothnavFollowerQ16(Follower::new(a_max, dt)?))
        })
    }
}

/// Steps toward `desired` (m/s) and writes the new actual velocity to `*out`. A non-finite
/// `desired` is ignored (the velocity is kept).
///
/// # Safety
/// `follower` must be null or a handle from `mothnav_follower_f32_init` whose storage is still
/// valid, not used concurrently; `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_follower_f32_step(
    follower: *mut MothnavFollowerF32,
    desired: MothnavVec3F32,
    out: *mut MothnavVec3F32,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (f, out) = unsafe { storage::state_mut_and_out(follower, out) }?;
        out.write(f.0.step(desired.into()).into());
        Ok(())
    })
}

/// One step of a Q16.16 follower (see `mothnav_follower_f32_step`).
///
/// # Safety
/// As `mothnav_follower_f32_step`, with a handle from `mothnav_follower_q16_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_follower_q16_step(
    follower: *mut MothnavFollowerQ16,
    desired: MothnavVec3Q16,
    out: *mut MothnavVec3Q16,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (f, out) = unsafe { storage::state_mut_and_out(follower, out) }?;
        out.write(f.0.step(desired.into()).into());
        Ok(())
    })
}

/// The current actual velocity, m/s.
///
/// # Safety
/// `follower` must be null or a handle from `mothnav_follower_f32_init` whose storage is still
/// valid; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_follower_f32_velocity(
    follower: *const MothnavFollowerF32,
    out: *mut MothnavVec3F32,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (f, out) = unsafe { storage::state_ref_and_out(follower, out) }?;
        out.write(f.0.velocity().into());
        Ok(())
    })
}

/// The current actual velocity of a Q16.16 follower, m/s in Q16.16.
///
/// # Safety
/// As `mothnav_follower_f32_velocity`, with a handle from `mothnav_follower_q16_init`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_follower_q16_velocity(
    follower: *const MothnavFollowerQ16,
    out: *mut MothnavVec3Q16,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (f, out) = unsafe { storage::state_ref_and_out(follower, out) }?;
        out.write(f.0.velocity().into());
        Ok(())
    })
}
