//! The study's figures, each rendered to both SVG and PNG with plotters.
//!
//! Every figure is a value implementing [`Figure`]: it draws itself on any plotters backend, and
//! [`render`] runs it on the SVG and the bitmap backends. Text is drawn with the DejaVu Sans font
//! shipped in `harness/assets/` (through plotters' pure-Rust `ab_glyph` feature), so PNGs need no
//! system fonts; PNG bytes are encoded with the `image` crate.

pub mod blank_distribution;
pub mod competition;
pub mod eer_curve;
pub mod eer_hist;
pub mod intermittency_map;
pub mod phase_track;
pub mod plume_slice;
pub mod sweep;

pub use blank_distribution::BlankDistribution;
pub use competition::CompetitionChart;
pub use eer_curve::EerCurve;
pub use eer_hist::EerHistogram;
pub use intermittency_map::IntermittencyMap;
pub use phase_track::PhaseTrack;
pub use plume_slice::PlumeSlice;
pub use sweep::sweep_success_chart;

use crate::condition::Condition;
use crate::eer::EerAnalysis;
use crate::output::Staged;
use crate::plume_stats::{PROBE_X, PROBE_Y, PlumeStats};
use mothnav_navigator::Phase;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

/// The font family every figure uses; registered from the shipped TTF on first render.
pub const FONT: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Result of drawing on backend `DB`.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can draw itself on any plotters backend.
pub trait Figure {
    /// File stem, e.g. `eer_vs_distance`.
    fn name(&self) -> &str;
    /// Size in pixels (width, height).
    fn size(&self) -> (u32, u32) {
        (1000, 650)
    }
    /// Draws the figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// A figure rendered to both formats.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// File stem.
    pub name: String,
    /// SVG document.
    pub svg: String,
    /// PNG file bytes.
    pub png: Vec<u8>,
}

impl Rendered {
    /// Stages `DIR/<subdir>/<name>.svg` and `.png`.
    pub fn stage(&self, staged: &mut Staged, subdir: &str) -> std::io::Result<()> {
        staged.write_bytes(&format!("{subdir}/{}.svg", self.name), self.svg.as_bytes())?;
        staged.write_bytes(&format!("{subdir}/{}.png", self.name), &self.png)
    }
}

/// A figure that could not be drawn or encoded.
#[derive(Debug, thiserror::Error)]
#[error("figure `{name}`: {message}")]
pub struct FigureError {
    /// Which figure.
    pub name: String,
    /// What went wrong.
    pub message: String,
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The shipped font is a valid TTF, checked by a test; a failure here would only lose text.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// Renders `figure` as SVG and PNG.
pub fn render(figure: &impl Figure) -> Result<Rendered, FigureError> {
    register_font();
    let name = figure.name().to_string();
    let fail = |what: &str, e: &dyn std::fmt::Display| FigureError {
        name: name.clone(),
        message: format!("{what}: {e}"),
    };
    let (w, h) = figure.size();

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail("svg", &e))?;
        figure.draw(&root).map_err(|e| fail("svg", &e))?;
        root.present().map_err(|e| fail("svg", &e))?;
    }

    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail("png", &e))?;
        figure.draw(&root).map_err(|e| fail("png", &e))?;
        root.present().map_err(|e| fail("png", &e))?;
    }
    let mut png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        &rgb,
        w,
        h,
        image::ColorType::Rgb8,
    )
    .map_err(|e| fail("png encoding", &e))?;
    Ok(Rendered { name, svg, png })
}

/// The EER figures of an analysis: `eer_vs_distance` (Fig. 4) and `eer_histogram` (Fig. 5).
pub fn eer_figures(a: &EerAnalysis, what: &str) -> Result<Vec<Rendered>, FigureError> {
    let curve = EerCurve {
        name: "eer_vs_distance".into(),
        title: format!(
            "{what}: exploration rate vs distance (±{} m annuli)",
            a.config.half_width_m
        ),
        rows: a.curve.clone(),
    };
    let samples = Condition::ALL
        .iter()
        .map(|&c| {
            (
                c,
                a.flights
                    .iter()
                    .filter(|f| f.condition == c)
                    .filter_map(|f| f.mean_eer)
                    .collect::<Vec<f64>>(),
            )
        })
        .filter(|(_, v)| !v.is_empty())
        .collect();
    let hist = EerHistogram {
        name: "eer_histogram".into(),
        title: format!("{what}: per-flight mean EER"),
        samples,
    };
    Ok(vec![render(&curve)?, render(&hist)?])
}

