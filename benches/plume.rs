//! Plume benches: one plume step (both conditions), a 100-agent concentration query, and the
//! pompy-equivalent loop of `scripts/pompy_bench.py` (the issue-3 bar).
//!
//! Run briefly: `cargo bench --bench plume -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` defines an undocumented `pub fn`.
#![allow(missing_docs)]

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use mothnav_harness::condition::Condition;
use mothnav_harness::plume::Plume;
use mothnav_harness::scenario::Scenario;
use std::hint::black_box;

/// The scenario of `scripts/pompy_bench.py`: defaults (3 m × 1 m × 1 m tunnel, 0.25 m/s, 13 × 5
/// × 5 wind grid, K = 0.1 m²/s, 3 % boundary noise, 20 puffs/s, 15 s warm-up) at dt = 0.01 s.
fn pompy_scenario() -> Scenario {
    let mut s = Scenario {
        dt: 0.01,
        ..Scenario::default()
    };
    s.puffs.release_rate = 20.0;
    s.validate()
        .expect("the pompy-equivalent scenario is valid");
    s
}

/// `agents` agents spread over x ∈ [2, 2.5], y ∈ [−0.2, 0.2] at z = 0, as in the script.
fn agents(n: usize) -> Vec<[f64; 3]> {
    let at = |lo: f64, hi: f64, i: usize| {
        if n == 1 {
            lo
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    };
    (0..n)
        .map(|i| [at(2.0, 2.5, i), at(-0.2, 0.2, i), 0.0])
        .collect()
}

/// The script's loop: each step advance the plume, sense concentration and wind at every
/// agent, move every agent upwind at 0.2 m/s.
fn pompy_loop(plume: &mut Plume, points: &mut [[f64; 3]], steps: usize, dt: f64) -> f64 {
    let mut conc = vec![0.0; points.len()];
    let mut checksum = 0.0;
    for _ in 0..steps {
        plume.step();
        plume.concentrations(points, &mut conc);
        for (p, c) in points.iter_mut().zip(&conc) {
            let w = plume.wind_at(*p);
            checksum += c + w[1];
            p[0] = (p[0] - 0.2 * dt).max(0.0);
        }
    }
    checksum
}

fn plume_step(c: &mut Criterion) {
    let scenario = Scenario::default();
    let mut group = c.benchmark_group("plume_step");
    for condition in Condition::ALL {
        let mut plume = Plume::new(&scenario, condition, 1, 0);
        group.bench_function(condition.as_str(), |b| b.iter(|| plume.step()));
    }
    group.finish();
}

fn concentrations_100_agents(c: &mut Criterion) {
    let plume = Plume::new(&Scenario::default(), Condition::Undisturbed, 1, 0);
    let points: Vec<[f64; 3]> = (0..100)
        .map(|i| {
            let f = i as f64 / 99.0;
            [
                0.1 + 2.4 * f,
                0.15 * (f * 37.0).sin(),
                0.1 * (f * 11.0).cos(),
            ]
        })
        .collect();
    let mut out = vec![0.0; points.len()];
    c.bench_function("concentrations_100_agents", |b| {
        b.iter(|| plume.concentrations(black_box(&points), &mut out))
    });
}

fn pompy_equivalent(c: &mut Criterion) {
    let scenario = pompy_scenario();
    let warm = Plume::new(&scenario, Condition::Undisturbed, 1, 0);
    let mut group = c.benchmark_group("pompy_equivalent");
    group.sample_size(20);
    for n in [100, 1] {
        group.bench_function(format!("{n}_agents_10s"), |b| {
            b.iter_batched(
                || (warm.clone(), agents(n)),
                |(mut plume, mut points)| {
                    black_box(pompy_loop(&mut plume, &mut points, 1000, scenario.dt))
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    plume_step,
    concentrations_100_agents,
    pompy_equivalent
);
criterion_main!(benches);
