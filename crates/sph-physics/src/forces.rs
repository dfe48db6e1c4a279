//! The pair loop: each particle gathers its own rates (momentum eq. 6, continuity eq. 5')
//! from its neighbours in the cell list's fixed order, in parallel over particles with no
//! shared writes, so the result is bitwise the same for any number of threads.
//!
//! The loop knows no physics beyond the pair geometry and gravity: the terms are the types of [`crate::terms`], one per paper, assembled from [`Params`] by
//! [`crate::scheme::with_scheme`] into one tuple, for which [`pair_loop`] is monomorphised
//! (kernel × scheme), then the post terms (surface tension) run.
//!
//! # Adding a term
//!
//! 1. Write the term in its own file named after its paper, `src/<author><year>.rs`: a
//!    type holding its constants (per-phase tables built from [`Params`] in `new`) and
//!    `impl PairTerm` with `fluid_pair` and/or `wall_pair` (or `taken_wall_pair` for a wall
//!    model), adding to the [`Bracket`] of eq. (6) or to the
//!    [`Sums`]; `type Own` for what it precomputes per particle i;
//!    `dt_limit` if it limits Δt. A multi-sweep term implements
//!    [`PostTerm`] instead, with its scratch as a field of
//!    [`Workspace`]. Unit-test it in the same file.
//! 2. Declare the module in `src/lib.rs` (`pub mod <author><year>;`).
//! 3. If it is a case option, add its field or enum variant to `src/params.rs`.
//! 4. Register it: one line in `src/scheme.rs`, in [`crate::scheme::with_scheme`] (or a
//!    `match` arm of the option's stage there), at the place in the tuple where its
//!    floating-point order belongs (terms are called in tuple order; see [`crate::terms`]).
//! 5. Add a case to `examples/repro.rs` if the term changes what the harness covers.
//!
//! Nothing else changes: the loop, [`Rates`] and the integrator are generic over the scheme.

use crate::crespo2007::boundary_continuity;
use crate::morris2000::Csf;
use crate::params::{Params, PressureForm};
use crate::particles::{Kind, Particles};
use crate::scheme::{with_pressure_form, with_scheme, SchemeUser};
use crate::terms::{Bracket, Home, Pair, PairTerm, PostTerm, Sums};
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::{CellList, Rows};
use std::ops::Range;

/// Time derivatives of one evaluation, indexed like the particles.
#[derive(Clone, Debug)]
pub struct Rates {
    /// du_x/dt (m/s²), gravity included.
    pub ax: Vec<f64>,
    /// du_z/dt (m/s²), gravity included.
    pub az: Vec<f64>,
    /// dρ/dt (kg/m³/s).
    pub drho: Vec<f64>,
    /// The CFL condition's time scale: the smallest over particles i of h/(c0 + v_i), c0 of
    /// i's phase and v_i = max_j |h u_ij·r_ij/(r_ij² + η²)| (s; a min, so the same for any
    /// order of the particles and any thread count).
    pub dt_signal: f64,
    /// The smallest Δt limit of the scheme's terms (s; infinite if none).
    pub dt_limit: f64,
}

impl Default for Rates {
    fn default() -> Self {
        Rates {
            ax: Vec::new(),
            az: Vec::new(),
            drho: Vec::new(),
            dt_signal: f64::INFINITY,
            dt_limit: f64::INFINITY,
        }
    }
}

/// Scratch of the force evaluation, reused from one evaluation to the next: the packed
/// neighbour records and the post terms' buffers.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    /// What the loop reads of each neighbour, packed (see [`Nb`]), for one block of the
    /// loop at a time ([`pair_loop`]).
    nb: Vec<Nb>,
    /// Surface-tension sweeps (normals, curvature, a_s), when σ is set.
    pub csf: Csf,
}

impl Workspace {
    /// Heap bytes of the packed neighbour records (the surface-tension buffers are not
    /// counted, as before the split).
    pub fn heap_bytes(&self) -> usize {
        self.nb.capacity() * std::mem::size_of::<Nb>()
    }
}

