//! Pictures of a run: one PNG per particle frame and an animated GIF of them (`sph render`).
//!
//! [`render`] reads a run's output folder — `particles.pvd` and the `vtu/*.vtu` files it lists,
//! `oil.csv` and `summary.json` when present — and writes `render/frame_NNNNN.png` (numbered
//! 0, 1, 2, … in the order rendered, so `ffmpeg -i frame_%05d.png` works) and
//! `render/animation.gif`. It works on a finished run and on one still running (it renders the
//! frames listed so far).
//!
//! Every frame uses one fixed view: the bounding box of all particles of the first frame plus a
//! small margin, with equal scales on x and z, so the animation does not jump. Particles are
//! drawn as filled squares of 1.25 particle spacings (estimated from the first frame) on a white
//! background: water blue, oil dark amber, further phases other palette colours, fixed walls
//! grey, moving rigid bodies (paddles, booms) dark red. A band above the view holds the case
//! name, the time and, when `oil.csv` exists, the first gate's passing share at that time
//! (linearly interpolated in time), with a legend on the right.
//!
//! Particles are rasterised straight into an RGB buffer; only the text goes through plotters
//! (with the embedded DejaVu font of [`crate::plot`]). Frames are drawn in parallel with rayon.
//! Every file is written atomically (temporary name in the same folder, synced, renamed).

use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{anyhow, bail, ensure, Context, Result};
use plotters::prelude::*;
use rayon::prelude::*;
use vtkio::model::{Attribute, DataSet, Vtk};

use crate::output::atomic::write_atomic_via;
use crate::output::read_csv;
use crate::plot::{register_fonts, FONT};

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

    let case = case_name(out_dir);
    let oil = OilShare::read(&out_dir.join("oil.csv"))?;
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

/// The particle arrays of one frame that the pictures need.
#[derive(Debug, Clone, PartialEq)]
struct Particles {
    /// Horizontal positions (m).
    x: Vec<f64>,
    /// Vertical positions (m), z up.
    z: Vec<f64>,
    /// Phase index (0 water, 1 oil, …).
    phase: Vec<u8>,
    /// 0 fluid, otherwise boundary.
    kind: Vec<u8>,
    /// Rigid body of a boundary particle: 0 fixed walls, 1.. moving bodies.
    body: Vec<u16>,
}

impl Particles {
    fn len(&self) -> usize {
        self.x.len()
    }

    /// The drawing colour of particle `i`.
    fn colour(&self, i: usize) -> [u8; 3] {
        if self.kind[i] != 0 {
            if self.body[i] == 0 {
                WALL
            } else {
                MOVING
            }
        } else {
            phase_colour(self.phase[i])
        }
    }

    /// Drawing layer of particle `i`: water, then oil and the other phases, then walls, then
    /// moving bodies, so that a thin oil slick over water and a boom in the fluid stay visible.
    fn layer(&self, i: usize) -> usize {
        if self.kind[i] != 0 {
            if self.body[i] == 0 {
                2
            } else {
                3
            }
        } else if self.phase[i] == 0 {
            0
        } else {
            1
        }
    }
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

/// Reads the frame list of a `.pvd` collection: `(time, absolute VTU path)` in file order.
fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut entries = Vec::new();
    for (n, tag) in text.split("<DataSet").skip(1).enumerate() {
        let tag = tag.split('>').next().unwrap_or("");
        let attr = |name: &str| -> Result<String> {
            xml_attribute(tag, name).ok_or_else(|| {
                anyhow!(
                    "{}: DataSet entry {} has no `{name}` attribute",
                    path.display(),
                    n + 1
                )
            })
        };
        let t_text = attr("timestep")?;
        let t: f64 = t_text.trim().parse().with_context(|| {
            format!(
                "{}: DataSet entry {} has a bad timestep {t_text:?}",
                path.display(),
                n + 1
            )
        })?;
        entries.push((t, dir.join(attr("file")?)));
    }
    Ok(entries)
}

