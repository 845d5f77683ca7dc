//! Flight tracks: the one in-memory form and the CSV format every command reads and writes.
//!
//! A tracks file has one row per sample and the columns `flight,t,x,y,z` (required), then any of
//! `vx,vy,vz` (all three or none), `phase` (`wait|exploit|explore`), `odor` (`0|1`) and
//! `condition` (`undisturbed|disturbed`, constant within a flight). Other columns are ignored;
//! lines starting with `#` are comments. Rows of a flight need not be contiguous, but within a
//! flight time must strictly increase. Every problem is reported with the file, line and column.

use crate::condition::{CONDITION_COLUMN, Condition, condition_values};
use crate::error::{ScenarioError, check_count, check_range};
use crate::kinematics::MIN_SAMPLES;
use crate::table::parquet_file::{Cell, cell};
use crate::table::{Column, Digits, Format, Kind, Schema, Table, Values, integer_id};
use arrow_array::RecordBatchReader;
use mothnav_navigator::Phase;
use rayon::prelude::*;
use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt;
use std::io::{self, Read, Write};
use std::path::Path;

/// One flight: samples in time order, with whatever optional columns the source had.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Flight identifier as written in the file.
    pub flight: String,
    /// Flow condition, when known.
    pub condition: Option<Condition>,
    /// Sample times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Positions in the source-centred frame, m.
    pub pos: Vec<[f64; 3]>,
    /// Velocities, m/s, when recorded.
    pub vel: Option<Vec<[f64; 3]>>,
    /// Ground-truth navigator phase per sample, when known (simulated flights).
    pub phase: Option<Vec<Phase>>,
    /// Thresholded odor detection per sample, when recorded.
    pub odor: Option<Vec<bool>>,
}

impl Track {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` when the track has no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The median time step, s (0 for fewer than two samples).
    pub fn median_dt(&self) -> f64 {
        let mut steps: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        if steps.is_empty() {
            return 0.0;
        }
        steps.sort_by(f64::total_cmp);
        steps[steps.len() / 2]
    }
}

/// The file name of a phase in tracks and labels files.
pub fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Wait => "wait",
        Phase::Exploit => "exploit",
        Phase::Explore => "explore",
    }
}

/// Parses a phase name as written by [`phase_name`].
pub fn parse_phase(text: &str) -> Option<Phase> {
    match text {
        "wait" => Some(Phase::Wait),
        "exploit" => Some(Phase::Exploit),
        "explore" => Some(Phase::Explore),
        _ => None,
    }
}

/// A problem with a tracks file, located as precisely as the problem allows.
#[derive(Debug)]
pub struct TrackError {
    /// The file (or other origin) that was read.
    pub origin: String,
    /// 1-based line number, when the problem is on one line of a text file.
    pub line: Option<u64>,
    /// 1-based row, when the problem is in one row of a Parquet file.
    pub row: Option<u64>,
    /// The column concerned, when there is one.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(row) = self.row {
            write!(f, ": row {row}")?;
        }
        if let Some(column) = &self.column {
            write!(f, ": column `{column}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for TrackError {}

/// What the reader accepts beyond the format itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReadOptions {
    /// Fewest samples per flight.
    pub min_samples: usize,
    /// Largest allowed time step within a flight, s (`None`: any).
    pub max_gap_s: Option<f64>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            min_samples: MIN_SAMPLES,
            max_gap_s: None,
        }
    }
}

/// The default largest time step within a measured flight, s: a tracker that loses the moth
/// for longer has not followed one flight (`fit` and `study --measured` refuse such tracks).
pub const DEFAULT_MAX_GAP_S: f64 = 0.5;

impl ReadOptions {
    /// The options of measured flights: the default minimum length and at most `max_gap_s`
    /// between samples.
    pub fn measured(max_gap_s: f64) -> Self {
        Self {
            max_gap_s: Some(max_gap_s),
            ..Self::default()
        }
    }

    /// Checks the options (keys `tracks.min_samples`, `tracks.max_gap_s`): at least
    /// [`MIN_SAMPLES`] samples (the velocity stencil's), a gap in `1e-6 ..= 3600` s.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_count(
            "tracks.min_samples",
            self.min_samples,
            MIN_SAMPLES,
            usize::MAX,
        )?;
        match self.max_gap_s {
            Some(gap) => check_range("tracks.max_gap_s", gap, 1e-6, 3600.0, "s"),
            None => Ok(()),
        }
    }
}