/// What the pair loop reads of a neighbour j, packed into one record per particle, built once
/// per evaluation for each block of the loop (the block's particles and their neighbours):
/// one base pointer in the loop instead of a dozen (no register spills), and 1/ρ, V = m/ρ
/// and P V precomputed so the loop multiplies instead of dividing.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct Nb {
    /// Position x (m).
    pub x: f64,
    /// Position z (m).
    pub z: f64,
    /// Velocity x (m/s).
    pub vx: f64,
    /// Velocity z (m/s).
    pub vz: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// 1/ρ.
    pub inv_rho: f64,
    /// Volume V = m/ρ (m²).
    pub vol: f64,
    /// P V.
    pub pvol: f64,
    /// Mass m (kg/m).
    pub mass: f64,
    /// Boundary particle.
    pub wall: bool,
    /// Phase index.
    pub phase: u8,
    /// Flag bits.
    pub flags: u8,
    /// Body index.
    pub body: u16,
}

impl Rates {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        8 * (self.ax.capacity() + self.az.capacity() + self.drho.capacity())
    }

    fn resize(&mut self, n: usize) {
        self.ax.resize(n, 0.0);
        self.az.resize(n, 0.0);
        self.drho.resize(n, 0.0);
    }

    /// `n` zero rates, no signal-speed limit.
    fn zero(&mut self, n: usize) {
        for v in [&mut self.ax, &mut self.az, &mut self.drho] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.dt_signal = f64::INFINITY;
    }
}

/// Which parts of the scheme an evaluation runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parts {
    /// The pair loop, then the post terms adding to its accelerations.
    All,
    /// The pair loop only: [`Rates::dt_limit`] is the pair terms' limit.
    PairTerms,
    /// The post terms only (surface tension), into zeroed rates: the accelerations are the
    /// post terms' alone, dρ/dt is zero, [`Rates::dt_signal`] infinite and
    /// [`Rates::dt_limit`] the post terms' limit.
    PostTerms,
}

/// Evaluates the rates of the scheme's `parts` ([`Parts::All`] for all of them; the
/// dual-criteria integrator holds the post terms over an advective step,
/// [`crate::zhang_hu_adams2020`]) for the current state. `cells` must have been sorted on the
/// current positions and the particle arrays permuted accordingly.
pub fn compute_rates<K: Kernel>(
    kernel: &K,
    params: &Params,
    particles: &Particles,
    cells: &CellList,
    rates: &mut Rates,
    work: &mut Workspace,
    parts: Parts,
) {
    with_scheme(
        params,
        Evaluate {
            kernel,
            params,
            particles,
            cells,
            rates,
            work,
            parts,
        },
    );
}

/// Whether the scheme of `params` has a post term that adds anything (surface tension).
pub fn has_post_terms(params: &Params) -> bool {
    struct Ask;
    impl SchemeUser for Ask {
        type Output = bool;
        fn run<T: PairTerm, P: PostTerm>(self, _terms: T, post: P) -> bool {
            post.is_active()
        }
    }
    with_scheme(params, Ask)
}

/// One evaluation, run with the scheme [`with_scheme`] picks.
struct Evaluate<'a, K> {
    kernel: &'a K,
    params: &'a Params,
    particles: &'a Particles,
    cells: &'a CellList,
    rates: &'a mut Rates,
    work: &'a mut Workspace,
    parts: Parts,
}

impl<K: Kernel> SchemeUser for Evaluate<'_, K> {
    type Output = ();

    fn run<T: PairTerm, P: PostTerm>(self, terms: T, post: P) {
        let Evaluate {
            kernel,
            params,
            particles,
            cells,
            rates,
            work,
            parts,
        } = self;
        if parts == Parts::PostTerms {
            rates.zero(particles.len());
        } else {
            pair_loop(
                kernel,
                params,
                particles,
                cells,
                rates,
                &mut work.nb,
                &terms,
            );
        }
        if parts == Parts::PairTerms {
            rates.dt_limit = terms.dt_limit();
        } else {
            post.apply(kernel, particles, cells, work, rates);
            rates.dt_limit = match parts {
                Parts::PostTerms => post.dt_limit(),
                _ => terms.dt_limit().min(post.dt_limit()),
            };
        }
    }
}

impl Nb {
    /// The record of particle `i` of `ps` (built as [`pack`] builds it, so the same to the
    /// bit as a packed one).
    #[inline(always)]
    pub fn of(ps: &Particles, i: usize) -> Nb {
        Columns::of(ps, i..i + 1).record(0)
    }
}

