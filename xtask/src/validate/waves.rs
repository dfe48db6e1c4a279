//! The wave cases: `regular-waves-flume` (linear regular waves in a flat flume with a damping
//! zone) and `cnoidal-beach-1in35` (the paper's problem 3, cnoidal waves on a 1:35 beach).
//!
//! Wave height at a gauge = the mean zero-upcrossing height over a window: the record in the
//! window minus its mean is cut at its upcrossings of zero, and each wave's height is its
//! maximum minus its minimum. Windows open one period after the first fully ramped wave can
//! reach the gauge (ramp + travel at the group velocity + one period).

use super::{Check, Ctx, Metric, Outcome};
use anyhow::{anyhow, Result};
use sph_boundaries::wavemaker::{CnoidalWave, LinearWave};
use sph_case::{apply_overrides, Case, Motion};
use sph_cli::plot::{line_plot, Series, Style};
use sph_sim::output::csv::CsvTable;
use std::f64::consts::PI;

/// Statistics of the waves in a window of a gauge record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveStats {
    /// Mean zero-upcrossing height (m).
    pub height: f64,
    /// Number of whole waves.
    pub waves: usize,
    /// Mean level over the window (m above still water): the set-up (or set-down).
    pub mean: f64,
    /// Mean crest elevation (m above still water).
    pub crest: f64,
    /// Mean trough elevation (m above still water).
    pub trough: f64,
}

/// Zero-upcrossing analysis of η(t) over [t0, t1]; NaN heights where no whole wave fits.
pub fn wave_stats(t: &[f64], eta: &[f64], t0: f64, t1: f64) -> WaveStats {
    let idx: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= t0 && t[i] <= t1 && eta[i].is_finite())
        .collect();
    if idx.len() < 3 {
        return WaveStats {
            height: f64::NAN,
            mean: f64::NAN,
            crest: f64::NAN,
            trough: f64::NAN,
            waves: 0,
        };
    }
    let mean = idx.iter().map(|&i| eta[i]).sum::<f64>() / idx.len() as f64;
    let ups: Vec<usize> = idx
        .windows(2)
        .filter(|w| eta[w[0]] - mean < 0.0 && eta[w[1]] - mean >= 0.0)
        .map(|w| w[1])
        .collect();
    let (mut hs, mut cs, mut ts) = (Vec::new(), Vec::new(), Vec::new());
    for w in ups.windows(2) {
        let seg = &eta[w[0]..w[1]];
        let max = seg
            .iter()
            .cloned()
            .filter(|v| v.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        let min = seg
            .iter()
            .cloned()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        hs.push(max - min);
        cs.push(max);
        ts.push(min);
    }
    let avg = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    WaveStats {
        height: avg(&hs),
        waves: hs.len(),
        mean,
        crest: avg(&cs),
        trough: avg(&ts),
    }
}

/// The complex amplitude Z of the component at ω of η(t) = Re[Z e^{−iωt}] over [t0, t1]
/// (trapezoidal rule).
fn fourier(t: &[f64], eta: &[f64], omega: f64, t0: f64, t1: f64) -> (f64, f64) {
    let (mut re, mut im, mut span) = (0.0, 0.0, 0.0);
    for i in 1..t.len() {
        if t[i - 1] < t0 || t[i] > t1 || !eta[i].is_finite() || !eta[i - 1].is_finite() {
            continue;
        }
        let dt = t[i] - t[i - 1];
        for (tt, e) in [(t[i - 1], eta[i - 1]), (t[i], eta[i])] {
            re += 0.5 * dt * e * (omega * tt).cos();
            im += 0.5 * dt * e * (omega * tt).sin();
        }
        span += dt;
    }
    (2.0 * re / span, 2.0 * im / span)
}

