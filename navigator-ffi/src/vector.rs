//! Vectors and phases as C sees them, and their conversions to the navigator's types.

use mothnav_navigator::{EePhase, Fix, Phase, Vec3};

/// A 3-vector of `float`s in the source-centred frame (x downwind, y crosswind, z up), m/s.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MothnavVec3F32 {
    /// Downwind component.
    pub x: f32,
    /// Crosswind component.
    pub y: f32,
    /// Vertical component.
    pub z: f32,
}

/// A 3-vector in Q16.16 fixed point: each component is the raw `int32_t` of a value × 65536
/// (range ±32768, resolution 2⁻¹⁶ ≈ 1.5·10⁻⁵), m/s.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MothnavVec3Q16 {
    /// Downwind component, Q16.16 raw bits.
    pub x: i32,
    /// Crosswind component, Q16.16 raw bits.
    pub y: i32,
    /// Vertical component, Q16.16 raw bits.
    pub z: i32,
}

impl From<MothnavVec3F32> for Vec3<f32> {
    #[inline]
    fn from(v: MothnavVec3F32) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl From<Vec3<f32>> for MothnavVec3F32 {
    #[inline]
    fn from(v: Vec3<f32>) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<MothnavVec3Q16> for Vec3<Fix> {
    #[inline]
    fn from(v: MothnavVec3Q16) -> Self {
        Vec3::new(
            Fix::from_bits(v.x),
            Fix::from_bits(v.y),
            Fix::from_bits(v.z),
        )
    }
}

impl From<Vec3<Fix>> for MothnavVec3Q16 {
    #[inline]
    fn from(v: Vec3<Fix>) -> Self {
        Self {
            x: v.x.to_bits(),
            y: v.y.to_bits(),
            z: v.z.to_bits(),
        }
    }
}

/// The navigator's behavioural phase.
/// A 32-bit integer in C, whatever size the C compiler gives an enum (`-fshort-enums`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MothnavPhase {
    /// No odor detected yet.
    Wait = 0,
    /// Surging: odor now or within the hold time.
    Exploit = 1,
    /// Casting to reacquire the plume.
    Explore = 2,
}

impl From<Phase> for MothnavPhase {
    #[inline]
    fn from(p: Phase) -> Self {
        match p {
            Phase::Wait => Self::Wait,
            Phase::Exploit => Self::Exploit,
            Phase::Explore => Self::Explore,
        }
    }
}

impl From<MothnavPhase> for Phase {
    #[inline]
    fn from(p: MothnavPhase) -> Self {
        match p {
            MothnavPhase::Wait => Self::Wait,
            MothnavPhase::Exploit => Self::Exploit,
            MothnavPhase::Explore => Self::Explore,
        }
    }
}

/// The online detector's label.
/// A 32-bit integer in C, whatever size the C compiler gives an enum (`-fshort-enums`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MothnavEePhase {
    /// Casting, hovering or waiting: low upwind alignment.
    Explore = 0,
    /// Surging up the wind.
    Exploit = 1,
}

impl From<EePhase> for MothnavEePhase {
    #[inline]
    fn from(p: EePhase) -> Self {
        match p {
            EePhase::Explore => Self::Explore,
            EePhase::Exploit => Self::Exploit,
        }
    }
}

impl From<MothnavEePhase> for EePhase {
    #[inline]
    fn from(p: MothnavEePhase) -> Self {
        match p {
            MothnavEePhase::Explore => Self::Explore,
            MothnavEePhase::Exploit => Self::Exploit,
        }
    }
}
