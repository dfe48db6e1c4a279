//! Wave gauges: free-surface elevation on vertical lines, run-up on slopes, and the force of
//! the fluid on the moving bodies (paddles), sampled into `gauges.csv` and `bodies.csv`.
//!
//! Free surface at a gauge x: the fluid fraction φ(z) = Σ_j V_j W(|(x, z) − r_j|) of the fluid
//! particles (≈ 1 inside the fluid, ½ on a free surface, 0 outside) is scanned from above the
//! highest fluid particle within the kernel support of the line down to the bed, in steps of
//! Δx/4; the surface is the first (highest) z where φ reaches ½, linearly interpolated
//! between the two scan points that bracket it. The elevation is that z minus the still-water
//! level. NaN where the line holds no fluid.
//!
//! Force on a body: F = −Σ_b P_b Δx n_b over the body's face layer (its boundary particles
//! within Δx of the face, n_b the face normal into the fluid), per unit width (N/m): the
//! pressure of the dynamic boundary particles acting on the face they stand for. It includes
//! the hydrostatic part. The moment (N·m/m, counter-clockwise positive) is taken about the
//! body's pivot (a paddle's bottom, a boom's waterline point), moving with the body.
//!
//! Oil (every phase but the first) at the gates (`output.gates` and every boom's x, moving with
//! a towed boom): the share of the oil mass beyond the gate (%), the number of oil particles
//! beyond it, and for a boom the number of oil particles inside its outline (tunnelling, which
//! must stay zero).

use super::build::Built;
use super::probes::ProbeIndex;
use crate::case::Case;
use sph_kernels::Kernel;
use sph_physics::{Kind, Particles};

/// Column names of `gauges.csv`.
pub fn gauge_header(case: &Case) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for g in &case.output.gauges {
        h.push(format!("{}_eta", g.name));
    }
    for r in &case.output.runup {
        h.push(format!("{}_z", r.name));
    }
    h
}

/// Column names of `bodies.csv`.
pub fn body_header(built: &Built) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for b in &built.bodies {
        for q in ["x", "u", "fx", "fz", "moment"] {
            h.push(format!("{}_{q}", b.name));
        }
    }
    h
}

/// The oil gates of a case: (name, x at rest, the boom if the gate is a boom's, its body).
pub fn gates(case: &Case, built: &Built) -> Vec<(String, f64, Option<usize>)> {
    let mut g: Vec<(String, f64, Option<usize>)> = case
        .output
        .gates
        .iter()
        .map(|g| (g.name.clone(), g.x, None))
        .collect();
    for (k, b) in built.bodies.iter().enumerate() {
        if let Some(boom) = &b.boom {
            g.push((b.name.clone(), boom.x, Some(k)));
        }
    }
    g
}

/// Column names of `oil.csv` (only `t` when the case has no oil or no gate).
pub fn oil_header(case: &Case, built: &Built) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    if case.fluid.phases.len() < 2 {
        return h;
    }
    for (name, _, boom) in gates(case, built) {
        h.push(format!("{name}_passed_percent"));
        h.push(format!("{name}_passed_count"));
        if boom.is_some() {
            h.push(format!("{name}_inside_count"));
        }
    }
    h
}

/// One row of `oil.csv`.
pub fn oil_row(ps: &Particles, case: &Case, built: &Built, t: f64) -> Vec<f64> {
    let mut row = vec![t];
    if case.fluid.phases.len() < 2 {
        return row;
    }
    let oil: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && ps.phase[i] > 0)
        .collect();
    let total: f64 = oil.iter().map(|&i| ps.mass[i]).sum();
    for (_, x, boom) in gates(case, built) {
        let shift = boom.map_or(0.0, |k| built.bodies[k].law.at(t)[0]);
        let xg = x + shift;
        let beyond: Vec<usize> = oil.iter().copied().filter(|&i| ps.x[i] > xg).collect();
        let m: f64 = beyond.iter().map(|&i| ps.mass[i]).sum();
        row.push(if total > 0.0 {
            100.0 * m / total
        } else {
            f64::NAN
        });
        row.push(beyond.len() as f64);
        if let Some(k) = boom {
            let b = built.bodies[k].boom.expect("a boom body");
            let [dx, dz, _, _] = built.bodies[k].law.at(t);
            let inside = oil
                .iter()
                .filter(|&&i| b.contains(ps.x[i] - dx, ps.z[i] - dz))
                .count();
            row.push(inside as f64);
        }
    }
    row
}

