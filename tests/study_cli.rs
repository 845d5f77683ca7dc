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
    for claim in [
        "- (a) EER falls",
        "- (b) Disturbed flow",
        "- (c) The EE segmentation",
        "- (d) Each modification",
        "- (e) The XY projection",
    ] {
        let line = report
            .lines()
            .find(|l| l.starts_with(claim))
            .unwrap_or_else(|| panic!("no claim `{claim}` in the report"));
        assert!(
            ["supported**", "undecided**"]
                .iter()
                .any(|v| line.contains(v)),
            "{line}"
        );
    }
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
        eer.lines().nth(1),
        Some("condition,distance_m,eer_mean,eer_std,n_flights")
    );
    for f in [
        "eer_truth.csv",
        "flight_eer.csv",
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
