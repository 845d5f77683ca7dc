//! The golden trace: the control tick it exercises and its compact binary format.
//!
//! Shared, word for word, by the firmware and by the host test `tests/golden.rs` (which
//! includes this file with `#[path]`), so both run the same tick and read the same bytes.
//! All multi-byte fields are little-endian. Both files are kept small (about 1.5 KB each for
//! 375 ticks) because they are linked into the firmware image, whose flash bar is 16 KiB.
//!
//! * `trace.bin`: `b"MNT8"`, `u32` tick count `n`, then `n` records of [`SENSE_LEN`] bytes:
//!   `u8` odor (0 or 1), then the wind x, y, z as `i8` in units of 1/256 m/s (±0.5 m/s, a
//!   resolution of 3.9 mm/s; exact in `f32` and in Q16.16), where `i8::MIN` stands for a
//!   non-finite reading (a sensor dropout).
//! * `expected_f32.bin`, `expected_fix.bin`: `b"MNH3"` or `b"MNHX"`, `u32` `n`, then `n`
//!   `u32` digests ([`digest`], FNV-1a) of the tick's 13-byte outcome record
//!   ([`encode_outcome`]): the command velocity x, y, z as the scalar's raw 32 bits
//!   (`f32::to_bits`, or the Q16.16 word), then one byte: bits 0–1 the navigator's phase
//!   (0 wait, 1 exploit, 2 explore), bit 2 the detector's (1 = exploit). A digest instead of
//!   the record cuts the file from 13 to 4 bytes a tick; a wrong outcome still fails at its
//!   own tick, except with probability 2⁻³² per tick.

use mothnav_navigator::{
    Command, Detector, DetectorConfig, EePhase, Fix, Follower, Navigator, NavigatorConfig, Phase,
    Preset, Scalar, Sense, Vec3,
};
use rand_xoshiro::Xoshiro128PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

/// Control period of the golden run, s (the tunnel's 75 Hz tracking rate).
pub const DT: f32 = 1.0 / 75.0;
/// Acceleration bound of the golden run's follower, m/s².
pub const A_MAX: f32 = 2.0;
/// Seed of the navigator's random generator.
pub const SEED: u64 = 7;
/// Bytes per tick in `trace.bin`.
pub const SENSE_LEN: usize = 4;
/// Bytes per tick in the expected files (one digest).
pub const EXPECTED_LEN: usize = 4;
/// Bytes of one outcome record, before it is digested.
pub const OUTCOME_LEN: usize = 13;
/// Wind units per m/s in `trace.bin`.
pub const WIND_PER_MPS: f32 = 256.0;
/// Header length: magic and tick count.
pub const HEADER_LEN: usize = 8;
/// Magic of `trace.bin`.
pub const TRACE_MAGIC: [u8; 4] = *b"MNT8";

/// A scalar with a fixed 32-bit wire representation.
pub trait Wire: Scalar {
    /// Magic of this scalar's expected file.
    const MAGIC: [u8; 4];
    /// The raw bits written to the expected file.
    fn to_wire(self) -> u32;
}

impl Wire for f32 {
    const MAGIC: [u8; 4] = *b"MNH3";
    fn to_wire(self) -> u32 {
        self.to_bits()
    }
}

impl Wire for Fix {
    const MAGIC: [u8; 4] = *b"MNHX";
    fn to_wire(self) -> u32 {
        self.to_bits() as u32
    }
}

/// Navigator + bounded-acceleration follower + online detector: what one control tick runs.
#[derive(Clone, Debug)]
pub struct Pilot<S: Scalar> {
    navigator: Navigator<S, Xoshiro128PlusPlus>,
    follower: Follower<S>,
    detector: Detector<S>,
}

impl<S: Scalar> Pilot<S> {
    /// The golden configuration: the `liberzon` preset, [`DT`], [`A_MAX`], [`SEED`] and the
    /// default detector. `None` only if a constant above is invalid (a bug, caught by the test).
    pub fn golden() -> Option<Self> {
        let cfg = NavigatorConfig::preset(Preset::Liberzon);
        let rng = Xoshiro128PlusPlus::seed_from_u64(SEED);
        Some(Self {
            navigator: Navigator::new(&cfg, DT, rng).ok()?,
            follower: Follower::new(A_MAX, DT).ok()?,
            detector: Detector::new(&DetectorConfig::default(), DT).ok()?,
        })
    }

    /// One control tick: the navigator's command, and the detector's label for the velocity
    /// the follower actually flies.
    #[inline]
    pub fn tick(&mut self, sense: Sense<S>) -> (Command<S>, EePhase) {
        let command = self.navigator.step(sense);
        let velocity = self.follower.step(command.velocity);
        (command, self.detector.push(velocity))
    }
}

/// Decodes one `trace.bin` record.
pub fn decode_sense<S: Scalar>(r: &[u8; SENSE_LEN]) -> Sense<S> {
    let axis = |b: u8| match b as i8 {
        i8::MIN => S::from_f32(f32::NAN),
        v => S::from_f32(f32::from(v) * (1.0 / WIND_PER_MPS)),
    };
    Sense {
        odor: r[0] != 0,
        wind: Vec3::new(axis(r[1]), axis(r[2]), axis(r[3])),
    }
}

/// Encodes one tick's outcome as a 13-byte record (see the module docs).
pub fn encode_outcome<S: Wire>(command: &Command<S>, detected: EePhase) -> [u8; OUTCOME_LEN] {
    let mut out = [0u8; OUTCOME_LEN];
    let v = command.velocity;
    out[0..4].copy_from_slice(&v.x.to_wire().to_le_bytes());
    out[4..8].copy_from_slice(&v.y.to_wire().to_le_bytes());
    out[8..12].copy_from_slice(&v.z.to_wire().to_le_bytes());
    let phase = match command.phase {
        Phase::Wait => 0,
        Phase::Exploit => 1,
        Phase::Explore => 2,
    };
    out[12] = phase | if detected == EePhase::Exploit { 4 } else { 0 };
    out
}

/// 32-bit FNV-1a of `bytes` (offset basis 2166136261, prime 16777619). Not inlined, so that
/// none of it is scheduled into the firmware's measured tick.
#[inline(never)]
pub fn digest(bytes: &[u8]) -> u32 {
    bytes.iter().fold(0x811c_9dc5, |h, &b| {
        (h ^ u32::from(b)).wrapping_mul(0x0100_0193)
    })
}

/// The expected-file entry of one tick: the digest of its outcome record.
pub fn expected_entry<S: Wire>(command: &Command<S>, detected: EePhase) -> [u8; EXPECTED_LEN] {
    digest(&encode_outcome(command, detected)).to_le_bytes()
}

/// The tick count of a file with the given magic, if its header and length are consistent.
pub fn checked_len(file: &[u8], magic: [u8; 4], record: usize) -> Option<usize> {
    let (head, body) = file.split_at_checked(HEADER_LEN)?;
    let (m, n) = head.split_at_checked(4)?;
    let n = u32::from_le_bytes(n.try_into().ok()?) as usize;
    (m == magic && body.len() == n.checked_mul(record)?).then_some(n)
}
