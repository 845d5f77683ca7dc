//! One module per subcommand.

pub mod compete;
pub mod eer;
pub mod fit;
pub mod plume_stats;
pub mod segment;
pub mod simulate;
pub mod study;
pub mod sweep;

use mothnav_harness::error::ScenarioError;

/// The error with the library's key (e.g. `segment.max_segments`) replaced by its command-line
/// flag (`--max-segments`) where `flags` pairs them; other keys (a scenario file's) stay.
pub fn flag_error(e: ScenarioError, flags: &[(&str, &str)]) -> ScenarioError {
    e.rename_key(flag_of(flags))
}

/// The flag that `flags` pairs with a key, for [`ScenarioError::rename_key`].
pub fn flag_of<'a>(flags: &'a [(&str, &str)]) -> impl Fn(&str) -> Option<String> + 'a {
    |key| {
        flags
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, flag)| flag.to_string())
    }
}

/// `mothnav defaults`: the default scenario as TOML, a starting point for `--config` files.
pub fn defaults() -> anyhow::Result<()> {
    print!(
        "{}",
        mothnav_harness::scenario::Scenario::default().to_toml_string()
    );
    Ok(())
}
