//! The navigator: `init` from a [`MothnavNavigatorConfig`], one `step` per control tick, and
//! the current `phase`; in `float` and in Q16.16.
#![allow(unsafe_code)] // `#[unsafe(no_mangle)]` on the exported functions.

use crate::config::MothnavNavigatorConfig;
use crate::status::{InitError, MothnavConfigError, MothnavStatus};
use crate::storage::{self, Slot, fits};
use crate::vector::{MothnavPhase, MothnavVec3F32, MothnavVec3Q16};
use core::ffi::c_void;
use mothnav_navigator::{Command, Fix, Navigator, Scalar, Sense};
use rand_xoshiro::Xoshiro128PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

/// The navigator's generator, as in the golden run and the firmware.
pub(crate) type Rng = Xoshiro128PlusPlus;

/// Bytes of storage a `float` navigator needs.
pub const MOTHNAV_NAVIGATOR_F32_SIZE: usize = 192;
/// Alignment of a `float` navigator's storage, bytes.
pub const MOTHNAV_NAVIGATOR_F32_ALIGN: usize = 8;
/// Bytes of storage a Q16.16 navigator needs.
pub const MOTHNAV_NAVIGATOR_Q16_SIZE: usize = 192;
/// Alignment of a Q16.16 navigator's storage, bytes.
pub const MOTHNAV_NAVIGATOR_Q16_ALIGN: usize = 8;

/// A `float` navigator in caller storage (opaque; a handle from `mothnav_navigator_f32_init`).
pub struct MothnavNavigatorF32(Navigator<f32, Rng>);
/// A Q16.16 navigator in caller storage (opaque; a handle from `mothnav_navigator_q16_init`).
pub struct MothnavNavigatorQ16(Navigator<Fix, Rng>);

impl Slot for MothnavNavigatorF32 {
    const SIZE: usize = MOTHNAV_NAVIGATOR_F32_SIZE;
    const ALIGN: usize = MOTHNAV_NAVIGATOR_F32_ALIGN;
}
impl Slot for MothnavNavigatorQ16 {
    const SIZE: usize = MOTHNAV_NAVIGATOR_Q16_SIZE;
    const ALIGN: usize = MOTHNAV_NAVIGATOR_Q16_ALIGN;
}
const _: () = assert!(fits::<MothnavNavigatorF32>(
    MOTHNAV_NAVIGATOR_F32_SIZE,
    MOTHNAV_NAVIGATOR_F32_ALIGN
));
const _: () = assert!(fits::<MothnavNavigatorQ16>(
    MOTHNAV_NAVIGATOR_Q16_SIZE,
    MOTHNAV_NAVIGATOR_Q16_ALIGN
));

/// One tick of sensor input, `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MothnavSenseF32 {
    /// The odor sensor, already thresholded: `true` = odor detected this tick.
    pub odor: bool,
    /// Locally sensed wind velocity, m/s (zero or non-finite readings keep the last good
    /// direction).
    pub wind: MothnavVec3F32,
}

/// One tick of sensor input, Q16.16.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MothnavSenseQ16 {
    /// The odor sensor, already thresholded: `true` = odor detected this tick.
    pub odor: bool,
    /// Locally sensed wind velocity, m/s in Q16.16 (a zero reading keeps the last good
    /// direction).
    pub wind: MothnavVec3Q16,
}

/// One tick of output, `float`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MothnavCommandF32 {
    /// Desired ground velocity, m/s; always finite, its norm at most the configured speed.
    pub velocity: MothnavVec3F32,
    /// The phase that produced this command.
    pub phase: MothnavPhase,
}

/// One tick of output, Q16.16.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MothnavCommandQ16 {
    /// Desired ground velocity, m/s in Q16.16; its norm at most the configured speed.
    pub velocity: MothnavVec3Q16,
    /// The phase that produced this command.
    pub phase: MothnavPhase,
}

impl From<MothnavSenseF32> for Sense<f32> {
    #[inline]
    fn from(s: MothnavSenseF32) -> Self {
        Self {
            odor: s.odor,
            wind: s.wind.into(),
        }
    }
}

impl From<MothnavSenseQ16> for Sense<Fix> {
    #[inline]
    fn from(s: MothnavSenseQ16) -> Self {
        Self {
            odor: s.odor,
            wind: s.wind.into(),
        }
    }
}

impl From<Command<f32>> for MothnavCommandF32 {
    #[inline]
    fn from(c: Command<f32>) -> Self {
        Self {
            velocity: c.velocity.into(),
            phase: c.phase.into(),
        }
    }
}

impl From<Command<Fix>> for MothnavCommandQ16 {
    #[inline]
    fn from(c: Command<Fix>) -> Self {
        Self {
            velocity: c.velocity.into(),
            phase: c.phase.into(),
        }
    }
}

impl From<Sense<f32>> for MothnavSenseF32 {
    #[inline]
    fn from(s: Sense<f32>) -> Self {
        Self {
            odor: s.odor,
            wind: s.wind.into(),
        }
    }
}

impl From<MothnavCommandF32> for Command<f32> {
    #[inline]
    fn from(c: MothnavCommandF32) -> Self {
        Self {
            velocity: c.velocity.into(),
            phase: c.phase.into(),
        }
    }
}

