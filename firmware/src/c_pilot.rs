//! The golden tick through the C ABI (`--features c-abi`): the same navigator, follower and
//! detector as [`golden::Pilot`](crate::golden::Pilot), driven through `navigator-ffi`'s
//! `extern "C"` functions exactly as C firmware calls them — caller-owned storage, C structs
//! in and out, every status checked — in two ways: [`Combined`], one `mothnav_pilot_*_tick`
//! call a tick, and [`Separate`], the three calls `mothnav_navigator_*_step`,
//! `mothnav_follower_*_step` and `mothnav_detector_*_push`. The exported functions are
//! `#[inline(never)]`, so each is a real call through the C calling convention even under LTO,
//! and the instruction count per tick is what a C caller pays.

use crate::golden::{A_MAX, DT, SEED, Wire};
use core::ffi::c_void;
use core::mem::MaybeUninit;
use core::ptr::null_mut;
use mothnav_ffi::config::{MOTHNAV_PRESET_LIBERZON, mothnav_detector_config_default};
use mothnav_ffi::{
    MothnavCommandF32, MothnavCommandQ16, MothnavConfigError, MothnavDetectorConfig,
    MothnavEePhase, MothnavNavigatorConfig, MothnavPilotTickF32, MothnavPilotTickQ16,
    MothnavSenseF32, MothnavSenseQ16, MothnavStatus, MothnavVec3F32, MothnavVec3Q16, detector,
    follower, mothnav_navigator_config_preset, navigator, pilot,
};
use mothnav_navigator::{Command, EePhase, Fix, Sense, Vec3};

/// Storage for one state, as a C caller declares it (`_Alignas(8) unsigned char buf[N]`).
#[repr(C, align(8))]
pub struct Buffer<const N: usize>(MaybeUninit<[u8; N]>);

impl<const N: usize> Buffer<N> {
    /// Uninitialised storage.
    pub const fn new() -> Self {
        Self(MaybeUninit::uninit())
    }
    fn ptr(&mut self) -> *mut c_void {
        self.0.as_mut_ptr().cast()
    }
}

/// Storage for the navigator, the follower and the detector, owned by the caller and
/// outliving the [`Separate`] that points into it.
pub struct Storage {
    navigator: Buffer<{ navigator::MOTHNAV_NAVIGATOR_F32_SIZE }>,
    follower: Buffer<{ follower::MOTHNAV_FOLLOWER_F32_SIZE }>,
    detector: Buffer<{ detector::MOTHNAV_DETECTOR_F32_SIZE }>,
}

/// Storage for one pilot, outliving the [`Combined`] that points into it.
pub type PilotStorage = Buffer<{ pilot::MOTHNAV_PILOT_F32_SIZE }>;

// The f32 and Q16.16 states share these buffers; the published constants must agree.
const _: () = assert!(
    navigator::MOTHNAV_NAVIGATOR_F32_SIZE == navigator::MOTHNAV_NAVIGATOR_Q16_SIZE
        && follower::MOTHNAV_FOLLOWER_F32_SIZE == follower::MOTHNAV_FOLLOWER_Q16_SIZE
        && detector::MOTHNAV_DETECTOR_F32_SIZE == detector::MOTHNAV_DETECTOR_Q16_SIZE
        && pilot::MOTHNAV_PILOT_F32_SIZE == pilot::MOTHNAV_PILOT_Q16_SIZE
        && pilot::MOTHNAV_PILOT_F32_ALIGN <= 8
        && pilot::MOTHNAV_PILOT_Q16_ALIGN <= 8
        && navigator::MOTHNAV_NAVIGATOR_F32_ALIGN <= 8
        && navigator::MOTHNAV_NAVIGATOR_Q16_ALIGN <= 8
        && follower::MOTHNAV_FOLLOWER_F32_ALIGN <= 8
        && follower::MOTHNAV_FOLLOWER_Q16_ALIGN <= 8
        && detector::MOTHNAV_DETECTOR_F32_ALIGN <= 8
        && detector::MOTHNAV_DETECTOR_Q16_ALIGN <= 8
);

impl Storage {
    /// Uninitialised storage.
    pub const fn new() -> Self {
        Self {
            navigator: Buffer::new(),
            follower: Buffer::new(),
            detector: Buffer::new(),
        }
    }
}

