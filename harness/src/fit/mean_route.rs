//! Averaging N simulated runs into one mean route.
//!
//! Runs last different times, so they are averaged in **normalised time**: each run (sampled at
//! the fixed simulator tick) is resampled by linear interpolation at `count` instants evenly
//! spread from its first to its last sample, `u = 0, 1/(count−1), …, 1`, and the k-th mean point
//! is the average of the runs' k-th points. Normalised time (rather than arc length) keeps the
//! mean route's speed profile: a run that hovers stays put in time, as a moth does. Which runs
//! are averaged is the caller's choice (the fit uses those that reached the source).

/// `series` linearly interpolated at `count` points evenly spaced over its sample index.
/// A single-sample series is repeated; an empty one gives an empty result.
pub fn resample_normalised(series: &[[f64; 3]], count: usize) -> Vec<[f64; 3]> {
    match series.len() {
        0 => Vec::new(),
        1 => vec![series[0]; count],
        len => {
            let last = (len - 1) as f64;
            let steps = count.saturating_sub(1).max(1) as f64;
            (0..count)
                .map(|k| {
                    let s = last * k as f64 / steps;
                    let i = (s.floor() as usize).min(len - 2);
                    let w = s - i as f64;
                    std::array::from_fn(|a| series[i][a] + w * (series[i + 1][a] - series[i][a]))
                })
                .collect()
        }
    }
}

/// The mean route of `runs` at `count` points of normalised time; empty runs are skipped, and an
/// empty result means there was no non-empty run.
pub fn mean_route<S: AsRef<[[f64; 3]]>>(runs: &[S], count: usize) -> Vec<[f64; 3]> {
    let mut sum = vec![[0.0; 3]; count];
    let mut used = 0usize;
    for run in runs.iter().map(AsRef::as_ref).filter(|r| !r.is_empty()) {
        for (s, p) in sum.iter_mut().zip(resample_normalised(run, count)) {
            for a in 0..3 {
                s[a] += p[a];
            }
        }
        used += 1;
    }
    if used == 0 {
        return Vec::new();
    }
    let inv = 1.0 / used as f64;
    sum.into_iter().map(|s| s.map(|v| v * inv)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_hits_the_ends_and_interpolates_linearly() {
        let s = [[0.0, 0.0, 0.0], [1.0, 10.0, 0.0], [3.0, 20.0, 1.0]];
        let r = resample_normalised(&s, 5);
        assert_eq!(
            r,
            [
                [0.0, 0.0, 0.0],
                [0.5, 5.0, 0.0],
                [1.0, 10.0, 0.0],
                [2.0, 15.0, 0.5],
                [3.0, 20.0, 1.0]
            ]
        );
        assert_eq!(resample_normalised(&s, 1), [[0.0, 0.0, 0.0]]);
        assert_eq!(
            resample_normalised(&[[1.0, 2.0, 3.0]], 2),
            [[1.0, 2.0, 3.0]; 2]
        );
    }

    #[test]
    fn mirror_casts_average_to_the_centre_line_across_durations() {
        // Two runs from x = 2 to x = 0 casting to +y and −y, one twice as long (twice the samples):
        // in normalised time their mean is the straight line with y = 0.
        let run = |n: usize, side: f64| -> Vec<[f64; 3]> {
            (0..n)
                .map(|i| {
                    let u = i as f64 / (n - 1) as f64;
                    [2.0 - 2.0 * u, side * (std::f64::consts::PI * u).sin(), 0.0]
                })
                .collect()
        };
        let mean = mean_route(&[run(101, 1.0), run(201, -1.0), Vec::new()], 11);
        assert_eq!(mean.len(), 11);
        for (k, p) in mean.iter().enumerate() {
            assert!((p[0] - (2.0 - 0.2 * k as f64)).abs() < 1e-12);
            assert!(p[1].abs() < 1e-12, "y = {} at {k}", p[1]);
        }
        assert!(mean_route::<Vec<[f64; 3]>>(&[], 5).is_empty());
    }
}
