//! The navigator's sensor: Gaussian noise on the sensed wind and concentration, then a threshold.

use serde::{Deserialize, Serialize};

/// Sensor noise and threshold settings (owned by the flight helper; to be filled in).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {}
