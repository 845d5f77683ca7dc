//! The fit's tables: per-flight scores, the paper's Table 1 and Table 2 (mean ± std over
//! flights), k-sample Anderson–Darling tests between configurations and the PCA of the measured
//! tracks — as CSV and markdown.
//!
//! Anderson–Darling tests (on the per-flight values, [`crate::stats::anderson_darling`]):
//! all four Table 1 configurations together (R² and MAE), MothPy-3D against each of the other
//! three (R²), all four Table 2 columns together (R²), and MothPy-3D against each 2D projection
//! (R²; the paper: 3D vs XY p = 0.094). A test that cannot be computed (e.g. a single flight)
//! is reported with the reason instead of numbers.

use super::FlightFit;
use super::configs::FitConfig;
use super::resample::resample;
use crate::kinematics::stencil_velocity;
use crate::stats::Summary;
use crate::stats::anderson_darling::{AdError, AndersonDarling, PValue, anderson_ksamp};
use crate::stats::pca::{AxisShares, axis_shares, pooled_covariance};
use crate::table::{Column, Digits, Kind, Schema, Table, Values};
use crate::tracks::Track;
use std::fmt::Write as _;

/// Mean ± std over flights of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigSummary {
    /// The configuration.
    pub config: FitConfig,
    /// MAE, m.
    pub mae: Summary,
    /// R².
    pub r2: Summary,
}

/// Which per-flight score a test compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Mean absolute error along the warping path.
    Mae,
    /// Coefficient of determination.
    R2,
}

impl Metric {
    fn name(self) -> &'static str {
        match self {
            Metric::Mae => "mae",
            Metric::R2 => "r2",
        }
    }

    fn of(self, fit: &FlightFit) -> f64 {
        match self {
            Metric::Mae => fit.mae,
            Metric::R2 => fit.r2,
        }
    }
}

/// One Anderson–Darling test between configurations.
#[derive(Clone, Debug, PartialEq)]
pub struct AdTest {
    /// The compared configurations (k ≥ 2).
    pub configs: Vec<FitConfig>,
    /// The compared score.
    pub metric: Metric,
    /// The outcome, or why there is none.
    pub result: Result<AndersonDarling, AdError>,
}

/// Everything the fit reports besides the per-flight scores.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Table 1 columns present in the fits.
    pub table1: Vec<ConfigSummary>,
    /// Table 2 columns present in the fits.
    pub table2: Vec<ConfigSummary>,
    /// The Anderson–Darling tests (module docs).
    pub tests: Vec<AdTest>,
    /// Axis shares of the variance of the measured positions (`None` if they have none).
    pub pca: Option<AxisShares>,
    /// Axis shares of the variance of the measured velocities (five-point stencil).
    pub pca_velocity: Option<AxisShares>,
    /// Number of measured flights.
    pub flights: usize,
}

fn values(fits: &[FlightFit], config: FitConfig, metric: Metric) -> Vec<f64> {
    fits.iter()
        .filter(|f| f.config == config)
        .map(|f| metric.of(f))
        .collect()
}

fn summaries(fits: &[FlightFit], table: &[FitConfig]) -> Vec<ConfigSummary> {
    table
        .iter()
        .filter(|c| fits.iter().any(|f| f.config == **c))
        .map(|&config| ConfigSummary {
            config,
            mae: Summary::of(&values(fits, config, Metric::Mae)),
            r2: Summary::of(&values(fits, config, Metric::R2)),
        })
        .collect()
}

fn test(fits: &[FlightFit], configs: &[FitConfig], metric: Metric) -> AdTest {
    let samples: Vec<Vec<f64>> = configs.iter().map(|&c| values(fits, c, metric)).collect();
    let refs: Vec<&[f64]> = samples.iter().map(Vec::as_slice).collect();
    AdTest {
        configs: configs.to_vec(),
        metric,
        result: anderson_ksamp(&refs),
    }
}

