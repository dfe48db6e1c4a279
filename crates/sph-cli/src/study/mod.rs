//! The boom study (`sph study`, the README's main job): the paper's oil-on-a-beach
//! cases — no boom, and a fixed boom at skirt angles 0°, −30° and +30° — run at one resolution
//! in parallel, with the share of the oil past x = 12.5 m at t = 10 s printed beside the
//! paper's. With `--shifts`, every case is run again with the oil released ±Δx/2 off in x, for
//! the sampling uncertainty of docs/validation.md. The `oil-beach` validation case runs the same
//! study at its coarse resolution and checks it.

use crate::plot::oil_plots;
use anyhow::{anyhow, bail, Context, Result};
use sph_case::{
    apply_overrides, load_case, parse_case_str, validate, Block, Case, Estimate, Limits,
};
use sph_sim::{run, GateSeries, RunOptions, RunReport};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub mod command;
mod table;

pub use command::{main, Args};
pub use table::{table, write_outputs};

/// One case of the study and the paper's answer for it.
pub struct StudyCase {
    /// Case file stem in `cases/`.
    pub name: &'static str,
    /// Row label.
    pub label: &'static str,
    /// The paper's share of the oil past x = 12.5 m at t = 10 s (%).
    pub paper_percent: f64,
    /// The same as a count of the paper's 419 oil particles.
    pub paper_count: u32,
}

/// The four cases, no boom first (model.md rows 4 and 5).
pub const CASES: [StudyCase; 4] = [
    StudyCase {
        name: "oil-beach-no-boom",
        label: "no boom",
        paper_percent: 54.89,
        paper_count: 230,
    },
    StudyCase {
        name: "oil-beach-boom-0",
        label: "boom θ = 0°",
        paper_percent: 1.19,
        paper_count: 5,
    },
    StudyCase {
        name: "oil-beach-boom-minus30",
        label: "boom θ = −30°",
        paper_percent: 2.38,
        paper_count: 10,
    },
    StudyCase {
        name: "oil-beach-boom-plus30",
        label: "boom θ = +30°",
        paper_percent: 2.62,
        paper_count: 11,
    },
];

/// The study's case files as shipped in `cases/`, built into `sph` so that the study runs
/// from any folder (`--cases DIR` reads them from a folder instead).
const BUILT_IN: [&str; 4] = [
    include_str!("../../../../cases/oil-beach-no-boom.ron"),
    include_str!("../../../../cases/oil-beach-boom-0.ron"),
    include_str!("../../../../cases/oil-beach-boom-minus30.ron"),
    include_str!("../../../../cases/oil-beach-boom-plus30.ron"),
];

/// Reads study case `k` from `dir/<name>.ron`, or from the copy built into `sph` when `dir` is
/// `None`.
fn read_study_case(dir: Option<&Path>, k: usize) -> Result<(Case, PathBuf)> {
    let file = format!("{}.ron", CASES[k].name);
    match dir {
        Some(dir) => {
            let path = dir.join(file);
            let case = load_case(&path, &[]).map_err(|e| anyhow!("{e}"))?;
            Ok((case, path))
        }
        None => {
            let path = PathBuf::from("<built-in cases>").join(file);
            let case = parse_case_str(BUILT_IN[k], &path).map_err(|e| anyhow!("{e}"))?;
            Ok((case, path))
        }
    }
}

/// The time of the paper's answer (s).
pub const T_PAPER: f64 = 10.0;

/// A time before the first waves reach the gate (s): their front, at the group velocity
/// 1.64 m/s from the paddle after a period of ramp, reaches x = 12.5 m at about 8.5 s.
pub const T_BEFORE_WAVES: f64 = 7.0;

