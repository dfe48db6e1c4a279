//! Progress of a run as it goes: a [`Progress`] callback receives [`ProgressInfo`] about five
//! times a wall second (`sph run`'s bar is one implementation).

/// What a run reports as it goes, for a progress bar or a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgressInfo {
    /// Simulated time (s).
    pub t: f64,
    /// The end time (s).
    pub end: f64,
    /// Steps so far.
    pub steps: u64,
    /// Steps per wall second since this run (or restart) began.
    pub steps_per_s: f64,
    /// The last Δt (s).
    pub dt: f64,
    /// Fluid particles excluded so far ([`crate::exclusion`]).
    pub excluded: usize,
}

/// Receives a run's progress about five times a wall second, and once at the end.
pub trait Progress {
    /// The run has advanced.
    fn update(&mut self, info: &ProgressInfo);
    /// The run has finished or stopped.
    fn finish(&mut self) {}
}

/// No progress reporting.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn update(&mut self, _: &ProgressInfo) {}
}