impl Report {
    /// Summarises `fits` of the (transformed) `measured` tracks, which are resampled to `dt`
    /// (the scenario's) for the PCA of positions and stencil velocities.
    pub fn new(fits: &[FlightFit], measured: &[Track], dt: f64) -> Self {
        let table1 = summaries(fits, &FitConfig::TABLE1);
        let table2 = summaries(fits, &FitConfig::TABLE2);
        let mut tests = Vec::new();
        for (table, metrics) in [
            (&table1, &[Metric::R2, Metric::Mae][..]),
            (&table2, &[Metric::R2][..]),
        ] {
            let configs: Vec<FitConfig> = table.iter().map(|s| s.config).collect();
            if configs.len() < 2 {
                continue;
            }
            tests.extend(metrics.iter().map(|&m| test(fits, &configs, m)));
            if configs.len() > 2 && configs[0] == FitConfig::ALL[0] {
                tests.extend(
                    configs[1..]
                        .iter()
                        .map(|&other| test(fits, &[configs[0], other], Metric::R2)),
                );
            }
        }
        let positions: Vec<Vec<[f64; 3]>> = measured.iter().map(|t| resample(t, dt).pos).collect();
        let velocities: Vec<Vec<[f64; 3]>> = positions
            .iter()
            .filter_map(|p| stencil_velocity(p, dt))
            .collect();
        let shares = |series: &[Vec<[f64; 3]>]| {
            let refs: Vec<&[[f64; 3]]> = series.iter().map(Vec::as_slice).collect();
            pooled_covariance(&refs).and_then(|c| axis_shares(&c))
        };
        Self {
            table1,
            table2,
            tests,
            pca: shares(&positions),
            pca_velocity: shares(&velocities),
            flights: measured.len(),
        }
    }

    /// Table 1 as markdown: rows MAE and R², one column per configuration.
    pub fn table1_markdown(&self) -> String {
        let mut s = format!(
            "# Table 1: fit of the simulator to the measured flights\n\nMean ± std over {} flights; \
             MAE in m along the DTW warping path, R² of the aligned mean route.\n\n",
            self.flights
        );
        table_markdown(&mut s, &self.table1, true);
        s
    }

    /// Table 2 as markdown: R² of MothPy-3D and the 2D model in each projection.
    pub fn table2_markdown(&self) -> String {
        let mut s = format!(
            "# Table 2: MothPy-3D against the 2D model in the projections XY, XZ, YZ\n\nMean ± std \
             of R² over {} flights (both series projected onto the plane).\n\n",
            self.flights
        );
        table_markdown(&mut s, &self.table2, false);
        s
    }

    /// The Anderson–Darling tests as markdown.
    pub fn anderson_darling_markdown(&self) -> String {
        let mut s = String::from(
            "# k-sample Anderson–Darling tests between configurations\n\nScholz & Stephens (1987), \
             midrank statistic as scipy's `anderson_ksamp`; p is interpolated between the \
             tabulated levels and capped at 0.25 / floored at 0.001 outside them.\n\n\
             | samples | metric | statistic | critical 5 % | p | different at 5 % |\n|---|---|---|---|---|---|\n",
        );
        for t in &self.tests {
            let names = join(&t.configs);
            match &t.result {
                Ok(r) => {
                    let p = match r.p_kind {
                        PValue::Interpolated => format!("{:.3}", r.p_value),
                        PValue::Capped => format!("> {}", r.p_value),
                        PValue::Floored => format!("< {}", r.p_value),
                    };
                    let diff = if r.p_value < 0.05 { "yes" } else { "no" };
                    let _ = writeln!(
                        s,
                        "| {names} | {} | {:.3} | {:.3} | {p} | {diff} |",
                        t.metric.name(),
                        r.statistic,
                        r.critical_values[2]
                    );
                }
                Err(e) => {
                    let _ = writeln!(
                        s,
                        "| {names} | {} | – | – | – | n/a: {e} |",
                        t.metric.name()
                    );
                }
            }
        }
        s
    }

    /// The PCA axis shares as markdown.
    pub fn pca_markdown(&self) -> String {
        let mut s = String::from(
            "# PCA: each axis' share of the measured tracks' variance\n\nPooled within-flight \
             covariance; share of axis a = Σ_k λ_k·v_k[a]² / Σ_k λ_k (paper: X 42 %, Y 35 %, Z 23 %).\n",
        );
        for (what, unit, pca) in [
            ("positions", "m²", &self.pca),
            ("velocities", "m²/s²", &self.pca_velocity),
        ] {
            let _ = writeln!(s, "\n## Of the {what}\n");
            let Some(p) = pca else {
                let _ = writeln!(s, "The measured {what} have no variance.");
                continue;
            };
            let _ = writeln!(s, "| axis | share |\n|---|---|");
            for (axis, share) in ["X", "Y", "Z"].iter().zip(p.share) {
                let _ = writeln!(s, "| {axis} | {:.1} % |", 100.0 * share);
            }
            let _ = writeln!(
                s,
                "\n| component | eigenvalue ({unit}) | x | y | z |\n|---|---|---|---|---|"
            );
            for (k, (l, v)) in p.eigenvalues.iter().zip(&p.components).enumerate() {
                let _ = writeln!(
                    s,
                    "| {} | {l:.5} | {:.3} | {:.3} | {:.3} |",
                    k + 1,
                    v[0],
                    v[1],
                    v[2]
                );
            }
        }
        s
    }

