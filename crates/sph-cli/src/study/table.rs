//! The study's table (Markdown, printed and `study.md`), `study.csv` and `passing.png`.

use super::{StudyRow, CASES, T_BEFORE_WAVES, T_PAPER};
use crate::plot::{line_plot, Series, Style};
use anyhow::{Context, Result};
use sph_sim::output::atomic::write_atomic_string;
use sph_sim::output::csv::CsvTable;
use std::fmt::Write as _;
use std::path::Path;

fn fmt_pct(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1}")
    } else {
        "–".into()
    }
}

/// The study's table in Markdown: one row per run, beside the paper's figures.
pub fn table(rows: &[(String, Result<StudyRow>)], dx: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Oil past x = 12.5 m at t = {T_PAPER} s, dx = {dx} m (share of the oil mass; particles past / oil particles)\n"
    );
    let _ = writeln!(
        s,
        "| case | release shift | past (%) | particles past | under / over (%) | past at t = {T_BEFORE_WAVES} s, before the waves (%) | tunnelling (max inside) | paper (%) | paper (of 419) | end t (s) | past at end (%) | wall (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (label, r) in rows {
        match r {
            Ok(r) => {
                let c = &CASES[r.case];
                let _ = writeln!(
                    s,
                    "| {} | {:+} dx | {} | {:.0} / {} | {} / {} | {} | {:.0} | {:.2} | {} | {:.1} | {} | {:.0} |",
                    c.label,
                    r.shift,
                    fmt_pct(r.at_paper.percent),
                    r.at_paper.count,
                    r.oil_particles,
                    fmt_pct(r.at_paper.under),
                    fmt_pct(r.at_paper.over),
                    fmt_pct(r.before_waves.percent),
                    r.max_inside,
                    c.paper_percent,
                    c.paper_count,
                    r.at_end.t,
                    fmt_pct(r.at_end.percent),
                    r.wall_s
                );
            }
            Err(e) => {
                let _ = writeln!(
                    s,
                    "| {label} | failed: {} ||||||||||| ",
                    format!("{e:#}").replace('|', "/")
                );
            }
        }
    }
    s
}

/// Writes `study.md`, `study.csv` and `passing.png` into `out`.
pub fn write_outputs(out: &Path, rows: &[(String, Result<StudyRow>)], dx: f64) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    write_atomic_string(out.join("study.md"), &table(rows, dx))?;
    let mut csv = CsvTable::new(&[
        "case",
        "shift_dx",
        "t",
        "passed_percent",
        "passed_count",
        "oil_particles",
        "under_percent",
        "over_percent",
        "max_inside",
        "before_waves_percent",
        "paper_percent",
        "end_t",
        "end_passed_percent",
        "wall_s",
    ]);
    let mut series = Vec::new();
    for (label, r) in rows {
        if let Ok(r) = r {
            csv.push(vec![
                r.case as f64,
                r.shift,
                r.at_paper.t,
                r.at_paper.percent,
                r.at_paper.count,
                r.oil_particles as f64,
                r.at_paper.under,
                r.at_paper.over,
                r.max_inside,
                r.before_waves.percent,
                CASES[r.case].paper_percent,
                r.at_end.t,
                r.at_end.percent,
                r.wall_s,
            ]);
            series.push(Series::new(label.clone(), r.curve.clone(), Style::Line));
        }
    }
    csv.write(&out.join("study.csv"))?;
    for (k, c) in CASES.iter().enumerate() {
        if rows
            .iter()
            .any(|(_, r)| r.as_ref().is_ok_and(|r| r.case == k))
        {
            series.push(Series::new(
                format!("paper, {}", c.label),
                vec![(T_PAPER, c.paper_percent)],
                Style::Markers,
            ));
        }
    }
    line_plot(
        &out.join("passing.png"),
        &format!("Oil past x = 12.5 m (dx = {dx} m)"),
        "t (s)",
        "oil past the gate (%)",
        &series,
    )
}
