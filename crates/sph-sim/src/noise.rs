//! The particle-scale part of the fluid's kinetic energy: what the particles carry in velocity
//! that their neighbours' smooth field does not (`fluid_noise` in `energy.csv`).
//!
//! For each fluid particle i, the velocity field of its fluid neighbours j ≠ i within the
//! kernel's support is fitted by weighted least squares with a linear basis,
//! u(x_j) ≈ c₀ + c₁ (x_j − x_i)/h + c₂ (z_j − z_i)/h, weights V_j W(r_ij), and the particle's
//! noise is its departure from the fit at its own position: ½ m_i |u_i − c₀|². The fit leaves
//! the particle itself out, so its own velocity cannot hide its noise, and it is linear, so a
//! smooth field that varies across the support (a wave's orbital velocity, a shear) is not
//! counted, nor is the one-sided neighbourhood of a particle at a free surface or a wall
//! (where a plain kernel average would be biased by the gradient). Where the neighbours do not
//! span a plane (fewer than three, or on one line) the fit is their weighted mean; a particle
//! with no fluid neighbour counts none (it has no neighbourhood to depart from).
//!
//! The noise is a diagnostic of the scheme, not a term of it: random particle motion is what
//! an SPH run turns ordered kinetic energy into when its particles disorder, and in waves it
//! acts as an eddy viscosity of the particles' own making (docs/validation.md, "The flume's
//! particle noise"). Summed over particles in fixed chunks, it has the same bits for any
//! number of threads.

use crate::probes::ProbeIndex;
use sph_kernels::Kernel;
use sph_physics::solver::fixed_chunk_sum;
use sph_physics::{Kind, Particles};

/// Σ ½ m_i |u_i − û_i|² over the fluid particles (J per metre of depth), û_i the leave-one-out
/// linear fit of the fluid neighbours' velocities at x_i (module docs).
pub fn noise_energy<K: Kernel>(kernel: &K, ps: &Particles, index: &ProbeIndex) -> f64 {
    let radius = kernel.support_radius();
    let h = kernel.h();
    fixed_chunk_sum(ps.len(), |i| {
        if ps.kind[i] != Kind::Fluid {
            return 0.0;
        }
        let (xi, zi) = (ps.x[i], ps.z[i]);
        // moments of the basis (1, ξ, ζ) and their products with the velocity
        let mut m = [0.0; 6]; // Σw, Σwξ, Σwζ, Σwξ², Σwξζ, Σwζ²
        let mut bx = [0.0; 3];
        let mut bz = [0.0; 3];
        index.visit_sorted_within(xi, zi, radius, |j| {
            if j == i {
                return;
            }
            let (dx, dz) = (ps.x[j] - xi, ps.z[j] - zi);
            let w = ps.mass[j] / ps.rho[j] * kernel.w((dx * dx + dz * dz).sqrt());
            let (xi_, zeta) = (dx / h, dz / h);
            m[0] += w;
            m[1] += w * xi_;
            m[2] += w * zeta;
            m[3] += w * xi_ * xi_;
            m[4] += w * xi_ * zeta;
            m[5] += w * zeta * zeta;
            for (b, v) in [(&mut bx, ps.vx[j]), (&mut bz, ps.vz[j])] {
                b[0] += w * v;
                b[1] += w * xi_ * v;
                b[2] += w * zeta * v;
            }
        });
        if m[0] <= 0.0 {
            return 0.0;
        }
        let (ux, uz) = (fit_at_origin(&m, &bx), fit_at_origin(&m, &bz));
        let (ex, ez) = (ps.vx[i] - ux, ps.vz[i] - uz);
        0.5 * ps.mass[i] * (ex * ex + ez * ez)
    })
}

