//! `sph sweep`: one case run over a list or a range of values of any case field, several runs
//! at once within a thread budget, each into its own folder, then a summary table
//! (`sweep.csv`, `sweep.md`) and a comparison plot of the oil passing the first gate
//! (`passing.png`).
//!
//! A `--set FIELD=VALUE` item of a sweep is either fixed (one value, applied to every run) or
//! a *dimension*: `FIELD=V1,V2,...` (split at top-level commas only, so RON values such as
//! `Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1)` or `[1, 2]` stay whole) or
//! `FIELD=A:B:STEP` (an inclusive numeric range; list items and ranges mix:
//! `FIELD=0:1:0.5,2`). Several dimensions give the Cartesian product, the first dimension
//! varying slowest. [`SweepSpec`] parses the items and lists the runs ([`SweepPoint`]);
//! [`sweep`] loads every run's case, runs them and writes the outputs.

use std::fmt::{self, Write as _};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::jobs::cores;
use crate::plot::oil_plots;
use sph_case::{load_case_within, Case, Limits};
use sph_sim::output::csv::CsvTable;
use sph_sim::{run, GateSeries, RunOptions};

mod spec;
mod table;

pub use table::markdown_table;
use table::write_outputs;

pub use spec::{
    expand_range, expand_values, file_safe, format_number, split_top_level, Dimension, SweepPoint,
    SweepSpec, MAX_RANGE_VALUES, MAX_RUNS,
};

/// How to sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The case file (RON).
    pub case: PathBuf,
    /// The `--set` items: fixed ones and dimensions (see the module docs).
    pub sets: Vec<String>,
    /// Output folder (default `out/<case name>-sweep`); run `L` goes to `<out>/L/`.
    pub out: Option<PathBuf>,
    /// Runs at once (default: the number of runs or the cores, whichever is fewer).
    pub jobs: Option<usize>,
    /// Total thread budget (default: all cores); each run gets `max(1, threads / jobs)`.
    pub threads: Option<usize>,
    /// Write VTU snapshots in every run.
    pub write_vtu: bool,
    /// The size limits each run's case must keep (a point beyond them is an invalid run;
    /// `--allow-large` lifts them).
    pub limits: Limits,
}

impl SweepOptions {
    /// A sweep of `case` over `sets` with the defaults: output in `out/<case name>-sweep`,
    /// as many jobs as runs or cores, all cores, VTU written, this machine's size limits.
    pub fn new(case: impl Into<PathBuf>, sets: &[String]) -> Self {
        SweepOptions {
            case: case.into(),
            sets: sets.to_vec(),
            out: None,
            jobs: None,
            threads: None,
            write_vtu: true,
            limits: Limits::for_this_machine(),
        }
    }
}

/// The oil past the first gate of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Passing {
    /// The gate's name (the first `oil.csv` column ending in `_passed_percent`, less that).
    pub gate: String,
    /// Share of the oil mass past the gate at the end time (%).
    pub percent: f64,
    /// Oil particles past the gate at the end time (where `oil.csv` has a
    /// `<gate>_passed_count` column).
    pub count: Option<f64>,
    /// `(t, percent)` at every sample.
    pub curve: Vec<(f64, f64)>,
}

impl Passing {
    /// The first gate's passing share and count in an `oil` table; `None` without a gate or
    /// a row.
    pub fn from_oil(oil: &CsvTable) -> Option<Passing> {
        let g = GateSeries::first(oil)?;
        let percent = *g.passed_percent.last()?;
        Some(Passing {
            percent,
            count: g.passed_count.last().copied(),
            curve: g.t.iter().copied().zip(g.passed_percent).collect(),
            gate: g.name,
        })
    }
}

/// What a successful run gave.
#[derive(Clone, Debug, PartialEq)]
pub struct RunStats {
    /// Simulated end time (s).
    pub simulated_time_s: f64,
    /// Particles (fluid and boundary).
    pub particles: usize,
    /// Time-loop throughput (particle-steps per second).
    pub particle_steps_per_s: f64,
    /// The oil past the first gate; `None` when the case has no oil gate.
    pub passing: Option<Passing>,
}

/// One run of a sweep and how it went.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    /// The run's label (its folder name).
    pub label: String,
    /// The value of each dimension.
    pub values: Vec<String>,
    /// Its output folder.
    pub out_dir: PathBuf,
    /// The results, or the error (from loading the case, from the run, or a panic) on one
    /// line.
    pub outcome: Result<RunStats, String>,
    /// Wall time of the run, set-up included (s); 0 for a case that did not load.
    pub wall_time_s: f64,
}