    /// The configurations' summaries as a [`TABLE1`] or [`TABLE2`] table.
    pub fn config_table(schema: &'static Schema, table: &[ConfigSummary]) -> Table {
        let f = |g: &dyn Fn(&ConfigSummary) -> f64| Values::floats(table.iter().map(g));
        Table::new(schema)
            .with("config", text(table.iter().map(|c| c.config.name())))
            .with("title", text(table.iter().map(|c| c.config.title())))
            .with(
                "flights",
                Values::Int(table.iter().map(|c| c.r2.n as i64).collect()),
            )
            .with("mae_mean", f(&|c| c.mae.mean))
            .with("mae_std", f(&|c| c.mae.std))
            .with("r2_mean", f(&|c| c.r2.mean))
            .with("r2_std", f(&|c| c.r2.std))
    }

    /// The tests as an [`ANDERSON_DARLING`] table; a test that could not be computed has empty
    /// numbers and its reason in `note`.
    pub fn anderson_darling_table(&self) -> Table {
        let ok = |g: &dyn Fn(&AndersonDarling) -> f64| {
            Values::optional_floats(self.tests.iter().map(|t| t.result.as_ref().ok().map(g)))
        };
        let mut table = Table::new(&ANDERSON_DARLING)
            .with(
                "samples",
                text_owned(self.tests.iter().map(|t| join_csv(&t.configs))),
            )
            .with("metric", text(self.tests.iter().map(|t| t.metric.name())))
            .with("statistic", ok(&|r| r.statistic));
        for (k, name) in CRITICAL_COLUMNS.iter().enumerate() {
            table = table.with(name, ok(&|r| r.critical_values[k]));
        }
        table
            .with("p_value", ok(&|r| r.p_value))
            .with(
                "p_kind",
                Values::Text(
                    self.tests
                        .iter()
                        .map(|t| {
                            t.result.as_ref().ok().map(|r| {
                                match r.p_kind {
                                    PValue::Interpolated => "interpolated",
                                    PValue::Capped => "capped",
                                    PValue::Floored => "floored",
                                }
                                .to_string()
                            })
                        })
                        .collect(),
                ),
            )
            .with(
                "note",
                Values::Text(
                    self.tests
                        .iter()
                        .map(|t| t.result.as_ref().err().map(|e| e.to_string()))
                        .collect(),
                ),
            )
    }

    /// The axis shares as a [`PCA`] table: x, y, z of the positions and of the velocities.
    pub fn pca_table(&self) -> Table {
        let mut rows: Vec<(&str, &str, f64)> = Vec::new();
        for (what, pca) in [("position", &self.pca), ("velocity", &self.pca_velocity)] {
            if let Some(p) = pca {
                for (axis, share) in ["x", "y", "z"].into_iter().zip(p.share) {
                    rows.push((what, axis, share));
                }
            }
        }
        Table::new(&PCA)
            .with("of", text(rows.iter().map(|r| r.0)))
            .with("axis", text(rows.iter().map(|r| r.1)))
            .with("share", Values::floats(rows.iter().map(|r| r.2)))
    }
}

/// Stages `fit` and the report's tables (`table1`, `table2`, `anderson_darling`, `pca`) in
/// `format`, the same for `mothnav fit` and the study.
pub fn stage_fit_tables(
    stage: &mut crate::output::Staged,
    format: crate::table::Format,
    fits: &[FlightFit],
    report: &Report,
) -> std::io::Result<()> {
    stage.write_table(format, "fit", &fit_table(fits))?;
    stage.write_table(
        format,
        "table1",
        &Report::config_table(&TABLE1, &report.table1),
    )?;
    stage.write_table(
        format,
        "table2",
        &Report::config_table(&TABLE2, &report.table2),
    )?;
    stage.write_table(format, "anderson_darling", &report.anderson_darling_table())?;
    stage.write_table(format, "pca", &report.pca_table())
}