/// Reads and validates a tracks file with the default options (see [`read_tracks_with`]).
pub fn read_tracks(path: &Path) -> Result<Vec<Track>, TrackError> {
    read_tracks_with(path, ReadOptions::default())
}

/// Reads and validates a tracks file, by its extension: `.parquet` (typed columns of the same
/// names), `.braidz` (Strand-Braid, see [`crate::braidz`]) or CSV (anything else).
pub fn read_tracks_with(path: &Path, options: ReadOptions) -> Result<Vec<Track>, TrackError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => read_tracks_parquet(path, options),
        Some("braidz") => crate::braidz::read_braidz(path, options),
        _ => read_tracks_csv_with(path, options),
    }
}

/// Reads and validates a tracks CSV file with the default options.
pub fn read_tracks_csv(path: &Path) -> Result<Vec<Track>, TrackError> {
    read_tracks_csv_with(path, ReadOptions::default())
}

/// Reads and validates a tracks CSV file.
pub fn read_tracks_csv_with(path: &Path, options: ReadOptions) -> Result<Vec<Track>, TrackError> {
    let origin = path.display().to_string();
    let file = std::fs::File::open(path)
        .map_err(|e| TrackError::new(&origin, Where::File, None, format!("cannot open: {e}")))?;
    parse_tracks_csv(file, &origin, options)
}

/// Column positions of a tracks header.
struct Columns {
    flight: usize,
    t: usize,
    pos: [usize; 3],
    vel: Option<[usize; 3]>,
    phase: Option<usize>,
    odor: Option<usize>,
    condition: Option<usize>,
}

impl Columns {
    /// Finds the columns among `names`; `err` locates a problem with the header.
    fn from_names(
        names: &[&str],
        err: &dyn Fn(Option<&str>, String) -> TrackError,
    ) -> Result<Self, TrackError> {
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for (i, &name) in names.iter().enumerate() {
            if seen.insert(name, i).is_some() {
                return Err(err(
                    Some(name),
                    "column appears more than once in the header".into(),
                ));
            }
        }
        let need = |name: &str| {
            seen.get(name).copied().ok_or_else(|| {
                err(
                    Some(name),
                    format!(
                        "required column is missing (header has: {})",
                        names.join(",")
                    ),
                )
            })
        };
        let vel = match (seen.get("vx"), seen.get("vy"), seen.get("vz")) {
            (Some(&a), Some(&b), Some(&c)) => Some([a, b, c]),
            (None, None, None) => None,
            _ => {
                return Err(err(
                    None,
                    "columns vx, vy, vz must appear together or not at all".into(),
                ));
            }
        };
        Ok(Self {
            flight: need("flight")?,
            t: need("t")?,
            pos: [need("x")?, need("y")?, need("z")?],
            vel,
            phase: seen.get("phase").copied(),
            odor: seen.get("odor").copied(),
            condition: seen.get("condition").copied(),
        })
    }

    /// Reads one sample through `field`, which gives column `i`'s value as text, number or
    /// flag (and says what is wrong with it).
    fn sample<'a>(&self, field: &impl Fields<'a>) -> Result<Sample<'a>, (&'static str, String)> {
        let n = |i: usize, name: &'static str| field.number(i).map_err(|m| (name, m));
        let flight = field.id(self.flight).map_err(|m| ("flight", m))?;
        if flight.is_empty() {
            return Err(("flight", "flight identifier is empty".into()));
        }
        Ok(Sample {
            flight,
            t: n(self.t, "t")?,
            pos: [
                n(self.pos[0], "x")?,
                n(self.pos[1], "y")?,
                n(self.pos[2], "z")?,
            ],
            vel: match self.vel {
                Some([a, b, c]) => Some([n(a, "vx")?, n(b, "vy")?, n(c, "vz")?]),
                None => None,
            },
            phase: match self.phase {
                Some(i) => {
                    let text = field.text(i).map_err(|m| ("phase", m))?;
                    Some(parse_phase(text).ok_or_else(|| {
                        (
                            "phase",
                            format!("`{text}` is not a phase (expected wait, exploit or explore)"),
                        )
                    })?)
                }
                None => None,
            },
            odor: match self.odor {
                Some(i) => Some(field.flag(i).map_err(|m| ("odor", m))?),
                None => None,
            },
            condition: match self.condition {
                Some(i) => Some(
                    field
                        .text(i)
                        .and_then(|t| t.parse::<Condition>().map_err(|e| e.to_string()))
                        .map_err(|m| ("condition", m))?,
                ),
                None => None,
            },
        })
    }
}

