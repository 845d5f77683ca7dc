//! The whole paper in one run: simulate both conditions, segment and score, EER, the ablation
//! fit, the strategy competition, figures and the report.
//!
//! Every flight of the study flies in its own plume realisation with its own sensor noise and
//! take-off point in the release cage (`flight.flights_per_plume` is set to 1 whatever the
//! scenario says), so flights are independent replicates for the statistical tests.
//!
//! Stages (each reporting progress through the caller's factory):
//! 1. **Simulate** `flights` flights per condition from the scenario (streams from `seed`), and
//!    measure the shape of the successful ones ([`crate::shape`]).
//! 2. **Segment** every flight with the exact solver and the default model-selection rule (its
//!    labels feed the EER), and again with the paper's elbow rule; score both against the
//!    simulator's ground-truth phases.
//! 3. **EER** from the segmentation labels (the paper's method) and, as a check, from the ground
//!    truth phases.
//! 4. **Ablation**: the fit's configurations (Table 1, Table 2) against "measured" flights —
//!    the `--measured` file, or held-out flights simulated with a configuration the fit does not
//!    know ([`held_out_scenario`]), seed `seed + 1`.
//! 5. **Competition** of the strategy presets (seed `seed + 2`).
//! 6. **Plume snapshots** of realisation 0 of each condition at `t = 0`.

use crate::compete::{self, CompeteRow};
use crate::condition::Condition;
use crate::eer::{self, EerAnalysis, EerConfig};
use crate::error::{ScenarioError, check_count};
use crate::figures::competition::BarSeries;
use crate::figures::{self, CompetitionChart, PhaseTrack, PlumeSlice, Rendered};
use crate::fit::tables::Report;
use crate::fit::{FitOptions, FlightFit, fit_flights};
use crate::flight::{FlightRecord, Outcome};
use crate::label::Label;
use crate::labels::LabelledFlight;
use crate::plume::Plume;
use crate::progress::Progress;
use crate::runner;
use crate::scenario::Scenario;
use crate::segment::accuracy::Score;
use crate::segment::batch::{FlightError, FlightLabels, segment_tracks};
use crate::segment::select::Rule;
use crate::segment::{SegmentConfig, Solver};
use crate::shape::ShapeSummary;
use crate::tracks::Track;
use mothnav_navigator::Phase;

/// Makes the progress reporter of a stage: `(what, length)`. The stage drops it when done.
pub type ProgressFactory<'a> = &'a dyn Fn(&str, u64) -> Box<dyn Progress>;

/// Settings of a study run.
#[derive(Clone, Debug)]
pub struct StudyConfig {
    /// The base scenario (validated).
    pub scenario: Scenario,
    /// Simulated flights per condition.
    pub flights: usize,
    /// Seed of every random stream.
    pub seed: u64,
    /// Measured flights for the ablation (`None`: held-out simulated flights).
    pub measured: Option<Vec<Track>>,
    /// Held-out "measured" flights per condition when `measured` is `None`.
    pub measured_flights: usize,
    /// Simulated runs averaged per mean route in the fit (paper: 100).
    pub fit_runs: usize,
    /// Flights per strategy and meander in the competition.
    pub compete_flights: usize,
    /// Meander amplitudes of the competition.
    pub compete_meanders: Vec<f64>,
    /// Segmentation settings.
    pub segment: SegmentConfig,
    /// EER grid.
    pub eer: EerConfig,
}

impl StudyConfig {
    /// The defaults for `flights` per condition: 10 held-out flights per condition fitted with
    /// 20 runs each (the fit is the costliest stage; the paper used 100 runs), 100 flights per
    /// competition cell.
    pub fn new(scenario: Scenario, flights: usize, seed: u64) -> Self {
        Self {
            scenario,
            flights,
            seed,
            measured: None,
            measured_flights: 10,
            fit_runs: 20,
            compete_flights: 100,
            compete_meanders: compete::DEFAULT_MEANDERS.to_vec(),
            segment: SegmentConfig::default(),
            eer: EerConfig::default(),
        }
    }

