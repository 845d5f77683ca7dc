//! Tables as Apache Parquet, through the Arrow crates; and reading Parquet cells back.
//!
//! Types: identifiers and integers `int64` (text identifiers `string`), text `string`,
//! categories `dictionary<int8, string>`, flags `bool`, reals `double`; undefined values are
//! null. Each column carries its unit and meaning as field metadata. Snappy compression, row
//! groups of at most [`ROW_GROUP_ROWS`] rows, so a writer buffers a bounded amount. A batch's
//! columns are encoded in parallel, into the bytes the crate's `ArrowWriter` writes.

use super::{Table, Values};
use arrow_array::types::Int8Type;
use arrow_array::{
    Array, ArrayRef, BooleanArray, DictionaryArray, Float64Array, Int8Array, Int64Array,
    RecordBatch, StringArray,
};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_writer::{ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves};
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::ColumnPath;
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::{self, Write};
use std::sync::Arc;

/// Most rows per row group (about 6 MB of tracks before compression).
pub const ROW_GROUP_ROWS: usize = 1 << 17;

/// The Arrow schema of `table`'s columns.
pub fn arrow_schema(table: &Table) -> SchemaRef {
    let fields: Vec<Field> = table
        .columns()
        .iter()
        .map(|(column, values)| {
            let (data_type, nullable) = match values {
                Values::Int(_) => (DataType::Int64, false),
                Values::Text(_) => (DataType::Utf8, true),
                Values::Category { .. } => (
                    DataType::Dictionary(Box::new(DataType::Int8), Box::new(DataType::Utf8)),
                    false,
                ),
                Values::Bool(_) => (DataType::Boolean, false),
                Values::Float(_) => (DataType::Float64, true),
            };
            let mut meta = HashMap::from([("description".to_string(), column.doc.to_string())]);
            if !column.unit.is_empty() {
                meta.insert("unit".into(), column.unit.into());
            }
            Field::new(column.name, data_type, nullable).with_metadata(meta)
        })
        .collect();
    let meta = HashMap::from([
        ("table".to_string(), table.schema().name.to_string()),
        ("description".to_string(), table.schema().doc.to_string()),
    ]);
    Arc::new(Schema::new_with_metadata(fields, meta))
}

/// `table` as one Arrow record batch (its columns converted in parallel).
pub fn record_batch(table: &Table) -> io::Result<RecordBatch> {
    let arrays: Vec<ArrayRef> = table
        .columns()
        .par_iter()
        .map(|(_, values)| -> io::Result<ArrayRef> {
            Ok(match values {
                Values::Int(v) => Arc::new(Int64Array::from(v.clone())),
                Values::Text(v) => Arc::new(StringArray::from_iter(v.iter().map(Option::as_deref))),
                Values::Category { codes, levels } => {
                    let keys = Int8Array::from_iter_values(codes.iter().map(|&c| c as i8));
                    let dict = Arc::new(StringArray::from_iter_values(levels.iter()));
                    Arc::new(
                        DictionaryArray::<Int8Type>::try_new(keys, dict)
                            .map_err(io::Error::other)?,
                    )
                }
                Values::Bool(v) => Arc::new(BooleanArray::from(v.clone())),
                // Without an undefined value the column needs no validity bitmap.
                Values::Float(v) if v.iter().all(|x| x.is_finite()) => {
                    Arc::new(Float64Array::from(v.clone()))
                }
                Values::Float(v) => Arc::new(Float64Array::from_iter(
                    v.iter().map(|&x| x.is_finite().then_some(x)),
                )),
            })
        })
        .collect::<io::Result<_>>()?;
    RecordBatch::try_new(arrow_schema(table), arrays).map_err(io::Error::other)
}

