//! Project tasks: `cargo xtask validate [CASE…] [--full]` runs the validation cases against their
//! references; `cargo xtask converge CASE` runs one at several resolutions and measures the
//! order of convergence of its metrics (docs/validation.md); `cargo xtask bench` measures
//! throughput (docs/performance.md).

#![forbid(unsafe_code)]

mod bench;
mod converge;
mod fit;
mod validate;

use clap::{Parser, Subcommand};
use sph_cli::integrator::IntegratorArg;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "xtask", about = "boomsph project tasks")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run validation cases, write `target/validation/<case>/report.md` with plots, check the
    /// metrics against snapshots and physical bounds.
    Validate {
        /// Cases to run (default: all).
        cases: Vec<String>,
        /// Run at the resolution of the case file (docs/validation.md) instead of the coarse
        /// CI resolution.
        #[arg(long)]
        full: bool,
        /// Threads per case (default: all cores, or 1 when cases run side by side).
        #[arg(long)]
        threads: Option<usize>,
        /// Cases run side by side (default: the cores, at most 2, unless --threads is given).
        #[arg(long)]
        jobs: Option<usize>,
        /// Override a case field by its dotted name after the coarsening, as `sph run --set`
        /// (repeatable), e.g. --set fluid.viscosity.alpha=0.0065.
        #[arg(long = "set", value_name = "FIELD=VALUE")]
        sets: Vec<String>,
        /// Analyse the finished run in this output folder (of `sph run` or an earlier
        /// validation) instead of running the case again: for one named single-run case (the
        /// wave cases). The case (with --full and --set) must be the one that was run.
        #[arg(long, value_name = "DIR")]
        reuse: Option<std::path::PathBuf>,
        /// List the cases and exit.
        #[arg(long)]
        list: bool,
        /// Run every case with this scheme (`Paper2018` or `DeltaPlusSph`; default: the case
        /// file's). A scheme other than the paper's has its own snapshots
        /// (`<case>-coarse-deltaplussph.snap`) and report folder.
        #[arg(long, value_parser = parse_scheme)]
        scheme: Option<sph_case::Scheme>,
    },
    /// Convergence study of one validation case: runs it at dx_k = dx_0 / R^k, k = 0 … N − 1,
    /// into `target/validation/converge/<case>/dx-<dx>/` (a level already stored there is not
    /// run again), and writes every metric's error, the observed orders of convergence and a
    /// log–log plot to `convergence.md` and `convergence.png` there. Checks nothing.
    Converge {
        /// The validation case (`cargo xtask validate --list`).
        case: String,
        /// Number of resolutions.
        #[arg(long, default_value_t = 3)]
        levels: usize,
        /// Ratio of successive spacings: a number > 1, or sqrt2.
        #[arg(long, default_value = "2", value_parser = converge::parse_ratio)]
        ratio: f64,
        /// The coarsest level's spacing: the coarse CI spacing or the case file's (the
        /// runner's coarse or --full choices, at every level).
        #[arg(long, value_enum, default_value_t = converge::Base::Coarse)]
        from: converge::Base,
        /// Threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Override a case field by its dotted name at every level, after the spacing, as
        /// `validate --set` (repeatable; not fluid.dx).
        #[arg(long = "set", value_name = "FIELD=VALUE")]
        sets: Vec<String>,
        /// Run every level again, also those already stored.
        #[arg(long)]
        fresh: bool,
        /// Run every level with this scheme (`Paper2018` or `DeltaPlusSph`; default: the case
        /// file's). A scheme other than the paper's has its own study folder
        /// (`converge/<case>-<scheme>/`).
        #[arg(long, value_parser = parse_scheme)]
        scheme: Option<sph_case::Scheme>,
    },
    /// Throughput benchmark on cases/bench-dambreak.ron.
    Bench {
        /// Particle spacings (m). Below 0.005 m a run simulates 0.05 s · dx/0.005 m (the same
        /// number of steps as at 0.005 m), unless --end is given.
        #[arg(long, value_delimiter = ',', default_values_t = vec![0.02, 0.01, 0.005, 0.0025])]
        dx: Vec<f64>,
        /// Thread counts.
        #[arg(long, value_delimiter = ',', default_values_t = vec![1, 2])]
        threads: Vec<usize>,
        /// Integrators to time.
        #[arg(long, value_enum, value_delimiter = ',', default_values_t = vec![IntegratorArg::PredictorCorrector, IntegratorArg::Verlet])]
        integrators: Vec<IntegratorArg>,
        /// Schemes of the single-phase column (`Paper2018`, `DeltaPlusSph`), each with every
        /// integrator: the cost of a scheme per particle-step, side by side.
        #[arg(long, value_delimiter = ',', value_parser = parse_scheme, default_value = "Paper2018")]
        schemes: Vec<sph_case::Scheme>,
        /// End time override (s).
        #[arg(long)]
        end: Option<f64>,
        /// The boom case's simulated time (s): `cases/oil-beach-boom-0.ron` at dx = 0.05 m
        /// is run to this time with each integrator and thread count, for its wall time per
        /// simulated second; 0 leaves it out.
        #[arg(long, default_value_t = 1.0)]
        boom_end: f64,
    },
}

/// A scheme's name as in a case file.
fn parse_scheme(s: &str) -> Result<sph_case::Scheme, String> {
    ron::from_str(s).map_err(|_| format!("unknown scheme `{s}`: Paper2018 or DeltaPlusSph"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate {
            cases,
            full,
            threads,
            jobs,
            sets,
            reuse,
            list,
            scheme,
        } => {
            if list {
                for c in validate::CASES {
                    println!(
                        "{:<22} {}{}",
                        c.name,
                        c.description,
                        if c.default { "" } else { " (only when named)" }
                    );
                }
                return ExitCode::SUCCESS;
            }
            validate::run(&validate::Request {
                names: cases,
                full,
                threads,
                jobs,
                sets,
                reuse,
                scheme,
            })
        }
        Command::Converge {
            case,
            levels,
            ratio,
            from,
            threads,
            sets,
            fresh,
            scheme,
        } => converge::run(&converge::Request {
            case,
            levels,
            ratio,
            from,
            threads,
            sets,
            fresh,
            scheme,
        }),
        Command::Bench {
            dx,
            threads,
            integrators,
            schemes,
            end,
            boom_end,
        } => bench::run(&dx, &threads, &integrators, &schemes, end, boom_end),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
