//! The per-run `summary.json`: problem size, work done, timings and memory use.

use std::io;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic::write_atomic;

/// What a run did and how fast, written as pretty JSON at the end of a run.
#[derive(Serialize, Deserialize, Debug, Clone, Default)]
pub struct Summary {
    /// Name of the case that was run.
    pub case: String,
    /// Total number of particles (fluid and boundary).
    pub particles: usize,
    /// Number of fluid particles.
    pub fluid_particles: usize,
    /// Number of boundary (wall) particles.
    pub boundary_particles: usize,
    /// Number of time steps taken (with dual-criteria time stepping: advective steps).
    pub steps: u64,
    /// Number of force (right-hand side) evaluations, which can exceed `steps` for multi-stage
    /// integrators.
    pub force_evaluations: u64,
    /// Number of worker threads used.
    pub threads: usize,
    /// Wall-clock time of the time loop, in seconds.
    pub wall_time_s: f64,
    /// Simulated (physical) time reached, in seconds.
    pub simulated_time_s: f64,
    /// Throughput: `particles * steps / wall_time_s` (with dual criteria the steps are the
    /// acoustic sub-steps, one per force evaluation).
    pub particle_steps_per_s: f64,
    /// Throughput counting only fluid particles: `fluid_particles * steps / wall_time_s`.
    pub fluid_particle_steps_per_s: f64,
    /// Peak resident memory of the process in bytes (see [`peak_memory_bytes`]), if known.
    pub peak_memory_bytes: Option<u64>,
    /// `peak_memory_bytes / particles`, or 0 if unknown.
    pub bytes_per_particle: f64,
    /// The fluid particles taken out of the run ([`crate::exclusion`]), per phase with their
    /// mass.
    #[serde(default)]
    pub excluded: ExcludedSummary,
    /// Why the run stopped before its end (the error it stopped with: a divergence, too many
    /// particles excluded, a collapsed time step), or `None` for a run that finished. A
    /// stopped run's figures are those at the step that stopped it; its tables end at the
    /// last good sample.
    #[serde(default)]
    pub stopped: Option<String>,
    /// Free-form additional entries (case-specific diagnostics).
    #[serde(default)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

/// Excluded particles of one phase, for `summary.json` ([`crate::exclusion`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseExcluded {
    /// The phase's name.
    pub phase: String,
    /// Particles excluded.
    pub particles: usize,
    /// Of them, those that left the domain.
    pub left_domain: usize,
    /// Of them, those whose density left the band.
    pub density: usize,
    /// Their mass (kg per metre of depth).
    pub mass: f64,
    /// Their share of the phase's mass (0 to 1).
    pub mass_share: f64,
}

/// The excluded particles of a run, for `summary.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExcludedSummary {
    /// Fluid particles excluded, all phases.
    pub particles: usize,
    /// Their share of the fluid particles the case built (0 to 1).
    pub share: f64,
    /// The share that stops a run (`exclusion.max_share`).
    pub max_share: f64,
    /// Per phase (every phase of the case, in its order).
    pub phases: Vec<PhaseExcluded>,
}

impl Summary {
    /// Writes the summary to `path` as pretty-printed JSON (with a trailing newline),
    /// atomically.
    ///
    /// Non-finite floats are written as JSON `null` (JSON has no NaN or infinity).
    ///
    /// # Errors
    ///
    /// Any I/O error (see [`write_atomic`]) or a serialisation error.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, self)?;
            w.write_all(b"\n")
        })
    }
}

/// Peak resident set size ("high water mark") of this process in bytes.
///
/// Read from the `VmHWM` line of `/proc/self/status`; `None` where that is not available
/// (non-Linux systems, restricted `/proc`).
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_vm_hwm(&status)
}

/// Extracts `VmHWM` from the text of `/proc/<pid>/status`, converted to bytes.
fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut parts = line["VmHWM:".len()..].split_whitespace();
    let value: u64 = parts.next()?.parse().ok()?;
    let factor = match parts.next() {
        Some("kB") | Some("KB") | Some("kb") => 1024,
        Some("mB") | Some("MB") => 1024 * 1024,
        Some("B") | None => 1,
        Some(_) => return None,
    };
    value.checked_mul(factor)
}

#[cfg(test)]
mod tests {
    use super::super::atomic::test_dir::TestDir;
    use super::*;

    fn sample() -> Summary {
        let mut extra = serde_json::Map::new();
        extra.insert("max_height_m".into(), serde_json::json!(0.42));
        extra.insert("note".into(), serde_json::json!("ok"));
        Summary {
            case: "dam_break".into(),
            particles: 1200,
            fluid_particles: 1000,
            boundary_particles: 200,
            steps: 500,
            force_evaluations: 1000,
            threads: 2,
            wall_time_s: 1.25,
            simulated_time_s: 0.5,
            particle_steps_per_s: 480000.0,
            fluid_particle_steps_per_s: 400000.0,
            peak_memory_bytes: Some(12_345_678),
            bytes_per_particle: 10288.065,
            excluded: Default::default(),
            stopped: None,
            extra,
        }
    }

    #[test]
    fn write_is_pretty_json_that_reads_back() {
        let dir = TestDir::new("summary");
        let path = dir.path().join("out").join("summary.json");
        let s = sample();
        s.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("{\n  \"case\": \"dam_break\",\n"),
            "{text}"
        );
        assert!(text.ends_with("}\n"));
        let back: Summary = serde_json::from_str(&text).unwrap();
        assert_eq!(back.case, "dam_break");
        assert_eq!(back.particles, 1200);
        assert_eq!(back.force_evaluations, 1000);
        assert_eq!(back.wall_time_s, 1.25);
        assert_eq!(back.peak_memory_bytes, Some(12_345_678));
        assert_eq!(back.extra["max_height_m"], serde_json::json!(0.42));
        assert_eq!(back.extra["note"], "ok");
        // Only the final file is left in the directory.
        assert_eq!(
            std::fs::read_dir(dir.path().join("out")).unwrap().count(),
            1
        );
    }

    #[test]
    fn missing_peak_memory_is_null_and_extra_is_optional() {
        let s = Summary {
            case: "x".into(),
            ..Default::default()
        };
        let v = serde_json::to_value(&s).unwrap();
        assert!(v["peak_memory_bytes"].is_null());
        let mut obj = v.as_object().unwrap().clone();
        obj.remove("extra");
        let back: Summary = serde_json::from_value(serde_json::Value::Object(obj)).unwrap();
        assert!(back.extra.is_empty());
        assert_eq!(back.peak_memory_bytes, None);
    }

    #[test]
    fn parses_vm_hwm() {
        let status = "Name:\tsph\nVmPeak:\t  200000 kB\nVmHWM:\t    1234 kB\nVmRSS:\t 1000 kB\n";
        assert_eq!(parse_vm_hwm(status), Some(1234 * 1024));
        assert_eq!(parse_vm_hwm("Name:\tsph\n"), None);
        assert_eq!(parse_vm_hwm("VmHWM:\tabc kB\n"), None);
    }

    #[test]
    fn peak_memory_on_linux_is_plausible() {
        if cfg!(target_os = "linux") {
            let bytes = peak_memory_bytes().expect("VmHWM should be readable on Linux");
            // A running test binary certainly uses more than 100 kB and less than 1 TB.
            assert!(bytes > 100 * 1024 && bytes < (1 << 40), "{bytes}");
        }
    }
}
