//! Merging a sweep's shards: the flights table of every shard, in shard order, and one summary
//! row per cell.
//!
//! Per cell: flights flown, the share that reached the source with its 95 % Wilson score
//! interval (in %), and the medians of the flight duration and of MothPy's relative time T/τ over
//! the flights that reached the source (empty when none did). Shards are read in plan order and
//! cells summed in that order, so the merge depends only on the shards' bytes.

use super::plan::{KeyType, Plan, strategy_name};
use super::shard::{ShardState, shard_table, state};
use super::table::{FlightColumns, read_parquet, schema};
use crate::condition::Condition;
use crate::stats::median;
use crate::stats::wilson::SuccessPct;
use crate::table::parquet_file::Writer;
use arrow_array::Array;
use std::io::{self, Write};
use std::path::Path;

/// One cell of a merged sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct CellSummary {
    /// The cell's value of each swept key, as printed in `cells.csv`.
    pub values: Vec<String>,
    /// Flow condition.
    pub condition: Condition,
    /// Strategy name.
    pub strategy: String,
    /// Flights flown.
    pub flights: usize,
    /// Flights that reached the source.
    pub successes: usize,
    /// `100 · successes / flights`.
    pub success_pct: f64,
    /// Lower end of the 95 % Wilson interval, %.
    pub ci_low: f64,
    /// Upper end of the 95 % Wilson interval, %.
    pub ci_high: f64,
    /// Median duration of the flights that reached the source, s.
    pub duration_median_s: Option<f64>,
    /// Median T/τ of the flights that reached the source.
    pub relative_time_median: Option<f64>,
}

/// A merged sweep.
#[derive(Clone, Debug)]
pub struct Merged {
    /// `flights.parquet`: every shard's rows in shard order.
    pub flights_parquet: Vec<u8>,
    /// One summary per cell, in plan order.
    pub cells: Vec<CellSummary>,
}

/// Why a merge was refused.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// Some shards are not done.
    #[error("{} of {total} shards are not done: {}", shards.len(), describe(shards))]
    NotDone {
        /// The shards that are not done, with their state.
        shards: Vec<(usize, ShardState)>,
        /// Shards in the plan.
        total: usize,
    },
    /// A shard table could not be read.
    #[error("{0}")]
    Io(#[from] io::Error),
}

fn describe(shards: &[(usize, ShardState)]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let list = |ids: Vec<usize>| compress_ranges(&ids);
    let missing: Vec<usize> = shards
        .iter()
        .filter(|(_, s)| *s == ShardState::Missing)
        .map(|(id, _)| *id)
        .collect();
    if !missing.is_empty() {
        parts.push(format!("missing {}", list(missing)));
    }
    for (id, s) in shards {
        match s {
            ShardState::Running { pid } => parts.push(format!("{id} running (process {pid})")),
            ShardState::Failed(why) => parts.push(format!("{id} failed: {why}")),
            _ => {}
        }
    }
    parts.join("; ")
}

/// `0-3,7,9-10` for `[0, 1, 2, 3, 7, 9, 10]` (sorted ids).
pub fn compress_ranges(ids: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        out.push(if j == i {
            ids[i].to_string()
        } else {
            format!("{}-{}", ids[i], ids[j])
        });
        i = j + 1;
    }
    out.join(",")
}

/// Merges the shards of `plan` in sweep directory `dir`; refuses, naming them, unless every
/// shard is done.
pub fn merge(dir: &Path, plan: &Plan) -> Result<Merged, MergeError> {
    let not_done: Vec<(usize, ShardState)> = plan
        .shards
        .iter()
        .map(|s| (s.id, state(dir, s.id)))
        .filter(|(_, st)| *st != ShardState::Done)
        .collect();
    if !not_done.is_empty() {
        return Err(MergeError::NotDone {
            shards: not_done,
            total: plan.shards.len(),
        });
    }
    let schema = schema(&plan.keys);
    let mut flights_parquet = Vec::new();
    let mut writer = Writer::new(&mut flights_parquet, schema.clone())?;
    // Per cell: successes, durations and T/τ of the flights that reached the source, flights.
    let mut acc: Vec<(usize, Vec<f64>, Vec<f64>)> = vec![(0, Vec::new(), Vec::new()); plan.cells];
    for shard in &plan.shards {
        for batch in read_parquet(&shard_table(dir, shard.id), &schema)? {
            let cols = FlightColumns::of(&batch)?;
            for row in 0..batch.num_rows() {
                let cell = usize::try_from(cols.cell.value(row))
                    .ok()
                    .filter(|&c| c < plan.cells)
                    .ok_or_else(|| io::Error::other(format!("shard {}: bad cell", shard.id)))?;
                acc[cell].0 += 1;
                if cols.outcome.value(row) == "source" {
                    acc[cell].1.push(cols.duration_s.value(row));
                    if cols.relative_time.is_valid(row) {
                        acc[cell].2.push(cols.relative_time.value(row));
                    }
                }
            }
            writer.write(&batch)?;
        }
    }
    writer.finish()?;
    let mut cells = Vec::with_capacity(plan.cells);
    for (cell, (flights, mut durations, mut times)) in acc.into_iter().enumerate() {
        // Every cell has shards in a built plan.
        let Some(shard) = plan.shards.iter().find(|s| s.cell == cell) else {
            continue;
        };
        let successes = durations.len();
        let rate = SuccessPct::of(successes, flights);
        cells.push(CellSummary {
            values: plan
                .keys
                .iter()
                .zip(&shard.overrides)
                .map(|(k, o)| match (k.kind, &o.value) {
                    (KeyType::String, toml::Value::String(s)) => s.clone(),
                    (KeyType::Float, v) => v.as_float().map_or(v.to_string(), |x| x.to_string()),
                    (_, v) => v.to_string(),
                })
                .collect(),
            condition: shard.condition,
            strategy: strategy_name(shard.strategy),
            flights,
            successes,
            success_pct: rate.pct,
            ci_low: rate.ci_low,
            ci_high: rate.ci_high,
            duration_median_s: median(&mut durations),
            relative_time_median: median(&mut times),
        });
    }
    Ok(Merged {
        flights_parquet,
        cells,
    })
}

/// Writes `cells.csv`: one column per swept key, then `condition,strategy,flights,success_pct,
/// ci_low,ci_high,duration_median_s,relative_time_median` (medians empty when undefined).
pub fn write_cells_csv(w: &mut dyn Write, plan: &Plan, cells: &[CellSummary]) -> io::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    let header = plan.keys.iter().map(|k| k.name.as_str()).chain([
        "condition",
        "strategy",
        "flights",
        "success_pct",
        "ci_low",
        "ci_high",
        "duration_median_s",
        "relative_time_median",
    ]);
    csv.write_record(header)?;
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:.4}"));
    for c in cells {
        let mut row = c.values.clone();
        row.extend([
            c.condition.to_string(),
            c.strategy.clone(),
            c.flights.to_string(),
            format!("{:.2}", c.success_pct),
            format!("{:.2}", c.ci_low),
            format!("{:.2}", c.ci_high),
            opt(c.duration_median_s),
            opt(c.relative_time_median),
        ]);
        csv.write_record(&row)?;
    }
    csv.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_compressed() {
        assert_eq!(compress_ranges(&[0, 1, 2, 3, 7, 9, 10]), "0-3,7,9-10");
        assert_eq!(compress_ranges(&[4]), "4");
        assert_eq!(compress_ranges(&[]), "");
    }
}