/// Reflection coefficient |R|/|I| by the two-gauge method of Goda & Suzuki (1976) at the wave
/// number k, from gauges at x1, x2 over [t0, t1].
#[allow(clippy::too_many_arguments)]
pub fn goda_suzuki(
    t: &[f64],
    eta1: &[f64],
    eta2: &[f64],
    x1: f64,
    x2: f64,
    k: f64,
    omega: f64,
    t0: f64,
    t1: f64,
) -> (f64, f64, f64) {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
    let ex = |p: f64| (p.cos(), p.sin());
    let abs = |a: C| (a.0 * a.0 + a.1 * a.1).sqrt();
    let z1 = fourier(t, eta1, omega, t0, t1);
    let z2 = fourier(t, eta2, omega, t0, t1);
    // Z(x) = I e^{ikx} + R e^{−ikx}
    let d = 2.0 * (k * (x1 - x2)).sin(); // D = 2i sin(k(x1 − x2))
    let i_num = sub(mul(z1, ex(-k * x2)), mul(z2, ex(-k * x1)));
    let r_num = sub(mul(z2, ex(k * x1)), mul(z1, ex(k * x2)));
    let (ai, ar) = (abs(i_num) / d.abs(), abs(r_num) / d.abs());
    (ar / ai, 2.0 * ai, 2.0 * ar)
}

fn first_paddle(case: &Case) -> Result<sph_case::Paddle> {
    case.geometry
        .paddles
        .first()
        .cloned()
        .ok_or_else(|| anyhow!("the case has no paddle"))
}

fn gauge_x(case: &Case, name: &str) -> Result<f64> {
    case.output
        .gauges
        .iter()
        .find(|g| g.name == name)
        .map(|g| g.x)
        .ok_or_else(|| anyhow!("the case has no gauge `{name}`"))
}

fn column(t: &CsvTable, name: &str) -> Result<Vec<f64>> {
    t.column(name)
        .ok_or_else(|| anyhow!("no column `{name}` in gauges.csv"))
}

