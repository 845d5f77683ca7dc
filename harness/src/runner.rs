//! Many flights in parallel, grouped onto shared plume realisations.
//!
//! Flights `0..n` are split into groups of `flight.flights_per_plume` consecutive flights; group
//! `g` flies in plume realisation `g` (streams `(seed, Wind, g)` and `(seed, Puffs, g)`), all its
//! navigators stepped together in one plume with one batch concentration query per tick — as
//! MothPy does. `flights_per_plume = 1` gives every flight its own plume. Flight `i`'s navigator
//! and sensor use stream index `i` whatever the grouping, and groups run in parallel (rayon) but
//! are collected in index order, so the output is identical for any thread count.

use crate::condition::Condition;
use crate::flight::{Flight, FlightRecord};
use crate::plume::Plume;
use crate::scenario::{Scenario, ScenarioError};
use indicatif::ProgressBar;
use rayon::prelude::*;

/// Simulates `flights` flights released at the scenario's release point in `condition`.
///
/// `scenario` must have passed [`Scenario::validate`]; its flight and sensor settings are
/// checked here (errors name the key). `progress`, if given, advances by one per finished flight.
pub fn simulate(
    scenario: &Scenario,
    condition: Condition,
    flights: usize,
    seed: u64,
    progress: Option<&ProgressBar>,
) -> Result<Vec<FlightRecord>, ScenarioError> {
    simulate_from(scenario, condition, scenario.flight.release, flights, seed, progress)
}

/// As [`simulate`], but every flight starts at rest at `release` (m, source-centred frame),
/// e.g. the first point of a measured flight.
pub fn simulate_from(
    scenario: &Scenario,
    condition: Condition,
    release: [f64; 3],
    flights: usize,
    seed: u64,
    progress: Option<&ProgressBar>,
) -> Result<Vec<FlightRecord>, ScenarioError> {
    validate_flight(scenario)?;
    if !scenario.tunnel.contains(release) {
        return Err(ScenarioError::Invalid {
            key: "flight.release".into(),
            message: format!("release point {release:?} m is outside the tunnel"),
        });
    }
    let per_plume = scenario.flight.flights_per_plume.max(1);
    let groups: Vec<usize> = (0..flights.div_ceil(per_plume)).collect();
    let results: Vec<Result<Vec<FlightRecord>, ScenarioError>> = groups
        .into_par_iter()
        .map(|g| {
            let first = g * per_plume;
            let last = (first + per_plume).min(flights);
            fly_group(scenario, condition, release, seed, g as u64, first..last, progress)
        })
        .collect();
    let mut records = Vec::with_capacity(flights);
    for group in results {
        records.extend(group?);
    }
    Ok(records)
}

/// Checks the settings this module owns: `[sensor]` and `[flight]` (keys named in errors).
pub fn validate_flight(scenario: &Scenario) -> Result<(), ScenarioError> {
    scenario.sensor.validate()?;
    scenario.flight.validate(scenario.dt, &scenario.tunnel)
}

/// Flies flights `indices` together in plume realisation `realisation` until all have ended.
fn fly_group(
    scenario: &Scenario,
    condition: Condition,
    release: [f64; 3],
    seed: u64,
    realisation: u64,
    indices: std::ops::Range<usize>,
    progress: Option<&ProgressBar>,
) -> Result<Vec<FlightRecord>, ScenarioError> {
    let mut flights: Vec<Flight> =
        indices.map(|i| Flight::new(scenario, condition, release, seed, i)).collect::<Result<_, _>>()?;
    let mut plume = Plume::new(scenario, condition, seed, realisation);
    // Indices (into `flights`) of those still flying, and their positions and concentrations.
    let mut active: Vec<usize> = (0..flights.len()).collect();
    let mut points = Vec::with_capacity(flights.len());
    let mut conc = Vec::with_capacity(flights.len());
    while !active.is_empty() {
        points.clear();
        points.extend(active.iter().map(|&k| flights[k].position()));
        conc.resize(points.len(), 0.0);
        plume.concentrations(&points, &mut conc);
        for (&k, (&p, &c)) in active.iter().zip(points.iter().zip(&conc)) {
            if flights[k].step(c, plume.wind_at(p)).is_some() {
                if let Some(bar) = progress {
                    bar.inc(1);
                }
            }
        }
        active.retain(|&k| flights[k].outcome().is_none());
        if !active.is_empty() {
            plume.step();
        }
    }
    // Every flight has an outcome here, so `finish` returns `Some` for each.
    Ok(flights.into_iter().filter_map(Flight::finish).collect())
}

/// Writes the per-flight summaries as CSV: `flight,outcome,duration_s,path_length_m,
/// relative_time` (`relative_time` empty when undefined, i.e. the source was not reached).
pub fn write_flights_csv(w: &mut dyn std::io::Write, records: &[FlightRecord]) -> std::io::Result<()> {
    writeln!(w, "flight,outcome,duration_s,path_length_m,relative_time")?;
    for r in records {
        write!(w, "{},{},{:.4},{:.5},", r.track.flight, r.outcome.as_str(), r.duration_s, r.path_length_m)?;
        match r.relative_time {
            Some(rt) => writeln!(w, "{rt:.4}")?,
            None => writeln!(w)?,
        }
    }
    Ok(())
}
