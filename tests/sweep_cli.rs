//! `mothnav sweep` end to end: plan, run in any order and in several processes, kill and resume,
//! refuse incomplete merges, and run what a Slurm job array would run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{mothnav, stderr};

/// Two turbulence intensities × two strategies × 12 flights in shards of 4 (three per cell),
/// short flights.
const SPEC: &str = r#"seed = 5
flights = 12
shard_flights = 4
strategies = ["liberzon", "benelli"]

[base]
puffs.warmup = 9.0
flight.time_limit = 3.0
flight.flights_per_plume = 2

[grid]
"wind.turbulence_intensity" = [0.03, 0.1]
"#;

fn path(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// Writes `spec` and plans it into `root/name`; returns the sweep directory.
fn plan(root: &Path, name: &str, spec: &str) -> PathBuf {
    let spec_path = root.join(format!("{name}.toml"));
    std::fs::write(&spec_path, spec).unwrap();
    let dir = root.join(name);
    let o = mothnav(&["sweep", "plan", path(&spec_path), "--out", path(&dir)]);
    assert!(o.status.success(), "{}", stderr(&o));
    dir
}

fn run(args: &[&str]) {
    let o = mothnav(args);
    assert!(o.status.success(), "{:?}: {}", args, stderr(&o));
}

/// Merges `dir` into `dir/../<name>-merged` and returns the output directory.
fn merge(dir: &Path) -> PathBuf {
    let out = dir.with_extension("merged");
    run(&["sweep", "merge", path(dir), "--out", path(&out)]);
    out
}

/// Every file of a merge output, by relative name.
fn files(out: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut all = BTreeMap::new();
    for name in [
        "flights.parquet",
        "cells.csv",
        "figures/success.svg",
        "figures/success.png",
    ] {
        all.insert(name.to_string(), std::fs::read(out.join(name)).unwrap());
    }
    all
}

fn shard_count(dir: &Path) -> usize {
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    plan["shards"].as_array().unwrap().len()
}

/// The merged flights table as rows of (column name → cell text).
fn flight_rows(out: &Path) -> Vec<BTreeMap<String, String>> {
    use arrow_array::Array;
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, Int64Type};
    use arrow_schema::DataType;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let file = std::fs::File::open(out.join("flights.parquet")).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut rows = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        for r in 0..batch.num_rows() {
            let mut row = BTreeMap::new();
            for (field, col) in batch.schema().fields().iter().zip(batch.columns()) {
                let text = if col.is_null(r) {
                    String::new()
                } else {
                    match field.data_type() {
                        DataType::Int64 => col.as_primitive::<Int64Type>().value(r).to_string(),
                        DataType::Float64 => col.as_primitive::<Float64Type>().value(r).to_string(),
                        _ => col.as_string::<i32>().value(r).to_string(),
                    }
                };
                row.insert(field.name().clone(), text);
            }
            rows.push(row);
        }
    }
    rows
}

