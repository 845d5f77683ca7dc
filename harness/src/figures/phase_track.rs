//! Paper Fig. 3: one flight coloured by phase, as a top view (x–y) and a side view (x–z).

use super::{DrawResult, Figure, padded, phase_colour, text};
use mothnav_navigator::Phase;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Smallest half-span of the crosswind and vertical axes, m.
const MIN_HALF_SPAN: f64 = 0.1;

/// A flight's positions with one phase per sample, plus the markers of the tunnel.
#[derive(Clone, Debug)]
pub struct PhaseTrack {
    /// File stem.
    pub name: String,
    /// Title line.
    pub title: String,
    /// Positions in the source-centred frame, m.
    pub pos: Vec<[f64; 3]>,
    /// Phase of each sample (same length as `pos`).
    pub phase: Vec<Phase>,
    /// Cylinder centre (x, y) and diameter, m, when the flow is disturbed.
    pub cylinder: Option<([f64; 2], f64)>,
}

impl PhaseTrack {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        axis: usize,
        label: &str,
    ) -> DrawResult<DB> {
        let xs = self.pos.iter().map(|p| p[0]).chain([0.0]);
        let vs = self.pos.iter().map(|p| p[axis]).chain([0.0]);
        let (x0, x1) = min_max(xs);
        let (v0, v1) = min_max(vs);
        // At least ±MIN_HALF_SPAN around the centre, so a straight flight's jitter is not blown up.
        let centre = 0.5 * (v0 + v1);
        let (v0, v1) = (
            v0.min(centre - MIN_HALF_SPAN),
            v1.max(centre + MIN_HALF_SPAN),
        );
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!(
                    "{} view",
                    if axis == 1 {
                        "top (x–y)"
                    } else {
                        "side (x–z)"
                    }
                ),
                text(22),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(padded(x0.min(-0.25), x1, 0.04), padded(v0, v1, 0.08))?;
        chart
            .configure_mesh()
            .x_desc("x, downwind (m)")
            .y_desc(label)
            .label_style(text(16))
            .axis_desc_style(text(18))
            .light_line_style(WHITE)
            .draw()?;
        for phase in [Phase::Wait, Phase::Exploit, Phase::Explore] {
            let colour = phase_colour(phase);
            let points: Vec<(f64, f64)> = self
                .pos
                .iter()
                .zip(&self.phase)
                .filter(|(_, p)| **p == phase)
                .map(|(q, _)| (q[0], q[axis]))
                .collect();
            if points.is_empty() {
                continue;
            }
            chart
                .draw_series(
                    points
                        .into_iter()
                        .map(|c| Circle::new(c, 2, colour.filled())),
                )?
                .label(phase.as_str())
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, colour.filled()));
        }
        if let Some(([cx, cy], d)) = self.cylinder {
            let grey = RGBColor(80, 80, 80);
            if axis == 1 {
                // The cylinder's cross-section, drawn as a polygon to stay round in data units.
                let ring = (0..32).map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 32.0;
                    (cx + 0.5 * d * a.cos(), cy + 0.5 * d * a.sin())
                });
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        ring.collect::<Vec<_>>(),
                        grey.filled(),
                    )))?
                    .label("cylinder")
                    .legend(move |(x, y)| {
                        Rectangle::new([(x + 3, y - 5), (x + 13, y + 5)], grey.filled())
                    });
            } else {
                let (lo, hi) = (chart.y_range().start, chart.y_range().end);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(cx - 0.5 * d, lo), (cx + 0.5 * d, hi)],
                    grey.mix(0.6).filled(),
                )))?;
            }
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                9,
                BLACK.filled(),
            )))?
            .label("source")
            .legend(|(x, y)| TriangleMarker::new((x + 8, y), 6, BLACK.filled()));
        super::draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 16)?;
        Ok(())
    }
}

impl Figure for PhaseTrack {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (1400, 620)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(&self.title, text(26))?;
        let panels = root.split_evenly((1, 2));
        self.panel(&panels[0], 1, "y, crosswind (m)")?;
        self.panel(&panels[1], 2, "z, vertical (m)")
    }
}

/// Smallest and largest value (0, 0 when empty).
pub(crate) fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
        .unwrap_or((0.0, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::{render, tests::assert_valid};

    #[test]
    fn a_zigzag_flight_renders_as_valid_png_and_svg() {
        let n = 300;
        let pos: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let s = i as f64 / n as f64;
                [
                    2.0 * (1.0 - s),
                    0.15 * (20.0 * s).sin(),
                    0.05 * (7.0 * s).cos(),
                ]
            })
            .collect();
        let phase = (0..n)
            .map(|i| {
                if i < 10 {
                    Phase::Wait
                } else if (i / 40) % 2 == 0 {
                    Phase::Exploit
                } else {
                    Phase::Explore
                }
            })
            .collect();
        let fig = PhaseTrack {
            name: "flight".into(),
            title: "Flight 0 (disturbed)".into(),
            pos,
            phase,
            cylinder: Some(([-0.2, 0.0], 0.05)),
        };
        let r = render(&fig).unwrap();
        assert_valid(&r, fig.size());
        assert!(r.svg.contains("explore") && r.svg.contains("x, downwind (m)"));
    }
}
