//! The disturbed condition: a kinematic wake behind a vertical cylinder.
//!
//! The flow is prescribed, not solved: the velocity perturbation added to the mean + meander wind
//! is the sum of
//!
//! 1. **potential flow around the cylinder** (radius `R = d/2`, centre `c`, mean speed `U` along
//!    +x): the complex velocity `u − iv = U(1 − R²/ζ²)`, `ζ = (x − c_x) + i(y − c_y)`, so the
//!    perturbation is `u' = −U R² (X² − Y²)/r⁴`, `v' = −2 U R² X Y / r⁴` (Batchelor 1967, *An
//!    Introduction to Fluid Dynamics*, §6.6); the air inside the cylinder is at rest;
//! 2. **a von Kármán street of shed point vortices** with Lamb–Oseen cores: vortex `n` is shed at
//!    `t_n = n/(2f)` with the shedding frequency `f = St·U/d` (Strouhal number `St ≈ 0.2` for
//!    `Re = Ud/ν ≈ 10²–10⁵`, Roshko 1954, NACA Rep. 1191), at `formation_length·d` behind the
//!    centre and `±h/2` off the axis, alternately on the `+y` side with clockwise (negative)
//!    circulation and on the `−y` side with anticlockwise circulation. It convects downstream at
//!    `convection·U` (≈ 0.85 U), so the streamwise spacing is `a = convection·U/f`, and the rows
//!    are `h = spacing_ratio·a` apart (Kármán's stable ratio 0.281, Lamb 1932, *Hydrodynamics*,
//!    §156). Its circulation `Γ₀ = circulation·U·d` decays as `e^{−age/decay_time}` and its core
//!    grows as `r_c² = (core_radius·d)² + 4·core_growth·age` (Lamb–Oseen diffusion with an eddy
//!    viscosity); the swirl speed at distance `r` is `Γ/(2πr)·(1 − e^{−r²/r_c²})`.
//!
//! The street is 2D in x–y and uniform over the cylinder's height (from the tunnel floor up to
//! `height`); above it there is no wake. Wall and cylinder images of the vortices are neglected,
//! and the vortices convect at a fixed speed rather than with the meander. Because every vortex's
//! state is a closed-form function of time, the wake has no internal state and no randomness.

use crate::scenario::{ScenarioError, TunnelConfig, check_range};
use crate::wind::WindConfig;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Beyond this many core radii squared the Lamb–Oseen core factor is 1 to double precision.
const CORE_CUTOFF_SQ: f64 = 36.0;

/// Cylinder geometry and wake model parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WakeConfig {
    /// Cylinder axis position along the wind, m.
    pub x: f64,
    /// Cylinder axis position across the wind, m.
    pub y: f64,
    /// Cylinder diameter, m.
    pub diameter: f64,
    /// Cylinder height above the tunnel floor, m.
    pub height: f64,
    /// Strouhal number `f·d/U`.
    pub strouhal: f64,
    /// Shed circulation over `U·d`.
    pub circulation: f64,
    /// Vortex convection speed over `U`.
    pub convection: f64,
    /// Row spacing over streamwise spacing, `h/a`.
    pub spacing_ratio: f64,
    /// Distance behind the cylinder axis where vortices appear, in diameters.
    pub formation_length: f64,
    /// Initial vortex core radius, in diameters.
    pub core_radius: f64,
    /// Eddy viscosity that widens the cores, m²/s.
    pub core_growth: f64,
    /// E-folding time of the circulation, s.
    pub decay_time: f64,
}

impl Default for WakeConfig {
    fn default() -> Self {
        Self {
            x: -0.2,
            y: 0.0,
            diameter: 0.05,
            height: 1.0,
            strouhal: 0.2,
            circulation: 1.5,
            convection: 0.85,
            spacing_ratio: 0.281,
            formation_length: 1.5,
            core_radius: 0.25,
            core_growth: 1e-4,
            decay_time: 5.0,
        }
    }
}

