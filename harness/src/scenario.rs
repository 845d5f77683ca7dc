//! The whole configuration of one simulated wind-tunnel experiment.
//!
//! Every default of DESIGN §3 lives here and in the sub-configurations' `Default`s: the 3 m × 1 m ×
//! 1 m working section with the source at the origin 0.2 m from the upstream end, 0.25 m/s mean
//! wind along +x, 75 Hz tracking, and the 0.05 m cylinder 0.2 m upstream of the source. A scenario
//! is read from TOML (unknown keys refused), and validated on load: a value out of range is an
//! error naming the key, the value and the allowed range, and a setting that would make the
//! explicit wind scheme unstable is refused with the limit it breaks.

use crate::flight::FlightConfig;
use crate::puffs::PuffConfig;
use crate::sensor::SensorConfig;
use crate::wake::WakeConfig;
use crate::wind::WindConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One simulated experiment: time step, tunnel, flow, odour source, sensor and flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Simulation and tracking time step, s (the paper tracks at 75 Hz).
    pub dt: f64,
    /// The wind tunnel's working section.
    pub tunnel: TunnelConfig,
    /// Mean wind and its large-scale meander.
    pub wind: WindConfig,
    /// The cylinder wake of the disturbed condition.
    pub wake: WakeConfig,
    /// The odour source and its puffs.
    pub puffs: PuffConfig,
    /// The navigator's sensor.
    pub sensor: SensorConfig,
    /// The flight: release point, limits, strategy.
    pub flight: FlightConfig,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            dt: 1.0 / 75.0,
            tunnel: TunnelConfig::default(),
            wind: WindConfig::default(),
            wake: WakeConfig::default(),
            puffs: PuffConfig::default(),
            sensor: SensorConfig::default(),
            flight: FlightConfig::default(),
        }
    }
}

impl Scenario {
    /// Parses a scenario from TOML text and validates it; `origin` (a file name) labels errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| {
            let (line, column) = e
                .span()
                .map(|span| line_column(text, span.start))
                .unwrap_or((0, 0));
            ScenarioError::Parse {
                origin: origin.to_string(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        scenario.validate().map_err(|e| ScenarioError::InFile {
            origin: origin.to_string(),
            error: Box::new(e),
        })?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The scenario as TOML; [`Scenario::from_toml_str`] reads it back to an equal scenario.
    pub fn to_toml_string(&self) -> String {
        // Every field is a plain number, bool, string or table: serialisation cannot fail.
        toml::to_string(self).unwrap_or_else(|e| format!("# cannot serialise scenario: {e}\n"))
    }

    /// Checks every value against its allowed range and the wind scheme's stability limits.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_range("dt", self.dt, 1e-4, 0.1, "s")?;
        self.tunnel.validate()?;
        self.wind.validate(self.dt, &self.tunnel)?;
        self.wake.validate(&self.tunnel)?;
        self.puffs.validate()?;
        self.sensor.validate()?;
        self.flight.validate(self.dt, &self.tunnel)?;
        Ok(())
    }
}

/// The wind tunnel's working section, an axis-aligned box in the source-centred frame, m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TunnelConfig {
    /// Upstream end, m.
    pub x_min: f64,
    /// Downstream end, m.
    pub x_max: f64,
    /// Crosswind wall (right), m.
    pub y_min: f64,
    /// Crosswind wall (left), m.
    pub y_max: f64,
    /// Floor, m.
    pub z_min: f64,
    /// Ceiling, m.
    pub z_max: f64,
}

impl Default for TunnelConfig {
    fn default() -> Self {
        Self {
            x_min: -0.2,
            x_max: 2.8,
            y_min: -0.5,
            y_max: 0.5,
            z_min: -0.5,
            z_max: 0.5,
        }
    }
}

impl TunnelConfig {
    /// Lower corner `[x_min, y_min, z_min]`, m.
    pub fn min(&self) -> [f64; 3] {
        [self.x_min, self.y_min, self.z_min]
    }

    /// Upper corner `[x_max, y_max, z_max]`, m.
    pub fn max(&self) -> [f64; 3] {
        [self.x_max, self.y_max, self.z_max]
    }

    /// Whether `p` lies inside the working section (boundary included).
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (self.x_min..=self.x_max).contains(&p[0])
            && (self.y_min..=self.y_max).contains(&p[1])
            && (self.z_min..=self.z_max).contains(&p[2])
    }

    /// Each wall within ±100 m, each minimum below its maximum, and the source (the origin)
    /// strictly inside.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let axes = [
            ("x", self.x_min, self.x_max),
            ("y", self.y_min, self.y_max),
            ("z", self.z_min, self.z_max),
        ];
        for (axis, lo, hi) in axes {
            check_range(&format!("tunnel.{axis}_min"), lo, -100.0, 0.0, "m")?;
            check_range(&format!("tunnel.{axis}_max"), hi, 0.0, 100.0, "m")?;
            if lo >= 0.0 || hi <= 0.0 {
                return Err(ScenarioError::Invalid {
                    key: format!("tunnel.{axis}_min"),
                    message: format!(
                        "the source (origin) must lie strictly inside the tunnel, but \
                         {axis} spans [{lo}, {hi}] m"
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Why a scenario was refused.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax error, wrong type or unknown key, with its position (1-based line and column).
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file (or other origin) of the text.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{key} = {value} {unit} is out of range: allowed {lo} ..= {hi} {unit}")]
    OutOfRange {
        /// The key, e.g. `wind.speed`.
        key: String,
        /// The value given.
        value: f64,
        /// Smallest allowed value.
        lo: f64,
        /// Largest allowed value.
        hi: f64,
        /// Unit of the value.
        unit: String,
    },
    /// A value that breaks a rule other than a simple range.
    #[error("{key}: {message}")]
    Invalid {
        /// The key at fault.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A setting that would make the explicit wind scheme unstable or oscillatory.
    #[error(
        "{key}: the explicit wind scheme would be unstable: {limit} = {value:.4} exceeds its \
         limit {max} ({hint})"
    )]
    Unstable {
        /// The key whose value is the most direct cause.
        key: String,
        /// The broken limit, e.g. "cell Péclet number U·dx/K along x".
        limit: String,
        /// Its value for this setting.
        value: f64,
        /// The largest stable value.
        max: f64,
        /// How to fix it.
        hint: String,
    },
    /// A validation error in a scenario read from a file.
    #[error("{origin}: {error}")]
    InFile {
        /// The file.
        origin: String,
        /// What is wrong.
        error: Box<ScenarioError>,
    },
}

/// Refuses `value` unless it is finite and within `lo ..= hi` (in `unit`); `key` names it in
/// the error, e.g. `"wind.speed"`.
pub fn check_range(
    key: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), ScenarioError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ScenarioError::OutOfRange {
            key: key.to_string(),
            value,
            lo,
            hi,
            unit: unit.to_string(),
        })
    }
}

