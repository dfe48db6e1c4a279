//! `output`: the output intervals and the gauges, run-up ranges, probes and oil gates.

use serde::{Deserialize, Serialize};

/// Outputs.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Interval of the CSV diagnostics and probe samples (s); default: end/200.
    #[serde(default)]
    pub diagnostics_interval: Option<f64>,
    /// Interval of VTU particle snapshots (s); default end/50; 0 turns them off.
    #[serde(default)]
    pub vtu_interval: Option<f64>,
    /// Point probes (pressure and velocity).
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// Phases whose statistics (centre of mass, rise velocity, highest point, area, contour
    /// area, perimeter, circularity) are written to `phase_<name>.csv`; default none.
    #[serde(default)]
    pub phases: Vec<String>,
    /// Checkpoint every this many seconds of wall time; default 600; 0 turns it off.
    #[serde(default)]
    pub checkpoint_wall_s: Option<f64>,
    /// Free-surface gauges (written to `gauges.csv` at `diagnostics_interval`); default none.
    #[serde(default)]
    pub gauges: Vec<Gauge>,
    /// Run-up gauges (highest fluid point over an x range, in `gauges.csv`); default none.
    #[serde(default)]
    pub runup: Vec<Runup>,
    /// Oil gates: the share of oil beyond an x, in `oil.csv` (every boom is a gate too);
    /// default none.
    #[serde(default)]
    pub gates: Vec<Gate>,
}

/// An oil gate: the share of the oil (every phase but the first) beyond x.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gate {
    /// Column prefix in `oil.csv`.
    pub name: String,
    /// x (m); for a gate that follows a boom, its x at t = 0.
    pub x: f64,
    /// The name of a boom the gate moves with (a towed boom: oil that has escaped is a fixed
    /// distance behind it); `None`: the gate stays at x.
    #[serde(default)]
    pub follow: Option<String>,
}

/// A free-surface gauge: the elevation above the still-water level of the highest point on
/// the vertical line at x where the kernel-summed fluid fraction Σ V_j W is 0.5.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gauge {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// x (m).
    pub x: f64,
}

/// A run-up gauge: the highest z reached by fluid with x in [x0, x1] (a fluid particle counts
/// if the fluid fraction at its position is at least 0.3, so lone drops are not run-up).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Runup {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// Left end of the range (m).
    pub x0: f64,
    /// Right end of the range (m).
    pub x1: f64,
}

/// A point probe: Shepard-interpolated pressure and velocity of the fluid at (x, z).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Column name in `probes.csv`.
    pub name: String,
    /// x (m).
    pub x: f64,
    /// z (m).
    pub z: f64,
}
