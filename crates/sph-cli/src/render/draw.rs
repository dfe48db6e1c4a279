//! Drawing one frame into an RGB buffer, and the PNG and GIF writers.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, ensure, Context, Result};
use plotters::prelude::*;
use rayon::prelude::*;

use super::vtu::Particles;
use super::{phase_colour, phase_name, BACKGROUND, MOVING, SIZE, WALL};
use crate::plot::{register_fonts, FONT};
use sph_sim::output::atomic::{sync_and_rename, temp_path_beside, write_atomic_via};

/// The text of one frame's header band.
pub(super) struct Header<'a> {
    /// Case name.
    pub(super) case: &'a str,
    /// Simulated time (s).
    pub(super) t: f64,
    /// The first oil gate's name and passing share (%) at `t`.
    pub(super) oil: Option<(&'a str, f64)>,
    /// The mooring and tow lines at `t` (each a polyline from anchor to body, m), drawn over
    /// the particles.
    pub(super) lines: &'a [Vec<(f64, f64)>],
}

impl Header<'_> {
    /// The two lines at the top left: the case name, then the time and the oil share.
    pub(super) fn lines(&self, decimals: usize) -> [String; 2] {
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
pub(super) struct View {
    /// Image width (px).
    pub(super) width: u32,
    /// Image height (px).
    pub(super) height: u32,
    /// Height of the text band at the top (px).
    pub(super) header: u32,
    /// Pixels per metre, on both axes.
    pub(super) scale: f64,
    /// Data x at the left edge of the particle area.
    x0: f64,
    /// Data z at the top edge of the particle area.
    z1: f64,
    /// Horizontal and vertical offset (px) that centres the view in the particle area.
    pub(super) offset: (f64, f64),
    /// Particle square side (px).
    pub(super) side: f64,
    /// Font size (px).
    pub(super) font: u32,
    /// Decimals of the time.
    pub(super) decimals: usize,
    /// Legend entries: colour and label.
    pub(super) legend: Vec<([u8; 3], String)>,
}

/// (xmin, xmax, zmin, zmax) of the particles `idx` of `ps`.
fn bbox_of(ps: &Particles, idx: &[usize]) -> (f64, f64, f64, f64) {
    idx.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &i| {
            (
                a.min(ps.x[i]),
                b.max(ps.x[i]),
                c.min(ps.z[i]),
                d.max(ps.z[i]),
            )
        },
    )
}

/// The legend of a frame: its fluid phases (oil too when `with_oil`), then the walls and the
/// moving bodies if it has them.
fn legend_of(
    first: &Particles,
    finite: &[usize],
    fluid: &[usize],
    with_oil: bool,
) -> Vec<([u8; 3], String)> {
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
    legend
}

impl View {
    /// The view of `first` (its bounding box plus a margin) at `width` pixels.
    pub(super) fn new(
        first: &Particles,
        width: u32,
        decimals: usize,
        with_oil: bool,
    ) -> Result<View> {
        let n = first.len();
        let finite: Vec<usize> = (0..n)
            .filter(|&i| first.x[i].is_finite() && first.z[i].is_finite())
            .collect();
        ensure!(
            !finite.is_empty(),
            "the first frame has no particle to draw"
        );
        let (xa, xb, za, zb) = bbox_of(first, &finite);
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

        let legend = legend_of(first, &finite, &fluid, with_oil);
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
    pub(super) fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The pixel position (fractional, y down) of the data point `(x, z)`.
    pub(super) fn to_px(&self, x: f64, z: f64) -> (f64, f64) {
        (
            self.offset.0 + (x - self.x0) * self.scale,
            f64::from(self.header) + self.offset.1 + (self.z1 - z) * self.scale,
        )
    }
}

/// Particle spacing estimate: the median nearest-neighbour distance among `sample`, found on a
/// grid of cells of the size `sqrt(bbox area / count)` (never smaller than the true spacing,
/// since the bounding box holds at least the particles' area). Falls back to that size.
pub(super) fn spacing(p: &Particles, sample: &[usize]) -> f64 {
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

/// The particles as squares, layer by layer, clipped to the area below the header.
fn draw_particles(buf: &mut [u8], p: &Particles, view: &View) {
    let (w, h) = view.size();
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
            fill_rect(buf, w, (x_lo, y_lo, x_hi, y_hi), p.colour(i));
        }
    }
}

