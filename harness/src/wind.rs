//! The large-scale wind: a mean flow plus a meander field on a coarse 3D grid.
//!
//! A 3D extension of the wind model of Farrell, Murlis, Long, Li and Cardé (2002), "Filament-based
//! atmospheric dispersion model to achieve short time-scale structure of odor plumes", Environ.
//! Fluid Mech. 2, 143–169, as implemented in pompy's `WindModel` (Graham, `pompy/models.py`):
//!
//! * the three velocity components live on a regular grid of `grid = [nx, ny, nz]` nodes spanning
//!   the tunnel, plus one ring of boundary (halo) nodes one spacing outside it;
//! * each step, every boundary value is the mean flow plus coloured noise: 8 independent noise
//!   processes per component at the corners of the halo box, trilinearly interpolated over its
//!   faces (pompy: 4 corners, linearly along the edges of a 2D box);
//! * the interior follows the advection–diffusion equation
//!   `∂u/∂t = −(u·∇)u + K ∇²u` for each component, with centred differences and forward Euler
//!   (pompy writes `½K`; here `K` is the whole coefficient);
//! * off-grid velocities are trilinear between the 8 surrounding nodes (pompy uses a cubic spline).
//!
//! Departures from pompy, all deliberate: a vertical component; the corner noise is an
//! Ornstein–Uhlenbeck process updated exactly (`x ← a·x + σ·√(1−a²)·ξ`, `a = e^{−dt/τ}`), so its
//! standard deviation is exactly `σ = turbulence_intensity · speed` whatever the time step (pompy's
//! Euler–Maruyama second-order filter has a gain whose meaning depends on its bandwidth and damping);
//! and the explicit scheme's stability limits are checked on load ([`WindConfig::validate`])
//! instead of letting the field fill with NaN.

use crate::rng::Rng;
use crate::scenario::{ScenarioError, TunnelConfig, check_range};
use rand::Rng as _;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// Fluctuations are bounded by this many standard deviations in the stability checks.
const FLUCTUATION_BOUND_SIGMAS: f64 = 3.0;

/// Mean wind and meander field settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// Mean wind speed along +x, m/s.
    pub speed: f64,
    /// Standard deviation of each boundary velocity component over the mean speed (the meander
    /// amplitude), dimensionless.
    pub turbulence_intensity: f64,
    /// Correlation time of the boundary noise, s.
    pub correlation_time: f64,
    /// Grid nodes along x, y and z spanning the tunnel (each ≥ 2).
    pub grid: [usize; 3],
    /// Eddy diffusivity of the meander field, m²/s.
    pub diffusivity: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self {
            speed: 0.25,
            turbulence_intensity: 0.03,
            correlation_time: 2.0,
            grid: [13, 5, 5],
            diffusivity: 0.1,
        }
    }
}

impl WindConfig {
    /// Standard deviation of each boundary velocity component, m/s.
    pub fn fluctuation_std(&self) -> f64 {
        self.turbulence_intensity * self.speed
    }

    /// Grid spacing along each axis for `tunnel`, m.
    pub fn spacing(&self, tunnel: &TunnelConfig) -> [f64; 3] {
        let (lo, hi) = (tunnel.min(), tunnel.max());
        std::array::from_fn(|a| (hi[a] - lo[a]) / (self.grid[a].max(2) - 1) as f64)
    }

