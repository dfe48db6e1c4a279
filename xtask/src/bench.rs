//! `cargo xtask bench`: throughput on `cases/bench-dambreak.ron` at several spacings and
//! thread counts (docs/performance.md). Particle-steps/s counts every particle the force loop
//! evaluates, fluid and boundary alike; fluid-particle-steps/s counts the fluid only; the wall
//! time per simulated second is what a user waits, for each integrator.

use crate::validate::with_sets;
use anyhow::Result;
use sph_case::{load_case, Case, Scheme};
use sph_cli::integrator::IntegratorArg;
use sph_sim::output::atomic::write_atomic_string;
use sph_sim::output::summary::Summary;
use sph_sim::{run as run_case, RunOptions};
use std::fmt::Write;
use std::path::Path;

/// The machine's CPU time counters (all cores, clock ticks) from the first line of
/// `/proc/stat`: (busy, idle, steal). None where there is no such file.
fn cpu_times() -> Option<(u64, u64, u64)> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let v: Vec<u64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .map(|f| f.parse().unwrap_or(0))
        .collect();
    // user nice system idle iowait irq softirq steal ...
    let idle = v.get(3)? + v.get(4).unwrap_or(&0);
    let steal = *v.get(7).unwrap_or(&0);
    let busy = v.iter().take(7).sum::<u64>() - idle;
    Some((busy, idle, steal))
}

/// What the machine did during a run: the share of all cores' time that was busy (this run
/// and anything else) and the share the hypervisor took (steal), in %.
#[derive(Clone, Copy, Debug)]
struct Load {
    busy: f64,
    steal: f64,
}

impl Load {
    fn between(a: Option<(u64, u64, u64)>, b: Option<(u64, u64, u64)>) -> Option<Load> {
        let ((b0, i0, s0), (b1, i1, s1)) = (a?, b?);
        let total = (b1 - b0) + (i1 - i0) + (s1 - s0);
        (total > 0).then(|| Load {
            busy: 100.0 * (b1 - b0) as f64 / total as f64,
            steal: 100.0 * (s1 - s0) as f64 / total as f64,
        })
    }

    /// "busy %, steal %" for the tables (a 1-thread run alone on 2 cores reads about 50 % busy).
    fn cell(load: Option<Load>) -> String {
        load.map_or("n/a".into(), |l| {
            format!("{:.0} %, {:.0} %", l.busy, l.steal)
        })
    }
}

/// Runs `case` on `threads` into `target/bench/<name>` without particle files; its summary and
/// the machine's load during it.
fn bench_run(
    root: &Path,
    name: &str,
    case: &Case,
    threads: usize,
) -> Result<(Summary, Option<Load>)> {
    let out = root.join("target").join("bench").join(name);
    let mut opts = RunOptions::new(&out);
    opts.threads = Some(threads);
    opts.write_vtu = false;
    let before = cpu_times();
    let summary = run_case(case, &opts, &mut |_| {})?.summary;
    Ok((summary, Load::between(before, cpu_times())))
}

/// Loads `cases/<name>.ron` with the overrides `sets`.
fn load(root: &Path, name: &str, sets: &[String]) -> Result<Case> {
    let base = load_case(&root.join("cases").join(format!("{name}.ron")), &[])
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    with_sets(&base, sets)
}

/// Prints a row and adds it to the table.
fn row(table: &mut String, line: &str) {
    println!("{line}");
    let _ = writeln!(table, "{line}");
}

