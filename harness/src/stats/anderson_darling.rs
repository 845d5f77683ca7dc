//! The k-sample Anderson–Darling test (Scholz & Stephens 1987), as scipy's `anderson_ksamp`.
//!
//! Tests whether k samples come from one common (unspecified) continuous distribution. The
//! statistic is the midrank version `A²_akN` (their eq. 7, which handles ties; scipy's default),
//! standardised as `(A²_akN − (k−1)) / σ_N` with the finite-sample variance σ²_N of their
//! eq. 4. The critical values at the significance levels [`SIGNIFICANCE_LEVELS`] are their Table
//! 2 interpolation `b0 + b1/√m + b2/m` (m = k−1), and the p-value follows scipy ≥ 1.9: a
//! quadratic least-squares fit of `ln(level)` against the critical values evaluated at the
//! statistic, capped at 0.25 and floored at 0.001 outside the tabulated range.

use thiserror::Error;

/// The significance levels of the tabulated critical values (scipy's order).
pub const SIGNIFICANCE_LEVELS: [f64; 7] = [0.25, 0.1, 0.05, 0.025, 0.01, 0.005, 0.001];

/// Why the test cannot be computed.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum AdError {
    /// Fewer than two samples.
    #[error("the Anderson–Darling test needs at least two samples, got {0}")]
    TooFewSamples(usize),
    /// A sample is empty.
    #[error("sample {0} of the Anderson–Darling test has no observations")]
    EmptySample(usize),
    /// A value is NaN or infinite.
    #[error("sample {sample} of the Anderson–Darling test has a non-finite value at {index}")]
    NonFinite {
        /// Which sample.
        sample: usize,
        /// Position in it.
        index: usize,
    },
    /// All observations are equal, or too few of them in total (N ≤ 3).
    #[error("the Anderson–Darling test needs at least 4 observations and 2 distinct values")]
    Degenerate,
}

/// How the p-value was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PValue {
    /// Interpolated between the tabulated levels.
    Interpolated,
    /// The statistic is below every critical value: the true p is larger than 0.25.
    Capped,
    /// The statistic is above every critical value: the true p is smaller than 0.001.
    Floored,
}

/// The outcome of the test.
#[derive(Clone, Debug, PartialEq)]
pub struct AndersonDarling {
    /// Standardised statistic (scipy's `statistic`).
    pub statistic: f64,
    /// Critical values at [`SIGNIFICANCE_LEVELS`].
    pub critical_values: [f64; 7],
    /// Approximate p-value (see [`PValue`]).
    pub p_value: f64,
    /// Whether `p_value` is interpolated, capped or floored.
    pub p_kind: PValue,
}

/// Number of elements of sorted `s` strictly below `x` and at most `x`.
fn counts(s: &[f64], x: f64) -> (usize, usize) {
    (
        s.partition_point(|&v| v < x),
        s.partition_point(|&v| v <= x),
    )
}

/// The midrank statistic `A²_akN` (Scholz & Stephens eq. 7).
fn midrank_statistic(sorted: &[Vec<f64>], pooled: &[f64], distinct: &[f64]) -> f64 {
    let big_n = pooled.len() as f64;
    let mut total = 0.0;
    for s in sorted {
        let n_i = s.len() as f64;
        let mut inner = 0.0;
        for &z in distinct {
            let (below, upto) = counts(pooled, z);
            let l = (upto - below) as f64;
            let b = below as f64 + l / 2.0;
            let (s_below, s_upto) = counts(s, z);
            let m = s_upto as f64 - (s_upto - s_below) as f64 / 2.0;
            inner +=
                l / big_n * (big_n * m - b * n_i).powi(2) / (b * (big_n - b) - big_n * l / 4.0);
        }
        total += inner / n_i;
    }
    total * (big_n - 1.0) / big_n
}