/// The values of one row, by column position, in whatever form the file stores them.
trait Fields<'a> {
    /// Column `i` as text.
    fn text(&self, i: usize) -> Result<&'a str, String>;
    /// Column `i` as an identifier: text, or an integer printed.
    fn id(&self, i: usize) -> Result<Cow<'a, str>, String>;
    /// Column `i` as a finite number.
    fn number(&self, i: usize) -> Result<f64, String>;
    /// Column `i` as a flag.
    fn flag(&self, i: usize) -> Result<bool, String>;
}

impl<'a> Fields<'a> for &'a csv::StringRecord {
    fn text(&self, i: usize) -> Result<&'a str, String> {
        let record: &'a csv::StringRecord = self;
        record.get(i).ok_or_else(|| "value is missing".into())
    }
    fn id(&self, i: usize) -> Result<Cow<'a, str>, String> {
        self.text(i).map(Cow::Borrowed)
    }
    fn number(&self, i: usize) -> Result<f64, String> {
        let text = self.text(i)?;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(format!("`{text}` is not finite")),
            Err(_) => Err(format!("`{text}` is not a number")),
        }
    }
    fn flag(&self, i: usize) -> Result<bool, String> {
        match self.text(i)? {
            "0" | "false" => Ok(false),
            "1" | "true" => Ok(true),
            other => Err(format!("`{other}` is not 0 or 1")),
        }
    }
}

/// Row `row` of a record batch.
struct BatchRow<'a> {
    batch: &'a arrow_array::RecordBatch,
    row: usize,
}

impl<'a> BatchRow<'a> {
    fn cell(&self, i: usize) -> Result<Cell<'a>, String> {
        match cell(self.batch.column(i).as_ref(), self.row) {
            Ok(Cell::Null) => Err("value is missing (null)".into()),
            Ok(c) => Ok(c),
            Err(t) => Err(format!("has type {t}, which a tracks file cannot hold")),
        }
    }
}

impl<'a> Fields<'a> for BatchRow<'a> {
    fn text(&self, i: usize) -> Result<&'a str, String> {
        match self.cell(i)? {
            Cell::Text(s) => Ok(s),
            other => Err(format!("{other:?} is not text")),
        }
    }
    fn id(&self, i: usize) -> Result<Cow<'a, str>, String> {
        match self.cell(i)? {
            Cell::Text(s) => Ok(Cow::Borrowed(s)),
            Cell::Int(n) => Ok(Cow::Owned(n.to_string())),
            other => Err(format!("{other:?} is not an identifier (text or integer)")),
        }
    }
    fn number(&self, i: usize) -> Result<f64, String> {
        let v = match self.cell(i)? {
            Cell::Float(v) => v,
            Cell::Int(n) => n as f64,
            other => return Err(format!("{other:?} is not a number")),
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("`{v}` is not finite"))
        }
    }
    fn flag(&self, i: usize) -> Result<bool, String> {
        match self.cell(i)? {
            Cell::Bool(b) => Ok(b),
            Cell::Int(0) => Ok(false),
            Cell::Int(1) => Ok(true),
            other => Err(format!("{other:?} is not a flag (bool, 0 or 1)")),
        }
    }
}

/// Where in a file a problem is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Where {
    /// The file as a whole.
    File,
    /// A 1-based line of a text file.
    Line(u64),
    /// A 1-based row of a Parquet file.
    Row(u64),
}

impl TrackError {
    /// A problem at `place`, in `column` if one is concerned.
    pub fn new(origin: &str, place: Where, column: Option<&str>, message: String) -> Self {
        let (line, row) = match place {
            Where::File => (None, None),
            Where::Line(l) => (Some(l), None),
            Where::Row(r) => (None, Some(r)),
        };
        Self {
            origin: origin.to_string(),
            line,
            row,
            column: column.map(str::to_string),
            message,
        }
    }
}

/// One sample as read from any format, before it is checked against its flight.
#[derive(Clone, Debug)]
pub struct Sample<'a> {
    /// Flight identifier (borrowed from a text cell, or an integer cell printed).
    pub flight: Cow<'a, str>,
    /// Time, s.
    pub t: f64,
    /// Position, m.
    pub pos: [f64; 3],
    /// Velocity, m/s, if the file has it.
    pub vel: Option<[f64; 3]>,
    /// Phase, if the file has it.
    pub phase: Option<Phase>,
    /// Odor detection, if the file has it.
    pub odor: Option<bool>,
    /// Condition, if the file has it.
    pub condition: Option<Condition>,
}

