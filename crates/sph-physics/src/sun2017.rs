//! Particle shifting of the δ⁺-SPH scheme: Sun, Colagrossi, Marrone & Zhang (2017), "The
//! δplus-SPH model: simple procedures for a further improvement of the SPH scheme", *Comput.
//! Methods Appl. Mech. Engrg.* 315, 25–49, its eq. (7)–(9), with the free-surface detection of
//! Marrone et al. (2010), *SIAM J. Sci. Comput.* 32(4), 1990–2021, and, for two phases, the
//! normal component removed at the interface as Mokos et al. (2017), *Comput. Part. Mech.* 4,
//! 229–240, do. It is not part of the seed paper's model (model.md); issue 13 adds it, and
//! the `DeltaPlusSph` scheme of a case turns it on.
//!
//! Once per time step, on the sorted state at the start of the step, every fluid particle i
//! is moved by
//!
//! δr_i = −K Σ_j [1 + R (W_ij / W(Δx))ⁿ] ∇_i W_ij V_j,   K = CFL·Ma·(2h)² = 4 h U_max Δt,
//!
//! the sum over all neighbours (both phases and the wall particles, so that a wall gives full
//! support), R = 0.2, n = 4, Δt the last step's and CFL·Ma = U Δt / h as the paper writes it,
//! with U the largest fluid speed ([`max_fluid_speed`]). The shift only moves particles: no quantity is
//! re-interpolated, as in the paper (the displacement is a small fraction of Δx per step).
//!
//! **Free surface** (Marrone et al. 2010): λ_i is the smallest eigenvalue of
//! M_i = Σ_j (x_j − x_i) ⊗ ∇_i W_ij V_j (≈ I inside the fluid, ≈ ½ on a flat surface). A
//! particle with λ_i < [`SPLASH`] (an isolated particle, a splash) is not shifted; one with
//! λ_i < [`SURFACE`], or with a neighbour that has, lies in the surface band and is shifted
//! only along the surface: δr ← (I − n n) δr, n = −Σ_j V_j ∇_i W_ij / |…| its outward normal.
//! Deeper particles get the whole δr. (The paper's scan-region test for 0.2 < λ < 0.75 is
//! replaced by this band: every such particle is treated as a surface particle.)
//!
//! **Interface** (two phases): a particle with fluid neighbours of another phase is shifted
//! only along the interface, δr ← (I − n_c n_c) δr, n_c the direction of Σ_{j of another
//! phase} V_j ∇_i W_ij, so that shifting does not carry particles across it.
//!
//! Every fluid particle's [`flags::SURFACE`] bit is set to whether it lies in the surface
//! band (or is a splash), for the tensile control of [`crate::sun2018`].
//!
//! **Safeguard** (the project's, not the paper's): |δr| is capped at [`CAP`] h.
//!
//! Each particle gathers its own sums in the cell list's fixed order, in parallel with no
//! shared writes: the result is the same bits for any number of threads.

use crate::params::Params;
use crate::particles::{flags, Kind, Particles};
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::CellList;

/// R of the anti-clustering term [1 + R (W_ij/W(Δx))ⁿ] (Sun et al. 2017, below eq. 9).
pub const R: f64 = 0.2;
/// n of the anti-clustering term.
pub const N: i32 = 4;
/// λ below which a particle is isolated (a splash): not shifted (Marrone et al. 2010).
pub const SPLASH: f64 = 0.2;
/// λ below which a particle is on the free surface (Marrone et al. 2010's upper threshold).
pub const SURFACE: f64 = 0.75;
/// Largest shift per step, as a fraction of h (the project's safeguard).
pub const CAP: f64 = 0.05;

/// What the first sweep finds for one fluid particle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gathered {
    /// The shift δr before the surface and interface treatment (m).
    pub shift: (f64, f64),
    /// Outward surface normal (unit, or zero).
    pub normal: (f64, f64),
    /// Direction towards the other phase (unit), zero away from an interface.
    pub interface: (f64, f64),
    /// λ, the smallest eigenvalue of M_i (Marrone et al. 2010).
    pub lambda: f64,
}

/// Scratch of the shifting, reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct ShiftWork {
    vol: Vec<f64>,
    gathered: Vec<Gathered>,
    shift: Vec<(f64, f64)>,
    surface: Vec<bool>,
}