/// Variance of `A²_akN` under the null hypothesis (Scholz & Stephens eq. 4).
fn null_variance(sizes: &[usize], big_n: usize) -> f64 {
    let k = sizes.len() as f64;
    let nf = big_n as f64;
    let cap_h: f64 = sizes.iter().map(|&n| 1.0 / n as f64).sum();
    // h = Σ_{i=1}^{N-1} 1/i ; g = Σ_{i=1}^{N-2} Σ_{j=i+1}^{N-1} 1/((N-i)·j)
    let h: f64 = (1..big_n).map(|i| 1.0 / i as f64).sum();
    let mut g = 0.0;
    let mut tail = 0.0; // Σ_{j=i+1}^{N-1} 1/j, built from i = N-2 down to 1
    for i in (1..big_n - 1).rev() {
        tail += 1.0 / (i + 1) as f64;
        g += tail / (nf - i as f64);
    }
    let a = (4.0 * g - 6.0) * (k - 1.0) + (10.0 - 6.0 * g) * cap_h;
    let b = (2.0 * g - 4.0) * k * k + 8.0 * h * k + (2.0 * g - 14.0 * h - 4.0) * cap_h - 8.0 * h
        + 4.0 * g
        - 6.0;
    let c = (6.0 * h + 2.0 * g - 2.0) * k * k
        + (4.0 * h - 4.0 * g + 6.0) * k
        + (2.0 * h - 6.0) * cap_h
        + 4.0 * h;
    let d = (2.0 * h + 6.0) * k * k - 4.0 * h * k;
    (a * nf.powi(3) + b * nf * nf + c * nf + d) / ((nf - 1.0) * (nf - 2.0) * (nf - 3.0))
}

/// Critical values for `m = k − 1` (Scholz & Stephens Table 2 interpolation).
fn critical_values(m: f64) -> [f64; 7] {
    const B0: [f64; 7] = [0.675, 1.281, 1.645, 1.96, 2.326, 2.573, 3.085];
    const B1: [f64; 7] = [-0.245, 0.25, 0.678, 1.149, 1.822, 2.364, 3.615];
    const B2: [f64; 7] = [-0.105, -0.305, -0.362, -0.391, -0.396, -0.345, -0.154];
    std::array::from_fn(|i| B0[i] + B1[i] / m.sqrt() + B2[i] / m)
}

/// Least-squares quadratic `c0 + c1·x + c2·x²` through the points (numpy `polyfit(x, y, 2)`).
fn quadratic_fit(x: &[f64; 7], y: &[f64; 7]) -> Option<[f64; 3]> {
    let design = nalgebra::SMatrix::<f64, 7, 3>::from_fn(|r, c| x[r].powi(c as i32));
    let rhs = nalgebra::SVector::<f64, 7>::from_column_slice(y);
    let coef = design.svd(true, true).solve(&rhs, 1e-14).ok()?;
    Some([coef[0], coef[1], coef[2]])
}

