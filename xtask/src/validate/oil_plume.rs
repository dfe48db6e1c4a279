//! `oil-plume-0.8` (the paper's problem 1): the top of the oil plume (highest oil particle)
//! against Batchelor's Z(t) = Z_s + U t, U = ½ √(g′R), g′ = g(ρ_w − ρ_o)/ρ_w, over the fixed
//! window t √(g′/R) ∈ [1, 6]. The fitted rise speed (least squares, slope and intercept free)
//! against U, and the MAE of the top against Z_s + U t with the analytic U and Z_s fitted.

use super::phases::run_with_phase_stats;
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_cli::plot::{Series, Style};

const R: f64 = 1.0;

/// The fitted window, in t √(g′/R).
const WINDOW: (f64, f64) = (1.0, 6.0);

/// The fitted rise speed's error against U (%).
const RISE_SPEED: ByResolution = ByResolution {
    full: Bound::within("fitted rise speed error", 0.0, 10.0, "%"),
    coarse: Bound::within("fitted rise speed error", 0.0, 30.0, "%"),
};

/// The samples the fit needs in the window.
const SAMPLES: Bound = Bound::at_least("window samples", 10.0, "");

/// The MAE of the top against Z_s + U t (checked at --full), in R.
const MAE: Bound = Bound::at_most("MAE after the fit", 0.07, "R");

/// The fit over the window: (samples, fitted rise speed, Z_s with the analytic U, MAE).
fn fit(stats: &[sph_sim::phase_diagnostics::PhaseStats], u: f64, ts: f64) -> (f64, f64, f64, f64) {
    let win: Vec<(f64, f64)> = stats
        .iter()
        .filter(|s| s.t / ts >= WINDOW.0 && s.t / ts <= WINDOW.1)
        .map(|s| (s.t, s.top))
        .collect();
    let n = win.len() as f64;
    let (mt, mz) = (
        win.iter().map(|p| p.0).sum::<f64>() / n,
        win.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let u_fit = crate::fit::slope(&win).unwrap_or(f64::NAN);
    let zs = mz - u * mt;
    let mae = win.iter().map(|p| (p.1 - zs - u * p.0).abs()).sum::<f64>() / n;
    (n, u_fit, zs, mae)
}

/// Runs `oil-plume-0.8` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let g = -case.gravity.1;
    let (rw, ro) = (case.fluid.phases[0].rho0, case.fluid.phases[1].rho0);
    let gp = g * (rw - ro) / rw;
    let u = 0.5 * (gp * R).sqrt();
    let ts = (R / gp).sqrt();
    let (report, stats) = run_with_phase_stats(case, &ctx.dir.join("run"), ctx.threads, 1)?;
    let (n, u_fit, zs, mae) = fit(&stats, u, ts);
    let mut out = Outcome::new(report.summary);
    let err = 100.0 * (u_fit / u - 1.0);
    out.metric(
        "rise_speed_fitted",
        u_fit,
        "m/s",
        3,
        &format!("U = ½√(g′R) = {u:.3} m/s"),
    )
    .against(u);
    out.metric("rise_speed_error", err, "%", 1, &RISE_SPEED.targets(""))
        .against(0.0);
    out.metric(
        "mae_after_fit",
        mae / R,
        "R",
        3,
        &format!("{} at --full; the paper: 0.1434", MAE.limit()),
    )
    .against(0.0);
    out.metric(
        "window_samples",
        n,
        "",
        0,
        &format!("t √(g′/R) ∈ [{}, {}]", WINDOW.0, WINDOW.1),
    );
    let bound = RISE_SPEED.at(ctx.full);
    out.check(
        format!(
            "fitted rise speed {} of U: {u_fit:.3} m/s ({err:+.1} %, {n} samples, {})",
            bound.limit(),
            SAMPLES.limit()
        ),
        bound.check(err) && SAMPLES.check(n),
    );
    if ctx.full {
        out.check(
            format!("{}: {:.3} R", MAE.describe(), mae / R),
            MAE.check(mae / R),
        );
    }
    let plot = Plot {
        file: "plume_top.png",
        caption: "Top of the plume against Batchelor's law",
        title: "Oil plume (ρo/ρw = 0.8): top of the plume",
        x: "t √(g′/R)",
        y: "Z / R",
    };
    let (w0, w1) = WINDOW;
    let series = [
        Series {
            label: "SPH".into(),
            points: stats.iter().map(|s| (s.t / ts, s.top / R)).collect(),
            style: Style::Line,
        },
        Series {
            label: format!("Z_s + U t, Z_s = {zs:.3} m"),
            points: vec![(w0, (zs + w0 * u * ts) / R), (w1, (zs + w1 * u * ts) / R)],
            style: Style::Dashed,
        },
    ];
    out.plot(ctx, plot, &series)?;
    Ok(out)
}
