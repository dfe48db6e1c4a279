//! `dam-break`: Martin & Moyce (1952), n² = 2. The surge front (largest x of fluid particles
//! within 2dx of the bed, ignoring isolated particles with no fluid neighbour) against the
//! experiment, in T = t√(2g/a), Z = x/a, over the reference points reached while the front is
//! more than a from the far wall, after one fitted time offset T0 ∈ [0, 0.4] applied to the
//! reference (the experiment's gate did not vanish at once).

use super::phases::interp;
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_cli::plot::{Series, Style};
use sph_physics::{Kind, Particles};
use sph_sim::output::csv::CsvTable;
use sph_sim::Sample;

/// Column width a (m): 2.25 in.
const A: f64 = 0.05715;
/// Tank length in units of a.
const TANK: f64 = 10.0;

/// The largest time offset T0 fitted to the reference.
const T0_MAX: f64 = 0.4;
/// The step of the T0 search.
const T0_STEP: f64 = 0.001;

/// The mean absolute error of the surge front (in a) with the fitted T0.
const MAE: ByResolution = ByResolution {
    full: Bound::at_most("surge-front MAE with fitted T0", 0.15, ""),
    coarse: Bound::at_most("surge-front MAE with fitted T0", 0.5, ""),
};

/// The reference points the MAE must cover.
const POINTS: Bound = Bound::at_least("reference points used", 8.0, "");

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

/// The best T0 in [0, T0_MAX]: (MAE, T0, points used).
fn fit_t0(sim: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64, usize) {
    let mut best = (f64::INFINITY, 0.0, 0usize);
    for k in 0..=(T0_MAX / T0_STEP).round() as usize {
        let t0 = k as f64 * T0_STEP;
        let (m, n) = mae(sim, reference, t0);
        if m < best.0 {
            best = (m, t0, n);
        }
    }
    best
}

/// Runs the case; the surge front (T, Z) at every sample where there is one.
fn surge(ctx: &Ctx) -> Result<(sph_sim::RunReport, Vec<(f64, f64)>)> {
    let case = &ctx.case;
    let dx = case.fluid.dx;
    let g = -case.gravity.1;
    let support = case.fluid.kernel.support() * case.fluid.h_factor * dx;
    let tscale = (2.0 * g / A).sqrt();
    let mut sim: Vec<(f64, f64)> = Vec::new();
    let report = ctx.run_in(case, "run", &mut |s: &Sample| {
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
    Ok((report, sim))
}

/// Runs `dam-break` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let (report, sim) = surge(ctx)?;
    let rows = ctx.read_reference("martin_moyce1952_surge_a2.25in.csv")?;
    let reference: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    let (mae0, n0) = mae(&sim, &reference, 0.0);
    let (mae_fit, t0_fit, nfit) = fit_t0(&sim, &reference);
    let mut out = Outcome::new(report.summary.clone());
    out.metric("surge_mae_fitted_t0", mae_fit, "a", 2, &MAE.targets(""))
        .against(0.0);
    out.metric(
        "fitted_t0",
        t0_fit,
        "",
        2,
        &format!("in [0, {T0_MAX}]; other codes ≈ 0.175"),
    );
    out.metric("surge_mae_t0_zero", mae0, "a", 2, "reported")
        .against(0.0);
    out.metric(
        "reference_points_used",
        nfit as f64,
        "",
        0,
        &format!("points with Z < {} covered by the run", TANK - 1.0),
    );
    let bound = MAE.at(ctx.full);
    out.check(
        format!(
            "{}: {mae_fit:.3} (T0 = {t0_fit:.3}, {nfit} points, {})",
            bound.describe(),
            POINTS.limit()
        ),
        bound.check(mae_fit) && POINTS.check(nfit as f64),
    );
    out.notes.push(format!(
        "MAE with T0 = 0: {mae0:.3} over {n0} points. The reference is Martin & Moyce (1952), Fig. 3, n² = 2, a = 2.25 in, digitised (cases/reference/)."
    ));
    let plot = Plot {
        file: "surge_front.png",
        caption: "Surge front against Martin & Moyce (1952)",
        title: "Dam break, n² = 2: surge front",
        x: "T = t √(2g/a)",
        y: "Z = x / a",
    };
    let series = [
        Series {
            label: format!("SPH, dx = a/{:.0}", A / ctx.case.fluid.dx),
            points: sim,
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
    ];
    out.plot(ctx, plot, &series)?;
    Ok(out)
}
