//! Running a case: the time loop with its outputs (VTU + PVD, CSV diagnostics and probes,
//! `summary.json`, checkpoints) and the progress bar.

use super::build::{build, Built};
use super::checkpoint::{self, Checkpoint};
use super::gauges::{
    body_header, body_row, gauge_header, gauge_row, oil_header, oil_profile, oil_row, OilRoutes,
};
use super::phase_diagnostics;
use super::probes::ProbeIndex;
use crate::case::Case;
use crate::output::csv::CsvTable;
use crate::output::summary::{peak_memory_bytes, Summary};
use crate::output::vtu::{write_vtu, Frame, Pvd};
use crate::plot::{line_plot, Series, Style};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sph_kernels::{with_kernel, Kernel};
use sph_physics::{fixed_chunk_sum, Kind, Particles, Solver};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Number of threads (default: all cores).
    pub threads: Option<usize>,
    /// No progress bar.
    pub quiet: bool,
    /// Continue from `out_dir/checkpoint.bin` if present.
    pub restart: bool,
    /// Write VTU snapshots (at `output.vtu_interval`).
    pub write_vtu: bool,
}

impl RunOptions {
    /// Options writing into `out_dir`, all threads, with progress bar and VTU output.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            threads: None,
            quiet: false,
            restart: false,
            write_vtu: true,
        }
    }
}

/// The state handed to an observer at every diagnostics sample.
pub struct Sample<'a> {
    /// Simulated time (s).
    pub t: f64,
    /// Steps so far.
    pub step: u64,
    /// The particles (in cell order).
    pub particles: &'a Particles,
    /// The built case (parameters, walls, origin).
    pub built: &'a Built,
}

/// What a run produced.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// Run summary (also `summary.json`).
    pub summary: Summary,
    /// Diagnostics time series (also `diagnostics.csv`).
    pub diagnostics: CsvTable,
    /// Probe time series (also `probes.csv`).
    pub probes: CsvTable,
    /// Free-surface and run-up gauges (also `gauges.csv`).
    pub gauges: CsvTable,
    /// Moving bodies: displacement, velocity, force (also `bodies.csv`).
    pub bodies: CsvTable,
    /// Oil at the gates and booms (also `oil.csv`).
    pub oil: CsvTable,
    /// Per-phase statistics of the phases in `output.phases` (name, table; also
    /// `phase_<name>.csv`).
    pub phases: Vec<(String, CsvTable)>,
    /// The output folder.
    pub out_dir: PathBuf,
}

/// The files of a run's time-series tables, in the order of [`RunReport`]'s fields
/// (diagnostics, probes, gauges, bodies, oil): written by the run, read by [`RunReport::read`].
const TABLE_FILES: [&str; 5] = [
    "diagnostics.csv",
    "probes.csv",
    "gauges.csv",
    "bodies.csv",
    "oil.csv",
];

impl RunReport {
    /// The report of a finished run, read back from its output folder `dir` (`summary.json`
    /// and the CSV tables; a table the run did not write is empty), so that a long run can be
    /// analysed again without being run again.
    ///
    /// # Errors
    ///
    /// No `summary.json` in `dir` (the run did not finish: `sph run --restart` continues it),
    /// or a file that cannot be read or parsed.
    pub fn read(dir: &Path) -> Result<RunReport> {
        let summary_path = dir.join("summary.json");
        if !summary_path.exists() {
            bail!(
                "{} has no summary.json: the run there did not finish (`sph run --restart --out {}` continues it from its checkpoint)",
                dir.display(),
                dir.display()
            );
        }
        let text = std::fs::read_to_string(&summary_path)
            .with_context(|| format!("reading {}", summary_path.display()))?;
        let summary: Summary = serde_json::from_str(&text)
            .with_context(|| format!("parsing {}", summary_path.display()))?;
        let table = |name: &str| -> Result<CsvTable> {
            let path = dir.join(name);
            if path.exists() {
                CsvTable::read(&path).with_context(|| format!("reading {}", path.display()))
            } else {
                Ok(CsvTable::default())
            }
        };
        let mut phases = Vec::new();
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if let Some(phase) = name
                .as_deref()
                .and_then(|n| n.strip_prefix("phase_"))
                .and_then(|n| n.strip_suffix(".csv"))
            {
                let t =
                    CsvTable::read(&path).with_context(|| format!("reading {}", path.display()))?;
                phases.push((phase.to_string(), t));
            }
        }
        let [diagnostics, probes, gauges, bodies, oil] = TABLE_FILES.map(table);
        Ok(RunReport {
            summary,
            diagnostics: diagnostics?,
            probes: probes?,
            gauges: gauges?,
            bodies: bodies?,
            oil: oil?,
            phases,
            out_dir: dir.to_path_buf(),
        })
    }
}

