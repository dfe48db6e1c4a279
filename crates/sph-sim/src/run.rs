//! Running a case: the time loop with its outputs (VTU + PVD, the recorders' CSV tables,
//! `summary.json`, checkpoints), progress reported through [`Progress`]; what it returns is a
//! [`RunReport`].

use super::build::{build, Built};
use super::checkpoint::{self, Checkpoint};
use super::gauges::oil_profile;
use super::probes::ProbeIndex;
use super::recorders::{recorders, At, Recorder};
use crate::error::{io_at, Result, SimError};
use crate::exclusion::{Exclusion, EXCLUDED_FILE};
use crate::output::atomic::remove_stale_temporaries;
use crate::output::csv::CsvTable;
use crate::output::summary::{peak_memory_bytes, Summary};
use crate::output::vtu::{write_vtu, Frame, Pvd};
pub use crate::progress::{NoProgress, Progress, ProgressInfo};
pub use crate::report::RunReport;
use sph_case::Case;
use sph_kernels::{with_kernel, Kernel};
use sph_physics::particles::Indexing;
use sph_physics::{Particles, Solver, Stepper, StepperState};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Number of threads (default: all cores).
    pub threads: Option<usize>,
    /// Continue from `out_dir/checkpoint.bin`; the run fails with [`SimError::Checkpoint`]
    /// when there is none, or it cannot be used.
    pub restart: bool,
    /// Write VTU snapshots (at `output.vtu_interval`).
    pub write_vtu: bool,
}

impl RunOptions {
    /// Options writing into `out_dir`, all threads, with VTU output.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            threads: None,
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

/// Runs a validated case. `observer` is called at t = 0 and at every diagnostics sample.
pub fn run(
    case: &Case,
    opts: &RunOptions,
    observer: &mut (dyn FnMut(&Sample) + Send),
) -> Result<RunReport> {
    run_with_progress(case, opts, observer, &mut NoProgress)
}

/// [`run`], reporting progress to `progress`.
pub fn run_with_progress(
    case: &Case,
    opts: &RunOptions,
    observer: &mut (dyn FnMut(&Sample) + Send),
    progress: &mut (dyn Progress + Send),
) -> Result<RunReport> {
    in_pool(opts, |threads| {
        with_kernel!(case.fluid.kernel, K => {
            let built = build(case);
            let solver = Solver::<K>::new(built.particles.clone(), built.params.clone(), built.limit);
            Run::<K, Solver<K>>::new(case, opts, threads, built, solver)?.run(observer, progress)
        })
    })
}

/// Runs `f(threads)` in a thread pool of `opts.threads` threads (default: all cores).
fn in_pool<T: Send>(opts: &RunOptions, f: impl FnOnce(usize) -> Result<T> + Send) -> Result<T> {
    let threads = opts.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(|| f(threads))
}

/// [`run_with_progress`] with another time-stepping backend: `make` builds it from the built
/// case (its particles, parameters and grid limit), and the run loop, its recorders,
/// checkpoints and outputs drive it through [`Stepper`] alone. The recorders interpolate with
/// the case's kernel.
///
/// # Errors
///
/// As [`run`].
pub fn run_with_stepper<S: Stepper + Send>(
    case: &Case,
    opts: &RunOptions,
    make: impl FnOnce(&Built) -> S + Send,
    observer: &mut (dyn FnMut(&Sample) + Send),
    progress: &mut (dyn Progress + Send),
) -> Result<RunReport> {
    in_pool(opts, |threads| {
        with_kernel!(case.fluid.kernel, K => {
            let built = build(case);
            let stepper = make(&built);
            Run::<K, S>::new(case, opts, threads, built, stepper)?.run(observer, progress)
        })
    })
}

/// The output schedule (s), kept in checkpoints.
struct Schedule {
    next_diag: f64,
    diag_dt: f64,
    next_vtu: f64,
    vtu_dt: f64,
    vtu_index: usize,
}

/// One run in progress: the stepper, its recorders and its schedule.
struct Run<'a, K: Kernel, S: Stepper> {
    case: &'a Case,
    opts: &'a RunOptions,
    threads: usize,
    built: Built,
    /// The kernel the recorders interpolate with (the case's, at its h).
    kernel: K,
    solver: S,
    recorders: Vec<Box<dyn Recorder<K>>>,
    /// The fluid particles taken out of the run so far.
    exclusion: Exclusion,
    sched: Schedule,
    pvd: Pvd,
    ckpt_path: PathBuf,
    /// The Δt of the first step of this process, the reference of the Δt floor.
    dt_first: Option<f64>,
}

