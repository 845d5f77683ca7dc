//! Navigator parameters in SI units (m, s, m/s, rad), their validation, and the conversion of
//! times to integer ticks.
//!
//! Every time is converted once, at construction, to `round(time / dt)` ticks (round half away
//! from zero). A time shorter than one tick (`time < dt`) is rejected rather than silently
//! rounded to zero or up to one tick.

use core::fmt;

/// Smallest accepted control period, s.
pub const DT_MIN: f32 = 1e-4;
/// Largest accepted control period, s.
pub const DT_MAX: f32 = 1.0;
/// Largest accepted speed, m/s (keeps fixed-point arithmetic far from overflow).
pub const SPEED_MAX: f32 = 100.0;
/// Largest accepted timer length, ticks.
pub const TICKS_MAX: f32 = 1e9;

/// How the navigator surges (the `Exploit` phase).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum SurgeMode {
    /// Straight upwind (MothPy `nav_type = 1`).
    Upwind,
    /// Upwind at an angle `beta` (rad, in `[0, π/2]`) toward the current cast side
    /// (MothPy `nav_type = 2`).
    UpwindAngle {
        /// Angle off upwind, rad.
        beta: f32,
    },
    /// Li et al. (2001) constant crosswind with counter-turn: upwind on a tick with odor,
    /// at `beta` toward the cast side during the hold time (MothPy `nav_type = 3`).
    LiConstant {
        /// Angle off upwind while holding, rad.
        beta: f32,
    },
    /// Li et al. (2001) progressive crosswind with counter-turn: the angle off upwind grows with
    /// the time since the last detection (MothPy `nav_type = 4`: 10°, 65°, 80° at 0.1 s, 0.3 s).
    LiProgressive {
        /// Angle while the time since the last detection is below `t_early`, rad.
        beta_early: f32,
        /// Angle while the time since the last detection is below `t_mid`, rad.
        beta_mid: f32,
        /// Angle after `t_mid`, rad.
        beta_late: f32,
        /// End of the early stage, s after the last detection.
        t_early: f32,
        /// End of the middle stage, s after the last detection (`> t_early`).
        t_mid: f32,
    },
    /// Liberzon's "crossing time": upwind, and the hold time and first cast leg scale with the
    /// time spent in the last odor patch (MothPy `nav_type = 'alex'`: hold = 1 × patch time,
    /// first leg = 1.5 × patch time). Replaces [`NavigatorConfig::hold_time`].
    CrossingTime {
        /// Hold time = `hold_factor` × time in the last patch (at least one tick).
        hold_factor: f32,
        /// First cast leg = `first_leg_factor` × time in the last patch (at least one tick).
        first_leg_factor: f32,
    },
}

/// How the navigator casts (the `Explore` phase). Legs alternate sides in the plane
/// perpendicular to the wind; see [`NavigatorConfig::vertical_ratio`] for the vertical pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum CastMode {
    /// Stop (MothPy `cast_type = 0`).
    Hover,
    /// One horizontal crosswind leg, never turning (MothPy `cast_type = 1`).
    Crosswind,
    /// Zigzag with legs of fixed length (MothPy `cast_type = 2`).
    Zigzag {
        /// Duration of each leg, s.
        leg_time: f32,
    },
    /// Zigzag whose legs grow, as MothPy's `cast_type = 3` (growth 1.5): legs 0 and 1 last
    /// `leg_time`, leg `k ≥ 1` lasts `leg_time · growth^(k−1)` (with the crossing-time surge
    /// leg 0 is the crossing-time leg instead).
    ExpandingZigzag {
        /// Duration of the first leg, s.
        leg_time: f32,
        /// Factor by which each leg is longer than the previous one (`≥ 1`).
        growth: f32,
    },
    /// Cardé's final sweeps: every `every`-th leg lasts `factor` times longer (MothPy
    /// `carde2`: 6 short legs then one 3× leg; `carde1`: 6×).
    CardeSweeps {
        /// Duration of a short leg, s.
        leg_time: f32,
        /// Period of the long sweep in legs (`≥ 2`): legs `every`, `2·every`, … are long.
        every: u32,
        /// Length of a long sweep relative to a short leg (`≥ 1`).
        factor: f32,
    },
}

