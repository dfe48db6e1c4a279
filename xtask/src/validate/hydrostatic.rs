//! `hydrostatic`: still water 1 m deep in a 2 m wide tank for 2 s. Pressure at probes at
//! depths 0.25, 0.5 and 0.75 m against ρ g d, averaged over t ∈ [1.5, 2] s; the largest fluid
//! speed at the end against √(g d); the free surface against its initial level; fluid outside
//! the tank.

use super::{Check, Ctx, Metric, Outcome};
use anyhow::Result;
use sph_cli::plot::{line_plot, Series, Style};
use sph_physics::{Kind, Particles};
use sph_sim::{run, RunOptions, Sample};
use std::collections::BTreeMap;

const DEPTH: f64 = 1.0;
const WIDTH: f64 = 2.0;

/// Mean over lattice columns of the highest fluid particle's z plus dx/2 (m).
fn surface_level(ps: &Particles, dx: f64) -> f64 {
    let mut top: BTreeMap<i64, f64> = BTreeMap::new();
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Fluid {
            let c = (ps.x[i] / dx).floor() as i64;
            let e = top.entry(c).or_insert(f64::NEG_INFINITY);
            *e = e.max(ps.z[i]);
        }
    }
    top.values().sum::<f64>() / top.len().max(1) as f64 + 0.5 * dx
}

fn outside(ps: &Particles) -> usize {
    (0..ps.len())
        .filter(|&i| {
            ps.kind[i] == Kind::Fluid
                && (ps.x[i] < 0.0 || ps.x[i] > WIDTH || ps.z[i] < 0.0 || !ps.x[i].is_finite())
        })
        .count()
}

/// What one hydrostatic run measured.
struct Measured {
    report: sph_sim::RunReport,
    surface: Vec<(f64, f64)>,
    max_outside: usize,
}

fn measure(
    case: &sph_case::Case,
    dir: &std::path::Path,
    threads: Option<usize>,
) -> Result<Measured> {
    let dx = case.fluid.dx;
    let mut opts = RunOptions::new(dir);
    opts.threads = threads;
    let mut surface: Vec<(f64, f64)> = Vec::new();
    let mut max_outside = 0usize;
    let report = run(case, &opts, &mut |s: &Sample| {
        surface.push((s.t, surface_level(s.particles, dx)));
        max_outside = max_outside.max(outside(s.particles));
    })?;
    Ok(Measured {
        report,
        surface,
        max_outside,
    })
}

