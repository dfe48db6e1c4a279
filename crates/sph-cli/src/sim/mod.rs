//! The simulation driver: building a case ([`build`]), running it ([`run`]), point probes
//! ([`probes`]) and checkpoints ([`checkpoint`]).

pub mod build;
pub mod checkpoint;
pub mod gauges;
pub mod phase_diagnostics;
pub mod probes;
pub mod run;
pub mod waves;

pub use build::{build, Built};
pub use run::{run, RunOptions, RunReport, Sample};