/// Groups samples into tracks and checks them: time strictly increasing within a flight, no
/// gap beyond the limit, one condition per flight, enough samples per flight. The one place
/// these rules live, whatever the file format.
pub struct TracksBuilder {
    origin: String,
    options: ReadOptions,
    has: (bool, bool, bool),
    tracks: Vec<Track>,
    index_of: HashMap<String, usize>,
    /// Where each flight's first sample was, for error messages.
    first: Vec<Where>,
}

impl TracksBuilder {
    /// A builder for a file (named `origin`) that has velocity, phase and odor columns or not.
    pub fn new(origin: &str, options: ReadOptions, vel: bool, phase: bool, odor: bool) -> Self {
        Self {
            origin: origin.to_string(),
            options,
            has: (vel, phase, odor),
            tracks: Vec::new(),
            index_of: HashMap::new(),
            first: Vec::new(),
        }
    }

    /// Adds the sample found at `place`.
    pub fn push(&mut self, place: Where, s: Sample<'_>) -> Result<(), TrackError> {
        let err = |column: &str, message: String| {
            TrackError::new(&self.origin, place, Some(column), message)
        };
        let idx = match self.index_of.get(s.flight.as_ref()) {
            Some(&idx) => idx,
            None => {
                let idx = self.tracks.len();
                self.index_of.insert(s.flight.to_string(), idx);
                self.first.push(place);
                let (vel, phase, odor) = self.has;
                self.tracks.push(Track {
                    flight: s.flight.to_string(),
                    condition: s.condition,
                    t: Vec::new(),
                    pos: Vec::new(),
                    vel: vel.then(Vec::new),
                    phase: phase.then(Vec::new),
                    odor: odor.then(Vec::new),
                });
                idx
            }
        };
        let track = &self.tracks[idx];
        if track.condition != s.condition {
            return Err(err(
                "condition",
                format!(
                    "flight `{}` changes condition (it started {} with another)",
                    s.flight,
                    describe(self.first[idx])
                ),
            ));
        }
        if let Some(&prev) = track.t.last() {
            let t = s.t;
            if t <= prev {
                return Err(err(
                    "t",
                    format!(
                        "time {t} does not increase within flight `{}` (previous sample at {prev})",
                        s.flight
                    ),
                ));
            }
            if let Some(max_gap) = self.options.max_gap_s
                && t - prev > max_gap
            {
                return Err(err(
                    "t",
                    format!(
                        "gap of {:.4} s in flight `{}` exceeds the allowed {max_gap} s",
                        t - prev,
                        s.flight
                    ),
                ));
            }
        }
        let track = &mut self.tracks[idx];
        track.t.push(s.t);
        track.pos.push(s.pos);
        if let (Some(v), Some(vs)) = (s.vel, track.vel.as_mut()) {
            vs.push(v);
        }
        if let (Some(p), Some(ps)) = (s.phase, track.phase.as_mut()) {
            ps.push(p);
        }
        if let (Some(o), Some(os)) = (s.odor, track.odor.as_mut()) {
            os.push(o);
        }
        Ok(())
    }

    /// The tracks, once every flight has enough samples; no samples at all is an error at
    /// `header` (where the rows were expected).
    pub fn finish(self, header: Where) -> Result<Vec<Track>, TrackError> {
        if self.tracks.is_empty() {
            return Err(TrackError::new(
                &self.origin,
                header,
                None,
                "no samples: the file has a header but no rows".into(),
            ));
        }
        for (track, &place) in self.tracks.iter().zip(&self.first) {
            if track.len() < self.options.min_samples {
                return Err(TrackError::new(
                    &self.origin,
                    place,
                    Some("flight"),
                    format!(
                        "flight `{}` has {} samples; at least {} are needed",
                        track.flight,
                        track.len(),
                        self.options.min_samples
                    ),
                ));
            }
        }
        Ok(self.tracks)
    }
}

fn describe(place: Where) -> String {
    match place {
        Where::File => "in the file".into(),
        Where::Line(l) => format!("on line {l}"),
        Where::Row(r) => format!("at row {r}"),
    }
}

/// A CSV file in the dialect of tracks and labels files, with its header read.
pub struct CsvInput<R> {
    /// The reader, positioned at the first record.
    pub reader: csv::Reader<R>,
    /// The header record.
    pub header: csv::StringRecord,
    /// 1-based line of the header (after any leading comment lines).
    pub header_line: u64,
}

