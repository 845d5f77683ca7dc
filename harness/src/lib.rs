//! Desktop validation harness for the mothnav navigator.
//!
//! The 3D plume and wind tunnel, flights, exploration/exploitation segmentation, fitting of
//! simulated to measured flights, statistics and figures. Everything is in SI units in the
//! source-centred frame: the source at the origin, mean wind along +x, y crosswind, z up.

pub mod condition;
pub mod output;
pub mod rng;
pub mod flight;
pub mod sensor;
