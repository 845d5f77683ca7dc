//! Banded 3D DTW, n = m = 1000 (issue 5 bar: band 100 ≤ 1 ms, full ≤ 5 ms).
//! Compare with `python scripts/dtw_reference.py` (dtaidistance, C) on the same series.
#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{Criterion, criterion_group, criterion_main};
use mothnav_harness::fit::dtw;
use std::hint::black_box;

/// The deterministic series of `scripts/dtw_reference.py`.
fn series(n: usize, phase: f64) -> Vec<[f64; 3]> {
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

fn bench(c: &mut Criterion) {
    let (a, b) = (series(1000, 0.0), series(1000, 0.5));
    let mut g = c.benchmark_group("dtw_1000x1000_3d");
    g.bench_function("distance_band_100", |bn| {
        bn.iter(|| dtw::distance(black_box(&a), black_box(&b), Some(100)))
    });
    g.bench_function("distance_full", |bn| {
        bn.iter(|| dtw::distance(black_box(&a), black_box(&b), None))
    });
    g.bench_function("sq_distance_band_100_dtaidistance_cost", |bn| {
        bn.iter(|| {
            dtw::distance_with(
                black_box(&a),
                black_box(&b),
                Some(100),
                dtw::squared_euclidean,
            )
        })
    });
    g.bench_function("path_band_100", |bn| {
        bn.iter(|| dtw::warping_path(black_box(&a), black_box(&b), Some(100)))
    });
    g.bench_function("path_full", |bn| {
        bn.iter(|| dtw::warping_path(black_box(&a), black_box(&b), None))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
