//! `oil-beach` (the paper's problems 4 and 5): the boom study of `sph study` (`sph_cli::study`) — oil
//! released under water and carried by waves to a 1:2 beach, with no boom and with a fixed
//! boom at skirt angles 0°, −30° and +30° — run at the validation resolution (the coarse CI
//! run: no boom and 0° only). Metrics: the
//! share of the oil past x = 12.5 m at t = 10 s (percent of the oil mass and particle count),
//! its split into under the skirt and over the freeboard, beside the paper's 54.89 / 1.19 /
//! 2.38 / 2.62 %. Bounds, at every resolution: every run finishes, no oil particle is ever
//! inside a boom (tunnelling), and each boom passes less oil than no boom.

use super::{Bound, Ctx, Outcome};
use anyhow::Result;
use sph_cli::study::{
    run_study, write_outputs, StudyOptions, StudyRow, CASES, T_BEFORE_WAVES, T_PAPER,
};

/// Short metric prefixes of the four cases.
const SHORT: [&str; 4] = ["no_boom", "boom_0", "boom_minus30", "boom_plus30"];

/// The most oil particles inside a boom at any sample (tunnelling).
const INSIDE: Bound = Bound::equal("oil particles inside the boom", 0.0);

/// One run of the study: its label and its figures, or why it failed.
type Row = (String, Result<StudyRow>);

/// The cases run at the coarse (CI) resolution: no boom and the 0° boom, side by side on
/// the two cores (the ±30° booms are `--full` and `sph study` runs, to keep CI short).
const COARSE_CASES: [usize; 2] = [0, 1];

/// Runs the cases of the study into the case's folder: all four with `--full`, else
/// [`COARSE_CASES`].
fn study(ctx: &Ctx) -> Result<Vec<Row>> {
    let dx = ctx.case.fluid.dx;
    let threads = ctx.threads_or_cores();
    let opts = StudyOptions {
        dx,
        end: None,
        shifts: vec![0.0],
        cases: if ctx.full {
            (0..CASES.len()).collect()
        } else {
            COARSE_CASES.to_vec()
        },
        jobs: threads.min(if ctx.full {
            CASES.len()
        } else {
            COARSE_CASES.len()
        }),
        threads,
        cases_dir: Some(ctx.root.join("cases")),
        out: ctx.dir.clone(),
        vtu: true,
        render: false,
        limits: sph_case::Limits::for_this_machine(),
        // the request's `--set`s and `--scheme` reach the study's cases
        sets: ctx
            .sets
            .iter()
            .cloned()
            .chain([format!("scheme={:?}", ctx.case.scheme)])
            .collect(),
    };
    let rows = run_study(&opts);
    write_outputs(&ctx.dir, &rows, dx)?;
    Ok(rows)
}

/// The metrics of one run, and for a boom its tunnelling check.
fn case_figures(r: &StudyRow, out: &mut Outcome) {
    let c = &CASES[r.case];
    let short = SHORT[r.case];
    let a = &r.at_paper;
    out.metric(
        &format!("{short}_passed_percent"),
        a.percent,
        "%",
        0,
        &format!(
            "the paper: {} % at t = {T_PAPER} s ({} of its 419 oil particles)",
            c.paper_percent, c.paper_count
        ),
    )
    .against(c.paper_percent);
    out.metric(
        &format!("{short}_passed_count"),
        a.count,
        "",
        0,
        &format!("of {} oil particles", r.oil_particles),
    );
    out.metric(
        &format!("{short}_before_waves_percent"),
        r.before_waves.percent,
        "%",
        0,
        &format!("past at t = {T_BEFORE_WAVES} s, before the first waves reach the gate"),
    );
    if r.case == 0 {
        return;
    }
    out.metric(
        &format!("{short}_under_percent"),
        a.under,
        "%",
        0,
        "went under the skirt",
    );
    out.metric(
        &format!("{short}_over_percent"),
        a.over,
        "%",
        0,
        "went over the freeboard",
    );
    out.check(
        format!(
            "{}: no oil inside the boom at any sample (tunnelling): max {}",
            c.label, r.max_inside
        ),
        INSIDE.check(r.max_inside),
    );
}

/// Each boom passes less oil than no boom.
fn booms_against_no_boom(rows: &[Row], out: &mut Outcome) {
    let no_boom = rows
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .find(|r| r.case == 0)
        .map(|r| r.at_paper.percent);
    let Some(nb) = no_boom else {
        out.check("the no-boom run gives a passing share", false);
        return;
    };
    for r in rows.iter().filter_map(|(_, r)| r.as_ref().ok()) {
        if r.case > 0 {
            out.check(
                format!(
                    "{} passes less oil than no boom: {:.1} % < {nb:.1} %",
                    CASES[r.case].label, r.at_paper.percent
                ),
                r.at_paper.percent < nb,
            );
        }
    }
}

/// Runs `oil-beach` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let rows = study(ctx)?;
    let mut out = Outcome::default();
    for (label, r) in &rows {
        match r {
            Ok(r) => case_figures(r, &mut out),
            Err(e) => out.check(format!("{label} runs to the end: {e:#}"), false),
        }
    }
    booms_against_no_boom(&rows, &mut out);
    out.plots.push((
        "Oil past x = 12.5 m against time, the paper's values at t = 10 s".into(),
        "passing.png".into(),
    ));
    out.notes.push(format!(
        "Runs in {}: per case oil.csv, oil.png, oil_profile.csv/png, particles.pvd. The table of all figures: study.md.",
        ctx.dir.display()
    ));
    if let Some(Ok(r)) = rows.first().map(|(_, r)| r) {
        out.notes.push(format!(
            "{} particles in the no-boom run, {:.3e} particle-steps/s.",
            r.particles, r.particle_steps_per_s
        ));
    }
    Ok(out)
}
