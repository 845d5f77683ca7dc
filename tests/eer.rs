//! `mothnav eer` on hand-made files: the CSV equals hand-computed EER values, and bad input is
//! refused with a located error and no output.

use std::path::Path;

mod common;
use common::mothnav;

/// Flight `a` (undisturbed) and `b` (disturbed) along the x axis, 0.1 s apart.
const TRACKS: &str = "flight,t,x,y,z,condition
a,0.0,0.10,0,0,undisturbed
a,0.1,0.12,0,0,undisturbed
a,0.2,0.15,0,0,undisturbed
a,0.3,0.20,0,0,undisturbed
a,0.4,0,0.21,0,undisturbed
a,0.5,0,0,0.30,undisturbed
a,0.6,0.35,0,0,undisturbed
b,0.0,0.19,0,0,disturbed
b,0.1,0.20,0,0,disturbed
b,0.2,0.22,0,0,disturbed
b,0.3,0.50,0,0,disturbed
b,0.4,0.60,0,0,disturbed
";

const LABELS: &str = "flight,t,phase
a,0.0,explore
a,0.1,exploit
a,0.2,explore
a,0.3,wait
a,0.4,exploit
a,0.5,explore
a,0.6,explore
b,0.0,exploit
b,0.1,exploit
b,0.2,explore
b,0.3,explore
b,0.4,exploit
";

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn rows(csv: &str) -> Vec<(String, f64, f64, f64, usize)> {
    csv.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_string(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn eer_csv_equals_hand_computed_values() {
    let dir = tempfile::tempdir().unwrap();
    let tracks = write(dir.path(), "tracks.csv", TRACKS);
    let labels = write(dir.path(), "labels.csv", LABELS);
    let out = dir.path().join("out");
    let o = mothnav(&[
        "eer",
        &labels,
        &tracks,
        "--step",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("eer.csv")).unwrap();
    // Plain CSV: the header on line 1, no comment lines (the definition is in eer.md).
    assert_eq!(
        text.lines().next(),
        Some("condition,distance_m,eer_mean,eer_std,n_flights")
    );
    assert!(!text.contains('#'), "{text}");
    // By hand, annuli ±0.06 m: flight a — 0.1 m: {0.10 E, 0.12 X, 0.15 E} = 2/3; 0.2 m: {0.15 E,
    // 0.21 X} (the wait sample at 0.20 is left out) = 1/2; 0.3 m: {0.30 E, 0.35 E} = 1; 0.4 m:
    // {0.35 E} = 1. Flight b — 0.2 m: {0.19 X, 0.20 X, 0.22 E} = 1/3; 0.5 m: {0.50 E} = 1;
    // 0.6 m: {0.60 X} = 0. One flight per condition, so every std is 0.
    let want = [
        ("undisturbed", 0.1, 2.0 / 3.0),
        ("undisturbed", 0.2, 0.5),
        ("undisturbed", 0.3, 1.0),
        ("undisturbed", 0.4, 1.0),
        ("disturbed", 0.2, 1.0 / 3.0),
        ("disturbed", 0.5, 1.0),
        ("disturbed", 0.6, 0.0),
    ];
    let got = rows(&text);
    assert_eq!(got.len(), want.len(), "{text}");
    for ((c, d, m, s, n), (wc, wd, wm)) in got.iter().zip(want) {
        assert_eq!((c.as_str(), *n), (wc, 1));
        assert!(
            (d - wd).abs() < 1e-9 && (m - wm).abs() < 1e-6 && *s == 0.0,
            "{c} {d} {m}"
        );
    }
    for f in [
        "flight_eer.csv",
        "eer.md",
        "figures/eer_vs_distance.png",
        "figures/eer_histogram.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("EER(d) = share"),
        "the definition is printed"
    );
}

#[test]
fn one_file_with_phases_and_the_condition_flag() {
    let dir = tempfile::tempdir().unwrap();
    // The tracks of flight a with its labels as a phase column and no condition column.
    let mut text = String::from("flight,t,x,y,z,phase\n");
    for (t, l) in TRACKS.lines().skip(1).zip(LABELS.lines().skip(1)).take(7) {
        let f: Vec<&str> = t.split(',').collect();
        text += &format!(
            "{},{},{},{},{},{}\n",
            f[0],
            f[1],
            f[2],
            f[3],
            f[4],
            l.rsplit(',').next().unwrap()
        );
    }
    let both = write(dir.path(), "both.csv", &text);
    let out = dir.path().join("out");
    let o = mothnav(&["eer", &both, "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--condition"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.join("eer.csv").exists());

    let o = mothnav(&[
        "eer",
        &both,
        "--condition",
        "disturbed",
        "--step",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let got = rows(&std::fs::read_to_string(out.join("eer.csv")).unwrap());
    assert_eq!(got[0].0, "disturbed");
    assert!((got[0].2 - 2.0 / 3.0).abs() < 1e-6 && (got[1].2 - 0.5).abs() < 1e-6);
}

#[test]
fn a_label_without_a_tracked_sample_is_a_located_error_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let tracks = write(dir.path(), "tracks.csv", TRACKS);
    let bad = LABELS.replace("b,0.2,explore", "b,0.25,explore");
    let labels = write(dir.path(), "labels.csv", &bad);
    let out = dir.path().join("out");
    let o = mothnav(&["eer", &labels, &tracks, "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("labels.csv:11: column `t`") && err.contains("t = 0.25"),
        "{err}"
    );
    assert!(!out.join("eer.csv").exists());

    let labels = write(
        dir.path(),
        "labels2.csv",
        &LABELS.replace("a,0.1,exploit", "a,0.1,surge"),
    );
    let o = mothnav(&["eer", &labels, &tracks, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("labels2.csv:3: column `phase`"),
        "{err}"
    );

    let o = mothnav(&[
        "eer",
        &labels,
        &tracks,
        "--step",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--step"));
}
