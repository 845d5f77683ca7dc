//! Banded dynamic time warping (DTW) of 3D point series.
//!
//! `D(i, j) = cost(a[i], b[j]) + min(D(i-1, j-1), D(i-1, j), D(i, j-1))` with `D(-1, -1) = 0`;
//! the DTW distance is `D(n-1, m-1)`. The local cost is the Euclidean distance by default
//! ([`euclidean`]); [`squared_euclidean`] gives dtaidistance's convention (its reported distance
//! is the square root of the accumulated squared distances).
//!
//! **Band** (Sakoe–Chiba): with radius `r`, cell `(i, j)` is allowed when
//! `-(r + max(0, n-m)) ≤ j - i ≤ r + max(0, m-n)`, i.e. a band of half-width `r` around the
//! diagonal, widened on one side by the length difference so that the corner `(n-1, m-1)` is
//! always reachable. This is exactly dtaidistance's `window = r + 1`. Within the band the result
//! is exact; a band `r ≥ max(n, m)` is the full DTW.
//!
//! The distance uses two rolling rows (O(m) memory); [`warping_path`] additionally keeps one
//! backpointer byte per band cell (O(n·r) memory for a band, n·m for the full matrix).

/// Euclidean distance between two points: the default local cost.
#[inline]
pub fn euclidean(p: &[f64; 3], q: &[f64; 3]) -> f64 {
    squared_euclidean(p, q).sqrt()
}

/// Squared Euclidean distance between two points (dtaidistance's local cost).
#[inline]
pub fn squared_euclidean(p: &[f64; 3], q: &[f64; 3]) -> f64 {
    let (dx, dy, dz) = (p[0] - q[0], p[1] - q[1], p[2] - q[2]);
    dx * dx + dy * dy + dz * dz
}

/// An optimal alignment of two series.
#[derive(Clone, Debug, PartialEq)]
pub struct Alignment {
    /// The accumulated local cost along the path (the DTW distance).
    pub distance: f64,
    /// Index pairs `(i, j)` from `(0, 0)` to `(n-1, m-1)`, each step advancing `i`, `j` or both.
    pub path: Vec<(usize, usize)>,
}

/// The inclusive column range `[lo, hi]` of row `i` inside the band.
#[inline]
fn band_columns(i: usize, n: usize, m: usize, band: Option<usize>) -> (usize, usize) {
    match band {
        None => (0, m - 1),
        Some(r) => {
            let below = r.saturating_add(n.saturating_sub(m));
            let above = r.saturating_add(m.saturating_sub(n));
            (i.saturating_sub(below), i.saturating_add(above).min(m - 1))
        }
    }
}

/// Where the best predecessor of a cell is.
const DIAGONAL: u8 = 0;
const UP: u8 = 1;
const LEFT: u8 = 2;

/// Receives each band row's backpointers; `()` discards them (the distance-only case).
trait Trace {
    /// Whether backpointers are wanted at all (if not, the DP skips computing them).
    const RECORD: bool;
    fn row(&mut self, lo: usize, dirs: &[u8]);
}

impl Trace for () {
    const RECORD: bool = false;
    #[inline]
    fn row(&mut self, _lo: usize, _dirs: &[u8]) {}
}

/// Backpointers of every band row, stored contiguously.
struct Backpointers {
    /// Start of each row's backpointers in `dirs`, and its first column.
    rows: Vec<(usize, usize)>,
    dirs: Vec<u8>,
}

impl Trace for Backpointers {
    const RECORD: bool = true;
    fn row(&mut self, lo: usize, dirs: &[u8]) {
        self.rows.push((self.dirs.len(), lo));
        self.dirs.extend_from_slice(dirs);
    }
}

