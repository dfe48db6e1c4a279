//! `square-droplet` (Morris 2000): a square of side 0.4 relaxes into a circle under surface
//! tension. The circularity of the 0.5 contour of the Shepard-normalised colour at the end, and
//! the contour's area against the square's (0.16) over the whole run.

use super::phases::run_with_phase_stats;
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_cli::plot::{Series, Style};

const AREA: f64 = 0.16;

/// The circularity of the contour at the end.
const CIRCULARITY: ByResolution = ByResolution {
    full: Bound::at_least("circularity", 0.98, ""),
    coarse: Bound::at_least("circularity", 0.95, ""),
};

/// The contour area's largest deviation from the square's (%).
const AREA_DEVIATION: ByResolution = ByResolution {
    full: Bound::within("contour area deviation", 0.0, 2.0, "%"),
    coarse: Bound::within("contour area deviation", 0.0, 5.0, "%"),
};

/// Runs `square-droplet` (the case of `ctx`) and returns its outcome.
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
    let mut out = Outcome::new(report.summary);
    let (cb, ab) = (CIRCULARITY.at(ctx.full), AREA_DEVIATION.at(ctx.full));
    out.metric(
        "circularity_end",
        c_end,
        "",
        3,
        &CIRCULARITY.targets("side/dx ≥ 40"),
    )
    .against(1.0);
    out.metric(
        "contour_area_max_deviation",
        dev,
        "%",
        1,
        &format!(
            "{} of {AREA} throughout at --full; CI coarse {}",
            AREA_DEVIATION.full.limit(),
            AREA_DEVIATION.coarse.short()
        ),
    )
    .against(0.0);
    out.check(
        format!(
            "circularity at t = {} s {}: {c_end:.4}",
            case.time.end,
            cb.limit()
        ),
        cb.check(c_end),
    );
    out.check(
        format!(
            "contour area {} of the square's throughout: worst {dev:+.2} %",
            ab.limit()
        ),
        ab.check(dev),
    );
    let plot = Plot {
        file: "circularity.png",
        caption: "Circularity and contour area",
        title: "Square droplet: circularity and area of the 0.5 colour contour",
        x: "t (s)",
        y: "circularity, area / 0.16",
    };
    let series = [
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
    ];
    out.plot(ctx, plot, &series)?;
    Ok(out)
}
