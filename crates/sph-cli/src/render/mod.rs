//! Pictures of a run: one PNG per particle frame and an animated GIF of them (`sph render`).
//!
//! [`render`] reads a run's output folder — `particles.pvd` and the `vtu/*.vtu` files it lists,
//! `oil.csv`, `lines.csv` and `summary.json` when present — and writes `render/frame_NNNNN.png` (numbered
//! 0, 1, 2, … in the order rendered, so `ffmpeg -i frame_%05d.png` works) and
//! `render/animation.gif`. It works on a finished run and on one still running (it renders the
//! frames listed so far).
//!
//! Every frame uses one fixed view: the bounding box of all particles of the first frame plus a
//! small margin, with equal scales on x and z, so the animation does not jump. Particles are
//! drawn as filled squares of 1.25 particle spacings (estimated from the first frame) on a white
//! background: water blue, oil dark amber, further phases other palette colours, fixed walls
//! grey, moving rigid bodies (paddles, booms) dark red, mooring and tow lines (`lines.csv`,
//! the sample nearest the frame's time) as black polylines over them. A band above the view
//! holds the case name, the time and, when `oil.csv` exists, the first gate's passing share at
//! that time (linearly interpolated in time), with a legend on the right.
//!
//! Particles are rasterised straight into an RGB buffer; only the text goes through plotters
//! (with the embedded DejaVu font of [`crate::plot`]). Frames are drawn in parallel with rayon.
//! Every file is written atomically (temporary name in the same folder, synced, renamed).

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};
use rayon::prelude::*;

use crate::plot::register_fonts;
use sph_sim::output::CsvTable;
use sph_sim::GateSeries;

/// Colour of water (phase 0).
const WATER: [u8; 3] = [40, 110, 200];
/// Colour of oil (phase 1).
const OIL: [u8; 3] = [150, 90, 20];
/// Colours of phases 2, 3, … (cycled).
const OTHER_PHASES: [[u8; 3]; 6] = [
    [44, 160, 44],
    [148, 103, 189],
    [227, 119, 194],
    [23, 190, 207],
    [188, 189, 34],
    [255, 127, 14],
];
/// Colour of fixed wall particles (body 0).
const WALL: [u8; 3] = [150, 150, 150];
/// Colour of moving rigid-body particles (body ≥ 1: paddles, booms).
const MOVING: [u8; 3] = [140, 20, 20];
/// Background.
const BACKGROUND: [u8; 3] = [255, 255, 255];

/// Side of a particle's square, in particle spacings.
const SIZE: f64 = 1.25;
/// Smallest and largest accepted image width, in pixels.
const WIDTH_RANGE: (u32, u32) = (200, 8000);
/// Number of frames drawn and kept in memory at once, per rayon thread.
const FRAMES_PER_THREAD: usize = 2;

/// How [`render`] draws a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderOptions {
    /// Image width in pixels (200 to 8000). The height follows from the aspect ratio of the
    /// first frame's bounding box (the view is clamped to between 1/16 and 2 times the width)
    /// plus a text band at the top.
    pub width: u32,
    /// Render every `every`-th frame of `particles.pvd` (1: all), starting with the first.
    pub every: usize,
    /// Also assemble the rendered frames into `render/animation.gif`.
    pub gif: bool,
    /// Display time of each GIF frame, in milliseconds (GIF stores it in hundredths of a
    /// second).
    pub frame_delay_ms: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 1200,
            every: 1,
            gif: true,
            frame_delay_ms: 100,
        }
    }
}

/// What [`render`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderReport {
    /// The PNG frames, in time order.
    pub pngs: Vec<PathBuf>,
    /// The animated GIF, if one was written.
    pub gif: Option<PathBuf>,
    /// Image size `(width, height)` in pixels, the same for every frame.
    pub size: (u32, u32),
}