    /// Checks every setting; the error names the key (`study.flights`, `segment.max_segments`,
    /// `eer.step_m`, ...), the value and the allowed range. Counts are at most
    /// [`MAX_FLIGHTS`](crate::compete::MAX_FLIGHTS); the fit and competition settings are
    /// checked as [`FitOptions::validate`] and [`CompeteOptions::validate`](compete::CompeteOptions::validate) do.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.scenario.validate()?;
        let max = compete::MAX_FLIGHTS;
        check_count("study.flights", self.flights, 1, max)?;
        check_count("study.measured_flights", self.measured_flights, 1, max)?;
        check_count("study.fit_runs", self.fit_runs, 1, crate::fit::MAX_RUNS)?;
        self.compete_options().validate().map_err(|e| {
            e.rename_key(|key| {
                Some(match key {
                    "compete.flights" => "study.compete_flights".into(),
                    "compete.meanders" => "study.compete_meanders".into(),
                    _ => return None,
                })
            })
        })?;
        self.segment.validate()?;
        self.eer.validate()
    }

    /// The competition's settings: its flights and meanders, seed `seed + 2`.
    pub fn compete_options(&self) -> compete::CompeteOptions {
        compete::CompeteOptions {
            meanders: self.compete_meanders.clone(),
            flights: self.compete_flights,
            seed: self.seed.wrapping_add(2),
        }
    }

    /// Small sizes for smoke tests: 2 held-out flights per condition, 3 fit runs, 4 flights per
    /// competition cell at two meanders.
    pub fn quick(mut self) -> Self {
        self.measured_flights = 2;
        self.fit_runs = 3;
        self.compete_flights = 4;
        self.compete_meanders = compete::DEFAULT_MEANDERS[..2].to_vec();
        self
    }
}

/// The held-out "measured" configuration: the base scenario with a softer acceleration bound
/// (2.5 m/s², the fit's models use the base's) and 1.5× the base's sensor noise (every mean and
/// standard deviation), so no fitted configuration matches it exactly.
pub fn held_out_scenario(base: &Scenario) -> Scenario {
    let mut s = base.clone();
    s.flight.max_acceleration = 2.5;
    for noise in [
        &mut s.sensor.concentration,
        &mut s.sensor.wind_direction,
        &mut s.sensor.wind_speed,
    ] {
        noise.mean *= 1.5;
        noise.std *= 1.5;
    }
    s
}

/// Segmentation results of one condition.
#[derive(Clone, Debug)]
pub struct ConditionSegmentation {
    /// Flow condition.
    pub condition: Condition,
    /// Pooled agreement with the ground truth, default rule.
    pub score: Score,
    /// Pooled agreement with the paper's model selection (the elbow; exact solver in place of
    /// the GA, whose objective can never exceed the DP's).
    pub paper_score: Score,
    /// Mean number of segments per flight.
    pub mean_k: f64,
}

/// Outcome counts of one condition's flights.
#[derive(Clone, Debug)]
pub struct ConditionFlights {
    /// Flow condition.
    pub condition: Condition,
    /// Flights flown.
    pub flights: usize,
    /// Flights reaching the source.
    pub reached: usize,
    /// Mean duration, s.
    pub mean_duration_s: f64,
    /// Distinct plume realisations the flights flew in.
    pub plume_realisations: usize,
}

/// Everything a study computes.
#[derive(Clone, Debug)]
pub struct StudyResults {
    /// Settings used (without the measured tracks).
    pub flights: usize,
    /// Seed used.
    pub seed: u64,
    /// Per-condition flight outcomes.
    pub outcomes: Vec<ConditionFlights>,
    /// Per-condition shape of the flights that reached the source.
    pub shapes: Vec<ShapeSummary>,
    /// Centre of the release cage, m.
    pub release: [f64; 3],
    /// Size of the release cage, m.
    pub release_cage: [f64; 3],
    /// Per-condition segmentation scores.
    pub segmentation: Vec<ConditionSegmentation>,
    /// Segmentation rule used.
    pub rule: Rule,
    /// EER from the segmentation labels.
    pub eer: EerAnalysis,
    /// EER from the simulator's ground-truth phases.
    pub eer_truth: EerAnalysis,
    /// Fits of the ablation.
    pub fits: Vec<FlightFit>,
    /// Ablation tables and tests.
    pub fit_report: Report,
    /// Where the measured flights came from.
    pub measured_source: String,
    /// Fit runs per mean route.
    pub fit_runs: usize,
    /// Competition rows.
    pub compete: Vec<CompeteRow>,
    /// Competition seed.
    pub compete_seed: u64,
    /// The figures, in report order.
    pub figures: Vec<Rendered>,
}

