//! Reports, snapshots and checks of a validation case.

use super::Ctx;
use anyhow::Result;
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
        }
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

/// Writes the report, compares the snapshot, and returns whether every check passed.
pub fn finish(name: &str, ctx: &Ctx, out: &Outcome, wall: f64) -> Result<bool> {
    let res = if ctx.full { "full" } else { "coarse" };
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
    let snap_name = format!("{name}-{res}");
    let snap_dir = ctx.root.join("xtask").join("snapshots");
    let snap_text = snap.clone();
    // insta reports a mismatch by panicking: keep its message, silence the backtrace.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|info| {
        if let Some(s) = info.payload().downcast_ref::<String>() {
            eprintln!("  {}", s.lines().next().unwrap_or(""));
        }
    }));
    // a case changed by --set is not the case its snapshot holds
    let compared = ctx.sets.is_empty();
    let snapshot_ok = !compared
        || std::panic::catch_unwind(move || {
            let mut settings = insta::Settings::clone_current();
            settings.set_snapshot_path(snap_dir);
            settings.set_prepend_module_to_snapshot(false);
            settings.set_omit_expression(true);
            settings.bind(|| insta::assert_snapshot!(snap_name, snap_text));
        })
        .is_ok();
    std::panic::set_hook(hook);

    let mut r = String::new();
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
        if compared {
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
        if !compared {
            "not compared (the case was changed by --set)"
        } else if snapshot_ok {
            "pass"
        } else {
            "**FAIL** (changed)"
        }
    );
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
    write_atomic_string(ctx.dir.join("report.md"), &r)?;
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
    if !snapshot_ok {
        eprintln!("  [FAIL] snapshot {name}-{res} changed (see the .snap.new beside it)");
    }
    Ok(snapshot_ok && out.checks.iter().all(|c| c.passed))
}
