//! `floating-decay` (issue 16): the free heave and roll decay of the 2D ship section of
//! Sundsdal, Greco, Hanssen & Lugni (2025), whose decay tests give natural periods of 1.17 s
//! in heave and 1.28 s in roll with sway restrained (`cases/reference/
//! sundsdal2025_section_decay.csv`, copied from their CC0 data set with its citation).
//!
//! The section is released from rest above its equilibrium and heeled, with sway fixed, and
//! both motions are read off `bodies.csv`. The natural period is twice the mean spacing of the
//! successive extremes of the motion, and the logarithmic decrement per period comes from the
//! ratio of successive peak-to-peak heights, so that neither depends on where the motion's
//! mean lies (the water level moves a little as the section sinks in and the column
//! compresses). Extremes are taken while the peak-to-peak height stays above
//! [`KEEP`] of the first: below that, the tank's residual sloshing blurs them.

use super::floating::{mean, tail};
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{bail, Context, Result};
use sph_case::BodyMotionSpec;
use sph_cli::plot::{Series, Style};

/// The window before the end over which the settled heave and roll are averaged (s).
const SETTLE: f64 = 1.0;

/// Extremes are used while the peak-to-peak height is at least this share of the first.
const KEEP: f64 = 0.2;

/// The heave period against the experiment's (%). The coarse run (Δx = 0.04 m, h = 0.08 m)
/// has the section only 5 h wide and 2.5 h deep: it floats about 25 mm too high and its
/// bound only catches a broken coupling; the target is the full run's.
const HEAVE: ByResolution = ByResolution {
    full: Bound::within("heave period error", 0.0, 5.0, "%"),
    coarse: Bound::within("heave period error", 0.0, 20.0, "%"),
};

/// The roll period against the experiment's (%).
const ROLL: ByResolution = ByResolution {
    full: Bound::within("roll period error", 0.0, 5.0, "%"),
    coarse: Bound::within("roll period error", 0.0, 20.0, "%"),
};

/// A free decay measured from the extremes of a motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decay {
    /// Natural period (s).
    pub period: f64,
    /// Logarithmic decrement per period (mean over the extremes used).
    pub decrement: f64,
    /// Number of extremes used.
    pub extremes: usize,
}

/// The decay of the sampled motion `z(t)`: its alternating extremes after the release (the
/// first sample, at rest, is not one of them), kept while their peak-to-peak height is at
/// least `keep` of the first; `None` with fewer than three extremes. An extreme counts once
/// the motion has come back from it by 2 % of its whole range (a hysteresis, so that
/// sampling noise makes none), and its time is refined by a parabola through its samples.
pub fn decay(t: &[f64], z: &[f64], keep: f64) -> Option<Decay> {
    let finite = || z.iter().copied().filter(|v| v.is_finite());
    let range = finite().fold(f64::NEG_INFINITY, f64::max) - finite().fold(f64::INFINITY, f64::min);
    if range.is_nan() || range <= 0.0 || t.len() != z.len() {
        return None;
    }
    let eps = 0.02 * range;
    let mut ext: Vec<(f64, f64)> = Vec::new();
    // 0: not yet moved; +1: rising (tracking a maximum); −1: falling
    let mut dir = 0i8;
    let mut cand = 0usize;
    for k in 1..z.len() {
        let v = z[k];
        if !v.is_finite() {
            continue;
        }
        let c = z[cand];
        match dir {
            0 if (v - z[0]).abs() > eps => {
                dir = if v > z[0] { 1 } else { -1 };
                cand = k;
            }
            1 | -1 => {
                let s = f64::from(dir);
                if s * (v - c) > 0.0 {
                    cand = k;
                } else if s * (c - v) > eps {
                    ext.push(refine(t, z, cand));
                    dir = -dir;
                    cand = k;
                }
            }
            _ => {}
        }
    }
    let heights: Vec<f64> = ext.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    let first = *heights.first()?;
    let n = heights.iter().take_while(|&&h| h >= keep * first).count();
    // n heights span n + 1 extremes
    if n < 2 {
        return None;
    }
    let period = 2.0 * (ext[n].0 - ext[0].0) / n as f64;
    let decrement = 2.0 * (heights[0] / heights[n - 1]).ln() / (n - 1) as f64;
    Some(Decay {
        period,
        decrement,
        extremes: n + 1,
    })
}

/// The extreme at sample `k`, its time and value refined by the parabola through samples
/// k − 1, k, k + 1 (the sample itself at either end of the series).
fn refine(t: &[f64], z: &[f64], k: usize) -> (f64, f64) {
    if k == 0 || k + 1 >= z.len() {
        return (t[k], z[k]);
    }
    let (a, b, c) = (z[k - 1], z[k], z[k + 1]);
    let curv = a - 2.0 * b + c;
    let h = 0.5 * (t[k + 1] - t[k - 1]);
    if curv == 0.0 || !curv.is_finite() || h <= 0.0 {
        return (t[k], b);
    }
    // vertex of the parabola, in samples from k (|s| ≤ ½ for a true extreme)
    let s = (0.5 * (a - c) / curv).clamp(-0.5, 0.5);
    (t[k] + s * h, b - 0.25 * (a - c) * s)
}