/// The unescaped value of attribute `name` in the inside of an XML start tag.
fn xml_attribute(tag: &str, name: &str) -> Option<String> {
    let mut rest = tag;
    loop {
        let at = rest.find(name)?;
        let before_ok = at == 0 || rest[..at].ends_with(char::is_whitespace);
        let after = rest[at + name.len()..].trim_start();
        if before_ok {
            if let Some(after) = after.strip_prefix('=') {
                let after = after.trim_start();
                let quote = after.chars().next()?;
                if quote == '"' || quote == '\'' {
                    let value = &after[1..];
                    let end = value.find(quote)?;
                    return Some(xml_unescape(&value[..end]));
                }
            }
        }
        rest = &rest[at + name.len()..];
    }
}

/// Undoes the five predefined XML entities.
fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// Reads the positions, phases, kinds and bodies of one VTU frame.
fn read_particles(path: &Path) -> Result<Particles> {
    let context = || format!("reading particle frame {}", path.display());
    let vtk = Vtk::import(path)
        .map_err(|e| anyhow!("{e}"))
        .with_context(context)?;
    let piece = match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } if pieces.len() == 1 => pieces
            .remove(0)
            .into_loaded_piece_data(Some(path))
            .map_err(|e| anyhow!("{e}"))
            .with_context(context)?,
        DataSet::UnstructuredGrid { pieces, .. } => bail!(
            "{}: expected one UnstructuredGrid piece, found {}",
            path.display(),
            pieces.len()
        ),
        _ => bail!("{}: not a VTK UnstructuredGrid file", path.display()),
    };
    let points: Vec<f64> = piece
        .points
        .cast_into()
        .ok_or_else(|| anyhow!("{}: point coordinates are not numeric", path.display()))?;
    ensure!(
        points.len().is_multiple_of(3),
        "{}: {} point coordinates is not a multiple of 3",
        path.display(),
        points.len()
    );
    let n = points.len() / 3;
    let array = |name: &str| -> Result<Option<Vec<f64>>> {
        let Some(data) = piece.data.point.iter().find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(d),
            _ => None,
        }) else {
            return Ok(None);
        };
        let values: Vec<f64> = data
            .data
            .cast_into()
            .ok_or_else(|| anyhow!("{}: point array `{name}` is not numeric", path.display()))?;
        ensure!(
            values.len() == n,
            "{}: point array `{name}` has {} values for {n} points",
            path.display(),
            values.len()
        );
        Ok(Some(values))
    };
    let required = |name: &str| -> Result<Vec<f64>> {
        array(name)?.ok_or_else(|| {
            anyhow!(
                "{}: the point array `{name}` is missing (needed to colour the particles)",
                path.display()
            )
        })
    };
    let to_u8 = |v: Vec<f64>| v.into_iter().map(|x| x as u8).collect::<Vec<u8>>();
    let phase = to_u8(required("phase")?);
    let kind = to_u8(required("kind")?);
    let body = match array("body")? {
        Some(v) => v.into_iter().map(|x| x as u16).collect(),
        None => vec![0; n],
    };
    let (x, z) = points.chunks_exact(3).map(|p| (p[0], p[1])).unzip();
    Ok(Particles {
        x,
        z,
        phase,
        kind,
        body,
    })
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
        let (header, rows) =
            read_csv(path).with_context(|| format!("reading {}", path.display()))?;
        let Some(jt) = header.iter().position(|h| h == "t") else {
            bail!("{}: no `t` column", path.display());
        };
        let Some((jp, gate)) = crate::sim::gauges::first_gate(&header) else {
            return Ok(None);
        };
        Ok(Some(OilShare {
            gate,
            rows: rows.iter().map(|r| (r[jt], r[jp])).collect(),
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

/// The text of one frame's header band.
struct Header<'a> {
    /// Case name.
    case: &'a str,
    /// Simulated time (s).
    t: f64,
    /// The first oil gate's name and passing share (%) at `t`.
    oil: Option<(&'a str, f64)>,
}

impl Header<'_> {
    /// The two lines at the top left: the case name, then the time and the oil share.
    fn lines(&self, decimals: usize) -> [String; 2] {
        let mut second = format!("t = {:.*} s", decimals, self.t);
        if let Some((gate, p)) = self.oil {
            if p.is_finite() {
                // `+ 0.0` turns a -0 into 0.
                second.push_str(&format!("     oil past {gate}: {:.1} %", p + 0.0));
            }
        }
        [self.case.to_string(), second]
    }
}

/// The fixed mapping from data coordinates to pixels, and the picture's layout.
#[derive(Debug, Clone, PartialEq)]
struct View {
    /// Image width (px).
    width: u32,
    /// Image height (px).
    height: u32,
    /// Height of the text band at the top (px).
    header: u32,
    /// Pixels per metre, on both axes.
    scale: f64,
    /// Data x at the left edge of the particle area.
    x0: f64,
    /// Data z at the top edge of the particle area.
    z1: f64,
    /// Horizontal and vertical offset (px) that centres the view in the particle area.
    offset: (f64, f64),
    /// Particle square side (px).
    side: f64,
    /// Font size (px).
    font: u32,
    /// Decimals of the time.
    decimals: usize,
    /// Legend entries: colour and label.
    legend: Vec<([u8; 3], String)>,
}

impl View {
    /// The view of `first` (its bounding box plus a margin) at `width` pixels.
    fn new(first: &Particles, width: u32, decimals: usize, with_oil: bool) -> Result<View> {
        let n = first.len();
        let finite: Vec<usize> = (0..n)
            .filter(|&i| first.x[i].is_finite() && first.z[i].is_finite())
            .collect();
        ensure!(
            !finite.is_empty(),
            "the first frame has no particle to draw"
        );
        let bbox = |idx: &mut dyn Iterator<Item = usize>| {
            idx.fold(
                (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ),
                |(a, b, c, d), i| {
                    (
                        a.min(first.x[i]),
                        b.max(first.x[i]),
                        c.min(first.z[i]),
                        d.max(first.z[i]),
                    )
                },
            )
        };
        let (xa, xb, za, zb) = bbox(&mut finite.iter().copied());
        let fluid: Vec<usize> = finite
            .iter()
            .copied()
            .filter(|&i| first.kind[i] == 0)
            .collect();
        let sample = if fluid.len() >= 2 { &fluid } else { &finite };
        let dx = spacing(first, sample);

        let extent = (xb - xa).max(zb - za).max(dx).max(1e-9);
        let margin = (0.02 * extent).max(dx);
        let (xa, xb, za, zb) = (xa - margin, xb + margin, za - margin, zb + margin);
        let (xr, zr) = (xb - xa, zb - za);

        let font = (f64::from(width) / 55.0).round().clamp(12.0, 48.0) as u32;
        let header = (3.2 * f64::from(font)).round() as u32;
        let area_w = f64::from(width);
        let natural_h = area_w * zr / xr;
        let area_h = natural_h
            .clamp(area_w / 16.0, 2.0 * area_w)
            .round()
            .max(1.0);
        let scale = (area_w / xr).min(area_h / zr);
        let offset = (0.5 * (area_w - xr * scale), 0.5 * (area_h - zr * scale));
        // A little larger than the spacing, so that a slightly disordered particle lattice
        // still looks like a continuum rather than a sieve.
        let side = (SIZE * dx * scale).max(1.0);

        let mut legend = Vec::new();
        let mut phases: Vec<u8> = fluid.iter().map(|&i| first.phase[i]).collect();
        phases.sort_unstable();
        phases.dedup();
        if with_oil && !phases.contains(&1) {
            phases.push(1);
        }
        for p in phases {
            legend.push((phase_colour(p), phase_name(p)));
        }
        if finite
            .iter()
            .any(|&i| first.kind[i] != 0 && first.body[i] == 0)
        {
            legend.push((WALL, "wall".to_string()));
        }
        if finite
            .iter()
            .any(|&i| first.kind[i] != 0 && first.body[i] != 0)
        {
            legend.push((MOVING, "moving body".to_string()));
        }

        Ok(View {
            width,
            height: header + area_h as u32,
            header,
            scale,
            x0: xa,
            z1: zb,
            offset,
            side,
            font,
            decimals,
            legend,
        })
    }

    /// `(width, height)` in pixels.
    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The pixel position (fractional, y down) of the data point `(x, z)`.
    fn to_px(&self, x: f64, z: f64) -> (f64, f64) {
        (
            self.offset.0 + (x - self.x0) * self.scale,
            f64::from(self.header) + self.offset.1 + (self.z1 - z) * self.scale,
        )
    }
}

/// Particle spacing estimate: the median nearest-neighbour distance among `sample`, found on a
/// grid of cells of the size `sqrt(bbox area / count)` (never smaller than the true spacing,
/// since the bounding box holds at least the particles' area). Falls back to that size.
fn spacing(p: &Particles, sample: &[usize]) -> f64 {
    let (xa, xb, za, zb) = sample.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &i| (a.min(p.x[i]), b.max(p.x[i]), c.min(p.z[i]), d.max(p.z[i])),
    );
    let n = sample.len().max(1) as f64;
    let area = ((xb - xa).max(0.0) * (zb - za).max(0.0)).max(0.0);
    let mut cell = (area / n).sqrt();
    if !(cell.is_finite() && cell > 0.0) {
        // Degenerate (a line of particles): use the longer extent.
        cell = ((xb - xa).max(zb - za) / n).max(1e-6);
    }
    let nx = (((xb - xa) / cell).floor() as usize + 1).min(1 << 15);
    let nz = (((zb - za) / cell).floor() as usize + 1).min(1 << 15);
    let key = |i: usize| {
        let cx = (((p.x[i] - xa) / cell) as usize).min(nx - 1);
        let cz = (((p.z[i] - za) / cell) as usize).min(nz - 1);
        (cz, cx)
    };
    let mut cells: Vec<((usize, usize), usize)> = sample.iter().map(|&i| (key(i), i)).collect();
    cells.sort_unstable();
    let find = |k: (usize, usize)| -> &[((usize, usize), usize)] {
        let lo = cells.partition_point(|c| c.0 < k);
        let hi = cells.partition_point(|c| c.0 <= k);
        &cells[lo..hi]
    };
    let mut nearest: Vec<f64> = sample
        .par_iter()
        .filter_map(|&i| {
            let (cz, cx) = key(i);
            let mut best = f64::INFINITY;
            for kz in cz.saturating_sub(1)..=(cz + 1).min(nz - 1) {
                for kx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    for &(_, j) in find((kz, kx)) {
                        if j != i {
                            let d = (p.x[i] - p.x[j]).hypot(p.z[i] - p.z[j]);
                            if d > 0.0 {
                                best = best.min(d);
                            }
                        }
                    }
                }
            }
            best.is_finite().then_some(best)
        })
        .collect();
    if nearest.is_empty() {
        return cell;
    }
    let mid = nearest.len() / 2;
    let (_, median, _) = nearest.select_nth_unstable_by(mid, f64::total_cmp);
    *median
}

