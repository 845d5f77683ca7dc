//! Features of a track for segmentation: the stencil velocity and the O(1) segment score.
//!
//! # Departures from the paper's printed formulas (§2.3)
//!
//! * **Velocity.** The paper prints `v_i = (−l[i−2] + 8 l[i−1] − 8 l[i+1] + l[i+2]) / 12`, which is
//!   the negated derivative and lacks the `1/dt`. We use the standard five-point stencil
//!   `v_i = (l[i−2] − 8 l[i−1] + 8 l[i+1] − l[i+2]) / (12 dt)`, so velocities are in m/s.
//!   The sign does not change a dispersion, but `1/dt` makes scores comparable across sampling
//!   rates.
//! * **Ends.** The paper does not say what happens at the two samples at each end. We use the
//!   fourth-order one-sided five-point formulas (same order as the interior stencil, so the
//!   velocity is exact for polynomials up to degree 4 at *every* sample):
//!   `v_0 = (−25 l0 + 48 l1 − 36 l2 + 16 l3 − 3 l4) / (12 dt)`,
//!   `v_1 = (−3 l0 − 10 l1 + 18 l2 − 6 l3 + l4) / (12 dt)`, and their mirror images at the end.
//! * **Score.** The paper divides the sum of squared deviations by `t_e − t_s` (one less than the
//!   number of samples for inclusive indices, and undefined for one sample). We divide by the
//!   segment's number of samples `len`, i.e. `o = (1/2π)·sqrt(Σ|v − v̄|² / len)`: the population
//!   standard deviation of the velocity vectors, over 2π.

use core::f64::consts::PI;

/// The fewest samples a track needs for the five-point stencil.
pub const MIN_SAMPLES: usize = 5;

/// Velocity at every sample of `pos` (sampled every `dt` seconds) by the five-point stencil,
/// with the one-sided fourth-order formulas at the two samples of each end.
///
/// Returns `None` when the track has fewer than [`MIN_SAMPLES`] samples or `dt` is not a
/// positive finite number.
pub fn stencil_velocity(pos: &[[f64; 3]], dt: f64) -> Option<Vec<[f64; 3]>> {
    let n = pos.len();
    if n < MIN_SAMPLES || !(dt.is_finite() && dt > 0.0) {
        return None;
    }
    let scale = 1.0 / (12.0 * dt);
    let combine = |idx: [usize; 5], w: [f64; 5]| -> [f64; 3] {
        let mut out = [0.0; 3];
        for (o, axis) in out.iter_mut().zip(0..3) {
            *o = idx
                .iter()
                .zip(w)
                .map(|(&i, wi)| wi * pos[i][axis])
                .sum::<f64>()
                * scale;
        }
        out
    };
    const END0: [f64; 5] = [-25.0, 48.0, -36.0, 16.0, -3.0];
    const END1: [f64; 5] = [-3.0, -10.0, 18.0, -6.0, 1.0];
    const MID: [f64; 5] = [1.0, -8.0, 0.0, 8.0, -1.0];
    let neg = |w: [f64; 5]| w.map(|x| -x);
    let mut v = Vec::with_capacity(n);
    v.push(combine([0, 1, 2, 3, 4], END0));
    v.push(combine([0, 1, 2, 3, 4], END1));
    for i in 2..n - 2 {
        v.push(combine([i - 2, i - 1, i, i + 1, i + 2], MID));
    }
    // Mirror images: reversing the sample order negates the derivative.
    v.push(combine([n - 1, n - 2, n - 3, n - 4, n - 5], neg(END1)));
    v.push(combine([n - 1, n - 2, n - 3, n - 4, n - 5], neg(END0)));
    Some(v)
}

/// Prefix sums of the velocity and of its squared norm, giving any segment's score in O(1).
///
/// The velocities are centred on their overall mean first (the score is shift-invariant), which
/// keeps the prefix-sum subtraction `Σ|v|² − |Σv|²/len` well conditioned.
#[derive(Clone, Debug)]
pub struct Dispersion {
    sum: Vec<[f64; 3]>,
    sq: Vec<f64>,
}