impl<'a, K: Kernel, S: Stepper> Run<'a, K, S> {
    /// A run of the built case by `solver`; with `--restart` and a checkpoint present, it
    /// takes up the checkpoint's state.
    fn new(
        case: &'a Case,
        opts: &'a RunOptions,
        threads: usize,
        built: Built,
        solver: S,
    ) -> Result<Self> {
        let out = &opts.out_dir;
        std::fs::create_dir_all(out).map_err(io_at("creating", out))?;
        // what a killed run was writing when it died
        remove_stale_temporaries(out);
        remove_stale_temporaries(&out.join("vtu"));
        let end = case.time.end;
        let mut r = Run {
            dt_first: None,
            case,
            opts,
            threads,
            kernel: K::new(built.params.h),
            recorders: recorders(case, &built),
            exclusion: Exclusion::new(case, &built),
            solver,
            sched: Schedule {
                next_diag: 0.0,
                diag_dt: case.output.diagnostics_interval.unwrap_or(end / 200.0),
                next_vtu: 0.0,
                vtu_dt: if opts.write_vtu {
                    case.output.vtu_interval.unwrap_or(end / 50.0)
                } else {
                    0.0
                },
                vtu_index: 0,
            },
            built,
            pvd: Pvd::new(),
            ckpt_path: out.join("checkpoint.bin"),
        };
        if opts.restart {
            if !r.ckpt_path.exists() {
                return Err(SimError::Checkpoint {
                    path: r.ckpt_path.clone(),
                    reason: no_checkpoint_reason(out, case),
                });
            }
            let c = checkpoint::read(&r.ckpt_path, case, &r.built.particles)?;
            r.restore(c)?;
        }
        Ok(r)
    }

    /// Takes up a checkpoint's state; refuses one whose recorders (their files, column names
    /// and extra state's shape) are not this run's.
    fn restore(&mut self, c: Checkpoint) -> Result<()> {
        let refuse = |reason: String| SimError::Checkpoint {
            path: self.ckpt_path.clone(),
            reason,
        };
        let files = |names: Vec<String>| names.join(", ");
        let ours: Vec<String> = self.recorders.iter().map(|r| r.file()).collect();
        let theirs: Vec<String> = c.recorders.iter().map(|s| s.file.clone()).collect();
        if ours != theirs {
            return Err(refuse(format!(
                "holds the tables [{}], this run records [{}]",
                files(theirs),
                files(ours)
            )));
        }
        for (r, state) in self.recorders.iter().zip(&c.recorders) {
            let shape = |extra: &[Vec<u8>]| extra.iter().map(Vec::len).collect::<Vec<_>>();
            if r.table().header() != state.table.header() {
                return Err(refuse(format!(
                    "its {} has the columns {:?}, this run's {:?}",
                    state.file,
                    state.table.header(),
                    r.table().header()
                )));
            }
            let extra = r.extra();
            if shape(&state.extra) != shape(&extra) {
                return Err(refuse(format!(
                    "the state of its {} has the lengths {:?}, this run's {:?}",
                    state.file,
                    shape(&state.extra),
                    shape(&extra)
                )));
            }
        }
        self.solver.restore(c.stepper);
        self.exclusion.restore(c.excluded);
        self.sched.next_diag = c.next_diag;
        self.sched.next_vtu = c.next_vtu;
        self.sched.vtu_index = c.vtu_index;
        for (r, state) in self.recorders.iter_mut().zip(c.recorders) {
            r.restore(state);
        }
        for (t, f) in c.pvd_entries {
            self.pvd.push(t, f);
        }
        Ok(())
    }

