//! The table writers on simulated-looking tracks: 100 flights × 1000 samples with every column
//! (`flight,t,x,y,z,vx,vy,vz,phase,odor`), from `Track`s to bytes, as CSV and as Parquet.
//! Criterion reports rows per second (throughput elements).
//!
//! Run briefly: `cargo bench --bench table_writers -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` defines an undocumented `pub fn`.
#![allow(missing_docs)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mothnav_harness::table::Format;
use mothnav_harness::tracks::{Track, write_tracks};
use mothnav_navigator::Phase;
use std::hint::black_box;

const FLIGHTS: usize = 100;
const SAMPLES: usize = 1000;

fn tracks() -> Vec<Track> {
    let dt = 0.01;
    (0..FLIGHTS)
        .map(|f| {
            let s = |i: usize, k: f64| ((i as f64) * 0.037 * k + f as f64).sin();
            Track {
                flight: f.to_string(),
                condition: None,
                t: (0..SAMPLES).map(|i| i as f64 * dt).collect(),
                pos: (0..SAMPLES)
                    .map(|i| [2.0 - 0.002 * i as f64, 0.3 * s(i, 1.0), 0.1 * s(i, 0.5)])
                    .collect(),
                vel: Some(
                    (0..SAMPLES)
                        .map(|i| [-0.2, 0.4 * s(i, 2.0), 0.1 * s(i, 3.0)])
                        .collect(),
                ),
                phase: Some(
                    (0..SAMPLES)
                        .map(|i| {
                            if (i / 50) % 2 == 0 {
                                Phase::Exploit
                            } else {
                                Phase::Explore
                            }
                        })
                        .collect(),
                ),
                odor: Some((0..SAMPLES).map(|i| i % 7 == 0).collect()),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let tracks = tracks();
    let mut group = c.benchmark_group("tracks writer");
    group.throughput(Throughput::Elements((FLIGHTS * SAMPLES) as u64));
    group.sample_size(10);
    for format in Format::ALL {
        group.bench_function(format.extension(), |b| {
            b.iter(|| {
                let mut out = Vec::with_capacity(64 << 20);
                write_tracks(format, &mut out, black_box(&tracks)).unwrap();
                black_box(out.len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
