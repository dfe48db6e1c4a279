//! `laplace-droplet`: a static disc of radius R = 0.25 in a unit box, σ = 1, no gravity. The
//! pressure jump (mean pressure of the fluid particles with r < R/2 minus that of those with
//! r > 1.5R, averaged over the last quarter of the run) against Laplace's σ/R; the largest
//! spurious speed over that window. The same at the water/oil densities 1000/800 (c0 from
//! model.md's rule, so ρ0 c0² and the background pressure stay the same), reported.

use super::{with_sets, Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_case::Case;
use sph_cli::plot::{Series, Style};
use sph_physics::{Kind, Particles};
use sph_sim::Sample;

const R: f64 = 0.25;
const CX: f64 = 0.5;
const CZ: f64 = 0.5;

/// The pressure jump's error against σ/R (%).
const JUMP: ByResolution = ByResolution {
    full: Bound::within("pressure jump error", 0.0, 5.0, "%"),
    coarse: Bound::within("pressure jump error", 0.0, 20.0, "%"),
};

/// (inner mean pressure − outer mean pressure, largest fluid speed).
fn jump(ps: &Particles) -> (f64, f64) {
    let (mut si, mut ni, mut so, mut no, mut vmax) = (0.0, 0usize, 0.0, 0usize, 0.0f64);
    // sum by id so the result does not depend on the array order
    let mut idx: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .collect();
    idx.sort_by_key(|&i| ps.id[i]);
    for i in idx {
        let r = ((ps.x[i] - CX).powi(2) + (ps.z[i] - CZ).powi(2)).sqrt();
        if r < 0.5 * R {
            si += ps.p[i];
            ni += 1;
        } else if r > 1.5 * R {
            so += ps.p[i];
            no += 1;
        }
        vmax = vmax.max((ps.vx[i].powi(2) + ps.vz[i].powi(2)).sqrt());
    }
    (si / ni.max(1) as f64 - so / no.max(1) as f64, vmax)
}

struct Series2 {
    t: Vec<f64>,
    dp: Vec<f64>,
    vmax: Vec<f64>,
}

fn measure(
    case: &Case,
    ctx: &Ctx,
    sub: &str,
) -> Result<(Series2, sph_sim::output::summary::Summary)> {
    let mut s = Series2 {
        t: Vec::new(),
        dp: Vec::new(),
        vmax: Vec::new(),
    };
    let report = ctx.run_in(case, sub, &mut |x: &Sample| {
        let (dp, v) = jump(x.particles);
        s.t.push(x.t);
        s.dp.push(dp);
        s.vmax.push(v);
    })?;
    Ok((s, report.summary))
}

/// Mean jump and largest speed over the last quarter.
fn late(s: &Series2, end: f64) -> (f64, f64) {
    let mut sum = 0.0;
    let mut n = 0;
    let mut vmax = 0.0f64;
    for k in 0..s.t.len() {
        if s.t[k] >= 0.75 * end {
            sum += s.dp[k];
            n += 1;
            vmax = vmax.max(s.vmax[k]);
        }
    }
    (sum / n.max(1) as f64, vmax)
}

/// Runs `laplace-droplet` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let sigma = case.fluid.surface_tension.unwrap_or(0.0);
    let target = sigma / R;
    let (s, summary) = measure(case, ctx, "run")?;
    let (dp, vmax) = late(&s, case.time.end);
    let err = 100.0 * (dp / target - 1.0);
    let mut out = Outcome::new(summary);
    let bound = JUMP.at(ctx.full);
    out.metric("pressure_jump", dp, "Pa", 2, &format!("σ/R = {target}"))
        .against(target);
    out.metric(
        "pressure_jump_error",
        err,
        "%",
        1,
        &JUMP.targets("R/dx ≥ 20"),
    )
    .against(0.0);
    out.metric(
        "max_spurious_speed",
        vmax,
        "m/s",
        4,
        "reported (last quarter)",
    )
    .against(0.0);
    out.check(
        format!(
            "pressure jump {} of σ/R: {dp:.3} ({err:+.1} %)",
            bound.limit()
        ),
        bound.check(err),
    );
    let s2 = water_oil(ctx, target, &mut out)?;
    let plot = Plot {
        file: "pressure_jump.png",
        caption: "Pressure jump against σ/R",
        title: "Laplace droplet: pressure jump",
        x: "t (s)",
        y: "Δp (Pa)",
    };
    let series = [
        Series {
            label: "SPH, ρ 1/1".into(),
            points: s.t.iter().copied().zip(s.dp.iter().copied()).collect(),
            style: Style::Line,
        },
        Series {
            label: "SPH, ρ 1000/800".into(),
            points: s2.t.iter().copied().zip(s2.dp.iter().copied()).collect(),
            style: Style::Line,
        },
        Series {
            label: "σ/R".into(),
            points: vec![(0.0, target), (case.time.end, target)],
            style: Style::Dashed,
        },
    ];
    out.plot(ctx, plot, &series)?;
    Ok(out)
}

/// The same at the water/oil densities 1000/800: c0 = 10 √(σ/(ρ_w R)), P_b unchanged;
/// reported.
fn water_oil(ctx: &Ctx, target: f64, out: &mut Outcome) -> Result<Series2> {
    let case = &ctx.case;
    let sigma = case.fluid.surface_tension.unwrap_or(0.0);
    let c0 = 10.0 * (sigma / (1000.0 * R)).sqrt();
    let wo = with_sets(
        case,
        &[
            "fluid.phases.0.rho0=1000".to_string(),
            "fluid.phases.1.rho0=800".to_string(),
            format!("fluid.sound_speed.c0={c0}"),
        ],
    )?;
    let (s2, _) = measure(&wo, ctx, "run-1000-800")?;
    let (dp2, vmax2) = late(&s2, case.time.end);
    out.metric(
        "water_oil_pressure_jump",
        dp2,
        "Pa",
        2,
        &format!("reported: ρ 1000/800, σ/R = {target}"),
    )
    .against(target);
    out.metric("water_oil_max_spurious_speed", vmax2, "m/s", 4, "reported")
        .against(0.0);
    out.notes.push(format!(
        "Water/oil variant: ρ0 = 1000 outside, 800 in the drop, c0 = 10√(σ/(ρ_w R)) = {c0:.4} m/s (so ρ0c0² and P_b are unchanged), μ = 0.05 in both: jump {dp2:.3} Pa ({:+.1} %), largest speed {vmax2:.2e} m/s.",
        100.0 * (dp2 / target - 1.0)
    ));
    Ok(s2)
}
