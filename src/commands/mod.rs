//! One module per subcommand.

/// `mothnav defaults`.
pub fn defaults() -> anyhow::Result<()> {
    Ok(())
}