/// A scalar with a C entry point: its handle types and the calls of one tick.
pub trait CAbi: Wire {
    /// Navigator handle.
    type Navigator;
    /// Follower handle.
    type Follower;
    /// Detector handle.
    type Detector;
    /// Initialises the three states in `storage`; `None` on any non-OK status.
    fn init(
        storage: &mut Storage,
        config: &MothnavNavigatorConfig,
        detector: &MothnavDetectorConfig,
    ) -> Option<(
        *mut Self::Navigator,
        *mut Self::Follower,
        *mut Self::Detector,
    )>;
    /// One tick through the three separate C entry points; `None` on any non-OK status.
    ///
    /// # Safety
    /// The handles come from [`CAbi::init`], whose storage is still alive and not aliased.
    unsafe fn tick(pilot: &Separate<Self>, sense: Sense<Self>) -> Option<(Command<Self>, EePhase)>;
}

/// `mothnav_pilot_*_init` for a pilot handle `P`.
type PilotInit<P> = unsafe extern "C" fn(
    *mut c_void,
    usize,
    *const MothnavNavigatorConfig,
    f32,
    *const MothnavDetectorConfig,
    *mut MothnavConfigError,
    *mut *mut P,
) -> MothnavStatus;

/// `mothnav_pilot_*_tick` for a pilot handle `P`, its wind struct `W` and tick struct `O`.
type PilotTick<P, W, O> = unsafe extern "C" fn(*mut P, bool, W, *mut O) -> MothnavStatus;

/// A scalar with a pilot: its C types and its two entry points.
pub trait PilotAbi: Wire {
    /// Pilot handle.
    type Pilot;
    /// The C wind vector.
    type Wind: From<Vec3<Self>>;
    /// The C tick struct.
    type Tick;
    /// `mothnav_pilot_*_init`.
    const INIT: PilotInit<Self::Pilot>;
    /// `mothnav_pilot_*_tick`.
    const TICK: PilotTick<Self::Pilot, Self::Wind, Self::Tick>;
    /// The golden tick's outcome in a tick struct: the command and the detector's label.
    fn outcome(tick: Self::Tick) -> (Command<Self>, EePhase);
}

impl PilotAbi for f32 {
    type Pilot = pilot::MothnavPilotF32;
    type Wind = MothnavVec3F32;
    type Tick = MothnavPilotTickF32;
    const INIT: PilotInit<Self::Pilot> = pilot::mothnav_pilot_f32_init;
    const TICK: PilotTick<Self::Pilot, Self::Wind, Self::Tick> = pilot::mothnav_pilot_f32_tick;
    fn outcome(tick: Self::Tick) -> (Command<Self>, EePhase) {
        (tick.command.into(), tick.label.into())
    }
}

impl PilotAbi for Fix {
    type Pilot = pilot::MothnavPilotQ16;
    type Wind = MothnavVec3Q16;
    type Tick = MothnavPilotTickQ16;
    const INIT: PilotInit<Self::Pilot> = pilot::mothnav_pilot_q16_init;
    const TICK: PilotTick<Self::Pilot, Self::Wind, Self::Tick> = pilot::mothnav_pilot_q16_tick;
    fn outcome(tick: Self::Tick) -> (Command<Self>, EePhase) {
        (tick.command.into(), tick.label.into())
    }
}

/// The golden configuration (`liberzon`, [`DT`], [`SEED`], default detector), built through
/// the C configuration functions.
fn golden_config() -> Option<(MothnavNavigatorConfig, MothnavDetectorConfig)> {
    let mut config = MaybeUninit::<MothnavNavigatorConfig>::uninit();
    let mut detector = MaybeUninit::<MothnavDetectorConfig>::uninit();
    // SAFETY: both out-pointers are valid for writes; they are read only after `Ok`, which
    // means they were written.
    unsafe {
        let s =
            mothnav_navigator_config_preset(MOTHNAV_PRESET_LIBERZON, DT, SEED, config.as_mut_ptr());
        ok(s)?;
        ok(mothnav_detector_config_default(detector.as_mut_ptr()))?;
        Some((config.assume_init(), detector.assume_init()))
    }
}

/// Navigator + follower + detector behind their three C handles: three calls a tick.
pub struct Separate<'a, S: CAbi> {
    navigator: *mut S::Navigator,
    follower: *mut S::Follower,
    detector: *mut S::Detector,
    _storage: core::marker::PhantomData<&'a mut Storage>,
}

