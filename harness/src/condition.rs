//! The two flow conditions of the wind-tunnel experiment.

use crate::table::{Column, Kind, Values};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Undisturbed flow, or flow disturbed by a vertical cylinder upstream of the source.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Condition {
    /// Mesh-screened, relatively steady flow.
    Undisturbed,
    /// A cylinder wake (von Kármán street) upstream of the source.
    Disturbed,
}

impl Condition {
    /// Both conditions, undisturbed first.
    pub const ALL: [Condition; 2] = [Condition::Undisturbed, Condition::Disturbed];

    /// The lowercase name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Condition::Undisturbed => "undisturbed",
            Condition::Disturbed => "disturbed",
        }
    }
}

/// The names of the conditions in files, in code order.
pub const CONDITION_NAMES: &[&str] = &["undisturbed", "disturbed"];

/// The `condition` column, as every table that has one declares it ([`condition_values`]).
pub const CONDITION_COLUMN: Column = Column {
    name: "condition",
    kind: Kind::Category,
    unit: "",
    doc: "flow condition: undisturbed or disturbed",
};

/// Conditions as a category column of a table ([`CONDITION_NAMES`]).
pub fn condition_values(conditions: impl Iterator<Item = Condition>) -> Values {
    Values::Category {
        codes: conditions
            .map(|c| u8::from(c == Condition::Disturbed))
            .collect(),
        levels: CONDITION_NAMES,
    }
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Condition {
    type Err = crate::error::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "undisturbed" => Ok(Condition::Undisturbed),
            "disturbed" => Ok(Condition::Disturbed),
            other => Err(crate::error::UnknownName {
                what: "condition",
                value: other.to_string(),
                expected: "`undisturbed` or `disturbed`",
            }),
        }
    }
}