/// Renders the particle frames of the run in `out_dir` to `out_dir/render/frame_NNNNN.png`
/// and (unless `opts.gif` is false) `out_dir/render/animation.gif`.
///
/// PNGs left in `render/` by an earlier render with more frames (`frame_NNNNN.png` numbered
/// past the new last frame) are removed, so the folder always holds one consistent sequence.
///
/// # Errors
///
/// If `particles.pvd` is missing, unreadable or lists no frame; if a VTU file cannot be read
/// or lacks a point array that is needed (`phase`, `kind`; `body` is optional and taken as 0
/// when absent); if `oil.csv` exists but cannot be read; for invalid options; and for any
/// drawing or I/O error. Each message names the file concerned.
pub fn render(out_dir: &Path, opts: &RenderOptions) -> Result<RenderReport> {
    let frames = frames_to_draw(out_dir, opts)?;
    let case = case_name(out_dir);
    let oil = OilShare::read(&out_dir.join("oil.csv"))?;
    let lines = LineShapes::read(&out_dir.join("lines.csv"))?;
    let first = read_particles(&frames[0].1)?;
    let view = View::new(&first, opts.width, time_decimals(&frames), oil.is_some())?;

    let render_dir = out_dir.join("render");
    fs::create_dir_all(&render_dir)
        .with_context(|| format!("creating {}", render_dir.display()))?;
    let pngs: Vec<PathBuf> = (0..frames.len())
        .map(|i| render_dir.join(format!("frame_{i:05}.png")))
        .collect();
    let gif_path = render_dir.join("animation.gif");

    let mut gif = if opts.gif {
        Some(GifWriter::new(&gif_path, view.size(), opts.frame_delay_ms)?)
    } else {
        None
    };

    let chunk = (FRAMES_PER_THREAD * rayon::current_num_threads()).max(1);
    for start in (0..frames.len()).step_by(chunk) {
        let end = (start + chunk).min(frames.len());
        let buffers: Vec<Result<Vec<u8>>> = (start..end)
            .into_par_iter()
            .map(|i| {
                let (t, vtu) = &frames[i];
                // The first frame is already read.
                let read = if i == 0 {
                    None
                } else {
                    Some(read_particles(vtu)?)
                };
                let particles = read.as_ref().unwrap_or(&first);
                let header = Header {
                    case: &case,
                    t: *t,
                    oil: oil.as_ref().map(|o| (o.gate.as_str(), o.at(*t))),
                    lines: lines.as_ref().map_or(&[], |l| l.at(*t)),
                };
                let rgb = draw_frame(particles, &view, &header)?;
                write_png(&pngs[i], view.size(), &rgb)?;
                Ok(rgb)
            })
            .collect();
        for rgb in buffers {
            let rgb = rgb?;
            if let Some(g) = gif.as_mut() {
                g.push(&rgb)?;
            }
        }
    }

    let gif = match gif {
        Some(g) => {
            g.finish()?;
            Some(gif_path)
        }
        None => None,
    };
    remove_stale_frames(&render_dir, pngs.len());
    Ok(RenderReport {
        pngs,
        gif,
        size: view.size(),
    })
}

/// The frames `render` draws: every `opts.every`-th entry of `particles.pvd` (time, VTU path),
/// after checking the options.
fn frames_to_draw(out_dir: &Path, opts: &RenderOptions) -> Result<Vec<(f64, PathBuf)>> {
    ensure!(
        (WIDTH_RANGE.0..=WIDTH_RANGE.1).contains(&opts.width),
        "render width {} px is outside {}..={} px",
        opts.width,
        WIDTH_RANGE.0,
        WIDTH_RANGE.1
    );
    ensure!(opts.every >= 1, "render --every must be at least 1");
    register_fonts()?;

    let pvd_path = out_dir.join("particles.pvd");
    if !pvd_path.is_file() {
        bail!(
            "{} not found: {} holds no particle output to render (was the run made with --no-vtu?)",
            pvd_path.display(),
            out_dir.display()
        );
    }
    let entries = read_pvd(&pvd_path)?;
    ensure!(!entries.is_empty(), "{} lists no frame", pvd_path.display());
    let frames: Vec<(f64, PathBuf)> = entries.into_iter().step_by(opts.every).collect();

    Ok(frames)
}

/// The colour of fluid phase `phase`.
fn phase_colour(phase: u8) -> [u8; 3] {
    match phase {
        0 => WATER,
        1 => OIL,
        p => OTHER_PHASES[(p as usize - 2) % OTHER_PHASES.len()],
    }
}

/// The display name of fluid phase `phase`.
fn phase_name(phase: u8) -> String {
    match phase {
        0 => "water".to_string(),
        1 => "oil".to_string(),
        p => format!("phase {p}"),
    }
}

