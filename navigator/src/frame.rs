//! The wind-aligned frame the navigator steers in, kept from the last good wind reading.

use crate::unit::repair;
use crate::vec3::recip_norm;
use crate::{Scalar, Vec3};

/// Unit vectors derived from the sensed wind: upwind `u`, horizontal crosswind `c` (⟂ wind) and
/// `n` (⟂ wind and `c`, pointing up). For a wind along +x: `u = −x`, `c = +y`, `n = +z`.
/// With an approximate `sqrt` backend each normalisation is followed by a Newton step
/// ([`repair`]) so that the frame stays orthonormal to ~1e-5.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WindFrame<S> {
    /// Unit vector against the last good wind.
    pub upwind: Vec3<S>,
    /// Horizontal unit vector perpendicular to the last wind with a horizontal part (`z = 0`).
    cross: Vec3<S>,
}

impl<S: Scalar> WindFrame<S> {
    /// The frame for a wind along +x (used until the first good reading).
    pub fn initial() -> Self {
        Self {
            upwind: Vec3::new(-S::ONE, S::ZERO, S::ZERO),
            cross: Vec3::new(S::ZERO, S::ONE, S::ZERO),
        }
    }

    /// Takes a new wind reading; zero, tiny, non-finite or overflowing readings leave the frame
    /// unchanged. Overflow: `|w|²` infinite in `f32`, or saturated at the type's maximum in
    /// fixed point (winds above ~181 m/s in Q16.16), which would give a direction longer
    /// than 1; [`Vec3::normalized`] rejects both.
    // Per tick: always inlined, see `Navigator::step`.
    #[inline(always)]
    pub fn update(&mut self, wind: Vec3<S>) {
        if let Some(u) = (-wind).normalized() {
            self.upwind = repair(u);
        }
    }

    /// `k` times the horizontal crosswind unit vector `ẑ × wind`, recomputed from `upwind`
    /// (and kept for [`up`](Self::up)); a vertical wind keeps the previous one, which is
    /// horizontal and therefore still perpendicular to it. Two products per component pair:
    /// `cross` is horizontal, its `z` is exactly 0.
    #[inline(always)]
    pub fn crosswind(&mut self, k: S) -> Vec3<S> {
        let (x, y) = (self.upwind.y, -self.upwind.x);
        if let Some(r) = recip_norm(x * x + y * y) {
            self.cross = repair(Vec3::new(x * r, y * r, S::ZERO));
        }
        Vec3::new(self.cross.x * k, self.cross.y * k, S::ZERO)
    }

    /// Unit vector ⟂ wind and `cross`, with a non-negative vertical component: `cross × upwind`
    /// with `cross.z = 0` (four products instead of six).
    // Per tick: always inlined, see `Navigator::step`.
    #[inline(always)]
    pub fn up(&self) -> Vec3<S> {
        let (c, u) = (self.cross, self.upwind);
        Vec3::new(c.y * u.z, -(c.x * u.z), c.x * u.y - c.y * u.x)
    }
}