/// A Parquet file being written batch by batch.
///
/// `ArrowWriter` encodes a batch's columns one after another; this writer hands each column
/// to its own task of the thread pool, through the crate's column-writer interface, and cuts
/// the row groups where `ArrowWriter` would, so the file holds the same bytes.
pub struct Writer<'w> {
    file: SerializedFileWriter<&'w mut (dyn Write + Send)>,
    columns: ArrowRowGroupWriterFactory,
    schema: SchemaRef,
    /// Most rows a row group holds.
    group_rows: usize,
    /// The row group being encoded: a writer per column and the rows it has.
    group: Option<(Vec<ArrowColumnWriter>, usize)>,
}

impl<'w> Writer<'w> {
    /// Starts a file of batches with `schema`.
    pub fn new(w: &'w mut (dyn Write + Send), schema: SchemaRef) -> io::Result<Self> {
        Self::with_row_groups(w, schema, ROW_GROUP_ROWS)
    }

    /// Starts a file of batches with `schema`, in row groups of at most `group_rows` rows.
    fn with_row_groups(
        w: &'w mut (dyn Write + Send),
        schema: SchemaRef,
        group_rows: usize,
    ) -> io::Result<Self> {
        // `ArrowWriter` sets up the file (the Parquet schema, the Arrow schema in the footer's
        // metadata, the magic bytes), then leaves the row groups to this writer.
        let arrow = ArrowWriter::try_new(w, schema.clone(), Some(properties(&schema, group_rows)))
            .map_err(io::Error::other)?;
        let (file, columns) = arrow.into_serialized_writer().map_err(io::Error::other)?;
        Ok(Self {
            file,
            columns,
            schema,
            group_rows,
            group: None,
        })
    }

    /// Appends a batch of the file's schema.
    pub fn write(&mut self, batch: &RecordBatch) -> io::Result<()> {
        if batch.schema() != self.schema {
            return Err(io::Error::other(
                "a batch with another schema than the file's",
            ));
        }
        let mut rest = batch.clone();
        while rest.num_rows() > 0 {
            let (writers, rows) = match &mut self.group {
                Some(group) => group,
                none => none.insert((
                    self.columns
                        .create_column_writers(self.file.flushed_row_groups().len())
                        .map_err(io::Error::other)?,
                    0,
                )),
            };
            let take = rest.num_rows().min(self.group_rows - *rows);
            let part = rest.slice(0, take);
            rest = rest.slice(take, rest.num_rows() - take);
            // One leaf column per field: the tables have no nested columns.
            writers
                .par_iter_mut()
                .zip(self.schema.fields().par_iter())
                .zip(part.columns().par_iter())
                .try_for_each(|((writer, field), array)| {
                    compute_leaves(field, array)?
                        .iter()
                        .try_for_each(|leaf| writer.write(leaf))
                })
                .map_err(io::Error::other)?;
            *rows += take;
            if *rows == self.group_rows {
                self.end_group()?;
            }
        }
        Ok(())
    }

    /// Writes the row group being encoded, if it has rows.
    fn end_group(&mut self) -> io::Result<()> {
        let Some((writers, _)) = self.group.take() else {
            return Ok(());
        };
        let chunks = writers
            .into_par_iter()
            .map(ArrowColumnWriter::close)
            .collect::<Result<Vec<_>, _>>()
            .map_err(io::Error::other)?;
        let mut group = self.file.next_row_group().map_err(io::Error::other)?;
        for chunk in chunks {
            chunk
                .append_to_row_group(&mut group)
                .map_err(io::Error::other)?;
        }
        group.close().map_err(io::Error::other)?;
        Ok(())
    }

    /// Writes the last row group and the footer.
    pub fn finish(mut self) -> io::Result<()> {
        self.end_group()?;
        let w = self.file.into_inner().map_err(io::Error::other)?;
        w.flush()
    }
}

/// The writer's settings: Snappy, row groups of `group_rows`, reals without a dictionary.
fn properties(schema: &Schema, group_rows: usize) -> WriterProperties {
    let mut props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_max_row_group_row_count(Some(group_rows));
    // Reals (times, positions, rates) hardly ever repeat: a dictionary of them only costs
    // time before the writer gives up on it, so they are written plain.
    for field in schema.fields() {
        if field.data_type() == &DataType::Float64 {
            props =
                props.set_column_dictionary_enabled(ColumnPath::from(field.name().as_str()), false);
        }
    }
    props.build()
}

