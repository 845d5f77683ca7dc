//! What the navigator reads and writes each control tick.

use crate::{Phase, Vec3};

/// One tick of sensor input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sense<S> {
    /// The odor sensor, already thresholded: `true` = odor detected this tick.
    pub odor: bool,
    /// Locally sensed wind velocity, m/s (the direction the air moves). Zero or non-finite
    /// readings are tolerated: the navigator keeps the last good direction.
    pub wind: Vec3<S>,
}

/// One tick of output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<S> {
    /// Desired ground velocity, m/s; always finite, its norm at most the configured speed.
    pub velocity: Vec3<S>,
    /// The phase that produced this command.
    pub phase: Phase,
}
