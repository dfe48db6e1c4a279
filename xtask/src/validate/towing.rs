//! `boom-towing`: a boom towed through still water against an oil slick (cases/boom-towing.ron).
//! The escaped share is the oil beyond the gate that follows the boom one draught behind its
//! downstream face (`escaped_passed_percent` of oil.csv). Coarse (CI): one speed, the case
//! file's 0.5 m/s, for the first 4 s. `--full`: the sweep U = 0.1 … 0.6 m/s for 10 s, with the
//! speed at which oil first escapes and the loss rate above it, beside the literature's
//! 0.35–0.5 m/s. Reported, not tuned; the bounds are that no oil is ever inside the boom and
//! the boom moves at its speed.

use super::{Check, Ctx, Metric, Outcome};
use anyhow::{anyhow, Result};
use sph_case::{apply_overrides, BoomMotion};
use sph_cli::plot::{line_plot, Series, Style};
use sph_sim::{run, RunOptions};

/// The speeds of the `--full` sweep (m/s).
const SPEEDS: [f64; 6] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];

/// The coarse run's end time (s): the CI budget.
const COARSE_END: f64 = 4.0;

/// Escaped share at or above which oil counts as escaping (%): about one particle in 200.
const ESCAPE_THRESHOLD: f64 = 0.5;

struct Tow {
    speed: f64,
    t: Vec<f64>,
    escaped: Vec<f64>,
    max_inside: f64,
    boom_ok: bool,
}

impl Tow {
    /// First time the escaped share reaches the threshold.
    fn first_escape(&self) -> Option<f64> {
        self.t
            .iter()
            .zip(&self.escaped)
            .find(|(_, &e)| e >= ESCAPE_THRESHOLD)
            .map(|(&t, _)| t)
    }
    /// Escaped share at the end (%).
    fn end_share(&self) -> f64 {
        self.escaped.last().copied().unwrap_or(f64::NAN)
    }
    /// Mean loss rate from the first escape to the end (% of the slick per s).
    fn loss_rate(&self) -> f64 {
        match self.first_escape() {
            Some(t0) => {
                let t1 = *self.t.last().unwrap_or(&t0);
                if t1 > t0 {
                    self.end_share() / (t1 - t0)
                } else {
                    f64::NAN
                }
            }
            None => 0.0,
        }
    }
}

fn tow(ctx: &Ctx, speed: f64, end: f64, threads: usize) -> Result<Tow> {
    let case = apply_overrides(
        &ctx.case,
        &[
            format!("geometry.booms.0.motion=Towed(speed: {})", -speed),
            format!("time.end={end}"),
        ],
    )
    .map_err(|e| anyhow!("{e}"))?;
    let dir = ctx.dir.join(format!("U{speed}"));
    let mut opts = RunOptions::new(&dir);
    opts.threads = Some(threads);
    let r = run(&case, &opts, &mut |_| {})?;
    let col = |t: &sph_sim::output::csv::CsvTable, c: &str| {
        t.column(c)
            .ok_or_else(|| anyhow!("{}: no column {c}", dir.display()))
    };
    let t = col(&r.oil, "t")?;
    let escaped = col(&r.oil, "escaped_passed_percent")?;
    let inside = col(&r.oil, "boom_inside_count")?;
    let bt = col(&r.bodies, "t")?;
    let bx = col(&r.bodies, "boom_x")?;
    let boom_ok = bt
        .iter()
        .zip(&bx)
        .all(|(&t, &x)| (x + speed * t).abs() < 1e-9);
    Ok(Tow {
        speed,
        t,
        escaped,
        max_inside: inside.iter().copied().fold(0.0, f64::max),
        boom_ok,
    })
}

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = ctx.threads.unwrap_or(cores).max(1);
    let case_speed = match ctx.case.geometry.booms.first().map(|b| b.motion) {
        Some(BoomMotion::Towed { speed }) => -speed,
        _ => return Err(anyhow!("boom-towing: the case's first boom is not towed")),
    };
    let (speeds, end): (Vec<f64>, f64) = if ctx.full {
        (SPEEDS.to_vec(), ctx.case.time.end)
    } else {
        (vec![case_speed], COARSE_END.min(ctx.case.time.end))
    };
    let jobs = threads.min(speeds.len());
    let per = (threads / jobs).max(1);
    let tows: Vec<Tow> =
        sph_cli::jobs::run_queue(speeds.len(), jobs, &|k| tow(ctx, speeds[k], end, per))
            .into_iter()
            .map(|r| r.map_err(|e| anyhow!(e)).and_then(|r| r))
            .collect::<Result<_>>()?;
    let mut out = Outcome::default();
    for tw in &tows {
        let u = tw.speed;
        out.metrics.push(Metric::new(
            &format!("escaped_percent_U{u}"),
            tw.end_share(),
            "%",
            0,
            &format!("share of the slick one draught behind the boom at t = {end} s"),
        ));
        out.metrics.push(Metric::new(
            &format!("first_escape_t_U{u}"),
            tw.first_escape().unwrap_or(f64::NAN),
            "s",
            1,
            &format!("first time ≥ {ESCAPE_THRESHOLD} % has escaped (NaN: never)"),
        ));
        out.metrics.push(Metric::new(
            &format!("loss_rate_U{u}"),
            tw.loss_rate(),
            "%/s",
            1,
            "escaped share at the end over the time since the first escape",
        ));
        out.checks.push(Check::new(
            format!(
                "U = {u} m/s: no oil inside the boom (max {}); the boom moves at −{u} m/s",
                tw.max_inside
            ),
            tw.max_inside == 0.0 && tw.boom_ok,
        ));
    }
    if ctx.full {
        let onset = tows
            .iter()
            .find(|t| t.first_escape().is_some())
            .map_or(f64::NAN, |t| t.speed);
        out.metrics.push(Metric::new(
            "first_escaping_speed",
            onset,
            "m/s",
            1,
            "the literature: about 0.35–0.5 m/s (Violeau et al. 2007: about 0.5 m/s with SPH)",
        ));
        line_plot(
            &ctx.dir.join("escape_vs_speed.png"),
            &format!("Oil escaped at t = {end} s against towing speed"),
            "U (m/s)",
            "escaped (% of the slick)",
            &[Series::new(
                "SPH",
                tows.iter().map(|t| (t.speed, t.end_share())).collect(),
                Style::Line,
            )],
        )?;
        out.plots.push((
            "Escaped share at the end against the towing speed".into(),
            "escape_vs_speed.png".into(),
        ));
    }
    line_plot(
        &ctx.dir.join("escaped.png"),
        "Oil escaped behind a towed boom",
        "t (s)",
        "escaped (% of the slick)",
        &tows
            .iter()
            .map(|t| {
                Series::new(
                    format!("U = {} m/s", t.speed),
                    t.t.iter().copied().zip(t.escaped.iter().copied()).collect(),
                    Style::Line,
                )
            })
            .collect::<Vec<_>>(),
    )?;
    out.plots
        .push(("Escaped share against time".into(), "escaped.png".into()));
    Ok(out)
}
