//! `oil-beach` (the paper's problems 4 and 5): the boom study of `sph study` (`sph_cli::study`) — oil
//! released under water and carried by waves to a 1:2 beach, with no boom and with a fixed
//! boom at skirt angles 0°, −30° and +30° — run at the validation resolution. Metrics: the
//! share of the oil past x = 12.5 m at t = 10 s (percent of the oil mass and particle count),
//! its split into under the skirt and over the freeboard, beside the paper's 54.89 / 1.19 /
//! 2.38 / 2.62 %. Bounds, at every resolution: every run finishes, no oil particle is ever
//! inside a boom (tunnelling), and each boom passes less oil than no boom.

use super::{Check, Ctx, Metric, Outcome};
use anyhow::Result;
use sph_cli::study::{run_study, write_outputs, StudyOptions, CASES, T_BEFORE_WAVES, T_PAPER};

/// Short metric prefixes of the four cases.
const SHORT: [&str; 4] = ["no_boom", "boom_0", "boom_minus30", "boom_plus30"];

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let dx = ctx.case.fluid.dx;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = ctx.threads.unwrap_or(cores).max(1);
    let runs = ctx.dir.clone();
    let opts = StudyOptions {
        dx,
        end: None,
        shifts: vec![0.0],
        cases: (0..CASES.len()).collect(),
        jobs: threads.min(CASES.len()),
        threads,
        cases_dir: Some(ctx.root.join("cases")),
        out: runs.clone(),
        vtu: true,
        render: false,
    };
    let rows = run_study(&opts);
    write_outputs(&ctx.dir, &rows, dx)?;
    let mut out = Outcome::default();
    let mut no_boom = None;
    for (label, r) in &rows {
        let r = match r {
            Ok(r) => r,
            Err(e) => {
                out.checks
                    .push(Check::new(format!("{label} runs to the end: {e:#}"), false));
                continue;
            }
        };
        let c = &CASES[r.case];
        let short = SHORT[r.case];
        let a = &r.at_paper;
        out.metrics.push(Metric::new(
            &format!("{short}_passed_percent"),
            a.percent,
            "%",
            0,
            &format!(
                "the paper: {} % at t = {T_PAPER} s ({} of its 419 oil particles)",
                c.paper_percent, c.paper_count
            ),
        ));
        out.metrics.push(Metric::new(
            &format!("{short}_passed_count"),
            a.count,
            "",
            0,
            &format!("of {} oil particles", r.oil_particles),
        ));
        out.metrics.push(Metric::new(
            &format!("{short}_before_waves_percent"),
            r.before_waves.percent,
            "%",
            0,
            &format!("past at t = {T_BEFORE_WAVES} s, before the first waves reach the gate"),
        ));
        if r.case == 0 {
            no_boom = Some(a.percent);
        } else {
            out.metrics.push(Metric::new(
                &format!("{short}_under_percent"),
                a.under,
                "%",
                0,
                "went under the skirt",
            ));
            out.metrics.push(Metric::new(
                &format!("{short}_over_percent"),
                a.over,
                "%",
                0,
                "went over the freeboard",
            ));
            out.checks.push(Check::new(
                format!(
                    "{}: no oil inside the boom at any sample (tunnelling): max {}",
                    c.label, r.max_inside
                ),
                r.max_inside == 0.0,
            ));
        }
    }
    if let Some(nb) = no_boom {
        for (_, r) in rows.iter().filter_map(|(l, r)| Some((l, r.as_ref().ok()?))) {
            if r.case > 0 {
                out.checks.push(Check::new(
                    format!(
                        "{} passes less oil than no boom: {:.1} % < {nb:.1} %",
                        CASES[r.case].label, r.at_paper.percent
                    ),
                    r.at_paper.percent < nb,
                ));
            }
        }
    } else {
        out.checks
            .push(Check::new("the no-boom run gives a passing share", false));
    }
    out.plots.push((
        "Oil past x = 12.5 m against time, the paper's values at t = 10 s".into(),
        "passing.png".into(),
    ));
    out.notes.push(format!(
        "Runs in {}: per case oil.csv, oil.png, oil_profile.csv/png, particles.pvd. The table of all figures: study.md.",
        runs.display()
    ));
    if let Some(Ok(r)) = rows.first().map(|(_, r)| r) {
        out.notes.push(format!(
            "{} particles in the no-boom run, {:.3e} particle-steps/s.",
            r.particles, r.particle_steps_per_s
        ));
    }
    Ok(out)
}
