//! Surface tension by the continuum surface force of Morris (2000), "Simulating surface
//! tension with smoothed particle hydrodynamics", Int. J. Numer. Meth. Fluids 33, 333–353, in
//! the form of model.md §1, eq. (9)–(18), with its corrections:
//!
//! - colour c = 1 for the reference phase (phase 0, water), 0 for every other phase;
//! - normal (13) from the RAW colours: n_i = Σ_j V_j (c_j − c_i) ∇_i W_ij over fluid
//!   neighbours (walls take no part), so same-phase neighbours add nothing and no false
//!   normal appears at a free surface or a wall;
//! - filter (15)–(16), ε = 0.01/h: N_i = 1 if |n_i| > ε, else 0; n̂_i = n_i/|n_i| where N_i = 1;
//! - curvature (17) with min(N_i, N_j), divided as Morris does by Σ_j min(N_i, N_j) V_j W_ij:
//!   κ_i = Σ_j min(N_i,N_j) V_j (n̂_j − n̂_i)·∇_i W_ij / Σ_j min(N_i,N_j) V_j W_ij;
//! - acceleration (18): a_s,i = −(σ/ρ_i) κ_i n_i.
//!
//! For an oil drop in water n points from the oil to the water, ∇·n̂ = +1/R, and (18) pulls
//! both sides of the interface towards the drop's centre (model.md's sign check). The three
//! sweeps gather per particle in the cell list's fixed order, like the force loop.

use crate::forces::{Rates, Workspace};
use crate::params::Params;
use crate::particles::{Kind, Particles};
use crate::terms::PostTerm;
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::{CellList, Rows};

/// Scratch and result of the surface-tension sweeps, indexed like the particles.
#[derive(Clone, Debug, Default)]
pub struct Csf {
    /// n_i of (13).
    pub normal: Vec<[f64; 2]>,
    /// κ_i of (17) (1/m), 0 where N_i = 0.
    pub curvature: Vec<f64>,
    /// a_s,i of (18) (m/s²).
    pub accel: Vec<[f64; 2]>,
    /// Fluid particles of each phase before each sorted index ([`PhaseCounts`]).
    counts: PhaseCounts,
}

/// Prefix counts of the fluid particles of each phase in sorted order: `before[p][k]` fluid
/// particles of phase p have sorted index < k. With them a particle learns in O(rows) whether
/// any fluid of another phase lies in its neighbour rows; if none does, its normal (13) is
/// exactly zero (every pair of the scan would be skipped), so the scan is not made. In a tank
/// of water with one oil slick that is nearly every particle.
#[derive(Clone, Debug, Default)]
struct PhaseCounts {
    before: Vec<Vec<u32>>,
}

impl PhaseCounts {
    /// Recounts for the current (sorted) particles.
    fn update(&mut self, ps: &Particles) {
        let n = ps.len();
        let phases = ps
            .phase
            .iter()
            .zip(&ps.kind)
            .filter(|(_, &k)| k == Kind::Fluid)
            .map(|(&p, _)| p as usize + 1)
            .max()
            .unwrap_or(0);
        self.before.resize_with(phases, Vec::new);
        for (p, before) in self.before.iter_mut().enumerate() {
            before.clear();
            before.reserve(n + 1);
            let mut c = 0u32;
            before.push(0);
            for (&ph, &k) in ps.phase.iter().zip(&ps.kind) {
                c += u32::from(k == Kind::Fluid && ph as usize == p);
                before.push(c);
            }
        }
    }

    /// Whether the rows hold a fluid particle of a phase other than `phase`.
    #[inline]
    fn other_phase_in(&self, phase: u8, rows: &Rows) -> bool {
        self.before.iter().enumerate().any(|(p, before)| {
            p != phase as usize
                && rows
                    .iter()
                    .any(|r| r.end > r.start && before[r.end] > before[r.start])
        })
    }
}

/// Colour of a particle: 1 for fluid of phase 0, 0 for other fluid phases.
#[inline(always)]
fn colour(phase: u8) -> f64 {
    if phase == 0 {
        1.0
    } else {
        0.0
    }
}

/// Runs the three sweeps for surface-tension coefficient `sigma` (N/m). `cells` must be sorted
/// on the current positions.
pub fn surface_tension<K: Kernel>(
    kernel: &K,
    sigma: f64,
    ps: &Particles,
    cells: &CellList,
    out: &mut Csf,
) {
    let n = ps.len();
    let eps = 0.01 / kernel.h();
    // (13)
    out.counts.update(ps);
    let counts = &out.counts;
    out.normal.resize(n, [0.0; 2]);
    const CHUNK: usize = 256;
    out.normal
        .par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(c, chunk)| {
            // Consecutive particles of one cell share their rows and, mostly, their phase:
            // the rows and the test for another phase are made once per (cell, phase).
            let mut last = (usize::MAX, u8::MAX);
            let mut rows = Rows::default();
            let mut other = false;
            for (k, ni) in chunk.iter_mut().enumerate() {
                let i = c * CHUNK + k;
                if ps.kind[i] != Kind::Fluid {
                    *ni = [0.0; 2];
                    continue;
                }
                let key = (cells.cell_of(i), ps.phase[i]);
                if key != last {
                    rows = cells.rows_of(key.0);
                    other = counts.other_phase_in(key.1, &rows);
                    last = key;
                }
                *ni = if other {
                    normal(kernel, ps, &rows, i)
                } else {
                    [0.0; 2]
                };
            }
        });
    // (15)–(16)
    let unit: Vec<Option<[f64; 2]>> = out
        .normal
        .par_iter()
        .with_min_len(4096)
        .map(|&[x, z]| {
            let m = (x * x + z * z).sqrt();
            (m > eps).then(|| [x / m, z / m])
        })
        .collect();
    // (17), normalised
    out.curvature.resize(n, 0.0);
    out.curvature
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, ki)| *ki = curvature(kernel, ps, cells, &unit, i));
    // (18)
    let Csf {
        normal,
        curvature,
        accel,
        ..
    } = out;
    accel.resize(n, [0.0; 2]);
    accel
        .par_iter_mut()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, a)| {
            let k = curvature[i];
            let [nx, nz] = normal[i];
            let s = -sigma / ps.rho[i] * k;
            *a = [s * nx, s * nz];
        });
}

