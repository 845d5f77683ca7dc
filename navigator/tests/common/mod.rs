//! Helpers shared by the navigator's integration tests.
// Each test crate uses a subset of these helpers.
#![allow(dead_code)]

use mothnav_navigator::{Command, Navigator, NavigatorConfig, Sense, Vec3};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The navigator type every test drives.
pub type Nav = Navigator<f32, Xoshiro256PlusPlus>;

/// Builds a navigator that must be valid.
pub fn nav(config: &NavigatorConfig, dt: f32, seed: u64) -> Nav {
    match Navigator::new(config, dt, Xoshiro256PlusPlus::seed_from_u64(seed)) {
        Ok(n) => n,
        Err(e) => panic!("test config rejected: {e}"),
    }
}

/// The tunnel's mean wind: 0.25 m/s along +x.
pub fn tunnel_wind() -> Vec3<f32> {
    Vec3::new(0.25, 0.0, 0.0)
}

/// Steps `n` times with the given odor and wind, returning the commands.
pub fn run(nav: &mut Nav, n: usize, odor: bool, wind: Vec3<f32>) -> Vec<Command<f32>> {
    (0..n).map(|_| nav.step(Sense { odor, wind })).collect()
}

/// Lengths of the runs of equal values in `xs`.
pub fn run_lengths<T: PartialEq>(xs: &[T]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    let mut prev: Option<&T> = None;
    for x in xs {
        match (prev, out.last_mut()) {
            (Some(p), Some(n)) if p == x => *n += 1,
            _ => out.push(1),
        }
        prev = Some(x);
    }
    out
}

/// Tolerance on the length of a normalised command, relative: f32 rounding with `libm`; with
/// `micromath` alone, one Newton step after its few-percent `sqrt` leaves up to about 5e-3.
pub const LEN_TOL: f64 = if cfg!(feature = "libm") { 1e-5 } else { 1e-2 };

/// Tolerance on directions, rad (`micromath`'s `sqrt`, `sin` and `cos` are approximate).
pub const ANGLE_TOL: f64 = if cfg!(feature = "libm") { 1e-3 } else { 2e-2 };

/// Dot product in f64 (independent of the crate's arithmetic).
pub fn dot(a: Vec3<f32>, b: Vec3<f32>) -> f64 {
    f64::from(a.x) * f64::from(b.x)
        + f64::from(a.y) * f64::from(b.y)
        + f64::from(a.z) * f64::from(b.z)
}

/// Euclidean norm in f64 (independent of the crate's `sqrt` backend).
pub fn norm(v: Vec3<f32>) -> f64 {
    dot(v, v).sqrt()
}

/// Angle between two vectors, rad, in f64.
pub fn angle(a: Vec3<f32>, b: Vec3<f32>) -> f64 {
    (dot(a, b) / (norm(a) * norm(b))).clamp(-1.0, 1.0).acos()
}