/// Runs the k-sample Anderson–Darling test on `samples`.
pub fn anderson_ksamp(samples: &[&[f64]]) -> Result<AndersonDarling, AdError> {
    if samples.len() < 2 {
        return Err(AdError::TooFewSamples(samples.len()));
    }
    let mut sorted = Vec::with_capacity(samples.len());
    for (i, s) in samples.iter().enumerate() {
        if s.is_empty() {
            return Err(AdError::EmptySample(i));
        }
        if let Some(index) = s.iter().position(|v| !v.is_finite()) {
            return Err(AdError::NonFinite { sample: i, index });
        }
        let mut s = s.to_vec();
        s.sort_by(f64::total_cmp);
        sorted.push(s);
    }
    let mut pooled: Vec<f64> = sorted.iter().flatten().copied().collect();
    pooled.sort_by(f64::total_cmp);
    let mut distinct = pooled.clone();
    distinct.dedup();
    if distinct.len() < 2 || pooled.len() < 4 {
        return Err(AdError::Degenerate);
    }
    let sizes: Vec<usize> = sorted.iter().map(Vec::len).collect();
    let m = (samples.len() - 1) as f64;
    let raw = midrank_statistic(&sorted, &pooled, &distinct);
    let statistic = (raw - m) / null_variance(&sizes, pooled.len()).sqrt();
    let critical = critical_values(m);
    let (p_value, p_kind) = if statistic < critical[0] {
        (SIGNIFICANCE_LEVELS[0], PValue::Capped)
    } else if statistic > critical[6] {
        (SIGNIFICANCE_LEVELS[6], PValue::Floored)
    } else {
        let log_levels = SIGNIFICANCE_LEVELS.map(f64::ln);
        let [c0, c1, c2] = quadratic_fit(&critical, &log_levels).ok_or(AdError::Degenerate)?;
        (
            (c0 + c1 * statistic + c2 * statistic * statistic).exp(),
            PValue::Interpolated,
        )
    };
    Ok(AndersonDarling {
        statistic,
        critical_values: critical,
        p_value,
        p_kind,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (samples, statistic, critical values, p-value), generated by scripts/ad_reference.py.
    // 2.718 is scipy's critical value at 2.5 % for k = 2, not an approximation of e.
    #[allow(clippy::type_complexity, clippy::approx_constant)]
    const SCIPY: &[(&[&[f64]], f64, [f64; 7], f64)] = &[
        // scipy 1.17.1, numpy 2.4.6
        // two_normal_shifted
        (
            &[
                &[
                    -0.211, -0.518, 0.150, -1.790, 0.284, -0.322, -0.726, 0.099, -1.951, -0.158,
                    -0.731, 0.410,
                ],
                &[
                    1.042, -0.328, -0.333, -0.870, -0.188, 0.919, 1.457, 0.829, 0.635, -0.267,
                    0.796, -0.216, 0.840, 0.397, 1.456,
                ],
            ],
            3.2064785987260813,
            [
                0.32500000000000007,
                1.226,
                1.9609999999999999,
                2.718,
                3.752,
                4.592,
                6.546,
            ],
            0.016187379541256722,
        ),
        // three_with_ties
        (
            &[
                &[
                    1.000, 0.000, 2.000, 0.500, 2.000, 0.500, 2.500, 2.500, 1.000, 0.000,
                ],
                &[
                    0.500, 0.500, 2.500, 1.000, 2.500, 2.500, 0.500, 1.500, 2.500,
                ],
                &[
                    0.500, 1.500, 2.000, 2.000, 1.500, 1.000, 0.500, 1.000, 1.500, 2.500, 2.000,
                ],
            ],
            0.13509015323138968,
            [
                0.44925883860929594,
                1.3052766952966366,
                1.9434183976444794,
                2.576965691583343,
                3.4163485553218895,
                4.072100430724998,
                5.564191013989369,
            ],
            0.25,
        ),
        // clearly_different
        (
            &[
                &[
                    -1.904, -0.874, -0.146, -0.132, -0.662, -0.004, -0.513, 1.173, -0.809, 0.059,
                    -0.490, 0.855, -0.972, 0.877, -1.195, -1.367, -0.548, 0.092, -1.521, -0.504,
                ],
                &[
                    2.996, 2.964, 3.876, 3.784, 3.333, 3.913, 3.940, 1.891, 5.185, 2.951, 2.394,
                    3.600, 2.511, 3.627, 1.799, 3.725, 1.736, 3.376, 2.787, 2.499,
                ],
            ],
            20.043912434676297,
            [
                0.32500000000000007,
                1.226,
                1.9609999999999999,
                2.718,
                3.752,
                4.592,
                6.546,
            ],
            0.001,
        ),
        // same_distribution
        (
            &[
                &[
                    0.153, -0.575, -0.772, 0.395, 1.931, -0.998, 1.155, 1.082, -1.120, 0.190,
                    0.524, -0.911, 1.079, 0.878, 1.698, 0.390, 0.946, 1.812, 0.203, -0.500, -1.451,
                    0.286, -1.267, 1.098, 0.147, 0.811, 0.163, 1.238, -0.456, 0.050,
                ],
                &[
                    1.400, -1.258, 0.193, 0.975, -1.064, -0.700, -1.250, 1.181, -0.189, -0.315,
                    -1.413, -1.064, 0.927, -0.189, -0.401, 0.792, -0.906, 1.613, -0.368, -0.513,
                    -0.265, 0.037, 0.701, -0.699, -0.824,
                ],
                &[
                    0.038, 0.339, 0.877, -0.477, 0.967, -1.020, 1.386, -1.092, -0.086, 0.195,
                    1.013, 1.460, 0.049, 1.896, -0.820, 0.327, -0.237, 0.572, -0.952, -1.098,
                    1.283, 1.064, 0.561, -0.702, 0.592, 0.447, 1.233, 0.233,
                ],
                &[
                    -1.615, -0.216, -0.027, 0.792, -0.248, -1.058, 1.150, 0.386, -1.097, -0.664,
                    0.919, -1.349, 0.968, 0.023, -0.152, 0.866, -0.424, 0.056, 1.635, -0.845,
                    1.822, -1.686,
                ],
            ],
            0.2528367181062234,
            [
                0.4985491840485418,
                1.3236709006307399,
                1.9157768158438997,
                2.493042125965547,
                3.245932190463498,
                3.822856036364275,
                5.120787889787164,
            ],
            0.25,
        ),
        // r2_like_four_configs
        (
            &[
                &[
                    0.547, 0.635, 0.557, 0.574, 0.629, 0.638, 0.615, 0.563, 0.621, 0.598, 0.649,
                    0.609, 0.550, 0.584, 0.512, 0.621, 0.612, 0.591, 0.523,
                ],
                &[
                    0.601, 0.654, 0.611, 0.626, 0.677, 0.652, 0.540, 0.638, 0.573, 0.509, 0.678,
                    0.546, 0.604, 0.682, 0.655, 0.617, 0.576, 0.635, 0.617,
                ],
                &[
                    0.641, 0.619, 0.636, 0.525, 0.557, 0.608, 0.618, 0.569, 0.565, 0.599, 0.606,
                    0.698, 0.581, 0.627, 0.514, 0.595, 0.584, 0.536, 0.551,
                ],
                &[
                    0.608, 0.601, 0.545, 0.624, 0.635, 0.625, 0.681, 0.631, 0.645, 0.638, 0.646,
                    0.587, 0.626, 0.730, 0.656, 0.632, 0.617, 0.659, 0.640,
                ],
            ],
            3.234882291999851,
            [
                0.4985491840485418,
                1.3236709006307399,
                1.9157768158438997,
                2.493042125965547,
                3.245932190463498,
                3.822856036364275,
                5.120787889787164,
            ],
            0.010277144227863877,
        ),
    ];

    fn close(x: f64, y: f64, tol: f64) -> bool {
        (x - y).abs() <= tol * y.abs().max(1.0)
    }

    #[test]
    fn matches_scipy() {
        for (i, (samples, stat, crit, p)) in SCIPY.iter().enumerate() {
            let r = anderson_ksamp(samples).unwrap();
            assert!(
                close(r.statistic, *stat, 1e-10),
                "case {i}: {} vs {stat}",
                r.statistic
            );
            for (a, b) in r.critical_values.iter().zip(crit) {
                assert!(close(*a, *b, 1e-12), "case {i}");
            }
            assert!(
                close(r.p_value, *p, 1e-8),
                "case {i}: p {} vs {p}",
                r.p_value
            );
        }
    }

    #[test]
    fn p_value_kind_follows_the_table_range() {
        let kinds: Vec<PValue> = SCIPY
            .iter()
            .map(|c| anderson_ksamp(c.0).unwrap().p_kind)
            .collect();
        use PValue::*;
        assert_eq!(kinds, [Interpolated, Capped, Floored, Capped, Interpolated]);
    }

    #[test]
    fn the_statistic_ignores_sample_order_and_element_order() {
        let (a, b): (&[f64], &[f64]) = (&[0.3, 1.2, -0.5, 2.2, 0.9], &[1.1, 3.3, 2.0, 2.8]);
        let x = anderson_ksamp(&[a, b]).unwrap().statistic;
        let y = anderson_ksamp(&[b, a]).unwrap().statistic;
        let a_rev: Vec<f64> = a.iter().rev().copied().collect();
        let z = anderson_ksamp(&[&a_rev, b]).unwrap().statistic;
        assert!(close(x, y, 1e-12) && close(x, z, 1e-12));
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        assert_eq!(
            anderson_ksamp(&[&[1.0, 2.0]]),
            Err(AdError::TooFewSamples(1))
        );
        assert_eq!(
            anderson_ksamp(&[&[1.0, 2.0], &[]]),
            Err(AdError::EmptySample(1))
        );
        assert_eq!(
            anderson_ksamp(&[&[1.0, 2.0], &[3.0, f64::NAN]]),
            Err(AdError::NonFinite {
                sample: 1,
                index: 1
            })
        );
        assert_eq!(
            anderson_ksamp(&[&[1.0, 1.0], &[1.0, 1.0]]),
            Err(AdError::Degenerate)
        );
    }
}
