//! `mothnav study` end to end with small sizes: every output is there, every figure is a valid
//! PNG and SVG, the report judges every claim, and bad input writes nothing.

use std::path::Path;

mod common;
use common::mothnav;

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: no PNG signature",
        path.display()
    );
    let img =
        image::load_from_memory_with_format(&bytes, image::ImageFormat::Png).expect("PNG decodes");
    let drawn = img
        .to_rgb8()
        .pixels()
        .filter(|p| p.0 != [255, 255, 255])
        .count();
    assert!(
        img.width() >= 800 && drawn > 1000,
        "{}: {}x{} with {drawn} drawn pixels",
        path.display(),
        img.width(),
        img.height()
    );
}

fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc =
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(
        doc.descendants().any(|n| n.tag_name().name() == "text"),
        "{}: no text",
        path.display()
    );
}

/// The verdict of a claim line `- (x) text — **verdict**. evidence`: one of the four words.
fn verdict_of(line: &str) -> &str {
    let verdict = line
        .split(" — **")
        .nth(1)
        .and_then(|rest| rest.split("**").next())
        .unwrap_or_else(|| panic!("no bold verdict in `{line}`"));
    let allowed = [
        "supported",
        "partly supported",
        "not supported",
        "undecided",
    ];
    assert!(allowed.contains(&verdict), "`{verdict}` in `{line}`");
    verdict
}

/// The number that follows `prefix` in `text`.
fn number_after(text: &str, prefix: &str) -> f64 {
    let rest = &text[text
        .find(prefix)
        .unwrap_or_else(|| panic!("no `{prefix}` in `{text}`"))
        + prefix.len()..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|e| panic!("`{rest}`: {e}"))
}