/// Draws one frame into an RGB buffer of `view.size()` (row-major, 3 bytes a pixel, top row
/// first): white background, the particles, then the header text and legend.
fn draw_frame(p: &Particles, view: &View, header: &Header) -> Result<Vec<u8>> {
    let (w, h) = view.size();
    let mut buf = vec![0u8; 3 * w as usize * h as usize];
    for px in buf.chunks_exact_mut(3) {
        px.copy_from_slice(&BACKGROUND);
    }

    // Particles, layer by layer, clipped to the area below the header.
    let half = 0.5 * view.side;
    let (xmax, ymin, ymax) = (i64::from(w), i64::from(view.header), i64::from(h));
    for layer in 0..4 {
        for i in 0..p.len() {
            if p.layer(i) != layer {
                continue;
            }
            let (cx, cy) = view.to_px(p.x[i], p.z[i]);
            if !(cx.is_finite() && cy.is_finite()) {
                continue;
            }
            let x_lo = ((cx - half).round() as i64).max(0);
            let x_hi = ((cx + half).round() as i64).max(x_lo + 1).min(xmax);
            let y_lo = ((cy - half).round() as i64).max(ymin);
            let y_hi = ((cy + half).round() as i64).max(y_lo + 1).min(ymax);
            if x_lo >= x_hi || y_lo >= y_hi {
                continue;
            }
            fill_rect(&mut buf, w, (x_lo, y_lo, x_hi, y_hi), p.colour(i));
        }
    }

    // A thin rule under the header band.
    let rule = i64::from(view.header) - 1;
    fill_rect(
        &mut buf,
        w,
        (0, rule, i64::from(w), rule + 1),
        [210, 210, 210],
    );

    // Legend swatches (right-aligned in the header); the labels go with the text below.
    let font = (FONT, view.font).into_font();
    let style = TextStyle::from(font.clone()).color(&BLACK);
    let pad = i64::from(view.font) / 2;
    let sw = i64::from(view.font) * 7 / 10;
    let text_w = |s: &str| -> Result<i64> {
        font.box_size(s)
            .map(|(bw, _)| i64::from(bw))
            .map_err(|e| anyhow!("measuring text: {e:?}"))
    };
    let mut legend_items = Vec::new();
    let mut x = i64::from(w) - pad;
    for (colour, label) in view.legend.iter().rev() {
        let lw = text_w(label)?;
        x -= lw;
        let label_x = x;
        x -= sw + pad / 2;
        legend_items.push((*colour, x, label_x, label.as_str()));
        x -= pad * 2;
    }
    let lines = header.lines(view.decimals);
    let left_w = lines
        .iter()
        .map(|l| text_w(l))
        .collect::<Result<Vec<_>>>()?;
    let left_w = left_w.into_iter().max().unwrap_or(0) + 2 * pad;
    let show_legend = !legend_items.is_empty() && x + pad > left_w;
    let line_h = i64::from(view.header) / 2;
    let legend_y = (i64::from(view.header) - i64::from(view.font)) / 2;
    if show_legend {
        for (colour, sx, _, _) in &legend_items {
            let y0 = legend_y + (i64::from(view.font) - sw) / 2 - i64::from(view.font) / 10;
            fill_rect(&mut buf, w, (*sx, y0, sx + sw, y0 + sw), *colour);
        }
    }

    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let draw = |text: &str, x: i64, y: i64| {
            root.draw_text(text, &style, (x as i32, y as i32))
                .map_err(|e| anyhow!("drawing text {text:?}: {e}"))
        };
        for (k, line) in lines.iter().enumerate() {
            let y = k as i64 * line_h + (line_h - i64::from(view.font)) / 2 + pad / 4;
            draw(line, pad, y)?;
        }
        if show_legend {
            for (_, _, lx, label) in &legend_items {
                draw(label, *lx, legend_y)?;
            }
        }
        root.present()
            .map_err(|e| anyhow!("drawing the header: {e}"))?;
    }
    Ok(buf)
}