/// One value of a Parquet column, whatever its physical type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell<'a> {
    /// Null.
    Null,
    /// Any integer type.
    Int(i64),
    /// `float` or `double`.
    Float(f64),
    /// `string`, or a dictionary of strings.
    Text(&'a str),
    /// `bool`.
    Bool(bool),
}

/// Reads row `row` of `array`; `Err` names the column's type when it is none that
/// [`Cell`] covers.
pub fn cell(array: &dyn Array, row: usize) -> Result<Cell<'_>, String> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::*;
    if array.is_null(row) {
        return Ok(Cell::Null);
    }
    Ok(match array.data_type() {
        DataType::Int8 => Cell::Int(array.as_primitive::<Int8Type>().value(row).into()),
        DataType::Int16 => Cell::Int(array.as_primitive::<Int16Type>().value(row).into()),
        DataType::Int32 => Cell::Int(array.as_primitive::<Int32Type>().value(row).into()),
        DataType::Int64 => Cell::Int(array.as_primitive::<Int64Type>().value(row)),
        DataType::UInt8 => Cell::Int(array.as_primitive::<UInt8Type>().value(row).into()),
        DataType::UInt16 => Cell::Int(array.as_primitive::<UInt16Type>().value(row).into()),
        DataType::UInt32 => Cell::Int(array.as_primitive::<UInt32Type>().value(row).into()),
        DataType::Float32 => Cell::Float(array.as_primitive::<Float32Type>().value(row).into()),
        DataType::Float64 => Cell::Float(array.as_primitive::<Float64Type>().value(row)),
        DataType::Utf8 => Cell::Text(array.as_string::<i32>().value(row)),
        DataType::LargeUtf8 => Cell::Text(array.as_string::<i64>().value(row)),
        DataType::Utf8View => Cell::Text(array.as_string_view().value(row)),
        DataType::Boolean => Cell::Bool(array.as_boolean().value(row)),
        DataType::Dictionary(key, value) if **value == DataType::Utf8 => {
            let entry = match **key {
                DataType::Int8 => dict_entry::<Int8Type>(array, row),
                DataType::Int16 => dict_entry::<Int16Type>(array, row),
                DataType::Int32 => dict_entry::<Int32Type>(array, row),
                DataType::Int64 => dict_entry::<Int64Type>(array, row),
                DataType::UInt8 => dict_entry::<UInt8Type>(array, row),
                DataType::UInt16 => dict_entry::<UInt16Type>(array, row),
                DataType::UInt32 => dict_entry::<UInt32Type>(array, row),
                _ => None,
            };
            match entry {
                Some(text) => Cell::Text(text),
                None => return Err(format!("{}", array.data_type())),
            }
        }
        other => return Err(format!("{other}")),
    })
}

