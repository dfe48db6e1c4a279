//! Modified dynamic boundary conditions (mDBC) of English, Domínguez, Vacondio, Crespo,
//! Stansby, Lind, Chiapponi & Gómez-Gesteira, "Modified dynamic boundary conditions (mDBC) for
//! general-purpose smoothed particle hydrodynamics (SPH): application to tank sloshing, dam
//! break and fish pass problems", Computational Particle Mechanics 9 (2022), published online
//! 2021 (issue 13, item 4; the dynamic boundary particles they modify are model.md §2,
//! [`crate::crespo2007`]).
//!
//! Each boundary particle b has a ghost node g, its mirror image through the nearest point of
//! the wall (through the vertex at a corner), built with the walls
//! ([`crate::Particles::gx`], in its body's frame, moved with the body). Before every force
//! evaluation the fluid is sampled at g by the first-order consistent (linearly corrected)
//! SPH interpolation of Liu & Liu (2006): with d_j = x_j − x_g, V_j = m_j/ρ_j and W_j, ∇W_j
//! the kernel and its gradient at g,
//!
//! ```text
//! | Σ V_j W_j     Σ V_j d_jx W_j     Σ V_j d_jz W_j    | | f_g     |   | Σ V_j f_j W_j    |
//! | Σ V_j ∂xW_j   Σ V_j d_jx ∂xW_j   Σ V_j d_jz ∂xW_j  | | ∂f/∂x  | = | Σ V_j f_j ∂xW_j  |
//! | Σ V_j ∂zW_j   Σ V_j d_jx ∂zW_j   Σ V_j d_jz ∂zW_j  | | ∂f/∂z  |   | Σ V_j f_j ∂zW_j  |
//! ```
//!
//! over the fluid particles j within the support of g, which a linear field f reproduces
//! exactly whatever the particle distribution (a truncated support at a free surface or a
//! corner included). The value is then extrapolated back to the particle,
//! f_b = f_g + (x_b − x_g)·∇f. Where the matrix is near singular (|det| < 10⁻³, the matrix
//! being dimensionless, as in DualSPHysics) the zeroth-order Shepard value Σ V_j f_j W_j /
//! Σ V_j W_j is used without the gradient, and with no fluid near g the particle is at rest
//! (ρ0).
//!
//! The sampled field is the **pressure**, not the density of English et al.: across a
//! two-phase interface (water and oil at a boom) pressure is continuous and density is not.
//! The wall particle's density is then the wall equation of state's (phase 0's) inverse at
//! that pressure, ρ_b = ρ0 (1 + (f_b − P_b)/B)^{1/γ}, so that towards the fluid the wall
//! acts, through the ordinary pressure and viscosity terms, with the fluid's own pressure
//! continued linearly through the wall, not with a pressure of its own continuity equation.
//! For one phase the two forms differ only by the curvature of the equation of state over a
//! kernel support. As the dynamic walls' density, it is never below rest (ρ_b ≥ ρ0, P ≥ P_b):
//! a wall in tension would pull the fluid onto it, and near a splash, where few particles
//! are sampled, the linear extrapolation can overshoot far into tension (the dam break at the
//! paper's h diverged within 0.33 s without this bound). Boundary particles keep their body's velocity (English et al.'s scheme);
//! their density is not integrated ([`MODIFIED_DYNAMIC_WALLS`] gathers no continuity).

use crate::monaghan2003::Poses;
use crate::params::Params;
use crate::particles::{Kind, Particles, FIXED_BODY};
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::CellList;

/// The modified dynamic wall model in the pair loop: boundary particles are neighbours of the
/// pressure and viscosity terms as with dynamic boundary particles, but gather no continuity
/// (their density is set from the fluid before each force evaluation, by the solver).
pub const MODIFIED_DYNAMIC_WALLS: crate::crespo2007::DynamicWalls =
    crate::crespo2007::DynamicWalls { continuity: false };

/// Below this |det| of the correction matrix, the zeroth-order (Shepard) value is used.
pub const DETERMINANT_LIMIT: f64 = 1e-3;

/// Reused scratch of the wall extrapolation: the new pressure of each particle (unused for
/// fluid).
#[derive(Clone, Debug, Default)]
pub struct WallExtrapolation {
    pressure: Vec<f64>,
}

impl WallExtrapolation {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        8 * self.pressure.capacity()
    }
}