    fn checkpoint(&self) -> Checkpoint {
        let s = &self.solver;
        let floating = s.floating();
        Checkpoint {
            stepper: StepperState {
                particles: s.particles().clone(),
                time: s.time(),
                steps: s.steps(),
                force_evaluations: s.force_evaluations(),
                last_dt: s.last_dt(),
                rigid: floating.iter().map(|r| r.state).collect(),
                loads: floating.iter().map(|r| r.load).collect(),
            },
            next_diag: self.sched.next_diag,
            next_vtu: self.sched.next_vtu,
            vtu_index: self.sched.vtu_index,
            recorders: self.recorders.iter().map(|r| r.state()).collect(),
            excluded: self.exclusion.table().clone(),
            pvd_entries: self.pvd.entries().to_vec(),
        }
    }

    /// The time loop: sample, write frames, step; checkpoint every `checkpoint_wall_s`.
    fn run(
        &mut self,
        observer: &mut (dyn FnMut(&Sample) + Send),
        progress: &mut (dyn Progress + Send),
    ) -> Result<RunReport> {
        let end = self.case.time.end;
        let ckpt_every = self.case.output.checkpoint_wall_s.unwrap_or(600.0);
        let start = Instant::now();
        let steps0 = self.solver.steps();
        let acoustic0 = self.solver.acoustic_steps();
        let mut last_ckpt = Instant::now();
        let mut last_report = Instant::now();
        loop {
            let t = self.solver.time();
            let done = t >= end * (1.0 - 1e-12);
            if t >= self.sched.next_diag - 1e-12 || done {
                self.sample(observer)?;
            }
            if self.sched.vtu_dt > 0.0 && (t >= self.sched.next_vtu - 1e-12 || done) {
                self.write_frame()?;
            }
            if done {
                break;
            }
            self.solver.set_horizon(self.next_output(end));
            let dt = self.solver.step(&self.built.motion);
            let dt_first = *self.dt_first.get_or_insert(dt);
            let mut stop = first_non_finite(&self.solver);
            if stop.is_none() {
                let (t, step) = (self.solver.time(), self.solver.steps());
                if let Some(keep) = self.exclusion.scan(self.solver.particles(), t, step) {
                    self.solver.retain(&keep);
                    stop = self.exclusion.over_limit(t, step);
                }
            }
            if let Some(e) = stop.or_else(|| collapsed(&self.solver, dt, dt_first)) {
                // the recorders hold the rows of the last good sample; the summary says why
                // the run stopped (the checkpoint, if any, is the last good state's)
                self.write_tables()?;
                let summary = self.summary(
                    start.elapsed().as_secs_f64(),
                    self.solver.acoustic_steps() - acoustic0,
                    Some(e.to_string()),
                );
                let path = self.opts.out_dir.join("summary.json");
                summary.write(&path).map_err(io_at("writing", &path))?;
                return Err(e);
            }
            if last_report.elapsed().as_secs_f64() > 0.2 {
                let s = &self.solver;
                progress.update(&ProgressInfo {
                    t: s.time(),
                    end,
                    steps: s.steps(),
                    steps_per_s: (s.steps() - steps0) as f64 / start.elapsed().as_secs_f64(),
                    dt: s.last_dt(),
                    excluded: self.exclusion.count(),
                });
                last_report = Instant::now();
            }
            // a multistep integrator checkpoints where its next step needs no earlier level
            if ckpt_every > 0.0
                && last_ckpt.elapsed().as_secs_f64() > ckpt_every
                && self.solver.resumable()
            {
                self.write_tables()?;
                checkpoint::write(&self.ckpt_path, self.case, &self.checkpoint())?;
                last_ckpt = Instant::now();
            }
        }
        progress.finish();
        self.finish(
            start.elapsed().as_secs_f64(),
            self.solver.acoustic_steps() - acoustic0,
        )
    }

