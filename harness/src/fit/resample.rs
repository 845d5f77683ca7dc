//! Resampling a measured track to the simulator's time step.
//!
//! Trackers run at their own rate (the paper's at 75 Hz) and may drop or jitter frames; the fit
//! compares at one common `dt`. The resampled track starts at the first measured time and has a
//! sample every `dt` up to the last measured time, each position linearly interpolated between
//! the two measured samples around it. Velocity, phase and odor columns are dropped (the fit uses
//! positions only); the flight name and condition are kept.

use crate::tracks::Track;

/// `track` resampled every `dt` seconds (`dt > 0`; the reader guarantees increasing times).
pub fn resample(track: &Track, dt: f64) -> Track {
    let (t, pos) = (&track.t, &track.pos);
    let mut out_t = Vec::new();
    let mut out_pos = Vec::new();
    if let (Some(&t0), Some(&t_end)) = (t.first(), t.last()) {
        // A hair of tolerance so that t_end = t0 + k·dt keeps its last sample despite rounding.
        let count = ((t_end - t0) / dt + 1e-9).floor() as usize + 1;
        out_t.reserve(count);
        out_pos.reserve(count);
        let mut seg = 0;
        for k in 0..count {
            let tk = t0 + k as f64 * dt;
            while seg + 2 < t.len() && t[seg + 1] <= tk {
                seg += 1;
            }
            let p = if t.len() == 1 {
                pos[0]
            } else {
                let w = ((tk - t[seg]) / (t[seg + 1] - t[seg])).clamp(0.0, 1.0);
                std::array::from_fn(|a| pos[seg][a] + w * (pos[seg + 1][a] - pos[seg][a]))
            };
            out_t.push(tk);
            out_pos.push(p);
        }
    }
    Track {
        flight: track.flight.clone(),
        condition: track.condition,
        t: out_t,
        pos: out_pos,
        vel: None,
        phase: None,
        odor: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(t: &[f64], x: &[f64]) -> Track {
        Track {
            flight: "a".into(),
            condition: None,
            t: t.to_vec(),
            pos: x.iter().map(|&x| [x, 2.0 * x, -x]).collect(),
            vel: None,
            phase: None,
            odor: None,
        }
    }

    #[test]
    fn uneven_samples_are_interpolated_onto_the_grid() {
        // x(t) = 3t sampled unevenly: the grid values are exact.
        let t = [0.1, 0.13, 0.3, 0.31, 0.52];
        let r = resample(&track(&t, &t.map(|t| 3.0 * t)), 0.1);
        assert_eq!(r.t.len(), 5);
        for (k, (&tk, p)) in r.t.iter().zip(&r.pos).enumerate() {
            assert!((tk - (0.1 + 0.1 * k as f64)).abs() < 1e-12);
            assert!((p[0] - 3.0 * tk).abs() < 1e-12 && (p[1] - 6.0 * tk).abs() < 1e-12);
        }
    }

    #[test]
    fn the_same_rate_is_kept_and_the_last_sample_survives_rounding() {
        let dt = 1.0 / 75.0;
        let t: Vec<f64> = (0..100).map(|i| i as f64 * dt).collect();
        let x: Vec<f64> = (0..100).map(|i| (i as f64).sin()).collect();
        let r = resample(&track(&t, &x), dt);
        assert_eq!(r.t.len(), 100);
        for (p, x) in r.pos.iter().zip(&x) {
            assert!((p[0] - x).abs() < 1e-9);
        }
    }

    #[test]
    fn a_coarser_grid_picks_midpoints() {
        let r = resample(&track(&[0.0, 1.0, 2.0, 3.0], &[0.0, 10.0, 0.0, 10.0]), 1.5);
        assert_eq!(r.t, [0.0, 1.5, 3.0]);
        assert_eq!(
            r.pos.iter().map(|p| p[0]).collect::<Vec<_>>(),
            [0.0, 5.0, 10.0]
        );
    }
}