/// Mean pressure error (%) at the three probes over the last quarter, and max speed at the end
/// over √(gd) (%).
fn errors(case: &sph_case::Case, m: &Measured) -> ([f64; 3], f64) {
    let rho0 = case.fluid.phases[0].rho0;
    let g = -case.gravity.1;
    let probes = &m.report.probes;
    let t = probes.column("t").unwrap_or_default();
    let mut e = [0.0; 3];
    for (k, (name, z)) in [("d025", 0.75), ("d050", 0.5), ("d075", 0.25)]
        .iter()
        .enumerate()
    {
        let p = probes.column(&format!("{name}_p")).unwrap_or_default();
        let late: Vec<f64> = t
            .iter()
            .zip(&p)
            .filter(|(tt, _)| **tt >= 0.75 * case.time.end)
            .map(|(_, v)| *v)
            .collect();
        let mean = late.iter().sum::<f64>() / late.len().max(1) as f64;
        e[k] = 100.0 * (mean / (rho0 * g * (DEPTH - z)) - 1.0);
    }
    let vmax = m.report.diagnostics.column("max_speed").unwrap_or_default();
    let v_end = *vmax.last().unwrap_or(&f64::NAN);
    (e, 100.0 * v_end / (g * DEPTH).sqrt())
}

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let dx = case.fluid.dx;
    let rho0 = case.fluid.phases[0].rho0;
    let g = -case.gravity.1;
    let m = measure(case, &ctx.dir.join("run"), ctx.threads)?;
    let (report, surface, max_outside) = (&m.report, &m.surface, m.max_outside);
    let probes = &report.probes;
    let t = probes.column("t").unwrap_or_default();
    let mut out = Outcome {
        summary: Some(report.summary.clone()),
        ..Default::default()
    };
    let bound = if ctx.full { 2.0 } else { 5.0 };
    let (perr, v_end_pct) = errors(case, &m);
    let mut series = Vec::new();
    for (k, (name, z)) in [("d025", 0.75), ("d050", 0.5), ("d075", 0.25)]
        .into_iter()
        .enumerate()
    {
        let d = DEPTH - z;
        let p_ref = rho0 * g * d;
        let p = probes.column(&format!("{name}_p")).unwrap_or_default();
        let err = perr[k];
        out.metrics.push(Metric::new(
            &format!("pressure_error_depth_{d:.2}m"),
            err,
            "%",
            1,
            &format!("error within ±2 % at --full (ρgd = {p_ref:.0} Pa)"),
        ));
        out.checks.push(Check::new(
            format!("pressure at depth {d:.2} m within {bound} % of ρgd: {err:.2} %"),
            err.abs() <= bound,
        ));
        series.push(Series {
            label: format!("SPH, depth {d:.2} m"),
            points: t.iter().zip(&p).map(|(a, b)| (*a, *b)).collect(),
            style: Style::Line,
        });
        series.push(Series {
            label: format!("ρgd, depth {d:.2} m"),
            points: vec![(0.0, p_ref), (case.time.end, p_ref)],
            style: Style::Dashed,
        });
    }
    line_plot(
        &ctx.dir.join("pressure.png"),
        "Hydrostatic pressure at the probes",
        "t (s)",
        "p (Pa)",
        &series,
    )?;
    out.plots
        .push(("Probe pressure against ρ g d".into(), "pressure.png".into()));

    out.metrics.push(Metric::new(
        "max_speed_end_over_sqrt_gd",
        v_end_pct,
        "%",
        2,
        "< 1 %",
    ));
    out.checks.push(Check::new(
        format!("max speed at the end below 1 % of √(gd): {v_end_pct:.3} %"),
        v_end_pct < 1.0,
    ));
    let s0 = surface.first().map(|s| s.1).unwrap_or(f64::NAN);
    let dev = surface
        .iter()
        .map(|s| (s.1 - s0).abs())
        .fold(0.0f64, f64::max);
    out.metrics.push(Metric::new(
        "free_surface_max_deviation_over_dx",
        dev / dx,
        "",
        1,
        "≤ 1",
    ));
    out.checks.push(Check::new(
        format!(
            "free surface within dx of its initial level: max deviation {:.3} dx",
            dev / dx
        ),
        dev <= dx,
    ));
    out.metrics.push(Metric::new(
        "fluid_particles_outside_tank",
        max_outside as f64,
        "",
        0,
        "0",
    ));
    out.checks.push(Check::new(
        format!("no fluid particle leaves the tank: {max_outside}"),
        max_outside == 0,
    ));
    // The same case at the paper's h = 0.92·√2·dx, reported beside (not asserted): at that
    // h/dx the square lattice rearranges towards a hexagonal packing under compression and the
    // kernel's lattice gradient sum is 0.974, which is why the case file uses h = 2dx.
    let paper_h = sph_case::DEFAULT_H_FACTOR;
    if (case.fluid.h_factor - paper_h).abs() > 1e-9 {
        let pc = sph_case::apply_overrides(case, &[format!("fluid.h_factor={paper_h}")])
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let pm = measure(&pc, &ctx.dir.join("run-paper-h"), ctx.threads)?;
        let (pe, pv) = errors(&pc, &pm);
        for (k, d) in [0.25, 0.5, 0.75].iter().enumerate() {
            out.metrics.push(Metric::new(
                &format!("paper_h_pressure_error_depth_{d:.2}m"),
                pe[k],
                "%",
                1,
                "reported: h = 0.92·√2·dx",
            ));
        }
        out.metrics.push(Metric::new(
            "paper_h_max_speed_end_over_sqrt_gd",
            pv,
            "%",
            2,
            "reported: h = 0.92·√2·dx",
        ));
        out.notes.push(format!(
            "At the paper's h = 0.92·√2·dx (h/dx = 1.301) the same case gives pressure errors {:.1} / {:.1} / {:.1} % and an end speed of {:.2} % of √(gd): the square lattice rearranges towards a hexagonal packing under compression, releasing kinetic energy the artificial viscosity damps only slowly, and the lattice gradient sum of Wendland C2 at that h/dx is 0.974 (pressure biased high by ≈ 2.6 %). The case file therefore uses h = 2dx (gradient sum 0.999), a documented choice, not a fit.",
            pe[0], pe[1], pe[2], pv
        ));
    }
    line_plot(
        &ctx.dir.join("surface.png"),
        "Free-surface level (mean of the top particle of each column + dx/2)",
        "t (s)",
        "z (m)",
        &[
            Series {
                label: "SPH".into(),
                points: surface.to_vec(),
                style: Style::Line,
            },
            Series {
                label: "initial ± dx".into(),
                points: vec![(0.0, s0 + dx), (case.time.end, s0 + dx)],
                style: Style::Dashed,
            },
            Series {
                label: String::new(),
                points: vec![(0.0, s0 - dx), (case.time.end, s0 - dx)],
                style: Style::Dashed,
            },
        ],
    )?;
    out.plots.push((
        "Free-surface level against its initial level ± dx".into(),
        "surface.png".into(),
    ));
    out.notes.push(format!(
        "Pressure is the Shepard-interpolated fluid pressure at the probe, averaged over t ≥ {:.2} s; depth is measured from the initial free surface z = {DEPTH} m.",
        0.75 * case.time.end
    ));
    Ok(out)
}
