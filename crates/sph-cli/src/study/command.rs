//! `sph study`: its arguments and what it prints.

use super::{
    load_study_case, read_study_case, run_study, table, write_outputs, StudyOptions, CASES,
};
use anyhow::{anyhow, Result};
use std::path::PathBuf;
use std::time::Instant;

/// The command line of `sph study`.
#[derive(clap::Args)]
pub struct Args {
    /// Particle spacing (m); default 0.1 (0.05 with --full).
    #[arg(long)]
    pub dx: Option<f64>,
    /// Run at the case files' resolution (dx = 0.05 m, docs/validation.md).
    #[arg(long)]
    pub full: bool,
    /// End time (s); default 10 (the paper's time).
    #[arg(long)]
    pub end: Option<f64>,
    /// Also run every case with the oil released ±dx/2 off in x (the sampling uncertainty).
    #[arg(long)]
    pub shifts: bool,
    /// Only these cases (file stems, comma-separated; default all four).
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Runs at once (default: as many as cores, at most the number of runs).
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
    let dx = match (a.dx, a.full) {
        (Some(d), _) => d,
        (None, true) => read_study_case(cases_dir.as_deref(), 0)?.0.fluid.dx,
        (None, false) => 0.1,
    };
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
    let shifts = if a.shifts {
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
            load_study_case(cases_dir.as_deref(), k, dx, s, a.end, &a.sets, &limits)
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
        sets: a.sets.clone(),
    };
    eprintln!(
        "boom study: {n_runs} runs at dx = {dx} m, {} at once, into {}",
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
