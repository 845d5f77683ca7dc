//! The wind-aligned frame the navigator steers in, kept from the last good wind reading.

use crate::unit::repair;
use crate::{Scalar, Vec3};

/// Unit vectors derived from the sensed wind: upwind `u`, horizontal crosswind `c` (⟂ wind) and
/// `n` (⟂ wind and `c`, pointing up). For a wind along +x: `u = −x`, `c = +y`, `n = +z`.
/// With an approximate `sqrt` backend each normalisation is followed by a Newton step
/// ([`repair`]) so that the frame stays orthonormal to ~1e-5.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WindFrame<S> {
    /// Unit vector against the last good wind.
    pub upwind: Vec3<S>,
    /// Horizontal unit vector perpendicular to the last wind with a horizontal part.
    pub cross: Vec3<S>,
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
    #[inline]
    pub fn update(&mut self, wind: Vec3<S>) {
        if let Some(u) = (-wind).normalized() {
            self.upwind = repair(u);
        }
    }

    /// Recomputes `cross` from `upwind` (`ẑ × wind`); a vertical wind keeps the previous one,
    /// which is horizontal and therefore still perpendicular to it.
    #[inline]
    pub fn refresh_cross(&mut self) {
        if let Some(c) = Vec3::new(self.upwind.y, -self.upwind.x, S::ZERO).normalized() {
            self.cross = repair(c);
        }
    }

    /// Unit vector ⟂ wind and `cross`, with a non-negative vertical component.
    #[inline]
    pub fn up(&self) -> Vec3<S> {
        self.cross.cross(self.upwind)
    }
}
