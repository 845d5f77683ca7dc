//! The online exploration/exploitation detector: labels a velocity stream (the navigator's own,
//! or a tracked animal's), one sample per tick, without seeing the navigator's phase.
#![allow(unsafe_code)] // `#[unsafe(no_mangle)]` on the exported functions.

use crate::config::MothnavDetectorConfig;
use crate::status::{InitError, MothnavConfigError, MothnavStatus};
use crate::storage::{self, Slot, fits};
use crate::vector::{MothnavEePhase, MothnavVec3F32, MothnavVec3Q16};
use core::ffi::c_void;
use mothnav_navigator::{Detector, Fix, Scalar};

/// Bytes of storage a `float` detector needs.
pub const MOTHNAV_DETECTOR_F32_SIZE: usize = 64;
/// Alignment of a `float` detector's storage, bytes.
pub const MOTHNAV_DETECTOR_F32_ALIGN: usize = 8;
/// Bytes of storage a Q16.16 detector needs.
pub const MOTHNAV_DETECTOR_Q16_SIZE: usize = 64;
/// Alignment of a Q16.16 detector's storage, bytes.
pub const MOTHNAV_DETECTOR_Q16_ALIGN: usize = 8;

/// A `float` detector in caller storage (opaque; a handle from `mothnav_detector_f32_init`).
pub struct MothnavDetectorF32(Detector<f32>);
/// A Q16.16 detector in caller storage (opaque; a handle from `mothnav_detector_q16_init`).
pub struct MothnavDetectorQ16(Detector<Fix>);

impl Slot for MothnavDetectorF32 {
    const SIZE: usize = MOTHNAV_DETECTOR_F32_SIZE;
    const ALIGN: usize = MOTHNAV_DETECTOR_F32_ALIGN;
}
impl Slot for MothnavDetectorQ16 {
    const SIZE: usize = MOTHNAV_DETECTOR_Q16_SIZE;
    const ALIGN: usize = MOTHNAV_DETECTOR_Q16_ALIGN;
}
const _: () = assert!(fits::<MothnavDetectorF32>(
    MOTHNAV_DETECTOR_F32_SIZE,
    MOTHNAV_DETECTOR_F32_ALIGN
));
const _: () = assert!(fits::<MothnavDetectorQ16>(
    MOTHNAV_DETECTOR_Q16_SIZE,
    MOTHNAV_DETECTOR_Q16_ALIGN
));

/// Reads and validates `config` and builds the detector for samples `dt` seconds apart.
///
/// # Safety
/// `config` must be null or valid for reads of a `MothnavDetectorConfig`.
unsafe fn build<S: Scalar>(
    config: *const MothnavDetectorConfig,
    dt: f32,
) -> Result<Detector<S>, InitError> {
    // SAFETY: forwarded contract.
    let c = unsafe { storage::read(config) }?;
    Ok(Detector::new(&c.into(), dt)?)
}

/// Validates `*config` and places a `float` detector (starting in Explore) for samples `dt`
/// seconds apart into `storage` (`MOTHNAV_DETECTOR_F32_SIZE` bytes, aligned to
/// `MOTHNAV_DETECTOR_F32_ALIGN`); `*out` is the handle.
///
/// # Safety
/// `storage` must be null or valid for writes of `size` bytes and used only through the handle
/// afterwards; `config` null or readable; `error` and `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_detector_f32_init(
    storage: *mut c_void,
    size: usize,
    config: *const MothnavDetectorConfig,
    dt: f32,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavDetectorF32,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            build(config, dt).map(MothnavDetectorF32)
        })
    }
}

/// As `mothnav_detector_f32_init`, for a Q16.16 detector (`MOTHNAV_DETECTOR_Q16_*`).
///
/// # Safety
/// As `mothnav_detector_f32_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_detector_q16_init(
    storage: *mut c_void,
    size: usize,
    config: *const MothnavDetectorConfig,
    dt: f32,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavDetectorQ16,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            build(config, dt).map(MothnavDetectorQ16)
        })
    }
}

/// Feeds one velocity sample (m/s) and writes its label to `*out`. A non-finite sample is
/// skipped (the label stays).
///
/// # Safety
/// `detector` must be null or a handle from `mothnav_detector_f32_init` whose storage is still
/// valid, not used concurrently; `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_detector_f32_push(
    detector: *mut MothnavDetectorF32,
    velocity: MothnavVec3F32,
    out: *mut MothnavEePhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (d, out) = unsafe { storage::state_mut_and_out(detector, out) }?;
        out.write(d.0.push(velocity.into()).into());
        Ok(())
    })
}

/// Feeds one Q16.16 velocity sample (see `mothnav_detector_f32_push`).
///
/// # Safety
/// As `mothnav_detector_f32_push`, with a handle from `mothnav_detector_q16_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_detector_q16_push(
    detector: *mut MothnavDetectorQ16,
    velocity: MothnavVec3Q16,
    out: *mut MothnavEePhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (d, out) = unsafe { storage::state_mut_and_out(detector, out) }?;
        out.write(d.0.push(velocity.into()).into());
        Ok(())
    })
}

/// The current label.
///
/// # Safety
/// `detector` must be null or a handle from `mothnav_detector_f32_init` whose storage is still
/// valid; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_detector_f32_phase(
    detector: *const MothnavDetectorF32,
    out: *mut MothnavEePhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (d, out) = unsafe { storage::state_ref_and_out(detector, out) }?;
        out.write(d.0.phase().into());
        Ok(())
    })
}

/// The current label of a Q16.16 detector.
///
/// # Safety
/// As `mothnav_detector_f32_phase`, with a handle from `mothnav_detector_q16_init`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_detector_q16_phase(
    detector: *const MothnavDetectorQ16,
    out: *mut MothnavEePhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (d, out) = unsafe { storage::state_ref_and_out(detector, out) }?;
        out.write(d.0.phase().into());
        Ok(())
    })
}
