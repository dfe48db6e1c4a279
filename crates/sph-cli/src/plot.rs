//! PNG line plots: the oil diagnostics of a run, the sweep comparisons and the validation
//! reports.
//!
//! Text is rendered with the DejaVu Sans font embedded in the binary (the `dejavu` crate), so
//! plots look the same on every machine and need no system fonts. Files are written atomically:
//! the image is encoded into a temporary file next to the target, synced and renamed over it.

use std::fs;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use sph_sim::output::atomic::write_atomic_via;
use sph_sim::output::CsvTable;
use sph_sim::RunReport;

/// The oil plots of a finished run with oil, beside its tables: `oil_profile.png` (the final
/// oil thickness along x, from `oil_profile.csv`) and `oil.png` (the passing share of every
/// gate against time, from `oil.csv`, with the under/over split of a boom). Nothing for a
/// case without oil.
pub fn oil_plots(report: &RunReport) -> Result<()> {
    let out = &report.out_dir;
    let profile_path = out.join("oil_profile.csv");
    if !profile_path.is_file() {
        return Ok(());
    }
    let profile = CsvTable::read(&profile_path)
        .with_context(|| format!("reading {}", profile_path.display()))?;
    let (x, thick) = (
        profile.column("x").unwrap_or_default(),
        profile.column("thickness").unwrap_or_default(),
    );
    let oil = &report.oil;
    let t_end = oil.rows().last().map_or(f64::NAN, |r| r[0]);
    line_plot(
        &out.join("oil_profile.png"),
        &format!("Oil thickness along x at t = {t_end:.2} s"),
        "x (m)",
        "oil thickness (m)",
        &[Series::new(
            "",
            x.into_iter().zip(thick).collect(),
            Style::Line,
        )],
    )?;
    let t = oil.column("t").unwrap_or_default();
    let series: Vec<Series> = oil
        .header()
        .iter()
        .filter(|h| h.ends_with("_percent"))
        .filter_map(|h| {
            let v = oil.column(h)?;
            let label = h.trim_end_matches("_percent").replace('_', " ");
            Some(Series::new(
                label,
                t.iter().copied().zip(v).collect(),
                Style::Line,
            ))
        })
        .collect();
    if !series.is_empty() {
        line_plot(
            &out.join("oil.png"),
            "Oil past the gates (share of the oil mass)",
            "t (s)",
            "oil past the gate (%)",
            &series,
        )?;
    }
    Ok(())
}

/// Width of every plot, in pixels.
pub const WIDTH: u32 = 900;
/// Height of every plot, in pixels.
pub const HEIGHT: u32 = 600;

/// The font family used for all text; registered with plotters on first use.
pub(crate) const FONT: &str = "sans-serif";

/// Distinct, colour-blind friendly series colours (the Tableau 10 palette).
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points, in order.
    Line,
    /// A filled circle at each point, no line (typically reference or experimental data).
    Markers,
    /// A dashed line through the points, in order.
    Dashed,
}

/// One named data series of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: String,
    /// The `(x, y)` points. Points with a non-finite coordinate are skipped and break a line.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn.
    pub style: Style,
}

impl Series {
    /// Convenience constructor.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
        }
    }
}

/// Draws `series` into a 900×600 PNG at `path` (written atomically; parent directories are
/// created).
///
/// The plot has a title, axis labels, a mesh, and a legend (for series with a non-empty label);
/// each series gets its own colour. The axis ranges span all finite points of all series plus
/// 5 % padding on each side. Non-finite points are skipped (and split a line into pieces); with
/// no finite point at all the axes default to `[0, 1]`, so an empty plot is still produced.
///
/// # Errors
///
/// If the font cannot be registered, drawing fails, or the file cannot be written.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    register_fonts()?;

    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    // the image crate picks the encoder from the extension of the temporary name
    write_atomic_via(path, "png", |tmp| {
        draw(tmp, title, x_label, y_label, series)
    })
    .with_context(|| format!("writing plot {}", path.display()))
}

