//! Desktop validation harness for the mothnav navigator.
//!
//! The 3D plume and wind tunnel, flights, exploration/exploitation segmentation, fitting of
//! simulated to measured flights, statistics and figures. Everything is in SI units in the
//! source-centred frame: the source at the origin, mean wind along +x, y crosswind, z up.

pub mod condition;
pub mod output;
pub mod rng;
pub mod tracks;
pub mod flight;
pub mod sensor;
pub mod runner;
pub mod compete;
pub mod segment;
pub mod fit;
pub mod stats;
pub mod eer;
pub mod plume;
pub mod puffs;
pub mod scenario;
pub mod wake;
pub mod wind;
pub mod figures;
pub mod report;
pub mod study;