/// 1-based line and column (in characters) of byte offset `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_wind_tunnel_of_design_section_3_and_valid() {
        let s = Scenario::default();
        s.validate().unwrap();
        assert_eq!(s.dt, 1.0 / 75.0);
        assert_eq!(
            (
                s.tunnel.x_max - s.tunnel.x_min,
                s.tunnel.y_max - s.tunnel.y_min
            ),
            (3.0, 1.0)
        );
        assert_eq!(s.tunnel.z_max - s.tunnel.z_min, 1.0);
        assert_eq!(
            (s.wind.speed, s.wake.x, s.wake.diameter),
            (0.25, -0.2, 0.05)
        );
    }

    #[test]
    fn toml_round_trips_defaults_and_changed_values() {
        let mut s = Scenario::default();
        assert_eq!(
            Scenario::from_toml_str(&s.to_toml_string(), "a.toml").unwrap(),
            s
        );
        s.dt = 0.01;
        s.wind.turbulence_intensity = 0.071;
        s.wind.grid = [16, 6, 7];
        s.wake.strouhal = 0.21;
        s.puffs.pulse_frequency = 2.5;
        s.puffs.max_puffs = 1234;
        let back = Scenario::from_toml_str(&s.to_toml_string(), "b.toml").unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn a_partial_file_keeps_the_other_defaults() {
        let s = Scenario::from_toml_str("[wind]\nspeed = 0.3\n", "p.toml").unwrap();
        assert_eq!(s.wind.speed, 0.3);
        assert_eq!(s.wind.grid, WindConfig::default().grid);
        assert_eq!(s.tunnel, TunnelConfig::default());
    }

    #[test]
    fn an_unknown_key_is_refused_with_file_line_and_column() {
        let text = "dt = 0.01\n[wind]\nspeed = 0.3\n  speeed = 1\n";
        let e = Scenario::from_toml_str(text, "my.toml").unwrap_err();
        match &e {
            ScenarioError::Parse {
                origin,
                line,
                column,
                message,
            } => {
                assert_eq!((origin.as_str(), *line, *column), ("my.toml", 4, 3));
                assert!(message.contains("speeed"), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
        assert!(e.to_string().starts_with("my.toml:4:3:"), "{e}");
    }

    #[test]
    fn a_syntax_error_or_wrong_type_names_its_line() {
        let e = Scenario::from_toml_str("[wind]\nspeed = \"fast\"\n", "t.toml").unwrap_err();
        assert!(matches!(e, ScenarioError::Parse { line: 2, .. }), "{e:?}");
        let e = Scenario::from_toml_str("dt = 0.01\n[puffs\n", "t.toml").unwrap_err();
        assert!(matches!(e, ScenarioError::Parse { line: 2, .. }), "{e:?}");
    }

    #[test]
    fn an_out_of_range_value_names_key_value_and_range() {
        let e = Scenario::from_toml_str("[wind]\nspeed = -1.5\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("r.toml") && e.contains("wind.speed = -1.5"),
            "{e}"
        );
        assert!(e.contains("0.01 ..= 5"), "{e}");
        let e = Scenario::from_toml_str("[puffs]\npulse_duty = 0\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("puffs.pulse_duty"), "{e}");
        let e = Scenario::from_toml_str("[tunnel]\nx_min = 0.5\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("tunnel.x_min"), "{e}");
        let e = Scenario::from_toml_str("dt = nan\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dt = NaN"), "{e}");
    }

    #[test]
    fn an_unstable_wind_scheme_is_refused_naming_the_limit() {
        // Cell Péclet: |u|·dx/K = (0.25 + 3·0.025)·0.25/0.01 ≈ 8.1 > 2.
        let e = Scenario::from_toml_str("[wind]\ndiffusivity = 0.01\n", "u.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("wind.diffusivity") && e.contains("Péclet"),
            "{e}"
        );
        // Diffusion number: K·dt·Σ1/h² = 1·(1/75)·(3·16) = 0.64 > 0.5.
        let e = Scenario::from_toml_str("[wind]\ndiffusivity = 1.0\n", "u.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("wind.diffusivity") && e.contains("diffusion number"),
            "{e}"
        );
        // Just below the limit is accepted: 0.78·(1/75)·48 = 0.499.
        Scenario::from_toml_str("[wind]\ndiffusivity = 0.78\n", "u.toml").unwrap();
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\ncé d", 7), (2, 4));
        assert_eq!(line_column("x", 0), (1, 1));
    }
}