/// Parses `cells.csv` into rows of (column → text), checking the header.
fn cells(out: &Path) -> Vec<BTreeMap<String, String>> {
    let mut reader = csv::Reader::from_path(out.join("cells.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "wind.turbulence_intensity",
            "condition",
            "strategy",
            "flights",
            "success_pct",
            "ci_low",
            "ci_high",
            "duration_median_s",
            "relative_time_median"
        ]
    );
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn plan_run_all_merge_gives_one_row_per_flight_and_consistent_cells() {
    let root = tempfile::tempdir().unwrap();
    let dir = plan(root.path(), "sweep", SPEC);
    assert_eq!(shard_count(&dir), 12, "4 cells × 3 shards of 4 flights");
    assert_eq!(
        std::fs::read_to_string(dir.join("spec.toml")).unwrap(),
        SPEC
    );
    run(&["sweep", "run", path(&dir), "--all"]);
    let out = merge(&dir);

    let flights = flight_rows(&out);
    assert_eq!(flights.len(), 48);
    let cells = cells(&out);
    assert_eq!(cells.len(), 4);
    for (i, cell) in cells.iter().enumerate() {
        // Recount the cell from the flights table.
        let of_cell: Vec<&BTreeMap<String, String>> = flights
            .iter()
            .filter(|f| f["cell"] == i.to_string())
            .collect();
        assert_eq!(of_cell.len(), 12);
        let mut indices: Vec<usize> = of_cell
            .iter()
            .map(|f| f["flight"].parse().unwrap())
            .collect();
        indices.sort();
        assert_eq!(indices, (0..12).collect::<Vec<_>>(), "each flight once");
        for f in &of_cell {
            assert_eq!(
                f["wind.turbulence_intensity"],
                cell["wind.turbulence_intensity"]
            );
            assert_eq!(
                (&f["condition"], &f["strategy"]),
                (&cell["condition"], &cell["strategy"])
            );
        }
        let reached = of_cell.iter().filter(|f| f["outcome"] == "source").count();
        assert_eq!(cell["flights"], "12");
        let pct = 100.0 * reached as f64 / 12.0;
        assert_eq!(cell["success_pct"], format!("{pct:.2}"));
        let (lo, hi): (f64, f64) = (
            cell["ci_low"].parse().unwrap(),
            cell["ci_high"].parse().unwrap(),
        );
        assert!(lo <= pct && pct <= hi, "{cell:?}");
        assert_eq!(cell["duration_median_s"].is_empty(), reached == 0);
    }
    // Cell order: turbulence intensity, then strategy (one condition).
    let order: Vec<(String, String)> = cells
        .iter()
        .map(|c| {
            (
                c["wind.turbulence_intensity"].clone(),
                c["strategy"].clone(),
            )
        })
        .collect();
    let expected = [
        ("0.03", "liberzon"),
        ("0.03", "benelli"),
        ("0.1", "liberzon"),
        ("0.1", "benelli"),
    ];
    assert_eq!(order, expected.map(|(a, b)| (a.to_string(), b.to_string())));
    let status = mothnav(&["sweep", "status", path(&dir)]);
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(
        text.starts_with("12 of 12 shards done (48 of 48 flights, 100.0 %)"),
        "{text}"
    );
}

#[test]
fn a_cell_flies_the_same_flights_as_simulate_with_its_seed_and_scenario() {
    // An independent path to the same flights: `mothnav simulate` with the cell's scenario
    // and seed from plan.json.
    let root = tempfile::tempdir().unwrap();
    let spec = "seed = 11\nflights = 6\nshard_flights = 2\nstrategies = [\"benelli\"]\n\
                conditions = [\"disturbed\"]\n[base]\npuffs.warmup = 9.0\n\
                flight.time_limit = 4.0\nflight.flights_per_plume = 1\n";
    let dir = plan(root.path(), "sweep", spec);
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    let seed = plan["shards"][0]["seed"].as_u64().unwrap().to_string();
    let config = root.path().join("base.toml");
    std::fs::write(&config, plan["base_scenario"].as_str().unwrap()).unwrap();
    let sim = root.path().join("sim");
    run(&[
        "simulate",
        "--condition",
        "disturbed",
        "--strategy",
        "benelli",
        "--flights",
        "6",
        "--seed",
        &seed,
        "--config",
        path(&config),
        "--out",
        path(&sim),
    ]);
    // Shards in reverse, one at a time.
    for k in (0..3).rev() {
        run(&["sweep", "run", path(&dir), "--shard", &k.to_string()]);
    }
    let flights = flight_rows(&merge(&dir));
    let simulated = std::fs::read_to_string(sim.join("flights.csv")).unwrap();
    let mut n = 0;
    for (line, f) in simulated.lines().skip(1).zip(&flights) {
        let cols: Vec<&str> = line.split(',').collect();
        assert_eq!(cols[0], f["flight"]);
        assert_eq!(cols[1], f["outcome"]);
        let duration: f64 = f["duration_s"].parse().unwrap();
        // simulate prints the duration as its shortest round-trip decimal: the same f64.
        assert_eq!(cols[2].parse::<f64>().unwrap(), duration);
        n += 1;
    }
    assert_eq!((n, flights.len()), (6, 6));
}

#[test]
fn shards_in_reverse_order_in_two_parallel_processes_merge_to_the_same_bytes() {
    let root = tempfile::tempdir().unwrap();
    let reference = plan(root.path(), "all", SPEC);
    run(&["sweep", "run", path(&reference), "--all"]);
    let expected = files(&merge(&reference));

    let dir = plan(root.path(), "split", SPEC);
    let n = shard_count(&dir);
    let ids = |parity: usize| {
        (0..n)
            .rev()
            .filter(|k| k % 2 == parity)
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let spawn = |parity: usize, threads: &str| {
        Command::new(env!("CARGO_BIN_EXE_mothnav"))
            .args(["sweep", "run", path(&dir), "--shards", &ids(parity)])
            .env("RAYON_NUM_THREADS", threads)
            .output()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| spawn(0, "1"));
        let b = s.spawn(|| spawn(1, "2"));
        (a.join().unwrap().unwrap(), b.join().unwrap().unwrap())
    });
    assert!(
        a.status.success() && b.status.success(),
        "{}{}",
        stderr(&a),
        stderr(&b)
    );
    assert_eq!(files(&merge(&dir)), expected);
}

