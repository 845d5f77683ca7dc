//! Behaviour of each surge, cast and wait strategy, checked against hand-computed tick counts
//! and geometry.

mod common;

use common::{ANGLE_TOL, LEN_TOL, Nav, angle, dot, nav, norm, run, run_lengths, tunnel_wind};
use mothnav_navigator::{
    CastMode, Command, NavigatorConfig, Phase, Preset, Sense, SurgeMode, Vec3, WaitMode,
};
use proptest::prelude::*;

/// A plain configuration: 0.5 m/s, hold 0.2 s, upwind surge, zigzag 0.3 s legs, hovering wait.
fn base() -> NavigatorConfig {
    NavigatorConfig {
        speed: 0.5,
        hold_time: 0.2,
        vertical_ratio: 0.0,
        surge: SurgeMode::Upwind,
        cast: CastMode::Zigzag { leg_time: 0.3 },
        wait: WaitMode::Hover,
    }
}

const DT: f32 = 0.01;

/// Detects odor for `patch` ticks, then steps `n` ticks without odor; returns those `n`.
fn after_patch(nav: &mut Nav, patch: usize, n: usize) -> Vec<Command<f32>> {
    run(nav, patch, true, tunnel_wind());
    run(nav, n, false, tunnel_wind())
}

/// Sign of each explore command's crosswind (y) component, in order.
fn cast_sides(cmds: &[Command<f32>]) -> Vec<bool> {
    cmds.iter()
        .filter(|c| c.phase == Phase::Explore)
        .map(|c| c.velocity.y > 0.0)
        .collect()
}

fn wind_strategy() -> impl Strategy<Value = Vec3<f32>> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0, 0.05f32..5.0)
        .prop_filter("direction", |(x, y, z, _)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z, s)| Vec3::new(x, y, z).scale(s / (x * x + y * y + z * z).sqrt()))
}

proptest! {
    /// Upwind and crossing-time surges point against the sensed wind, whatever its direction.
    #[test]
    fn surge_points_upwind(wind in wind_strategy(), crossing in any::<bool>()) {
        let mut cfg = base();
        if crossing {
            cfg.surge = SurgeMode::CrossingTime { hold_factor: 1.0, first_leg_factor: 1.5 };
        }
        let mut n = nav(&cfg, DT, 1);
        for c in run(&mut n, 5, true, wind) {
            prop_assert_eq!(c.phase, Phase::Exploit);
            prop_assert!(angle(c.velocity, -wind) < ANGLE_TOL, "{:?} vs wind {:?}", c.velocity, wind);
            prop_assert!((norm(c.velocity) - 0.5).abs() < 0.5 * LEN_TOL);
        }
    }

    /// An angled surge is `beta` off upwind, horizontally (perpendicular to the crosswind's up).
    #[test]
    fn angled_surge_is_beta_off_upwind(wind in wind_strategy(), beta in 0.0f32..1.5) {
        let mut cfg = base();
        cfg.surge = SurgeMode::UpwindAngle { beta };
        let mut n = nav(&cfg, DT, 2);
        let c = run(&mut n, 1, true, wind)[0];
        prop_assert!((angle(c.velocity, -wind) - f64::from(beta)).abs() < 2.0 * ANGLE_TOL);
        // Turned within the plane of upwind and the horizontal crosswind: no part along
        // (ẑ × wind) × wind, the "up" direction of the wind frame.
        let cross = Vec3::new(-wind.y, wind.x, 0.0);
        if norm(cross) > 1e-2 {
            let up = cross.cross(-wind);
            prop_assert!(dot(c.velocity, up).abs() / norm(up) < 1e-4);
        }
    }

    /// Casting stays in the plane perpendicular to the sensed wind, also in 3D.
    #[test]
    fn cast_is_perpendicular_to_wind(wind in wind_strategy(), ratio in 0.0f32..3.0) {
        let mut cfg = base();
        cfg.vertical_ratio = ratio;
        let mut n = nav(&cfg, DT, 3);
        run(&mut n, 3, true, wind);
        let cmds = run(&mut n, 200, false, wind);
        for c in cmds.iter().filter(|c| c.phase == Phase::Explore) {
            prop_assert!(dot(c.velocity, wind).abs() / norm(wind) < 1e-4);
            prop_assert!((norm(c.velocity) - 0.5).abs() < 0.5 * LEN_TOL);
        }
    }
}

