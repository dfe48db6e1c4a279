//! `floating-box` (issue 16): a box of density 500 kg/m³ released from rest 20 % above its
//! equilibrium draught in a tank whose ends absorb the waves it radiates. It must settle at
//! Archimedes' draught, D = (ρ_b/ρ_w) × its height, and stay level.
//!
//! The draught is measured against the water's own level, not the initial one: the level
//! rises as the box sinks in and falls as the column compresses (by ≈ ρ g d/(2 ρ c0²) of its
//! depth), so it is the mean of the two free-surface gauges of the case over the last
//! `WINDOW` seconds, with the box's bottom (its rest bottom plus its heave) over the same
//! window. The heave's natural period and its logarithmic decrement come from the first half
//! oscillation (reported: a potential-flow or experimental reference is still to be added).

use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{bail, Context, Result};
use sph_case::{BodyMotionSpec, Case};
use sph_cli::plot::{Series, Style};

/// The window (s) before the end over which the settled state is averaged.
const WINDOW: f64 = 2.0;

/// The settled draught against Archimedes' (%).
const DRAUGHT: ByResolution = ByResolution {
    full: Bound::within("draught error", 0.0, 1.0, "%"),
    coarse: Bound::within("draught error", 0.0, 10.0, "%"),
};

/// The largest pitch over the window (degrees).
const PITCH: Bound = Bound::at_most("largest |pitch|", 0.5, "°");

/// The case's floating body: its name, rest bottom (m), height (m), density (kg/m³).
fn the_box(case: &Case) -> Result<(String, f64, f64, f64)> {
    let Some(b) = case.geometry.bodies.first() else {
        bail!("the case has no body in geometry.bodies");
    };
    let BodyMotionSpec::Floating(f) = &b.motion else {
        bail!("body {} is not floating", b.name);
    };
    let o = case.body_outline(b);
    let (lo, hi) = o.z_range();
    let density = f
        .density
        .unwrap_or_else(|| f.mass.unwrap_or(0.0) / o.area());
    Ok((b.name.clone(), lo, hi - lo, density))
}

/// Runs `floating-box` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let (name, bottom0, height, density) = the_box(case)?;
    let rho_w = case.fluid.phases[0].rho0;
    let draught_exact = density / rho_w * height;
    let report = ctx.run_or_reuse(case)?;
    let col = |table: &sph_sim::output::csv::CsvTable, c: &str| {
        table
            .column(c)
            .with_context(|| format!("column {c} missing"))
    };
    let t = col(&report.bodies, "t")?;
    let dz = col(&report.bodies, &format!("{name}_z"))?;
    let angle = col(&report.bodies, &format!("{name}_angle_deg"))?;
    let surge = col(&report.bodies, &format!("{name}_x"))?;
    let gt = col(&report.gauges, "t")?;
    let swl = case.blocks_top();
    let gauges: Vec<Vec<f64>> = case
        .output
        .gauges
        .iter()
        .map(|g| col(&report.gauges, &format!("{}_eta", g.name)))
        .collect::<Result<_>>()?;
    if gauges.is_empty() {
        bail!("the case has no free-surface gauge to measure the water level");
    }
    let end = report.summary.simulated_time_s;
    let in_window = |ts: &[f64], v: &[f64]| tail(ts, v, end - WINDOW);
    let dz_mean = mean(&in_window(&t, &dz));
    let level = swl
        + mean(
            &gauges
                .iter()
                .map(|g| mean(&in_window(&gt, g)))
                .collect::<Vec<_>>(),
        );
    let draught = level - (bottom0 + dz_mean);
    let err = 100.0 * (draught / draught_exact - 1.0);
    let pitch_max = in_window(&t, &angle)
        .iter()
        .fold(0.0f64, |a, &b| a.max(b.abs()));
    let surge_end = in_window(&t, &surge).last().copied().unwrap_or(f64::NAN);
    let (period, decrement) = heave_decay(&t, &dz, dz_mean);

    let mut out = Outcome::new(report.summary);
    let db = DRAUGHT.at(ctx.full);
    out.metric(
        "draught_error",
        err,
        "%",
        2,
        &DRAUGHT.targets(&format!(
            "Archimedes: D = {draught_exact:.4} m; mean over the last {WINDOW} s"
        )),
    )
    .against(0.0);
    out.metric(
        "draught",
        draught,
        "m",
        4,
        "against the water level of the gauges",
    )
    .against(draught_exact);
    out.metric(
        "water_level_change",
        1000.0 * (level - swl),
        "mm",
        2,
        "the gauges' mean level against the still-water level at rest",
    );
    out.metric(
        "pitch_max",
        pitch_max,
        "°",
        3,
        "≤ 0.5° over the last window",
    );
    out.metric(
        "surge_end",
        1000.0 * surge_end,
        "mm",
        2,
        "reported (a symmetric case: 0)",
    );
    out.metric(
        "heave_period",
        period,
        "s",
        3,
        "reported: twice the time from the first extreme of the heave to the next",
    );
    out.metric(
        "heave_log_decrement",
        decrement,
        "",
        3,
        "reported: per period, from the first two extremes",
    );
    out.check(
        format!("draught {} of Archimedes': {err:+.2} %", db.limit()),
        db.check(err),
    );
    out.check(
        format!(
            "pitch {} over the last {WINDOW} s: {pitch_max:.3}°",
            PITCH.limit()
        ),
        PITCH.check(pitch_max),
    );
    let plot = Plot {
        file: "heave.png",
        caption: "Heave of the box's bottom against Archimedes' equilibrium",
        title: "Floating box: draught against time",
        x: "t (s)",
        y: "draught (m)",
    };
    let series = [
        Series {
            label: "draught (against the initial level)".into(),
            points: t
                .iter()
                .zip(&dz)
                .map(|(&t, &z)| (t, swl - (bottom0 + z)))
                .collect(),
            style: Style::Line,
        },
        Series {
            label: format!("Archimedes' draught {draught_exact:.3} m"),
            points: vec![(0.0, draught_exact), (end, draught_exact)],
            style: Style::Dashed,
        },
    ];
    out.plot(ctx, plot, &series)?;
    Ok(out)
}

