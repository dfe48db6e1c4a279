//! Reports, snapshots and checks of a validation case.

use super::Ctx;
use anyhow::Result;
use sph_case::Scheme;
use sph_cli::plot::{line_plot, Series};
use sph_sim::output::atomic::write_atomic_string;
use sph_sim::output::summary::Summary;
use std::fmt::Write;

/// A measured figure.
#[derive(Clone, Debug)]
pub struct Metric {
    /// Name (snapshot key).
    pub name: String,
    /// Value.
    pub value: f64,
    /// Unit ("" if none).
    pub unit: &'static str,
    /// Decimal places kept in the snapshot: what is physically meaningful.
    pub decimals: usize,
    /// The target or reference, as text for the report.
    pub target: String,
    /// The published or theoretical value the metric converges to, where there is one (0 for
    /// a metric that is itself an error): `cargo xtask converge` measures its error against
    /// it. Not part of the report or the snapshot.
    pub reference: Option<f64>,
}

impl Metric {
    /// A metric.
    pub fn new(name: &str, value: f64, unit: &'static str, decimals: usize, target: &str) -> Self {
        Metric {
            name: name.to_string(),
            value,
            unit,
            decimals,
            target: target.to_string(),
            reference: None,
        }
    }

    /// Sets the numeric reference ([`Metric::reference`]).
    pub fn against(&mut self, reference: f64) -> &mut Self {
        self.reference = Some(reference);
        self
    }
}

/// A pass/fail bound.
#[derive(Clone, Debug)]
pub struct Check {
    /// What is checked, with the bound.
    pub what: String,
    /// Passed.
    pub passed: bool,
}

impl Check {
    /// A check.
    pub fn new(what: impl Into<String>, passed: bool) -> Self {
        Check {
            what: what.into(),
            passed,
        }
    }
}

/// What a validation case produced.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Metrics (snapshotted).
    pub metrics: Vec<Metric>,
    /// Bounds asserted at this resolution.
    pub checks: Vec<Check>,
    /// Plots: (caption, file name in the case's folder).
    pub plots: Vec<(String, String)>,
    /// Free text for the report.
    pub notes: Vec<String>,
    /// The run's summary.
    pub summary: Option<Summary>,
}

/// A plot of a case: its file in the case's folder, the report's caption, and the figure's
/// title and axis labels.
#[derive(Clone, Copy, Debug)]
pub struct Plot<'a> {
    /// File name in the case's folder.
    pub file: &'a str,
    /// The report's caption.
    pub caption: &'a str,
    /// The figure's title.
    pub title: &'a str,
    /// The x axis label.
    pub x: &'a str,
    /// The y axis label.
    pub y: &'a str,
}

impl Outcome {
    /// An outcome of a run with this summary, nothing measured yet.
    pub fn new(summary: Summary) -> Self {
        Outcome {
            summary: Some(summary),
            ..Default::default()
        }
    }

    /// Adds a metric; give it a numeric reference with [`Metric::against`] on the result.
    pub fn metric(
        &mut self,
        name: &str,
        value: f64,
        unit: &'static str,
        decimals: usize,
        target: &str,
    ) -> &mut Metric {
        self.metrics
            .push(Metric::new(name, value, unit, decimals, target));
        self.metrics.last_mut().expect("just pushed")
    }

    /// Adds a check.
    pub fn check(&mut self, what: impl Into<String>, passed: bool) {
        self.checks.push(Check::new(what, passed));
    }

    /// Draws `series` into the case's folder and adds the plot to the report.
    pub fn plot(&mut self, ctx: &Ctx, p: Plot, series: &[Series]) -> Result<()> {
        line_plot(&ctx.dir.join(p.file), p.title, p.x, p.y, series)?;
        self.plots.push((p.caption.into(), p.file.into()));
        Ok(())
    }
}

fn rounded(m: &Metric) -> String {
    if !m.value.is_finite() {
        return format!("{}", m.value);
    }
    let s = format!("{:.*}", m.decimals, m.value);
    // avoid "-0.00"
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The snapshot's text: one `name = value unit` line a metric, rounded.
fn snapshot_text(out: &Outcome) -> String {
    let mut snap = String::new();
    for m in &out.metrics {
        let _ = writeln!(
            snap,
            "{} = {}{}{}",
            m.name,
            rounded(m),
            if m.unit.is_empty() { "" } else { " " },
            m.unit
        );
    }
    snap
}

/// Compares `text` with `xtask/snapshots/<snap_name>.snap`; whether it is unchanged.
fn snapshot_matches(ctx: &Ctx, snap_name: String, text: String) -> bool {
    let snap_dir = ctx.root.join("xtask").join("snapshots");
    // insta reports a mismatch by panicking: keep its message, silence the backtrace.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|info| {
        if let Some(s) = info.payload().downcast_ref::<String>() {
            eprintln!("  {}", s.lines().next().unwrap_or(""));
        }
    }));
    let ok = std::panic::catch_unwind(move || {
        let mut settings = insta::Settings::clone_current();
        settings.set_snapshot_path(snap_dir);
        settings.set_prepend_module_to_snapshot(false);
        settings.set_omit_expression(true);
        settings.bind(|| insta::assert_snapshot!(snap_name, text));
    })
    .is_ok();
    std::panic::set_hook(hook);
    ok
}

/// Whether the snapshot was compared (not with `--set`), and if so whether it matched.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Snapshot {
    NotCompared,
    Unchanged,
    Changed,
}

