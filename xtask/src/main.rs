//! Project tasks: `cargo xtask boom-study` runs the paper's boom study (the README's main
//! job); `cargo xtask validate [CASE…] [--full]` runs the validation cases against their
//! references; `cargo xtask bench` measures throughput (docs/performance.md).

mod bench;
mod study;
mod validate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "xtask", about = "boomsph project tasks")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run validation cases, write target/validation/<case>/report.md with plots, check the
    /// metrics against snapshots and physical bounds.
    Validate {
        /// Cases to run (default: all).
        cases: Vec<String>,
        /// Run at the resolution of the case file (docs/validation.md) instead of the coarse
        /// CI resolution.
        #[arg(long)]
        full: bool,
        /// Threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// List the cases and exit.
        #[arg(long)]
        list: bool,
    },
    /// The boom study: oil on a beach in waves with no boom and a fixed boom at skirt angles
    /// 0°, −30° and +30°, in parallel; prints the share of the oil past x = 12.5 m at t = 10 s
    /// beside the paper's, writes out/boom-study/ (study.md, study.csv, passing.png, and per
    /// case: oil.csv, oil.png, oil_profile.png, render/animation.gif, particles.pvd).
    BoomStudy {
        /// Particle spacing (m); default 0.1 (0.05 with --full).
        #[arg(long)]
        dx: Option<f64>,
        /// Run at the case files' resolution (dx = 0.05 m, docs/validation.md).
        #[arg(long)]
        full: bool,
        /// End time (s); default 10 (the paper's time).
        #[arg(long)]
        end: Option<f64>,
        /// Also run every case with the oil released ±dx/2 off in x (the sampling uncertainty).
        #[arg(long)]
        shifts: bool,
        /// Only these cases (file stems, comma-separated; default all four).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        /// Runs at once (default: as many as cores, at most the number of runs).
        #[arg(long)]
        jobs: Option<usize>,
        /// Threads in all (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder (default out/boom-study/dx<dx>).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Neither VTU files nor pictures.
        #[arg(long)]
        no_vtu: bool,
    },
    /// Throughput benchmark on cases/bench-dambreak.ron.
    Bench {
        /// Particle spacings (m).
        #[arg(long, value_delimiter = ',', default_values_t = vec![0.02, 0.01, 0.005])]
        dx: Vec<f64>,
        /// Thread counts.
        #[arg(long, value_delimiter = ',', default_values_t = vec![1, 2])]
        threads: Vec<usize>,
        /// End time override (s).
        #[arg(long)]
        end: Option<f64>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate {
            cases,
            full,
            threads,
            list,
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
            validate::run(&cases, full, threads)
        }
        Command::Bench { dx, threads, end } => bench::run(&dx, &threads, end),
        Command::BoomStudy {
            dx,
            full,
            end,
            shifts,
            cases,
            jobs,
            threads,
            out,
            no_vtu,
        } => study::main(study::Args {
            dx,
            full,
            end,
            shifts,
            cases,
            jobs,
            threads,
            out,
            no_vtu,
        }),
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