impl<'a, S: CAbi> Separate<'a, S> {
    /// The golden configuration (see [`golden_config`], and [`A_MAX`]) in `storage`.
    pub fn golden(storage: &'a mut Storage) -> Option<Self> {
        let (config, detector) = golden_config()?;
        let (navigator, follower, detector) = S::init(storage, &config, &detector)?;
        Some(Self {
            navigator,
            follower,
            detector,
            _storage: core::marker::PhantomData,
        })
    }

    /// One control tick, as [`golden::Pilot::tick`](crate::golden::Pilot::tick); `None` if a
    /// call reports an error (it cannot with these handles).
    #[inline]
    pub fn tick(&mut self, sense: Sense<S>) -> Option<(Command<S>, EePhase)> {
        // SAFETY: the handles come from `S::init` into storage borrowed for `'a`, and `&mut
        // self` rules out aliasing.
        unsafe { S::tick(self, sense) }
    }
}

/// The same three states as one C pilot: one call a tick.
pub struct Combined<'a, S: PilotAbi> {
    pilot: *mut S::Pilot,
    _storage: core::marker::PhantomData<&'a mut PilotStorage>,
}

impl<'a, S: PilotAbi> Combined<'a, S> {
    /// The golden configuration (see [`golden_config`], and [`A_MAX`]) in `storage`.
    pub fn golden(storage: &'a mut PilotStorage) -> Option<Self> {
        let (config, detector) = golden_config()?;
        let mut pilot = null_mut();
        // SAFETY: the buffer holds the published size (the f32 and Q16.16 ones are equal,
        // asserted above) at alignment 8; the out-pointer and configs are valid.
        ok(unsafe {
            let size = pilot::MOTHNAV_PILOT_F32_SIZE;
            (S::INIT)(
                storage.ptr(),
                size,
                &config,
                A_MAX,
                &detector,
                null_mut(),
                &mut pilot,
            )
        })?;
        Some(Self {
            pilot,
            _storage: core::marker::PhantomData,
        })
    }

    /// One control tick, as [`golden::Pilot::tick`](crate::golden::Pilot::tick); `None` if the
    /// call reports an error (it cannot with this handle).
    #[inline]
    pub fn tick(&mut self, sense: Sense<S>) -> Option<(Command<S>, EePhase)> {
        // Uninitialised, as a C caller declares it (`MothnavPilotTickF32 out;`).
        let mut out = MaybeUninit::<S::Tick>::uninit();
        // SAFETY: the handle comes from `S::INIT` into storage borrowed for `'a`, and `&mut
        // self` rules out aliasing; `out` is a local, read only after the call returned `Ok`
        // (which means it was written).
        let out = unsafe {
            ok((S::TICK)(
                self.pilot,
                sense.odor,
                sense.wind.into(),
                out.as_mut_ptr(),
            ))?;
            out.assume_init()
        };
        Some(S::outcome(out))
    }
}

fn ok(s: MothnavStatus) -> Option<()> {
    (s == MothnavStatus::Ok).then_some(())
}

impl CAbi for f32 {
    type Navigator = navigator::MothnavNavigatorF32;
    type Follower = follower::MothnavFollowerF32;
    type Detector = detector::MothnavDetectorF32;

    fn init(
        storage: &mut Storage,
        config: &MothnavNavigatorConfig,
        det: &MothnavDetectorConfig,
    ) -> Option<(
        *mut Self::Navigator,
        *mut Self::Follower,
        *mut Self::Detector,
    )> {
        let (mut n, mut f, mut d) = (null_mut(), null_mut(), null_mut());
        // SAFETY: each buffer holds the published size at alignment 8; the out-pointers and
        // configs are valid.
        unsafe {
            let size = navigator::MOTHNAV_NAVIGATOR_F32_SIZE;
            let nav_buf = storage.navigator.ptr();
            ok(navigator::mothnav_navigator_f32_init(
                nav_buf,
                size,
                config,
                null_mut(),
                &mut n,
            ))?;
            let size = follower::MOTHNAV_FOLLOWER_F32_SIZE;
            let f_buf = storage.follower.ptr();
            ok(follower::mothnav_follower_f32_init(
                f_buf,
                size,
                A_MAX,
                DT,
                null_mut(),
                &mut f,
            ))?;
            let size = detector::MOTHNAV_DETECTOR_F32_SIZE;
            let d_buf = storage.detector.ptr();
            ok(detector::mothnav_detector_f32_init(
                d_buf,
                size,
                det,
                DT,
                null_mut(),
                &mut d,
            ))?;
        }
        Some((n, f, d))
    }