#[test]
fn hold_time_is_honoured_to_the_tick() {
    // hold 0.2 s at dt 0.01 s = 20 ticks: ticks 1..=20 after the last detection still surge.
    let mut n = nav(&base(), DT, 4);
    let cmds = after_patch(&mut n, 7, 30);
    let phases: Vec<Phase> = cmds.iter().map(|c| c.phase).collect();
    assert!(
        phases[..20].iter().all(|&p| p == Phase::Exploit),
        "{phases:?}"
    );
    assert!(
        phases[20..].iter().all(|&p| p == Phase::Explore),
        "{phases:?}"
    );
}

#[test]
fn phases_start_waiting_and_never_return_to_wait() {
    let mut n = nav(&base(), DT, 5);
    assert!(
        run(&mut n, 10, false, tunnel_wind())
            .iter()
            .all(|c| c.phase == Phase::Wait)
    );
    assert_eq!(n.phase(), Phase::Wait);
    let c = n.step(Sense {
        odor: true,
        wind: tunnel_wind(),
    });
    assert_eq!((c.phase, n.phase()), (Phase::Exploit, Phase::Exploit));
    assert!(
        run(&mut n, 500, false, tunnel_wind())
            .iter()
            .all(|c| c.phase != Phase::Wait)
    );
}

#[test]
fn zigzag_legs_flip_after_the_leg_time() {
    // 0.3 s legs at dt 0.01 s = 30 ticks each, alternating sides, pure crosswind in 2D.
    let mut n = nav(&base(), DT, 6);
    let cmds = after_patch(&mut n, 5, 20 + 30 * 6);
    assert_eq!(run_lengths(&cast_sides(&cmds)), vec![30; 6]);
    for c in cmds.iter().filter(|c| c.phase == Phase::Explore) {
        assert!(c.velocity.x.abs() < 1e-6 && c.velocity.z.abs() < 1e-6);
        assert!((f64::from(c.velocity.y.abs()) - 0.5).abs() < 0.5 * LEN_TOL);
    }
}

#[test]
fn cast_vertical_pattern_climbs_two_legs_then_descends_two() {
    // Wind +x: crosswind is ±y, up is +z. Ratio 0.5: |vz| / |vy| = 0.5, |v| = speed.
    let mut cfg = base();
    cfg.vertical_ratio = 0.5;
    let mut n = nav(&cfg, DT, 7);
    let cmds = after_patch(&mut n, 5, 20 + 30 * 8);
    let explore: Vec<Vec3<f32>> = cmds
        .iter()
        .filter(|c| c.phase == Phase::Explore)
        .map(|c| c.velocity)
        .collect();
    let up: Vec<bool> = explore.iter().map(|v| v.z > 0.0).collect();
    assert_eq!(run_lengths(&up), vec![60, 60, 60, 60]);
    assert!(up[0], "the first cast's first two legs climb");
    for v in &explore {
        assert!((f64::from(v.z.abs() / v.y.abs()) - 0.5).abs() < ANGLE_TOL);
        assert!(v.x.abs() < 1e-6);
        assert!((norm(*v) - 0.5).abs() < 0.5 * LEN_TOL);
    }
    // The next cast begins downward (its vertical sense flips, as its side does).
    let next = after_patch(&mut n, 5, 20 + 30);
    let first = next.iter().find(|c| c.phase == Phase::Explore).unwrap();
    assert!(first.velocity.z < 0.0, "{:?}", first.velocity);
}

/// Casts cut short by the next whiff, as in an intermittent plume, do not carry the navigator
/// up or down: 200 cycles of a 5-tick whiff, 20 ticks of hold and 45 ticks of cast (the first
/// leg and half of the second) end within one leg's height of where they began. A cast that
/// always began upward would climb |vz| · 0.45 s ≈ 10 cm per cycle (|vz| = 0.5 · 0.5 / √1.25
/// m/s), 20 m in all.
#[test]
fn interrupted_casts_do_not_drift_vertically() {
    let mut cfg = base();
    cfg.vertical_ratio = 0.5;
    let mut n = nav(&cfg, DT, 7);
    let mut z = 0.0f64;
    for _ in 0..200 {
        for c in after_patch(&mut n, 5, 20 + 45) {
            z += f64::from(c.velocity.z) * f64::from(DT);
        }
    }
    // One leg climbs |vz| · 0.3 s with |vz| = 0.5 · 0.5 / √1.25.
    let leg_height = 0.5 * 0.5 / 1.25f64.sqrt() * 0.3;
    assert!(
        z.abs() <= leg_height,
        "net climb {z} m over 200 interrupted casts"
    );
}

