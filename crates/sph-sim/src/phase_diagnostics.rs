//! Per-phase diagnostics: centre, rise velocity, top, volume, and the shape of a phase's
//! interface (contour length, enclosed area, circularity), from the particle state.
//!
//! # Definitions
//!
//! Only FLUID particles take part; boundary (wall) particles are ignored everywhere (their
//! `phase` is 0, the water phase, by convention, and they carry no fluid volume).
//!
//! - `particles`: number of fluid particles of the phase.
//! - `x_centre`, `z_centre`: centre of mass Σ m_j r_j / Σ m_j over the phase's particles.
//! - `rise_velocity`: mass-weighted mean vertical velocity Σ m_j vz_j / Σ m_j.
//! - `top`: the highest z of the phase's particles.
//! - `area`: the phase's volume per unit depth Σ m_j/ρ_j (m²).
//! - Smoothed colour of the phase at a point p, Shepard-normalised:
//!
//!   c(p) = Σ_j V_j χ_j W(|p − r_j|) / Σ_j V_j W(|p − r_j|),
//!
//!   over all fluid particles j, with V_j = m_j/ρ_j and χ_j = 1 if particle j is of the phase,
//!   0 otherwise; c = 0 where no fluid particle is within the kernel support. The Shepard
//!   normalisation keeps c meaningful next to walls and free surfaces, where the kernel
//!   support is only partly filled with fluid: the plain sum Σ V_j χ_j W_j would drop to about
//!   0.5 at every wall and free surface and draw a false interface there (model.md §1), while
//!   the ratio stays 1 inside the phase up to the wall. Where the phase borders a wall or the
//!   free surface instead of the other fluid, c stays 1 out to about one support radius beyond
//!   its last particles (where the Shepard sums fall to zero and c drops to 0), so the contour
//!   there lies about one support radius outside the fluid: `contour_area` then exceeds `area`
//!   by roughly that length times the support radius, and `perimeter` counts that stretch too.
//!   Between the two fluids the contour lies midway between the particles of either phase.
//! - Grid: nodes (x0 + i·s, z0 + k·s) of spacing s = dx/2 over the bounding box of the phase's
//!   particles grown by twice the kernel support radius on every side, so that c = 0 on the
//!   grid's border and the contour closes inside the grid.
//! - `perimeter`, `contour_area`: length of, and area enclosed by, the level-0.5 contour of c
//!   on that grid ([`contour_of_grid`]): marching squares with linear interpolation along the
//!   cell edges; the ambiguous (saddle) cells, two diagonal corners above the level, are
//!   resolved by the cell-centre value, the mean of the four corners (above: the two above
//!   corners are connected through the cell). The area is that of the same piecewise-linear
//!   region {c ≥ 0.5}, cell by cell (the polygon of the part of each cell above the level, by
//!   the shoelace formula), so perimeter and area are both second-order accurate for a smooth
//!   interface.
//! - `circularity`: the perimeter of the circle of area `contour_area` over `perimeter`,
//!   2√(π·contour_area)/perimeter: 1 for a circle, √π/2 ≈ 0.886 for a square, less for
//!   elongated or wrinkled shapes; 0 when the contour is empty.
//!
//! A phase with no fluid particle gives zeros everywhere (`t` apart).
//!
//! # Determinism and cost
//!
//! The result depends on the particle set, not on the order of the arrays: every sum runs over
//! the fluid particles in ascending `id`, and the colour grid is accumulated by scattering each
//! particle (in that order) onto the grid nodes within its support, so each node's sums are
//! taken in ascending id too; the contour is summed over the cells in a fixed order. The cost
//! is O(N log N) for the sort by id, plus O(N·(support/s)²) for the colour grid, plus O(grid).

use sph_kernels::Kernel;
use sph_physics::{Kind, Particles};

/// Column names of [`PhaseStats::row`], in order.
pub const CSV_HEADER: [&str; 10] = [
    "t",
    "x_centre",
    "z_centre",
    "rise_velocity",
    "top",
    "area",
    "contour_area",
    "perimeter",
    "circularity",
    "particles",
];

