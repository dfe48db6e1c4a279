//! The wave cases: `regular-waves-flume` (linear regular waves in a flat flume with a damping
//! zone) and `cnoidal-beach-1in35` (the paper's problem 3, cnoidal waves on a 1:35 beach).
//!
//! Wave height at a gauge = the mean zero-upcrossing height over a window: the record in the
//! window minus its mean is cut at its upcrossings of zero, and each wave's height is its
//! maximum minus its minimum. Windows open one period after the first fully ramped wave can
//! reach the gauge (ramp + travel at the group velocity + one period).

use super::{with_sets, Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{anyhow, Result};
use sph_boundaries::wavemaker::{CnoidalWave, LinearWave};
use sph_case::{Case, Motion};
use sph_cli::plot::{Series, Style};
use sph_sim::output::csv::CsvTable;
use sph_sim::RunReport;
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

/// The wave height's error at the flume's gauges against the paddle's H (%).
const FLUME_HEIGHT: ByResolution = ByResolution {
    full: Bound::within("wave height error", 0.0, 5.0, "%"),
    coarse: Bound::within("wave height error", 0.0, 25.0, "%"),
};

/// The whole waves a flume gauge's window must hold.
const FLUME_WAVES: Bound = Bound::at_least("waves", 4.0, "");

/// The wave height's error at the toe of the beach against the paddle's H (%).
const TOE_HEIGHT: ByResolution = ByResolution {
    full: Bound::within("wave height error", 0.0, 5.0, "%"),
    coarse: Bound::within("wave height error", 0.0, 30.0, "%"),
};

/// The whole waves the toe's window must hold.
const TOE_WAVES: Bound = Bound::at_least("waves", 3.0, "");

/// Slack of the comparisons of window times (s): rounding only.
const TIME_SLACK: f64 = 1e-9;

/// The flume's gauges at 1, 1.5 and 2 wavelengths from the paddle.
const FLUME_GAUGES: [&str; 3] = ["g1L", "g15L", "g2L"];

/// The window of a gauge and when reflected waves can come back to it (s).
#[derive(Clone, Copy, Debug)]
struct Window {
    /// The gauge's x (m).
    x: f64,
    /// Start.
    start: f64,
    /// End.
    end: f64,
    /// The earliest return of waves reflected in the damping zone.
    reflected: f64,
}

/// The flume as its case sets it up.
struct Flume {
    /// The case, its end time set for this resolution.
    case: Case,
    /// The paddle's wave height (m) and period (s).
    height: f64,
    period: f64,
    /// Linear theory of the wave.
    w: LinearWave,
    /// Still-water depth at the paddle (m).
    depth: f64,
    /// The start of the damping zone (m).
    xs: f64,
    /// The windows of [`FLUME_GAUGES`].
    windows: Vec<Window>,
    /// When waves reflected in the damping zone have come back to the 1.5 L gauge and
    /// settled (s).
    t_reflected: f64,
}

impl Flume {
    fn new(ctx: &Ctx) -> Result<Self> {
        let case = ctx.case.clone();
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
        let height = height.ok_or_else(|| anyhow!("the flume's paddle must give a height"))?;
        let depth = case.paddle_depth(&paddle);
        let w = LinearWave::new(period, depth, case.gravity_magnitude());
        let xp = paddle.x;
        let xs = case
            .geometry
            .damping
            .first()
            .map_or(f64::INFINITY, |d| d.x_start.min(d.x_end));
        let windows: Vec<Window> = FLUME_GAUGES
            .iter()
            .map(|n| {
                let x = gauge_x(&case, n)?;
                let start = ramp_periods * period + (x - xp) / w.group_velocity + period;
                // waves reflected anywhere in the damping zone return to the gauge at the
                // earliest at
                let reflected = ((xs - xp) + (xs - x)) / w.group_velocity;
                Ok(Window {
                    x,
                    start,
                    end: start + 5.0 * period,
                    reflected,
                })
            })
            .collect::<Result<_>>()?;
        let t_windows_end = windows.iter().map(|w| w.end).fold(0.0, f64::max);
        // the case file stops at the end of the last window; the --full run goes on until waves
        // reflected in the damping zone have come back to the 1.5 L gauge (and two periods
        // more, to settle) and two more periods have passed, for the reflection coefficient
        let t_reflected = windows[1].reflected + 2.0 * period;
        let end = if ctx.full {
            case.time.end.max(t_reflected + 2.0 * period + 0.05)
        } else {
            case.time.end.min(t_windows_end + 0.05)
        };
        Ok(Flume {
            case: with_sets(&case, &[format!("time.end={end}")])?,
            height,
            period,
            w,
            depth,
            xs,
            windows,
            t_reflected,
        })
    }

    /// The heights at the gauges and their checks; the gauges' series.
    fn heights(&self, ctx: &Ctx, gauges: &CsvTable, out: &mut Outcome) -> Result<Vec<Series>> {
        let t = column(gauges, "t")?;
        let h_target = self.height;
        let bound = FLUME_HEIGHT.at(ctx.full);
        let mut series = Vec::new();
        for (n, win) in FLUME_GAUGES.iter().zip(&self.windows) {
            let Window {
                x: xg,
                start: ta,
                end: tb,
                reflected: tr,
            } = *win;
            let eta = column(gauges, &format!("{n}_eta"))?;
            let st = wave_stats(&t, &eta, ta, tb);
            let err = 100.0 * (st.height / h_target - 1.0);
            out.metric(
                &format!("{n}_height"),
                st.height,
                "m",
                4,
                &format!(
                    "H = {h_target} m {} (CI coarse {})",
                    FLUME_HEIGHT.full.short(),
                    FLUME_HEIGHT.coarse.short()
                ),
            );
            out.metric(&format!("{n}_height_error"), err, "%", 1, "reported");
            out.check(
                format!("{n} (x = {xg:.3} m): H = {:.4} m, {err:+.1} % of {h_target} m over t ∈ [{ta:.2}, {tb:.2}] s ({} waves, {}), {}", st.height, st.waves, FLUME_WAVES.limit(), bound.limit()),
                bound.check(err) && FLUME_WAVES.check(st.waves as f64),
            );
            out.check(
                format!("{n}: window ends ({tb:.2} s) before waves reflected from the damping zone can return ({tr:.2} s)"),
                tb <= tr + TIME_SLACK,
            );
            series.push(Series::new(
                format!("{n}, x = {xg:.2} m"),
                t.iter().cloned().zip(eta.iter().cloned()).collect(),
                Style::Line,
            ));
        }
        Ok(series)
    }

    /// The note on linear theory and the windows.
    fn theory_note(&self) -> String {
        let (w, h) = (&self.w, self.height);
        format!(
            "Linear theory: k = {:.4} 1/m, L = {:.4} m, kd = {:.4}, c = {:.4} m/s, c_g = {:.4} m/s; Biesel H/S = {:.4}, stroke {:.4} m; Ursell number {:.2}. \
             Window of a gauge at x: from T_ramp + (x − x_p)/c_g + T for five periods; waves reflected in the damping zone (from x_s = {} m) come back at ((x_s − x_p) + (x_s − x))/c_g at the earliest.",
            w.k, w.length, w.kd, w.celerity, w.group_velocity, w.height_to_stroke, h / w.height_to_stroke, w.ursell(h, self.depth), self.xs
        )
    }

    /// The reflection left by the damping zone: the two-gauge method over the late part of the
    /// run; and the height in the damping zone.
    fn reflection(&self, report: &RunReport, out: &mut Outcome) -> Result<()> {
        let (period, late0) = (self.period, self.t_reflected);
        let end = report.summary.simulated_time_s;
        let t = column(&report.gauges, "t")?;
        if let (Ok(x1), Ok(x2)) = (gauge_x(&self.case, "g15L"), gauge_x(&self.case, "g175L")) {
            let n_per = ((end - late0) / period).floor();
            if n_per >= 2.0 {
                let e1 = column(&report.gauges, "g15L_eta")?;
                let e2 = column(&report.gauges, "g175L_eta")?;
                let t1 = late0 + n_per * period;
                let omega = 2.0 * PI / period;
                let (kr, hi, hr) = goda_suzuki(&t, &e1, &e2, x1, x2, self.w.k, omega, late0, t1);
                out.metric(
                    "reflection_coefficient",
                    kr,
                    "",
                    2,
                    "reported (Goda & Suzuki 1976, gauges g15L, g175L)",
                );
                out.notes.push(format!(
                    "Reflection: over t ∈ [{late0:.2}, {t1:.2}] s, after waves reflected in the damping zone have returned, the two-gauge method (Goda & Suzuki 1976) at x = {x1:.3} and {x2:.3} m gives incident H_I = {hi:.4} m, reflected H_R = {hr:.4} m, K_r = {kr:.3}."
                ));
            } else {
                out.notes.push("Reflection not measured in this run: it stops at the end of the height windows (the `--full` run goes on and measures it).".into());
            }
        }
        if let Ok(es) = column(&report.gauges, "sponge_eta") {
            let (ta, tb) = (self.windows[2].start, self.windows[2].end);
            let st = wave_stats(&t, &es, ta + 2.0 * period, tb + 2.0 * period);
            out.metric(
                "height_in_damping_zone",
                st.height,
                "m",
                3,
                "reported: the damping zone's gauge",
            );
        }
        Ok(())
    }
}

/// `regular-waves-flume`.
pub fn run_regular(ctx: &Ctx) -> Result<Outcome> {
    let flume = Flume::new(ctx)?;
    let report = ctx.run_or_reuse(&flume.case)?;
    let mut out = Outcome::new(report.summary.clone());
    let series = flume.heights(ctx, &report.gauges, &mut out)?;
    out.notes.push(flume.theory_note());
    flume.reflection(&report, &mut out)?;
    let plot = Plot {
        file: "gauges.png",
        caption: "Free-surface elevation at 1, 1.5 and 2 wavelengths from the paddle",
        title: "Regular waves: free surface at the gauges",
        x: "t (s)",
        y: "η (m)",
    };
    out.plot(ctx, plot, &series)?;
    let b = &report.bodies;
    if let (Some(tb), Some(fx)) = (b.column("t"), b.column("paddle_fx")) {
        let plot = Plot {
            file: "paddle_force.png",
            caption: "Paddle force",
            title: "Horizontal force of the water on the paddle",
            x: "t (s)",
            y: "F_x (N/m)",
        };
        let series = [Series::new(
            "paddle",
            tb.into_iter().zip(fx).collect(),
            Style::Line,
        )];
        out.plot(ctx, plot, &series)?;
    }
    Ok(out)
}

/// The beach as its case sets it up.
struct Beach {
    /// The case, its end time set for this resolution.
    case: Case,
    /// The paddle's wave height (m), period (s) and ramp (periods).
    height: f64,
    period: f64,
    ramp_periods: f64,
    /// First-order cnoidal theory of the wave.
    cw: CnoidalWave,
    /// Still-water depth at the paddle (m), gravity (m/s²).
    depth: f64,
    g: f64,
    /// The paddle's and the toe gauge's x (m).
    xp: f64,
    toe: f64,
    /// The bed polyline.
    bed_x: Vec<f64>,
    bed_z: Vec<f64>,
}

/// The figures of the wave along the slope.
#[derive(Default)]
struct Profile {
    /// (x, height), (x, set-up), (x, mean crest), (x, mean trough) where the height is finite.
    height: Vec<(f64, f64)>,
    setup: Vec<(f64, f64)>,
    crest: Vec<(f64, f64)>,
    trough: Vec<(f64, f64)>,
}

impl Beach {
    fn new(ctx: &Ctx) -> Result<Self> {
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
        // the coarse (CI) run stops after four periods at the toe; the case file's end time
        // gives the gauges up the slope their windows too
        let toe_end = ramp_periods * period + (toe - xp) / cw.celerity + 5.0 * period + 0.05;
        let case = if ctx.full {
            case.clone()
        } else {
            let end = case.time.end.min(toe_end);
            with_sets(case, &[format!("time.end={end}")])?
        };
        let (bed_x, bed_z) = slope(&case);
        Ok(Beach {
            case,
            height,
            period,
            ramp_periods,
            cw,
            depth,
            g,
            xp,
            toe,
            bed_x,
            bed_z,
        })
    }

    /// Still-water depth at x (m).
    fn still_depth(&self, x: f64) -> f64 {
        self.depth - (interp_bed(&self.bed_x, &self.bed_z, x) - self.bed_z[0])
    }

    /// When the first wave reaches x: at the cnoidal celerity over the flat bed and at the
    /// shallow-water speed √(g(h + H/2)) of the local still-water depth h up the slope.
    fn arrival(&self, x: f64) -> f64 {
        let (xp, n) = (self.xp, 400);
        let mut t = 0.0;
        for i in 0..n {
            let xi = xp + (x - xp) * (i as f64 + 0.5) / n as f64;
            let h = self.still_depth(xi);
            let c = if h >= self.depth - 1e-9 {
                self.cw.celerity
            } else {
                (self.g * (h.max(0.0) + 0.5 * self.height)).sqrt()
            };
            t += (x - xp) / n as f64 / c;
        }
        t
    }

    /// The window of a gauge at x: from the arrival of the first ramped wave + one period, to
    /// the run's end in whole periods.
    fn window(&self, x: f64, end: f64) -> (f64, f64) {
        let period = self.period;
        let ta = self.ramp_periods * period + self.arrival(x) + period;
        let n = ((end - ta) / period).floor().max(0.0);
        (ta, ta + n * period)
    }

    /// The height at the toe over four periods, at every resolution, and its check.
    fn toe_height(&self, ctx: &Ctx, report: &RunReport, out: &mut Outcome) -> Result<()> {
        let (height, toe) = (self.height, self.toe);
        let t = column(&report.gauges, "t")?;
        let end = report.summary.simulated_time_s;
        let (ta, _) = self.window(toe, end);
        let tb = ta + 4.0 * self.period;
        let eta_toe = column(&report.gauges, "toe_eta")?;
        let st = wave_stats(&t, &eta_toe, ta, tb);
        let err = 100.0 * (st.height / height - 1.0);
        let bound = TOE_HEIGHT.at(ctx.full);
        out.metric(
            "toe_height",
            st.height,
            "m",
            3,
            &format!(
                "H = {height} m {} (CI coarse {})",
                TOE_HEIGHT.full.short(),
                TOE_HEIGHT.coarse.short()
            ),
        );
        out.metric("toe_height_error", err, "%", 0, "reported");
        out.check(
            format!("toe (x = {toe} m): H = {:.4} m, {err:+.1} % of {height} m over t ∈ [{ta:.2}, {tb:.2}] s ({} waves, {}), {}", st.height, st.waves, TOE_WAVES.limit(), bound.limit()),
            bound.check(err) && TOE_WAVES.check(st.waves as f64) && tb <= end,
        );
        Ok(())
    }

    /// The wave along the slope (slope_profile.csv), the `--full` metrics of the gauges on the
    /// slope; and the largest height past the toe with its x.
    fn profile(
        &self,
        ctx: &Ctx,
        report: &RunReport,
        out: &mut Outcome,
    ) -> Result<(Profile, (f64, f64))> {
        let t = column(&report.gauges, "t")?;
        let end = report.summary.simulated_time_s;
        let mut table = CsvTable::new(&[
            "x",
            "still_depth",
            "height",
            "setup",
            "crest",
            "trough",
            "waves",
        ]);
        let mut p = Profile::default();
        let mut best = (f64::NEG_INFINITY, f64::NAN);
        for gg in &self.case.output.gauges {
            let eta = column(&report.gauges, &format!("{}_eta", gg.name))?;
            let (a, b) = self.window(gg.x, end);
            let s = wave_stats(&t, &eta, a, b);
            let d = self.still_depth(gg.x);
            table.push(vec![
                gg.x,
                d,
                s.height,
                s.mean,
                s.crest,
                s.trough,
                s.waves as f64,
            ]);
            if s.height.is_finite() {
                p.height.push((gg.x, s.height));
                p.setup.push((gg.x, s.mean));
                p.crest.push((gg.x, s.crest));
                p.trough.push((gg.x, s.trough));
                if gg.x >= self.toe && s.waves >= 2 && s.height > best.0 {
                    best = (s.height, gg.x);
                }
            }
            if ctx.full && ["d030", "d020", "d015", "d010"].contains(&gg.name.as_str()) {
                out.metric(
                    &format!("{}_height", gg.name),
                    s.height,
                    "m",
                    3,
                    "reported (no tabulated data)",
                );
                out.metric(&format!("{}_setup", gg.name), s.mean, "m", 3, "reported");
            }
        }
        table.write(&ctx.dir.join("slope_profile.csv"))?;
        Ok((p, best))
    }

    /// The breaking point (the largest height on the slope): `--full` metrics and the note.
    fn breaking(&self, ctx: &Ctx, best: (f64, f64), out: &mut Outcome) {
        let (height, depth, cw) = (self.height, self.depth, &self.cw);
        let xb = best.1;
        let db = self.still_depth(xb);
        if ctx.full {
            out.metric(
                "breaking_x",
                xb,
                "m",
                1,
                "reported: the gauge of the largest height on the slope",
            );
            out.metric("breaking_depth", db, "m", 2, "reported");
            out.metric("breaking_height", best.0, "m", 3, "reported");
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
    }

    /// The plots of the slope profile and of the gauges.
    fn plots(&self, ctx: &Ctx, report: &RunReport, p: Profile, out: &mut Outcome) -> Result<()> {
        let plot = Plot {
            file: "slope_profile.png",
            caption: "Wave height, set-up and crest/trough envelopes along the flume and the slope",
            title: "Cnoidal waves on a 1:35 beach: height, set-up and envelopes",
            x: "x (m)",
            y: "m",
        };
        let bed = self
            .bed_x
            .iter()
            .zip(&self.bed_z)
            .map(|(&x, &z)| (x, z - self.bed_z[0] - self.depth))
            .collect();
        let series = [
            Series::new("wave height H", p.height, Style::Line),
            Series::new("mean level (set-up)", p.setup, Style::Line),
            Series::new("mean crest", p.crest, Style::Dashed),
            Series::new("mean trough", p.trough, Style::Dashed),
            Series::new("bed − still water", bed, Style::Line),
        ];
        out.plot(ctx, plot, &series)?;
        let t = column(&report.gauges, "t")?;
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
        let plot = Plot {
            file: "gauges.png",
            caption: "Free surface at the toe and at still-water depths 0.30, 0.20, 0.15, 0.10 m",
            title: "Cnoidal waves: free surface at the toe and on the slope",
            x: "t (s)",
            y: "η (m)",
        };
        out.plot(ctx, plot, &series)
    }
}

/// `cnoidal-beach-1in35`.
pub fn run_cnoidal(ctx: &Ctx) -> Result<Outcome> {
    let beach = Beach::new(ctx)?;
    let report = ctx.run_or_reuse(&beach.case)?;
    let mut out = Outcome::new(report.summary.clone());
    beach.toe_height(ctx, &report, &mut out)?;
    let (profile, best) = beach.profile(ctx, &report, &mut out)?;
    beach.breaking(ctx, best, &mut out);
    beach.plots(ctx, &report, profile, &mut out)?;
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