#[test]
fn expanding_legs_grow_by_the_factor() {
    // 0.1 s = 10 ticks, growth 1.5, as MothPy's `cast_type 3` (the second leg repeats the
    // first): 10, 10, 15, 22.5, 33.75, 50.625 → rounded to nearest.
    let mut cfg = base();
    cfg.cast = CastMode::ExpandingZigzag {
        leg_time: 0.1,
        growth: 1.5,
    };
    let mut n = nav(&cfg, DT, 8);
    let cmds = after_patch(&mut n, 5, 20 + 10 + 10 + 15 + 23 + 34 + 51 + 1);
    let legs = run_lengths(&cast_sides(&cmds));
    assert_eq!(legs[..6], [10, 10, 15, 23, 34, 51]);
}

/// Benelli (crossing time + expanding zigzag) as in MothPy: a first leg of 1.5 × the patch,
/// then the 0.5 s base leg, then × 1.5 per leg. dt 0.01 s, a 20-tick patch: hold 20 ticks,
/// legs 30, 50, 75, 112.5 → 113.
#[test]
fn benelli_legs_follow_mothpy() {
    let mut n = nav(&NavigatorConfig::preset(Preset::Benelli), DT, 10);
    let cmds = after_patch(&mut n, 20, 20 + 30 + 50 + 75 + 113 + 1);
    assert!(cmds[..20].iter().all(|c| c.phase == Phase::Exploit));
    let legs = run_lengths(&cast_sides(&cmds));
    assert_eq!(legs[..4], [30, 50, 75, 113]);
}

#[test]
fn carde_sweeps_lengthen_every_nth_leg() {
    // 0.1 s legs = 10 ticks, every 3rd leg ×4 = 40 ticks.
    let mut cfg = base();
    cfg.cast = CastMode::CardeSweeps {
        leg_time: 0.1,
        every: 3,
        factor: 4.0,
    };
    let mut n = nav(&cfg, DT, 9);
    let cmds = after_patch(&mut n, 5, 20 + 2 * (10 + 10 + 40));
    assert_eq!(
        run_lengths(&cast_sides(&cmds)),
        vec![10, 10, 40, 10, 10, 40]
    );
}

#[test]
fn carde_presets_make_six_short_legs_then_one_long() {
    // dt 1/75 s: 0.2 s = 15 ticks; final sweeps ×3 = 45 ticks, large final sweeps ×6 = 90.
    for (preset, long) in [
        (Preset::CardeFinalSweeps, 45),
        (Preset::CardeLargeFinalSweeps, 90),
    ] {
        let mut cfg = NavigatorConfig::preset(preset);
        cfg.vertical_ratio = 0.0;
        let mut n = nav(&cfg, 1.0 / 75.0, 10);
        let cmds = after_patch(&mut n, 5, 8 + 2 * (6 * 15 + long));
        let mut want = vec![15; 6];
        want.push(long);
        want.extend_from_within(..);
        assert_eq!(run_lengths(&cast_sides(&cmds)), want, "{preset}");
    }
}

#[test]
fn crossing_time_scales_hold_and_first_leg_with_time_in_odor() {
    // Liberzon at dt 0.01 s: hold = 1 × patch, first leg = 1.5 × patch, then 0.5 s = 50 ticks.
    let cfg = NavigatorConfig {
        vertical_ratio: 0.0,
        ..NavigatorConfig::preset(Preset::Liberzon)
    };
    for (patch, first) in [(10usize, 15usize), (40, 60), (3, 5)] {
        let mut n = nav(&cfg, DT, 11);
        let cmds = after_patch(&mut n, patch, patch + first + 2 * 50);
        let exploit = cmds
            .iter()
            .take_while(|c| c.phase == Phase::Exploit)
            .count();
        assert_eq!(exploit, patch, "hold after a {patch}-tick patch");
        assert_eq!(
            run_lengths(&cast_sides(&cmds)),
            vec![first, 50, 50],
            "patch {patch}"
        );
    }
}

