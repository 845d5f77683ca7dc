//! Markdown for the study report: tables and the verdict on each of the paper's claims.
//!
//! Every verdict is computed from numbers in the tables, with the rule stated next to it, and is
//! reported whatever the answer. [`stage_outputs`] stages the study's whole output directory.

use crate::compete;
use crate::condition::Condition;
use crate::condition::{CONDITION_COLUMN, condition_values};
use crate::eer::{self, EerAnalysis};
use crate::fit::configs::Model;
use crate::fit::metrics::Axes;
use crate::fit::tables::{Report, stage_fit_tables};
use crate::output::Staged;
use crate::segment::accuracy::Score;
use crate::shape::{self, ShapeSummary};
use crate::stats::rank::{TestResult, format_p};
use crate::study::{ConditionSegmentation, StudyResults};
use crate::table::{Column, Digits, Format, Kind, Schema, Table, Values};
use std::fmt::Write;

/// Significance level of every verdict.
pub const ALPHA: f64 = 0.05;

/// Whether our simulation supports a claim of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The effect has the claimed sign and is significant (or within the stated margin).
    Supported,
    /// Only part of the claim holds (e.g. in one condition, or the right sign but not significant).
    Partly,
    /// The effect is absent or has the opposite sign.
    NotSupported,
    /// Not enough data to decide.
    Undecided,
}

impl Verdict {
    /// The word written in the report.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Supported => "**supported**",
            Verdict::Partly => "**partly supported**",
            Verdict::NotSupported => "**not supported**",
            Verdict::Undecided => "**undecided**",
        }
    }
}

/// One claim of the paper with our verdict and the numbers behind it.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Letter used in the report, e.g. `a`.
    pub id: char,
    /// The claim as the paper states it.
    pub text: String,
    /// Our verdict.
    pub verdict: Verdict,
    /// The numbers and the decision rule.
    pub evidence: String,
}

impl Claim {
    /// The claim as a markdown list item.
    pub fn markdown(&self) -> String {
        format!(
            "- ({}) {} — {}. {}\n",
            self.id,
            self.text,
            self.verdict.as_str(),
            self.evidence
        )
    }
}

fn test_text(t: Option<&TestResult>) -> String {
    t.map_or_else(
        || "no test (too few flights)".into(),
        |t| format!("z = {:.2}, p = {}", t.z, format_p(t.p)),
    )
}

/// Claim (a): EER falls as the navigator nears the source. Per condition, supported when the
/// flights' far − near EER is positive on average with Wilcoxon p < [`ALPHA`].
pub fn claim_eer_falls_near_source(a: &EerAnalysis) -> Claim {
    let mut evidence = String::new();
    let mut yes = 0;
    let mut decided = 0;
    for c in &a.conditions {
        let Some((diff, n)) = c.far_minus_near else {
            let _ = write!(
                evidence,
                "{}: no flight reaches both sides of {} m. ",
                c.condition, a.config.near_m
            );
            continue;
        };
        decided += 1;
        let significant = c.far_near_test.is_some_and(|t| t.p < ALPHA);
        if diff > 0.0 && significant {
            yes += 1;
        }
        let _ = write!(
            evidence,
            "{}: EER far (≥ {} m) {:.3} vs near {:.3}, mean far − near {:+.3} over {n} flights (Wilcoxon {}), Spearman ρ(distance, mean EER) = {}. ",
            c.condition,
            a.config.near_m,
            c.far_eer.map_or(f64::NAN, |v| v.0),
            c.near_eer.map_or(f64::NAN, |v| v.0),
            diff,
            test_text(c.far_near_test.as_ref()),
            c.spearman_rho.map_or("n/a".into(), |r| format!("{r:.2}")),
        );
    }
    let verdict = match (decided, yes) {
        (0, _) => Verdict::Undecided,
        (d, y) if y == d => Verdict::Supported,
        (_, 0) => Verdict::NotSupported,
        _ => Verdict::Partly,
    };
    evidence.push_str(&format!(
        "Rule: far − near > 0 with p < {ALPHA} in every condition."
    ));
    Claim {
        id: 'a',
        text: "EER falls as the navigator nears the source".into(),
        verdict,
        evidence,
    }
}