/// The arrays [`Nb`] is built from, sliced to one range of particles (so that a loop over
/// the range indexes them without a bounds check each).
struct Columns<'a> {
    x: &'a [f64],
    z: &'a [f64],
    vx: &'a [f64],
    vz: &'a [f64],
    rho: &'a [f64],
    p: &'a [f64],
    mass: &'a [f64],
    kind: &'a [Kind],
    phase: &'a [u8],
    flags: &'a [u8],
    body: &'a [u16],
}

impl<'a> Columns<'a> {
    #[inline(always)]
    fn of(ps: &'a Particles, r: Range<usize>) -> Self {
        Columns {
            x: &ps.x[r.clone()],
            z: &ps.z[r.clone()],
            vx: &ps.vx[r.clone()],
            vz: &ps.vz[r.clone()],
            rho: &ps.rho[r.clone()],
            p: &ps.p[r.clone()],
            mass: &ps.mass[r.clone()],
            kind: &ps.kind[r.clone()],
            phase: &ps.phase[r.clone()],
            flags: &ps.flags[r.clone()],
            body: &ps.body[r],
        }
    }

    /// The record of the range's particle `k`.
    #[inline(always)]
    fn record(&self, k: usize) -> Nb {
        let inv_rho = 1.0 / self.rho[k];
        let vol = self.mass[k] * inv_rho;
        Nb {
            x: self.x[k],
            z: self.z[k],
            vx: self.vx[k],
            vz: self.vz[k],
            rho: self.rho[k],
            inv_rho,
            vol,
            pvol: self.p[k] * vol,
            mass: self.mass[k],
            wall: self.kind[k] == Kind::Boundary,
            phase: self.phase[k],
            flags: self.flags[k],
            body: self.body[k],
        }
    }
}

/// Packs the records of the particles `span` into `nb` (`nb[k]` is particle `span.start + k`).
fn pack(ps: &Particles, span: Range<usize>, nb: &mut Vec<Nb>) {
    const PACK_CHUNK: usize = 2048;
    nb.resize(span.len(), Nb::default());
    let start = span.start;
    nb.par_chunks_mut(PACK_CHUNK)
        .enumerate()
        .for_each(|(c, out)| {
            let a = start + c * PACK_CHUNK;
            let cols = Columns::of(ps, a..a + out.len());
            for (k, q) in out.iter_mut().enumerate() {
                *q = cols.record(k);
            }
        });
}

/// Particles per block of the pair loop ([`pair_loop`]): at least [`MIN_BLOCK`], and four
/// cell rows' worth of particles (`n / nz` a row on average), so that the rows packed for a
/// block's neighbours below and above it (the grid's reach each side, 2 rows in the solver)
/// add about as many records as the block again at most.
fn block_len(n: usize, cells: &CellList) -> usize {
    let rows = cells.dims().1.max(1);
    (4 * n / rows).max(MIN_BLOCK).div_ceil(CHUNK) * CHUNK
}

/// The smallest block of the pair loop (particles).
const MIN_BLOCK: usize = 4096;

/// Fixed chunks of consecutive particles, the pair loop's unit of parallel work; particles of
/// one cell share their rows.
const CHUNK: usize = 256;

/// The particles the particles `block` (sorted order, not empty) can have as neighbours
/// ([`CellList::span_of_cells`]: the cells are sorted, so the span is contiguous).
fn neighbour_span(cells: &CellList, block: Range<usize>) -> Range<usize> {
    cells.span_of_cells(cells.cell_of(block.start), cells.cell_of(block.end - 1))
}

/// `rows` as indices into records packed from particle `off` on (empty rows stay empty).
#[inline]
fn local_rows(rows: Rows, off: usize) -> Rows {
    rows.map(|r| {
        if r.is_empty() {
            0..0
        } else {
            r.start - off..r.end - off
        }
    })
}

/// What one evaluation of the scheme `T` reads besides the neighbour rows.
struct Loop<'a, K, T> {
    kernel: &'a K,
    terms: &'a T,
    /// The packed records of particles `off..off + nb.len()`.
    nb: &'a [Nb],
    off: usize,
    ps: &'a Particles,
    c0: &'a [f64],
    r2max: f64,
    h: f64,
    eta2: f64,
    gravity: (f64, f64),
}

impl<'a, K: Kernel, T: PairTerm> Loop<'a, K, T> {
    /// The loop over the records `nb` of particles `off..`, with `c0` each phase's sound speed.
    #[allow(clippy::too_many_arguments)]
    fn new(
        kernel: &'a K,
        params: &Params,
        ps: &'a Particles,
        c0: &'a [f64],
        nb: &'a [Nb],
        off: usize,
        terms: &'a T,
    ) -> Self {
        let support = kernel.support_radius();
        Loop {
            kernel,
            terms,
            nb,
            off,
            ps,
            c0,
            r2max: support * support,
            h: params.h,
            eta2: params.eta2(),
            gravity: params.gravity,
        }
    }