/// Fills the pixel rectangle `[x0, x1) × [y0, y1)` (already clipped or clipped here).
fn fill_rect(buf: &mut [u8], w: u32, (x0, y0, x1, y1): (i64, i64, i64, i64), c: [u8; 3]) {
    let w = i64::from(w);
    let h = buf.len() as i64 / (3 * w);
    let (x0, x1) = (x0.clamp(0, w), x1.clamp(0, w));
    let (y0, y1) = (y0.clamp(0, h), y1.clamp(0, h));
    for y in y0..y1 {
        let row = &mut buf[(3 * (y * w + x0)) as usize..(3 * (y * w + x1)) as usize];
        for px in row.chunks_exact_mut(3) {
            px.copy_from_slice(&c);
        }
    }
}

/// Writes an RGB buffer as a PNG at `path` (atomically).
fn write_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<()> {
    write_atomic_via(path, "png", |tmp| {
        let mut backend = BitMapBackend::new(tmp, (w, h));
        backend
            .blit_bitmap((0, 0), (w, h), rgb)
            .and_then(|()| backend.present())
            .map_err(|e| anyhow!("encoding PNG: {e}"))
    })
}

/// An animated GIF being written to a temporary file, renamed into place by
/// [`GifWriter::finish`] (dropped unfinished, the temporary file is removed).
struct GifWriter {
    backend: Option<BitMapBackend<'static>>,
    tmp: PathBuf,
    path: PathBuf,
    size: (u32, u32),
}

