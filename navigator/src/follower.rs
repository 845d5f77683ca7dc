//! Bounded-acceleration velocity follower: the paper's second modification, usable on a robot
//! as a set-point shaper between the navigator and the motor controller.

use crate::config::{ConfigError, SPEED_MAX, check_dt};
use crate::unit::{recip_sqrt_at_most, toward_unit};
use crate::{Scalar, Vec3};

/// Moves an actual velocity toward a desired one by at most `a_max·dt` per tick.
///
/// # Examples
///
/// ```
/// use mothnav_navigator::{Follower, Vec3};
///
/// // 2 m/s² at 100 Hz: at most 0.02 m/s of change per tick.
/// let mut body = Follower::<f32>::new(2.0, 0.01)?;
/// let target = Vec3::new(0.0, 0.1, 0.0);
/// let v = body.step(target);
/// assert!(v.y <= 0.02 && v.y > 0.0199 && v.x == 0.0);
/// // 0.1 m/s is five such steps away; then the target is held exactly.
/// for _ in 0..5 {
///     body.step(target);
/// }
/// assert_eq!(body.velocity(), target);
/// // A non-finite set-point is ignored.
/// assert_eq!(body.step(Vec3::new(f32::NAN, 0.0, 0.0)), target);
/// // A bound must be positive.
/// assert_eq!(Follower::<f32>::new(0.0, 0.01).unwrap_err().parameter, "a_max");
/// # Ok::<(), mothnav_navigator::ConfigError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Follower<S> {
    /// Largest velocity change per tick, m/s (`a_max·dt`; may be infinite).
    max_dv: S,
    /// `max_dv²`, so that a reachable target costs no square root.
    max_dv_sq: S,
    /// Current actual velocity, m/s.
    velocity: Vec3<S>,
}

impl<S: Scalar> Follower<S> {
    /// A follower at rest with acceleration bound `a_max` (m/s², `> 0`, may be
    /// `f32::INFINITY` for no bound) and control period `dt` (s). A finite bound may change the
    /// velocity by at most [`SPEED_MAX`] (100 m/s) per tick, so that its square stays far
    /// inside the fixed-point range.
    pub fn new(a_max: f32, dt: f32) -> Result<Self, ConfigError> {
        check_dt(dt)?;
        if a_max.is_nan() || a_max <= 0.0 || (a_max.is_finite() && a_max * dt > SPEED_MAX) {
            return Err(ConfigError {
                parameter: "a_max",
                reason: "must be > 0 m/s^2 with a_max*dt <= 100 m/s (or infinite)",
            });
        }
        let max_dv = S::from_f32(a_max * dt);
        Ok(Self {
            max_dv,
            max_dv_sq: max_dv * max_dv,
            velocity: Vec3::ZERO,
        })
    }

    /// Steps toward `desired` and returns the new actual velocity. A non-finite `desired` (or a
    /// difference too large to measure) is ignored: the velocity is kept.
    // Per tick: always inlined, see `Navigator::step`.
    #[inline(always)]
    pub fn step(&mut self, desired: Vec3<S>) -> Vec3<S> {
        let dv = desired - self.velocity;
        let q = dv.norm_sq();
        if !q.is_finite() {
            return self.velocity;
        }
        // Compare squares first: a reachable target needs no root. Otherwise one reciprocal
        // square root, never above 1/|dv|, so the step is never longer than `max_dv`.
        self.velocity = if q > self.max_dv_sq {
            self.velocity + toward(dv, q, self.max_dv)
        } else {
            desired
        };
        self.velocity
    }

    /// The current actual velocity, m/s.
    pub fn velocity(&self) -> Vec3<S> {
        self.velocity
    }
}

/// `dv` shortened to length `max_dv`, given `q = |dv|²`. Q16.16 saturates `q` at 32768, i.e.
/// for `|dv|` above 181 m/s, where `1/√q` would overstate `1/|dv|` and the step overshoot; and
/// `max_dv/|dv|` would keep only a few significant bits. So when a component exceeds 64 m/s
/// (rare in a navigator's own commands, at most 100 m/s) the direction is taken from
/// `dv·2⁻⁹`, whose square cannot saturate, normalised first and then scaled by `max_dv`.
// Per tick: always inlined, see `Navigator::step`.
#[inline(always)]
fn toward<S: Scalar>(dv: Vec3<S>, q: S, max_dv: S) -> Vec3<S> {
    let big = S::from_f32(64.0);
    if dv.x.abs() > big || dv.y.abs() > big || dv.z.abs() > big {
        let small = dv.scale(S::from_f32(1.0 / 512.0));
        // The root of a large `|small|²` has few bits in Q16.16: a Newton step brings the
        // direction to unit length (never longer) before it is scaled.
        toward_unit(small.scale(recip_sqrt_at_most(small.norm_sq()))).scale(max_dv)
    } else {
        dv.scale(max_dv * recip_sqrt_at_most(q))
    }
}