/// What the navigator does before its first detection (the `Wait` phase).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum WaitMode {
    /// Stay still (MothPy `wait_type = 1`).
    Hover,
    /// Fly crosswind toward a random side (MothPy `wait_type = 2`).
    Crosswind,
    /// Correlated random walk in the horizontal plane (MothPy `wait_type = 'crw'`): the heading
    /// turns by `±angular_diffusion·√dt` each tick, the sign a fair coin, so its angular
    /// variance grows as `angular_diffusion² · t` whatever `dt` is.
    RandomWalk {
        /// Angular diffusion, rad/√s.
        angular_diffusion: f32,
    },
}

/// Every parameter of a navigator, in SI units. Build one from a [`Preset`](crate::Preset) and
/// adjust it; it is checked by [`NavigatorConfig::validate`] when a navigator is built.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct NavigatorConfig {
    /// Commanded ground speed while moving, m/s; also the bound on every command's norm.
    pub speed: f32,
    /// Time the surge continues after the last detection, s (ignored by
    /// [`SurgeMode::CrossingTime`], which derives it from the patch time).
    pub hold_time: f32,
    /// Vertical part of a cast leg relative to its crosswind part (`0` = planar 2D casting).
    /// Leg `k` (from 0) of a zigzag points along `side_k·ĉ + ratio·vert_k·n̂` (normalised), with
    /// `ĉ` horizontal ⟂ wind, `n̂` ⟂ wind and `ĉ` pointing up, `side_k` alternating every leg and
    /// `vert_k` = ±1 for legs 0, 1, ∓1 for legs 2, 3, and so on, the upper sign on every other
    /// cast (the sense flips at each cast start, as the side does): the cast sweeps a box in the
    /// plane perpendicular to the wind with no net climb over four equal legs, and casts cut
    /// short after a leg or two do not all climb.
    pub vertical_ratio: f32,
    /// Surge strategy.
    pub surge: SurgeMode,
    /// Cast strategy.
    pub cast: CastMode,
    /// Behaviour before the first detection.
    pub wait: WaitMode,
}

/// A parameter that failed validation: which one and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// The parameter's name as in the configuration (e.g. `"cast.leg_time"`).
    pub parameter: &'static str,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid navigator parameter `{}`: {}",
            self.parameter, self.reason
        )
    }
}

impl core::error::Error for ConfigError {}

const fn err(parameter: &'static str, reason: &'static str) -> ConfigError {
    ConfigError { parameter, reason }
}

/// Checks the control period.
pub(crate) fn check_dt(dt: f32) -> Result<(), ConfigError> {
    if dt.is_finite() && (DT_MIN..=DT_MAX).contains(&dt) {
        Ok(())
    } else {
        Err(err("dt", "must be a finite time step in [1e-4, 1] s"))
    }
}

/// Converts a duration to ticks, rounding to nearest; rejects durations under one tick.
pub(crate) fn ticks(time: f32, dt: f32, parameter: &'static str) -> Result<u32, ConfigError> {
    if !time.is_finite() {
        return Err(err(parameter, "must be a finite time in s"));
    }
    let n = time / dt;
    if n < 1.0 {
        return Err(err(parameter, "must be at least one tick (dt)"));
    }
    if n > TICKS_MAX {
        return Err(err(parameter, "must be at most 1e9 ticks"));
    }
    // `as` saturates; n is in [1, 1e9] here so the cast is exact after rounding.
    Ok((n + 0.5) as u32)
}

fn check_angle(beta: f32, parameter: &'static str) -> Result<(), ConfigError> {
    if beta.is_finite() && (0.0..=core::f32::consts::FRAC_PI_2).contains(&beta) {
        Ok(())
    } else {
        Err(err(parameter, "must be an angle in [0, pi/2] rad"))
    }
}

fn check_factor(
    v: f32,
    lo: f32,
    hi: f32,
    parameter: &'static str,
    reason: &'static str,
) -> Result<(), ConfigError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(err(parameter, reason))
    }
}

