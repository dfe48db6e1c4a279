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

use std::collections::HashSet;
use std::fmt::{self, Write as _};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::case::{load_case, Case};
use crate::output::atomic::write_atomic_string;
use crate::output::csv::CsvTable;
use crate::plot::{line_plot, Series, Style};
use crate::sim::{run, RunOptions};

/// The most values one range may expand to.
pub const MAX_RANGE_VALUES: usize = 10_000;
/// The most runs one sweep may have.
pub const MAX_RUNS: usize = 10_000;
/// The longest run label (in bytes, before a `-N` suffix that makes it unique).
const MAX_LABEL: usize = 100;

/// One swept field and its values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Dimension {
    /// The dotted field name, e.g. `geometry.booms.0.angle`.
    pub field: String,
    /// The values as RON text, in order (a range's values formatted with the fewest digits).
    pub values: Vec<String>,
    /// The `--set` item it came from, for error messages.
    pub item: String,
}

/// One `--set` item of a sweep, in command-line order.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Item {
    /// Applied to every run as given.
    Fixed(String),
    /// The index of a [`Dimension`].
    Swept(usize),
}

/// The parsed `--set` items of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SweepSpec {
    items: Vec<Item>,
    /// The swept fields, in the order given.
    pub dimensions: Vec<Dimension>,
}

/// One run of a sweep: its label, the value of each dimension and every `--set` item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SweepPoint {
    /// A file-name safe label, unique within the sweep (the run's folder name).
    pub label: String,
    /// The value of each dimension, in the order of [`SweepSpec::dimensions`].
    pub values: Vec<String>,
    /// The `--set` items for this run, in command-line order.
    pub sets: Vec<String>,
}

impl SweepSpec {
    /// Parses the `--set` items of a sweep.
    ///
    /// # Errors
    ///
    /// A message naming the offending `--set` item: no `=`, an empty field name, an empty
    /// list or list item, unbalanced brackets or quotes, a malformed range, a zero step or one
    /// of the wrong sign, a field swept twice, or more than [`MAX_RUNS`] runs.
    pub fn parse(sets: &[String]) -> Result<Self, String> {
        let mut items = Vec::new();
        let mut dimensions: Vec<Dimension> = Vec::new();
        for item in sets {
            let bad = |msg: String| format!("--set {item}: {msg}");
            let (field, value) = item
                .split_once('=')
                .ok_or_else(|| bad("expected FIELD=VALUE (no `=` found)".into()))?;
            let field = field.trim();
            if field.is_empty() {
                return Err(bad("the field name before `=` is empty".into()));
            }
            let values = expand_values(value).map_err(bad)?;
            if values.len() == 1 {
                items.push(Item::Fixed(format!("{field}={}", values[0])));
                continue;
            }
            if dimensions.iter().any(|d| d.field == field) {
                return Err(bad(format!("`{field}` is swept twice")));
            }
            items.push(Item::Swept(dimensions.len()));
            dimensions.push(Dimension {
                field: field.to_string(),
                values,
                item: item.clone(),
            });
        }
        let runs = dimensions
            .iter()
            .try_fold(1usize, |n, d| n.checked_mul(d.values.len()))
            .filter(|&n| n <= MAX_RUNS);
        if runs.is_none() {
            return Err(format!(
                "the sweep has more than {MAX_RUNS} runs ({})",
                dimensions
                    .iter()
                    .map(|d| format!("{} values of {}", d.values.len(), d.field))
                    .collect::<Vec<_>>()
                    .join(" × ")
            ));
        }
        Ok(SweepSpec { items, dimensions })
    }