/// Row `row` of a dictionary array of strings (`None` if the values are not `Utf8`).
fn dict_entry<K: arrow_array::types::ArrowDictionaryKeyType>(
    array: &dyn Array,
    row: usize,
) -> Option<&str> {
    use arrow_array::cast::AsArray;
    let d = array.as_dictionary::<K>();
    let values = d.values().as_string_opt::<i32>()?;
    d.key(row).map(|k| values.value(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A batch of `rows` rows with every column type the tables use, nulls included, its
    /// values depending on `offset`.
    fn batch(schema: &SchemaRef, rows: usize, offset: usize) -> RecordBatch {
        let k = |i: usize| (i + offset) as i64;
        let columns: Vec<ArrayRef> = vec![
            Arc::new(Int64Array::from_iter_values((0..rows).map(|i| k(i) / 7))),
            Arc::new(StringArray::from_iter((0..rows).map(|i| {
                (k(i) % 5 != 0).then(|| format!("flight {}", k(i) % 13))
            }))),
            Arc::new(
                DictionaryArray::<Int8Type>::try_new(
                    Int8Array::from_iter_values((0..rows).map(|i| (k(i) % 3) as i8)),
                    Arc::new(StringArray::from_iter_values(["wait", "surge", "cast"])),
                )
                .unwrap(),
            ),
            Arc::new(BooleanArray::from_iter(
                (0..rows).map(|i| Some(k(i) % 4 == 1)),
            )),
            Arc::new(Float64Array::from_iter(
                (0..rows).map(|i| (k(i) % 11 != 0).then(|| (k(i) as f64 * 0.37).sin())),
            )),
            Arc::new(Float64Array::from_iter_values(
                (0..rows).map(|i| k(i) as f64 * 0.01),
            )),
        ];
        RecordBatch::try_new(schema.clone(), columns).unwrap()
    }

    fn schema() -> SchemaRef {
        let dict = DataType::Dictionary(Box::new(DataType::Int8), Box::new(DataType::Utf8));
        Arc::new(Schema::new(vec![
            Field::new("id", DataType::Int64, false),
            Field::new("name", DataType::Utf8, true),
            Field::new("phase", dict, false),
            Field::new("odor", DataType::Boolean, false),
            Field::new("x", DataType::Float64, true),
            Field::new("t", DataType::Float64, false),
        ]))
    }

    #[test]
    fn the_file_is_the_one_arrow_writer_writes() {
        // Batches that fill, cross and exactly end row groups of 1,000 rows, and an empty one.
        let sizes = [700, 1500, 3, 0, 797, 2000, 1];
        let schema = schema();
        let batches: Vec<RecordBatch> = sizes
            .iter()
            .scan(0, |offset, &rows| {
                *offset += rows;
                Some(batch(&schema, rows, *offset - rows))
            })
            .collect();
        let mut reference = Vec::new();
        let mut arrow = ArrowWriter::try_new(
            &mut reference,
            schema.clone(),
            Some(properties(&schema, 1000)),
        )
        .unwrap();
        for b in &batches {
            arrow.write(b).unwrap();
        }
        arrow.close().unwrap();
        // On more threads than columns need, so that the columns really are encoded apart.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .unwrap();
        let mut ours = Vec::new();
        pool.install(|| {
            let mut sink: &mut (dyn Write + Send) = &mut ours;
            let mut writer = Writer::with_row_groups(&mut sink, schema.clone(), 1000).unwrap();
            for b in &batches {
                writer.write(b).unwrap();
            }
            writer.finish().unwrap();
        });
        assert_eq!(ours.len(), reference.len());
        assert!(ours == reference, "the files differ");
        // And what the file holds: 5,001 rows in row groups of 1,000, 1,000, …, 1.
        use parquet::file::reader::FileReader;
        let mut file = tempfile::tempfile().unwrap();
        file.write_all(&ours).unwrap();
        let reader = parquet::file::reader::SerializedFileReader::new(file).unwrap();
        let groups: Vec<i64> = reader
            .metadata()
            .row_groups()
            .iter()
            .map(|g| g.num_rows())
            .collect();
        assert_eq!(groups, [1000, 1000, 1000, 1000, 1000, 1]);
    }

    #[test]
    fn a_batch_of_another_schema_is_refused() {
        let mut out = Vec::new();
        let mut sink: &mut (dyn Write + Send) = &mut out;
        let mut writer = Writer::new(&mut sink, schema()).unwrap();
        let other = Arc::new(Schema::new(vec![Field::new("id", DataType::Int64, false)]));
        let wrong =
            RecordBatch::try_new(other, vec![Arc::new(Int64Array::from_iter_values([1, 2]))])
                .unwrap();
        let e = writer.write(&wrong).unwrap_err();
        assert!(e.to_string().contains("another schema"), "{e}");
    }
}