/// Draws one frame into an RGB buffer of `view.size()` (row-major, 3 bytes a pixel, top row
/// first): white background, the particles, then the header text and legend. The embedded
/// font is registered here (once per process), so a frame can be drawn on its own.
pub(super) fn draw_frame(p: &Particles, view: &View, header: &Header) -> Result<Vec<u8>> {
    register_fonts()?;
    let (w, h) = view.size();
    let mut buf = vec![0u8; 3 * w as usize * h as usize];
    for px in buf.chunks_exact_mut(3) {
        px.copy_from_slice(&BACKGROUND);
    }

    draw_particles(&mut buf, p, view);
    for line in header.lines {
        draw_polyline(&mut buf, view, line, LINE);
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

/// Colour of mooring and tow lines.
const LINE: [u8; 3] = [20, 20, 20];

/// A polyline of data points, 2 pixels wide, clipped to the area below the header.
fn draw_polyline(buf: &mut [u8], view: &View, points: &[(f64, f64)], c: [u8; 3]) {
    let (w, _) = view.size();
    let top = i64::from(view.header);
    for seg in points.windows(2) {
        let (a, b) = (
            view.to_px(seg[0].0, seg[0].1),
            view.to_px(seg[1].0, seg[1].1),
        );
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            continue;
        }
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        // half-pixel steps; a segment beyond 10⁵ pixels is off the picture anyway
        let steps = (2.0 * len).ceil().clamp(1.0, 2e5) as usize;
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            let (x, y) = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
            let (x0, y0) = ((x - 1.0).round() as i64, (y - 1.0).round() as i64);
            fill_rect(buf, w, (x0, y0.max(top), x0 + 2, (y0 + 2).max(top)), c);
        }
    }
}

/// Fills the pixel rectangle `[x0, x1) × [y0, y1)` (already clipped or clipped here).
pub(super) fn fill_rect(
    buf: &mut [u8],
    w: u32,
    (x0, y0, x1, y1): (i64, i64, i64, i64),
    c: [u8; 3],
) {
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
pub(super) fn write_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<()> {
    write_atomic_via(path, "png", |tmp| {
        let mut backend = BitMapBackend::new(tmp, (w, h));
        backend
            .blit_bitmap((0, 0), (w, h), rgb)
            .and_then(|()| backend.present())
            .map_err(|e| anyhow!("encoding PNG: {e}"))
    })
    .with_context(|| format!("writing {}", path.display()))
}

/// An animated GIF being written to a temporary file, renamed into place by
/// [`GifWriter::finish`] (dropped unfinished, the temporary file is removed).
pub(super) struct GifWriter {
    pub(super) backend: Option<BitMapBackend<'static>>,
    pub(super) tmp: PathBuf,
    pub(super) path: PathBuf,
    pub(super) size: (u32, u32),
}

impl GifWriter {
    pub(super) fn new(path: &Path, size: (u32, u32), delay_ms: u32) -> Result<GifWriter> {
        ensure!(
            size.0 <= u32::from(u16::MAX) && size.1 <= u32::from(u16::MAX),
            "{}: {}×{} px is too large for a GIF",
            path.display(),
            size.0,
            size.1
        );
        let tmp = temp_path_beside(path, "gif")?;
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
    pub(super) fn push(&mut self, rgb: &[u8]) -> Result<()> {
        let backend = self.backend.as_mut().expect("GIF writer already finished");
        backend
            .ensure_prepared()
            .and_then(|()| backend.blit_bitmap((0, 0), self.size, rgb))
            .and_then(|()| backend.present())
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("writing a frame of {}", self.path.display()))
    }

    /// Closes the GIF (writing its trailer), syncs it and renames it into place.
    pub(super) fn finish(mut self) -> Result<()> {
        // Dropping the backend drops the encoder, which writes the GIF trailer. Every frame was
        // presented, so the drop writes no extra frame.
        drop(self.backend.take());
        sync_and_rename(&self.tmp, &self.path)
            .with_context(|| format!("writing {}", self.path.display()))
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