impl ShiftWork {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        8 * self.vol.capacity()
            + self.gathered.capacity() * std::mem::size_of::<Gathered>()
            + self.shift.capacity() * std::mem::size_of::<(f64, f64)>()
            + self.surface.capacity()
    }

    /// The shifts of the last call of [`shift_particles`], indexed like the particles then.
    pub fn shifts(&self) -> &[(f64, f64)] {
        &self.shift
    }

    /// The first sweep's results of the last call, indexed like the particles then.
    pub fn gathered(&self) -> &[Gathered] {
        &self.gathered
    }
}

/// The largest fluid speed (m/s).
pub fn max_fluid_speed(ps: &Particles) -> f64 {
    (0..ps.len())
        .into_par_iter()
        .with_min_len(4096)
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .map(|i| (ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i]).sqrt())
        .reduce(|| 0.0, f64::max)
}

/// The smallest eigenvalue of the symmetric 2 × 2 matrix [[a, b], [b, c]].
fn smallest_eigenvalue(a: f64, b: f64, c: f64) -> f64 {
    let mean = 0.5 * (a + c);
    let d = 0.5 * (a - c);
    mean - (d * d + b * b).sqrt()
}

/// `v` scaled to unit length, or zero.
fn unit(x: f64, z: f64) -> (f64, f64) {
    let n = (x * x + z * z).sqrt();
    if n > 0.0 {
        (x / n, z / n)
    } else {
        (0.0, 0.0)
    }
}

/// `v` with its component along the unit vector `n` removed.
fn tangential(v: (f64, f64), n: (f64, f64)) -> (f64, f64) {
    let d = v.0 * n.0 + v.1 * n.1;
    (v.0 - d * n.0, v.1 - d * n.1)
}

/// The first sweep for fluid particle i: the raw shift with coefficient `k`, the normals and λ.
/// `w_dx` = W(Δx), `vol` the particles' volumes m/ρ.
fn gather<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    vol: &[f64],
    cells: &CellList,
    i: usize,
    k: f64,
    w_dx: f64,
) -> Gathered {
    let support = kernel.support_radius();
    let ph = ps.phase[i];
    let (mut sx, mut sz, mut gx, mut gz, mut cx, mut cz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut mxx, mut mxz, mut mzz) = (0.0, 0.0, 0.0);
    cells.for_each_within(ps.x[i], ps.z[i], &ps.x, &ps.z, support, |j, dx, dz, r2| {
        if j == i {
            return;
        }
        let r = r2.sqrt();
        let f = kernel.grad_factor_within(r);
        let v = vol[j];
        // ∇_i W_ij V_j = f r_ij V_j
        let (ax, az) = (f * dx * v, f * dz * v);
        let ratio = kernel.w(r) / w_dx;
        let anti = 1.0 + R * ratio.powi(N);
        sx += anti * ax;
        sz += anti * az;
        gx += ax;
        gz += az;
        // (x_j − x_i) ⊗ ∇_i W_ij V_j = −r_ij ⊗ f r_ij V_j
        mxx -= dx * ax;
        mxz -= dx * az;
        mzz -= dz * az;
        if ps.kind[j] == Kind::Fluid && ps.phase[j] != ph {
            cx += ax;
            cz += az;
        }
    });
    Gathered {
        shift: (-k * sx, -k * sz),
        normal: unit(-gx, -gz),
        interface: unit(cx, cz),
        lambda: smallest_eigenvalue(mxx, mxz, mzz),
    }
}

/// The final shift of fluid particle i from the first sweep's results of all particles.
/// Returns the shift and whether the particle lies in the free-surface band.
fn treat(
    ps: &Particles,
    cells: &CellList,
    support: f64,
    g: &[Gathered],
    i: usize,
    cap: f64,
) -> ((f64, f64), bool) {
    let me = g[i];
    if me.lambda < SPLASH {
        return ((0.0, 0.0), true);
    }
    let mut near_surface = me.lambda < SURFACE;
    if !near_surface {
        cells.for_each_within(ps.x[i], ps.z[i], &ps.x, &ps.z, support, |j, _, _, _| {
            near_surface |= ps.kind[j] == Kind::Fluid && g[j].lambda < SURFACE;
        });
    }
    let mut s = me.shift;
    if near_surface {
        s = tangential(s, me.normal);
    }
    s = tangential(s, me.interface);
    let len = (s.0 * s.0 + s.1 * s.1).sqrt();
    if len > cap {
        let f = cap / len;
        s = (s.0 * f, s.1 * f);
    }
    (s, near_surface)
}

