//! One flight: a navigator, its bounded-acceleration body, its sensor and the plume.

use serde::{Deserialize, Serialize};

/// Flight settings: release point, capture radius, time limit, strategy (to be filled in).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightConfig {}
