//! Sweeps: many cells (scenario key values × conditions × strategies), each of many flights,
//! split into shards that any number of processes or machines fly, in any order.
//!
//! 1. [`spec`]: the sweep spec file, checked key by key against the scenario.
//! 2. [`plan`]: the cells and shards, written once to `DIR/plan.json`; every shard's random
//!    streams follow from the spec's seed, its cell and the flight's index, so a result depends
//!    only on the plan.
//! 3. [`shard`]: flying a shard and keeping its table atomically (`DIR/shards/K.parquet`, then
//!    the done marker `K.done`); done shards are skipped, killed ones flown again.
//! 4. [`merge`]: every shard's flights in one table, and a summary per cell.
//!
//! The flights table is [`table`]'s. Whatever the engine (one process, a Slurm job array, a Dask
//! cluster), the order or the thread count, the merged bytes are the same.

pub mod merge;
pub mod overrides;
pub mod plan;
pub mod shard;
pub mod spec;
pub mod table;

use plan::Plan;
use shard::{ShardState, state};
use std::path::Path;

/// `DIR/plan.json` exists already with another plan.
#[derive(Debug, thiserror::Error)]
pub enum WritePlanError {
    /// Another plan is in the directory.
    #[error(
        "{} already holds a different sweep plan; plan into a new directory (its shards belong \
         to that plan)",
        .0.display()
    )]
    Different(std::path::PathBuf),
    /// The files could not be written.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Writes `DIR/plan.json` and `DIR/spec.toml` (the spec as given) all at once. A directory that
/// already holds the same plan is left as it is (`Ok(false)`), one with another plan refused.
pub fn write_plan(dir: &Path, plan: &Plan, spec_text: &str) -> Result<bool, WritePlanError> {
    let json = plan.to_json();
    if let Ok(old) = std::fs::read_to_string(dir.join("plan.json")) {
        return if old == json {
            Ok(false)
        } else {
            Err(WritePlanError::Different(dir.to_path_buf()))
        };
    }
    let mut stage = crate::output::Staged::new(dir)?;
    stage.write_bytes("spec.toml", spec_text.as_bytes())?;
    stage.write_bytes("plan.json", json.as_bytes())?;
    stage.commit()?;
    std::fs::create_dir_all(shard::shards_dir(dir))?;
    Ok(true)
}

/// Where every shard of a sweep stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Status {
    /// Done shards.
    pub done: Vec<usize>,
    /// Shards not started.
    pub missing: Vec<usize>,
    /// Shards being flown by a process on this host.
    pub running: Vec<(usize, u32)>,
    /// Shards that stopped or failed, and why.
    pub failed: Vec<(usize, String)>,
    /// Flights in done shards.
    pub flights_done: usize,
    /// Flights in the plan.
    pub flights_total: usize,
}

/// The status of the sweep in `dir`.
pub fn status(dir: &Path, plan: &Plan) -> Status {
    let mut s = Status {
        done: Vec::new(),
        missing: Vec::new(),
        running: Vec::new(),
        failed: Vec::new(),
        flights_done: 0,
        flights_total: plan.total_flights(),
    };
    for shard in &plan.shards {
        match state(dir, shard.id) {
            ShardState::Done => {
                s.done.push(shard.id);
                s.flights_done += shard.len();
            }
            ShardState::Missing => s.missing.push(shard.id),
            ShardState::Running { pid } => s.running.push((shard.id, pid)),
            ShardState::Failed(why) => s.failed.push((shard.id, why)),
        }
    }
    s
}