/// Registers the embedded DejaVu fonts once per process.
pub(crate) fn register_fonts() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let fonts: [(FontStyle, &'static [u8]); 4] = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
                (FontStyle::Italic, dejavu::sans::oblique()),
                (FontStyle::Oblique, dejavu::sans::oblique()),
            ];
            for (style, bytes) in fonts {
                plotters::style::register_font(FONT, style, bytes)
                    .map_err(|_| "cannot register the embedded DejaVu font".to_string())?;
            }
            Ok(())
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

/// Axis range of finite values `lo..hi` with 5 % padding; degenerate ranges are widened.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let (a, b) = if hi > lo {
        // Halving first keeps the span finite even for values near ±f64::MAX.
        let pad = 0.1 * (0.5 * hi - 0.5 * lo);
        (lo - pad, hi + pad)
    } else {
        // All values equal: centre a small window on the value.
        let half = if lo != 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - half, lo + half)
    };
    // Padding past the largest float would give an infinite axis: clamp to the data instead.
    let a = if a.is_finite() { a } else { lo };
    let b = if b.is_finite() { b } else { hi };
    (a, b)
}

/// Maximal runs of consecutive finite points.
fn finite_segments(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut segments = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            segments.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments
}

/// Picks the plot corner for the legend that hides the fewest data points (upper right on a
/// tie, then upper left, lower right, lower left).
fn legend_position(series: &[Series], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let labelled = series.iter().filter(|s| !s.label.is_empty()).count() as f64;
    // Rough legend size as a fraction of the plotting area (about 480 px high, 780 px wide).
    let w = 0.35;
    let h = ((labelled * 20.0 + 16.0) / 480.0).min(0.9);
    let candidates = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0, 1.0 - h, 1.0),
        (SeriesLabelPosition::UpperLeft, 0.0, w, 1.0 - h, 1.0),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 1.0, 0.0, h),
        (SeriesLabelPosition::LowerLeft, 0.0, w, 0.0, h),
    ];
    let fractions: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| ((p.0 - x.0) / (x.1 - x.0), (p.1 - y.0) / (y.1 - y.0)))
        .collect();
    let mut best = SeriesLabelPosition::UpperRight;
    let mut best_count = usize::MAX;
    for (pos, x0, x1, y0, y1) in candidates {
        let count = fractions
            .iter()
            .filter(|(fx, fy)| (x0..=x1).contains(fx) && (y0..=y1).contains(fy))
            .count();
        if count < best_count {
            best = pos;
            best_count = count;
        }
    }
    best
}

/// The chart [`draw`] draws into.
type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws one series (each finite piece of it) with its legend entry; whether it has a label.
fn draw_series<'a>(chart: &mut Chart<'a, 'a>, s: &'a Series, colour: RGBColor) -> Result<bool> {
    let mut any_label = false;
    let mut pieces = finite_segments(&s.points);
    // Draw at least once (possibly nothing) so that every labelled series has a legend
    // entry, even one without finite points.
    if pieces.is_empty() {
        pieces.push(Vec::new());
    }
    let mut first = true;
    for piece in pieces {
        let anno = match s.style {
            Style::Line => chart
                .draw_series(LineSeries::new(piece, colour.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(piece, 8, 5, colour.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?,
            Style::Markers => chart
                .draw_series(
                    piece
                        .into_iter()
                        .map(|p| Circle::new(p, 3, colour.filled())),
                )
                .map_err(|e| anyhow!("{e}"))?,
        };
        if first && !s.label.is_empty() {
            any_label = true;
            let anno = anno.label(s.label.as_str());
            let stroke = colour.stroke_width(2);
            match s.style {
                Style::Line => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke));
                }
                Style::Dashed => {
                    anno.legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (7, 0)], stroke)
                            + PathElement::new(vec![(13, 0), (20, 0)], stroke)
                    });
                }
                Style::Markers => {
                    anno.legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
                }
            }
        }
        first = false;
    }
    Ok(any_label)
}

