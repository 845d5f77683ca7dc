//! The strategy competition as a grouped bar chart: one group per strategy, one bar per series
//! (e.g. flow condition), with optional ± error bars.

use super::{DrawResult, Figure, text};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One series of bars (one value per group).
#[derive(Clone, Debug)]
pub struct BarSeries {
    /// Legend label.
    pub label: String,
    /// Bar colour.
    pub colour: RGBColor,
    /// Bar height per group.
    pub values: Vec<f64>,
    /// Error bar per group as (lower, upper) ends, e.g. a confidence interval (empty: none).
    pub intervals: Vec<(f64, f64)>,
}

/// A grouped bar chart.
#[derive(Clone, Debug)]
pub struct CompetitionChart {
    /// File stem.
    pub name: String,
    /// Title line.
    pub title: String,
    /// Label of the group axis.
    pub x_label: String,
    /// Label of the value axis, with units.
    pub y_label: String,
    /// Group (strategy) names along the x axis.
    pub groups: Vec<String>,
    /// The series, drawn side by side within each group.
    pub series: Vec<BarSeries>,
}

impl Figure for CompetitionChart {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (1200, 650)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let n = self.groups.len().max(1);
        let tops = self.series.iter().flat_map(|s| {
            s.values
                .iter()
                .chain(s.intervals.iter().map(|i| &i.1))
                .copied()
        });
        let y_max = tops.fold(0.0, f64::max).max(1e-9) * 1.12;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, text(24))
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(75)
            .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..y_max)?;
        let groups = self.groups.clone();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&move |x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    groups.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(text(16))
            .axis_desc_style(text(18))
            .draw()?;
        let k = self.series.len().max(1) as f64;
        let width = 0.8 / k;
        for (s_idx, s) in self.series.iter().enumerate() {
            let colour = s.colour;
            let left = |g: usize| g as f64 - 0.4 + s_idx as f64 * width;
            chart
                .draw_series(s.values.iter().enumerate().map(|(g, &v)| {
                    Rectangle::new(
                        [(left(g) + 0.05 * width, 0.0), (left(g) + 0.95 * width, v)],
                        colour.filled(),
                    )
                }))?
                .label(&s.label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 16, y + 6)], colour.filled())
                });
            for (g, &(lo, hi)) in s.intervals.iter().enumerate() {
                let c = left(g) + 0.5 * width;
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(c, lo), (c, hi)],
                    BLACK.stroke_width(2),
                )))?;
            }
        }
        super::draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 16)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::{render, tests::assert_valid};

    #[test]
    fn grouped_bars_render_as_valid_png_and_svg() {
        let fig = CompetitionChart {
            name: "competition".into(),
            title: "Strategy competition".into(),
            x_label: "strategy".into(),
            y_label: "success rate (share of flights)".into(),
            groups: vec![
                "liberzon".into(),
                "benelli".into(),
                "carde_final_sweeps".into(),
            ],
            series: vec![
                BarSeries {
                    label: "undisturbed".into(),
                    colour: RGBColor(31, 119, 180),
                    values: vec![0.8, 0.7, 0.5],
                    intervals: vec![(0.75, 0.85), (0.66, 0.74), (0.44, 0.56)],
                },
                BarSeries {
                    label: "disturbed".into(),
                    colour: RGBColor(166, 86, 40),
                    values: vec![0.6, 0.65, 0.4],
                    intervals: vec![],
                },
            ],
        };
        let r = render(&fig).unwrap();
        assert_valid(&r, fig.size());
        assert!(r.svg.contains("carde_final_sweeps"));
    }
}