/// The dynamic program shared by [`distance_with`] and [`warping_path_with`].
///
/// `prev`/`cur` hold `D(i-1, ·)` / `D(i, ·)` shifted by one column (index 0 is column -1).
/// Only the band is written; the two cells bordering it are reset to infinity so that stale
/// values of older rows are never read.
fn fill<C, T>(a: &[[f64; 3]], b: &[[f64; 3]], band: Option<usize>, cost: C, trace: &mut T) -> f64
where
    C: Fn(&[f64; 3], &[f64; 3]) -> f64,
    T: Trace,
{
    let (n, m) = (a.len(), b.len());
    if n == 0 || m == 0 {
        return f64::INFINITY;
    }
    let mut prev = vec![f64::INFINITY; m + 1];
    let mut cur = vec![f64::INFINITY; m + 1];
    let mut costs = vec![0.0; m];
    let mut dirs = vec![DIAGONAL; if T::RECORD { m } else { 0 }];
    prev[0] = 0.0;
    for (i, p) in a.iter().enumerate() {
        let (lo, hi) = band_columns(i, n, m, band);
        // Local costs first: independent of each other, so this loop vectorises.
        for (c, q) in costs[lo..=hi].iter_mut().zip(&b[lo..=hi]) {
            *c = cost(p, q);
        }
        cur[lo] = f64::INFINITY;
        let mut left = f64::INFINITY;
        if T::RECORD {
            for j in lo..=hi {
                let (diag, up) = (prev[j], prev[j + 1]);
                let (mut best, mut dir) = (diag, DIAGONAL);
                if up < best {
                    (best, dir) = (up, UP);
                }
                if left < best {
                    (best, dir) = (left, LEFT);
                }
                left = costs[j] + best;
                cur[j + 1] = left;
                dirs[j] = dir;
            }
            trace.row(lo, &dirs[lo..=hi]);
        } else {
            // Distance only: branch-free minimum, no bounds checks; the chain through `left` is
            // the only dependency between cells.
            let above = prev[lo..=hi + 1].windows(2);
            for ((c, out), p) in costs[lo..=hi]
                .iter()
                .zip(&mut cur[lo + 1..=hi + 1])
                .zip(above)
            {
                left = c + p[0].min(p[1]).min(left);
                *out = left;
            }
        }
        if hi + 2 <= m {
            cur[hi + 2] = f64::INFINITY;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m]
}

/// DTW distance with the Euclidean local cost; `band = None` is the full matrix.
/// Returns infinity if either series is empty (no alignment exists).
pub fn distance(a: &[[f64; 3]], b: &[[f64; 3]], band: Option<usize>) -> f64 {
    fill(a, b, band, euclidean, &mut ())
}

/// DTW distance with a chosen local cost (e.g. [`squared_euclidean`]).
pub fn distance_with<C>(a: &[[f64; 3]], b: &[[f64; 3]], band: Option<usize>, cost: C) -> f64
where
    C: Fn(&[f64; 3], &[f64; 3]) -> f64,
{
    fill(a, b, band, cost, &mut ())
}

/// The optimal warping path and its distance, Euclidean local cost. `None` if a series is empty.
pub fn warping_path(a: &[[f64; 3]], b: &[[f64; 3]], band: Option<usize>) -> Option<Alignment> {
    warping_path_with(a, b, band, euclidean)
}

/// The optimal warping path with a chosen local cost. Ties prefer the diagonal step, then the
/// step that advances `i`.
pub fn warping_path_with<C>(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    band: Option<usize>,
    cost: C,
) -> Option<Alignment>
where
    C: Fn(&[f64; 3], &[f64; 3]) -> f64,
{
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let mut back = Backpointers {
        rows: Vec::with_capacity(a.len()),
        dirs: Vec::new(),
    };
    let distance = fill(a, b, band, cost, &mut back);
    let (mut i, mut j) = (a.len() - 1, b.len() - 1);
    let mut path = vec![(i, j)];
    while (i, j) != (0, 0) {
        let (start, lo) = back.rows[i];
        match back.dirs[start + j - lo] {
            DIAGONAL => (i, j) = (i - 1, j - 1),
            UP => i -= 1,
            _ => j -= 1,
        }
        path.push((i, j));
    }
    path.reverse();
    Some(Alignment { distance, path })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

    /// The textbook O(n·m) recursion over the full matrix, no band, no rolling rows.
    fn reference(a: &[[f64; 3]], b: &[[f64; 3]], band: Option<usize>) -> f64 {
        let (n, m) = (a.len(), b.len());
        let allowed = |i: usize, j: usize| match band {
            None => true,
            Some(r) => {
                let d = j as i64 - i as i64;
                let (n, m, r) = (n as i64, m as i64, r as i64);
                d >= -(r + (n - m).max(0)) && d <= r + (m - n).max(0)
            }
        };
        let mut d = vec![vec![f64::INFINITY; m + 1]; n + 1];
        d[0][0] = 0.0;
        for i in 1..=n {
            for j in 1..=m {
                if allowed(i - 1, j - 1) {
                    let best = d[i - 1][j - 1].min(d[i - 1][j]).min(d[i][j - 1]);
                    d[i][j] = euclidean(&a[i - 1], &b[j - 1]) + best;
                }
            }
        }
        d[n][m]
    }

    fn random_walk(rng: &mut crate::rng::Rng, n: usize) -> Vec<[f64; 3]> {
        let mut p = [0.0; 3];
        (0..n)
            .map(|_| {
                for v in &mut p {
                    *v += rng.random_range(-1.0..1.0);
                }
                p
            })
            .collect()
    }

    fn close(x: f64, y: f64) -> bool {
        (x - y).abs() <= 1e-9 * x.abs().max(1.0)
    }

    #[test]
    fn full_band_equals_plain_reference_for_many_shapes() {
        let mut rng = crate::rng::stream(1, crate::rng::Domain::Stats, 0);
        for (n, m) in [(1, 1), (1, 7), (7, 1), (5, 5), (13, 29), (40, 17), (64, 64)] {
            let (a, b) = (random_walk(&mut rng, n), random_walk(&mut rng, m));
            let full = distance(&a, &b, None);
            assert!(close(full, reference(&a, &b, None)), "{n}x{m}");
            assert!(
                close(full, distance(&a, &b, Some(n.max(m)))),
                "{n}x{m} wide band"
            );
            let path = warping_path(&a, &b, None).unwrap();
            assert!(close(path.distance, full));
        }
    }

    #[test]
    fn banded_is_exact_within_the_band_and_never_below_full() {
        let mut rng = crate::rng::stream(2, crate::rng::Domain::Stats, 0);
        for (n, m, r) in [
            (30, 30, 0),
            (30, 30, 3),
            (25, 40, 2),
            (40, 25, 5),
            (50, 50, 10),
        ] {
            let (a, b) = (random_walk(&mut rng, n), random_walk(&mut rng, m));
            let banded = distance(&a, &b, Some(r));
            assert!(close(banded, reference(&a, &b, Some(r))), "{n}x{m} r={r}");
            assert!(banded >= distance(&a, &b, None) - 1e-12);
            assert!(banded.is_finite());
        }
    }

    #[test]
    fn zero_band_on_equal_lengths_is_the_lockstep_sum() {
        let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let b = [[0.0, 3.0, 4.0], [1.0, 0.0, 1.0], [2.0, 0.0, 0.0]];
        assert_eq!(distance(&a, &b, Some(0)), 5.0 + 1.0 + 0.0);
    }

    #[test]
    fn series_against_itself_is_zero_with_the_diagonal_path() {
        let mut rng = crate::rng::stream(3, crate::rng::Domain::Stats, 0);
        let a = random_walk(&mut rng, 50);
        assert_eq!(distance(&a, &a, Some(5)), 0.0);
        let al = warping_path(&a, &a, Some(5)).unwrap();
        assert_eq!(al.distance, 0.0);
        assert_eq!(al.path, (0..50).map(|i| (i, i)).collect::<Vec<_>>());
    }

    #[test]
    fn path_is_monotone_connected_in_band_and_its_cost_is_the_distance() {
        let mut rng = crate::rng::stream(4, crate::rng::Domain::Stats, 0);
        for (n, m, band) in [(20, 35, Some(4)), (35, 20, None), (30, 30, Some(2))] {
            let (a, b) = (random_walk(&mut rng, n), random_walk(&mut rng, m));
            let al = warping_path(&a, &b, band).unwrap();
            assert_eq!(al.path.first(), Some(&(0, 0)));
            assert_eq!(al.path.last(), Some(&(n - 1, m - 1)));
            for w in al.path.windows(2) {
                let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                assert!(di <= 1 && dj <= 1 && di + dj >= 1);
            }
            for &(i, j) in &al.path {
                let (lo, hi) = band_columns(i, n, m, band);
                assert!(lo <= j && j <= hi);
            }
            let sum: f64 = al.path.iter().map(|&(i, j)| euclidean(&a[i], &b[j])).sum();
            assert!(close(sum, al.distance));
            assert!(close(al.distance, distance(&a, &b, band)));
        }
    }

    #[test]
    fn a_time_shifted_copy_aligns_at_zero_cost() {
        // b repeats a's samples (a stretched in time): DTW must absorb the repetition.
        let a: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, 0.0, 0.0]).collect();
        let b: Vec<[f64; 3]> = (0..20).map(|i| [(i / 2) as f64, 0.0, 0.0]).collect();
        assert_eq!(distance(&a, &b, None), 0.0);
        // The band is widened by the length difference (10), which covers j = 2i.
        assert_eq!(distance(&a, &b, Some(0)), 0.0);
        // Lockstep on a 3-sample shift cannot absorb it: (i, i) pairs differ by up to 3.
        let c: Vec<[f64; 3]> = (0..10)
            .map(|i| [(i as f64 - 3.0).max(0.0), 0.0, 0.0])
            .collect();
        assert_eq!(distance(&a, &c, Some(0)), 3.0 * 10.0 - 3.0 - 2.0 - 1.0);
        // a[7..10] = 7, 8, 9 exceed max(c) = 6: at least 1 + 2 + 3, and the band allows it.
        assert_eq!(distance(&a, &c, Some(3)), 6.0);
    }

    /// The deterministic series of `scripts/dtw_reference.py` (`series(n, phase)`).
    fn test_series(n: usize, phase: f64) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let i = i as f64;
                [
                    (0.013 * i + phase).sin(),
                    (0.021 * i + 2.0 * phase).cos(),
                    (0.007 * i + 1.0).sin() * (1.0 + phase),
                ]
            })
            .collect()
    }

    #[test]
    fn matches_dtaidistance() {
        // Generated by scripts/dtw_reference.py (dtaidistance 2.5.1, dtw_ndim.distance_fast,
        // window = r + 1); dtaidistance reports sqrt of the accumulated squared distances.
        let expected = [
            (50, 50, None, 6.175692532701037),
            (50, 50, Some(5), 6.83268714030344),
            (40, 65, None, 8.944500041923234),
            (40, 65, Some(3), 9.111847458689265),
            (65, 40, Some(0), 4.998031356297283),
            (1000, 1000, Some(100), 14.578342994534388),
        ];
        for (n, m, band, want) in expected {
            let (a, b) = (test_series(n, 0.0), test_series(m, 0.5));
            let got = distance_with(&a, &b, band, squared_euclidean).sqrt();
            assert!(
                (got - want).abs() < 1e-9,
                "{n}x{m} {band:?}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn empty_series_have_no_alignment() {
        assert_eq!(distance(&[], &[[0.0; 3]], None), f64::INFINITY);
        assert!(warping_path(&[[0.0; 3]], &[], None).is_none());
    }
}