/// Runs `floating-decay` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let Some(body) = case.geometry.bodies.first() else {
        bail!("the case has no body in geometry.bodies");
    };
    if !matches!(body.motion, BodyMotionSpec::Floating(_)) {
        bail!("body {} is not floating", body.name);
    }
    let name = &body.name;
    let refs = ctx.read_reference("sundsdal2025_section_decay.csv")?;
    let Some([t_heave, t_roll, ..]) = refs.first().map(Vec::as_slice) else {
        bail!("sundsdal2025_section_decay.csv holds no row of periods");
    };
    let (t_heave, t_roll) = (*t_heave, *t_roll);
    let report = ctx.run_or_reuse(case)?;
    let col = |c: &str| {
        report
            .bodies
            .column(c)
            .with_context(|| format!("column {c} missing from bodies.csv"))
    };
    let t = col("t")?;
    let heave = col(&format!("{name}_z"))?;
    let roll = col(&format!("{name}_angle_deg"))?;

    let end = report.summary.simulated_time_s;
    let mut out = Outcome::new(report.summary);
    let mut measure = |what: &str, series: &[f64], reference: f64, bound: &ByResolution| {
        let d = decay(&t, series, KEEP);
        let period = d.map_or(f64::NAN, |d| d.period);
        let err = 100.0 * (period / reference - 1.0);
        out.metric(
            &format!("{what}_period"),
            period,
            "s",
            3,
            &format!("experiment: {reference} s"),
        )
        .against(reference);
        out.metric(
            &format!("{what}_period_error"),
            err,
            "%",
            1,
            &bound.targets("against the decay tests of Sundsdal et al. (2025)"),
        )
        .against(0.0);
        out.metric(
            &format!("{what}_log_decrement"),
            d.map_or(f64::NAN, |d| d.decrement),
            "",
            2,
            "reported: per period, from successive peak-to-peak heights (no published value)",
        );
        out.metric(
            &format!("{what}_extremes"),
            d.map_or(0.0, |d| d.extremes as f64),
            "",
            0,
            "extremes used (peak-to-peak ≥ 20 % of the first)",
        );
        let b = bound.at(ctx.full);
        out.check(
            format!(
                "{what} period {} of the experiment's {reference} s: {err:+.1} %",
                b.limit()
            ),
            b.check(err),
        );
    };
    measure("heave", &heave, t_heave, &HEAVE);
    measure("roll", &roll, t_roll, &ROLL);
    // where the motions settle (the case's release: +20 mm and +5° from the upright
    // equilibrium, so −20 mm and −5° there)
    let settled = |v: &[f64]| mean(&tail(&t, v, end - SETTLE));
    out.metric(
        "heave_settled",
        1000.0 * settled(&heave),
        "mm",
        1,
        "reported: mean over the last second (the release is 20 mm above the equilibrium)",
    );
    out.metric(
        "roll_settled",
        settled(&roll),
        "°",
        2,
        "reported: mean over the last second (the release is heeled by 5°)",
    );

    let line = |label: &str, v: &[f64], scale: f64| Series {
        label: label.into(),
        points: t.iter().zip(v).map(|(&t, &v)| (t, scale * v)).collect(),
        style: Style::Line,
    };
    out.plot(
        ctx,
        Plot {
            file: "heave.png",
            caption: "Heave of the section's centre of gravity after its release",
            title: "Floating section: heave decay",
            x: "t (s)",
            y: "heave (mm)",
        },
        &[line("heave (mm)", &heave, 1000.0)],
    )?;
    out.plot(
        ctx,
        Plot {
            file: "roll.png",
            caption: "Roll of the section after its release (sway fixed)",
            title: "Floating section: roll decay",
            x: "t (s)",
            y: "roll (°)",
        },
        &[line("roll (°)", &roll, 1.0)],
    )?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn damped(t: &[f64], omega: f64, zeta: f64, mean: f64) -> Vec<f64> {
        t.iter()
            .map(|&t| mean + 0.02 * (-zeta * omega * t).exp() * (omega * t).cos())
            .collect()
    }

    #[test]
    fn decay_of_a_damped_cosine_whatever_its_mean() {
        let (omega, zeta) = (2.0 * std::f64::consts::PI / 1.2, 0.04);
        let t: Vec<f64> = (0..6000).map(|k| k as f64 * 0.001).collect();
        for mean in [0.0, 0.3, -1.0] {
            let d = decay(&t, &damped(&t, omega, zeta, mean), KEEP).unwrap();
            // the damped period is 2π/(ω√(1−ζ²))
            let td = 1.2 / (1.0 - zeta * zeta).sqrt();
            assert!((d.period - td).abs() < 0.002, "{d:?}");
            // δ = 2π ζ/√(1−ζ²)
            let dec = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
            assert!((d.decrement - dec).abs() < 0.01, "{d:?}");
            assert!(d.extremes >= 5, "{d:?}");
        }
    }

    #[test]
    fn sampling_noise_does_not_make_extremes() {
        let omega = 2.0 * std::f64::consts::PI;
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 0.001).collect();
        // a ripple of 1e-6 on top: many spurious turning points near each extreme
        let z: Vec<f64> = damped(&t, omega, 0.05, 0.0)
            .iter()
            .zip(&t)
            .map(|(z, t)| z + 1e-6 * (900.0 * t).sin())
            .collect();
        let d = decay(&t, &z, KEEP).unwrap();
        assert!((d.period - 1.0).abs() < 0.01, "{d:?}");
    }

    #[test]
    fn no_decay_without_an_oscillation() {
        let t: Vec<f64> = (0..100).map(f64::from).collect();
        assert_eq!(decay(&t, &t, KEEP), None);
        assert_eq!(decay(&[], &[], KEEP), None);
    }
}