    /// The `--set` items applied to every run.
    pub fn fixed(&self) -> Vec<String> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Fixed(s) => Some(s.clone()),
                Item::Swept(_) => None,
            })
            .collect()
    }

    /// The number of runs (the product of the dimensions' lengths; 1 without a dimension).
    pub fn len(&self) -> usize {
        self.dimensions.iter().map(|d| d.values.len()).product()
    }

    /// Whether the sweep has no run (never: without a dimension it has one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every run: the Cartesian product of the dimensions, the first varying slowest, with
    /// unique file-name safe labels such as `angle_-30_dx_0.1` (`base` without a dimension).
    pub fn points(&self) -> Vec<SweepPoint> {
        let names = short_names(&self.dimensions);
        let n = self.len();
        let mut used = HashSet::new();
        (0..n)
            .map(|k| {
                // mixed-radix digits of k, the last dimension varying fastest
                let mut rest = k;
                let mut idx = vec![0; self.dimensions.len()];
                for (j, d) in self.dimensions.iter().enumerate().rev() {
                    idx[j] = rest % d.values.len();
                    rest /= d.values.len();
                }
                let values: Vec<String> = self
                    .dimensions
                    .iter()
                    .zip(&idx)
                    .map(|(d, &i)| d.values[i].clone())
                    .collect();
                let sets = self
                    .items
                    .iter()
                    .map(|it| match it {
                        Item::Fixed(s) => s.clone(),
                        Item::Swept(j) => format!("{}={}", self.dimensions[*j].field, values[*j]),
                    })
                    .collect();
                let raw = if values.is_empty() {
                    "base".to_string()
                } else {
                    names
                        .iter()
                        .zip(&values)
                        .map(|(n, v)| format!("{n}_{}", file_safe(v)))
                        .collect::<Vec<_>>()
                        .join("_")
                };
                SweepPoint {
                    label: unique_label(&raw, &mut used),
                    values,
                    sets,
                }
            })
            .collect()
    }
}