/// How to run the study.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// Particle spacing (m).
    pub dx: f64,
    /// End time (s); `None`: the case files' (10 s).
    pub end: Option<f64>,
    /// Release offsets in x, in units of Δx (`[0.0]`: the release of the case files).
    pub shifts: Vec<f64>,
    /// Cases (indices into [`CASES`]).
    pub cases: Vec<usize>,
    /// Runs at once.
    pub jobs: usize,
    /// Threads in all.
    pub threads: usize,
    /// The folder of the study's case files; `None`: the copies built into `sph`.
    pub cases_dir: Option<PathBuf>,
    /// Output folder: one sub-folder per run.
    pub out: PathBuf,
    /// Write VTU files (and render them, when `render`).
    pub vtu: bool,
    /// Draw PNG snapshots and an animated GIF of each run.
    pub render: bool,
    /// The size limits every run's case must keep (`--allow-large` lifts them).
    pub limits: Limits,
    /// `FIELD=VALUE` overrides applied to every run's case after the study's own (`--set`).
    pub sets: Vec<String>,
}

/// What one run of the study gave.
#[derive(Clone, Debug)]
pub struct StudyRow {
    /// Index into [`CASES`].
    pub case: usize,
    /// Release offset in x, in Δx.
    pub shift: f64,
    /// Oil particles.
    pub oil_particles: usize,
    /// Share of the oil mass past the gate at [`T_PAPER`] (%), its particle count, and the
    /// under/over split (NaN without a boom).
    pub at_paper: GateSample,
    /// The same at the end time.
    pub at_end: GateSample,
    /// The same at [`T_BEFORE_WAVES`].
    pub before_waves: GateSample,
    /// The largest number of oil particles found inside the boom at any sample (0 without a
    /// boom).
    pub max_inside: f64,
    /// The passing share against time.
    pub curve: Vec<(f64, f64)>,
    /// Wall time (s), particles in all, particle-steps/s.
    pub wall_s: f64,
    /// Particles in all.
    pub particles: usize,
    /// Particle-steps per second.
    pub particle_steps_per_s: f64,
}

/// The gate's figures at one time.
#[derive(Clone, Copy, Debug, Default)]
pub struct GateSample {
    /// Time (s).
    pub t: f64,
    /// Share of the oil mass past the gate (%).
    pub percent: f64,
    /// Oil particles past the gate.
    pub count: f64,
    /// Share that went under the skirt (%; NaN without a boom).
    pub under: f64,
    /// Share that went over the freeboard (%; NaN without a boom).
    pub over: f64,
}

/// Loads a study case at spacing `dx`, its oil released `shift`·Δx off in x, ending at `end`,
/// with the overrides `extra` applied last, validated and within `limits` (as `sph run`
/// checks a case before building anything).
pub fn load_study_case(
    cases_dir: Option<&Path>,
    k: usize,
    dx: f64,
    shift: f64,
    end: Option<f64>,
    extra: &[String],
    limits: &Limits,
) -> Result<Case> {
    let (case, path) = read_study_case(cases_dir, k)?;
    let (oil, cx) = case
        .fluid
        .blocks
        .iter()
        .enumerate()
        .find_map(|(k, b)| match b {
            Block::Circle { cx, .. } => Some((k, *cx)),
            _ => None,
        })
        .ok_or_else(|| anyhow!("{}: no oil disc (a Circle block)", path.display()))?;
    let mut sets = vec![format!("fluid.dx={dx}")];
    if shift != 0.0 {
        sets.push(format!("fluid.blocks.{oil}.cx={}", cx + shift * dx));
    }
    if let Some(e) = end {
        sets.push(format!("time.end={e}"));
    }
    sets.extend_from_slice(extra);
    let case = apply_overrides(&case, &sets).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut errors = validate(&case);
    if errors.is_empty() {
        errors = Estimate::of(&case).refusals(&case, limits);
    }
    if !errors.is_empty() {
        let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
        bail!(
            "{} with {}: refused before anything is built:\n{}",
            path.display(),
            sets.join(" "),
            lines.join("\n")
        );
    }
    Ok(case)
}

fn run_label(k: usize, shift: f64) -> String {
    if shift == 0.0 {
        CASES[k].name.to_string()
    } else {
        format!("{}-shift{:+}", CASES[k].name, shift)
    }
}

