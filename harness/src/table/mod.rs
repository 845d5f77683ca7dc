//! Output tables: each described once, written as plain CSV or as Parquet.
//!
//! A table's columns — name, type, unit, meaning — are declared once in a [`Schema`]; a
//! [`Table`] holds values for some or all of them, column by column. The same [`Table`] is
//! written as CSV ([`csv_text`]: header on line 1, no comment lines, numbers printed as each
//! column's [`Digits`] say, an undefined value as an empty cell) or as Parquet ([`parquet_file`]:
//! typed columns, phase-like names dictionary-encoded, undefined values null), so the two
//! formats cannot disagree about the column list. Large tables (tracks) go through a
//! [`TableWriter`] chunk by chunk: each chunk is encoded on its own, possibly on another
//! thread, and the encoded chunks are appended in order, so memory does not grow with the
//! number of rows.

pub mod csv_text;
pub mod parquet_file;

use rayon::prelude::*;
use std::fmt;
use std::io::{self, Write};
use std::str::FromStr;

/// The file format of a table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// Plain CSV: header on line 1, comma-separated, no comments.
    #[default]
    Csv,
    /// Apache Parquet with typed columns (Snappy-compressed).
    Parquet,
}

impl Format {
    /// Both formats.
    pub const ALL: [Format; 2] = [Format::Csv, Format::Parquet];

    /// The file-name extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }

    /// `stem.csv` or `stem.parquet`.
    pub fn file_name(self, stem: &str) -> String {
        format!("{stem}.{}", self.extension())
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.extension())
    }
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "csv" => Ok(Format::Csv),
            "parquet" => Ok(Format::Parquet),
            _ => Err(format!("unknown format `{s}` (expected csv or parquet)")),
        }
    }
}

/// How a floating-point column is printed in CSV (Parquet keeps the full `f64`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Digits {
    /// The shortest decimal that reads back as the same `f64` (exact round trip).
    Shortest,
    /// Rounded to this many decimals, every value printed with all of them.
    Fixed(u8),
}

/// The type of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// An identifier: integer when every value is one (simulated flights), else text.
    Id,
    /// A signed integer (`int64`).
    Int,
    /// Free text (`string`; CSV-quoted when needed).
    Text,
    /// One of a few names (phase, condition, outcome): `string`, dictionary-encoded in Parquet.
    Category,
    /// `0`/`1` in CSV, `bool` in Parquet.
    Bool,
    /// A real number (`double`), printed in CSV as the digits say.
    Float(Digits),
}

impl Kind {
    /// The type as documented in `docs/tables.md`.
    pub fn describe(self) -> String {
        match self {
            Kind::Id => "integer or string".into(),
            Kind::Int => "integer".into(),
            Kind::Text => "string".into(),
            Kind::Category => "string (dictionary)".into(),
            Kind::Bool => "0/1 (bool in Parquet)".into(),
            Kind::Float(Digits::Shortest) => "float (shortest round-trip)".into(),
            Kind::Float(Digits::Fixed(n)) => format!("float ({n} decimals)"),
        }
    }
}

/// One column of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    /// The header name.
    pub name: &'static str,
    /// Its type.
    pub kind: Kind,
    /// Its unit (`""` when dimensionless or not a quantity).
    pub unit: &'static str,
    /// What it holds.
    pub doc: &'static str,
}

/// Every column a table may have, in order, and what the table is.
#[derive(Debug, PartialEq, Eq)]
pub struct Schema {
    /// The file stem (`tracks` for `tracks.csv` / `tracks.parquet`).
    pub name: &'static str,
    /// What one row is.
    pub doc: &'static str,
    /// The columns, in file order.
    pub columns: &'static [Column],
}

impl Schema {
    /// The column called `name`, if the schema has one.
    pub fn column(&self, name: &str) -> Option<&'static Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The schema as a Markdown section: heading, what a row is, one line per column.
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "## `{}`\n\n{}\n\n| column | type | unit | meaning |\n|---|---|---|---|\n",
            self.name, self.doc
        );
        for c in self.columns {
            s += &format!(
                "| `{}` | {} | {} | {} |\n",
                c.name,
                c.kind.describe(),
                if c.unit.is_empty() { "–" } else { c.unit },
                c.doc
            );
        }
        s
    }
}

/// `s` as an integer when it is written as one canonically (`7`, `-3`; not `07` or `+3`), so
/// that an identifier stored as an integer prints back as the same text.
pub fn integer_id(s: &str) -> Option<i64> {
    s.parse::<i64>().ok().filter(|n| n.to_string() == s)
}