/// Why a study failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The simulator refused a setting.
    #[error(transparent)]
    Scenario(Box<crate::error::ScenarioError>),
    /// Segmentation failed on a flight.
    #[error("segmentation: {0}")]
    Segment(#[from] FlightError),
    /// The fit failed.
    #[error(transparent)]
    Fit(Box<crate::fit::FitError>),
    /// A figure failed.
    #[error(transparent)]
    Figure(#[from] figures::FigureError),
    /// A setting of the [`StudyConfig`] is out of range.
    #[error(transparent)]
    Config(Box<crate::error::ScenarioError>),
}

impl From<crate::error::ScenarioError> for StudyError {
    fn from(e: crate::error::ScenarioError) -> Self {
        Self::Scenario(Box::new(e))
    }
}

impl From<crate::fit::FitError> for StudyError {
    fn from(e: crate::fit::FitError) -> Self {
        Self::Fit(Box::new(e))
    }
}

/// Runs the study (module docs).
pub fn run(cfg: &StudyConfig, progress: ProgressFactory<'_>) -> Result<StudyResults, StudyError> {
    cfg.validate()
        .map_err(|e| StudyError::Config(Box::new(e)))?;
    let rule = Rule::default();
    let mut scenario = cfg.scenario.clone();
    scenario.flight.flights_per_plume = 1;
    let scenario = &scenario;

    // 1–2. Simulate and segment each condition.
    let mut outcomes = Vec::new();
    let mut shapes = Vec::new();
    let mut segmentation = Vec::new();
    let mut truth_flights = Vec::new();
    let mut seg_flights = Vec::new();
    let mut examples = Vec::new();
    for condition in Condition::ALL {
        let b = progress(&format!("simulate {condition}"), cfg.flights as u64);
        let records = runner::simulate(scenario, condition, cfg.flights, cfg.seed, &*b)?;
        drop(b);
        outcomes.push(outcome_counts(scenario, condition, &records));
        let reached: Vec<bool> = records
            .iter()
            .map(|r| r.outcome == Outcome::Source)
            .collect();
        let tracks: Vec<Track> = records
            .into_iter()
            .map(|r| Track {
                condition: Some(condition),
                ..r.track
            })
            .collect();

        let b = progress(
            &format!("segment {condition} (default rule, then the paper's elbow)"),
            2,
        );
        let labels = segment_tracks(&tracks, &cfg.segment, Solver::Exact, rule, cfg.seed)?;
        b.advance(1);
        let paper = segment_tracks(&tracks, &cfg.segment, Solver::Exact, Rule::Elbow, cfg.seed)?;
        drop(b);
        segmentation.push(segmentation_score(condition, &labels, &paper));
        let successful: Vec<&Track> = tracks
            .iter()
            .zip(&reached)
            .filter_map(|(t, r)| r.then_some(t))
            .collect();
        shapes.push(ShapeSummary::of(condition, &successful));
        let shown = example_flight(&tracks, &reached);
        if let (Some(t), Some(l)) = (tracks.get(shown), labels.get(shown)) {
            examples.extend(example_figures(t, l, condition, scenario));
        }
        // EER, like the paper's, is over successful flights only: its 57 measured flights all
        // reached the female, and a flight that casts until the time limit is another behaviour.
        // The EER's definition leaves `wait` samples out: the segmenter labels every sample,
        // so its labels of the samples before the first detection are dropped here.
        for ((t, l), _) in tracks
            .iter()
            .zip(&labels)
            .zip(&reached)
            .filter(|(_, reached)| **reached)
        {
            let Some(phase) = &t.phase else { continue };
            let predicted = l
                .segmentation
                .labels
                .iter()
                .zip(phase)
                .map(|(&x, &p)| (p != Phase::Wait).then_some(x));
            seg_flights.push(LabelledFlight::new(&t.flight, condition, &t.pos, predicted));
            let truth = phase.iter().map(|&p| Label::of_phase(p));
            truth_flights.push(LabelledFlight::new(&t.flight, condition, &t.pos, truth));
        }
    }

    // 3. EER.
    let eer = eer::analyse(&seg_flights, &cfg.eer);
    let eer_truth = eer::analyse(&truth_flights, &cfg.eer);

    // 4. Ablation.
    let (measured, measured_source) = match &cfg.measured {
        Some(m) => (
            m.clone(),
            "the measured-data file given with --measured".to_string(),
        ),
        None => (
            held_out_flights(cfg, scenario, progress)?,
            held_out_description(cfg),
        ),
    };
    let options = FitOptions {
        runs: cfg.fit_runs,
        seed: cfg.seed,
        ..FitOptions::default()
    };
    let b = progress("ablation fit (measured flights)", measured.len() as u64);
    let fits = fit_flights(&measured, scenario, &options, &*b)?;
    drop(b);
    let fit_report = Report::new(&fits, &measured, scenario.dt);

    // 5. Competition.
    let compete_seed = cfg.compete_options().seed;
    let cells = (cfg.compete_meanders.len()
        * mothnav_navigator::Preset::ALL.len()
        * cfg.compete_flights) as u64;
    let b = progress("strategy competition", cells);
    let compete = compete::compete(scenario, &cfg.compete_options(), &*b)?;
    drop(b);

    // 6. Figures.
    let b = progress("figures", 1);
    let mut figs = Vec::new();
    for ex in &examples {
        figs.push(figures::render(ex)?);
    }
    figs.extend(figures::eer_figures(&eer, "Segmented flights")?);
    for mut r in figures::eer_figures(&eer_truth, "Ground truth")? {
        r.name = format!("{}_truth", r.name);
        figs.push(r);
    }
    for condition in Condition::ALL {
        figs.push(figures::render(&plume_figure(
            scenario, condition, cfg.seed,
        ))?);
    }
    figs.push(figures::render(&competition_figure(&compete))?);
    drop(b);

    Ok(StudyResults {
        flights: cfg.flights,
        seed: cfg.seed,
        outcomes,
        shapes,
        release: scenario.flight.release,
        release_cage: scenario.flight.release_cage,
        segmentation,
        rule,
        eer,
        eer_truth,
        fits,
        fit_report,
        measured_source,
        fit_runs: cfg.fit_runs,
        compete,
        compete_seed,
        figures: figs,
    })
}

/// The flight Fig. 3 shows: like the paper's example, one that reached the source and both
/// surged and cast (at least a fifth of its samples casting, by the simulator's phases); failing
/// that the first successful flight, failing that the first.
fn example_flight(tracks: &[Track], reached: &[bool]) -> usize {
    let casts_enough = |t: &Track| {
        t.phase.as_ref().is_some_and(|p| {
            let casting = p.iter().filter(|&&x| x == Phase::Explore).count();
            5 * casting >= p.len()
        })
    };
    let successful = || {
        tracks
            .iter()
            .zip(reached)
            .enumerate()
            .filter(|(_, (_, r))| **r)
    };
    successful()
        .find(|(_, (t, _))| casts_enough(t))
        .or_else(|| successful().next())
        .map_or(0, |(i, _)| i)
}

fn outcome_counts(
    scenario: &Scenario,
    condition: Condition,
    records: &[FlightRecord],
) -> ConditionFlights {
    let reached = records
        .iter()
        .filter(|r| r.outcome == Outcome::Source)
        .count();
    let mean_duration_s =
        records.iter().map(|r| r.duration_s).sum::<f64>() / records.len().max(1) as f64;
    let realisations: std::collections::BTreeSet<u64> = records
        .iter()
        .map(|r| runner::plume_realisation(scenario, r.index))
        .collect();
    ConditionFlights {
        condition,
        flights: records.len(),
        reached,
        mean_duration_s,
        plume_realisations: realisations.len(),
    }
}

fn pooled(labels: &[FlightLabels]) -> Score {
    let mut score = Score::default();
    for s in labels.iter().filter_map(|l| l.score.as_ref()) {
        score.add(s);
    }
    score
}

fn segmentation_score(
    condition: Condition,
    labels: &[FlightLabels],
    paper: &[FlightLabels],
) -> ConditionSegmentation {
    let mean_k =
        labels.iter().map(|l| l.segmentation.k as f64).sum::<f64>() / labels.len().max(1) as f64;
    ConditionSegmentation {
        condition,
        score: pooled(labels),
        paper_score: pooled(paper),
        mean_k,
    }
}

/// The held-out flights: per condition, the first `measured_flights` flights of the held-out
/// configuration that reach the source (the paper's measured flights are all successful ones).
/// Four times as many are simulated; only if none of them succeeds are failures used.
fn held_out_flights(
    cfg: &StudyConfig,
    base: &Scenario,
    progress: ProgressFactory<'_>,
) -> Result<Vec<Track>, StudyError> {
    let scenario = held_out_scenario(base);
    let seed = cfg.seed.wrapping_add(1);
    let mut out = Vec::new();
    for condition in Condition::ALL {
        let n = 4 * cfg.measured_flights;
        let b = progress(&format!("held-out flights {condition}"), n as u64);
        let records = runner::simulate(&scenario, condition, n, seed, &*b)?;
        drop(b);
        let (good, rest): (Vec<FlightRecord>, Vec<FlightRecord>) = records
            .into_iter()
            .partition(|r| r.outcome == Outcome::Source);
        let good = if good.is_empty() { rest } else { good };
        out.extend(good.into_iter().take(cfg.measured_flights).map(|r| Track {
            flight: format!("{condition}-{}", r.track.flight),
            condition: Some(condition),
            ..r.track
        }));
    }
    Ok(out)
}

fn held_out_description(cfg: &StudyConfig) -> String {
    format!(
        "{} held-out flights per condition simulated with a configuration the fit does not know (acceleration bound 2.5 m/s², 1.5× sensor noise; seed {}), successful ones only",
        cfg.measured_flights,
        cfg.seed.wrapping_add(1)
    )
}

fn cylinder(scenario: &Scenario, condition: Condition) -> Option<([f64; 2], f64)> {
    (condition == Condition::Disturbed)
        .then_some(([scenario.wake.x, scenario.wake.y], scenario.wake.diameter))
}

/// Paper Fig. 3 for one flight: positions coloured by the segmentation's labels, and by the
/// simulator's phases when the track has them.
fn example_figures(
    track: &Track,
    labels: &FlightLabels,
    condition: Condition,
    scenario: &Scenario,
) -> Vec<PhaseTrack> {
    let phase = labels
        .segmentation
        .labels
        .iter()
        .map(|l| {
            if *l == Label::Explore {
                Phase::Explore
            } else {
                Phase::Exploit
            }
        })
        .collect();
    let segmented = PhaseTrack {
        name: format!("flight_{condition}"),
        title: format!(
            "Flight {} ({condition}), coloured by the segmentation's labels (k = {})",
            track.flight, labels.segmentation.k
        ),
        pos: track.pos.clone(),
        phase,
        cylinder: cylinder(scenario, condition),
    };
    let truth = track.phase.as_ref().map(|phase| PhaseTrack {
        name: format!("flight_{condition}_truth"),
        title: format!(
            "Flight {} ({condition}), coloured by the simulator's phases",
            track.flight
        ),
        phase: phase.clone(),
        ..segmented.clone()
    });
    std::iter::once(segmented).chain(truth).collect()
}

/// The concentration at z = 0 of plume realisation 0 at t = 0, with the local wind.
fn plume_figure(scenario: &Scenario, condition: Condition, seed: u64) -> PlumeSlice {
    let plume = Plume::new(&scenario.plume_setup(), condition, seed, 0);
    let t = &scenario.tunnel;
    let (nx, ny) = (180, 60);
    let values = plume.concentration_slice(0.0, nx, ny);
    let arrows = (0..15)
        .flat_map(|i| (0..5).map(move |j| (i, j)))
        .map(|(i, j)| {
            let p = [
                t.x_min + (i as f64 + 0.5) * (t.x_max - t.x_min) / 15.0,
                t.y_min + (j as f64 + 0.5) * (t.y_max - t.y_min) / 5.0,
                0.0,
            ];
            let w = plume.wind_at(p);
            ([p[0], p[1]], [w[0], w[1]])
        })
        .collect();
    PlumeSlice {
        name: format!("plume_{condition}"),
        title: format!(
            "Plume snapshot, {condition} flow: concentration at z = 0, wind arrows (1 m/s = 0.4 m)"
        ),
        x_range: (t.x_min, t.x_max),
        y_range: (t.y_min, t.y_max),
        nx,
        ny,
        values,
        cylinder: cylinder(scenario, condition),
        arrows,
    }
}

/// Success rate per strategy, one bar per meander amplitude, with the Wilson 95 % interval.
fn competition_figure(rows: &[CompeteRow]) -> CompetitionChart {
    let mut groups: Vec<String> = Vec::new();
    let mut meanders: Vec<f64> = Vec::new();
    for r in rows {
        let name = r.strategy.to_string();
        if !groups.contains(&name) {
            groups.push(name);
        }
        if !meanders.contains(&r.meander) {
            meanders.push(r.meander);
        }
    }
    let series = meanders
        .iter()
        .enumerate()
        .map(|(k, &m)| {
            let cells: Vec<&CompeteRow> = groups
                .iter()
                .filter_map(|g| {
                    rows.iter()
                        .find(|r| r.meander == m && r.strategy.to_string() == *g)
                })
                .collect();
            let shade = plotters::prelude::ViridisRGB::get_color(
                k as f64 / meanders.len().max(2).saturating_sub(1) as f64 * 0.85,
            );
            BarSeries {
                label: format!("turbulence intensity {m}"),
                colour: shade,
                values: cells.iter().map(|r| r.success_pct).collect(),
                intervals: cells.iter().map(|r| (r.ci_low, r.ci_high)).collect(),
            }
        })
        .collect();
    CompetitionChart {
        name: "competition".into(),
        title: "Strategy competition: flights reaching the source (95 % Wilson interval)".into(),
        x_label: "strategy".into(),
        y_label: "success rate (%)".into(),
        groups,
        series,
    }
}