/// The figures of `plume-stats`: `intermittency_map` (x–y at z = 0) and `blank_durations` (the
/// blank-duration survival functions on the axis at 0.5, 1 and 2 m, log–log).
pub fn plume_stats_figures(s: &PlumeStats, dt: f64) -> Result<Vec<Rendered>, FigureError> {
    let (xs, ys) = (PROBE_X.to_vec(), PROBE_Y.to_vec());
    let values = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| [x, y, 0.0]))
        .map(|p| s.probe(p).map_or(f64::NAN, |p| p.intermittency))
        .collect();
    let map = IntermittencyMap {
        name: "intermittency_map".into(),
        title: format!(
            "{} plume: share of samples with odor detected, z = 0 ({:.0} s)",
            s.condition, s.seconds
        ),
        xs,
        ys,
        values,
    };
    let series = [0.5, 1.0, 2.0]
        .iter()
        .filter_map(|&x| s.probe([x, 0.0, 0.0]))
        .map(|p| (format!("x = {} m", p.position[0]), p.blanks_s.clone()))
        .collect();
    let blanks = BlankDistribution {
        name: "blank_durations".into(),
        title: format!(
            "{} plume: blank durations on the axis (y = z = 0)",
            s.condition
        ),
        series,
        dt,
    };
    Ok(vec![render(&map)?, render(&blanks)?])
}

/// Colour of a flow condition: undisturbed blue, disturbed brown (as the paper's Fig. 5).
pub fn condition_colour(condition: Condition) -> RGBColor {
    match condition {
        Condition::Undisturbed => RGBColor(31, 119, 180),
        Condition::Disturbed => RGBColor(166, 86, 40),
    }
}

/// Colour of a phase: explore red, exploit blue, wait grey (as the paper's Fig. 3).
pub fn phase_colour(phase: Phase) -> RGBColor {
    match phase {
        Phase::Explore => RGBColor(214, 39, 40),
        Phase::Exploit => RGBColor(31, 119, 180),
        Phase::Wait => RGBColor(150, 150, 150),
    }
}

/// Draws the chart's series legend in the house style: a white, black-bordered box at
/// `position` with text of `size` px.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(text(size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

/// Text style of a given pixel size in the figure font.
/// A vertical Viridis colour bar filling `area`: `steps` bands evenly spanning `range` on a
/// labelled value axis, band `k` coloured at `level(k)` ∈ [0, 1] of the map.
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: std::ops::Range<f64>,
    label: &str,
    steps: usize,
    level: impl Fn(usize) -> f64,
) -> DrawResult<DB> {
    let mut cb = ChartBuilder::on(area)
        .margin_top(12)
        .margin_bottom(62)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, range.clone())?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style(text(14))
        .axis_desc_style(text(16))
        .draw()?;
    let span = range.end - range.start;
    cb.draw_series((0..steps).map(|k| {
        let (a, b) = (
            range.start + span * k as f64 / steps as f64,
            range.start + span * (k + 1) as f64 / steps as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            ViridisRGB::get_color(level(k)).filled(),
        )
    }))?;
    Ok(())
}

pub(crate) fn text(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().into()
}

/// `[lo, hi]` widened by `pad` of its span on each side (and made non-empty).
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> std::ops::Range<f64> {
    let span = (hi - lo).max(1e-9);
    (lo - pad * span)..(hi + pad * span)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Checks that a rendered figure is a decodable PNG of the stated size and a parseable SVG
    /// document with an `<svg>` root and drawn content.
    pub(crate) fn assert_valid(r: &Rendered, size: (u32, u32)) {
        assert!(
            r.png.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{}: no PNG signature",
            r.name
        );
        let img = image::load_from_memory_with_format(&r.png, image::ImageFormat::Png)
            .expect("PNG decodes");
        assert_eq!((img.width(), img.height()), size);
        let rgb = img.to_rgb8();
        let non_white = rgb.pixels().filter(|p| p.0 != [255, 255, 255]).count();
        assert!(
            non_white > 1000,
            "{}: PNG nearly blank ({non_white} drawn pixels)",
            r.name
        );
        let doc = roxmltree::Document::parse(&r.svg).expect("SVG is well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let drawn = doc
            .descendants()
            .filter(|n| {
                matches!(
                    n.tag_name().name(),
                    "polyline" | "rect" | "circle" | "polygon" | "path"
                )
            })
            .count();
        assert!(drawn > 5, "{}: SVG has only {drawn} shapes", r.name);
        assert!(
            doc.descendants().any(|n| n.tag_name().name() == "text"),
            "{}: SVG has no text",
            r.name
        );
    }

    #[test]
    fn the_shipped_font_parses() {
        assert!(plotters::style::register_font("test-font", FontStyle::Normal, FONT_BYTES).is_ok());
    }
}
