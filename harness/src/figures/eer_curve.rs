//! Paper Fig. 4: EER against distance from the source, mean ± std band per condition.

use super::{DrawResult, Figure, condition_colour, text};
use crate::condition::Condition;
use crate::eer::CurveRow;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The EER curves of `eer.csv`.
#[derive(Clone, Debug)]
pub struct EerCurve {
    /// File stem.
    pub name: String,
    /// Title line.
    pub title: String,
    /// Rows of both conditions (any order within a condition is sorted by distance).
    pub rows: Vec<CurveRow>,
}

impl Figure for EerCurve {
    fn name(&self) -> &str {
        &self.name
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let x_max = self.rows.iter().map(|r| r.distance_m).fold(0.1, f64::max);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, text(24))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max * 1.02, 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("distance from the source |p| (m)")
            .y_desc("EER (share of samples exploring)")
            .label_style(text(16))
            .axis_desc_style(text(18))
            .draw()?;
        for condition in Condition::ALL {
            let mut rows: Vec<&CurveRow> = self
                .rows
                .iter()
                .filter(|r| r.condition == condition)
                .collect();
            if rows.is_empty() {
                continue;
            }
            rows.sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
            let colour = condition_colour(condition);
            let upper = rows
                .iter()
                .map(|r| (r.distance_m, (r.eer_mean + r.eer_std).min(1.0)));
            let lower = rows
                .iter()
                .rev()
                .map(|r| (r.distance_m, (r.eer_mean - r.eer_std).max(0.0)));
            chart.draw_series(std::iter::once(Polygon::new(
                upper.chain(lower).collect::<Vec<_>>(),
                colour.mix(0.2).filled(),
            )))?;
            let n = rows.iter().map(|r| r.n_flights).max().unwrap_or(0);
            chart
                .draw_series(LineSeries::new(
                    rows.iter().map(|r| (r.distance_m, r.eer_mean)),
                    colour.stroke_width(3),
                ))?
                .label(format!("{condition} (mean ± std, up to {n} flights)"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                });
        }
        super::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 17)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::{render, tests::assert_valid};

    #[test]
    fn two_condition_curves_render_as_valid_png_and_svg() {
        let rows = Condition::ALL
            .iter()
            .flat_map(|&c| {
                (1..=40).map(move |j| {
                    let d = j as f64 * 0.05;
                    let lift = if c == Condition::Disturbed && d < 0.6 {
                        0.1
                    } else {
                        0.0
                    };
                    CurveRow {
                        condition: c,
                        distance_m: d,
                        eer_mean: 0.2 + 0.2 * d + lift,
                        eer_std: 0.1,
                        n_flights: 50,
                    }
                })
            })
            .collect();
        let fig = EerCurve {
            name: "eer".into(),
            title: "EER vs distance".into(),
            rows,
        };
        let r = render(&fig).unwrap();
        assert_valid(&r, fig.size());
        assert!(r.svg.contains("disturbed (mean ± std, up to 50 flights)"));
    }
}