impl GifWriter {
    fn new(path: &Path, size: (u32, u32), delay_ms: u32) -> Result<GifWriter> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        ensure!(
            size.0 <= u32::from(u16::MAX) && size.1 <= u32::from(u16::MAX),
            "{}: {}×{} px is too large for a GIF",
            path.display(),
            size.0,
            size.1
        );
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(
            ".{name}.tmp{}.{}.gif",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let backend = BitMapBackend::gif(tmp.clone(), size, delay_ms)
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("creating {}", tmp.display()))?;
        Ok(GifWriter {
            backend: Some(backend),
            tmp,
            path: path.to_path_buf(),
            size,
        })
    }

    /// Appends one RGB frame of the GIF's size.
    fn push(&mut self, rgb: &[u8]) -> Result<()> {
        let backend = self.backend.as_mut().expect("GIF writer already finished");
        backend
            .ensure_prepared()
            .and_then(|()| backend.blit_bitmap((0, 0), self.size, rgb))
            .and_then(|()| backend.present())
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("writing a frame of {}", self.path.display()))
    }

    /// Closes the GIF (writing its trailer), syncs it and renames it into place.
    fn finish(mut self) -> Result<()> {
        // Dropping the backend drops the encoder, which writes the GIF trailer. Every frame was
        // presented, so the drop writes no extra frame.
        drop(self.backend.take());
        let result = File::open(&self.tmp)
            .and_then(|f| f.sync_all())
            .and_then(|()| fs::rename(&self.tmp, &self.path));
        result.with_context(|| format!("writing {}", self.path.display()))
    }
}