    /// One particle's (a_x, a_z, dρ/dt, max signal speed), from its cell's neighbour rows
    /// (as indices into the packed records, [`local_rows`]).
    #[inline(always)]
    fn particle(&self, i: usize, ranges: &Rows) -> [f64; 4] {
        let me = &self.nb[i - self.off];
        if me.wall {
            if !self.terms.wall_continuity() {
                return [0.0; 4];
            }
            return boundary_continuity(
                self.kernel,
                self.nb,
                me,
                ranges,
                self.r2max,
                self.h,
                self.eta2,
            );
        }
        let phase = me.phase as usize;
        let home = Home {
            i,
            nb: me,
            p: self.ps.p[i],
            phase,
            c0: self.c0[phase],
            particles: self.ps,
        };
        let own = self.terms.own(&home);
        let mut s = Sums::default();
        // The particle itself is visited: r = 0 gives no contribution to any sum.
        for r in ranges.iter().cloned() {
            let start = self.off + r.start;
            for (k, q) in self.nb[r].iter().enumerate() {
                self.pair(&home, &own, start + k, q, &mut s);
            }
        }
        let (gx, gz) = self.gravity;
        [s.ax + gx, s.az + gz, me.rho * s.cont + s.diff, s.signal]
    }

    /// Adds the pair (i, j) to `s` if j is within the support.
    #[inline(always)]
    fn pair(&self, home: &Home, own: &T::Own, j: usize, q: &Nb, s: &mut Sums) {
        let me = home.nb;
        let dx = me.x - q.x;
        let dz = me.z - q.z;
        let r2 = dx * dx + dz * dz;
        if r2 >= self.r2max {
            return;
        }
        let f = self.kernel.grad_factor_within(r2.sqrt());
        let ux = me.vx - q.vx;
        let uz = me.vz - q.vz;
        let udotr = ux * dx + uz * dz;
        let r2e = r2 + self.eta2;
        // One division for both 1/(r² + η²) and 2/(ρ_i + ρ_j).
        let (inv_r2e, inv_rho_mean) = if T::NEEDS_RHO_MEAN {
            let rs = me.rho + q.rho;
            let inv = 1.0 / (r2e * rs);
            (inv * rs, 2.0 * inv * r2e)
        } else {
            (1.0 / r2e, 0.0)
        };
        let xv = udotr * inv_r2e;
        let p = Pair {
            j,
            q,
            dx,
            dz,
            r2,
            f,
            ux,
            uz,
            udotr,
            inv_r2e,
            inv_rho_mean,
            xv,
        };
        if T::TAKES_WALL_PAIRS && q.wall {
            self.terms.taken_wall_pair(own, home, &p, s);
        } else {
            let mut b = Bracket::default();
            if q.wall {
                self.terms.wall_pair(own, home, &p, &mut b, s);
            } else {
                self.terms.fluid_pair(own, home, &p, &mut b, s);
            }
            let sc = -b.total * f;
            s.ax += sc * dx;
            s.az += sc * dz;
        }
    }
}

impl<K: Kernel, T: PairTerm> Loop<'_, K, T> {
    /// The force (N/m) boundary particle `k` receives from its fluid neighbours: minus the
    /// sum over fluid i of m_i times what the pair (i, k) adds to i's acceleration in
    /// [`Loop::pair`], with gauge pressures (P − P_b of each phase, `pb`) on both sides.
    /// The records are built one by one ([`Nb::of`]): the loop needs no packed ones.
    fn reaction(&self, k: usize, ranges: &Rows, pb: &[f64]) -> [f64; 2] {
        let mut qk = Nb::of(self.ps, k);
        qk.pvol = (self.ps.p[k] - pb[qk.phase as usize]) * qk.vol;
        let (mut fx, mut fz) = (0.0, 0.0);
        for r in ranges.iter().cloned() {
            for i in r {
                if self.ps.kind[i] == Kind::Boundary {
                    continue;
                }
                let me = &Nb::of(self.ps, i);
                let (dx, dz) = (me.x - qk.x, me.z - qk.z);
                if dx * dx + dz * dz >= self.r2max {
                    continue;
                }
                let phase = me.phase as usize;
                let home = Home {
                    i,
                    nb: me,
                    p: self.ps.p[i] - pb[phase],
                    phase,
                    c0: self.c0[phase],
                    particles: self.ps,
                };
                let own = self.terms.own(&home);
                let mut s = Sums::default();
                self.pair(&home, &own, k, &qk, &mut s);
                fx -= me.mass * s.ax;
                fz -= me.mass * s.az;
            }
        }
        [fx, fz]
    }
}