/// The report's title and its lines on the case and the run.
fn header(r: &mut String, name: &str, res: &str, ctx: &Ctx, out: &Outcome, wall: f64) {
    let _ = writeln!(r, "# Validation: {name} ({res} resolution)\n");
    let _ = writeln!(
        r,
        "Case `cases/{name}.ron`, dx = {} m{}{}. Wall time {:.1} s{}.\n",
        ctx.case.fluid.dx,
        if ctx.full {
            String::new()
        } else {
            format!(" (the case file's spacing × {})", ctx.coarsen)
        },
        if ctx.sets.is_empty() {
            String::new()
        } else {
            format!(", with `--set {}`", ctx.sets.join(" --set "))
        },
        wall,
        match &ctx.reuse {
            Some(d) => format!(" (analysing the finished run in `{}`)", d.display()),
            None => String::new(),
        }
    );
    if let Some(s) = &out.summary {
        let _ = writeln!(
            r,
            "{} particles ({} fluid, {} boundary), {} steps, {} threads, {:.3e} particle-steps/s.\n",
            s.particles, s.fluid_particles, s.boundary_particles, s.steps, s.threads, s.particle_steps_per_s
        );
    }
}

/// The tables of metrics and checks (the snapshot's row last).
fn tables(r: &mut String, name: &str, res: &str, out: &Outcome, snapshot: Snapshot) {
    let _ = writeln!(
        r,
        "## Metrics\n\n| metric | value | target / reference |\n|---|---|---|"
    );
    for m in &out.metrics {
        let _ = writeln!(
            r,
            "| {} | {} {} | {} |",
            m.name,
            rounded(m),
            m.unit,
            m.target
        );
    }
    let _ = writeln!(
        r,
        "\n## Checks at this resolution\n\n| check | result |\n|---|---|"
    );
    for c in &out.checks {
        let _ = writeln!(
            r,
            "| {} | {} |",
            c.what,
            if c.passed { "pass" } else { "**FAIL**" }
        );
    }
    let _ = writeln!(
        r,
        "| snapshot `xtask/snapshots/{name}-{res}.snap` | {} |",
        match snapshot {
            Snapshot::NotCompared => "not compared (the case was changed by --set)",
            Snapshot::Unchanged => "pass",
            Snapshot::Changed => "**FAIL** (changed)",
        }
    );
}

/// The plots and the notes.
fn plots_and_notes(r: &mut String, out: &Outcome) {
    if !out.plots.is_empty() {
        let _ = writeln!(r, "\n## Plots\n");
        for (cap, file) in &out.plots {
            let _ = writeln!(r, "![{cap}]({file})\n\n*{cap}*\n");
        }
    }
    if !out.notes.is_empty() {
        let _ = writeln!(r, "## Notes\n");
        for n in &out.notes {
            let _ = writeln!(r, "- {n}");
        }
    }
}

/// The metrics and checks on the console.
fn print_summary(name: &str, res: &str, out: &Outcome, snapshot: Snapshot) {
    for m in &out.metrics {
        eprintln!(
            "  {:<28} {:>12} {:<6} target: {}",
            m.name,
            rounded(m),
            m.unit,
            m.target
        );
    }
    for c in &out.checks {
        eprintln!("  [{}] {}", if c.passed { "pass" } else { "FAIL" }, c.what);
    }
    if snapshot == Snapshot::Changed {
        eprintln!("  [FAIL] snapshot {name}-{res} changed (see the .snap.new beside it)");
    }
}

/// "coarse" or "full", with the scheme's name appended for a scheme other than the paper's
/// (`coarse-deltaplussph`): it names the snapshot, so each scheme has its own.
pub fn resolution_tag(ctx: &Ctx) -> String {
    let res = if ctx.full { "full" } else { "coarse" };
    format!("{res}{}", scheme_suffix(ctx.case.scheme))
}

/// "" for `Paper2018`, else "-" and the scheme's name in lower case (`-deltaplussph`): what
/// a scheme other than the paper's appends to its snapshots' and report folder's names.
pub fn scheme_suffix(scheme: Scheme) -> String {
    match scheme {
        Scheme::Paper2018 => String::new(),
        other => format!("-{}", format!("{other:?}").to_lowercase()),
    }
}

/// Writes the report, compares the snapshot, and returns whether every check passed.
pub fn finish(name: &str, ctx: &Ctx, out: &Outcome, wall: f64) -> Result<bool> {
    let res = &resolution_tag(ctx);
    // a case changed by --set is not the case its snapshot holds
    let snapshot = if !ctx.sets.is_empty() {
        Snapshot::NotCompared
    } else if snapshot_matches(ctx, format!("{name}-{res}"), snapshot_text(out)) {
        Snapshot::Unchanged
    } else {
        Snapshot::Changed
    };
    let mut r = String::new();
    header(&mut r, name, res, ctx, out, wall);
    tables(&mut r, name, res, out, snapshot);
    plots_and_notes(&mut r, out);
    write_atomic_string(ctx.dir.join("report.md"), &r)?;
    print_summary(name, res, out, snapshot);
    Ok(snapshot != Snapshot::Changed && out.checks.iter().all(|c| c.passed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reference_changes_neither_the_snapshot_nor_the_target() {
        let mut with = Outcome::default();
        with.metric("jump", 4.1357, "Pa", 2, "σ/R = 4").against(4.0);
        let mut without = Outcome::default();
        without.metric("jump", 4.1357, "Pa", 2, "σ/R = 4");
        assert_eq!(snapshot_text(&with), snapshot_text(&without));
        assert_eq!(snapshot_text(&with), "jump = 4.14 Pa\n");
        assert_eq!(with.metrics[0].reference, Some(4.0));
        assert_eq!(without.metrics[0].reference, None);
        assert_eq!(with.metrics[0].target, without.metrics[0].target);
    }
}