/// One row per fit as a [`FIT`] table.
pub fn fit_table(fits: &[FlightFit]) -> Table {
    Table::new(&FIT)
        .with(
            "flight",
            Values::ids(fits.iter().map(|f| f.flight.as_str())),
        )
        .with("config", text(fits.iter().map(|f| f.config.name())))
        .with("mae", Values::floats(fits.iter().map(|f| f.mae)))
        .with("r2", Values::floats(fits.iter().map(|f| f.r2)))
}

fn text<'a>(values: impl Iterator<Item = &'a str>) -> Values {
    Values::Text(values.map(|s| Some(s.to_string())).collect())
}

fn text_owned(values: impl Iterator<Item = String>) -> Values {
    Values::Text(values.map(Some).collect())
}

/// The columns of the critical values, at
/// [`crate::stats::anderson_darling::SIGNIFICANCE_LEVELS`] (in %).
const CRITICAL_COLUMNS: [&str; 7] = [
    "crit_25", "crit_10", "crit_5", "crit_2.5", "crit_1", "crit_0.5", "crit_0.1",
];

const fn float(name: &'static str, unit: &'static str, doc: &'static str) -> Column {
    Column {
        name,
        kind: Kind::Float(Digits::Shortest),
        unit,
        doc,
    }
}

const fn string(name: &'static str, doc: &'static str) -> Column {
    Column {
        name,
        kind: Kind::Text,
        unit: "",
        doc,
    }
}

/// Per-flight fit scores (`fit`).
pub static FIT: Schema = Schema {
    name: "fit",
    doc: "One row per measured flight and configuration: the fit's scores.",
    columns: &[
        Column {
            name: "flight",
            kind: Kind::Id,
            unit: "",
            doc: "measured flight identifier",
        },
        string("config", "configuration (mothpy-3d, 3d+acceleration, …)"),
        float(
            "mae",
            "m",
            "mean Euclidean distance along the DTW warping path",
        ),
        float(
            "r2",
            "",
            "coefficient of determination of the aligned mean route",
        ),
    ],
};

const CONFIG_COLUMNS: &[Column] = &[
    string("config", "configuration"),
    string("title", "the configuration's name in the paper's table"),
    Column {
        name: "flights",
        kind: Kind::Int,
        unit: "",
        doc: "measured flights fitted",
    },
    float("mae_mean", "m", "mean MAE over flights"),
    float("mae_std", "m", "standard deviation of MAE over flights"),
    float("r2_mean", "", "mean R² over flights"),
    float("r2_std", "", "standard deviation of R² over flights"),
];

/// The paper's Table 1 (`fit`).
pub static TABLE1: Schema = Schema {
    name: "table1",
    doc: "The paper's Table 1: one row per simulator configuration, mean ± std over flights.",
    columns: CONFIG_COLUMNS,
};

/// The paper's Table 2 (`fit`).
pub static TABLE2: Schema = Schema {
    name: "table2",
    doc: "The paper's Table 2: MothPy-3D and the 2D model in the projections XY, XZ, YZ.",
    columns: CONFIG_COLUMNS,
};

/// The Anderson–Darling tests (`fit`).
pub static ANDERSON_DARLING: Schema = Schema {
    name: "anderson_darling",
    doc: "One row per k-sample Anderson–Darling test (Scholz & Stephens 1987) between \
          configurations' per-flight scores; numbers empty and `note` saying why when a test \
          cannot be computed.",
    columns: &[
        string("samples", "the compared configurations, `a vs b vs …`"),
        string("metric", "the compared score: mae or r2"),
        float("statistic", "", "the standardised statistic"),
        float("crit_25", "", "critical value at 25 % significance"),
        float("crit_10", "", "critical value at 10 %"),
        float("crit_5", "", "critical value at 5 %"),
        float("crit_2.5", "", "critical value at 2.5 %"),
        float("crit_1", "", "critical value at 1 %"),
        float("crit_0.5", "", "critical value at 0.5 %"),
        float("crit_0.1", "", "critical value at 0.1 %"),
        float("p_value", "", "approximate p-value"),
        string(
            "p_kind",
            "interpolated, or capped/floored at the table's ends",
        ),
        string("note", "why the test could not be computed"),
    ],
};

