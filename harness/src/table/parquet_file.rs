//! Tables as Apache Parquet, through the Arrow crates; and reading Parquet cells back.
//!
//! Types: identifiers and integers `int64` (text identifiers `string`), text `string`,
//! categories `dictionary<int8, string>`, flags `bool`, reals `double`; undefined values are
//! null. Each column carries its unit and meaning as field metadata. Snappy compression, row
//! groups of at most [`ROW_GROUP_ROWS`] rows, so a writer buffers a bounded amount.

use super::{Table, Values};
use arrow_array::types::Int8Type;
use arrow_array::{
    Array, ArrayRef, BooleanArray, DictionaryArray, Float64Array, Int8Array, Int64Array,
    RecordBatch, StringArray,
};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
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
                Values::Float(v) if v.iter().all(|x| x.is_some_and(f64::is_finite)) => Arc::new(
                    Float64Array::from_iter_values(v.iter().map(|x| x.unwrap_or_default())),
                ),
                Values::Float(v) => Arc::new(Float64Array::from_iter(
                    v.iter().map(|x| x.filter(|x| x.is_finite())),
                )),
            })
        })
        .collect::<io::Result<_>>()?;
    RecordBatch::try_new(arrow_schema(table), arrays).map_err(io::Error::other)
}

/// A Parquet file being written batch by batch.
pub struct Writer<'w> {
    inner: ArrowWriter<&'w mut (dyn Write + Send)>,
    schema: SchemaRef,
}

impl<'w> Writer<'w> {
    /// Starts a file of batches with `schema`.
    pub fn new(w: &'w mut (dyn Write + Send), schema: SchemaRef) -> io::Result<Self> {
        let mut props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS));
        // Reals (times, positions, rates) hardly ever repeat: a dictionary of them only costs
        // time before the writer gives up on it, so they are written plain.
        for field in schema.fields() {
            if field.data_type() == &DataType::Float64 {
                props = props
                    .set_column_dictionary_enabled(ColumnPath::from(field.name().as_str()), false);
            }
        }
        let props = props.build();
        let inner =
            ArrowWriter::try_new(w, schema.clone(), Some(props)).map_err(io::Error::other)?;
        Ok(Self { inner, schema })
    }

    /// Appends a batch of the file's schema.
    pub fn write(&mut self, batch: &RecordBatch) -> io::Result<()> {
        if batch.schema() != self.schema {
            return Err(io::Error::other(
                "a batch with another schema than the file's",
            ));
        }
        self.inner.write(batch).map_err(io::Error::other)
    }

    /// Writes the footer.
    pub fn finish(self) -> io::Result<()> {
        let w = self.inner.into_inner().map_err(io::Error::other)?;
        w.flush()
    }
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