/// Opens CSV text in the tracks dialect (fields trimmed, `#` comment lines) and reads its header.
pub fn open_csv<R: Read>(input: R, origin: &str) -> Result<CsvInput<R>, TrackError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(input);
    let header = reader
        .headers()
        .map_err(|e| {
            TrackError::new(
                origin,
                Where::Line(1),
                None,
                format!("cannot read the header: {e}"),
            )
        })?
        .clone();
    // The reader now stands at the line after the header; the header record's own position
    // does not count leading comment lines.
    let header_line = reader.position().line().saturating_sub(1).max(1);
    Ok(CsvInput {
        reader,
        header,
        header_line,
    })
}

/// Parses and validates tracks CSV from any reader; `origin` names it in errors.
pub fn parse_tracks_csv(
    input: impl Read,
    origin: &str,
    options: ReadOptions,
) -> Result<Vec<Track>, TrackError> {
    let CsvInput {
        mut reader,
        header,
        header_line,
    } = open_csv(input, origin)?;
    let names: Vec<&str> = header.iter().collect();
    let cols = Columns::from_names(&names, &|c, m| {
        TrackError::new(origin, Where::Line(header_line), c, m)
    })?;
    let mut builder = TracksBuilder::new(
        origin,
        options,
        cols.vel.is_some(),
        cols.phase.is_some(),
        cols.odor.is_some(),
    );
    let mut record = csv::StringRecord::new();
    loop {
        let more = reader.read_record(&mut record).map_err(|e| {
            let place = e.position().map_or(Where::File, |p| Where::Line(p.line()));
            TrackError::new(origin, place, None, format!("malformed CSV: {e}"))
        })?;
        if !more {
            break;
        }
        let place = Where::Line(record.position().map_or(0, |p| p.line()));
        let sample = cols
            .sample(&&record)
            .map_err(|(c, m)| TrackError::new(origin, place, Some(c), m))?;
        builder.push(place, sample)?;
    }
    builder.finish(Where::Line(header_line))
}

/// Reads and validates a tracks Parquet file: the columns of the CSV format by name, numbers
/// as any integer or float type, text as strings or dictionaries, `odor` as bool (or 0/1).
/// Errors name the file, the 1-based row and the column.
pub fn read_tracks_parquet(path: &Path, options: ReadOptions) -> Result<Vec<Track>, TrackError> {
    let origin = path.display().to_string();
    let reader = open_parquet(path)?;
    let schema = reader.schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    let cols = Columns::from_names(&names, &|c, m| TrackError::new(&origin, Where::File, c, m))?;
    let mut builder = TracksBuilder::new(
        &origin,
        options,
        cols.vel.is_some(),
        cols.phase.is_some(),
        cols.odor.is_some(),
    );
    for_each_batch_row(reader, &origin, &mut |place, fields| {
        let sample = cols
            .sample(fields)
            .map_err(|(c, m)| TrackError::new(&origin, place, Some(c), m))?;
        builder.push(place, sample)
    })?;
    builder.finish(Where::File)
}

/// Opens a Parquet file for reading in batches.
fn open_parquet(
    path: &Path,
) -> Result<parquet::arrow::arrow_reader::ParquetRecordBatchReader, TrackError> {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let whole = |m: String| TrackError::new(&path.display().to_string(), Where::File, None, m);
    let file = std::fs::File::open(path).map_err(|e| whole(format!("cannot open: {e}")))?;
    ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.with_batch_size(1 << 14).build())
        .map_err(|e| whole(format!("not a readable Parquet file: {e}")))
}