/// Claim (b): disturbed flow raises EER near the source. Supported when the disturbed flights'
/// near EER is higher than the undisturbed ones' with Mann–Whitney p < [`ALPHA`].
pub fn claim_disturbance_raises_near_eer(a: &EerAnalysis) -> Claim {
    let near = |c: Condition| {
        a.conditions
            .iter()
            .find(|s| s.condition == c)
            .and_then(|s| s.near_eer)
    };
    let (verdict, evidence) = match (
        near(Condition::Undisturbed),
        near(Condition::Disturbed),
        a.near_eer_test,
    ) {
        (Some((u, nu)), Some((d, nd)), Some(t)) => {
            let verdict = if d > u && t.p < ALPHA {
                Verdict::Supported
            } else if d > u {
                Verdict::Partly
            } else {
                Verdict::NotSupported
            };
            (
                verdict,
                format!(
                    "Mean near-source (< {} m) EER: disturbed {d:.3} ({nd} flights) vs undisturbed {u:.3} ({nu} flights), difference {:+.3} (Mann–Whitney {}). Rule: higher with p < {ALPHA}; higher but not significant = partly.",
                    a.config.near_m,
                    d - u,
                    test_text(Some(&t))
                ),
            )
        }
        _ => (
            Verdict::Undecided,
            format!(
                "Needs flights of both conditions reaching below {} m.",
                a.config.near_m
            ),
        ),
    };
    Claim {
        id: 'b',
        text: "Disturbed flow raises EER near the source".into(),
        verdict,
        evidence,
    }
}