impl Dispersion {
    /// Prefix sums of `v`.
    pub fn new(v: &[[f64; 3]]) -> Self {
        let n = v.len().max(1) as f64;
        let mut mean = [0.0; 3];
        for x in v {
            for a in 0..3 {
                mean[a] += x[a];
            }
        }
        let mean = mean.map(|m| m / n);
        let mut sum = Vec::with_capacity(v.len() + 1);
        let mut sq = Vec::with_capacity(v.len() + 1);
        let (mut s, mut q) = ([0.0; 3], 0.0);
        sum.push(s);
        sq.push(q);
        for x in v {
            let d = [x[0] - mean[0], x[1] - mean[1], x[2] - mean[2]];
            for a in 0..3 {
                s[a] += d[a];
            }
            q += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            sum.push(s);
            sq.push(q);
        }
        Self { sum, sq }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.sq.len() - 1
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Score `o = (1/2π)·sqrt(Σ|v − v̄|²/len)` of the segment of samples `a..b` (`a < b`).
    #[inline]
    pub fn score(&self, a: usize, b: usize) -> f64 {
        let m = (b - a) as f64;
        let (sa, sb) = (self.sum[a], self.sum[b]);
        let s = [sb[0] - sa[0], sb[1] - sa[1], sb[2] - sa[2]];
        let q = self.sq[b] - self.sq[a];
        let dev = q - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / m;
        (dev.max(0.0) / m).sqrt() * (0.5 / PI)
    }

    /// Scores of every segment `i..b` for `i` in `0..row.len()`, written into `row`.
    ///
    /// The same arithmetic as [`Dispersion::score`], in a loop the compiler can vectorise.
    #[inline]
    pub fn scores_ending_at(&self, b: usize, row: &mut [f64]) {
        let sb = self.sum[b];
        let qb = self.sq[b];
        for ((o, sa), (qa, i)) in row.iter_mut().zip(&self.sum).zip(self.sq.iter().zip(0..)) {
            let m = (b - i) as f64;
            let s = [sb[0] - sa[0], sb[1] - sa[1], sb[2] - sa[2]];
            let q = qb - qa;
            let dev = q - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / m;
            *o = (dev.max(0.0) / m).sqrt() * (0.5 / PI);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A degree-4 polynomial per axis and its derivative.
    fn poly(t: f64) -> ([f64; 3], [f64; 3]) {
        let p = [
            1.0 - 2.0 * t + 0.5 * t * t - 0.3 * t.powi(3) + 0.7 * t.powi(4),
            3.0 * t - t.powi(4),
            -0.2 + 0.1 * t * t,
        ];
        let d = [
            -2.0 + t - 0.9 * t * t + 2.8 * t.powi(3),
            3.0 - 4.0 * t.powi(3),
            0.2 * t,
        ];
        (p, d)
    }

    #[test]
    fn stencil_is_exact_on_degree_four_polynomials_including_the_ends() {
        let dt = 0.05;
        let pos: Vec<_> = (0..12).map(|i| poly(-0.3 + i as f64 * dt).0).collect();
        let v = stencil_velocity(&pos, dt).unwrap();
        for (i, vi) in v.iter().enumerate() {
            let want = poly(-0.3 + i as f64 * dt).1;
            for a in 0..3 {
                assert!(
                    (vi[a] - want[a]).abs() < 1e-9,
                    "sample {i} axis {a}: {} vs {}",
                    vi[a],
                    want[a]
                );
            }
        }
    }

    #[test]
    fn stencil_has_the_standard_sign_and_units() {
        // x = 2 t m: velocity +2 m/s at 75 Hz, not the paper's −2·dt.
        let dt = 1.0 / 75.0;
        let pos: Vec<_> = (0..6).map(|i| [2.0 * i as f64 * dt, 0.0, 0.0]).collect();
        for vi in stencil_velocity(&pos, dt).unwrap() {
            assert!((vi[0] - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn stencil_refuses_short_tracks_and_bad_dt() {
        assert!(stencil_velocity(&[[0.0; 3]; 4], 0.1).is_none());
        assert!(stencil_velocity(&[[0.0; 3]; 5], 0.0).is_none());
        assert!(stencil_velocity(&[[0.0; 3]; 5], f64::NAN).is_none());
    }

    #[test]
    fn score_matches_direct_population_std_over_two_pi() {
        // Velocities (1,0,0), (3,0,0), (0,4,0): mean (4/3, 4/3, 0);
        // squared deviations 1/9+16/9, 25/9+16/9, 16/9+64/9 → sum 138/9; / 3 = 46/9.
        let v = [
            [1.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [0.0, 4.0, 0.0],
            [7.0, 7.0, 7.0],
        ];
        let d = Dispersion::new(&v);
        let want = (46.0f64 / 9.0).sqrt() / (2.0 * PI);
        assert!((d.score(0, 3) - want).abs() < 1e-12);
        // Two samples (1,0,0),(3,0,0): deviations ±1 → variance 1.
        assert!((d.score(0, 2) - 1.0 / (2.0 * PI)).abs() < 1e-12);
        assert_eq!(d.score(3, 4), 0.0);
        let mut row = [0.0; 3];
        d.scores_ending_at(3, &mut row);
        for (i, r) in row.iter().enumerate() {
            assert_eq!(*r, d.score(i, 3));
        }
    }
}
