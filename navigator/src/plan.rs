//! A validated [`NavigatorConfig`] turned into what the step needs: integer tick counts and
//! precomputed rotations, so the step does no trigonometry and no time arithmetic in floats.

use crate::config::{CastMode, ConfigError, NavigatorConfig, SurgeMode, WaitMode, ticks};
use crate::trig::cos_sin;
use crate::{Scalar, Vec3};
use core::num::NonZeroU32;

/// A precomputed rotation by a fixed angle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rot<S> {
    pub cos: S,
    pub sin: S,
}

impl<S: Scalar> Rot<S> {
    fn new(angle: f32) -> Self {
        let (c, s) = cos_sin(angle);
        Self {
            cos: S::from_f32(c),
            sin: S::from_f32(s),
        }
    }

    /// `cos·a + sin·b` (for orthonormal `a`, `b`: `a` turned toward `b` by the angle).
    #[inline]
    pub fn toward(self, a: Vec3<S>, b: Vec3<S>) -> Vec3<S> {
        a.scale(self.cos) + b.scale(self.sin)
    }
}

/// Surge strategy with its angles as rotations and its times in ticks.
#[derive(Clone, Copy, Debug)]
pub(crate) enum SurgePlan<S> {
    Upwind,
    Angled(Rot<S>),
    LiConstant(Rot<S>),
    LiProgressive {
        early: Rot<S>,
        mid: Rot<S>,
        late: Rot<S>,
        early_ticks: u32,
        mid_ticks: u32,
    },
    Crossing {
        hold_factor: f32,
        first_leg_factor: f32,
    },
}

/// How the length of cast leg `k ≥ 1` follows from the previous ones.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Schedule {
    /// Every leg `base` ticks.
    Fixed,
    /// Each leg `growth` times the previous nominal length.
    Expanding { growth: f32 },
    /// Legs `every`, `2·every`, … (counting from 1) last `long` ticks.
    Sweeps { every: NonZeroU32, long: u32 },
}

/// Cast strategy with its leg lengths in ticks.
#[derive(Clone, Copy, Debug)]
pub(crate) enum CastPlan {
    Hover,
    Crosswind,
    Legs { base: u32, schedule: Schedule },
}

/// Wait strategy; the random walk's per-tick turn as a rotation.
#[derive(Clone, Copy, Debug)]
pub(crate) enum WaitPlan<S> {
    Hover,
    Crosswind,
    Walk(Rot<S>),
}

/// Everything constant about a navigator.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plan<S> {
    pub speed: S,
    /// Hold time in ticks (for every surge mode but crossing time).
    pub hold: u32,
    /// Weight of the crosswind direction in a cast leg: `1/√(1+r²)`.
    pub leg_cross: S,
    /// Weight of the vertical direction in a cast leg: `r/√(1+r²)`.
    pub leg_vert: S,
    pub surge: SurgePlan<S>,
    pub cast: CastPlan,
    pub wait: WaitPlan<S>,
}

impl<S: Scalar> Plan<S> {
    /// Validates `config` against `dt` and precomputes the plan.
    pub fn new(config: &NavigatorConfig, dt: f32) -> Result<Self, ConfigError> {
        config.validate(dt)?;
        let surge = match config.surge {
            SurgeMode::Upwind => SurgePlan::Upwind,
            SurgeMode::UpwindAngle { beta } => SurgePlan::Angled(Rot::new(beta)),
            SurgeMode::LiConstant { beta } => SurgePlan::LiConstant(Rot::new(beta)),
            SurgeMode::LiProgressive {
                beta_early,
                beta_mid,
                beta_late,
                t_early,
                t_mid,
            } => SurgePlan::LiProgressive {
                early: Rot::new(beta_early),
                mid: Rot::new(beta_mid),
                late: Rot::new(beta_late),
                early_ticks: ticks(t_early, dt, "surge.t_early")?,
                mid_ticks: ticks(t_mid, dt, "surge.t_mid")?,
            },
            SurgeMode::CrossingTime {
                hold_factor,
                first_leg_factor,
            } => SurgePlan::Crossing {
                hold_factor,
                first_leg_factor,
            },
        };
        let hold = match config.surge {
            // Replaced at the end of every odor patch; one tick until then.
            SurgeMode::CrossingTime { .. } => 1,
            _ => ticks(config.hold_time, dt, "hold_time")?,
        };
        let cast = match config.cast {
            CastMode::Hover => CastPlan::Hover,
            CastMode::Crosswind => CastPlan::Crosswind,
            CastMode::Zigzag { leg_time } => CastPlan::Legs {
                base: ticks(leg_time, dt, "cast.leg_time")?,
                schedule: Schedule::Fixed,
            },
            CastMode::ExpandingZigzag { leg_time, growth } => CastPlan::Legs {
                base: ticks(leg_time, dt, "cast.leg_time")?,
                schedule: Schedule::Expanding { growth },
            },
            CastMode::CardeSweeps {
                leg_time,
                every,
                factor,
            } => CastPlan::Legs {
                base: ticks(leg_time, dt, "cast.leg_time")?,
                schedule: Schedule::Sweeps {
                    every: NonZeroU32::new(every).ok_or(ConfigError {
                        parameter: "cast.every",
                        reason: "must be at least 2 legs",
                    })?,
                    long: ticks(leg_time * factor, dt, "cast.factor")?,
                },
            },
        };
        let wait = match config.wait {
            WaitMode::Hover => WaitPlan::Hover,
            WaitMode::Crosswind => WaitPlan::Crosswind,
            WaitMode::RandomWalk { angular_diffusion } => {
                WaitPlan::Walk(Rot::new(angular_diffusion * Scalar::sqrt(dt)))
            }
        };
        let r = config.vertical_ratio;
        let norm = Scalar::sqrt(1.0 + r * r);
        Ok(Self {
            speed: S::from_f32(config.speed),
            hold,
            leg_cross: S::from_f32(1.0 / norm),
            leg_vert: S::from_f32(r / norm),
            surge,
            cast,
            wait,
        })
    }
}
