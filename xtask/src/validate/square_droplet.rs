//! `square-droplet` (Morris 2000): a square of side 0.4 relaxes into a circle under surface
//! tension. The circularity of the 0.5 contour of the Shepard-normalised colour at the end, and
//! the contour's area against the square's (0.16) over the whole run.

use super::phases::run_with_phase_stats;
use super::{Check, Ctx, Metric, Outcome};
use anyhow::Result;
use sph_cli::plot::{line_plot, Series, Style};

const AREA: f64 = 0.16;

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let (report, stats) = run_with_phase_stats(case, &ctx.dir.join("run"), ctx.threads, 1)?;
    let last = stats.last().cloned();
    let c_end = last.as_ref().map(|s| s.circularity).unwrap_or(f64::NAN);
    // the first sample is the initial square itself; its contour is a rounded square
    let dev = stats
        .iter()
        .map(|s| 100.0 * (s.contour_area / AREA - 1.0))
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    let mut out = Outcome {
        summary: Some(report.summary),
        ..Default::default()
    };
    let (cb, ab) = if ctx.full { (0.98, 2.0) } else { (0.95, 5.0) };
    out.metrics.push(Metric::new(
        "circularity_end",
        c_end,
        "",
        3,
        "≥ 0.98 at --full (side/dx ≥ 40); CI coarse ≥ 0.95",
    ));
    out.metrics.push(Metric::new(
        "contour_area_max_deviation",
        dev,
        "%",
        1,
        "within ±2 % of 0.16 throughout at --full; CI coarse ±5 %",
    ));
    out.checks.push(Check::new(
        format!("circularity at t = {} s ≥ {cb}: {c_end:.4}", case.time.end),
        c_end >= cb,
    ));
    out.checks.push(Check::new(
        format!("contour area within {ab} % of the square's throughout: worst {dev:+.2} %"),
        dev.abs() <= ab,
    ));
    line_plot(
        &ctx.dir.join("circularity.png"),
        "Square droplet: circularity and area of the 0.5 colour contour",
        "t (s)",
        "circularity, area / 0.16",
        &[
            Series {
                label: "circularity".into(),
                points: stats.iter().map(|s| (s.t, s.circularity)).collect(),
                style: Style::Line,
            },
            Series {
                label: "contour area / 0.16".into(),
                points: stats.iter().map(|s| (s.t, s.contour_area / AREA)).collect(),
                style: Style::Line,
            },
            Series {
                label: "1".into(),
                points: vec![(0.0, 1.0), (case.time.end, 1.0)],
                style: Style::Dashed,
            },
        ],
    )?;
    out.plots.push((
        "Circularity and contour area".into(),
        "circularity.png".into(),
    ));
    Ok(out)
}