/// c₀ of the weighted least-squares fit c₀ + c₁ ξ + c₂ ζ with the moments `m` (Σw, Σwξ, Σwζ,
/// Σwξ², Σwξζ, Σwζ²) and right-hand side `b` (Σwv, Σwξv, Σwζv); the weighted mean b₀/Σw where
/// the moment matrix is singular to working precision (neighbours on one line, or fewer than
/// three).
fn fit_at_origin(m: &[f64; 6], b: &[f64; 3]) -> f64 {
    let [s, sx, sz, sxx, sxz, szz] = *m;
    // cofactors of the first row of [[s, sx, sz], [sx, sxx, sxz], [sz, sxz, szz]]
    let c00 = sxx * szz - sxz * sxz;
    let c01 = sxz * sz - sx * szz;
    let c02 = sx * sxz - sxx * sz;
    let det = s * c00 + sx * c01 + sz * c02;
    // the spread of the neighbours about their centre, relative to h², must be resolvable
    if det <= 1e-9 * s * s * s {
        return b[0] / s;
    }
    (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernels::WendlandC2;
    use sph_physics::particles::NewParticle;

    fn fluid(x: f64, z: f64, vx: f64, vz: f64, mass: f64) -> NewParticle {
        NewParticle {
            x,
            z,
            vx,
            vz,
            rho: 1000.0,
            mass,
            phase: 0,
            kind: Kind::Fluid,
            flags: 0,
            body: 0,
            normal: (0.0, 0.0),
            ghost: (0.0, 0.0),
        }
    }

    /// A square lattice of `n` × `n` fluid particles of spacing `dx` with velocity `v(x, z)`.
    fn lattice(n: usize, dx: f64, v: impl Fn(f64, f64) -> (f64, f64)) -> Particles {
        let mut ps = Particles::default();
        for a in 0..n {
            for c in 0..n {
                let (x, z) = ((a as f64 + 0.5) * dx, (c as f64 + 0.5) * dx);
                let (vx, vz) = v(x, z);
                ps.push(fluid(x, z, vx, vz, 1000.0 * dx * dx));
            }
        }
        ps
    }

    fn noise_of(ps: &Particles, dx: f64) -> f64 {
        let k = WendlandC2::new(2.0 * dx);
        noise_energy(&k, ps, &ProbeIndex::new(ps))
    }

    #[test]
    fn a_linear_field_has_no_noise_even_at_the_edges() {
        let dx = 0.1;
        let ps = lattice(12, dx, |x, z| {
            (0.3 + 2.0 * x - 0.5 * z, -1.0 + 0.7 * x + 1.5 * z)
        });
        let kinetic: f64 = (0..ps.len())
            .map(|i| 0.5 * ps.mass[i] * (ps.vx[i].powi(2) + ps.vz[i].powi(2)))
            .sum();
        let e = noise_of(&ps, dx);
        assert!(e < 1e-20 * kinetic.max(1.0), "noise {e} of {kinetic} J");
    }

    #[test]
    fn one_particle_kicked_carries_its_own_kick_and_a_share_of_its_neighbours() {
        let (dx, dv) = (0.1, 0.01);
        let mut ps = lattice(12, dx, |x, _| (0.5 + x, 0.0));
        let i = 6 * 12 + 5;
        ps.vz[i] += dv;
        let own = 0.5 * ps.mass[i] * dv * dv;
        let e = noise_of(&ps, dx);
        // the kicked particle's own departure, plus what its kick moves its neighbours' fits
        assert!(
            e > own && e < 2.0 * own,
            "noise {e} against ½ m dv² = {own}"
        );
    }

    #[test]
    fn random_noise_is_found_at_its_size() {
        let (dx, amp) = (0.1, 0.02);
        // a fixed pseudo-random sequence (a linear congruential generator)
        let mut seed: u64 = 12345;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut ps = lattice(20, dx, |x, z| (x - z, 2.0 * z));
        let mut own = 0.0;
        for i in 0..ps.len() {
            let (a, b) = (amp * next(), amp * next());
            ps.vx[i] += a;
            ps.vz[i] += b;
            own += 0.5 * ps.mass[i] * (a * a + b * b);
        }
        let e = noise_of(&ps, dx);
        assert!(e > 0.9 * own && e < 1.5 * own, "noise {e} against {own}");
    }

    #[test]
    fn a_lone_particle_and_a_line_of_particles_do_not_fail() {
        let dx = 0.1;
        let mut ps = Particles::default();
        ps.push(fluid(0.0, 0.0, 1.0, 0.0, 10.0));
        assert_eq!(noise_of(&ps, dx), 0.0);
        // a line: the fit falls back to the neighbours' mean, which the middle ones match
        let mut ps = Particles::default();
        for a in 0..5 {
            ps.push(fluid(a as f64 * dx, 0.0, 1.0, 0.0, 10.0));
        }
        assert!(noise_of(&ps, dx).abs() < 1e-24);
    }
}