/// Splits `s` at the top-level occurrences of `sep`: those not inside `()`, `[]`, `{}` or a
/// `"..."` string (with backslash escapes). The pieces are not trimmed.
///
/// # Errors
///
/// An unterminated string, an unclosed bracket or a closing bracket without its opening one.
pub fn split_top_level(s: &str, sep: char) -> Result<Vec<&str>, String> {
    let mut parts = Vec::new();
    let mut stack: Vec<char> = Vec::new();
    let mut start = 0;
    let mut in_string = false;
    let mut escaped = false;
    for (i, c) in s.char_indices() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '(' => stack.push(')'),
            '[' => stack.push(']'),
            '{' => stack.push('}'),
            // the guard pops the bracket it closes; a matching one then falls through to `_`
            ')' | ']' | '}' if stack.pop() != Some(c) => {
                return Err(format!("unexpected `{c}` in `{s}`"));
            }
            _ if c == sep && stack.is_empty() => {
                parts.push(&s[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    if in_string {
        return Err(format!("unterminated string in `{s}`"));
    }
    if let Some(close) = stack.last() {
        return Err(format!("`{close}` missing in `{s}`"));
    }
    parts.push(&s[start..]);
    Ok(parts)
}

/// The values of a sweep item's `VALUE`: its top-level comma-separated items, each a RON value
/// (kept as written, trimmed) or a range `A:B:STEP` (expanded by [`expand_range`]).
///
/// # Errors
///
/// An empty value or list item, unbalanced brackets or quotes, a malformed range.
pub fn expand_values(value: &str) -> Result<Vec<String>, String> {
    if value.trim().is_empty() {
        return Err("the value after `=` is empty".into());
    }
    let mut out = Vec::new();
    let items = split_top_level(value, ',')?;
    let many = items.len() > 1;
    for (k, item) in items.into_iter().enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(if many {
                format!("list item {} of `{}` is empty", k + 1, value.trim())
            } else {
                "the value after `=` is empty".into()
            });
        }
        let parts = split_top_level(item, ':')?;
        match parts.as_slice() {
            [_] => out.push(item.to_string()),
            [a, b, step] => {
                let num = |t: &str, what: &str| -> Result<f64, String> {
                    let t = t.trim();
                    match t.parse::<f64>() {
                        Ok(v) if v.is_finite() => Ok(v),
                        _ => Err(format!(
                            "expected a range A:B:STEP of numbers, found `{t}` as {what} in `{item}`"
                        )),
                    }
                };
                out.extend(expand_range(
                    num(a, "A")?,
                    num(b, "B")?,
                    num(step, "STEP")?,
                )?);
            }
            _ => {
                return Err(format!(
                    "expected a range A:B:STEP (three numbers separated by `:`), found `{item}`"
                ))
            }
        }
    }
    Ok(out)
}

/// The values `a + k·step` from `a` to `b` inclusive (`b` is reached if it lies within 10⁻⁹
/// steps), each formatted with the fewest significant digits that give the value back to
/// within 10⁻⁹ of a step ([`format_number`]), so `0.1:0.6:0.1` gives `0.1, 0.2, ..., 0.6`
/// and never `0.30000000000000004`. A descending range needs a negative step.
///
/// # Errors
///
/// A zero step, a step of the wrong sign (away from `b`), non-finite bounds, or more than
/// [`MAX_RANGE_VALUES`] values.
pub fn expand_range(a: f64, b: f64, step: f64) -> Result<Vec<String>, String> {
    let shown = format!("{a}:{b}:{step}");
    if !(a.is_finite() && b.is_finite() && step.is_finite()) {
        return Err(format!("the range {shown} must have finite numbers"));
    }
    if step == 0.0 {
        return Err(format!("the range {shown} has a zero step"));
    }
    if (b - a) * step < 0.0 {
        return Err(format!(
            "the step {step} of the range {shown} has the wrong sign: it goes away from {b} \
             (a step {} is needed)",
            if b > a { "> 0" } else { "< 0" }
        ));
    }
    let count = ((b - a) / step + 1e-9).floor();
    // (bounds and step are finite and the step is not zero, so `count` is a number)
    if count >= MAX_RANGE_VALUES as f64 {
        return Err(format!(
            "the range {shown} has more than {MAX_RANGE_VALUES} values"
        ));
    }
    let n = count as usize;
    Ok((0..=n)
        .map(|k| format_number(a + k as f64 * step, step.abs() * 1e-9))
        .collect())
}

/// `v` written with the fewest significant digits whose value lies within `tol` of `v` (then
/// printed in plain decimal notation, as Rust prints an `f64`): `0.30000000000000004` with
/// `tol = 1e-10` is `0.3`. Zero is `0`, never `-0`.
pub fn format_number(v: f64, tol: f64) -> String {
    let plain = |p: f64| {
        if p == 0.0 {
            "0".to_string()
        } else {
            format!("{p}")
        }
    };
    for digits in 1..=17 {
        let s = format!("{:.*e}", digits - 1, v);
        if let Ok(p) = s.parse::<f64>() {
            if (p - v).abs() <= tol {
                return plain(p);
            }
        }
    }
    plain(v)
}

/// A short name per dimension for the labels: the last component of the dotted field (with
/// the one before it when the last is a list index), extended with more components while two
/// dimensions would share it.
fn short_names(dims: &[Dimension]) -> Vec<String> {
    let parts: Vec<Vec<&str>> = dims.iter().map(|d| d.field.split('.').collect()).collect();
    let suffix = |p: &[&str], k: usize| {
        let k = k.min(p.len());
        file_safe(&p[p.len() - k..].join("."))
    };
    let mut ks: Vec<usize> = parts
        .iter()
        .map(|p| {
            let numeric = p
                .last()
                .is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
            if numeric && p.len() > 1 {
                2
            } else {
                1
            }
        })
        .collect();
    loop {
        let names: Vec<String> = parts.iter().zip(&ks).map(|(p, &k)| suffix(p, k)).collect();
        let mut changed = false;
        for i in 0..names.len() {
            let clash = (0..names.len()).any(|j| j != i && names[j] == names[i]);
            if clash && ks[i] < parts[i].len() {
                ks[i] += 1;
                changed = true;
            }
        }
        if !changed {
            return names;
        }
    }
}

/// `s` made safe for a file name: ASCII letters, digits, `.`, `-` and `+` kept, every other
/// run of characters one `_`, no leading or trailing `_`; `x` if nothing is left.
pub fn file_safe(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+') {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let t = out.trim_matches('_');
    if t.is_empty() || t.chars().all(|c| c == '.') {
        "x".to_string()
    } else {
        t.to_string()
    }
}

/// `raw` shortened to [`MAX_LABEL`] bytes and made unique among `used` (compared without
/// case, for case-insensitive file systems) by a `-2`, `-3`, ... suffix.
fn unique_label(raw: &str, used: &mut HashSet<String>) -> String {
    let base = raw[..raw.len().min(MAX_LABEL)].to_string();
    let mut label = base.clone();
    let mut k = 2;
    while !used.insert(label.to_lowercase()) {
        label = format!("{base}-{k}");
        k += 1;
    }
    label
}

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
}