impl WakeConfig {
    /// Checks each parameter's range and that the cylinder stands in the tunnel.
    pub fn validate(&self, tunnel: &TunnelConfig) -> Result<(), ScenarioError> {
        check_range("wake.x", self.x, tunnel.x_min, tunnel.x_max, "m")?;
        check_range("wake.y", self.y, tunnel.y_min, tunnel.y_max, "m")?;
        check_range("wake.diameter", self.diameter, 1e-3, 1.0, "m")?;
        check_range("wake.height", self.height, 0.0, 100.0, "m")?;
        check_range("wake.strouhal", self.strouhal, 0.05, 0.5, "")?;
        check_range("wake.circulation", self.circulation, 0.0, 10.0, "")?;
        check_range("wake.convection", self.convection, 0.1, 1.0, "")?;
        check_range("wake.spacing_ratio", self.spacing_ratio, 0.0, 2.0, "")?;
        check_range(
            "wake.formation_length",
            self.formation_length,
            0.5,
            10.0,
            "",
        )?;
        check_range("wake.core_radius", self.core_radius, 0.01, 2.0, "")?;
        check_range("wake.core_growth", self.core_growth, 0.0, 0.1, "m²/s")?;
        check_range("wake.decay_time", self.decay_time, 0.1, 1000.0, "s")?;
        Ok(())
    }
}

/// The wake of one cylinder in a given mean wind.
#[derive(Clone, Debug)]
pub struct Wake {
    centre: [f64; 2],
    radius_sq: f64,
    z_top: f64,
    speed: f64,
    /// Time between successive vortices (half the shedding period), s.
    half_period: f64,
    /// Streamwise position of a newborn vortex, m.
    shed_x: f64,
    /// Lateral offset of each row from the axis, m.
    row_offset: f64,
    /// Vortex convection speed, m/s.
    convection: f64,
    circulation: f64,
    core_sq: f64,
    core_growth4: f64,
    decay_time: f64,
    /// Age at which a vortex has left the tunnel, s.
    max_age: f64,
}

impl Wake {
    /// The wake for a validated `cfg` in mean wind `wind.speed` inside `tunnel`.
    pub fn new(cfg: &WakeConfig, wind: &WindConfig, tunnel: &TunnelConfig) -> Self {
        let speed = wind.speed;
        let d = cfg.diameter;
        let frequency = cfg.strouhal * speed / d;
        let convection = cfg.convection * speed;
        let shed_x = cfg.x + cfg.formation_length * d;
        Self {
            centre: [cfg.x, cfg.y],
            radius_sq: 0.25 * d * d,
            z_top: tunnel.z_min + cfg.height,
            speed,
            half_period: 0.5 / frequency,
            shed_x,
            row_offset: 0.5 * cfg.spacing_ratio * convection / frequency,
            convection,
            circulation: cfg.circulation * speed * d,
            core_sq: (cfg.core_radius * d).powi(2),
            core_growth4: 4.0 * cfg.core_growth,
            decay_time: cfg.decay_time,
            max_age: ((tunnel.x_max - shed_x) / convection).max(0.0),
        }
    }

    /// Vortex shedding frequency `St·U/d` (one vortex pair per period), Hz.
    pub fn shedding_frequency(&self) -> f64 {
        0.5 / self.half_period
    }

    /// Whether `p` is inside the solid cylinder.
    pub fn inside_cylinder(&self, p: [f64; 3]) -> bool {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        p[2] <= self.z_top && dx * dx + dy * dy < self.radius_sq
    }

    /// Velocity the cylinder and its vortex street add at `p` at time `t`, m/s.
    pub fn perturbation(&self, p: [f64; 3], t: f64) -> [f64; 3] {
        if p[2] > self.z_top {
            return [0.0; 3];
        }
        let (x, y) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let r2 = x * x + y * y;
        let (mut u, mut v) = if r2 > 0.0 {
            let k = self.speed * self.radius_sq / (r2 * r2);
            (-k * (x * x - y * y), -2.0 * k * x * y)
        } else {
            (0.0, 0.0)
        };
        // Vortices n with 0 ≤ age = t − n·half_period ≤ max_age.
        let first = ((t - self.max_age) / self.half_period).ceil() as i64;
        let last = (t / self.half_period).floor() as i64;
        for n in first..=last {
            let age = t - n as f64 * self.half_period;
            let upper = n.rem_euclid(2) == 0;
            let vx = self.shed_x + self.convection * age;
            let vy = self.centre[1]
                + if upper {
                    self.row_offset
                } else {
                    -self.row_offset
                };
            let gamma = if upper {
                -self.circulation
            } else {
                self.circulation
            } * (-age / self.decay_time).exp();
            let core_sq = self.core_sq + self.core_growth4 * age;
            let (dx, dy) = (p[0] - vx, p[1] - vy);
            let d2 = dx * dx + dy * dy;
            if d2 == 0.0 {
                continue;
            }
            let core = if d2 < CORE_CUTOFF_SQ * core_sq {
                1.0 - (-d2 / core_sq).exp()
            } else {
                1.0
            };
            let k = gamma * core / (2.0 * PI * d2);
            u -= k * dy;
            v += k * dx;
        }
        [u, v, 0.0]
    }
}
