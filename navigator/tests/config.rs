//! Construction rejects bad `dt` and bad parameters, naming the parameter; presets parse.

mod common;

use common::nav;
use mothnav_navigator::{
    CastMode, ConfigError, Follower, Navigator, NavigatorConfig, Preset, SurgeMode, WaitMode,
};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

fn build(cfg: &NavigatorConfig, dt: f32) -> Result<(), ConfigError> {
    Navigator::<f32, _>::new(cfg, dt, Xoshiro256PlusPlus::seed_from_u64(0)).map(|_| ())
}

fn rejected(cfg: &NavigatorConfig, dt: f32) -> &'static str {
    let by_validate = cfg
        .validate(dt)
        .expect_err("validate accepted a bad config");
    let by_new = build(cfg, dt).expect_err("Navigator::new accepted a bad config");
    assert_eq!(by_validate, by_new);
    by_new.parameter
}

#[test]
fn presets_are_valid_at_the_tracking_rate() {
    for p in Preset::ALL {
        assert_eq!(
            NavigatorConfig::preset(p).validate(1.0 / 75.0),
            Ok(()),
            "{p}"
        );
    }
}

#[test]
fn bad_dt_is_rejected() {
    let cfg = NavigatorConfig::preset(Preset::Liberzon);
    for dt in [0.0, -0.01, 5e-5, 1.5, f32::NAN, f32::INFINITY] {
        assert_eq!(rejected(&cfg, dt), "dt", "dt = {dt}");
    }
    // The ends of the range are accepted (the leg and hold times still fit one tick).
    let mut cfg = cfg;
    cfg.cast = CastMode::Zigzag { leg_time: 1.0 };
    assert_eq!(build(&cfg, 1e-4), Ok(()));
    assert_eq!(build(&cfg, 1.0), Ok(()));
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    let base = NavigatorConfig::preset(Preset::CardeFinalSweeps);
    let dt = 0.01;
    let with = |f: &dyn Fn(&mut NavigatorConfig)| {
        let mut c = base.clone();
        f(&mut c);
        c
    };
    let cases: Vec<(NavigatorConfig, &str)> = vec![
        (with(&|c| c.speed = 0.0), "speed"),
        (with(&|c| c.speed = -1.0), "speed"),
        (with(&|c| c.speed = f32::NAN), "speed"),
        (with(&|c| c.speed = 1e3), "speed"),
        (with(&|c| c.hold_time = 0.005), "hold_time"),
        (with(&|c| c.hold_time = f32::INFINITY), "hold_time"),
        (with(&|c| c.hold_time = 1e9), "hold_time"),
        (with(&|c| c.vertical_ratio = -0.1), "vertical_ratio"),
        (
            with(&|c| c.surge = SurgeMode::UpwindAngle { beta: 2.0 }),
            "surge.beta",
        ),
        (
            with(&|c| c.surge = SurgeMode::LiConstant { beta: -0.1 }),
            "surge.beta",
        ),
        (
            with(&|c| {
                c.surge = SurgeMode::LiProgressive {
                    beta_early: 0.1,
                    beta_mid: 0.5,
                    beta_late: 1.0,
                    t_early: 0.3,
                    t_mid: 0.3,
                }
            }),
            "surge.t_mid",
        ),
        (
            with(&|c| {
                c.surge = SurgeMode::LiProgressive {
                    beta_early: 0.1,
                    beta_mid: f32::NAN,
                    beta_late: 1.0,
                    t_early: 0.1,
                    t_mid: 0.3,
                }
            }),
            "surge.beta_mid",
        ),
        (
            with(&|c| {
                c.surge = SurgeMode::CrossingTime {
                    hold_factor: 0.0,
                    first_leg_factor: 1.5,
                }
            }),
            "surge.hold_factor",
        ),
        (
            with(&|c| {
                c.surge = SurgeMode::CrossingTime {
                    hold_factor: 1.0,
                    first_leg_factor: -1.0,
                }
            }),
            "surge.first_leg_factor",
        ),
        (
            with(&|c| c.cast = CastMode::Zigzag { leg_time: 0.001 }),
            "cast.leg_time",
        ),
        (
            with(&|c| {
                c.cast = CastMode::ExpandingZigzag {
                    leg_time: 0.5,
                    growth: 0.9,
                }
            }),
            "cast.growth",
        ),
        (
            with(&|c| {
                c.cast = CastMode::CardeSweeps {
                    leg_time: 0.2,
                    every: 1,
                    factor: 3.0,
                }
            }),
            "cast.every",
        ),
        (
            with(&|c| {
                c.cast = CastMode::CardeSweeps {
                    leg_time: 0.2,
                    every: 7,
                    factor: 0.5,
                }
            }),
            "cast.factor",
        ),
        (
            with(&|c| {
                c.wait = WaitMode::RandomWalk {
                    angular_diffusion: -1.0,
                }
            }),
            "wait.angular_diffusion",
        ),
        (
            with(&|c| {
                c.wait = WaitMode::RandomWalk {
                    angular_diffusion: 100.0,
                }
            }),
            "wait.angular_diffusion",
        ),
    ];
    for (cfg, name) in &cases {
        assert_eq!(rejected(cfg, dt), *name, "{cfg:?}");
    }
}