/// Runs the study; rows in the order of `opts.cases` × `opts.shifts`. A failed run stops
/// nothing else and is returned as an error in its slot.
pub fn run_study(opts: &StudyOptions) -> Vec<(String, Result<StudyRow>)> {
    let jobs: Vec<(usize, f64)> = opts
        .cases
        .iter()
        .flat_map(|&k| opts.shifts.iter().map(move |&s| (k, s)))
        .collect();
    let per = (opts.threads / opts.jobs.clamp(1, jobs.len().max(1))).max(1);
    let results = crate::jobs::run_queue(jobs.len(), opts.jobs, &|j| {
        let (k, shift) = jobs[j];
        let label = run_label(k, shift);
        eprintln!("  start {label} (dx = {} m, {per} thread(s))", opts.dx);
        let r = run_one(opts, k, shift, per);
        match &r {
            Ok(row) => eprintln!(
                "  done  {label}: {:.1} % past the gate at t = {} s ({:.0} s)",
                row.at_paper.percent, T_PAPER, row.wall_s
            ),
            Err(e) => eprintln!("  FAILED {label}: {e:#}"),
        }
        r
    });
    jobs.iter()
        .zip(results)
        .map(|(&(k, s), r)| (run_label(k, s), r.unwrap_or_else(|e| Err(anyhow!(e)))))
        .collect()
}

fn run_one(opts: &StudyOptions, k: usize, shift: f64, threads: usize) -> Result<StudyRow> {
    let case = load_study_case(
        opts.cases_dir.as_deref(),
        k,
        opts.dx,
        shift,
        opts.end,
        &opts.sets,
        &opts.limits,
    )?;
    let dir = opts.out.join(run_label(k, shift));
    let mut ro = RunOptions::new(&dir);
    ro.threads = Some(threads);
    ro.write_vtu = opts.vtu;
    let t0 = Instant::now();
    let report = run(&case, &ro, &mut |_| {})?;
    let wall = t0.elapsed().as_secs_f64();
    oil_plots(&report)?;
    if opts.render && opts.vtu {
        crate::render::render(&dir, &Default::default())
            .with_context(|| format!("rendering {}", dir.display()))?;
    }
    row_of(k, shift, &report, wall)
}

/// Reads the gate's figures of a finished run (the first gate of `oil.csv`).
pub fn row_of(k: usize, shift: f64, report: &RunReport, wall: f64) -> Result<StudyRow> {
    let g = GateSeries::first(&report.oil)
        .ok_or_else(|| anyhow!("{}: the case has no oil gate", CASES[k].name))?;
    let (t, pct, cnt) = (&g.t, &g.passed_percent, &g.passed_count);
    let sample = |i: usize| GateSample {
        t: t[i],
        percent: pct[i],
        count: cnt[i],
        under: g.under_percent.as_ref().map_or(f64::NAN, |v| v[i]),
        over: g.over_percent.as_ref().map_or(f64::NAN, |v| v[i]),
    };
    if t.is_empty() {
        bail!("{}: oil.csv has no rows", CASES[k].name);
    }
    // the last sample at or before a time (samples fall on it within a step)
    let at = |tt: f64| t.iter().rposition(|&v| v <= tt + 1e-3).unwrap_or(0);
    let ip = at(T_PAPER);
    let max_inside = g
        .inside_count
        .as_ref()
        .map_or(0.0, |v| v.iter().copied().fold(0.0, f64::max));
    let oil_particles = report
        .phases
        .iter()
        .find(|(n, _)| n == "oil")
        .and_then(|(_, tab)| tab.column("particles"))
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN) as usize;
    Ok(StudyRow {
        case: k,
        shift,
        oil_particles,
        at_paper: sample(ip),
        at_end: sample(t.len() - 1),
        before_waves: sample(at(T_BEFORE_WAVES)),
        max_inside,
        curve: t.iter().copied().zip(pct.iter().copied()).collect(),
        wall_s: wall,
        particles: report.summary.particles,
        particle_steps_per_s: report.summary.particle_steps_per_s,
    })
}