/// The EER section: definition, per-condition table, tests and how to read `eer.csv`.
pub fn eer_markdown(a: &EerAnalysis) -> String {
    let mut s = String::new();
    let cfg = &a.config;
    let _ = writeln!(
        s,
        "**Definition.** {}, up to {} m, over the flights that reached the source (the paper's measured flights are all successful). A flight's mean EER is the mean of its EER(d) over the centres it reaches; near/far: centres below / at or beyond {} m.\n",
        crate::eer::definition(cfg),
        cfg.max_distance_m,
        cfg.near_m
    );
    let _ = writeln!(
        s,
        "| condition | flights | per-flight mean EER (mean ± std) | near EER (< {0} m) | far EER (≥ {0} m) | far − near | Wilcoxon far vs near | Spearman ρ(d, EER) |",
        cfg.near_m
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for c in &a.conditions {
        let opt =
            |v: Option<(f64, usize)>| v.map_or("–".into(), |(m, n)| format!("{m:.3} (n = {n})"));
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} ± {:.3} | {} | {} | {} | {} | {} |",
            c.condition,
            c.n_flights,
            c.mean_eer.0,
            c.mean_eer.1,
            opt(c.near_eer),
            opt(c.far_eer),
            c.far_minus_near
                .map_or("–".into(), |(m, _)| format!("{m:+.3}")),
            c.far_minus_near.map_or_else(
                || test_text(None),
                |(_, n)| format!("{} (n = {n})", test_text(c.far_near_test.as_ref()))
            ),
            c.spearman_rho.map_or("–".into(), |r| format!("{r:.2}")),
        );
    }
    let sizes = |f: fn(&eer::ConditionSummary) -> usize| {
        a.conditions
            .iter()
            .map(|c| format!("{} {}", c.condition, f(c)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "\nBetween conditions (two-sided Mann–Whitney U, undisturbed vs disturbed; one value per flight, each flight in its own plume realisation): per-flight mean EER {} (n: {}); near-source EER {} (n: {}).",
        test_text(a.mean_eer_test.as_ref()),
        sizes(|c| c.n_flights),
        test_text(a.near_eer_test.as_ref()),
        sizes(|c| c.near_eer.map_or(0, |v| v.1)),
    );
    s
}

/// The paper's segmentation accuracy, %.
pub const PAPER_ACCURACY_PCT: f64 = 84.46;

/// Claim (c): the paper's segmentation (its elbow rule for `k`; our exact solver in place of
/// its GA) labels 84.46 % of the samples right. Supported when our pooled accuracy is at most 5
/// percentage points short of it or better; partly from 70 %. The default rule's accuracy is
/// reported beside it.
pub fn claim_segmentation_accuracy(segmentation: &[ConditionSegmentation], rule: &str) -> Claim {
    let total = |get: fn(&ConditionSegmentation) -> &Score| {
        let mut t = Score::default();
        segmentation.iter().for_each(|s| t.add(get(s)));
        t
    };
    let (paper, default) = (total(|s| &s.paper_score), total(|s| &s.score));
    let per_condition: Vec<String> = segmentation
        .iter()
        .filter_map(|s| {
            s.paper_score
                .accuracy()
                .map(|a| format!("{} {:.2} %", s.condition, 100.0 * a))
        })
        .collect();
    let (verdict, evidence) = match paper.accuracy() {
        Some(a) => {
            let pct = 100.0 * a;
            let verdict = if pct >= PAPER_ACCURACY_PCT - 5.0 {
                Verdict::Supported
            } else if pct >= 70.0 {
                Verdict::Partly
            } else {
                Verdict::NotSupported
            };
            let default_pct = default
                .accuracy()
                .map_or("–".into(), |a| format!("{:.2} %", 100.0 * a));
            (
                verdict,
                format!(
                    "Paper's procedure (elbow rule, exact solver): pooled per-sample accuracy {pct:.2} % over {} non-wait samples ({}), against the paper's {PAPER_ACCURACY_PCT} %; our default rule `{rule}`: {default_pct}. Rule: ≥ {:.2} % supported, ≥ 70 % partly.",
                    paper.samples,
                    per_condition.join(", "),
                    PAPER_ACCURACY_PCT - 5.0
                ),
            )
        }
        None => (Verdict::Undecided, "No ground-truth samples.".into()),
    };
    Claim {
        id: 'c',
        text: format!("The EE segmentation reaches {PAPER_ACCURACY_PCT} % per-sample accuracy"),
        verdict,
        evidence,
    }
}

/// Claim (d): Table 1's ordering of R², MothPy-3D < noisy input < bounded acceleration < both.
/// Supported when our means are in the same order; partly when "both" is best and
/// MothPy-3D worst.
pub fn claim_table1_ordering(report: &Report) -> Claim {
    let r2 = |m: Model| {
        report
            .table1
            .iter()
            .find(|c| c.config.model == m)
            .map(|c| c.r2.mean)
    };
    let order = [Model::Mothpy3d, Model::Noise, Model::Accel, Model::Both];
    let values: Option<Vec<f64>> = order.iter().map(|&m| r2(m)).collect();
    let (verdict, evidence) = match values {
        Some(v) if v.iter().all(|x| x.is_finite()) => {
            let increasing = v.windows(2).all(|w| w[0] < w[1]);
            let ends = v[3] >= v[0].max(v[1]).max(v[2]) && v[0] <= v[1].min(v[2]).min(v[3]);
            let verdict = if increasing {
                Verdict::Supported
            } else if ends {
                Verdict::Partly
            } else {
                Verdict::NotSupported
            };
            let listed: Vec<String> = order
                .iter()
                .zip(&v)
                .map(|(m, x)| format!("{} {x:.3}", m.title()))
                .collect();
            (
                verdict,
                format!(
                    "Mean R²: {} (paper: 0.593 < 0.695 < 0.712 < 0.720). Rule: same order supported; \"both\" best and MothPy-3D worst partly.",
                    listed.join(", ")
                ),
            )
        }
        _ => (Verdict::Undecided, "Table 1 is incomplete.".into()),
    };
    Claim { id: 'd', text: "Each modification improves the fit: MothPy-3D < + noisy input < + bounded acceleration < + both (Table 1, R²)".into(), verdict, evidence }
}

/// Claim (e): among the 2D projections XY fits best (Table 2). Supported when XY's mean R² is
/// above both XZ's and YZ's; partly when above one.
pub fn claim_xy_best(report: &Report) -> Claim {
    let r2 = |axes: Axes| {
        report
            .table2
            .iter()
            .find(|c| c.config.model == Model::Plane2d && c.config.axes == axes)
            .map(|c| c.r2.mean)
    };
    let (verdict, evidence) = match (r2(Axes::Xy), r2(Axes::Xz), r2(Axes::Yz)) {
        (Some(xy), Some(xz), Some(yz)) => {
            let beats = usize::from(xy > xz) + usize::from(xy > yz);
            let verdict = [Verdict::NotSupported, Verdict::Partly, Verdict::Supported][beats];
            (
                verdict,
                format!(
                    "Mean R² of the 2D model: XY {xy:.3}, XZ {xz:.3}, YZ {yz:.3} (paper: 0.570, 0.548, 0.539). Rule: XY above both supported, above one partly."
                ),
            )
        }
        _ => (Verdict::Undecided, "Table 2 is incomplete.".into()),
    };
    Claim {
        id: 'e',
        text: "The XY projection fits better than XZ and YZ (Table 2)".into(),
        verdict,
        evidence,
    }
}

/// Every claim of the paper, judged on a study's results.
pub fn study_claims(r: &StudyResults) -> Vec<Claim> {
    vec![
        claim_eer_falls_near_source(&r.eer),
        claim_disturbance_raises_near_eer(&r.eer),
        claim_segmentation_accuracy(&r.segmentation, &r.rule.to_string()),
        claim_table1_ordering(&r.fit_report),
        claim_xy_best(&r.fit_report),
    ]
}

/// `[dx, dy, dz]` as `dx × dy × dz`.
fn format_cage(cage: [f64; 3]) -> String {
    cage.map(|v| format!("{v}")).join(" × ")
}

/// The flight-shape section: per condition, the medians over the flights that reached the
/// source, beside the measured references.
pub fn flight_shape_markdown(shapes: &[ShapeSummary]) -> String {
    let mut s = String::from("### Flight shape (flights that reached the source)\n\n");
    let _ = writeln!(
        s,
        "Per flight, from take-off (the first sample out of `wait`): duration; ground speed = path length / duration; straightness = net displacement / path length (1 = a straight line); crosswind (y) and vertical (z) range = max − min; casts = crosswind reversals, the turning points of y(t) after which the track moves back across the wind by at least {} m (a zigzag of n legs has n − 1). Medians over flights. Position shares: each axis' share of the positional variance (PCA of the pooled within-flight covariance, as the fit's PCA).\n",
        shape::REVERSAL_MIN_M
    );
    let _ = writeln!(
        s,
        "| condition | flights | duration (s) | ground speed (m/s) | straightness | crosswind range (m) | vertical range (m) | casts | position share x / y / z |\n|---|---|---|---|---|---|---|---|---|"
    );
    let f = |v: Option<f64>, p: usize| v.map_or("–".into(), |v| format!("{v:.p$}"));
    let share = |v: Option<[f64; 3]>| {
        v.map_or("–".into(), |v| {
            v.map(|x| format!("{:.0} %", 100.0 * x)).join(" / ")
        })
    };
    for r in shapes {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.condition,
            r.flights,
            f(r.duration_median_s, 2),
            f(r.ground_speed_median_m_s, 3),
            f(r.straightness_median, 3),
            f(r.crosswind_range_median_m, 3),
            f(r.vertical_range_median_m, 3),
            f(r.casts_median, 1),
            share(r.position_share),
        );
    }
    let _ = writeln!(
        s,
        "| measured (reference) | | | | ≈ {} (*Manduca sexta*, 0.25 m/s; issue 10's reference) | | | | {} (the paper's 57 flights) |",
        shape::MANDUCA_STRAIGHTNESS,
        share(Some(shape::PAPER_POSITION_SHARE))
    );
    s
}

