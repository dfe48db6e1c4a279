//! A sweep's outputs: `sweep.csv`, `sweep.md` (one row per run) and `passing.png`.

use super::{Passing, SweepError, SweepReport, SweepRun, SweepSpec};
use crate::plot::{line_plot, Series, Style};
use sph_sim::output::atomic::write_atomic_string;
use std::fmt::{self, Write as _};
use std::path::Path;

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
pub(super) fn cells(r: &SweepRun, md: bool) -> Vec<String> {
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
pub(super) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A Markdown table cell: `|` escaped, line breaks as spaces.
pub(super) fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// `sweep.csv`: one row per run.
pub(super) fn csv_text(report: &SweepReport) -> String {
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
pub(super) fn write_outputs(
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
