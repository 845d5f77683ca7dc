//! One plume realisation in one flow condition: wind, optional cylinder wake, and puffs.
//!
//! The plume is warmed up for `puffs.warmup` seconds before `t = 0` so that it fills the tunnel
//! when flights start. Time is an integer tick count; each [`Plume::step`] first moves the puffs
//! with the wind at the current time, then advances the wind, then re-indexes the puffs for
//! concentration queries.

use crate::condition::Condition;
use crate::puffs::{PuffIndex, Puffs};
use crate::rng::{Domain, stream};
use crate::scenario::{Scenario, TunnelConfig};
use crate::wake::Wake;
use crate::wind::WindField;

/// The simulated odour plume and flow of one realisation.
#[derive(Clone, Debug)]
pub struct Plume {
    dt: f64,
    /// Steps since t = 0 (negative during the warm-up).
    tick: i64,
    tunnel: TunnelConfig,
    wind: WindField,
    wake: Option<Wake>,
    puffs: Puffs,
    index: PuffIndex,
    mass: f64,
}

impl Plume {
    /// Realisation `realisation` of a validated `scenario`'s plume in `condition`, warmed up to
    /// `t = 0`. Its wind uses stream `(seed, Wind, realisation)`, its puffs `(seed, Puffs,
    /// realisation)`.
    pub fn new(scenario: &Scenario, condition: Condition, seed: u64, realisation: u64) -> Self {
        let dt = scenario.dt;
        let tunnel = scenario.tunnel.clone();
        let wind = WindField::new(
            &scenario.wind,
            &tunnel,
            dt,
            stream(seed, Domain::Wind, realisation),
        );
        let wake = match condition {
            Condition::Undisturbed => None,
            Condition::Disturbed => Some(Wake::new(&scenario.wake, &scenario.wind, &tunnel)),
        };
        let puffs = Puffs::new(
            &scenario.puffs,
            dt,
            stream(seed, Domain::Puffs, realisation),
        );
        let index = PuffIndex::new(&tunnel);
        let warmup_ticks = (scenario.puffs.warmup / dt).round() as i64;
        let mut plume = Self {
            dt,
            tick: -warmup_ticks,
            tunnel,
            wind,
            wake,
            puffs,
            index,
            mass: scenario.puffs.mass,
        };
        while plume.tick < 0 {
            plume.step();
        }
        plume
    }

    /// Advances the plume by one time step.
    pub fn step(&mut self) {
        let t = self.time();
        let (wind, wake) = (&self.wind, self.wake.as_ref());
        self.puffs
            .step(t, &self.tunnel, |p| local_wind(wind, wake, p, t));
        self.wind.step();
        self.tick += 1;
        self.index.rebuild(&self.puffs, self.mass);
    }

    /// Current time, s (0 when flights start).
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.dt
    }

    /// Local wind at `p` (mean + meander + wake), m/s; zero inside the cylinder.
    pub fn wind_at(&self, p: [f64; 3]) -> [f64; 3] {
        local_wind(&self.wind, self.wake.as_ref(), p, self.time())
    }

    /// Odour concentration at `p`, mass/m³.
    pub fn concentration_at(&self, p: [f64; 3]) -> f64 {
        self.index.concentration(p)
    }

    /// Concentrations at many points at once: `out[i]` for `points[i]`. Each query visits only
    /// the puffs near its point.
    ///
    /// # Panics
    /// If `points` and `out` differ in length.
    pub fn concentrations(&self, points: &[[f64; 3]], out: &mut [f64]) {
        assert_eq!(points.len(), out.len(), "one output per point");
        for (p, c) in points.iter().zip(out) {
            *c = self.index.concentration(*p);
        }
    }

    /// Number of puffs alive.
    pub fn puff_count(&self) -> usize {
        self.puffs.len()
    }

    /// The puffs themselves (positions and radii).
    pub fn puffs(&self) -> &Puffs {
        &self.puffs
    }

    /// Concentration on an `nx × ny` grid of cell centres covering the tunnel at height `z`,
    /// row-major with y outer: element `j·nx + i` is at
    /// `x = x_min + (i + ½)·(x_max − x_min)/nx`, `y = y_min + (j + ½)·(y_max − y_min)/ny`.
    pub fn concentration_slice(&self, z: f64, nx: usize, ny: usize) -> Vec<f64> {
        let t = &self.tunnel;
        let (hx, hy) = (
            (t.x_max - t.x_min) / nx as f64,
            (t.y_max - t.y_min) / ny as f64,
        );
        (0..ny)
            .flat_map(|j| {
                (0..nx).map(move |i| {
                    [
                        t.x_min + (i as f64 + 0.5) * hx,
                        t.y_min + (j as f64 + 0.5) * hy,
                        z,
                    ]
                })
            })
            .map(|p| self.index.concentration(p))
            .collect()
    }
}

/// Mean + meander wind plus the wake's perturbation, zero inside the cylinder.
fn local_wind(wind: &WindField, wake: Option<&Wake>, p: [f64; 3], t: f64) -> [f64; 3] {
    let base = wind.velocity_at(p);
    match wake {
        None => base,
        Some(w) if w.inside_cylinder(p) => [0.0; 3],
        Some(w) => {
            let d = w.perturbation(p, t);
            [base[0] + d[0], base[1] + d[1], base[2] + d[2]]
        }
    }
}
