//! Every random stream of a run, derived from one seed.
//!
//! A stream is named by a domain (what it is for) and an index (which flight, run or individual),
//! so results do not depend on how work is spread over threads. The generator is
//! `Xoshiro256PlusPlus`, whose output is fixed by its specification (unlike `StdRng`).

use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator used throughout the harness.
pub type Rng = Xoshiro256PlusPlus;

/// What a random stream is used for; keeps streams of different purposes independent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Domain {
    /// Wind meander field and its boundary noise.
    Wind = 1,
    /// Puff release and dispersion.
    Puffs = 2,
    /// Sensor noise of one navigator.
    Sensor = 3,
    /// A navigator's own random choices.
    Navigator = 4,
    /// The genetic algorithm of the segmenter.
    Genetic = 5,
    /// Fitting and resampling.
    Fit = 6,
    /// Cross-validation folds and other statistics.
    Stats = 7,
    /// A flight's take-off point inside the release cage.
    Release = 8,
    /// The seed of one cell of a sweep, from the sweep's seed and the cell's settings.
    Sweep = 9,
}

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit key of stream (`seed`, `domain`, `index`).
pub fn stream_key(seed: u64, domain: Domain, index: u64) -> u64 {
    mix(mix(mix(seed) ^ domain as u64) ^ index)
}

/// A generator for stream (`seed`, `domain`, `index`); the same triple always gives the same
/// numbers, on any machine and for any thread count.
pub fn stream(seed: u64, domain: Domain, index: u64) -> Rng {
    Rng::seed_from_u64(stream_key(seed, domain, index))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::RngCore;

    #[test]
    fn splitmix_matches_reference_values() {
        // Reference: the first outputs of SplitMix64 seeded with 0 (Vigna's splitmix64.c):
        // state += golden; mix(state). mix(0) here is that first output.
        assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(mix(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn streams_differ_by_domain_and_index_and_repeat_by_triple() {
        let a = stream(7, Domain::Wind, 0).next_u64();
        assert_eq!(a, stream(7, Domain::Wind, 0).next_u64());
        assert_ne!(a, stream(7, Domain::Puffs, 0).next_u64());
        assert_ne!(a, stream(7, Domain::Wind, 1).next_u64());
        assert_ne!(a, stream(8, Domain::Wind, 0).next_u64());
    }
}