/// Shifts every fluid particle once (see the module documentation); `cells` sorted on the
/// current positions, `dt` the last step's Δt (s). The particles are left unsorted: sort them
/// again before the next neighbour search.
pub fn shift_particles<K: Kernel>(
    kernel: &K,
    params: &Params,
    ps: &mut Particles,
    cells: &CellList,
    dt: f64,
    work: &mut ShiftWork,
) {
    let k = 4.0 * params.h * max_fluid_speed(ps) * dt;
    let support = kernel.support_radius();
    let w_dx = kernel.w(params.dx);
    let n = ps.len();
    let ro = &*ps;
    work.vol.resize(n, 0.0);
    work.vol
        .par_iter_mut()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, v)| *v = ro.mass[i] / ro.rho[i]);
    let vol = &work.vol;
    work.gathered.resize(n, Gathered::default());
    work.gathered
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, g)| {
            *g = if ro.kind[i] == Kind::Fluid {
                gather(kernel, ro, vol, cells, i, k, w_dx)
            } else {
                Gathered {
                    lambda: 1.0,
                    ..Gathered::default()
                }
            };
        });
    let g = &work.gathered;
    let cap = CAP * params.h;
    work.shift.resize(n, (0.0, 0.0));
    work.surface.resize(n, false);
    work.shift
        .par_iter_mut()
        .zip(work.surface.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (s, surface))| {
            (*s, *surface) = if ro.kind[i] == Kind::Fluid {
                treat(ro, cells, support, g, i, cap)
            } else {
                ((0.0, 0.0), false)
            };
        });
    for (i, (&(sx, sz), &surface)) in work.shift.iter().zip(&work.surface).enumerate() {
        ps.x[i] += sx;
        ps.z[i] += sz;
        if surface {
            ps.flags[i] |= flags::SURFACE;
        } else {
            ps.flags[i] &= !flags::SURFACE;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::{fluid, params, phase, DX};
    use crate::ViscosityKind;
    use sph_kernels::WendlandC2;
    use sph_neighbours::Bounds;

    /// An nx × nz lattice block of phase `phase_of(i, k)`, all moving at 0.1 m/s (so U_max > 0),
    /// particle (i, k) displaced by `offset(i, k)`; sorted, with its cell list.
    fn block(
        nx: usize,
        nz: usize,
        phase_of: impl Fn(usize, usize) -> u8,
        offset: impl Fn(usize, usize) -> (f64, f64),
    ) -> (Particles, CellList, WendlandC2, Params) {
        let mut ps = Particles::default();
        for i in 0..nx {
            for k in 0..nz {
                let (ox, oz) = offset(i, k);
                let x = (i as f64 + 0.5) * DX + ox;
                let z = (k as f64 + 0.5) * DX + oz;
                ps.push(fluid(x, z, (0.1, 0.0), 1000.0, phase_of(i, k)));
            }
        }
        let p = params(
            vec![phase(1000.0, 20.0, 0.0, 0.0), phase(1000.0, 20.0, 0.0, 0.0)],
            ViscosityKind::Laminar,
        );
        let kernel = WendlandC2::new(p.h);
        let b = Bounds::of_points(&ps.x, &ps.z, 0.0);
        let mut cells = CellList::with_reach(b, kernel.support_radius(), 2);
        let order = cells.sort(&ps.x, &ps.z, &ps.id).to_vec();
        ps.permute(&order, false);
        (ps, cells, kernel, p)
    }

    fn index_of(ps: &Particles, id: u32) -> usize {
        (0..ps.len()).find(|&i| ps.id[i] == id).unwrap()
    }

    /// Runs the shifting; returns the shifts by particle id and the sweep's results by id.
    fn shifts(
        ps: &mut Particles,
        cells: &CellList,
        kernel: &WendlandC2,
        p: &Params,
    ) -> (Vec<(f64, f64)>, Vec<Gathered>) {
        let mut work = ShiftWork::default();
        shift_particles(kernel, p, ps, cells, 1e-4, &mut work);
        let mut by_id = vec![(0.0, 0.0); ps.len()];
        let mut g = vec![Gathered::default(); ps.len()];
        for i in 0..ps.len() {
            by_id[ps.id[i] as usize] = work.shifts()[i];
            g[ps.id[i] as usize] = work.gathered()[i];
        }
        (by_id, g)
    }

    #[test]
    fn a_displaced_particle_is_pushed_back_and_a_lattice_is_left_alone() {
        let (nx, nz) = (15, 15);
        let centre = (7 * nz + 7) as u32;
        let d = (0.2 * DX, -0.1 * DX);
        let (mut ps, cells, kernel, p) = block(
            nx,
            nz,
            |_, _| 0,
            |i, k| if (i, k) == (7, 7) { d } else { (0.0, 0.0) },
        );
        let (s, g) = shifts(&mut ps, &cells, &kernel, &p);
        let c = s[centre as usize];
        assert!(c.0 * d.0 + c.1 * d.1 < 0.0, "shift {c:?} against {d:?}");
        // its lambda is that of an interior particle
        assert!(g[centre as usize].lambda > SURFACE);
        // a particle far from the displaced one, deep inside, does not move
        let far = (3 * nz + 11) as u32;
        let f = s[far as usize];
        assert!(f.0.abs() < 1e-15 && f.1.abs() < 1e-15, "{f:?}");
        // the particle moved by its shift
        let i = index_of(&ps, centre);
        let x0 = 7.5 * DX + d.0;
        assert_eq!(ps.x[i], x0 + c.0);
    }

    #[test]
    fn surface_particles_move_only_along_the_surface() {
        let (nx, nz) = (20, 8);
        let (mut ps, cells, kernel, p) = block(
            nx,
            nz,
            |_, _| 0,
            |i, k| {
                // a small deterministic disorder
                let a = ((i * 7 + k * 13) % 11) as f64 / 11.0 - 0.5;
                (0.05 * DX * a, 0.03 * DX * a)
            },
        );
        let (s, g) = shifts(&mut ps, &cells, &kernel, &p);
        for i in 4..nx - 4 {
            let top = i * nz + nz - 1;
            let gt = g[top];
            assert!(gt.lambda < SURFACE && gt.lambda > SPLASH, "{}", gt.lambda);
            let n = gt.normal;
            assert!(n.1 > 0.9, "outward normal {n:?}");
            let st = s[top];
            assert!((st.0 * n.0 + st.1 * n.1).abs() < 1e-18, "{st:?}");
        }
    }

    #[test]
    fn shifting_does_not_cross_an_interface() {
        let (nx, nz) = (16, 16);
        let (mut ps, cells, kernel, p) = block(
            nx,
            nz,
            |_, k| u8::from(k >= 8),
            |i, k| {
                let a = ((i * 5 + k * 3) % 7) as f64 / 7.0 - 0.5;
                (0.1 * DX * a, -0.08 * DX * a)
            },
        );
        let (s, g) = shifts(&mut ps, &cells, &kernel, &p);
        let mut moved = 0;
        for i in 4..nx - 4 {
            for k in [6, 7, 8, 9] {
                let id = i * nz + k;
                let n = g[id].interface;
                assert!(n.0 * n.0 + n.1 * n.1 > 0.99, "interface normal {n:?}");
                let st = s[id];
                assert!((st.0 * n.0 + st.1 * n.1).abs() < 1e-18);
                moved += usize::from(st.0 != 0.0);
            }
        }
        assert!(moved > 0, "the tangential shift remains");
    }

    #[test]
    fn the_same_bits_on_any_number_of_threads() {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let (mut ps, cells, kernel, p) = block(
                    40,
                    30,
                    |i, _| u8::from(i >= 20),
                    |i, k| {
                        let a = ((i * 31 + k * 17) % 13) as f64 / 13.0 - 0.5;
                        (0.1 * DX * a, 0.07 * DX * a)
                    },
                );
                shifts(&mut ps, &cells, &kernel, &p).0
            })
        };
        let (a, b) = (run(1), run(3));
        assert!(a
            .iter()
            .zip(&b)
            .all(|(p, q)| p.0.to_bits() == q.0.to_bits() && p.1.to_bits() == q.1.to_bits()));
    }

    #[test]
    fn eigenvalue_of_a_symmetric_matrix() {
        assert_eq!(smallest_eigenvalue(2.0, 0.0, 1.0), 1.0);
        assert!((smallest_eigenvalue(2.0, 1.0, 2.0) - 1.0).abs() < 1e-15);
    }
}
