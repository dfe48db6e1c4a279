//! `hydrostatic`: still water 1 m deep in a 2 m wide tank for 2 s. Pressure at probes at
//! depths 0.25, 0.5 and 0.75 m against ρ g d, averaged over t ∈ [1.5, 2] s; the largest fluid
//! speed at the end against √(g d); the free surface against its initial level; fluid outside
//! the tank.

use super::{run_into, with_sets, Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_cli::plot::{Series, Style};
use sph_physics::{Kind, Particles};
use sph_sim::Sample;
use std::collections::BTreeMap;

const DEPTH: f64 = 1.0;
const WIDTH: f64 = 2.0;

/// The pressure is averaged over the run's last quarter: t ≥ this × the end time.
const LATE: f64 = 0.75;

/// The probes: name and height above the bed (m).
const PROBES: [(&str, f64); 3] = [("d025", 0.75), ("d050", 0.5), ("d075", 0.25)];

/// Mean pressure error at a probe against ρ g d (%).
const PRESSURE: ByResolution = ByResolution {
    full: Bound::within("pressure error", 0.0, 2.0, "%"),
    coarse: Bound::within("pressure error", 0.0, 5.0, "%"),
};

/// The largest fluid speed at the end, in percent of √(g d).
const END_SPEED: Bound = Bound::below("max speed at the end over √(gd)", 1.0, "%");

/// The free surface's largest deviation from its initial level, in dx.
const SURFACE: Bound = Bound::at_most("free-surface deviation", 1.0, "dx");

/// The most fluid particles outside the tank at any sample.
const OUTSIDE: Bound = Bound::equal("fluid particles outside the tank", 0.0);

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
    let mut surface: Vec<(f64, f64)> = Vec::new();
    let mut max_outside = 0usize;
    let report = run_into(case, dir, threads, &mut |s: &Sample| {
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
    for (k, (name, z)) in PROBES.iter().enumerate() {
        let p = probes.column(&format!("{name}_p")).unwrap_or_default();
        let late: Vec<f64> = t
            .iter()
            .zip(&p)
            .filter(|(tt, _)| **tt >= LATE * case.time.end)
            .map(|(_, v)| *v)
            .collect();
        let mean = late.iter().sum::<f64>() / late.len().max(1) as f64;
        e[k] = 100.0 * (mean / (rho0 * g * (DEPTH - z)) - 1.0);
    }
    let vmax = m.report.diagnostics.column("max_speed").unwrap_or_default();
    let v_end = *vmax.last().unwrap_or(&f64::NAN);
    (e, 100.0 * v_end / (g * DEPTH).sqrt())
}

/// Runs `hydrostatic` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let m = measure(case, &ctx.dir.join("run"), ctx.threads)?;
    let mut out = Outcome::new(m.report.summary.clone());
    pressure(ctx, &m, &mut out)?;
    let (_, v_end_pct) = errors(case, &m);
    out.metric(
        "max_speed_end_over_sqrt_gd",
        v_end_pct,
        "%",
        2,
        &END_SPEED.limit(),
    )
    .against(0.0);
    out.check(
        format!(
            "max speed at the end below {} % of √(gd): {v_end_pct:.3} %",
            END_SPEED.target
        ),
        END_SPEED.check(v_end_pct),
    );
    surface(ctx, &m, &mut out)?;
    paper_h(ctx, &mut out)?;
    out.notes.push(format!(
        "Pressure is the Shepard-interpolated fluid pressure at the probe, averaged over t ≥ {:.2} s; depth is measured from the initial free surface z = {DEPTH} m.",
        LATE * case.time.end
    ));
    Ok(out)
}

/// The pressure errors at the probes, their checks and plot.
fn pressure(ctx: &Ctx, m: &Measured, out: &mut Outcome) -> Result<()> {
    let case = &ctx.case;
    let rho0 = case.fluid.phases[0].rho0;
    let g = -case.gravity.1;
    let probes = &m.report.probes;
    let t = probes.column("t").unwrap_or_default();
    let bound = PRESSURE.at(ctx.full);
    let (perr, _) = errors(case, m);
    let mut series = Vec::new();
    for (k, (name, z)) in PROBES.into_iter().enumerate() {
        let d = DEPTH - z;
        let p_ref = rho0 * g * d;
        let p = probes.column(&format!("{name}_p")).unwrap_or_default();
        let err = perr[k];
        out.metric(
            &format!("pressure_error_depth_{d:.2}m"),
            err,
            "%",
            1,
            &format!(
                "error {} at --full (ρgd = {p_ref:.0} Pa)",
                PRESSURE.full.limit()
            ),
        )
        .against(0.0);
        out.check(
            format!(
                "pressure at depth {d:.2} m {} of ρgd: {err:.2} %",
                bound.limit()
            ),
            bound.check(err),
        );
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
    let plot = Plot {
        file: "pressure.png",
        caption: "Probe pressure against ρ g d",
        title: "Hydrostatic pressure at the probes",
        x: "t (s)",
        y: "p (Pa)",
    };
    out.plot(ctx, plot, &series)
}

/// The free surface's deviation, the fluid outside the tank, their checks and the plot.
fn surface(ctx: &Ctx, m: &Measured, out: &mut Outcome) -> Result<()> {
    let case = &ctx.case;
    let dx = case.fluid.dx;
    let surface = &m.surface;
    let s0 = surface.first().map(|s| s.1).unwrap_or(f64::NAN);
    let dev = surface
        .iter()
        .map(|s| (s.1 - s0).abs())
        .fold(0.0f64, f64::max);
    out.metric(
        "free_surface_max_deviation_over_dx",
        dev / dx,
        "",
        1,
        &SURFACE.limit(),
    )
    .against(0.0);
    out.check(
        format!(
            "free surface within {} dx of its initial level: max deviation {:.3} dx",
            SURFACE.target,
            dev / dx
        ),
        SURFACE.check(dev / dx),
    );
    let max_outside = m.max_outside;
    out.metric(
        "fluid_particles_outside_tank",
        max_outside as f64,
        "",
        0,
        &format!("{}", OUTSIDE.target),
    );
    out.check(
        format!("no fluid particle leaves the tank: {max_outside}"),
        OUTSIDE.check(max_outside as f64),
    );
    let band = |label: &str, z: f64| Series {
        label: label.into(),
        points: vec![(0.0, z), (case.time.end, z)],
        style: Style::Dashed,
    };
    let plot = Plot {
        file: "surface.png",
        caption: "Free-surface level against its initial level ± dx",
        title: "Free-surface level (mean of the top particle of each column + dx/2)",
        x: "t (s)",
        y: "z (m)",
    };
    let series = [
        Series {
            label: "SPH".into(),
            points: surface.to_vec(),
            style: Style::Line,
        },
        band("initial ± dx", s0 + SURFACE.target * dx),
        band("", s0 - SURFACE.target * dx),
    ];
    out.plot(ctx, plot, &series)
}

/// The same case at the paper's h = 0.92·√2·dx, reported beside (not asserted): at that h/dx
/// the square lattice rearranges towards a hexagonal packing under compression and the
/// kernel's lattice gradient sum is 0.974, which is why the case file uses h = 2dx.
fn paper_h(ctx: &Ctx, out: &mut Outcome) -> Result<()> {
    let case = &ctx.case;
    let paper_h = sph_case::DEFAULT_H_FACTOR;
    if (case.fluid.h_factor - paper_h).abs() <= 1e-9 {
        return Ok(());
    }
    let pc = with_sets(case, &[format!("fluid.h_factor={paper_h}")])?;
    let pm = measure(&pc, &ctx.dir.join("run-paper-h"), ctx.threads)?;
    let (pe, pv) = errors(&pc, &pm);
    for (k, d) in [0.25, 0.5, 0.75].iter().enumerate() {
        out.metric(
            &format!("paper_h_pressure_error_depth_{d:.2}m"),
            pe[k],
            "%",
            1,
            "reported: h = 0.92·√2·dx",
        )
        .against(0.0);
    }
    out.metric(
        "paper_h_max_speed_end_over_sqrt_gd",
        pv,
        "%",
        2,
        "reported: h = 0.92·√2·dx",
    )
    .against(0.0);
    out.notes.push(format!(
        "At the paper's h = 0.92·√2·dx (h/dx = 1.301) the same case gives pressure errors {:.1} / {:.1} / {:.1} % and an end speed of {:.2} % of √(gd): the square lattice rearranges towards a hexagonal packing under compression, releasing kinetic energy the artificial viscosity damps only slowly, and the lattice gradient sum of Wendland C2 at that h/dx is 0.974 (pressure biased high by ≈ 2.6 %). The case file therefore uses h = 2dx (gradient sum 0.999), a documented choice, not a fit.",
        pe[0], pe[1], pe[2], pv
    ));
    Ok(())
}
