//! The `mothnav` command line: parses arguments, loads configuration, calls the harness and
//! writes files. All the work lives in `mothnav-harness`.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod commands;

/// Moth-inspired olfactory navigation: simulate, segment, fit and study.
#[derive(Debug, Parser)]
#[command(name = "mothnav", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the default scenario as TOML.
    Defaults,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Defaults => commands::defaults(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
