//! Repulsive boundary force of Monaghan & Kos (1999), model.md §2 (the alternative to dynamic
//! boundary particles), in the form SPHysics uses (Gómez-Gesteira et al. 2012, SPHysics
//! user guide §3.3):
//!
//! f = n_j R(ψ) P(ξ) ε(z, u⊥),
//! R(ψ) = A (1 − q)/√q for q = ψ/(2h) < 1, A = 0.01 c_i²/h,
//! P(ξ) = ½ (1 + cos(π ξ/Δb)) for ξ < Δb (1 in front of the wall particle, vanishing
//! smoothly half-way to the next: the 2π form printed in some guides is 1 again at ξ = Δb),
//! ε(z, u⊥) = ε(z) + ε(u⊥), ε(z) = 0.02 above still water, |z/h0| + 0.02 for −h0 ≤ z < 0,
//! 1 deeper; ε(u⊥) = 0 when the fluid moves away from the wall (u⊥ > 0), 20|u⊥|/c_i while
//! 20|u⊥| < c_i, 1 beyond.
//!
//! Status: implemented and unit-tested, not validated. In the `hydrostatic` case (coarse,
//! one wall layer) it does not bring the water to rest within 1 s (kinetic energy 28 J per
//! metre, largest speed 0.87 m/s), against 0.23 % of √(gd) with dynamic boundary particles;
//! use the default `Dynamic` walls.
//!
//! ψ is the fluid particle's distance from the wall particle along the wall normal n_j
//! (pointing into the fluid), ξ the tangential distance, Δb the wall-particle spacing.

use crate::params::Params;
use crate::terms::{Home, Pair, PairTerm, Sums};

use std::f64::consts::PI;

/// Acceleration (m/s²) of fluid particle i from wall particle j.
///
/// (`dx`, `dz`) = r_i − r_j; (`ux`, `uz`) = u_i − u_j; (`nx`, `nz`) = n_j; `h`; `db` = Δb;
/// `ci` = c0 of the fluid; `z_rel` = z_i − still-water level; `depth` = h0.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn repulsive_force(
    dx: f64,
    dz: f64,
    ux: f64,
    uz: f64,
    nx: f64,
    nz: f64,
    h: f64,
    db: f64,
    ci: f64,
    z_rel: f64,
    depth: f64,
) -> (f64, f64) {
    let psi = dx * nx + dz * nz;
    if psi <= 0.0 {
        return (0.0, 0.0);
    }
    let q = psi / (2.0 * h);
    if q >= 1.0 {
        return (0.0, 0.0);
    }
    let tx = dx - psi * nx;
    let tz = dz - psi * nz;
    let xi = (tx * tx + tz * tz).sqrt();
    if xi >= db {
        return (0.0, 0.0);
    }
    let a = 0.01 * ci * ci / h;
    let r = a * (1.0 - q) / q.sqrt();
    let pxi = 0.5 * (1.0 + (PI * xi / db).cos());
    let eps_z = if z_rel >= 0.0 {
        0.02
    } else if depth > 0.0 && -z_rel <= depth {
        (z_rel / depth).abs() + 0.02
    } else {
        1.0
    };
    let u_perp = ux * nx + uz * nz;
    let eps_u = if u_perp > 0.0 {
        0.0
    } else if 20.0 * u_perp.abs() < ci {
        20.0 * u_perp.abs() / ci
    } else {
        1.0
    };
    let mag = r * pxi * (eps_z + eps_u);
    (mag * nx, mag * nz)
}

/// The repulsive wall model as a term: it takes over every fluid–wall pair (no pressure,
/// viscosity or continuity with walls) and adds [`repulsive_force`] straight to the
/// acceleration; boundary particles get no rates.
#[derive(Clone, Copy, Debug)]
pub struct RepulsiveWalls {
    h: f64,
    db: f64,
    still_water_level: f64,
    depth: f64,
}

impl RepulsiveWalls {
    /// The term for the still-water level and depth of [`crate::WallModel::Repulsive`], the
    /// wall-particle spacing Δb = Δx.
    pub fn new(still_water_level: f64, depth: f64, params: &Params) -> Self {
        RepulsiveWalls {
            h: params.h,
            db: params.dx,
            still_water_level,
            depth,
        }
    }
}

impl PairTerm for RepulsiveWalls {
    const TAKES_WALL_PAIRS: bool = true;
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn taken_wall_pair(&self, _: &(), h: &Home, p: &Pair, s: &mut Sums) {
        let ps = h.particles;
        let id = ps.by_id(ps.id[p.j]);
        let (fx, fz) = repulsive_force(
            p.dx,
            p.dz,
            p.ux,
            p.uz,
            ps.nx[id],
            ps.nz[id],
            self.h,
            self.db,
            h.c0,
            h.nb.z - self.still_water_level,
            self.depth,
        );
        s.ax += fx;
        s.az += fz;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pushes_along_the_normal_and_vanishes_outside() {
        let (fx, fz) =
            repulsive_force(0.0, 0.01, 0.0, -0.1, 0.0, 1.0, 0.013, 0.01, 20.0, -0.5, 1.0);
        assert!(fz > 0.0 && fx == 0.0);
        assert_eq!(
            repulsive_force(0.0, 0.03, 0.0, 0.0, 0.0, 1.0, 0.013, 0.01, 20.0, -0.5, 1.0),
            (0.0, 0.0)
        );
        assert_eq!(
            repulsive_force(0.0, -0.01, 0.0, 0.0, 0.0, 1.0, 0.013, 0.01, 20.0, -0.5, 1.0),
            (0.0, 0.0)
        );
    }

    #[test]
    fn grows_closer_to_the_wall() {
        let f =
            |d: f64| repulsive_force(0.0, d, 0.0, 0.0, 0.0, 1.0, 0.013, 0.01, 20.0, -2.0, 1.0).1;
        assert!(f(0.002) > f(0.01));
    }
}