/// `regular-waves-flume`.
pub fn run_regular(ctx: &Ctx) -> Result<Outcome> {
    let mut case = ctx.case.clone();
    let paddle = first_paddle(&case)?;
    let Motion::Regular {
        height,
        period,
        ramp_periods,
        ..
    } = paddle.motion
    else {
        return Err(anyhow!("the flume's paddle must be Regular"));
    };
    let h_target = height.ok_or_else(|| anyhow!("the flume's paddle must give a height"))?;
    let g = case.gravity_magnitude();
    let depth = case.paddle_depth(&paddle);
    let w = LinearWave::new(period, depth, g);
    let xp = paddle.x;
    let xs = case
        .geometry
        .damping
        .first()
        .map_or(f64::INFINITY, |d| d.x_start.min(d.x_end));
    let names = ["g1L", "g15L", "g2L"];
    let windows: Vec<(f64, f64, f64, f64)> = names
        .iter()
        .map(|n| {
            let xg = gauge_x(&case, n)?;
            let ta = ramp_periods * period + (xg - xp) / w.group_velocity + period;
            let tb = ta + 5.0 * period;
            // waves reflected anywhere in the damping zone return to the gauge at the earliest at
            let tr = ((xs - xp) + (xs - xg)) / w.group_velocity;
            Ok((xg, ta, tb, tr))
        })
        .collect::<Result<_>>()?;
    let t_windows_end = windows.iter().map(|w| w.2).fold(0.0, f64::max);
    // the case file stops at the end of the last window; the --full run goes on until waves
    // reflected in the damping zone have come back to the 1.5 L gauge (and two periods more, to
    // settle) and two more periods have passed, for the reflection coefficient
    let t_reflected = windows[1].3 + 2.0 * period;
    let end = if ctx.full {
        case.time.end.max(t_reflected + 2.0 * period + 0.05)
    } else {
        case.time.end.min(t_windows_end + 0.05)
    };
    case = apply_overrides(&case, &[format!("time.end={end}")]).map_err(|e| anyhow!("{e}"))?;
    let report = ctx.run_or_reuse(&case)?;
    let t = column(&report.gauges, "t")?;
    let mut out = Outcome {
        summary: Some(report.summary.clone()),
        ..Default::default()
    };
    let bound = if ctx.full { 5.0 } else { 25.0 };
    let mut series = Vec::new();
    for (n, &(xg, ta, tb, tr)) in names.iter().zip(&windows) {
        let eta = column(&report.gauges, &format!("{n}_eta"))?;
        let st = wave_stats(&t, &eta, ta, tb);
        let err = 100.0 * (st.height / h_target - 1.0);
        out.metrics.push(Metric::new(
            &format!("{n}_height"),
            st.height,
            "m",
            4,
            &format!("H = {h_target} m ± 5 % (CI coarse ± 25 %)"),
        ));
        out.metrics.push(Metric::new(
            &format!("{n}_height_error"),
            err,
            "%",
            1,
            "reported",
        ));
        out.checks.push(Check::new(
            format!("{n} (x = {xg:.3} m): H = {:.4} m, {err:+.1} % of {h_target} m over t ∈ [{ta:.2}, {tb:.2}] s ({} waves), within ±{bound} %", st.height, st.waves),
            err.abs() <= bound && st.waves >= 4,
        ));
        out.checks.push(Check::new(
            format!("{n}: window ends ({tb:.2} s) before waves reflected from the damping zone can return ({tr:.2} s)"),
            tb <= tr + 1e-9,
        ));
        series.push(Series::new(
            format!("{n}, x = {xg:.2} m"),
            t.iter().cloned().zip(eta.iter().cloned()).collect(),
            Style::Line,
        ));
    }
    out.notes.push(format!(
        "Linear theory: k = {:.4} 1/m, L = {:.4} m, kd = {:.4}, c = {:.4} m/s, c_g = {:.4} m/s; Biesel H/S = {:.4}, stroke {:.4} m; Ursell number {:.2}. \
         Window of a gauge at x: from T_ramp + (x − x_p)/c_g + T for five periods; waves reflected in the damping zone (from x_s = {xs} m) come back at ((x_s − x_p) + (x_s − x))/c_g at the earliest.",
        w.k, w.length, w.kd, w.celerity, w.group_velocity, w.height_to_stroke, h_target / w.height_to_stroke, w.ursell(h_target, depth)
    ));
    // reflection left by the damping zone: two-gauge method over the late part of the run
    let late0 = t_reflected;
    let end = report.summary.simulated_time_s;
    if let (Ok(x1), Ok(x2)) = (gauge_x(&case, "g15L"), gauge_x(&case, "g175L")) {
        let n_per = ((end - late0) / period).floor();
        if n_per >= 2.0 {
            let e1 = column(&report.gauges, "g15L_eta")?;
            let e2 = column(&report.gauges, "g175L_eta")?;
            let t1 = late0 + n_per * period;
            let (kr, hi, hr) = goda_suzuki(&t, &e1, &e2, x1, x2, w.k, 2.0 * PI / period, late0, t1);
            out.metrics.push(Metric::new(
                "reflection_coefficient",
                kr,
                "",
                2,
                "reported (Goda & Suzuki 1976, gauges g15L, g175L)",
            ));
            out.notes.push(format!(
                "Reflection: over t ∈ [{late0:.2}, {t1:.2}] s, after waves reflected in the damping zone have returned, the two-gauge method (Goda & Suzuki 1976) at x = {x1:.3} and {x2:.3} m gives incident H_I = {hi:.4} m, reflected H_R = {hr:.4} m, K_r = {kr:.3}."
            ));
        } else {
            out.notes.push("Reflection not measured in this run: it stops at the end of the height windows (the `--full` run goes on and measures it).".into());
        }
    }
    let eta_sponge = column(&report.gauges, "sponge_eta").ok();
    if let Some(es) = eta_sponge {
        let (ta, tb) = (windows[2].1, windows[2].2);
        let st = wave_stats(&t, &es, ta + 2.0 * period, tb + 2.0 * period);
        out.metrics.push(Metric::new(
            "height_in_damping_zone",
            st.height,
            "m",
            3,
            "reported: the damping zone's gauge",
        ));
    }
    line_plot(
        &ctx.dir.join("gauges.png"),
        "Regular waves: free surface at the gauges",
        "t (s)",
        "η (m)",
        &series,
    )?;
    out.plots.push((
        "Free-surface elevation at 1, 1.5 and 2 wavelengths from the paddle".into(),
        "gauges.png".into(),
    ));
    let b = &report.bodies;
    if let (Some(tb), Some(fx)) = (b.column("t"), b.column("paddle_fx")) {
        line_plot(
            &ctx.dir.join("paddle_force.png"),
            "Horizontal force of the water on the paddle",
            "t (s)",
            "F_x (N/m)",
            &[Series::new(
                "paddle",
                tb.into_iter().zip(fx).collect(),
                Style::Line,
            )],
        )?;
        out.plots
            .push(("Paddle force".into(), "paddle_force.png".into()));
    }
    Ok(out)
}