/// The values of one column.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Integers.
    Int(Vec<i64>),
    /// Text; `None` is an empty cell / null.
    Text(Vec<Option<String>>),
    /// Names as indices into `levels`.
    Category {
        /// Index of each value in `levels`.
        codes: Vec<u8>,
        /// The possible names.
        levels: &'static [&'static str],
    },
    /// Booleans.
    Bool(Vec<bool>),
    /// Reals; a non-finite value (NaN for one that is undefined) is an empty cell / null.
    /// A plain `f64` rather than an `Option`: tracks are millions of them.
    Float(Vec<f64>),
}

impl Values {
    /// Identifiers: integers when every one is written as a canonical integer, else text.
    pub fn ids<'a>(ids: impl Iterator<Item = &'a str> + Clone) -> Values {
        if ids.clone().all(|s| integer_id(s).is_some()) {
            Values::Int(ids.filter_map(integer_id).collect())
        } else {
            Values::Text(ids.map(|s| Some(s.to_string())).collect())
        }
    }

    /// Reals (a non-finite one is undefined).
    pub fn floats(values: impl IntoIterator<Item = f64>) -> Values {
        Values::Float(values.into_iter().collect())
    }

    /// Reals of which `None` (or a non-finite value) is undefined.
    pub fn optional_floats(values: impl IntoIterator<Item = Option<f64>>) -> Values {
        Values::Float(values.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::Int(v) => v.len(),
            Values::Text(v) => v.len(),
            Values::Category { codes, .. } => codes.len(),
            Values::Bool(v) => v.len(),
            Values::Float(v) => v.len(),
        }
    }

    /// `true` when there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether values of this variant may fill a column of `kind`.
    fn fits(&self, kind: Kind) -> bool {
        matches!(
            (self, kind),
            (Values::Int(_), Kind::Id | Kind::Int)
                | (Values::Text(_), Kind::Id | Kind::Text)
                | (Values::Category { .. }, Kind::Category)
                | (Values::Bool(_), Kind::Bool)
                | (Values::Float(_), Kind::Float(_))
        )
    }

    /// The same variant with no values (the layout of a column).
    fn empty_like(&self) -> Values {
        match self {
            Values::Int(_) => Values::Int(Vec::new()),
            Values::Text(_) => Values::Text(Vec::new()),
            Values::Category { levels, .. } => Values::Category {
                codes: Vec::new(),
                levels,
            },
            Values::Bool(_) => Values::Bool(Vec::new()),
            Values::Float(_) => Values::Float(Vec::new()),
        }
    }
}

/// Some of a schema's columns, in schema order, with their values.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    schema: &'static Schema,
    columns: Vec<(&'static Column, Values)>,
}

impl Table {
    /// A table of `schema` with no columns yet.
    pub fn new(schema: &'static Schema) -> Self {
        Self {
            schema,
            columns: Vec::new(),
        }
    }

    /// Adds column `name`.
    ///
    /// # Panics
    /// If `name` is not in the schema, comes out of schema order, does not fit the column's
    /// kind or has another length than the columns before it: each is a bug in the caller, not
    /// a property of any input.
    pub fn with(mut self, name: &str, values: Values) -> Self {
        let position = self.schema.columns.iter().position(|c| c.name == name);
        let Some(position) = position else {
            panic!("table `{}` has no column `{name}`", self.schema.name);
        };
        let column = &self.schema.columns[position];
        assert!(
            values.fits(column.kind),
            "column `{name}` of `{}` is {:?}",
            self.schema.name,
            column.kind
        );
        if let Some((last, first)) = self.columns.last().zip(self.columns.first()) {
            let last_position = self.schema.columns.iter().position(|c| c == last.0);
            assert!(
                last_position < Some(position),
                "column `{name}` of `{}` is out of order",
                self.schema.name
            );
            assert_eq!(
                first.1.len(),
                values.len(),
                "column `{name}` of `{}` has another length",
                self.schema.name
            );
        }
        self.columns.push((column, values));
        self
    }

    /// The schema.
    pub fn schema(&self) -> &'static Schema {
        self.schema
    }

    /// The columns present, with their values.
    pub fn columns(&self) -> &[(&'static Column, Values)] {
        &self.columns
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, v)| v.len())
    }

    /// The same columns with no rows: what a [`TableWriter`] needs to know before the first chunk.
    pub fn layout(&self) -> Table {
        Table {
            schema: self.schema,
            columns: self
                .columns
                .iter()
                .map(|(c, v)| (*c, v.empty_like()))
                .collect(),
        }
    }

    /// Whether `other` has the same columns with the same value variants.
    fn same_layout(&self, other: &Table) -> bool {
        self.columns.len() == other.columns.len()
            && self
                .columns
                .iter()
                .zip(&other.columns)
                .all(|((a, va), (b, vb))| {
                    a == b && std::mem::discriminant(va) == std::mem::discriminant(vb)
                })
    }

    /// Writes the whole table in `format`.
    pub fn write(&self, format: Format, w: &mut (dyn Write + Send)) -> io::Result<()> {
        let mut writer = TableWriter::new(format, w);
        writer.write_table(self)?;
        writer.finish()
    }
}