/// Renders the plot into the PNG file `target`.
fn draw(target: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<()> {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let x_range = padded_range(all().filter(|p| p.1.is_finite()).map(|p| p.0));
    let y_range = padded_range(all().filter(|p| p.0.is_finite()).map(|p| p.1));

    let root = BitMapBackend::new(target, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;

    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 26))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(|e| anyhow!("{e}"))?;

    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style((FONT, 18))
        .label_style((FONT, 14))
        .max_light_lines(4)
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(200, 200, 200))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;

    let mut any_label = false;
    for (i, s) in series.iter().enumerate() {
        any_label |= draw_series(&mut chart, s, COLOURS[i % COLOURS.len()])?;
    }

    if any_label {
        chart
            .configure_series_labels()
            .label_font((FONT, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .position(legend_position(series, x_range, y_range))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }

    root.present().map_err(|e| anyhow!("{e}"))?;
    drop(chart);
    drop(root);
    if !target.exists() {
        bail!("the PNG encoder did not produce {}", target.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicU64, Ordering};

    struct TmpDir(PathBuf);

    impl TmpDir {
        fn new(tag: &str) -> Self {
            static N: AtomicU64 = AtomicU64::new(0);
            let d = std::env::temp_dir().join(format!(
                "boomsph-plot-{tag}-{}-{}",
                std::process::id(),
                N.fetch_add(1, Ordering::Relaxed)
            ));
            let _ = fs::remove_dir_all(&d);
            fs::create_dir_all(&d).unwrap();
            TmpDir(d)
        }
    }

    impl Drop for TmpDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    /// Checks the PNG signature and the IHDR size; returns the directory's entry count.
    fn assert_png(path: &Path) {
        let bytes = fs::read(path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), (WIDTH, HEIGHT));
        let entries = fs::read_dir(path.parent().unwrap()).unwrap().count();
        assert_eq!(entries, 1, "temporary file left behind");
    }

    #[test]
    fn plots_all_styles() {
        let dir = TmpDir::new("styles");
        let path = dir.0.join("sub").join("plot.png");
        let xs: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let series = vec![
            Series::new(
                "sin",
                xs.iter().map(|&x| (x, x.sin())).collect(),
                Style::Line,
            ),
            Series::new(
                "cos (dashed)",
                xs.iter().map(|&x| (x, x.cos())).collect(),
                Style::Dashed,
            ),
            Series::new(
                "reference",
                xs.iter().step_by(5).map(|&x| (x, 0.5 * x.sin())).collect(),
                Style::Markers,
            ),
        ];
        line_plot(&path, "Test plot", "t (s)", "value (m)", &series).unwrap();
        assert_png(&path);
        // Overwriting works too.
        line_plot(&path, "Again", "x", "y", &series[..1]).unwrap();
        assert_png(&path);
    }

    #[test]
    fn handles_empty_and_nan() {
        let dir = TmpDir::new("nan");
        let path = dir.0.join("nan.png");
        let series = vec![
            Series::new("empty", vec![], Style::Line),
            Series::new(
                "gappy",
                vec![
                    (0.0, 1.0),
                    (1.0, f64::NAN),
                    (2.0, 3.0),
                    (3.0, 2.0),
                    (f64::INFINITY, 0.0),
                ],
                Style::Line,
            ),
            Series::new("all nan", vec![(f64::NAN, f64::NAN)], Style::Markers),
            Series::new("", vec![(1.5, 1.5)], Style::Markers),
        ];
        line_plot(&path, "NaN", "x", "y", &series).unwrap();
        assert_png(&path);

        let path2 = dir.0.join("none.png");
        line_plot(&path2, "Nothing", "x", "y", &[]).unwrap();
        assert!(path2.exists());
        let path3 = dir.0.join("const.png");
        line_plot(
            &path3,
            "Constant",
            "x",
            "y",
            &[Series::new("c", vec![(1.0, 5.0), (1.0, 5.0)], Style::Line)],
        )
        .unwrap();
        assert!(path3.exists());
    }

    #[test]
    fn ranges_are_padded() {
        assert_eq!(padded_range([0.0, 10.0].into_iter()), (-0.5, 10.5));
        assert_eq!(padded_range([f64::NAN].into_iter()), (0.0, 1.0));
        assert_eq!(padded_range(std::iter::empty()), (0.0, 1.0));
        assert_eq!(padded_range([0.0, 0.0].into_iter()), (-1.0, 1.0));
        assert_eq!(padded_range([2.0].into_iter()), (1.9, 2.1));
        let (a, b) = padded_range([-f64::MAX, f64::MAX].into_iter());
        assert!(a.is_finite() && b.is_finite() && a < b);
    }

    #[test]
    fn segments_split_at_non_finite() {
        let s = finite_segments(&[(0.0, 0.0), (1.0, f64::NAN), (2.0, 2.0), (3.0, 3.0)]);
        assert_eq!(s, vec![vec![(0.0, 0.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(finite_segments(&[]).is_empty());
    }
}
