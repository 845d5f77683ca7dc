//! Output formats and output safety end to end: Parquet and CSV carry the same rows, `.braidz`
//! archives read like the CSV they were made from, an interrupted or absurd run writes nothing.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{mothnav, stderr, write_config};

/// Short flights in small plume groups so the tests run quickly.
fn short_config(dir: &Path) -> String {
    write_config(
        dir,
        "[puffs]\nwarmup = 5.0\n\n[flight]\ntime_limit = 4.0\nflights_per_plume = 2\n",
    )
}

fn simulate(dir: &Path, name: &str, format: &str) -> PathBuf {
    let config = short_config(dir);
    let out = dir.join(name);
    let o = mothnav(&[
        "simulate",
        "--condition",
        "undisturbed",
        "--flights",
        "5",
        "--seed",
        "4",
        "--config",
        &config,
        "--format",
        format,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

/// Every entry of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn parquet_tracks_hold_the_rows_of_the_csv_tracks() {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, Int64Type};
    let dir = tempfile::tempdir().unwrap();
    let csv_dir = simulate(dir.path(), "csv", "csv");
    let pq_dir = simulate(dir.path(), "pq", "parquet");
    assert_eq!(
        entries(&pq_dir),
        ["flights.parquet", "scenario.toml", "tracks.parquet"]
    );
    // The CSV, parsed by the csv crate (an independent reader).
    let mut reader = csv::Reader::from_path(csv_dir.join("tracks.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    // The Parquet file, read by the parquet crate.
    let file = std::fs::File::open(pq_dir.join("tracks.parquet")).unwrap();
    let batches: Vec<_> =
        parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
            .unwrap()
            .build()
            .unwrap()
            .map(Result::unwrap)
            .collect();
    let schema = batches[0].schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(names, header);
    let types: Vec<String> = schema
        .fields()
        .iter()
        .map(|f| f.data_type().to_string())
        .collect();
    assert_eq!(types[0], "Int64");
    assert_eq!(types[1], "Float64");
    assert!(types[8].starts_with("Dictionary"), "{}", types[8]);
    assert_eq!(types[9], "Boolean");
    let mut k = 0;
    for b in &batches {
        let flight = b.column(0).as_primitive::<Int64Type>();
        let t = b.column(1).as_primitive::<Float64Type>();
        let x = b.column(2).as_primitive::<Float64Type>();
        let odor = b.column(9).as_boolean();
        for i in 0..b.num_rows() {
            let row = &rows[k];
            assert_eq!(flight.value(i).to_string(), row[0]);
            // Times are exact in the CSV, positions to 1 µm.
            assert_eq!(t.value(i), row[1].parse::<f64>().unwrap());
            assert!((x.value(i) - row[2].parse::<f64>().unwrap()).abs() <= 5e-7);
            assert_eq!(odor.value(i), &row[9] == "1");
            k += 1;
        }
    }
    assert_eq!(k, rows.len());

    // The readers take either: the CSV's values (positions rounded to 1 µm) written as Parquet
    // segment into exactly the CSV's labels. (The simulated Parquet itself holds the unrounded
    // positions, and a flight whose best segmentation is a near-tie, scores ~1e-16, may then
    // flip.)
    let csv_tracks = mothnav_harness::tracks::read_tracks_csv(&csv_dir.join("tracks.csv")).unwrap();
    let same_values = dir.path().join("same_values.parquet");
    let mut file = std::fs::File::create(&same_values).unwrap();
    mothnav_harness::tracks::tracks_table(csv_tracks.iter())
        .write(mothnav_harness::table::Format::Parquet, &mut file)
        .unwrap();
    drop(file);
    let seg = |input: &Path, out: &str| {
        let o = mothnav(&[
            "segment",
            input.to_str().unwrap(),
            "--out",
            dir.path().join(out).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(dir.path().join(out).join("labels.csv")).unwrap()
    };
    assert_eq!(
        seg(&csv_dir.join("tracks.csv"), "seg_csv"),
        seg(&same_values, "seg_pq")
    );
}

/// A `.braidz` archive of `tracks` (a tracks CSV as `mothnav simulate` writes it): obj_id is
/// the flight, frame the tick, timestamp the time, with Braid's comment line and its extra
/// columns; the gzip member stored in the zip as Braid does.
fn braidz_of(tracks_csv: &str, member: &str, gz: bool) -> Vec<u8> {
    braidz_with(&kalman_csv(tracks_csv), member, gz)
}

/// Braid's `kalman_estimates` CSV text for a tracks CSV.
fn kalman_csv(tracks_csv: &str) -> String {
    let mut text = String::from("# version: 1\nobj_id,frame,timestamp,x,y,z,xvel,yvel,zvel,P00\n");
    let mut reader = csv::Reader::from_reader(tracks_csv.as_bytes());
    for row in reader.records() {
        let r = row.unwrap();
        let tick = (r[1].parse::<f64>().unwrap() * 75.0).round() as u64;
        text += &format!(
            "{},{},{},{},{},{},{},{},{},0.001\n",
            &r[0], tick, &r[1], &r[2], &r[3], &r[4], &r[5], &r[6], &r[7]
        );
    }
    text
}

/// A zip archive with a README and `text` as `member` (gzip-compressed when `gz`).
fn braidz_with(text: &str, member: &str, gz: bool) -> Vec<u8> {
    let body = if gz {
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(text.as_bytes()).unwrap();
        enc.finish().unwrap()
    } else {
        text.as_bytes().to_vec()
    };
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("README.md", stored).unwrap();
    zip.write_all(b"braidz").unwrap();
    zip.start_file(member, stored).unwrap();
    zip.write_all(&body).unwrap();
    zip.finish().unwrap().into_inner()
}

#[test]
fn a_braidz_of_simulated_tracks_segments_like_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    // Tracks at the tracker's 75 Hz (the default dt), so frames are ticks.
    let config = write_config(
        dir.path(),
        "[puffs]\nwarmup = 5.0\n\n[flight]\ntime_limit = 4.0\nflights_per_plume = 2\n",
    );
    let out = dir.path().join("sim");
    let o = mothnav(&[
        "simulate",
        "--condition",
        "undisturbed",
        "--flights",
        "4",
        "--seed",
        "11",
        "--config",
        &config,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tracks = std::fs::read_to_string(out.join("tracks.csv")).unwrap();
    let braidz = dir.path().join("flights.braidz");
    std::fs::write(&braidz, braidz_of(&tracks, "kalman_estimates.csv.gz", true)).unwrap();
    let seg = |input: &Path, name: &str| {
        let o = mothnav(&[
            "segment",
            input.to_str().unwrap(),
            "--out",
            dir.path().join(name).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(dir.path().join(name).join("labels.csv")).unwrap()
    };
    let from_csv = seg(&out.join("tracks.csv"), "a");
    let from_braidz = seg(&braidz, "b");
    assert!(from_csv.lines().count() > 4 * 5);
    assert_eq!(from_csv, from_braidz);
}

#[test]
fn malformed_braidz_archives_are_refused_naming_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let good = "flight,t,x,y,z,vx,vy,vz\n".to_string()
        + &(0..6)
            .map(|i| {
                format!(
                    "1,{},{},0,0,0,0,0\n",
                    i as f64 / 75.0,
                    2.0 - 0.01 * i as f64
                )
            })
            .collect::<String>();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "missing member",
            braidz_of(&good, "data2d_distorted.csv.gz", true),
            "no member `kalman_estimates.csv.gz`",
        ),
        (
            "bad gzip",
            braidz_of(&good, "kalman_estimates.csv.gz", false),
            "cannot decompress",
        ),
        (
            "not a zip",
            b"obj_id,frame\n".to_vec(),
            "not a .braidz (zip) archive",
        ),
    ];
    for (what, bytes, words) in cases {
        let path = dir.path().join("bad.braidz");
        std::fs::write(&path, bytes).unwrap();
        let out = dir.path().join("out");
        let o = mothnav(&[
            "segment",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(!o.status.success(), "{what}");
        let e = stderr(&o);
        assert!(e.contains("bad.braidz") && e.contains(words), "{what}: {e}");
        assert!(!out.exists() || entries(&out).is_empty(), "{what}");
    }
    // A missing column is named with the member and the header line.
    let no_z = kalman_csv(&good).replacen(",z,", ",w,", 1);
    let path = dir.path().join("noz.braidz");
    std::fs::write(&path, braidz_with(&no_z, "kalman_estimates.csv.gz", true)).unwrap();
    let o = mothnav(&["segment", path.to_str().unwrap(), "--out", "unused"]);
    let e = stderr(&o);
    assert!(
        e.contains("noz.braidz:kalman_estimates.csv.gz:2: column `z`: required column is missing"),
        "{e}"
    );
}

#[test]
fn an_absurd_number_of_flights_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = mothnav(&[
        "simulate",
        "--condition",
        "undisturbed",
        "--flights",
        "100000000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--flights 100000000000: at most 1000000000"),
        "{e}"
    );
    assert!(
        !e.contains("panicked") && !e.contains("memory allocation"),
        "{e}"
    );
    assert!(!out.exists() || entries(&out).is_empty());
}

#[test]
fn sigterm_during_a_long_simulate_leaves_nothing_in_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("tracks.csv"), "an older run's tracks\n").unwrap();
    let config = write_config(
        dir.path(),
        "[puffs]\nwarmup = 1.0\n\n[flight]\nflights_per_plume = 1\n",
    );
    let child = Command::new(env!("CARGO_BIN_EXE_mothnav"))
        .args([
            "simulate",
            "--condition",
            "undisturbed",
            "--flights",
            "1000000000",
            "--config",
            &config,
            "--out",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the staged tracks file has grown: the run is writing.
    let staged = out
        .join(format!(".mothnav-staging-{}", child.id()))
        .join("tracks.csv");
    let start = std::time::Instant::now();
    while std::fs::metadata(&staged).map_or(0, |m| m.len()) < 100_000 {
        assert!(
            start.elapsed().as_secs() < 120,
            "the run never started writing"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let output = child.wait_with_output().unwrap();
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("interrupted"),
        "{}",
        stderr(&output)
    );
    // The older tracks are untouched, and neither new nor staged files remain.
    assert_eq!(entries(&out), ["tracks.csv"]);
    assert_eq!(
        std::fs::read_to_string(out.join("tracks.csv")).unwrap(),
        "an older run's tracks\n"
    );
}
