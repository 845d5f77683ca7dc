//! A merged sweep's success rates: one group of bars per combination of swept key values, one
//! bar per condition and strategy, with the 95 % Wilson interval.

use super::competition::{BarSeries, CompetitionChart};
use crate::condition::Condition;
use crate::sweep::merge::CellSummary;
use crate::sweep::plan::Plan;
use plotters::style::Palette;

/// The `success` chart of a merged sweep.
pub fn sweep_success_chart(plan: &Plan, cells: &[CellSummary]) -> CompetitionChart {
    let label = |c: &CellSummary| {
        let parts: Vec<String> = plan
            .keys
            .iter()
            .zip(&c.values)
            .map(|(k, v)| format!("{}={v}", short_key(&k.name)))
            .collect();
        if parts.is_empty() {
            "all flights".to_string()
        } else {
            parts.join(", ")
        }
    };
    let mut groups: Vec<String> = Vec::new();
    let mut kinds: Vec<(Condition, String)> = Vec::new();
    for c in cells {
        let g = label(c);
        if !groups.contains(&g) {
            groups.push(g);
        }
        let kind = (c.condition, c.strategy.clone());
        if !kinds.contains(&kind) {
            kinds.push(kind);
        }
    }
    let series = kinds
        .iter()
        .enumerate()
        .map(|(i, (condition, strategy))| {
            let of_kind: Vec<Option<&CellSummary>> = groups
                .iter()
                .map(|g| {
                    cells.iter().find(|c| {
                        c.condition == *condition && c.strategy == *strategy && label(c) == *g
                    })
                })
                .collect();
            let (r, g, b) =
                plotters::style::Palette99::COLORS[i % plotters::style::Palette99::COLORS.len()];
            BarSeries {
                label: format!("{condition}, {strategy}"),
                colour: plotters::style::RGBColor(r, g, b),
                values: of_kind
                    .iter()
                    .map(|c| c.map_or(0.0, |c| c.success_pct))
                    .collect(),
                intervals: of_kind
                    .iter()
                    .map(|c| c.map_or((0.0, 0.0), |c| (c.ci_low, c.ci_high)))
                    .collect(),
            }
        })
        .collect();
    let keys: Vec<&str> = plan.keys.iter().map(|k| k.name.as_str()).collect();
    CompetitionChart {
        name: "success".into(),
        title: format!(
            "Sweep: flights reaching the source ({} per cell, 95 % Wilson interval)",
            plan.flights_per_cell
        ),
        x_label: if keys.is_empty() {
            "cell".into()
        } else {
            keys.join(", ")
        },
        y_label: "success rate (%)".into(),
        groups,
        series,
    }
}

/// The last part of a dotted key (`turbulence_intensity` for `wind.turbulence_intensity`).
fn short_key(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}
