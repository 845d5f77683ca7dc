//! One navigator tick per preset, in `f32` on the host (issue 2's bar: ≤ 25 ns median).
//!
//! Each iteration runs a fresh copy of the navigator through a fixed 4096-tick sensor trace:
//! 200 ticks without odor (Wait), then odor patches of 2–20 ticks separated by gaps of 5–150
//! ticks (Exploit and Explore, with cast legs turning), in a 0.25 m/s wind that meanders by a
//! few degrees and drops out (NaN) now and then. Throughput is in ticks, so criterion's time per
//! element is the time per tick.
// `criterion_group!` expands to an undocumented `pub fn`.
#![allow(missing_docs)]

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use mothnav_harness::rng::{Domain, stream};
use mothnav_navigator::{Navigator, NavigatorConfig, Preset, Sense, Vec3};
use rand_core::RngCore;
use std::hint::black_box;

const TICKS: usize = 4096;
const DT: f32 = 1.0 / 75.0;

/// The sensor trace described in the module docs, from one seed.
fn trace(seed: u64) -> Vec<Sense<f32>> {
    let mut rng = stream(seed, Domain::Sensor, 0);
    let mut uniform = |lo: u32, hi: u32| lo + rng.next_u32() % (hi - lo + 1);
    let mut odor = vec![false; 200];
    while odor.len() < TICKS {
        odor.extend(std::iter::repeat_n(true, uniform(2, 20) as usize));
        odor.extend(std::iter::repeat_n(false, uniform(5, 150) as usize));
    }
    odor.truncate(TICKS);
    odor.iter()
        .enumerate()
        .map(|(t, &odor)| {
            let phase = t as f32 * 0.02;
            let wind = if t % 97 == 0 {
                Vec3::new(f32::NAN, 0.0, 0.0)
            } else {
                Vec3::new(0.25, 0.03 * phase.sin(), 0.01 * (0.7 * phase).cos())
            };
            Sense { odor, wind }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let senses = trace(2);
    let mut group = c.benchmark_group("navigator_step");
    group.throughput(Throughput::Elements(TICKS as u64));
    for preset in Preset::ALL {
        let cfg = NavigatorConfig::preset(preset);
        let fresh = match Navigator::<f32, _>::new(&cfg, DT, stream(1, Domain::Navigator, 0)) {
            Ok(n) => n,
            Err(e) => panic!("preset {preset}: {e}"),
        };
        group.bench_function(preset.as_str(), |b| {
            b.iter_batched_ref(
                || fresh.clone(),
                |nav| {
                    let mut acc = Vec3::<f32>::ZERO;
                    for s in &senses {
                        acc = acc + nav.step(black_box(*s)).velocity;
                    }
                    black_box(acc)
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