/// Diagnostics of one phase at one time (see the module documentation for the definitions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseStats {
    /// Time (s).
    pub t: f64,
    /// Centre of mass x of the phase's fluid particles (m).
    pub x_centre: f64,
    /// Centre of mass z (m).
    pub z_centre: f64,
    /// Mass-weighted mean vertical velocity of the phase (m/s).
    pub rise_velocity: f64,
    /// Highest z of the phase's particles (m).
    pub top: f64,
    /// Volume per unit depth Σ m/ρ of the phase's particles (m²).
    pub area: f64,
    /// Area enclosed by the 0.5 contour of the smoothed colour (m²).
    pub contour_area: f64,
    /// Length of the 0.5 contour of the smoothed colour (m).
    pub perimeter: f64,
    /// 2√(π·contour_area)/perimeter: 1 for a circle, 0.886 for a square, 0 if no contour.
    pub circularity: f64,
    /// Number of fluid particles of the phase.
    pub particles: usize,
}

impl PhaseStats {
    /// The values in the order of [`CSV_HEADER`] (`particles` as a float).
    pub fn row(&self) -> Vec<f64> {
        vec![
            self.t,
            self.x_centre,
            self.z_centre,
            self.rise_velocity,
            self.top,
            self.area,
            self.contour_area,
            self.perimeter,
            self.circularity,
            self.particles as f64,
        ]
    }

    /// The inverse of [`PhaseStats::row`]; `None` unless `row` has the columns of
    /// [`CSV_HEADER`].
    pub fn from_row(row: &[f64]) -> Option<Self> {
        let &[t, x_centre, z_centre, rise_velocity, top, area, contour_area, perimeter, circularity, particles] =
            row
        else {
            return None;
        };
        Some(PhaseStats {
            t,
            x_centre,
            z_centre,
            rise_velocity,
            top,
            area,
            contour_area,
            perimeter,
            circularity,
            particles: particles as usize,
        })
    }
}

/// The level contour of a scalar field on a regular grid (marching squares): total length and
/// enclosed area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contour {
    /// Total length of the contour segments (m).
    pub perimeter: f64,
    /// Area of the region where the (piecewise-linear) field is at or above the level (m²).
    pub area: f64,
}

/// The `level` contour of a field sampled at the nodes (x0 + i·spacing, z0 + k·spacing),
/// `values[i + nx·k]` for i < nx, k < nz, by marching squares.
///
/// Along each cell edge whose ends lie on either side of the level (a node counts as above
/// when its value is ≥ `level`) the crossing is placed by linear interpolation; a saddle cell
/// (two diagonal corners above) is resolved by the mean of its four corners: if that is above
/// the level the two above corners are joined through the cell, otherwise they are separate.
/// `perimeter` is the total length of the segments; `area` is the area of the part of the grid
/// above the level, summed cell by cell from the polygon that the same segments cut out of each
/// cell (shoelace formula), so it is consistent with the contour. A region that reaches the grid
/// border is cut by it: its area counts up to the border, and the border is not part of the
/// perimeter. Fewer than 2 nodes along an axis give an empty contour.
///
/// # Panics
///
/// If `values.len() != nx·nz`.
pub fn contour_of_grid(
    values: &[f64],
    nx: usize,
    nz: usize,
    x0: f64,
    z0: f64,
    spacing: f64,
    level: f64,
) -> Contour {
    assert_eq!(values.len(), nx * nz, "values must hold nx·nz nodes");
    let mut out = Contour {
        perimeter: 0.0,
        area: 0.0,
    };
    if nx < 2 || nz < 2 {
        return out;
    }
    let full = spacing * spacing;
    for k in 0..nz - 1 {
        let za = z0 + k as f64 * spacing;
        let zb = z0 + (k + 1) as f64 * spacing;
        for i in 0..nx - 1 {
            let xa = x0 + i as f64 * spacing;
            let xb = x0 + (i + 1) as f64 * spacing;
            // Corners counter-clockwise from the lower left.
            let v = [
                values[i + nx * k],
                values[i + 1 + nx * k],
                values[i + 1 + nx * (k + 1)],
                values[i + nx * (k + 1)],
            ];
            let above = v.map(|a| a >= level);
            let n_above = above.iter().filter(|&&a| a).count();
            if n_above == 0 {
                continue;
            }
            if n_above == 4 {
                out.area += full;
                continue;
            }
            let p = [(xa, za), (xb, za), (xb, zb), (xa, zb)];
            let (seg, area) = cell_contour(&v, &above, &p, level);
            out.perimeter += seg;
            out.area += area;
        }
    }
    out
}