#[test]
fn a_killed_run_resumes_to_the_same_merge() {
    let root = tempfile::tempdir().unwrap();
    // Enough work that the kill lands mid-run: 8 shards, one thread.
    let spec = SPEC
        .replace("flights = 12", "flights = 16")
        .replace("time_limit = 3.0", "time_limit = 6.0");
    let reference = plan(root.path(), "clean", &spec);
    run(&["sweep", "run", path(&reference), "--all"]);
    let expected = files(&merge(&reference));

    let dir = plan(root.path(), "killed", &spec);
    let mut child = Command::new(env!("CARGO_BIN_EXE_mothnav"))
        .args(["sweep", "run", path(&dir), "--all"])
        .env("RAYON_NUM_THREADS", "1")
        .spawn()
        .unwrap();
    // Kill (SIGKILL) as soon as the first shard is done.
    let shards = dir.join("shards");
    let start = std::time::Instant::now();
    loop {
        let done = std::fs::read_dir(&shards)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".done"));
        if done || start.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let exit = child.wait().unwrap();
    assert!(
        !exit.success(),
        "the run finished before it could be killed"
    );
    // Part done, the rest missing or failed; a merge now is refused.
    let status = mothnav(&["sweep", "status", path(&dir)]);
    let text = String::from_utf8_lossy(&status.stdout).into_owned();
    assert!(!text.starts_with("16 of 16"), "{text}");
    let early = mothnav(&[
        "sweep",
        "merge",
        path(&dir),
        "--out",
        path(&root.path().join("early")),
    ]);
    assert!(!early.status.success());
    assert!(!root.path().join("early").join("cells.csv").exists());

    run(&["sweep", "run", path(&dir), "--all"]);
    assert_eq!(files(&merge(&dir)), expected);
}