impl Drop for GifWriter {
    fn drop(&mut self) {
        // After `finish` the temporary file is gone; otherwise the GIF is incomplete.
        if self.tmp.exists() {
            drop(self.backend.take());
            let _ = fs::remove_file(&self.tmp);
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::test_dir::TestDir;
    use crate::output::vtu::{write_vtu, Frame, Pvd};

    /// Particle spacing of the synthetic run.
    const DX: f64 = 0.01;

    /// A tank `[0, 0.6] × [0, 0.3]`: a floor and two side walls (body 0), water in the left
    /// half up to z = 0.15 with an oil layer on top up to 0.18, a small moving body (body 1)
    /// floating at the right. Frame `k` shifts the oil right by `k·DX`.
    fn synthetic(k: usize) -> Vec<(f64, f64, u8, u8, u16)> {
        let mut p = Vec::new();
        let grid = |a: f64, b: f64| {
            let n = ((b - a) / DX).round() as usize;
            (0..n).map(move |i| a + (i as f64 + 0.5) * DX)
        };
        for x in grid(-0.03, 0.63) {
            for z in grid(-0.03, 0.0) {
                p.push((x, z, 0, 1, 0));
            }
        }
        for z in grid(0.0, 0.3) {
            for x in grid(-0.03, 0.0).chain(grid(0.6, 0.63)) {
                p.push((x, z, 0, 1, 0));
            }
        }
        for x in grid(0.0, 0.3) {
            for z in grid(0.0, 0.15) {
                p.push((x, z, 0, 0, 0));
            }
            for z in grid(0.15, 0.18) {
                p.push((x + k as f64 * DX, z, 1, 0, 0));
            }
        }
        for x in grid(0.5, 0.55) {
            for z in grid(0.02, 0.06) {
                p.push((x, z, 0, 1, 1));
            }
        }
        p
    }

    fn write_frame(path: &Path, parts: &[(f64, f64, u8, u8, u16)], t: f64) {
        let n = parts.len();
        let x: Vec<f64> = parts.iter().map(|q| q.0).collect();
        let z: Vec<f64> = parts.iter().map(|q| q.1).collect();
        let phase: Vec<u8> = parts.iter().map(|q| q.2).collect();
        let kind: Vec<u8> = parts.iter().map(|q| q.3).collect();
        let body: Vec<u16> = parts.iter().map(|q| q.4).collect();
        let zeros = vec![0.0; n];
        let rho = vec![1000.0; n];
        let id: Vec<u32> = (0..n as u32).collect();
        let frame = Frame {
            x: &x,
            z: &z,
            vx: &zeros,
            vz: &zeros,
            rho: &rho,
            p: &zeros,
            phase: &phase,
            kind: &kind,
            id: &id,
            body: &body,
        };
        write_vtu(path, &frame, t).unwrap();
    }

    /// Writes a two-frame run (t = 0 and 0.5) with an oil.csv into `dir`.
    fn synthetic_run(dir: &Path) {
        let mut pvd = Pvd::new();
        for (k, t) in [(0, 0.0), (1, 0.5)] {
            let name = format!("vtu/particles_{k:05}.vtu");
            write_frame(&dir.join(&name), &synthetic(k), t);
            pvd.push(t, name);
        }
        pvd.write(&dir.join("particles.pvd")).unwrap();
        fs::write(
            dir.join("oil.csv"),
            "t,g1_passed_percent,g1_passed_count,g1_inside\n0,0,0,0\n1,50,10,3\n",
        )
        .unwrap();
        fs::write(dir.join("summary.json"), "{\"case\": \"tiny-tank\"}").unwrap();
    }

    fn png_size(path: &Path) -> (u32, u32) {
        let bytes = fs::read(path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
        let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
        (be(16), be(20))
    }

    fn pixel(buf: &[u8], w: u32, (x, y): (f64, f64)) -> [u8; 3] {
        let at = 3 * (y as usize * w as usize + x as usize);
        [buf[at], buf[at + 1], buf[at + 2]]
    }

    #[test]
    fn renders_pngs_and_gif() {
        let dir = TestDir::new("render");
        synthetic_run(dir.path());
        // A stale frame from an earlier, longer render is removed.
        fs::create_dir_all(dir.path().join("render")).unwrap();
        fs::write(dir.path().join("render/frame_00007.png"), b"old").unwrap();

        let opts = RenderOptions {
            width: 400,
            ..RenderOptions::default()
        };
        let report = render(dir.path(), &opts).unwrap();
        let (w, h) = report.size;
        assert_eq!(w, 400);
        // The view is about 0.68 × 0.35 m (with margins), plus the header band.
        assert!(h > 200 && h < 300, "height {h}");
        assert_eq!(report.pngs.len(), 2);
        for (i, png) in report.pngs.iter().enumerate() {
            assert_eq!(png, &dir.path().join(format!("render/frame_{i:05}.png")));
            assert_eq!(png_size(png), (w, h));
        }
        let gif = report.gif.clone().unwrap();
        assert_eq!(gif, dir.path().join("render/animation.gif"));
        let bytes = fs::read(&gif).unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let le = |at: usize| u32::from(u16::from_le_bytes([bytes[at], bytes[at + 1]]));
        assert_eq!((le(6), le(8)), (w, h));
        assert_eq!(*bytes.last().unwrap(), 0x3b, "GIF trailer");

        let mut names: Vec<String> = fs::read_dir(dir.path().join("render"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["animation.gif", "frame_00000.png", "frame_00001.png"],
            "no temporary or stale file is left"
        );

        // Every other frame, no GIF.
        let opts = RenderOptions {
            width: 400,
            every: 2,
            gif: false,
            ..RenderOptions::default()
        };
        let report = render(dir.path(), &opts).unwrap();
        assert_eq!(report.pngs.len(), 1);
        assert_eq!(report.gif, None);
        assert!(!dir.path().join("render/frame_00001.png").exists());
    }

    #[test]
    fn frame_pixels_show_the_particles() {
        let dir = TestDir::new("render-pixels");
        synthetic_run(dir.path());
        let frame0 = read_particles(&dir.path().join("vtu/particles_00000.vtu")).unwrap();
        let view = View::new(&frame0, 600, 2, true).unwrap();
        assert!(
            (view.side - SIZE * DX * view.scale).abs() < 1e-6,
            "side {}",
            view.side
        );
        let oil = OilShare::read(&dir.path().join("oil.csv"))
            .unwrap()
            .unwrap();
        let header = Header {
            case: "tiny-tank",
            t: 0.5,
            oil: Some((&oil.gate, oil.at(0.5))),
        };
        assert_eq!(header.lines(2)[1], "t = 0.50 s     oil past g1: 25.0 %");
        let buf = draw_frame(&frame0, &view, &header).unwrap();
        assert_eq!(buf.len(), 3 * 600 * view.height as usize);

        let water = pixel(&buf, 600, view.to_px(0.105, 0.075));
        assert!(
            water[2] > 150 && water[2] > water[0] + 60 && water[2] > water[1] + 30,
            "water pixel {water:?}"
        );
        assert_eq!(pixel(&buf, 600, view.to_px(0.105, 0.165)), OIL);
        assert_eq!(pixel(&buf, 600, view.to_px(0.3, -0.015)), WALL);
        assert_eq!(pixel(&buf, 600, view.to_px(0.525, 0.04)), MOVING);
        assert_eq!(pixel(&buf, 600, view.to_px(0.45, 0.2)), BACKGROUND);
        // Some text is drawn in the header band.
        let band = &buf[..3 * 600 * view.header as usize];
        assert!(band
            .chunks_exact(3)
            .any(|p| p[0] < 100 && p[1] < 100 && p[2] < 100));
    }

    #[test]
    fn oil_share_is_interpolated_and_clamped() {
        let oil = OilShare {
            gate: "g".to_string(),
            rows: vec![(0.0, 0.0), (1.0, 10.0), (2.0, 40.0)],
        };
        assert_eq!(oil.at(-1.0), 0.0);
        assert_eq!(oil.at(0.5), 5.0);
        assert_eq!(oil.at(1.0), 10.0);
        assert_eq!(oil.at(1.5), 25.0);
        assert_eq!(oil.at(3.0), 40.0);
    }

    #[test]
    fn pvd_entries_are_parsed() {
        let dir = TestDir::new("render-pvd");
        let mut pvd = Pvd::new();
        pvd.push(0.0, "vtu/a.vtu".to_string());
        pvd.push(0.25, "odd&name.vtu".to_string());
        let path = dir.path().join("particles.pvd");
        pvd.write(&path).unwrap();
        assert_eq!(
            read_pvd(&path).unwrap(),
            vec![
                (0.0, dir.path().join("vtu/a.vtu")),
                (0.25, dir.path().join("odd&name.vtu")),
            ]
        );
    }

    #[test]
    fn missing_pvd_is_a_clear_error() {
        let dir = TestDir::new("render-nopvd");
        let err = render(dir.path(), &RenderOptions::default()).unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.contains("particles.pvd not found"), "{msg}");
        assert!(!dir.path().join("render").exists());
    }

    #[test]
    fn unreadable_or_incomplete_vtu_is_a_clear_error() {
        let dir = TestDir::new("render-badvtu");
        synthetic_run(dir.path());
        let vtu = dir.path().join("vtu/particles_00000.vtu");

        let text = fs::read_to_string(&vtu).unwrap();
        fs::write(&vtu, text.replace("Name=\"phase\"", "Name=\"colour\"")).unwrap();
        let msg = format!(
            "{:#}",
            render(dir.path(), &RenderOptions::default()).unwrap_err()
        );
        assert!(msg.contains("particles_00000.vtu"), "{msg}");
        assert!(msg.contains("`phase` is missing"), "{msg}");

        fs::write(&vtu, "not xml at all").unwrap();
        let msg = format!(
            "{:#}",
            render(dir.path(), &RenderOptions::default()).unwrap_err()
        );
        assert!(msg.contains("reading particle frame"), "{msg}");
        assert!(msg.contains("particles_00000.vtu"), "{msg}");
    }

    #[test]
    fn case_name_falls_back_to_the_folder_name() {
        let dir = TestDir::new("render-name");
        let expected = dir
            .path()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        assert_eq!(case_name(dir.path()), expected);
        fs::write(dir.path().join("summary.json"), "{\"case\": \"beach\"}").unwrap();
        assert_eq!(case_name(dir.path()), "beach");
    }
}