/// The single-phase dam break at each spacing, scheme, integrator and thread count.
#[allow(clippy::too_many_arguments)]
fn single_phase(
    root: &Path,
    dxs: &[f64],
    threads: &[usize],
    integrators: &[IntegratorArg],
    schemes: &[Scheme],
    end: Option<f64>,
    table: &mut String,
    json: &mut Vec<serde_json::Value>,
) -> Result<()> {
    let _ = writeln!(
        table,
        "| dx (m) | scheme | integrator | threads | fluid | boundary | steps | force evals | wall (s) | wall per simulated s (s) | particle-steps/s | fluid-particle-steps/s | bytes/particle | peak RSS (MiB) | machine busy, steal |"
    );
    let _ = writeln!(
        table,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let runs = dxs.iter().flat_map(|d| {
        schemes
            .iter()
            .flat_map(move |s| integrators.iter().map(move |i| (d, s, i)))
    });
    for (&dx, &scheme, &integ) in runs {
        let integ = integ.integrator();
        let scheme_name = ron::to_string(&scheme)?;
        let mut sets = vec![
            format!("fluid.dx={dx}"),
            integ.set(),
            format!("scheme={scheme_name}"),
        ];
        if let Some(e) = end.or_else(|| fine_end(dx)) {
            sets.push(format!("time.end={e}"));
        }
        let case = load(root, "bench-dambreak", &sets)?;
        for &th in threads {
            let tag = match scheme {
                Scheme::Paper2018 => format!("dx{dx}-{}-t{th}", integ.name()),
                _ => format!("dx{dx}-{scheme_name}-{}-t{th}", integ.name()),
            };
            let (s, load) = bench_run(root, &tag, &case, th)?;
            let line = format!(
                "| {dx} | {scheme_name} | {} | {th} | {} | {} | {} | {} | {:.2} | {:.0} | {:.3e} | {:.3e} | {:.0} | {:.0} | {} |",
                integ.name(),
                s.fluid_particles,
                s.boundary_particles,
                s.steps,
                s.force_evaluations,
                s.wall_time_s,
                s.wall_time_s / s.simulated_time_s,
                s.particle_steps_per_s,
                s.fluid_particle_steps_per_s,
                s.bytes_per_particle,
                s.peak_memory_bytes.unwrap_or(0) as f64 / 1048576.0,
                Load::cell(load)
            );
            row(table, &line);
            let mut v = serde_json::to_value(&s)?;
            v["scheme"] = scheme_name.clone().into();
            json.push(v);
        }
    }
    Ok(())
}

/// Below dx = 0.005 m the column runs the same number of steps as at 0.005 m (its Δt falls
/// with dx): 0.05 s · dx / 0.005 m, so that the 320 k and 10⁶ particle rows take minutes, not
/// an hour.
fn fine_end(dx: f64) -> Option<f64> {
    (dx < 0.005).then(|| 0.05 * dx / 0.005)
}

/// The boom case users run (`oil-beach-boom-0`, two phases, laminar viscosity, surface
/// tension, a paddle and a boom) at dx = 0.05 m to `end` s, for each integrator and thread
/// count: the wall time per simulated second, and what the README's 10 s case would take.
fn boom(
    root: &Path,
    threads: &[usize],
    integrators: &[IntegratorArg],
    end: f64,
    table: &mut String,
    json: &mut Vec<serde_json::Value>,
) -> Result<()> {
    let _ = writeln!(
        table,
        "\n| boom case, dx = 0.05, to t = {end} s | threads | fluid | boundary | steps | force evals | wall (s) | wall per simulated s (s) | 10 s of it (min) | fluid-particle-steps/s | machine busy, steal |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for &integ in integrators {
        let integ = integ.integrator();
        let sets = vec![
            "fluid.dx=0.05".to_string(),
            integ.set(),
            format!("time.end={end}"),
        ];
        let case = load(root, "oil-beach-boom-0", &sets)?;
        for &th in threads {
            let (s, load) = bench_run(root, &format!("boom-{}-t{th}", integ.name()), &case, th)?;
            let per_s = s.wall_time_s / s.simulated_time_s;
            let line = format!(
                "| oil-beach-boom-0, {} | {th} | {} | {} | {} | {} | {:.2} | {:.1} | {:.1} | {:.3e} | {} |",
                integ.name(),
                s.fluid_particles,
                s.boundary_particles,
                s.steps,
                s.force_evaluations,
                s.wall_time_s,
                per_s,
                10.0 * per_s / 60.0,
                s.fluid_particle_steps_per_s,
                Load::cell(load)
            );
            row(table, &line);
            json.push(serde_json::to_value(&s)?);
        }
    }
    Ok(())
}

/// Two-phase: the Hysing bubble (both phases, laminar viscosity, interface term, surface
/// tension) at dx = 0.01 m, against the single-phase Paper2018 predictor–corrector row at the
/// same thread count.
fn two_phase(
    root: &Path,
    threads: &[usize],
    end: Option<f64>,
    table: &mut String,
    json: &mut Vec<serde_json::Value>,
) -> Result<()> {
    let mut sets = vec![
        "fluid.dx=0.01".to_string(),
        "time.end=0.01".to_string(),
        "output.diagnostics_interval=0.01".to_string(),
        "output.phases=[]".to_string(),
    ];
    if let Some(e) = end {
        sets[1] = format!("time.end={e}");
    }
    let hy = load(root, "hysing-bubble", &sets)?;
    let _ = writeln!(
        table,
        "\n| two-phase case | threads | particles | steps | wall (s) | particle-steps/s | cost per particle-step vs single-phase dx = 0.01 |\n|---|---|---|---|---|---|---|"
    );
    for &th in threads {
        let (s, _) = bench_run(root, &format!("hysing-t{th}"), &hy, th)?;
        let single = json.iter().find(|v| {
            v["threads"].as_u64() == Some(th as u64)
                && v["scheme"] == "Paper2018"
                && v["fluid_particles"].as_u64() == Some(20000)
                && v["force_evaluations"].as_u64() == v["steps"].as_u64().map(|n| 2 * n)
        });
        let ratio = single
            .and_then(|v| v["particle_steps_per_s"].as_f64())
            .map(|p1| format!("{:.2} ×", p1 / s.particle_steps_per_s))
            .unwrap_or_else(|| "n/a (no dx = 0.01 single-phase row)".into());
        let line = format!(
            "| hysing-bubble, dx = 0.01 | {th} | {} | {} | {:.2} | {:.3e} | {ratio} |",
            s.particles, s.steps, s.wall_time_s, s.particle_steps_per_s
        );
        row(table, &line);
        json.push(serde_json::to_value(&s)?);
    }
    Ok(())
}

/// Runs the benchmark and writes target/bench/results.md and results.json.
pub fn run(
    dxs: &[f64],
    threads: &[usize],
    integrators: &[IntegratorArg],
    schemes: &[Scheme],
    end: Option<f64>,
    boom_end: f64,
) -> Result<bool> {
    let root = crate::validate::root();
    let mut table = String::new();
    let mut json = Vec::new();
    single_phase(
        &root,
        dxs,
        threads,
        integrators,
        schemes,
        end,
        &mut table,
        &mut json,
    )?;
    two_phase(&root, threads, end, &mut table, &mut json)?;
    if boom_end > 0.0 {
        boom(&root, threads, integrators, boom_end, &mut table, &mut json)?;
    }
    let dir = root.join("target").join("bench");
    write_atomic_string(dir.join("results.md"), &table)?;
    write_atomic_string(
        dir.join("results.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    println!("\n{table}\nwritten to {}", dir.join("results.md").display());
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_is_the_share_of_all_cores_time() {
        // 50 ticks busy, 40 idle, 10 stolen between the two readings
        let l = Load::between(Some((100, 200, 5)), Some((150, 240, 15))).unwrap();
        assert!((l.busy - 50.0).abs() < 1e-12 && (l.steal - 10.0).abs() < 1e-12);
        assert_eq!(Load::cell(Some(l)), "50 %, 10 %");
        assert!(Load::between(None, Some((1, 1, 1))).is_none());
        assert!(Load::between(Some((1, 1, 1)), Some((1, 1, 1))).is_none());
        assert_eq!(Load::cell(None), "n/a");
        if std::path::Path::new("/proc/stat").exists() {
            let (b, i, _) = cpu_times().expect("/proc/stat reads");
            assert!(b + i > 0);
        }
    }
}
