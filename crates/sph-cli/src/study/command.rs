//! `sph study`: its arguments and what it prints.

use super::{
    load_study_case, read_study_case, run_study, table, write_outputs, StudyOptions, CASES,
};
use crate::integrator::IntegratorArg;
use anyhow::{anyhow, Result};
use std::path::PathBuf;
use std::time::Instant;

/// The particle spacing of `--quick` (m).
pub const QUICK_DX: f64 = 0.1;

/// The command line of `sph study`.
#[derive(clap::Args)]
pub struct Args {
    /// Particle spacing (m); default the case files' 0.05 (0.1 with --quick).
    #[arg(long)]
    pub dx: Option<f64>,
    /// Run at the case files' resolution (dx = 0.05 m, docs/validation.md): the default, kept
    /// so that older command lines still work.
    #[arg(long)]
    pub full: bool,
    /// The quick study: dx = 0.1 m, every case also with the oil released ±dx/2 off in x
    /// (12 runs; the spread is the answer's sampling uncertainty at that resolution).
    #[arg(long)]
    pub quick: bool,
    /// Time integration of every run: `verlet` (one force evaluation a step, half the wall
    /// time; docs/validation.md, "Integrators") or `predictor-corrector` (the paper's, two).
    /// A `--set time.integrator=…` takes precedence.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Verlet)]
    pub integrator: IntegratorArg,
    /// End time (s); default 10 (the paper's time).
    #[arg(long)]
    pub end: Option<f64>,
    /// Also run every case with the oil released ±dx/2 off in x (the sampling uncertainty).
    #[arg(long)]
    pub shifts: bool,
    /// Only these cases (file stems, comma-separated; default all four).
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Runs at once (default: as many as threads, at most the number of runs; side by side the
    /// four dx = 0.05 m runs took 934 s on 2 cores, one at a time on both about 984 s).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Threads in all (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default `out/boom-study/dx<dx>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Neither VTU files nor pictures.
    #[arg(long)]
    pub no_vtu: bool,
    /// Read the four case files from this folder (default: `cases/` of the current folder
    /// when it holds them, else the copies built into `sph`).
    #[arg(long, value_name = "DIR")]
    pub cases_dir: Option<PathBuf>,
    /// The size limits of every run (as `sph run`'s), checked before any run starts.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
    /// Change a field of every run's case, as `sph run --set` (repeatable), e.g.
    /// `--set 'time.integrator=Verlet(euler_every: 40)'`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub sets: Vec<String>,
}

/// Bad input to `sph study` (an unknown case, a case its options make invalid or too large):
/// `sph` exits with status 2.
#[derive(Debug)]
pub struct Refused(pub String);

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Refused {}

/// `sph study`: runs, writes, prints; whether every run succeeded.
pub fn main(a: Args) -> Result<bool> {
    let cases_dir = a.cases_dir.clone().or_else(|| {
        let here = PathBuf::from("cases");
        here.join(format!("{}.ron", CASES[0].name))
            .is_file()
            .then_some(here)
    });
    let dx = match (a.dx, a.quick) {
        (Some(d), _) => d,
        (None, true) => QUICK_DX,
        (None, false) => read_study_case(cases_dir.as_deref(), 0)?.0.fluid.dx,
    };
    // the integrator first, so that the user's own --set of it wins
    let integrator = a.integrator.integrator();
    let sets: Vec<String> = std::iter::once(integrator.set())
        .chain(a.sets.iter().cloned())
        .collect();
    let cases: Vec<usize> = if a.cases.is_empty() {
        (0..CASES.len()).collect()
    } else {
        a.cases
            .iter()
            .map(|n| {
                CASES.iter().position(|c| c.name == n).ok_or_else(|| {
                    anyhow!(Refused(format!(
                        "unknown study case `{n}`; known: {}",
                        CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
                    )))
                })
            })
            .collect::<Result<_>>()?
    };
    let cores = crate::jobs::cores();
    let threads = a.threads.unwrap_or(cores).max(1);
    let shifts = if a.shifts || a.quick {
        vec![0.0, -0.5, 0.5]
    } else {
        vec![0.0]
    };
    let n_runs = cases.len() * shifts.len();
    let out = a.out.unwrap_or_else(|| {
        PathBuf::from("out")
            .join("boom-study")
            .join(format!("dx{dx}"))
    });
    let limits = a.limits.limits();
    // every run's case is checked before any starts: a refused one stops the study at once
    for &k in &cases {
        for &s in &shifts {
            load_study_case(cases_dir.as_deref(), k, dx, s, a.end, &sets, &limits)
                .map_err(|e| anyhow!(Refused(format!("{e:#}"))))?;
        }
    }
    let opts = StudyOptions {
        dx,
        end: a.end,
        shifts,
        cases,
        jobs: a.jobs.unwrap_or(threads).min(n_runs),
        threads,
        cases_dir,
        out: out.clone(),
        vtu: !a.no_vtu,
        render: !a.no_vtu,
        limits,
        sets,
    };
    eprintln!(
        "boom study: {n_runs} runs at dx = {dx} m ({}), {} at once, into {}",
        integrator.name(),
        opts.jobs,
        out.display()
    );
    let t0 = Instant::now();
    let rows = run_study(&opts);
    write_outputs(&out, &rows, dx)?;
    println!();
    print!("{}", table(&rows, dx));
    println!();
    println!(
        "{} runs in {:.0} s. Table: {}  curves: {}",
        rows.len(),
        t0.elapsed().as_secs_f64(),
        out.join("study.md").display(),
        out.join("passing.png").display()
    );
    println!(
        "Per case in {}/<case>/: oil.csv, oil.png (passing share), oil_profile.png (oil along x), render/animation.gif and render/frame_*.png, particles.pvd (ParaView).",
        out.display()
    );
    Ok(rows.iter().all(|(_, r)| r.is_ok()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_integrator_choice_sets_the_case_field_it_names() {
        let (case, _) = read_study_case(None, 0).expect("the built-in study case");
        for (i, want) in [
            (
                IntegratorArg::Verlet,
                sph_case::Integrator::Verlet {
                    euler_every: sph_case::DEFAULT_EULER_EVERY,
                },
            ),
            (
                IntegratorArg::PredictorCorrector,
                sph_case::Integrator::PredictorCorrector,
            ),
            (
                IntegratorArg::DualCriteria,
                sph_case::Integrator::DualCriteria {
                    euler_every: sph_case::DEFAULT_EULER_EVERY,
                    advective_cfl: 0.25,
                },
            ),
        ] {
            let set = i.integrator().set();
            let c = sph_case::apply_overrides(&case, std::slice::from_ref(&set))
                .expect("a valid --set");
            assert_eq!(c.time.integrator, want, "{set}");
        }
    }
}
