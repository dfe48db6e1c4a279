//! Shared helpers of the two-phase validation cases.

use anyhow::{anyhow, Result};
use sph_case::Case;
use sph_sim::phase_diagnostics::PhaseStats;
use sph_sim::RunReport;
use std::path::Path;

/// Runs `case` into `dir` and returns the statistics of phase `phase` at every sample, as the
/// run itself computed and wrote them (`phase_<name>.csv`; the phase is added to
/// `output.phases` if the case does not list it).
pub fn run_with_phase_stats(
    case: &Case,
    dir: &Path,
    threads: Option<usize>,
    phase: u8,
) -> Result<(RunReport, Vec<PhaseStats>)> {
    let name = case.fluid.phases[phase as usize].name.clone();
    let mut case = case.clone();
    if !case.output.phases.contains(&name) {
        case.output.phases.push(name.clone());
    }
    let report = super::run_into(&case, dir, threads, &mut |_| {})?;
    let table = report
        .phases
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| t)
        .ok_or_else(|| anyhow!("the run wrote no statistics for phase `{name}`"))?;
    let stats = table
        .rows()
        .iter()
        .map(|r| PhaseStats::from_row(r).ok_or_else(|| anyhow!("bad phase statistics row")))
        .collect::<Result<Vec<_>>>()?;
    Ok((report, stats))
}

/// Linear interpolation of samples (t, y) at `at` (None outside their range).
pub fn interp(t: &[f64], y: &[f64], at: f64) -> Option<f64> {
    if t.is_empty() || at < t[0] || at > t[t.len() - 1] {
        return None;
    }
    let k = t.partition_point(|&v| v < at);
    if k == 0 {
        return Some(y[0]);
    }
    let (t0, t1, y0, y1) = (t[k - 1], t[k], y[k - 1], y[k]);
    Some(if t1 > t0 {
        y0 + (y1 - y0) * (at - t0) / (t1 - t0)
    } else {
        y1
    })
}
