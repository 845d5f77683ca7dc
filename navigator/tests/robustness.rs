//! Bad input never breaks a navigator: for every preset and every strategy combination,
//! arbitrary odor and wind readings (NaN, ±inf, zero, tiny, huge) for thousands of ticks give a
//! finite command within the speed limit, and the phase never returns to `Wait`.

mod common;

use common::{nav, norm};
use mothnav_navigator::{
    CastMode, NavigatorConfig, Phase, Preset, Sense, SurgeMode, Vec3, WaitMode,
};
use proptest::prelude::*;

/// One wind component: mostly ordinary values, often pathological ones.
fn component() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -2.0f32..2.0,
        1 => Just(0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => prop_oneof![Just(1e30f32), Just(-3e38f32), Just(1e-30f32), Just(f32::MIN_POSITIVE)],
        1 => any::<f32>(),
    ]
}

fn sense() -> impl Strategy<Value = Sense<f32>> {
    (any::<bool>(), component(), component(), component()).prop_map(|(odor, x, y, z)| Sense {
        odor,
        wind: Vec3::new(x, y, z),
    })
}

fn surge() -> impl Strategy<Value = SurgeMode> {
    prop_oneof![
        Just(SurgeMode::Upwind),
        (0.0f32..1.57).prop_map(|beta| SurgeMode::UpwindAngle { beta }),
        (0.0f32..1.57).prop_map(|beta| SurgeMode::LiConstant { beta }),
        Just(SurgeMode::LiProgressive {
            beta_early: 0.17,
            beta_mid: 1.13,
            beta_late: 1.4,
            t_early: 0.1,
            t_mid: 0.3,
        }),
        (0.01f32..5.0, 0.01f32..5.0).prop_map(|(hold_factor, first_leg_factor)| {
            SurgeMode::CrossingTime {
                hold_factor,
                first_leg_factor,
            }
        }),
    ]
}

fn cast() -> impl Strategy<Value = CastMode> {
    prop_oneof![
        Just(CastMode::Hover),
        Just(CastMode::Crosswind),
        (0.02f32..1.0).prop_map(|leg_time| CastMode::Zigzag { leg_time }),
        (0.02f32..1.0, 1.0f32..3.0)
            .prop_map(|(leg_time, growth)| CastMode::ExpandingZigzag { leg_time, growth }),
        (0.02f32..1.0, 2u32..9, 1.0f32..8.0).prop_map(|(leg_time, every, factor)| {
            CastMode::CardeSweeps {
                leg_time,
                every,
                factor,
            }
        }),
    ]
}

fn wait() -> impl Strategy<Value = WaitMode> {
    prop_oneof![
        Just(WaitMode::Hover),
        Just(WaitMode::Crosswind),
        (0.0f32..5.0).prop_map(|angular_diffusion| WaitMode::RandomWalk { angular_diffusion }),
    ]
}

fn config() -> impl Strategy<Value = NavigatorConfig> {
    prop_oneof![
        proptest::sample::select(Preset::ALL.to_vec()).prop_map(NavigatorConfig::preset),
        (
            0.05f32..3.0,
            0.02f32..1.0,
            0.0f32..3.0,
            surge(),
            cast(),
            wait()
        )
            .prop_map(|(speed, hold_time, vertical_ratio, surge, cast, wait)| {
                NavigatorConfig {
                    speed,
                    hold_time,
                    vertical_ratio,
                    surge,
                    cast,
                    wait,
                }
            }),
    ]
}