    /// Checks the ranges, then the stability of the explicit scheme at time step `dt`:
    /// cell Péclet number `|u|·h/K ≤ 2` along each axis (centred advection without wiggles),
    /// diffusion number `K·dt·Σ 1/h² ≤ ½`, and CFL number `Σ |u|·dt/h ≤ 1`, where `|u|` bounds
    /// each component by the mean plus three fluctuation standard deviations.
    pub fn validate(&self, dt: f64, tunnel: &TunnelConfig) -> Result<(), ScenarioError> {
        check_range("wind.speed", self.speed, 0.01, 5.0, "m/s")?;
        check_range(
            "wind.turbulence_intensity",
            self.turbulence_intensity,
            0.0,
            1.0,
            "",
        )?;
        check_range(
            "wind.correlation_time",
            self.correlation_time,
            0.01,
            1000.0,
            "s",
        )?;
        for (a, &n) in self.grid.iter().enumerate() {
            check_range(&format!("wind.grid[{a}]"), n as f64, 2.0, 128.0, "nodes")?;
        }
        check_range("wind.diffusivity", self.diffusivity, 0.0, 100.0, "m²/s")?;
        let h = self.spacing(tunnel);
        let spread = FLUCTUATION_BOUND_SIGMAS * self.fluctuation_std();
        let bound = [self.speed + spread, spread, spread];
        let k = self.diffusivity;
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            let peclet = bound[a] * h[a] / k;
            if bound[a] > 0.0 && !(peclet <= 2.0) {
                return Err(ScenarioError::Unstable {
                    key: "wind.diffusivity".into(),
                    limit: format!("cell Péclet number |u|·d{axis}/K along {axis}"),
                    value: peclet,
                    max: 2.0,
                    hint: format!(
                        "raise wind.diffusivity to at least {:.4} m²/s or refine wind.grid",
                        bound[a] * h[a] / 2.0
                    ),
                });
            }
        }
        let inv_h2: f64 = h.iter().map(|h| 1.0 / (h * h)).sum();
        let diffusion = k * dt * inv_h2;
        if diffusion > 0.5 {
            return Err(ScenarioError::Unstable {
                key: "wind.diffusivity".into(),
                limit: "diffusion number K·dt·(1/dx² + 1/dy² + 1/dz²)".into(),
                value: diffusion,
                max: 0.5,
                hint: format!(
                    "lower wind.diffusivity below {:.4} m²/s, lower dt or coarsen wind.grid",
                    0.5 / (dt * inv_h2)
                ),
            });
        }
        let cfl: f64 = (0..3).map(|a| bound[a] * dt / h[a]).sum();
        if cfl > 1.0 {
            return Err(ScenarioError::Unstable {
                key: "dt".into(),
                limit: "CFL number Σ |u|·dt/h".into(),
                value: cfl,
                max: 1.0,
                hint: "lower dt or coarsen wind.grid".into(),
            });
        }
        Ok(())
    }
}

/// The evolving mean + meander velocity field of one realisation.
#[derive(Clone, Debug)]
pub struct WindField {
    /// Interior nodes per axis.
    n: [usize; 3],
    /// Nodes per axis including the halo (`n + 2`).
    full: [usize; 3],
    /// Grid spacing, m.
    h: [f64; 3],
    /// Position of interior node (0, 0, 0): the tunnel's lower corner, m.
    origin: [f64; 3],
    /// Mean velocity, m/s.
    mean: [f64; 3],
    /// Eddy diffusivity, m²/s.
    diffusivity: f64,
    /// Time step, s.
    dt: f64,
    /// Velocity components at every node (halo included), x fastest.
    field: [Vec<f64>; 3],
    /// Scratch buffers for the next interior values.
    next: [Vec<f64>; 3],
    /// Corner noise per component, corner index `bx + 2·by + 4·bz`.
    corner_noise: [[f64; 8]; 3],
    /// OU decay factor per step, `e^{−dt/τ}`.
    noise_decay: f64,
    /// OU innovation std per step, `σ·√(1 − decay²)`.
    noise_kick: f64,
    /// Every halo face node that an interior stencil reads, with its 8 trilinear corner weights.
    faces: Vec<(usize, [f64; 8])>,
    rng: Rng,
}

impl WindField {
    /// A field at the mean flow with stationary corner noise, for a validated `cfg`.
    pub fn new(cfg: &WindConfig, tunnel: &TunnelConfig, dt: f64, mut rng: Rng) -> Self {
        let n = cfg.grid.map(|n| n.max(2));
        let full = n.map(|n| n + 2);
        let len = full.iter().product();
        let mean = [cfg.speed, 0.0, 0.0];
        let sigma = cfg.fluctuation_std();
        let noise_decay = (-dt / cfg.correlation_time).exp();
        let noise_kick = sigma * (1.0 - noise_decay * noise_decay).sqrt();
        let corner_noise: [[f64; 8]; 3] = std::array::from_fn(|_| {
            std::array::from_fn(|_| sigma * rng.sample::<f64, _>(StandardNormal))
        });
        let mut field = Self {
            n,
            full,
            h: cfg.spacing(tunnel),
            origin: tunnel.min(),
            mean,
            diffusivity: cfg.diffusivity,
            dt,
            field: std::array::from_fn(|c| vec![mean[c]; len]),
            next: std::array::from_fn(|c| vec![mean[c]; len]),
            corner_noise,
            noise_decay,
            noise_kick,
            faces: face_weights(full),
            rng,
        };
        field.apply_boundary();
        field
    }

    /// Advances the field by one time step.
    pub fn step(&mut self) {
        for corners in &mut self.corner_noise {
            for q in corners.iter_mut() {
                let xi: f64 = self.rng.sample(StandardNormal);
                *q = self.noise_decay * *q + self.noise_kick * xi;
            }
        }
        self.apply_boundary();
        self.advect_diffuse();
    }