/// The force (N/m) each boundary particle of a body that `selected` picks receives from the
/// fluid in the current (sorted) state, as (particle index, [F_x, F_z]) in index order: the
/// reaction of every fluid–wall pair of the scheme's loop (see [`crate::monaghan2003`]),
/// its pressure gradient always in the symmetric form m_i m_k (P_i + P_k)/(ρ_i ρ_k) ∇W.
///
/// The difference form (and the tensile control where it takes the difference) drops the
/// particle's own pressure from the bracket, which is what makes the fluid's acceleration exact
/// for a uniform pressure; but the load on a body is the integral of the pressure itself over
/// its surface, and the reaction of a difference bracket, m_i m_k (P_k − P_i)/(ρ_i ρ_k) ∇W,
/// holds only the pressure's change across the pair: a body floating in still water would feel
/// no buoyancy and sink. So under those forms the fluid–body momentum exchange is not exact
/// (the difference form does not conserve momentum within the fluid either).
pub fn wall_reactions<K: Kernel>(
    kernel: &K,
    params: &Params,
    ps: &Particles,
    cells: &CellList,
    selected: &(dyn Fn(u16) -> bool + Sync),
) -> Vec<(usize, [f64; 2])> {
    with_pressure_form(
        params,
        PressureForm::Symmetric,
        Reactions {
            kernel,
            params,
            ps,
            cells,
            selected,
        },
    )
}

/// [`wall_reactions`], run with the scheme [`with_pressure_form`] picks.
struct Reactions<'a, K> {
    kernel: &'a K,
    params: &'a Params,
    ps: &'a Particles,
    cells: &'a CellList,
    selected: &'a (dyn Fn(u16) -> bool + Sync),
}

impl<K: Kernel> SchemeUser for Reactions<'_, K> {
    type Output = Vec<(usize, [f64; 2])>;

    fn run<T: PairTerm, P: PostTerm>(self, terms: T, _post: P) -> Self::Output {
        let Reactions {
            kernel,
            params,
            ps,
            cells,
            selected,
        } = self;
        let c0: Vec<f64> = params.phases.iter().map(|p| p.eos.c0).collect();
        let lp = Loop::new(kernel, params, ps, &c0, &[], 0, &terms);
        let pb: Vec<f64> = params.phases.iter().map(|p| p.eos.pb).collect();
        let chosen: Vec<usize> = (0..ps.len())
            .filter(|&k| ps.kind[k] == Kind::Boundary && selected(ps.body[k]))
            .collect();
        chosen
            .par_iter()
            .with_min_len(64)
            .map(|&k| (k, lp.reaction(k, &cells.rows_of(cells.cell_of(k)), &pb)))
            .collect()
    }
}

/// The loop, monomorphised over the kernel and the scheme `T`, so the chosen combination of
/// terms runs with no dead branches. Fills `rates` (not the post terms' part).
pub fn pair_loop<K: Kernel, T: PairTerm>(
    kernel: &K,
    params: &Params,
    ps: &Particles,
    cells: &CellList,
    rates: &mut Rates,
    nb: &mut Vec<Nb>,
    terms: &T,
) {
    blocked_pair_loop(
        kernel,
        params,
        ps,
        cells,
        rates,
        nb,
        terms,
        block_len(ps.len(), cells),
    );
}

