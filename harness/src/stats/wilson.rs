//! The Wilson score interval of a binomial proportion.

/// The two-sided 95 % standard-normal quantile.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval for `successes` out of `n` at normal quantile `z`, as proportions:
/// `(p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)`. `(0, 1)` when `n` is 0.
pub fn wilson_interval(successes: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let centre = p + z2 / (2.0 * n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let denom = 1.0 + z2 / n;
    // At p̂ = 0 or 1 one end is exactly 0 or 1; set it so rounding cannot exclude p̂.
    let lo = if successes == 0 {
        0.0
    } else {
        ((centre - half) / denom).max(0.0)
    };
    let hi = if p >= 1.0 {
        1.0
    } else {
        ((centre + half) / denom).min(1.0)
    };
    (lo, hi)
}

/// A success rate in percent with its 95 % Wilson score interval, e.g. of the flights of one
/// competition or sweep cell that reached the source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuccessPct {
    /// `100 · successes / n` (0 when `n` is 0).
    pub pct: f64,
    /// Lower end of the 95 % Wilson interval, %.
    pub ci_low: f64,
    /// Upper end of the 95 % Wilson interval, %.
    pub ci_high: f64,
}

impl SuccessPct {
    /// The rate of `successes` out of `n` trials.
    pub fn of(successes: usize, n: usize) -> Self {
        let (lo, hi) = wilson_interval(successes, n, Z95);
        Self {
            pct: 100.0 * successes as f64 / n.max(1) as f64,
            ci_low: 100.0 * lo,
            ci_high: 100.0 * hi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn success_pct_is_the_share_and_the_interval_in_percent() {
        // 8 of 10 at z = 1.959964: z² = 3.841459; centre = 0.8 + 0.192073 = 0.992073;
        // half = 1.959964·√(0.016 + 0.009604) = 0.313618; denom = 1.384146;
        // (0.678455 / 1.384146, 1.305691 / 1.384146) = (0.490162, 0.943318).
        let s = SuccessPct::of(8, 10);
        assert_eq!(s.pct, 80.0);
        assert!((s.ci_low - 49.0162).abs() < 1e-3, "{s:?}");
        assert!((s.ci_high - 94.3318).abs() < 1e-3, "{s:?}");
        let none = SuccessPct::of(0, 0);
        assert_eq!((none.pct, none.ci_low, none.ci_high), (0.0, 0.0, 100.0));
    }

    #[test]
    fn wilson_matches_hand_computed_intervals() {
        // 8 of 10, z = 1.96: p̂ = 0.8, z² = 3.8416; centre = 0.8 + 0.19208 = 0.99208;
        // half = 1.96·√(0.016 + 0.009604) = 1.96·0.160012 = 0.313624; denom = 1.38416;
        // (0.678456 / 1.38416, 1.305704 / 1.38416) = (0.490157, 0.943319).
        let (lo, hi) = wilson_interval(8, 10, 1.96);
        assert!(
            (lo - 0.490_157).abs() < 1e-6 && (hi - 0.943_319).abs() < 1e-6,
            "{lo} {hi}"
        );
        // 0 of 20: lower bound 0, upper z²/(n + z²) = 3.8416/23.8416 = 0.161130.
        let (lo, hi) = wilson_interval(0, 20, 1.96);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.161_130).abs() < 1e-6, "{hi}");
        // All successes mirror no successes.
        let (lo, hi) = wilson_interval(20, 20, 1.96);
        assert!((lo - (1.0 - 0.161_130)).abs() < 1e-6 && (hi - 1.0).abs() < 1e-12);
        assert_eq!(wilson_interval(0, 0, 1.96), (0.0, 1.0));
    }
}