/// `cnoidal-beach-1in35`.
pub fn run_cnoidal(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let paddle = first_paddle(case)?;
    let Motion::Cnoidal {
        height,
        period,
        ramp_periods,
    } = paddle.motion
    else {
        return Err(anyhow!("the beach's paddle must be Cnoidal"));
    };
    let g = case.gravity_magnitude();
    let depth = case.paddle_depth(&paddle);
    let cw =
        CnoidalWave::new(height, period, depth, g).ok_or_else(|| anyhow!("no cnoidal wave"))?;
    let xp = paddle.x;
    let toe = gauge_x(case, "toe")?;
    // the coarse (CI) run stops after four periods at the toe; the case file's end time gives
    // the gauges up the slope their windows too
    let toe_end = ramp_periods * period + (toe - xp) / cw.celerity + 5.0 * period + 0.05;
    let case = &if ctx.full {
        case.clone()
    } else {
        let end = case.time.end.min(toe_end);
        apply_overrides(case, &[format!("time.end={end}")]).map_err(|e| anyhow!("{e}"))?
    };
    let report = ctx.run_or_reuse(case)?;
    let t = column(&report.gauges, "t")?;
    let end = report.summary.simulated_time_s;
    let mut out = Outcome {
        summary: Some(report.summary.clone()),
        ..Default::default()
    };
    // window of a gauge: from the arrival of the first ramped wave + one period, to the end
    // in whole periods; the wave travels at the cnoidal celerity over the flat bed and at the
    // shallow-water speed √(g(h + H/2)) of the local still-water depth h up the slope
    let (bed_x, bed_z) = slope(case);
    let arrival = |x: f64| {
        let n = 400;
        let mut t = 0.0;
        for i in 0..n {
            let xi = xp + (x - xp) * (i as f64 + 0.5) / n as f64;
            let h = depth - (interp_bed(&bed_x, &bed_z, xi) - bed_z[0]);
            let c = if h >= depth - 1e-9 {
                cw.celerity
            } else {
                (g * (h.max(0.0) + 0.5 * height)).sqrt()
            };
            t += (x - xp) / n as f64 / c;
        }
        t
    };
    let window = |x: f64| {
        let ta = ramp_periods * period + arrival(x) + period;
        let n = ((end - ta) / period).floor().max(0.0);
        (ta, ta + n * period)
    };
    // the toe: four periods, at every resolution
    let (ta, _) = window(toe);
    let tb = ta + 4.0 * period;
    let eta_toe = column(&report.gauges, "toe_eta")?;
    let st = wave_stats(&t, &eta_toe, ta, tb);
    let err = 100.0 * (st.height / height - 1.0);
    let bound = if ctx.full { 5.0 } else { 30.0 };
    out.metrics.push(Metric::new(
        "toe_height",
        st.height,
        "m",
        3,
        &format!("H = {height} m ± 5 % (CI coarse ± 30 %)"),
    ));
    out.metrics
        .push(Metric::new("toe_height_error", err, "%", 0, "reported"));
    out.checks.push(Check::new(
        format!("toe (x = {toe} m): H = {:.4} m, {err:+.1} % of {height} m over t ∈ [{ta:.2}, {tb:.2}] s ({} waves), within ±{bound} %", st.height, st.waves),
        err.abs() <= bound && st.waves >= 3 && tb <= end,
    ));
    // along the slope
    let mut profile = CsvTable::new(&[
        "x",
        "still_depth",
        "height",
        "setup",
        "crest",
        "trough",
        "waves",
    ]);
    let mut hx = Vec::new();
    let (mut sx, mut cx, mut tx) = (Vec::new(), Vec::new(), Vec::new());
    let mut best = (f64::NEG_INFINITY, f64::NAN);
    for gg in &case.output.gauges {
        let eta = column(&report.gauges, &format!("{}_eta", gg.name))?;
        let (a, b) = window(gg.x);
        let s = wave_stats(&t, &eta, a, b);
        let d = depth - (interp_bed(&bed_x, &bed_z, gg.x) - bed_z[0]);
        profile.push(vec![
            gg.x,
            d,
            s.height,
            s.mean,
            s.crest,
            s.trough,
            s.waves as f64,
        ]);
        if s.height.is_finite() {
            hx.push((gg.x, s.height));
            sx.push((gg.x, s.mean));
            cx.push((gg.x, s.crest));
            tx.push((gg.x, s.trough));
            if gg.x >= toe && s.waves >= 2 && s.height > best.0 {
                best = (s.height, gg.x);
            }
        }
        if ctx.full && ["d030", "d020", "d015", "d010"].contains(&gg.name.as_str()) {
            out.metrics.push(Metric::new(
                &format!("{}_height", gg.name),
                s.height,
                "m",
                3,
                "reported (no tabulated data)",
            ));
            out.metrics.push(Metric::new(
                &format!("{}_setup", gg.name),
                s.mean,
                "m",
                3,
                "reported",
            ));
        }
    }
    profile.write(&ctx.dir.join("slope_profile.csv"))?;
    let xb = best.1;
    let db = depth - (interp_bed(&bed_x, &bed_z, xb) - bed_z[0]);
    if ctx.full {
        out.metrics.push(Metric::new(
            "breaking_x",
            xb,
            "m",
            1,
            "reported: the gauge of the largest height on the slope",
        ));
        out.metrics
            .push(Metric::new("breaking_depth", db, "m", 2, "reported"));
        out.metrics
            .push(Metric::new("breaking_height", best.0, "m", 3, "reported"));
    } else {
        out.notes.push("The coarse run stops after the toe's window, before the waves have run up the slope for long: the slope profile and the breaking point are `--full` figures (those below are from the part of the slope the coarse run covers).".into());
    }
    out.notes.push(format!(
        "Cnoidal wave (first order): m = {:.6}, λ = {:.3} m, c = {:.3} m/s, trough {:.4} m; Ursell number {:.1}. \
         Gauge windows open one period after the first ramped wave can arrive (the cnoidal celerity over the flat bed, √(g(h + H/2)) up the slope) and run to the end in whole periods (four periods at the toe). Breaking is taken where the wave height along the slope peaks \
         (gauges every 0.5 m): x = {xb:.2} m, still-water depth {db:.3} m, H = {:.3} m, H/d = {:.2}. \
         Ting & Kirby (1994) report their spilling breaker (H = 0.125 m, d = 0.4 m, T = 2 s, 1:35) breaking near a still-water depth of 0.2 m; no tabulated data are shipped, so this is reported, not tested.",
        cw.m, cw.length, cw.celerity, cw.trough, height * cw.length.powi(2) / depth.powi(3), best.0, best.0 / db
    ));
    line_plot(
        &ctx.dir.join("slope_profile.png"),
        "Cnoidal waves on a 1:35 beach: height, set-up and envelopes",
        "x (m)",
        "m",
        &[
            Series::new("wave height H", hx, Style::Line),
            Series::new("mean level (set-up)", sx, Style::Line),
            Series::new("mean crest", cx, Style::Dashed),
            Series::new("mean trough", tx, Style::Dashed),
            Series::new(
                "bed − still water",
                bed_x
                    .iter()
                    .zip(&bed_z)
                    .map(|(&x, &z)| (x, z - bed_z[0] - depth))
                    .collect(),
                Style::Line,
            ),
        ],
    )?;
    out.plots.push((
        "Wave height, set-up and crest/trough envelopes along the flume and the slope".into(),
        "slope_profile.png".into(),
    ));
    let mut series = Vec::new();
    for n in ["toe", "d030", "d020", "d015", "d010"] {
        if let Ok(e) = column(&report.gauges, &format!("{n}_eta")) {
            series.push(Series::new(
                n,
                t.iter().cloned().zip(e).collect(),
                Style::Line,
            ));
        }
    }
    line_plot(
        &ctx.dir.join("gauges.png"),
        "Cnoidal waves: free surface at the toe and on the slope",
        "t (s)",
        "η (m)",
        &series,
    )?;
    out.plots.push((
        "Free surface at the toe and at still-water depths 0.30, 0.20, 0.15, 0.10 m".into(),
        "gauges.png".into(),
    ));
    Ok(out)
}

