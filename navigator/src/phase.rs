//! The three behavioural phases a navigator can be in.

/// Which behaviour produced a [`Command`](crate::Command).
///
/// `Wait` until the first detection, `Exploit` (surge) while odor is detected and for the hold
/// time after the last detection, `Explore` (cast) until the next detection. A navigator never
/// returns to `Wait` once it has detected odor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// No odor detected yet.
    Wait,
    /// Surging (odor now or within the hold time).
    Exploit,
    /// Casting to reacquire the plume.
    Explore,
}

impl Phase {
    /// Lower-case name as written in CSV output: `"wait"`, `"exploit"` or `"explore"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Wait => "wait",
            Phase::Exploit => "exploit",
            Phase::Explore => "explore",
        }
    }
}