/// What a sweep did.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// The case's name.
    pub case_name: String,
    /// The output folder.
    pub out_dir: PathBuf,
    /// The swept fields.
    pub dimensions: Vec<Dimension>,
    /// Every run, in sweep order.
    pub runs: Vec<SweepRun>,
    /// Runs at once.
    pub jobs: usize,
    /// Threads per run.
    pub threads_per_run: usize,
    /// The Markdown table (also in `sweep.md`).
    pub table: String,
    /// Whether `passing.png` was written.
    pub plotted: bool,
}

impl SweepReport {
    /// Whether every run succeeded.
    pub fn all_ok(&self) -> bool {
        self.runs.iter().all(|r| r.outcome.is_ok())
    }

    /// The number of failed runs.
    pub fn failed(&self) -> usize {
        self.runs.iter().filter(|r| r.outcome.is_err()).count()
    }
}

/// Why a sweep could not be done.
#[derive(Debug)]
pub enum SweepError {
    /// Bad arguments: a malformed `--set`, `--jobs 0`, or no run's case loads (`sph sweep`
    /// exits with status 2).
    Arguments(String),
    /// The summary outputs could not be written.
    Output(String),
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Arguments(m) | SweepError::Output(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for SweepError {}

/// A multi-line message on one line (lines trimmed, joined by `; `).
fn one_line(msg: &str) -> String {
    msg.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Runs a sweep: parses the `--set` items, loads every run's case (a case that does not load
/// is reported at once through `progress` and its run marked failed), runs the valid ones
/// `jobs` at a time (quiet, each into `<out>/<label>/`; a failing or panicking run does not
/// stop the others), then writes `sweep.csv`, `sweep.md` and `passing.png` into the output
/// folder. `progress` receives one line when the sweep starts and when each run starts and
/// ends; it is called from the worker threads.
///
/// # Errors
///
/// [`SweepError::Arguments`] for malformed `--set` items, `--jobs 0` or `--threads 0`, or when
/// no run's case loads (then nothing is run or written); [`SweepError::Output`] when the
/// summary files cannot be written.
pub fn sweep(
    opts: &SweepOptions,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<SweepReport, SweepError> {
    let spec = SweepSpec::parse(&opts.sets).map_err(SweepError::Arguments)?;
    if opts.jobs == Some(0) {
        return Err(SweepError::Arguments("--jobs must be at least 1".into()));
    }
    if opts.threads == Some(0) {
        return Err(SweepError::Arguments("--threads must be at least 1".into()));
    }
    let points = spec.points();
    let cases = load_points(&opts.case, &points, &opts.limits)?;
    let n_ok = cases.iter().filter(|c| c.is_ok()).count();
    let case_name = cases
        .iter()
        .find_map(|c| c.as_ref().ok())
        .map(|c| c.name.clone())
        .unwrap_or_default();
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{case_name}-sweep")));
    let jobs = opts.jobs.unwrap_or_else(cores).min(n_ok).max(1);
    let budget = opts.threads.unwrap_or_else(cores);
    let threads_per_run = (budget / jobs).max(1);
    let n = points.len();
    progress(&format!(
        "sweep of {case_name}: {n} run{} ({} with an invalid case), {jobs} at a time with {threads_per_run} thread{} each, into {}",
        if n == 1 { "" } else { "s" },
        n - n_ok,
        if threads_per_run == 1 { "" } else { "s" },
        out.display()
    ));
    for (p, c) in points.iter().zip(&cases) {
        if let Err(e) = c {
            progress(&format!("{}: invalid case, not run:\n{e}", p.label));
        }
    }

    let runs = run_points(&points, &cases, &out, jobs, threads_per_run, opts, progress);
    let mut report = SweepReport {
        case_name,
        out_dir: out,
        dimensions: spec.dimensions.clone(),
        runs,
        jobs,
        threads_per_run,
        table: String::new(),
        plotted: false,
    };
    report.table = markdown_table(&report);
    write_outputs(&mut report, &spec, &opts.case)?;
    Ok(report)
}

/// The case of every point of the sweep (an invalid one as its error message); an error
/// when no point's case is valid.
fn load_points(
    case: &Path,
    points: &[SweepPoint],
    limits: &Limits,
) -> Result<Vec<Result<Case, String>>, SweepError> {
    let cases: Vec<Result<Case, String>> = points
        .iter()
        .map(|p| load_case_within(case, &p.sets, limits).map_err(|e| e.to_string()))
        .collect();
    if cases.iter().any(|c| c.is_ok()) {
        return Ok(cases);
    }
    let mut errors: Vec<String> = Vec::new();
    for (p, c) in points.iter().zip(&cases) {
        if let Err(e) = c {
            if points.len() == 1 {
                errors.push(e.clone());
            } else if !errors.iter().any(|x| x.ends_with(e.as_str())) {
                errors.push(format!("run {}: {e}", p.label));
            }
        }
    }
    Err(SweepError::Arguments(format!(
        "no run of the sweep has a valid case:\n{}",
        errors.join("\n")
    )))
}

/// Runs the valid points `jobs` at a time; the runs in the order of `points`, an invalid case
/// as a failed run.
fn run_points(
    points: &[SweepPoint],
    cases: &[Result<Case, String>],
    out: &Path,
    jobs: usize,
    threads_per_run: usize,
    opts: &SweepOptions,
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<SweepRun> {
    let n = points.len();
    let results: Mutex<Vec<Option<SweepRun>>> = Mutex::new(vec![None; n]);
    for (k, (p, c)) in points.iter().zip(cases).enumerate() {
        if let Err(e) = c {
            results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(SweepRun {
                label: p.label.clone(),
                values: p.values.clone(),
                out_dir: out.join(&p.label),
                outcome: Err(one_line(e)),
                wall_time_s: 0.0,
            });
        }
    }
    let queue: Vec<usize> = (0..n).filter(|&k| cases[k].is_ok()).collect();
    let started = AtomicUsize::new(0);
    crate::jobs::run_queue(queue.len(), jobs, &|q| {
        let k = queue[q];
        let Ok(case) = &cases[k] else { return };
        let p = &points[k];
        let tag = format!(
            "[{}/{}] {}",
            started.fetch_add(1, Ordering::Relaxed) + 1,
            queue.len(),
            p.label
        );
        progress(&format!("{tag}: started"));
        let r = run_one(case, p, out, threads_per_run, opts.write_vtu);
        progress(&format!("{tag}: {}", describe_end(&r)));
        results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .zip(points)
        .map(|(r, p)| {
            r.unwrap_or_else(|| SweepRun {
                label: p.label.clone(),
                values: p.values.clone(),
                out_dir: out.join(&p.label),
                outcome: Err("the run did not report back".into()),
                wall_time_s: 0.0,
            })
        })
        .collect()
}

/// Runs one valid case into `<out>/<label>/`, catching errors and panics.
fn run_one(case: &Case, p: &SweepPoint, out: &Path, threads: usize, write_vtu: bool) -> SweepRun {
    let dir = out.join(&p.label);
    let mut ro = RunOptions::new(&dir);
    ro.threads = Some(threads);
    ro.write_vtu = write_vtu;
    let t0 = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| {
        let r = run(case, &ro, &mut |_| {})?;
        oil_plots(&r)?;
        Ok::<_, anyhow::Error>(r)
    }));
    let wall_time_s = t0.elapsed().as_secs_f64();
    let outcome = match result {
        Ok(Ok(r)) => Ok(RunStats {
            simulated_time_s: r.summary.simulated_time_s,
            particles: r.summary.particles,
            particle_steps_per_s: r.summary.particle_steps_per_s,
            passing: Passing::from_oil(&r.oil),
        }),
        Ok(Err(e)) => Err(one_line(&format!("{e:#}"))),
        Err(payload) => Err(format!(
            "panicked: {}",
            one_line(&crate::jobs::panic_message(&*payload))
        )),
    };
    SweepRun {
        label: p.label.clone(),
        values: p.values.clone(),
        out_dir: dir,
        outcome,
        wall_time_s,
    }
}

/// The end of a run's progress line.
fn describe_end(r: &SweepRun) -> String {
    match &r.outcome {
        Ok(s) => {
            let mut m = format!(
                "ok in {:.2} s, t = {:.4} s",
                r.wall_time_s, s.simulated_time_s
            );
            if let Some(p) = &s.passing {
                let _ = write!(m, ", {:.2} % of the oil past {}", p.percent, p.gate);
            }
            m
        }
        Err(e) => format!("failed after {:.2} s: {e}", r.wall_time_s),
    }
}

#[cfg(test)]
mod tests;