/// The bed polyline of the case's first wall (x, z), sorted by x.
fn slope(case: &Case) -> (Vec<f64>, Vec<f64>) {
    let mut pts: Vec<(f64, f64)> = match case.geometry.walls.first() {
        Some(sph_case::Wall::Polyline { points, .. }) => points.clone(),
        _ => vec![(0.0, 0.0), (1.0, 0.0)],
    };
    // the bed: drop the vertical end walls' tops
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup_by(|a, b| a.0 == b.0);
    (
        pts.iter().map(|p| p.0).collect(),
        pts.iter().map(|p| p.1).collect(),
    )
}

fn interp_bed(x: &[f64], z: &[f64], at: f64) -> f64 {
    super::phases::interp(x, z, at).unwrap_or(if at < x[0] { z[0] } else { z[z.len() - 1] })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upcrossing_heights_of_a_sine() {
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let eta: Vec<f64> = t
            .iter()
            .map(|&t| 0.03 + 0.04 * (2.0 * PI * t / 1.3).sin())
            .collect();
        let s = wave_stats(&t, &eta, 1.0, 15.0);
        assert!((s.height - 0.08).abs() < 1e-3, "{s:?}");
        assert!((s.mean - 0.03).abs() < 2e-3);
        assert!(s.waves >= 9);
    }

    #[test]
    fn goda_suzuki_separates_incident_and_reflected() {
        let (k, w) = (3.0, 5.0);
        let (ai, ar) = (0.04, 0.01);
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 0.005).collect();
        let at = |x: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| ai * (k * x - w * t).cos() + ar * (k * x + w * t + 0.7).cos())
                .collect()
        };
        let (x1, x2) = (3.0, 3.0 + PI / (2.0 * k));
        let p = 2.0 * PI / w;
        let (kr, hi, hr) = goda_suzuki(&t, &at(x1), &at(x2), x1, x2, k, w, 1.0, 1.0 + 5.0 * p);
        assert!((kr - 0.25).abs() < 0.01, "K_r = {kr}");
        assert!((hi - 0.08).abs() < 0.002 && (hr - 0.02).abs() < 0.002);
    }
}
