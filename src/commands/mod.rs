//! One module per subcommand.

pub mod compete;
pub mod eer;
pub mod fit;
pub mod segment;
pub mod simulate;
pub mod study;

/// `mothnav defaults`.
pub fn defaults() -> anyhow::Result<()> {
    Ok(())
}
