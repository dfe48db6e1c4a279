//! The embeddable simulation driver of boomsph: building a case into particles ([`build`](mod@build)),
//! running it ([`run()`](fn@run)) with its point probes ([`probes`]), wave gauges, body forces and oil
//! gates ([`gauges`]), per-phase statistics ([`phase_diagnostics`]), checkpoints
//! ([`checkpoint`]) and the output writers ([`output`]: VTU/PVD, CSV, `summary.json`, all
//! written atomically).
//!
//! It has no command line, progress bar, plotting or font dependency: progress goes to a
//! [`Progress`] callback, so `sph`'s bar is one implementation of it. The case format is
//! re-exported as [`case`].

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod build;
pub mod checkpoint;
pub mod error;
pub mod exclusion;
pub mod gauges;
pub mod noise;
pub mod output;
pub mod phase_diagnostics;
pub mod probes;
pub mod progress;
pub mod recorders;
pub mod report;
pub mod run;

pub use build::{build, Built};
pub use error::SimError;
pub use gauges::GateSeries;
pub use recorders::{At, Recorder, RecorderState};
pub use run::{
    run, run_with_progress, run_with_stepper, NoProgress, Progress, ProgressInfo, RunOptions,
    RunReport, Sample,
};
pub use sph_case as case;
