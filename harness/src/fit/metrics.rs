//! Scores of a fit along a DTW warping path, and the axes a comparison uses.
//!
//! Given the measured track `m` (n samples), the mean route `r` and the warping path
//! `P = [(i_1, j_1), …, (i_K, j_K)]`:
//!
//! - **MAE** = `(1/K)·Σ_k |m[i_k] − r[j_k]|`, the mean Euclidean distance over the path pairs (m).
//! - **R²** = `1 − SS_res/SS_tot`. The observations are the measured coordinates, one per measured
//!   sample and axis; the prediction of sample i is the aligned mean route, `ŷ_i` = the mean of
//!   `r[j]` over the path pairs `(i, j)` (a measured sample the path matches to several route
//!   points is predicted by their average, so each observation counts once).
//!   `SS_res = Σ_i Σ_a (m[i]_a − ŷ_i,a)²` and `SS_tot = Σ_i Σ_a (m[i]_a − m̄_a)²` about the
//!   measured track's own per-axis mean `m̄`, pooled over the axes in use. R² = 1 for a perfect
//!   prediction, 0 for predicting the mean, negative for worse.
//!
//! For a 2D comparison both series are first projected with [`Axes::project`], which zeroes the
//! dropped axis, so it adds nothing to the DTW cost, the MAE or either sum of squares.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The coordinates a comparison uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Axes {
    /// All three axes.
    Xyz,
    /// The horizontal plane (downwind, crosswind).
    Xy,
    /// The vertical plane along the wind.
    Xz,
    /// The vertical plane across the wind.
    Yz,
}

impl Axes {
    /// Which of x, y, z are kept.
    pub fn mask(self) -> [bool; 3] {
        match self {
            Axes::Xyz => [true, true, true],
            Axes::Xy => [true, true, false],
            Axes::Xz => [true, false, true],
            Axes::Yz => [false, true, true],
        }
    }

    /// The point with the dropped axis set to zero.
    pub fn project(self, p: [f64; 3]) -> [f64; 3] {
        let mask = self.mask();
        std::array::from_fn(|a| if mask[a] { p[a] } else { 0.0 })
    }

    /// Projects a whole series.
    pub fn project_all(self, series: &[[f64; 3]]) -> Vec<[f64; 3]> {
        series.iter().map(|&p| self.project(p)).collect()
    }

    /// Upper-case name (`XYZ`, `XY`, `XZ`, `YZ`).
    pub fn as_str(self) -> &'static str {
        match self {
            Axes::Xyz => "XYZ",
            Axes::Xy => "XY",
            Axes::Xz => "XZ",
            Axes::Yz => "YZ",
        }
    }
}

impl fmt::Display for Axes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Mean Euclidean distance between `measured[i]` and `route[j]` over the path pairs.
/// NaN for an empty path.
pub fn mae(measured: &[[f64; 3]], route: &[[f64; 3]], path: &[(usize, usize)]) -> f64 {
    let sum: f64 = path
        .iter()
        .map(|&(i, j)| super::dtw::euclidean(&measured[i], &route[j]))
        .sum();
    sum / path.len() as f64
}

/// R² of the aligned route as a prediction of the measured coordinates (module docs).
/// `path` must be a warping path over `measured` (every index `0..n` appears, in order).
/// `None` when the measured track has no variance.
pub fn r_squared(
    measured: &[[f64; 3]],
    route: &[[f64; 3]],
    path: &[(usize, usize)],
) -> Option<f64> {
    let n = measured.len() as f64;
    let mean: [f64; 3] = std::array::from_fn(|a| measured.iter().map(|p| p[a]).sum::<f64>() / n);
    let ss_tot: f64 = measured
        .iter()
        .map(|p| (0..3).map(|a| (p[a] - mean[a]).powi(2)).sum::<f64>())
        .sum();
    let mut ss_res = 0.0;
    for group in path.chunk_by(|x, y| x.0 == y.0) {
        let i = group[0].0;
        let k = group.len() as f64;
        for a in 0..3 {
            let predicted = group.iter().map(|&(_, j)| route[j][a]).sum::<f64>() / k;
            ss_res += (measured[i][a] - predicted).powi(2);
        }
    }
    (ss_tot > 0.0).then(|| 1.0 - ss_res / ss_tot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perfect_prediction_has_r2_one_and_zero_mae() {
        let m: Vec<[f64; 3]> = (0..20)
            .map(|i| [i as f64, (i as f64).sin(), 0.1 * i as f64])
            .collect();
        let al = super::super::dtw::warping_path(&m, &m, Some(3)).unwrap();
        assert_eq!(r_squared(&m, &m, &al.path), Some(1.0));
        assert_eq!(mae(&m, &m, &al.path), 0.0);
    }

    #[test]
    fn predicting_the_mean_gives_zero_and_hand_computed_values() {
        // Measured x = 0, 1, 2, 3 (mean 1.5, SS_tot = 5), y = z = 0.
        let m: Vec<[f64; 3]> = (0..4).map(|i| [i as f64, 0.0, 0.0]).collect();
        let lockstep: Vec<(usize, usize)> = (0..4).map(|i| (i, i)).collect();
        let flat = vec![[1.5, 0.0, 0.0]; 4];
        assert_eq!(r_squared(&m, &flat, &lockstep), Some(0.0));
        assert_eq!(mae(&m, &flat, &lockstep), (1.5 + 0.5 + 0.5 + 1.5) / 4.0);
        // Route off by 1 in y everywhere: SS_res = 4, R² = 1 − 4/5; MAE = 1.
        let shifted: Vec<[f64; 3]> = m.iter().map(|p| [p[0], 1.0, 0.0]).collect();
        assert!((r_squared(&m, &shifted, &lockstep).unwrap() - 0.2).abs() < 1e-15);
        assert_eq!(mae(&m, &shifted, &lockstep), 1.0);
    }

    #[test]
    fn a_sample_matched_to_several_route_points_is_predicted_by_their_mean() {
        // Sample 1 (x = 1) is matched to route points x = 0.5 and 1.5: prediction 1, no error.
        let m = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let r = [
            [0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0],
            [1.5, 0.0, 0.0],
            [2.0, 0.0, 0.0],
        ];
        let path = [(0, 0), (1, 1), (1, 2), (2, 3)];
        assert_eq!(r_squared(&m, &r, &path), Some(1.0));
        // The MAE counts the pairs: (0 + 0.5 + 0.5 + 0) / 4.
        assert_eq!(mae(&m, &r, &path), 0.25);
    }

    #[test]
    fn constant_measured_track_has_no_r2() {
        let m = [[1.0, 2.0, 3.0]; 3];
        assert_eq!(r_squared(&m, &m, &[(0, 0), (1, 1), (2, 2)]), None);
    }

    #[test]
    fn projection_zeroes_the_dropped_axis() {
        let p = [1.0, 2.0, 3.0];
        assert_eq!(Axes::Xy.project(p), [1.0, 2.0, 0.0]);
        assert_eq!(Axes::Xz.project(p), [1.0, 0.0, 3.0]);
        assert_eq!(Axes::Yz.project(p), [0.0, 2.0, 3.0]);
        assert_eq!(Axes::Xyz.project(p), p);
    }
}