/// The pressure extrapolated to a boundary particle at offset `back` = x_b − x_g from its
/// ghost node (xg, zg), sampled from the fluid particles of `ps` near the ghost (`rest`: the
/// pressure with no fluid there).
#[allow(clippy::too_many_arguments)]
#[inline]
fn ghost_pressure<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    cells: &CellList,
    xg: f64,
    zg: f64,
    back: (f64, f64),
    rest: f64,
) -> f64 {
    let support = kernel.support_radius();
    // a: the correction matrix by rows; b: the right-hand side.
    let mut a = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    cells.for_each_within(xg, zg, &ps.x, &ps.z, support, |j, mdx, mdz, r2| {
        if ps.kind[j] != Kind::Fluid {
            return;
        }
        // mdx = x_g − x_j, so d_j = −(mdx, mdz) and ∇_g W = (mdx, mdz) W'/r.
        let r = r2.sqrt();
        let vol = ps.mass[j] / ps.rho[j];
        let w = vol * kernel.w(r);
        let f = vol * kernel.grad_factor(r);
        let (gx, gz) = (f * mdx, f * mdz);
        let (dx, dz) = (-mdx, -mdz);
        let pj = ps.p[j];
        a[0][0] += w;
        a[0][1] += dx * w;
        a[0][2] += dz * w;
        a[1][0] += gx;
        a[1][1] += dx * gx;
        a[1][2] += dz * gx;
        a[2][0] += gz;
        a[2][1] += dx * gz;
        a[2][2] += dz * gz;
        b[0] += pj * w;
        b[1] += pj * gx;
        b[2] += pj * gz;
    });
    match solve3(&a, &b) {
        Some([fg, fx, fz]) => fg + back.0 * fx + back.1 * fz,
        None if a[0][0] > 0.0 => b[0] / a[0][0],
        None => rest,
    }
}

/// The solution of `a x = b` by Cramer's rule, or None where |det a| < [`DETERMINANT_LIMIT`].
fn solve3(a: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(a);
    // (a NaN determinant is refused too)
    if det.abs() < DETERMINANT_LIMIT || det.is_nan() {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut m = *a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *xc = det3(&m) / det;
    }
    Some(x)
}