    #[inline]
    unsafe fn tick(pilot: &Separate<Self>, sense: Sense<Self>) -> Option<(Command<Self>, EePhase)> {
        // Uninitialised, as a C caller declares them (`MothnavCommandF32 cmd;`): the calls
        // write them on success and are checked before they are read.
        let mut command = MaybeUninit::<MothnavCommandF32>::uninit();
        let mut velocity = MaybeUninit::<MothnavVec3F32>::uninit();
        let mut label = MaybeUninit::<MothnavEePhase>::uninit();
        let sense: MothnavSenseF32 = sense.into();
        // SAFETY: the handles are valid by this function's contract; the out-pointers are
        // locals, each read only after its call returned `Ok` (which means it was written).
        let (command, label) = unsafe {
            ok(navigator::mothnav_navigator_f32_step(
                pilot.navigator,
                sense,
                command.as_mut_ptr(),
            ))?;
            let command = command.assume_init();
            ok(follower::mothnav_follower_f32_step(
                pilot.follower,
                command.velocity,
                velocity.as_mut_ptr(),
            ))?;
            ok(detector::mothnav_detector_f32_push(
                pilot.detector,
                velocity.assume_init(),
                label.as_mut_ptr(),
            ))?;
            (command, label.assume_init())
        };
        Some((command.into(), label.into()))
    }
}

impl CAbi for Fix {
    type Navigator = navigator::MothnavNavigatorQ16;
    type Follower = follower::MothnavFollowerQ16;
    type Detector = detector::MothnavDetectorQ16;

    fn init(
        storage: &mut Storage,
        config: &MothnavNavigatorConfig,
        det: &MothnavDetectorConfig,
    ) -> Option<(
        *mut Self::Navigator,
        *mut Self::Follower,
        *mut Self::Detector,
    )> {
        let (mut n, mut f, mut d) = (null_mut(), null_mut(), null_mut());
        // SAFETY: as for f32 (the Q16.16 sizes equal the f32 ones, asserted above).
        unsafe {
            let size = navigator::MOTHNAV_NAVIGATOR_Q16_SIZE;
            let nav_buf = storage.navigator.ptr();
            ok(navigator::mothnav_navigator_q16_init(
                nav_buf,
                size,
                config,
                null_mut(),
                &mut n,
            ))?;
            let size = follower::MOTHNAV_FOLLOWER_Q16_SIZE;
            let f_buf = storage.follower.ptr();
            ok(follower::mothnav_follower_q16_init(
                f_buf,
                size,
                A_MAX,
                DT,
                null_mut(),
                &mut f,
            ))?;
            let size = detector::MOTHNAV_DETECTOR_Q16_SIZE;
            let d_buf = storage.detector.ptr();
            ok(detector::mothnav_detector_q16_init(
                d_buf,
                size,
                det,
                DT,
                null_mut(),
                &mut d,
            ))?;
        }
        Some((n, f, d))
    }

    #[inline]
    unsafe fn tick(pilot: &Separate<Self>, sense: Sense<Self>) -> Option<(Command<Self>, EePhase)> {
        // Uninitialised, as a C caller declares them (`MothnavCommandQ16 cmd;`): the calls
        // write them on success and are checked before they are read.
        let mut command = MaybeUninit::<MothnavCommandQ16>::uninit();
        let mut velocity = MaybeUninit::<MothnavVec3Q16>::uninit();
        let mut label = MaybeUninit::<MothnavEePhase>::uninit();
        let sense: MothnavSenseQ16 = sense.into();
        // SAFETY: as for f32.
        let (command, label) = unsafe {
            ok(navigator::mothnav_navigator_q16_step(
                pilot.navigator,
                sense,
                command.as_mut_ptr(),
            ))?;
            let command = command.assume_init();
            ok(follower::mothnav_follower_q16_step(
                pilot.follower,
                command.velocity,
                velocity.as_mut_ptr(),
            ))?;
            ok(detector::mothnav_detector_q16_push(
                pilot.detector,
                velocity.assume_init(),
                label.as_mut_ptr(),
            ))?;
            (command, label.assume_init())
        };
        Some((command.into(), label.into()))
    }
}
