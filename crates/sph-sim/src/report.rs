//! What a run produced ([`RunReport`]), and reading it back from a finished run's folder.

use crate::error::{io_at, Result, SimError};
use crate::gauges::GateSeries;
use crate::output::csv::CsvTable;
use crate::output::summary::Summary;
use crate::recorders::TABLE_FILES;
use std::path::{Path, PathBuf};

/// What a run produced.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// Run summary (also `summary.json`).
    pub summary: Summary,
    /// Diagnostics time series (also `diagnostics.csv`).
    pub diagnostics: CsvTable,
    /// Probe time series (also `probes.csv`).
    pub probes: CsvTable,
    /// Free-surface and run-up gauges (also `gauges.csv`).
    pub gauges: CsvTable,
    /// Moving bodies: displacement, velocity, force (also `bodies.csv`).
    pub bodies: CsvTable,
    /// Oil at the gates and booms (also `oil.csv`).
    pub oil: CsvTable,
    /// Per-phase statistics of the phases in `output.phases` (name, table; also
    /// `phase_<name>.csv`).
    pub phases: Vec<(String, CsvTable)>,
    /// The output folder.
    pub out_dir: PathBuf,
}

impl RunReport {
    /// The report of a finished run, read back from its output folder `dir` (`summary.json`
    /// and the CSV tables; a table the run did not write is empty), so that a long run can be
    /// analysed again without being run again.
    ///
    /// # Errors
    ///
    /// No `summary.json` in `dir` (the run did not finish: `sph run --restart` continues it),
    /// one that says the run stopped before its end ([`SimError::Stopped`]), or a file that
    /// cannot be read or parsed.
    pub fn read(dir: &Path) -> Result<RunReport> {
        let summary_path = dir.join("summary.json");
        if !summary_path.exists() {
            return Err(SimError::Unfinished {
                dir: dir.to_path_buf(),
            });
        }
        let text =
            std::fs::read_to_string(&summary_path).map_err(io_at("reading", &summary_path))?;
        let summary: Summary = serde_json::from_str(&text).map_err(|source| SimError::Json {
            path: summary_path.clone(),
            source,
        })?;
        if let Some(reason) = &summary.stopped {
            return Err(SimError::Stopped {
                dir: dir.to_path_buf(),
                reason: reason.clone(),
            });
        }
        let table = |name: &str| -> Result<CsvTable> {
            let path = dir.join(name);
            if path.exists() {
                CsvTable::read(&path).map_err(io_at("reading", &path))
            } else {
                Ok(CsvTable::default())
            }
        };
        let mut phases = Vec::new();
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(io_at("reading", dir))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if let Some(phase) = name
                .as_deref()
                .and_then(|n| n.strip_prefix("phase_"))
                .and_then(|n| n.strip_suffix(".csv"))
            {
                let t = CsvTable::read(&path).map_err(io_at("reading", &path))?;
                phases.push((phase.to_string(), t));
            }
        }
        let [diagnostics, probes, gauges, bodies, oil] = TABLE_FILES.map(table);
        Ok(RunReport {
            summary,
            diagnostics: diagnostics?,
            probes: probes?,
            gauges: gauges?,
            bodies: bodies?,
            oil: oil?,
            phases,
            out_dir: dir.to_path_buf(),
        })
    }
}

impl RunReport {
    /// The oil gates' time series (`oil.csv`), typed; empty for a case without oil or gates.
    pub fn gates(&self) -> Vec<GateSeries> {
        GateSeries::all(&self.oil)
    }
}