/// Runs a validated case. `observer` is called at t = 0 and at every diagnostics sample.
pub fn run(
    case: &Case,
    opts: &RunOptions,
    observer: &mut (dyn FnMut(&Sample) + Send),
) -> Result<RunReport> {
    let threads = opts.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("building the thread pool")?;
    pool.install(
        || with_kernel!(case.fluid.kernel, K => run_with::<K>(case, opts, threads, observer)),
    )
}

struct Schedule {
    next_diag: f64,
    diag_dt: f64,
    next_vtu: f64,
    vtu_dt: f64,
    vtu_index: usize,
}

fn diag_header(case: &Case) -> (Vec<String>, Vec<String>) {
    let d = [
        "t",
        "step",
        "dt",
        "kinetic_energy",
        "max_speed",
        "fluid_outside",
        "min_rho_ratio",
        "max_rho_ratio",
        "min_fluid_pressure",
        "max_fluid_pressure",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut p = vec!["t".to_string()];
    for pr in &case.output.probes {
        for q in ["p", "vx", "vz", "fluid_fraction"] {
            p.push(format!("{}_{}", pr.name, q));
        }
    }
    (d, p)
}

fn run_with<K: Kernel>(
    case: &Case,
    opts: &RunOptions,
    threads: usize,
    observer: &mut (dyn FnMut(&Sample) + Send),
) -> Result<RunReport> {
    let out = &opts.out_dir;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let built = build(case);
    let end = case.time.end;
    let diag_dt = case.output.diagnostics_interval.unwrap_or(end / 200.0);
    let vtu_dt = if opts.write_vtu {
        case.output.vtu_interval.unwrap_or(end / 50.0)
    } else {
        0.0
    };
    let (dh, ph) = diag_header(case);
    let dh_ref: Vec<&str> = dh.iter().map(|s| s.as_str()).collect();
    let ph_ref: Vec<&str> = ph.iter().map(|s| s.as_str()).collect();
    let mut diagnostics = CsvTable::new(&dh_ref);
    let mut probes = CsvTable::new(&ph_ref);
    let gh = gauge_header(case);
    let mut gauges = CsvTable::new(&gh.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let bh = body_header(&built);
    let mut bodies = CsvTable::new(&bh.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let oh = oil_header(case, &built);
    let mut oil = CsvTable::new(&oh.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let mut routes = OilRoutes::new(case, &built, built.particles.len());
    let phase_ids: Vec<(String, u8)> = case
        .output
        .phases
        .iter()
        .map(|n| {
            let k = case
                .fluid
                .phases
                .iter()
                .position(|p| &p.name == n)
                .unwrap_or(0);
            (n.clone(), k as u8)
        })
        .collect();
    let mut phase_tables: Vec<CsvTable> = phase_ids
        .iter()
        .map(|_| CsvTable::new(&phase_diagnostics::CSV_HEADER))
        .collect();
    let mut pvd = Pvd::new();
    let mut solver: Solver<K> =
        Solver::new(built.particles.clone(), built.params.clone(), built.limit);
    let mut sched = Schedule {
        next_diag: 0.0,
        diag_dt,
        next_vtu: 0.0,
        vtu_dt,
        vtu_index: 0,
    };
    let ckpt_path = out.join("checkpoint.bin");
    if opts.restart && ckpt_path.exists() {
        let c = checkpoint::read(&ckpt_path, case)?;
        solver.particles = c.particles;
        solver.time = c.time;
        solver.steps = c.steps;
        solver.force_evaluations = c.force_evaluations;
        solver.last_dt = c.last_dt;
        sched.next_diag = c.next_diag;
        sched.next_vtu = c.next_vtu;
        sched.vtu_index = c.vtu_index;
        diagnostics = c.diagnostics;
        probes = c.probes;
        gauges = c.gauges;
        bodies = c.bodies;
        oil = c.oil;
        if c.oil_routes.routes.len() == routes.routes.len() {
            routes = c.oil_routes;
        }
        if c.phase_tables.len() == phase_tables.len() {
            phase_tables = c.phase_tables;
        }
        for (tt, f) in c.pvd_entries {
            pvd.push(tt, f);
        }
    }
    let ckpt_every = case.output.checkpoint_wall_s.unwrap_or(600.0);

    let bar = if opts.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new((end * 1000.0).ceil() as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} t = {msg} (ETA {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };

    let start = Instant::now();
    let steps0 = solver.steps;
    let mut last_ckpt = Instant::now();
    let mut last_bar = Instant::now();
    let n_total = solver.particles.len();
    let n_fluid = solver.particles.n_fluid();
    loop {
        let t = solver.time;
        let done = t >= end * (1.0 - 1e-12);
        if t >= sched.next_diag - 1e-12 || done {
            let ps = &solver.particles;
            if ps.x.iter().chain(ps.z.iter()).any(|v| !v.is_finite()) {
                bail!(
                    "the simulation diverged at t = {t:.6} s (step {}): non-finite positions",
                    solver.steps
                );
            }
            diagnostics.push(diag_row(&solver, &built));
            // one fluid index per sample, shared by the probes and the gauges
            let o = &case.output;
            let index = (!(o.probes.is_empty() && o.gauges.is_empty() && o.runup.is_empty()))
                .then(|| ProbeIndex::new(&solver.particles));
            probes.push(probe_row(&solver, case, index.as_ref()));
            gauges.push(gauge_row(
                &solver.kernel,
                &solver.particles,
                index.as_ref(),
                case,
                &built,
                t,
            ));
            bodies.push(body_row(&solver.particles, &built, t));
            oil.push(oil_row(&solver.particles, case, &built, t, &mut routes));
            for ((_, k), table) in phase_ids.iter().zip(phase_tables.iter_mut()) {
                let st = phase_diagnostics::phase_stats(
                    &solver.kernel,
                    &solver.particles,
                    *k,
                    case.fluid.dx,
                    t,
                );
                table.push(st.row());
            }
            observer(&Sample {
                t,
                step: solver.steps,
                particles: &solver.particles,
                built: &built,
            });
            while sched.next_diag <= t + 1e-12 {
                sched.next_diag += sched.diag_dt;
            }
        }
        if sched.vtu_dt > 0.0 && (t >= sched.next_vtu - 1e-12 || done) {
            let name = format!("particles_{:05}.vtu", sched.vtu_index);
            write_frame(&out.join("vtu").join(&name), &solver.particles, t)?;
            pvd.push(t, format!("vtu/{name}"));
            pvd.write(&out.join("particles.pvd"))?;
            sched.vtu_index += 1;
            while sched.next_vtu <= t + 1e-12 {
                sched.next_vtu += sched.vtu_dt;
            }
        }
        if done {
            break;
        }
        solver.step(&built.motion);
        if last_bar.elapsed().as_secs_f64() > 0.2 {
            bar.set_position((solver.time * 1000.0) as u64);
            let rate = (solver.steps - steps0) as f64 / start.elapsed().as_secs_f64();
            bar.set_message(format!(
                "{:.4} s of {end} s, step {}, {:.0} steps/s, dt {:.2e} s",
                solver.time, solver.steps, rate, solver.last_dt
            ));
            last_bar = Instant::now();
        }
        if ckpt_every > 0.0 && last_ckpt.elapsed().as_secs_f64() > ckpt_every {
            write_tables(
                out,
                &[&diagnostics, &probes, &gauges, &bodies, &oil],
                &phase_ids,
                &phase_tables,
            )?;
            checkpoint::write(
                &ckpt_path,
                case,
                &Checkpoint {
                    particles: solver.particles.clone(),
                    time: solver.time,
                    steps: solver.steps,
                    force_evaluations: solver.force_evaluations,
                    last_dt: solver.last_dt,
                    next_diag: sched.next_diag,
                    next_vtu: sched.next_vtu,
                    vtu_index: sched.vtu_index,
                    diagnostics: diagnostics.clone(),
                    probes: probes.clone(),
                    gauges: gauges.clone(),
                    bodies: bodies.clone(),
                    oil: oil.clone(),
                    phase_tables: phase_tables.clone(),
                    pvd_entries: pvd.entries().to_vec(),
                    oil_routes: routes.clone(),
                },
            )?;
            last_ckpt = Instant::now();
        }
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let steps = solver.steps - steps0;
    write_tables(
        out,
        &[&diagnostics, &probes, &gauges, &bodies, &oil],
        &phase_ids,
        &phase_tables,
    )?;
    let summary = Summary {
        case: case.name.clone(),
        particles: n_total,
        fluid_particles: n_fluid,
        boundary_particles: n_total - n_fluid,
        steps: solver.steps,
        force_evaluations: solver.force_evaluations,
        threads,
        wall_time_s: wall,
        simulated_time_s: solver.time,
        particle_steps_per_s: if wall > 0.0 {
            n_total as f64 * steps as f64 / wall
        } else {
            0.0
        },
        fluid_particle_steps_per_s: if wall > 0.0 {
            n_fluid as f64 * steps as f64 / wall
        } else {
            0.0
        },
        peak_memory_bytes: peak_memory_bytes(),
        bytes_per_particle: solver.bytes_per_particle(),
        extra: Default::default(),
    };
    summary.write(&out.join("summary.json"))?;
    write_oil_outputs(out, &solver.particles, &built, &oil)?;
    if ckpt_path.exists() {
        // the run finished: its checkpoint is no longer needed
        let _ = std::fs::remove_file(&ckpt_path);
    }
    Ok(RunReport {
        summary,
        diagnostics,
        probes,
        gauges,
        bodies,
        oil,
        phases: phase_ids
            .into_iter()
            .map(|(n, _)| n)
            .zip(phase_tables)
            .collect(),
        out_dir: out.clone(),
    })
}

/// The CSV outputs: `diagnostics.csv`, `probes.csv` always, then `gauges.csv`, `bodies.csv`
/// and `oil.csv` where they have a column besides `t` (in that order in `tables`), and the
/// phase tables.
fn write_tables(
    out: &Path,
    tables: &[&CsvTable; 5],
    phase_ids: &[(String, u8)],
    phase_tables: &[CsvTable],
) -> Result<()> {
    for (k, (table, name)) in tables.iter().zip(TABLE_FILES).enumerate() {
        if k < 2 || table.header().len() > 1 {
            table.write(&out.join(name))?;
        }
    }
    write_phase_tables(out, phase_ids, phase_tables)
}

/// For a case with oil: `oil_profile.csv` (the final oil thickness along x), and the plots
/// `oil.png` (the passing shares against time) and `oil_profile.png`.
fn write_oil_outputs(out: &Path, ps: &Particles, built: &Built, oil: &CsvTable) -> Result<()> {
    let (x0, x1) = built.walls.bbox().map_or((0.0, 1.0), |b| (b.0, b.2));
    let profile = oil_profile(ps, x0, x1, built.params.dx);
    if profile.is_empty() {
        return Ok(());
    }
    let mut table = CsvTable::new(&["x", "thickness", "particles"]);
    for r in &profile {
        table.push(r.to_vec());
    }
    table.write(&out.join("oil_profile.csv"))?;
    let t_end = oil.rows().last().map_or(f64::NAN, |r| r[0]);
    line_plot(
        &out.join("oil_profile.png"),
        &format!("Oil thickness along x at t = {t_end:.2} s"),
        "x (m)",
        "oil thickness (m)",
        &[Series::new(
            "",
            profile.iter().map(|r| (r[0], r[1])).collect(),
            Style::Line,
        )],
    )?;
    let t = oil.column("t").unwrap_or_default();
    let series: Vec<Series> = oil
        .header()
        .iter()
        .filter(|h| h.ends_with("_percent"))
        .filter_map(|h| {
            let v = oil.column(h)?;
            let label = h.trim_end_matches("_percent").replace('_', " ");
            Some(Series::new(
                label,
                t.iter().copied().zip(v).collect(),
                Style::Line,
            ))
        })
        .collect();
    if !series.is_empty() {
        line_plot(
            &out.join("oil.png"),
            "Oil past the gates (share of the oil mass)",
            "t (s)",
            "oil past the gate (%)",
            &series,
        )?;
    }
    Ok(())
}

fn write_phase_tables(out: &Path, ids: &[(String, u8)], tables: &[CsvTable]) -> Result<()> {
    for ((name, _), t) in ids.iter().zip(tables) {
        t.write(&out.join(format!("phase_{name}.csv")))?;
    }
    Ok(())
}

fn diag_row<K: Kernel>(s: &Solver<K>, built: &Built) -> Vec<f64> {
    let ps = &s.particles;
    let n = ps.len();
    let ke = fixed_chunk_sum(n, |i| {
        if ps.kind[i] == Kind::Fluid {
            0.5 * ps.mass[i] * (ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i])
        } else {
            0.0
        }
    });
    let mut vmax = 0.0f64;
    let mut outside = 0usize;
    let mut rmin = f64::INFINITY;
    let mut rmax = 0.0f64;
    let mut pmin = f64::INFINITY;
    let mut pmax = f64::NEG_INFINITY;
    let (x0, z0, x1, z1) = built.walls.bbox().unwrap_or((0.0, 0.0, 0.0, 0.0));
    for i in 0..n {
        if ps.kind[i] != Kind::Fluid {
            continue;
        }
        vmax = vmax.max((ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i]).sqrt());
        if ps.x[i] < x0 || ps.x[i] > x1 || ps.z[i] < z0 || ps.z[i] > z1 + (z1 - z0) {
            outside += 1;
        }
        let r = ps.rho[i] / s.params.phases[ps.phase[i] as usize].eos.rho0;
        rmin = rmin.min(r);
        rmax = rmax.max(r);
        pmin = pmin.min(ps.p[i]);
        pmax = pmax.max(ps.p[i]);
    }
    vec![
        s.time,
        s.steps as f64,
        s.last_dt,
        ke,
        vmax,
        outside as f64,
        if rmin.is_finite() { rmin } else { 1.0 },
        if rmax > 0.0 { rmax } else { 1.0 },
        if pmin.is_finite() { pmin } else { 0.0 },
        if pmax.is_finite() { pmax } else { 0.0 },
    ]
}

fn probe_row<K: Kernel>(s: &Solver<K>, case: &Case, index: Option<&ProbeIndex>) -> Vec<f64> {
    let mut row = vec![s.time];
    let Some(idx) = index.filter(|_| !case.output.probes.is_empty()) else {
        return row;
    };
    for pr in &case.output.probes {
        let v = idx.sample(&s.kernel, &s.particles, pr.x, pr.z);
        row.extend([v.p, v.vx, v.vz, v.fluid_fraction]);
    }
    row
}

fn write_frame(path: &Path, ps: &Particles, t: f64) -> Result<()> {
    let kind: Vec<u8> = ps.kind.iter().map(|&k| k as u8).collect();
    let frame = Frame {
        x: &ps.x,
        z: &ps.z,
        vx: &ps.vx,
        vz: &ps.vz,
        rho: &ps.rho,
        p: &ps.p,
        phase: &ps.phase,
        kind: &kind,
        id: &ps.id,
        body: &ps.body,
    };
    write_vtu(path, &frame, t).with_context(|| format!("writing {}", path.display()))
}