/// Rows of a table encoded for one format, ready to be appended by a [`TableWriter`].
pub enum Chunk {
    /// CSV rows (no header), and the columns they have.
    Csv {
        /// The rows' bytes, in pieces to be written one after another.
        pieces: Vec<Vec<u8>>,
        /// The columns (no rows).
        layout: Table,
    },
    /// An Arrow record batch.
    Parquet(arrow_array::RecordBatch),
}

impl Chunk {
    /// Encodes `table` (on any thread: the chunks of one file may be encoded in parallel).
    /// A large table's CSV rows are formatted in parallel too, a piece of rows each; the bytes
    /// are the same for any number of threads.
    pub fn encode(format: Format, table: &Table) -> io::Result<Chunk> {
        /// Rows a piece: enough that a piece outweighs handing it to a thread.
        const PIECE_ROWS: usize = 16_384;
        Ok(match format {
            Format::Csv => {
                let rows = table.rows();
                let pieces = (0..rows.div_ceil(PIECE_ROWS))
                    .into_par_iter()
                    .map(|k| {
                        let piece = k * PIECE_ROWS..((k + 1) * PIECE_ROWS).min(rows);
                        let mut bytes = Vec::with_capacity(piece.len() * 12 * table.columns.len());
                        csv_text::rows(table, piece, &mut bytes);
                        bytes
                    })
                    .collect();
                Chunk::Csv {
                    pieces,
                    layout: table.layout(),
                }
            }
            Format::Parquet => Chunk::Parquet(parquet_file::record_batch(table)?),
        })
    }
}

/// Writes one table chunk by chunk, in the order the chunks come; the first chunk fixes the
/// columns (the CSV header, the Parquet schema) and every later one must have the same.
pub struct TableWriter<'w> {
    state: State<'w>,
}

enum State<'w> {
    Start(Format, &'w mut (dyn Write + Send)),
    Csv {
        w: &'w mut (dyn Write + Send),
        layout: Table,
    },
    Parquet(Box<parquet_file::Writer<'w>>),
    /// Only while switching states.
    Gone,
}

impl<'w> TableWriter<'w> {
    /// A table in `format` written to `w`.
    pub fn new(format: Format, w: &'w mut (dyn Write + Send)) -> Self {
        Self {
            state: State::Start(format, w),
        }
    }

    /// The format being written.
    pub fn format(&self) -> Format {
        match &self.state {
            State::Start(format, _) => *format,
            State::Csv { .. } => Format::Csv,
            State::Parquet(_) | State::Gone => Format::Parquet,
        }
    }

    /// Appends an encoded chunk.
    pub fn write(&mut self, chunk: Chunk) -> io::Result<()> {
        if let State::Start(..) = self.state {
            let State::Start(format, w) = std::mem::replace(&mut self.state, State::Gone) else {
                unreachable!()
            };
            self.state = match (format, &chunk) {
                (Format::Csv, Chunk::Csv { layout, .. }) => {
                    csv_text::header(layout, &mut *w)?;
                    State::Csv {
                        w,
                        layout: layout.layout(),
                    }
                }
                (Format::Parquet, Chunk::Parquet(batch)) => {
                    State::Parquet(Box::new(parquet_file::Writer::new(w, batch.schema())?))
                }
                _ => return Err(io::Error::other("a chunk of the other format")),
            };
        }
        match (&mut self.state, chunk) {
            (
                State::Csv { w, layout },
                Chunk::Csv {
                    pieces,
                    layout: got,
                },
            ) => {
                if !layout.same_layout(&got) {
                    return Err(io::Error::other(format!(
                        "a chunk of `{}` has other columns than the table",
                        layout.schema.name
                    )));
                }
                pieces.iter().try_for_each(|bytes| w.write_all(bytes))
            }
            (State::Parquet(p), Chunk::Parquet(batch)) => p.write(&batch),
            _ => Err(io::Error::other("a chunk of the other format")),
        }
    }

    /// Encodes and appends `table`'s rows.
    pub fn write_table(&mut self, table: &Table) -> io::Result<()> {
        let chunk = Chunk::encode(self.format(), table)?;
        self.write(chunk)
    }

    /// Ends the file (the Parquet footer). A writer that got no chunk writes nothing.
    pub fn finish(self) -> io::Result<()> {
        match self.state {
            State::Start(_, w) | State::Csv { w, .. } => w.flush(),
            State::Parquet(p) => p.finish(),
            State::Gone => Err(io::Error::other("the table writer failed earlier")),
        }
    }
}
