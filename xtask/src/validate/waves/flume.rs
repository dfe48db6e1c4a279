//! `regular-waves-flume`: regular waves in a flume with a damping zone, their heights at
//! three gauges against the paddle's target, and the reflection left by the damping zone.

use super::*;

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
    /// The paddle's rest position and ramp (s).
    xp: f64,
    ramp: f64,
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
        let (
            paddle,
            RegularWave {
                height,
                period,
                ramp_periods,
            },
        ) = regular_paddle(&case, "flume")?;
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
            xp,
            ramp: ramp_periods * period,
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
            )
            .against(h_target);
            out.metric(&format!("{n}_height_error"), err, "%", 1, "reported")
                .against(0.0);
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
    /// The loss of height along the flume in the steady wave train: the first-harmonic
    /// height at every gauge from half a wavelength past the paddle (its evanescent modes
    /// gone) to the damping zone, over the same whole number of periods at all of them (the
    /// last ones of the run, after the first fully ramped wave has passed the farthest gauge
    /// at the group velocity and one period more), and the least-squares slope of ln H
    /// against x. Unlike the heights of the three windows, each of which opens one period
    /// behind the front of the train, this compares the gauges at the same times, clear of
    /// the front's transient. Waves the damping zone reflects reach the farthest gauges
    /// inside this window, but it reflects too little to matter (K_r = 0.003 at `--full`).
    /// A note in the report (not snapshotted): the case file's gauges give it; others added
    /// with `--set` are used as well.
    fn steady_loss(&self, report: &RunReport) -> Result<String> {
        let (w, period) = (&self.w, self.period);
        let mut gauges: Vec<(&str, f64)> = self
            .case
            .output
            .gauges
            .iter()
            .filter(|g| g.x - self.xp >= 0.5 * w.length - 1e-3 && g.x <= self.xs)
            .map(|g| (g.name.as_str(), g.x))
            .collect();
        gauges.sort_by(|a, b| a.1.total_cmp(&b.1));
        let t = column(&report.gauges, "t")?;
        let x_last = gauges.last().map_or(self.xp, |g| g.1);
        let t_steady = self.ramp + (x_last - self.xp) / w.group_velocity + period;
        let t_end = report.summary.simulated_time_s;
        let periods = ((t_end - t_steady) / period).floor();
        let t0 = t_end - periods * period;
        let mut points = Vec::new();
        if periods >= 1.0 {
            for &(name, x) in &gauges {
                let eta = column(&report.gauges, &format!("{name}_eta"))?;
                let h = 2.0 * amplitude(&t, &eta, 2.0 * PI / period, t0, t_end);
                if h.is_finite() && h > 0.0 {
                    points.push((x, h));
                }
            }
        }
        let span = points.last().map_or(0.0, |p| p.0) - points.first().map_or(0.0, |p| p.0);
        if points.len() < 4 || span < w.length {
            return Ok(format!(
                "Steady loss along the flume: not measured ({} gauges between half a wavelength from the paddle and the damping zone with a whole period of the steady train, t ∈ [{t_steady:.2}, {t_end:.2}] s; it needs four, spanning a wavelength at least).",
                points.len()
            ));
        }
        let xy: Vec<(f64, f64)> = points.iter().map(|&(x, h)| (x, h.ln())).collect();
        let slope = crate::fit::slope(&xy).unwrap_or(f64::NAN);
        let heights: Vec<String> = points
            .iter()
            .map(|(x, h)| format!("{:.1} mm at {x:.2} m", 1000.0 * h))
            .collect();
        Ok(format!(
            "Steady loss along the flume: over the {periods} periods t ∈ [{t0:.2}, {t_end:.2}] s the first-harmonic height falls by {:.2} % per metre ({:.2} % per wavelength; the least-squares slope of ln H against x) from x = {:.2} to {:.2} m: {}.",
            -100.0 * slope,
            -100.0 * slope * w.length,
            points[0].0,
            points[points.len() - 1].0,
            heights.join(", ")
        ))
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
    out.notes.push(flume.steady_loss(&report)?);
    out.notes.extend(crate::validate::noise::note(&report));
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