/// Drives `cfg` with `senses` repeated to `ticks` ticks; checks every command.
fn check(
    cfg: &NavigatorConfig,
    dt: f32,
    seed: u64,
    senses: &[Sense<f32>],
    ticks: usize,
) -> Result<(), TestCaseError> {
    let mut n = nav(cfg, dt, seed);
    let mut detected = false;
    for sense in senses.iter().cycle().take(ticks) {
        detected |= sense.odor;
        let c = n.step(*sense);
        prop_assert!(
            c.velocity.is_finite(),
            "non-finite {:?} for {:?}",
            c.velocity,
            sense
        );
        let speed = norm(c.velocity);
        let limit = f64::from(cfg.speed) * (1.0 + 1e-6);
        prop_assert!(speed <= limit, "|v| = {} > {}", speed, cfg.speed);
        prop_assert_eq!(c.phase == Phase::Wait, !detected);
        prop_assert_eq!(c.phase, n.phase());
        if sense.odor {
            prop_assert_eq!(c.phase, Phase::Exploit);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Arbitrary readings, odor flipping arbitrarily, 5000 ticks.
    #[test]
    fn arbitrary_input_gives_finite_bounded_commands(
        cfg in config(),
        dt in prop_oneof![Just(1.0f32 / 75.0), 1e-4f32..=1.0],
        seed in any::<u64>(),
        senses in proptest::collection::vec(sense(), 1..400),
    ) {
        prop_assume!(cfg.validate(dt).is_ok());
        check(&cfg, dt, seed, &senses, 5000)?;
    }

    /// Odor flipping every tick, with a wind that is good only every other tick.
    #[test]
    fn odor_flipping_every_tick(cfg in config(), seed in any::<u64>()) {
        let senses = [
            Sense { odor: true, wind: Vec3::new(0.25, 0.01, -0.02) },
            Sense { odor: false, wind: Vec3::new(f32::NAN, 0.0, 0.0) },
        ];
        check(&cfg, 1.0 / 75.0, seed, &senses, 5000)?;
    }
}

#[test]
fn every_preset_survives_a_long_pathological_run() {
    let senses: Vec<Sense<f32>> = (0..997u32)
        .map(|i| {
            let odor = i % 13 < 3 || i % 101 == 0;
            let wind = match i % 7 {
                0 => Vec3::new(f32::NAN, 0.0, 0.0),
                1 => Vec3::ZERO,
                2 => Vec3::new(f32::INFINITY, f32::NEG_INFINITY, 0.0),
                3 => Vec3::new(1e30, -1e30, 1e30),
                4 => Vec3::new(0.0, 0.0, 0.3),
                _ => Vec3::new(0.25, 0.05 * (i as f32).sin(), 0.02),
            };
            Sense { odor, wind }
        })
        .collect();
    for preset in Preset::ALL {
        for dt in [1e-4, 1.0 / 75.0, 0.1] {
            if let Err(e) = check(&NavigatorConfig::preset(preset), dt, 42, &senses, 200_000) {
                panic!("{preset} at dt {dt}: {e}");
            }
        }
    }
}

/// The same guarantees in fixed point, where |wind|² saturates for winds above ~181 m/s.
#[cfg(feature = "fixed")]
mod fixed_point {
    use super::{config, sense};
    use mothnav_navigator::{Fix, Navigator, Phase, Scalar, Sense, Vec3};
    use proptest::prelude::*;
    use rand_core::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn to_fix(s: Sense<f32>) -> Sense<Fix> {
        let w = s.wind;
        Sense {
            odor: s.odor,
            wind: Vec3::new(Fix::from_f32(w.x), Fix::from_f32(w.y), Fix::from_f32(w.z)),
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn fixed_point_commands_stay_within_the_speed_limit(
            cfg in config(),
            seed in any::<u64>(),
            senses in proptest::collection::vec(sense(), 1..200),
            huge in any::<bool>(),
        ) {
            let dt = 1.0 / 75.0;
            prop_assume!(cfg.validate(dt).is_ok());
            let mut n = match Navigator::<Fix, _>::new(&cfg, dt, Xoshiro256PlusPlus::seed_from_u64(seed)) {
                Ok(n) => n,
                Err(e) => return Err(TestCaseError::fail(e.to_string())),
            };
            let mut detected = false;
            for (i, s) in senses.iter().cycle().take(3000).enumerate() {
                let mut s = *s;
                if huge && i % 3 == 0 {
                    s.wind = Vec3::new(2e4, -3e4, 1e4); // saturates |w|² in Q16.16
                }
                detected |= s.odor;
                let c = n.step(to_fix(s));
                let v = c.velocity.to_f32();
                let speed = super::norm(v);
                // Q16.16 rounding: |dir|² is exact to a few units of 1.5e-5.
                let limit = f64::from(cfg.speed) * (1.0 + 1e-4) + 5e-5;
                prop_assert!(speed <= limit, "|v| = {} > {}", speed, cfg.speed);
                prop_assert_eq!(c.phase == Phase::Wait, !detected);
            }
        }
    }
}
