//! `dam-break`: Martin & Moyce (1952), n² = 2. The surge front (largest x of fluid particles
//! within 2dx of the bed, ignoring isolated particles with no fluid neighbour) against the
//! experiment, in T = t√(2g/a), Z = x/a, over the reference points reached while the front is
//! more than a from the far wall, after one fitted time offset T0 ∈ [0, 0.4] applied to the
//! reference (the experiment's gate did not vanish at once).

use super::phases::interp;
use super::{Check, Ctx, Metric, Outcome};
use anyhow::{Context, Result};
use sph_cli::plot::{line_plot, Series, Style};
use sph_physics::{Kind, Particles};
use sph_sim::output::csv::{read_csv, CsvTable};
use sph_sim::{run, RunOptions, Sample};

/// Column width a (m): 2.25 in.
const A: f64 = 0.05715;
/// Tank length in units of a.
const TANK: f64 = 10.0;

/// Surge front x (m), or NaN when no fluid is near the bed.
pub fn surge_front(ps: &Particles, dx: f64, support: f64) -> f64 {
    let fluid: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .collect();
    let mut near: Vec<usize> = fluid
        .iter()
        .copied()
        .filter(|&i| ps.z[i] < 2.0 * dx)
        .collect();
    near.sort_by(|&a, &b| ps.x[b].total_cmp(&ps.x[a]).then(ps.id[a].cmp(&ps.id[b])));
    let r2 = support * support;
    for &i in &near {
        let has_neighbour = fluid
            .iter()
            .any(|&j| j != i && (ps.x[i] - ps.x[j]).powi(2) + (ps.z[i] - ps.z[j]).powi(2) < r2);
        if has_neighbour {
            return ps.x[i];
        }
    }
    f64::NAN
}

/// Mean |Z_sim(T_ref − T0) − Z_ref| over the reference points with Z_ref < TANK − 1 that the
/// simulation covers; and the number of points used.
pub fn mae(sim: &[(f64, f64)], reference: &[(f64, f64)], t0: f64) -> (f64, usize) {
    let (st, sz): (Vec<f64>, Vec<f64>) = sim.iter().copied().unzip();
    let mut s = 0.0;
    let mut n = 0;
    for &(tr, zr) in reference {
        if zr >= TANK - 1.0 {
            continue;
        }
        if let Some(z) = interp(&st, &sz, tr - t0) {
            s += (z - zr).abs();
            n += 1;
        }
    }
    (if n > 0 { s / n as f64 } else { f64::NAN }, n)
}

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let dx = case.fluid.dx;
    let g = -case.gravity.1;
    let support = case.fluid.kernel.support() * case.fluid.h_factor * dx;
    let tscale = (2.0 * g / A).sqrt();
    let mut opts = RunOptions::new(ctx.dir.join("run"));
    opts.threads = ctx.threads;
    let mut sim: Vec<(f64, f64)> = Vec::new();
    let report = run(case, &opts, &mut |s: &Sample| {
        let x = surge_front(s.particles, dx, support);
        if x.is_finite() {
            sim.push((s.t * tscale, x / A));
        }
    })?;
    let mut table = CsvTable::new(&["T", "Z"]);
    for &(t, z) in &sim {
        table.push(vec![t, z]);
    }
    table.write(&ctx.dir.join("surge_front.csv"))?;
    let path = ctx.reference("martin_moyce1952_surge_a2.25in.csv");
    let (_, rows) = read_csv(&path).with_context(|| format!("reading {}", path.display()))?;
    let reference: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();

    let (mae0, n0) = mae(&sim, &reference, 0.0);
    let mut best = (f64::INFINITY, 0.0, 0usize);
    for k in 0..=400 {
        let t0 = k as f64 * 0.001;
        let (m, n) = mae(&sim, &reference, t0);
        if m < best.0 {
            best = (m, t0, n);
        }
    }
    let (mae_fit, t0_fit, nfit) = best;
    let mut out = Outcome {
        summary: Some(report.summary.clone()),
        ..Default::default()
    };
    out.metrics.push(Metric::new(
        "surge_mae_fitted_t0",
        mae_fit,
        "a",
        2,
        "≤ 0.15 at --full (CI coarse: ≤ 0.5)",
    ));
    out.metrics.push(Metric::new(
        "fitted_t0",
        t0_fit,
        "",
        2,
        "in [0, 0.4]; other codes ≈ 0.175",
    ));
    out.metrics
        .push(Metric::new("surge_mae_t0_zero", mae0, "a", 2, "reported"));
    out.metrics.push(Metric::new(
        "reference_points_used",
        nfit as f64,
        "",
        0,
        "points with Z < 9 covered by the run",
    ));
    let bound = if ctx.full { 0.15 } else { 0.5 };
    out.checks.push(Check::new(
        format!("surge-front MAE with fitted T0 ≤ {bound}: {mae_fit:.3} (T0 = {t0_fit:.3}, {nfit} points)"),
        mae_fit <= bound && nfit >= 8,
    ));
    out.notes.push(format!(
        "MAE with T0 = 0: {mae0:.3} over {n0} points. The reference is Martin & Moyce (1952), Fig. 3, n² = 2, a = 2.25 in, digitised (cases/reference/)."
    ));
    line_plot(
        &ctx.dir.join("surge_front.png"),
        "Dam break, n² = 2: surge front",
        "T = t √(2g/a)",
        "Z = x / a",
        &[
            Series {
                label: format!("SPH, dx = a/{:.0}", A / dx),
                points: sim.clone(),
                style: Style::Line,
            },
            Series {
                label: "Martin & Moyce (1952)".into(),
                points: reference.clone(),
                style: Style::Markers,
            },
            Series {
                label: format!("Martin & Moyce, T − {t0_fit:.3}"),
                points: reference.iter().map(|&(t, z)| (t - t0_fit, z)).collect(),
                style: Style::Dashed,
            },
        ],
    )?;
    out.plots.push((
        "Surge front against Martin & Moyce (1952)".into(),
        "surge_front.png".into(),
    ));
    Ok(out)
}