/// Calls `f` with every row of `reader`, and where it is (the 1-based row).
fn for_each_batch_row(
    reader: parquet::arrow::arrow_reader::ParquetRecordBatchReader,
    origin: &str,
    f: &mut dyn FnMut(Where, &BatchRow<'_>) -> Result<(), TrackError>,
) -> Result<(), TrackError> {
    let mut first_row = 1u64;
    for batch in reader {
        let batch = batch.map_err(|e| {
            TrackError::new(
                origin,
                Where::File,
                None,
                format!("cannot read row {first_row} on: {e}"),
            )
        })?;
        for row in 0..batch.num_rows() {
            f(
                Where::Row(first_row + row as u64),
                &BatchRow { batch: &batch, row },
            )?;
        }
        first_row += batch.num_rows() as u64;
    }
    Ok(())
}

/// Calls `f` with every row of the Parquet file at `path`, giving the values of `columns` (by
/// their position in `columns`); a missing column is an error naming it.
pub(crate) fn for_each_parquet_row(
    path: &Path,
    columns: &[&str],
    f: &mut dyn FnMut(Where, &ParquetRow<'_, '_>) -> Result<(), TrackError>,
) -> Result<(), TrackError> {
    let origin = path.display().to_string();
    let reader = open_parquet(path)?;
    let schema = reader.schema();
    let names: Vec<&str> = schema.fields().iter().map(|g| g.name().as_str()).collect();
    let index: Vec<usize> = columns
        .iter()
        .map(|&c| {
            names.iter().position(|&n| n == c).ok_or_else(|| {
                TrackError::new(
                    &origin,
                    Where::File,
                    Some(c),
                    format!(
                        "required column is missing (the file has: {})",
                        names.join(",")
                    ),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    for_each_batch_row(reader, &origin, &mut |place, row| {
        f(
            place,
            &ParquetRow {
                row,
                index: &index,
                columns,
                place,
                origin: &origin,
            },
        )
    })
}

/// One row of a Parquet file, its values looked up by the position of their column in the
/// list the reader asked for; errors are located (file, row, column).
pub(crate) struct ParquetRow<'r, 'a> {
    row: &'r BatchRow<'a>,
    index: &'r [usize],
    columns: &'r [&'r str],
    place: Where,
    origin: &'r str,
}

impl<'a> ParquetRow<'_, 'a> {
    fn located(&self, k: usize, m: String) -> TrackError {
        TrackError::new(self.origin, self.place, Some(self.columns[k]), m)
    }

    /// Column `k` as an identifier.
    pub(crate) fn id(&self, k: usize) -> Result<Cow<'a, str>, TrackError> {
        self.row.id(self.index[k]).map_err(|m| self.located(k, m))
    }

    /// Column `k` as a finite number.
    pub(crate) fn number(&self, k: usize) -> Result<f64, TrackError> {
        self.row
            .number(self.index[k])
            .map_err(|m| self.located(k, m))
    }

    /// Column `k` as text.
    pub(crate) fn text(&self, k: usize) -> Result<&'a str, TrackError> {
        self.row.text(self.index[k]).map_err(|m| self.located(k, m))
    }
}

/// The tracks table: one row per sample. Written by `simulate`, read by `segment`, `eer`, `fit`.
pub static TRACKS: Schema = Schema {
    name: "tracks",
    doc: "One row per sample of a flight, flights in order and each in time order. `vx,vy,vz`, \
          `phase`, `odor` and `condition` appear when every flight has them (simulated flights \
          have all but `condition`, which `flights` and the scenario say).",
    columns: &[
        Column {
            name: "flight",
            kind: Kind::Id,
            unit: "",
            doc: "flight identifier (the flight's index for simulated flights)",
        },
        Column {
            name: "t",
            kind: Kind::Float(Digits::Shortest),
            unit: "s",
            doc: "time since release (tick × dt, exact)",
        },
        Column {
            name: "x",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m",
            doc: "downwind position, source-centred frame",
        },
        Column {
            name: "y",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m",
            doc: "crosswind position",
        },
        Column {
            name: "z",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m",
            doc: "vertical position",
        },
        Column {
            name: "vx",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m/s",
            doc: "velocity along x",
        },
        Column {
            name: "vy",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m/s",
            doc: "velocity along y",
        },
        Column {
            name: "vz",
            kind: Kind::Float(Digits::Fixed(6)),
            unit: "m/s",
            doc: "velocity along z",
        },
        Column {
            name: "phase",
            kind: Kind::Category,
            unit: "",
            doc: "navigator phase: wait, exploit (surge) or explore (cast)",
        },
        Column {
            name: "odor",
            kind: Kind::Bool,
            unit: "",
            doc: "thresholded odor detection of that tick",
        },
        CONDITION_COLUMN,
    ],
};

/// The names of the phases in files, in the order of their codes in [`tracks_table`].
pub const PHASE_NAMES: &[&str] = &["wait", "exploit", "explore"];

fn phase_code(phase: Phase) -> u8 {
    match phase {
        Phase::Wait => 0,
        Phase::Exploit => 1,
        Phase::Explore => 2,
    }
}

/// Where a real column of [`TRACKS`] comes from in a [`Track`].
#[derive(Clone, Copy)]
enum Real {
    Time,
    /// Component k of the position.
    Position(usize),
    /// Component k of the velocity.
    Velocity(usize),
}

/// The tracks as a [`TRACKS`] table: the optional columns that every track has.
pub fn tracks_table<'a>(tracks: impl Iterator<Item = &'a Track> + Clone) -> Table {
    let mut any = false;
    let (mut vel, mut phase, mut odor, mut condition) = (true, true, true, true);
    for t in tracks.clone() {
        any = true;
        vel &= t.vel.is_some();
        phase &= t.phase.is_some();
        odor &= t.odor.is_some();
        condition &= t.condition.is_some();
    }
    let rows: usize = tracks.clone().map(Track::len).sum();
    let ids = flight_ids(tracks.clone(), rows);
    let (vel, phase, odor, condition) = (any && vel, any && phase, any && odor, any && condition);
    // The real columns hold most of the bytes: they are built in parallel, each in a loop
    // of its own over the samples.
    let each: Vec<&Track> = tracks.clone().collect();
    let column = |&(name, real): &(&'static str, Real)| -> (&'static str, Values) {
        let mut v = Vec::with_capacity(rows);
        for t in &each {
            match (real, &t.vel) {
                (Real::Time, _) => v.extend_from_slice(&t.t),
                (Real::Position(k), _) => v.extend(t.pos.iter().map(|p| p[k])),
                (Real::Velocity(k), Some(vel)) => v.extend(vel.iter().map(|u| u[k])),
                (Real::Velocity(_), None) => v.extend(std::iter::repeat_n(0.0, t.len())),
            }
        }
        (name, Values::Float(v))
    };
    let reals = [
        ("t", Real::Time),
        ("x", Real::Position(0)),
        ("y", Real::Position(1)),
        ("z", Real::Position(2)),
        ("vx", Real::Velocity(0)),
        ("vy", Real::Velocity(1)),
        ("vz", Real::Velocity(2)),
    ];
    let reals: Vec<(&str, Values)> = reals[..if vel { 7 } else { 4 }]
        .par_iter()
        .map(column)
        .collect();
    let mut table = Table::new(&TRACKS).with("flight", ids);
    for (name, values) in reals {
        table = table.with(name, values);
    }
    if phase {
        let mut codes = Vec::with_capacity(rows);
        for t in tracks.clone() {
            codes.extend(t.phase.iter().flatten().map(|&p| phase_code(p)));
        }
        table = table.with(
            "phase",
            Values::Category {
                codes,
                levels: PHASE_NAMES,
            },
        );
    }
    if odor {
        let mut flags = Vec::with_capacity(rows);
        for t in tracks.clone() {
            flags.extend(t.odor.iter().flatten().copied());
        }
        table = table.with("odor", Values::Bool(flags));
    }
    if condition {
        let each_sample = tracks.clone().flat_map(|t| {
            std::iter::repeat_n(t.condition.unwrap_or(Condition::Undisturbed), t.len())
        });
        table = table.with("condition", condition_values(each_sample));
    }
    table
}

/// Each sample's flight identifier: integers when every flight's is one.
fn flight_ids<'a>(tracks: impl Iterator<Item = &'a Track> + Clone, rows: usize) -> Values {
    if tracks.clone().all(|t| integer_id(&t.flight).is_some()) {
        let mut v = Vec::with_capacity(rows);
        for t in tracks {
            let id = integer_id(&t.flight).unwrap_or_default();
            v.extend(std::iter::repeat_n(id, t.len()));
        }
        Values::Int(v)
    } else {
        let mut v = Vec::with_capacity(rows);
        for t in tracks {
            v.extend(std::iter::repeat_n(Some(t.flight.clone()), t.len()));
        }
        Values::Text(v)
    }
}