    /// Velocity at `p` (trilinear between nodes; `p` is clamped into the tunnel), m/s.
    pub fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        let mut base = 0;
        let mut frac = [0.0; 3];
        let stride = [1, self.full[0], self.full[0] * self.full[1]];
        for a in 0..3 {
            let f = ((p[a] - self.origin[a]) / self.h[a]).clamp(0.0, (self.n[a] - 1) as f64);
            // `f` is finite or NaN; `as` saturates NaN to 0.
            let i = (f as usize).min(self.n[a] - 2);
            frac[a] = if f.is_nan() { 0.0 } else { f - i as f64 };
            base += (i + 1) * stride[a];
        }
        let [tx, ty, tz] = frac;
        let (sx, sy, sz) = (stride[0], stride[1], stride[2]);
        std::array::from_fn(|c| {
            let f = &self.field[c];
            let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
            let x00 = lerp(f[base], f[base + sx], tx);
            let x10 = lerp(f[base + sy], f[base + sy + sx], tx);
            let x01 = lerp(f[base + sz], f[base + sz + sx], tx);
            let x11 = lerp(f[base + sz + sy], f[base + sz + sy + sx], tx);
            lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz)
        })
    }

    /// Sets every face node read by the interior stencil to the mean plus interpolated noise.
    fn apply_boundary(&mut self) {
        for (c, field) in self.field.iter_mut().enumerate() {
            let q = &self.corner_noise[c];
            for (idx, w) in &self.faces {
                let noise: f64 = w.iter().zip(q).map(|(w, q)| w * q).sum();
                field[*idx] = self.mean[c] + noise;
            }
        }
    }

    /// One forward-Euler step of `∂u/∂t = −(u·∇)u + K∇²u` on the interior nodes.
    fn advect_diffuse(&mut self) {
        let [nx, ny, nz] = self.n;
        let (sy, sz) = (self.full[0], self.full[0] * self.full[1]);
        let inv2h = self.h.map(|h| 0.5 / h);
        let inv_h2 = self.h.map(|h| 1.0 / (h * h));
        let (k, dt) = (self.diffusivity, self.dt);
        let [u, v, w] = &self.field;
        for kz in 1..=nz {
            for jy in 1..=ny {
                let row = kz * sz + jy * sy;
                for i in row + 1..=row + nx {
                    let vel = [u[i], v[i], w[i]];
                    for (c, f) in self.field.iter().enumerate() {
                        let (fc, fxm, fxp) = (f[i], f[i - 1], f[i + 1]);
                        let (fym, fyp, fzm, fzp) = (f[i - sy], f[i + sy], f[i - sz], f[i + sz]);
                        let advection = vel[0] * (fxp - fxm) * inv2h[0]
                            + vel[1] * (fyp - fym) * inv2h[1]
                            + vel[2] * (fzp - fzm) * inv2h[2];
                        let laplacian = (fxp - 2.0 * fc + fxm) * inv_h2[0]
                            + (fyp - 2.0 * fc + fym) * inv_h2[1]
                            + (fzp - 2.0 * fc + fzm) * inv_h2[2];
                        self.next[c][i] = fc + dt * (k * laplacian - advection);
                    }
                }
            }
        }
        for kz in 1..=nz {
            for jy in 1..=ny {
                let row = kz * sz + jy * sy;
                for c in 0..3 {
                    self.field[c][row + 1..=row + nx]
                        .copy_from_slice(&self.next[c][row + 1..=row + nx]);
                }
            }
        }
    }
}

/// The halo face nodes adjacent to the interior (edges and corners of the halo are never read)
/// with the trilinear weights of the 8 halo-box corners at each.
fn face_weights(full: [usize; 3]) -> Vec<(usize, [f64; 8])> {
    let [fx, fy, fz] = full;
    let mut faces = Vec::new();
    for k in 0..fz {
        for j in 0..fy {
            for i in 0..fx {
                let on_face = [i, j, k]
                    .iter()
                    .zip(full)
                    .filter(|&(&i, n)| i == 0 || i == n - 1)
                    .count();
                if on_face != 1 {
                    continue;
                }
                let s = [i, j, k].map(|i| i as f64);
                let t = [
                    s[0] / (fx - 1) as f64,
                    s[1] / (fy - 1) as f64,
                    s[2] / (fz - 1) as f64,
                ];
                let w = std::array::from_fn(|corner| {
                    (0..3)
                        .map(|a| {
                            if corner >> a & 1 == 1 {
                                t[a]
                            } else {
                                1.0 - t[a]
                            }
                        })
                        .product()
                });
                faces.push(((k * fy + j) * fx + i, w));
            }
        }
    }
    faces
}