#[test]
fn merge_with_a_shard_missing_is_refused_naming_it() {
    let root = tempfile::tempdir().unwrap();
    let spec = SPEC.replace("flights = 12", "flights = 4");
    let dir = plan(root.path(), "sweep", &spec);
    assert_eq!(shard_count(&dir), 4);
    run(&["sweep", "run", path(&dir), "--shards", "0,1,3"]);
    let out = root.path().join("out");
    let o = mothnav(&["sweep", "merge", path(&dir), "--out", path(&out)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("1 of 4 shards are not done: missing 2"), "{e}");
    assert!(!out.join("flights.parquet").exists() && !out.join("cells.csv").exists());
    // A staging file left by a dead process, and a table without its done marker: failed.
    let leftover = dir.join("shards").join("2.parquet.tmp-elsewhere-1");
    std::fs::write(&leftover, b"partial").unwrap();
    std::fs::remove_file(dir.join("shards").join("1.done")).unwrap();
    let status = mothnav(&["sweep", "status", path(&dir)]);
    let text = String::from_utf8_lossy(&status.stdout).into_owned();
    assert!(
        text.starts_with("2 of 4 shards done (8 of 16 flights, 50.0 %)"),
        "{text}"
    );
    assert!(
        text.contains("failed: 1: stopped before its done marker"),
        "{text}"
    );
    assert!(
        text.contains(
            "failed: 2: stopped before finishing (staging file of process 1 on elsewhere"
        ),
        "{text}"
    );
}

#[test]
fn the_slurm_array_tasks_run_locally_merge_like_run_all() {
    let root = tempfile::tempdir().unwrap();
    let reference = plan(root.path(), "all", SPEC);
    run(&["sweep", "run", path(&reference), "--all"]);
    let expected = files(&merge(&reference));

    let dir = plan(root.path(), "slurm", SPEC);
    run(&[
        "sweep",
        "slurm",
        path(&dir),
        "--partition",
        "short",
        "--time",
        "0:30:00",
        "--cpus",
        "2",
    ]);
    let script = std::fs::read_to_string(dir.join("sweep.sbatch")).unwrap();
    assert!(script.starts_with("#!/bin/bash\n"), "{script}");
    assert!(
        script.contains("#SBATCH --partition=short\n#")
            || script.contains("#SBATCH --partition=short\n")
    );
    assert!(
        script.contains("#SBATCH --time=0:30:00\n")
            && script.contains("#SBATCH --cpus-per-task=2\n")
    );
    let array = script
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .expect("an --array line");
    let (first, last) = array.split_once('-').unwrap();
    let tasks: Vec<usize> = (first.parse().unwrap()..=last.parse().unwrap()).collect();
    assert_eq!(tasks.len(), shard_count(&dir));
    // What Slurm runs for each task: the script, with the task's id in the environment.
    for task in tasks.iter().rev() {
        let o = Command::new("bash")
            .arg(dir.join("sweep.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env("SLURM_CPUS_PER_TASK", "2")
            .output()
            .unwrap();
        assert!(o.status.success(), "task {task}: {}", stderr(&o));
    }
    assert_eq!(files(&merge(&dir)), expected);
}

#[test]
fn a_bad_spec_is_refused_with_file_line_and_key_and_nothing_written() {
    let root = tempfile::tempdir().unwrap();
    let spec_path = root.path().join("bad.toml");
    let dir = root.path().join("sweep");
    std::fs::write(
        &spec_path,
        SPEC.replace("\"wind.turbulence_intensity\"", "\"wind.turbulance\""),
    )
    .unwrap();
    let o = mothnav(&["sweep", "plan", path(&spec_path), "--out", path(&dir)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:12:1: unknown scenario key `wind.turbulance`"),
        "{e}"
    );
    assert!(!dir.join("plan.json").exists());
    // An invalid value in one cell names the cell and the key.
    std::fs::write(&spec_path, SPEC.replace("[0.03, 0.1]", "[0.03, 5.0]")).unwrap();
    let e = stderr(&mothnav(&[
        "sweep",
        "plan",
        path(&spec_path),
        "--out",
        path(&dir),
    ]));
    assert!(
        e.contains("cell 2 (") && e.contains("wind.turbulence_intensity"),
        "{e}"
    );
    assert!(!dir.join("plan.json").exists());
    // Another plan into a planned directory is refused.
    let planned = plan(root.path(), "planned", SPEC);
    std::fs::write(&spec_path, SPEC.replace("seed = 5", "seed = 6")).unwrap();
    let e = stderr(&mothnav(&[
        "sweep",
        "plan",
        path(&spec_path),
        "--out",
        path(&planned),
    ]));
    assert!(e.contains("already holds a different sweep plan"), "{e}");
}
