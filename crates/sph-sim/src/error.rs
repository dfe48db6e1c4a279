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
    /// A checkpoint that cannot be used: not a checkpoint, truncated, or written for another
    /// case.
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
    /// The state became non-finite.
    #[error("the simulation diverged at t = {t:.6} s (step {step}): non-finite positions")]
    Diverged {
        /// Simulated time of the sample that found it (s).
        t: f64,
        /// Steps done.
        step: u64,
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
