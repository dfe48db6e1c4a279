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
use crate::params::Params;
use crate::particles::{Kind, Particles};
use crate::scheme::{with_scheme, SchemeUser};
use crate::terms::{Bracket, Home, Pair, PairTerm, PostTerm, Sums};
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::{CellList, Rows};

/// Time derivatives of one evaluation, indexed like the particles.
#[derive(Clone, Debug)]
pub struct Rates {
    /// du_x/dt (m/s²), gravity included.
    pub ax: Vec<f64>,
    /// du_z/dt (m/s²), gravity included.
    pub az: Vec<f64>,
    /// dρ/dt (kg/m³/s).
    pub drho: Vec<f64>,
    /// Per particle: max_j |h u_ij·r_ij/(r_ij² + η²)| (m/s), for the CFL condition.
    pub visc_speed: Vec<f64>,
    /// The smallest Δt limit of the scheme's terms (s; infinite if none).
    pub dt_limit: f64,
}

impl Default for Rates {
    fn default() -> Self {
        Rates {
            ax: Vec::new(),
            az: Vec::new(),
            drho: Vec::new(),
            visc_speed: Vec::new(),
            dt_limit: f64::INFINITY,
        }
    }
}

/// Scratch of the force evaluation, reused from one evaluation to the next: the packed
/// neighbour records and the post terms' buffers.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    /// What the loop reads of each neighbour, packed (see [`Nb`]).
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
/// per evaluation: one base pointer in the loop instead of a dozen (no register spills), and
/// 1/ρ, V = m/ρ and P V precomputed so the loop multiplies instead of dividing.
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
        8 * (self.ax.capacity()
            + self.az.capacity()
            + self.drho.capacity()
            + self.visc_speed.capacity())
    }

    fn resize(&mut self, n: usize) {
        self.ax.resize(n, 0.0);
        self.az.resize(n, 0.0);
        self.drho.resize(n, 0.0);
        self.visc_speed.resize(n, 0.0);
    }
}

/// Evaluates all rates for the current state. `cells` must have been sorted on the current
/// positions and the particle arrays permuted accordingly.
pub fn compute_rates<K: Kernel>(
    kernel: &K,
    params: &Params,
    particles: &Particles,
    cells: &CellList,
    rates: &mut Rates,
    work: &mut Workspace,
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
        },
    );
}

/// One evaluation, run with the scheme [`with_scheme`] picks.
struct Evaluate<'a, K> {
    kernel: &'a K,
    params: &'a Params,
    particles: &'a Particles,
    cells: &'a CellList,
    rates: &'a mut Rates,
    work: &'a mut Workspace,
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
        } = self;
        pair_loop(
            kernel,
            params,
            particles,
            cells,
            rates,
            &mut work.nb,
            &terms,
        );
        post.apply(kernel, particles, cells, work, rates);
        rates.dt_limit = terms.dt_limit().min(post.dt_limit());
    }
}

/// Packs what the loop reads of each particle into `nb`.
fn pack(ps: &Particles, nb: &mut Vec<Nb>) {
    nb.resize(ps.len(), Nb::default());
    nb.par_iter_mut()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, q)| {
            let inv_rho = 1.0 / ps.rho[i];
            let vol = ps.mass[i] * inv_rho;
            *q = Nb {
                x: ps.x[i],
                z: ps.z[i],
                vx: ps.vx[i],
                vz: ps.vz[i],
                rho: ps.rho[i],
                inv_rho,
                vol,
                pvol: ps.p[i] * vol,
                mass: ps.mass[i],
                wall: ps.kind[i] == Kind::Boundary,
                phase: ps.phase[i],
                flags: ps.flags[i],
                body: ps.body[i],
            };
        });
}

/// What one evaluation of the scheme `T` reads besides the neighbour rows.
struct Loop<'a, K, T> {
    kernel: &'a K,
    terms: &'a T,
    nb: &'a [Nb],
    ps: &'a Particles,
    c0: Vec<f64>,
    r2max: f64,
    h: f64,
    eta2: f64,
    gravity: (f64, f64),
}

impl<'a, K: Kernel, T: PairTerm> Loop<'a, K, T> {
    fn new(kernel: &'a K, params: &Params, ps: &'a Particles, nb: &'a [Nb], terms: &'a T) -> Self {
        let support = kernel.support_radius();
        Loop {
            kernel,
            terms,
            nb,
            ps,
            c0: params.phases.iter().map(|p| p.eos.c0).collect(),
            r2max: support * support,
            h: params.h,
            eta2: params.eta2(),
            gravity: params.gravity,
        }
    }

    /// One particle's (a_x, a_z, dρ/dt, max visc speed), from its cell's neighbour rows.
    #[inline(always)]
    fn particle(&self, i: usize, ranges: &Rows) -> [f64; 4] {
        let me = &self.nb[i];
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
            let start = r.start;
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
    fn reaction(&self, k: usize, ranges: &Rows, pb: &[f64]) -> [f64; 2] {
        let mut qk = self.nb[k];
        qk.pvol = (self.ps.p[k] - pb[qk.phase as usize]) * qk.vol;
        let (mut fx, mut fz) = (0.0, 0.0);
        for r in ranges.iter().cloned() {
            for i in r {
                let me = &self.nb[i];
                if me.wall {
                    continue;
                }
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
/// reaction of every fluid–wall pair of the scheme's loop (see [`crate::monaghan2003`]).
pub fn wall_reactions<K: Kernel>(
    kernel: &K,
    params: &Params,
    ps: &Particles,
    cells: &CellList,
    work: &mut Workspace,
    selected: &(dyn Fn(u16) -> bool + Sync),
) -> Vec<(usize, [f64; 2])> {
    with_scheme(
        params,
        Reactions {
            kernel,
            params,
            ps,
            cells,
            work,
            selected,
        },
    )
}

/// [`wall_reactions`], run with the scheme [`with_scheme`] picks.
struct Reactions<'a, K> {
    kernel: &'a K,
    params: &'a Params,
    ps: &'a Particles,
    cells: &'a CellList,
    work: &'a mut Workspace,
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
            work,
            selected,
        } = self;
        pack(ps, &mut work.nb);
        let lp = Loop::new(kernel, params, ps, &work.nb, &terms);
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
    rates.resize(ps.len());
    pack(ps, nb);
    let lp = Loop::new(kernel, params, ps, nb, terms);
    // Fixed chunks of consecutive particles; particles of one cell share their rows.
    const CHUNK: usize = 256;
    let Rates {
        ax,
        az,
        drho,
        visc_speed,
        ..
    } = rates;
    ax.par_chunks_mut(CHUNK)
        .zip(az.par_chunks_mut(CHUNK))
        .zip(drho.par_chunks_mut(CHUNK))
        .zip(visc_speed.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (((oax, oaz), odr), ovs))| {
            let base = c * CHUNK;
            let mut last = usize::MAX;
            let mut ranges: Rows = Default::default();
            for k in 0..oax.len() {
                let i = base + k;
                let cell = cells.cell_of(i);
                if cell != last {
                    ranges = cells.rows_of(cell);
                    last = cell;
                }
                let [a, b, d, v] = lp.particle(i, &ranges);
                oax[k] = a;
                oaz[k] = b;
                odr[k] = d;
                ovs[k] = v;
            }
        });
}
