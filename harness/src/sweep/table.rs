//! The sweep's flights table: one row per flight, the cell's settings as columns, in Parquet.
//!
//! Columns: one per swept key (named as the key, typed as [`KeyType`] says), `condition`,
//! `strategy`, `cell` (the cell's index in the plan), `flight` (the flight's index within its
//! cell), `outcome` (`source`, `left` or `timeout`), `duration_s`, `path_length_m` and
//! `relative_time` (MothPy's T/τ; null unless the source was reached). Shards and the merge
//! write it with the table layer's [`Writer`](crate::table::parquet_file::Writer), whose
//! settings are fixed, so the same rows give the same bytes on every machine.

use super::plan::{Key, KeyType, Plan, Shard, strategy_name};
use crate::flight::FlightRecord;
use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int64Type};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::io;
use std::path::Path;
use std::sync::Arc;

/// The columns after the swept keys.
pub const FLIGHT_COLUMNS: [&str; 8] = [
    "condition",
    "strategy",
    "cell",
    "flight",
    "outcome",
    "duration_s",
    "path_length_m",
    "relative_time",
];

/// The Arrow schema of a plan's flights table.
pub fn schema(keys: &[Key]) -> SchemaRef {
    let mut fields: Vec<Field> = keys
        .iter()
        .map(|k| {
            let data_type = match k.kind {
                KeyType::Float => DataType::Float64,
                KeyType::Int => DataType::Int64,
                KeyType::Bool => DataType::Boolean,
                KeyType::String | KeyType::Text => DataType::Utf8,
            };
            Field::new(&k.name, data_type, false)
        })
        .collect();
    fields.extend([
        Field::new("condition", DataType::Utf8, false),
        Field::new("strategy", DataType::Utf8, false),
        Field::new("cell", DataType::Int64, false),
        Field::new("flight", DataType::Int64, false),
        Field::new("outcome", DataType::Utf8, false),
        Field::new("duration_s", DataType::Float64, false),
        Field::new("path_length_m", DataType::Float64, false),
        Field::new("relative_time", DataType::Float64, true),
    ]);
    Arc::new(Schema::new(fields))
}

/// The rows of `records`, the flights of `shard`, as one batch.
pub fn shard_batch(
    plan: &Plan,
    shard: &Shard,
    records: &[FlightRecord],
) -> io::Result<RecordBatch> {
    let n = records.len();
    let mut columns: Vec<ArrayRef> = Vec::with_capacity(plan.keys.len() + FLIGHT_COLUMNS.len());
    for (key, o) in plan.keys.iter().zip(&shard.overrides) {
        let v = &o.value;
        let bad = || {
            io::Error::other(format!(
                "`{}` = {v} is not a {:?} value",
                key.name, key.kind
            ))
        };
        columns.push(match key.kind {
            KeyType::Float => {
                let x = v
                    .as_float()
                    .or(v.as_integer().map(|i| i as f64))
                    .ok_or_else(bad)?;
                Arc::new(Float64Array::from(vec![x; n]))
            }
            KeyType::Int => Arc::new(Int64Array::from(vec![v.as_integer().ok_or_else(bad)?; n])),
            KeyType::Bool => Arc::new(BooleanArray::from(vec![v.as_bool().ok_or_else(bad)?; n])),
            KeyType::String => Arc::new(StringArray::from(vec![v.as_str().ok_or_else(bad)?; n])),
            KeyType::Text => Arc::new(StringArray::from(vec![v.to_string(); n])),
        });
    }
    let strategy = strategy_name(shard.strategy);
    columns.push(Arc::new(StringArray::from(vec![
        shard.condition.as_str();
        n
    ])));
    columns.push(Arc::new(StringArray::from(vec![strategy.as_str(); n])));
    columns.push(Arc::new(Int64Array::from(vec![shard.cell as i64; n])));
    columns.push(Arc::new(Int64Array::from_iter_values(
        records.iter().map(|r| r.index as i64),
    )));
    columns.push(Arc::new(StringArray::from_iter_values(
        records.iter().map(|r| r.outcome.as_str()),
    )));
    columns.push(Arc::new(Float64Array::from_iter_values(
        records.iter().map(|r| r.duration_s),
    )));
    columns.push(Arc::new(Float64Array::from_iter_values(
        records.iter().map(|r| r.path_length_m),
    )));
    columns.push(Arc::new(Float64Array::from_iter(
        records.iter().map(|r| r.relative_time),
    )));
    RecordBatch::try_new(schema(&plan.keys), columns).map_err(io::Error::other)
}

/// Reads every batch of Parquet file `path`, which must have `schema`'s columns.
pub fn read_parquet(path: &Path, schema: &SchemaRef) -> io::Result<Vec<RecordBatch>> {
    let context = |e: &dyn std::fmt::Display| {
        io::Error::other(format!("{}: not a sweep shard table: {e}", path.display()))
    };
    let file = std::fs::File::open(path)
        .map_err(|e| io::Error::new(e.kind(), format!("cannot open {}: {e}", path.display())))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.build())
        .map_err(|e| context(&e))?;
    let mut batches = Vec::new();
    for batch in reader {
        let batch = batch.map_err(|e| context(&e))?;
        let same = batch.schema().fields().len() == schema.fields().len()
            && batch
                .schema()
                .fields()
                .iter()
                .zip(schema.fields())
                .all(|(a, b)| a.name() == b.name() && a.data_type() == b.data_type());
        if !same {
            return Err(context(&"its columns are not the plan's"));
        }
        batches.push(batch.with_schema(schema.clone()).map_err(|e| context(&e))?);
    }
    Ok(batches)
}

/// The per-flight values a cell summary needs, read from a batch of the flights table.
pub struct FlightColumns<'a> {
    /// Cell index.
    pub cell: &'a Int64Array,
    /// Outcome name.
    pub outcome: &'a StringArray,
    /// Flight duration, s.
    pub duration_s: &'a Float64Array,
    /// T/τ (null unless the source was reached).
    pub relative_time: &'a Float64Array,
}

impl<'a> FlightColumns<'a> {
    /// The columns of `batch`, which has the flights table's schema.
    pub fn of(batch: &'a RecordBatch) -> io::Result<Self> {
        let column = |name: &str| {
            batch
                .column_by_name(name)
                .ok_or_else(|| io::Error::other(format!("flights table without `{name}`")))
        };
        Ok(Self {
            cell: column("cell")?.as_primitive::<Int64Type>(),
            outcome: column("outcome")?.as_string::<i32>(),
            duration_s: column("duration_s")?.as_primitive::<Float64Type>(),
            relative_time: column("relative_time")?.as_primitive::<Float64Type>(),
        })
    }
}
