//! Shepard density filter (model.md §1, "Density filter"; as in SPHysics, Gómez-Gesteira et
//! al. 2012), applied to each phase separately:
//! ρ_i ← Σ_j m_j W_ij / Σ_j (m_j/ρ_j) W_ij, the sums over fluid neighbours j of the same phase
//! as i, i itself included. Wall particles are not filtered.
//!
//! **Beside modified dynamic walls** (the project's, not the paper's: the paper's walls are
//! dynamic ones) a fluid particle with a wall particle within its support keeps its density
//! ([`WallsFilter::KeepNearWalls`]). There the wall's pressure is the fluid's own, continued
//! through the wall ([`crate::english2021`]), so the only record of a particle coming closer to
//! the wall is the density the continuity equation's wall term gives it. The filter, a
//! weighted average of its fluid neighbours' densities, took that away every 30 steps and
//! nothing held the fluid off the wall: in the sloshing tank at d/dx = 20 the bed row of fluid
//! sank dx/2 in 7 s and then into the bed (20 of 800 particles below it by t = 10 s); without
//! the filter, or with this rule, none. Dynamic walls gather their own density by continuity
//! and are not affected ([`WallsFilter::All`]).

use crate::particles::{Kind, Particles};
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::CellList;

/// Which fluid particles the filter reaches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallsFilter {
    /// Every fluid particle (dynamic walls).
    All,
    /// Not those with a wall particle within their support (modified dynamic walls).
    KeepNearWalls,
}

/// Filters the density of the fluid particles `which` names, in place. `cells` must be sorted
/// on the current positions.
pub fn shepard_filter<K: Kernel>(
    kernel: &K,
    particles: &mut Particles,
    cells: &CellList,
    which: WallsFilter,
) {
    let support = kernel.support_radius();
    let ps = &*particles;
    let new_rho: Vec<f64> = (0..ps.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            if ps.kind[i] != Kind::Fluid {
                return ps.rho[i];
            }
            let ph = ps.phase[i];
            let mut num = 0.0;
            let mut den = 0.0;
            let mut near_wall = false;
            cells.for_each_within(ps.x[i], ps.z[i], &ps.x, &ps.z, support, |j, _, _, r2| {
                if ps.kind[j] == Kind::Fluid {
                    if ps.phase[j] == ph {
                        let w = kernel.w(r2.sqrt());
                        num += ps.mass[j] * w;
                        den += ps.mass[j] / ps.rho[j] * w;
                    }
                } else {
                    near_wall = true;
                }
            });
            if den > 0.0 && !(near_wall && which == WallsFilter::KeepNearWalls) {
                num / den
            } else {
                ps.rho[i]
            }
        })
        .collect();
    particles.rho = new_rho;
}
