//! `cnoidal-beach-1in35`: cnoidal waves shoaling and breaking on a 1:35 slope: the toe's wave
//! height, the slope profile and the breaking point.

use super::*;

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
        )
        .against(height);
        out.metric("toe_height_error", err, "%", 0, "reported")
            .against(0.0);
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
    crate::validate::phases::interp(x, z, at).unwrap_or(if at < x[0] {
        z[0]
    } else {
        z[z.len() - 1]
    })
}