    /// The next time something is written: a diagnostics sample, a VTU frame or the end.
    fn next_output(&self, end: f64) -> f64 {
        let vtu = if self.sched.vtu_dt > 0.0 {
            self.sched.next_vtu
        } else {
            f64::INFINITY
        };
        self.sched.next_diag.min(vtu).min(end)
    }

    /// One diagnostics sample: every recorder's row, then the observer.
    fn sample(&mut self, observer: &mut (dyn FnMut(&Sample) + Send)) -> Result<()> {
        let body_loads = self.solver.body_loads();
        let s = &self.solver;
        let t = s.time();
        let ps = s.particles();
        // one fluid index per sample, shared by the probes and the gauges
        let index = self
            .recorders
            .iter()
            .any(|r| r.needs_index())
            .then(|| ProbeIndex::new(ps));
        let floating = s.floating();
        let at = At {
            case: self.case,
            built: &self.built,
            kernel: &self.kernel,
            particles: ps,
            index: index.as_ref(),
            t,
            steps: s.steps(),
            last_dt: s.last_dt(),
            floating: &floating,
            body_loads: &body_loads,
            excluded: self.exclusion.count(),
        };
        for r in &mut self.recorders {
            r.sample(&at);
        }
        observer(&Sample {
            t,
            step: s.steps(),
            particles: ps,
            built: &self.built,
        });
        while self.sched.next_diag <= t + 1e-12 {
            self.sched.next_diag += self.sched.diag_dt;
        }
        Ok(())
    }

    /// `vtu/particles_NNNNN.vtu` of the current state, and `particles.pvd` rewritten.
    fn write_frame(&mut self) -> Result<()> {
        let out = &self.opts.out_dir;
        let t = self.solver.time();
        let name = format!("particles_{:05}.vtu", self.sched.vtu_index);
        write_frame(&out.join("vtu").join(&name), self.solver.particles(), t)?;
        self.pvd.push(t, format!("vtu/{name}"));
        let pvd = out.join("particles.pvd");
        self.pvd.write(&pvd).map_err(io_at("writing", &pvd))?;
        self.sched.vtu_index += 1;
        while self.sched.next_vtu <= t + 1e-12 {
            self.sched.next_vtu += self.sched.vtu_dt;
        }
        Ok(())
    }

    /// Every recorder's file that is written, and `excluded.csv`.
    fn write_tables(&self) -> Result<()> {
        for r in self.recorders.iter().filter(|r| r.written()) {
            let path = self.opts.out_dir.join(r.file());
            r.table().write(&path).map_err(io_at("writing", &path))?;
        }
        let path = self.opts.out_dir.join(EXCLUDED_FILE);
        self.exclusion
            .table()
            .write(&path)
            .map_err(io_at("writing", &path))
    }

    /// The run's `summary.json` after `steps` time steps ([`Stepper::acoustic_steps`]) in
    /// `wall` seconds; `stopped`: why it stopped before its end, if it did.
    fn summary(&self, wall: f64, steps: u64, stopped: Option<String>) -> Summary {
        let s = &self.solver;
        let n_total = s.particles().len();
        let n_fluid = s.particles().n_fluid();
        let excluded = self.exclusion.summary();
        let rate = |n: usize| {
            if wall > 0.0 {
                n as f64 * steps as f64 / wall
            } else {
                0.0
            }
        };
        Summary {
            case: self.case.name.clone(),
            particles: n_total,
            fluid_particles: n_fluid,
            boundary_particles: n_total - n_fluid,
            steps: s.steps(),
            force_evaluations: s.force_evaluations(),
            threads: self.threads,
            wall_time_s: wall,
            simulated_time_s: s.time(),
            particle_steps_per_s: rate(n_total),
            fluid_particle_steps_per_s: rate(n_fluid),
            peak_memory_bytes: peak_memory_bytes(),
            bytes_per_particle: s.bytes_per_particle(),
            excluded,
            stopped,
            extra: Default::default(),
        }
    }

