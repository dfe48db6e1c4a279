//! Initial state: hydrostatic density (model.md §1, "Initial state").
//!
//! Fluid and wall particles start at the hydrostatic density of their depth, summed down
//! through the layers above them: P_h(z) = |g| Σ ρ0_k Δx over the fluid particles of the same
//! lattice column above the particle (half of its own cell for a fluid particle), and
//! ρ = ρ0_k (1 + P_h/B_k)^{1/γ}. A wall particle below the lowest fluid of its column adds the
//! water column between (ρ0 of phase 0); a wall particle beside the fluid (no fluid in its
//! column) takes the column of the nearest one holding fluid; a wall particle with fluid only
//! below it in its own column (the skirt of a boom standing in the water) takes the nearest
//! column that holds fluid above it, so a submerged body starts at the pressure of the water
//! around it.

use crate::params::Params;
use crate::particles::{Kind, Particles};
use std::collections::BTreeMap;

/// Hydrostatic gauge pressure (Pa) of every particle for columns of width `dx` starting at
/// `x_origin`, with gravity |g| = −g_z (none if g_z ≥ 0).
pub fn hydrostatic_pressure(ps: &Particles, params: &Params, x_origin: f64) -> Vec<f64> {
    let g = -params.gravity.1;
    let n = ps.len();
    if g <= 0.0 {
        return vec![0.0; n];
    }
    let dx = params.dx;
    let col = |x: f64| ((x - x_origin) / dx).floor() as i64;
    // Each column: fluid particles (z, weight ρ0 g Δx), sorted from the top down.
    let mut columns: BTreeMap<i64, Vec<(f64, f64)>> = BTreeMap::new();
    for i in 0..n {
        if ps.kind[i] == Kind::Fluid {
            let rho0 = params.phases[ps.phase[i] as usize].eos.rho0;
            columns
                .entry(col(ps.x[i]))
                .or_default()
                .push((ps.z[i], rho0 * g * dx));
        }
    }
    for v in columns.values_mut() {
        v.sort_by(|a, b| b.0.total_cmp(&a.0));
    }
    let keys: Vec<i64> = columns.keys().copied().collect();
    let rho_w = params.phases[0].eos.rho0;
    (0..n)
        .map(|i| {
            let c = col(ps.x[i]);
            let column = match columns.get(&c) {
                Some(v) => v,
                None => {
                    // nearest column with fluid
                    let Some(&k) = keys.iter().min_by_key(|&&k| ((k - c).abs(), k)) else {
                        return 0.0;
                    };
                    &columns[&k]
                }
            };
            let zi = ps.z[i];
            let fluid = ps.kind[i] == Kind::Fluid;
            let (mut p, mut lowest) = column_sum(column, zi, fluid, dx);
            if !fluid && p == 0.0 && !lowest.is_finite() && columns.contains_key(&c) {
                // nothing above it in its own column: the nearest column with fluid above it
                let mut near: Vec<&i64> = keys
                    .iter()
                    .filter(|k| columns[k].first().is_some_and(|&(z, _)| z > zi + 1e-9 * dx))
                    .collect();
                near.sort_by_key(|&&k| ((k - c).abs(), k));
                if let Some(&&k) = near.first() {
                    (p, lowest) = column_sum(&columns[&k], zi, false, dx);
                }
            }
            if ps.kind[i] == Kind::Boundary && lowest.is_finite() {
                let gap = (lowest - 0.5 * dx - zi).max(0.0);
                p += rho_w * g * gap;
            }
            p
        })
        .collect()
}

/// The weight of the column's fluid above `zi` (half its own cell for a fluid particle at
/// `zi`), and the lowest fluid z counted (infinite if none or if the particle is in the
/// column).
fn column_sum(column: &[(f64, f64)], zi: f64, fluid: bool, dx: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut lowest = f64::INFINITY;
    for &(zf, w) in column {
        if zf > zi + 1e-9 * dx {
            p += w;
            lowest = zf;
        } else if fluid && (zf - zi).abs() <= 1e-9 * dx {
            p += 0.5 * w;
            lowest = f64::INFINITY;
            break;
        } else {
            break;
        }
    }
    (p, lowest)
}

/// Sets every particle's density to the hydrostatic value of its depth (walls: phase 0's EOS).
pub fn set_hydrostatic_density(ps: &mut Particles, params: &Params, x_origin: f64) {
    let ph = hydrostatic_pressure(ps, params, x_origin);
    for (i, &p) in ph.iter().enumerate() {
        let eos = match ps.kind[i] {
            Kind::Fluid => &params.phases[ps.phase[i] as usize].eos,
            Kind::Boundary => &params.phases[0].eos,
        };
        ps.rho[i] = eos.density_for_gauge_pressure(p);
    }
}