impl NavigatorConfig {
    /// Checks every parameter against the control period `dt` (s); the error names the first
    /// offending parameter.
    ///
    /// # Examples
    ///
    /// ```
    /// use mothnav_navigator::{CastMode, NavigatorConfig, Preset};
    ///
    /// let mut config = NavigatorConfig::preset(Preset::Liberzon);
    /// assert_eq!(config.validate(1.0 / 75.0), Ok(()));
    /// // A 5 ms zigzag leg is shorter than one tick at 75 Hz: refused, naming the parameter.
    /// config.cast = CastMode::Zigzag { leg_time: 0.005 };
    /// let err = config.validate(1.0 / 75.0).unwrap_err();
    /// assert_eq!(err.parameter, "cast.leg_time");
    /// assert_eq!(
    ///     err.to_string(),
    ///     "invalid navigator parameter `cast.leg_time`: must be at least one tick (dt)"
    /// );
    /// // At 1 kHz the same leg is five ticks long.
    /// assert_eq!(config.validate(0.001), Ok(()));
    /// ```
    pub fn validate(&self, dt: f32) -> Result<(), ConfigError> {
        check_dt(dt)?;
        if !(self.speed.is_finite() && self.speed > 0.0 && self.speed <= SPEED_MAX) {
            return Err(err("speed", "must be in (0, 100] m/s"));
        }
        check_factor(
            self.vertical_ratio,
            0.0,
            10.0,
            "vertical_ratio",
            "must be in [0, 10]",
        )?;
        match self.surge {
            SurgeMode::Upwind => {}
            SurgeMode::UpwindAngle { beta } => check_angle(beta, "surge.beta")?,
            SurgeMode::LiConstant { beta } => check_angle(beta, "surge.beta")?,
            SurgeMode::LiProgressive {
                beta_early,
                beta_mid,
                beta_late,
                t_early,
                t_mid,
            } => {
                check_angle(beta_early, "surge.beta_early")?;
                check_angle(beta_mid, "surge.beta_mid")?;
                check_angle(beta_late, "surge.beta_late")?;
                let early = ticks(t_early, dt, "surge.t_early")?;
                if ticks(t_mid, dt, "surge.t_mid")? <= early {
                    return Err(err(
                        "surge.t_mid",
                        "must be at least one tick longer than surge.t_early",
                    ));
                }
            }
            SurgeMode::CrossingTime {
                hold_factor,
                first_leg_factor,
            } => {
                check_factor(
                    hold_factor,
                    1e-3,
                    1e3,
                    "surge.hold_factor",
                    "must be in [1e-3, 1e3]",
                )?;
                check_factor(
                    first_leg_factor,
                    1e-3,
                    1e3,
                    "surge.first_leg_factor",
                    "must be in [1e-3, 1e3]",
                )?;
            }
        }
        if !matches!(self.surge, SurgeMode::CrossingTime { .. }) {
            ticks(self.hold_time, dt, "hold_time")?;
        }
        match self.cast {
            CastMode::Hover | CastMode::Crosswind => {}
            CastMode::Zigzag { leg_time } => {
                ticks(leg_time, dt, "cast.leg_time")?;
            }
            CastMode::ExpandingZigzag { leg_time, growth } => {
                ticks(leg_time, dt, "cast.leg_time")?;
                check_factor(growth, 1.0, 10.0, "cast.growth", "must be in [1, 10]")?;
            }
            CastMode::CardeSweeps {
                leg_time,
                every,
                factor,
            } => {
                ticks(leg_time, dt, "cast.leg_time")?;
                if every < 2 {
                    return Err(err("cast.every", "must be at least 2 legs"));
                }
                check_factor(factor, 1.0, 100.0, "cast.factor", "must be in [1, 100]")?;
                ticks(leg_time * factor, dt, "cast.factor")?;
            }
        }
        if let WaitMode::RandomWalk { angular_diffusion } = self.wait {
            let per_tick = angular_diffusion * crate::Scalar::sqrt(dt);
            if !(angular_diffusion.is_finite()
                && angular_diffusion >= 0.0
                && per_tick <= core::f32::consts::PI)
            {
                return Err(err(
                    "wait.angular_diffusion",
                    "must be >= 0 rad/sqrt(s) and turn at most pi per tick",
                ));
            }
        }
        Ok(())
    }
}