/// Sets every boundary particle's pressure and density from the fluid at its ghost node, in
/// the current (sorted) state, with the moving bodies where `poses` puts them. Each particle
/// gathers its own sums (no shared writes): the same bits for any number of threads.
pub(crate) fn extrapolate_walls<K: Kernel>(
    kernel: &K,
    params: &Params,
    ps: &mut Particles,
    cells: &CellList,
    poses: &Poses,
    work: &mut WallExtrapolation,
) {
    let eos = params.phases[0].eos;
    let rest = eos.pressure(eos.rho0);
    work.pressure.resize(ps.len(), 0.0);
    {
        let ps = &*ps;
        work.pressure
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, out)| {
                if ps.kind[i] != Kind::Boundary {
                    return;
                }
                let k = ps.by_id(ps.id[i]);
                let (rx, rz) = (ps.x0[k] + ps.gx[k], ps.z0[k] + ps.gz[k]);
                let (xg, zg) = if ps.body[i] == FIXED_BODY {
                    (rx, rz)
                } else {
                    let s = poses.particle(ps.body[i], rx, rz);
                    (s[0], s[1])
                };
                let back = (ps.x[i] - xg, ps.z[i] - zg);
                *out = ghost_pressure(kernel, ps, cells, xg, zg, back, rest);
            });
    }
    let Particles { rho, p, kind, .. } = ps;
    (rho.par_iter_mut(), p.par_iter_mut())
        .into_par_iter()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, (rhoi, pi))| {
            if kind[i] == Kind::Boundary {
                // never below rest: a wall in tension would pull the fluid onto it (the
                // dynamic walls' clamp, crate::monaghan1989::advance)
                let gauge = (work.pressure[i] - eos.pb).max(0.0);
                *rhoi = eos.density_for_gauge_pressure(gauge);
                *pi = eos.pressure(*rhoi);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monaghan2003::Poses;
    use crate::particles::NewParticle;
    use crate::tests::{fluid, noise, params, phase, wall};
    use crate::{NoBodies, ViscosityKind};
    use sph_kernels::WendlandC2;
    use sph_neighbours::Bounds;

    const DX: f64 = 0.01;

    /// Water on a bed at z = 0: a jittered lattice of fluid above, three rows of wall
    /// particles below, each with its ghost straight above it; the fluid's pressure set to
    /// the linear field `field`.
    fn bed(jitter: f64, field: impl Fn(f64, f64) -> f64) -> (Particles, Params) {
        let mut ps = Particles::default();
        let mut seed = 7u64;
        for i in 0..30 {
            for k in 0..12 {
                let x = (i as f64 + 0.5) * DX + jitter * DX * noise(&mut seed);
                let z = (k as f64 + 0.5) * DX + jitter * DX * noise(&mut seed);
                ps.push(fluid(x, z, (0.0, 0.0), 1000.0, 0));
            }
        }
        for i in 0..30 {
            for l in 0..3 {
                let z = -(l as f64 + 0.5) * DX;
                ps.push(NewParticle {
                    ghost: (0.0, -2.0 * z),
                    ..wall((i as f64 + 0.5) * DX, z, 1000.0)
                });
            }
        }
        for i in 0..ps.len() {
            if ps.kind[i] == Kind::Fluid {
                ps.p[i] = field(ps.x[i], ps.z[i]);
            }
        }
        let mut pr = params(
            vec![phase(1000.0, 20.0, 1e-3, 0.0)],
            ViscosityKind::Artificial { alpha: 0.02 },
        );
        pr.dx = DX;
        pr.h = 2.0 * DX;
        (ps, pr)
    }

    fn extrapolated(mut ps: Particles, pr: &Params) -> Particles {
        let kernel = WendlandC2::new(pr.h);
        let mut cells = CellList::with_reach(
            Bounds::of_points(&ps.x, &ps.z, 0.0),
            kernel.support_radius(),
            crate::solver::CELL_REACH,
        );
        let order = cells.sort(&ps.x, &ps.z, &ps.id).to_vec();
        ps.permute(&order, false);
        let poses = Poses::new(&NoBodies, 0.0, &[], &[]);
        let mut work = WallExtrapolation::default();
        extrapolate_walls(&kernel, pr, &mut ps, &cells, &poses, &mut work);
        ps
    }

    #[test]
    fn a_linear_pressure_field_is_continued_exactly_into_the_wall() {
        // hydrostatic-like: p = 3000 − 9810 z + 200 x, on a disordered fluid
        let field = |x: f64, z: f64| 3000.0 - 9810.0 * z + 200.0 * x;
        let (ps, pr) = bed(0.2, field);
        let ps = extrapolated(ps, &pr);
        let eos = pr.phases[0].eos;
        let mut checked = 0;
        for i in 0..ps.len() {
            // away from the side ends, where the ghost's support is cut sideways as well
            if ps.kind[i] != Kind::Boundary || ps.x[i] < 0.06 || ps.x[i] > 0.24 {
                continue;
            }
            let want = field(ps.x[i], ps.z[i]);
            assert!(
                (ps.p[i] - want).abs() < 1e-6 * want,
                "{} at z {}",
                ps.p[i],
                ps.z[i]
            );
            assert!((eos.pressure(ps.rho[i]) - ps.p[i]).abs() < 1e-9 * want);
            checked += 1;
        }
        assert_eq!(checked, 3 * 18);
    }

    #[test]
    fn walls_are_never_in_tension() {
        let (ps, pr) = bed(0.1, |_, z| -500.0 + 100.0 * z);
        let ps = extrapolated(ps, &pr);
        for i in 0..ps.len() {
            if ps.kind[i] == Kind::Boundary {
                assert_eq!((ps.rho[i], ps.p[i]), (1000.0, 0.0));
            }
        }
    }

    #[test]
    fn walls_with_no_fluid_near_their_ghosts_are_at_rest() {
        let (mut ps, pr) = bed(0.0, |_, _| 500.0);
        // remove the fluid: move it far away
        for i in 0..ps.len() {
            if ps.kind[i] == Kind::Fluid {
                ps.z[i] += 10.0;
                ps.x[i] += 10.0;
            }
        }
        let ps = extrapolated(ps, &pr);
        for i in 0..ps.len() {
            if ps.kind[i] == Kind::Boundary {
                assert_eq!(ps.rho[i], 1000.0);
            }
        }
    }

    #[test]
    fn a_near_singular_matrix_falls_back_to_the_shepard_value() {
        // one fluid particle: the matrix has rank 1, the wall takes its pressure
        let a = [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        assert!(solve3(&a, &[1.0, 0.0, 0.0]).is_none());
        let i3 = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 4.0]];
        assert_eq!(solve3(&i3, &[1.0, 1.0, 1.0]), Some([1.0, 0.5, 0.25]));
    }
}
