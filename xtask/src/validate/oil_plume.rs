//! `oil-plume-0.8` (the paper's problem 1): the top of the oil plume (highest oil particle)
//! against Batchelor's Z(t) = Z_s + U t, U = ½ √(g′R), g′ = g(ρ_w − ρ_o)/ρ_w, over the fixed
//! window t √(g′/R) ∈ [1, 6]. The fitted rise speed (least squares, slope and intercept free)
//! against U, and the MAE of the top against Z_s + U t with the analytic U and Z_s fitted.

use super::phases::run_with_phase_stats;
use super::{Check, Ctx, Metric, Outcome};
use anyhow::Result;
use sph_cli::plot::{line_plot, Series, Style};

const R: f64 = 1.0;

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let g = -case.gravity.1;
    let (rw, ro) = (case.fluid.phases[0].rho0, case.fluid.phases[1].rho0);
    let gp = g * (rw - ro) / rw;
    let u = 0.5 * (gp * R).sqrt();
    let ts = (R / gp).sqrt();
    let (report, stats) = run_with_phase_stats(case, &ctx.dir.join("run"), ctx.threads, 1)?;
    let win: Vec<(f64, f64)> = stats
        .iter()
        .filter(|s| s.t / ts >= 1.0 && s.t / ts <= 6.0)
        .map(|s| (s.t, s.top))
        .collect();
    let n = win.len() as f64;
    let (mt, mz) = (
        win.iter().map(|p| p.0).sum::<f64>() / n,
        win.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = win.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let sxz: f64 = win.iter().map(|p| (p.0 - mt) * (p.1 - mz)).sum();
    let u_fit = sxz / sxx;
    let zs = mz - u * mt;
    let mae = win.iter().map(|p| (p.1 - zs - u * p.0).abs()).sum::<f64>() / n;
    let mut out = Outcome {
        summary: Some(report.summary),
        ..Default::default()
    };
    let err = 100.0 * (u_fit / u - 1.0);
    out.metrics.push(Metric::new(
        "rise_speed_fitted",
        u_fit,
        "m/s",
        3,
        &format!("U = ½√(g′R) = {u:.3} m/s"),
    ));
    out.metrics.push(Metric::new(
        "rise_speed_error",
        err,
        "%",
        1,
        "within ±10 % at --full; CI coarse ±30 %",
    ));
    out.metrics.push(Metric::new(
        "mae_after_fit",
        mae / R,
        "R",
        3,
        "≤ 0.07 R at --full; the paper: 0.1434",
    ));
    out.metrics.push(Metric::new(
        "window_samples",
        n,
        "",
        0,
        "t √(g′/R) ∈ [1, 6]",
    ));
    let bound = if ctx.full { 10.0 } else { 30.0 };
    out.checks.push(Check::new(
        format!("fitted rise speed within {bound} % of U: {u_fit:.3} m/s ({err:+.1} %)"),
        err.abs() <= bound && n >= 10.0,
    ));
    if ctx.full {
        out.checks.push(Check::new(
            format!("MAE after the fit ≤ 0.07 R: {:.3} R", mae / R),
            mae / R <= 0.07,
        ));
    }
    line_plot(
        &ctx.dir.join("plume_top.png"),
        "Oil plume (ρo/ρw = 0.8): top of the plume",
        "t √(g′/R)",
        "Z / R",
        &[
            Series {
                label: "SPH".into(),
                points: stats.iter().map(|s| (s.t / ts, s.top / R)).collect(),
                style: Style::Line,
            },
            Series {
                label: format!("Z_s + U t, Z_s = {zs:.3} m"),
                points: vec![(1.0, (zs + u * ts) / R), (6.0, (zs + 6.0 * u * ts) / R)],
                style: Style::Dashed,
            },
        ],
    )?;
    out.plots.push((
        "Top of the plume against Batchelor's law".into(),
        "plume_top.png".into(),
    ));
    Ok(out)
}
