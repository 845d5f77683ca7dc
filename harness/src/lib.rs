//! Desktop validation harness for the mothnav navigator.
//!
//! The 3D plume and wind tunnel, flights, exploration/exploitation segmentation, fitting of
//! simulated to measured flights, statistics and figures. Everything is in SI units in the
//! source-centred frame: the source at the origin, mean wind along +x, y crosswind, z up.

pub mod compete;
pub mod condition;
pub mod eer;
pub mod figures;
pub mod fit;
pub mod flight;
pub mod output;
pub mod plume;
pub mod puffs;
pub mod report;
pub mod rng;
pub mod runner;
pub mod scenario;
pub mod segment;
pub mod sensor;
pub mod stats;
pub mod study;
pub mod tracks;
pub mod wake;
pub mod wind;