/// Markdown headings of a sub-report demoted by two levels (`# ` → `### `).
fn demote(md: &str) -> String {
    md.lines()
        .map(|l| {
            if l.starts_with('#') {
                format!("##{l}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

fn figure_link(s: &mut String, name: &str, caption: &str) {
    let _ = writeln!(
        s,
        "![{caption}](figures/{name}.png)\n\n*{caption}* ([SVG](figures/{name}.svg))\n"
    );
}

/// The whole study report.
pub fn study_markdown(r: &StudyResults) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# mothnav study report\n");
    let _ = writeln!(
        s,
        "{} simulated flights per condition, seed {}. Every number below is recomputed by `mothnav study --flights {} --seed {}`; every verdict states its rule (significance level {ALPHA}).\n",
        r.flights, r.seed, r.flights, r.seed
    );

    let _ = writeln!(s, "## The paper's claims\n");
    for c in study_claims(r) {
        s.push_str(&c.markdown());
    }
    let truth = [
        claim_eer_falls_near_source(&r.eer_truth),
        claim_disturbance_raises_near_eer(&r.eer_truth),
    ];
    let _ = writeln!(
        s,
        "\nThe same two EER claims on the simulator's ground-truth phases instead of the segmentation's labels (does the navigator itself behave so?):\n"
    );
    for c in &truth {
        s.push_str(&c.markdown());
    }

    let _ = writeln!(
        s,
        "\n## Flights\n\nEvery flight flies in its own plume realisation, with its own sensor noise and take-off point (uniform in a release cage of {} m around {:?} m), so the flights are independent replicates.\n\n| condition | flights | reached the source | mean duration (s) |\n|---|---|---|---|",
        format_cage(r.release_cage),
        r.release
    );
    for o in &r.outcomes {
        let _ = writeln!(
            s,
            "| {} | {} | {} ({:.1} %) | {:.2} |",
            o.condition,
            o.flights,
            o.reached,
            100.0 * o.reached as f64 / o.flights.max(1) as f64,
            o.mean_duration_s
        );
    }
    s.push('\n');
    for o in &r.outcomes {
        let _ = writeln!(
            s,
            "- {}: plume realisations: {} ({} flights)",
            o.condition, o.plume_realisations, o.flights
        );
    }
    s.push('\n');
    s.push_str(&flight_shape_markdown(&r.shapes));
    s.push('\n');
    figure_link(
        &mut s,
        "flight_undisturbed",
        "Paper Fig. 3: an undisturbed flight that reached the source after casting, top and side view, coloured by the segmentation's labels",
    );
    figure_link(
        &mut s,
        "flight_undisturbed_truth",
        "The same flight coloured by the simulator's ground-truth phases",
    );
    figure_link(
        &mut s,
        "flight_disturbed",
        "A disturbed flight that reached the source after casting (cylinder in grey)",
    );
    figure_link(
        &mut s,
        "flight_disturbed_truth",
        "The same disturbed flight coloured by the simulator's phases",
    );

    let _ = writeln!(
        s,
        "## Segmentation\n\nExact solver; `{}` is the default model-selection rule (its labels feed the EER below), `elbow` the paper's. Accuracy against the simulator's phases (wait samples excluded), change points matched within the default tolerance.\n\n| condition | rule | samples | accuracy | change-point precision | recall |\n|---|---|---|---|---|---|",
        r.rule
    );
    for c in &r.segmentation {
        let pct = |v: Option<f64>| v.map_or("–".into(), |v| format!("{:.2} %", 100.0 * v));
        for (rule, score) in [
            (r.rule.to_string(), &c.score),
            ("elbow".to_string(), &c.paper_score),
        ] {
            let _ = writeln!(
                s,
                "| {} | {rule} | {} | {} | {} | {} |",
                c.condition,
                score.samples,
                pct(score.accuracy()),
                pct(score.precision()),
                pct(score.recall()),
            );
        }
    }
    let _ = writeln!(
        s,
        "\nMean segments per flight with the default rule: {}.\n",
        r.segmentation
            .iter()
            .map(|c| format!("{} {:.1}", c.condition, c.mean_k))
            .collect::<Vec<_>>()
            .join(", ")
    );

    let _ = writeln!(
        s,
        "\n## Exploration rate against distance (segmentation labels)\n\n{}",
        eer_markdown(&r.eer)
    );
    figure_link(
        &mut s,
        "eer_vs_distance",
        "Paper Fig. 4: EER against distance, mean ± std over flights",
    );
    figure_link(
        &mut s,
        "eer_histogram",
        "Paper Fig. 5: per-flight mean EER with a Gaussian KDE",
    );
    let _ = writeln!(
        s,
        "## Exploration rate against distance (ground-truth phases)\n\n{}",
        eer_markdown(&r.eer_truth)
    );
    figure_link(
        &mut s,
        "eer_vs_distance_truth",
        "EER against distance from the simulator's phases",
    );
    figure_link(
        &mut s,
        "eer_histogram_truth",
        "Per-flight mean EER from the simulator's phases",
    );

    let _ = writeln!(
        s,
        "## Ablation: fitting the simulator to measured flights\n\nMeasured flights: {}. Each configuration's mean route averages {} simulated runs per measured flight (the paper: 100; fewer here to keep the study within its time bar).\n",
        r.measured_source, r.fit_runs
    );
    for part in [
        r.fit_report.table1_markdown(),
        r.fit_report.table2_markdown(),
        r.fit_report.anderson_darling_markdown(),
        r.fit_report.pca_markdown(),
    ] {
        s.push_str(&demote(&part));
        s.push('\n');
    }
    let measured = {
        let mut names: Vec<&str> = r.fits.iter().map(|f| f.flight.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        names.len()
    };
    let _ = writeln!(
        s,
        "Each Anderson–Darling sample has n = {measured} values, one per measured flight; every run of a mean route flies in its own plume realisation.\n"
    );

    let _ = writeln!(
        s,
        "## Strategy competition\n\n{}",
        crate::compete::compete_markdown(&r.compete, r.compete_seed)
    );
    figure_link(
        &mut s,
        "competition",
        "Success rate of each strategy preset at each turbulence intensity",
    );

    let _ = writeln!(s, "## Plume snapshots\n");
    figure_link(
        &mut s,
        "plume_undisturbed",
        "Undisturbed plume at t = 0, z = 0",
    );
    figure_link(
        &mut s,
        "plume_disturbed",
        "Disturbed plume (cylinder wake) at t = 0, z = 0",
    );

    let _ = writeln!(
        s,
        "## Files\n\n`eer.csv` (segmentation labels) and `eer_truth.csv` (ground truth): `condition,distance_m,eer_mean,eer_std,n_flights`; `flight_eer.csv`: per-flight mean/near/far EER; `flight_shape.csv`: the flight-shape table; `segmentation.csv`; `fit.csv`, `table1.csv`, `table2.csv`, `anderson_darling.csv`, `pca.csv`; `compete.csv`; `figures/*.png|svg`."
    );
    s
}

/// The segmentation scores of a study (`segmentation.csv`).
pub static SEGMENTATION: Schema = Schema {
    name: "segmentation",
    doc: "One row per condition and labelling rule: the segmentation's pooled agreement with \
          the simulated flights' ground-truth phases.",
    columns: &[
        CONDITION_COLUMN,
        Column {
            name: "rule",
            kind: Kind::Text,
            unit: "",
            doc: "labelling rule (the study's, and the paper's elbow)",
        },
        Column {
            name: "flights",
            kind: Kind::Int,
            unit: "",
            doc: "flights of the condition",
        },
        Column {
            name: "samples",
            kind: Kind::Int,
            unit: "",
            doc: "labelled samples pooled",
        },
        Column {
            name: "accuracy",
            kind: Kind::Float(Digits::Fixed(4)),
            unit: "",
            doc: "share of samples labelled as the truth",
        },
        Column {
            name: "change_point_precision",
            kind: Kind::Float(Digits::Fixed(4)),
            unit: "",
            doc: "share of found change points near a true one",
        },
        Column {
            name: "change_point_recall",
            kind: Kind::Float(Digits::Fixed(4)),
            unit: "",
            doc: "share of true change points found",
        },
    ],
};

/// The study's segmentation scores as a [`SEGMENTATION`] table.
pub fn segmentation_table(r: &StudyResults) -> Table {
    let mut rows: Vec<(Condition, String, usize, &Score)> = Vec::new();
    for s in &r.segmentation {
        let n = r
            .outcomes
            .iter()
            .find(|o| o.condition == s.condition)
            .map_or(0, |o| o.flights);
        rows.push((s.condition, r.rule.to_string(), n, &s.score));
        rows.push((s.condition, "elbow".to_string(), n, &s.paper_score));
    }
    let f =
        |g: &dyn Fn(&Score) -> Option<f64>| Values::optional_floats(rows.iter().map(|r| g(r.3)));
    Table::new(&SEGMENTATION)
        .with("condition", condition_values(rows.iter().map(|r| r.0)))
        .with(
            "rule",
            Values::Text(rows.iter().map(|r| Some(r.1.clone())).collect()),
        )
        .with(
            "flights",
            Values::Int(rows.iter().map(|r| r.2 as i64).collect()),
        )
        .with(
            "samples",
            Values::Int(rows.iter().map(|r| r.3.samples as i64).collect()),
        )
        .with("accuracy", f(&Score::accuracy))
        .with("change_point_precision", f(&Score::precision))
        .with("change_point_recall", f(&Score::recall))
}

/// Stages every output file of a study into `stage`, its tables in `format`.
pub fn stage_outputs(r: &StudyResults, format: Format, stage: &mut Staged) -> std::io::Result<()> {
    stage.write_bytes("report.md", study_markdown(r).as_bytes())?;
    stage.write_table(format, "eer", &eer::curve_table(&r.eer))?;
    stage.write_table(format, "eer_truth", &eer::curve_table(&r.eer_truth))?;
    stage.write_table(format, "flight_eer", &eer::flights_table(&r.eer.flights))?;
    stage.write_table(format, "flight_shape", &shape::shape_table(&r.shapes))?;
    stage.write_table(format, "segmentation", &segmentation_table(r))?;
    stage_fit_tables(stage, format, &r.fits, &r.fit_report)?;
    stage.write_table(format, "compete", &compete::compete_table(&r.compete))?;
    for fig in &r.figures {
        fig.stage(stage, "figures")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eer::{EerConfig, analyse};
    use crate::label::Label;
    use crate::labels::LabelledFlight;

    /// Flights along the x axis from 1.2 m to the source, exploring with probability rising in
    /// distance (deterministic pattern); the disturbed ones explore more below 0.6 m.
    fn flights(
        n: usize,
        near_boost: f64,
        condition: Condition,
        offset: usize,
    ) -> Vec<LabelledFlight> {
        (0..n)
            .map(|f| {
                let samples = (0..240)
                    .map(|i| {
                        let d = 1.2 * (1.0 - i as f64 / 240.0);
                        let p = 0.2 + 0.4 * d + if d < 0.6 { near_boost } else { 0.0 };
                        // A low-discrepancy sequence decides each label.
                        let u = ((i * 37 + (f + offset) * 101) % 97) as f64 / 97.0;
                        let label = if u < p {
                            Label::Explore
                        } else {
                            Label::Exploit
                        };
                        ([d, 0.0, 0.0], Some(label))
                    })
                    .collect::<Vec<_>>();
                let pos: Vec<[f64; 3]> = samples.iter().map(|s| s.0).collect();
                LabelledFlight::new(
                    &format!("{condition}{f}"),
                    condition,
                    &pos,
                    samples.iter().map(|s| s.1),
                )
            })
            .collect()
    }

    #[test]
    fn verdicts_follow_the_numbers() {
        let mut all = flights(30, 0.0, Condition::Undisturbed, 0);
        all.extend(flights(30, 0.25, Condition::Disturbed, 7));
        let a = analyse(&all, &EerConfig::default());
        // The disturbed boost cancels the fall in that condition only (far 0.58 vs near 0.57).
        let ca = claim_eer_falls_near_source(&a);
        assert_eq!(ca.verdict, Verdict::Partly, "{}", ca.evidence);
        let mut milder = flights(30, 0.0, Condition::Undisturbed, 0);
        milder.extend(flights(30, 0.1, Condition::Disturbed, 7));
        let ca = claim_eer_falls_near_source(&analyse(&milder, &EerConfig::default()));
        assert_eq!(ca.verdict, Verdict::Supported, "{}", ca.evidence);
        let cb = claim_disturbance_raises_near_eer(&a);
        assert_eq!(cb.verdict, Verdict::Supported, "{}", cb.evidence);
        assert!(
            cb.markdown()
                .starts_with("- (b) Disturbed flow raises EER near the source — **supported**.")
        );

        // Swap the roles: now the undisturbed flights explore more near the source.
        let mut swapped = flights(30, 0.25, Condition::Undisturbed, 0);
        swapped.extend(flights(30, 0.0, Condition::Disturbed, 7));
        let b = analyse(&swapped, &EerConfig::default());
        assert_eq!(
            claim_disturbance_raises_near_eer(&b).verdict,
            Verdict::NotSupported
        );

        // One condition only: (b) cannot be decided.
        let c = analyse(
            &flights(5, 0.0, Condition::Undisturbed, 0),
            &EerConfig::default(),
        );
        assert_eq!(
            claim_disturbance_raises_near_eer(&c).verdict,
            Verdict::Undecided
        );
        assert!(eer_markdown(&c).contains("| undisturbed | 5 |"));
    }
}