/// The case name: `case` of `summary.json` if readable, otherwise the folder's name.
fn case_name(out_dir: &Path) -> String {
    let from_summary = fs::read_to_string(out_dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .and_then(|v| v.get("case")?.as_str().map(str::to_string));
    from_summary.unwrap_or_else(|| {
        out_dir
            .canonicalize()
            .unwrap_or_else(|_| out_dir.to_path_buf())
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".to_string())
    })
}

/// The first gate's passing share over time, from `oil.csv`.
#[derive(Debug, Clone, PartialEq)]
struct OilShare {
    /// The gate's name (the column `<gate>_passed_percent`).
    gate: String,
    /// `(t, percent)` rows in file order.
    rows: Vec<(f64, f64)>,
}

impl OilShare {
    /// Reads `path`; `None` if the file does not exist or has no `*_passed_percent` column.
    fn read(path: &Path) -> Result<Option<OilShare>> {
        if !path.is_file() {
            return Ok(None);
        }
        let table = CsvTable::read(path).with_context(|| format!("reading {}", path.display()))?;
        if table.column("t").is_none() {
            bail!("{}: no `t` column", path.display());
        }
        Ok(GateSeries::first(&table).map(|g| OilShare {
            rows: g.t.iter().copied().zip(g.passed_percent).collect(),
            gate: g.name,
        }))
    }

    /// The share at time `t`, linearly interpolated; the first or last value outside the
    /// table's time range; NaN for an empty table.
    fn at(&self, t: f64) -> f64 {
        let rows = &self.rows;
        let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
            return f64::NAN;
        };
        if t <= first.0 {
            return first.1;
        }
        if t >= last.0 {
            return last.1;
        }
        let k = rows.partition_point(|r| r.0 <= t).clamp(1, rows.len() - 1);
        let (t0, p0) = rows[k - 1];
        let (t1, p1) = rows[k];
        if t1 > t0 {
            p0 + (p1 - p0) * (t - t0) / (t1 - t0)
        } else {
            p1
        }
    }
}

/// A line's shape: a polyline from its anchor to its body (m).
type Polyline = Vec<(f64, f64)>;

/// The shapes of the mooring and tow lines over time, from `lines.csv` (columns `t`, then
/// `<body>_line<i>_x<k>`, `<body>_line<i>_z<k>` for each line's points in order).
#[derive(Debug, Clone, PartialEq)]
struct LineShapes {
    /// `(t, lines)` rows in file order, each line a polyline (m).
    rows: Vec<(f64, Vec<Polyline>)>,
}

impl LineShapes {
    /// Reads `path`; `None` if the file does not exist.
    fn read(path: &Path) -> Result<Option<LineShapes>> {
        if !path.is_file() {
            return Ok(None);
        }
        let table = CsvTable::read(path).with_context(|| format!("reading {}", path.display()))?;
        let header = table.header();
        ensure!(
            header.first().map(String::as_str) == Some("t") && header.len() % 2 == 1,
            "{}: expected `t`, then x and z columns in pairs",
            path.display()
        );
        // the line each (x, z) pair of columns belongs to: its name up to `_x<k>`
        let line_of = |col: &str| col.rsplit_once("_x").map(|(l, _)| l.to_string());
        let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
        for c in (1..header.len()).step_by(2) {
            let name = line_of(&header[c]).with_context(|| {
                format!("{}: column `{}` is not an x", path.display(), header[c])
            })?;
            match groups.last_mut() {
                Some((n, cols)) if *n == name => cols.push(c),
                _ => groups.push((name, vec![c])),
            }
        }
        let rows = table
            .rows()
            .iter()
            .map(|r| {
                let lines = groups
                    .iter()
                    .map(|(_, cols)| cols.iter().map(|&c| (r[c], r[c + 1])).collect())
                    .collect();
                (r[0], lines)
            })
            .collect();
        Ok(Some(LineShapes { rows }))
    }

    /// The lines at the sample nearest `t` (none for an empty table).
    fn at(&self, t: f64) -> &[Polyline] {
        let rows = &self.rows;
        if rows.is_empty() {
            return &[];
        }
        let k = rows.partition_point(|r| r.0 < t).min(rows.len() - 1);
        let best = if k > 0 && (t - rows[k - 1].0).abs() <= (rows[k].0 - t).abs() {
            k - 1
        } else {
            k
        };
        &rows[best].1
    }
}

/// Decimals of the time shown: enough to tell the rendered frames apart (at least 2).
fn time_decimals(frames: &[(f64, PathBuf)]) -> usize {
    let gap = frames
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .filter(|g| *g > 0.0)
        .fold(f64::INFINITY, f64::min);
    if gap.is_finite() {
        ((-gap.log10()).ceil() as i64 + 1).clamp(2, 6) as usize
    } else {
        2
    }
}

/// Removes `frame_NNNNN.png` files numbered `count` or higher (left by an earlier render with
/// more frames), and stray temporary files of interrupted renders are left alone. Best effort.
fn remove_stale_frames(dir: &Path, count: usize) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(num) = name
            .strip_prefix("frame_")
            .and_then(|s| s.strip_suffix(".png"))
        else {
            continue;
        };
        if num.len() >= 5 && num.bytes().all(|b| b.is_ascii_digit()) {
            if let Ok(k) = num.parse::<usize>() {
                if k >= count {
                    let _ = fs::remove_file(entry.path());
                }
            }
        }
    }
}

mod draw;
mod vtu;

use draw::{draw_frame, write_png, GifWriter, Header, View};
use vtu::{read_particles, read_pvd};

#[cfg(test)]
mod tests;