impl SweepOptions {
    /// A sweep of `case` over `sets` with the defaults: output in `out/<case name>-sweep`,
    /// as many jobs as runs or cores, all cores, VTU written.
    pub fn new(case: impl Into<PathBuf>, sets: &[String]) -> Self {
        SweepOptions {
            case: case.into(),
            sets: sets.to_vec(),
            out: None,
            jobs: None,
            threads: None,
            write_vtu: true,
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
        let (j, gate) = crate::sim::gauges::first_gate(oil.header())?;
        let jc = oil
            .header()
            .iter()
            .position(|h| *h == format!("{gate}_passed_count"));
        let jt = oil.header().iter().position(|h| h == "t").unwrap_or(0);
        let last = oil.rows().last()?;
        Some(Passing {
            percent: last[j],
            count: jc.map(|c| last[c]),
            curve: oil.rows().iter().map(|r| (r[jt], r[j])).collect(),
            gate,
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

/// The number of cores.
fn cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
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
    let cases: Vec<Result<Case, String>> = points
        .iter()
        .map(|p| load_case(&opts.case, &p.sets).map_err(|e| e.to_string()))
        .collect();
    let n_ok = cases.iter().filter(|c| c.is_ok()).count();
    if n_ok == 0 {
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
        return Err(SweepError::Arguments(format!(
            "no run of the sweep has a valid case:\n{}",
            errors.join("\n")
        )));
    }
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

    let results: Mutex<Vec<Option<SweepRun>>> = Mutex::new(vec![None; n]);
    for (k, (p, c)) in points.iter().zip(&cases).enumerate() {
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
        let r = run_one(case, p, &out, threads_per_run, opts.write_vtu);
        progress(&format!("{tag}: {}", describe_end(&r)));
        results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
    });
    let runs: Vec<SweepRun> = results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .zip(&points)
        .map(|(r, p)| {
            r.unwrap_or_else(|| SweepRun {
                label: p.label.clone(),
                values: p.values.clone(),
                out_dir: out.join(&p.label),
                outcome: Err("the run did not report back".into()),
                wall_time_s: 0.0,
            })
        })
        .collect();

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

/// Runs one valid case into `<out>/<label>/`, catching errors and panics.
fn run_one(case: &Case, p: &SweepPoint, out: &Path, threads: usize, write_vtu: bool) -> SweepRun {
    let dir = out.join(&p.label);
    let mut ro = RunOptions::new(&dir);
    ro.threads = Some(threads);
    ro.quiet = true;
    ro.write_vtu = write_vtu;
    let t0 = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| run(case, &ro, &mut |_| {})));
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

/// The table's columns after the label and the swept fields.
const COLUMNS: [&str; 8] = [
    "status",
    "simulated_time_s",
    "gate",
    "passed_percent",
    "passed_count",
    "wall_time_s",
    "particles",
    "particle_steps_per_s",
];

/// One run's cells for [`COLUMNS`]; `md` rounds the numbers for reading.
fn cells(r: &SweepRun, md: bool) -> Vec<String> {
    let status = match &r.outcome {
        Ok(_) => "ok".to_string(),
        Err(e) => format!("failed: {e}"),
    };
    let wall = if md {
        format!("{:.2}", r.wall_time_s)
    } else {
        format!("{:.3}", r.wall_time_s)
    };
    let Ok(s) = &r.outcome else {
        return vec![
            status,
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            wall,
            String::new(),
            String::new(),
        ];
    };
    let (gate, pct, count) = match &s.passing {
        Some(p) => (
            p.gate.clone(),
            if md {
                format!("{:.2}", p.percent)
            } else {
                format!("{}", p.percent)
            },
            p.count.map(|c| format!("{c}")).unwrap_or_default(),
        ),
        None => Default::default(),
    };
    vec![
        status,
        if md {
            format!("{:.4}", s.simulated_time_s)
        } else {
            format!("{}", s.simulated_time_s)
        },
        gate,
        pct,
        count,
        wall,
        s.particles.to_string(),
        if md {
            format!("{:.3e}", s.particle_steps_per_s)
        } else {
            format!("{:.6e}", s.particle_steps_per_s)
        },
    ]
}

/// A CSV field, quoted when it holds a comma, a quote, a line break or edge spaces.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A Markdown table cell: `|` escaped, line breaks as spaces.
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// `sweep.csv`: one row per run.
fn csv_text(report: &SweepReport) -> String {
    let mut header = vec!["label".to_string()];
    header.extend(report.dimensions.iter().map(|d| d.field.clone()));
    header.extend(COLUMNS.iter().map(|c| c.to_string()));
    let mut text = header
        .iter()
        .map(|h| csv_field(h))
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for r in &report.runs {
        let mut row = vec![r.label.clone()];
        row.extend(r.values.iter().cloned());
        row.extend(cells(r, false));
        text.push_str(
            &row.iter()
                .map(|c| csv_field(c))
                .collect::<Vec<_>>()
                .join(","),
        );
        text.push('\n');
    }
    text
}

/// The Markdown table of a sweep, one row per run.
pub fn markdown_table(report: &SweepReport) -> String {
    let mut header = vec!["run".to_string()];
    header.extend(report.dimensions.iter().map(|d| format!("`{}`", d.field)));
    header.extend(
        [
            "status",
            "t end (s)",
            "gate",
            "oil past (%)",
            "oil past (particles)",
            "wall (s)",
            "particles",
            "particle-steps/s",
        ]
        .map(String::from),
    );
    let ncol = header.len();
    let line = |cells: &[String]| {
        format!(
            "| {} |\n",
            cells
                .iter()
                .map(|c| md_cell(c))
                .collect::<Vec<_>>()
                .join(" | ")
        )
    };
    let mut text = line(&header);
    let numeric = |j: usize| j > report.dimensions.len() + 1 && j != report.dimensions.len() + 3;
    text.push_str(&format!(
        "|{}|\n",
        (0..ncol)
            .map(|j| if numeric(j) { "---:" } else { "---" })
            .collect::<Vec<_>>()
            .join("|")
    ));
    for r in &report.runs {
        let mut row = vec![r.label.clone()];
        row.extend(r.values.iter().cloned());
        row.extend(cells(r, true));
        text.push_str(&line(&row));
    }
    text
}

/// Writes `sweep.csv`, `sweep.md` and (when a successful run has an oil gate) `passing.png`.
fn write_outputs(
    report: &mut SweepReport,
    spec: &SweepSpec,
    case_path: &Path,
) -> Result<(), SweepError> {
    let out = report.out_dir.clone();
    let io_err = |what: &Path, e: &dyn fmt::Display| {
        SweepError::Output(format!("writing {}: {e}", what.display()))
    };
    let csv = out.join("sweep.csv");
    write_atomic_string(&csv, &csv_text(report)).map_err(|e| io_err(&csv, &e))?;
    let mut md = format!("# Sweep of `{}`\n\n", report.case_name);
    let _ = writeln!(md, "Case file: `{}`.", case_path.display());
    let fixed = spec.fixed();
    if !fixed.is_empty() {
        let _ = writeln!(
            md,
            "Every run: {}.",
            fixed
                .iter()
                .map(|s| format!("`--set {s}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        md,
        "{} runs, {} failed; {} at a time with {} thread{} each. Oil past: the share of the \
         oil mass (and the oil particles) past the case's first oil gate at the end time.\n",
        report.runs.len(),
        report.failed(),
        report.jobs,
        report.threads_per_run,
        if report.threads_per_run == 1 { "" } else { "s" }
    );
    md.push_str(&report.table);
    let md_path = out.join("sweep.md");
    write_atomic_string(&md_path, &md).map_err(|e| io_err(&md_path, &e))?;

    let curves: Vec<(&str, &Passing)> = report
        .runs
        .iter()
        .filter_map(|r| {
            let p = r.outcome.as_ref().ok()?.passing.as_ref()?;
            Some((r.label.as_str(), p))
        })
        .collect();
    if let Some((_, first)) = curves.first() {
        let gate = if curves.iter().all(|(_, p)| p.gate == first.gate) {
            first.gate.clone()
        } else {
            "the first gate".to_string()
        };
        let series: Vec<Series> = curves
            .iter()
            .map(|(label, p)| Series::new(*label, p.curve.clone(), Style::Line))
            .collect();
        let png = out.join("passing.png");
        line_plot(
            &png,
            &format!("{}: oil past {gate}", report.case_name),
            "t (s)",
            &format!("oil past {gate} (%)"),
            &series,
        )
        .map_err(|e| io_err(&png, &format!("{e:#}")))?;
        report.plotted = true;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets(items: &[&str]) -> Vec<String> {
        items.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn commas_split_at_the_top_level_only() {
        assert_eq!(
            split_top_level("-30,-15,0", ',').unwrap(),
            ["-30", "-15", "0"]
        );
        let v = r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1),Rectangle(phase: "a,b", x0: 0, z0: 0, x1: 1, z1: [1, (2, 3)])"#;
        assert_eq!(
            split_top_level(v, ',').unwrap(),
            [
                r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1)"#,
                r#"Rectangle(phase: "a,b", x0: 0, z0: 0, x1: 1, z1: [1, (2, 3)])"#
            ]
        );
        // an escaped quote does not end a string
        assert_eq!(
            split_top_level(r#""a\",b",c"#, ',').unwrap(),
            [r#""a\",b""#, "c"]
        );
        assert_eq!(
            split_top_level("{\"a\": 1, \"b\": 2}", ',').unwrap().len(),
            1
        );
        assert_eq!(split_top_level("", ',').unwrap(), [""]);
        assert!(split_top_level("(1, 2", ',')
            .unwrap_err()
            .contains("`)` missing"));
        assert!(split_top_level("1, 2)", ',')
            .unwrap_err()
            .contains("unexpected `)`"));
        assert!(split_top_level("(1, 2]", ',')
            .unwrap_err()
            .contains("unexpected `]`"));
        assert!(split_top_level("\"abc", ',')
            .unwrap_err()
            .contains("unterminated string"));
    }

    #[test]
    fn values_keep_ron_blocks_whole() {
        assert_eq!(
            expand_values(r#" Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1) , None"#).unwrap(),
            [r#"Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1)"#, "None"]
        );
        assert_eq!(expand_values("(0.0, -9.81)").unwrap(), ["(0.0, -9.81)"]);
        assert_eq!(expand_values("\"a:b\"").unwrap(), ["\"a:b\""]);
    }

    #[test]
    fn a_range_has_exactly_its_values_printed_short() {
        let v = expand_values("0.1:0.6:0.1").unwrap();
        assert_eq!(v, ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]);
        assert_eq!(
            expand_values("-30:30:15").unwrap(),
            ["-30", "-15", "0", "15", "30"]
        );
        assert_eq!(expand_values("30:-30:-30").unwrap(), ["30", "0", "-30"]);
        assert_eq!(
            expand_values("1e-4:3e-4:1e-4").unwrap(),
            ["0.0001", "0.0002", "0.0003"]
        );
        // a range that does not land on B stops before it; a one-value range is one value
        assert_eq!(expand_values("0:1:0.4").unwrap(), ["0", "0.4", "0.8"]);
        assert_eq!(expand_values("2:2:1").unwrap(), ["2"]);
        // list items and ranges mix
        assert_eq!(expand_values("0:1:0.5, 2").unwrap(), ["0", "0.5", "1", "2"]);
        assert_eq!(format_number(0.30000000000000004, 1e-10), "0.3");
        assert_eq!(format_number(-0.0, 1e-10), "0");
        assert_eq!(format_number(1.0000000001, 1e-19), "1.0000000001");
    }

    #[test]
    fn bad_ranges_and_lists_are_refused() {
        let err = |s: &str| expand_values(s).unwrap_err();
        assert!(
            err("0.1:0.6:0").contains("zero step"),
            "{}",
            err("0.1:0.6:0")
        );
        assert!(err("0.1:0.6:-0.1").contains("wrong sign"));
        assert!(err("0.6:0.1:0.1").contains("wrong sign"));
        assert!(err("0.1:x:0.1").contains("found `x` as B"));
        assert!(err("0.1:0.6").contains("A:B:STEP"));
        assert!(err("0:1:1e-9").contains("more than 10000 values"));
        assert!(err("").contains("empty"));
        assert!(err("1,,2").contains("list item 2"));
        assert!(err("1,2,").contains("list item 3"));
    }

    #[test]
    fn parse_errors_name_the_set_item() {
        let err = |items: &[&str]| SweepSpec::parse(&sets(items)).unwrap_err();
        let e = err(&["fluid.dx=0.1", "time.end=0.1:0.2:0"]);
        assert!(e.starts_with("--set time.end=0.1:0.2:0: "), "{e}");
        assert!(e.contains("zero step"), "{e}");
        let e = err(&["fluid.dx"]);
        assert!(
            e.starts_with("--set fluid.dx: ") && e.contains("no `=`"),
            "{e}"
        );
        let e = err(&["=1,2"]);
        assert!(e.contains("field name"), "{e}");
        let e = err(&["fluid.dx="]);
        assert!(
            e.starts_with("--set fluid.dx=: ") && e.contains("empty"),
            "{e}"
        );
        let e = err(&["fluid.blocks.0=Circle(cx: 1, 2"]);
        assert!(e.contains("`)` missing"), "{e}");
        let e = err(&["fluid.dx=1,2", "fluid.dx=3,4"]);
        assert!(e.contains("swept twice"), "{e}");
        let e = err(&["a=0:99:1", "b=0:99:1", "c=0:99:1"]);
        assert!(e.contains("more than 10000 runs"), "{e}");
    }

    #[test]
    fn dimensions_make_a_cartesian_product_in_the_order_given() {
        let spec = SweepSpec::parse(&sets(&[
            "geometry.booms.0.angle=-30,0",
            "fluid.dx=0.1",
            "fluid.viscosity.alpha=0.01:0.03:0.01",
        ]))
        .unwrap();
        assert_eq!(spec.dimensions.len(), 2);
        assert_eq!(spec.fixed(), ["fluid.dx=0.1"]);
        assert_eq!(spec.len(), 6);
        let p = spec.points();
        let labels: Vec<&str> = p.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "angle_-30_alpha_0.01",
                "angle_-30_alpha_0.02",
                "angle_-30_alpha_0.03",
                "angle_0_alpha_0.01",
                "angle_0_alpha_0.02",
                "angle_0_alpha_0.03",
            ]
        );
        assert_eq!(p[4].values, ["0", "0.02"]);
        assert_eq!(
            p[4].sets,
            [
                "geometry.booms.0.angle=0",
                "fluid.dx=0.1",
                "fluid.viscosity.alpha=0.02"
            ]
        );
    }

    #[test]
    fn labels_are_file_safe_and_unique() {
        // no dimension: one run
        let spec = SweepSpec::parse(&sets(&["fluid.dx=0.1"])).unwrap();
        let p = spec.points();
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].label, "base");
        assert_eq!(p[0].sets, ["fluid.dx=0.1"]);
        // the same last component: more of the path; a list index keeps its list's name
        let spec = SweepSpec::parse(&sets(&[
            "geometry.booms.0.angle=1,2",
            "geometry.booms.1.angle=3,4",
        ]))
        .unwrap();
        assert_eq!(spec.points()[0].label, "0.angle_1_1.angle_3");
        let spec = SweepSpec::parse(&sets(&[
            r#"fluid.blocks.1=Circle(phase: "oil", cx: 1, cz: 2, radius: 0.1),None"#,
        ]))
        .unwrap();
        let p = spec.points();
        assert_eq!(p[0].label, "blocks.1_Circle_phase_oil_cx_1_cz_2_radius_0.1");
        assert_eq!(p[1].label, "blocks.1_None");
        // values that sanitise alike get suffixes
        let spec = SweepSpec::parse(&sets(&[r#"name="a b","a/b",A_B"#])).unwrap();
        let labels: Vec<String> = spec.points().into_iter().map(|p| p.label).collect();
        assert_eq!(labels, ["name_a_b", "name_a_b-2", "name_A_B-3"]);
        assert_eq!(file_safe("../.."), ".._..");
        assert_eq!(file_safe(".."), "x");
        assert_eq!(file_safe("\"\""), "x");
    }

    #[test]
    fn passing_is_read_from_the_first_gate() {
        let mut oil = CsvTable::new(&[
            "t",
            "half_passed_percent",
            "half_passed_count",
            "boom_passed_percent",
            "boom_passed_count",
            "boom_inside_count",
        ]);
        oil.push(vec![0.0, 50.0, 10.0, 0.0, 0.0, 0.0]);
        oil.push(vec![0.1, 55.0, 11.0, 1.0, 1.0, 0.0]);
        let p = Passing::from_oil(&oil).unwrap();
        assert_eq!(p.gate, "half");
        assert_eq!((p.percent, p.count), (55.0, Some(11.0)));
        assert_eq!(p.curve, [(0.0, 50.0), (0.1, 55.0)]);
        assert!(Passing::from_oil(&CsvTable::new(&["t"])).is_none());
    }

    #[test]
    fn tables_quote_and_escape() {
        assert_eq!(csv_field("ok"), "ok");
        assert_eq!(csv_field("failed: a, \"b\""), "\"failed: a, \"\"b\"\"\"");
        assert_eq!(md_cell("a|b\nc"), "a\\|b c");
        let report = SweepReport {
            case_name: "c".into(),
            out_dir: PathBuf::from("o"),
            dimensions: vec![Dimension {
                field: "fluid.dx".into(),
                values: vec!["0.1".into(), "-1".into()],
                item: "fluid.dx=0.1,-1".into(),
            }],
            runs: vec![
                SweepRun {
                    label: "dx_0.1".into(),
                    values: vec!["0.1".into()],
                    out_dir: PathBuf::from("o/dx_0.1"),
                    outcome: Ok(RunStats {
                        simulated_time_s: 0.5,
                        particles: 100,
                        particle_steps_per_s: 1.5e6,
                        passing: None,
                    }),
                    wall_time_s: 1.25,
                },
                SweepRun {
                    label: "dx_-1".into(),
                    values: vec!["-1".into()],
                    out_dir: PathBuf::from("o/dx_-1"),
                    outcome: Err("field `fluid.dx`: expected a spacing > 0, found -1".into()),
                    wall_time_s: 0.0,
                },
            ],
            jobs: 1,
            threads_per_run: 2,
            table: String::new(),
            plotted: false,
        };
        let csv = csv_text(&report);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "label,fluid.dx,status,simulated_time_s,gate,passed_percent,passed_count,wall_time_s,particles,particle_steps_per_s"
        );
        assert_eq!(lines[1], "dx_0.1,0.1,ok,0.5,,,,1.250,100,1.500000e6");
        assert_eq!(
            lines[2],
            "dx_-1,-1,\"failed: field `fluid.dx`: expected a spacing > 0, found -1\",,,,,0.000,,"
        );
        let md = markdown_table(&report);
        assert!(md.starts_with("| run | `fluid.dx` | status |"), "{md}");
        assert!(
            md.contains("| dx_0.1 | 0.1 | ok | 0.5000 |  |  |  | 1.25 | 100 | 1.500e6 |"),
            "{md}"
        );
        assert!(md.contains("| dx_-1 | -1 | failed: field"), "{md}");
        assert!(!report.all_ok());
        assert_eq!(report.failed(), 1);
    }
}