#[test]
fn small_study_runs_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = mothnav(&[
        "study",
        "--flights",
        "6",
        "--seed",
        "3",
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let mut verdicts = Vec::new();
    for (id, claim) in [
        ('a', "EER falls"),
        ('b', "Disturbed flow"),
        ('c', "The EE segmentation"),
        ('d', "Each modification"),
        ('e', "The XY projection"),
    ] {
        let line = report
            .lines()
            .find(|l| l.starts_with(&format!("- ({id}) {claim}")))
            .unwrap_or_else(|| panic!("no claim ({id}) in the report"));
        let verdict = verdict_of(line);
        // The summary on stdout gives the same verdict.
        let printed = stdout
            .lines()
            .find(|l| l.starts_with(&format!("({id}) {claim}")))
            .unwrap_or_else(|| panic!("no claim ({id}) on stdout: {stdout}"));
        assert!(
            printed.ends_with(&format!(": {verdict}")),
            "{printed} vs {line}"
        );
        verdicts.push((id, verdict, line.to_string()));
    }
    // Claim (c): the accuracy in its evidence decides it (≥ 84.46 − 5 % supported, ≥ 70 % partly).
    let (_, verdict, line) = &verdicts[2];
    let pct = number_after(line, "pooled per-sample accuracy ");
    let want = if pct >= 84.46 - 5.0 {
        "supported"
    } else if pct >= 70.0 {
        "partly supported"
    } else {
        "not supported"
    };
    assert_eq!(*verdict, want, "{line}");
    // Claims (d) and (e) follow from the R² means of table1.csv and table2.csv.
    let r2 = |file: &str, config: &str| -> f64 {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        let row = text
            .lines()
            .find(|l| l.starts_with(&format!("{config},")))
            .unwrap_or_else(|| panic!("{file} has no row {config}"));
        row.rsplit(',').nth(1).unwrap().parse().unwrap()
    };
    let t1: Vec<f64> = [
        "mothpy-3d",
        "3d+noise",
        "3d+acceleration",
        "3d+acceleration+noise",
    ]
    .iter()
    .map(|c| r2("table1.csv", c))
    .collect();
    let increasing = t1.windows(2).all(|w| w[0] < w[1]);
    let ends = t1[3] >= t1[0].max(t1[1]).max(t1[2]) && t1[0] <= t1[1].min(t1[2]).min(t1[3]);
    let want = if increasing {
        "supported"
    } else if ends {
        "partly supported"
    } else {
        "not supported"
    };
    assert_eq!(verdicts[3].1, want, "{t1:?}: {}", verdicts[3].2);
    let (xy, xz, yz) = (
        r2("table2.csv", "mothpy-2d-xy"),
        r2("table2.csv", "mothpy-2d-xz"),
        r2("table2.csv", "mothpy-2d-yz"),
    );
    let want = ["not supported", "partly supported", "supported"]
        [usize::from(xy > xz) + usize::from(xy > yz)];
    assert_eq!(verdicts[4].1, want, "{xy} {xz} {yz}: {}", verdicts[4].2);
    // Every linked figure exists in both formats and is valid.
    let mut linked = 0;
    for name in report
        .split("](figures/")
        .skip(1)
        .filter_map(|s| s.split(".png)").next())
        .filter(|s| !s.contains(')'))
    {
        check_png(&out.join(format!("figures/{name}.png")));
        check_svg(&out.join(format!("figures/{name}.svg")));
        linked += 1;
    }
    assert_eq!(linked, 11, "figures linked from the report");
    assert_eq!(
        std::fs::read_dir(out.join("figures")).unwrap().count(),
        22,
        "every figure is linked"
    );

    let eer = std::fs::read_to_string(out.join("eer.csv")).unwrap();
    assert_eq!(
        eer.lines().next(),
        Some("condition,distance_m,eer_mean,eer_std,n_flights")
    );
    // The EER tables are over the flights that reached the source, which at 6 flights per
    // condition may be none: a header and no rows.
    for f in ["eer_truth.csv", "flight_eer.csv"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(!text.is_empty() && !text.starts_with('#'), "{f}: no header");
    }
    for f in [
        "segmentation.csv",
        "fit.csv",
        "table1.csv",
        "table2.csv",
        "anderson_darling.csv",
        "pca.csv",
        "compete.csv",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(text.lines().count() >= 2, "{f} is empty");
    }
    // Every flight in its own plume realisation, stated per condition.
    for condition in ["undisturbed", "disturbed"] {
        let line = format!("- {condition}: plume realisations: 6 (6 flights)");
        assert!(report.contains(&line), "no `{line}` in the report");
    }
    let shape = std::fs::read_to_string(out.join("flight_shape.csv")).unwrap();
    let mut rows = shape.lines();
    assert_eq!(
        rows.next(),
        Some(
            "condition,flights,duration_median_s,ground_speed_median_m_s,straightness_median,crosswind_range_median_m,vertical_range_median_m,casts_median,position_share_x,position_share_y,position_share_z"
        )
    );
    let conditions: Vec<&str> = rows.filter_map(|l| l.split(',').next()).collect();
    assert_eq!(conditions, ["undisturbed", "disturbed"]);
    // Six flights per condition: every one that reached the source (the report's Flights table
    // says how many) has a per-flight EER row, and no other does.
    let flights = std::fs::read_to_string(out.join("flight_eer.csv")).unwrap();
    for condition in ["undisturbed", "disturbed"] {
        let reached: usize = report
            .lines()
            .find_map(|l| l.strip_prefix(&format!("| {condition} | 6 | ")))
            .and_then(|rest| rest.split_whitespace().next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("the Flights table has a {condition} row of 6 flights"));
        assert!(reached <= 6);
        let rows = flights
            .lines()
            .filter(|l| l.starts_with(&format!("{condition},")))
            .count();
        assert_eq!(rows, reached, "{condition}");
    }
}

#[test]
fn a_bad_measured_file_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let measured = dir.path().join("measured.csv");
    std::fs::write(&measured, "flight,t,x,y,z\nm,0,2,0,0\nm,0.1,1.9,0,oops\n").unwrap();
    let out = dir.path().join("study");
    let o = mothnav(&[
        "study",
        "--flights",
        "2",
        "--quick",
        "--measured",
        measured.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("measured.csv:3: column `z`"), "{err}");
    assert!(!out.join("report.md").exists());
}

#[test]
fn a_measured_flight_with_a_gap_is_refused_as_fit_refuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let measured = dir.path().join("measured.csv");
    // 0.1 s steps, then a 0.6 s gap (line 7) above the default 0.5 s limit of `fit --max-gap`.
    let rows: String = [0.0, 0.1, 0.2, 0.3, 0.4, 1.0, 1.1]
        .iter()
        .map(|t| format!("m,{t},{},0,0\n", 2.0 - 0.3 * t))
        .collect();
    std::fs::write(&measured, format!("flight,t,x,y,z\n{rows}")).unwrap();
    let out = dir.path().join("study");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "study",
            "--flights",
            "2",
            "--quick",
            "--measured",
            measured.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        mothnav(&args)
    };
    let o = run(&[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("measured.csv:7") && err.contains("0.5"),
        "{err}"
    );
    assert!(!out.join("report.md").exists());
    let o = run(&["--max-gap", "0"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--max-gap"), "{err}");
}
