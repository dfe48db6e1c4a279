//! The driver's errors: each names the file or folder concerned, and keeps the underlying
//! error as its source (an `anyhow` report at the binary prints the chain as
//! `writing out/x/diagnostics.csv: No space left on device`).

use std::io;
use std::path::{Path, PathBuf};

/// An error of building, running or reading back a run.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A file or folder could not be read, written or created.
    #[error("{action} {}", path.display())]
    Io {
        /// What was being done ("reading", "writing", "creating").
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    /// A JSON file (`summary.json`, a checkpoint's header) that does not parse.
    #[error("parsing {}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A checkpoint that cannot be used: missing (`--restart` with none), unreadable, not a
    /// checkpoint, of another format version, corrupt (its checksum does not match), written
    /// for another case, or holding a state no run of the case could have written.
    #[error("{}: {reason}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// Why it was refused.
        reason: String,
    },
    /// A run's output folder without `summary.json`: the run did not finish.
    #[error(
        "{} has no summary.json: the run there did not finish (`sph run --restart --out {}` continues it from its checkpoint)",
        dir.display(),
        dir.display()
    )]
    Unfinished {
        /// The output folder.
        dir: PathBuf,
    },
    /// A run's output folder whose `summary.json` says that the run stopped before its end.
    #[error("the run in {} stopped before its end: {reason}", dir.display())]
    Stopped {
        /// The output folder.
        dir: PathBuf,
        /// Why (its `summary.json`'s `stopped`).
        reason: String,
    },
    /// A particle's state became non-finite: the run stopped after the step that made it,
    /// with the tables of the last good sample written.
    #[error(
        "the simulation diverged at t = {t:.6} s (step {step}): {quantity} of {} particle {id} (phase {phase}) at (x, z) = ({x:.6}, {z:.6}) m is {value}; the outputs up to the last good sample are written",
        if *fluid { "fluid" } else { "boundary" }
    )]
    Diverged {
        /// Simulated time after the step (s).
        t: f64,
        /// Steps done.
        step: u64,
        /// The particle's id.
        id: u32,
        /// Its phase.
        phase: u8,
        /// Whether it is a fluid particle.
        fluid: bool,
        /// Its position (m; possibly itself non-finite).
        x: f64,
        /// Its position (m).
        z: f64,
        /// The first non-finite quantity: `x`, `z`, `vx`, `vz`, `rho` or `p`.
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// The time step collapsed: Δt fell below a thousandth of the first step's, which only a
    /// blow-up does (a particle far faster than the sound speed, or accelerating without
    /// bound); the run stopped with the tables of the last good sample written.
    #[error(
        "the time step collapsed at t = {t:.6} s (step {step}): dt = {dt:e} s, below {floor:e} s (a thousandth of the first step's); the fastest particle is {} particle {id} (phase {phase}) at (x, z) = ({x:.6}, {z:.6}) m, moving at {speed:e} m/s; the outputs up to the last good sample are written",
        if *fluid { "fluid" } else { "boundary" }
    )]
    TimeStepCollapsed {
        /// Simulated time after the step (s).
        t: f64,
        /// Steps done.
        step: u64,
        /// The step's Δt (s).
        dt: f64,
        /// The floor it fell below (s).
        floor: f64,
        /// The fastest particle's id.
        id: u32,
        /// Its phase.
        phase: u8,
        /// Whether it is a fluid particle.
        fluid: bool,
        /// Its position (m).
        x: f64,
        /// Its position (m).
        z: f64,
        /// Its speed (m/s).
        speed: f64,
    },
    /// More fluid particles were excluded ([`crate::exclusion`]) than the case's
    /// `exclusion.max_share` allows: the fluid leaks through a wall, or the flow is
    /// compressed far beyond weak compressibility; the run stopped with `excluded.csv` and
    /// the tables of the last good sample written.
    #[error(
        "{count} of {fluid} fluid particles ({share:.2} %) were excluded by t = {t:.6} s (step {step}), more than exclusion.max_share = {limit} % allows ({causes}); the last, fluid particle {id} (phase {phase}) at (x, z) = ({x:.6}, {z:.6}) m, {why}; excluded.csv lists them all with their last state, and the outputs up to the last good sample are written"
    )]
    TooManyExcluded {
        /// Simulated time after the step (s).
        t: f64,
        /// Steps done.
        step: u64,
        /// Fluid particles excluded.
        count: usize,
        /// Fluid particles the case built.
        fluid: usize,
        /// `count` over `fluid` (%).
        share: f64,
        /// `exclusion.max_share` (%).
        limit: f64,
        /// How many for each cause, in words.
        causes: String,
        /// The last excluded particle's id.
        id: u32,
        /// Its phase.
        phase: u8,
        /// Its position (m).
        x: f64,
        /// Its position (m).
        z: f64,
        /// Why it was excluded, in words.
        why: String,
    },
    /// The thread pool could not be built.
    #[error("building the thread pool")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
}

/// The driver's result type.
pub type Result<T, E = SimError> = std::result::Result<T, E>;

/// Names the file of an I/O error: `.map_err(io_at("writing", path))`.
pub fn io_at<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(io::Error) -> SimError + 'a {
    move |source| SimError::Io {
        action,
        path: path.to_path_buf(),
        source,
    }
}
