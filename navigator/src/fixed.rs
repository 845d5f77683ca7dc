//! Fixed-point scalar for cores without an FPU (feature `fixed`).
//!
//! [`Fix`] is a `fixed::types::I16F16` (Q16.16: range ±32768, resolution 2⁻¹⁶ ≈ 1.5·10⁻⁵) whose
//! operators **saturate** instead of wrapping or panicking. `I16F16`'s own operators panic on
//! overflow in debug builds, wrap silently in release builds and always panic on division by
//! zero; a navigator must do none of these, so the trait is implemented for this thin wrapper
//! rather than for `I16F16` itself. Division by zero saturates to ±MAX (and `0/0` is `0`).
//!
//! Every operation is integer arithmetic, so results are bit-identical on every target.

use crate::Scalar;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};
use fixed::types::I16F16;

/// Q16.16 fixed point with saturating arithmetic; the navigator's scalar on Cortex-M0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Fix(pub I16F16);

impl Fix {
    /// The largest value, ≈ 32768.
    pub const MAX: Self = Self(I16F16::MAX);
    /// The smallest (most negative) value, −32768.
    pub const MIN: Self = Self(I16F16::MIN);

    /// The value whose raw Q16.16 representation is `bits`.
    #[inline]
    pub const fn from_bits(bits: i32) -> Self {
        Self(I16F16::from_bits(bits))
    }
    /// The raw Q16.16 representation.
    #[inline]
    pub const fn to_bits(self) -> i32 {
        self.0.to_bits()
    }
}

impl Add for Fix {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self(self.0.saturating_add(o.0))
    }
}

impl Sub for Fix {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self(self.0.saturating_sub(o.0))
    }
}

impl Mul for Fix {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self(self.0.saturating_mul(o.0))
    }
}

impl Div for Fix {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.0 == I16F16::ZERO {
            match self.0.to_bits() {
                0 => Self(I16F16::ZERO),
                b if b > 0 => Self::MAX,
                _ => Self::MIN,
            }
        } else {
            Self(self.0.saturating_div(o.0))
        }
    }
}

impl Neg for Fix {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self(self.0.saturating_neg())
    }
}

impl AddAssign for Fix {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl SubAssign for Fix {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl Scalar for Fix {
    const ZERO: Self = Self(I16F16::ZERO);
    const ONE: Self = Self(I16F16::ONE);

