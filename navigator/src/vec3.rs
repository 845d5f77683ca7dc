//! A plain 3-vector in the source-centred frame (x downwind, y crosswind, z up).

use crate::Scalar;
use core::ops::{Add, Mul, Neg, Sub};

/// A 3D vector of scalars.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Vec3<S> {
    /// Downwind component.
    pub x: S,
    /// Crosswind component.
    pub y: S,
    /// Vertical component.
    pub z: S,
}

impl<S: Scalar> Vec3<S> {
    /// The zero vector.
    pub const ZERO: Self = Self {
        x: S::ZERO,
        y: S::ZERO,
        z: S::ZERO,
    };

    /// Builds a vector from its components.
    #[inline]
    pub const fn new(x: S, y: S, z: S) -> Self {
        Self { x, y, z }
    }
    /// Builds a vector from `f32` components.
    #[inline]
    pub fn from_f32(x: f32, y: f32, z: f32) -> Self {
        Self::new(S::from_f32(x), S::from_f32(y), S::from_f32(z))
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Self) -> S {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Squared Euclidean norm.
    #[inline]
    pub fn norm_sq(self) -> S {
        self.dot(self)
    }
    /// Euclidean norm.
    #[inline]
    pub fn norm(self) -> S {
        self.norm_sq().sqrt()
    }
    /// Multiplies every component by `k`.
    #[inline]
    pub fn scale(self, k: S) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }
    /// `true` when every component is finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// The unit vector along `self`, or `None` when `self` is zero, tiny, not finite or too
    /// long to measure: `None` unless `1e-12 < |self|² < MAX`, a test that NaN, infinities,
    /// `f32` overflow and a saturated fixed-point `|self|²` all fail.
    // Per tick (the wind frame's update): always inlined, see `Navigator::step`.
    #[inline(always)]
    pub fn normalized(self) -> Option<Self> {
        recip_norm(self.norm_sq()).map(|k| self.scale(k))
    }
    /// `self` shortened to at most `max_norm` (direction kept).
    #[inline]
    pub fn limit_norm(self, max_norm: S) -> Self {
        let n = self.norm();
        if n > max_norm && n > S::ZERO {
            self.scale(max_norm / n)
        } else {
            self
        }
    }
    /// Converts each component to `f32`.
    #[inline]
    pub fn to_f32(self) -> Vec3<f32> {
        Vec3::new(self.x.to_f32(), self.y.to_f32(), self.z.to_f32())
    }
}

/// `1/√q` for the squared norm `q` of a vector that can be normalised, else `None`.
///
/// One test covers every case: `1e-12 < q < MAX` fails for NaN (every comparison is false),
/// for infinities and `f32` overflow (`q = ∞`) and for a saturated fixed-point `q` (`= MAX`,
/// whose direction would come out longer than 1). `|v| > 1e-6 ⇔ q > 1e-12`; one reciprocal
/// square root instead of a root and a divide.
#[inline]
pub(crate) fn recip_norm<S: Scalar>(q: S) -> Option<S> {
    if q > S::from_f32(1e-12) && q < S::from_f32(f32::MAX) {
        Some(q.recip_sqrt())
    } else {
        None
    }
}

impl<S: Scalar> Add for Vec3<S> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<S: Scalar> Sub for Vec3<S> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<S: Scalar> Neg for Vec3<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl<S: Scalar> Mul<S> for Vec3<S> {
    type Output = Self;
    #[inline]
    fn mul(self, k: S) -> Self {
        self.scale(k)
    }
}