#[test]
fn crossing_time_uses_only_the_last_patch() {
    let cfg = NavigatorConfig::preset(Preset::Benelli);
    let mut n = nav(&cfg, DT, 12);
    after_patch(&mut n, 30, 10); // a long patch, left after 10 ticks (still holding)
    let cmds = after_patch(&mut n, 4, 10); // a short one: hold = 4 ticks
    let exploit = cmds
        .iter()
        .take_while(|c| c.phase == Phase::Exploit)
        .count();
    assert_eq!(exploit, 4);
}

#[test]
fn li_constant_surges_upwind_on_odor_and_at_beta_while_holding() {
    let mut cfg = base();
    cfg.surge = SurgeMode::LiConstant { beta: 1.0 };
    let mut n = nav(&cfg, DT, 13);
    let on = run(&mut n, 3, true, tunnel_wind());
    assert!(
        on.iter()
            .all(|c| angle(c.velocity, -tunnel_wind()) < ANGLE_TOL)
    );
    let off = run(&mut n, 20, false, tunnel_wind());
    assert!(off.iter().all(|c| c.phase == Phase::Exploit));
    assert!(
        off.iter()
            .all(|c| (angle(c.velocity, -tunnel_wind()) - 1.0).abs() < ANGLE_TOL)
    );
}

#[test]
fn li_progressive_widens_the_angle_with_time_since_detection() {
    // 10° below 0.05 s (5 ticks), 65° below 0.12 s (12 ticks), then 80°; hold 0.2 s.
    let mut cfg = base();
    cfg.surge = SurgeMode::LiProgressive {
        beta_early: 10f32.to_radians(),
        beta_mid: 65f32.to_radians(),
        beta_late: 80f32.to_radians(),
        t_early: 0.05,
        t_mid: 0.12,
    };
    let mut n = nav(&cfg, DT, 14);
    let on = run(&mut n, 1, true, tunnel_wind());
    let off = run(&mut n, 20, false, tunnel_wind());
    // Ticks since detection: 0 (odor), 1..=20.
    let mut want = vec![10.0f64; 5];
    want.extend([65.0; 7]);
    want.extend([80.0; 9]);
    let got: Vec<f64> = on
        .iter()
        .chain(&off)
        .map(|c| angle(c.velocity, -tunnel_wind()))
        .collect();
    assert_eq!(got.len(), want.len());
    for (tick, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g - w.to_radians()).abs() < ANGLE_TOL,
            "tick {tick}: {} deg",
            g.to_degrees()
        );
    }
}

#[test]
fn angled_surge_turns_to_the_side_the_cast_left_on() {
    let mut cfg = base();
    cfg.surge = SurgeMode::UpwindAngle { beta: 0.5 };
    let mut n = nav(&cfg, DT, 15);
    let first = run(&mut n, 1, true, tunnel_wind())[0].velocity.y.signum();
    let cast = after_patch(&mut n, 0, 25); // hold 20 ticks, then 5 ticks of the first leg
    let cast_side = cast[24].velocity.y.signum();
    assert_eq!(cast_side, -first, "a cast starts on the other side");
    let again = run(&mut n, 1, true, tunnel_wind())[0].velocity.y.signum();
    assert_eq!(again, cast_side);
}

#[test]
fn one_leg_and_hover_casts() {
    let mut cfg = base();
    cfg.cast = CastMode::Crosswind;
    let mut n = nav(&cfg, DT, 16);
    let sides = cast_sides(&after_patch(&mut n, 5, 520));
    assert_eq!(run_lengths(&sides), vec![500]);
    cfg.cast = CastMode::Hover;
    let mut n = nav(&cfg, DT, 16);
    let cmds = after_patch(&mut n, 5, 100);
    assert!(
        cmds[20..]
            .iter()
            .all(|c| c.phase == Phase::Explore && c.velocity == Vec3::ZERO)
    );
}

#[test]
fn bad_wind_keeps_the_last_good_direction() {
    let mut n = nav(&base(), DT, 17);
    // Before any good reading the wind is taken as +x, so upwind is −x.
    let c = n.step(Sense {
        odor: true,
        wind: Vec3::new(f32::NAN, 0.0, 0.0),
    });
    assert_eq!(c.velocity, Vec3::new(-0.5, 0.0, 0.0));
    n.step(Sense {
        odor: true,
        wind: Vec3::new(0.0, 0.25, 0.0),
    });
    for bad in [
        Vec3::ZERO,
        Vec3::new(f32::INFINITY, 1.0, 0.0),
        Vec3::new(0.0, 0.0, f32::NAN),
    ] {
        let c = n.step(Sense {
            odor: true,
            wind: bad,
        });
        assert_eq!(c.velocity, Vec3::new(0.0, -0.5, 0.0), "wind {bad:?}");
    }
}