    /// Saturates out-of-range values; NaN becomes `0`.
    #[inline]
    fn from_f32(v: f32) -> Self {
        if v.is_nan() {
            Self::ZERO
        } else {
            Self(I16F16::saturating_from_num(v))
        }
    }
    #[inline]
    fn to_f32(self) -> f32 {
        self.0.to_num::<f32>()
    }
    /// Integer square root; relative error below 2⁻¹⁵, exact to the last bit below 0.5.
    #[inline]
    fn sqrt(self) -> Self {
        Self::from_bits(sqrt_q16(self.to_bits()))
    }
    #[inline]
    fn abs(self) -> Self {
        Self(self.0.saturating_abs())
    }
    #[inline]
    fn is_finite(self) -> bool {
        true
    }
}

/// `⌊√(bits·2¹⁶)⌋`, the Q16.16 square root of the Q16.16 value `bits`; `0` for `bits ≤ 0`.
///
/// The argument is shifted left by an even amount so its top bit sits at position 30 or 31, a
/// 16-iteration integer square root of that 32-bit word gives 16 significant bits, and the
/// result is shifted back by half the normalisation. Only 32-bit operations: cheap on a
/// Cortex-M0, which has neither 64-bit multiply nor divide.
fn sqrt_q16(bits: i32) -> i32 {
    if bits <= 0 {
        return 0;
    }
    let x = bits as u32;
    let shift = x.leading_zeros() & !1;
    let root = isqrt_u32(x << shift);
    // √(x·2¹⁶) = √(x·2^shift) · 2^(8 − shift/2).
    let half = shift / 2;
    let r = if half <= 8 {
        root << (8 - half)
    } else {
        root >> (half - 8)
    };
    r as i32
}

/// `⌊√x⌋` by the digit-by-digit method (16 iterations, no multiply or divide).
fn isqrt_u32(mut x: u32) -> u32 {
    let mut r = 0u32;
    let mut bit = 1u32 << 30;
    while bit != 0 {
        if x >= r + bit {
            x -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn f(v: f64) -> Fix {
        Fix::from_f32(v as f32)
    }

    #[test]
    fn arithmetic_saturates_instead_of_wrapping() {
        // 30000 + 30000 = 60000 is out of range (max ≈ 32768): saturates to MAX, not negative.
        assert_eq!(f(30000.0) + f(30000.0), Fix::MAX);
        assert_eq!(f(-30000.0) - f(30000.0), Fix::MIN);
        // 300 × 300 = 90000 > 32768.
        assert_eq!(f(300.0) * f(300.0), Fix::MAX);
        assert_eq!(f(-300.0) * f(300.0), Fix::MIN);
        // −MIN is not representable.
        assert_eq!(-Fix::MIN, Fix::MAX);
        assert_eq!(Fix::MIN.abs(), Fix::MAX);
    }

    #[test]
    fn division_by_zero_is_defined() {
        assert_eq!(f(1.5) / Fix::ZERO, Fix::MAX);
        assert_eq!(f(-1.5) / Fix::ZERO, Fix::MIN);
        assert_eq!(Fix::ZERO / Fix::ZERO, Fix::ZERO);
        // 1 / 2⁻¹⁶ = 65536 overflows.
        assert_eq!(Fix::ONE / Fix::from_bits(1), Fix::MAX);
    }

    #[test]
    fn exact_values() {
        assert_eq!((f(1.5) * f(-2.25)).to_f32(), -3.375);
        assert_eq!((f(1.0) / f(4.0)).to_f32(), 0.25);
        assert_eq!(f(2.25).sqrt().to_f32(), 1.5);
        assert_eq!(f(16384.0).sqrt().to_f32(), 128.0);
        assert_eq!(f(1.0 / 65536.0).sqrt().to_f32(), 1.0 / 256.0);
        assert_eq!(f(-4.0).sqrt(), Fix::ZERO);
        assert_eq!(Fix::from_f32(f32::NAN), Fix::ZERO);
        assert_eq!(Fix::from_f32(1e9), Fix::MAX);
        assert_eq!(Fix::from_f32(f32::NEG_INFINITY), Fix::MIN);
    }

    proptest! {
        /// Against the floor of the exact root, computed in f64 (exact for 47-bit integers).
        #[test]
        fn sqrt_matches_f64_oracle(bits in 1i32..=i32::MAX) {
            let exact = ((bits as f64) * 65536.0).sqrt();
            let got = sqrt_q16(bits) as f64;
            prop_assert!(got <= exact + 1e-9, "bits={bits}: {got} > {exact}");
            // Relative error below 2⁻¹⁵ plus one unit of the last place.
            prop_assert!(exact - got <= exact / 32768.0 + 1.0, "bits={bits}: {got} vs {exact}");
            if bits < 1 << 15 {
                prop_assert_eq!(got, exact.floor());
            }
        }

        #[test]
        fn mul_add_match_f64_when_in_range(a in -100.0f64..100.0, b in -100.0f64..100.0) {
            let (fa, fb) = (f(a), f(b));
            let exact = |x: Fix| f64::from(x.to_bits()) / 65536.0;
            let (xa, xb) = (exact(fa), exact(fb));
            // The product is rounded to the nearest of 2⁻¹⁶ steps (within one step).
            prop_assert!((exact(fa * fb) - xa * xb).abs() <= 1.0 / 65536.0);
            prop_assert_eq!(exact(fa + fb), xa + xb);
        }
    }
}