    /// The final tables, `summary.json`, `oil_profile.csv`; the checkpoint is removed.
    fn finish(&mut self, wall: f64, steps: u64) -> Result<RunReport> {
        let out = &self.opts.out_dir;
        self.write_tables()?;
        let summary = self.summary(wall, steps, None);
        let path = out.join("summary.json");
        summary.write(&path).map_err(io_at("writing", &path))?;
        let s = &self.solver;
        write_oil_profile(out, s.particles(), &self.built)?;
        if self.ckpt_path.exists() {
            // the run finished: its checkpoint is no longer needed
            let _ = std::fs::remove_file(&self.ckpt_path);
        }
        let mut tables = self.recorders.iter().map(|r| r.table().clone());
        let mut next = || tables.next().unwrap_or_default();
        let [diagnostics, probes, gauges, bodies, oil] = [(); 5].map(|_| next());
        let phases = self
            .case
            .output
            .phases
            .iter()
            .map(|n| (n.clone(), next()))
            .collect();
        Ok(RunReport {
            summary,
            diagnostics,
            probes,
            gauges,
            bodies,
            oil,
            phases,
            out_dir: out.clone(),
        })
    }
}

/// Why `--restart` has nothing to continue in `out`: the run there finished (and removed its
/// checkpoint), or never wrote one.
fn no_checkpoint_reason(out: &Path, case: &Case) -> String {
    let stopped = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Summary>(&t).ok())
        .and_then(|s| s.stopped);
    if let Some(reason) = stopped {
        format!(
            "no checkpoint to continue from: the run in {} stopped before its end, before its \
             first checkpoint ({reason}); run without --restart to run it again",
            out.display()
        )
    } else if out.join("summary.json").is_file() {
        format!(
            "no checkpoint to continue from: the run in {} finished (its summary.json is there, \
             and a finished run removes its checkpoint); run without --restart to run it again",
            out.display()
        )
    } else {
        let every = case.output.checkpoint_wall_s.unwrap_or(600.0);
        format!(
            "no checkpoint to continue from: no run was started in {}, or it stopped before its \
             first checkpoint (one is written every output.checkpoint_wall_s = {every} s of wall \
             time); run without --restart to start from t = 0",
            out.display()
        )
    }
}

/// The error that stops the run when `dt` fell below a thousandth of the first step's
/// `dt_first` (a blow-up: no physical flow of a valid case slows its step a thousandfold),
/// naming the fastest particle.
fn collapsed<S: Stepper>(s: &S, dt: f64, dt_first: f64) -> Option<SimError> {
    let floor = 1e-3 * dt_first;
    if dt >= floor {
        return None;
    }
    let ps = s.particles();
    let speed = |i: usize| ps.vx[i].hypot(ps.vz[i]);
    let i = (0..ps.len()).max_by(|&a, &b| speed(a).total_cmp(&speed(b)))?;
    Some(SimError::TimeStepCollapsed {
        t: s.time(),
        step: s.steps(),
        dt,
        floor,
        id: ps.id[i],
        phase: ps.phase[i],
        fluid: ps.kind[i] == sph_physics::Kind::Fluid,
        x: ps.x[i],
        z: ps.z[i],
        speed: speed(i),
    })
}

pub use crate::exclusion::DENSITY_BAND;

/// The first particle (in array order) whose position, velocity, density or pressure is not
/// finite, as the error that stops the run.
fn first_non_finite<S: Stepper>(s: &S) -> Option<SimError> {
    let ps = s.particles();
    // One branch-free pass first: (x + z + vx + vz + ρ + p)·0 is NaN exactly when one of
    // them is not finite (an infinity times zero is NaN; a finite sum times zero is 0).
    let any_bad =
        ps.x.iter()
            .zip(&ps.z)
            .zip(ps.vx.iter().zip(&ps.vz))
            .zip(ps.rho.iter().zip(&ps.p))
            .fold(false, |bad, (((x, z), (vx, vz)), (rho, p))| {
                bad | ((x + z + vx + vz + rho + p) * 0.0).is_nan()
            });
    if !any_bad {
        return None;
    }
    let (i, (quantity, value)) =
        (0..ps.len()).find_map(|i| ps.first_non_finite(i).map(|q| (i, q)))?;
    Some(SimError::Diverged {
        t: s.time(),
        step: s.steps(),
        id: ps.id[i],
        phase: ps.phase[i],
        fluid: ps.kind[i] == sph_physics::Kind::Fluid,
        x: ps.x[i],
        z: ps.z[i],
        quantity,
        value,
    })
}