/// The finite samples of `v(t)` from time `from` on.
pub(super) fn tail(t: &[f64], v: &[f64], from: f64) -> Vec<f64> {
    t.iter()
        .zip(v)
        .filter(|(&t, v)| t >= from && v.is_finite())
        .map(|(_, &v)| v)
        .collect()
}

/// The mean of `v` (NaN-free input; 0 for none).
pub(super) fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The heave's period (s) and logarithmic decrement per period about `mean`, from its first
/// half oscillation: the first extreme after the release and the opposite extreme after it,
/// T = 2 (t₂ − t₁), δ = 2 ln(|d₁|/|d₂|) (the later, slower motion of the tank's water would
/// blur crossings of the mean); NaN when no such pair is found.
fn heave_decay(t: &[f64], z: &[f64], mean: f64) -> (f64, f64) {
    let d: Vec<f64> = z.iter().map(|v| v - mean).collect();
    // local extremes (strict turning points of the sampled series)
    let turns: Vec<usize> = (1..d.len().saturating_sub(1))
        .filter(|&k| (d[k] - d[k - 1]) * (d[k + 1] - d[k]) < 0.0)
        .collect();
    let Some(&k1) = turns.first() else {
        return (f64::NAN, f64::NAN);
    };
    let Some(&k2) = turns.iter().find(|&&k| k > k1 && d[k] * d[k1] < 0.0) else {
        return (f64::NAN, f64::NAN);
    };
    let period = 2.0 * (t[k2] - t[k1]);
    (period, 2.0 * (d[k1].abs() / d[k2].abs()).ln())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heave_decay_of_a_damped_cosine() {
        let (omega, zeta) = (2.0 * std::f64::consts::PI, 0.05);
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * 0.001).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 - 0.02 * (-zeta * omega * t).exp() * (omega * t + 0.3).cos())
            .collect();
        let (p, dec) = heave_decay(&t, &z, 0.3);
        assert!((p - 1.0).abs() < 0.01, "{p}");
        // δ = ζ ω T for light damping
        assert!((dec - zeta * omega).abs() < 0.03, "{dec}");
    }
}
