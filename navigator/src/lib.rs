//! A memoryless, binary-sensor, moth-inspired olfactory navigator for microcontrollers.
//!
//! `no_std`, no allocation, no panics. One [`Navigator::step`] per control tick: plain data in
//! ([`Sense`]), plain data out ([`Command`]), time passed in as ticks of a fixed `dt` chosen and
//! validated once at construction.
#![no_std]
#![forbid(unsafe_code)]

pub mod scalar;
pub mod vec3;

pub use scalar::Scalar;
pub use vec3::Vec3;