/// Crossing point of the level on the cell edge from corner a to corner b (one above, one
/// below, so the values differ).
#[inline]
fn crossing(pa: (f64, f64), pb: (f64, f64), va: f64, vb: f64, level: f64) -> (f64, f64) {
    let t = ((level - va) / (vb - va)).clamp(0.0, 1.0);
    (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
}

#[inline]
fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Twice the signed area of a triangle.
#[inline]
fn tri2(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
}

/// Contour length inside one mixed cell and the area of the cell's part above the level.
fn cell_contour(v: &[f64; 4], above: &[bool; 4], p: &[(f64, f64); 4], level: f64) -> (f64, f64) {
    // Crossing on edge e, from corner e to corner e + 1 (where the edge is cut).
    let e: [Option<(f64, f64)>; 4] = std::array::from_fn(|a| {
        let b = (a + 1) % 4;
        (above[a] != above[b]).then(|| crossing(p[a], p[b], v[a], v[b], level))
    });
    let saddle = above[0] == above[2] && above[1] == above[3] && above[0] != above[1];
    if saddle {
        let centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        let joined = centre >= level;
        // The corners cut off by the segments: the below ones if the above corners are
        // joined, else the above ones. Corner c is cut off by the segment from the crossing on
        // its incoming edge (c − 1 → c) to the one on its outgoing edge (c → c + 1).
        let mut len = 0.0;
        let mut cut = 0.0;
        for c in 0..4 {
            if above[c] != joined {
                let ein = e[(c + 3) % 4].expect("saddle edges are all cut");
                let eout = e[c].expect("saddle edges are all cut");
                len += dist(ein, eout);
                cut += 0.5 * tri2(p[c], eout, ein).abs();
            }
        }
        let full = (p[1].0 - p[0].0) * (p[3].1 - p[0].1);
        let area = if joined { full - cut } else { cut };
        return (len, area);
    }
    // One connected piece above and one below: walk the cell boundary counter-clockwise,
    // keeping the above corners and the two crossings; the polygon is the part above.
    let mut poly = [(0.0, 0.0); 6];
    let mut n = 0;
    let mut ends = [(0.0, 0.0); 2];
    let mut m = 0;
    for c in 0..4 {
        if above[c] {
            poly[n] = p[c];
            n += 1;
        }
        if let Some(q) = e[c] {
            poly[n] = q;
            n += 1;
            ends[m] = q;
            m += 1;
        }
    }
    debug_assert_eq!(m, 2);
    let mut twice = 0.0;
    for a in 0..n {
        let b = (a + 1) % n;
        twice += poly[a].0 * poly[b].1 - poly[b].0 * poly[a].1;
    }
    (dist(ends[0], ends[1]), 0.5 * twice.abs())
}

/// The Shepard-normalised colour function of one phase, Σ_j V_j χ_j W / Σ_j V_j W, on nodes
/// of spacing dx/2 covering the phase's box grown by two support radii.
struct ColourGrid {
    colour: Vec<f64>,
    nx: usize,
    nz: usize,
    x0: f64,
    z0: f64,
    s: f64,
}

impl ColourGrid {
    /// The grid over `bbox` (xmin, zmin, xmax, zmax) of the phase, summing over `fluid` in its
    /// order.
    fn new<K: Kernel>(
        kernel: &K,
        ps: &Particles,
        fluid: &[usize],
        phase: u8,
        dx: f64,
        bbox: (f64, f64, f64, f64),
    ) -> Self {
        let (xmin, zmin, xmax, zmax) = bbox;
        let rs = kernel.support_radius();
        let s = 0.5 * dx;
        let margin = 2.0 * rs;
        let x0 = xmin - margin;
        let z0 = zmin - margin;
        let nx = ((xmax + margin - x0) / s).ceil() as usize + 1;
        let nz = ((zmax + margin - z0) / s).ceil() as usize + 1;
        let mut num = vec![0.0; nx * nz];
        let mut den = vec![0.0; nx * nz];
        let rs2 = rs * rs;
        let inv_s = 1.0 / s;
        for &j in fluid {
            let (xj, zj) = (ps.x[j], ps.z[j]);
            // Node index ranges of the support's bounding box, clamped to the grid.
            let lo_i = ((xj - rs - x0) * inv_s).ceil().max(0.0);
            let hi_i = ((xj + rs - x0) * inv_s).floor().min((nx - 1) as f64);
            let lo_k = ((zj - rs - z0) * inv_s).ceil().max(0.0);
            let hi_k = ((zj + rs - z0) * inv_s).floor().min((nz - 1) as f64);
            // Also rejects NaN positions (every comparison false).
            if !(lo_i <= hi_i && lo_k <= hi_k) {
                continue;
            }
            let vol = ps.mass[j] / ps.rho[j];
            let chi = if ps.phase[j] == phase { 1.0 } else { 0.0 };
            let (lo_i, hi_i, lo_k, hi_k) =
                (lo_i as usize, hi_i as usize, lo_k as usize, hi_k as usize);
            for k in lo_k..=hi_k {
                let dz = z0 + k as f64 * s - zj;
                let dz2 = dz * dz;
                if dz2 >= rs2 {
                    continue;
                }
                let row = nx * k;
                for i in lo_i..=hi_i {
                    let ddx = x0 + i as f64 * s - xj;
                    let r2 = ddx * ddx + dz2;
                    if r2 < rs2 {
                        let vw = vol * kernel.w(r2.sqrt());
                        den[row + i] += vw;
                        num[row + i] += chi * vw;
                    }
                }
            }
        }
        for (c, &d) in num.iter_mut().zip(&den) {
            *c = if d > 0.0 { *c / d } else { 0.0 };
        }
        ColourGrid {
            colour: num,
            nx,
            nz,
            x0,
            z0,
            s,
        }
    }
}

/// Diagnostics of phase `phase` at time `t` (see the module documentation); `dx` is the
/// initial particle spacing (the colour grid has spacing dx/2) and `kernel` the smoothing
/// kernel of the colour function.
///
/// # Panics
///
/// If `dx` is not positive and finite.
pub fn phase_stats<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    phase: u8,
    dx: f64,
    t: f64,
) -> PhaseStats {
    assert!(dx > 0.0 && dx.is_finite(), "dx must be positive and finite");
    // Fluid particles in ascending id: every sum below runs in this order.
    let mut fluid: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .collect();
    fluid.sort_unstable_by_key(|&i| ps.id[i]);

    let mut st = PhaseStats {
        t,
        x_centre: 0.0,
        z_centre: 0.0,
        rise_velocity: 0.0,
        top: 0.0,
        area: 0.0,
        contour_area: 0.0,
        perimeter: 0.0,
        circularity: 0.0,
        particles: 0,
    };
    let (mut m, mut mx, mut mz, mut mvz) = (0.0, 0.0, 0.0, 0.0);
    let mut top = f64::NEG_INFINITY;
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut zmin, mut zmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for &i in &fluid {
        if ps.phase[i] != phase {
            continue;
        }
        st.particles += 1;
        m += ps.mass[i];
        mx += ps.mass[i] * ps.x[i];
        mz += ps.mass[i] * ps.z[i];
        mvz += ps.mass[i] * ps.vz[i];
        st.area += ps.mass[i] / ps.rho[i];
        top = top.max(ps.z[i]);
        xmin = xmin.min(ps.x[i]);
        xmax = xmax.max(ps.x[i]);
        zmin = zmin.min(ps.z[i]);
        zmax = zmax.max(ps.z[i]);
    }
    if st.particles == 0 {
        return st;
    }
    if m > 0.0 {
        st.x_centre = mx / m;
        st.z_centre = mz / m;
        st.rise_velocity = mvz / m;
    }
    st.top = top;
    if !(xmin.is_finite() && xmax.is_finite() && zmin.is_finite() && zmax.is_finite()) {
        return st;
    }

    let grid = ColourGrid::new(kernel, ps, &fluid, phase, dx, (xmin, zmin, xmax, zmax));
    let contour = contour_of_grid(
        &grid.colour,
        grid.nx,
        grid.nz,
        grid.x0,
        grid.z0,
        grid.s,
        0.5,
    );
    st.contour_area = contour.area;
    st.perimeter = contour.perimeter;
    if contour.perimeter > 0.0 {
        st.circularity = 2.0 * (std::f64::consts::PI * contour.area).sqrt() / contour.perimeter;
    }
    st
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernels::WendlandC2;
    use sph_physics::NewParticle;
    use std::f64::consts::PI;

    fn field(n: usize, x0: f64, s: f64, f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
        let mut v = Vec::with_capacity(n * n);
        for k in 0..n {
            for i in 0..n {
                v.push(f(x0 + i as f64 * s, x0 + k as f64 * s));
            }
        }
        v
    }

    #[test]
    fn contour_of_a_circle() {
        let r = 1.0;
        let s = r / 20.0;
        let (cx, cz) = (0.013, -0.021);
        let n = 61;
        let x0 = -1.5;
        let v = field(n, x0, s, |x, z| {
            let d = (x - cx).hypot(z - cz);
            (0.5 + (r - d) / (4.0 * s)).clamp(0.0, 1.0)
        });
        let c = contour_of_grid(&v, n, n, x0, x0, s, 0.5);
        let ep = c.perimeter / (2.0 * PI * r) - 1.0;
        let ea = c.area / (PI * r * r) - 1.0;
        assert!(ep.abs() < 0.005, "perimeter error {ep}");
        assert!(ea.abs() < 0.005, "area error {ea}");
        // Second order: both errors are far below 0.5 % at 20 nodes per radius.
        assert!(ep.abs() < 1e-3 && ea.abs() < 1e-3, "{ep} {ea}");

        // A tanh profile gives the same.
        let v = field(n, x0, s, |x, z| {
            let d = (x - cx).hypot(z - cz);
            0.5 + 0.5 * ((r - d) / (2.0 * s)).tanh()
        });
        let c = contour_of_grid(&v, n, n, x0, x0, s, 0.5);
        assert!((c.perimeter / (2.0 * PI * r) - 1.0).abs() < 0.005);
        assert!((c.area / (PI * r * r) - 1.0).abs() < 0.005);
    }

    #[test]
    fn contour_of_a_square() {
        let a = 1.0;
        // Marching squares cut the square's corners (a sharp corner is below the grid's
        // resolution): the perimeter error is first order, about −0.37·s/a (−1.9 % at
        // a/s = 20); at a/s = 100 it is well within 1 %.
        let s = a / 100.0;
        let (cx, cz) = (0.0017, 0.0009);
        let n = 161;
        let x0 = -0.8;
        let v = field(n, x0, s, |x, z| {
            let d = (x - cx).abs().max((z - cz).abs());
            (0.5 + (0.5 * a - d) / (4.0 * s)).clamp(0.0, 1.0)
        });
        let c = contour_of_grid(&v, n, n, x0, x0, s, 0.5);
        let ep = c.perimeter / (4.0 * a) - 1.0;
        let ea = c.area / (a * a) - 1.0;
        assert!(ep.abs() < 0.01, "perimeter error {ep}");
        assert!(ea.abs() < 0.01, "area error {ea}");
    }

    #[test]
    fn contour_of_empty_and_edge_fields() {
        let z = vec![0.0; 100];
        assert_eq!(
            contour_of_grid(&z, 10, 10, 0.0, 0.0, 0.1, 0.5),
            Contour {
                perimeter: 0.0,
                area: 0.0
            }
        );
        assert_eq!(contour_of_grid(&[], 0, 0, 0.0, 0.0, 0.1, 0.5).area, 0.0);
        assert_eq!(contour_of_grid(&[1.0], 1, 1, 0.0, 0.0, 0.1, 0.5).area, 0.0);
        // All above: the whole grid, no contour.
        let c = contour_of_grid(&[1.0; 100], 10, 10, 0.0, 0.0, 0.1, 0.5);
        assert_eq!(c.perimeter, 0.0);
        assert!((c.area - 0.81).abs() < 1e-12);
        // A disc centred on the grid's corner: a quarter disc, cut by the border.
        let s = 0.05;
        let v = field(41, 0.0, s, |x, z| {
            (0.5 + (1.0 - x.hypot(z)) / (4.0 * s)).clamp(0.0, 1.0)
        });
        let c = contour_of_grid(&v, 41, 41, 0.0, 0.0, s, 0.5);
        assert!((c.perimeter / (0.5 * PI) - 1.0).abs() < 0.005, "{c:?}");
        assert!((c.area / (0.25 * PI) - 1.0).abs() < 0.005, "{c:?}");
        // A field of one row: no cells.
        let c = contour_of_grid(&[1.0, 0.0, 1.0], 3, 1, 0.0, 0.0, 0.1, 0.5);
        assert_eq!(c.perimeter, 0.0);
    }

    #[test]
    fn saddle_cells_follow_the_centre_value() {
        // One cell (values[i + 2k]), corners above at lower left and upper right.
        let s = 1.0;
        // Centre 0.55 ≥ 0.5: joined, hexagon; corners 1 and 3 cut off.
        let c = contour_of_grid(&[1.0, 0.1, 0.1, 1.0], 2, 2, 0.0, 0.0, s, 0.5);
        // Crossings at t = 0.5/0.9 from the above corners: cut-off triangles of legs 4/9.
        let leg = 1.0 - 0.5 / 0.9;
        assert!((c.area - (1.0 - leg * leg)).abs() < 1e-12, "{c:?}");
        assert!((c.perimeter - 2.0 * leg * 2f64.sqrt()).abs() < 1e-12);
        // Centre 0.45 < 0.5: separate; two triangles at the above corners.
        let c = contour_of_grid(&[0.9, 0.0, 0.0, 0.9], 2, 2, 0.0, 0.0, s, 0.5);
        let leg = 0.4 / 0.9;
        assert!((c.area - leg * leg).abs() < 1e-12, "{c:?}");
        assert!((c.perimeter - 2.0 * leg * 2f64.sqrt()).abs() < 1e-12);
    }

    const RHO0: f64 = 1000.0;
    const DX: f64 = 0.01;

    fn particle(x: f64, z: f64, phase: u8, kind: Kind) -> NewParticle {
        NewParticle {
            x,
            z,
            vx: 0.0,
            vz: 0.1 * x,
            rho: RHO0,
            mass: RHO0 * DX * DX,
            phase,
            kind,
            flags: 0,
            body: 0,
            normal: (0.0, 0.0),
            ghost: (0.0, 0.0),
        }
    }

    /// A 1×1 box of fluid on a lattice of spacing DX, phase 1 where `inside`.
    fn box_of(inside: impl Fn(f64, f64) -> bool) -> (Particles, usize) {
        let mut ps = Particles::default();
        let mut n1 = 0;
        let n = (1.0 / DX).round() as usize;
        for k in 0..n {
            for i in 0..n {
                let (x, z) = ((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX);
                let phase = u8::from(inside(x, z));
                n1 += phase as usize;
                ps.push(particle(x, z, phase, Kind::Fluid));
            }
        }
        (ps, n1)
    }

    fn kernel() -> WendlandC2 {
        WendlandC2::new(1.3011 * DX)
    }

    #[test]
    fn disc_of_oil_is_round() {
        let r = 0.25;
        let (ps, n1) = box_of(|x, z| (x - 0.5).hypot(z - 0.5) < r);
        let st = phase_stats(&kernel(), &ps, 1, DX, 1.5);
        eprintln!("disc: {st:?}");
        assert_eq!(st.t, 1.5);
        assert_eq!(st.particles, n1);
        assert!(
            st.circularity > 0.98 && st.circularity < 1.005,
            "circularity {}",
            st.circularity
        );
        let ea = st.contour_area / (PI * r * r) - 1.0;
        assert!(ea.abs() < 0.02, "contour area error {ea}");
        assert!((st.x_centre - 0.5).abs() < DX / 10.0, "{st:?}");
        assert!((st.z_centre - 0.5).abs() < DX / 10.0, "{st:?}");
        let lattice = n1 as f64 * DX * DX;
        assert!((st.area / lattice - 1.0).abs() < 0.01, "{st:?}");
        assert!((st.top - 0.75).abs() < DX, "{st:?}");
        assert!(st.rise_velocity.abs() > 0.0 && (st.rise_velocity - 0.05).abs() < 1e-9);
        // The surrounding phase 0: its contour is the box's outline (the colour is 1 up to
        // the last particles and beyond, Shepard-normalised) plus the hole around the disc.
        let st0 = phase_stats(&kernel(), &ps, 0, DX, 1.5);
        assert_eq!(st0.particles, ps.len() - n1);
        assert!((st0.area - (1.0 - lattice)).abs() < 1e-9);
    }

    #[test]
    fn square_block_has_square_circularity() {
        let (ps, n1) = box_of(|x, z| (x - 0.5).abs() < 0.2 && (z - 0.5).abs() < 0.2);
        assert_eq!(n1, 40 * 40);
        let st = phase_stats(&kernel(), &ps, 1, DX, 0.0);
        eprintln!("square: {st:?}");
        let square = PI.sqrt() / 2.0;
        assert!(
            (st.circularity - square).abs() < 0.02,
            "circularity {} vs {square}",
            st.circularity
        );
        assert!((st.contour_area / 0.16 - 1.0).abs() < 0.02, "{st:?}");
    }

    #[test]
    fn wall_particles_take_no_part() {
        let (mut ps, _) = box_of(|x, z| (x - 0.5).hypot(z - 0.5) < 0.25);
        let before = phase_stats(&kernel(), &ps, 1, DX, 0.0);
        // Walls of phase 0 and 1 around and inside the block change nothing.
        for i in 0..100 {
            let x = (i as f64 + 0.5) * DX;
            ps.push(particle(x, -0.5 * DX, 0, Kind::Boundary));
            ps.push(particle(x, 0.5, 1, Kind::Boundary));
        }
        assert_eq!(phase_stats(&kernel(), &ps, 1, DX, 0.0), before);
    }

    #[test]
    fn empty_phase_gives_zeros() {
        let (ps, _) = box_of(|_, _| false);
        let st = phase_stats(&kernel(), &ps, 1, DX, 2.0);
        assert_eq!(st.particles, 0);
        assert_eq!(
            st.row(),
            vec![2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(st.row().len(), CSV_HEADER.len());
    }

    #[test]
    fn independent_of_array_order() {
        let (mut ps, _) = box_of(|x, z| (x - 0.45).hypot(z - 0.55) < 0.2);
        // Perturb positions and densities so that the sums are sensitive to their order.
        for i in 0..ps.len() {
            let a = (i as f64 * 0.618_033_988_749).fract() - 0.5;
            let b = (i as f64 * 0.414_213_562_373).fract() - 0.5;
            ps.x[i] += 0.2 * DX * a;
            ps.z[i] += 0.2 * DX * b;
            ps.rho[i] *= 1.0 + 0.01 * a * b;
            ps.vz[i] = a - b;
        }
        let before = phase_stats(&kernel(), &ps, 1, DX, 0.3);
        // A pseudo-random permutation (Fisher–Yates with an LCG).
        let n = ps.len();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        for i in (1..n).rev() {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let j = (state >> 33) as usize % (i + 1);
            order.swap(i, j);
        }
        ps.permute(&order, false);
        assert_ne!(ps.id[0], 0);
        let after = phase_stats(&kernel(), &ps, 1, DX, 0.3);
        let bits = |s: &PhaseStats| -> Vec<u64> { s.row().iter().map(|v| v.to_bits()).collect() };
        assert_eq!(bits(&before), bits(&after));
        assert_eq!(before, after);
    }

    /// Timing at 50k particles: `cargo test --release -p sph-cli --lib phase_diagnostics --
    /// --ignored --nocapture`.
    #[test]
    #[ignore]
    fn timing_50k() {
        let mut ps = Particles::default();
        // 500 × 100 lattice, phase 1 in the upper half (a layer of oil over water).
        for k in 0..100 {
            for i in 0..500 {
                let (x, z) = ((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX);
                ps.push(particle(x, z, u8::from(k >= 50), Kind::Fluid));
            }
        }
        for phase in [0, 1] {
            let t0 = std::time::Instant::now();
            let st = phase_stats(&kernel(), &ps, phase, DX, 0.0);
            eprintln!("phase {phase}: {:?} in {:?}", st, t0.elapsed());
        }
    }
}