#[test]
fn crosswind_wait_flies_perpendicular_to_the_wind() {
    let mut cfg = base();
    cfg.wait = WaitMode::Crosswind;
    let mut n = nav(&cfg, DT, 18);
    let wind = Vec3::new(0.2, 0.15, 0.0);
    for c in run(&mut n, 50, false, wind) {
        assert_eq!(c.phase, Phase::Wait);
        assert!(dot(c.velocity, wind).abs() < 1e-6 && c.velocity.z == 0.0);
        assert!((norm(c.velocity) - 0.5).abs() < 0.5 * LEN_TOL);
    }
}

#[test]
fn random_walk_turns_by_a_fixed_step_and_decorrelates_as_cos_delta_to_the_n() {
    // Each tick turns by ±δ with δ = σ√dt, so E[cos(θ_n − θ_0)] = cos(δ)^n exactly.
    let sigma = 0.8f32;
    let mut cfg = base();
    cfg.wait = WaitMode::RandomWalk {
        angular_diffusion: sigma,
    };
    let delta = sigma * DT.sqrt();
    let steps = 100;
    let walks = 2000;
    let mut sum = 0.0f64;
    for seed in 0..walks {
        let mut n = nav(&cfg, DT, seed);
        let cmds = run(&mut n, steps + 1, false, tunnel_wind());
        for pair in cmds.windows(2) {
            let turn = angle(pair[0].velocity, pair[1].velocity);
            assert!(
                (turn - f64::from(delta)).abs() < ANGLE_TOL,
                "turn {turn} vs {delta}"
            );
        }
        let last = cmds[steps].velocity;
        assert!((norm(last) - 0.5).abs() < 0.5 * LEN_TOL && last.z == 0.0);
        sum += dot(cmds[0].velocity, last) / 0.25;
    }
    // The first command already turned once, so n = steps turns separate cmds[0] and the last.
    let want = f64::from(delta).cos().powi(steps as i32);
    let got = sum / walks as f64;
    // Per-walk cos has a std below 0.5: the mean's std is below 0.012; allow 3.5 of them.
    assert!(
        (got - want).abs() < 0.04,
        "mean cos {got} vs cos(δ)^n {want}"
    );
}

#[test]
fn random_walk_heading_stays_unit_for_a_long_wait() {
    let mut cfg = base();
    cfg.wait = WaitMode::RandomWalk {
        angular_diffusion: 2.0,
    };
    let mut n = nav(&cfg, DT, 19);
    let cmds = run(&mut n, 200_000, false, tunnel_wind());
    assert!(
        cmds.iter()
            .all(|c| (norm(c.velocity) - 0.5).abs() < 0.5 * LEN_TOL)
    );
}

#[test]
fn same_seed_same_commands() {
    for preset in Preset::ALL {
        let cfg = NavigatorConfig::preset(preset);
        let pattern = |t: usize| (t / 37).is_multiple_of(3);
        let drive = |seed| {
            let mut n = nav(&cfg, 1.0 / 75.0, seed);
            (0..2000)
                .map(|t| {
                    n.step(Sense {
                        odor: pattern(t + 50),
                        wind: tunnel_wind(),
                    })
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(drive(7), drive(7), "{preset}");
    }
}

#[cfg(feature = "fixed")]
#[test]
fn fixed_point_keeps_the_last_direction_when_the_wind_saturates() {
    use mothnav_navigator::{Fix, Navigator, Scalar};
    use rand_core::SeedableRng;
    let fix =
        |x: f32, y: f32, z: f32| Vec3::new(Fix::from_f32(x), Fix::from_f32(y), Fix::from_f32(z));
    let rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(20);
    let mut n = Navigator::<Fix, _>::new(&base(), DT, rng).unwrap();
    n.step(Sense {
        odor: true,
        wind: fix(0.0, 0.25, 0.0),
    });
    // |w|² = 1.4e9 saturates Q16.16 (max 32768): the reading must be ignored, not followed.
    let c = n.step(Sense {
        odor: true,
        wind: fix(2e4, -3e4, 1e4),
    });
    let v = c.velocity.to_f32();
    assert!((v.x.abs() + (v.y + 0.5).abs() + v.z.abs()) < 1e-3, "{v:?}");
}