#[test]
fn crossing_time_ignores_hold_time() {
    let mut cfg = NavigatorConfig::preset(Preset::Liberzon);
    cfg.hold_time = f32::NAN;
    assert_eq!(build(&cfg, 0.01), Ok(()));
}

#[test]
fn times_round_to_the_nearest_tick() {
    // 0.014 s at dt 0.01 s is 1.4 ticks → 1 tick of hold; 0.016 s → 2 ticks.
    for (hold, ticks) in [(0.014f32, 1usize), (0.016, 2)] {
        let mut cfg = NavigatorConfig::preset(Preset::CardeFinalSweeps);
        cfg.hold_time = hold;
        let mut n = nav(&cfg, 0.01, 0);
        let wind = common::tunnel_wind();
        common::run(&mut n, 1, true, wind);
        let exploit = common::run(&mut n, 10, false, wind)
            .iter()
            .take_while(|c| c.phase == mothnav_navigator::Phase::Exploit)
            .count();
        assert_eq!(exploit, ticks, "hold {hold}");
    }
}

#[test]
fn error_messages_name_the_parameter() {
    let mut cfg = NavigatorConfig::preset(Preset::Benelli);
    cfg.cast = CastMode::ExpandingZigzag {
        leg_time: 0.5,
        growth: 0.0,
    };
    let msg = cfg.validate(0.01).unwrap_err().to_string();
    assert!(
        msg.contains("`cast.growth`") && msg.contains("[1, 10]"),
        "{msg}"
    );
}

#[test]
fn presets_round_trip_through_their_names() {
    for p in Preset::ALL {
        assert_eq!(p.as_str().parse::<Preset>(), Ok(p));
        assert_eq!(p.to_string(), p.as_str());
    }
    let names: Vec<&str> = Preset::ALL.iter().map(|p| p.as_str()).collect();
    assert_eq!(
        names,
        [
            "liberzon",
            "benelli",
            "carde_final_sweeps",
            "carde_large_final_sweeps"
        ]
    );
    let err = "carde".parse::<Preset>().unwrap_err().to_string();
    for name in names {
        assert!(err.contains(name), "{err}");
    }
}

#[test]
fn follower_rejects_bad_bounds() {
    for a in [0.0, -1.0, f32::NAN] {
        assert_eq!(
            Follower::<f32>::new(a, 0.01).unwrap_err().parameter,
            "a_max",
            "a_max = {a}"
        );
    }
    assert_eq!(Follower::<f32>::new(1.0, 0.0).unwrap_err().parameter, "dt");
    assert!(Follower::<f32>::new(f32::INFINITY, 0.01).is_ok());
}