/// n_i of (13) of fluid particle `i` from the raw colours of its fluid neighbours of other
/// phases in `rows` (walls take no part). The caller skips the particles whose rows hold no
/// other phase ([`PhaseCounts`]): their normal is zero.
#[inline(always)]
fn normal<K: Kernel>(kernel: &K, ps: &Particles, rows: &Rows, i: usize) -> [f64; 2] {
    let r2max = kernel.support_radius().powi(2);
    let fluid = |j: usize| ps.kind[j] == Kind::Fluid;
    let ci = colour(ps.phase[i]);
    let (xi, zi) = (ps.x[i], ps.z[i]);
    let mut nx = 0.0;
    let mut nz = 0.0;
    for r in rows.iter().cloned() {
        for j in r {
            if !fluid(j) || ps.phase[j] == ps.phase[i] {
                continue;
            }
            let (dx, dz) = (xi - ps.x[j], zi - ps.z[j]);
            let r2 = dx * dx + dz * dz;
            if r2 >= r2max {
                continue;
            }
            let f = kernel.grad_factor_within(r2.sqrt());
            let s = ps.mass[j] / ps.rho[j] * (colour(ps.phase[j]) - ci) * f;
            nx += s * dx;
            nz += s * dz;
        }
    }
    [nx, nz]
}

/// κ_i of (17), normalised, from the unit normals `unit` (None where N = 0).
#[inline(always)]
fn curvature<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    cells: &CellList,
    unit: &[Option<[f64; 2]>],
    i: usize,
) -> f64 {
    let r2max = kernel.support_radius().powi(2);
    let fluid = |j: usize| ps.kind[j] == Kind::Fluid;
    let Some([uxi, uzi]) = unit[i] else {
        return 0.0;
    };
    if !fluid(i) {
        return 0.0;
    }
    let (xi, zi) = (ps.x[i], ps.z[i]);
    let mut num = 0.0;
    let mut den = 0.0;
    for r in cells.particle_ranges(i) {
        for j in r {
            let Some([uxj, uzj]) = unit[j] else { continue };
            if !fluid(j) {
                continue;
            }
            let (dx, dz) = (xi - ps.x[j], zi - ps.z[j]);
            let r2 = dx * dx + dz * dz;
            if r2 >= r2max {
                continue;
            }
            let r = r2.sqrt();
            let vj = ps.mass[j] / ps.rho[j];
            let f = kernel.grad_factor_within(r);
            num += vj * ((uxj - uxi) * dx + (uzj - uzi) * dz) * f;
            den += vj * kernel.w(r);
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Morris surface tension as a post-pass term: the three sweeps into
/// [`Workspace::csf`], then a_s added to the accelerations. Present when σ > 0; the sweeps
/// run only with more than one phase, the capillary Δt limit always.
#[derive(Clone, Copy, Debug)]
pub struct MorrisSurfaceTension {
    sigma: f64,
    active: bool,
    dt_limit: f64,
}

impl MorrisSurfaceTension {
    /// The term for `Params::surface_tension`, if σ is set and positive.
    pub fn new(params: &Params) -> Option<Self> {
        let sigma = params.surface_tension.filter(|&s| s > 0.0)?;
        Some(MorrisSurfaceTension {
            sigma,
            active: params.phases.len() > 1,
            dt_limit: capillary_dt(params.rho0_min(), params.h, sigma),
        })
    }
}

impl PostTerm for MorrisSurfaceTension {
    fn apply<K: Kernel>(
        &self,
        kernel: &K,
        particles: &Particles,
        cells: &CellList,
        work: &mut Workspace,
        rates: &mut Rates,
    ) {
        if !self.active {
            return;
        }
        surface_tension(kernel, self.sigma, particles, cells, &mut work.csf);
        rates
            .ax
            .par_iter_mut()
            .zip(rates.az.par_iter_mut())
            .zip(work.csf.accel.par_iter())
            .with_min_len(4096)
            .for_each(|((a, b), s)| {
                *a += s[0];
                *b += s[1];
            });
    }

    fn dt_limit(&self) -> f64 {
        self.dt_limit
    }
}

/// The capillary time-step limit of Brackbill et al. (1992), model.md §2:
/// 0.25 √(ρ_min h³/(2π σ)).
pub fn capillary_dt(rho_min: f64, h: f64, sigma: f64) -> f64 {
    0.25 * (rho_min * h * h * h / (2.0 * std::f64::consts::PI * sigma)).sqrt()
}