/// The PCA of the measured tracks (`fit`).
pub static PCA: Schema = Schema {
    name: "pca",
    doc: "Each axis' share of the measured tracks' pooled within-flight variance.",
    columns: &[
        string("of", "position or velocity"),
        string("axis", "x, y or z"),
        float(
            "share",
            "",
            "the axis' share of the total variance (the three sum to 1)",
        ),
    ],
};

fn join(configs: &[FitConfig]) -> String {
    configs
        .iter()
        .map(|c| c.title())
        .collect::<Vec<_>>()
        .join(" vs ")
}

fn join_csv(configs: &[FitConfig]) -> String {
    configs
        .iter()
        .map(|c| c.name())
        .collect::<Vec<_>>()
        .join(" vs ")
}

fn table_markdown(s: &mut String, table: &[ConfigSummary], with_mae: bool) {
    s.push_str("| Configuration |");
    for c in table {
        let _ = write!(s, " {} |", c.config.title());
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(table.len()));
    s.push('\n');
    if with_mae {
        s.push_str("| **MAE** (m) |");
        for c in table {
            let _ = write!(s, " {} |", c.mae);
        }
        s.push('\n');
    }
    s.push_str("| **R²** |");
    for c in table {
        let _ = write!(s, " {} |", c.r2);
    }
    s.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(flight: usize, config: FitConfig, mae: f64, r2: f64) -> FlightFit {
        FlightFit {
            flight: flight.to_string(),
            config,
            mae,
            r2,
        }
    }

    #[test]
    fn tables_summarise_per_configuration_and_tests_compare_them() {
        let mut fits = Vec::new();
        for f in 0..6 {
            for (k, &c) in FitConfig::ALL.iter().enumerate() {
                fits.push(fit(
                    f,
                    c,
                    0.1 * k as f64 + 0.01 * f as f64,
                    0.5 + 0.01 * (f * (k + 1)) as f64,
                ));
            }
        }
        let report = Report::new(&fits, &[], 0.01);
        assert_eq!(report.table1.len(), 4);
        assert_eq!(report.table2.len(), 4);
        // Config 1 (3d+acceleration): MAE 0.1 + 0.01·f for f = 0..5 → mean 0.125.
        assert!((report.table1[1].mae.mean - 0.125).abs() < 1e-12);
        assert_eq!(report.table1[1].r2.n, 6);
        // Table 1: all-4 R², all-4 MAE, 3 pairs; Table 2: all-4 R², 3 pairs.
        assert_eq!(report.tests.len(), 2 + 3 + 1 + 3);
        assert!(report.tests.iter().all(|t| t.result.is_ok()));
        assert!(report.pca.is_none());
        let md = report.table1_markdown();
        assert!(
            md.contains("| **MAE** (m) |") && md.contains("MothPy-3D + noisy input"),
            "{md}"
        );
        let csv = csv(&Report::config_table(&TABLE2, &report.table2));
        assert_eq!(csv.lines().count(), 5);
        assert!(
            csv.lines()
                .nth(2)
                .unwrap()
                .starts_with("mothpy-2d-xy,MothPy-2D XY,6,")
        );
    }

    #[test]
    fn a_single_flight_gives_tests_with_reasons_not_numbers() {
        let fits: Vec<FlightFit> = FitConfig::ALL
            .iter()
            .map(|&c| fit(0, c, 0.1, 0.5))
            .collect();
        let report = Report::new(&fits, &[], 0.01);
        assert!(report.tests.iter().all(|t| t.result.is_err()));
        let csv = csv(&report.anderson_darling_table());
        let header_cols = csv.lines().next().unwrap().split(',').count();
        for line in csv.lines().skip(1) {
            let cols = line.split(',').count();
            assert!(cols >= header_cols, "{line}");
        }
        assert!(report.anderson_darling_markdown().contains("n/a"));
    }

    #[test]
    fn fit_csv_quotes_awkward_flight_names() {
        let mut awkward = fit(0, FitConfig::ALL[0], 0.25, 0.5);
        awkward.flight = "a,\"b\"".into();
        assert_eq!(
            csv(&fit_table(&[fit(0, FitConfig::ALL[0], 0.25, 0.5), awkward])),
            "flight,config,mae,r2\n0,mothpy-3d,0.25,0.5\n\"a,\"\"b\"\"\",mothpy-3d,0.25,0.5\n"
        );
    }

    fn csv(table: &Table) -> String {
        let mut out = Vec::new();
        table.write(crate::table::Format::Csv, &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }
}