/// The free-surface elevation (m above `still_water_level`) at `x`, NaN if no fluid is there.
pub fn surface_elevation<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    index: &ProbeIndex,
    x: f64,
    z_bottom: f64,
    still_water_level: f64,
    dx: f64,
) -> f64 {
    let reach = kernel.support_radius();
    let top = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && (ps.x[i] - x).abs() < reach)
        .map(|i| ps.z[i])
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return f64::NAN;
    }
    let step = 0.25 * dx;
    let mut z = top + reach;
    let mut phi_above = 0.0;
    while z > z_bottom {
        let phi = index.sample(kernel, ps, x, z).fluid_fraction;
        if phi >= 0.5 {
            let zs = if phi > phi_above {
                z + step * (phi - 0.5) / (phi - phi_above)
            } else {
                z
            };
            return zs - still_water_level;
        }
        phi_above = phi;
        z -= step;
    }
    f64::NAN
}

/// The highest z of fluid with x in [x0, x1] whose fluid fraction is at least 0.3; NaN if none.
pub fn runup<K: Kernel>(kernel: &K, ps: &Particles, index: &ProbeIndex, x0: f64, x1: f64) -> f64 {
    let mut cand: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && ps.x[i] >= x0 && ps.x[i] <= x1)
        .collect();
    cand.sort_by(|&a, &b| ps.z[b].total_cmp(&ps.z[a]).then(ps.id[a].cmp(&ps.id[b])));
    cand.into_iter()
        .find(|&i| index.sample(kernel, ps, ps.x[i], ps.z[i]).fluid_fraction >= 0.3)
        .map_or(f64::NAN, |i| ps.z[i])
}

/// One row of `gauges.csv`; `index` is the fluid index of this sample (`None` when the case
/// has no gauge).
pub fn gauge_row<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    index: Option<&ProbeIndex>,
    case: &Case,
    built: &Built,
    t: f64,
) -> Vec<f64> {
    let mut row = vec![t];
    let Some(index) =
        index.filter(|_| !(case.output.gauges.is_empty() && case.output.runup.is_empty()))
    else {
        return row;
    };
    let zb = built.walls.bbox().map_or(f64::NEG_INFINITY, |b| b.1);
    for g in &case.output.gauges {
        row.push(surface_elevation(
            kernel,
            ps,
            index,
            g.x,
            zb,
            built.still_water_level,
            case.fluid.dx,
        ));
    }
    for r in &case.output.runup {
        row.push(runup(kernel, ps, index, r.x0, r.x1));
    }
    row
}

/// One row of `bodies.csv`: each body's displacement, velocity and force (N/m).
pub fn body_row(ps: &Particles, built: &Built, t: f64) -> Vec<f64> {
    let mut row = vec![t];
    if built.bodies.is_empty() {
        return row;
    }
    // position of each particle id in the (sorted) arrays
    let mut at = vec![0usize; ps.len()];
    for (i, &id) in ps.id.iter().enumerate() {
        at[id as usize] = i;
    }
    let dx = built.params.dx;
    for b in &built.bodies {
        let [bx, bz, bu, _] = b.law.at(t);
        let (px, pz) = (b.pivot.0 + bx, b.pivot.1 + bz);
        let (mut fx, mut fz, mut m) = (0.0, 0.0, 0.0);
        for (&id, &(nx, nz)) in b.face.iter().zip(&b.face_normals) {
            let i = at[id as usize];
            let (f_x, f_z) = (-ps.p[i] * dx * nx, -ps.p[i] * dx * nz);
            fx += f_x;
            fz += f_z;
            m += (ps.x[i] - px) * f_z - (ps.z[i] - pz) * f_x;
        }
        row.extend([bx, bu, fx, fz, m]);
    }
    row
}
