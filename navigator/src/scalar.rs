//! The small numeric trait the navigator is generic over.
//!
//! Implemented for `f32` (math through `libm` or `micromath`, chosen by feature) and, behind the
//! `fixed` feature, for a fixed-point type. The step uses only the four operations, comparisons,
//! `sqrt` and conversions from configuration constants: no trigonometry.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

#[cfg(not(any(feature = "libm", feature = "micromath")))]
compile_error!("mothnav-navigator needs a math backend: enable feature `libm` or `micromath`");

/// A real number as the navigator computes with it.
pub trait Scalar:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// Additive identity.
    const ZERO: Self;
    /// Multiplicative identity.
    const ONE: Self;

    /// Converts a configuration constant; saturates where the type cannot hold it.
    fn from_f32(v: f32) -> Self;
    /// Converts to `f32` (for logging and comparison with the host).
    fn to_f32(self) -> f32;
    /// Square root; `0` for negative input (never NaN).
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `false` for NaN and infinities (always `true` for fixed point).
    fn is_finite(self) -> bool;

    /// `1/√self` for `self > 0` (used to normalise vectors); `0` otherwise. The default is
    /// `ONE / sqrt(self)`; fixed point overrides it with a division-free Newton iteration.
    #[inline]
    fn recip_sqrt(self) -> Self {
        let r = self.sqrt();
        if r > Self::ZERO {
            Self::ONE / r
        } else {
            Self::ZERO
        }
    }

    /// The smaller of two values (`self` if they compare unordered).
    #[inline]
    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }
    /// The larger of two values (`self` if they compare unordered).
    #[inline]
    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }
    /// `self` limited to `[lo, hi]`.
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
}

impl Scalar for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;

    #[inline]
    fn from_f32(v: f32) -> Self {
        v
    }
    #[inline]
    fn to_f32(self) -> f32 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        if self > 0.0 { sqrt_f32(self) } else { 0.0 }
    }
    #[inline]
    fn abs(self) -> Self {
        f32::from_bits(self.to_bits() & 0x7fff_ffff)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

/// `libm` takes precedence when both backends are enabled (feature unification).
#[cfg(feature = "libm")]
#[inline]
fn sqrt_f32(v: f32) -> f32 {
    libm::sqrtf(v)
}

/// Called by its trait path: with `std` linked, a method call would silently pick std's `sqrt`.
#[cfg(all(feature = "micromath", not(feature = "libm")))]
#[inline]
fn sqrt_f32(v: f32) -> f32 {
    micromath::F32Ext::sqrt(v)
}