/// [`pair_loop`] in blocks of `block` particles (a multiple of [`CHUNK`]).
#[allow(clippy::too_many_arguments)]
fn blocked_pair_loop<K: Kernel, T: PairTerm>(
    kernel: &K,
    params: &Params,
    ps: &Particles,
    cells: &CellList,
    rates: &mut Rates,
    nb: &mut Vec<Nb>,
    terms: &T,
    block: usize,
) {
    let n = ps.len();
    rates.resize(n);
    let c0: Vec<f64> = params.phases.iter().map(|p| p.eos.c0).collect();
    let Rates {
        ax,
        az,
        drho,
        dt_signal,
        ..
    } = rates;
    *dt_signal = f64::INFINITY;
    let h = params.h;
    // Block after block, the records of the block's possible neighbours are packed and the
    // block's particles evaluated in parallel: the records take a block's memory, not the
    // whole set's, and each particle's sums are the same whatever the blocks.
    let mut lo = 0;
    while lo < n {
        let hi = (lo + block).min(n);
        let span = neighbour_span(cells, lo..hi);
        pack(ps, span.clone(), nb);
        let off = span.start;
        let lp = Loop::new(kernel, params, ps, &c0, nb, off, terms);
        let speed = ax[lo..hi]
            .par_chunks_mut(CHUNK)
            .zip(az[lo..hi].par_chunks_mut(CHUNK))
            .zip(drho[lo..hi].par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((oax, oaz), odr))| {
                let base = lo + c * CHUNK;
                let mut last = usize::MAX;
                let mut ranges: Rows = Default::default();
                let mut speed = 0.0f64;
                for k in 0..oax.len() {
                    let i = base + k;
                    let cell = cells.cell_of(i);
                    if cell != last {
                        ranges = local_rows(cells.rows_of(cell), off);
                        last = cell;
                    }
                    let [a, b, d, v] = lp.particle(i, &ranges);
                    oax[k] = a;
                    oaz[k] = b;
                    odr[k] = d;
                    speed = speed.max(c0[ps.phase[i] as usize] + v);
                }
                speed
            })
            .reduce(|| 0.0, f64::max);
        // min_i h/s_i = h/max_i s_i to the bit (a rounded division is monotone in s), with
        // one division a block
        *dt_signal = dt_signal.min(h / speed);
        lo = hi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::two_phases_over_a_wall;
    use sph_kernels::WendlandC2;

    /// The scheme's loop in blocks of `block` particles.
    struct InBlocks<'a> {
        kernel: &'a WendlandC2,
        params: &'a Params,
        ps: &'a Particles,
        cells: &'a CellList,
        block: usize,
    }

    impl SchemeUser for InBlocks<'_> {
        type Output = Rates;

        fn run<T: PairTerm, P: PostTerm>(self, terms: T, _post: P) -> Rates {
            let (mut rates, mut nb) = (Rates::default(), Vec::new());
            let InBlocks {
                kernel,
                params,
                ps,
                cells,
                block,
            } = self;
            blocked_pair_loop(
                kernel, params, ps, cells, &mut rates, &mut nb, &terms, block,
            );
            assert!(
                nb.len() < ps.len() || block >= ps.len(),
                "a block packs less than all"
            );
            rates
        }
    }

    #[test]
    fn the_blocks_do_not_change_the_rates() {
        // Two phases over a wall, jittered, moving: 1 800 fluid and 198 boundary particles.
        let (list, p) = two_phases_over_a_wall(60, 30, 11, |_, z| z > 0.2);
        let mut ps = Particles::default();
        for q in list {
            ps.push(q);
        }
        for q in 0..ps.len() {
            ps.p[q] = p.phases[ps.phase[q] as usize].eos.pressure(ps.rho[q]);
        }
        let kernel = WendlandC2::new(p.h);
        let b = sph_neighbours::Bounds::of_points(&ps.x, &ps.z, 0.0);
        let mut cells = CellList::with_reach(b, kernel.support_radius(), 2);
        let order = cells.sort(&ps.x, &ps.z, &ps.id).to_vec();
        ps.permute(&order, false);
        let rates = |block| {
            with_scheme(
                &p,
                InBlocks {
                    kernel: &kernel,
                    params: &p,
                    ps: &ps,
                    cells: &cells,
                    block,
                },
            )
        };
        let whole = rates(ps.len().div_ceil(CHUNK) * CHUNK);
        assert!(whole.ax.iter().any(|&a| a != 0.0));
        assert!(
            whole.dt_signal < p.h / 20.0,
            "some pair adds to the signal speed"
        );
        for block in [CHUNK, 3 * CHUNK] {
            let r = rates(block);
            assert_eq!(r.ax, whole.ax, "block {block}");
            assert_eq!(r.az, whole.az, "block {block}");
            assert_eq!(r.drho, whole.drho, "block {block}");
            assert_eq!(r.dt_signal, whole.dt_signal, "block {block}");
        }
    }
}