/// For a case with oil: `oil_profile.csv`, the final oil thickness along x.
fn write_oil_profile(out: &Path, ps: &Particles, built: &Built) -> Result<()> {
    let (x0, x1) = built.walls.bbox().map_or((0.0, 1.0), |b| (b.0, b.2));
    let profile = oil_profile(ps, x0, x1, built.params.dx);
    if profile.is_empty() {
        return Ok(());
    }
    let mut table = CsvTable::new(&["x", "thickness", "particles"]);
    for r in &profile {
        table.push(r.to_vec());
    }
    let path = out.join("oil_profile.csv");
    table.write(&path).map_err(io_at("writing", &path))?;
    Ok(())
}

/// The frame's fixed arrays (points, velocity, density, pressure, phase, kind, id, body)
/// have their VTU names; every other position-indexed array of [`Particles::ARRAYS`] follows
/// under its field name.
const VTU_FIXED: [&str; 10] = [
    "x", "z", "vx", "vz", "rho", "p", "phase", "kind", "id", "body",
];

fn write_frame(path: &Path, ps: &Particles, t: f64) -> Result<()> {
    let kind: Vec<u8> = ps.kind.iter().map(|&k| k as u8).collect();
    let mut extra = Vec::new();
    ps.for_each_array(|name, indexing, array| {
        if indexing == Indexing::Position && !VTU_FIXED.contains(&name) {
            extra.push((name, array));
        }
    });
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
        extra: &extra,
    };
    write_vtu(path, &frame, t).map_err(io_at("writing", path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::build;
    use sph_case::parse_case_str;
    use sph_kernels::WendlandC2;
    use sph_physics::Kind;

    const TANK: &str = r#"Case(
        name: "guards",
        fluid: (
            dx: 0.05,
            phases: [(name: "water", rho0: 1000.0)],
            blocks: [Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.5, z1: 0.3)],
        ),
        geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 0.5, height: 0.5)]),
        time: (end: 0.01),
    )"#;

    /// A still tank's solver and its parameters; `edit` changes its particles first.
    fn tank(edit: impl FnOnce(&mut Particles)) -> (Solver<WendlandC2>, sph_physics::Params) {
        let case = parse_case_str(TANK, Path::new("guards.ron")).unwrap_or_else(|e| panic!("{e}"));
        let built = build(&case);
        let mut ps = built.particles.clone();
        edit(&mut ps);
        let params = built.params.clone();
        (Solver::new(ps, params.clone(), built.limit), params)
    }

    /// Runs the tank with `edit` applied to its particles first, `exclusion.max_share` at
    /// `share`, into a fresh folder.
    fn run_edited(
        share: f64,
        edit: impl Fn(&mut Particles) + Send + Sync,
        dir: &str,
    ) -> (Result<RunReport>, PathBuf) {
        let mut case =
            parse_case_str(TANK, Path::new("guards.ron")).unwrap_or_else(|e| panic!("{e}"));
        case.exclusion.max_share = share;
        let out = std::env::temp_dir().join(format!("boomsph-run-{dir}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let mut opts = RunOptions::new(&out);
        opts.threads = Some(1);
        opts.write_vtu = false;
        let r = run_with_stepper(
            &case,
            &opts,
            |b| {
                let mut ps = b.particles.clone();
                edit(&mut ps);
                Solver::<WendlandC2>::new(ps, b.params.clone(), b.limit)
            },
            &mut |_| {},
            &mut NoProgress,
        );
        (r, out)
    }

    /// The ids of `ps`'s last fluid particle and its first.
    fn two_fluid_ids(ps: &Particles) -> (usize, usize) {
        let first = (0..ps.len()).find(|&i| ps.kind[i] == Kind::Fluid).unwrap();
        let last = (0..ps.len()).rfind(|&i| ps.kind[i] == Kind::Fluid).unwrap();
        (first, last)
    }

    #[test]
    fn fluid_out_of_the_band_or_the_domain_is_excluded_and_the_run_goes_on() {
        let edit = |ps: &mut Particles| {
            let (a, b) = two_fluid_ids(ps);
            ps.rho[a] *= 1.35;
            ps.z[b] = -3.0;
            // a boundary particle's density is not the exclusion's business
            let w = (0..ps.len()).find(|&i| ps.kind[i] != Kind::Fluid).unwrap();
            ps.rho[w] *= 1.5;
        };
        let (r, out) = run_edited(0.05, edit, "excluded");
        let r = r.unwrap_or_else(|e| panic!("{e}"));
        let built = build(&parse_case_str(TANK, Path::new("g.ron")).unwrap());
        let mut ps = built.particles.clone();
        edit(&mut ps);
        let (a, b) = two_fluid_ids(&ps);
        let table = crate::output::CsvTable::read(&out.join(EXCLUDED_FILE)).unwrap();
        let ids = table.column("id").unwrap();
        let causes = table.column("cause").unwrap();
        assert_eq!(ids.len(), 2, "{:?}", table.rows());
        assert_eq!(table.column("step").unwrap(), [1.0, 1.0]);
        for (id, cause) in [(ps.id[a], 2.0), (ps.id[b], 1.0)] {
            let k = ids
                .iter()
                .position(|&v| v == f64::from(id))
                .expect("listed");
            assert_eq!(causes[k], cause);
        }
        assert_eq!(r.summary.fluid_particles, built.particles.n_fluid() - 2);
        assert_eq!(r.summary.excluded.particles, 2);
        assert_eq!(r.summary.excluded.phases[0].density, 1);
        assert_eq!(r.summary.excluded.phases[0].left_domain, 1);
        let outside = r.diagnostics.column("excluded").unwrap();
        assert_eq!((outside[0], *outside.last().unwrap()), (0.0, 2.0));
        let _ = std::fs::remove_dir_all(&out);
    }

    #[test]
    fn more_excluded_than_the_share_stops_the_run_with_the_tables_written() {
        let (r, out) = run_edited(
            0.0,
            |ps: &mut Particles| {
                let (a, _) = two_fluid_ids(ps);
                ps.rho[a] *= 0.6;
            },
            "too-many",
        );
        match r {
            Err(SimError::TooManyExcluded {
                count: 1, step: 1, ..
            }) => {}
            other => panic!("{other:?}"),
        }
        assert!(out.join(EXCLUDED_FILE).is_file());
        assert!(out.join("diagnostics.csv").is_file());
        // summary.json says why it stopped, and a stopped run does not read as finished
        match RunReport::read(&out) {
            Err(SimError::Stopped { reason, .. }) => {
                assert!(reason.contains("were excluded"), "{reason}")
            }
            other => panic!("{:?}", other.map(|r| r.summary)),
        }
        let _ = std::fs::remove_dir_all(&out);
    }

    #[test]
    fn a_time_step_a_thousandth_of_the_first_stops_the_run_naming_the_fastest_particle() {
        let mut fast = 0u32;
        let (s, _) = tank(|ps| {
            let k = (0..ps.len()).find(|&i| ps.kind[i] == Kind::Fluid).unwrap();
            ps.vx[k] = 300.0;
            fast = ps.id[k];
        });
        assert!(collapsed(&s, 1e-3 * 1e-4, 1e-4).is_none());
        match collapsed(&s, 0.99e-3 * 1e-4, 1e-4) {
            Some(SimError::TimeStepCollapsed { id, speed, .. }) => {
                assert_eq!(id, fast);
                assert_eq!(speed, 300.0);
            }
            e => panic!("{e:?}"),
        }
    }
}