impl From<Sense<Fix>> for MothnavSenseQ16 {
    #[inline]
    fn from(s: Sense<Fix>) -> Self {
        Self {
            odor: s.odor,
            wind: s.wind.into(),
        }
    }
}

impl From<MothnavCommandQ16> for Command<Fix> {
    #[inline]
    fn from(c: MothnavCommandQ16) -> Self {
        Self {
            velocity: c.velocity.into(),
            phase: c.phase.into(),
        }
    }
}

/// Validates `c` and builds the navigator it describes (also the pilot's navigator).
pub(crate) fn from_config<S: Scalar>(
    c: &MothnavNavigatorConfig,
) -> Result<Navigator<S, Rng>, InitError> {
    let rust = c.to_rust()?;
    Ok(Navigator::new(&rust, c.dt, Rng::seed_from_u64(c.seed))?)
}

/// Reads and validates `config` and builds the navigator it describes.
///
/// # Safety
/// `config` must be null or valid for reads of a `MothnavNavigatorConfig`.
unsafe fn build<S: Scalar>(
    config: *const MothnavNavigatorConfig,
) -> Result<Navigator<S, Rng>, InitError> {
    // SAFETY: forwarded contract.
    from_config(&unsafe { storage::read(config) }?)
}

/// Validates `*config` and places a `float` navigator in the Wait phase into `storage`
/// (`size` bytes, at least `MOTHNAV_NAVIGATOR_F32_SIZE`, aligned to
/// `MOTHNAV_NAVIGATOR_F32_ALIGN`); on success `*out` is the handle. An invalid configuration
/// returns `MOTHNAV_STATUS_INVALID_CONFIG` and, if `error` is not null, describes it there.
///
/// # Safety
/// `storage` must be null or valid for writes of `size` bytes and used only through the handle
/// afterwards; `config` null or readable; `error` and `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_navigator_f32_init(
    storage: *mut c_void,
    size: usize,
    config: *const MothnavNavigatorConfig,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavNavigatorF32,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            build(config).map(MothnavNavigatorF32)
        })
    }
}

/// As `mothnav_navigator_f32_init`, for a Q16.16 navigator (`MOTHNAV_NAVIGATOR_Q16_*`). The
/// configuration is the same `float` struct: it is validated and converted once.
///
/// # Safety
/// As `mothnav_navigator_f32_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_navigator_q16_init(
    storage: *mut c_void,
    size: usize,
    config: *const MothnavNavigatorConfig,
    error: *mut MothnavConfigError,
    out: *mut *mut MothnavNavigatorQ16,
) -> MothnavStatus {
    // SAFETY: forwarded contract.
    unsafe {
        storage::init(storage, size, error, out, || {
            build(config).map(MothnavNavigatorQ16)
        })
    }
}

/// One control tick: reads `sense`, writes the desired velocity and its phase to `*out`.
///
/// # Safety
/// `nav` must be null or a handle from `mothnav_navigator_f32_init` whose storage is still
/// valid, not used concurrently; `out` null or writable.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_navigator_f32_step(
    nav: *mut MothnavNavigatorF32,
    sense: MothnavSenseF32,
    out: *mut MothnavCommandF32,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (nav, out) = unsafe { storage::state_mut_and_out(nav, out) }?;
        out.write(nav.0.step(sense.into()).into());
        Ok(())
    })
}

/// One control tick of a Q16.16 navigator (see `mothnav_navigator_f32_step`).
///
/// # Safety
/// As `mothnav_navigator_f32_step`, with a handle from `mothnav_navigator_q16_init`.
#[unsafe(no_mangle)]
#[inline(never)]
pub unsafe extern "C" fn mothnav_navigator_q16_step(
    nav: *mut MothnavNavigatorQ16,
    sense: MothnavSenseQ16,
    out: *mut MothnavCommandQ16,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (nav, out) = unsafe { storage::state_mut_and_out(nav, out) }?;
        out.write(nav.0.step(sense.into()).into());
        Ok(())
    })
}

/// The phase of the last command (`MOTHNAV_PHASE_WAIT` before the first step).
///
/// # Safety
/// `nav` must be null or a handle from `mothnav_navigator_f32_init` whose storage is still
/// valid; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_navigator_f32_phase(
    nav: *const MothnavNavigatorF32,
    out: *mut MothnavPhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (nav, out) = unsafe { storage::state_ref_and_out(nav, out) }?;
        out.write(nav.0.phase().into());
        Ok(())
    })
}

/// The phase of the last command of a Q16.16 navigator.
///
/// # Safety
/// As `mothnav_navigator_f32_phase`, with a handle from `mothnav_navigator_q16_init`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mothnav_navigator_q16_phase(
    nav: *const MothnavNavigatorQ16,
    out: *mut MothnavPhase,
) -> MothnavStatus {
    storage::status(|| {
        // SAFETY: forwarded contract.
        let (nav, out) = unsafe { storage::state_ref_and_out(nav, out) }?;
        out.write(nav.0.phase().into());
        Ok(())
    })
}
