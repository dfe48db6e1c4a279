//! The size-limit options of `sph check`, `run`, `study` and `sweep`: `--allow-large` and one
//! option per limit (`--max-memory`, `--max-cells`, `--max-steps`, `--max-vtu-frames`,
//! `--max-diagnostics-rows`), turned into the [`Limits`] a case is checked against before
//! anything is built.

use sph_case::{LimitOverrides, Limits};

/// The size-limit options (flattened into each command).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct LimitArgs {
    /// Run a case beyond the size limits (memory over half the machine's RAM, over 10⁸ time
    /// steps, 10⁵ VTU frames, 10⁷ diagnostics rows or 10⁹ cells), which are otherwise refused
    /// before anything is built. A limit also given by its own option below still holds.
    #[arg(long)]
    pub allow_large: bool,
    /// The memory limit, e.g. 8GiB, 500MiB, 2GB or a number of bytes (default: half of this
    /// machine's RAM).
    #[arg(long, value_name = "SIZE", value_parser = parse_bytes)]
    pub max_memory: Option<f64>,
    /// The neighbour-grid cell limit (default 1e9; at most 2³² − 1).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub max_cells: Option<f64>,
    /// The time-step limit (default 1e8).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub max_steps: Option<f64>,
    /// The VTU frame limit (default 1e5).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub max_vtu_frames: Option<f64>,
    /// The diagnostics row limit (default 1e7).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub max_diagnostics_rows: Option<f64>,
}

impl LimitArgs {
    /// The limits these options give.
    pub fn limits(&self) -> Limits {
        Limits::of_command(self.allow_large).with(&LimitOverrides {
            memory_bytes: self.max_memory,
            cells: self.max_cells,
            steps: self.max_steps,
            vtu_frames: self.max_vtu_frames,
            diagnostics_rows: self.max_diagnostics_rows,
        })
    }
}

/// A count: a finite number ≥ 1 (`1e9` and `200000000` alike).
pub fn parse_count(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("expected a number such as 1e9, found `{s}`"))?;
    if v.is_finite() && v >= 1.0 {
        Ok(v)
    } else {
        Err(format!(
            "expected a finite number of at least 1, found `{s}`"
        ))
    }
}

/// A size in bytes: a number with an optional unit, KiB/MiB/GiB/TiB (powers of 1024) or
/// KB/MB/GB/TB (powers of 1000), or B; finite and > 0.
pub fn parse_bytes(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E')
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let factor = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "kib" => 1024.0,
        "mib" => 1024f64.powi(2),
        "gib" => 1024f64.powi(3),
        "tib" => 1024f64.powi(4),
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "tb" => 1e12,
        _ => {
            return Err(format!(
                "expected a size such as 8GiB, 500MiB or 2GB, found the unit `{unit}` in `{s}`"
            ))
        }
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("expected a size such as 8GiB, 500MiB or 2GB, found `{s}`"))?;
    let bytes = v * factor;
    if bytes.is_finite() && bytes > 0.0 {
        Ok(bytes)
    } else {
        Err(format!("expected a finite size above 0, found `{s}`"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_counts_parse_or_are_refused() {
        assert_eq!(parse_bytes("8GiB"), Ok(8.0 * 1024f64.powi(3)));
        assert_eq!(parse_bytes(" 500 MiB "), Ok(500.0 * 1024f64.powi(2)));
        assert_eq!(parse_bytes("2GB"), Ok(2e9));
        assert_eq!(parse_bytes("1e6"), Ok(1e6));
        assert_eq!(parse_bytes("1.5e3kb"), Ok(1.5e6));
        for bad in ["", "0", "-1GiB", "8XB", "GiB", "inf", "NaN", "1e400"] {
            assert!(parse_bytes(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_count("1e9"), Ok(1e9));
        assert_eq!(parse_count("200000000"), Ok(2e8));
        for bad in ["", "0", "0.5", "-3", "inf", "NaN", "lots"] {
            assert!(parse_count(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn options_replace_their_limit_only() {
        let a = LimitArgs {
            max_steps: Some(5.0),
            ..Default::default()
        };
        let l = a.limits();
        let d = Limits::for_this_machine();
        assert_eq!(l.steps, 5.0);
        assert_eq!(
            (l.vtu_frames, l.cells, l.memory_bytes),
            (d.vtu_frames, d.cells, d.memory_bytes)
        );
        let lifted = LimitArgs {
            allow_large: true,
            max_vtu_frames: Some(10.0),
            ..Default::default()
        }
        .limits();
        assert!(lifted.lifted && lifted.steps == f64::MAX && lifted.vtu_frames == 10.0);
    }
}