/// Writes tracks as one [`TRACKS`] table in `format`.
pub fn write_tracks(
    format: Format,
    w: &mut (dyn Write + Send),
    tracks: &[Track],
) -> io::Result<()> {
    tracks_table(tracks.iter()).write(format, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<Track>, TrackError> {
        parse_tracks_csv(text.as_bytes(), "in.csv", ReadOptions::default())
    }

    fn rows(flight: &str, n: usize) -> String {
        (0..n)
            .map(|i| format!("{flight},{},{},0,0\n", i as f64 * 0.5, 2.0 - i as f64 * 0.1))
            .collect()
    }

    #[test]
    fn reads_required_columns_and_groups_interleaved_flights() {
        let mut text = String::from("flight,t,x,y,z\n");
        text += &rows("a", 5);
        text += &rows("b", 6);
        text += "a,9,0,0,0\n";
        let tracks = parse(&text).unwrap();
        assert_eq!(tracks.len(), 2);
        assert_eq!(tracks[0].flight, "a");
        assert_eq!(tracks[0].len(), 6);
        assert_eq!(tracks[0].pos[1], [1.9, 0.0, 0.0]);
        assert_eq!(tracks[1].len(), 6);
        assert!(tracks[0].phase.is_none() && tracks[0].vel.is_none());
        assert_eq!(tracks[0].median_dt(), 0.5);
    }

    #[test]
    fn round_trips_every_optional_column() {
        let track = Track {
            flight: "7".into(),
            condition: Some(Condition::Disturbed),
            t: (0..5).map(|i| i as f64 * 0.25).collect(),
            pos: (0..5).map(|i| [i as f64 * 0.125, -0.5, 0.25]).collect(),
            vel: Some(vec![[0.5, -0.25, 0.0]; 5]),
            phase: Some(vec![
                Phase::Wait,
                Phase::Exploit,
                Phase::Explore,
                Phase::Explore,
                Phase::Exploit,
            ]),
            odor: Some(vec![false, true, false, false, true]),
        };
        let mut out = Vec::new();
        write_tracks(Format::Csv, &mut out, std::slice::from_ref(&track)).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("flight,t,x,y,z,vx,vy,vz,phase,odor,condition\n"));
        assert_eq!(parse(&text).unwrap(), vec![track]);
    }

    #[test]
    fn names_line_and_column_of_bad_values() {
        let cases = [
            ("flight,t,x,y,z\na,0,1,2,oops\n", 2, "z", "is not a number"),
            (
                "flight,t,x,y,z\na,0,1,2,3\na,0,1,2,3\n",
                3,
                "t",
                "does not increase",
            ),
            ("flight,t,x,y,z\na,0,1,NaN,3\n", 2, "y", "not finite"),
            (
                "flight,t,x,y,z,phase\na,0,1,2,3,surge\n",
                2,
                "phase",
                "not a phase",
            ),
            (
                "flight,t,x,y,z,odor\na,0,1,2,3,2\n",
                2,
                "odor",
                "not 0 or 1",
            ),
            (
                "flight,t,x,y,z,condition\na,0,1,2,3,windy\n",
                2,
                "condition",
                "unknown condition",
            ),
            ("flight,t,x,y\na,0,1,2\n", 1, "z", "missing"),
            ("flight,t,x,y,z,x\na,0,1,2,3,4\n", 1, "x", "more than once"),
        ];
        for (text, line, column, words) in cases {
            let e = parse(text).unwrap_err();
            assert_eq!(e.line, Some(line), "{text}: {e}");
            assert_eq!(e.column.as_deref(), Some(column), "{text}: {e}");
            assert!(e.to_string().contains(words), "{text}: {e}");
            assert!(
                e.to_string()
                    .starts_with(&format!("in.csv:{line}: column `{column}`")),
                "{e}"
            );
        }
    }

    #[test]
    fn refuses_short_flights_partial_velocity_and_empty_files() {
        let e = parse(&format!("flight,t,x,y,z\n{}", rows("short", 4))).unwrap_err();
        assert!(e.to_string().contains("has 4 samples; at least 5"), "{e}");
        assert_eq!(e.line, Some(2));
        let e = parse("flight,t,x,y,z,vx\n").unwrap_err();
        assert!(
            e.to_string().contains("vx, vy, vz must appear together"),
            "{e}"
        );
        let e = parse("flight,t,x,y,z\n").unwrap_err();
        assert!(e.to_string().contains("no samples"), "{e}");
    }

    #[test]
    fn enforces_the_gap_limit_and_ignores_comments_and_extra_columns() {
        let text = "# measured\nflight,t,x,y,z,extra\na,0,0,0,0,q\na,0.1,0,0,0,q\na,0.2,0,0,0,q\na,0.3,0,0,0,q\na,1.3,0,0,0,q\n";
        assert_eq!(parse(text).unwrap()[0].len(), 5);
        let options = ReadOptions {
            max_gap_s: Some(0.5),
            ..ReadOptions::default()
        };
        let e = parse_tracks_csv(text.as_bytes(), "in.csv", options).unwrap_err();
        assert_eq!(e.line, Some(7));
        assert!(e.to_string().contains("gap of 1.0000 s"), "{e}");
    }

    #[test]
    fn a_missing_column_names_the_header_line_after_comments() {
        let e = parse("# a comment\n# another\nflight,t,x,y\na,0,1,2\n").unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("z")), "{e}");
        let e = parse("flight,t,x,y").unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (Some(1), Some("z")), "{e}");
    }

    #[test]
    fn a_flight_may_not_change_condition() {
        let text = "flight,t,x,y,z,condition\na,0,0,0,0,disturbed\na,1,0,0,0,undisturbed\n";
        let e = parse(text).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().contains("changes condition"), "{e}");
    }
}
